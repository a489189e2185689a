"""Bad input, round three (issue 28): damaged files, conflicting names, interrupted commands, silent API cases.

Every case is a bad input built here (a file written by the package and then damaged the way a flipped
byte, a hand edit or a careless export damages it, or a call a careless user makes) and the outcome the
campaign wants: refused with a message naming what is wrong and what to do (the fragments), flagged
with a warning naming the frames, or handled correctly (checked against a known answer). C3D files
whose structure is damaged must be refused before ezc3d allocates anything: those cases replace
``ezc3d.c3d`` with a function that fails the test.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mocapfda.cli import main
from mocapfda.io import (
    Recording,
    fill_gaps,
    read_c3d,
    read_csv,
    read_recording,
    read_trc,
    to_lab_axes,
    write_c3d,
    write_trc,
)
from mocapfda.io._recording import ImplausibleMotionWarning

HERE = Path(__file__).parent
REAL = HERE / "data" / "real"
TREADMILL = REAL / "treadmill_events.c3d"
NEXUS_CSV = REAL / "vicon_CMJ_kinem_kinet_emg.csv"
ROOT = HERE.parent

N_FRAMES = 60
RATE = 100.0


def _markers(n: int = N_FRAMES) -> dict[str, np.ndarray]:
    """Four markers of a body walking slowly along x (metres), 0.2-0.5 m apart: a plausible capture."""
    t = np.arange(n) / RATE
    return {
        f"M{k}": np.column_stack([0.5 + 0.1 * k + 0.3 * t, 0.3 + 0.02 * np.sin(6 * t + k), 0.4 + 0.15 * k + 0 * t])
        for k in range(4)
    }


# ---------------------------------------------------------------- C3D byte surgery (an independent walker)


def _entries(raw: bytes) -> dict[tuple[str, str], dict[str, int]]:
    """Where each parameter's fields lie in a C3D file (Intel byte order): absolute byte offsets.

    Written from the C3D format description, apart from the reader under test, so the tests damage
    exactly the field they mean to.
    """
    start = 512 * (raw[0] - 1)
    pos = start + 4
    groups: dict[int, str] = {}
    out: dict[tuple[str, str], dict[str, int]] = {}
    pending = []
    while True:
        n_len, gid = struct.unpack("<bb", raw[pos : pos + 2])
        if n_len == 0 or gid == 0:
            break
        name = raw[pos + 2 : pos + 2 + abs(n_len)].decode()
        at = pos + 2 + abs(n_len)
        (offset,) = struct.unpack("<h", raw[at : at + 2])
        if gid > 0:
            ptype = struct.unpack("<b", raw[at + 2 : at + 3])[0]
            ndim = raw[at + 3]
            dims = tuple(raw[at + 4 : at + 4 + ndim])
            data = at + 4 + ndim
            nbytes = abs(ptype) * (math.prod(dims) if ndim else 1)
            info = {"data": data, "desc": data + nbytes, "type": ptype, "dim0": dims[0] if dims else 0, "name": pos + 2}
            pending.append((gid, name, info))
        else:
            groups[-gid] = name
            out[(name, "")] = {"desc": at + 2}
        if offset == 0:
            break
        pos = at + offset
    for gid, name, info in pending:
        out[(groups[gid], name)] = info
    return out


def _patch(path: Path, edit: Callable[[bytearray, dict[tuple[str, str], dict[str, int]]], None]) -> Path:
    raw = bytearray(path.read_bytes())
    edit(raw, _entries(bytes(raw)))
    path.write_bytes(bytes(raw))
    return path


def _set_float(group: str, name: str, value: float) -> Callable[[bytearray, dict], None]:
    def edit(raw: bytearray, e: dict) -> None:
        at = e[(group, name)]["data"]
        raw[at : at + 4] = struct.pack("<f", value)

    return edit


def _set_text(group: str, name: str, text: bytes, index: int = 0) -> Callable[[bytearray, dict], None]:
    """Overwrite the start of the ``index``-th string of a character parameter."""

    def edit(raw: bytearray, e: dict) -> None:
        info = e[(group, name)]
        at = info["data"] + index * info["dim0"]
        raw[at : at + len(text)] = text

    return edit


def _whole_label(index: int, text: bytes | None = None, like: int | None = None) -> Callable[[bytearray, dict], None]:
    """Replace the whole ``index``-th label: by ``text`` padded with spaces, or by label ``like``."""

    def edit(raw: bytearray, e: dict) -> None:
        info = e[("POINT", "LABELS")]
        width = info["dim0"]
        at = info["data"] + index * width
        if like is not None:
            src = info["data"] + like * width
            raw[at : at + width] = raw[src : src + width]
        else:
            raw[at : at + width] = (text or b"").ljust(width)

    return edit


def _header_float(offset: int, value: float) -> Callable[[bytearray, dict], None]:
    def edit(raw: bytearray, e: dict) -> None:
        raw[offset : offset + 4] = struct.pack("<f", value)

    return edit


def _header_word(offset: int, value: int) -> Callable[[bytearray, dict], None]:
    def edit(raw: bytearray, e: dict) -> None:
        raw[offset : offset + 2] = struct.pack("<H", value)

    return edit


def _rename(group: str, name: str, new: bytes) -> Callable[[bytearray, dict], None]:
    def edit(raw: bytearray, e: dict) -> None:
        at = e[(group, name)]["name"]
        raw[at : at + len(new)] = new

    return edit


def _event_time(value: float | None = None, exponent: int | None = None) -> Callable[[bytearray, dict], None]:
    """EVENT:TIMES holds (minutes, seconds) pairs of float32: change the first event's seconds."""

    def edit(raw: bytearray, e: dict) -> None:
        at = e[("EVENT", "TIMES")]["data"] + 4
        if value is not None:
            raw[at : at + 4] = struct.pack("<f", value)
        if exponent is not None:
            raw[at + 3] = exponent  # sign bit and the high bits of the exponent

    return edit


@pytest.fixture
def small_c3d(tmp_path: Path) -> Path:
    """A 5 kB C3D of four markers, 60 frames at 100 Hz, one event, written by the package."""
    return write_c3d(tmp_path / "small.c3d", _markers(), RATE, events=[("Foot Strike", "Right", 0.2)])


@pytest.fixture
def real_copy(tmp_path: Path) -> Path:
    p = tmp_path / "treadmill.c3d"
    shutil.copyfile(TREADMILL, p)
    return p


@pytest.fixture
def no_ezc3d(monkeypatch: pytest.MonkeyPatch) -> None:
    """Structure damage must be refused before ezc3d reads (and allocates) anything."""
    import ezc3d

    def must_not_run(*args: object, **kwargs: object) -> None:
        raise AssertionError("ezc3d was asked to read a file the header checks should have refused")

    monkeypatch.setattr(ezc3d, "c3d", must_not_run)


# Parameters (and groups, name "") of the files write_c3d makes whose description length is damaged:
# ezc3d trusts that byte; one changed length made it allocate 12 GB or crash (issue 28).
DESCRIBED = [
    ("POINT", ""),
    ("POINT", "USED"),
    ("POINT", "LABELS"),
    ("POINT", "DESCRIPTIONS"),
    ("POINT", "SCALE"),
    ("POINT", "UNITS"),
    ("POINT", "RATE"),
    ("POINT", "DATA_START"),
    ("POINT", "FRAMES"),
    ("ANALOG", ""),
    ("ANALOG", "USED"),
    ("ANALOG", "LABELS"),
    ("ANALOG", "SCALE"),
    ("ANALOG", "OFFSET"),
    ("ANALOG", "RATE"),
    ("EVENT", ""),
    ("EVENT", "USED"),
    ("EVENT", "TIMES"),
    ("EVENT", "LABELS"),
    ("EVENT", "CONTEXTS"),
]


@pytest.mark.parametrize("key", DESCRIBED, ids=[f"{g}:{n or '(group)'}" for g, n in DESCRIBED])
@pytest.mark.parametrize("length", [255, 200, 128])
def test_c3d_description_length_past_its_entry_refused_before_reading(small_c3d, no_ezc3d, key, length):
    def edit(raw: bytearray, e: dict) -> None:
        raw[e[key]["desc"]] = length

    _patch(small_c3d, edit)
    with pytest.raises(ValueError, match=r"description of .* runs past its entry; copy the file again"):
        read_c3d(small_c3d)


C3D_CASES: dict[str, tuple[Callable[[bytearray, dict], None], list[str]]] = {
    "header scale sign flipped (float data read as integers)": (
        _header_float(12, 0.01),
        ["header's scale", "POINT:SCALE", "floats or integers", "copy the file again"],
    ),
    "POINT:SCALE sign flipped": (_set_float("POINT", "SCALE", 0.01), ["POINT:SCALE", "signs"]),
    "POINT:SCALE NaN": (_set_float("POINT", "SCALE", float("nan")), ["POINT:SCALE", "copy the file again"]),
    "POINT:RATE half the header's": (_set_float("POINT", "RATE", 50.0), ["100 Hz", "POINT:RATE says 50"]),
    "POINT:RATE NaN": (_set_float("POINT", "RATE", float("nan")), ["POINT:RATE says nan"]),
    "header rate 120 against POINT:RATE 100": (_header_float(20, 120.0), ["120 Hz", "POINT:RATE says 100"]),
    "POINT:UNITS mm -> 'm ' (values 1000x a body)": (
        _set_text("POINT", "UNITS", b"m "),
        ["span", "if POINT:UNITS 'm' is right", "the values are most likely in mm", "fix POINT:UNITS"],
    ),
    "POINT:UNITS with a control character": (
        _set_text("POINT", "UNITS", b"m\x01"),
        ["non-printable", "POINT:UNITS is damaged"],
    ),
    "POINT:UNITS junk": (_set_text("POINT", "UNITS", b"zq"), ["unknown point units 'zq'", "POINT:UNITS is damaged"]),
    "a label's first byte flipped": (_set_text("POINT", "LABELS", b"\xb3", 1), ["point 2", "non-printable"]),
    "a label's first byte a control character": (
        _set_text("POINT", "LABELS", b"\x07", 2),
        ["point 3", "non-printable"],
    ),
    "a blank label": (_set_text("POINT", "LABELS", b"  ", 1), ["point 2 has a blank label", "name it"]),
    "two points with one label": (_set_text("POINT", "LABELS", b"M0", 3), ["points 1 and 4", "'M0'", "rename one"]),
    "an event time's exponent flipped": (
        _event_time(exponent=0x7E),
        ["EVENT:TIMES", "outside the recording", "delete the event"],
    ),
    "an event time NaN": (_event_time(float("nan")), ["EVENT:TIMES", "outside the recording"]),
    "an event time negative": (_event_time(-30.0), ["at -30 s lies outside the recording (0-0.6 s)"]),
}


@pytest.mark.parametrize("case", sorted(C3D_CASES))
def test_c3d_damage_that_changes_the_data_is_refused(small_c3d, case):
    edit, fragments = C3D_CASES[case]
    before = read_c3d(small_c3d)
    assert before.n_frames == N_FRAMES  # the undamaged file reads
    _patch(small_c3d, edit)
    with pytest.raises(ValueError) as info:
        read_c3d(small_c3d)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))
    assert str(info.value).startswith(str(small_c3d))


HEADER_CASES = {
    "header point count 30000 in a 5 kB file": (_header_word(2, 30000), ["30000 points", "POINT:USED says 4"]),
    "header last frame 65000": (_header_word(8, 65000), ["truncated", "65000"]),
    "header data start block 0": (_header_word(16, 0), ["data start block 0"]),
    "header rate 0": (_header_float(20, 0.0), ["frame rate 0.0"]),
    "header rate NaN": (_header_float(20, float("nan")), ["frame rate nan"]),
    "header scale positive: half the bytes": (_header_float(12, 0.01), ["scale"]),
}


@pytest.mark.parametrize("case", sorted(HEADER_CASES))
def test_c3d_header_damage_refused_before_ezc3d_allocates(small_c3d, no_ezc3d, case):
    edit, fragments = HEADER_CASES[case]
    _patch(small_c3d, edit)
    with pytest.raises(ValueError) as info:
        read_c3d(small_c3d)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


REAL_CASES = {
    "ANALOG:RATE missing": (_rename("ANALOG", "RATE", b"RATX"), ["ANALOG:RATE is missing", "copy the file again"]),
    "ANALOG:RATE halved": (_set_float("ANALOG", "RATE", 500.0), ["240 analog samples per frame", "ANALOG:RATE 500"]),
    "ANALOG:RATE NaN": (_set_float("ANALOG", "RATE", float("nan")), ["ANALOG:RATE nan"]),
    "POINT:RATE doubled": (_set_float("POINT", "RATE", 200.0), ["POINT:RATE says 200"]),
    "header scale sign flipped": (_header_float(12, 0.01), ["POINT:SCALE", "signs"]),
    "a label made blank": (_whole_label(0, b""), ["point 1 has a blank label"]),
    "a label duplicated": (_whole_label(1, like=0), ["points 1 and 2 are both labelled 'LASIS'"]),
}


@pytest.mark.parametrize("case", sorted(REAL_CASES))
def test_real_c3d_damage_is_refused(real_copy, case):
    edit, fragments = REAL_CASES[case]
    _patch(real_copy, edit)
    with pytest.raises(ValueError) as info:
        read_c3d(real_copy)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


def test_real_c3d_labels_as_the_tests_expect():
    """The byte surgery of REAL_CASES assumes the first labels; the file itself reads."""
    rec = read_c3d(TREADMILL)
    assert rec.marker_names[0] == "LASIS" and "meta" not in rec.meta and "jumps" not in rec.meta


@pytest.mark.parametrize(
    "units, factor, fragments",
    [
        ("m", 1000.0, ["if POINT:UNITS 'm' is right", "the values are most likely in mm"]),
        ("m", 100.0, ["the values are most likely in cm"]),
        ("mm", 0.001, ["markers span only", "if POINT:UNITS 'mm' is right", "the values are most likely in m"]),
    ],
    ids=["m-holding-mm", "m-holding-cm", "mm-holding-m"],
)
def test_c3d_unit_that_disagrees_with_a_body(tmp_path, units, factor, fragments):
    # write_c3d divides by the unit's scale: scaling the metres makes the file's numbers 1000x off
    path = write_c3d(tmp_path / "u.c3d", {k: v * factor for k, v in _markers().items()}, RATE, units=units)
    with pytest.raises(ValueError) as info:
        read_c3d(path)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


def test_c3d_marker_a_billion_metres_away_is_refused_with_frames(tmp_path):
    mk = _markers()
    mk["M2"][10:30] = [1e9, 0.0, 0.0]
    path = write_c3d(tmp_path / "far.c3d", mk, RATE)
    with pytest.raises(
        ValueError, match=r"'M2' is 1e\+09 m from the origin at 20 frame\(s\) \(first \[10, 11, 12, 13, 14\]"
    ):
        read_c3d(path)


def test_c3d_impossible_jump_flagged_with_its_frames(tmp_path):
    mk = _markers()
    mk["M1"][25] += [2.0, 0.0, 0.0]  # 2 m in 10 ms and back: 200 m/s
    path = write_c3d(tmp_path / "jump.c3d", mk, RATE)
    with pytest.warns(ImplausibleMotionWarning, match=r"'M1' at frame\(s\) \[25, 26\]"):
        rec = read_c3d(path)
    assert rec.meta["jumps"] == {"M1": [25, 26]}
    # a plausible file raises no such warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleMotionWarning)
        assert "jumps" not in read_c3d(write_c3d(tmp_path / "ok.c3d", _markers(), RATE)).meta


# ---------------------------------------------------------------- TRC


def _trc(tmp_path: Path, markers: dict | None = None, units: str = "mm", name: str = "t.trc") -> Path:
    return write_trc(tmp_path / name, markers or _markers(), RATE, units=units)


def _bytes(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


def _edit_line(path: Path, k: int, old: str, new: str) -> Path:
    lines = path.read_text().split("\n")
    assert old in lines[k]
    lines[k] = lines[k].replace(old, new)
    path.write_text("\n".join(lines))
    return path


TRC_CASES: dict[str, tuple[Callable[[Path], Path], type[Exception], list[str]]] = {
    "duplicate marker names": (
        lambda d: _edit_line(_trc(d), 3, "M1", "M0"),
        ValueError,
        ["line 4", "['M0'] appear(s) more than once", "rename or delete the copies"],
    ),
    "Units m with mm values": (
        lambda d: _edit_line(_trc(d), 2, "\tmm\t", "\tm\t"),
        ValueError,
        ["if Units 'm' is right", "the values are most likely in mm", "fix Units"],
    ),
    "Units mm with metre values": (
        lambda d: _edit_line(_trc(d, units="m"), 2, "\tm\t", "\tmm\t"),
        ValueError,
        ["span only", "the values are most likely in m"],
    ),
    "Units junk": (
        lambda d: _edit_line(_trc(d), 2, "\tmm\t", "\tinches\t"),
        ValueError,
        ["unknown point units 'inches'", "fix the Units field on line 3"],
    ),
    "Units with a control character": (
        lambda d: _edit_line(_trc(d), 2, "\tmm\t", "\tm\x02\t"),
        ValueError,
        ["non-printable", "fix the Units field"],
    ),
    "a header and no frames": (
        lambda d: (lambda p: _bytes(p, ("\n".join(p.read_text().split("\n")[:5]) + "\n").encode()))(_trc(d)),
        ValueError,
        ["a TRC header and no frame rows", "export it again"],
    ),
    "DataRate 0": (lambda d: _edit_line(_trc(d), 2, "100\t100", "0\t100"), ValueError, ["DataRate 0", "positive"]),
    "DataRate negative": (lambda d: _edit_line(_trc(d), 2, "100\t100", "-100\t100"), ValueError, ["DataRate -100"]),
    "DataRate NaN": (lambda d: _edit_line(_trc(d), 2, "100\t100", "nan\t100"), ValueError, ["DataRate nan"]),
    "DataRate inf": (lambda d: _edit_line(_trc(d), 2, "100\t100", "inf\t100"), ValueError, ["DataRate inf"]),
    "UTF-16 text": (
        lambda d: (lambda p: _bytes(p, p.read_text().encode("utf-16")))(_trc(d)),
        ValueError,
        ["UTF-16", "save it as UTF-8"],
    ),
    "a Latin-1 byte": (
        lambda d: (lambda p: _bytes(p, p.read_bytes().replace(b"M0", b"M\xe9", 1)))(_trc(d)),
        ValueError,
        ["is not UTF-8", "Latin-1", "save the file as UTF-8"],
    ),
    "a folder named x.trc": (lambda d: (d / "x.trc").mkdir() or d / "x.trc", ValueError, ["is a folder", "inside it"]),
    "a C3D file named .trc": (
        lambda d: Path(shutil.copyfile(write_c3d(d / "c.c3d", _markers(), RATE), d / "c.trc")),
        ValueError,
        ["binary file (a C3D file?)", ".c3d name"],
    ),
    "a marker a billion metres away": (
        lambda d: _trc(d, {**_markers(), "M3": np.where(np.arange(N_FRAMES)[:, None] == 7, 1e9, _markers()["M3"])}),
        ValueError,
        ["'M3'", "from the origin", "first [7]"],
    ),
}


@pytest.mark.parametrize("case", sorted(TRC_CASES))
def test_trc_bad_inputs(tmp_path, case):
    make, exc, fragments = TRC_CASES[case]
    path = make(tmp_path)
    with pytest.raises(exc) as info:
        read_trc(path)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


def test_trc_jump_is_flagged_and_the_good_file_reads(tmp_path):
    mk = _markers()
    mk["M0"][40:] += [5.0, 0.0, 0.0]  # 5 m in one frame: a labelling swap
    with pytest.warns(ImplausibleMotionWarning, match=r"'M0' at frame\(s\) \[40\]"):
        rec = read_trc(_trc(tmp_path, mk))
    assert rec.meta["jumps"] == {"M0": [40]}
    good = read_trc(_trc(tmp_path, name="g.trc"))
    assert np.allclose(good.markers["M2"], _markers()["M2"])


# ---------------------------------------------------------------- CSV


def _wide(tmp_path: Path, name: str = "w.csv", time_factor: float = 1.0, scale: float = 1000.0) -> Path:
    mk = _markers()
    df = pd.DataFrame({"time": np.arange(N_FRAMES) / RATE * time_factor})
    for k, v in mk.items():
        for j, a in enumerate("XYZ"):
            df[f"{k}_{a}"] = v[:, j] * scale
    p = tmp_path / name
    df.to_csv(p, index=False)
    return p


def _nexus(tmp_path: Path, labels: list[str], n: int = N_FRAMES, name: str = "n.csv", units: str = "mm") -> Path:
    """A Vicon Nexus export: a Model Outputs block over the same frames, then Trajectories."""
    mk = list(_markers(n).values())
    lines = ["Model Outputs", "100", ",,S03:LKneeAngles,,", "Frame,Sub Frame,X,Y,Z", ",,deg,deg,deg"]
    lines += [f"{f + 1},0,1,2,3" for f in range(n)]
    lines += ["", "Trajectories", "100", ",," + ",".join(f"{lab},," for lab in labels)]
    lines += [
        "Frame,Sub Frame," + ",".join("X,Y,Z" for _ in labels),
        ",," + ",".join(f"{units},{units},{units}" for _ in labels),
    ]
    for f in range(n):
        cells = [str(f + 1), "0"] + [f"{v:.3f}" for k in range(len(labels)) for v in mk[k % 4][f] * 1000]
        lines.append(",".join(cells))
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n")
    return p


def _cut(p: Path, keep_rows: int) -> Path:
    lines = p.read_text().split("\n")
    k = lines.index("Trajectories")
    p.write_text("\n".join(lines[: k + 5 + keep_rows]) + "\n")
    return p


def _drop_row(p: Path, row: int) -> Path:
    lines = p.read_text().split("\n")
    k = lines.index("Trajectories")
    del lines[k + 5 + row]
    p.write_text("\n".join(lines))
    return p


CSV_CASES: dict[str, tuple[Callable[[Path], Path], dict, list[str]]] = {
    "the same column twice with other data": (
        lambda d: (lambda p: _bytes(p, p.read_text().replace("M1_Y", "M0_Y", 1).encode()))(_wide(d)),
        {"units": "mm"},
        ["columns 3 and 6 are both 'M0' y", "rename or delete one"],
    ),
    "only blank lines": (
        lambda d: (d / "b.csv").write_text("\n\n  \n") and d / "b.csv",
        {"units": "mm"},
        ["only blank lines"],
    ),
    "an empty file": (lambda d: (d / "e.csv").write_text("") or d / "e.csv", {"units": "mm"}, ["empty file"]),
    "a time column in milliseconds": (
        lambda d: _wide(d, time_factor=1000.0),
        {"units": "mm"},
        ["steps by 10", "0.1 Hz", "milliseconds, pass rate=100"],
    ),
    "rate= against the time column": (lambda d: _wide(d), {"units": "mm", "rate": 250.0}, ["rate=250 Hz", "100 Hz"]),
    "units junk": (lambda d: _wide(d), {"units": "yards"}, ["unknown point units 'yards'", "pass units='mm'"]),
    "units m with mm values": (
        lambda d: _wide(d),
        {"units": "m"},
        ["if units= 'm' is right", "the values are most likely in mm"],
    ),
    "units mm with metre values": (
        lambda d: _wide(d, scale=1.0),
        {"units": "mm"},
        ["span only", "the values are most likely in m"],
    ),
    "UTF-16": (
        lambda d: (lambda p: _bytes(p, p.read_text().encode("utf-16")))(_wide(d)),
        {"units": "mm"},
        ["UTF-16"],
    ),
    "a folder named x.csv": (lambda d: (d / "x.csv").mkdir() or d / "x.csv", {"units": "mm"}, ["is a folder"]),
    "Nexus: two subjects' markers": (
        lambda d: _nexus(d, ["S03:LASI", "S03:RASI", "S04:LASI", "S04:RASI"]),
        {},
        ["markers of 2 subjects", "'S03', 'S04'", "export one subject per file"],
    ),
    "Nexus: a label twice": (
        lambda d: _nexus(d, ["S03:LASI", "S03:RASI", "S03:LASI"]),
        {},
        ["['LASI'] appear(s) more than once"],
    ),
    "Nexus: cut at a row boundary": (
        lambda d: _cut(_nexus(d, ["S03:LASI", "S03:RASI", "S03:LPSI"]), 30),
        {},
        ["ends at frame 30", "run to frame 60", "cut short"],
    ),
    "Nexus: a row deleted": (
        lambda d: _drop_row(_nexus(d, ["S03:LASI", "S03:RASI", "S03:LPSI"]), 20),
        {},
        ["frame 22 follows frame 20", "rows are missing"],
    ),
    "Nexus: units junk": (
        lambda d: _nexus(d, ["S03:LASI", "S03:RASI", "S03:LPSI"], units="mmm"),
        {},
        ["unknown point units 'mmm'", "fix the units row"],
    ),
    "Nexus: units m with mm values": (
        lambda d: _nexus(d, ["S03:LASI", "S03:RASI", "S03:LPSI"], units="m"),
        {},
        ["if the units row 'm' is right", "the values are most likely in mm"],
    ),
}


@pytest.mark.parametrize("case", sorted(CSV_CASES))
def test_csv_bad_inputs(tmp_path, case):
    make, opts, fragments = CSV_CASES[case]
    path = make(tmp_path)
    with pytest.raises(ValueError) as info:
        read_csv(path, **opts)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


def test_csv_good_files_read_right(tmp_path):
    """The undamaged versions of the CSV cases: the numbers the markers were written with."""
    rec = read_csv(_wide(tmp_path), units="mm")
    assert rec.rate == pytest.approx(RATE) and np.allclose(rec.markers["M1"], _markers()["M1"])
    assert read_csv(_wide(tmp_path, "r.csv"), units="mm", rate=100.0).rate == 100.0  # agrees with the column
    nex = read_csv(_nexus(tmp_path, ["S03:LASI", "S03:RASI", "S03:LPSI"]))
    assert nex.marker_names == ("LASI", "RASI", "LPSI") and nex.n_frames == N_FRAMES
    assert np.allclose(nex.markers["RASI"], _markers()["M1"], atol=1e-6)
    # leading blank lines before the header are padding, not an error
    p = tmp_path / "lead.csv"
    p.write_text("\n\n" + _wide(tmp_path, "x.csv").read_text())
    assert read_csv(p, units="mm").n_frames == N_FRAMES


def test_real_nexus_export_cut_at_a_row_boundary_is_refused(tmp_path):
    lines = NEXUS_CSV.read_text(encoding="utf-8-sig").split("\n")
    k = lines.index("Trajectories")
    cut = tmp_path / "cut.csv"
    cut.write_text("\n".join(lines[: k + 5 + 800]) + "\n")  # 800 of its 1600 frames, at a row boundary
    with pytest.raises(ValueError, match="ends at frame 800 but the file's other blocks run to frame 1600"):
        read_csv(cut)
    whole = read_csv(NEXUS_CSV)
    assert whole.n_frames == 1600


# ---------------------------------------------------------------- the API's silent cases


def _rec(markers: dict | None = None, **kw: object) -> Recording:
    return Recording(markers or _markers(), rate=RATE, source="r", **kw)  # type: ignore[arg-type]


def test_to_lab_axes_twice_is_refused():
    lab = to_lab_axes(_rec(), up="z", forward="x")
    with pytest.raises(ValueError, match="already in lab axes .* would rotate it a second time"):
        to_lab_axes(lab, up="y", forward="z")


@pytest.mark.parametrize("min_travel", [0.0, 1e-9])
def test_forward_auto_on_a_static_trial_refused_whatever_min_travel(min_travel):
    static = _rec({k: np.repeat(v[:1], N_FRAMES, axis=0) for k, v in _markers().items()})
    with pytest.raises(ValueError, match=r"cannot tell the direction of progression: the markers travel only 0.000 m"):
        to_lab_axes(static, up="z", forward="auto", min_travel_m=min_travel)


def test_fill_gaps_with_an_infinite_limit_fills_every_interior_gap():
    mk = _markers()
    mk["M0"][10:40] = np.nan  # 0.3 s
    mk["M1"][:5] = np.nan  # at the start: never filled (extrapolation)
    rec, report = fill_gaps(_rec(mk), max_gap_s=float("inf"))
    assert report["M0"].filled == ((10, 30),) and report["M1"].left == ((0, 5),)
    # the same as a limit longer than the recording
    same, _ = fill_gaps(_rec(mk), max_gap_s=N_FRAMES / RATE)
    assert np.array_equal(rec.markers["M0"], same.markers["M0"]) and not np.isnan(rec.markers["M0"]).any()


@pytest.mark.parametrize(
    "call, exc, fragments",
    [
        (
            lambda: __import__("mocapfda").segment_frames(
                np.ones((4, 3), bool), np.zeros((4, 3), bool), np.ones((4, 3), bool)
            ),
            TypeError,
            ["booleans", "not a mask"],
        ),
        (
            lambda: __import__("mocapfda").time_normalise(np.arange(100.0), [0.1, 0.6, 1.1]),
            ValueError,
            ["0.5 frame(s)", "in seconds, pass fs="],
        ),
        (
            lambda: __import__("mocapfda").mean_cycle(np.array([[0.0, 1.0], [np.inf, 2.0]])),
            ValueError,
            ["cycle 1", "infinite", "NaN, not inf"],
        ),
        (
            lambda: __import__("mocapfda").mean_cycle(np.array([[0.0, -np.inf], [1.0, 2.0]])),
            ValueError,
            ["cycle 0", "infinite"],
        ),
    ],
    ids=["segment_frames-booleans", "time_normalise-seconds", "mean_cycle-inf", "mean_cycle-minus-inf"],
)
def test_api_silent_cases_now_refused(call, exc, fragments):
    with pytest.raises(exc) as info:
        call()
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


@pytest.mark.parametrize("nharm", [4, 10, 2.5, True])
def test_varmx_pca_fd_nharm_beyond_the_harmonics(nharm):
    from skfda.representation.basis import BSplineBasis

    from mocapfda import rfda

    t = np.linspace(0, 1, 21)
    rng = np.random.default_rng(5)
    y = np.sin(2 * np.pi * t)[:, None] + rng.normal(0, 0.2, (21, 8))
    pca = rfda.pca_fd(rfda.smooth_basis(t, y, BSplineBasis((0, 1), 8)).fd, nharm=3)
    with pytest.raises(ValueError, match=r"nharm must be an integer <= 3"):
        rfda.varmx_pca_fd(pca, nharm=nharm)
    assert rfda.varmx_pca_fd(pca, nharm=3).scores.shape[1] == 3


def _curves_table() -> pd.DataFrame:
    from mocapfda.sessions import COLUMNS

    pct = np.linspace(0, 100, 11)
    rows = []
    for session in ("A", "B"):
        for cycle in range(2):
            for p in pct:
                rows.append(
                    ("S1", session, "T1", cycle, "knee", "flexion", p, np.sin(p / 30) + cycle + (session == "B"))
                )
    return pd.DataFrame(rows, columns=list(COLUMNS))


def test_duplicated_cycle_rows_refused_in_session_curves_and_files(tmp_path):
    from mocapfda.sessions import read_curves, session_curves, write_curves

    table = _curves_table()
    twice = pd.concat([table, table[table.cycle == 1]], ignore_index=True)
    for call in (lambda: session_curves(twice), lambda: write_curves(twice, tmp_path / "c.parquet")):
        with pytest.raises(ValueError, match=r"row\(s\) repeat a subject/session/trial/cycle.*drop the copies"):
            call()
    twice.to_csv(tmp_path / "d.csv", index=False)
    with pytest.raises(ValueError, match=r"d.csv: 22 row\(s\) repeat"):
        read_curves(tmp_path / "d.csv")
    # the table itself: session means as computed by hand
    sess = session_curves(table)
    a = sess[sess.session == "A"]["value"].to_numpy()
    assert np.allclose(a, np.sin(np.linspace(0, 100, 11) / 30) + 0.5)


# ---------------------------------------------------------------- the CLI: manifests and FILE arguments


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    from mocapfda.experiments.robot_arm import write_robot_arm_c3d

    root = tmp_path_factory.mktemp("robot3")
    manifest = write_robot_arm_c3d(root / "c3d", radii=(1.0,), n_sessions=2, seed=0)
    return root, manifest


def _err(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _manifest_variant(robot, tmp_path: Path, edit: Callable[[list[str]], list[str]]) -> Path:
    root, manifest = robot
    lines = manifest.read_text().strip().split("\n")
    # absolute paths: the variant lives elsewhere
    head, rows = lines[0], lines[1:]
    rows = [str(root / "c3d" / r.split(",", 1)[0]) + "," + r.split(",", 1)[1] for r in rows]
    p = tmp_path / "m.csv"
    p.write_text("\n".join(edit([head, *rows])) + "\n")
    return p


MANIFEST_CASES: dict[str, tuple[Callable[[list[str]], list[str]], list[str]]] = {
    "a duplicated row": (lambda ls: [*ls, ls[1]], ["line 5 repeats", "(line 2)", "delete the copy"]),
    "two files one subject/session/trial": (
        lambda ls: [ls[0], ls[1], ls[2].replace(",01,", ",ref,")] + ls[3:],
        ["are both subject 'r1cm' session 'ref'", "give each its own trial name"],
    ),
    "a header and no rows": (lambda ls: ls[:1], ["lists no files", "add a row per recording"]),
    "an empty subject": (
        lambda ls: [ls[0], ls[1].replace(",r1cm,", ",,")] + ls[2:],
        ["line 2 has no subject", "fill it in"],
    ),
    "an empty session": (lambda ls: [ls[0], ls[1].replace(",ref,", ",,")] + ls[2:], ["line 2 has no session"]),
    "an empty trial": (lambda ls: [ls[0], ",".join(ls[1].split(",")[:3] + ["", ""])] + ls[2:], ["line 2 has no trial"]),
    "a blank file cell": (lambda ls: [ls[0], "," + ls[1].split(",", 1)[1]] + ls[2:], ["line 2 has no file"]),
    "columns missing": (
        lambda ls: ["file,subject"] + [",".join(r.split(",")[:2]) for r in ls[1:]],
        ["lacks column(s) ['session', 'trial']"],
    ),
}


@pytest.mark.parametrize("case", sorted(MANIFEST_CASES))
def test_manifest_conflicts_refused_before_any_work(robot, tmp_path, capsys, case):
    edit, fragments = MANIFEST_CASES[case]
    m = _manifest_variant(robot, tmp_path, edit)
    out = tmp_path / "out"
    assert main(["curves", "--model", "robot_arm", "--manifest", str(m), "--out", str(out)]) == 2
    line = _err(capsys)
    for f in fragments:
        assert f in line, (f, line)
    assert not out.exists()


def test_manifest_of_zero_bytes_and_unlisted_files(robot, tmp_path, capsys):
    root, manifest = robot
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    assert main(["curves", "--model", "robot_arm", "--manifest", str(empty), "--out", str(tmp_path / "o")]) == 2
    assert "is empty; it needs a header" in _err(capsys)
    other = tmp_path / "other.c3d"
    shutil.copyfile(next((root / "c3d").rglob("*.c3d")), other)
    argv = ["curves", str(other), "--model", "robot_arm", "--manifest", str(manifest), "--out", str(tmp_path / "o")]
    assert main(argv) == 2
    line = _err(capsys)
    assert f"does not list {other}" in line and "add them to the manifest" in line


def test_manifest_with_comma_space_separators_runs(robot, tmp_path, capsys):
    m = _manifest_variant(robot, tmp_path, lambda ls: [ln.replace(",", ", ") for ln in ls])
    out = tmp_path / "out"
    assert main(["curves", "--model", "robot_arm", "--manifest", str(m), "--out", str(out), "--no-figures"]) == 0
    table = pd.read_csv(out / "curves.csv", dtype={"session": str})
    assert set(table["subject"]) == {"r1cm"} and set(table["session"]) == {"ref", "01", "02"}


def test_file_arguments_twice_or_with_the_same_trial(robot, tmp_path, capsys):
    root, _ = robot
    files = sorted(str(p) for p in (root / "c3d").rglob("*.c3d"))
    out = str(tmp_path / "o")
    assert main(["curves", files[0], files[0], "--model", "robot_arm", "--out", out]) == 2
    assert "argument 2 repeats" in _err(capsys)
    # two sessions' files share their name: without --session-re they would merge
    same = [f for f in files if Path(f).name == Path(files[0]).name]
    if len(same) < 2:
        a, b = tmp_path / "a" / "T1.c3d", tmp_path / "b" / "T1.c3d"
        for p, f in ((a, files[0]), (b, files[1])):
            p.parent.mkdir()
            shutil.copyfile(f, p)
        same = [str(a), str(b)]
    assert main(["curves", *same[:2], "--model", "robot_arm", "--out", out]) == 2
    assert "tell them apart with --session-re/--trial-re" in _err(capsys)


def test_filter_refuses_duplicated_cycle_rows(tmp_path, capsys):
    table = _curves_table()
    path = tmp_path / "dup.csv"
    pd.concat([table, table.iloc[:5]]).to_csv(path, index=False)
    assert main(["filter", str(path), "--out", str(tmp_path / "f")]) == 2
    assert "row(s) repeat" in _err(capsys)
    assert not (tmp_path / "f").exists()


def test_write_c3d_folder_errors_name_write_c3d(tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    argv = ["robot-arm", "--radius-cm", "1", "--sessions", "3", "--out", str(tmp_path / "run")]
    assert main([*argv, "--write-c3d", str(tmp_path / "file")]) == 2
    line = _err(capsys)
    assert "--write-c3d" in line and "pick another --write-c3d" in line and "--out " not in line


# ---------------------------------------------------------------- Ctrl-C: exit 130, one line, nothing half-written


def _snapshot(folder: Path) -> dict[str, bytes]:
    return (
        {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}
        if folder.exists()
        else {}
    )


def _interrupted_after(target: str, n: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """Make ``target`` (module:attribute) raise KeyboardInterrupt on its n-th call, after running the others."""
    module_name, attr = target.split(":")
    module = __import__(module_name, fromlist=[attr])
    real = getattr(module, attr)
    calls = {"k": 0}

    def wrapper(*args: object, **kwargs: object) -> object:
        calls["k"] += 1
        if calls["k"] >= n:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(module, attr, wrapper)


@pytest.mark.parametrize(
    "target, n",
    [
        ("mocapfda.sessions:process_job", 2),  # mid-files
        ("mocapfda.commands.curves:_figures", 1),  # after curves.parquet and curves.csv were written
        ("mocapfda.cli:atomic_write_text", 1),  # writing cycles.json
    ],
    ids=["mid-files", "figures", "cycles-json"],
)
@pytest.mark.parametrize("fresh", [True, False], ids=["new-out", "earlier-results"])
def test_curves_interrupted_exits_130_and_leaves_out_as_it_was(robot, tmp_path, capsys, monkeypatch, target, n, fresh):
    _, manifest = robot
    out = tmp_path / "out"
    argv = ["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(out)]
    if not fresh:
        assert main(argv) == 0
        capsys.readouterr()
    before = _snapshot(out)
    with monkeypatch.context() as mp:
        _interrupted_after(target, n, mp)
        assert main([*argv, *([] if fresh else ["--overwrite"])]) == 130
    line = _err(capsys)
    assert line.startswith("mocapfda curves: interrupted; no output was left half-written")
    assert _snapshot(out) == before and out.exists() is (not fresh)
    assert not list(tmp_path.rglob("*.part*"))
    # the rerun finishes (no --overwrite needed when no run had finished)
    assert main(argv if fresh else [*argv, "--overwrite"]) == 0
    assert json.loads((out / "cycles.json").read_text())["processed"] == 3


def test_filter_and_angles_interrupted(robot, tmp_path, capsys, monkeypatch):
    root, manifest = robot
    assert main(["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(tmp_path / "c")]) == 0
    capsys.readouterr()
    with monkeypatch.context() as mp:
        _interrupted_after("mocapfda.commands.filter:_figures", 1, mp)
        assert main(["filter", str(tmp_path / "c" / "curves.parquet"), "--out", str(tmp_path / "f")]) == 130
    assert "mocapfda filter: interrupted" in _err(capsys) and not (tmp_path / "f").exists()
    assert main(["filter", str(tmp_path / "c" / "curves.parquet"), "--out", str(tmp_path / "f")]) == 0
    assert (tmp_path / "f" / "summary.json").is_file()
    capsys.readouterr()
    c3d = sorted((root / "c3d").rglob("*.c3d"))[0]
    with monkeypatch.context() as mp:
        _interrupted_after("mocapfda.cli:atomic_savefig", 1, mp)
        assert main(["angles", str(c3d), "--model", "robot_arm", "--out", str(tmp_path / "a")]) == 130
    assert "mocapfda angles: interrupted" in _err(capsys) and not (tmp_path / "a").exists()


def test_robot_arm_write_c3d_interrupted_writes_no_c3d(tmp_path, capsys, monkeypatch):
    argv = ["robot-arm", "--radius-cm", "1", "--sessions", "3", "--out", str(tmp_path / "run")]
    with monkeypatch.context() as mp:
        _interrupted_after("mocapfda.simulate.files:write_c3d", 3, mp)  # two C3D files already written
        assert main([*argv, "--write-c3d", str(tmp_path / "c3d")]) == 130
    assert "mocapfda robot-arm: interrupted" in _err(capsys)
    assert not (tmp_path / "c3d").exists()
    assert main([*argv, "--write-c3d", str(tmp_path / "c3d")]) == 0
    assert len(list((tmp_path / "c3d").rglob("*.c3d"))) == 4


def test_gait_write_c3d_interrupted(tmp_path, capsys, monkeypatch):
    argv = ["gait", "--subjects", "1", "--sessions", "3", "--trials", "1", "--no-progress", "--no-figures"]
    argv += ["--out", str(tmp_path / "run"), "--write-c3d", str(tmp_path / "c3d")]
    with monkeypatch.context() as mp:
        _interrupted_after("mocapfda.simulate.files:write_c3d", 2, mp)
        assert main(argv) == 130
    assert "mocapfda gait: interrupted" in _err(capsys)
    assert not (tmp_path / "c3d").exists()


def test_curves_sent_sigint_as_a_real_process(robot, tmp_path):
    """A real `python -m mocapfda curves` stopped by SIGINT while it reads: 130, one line, no folder."""
    _, manifest = robot
    out = tmp_path / "out"
    code = (
        "import sys, threading, mocapfda.sessions as s\n"
        "real = s.process_job\n"
        "def slow(*a, **k):\n"
        "    r = real(*a, **k)\n"
        "    print('ready', flush=True)\n"
        "    threading.Event().wait(600)\n"  # until the signal comes
        "    return r\n"
        "s.process_job = slow\n"
        "from mocapfda.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    argv = ["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-c", code, *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        cwd=tmp_path,
        text=True,
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    lines = [ln for ln in err.strip().splitlines() if ln.strip() and not ln.startswith("files:")]
    assert lines == [
        "mocapfda curves: interrupted; no output was left half-written (run the same command again to finish)"
    ], err
    assert "Traceback" not in err and not out.exists()


def test_read_recording_picks_the_checked_readers(tmp_path):
    p = _edit_line(_trc(tmp_path), 3, "M1", "M0")
    with pytest.raises(ValueError, match="more than once"):
        read_recording(p)


# ---------------------------------------------------------------- unclear messages made clear


@pytest.mark.parametrize(
    "call, exc, fragments",
    [
        (lambda d: read_c3d((d / "x.c3d").mkdir() or d / "x.c3d"), ValueError, ["is a folder, not a C3D file"]),
        (lambda d: read_c3d(d / "none.c3d"), ValueError, ["no such file"]),
        (lambda d: read_csv((d / "x.txt").mkdir() or d / "x.txt", units="mm"), ValueError, ["is a folder"]),
        (
            lambda d: __import__("mocapfda").time_normalise(np.arange(10.0), [0, 5, 9], n_points=10**9),
            ValueError,
            ["n_points 1000000000", "101 (one per % of the cycle)"],
        ),
        (
            lambda d: __import__("mocapfda.sessions", fromlist=["x"]).session_curves(
                _curves_table().assign(pct=lambda t: t["pct"] / 100)
            ),
            ValueError,
            ["pct runs from 0 to 1", "multiply it by 100"],
        ),
        (
            lambda d: read_trc(_edit_line(_trc(d), 2, "100\t100", "120\t100")),
            ValueError,
            ["Time goes from 0 to 0.01 s", "DataRate 120 Hz"],
        ),
        (
            lambda d: read_trc(_edit_line(_trc(d), 8, "4\t", "7\t")),
            ValueError,
            ["Frame# 7 follows 3", "rows are missing"],
        ),
        (
            lambda d: read_trc(_bytes(d / "h.trc", b"PathFileType\t4\t(X/Y/Z)\th.trc\nDataRate\n")),
            ValueError,
            ["header stops at line 2 of 5"],
        ),
    ],
    ids=[
        "c3d-folder",
        "c3d-missing",
        "csv-folder",
        "n_points-1e9",
        "pct-fraction",
        "trc-rate-vs-time",
        "trc-frame-gap",
        "trc-short-header",
    ],
)
def test_messages_that_say_what_is_wrong(tmp_path, call, exc, fragments):
    with pytest.raises(exc) as info:
        call(tmp_path)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


def test_output_lists_naming_no_point_are_refused(real_copy):
    # POINT:ANGLES names Plug-in-Gait outputs; one damaged name would turn an output into a "marker"
    info = _entries(real_copy.read_bytes())[("POINT", "ANGLES")]

    def edit(raw: bytearray, e: dict) -> None:
        raw[info["data"]] ^= 0x20  # the first name's first letter changes case

    _patch(real_copy, edit)
    with pytest.raises(ValueError, match=r"POINT:ANGLES lists '.*', which no point is labelled"):
        read_c3d(real_copy)


def test_event_label_with_a_control_character_is_refused(small_c3d):
    _patch(small_c3d, _set_text("EVENT", "LABELS", b"\x01"))
    with pytest.raises(ValueError, match="EVENT:LABELS/CONTEXTS: .* non-printable"):
        read_c3d(small_c3d)


def test_read_dataset_oddities(tmp_path):
    from mocapfda.scale import read_dataset, write_dataset

    table = _curves_table()
    root = write_dataset(table, tmp_path / "ds")
    assert len(read_dataset(root)) == len(table)  # the dataset as written
    part = next((root / "subject=S1").glob("*.parquet"))
    shutil.copyfile(part, part.with_name("part-copy.parquet"))
    with pytest.raises(ValueError, match=r"row\(s\) repeat"):
        read_dataset(root)
    part.with_name("part-copy.parquet").unlink()
    pd.read_parquet(part).drop(columns="value").to_parquet(part.with_name("part-x.parquet"))
    with pytest.raises(ValueError, match=r"part-x.parquet: lacks column\(s\) \['value'\]"):
        read_dataset(root)
    part.with_name("part-x.parquet").unlink()
    (root / "subject=").mkdir()
    shutil.copyfile(part, root / "subject=" / "part-0.parquet")
    with pytest.raises(ValueError, match="a partition with an empty subject"):
        read_dataset(root)
    empty = tmp_path / "empty" / "subject=S9"
    empty.mkdir(parents=True)
    with pytest.raises(ValueError, match="hold no rows"):
        read_dataset(tmp_path / "empty")


def test_curves_on_dask_interrupted_then_resumed(robot, tmp_path, capsys, monkeypatch):
    """--scheduler sync: Ctrl-C mid-files is 130 and one line; the finished batches stay and the rerun completes."""
    pytest.importorskip("dask")
    _, manifest = robot
    out = tmp_path / "ds"
    argv = ["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(out)]
    argv += ["--scheduler", "sync", "--batch-size", "1"]
    with monkeypatch.context() as mp:
        _interrupted_after("mocapfda.sessions:process_job", 2, mp)
        assert main(argv) == 130
    assert _err(capsys).startswith("mocapfda curves: interrupted")
    assert main(argv) == 0
    from mocapfda.scale import read_dataset

    table = read_dataset(out / "curves.parquet")
    assert set(table["session"]) == {"ref", "01", "02"}


def _uneven(d: Path) -> Path:
    p = _wide(d)
    lines = p.read_text().split("\n")
    del lines[20]  # a dropped row: the time column jumps by two frames there
    p.write_text("\n".join(lines))
    return p


MORE_CASES: dict[str, tuple[Callable[[Path], object], type[Exception], list[str]]] = {
    "CSV: a header and no rows": (
        lambda d: read_csv(_bytes(d / "h.csv", b"time,A_X,A_Y,A_Z\n"), units="mm"),
        ValueError,
        ["holds 0 data row(s)", "need at least 2"],
    ),
    "CSV: rate= with a dropped row": (
        lambda d: read_csv(_uneven(d), units="mm", rate=100.0),
        ValueError,
        ["line 21", "steps by 0.02 s", "rows missing or damaged"],
    ),
    "CSV: no rate= with a dropped row": (
        lambda d: read_csv(_uneven(d), units="mm"),
        ValueError,
        ["not evenly spaced"],
    ),
    "Nexus: rate 0": (
        lambda d: read_csv(
            _bytes(
                d / "z.csv",
                _nexus(d, ["S:A", "S:B", "S:C"]).read_bytes().replace(b"Trajectories\n100\n", b"Trajectories\n0\n"),
            )
        ),
        ValueError,
        ["Trajectories rate 0 Hz must be positive"],
    ),
    "Nexus: units= against the file's": (
        lambda d: read_csv(_nexus(d, ["S:A", "S:B", "S:C"]), units="m"),
        ValueError,
        ["units='m', but this Vicon Nexus export says 'mm'", "drop units="],
    ),
    "Nexus: rate= against the file's": (
        lambda d: read_csv(_nexus(d, ["S:A", "S:B", "S:C"]), rate=250.0),
        ValueError,
        ["rate=250, but this Vicon Nexus export says 100 Hz"],
    ),
    "Recording of booleans": (
        lambda d: Recording({"A": np.ones((5, 3), bool)}, rate=100.0, source="sim"),
        TypeError,
        ["sim: marker 'A'", "booleans"],
    ),
    "Recording of text": (
        lambda d: Recording({"A": np.full((5, 3), "1.0")}, rate=100.0),
        TypeError,
        ["marker 'A' must be positions"],
    ),
    "to_lab_axes min_travel_m NaN": (
        lambda d: to_lab_axes(_rec(), up="z", forward="auto", min_travel_m=float("nan")),
        ValueError,
        ["min_travel_m must be finite"],
    ),
    "to_lab_axes min_travel_m negative": (
        lambda d: to_lab_axes(_rec(), up="z", forward="auto", min_travel_m=-1.0),
        ValueError,
        ["min_travel_m must be >= 0"],
    ),
    "--write-c3d empty": (
        lambda d: __import__("mocapfda.cli", fromlist=["x"]).check_out_dir("", option="--write-c3d"),
        ValueError,
        ["--write-c3d is empty", "e.g. --write-c3d results"],
    ),
}


@pytest.mark.parametrize("case", sorted(MORE_CASES))
def test_more_bad_inputs(tmp_path, case):
    call, exc, fragments = MORE_CASES[case]
    with pytest.raises(exc) as info:
        call(tmp_path)
    for f in fragments:
        assert f in str(info.value), (f, str(info.value))


def test_nexus_units_and_rate_that_agree_are_accepted(tmp_path):
    p = _nexus(tmp_path, ["S:A", "S:B", "S:C"])
    assert read_csv(p, units="mm", rate=100.0).n_frames == N_FRAMES


def test_curves_on_a_folder_named_like_a_recording(robot, tmp_path, capsys):
    folder = tmp_path / "T9.c3d"
    folder.mkdir()
    out = tmp_path / "o"
    assert main(["curves", str(folder), "--model", "robot_arm", "--out", str(out), "--progress", "off"]) == 1
    err = capsys.readouterr().err
    assert f"FAILED {folder}: is a folder, not a C3D file" in err and "Traceback" not in err


@pytest.mark.parametrize("fmt", ["c3d", "trc"])
def test_a_file_whose_markers_are_all_missing_is_refused(tmp_path, fmt):
    gone = {k: np.full_like(v, np.nan) for k, v in _markers().items()}
    path = (write_c3d if fmt == "c3d" else write_trc)(tmp_path / f"gone.{fmt}", gone, RATE)
    with pytest.raises(ValueError, match=r"every sample of its 4 marker\(s\) is missing"):
        read_recording(path)


def test_angles_on_a_c3d_with_every_marker_missing_fails_clearly(tmp_path, capsys):
    gone = {k: np.full_like(v, np.nan) for k, v in _markers().items()}
    path = write_c3d(tmp_path / "gone.c3d", gone, RATE)
    assert main(["angles", str(path), "--model", "robot_arm", "--out", str(tmp_path / "a")]) != 0
    err = capsys.readouterr().err
    assert "is missing" in err and "Traceback" not in err and not (tmp_path / "a").exists()


def test_isolated_reader_passes_the_jump_warning_on(tmp_path):
    from mocapfda.io import IsolatedReader

    mk = _markers()
    mk["M1"][25] += [2.0, 0.0, 0.0]
    path = write_c3d(tmp_path / "jump.c3d", mk, RATE)
    with IsolatedReader() as read, pytest.warns(ImplausibleMotionWarning, match=r"'M1' at frame\(s\) \[25, 26\]"):
        rec = read(path)
    assert rec.meta["jumps"] == {"M1": [25, 26]}


def test_robot_arm_results_interrupted_while_written(tmp_path, capsys, monkeypatch):
    """Ctrl-C after summary.json was written but before the figures: no partial set of results."""
    out = tmp_path / "run"
    argv = ["robot-arm", "--radius-cm", "1", "--sessions", "3", "--out", str(out)]
    with monkeypatch.context() as mp:
        _interrupted_after("mocapfda.cli:atomic_savefig", 1, mp)
        assert main(argv) == 130
    assert "mocapfda robot-arm: interrupted" in _err(capsys)
    assert not out.exists()
    assert main(argv) == 0 and (out / "summary.json").is_file()


@pytest.mark.parametrize("writer", [write_c3d, write_trc], ids=["write_c3d", "write_trc"])
def test_writers_name_their_own_units_argument(tmp_path, writer):
    with pytest.raises(ValueError, match=r"unknown point units 'feet'.*pass units='mm', 'cm' or 'm'"):
        writer(tmp_path / "x.out", _markers(), RATE, units="feet")
