"""``bilateral list``: the built-in scenarios."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("list", help="list the built-in scenarios")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..scenario import builtin_names, load_scenario

    for name in builtin_names():
        print(f"{name:16s} {load_scenario(name).description}")
    return 0
