"""`mocapfda gait`: the summary.json contract, figures, and error paths."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mocapfda.cli import main
from mocapfda.experiments.gait import run_gait

ARGS = ["gait", "--subjects", "1", "--sessions", "3", "--trials", "1", "--seed", "3", "--no-progress"]


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("gait")
    rc = main(ARGS + ["--out", str(out)])
    return rc, out


def test_exit_code_and_files(cli_run):
    rc, out = cli_run
    assert rc == 0
    for name in ("summary.json", "figure5_before.png", "figure6_after.png", "mean_sd_bands.png"):
        assert (out / name).is_file()
    for name in ("figure5_before.png", "figure6_after.png", "mean_sd_bands.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_summary_json_contract(cli_run):
    _, out = cli_run
    s = json.loads((out / "summary.json").read_text())
    names = [r["variable"] for r in s["rows"]]
    assert names == [f"{j}_{a}" for j in ("pelvis", "hip", "knee", "ankle", "foot") for a in "xyz"]
    for r in s["rows"]:
        for key in ("before", "after", "reduction_pct", "truth_rmse_before_deg", "truth_rmse_after_deg"):
            assert isinstance(r[key], float)
        assert r["before"] > 0 and r["after"] >= 0
        # one subject: the reduction is the plain percentage of the two variances
        assert r["reduction_pct"] == pytest.approx(100 * (r["before"] - r["after"]) / r["before"], rel=1e-9)
    assert s["mean_reduction_pct"] == pytest.approx(np.mean([r["reduction_pct"] for r in s["rows"]]), rel=1e-12)
    st = s["settings"]
    assert (st["n_subjects"], st["n_sessions"], st["n_trials"], st["seed"]) == (1, 3, 1, 3)
    assert (st["radius_cm"], st["n_components"], st["centering"]) == (2.0, 1, True)


def test_summary_matches_the_python_api(cli_run):
    _, out = cli_run
    s = json.loads((out / "summary.json").read_text())
    res = run_gait(n_subjects=1, n_sessions=3, n_trials=1, seed=3)
    for row, r in zip(res.rows, s["rows"]):
        assert r["before"] == pytest.approx(row.before, rel=1e-12)
        assert r["after"] == pytest.approx(row.after, rel=1e-12)


def test_prints_the_table_next_to_the_papers_numbers(tmp_path, capsys):
    rc = main(ARGS + ["--no-figures", "--out", str(tmp_path)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "knee_y" in text and "99.59" in text and "95.76" in text
    assert not (tmp_path / "figure5_before.png").exists()


def test_error_paths(tmp_path, capsys):
    rc = main(["gait", "--subjects", "1", "--sessions", "1", "--trials", "1", "--no-progress", "--out", str(tmp_path)])
    assert rc == 2
    assert "at least 2 sessions" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["gait", "--radius-cm", "-1", "--out", str(tmp_path)])
    assert "non-negative" in capsys.readouterr().err
    a_file = tmp_path / "f.txt"
    a_file.write_text("x")
    rc = main(ARGS + ["--out", str(a_file)])
    assert rc == 2
    assert "not a folder" in capsys.readouterr().err
