"""The sections of docs/performance.md that ``bench/run_all.py`` does not measure itself.

Some sections of the page come from benchmarks of their own (``bench/chain_loop.py``,
``bench/tdpa.py``, ``bench/contact_speed.py``, ``bench/world_tick.py``, ...; each section names
its command), run when their part changed. ``run_all.py`` regenerates the rest of the page;
:func:`carry_over` keeps every section of the old page whose heading the new one lacks, each
after the section it followed before, so that regenerating the page never drops a measurement.
"""

from __future__ import annotations


def sections(text: str) -> list[tuple[str, str]]:
    """``(heading, block)`` pairs of a markdown page split at its ``## `` headings; the text
    before the first heading has the heading ``""``."""
    out: list[tuple[str, list[str]]] = [("", [])]
    fence = False
    for line in text.splitlines():
        if line.startswith("```"):
            fence = not fence
        if line.startswith("## ") and not fence:
            out.append((line[3:].strip(), []))
        out[-1][1].append(line)
    return [(h, "\n".join(lines)) for h, lines in out]


def carry_over(old: str, new: str) -> str:
    """``new`` with every ``## `` section of ``old`` that ``new`` has no heading for, placed
    after the section it followed in ``old`` (or at the end if that one is gone too)."""
    new_s = sections(new)
    have = {h for h, _ in new_s}
    order = [h for h, _ in new_s]
    blocks = dict(new_s)
    after = ""
    for heading, block in sections(old):
        if heading not in have:
            at = order.index(after) + 1 if after in order else len(order)
            order.insert(at, heading)
            blocks[heading] = block
            have.add(heading)
        after = heading
    return "\n".join(blocks[h].rstrip("\n") + "\n" for h in order).rstrip("\n")
