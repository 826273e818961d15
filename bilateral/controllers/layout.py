"""Layouts of the controllers' flat float64 vectors, declared once.

Each layout is a tuple of ``(name, width, meaning)`` groups laid end to end; the offsets are
generated from it (numba reads module-level ints as compile-time constants, so a named offset
costs nothing). Nobody indexes these vectors by a literal.

The signals every controller pair shares are declared here: the master's and the slave's inputs
(:data:`MASTER_INPUTS`, :data:`SLAVE_INPUTS`), outputs (:data:`MASTER_OUTPUTS`,
:data:`SLAVE_OUTPUTS`) and states (:data:`MASTER_STATE`, :data:`SLAVE_STATE`). The master
state's ``theta`` group is always the parameter estimate ``theta_hat`` (logged as
``theta_0..5``), its ``xr`` group its reference position (logged as ``xr``); each state's
``own`` group is the controller's, which declares its use of it as a sub-layout
(:meth:`Layout.sub`).

Each controller module declares its packed parameters as one :class:`Layout` (its ``PARAMS``)
and packs them with :meth:`Layout.pack`. A choice among named options (an adaptation law, a
compensation, a switching function) is not a parameter: it is a mode, a module-level int the
step reads and the assembly binds per scenario (:mod:`bilateral.modes`), so every step keeps
the registered signature ``(t, state, inputs, params, dt, out, meas)`` with one float64
parameter array and pays for no choice it was not given.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..layouts import offsets

MASTER_INPUTS = (
    ("x", 3, "master task pose from home x_m [m, m, rad]"),
    ("xd", 3, "master task velocity xd_m [m/s, m/s, rad/s]"),
    ("q", 3, "master joint angles q_m [rad]"),
    ("qd", 3, "master joint velocities qd_m [rad/s]"),
    ("fh", 3, "operator force f_h [N, N, N m]"),
    ("xs", 3, "slave pose x_s, as received over the channel"),
    ("fe", 3, "environment force f_e, as received over the channel"),
)
MASTER_OUTPUTS = (
    ("fm", 3, "task wrench commanded f_m [N, N, N m]"),
    ("am", 3, "commanded task acceleration a_m, sent to the slave [m/s^2]"),
)
SLAVE_INPUTS = (
    ("x", 3, "slave task pose from home x_s [m, m, rad]"),
    ("xd", 3, "slave task velocity xd_s"),
    ("q", 3, "slave joint angles q_s [rad]"),
    ("qd", 3, "slave joint velocities qd_s [rad/s]"),
    ("fe", 3, "environment force f_e [N, N, N m]"),
    ("xm", 3, "master pose x_m, as received"),
    ("xdm", 3, "master velocity xd_m, as received"),
    ("am", 3, "master's commanded acceleration a_m, as received"),
)
SLAVE_OUTPUTS = (
    ("fs", 3, "task wrench commanded f_s [N, N, N m]"),
    ("S", 3, "sliding variable S [m/s] (zero for controllers without one)"),
)
MASTER_STATE = (
    ("theta", 6, "parameter estimate theta_hat [kg m^2] (logged)"),
    ("xr", 3, "reference position x_r [m] (logged)"),
    ("own", 7, "the controller's own use"),
)
SLAVE_STATE = (
    ("own", 8, "the controller's own use"),
)


class Layout:
    """A declared layout of a flat float64 vector: named groups laid end to end.

    Parameters
    ----------
    name : str
        What the vector is, for messages (``"master impedance parameters"``).
    groups : tuple of (str, int, str)
        ``(name, width, meaning with its unit)`` per group, in order; names are identifiers
        (they are the keywords of :meth:`pack`).
    base : int
        Offset of the first group in the vector (nonzero for a sub-layout, :meth:`sub`).

    Attributes
    ----------
    offset : dict of str to int
        Offset of each group in the vector.
    width : dict of str to int
        Width of each group.
    size : int
        Total width of the groups.
    """

    def __init__(self, name: str, groups, *, base: int = 0):
        self.name = name
        self.groups = tuple(groups)
        rel, self.size = offsets(self.groups)
        if len(rel) != len(self.groups):
            raise ParameterError(f"{name}: group names repeat in {[g[0] for g in self.groups]}; "
                                 "expected each name once")
        self.base = base
        self.offset = {k: base + v for k, v in rel.items()}
        self.width = {g[0]: g[1] for g in self.groups}

    def __repr__(self) -> str:
        return f"Layout({self.name!r}, {len(self.groups)} groups, size {self.size})"

    def slice(self, name: str) -> slice:
        """The entries of group ``name`` in the vector."""
        return slice(self.offset[name], self.offset[name] + self.width[name])

    def pack(self, **values) -> np.ndarray:
        """A float64 vector of :attr:`size` entries with each group's value, flattened row-major.

        Every group needs a value of exactly its width (a 3x3 matrix fills a group of 9).

        Raises
        ------
        ParameterError
            A group has no value, a value names no group, or a value has another width.
        """
        unknown = [k for k in values if k not in self.offset]
        if unknown:
            raise ParameterError(f"{self.name}: {unknown[0]!r} is not a group; expected one of "
                                 f"{', '.join(self.offset)}")
        missing = [k for k in self.offset if k not in values]
        if missing:
            raise ParameterError(f"{self.name}: no value for {missing[0]!r}; expected a value "
                                 "for every group")
        p = np.zeros(self.size)
        for key, value in values.items():
            arr = np.asarray(value, dtype=float)
            if arr.size != self.width[key]:
                raise ParameterError(f"{self.name}: {key} has {arr.size} values (shape "
                                     f"{arr.shape}); expected {self.width[key]}")
            start = self.offset[key] - self.base
            p[start:start + arr.size] = arr.ravel()
        return p

    def sub(self, group: str, name: str, groups) -> "Layout":
        """The layout ``groups`` of the entries of ``group`` (a controller's ``own`` state).

        Raises
        ------
        ParameterError
            ``groups`` need more entries than ``group`` has.
        """
        inner = Layout(name, groups, base=self.offset[group])
        if inner.size > self.width[group]:
            raise ParameterError(f"{name}: needs {inner.size} entries; expected at most "
                                 f"{self.width[group]} (the {self.name}'s {group!r})")
        return inner

    def describe(self) -> str:
        """The layout as a reST list: the entries, name and meaning of each group."""
        lines = [f"{self.name[0].upper()}{self.name[1:]} (float64, {self.size} entries):", ""]
        for key, width, meaning in self.groups:
            lines.append(f"- ``[{self.offset[key]}:{self.offset[key] + width}]`` ``{key}``: "
                         f"{meaning}")
        return "\n".join(lines) + "\n"


MASTER_IN = Layout("master controller inputs", MASTER_INPUTS)
MASTER_OUT = Layout("master controller outputs", MASTER_OUTPUTS)
SLAVE_IN = Layout("slave controller inputs", SLAVE_INPUTS)
SLAVE_OUT = Layout("slave controller outputs", SLAVE_OUTPUTS)
MASTER_STATE_LAYOUT = Layout("master controller state", MASTER_STATE)
SLAVE_STATE_LAYOUT = Layout("slave controller state", SLAVE_STATE)

_MI, N_MASTER_IN = MASTER_IN.offset, MASTER_IN.size
_MO, N_MASTER_OUT = MASTER_OUT.offset, MASTER_OUT.size
_SI, N_SLAVE_IN = SLAVE_IN.offset, SLAVE_IN.size
_SO, N_SLAVE_OUT = SLAVE_OUT.offset, SLAVE_OUT.size
_MS, N_MASTER_STATE = MASTER_STATE_LAYOUT.offset, MASTER_STATE_LAYOUT.size
_SS, N_SLAVE_STATE = SLAVE_STATE_LAYOUT.offset, SLAVE_STATE_LAYOUT.size

MASTER_IN_X, MASTER_IN_XD, MASTER_IN_Q, MASTER_IN_QD = _MI["x"], _MI["xd"], _MI["q"], _MI["qd"]
MASTER_IN_FH, MASTER_IN_XS, MASTER_IN_FE = _MI["fh"], _MI["xs"], _MI["fe"]
MASTER_OUT_FM, MASTER_OUT_AM = _MO["fm"], _MO["am"]
SLAVE_IN_X, SLAVE_IN_XD, SLAVE_IN_Q, SLAVE_IN_QD = _SI["x"], _SI["xd"], _SI["q"], _SI["qd"]
SLAVE_IN_FE, SLAVE_IN_XM, SLAVE_IN_XDM, SLAVE_IN_AM = _SI["fe"], _SI["xm"], _SI["xdm"], _SI["am"]
SLAVE_OUT_FS, SLAVE_OUT_S = _SO["fs"], _SO["S"]
MASTER_STATE_THETA, MASTER_STATE_XR, MASTER_STATE_OWN = _MS["theta"], _MS["xr"], _MS["own"]
SLAVE_STATE_OWN = _SS["own"]
N_THETA_LOGGED = MASTER_STATE_LAYOUT.width["theta"]



def with_layouts(doc: str | None, *layouts: Layout) -> str | None:
    """A module docstring followed by the description of each layout (``None`` stays ``None``,
    as under ``python -OO``), so that a module documents its layouts from their declaration."""
    if doc is None:
        return None
    return doc + "\n" + "\n".join(lay.describe() for lay in layouts)


__doc__ = with_layouts(__doc__, MASTER_IN, MASTER_OUT, SLAVE_IN, SLAVE_OUT, MASTER_STATE_LAYOUT,
                       SLAVE_STATE_LAYOUT)
