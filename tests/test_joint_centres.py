"""Joint-centre regressions (mocapfda.joint_centres) on constructed answers and on the simulated lower limb."""

from __future__ import annotations

import numpy as np
import pytest

from mocapfda._seeds import as_generator
from mocapfda.frames import axes_frames
from mocapfda.joint_centres import bell_hip_centre, chord_centre, davis_hip_centre, hip_pelvis_frame
from mocapfda.simulate.gait_model import build_model, normative_angles


def _random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def _pelvis(rng, n, width=0.22, depth=0.16):
    """ASIS and sacrum markers of a pelvis in random poses, and those poses (origin, rotation)."""
    rot = _random_rotations(rng, n)
    origin = rng.normal(scale=1.0, size=(n, 3))
    local = {"LASI": [0.0, width / 2, 0.0], "RASI": [0.0, -width / 2, 0.0], "SACR": [-depth, 0.0, 0.0]}
    pts = {k: origin + rot @ np.asarray(v) for k, v in local.items()}
    return pts, origin, rot


def test_davis_hip_matches_the_published_equations_in_any_pose():
    rng = as_generator(11)
    pts, origin, rot = _pelvis(rng, 50)
    # Davis et al. 1991 in millimetres, written out again here: leg 900 mm (right) and 880 mm (left),
    # 14 mm markers, inter-ASIS 220 mm
    right_leg, left_leg, radius, w = 900.0, 880.0, 7.0, 220.0
    c = 0.115 * (right_leg + left_leg) / 2 - 15.3
    for side, leg, sign in (("right", right_leg, -1.0), ("left", left_leg, 1.0)):
        a = 0.1288 * leg - 48.56
        expected_mm = np.array(
            [
                c * np.cos(0.5) * np.sin(0.314) - (a + radius) * np.cos(0.314),
                sign * (w / 2 - c * np.sin(0.5)),
                -c * np.cos(0.5) * np.cos(0.314) - (a + radius) * np.sin(0.314),
            ]
        )
        hjc = davis_hip_centre(
            pts["LASI"],
            pts["RASI"],
            pts["SACR"],
            side=side,
            leg_length=leg / 1000,
            mean_leg_length=(right_leg + left_leg) / 2000,
            marker_diameter=0.014,
        )
        local = np.einsum("nji,nj->ni", rot, hjc - origin) * 1000  # in the pelvis frame, mm
        np.testing.assert_allclose(local, np.broadcast_to(expected_mm, local.shape), atol=1e-9)


def test_davis_hip_is_mirrored_left_right_and_takes_a_given_inter_asis():
    rng = as_generator(12)
    pts, origin, rot = _pelvis(rng, 5, width=0.24)
    kw = {"leg_length": 0.9, "marker_diameter": 0.014}
    r = np.einsum(
        "nji,nj->ni", rot, davis_hip_centre(pts["LASI"], pts["RASI"], pts["SACR"], side="right", **kw) - origin
    )
    lft = np.einsum(
        "nji,nj->ni", rot, davis_hip_centre(pts["LASI"], pts["RASI"], pts["SACR"], side="left", **kw) - origin
    )
    np.testing.assert_allclose(r * [1, -1, 1], lft, atol=1e-12)
    # a given inter-ASIS distance replaces the markers': 10 mm narrower moves each centre 5 mm medially
    narrow = davis_hip_centre(pts["LASI"], pts["RASI"], pts["SACR"], side="left", inter_asis=0.23, **kw)
    np.testing.assert_allclose(np.einsum("nji,nj->ni", rot, narrow - origin)[:, 1], lft[:, 1] - 0.005, atol=1e-12)


def test_bell_hip_recovers_the_simulated_hip_centres():
    # the simulated lower limb places its hip centres by Bell et al. (1990) proportions
    model = build_model(1.72)
    phase = np.linspace(0, 2, 80)
    rot = model.segment_rotations(normative_angles(phase))
    origins = model.joint_centres(np.c_[1.2 * phase, 0.02 * np.sin(phase), 0.95 + 0.0 * phase], rot)
    markers = model.markers(origins, rot)
    m = {name: markers[:, k] for k, name in enumerate(model.marker_names)}
    for side, k in (("right", 1), ("left", 4)):
        hjc = bell_hip_centre(m["LASI"], m["RASI"], m["SACR"], side=side)
        np.testing.assert_allclose(hjc, origins[:, k], atol=1e-12)


def test_chord_recovers_the_simulated_knee_and_ankle_centres():
    # the simulation's knee and ankle markers sit on the flexion axis of their joint centres; the
    # wands of the chord function lie in the plane of that axis and the segment's long axis
    model = build_model(1.65)
    phase = np.linspace(0, 1.5, 60)
    rot = model.segment_rotations(normative_angles(phase))
    origins = model.joint_centres(np.c_[1.1 * phase, 0.0 * phase, 0.93 + 0.0 * phase], rot)
    markers = model.markers(origins, rot)
    m = {name: markers[:, k] for k, name in enumerate(model.marker_names)}
    s = 1.65 / 1.7
    for side, prefix, first, lat in (("right", "R", 1, -1.0), ("left", "L", 4, 1.0)):
        hip, knee, ankle = origins[:, first], origins[:, first + 1], origins[:, first + 2]
        thigh, shank = rot[:, first], rot[:, first + 1]
        thigh_wand = hip + thigh @ np.array([0.0, lat * 0.07, -0.2])
        shank_wand = knee + shank @ np.array([0.0, lat * 0.06, -0.2])
        kjc = chord_centre(hip, m[f"{prefix}KNE"], thigh_wand, 0.050 * s)
        np.testing.assert_allclose(kjc, knee, atol=1e-12, err_msg=side)
        ajc = chord_centre(knee, m[f"{prefix}ANK"], shank_wand, 0.035 * s)
        np.testing.assert_allclose(ajc, ankle, atol=1e-12, err_msg=side)


def test_chord_gives_nan_where_no_centre_exists():
    p = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [np.nan, 0, 0]])
    m = np.array([[0.0, -0.05, 0.5], [0.0, -0.05, 0.98], [0.0, -0.05, 0.5]])
    t = np.array([[0.0, -0.1, 0.7], [0.0, -0.1, 0.7], [0.0, -0.1, 0.7]])
    out = chord_centre(p, m, t, 0.06)  # frame 1: the marker is 5.4 cm from the proximal centre, d = 6 cm
    assert np.isfinite(out[0]).all() and np.isnan(out[1:]).all()


def test_pelvis_frame_is_right_handed_and_axes_frames_agrees():
    rng = as_generator(13)
    pts, _, rot = _pelvis(rng, 20)
    _, r = hip_pelvis_frame(pts["LASI"], pts["RASI"], pts["SACR"])
    np.testing.assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)
    mid = 0.5 * (pts["LASI"] + pts["RASI"])
    same = axes_frames(pts["LASI"] - pts["RASI"], mid - pts["SACR"], primary_axis="y", secondary_axis="x")
    np.testing.assert_allclose(same, r, atol=1e-12)


@pytest.mark.parametrize(
    ("primary", "secondary"),
    [("z", "x"), ("z", "y"), ("y", "x"), ("x", "-z"), ("-y", "z"), ("-x", "-y")],
)
def test_axes_frames_every_assignment_is_a_rotation_with_the_axes_asked_for(primary, secondary):
    rng = as_generator(14)
    a, b = rng.normal(size=(10, 3)), rng.normal(size=(10, 3))
    r = axes_frames(a, b, primary_axis=primary, secondary_axis=secondary)
    np.testing.assert_allclose(np.linalg.det(r), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.swapaxes(r, 1, 2) @ r, np.broadcast_to(np.eye(3), r.shape), atol=1e-12)
    i, si = "xyz".index(primary[-1]), -1.0 if primary.startswith("-") else 1.0
    np.testing.assert_allclose(si * r[:, :, i], a / np.linalg.norm(a, axis=1, keepdims=True), atol=1e-12)
    j, sj = "xyz".index(secondary[-1]), -1.0 if secondary.startswith("-") else 1.0
    assert (np.einsum("ni,ni->n", sj * r[:, :, j], b) > 0).all()


def test_refusals():
    p = np.zeros((3, 3))
    with pytest.raises(ValueError, match="side must be 'left' or 'right'"):
        davis_hip_centre(p, p + 0.2, p - 0.1, side="both", leg_length=0.9)
    with pytest.raises(ValueError, match="leg_length must be a positive length"):
        davis_hip_centre(p, p + 0.2, p - 0.1, side="left", leg_length=-0.9)
    with pytest.raises(ValueError, match="leg_length is 900 m, more than 3 m: pass metres"):
        davis_hip_centre(p, p + 0.2, p - 0.1, side="left", leg_length=900)
    with pytest.raises(ValueError, match="distance is 60 m, more than 0.5 m"):
        chord_centre(p, p, p, 60)
    with pytest.raises(TypeError, match="marker_diameter must be a real number"):
        davis_hip_centre(p, p + 0.2, p - 0.1, side="left", leg_length=0.9, marker_diameter="14")
    with pytest.raises(ValueError, match="never both seen"):
        bell_hip_centre(np.full((2, 3), np.nan), p[:2], p[:2], side="left")
    with pytest.raises(ValueError, match="same number of frames"):
        chord_centre(p, p[:2], p, 0.05)
    with pytest.raises(ValueError, match="distance must be a positive length"):
        chord_centre(p, p, p, 0.0)
    with pytest.raises(ValueError, match="shape \\(n_frames, 3\\)"):
        chord_centre(np.zeros((3, 2)), p, p, 0.05)
    with pytest.raises(ValueError, match="same segment axis"):
        axes_frames(p, p, primary_axis="z", secondary_axis="-z")
    with pytest.raises(ValueError, match="primary_axis must be one of"):
        axes_frames(p, p, primary_axis="w")
    with pytest.raises(ValueError, match="same number of frames"):
        axes_frames(p, p[:1])
