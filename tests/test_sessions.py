"""The sessions pipeline: recordings -> angles -> cycles -> session curves, on real and simulated data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mocapfda.io import Recording, read_c3d
from mocapfda.model import ModelError, load_model, read_model
from mocapfda.sessions import (
    COLUMNS,
    SESSION_CYCLE,
    curves_to_fdatagrid,
    process_file,
    process_recording,
    read_curves,
    recording_angles,
    session_curves,
    write_curves,
)

HERE = Path(__file__).parent
TREADMILL = HERE / "data" / "real" / "treadmill_events.c3d"
KNEE_MODEL = HERE / "data" / "models" / "treadmill_knee.toml"


def _robot_recordings(n_sessions=2, frames=1200, seed=0):
    from mocapfda.simulate.robot_arm import MARKER_NAMES, simulate_robot_arm

    sim = simulate_robot_arm(n_sessions=n_sessions, radius_m=0.01, noise_mm=0.05, seed=seed)
    recs = [
        Recording({m: sim.markers[s, :frames, k] for k, m in enumerate(MARKER_NAMES)}, rate=sim.fs, source=f"sim{s}")
        for s in range(n_sessions)
    ]
    return sim, recs


def test_treadmill_knee_matches_plug_in_gait():
    """Our knee angles from Plug-in-Gait's own segment axes equal its RKneeAngles (float32 storage)."""
    rec = read_c3d(TREADMILL)
    angles = recording_angles(rec, read_model(KNEE_MODEL))
    pig = rec.outputs["RKneeAngles"]
    ours = angles[["knee_r.flexion", "knee_r.adduction", "knee_r.rotation"]].to_numpy()
    assert np.nanmax(np.abs(ours - pig)) < 1e-3
    assert 60 < np.nanmax(ours[:, 0]) < 80  # swing-phase peak knee flexion


def test_treadmill_cycles_from_file_events():
    rec = read_c3d(TREADMILL)
    table, report = process_file(TREADMILL, read_model(KNEE_MODEL), subject="S1", session="1", trial="walk")
    strikes = rec.event_frames("Foot Strike", "Right")
    assert report["cycles_found"] == len(strikes) - 1 == 10
    assert report["cycles_kept"] == {"knee_r": 10} and report["dropped"] == []
    assert list(table.columns) == list(COLUMNS)
    assert set(table["cycle"]) == set(range(10)) and len(table) == 10 * 3 * 101
    first = table[(table.cycle == 0) & (table.angle == "flexion")]["value"].to_numpy()
    flex = rec.outputs["RKneeAngles"][:, 0]
    assert first[0] == pytest.approx(flex[round(strikes[0])], abs=1e-3)  # 0 % is the strike frame


def test_a_cycle_touching_a_gap_is_dropped_and_counted():
    rec = read_c3d(TREADMILL)
    markers = dict(rec.markers)
    gap = markers["RTIA"].copy()
    # a 0.3 s gap (too long to fill) inside the third cycle
    lo = int(rec.event_frames("Foot Strike", "Right")[2]) + 20
    gap[lo : lo + 30] = np.nan
    markers["RTIA"] = gap
    res = process_recording(rec.with_markers(markers), read_model(KNEE_MODEL))
    assert res.report["cycles_kept"] == {"knee_r": 9}
    assert res.report["dropped"][0]["cycle"] == 2
    assert res.report["gaps_left"]["RTIA"] == [[lo, 30]]
    tab = res.table("S", "1", "t")
    assert 2 not in set(tab["cycle"]) and not tab["value"].isna().any()
    # a short gap is filled and costs nothing
    gap[lo + 5 : lo + 30] = rec.markers["RTIA"][lo + 5 : lo + 30]
    res = process_recording(rec.with_markers(markers), read_model(KNEE_MODEL))
    assert res.report["cycles_kept"] == {"knee_r": 10}


def test_model_marker_missing_is_checked_before_computing():
    rec = read_c3d(TREADMILL)
    markers = {k: v for k, v in rec.markers.items() if k != "RTIP"}
    with pytest.raises(
        ModelError, match="segments.shank_r.z_end names marker 'RTIP'.*closest labels in the file: RTOP, RTIO, RTIL"
    ):
        process_recording(rec.with_markers(markers), read_model(KNEE_MODEL))


def test_robot_arm_sessions_equal_the_experiment_path():
    from mocapfda.experiments.robot_arm import (
        CYCLE_MARKER,
        measure_angles,
        session_mean_cycles,
    )

    sim, recs = _robot_recordings(frames=3000)
    model = load_model("robot_arm")
    table = pd.concat([process_recording(r, model).table("s", str(k), "t1") for k, r in enumerate(recs)])
    fd = curves_to_fdatagrid(table, "elbow.flexion")
    means, _ = session_mean_cycles(measure_angles(sim)[..., 0], sim.marker(CYCLE_MARKER)[..., 2], sim.fs)
    assert fd.data_matrix.shape == (2, 101, 1)
    assert np.abs(fd.data_matrix[..., 0] - means).max() < 1e-9
    assert fd.sample_names == ("s/0", "s/1")


def test_session_curve_is_the_mean_over_trials_cycles():
    _, recs = _robot_recordings(frames=1500)
    model = load_model("robot_arm")
    a = process_recording(recs[0], model)
    b = process_recording(recs[1], model)
    table = pd.concat([a.table("s", "1", "t1"), b.table("s", "1", "t2")])
    sess = session_curves(table)
    assert set(sess["trial"]) == {""} and set(sess["cycle"]) == {SESSION_CYCLE}
    pooled = np.concatenate([a.cycles, b.cycles])[:, :, 0]
    got = sess[sess.angle == "flexion"]["value"].to_numpy()
    assert np.allclose(got, pooled.mean(axis=0), atol=1e-12)
    dtw = session_curves(table, normalisation="dtw")
    assert len(dtw) == len(sess)


@pytest.mark.parametrize("ext", [".parquet", ".csv"])
def test_curves_round_trip(tmp_path, ext):
    _, recs = _robot_recordings(n_sessions=1, frames=1000)
    table = process_recording(recs[0], load_model("robot_arm")).table("S01", "007", "1")
    path = write_curves(table, tmp_path / f"curves{ext}")
    back = read_curves(path)
    assert back["session"].iloc[0] == "007"  # labels stay strings
    pd.testing.assert_frame_equal(
        back.reset_index(drop=True), table.reset_index(drop=True), check_dtype=False, atol=1e-12
    )
    with pytest.raises(ValueError, match="lacks column"):
        write_curves(table.drop(columns="pct"), tmp_path / "x.csv")
    (tmp_path / "bad.parquet").write_bytes(b"PAR1 not really")
    with pytest.raises(ValueError, match="cannot read the curves table"):
        read_curves(tmp_path / "bad.parquet")


def test_read_curves_refuses_a_bad_file_saying_why(tmp_path):
    # the one reader of curves files (the commands and crosscheck compare): each refusal names the file
    with pytest.raises(ValueError, match="no such curves file"):
        read_curves(tmp_path / "absent.parquet")
    (tmp_path / "curves.txt").write_text("x")
    with pytest.raises(ValueError, match=r"\.parquet or \.csv files, got '\.txt'"):
        read_curves(tmp_path / "curves.txt")
    rows = "subject,session,joint,angle,pct,value\nNA,007,knee,flexion,0,1.5\nNA,007,knee,flexion,50,2.5\n"
    (tmp_path / "HAND.CSV").write_text(rows)  # an upper-case extension is still a CSV
    with pytest.raises(ValueError, match=r"lacks column\(s\) \['trial', 'cycle'\]"):
        read_curves(tmp_path / "HAND.CSV")
    # a table grouped by hand: only the columns asked for are required, labels stay strings
    partial = read_curves(tmp_path / "HAND.CSV", columns=("joint", "angle", "pct", "value"))
    assert list(partial.columns) == ["subject", "session", "joint", "angle", "pct", "value"]
    assert partial["subject"].tolist() == ["NA", "NA"] and partial["session"].tolist() == ["007", "007"]
    assert partial["pct"].dtype == np.float64 and partial["value"].tolist() == [1.5, 2.5]
    (tmp_path / "text.csv").write_text(rows.replace("2.5", "high"))
    with pytest.raises(ValueError, match="cycle, pct and value must be numbers"):
        read_curves(tmp_path / "text.csv", columns=("joint", "angle", "pct", "value"))
    with pytest.raises(ValueError, match="columns must be a subset of subject"):
        read_curves(tmp_path / "HAND.CSV", columns=("joint", "knee"))


def test_cmj_two_marker_shank_borrows_a_thigh_marker():
    """Real jump: a shank from two joint centres plus the thigh's epicondyle; flexion-first sequence.

    The capture system's own model reports a peak knee flexion of 103 deg on this jump (issue 11).
    """
    import warnings

    from mocapfda.angles import GimbalLockWarning

    rec = read_c3d(HERE / "data" / "real" / "vicon_CMJ_kinem_kinet_emg.c3d")
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        angles = recording_angles(rec, read_model(HERE / "data" / "models" / "cmj_knee.toml"))
    flexion = angles["knee_r.flexion"].to_numpy()
    assert 100 < np.nanmax(flexion) < 106
    assert np.nanmax(np.abs(angles["knee_r.adduction"])) < 20
    # the paper's xyz on the same joint: the warning says which joint of the model switched branch
    from dataclasses import replace

    from mocapfda.angles import BranchSwitchWarning

    model = read_model(HERE / "data" / "models" / "cmj_knee.toml")
    paper = replace(model, joints={k: replace(j, sequence="xyz") for k, j in model.joints.items()})
    with pytest.warns(BranchSwitchWarning, match=r"joint 'knee_r' \(thigh_r -> shank_r\): .*sequence='yxz'"):
        recording_angles(rec, paper)


def test_cmj_nexus_csv_export_gives_the_c3d_angles():
    """Technical frames of the thigh and shank clusters (the CSV export has no joint centres)."""
    from mocapfda.io import read_csv
    from mocapfda.model import parse_model

    doc = {
        "model": {"name": "clusters"},
        "segments": {
            "thigh": {"z_start": "Right_MusloAI", "z_end": "Right_MusloAS", "plane": "Right_MusloPS"},
            "shank": {"z_start": "Right_PiernaAI", "z_end": "Right_PiernaAS", "plane": "Right_PiernaPS"},
        },
        "joints": {"knee": {"parent": "thigh", "child": "shank", "sequence": "yxz", "names": ["a", "b", "c"]}},
    }
    model = parse_model(doc)
    real = HERE / "data" / "real"

    a = recording_angles(read_c3d(real / "vicon_CMJ_kinem_kinet_emg.c3d"), model)
    b = recording_angles(read_csv(real / "vicon_CMJ_kinem_kinet_emg.csv"), model)
    assert np.nanmax(np.abs(a.to_numpy() - b.to_numpy())) < 1e-3  # the CSV keeps 6 decimals of mm


def _tidy(rows):
    pct = np.linspace(0.0, 100.0, 5)
    return pd.DataFrame(
        [
            {
                "subject": sub,
                "session": ses,
                "trial": "",
                "cycle": SESSION_CYCLE,
                "joint": "knee_r",
                "angle": "flexion",
                "pct": p,
                "value": off + p / 10.0,
            }
            for sub, ses, off in rows
            for p in pct
        ]
    )


def test_curves_to_fdatagrid_makes_only_the_curves_that_exist():
    # s0 has one session, s1 two: three curves, not the 2 x 2 cross product of the key levels
    table = _tidy([("s1", "2", 2.0), ("s0", "1", 0.0), ("s1", "1", 1.0)])
    table.loc[3, "value"] = np.nan  # a missing point stays missing
    fd = curves_to_fdatagrid(table, "knee_r.flexion")
    assert fd.sample_names == ("s1/2", "s0/1", "s1/1")  # the table's order
    values = fd.data_matrix[..., 0]
    assert not np.isnan(values[1:]).any()
    assert np.isnan(values[0, 3]) and np.isnan(values).sum() == 1
    np.testing.assert_allclose(values[2], 1.0 + np.linspace(0, 10, 5))


def test_curves_to_fdatagrid_refuses_duplicate_rows():
    table = _tidy([("s0", "1", 0.0)])
    with pytest.raises(ValueError, match="more than one value"):
        curves_to_fdatagrid(pd.concat([table, table]), "knee_r.flexion")
