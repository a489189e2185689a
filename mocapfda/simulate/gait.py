"""Simulated gait sessions with marker placement error and their ground truth.

The paper's human experiment (Section II.B): subjects walk at their normal
speed, six 5-second trials at 200 Hz per session, and before each session the
markers are re-placed with random errors within 2 cm of the landmarks.  This
module draws subjects (heights from the paper's subject table, per-subject gait
curves), walks them through trials with the lower-limb model of
:mod:`mocapfda.simulate.gait_model`, and produces marker trajectories with and
without placement error, plus the known heel contacts.

Randomness (all from one ``seed``):

* subject: sex (the first half of the subjects are male), height
  (male 170.2 +- 3.4 cm, female 167.2 +- 3.2 cm, the paper's table), stride
  time and length, and gait-curve shape (Fourier coefficients of the normative
  curves perturbed: mean offsets sd 1.5 deg, harmonic amplitudes +-8 % and
  +-0.3 deg);
* trial: walking speed (stride time +-3 %, stride length +-1.5 %), the gait
  phase at the first frame, and small stride-pattern changes (sd 0.25 deg on
  the low harmonics);
* session: one placement displacement per marker, uniform in a ball of radius
  ``radius_cm`` in the segment's frame, shared by the session's trials;
* frame: Codamotion measurement noise (:func:`mocapfda.simulate.noise.codamotion_noise`).

The pelvis moves along the laboratory X axis at the trial's walking speed,
sways 1.5 cm sideways, and its height keeps the lower foot on the floor
(``z = 0``), which gives the familiar double-bump vertical excursion.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from mocapfda._seeds import Seed, as_generator, child, root_seed
from mocapfda.simulate.change import SessionChange
from mocapfda.simulate.gait_model import (
    JOINTS,
    LowerLimbModel,
    _per_joint_sequences,
    build_model,
    normative_angles,
    normative_coefficients,
)
from mocapfda.simulate.noise import codamotion_noise

if TYPE_CHECKING:
    from mocapfda.angles import RotationSequence

__all__ = [
    "NORMALISATIONS",
    "SUBJECT_TABLE",
    "GaitSessionCurves",
    "GaitSubject",
    "GaitTrials",
    "draw_subjects",
    "gait_session_curves",
    "generating_cycle",
    "placement_displacements",
    "simulate_trials",
    "trial_markers",
]

#: The paper's subject table (Section II.B): height mean and SD in cm.
SUBJECT_TABLE = {"male": (170.2, 3.4), "female": (167.2, 3.2)}

#: Typical adult walking: stride time (s) and stride length / height.
_STRIDE_TIME = (1.08, 0.05)
_STRIDE_LENGTH_PER_HEIGHT = (0.80, 0.03)


@dataclass(frozen=True)
class GaitSubject:
    """One simulated subject.

    Attributes
    ----------
    index : int
    sex : {"male", "female"}
    height_m : float
    model : LowerLimbModel
        Geometry and marker set.
    coefficients : ndarray, shape (12, 13)
        The subject's gait curves as Fourier coefficients (model signs, see
        :func:`mocapfda.simulate.gait_model.normative_angles`).
    stride_time_s, stride_length_m : float
        Typical stride of the subject (trials vary around them).
    """

    index: int
    sex: str
    height_m: float
    model: LowerLimbModel
    coefficients: NDArray[np.float64]
    stride_time_s: float
    stride_length_m: float

    @property
    def speed_m_s(self) -> float:
        """Typical walking speed."""
        return self.stride_length_m / self.stride_time_s


def draw_subjects(n_subjects: int = 10, seed: Seed = 0) -> tuple[GaitSubject, ...]:
    """Draw subjects: anthropometry from the paper's table, individual gait curves.

    Parameters
    ----------
    n_subjects : int
        The first ``ceil(n / 2)`` are male (5 + 5 for the paper's 10).
    seed : int or numpy.random.Generator

    Examples
    --------
    >>> s = draw_subjects(2, seed=1)
    >>> [x.sex for x in s]
    ['male', 'female']
    >>> bool(1.5 < s[0].height_m < 1.9 and 0.9 < s[0].stride_time_s < 1.3)
    True
    """
    n = _positive_int(n_subjects, "n_subjects")
    rng = as_generator(seed)
    base = normative_coefficients()
    n_male = (n + 1) // 2
    out = []
    for i in range(n):
        sex = "male" if i < n_male else "female"
        mean_cm, sd_cm = SUBJECT_TABLE[sex]
        height = rng.normal(mean_cm, sd_cm) / 100.0
        coef = base.copy()
        coef[:, 0] += rng.normal(0.0, 1.5, size=12)
        coef[:, 1:] *= 1.0 + rng.normal(0.0, 0.08, size=(12, base.shape[1] - 1))
        coef[:, 1:5] += rng.normal(0.0, 0.3, size=(12, 4))
        stride_time = rng.normal(*_STRIDE_TIME)
        stride_length = height * rng.normal(*_STRIDE_LENGTH_PER_HEIGHT)
        coef.flags.writeable = False
        out.append(
            GaitSubject(i, sex, float(height), build_model(height), coef, float(stride_time), float(stride_length))
        )
    return tuple(out)


@dataclass(frozen=True)
class GaitTrials:
    """Walking trials of one subject, all frames of all trials at once.

    Attributes
    ----------
    fs : float
        Sampling rate (Hz).
    time : ndarray, shape (n_frames,)
        Seconds from the first frame.
    phase : ndarray, shape (n_trials, n_frames)
        Gait phase in strides (integer = right initial contact).
    angles : ndarray, shape (n_trials, n_frames, 12)
        Generating angles (degrees, :data:`~mocapfda.simulate.gait_model.GENERATED_VARIABLES` order).
    rotations : ndarray, shape (n_trials, n_frames, 7, 3, 3)
        Segment frames (model order :data:`~mocapfda.simulate.gait_model.SEGMENTS`).
    origins : ndarray, shape (n_trials, n_frames, 7, 3)
        Segment origins (mid-ASIS point, hip, knee, ankle joint centres).
    heel_contacts_s : tuple of ndarray
        Per trial, the known right initial contacts (times where the phase is
        an integer) inside the recording.
    stride_time_s, speed_m_s : ndarray, shape (n_trials,)
    model : LowerLimbModel
        The subject's model (marker set and geometry).
    """

    fs: float
    time: NDArray[np.float64]
    phase: NDArray[np.float64]
    angles: NDArray[np.float64]
    rotations: NDArray[np.float64]
    origins: NDArray[np.float64]
    heel_contacts_s: tuple[NDArray[np.float64], ...]
    stride_time_s: NDArray[np.float64]
    speed_m_s: NDArray[np.float64]
    model: LowerLimbModel

    @property
    def n_trials(self) -> int:
        """Number of trials."""
        return self.phase.shape[0]


def simulate_trials(
    subject: GaitSubject,
    n_trials: int,
    seed: Seed = 0,
    *,
    duration_s: float = 5.0,
    fs: float = 200.0,
    change: SessionChange | None = None,
    change_weights: NDArray[np.float64] | None = None,
) -> GaitTrials:
    """Walk a subject through ``n_trials`` trials (vectorised over trials and frames).

    ``change`` (a :class:`~mocapfda.simulate.change.SessionChange`) is added to the right leg's generated
    angle, ``change_weights[k]`` of it in trial ``k`` (shape (n_trials,)); the random draws do not depend
    on it, so the same seed gives the same trials with and without the change.

    Examples
    --------
    >>> subj = draw_subjects(1, seed=0)[0]
    >>> tr = simulate_trials(subj, 2, seed=0, duration_s=2.0)
    >>> tr.angles.shape, tr.rotations.shape
    ((2, 400, 12), (2, 400, 7, 3, 3))
    """
    n_tr = _positive_int(n_trials, "n_trials")
    if not (np.isfinite(duration_s) and duration_s > 0 and np.isfinite(fs) and fs > 0):
        raise ValueError(f"duration_s and fs must be positive, got duration_s={duration_s!r}, fs={fs!r}")
    rng = as_generator(seed)
    n_frames = int(round(duration_s * fs))
    time = np.arange(n_frames) / fs

    stride_time = subject.stride_time_s * (1.0 + rng.normal(0.0, 0.03, n_tr))
    stride_length = subject.stride_length_m * (1.0 + rng.normal(0.0, 0.015, n_tr))
    speed = stride_length / stride_time
    phase0 = rng.uniform(0.0, 1.0, n_tr)
    coef = np.broadcast_to(subject.coefficients, (n_tr,) + subject.coefficients.shape).copy()
    coef[:, :, :5] += rng.normal(0.0, 0.25, size=(n_tr, 12, 5))

    phase = phase0[:, None] + time[None, :] / stride_time[:, None]
    right = normative_angles(phase, coef[:, None])
    if change is not None:
        w = np.broadcast_to(np.asarray(1.0 if change_weights is None else change_weights, dtype=float), (n_tr,))
        right[..., change.column] += w[:, None] * change.delta(phase, coef[:, None])
    # the left leg runs half a stride behind, with the same curves
    left = normative_angles(phase + 0.5, coef[:, None])[..., 3:]
    model = subject.model
    rot = model.segment_rotations(right, left)

    # pelvis: progression along X, lateral sway towards the stance leg
    # (right stance first: to the right, -Y), height from the floor contact
    pelvis = np.zeros(phase.shape + (3,))
    pelvis[..., 0] = speed[:, None] * time[None, :]
    pelvis[..., 1] = -0.015 * np.sin(2.0 * np.pi * phase)
    origins = model.joint_centres(pelvis, rot)
    pelvis[..., 2] = -_lowest_sole_point(model, origins, rot)
    origins = model.joint_centres(pelvis, rot)

    contacts = []
    for k in range(n_tr):
        first = np.ceil(phase[k, 0])
        last = np.floor(phase[k, -1])
        strides = np.arange(first, last + 1)
        contacts.append((strides - phase0[k]) * stride_time[k])
    for arr in (phase, right, rot, origins):
        arr.flags.writeable = False
    return GaitTrials(float(fs), time, phase, right, rot, origins, tuple(contacts), stride_time, speed, model)


def _lowest_sole_point(
    model: LowerLimbModel, origins: NDArray[np.float64], rot: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Height of the lowest of the feet's heel, ball and toe-tip sole points."""
    a = model.anthropometry
    sole = np.array(
        [
            [-0.22 * a.foot, 0.0, -a.ankle_height],
            [0.55 * a.foot, 0.0, -a.ankle_height],
            [0.78 * a.foot, 0.0, -a.ankle_height],
        ]
    )
    z = []
    for foot in (3, 6):  # right and left foot segments
        # z of R @ p + o, only the third row of R is needed
        z.append(origins[..., foot, 2, None] + rot[..., foot, 2, :] @ sole.T)
    return np.min(np.concatenate(z, axis=-1), axis=-1)


def placement_displacements(n_sessions: int, n_markers: int, radius_cm: float, seed: Seed = 0) -> NDArray[np.float64]:
    """Marker placement errors, uniform in a ball of the given radius (metres).

    Parameters
    ----------
    n_sessions, n_markers : int
    radius_cm : float
        Radius of the ball (centimetres); 0 gives no error.
    seed : int or numpy.random.Generator

    Returns
    -------
    ndarray, shape (n_sessions, n_markers, 3)
        Displacements in each marker's segment frame, in metres.

    Examples
    --------
    >>> d = placement_displacements(100, 21, 2.0, seed=0)
    >>> bool(np.linalg.norm(d, axis=-1).max() <= 0.02)
    True
    """
    n_s = _positive_int(n_sessions, "n_sessions")
    n_m = _positive_int(n_markers, "n_markers")
    r = float(radius_cm)
    if not np.isfinite(r) or r < 0:
        raise ValueError(f"radius_cm must be a non-negative number of centimetres, got {radius_cm!r}")
    rng = as_generator(seed)
    direction = rng.normal(size=(n_s, n_m, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    # radius ~ R * U^(1/3) makes the points uniform in the ball's volume
    radius = (r / 100.0) * rng.uniform(size=(n_s, n_m, 1)) ** (1.0 / 3.0)
    return direction * radius


def trial_markers(
    trials: GaitTrials,
    displacement: NDArray[np.float64] | None = None,
    *,
    noise_mm: float | None = None,
    seed: Seed = 0,
) -> NDArray[np.float64]:
    """Marker positions of the trials (metres), shape (n_trials, n_frames, n_markers, 3).

    Parameters
    ----------
    trials : GaitTrials
    displacement : ndarray, shape (n_markers, 3) or (n_trials, n_markers, 3), optional
        Placement error per marker in its segment frame (metres).
    noise_mm : float, optional
        Lateral noise SD of :func:`~mocapfda.simulate.noise.codamotion_noise`
        (default its 0.05 mm, 0.3 mm in depth); 0 for none.
    seed : int or numpy.random.Generator
        Noise randomness.

    Examples
    --------
    >>> subj = draw_subjects(1, seed=0)[0]
    >>> tr = simulate_trials(subj, 1, seed=0, duration_s=1.0)
    >>> trial_markers(tr, noise_mm=0.0).shape
    (1, 200, 21, 3)
    """
    disp = None
    if displacement is not None:
        disp = np.asarray(displacement, dtype=np.float64)
        if disp.ndim == 3:
            disp = disp[:, np.newaxis]  # one displacement per trial, shared by its frames
    markers = trials.model.markers(trials.origins, trials.rotations, disp)
    noise = _measurement_noise(markers.shape, noise_mm, seed)
    return markers if noise is None else markers + noise


def trial_recordings(
    markers: NDArray[np.float64], model: LowerLimbModel, fs: float, source: str = "gait simulation"
) -> list:
    """Marker arrays (n_trials, n_frames, n_markers, 3) as :class:`mocapfda.io.Recording` objects, one per trial."""
    from mocapfda.io import Recording

    return [
        Recording(
            {name: markers[k, :, j] for j, name in enumerate(model.marker_names)},
            rate=fs,
            source=f"{source}, trial {k}",
            axes="lab",
        )
        for k in range(markers.shape[0])
    ]


def static_recording(
    model: LowerLimbModel, n_frames: int = 10, fs: float = 200.0, source: str = "gait simulation, static"
) -> object:
    """A static standing trial: nominal markers with every segment frame equal to the lab axes.

    This is the calibration trial of the shipped ``lower_limb`` model
    (``calibration = "static"``): its technical frames give back the model's
    calibration rotations (to rounding).
    """
    from mocapfda.io import Recording

    rot = np.broadcast_to(np.eye(3), (n_frames, len(model.segment_markers), 3, 3))
    pelvis = np.zeros((n_frames, 3))
    origins = model.joint_centres(pelvis, rot)
    pelvis[:, 2] = -_lowest_sole_point(model, origins, rot)
    origins = model.joint_centres(pelvis, rot)
    markers = model.markers(origins, rot)
    return Recording(
        {name: markers[:, j] for j, name in enumerate(model.marker_names)}, rate=fs, source=source, axes="lab"
    )


def _measurement_noise(shape: tuple[int, ...], noise_mm: float | None, seed: Seed) -> NDArray[np.float64] | None:
    """Codamotion noise of the given shape (None when ``noise_mm`` is 0)."""
    if noise_mm is not None and not noise_mm > 0:
        return None
    kwargs = {} if noise_mm is None else {"lateral_mm": float(noise_mm)}
    return codamotion_noise(shape, seed=seed, **kwargs)


def generating_cycle(
    subject: GaitSubject, n_points: int = 101, sequence: str | RotationSequence | Mapping[str, str] = "clinical"
) -> NDArray[np.float64]:
    """The subject's 15 true variables over one stride, shape (n_points, 15), degrees.

    With the default ``"clinical"`` (the sequences the normative curves
    compose in) the 12 generated angles are the subject's Fourier curves
    themselves; every variable is decomposed from the composed segment
    rotations, so the foot angles (and, for another ``sequence``, all angles)
    are the model's exact values.

    Examples
    --------
    >>> subj = draw_subjects(1, seed=0)[0]
    >>> generating_cycle(subj, 11).shape
    (11, 15)
    """
    phase = np.linspace(0.0, 1.0, _positive_int(n_points, "n_points"))
    right = normative_angles(phase, subject.coefficients)
    left = normative_angles(phase + 0.5, subject.coefficients)[:, 3:]
    rot = subject.model.segment_rotations(right, left)
    return subject.model.angles_from_rotations(rot[np.newaxis], sequence=sequence)[0]


def _positive_int(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be a positive int, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be a positive int (at least 1), got {value}")
    return int(value)


# --------------------------------------------------------------------------- sessions -> curves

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


def subject_markers(
    subj: GaitSubject,
    root: np.random.SeedSequence,
    n_sessions: int,
    n_trials: int,
    radius_cm: float,
    *,
    duration_s: float = 5.0,
    fs: float = 200.0,
    noise_mm: float | None = None,
    change: SessionChange | None = None,
) -> tuple[GaitTrials, NDArray[np.float64], NDArray[np.float64]]:
    """One subject's trials and markers: (trials, nominal markers, placed markers), session-major trials.

    The random streams are the children of ``root`` described in
    :func:`gait_session_curves`, so the same root gives the same markers;
    ``change`` adds a real change to the sessions it names (the same draws otherwise).
    """
    i = subj.index
    model = subj.model
    weights = None if change is None else np.repeat(change.weights(n_sessions), n_trials)
    trials = simulate_trials(
        subj,
        n_sessions * n_trials,
        seed=np.random.default_rng(child(root, 1, i)),
        duration_s=duration_s,
        fs=fs,
        change=change,
        change_weights=weights,
    )
    disp = placement_displacements(
        n_sessions, model.n_markers, radius_cm, seed=np.random.default_rng(child(root, 2, i))
    )
    nominal = trial_markers(trials, None, noise_mm=0.0)
    placed = trial_markers(trials, np.repeat(disp, n_trials, axis=0), noise_mm=0.0)
    # the same noise on both marker sets: they differ by the placement only
    noise = _measurement_noise(nominal.shape, noise_mm, np.random.default_rng(child(root, 3, i)))
    if noise is not None:
        nominal += noise
        placed += noise
    return trials, nominal, placed


def write_gait_c3d(
    out: str | os.PathLike[str],
    n_subjects: int = 10,
    n_sessions: int = 10,
    n_trials: int = 6,
    radius_cm: float = 2.0,
    seed: Seed = 0,
    *,
    duration_s: float = 5.0,
    fs: float = 200.0,
    noise_mm: float | None = None,
) -> Path:
    """Write the trials :func:`gait_session_curves` measures (placed markers) as C3D files, with statics.

    Layout ``<out>/S01/01/T1.c3d`` ..., a static standing trial per subject
    (``<out>/S01/static.c3d``, for the ``lower_limb`` model's calibration) and
    ``manifest.csv``; ``mocapfda curves --model lower_limb --manifest
    <out>/manifest.csv`` reads them back.  Returns the manifest's path.
    """
    from mocapfda.simulate.files import write_recordings

    root = root_seed(seed)
    subjects = draw_subjects(_positive_int(n_subjects, "n_subjects"), seed=np.random.default_rng(child(root, 0)))
    entries = []
    statics = {}
    for subj in subjects:
        trials, _, placed = subject_markers(
            subj, root, n_sessions, n_trials, radius_cm, duration_s=duration_s, fs=fs, noise_mm=noise_mm
        )
        name = f"S{subj.index + 1:02d}"
        statics[name] = static_recording(subj.model, fs=fs)
        recs = trial_recordings(placed, subj.model, trials.fs, source=f"gait simulation, subject {name}")
        for k, rec in enumerate(recs):
            entries.append((rec, name, f"{k // n_trials + 1:02d}", f"T{k % n_trials + 1}"))
    return write_recordings(out, entries, statics=statics)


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
