"""A digest of a function's compiled code that depends on the code alone.

:func:`bilateral.loop.assembly._source_tag` names the cached loop of a part defined outside the
package after its code, so that a part redefined in the same file or in a notebook never picks
up another's loop. ``marshal.dumps`` of a code object is not fit for that: CPython's marshal
writes an object once and refers back to it only when the object has more than one reference
(``FLAG_REF``), so the bytes of the same code change with the reference counts of its names and
constants, that is with whatever else the process has imported or holds. The loop's name then
changed between runs and within one, and a warm cache missed. This digest reads the fields of
the code object (bytecode, names, constants, recursively into nested code) and writes each
constant by value, sets in sorted order (a ``frozenset``'s iteration order follows the string
hash seed of the process).
"""

from __future__ import annotations

import hashlib
import types


def _constant_text(c) -> str:
    if isinstance(c, types.CodeType):
        return "code:" + code_digest(c)
    if isinstance(c, tuple):
        return "(" + ",".join(_constant_text(x) for x in c) + ")"
    if isinstance(c, frozenset):
        return "frozenset(" + ",".join(sorted(_constant_text(x) for x in c)) + ")"
    return f"{type(c).__name__}:{c!r}"


def code_digest(code: types.CodeType) -> str:
    """SHA-1 (hex) of a code object's bytecode, argument counts, flags, names and constants
    (nested code objects by their own digest): equal for equal code in any process."""
    h = hashlib.sha1()
    h.update(code.co_code)
    h.update(repr((code.co_argcount, code.co_posonlyargcount, code.co_kwonlyargcount,
                   code.co_flags, code.co_names, code.co_varnames, code.co_freevars,
                   code.co_cellvars)).encode())
    h.update("|".join(_constant_text(c) for c in code.co_consts).encode())
    return h.hexdigest()
