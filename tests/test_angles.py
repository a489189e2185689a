"""Tests for mocapfda.angles: relative rotations and Cardan/Euler decompositions."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from mocapfda.angles import (
    PAPER_SEQUENCE,
    SEQUENCES,
    GimbalLockWarning,
    RotationSequence,
    angles_to_rotation,
    joint_angles,
    relative_rotation,
    rotation_to_angles,
)
from mocapfda.frames import segment_frames

CARDAN = [s for s in SEQUENCES if s[0] != s[2]]
EULER = [s for s in SEQUENCES if s[0] == s[2]]


def _scipy_name(seq: str, intrinsic: bool) -> str:
    # scipy: upper case = intrinsic (rotating axes), lower case = extrinsic
    return seq.upper() if intrinsic else seq


def _random_angles(rng: np.random.Generator, seq: str, n: int, margin: float = 5.0) -> np.ndarray:
    """Angles inside the principal ranges, at least `margin` degrees from singularities."""
    ang = rng.uniform(-180 + margin, 180 - margin, (n, 3))
    if seq[0] == seq[2]:
        ang[:, 1] = rng.uniform(margin, 180 - margin, n)
    else:
        ang[:, 1] = rng.uniform(-90 + margin, 90 - margin, n)
    return ang


# ---------------------------------------------------------------- the paper


def test_paper_equations_1_to_4() -> None:
    theta, phi, psi = np.deg2rad([23.0, -41.0, 67.0])
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(theta), -s(theta)], [0, s(theta), c(theta)]])  # (1)
    ry = np.array([[c(phi), 0, s(phi)], [0, 1, 0], [-s(phi), 0, c(phi)]])  # (2)
    rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])  # (3)
    r_zyx = rx @ ry @ rz  # (4)
    np.testing.assert_allclose(angles_to_rotation([23.0, -41.0, 67.0], PAPER_SEQUENCE), r_zyx, atol=1e-15)
    np.testing.assert_allclose(angles_to_rotation([23.0, 0, 0], "xyz"), rx, atol=1e-15)
    np.testing.assert_allclose(angles_to_rotation([0, -41.0, 0], "xyz"), ry, atol=1e-15)
    np.testing.assert_allclose(angles_to_rotation([0, 0, 67.0], "xyz"), rz, atol=1e-15)
    np.testing.assert_allclose(rotation_to_angles(r_zyx, PAPER_SEQUENCE), [23.0, -41.0, 67.0], atol=1e-12)
    assert PAPER_SEQUENCE.sequence == "xyz" and PAPER_SEQUENCE.intrinsic


def test_sequences_constant() -> None:
    assert len(SEQUENCES) == 12 == len(set(SEQUENCES))
    assert sorted(CARDAN) == sorted(["xyz", "xzy", "yxz", "yzx", "zxy", "zyx"])
    assert sorted(EULER) == sorted(["xyx", "xzx", "yxy", "yzy", "zxz", "zyz"])


# ---------------------------------------------------------------- against scipy


@pytest.mark.parametrize("intrinsic", [True, False])
@pytest.mark.parametrize("seq", SEQUENCES)
def test_matrices_match_scipy(seq: str, intrinsic: bool) -> None:
    ang = _random_angles(np.random.default_rng(len(seq) + intrinsic), seq, 200)
    ours = angles_to_rotation(ang, seq, intrinsic=intrinsic)
    ref = Rotation.from_euler(_scipy_name(seq, intrinsic), ang, degrees=True).as_matrix()
    np.testing.assert_allclose(ours, ref, atol=1e-14)


@pytest.mark.parametrize("intrinsic", [True, False])
@pytest.mark.parametrize("seq", SEQUENCES)
def test_decomposition_matches_scipy(seq: str, intrinsic: bool) -> None:
    rot = Rotation.random(300, random_state=np.random.default_rng(7))
    ref = rot.as_euler(_scipy_name(seq, intrinsic), degrees=True)
    keep = (np.abs(ref[:, 1]) < 85) if seq[0] != seq[2] else ((ref[:, 1] > 5) & (ref[:, 1] < 175))
    ours = rotation_to_angles(rot.as_matrix()[keep], seq, intrinsic=intrinsic, unwrap=False)
    np.testing.assert_allclose(ours, ref[keep], atol=1e-9)


def test_extrinsic_is_reversed_intrinsic() -> None:
    ang = np.array([[12.0, -33.0, 71.0]])
    for seq in SEQUENCES:
        np.testing.assert_allclose(
            angles_to_rotation(ang, seq, intrinsic=False), angles_to_rotation(ang[:, ::-1], seq[::-1]), atol=1e-15
        )


# ---------------------------------------------------------------- round trips


@settings(max_examples=150, deadline=None)
@given(
    seq=st.sampled_from(SEQUENCES),
    intrinsic=st.booleans(),
    a=st.floats(-179.0, 179.0),
    c=st.floats(-179.0, 179.0),
    u=st.floats(0.0, 1.0),
)
def test_round_trip_hypothesis(seq: str, intrinsic: bool, a: float, c: float, u: float) -> None:
    # middle angle kept 4 degrees from its singular values (outside the 3-degree warning zone)
    b = -86.0 + 172.0 * u if seq[0] != seq[2] else 4.0 + 172.0 * u
    r = angles_to_rotation([a, b, c], seq, intrinsic=intrinsic)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        back = rotation_to_angles(r, seq, intrinsic=intrinsic)
    np.testing.assert_allclose(back, [a, b, c], atol=1e-9)
    np.testing.assert_allclose(angles_to_rotation(back, seq, intrinsic=intrinsic), r, atol=1e-13)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_radians_option(seq: str) -> None:
    ang = np.deg2rad(_random_angles(np.random.default_rng(1), seq, 20))
    r = angles_to_rotation(ang, seq, degrees=False)
    np.testing.assert_allclose(r, angles_to_rotation(np.rad2deg(ang), seq), atol=1e-15)
    np.testing.assert_allclose(rotation_to_angles(r, seq, degrees=False, unwrap=False), ang, atol=1e-12)


# ---------------------------------------------------------------- relative rotation, joint angles


def test_relative_rotation_brute_force() -> None:
    rng = np.random.default_rng(4)
    p = Rotation.random(25, random_state=rng).as_matrix()
    c = Rotation.random(25, random_state=rng).as_matrix()
    rel = relative_rotation(p, c)
    for t in range(25):
        np.testing.assert_allclose(rel[t], p[t].T @ c[t], atol=1e-15)
    # child expressed in the parent frame: parent @ rel recovers the child
    np.testing.assert_allclose(p @ rel, c, atol=1e-14)
    assert relative_rotation(p[0], c[0]).shape == (3, 3)


@pytest.mark.parametrize("intrinsic", [True, False])
@pytest.mark.parametrize("seq", ["xyz", "zxy", "yzx", "zyz", "xzx"])
def test_joint_angles_equals_decomposed_relative_rotation(seq: str, intrinsic: bool) -> None:
    rng = np.random.default_rng(9)
    p = Rotation.random(2000, random_state=rng).as_matrix()
    c = Rotation.random(2000, random_state=rng).as_matrix()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)  # random rotations include near-singular ones
        expected = rotation_to_angles(relative_rotation(p, c), seq, intrinsic=intrinsic, unwrap=False)
        got = joint_angles(p, c, seq, intrinsic=intrinsic, unwrap=False)
    np.testing.assert_allclose(got, expected, atol=1e-9)


def test_exact_angle_recovery_from_synthetic_markers() -> None:
    """Markers built from known segment frames and known joint angles give those angles back."""
    rng = np.random.default_rng(21)
    n = 400
    t = np.linspace(0.0, 4.0, n)
    truth = np.column_stack(
        [65.0 * (1 - np.cos(2 * np.pi * t / 2)), 8.0 * np.sin(2 * np.pi * t), -5.0 + 3.0 * np.cos(np.pi * t)]
    )
    parent = Rotation.random(n, random_state=rng).as_matrix()
    child = parent @ angles_to_rotation(truth, PAPER_SEQUENCE)
    hip = rng.normal(size=(n, 3))

    def markers(frames: np.ndarray, origin: np.ndarray) -> tuple[np.ndarray, ...]:
        local = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -0.42], [0.08, 0.0, -0.2]])  # Z points up the limb
        lab = origin[:, None, :] + np.einsum("nij,mj->nmi", frames, local)
        return lab[:, 1], lab[:, 0], lab[:, 2]  # z_start (distal), z_end (proximal), plane

    knee = hip + parent @ np.array([0.0, 0.0, -0.42])
    f_parent = segment_frames(*markers(parent, hip))
    f_child = segment_frames(*markers(child, knee))
    np.testing.assert_allclose(f_parent.rotation, parent, atol=1e-12)
    got = joint_angles(f_parent.rotation, f_child.rotation)
    np.testing.assert_allclose(got, truth, rtol=0, atol=1e-11)  # degrees; observed ~2.5e-13


# ---------------------------------------------------------------- gimbal lock


@pytest.mark.parametrize("seq", SEQUENCES)
def test_gimbal_warning_and_consistent_answer(seq: str) -> None:
    singular = 90.0 if seq[0] != seq[2] else 0.0
    ang = np.array([[20.0, 40.0, 30.0]] * 6)
    ang[:, 1] = [40.0, singular - 1.0, singular, 40.0, singular + 0.5, 40.0]
    if seq[0] == seq[2]:
        ang[:, 1] = np.abs(ang[:, 1])
    r = angles_to_rotation(ang, seq)
    with pytest.warns(GimbalLockWarning) as record:
        back = rotation_to_angles(r, seq)
    assert len(record) == 1
    assert "[1, 2, 4 (3 frame(s))]" in str(record[0].message)
    # exactly singular frame: third angle set to 0 and the matrix is reproduced
    assert back[2, 2] == 0.0
    np.testing.assert_allclose(angles_to_rotation(back, seq), r, atol=1e-7)
    # far from the singularity the angles are exact
    np.testing.assert_allclose(back[[0, 3, 5]], ang[[0, 3, 5]], atol=1e-10)


def test_gimbal_lock_at_180_for_euler() -> None:
    r = angles_to_rotation([[30.0, 180.0, 10.0]], "zxz")
    with pytest.warns(GimbalLockWarning, match="0 or 180"):
        back = rotation_to_angles(r, "zxz")
    np.testing.assert_allclose(back[0, 1], 180.0, atol=1e-6)
    np.testing.assert_allclose(angles_to_rotation(back, "zxz"), r, atol=1e-7)


def test_gimbal_tolerance_parameter() -> None:
    r = angles_to_rotation([[0.0, 85.0, 0.0]], "xyz")
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        rotation_to_angles(r)  # 5 degrees away: outside the default 3-degree zone
    with pytest.warns(GimbalLockWarning, match="within 6 degrees"):
        rotation_to_angles(r, gimbal_tol_deg=6.0)


# ---------------------------------------------------------------- unwrapping and NaN


def test_unwrap_first_and_third_angles() -> None:
    n = 200
    first = np.linspace(150.0, 250.0, n)  # crosses 180
    third = np.linspace(-100.0, -300.0, n)  # crosses -180
    middle = 30.0 * np.sin(np.linspace(0, 3, n))
    r = angles_to_rotation(np.column_stack([first, middle, third]), "zxy")
    got = rotation_to_angles(r, "zxy")
    np.testing.assert_allclose(got, np.column_stack([first, middle, third]), atol=1e-9)
    wrapped = rotation_to_angles(r, "zxy", unwrap=False)
    assert wrapped[:, [0, 2]].max() <= 180.0 and wrapped[:, [0, 2]].min() > -180.0
    circular = (wrapped - got + 180.0) % 360.0 - 180.0  # difference modulo whole turns
    np.testing.assert_allclose(circular, 0.0, atol=1e-9)
    assert np.abs(wrapped - got).max() > 359.0  # and unwrapping really changed something


def test_nan_frames_stay_nan_and_gaps_are_bridged() -> None:
    n = 100
    first = np.linspace(160.0, 200.0, n)
    r = angles_to_rotation(np.column_stack([first, np.full(n, 10.0), np.full(n, -20.0)]), "xyz")
    r[40:45] = np.nan
    r[49:52] = np.nan  # this gap spans the +-180 crossing (frame ~50): unwrapping must bridge it
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = joint_angles(np.eye(3), r)
    gap = np.zeros(n, dtype=bool)
    gap[40:45] = gap[49:52] = True
    assert np.isnan(got[gap]).all()
    np.testing.assert_allclose(got[~gap, 0], first[~gap], atol=1e-9)


# ---------------------------------------------------------------- bad input


def test_bad_sequence_lists_valid_ones() -> None:
    with pytest.raises(ValueError, match="valid sequences are xyz, xzy"):
        angles_to_rotation([0, 0, 0], "xxy")
    with pytest.raises(ValueError, match="unknown rotation sequence 'abc'"):
        rotation_to_angles(np.eye(3), "abc")
    with pytest.raises(TypeError, match="sequence must be a string"):
        joint_angles(np.eye(3), np.eye(3), 3)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="contradicts"):
        rotation_to_angles(np.eye(3), RotationSequence("xyz", intrinsic=True), intrinsic=False)
    # scipy's upper-case convention is refused with a translation, not silently accepted
    with pytest.raises(ValueError, match="sequence='zxz', intrinsic=True"):
        rotation_to_angles(np.eye(3), "ZXZ")


def test_not_a_rotation_is_rejected() -> None:
    rng = np.random.default_rng(0)
    r = Rotation.random(10, random_state=rng).as_matrix()
    r[3] *= 1.01
    r[7] = r[7][:, [1, 0, 2]]  # swapped axes: det = -1
    with pytest.raises(ValueError, match=r"not a rotation matrix .* \[3, 7 \(2 frame"):
        rotation_to_angles(r)
    with pytest.raises(ValueError, match="r_child is not a rotation"):
        joint_angles(np.eye(3), r)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        assert rotation_to_angles(r, check=False).shape == (10, 3)  # check=False skips the guard


@pytest.mark.parametrize(
    ("call", "exc", "pattern"),
    [
        (lambda: rotation_to_angles(np.zeros((4, 3))), ValueError, r"shape \(n_frames, 3, 3\)"),
        (lambda: angles_to_rotation(np.zeros((4, 2))), ValueError, r"angles must have shape \(n_frames, 3\)"),
        (lambda: angles_to_rotation("abc"), TypeError, "angles must be numeric"),
        (lambda: rotation_to_angles(np.eye(3), gimbal_tol_deg=95), ValueError, r"gimbal_tol_deg must be in"),
        (lambda: joint_angles(np.tile(np.eye(3), (3, 1, 1)), np.tile(np.eye(3), (4, 1, 1))), ValueError, "same number"),
        (lambda: relative_rotation(np.tile(np.eye(3), (3, 1, 1)), np.tile(np.eye(3), (4, 1, 1))), ValueError, "same"),
    ],
)
def test_bad_input(call, exc: type, pattern: str) -> None:
    with pytest.raises(exc, match=pattern):
        call()


def test_blocking_and_threads_do_not_change_results(monkeypatch: pytest.MonkeyPatch) -> None:
    from mocapfda import frames

    rng = np.random.default_rng(12)
    n = frames.CHUNK * 4 + 100
    p = Rotation.random(n, random_state=rng).as_matrix()
    c = Rotation.random(n, random_state=rng).as_matrix()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "2")
        whole = joint_angles(p, c)
        monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "1")
        serial = joint_angles(p, c)
        tail = joint_angles(p[frames.CHUNK - 3 :], c[frames.CHUNK - 3 :], unwrap=False)
        wrapped = joint_angles(p, c, unwrap=False)
    np.testing.assert_array_equal(whole, serial)
    np.testing.assert_array_equal(wrapped[frames.CHUNK - 3 :], tail)
    # the fast unwrap agrees with numpy's
    np.testing.assert_allclose(whole[:, [0, 2]], np.unwrap(wrapped[:, [0, 2]], period=360.0, axis=0), atol=1e-9)


def test_joint_angles_accepts_segment_frames() -> None:
    from mocapfda.frames import SegmentFrames

    rng = np.random.default_rng(31)
    zs, ze, pl = (rng.normal(size=(50, 3)) for _ in range(3))
    a = segment_frames(zs, ze, pl, min_angle_deg=0.01)
    b = segment_frames(ze, pl, zs, min_angle_deg=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        np.testing.assert_array_equal(joint_angles(a, b), joint_angles(a.rotation, b.rotation))
    # a hand-made SegmentFrames is not trusted: its matrices are still checked
    garbage = SegmentFrames(np.tile(2.0 * np.eye(3), (50, 1, 1)), np.zeros((50, 3)))
    with pytest.raises(ValueError, match="r_child is not a rotation"):
        joint_angles(a, garbage)
