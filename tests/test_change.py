"""Real change between sessions: its simulation, the two measures, the placement filter, the session test, CV of L.

Every expected number is derived here from the construction of the case (a known offset, a known rotation,
a known bump), never read off the code under test.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from skfda import FDataGrid
from skfda.representation.basis import FourierBasis

from mocapfda.angles import angles_to_rotation, rotation_to_angles
from mocapfda.filter import PlacementFilter, loso_n_components, placement_share
from mocapfda.inference import session_effect_test
from mocapfda.metrics import filter_score
from mocapfda.simulate.change import SessionChange

T = np.linspace(0.0, 1.0, 101)
BUMP = 4.0 * np.exp(-0.5 * ((T - 0.75) / 0.06) ** 2)


# --- SessionChange -------------------------------------------------------------------------------------------


def test_session_change_shapes_and_weights() -> None:
    coef = np.zeros((12, 13))
    coef[7, 0], coef[7, 1] = 30.0, 20.0  # knee_y = 30 + 20 cos(2 pi p)
    bump = SessionChange("bump", "knee_y", 4.0, centre=0.25, width=0.05).delta(T, coef)
    assert bump.max() == pytest.approx(4.0) and T[np.argmax(bump)] == pytest.approx(0.25)
    assert np.allclose(SessionChange("offset", "knee_y", 3.0).delta(T, coef), 3.0)
    timing = SessionChange("timing", "knee_y", 10.0).delta(T, coef)  # delayed by 10 % of the stride
    np.testing.assert_allclose(timing, 20 * np.cos(2 * np.pi * (T - 0.1)) - 20 * np.cos(2 * np.pi * T), atol=1e-12)
    amp = SessionChange("amplitude", "knee_y", 50.0).delta(T, coef)
    np.testing.assert_allclose(amp, 0.5 * 20 * np.cos(2 * np.pi * T), atol=1e-12)
    assert SessionChange("bump", sessions="progressive").weights(5).tolist() == [0, 0.25, 0.5, 0.75, 1]
    assert SessionChange("bump", sessions="one").weights(3).tolist() == [0, 0, 1]
    assert SessionChange("bump").weights(5).tolist() == [0, 0, 1, 1, 1]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"kind": "spike"}, "kind must be"),
        ({"kind": "bump", "variable": "elbow_y"}, "generated gait angle"),
        ({"kind": "bump", "sessions": "first"}, "sessions must be"),
        ({"kind": "bump", "width": 0.0}, "width must be positive"),
        ({"kind": "bump", "size": float("nan")}, "finite number"),
    ],
)
def test_session_change_refuses_bad_settings(kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        SessionChange(**kwargs)
    with pytest.raises(ValueError, match="at least 2 sessions"):
        SessionChange("bump").weights(1)


def test_gait_simulation_keeps_the_change_apart_from_the_placement_error() -> None:
    from mocapfda.experiments.gait.curves import gait_session_curves

    change = SessionChange("bump", "knee_y", 4.0)
    with_change = gait_session_curves(n_subjects=1, n_sessions=4, n_trials=1, seed=3, change=change)
    without = gait_session_curves(n_subjects=1, n_sessions=4, n_trials=1, seed=3)
    assert without.change_truth is None
    truth = with_change.change_truth
    knee = with_change.variables.index("knee_y")
    # sessions 0-1 carry no change: the same numbers as the run without it
    np.testing.assert_array_equal(with_change.sessions[:, :2], without.sessions[:, :2])
    assert np.abs(truth[:, :2]).max() == 0.0
    # sessions 2-3: about the bump's 4 degrees, in mid-swing, in knee flexion
    peak = truth[0, 2:, :, knee].max(axis=1)
    assert np.all((peak > 3.5) & (peak < 4.5))
    assert 65 < with_change.argvals[np.argmax(truth[0, 2, :, knee])] < 85
    # the placement error of the changed sessions is measured minus clean, as without the change
    err_with = with_change.sessions[:, 2:] - with_change.sessions_clean[:, 2:]
    err_without = without.sessions[:, 2:] - without.sessions_clean[:, 2:]
    assert np.abs(err_with - err_without).max() < 0.2 * np.abs(err_without).max()


# --- filter_score --------------------------------------------------------------------------------------------


def _offset_sessions(rng: np.random.Generator, n: int = 6) -> tuple[np.ndarray, np.ndarray]:
    clean = np.broadcast_to(20 * np.sin(2 * np.pi * T), (n, T.size)).copy()
    return clean + rng.normal(0, 2, (n, 1)), clean


def test_pure_offset_error_scores_as_constructed() -> None:
    measured, clean = _offset_sessions(np.random.default_rng(0))
    assert filter_score(measured, measured, clean).error_removed[0] == pytest.approx(0.0, abs=1e-12)
    per_session = measured - measured.mean(axis=1, keepdims=True) + measured.mean()
    assert filter_score(measured, per_session, clean).error_removed[0] == pytest.approx(1.0, abs=1e-12)
    half = clean + 0.5 * (measured - clean)  # half of each offset left: a quarter of the spread
    assert filter_score(measured, half, clean).error_removed[0] == pytest.approx(0.75, abs=1e-12)
    assert np.isnan(filter_score(measured, measured, clean).change_kept[0])


def test_pure_change_scores_as_constructed() -> None:
    change = np.stack([0 * T, 0 * T, BUMP, BUMP])
    clean = 20 * np.sin(2 * np.pi * T) + change
    s = filter_score(clean, clean, clean, change)
    assert s.change_kept[0] == pytest.approx(1.0) and np.isnan(s.error_removed[0])  # no error to remove
    mean = np.broadcast_to(clean.mean(axis=0), clean.shape)
    assert filter_score(clean, mean, clean, change).change_kept[0] == pytest.approx(0.0, abs=1e-12)
    halved = clean - 0.5 * (change - change.mean(axis=0))
    assert filter_score(clean, halved, clean, change).change_kept[0] == pytest.approx(0.5)


def test_offset_removal_loses_the_bumps_mean_exactly() -> None:
    """Each session's offset removed from offsets + bump: the change kept is 1 - mean(b)^2 / mean(b^2)."""
    rng = np.random.default_rng(1)
    change = np.stack([0 * T] * 3 + [BUMP] * 3)
    clean = 20 * np.sin(2 * np.pi * T) + change
    measured = clean + rng.normal(0, 2, (6, 1))

    def offsets(x):
        return x - x.mean(axis=1, keepdims=True) + x.mean()

    expected = 1 - BUMP.mean() ** 2 / np.mean(BUMP**2)
    s = filter_score(measured, offsets(measured), clean, change, offsets(measured - change))
    assert s.change_kept[0] == pytest.approx(expected, rel=1e-12)
    # for this linear filter the projection without the counterfactual gives the same
    assert filter_score(measured, offsets(measured), clean, change).change_kept[0] == pytest.approx(expected)


def test_filter_score_refuses_mismatched_inputs() -> None:
    measured, clean = _offset_sessions(np.random.default_rng(2))
    with pytest.raises(ValueError, match="same sessions"):
        filter_score(measured, measured[:3], clean)
    with pytest.raises(ValueError, match="needs change"):
        filter_score(measured, measured, clean, filtered_without_change=measured)
    with pytest.raises(ValueError, match="at least 2 sessions"):
        filter_score(measured[:1], measured[:1], clean[:1])


# --- PlacementFilter -----------------------------------------------------------------------------------------


def _joint_motion() -> np.ndarray:
    """Knee-like angles in x, y, z columns, all three moving (so both rotations are identifiable)."""
    return np.column_stack(
        [
            4 * np.sin(2 * np.pi * T) + 2 * np.cos(4 * np.pi * T),
            30 + 28 * np.sin(2 * np.pi * T - 1.0),
            6 * np.cos(2 * np.pi * T + 0.5),
        ]
    )


def _misplace(true: np.ndarray, n: int, seed: int, deg: float = 5.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sessions R_s = P_s R D_s with random constant rotations up to ``deg`` degrees: (angles, P, D)."""
    rng = np.random.default_rng(seed)
    r = angles_to_rotation(true[:, [1, 0, 2]], "yxz")
    p = Rotation.from_rotvec(rng.uniform(-1, 1, (n, 3)) * np.radians(deg) / np.sqrt(3)).as_matrix()
    d = Rotation.from_rotvec(rng.uniform(-1, 1, (n, 3)) * np.radians(deg) / np.sqrt(3)).as_matrix()
    rs = p[:, None] @ r[None] @ d[:, None]
    angles = np.stack([rotation_to_angles(rs[s], "yxz")[:, [1, 0, 2]] for s in range(n)])
    return angles, p, d


def test_placement_filter_recovers_known_segment_rotations() -> None:
    true = _joint_motion()
    sessions, p, d = _misplace(true, 6, seed=0)
    filt = PlacementFilter("yxz", robust=False).fit(sessions)
    out = filt.transform(sessions)
    # every session aligned onto one curve (the common error, the mean of the rotations, stays)
    assert np.abs(out - out.mean(axis=0)).max() < 1e-6
    # A_s P_s and D_s B_s are the same for every session: the applied rotations are undone exactly
    ap = filt.proximal_ @ p
    db = d @ filt.distal_
    assert np.abs(ap - ap[0]).max() < 1e-8 and np.abs(db - db[0]).max() < 1e-8
    assert filt.placement_share_ == pytest.approx(1.0, abs=1e-9)
    # sessions without error come back as they went in
    clean = np.stack([true] * 3)
    np.testing.assert_allclose(PlacementFilter("yxz").fit_transform(clean), clean, atol=1e-9)


def test_placement_filter_keeps_a_change_the_rotations_cannot_express() -> None:
    true = _joint_motion()
    sessions, _, _ = _misplace(true, 8, seed=1, deg=4.0)
    change = np.zeros_like(sessions)
    change[4:, :, 1] = BUMP  # flexion (y) bump in the later sessions
    clean = np.stack([true] * 8) + change
    # the change applied before the misplacement, as a real change is
    r_change = np.stack([angles_to_rotation((true + change[s])[:, [1, 0, 2]], "yxz") for s in range(8)])
    _, p, d = _misplace(true, 8, seed=1, deg=4.0)
    measured = np.stack([rotation_to_angles(p[s] @ r_change[s] @ d[s], "yxz")[:, [1, 0, 2]] for s in range(8)])
    kept = {}
    for robust in (True, False):
        f = PlacementFilter("yxz", robust=robust).fit_transform(measured)
        f0 = PlacementFilter("yxz", robust=robust).fit_transform(measured - change)
        score = filter_score(measured, f, clean, change, f0)
        kept[robust] = score.change_kept[1]
        assert score.error_removed_all > 0.95
    assert kept[True] > 0.9  # robust: the swing bump stays out of the estimated rotations
    assert kept[True] > kept[False]  # least squares lets the bump's mean into them
    # the diagnostic sees that part of the spread is not placement-like
    assert placement_share(measured - (measured - change).mean(axis=0) + true) < placement_share(measured - change)


def test_placement_filter_returns_fdatagrid_for_fdatagrid_and_checks_its_input() -> None:
    sessions, _, _ = _misplace(_joint_motion(), 4, seed=2)
    grid = FDataGrid(sessions, grid_points=T)
    out = PlacementFilter().fit_transform(grid)
    assert isinstance(out, FDataGrid) and out.data_matrix.shape == sessions.shape
    with pytest.raises(ValueError, match="three angles"):
        PlacementFilter().fit(sessions[..., :2])
    with pytest.raises(ValueError, match="at least 2 sessions"):
        PlacementFilter().fit(sessions[:1])
    with pytest.raises(ValueError, match="sequence must name"):
        PlacementFilter("xyy").fit(sessions)
    with pytest.raises(ValueError, match="tukey_c"):
        PlacementFilter(tukey_c=0).fit(sessions)
    bad = sessions.copy()
    bad[0, 3, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        PlacementFilter().fit(bad)
    fitted = PlacementFilter().fit(sessions)
    with pytest.raises(ValueError, match="points per curve"):
        fitted.transform(sessions[:, :50])


# --- the session-effect test ---------------------------------------------------------------------------------


def test_session_effect_test_is_seeded_valid_under_the_null_and_finds_an_effect() -> None:
    rng = np.random.default_rng(5)
    groups = [0] * 5 + [1] * 5
    a = session_effect_test(rng.normal(size=(10, 20)), groups, 199, seed=3)
    again = session_effect_test(np.random.default_rng(5).normal(size=(10, 20)), groups, 199, seed=3)
    np.testing.assert_array_equal(a.null, again.null)  # the same seed, the same relabellings
    assert a.p_value == again.p_value and a.null.shape == (199,)
    # under no effect p is uniform: about 5 % below 0.05 over 300 data sets
    p = [session_effect_test(rng.normal(size=(10, 15)), groups, 99, seed=k).p_value for k in range(300)]
    assert 0.02 < np.mean(np.asarray(p) < 0.05) < 0.09
    effect = rng.normal(size=(10, 15)) + np.r_[[0.0] * 5, [1.5] * 5][:, None]
    assert session_effect_test(effect, groups, 199, seed=0).p_value < 0.01
    with pytest.raises(ValueError, match="one label per session"):
        session_effect_test(effect, groups[:-1])
    with pytest.raises(ValueError, match="single label"):
        session_effect_test(effect, [0] * 10)
    with pytest.raises(ValueError, match="no within-group spread"):
        session_effect_test(effect[:2], [0, 1])


# --- leave-one-session-out choice of L -----------------------------------------------------------------------


def test_loso_n_components_finds_the_modes_the_sessions_have() -> None:
    rng = np.random.default_rng(7)
    t = np.linspace(0, 1, 41)
    basis = FourierBasis((0, 1), 9)
    noise = FDataGrid(np.sin(2 * np.pi * t) + rng.normal(0, 0.3, (10, 41)), grid_points=t)
    assert loso_n_components(noise, 3, basis=basis)[0] == 0  # noise is not predictable from half the points
    two = (
        np.sin(2 * np.pi * t)
        + rng.normal(0, 2, (10, 1)) * np.cos(2 * np.pi * t)
        + rng.normal(0, 2, (10, 1)) * np.sin(4 * np.pi * t)
        + rng.normal(0, 0.05, (10, 41))
    )
    chosen, errors = loso_n_components(FDataGrid(two, grid_points=t), 3, basis=basis)
    assert chosen == 2 and errors.shape == (4,) and errors[2] < errors[1] < errors[0]
    with pytest.raises(ValueError, match="at least 3 sessions"):
        loso_n_components(FDataGrid(two[:2], grid_points=t), basis=basis)
    with pytest.raises(TypeError, match="FDataGrid"):
        loso_n_components(two)


# --- the experiment and its command ----------------------------------------------------------------------------


def test_change_experiment_scores_every_method_and_the_command_writes_its_files(tmp_path) -> None:
    from mocapfda.cli import main
    from mocapfda.experiments.change import run_change

    rows = run_change(
        ["swing-bump"], seeds=[0], n_subjects=1, n_sessions=6, n_trials=1, methods=["no filter", "mean only"]
    )
    by = {r["method"]: r for r in rows}
    assert by["no filter"]["change_kept"].mean == pytest.approx(100.0)  # the counterfactual: exactly kept
    assert by["no filter"]["error_removed"].mean == pytest.approx(0.0, abs=1e-9)
    assert by["mean only"]["change_kept"].mean == pytest.approx(0.0, abs=1e-9)
    out = tmp_path / "change"
    code = main(
        ["change", "--changes", "none", "--seeds", "1", "--subjects", "1", "--sessions", "4", "--trials", "1",
         "--methods", "no filter,session offset", "--no-progress", "--out", str(out)]
    )  # fmt: skip
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [r["method"] for r in summary["rows"]] == ["no filter", "session offset"]
    assert (out / "change.md").read_text().count("| none |") == 2 and (out / "tradeoff.png").exists() is False
    assert main(["change", "--changes", "nope", "--out", str(tmp_path / "x")]) == 2


# --- the robot arm with a change, and the placement-space filter ---------------------------------------------


def test_robot_arm_change_reaches_the_markers_and_only_the_sessions_it_names() -> None:
    from mocapfda.simulate.robot_arm import simulate_robot_arm

    change = SessionChange("bump", "flexion", 4.0, centre=0.25, width=0.05)
    plain = simulate_robot_arm(4, 0.01, seed=1)
    changed = simulate_robot_arm(4, 0.01, seed=1, change=change)
    np.testing.assert_array_equal(plain.markers[:2], changed.markers[:2])  # sessions 0-1 carry none
    assert np.abs(plain.markers[2:] - changed.markers[2:]).max() > 1e-3
    extra = changed.session_angle_deg - plain.session_angle_deg
    assert extra[:2].max() == 0.0 and extra[2:].max() == pytest.approx(4.0, abs=1e-3)
    with pytest.raises(ValueError, match="variable='flexion'"):
        simulate_robot_arm(2, 0.01, seed=1, change=SessionChange("bump", "knee_y", 4.0))
    with pytest.raises(ValueError, match="within \\[0, 180\\)"):
        simulate_robot_arm(2, 0.01, seed=1, change=SessionChange("offset", "flexion", -5.0, sessions="one"))


def test_robot_arm_change_curves_keep_both_truths() -> None:
    from mocapfda.experiments.change import robot_arm_change_curves

    change = SessionChange("bump", "flexion", 4.0, centre=0.25, width=0.05)
    cc = robot_arm_change_curves(change, seed=2, n_sessions=4, radius_cm=1.0)
    assert cc.sessions.shape == (1, 4, 101, 3) and cc.variables[0] == "elbow_flexion"
    truth = cc.change_truth[0, :, :, 0]
    # measured: the change itself, spread a little by cycles of unequal length (the programme speeds up and slows)
    assert np.abs(truth[:2]).max() < 1e-6 and 3.5 < truth[2:].max() < 5.5
    # cycles run from maximal flexion (programme phase 0.5): the bump at phase 0.25 sits at 75 % of them
    assert 65 < cc.argvals[np.argmax(truth[2])] < 85
    assert cc.joints["elbow"].sequence == "xyz" and cc.joints["elbow"].proximal  # the arm's RB1, not the lab


def test_placement_space_filter_removes_offsets_and_crosstalk_of_the_own_flexion() -> None:
    from mocapfda.filter import PlacementSpaceFilter

    theta = 65 - 65 * np.cos(2 * np.pi * T)
    r = np.radians(theta)
    rng = np.random.default_rng(4)
    coef = rng.normal(0, 1, (6, 3))
    base = np.column_stack([theta, 0.2 * np.sin(2 * np.pi * T), 0.1 * np.cos(2 * np.pi * T)])
    terms = coef[:, None, 0] + coef[:, None, 1] * np.cos(r) + coef[:, None, 2] * np.sin(r)
    sessions = base[None] + np.stack([terms, 0.3 * terms, -0.5 * terms], axis=2)
    filt = PlacementSpaceFilter(robust=False).fit(sessions)
    assert filt.dominant_ == 0
    out = filt.transform(sessions)
    spread = np.sqrt(np.mean((sessions - sessions.mean(axis=0)) ** 2))
    # what is left is second order in the error (theta itself moves with it): a few % of the spread
    assert np.sqrt(np.mean((out - out.mean(axis=0)) ** 2)) < 0.05 * spread
    # the mean correction is held at zero: the common error stays in the sessions' mean
    np.testing.assert_allclose(out.mean(axis=0), sessions.mean(axis=0), atol=0.05 * spread)
    assert PlacementSpaceFilter().fit_transform(sessions[..., 0]).shape == (6, T.size)  # one angle
    with pytest.raises(ValueError, match="dominant=3"):
        PlacementSpaceFilter(dominant=3).fit(sessions)
    with pytest.raises(ValueError, match="at least 2 sessions"):
        PlacementSpaceFilter().fit(sessions[:1])


def test_filter_joints_follows_the_models_names_signs_and_parents() -> None:
    from mocapfda.placement import JointAngles, filter_joints, joint_angles_of

    true = _joint_motion()
    sessions, _, _ = _misplace(true, 5, seed=3)
    # the model's angles: named, in sequence order (y, x, z), the second one sign-flipped
    as_model = np.stack([sessions[..., 1], -sessions[..., 0], sessions[..., 2]], axis=-1)
    spec = {"knee": JointAngles("yxz", ("flexion", "adduction", "rotation"), (1.0, -1.0, 1.0))}
    names = ("knee.flexion", "knee.adduction", "knee.rotation")
    out, shares = filter_joints(as_model, names, spec, robust=False)
    assert shares["knee"] == pytest.approx(1.0, abs=1e-9) and np.abs(out - out.mean(axis=0)).max() < 1e-6
    with pytest.raises(ValueError, match="all three of its angles"):
        filter_joints(as_model[..., :2], names[:2], spec)
    from mocapfda.model import load_model

    lower = joint_angles_of(load_model("lower_limb"))
    assert not lower["pelvis"].proximal and not lower["foot"].proximal and lower["knee"].proximal
    assert lower["knee"].names == ("y", "x", "z") and lower["knee"].sequence == "yxz"


def test_removing_the_dominant_mode_reduces_the_variance_by_pc1s_share() -> None:
    """Why variance reduction cannot judge the filter: "remove L = 1" reduces it by PC1's share, by construction."""
    from skfda.representation.basis import FourierBasis

    from mocapfda.experiments.gait.curves import gait_session_curves
    from mocapfda.filter import FPCAFilter
    from mocapfda.metrics import between_session_variance

    c = gait_session_curves(n_subjects=2, n_sessions=6, n_trials=1, seed=4)
    basis = FourierBasis((0, 100), 21)
    for i in range(2):
        for v in range(15):
            fd = FDataGrid(c.sessions[i, :, :, v], grid_points=c.argvals)
            filt = FPCAFilter(1, keep="minor", basis=basis)
            out = filt.fit_transform(fd)
            reduction = 1 - between_session_variance(out) / between_session_variance(fd)
            # the grid's mean variance against the basis' L2 metric: the same up to the fit and the quadrature
            assert reduction == pytest.approx(filt.explained_variance_ratio_[0], abs=0.01)


@pytest.mark.parametrize(
    "name",
    ["mocapfda.placement", "mocapfda.inference", "mocapfda.simulate.change", "mocapfda.metrics", "mocapfda.filter"],
)
def test_doctests_of_the_new_modules(name) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


def test_the_published_corrections_undo_the_cross_talk_they_model() -> None:
    from mocapfda.placement import baudet_crosstalk, rivest_alignment

    flex = 30 + 28 * np.sin(2 * np.pi * T)
    # Baudet: a pure flexion seen through a flexion axis tilted by 6 degrees leaks into adduction
    alpha = np.radians(6.0)
    mixed = np.stack([np.column_stack([np.sin(alpha) * flex, np.cos(alpha) * flex, 0 * T])])  # (1, t, [add, flex, rot])
    fixed = baudet_crosstalk(mixed, flexion=1, adduction=0)
    np.testing.assert_allclose(fixed[0, :, 0], 0.0, atol=1e-9)
    np.testing.assert_allclose(fixed[0, :, 1], flex, atol=1e-9)
    # Rivest: a hinge (secondary angles constant) seen from a proximal frame turned about x and z
    hinge = np.column_stack([2.0 + 0 * T, flex, -1.0 + 0 * T])  # x, y, z columns; flexion about y
    r = Rotation.from_rotvec(np.radians([4.0, 0.0, -3.0])).as_matrix() @ angles_to_rotation(hinge[:, [1, 0, 2]], "yxz")
    seen = rotation_to_angles(r, "yxz")[:, [1, 0, 2]][None]
    assert seen[0, :, 0].std() > 0.1  # the misalignment makes the secondary angles move with flexion
    back = rivest_alignment(seen, "yxz", "xyz", flexion="y")
    assert back[0, :, 0].std() < 1e-4 and back[0, :, 2].std() < 1e-4
    with pytest.raises(ValueError, match="distinct flexion and adduction"):
        baudet_crosstalk(mixed, flexion=1, adduction=1)
