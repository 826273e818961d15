"""Regenerating docs/performance.md (``make bench``) keeps the sections that other benchmarks
measured (bench/page_sections.py)."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))

from page_sections import carry_over, sections  # noqa: E402

OLD = """# Page

intro

## A

old a

## B

measured by bench/b.py

```
## not a heading (inside a fence)
```

## C

old c

## D

measured by bench/d.py
"""

NEW = """# Page

new intro

## A

new a

## C

new c
"""


def test_sections_split_at_headings_outside_fences():
    heads = [h for h, _ in sections(OLD)]
    assert heads == ["", "A", "B", "C", "D"]


def test_missing_sections_are_kept_in_place_and_generated_ones_replaced():
    out = carry_over(OLD, NEW)
    assert [h for h, _ in sections(out)] == ["", "A", "B", "C", "D"]
    blocks = dict(sections(out))
    assert "new a" in blocks["A"] and "old a" not in out
    assert "new c" in blocks["C"] and "old c" not in out
    assert "new intro" in blocks[""] and "intro\n" not in blocks[""].replace("new intro", "")
    assert "measured by bench/b.py" in blocks["B"] and "## not a heading" in blocks["B"]
    assert "measured by bench/d.py" in blocks["D"]


def test_the_real_page_loses_no_section():
    page = (ROOT / "docs" / "performance.md").read_text(encoding="utf-8")
    heads = [h for h, _ in sections(page)]
    out = carry_over(page, "# Performance\n\n## Headline\n\nregenerated\n")
    assert [h for h, _ in sections(out)] == heads
    assert dict(sections(out))["Headline"].strip().endswith("regenerated")
