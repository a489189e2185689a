"""Does the filter keep what matters? (error removed and real change kept, for every method): the experiment's API (simulated sessions -> curves -> filter -> metrics)."""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from skfda import FDataGrid

from mocapfda._seeds import as_generator
from mocapfda.experiments._report import (
    over_seeds,
)
from mocapfda.experiments.gait import DEFAULT_N_BASIS
from mocapfda.experiments.gait.curves import gait_session_curves, lower_limb_model
from mocapfda.filter import Keep, loso_n_components, periodic_basis
from mocapfda.inference import session_effect_test
from mocapfda.metrics import filter_score
from mocapfda.pipeline import filter_sessions
from mocapfda.placement import JointAngles, baudet_crosstalk, filter_joints, joint_angles_of, rivest_alignment
from mocapfda.simulate.change import ROBOT_FLEXION, SessionChange

__all__ = ["CHANGES", "METHODS", "run_change", "score_run"]


#: The changes the experiment knows by name (all of right knee flexion, ``knee_y``; None: no change).
CHANGES: dict[str, SessionChange | None] = {
    "none": None,
    "swing-bump": SessionChange("bump", "knee_y", 4.0),
    "small-bump": SessionChange("bump", "knee_y", 1.5),
    "wide-bump": SessionChange("bump", "knee_y", 4.0, width=0.15),
    "stance-bump": SessionChange("bump", "knee_y", 4.0, centre=0.15),
    "timing": SessionChange("timing", "knee_y", 3.0),
    "amplitude": SessionChange("amplitude", "knee_y", 10.0),
    "progressive": SessionChange("bump", "knee_y", 4.0, sessions="progressive"),
    "one-session": SessionChange("bump", "knee_y", 4.0, sessions="one"),
    "offset": SessionChange("offset", "knee_y", 3.0),
}


@dataclass(frozen=True)
class ChangeCurves:
    """Session curves with both truths, for either simulation (the arrays are (groups, sessions, points, vars)).

    ``sessions_clean`` are the same sessions measured with perfectly placed markers (the change included),
    ``change_truth`` the change itself (None without one); ``joints`` says how each joint's angles were
    computed (:func:`mocapfda.placement.joint_angles_of`); ``changed`` is the variable the session-effect
    test looks at.
    """

    argvals: NDArray[np.float64]
    variables: tuple[str, ...]
    sessions: NDArray[np.float64]
    sessions_clean: NDArray[np.float64]
    change_truth: NDArray[np.float64] | None
    joints: dict[str, JointAngles]
    changed: str

    @property
    def n_subjects(self) -> int:
        return self.sessions.shape[0]

    @property
    def n_sessions(self) -> int:
        return self.sessions.shape[1]


def gait_change_curves(
    change: SessionChange | None,
    seed: int,
    n_subjects: int = 5,
    n_sessions: int = 10,
    n_trials: int = 3,
    radius_cm: float = 2.0,
) -> ChangeCurves:
    """The gait simulation with a real change (:func:`mocapfda.experiments.gait.curves.gait_session_curves`)."""
    g = gait_session_curves(n_subjects, n_sessions, n_trials, radius_cm, seed=seed, change=change)
    return ChangeCurves(
        g.argvals,
        g.variables,
        np.asarray(g.sessions),
        np.asarray(g.sessions_clean),
        None if g.change_truth is None else np.asarray(g.change_truth),
        joint_angles_of(lower_limb_model(g.settings.get("sequence", "clinical"))),
        "knee_y" if change is None else change.variable,
    )


def robot_arm_change_curves(
    change: SessionChange | None, seed: int, n_sessions: int = 10, radius_cm: float = 2.0, noise_mm: float = 0.05
) -> ChangeCurves:
    """The robot arm with a real change of its programmed flexion (``variable="flexion"``), one group.

    The sessions, the same sessions with the markers on their nominal spots (same noise), and those without
    the change, each through the files pipeline with the shipped ``robot_arm`` model (all three angles).
    """
    from mocapfda.experiments.robot_arm import robot_arm_model
    from mocapfda.sessions import process_recording
    from mocapfda.simulate.robot_arm import simulate_robot_arm

    model = robot_arm_model()
    stream = np.random.SeedSequence(seed)  # one stream, restarted: the three runs draw the same placements and noise
    zeros = np.zeros((n_sessions, 5, 3))

    def curves(radius_m: float, with_change: bool) -> NDArray[np.float64]:
        rec = simulate_robot_arm(
            n_sessions,
            radius_m,
            noise_mm=noise_mm,
            displacements=None if radius_m else zeros,
            seed=as_generator(stream),
            change=change if with_change else None,
        )
        return np.stack([process_recording(r, model).cycles.mean(axis=0) for r in rec.recordings()])

    measured = curves(radius_cm / 100.0, True)
    clean = curves(0.0, True)
    truth = None if change is None else clean - curves(0.0, False)
    variables = tuple(v.replace(".", "_") for v in model.variables)
    n_points = measured.shape[1]
    return ChangeCurves(
        np.linspace(0.0, 100.0, n_points),
        variables,
        measured[None],
        clean[None],
        None if truth is None else truth[None],
        joint_angles_of(model),
        variables[0],
    )


_Method = Callable[[ChangeCurves, NDArray[np.float64]], tuple[NDArray[np.float64], dict[str, float]]]


def _no_filter(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
    return x.copy(), {}


def _offset(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
    # each session moved by its own mean over the cycle onto the sessions' mean level
    return x - x.mean(axis=2, keepdims=True) + x.mean(axis=(1, 2), keepdims=True), {}


def _mean_only(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
    return np.broadcast_to(x.mean(axis=1, keepdims=True), x.shape).copy(), {}


def _fpca(n_components: int, remove: bool) -> _Method:
    def method(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
        grid = curves.argvals
        basis = periodic_basis((grid[0], grid[-1]), DEFAULT_N_BASIS)
        keep: Keep = "minor" if remove else "dominant"
        return filter_sessions(x, grid, n_components=n_components, keep=keep, basis=basis), {}

    return method


def _fpca_cv(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
    """Remove as many dominant modes as leave-one-session-out CV finds, per subject and variable."""
    from mocapfda.filter import FPCAFilter

    grid = curves.argvals
    basis = periodic_basis((grid[0], grid[-1]), DEFAULT_N_BASIS)
    out = np.empty_like(x)
    chosen = []
    for i in range(x.shape[0]):
        for v in range(x.shape[3]):
            fd = FDataGrid(x[i, :, :, v], grid_points=grid)
            n_modes, _ = loso_n_components(fd, 4, basis=basis)
            chosen.append(n_modes)
            out[i, :, :, v] = FPCAFilter(n_modes, keep="minor", basis=basis).fit_transform(fd).data_matrix[..., 0]
    return out, {"mean_L": float(np.mean(chosen))}


def _placement(robust: bool, space: bool = False) -> _Method:
    def method(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
        out = np.empty_like(x)
        shares = []
        for i in range(x.shape[0]):
            out[i], share = filter_joints(x[i], curves.variables, curves.joints, space=space, robust=robust)
            shares.append(np.mean(list(share.values())))
        return out, {"placement_share": float(np.mean(shares))}

    return method


def _changed_joint(curves: ChangeCurves) -> tuple[list[int], str]:
    """The changed variable's joint: its columns in sequence order, and its sequence."""
    joint = curves.changed.rsplit("_", 1)[0]
    spec = curves.joints[joint]
    return [curves.variables.index(f"{joint}_{n}") for n in spec.names], spec.sequence


def _literature(which: str) -> _Method:
    """Baudet et al. 2014 or Rivest 2005 on the changed joint (the knee; the robot's elbow), per session."""

    def method(curves: ChangeCurves, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, float]]:
        cols, sequence = _changed_joint(curves)
        out = x.copy()
        for i in range(x.shape[0]):
            block = x[i][:, :, cols]  # sequence order: flexion first in both models
            if which == "baudet":
                out[i][:, :, cols] = baudet_crosstalk(block, flexion=0, adduction=1)
            else:
                out[i][:, :, cols] = rivest_alignment(block, sequence, sequence, flexion=sequence[0])
        return out, {}

    return method


#: Every method, in table order.
METHODS: dict[str, _Method] = {
    "no filter": _no_filter,
    "session offset": _offset,
    "mean only": _mean_only,
    "f-PCA keep L=1 (paper's text)": _fpca(1, remove=False),
    "f-PCA remove L=1 (eq. 17)": _fpca(1, remove=True),
    "f-PCA remove L=2": _fpca(2, remove=True),
    "f-PCA remove L=CV": _fpca_cv,
    "placement (least squares)": _placement(robust=False),
    "placement (robust)": _placement(robust=True),
    "placement space (robust)": _placement(robust=True, space=True),
    "Baudet 2014 (cross-talk PCA; changed joint)": _literature("baudet"),
    "Rivest 2005 (hinge axes; changed joint)": _literature("rivest"),
}


#: What each seed's record holds, summarised over seeds.
VALUES = ("error_removed", "change_kept", "rmse_between", "detected")


def _labels(curves: ChangeCurves, change: SessionChange | None) -> NDArray[np.intp]:
    """Later (1) and earlier (0) sessions: the labels the session-effect test compares."""
    n = curves.n_sessions
    if change is not None:
        return (change.weights(n) >= 0.5).astype(np.intp)
    return (np.arange(n) >= n // 2).astype(np.intp)


def _p_value(sessions: NDArray[np.float64], labels: NDArray[np.intp], seed: int) -> float:
    try:
        return session_effect_test(sessions, labels, 499, seed=seed).p_value
    except ValueError:  # identical sessions (the sessions' mean): no effect can show
        return 1.0


def score_run(
    curves: ChangeCurves, change: SessionChange | None, methods: Sequence[str], seed: int = 0
) -> list[dict[str, Any]]:
    """One record per method for one simulated run (:func:`mocapfda.metrics.filter_score` and the test)."""
    x = np.asarray(curves.sessions)
    c = np.asarray(curves.sessions_clean)
    d = None if curves.change_truth is None else np.asarray(curves.change_truth)
    column = curves.variables.index(curves.changed)
    labels = _labels(curves, change)
    records = []
    for name in methods:
        f, extra = METHODS[name](curves, x)
        f0 = None if d is None else METHODS[name](curves, x - d)[0]
        score = filter_score(x, f, c, d, f0)
        p = [_p_value(f[i, :, :, column], labels, seed) for i in range(x.shape[0])]
        records.append(
            {
                "method": name,
                "error_removed": 100.0 * score.error_removed_all,
                "change_kept": 100.0 * score.change_kept_all if d is not None else float("nan"),
                "rmse_between": float(np.mean(score.rmse_between)),
                "rmse_truth": float(np.mean(score.rmse_truth)),
                "rmse_floor": float(np.mean(score.rmse_floor)),
                "detected": 100.0 * float(np.mean(np.asarray(p) < 0.05)),
                **extra,
            }
        )
    return records


EXPERIMENTS = ("gait", "robot-arm")


#: ``mocapfda change``'s changes when ``--changes`` is not given (the robot's flexion starts at 0 deg, so an
#: amplitude change would take it below; a timing change moves its cycle events with it, so it is invisible).
DEFAULT_CHANGES = {
    "gait": ("none", "swing-bump", "small-bump", "timing", "amplitude", "progressive", "offset"),
    "robot-arm": ("none", "swing-bump", "progressive", "one-session", "offset"),
}


def change_curves(
    experiment: str,
    change: SessionChange | None,
    seed: int,
    n_subjects: int = 5,
    n_sessions: int = 10,
    n_trials: int = 3,
    radius_cm: float = 2.0,
) -> ChangeCurves:
    """One simulated run of either experiment; on the robot arm the change is of its programmed flexion."""
    if experiment == "gait":
        return gait_change_curves(change, seed, n_subjects, n_sessions, n_trials, radius_cm)
    if experiment == "robot-arm":
        robot = None if change is None else dataclasses.replace(change, variable=ROBOT_FLEXION)
        return robot_arm_change_curves(robot, seed, n_sessions, radius_cm)
    raise ValueError(f"experiment must be one of {EXPERIMENTS}, got {experiment!r}")


def run_change(
    changes: Sequence[str],
    seeds: Sequence[int],
    n_subjects: int = 5,
    n_sessions: int = 10,
    n_trials: int = 3,
    radius_cm: float = 2.0,
    methods: Sequence[str] | None = None,
    progress: bool = False,
    experiment: str = "gait",
) -> list[dict[str, Any]]:
    """Every (change, method) over the seeds, each value as mean and 95 % interval of the mean.

    ``experiment``: ``"gait"`` (``n_subjects`` groups of ``n_sessions``) or ``"robot-arm"`` (one group of
    ``n_sessions`` per seed; ``n_subjects`` and ``n_trials`` unused).
    """
    names = list(METHODS) if methods is None else list(methods)
    unknown = [m for m in names if m not in METHODS] + [c for c in changes if c not in CHANGES]
    if unknown:
        raise ValueError(
            f"unknown method(s) or change(s) {unknown}; methods: {list(METHODS)}; changes: {list(CHANGES)}"
        )
    records = []
    for change_name in changes:
        change = CHANGES[change_name]
        for seed in seeds:
            start = time.perf_counter()
            curves = change_curves(experiment, change, seed, n_subjects, n_sessions, n_trials, radius_cm)
            for rec in score_run(curves, change, names, seed=seed):
                records.append({"change": change_name, "seed": seed, **rec})
            if progress:
                print(f"  {change_name}, seed {seed}: {time.perf_counter() - start:.0f} s", file=sys.stderr)
    # change kept is undefined without a change; mean L and the placement share belong to some methods only
    extras = ("mean_L", "placement_share")
    return over_seeds(records, ["change", "method"], VALUES + extras, optional=("change_kept",) + extras)
