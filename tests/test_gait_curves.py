"""gait_session_curves: the simulated design end to end up to the session curves."""

from __future__ import annotations

import numpy as np
import pytest

from mocapfda.experiments.gait.curves import gait_session_curves
from mocapfda.metrics import between_session_variance

SMALL = dict(n_subjects=1, n_sessions=3, n_trials=1)


@pytest.fixture(scope="module")
def small():
    return gait_session_curves(**SMALL, seed=4)


def test_shapes_names_and_strides(small):
    c = small
    assert c.sessions.shape == (1, 3, 101, 15) == c.sessions_clean.shape
    assert c.truth_markers.shape == c.truth_generating.shape == (1, 101, 15)
    np.testing.assert_allclose(c.argvals, np.arange(101.0))
    assert c.variables[0] == "pelvis_x" and c.variables[-1] == "foot_z"
    # 5 s at ~1.1 s per stride: 3 or 4 complete strides between consecutive right contacts
    assert np.all((c.n_strides >= 3) & (c.n_strides <= 4))
    # detected contacts land within 25 ms of the known ones
    assert c.contact_error_frames.size >= 9
    assert np.abs(c.contact_error_frames).max() / 200.0 < 0.025


def test_same_seed_same_numbers_other_seed_other_numbers(small):
    again = gait_session_curves(**SMALL, seed=4)
    np.testing.assert_array_equal(again.sessions, small.sessions)
    other = gait_session_curves(**SMALL, seed=5)
    assert np.abs(other.sessions - small.sessions).max() > 0.1


def test_zero_radius_sessions_equal_clean_sessions():
    c = gait_session_curves(**SMALL, radius_cm=0.0, seed=4)
    np.testing.assert_array_equal(c.sessions, c.sessions_clean)


def test_clean_markers_track_the_generating_curves():
    # without noise or placement error the only differences are the trials' own
    # variation (speed, small pattern changes) and heel-contact timing
    c = gait_session_curves(n_subjects=1, n_sessions=2, n_trials=2, radius_cm=0.0, noise_mm=0.0, seed=2)
    err = np.sqrt(np.mean((c.truth_markers - c.truth_generating) ** 2, axis=1))[0]
    assert err.max() < 2.5
    assert np.median(err) < 1.0


def test_placement_error_raises_between_session_variance(small):
    clean = between_session_variance(small.sessions_clean[0])
    placed = between_session_variance(small.sessions[0])
    assert np.all(placed > 5 * clean)


def test_dtw_normalisation_runs_and_stays_close_to_linear():
    # two trials per session: their strides differ in timing (each trial has its own speed), so DTW
    # has something to align; the strides of one simulated trial share one timing and DTW keeps them
    linear = gait_session_curves(**{**SMALL, "n_trials": 2}, seed=5)
    d = gait_session_curves(**{**SMALL, "n_trials": 2}, seed=5, normalisation="dtw")
    assert d.settings["normalisation"] == "dtw"
    rms = np.sqrt(np.mean((d.sessions - linear.sessions) ** 2, axis=(0, 1, 2)))
    assert rms.max() < 3.0  # warps within a 10 % band only fine-tune the timing
    assert np.abs(d.sessions - linear.sessions).max(axis=(0, 2, 3)).min() > 1e-3  # but do change every session


def test_bad_arguments():
    with pytest.raises(ValueError, match="normalisation must be one of"):
        gait_session_curves(**SMALL, normalisation="spline")
    with pytest.raises(ValueError, match="n_points must be at least 2"):
        gait_session_curves(**SMALL, n_points=1)
    with pytest.raises(TypeError, match="seed must be an int"):
        gait_session_curves(**SMALL, seed=None)
    # a 1-s trial holds no whole stride: refused by the gait-event check (or, with check=False, here)
    with pytest.raises(ValueError, match="no complete stride|not one whole stride"):
        gait_session_curves(**SMALL, duration_s=1.0)


def test_clinical_by_default_and_the_papers_xyz_by_name(small):
    """The analysis sequence changes the decomposition, not the column meaning: knee_y is flexion in both."""
    from mocapfda.experiments.gait.curves import lower_limb_model

    assert small.settings["sequence"] == "clinical"
    paper = gait_session_curves(**SMALL, seed=4, sequence="xyz")
    assert paper.settings["sequence"] == "xyz"
    knee_y = paper.variables.index("knee_y")
    # the same rotations decomposed two ways: flexion about Y agrees to a few degrees (the out-of-plane
    # angles, up to ~10 degrees with misplaced markers, are what the two orders split differently)
    np.testing.assert_allclose(paper.sessions[..., knee_y], small.sessions[..., knee_y], atol=5.0)
    assert np.abs(paper.sessions - small.sessions).max() > 1.0  # but the decompositions do differ
    model = lower_limb_model("xyz")
    assert {j.sequence for j in model.joints.values()} == {"xyz"}
    assert model.variables[:3] == ("pelvis.x", "pelvis.y", "pelvis.z")
    mixed = lower_limb_model({"pelvis": "zxy", "hip": "yxz", "knee": "xyz", "ankle": "yxz", "foot": "yxz"})
    assert mixed.joints["knee"].names == ("x", "y", "z") and mixed.joints["hip"].names == ("y", "x", "z")
    with pytest.raises(ValueError, match="must name exactly the joints"):
        lower_limb_model({"knee": "yxz"})
    from mocapfda.angles import RotationSequence

    with pytest.raises(ValueError, match="intrinsic sequences only.*'zyx'"):
        lower_limb_model(RotationSequence("xyz", intrinsic=False))
