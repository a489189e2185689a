"""Simulate the paper's robot-arm experiment, f-PCA-filter the sessions and compare with Table I.

Pipeline (Haratian et al. 2014, Sections II.B-C and III): for each placement
error radius, a reference session (markers on their nominal spots) and N
sessions with every marker moved by exactly r in its segment's plane
(:mod:`mocapfda.simulate.robot_arm`, as :class:`mocapfda.io.Recording`
objects) -> the files pipeline :mod:`mocapfda.sessions` with the shipped
``robot_arm`` marker model (``mocapfda/models/robot_arm.toml``): segment frames by Gram-Schmidt
(:func:`mocapfda.frames.segment_frames`) -> flexion = first angle of the
paper's R = Rx Ry Rz (:func:`mocapfda.angles.joint_angles`) -> cycles from
maximal flexion to maximal flexion, found from marker #1's height
(:func:`mocapfda.cycles.find_cycle_events`) -> linear time normalisation and
the mean cycle of each session (:mod:`mocapfda.cycles`) -> the f-PCA filter
across the sessions (:class:`mocapfda.filter.FPCAFilter`) -> the paper's
"variation" from the reference, before and after
(:func:`mocapfda.metrics.variation_from_reference`), and the same measure
against the programmed angle, which only a simulation knows.

Curves are functions of the cycle in percent (``argvals`` 0..100); angles in
degrees. The reference session is one recording shared by all radii, as in
the paper.

Seeds: the run's ``seed`` is the root of a ``numpy.random.SeedSequence``; the
reference session uses the child with spawn key ``(0,)`` and the sessions of
radius r the child ``(1, round(r * 10000))`` (r in units of 1 um), so adding or
reordering radii does not change any other radius' numbers.

What the filter can and cannot do here: a marker moved rigidly with its own
segment turns that segment's measured frame by a constant rotation about the
hinge axis, which adds a constant to the measured flexion; the displaced hinge
marker (stuck to RB1 but used for RB2's long axis) adds an error of the form
``c0 + c1 cos(theta) + c2 sin(theta)``. A constant offset is indistinguishable
from a session that really flexed further: centred f-PCA keeps it whenever it
is the dominant mode (the filter only pulls sessions to the mean along the
discarded modes), and uncentred f-PCA absorbs it into the scale of the common
shape. Neither can remove what is common to all sessions (their mean error).

Measured (defaults, 10 sessions, averaged over seeds 0-19, ``mocapfda robot-arm
--seeds 20``, which prints every reading with its 95 % interval): variation before
1.85 deg at 1 cm and 3.70 deg at 2 cm (paper: 2.02 and 5.69); the three
functions 1, cos(theta), sin(theta) explain > 99.9 % of the session-to-session
deviations, so centred f-PCA has about three nonzero modes, all of them
placement error. Reductions: centred L = 1 about 7-10 %, uncentred L = 1
about 26-31 %, L >= 2 below 1 %; replacing every session by the session mean
(what "keep no mode" would give) 68-74 %, the only choice near the paper's
63 %. Measurement noise at the Codamotion level changes these by < 0.1 point,
and so does the basis (Fourier with 5 or the default number of functions,
cubic B-splines with 13, with or without the fit residual): the deviations are
smooth, so no basis separates them from the motion.
With the hinge marker stuck to RB2 instead (``--hinge-marker-on rb2``) both
measured frames are rigid with their segments, every session's error is a
constant, the between-session variation has rank one, and centred L = 1
removes nothing (0 %); uncentred L = 1 gives 21-27 %.

Examples
--------
>>> res = run_robot_arm(radii=(1.0,), n_sessions=4, seed=1)
>>> row = res.rows[0]
>>> row.radius_cm, row.before_deg > row.after_deg
(1.0, True)
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from skfda import FDataGrid
from skfda.representation.basis import FourierBasis

from mocapfda._seeds import Seed, child, root_seed
from mocapfda.angles import PAPER_SEQUENCE, RotationSequence
from mocapfda.cli import atomic_write_text, check_out_dir, make_out_dir
from mocapfda.cycles import find_cycle_events, mean_cycle, time_normalise
from mocapfda.experiments._report import (
    EQ17_NOTE,
    Interval,
    check_n_components,
    format_markdown_table,
    format_table,
    new_figure,
    nonnegative_float,
    nonnegative_int,
    over_seeds,
    positive_int,
    readings,
    reduction_pct,
    save_figure,
    seed_range,
    seed_rows_jsonable,
    write_json,
)
from mocapfda.filter import FPCAFilter
from mocapfda.io import Recording
from mocapfda.metrics import variation_from_reference
from mocapfda.model import MarkerModel, load_model
from mocapfda.sessions import process_recording, recording_angles
from mocapfda.simulate.noise import depth_sd_mm
from mocapfda.simulate.robot_arm import (
    FlexionProgram,
    RobotArmGeometry,
    RobotArmRecordings,
    simulate_robot_arm,
)

__all__ = [
    "PAPER_TABLE_I",
    "RobotArmCurves",
    "RobotArmResult",
    "RobotArmRow",
    "add_arguments",
    "filter_sessions",
    "format_seeds_table",
    "format_table_i",
    "measure_angles",
    "plot_curves",
    "robot_arm_session_curves",
    "run",
    "run_robot_arm",
    "seeds_robot_arm",
    "session_mean_cycles",
    "summary",
    "sweep_robot_arm",
]

#: Table I of the paper: radius (cm) -> (variation before, after) in degrees.
PAPER_TABLE_I: dict[float, tuple[float, float]] = {1.0: (2.02, 0.76), 2.0: (5.69, 2.10)}

#: Marker whose height marks maximal flexion (the paper's marker #1, next to the grabber).
CYCLE_MARKER = "m1"


# --------------------------------------------------------------------------- seeds


def _radius_key(radius_cm: float) -> int:
    return round(radius_cm * 10_000)


# --------------------------------------------------------------------------- markers -> curves


def measure_angles(recordings: RobotArmRecordings, sequence: str | RotationSequence = PAPER_SEQUENCE) -> np.ndarray:
    """Joint angles of RB2 relative to RB1 from the recorded markers, (n_sessions, n_frames, 3), degrees.

    Each session goes through the package's pipeline
    (:func:`mocapfda.sessions.recording_angles`) with the shipped ``robot_arm``
    marker model: frames by Gram-Schmidt from its segments (the markers of
    :data:`~mocapfda.simulate.robot_arm.FRAME_MARKERS`), angles decomposed with
    ``sequence`` (the paper's R = Rx Ry Rz by default), so column 0 is the
    flexion about the hinge (X) axis.

    Examples
    --------
    >>> rec = simulate_robot_arm(1, 0.0, noise_mm=0.0, seed=0)
    >>> bool(abs(measure_angles(rec)[0, :, 0] - rec.angle_deg).max() < 1e-9)
    True
    """
    model = robot_arm_model(sequence)
    return np.stack([recording_angles(r, model)[list(model.variables)].to_numpy() for r in recordings.recordings()])


def robot_arm_model(sequence: str | RotationSequence = PAPER_SEQUENCE, n_points: int = 101) -> MarkerModel:
    """The shipped ``robot_arm`` marker model, with another angle sequence or cycle length if asked."""
    model = load_model("robot_arm")
    joints = {k: replace(j, sequence=sequence) for k, j in model.joints.items()}  # type: ignore[arg-type]
    assert model.cycles is not None  # the shipped model cuts cycles
    return replace(model, joints=joints, cycles=replace(model.cycles, n_points=n_points))


def _session_curve(recording: Recording, model: MarkerModel) -> tuple[np.ndarray, int]:
    """Mean flexion cycle of one session through the pipeline, and its number of cycles."""
    result = process_recording(recording, model)
    return mean_cycle(result.cycles[..., 0]), result.cycles.shape[0]


def session_mean_cycles(
    flexion: np.ndarray, cycle_signal: np.ndarray, fs: float, n_points: int = 101
) -> tuple[np.ndarray, np.ndarray]:
    """Mean time-normalised cycle of each session.

    Parameters
    ----------
    flexion : ndarray, shape (n_sessions, n_frames)
        Angle to cut into cycles.
    cycle_signal : ndarray, shape (n_sessions, n_frames)
        Signal whose maxima mark the cycle boundaries (marker #1's height).
    fs : float
        Sampling rate (Hz).
    n_points : int
        Samples per normalised cycle, both ends included.

    Returns
    -------
    mean_cycles : ndarray, shape (n_sessions, n_points)
    n_cycles : ndarray of int, shape (n_sessions,)

    Examples
    --------
    Two sessions of a 1 Hz cosine; its maxima cut whole cycles:

    >>> fs = 100.0
    >>> t = np.arange(0, 6.5, 1 / fs)
    >>> x = np.tile(np.cos(2 * np.pi * t), (2, 1))
    >>> means, counts = session_mean_cycles(x, x, fs, n_points=5)
    >>> counts.tolist(), (np.round(means[0], 3) + 0.0).tolist()  # + 0.0 turns -0.0 into 0.0
    ([5, 5], [1.0, 0.0, -1.0, 0.0, 1.0])
    """
    flexion = np.asarray(flexion, dtype=float)
    cycle_signal = np.asarray(cycle_signal, dtype=float)
    if flexion.ndim != 2 or flexion.shape != cycle_signal.shape:
        raise ValueError(
            "flexion and cycle_signal must both be (n_sessions, n_frames), "
            f"got {flexion.shape} and {cycle_signal.shape}"
        )
    means = np.empty((flexion.shape[0], n_points))
    counts = np.empty(flexion.shape[0], dtype=int)
    for i in range(flexion.shape[0]):  # a handful of sessions; each call is vectorised over frames
        events = find_cycle_events(cycle_signal[i], fs, kind="max")
        cycles = time_normalise(flexion[i], events, n_points)
        means[i], counts[i] = mean_cycle(cycles), cycles.shape[0]
    return means, counts


@dataclass(frozen=True, eq=False)
class RobotArmCurves:
    """Mean flexion cycles of one radius' sessions, the reference and the truth (degrees).

    Attributes
    ----------
    argvals : ndarray, shape (n_points,)
        Cycle time in percent, 0..100 (maximal flexion to maximal flexion).
    sessions : ndarray, shape (n_sessions, n_points)
        Mean cycle of each perturbed session.
    reference : ndarray, shape (n_points,)
        Mean cycle of the reference session (nominal markers, with noise).
    truth : ndarray, shape (n_points,)
        Mean cycle of the programmed angle, cut at its exact maximal-flexion times.
    radius_cm, noise_mm : float
    n_cycles : ndarray of int, shape (n_sessions,)
        Cycles found in each session.
    reference_error_deg : float
        Largest absolute difference, over all frames, between the reference
        session's measured flexion and the programmed angle.
    """

    argvals: np.ndarray
    sessions: np.ndarray
    reference: np.ndarray
    truth: np.ndarray
    radius_cm: float
    noise_mm: float
    n_cycles: np.ndarray
    reference_error_deg: float

    def to_fdatagrid(self) -> FDataGrid:
        """The sessions as a scikit-fda ``FDataGrid`` over ``argvals``."""
        return FDataGrid(self.sessions, grid_points=self.argvals, domain_range=(0.0, 100.0))


def _check_run_args(radius_cm: float, n_sessions: int, noise_mm: float, n_points: int) -> None:
    if isinstance(radius_cm, bool) or not isinstance(radius_cm, (int, float, np.floating, np.integer)):
        raise TypeError(f"radius_cm must be a number of centimetres, got {type(radius_cm).__name__}")
    if not np.isfinite(radius_cm) or radius_cm < 0:
        raise ValueError(f"radius_cm must be a finite distance >= 0 in cm, got {radius_cm}")
    if isinstance(n_sessions, bool) or not isinstance(n_sessions, (int, np.integer)) or n_sessions < 2:
        raise ValueError(f"n_sessions must be an int >= 2 (f-PCA needs several sessions), got {n_sessions!r}")
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)) or n_points < 3:
        raise ValueError(f"n_points must be an int >= 3, got {n_points!r}")
    if isinstance(noise_mm, bool) or not isinstance(noise_mm, (int, float, np.floating, np.integer)):
        raise TypeError(f"noise_mm must be a number of millimetres, got {type(noise_mm).__name__}")
    if not np.isfinite(noise_mm) or noise_mm < 0:
        raise ValueError(f"noise_mm must be >= 0 (0 turns measurement noise off), got {noise_mm}")


def simulate_radius(
    radius_cm: float,
    n_sessions: int = 10,
    seed: Seed = 0,
    noise_mm: float = 0.05,
    *,
    geometry: RobotArmGeometry | None = None,
    program: FlexionProgram | None = None,
) -> tuple[RobotArmRecordings, RobotArmRecordings]:
    """The reference session and the ``n_sessions`` perturbed ones of one radius (the run's seeds)."""
    root = root_seed(seed)
    common = {"noise_mm": noise_mm, "geometry": geometry, "program": program}
    ref = simulate_robot_arm(1, 0.0, **common, seed=child(root, 0))  # type: ignore[arg-type]
    rec = simulate_robot_arm(n_sessions, radius_cm / 100.0, **common, seed=child(root, 1, _radius_key(radius_cm)))  # type: ignore[arg-type]
    return ref, rec


def write_robot_arm_c3d(
    out: str | Path,
    radii: tuple[float, ...] = (1.0, 2.0),
    n_sessions: int = 10,
    seed: Seed = 0,
    noise_mm: float = 0.05,
    *,
    geometry: RobotArmGeometry | None = None,
) -> Path:
    """Write the run's recordings as C3D files: ``<out>/r<radius>cm/<session>/T1.c3d`` (session ``ref``: the reference).

    ``mocapfda curves --model robot_arm --manifest <out>/manifest.csv`` reads
    them back (subject = the radius).  Returns the manifest's path.
    """
    from mocapfda.simulate.files import write_recordings

    entries = []
    for radius in radii:
        ref, rec = simulate_radius(radius, n_sessions, seed, noise_mm, geometry=geometry)
        subject = f"r{radius:g}cm"
        entries.append((ref.recordings()[0], subject, "ref", "T1"))
        entries += [(r, subject, f"{k + 1:02d}", "T1") for k, r in enumerate(rec.recordings())]
    return write_recordings(out, entries)


def robot_arm_session_curves(
    radius_cm: float,
    n_sessions: int = 10,
    seed: Seed = 0,
    noise_mm: float = 0.05,
    n_points: int = 101,
    *,
    geometry: RobotArmGeometry | None = None,
    program: FlexionProgram | None = None,
) -> RobotArmCurves:
    """Simulate one radius of the experiment and reduce every session to its mean flexion cycle.

    Parameters
    ----------
    radius_cm : float
        Placement error: every marker moved by exactly this distance (cm).
    n_sessions : int, default 10
    seed : int, Generator or SeedSequence, default 0
        Root seed of the run (see the module docstring for how the reference
        and each radius get independent streams from it).
    noise_mm : float, default 0.05
        Lateral measurement-noise SD in mm; depth SD is 6x; 0 turns it off.
    n_points : int, default 101
        Samples per normalised cycle (101 -> 1 % steps).
    geometry, program : optional
        Arm and programmed motion; defaults as in :mod:`mocapfda.simulate.robot_arm`.

    Returns
    -------
    RobotArmCurves

    Examples
    --------
    >>> c = robot_arm_session_curves(2.0, n_sessions=3, noise_mm=0.0)
    >>> c.sessions.shape, c.argvals[[0, -1]].tolist()
    ((3, 101), [0.0, 100.0])
    >>> bool(c.reference_error_deg < 1e-9)  # clean nominal markers give the programmed angle
    True
    """
    _check_run_args(radius_cm, n_sessions, noise_mm, n_points)
    ref, rec = simulate_radius(radius_cm, n_sessions, seed, noise_mm, geometry=geometry, program=program)
    model = robot_arm_model(n_points=n_points)

    g = rec.geometry
    layout = (
        f"the arm's marker layout (hinge_offset_m {g.hinge_offset_m}, plate_offset_m {g.plate_offset_m} from the "
        "long axes)"
    )
    try:
        ref_flexion = measure_angles(ref)[0, :, 0]
        ((reference, _),) = [_session_curve(r, model) for r in ref.recordings()]
    except ValueError as err:
        # the reference markers sit on their nominal spots: only the noise can have made them collinear
        raise ValueError(
            f"noise_mm={noise_mm} (--noise-mm; depth SD {depth_sd_mm(noise_mm):g} mm) is too large for {layout}: "
            "even the reference session's markers became (nearly) collinear with a segment's long axis in some "
            "frames, so its frames cannot be built. "
            "Use a noise level of a few tenths of a mm (the paper's Codamotion: 0.05)."
        ) from err
    try:
        per_session = [_session_curve(r, model) for r in rec.recordings()]
    except ValueError as err:
        raise ValueError(
            f"radius_cm={radius_cm} (--radius-cm) with noise_mm={noise_mm} (--noise-mm) is too large for {layout}: "
            "some perturbed markers became (nearly) collinear with a segment's long axis in some frames. Use a smaller "
            "radius or noise, or a RobotArmGeometry whose offsets exceed about three times the radius."
        ) from err
    sessions = np.array([curve for curve, _ in per_session])
    n_cycles = np.array([count for _, count in per_session])
    # the truth is cut at the programme's exact maximal-flexion times (fractional samples)
    truth = mean_cycle(time_normalise(ref.angle_deg, ref.max_flexion_times_s * ref.fs, n_points))
    return RobotArmCurves(
        argvals=np.linspace(0.0, 100.0, n_points),
        sessions=sessions,
        reference=reference,
        truth=truth,
        radius_cm=float(radius_cm),
        noise_mm=float(noise_mm),
        n_cycles=n_cycles,
        reference_error_deg=float(np.max(np.abs(ref_flexion - ref.angle_deg))),
    )


def fourier_n_basis(n_points: int) -> int:
    """Size of the experiment's Fourier basis: ``2 * (n_points // 4) + 1``, capped at 51.

    About half the points (two samples per coefficient or more, so the fit
    does not interpolate noise), odd as a Fourier basis needs. The robot
    arm's cycles are periodic (maximal flexion to maximal flexion), so a
    Fourier basis suits them; it was ``FPCAFilter``'s default before the
    filter's default became B-splines, and the experiment keeps it so its
    numbers stay the same.

    Examples
    --------
    >>> fourier_n_basis(101), fourier_n_basis(21), fourier_n_basis(3)
    (51, 11, 1)
    """
    return min(2 * (int(n_points) // 4) + 1, 51)


def filter_sessions(
    curves: RobotArmCurves,
    components: int = 1,
    *,
    centerfns: bool = True,
    n_basis: int | None = None,
    keep: str = "dominant",
) -> np.ndarray:
    """Apply the f-PCA filter across the sessions of one radius; returns (n_sessions, n_points).

    A thin wrapper over :class:`~mocapfda.filter.FPCAFilter` on a Fourier
    basis over the cycle (``n_basis`` functions, odd; None is
    :func:`fourier_n_basis`), fit residual kept, so the filter removes the
    discarded modes and nothing else. ``keep="minor"`` removes the
    ``components`` dominant modes instead (equation 17's ``x^(filtered)``).

    Examples
    --------
    >>> c = robot_arm_session_curves(1.0, n_sessions=4, noise_mm=0.0)
    >>> after = filter_sessions(c, components=1)
    >>> after.shape, bool(np.allclose(after.mean(axis=0), c.sessions.mean(axis=0)))  # centred: mean kept
    ((4, 101), True)
    >>> bool(np.allclose(filter_sessions(c, components=3), c.sessions))  # all N - 1 modes: unchanged
    True
    """
    X = curves.to_fdatagrid()
    size = fourier_n_basis(X.grid_points[0].size) if n_basis is None else n_basis
    if size < 1 or size % 2 == 0:
        raise ValueError(
            f"n_basis must be an odd int >= 1 (a Fourier basis: a constant plus sine/cosine pairs), got {size}."
        )
    basis = FourierBasis(domain_range=X.domain_range[0], n_basis=size)
    filt = FPCAFilter(n_components=components, centering=centerfns, keep=keep, basis=basis)
    return filt.fit_transform(X).data_matrix[..., 0]


# --------------------------------------------------------------------------- the whole experiment


@dataclass(frozen=True)
class RobotArmRow:
    """One line of the Table-I-like result (degrees, percent).

    ``before_deg``/``after_deg``: the paper's variation from the reference
    (mean over sessions of the mean absolute difference per sample);
    ``truth_before_deg``/``truth_after_deg``: the same measure against the
    programmed angle; ``paper_before_deg``/``paper_after_deg``: Table I, or
    None for radii the paper did not run.
    """

    radius_cm: float
    before_deg: float
    after_deg: float
    reduction_pct: float
    truth_before_deg: float
    truth_after_deg: float
    truth_reduction_pct: float
    paper_before_deg: float | None
    paper_after_deg: float | None
    paper_reduction_pct: float | None


@dataclass(frozen=True, eq=False)
class RobotArmResult:
    """Everything a report needs: rows, the curves before and after, and the settings."""

    rows: tuple[RobotArmRow, ...]
    curves: tuple[RobotArmCurves, ...]
    filtered: tuple[np.ndarray, ...]
    reference_error_deg: float
    settings: dict[str, Any] = field(default_factory=dict)


def run_robot_arm(
    radii: tuple[float, ...] = (1.0, 2.0),
    n_sessions: int = 10,
    seed: Seed = 0,
    components: int = 1,
    noise_mm: float = 0.05,
    n_points: int = 101,
    centerfns: bool = True,
    n_basis: int | None = None,
    *,
    geometry: RobotArmGeometry | None = None,
    program: FlexionProgram | None = None,
) -> RobotArmResult:
    """Run the robot-arm experiment for several radii and measure the filter.

    Parameters
    ----------
    radii : tuple of float, default (1.0, 2.0)
        Placement error radii in cm (the paper's Table I has 1 and 2).
    n_sessions, seed, noise_mm, n_points, geometry, program
        As in :func:`robot_arm_session_curves`.
    components : int, default 1
        ``L``, modes kept by the filter (the paper keeps the most dominant one).
    centerfns : bool, default True
        Centred f-PCA (R's ``pca.fd`` default and the paper's text: "usually
        after subtracting the mean"); False is the paper's equation (11).
    n_basis : int or None
        Fourier basis size of the filter (odd); None is :func:`fourier_n_basis`.

    Returns
    -------
    RobotArmResult
    """
    radii = tuple(float(r) for r in np.atleast_1d(np.asarray(radii, dtype=float)))
    if not radii:
        raise ValueError("radii must hold at least one radius in cm, e.g. (1.0, 2.0)")
    if len(set(radii)) != len(radii):
        raise ValueError(f"radii must be distinct, got {radii}")
    root = root_seed(seed)
    rows, all_curves, filtered = [], [], []
    for r in radii:
        curves = robot_arm_session_curves(r, n_sessions, root, noise_mm, n_points, geometry=geometry, program=program)
        after = filter_sessions(curves, components, centerfns=centerfns, n_basis=n_basis)
        before_v = variation_from_reference(curves.sessions, curves.reference)
        after_v = variation_from_reference(after, curves.reference)
        truth_before = variation_from_reference(curves.sessions, curves.truth)
        truth_after = variation_from_reference(after, curves.truth)
        paper = PAPER_TABLE_I.get(r)
        rows.append(
            RobotArmRow(
                radius_cm=r,
                before_deg=float(before_v),
                after_deg=float(after_v),
                reduction_pct=reduction_pct(before_v, after_v),
                truth_before_deg=float(truth_before),
                truth_after_deg=float(truth_after),
                truth_reduction_pct=reduction_pct(truth_before, truth_after),
                paper_before_deg=None if paper is None else paper[0],
                paper_after_deg=None if paper is None else paper[1],
                paper_reduction_pct=None if paper is None else reduction_pct(*paper),
            )
        )
        all_curves.append(curves)
        filtered.append(after)
    geometry = RobotArmGeometry() if geometry is None else geometry
    program = FlexionProgram() if program is None else program
    settings = {
        "radii_cm": list(radii),
        "n_sessions": n_sessions,
        "seed": seed if isinstance(seed, (int, np.integer)) else repr(seed),
        "components": components,
        "centerfns": centerfns,
        "n_basis": n_basis,
        "noise_lateral_mm": noise_mm,
        "noise_depth_mm": depth_sd_mm(noise_mm),
        "n_points": n_points,
        "argvals": "percent of cycle, 0..100, maximal flexion to maximal flexion",
        "variation": "mean over sessions of sum(|session - reference|) / n_points, degrees",
        "geometry": asdict(geometry),
        "program": asdict(program),
    }
    return RobotArmResult(
        rows=tuple(rows),
        curves=tuple(all_curves),
        filtered=tuple(filtered),
        # the reference recording is shared by all radii
        reference_error_deg=all_curves[0].reference_error_deg,
        settings=settings,
    )


def sweep_robot_arm(
    radii: tuple[float, ...] = (1.0, 2.0),
    seeds: tuple[int, ...] = tuple(range(5)),
    components: tuple[int, ...] = (1, 2, 3),
    centerfns: tuple[bool, ...] = (True, False),
    noise_mm: tuple[float, ...] = (0.05, 0.0),
    n_sessions: int = 10,
    n_points: int = 101,
) -> pd.DataFrame:
    """Variation before/after the filter over a grid of settings, one row per combination.

    The curves are simulated once per (noise, seed, radius) and filtered with
    every (centerfns, components) pair, so the filter settings are compared on
    identical sessions. Each (seed, radius) gives the same sessions as
    :func:`run_robot_arm` with that seed.

    Returns
    -------
    pandas.DataFrame
        Columns ``noise_mm, seed, radius_cm, centerfns, components,
        before_deg, after_deg, reduction_pct``.

    Examples
    --------
    >>> df = sweep_robot_arm(radii=(1.0,), seeds=(0,), components=(1,), centerfns=(True, False), noise_mm=(0.0,),
    ...                      n_sessions=4)
    >>> df[["centerfns", "components"]].values.tolist()
    [[True, 1], [False, 1]]
    >>> df.groupby("centerfns").reduction_pct.mean().index.tolist()
    [False, True]
    """
    records = []
    for noise, seed, r in itertools.product(noise_mm, seeds, radii):
        curves = robot_arm_session_curves(r, n_sessions, seed, noise, n_points)
        before = variation_from_reference(curves.sessions, curves.reference)
        for centred, n_keep in itertools.product(centerfns, components):
            after = variation_from_reference(filter_sessions(curves, n_keep, centerfns=centred), curves.reference)
            records.append(
                {
                    "noise_mm": float(noise),
                    "seed": seed,
                    "radius_cm": float(r),
                    "centerfns": bool(centred),
                    "components": int(n_keep),
                    "before_deg": float(before),
                    "after_deg": float(after),
                    "reduction_pct": reduction_pct(before, after),
                }
            )
    return pd.DataFrame.from_records(records)


#: Figures summarised over seeds, per radius and reading (degrees, percent).
SEED_VALUES = (
    "before_deg",
    "after_deg",
    "reduction_pct",
    "truth_before_deg",
    "truth_after_deg",
    "truth_reduction_pct",
)


def seeds_robot_arm(
    radii: tuple[float, ...] = (1.0, 2.0),
    seeds: tuple[int, ...] = tuple(range(20)),
    n_sessions: int = 10,
    components: int = 1,
    noise_mm: float = 0.05,
    n_points: int = 101,
    *,
    geometry: RobotArmGeometry | None = None,
    program: FlexionProgram | None = None,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Table I for every reading of the paper's filter, over seeds: mean and 95 % interval.

    Each (seed, radius) simulates the same sessions as :func:`run_robot_arm`
    with that seed, and every reading of
    :func:`~mocapfda.experiments._report.readings` (``L = components``)
    filters those same sessions.

    Returns
    -------
    rows : list of dict
        One per (radius, reading): ``radius_cm``, ``reading``, ``paper``
        (whether it is the paper's filter), ``seeds`` and an
        :class:`~mocapfda.experiments._report.Interval` for each of
        :data:`SEED_VALUES`.
    records : list of dict
        The per-seed values behind them.

    Examples
    --------
    >>> rows, recs = seeds_robot_arm(radii=(1.0,), seeds=(0, 1), n_sessions=4, noise_mm=0.0)
    >>> [r["reading"] for r in rows][:2], len(recs)
    (['paper: centred, keep L=1 dominant', 'uncentred, keep L=1 dominant'], 10)
    >>> mean_only = rows[-1]["reduction_pct"]
    >>> mean_only.n, bool(mean_only.mean > rows[0]["reduction_pct"].mean)
    (2, True)
    """
    records: list[dict[str, Any]] = []
    for seed in seeds:
        for r in radii:
            curves = robot_arm_session_curves(
                r, n_sessions, seed, noise_mm, n_points, geometry=geometry, program=program
            )
            before = variation_from_reference(curves.sessions, curves.reference)
            truth_before = variation_from_reference(curves.sessions, curves.truth)
            for reading in readings(components):
                after_curves = filter_sessions(
                    curves, reading.n_components, centerfns=reading.centering, keep=reading.keep
                )
                after = variation_from_reference(after_curves, curves.reference)
                truth_after = variation_from_reference(after_curves, curves.truth)
                records.append(
                    {
                        "seed": int(seed),
                        "radius_cm": float(r),
                        "reading": reading.label,
                        "paper": reading.is_paper,
                        "before_deg": float(before),
                        "after_deg": float(after),
                        "reduction_pct": reduction_pct(before, after),
                        "truth_before_deg": float(truth_before),
                        "truth_after_deg": float(truth_after),
                        "truth_reduction_pct": reduction_pct(truth_before, truth_after),
                    }
                )
    return over_seeds(records, ["radius_cm", "reading", "paper"], SEED_VALUES), records


def format_seeds_table(rows: list[dict[str, Any]], *, markdown: bool = False) -> str:
    """The over-seeds table: one line per (radius, reading), each figure as ``mean [95 % interval]``."""
    headers = [
        "radius",
        "reading",
        "before",
        "after",
        "reduction %",
        "paper red. %",
        "truth before",
        "truth after",
        "truth red. %",
    ]
    body = []
    for row in rows:
        paper = PAPER_TABLE_I.get(row["radius_cm"])
        body.append(
            [
                f"{row['radius_cm']:g} cm",
                row["reading"],
                *(row[k] for k in ("before_deg", "after_deg", "reduction_pct")),
                None if paper is None else reduction_pct(*paper),
                *(row[k] for k in ("truth_before_deg", "truth_after_deg", "truth_reduction_pct")),
            ]
        )
    fmts = [".2f", ".2f", ".2f", ".2f", ".1f", ".1f", ".2f", ".2f", ".1f"]
    cells = [[c.format(f) if isinstance(c, Interval) else c for c, f in zip(line, fmts)] for line in body]
    if markdown:
        return format_markdown_table(headers, cells, floatfmt=".1f")
    return format_table(headers, cells, floatfmt=fmts)


# --------------------------------------------------------------------------- reporting


def format_table_i(result: RobotArmResult) -> str:
    """Table I next to the paper's numbers, plus a line of settings."""
    headers = [
        "radius",
        "before",
        "after",
        "reduction %",
        "paper before",
        "paper after",
        "paper red. %",
        "truth before",
        "truth after",
    ]
    rows = [
        [
            f"{r.radius_cm:g} cm",
            r.before_deg,
            r.after_deg,
            r.reduction_pct,
            r.paper_before_deg,
            r.paper_after_deg,
            r.paper_reduction_pct,
            r.truth_before_deg,
            r.truth_after_deg,
        ]
        for r in result.rows
    ]
    s = result.settings
    note = (
        f"{s['n_sessions']} sessions per radius, seed {s['seed']}, L = {s['components']} "
        f"({'centred' if s['centerfns'] else 'uncentred'} f-PCA), noise {s['noise_lateral_mm']:g} mm lateral / "
        f"{s['noise_depth_mm']:g} mm depth, {s['n_points']} points per cycle; "
        f"reference vs programmed angle: max |error| {result.reference_error_deg:.3g} deg"
    )
    title = "Variation around the reference action (deg): ours vs the paper's Table I; 'truth' = vs programmed angle"
    fmts = [".2f", ".2f", ".2f", ".1f", ".2f", ".2f", ".1f", ".2f", ".2f"]
    return "\n".join([title, format_table(headers, rows, floatfmt=fmts), note])


def summary(result: RobotArmResult) -> dict[str, Any]:
    """The ``summary.json`` content: rows, reference error and settings.

    Examples
    --------
    >>> s = summary(run_robot_arm(radii=(2.0,), n_sessions=3, noise_mm=0.0))
    >>> sorted(s), sorted(s["rows"][0])[:4]
    (['reference_error_deg', 'rows', 'settings'], ['after_deg', 'before_deg', 'paper_after_deg', 'paper_before_deg'])
    """
    return {
        "rows": [asdict(r) for r in result.rows],
        "reference_error_deg": result.reference_error_deg,
        "settings": result.settings,
    }


def plot_curves(result: RobotArmResult, path: str | Path) -> Path:
    """PNG: one column per radius; rows: curves before, after, and their deviation from the reference."""
    fig, axes = new_figure(3, len(result.curves))
    for j, (c, after) in enumerate(zip(result.curves, result.filtered)):
        for i, (label, data) in enumerate((("before", c.sessions), ("after", after))):
            ax = axes[i, j]
            ax.plot(c.argvals, data.T, lw=0.8, alpha=0.7)
            ax.plot(c.argvals, c.reference, color="k", lw=1.8, label="reference")
            ax.plot(c.argvals, c.truth, color="tab:red", ls="--", lw=1.2, label="programmed")
            ax.set_title(f"{c.radius_cm:g} cm, {label} the filter")
            ax.set_ylabel("flexion (deg)")
        ax = axes[2, j]
        ax.axhline(0.0, color="k", lw=1)
        ax.plot(c.argvals, (c.sessions - c.reference).T, color="tab:gray", lw=0.8, alpha=0.8)
        ax.plot(c.argvals, (after - c.reference).T, color="tab:blue", lw=0.8, alpha=0.8)
        ax.set_title(f"{c.radius_cm:g} cm: minus reference (grey before, blue after)", fontsize="medium")
        ax.set_ylabel("deg")
        ax.set_xlabel("cycle (%)")
    axes[0, 0].legend(loc="upper center", fontsize="small")
    return save_figure(fig, path)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``mocapfda robot-arm``."""
    parser.add_argument(
        "--radius-cm",
        type=nonnegative_float,
        nargs="+",
        default=[1.0, 2.0],
        metavar="R",
        help="placement error radii in cm (default: 1 2, as the paper's Table I)",
    )
    parser.add_argument(
        "--sessions", type=positive_int, default=10, metavar="N", help="sessions per radius (default 10)"
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="root random seed (default 0)")
    parser.add_argument(
        "--components",
        type=nonnegative_int,
        default=1,
        metavar="L",
        help="f-PCA modes kept (default 1); 0 keeps the sessions' mean only (centred f-PCA only)",
    )
    parser.add_argument(
        "--noise-mm",
        type=nonnegative_float,
        default=0.05,
        metavar="X",
        help="lateral measurement-noise SD in mm; depth SD is 6X (default 0.05 -> 0.3 mm); 0 turns noise off",
    )
    parser.add_argument("--points", type=positive_int, default=101, metavar="P", help="samples per cycle (default 101)")
    parser.add_argument(
        "--uncentred",
        action="store_true",
        help="uncentred f-PCA (the paper's equation 11) instead of centred (R's pca.fd default)",
    )
    parser.add_argument(
        "--hinge-marker-on",
        choices=("rb1", "rb2"),
        default="rb1",
        help="body a displaced hinge marker is stuck to (default rb1; with rb2 every segment frame is rigid "
        "and the placement error is a pure constant offset)",
    )
    parser.add_argument(
        "--seeds",
        type=positive_int,
        default=1,
        metavar="K",
        help="also run seeds S..S+K-1 and report every figure as mean and 95 %% interval over them, for the "
        "paper's filter and each reading of its ambiguities (writes seeds.md, a markdown table); default 1",
    )
    parser.add_argument("--out", required=True, type=str, metavar="DIR", help="directory for summary.json and figures")

    parser.add_argument(
        "--write-c3d",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write the simulated recordings as C3D files and a manifest.csv for `mocapfda curves --model robot_arm`",
    )


def _check_cli(args: argparse.Namespace) -> None:
    """Refuse, before computing, settings whose result would be meaningless (messages name the options)."""
    n_basis = fourier_n_basis(args.points)
    if n_basis < 3:
        raise ValueError(
            f"--points {args.points} gives a Fourier basis of {n_basis} function (a constant), which cannot "
            "separate a session's shape from its offset; pass --points 4 or more (default 101)"
        )
    if args.sessions < 2:
        raise ValueError(f"--sessions {args.sessions}: f-PCA needs at least 2 sessions per radius to compare")
    check_n_components(args.components, args.sessions, centering=not args.uncentred, n_basis=n_basis)
    if args.seed < 0:
        raise ValueError(f"--seed must be a non-negative int, got {args.seed}")
    if getattr(args, "write_c3d", None) is not None:
        check_out_dir(args.write_c3d, create=False, option="--write-c3d")  # the C3D folder too, before computing


def run(args: argparse.Namespace) -> int:
    """Run the experiment from parsed CLI options; write summary.json and the figures; print the tables.

    The output folder and the options are checked before anything is
    computed; the folder is made only when the results are written, and the
    files are written before the tables are printed (so ``| head`` cuts the
    printout, not the results).
    """
    start = time.perf_counter()
    try:
        _check_cli(args)
        out = check_out_dir(args.out, create=False)  # made only when the results are written
        geometry = RobotArmGeometry(hinge_marker_body=args.hinge_marker_on)
        result = run_robot_arm(
            radii=tuple(args.radius_cm),
            n_sessions=args.sessions,
            seed=args.seed,
            components=args.components,
            noise_mm=args.noise_mm,
            n_points=args.points,
            centerfns=not args.uncentred,
            geometry=geometry,
        )
        seed_rows: list[dict[str, Any]] = []
        if args.seeds > 1:
            seed_rows, _ = seeds_robot_arm(
                radii=tuple(args.radius_cm),
                seeds=seed_range(args.seed, args.seeds),
                n_sessions=args.sessions,
                components=args.components,
                noise_mm=args.noise_mm,
                n_points=args.points,
                geometry=geometry,
            )
    except ValueError as err:
        print(f"mocapfda robot-arm: error: {err}", file=sys.stderr)
        return 2
    make_out_dir(out)
    data = summary(result)
    written = []
    if seed_rows:
        data["over_seeds"] = {
            "seeds": list(seed_range(args.seed, args.seeds)),
            "interval": "95 % confidence interval of the mean over seeds (Student t)",
            "note": EQ17_NOTE,
            "rows": seed_rows_jsonable(seed_rows),
        }
        md = out / "seeds.md"
        atomic_write_text(md, _seeds_markdown(args, seed_rows))
        written.append(md)
    written.insert(0, write_json(out / "summary.json", data))
    written.append(plot_curves(result, out / "robot_arm_curves.png"))
    print(format_table_i(result))
    if seed_rows:
        print(
            f"\nOver seeds {args.seed}..{args.seed + args.seeds - 1}: mean [95 % interval of the mean], every reading"
        )
        print(format_seeds_table(seed_rows))
        print(EQ17_NOTE)
    print(f"wrote {', '.join(str(p) for p in written)} ({time.perf_counter() - start:.1f} s)")
    if getattr(args, "write_c3d", None) is not None:
        manifest = write_robot_arm_c3d(
            args.write_c3d,
            tuple(args.radius_cm),
            args.sessions,
            args.seed,
            args.noise_mm,
            geometry=RobotArmGeometry(hinge_marker_body=args.hinge_marker_on),
        )
        print(f"wrote the recordings as C3D files, listed in {manifest}")
    return 0


def _seeds_markdown(args: argparse.Namespace, rows: list[dict[str, Any]]) -> str:
    command = " ".join(
        ["mocapfda robot-arm", "--seeds", str(args.seeds)]
        + (["--seed", str(args.seed)] if args.seed else [])
        + (["--sessions", str(args.sessions)] if args.sessions != 10 else [])
        + (["--components", str(args.components)] if args.components != 1 else [])
    )
    return (
        f"Robot arm, {args.sessions} sessions per radius, variation from the reference in deg, "
        f"mean [95 % interval of the mean] over seeds {args.seed}..{args.seed + args.seeds - 1} "
        f"(`{command}`).\n\n" + format_seeds_table(rows, markdown=True) + "\n\n" + EQ17_NOTE + "\n"
    )
