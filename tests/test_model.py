"""The marker-model file: the shipped models, every validation error, virtual points."""

from __future__ import annotations

import numpy as np
import pytest

from mocapfda.io import Recording
from mocapfda.model import (
    BUILTIN_MODELS,
    ModelError,
    load_model,
    parse_model,
    read_model,
)
from mocapfda.sessions import model_points, recording_angles

BASE = """
[model]
name = "knee"
[virtual]
PELVIS = { mean = ["LASI", "RASI"] }
[segments.thigh_r]
z_start = "RKJC"
z_end = "RHJC"
plane = "RKNE"
[segments.shank_r]
z_start = "RAJC"
z_end = "RKJC"
plane = "RANK"
[joints.knee_r]
parent = "thigh_r"
child = "shank_r"
sequence = "yxz"
names = ["flexion", "adduction", "rotation"]
[cycles]
method = "heel_contacts"
side = "right"
heel = "RHEE"
pelvis = "PELVIS"
"""


def _write(tmp_path, text):
    p = tmp_path / "m.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("name", BUILTIN_MODELS)
def test_builtin_models_load(name):
    model = load_model(name)
    assert model.joints and model.segments and model.cycles is not None


def test_base_model_reads(tmp_path):
    model = read_model(_write(tmp_path, BASE))
    assert model.variables == ("knee_r.flexion", "knee_r.adduction", "knee_r.rotation")
    assert set(model.markers) == {"RKJC", "RHJC", "RKNE", "RAJC", "RANK", "RHEE", "LASI", "RASI"}


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('name = "knee"', 'name = "knee"\ncolour = "red"', r"unknown key in \[model\]: 'colour'"),
        (
            'plane = "RKNE"',
            'plane = "RKNE"\nplane_axes = "y"',
            r"unknown key .*'plane_axes' \(did you mean 'plane_axis'\?\)",
        ),
        ("[cycles]", "[cycle_s]\nx = 1\n[cycles]", r"unknown key 'cycle_s'"),
        (
            'child = "shank_r"',
            'child = "shank_l"',
            r"joints.knee_r.child names unknown segment 'shank_l' \(did you mean 'shank_r'\?\)",
        ),
        ('sequence = "yxz"', 'sequence = "abc"', r"sequence 'abc' is not one of the 12 sequences"),
        ('sequence = "yxz"', 'sequence = "yxy "', None),  # a proper Euler sequence is fine
        (
            'names = ["flexion", "adduction", "rotation"]',
            'names = ["flexion", "adduction"]',
            r"names must be three angle names",
        ),
        (
            'names = ["flexion", "adduction", "rotation"]',
            'names = ["flexion", "adduction", "rotation"]\nsigns = [1, 2, 1]',
            r"signs must be three of 1 or -1",
        ),
        ('method = "heel_contacts"', 'method = "peaks"', r"cycles.method must be events, heel_contacts or extremum"),
        ('heel = "RHEE"\n', "", r"cycles.method = 'heel_contacts' needs cycles.heel"),
        (
            'PELVIS = { mean = ["LASI", "RASI"] }',
            "PELVIS = { mean = [] }",
            r"virtual.PELVIS.mean must be a non-empty list",
        ),
        (
            'PELVIS = { mean = ["LASI", "RASI"] }',
            'PELVIS = { mean = ["A"], marker = "B" }',
            r"needs exactly one of mean",
        ),
        (
            'PELVIS = { mean = ["LASI", "RASI"] }',
            'PELVIS = { mean = ["MID"] }\nMID = { marker = "LASI" }',
            r"defined later",
        ),
        ('plane = "RKNE"', 'plane = "RKNE"\nplane_axis = "z"', r"plane_axis must be 'x' or 'y'"),
        ('[model]\nname = "knee"', '[model]\nname = "knee"\n[lab]\nup = "q"\nforward = "x"', r"lab.up must be one of"),
        ('[model]\nname = "knee"', '[model]\nname = "knee"\n[lab]\nup = "z"', r"\[lab\] needs both up and forward"),
        (
            '[model]\nname = "knee"',
            '[model]\nname = "knee"\n[lab]\nup = "z"\nforward = "-z"',
            r"lab.forward = '-z' and lab.up = 'z' are the same file axis; .*one of x, y, with a sign\), or \"auto\"",
        ),
        (
            '[model]\nname = "knee"',
            '[model]\nname = "knee"\n[lab]\nup = "-Y"\nforward = "+y"',
            r"lab.forward = '\+y' and lab.up = '-y' are the same file axis; .*one of x, z,",
        ),
        ('[model]\nname = "knee"', '[model]\nname = "knee"\n[lab]\nup = "y"\nforward = "-z"', None),
        ('plane = "RKNE"', 'plane = "RKNE"\nz_start = "X"', r"not valid TOML"),
    ],
)
def test_each_model_error_is_one_clear_message(tmp_path, old, new, message):
    assert old in BASE
    path = _write(tmp_path, BASE.replace(old, new, 1))
    if message is None:
        read_model(path)
        return
    with pytest.raises(ModelError, match=message) as info:
        read_model(path)
    assert str(path) in str(info.value)


def test_missing_marker_names_key_marker_and_closest_labels(tmp_path):
    model = read_model(_write(tmp_path, BASE))
    have = ["RKJC", "RHJC", "R_KNE", "RKNEE", "RAJC", "RANK", "RHEE", "LASI", "RASI"]
    with pytest.raises(
        ModelError, match=r"segments.thigh_r.plane names marker 'RKNE'.*closest labels in the file: (RKNEE|R_KNE)"
    ):
        model.check_markers(have, "walk01.c3d")


def test_missing_model_file_and_nothing_executed(tmp_path):
    with pytest.raises(ModelError, match="no such model file"):
        read_model(tmp_path / "nope.toml")
    # a string that would run if evaluated stays a (wrong) marker name
    text = BASE.replace('plane = "RKNE"', "plane = \"__import__('os').system('false')\"")
    model = read_model(_write(tmp_path, text))
    with pytest.raises(ModelError, match="names marker"):
        model.check_markers(["RKJC"])


def test_two_marker_segment_with_a_virtual_plane_point():
    """A shank with only ankle and knee centres: the plane point is the knee centre moved forward along lab X."""
    doc = {
        "model": {"name": "sparse"},
        "virtual": {"KNEE_FRONT": {"marker": "RKJC", "offset": [0.1, 0.0, 0.0]}},
        "segments": {
            "lab_like": {"z_start": "A", "z_end": "B", "plane": "C"},
            "shank": {"z_start": "RAJC", "z_end": "RKJC", "plane": "KNEE_FRONT"},
        },
        "joints": {"shank": {"parent": "lab", "child": "shank", "sequence": "yxz", "names": ["tilt", "roll", "yaw"]}},
    }
    model = parse_model(doc)
    n = 5
    tilt = np.deg2rad(np.linspace(-20, 20, n))
    knee = np.tile([0.0, 0.0, 0.5], (n, 1))
    ankle = knee - 0.4 * np.column_stack([np.sin(tilt), 0 * tilt, np.cos(tilt)])
    rec = Recording(
        {
            "RAJC": ankle,
            "RKJC": knee,
            "A": np.zeros((n, 3)),
            "B": np.tile([0, 0, 1.0], (n, 1)),
            "C": np.tile([1.0, 0, 0], (n, 1)),
        },
        rate=100.0,
    )
    pts = model_points(rec, model)
    assert np.allclose(pts["KNEE_FRONT"], knee + [0.1, 0, 0])
    angles = recording_angles(rec, model)
    # the shank's long axis (ankle -> knee) is (sin t, 0, cos t) = Ry(t) e_z: a rotation by t about lab Y
    assert np.allclose(angles["shank.tilt"], np.rad2deg(tilt), atol=1e-9)
    assert np.allclose(angles[["shank.roll", "shank.yaw"]], 0.0, atol=1e-9)


def test_signs_flip_angles():
    base = load_model("robot_arm")
    doc_signs = {
        "model": {"name": "r"},
        "segments": {
            s.name: {"z_start": s.z_start, "z_end": s.z_end, "plane": s.plane, "plane_axis": "y"}
            for s in base.segments.values()
        },
        "joints": {
            "elbow": {
                "parent": "rb1",
                "child": "rb2",
                "sequence": "xyz",
                "names": ["a", "b", "c"],
                "signs": [-1, 1, -1],
            }
        },
    }
    flipped = parse_model(doc_signs)
    doc_signs["joints"]["elbow"].pop("signs")
    plain = parse_model(doc_signs)
    from mocapfda.simulate.robot_arm import MARKER_NAMES, simulate_robot_arm

    sim = simulate_robot_arm(n_sessions=1, radius_m=0.01, noise_mm=0.05, seed=1)
    rec = Recording({m: sim.markers[0, :200, k] for k, m in enumerate(MARKER_NAMES)}, rate=sim.fs)
    a, b = recording_angles(rec, plain), recording_angles(rec, flipped)
    assert np.array_equal(b["elbow.a"], -a["elbow.a"]) and np.array_equal(b["elbow.b"], a["elbow.b"])


def test_docstring_examples_run():
    import doctest

    import mocapfda.io._recording
    import mocapfda.model
    import mocapfda.sessions

    for module in (mocapfda.io._recording, mocapfda.model, mocapfda.sessions):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.failed == 0, module.__name__
        assert result.attempted > 0, module.__name__
