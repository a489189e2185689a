"""Decomposition branch switches (the joint rotating through a sequence's singularity), the clinical
sequences, and a real countermovement jump whose knee flexes past 90 degrees."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from mocapfda.angles import (
    CLINICAL_SEQUENCES,
    PAPER_SEQUENCE,
    SEQUENCES,
    BranchSwitchWarning,
    GimbalLockWarning,
    angles_to_rotation,
    avoiding_sequence,
    joint_angles,
    rotation_to_angles,
)
from mocapfda.frames import segment_frames

CMJ = Path(__file__).parent / "data" / "real" / "vicon_CMJ_kinem_kinet_emg.c3d"


def _flexion(peak: float, n: int = 200) -> np.ndarray:
    """Rotations flexing about Y from 0 to ``peak`` and back, with a little ab/adduction and rotation."""
    y = peak * np.sin(np.linspace(0, np.pi, n))
    return angles_to_rotation(np.column_stack([y, 4.0 + 0 * y, -6.0 + 0.05 * y]), "yxz")


def test_flexion_past_90_with_the_paper_sequence_warns_with_frames_and_the_fix() -> None:
    r = _flexion(115.0)
    with pytest.warns(BranchSwitchWarning) as record:
        got = rotation_to_angles(r, PAPER_SEQUENCE)
    assert len(record) == 1
    msg = str(record[0].message)
    assert "sequence='yxz'" in msg and "branch switch" in msg
    # two passages (going past 90 and coming back), each named by its frames
    assert msg.count("closest at frame") == 2
    frames = [int(s.split(",")[0]) for s in msg.split("closest at frame ")[1:]]
    y = 115.0 * np.sin(np.linspace(0, np.pi, 200))
    for f in frames:
        assert abs(y[f] - 90.0) < 3.0  # where the true flexion crosses 90
    assert got[:, 1].max() < 90.0  # the folded middle angle never shows the 115
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        clinical = rotation_to_angles(r, CLINICAL_SEQUENCES["knee"])
    np.testing.assert_allclose(clinical[:, 0].max(), 115.0, atol=0.01)


def test_passing_90_between_two_frames_is_caught_where_the_gimbal_tolerance_is_not() -> None:
    # the true middle angle jumps 85 -> 95 between frames 3 and 4: never within 3 degrees of 90
    y = np.array([60.0, 70.0, 80.0, 85.0, 95.0, 100.0, 110.0, 100.0, 95.0, 85.0, 80.0])
    r = angles_to_rotation(np.column_stack([5.0 + 0 * y, y, 3.0 + 0 * y]), "xyz")
    with pytest.warns(BranchSwitchWarning, match=r"closest at frame [34],.*sequence='yxz'") as record:
        back = rotation_to_angles(r, "xyz")
    assert "gimbal lock:" not in str(record[0].message)  # the tolerance really misses it
    assert np.abs(back[:, 1]).max() <= 85.0 + 1e-9
    # and the switch is visible: first and third angles jump by ~180 between frames 3 and 4
    np.testing.assert_allclose(np.abs(back[4, [0, 2]] - back[3, [0, 2]]), 180.0, atol=1.0)


def test_euler_sequence_through_zero() -> None:
    b = np.array([30.0, 20.0, 10.0, 4.0, -4.0, -10.0, -20.0, -30.0])  # through 0 (Euler's singularity)
    r = angles_to_rotation(np.column_stack([40.0 + 0 * b, b, -25.0 + 0 * b]), "zxz")
    with pytest.warns(BranchSwitchWarning, match="near 0 or 180.*sequence='zxy'"):
        rotation_to_angles(r, "zxz")


@pytest.mark.parametrize("peak", [60.0, 80.0])
def test_no_warning_below_the_singularity(peak: float) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rotation_to_angles(_flexion(peak), PAPER_SEQUENCE)


def test_large_rotation_about_the_first_axis_is_safe() -> None:
    # the robot arm: 130 degrees of flexion about X, the paper sequence's first axis
    x = 130.0 * np.sin(np.linspace(0, np.pi, 300))
    r = angles_to_rotation(np.column_stack([x, 2.0 + 0 * x, 1.0 + 0 * x]), PAPER_SEQUENCE)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(rotation_to_angles(r, PAPER_SEQUENCE)[:, 0], x, atol=1e-9)


def test_unrelated_rotations_are_not_branch_switches() -> None:
    from scipy.spatial.transform import Rotation

    r = Rotation.random(500, random_state=np.random.default_rng(3)).as_matrix()
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        rotation_to_angles(r, "xyz")
    assert not any(issubclass(w.category, BranchSwitchWarning) for w in record)


def test_branch_warning_is_a_gimbal_warning_and_joint_angles_warns_too() -> None:
    assert issubclass(BranchSwitchWarning, GimbalLockWarning)
    r = _flexion(120.0)
    with pytest.warns(GimbalLockWarning, match="branch switch"):
        joint_angles(np.eye(3), r)


def test_avoiding_sequence_and_clinical_table() -> None:
    for seq in SEQUENCES:
        better = avoiding_sequence(seq)
        assert better in SEQUENCES and better[0] != better[2]  # always a Cardan sequence
    assert avoiding_sequence("xyz") == CLINICAL_SEQUENCES["knee"] == "yxz"
    assert set(CLINICAL_SEQUENCES) == {"pelvis", "hip", "knee", "ankle", "foot"}
    # flexion (about Y in the lab's axes) is the first angle for the three lower-limb joints
    assert all(CLINICAL_SEQUENCES[j][0] == "y" for j in ("hip", "knee", "ankle"))


def _cmj_knee():
    ezc3d = pytest.importorskip("ezc3d")
    c = ezc3d.c3d(str(CMJ))
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    pts = c["data"]["points"][:3].transpose(2, 1, 0) / 1000.0

    def m(name: str) -> np.ndarray:
        return pts[:, labels.index(name)]

    # Z up the limb, Y medial (to the subject's left for the right leg) from the medial markers, X forward
    thigh = segment_frames(m("RKJC"), m("RHJC"), m("Right_KneeInt"), plane_axis="y")
    shank = segment_frames(m("RAJC"), m("RKJC"), m("Right_AnkleInt"), plane_axis="y")
    return thigh, shank


def test_real_jump_knee_past_90() -> None:
    thigh, shank = _cmj_knee()
    with pytest.warns(BranchSwitchWarning, match="sequence='yxz'") as record:
        paper = joint_angles(thigh, shank, PAPER_SEQUENCE)
    assert paper[:, 1].max() < 90.0  # flexion is the middle angle and folds back
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        clinical = joint_angles(thigh, shank, CLINICAL_SEQUENCES["knee"])
    # Vicon's own model reports 103 degrees of knee flexion for this jump (issue 11)
    assert 100.0 < clinical[:, 0].max() < 107.0
    assert np.abs(clinical[:, 1]).max() < 20.0  # varus/valgus stays small
    # the warning names the frames of the deepest flexion
    deepest = int(np.argmax(clinical[:, 0]))
    named = [int(s.split(",")[0]) for s in str(record[0].message).split("closest at frame ")[1:]]
    assert min(named) < deepest < max(named)


def test_built_in_lower_limb_model_uses_the_clinical_sequences() -> None:
    from mocapfda.model import load_model

    model = load_model("lower_limb")
    for name, joint in model.joints.items():
        assert joint.sequence == CLINICAL_SEQUENCES[name]
        assert joint.names == tuple(joint.sequence)  # <joint>.<axis>, listed in the sequence's order


def test_simulated_walking_clinical_sequences_keep_the_middle_angle_small_the_paper_foot_does_not() -> None:
    """Walking through the simulated lower-limb model (default: clinical sequences) against the paper's xyz.

    The numbers the docs quote (mocapfda.angles, README) are these: over the 10 subjects of
    ``draw_subjects(10, seed=0)``, nominal markers, the foot's pitch in the lab peaks at 58-78 deg
    (pitch first), and at 54-65 deg as the middle angle of xyz, where heading and roll then swing over
    1.7-3.0 times their pitch-first range.
    """
    from mocapfda.simulate.gait import draw_subjects, simulate_trials, trial_markers

    joints = ("pelvis", "hip", "knee", "ankle", "foot")
    for subj in draw_subjects(10, seed=0):
        markers = trial_markers(simulate_trials(subj, 1, seed=5), None, noise_mm=0.0, seed=0)[0]
        model = subj.model
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no gimbal or branch warning in walking
            clinical = model.angles_from_markers(markers)
            paper = model.angles_from_markers(markers, sequence="xyz")
        middle = [clinical[:, 3 * j + "xyz".index(CLINICAL_SEQUENCES[name][1])] for j, name in enumerate(joints)]
        assert np.abs(middle).max() < 35.0  # every joint's middle angle far from +-90
        knee_y = 7  # VARIABLES.index("knee_y")
        assert clinical[:, knee_y].max() > 50.0  # knee flexion in swing, in its axis column
        # hip, knee and ankle: the paper's middle (sagittal) angle stays below 70, so it is safe there,
        # and both decompositions nearly agree in the sagittal plane (out-of-plane angles are small)
        assert np.abs(paper[:, [4, 7, 10]]).max() < 70.0
        np.testing.assert_allclose(clinical[:, [1, 4, 7, 10]], paper[:, [1, 4, 7, 10]], atol=3.0)
        # the foot in the lab: a large pitch, the middle angle of xyz, where heading and roll become
        # ill-conditioned and swing over at least 1.5 times the range they have pitch-first
        assert 55.0 < np.abs(clinical[:, 13]).max() < 80.0
        assert 50.0 < np.abs(paper[:, 13]).max() < 70.0
        for col in (12, 14):
            assert np.ptp(paper[:, col]) > 1.5 * np.ptp(clinical[:, col])
    with pytest.raises(ValueError, match="missing"):
        model.angles_from_markers(markers, sequence={"knee": "yxz"})


def test_misplaced_markers_take_the_papers_foot_to_its_singularity() -> None:
    """With 2-cm placement errors the xyz foot's middle angle comes within 3 deg of 90; clinical stays clear."""
    from mocapfda.experiments.gait.curves import gait_session_curves

    design = dict(seed=20261212, n_subjects=3, n_sessions=3, n_trials=2)
    with pytest.warns(GimbalLockWarning, match=r"joint 'foot' \(lab -> r_foot\): gimbal lock"):
        paper = gait_session_curves(**design, sequence="xyz")
    assert np.abs(paper.sessions[..., 13]).max() > 85.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gait_session_curves(**design)


def test_far_branch_warning_when_the_middle_rotation_stays_beyond_or_near_the_singularity():
    """No crossing, so no BranchSwitchWarning: the whole trial on the far branch (issue 24: hips 64-67 deg off)."""
    import warnings

    from mocapfda.angles import FarBranchWarning, GimbalLockWarning, angles_to_rotation, rotation_to_angles

    t = np.linspace(0, 1, 200)

    def decompose(middle):
        true = np.column_stack([5 * np.sin(2 * np.pi * t), middle, 3 * np.cos(2 * np.pi * t)])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            out = rotation_to_angles(angles_to_rotation(true, "xyz"), "xyz")
        return out, [w for w in caught if issubclass(w.category, GimbalLockWarning)]

    out, caught = decompose(115 + 10 * np.sin(2 * np.pi * t))  # beyond 90 all the time
    assert [w.category for w in caught] == [FarBranchWarning]
    assert "beyond 135 degrees" in str(caught[0].message) and "sequence='yxz'" in str(caught[0].message)
    assert np.all(np.abs(out[:, 0]) > 135)  # the far branch: what the warning is about
    _, caught = decompose(82 + 3 * np.sin(2 * np.pi * t))  # near 90 all the time, never within 3 degrees
    assert [w.category for w in caught] == [FarBranchWarning] and "within 15 degrees" in str(caught[0].message)
    _, caught = decompose(30 + 30 * np.sin(2 * np.pi * t))  # level walking: nothing to say
    assert caught == []
