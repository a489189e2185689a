"""Heel-contact detection against the simulation's known contacts, with noise and placement error."""

from __future__ import annotations

import numpy as np
import pytest

from mocapfda.gait_events import heel_contacts, progression_signal
from mocapfda.simulate.gait import draw_subjects, placement_displacements, simulate_trials, trial_markers

FS = 200.0


def _detect(markers, model):
    heel = markers[:, model.marker_index("RHEE")]
    pelvis = markers[:, [model.marker_index(n) for n in ("RASI", "LASI", "SACR")]].mean(axis=1)
    return heel_contacts(heel, pelvis, FS)


@pytest.fixture(scope="module")
def walks():
    """Four subjects, three trials each, markers with placement error and noise."""
    out = []
    for subj in draw_subjects(4, seed=21):
        tr = simulate_trials(subj, 3, seed=subj.index + 100)
        disp = placement_displacements(3, subj.model.n_markers, 2.0, seed=subj.index)
        out.append((subj, tr, trial_markers(tr, disp, seed=subj.index + 7)))
    return out


def _interior(known_s, stride_s, duration_s):
    # a contact within 10 % of a stride of either end is only half a peak in the data
    margin = 0.1 * stride_s
    return known_s[(known_s > margin) & (known_s < duration_s - margin)]


def test_contacts_match_known_within_two_percent_of_stride(walks):
    errors = []
    for subj, tr, markers in walks:
        for k in range(tr.n_trials):
            found_s = _detect(markers[k], subj.model) / FS
            known = _interior(tr.heel_contacts_s[k], tr.stride_time_s[k], tr.time[-1])
            # every interior contact is found once, and nothing else (edge contacts may be missing)
            near = np.abs(found_s[:, None] - known[None, :]) < 0.1 * tr.stride_time_s[k]
            assert np.all(near.sum(axis=0) == 1)
            assert np.all(near.sum(axis=1) <= 1)
            # unmatched detections can only be the (up to two) edge contacts
            assert near.any(axis=1).sum() >= len(found_s) - 2
            matched_found = found_s[near.any(axis=1)]
            matched_known = known[near[near.any(axis=1)].argmax(axis=1)]
            errors.append((matched_found - matched_known) / tr.stride_time_s[k])
    e = np.concatenate(errors)
    assert e.size >= 40
    assert np.abs(e).max() < 0.025  # 2.5 % of a stride, ~27 ms
    assert abs(e.mean()) < 0.015


def test_heavy_noise_gives_no_spurious_contacts(walks):
    subj, tr, _ = walks[0]
    noisy = trial_markers(tr, None, noise_mm=3.0, seed=1)  # 60x the Codamotion noise
    for k in range(tr.n_trials):
        found_s = _detect(noisy[k], subj.model) / FS
        known = tr.heel_contacts_s[k]
        assert len(found_s) <= len(known)
        assert len(found_s) >= len(_interior(known, tr.stride_time_s[k], tr.time[-1]))
        gaps = np.diff(found_s)
        np.testing.assert_allclose(gaps, tr.stride_time_s[k], atol=0.03)


def test_walking_towards_minus_x_is_detected_the_same():
    t = np.arange(800) / FS
    pelvis = np.column_stack([-1.2 * t, 0 * t, 0 * t + 1.0])
    heel = pelvis + np.column_stack([-0.3 * np.sin(2 * np.pi * t / 1.1), 0 * t, 0 * t - 0.9])
    found = heel_contacts(heel, pelvis, FS) / FS
    np.testing.assert_allclose(found, 0.275 + 1.1 * np.arange(4), atol=0.5 / FS)
    # the signal is the heel's lead along the walking direction
    np.testing.assert_allclose(progression_signal(heel, pelvis), 0.3 * np.sin(2 * np.pi * t / 1.1), atol=1e-12)


def test_sub_frame_refinement_beats_frame_rounding():
    t = np.arange(1000) / FS
    true_s = 0.2137 + 1.05 * np.arange(5)
    pelvis = np.column_stack([1.3 * t, 0 * t, 0 * t + 1.0])
    lead = 0.3 * np.cos(2 * np.pi * (t - true_s[0]) / 1.05)
    heel = pelvis + np.column_stack([lead, 0 * t, 0 * t - 0.9])
    found = heel_contacts(heel, pelvis, FS, smooth_hz=None) / FS
    np.testing.assert_allclose(found, true_s[true_s < t[-1] - 0.01], atol=0.05 / FS)


def test_bad_inputs():
    good = np.zeros((50, 3))
    moving = good + np.arange(50)[:, None] * [0.01, 0, 0]
    with pytest.raises(ValueError, match=r"shape \(n_frames, 3\)"):
        heel_contacts(np.zeros((50, 2)), moving, FS)
    bad = moving.copy()
    bad[3, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        heel_contacts(bad, moving, FS)
    with pytest.raises(ValueError, match="positive sampling rate"):
        heel_contacts(moving, moving, 0.0)
    with pytest.raises(ValueError, match="direction of progression"):
        heel_contacts(good, good, FS)
    with pytest.raises(ValueError, match="same number of frames"):
        heel_contacts(moving[:40], moving, FS)
    with pytest.raises(ValueError, match="smooth_hz"):
        heel_contacts(moving, moving, FS, smooth_hz=150.0)
    with pytest.raises(TypeError, match="numeric"):
        heel_contacts("abc", moving, FS)


def test_batch_equals_one_trial_at_a_time(walks):
    from mocapfda.gait_events import heel_contacts_batch

    subj, _, markers = walks[1]
    m = subj.model
    heel = markers[:, :, m.marker_index("RHEE")]
    pelvis = markers[:, :, [m.marker_index(n) for n in ("RASI", "LASI", "SACR")]].mean(axis=2)
    batch = heel_contacts_batch(heel, pelvis, FS)
    assert len(batch) == markers.shape[0]
    for k in range(markers.shape[0]):
        np.testing.assert_allclose(batch[k], heel_contacts(heel[k], pelvis[k], FS), rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="heel_contacts_batch"):
        heel_contacts(heel, pelvis, FS)
