"""Each vignette's two imports of its page helpers (package and plain-script) bring the same names.

A plain ``python vignettes/NAME.py`` takes the fallback branch; a name missing there is a NameError
only at the end of a long run (validating_against_r lost its take-home box that way).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

VIGNETTES = sorted((Path(__file__).resolve().parents[1] / "vignettes").glob("[!_]*.py"))


@pytest.mark.parametrize("path", [p for p in VIGNETTES if p.name not in ("render.py",)], ids=lambda p: p.name)
def test_both_imports_of_the_page_helpers_bring_every_name_used(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    imported: dict[str, set[str]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module in ("vignettes._pages", "_pages"):
            imported.setdefault(node.module, set()).update(a.name for a in node.names)
    if not imported:
        pytest.skip("this vignette does not use the page helpers")
    used = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} & {"show", "take_home"}
    assert imported.get("vignettes._pages", set()) >= used, "the package import lacks a name the page uses"
    assert imported.get("_pages", set()) >= used, "the plain-script fallback lacks a name the page uses"
