"""`mocapfda angles` / `curves` with the shipped Plug-in-Gait-class model on the real Vicon treadmill file."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mocapfda.cli import main
from mocapfda.io import read_recording

TREADMILL = Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"


def test_angles_by_name_with_measurements_from_the_file(tmp_path):
    out = tmp_path / "a"
    assert main(["angles", str(TREADMILL), "--model", "plug_in_gait_lower", "--out", str(out)]) == 0
    df = pd.read_csv(out / "angles.csv")
    rec = read_recording(TREADMILL)
    assert df["time"].iloc[0] == pytest.approx(rec.start_time)
    for ours, (pig, k) in {"hip_l.flexion": ("LHipAngles", 0), "knee_r.flexion": ("RKneeAngles", 0)}.items():
        rmse = np.sqrt(np.nanmean((df[ours].to_numpy() - rec.outputs[pig][:, k]) ** 2))
        assert rmse < 0.1, (ours, rmse)
    # a wider right knee on the command line moves the right knee centre, not the left
    wide = tmp_path / "w"
    argv = ["angles", str(TREADMILL), "--model", "plug_in_gait_lower", "--out", str(wide)]
    assert main([*argv, "--subject", "right_knee_width_mm=130"]) == 0
    dw = pd.read_csv(wide / "angles.csv")
    assert np.nanmax(np.abs(dw["knee_r.adduction"] - df["knee_r.adduction"])) > 1.0
    np.testing.assert_allclose(dw["knee_l.adduction"], df["knee_l.adduction"])


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("knee=100", "give KEY=MM with KEY one of"),
        ("right_knee_width_mm", "give KEY=MM"),
        ("right_knee_width_mm=wide", "'wide' is not a number of millimetres"),
        ("right_knee_width_mm=-3", "positive number of millimetres"),
    ],
)
def test_bad_subject_values_are_refused(tmp_path, capsys, value, message):
    argv = ["angles", str(TREADMILL), "--model", "plug_in_gait_lower", "--out", str(tmp_path / "x")]
    assert main([*argv, "--subject", value]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_curves_cut_each_side_and_label_unnamed_sessions(tmp_path, monkeypatch):
    import mocapfda.cli as cli

    labels: list[list[str]] = []
    real_save = cli.atomic_savefig

    def spy(fig, path, **kw):
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is not None:
                labels.append([t.get_text() for t in legend.get_texts()])
        return real_save(fig, path, **kw)

    monkeypatch.setattr(cli, "atomic_savefig", spy)
    out = tmp_path / "c"
    assert main(["curves", str(TREADMILL), "--model", "plug_in_gait_lower", "--out", str(out)]) == 0
    report = json.loads((out / "cycles.json").read_text())
    per_file = report["per_file"] if isinstance(report, dict) and "per_file" in report else report
    entry = per_file[0] if isinstance(per_file, list) else next(iter(per_file.values()))
    assert entry["cycles_found_by_side"] == {"left": 10, "right": 10}
    curves = pd.read_parquet(out / "curves.parquet")
    assert set(curves.joint) >= {"hip_l", "hip_r", "ankle_l", "foot_progress_r"}
    assert labels and all(label != "/" for group in labels for label in group)
    assert ["unlabelled"] in labels  # this run names neither subject nor session
