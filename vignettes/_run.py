"""Execute and render the vignettes.

The vignettes are jupytext "percent" scripts (``# %%`` cells) rather than ``.ipynb``
files: they diff and review like code, carry no stale outputs, and still open as
notebooks in Jupyter (with jupytext installed) or run as plain ``python`` scripts.

Usage::

    python -m vignettes.render --out build/vignettes      # execute and write HTML

Figures come back as inline PNG outputs (``vignettes._pages.show`` displays them in a kernel),
which the tests count against :data:`EXPECTED_FIGURES`.
"""

from __future__ import annotations

import time
from pathlib import Path

VIGNETTE_DIR = Path(__file__).resolve().parent

# reading order; the README links the same list
VIGNETTES = (
    "robot_arm.py",
    "robot_arm_seeds.py",
    "gait.py",
    "time_normalisation.py",
    "keeps_what_matters.py",
    "validating_against_r.py",
    "parity_harness.py",
    "skfda_to_r.py",
    "skfda_gcv.py",
    "from_c3d_files.py",
    "real_lab_data.py",
    "regression_and_permutation.py",
    "porting_r_script.py",
)

# figures each vignette draws (one PNG output per `show`n figure); the tests hold every run to it
EXPECTED_FIGURES = {
    "robot_arm.py": 5,
    "robot_arm_seeds.py": 1,
    "gait.py": 8,
    "time_normalisation.py": 2,
    "keeps_what_matters.py": 3,
    "validating_against_r.py": 4,
    "parity_harness.py": 2,
    "skfda_to_r.py": 3,
    "skfda_gcv.py": 1,
    "from_c3d_files.py": 3,
    "real_lab_data.py": 3,
    "regression_and_permutation.py": 2,
    "porting_r_script.py": 5,
}


def figure_count(notebook) -> int:
    """PNG outputs of an executed notebook (one per figure shown)."""
    return sum("image/png" in output.get("data", {}) for cell in notebook.cells for output in cell.get("outputs", []))


def vignette_paths() -> list[Path]:
    """The vignette files in reading order (all must exist)."""
    paths = [VIGNETTE_DIR / name for name in VIGNETTES]
    missing = [p.name for p in paths if not p.exists()]
    if missing:
        raise FileNotFoundError(f"vignettes listed in VIGNETTES but missing: {missing}")
    return paths


def execute(path: Path, timeout_s: float = 300.0):
    """Run one vignette top to bottom in a fresh kernel; return (notebook, seconds).

    The kernel starts in the repository root so ``import mocapfda`` and
    ``import crosscheck`` resolve to this checkout. A failing cell raises
    ``nbclient.exceptions.CellExecutionError`` carrying the traceback.
    """
    import jupytext
    import nbclient

    notebook = jupytext.read(path)
    root = VIGNETTE_DIR.parent
    client = nbclient.NotebookClient(
        notebook,
        timeout=timeout_s,
        kernel_name="python3",
        resources={"metadata": {"path": str(root)}},
    )
    start = time.perf_counter()
    client.execute()
    return notebook, time.perf_counter() - start
