"""The marker-model file's Plug-in-Gait-class keys: centres, subject, two-direction segments, line
calibration, offsets, per-side cycles, facing; every refusal, and the angles they give on known frames."""

from __future__ import annotations

import copy
import sys

import numpy as np
import pytest

from mocapfda._seeds import as_generator
from mocapfda.angles import angles_to_rotation
from mocapfda.io import Event, Recording
from mocapfda.model import ModelError, load_model, parse_model
from mocapfda.sessions import process_recording, recording_angles

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

BASE = """
[model]
name = "two segments"
[subject]
right_knee_width_mm = 100
[centres.RKJC]
function = "chord"
proximal = "RHJC"
lateral = "RKNE"
wand = "RTHI"
width = "right_knee_width_mm"
[segments.a]
primary = { axis = "y", from = "A0", to = "A1" }
secondary = { axis = "x", from = "A0", to = "A2" }
[segments.b]
primary = { axis = "z", from = "B0", to = "B1" }
secondary = { axis = "y", segment = "a", segment_axis = "y" }
[joints.ab_r]
parent = "a"
child = "b"
sequence = "yxz"
names = ["flexion", "adduction", "rotation"]
signs = [-1, 1, 1]
offsets = [10, 0, -5]
side = "right"
[joints.ab_l]
parent = "a"
child = "b"
sequence = "yxz"
names = ["flexion", "adduction", "rotation"]
side = "left"
[cycles]
method = "events"
side = "each"
"""


def _doc(**changes):
    doc = tomllib.loads(BASE)
    for path, value in changes.items():
        keys = path.split("__")
        t = doc
        for k in keys[:-1]:
            t = t.setdefault(k, {})
        if value is None:
            t.pop(keys[-1], None)
        else:
            t[keys[-1]] = copy.deepcopy(value)
    return doc


def test_base_reads_and_needs_the_centres_markers():
    model = parse_model(_doc(), "m.toml")
    assert model.joints["ab_r"].offsets == (10.0, 0.0, -5.0) and model.joints["ab_r"].side == "right"
    assert model.segments["b"].secondary.segment == "a"
    assert model.subject == {"right_knee_width_mm": 100.0}
    assert set(model.markers) == {"A0", "A1", "A2", "B0", "B1"}  # the centre is used by no segment
    m2 = parse_model(_doc(segments__b__primary={"axis": "z", "from": "RKJC", "to": "B1"}), "m.toml")
    assert {"RHJC", "RKNE", "RTHI"} <= set(m2.markers)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"centres__RKJC__function": "harrington"}, "function must be one of davis_hip, bell_hip, chord"),
        ({"centres__RKJC__wand": None}, "function 'chord' needs wand"),
        ({"centres__RKJC__width": "knee"}, "width must name a subject measurement"),
        ({"centres__RKJC__side": "right"}, "unknown key in \\[centres.RKJC\\]: 'side'"),
        ({"centres__RKJC__proximal": "RKJC"}, "centres.RKJC uses itself"),
        (
            {"centres__XHJC": {"function": "davis_hip", "lasi": "L", "rasi": "R", "sacr": "S", "side": "up"}},
            "centres.XHJC.side must be left or right",
        ),
        (
            {"centres__XHJC": {"function": "bell_hip", "lasi": "L", "rasi": "R", "sacr": "S"}},
            "centres.XHJC.side must be a non-empty string",
        ),
        (
            {"centres__RHJC": {"function": "bell_hip", "lasi": "L", "rasi": "R", "sacr": "S", "side": "right"}},
            "centres.RKJC uses 'RHJC', defined later",
        ),
        ({"subject__knee_width_mm": 100}, "unknown key in \\[subject\\]: 'knee_width_mm' \\(did you mean"),
        ({"subject__right_knee_width_mm": 0}, "subject.right_knee_width_mm must be a positive length"),
        ({"subject__right_knee_width_mm": "100"}, "subject.right_knee_width_mm must be a number"),
        ({"segments__a__z_start": "A0"}, "mixes primary/secondary with z_start; use one form"),
        ({"segments__a__secondary": {"axis": "-y", "from": "A0", "to": "A2"}}, "primary and secondary are both axis y"),
        ({"segments__a__secondary": {"axis": "x", "from": "A0", "to": "A0"}}, "from and to are the same point"),
        ({"segments__a__secondary": {"axis": "x", "from": "A0"}}, "segments.a.secondary lacks to"),
        ({"segments__a__secondary": {"axis": "w", "from": "A0", "to": "A2"}}, "secondary.axis must be one of"),
        ({"segments__a__secondary": {"axis": "x", "from": "A0", "to": "A2", "via": "Q"}}, "unknown key in"),
        ({"segments__a__secondary": "A2"}, "secondary must be a table like"),
        (
            {"segments__a__primary": {"axis": "y", "segment": "b", "segment_axis": "y"}},
            "primary must run between two points",
        ),
        (
            {"segments__b__secondary": {"axis": "y", "segment": "c", "segment_axis": "y"}},
            "secondary.segment 'c' is not a segment defined above",
        ),
        ({"segments__b__secondary": {"axis": "y", "segment": "a", "from": "A0"}}, "either from and to, or segment"),
        ({"segments__a__calibration": "static"}, "follows segment 'a', which has calibration = \"static\""),
        ({"segments__b__calibration": "line"}, 'calibration = "line" needs line = \\["FROM", "TO"\\]'),
        ({"segments__b__line": ["B0", "B1"]}, 'line is used only with calibration = "line"'),
        ({"segments__b__calibration": "heel"}, 'calibration must be "static" or "line"'),
        ({"joints__ab_r__offsets": [0, 0]}, "offsets must be three numbers of degrees"),
        ({"joints__ab_r__offsets": [0, 0, 720]}, "offsets must be three numbers of degrees"),
        ({"joints__ab_r__side": "middle"}, "joints.ab_r.side must be left or right"),
        ({"joints__ab_l__side": None}, "give joints.ab_l.side"),
        ({"cycles__side": "both"}, "cycles.side must be left, right or each"),
        ({"cycles__method": "extremum", "cycles__marker": "A0"}, "not extremum"),
        ({"cycles__method": "heel_contacts", "cycles__pelvis": "A0", "cycles__heel": "RHEE"}, "needs heel = \\{ left"),
        ({"cycles__side": "right", "cycles__heel": {"left": "L", "right": "R"}}, 'goes with cycles.side = "each"'),
        ({"lab": {"up": "z", "forward": "facing"}}, 'needs lab.facing = \\{ left = "LASI"'),
        ({"lab": {"up": "z", "forward": "x", "facing": {"left": "L", "right": "R"}}}, "lab.facing is used only"),
    ],
)
def test_refusals_name_the_key(changes, message):
    with pytest.raises(ModelError, match=message):
        parse_model(_doc(**changes), "m.toml")


def _recording(n=40, seed=3):
    """Markers of two segments in known orientations: segment b relative to a by known yxz angles."""
    rng = as_generator(seed)
    ra = np.asarray(angles_to_rotation(rng.uniform(-30, 30, size=(n, 3)), "zxy", degrees=True))
    rel_angles = np.c_[np.linspace(-40, 60, n), rng.uniform(-10, 10, n), rng.uniform(-15, 15, n)]
    rb = ra @ np.asarray(angles_to_rotation(rel_angles, "yxz", degrees=True))
    o = rng.normal(size=(n, 3))
    m = {
        "A0": o,
        "A1": o + ra[:, :, 1] * 0.2,
        "A2": o + ra[:, :, 0] * 0.1 + ra[:, :, 1] * 0.05,
        "B0": o + 0.3,
        "B1": o + 0.3 + rb[:, :, 2] * 0.4,
        "B2": o + 0.3 + rb[:, :, 0] * 0.1,
    }
    t = np.arange(n) / 100.0 + 2.0
    events = tuple(
        Event("Foot Strike", side, float(t[k]))
        for side, ks in (("Right", (2, 12, 22, 32)), ("Left", (7, 17, 27)))
        for k in ks
    )
    return Recording(m, rate=100.0, first_frame=201, events=events, source="known"), rel_angles


def test_two_direction_frames_signs_and_offsets_give_the_known_angles():
    # b's frame from B0 -> B1 (Z) and B0 -> B2 (X) is the known rotation: the angles are the known ones
    exact = parse_model(_doc(segments__b__secondary={"axis": "x", "from": "B0", "to": "B2"}), "m.toml")
    rec, truth = _recording()
    ang = recording_angles(rec, exact)
    np.testing.assert_allclose(ang["time"].to_numpy()[0], 2.0)  # the file's clock: frame 201 at 100 Hz
    np.testing.assert_allclose(ang[["ab_l.flexion", "ab_l.adduction", "ab_l.rotation"]].to_numpy(), truth, atol=1e-9)
    right = ang[["ab_r.flexion", "ab_r.adduction", "ab_r.rotation"]].to_numpy()
    np.testing.assert_allclose(right, truth * [-1, 1, 1] + [10, 0, -5], atol=1e-9)  # signs, then offsets
    # b's Y along a's Y (the "segment" form): the frame keeps b's Z and takes a's Y, orthogonalised
    from mocapfda.sessions import segment_rotations

    rot = segment_rotations(rec, parse_model(_doc(), "m.toml"))
    ya, zb = rot["a"][:, :, 1], rot["b"][:, :, 2]
    want = ya - np.sum(ya * zb, axis=1, keepdims=True) * zb
    np.testing.assert_allclose(rot["b"][:, :, 1], want / np.linalg.norm(want, axis=1, keepdims=True), atol=1e-12)


def test_per_side_cycles_on_known_events():
    model = parse_model(_doc(), "m.toml")
    rec, _ = _recording()
    res = process_recording(rec, model)
    assert res.report["cycles_found_by_side"] == {"left": 2, "right": 3}
    assert res.cycles.shape[0] == 3
    kept = dict(zip(model.joints, res.kept.T))
    assert kept["ab_r"].tolist() == [True, True, True] and kept["ab_l"].tolist() == [True, True, False]
    assert np.isnan(res.cycles[2, :, 3:]).all()  # the left side's third cycle does not exist
    table = res.table("s", "a", "t")
    assert (table[table.joint == "ab_l"].cycle.max(), table[table.joint == "ab_r"].cycle.max()) == (1, 2)
    ang = recording_angles(rec, model)
    np.testing.assert_allclose(res.cycles[0, 0, 3], ang["ab_l.flexion"].iloc[7], atol=1e-9)  # left strike frame 7
    np.testing.assert_allclose(res.cycles[0, 0, 0], ang["ab_r.flexion"].iloc[2], atol=1e-9)  # right strike frame 2


def test_several_absent_markers_are_all_named():
    model = load_model("plug_in_gait_lower")
    have = [m for m in model.markers if m not in ("LTOE", "RKNE", "LPSI")] + ["R_KNE"]
    with pytest.raises(ModelError) as info:
        model.check_markers(have, source="walk.c3d")
    msg = str(info.value)
    assert "3 markers walk.c3d lacks" in msg
    for m in ("'LTOE'", "'RKNE'", "'LPSI'"):
        assert f"names marker {m}" in msg
    assert "closest labels in the file: R_KNE" in msg
    assert "centres.RKJC" not in msg or "segments." in msg


def test_absent_markers_are_named_by_the_innermost_key():
    model = load_model("plug_in_gait_lower")
    with pytest.raises(ModelError) as info:
        model.check_markers([m for m in model.markers if m not in ("RTHI", "LPSI")], source="w.c3d")
    msg = str(info.value)
    assert "centres.RKJC.wand names marker 'RTHI'" in msg
    assert "virtual.SACR names marker 'LPSI'" in msg and "2 markers w.c3d lacks" in msg
