"""The shipped Plug-in-Gait-class model against Vicon's own Plug-in-Gait outputs on a real recording.

``tests/data/real/treadmill_events.c3d`` (gaitalytics 0.2.2, MIT; see tests/data/real/README.md) holds the
16 lower-body markers, the subject's measurements in PROCESSING, Vicon's angles (``RHipAngles``, ...) and
its "bone" points: ``?FEP`` is the hip centre, ``?FEO`` the knee centre, ``?TIO`` the ankle centre,
``?FO?`` the foot frame.  The thresholds are the RMSEs measured on this file (docs/plug_in_gait.md) with
a margin of 0.05 deg (10 % above 0.5 deg); the issue's goal is 1 deg sagittal, 2 deg frontal and transverse.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from mocapfda.io import read_recording
from mocapfda.joint_centres import hip_pelvis_frame
from mocapfda.model import load_model
from mocapfda.sessions import (
    model_points,
    process_recording,
    recording_angles,
    static_calibration,
    subject_measurements,
)

REAL = Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"

#: Vicon output, our joint, our angle names in Vicon's x, y, z column order
PIG = {
    "PelvisAngles": ("pelvis", ("tilt", "obliquity", "rotation")),
    "HipAngles": ("hip", ("flexion", "adduction", "rotation")),
    "KneeAngles": ("knee", ("flexion", "adduction", "rotation")),
    "AnkleAngles": ("ankle", ("dorsiflexion", "inversion", "rotation")),
    "FootProgressAngles": ("foot_progress", ("pitch", "roll", "progression")),
}

#: RMSE (deg) measured on this file, right and left, Vicon's x, y, z order
MEASURED = {
    "PelvisAngles": ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    "HipAngles": ((0.032, 0.211, 0.251), (0.013, 0.226, 0.092)),
    "KneeAngles": ((0.065, 0.286, 0.075), (0.017, 0.224, 0.036)),
    "AnkleAngles": ((0.127, 0.040, 1.325), (0.077, 0.020, 0.043)),
    "FootProgressAngles": ((0.229, 0.053, 1.265), (0.083, 0.034, 0.036)),
}


@pytest.fixture(scope="module")
def rec():
    return read_recording(REAL)


@pytest.fixture(scope="module")
def model():
    return load_model("plug_in_gait_lower")


@pytest.fixture(scope="module")
def angles(rec, model):
    return recording_angles(rec, model)


def _rmse(a, b):
    d = (a - b + 180.0) % 360.0 - 180.0
    return float(np.sqrt(np.nanmean(d**2)))


@pytest.mark.parametrize("output", list(PIG))
@pytest.mark.parametrize(("side", "s"), [("R", 0), ("L", 1)])
def test_angles_agree_with_vicon_plug_in_gait(rec, angles, output, side, s):
    joint, names = PIG[output]
    ref = rec.outputs[side + output]
    for k, name in enumerate(names):
        ours = angles[f"{joint}_{side.lower()}.{name}"].to_numpy()
        rmse = _rmse(ours, ref[:, k])
        limit = max(MEASURED[output][s][k] * 1.1, MEASURED[output][s][k] + 0.05)
        assert rmse <= limit, f"{side}{output}[{k}] ({name}): RMSE {rmse:.3f} deg > {limit:.3f}"
        goal = 1.0 if k == 0 and output != "FootProgressAngles" else 2.0
        assert rmse < goal
        if np.nanstd(ref[:, k]) > 2.0:  # shape, not only offset: the curves move together
            assert np.corrcoef(ours, ref[:, k])[0, 1] > 0.99


def test_joint_centres_agree_with_vicon_bones(rec, model):
    # the model's points in the file's axes (no lab turn): the bones are in the file's axes too
    points = model_points(rec, model)
    for side in "RL":
        hjc = np.linalg.norm(points[f"{side}HJC"] - rec.markers[f"{side}FEP"], axis=1)
        kjc = np.linalg.norm(points[f"{side}KJC"] - rec.markers[f"{side}FEO"], axis=1)
        ajc = np.linalg.norm(points[f"{side}AJC"] - rec.markers[f"{side}TIO"], axis=1)
        # 1.64 mm, all of it medial-lateral: Vicon's inter-ASIS distance came from a static trial the file
        # does not hold (about 213.3 mm against the trial's median of the markers' 216.6 mm)
        assert np.nanmean(hjc) < 1.7e-3 and np.nanmax(hjc) < 1.7e-3
        _, pelvis = hip_pelvis_frame(rec.markers["LASI"], rec.markers["RASI"], points["SACR"])
        local = np.einsum("nji,nj->ni", pelvis, points[f"{side}HJC"] - rec.markers[f"{side}FEP"])
        assert np.nanmax(np.abs(local[:, [0, 2]])) < 1e-5  # forward and up: within 0.01 mm
        assert np.nanmean(kjc) < 0.5e-3
        assert np.nanmean(ajc) < 0.1e-3


def test_measurements_come_from_processing_and_overrides_win(rec, model):
    values = subject_measurements(rec, model)
    assert values["right_leg_length_mm"] == pytest.approx(904.685, abs=1e-3)
    assert values["left_knee_width_mm"] == pytest.approx(105.753, abs=1e-3)
    assert values["marker_diameter_mm"] == 14.0  # the model's default: the file has no MarkerDiameter
    wider = subject_measurements(rec, model, {"right_knee_width_mm": 123.4})
    assert wider["right_knee_width_mm"] == 123.4
    base = model_points(rec, model)["RKJC"]
    moved = model_points(rec, model, {"right_knee_width_mm": 123.4})["RKJC"]
    # the knee centre moves 10 mm (half the 20 mm wider knee) further from the knee marker
    gap = np.linalg.norm(moved - rec.markers["RKNE"], axis=1) - np.linalg.norm(base - rec.markers["RKNE"], axis=1)
    np.testing.assert_allclose(gap, (123.4 - 103.378) / 2000, atol=1e-6)
    with pytest.raises(ValueError, match="unknown subject measurement 'knee_width'"):
        subject_measurements(rec, model, {"knee_width": 100})
    with pytest.raises(ValueError, match="positive number of millimetres"):
        subject_measurements(rec, model, {"right_knee_width_mm": -1})


def test_a_file_without_measurements_is_refused_with_the_ways_to_give_them(rec, model):
    bare = dataclasses.replace(rec, meta={})
    with pytest.raises(ValueError, match=r"needs the subject's (left|right)_leg_length_mm.*--subject"):
        recording_angles(bare, model)
    given = {k: v for k, v in subject_measurements(rec, model).items()}
    ok = recording_angles(bare, model, measurements=given)
    np.testing.assert_allclose(ok.to_numpy(), recording_angles(rec, model).to_numpy(), equal_nan=True)


def test_progression_from_the_pelvis_facing_on_a_treadmill(rec, model):
    from mocapfda.sessions import _facing_axis

    assert _facing_axis(rec, model) == "-y"  # the subject faces the file's -Y (toe markers ahead of the heels)


def test_time_is_on_the_files_clock(rec, angles):
    assert rec.start_time == pytest.approx(0.44)
    np.testing.assert_allclose(angles["time"].to_numpy()[[0, -1]], [0.44, 0.44 + (rec.n_frames - 1) / 100])
    strike = min(e.time for e in rec.events if e.label == "Foot Strike")
    assert angles["time"].iloc[0] < strike  # the events fall inside the time column, on the same clock


def test_each_side_is_cut_at_its_own_strikes(rec, model, angles):
    result = process_recording(rec, model)
    right = rec.event_frames("Foot Strike", "Right")
    left = rec.event_frames("Foot Strike", "Left")
    assert result.report["cycles_found_by_side"] == {"left": left.size - 1, "right": right.size - 1}
    np.testing.assert_allclose(result.report["events_by_side"]["left"], left)
    k = list(model.variables)
    frames = np.arange(rec.n_frames)
    for name, strikes in (("knee_l.flexion", left), ("knee_r.flexion", right), ("pelvis_l.tilt", left)):
        col = k.index(name)
        start = np.interp(strikes[:-1], frames, angles[name].to_numpy())
        np.testing.assert_allclose(result.cycles[: strikes.size - 1, 0, col], start, atol=1e-9)
    # the left knee is not cut at the right strikes (the old single [cycles] behaviour)
    at_right = np.interp(right[:-1], frames, angles["knee_l.flexion"].to_numpy())
    # (at a right strike the left knee is in late stance, flexed ~10 deg more than at its own strike)
    assert np.abs(result.cycles[: at_right.size, 0, k.index("knee_l.flexion")] - at_right).min() > 5


def test_static_foot_offsets(rec, model):
    # a static trial whose heels sit 1 cm lower relative to the foot changes the plantarflexion offset,
    # and so every frame's dorsiflexion, by the same constant; the trial as its own static changes nothing
    own = static_calibration(rec, model)
    assert set(own) == {"r_foot", "l_foot"}
    same = recording_angles(rec, model, calibration=own)
    base = recording_angles(rec, model)
    np.testing.assert_allclose(same.to_numpy(), base.to_numpy(), atol=1e-9, equal_nan=True)
    markers = dict(rec.markers)
    markers["RHEE"] = markers["RHEE"] - [0.0, 0.0, 0.01]
    lowered = static_calibration(dataclasses.replace(rec, markers=markers), model)
    moved = recording_angles(rec, model, calibration=lowered)
    diff = (moved["ankle_r.dorsiflexion"] - base["ankle_r.dorsiflexion"]).to_numpy()
    assert np.nanstd(diff) < 0.2 and abs(np.nanmean(diff)) > 1.0
    np.testing.assert_allclose(moved["ankle_l.dorsiflexion"], base["ankle_l.dorsiflexion"], atol=1e-9)


def test_per_side_heel_contacts_follow_each_sides_annotated_strikes(rec):
    import sys
    from importlib import resources

    from mocapfda.model import parse_model

    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    doc = tomllib.loads(resources.files("mocapfda.models").joinpath("plug_in_gait_lower.toml").read_text())
    doc["cycles"] = {"method": "heel_contacts", "side": "each", "heel": {"left": "LHEE", "right": "RHEE"}}
    doc["cycles"]["pelvis"] = "SACR"
    model = parse_model(doc, "pig-heel-contacts")
    result = process_recording(rec, model)
    for side in ("left", "right"):
        found = np.asarray(result.report["events_by_side"][side])
        truth = rec.event_frames("Foot Strike", side.capitalize())
        # each detected strike is near one of its own side's annotated strikes (a stride is ~115 frames,
        # the other side's strikes ~57 frames away): the heel used is that side's
        gap = np.abs(found[:, None] - truth[None, :]).min(axis=1)
        assert found.size >= truth.size - 2 and np.median(gap) < 8, (side, gap)


def test_refusals_of_the_pipeline(rec, model):
    import dataclasses as dc

    from mocapfda.sessions import cycle_events

    markers = dict(rec.markers)
    markers["LASI"] = np.full_like(markers["LASI"], np.nan)
    blind = dc.replace(rec, markers=markers)
    with pytest.raises(ValueError, match="lab.facing: LASI and RASI are never both seen"):
        recording_angles(blind, model)
    heels = dict(rec.markers)
    heels["RHEE"] = np.full_like(heels["RHEE"], np.nan)
    with pytest.raises(ValueError, match="segment 'r_foot': no frame has both the segment and the calibration line"):
        static_calibration(dc.replace(rec, markers=heels), model)
    with pytest.raises(ValueError, match="side must be 'left' or 'right'"):
        cycle_events(rec, model, side="middle")
    with pytest.raises(ValueError, match="ask for one side"):
        cycle_events(rec, model)


def test_flat_foot_levels_the_line_in_the_static_trial(rec):
    import sys
    from importlib import resources

    from mocapfda.model import ModelError, parse_model
    from mocapfda.sessions import prepare_recording, segment_rotations

    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    doc = tomllib.loads(resources.files("mocapfda.models").joinpath("plug_in_gait_lower.toml").read_text())
    doc["segments"]["r_foot"]["flat"] = True
    flat = parse_model(doc, "pig-flat")
    # a standing snapshot: one frame of the trial held for 20 frames
    still = {k: np.repeat(v[600:601], 20, axis=0) for k, v in rec.markers.items()}
    static = dataclasses.replace(rec, markers=still, events=())
    prepared, _ = prepare_recording(static, flat)
    toe_heel = prepared.markers["RHEE"] - prepared.markers["RTOE"]
    for model_, want in ((flat, toe_heel * [1, 1, 0]), (load_model("plug_in_gait_lower"), toe_heel)):
        foot_z = segment_rotations(prepared, model_, static_calibration(static, model_))["r_foot"][:, :, 2]
        # the calibrated Z runs along the line (levelled with flat = true) in the static trial
        np.testing.assert_allclose(foot_z, want / np.linalg.norm(want, axis=1, keepdims=True), atol=1e-9)
    assert abs(toe_heel[0, 2]) > 0.005  # the heel marker sits higher than the toe marker: levelling matters
    doc["segments"]["l_foot"]["flat"] = "yes"
    with pytest.raises(ModelError, match="l_foot.flat must be true or false"):
        parse_model(doc, "pig-flat")
    doc["segments"]["l_foot"]["flat"] = True
    doc["segments"]["l_foot"].pop("calibration")
    doc["segments"]["l_foot"].pop("line")
    with pytest.raises(ModelError, match='flat = true .* needs calibration = "line"'):
        parse_model(doc, "pig-flat")


def test_the_docs_table_is_what_the_file_gives(rec, angles):
    # docs/plug_in_gait.md's RMSE table, recomputed: the page reports this file's numbers, rounded
    page = (Path(__file__).resolve().parents[1] / "docs" / "plug_in_gait.md").read_text(encoding="utf-8")
    rows = {"Pelvis": "PelvisAngles", "Hip": "HipAngles", "Knee": "KneeAngles", "Ankle": "AnkleAngles"}
    rows["Foot progression"] = "FootProgressAngles"
    seen = 0
    for line in page.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] not in rows or len(cells) != 7:
            continue
        output = rows[cells[0]]
        joint, names = PIG[output]
        for s, side in enumerate("RL"):
            for k, name in enumerate(names):
                ours = angles[f"{joint}_{side.lower()}.{name}"].to_numpy()
                assert float(cells[1 + 3 * s + k]) == pytest.approx(
                    _rmse(ours, rec.outputs[side + output][:, k]), abs=6e-4
                )
        seen += 1
    assert seen == 5
