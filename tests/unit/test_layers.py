"""The package's import graph (read with ast, lazy imports inside functions included) has no circle and
never imports from a lower layer up; `import ptp_tui.cli` loads no pinocchio, polars or textual.

The layers are those of docs/architecture.md. Edges that today's code still has while others move it
are listed in KNOWN_UPWARD and KNOWN_CIRCLES, so any new violation fails; remove an entry when its edge goes.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "ptp_tui"

# Lowest first; a module may import from its own layer and those below it, never from a higher one.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("base", ("ptp_tui", "errors", "names", "json_text", "progress", "atomic", "config", "summaries", "report")),
    ("core math", ("profile", "planner", "motion", "continuous")),
    ("robot", ("robot", "robot_types", "robot_path", "robot_folder", "urdf", "dynamics", "rnea", "limits", "waypoints",
               "robot_check", "robot_init")),
    ("verify", ("verify_chunks", "verify", "torque_safe", "torque_fastest", "verify_text")),
    ("pipeline/dataset", ("options", "pipeline", "api", "results", "dataset", "dataset_read", "recheck", "consistency")),
    ("batch/export", ("batch", "export")),
    ("cli/tui", ("cli", "cli_errors", "cli_values", "__main__", "robot_cli", "export_commands", "tui")),
)

# Upward edges allowed while a file is being reshaped (none today).
KNOWN_UPWARD: set[tuple[str, str]] = set()
# Import circles allowed (each as its set of modules), same reason (none today).
KNOWN_CIRCLES: set[frozenset[str]] = set()


def module_name(path: Path) -> str:
    """ptp_tui/tui/app.py -> tui.app; ptp_tui/__init__.py -> ptp_tui."""
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts) or "ptp_tui"


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imported(path: Path) -> set[str]:
    """The package modules `path` imports anywhere in it, as module_name gives them."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        found |= {own(n) for n in names if n == "ptp_tui" or n.startswith("ptp_tui.")} - {None}
    return found


def own(name: str) -> str | None:
    """The package module a dotted import name refers to (None for a name inside a module)."""
    short = name.removeprefix("ptp_tui.") if name != "ptp_tui" else "ptp_tui"
    return short if short in MODULES else None


GRAPH = {name: imported(path) - {name} for name, path in MODULES.items()}


def layer(module: str) -> int:
    """The index of module's layer, by its top-level name (tui.app is in tui's layer)."""
    top = module.split(".")[0]
    for index, (_, members) in enumerate(LAYERS):
        if top in members:
            return index
    raise AssertionError(f"ptp_tui/{module}: in no layer of tests/unit/test_layers.py; add it where it belongs")


def circles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = set()
            while not part or part_top != v:
                part_top = stack.pop()
                part.add(part_top)
            if len(part) > 1:
                found.append(frozenset(part))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def upward(graph: dict[str, set[str]]) -> set[tuple[str, str]]:
    """Edges (importer, imported) from a lower layer to a higher one."""
    return {(a, b) for a, targets in graph.items() for b in targets if layer(a) < layer(b)}


def test_every_module_has_a_layer() -> None:
    for name in MODULES:
        layer(name)


def test_no_import_from_a_lower_layer_up() -> None:
    new = sorted(upward(GRAPH) - KNOWN_UPWARD)
    assert not new, "imports from a lower layer up: " + ", ".join(f"{a} -> {b}" for a, b in new)


def test_no_new_import_circle() -> None:
    new = [sorted(c) for c in circles(GRAPH) if c not in KNOWN_CIRCLES]
    assert not new, f"import circles: {new}"


def test_known_exceptions_still_exist() -> None:
    """An exception whose edge is gone is removed from the lists, so they stay a true account."""
    gone_edges = sorted(KNOWN_UPWARD - upward(GRAPH))
    gone_circles = [sorted(c) for c in KNOWN_CIRCLES - set(circles(GRAPH))]
    assert not gone_edges and not gone_circles, f"fixed, remove from tests/unit/test_layers.py: {gone_edges} {gone_circles}"


@pytest.mark.parametrize(
    ("graph", "expected"),
    [
        ({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}, [frozenset("abc")]),
        ({"a": {"b"}, "b": set(), "c": {"b"}}, []),
        ({"a": {"b"}, "b": {"a"}, "c": {"d"}, "d": {"c"}}, [frozenset("ab"), frozenset("cd")]),
    ],
)
def test_circles_finds_each_circle(graph: dict[str, set[str]], expected: list[frozenset[str]]) -> None:
    assert sorted(circles(graph), key=sorted) == expected


def test_upward_edges_are_found() -> None:
    assert upward({"profile": {"cli"}, "cli": {"profile"}}) == {("profile", "cli")}


def test_the_robot_types_import_no_reader() -> None:
    """robot_types.py imports no other package module but errors, so the readers and the rest can all take it."""
    assert GRAPH["robot_types"] <= {"errors"}


def loaded_after(statement: str) -> list[str]:
    """The heavy libraries a fresh interpreter has loaded after running `statement`."""
    code = (
        f"import sys\n{statement}\n"
        "heavy = ('pinocchio', 'polars', 'textual', 'numpy', 'plotext', 'hypothesis')\n"
        "print(' '.join(sorted({m.split('.')[0] for m in sys.modules} & set(heavy))))\n"
    )
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()


def test_cli_import_loads_no_heavy_library() -> None:
    """`ptp --help` stays fast: importing the CLI loads no pinocchio, polars, textual, numpy or plotext."""
    assert loaded_after("import ptp_tui.cli") == []


def test_a_tabulated_robot_loads_no_pinocchio() -> None:
    """pinocchio is imported for robots with a URDF only, so planning on a tabulated robot starts fast."""
    assert loaded_after("from ptp_tui.robot_folder import load_robot; load_robot('paper6')") == ["numpy"]


def test_the_architecture_doc_names_every_layer_member() -> None:
    """docs/architecture.md's module map stays true: each row lists its layer's members, in the same layer."""
    doc = (PACKAGE.parent / "docs" / "architecture.md").read_text(encoding="utf-8")
    rows = {line.split("|")[1].strip(): line.split("|")[2] for line in doc.splitlines() if line.count("|") >= 4}
    for name, members in LAYERS:
        row = rows[name.replace("/", " / ")]
        missing = [m for m in members if m not in ("ptp_tui", "batch", "dataset") and f"`{m}" not in row]
        assert not missing, f"docs/architecture.md, layer {name}: add {missing}"
