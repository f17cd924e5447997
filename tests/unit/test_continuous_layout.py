"""The continuous package is robot-free like planner.py, and its modules import each other one way only."""

from __future__ import annotations

import ast
from pathlib import Path

import ptp_tui.continuous

PACKAGE = Path(ptp_tui.continuous.__file__).parent
ORDER = ["motion", "usage", "through", "zone", "plan"]  # each module may import only those before it
ABOVE = {
    "ptp_tui.robot", "ptp_tui.robot_types", "ptp_tui.torque_safe", "ptp_tui.verify", "ptp_tui.urdf", "ptp_tui.api",
    "ptp_tui.cli",
}


def imported(path: Path) -> set[str]:
    """Every module an import statement in `path` names, at any depth of the file."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
    return names


def test_no_module_of_the_package_imports_the_robot_or_torque_layers():
    for path in PACKAGE.glob("*.py"):
        assert not imported(path) & ABOVE, path.name


def test_the_modules_import_each_other_in_one_direction():
    assert sorted(p.stem for p in PACKAGE.glob("*.py")) == sorted(ORDER + ["__init__"])
    for i, name in enumerate(ORDER):
        inside = {m.rsplit(".", 1)[1] for m in imported(PACKAGE / f"{name}.py") if m.startswith("ptp_tui.continuous.")}
        assert inside <= set(ORDER[:i]), name
        assert "ptp_tui.continuous" not in imported(PACKAGE / f"{name}.py"), name
