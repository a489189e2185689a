"""From recordings to session curves: one pipeline for files and simulations.

recording + model -> per-frame joint angles -> cycles -> time-normalised cycles
-> session curve (the mean over the session's trials' cycles).

The steps are the package's own (:func:`mocapfda.frames.segment_frames`,
:func:`mocapfda.angles.joint_angles`, :mod:`mocapfda.cycles`,
:func:`mocapfda.gait_events.heel_contacts`); this module only wires them to a
:class:`~mocapfda.model.MarkerModel` and keeps the books (what was found,
what was dropped and why).

The curves table
----------------
Curves travel as one tidy :class:`pandas.DataFrame` with the columns
:data:`COLUMNS` = ``subject, session, trial, cycle, joint, angle, pct, value``:
one row per sample of a time-normalised curve (``pct`` from 0 to 100 %,
``value`` in degrees).  ``subject``, ``session``, ``trial``, ``joint`` and
``angle`` are strings, ``cycle`` an integer, ``pct`` and ``value`` floats.

* A row with ``cycle >= 0`` belongs to cycle number ``cycle`` of one trial.
* A **session curve** has ``trial == ""`` and ``cycle == -1``
  (:data:`SESSION_TRIAL`, :data:`SESSION_CYCLE`): the mean over all kept cycles
  of that session's trials (:func:`session_curves` makes them from the cycle
  rows; ``mocapfda curves`` writes cycle rows, ``mocapfda filter`` writes
  filtered session curves).
* A variable is named ``<joint>.<angle>`` (e.g. ``knee_r.flexion``).

:func:`read_curves` and :func:`write_curves` read and write the table
(Parquet or CSV by extension, written atomically), and
:func:`curves_to_fdatagrid` turns one variable into a scikit-fda ``FDataGrid``
(one sample per session, or per cycle), which is how other code (the filter,
``crosscheck.compare``, Dask) consumes it.

Per-file work is the pure function :func:`process_recording` /
:func:`process_file` of (file, model, labels), so it can be mapped over files
in any order, by any executor.
"""

from __future__ import annotations

import os
import re
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from mocapfda.io import Recording, fill_gaps, read_recording, to_lab_axes
from mocapfda.model import LAB, MarkerModel, ModelError

__all__ = [
    "COLUMNS",
    "SESSION_CYCLE",
    "SESSION_TRIAL",
    "TrialResult",
    "curves_to_fdatagrid",
    "mean_of_cycles",
    "cycle_events",
    "model_points",
    "prepare_recording",
    "process_file",
    "process_job",
    "process_recording",
    "read_curves",
    "recording_angles",
    "session_curves",
    "static_calibration",
    "variables_of",
    "write_curves",
]

COLUMNS: tuple[str, ...] = ("subject", "session", "trial", "cycle", "joint", "angle", "pct", "value")
SESSION_TRIAL = ""
SESSION_CYCLE = -1

_AXIS = {"x": 0, "y": 1, "z": 2}


# ---------------------------------------------------------------- recording -> points -> angles


def prepare_recording(recording: Recording, model: MarkerModel) -> tuple[Recording, dict[str, Any]]:
    """Check the recording against the model, turn it to lab axes, fill short gaps.

    The model's markers are checked first (before any computing): a missing
    one is a :class:`~mocapfda.model.ModelError` naming the model key and the
    closest labels in the file.  Then the ``[lab]`` turn (if the model has
    one and the recording is not already in lab axes) and gap filling
    (``[gaps] max_gap_s``, default 0.1 s) of the markers the model uses.

    Returns
    -------
    Recording, dict
        The prepared recording (only the model's markers) and a report:
        ``missing`` (per marker, before filling) and ``gaps_left`` (per marker,
        (first frame, length) of gaps too long to fill).
    """
    model.check_markers(recording.marker_names, source=recording.source or "the recording")
    used = {m: recording.markers[m] for m in model.markers}
    rec = recording.with_markers(used)
    if model.up is not None and rec.axes != "lab":
        rec = to_lab_axes(rec, up=model.up, forward=model.forward or "x", min_travel_m=model.min_travel_m)
    report: dict[str, Any] = {"missing": {k: v for k, v in rec.missing.items() if v}}
    if model.max_gap_s > 0 and report["missing"]:
        rec, gaps = fill_gaps(rec, model.max_gap_s)
        report["gaps_left"] = {k: [list(g) for g in v.left] for k, v in gaps.items() if v.left}
    return rec, report


def model_points(recording: Recording, model: MarkerModel) -> dict[str, NDArray[np.float64]]:
    """Markers and the model's virtual points, (n_frames, 3) each, in the recording's axes."""
    points = dict(recording.markers)
    for name, vp in model.virtual.items():
        members = [points[m] for m in vp.markers]
        p = members[0] if len(members) == 1 else np.mean(members, axis=0)
        if any(vp.offset):
            p = p + np.asarray(vp.offset)
        points[name] = p
    return points


def _technical_frames(points: Mapping[str, NDArray[np.float64]], model: MarkerModel) -> dict[str, NDArray[np.float64]]:
    from mocapfda.frames import segment_frames

    out = {}
    for name, seg in model.segments.items():
        f = segment_frames(
            points[seg.z_start],
            points[seg.z_end],
            points[seg.plane],
            origin=seg.origin,
            plane_axis=seg.plane_axis,  # type: ignore[arg-type]
        )
        out[name] = np.asarray(f.rotation)
    return out


def static_calibration(static: Recording, model: MarkerModel) -> dict[str, NDArray[np.float64]]:
    """Technical-to-anatomical rotations from a static standing trial.

    For each segment with ``calibration = "static"``: the anatomical frame is
    the lab frame while the subject stands in the neutral posture, so the
    constant rotation is ``C = R_technical^T``, with ``R_technical`` the mean
    of the static trial's technical frames projected back onto the rotations
    (SVD).  Frames then follow as ``R_anatomical = R_technical @ C``.

    Parameters
    ----------
    static : Recording
        The static trial (same markers as the model's).
    model : MarkerModel

    Returns
    -------
    dict of str to ndarray, shape (3, 3)
    """
    rec, _ = prepare_recording(static, model)
    frames = _technical_frames(model_points(rec, model), model)
    out = {}
    for name, seg in model.segments.items():
        if seg.calibration != "static":
            continue
        r = frames[name]
        ok = np.isfinite(r).all(axis=(1, 2))
        if not ok.any():
            raise ValueError(
                f"{static.source or 'static trial'}: segment {name!r} has no complete frame to calibrate from"
            )
        mean = r[ok].mean(axis=0)
        u, _, vt = np.linalg.svd(mean)
        rot = u @ vt
        if np.linalg.det(rot) < 0:  # cannot happen for rotations that agree; guards a degenerate mean
            raise ValueError(f"{static.source or 'static trial'}: segment {name!r}: the static frames disagree")
        out[name] = rot.T
    return out


def segment_rotations(
    recording: Recording, model: MarkerModel, calibration: Mapping[str, NDArray[np.float64]] | None = None
) -> dict[str, NDArray[np.float64]]:
    """Anatomical (or technical) segment frames (n_frames, 3, 3) of a prepared recording."""
    frames = _technical_frames(model_points(recording, model), model)
    for name, seg in model.segments.items():
        if seg.calibration == "static":
            if calibration is None or name not in calibration:
                raise ValueError(
                    f"{model.source}: segment {name!r} asks for a static calibration; pass the subject's static "
                    "trial (mocapfda curves: a 'static' column in the manifest)"
                )
            frames[name] = frames[name] @ np.asarray(calibration[name], dtype=np.float64)
    return frames


def recording_angles(
    recording: Recording,
    model: MarkerModel,
    *,
    calibration: Mapping[str, NDArray[np.float64]] | None = None,
    prepared: bool = False,
) -> pd.DataFrame:
    """Per-frame joint angles of a recording: a ``time`` column (s) and ``<joint>.<angle>`` columns (deg).

    NaN where a marker is missing.  ``prepared=True`` skips
    :func:`prepare_recording` (already done).
    """
    rec = recording if prepared else prepare_recording(recording, model)[0]
    values = _angles_array(rec, model, calibration)
    df = pd.DataFrame(values, columns=list(model.variables))
    df.insert(0, "time", rec.time)
    return df


def _angles_array(
    rec: Recording, model: MarkerModel, calibration: Mapping[str, NDArray[np.float64]] | None
) -> NDArray[np.float64]:
    from mocapfda.angles import GimbalLockWarning, joint_angles

    rot = segment_rotations(rec, model, calibration)
    eye = np.eye(3)
    out = np.empty((rec.n_frames, len(model.variables)))
    for k, joint in enumerate(model.joints.values()):
        parent = eye if joint.parent == LAB else rot[joint.parent]
        child = eye if joint.child == LAB else rot[joint.child]
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", GimbalLockWarning)
            ang = joint_angles(parent, child, joint.sequence, unwrap=joint.unwrap)
        for w in caught:
            # joint_angles does not know which of the model's joints it decomposed: say it here,
            # so a five-joint model's warning points at the one joint to change
            message = f"{rec.source}: joint {joint.name!r} ({joint.parent} -> {joint.child}): {w.message}"
            warnings.warn(message, w.category, stacklevel=2)
        out[:, 3 * k : 3 * k + 3] = ang * np.asarray(joint.signs)
    return out


# ---------------------------------------------------------------- cycles


def cycle_events(recording: Recording, model: MarkerModel) -> NDArray[np.float64]:
    """Cycle boundaries (fractional frame indices) of a prepared recording, by the model's ``[cycles]``.

    * ``events``: the file's events with ``label`` (default ``"Foot Strike"``)
      and the ``side`` as context (``Right``/``Left``).
    * ``heel_contacts``: :func:`mocapfda.gait_events.heel_contacts` of the
      ``heel`` and ``pelvis`` points (``direction``: a lab axis, default from
      the pelvis' travel).
    * ``extremum``: :func:`mocapfda.cycles.find_cycle_events` of the
      ``marker``'s ``axis`` coordinate, at its ``kind`` (max or min).
    """
    spec = model.cycles
    if spec is None:
        raise ModelError(f"{model.source}: the model has no [cycles] table; say how to cut cycles")
    if spec.method == "events":
        ev = recording.event_frames(spec.label, spec.side)
        if ev.size == 0:
            labels = sorted({(e.label, e.context) for e in recording.events})
            raise ValueError(
                f"{recording.source}: no {spec.label!r} events for side {spec.side!r} in the file"
                + (f" (it has {labels[:6]})" if labels else " (it has no events)")
                + "; use cycles.method = 'heel_contacts' or 'extremum'"
            )
        return ev[(ev >= 0) & (ev <= recording.n_frames - 1)]
    points = model_points(recording, model)
    if spec.method == "heel_contacts":
        from mocapfda.gait_events import heel_contacts

        heel, pelvis = points[spec.heel], points[spec.pelvis]  # type: ignore[index]
        _need_finite(recording, {spec.heel: heel, spec.pelvis: pelvis})  # type: ignore[dict-item]
        direction = None
        if spec.direction is not None:
            from mocapfda.io._recording import parse_axis

            direction = parse_axis(spec.direction, "cycles.direction")
        return np.asarray(heel_contacts(heel, pelvis, recording.rate, direction=direction), dtype=np.float64)
    from mocapfda.cycles import find_cycle_events

    marker = str(spec.marker)  # validated: extremum needs cycles.marker
    signal = points[marker][:, _AXIS[spec.axis]]
    _need_finite(recording, {marker: points[marker]})
    return np.asarray(find_cycle_events(signal, recording.rate, kind=spec.kind), dtype=np.float64)  # type: ignore[arg-type]


def _need_finite(rec: Recording, tracks: Mapping[str, NDArray[np.float64]]) -> None:
    for name, xyz in tracks.items():
        bad = np.flatnonzero(np.isnan(xyz[:, 0]))
        if bad.size:
            raise ValueError(
                f"{rec.source}: {name} is missing in {bad.size} frames (first {bad[0]}) after gap filling, "
                "so cycles cannot be found from it; raise [gaps] max_gap_s or use cycles.method = 'events'"
            )


@dataclass(frozen=True)
class TrialResult:
    """The cycles of one trial and what happened to them.

    Attributes
    ----------
    cycles : ndarray, shape (n_cycles, n_points, n_variables)
        Time-normalised cycles, degrees; a cycle dropped for a joint is NaN
        in that joint's variables.
    variables : tuple of str
    events : ndarray
        Cycle boundaries in frames.
    kept : ndarray of bool, shape (n_cycles, n_joints)
    report : dict
        ``cycles_found``, per joint ``cycles_kept``, ``dropped`` (cycle,
        joint, reason), ``missing``, ``gaps_left``; JSON-ready.
    """

    cycles: NDArray[np.float64]
    variables: tuple[str, ...]
    events: NDArray[np.float64]
    kept: NDArray[np.bool_]
    report: dict[str, Any] = field(default_factory=dict)

    def table(self, subject: str, session: str, trial: str) -> pd.DataFrame:
        """The kept cycles as rows of the curves table."""
        n_points = self.cycles.shape[1]
        pct = np.linspace(0.0, 100.0, n_points)
        joints = [v.split(".", 1) for v in self.variables]
        var_kept = np.repeat(self.kept, 3, axis=1)  # (n_cycles, n_vars): three angles per joint
        c_idx, v_idx = np.nonzero(var_kept)
        values = self.cycles[c_idx, :, v_idx]  # (n_rows_curves, n_points)
        n = c_idx.size
        return pd.DataFrame(
            {
                "subject": np.full(n * n_points, str(subject), dtype=object),
                "session": np.full(n * n_points, str(session), dtype=object),
                "trial": np.full(n * n_points, str(trial), dtype=object),
                "cycle": np.repeat(c_idx, n_points).astype(np.int64),
                "joint": np.repeat(np.array([j[0] for j in joints], dtype=object)[v_idx], n_points),
                "angle": np.repeat(np.array([j[1] for j in joints], dtype=object)[v_idx], n_points),
                "pct": np.tile(pct, n),
                "value": values.reshape(-1),
            },
            columns=list(COLUMNS),
        )


def _spans_with_nan(angles: NDArray[np.float64], events: NDArray[np.float64]) -> NDArray[np.bool_]:
    """(n_cycles, n_variables): whether any frame a cycle's interpolation uses is NaN."""
    nan = np.isnan(angles)
    csum = np.vstack([np.zeros((1, nan.shape[1])), np.cumsum(nan, axis=0)])
    lo = np.floor(events[:-1]).astype(np.intp)
    hi = np.minimum(np.ceil(events[1:]).astype(np.intp), angles.shape[0] - 1)
    return (csum[hi + 1] - csum[lo]) > 0


def process_recording(
    recording: Recording,
    model: MarkerModel,
    *,
    calibration: Mapping[str, NDArray[np.float64]] | None = None,
) -> TrialResult:
    """One trial: prepared markers -> angles -> cycle events -> time-normalised cycles.

    A cycle that touches a NaN frame of a joint's angles (a marker gap left
    after filling) is dropped for that joint and counted, never averaged.
    """
    from mocapfda.cycles import time_normalise

    if model.cycles is None:
        raise ModelError(f"{model.source}: the model has no [cycles] table; say how to cut cycles")
    rec, report = prepare_recording(recording, model)
    angles = _angles_array(rec, model, calibration)
    events = cycle_events(rec, model)
    n_points = model.cycles.n_points
    n_vars = len(model.variables)
    joints = list(model.joints)
    report["cycles_found"] = max(int(events.size) - 1, 0)
    if events.size < 2:
        report["cycles_kept"] = dict.fromkeys(joints, 0)
        report["dropped"] = []
        return TrialResult(
            np.empty((0, n_points, n_vars)), model.variables, events, np.zeros((0, len(joints)), bool), report
        )
    cycles = time_normalise(angles, events, n_points)
    touches = np.asarray(_spans_with_nan(angles, events).reshape(-1, len(joints), 3).any(axis=2), dtype=bool)
    kept = ~touches
    cycles[np.repeat(touches, 3, axis=1)[:, None, :].repeat(n_points, axis=1)] = np.nan
    report["cycles_kept"] = {j: int(kept[:, k].sum()) for k, j in enumerate(joints)}
    report["dropped"] = [
        {"cycle": int(c), "joint": joints[k], "reason": "touches missing marker data (NaN) after gap filling"}
        for c, k in zip(*np.nonzero(touches))
    ]
    return TrialResult(cycles, model.variables, events, kept, report)


def process_file(
    path: str | os.PathLike[str],
    model: MarkerModel,
    *,
    subject: str,
    session: str,
    trial: str,
    calibration: Mapping[str, NDArray[np.float64]] | None = None,
    reader_options: Mapping[str, Any] | None = None,
    reader: Callable[..., Recording] | None = None,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One file to rows of the curves table and its report: a pure function of its arguments.

    ``reader`` (default :func:`mocapfda.io.read_recording`) may be a
    :class:`mocapfda.io.IsolatedReader`, which reads in a child process so a
    reader crash on a corrupted file costs that file only.

    Raises ValueError (a bad file, a model that does not fit it) with a
    message naming the file.
    """
    rec = (reader or read_recording)(path, **dict(reader_options or {}))
    result = process_recording(rec, model, calibration=calibration)
    report = {"file": str(path), "subject": subject, "session": session, "trial": trial, **result.report}
    return result.table(subject, session, trial), report


def process_job(
    job: Mapping[str, str],
    model: MarkerModel,
    *,
    calibrations: dict[str, Mapping[str, NDArray[np.float64]]],
    reader_options: Mapping[str, Any] | None = None,
    reader: Callable[..., Recording] | None = None,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One manifest row (file, subject, session, trial[, static]) through :func:`process_file`.

    A row's ``static`` trial is read and turned into its calibration once, then
    kept in ``calibrations`` (keyed by path) for the rows that share it. The
    one place that does this for the in-process ``mocapfda curves`` and for
    its Dask tasks.
    """
    read = reader or read_recording
    opts = dict(reader_options or {})
    cal = None
    static = job.get("static")
    if static:
        if static not in calibrations:
            calibrations[static] = static_calibration(read(static, **opts), model)
        cal = calibrations[static]
    return process_file(
        job["file"],
        model,
        subject=job["subject"],
        session=job["session"],
        trial=job["trial"],
        calibration=cal,
        reader_options=opts,
        reader=read,
    )


# ---------------------------------------------------------------- session curves


def _check_table(table: pd.DataFrame, name: str = "table") -> None:
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"{name} must be a pandas DataFrame with columns {', '.join(COLUMNS)}")
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(f"{name} lacks column(s) {missing}; a curves table has {', '.join(COLUMNS)}")
    pct = pd.to_numeric(table["pct"], errors="coerce")
    if len(table) and pct.nunique() > 2 and 0.0 <= pct.min() and pct.max() <= 1.0:
        raise ValueError(
            f"{name}: pct runs from {pct.min():g} to {pct.max():g}, a fraction of the cycle; pct is in % (0-100): "
            "multiply it by 100"
        )
    key = ["subject", "session", "trial", "cycle", "joint", "angle", "pct"]
    dup = table.duplicated(key)
    if dup.any():  # a copied cycle would count twice in every session mean and filter
        r = table.loc[dup, key].iloc[0]
        raise ValueError(
            f"{name}: {int(dup.sum())} row(s) repeat a subject/session/trial/cycle/joint/angle/pct (more than one value "
            "for one point of a cycle), e.g. "
            f"{r['subject']}/{r['session']}/{r['trial']} cycle {r['cycle']} {r['joint']}.{r['angle']} at {r['pct']:g} %; "
            "drop the copies (table.drop_duplicates(...))"
        )


def variables_of(table: pd.DataFrame) -> list[str]:
    """The ``<joint>.<angle>`` variables of a curves table, in first-seen order."""
    _check_table(table)
    pairs = table[["joint", "angle"]].drop_duplicates()
    return [f"{j}.{a}" for j, a in zip(pairs["joint"], pairs["angle"])]


def session_curves(table: pd.DataFrame, normalisation: str = "linear") -> pd.DataFrame:
    """Session curves: the mean over each session's cycles (all its trials), per variable.

    Parameters
    ----------
    table : DataFrame
        Cycle rows of a curves table (session-curve rows are passed through).
    normalisation : {"linear", "dtw"}
        ``"dtw"``: before averaging, each session's cycles are warped onto the
        session's own linear mean by :func:`mocapfda.cycles.dtw_normalise`
        (one warp per cycle for all variables, each scaled to unit SD, band 10
        % of the cycle); only cycles kept for every variable take part.

    Returns
    -------
    DataFrame
        Rows with ``trial == ""`` and ``cycle == -1``, the columns of
        :data:`COLUMNS`, sessions in first-seen order.
    """
    _check_table(table)
    if normalisation not in ("linear", "dtw"):
        raise ValueError(f"normalisation must be 'linear' or 'dtw', got {normalisation!r}")
    is_session = table["cycle"] == SESSION_CYCLE
    done, cyc = table[is_session], table[~is_session]
    if cyc.empty:
        return done.reset_index(drop=True)
    if normalisation == "linear":
        means = cyc.groupby(["subject", "session", "joint", "angle", "pct"], sort=False)["value"].mean().reset_index()
    else:
        means = _dtw_session_means(cyc)
    means.insert(2, "trial", SESSION_TRIAL)
    means.insert(3, "cycle", SESSION_CYCLE)
    out = pd.concat([done, means[list(COLUMNS)]], ignore_index=True) if not done.empty else means[list(COLUMNS)]
    return out.reset_index(drop=True)


def mean_of_cycles(pooled: NDArray[np.float64], normalisation: str = "linear") -> NDArray[np.float64]:
    """The session curve from its pooled cycles (n_cycles, n_points, n_vars): their mean, optionally after DTW.

    ``"dtw"``: the template is the session's own linear mean, so DTW only
    removes the timing differences between its cycles (not between
    sessions).  One warp serves all variables; each is scaled to unit SD so a
    large-range variable (the knee) does not decide the warp alone (the warped
    values are means of matched samples, so scaling back is exact).  The band
    (10 % of the cycle) keeps warps physiological.
    """
    if normalisation not in ("linear", "dtw"):
        raise ValueError(f"normalisation must be 'linear' or 'dtw', got {normalisation!r}")
    if normalisation == "dtw" and pooled.shape[0] > 1:
        from mocapfda.cycles import dtw_normalise

        n_points = pooled.shape[1]
        scale = pooled.std(axis=(0, 1))
        scale[scale == 0] = 1.0
        res = dtw_normalise(
            pooled / scale, pooled.mean(axis=0) / scale, n_points=n_points, window=max(1, n_points // 10)
        )
        pooled = np.asarray(res.warped) * scale
    return pooled.mean(axis=0)


def _dtw_session_means(cyc: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for (subject, session), g in cyc.groupby(["subject", "session"], sort=False):
        wide = g.pivot_table(index=["trial", "cycle", "pct"], columns=["joint", "angle"], values="value", sort=False)
        wide = wide.dropna()
        n_points = wide.index.get_level_values("pct").nunique()
        mean = mean_of_cycles(wide.to_numpy().reshape(-1, n_points, wide.shape[1]), "dtw")
        pct = np.sort(wide.index.get_level_values("pct").unique().to_numpy())
        for k, (joint, angle) in enumerate(wide.columns):
            rows.append(
                pd.DataFrame(
                    {
                        "subject": subject,
                        "session": session,
                        "joint": joint,
                        "angle": angle,
                        "pct": pct,
                        "value": mean[:, k],
                    }
                )
            )
    return pd.concat(rows, ignore_index=True)


def curves_to_fdatagrid(table: pd.DataFrame, variable: str, *, level: str = "session") -> Any:
    """One variable of a curves table as a scikit-fda ``FDataGrid`` over pct (0-100).

    Parameters
    ----------
    table : DataFrame
        A curves table (:data:`COLUMNS`).
    variable : str
        ``"<joint>.<angle>"``, e.g. ``"knee_r.flexion"``.
    level : {"session", "cycle"}
        ``"session"``: one sample per session curve (made with
        :func:`session_curves` from the cycle rows if the table has none);
        ``"cycle"``: one sample per cycle row set.

    Returns
    -------
    skfda.FDataGrid
        ``sample_names`` are ``"subject/session"`` (or
        ``"subject/session/trial/cycle"``), in the order the table first has them.
    """
    from skfda import FDataGrid

    _check_table(table)
    joint, _, angle = variable.partition(".")
    sel = table[(table["joint"] == joint) & (table["angle"] == angle)]
    if sel.empty:
        raise ValueError(f"variable {variable!r} is not in the table; it has {', '.join(variables_of(table)[:20])}")
    if level == "session":
        sel = sel[sel["cycle"] == SESSION_CYCLE]
        if sel.empty:
            sel = session_curves(table[(table["joint"] == joint) & (table["angle"] == angle)])
        keys = ["subject", "session"]
    elif level == "cycle":
        sel = sel[sel["cycle"] != SESSION_CYCLE]
        keys = ["subject", "session", "trial", "cycle"]
    else:
        raise ValueError(f"level must be 'session' or 'cycle', got {level!r}")
    if sel.duplicated(keys + ["pct"]).any():
        raise ValueError(
            f"the table has more than one value of {variable!r} for the same {', '.join(keys)} and pct; "
            "pass a table with one row per curve and point (as mocapfda curves writes it)"
        )
    # unstack keeps NaN samples (a missing point stays missing) and makes only the curves
    # that exist; pivot_table(dropna=False) would add the cross product of the key levels.
    wide = sel.set_index(keys + ["pct"])["value"].unstack("pct")
    first_seen = sel[keys].drop_duplicates()
    index = pd.MultiIndex.from_frame(first_seen) if len(keys) > 1 else pd.Index(first_seen[keys[0]])
    wide = wide.reindex(index=index, columns=np.sort(wide.columns.to_numpy()))
    names = ["/".join(str(v) for v in (k if isinstance(k, tuple) else (k,))) for k in wide.index]
    return FDataGrid(
        wide.to_numpy(dtype=np.float64),
        grid_points=wide.columns.to_numpy(dtype=np.float64),
        domain_range=(0.0, 100.0),
        sample_names=names,
        coordinate_names=(variable,),
    )


# ---------------------------------------------------------------- files


def write_curves(table: pd.DataFrame, path: str | os.PathLike[str]) -> Path:
    """Write a curves table to ``.parquet`` (pyarrow) or ``.csv``, atomically (temporary name, then rename)."""
    _check_table(table)
    p = Path(path)
    tmp = p.with_name(f".{p.name}.part{os.getpid()}")
    try:
        if p.suffix == ".parquet":
            table[list(COLUMNS)].to_parquet(tmp, engine="pyarrow", index=False)
        elif p.suffix == ".csv":
            table[list(COLUMNS)].to_csv(tmp, index=False)
        else:
            raise ValueError(f"{p}: curves are written as .parquet or .csv")
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    from mocapfda.cli import replace_when_done  # a command's outputs are renamed into place together

    return replace_when_done(tmp, p)


def read_curves(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read a curves table written by ``mocapfda curves``/``filter`` (``.parquet`` or ``.csv``).

    Raises
    ------
    ValueError
        If the file is missing, unreadable, or lacks the columns of :data:`COLUMNS`.
    """
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{p}: no such curves file")
    if p.suffix not in (".parquet", ".csv"):
        raise ValueError(f"{p}: curves tables are .parquet or .csv files")
    try:
        if p.suffix == ".parquet":
            df = pd.read_parquet(p, engine="pyarrow")
        else:
            df = pd.read_csv(
                p,
                dtype={"subject": str, "session": str, "trial": str, "joint": str, "angle": str},
                keep_default_na=False,
                na_values={"value": ["", "nan", "NaN"], "pct": [""], "cycle": [""]},
            )
    except Exception as exc:  # noqa: BLE001 - pyarrow/pandas raise many types on a damaged file
        raise ValueError(f"{p}: cannot read the curves table ({type(exc).__name__}: {exc})") from None
    _check_table(df, str(p))
    try:
        df["cycle"] = df["cycle"].astype(np.int64)
        df["pct"] = df["pct"].astype(np.float64)
        df["value"] = df["value"].astype(np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{p}: cycle, pct and value must be numbers ({exc})") from None
    for c in ("subject", "session", "trial", "joint", "angle"):
        df[c] = df[c].astype(str).where(df[c].notna(), "")
    return df[list(COLUMNS)]


# ---------------------------------------------------------------- file labels


def labels_from_path(path: str | os.PathLike[str], patterns: Mapping[str, str]) -> dict[str, str]:
    """subject/session/trial from regexes on the path: each pattern's first group (or whole match).

    Examples
    --------
    >>> labels_from_path("data/S03/day2/walk_04.c3d",
    ...                  {"subject": r"(S\\d+)", "session": r"(day\\d+)", "trial": r"walk_(\\d+)"})
    {'subject': 'S03', 'session': 'day2', 'trial': '04'}
    """
    s = Path(path).as_posix()
    out = {}
    for key in ("subject", "session", "trial"):
        pat = patterns.get(key)
        if pat is None:
            out[key] = Path(path).stem if key == "trial" else ""
            continue
        m = re.search(pat, s)
        if m is None:
            raise ValueError(f"{path}: the {key} pattern {pat!r} does not match the path")
        out[key] = m.group(1) if m.groups() else m.group(0)
    return out


def sessions_of(reports: Iterable[Mapping[str, Any]]) -> Sequence[tuple[str, str]]:
    """(subject, session) pairs in first-seen order."""
    seen: dict[tuple[str, str], None] = {}
    for r in reports:
        seen.setdefault((str(r["subject"]), str(r["session"])), None)
    return list(seen)
