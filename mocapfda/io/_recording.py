"""The :class:`Recording` type shared by all readers, gap filling and lab axes."""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "UNIT_SCALE",
    "Event",
    "GapReport",
    "ImplausibleMotionWarning",
    "Recording",
    "check_plausible",
    "fill_gaps",
    "to_lab_axes",
]

#: metres per file unit
UNIT_SCALE: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001}


class Event(NamedTuple):
    """One event of a recording (the C3D EVENT group's fields).

    ``time`` is in seconds on the file's clock, where frame ``f`` (1-based, as
    Vicon Nexus numbers them) is at ``(f - 1) / rate``; see
    :meth:`Recording.event_frames`.
    """

    label: str
    context: str
    time: float


def unit_scale(units: str, source: str, *, hint: str = "the file's units field is damaged; export it again") -> float:
    """Metres per unit of ``units`` (``"mm"``, ``"cm"`` or ``"m"``).

    ``hint`` is the advice for an unknown unit: a reader that takes a
    ``units`` argument says so, the others say where the unit comes from.
    """
    if not str(units).isprintable():
        raise ValueError(f"{source}: the point units {units!r} hold non-printable characters; {hint}")
    key = str(units).strip().lower()
    if key in ("meter", "meters", "metre", "metres"):
        key = "m"
    if key in ("millimeter", "millimeters", "millimetre", "millimetres"):
        key = "mm"
    try:
        return UNIT_SCALE[key]
    except KeyError:
        raise ValueError(
            f"{source}: unknown point units {units!r}; expected one of {', '.join(UNIT_SCALE)} ({hint})"
        ) from None


class ImplausibleMotionWarning(UserWarning):
    """A marker moves faster than any body part can (a labelling swap or a corrupted sample)."""


#: No capture volume reaches this far from its origin (m): a coordinate beyond is corrupted data.
MAX_DISTANCE_M = 1000.0
#: The markers of one frame never span more than this (m): a capture volume with a few subjects is
#: at most ~20 m across, while a body's 0.1-2 m in the wrong unit would be 100-2000 m (1000x).
MAX_SPREAD_M = 50.0
#: ... nor less than this, with three or more markers: a body in metres read as millimetres.
MIN_SPREAD_M = 0.002
#: Fastest plausible marker speed (m/s): a hand throwing reaches ~30 m/s, a golf club's head ~50 m/s.
MAX_SPEED_M_S = 100.0


def check_plausible(
    markers: Mapping[str, NDArray[np.float64]], rate: float, source: str, units: str, *, declared: str
) -> dict[str, list[int]]:
    """Check positions (metres) read from a file against what a capture of bodies can hold.

    The one check every reader runs on the numbers it made (:func:`read_c3d`,
    :func:`read_trc`, :func:`read_csv`), so a reader added later inherits it:

    * a coordinate farther than 1 km from the origin is corrupted data: refused, naming marker and frames;
    * the markers of a frame spanning more than 50 m (median over frames) are in a smaller unit than
      ``units`` says (mm read as m: a body 1000x its size): refused, saying which unit fits;
    * three or more markers spanning less than 2 mm are in a larger unit than declared (m read as mm);
    * a marker moving faster than 100 m/s between two frames is flagged with an
      :class:`ImplausibleMotionWarning` naming the frames (0-based), and returned.

    ``declared`` says where the unit came from (e.g. ``"POINT:UNITS"``, ``"units="``), for the message.

    Returns
    -------
    dict of str to list of int
        Per marker with impossible jumps, the (0-based) frames where they land.

    Examples
    --------
    >>> import numpy as np
    >>> xyz = np.array([[0.1, 0.2, 0.9], [0.11, 0.2, 0.9], [0.12, 0.2, 0.9]])
    >>> check_plausible({"A": xyz, "B": xyz + 0.3}, 100.0, "f.trc", "m", declared="Units")
    {}
    >>> check_plausible({"A": xyz * 1000, "B": (xyz + 0.3) * 1000}, 100.0, "f.trc", "m", declared="Units")
    Traceback (most recent call last):
    ...
    ValueError: f.trc: the markers span 520 m in a frame (median) if Units 'm' is right: a body is 0.1-3 m across, so the values are most likely in mm; fix Units
    """
    names = list(markers)
    X = np.stack([np.asarray(markers[n], dtype=np.float64) for n in names])  # (n_markers, n_frames, 3)
    return plausible_stack(X, names, rate, source, units, declared=declared, stacklevel=4)


def plausible_stack(
    X: NDArray[np.float64],
    names: Sequence[str],
    rate: float,
    source: str,
    units: str,
    *,
    declared: str,
    stacklevel: int = 3,
) -> dict[str, list[int]]:
    """:func:`check_plausible` on markers already stacked, ``X`` (n_markers, n_frames, 3): no copy.

    A reader that holds its markers as one array (the C3D reader) calls this directly.
    """
    if np.isnan(X[..., 0]).all():  # every result computed from it would be NaN, with no word why
        raise ValueError(
            f"{source}: every sample of its {len(names)} marker(s) is missing (no marker was seen in any frame); "
            "check the export (labelled trajectories, the frame range) and export it again"
        )
    with np.errstate(invalid="ignore"):
        seen = (~np.isnan(X[..., 0])).sum(axis=0)  # markers seen per frame
        if len(names) >= 2 and (seen >= 2).any():
            # fmax/fmin skip NaN (NaN only where a frame has no marker) without nanmax's copies and warnings
            box = np.fmax.reduce(X, axis=0) - np.fmin.reduce(X, axis=0)
            spread = float(np.median(np.linalg.norm(box[seen >= 2], axis=-1)))
            scale = UNIT_SCALE.get(str(units).strip().lower(), 1.0)
            # the unit that makes the spread closest to a body's ~1 m (in ratio)
            best = min(UNIT_SCALE, key=lambda u: abs(np.log(spread / scale * UNIT_SCALE[u])))
            fits = MIN_SPREAD_M <= spread / scale * UNIT_SCALE[best] <= MAX_SPREAD_M
            advice = f"the values are most likely in {best}" if fits else "the values fit no unit"
            if spread > MAX_SPREAD_M:
                raise ValueError(
                    f"{source}: the markers span {spread:.3g} m in a frame (median) if {declared} {units!r} is right: "
                    f"a body is 0.1-3 m across, so {advice}; fix {declared}"
                )
            if spread < MIN_SPREAD_M and (seen >= 3).any() and len(names) >= 3:
                raise ValueError(
                    f"{source}: {len(names)} markers span only {spread * 1000:.3g} mm in a frame (median) if "
                    f"{declared} {units!r} is right: a body is 0.1-3 m across, so {advice}; fix {declared}"
                )
        far = np.abs(X) > MAX_DISTANCE_M
        if far.any():
            k = int(np.flatnonzero(far.any(axis=(1, 2)))[0])
            frames = np.flatnonzero(far[k].any(axis=-1))
            raise ValueError(
                f"{source}: marker {names[k]!r} is {np.nanmax(np.abs(X[k])):.3g} m from the origin at "
                f"{frames.size} frame(s) (first {frames[:5].tolist()}, 0-based): no capture volume is that large, "
                "the file is corrupted; export it again (or delete those samples)"
            )
        step = np.diff(X, axis=1)
        # squared step against the squared limit: no square root per sample
        fast = np.einsum("mfi,mfi->mf", step, step) > (MAX_SPEED_M_S / float(rate)) ** 2  # (n_markers, n_frames - 1)
        jumps = {names[k]: (np.flatnonzero(fast[k]) + 1).tolist() for k in np.flatnonzero(fast.any(axis=1)).tolist()}
    if jumps:
        first = next(iter(jumps))
        warnings.warn(
            f"{source}: {len(jumps)} marker(s) jump faster than {MAX_SPEED_M_S:g} m/s, which no body part does "
            f"(a labelling swap or corrupted samples): {first!r} at frame(s) {jumps[first][:5]} (0-based); "
            "check them in the capture software, or delete those samples (NaN) and fill the gaps",
            ImplausibleMotionWarning,
            stacklevel=stacklevel,
        )
    return jumps


def mark_missing(xyz: NDArray[np.float64]) -> NDArray[np.float64]:
    """NaN wherever a sample is coded missing: any NaN coordinate, or exactly (0, 0, 0).

    Several exporters (Vicon, Qualisys, Motive TRC files) write a missing marker
    as the exact origin; a real marker is never exactly there in all three
    coordinates, so treating it as missing is safe.
    """
    out = np.array(xyz, dtype=np.float64)
    bad = np.isnan(out).any(axis=-1) | (out == 0.0).all(axis=-1)
    out[bad] = np.nan
    return out


@dataclass(frozen=True)
class Recording:
    """Marker trajectories of one trial, in metres, with rate, events and provenance.

    Every reader of :mod:`mocapfda.io` returns one.  Missing samples are NaN in
    all three coordinates.

    Parameters
    ----------
    markers : dict of str to ndarray, shape (n_frames, 3)
        Marker positions in metres (float64), in the axes given by ``axes``.
    rate : float
        Sampling rate in Hz.
    first_frame : int
        The file's number of the first frame (1-based, as Vicon Nexus shows it);
        frame ``f`` is at time ``(f - 1) / rate``.
    events : tuple of Event
        Labelled events (e.g. ``Event("Foot Strike", "Right", 1.63)``).
    source : str
        Where the data came from (a path, or a description of a simulation).
    units : str
        The units the file held before conversion to metres.
    axes : str
        ``"file"`` for the file's own axes, ``"lab"`` once :func:`to_lab_axes`
        has turned them into the package's lab frame (X progression, Z up).
    outputs : dict of str to ndarray
        Non-marker point data the exporting system computed, unconverted (e.g.
        Plug-in-Gait's ``RKneeAngles`` in degrees), for comparison.
    meta : dict
        Anything else worth keeping (file header fields, gap reports).

    Examples
    --------
    >>> import numpy as np
    >>> rec = Recording({"A": np.zeros((3, 3)) + [0.1, 0.2, 0.3]}, rate=100.0)
    >>> rec.n_frames, rec.marker_names, rec.missing
    (3, ('A',), {'A': 0})
    >>> rec.time
    array([0.  , 0.01, 0.02])
    """

    markers: Mapping[str, NDArray[np.float64]]
    rate: float
    first_frame: int = 1
    events: tuple[Event, ...] = ()
    source: str = ""
    units: str = "m"
    axes: str = "file"
    outputs: Mapping[str, NDArray[np.float64]] = field(default_factory=dict)
    meta: Mapping[str, object] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.markers, Mapping) or not self.markers:
            raise ValueError(
                f"{self.source or 'recording'}: no markers (markers must be a non-empty dict name -> (n_frames, 3))"
            )
        rate = float(self.rate)
        if not (np.isfinite(rate) and rate > 0):
            raise ValueError(f"{self.source or 'recording'}: the sampling rate must be positive, got {self.rate!r}")
        object.__setattr__(self, "rate", rate)
        clean: dict[str, NDArray[np.float64]] = {}
        n = None
        from mocapfda._validate import real_array

        for name, xyz in self.markers.items():
            a = real_array(
                xyz, f"{self.source or 'recording'}: marker {name!r}", what="positions (n_frames, 3)", booleans=False
            )
            if a.ndim != 2 or a.shape[1] != 3:
                raise ValueError(
                    f"{self.source or 'recording'}: marker {name!r} must have shape (n_frames, 3), got {a.shape}"
                )
            if n is None:
                n = a.shape[0]
            elif a.shape[0] != n:
                raise ValueError(f"{self.source or 'recording'}: marker {name!r} has {a.shape[0]} frames, others {n}")
            clean[str(name)] = a
        object.__setattr__(self, "markers", clean)
        object.__setattr__(self, "events", tuple(Event(str(e[0]), str(e[1]), float(e[2])) for e in self.events))

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return next(iter(self.markers.values())).shape[0]

    @property
    def marker_names(self) -> tuple[str, ...]:
        """Marker labels in file order."""
        return tuple(self.markers)

    @property
    def start_time(self) -> float:
        """Time of the first frame on the file's clock (s)."""
        return (self.first_frame - 1) / self.rate

    @property
    def time(self) -> NDArray[np.float64]:
        """Time of each frame from the first one (s)."""
        return np.arange(self.n_frames) / self.rate

    @property
    def missing(self) -> dict[str, int]:
        """Number of missing (NaN) frames per marker."""
        return {k: int(np.isnan(v[:, 0]).sum()) for k, v in self.markers.items()}

    def event_frames(self, label: str, context: str | None = None) -> NDArray[np.float64]:
        """Fractional frame indices (0 = first frame of the data) of the events with ``label``.

        Parameters
        ----------
        label : str
            E.g. ``"Foot Strike"`` (case-insensitive).
        context : str, optional
            E.g. ``"Right"`` (case-insensitive); any context if None.
        """
        lab = label.strip().lower()
        ctx = None if context is None else context.strip().lower()
        t = np.array(
            sorted(
                e.time
                for e in self.events
                if e.label.strip().lower() == lab and (ctx is None or e.context.strip().lower() == ctx)
            ),
            dtype=np.float64,
        )
        return (t - self.start_time) * self.rate

    def with_markers(self, markers: Mapping[str, NDArray[np.float64]], **changes: object) -> Recording:
        """A copy with other markers (and any other field changed)."""
        return replace(self, markers=dict(markers), **changes)  # type: ignore[arg-type]


# ---------------------------------------------------------------- gaps


class GapReport(NamedTuple):
    """Gaps of one marker: ``filled`` and ``left`` (still NaN) as (first frame, length) pairs."""

    filled: tuple[tuple[int, int], ...]
    left: tuple[tuple[int, int], ...]


def _runs(mask: NDArray[np.bool_]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Starts and lengths of the runs of True in a 1-D mask."""
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts = np.flatnonzero(d == 1)
    return starts, np.flatnonzero(d == -1) - starts


def fill_gaps(recording: Recording, max_gap_s: float = 0.1) -> tuple[Recording, dict[str, GapReport]]:
    """Fill gaps of at most ``max_gap_s`` with a cubic spline; longer ones stay NaN.

    Each marker's observed samples are interpolated with
    :class:`scipy.interpolate.CubicSpline` (not-a-knot ends), evaluated only at
    the frames of gaps short enough to fill.  Gaps at the start or the end of
    the recording are not filled (that would be extrapolation) and are reported
    as left.

    Parameters
    ----------
    recording : Recording
    max_gap_s : float
        Longest gap to fill, in seconds (default 0.1 s, the usual limit for
        spline gap filling in gait labs).

    Returns
    -------
    Recording, dict of str to GapReport
        The filled recording and, per marker with gaps, what was filled and
        what is left.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(20) / 100.0
    >>> xyz = np.column_stack([t, t**2, t**3])
    >>> xyz[5:8] = np.nan
    >>> rec, report = fill_gaps(Recording({"A": xyz}, rate=100.0))
    >>> report["A"].filled, rec.missing["A"]
    (((5, 3),), 0)
    >>> bool(np.allclose(rec.markers["A"][6], [0.06, 0.0036, 0.000216]))
    True
    """
    from scipy.interpolate import CubicSpline

    try:
        limit = float(max_gap_s)
    except (TypeError, ValueError):
        raise TypeError(f"max_gap_s must be a number of seconds, got {max_gap_s!r}") from None
    if not limit >= 0:
        raise ValueError(f"max_gap_s must be >= 0 seconds, got {max_gap_s!r}")
    # inf (fill every interior gap) is a valid wish; int(inf) would be an OverflowError
    max_frames = (
        recording.n_frames
        if limit * recording.rate >= recording.n_frames
        else int(np.floor(limit * recording.rate + 1e-9))
    )
    out: dict[str, NDArray[np.float64]] = {}
    report: dict[str, GapReport] = {}
    for name, xyz in recording.markers.items():
        miss = np.isnan(xyz[:, 0])
        if not miss.any():
            out[name] = xyz
            continue
        starts, lengths = _runs(miss)
        n = xyz.shape[0]
        interior = (starts > 0) & (starts + lengths < n)
        fill = interior & (lengths <= max_frames)
        filled = xyz.copy()
        ok = np.flatnonzero(~miss)
        if fill.any() and ok.size >= 4:
            spline = CubicSpline(ok, xyz[ok], axis=0)
            at = np.concatenate([np.arange(s, s + k) for s, k in zip(starts[fill], lengths[fill])])
            filled[at] = spline(at)
        else:
            fill[:] = False
        out[name] = filled
        report[name] = GapReport(
            tuple((int(s), int(k)) for s, k in zip(starts[fill], lengths[fill])),
            tuple((int(s), int(k)) for s, k in zip(starts[~fill], lengths[~fill])),
        )
    meta = dict(recording.meta)
    meta["gaps"] = {k: v._asdict() for k, v in report.items()}
    return recording.with_markers(out, meta=meta), report


# ---------------------------------------------------------------- lab axes

_AXES = {"x": 0, "y": 1, "z": 2}


def parse_axis(value: object, name: str) -> NDArray[np.float64]:
    """Unit vector of a signed axis name ``x|y|z|-x|-y|-z`` (``+x`` also accepted)."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of x, y, z, -x, -y, -z, got {value!r}")
    s = value.strip().lower()
    sign = -1.0 if s.startswith("-") else 1.0
    key = s.lstrip("+-")
    if key not in _AXES or len(s) - len(key) > 1:
        raise ValueError(f"{name} must be one of x, y, z, -x, -y, -z, got {value!r}")
    v = np.zeros(3)
    v[_AXES[key]] = sign
    return v


def travel_direction(recording: Recording, up: ArrayLike) -> NDArray[np.float64]:
    """Mean horizontal displacement (file axes, metres) of the markers from first to last seen frame."""
    u = np.asarray(up, dtype=np.float64)
    moves = []
    for xyz in recording.markers.values():
        ok = np.flatnonzero(~np.isnan(xyz[:, 0]))
        if ok.size >= 2:
            moves.append(xyz[ok[-1]] - xyz[ok[0]])
    if not moves:
        return np.zeros(3)
    d = np.mean(moves, axis=0)
    return d - (d @ u) * u


def to_lab_axes(
    recording: Recording,
    up: str = "z",
    forward: str = "x",
    *,
    min_travel_m: float = 0.3,
) -> Recording:
    """Turn a recording into the package's lab frame: X = progression, Z = up, Y = Z x X (left).

    Parameters
    ----------
    recording : Recording
    up : {"x", "y", "z", "-x", "-y", "-z"}
        The file axis that points up (OpenSim TRC files: ``"y"``).
    forward : {"x", "y", "z", "-x", "-y", "-z", "auto"}
        The file axis of progression, or ``"auto"``: the signed horizontal axis
        closest to the markers' mean travel from the first to the last frame.
    min_travel_m : float
        ``"auto"`` refuses when the mean travel is shorter than this (a
        treadmill, a jump, a robot arm): say ``forward`` explicitly then.

    Returns
    -------
    Recording
        Same data with ``axes="lab"``; ``meta["lab_from_file"]`` holds the
        (3, 3) rotation applied (lab = R @ file).

    Examples
    --------
    >>> import numpy as np
    >>> rec = Recording({"A": np.array([[0.0, 1.0, 0.0], [0.0, 1.0, -1.0]])}, rate=1.0)
    >>> to_lab_axes(rec, up="y", forward="-z").markers["A"]
    array([[0., 0., 1.],
           [1., 0., 1.]])
    >>> to_lab_axes(rec, up="y", forward="auto").markers["A"][1]   # travel along -z is forward
    array([1., 0., 1.])
    """
    if recording.axes == "lab":
        raise ValueError(
            f"{recording.source or 'recording'}: is already in lab axes (to_lab_axes was applied); applying it "
            "again would rotate it a second time: pass the recording as read from the file"
        )
    z = parse_axis(up, "up")
    if isinstance(forward, str) and forward.strip().lower() == "auto":
        travel = travel_direction(recording, z)
        dist = float(np.linalg.norm(travel))
        from mocapfda._validate import real_number

        if not real_number(min_travel_m, "min_travel_m") >= 0:
            raise ValueError(f"min_travel_m must be >= 0 metres, got {min_travel_m!r}")
        # a travel of 0 has no direction whatever min_travel_m says (argmax would pick x)
        least = max(float(min_travel_m), 1e-3)
        if dist < least:
            raise ValueError(
                f"{recording.source or 'recording'}: forward='auto' cannot tell the direction of progression: "
                f"the markers travel only {dist:.3f} m horizontally (less than {least:g} m; a treadmill, "
                "a jump or a static task); say forward='x' (or the file axis of progression) in the model's [lab] table"
            )
        k = int(np.argmax(np.abs(travel)))
        x = np.zeros(3)
        x[k] = np.sign(travel[k])
    else:
        x = parse_axis(forward, "forward")
    if abs(float(x @ z)) > 0.5:
        raise ValueError(f"forward ({forward!r}) and up ({up!r}) must be different axes")
    y = np.cross(z, x)
    lab_from_file = np.vstack([x, y, z])  # rows: lab axes in file coordinates
    if np.allclose(lab_from_file, np.eye(3)):
        markers = dict(recording.markers)
    else:
        markers = {k: v @ lab_from_file.T for k, v in recording.markers.items()}
    meta = dict(recording.meta)
    meta["lab_from_file"] = lab_from_file.tolist()
    return recording.with_markers(markers, axes="lab", meta=meta)
