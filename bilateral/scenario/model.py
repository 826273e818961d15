"""The scenario's tables other than the parts' own: simulation grid, arms, interaction,
channel, and the :class:`Scenario` that holds them all.

The ``[controllers]`` table is generated from the controller-pair registry
(:mod:`.controllers`); every other part's table is declared by the part.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
from typing import Literal

import numpy as np
from pydantic import (
    Field,
    SerializeAsAny,
    StrictInt,
    ValidationError,
    field_validator,
    model_serializer,
    model_validator,
)

from ..specs import (
    Matrix, Spec, Vector3, VectorOrScalar, finite, nonnegative_finite, positive_finite, spd,
    vec3_or_scalar,
)
from ..channels import CHANNELS, ChannelSpec
from ..interaction import ENVIRONMENTS, OPERATORS, EnvironmentSpec, OperatorSpec
from ..errors import ParameterError, ScenarioError
from ..mapping.spec import MappingSpec
from ..plants import ROBOTS
from ..robots.planar3r_spec import ArmSpec
from ..robots.registry import DEFAULT_ROBOT
from .controllers import ControllersSpec, controllers_model
from .dotted import set_dotted
from .messages import format_errors
from .toml_text import dumps_toml

def validate_arm(v, handler, field: str):
    """Validate ``[master]`` / ``[slave]`` with the table of the robot its ``robot`` names
    (the paper's planar 3R when it names none)."""
    if isinstance(v, Spec) and "robot" in type(v).model_fields:
        return v
    if not isinstance(v, dict):
        return handler(v)
    name = v.get("robot", DEFAULT_ROBOT)
    if "model" in v and "robot" not in v:
        name = "file"
    if not isinstance(name, str) or name not in ROBOTS:
        try:
            ROBOTS.get(name)
        except ParameterError as exc:
            raise ValueError(f"robot: {str(exc).split(': ', 1)[1]}") from None
    spec = ROBOTS.get(name).spec
    if spec is ArmSpec:
        return handler(v)
    valid = [f.alias or n for n, f in spec.model_fields.items()]
    for key in v:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.5)
            hint = f" (did you mean '{field}.{close[0]}'?)" if close else ""
            raise ValueError(f"{field}.{key}: unknown key for robot = {name!r}{hint}; "
                             f"expected one of {', '.join(valid)}")
    try:
        return spec.model_validate({**v, "robot": name})
    except ValidationError as exc:
        # one line with the full key (the robot's own keys are not ArmSpec's)
        raise ValueError(f"{field}.{format_errors(exc.errors(), spec)}") from None


MAX_INTEGRATOR_STEPS = 500_000_000
"""Default bound on the work of one run: control ticks x RK4 substeps (about 8 minutes on one
core at the loop's 1,000,000 ticks per second); ``simulation.max_integrator_steps`` raises it."""

LOG_ROW_BYTES = 52 * 8
"""Memory of one logged row (52 float64 columns) [bytes]."""
MAX_LOG_BYTES = 4 * 2**30
"""Largest log a scenario may ask for [bytes]; decimate with ``simulation.log_every``."""


class SimulationSpec(Spec):
    """Time grid and integrator."""

    duration: float = 20.0
    dt: float = 1e-3
    substeps: StrictInt = 1
    log_every: StrictInt = 1
    max_joint_speed: float = 100.0
    max_integrator_steps: StrictInt = MAX_INTEGRATOR_STEPS

    _positive = field_validator("duration", "dt", "max_joint_speed")(
        classmethod(lambda cls, v: positive_finite(v)))

    @field_validator("substeps", "log_every", "max_integrator_steps")
    @classmethod
    def _count(cls, v):
        if v < 1:
            raise ValueError(f"expected an integer >= 1, got {v}")
        return v

    @model_validator(mode="after")
    def _grid(self):
        n = self.duration / self.dt
        if abs(n - round(n)) > 1e-6 * max(1.0, n) or round(n) < 1:
            raise ValueError(f"duration: expected a whole number (>= 1) of control periods dt = "
                             f"{self.dt}, got duration/dt = {n:.6g}")
        rows = round(n) // self.log_every + 1
        size = rows * LOG_ROW_BYTES
        if size > MAX_LOG_BYTES:
            raise ValueError(
                f"duration: {self.duration:g} s at dt = {self.dt:g} s logs {rows:,} rows "
                f"({size / 2**30:.3g} GiB); expected at most {MAX_LOG_BYTES / 2**30:g} GiB of log: "
                f"raise simulation.log_every to at least "
                f"{-(-round(n) * LOG_ROW_BYTES // MAX_LOG_BYTES)}")
        work = round(n) * self.substeps
        if work > self.max_integrator_steps:
            raise ValueError(
                f"duration: {self.duration:g} s at dt = {self.dt:g} s with substeps = "
                f"{self.substeps} asks for {work:,} integrator steps (duration / dt x substeps); "
                f"expected at most simulation.max_integrator_steps = "
                f"{self.max_integrator_steps:,}: shorten simulation.duration, lower "
                f"simulation.substeps, or raise simulation.max_integrator_steps")
        return self

    @property
    def n_steps(self) -> int:
        """Number of control ticks."""
        return int(round(self.duration / self.dt))


class Alpha0Spec(Spec):
    """Operator's active force ``alpha_0(t) = amplitude sin(frequency t + phase) + bias``."""

    amplitude: VectorOrScalar = 1.0
    frequency: VectorOrScalar = 1.0
    phase: VectorOrScalar = 0.0
    bias: VectorOrScalar = 0.0

    _v = field_validator("amplitude", "frequency", "phase", "bias")(
        classmethod(lambda cls, v: vec3_or_scalar(v)))


class InteractionSpec(Spec):
    """Operator ``f_h = alpha_0(t) - alpha_m r_m`` and environment ``f_e = alpha_s r_s``."""

    lam: Matrix = Field(1.0, alias="lambda")
    alpha_m: float = 2.0
    alpha_s: float = 1.0
    alpha_0: Alpha0Spec = Alpha0Spec()

    _l = field_validator("lam")(classmethod(lambda cls, v: spd(v)))

    _alpha_m = field_validator("alpha_m")(classmethod(lambda cls, v: nonnegative_finite(v)))

    @field_validator("alpha_s")
    @classmethod
    def _alpha_s(cls, v):
        if not math.isfinite(v):
            raise ValueError(f"expected a finite value, got {v}")
        return v


PLOTS = ("position", "error", "velocity", "force", "xy", "theta", "sliding", "storage",
         "contact")


def validate_selected(v, handler, registry, base, field: str):
    """Validate the table of a part selected by its ``kind`` (``[channel]``, ``[operator]``,
    ``[environment]``) with the spec of the registered part that ``kind`` names."""
    if isinstance(v, base) and type(v) is not base:
        return v
    if isinstance(v, base):
        v = v.model_dump(by_alias=True, exclude_unset=True)
    if not isinstance(v, dict):
        return handler(v)
    kind = v.get("kind", base.model_fields["kind"].default)
    if not isinstance(kind, str) or kind not in registry:
        try:
            registry.get(kind)
        except ParameterError as exc:
            raise ValueError(f"kind: {str(exc).split(': ', 1)[1]}") from None
    spec = registry.get(kind).spec
    valid = [f.alias or n for n, f in spec.model_fields.items()]
    for key in v:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1, cutoff=0.5)
            hint = f" (did you mean '{field}.{close[0]}'?)" if close else ""
            raise ValueError(f"{field}.{key}: unknown key for kind = {kind!r}{hint}; "
                             f"expected one of {', '.join(valid)}")
    return spec.model_validate(v)


_SELECTED = {"channel": (CHANNELS, ChannelSpec), "operator": (OPERATORS, OperatorSpec),
             "environment": (ENVIRONMENTS, EnvironmentSpec)}


class Scenario(Spec):
    """A complete, validated simulation description (SI units throughout)."""

    name: str = "custom"
    description: str = ""
    seed: StrictInt = 0
    figure: str = ""
    simulation: SimulationSpec = SimulationSpec()
    master: SerializeAsAny[ArmSpec] = ArmSpec()
    slave: SerializeAsAny[ArmSpec] = ArmSpec()
    interaction: InteractionSpec = InteractionSpec()
    controllers: SerializeAsAny[ControllersSpec] = Field(default_factory=dict,
                                                          validate_default=True)
    channel: SerializeAsAny[ChannelSpec] = Field(default_factory=dict, validate_default=True)
    operator: SerializeAsAny[OperatorSpec] = Field(default_factory=dict, validate_default=True)
    environment: SerializeAsAny[EnvironmentSpec] = Field(default_factory=dict,
                                                         validate_default=True)
    mapping: MappingSpec = MappingSpec()
    plots: list[Literal["position", "error", "velocity", "force", "xy", "theta", "sliding",
                        "storage", "contact"]] = ["position", "error", "velocity", "force"]

    @field_validator("controllers", mode="wrap")
    @classmethod
    def _controllers(cls, v, handler):
        # the [controllers] table is validated by the model generated from the registry
        model = controllers_model()
        if isinstance(v, model):
            return v
        if isinstance(v, ControllersSpec):
            v = v.model_dump(by_alias=True, exclude_unset=True)
        return model.model_validate(v)

    @field_validator("master", "slave", mode="wrap")
    @classmethod
    def _arm(cls, v, handler, info):
        # the table is validated by the spec of the robot it names
        return validate_arm(v, handler, info.field_name)

    @field_validator("channel", "operator", "environment", mode="wrap")
    @classmethod
    def _selected_part(cls, v, handler, info):
        # the table is validated by the spec of the part its kind names
        registry, base = _SELECTED[info.field_name]
        return validate_selected(v, handler, registry, base, info.field_name)

    @model_serializer(mode="wrap")
    def _without_identity_mapping(self, handler):
        # an identity [mapping] (bilateral.mapping) is left out: a scenario without one
        # resolves, hashes and prints as it did before the table existed
        data = handler(self)
        if isinstance(data, dict) and self.mapping.is_identity:
            data.pop("mapping", None)
        return data

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        if not v.strip() or any(c in v for c in "/\\") or v.strip() in (".", ".."):
            raise ValueError(f"expected a non-empty name without path separators (it names the "
                             f"results folder), got {v!r}")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        check = CHANNELS.get(self.channel.kind).check
        if check is not None:
            try:
                check(self.channel, self.simulation)
            except ValueError as exc:
                raise ValueError(f"channel.{exc}") from None
        for side in ("master", "slave"):
            qd0 = getattr(self, side).qd0
            if qd0 and max(abs(v) for v in qd0) > self.simulation.max_joint_speed:
                raise ValueError(f"{side}.qd0: expected joint speeds <= simulation."
                                 f"max_joint_speed = {self.simulation.max_joint_speed:g} rad/s, "
                                 f"got {list(qd0)}")
        if getattr(self.master, "world", None) is not None:
            raise ValueError("master.world: the master is the compiled plant; expected a world "
                             "only in [slave.world]")
        for side in ("master", "slave"):
            arm = getattr(self, side)
            if not isinstance(arm, ArmSpec):
                continue  # a chain arm checks its own configurations (robots.chain_arms)
            for key in ("home", "q0"):
                q = getattr(arm, key)
                if q is not None and abs(math.sin(q[1])) < 0.02:
                    raise ValueError(
                        f"{side}.{key}: configuration is singular (|sin q2| = "
                        f"{abs(math.sin(q[1])):.3g} < 0.02), got {list(q)}; expected an elbow "
                        "bent away from 0 and pi")
        return self

    # ------------------------------------------------------------------ helpers
    def resolved(self) -> dict:
        """Every field the run reads, defaults included, as plain JSON-compatible data (the
        controller tables of kinds other than the selected one are left out)."""
        return self.model_dump(mode="json", by_alias=True)

    def sha256(self) -> str:
        """SHA-256 of the resolved scenario (canonical JSON)."""
        text = json.dumps(self.resolved(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def to_toml(self) -> str:
        """The resolved scenario as TOML text that loads back to the same scenario."""
        return dumps_toml(self.resolved())

    def replace(self, **overrides) -> "Scenario":
        """A copy with dotted-key overrides, validated (``replace(**{"simulation.dt": 1e-4})``)."""
        data = self.resolved()
        for key, value in overrides.items():
            set_dotted(data, key, value)
        return validate_scenario(data)


def validate_scenario(data: dict) -> Scenario:
    """Validate a scenario given as nested dicts; raise :class:`ScenarioError` on the first
    problem, with one line naming the field."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(format_errors(exc.errors(), Scenario)) from None
