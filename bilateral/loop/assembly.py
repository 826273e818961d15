"""The loop assembled per combination of parts: one compiled, cached specialisation each.

:func:`compiled_loop` returns :func:`bilateral.loop.run.run_loop` compiled with a controller
pair's steps and a channel's kernels bound in (see :mod:`bilateral._specialise`);
:func:`compiled_batch` the batch kernel calling that loop. Both are built on first use and kept
for the process; numba's disk cache keeps their machine code between processes, under a name
that identifies the parts and, for a part defined outside the package, a hash of its source
file (numba's cache checks only the loop's own file).
"""

from __future__ import annotations

import hashlib
import inspect
import re
from pathlib import Path

from numba import njit

from .._specialise import respecialise
from ..channels import CHANNELS
from ..controllers import CONTROLLER_PAIRS
from . import run as _run

_PACKAGE = Path(__file__).resolve().parent.parent
_LOOPS: dict = {}
_BATCHES: dict = {}


def _source_tag(*funcs) -> str:
    """Empty for functions of this package (the package's source hash keys the cache folder),
    else a hash of the files that define them."""
    h = hashlib.sha1()
    outside = False
    for f in funcs:
        path = Path(inspect.getsourcefile(getattr(f, "py_func", f)) or "").resolve()
        if _PACKAGE not in path.parents:
            outside = True
            h.update(path.read_bytes() if path.is_file() else str(path).encode())
    return "_" + h.hexdigest()[:10] if outside else ""


def _ident(name: str) -> str:
    return re.sub(r"\W", "_", name)


def specialisation_name(pair, channel) -> str:
    """Identifier of the loop compiled for a controller pair and a channel (records)."""
    tag = _source_tag(pair.master_step, pair.slave_step, channel.send, channel.receive)
    return f"run_loop__{_ident(pair.name)}__{_ident(channel.name)}{tag}"


def _key(pair, channel) -> tuple:
    return (pair.name, pair.master_step, pair.slave_step, channel.name, channel.send,
            channel.receive)


def compiled_loop(pair, channel):
    """:func:`~bilateral.loop.run.run_loop` compiled for the controller pair ``pair`` and the
    channel ``channel`` (registry records)."""
    key = _key(pair, channel)
    loop = _LOOPS.get(key)
    if loop is None:
        loop = njit(cache=True)(respecialise(
            _run.run_loop, specialisation_name(pair, channel), master_step=pair.master_step,
            slave_step=pair.slave_step, channel_send=channel.send,
            channel_receive=channel.receive))
        _LOOPS[key] = loop
    return loop


def compiled_batch(pair, channel):
    """:func:`~bilateral.loop.run.run_batch` calling :func:`compiled_loop` of the parts."""
    key = _key(pair, channel)
    batch = _BATCHES.get(key)
    if batch is None:
        name = specialisation_name(pair, channel).replace("run_loop__", "run_batch__", 1)
        batch = njit(cache=True, parallel=True)(respecialise(
            _run.run_batch, name, run_loop=compiled_loop(pair, channel)))
        _BATCHES[key] = batch
    return batch


def loop_for(scenario):
    """The compiled loop of a validated scenario's parts."""
    return compiled_loop(CONTROLLER_PAIRS.get(scenario.controllers.kind),
                         CHANNELS.get(scenario.channel.kind))
