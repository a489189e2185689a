"""Every vignette runs top to bottom in a fresh kernel on the built-in defaults.

R-dependent parts of a vignette print a visible "skipped: ..." line where R or fda
is missing; this test checks that such a line is printed whenever it skipped, so
nothing is skipped silently.
"""

from __future__ import annotations

import pytest

from crosscheck.rbridge import r_status
from vignettes._pages import TAKE_HOME
from vignettes._run import EXPECTED_FIGURES, VIGNETTE_DIR, VIGNETTES, execute, figure_count

_EXECUTED: dict[str, object] = {}


def executed(name: str):
    """Each vignette is executed once per test session: the run test checks it, the site test renders it."""
    if name not in _EXECUTED:
        _EXECUTED[name] = execute(VIGNETTE_DIR / name)[0]
    return _EXECUTED[name]


R_VIGNETTE = "validating_against_r.py"
PARITY_VIGNETTE = "parity_harness.py"
R_VIGNETTES = (R_VIGNETTE, PARITY_VIGNETTE, "porting_r_script.py")  # live R or recorded R outputs, announced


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


@pytest.mark.parametrize("name", VIGNETTES)
def test_vignette_runs(name):
    # no wall-clock limit here: timings belong to the benchmark, not to a test
    notebook = executed(name)
    text = _text_outputs(notebook)
    assert "Traceback" not in text
    assert not _warnings(notebook), f"{name} shows warnings: {_warnings(notebook)}"
    assert figure_count(notebook) == EXPECTED_FIGURES[name], f"{name}: {figure_count(notebook)} figures shown"
    assert "Figure(" not in text, f"{name} printed a figure's repr instead of drawing it"
    assert text.count(f"| {TAKE_HOME}") == 1, f"{name} needs one take-home box"
    if name in R_VIGNETTES:
        live, why = r_status(require_fda=True)
        if live:
            assert "R is live here" in text
        else:  # the fixture path, announced
            assert "skipped: live R" in text, f"R is not usable here ({why}) but the vignette did not say so"


@pytest.mark.parametrize("name", (R_VIGNETTE, PARITY_VIGNETTE))
def test_r_vignette_announces_the_fixture_path(monkeypatch, name):
    """With live R switched off, each R page says so and still checks the recorded outputs."""
    monkeypatch.setenv("MOCAPFDA_VIGNETTE_R", "off")
    notebook, _ = execute(VIGNETTE_DIR / name)
    text = _text_outputs(notebook)
    assert "skipped: live R (MOCAPFDA_VIGNETTE_R=off was set)" in text
    assert "R is live here" not in text
    assert figure_count(notebook) == EXPECTED_FIGURES[name]
    if name == PARITY_VIGNETTE:  # the recorded R outputs are compared, not merely shown
        assert "PASSED:" in text and "FAILED" not in text


def test_r_vignette_runs_as_a_plain_script(tmp_path):
    """`python vignettes/validating_against_r.py` from the repository root works (no notebook kernel)."""
    import os
    import subprocess
    import sys

    root = VIGNETTE_DIR.parent
    figures = tmp_path / "figures"
    env = dict(
        os.environ,
        MOCAPFDA_VIGNETTE_R="off",
        MPLBACKEND="Agg",
        MPLCONFIGDIR=str(tmp_path),
        MOCAPFDA_FIGURES_DIR=str(figures),
    )
    done = subprocess.run(
        [sys.executable, str(VIGNETTE_DIR / R_VIGNETTE)], cwd=root, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "skipped: live R (MOCAPFDA_VIGNETTE_R=off was set)" in done.stdout
    assert done.stdout.count("answer:") >= 4  # each section's question answered with its number
    assert f"| {TAKE_HOME}" in done.stdout
    # under Agg a plain run cannot show its figures: every one is saved, as PNG files that open
    saved = sorted(figures.glob("validating_against_r_*.png"))
    assert len(saved) == EXPECTED_FIGURES[R_VIGNETTE], [p.name for p in saved]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in saved)
    assert "UserWarning" not in done.stderr  # e.g. Agg's "cannot show the figure"


def test_site(tmp_path):
    """python -m vignettes.render's site: one page per vignette, its figures inline, and an index linking them."""
    from vignettes.render import INDEX, write_site

    pages = write_site({name: executed(name) for name in VIGNETTES}, tmp_path)
    assert [p.name for p in pages] == [name.replace(".py", ".html") for name in VIGNETTES] + [INDEX]
    index = (tmp_path / INDEX).read_text(encoding="utf-8")
    for name in VIGNETTES:
        page = (tmp_path / name.replace(".py", ".html")).read_text(encoding="utf-8")
        assert page.count('src="data:image/png;base64,') == EXPECTED_FIGURES[name], name  # the CSS has one more
        assert TAKE_HOME in page
        assert f'href="{name.replace(".py", ".html")}"' in index


def test_show_and_take_home_outside_a_kernel(tmp_path, monkeypatch, capsys):
    """Outside a kernel show() saves numbered PNGs where MOCAPFDA_FIGURES_DIR says, closes them, keeps the backend."""
    import matplotlib
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    from vignettes import _pages

    monkeypatch.setenv(_pages.FIGURES_ENV, str(tmp_path))
    backend = matplotlib.get_backend()
    plt.subplots()  # a pyplot figure: show() without an argument takes every open one
    _pages.show()
    _pages.show(Figure())  # a figure pyplot does not manage (as mocapfda.rfda's plots return)
    saved = sorted(tmp_path.glob("*.png"))
    assert len(saved) == 2 and saved[0].name < saved[1].name
    assert plt.get_fignums() == []
    assert matplotlib.get_backend() == backend
    _pages.take_home("4.2 % [1.0, 7.4]")
    out = capsys.readouterr().out
    assert out.count("saved:") == 2 and f"| {TAKE_HOME}" in out and "4.2 % [1.0, 7.4]" in out


def test_show_and_take_home_refuse_bad_input():
    from vignettes import _pages

    with pytest.raises(TypeError, match="matplotlib Figure"):
        _pages.show("figure.png")
    with pytest.raises(ValueError, match="needs the message"):
        _pages.take_home("  ")


def test_shared_cache_recomputes_bad_files_and_serves_good_ones(tmp_path, monkeypatch):
    """vignettes._shared: a garbled cache file is recomputed; a good one is served without simulating again."""
    import dataclasses

    import numpy as np

    from mocapfda.experiments.robot_arm import robot_arm_session_curves
    from vignettes import _shared

    monkeypatch.setenv(_shared.CACHE_ENV, str(tmp_path))
    key = _shared.cache_key("robot_arm", 1.0, 2, 3)
    (tmp_path / f"robot_arm_{key}.npz").write_bytes(b"not an npz file")
    first = _shared.robot_arm_curves(1.0, n_sessions=2, seed=3)
    direct = robot_arm_session_curves(1.0, n_sessions=2, seed=3)

    def no_simulation(*args, **kwargs):
        raise AssertionError("the cache was not used")

    monkeypatch.setattr(_shared, "robot_arm_session_curves", no_simulation)
    second = _shared.robot_arm_curves(1.0, n_sessions=2, seed=3)
    for field in dataclasses.fields(direct):
        assert np.array_equal(getattr(first, field.name), getattr(direct, field.name)), field.name
        assert np.array_equal(getattr(second, field.name), getattr(direct, field.name)), field.name
    assert _shared.cache_key("robot_arm", 1.0, 2, 3) != _shared.cache_key("robot_arm", 1.0, 2, 4)
