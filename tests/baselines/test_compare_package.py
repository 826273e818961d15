"""The layout of :mod:`bilateral.compare`: its public names, and one module that asks the
scenario schema about controllers."""

import ast
from pathlib import Path

import bilateral.compare as compare_pkg
from bilateral.scenario import CONTROLLER_KINDS, ControllersSpec

PUBLIC = ("DEFAULT_UNCERTAINTIES", "METRICS", "compare", "comparison_csv", "comparison_markdown",
          "comparison_metrics", "fig5_comparison", "parse_controllers", "parse_uncertainties",
          "plot_fig5", "plot_overlay", "run_comparison", "target_error_response", "verdicts",
          "with_controller")
"""Every public name of the single-module ``bilateral/compare.py`` this package replaced."""


def test_public_names_of_the_former_module_are_importable():
    for name in PUBLIC:
        assert name in compare_pkg.__all__, name
        assert getattr(compare_pkg, name) is not None


def test_controller_kinds_and_tables_come_from_the_scenario_schema():
    assert compare_pkg.controller_kinds() == tuple(CONTROLLER_KINDS)
    assert compare_pkg.tables_read_by("model-based") == ControllersSpec.reads("model-based")
    assert "kind" not in compare_pkg.controller_tables()


def test_only_kinds_module_imports_the_controller_schema():
    """The controller kinds will come from a registry: one module to change."""
    names = {"CONTROLLER_KINDS", "ControllersSpec"}
    root = Path(compare_pkg.__file__).parent
    users = []
    for path in sorted(root.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and names & {a.name for a in node.names}:
                users.append(path.name)
            elif isinstance(node, ast.Name) and node.id in names:
                users.append(path.name)
    assert set(users) == {"kinds.py"}
