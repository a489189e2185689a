"""Results over seeds: the shared interval helper and the experiments' --seeds K."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import stats

from mocapfda.cli import main
from mocapfda.experiments import _report
from mocapfda.experiments import gait as gait_experiment
from mocapfda.experiments import robot_arm as robot_experiment


def test_interval_is_students_t_interval_of_the_mean():
    x = np.random.default_rng(4).normal(10.0, 2.0, 12)
    iv = _report.interval_95(x)
    low, high = stats.t.interval(0.95, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
    assert (iv.mean, iv.low, iv.high, iv.n) == pytest.approx((x.mean(), low, high, 12))
    assert iv.sd == pytest.approx(np.std(x, ddof=1))
    one = _report.interval_95([3.0])
    assert one.n == 1 and np.isnan(one.low) and one.format() == "3.00"
    with pytest.raises(ValueError, match="non-finite"):
        _report.interval_95([1.0, float("nan")])
    with pytest.raises(ValueError, match="at least one seed"):
        _report.interval_95([])
    with pytest.raises(ValueError, match="number of seeds"):
        _report.seed_range(0, 0)


def test_readings_cover_the_papers_ambiguities():
    rs = _report.readings(2)
    assert [(r.n_components, r.centering, r.keep) for r in rs] == [
        (2, True, "dominant"),
        (2, False, "dominant"),
        (2, True, "minor"),
        (2, False, "minor"),
        (0, True, "dominant"),
    ]
    assert [r.is_paper for r in rs] == [True, False, False, False, False]
    assert "equation 17" in _report.EQ17_NOTE and "minor" in _report.EQ17_NOTE


def test_robot_arm_over_seeds_matches_single_seed_runs():
    seeds = (2, 5)
    rows, records = robot_experiment.seeds_robot_arm(radii=(1.0,), seeds=seeds, n_sessions=4, noise_mm=0.0)
    paper = [r for r in records if r["paper"]]
    for seed, rec in zip(seeds, paper):
        single = robot_experiment.run_robot_arm(radii=(1.0,), n_sessions=4, seed=seed, noise_mm=0.0).rows[0]
        assert rec["reduction_pct"] == pytest.approx(single.reduction_pct, rel=1e-12)
        assert rec["truth_after_deg"] == pytest.approx(single.truth_after_deg, rel=1e-12)
    row = rows[0]
    assert row["paper"] and row["seeds"] == list(seeds)
    assert row["reduction_pct"].mean == pytest.approx(np.mean([r["reduction_pct"] for r in paper]))
    # mean only replaces every session by their mean: the reading with the smallest variation left
    by_reading = {r["reading"]: r["after_deg"].mean for r in rows}
    assert min(by_reading, key=by_reading.get) == "mean only (L=0, centred)"


def test_robot_arm_cli_seeds_writes_the_same_numbers_to_json_and_markdown(tmp_path, capsys):
    out = tmp_path / "ra"
    argv = ["robot-arm", "--radius-cm", "1", "--sessions", "4", "--noise-mm", "0", "--seeds", "3", "--out", str(out)]
    assert main(argv) == 0
    data = json.loads((out / "summary.json").read_text())
    over = data["over_seeds"]
    assert over["seeds"] == [0, 1, 2] and "equation 17" in over["note"]
    md = (out / "seeds.md").read_text()
    assert "mocapfda robot-arm --seeds 3" in md and "--sessions 4" in md
    printed = capsys.readouterr().out
    for row in over["rows"]:
        red = row["reduction_pct"]
        assert red["n_seeds"] == 3 and red["ci95_low"] < red["mean"] < red["ci95_high"]
        cell = f"{red['mean']:.1f} [{red['ci95_low']:.1f}, {red['ci95_high']:.1f}]"
        assert f"| {row['reading']} |" in md and cell in md
        assert cell in printed


def test_gait_cli_seeds(tmp_path, capsys):
    out = tmp_path / "g"
    argv = [
        "gait",
        "--subjects",
        "1",
        "--sessions",
        "4",
        "--trials",
        "1",
        "--seeds",
        "2",
        "--no-figures",
        "--no-progress",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    data = json.loads((out / "summary.json").read_text())
    rows = data["over_seeds"]["rows"]
    mean_rows = [r for r in rows if r["variable"] == "mean"]
    assert [r["paper"] for r in mean_rows] == [True, False, False, False, False]
    # the seed of the main run contributes the same numbers as the main table
    paper_mean = mean_rows[0]["reduction_pct"]
    assert paper_mean["n_seeds"] == 2
    per_seed, _ = gait_experiment.seeds_gait((0,), 1, 4, 1)
    first = [r for r in per_seed if r["paper"] and r["variable"] == "mean"][0]
    assert first["reduction_pct"].mean == pytest.approx(data["mean_reduction_pct"], rel=1e-12)
    assert len([r for r in rows if r["paper"]]) == 16  # 15 variables and their mean
    assert "mocapfda gait --seeds 2" in (out / "seeds.md").read_text()
    assert "equation 17" in capsys.readouterr().out
