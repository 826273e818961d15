"""The machine code of a scenario's compiled loop, normalised, to compare two source trees
under any load.

    PYTHONPATH=BEFORE python bench/loop_asm.py --out before.txt [--scenario paper-fig4]
    PYTHONPATH=AFTER  python bench/loop_asm.py --out after.txt
    diff before.txt after.txt          # no output: the same instructions, so the same speed

A timing on a shared machine moves by more than a few per cent with the load of the minute;
the instructions of the loop do not. Two trees whose normalised code is equal run at the same
speed by construction, whatever the machine was doing when they were timed. The loop is
compiled into a fresh, temporary numba cache folder (numba cannot show the code of a loop it
loaded from its cache), so a run takes as long as a cold start. Symbol names, labels, constant
pool names and assembler directives are dropped: they differ between trees without changing an
instruction. Printed: the number of instruction lines, the number of calls and the most common
instructions. numba compiles for the processor it runs on, so compare files made on one
host. A benchmark tool, not a test.
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import sys
import tempfile

_SYMBOL = re.compile(r"_Z\w+|\.LBB\w+|\.LCPI\w+|\.Ltmp\w+|__main__\w*|run_loop\w*")


def normalised_asm(scenario_name: str) -> list[str]:
    """The instruction lines of the compiled loop of ``scenario_name``, symbols replaced by
    ``SYM``. Must run before numba has loaded the loop from a cache (see the module doc)."""
    import bilateral
    from bilateral.loop.assembly import loop_for
    from bilateral.simulate import pack_scenario

    scenario = bilateral.load_scenario(scenario_name)
    bilateral.simulate(scenario)
    loop = loop_for(scenario, pack_scenario(scenario).modes)
    asm = loop.inspect_asm(loop.signatures[0])
    lines = [line for line in asm.splitlines()
             if line.strip() and not line.strip().startswith((".", "#"))]
    return [_SYMBOL.sub("SYM", line) for line in lines]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper-fig4")
    parser.add_argument("--out", required=True, help="file for the normalised code")
    args = parser.parse_args()
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="loop_asm_")
    lines = normalised_asm(args.scenario)
    with open(args.out, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    ops = collections.Counter(line.split()[0] for line in lines if not line.endswith(":"))
    calls = sum(n for op, n in ops.items() if op.startswith("call"))
    print(f"{args.scenario}: {len(lines)} lines, {calls} calls; most common: "
          + ", ".join(f"{op} {n}" for op, n in ops.most_common(6)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
