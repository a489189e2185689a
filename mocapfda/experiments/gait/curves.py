"""The gait experiment's measurement: simulated markers -> session curves, through :mod:`mocapfda.sessions`.

:mod:`mocapfda.simulate.gait` makes the subjects, their trials, the placed markers and the truth;
this module measures them as a lab would (segment frames, angles, heel contacts found from the
markers, strides cut and time-normalised, session means) with the pipeline any recording goes
through (:func:`mocapfda.sessions.process_recording`), and keeps the truths beside the measured
curves. The robot-arm experiment is built the same way (:func:`mocapfda.experiments.robot_arm.robot_arm_session_curves`).
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from mocapfda._seeds import Seed, child, root_seed
from mocapfda.simulate.change import SessionChange
from mocapfda.simulate.gait import (
    GaitTrials,
    _positive_int,
    draw_subjects,
    generating_cycle,
    static_recording,
    subject_markers,
    trial_recordings,
)
from mocapfda.simulate.gait_model import JOINTS, LowerLimbModel, _per_joint_sequences

if TYPE_CHECKING:
    from mocapfda.angles import RotationSequence

__all__ = ["NORMALISATIONS", "GaitSessionCurves", "gait_session_curves", "lower_limb_model"]


#: Time normalisations offered by :func:`gait_session_curves`.
NORMALISATIONS = ("linear", "dtw")


@dataclass(frozen=True)
class GaitSessionCurves:
    """Session curves of the gait experiment, with their truths.

    Attributes
    ----------
    argvals : ndarray, shape (n_points,)
        Percent of the stride, 0 (right initial contact) to 100 (the next one).
    variables : tuple of str
        The 15 names ``<joint>_<axis>``, :data:`~mocapfda.simulate.gait_model.VARIABLES`.
    sessions : ndarray, shape (n_subjects, n_sessions, n_points, 15)
        Each session's curve: the mean over all strides of its trials, measured
        from markers with that session's placement error and noise (degrees).
    sessions_clean : ndarray, same shape
        The same trials and noise with the markers on their nominal spots
        (what a perfectly placed marker set would have measured).
    truth_markers : ndarray, shape (n_subjects, n_points, 15)
        Angles from unperturbed markers: the mean over sessions of
        ``sessions_clean``.
    truth_generating : ndarray, shape (n_subjects, n_points, 15)
        The subject's generating curves (:func:`generating_cycle`).
    n_strides : ndarray of int, shape (n_subjects, n_sessions)
        Strides averaged into each session curve.
    contact_error_frames : ndarray
        Detected minus known heel contact (frames) for every matched interior
        contact of the perturbed recordings.
    settings : dict
        The arguments of the run.
    change_truth : ndarray or None, same shape as ``sessions``
        With a real change (``change=`` of :func:`gait_session_curves`): the measured change itself,
        ``sessions_clean`` minus the same clean sessions simulated without the change (same trials,
        same noise); ``sessions - sessions_clean`` is the placement error alone. None without a change.
    """

    argvals: NDArray[np.float64]
    variables: tuple[str, ...]
    sessions: NDArray[np.float64]
    sessions_clean: NDArray[np.float64]
    truth_markers: NDArray[np.float64]
    truth_generating: NDArray[np.float64]
    n_strides: NDArray[np.intp]
    contact_error_frames: NDArray[np.float64]
    settings: dict
    change_truth: NDArray[np.float64] | None = None

    @property
    def n_subjects(self) -> int:
        """Number of subjects."""
        return self.sessions.shape[0]

    @property
    def n_sessions(self) -> int:
        """Number of sessions per subject."""
        return self.sessions.shape[1]


def lower_limb_model(sequence: str | RotationSequence | Mapping[str, str] = "clinical", n_points: int = 101) -> object:
    """The shipped ``lower_limb`` marker model, with other angle sequences or stride length if asked.

    ``sequence``: ``"clinical"`` (the model as shipped), one intrinsic
    sequence for every joint (e.g. the paper's ``"xyz"``), or a mapping joint
    -> sequence.  Angles keep their axis names (``knee.y`` is the rotation
    about Y), listed in each joint's sequence order.
    """
    from dataclasses import replace

    from mocapfda.model import load_model

    model = load_model("lower_limb")
    assert model.cycles is not None  # the shipped model cuts strides at heel contacts
    model = replace(model, cycles=replace(model.cycles, n_points=n_points))
    # the shipped model's joints are the simulation's JOINTS: one check of a per-joint mapping for both
    per_joint = _per_joint_sequences(sequence, JOINTS)
    if per_joint is None:
        seq = str(getattr(sequence, "sequence", sequence))
        if getattr(sequence, "intrinsic", True) is not True:
            raise ValueError(
                f"the marker model decomposes intrinsic sequences only; got the extrinsic {sequence}: pass the "
                f"reversed string {seq[::-1]!r}, its intrinsic equivalent"
            )
        per_joint = {name: seq for name in model.joints}
    joints = {k: replace(j, sequence=per_joint[k], names=tuple(per_joint[k])) for k, j in model.joints.items()}
    # "clinical" gives the model as shipped (its file uses CLINICAL_SEQUENCES: tested)
    return replace(model, joints=joints)


def _axis_order(pipeline_model: object) -> list[int]:
    """Columns of the pipeline's ``<joint>.<axis>`` variables in :data:`VARIABLES` order (x, y, z per joint)."""
    from mocapfda.simulate.gait_model import VARIABLES

    names = list(pipeline_model.variables)  # type: ignore[attr-defined]
    return [names.index(v.replace("_", ".")) for v in VARIABLES]


def _session_strides(
    markers: NDArray[np.float64],
    subject_model: LowerLimbModel,
    fs: float,
    pipeline_model: object,
    calibration: dict[str, NDArray[np.float64]],
) -> tuple[list[NDArray[np.float64]], list[NDArray[np.float64]]]:
    """Per trial, through :mod:`mocapfda.sessions`: detected contacts and the strides (n_strides, n_points, 15)."""
    from mocapfda.sessions import process_recording

    events, strides = [], []
    columns = _axis_order(pipeline_model)
    for rec in trial_recordings(markers, subject_model, fs):
        result = process_recording(rec, pipeline_model, calibration=calibration)  # type: ignore[arg-type]
        events.append(result.events)
        strides.append(result.cycles[..., columns])
    return events, strides


def _session_means(
    strides: list[NDArray[np.float64]], n_sessions: int, n_trials: int, normalisation: str, n_points: int
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Mean stride of each session (its trials' strides pooled; :func:`mocapfda.sessions.mean_of_cycles`)."""
    from mocapfda.sessions import mean_of_cycles

    out = np.empty((n_sessions, n_points, strides[0].shape[-1]))
    counts = np.empty(n_sessions, dtype=np.intp)
    for s in range(n_sessions):
        pooled = np.concatenate(strides[s * n_trials : (s + 1) * n_trials])
        if pooled.shape[0] == 0:
            raise ValueError(
                f"session {s} has no complete stride (no two consecutive right heel contacts in any trial); "
                "use longer trials or more trials per session"
            )
        out[s] = mean_of_cycles(pooled, normalisation)
        counts[s] = pooled.shape[0]
    return out, counts


def gait_session_curves(
    n_subjects: int = 10,
    n_sessions: int = 10,
    n_trials: int = 6,
    radius_cm: float = 2.0,
    seed: Seed = 0,
    n_points: int = 101,
    normalisation: str = "linear",
    *,
    duration_s: float = 5.0,
    fs: float = 200.0,
    noise_mm: float | None = None,
    sequence: str | RotationSequence | Mapping[str, str] = "clinical",
    progress: bool = False,
    change: SessionChange | None = None,
) -> GaitSessionCurves:
    """Simulate the paper's gait design and return each session's mean stride curves.

    Per subject: ``n_sessions x n_trials`` trials (vectorised) ->
    markers with the session's placement error and Codamotion noise, as
    :class:`mocapfda.io.Recording` objects -> the files pipeline
    (:func:`mocapfda.sessions.process_recording`) with the shipped
    ``lower_limb`` marker model, calibrated on the subject's static standing
    trial (:func:`static_recording`): segment frames and the 15 angles -> right heel contacts from the markers
    (:func:`mocapfda.gait_events.heel_contacts`) -> strides between
    consecutive contacts, linearly time-normalised
    (:func:`mocapfda.cycles.time_normalise`), optionally warped to the
    session's mean by DTW (:func:`mocapfda.cycles.dtw_normalise`) -> the
    session curve is the mean over all strides of its trials.  The same
    trials with unperturbed markers (same noise) give ``sessions_clean``.

    Parameters
    ----------
    n_subjects, n_sessions, n_trials : int
        The paper's design is 10 x 10 x 6.
    radius_cm : float
        Placement errors are uniform in a ball of this radius (cm).
    seed : int, Generator or SeedSequence
        Root of the run's randomness: subjects use the child key ``(0,)``,
        subject i's trials ``(1, i)``, placements ``(2, i)``, noise ``(3, i)``.
    n_points : int
        Samples per stride (101: 1 % steps, both contacts included).
    normalisation : {"linear", "dtw"}
    duration_s, fs : float
        Trial length (s) and sampling rate (Hz): 5 s at 200 Hz as the paper.
    noise_mm : float, optional
        Lateral noise SD (mm), default Codamotion's 0.05 (0.3 mm in depth); 0: none.
    sequence : str, RotationSequence or mapping
        Angle sequences of the analysis: ``"clinical"`` (default, the shipped
        model's :data:`mocapfda.angles.CLINICAL_SEQUENCES`), one sequence for
        every joint (the paper's ``"xyz"``, R = Rx Ry Rz: its foot pitch is the
        middle angle, up to 87 degrees in swing with misplaced markers: gimbal lock), or
        a mapping joint -> sequence.  The simulated subjects compose their
        angles clinically whatever the analysis uses.
    progress : bool
        Show a tqdm progress bar over subjects on stderr.
    change : SessionChange, optional
        A real between-session change of one right-leg angle (:mod:`mocapfda.simulate.change`), applied
        to the walking itself; the measured change is returned apart as ``change_truth`` (the clean
        sessions are simulated a second time without it, about 1.5x the run time).

    Returns
    -------
    GaitSessionCurves

    Examples
    --------
    >>> c = gait_session_curves(n_subjects=1, n_sessions=2, n_trials=1, seed=0)
    >>> c.sessions.shape, c.truth_markers.shape, c.variables[7]
    ((1, 2, 101, 15), (1, 101, 15), 'knee_y')
    """
    n_sub = _positive_int(n_subjects, "n_subjects")
    n_ses = _positive_int(n_sessions, "n_sessions")
    n_tr = _positive_int(n_trials, "n_trials")
    n_pts = _positive_int(n_points, "n_points")
    if n_pts < 2:
        raise ValueError(f"n_points must be at least 2 (both ends of the stride), got {n_pts}")
    if normalisation not in NORMALISATIONS:
        raise ValueError(f"normalisation must be one of {NORMALISATIONS}, got {normalisation!r}")
    if change is not None:
        if not isinstance(change, SessionChange):
            raise TypeError(f"change must be a mocapfda.simulate.change.SessionChange, got {type(change).__name__}")
        change.weights(n_ses)  # at least 2 sessions
    root = root_seed(seed)
    from tqdm import tqdm  # the plain bar: tqdm.auto warns (IProgress) in kernels without ipywidgets

    from mocapfda.sessions import static_calibration
    from mocapfda.simulate.gait_model import VARIABLES

    subjects = draw_subjects(n_sub, seed=np.random.default_rng(child(root, 0)))
    pipeline_model = lower_limb_model(sequence, n_pts)
    shape = (n_sub, n_ses, n_pts, len(VARIABLES))
    sessions, clean = np.empty(shape), np.empty(shape)
    unchanged = np.empty(shape) if change is not None else None
    truth_gen = np.empty((n_sub, n_pts, len(VARIABLES)))
    n_strides = np.empty((n_sub, n_ses), dtype=np.intp)
    contact_errors: list[NDArray[np.float64]] = []
    bar = tqdm(subjects, desc="gait subjects", unit="subject", disable=not progress, file=sys.stderr, leave=False)
    for subj in bar:
        i = subj.index
        model = subj.model
        trials, nominal, placed = subject_markers(
            subj, root, n_ses, n_tr, radius_cm, duration_s=duration_s, fs=fs, noise_mm=noise_mm, change=change
        )
        # the subject's static standing trial calibrates the model's anatomical frames
        calibration = static_calibration(static_recording(model, fs=fs), pipeline_model)  # type: ignore[arg-type]
        runs = [(placed, sessions), (nominal, clean)]
        if unchanged is not None:  # the same clean trials without the change: the change's truth
            _, nominal_unchanged, _ = subject_markers(
                subj, root, n_ses, n_tr, radius_cm, duration_s=duration_s, fs=fs, noise_mm=noise_mm
            )
            runs.append((nominal_unchanged, unchanged))
        for markers, target in runs:
            events, strides = _session_strides(markers, model, trials.fs, pipeline_model, calibration)
            target[i], counts = _session_means(strides, n_ses, n_tr, normalisation, n_pts)
            if markers is placed:
                n_strides[i] = counts
                contact_errors.append(_contact_errors(events, trials))
        truth_gen[i] = generating_cycle(subj, n_pts, sequence)
    settings = {
        "n_subjects": n_sub,
        "n_sessions": n_ses,
        "n_trials": n_tr,
        "radius_cm": float(radius_cm),
        "seed": seed if isinstance(seed, (int, np.integer)) else None,
        "n_points": n_pts,
        "normalisation": normalisation,
        "duration_s": float(duration_s),
        "fs": float(fs),
        "noise_mm": noise_mm,
        "sequence": dict(sequence) if isinstance(sequence, Mapping) else str(getattr(sequence, "sequence", sequence)),
        "change": None if change is None else dict(vars(change)),
    }
    argvals = np.linspace(0.0, 100.0, n_pts)
    for arr in (sessions, clean, truth_gen, n_strides):
        arr.flags.writeable = False
    truth_markers = clean.mean(axis=1)
    truth_markers.flags.writeable = False
    change_truth = None
    if unchanged is not None:
        change_truth = clean - unchanged
        change_truth.flags.writeable = False
    return GaitSessionCurves(
        argvals,
        VARIABLES,
        sessions,
        clean,
        truth_markers,
        truth_gen,
        n_strides,
        np.concatenate(contact_errors) if contact_errors else np.empty(0),
        settings,
        change_truth,
    )


def _contact_errors(events: list[NDArray[np.float64]], trials: GaitTrials) -> NDArray[np.float64]:
    """Detected minus nearest known contact (frames), for detections within 10 % of a stride of one."""
    out = []
    for k, ev in enumerate(events):
        known = trials.heel_contacts_s[k] * trials.fs
        if ev.size == 0 or known.size == 0:
            continue
        diff = ev[:, None] - known[None, :]
        nearest = diff[np.arange(ev.size), np.abs(diff).argmin(axis=1)]
        out.append(nearest[np.abs(nearest) < 0.1 * trials.stride_time_s[k] * trials.fs])
    return np.concatenate(out) if out else np.empty(0)
