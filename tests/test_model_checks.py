"""Model checks against the recording (issue 28): rigid joints, degenerate segments, ``forward = "auto"``."""

from __future__ import annotations

import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from mocapfda.io import Recording, read_c3d
from mocapfda.io._recording import travel_direction
from mocapfda.model import ModelError, parse_model
from mocapfda.sessions import prepare_recording, recording_angles
from mocapfda.simulate.walking import simulate_walking

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

TREADMILL = Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"

KNEE = """
[model]
name = "knee"
[segments.thigh_r]
z_start = "RKNE"
z_end = "RHIP"
plane = "RTHI"
[segments.shank_r]
z_start = "RANK"
z_end = "RKNE2"
plane = "RTIB"
[joints.knee_r]
parent = "thigh_r"
child = "shank_r"
sequence = "yxz"
names = ["flexion", "adduction", "rotation"]
"""


def _doc(text: str = KNEE) -> dict:
    return tomllib.loads(text)


def _knee_recording(n: int = 200, seed: int = 0) -> Recording:
    """A knee flexing 0 -> 60 deg: thigh markers fixed, shank markers turned about the knee's Y axis."""
    rng = np.random.default_rng(seed)
    angle = np.deg2rad(60.0) * 0.5 * (1 - np.cos(np.linspace(0, 2 * np.pi, n)))
    knee = np.array([0.0, 0.0, 0.5])
    down = np.column_stack([-np.sin(angle), 0 * angle, -np.cos(angle)])  # shank's long axis, knee -> ankle
    fwd = np.column_stack([np.cos(angle), 0 * angle, -np.sin(angle)])
    one = np.ones((n, 1))
    m = {
        "RHIP": one * [0.0, 0.0, 0.9],
        "RKNE": one * knee,
        "RTHI": one * [0.1, 0.0, 0.7],
        "RKNE2": knee + 0.0 * down,
        "RANK": knee + 0.4 * down,
        "RTIB": knee + 0.2 * down + 0.1 * fwd,
    }
    m["RKNE2"] = m["RKNE2"] + 0.02 * fwd  # a second knee marker on the shank, in front of the centre
    m = {k: v + 1e-4 * rng.standard_normal((n, 3)) for k, v in m.items()}
    return Recording(m, rate=100.0)


# ---------------------------------------------------------------- a joint between two copies of one segment


def test_valid_knee_moves():
    """The control: the knee model above reads the constructed 60 deg flexion (so the refusals below matter)."""
    angles = recording_angles(_knee_recording(), parse_model(_doc(), "knee.toml"))
    flex = angles["knee_r.flexion"].to_numpy()
    assert np.ptp(flex) == pytest.approx(60.0, abs=1.0)


def test_thigh_from_the_shank_markers_refused():
    doc = _doc()
    doc["segments"]["thigh_r"] = dict(doc["segments"]["shank_r"])  # the case: a copy-paste slip
    with pytest.raises(ModelError, match=r"knee\.toml: joints\.knee_r: .*same frame.*RANK, RKNE2, RTIB"):
        parse_model(doc, "knee.toml")


def test_same_markers_other_order_refused():
    doc = _doc()
    doc["segments"]["thigh_r"] = {"z_start": "RKNE2", "z_end": "RTIB", "plane": "RANK"}
    with pytest.raises(ModelError, match=r"joints\.knee_r: .*'thigh_r'.*'shank_r'.*the same markers.*fixed offset"):
        parse_model(doc, "knee.toml")


def test_same_markers_through_a_virtual_point_refused():
    doc = _doc()
    doc["virtual"] = {"KNEE_COPY": {"marker": "RKNE2"}}
    doc["segments"]["thigh_r"] = {"z_start": "RANK", "z_end": "KNEE_COPY", "plane": "RTIB"}
    with pytest.raises(ModelError, match=r"joints\.knee_r.*same markers"):
        parse_model(doc, "knee.toml")


def test_shared_markers_are_not_refused():
    """Segments sharing some markers (a knee marker on both) are legitimate."""
    doc = _doc()
    doc["segments"]["shank_r"]["z_end"] = "RKNE"
    parse_model(doc, "knee.toml")


def test_shipped_models_pass_the_check():
    from mocapfda.model import BUILTIN_MODELS, load_model

    for name in BUILTIN_MODELS:
        load_model(name)


# ---------------------------------------------------------------- degenerate segments named by their model line


def test_collinear_definition_named_by_its_key():
    """The plane marker on the long axis in every frame: the definition is at fault, and the key says so."""
    doc = _doc()
    doc["segments"]["thigh_r"]["plane"] = "RKNE2"  # RKNE2 ~ RKNE: on the thigh's long axis
    rec = _knee_recording()
    rec.markers["RKNE2"][:] = rec.markers["RKNE"] + 0.5 * (rec.markers["RHIP"] - rec.markers["RKNE"])
    with pytest.raises(ModelError) as info:
        recording_angles(rec, parse_model(doc, "knee.toml"))
    msg = str(info.value)
    assert msg.startswith("knee.toml: segments.thigh_r (z_start RKNE, z_end RHIP, plane RKNE2")
    assert "RHIP, RKNE, RKNE2" in msg and "every frame" in msg and "definition is at fault" in msg


def test_collinear_in_some_frames_names_key_and_frames():
    rec = _knee_recording()
    bad = [10, 11, 12]
    rec.markers["RTHI"][bad] = rec.markers["RKNE"][bad] + 0.3 * (rec.markers["RHIP"][bad] - rec.markers["RKNE"][bad])
    with pytest.raises(ModelError) as info:
        recording_angles(rec, parse_model(_doc(), "knee.toml"))
    msg = str(info.value)
    assert "segments.thigh_r" in msg and "RTHI" in msg
    assert "in 3 of 200 frames (10, 11, 12)" in msg and "labels" in msg


def test_primary_secondary_parallel_named_by_its_key():
    doc = _doc()
    doc["segments"]["thigh_r"] = {
        "primary": {"axis": "z", "from": "RKNE", "to": "RHIP"},
        "secondary": {"axis": "x", "from": "RKNE", "to": "RHIP2"},
    }
    base = _knee_recording()
    markers = dict(base.markers)
    markers["RHIP2"] = markers["RHIP"] + [0.0, 0.0, 0.1]  # along the primary: no plane
    rec = Recording(markers, rate=base.rate)
    with pytest.raises(ModelError, match=r"segments\.thigh_r \(primary RKNE -> RHIP, secondary RKNE -> RHIP2.*every"):
        recording_angles(rec, parse_model(doc, "knee.toml"))


# ---------------------------------------------------------------- forward = "auto" on treadmills


AUTO = """
[model]
name = "walk"
[lab]
up = "z"
forward = "auto"
[segments.foot_r]
z_start = "RHEE"
z_end = "RTOE"
plane = "RASI"
[segments.pelvis]
z_start = "RASI"
z_end = "LASI"
plane = "LPSI"
[joints.foot]
parent = "pelvis"
child = "foot_r"
sequence = "yxz"
names = ["a", "b", "c"]
"""


def _walk_recording(walk) -> Recording:
    return Recording(dict(walk.markers), rate=walk.fs)


def _forward_of(rec: Recording, model) -> np.ndarray:
    lab_from_file = np.asarray(prepare_recording(rec, model)[0].meta["lab_from_file"])
    return lab_from_file[0]


@pytest.mark.parametrize("direction", ["+x", "-x", "+y", "-y"])
@pytest.mark.parametrize("treadmill", [False, True])
def test_auto_on_simulated_walks(direction, treadmill):
    """Overground and treadmill, each way; the treadmill subject drifts 0.5 m backwards on the belt."""
    model = parse_model(tomllib.loads(AUTO), "walk.toml")
    for seed in range(3):
        walk = simulate_walking(direction=direction, treadmill=treadmill, drift_m=-0.5, seed=seed)
        rec = _walk_recording(walk)
        np.testing.assert_allclose(_forward_of(rec, model), np.round(walk.direction), atol=1e-12)
        if treadmill:
            # the travel rule this replaces reads the drift: the backward direction (issue 28)
            assert float(travel_direction(rec, [0, 0, 1]) @ walk.direction) < -0.3


def test_auto_on_the_real_treadmill_walk():
    """The real Vicon treadmill walk: the pelvis faces -Y; the markers' net travel is +0.09 m along +Y."""
    text = resources.files("mocapfda.models").joinpath("plug_in_gait_lower.toml").read_text()
    doc = tomllib.loads(text)
    doc["lab"] = {"up": "z", "forward": "auto", "min_travel_m": 0.05}
    model = parse_model(doc, "pig-auto.toml")
    rec = read_c3d(TREADMILL)
    assert travel_direction(rec, [0, 0, 1])[1] > 0.05  # the old rule's pick: +Y, backwards
    facing = parse_model(tomllib.loads(text), "pig.toml")
    np.testing.assert_array_equal(_forward_of(rec, model), _forward_of(rec, facing))
    np.testing.assert_array_equal(_forward_of(rec, model), [0.0, -1.0, 0.0])


def test_auto_refuses_a_static_trial():
    model = parse_model(tomllib.loads(AUTO), "walk.toml")
    walk = simulate_walking(seed=1)
    still = Recording({k: np.repeat(v[:1], 300, axis=0) for k, v in walk.markers.items()}, rate=100.0)
    with pytest.raises(
        ModelError, match=r"lab\.forward = 'auto' \(walk\.toml\): .*does not travel.*; set lab\.forward"
    ):
        prepare_recording(still, model)


def test_auto_refuses_feet_that_do_not_swing_one_way():
    """A treadmill 'walk' whose feet move symmetrically (a sine): no fast swing, no direction."""
    model = parse_model(tomllib.loads(AUTO), "walk.toml")
    t = np.arange(800) / 100.0
    one = np.ones((t.size, 1))
    swing = np.column_stack([0.3 * np.sin(2 * np.pi * t), 0 * t, 0 * t])
    m = {
        "RASI": one * [0.0, -0.12, 1.0],
        "LASI": one * [0.0, 0.12, 1.0],
        "LPSI": one * [-0.15, 0.05, 1.0],
        "RHEE": one * [0.0, -0.1, 0.05] + swing,
        "RTOE": one * [0.2, -0.1, 0.03] + swing,
    }
    with pytest.raises(ModelError, match=r"skewness.*set lab\.forward"):
        prepare_recording(Recording(m, rate=100.0), model)


def test_auto_refuses_too_few_frames():
    model = parse_model(tomllib.loads(AUTO), "walk.toml")
    walk = simulate_walking(seed=2)
    m = {k: v.copy() for k, v in walk.markers.items()}
    m["RHEE"][2:] = np.nan
    with pytest.raises(ModelError, match=r"fewer than 3 frames have every model marker"):
        prepare_recording(Recording(m, rate=walk.fs), model)


def test_auto_refuses_the_real_countermovement_jump():
    """A real jump (Vicon, every marker in the model): no travel, no one-way swing, so no forward axis."""
    rec = read_c3d(Path(__file__).parent / "data" / "real" / "vicon_CMJ_kinem_kinet_emg.c3d")
    names = list(rec.marker_names)
    doc = {
        "model": {"name": "jump"},
        "lab": {"up": "z", "forward": "auto"},
        "virtual": {"ALL": {"mean": names}},
        "segments": {
            "s": {"z_start": names[0], "z_end": names[1], "plane": names[2]},
            "t": {"z_start": names[-1], "z_end": names[-2], "plane": "ALL"},
        },
        "joints": {"j": {"parent": "s", "child": "t", "sequence": "zxy", "names": ["a", "b", "c"]}},
    }
    with pytest.raises(
        ModelError, match=r"vicon_CMJ.*lab\.forward = 'auto' \(jump\.toml\): cannot tell.*set lab\.forward"
    ):
        prepare_recording(rec, parse_model(doc, "jump.toml"))


def _gaitmap() -> dict[str, np.ndarray]:
    import pandas as pd

    table = pd.read_csv(
        Path(__file__).parent / "data" / "real" / "gaitmap_mocap_sample.csv", header=[0, 1], index_col=0
    )
    return {n: table[n].to_numpy() / 1000.0 for n in ("L_FCC", "L_TOE", "R_FCC", "R_TOE")}


FEET = {
    "model": {"name": "feet"},
    "lab": {"up": "z", "forward": "auto"},
    "segments": {
        "left": {"z_start": "L_FCC", "z_end": "L_TOE", "plane": "R_FCC"},
        "right": {"z_start": "R_FCC", "z_end": "R_TOE", "plane": "L_FCC"},
    },
    "joints": {"j": {"parent": "lab", "child": "left", "sequence": "zxy", "names": ["a", "b", "c"]}},
}


def test_auto_on_a_real_straight_pass_of_feet_markers():
    """gaitmap's walk (foot markers only): its first straight pass heads -X (docs/gait_events.md)."""
    markers = _gaitmap()
    one_pass = Recording({k: v[109:1676] for k, v in markers.items()}, rate=100.0)
    np.testing.assert_array_equal(_forward_of(one_pass, parse_model(FEET, "feet.toml")), [-1.0, 0.0, 0.0])


def test_auto_refuses_the_real_out_and_back_walk():
    rec = Recording(_gaitmap(), rate=100.0)
    with pytest.raises(ModelError, match=r"lab\.forward = 'auto' \(feet\.toml\).*straight passes"):
        prepare_recording(rec, parse_model(FEET, "feet.toml"))
