"""The robot-arm experiment (the paper's Table I): the experiment's API (simulated sessions -> curves -> filter -> metrics)."""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from skfda import FDataGrid

from mocapfda._seeds import Seed, child, root_seed
from mocapfda.angles import PAPER_SEQUENCE, RotationSequence
from mocapfda.cycles import find_cycle_events, mean_cycle, time_normalise
from mocapfda.experiments._report import (
    over_seeds,
    readings,
    reduction_pct,
)
from mocapfda.filter import Keep, periodic_basis
from mocapfda.io import Recording
from mocapfda.metrics import variation_from_reference
from mocapfda.model import MarkerModel, load_model
from mocapfda.pipeline import filter_sessions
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
    "measure_angles",
    "robot_arm_session_curves",
    "run_robot_arm",
    "seeds_robot_arm",
    "session_mean_cycles",
    "sweep_robot_arm",
]


#: Table I of the paper: radius (cm) -> (variation before, after) in degrees.
PAPER_TABLE_I: dict[float, tuple[float, float]] = {1.0: (2.02, 0.76), 2.0: (5.69, 2.10)}


#: Marker whose height marks maximal flexion (the paper's marker #1, next to the grabber).
CYCLE_MARKER = "m1"


def _radius_key(radius_cm: float) -> int:
    return round(radius_cm * 10_000)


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


def _filter(
    curves: RobotArmCurves,
    n_components: int,
    *,
    centering: bool = True,
    n_basis: int | None = None,
    keep: Keep = "dominant",
) -> np.ndarray:
    # The experiment's basis: Fourier over the cycle (its cycles are periodic: maximal flexion to
    # maximal flexion), of default_n_basis(periodic=True) functions unless n_basis says otherwise.
    grid = curves.argvals
    basis = periodic_basis((grid[0], grid[-1]), n_basis, n_points=grid.size)
    return filter_sessions(
        curves.sessions, grid, n_components=n_components, keep=keep, centering=centering, basis=basis
    )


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
    n_components: int = 1,
    noise_mm: float = 0.05,
    n_points: int = 101,
    centering: bool = True,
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
    n_components : int, default 1
        ``L``, modes kept by the filter (the paper keeps the most dominant one).
    centering : bool, default True
        Centred f-PCA (R's ``pca.fd`` default and the paper's text: "usually
        after subtracting the mean"); False is the paper's equation (11).
    n_basis : int or None
        Fourier basis size of the filter (odd); None is
        :func:`~mocapfda.filter.default_n_basis` ``(n_points, periodic=True)``.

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
        after = _filter(curves, n_components, centering=centering, n_basis=n_basis)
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
        "n_components": n_components,
        "centering": centering,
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
    n_components: tuple[int, ...] = (1, 2, 3),
    centering: tuple[bool, ...] = (True, False),
    noise_mm: tuple[float, ...] = (0.05, 0.0),
    n_sessions: int = 10,
    n_points: int = 101,
) -> pd.DataFrame:
    """Variation before/after the filter over a grid of settings, one row per combination.

    The curves are simulated once per (noise, seed, radius) and filtered with
    every (centering, n_components) pair, so the filter settings are compared on
    identical sessions. Each (seed, radius) gives the same sessions as
    :func:`run_robot_arm` with that seed.

    Returns
    -------
    pandas.DataFrame
        Columns ``noise_mm, seed, radius_cm, centering, n_components,
        before_deg, after_deg, reduction_pct``.

    Examples
    --------
    >>> df = sweep_robot_arm(radii=(1.0,), seeds=(0,), n_components=(1,), centering=(True, False), noise_mm=(0.0,),
    ...                      n_sessions=4)
    >>> df[["centering", "n_components"]].values.tolist()
    [[True, 1], [False, 1]]
    >>> df.groupby("centering").reduction_pct.mean().index.tolist()
    [False, True]
    """
    records = []
    for noise, seed, r in itertools.product(noise_mm, seeds, radii):
        curves = robot_arm_session_curves(r, n_sessions, seed, noise, n_points)
        before = variation_from_reference(curves.sessions, curves.reference)
        for centred, n_keep in itertools.product(centering, n_components):
            after = variation_from_reference(_filter(curves, n_keep, centering=centred), curves.reference)
            records.append(
                {
                    "noise_mm": float(noise),
                    "seed": seed,
                    "radius_cm": float(r),
                    "centering": bool(centred),
                    "n_components": int(n_keep),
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
    n_components: int = 1,
    noise_mm: float = 0.05,
    n_points: int = 101,
    *,
    geometry: RobotArmGeometry | None = None,
    program: FlexionProgram | None = None,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Table I for every reading of the paper's filter, over seeds: mean and 95 % interval.

    Each (seed, radius) simulates the same sessions as :func:`run_robot_arm`
    with that seed, and every reading of
    :func:`~mocapfda.experiments._report.readings` (``L = n_components``)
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
            for reading in readings(n_components):
                after_curves = _filter(curves, reading.n_components, centering=reading.centering, keep=reading.keep)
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
