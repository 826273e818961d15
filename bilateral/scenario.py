"""Scenarios: typed, validated descriptions of one simulation, loaded from TOML.

A scenario is a TOML file (see ``docs/scenarios.md``) or the name of a built-in one
(``bilateral list``). :func:`load_scenario` reads it, applies ``key=value`` overrides, and
validates everything once; an invalid scenario raises :class:`~bilateral.errors.ScenarioError`
with one line naming the field, the value and what was expected.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Literal, Union

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictInt,
    ValidationError,
    field_validator,
    model_serializer,
    model_validator,
)

from .errors import ParameterError, ScenarioError
from .validation import as_matrix3

Vector3 = tuple[float, float, float]
Matrix = Union[float, list[float], list[list[float]]]
VectorOrScalar = Union[float, list[float]]


def _strip(exc: ParameterError) -> str:
    return str(exc).split(": ", 1)[-1]


def _spd(value):
    try:
        as_matrix3("value", value, spd=True)
    except ParameterError as exc:
        raise ValueError(_strip(exc)) from None
    return value


def _vec3_or_scalar(value):
    arr = np.asarray(value, dtype=float)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != (3,)):
        raise ValueError(f"expected a number or a list of 3, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"expected finite values, got {value}")
    return value


def _finite(value):
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"expected finite values, got {value}")
    return value


def _holds_bool(value) -> bool:
    if isinstance(value, bool):
        return True
    return isinstance(value, (list, tuple)) and any(_holds_bool(v) for v in value)


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_numbers(cls, data):
        # pydantic's lax mode reads true as 1 and false as 0; a number given as a boolean is a
        # mistake, so only fields declared bool take one
        if isinstance(data, dict):
            for key, value in data.items():
                field = cls.model_fields.get(key) or next(
                    (f for f in cls.model_fields.values() if f.alias == key), None)
                if field is None or field.annotation is bool or not _holds_bool(value):
                    continue
                if isinstance(field.annotation, type) and issubclass(field.annotation, BaseModel):
                    continue
                what = "an integer" if field.annotation is int else "a number"
                raise ValueError(f"{key}: expected {what}, not a boolean, got "
                                 f"{json.dumps(value)}")
        return data


class ArmSpec(_Spec):
    """One arm: the nominal model the controllers know, and how the true plant differs."""

    masses: Vector3 = (1.0, 1.0, 1.0)
    lengths: Vector3 = (0.8, 0.8, 0.3)
    link_model: Literal["rod", "point"] = "rod"
    home: Vector3 = (0.3, 1.4, -0.9)
    q0: Vector3 | None = None
    qd0: Vector3 = (0.0, 0.0, 0.0)
    mass_error: VectorOrScalar = 0.0
    true_masses: Vector3 | None = None
    true_link_model: Literal["rod", "point"] | None = None

    @field_validator("masses", "lengths", "true_masses")
    @classmethod
    def _positive(cls, v):
        if v is not None:
            _finite(v)
            if any(x <= 0 for x in v):
                raise ValueError(f"expected values > 0, got {list(v)}")
        return v

    @field_validator("home", "q0", "qd0")
    @classmethod
    def _finite3(cls, v):
        return v if v is None else _finite(v)

    @field_validator("mass_error")
    @classmethod
    def _mass_error(cls, v):
        _vec3_or_scalar(v)
        if np.any(np.asarray(v, dtype=float) <= -1.0):
            raise ValueError(f"expected finite values > -1 (true masses = masses (1 + "
                             f"mass_error), one value or one per link), got {v}")
        return v


MAX_INTEGRATOR_STEPS = 500_000_000
"""Default bound on the work of one run: control ticks x RK4 substeps (about 8 minutes on one
core at the loop's 1,000,000 ticks per second); ``simulation.max_integrator_steps`` raises it."""

LOG_ROW_BYTES = 52 * 8
"""Memory of one logged row (52 float64 columns) [bytes]."""
MAX_LOG_BYTES = 4 * 2**30
"""Largest log a scenario may ask for [bytes]; decimate with ``simulation.log_every``."""


class SimulationSpec(_Spec):
    """Time grid and integrator."""

    duration: float = 20.0
    dt: float = 1e-3
    substeps: StrictInt = 1
    log_every: StrictInt = 1
    max_joint_speed: float = 100.0
    max_integrator_steps: StrictInt = MAX_INTEGRATOR_STEPS

    @field_validator("duration", "dt", "max_joint_speed")
    @classmethod
    def _positive(cls, v):
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"expected a finite value > 0, got {v}")
        return v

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
        rows = -(-round(n) // self.log_every)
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


class Alpha0Spec(_Spec):
    """Operator's active force ``alpha_0(t) = amplitude sin(frequency t + phase) + bias``."""

    amplitude: VectorOrScalar = 1.0
    frequency: VectorOrScalar = 1.0
    phase: VectorOrScalar = 0.0
    bias: VectorOrScalar = 0.0

    _v = field_validator("amplitude", "frequency", "phase", "bias")(
        classmethod(lambda cls, v: _vec3_or_scalar(v)))


class InteractionSpec(_Spec):
    """Operator ``f_h = alpha_0(t) - alpha_m r_m`` and environment ``f_e = alpha_s r_s``."""

    lam: Matrix = Field(1.0, alias="lambda")
    alpha_m: float = 2.0
    alpha_s: float = 1.0
    alpha_0: Alpha0Spec = Alpha0Spec()

    _l = field_validator("lam")(classmethod(lambda cls, v: _spd(v)))

    @field_validator("alpha_m")
    @classmethod
    def _alpha_m(cls, v):
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"expected a finite value >= 0, got {v}")
        return v

    @field_validator("alpha_s")
    @classmethod
    def _alpha_s(cls, v):
        if not math.isfinite(v):
            raise ValueError(f"expected a finite value, got {v}")
        return v


class MasterSpec(_Spec):
    """The master's impedance controller (``bilateral.controllers.master_impedance``)."""

    M_d: Matrix = 1.0
    B_d: Matrix = 10.0
    K_d: Matrix = 4.0
    adaptation: Literal["off", "paper", "reference"] = "paper"
    gamma: Union[float, list[float], list[list[float]]] = 1.0
    theta0: list[float] | None = None
    projection: bool = True
    theta_min: list[float] | None = None
    theta_max: list[float] | None = None
    lambda_r: Matrix = 10.0
    k_d: Matrix = 10.0

    _m = field_validator("M_d", "B_d", "K_d", "lambda_r", "k_d")(
        classmethod(lambda cls, v: _spd(v)))
    _f = field_validator("gamma", "theta0", "theta_min", "theta_max")(
        classmethod(lambda cls, v: v if v is None else _finite(v)))


class SlaveSpec(_Spec):
    """The slave's sliding-mode impedance controller (``...slave_sliding_mode``)."""

    M_d: Matrix = 1.0
    B_d: Matrix = 20.0
    K_d: Matrix = 20.0
    k_g: VectorOrScalar = 1.0
    switching: Literal["sign", "saturation"] = "sign"
    phi: float = 0.05

    _m = field_validator("M_d", "B_d", "K_d")(classmethod(lambda cls, v: _spd(v)))

    @field_validator("k_g")
    @classmethod
    def _kg(cls, v):
        _vec3_or_scalar(v)
        if np.any(np.asarray(v, dtype=float) <= 0):
            raise ValueError(f"expected values > 0, got {v}")
        return v

    @field_validator("phi")
    @classmethod
    def _phi(cls, v):
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"expected a finite value > 0, got {v}")
        return v


CONTROLLER_KINDS = ("proposed", "model-based", "position-position", "position-force",
                    "four-channel")
"""Names accepted by ``[controllers] kind`` (see ``docs/baselines.md``)."""

Compensation = Literal["none", "coriolis", "inverse-dynamics"]


def _nonnegative3(value):
    _vec3_or_scalar(value)
    if np.any(np.asarray(value, dtype=float) < 0):
        raise ValueError(f"expected values >= 0, got {value}")
    return value


class PositionPositionSpec(_Spec):
    """``[controllers.position_position]``: symmetric PD coupling
    (``bilateral.controllers.position_position``).

    ``kp`` coupling stiffness [N/m], ``kd`` coupling damping [N s/m] (scalar, diagonal or 3x3,
    SPD); ``b_m``, ``b_s`` local damping of each arm [N s/m] (>= 0); ``compensation`` how the
    nominal model is used; ``M_n`` apparent inertia under ``"inverse-dynamics"`` [kg]. The
    defaults give the tracking error ``M_n edd + 2 kd ed + 2 kp e = 0`` a natural frequency of
    10 rad/s and damping ratio 1, and the master the damping of the proposed master's target
    impedance (``B_d = 10``), without which the paper's active operator drives it into its
    singularity.
    """

    kp: Matrix = 50.0
    kd: Matrix = 10.0
    b_m: VectorOrScalar = 10.0
    b_s: VectorOrScalar = 0.0
    compensation: Compensation = "inverse-dynamics"
    M_n: Matrix = 1.0

    _m = field_validator("kp", "kd", "M_n")(classmethod(lambda cls, v: _spd(v)))
    _b = field_validator("b_m", "b_s")(classmethod(lambda cls, v: _nonnegative3(v)))


class PositionForceSpec(_Spec):
    """``[controllers.position_force]``: position servo slave, force-reflecting master
    (``bilateral.controllers.position_force``).

    ``kp`` [N/m], ``kd`` [N s/m] the slave's PD gains (SPD); ``k_f`` force scaling [-] (the
    master applies ``-k_f f_e``); ``b_m`` the master's local damping [N s/m] (>= 0);
    ``compensation``, ``M_n`` [kg] as for position-position (slave only). The defaults give the
    slave's servo ``M_n edd + kd ed + kp e = 0`` 10 rad/s and damping ratio 1, and the master
    the proposed master's damping ``B_d = 10`` (as for position-position).
    """

    kp: Matrix = 100.0
    kd: Matrix = 20.0
    k_f: float = 1.0
    b_m: VectorOrScalar = 10.0
    compensation: Compensation = "inverse-dynamics"
    M_n: Matrix = 1.0

    _m = field_validator("kp", "kd", "M_n")(classmethod(lambda cls, v: _spd(v)))
    _b = field_validator("b_m")(classmethod(lambda cls, v: _nonnegative3(v)))
    _f = field_validator("k_f")(classmethod(lambda cls, v: _finite(v)))


class FourChannelSpec(_Spec):
    """``[controllers.four_channel]``: Lawrence's four-channel architecture, transparency-optimal
    (``bilateral.controllers.four_channel``).

    ``K_m``, ``B_m`` and ``K_s``, ``B_s``: the local position controllers
    ``C_m = B_m + K_m / s``, ``C_s = B_s + K_s / s`` [N/m], [N s/m] (SPD); ``M_n`` apparent
    inertia of both linearised arms [kg]; ``c5``, ``c6`` local force feedback [-] (>= -1, not
    both -1), with ``C_3 = 1 + c5``, ``C_2 = 1 + c6``. Defaults: Lawrence's ``C_2 = C_3 = 1``
    and an error mode ``2 M_n edd + 40 ed + 200 e = 0`` (10 rad/s, damping ratio 1).
    """

    K_m: Matrix = 100.0
    B_m: Matrix = 20.0
    K_s: Matrix = 100.0
    B_s: Matrix = 20.0
    M_n: Matrix = 1.0
    c5: float = 0.0
    c6: float = 0.0

    _m = field_validator("K_m", "B_m", "K_s", "B_s", "M_n")(classmethod(lambda cls, v: _spd(v)))

    @field_validator("c5", "c6")
    @classmethod
    def _c(cls, v):
        if not math.isfinite(v) or v < -1.0:
            raise ValueError(f"expected a finite value >= -1, got {v}")
        return v

    @model_validator(mode="after")
    def _not_both(self):
        if self.c5 == -1.0 and self.c6 == -1.0:
            raise ValueError("c5, c6: expected at most one of them = -1 (with both, no force "
                             "reaches either arm), got c5 = c6 = -1")
        return self


_IMPEDANCE_TARGETS = ("M_d", "B_d", "K_d")
# which tables (and which of their keys; None: all) each kind reads
_CONTROLLER_USES = {
    "proposed": {"master": None, "slave": None},
    "model-based": {"master": _IMPEDANCE_TARGETS, "slave": _IMPEDANCE_TARGETS},
    "position-position": {"position_position": None},
    "position-force": {"position_force": None},
    "four-channel": {"four_channel": None},
}
_CONTROLLER_TABLES = ("master", "slave", "position_position", "position_force", "four_channel")


def _takes(kind: str) -> str:
    parts = []
    for table, keys in _CONTROLLER_USES[kind].items():
        parts.append(f"[controllers.{table}]" if keys is None
                     else f"{', '.join(keys)} of [controllers.{table}]")
    return " and ".join(parts)


class ControllersSpec(_Spec):
    """Which controller pair runs, and its parameters.

    ``kind`` is one of :data:`CONTROLLER_KINDS`. Each kind reads its own tables: ``"proposed"``
    ``[controllers.master]`` and ``[controllers.slave]``; ``"model-based"`` only the impedance
    targets ``M_d``, ``B_d``, ``K_d`` of those two tables (the same targets as the proposed pair,
    by construction); the others ``[controllers.position_position]``,
    ``[controllers.position_force]``, ``[controllers.four_channel]``. A parameter given for a
    table the selected kind does not read is an error, and the resolved scenario
    (:meth:`Scenario.resolved`, ``scenario.toml``) holds only what the selected kind reads.
    """

    kind: Literal["proposed", "model-based", "position-position", "position-force",
                  "four-channel"] = "proposed"
    master: MasterSpec = MasterSpec()
    slave: SlaveSpec = SlaveSpec()
    position_position: PositionPositionSpec = PositionPositionSpec()
    position_force: PositionForceSpec = PositionForceSpec()
    four_channel: FourChannelSpec = FourChannelSpec()

    @staticmethod
    def reads(kind: str) -> dict:
        """The tables ``kind`` reads, each mapped to the tuple of keys it reads (``None``: all).

        >>> ControllersSpec.reads("model-based")["master"]
        ('M_d', 'B_d', 'K_d')
        """
        if kind not in _CONTROLLER_USES:
            raise ScenarioError(f"controllers.kind: unknown controller {kind!r}; expected one of "
                                f"{', '.join(CONTROLLER_KINDS)}")
        return dict(_CONTROLLER_USES[kind])

    @model_validator(mode="after")
    def _only_selected(self):
        uses = _CONTROLLER_USES[self.kind]
        for table in _CONTROLLER_TABLES:
            if table not in self.model_fields_set:
                continue
            given = getattr(self, table).model_fields_set
            allowed = uses.get(table, frozenset())
            if allowed is None:
                continue
            bad = sorted(given - set(allowed))
            if bad:
                owners = [k for k, u in _CONTROLLER_USES.items()
                          if table in u and (u[table] is None or bad[0] in u[table])]
                raise ValueError(
                    f"{table}.{bad[0]} is given, but kind = {self.kind!r} does not use it; "
                    f"{self.kind!r} takes {_takes(self.kind)}; remove it or set kind = "
                    f"{' or '.join(repr(o) for o in owners)} (`bilateral compare` runs other "
                    "kinds on a scenario written for one)")
        return self

    @model_serializer(mode="wrap")
    def _dump_selected(self, handler):
        data = handler(self)
        uses = _CONTROLLER_USES[self.kind]
        for table in _CONTROLLER_TABLES:
            if table not in uses:
                data.pop(table, None)
            elif uses[table] is not None and isinstance(data.get(table), dict):
                data[table] = {k: v for k, v in data[table].items() if k in uses[table]}
        return data


class ChannelSpec(_Spec):
    """The communication channel; ``delay`` [s] in each direction, a multiple of ``dt``."""

    kind: Literal["ideal", "delay"] = "ideal"
    delay: float = 0.0

    @field_validator("delay")
    @classmethod
    def _delay(cls, v):
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"expected a finite value >= 0, got {v}")
        return v


PLOTS = ("position", "error", "velocity", "force", "xy", "theta", "sliding", "storage")


class Scenario(_Spec):
    """A complete, validated simulation description (SI units throughout)."""

    name: str = "custom"
    description: str = ""
    seed: StrictInt = 0
    figure: str = ""
    simulation: SimulationSpec = SimulationSpec()
    master: ArmSpec = ArmSpec()
    slave: ArmSpec = ArmSpec()
    interaction: InteractionSpec = InteractionSpec()
    controllers: ControllersSpec = ControllersSpec()
    channel: ChannelSpec = ChannelSpec()
    plots: list[Literal["position", "error", "velocity", "force", "xy", "theta", "sliding",
                        "storage"]] = ["position", "error", "velocity", "force"]

    @field_validator("name")
    @classmethod
    def _name(cls, v):
        if not v.strip() or any(c in v for c in "/\\") or v.strip() in (".", ".."):
            raise ValueError(f"expected a non-empty name without path separators (it names the "
                             f"results folder), got {v!r}")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        if self.channel.delay >= self.simulation.duration:
            raise ValueError(f"channel.delay: expected less than simulation.duration = "
                             f"{self.simulation.duration:g} s, got {self.channel.delay:g} s")
        for side in ("master", "slave"):
            qd0 = getattr(self, side).qd0
            if max(abs(v) for v in qd0) > self.simulation.max_joint_speed:
                raise ValueError(f"{side}.qd0: expected joint speeds <= simulation."
                                 f"max_joint_speed = {self.simulation.max_joint_speed:g} rad/s, "
                                 f"got {list(qd0)}")
        d = self.channel.delay / self.simulation.dt
        if abs(d - round(d)) > 1e-6 * max(1.0, d):
            raise ValueError(f"channel.delay: expected a whole number of control periods dt = "
                             f"{self.simulation.dt}, got delay/dt = {d:.6g}")
        if self.channel.kind == "ideal" and self.channel.delay != 0:
            raise ValueError(f"channel.delay: expected 0 for kind = 'ideal', got "
                             f"{self.channel.delay} (use kind = 'delay')")
        for side in ("master", "slave"):
            arm = getattr(self, side)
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
            _set_dotted(data, key, value)
        return validate_scenario(data)


# ------------------------------------------------------------------ TOML writing


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dumps_toml(data: dict, prefix: str = "") -> str:
    """Minimal TOML writer for nested dicts of scalars and lists (``None`` values are skipped)."""
    lines, tables = [], []
    for key, value in data.items():
        if value is None:
            continue
        if isinstance(value, dict):
            tables.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value)}")
    out = "\n".join(lines)
    for key, value in tables:
        name = f"{prefix}.{key}" if prefix else key
        body = dumps_toml(value, name)
        out += f"\n\n[{name}]\n{body}" if body and not body.startswith("\n\n[") else (
            f"\n\n[{name}]{body}")
    return out.strip("\n") + ("\n" if not prefix else "")


# ------------------------------------------------------------------ loading


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the package."""
    files = resources.files("bilateral.scenarios")
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))


def _read_source(name_or_path) -> tuple[dict, str]:
    path = Path(str(name_or_path))
    text_arg = str(name_or_path)
    looks_like_path = (path.suffix == ".toml" or "/" in text_arg or "\\" in text_arg
                       or isinstance(name_or_path, Path))
    if looks_like_path or (text_arg not in builtin_names() and path.exists()):
        if path.is_dir():
            raise ScenarioError(f"scenario: {text_arg!r} is a folder; expected a TOML file or "
                                f"one of {', '.join(builtin_names())}")
        if not path.is_file():
            raise ScenarioError(f"scenario: file {text_arg!r} does not exist; expected a TOML "
                                f"file or one of {', '.join(builtin_names())}")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ScenarioError(f"scenario: {text_arg!r} is not UTF-8 text (byte {exc.start}); "
                                "expected a TOML file") from None
        default_name = path.stem
    else:
        names = builtin_names()
        if str(name_or_path) not in names:
            close = difflib.get_close_matches(str(name_or_path), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ScenarioError(f"scenario: unknown name {str(name_or_path)!r}{hint}; expected a "
                                f"TOML file or one of {', '.join(names)}")
        text = (resources.files("bilateral.scenarios") / f"{name_or_path}.toml").read_text(
            encoding="utf-8")
        default_name = str(name_or_path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"scenario: TOML syntax error in {str(name_or_path)!r}: {exc}") from None
    data.setdefault("name", default_name)
    return data, default_name


def _parse_override_value(text: str):
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _set_dotted(data: dict, key: str, value) -> None:
    parts = key.split(".")
    if not all(parts):
        raise ScenarioError(f"--set {key}: expected a dotted key such as simulation.dt")
    node = data
    for part in parts[:-1]:
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            raise ScenarioError(f"--set {key}: {part!r} is a value, not a table")
        node = child
    node[parts[-1]] = value


def parse_overrides(items) -> dict:
    """``["a.b=1", ...]`` (or a dict) as a dict of dotted keys to values."""
    if items is None:
        return {}
    if isinstance(items, dict):
        return dict(items)
    out = {}
    for item in items:
        if "=" not in item:
            raise ScenarioError(f"--set {item}: expected key=value, for example simulation.dt=1e-4")
        key, text = item.split("=", 1)
        out[key.strip()] = _parse_override_value(text.strip())
    return out


def _model_for(loc) -> type[BaseModel] | None:
    model: type[BaseModel] | None = Scenario
    for part in loc:
        if model is None or not isinstance(part, str):
            return None
        field = model.model_fields.get(part) or next(
            (f for f in model.model_fields.values() if f.alias == part), None)
        if field is None:
            return None
        ann = field.annotation
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
    return model


def _format_error(err: dict) -> str:
    loc = [p for p in err["loc"] if not (isinstance(p, str) and p.startswith(("function-",
                                                                               "literal[")))]
    path = ".".join(str(p) for p in loc) or "scenario"
    kind = err["type"]
    value = err.get("input")
    if kind == "extra_forbidden":
        parent = _model_for(loc[:-1])
        valid = []
        if parent is not None:
            valid = [f.alias or n for n, f in parent.model_fields.items()]
        close = difflib.get_close_matches(str(loc[-1]), valid, n=1, cutoff=0.5)
        hint = f" (did you mean {'.'.join(map(str, loc[:-1] + [close[0]]))!r}?)" if close else ""
        return f"{path}: unknown key{hint}; expected one of {', '.join(valid)}"
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
        head = msg.split(": ", 1)[0]
        model = _model_for(loc) if loc else Scenario
        if model is not None and " " not in head and head.split(".")[0] in model.model_fields:
            # a model-level check that names its own field, relative to the model
            return f"{path}.{msg}" if loc else msg
        return f"{path}: {msg}"
    shown = json.dumps(value) if isinstance(value, (int, float, str, list, bool)) else repr(value)
    if len(shown) > 60:
        shown = shown[:57] + "..."
    return f"{path}: {msg[0].lower() + msg[1:]}, got {shown}"


def validate_scenario(data: dict) -> Scenario:
    """Validate a scenario given as nested dicts; raise :class:`ScenarioError` on the first
    problem, with one line naming the field."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(_format_error(exc.errors()[0])) from None


def load_scenario(name_or_path, overrides=None) -> Scenario:
    """Load a built-in scenario by name or a TOML file, apply overrides, validate.

    Parameters
    ----------
    name_or_path : str or Path
        A built-in name (``bilateral.scenario.builtin_names()``) or a ``.toml`` file.
    overrides : dict or list of str, optional
        Dotted keys to values (``{"simulation.dt": 1e-4}``) or ``["simulation.dt=1e-4"]``.

    Raises
    ------
    ScenarioError
        Unknown name, missing file, TOML syntax error, unknown key, wrong type or value.
    """
    data, _ = _read_source(name_or_path)
    for key, value in parse_overrides(overrides).items():
        _set_dotted(data, key, value)
    return validate_scenario(data)
