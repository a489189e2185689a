"""Every vignette runs top to bottom in a fresh kernel on the built-in defaults.

R-dependent parts of a vignette print a visible "skipped: ..." line where R or fda
is missing; this test checks that such a line is printed whenever it skipped, so
nothing is skipped silently.
"""

from __future__ import annotations

import pytest

from crosscheck.rbridge import r_status
from vignettes._run import VIGNETTE_DIR, VIGNETTES, execute

R_VIGNETTE = "validating_against_r.py"
R_VIGNETTES = (R_VIGNETTE, "porting_r_script.py")  # live R or recorded R outputs, announced


def _text_outputs(notebook) -> str:
    chunks = []
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream":
                chunks.append(output.get("text", ""))
            elif "data" in output:
                chunks.append(output["data"].get("text/plain", ""))
    return "\n".join(chunks)


def _warnings(notebook) -> list[str]:
    """stderr lines of the executed cells that carry a warning (the rendered page shows them)."""
    return [
        line
        for cell in notebook.cells
        for output in cell.get("outputs", [])
        if output.get("output_type") == "stream" and output.get("name") == "stderr"
        for line in output.get("text", "").splitlines()
        if "Warning" in line
    ]


def _images(notebook) -> int:
    return sum("image/png" in output.get("data", {}) for cell in notebook.cells for output in cell.get("outputs", []))


@pytest.mark.parametrize("name", VIGNETTES)
def test_vignette_runs(name):
    # no wall-clock limit here: timings belong to the benchmark, not to a test
    notebook, _ = execute(VIGNETTE_DIR / name)
    text = _text_outputs(notebook)
    assert "Traceback" not in text
    assert not _warnings(notebook), f"{name} shows warnings: {_warnings(notebook)}"
    assert _images(notebook) >= 1, f"{name} drew no figure"
    if name in R_VIGNETTES:
        live, why = r_status(require_fda=True)
        if live:
            assert "R is live here" in text
        else:  # the fixture path, announced
            assert "skipped: live R" in text, f"R is not usable here ({why}) but the vignette did not say so"


def test_r_vignette_announces_the_fixture_path(monkeypatch):
    """With live R switched off, the R vignette says so and still checks the recorded outputs."""
    monkeypatch.setenv("MOCAPFDA_VIGNETTE_R", "off")
    notebook, _ = execute(VIGNETTE_DIR / R_VIGNETTE)
    text = _text_outputs(notebook)
    assert "skipped: live R (MOCAPFDA_VIGNETTE_R=off was set)" in text
    assert "R is live here" not in text
    assert _images(notebook) >= 1


def test_r_vignette_runs_as_a_plain_script(tmp_path):
    """`python vignettes/validating_against_r.py` from the repository root works (no notebook kernel)."""
    import os
    import subprocess
    import sys

    root = VIGNETTE_DIR.parent
    env = dict(os.environ, MOCAPFDA_VIGNETTE_R="off", MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path))
    done = subprocess.run(
        [sys.executable, str(VIGNETTE_DIR / R_VIGNETTE)], cwd=root, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "skipped: live R (MOCAPFDA_VIGNETTE_R=off was set)" in done.stdout
    assert "PASSED" in done.stdout
