"""The scenarios of a comparison: one per controller kind and mass uncertainty level.

:func:`plan_comparison` reads the scenario once, checks the controller names, the levels and
every controller table given, and builds the validated scenario of each run with
:func:`with_controller`.
"""

from __future__ import annotations

import copy
import warnings
from typing import NamedTuple

from ..errors import BilateralWarning, ScenarioError
from ..scenario import Scenario, parse_overrides, read_source, set_dotted, validate_scenario
from ..robots.registry import is_closed_form
from .chain import chain_kinds
from .kinds import controller_kinds, controller_tables, table_owner, tables_read_by

DEFAULT_UNCERTAINTIES = (0.0, 0.15, 0.3)


def parse_controllers(value) -> tuple[str, ...]:
    """``"proposed,model-based"`` (or a list) as a tuple of known controller kinds.

    Raises
    ------
    ScenarioError
        An unknown or repeated name, or an empty list; the message lists the valid names.
    """
    kinds = controller_kinds()
    names = [v.strip() for v in value.split(",")] if isinstance(value, str) else list(value)
    names = [n for n in names if n]
    if not names:
        raise ScenarioError(f"--controllers: expected a comma-separated list of "
                            f"{', '.join(kinds)}, got nothing")
    for n in names:
        if n not in kinds:
            raise ScenarioError(f"--controllers: unknown controller {n!r}; expected one of "
                                f"{', '.join(kinds)}")
    if len(set(names)) != len(names):
        raise ScenarioError(f"--controllers: expected each controller once, got {names}")
    return tuple(names)


UNCERTAINTY_RANGE = (-0.9, 2.0)
"""Accepted levels ``-0.9 < u <= 2``: true masses above a tenth and up to three times the
nominal ones. Wider than any model error worth the name, narrow enough to catch a percentage
typed for a fraction (``50`` for ``0.5``); ``docs/baselines.md`` gives the measurements."""


def check_uncertainty(u: float) -> float:
    """``u`` if it lies in :data:`UNCERTAINTY_RANGE`.

    Raises
    ------
    ScenarioError
        ``u`` outside ``-0.9 < u <= 2``, or not finite.
    """
    lo, hi = UNCERTAINTY_RANGE
    if not lo < u <= hi:
        raise ScenarioError(f"--uncertainty: expected levels {lo:g} < u <= {hi:g} (true masses "
                            f"= nominal (1 + u); 30 % is 0.3), got {u:.15g}")
    return u


def parse_uncertainties(value) -> tuple[float, ...]:
    """``"0,0.15,0.3"`` (or a list of numbers) as a tuple of mass errors, each in
    :data:`UNCERTAINTY_RANGE`.

    Raises
    ------
    ScenarioError
        A value that is not a number, outside ``-0.9 < u <= 2`` (or not finite), repeated, or
        an empty list.
    """
    items = [v.strip() for v in value.split(",")] if isinstance(value, str) else list(value)
    out = []
    for item in items:
        if isinstance(item, str) and not item:
            continue
        try:
            u = float(item)
        except (TypeError, ValueError):
            raise ScenarioError(f"--uncertainty: expected numbers such as 0,0.15,0.3, got "
                                f"{item!r}") from None
        out.append(check_uncertainty(u))
    if not out:
        raise ScenarioError("--uncertainty: expected at least one value, got nothing")
    if len(set(out)) != len(out):
        raise ScenarioError(f"--uncertainty: expected each level once, got {out}")
    return tuple(out)


def source_data(source, overrides=None) -> dict:
    """The raw data of ``source`` (a scenario, its data, a built-in name or a TOML file), with
    ``overrides`` applied; not validated."""
    if isinstance(source, Scenario):
        data = source.resolved()
    elif isinstance(source, dict):
        data = copy.deepcopy(source)
    else:
        data, _ = read_source(source)
    for key, value in parse_overrides(overrides).items():
        set_dotted(data, key, value)
    return data


def _strip_for(data: dict, kind: str) -> dict:
    """A copy of ``data`` with ``controllers.kind = kind`` and only the tables it reads."""
    out = copy.deepcopy(data)
    ctrl = out.setdefault("controllers", {})
    if not isinstance(ctrl, dict):
        raise ScenarioError("controllers: expected a table")
    ctrl["kind"] = kind
    reads = tables_read_by(kind)
    for table in controller_tables():
        if table not in ctrl:
            continue
        if table not in reads:
            del ctrl[table]
        elif reads[table] is not None and isinstance(ctrl[table], dict):
            ctrl[table] = {k: v for k, v in ctrl[table].items() if k in reads[table]}
    return out


def check_tables(data: dict, kinds) -> list[str]:
    """Validate every controller table given (unknown keys and bad values are errors even for a
    controller not compared); return the dotted keys no compared controller reads."""
    ctrl = data.get("controllers") or {}
    if not isinstance(ctrl, dict):
        return []
    unused = []
    for table in controller_tables():
        if table not in ctrl:
            continue
        given = ctrl[table]
        validate_scenario({"controllers": {"kind": table_owner(table),
                                           table: copy.deepcopy(given)}})
        for key in given:
            if not any(table in tables_read_by(k) and (
                    tables_read_by(k)[table] is None
                    or key in tables_read_by(k)[table]) for k in kinds):
                unused.append(f"controllers.{table}.{key}")
    return unused


def with_controller(source, kind: str, uncertainty: float | None = None,
                    overrides=None) -> Scenario:
    """The scenario ``source`` run by controller ``kind``, optionally at a mass uncertainty.

    The controller tables that ``kind`` does not read are dropped (``kind = "model-based"``
    keeps the impedance targets ``M_d, B_d, K_d`` of ``[controllers.master]`` and
    ``[controllers.slave]``); with ``uncertainty = u`` both true plants get
    ``mass_error = u``.

    Parameters
    ----------
    source : Scenario, dict, str or Path
        A scenario, its data, a built-in name or a TOML file.
    kind : str
        One of :func:`bilateral.compare.controller_kinds`.
    uncertainty : float, optional
        Mass error ``u`` of both true plants [-] (true masses = nominal * (1 + u)), in
        :data:`UNCERTAINTY_RANGE`.
    overrides : dict or list of str, optional
        Dotted keys applied before the controller is selected.

    Raises
    ------
    ScenarioError
        Unknown kind, an invalid scenario, an uncertainty outside ``-0.9 < u <= 2``, or
        ``true_masses`` set together with an uncertainty.
    """
    parse_controllers([kind])
    if uncertainty is not None:
        check_uncertainty(float(uncertainty))
    data = _strip_for(source_data(source, overrides), kind)
    if uncertainty is not None:
        for side in ("master", "slave"):
            arm = data.get(side) or {}
            if isinstance(arm, dict) and arm.get("true_masses") is not None:
                raise ScenarioError(f"{side}.true_masses: is set, and overrides the uncertainty "
                                    f"level (mass_error); expected one of the two")
            set_dotted(data, f"{side}.mass_error", float(uncertainty))
    return validate_scenario(data)


def replaced_mass_errors(data: dict, levels) -> dict:
    """The scenario's own ``master.mass_error`` and ``slave.mass_error`` that the uncertainty
    levels replace, as given (a number or one per link).

    A side is listed when its value is not 0 (0, the default, is an exact model) and the levels
    are not that same value alone.
    """
    out = {}
    for side in ("master", "slave"):
        arm = data.get(side)
        value = arm.get("mass_error", 0.0) if isinstance(arm, dict) else 0.0
        many = isinstance(value, (list, tuple))
        try:
            numbers = [float(v) for v in (value if many else [value])]
        except (TypeError, ValueError):
            out[f"{side}.mass_error"] = str(value)
            continue
        if all(v == 0.0 for v in numbers):
            continue
        if len(levels) == 1 and all(v == levels[0] for v in numbers):
            continue
        out[f"{side}.mass_error"] = list(value) if many else value
    return out


def replaced_message(replaced: dict, levels) -> str:
    """One line saying which of the scenario's mass errors the levels replace."""
    def show(v):
        if isinstance(v, list):
            return "[" + ", ".join(f"{x:g}" if isinstance(x, (int, float)) else str(x)
                                   for x in v) + "]"
        return f"{v:g}" if isinstance(v, (int, float)) else str(v)

    given = " and ".join(f"{k} = {show(v)}" for k, v in replaced.items())
    return (f"--uncertainty {', '.join(f'{u:g}' for u in levels)} replaces the scenario's own "
            f"{given}: at each level both true plants get mass_error = u")


class ComparisonPlan(NamedTuple):
    """What a comparison runs, checked and built before anything is simulated."""

    kinds: tuple
    """Controller kinds, in the order given."""
    levels: tuple
    """Mass uncertainty levels ``u`` [-], in the order given."""
    data: dict
    """The scenario's raw data, overrides applied."""
    unused: list
    """Dotted keys of controller tables that none of ``kinds`` reads."""
    replaced: dict
    """The scenario's own mass errors that the levels replace (:func:`replaced_mass_errors`)."""
    scenarios: dict
    """``(kind, u) -> Scenario``, levels outermost."""


def plan_comparison(source, controllers=None, uncertainties=DEFAULT_UNCERTAINTIES,
                    overrides=None, *, stacklevel: int = 2) -> ComparisonPlan:
    """Check the inputs of a comparison and build the scenario of every run.

    Parameters are those of :func:`bilateral.compare.compare`; ``controllers=None`` is every
    kind (on chain arms every kind with a version for them, :func:`~.chain.chain_kinds`). ``stacklevel`` is passed to :func:`warnings.warn` (2: the caller of this function).

    Warns
    -----
    BilateralWarning
        The levels replace a mass error the scenario sets (:func:`replaced_mass_errors`).

    Raises
    ------
    ScenarioError
        Bad controller names, uncertainty levels, controller tables or scenario; on chain arms
        a listed controller without a version for them.
    """
    kinds = parse_controllers(controller_kinds() if controllers is None else controllers)
    levels = parse_uncertainties(uncertainties)
    data = source_data(source, overrides)
    if not is_closed_form(with_controller(data, kinds[0])):  # chain arms (.chain)
        kinds = chain_kinds(kinds, given=controllers is not None)
    unused = check_tables(data, kinds)
    scenarios = {(k, u): with_controller(data, k, u) for u in levels for k in kinds}
    replaced = replaced_mass_errors(data, levels)
    if replaced:
        warnings.warn(replaced_message(replaced, levels), BilateralWarning,
                      stacklevel=stacklevel)
    return ComparisonPlan(kinds, levels, data, unused, replaced, scenarios)
