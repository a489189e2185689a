"""Tests for mocapfda.frames: Gram-Schmidt segment frames."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from mocapfda.frames import SegmentFrames, segment_frames


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


# ---------------------------------------------------------------- known frames


def test_lab_aligned_segment_gives_identity() -> None:
    f = segment_frames([0.0, 0.0, 0.0], [0.0, 0.0, 2.0], [1.0, 0.0, 1.0])
    np.testing.assert_allclose(f.rotation, np.eye(3)[None], atol=1e-15)
    np.testing.assert_allclose(f.origin, [[0.0, 0.0, 0.0]])


def test_handedness_known_configuration() -> None:
    # Long axis along lab +x, plane marker towards lab +y: X = +y, Z = +x, so a
    # right-handed Y = Z x X = x x y = +z.
    f = segment_frames([1.0, 1.0, 1.0], [3.0, 1.0, 1.0], [2.0, 4.0, 1.0])
    expected = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])  # columns X, Y, Z
    np.testing.assert_allclose(f.rotation[0], expected, atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(f.rotation[0]), 1.0)


def test_plane_axis_y_fixes_y_axis() -> None:
    # Plane marker towards lab +y with plane_axis="y": Y = +y, Z = +z, X = Y x Z = +x.
    f = segment_frames([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 3.0, 0.2], plane_axis="y")
    np.testing.assert_allclose(f.rotation[0], np.eye(3), atol=1e-15)
    # Same markers with the default (plane fixes X): X = +y, Y = Z x X = -x.
    g = segment_frames([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 3.0, 0.2])
    np.testing.assert_allclose(g.rotation[0][:, 0], [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(g.rotation[0][:, 1], [-1.0, 0.0, 0.0], atol=1e-15)


def test_matches_textbook_gram_schmidt_loop() -> None:
    rng = np.random.default_rng(3)
    zs, ze, pl = (rng.normal(size=(50, 3)) for _ in range(3))
    f = segment_frames(zs, ze, pl, min_angle_deg=0.5)
    for t in range(50):
        z = _unit(ze[t] - zs[t])
        v = pl[t] - zs[t]
        x = _unit(v - np.dot(v, z) * z)
        y = np.cross(z, x)
        np.testing.assert_allclose(f.rotation[t], np.column_stack([x, y, z]), atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    arrays(np.float64, (3, 3), elements=st.floats(-10, 10)),
    st.sampled_from(["x", "y"]),
)
def test_orthonormal_right_handed(markers: np.ndarray, plane_axis: str) -> None:
    zs, ze, pl = markers
    d = ze - zs
    v = pl - zs
    # only configurations that are clearly non-collinear (hypothesis draws replacements)
    assume(np.linalg.norm(d) > 1e-3 and np.linalg.norm(v) > 1e-3)
    assume(np.linalg.norm(np.cross(_unit(d), v)) > 0.1 * np.linalg.norm(v))
    r = segment_frames(zs, ze, pl, plane_axis=plane_axis).rotation[0]
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(r[:, 2], _unit(d), atol=1e-12)
    # the plane marker lies in the plane of Z and the plane axis, on its positive side
    plane_col = 0 if plane_axis == "x" else 1
    other_col = 1 - plane_col
    assert abs(np.dot(v, r[:, other_col])) < 1e-9 * max(1.0, np.linalg.norm(v))
    assert np.dot(v, r[:, plane_col]) > 0


def test_recovers_known_frames_from_synthetic_markers() -> None:
    rng = np.random.default_rng(11)
    n = 500
    truth = Rotation.random(n, random_state=rng).as_matrix()
    origin = rng.normal(size=(n, 3))
    # markers in segment coordinates: two on the long axis, one in the X-Z plane at +x
    local = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.4], [0.07, 0.0, 0.25]])
    lab = origin[:, None, :] + np.einsum("nij,mj->nmi", truth, local)
    f = segment_frames(lab[:, 0], lab[:, 1], lab[:, 2])
    np.testing.assert_allclose(f.rotation, truth, atol=1e-12)
    np.testing.assert_allclose(f.origin, origin, atol=1e-12)


# ---------------------------------------------------------------- origins, helpers


def test_origin_options() -> None:
    zs, ze, pl = np.array([[0.0, 0, 0]]), np.array([[0.0, 0, 2]]), np.array([[1.0, 0, 1]])
    assert np.allclose(segment_frames(zs, ze, pl, origin="z_end").origin, ze)
    assert np.allclose(segment_frames(zs, ze, pl, origin="midpoint").origin, [[0.0, 0, 1]])
    assert np.allclose(segment_frames(zs, ze, pl, origin="plane").origin, pl)
    assert np.allclose(segment_frames(zs, ze, pl, origin=[[5.0, 6, 7]]).origin, [[5.0, 6, 7]])


def test_origin_is_a_copy() -> None:
    zs = np.array([[0.0, 0, 0]])
    f = segment_frames(zs, [0.0, 0, 2], [1.0, 0, 1])
    zs[0, 0] = 99.0
    assert f.origin[0, 0] == 0.0


def test_single_frame_marker_broadcasts() -> None:
    t = np.linspace(0, 1, 7)
    ze = np.column_stack([np.zeros(7), np.zeros(7), 1.0 + t])
    f = segment_frames([0.0, 0.0, 0.0], ze, [1.0, 0.0, 0.5])
    assert f.rotation.shape == (7, 3, 3)
    np.testing.assert_allclose(f.rotation, np.broadcast_to(np.eye(3), (7, 3, 3)), atol=1e-15)


def test_to_local_to_global_round_trip() -> None:
    rng = np.random.default_rng(5)
    truth = Rotation.random(20, random_state=rng).as_matrix()
    f = SegmentFrames(truth, rng.normal(size=(20, 3)))
    p = rng.normal(size=(20, 3))
    local = f.to_local(p)
    for t in range(20):
        np.testing.assert_allclose(local[t], truth[t].T @ (p[t] - f.origin[t]), atol=1e-12)
    np.testing.assert_allclose(f.to_global(local), p, atol=1e-12)
    # a single local point is used for every frame
    np.testing.assert_allclose(f.to_global([0.0, 0.0, 1.0]), f.origin + truth[:, :, 2], atol=1e-12)
    assert np.allclose(f.z_axis, truth[:, :, 2]) and np.allclose(f.x_axis, truth[:, :, 0])
    assert len(f) == 20


def test_segment_frames_is_immutable() -> None:
    f = segment_frames([0.0, 0, 0], [0.0, 0, 2], [1.0, 0, 1])
    with pytest.raises(ValueError):
        f.rotation[0, 0, 0] = 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.origin = np.zeros((1, 3))  # type: ignore[misc]


# ---------------------------------------------------------------- bad input


def test_collinear_markers_error_names_frames() -> None:
    n = 30
    zs = np.zeros((n, 3))
    ze = np.tile([0.0, 0.0, 1.0], (n, 1))
    pl = np.tile([1.0, 0.0, 0.5], (n, 1))
    bad = [3, 8, 9, 20, 21, 22, 27]
    pl[bad] = [0.01, 0.0, 0.5]  # ~1.1 degrees off the long axis
    pl[22] = [0.0, 0.0, -0.3]  # exactly collinear, behind z_start (anti-parallel)
    with pytest.raises(ValueError) as exc:
        segment_frames(zs, ze, pl)
    msg = str(exc.value)
    assert "3, 8, 9, 20, 21" in msg and "7 frames in total" in msg and "min_angle_deg" in msg
    assert "27" not in msg.split("...")[0]  # only the first few indices are listed
    # a smaller threshold accepts the 1.1-degree frames but not the exactly collinear one
    with pytest.raises(ValueError, match=r"\[22 \(1 frame"):
        segment_frames(zs, ze, pl, min_angle_deg=1.0)


def test_coincident_markers_error() -> None:
    with pytest.raises(ValueError, match="coincident"):
        segment_frames([[0.0, 0, 0], [1.0, 1, 1]], [[0.0, 0, 1], [1.0, 1, 1]], [[1.0, 0, 0], [2.0, 1, 1]])
    with pytest.raises(ValueError, match=r"\[0 \(1 frame"):
        segment_frames([0.0, 0, 0], [0.0, 0, 1], [0.0, 0, 0])  # plane marker on z_start


def test_nan_frames_stay_nan_without_warnings() -> None:
    rng = np.random.default_rng(2)
    n = 40
    zs, ze = np.zeros((n, 3)), np.tile([0.0, 0.0, 1.0], (n, 1))
    pl = np.column_stack([np.ones(n), rng.normal(0, 0.1, n), rng.uniform(0.2, 0.8, n)])
    clean = segment_frames(zs, ze, pl).rotation
    pl[[4, 5]] = np.nan
    ze[17, 2] = np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        f = segment_frames(zs, ze, pl)
    gap = np.zeros(n, dtype=bool)
    gap[[4, 5, 17]] = True
    assert np.isnan(f.rotation[gap]).all()
    np.testing.assert_array_equal(f.rotation[~gap], clean[~gap])


@pytest.mark.parametrize(
    ("kwargs", "exc", "pattern"),
    [
        ({"z_start": np.zeros((5, 2))}, ValueError, r"z_start must have shape \(n_frames, 3\)"),
        ({"plane": np.zeros((4, 3))}, ValueError, "same number of frames"),
        ({"z_end": "abc"}, TypeError, "z_end must be a numeric array"),
        ({"plane_axis": "z"}, ValueError, "plane_axis must be 'x' or 'y'"),
        ({"origin": "centre"}, ValueError, "origin must be one of"),
        ({"origin": np.zeros((4, 3))}, ValueError, r"origin must have shape \(5, 3\)"),
        ({"min_angle_deg": 0.0}, ValueError, r"min_angle_deg must be in \(0, 90\)"),
        ({"min_angle_deg": "big"}, TypeError, "min_angle_deg must be a number"),
    ],
)
def test_bad_input(kwargs: dict, exc: type, pattern: str) -> None:
    args = {
        "z_start": np.zeros((5, 3)),
        "z_end": np.tile([0.0, 0.0, 1.0], (5, 1)),
        "plane": np.tile([1.0, 0.0, 0.0], (5, 1)),
    }
    options = {k: kwargs.pop(k) for k in list(kwargs) if k not in args}
    args.update(kwargs)
    with pytest.raises(exc, match=pattern):
        segment_frames(args["z_start"], args["z_end"], args["plane"], **options)


def test_segment_frames_dataclass_validates_shapes() -> None:
    with pytest.raises(ValueError, match=r"rotation must have shape"):
        SegmentFrames(np.eye(3), np.zeros((1, 3)))
    with pytest.raises(ValueError, match=r"origin must have shape"):
        SegmentFrames(np.eye(3)[None], np.zeros((2, 3)))
    with pytest.raises(ValueError, match="one row per frame"):
        SegmentFrames(np.tile(np.eye(3), (3, 1, 1)), np.zeros((3, 3))).to_local(np.zeros((2, 3)))


def test_blocked_kernel_matches_across_block_boundaries(monkeypatch: pytest.MonkeyPatch) -> None:
    # more frames than a few blocks (CHUNK), so the thread pool is used: results
    # must not depend on the blocking or on the number of threads
    from mocapfda import frames

    rng = np.random.default_rng(8)
    n = frames.CHUNK * 4 + 17
    zs, ze, pl = (rng.normal(size=(n, 3)) for _ in range(3))
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "2")
    f = segment_frames(zs, ze, pl, min_angle_deg=0.01)
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "1")
    serial = segment_frames(zs, ze, pl, min_angle_deg=0.01)
    np.testing.assert_array_equal(f.rotation, serial.rotation)
    idx = np.array([0, frames.CHUNK - 1, frames.CHUNK, 3 * frames.CHUNK + 5, n - 1])
    g = segment_frames(zs[idx], ze[idx], pl[idx], min_angle_deg=0.01)
    np.testing.assert_array_equal(f.rotation[idx], g.rotation)
    # an error found in a worker thread still names the frame
    pl[3 * frames.CHUNK + 5] = zs[3 * frames.CHUNK + 5]
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "2")
    with pytest.raises(ValueError, match=str(3 * frames.CHUNK + 5)):
        segment_frames(zs, ze, pl, min_angle_deg=0.01)


def test_bad_thread_setting(monkeypatch: pytest.MonkeyPatch) -> None:
    from mocapfda import frames

    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "many")
    n = frames.CHUNK * 4
    with pytest.raises(ValueError, match="MOCAPFDA_NUM_THREADS must be a positive integer"):
        segment_frames(np.zeros((n, 3)), np.tile([0.0, 0, 1], (n, 1)), np.tile([1.0, 0, 0], (n, 1)))


def test_thread_pool_survives_fork() -> None:
    # A multiprocessing child (fork) must not reuse the parent's pool, whose
    # threads do not exist there; it would hang instead of computing.
    import multiprocessing as mp

    from mocapfda import frames

    n = frames.CHUNK * 4
    zs, ze, pl = np.zeros((n, 3)), np.tile([0.0, 0, 1], (n, 1)), np.tile([1.0, 0, 0], (n, 1))
    segment_frames(zs, ze, pl)  # creates the pool in this process
    ctx = mp.get_context("fork")
    with ctx.Pool(1) as pool:
        det = pool.apply_async(_child_det, (n,)).get(timeout=60)
    assert det == pytest.approx(1.0)


def _child_det(n: int) -> float:
    zs, ze, pl = np.zeros((n, 3)), np.tile([0.0, 0, 1], (n, 1)), np.tile([1.0, 0, 0], (n, 1))
    return float(np.linalg.det(segment_frames(zs, ze, pl).rotation[-1]))


def test_constructed_rotations_are_recognised_and_read_only() -> None:
    from mocapfda.frames import is_constructed_rotation

    f = segment_frames(np.zeros((5, 3)), np.tile([0.0, 0, 1], (5, 1)), np.tile([1.0, 0, 0], (5, 1)))
    assert is_constructed_rotation(f.rotation)
    assert is_constructed_rotation(f.rotation[1:3])  # views of it too
    assert not is_constructed_rotation(f.rotation.copy())
    assert not is_constructed_rotation(np.tile(np.eye(3), (5, 1, 1)))
    assert not is_constructed_rotation(SegmentFrames(np.tile(np.eye(3), (5, 1, 1)), np.zeros((5, 3))).rotation)
    with pytest.raises(ValueError, match="read-only"):
        f.rotation.base[0, 0, 0] = 5.0  # the underlying buffer cannot be edited either
