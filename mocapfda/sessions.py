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
    "subject_measurements",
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
        forward = model.forward or "x"
        if forward == "facing":
            forward = _facing_axis(rec, model)
        elif forward == "auto":
            forward = _auto_forward(rec, model)
        rec = to_lab_axes(rec, up=model.up, forward=forward, min_travel_m=model.min_travel_m)
    report: dict[str, Any] = {"missing": {k: v for k, v in rec.missing.items() if v}}
    if model.max_gap_s > 0 and report["missing"]:
        rec, gaps = fill_gaps(rec, model.max_gap_s)
        report["gaps_left"] = {k: [list(g) for g in v.left] for k, v in gaps.items() if v.left}
    return rec, report


def _auto_forward(rec: Recording, model: MarkerModel) -> str:
    """``[lab] forward = "auto"``: the signed horizontal file axis of progression, treadmills included.

    The markers' net travel alone (:func:`~mocapfda.io.to_lab_axes`'s
    ``"auto"``) reads a treadmill subject's drift, backwards as often as not
    (issue 28).  Here the direction is :func:`mocapfda.gait_events.walking_direction`'s,
    with the mean of the model's markers as the body and every marker as a
    "foot": overground the body's travel (checked against the limbs' swing),
    on a treadmill the way the limbs swing *fast* relative to the body (the
    swing phase is forward whichever way the belt runs).  It refuses, naming
    ``lab.forward``, when neither cue is clear (a static trial, a robot arm).
    """
    from mocapfda.gait_events import _infer_direction
    from mocapfda.io._recording import parse_axis

    up = parse_axis(str(model.up), "lab.up")
    # a provisional turn with Z up (any horizontal axis forward): walking_direction wants Z up
    side = np.eye(3)[int(np.argmin(np.abs(up)))]
    ahead = side - (side @ up) * up
    ahead /= np.linalg.norm(ahead)
    turn = np.vstack([ahead, np.cross(up, ahead), up])  # rows: provisional lab axes in file coordinates
    tracks = [rec.markers[m] @ turn.T for m in model.markers if m in rec.markers]
    stack = np.stack(tracks)
    seen = np.isfinite(stack).all(axis=(0, 2))
    where = f"{rec.source or 'recording'}: lab.forward = 'auto' ({model.source or 'model'})"
    if seen.sum() < 3:
        raise ModelError(
            f"{where}: fewer than 3 frames have every model marker, so the direction of progression cannot be "
            'told; set lab.forward to the file\'s axis of progression (e.g. forward = "x")'
        )
    stack = stack[:, seen]
    # the lower half of the markers by height (feet, ankles, shanks) are the "feet", the upper half
    # (pelvis, thighs) the body.  Every marker as a foot about the mean of all would not do: the pelvis
    # markers then swing back fast relative to a mean the feet pull forward, and their skewness
    # cancels the feet's
    height = np.median(stack[..., 2], axis=1)
    limbs = height < 0.5 * (height.min() + height.max())
    if limbs.all() or not limbs.any() or np.ptp(height) < 0.3:
        # feet only (no marker 0.3 m above the others): their mean stands in for the body, as for
        # the gaitmap walk of docs/gait_events.md
        limbs = np.ones(len(stack), dtype=bool)
        body = stack.mean(axis=0)
    else:
        body = stack[~limbs].mean(axis=0)
    try:
        found = _infer_direction(body, list(stack[limbs]))
    except ValueError as exc:
        reason = str(exc).split("; pass direction")[0]  # walking_direction's own advice names its argument
        raise ModelError(
            f'{where}: {reason}; set lab.forward to the file\'s axis of progression (e.g. forward = "x"); '
            "a walk out and back has no one forward axis: cut it into its straight passes "
            "(mocapfda.gait_events.straight_passes) first"
        ) from None
    if found.source == "pelvis travel":
        dist = float(np.linalg.norm(body[-1, :2] - body[0, :2]))
        if dist < model.min_travel_m:
            raise ModelError(
                f"{where}: the markers travel only {dist:.3f} m (lab.min_travel_m = {model.min_travel_m:g}) and the "
                "limbs do not swing as in walking; set lab.forward to the file's axis of progression"
            )
    direction = turn.T @ found.unit  # back in file coordinates
    k = int(np.argmax(np.abs(direction)))
    if abs(direction[k]) < np.cos(np.deg2rad(30.0)):
        raise ModelError(
            f"{where}: the walking direction found is {np.degrees(np.arccos(abs(direction[k]))):.0f} deg from the "
            "nearest file axis (a diagonal walkway?); set lab.forward to the file's axis of progression"
        )
    return ("-" if direction[k] < 0 else "") + "xyz"[k]


def _facing_axis(rec: Recording, model: MarkerModel) -> str:
    """``[lab] forward = "facing"``: the signed horizontal file axis closest to (left - right) x up."""
    from mocapfda.io._recording import parse_axis

    left, right = model.facing  # type: ignore[misc]  # validated: facing goes with forward = "facing"
    up = parse_axis(str(model.up), "lab.up")
    across = np.cross(rec.markers[left] - rec.markers[right], up)
    seen = np.isfinite(across).all(axis=1)
    ahead = np.median(across[seen], axis=0) if seen.any() else np.zeros(3)
    if np.linalg.norm(ahead) == 0:
        raise ValueError(
            f"{rec.source}: lab.facing: {left} and {right} are never both seen, so the facing direction is "
            "unknown; set lab.forward to the file's axis of progression"
        )
    k = int(np.argmax(np.abs(ahead)))
    return ("-" if ahead[k] < 0 else "") + "xyz"[k]


def subject_measurements(
    recording: Recording, model: MarkerModel, overrides: Mapping[str, float] | None = None
) -> dict[str, float]:
    """The subject's measurements (mm) for the model's joint centres, by precedence.

    ``overrides`` (the command line's ``--subject``) over the file's PROCESSING
    group (Vicon's ``LLegLength``, ``RKneeWidth``, ...: see
    :data:`mocapfda.model.MEASUREMENTS`) over the model's ``[subject]`` table.

    Examples
    --------
    >>> from mocapfda.model import load_model
    >>> from mocapfda.io import Recording
    >>> rec = Recording({"A": np.zeros((2, 3))}, rate=100.0, meta={"processing": {"RLegLength": 900.0}})
    >>> subject_measurements(rec, load_model("plug_in_gait_lower"), {"left_leg_length_mm": 880})["right_leg_length_mm"]
    900.0
    """
    from mocapfda.model import MEASUREMENTS

    out = dict(model.subject)
    processing = recording.meta.get("processing") if isinstance(recording.meta, Mapping) else None
    if isinstance(processing, Mapping):
        for key, name in MEASUREMENTS.items():
            value = processing.get(name)
            if isinstance(value, (int, float)) and np.isfinite(value) and value > 0:
                out[key] = float(value)
    for key, value in (overrides or {}).items():
        if key not in MEASUREMENTS:
            raise ValueError(f"unknown subject measurement {key!r}; known: {', '.join(MEASUREMENTS)}")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (np.isfinite(value) and value > 0):
            raise ValueError(f"subject measurement {key} must be a positive number of millimetres, got {value!r}")
        out[key] = float(value)
    return out


def _measure(values: Mapping[str, float], key: str, centre: str, model: MarkerModel, rec: Recording) -> float:
    from mocapfda.model import MEASUREMENTS

    if key not in values:
        raise ValueError(
            f"{rec.source or 'recording'}: centre {centre!r} of {model.source} needs the subject's {key} "
            f"(millimetres): the file has no PROCESSING:{MEASUREMENTS[key]}; give it in the model's [subject] "
            f"table or on the command line (--subject {key}=...)"
        )
    return values[key] * 1e-3


def model_points(
    recording: Recording, model: MarkerModel, measurements: Mapping[str, float] | None = None
) -> dict[str, NDArray[np.float64]]:
    """Markers, the model's virtual points and joint centres, (n_frames, 3) each, in the recording's axes.

    ``measurements``: measurement overrides (mm), see :func:`subject_measurements`.
    """
    # the submodule itself: `from mocapfda import joint_centres` first asks mocapfda.__getattr__, whose
    # "did you mean mocapfda.rfda" hint imports scikit-fda, sklearn and matplotlib (~2 s per new process)
    import mocapfda.joint_centres as jc

    points = dict(recording.markers)
    for name, vp in model.virtual.items():
        members = [points[m] for m in vp.markers]
        p = members[0] if len(members) == 1 else np.mean(members, axis=0)
        if any(vp.offset):
            p = p + np.asarray(vp.offset)
        points[name] = p
    if not model.centres:
        return points
    values = subject_measurements(recording, model, measurements)
    diameter = values.get("marker_diameter_mm", 14.0) * 1e-3  # Plug-in-Gait's default markers: 14 mm
    for name, c in model.centres.items():
        if any(p not in points for p in c.points.values()):
            continue  # a centre no segment uses (check_markers has vouched for every one in use)
        pts = {role: points[p] for role, p in c.points.items()}
        if c.function == "chord":
            width = _measure(values, str(c.width), name, model, recording)
            points[name] = jc.chord_centre(pts["proximal"], pts["lateral"], pts["wand"], 0.5 * (width + diameter))
            continue
        ia = values.get("inter_asis_mm")
        inter_asis = None if ia is None else ia * 1e-3
        if c.function == "bell_hip":
            points[name] = jc.bell_hip_centre(**pts, side=str(c.side), inter_asis=inter_asis)
            continue
        leg = _measure(values, f"{c.side}_leg_length_mm", name, model, recording)
        other = values.get(f"{'right' if c.side == 'left' else 'left'}_leg_length_mm")
        mean_leg = leg if other is None else 0.5 * (leg + other * 1e-3)
        points[name] = jc.davis_hip_centre(
            **pts,
            side=str(c.side),
            leg_length=leg,
            mean_leg_length=mean_leg,
            marker_diameter=diameter,
            inter_asis=inter_asis,
        )
    return points


def _line_offset(
    frames: NDArray[np.float64], start: NDArray[np.float64], end: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The constant rotation ``C = Ry(b) Rx(a)`` that turns a segment's Z onto the line ``start -> end``.

    The line is expressed in the segment's frame in every frame; its median
    direction gives ``a = -asin(v_y)`` and ``b = atan2(v_x, v_z)``, the two
    angles Plug-in-Gait's static foot offsets are (plantarflexion about Y,
    rotation about X); ``R @ C`` is then the corrected frame.
    """
    v = np.einsum("nji,nj->ni", frames, end - start)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = v / np.linalg.norm(v, axis=1, keepdims=True)
    ok = np.isfinite(v).all(axis=1)
    if not ok.any():
        raise ValueError("no frame has both the segment and the calibration line")
    m = np.median(v[ok], axis=0)
    m /= np.linalg.norm(m)
    a, b = -np.arcsin(np.clip(m[1], -1.0, 1.0)), np.arctan2(m[0], m[2])
    ry = np.array([[np.cos(b), 0.0, np.sin(b)], [0.0, 1.0, 0.0], [-np.sin(b), 0.0, np.cos(b)]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(a), -np.sin(a)], [0.0, np.sin(a), np.cos(a)]])
    return ry @ rx


_MIN_ANGLE_DEG = 5.0  # segment_frames' default min_angle_deg


def _sin_between(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sine of the angle between two directions per frame (0 where either is zero; NaN where missing)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        sin = np.linalg.norm(np.cross(a, b), axis=1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    return np.where((np.linalg.norm(a, axis=1) == 0) | (np.linalg.norm(b, axis=1) == 0), 0.0, sin)


def _collinear_frames(
    start: NDArray[np.float64], end: NDArray[np.float64], plane: NDArray[np.float64]
) -> NDArray[np.intp]:
    """Frames where ``plane`` lies within 5 deg of the line ``start -> end`` (segment_frames' test)."""
    d, v = end - start, plane - start
    bad = _sin_between(d, v) <= np.sin(np.deg2rad(_MIN_ANGLE_DEG))
    return np.flatnonzero(bad & np.isfinite(d).all(axis=1) & np.isfinite(v).all(axis=1))


def _degenerate(model: MarkerModel, name: str, bad: NDArray[np.intp], seen: int, source: str) -> ModelError:
    """The error for a segment whose frame cannot be made: the model key and its points first, then the frames."""
    seg = model.segments[name]
    if seg.primary is not None and seg.secondary is not None:
        p, q = seg.primary, seg.secondary
        second = f"{q.segment}'s {q.segment_axis} axis" if q.segment else f"{q.start} -> {q.end}"
        parts = f"primary {p.start} -> {p.end}, secondary {second}"
        what = "the primary and secondary directions are zero or within 5 deg of parallel"
    else:
        parts = f"z_start {seg.z_start}, z_end {seg.z_end}, plane {seg.plane}"
        what = "its three points are coincident or nearly collinear"
    leaves = ", ".join(dict.fromkeys(model._leaves_of_segment(name)))
    shown = ", ".join(str(int(k)) for k in bad[:5]) + (" ..." if bad.size > 5 else "")
    if bad.size >= seen:
        advice = (
            "in every frame, so the definition is at fault (two of its points are the same marker, or lie on "
            f"one line): give segments.{name} three points that span a plane"
        )
    else:
        advice = (
            f"in {bad.size} of {seen} frames ({shown}): check those markers' labels in the file (a swapped or "
            "mislabelled marker) or set those frames to NaN"
        )
    return ModelError(
        f"{model.source or 'model'}: segments.{name} ({parts}; markers {leaves}): on {source}, {what} {advice}"
    )


def _technical_frames(
    points: Mapping[str, NDArray[np.float64]],
    model: MarkerModel,
    calibration: Mapping[str, NDArray[np.float64]] | None = None,
    *,
    line_from_trial: bool = True,
    source: str = "the recording",
) -> dict[str, NDArray[np.float64]]:
    """Segment frames in model order; each calibrated as soon as it is made (a later segment may use its axes).

    ``calibration`` None: technical frames only (static calibration's input),
    except that segments whose secondary direction is another segment's axis
    use that segment's frame as made so far.
    """
    from mocapfda.frames import axes_frames, segment_frames

    out: dict[str, NDArray[np.float64]] = {}
    for name, seg in model.segments.items():
        if seg.primary is not None and seg.secondary is not None:
            p, q = seg.primary, seg.secondary
            first = points[p.end] - points[p.start]
            if q.segment:
                from mocapfda.io._recording import parse_axis

                second = out[q.segment] @ parse_axis(q.segment_axis, "segment_axis")
            else:
                second = points[q.end] - points[q.start]
            r = axes_frames(first, second, primary_axis=p.axis, secondary_axis=q.axis)
            seen = np.isfinite(first).all(axis=1) & np.isfinite(second).all(axis=1)
            # axes_frames makes a frame of any two directions not exactly parallel; within 5 deg of
            # parallel (segment_frames' own limit) the secondary axis is marker noise, so the frame, and
            # every angle of its joints, would turn at random: refuse, naming the model line
            flat = seen & (_sin_between(first, second) <= np.sin(np.deg2rad(_MIN_ANGLE_DEG)))
            if flat.any():
                raise _degenerate(model, name, np.flatnonzero(flat), int(seen.sum()), source)
        else:
            try:
                f = segment_frames(
                    points[seg.z_start],
                    points[seg.z_end],
                    points[seg.plane],
                    origin=seg.origin,
                    plane_axis=seg.plane_axis,  # type: ignore[arg-type]
                )
            except ValueError as exc:
                if "collinear" not in str(exc):
                    raise
                bad = _collinear_frames(points[seg.z_start], points[seg.z_end], points[seg.plane])
                seen = np.isfinite(points[seg.z_start] + points[seg.z_end] + points[seg.plane]).all(axis=1)
                raise _degenerate(model, name, bad, int(seen.sum()), source) from None
            r = np.asarray(f.rotation)
        if calibration is not None and name in calibration:
            r = r @ np.asarray(calibration[name], dtype=np.float64)
        elif seg.calibration == "line" and line_from_trial and seg.line is not None:
            # no static trial: the offset from this trial's own frames (the line's markers sit on the
            # segment, so the offset is the same in every frame of a rigid segment; the median resists
            # soft-tissue and marker noise)
            r = r @ _line_offset(r, points[seg.line[0]], points[seg.line[1]])
        out[name] = r
    return out


def static_calibration(
    static: Recording, model: MarkerModel, measurements: Mapping[str, float] | None = None
) -> dict[str, NDArray[np.float64]]:
    """Technical-to-anatomical rotations from a static standing trial.

    For each segment with ``calibration = "line"`` (Plug-in-Gait's static
    foot offsets): the constant rotation that turns the segment's Z axis onto
    the ``line`` (toe to heel marker), from the static trial's median; with
    ``flat = true`` the line's end is taken at its start's height first (a
    flat foot: the line is horizontal in the static trial).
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
    measurements : dict, optional
        Measurement overrides (mm) for the joint centres (:func:`subject_measurements`).

    Returns
    -------
    dict of str to ndarray, shape (3, 3)
    """
    rec, _ = prepare_recording(static, model)
    points = model_points(rec, model, measurements)
    frames = _technical_frames(points, model, line_from_trial=False, source=static.source or "the static trial")
    out = {}
    for name, seg in model.segments.items():
        if seg.calibration == "line" and seg.line is not None:
            start, end = points[seg.line[0]], points[seg.line[1]]
            if seg.flat:  # the subject stands with the sole flat: the line is horizontal (lab Z is up)
                end = np.column_stack([end[:, :2], start[:, 2]])
            try:
                out[name] = _line_offset(frames[name], start, end)
            except ValueError as exc:
                raise ValueError(f"{static.source or 'static trial'}: segment {name!r}: {exc}") from None
            continue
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
    recording: Recording,
    model: MarkerModel,
    calibration: Mapping[str, NDArray[np.float64]] | None = None,
    measurements: Mapping[str, float] | None = None,
) -> dict[str, NDArray[np.float64]]:
    """Anatomical (or technical) segment frames (n_frames, 3, 3) of a prepared recording.

    A ``calibration = "line"`` segment takes its offset from ``calibration``
    (a static trial) when given, else from the recording itself.
    """
    for name, seg in model.segments.items():
        if seg.calibration == "static" and (calibration is None or name not in calibration):
            raise ValueError(
                f"{model.source}: segment {name!r} asks for a static calibration; pass the subject's static "
                "trial (mocapfda curves: a 'static' column in the manifest)"
            )
    return _technical_frames(
        model_points(recording, model, measurements), model, calibration, source=recording.source or "the recording"
    )


def recording_angles(
    recording: Recording,
    model: MarkerModel,
    *,
    calibration: Mapping[str, NDArray[np.float64]] | None = None,
    prepared: bool = False,
    measurements: Mapping[str, float] | None = None,
) -> pd.DataFrame:
    """Per-frame joint angles of a recording: a ``time`` column (s) and ``<joint>.<angle>`` columns (deg).

    ``time`` is on the file's clock (the first frame at
    :attr:`~mocapfda.io.Recording.start_time`), the clock its events use.
    NaN where a marker is missing.  ``prepared=True`` skips
    :func:`prepare_recording` (already done).  ``measurements``: measurement
    overrides (mm) for the joint centres (:func:`subject_measurements`).
    """
    rec = recording if prepared else prepare_recording(recording, model)[0]
    values = _angles_array(rec, model, calibration, measurements)
    df = pd.DataFrame(values, columns=list(model.variables))
    df.insert(0, "time", rec.start_time + rec.time)
    return df


def _angles_array(
    rec: Recording,
    model: MarkerModel,
    calibration: Mapping[str, NDArray[np.float64]] | None,
    measurements: Mapping[str, float] | None = None,
) -> NDArray[np.float64]:
    from mocapfda.angles import GimbalLockWarning, joint_angles

    rot = segment_rotations(rec, model, calibration, measurements)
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
        out[:, 3 * k : 3 * k + 3] = ang * np.asarray(joint.signs) + np.asarray(joint.offsets)
    return out


# ---------------------------------------------------------------- cycles


def cycle_events(recording: Recording, model: MarkerModel, side: str | None = None) -> NDArray[np.float64]:
    """Cycle boundaries (fractional frame indices) of a prepared recording, by the model's ``[cycles]``.

    ``side`` (``"left"`` or ``"right"``) replaces ``cycles.side``: with
    ``side = "each"`` the model is asked once per side, and ``heel_contacts``
    then uses that side's heel.

    * ``events``: the file's events with ``label`` (default ``"Foot Strike"``)
      and the ``side`` as context (``Right``/``Left``).
    * ``heel_contacts``: :func:`mocapfda.gait_events.heel_contacts` of the
      ``heel`` and ``pelvis`` points (``direction``: a lab axis, default from
      the pelvis' travel); with ``detector = "highpass"``, the heel strikes of
      :func:`mocapfda.gait_events.gait_events` ``(method="highpass")`` instead.
    * ``extremum``: :func:`mocapfda.cycles.find_cycle_events` of the
      ``marker``'s ``axis`` coordinate, at its ``kind`` (max or min).
    """
    spec = model.cycles
    if spec is None:
        raise ModelError(f"{model.source}: the model has no [cycles] table; say how to cut cycles")
    if side is not None and side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    which = side or spec.side
    if which == "each":
        raise ValueError(f"{model.source}: cycles.side = 'each': ask for one side, cycle_events(..., side='left')")
    if spec.method == "events":
        ev = recording.event_frames(spec.label, which)
        if ev.size == 0:
            labels = sorted({(e.label, e.context) for e in recording.events})
            raise ValueError(
                f"{recording.source}: no {spec.label!r} events for side {which!r} in the file"
                + (f" (it has {labels[:6]})" if labels else " (it has no events)")
                + "; use cycles.method = 'heel_contacts' or 'extremum'"
            )
        return ev[(ev >= 0) & (ev <= recording.n_frames - 1)]
    points = model_points(recording, model)
    if spec.method == "heel_contacts":
        from mocapfda.gait_events import heel_contacts

        heel_name = spec.heel_of(which) if which else str(spec.heel)
        heel, pelvis = points[heel_name], points[spec.pelvis]  # type: ignore[index]
        _need_finite(recording, {heel_name: heel, spec.pelvis: pelvis})  # type: ignore[dict-item]
        direction = None
        if spec.direction is not None:
            from mocapfda.io._recording import parse_axis

            direction = parse_axis(spec.direction, "cycles.direction")
        if spec.detector == "highpass":
            from mocapfda.gait_events import gait_events

            found = gait_events(pelvis, recording.rate, right_heel=heel, direction=direction, method="highpass")
            return np.asarray(found.strikes["right"], dtype=np.float64)  # the one heel given, whichever side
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
        rows = np.repeat(v_idx, n_points)  # each row's variable
        same = np.zeros(n * n_points, dtype=np.intp)
        return pd.DataFrame(
            {
                "subject": _string_column([str(subject)], same),
                "session": _string_column([str(session)], same),
                "trial": _string_column([str(trial)], same),
                "cycle": np.repeat(c_idx, n_points).astype(np.int64),
                "joint": _string_column([j[0] for j in joints], rows),
                "angle": _string_column([j[1] for j in joints], rows),
                "pct": np.tile(pct, n),
                "value": values.reshape(-1),
            },
            columns=list(COLUMNS),
        )


#: The dtype pandas gives a column of strings: ``str`` (Arrow-backed) from pandas 3, ``object`` before.
_STR_DTYPE = pd.Series(["x"]).dtype


def _string_column(labels: Sequence[str], codes: NDArray[np.intp]) -> Any:
    """The column ``labels[codes]`` in pandas' own string dtype.

    A trial's table repeats a handful of labels (subject, joint, angle) over thousands of rows;
    pandas 3 would infer and convert every element of an object array, which took about a
    third of a trial's processing. One Arrow dictionary decoded in C gives the same column.
    """
    if isinstance(_STR_DTYPE, pd.StringDtype) and _STR_DTYPE.storage == "pyarrow":
        import pyarrow as pa

        dictionary = pa.DictionaryArray.from_arrays(
            pa.array(codes, type=pa.int32()), pa.array(list(labels), pa.string())
        )
        return pd.array(dictionary.cast(pa.large_string()), dtype=_STR_DTYPE)
    return np.asarray(list(labels), dtype=object)[codes]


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
    measurements: Mapping[str, float] | None = None,
) -> TrialResult:
    """One trial: prepared markers -> angles -> cycle events -> time-normalised cycles.

    A cycle that touches a NaN frame of a joint's angles (a marker gap left
    after filling) is dropped for that joint and counted, never averaged.

    With ``cycles.side = "each"`` every joint is cut at the events of its own
    side (``joints.*.side``): cycle ``k`` of a left joint runs between the
    ``k``-th and ``k+1``-th left events.  The sides may have different numbers
    of cycles; the result holds as many as the side with most, a side's
    missing ones NaN and not kept.  ``events`` are then the right side's and
    the report gives both (``events_by_side``, ``cycles_found_by_side``).
    """
    from mocapfda.cycles import time_normalise

    if model.cycles is None:
        raise ModelError(f"{model.source}: the model has no [cycles] table; say how to cut cycles")
    rec, report = prepare_recording(recording, model)
    angles = _angles_array(rec, model, calibration, measurements)
    n_points = model.cycles.n_points
    n_vars = len(model.variables)
    joints = list(model.joints)
    per_side = model.cycles.side == "each"
    sides = ("left", "right") if per_side else (None,)
    events_of = {s: cycle_events(rec, model, side=s) for s in sides}
    groups = {s: [k for k, j in enumerate(model.joints.values()) if not per_side or j.side == s] for s in sides}
    n_cycles = max(max(int(ev.size) - 1, 0) for ev in events_of.values())
    cycles = np.full((n_cycles, n_points, n_vars), np.nan)
    kept = np.zeros((n_cycles, len(joints)), dtype=bool)
    dropped = []
    for s in sides:
        ev, ks = events_of[s], groups[s]
        if ev.size < 2 or not ks:
            continue
        cols = np.array([3 * k + a for k in ks for a in range(3)], dtype=np.intp)
        part = angles[:, cols]
        cyc = time_normalise(part, ev, n_points)
        touches = np.asarray(_spans_with_nan(part, ev).reshape(-1, len(ks), 3).any(axis=2), dtype=bool)
        cyc[np.repeat(touches, 3, axis=1)[:, None, :].repeat(n_points, axis=1)] = np.nan
        m = cyc.shape[0]
        cycles[:m, :, cols] = cyc
        kept[:m, ks] = ~touches
        dropped += [(int(c), ks[i]) for c, i in zip(*np.nonzero(touches))]
    events = events_of["right" if per_side else None]
    report["cycles_found"] = n_cycles
    if per_side:
        report["cycles_found_by_side"] = {s: max(int(events_of[s].size) - 1, 0) for s in sides}
        report["events_by_side"] = {s: [float(v) for v in events_of[s]] for s in sides}
    report["cycles_kept"] = {j: int(kept[:, k].sum()) for k, j in enumerate(joints)}
    report["dropped"] = [
        {"cycle": c, "joint": joints[k], "reason": "touches missing marker data (NaN) after gap filling"}
        for c, k in sorted(dropped)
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
    measurements: Mapping[str, float] | None = None,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One file to rows of the curves table and its report: a pure function of its arguments.

    ``reader`` (default :func:`mocapfda.io.read_recording`) may be a
    :class:`mocapfda.io.IsolatedReader`, which reads in a child process so a
    reader crash on a corrupted file costs that file only.

    Raises ValueError (a bad file, a model that does not fit it) with a
    message naming the file.
    """
    rec = (reader or read_recording)(path, **dict(reader_options or {}))
    result = process_recording(rec, model, calibration=calibration, measurements=measurements)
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


def _check_table(table: pd.DataFrame, name: str = "table", required: Sequence[str] = COLUMNS) -> None:
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"{name} must be a pandas DataFrame with columns {', '.join(COLUMNS)}")
    missing = [c for c in required if c not in table.columns]
    if missing:
        raise ValueError(f"{name} lacks column(s) {missing}; a curves table has {', '.join(COLUMNS)}")
    pct = pd.to_numeric(table["pct"], errors="coerce") if "pct" in table.columns else pd.Series([], dtype=float)
    if len(pct) and pct.nunique() > 2 and 0.0 <= pct.min() and pct.max() <= 1.0:
        raise ValueError(
            f"{name}: pct runs from {pct.min():g} to {pct.max():g}, a fraction of the cycle; pct is in % (0-100): "
            "multiply it by 100"
        )
    key = ["subject", "session", "trial", "cycle", "joint", "angle", "pct"]
    # only a whole key says two rows are one sample (a partial table may group cycles by hand)
    dup = table.duplicated(key) if all(c in table.columns for c in key) else pd.Series(False, index=table.index)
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
    from mocapfda.io._outputs import replace_when_done  # a command's outputs are renamed into place together

    return replace_when_done(tmp, p)


def read_curves(path: str | os.PathLike[str], *, columns: Sequence[str] = COLUMNS) -> pd.DataFrame:
    """Read a curves table written by ``mocapfda curves``/``filter`` (``.parquet`` or ``.csv``).

    The one reader of curves files: ``mocapfda filter`` and ``crosscheck
    compare`` read them through it, so a file is refused for the same
    reasons in the same words by both.

    Parameters
    ----------
    path : str or path-like
        A ``.parquet`` or ``.csv`` file (either case).
    columns : sequence of str, default :data:`COLUMNS`
        The columns the file must have, a subset of :data:`COLUMNS`. A table
        made by hand may identify its curves by fewer key columns
        (``crosscheck compare`` asks only for ``joint, angle, pct, value``);
        such a table keeps its other columns, which are then its keys.

    Returns
    -------
    DataFrame
        The columns of :data:`COLUMNS` the file has, typed as the table's
        (labels as strings, even ``"007"`` or ``"NA"`` in a CSV; ``cycle`` an
        integer, ``pct`` and ``value`` floats); a full table has exactly
        :data:`COLUMNS`.

    Raises
    ------
    ValueError
        If the file is missing, not ``.parquet``/``.csv``, unreadable, lacks
        one of ``columns``, or holds ``cycle``, ``pct`` or ``value`` that are
        not numbers.

    Examples
    --------
    >>> import tempfile
    >>> p = Path(tempfile.mkdtemp()) / "mine.csv"
    >>> _ = p.write_text("session,joint,angle,pct,value\\n007,knee,flexion,0,1.5\\n")
    >>> print(read_curves(p, columns=("joint", "angle", "pct", "value")).to_string(index=False))
    session joint   angle  pct  value
        007  knee flexion  0.0    1.5
    >>> read_curves(p)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: ...mine.csv lacks column(s) ['subject', 'trial', 'cycle']; a curves table has subject, ...
    """
    unknown = [c for c in columns if c not in COLUMNS]
    if unknown or isinstance(columns, str):
        raise ValueError(f"columns must be a subset of {', '.join(COLUMNS)}; got {columns!r}")
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{p}: no such curves file")
    suffix = p.suffix.lower()
    if suffix not in (".parquet", ".csv"):
        raise ValueError(f"{p}: curves tables are .parquet or .csv files, got {suffix or 'no extension'!r}")
    try:
        if suffix == ".parquet":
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
    _check_table(df, str(p), columns)
    present = [c for c in COLUMNS if c in df.columns]
    try:
        for c, kind in (("cycle", np.int64), ("pct", np.float64), ("value", np.float64)):
            if c in df.columns:
                df[c] = df[c].astype(kind)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{p}: cycle, pct and value must be numbers ({exc})") from None
    for c in ("subject", "session", "trial", "joint", "angle"):
        if c in df.columns:
            df[c] = df[c].astype(str).where(df[c].notna(), "")
    if len(present) == len(COLUMNS):
        return df[list(COLUMNS)]
    return df[present + [c for c in df.columns if c not in COLUMNS]]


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
