"""``bilateral list [--parts]``: the built-in scenarios, or every registered part."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("list", help="list the built-in scenarios (--parts: every registered "
                                    "part)")
    p.add_argument("--parts", action="store_true",
                   help="list every registered part (controller pairs, ...) with its tables "
                        "and documentation")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.parts:
        from ..parts import parts_text

        print(parts_text(), end="")
        return 0
    from ..scenario import builtin_names, load_scenario

    for name in builtin_names():
        print(f"{name:16s} {load_scenario(name).description}")
    return 0
