"""Robot-arm experiment: noise model, simulation ground truth, angle recovery, cycles, filter, metrics.

Expected values come from closed forms written out here (rotation matrices,
marker geometry, phase equations) or from brute-force loops, never from the
code under test.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from mocapfda.simulate.noise import (
    DEPTH_TO_LATERAL,
    add_codamotion_noise,
    as_generator,
    codamotion_noise,
    depth_sd_mm,
)
from mocapfda.simulate.robot_arm import (
    MARKER_NAMES,
    FlexionProgram,
    RobotArmGeometry,
    body_rotations,
    placement_displacements,
    simulate_robot_arm,
)

M = {name: i for i, name in enumerate(MARKER_NAMES)}


def rx(theta_deg: np.ndarray) -> np.ndarray:
    """The paper's equation (1), written out: rotation about X by theta."""
    t = np.deg2rad(np.asarray(theta_deg, dtype=float))
    out = np.zeros(t.shape + (3, 3))
    out[..., 0, 0] = 1
    out[..., 1, 1], out[..., 1, 2] = np.cos(t), -np.sin(t)
    out[..., 2, 1], out[..., 2, 2] = np.sin(t), np.cos(t)
    return out


# --------------------------------------------------------------------------- noise model


def test_noise_sd_per_axis_matches_codamotion_figures():
    eps = codamotion_noise((200_000, 3), seed=1)
    sd_mm = eps.std(axis=0) * 1000
    # 200k draws: relative standard error of an SD is 1/sqrt(2n) ~ 0.16 %
    np.testing.assert_allclose(sd_mm, [0.05, 0.3, 0.05], rtol=0.01)
    assert abs(eps.mean(axis=0)).max() < 5 * 0.3e-3 / np.sqrt(200_000)
    # independent coordinates
    assert abs(np.corrcoef(eps.T)[np.triu_indices(3, 1)]).max() < 0.01


def test_noise_depth_axis_and_scaling():
    eps = codamotion_noise((100_000, 3), lateral_mm=0.1, depth_axis=2, seed=2)
    np.testing.assert_allclose(eps.std(axis=0) * 1000, [0.1, 0.1, 0.6], rtol=0.02)
    eps = codamotion_noise((100_000, 3), lateral_mm=0.1, depth_mm=0.1, seed=2)
    np.testing.assert_allclose(eps.std(axis=0) * 1000, [0.1, 0.1, 0.1], rtol=0.02)
    assert DEPTH_TO_LATERAL == pytest.approx(6.0)
    assert depth_sd_mm(0.05) == 0.3 and depth_sd_mm(0.0) == 0.0


def test_noise_is_seeded_and_off_at_zero():
    a = codamotion_noise((7, 4, 3), seed=5)
    b = codamotion_noise((7, 4, 3), seed=5)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, codamotion_noise((7, 4, 3), seed=6))
    assert np.all(codamotion_noise((7, 3), lateral_mm=0.0, seed=5) == 0)
    # the stream consumed from a shared generator does not depend on the level
    g1, g2 = as_generator(9), as_generator(9)
    codamotion_noise((10, 3), lateral_mm=0.0, seed=g1)
    codamotion_noise((10, 3), lateral_mm=1.0, seed=g2)
    assert g1.random() == g2.random()
    p = np.ones((3, 3))
    q = add_codamotion_noise(p, seed=0)
    assert np.all(p == 1) and q.shape == p.shape and not np.array_equal(p, q)


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(shape=(5, 2)), ValueError, "last axis"),
        (dict(shape=(5, 3), lateral_mm=-1.0), ValueError, "lateral_mm"),
        (dict(shape=(5, 3), depth_mm=float("nan")), ValueError, "depth_mm"),
        (dict(shape=(5, 3), lateral_mm="0.1"), TypeError, "lateral_mm"),
        (dict(shape=(5, 3), depth_axis=3), ValueError, "depth_axis"),
        (dict(shape=(5, 3), seed=1.5), TypeError, "seed"),
        (dict(shape=(5, 3), seed=-1), ValueError, "seed"),
    ],
)
def test_noise_rejects_bad_input(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        codamotion_noise(**{"seed": 0, **kwargs})


# --------------------------------------------------------------------------- programme and geometry


def test_program_angle_range_and_exact_max_flexion_times():
    p = FlexionProgram(speed_variation=0.3)
    t = p.time()
    assert t.shape == (3000,) and t[1] - t[0] == pytest.approx(1 / 200)
    theta = p.angle_deg()
    assert theta.min() >= 0 and theta.max() <= 130 and np.ptp(theta) > 129.9
    ev = p.max_flexion_times()
    # closed form of the phase: at maximal flexion phi = pi (2k + 1), theta = 130
    T, D, a = 2.5, 15.0, 0.3
    phi = 2 * np.pi * (ev / T + a * D / (2 * np.pi * T) * (1 - np.cos(2 * np.pi * ev / D)))
    np.testing.assert_allclose(phi, np.pi * (2 * np.arange(len(ev)) + 1), rtol=0, atol=1e-9)
    np.testing.assert_allclose(p.angle_deg(ev), 130.0, atol=1e-9)
    # speed varies: cycle lengths differ by several percent
    periods = np.diff(ev)
    assert np.ptp(periods) / periods.mean() > 0.1
    # constant speed: one peak every 2.5 s, starting at 1.25 s
    np.testing.assert_allclose(FlexionProgram(speed_variation=0.0).max_flexion_times(), 1.25 + 2.5 * np.arange(6))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(range_deg=190.0), "range_deg"),
        (dict(speed_variation=1.0), "speed_variation"),
        (dict(duration_s=3.0), "two cycles"),
        (dict(fs=0.0), "fs"),
    ],
)
def test_program_rejects_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        FlexionProgram(**kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(rb1_length_m=0.05), "no room"),
        (dict(hinge_marker_body="rb3"), "hinge_marker_body"),
        (dict(hinge_position_m=(0.0, 1.0)), "hinge_position_m"),
        (dict(plate_offset_m=-0.01), "plate_offset_m"),
    ],
)
def test_geometry_rejects_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        RobotArmGeometry(**kwargs)


def test_placement_displacements_exact_radius_in_plane_uniform_direction():
    d = placement_displacements(400, 5, 0.02, seed=3)
    assert d.shape == (400, 5, 3)
    np.testing.assert_array_equal(d[..., 0], 0.0)  # never along the hinge axis (out of plane)
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 0.02, rtol=1e-12)
    direction = np.arctan2(d[..., 2], d[..., 1]).ravel() % (2 * np.pi)
    assert stats.kstest(direction, stats.uniform(0, 2 * np.pi).cdf).pvalue > 1e-3
    np.testing.assert_array_equal(d, placement_displacements(400, 5, 0.02, seed=3))
    with pytest.raises(ValueError, match="radius_m"):
        placement_displacements(2, 5, -0.01, seed=0)


def test_forward_kinematics_rigid_bodies_and_marker_one_height():
    g = RobotArmGeometry()
    rec = simulate_robot_arm(3, 0.02, noise_mm=0.0, seed=4)
    x = rec.markers
    dist = lambda a, b: np.linalg.norm(x[:, :, M[a]] - x[:, :, M[b]], axis=-1)
    # markers stuck to the same body keep their distances over the recording
    for a, b in [("m1", "m2"), ("m4", "m5"), ("m3", "m4"), ("m3", "m5")]:
        d = dist(a, b)
        np.testing.assert_allclose(d - d[:, :1], 0.0, atol=1e-12)
    # the displaced hinge marker is stuck to RB1, so its distance to RB2's markers changes
    assert np.ptp(dist("m1", "m3"), axis=1).min() > 1e-4
    # RB1 is fixed in the laboratory
    np.testing.assert_allclose(np.ptp(x[:, :, [M["m4"], M["m5"], M["m3"]]], axis=1), 0, atol=1e-12)
    # nominal markers: marker #1 is (L2 - 3 cm) below the hinge at extension, height hinge_z - d cos(theta)
    ref = simulate_robot_arm(1, 0.0, noise_mm=0.0, seed=4)
    z1 = ref.marker("m1")[0, :, 2]
    expected = g.hinge_position_m[2] - (g.rb2_length_m - g.end_offset_m) * np.cos(np.deg2rad(ref.angle_deg))
    np.testing.assert_allclose(z1, expected, atol=1e-12)
    # all markers lie in the plane facing the camera (constant lab Y)
    np.testing.assert_allclose(ref.markers[..., 1], g.hinge_position_m[1] - g.face_offset_m, atol=1e-12)


def test_simulation_is_seeded_and_validates():
    a = simulate_robot_arm(2, 0.01, seed=11)
    b = simulate_robot_arm(2, 0.01, seed=11)
    np.testing.assert_array_equal(a.markers, b.markers)
    assert not np.array_equal(a.markers, simulate_robot_arm(2, 0.01, seed=12).markers)
    with pytest.raises(ValueError, match="n_sessions"):
        simulate_robot_arm(0, 0.01, seed=0)
    with pytest.raises(ValueError, match="not both"):
        simulate_robot_arm(1, 0.01, displacements=np.zeros((1, 5, 3)), seed=0)
    with pytest.raises(ValueError, match="shape"):
        simulate_robot_arm(1, displacements=np.zeros((1, 4, 3)), seed=0)
    with pytest.raises(TypeError, match="geometry"):
        simulate_robot_arm(1, geometry="big", seed=0)
    with pytest.raises(ValueError, match="unknown marker"):
        a.marker("m9")
    with pytest.raises(ValueError, match="unknown body"):
        a.frame_markers("rb3")


# --------------------------------------------------------------------------- markers -> frames -> angles


def _frames(rec, body):
    from mocapfda.frames import segment_frames

    zs, ze, pl = (m.reshape(-1, 3) for m in rec.frame_markers(body))
    return segment_frames(zs, ze, pl, plane_axis="y").rotation.reshape(rec.n_sessions, -1, 3, 3)


def test_true_frames_are_the_papers_rx_rotation():
    theta = np.linspace(0, 130, 27)
    r1, r2 = body_rotations(theta)
    np.testing.assert_allclose(np.swapaxes(r1, -1, -2) @ r2, rx(theta), atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(r2), 1.0)


def test_clean_nominal_markers_give_the_programmed_angle_exactly():
    from mocapfda.experiments.robot_arm import measure_angles

    rec = simulate_robot_arm(1, 0.0, noise_mm=0.0, program=FlexionProgram(speed_variation=0.2), seed=0)
    r1_true, r2_true = body_rotations(rec.angle_deg)
    np.testing.assert_allclose(_frames(rec, "rb1")[0], r1_true, atol=1e-12)
    np.testing.assert_allclose(_frames(rec, "rb2")[0], r2_true, atol=1e-12)
    ang = measure_angles(rec)
    assert ang.shape == (1, 3000, 3)
    np.testing.assert_allclose(ang[0, :, 0], rec.angle_deg, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ang[0, :, 1:], 0.0, atol=1e-9)


def test_rigidly_moved_marker_gives_constant_offset_from_geometry():
    """Marker #1 moved in RB2's plane tilts RB2's long axis by a constant atan2(dy, d - dz)."""
    from mocapfda.experiments.robot_arm import measure_angles

    g = RobotArmGeometry()
    disp = np.zeros((2, 5, 3))
    disp[0, M["m1"]] = [0.0, 0.006, 0.008]  # 1 cm
    disp[1, M["m1"]] = [0.0, -0.02, 0.0]  # 2 cm
    rec = simulate_robot_arm(2, displacements=disp, noise_mm=0.0, seed=0)
    d = g.rb2_length_m - g.end_offset_m  # nominal m1 -> hinge distance
    offset = np.degrees(np.arctan2(disp[:, M["m1"], 1], d - disp[:, M["m1"], 2]))
    flex = measure_angles(rec)[..., 0]
    np.testing.assert_allclose(flex - rec.angle_deg, np.broadcast_to(offset[:, None], flex.shape), atol=1e-9)


def test_displaced_hinge_marker_gives_flexion_dependent_error_from_geometry():
    """The hinge marker stuck to RB1 is seen from RB2 at Rx(-theta) dh: the error depends on theta."""
    from mocapfda.experiments.robot_arm import measure_angles

    g = RobotArmGeometry()
    dh = np.array([0.0, 0.012, -0.016])  # 2 cm in the plane
    disp = np.zeros((1, 5, 3))
    disp[0, M["m3"]] = dh
    rec = simulate_robot_arm(1, displacements=disp, noise_mm=0.0, seed=0)
    m1 = g.nominal_local()[M["m1"]]
    # brute force per frame: RB2's measured long axis in RB2 coordinates
    expected = np.empty_like(rec.angle_deg)
    for i, th in enumerate(rec.angle_deg):
        z = rx(-th) @ (g.nominal_local()[M["m3"]] + dh) - m1
        expected[i] = th + np.degrees(np.arctan2(-z[1], z[2]))
    flex = measure_angles(rec)[0, :, 0]
    np.testing.assert_allclose(flex, expected, atol=1e-9)
    assert np.ptp(flex - rec.angle_deg) > 1.0  # not a constant offset


# --------------------------------------------------------------------------- cycles


@pytest.mark.parametrize("speed_variation", [0.0, 0.25])  # 0.25: cycles differ by ~45 % in length
def test_cycles_from_marker_one_height_match_programmed_maxima(speed_variation):
    from mocapfda.cycles import find_cycle_events

    program = FlexionProgram(speed_variation=speed_variation)
    rec = simulate_robot_arm(4, 0.02, noise_mm=0.05, program=program, seed=21)
    exact = rec.max_flexion_times_s * rec.fs  # in samples
    for z in rec.marker("m1")[..., 2]:
        events = np.asarray(find_cycle_events(z, rec.fs, kind="max"), dtype=float)
        assert events.shape == exact.shape  # no spurious or missed maxima despite noise
        # the maximum of a flat peak under noise, refined: within a sample of the truth
        assert np.abs(events - exact).max() < 1.0


def test_truth_and_clean_reference_are_the_programmed_mean_cycle():
    from mocapfda.experiments.robot_arm import robot_arm_session_curves

    c = robot_arm_session_curves(1.0, n_sessions=3, seed=0, noise_mm=0.0, n_points=51)
    p = FlexionProgram()
    ev = p.max_flexion_times()
    # brute force: the closed-form programme evaluated on each cycle's own time axis, averaged
    brute = np.mean([p.angle_deg(np.linspace(a, b, 51)) for a, b in zip(ev[:-1], ev[1:])], axis=0)
    np.testing.assert_allclose(c.argvals, np.linspace(0, 100, 51))
    # linear interpolation between 5 ms samples errs by at most theta'' h^2 / 8 ~ 1e-3 deg
    np.testing.assert_allclose(c.truth, brute, atol=3e-3)
    assert c.reference_error_deg < 1e-9
    # the reference's cycles come from detected (not exact) maxima: sub-sample agreement
    np.testing.assert_allclose(c.reference, c.truth, atol=0.05)
    assert c.sessions.shape == (3, 51) and np.all(c.n_cycles == len(ev) - 1)


def test_session_curves_differ_from_reference_by_the_placement_error():
    from mocapfda.experiments.robot_arm import robot_arm_session_curves

    c1 = robot_arm_session_curves(1.0, n_sessions=10, seed=5, noise_mm=0.0)
    c2 = robot_arm_session_curves(2.0, n_sessions=10, seed=5, noise_mm=0.0)
    dev1 = np.abs(c1.sessions - c1.reference).mean()
    dev2 = np.abs(c2.sessions - c2.reference).mean()
    # r / (segment length ~ 0.33 m) is ~1.7 deg per segment for 1 cm; two segments, several markers
    assert 0.3 < dev1 < 6.0 and 0.6 < dev2 < 12.0
    np.testing.assert_array_equal(c1.reference, c2.reference)  # one reference recording for all radii


# --------------------------------------------------------------------------- the filter and the metrics


def _grid_pca_filter(x: np.ndarray, argvals: np.ndarray, n_keep: int, centred: bool) -> np.ndarray:
    """Independent f-PCA filter on the grid: trapezoid-weighted SVD, keep n_keep modes."""
    w = np.full(argvals.size, argvals[1] - argvals[0])
    w[[0, -1]] /= 2
    mean = x.mean(axis=0) if centred else np.zeros(x.shape[1])
    u, s, vt = np.linalg.svd((x - mean) * np.sqrt(w), full_matrices=False)
    return mean + (u[:, :n_keep] * s[:n_keep]) @ vt[:n_keep] / np.sqrt(w)


def _variation(x: np.ndarray, ref: np.ndarray) -> float:
    # the paper's definition, written out: per session sum |x - ref| / n, averaged over sessions
    return float(np.mean([np.sum(np.abs(row - ref)) / ref.size for row in x]))


@pytest.fixture(scope="module")
def default_result():
    from mocapfda.experiments.robot_arm import run_robot_arm

    return run_robot_arm(radii=(1.0, 2.0), n_sessions=10, seed=0)


def test_filter_reduces_variation_as_an_independent_grid_fpca_does(default_result):
    res = default_result
    for row, c, after in zip(res.rows, res.curves, res.filtered):
        assert row.before_deg == pytest.approx(_variation(c.sessions, c.reference), rel=1e-12)
        assert row.after_deg == pytest.approx(_variation(after, c.reference), rel=1e-12)
        assert row.truth_before_deg == pytest.approx(_variation(c.sessions, c.truth), rel=1e-12)
        assert row.reduction_pct == pytest.approx(100 * (row.before_deg - row.after_deg) / row.before_deg)
        assert row.after_deg < row.before_deg
        # the basis-fitted filter agrees with a grid SVD of the same curves (the curves are smooth)
        brute = _grid_pca_filter(c.sessions, c.argvals, 1, centred=True)
        assert row.after_deg == pytest.approx(_variation(brute, c.reference), abs=0.02)
        # the filter moves each session only along the discarded modes: the session mean is kept
        np.testing.assert_allclose(after.mean(axis=0), c.sessions.mean(axis=0), atol=1e-8)
    assert [r.paper_before_deg for r in res.rows] == [2.02, 5.69]
    assert [r.paper_after_deg for r in res.rows] == [0.76, 2.10]


def test_keeping_every_mode_leaves_the_variation_unchanged():
    from mocapfda.experiments.robot_arm import run_robot_arm

    res = run_robot_arm(radii=(1.0,), n_sessions=4, seed=2, n_components=3)  # centred: N - 1 = 3 modes
    row = res.rows[0]
    np.testing.assert_allclose(res.filtered[0], res.curves[0].sessions, atol=1e-8)
    assert row.reduction_pct == pytest.approx(0.0, abs=1e-6)


def test_uncentred_filter_matches_independent_grid_fpca():
    from mocapfda.experiments.robot_arm import run_robot_arm

    res = run_robot_arm(radii=(2.0,), n_sessions=6, seed=4, centering=False, noise_mm=0.0)
    c, after = res.curves[0], res.filtered[0]
    brute = _grid_pca_filter(c.sessions, c.argvals, 1, centred=False)
    assert _variation(after, c.reference) == pytest.approx(_variation(brute, c.reference), abs=0.02)
    assert res.reference_error_deg < 1e-9


def test_radius_seeds_are_independent_and_reproducible(default_result):
    from mocapfda.experiments.robot_arm import run_robot_arm

    alone = run_robot_arm(radii=(2.0,), n_sessions=10, seed=0)
    np.testing.assert_array_equal(alone.curves[0].sessions, default_result.curves[1].sessions)
    assert alone.rows[0] == default_result.rows[1]
    reordered = run_robot_arm(radii=(2.0, 1.0), n_sessions=10, seed=0)
    assert reordered.rows[1] == default_result.rows[0]
    other = run_robot_arm(radii=(2.0,), n_sessions=10, seed=1)
    assert other.rows[0].before_deg != alone.rows[0].before_deg


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        (dict(radii=(-1.0,)), ValueError, "radius_cm"),
        (dict(radii=()), ValueError, "at least one"),
        (dict(radii=(1.0, 1.0)), ValueError, "distinct"),
        (dict(n_sessions=1), ValueError, "n_sessions"),
        (dict(noise_mm=-0.5), ValueError, "noise_mm"),
        (dict(seed=1.5), TypeError, "seed"),
        (dict(seed=None), TypeError, "seed"),
        (dict(n_components=-1), ValueError, "n_components must be >= 0"),
        (dict(radii=(6.0,)), ValueError, "too large for the arm's marker layout"),
    ],
)
def test_run_rejects_bad_settings(kwargs, exc, match):
    from mocapfda.experiments.robot_arm import run_robot_arm

    with pytest.raises(exc, match=match):
        run_robot_arm(**{"radii": (1.0,), "n_sessions": 3, **kwargs})


def test_docstring_examples_run():
    import doctest

    import mocapfda.experiments._report as report
    import mocapfda.experiments.robot_arm as experiment
    from mocapfda.simulate import noise, robot_arm

    for module in (noise, robot_arm, experiment, report):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.attempted > 0 and result.failed == 0, module.__name__


def test_sweep_uses_the_same_sessions_as_the_run():
    from mocapfda.experiments.robot_arm import run_robot_arm, sweep_robot_arm

    df = sweep_robot_arm(
        radii=(1.0, 2.0), seeds=(3,), n_components=(1, 2), centering=(True, False), noise_mm=(0.05,), n_sessions=5
    )
    assert len(df) == 2 * 2 * 2
    for centred in (True, False):
        res = run_robot_arm(radii=(1.0, 2.0), n_sessions=5, seed=3, n_components=2, centering=centred)
        for row in res.rows:
            hit = df[(df.radius_cm == row.radius_cm) & (df.centering == centred) & (df.n_components == 2)]
            assert hit.before_deg.item() == row.before_deg and hit.after_deg.item() == row.after_deg
    # filter settings are compared on identical sessions: one "before" per (seed, radius)
    assert df.groupby("radius_cm").before_deg.nunique().tolist() == [1, 1]


@settings(max_examples=25, deadline=None)
@given(
    rb2_length=st.floats(0.2, 0.6),
    direction=st.floats(0, 2 * np.pi),
    radius=st.floats(0.001, 0.03),
    range_deg=st.floats(30, 170),
)
def test_rigid_offset_law_holds_for_any_geometry(rb2_length, direction, radius, range_deg):
    """Marker #1 moved by r at angle a in RB2's plane: flexion error = atan2(r cos a, d - r sin a), constant."""
    from mocapfda.experiments.robot_arm import measure_angles

    g = RobotArmGeometry(rb2_length_m=rb2_length)
    program = FlexionProgram(range_deg=range_deg, duration_s=5.5)
    disp = np.zeros((1, 5, 3))
    disp[0, M["m1"], 1:] = radius * np.cos(direction), radius * np.sin(direction)
    rec = simulate_robot_arm(1, displacements=disp, noise_mm=0.0, geometry=g, program=program, seed=0)
    d = rb2_length - g.end_offset_m
    offset = np.degrees(np.arctan2(radius * np.cos(direction), d - radius * np.sin(direction)))
    np.testing.assert_allclose(measure_angles(rec)[0, :, 0] - rec.angle_deg, offset, atol=1e-9)
