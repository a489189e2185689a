"""Text exports: OpenSim TRC files and wide CSV tables (including Vicon Nexus CSV exports)."""

from __future__ import annotations

import csv
import io
import os
import re
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from mocapfda.io._recording import Recording, check_plausible, mark_missing, unit_scale

__all__ = ["read_csv", "read_trc", "write_trc"]


def _read_text(p: Path) -> str:
    if p.is_dir():
        raise ValueError(f"{p}: is a folder, not a file; give the recording file inside it")
    if not p.is_file():
        raise ValueError(f"{p}: no such file")
    raw = p.read_bytes()
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        if raw[:2] in (b"\xff\xfe", b"\xfe\xff"):
            raise ValueError(f"{p}: is UTF-16 text; save it as UTF-8 (e.g. 'CSV UTF-8' in a spreadsheet)") from None
        if raw[:4] and raw[1:2] == b"\x50" and b"\x00" in raw[:512]:
            raise ValueError(f"{p}: is a binary file (a C3D file?), not text; give it a .c3d name") from None
        if b"\x00" in raw[:4096]:
            raise ValueError(f"{p}: is a binary file, not text; export the recording as TRC, CSV or C3D") from None
        raise ValueError(
            f"{p}: byte {exc.start} is not UTF-8 (Latin-1 or another 8-bit encoding?); save the file as UTF-8"
        ) from None


def _checked(recording: Recording, declared: str) -> Recording:
    """The recording after the plausibility checks every reader shares (units against body size, jumps)."""
    jumps = check_plausible(recording.markers, recording.rate, recording.source, recording.units, declared=declared)
    if jumps:
        meta = dict(recording.meta)
        meta["jumps"] = jumps
        return recording.with_markers(recording.markers, meta=meta)
    return recording


def _no_duplicates(names: list[str], p: Path, where: str, what: str = "marker") -> None:
    seen: set[str] = set()
    dup = [n for n in names if n in seen or seen.add(n)]  # type: ignore[func-returns-value]
    if dup:
        raise ValueError(
            f"{p}: {where}: {what} {sorted(set(dup))[:5]} appear(s) more than once, so which data belong to the "
            f"name is unclear; rename or delete the copies"
        )


def _numbers(rows: list[list[str]], p: Path, first_line: int, what: str, width: int) -> NDArray[np.float64]:
    """Float array of rows of ``width`` fields; empty cells are NaN.

    A row of another length (extra fields that are all empty are allowed) or a
    text cell is a ValueError naming the line (and column).
    """
    fixed = []
    for i, row in enumerate(rows):
        if len(row) > width and all(c.strip() == "" for c in row[width:]):
            row = row[:width]
        if len(row) != width:
            raise ValueError(
                f"{p}: line {first_line + i}: ragged row ({len(row)} fields where the {what} has {width}); "
                "the file is truncated or was edited by hand"
            )
        fixed.append(row)
    cells = np.array(fixed, dtype=object).reshape(len(fixed), width)
    stripped = np.char.strip(cells.astype(str))
    stripped[stripped == ""] = "nan"
    try:
        out = stripped.astype(np.float64)
    except ValueError:
        for i, row in enumerate(stripped):  # find the offending cell for the message
            for j, cell in enumerate(row):
                try:
                    float(cell)
                except ValueError:
                    raise ValueError(
                        f"{p}: line {first_line + i}, column {j + 1}: {str(cell)!r} is not a number; fix or remove that row"
                    ) from None
        raise
    if np.isinf(out).any():
        i, j = np.argwhere(np.isinf(out))[0]
        raise ValueError(f"{p}: line {first_line + i}, column {j + 1}: infinite value")
    return out


def _trim(rows: list[list[str]]) -> list[list[str]]:
    """Drop trailing empty fields (trailing tabs/commas) and blank lines."""
    out = []
    for row in rows:
        while row and row[-1].strip() == "":
            row = row[:-1]
        out.append(row)
    while out and not out[-1]:
        out.pop()
    return out


# ---------------------------------------------------------------- TRC


def read_trc(path: str | os.PathLike[str]) -> Recording:
    """Read an OpenSim TRC marker file (tab-separated, ``PathFileType 4``).

    Layout: a header line, a line of names (``DataRate CameraRate NumFrames
    NumMarkers Units ...``) and their values, the marker names (each over
    three columns after ``Frame#`` and ``Time``), the ``X1 Y1 Z1 ...`` line,
    then one row per frame.  Units (mm, cm or m) are converted to metres;
    empty cells and exact (0, 0, 0) are missing.  OpenSim's axes are Y up:
    use :func:`~mocapfda.io.to_lab_axes` (``up="y"``) or the model's ``[lab]``.

    A row with a different number of fields (ragged), a text cell where a
    number belongs, or a frame count that disagrees with ``NumFrames`` is a
    :class:`ValueError` naming the line.
    """
    p = Path(path)
    text = _read_text(p)
    lines = text.splitlines()
    if not lines or not lines[0].startswith("PathFileType"):
        raise ValueError(f"{p}: not an OpenSim TRC file (the first line must start with 'PathFileType')")
    if len(lines) < 5:
        raise ValueError(
            f"{p}: the TRC header stops at line {len(lines)} of 5; the export stopped early, export it again"
        )
    keys = lines[1].split("\t")
    vals = lines[2].split("\t")
    if len(vals) < len(keys):
        raise ValueError(f"{p}: line 3: the header values do not match the names on line 2")
    head = {k.strip(): v.strip() for k, v in zip(keys, vals)}
    try:
        rate = float(head.get("DataRate", head.get("CameraRate", "")))
        n_frames = int(float(head["NumFrames"]))
        n_markers = int(float(head["NumMarkers"]))
    except (KeyError, ValueError):
        raise ValueError(f"{p}: lines 2-3: DataRate, NumFrames and NumMarkers must be numbers") from None
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"{p}: line 3: DataRate {rate!r} must be a positive number of Hz; fix the header")
    units = head.get("Units", "")
    scale = unit_scale(units, str(p), hint="fix the Units field on line 3")
    names_row = lines[3].split("\t")
    if len(names_row) < 2 or names_row[0].strip() != "Frame#":
        raise ValueError(f"{p}: line 4 must start with 'Frame#' and 'Time' then the marker names")
    names = [n.strip() for n in names_row[2:] if n.strip()]
    if len(names) != n_markers:
        raise ValueError(f"{p}: line 4 names {len(names)} markers but NumMarkers says {n_markers}")
    _no_duplicates(names, p, "line 4")
    # a frame row always starts with Frame# and Time, so blank lines are only padding
    body = [ln.split("\t") for ln in lines[5:] if ln.strip()]
    if not body:
        raise ValueError(
            f"{p}: a TRC header and no frame rows (NumFrames says {n_frames}); the export stopped early, export it again"
        )
    data = _numbers(body, p, 6, "header (Frame#, Time, 3 per marker)", 2 + 3 * n_markers)
    if data.shape[0] != n_frames:
        raise ValueError(f"{p}: {data.shape[0]} frame rows but NumFrames says {n_frames}; the file is truncated")
    if n_frames < 2:
        raise ValueError(f"{p}: holds {n_frames} frame(s); need at least 2")
    jumps = np.flatnonzero(np.isfinite(np.diff(data[:, 0])) & (np.diff(data[:, 0]) != 1))
    if jumps.size:
        k = int(jumps[0])
        raise ValueError(
            f"{p}: line {7 + k}: Frame# {data[k + 1, 0]:g} follows {data[k, 0]:g}; rows are missing, out of order "
            "or damaged: export the file again"
        )
    steps = np.diff(data[:, 1]) * rate  # the Time column, in frames at DataRate: 1 each
    off = np.flatnonzero(np.isfinite(steps) & (np.abs(steps - 1.0) > 0.01))
    if off.size:
        k = int(off[0])
        raise ValueError(
            f"{p}: line {7 + k}: Time goes from {data[k, 1]:g} to {data[k + 1, 1]:g} s, not one frame at DataRate "
            f"{rate:g} Hz; the DataRate (line 3) or the Time column is wrong: fix it or export the file again"
        )
    markers = {name: mark_missing(data[:, 2 + 3 * k : 5 + 3 * k]) * scale for k, name in enumerate(names)}
    first = int(data[0, 0]) if np.isfinite(data[0, 0]) else 1
    rec = Recording(markers, rate=rate, first_frame=first, source=str(p), units=units, meta={"format": "trc"})
    return _checked(rec, "Units")


def write_trc(
    path: str | os.PathLike[str], markers: dict[str, NDArray[np.float64]], rate: float, *, units: str = "mm"
) -> Path:
    """Write markers (metres) as an OpenSim TRC file; NaN samples are written as empty cells."""
    scale = unit_scale(units, "write_trc", hint="pass units='mm', 'cm' or 'm'")
    names = list(markers)
    n = next(iter(markers.values())).shape[0]
    out = io.StringIO()
    out.write(f"PathFileType\t4\t(X/Y/Z)\t{Path(path).name}\n")
    out.write("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n")
    out.write(f"{rate:g}\t{rate:g}\t{n}\t{len(names)}\t{units}\t{rate:g}\t1\t{n}\n")
    out.write("Frame#\tTime\t" + "\t\t\t".join(names) + "\t\t\n")
    out.write("\t\t" + "\t".join(f"X{k + 1}\tY{k + 1}\tZ{k + 1}" for k in range(len(names))) + "\n")
    for i in range(n):
        cells = [str(i + 1), repr(i / rate)]
        for name in names:
            cells += ["" if np.isnan(v) else repr(float(v) / scale) for v in markers[name][i]]
        out.write("\t".join(cells) + "\n")
    Path(path).write_text(out.getvalue())
    return Path(path)


# ---------------------------------------------------------------- CSV

# RHEE_X, RHEE.x, RHEE X, RHEE:X, RHEE-x  (the coordinate letter last, after one separator)
_COORD = re.compile(r"^(?P<name>.+?)[_.: -](?P<axis>[xyzXYZ])$")


def read_csv(
    path: str | os.PathLike[str],
    *,
    rate: float | None = None,
    units: str | None = None,
    delimiter: str | None = None,
) -> Recording:
    """Read markers from a CSV table: a wide table, or a Vicon Nexus export's ``Trajectories`` block.

    Wide tables have a header row and one column per marker coordinate, named
    ``<marker><sep><axis>`` with ``<sep>`` one of ``_ . : - `` (space) and the
    axis letter ``x``, ``y`` or ``z`` in either case: ``RHEE_X``, ``RHEE.x``,
    ``RHEE X``, ``RHEE:X`` all work.  A ``time`` (or ``Time``, ``time_s``)
    column gives the rate when ``rate`` is not given; ``frame``/``Frame``
    columns are ignored; any other column is an error (say what it is).

    Vicon Nexus CSV exports (a ``Devices`` block, then ``Trajectories``, the
    rate, ``Subject:Marker`` labels over three columns, ``Frame, Sub Frame, X,
    Y, Z, ...``, a units row) are recognised by their ``Trajectories`` line;
    the subject prefix is dropped from the names, rate and units come from the
    file.

    Parameters
    ----------
    path : str or path-like
    rate : float, optional
        Sampling rate (Hz) of a wide table without a time column.
    units : {"mm", "cm", "m"}, optional
        Units of a wide table; required there (a wide CSV does not say).
    delimiter : str, optional
        Field separator (default: sniffed from the header, comma or tab or ``;``).

    Returns
    -------
    Recording
    """
    p = Path(path)
    text = _read_text(p)
    lines = text.splitlines()
    for k, line in enumerate(lines[:200000]):
        if line.strip().split(",")[0].strip() == "Trajectories":
            rec = _read_nexus(p, lines, k)
            # a Nexus export says its rate and units: a different one passed in is a conflict, not a choice
            if units is not None and unit_scale(units, str(p), hint="pass units='mm', 'cm' or 'm'") != unit_scale(
                rec.units, str(p)
            ):
                raise ValueError(
                    f"{p}: units={units!r}, but this Vicon Nexus export says {rec.units!r}; drop units= (or --units)"
                )
            if rate is not None and abs(float(rate) - rec.rate) > 1e-6 * rec.rate:
                raise ValueError(
                    f"{p}: rate={rate:g}, but this Vicon Nexus export says {rec.rate:g} Hz; drop rate= (or --rate)"
                )
            return rec
    while lines and not lines[0].strip():
        lines = lines[1:]  # leading blank lines: the header is the first line with text
    if not lines:
        raise ValueError(f"{p}: empty file (or only blank lines); give a table with a header row and data rows")
    if delimiter is None:
        first = lines[0]
        delimiter = max([",", "\t", ";"], key=first.count)
    rows = list(csv.reader(lines, delimiter=delimiter))
    header = [h.strip() for h in _trim([rows[0]])[0]]
    time_col = None
    coords: dict[str, dict[str, int]] = {}
    for j, h in enumerate(header):
        low = h.lower()
        if low in ("time", "time_s", "time (s)", "t"):
            time_col = j
            continue
        if low in ("frame", "frame#", "frames", "sub frame", "subframe"):
            continue
        m = _COORD.match(h)
        if not m:
            raise ValueError(
                f"{p}: column {j + 1} ({h!r}) is neither time, frame nor a marker coordinate; "
                "name coordinates like RHEE_X, RHEE.x or 'RHEE X' (or drop the column)"
            )
        axes_of = coords.setdefault(m["name"].strip(), {})
        if m["axis"].lower() in axes_of:
            raise ValueError(
                f"{p}: columns {axes_of[m['axis'].lower()] + 1} and {j + 1} are both {m['name'].strip()!r} "
                f"{m['axis'].lower()}, so which data are the marker's is unclear; rename or delete one"
            )
        axes_of[m["axis"].lower()] = j
    incomplete = [n for n, axes in coords.items() if set(axes) != {"x", "y", "z"}]
    if incomplete:
        raise ValueError(f"{p}: marker(s) {incomplete[:5]} lack an x, y or z column")
    if not coords:
        raise ValueError(f"{p}: no marker columns found in the header {header[:6]}")
    if units is None:
        raise ValueError(f"{p}: a wide CSV table does not say its units; pass units='mm' (or 'm', 'cm')")
    scale = unit_scale(units, str(p), hint="pass units='mm', 'cm' or 'm'")
    body = [r for r in rows[1:] if r]
    data = _numbers(body, p, 2, "header", len(header))
    if data.shape[0] < 2:
        raise ValueError(f"{p}: holds {data.shape[0]} data row(s); need at least 2")
    if time_col is not None:
        dt = np.diff(data[:, time_col])
        even = bool(np.isfinite(dt).all() and (dt > 0).all()) and np.ptp(dt) <= 1e-3 * dt.mean()
        if rate is None:
            if not even:
                raise ValueError(f"{p}: the time column is not evenly spaced and increasing; pass rate= (Hz)")
            rate = 1.0 / float(dt.mean())
            if rate < 1.0:  # a time column in milliseconds (steps of 10 at 100 Hz) read as seconds
                raise ValueError(
                    f"{p}: the time column steps by {dt.mean():g}, a rate of {rate:.3g} Hz if it is in seconds; "
                    f"if it is in milliseconds, pass rate={1000.0 / dt.mean():g} (Hz) or convert the column to seconds"
                )
        elif not even:
            bad = np.flatnonzero(~(np.isfinite(dt) & (np.abs(dt - np.median(dt)) <= 1e-3 * abs(np.median(dt)))))
            raise ValueError(
                f"{p}: line {int(bad[0]) + 3}: the time column steps by {dt[bad[0]]:g} s where the others step by "
                f"{np.median(dt):g} s (rows missing or damaged), so rate={rate:g} cannot place the rows; "
                "fix the rows (or drop the time column)"
            )
        elif abs(float(rate) * float(dt.mean()) - 1.0) > 0.01:
            raise ValueError(
                f"{p}: rate={rate:g} Hz but the time column steps by {dt.mean():g} s ({1.0 / dt.mean():.4g} Hz); "
                "pass the rate the time column shows (or drop rate= to take it from the column)"
            )
    if rate is None:
        raise ValueError(f"{p}: no time column; pass rate= (Hz)")
    markers = {n: mark_missing(data[:, [a["x"], a["y"], a["z"]]]) * scale for n, a in coords.items()}
    rec = Recording(markers, rate=float(rate), source=str(p), units=units, meta={"format": "csv"})
    return _checked(rec, "units=")


def _read_nexus(p: Path, lines: list[str], k: int) -> Recording:
    """The ``Trajectories`` block of a Vicon Nexus CSV export starting at line index ``k``."""
    try:
        rate = float(lines[k + 1].split(",")[0])
    except (IndexError, ValueError):
        raise ValueError(f"{p}: line {k + 2}: the Trajectories block must give its rate (Hz)") from None
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"{p}: line {k + 2}: the Trajectories rate {rate:g} Hz must be positive; fix that line")
    if len(lines) < k + 6:
        raise ValueError(f"{p}: the Trajectories block is truncated (no data rows)")
    labels = next(csv.reader([lines[k + 2]]))
    axes = next(csv.reader([lines[k + 3]]))
    units_row = next(csv.reader([lines[k + 4]]))
    names: list[tuple[str, int]] = []
    subjects: set[str] = set()
    for j, lab in enumerate(labels):
        lab = lab.strip()
        if lab:
            if [a.strip().upper() for a in axes[j : j + 3]] != ["X", "Y", "Z"]:
                raise ValueError(f"{p}: line {k + 4}: marker {lab!r} is not followed by X, Y, Z columns")
            names.append((lab.split(":")[-1].strip(), j))
            subjects.add(lab.rsplit(":", 1)[0].strip() if ":" in lab else "")
    if not names:
        raise ValueError(f"{p}: line {k + 3}: no marker labels in the Trajectories block")
    if len(subjects) > 1:
        raise ValueError(
            f"{p}: line {k + 3}: the Trajectories block holds the markers of {len(subjects)} subjects "
            f"({', '.join(sorted(repr(x) for x in subjects)[:4])}); export one subject per file"
        )
    _no_duplicates([n for n, _ in names], p, f"line {k + 3}")
    unit_set = {u.strip() for u in units_row[names[0][1] :] if u.strip()}
    if len(unit_set) != 1:
        raise ValueError(f"{p}: line {k + 5}: mixed or missing units {sorted(unit_set)}")
    units = unit_set.pop()
    scale = unit_scale(units, str(p), hint=f"fix the units row (line {k + 5})")
    rows = []
    end = k + 5
    for ln in lines[k + 5 :]:
        if not ln.strip() or not ln.strip(",").strip():
            break  # a blank line ends the block (another block may follow)
        rows.append(ln)
        end += 1
    body = list(csv.reader(rows))
    width = len(axes)
    data = _numbers(body, p, k + 6, "axis row", width)
    if data.shape[0] < 2:
        raise ValueError(f"{p}: the Trajectories block holds {data.shape[0]} frame(s); need at least 2")
    frames = data[:, 0]
    if np.isfinite(frames).all() and (np.diff(frames) != 1).any():
        at = int(np.flatnonzero(np.diff(frames) != 1)[0])
        raise ValueError(
            f"{p}: line {k + 7 + at}: frame {frames[at + 1]:g} follows frame {frames[at]:g}; rows are missing or "
            "out of order, export the trial again"
        )
    last_other = _last_frame_of_other_blocks(lines, k)
    if last_other is not None and np.isfinite(frames[-1]) and frames[-1] < last_other:
        raise ValueError(
            f"{p}: the Trajectories block ends at frame {frames[-1]:g} but the file's other blocks run to frame "
            f"{last_other}: the file was cut short; copy or export it again"
        )
    markers = {name: mark_missing(data[:, j : j + 3]) * scale for name, j in names}
    first = int(data[0, 0]) if np.isfinite(data[0, 0]) else 1
    rec = Recording(markers, rate=rate, first_frame=first, source=str(p), units=units, meta={"format": "nexus-csv"})
    return _checked(rec, "the units row")


def _last_frame_of_other_blocks(lines: list[str], traj: int) -> int | None:
    """The last frame number of the blocks (Devices, Model Outputs, ...) before the Trajectories one.

    Nexus writes every block over the same frames; the last row of a block is
    the line before the blank line that ends it (or before the next block's name).
    """
    last = None
    for i in range(traj - 1, 0, -1):
        ln = lines[i].strip().strip(",").strip()
        if not ln:
            continue
        first = lines[i].split(",", 1)[0].strip()
        if first.isdigit():
            last = int(first)
            break
        return None  # no data row right before the Trajectories block
    return last
