"""Lower-limb model and gait simulation: clean markers give back the generating angles, geometry, randomness."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from mocapfda.simulate.gait import (
    SUBJECT_TABLE,
    draw_subjects,
    generating_cycle,
    placement_displacements,
    simulate_trials,
    trial_markers,
)
from mocapfda.simulate.gait_model import (
    VARIABLES,
    Anthropometry,
    build_model,
    fourier_design,
    normative_angles,
    shift_phase,
)


@pytest.fixture(scope="module")
def subject():
    return draw_subjects(3, seed=11)[2]


@pytest.fixture(scope="module")
def trials(subject):
    return simulate_trials(subject, 3, seed=5, duration_s=2.0)


def test_variables_are_the_papers_fifteen():
    joints = ["pelvis", "hip", "knee", "ankle", "foot"]
    assert list(VARIABLES) == [f"{j}_{a}" for j in joints for a in "xyz"]


def test_clean_markers_give_back_generating_angles(trials):
    markers = trial_markers(trials, None, noise_mm=0.0)
    angles = trials.model.angles_from_markers(markers)
    assert angles.shape == trials.angles.shape[:2] + (15,)
    assert np.abs(angles[..., :12] - trials.angles).max() < 1e-9


def _scipy_order(seq: str) -> list[int]:
    return ["xyz".index(c) for c in seq]


def test_foot_angles_equal_composed_joint_rotations_by_scipy(trials):
    # independent composition with scipy's intrinsic (upper-case) sequences, in the clinical
    # orders: pelvis "ZXY", hip, knee and ankle "YXZ"; the generated angles are in x, y, z order
    gen = trials.angles[0]
    composed = Rotation.identity(gen.shape[0])
    for j, seq in enumerate(("zxy", "yxz", "yxz", "yxz")):  # pelvis (lab), hip, knee, ankle
        composed = composed * Rotation.from_euler(
            seq.upper(), gen[:, 3 * j : 3 * j + 3][:, _scipy_order(seq)], degrees=True
        )
    expected = np.empty((gen.shape[0], 3))
    expected[:, _scipy_order("yxz")] = composed.as_euler("YXZ", degrees=True)  # the foot, pitch first
    markers = trial_markers(trials, None, noise_mm=0.0)[:1]
    foot = trials.model.angles_from_markers(markers)[0, :, 12:]
    assert np.abs(foot - expected).max() < 1e-9
    # the paper's sequence stays available by name, decomposing the same rotations
    paper = trials.model.angles_from_markers(markers, sequence="xyz")[0, :, 12:]
    assert np.abs(paper - composed.as_euler("XYZ", degrees=True)).max() < 1e-9


def test_segment_lengths_follow_winter_ratios(trials, subject):
    o = trials.origins
    thigh = np.linalg.norm(o[..., 1, :] - o[..., 2, :], axis=-1)
    shank = np.linalg.norm(o[..., 2, :] - o[..., 3, :], axis=-1)
    np.testing.assert_allclose(thigh, 0.245 * subject.height_m, rtol=1e-12)
    np.testing.assert_allclose(shank, 0.246 * subject.height_m, rtol=1e-12)


def test_marker_sits_at_fixed_place_on_its_segment(trials):
    # distances between two markers of one rigid segment never change
    markers = trial_markers(trials, None, noise_mm=0.0)
    m = trials.model
    d = np.linalg.norm(markers[..., m.marker_index("RKNE"), :] - markers[..., m.marker_index("RTHI"), :], axis=-1)
    assert np.ptp(d) < 1e-12
    # ...but markers of different segments move relative to each other (the knee bends)
    d2 = np.linalg.norm(markers[..., m.marker_index("RTHI"), :] - markers[..., m.marker_index("RTIB"), :], axis=-1)
    assert np.ptp(d2) > 0.02


def test_walking_looks_like_walking(trials, subject):
    markers = trial_markers(trials, None, noise_mm=0.0)
    m = trials.model
    pelvis = trials.origins[..., 0, :]
    # progression along +X at the trial speeds
    dx = pelvis[:, -1, 0] - pelvis[:, 0, 0]
    np.testing.assert_allclose(dx / trials.time[-1], trials.speed_m_s, rtol=1e-12)
    assert np.all((trials.speed_m_s > 0.9) & (trials.speed_m_s < 1.7))
    # the feet stay above the floor and the heel touches down (within 4 cm) every stride
    heel_z = markers[..., m.marker_index("RHEE"), 2]
    assert heel_z.min() > 0.0
    assert heel_z.min() < 0.04
    assert heel_z.max() > 0.15  # heel rise in swing
    # vertical pelvis excursion of a few centimetres, pelvis near hip height
    excursion = np.ptp(pelvis[..., 2], axis=1)
    assert np.all((excursion > 0.01) & (excursion < 0.08))
    assert 0.45 * subject.height_m < pelvis[..., 2].mean() < 0.65 * subject.height_m


def test_normative_ranges_match_textbook_sagittal_curves():
    phase = np.linspace(0, 1, 1001)
    a = normative_angles(phase)
    hip_flexion = -a[:, 4]  # model sign: flexion negative about +Y (left)
    knee_flexion = a[:, 7]
    dorsiflexion = -a[:, 10]
    assert 28 < hip_flexion.max() < 38 and -15 < hip_flexion.min() < -5
    assert 55 < knee_flexion.max() < 65 and 0 < knee_flexion.min() < 10
    assert 5 < dorsiflexion.max() < 15 and -22 < dorsiflexion.min() < -12
    # peak knee flexion in swing (60-80 % of the stride), hip extension peak in late stance
    assert 0.60 < phase[np.argmax(knee_flexion)] < 0.80
    assert 0.45 < phase[np.argmin(hip_flexion)] < 0.62
    # frontal and transverse planes: a few degrees
    for col in (0, 2, 3, 5, 6, 9):
        assert np.ptp(a[:, col]) < 20


def test_fourier_design_and_phase_shift_against_closed_forms():
    p = np.array([0.1, 0.37])
    d = fourier_design(p, 2)
    expected = np.column_stack(
        [np.ones(2), np.cos(2 * np.pi * p), np.sin(2 * np.pi * p), np.cos(4 * np.pi * p), np.sin(4 * np.pi * p)]
    )
    np.testing.assert_allclose(d, expected, atol=1e-15)
    rng = np.random.default_rng(0)
    c = rng.normal(size=(12, 13))
    shifted = shift_phase(c, 0.13)
    grid = np.linspace(0, 1, 50)
    np.testing.assert_allclose(normative_angles(grid, shifted), normative_angles(grid - 0.13, c), atol=1e-12)


def test_generating_cycle_is_periodic_and_matches_first_trial_truth(subject):
    cyc = generating_cycle(subject, 101)
    assert cyc.shape == (101, 15)
    np.testing.assert_allclose(cyc[0], cyc[-1], atol=1e-9)
    np.testing.assert_allclose(cyc[:, :12], normative_angles(np.linspace(0, 1, 101), subject.coefficients), atol=1e-9)


def test_subjects_follow_paper_table_and_are_seeded():
    subs = draw_subjects(40, seed=3)
    male = np.array([s.height_m for s in subs if s.sex == "male"]) * 100
    female = np.array([s.height_m for s in subs if s.sex == "female"]) * 100
    assert len(male) == len(female) == 20
    # 20 draws: the sample mean is within 4 standard errors of the paper's mean
    for h, (mu, sd) in ((male, SUBJECT_TABLE["male"]), (female, SUBJECT_TABLE["female"])):
        assert abs(h.mean() - mu) < 4 * sd / np.sqrt(len(h))
    again = draw_subjects(40, seed=3)
    assert all(np.array_equal(a.coefficients, b.coefficients) and a.height_m == b.height_m for a, b in zip(subs, again))
    other = draw_subjects(40, seed=4)
    assert subs[0].height_m != other[0].height_m


def test_trials_seeded_and_varying_in_speed(subject):
    a = simulate_trials(subject, 4, seed=1, duration_s=1.0)
    b = simulate_trials(subject, 4, seed=1, duration_s=1.0)
    c = simulate_trials(subject, 4, seed=2, duration_s=1.0)
    assert np.array_equal(a.angles, b.angles) and np.array_equal(a.origins, b.origins)
    assert not np.array_equal(a.angles, c.angles)
    assert np.std(a.stride_time_s) > 0
    # known contacts are the integer phases
    for k in range(a.n_trials):
        ph = np.interp(a.heel_contacts_s[k], a.time, a.phase[k])
        np.testing.assert_allclose(ph, np.round(ph), atol=1e-9)


def test_placement_displacement_uniform_in_ball():
    d = placement_displacements(400, 21, 2.0, seed=0)
    r = np.linalg.norm(d, axis=-1)
    assert r.max() <= 0.02 + 1e-15
    # uniform in a ball of radius R: E|d| = 3R/4, and directions average to zero
    assert abs(r.mean() - 0.015) < 0.0003
    assert np.abs(d.mean(axis=(0, 1))).max() < 0.0005
    assert np.all(placement_displacements(2, 3, 0.0, seed=0) == 0)


def test_displaced_marker_moves_by_its_displacement_and_changes_angles(trials):
    m = trials.model
    disp = np.zeros((m.n_markers, 3))
    k = m.marker_index("RTHI")
    disp[k] = [0.0, 0.012, -0.005]
    clean = trial_markers(trials, None, noise_mm=0.0)
    moved = trial_markers(trials, disp, noise_mm=0.0)
    shift = np.linalg.norm(moved - clean, axis=-1)
    np.testing.assert_allclose(shift[..., k], 0.013, rtol=1e-10)
    assert np.all(np.delete(shift, k, axis=-1) == 0)
    a0 = m.angles_from_markers(clean)
    a1 = m.angles_from_markers(moved)
    # a wand moved sideways rotates the thigh frame about its long axis: hip and knee Z change
    assert np.abs(a1[..., 5] - a0[..., 5]).min() > 1.0
    assert np.abs(a1[..., 0:3] - a0[..., 0:3]).max() < 1e-9  # the pelvis does not see the thigh marker


def test_measurement_noise_is_small_and_seeded(trials):
    a = trial_markers(trials, None, seed=3)
    b = trial_markers(trials, None, seed=3)
    clean = trial_markers(trials, None, noise_mm=0.0)
    assert np.array_equal(a, b)
    sd = (a - clean).std(axis=(0, 1, 2))
    assert 0.00003 < sd[0] < 0.00008 and sd[1] > 3 * sd[0]  # Codamotion: depth (Y) noisiest


def test_bad_inputs_raise_clear_errors(subject):
    with pytest.raises(ValueError, match="height must be in metres"):
        Anthropometry.from_height(170.0)
    with pytest.raises(ValueError, match="markers must have shape"):
        subject.model.angles_from_markers(np.zeros((10, 5, 3)))
    with pytest.raises(ValueError, match="coefficients must have shape"):
        normative_angles([0.1], np.zeros((11, 13)))
    with pytest.raises(ValueError, match="unknown marker"):
        subject.model.marker_index("XYZ")
    with pytest.raises(ValueError, match="n_trials must be a positive int"):
        simulate_trials(subject, 0)
    with pytest.raises(TypeError, match="n_subjects must be a positive int"):
        draw_subjects(2.5)
    with pytest.raises(ValueError, match="radius_cm must be a non-negative"):
        placement_displacements(2, 3, -1.0)
    with pytest.raises(ValueError, match="duration_s and fs must be positive"):
        simulate_trials(subject, 1, duration_s=0.0)


def test_build_model_marker_set():
    m = build_model(1.7)
    assert m.n_markers == 21
    for name in ("RASI", "LASI", "SACR", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"):
        assert name in m.marker_names
    # calibrations are rotations
    for c in m.calibration:
        np.testing.assert_allclose(c @ c.T, np.eye(3), atol=1e-12)
        assert np.isclose(np.linalg.det(c), 1.0)


def test_other_sequences_decompose_like_scipy(trials):
    # a clinical flexion-first order: intrinsic "yxz" is scipy's "YXZ"
    rot = trials.rotations[:1]
    ours = trials.model.angles_from_rotations(rot, sequence="yxz")[0]
    hip_rel = np.einsum("fji,fjk->fik", rot[0, :, 0], rot[0, :, 1])  # R_pelvis^T R_thigh
    expected = Rotation.from_matrix(hip_rel).as_euler("YXZ", degrees=True)
    np.testing.assert_allclose(ours[:, 3:6], expected, atol=1e-9)
