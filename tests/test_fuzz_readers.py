"""Seeded byte flips of real C3D files and of TRC/CSV files: no crash, and no silent change (issue 28).

Each mutation changes one byte of a file, chosen by a seeded generator, and reads the result. The
outcome must be one of:

* refused: a ``ValueError``/``TypeError`` (a crash of ezc3d, caught by :class:`~mocapfda.io.IsolatedReader`,
  counts as a failure of the checks, not as a refusal);
* unchanged: the same recording as the original file (markers NaN-aware equal, rate, first frame,
  events, units, outputs);
* a *plausible* change, one no check can tell from a real recording, because the file format has no
  checksum. Precisely, every difference from the original is one of:

  - sample values (markers or outputs, a residual making a sample missing) at the one frame whose
    bytes hold the flipped byte: a flip in the data section is a different measurement of that frame;
  - a marker's or output's name, when the new name is printable, not blank and unique (a renamed marker);
  - an event's label or context (printable), or its time, inside the recording;
  - nothing else: a change of rate, units, frame count, the set of markers, or of samples at other
    frames than the flipped one is a silent change, and fails the test.

Text files (TRC, CSV) follow the same rule, a frame being a data row.
"""

from __future__ import annotations

import struct
import warnings
from pathlib import Path

import numpy as np
import pytest

from mocapfda._seeds import as_generator
from mocapfda.io import IsolatedReader, Recording, read_c3d, write_trc
from mocapfda.io._recording import ImplausibleMotionWarning

HERE = Path(__file__).parent
# the real C3D files with marker trajectories (the force-plate-only files are io._forceplates' to read)
REAL = [HERE / "data" / "real" / n for n in ("treadmill_events.c3d", "vicon_CMJ_kinem_kinet_emg.c3d")]
N_C3D = 120  # mutations per real C3D file
N_TEXT = 100  # per text file


def _same(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per frame: True where two (n_frames, 3) arrays agree (NaN equal to NaN)."""
    return ((a == b) | (np.isnan(a) & np.isnan(b))).all(axis=-1)


def _printable_unique(names: tuple[str, ...]) -> bool:
    return all(n.strip() and n.isprintable() for n in names) and len(set(names)) == len(names)


def _differences(orig: Recording, got: Recording, frame: int | None) -> list[str]:
    """What differs beyond a plausible change (empty: unchanged or plausible); ``frame``: the flipped frame."""
    bad = []
    if got.rate != orig.rate:
        bad.append(f"rate {orig.rate} -> {got.rate}")
    if got.units != orig.units:
        bad.append(f"units {orig.units!r} -> {got.units!r}")
    if got.n_frames != orig.n_frames:
        bad.append(f"frames {orig.n_frames} -> {got.n_frames}")
    if got.first_frame != orig.first_frame:
        bad.append(f"first frame {orig.first_frame} -> {got.first_frame}")
    for kind in ("markers", "outputs"):
        a, b = getattr(orig, kind), getattr(got, kind)
        if len(a) != len(b):
            bad.append(f"{len(a)} -> {len(b)} {kind}")
            continue
        if list(a) != list(b) and not _printable_unique(tuple(b)):
            bad.append(f"{kind} renamed to unprintable, blank or duplicate names")
        if bad:
            continue
        for (na, xa), (nb, xb) in zip(a.items(), b.items()):
            changed = np.flatnonzero(~_same(xa, xb))
            if changed.size and not (frame is not None and set(changed.tolist()) == {frame}):
                bad.append(f"{kind[:-1]} {na!r} changed at frames {changed[:5].tolist()} (flipped frame {frame})")
    if len(got.events) != len(orig.events):
        bad.append(f"{len(orig.events)} -> {len(got.events)} events")
    else:
        end = got.start_time + got.n_frames / got.rate
        for e in got.events:
            if not (e.label.isprintable() and e.context.isprintable() and got.start_time - 1 <= e.time <= end + 1):
                bad.append(f"event {e} unprintable or outside the recording")
    return bad


def _c3d_layout(raw: bytes) -> tuple[int, int, int]:
    """(data start byte, bytes per frame, frame count) from the header of an Intel float C3D."""
    n_points, n_analog, first, last = struct.unpack("<4H", raw[2:10])
    (data_start,) = struct.unpack("<H", raw[16:18])
    return 512 * (data_start - 1), 4 * (4 * n_points + n_analog), last - first + 1


def _flip(raw: bytes, at: int, rng: np.random.Generator) -> bytes:
    out = bytearray(raw)
    out[at] ^= 1 << int(rng.integers(8))  # one bit: what a damaged disk or transfer does
    return bytes(out)


@pytest.fixture(scope="module")
def reader():
    with IsolatedReader(timeout_s=60) as r:
        yield r


@pytest.mark.parametrize("path", REAL, ids=[p.name for p in REAL])
def test_c3d_byte_flips_refused_or_plausible(path, tmp_path, reader):
    raw = path.read_bytes()
    orig = read_c3d(path)
    data_at, per_frame, n_frames = _c3d_layout(raw)
    rng = as_generator(28 + REAL.index(path))
    outcomes = {"refused": 0, "unchanged": 0, "plausible": 0}
    silent, crashes = [], []
    target = tmp_path / path.name
    for k in range(N_C3D):
        # a third in the data; a sixth in the header's 12 words (counts, scale, data start, rate); the rest
        # in the parameter section, where the structure is
        if k % 3 == 0:
            at = int(rng.integers(data_at, data_at + per_frame * n_frames))
        elif k % 6 == 1:
            at = int(rng.integers(24))
        else:
            at = int(rng.integers(512, data_at))
        target.write_bytes(_flip(raw, at, rng))
        frame = (at - data_at) // per_frame if at >= data_at else None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ImplausibleMotionWarning)  # a flagged jump: still judged below
                got = reader(target)
        except (ValueError, TypeError) as exc:
            if "crashed" in str(exc) or "longer than" in str(exc):
                crashes.append((at, str(exc)[-120:]))
            outcomes["refused"] += 1
            continue
        bad = _differences(orig, got, frame)
        if bad:
            silent.append((at, bad[:2]))
        elif _differences(orig, got, None):
            outcomes["plausible"] += 1
        else:
            outcomes["unchanged"] += 1
    print(path.name, outcomes, "crashes", len(crashes), "silent", len(silent))
    assert not crashes, crashes[:5]
    assert not silent, silent[:10]


@pytest.fixture(scope="module")
def text_files(tmp_path_factory):
    """A TRC and a wide CSV of real markers (the treadmill trial's first 10 markers, 300 frames), in mm."""
    import pandas as pd

    rec = read_c3d(REAL[[p.name for p in REAL].index("treadmill_events.c3d")])
    names = list(rec.markers)[:10]
    markers = {n: rec.markers[n][:300] for n in names}
    root = tmp_path_factory.mktemp("fuzz-text")
    trc = write_trc(root / "real.trc", markers, rec.rate, units="mm")
    table = pd.DataFrame({"time": np.arange(300) / rec.rate})
    for n in names:
        for j, a in enumerate("XYZ"):
            table[f"{n}_{a}"] = markers[n][:, j] * 1000.0
    csv = root / "real.csv"
    table.to_csv(csv, index=False, float_format="%.6f", na_rep="")
    return {"trc": (trc, {}), "csv": (csv, {"units": "mm"})}


@pytest.mark.parametrize("kind", ["trc", "csv"])
def test_text_byte_flips_refused_or_plausible(text_files, kind, tmp_path):
    from mocapfda.io import read_recording

    path, opts = text_files[kind]
    raw = path.read_bytes()
    orig = read_recording(path, **opts)
    lines = raw.split(b"\n")
    header_lines = 5 if kind == "trc" else 1
    starts = np.cumsum([0] + [len(ln) + 1 for ln in lines])  # byte where each line starts
    rng = as_generator(2028 + (kind == "csv"))
    silent, outcomes = [], {"refused": 0, "unchanged": 0, "plausible": 0}
    target = tmp_path / path.name
    for k in range(N_TEXT):
        # half in the header lines, half in the data rows
        head_end = int(starts[header_lines])
        at = int(rng.integers(head_end)) if k % 2 else int(rng.integers(head_end, len(raw)))
        target.write_bytes(_flip(raw, at, rng))
        line = int(np.searchsorted(starts, at, side="right")) - 1
        frame = line - header_lines if line >= header_lines else None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ImplausibleMotionWarning)  # a flagged jump: still judged below
                got = read_recording(target, **opts)
        except (ValueError, TypeError):
            outcomes["refused"] += 1
            continue
        bad = _differences(orig, got, frame)
        if bad:
            silent.append((at, bad[:2]))
        elif _differences(orig, got, None):
            outcomes["plausible"] += 1
        else:
            outcomes["unchanged"] += 1
    print(kind, outcomes, "silent", len(silent))
    assert not silent, silent[:10]
