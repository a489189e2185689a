"""C3D files through ezc3d, checked as untrusted input."""

from __future__ import annotations

import os
import struct
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from mocapfda.io._recording import Event, Recording, plausible_stack, unit_scale

__all__ = ["read_c3d", "write_c3d"]

# POINT parameters that list non-position outputs of the capture system's model
_OUTPUT_GROUPS = ("ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS", "USERMOS")


class C3DError(ValueError):
    """A C3D file that cannot be read as it claims to be."""


class _Layout(NamedTuple):
    """Where an Intel-order C3D keeps its points, from the checked header and parameter walk."""

    n_frames: int
    data_start: int  # 512-byte block number (1-based) where the frames begin
    n_points: int
    n_analog: int  # analog samples per frame (all channels)
    scale: float  # negative: 32-bit float data
    first_frame: int  # the header's 1-based first frame
    rate: float
    entries: list[tuple[str, str, int, tuple[int, ...], bytes]]


def _check_header(path: Path) -> _Layout | None:
    """The file's layout from the 512-byte header and parameter walk, checked against the file size.

    ezc3d trusts the header and reads what is there: a file cut short comes
    back with fewer frames and no error, and a corrupted count can ask for a
    huge allocation.  Checking the header first (Intel byte order, which every
    modern exporter writes; other processors are left to ezc3d) catches both.
    Returns the layout (frame count, data start, ...), or None if the byte order is not Intel.
    """
    size = path.stat().st_size
    if size < 512:
        raise C3DError(f"{path}: not a C3D file ({size} bytes, shorter than the 512-byte header)")
    with path.open("rb") as fh:
        head = fh.read(512)
        param_block = head[0]
        if head[1] != 0x50 or param_block < 2:
            raise C3DError(f"{path}: not a C3D file (bad header signature); is it another format?")
        fh.seek(512 * (param_block - 1))
        pstart = fh.read(4)
    if len(pstart) < 4:
        raise C3DError(f"{path}: truncated C3D file (the parameter section at block {param_block} is missing)")
    if pstart[3] != 84:  # 84: Intel; 85: DEC, 86: MIPS (rare today; ezc3d reads them)
        return None
    n_points, n_analog, first, last, _gap = struct.unpack("<5H", head[2:12])
    scale = struct.unpack("<f", head[12:16])[0]
    (data_start,) = struct.unpack("<H", head[16:18])
    rate = struct.unpack("<f", head[20:24])[0]
    if not (np.isfinite(rate) and rate > 0):
        raise C3DError(f"{path}: corrupted C3D header (frame rate {rate!r})")
    if data_start < 2:
        raise C3DError(f"{path}: corrupted C3D header (data start block {data_start})")
    n_frames = last - first + 1
    entries = _walk_parameters(path, size)
    params = _by_upper_name(entries)
    used = _int_param(params, "POINT", "USED")
    if used is not None and used != n_points:
        raise C3DError(f"{path}: corrupted C3D file: the header says {n_points} points, POINT:USED says {used}")
    frames_param = _int_param(params, "POINT", "FRAMES")
    if frames_param is not None and frames_param > n_frames and n_frames != 65535 and last != 65535:
        raise C3DError(
            f"{path}: corrupted C3D file: the header says {n_frames} frames, POINT:FRAMES says {frames_param}"
        )
    analog_used = _int_param(params, "ANALOG", "USED")
    if analog_used:
        # ezc3d 1.7.2 dereferences these without checking (a segmentation fault, not an error)
        for name in ("SCALE", "OFFSET"):
            entry = params.get(("ANALOG", name))
            count = 0 if entry is None else (int(np.prod(entry[1])) if entry[1] else 1)
            if count < analog_used:
                raise C3DError(
                    f"{path}: corrupted C3D file: ANALOG:USED is {analog_used} but ANALOG:{name} "
                    + ("is missing" if entry is None else f"has {count} values")
                )
    if n_frames <= 0:
        if frames_param is None or frames_param <= 0:
            raise C3DError(f"{path}: corrupted C3D header (first frame {first}, last frame {last})")
        n_frames = frames_param  # long recordings keep the count in POINT:FRAMES only
    _check_consistency(path, params, rate, scale, n_analog)
    word = 4 if scale < 0 else 2
    per_frame = word * (4 * n_points + n_analog)
    need = 512 * (data_start - 1) + per_frame * n_frames
    if size < need:
        raise C3DError(
            f"{path}: truncated C3D file: the header announces {n_frames} frames "
            f"({need} bytes) but the file has {size} bytes; copy it again from the source"
        )
    data_bytes = per_frame * n_frames
    if word == 2 and data_bytes >= 1024 and size - 512 * (data_start - 1) >= 2 * data_bytes - 512:
        # twice the data the header announces: float data (negative scale) read as 16-bit integers
        raise C3DError(
            f"{path}: corrupted C3D file: the header's scale {scale:g} says 16-bit integer data, but the file "
            f"holds twice the bytes that needs (as 32-bit floats would); copy the file again from the source"
        )
    p_start = _int_param(params, "POINT", "DATA_START")
    if p_start is not None and p_start != data_start:
        # the frames are read from the header's block: a damaged word on either side moves every frame
        raise C3DError(
            f"{path}: corrupted C3D file: the header's data start block is {data_start} but POINT:DATA_START says "
            f"{p_start}; copy the file again from the source"
        )
    return _Layout(n_frames, data_start, n_points, n_analog, scale, first, rate, entries)


_TYPES = {-1: 1, 1: 1, 2: 2, 4: 4}  # parameter type -> bytes per element (-1: char)


def _walk_parameters(path: Path, size: int) -> list[tuple[str, str, int, tuple[int, ...], bytes]]:
    """Walk the parameter section (Intel byte order) and check its structure before ezc3d reads it.

    A flipped byte in the parameter section can make ezc3d loop for minutes or
    ask for gigabytes (a dimension, an offset, a frame count).  Every entry
    must lie inside the section, with a known type and a size that fits.
    Returns ``[(group, name, type, dims, raw bytes)]`` in file order, names as written
    (see :func:`_by_upper_name` for the lookup the checks use).
    """
    with path.open("rb") as fh:
        head = fh.read(512)
        start = 512 * (head[0] - 1)
        fh.seek(start)
        first = fh.read(4)
        n_blocks = first[2]
        section = first + fh.read(512 * n_blocks - 4) if n_blocks else first
    if n_blocks == 0 or len(section) < 512 * n_blocks:
        raise C3DError(f"{path}: truncated or corrupted C3D parameter section ({n_blocks} blocks announced)")
    end = len(section)
    pos = 4
    groups: dict[int, str] = {}
    raw: list[tuple[int, str, int, tuple[int, ...], bytes]] = []
    for _ in range(100_000):
        if pos + 2 > end:
            break
        n_len = struct.unpack("<b", section[pos : pos + 1])[0]
        gid = struct.unpack("<b", section[pos + 1 : pos + 2])[0]
        if n_len == 0 or gid == 0:
            break
        name_b = section[pos + 2 : pos + 2 + abs(n_len)]
        if len(name_b) < abs(n_len) or not all(32 < b < 127 for b in name_b):
            raise C3DError(f"{path}: corrupted C3D parameter section (bad name at byte {start + pos})")
        at = pos + 2 + abs(n_len)
        if at + 2 > end:
            raise C3DError(f"{path}: corrupted C3D parameter section (entry runs past its end)")
        offset = struct.unpack("<h", section[at : at + 2])[0]
        if gid > 0:  # a parameter: type, dimensions, data
            if at + 4 > end:
                raise C3DError(f"{path}: corrupted C3D parameter section (entry runs past its end)")
            ptype = struct.unpack("<b", section[at + 2 : at + 3])[0]
            ndim = section[at + 3]
            if ptype not in _TYPES or ndim > 7 or at + 4 + ndim > end:
                raise C3DError(f"{path}: corrupted C3D parameter {name_b.decode()!r} (type {ptype}, {ndim} dimensions)")
            dims = tuple(section[at + 4 : at + 4 + ndim])
            nbytes = _TYPES[ptype] * int(np.prod(dims, dtype=np.int64)) if ndim else _TYPES[ptype]
            data_at = at + 4 + ndim
            if data_at + nbytes > end:
                raise C3DError(
                    f"{path}: corrupted C3D parameter {name_b.decode()!r}: its data run past the parameter section"
                )
            raw.append((gid, name_b.decode(), ptype, dims, bytes(section[data_at : data_at + nbytes])))
            desc_at = data_at + nbytes
        else:
            groups[-gid] = name_b.decode()
            desc_at = at + 2
        nxt = at + offset if offset else end
        if offset and (nxt <= pos or nxt > end):
            raise C3DError(f"{path}: corrupted C3D parameter section (an entry points outside it)")
        # the description must fit before the next entry: ezc3d reads its length as a signed byte and
        # trusts it, and a changed length made it allocate 12 GB (or crash) on a 6 KB file
        if desc_at >= end or section[desc_at] > 127 or desc_at + 1 + section[desc_at] > nxt:
            length = section[desc_at] if desc_at < end else "missing"
            raise C3DError(
                f"{path}: corrupted C3D parameter section: the description of {name_b.decode()!r} "
                f"(length {length}) runs past its entry; copy the file again from the source"
            )
        if offset == 0:
            break
        pos = nxt
    return [(groups.get(g, f"#{g}"), n, t, d, b) for g, n, t, d, b in raw]


def _by_upper_name(
    entries: Sequence[tuple[str, str, int, tuple[int, ...], bytes]],
) -> dict[tuple[str, str], tuple[int, tuple[int, ...], bytes]]:
    """``{(GROUP, NAME): (type, dims, raw bytes)}``: the checks look parameters up case-insensitively."""
    return {(g.upper(), n.upper()): (t, d, b) for g, n, t, d, b in entries}


def _int_param(
    params: Mapping[tuple[str, str], tuple[int, tuple[int, ...], bytes]], group: str, name: str
) -> int | None:
    entry = params.get((group, name))
    if entry is None:
        return None
    ptype, _, data = entry
    if ptype == 2 and len(data) >= 2:
        return int(struct.unpack("<H", data[:2])[0])
    if ptype == 4 and len(data) >= 4:
        v = struct.unpack("<f", data[:4])[0]
        return int(v) if np.isfinite(v) else -1
    if ptype == 1 and len(data) >= 1:
        return int(data[0])
    return None


def _float_param(
    params: Mapping[tuple[str, str], tuple[int, tuple[int, ...], bytes]], group: str, name: str
) -> float | None:
    """The first value of a parameter as a float (REAL or INTEGER), or None when absent."""
    entry = params.get((group, name))
    if entry is None:
        return None
    ptype, _, data = entry
    if ptype == 4 and len(data) >= 4:
        return float(struct.unpack("<f", data[:4])[0])
    if ptype == 2 and len(data) >= 2:
        return float(struct.unpack("<h", data[:2])[0])
    return None


def _check_consistency(
    path: Path,
    params: Mapping[tuple[str, str], tuple[int, tuple[int, ...], bytes]],
    rate: float,
    scale: float,
    n_analog: int,
) -> None:
    """Rates and scales that the header and the parameters both state must agree.

    A flipped byte in one of them changes the data ezc3d returns without any
    error (the scale's sign picks 16-bit integers or 32-bit floats; the rates
    give the analog samples per frame, hence where each frame starts).
    """
    p_rate = _float_param(params, "POINT", "RATE")
    if p_rate is not None and not (np.isfinite(p_rate) and abs(p_rate - rate) <= 1e-3 * rate):
        raise C3DError(
            f"{path}: corrupted C3D file: the header's frame rate is {rate:g} Hz but POINT:RATE says {p_rate!r}; "
            "copy the file again from the source"
        )
    p_scale = _float_param(params, "POINT", "SCALE")
    if p_scale is not None and (not np.isfinite(p_scale) or (p_scale < 0) != (scale < 0)):
        raise C3DError(
            f"{path}: corrupted C3D file: the header's scale is {scale:g} but POINT:SCALE is {p_scale!r} "
            "(their signs say whether the data are floats or integers); copy the file again from the source"
        )
    used = _int_param(params, "ANALOG", "USED") or 0
    if used > 0 and n_analog > 0:
        a_rate = _float_param(params, "ANALOG", "RATE")
        if a_rate is None:
            raise C3DError(
                f"{path}: corrupted C3D file: ANALOG:USED is {used} but ANALOG:RATE is missing "
                "(the analog samples per frame depend on it); copy the file again from the source"
            )
        if not (np.isfinite(a_rate) and abs(a_rate / rate * used - n_analog) <= 1e-3 * n_analog):
            raise C3DError(
                f"{path}: corrupted C3D file: {n_analog} analog samples per frame in the header, but ANALOG:RATE "
                f"{a_rate!r} Hz / POINT:RATE {rate:g} Hz x ANALOG:USED {used} gives {a_rate / rate * used:g}; "
                "copy the file again from the source"
            )


def _param(params: Mapping, group: str, name: str, default: Any = None) -> Any:
    try:
        return params[group][name]["value"]
    except KeyError:
        return default


def _events(params: Mapping) -> tuple[Event, ...]:
    ev = params.get("EVENT")
    if not ev:
        return ()
    used = int(np.asarray(_param(params, "EVENT", "USED", [0])).ravel()[0])
    if used <= 0:
        return ()
    times = np.asarray(_param(params, "EVENT", "TIMES", []), dtype=np.float64)
    if times.ndim != 2 or times.shape[0] != 2 or times.shape[1] < used:
        raise C3DError(f"EVENT:TIMES has shape {times.shape}, expected (2, {used}) for {used} events")
    labels = list(_param(params, "EVENT", "LABELS", [""] * used))
    contexts = list(_param(params, "EVENT", "CONTEXTS", [""] * used))
    labels += [""] * (used - len(labels))
    contexts += [""] * (used - len(contexts))
    seconds = times[0, :used] * 60.0 + times[1, :used]
    return tuple(
        sorted(
            (Event(labels[k].strip(), contexts[k].strip(), float(seconds[k])) for k in range(used)),
            key=lambda e: e.time,
        )
    )


def read_c3d(path: str | os.PathLike[str]) -> Recording:
    """Read a C3D file's markers (in metres), rate, first frame and events.

    Reading goes through `ezc3d <https://github.com/pyomeca/ezc3d>`_.  The file
    is untrusted: its header is checked against the file size before ezc3d
    reads it, and the frames ezc3d returns against the header's count (ezc3d
    1.7.2 reads a 3 MB file cut at 40 kB as 13 frames without complaint).
    Any failure is a :class:`ValueError` naming the file.

    * Units: ``POINT:UNITS`` (mm, cm or m) converted to metres.
    * Missing samples: a negative residual (ezc3d gives NaN there), NaN, or
      exactly (0, 0, 0) become NaN; :attr:`Recording.missing` counts them.
    * Points listed in ``POINT:ANGLES``/``FORCES``/``MOMENTS``/``POWERS``
      and the ``POINT:TYPE_GROUPS`` Vicon writes (e.g. ``USERMOS``)
      (e.g. Plug-in-Gait's ``RKneeAngles``) are not markers: they go to
      :attr:`Recording.outputs` unconverted.
    * Events: the EVENT group (label, context, time in seconds).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Recording

    Examples
    --------
    >>> rec = read_c3d("tests/data/real/treadmill_events.c3d")  # doctest: +SKIP
    >>> rec.rate, rec.first_frame, rec.events[0]                 # doctest: +SKIP
    (100.0, 45, Event(label='Foot Strike', context='Right', time=0.5))
    """
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{p}: is a folder, not a C3D file; give the .c3d file inside it")
    if not p.is_file():
        raise ValueError(f"{p}: no such file")
    layout = _check_header(p)
    header_frames = None if layout is None else layout.n_frames
    try:
        if layout is not None and layout.scale < 0:
            c3d: Mapping = _read_float_c3d(p, layout)
        else:
            import ezc3d

            c3d = ezc3d.c3d(str(p))
    except C3DError:
        raise
    except Exception as exc:  # noqa: BLE001 - ezc3d raises RuntimeError/IndexError/... on bad files
        raise C3DError(f"{p}: cannot read as C3D ({type(exc).__name__}: {exc})") from None
    try:
        return _from_ezc3d(c3d, p, header_frames)
    except C3DError as exc:
        msg = str(exc)
        raise C3DError(msg if msg.startswith(str(p)) else f"{p}: {msg}") from None
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        raise C3DError(f"{p}: inconsistent C3D parameters ({type(exc).__name__}: {exc})") from None


_DTYPES = {-1: "u1", 1: "<i1", 2: "<i2", 4: "<f4"}


def _param_value(ptype: int, dims: tuple[int, ...], data: bytes) -> Any:
    """One parameter's value as ezc3d gives it: strings as a list, numbers as an array in the stated shape."""
    if ptype == -1:
        width = dims[0] if dims else 1
        count = int(np.prod(dims[1:], dtype=np.int64)) if len(dims) > 1 else 1
        if count == 0 or dims == (0,):
            return []  # as ezc3d: an empty 1-D text is no string, not one empty string
        # bytes that are not UTF-8 decode as surrogates, as in ezc3d's bindings: the label checks then
        # refuse them as non-printable, naming the point
        return [data[k * width : (k + 1) * width].decode("utf-8", "surrogateescape").rstrip(" ") for k in range(count)]
    values = np.frombuffer(data, dtype=_DTYPES[ptype])
    values = values.astype(np.float64 if ptype == 4 else np.int64)
    return values.reshape(dims, order="F") if len(dims) > 1 else values


def _read_float_c3d(path: Path, layout: _Layout) -> dict[str, Any]:
    """Points and parameters of a checked Intel-order float C3D, in ezc3d's layout, with numpy.

    ezc3d builds a C++ object per frame and per point: about 7 ms for a 5 s,
    21-marker trial, 40 % of ``mocapfda curves`` per file.  The header and
    every parameter have already been walked and checked by
    :func:`_check_header` (counts, offsets, sizes, rates, scale, data start,
    file size), so what is left is one ``np.fromfile`` and a reshape.
    Integer (scaled) data and other byte orders still go through ezc3d.
    ``tests/test_io.py`` checks this reader against ezc3d on every C3D file held.
    """
    words = 4 * layout.n_points + layout.n_analog
    raw = np.fromfile(path, dtype="<f4", count=words * layout.n_frames, offset=512 * (layout.data_start - 1)).reshape(
        layout.n_frames, words
    )
    pts = raw[:, : 4 * layout.n_points].reshape(layout.n_frames, layout.n_points, 4)
    points = np.transpose(pts[..., :3], (2, 1, 0)).astype(np.float64)  # (3, n_points, n_frames), as ezc3d
    points[:, np.transpose(pts[..., 3]) < 0] = np.nan  # a negative residual word: no sample (C3D format)
    params: dict[str, dict[str, Any]] = {}
    for group, name, ptype, dims, data in layout.entries:
        params.setdefault(group, {})[name] = {"type": ptype, "value": _param_value(ptype, dims, data)}
    header = {"points": {"first_frame": layout.first_frame - 1, "frame_rate": layout.rate}}
    return {"parameters": params, "header": header, "data": {"points": points}}


def _from_ezc3d(c3d: Mapping, p: Path, header_frames: int | None) -> Recording:
    params = c3d["parameters"]
    header = c3d["header"]["points"]
    points = np.asarray(c3d["data"]["points"], dtype=np.float64)
    labels = [str(s).strip() for s in _param(params, "POINT", "LABELS", [])]
    more = _param(params, "POINT", "LABELS2", None)
    if more is not None:
        labels += [str(s).strip() for s in more]
    n_frames = points.shape[2] if points.ndim == 3 else 0
    expected = header_frames
    frames_param = _param(params, "POINT", "FRAMES", None)
    if frames_param is not None:
        fp = int(np.asarray(frames_param, dtype=np.float64).ravel()[0])
        if fp > 0 and (expected is None or fp > expected):
            expected = fp  # > 65535 frames: the 16-bit header word overflows
    if expected is not None and n_frames != expected:
        raise C3DError(
            f"truncated or corrupted C3D file: {n_frames} frames were read but the file announces {expected}; "
            "copy it again from the source"
        )
    if n_frames < 2:
        raise C3DError(f"holds {n_frames} frame(s); need at least 2")
    n_points = points.shape[1]
    if len(labels) < n_points:
        labels += [f"point{k + 1}" for k in range(len(labels), n_points)]
    _check_labels(labels[:n_points])
    rate = float(np.asarray(_param(params, "POINT", "RATE", [header["frame_rate"]])).ravel()[0])
    raw_units = str(next(iter(_param(params, "POINT", "UNITS", ["mm"]) or ["mm"])))
    units = raw_units.strip() or "mm"
    scale = unit_scale(raw_units.rstrip("\x00 ") or "mm", str(p), hint="POINT:UNITS is damaged; export the file again")
    outputs_names: set[str] = set()
    # Vicon lists its point type groups in POINT:TYPE_GROUPS as (group, singular) pairs
    type_groups = [str(g).strip() for g in (_param(params, "POINT", "TYPE_GROUPS", None) or [])][::2]
    for group in set(_OUTPUT_GROUPS) | {g for g in type_groups if g and g != "MODELED_MARKERS"}:
        names = _param(params, "POINT", group, None)
        if names:
            outputs_names.update(str(s).strip() for s in names)
    known = set(labels[:n_points])
    for group in (*_OUTPUT_GROUPS, "MODELED_MARKERS"):  # lists of point labels (USERMO0.. hold descriptions)
        stray = [
            n for n in (str(s).strip() for s in (_param(params, "POINT", group, None) or [])) if n and n not in known
        ]
        if stray:
            # a damaged label (or list) would turn a model output into a "marker", or the reverse
            raise C3DError(
                f"POINT:{group} lists {stray[0]!r}, which no point is labelled (POINT:LABELS or POINT:{group} is "
                "damaged); copy the file again from the source"
            )
    xyz = np.moveaxis(points[:3], 0, -1)  # (n_points, n_frames, 3)
    if np.isinf(xyz).any():
        raise C3DError("corrupted C3D file: infinite point coordinates")
    is_output = np.array([labels[k] in outputs_names for k in range(n_points)], dtype=bool)
    outputs = {labels[k]: xyz[k].copy() for k in np.flatnonzero(is_output)}
    which = np.flatnonzero(~is_output)
    if not which.size:
        raise C3DError("holds no marker trajectories")
    # all markers at once, one (n_markers, n_frames, 3) array (each marker a view of it): mark_missing's rule
    # (a NaN coordinate or exactly (0, 0, 0) is no sample), then the unit
    stack = xyz[which] * scale
    stack[np.isnan(stack).any(axis=-1) | (stack == 0.0).all(axis=-1)] = np.nan
    names = [labels[k] for k in which]
    markers = dict(zip(names, stack))
    first = int(header["first_frame"]) + 1  # ezc3d reports the header's 1-based frame number minus one
    events = _events(params)
    start, end = (first - 1) / rate, (first - 1 + n_frames) / rate
    odd = [e for e in events if not (e.label.isprintable() and e.context.isprintable())]
    if odd:
        raise C3DError(
            f"EVENT:LABELS/CONTEXTS: event {odd[0].label!r} ({odd[0].context!r}) holds non-printable characters "
            "(a damaged file?); copy the file again, or rename the event and export again"
        )
    late = [e for e in events if not (start - 1.0 <= e.time <= end + 1.0)]
    if late:
        raise C3DError(
            f"EVENT:TIMES: event {late[0].label!r} ({late[0].context}) at {late[0].time:g} s lies outside the "
            f"recording ({start:g}-{end:g} s), so the EVENT group is corrupted; delete the event or export again"
        )
    try:
        jumps = plausible_stack(stack, names, rate, str(p), units, declared="POINT:UNITS")
    except ValueError as exc:
        raise C3DError(str(exc)) from None
    rec = Recording(
        markers,
        rate=rate,
        first_frame=first,
        events=events,
        source=str(p),
        units=units,
        outputs=outputs,
        meta={
            "format": "c3d",
            "header_frames": expected,
            "processing": _processing(params),
            **({"jumps": jumps} if jumps else {}),
        },
    )
    return rec


def _check_labels(labels: Sequence[str]) -> None:
    """Every point label printable, not blank and used once: a name is how the model finds a marker."""
    for k, name in enumerate(labels):
        if not name:
            raise C3DError(
                f"POINT:LABELS: point {k + 1} has a blank label; name it in the capture software "
                "(or delete the point) and export again"
            )
        if not name.isprintable():
            raise C3DError(
                f"POINT:LABELS: point {k + 1}'s label {name!r} holds non-printable characters (a damaged file?); "
                "copy the file again, or rename the point and export again"
            )
    seen: dict[str, int] = {}
    for k, name in enumerate(labels):
        if name in seen:
            raise C3DError(
                f"POINT:LABELS: points {seen[name] + 1} and {k + 1} are both labelled {name!r}, so which "
                "trajectory is the marker is unclear; rename one in the capture software and export again"
            )
        seen[name] = k


def _processing(params: Mapping) -> dict[str, float]:
    """The PROCESSING group's numeric scalars (Vicon's subject measurements: ``LLegLength``, ``RKneeWidth``, ... mm)."""
    group = params.get("PROCESSING") if isinstance(params, Mapping) else None
    out: dict[str, float] = {}
    if not isinstance(group, Mapping):
        return out
    for name, entry in group.items():
        if name.startswith("__") or not isinstance(entry, Mapping):
            continue
        try:
            value = np.asarray(entry.get("value"), dtype=np.float64).ravel()
        except (TypeError, ValueError):
            continue  # text parameters (a model name, say) are not measurements
        if value.size == 1 and np.isfinite(value[0]):
            out[str(name).strip()] = float(value[0])
    return out


def write_c3d(
    path: str | os.PathLike[str],
    markers: Mapping[str, NDArray[np.float64]],
    rate: float,
    *,
    units: str = "mm",
    events: Sequence[Event | tuple[str, str, float]] = (),
    first_frame: int = 1,
) -> Path:
    """Write marker trajectories (metres) to a C3D file with ezc3d.

    NaN samples are written as missing (negative residual), so they read back
    as NaN.  The file is written to a temporary name in the same folder and
    renamed when complete.

    Parameters
    ----------
    path : str or path-like
    markers : dict of str to ndarray, shape (n_frames, 3)
        Positions in metres.
    rate : float
        Sampling rate (Hz).
    units : {"mm", "m"}
        Units stored in the file (converted from metres).
    events : sequence of Event or (label, context, time)
    first_frame : int
        1-based number of the first frame.

    Returns
    -------
    Path
    """
    import ezc3d

    names = list(markers)
    data = np.stack([np.asarray(markers[n], dtype=np.float64) for n in names])  # (n_points, n_frames, 3)
    scale = unit_scale(units, "write_c3d", hint="pass units='mm', 'cm' or 'm'")
    n_frames = data.shape[1]
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [float(rate)]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(names)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = [units]
    pts = np.ones((4, len(names), n_frames))
    pts[:3] = np.moveaxis(data / scale, -1, 0)
    c3d["data"]["points"] = pts
    residuals = np.zeros((1, len(names), n_frames))
    residuals[0][np.isnan(data[..., 0])] = -1.0
    c3d["data"]["meta_points"] = {"residuals": residuals}
    if first_frame != 1:
        c3d["header"]["points"]["first_frame"] = int(first_frame) - 1
    for e in events:
        label, context, t = e
        c3d.add_event(time=[0, float(t)], context=str(context), label=str(label))
    out = Path(path)
    tmp = out.with_name(f".{out.stem}.part{os.getpid()}.c3d")  # ezc3d appends .c3d otherwise
    try:
        c3d.write(str(tmp))
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    from mocapfda.io._outputs import replace_when_done  # a command's outputs are renamed into place together

    return replace_when_done(tmp, out)
