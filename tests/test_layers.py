"""The house's layers, read from the source: no import circle between rooms, no arrow back up.

A room is a top-level module or subpackage of mocapfda (``mocapfda.sessions``, ``mocapfda.rfda``,
``mocapfda.experiments``, ...). Imports inside functions count too: a lazy import is still an arrow.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "mocapfda"

#: The orchestration layer: parses, calls the library and reports; nothing below may import it.
TOP = ("mocapfda.cli", "mocapfda.commands", "mocapfda.experiments", "mocapfda.__main__")
#: What the simulations may use: markers and truth are made from geometry, written as recordings.
SIMULATE_MAY_USE = ("mocapfda.simulate", "mocapfda._seeds", "mocapfda._validate", "mocapfda.io", "mocapfda.angles",
                    "mocapfda.frames")  # fmt: skip


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Every mocapfda name a module imports (``from a import b`` gives ``a`` and ``a.b``)."""
    mod = _module_name(path)
    package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names)
    return {n for n in out if n == "mocapfda" or n.startswith("mocapfda.")}


def _room(name: str) -> str:
    return ".".join(name.split(".")[:2])


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    """module -> the mocapfda modules and packages it imports."""
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    return {m: {n for n in _imports(p) if n in modules and n != m} for m, p in modules.items()}


def _circle(rooms: dict[str, set[str]]) -> list[str] | None:
    """One import circle of a room graph (depth-first search), or None."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(room: str) -> list[str] | None:
        state[room] = 1
        path.append(room)
        for nxt in sorted(rooms.get(room, ())):
            if state.get(nxt) == 1:
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        path.pop()
        state[room] = 2
        return None

    for room in sorted(rooms):
        if room not in state and (found := visit(room)):
            return found
    return None


def _rooms(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    rooms: dict[str, set[str]] = {}
    for mod, targets in graph.items():
        if mod == "mocapfda":  # the package's front door re-exports from every room
            continue
        rooms.setdefault(_room(mod), set()).update(
            _room(t) for t in targets if t != "mocapfda" and _room(t) != _room(mod)
        )
    return rooms


def test_the_rooms_import_each_other_without_a_circle(graph):
    circle = _circle(_rooms(graph))
    assert circle is None, "import circle: " + " -> ".join(circle or [])


def test_the_library_never_imports_the_commands_or_the_experiments(graph):
    upward = sorted(
        (mod, t)
        for mod, targets in graph.items()
        if mod != "mocapfda" and not mod.startswith(TOP)
        for t in targets
        if t.startswith(TOP)
    )
    assert upward == [], f"library modules import the CLI or the experiments: {upward}"


def test_the_simulations_only_make_markers_and_truth(graph):
    measuring = sorted(
        (mod, t)
        for mod, targets in graph.items()
        if mod.startswith("mocapfda.simulate")
        for t in targets
        if t != "mocapfda" and not t.startswith(SIMULATE_MAY_USE)
    )
    assert measuring == [], f"simulate/ uses the measuring pipeline (that belongs in experiments/): {measuring}"


def test_the_checks_see_a_circle_and_lazy_imports():
    assert _circle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == ["a", "b", "c", "a"]
    assert _circle({"a": {"b"}, "b": {"c"}, "d": {"a", "c"}}) is None
    # scale imports the sessions room only inside functions: the reader still sees it
    assert "mocapfda.sessions" in _imports(ROOT / "mocapfda" / "scale.py")
