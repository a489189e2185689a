"""Simulated gait sessions with marker placement error and their ground truth.

The paper's human experiment (Section II.B): subjects walk at their normal
speed, six 5-second trials at 200 Hz per session, and before each session the
markers are re-placed with random errors within 2 cm of the landmarks.  This
module draws subjects (heights from the paper's subject table, per-subject gait
curves), walks them through trials with the lower-limb model of
:mod:`mocapfda.simulate.gait_model`, and produces marker trajectories with and
without placement error, plus the known heel contacts. It makes markers and truth only: the
measuring (frames, angles, cycles, session curves) is the pipeline's, in
:mod:`mocapfda.experiments.gait.curves`.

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
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from mocapfda._seeds import Seed, as_generator, child, root_seed
from mocapfda.simulate.change import SessionChange
from mocapfda.simulate.gait_model import (
    LowerLimbModel,
    build_model,
    normative_angles,
    normative_coefficients,
)
from mocapfda.simulate.noise import codamotion_noise

if TYPE_CHECKING:
    from mocapfda.angles import RotationSequence

__all__ = [
    "SUBJECT_TABLE",
    "GaitSubject",
    "GaitTrials",
    "draw_subjects",
    "static_recording",
    "subject_markers",
    "generating_cycle",
    "placement_displacements",
    "simulate_trials",
    "trial_markers",
    "trial_recordings",
    "write_gait_c3d",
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


# --------------------------------------------------------------------------- one subject's markers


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
    :func:`mocapfda.experiments.gait.curves.gait_session_curves`, so the same root gives the same markers;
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
    """Write the trials :func:`~mocapfda.experiments.gait.curves.gait_session_curves` measures (placed markers) as C3D files, with statics.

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
