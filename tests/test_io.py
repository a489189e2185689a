"""Readers of mocapfda.io: real files, round trips through files written here, untrusted input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mocapfda.io import (
    IsolatedReader,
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

REAL = Path(__file__).parent / "data" / "real"
CMJ_C3D = REAL / "vicon_CMJ_kinem_kinet_emg.c3d"
CMJ_CSV = REAL / "vicon_CMJ_kinem_kinet_emg.csv"
TREADMILL = REAL / "treadmill_events.c3d"


def _markers(n=40, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n)[:, None] / 100.0
    return {
        "RHEE": np.hstack([0.3 + t, 0.1 + 0 * t, 0.05 + 0.02 * np.sin(6 * t)]) + rng.normal(0, 1e-4, (n, 3)),
        "RTOE": np.hstack([0.5 + t, 0.12 + 0 * t, 0.03 + 0 * t]) + rng.normal(0, 1e-4, (n, 3)),
    }


# ---------------------------------------------------------------- real files


def test_cmj_c3d_and_its_nexus_csv_export_give_the_same_markers():
    c3d = read_c3d(CMJ_C3D)
    csv = read_csv(CMJ_CSV)
    assert (c3d.rate, csv.rate) == (200.0, 200.0)
    assert c3d.units == csv.units == "mm"
    assert c3d.n_frames == csv.n_frames == 1600
    assert set(csv.marker_names) <= set(c3d.marker_names)
    for name in csv.marker_names:
        a, b = csv.markers[name], c3d.markers[name]
        both = ~np.isnan(a[:, 0]) & ~np.isnan(b[:, 0])
        if both.any():  # CSV keeps 6 decimals of mm: agreement to 1e-6 m
            assert np.abs(a[both] - b[both]).max() < 1e-6, name
            assert csv.missing[name] == c3d.missing[name], name
    # metres, not millimetres: a standing subject's shoulder is about 1.4 m up
    assert 1.2 < np.nanmean(c3d.markers["Right_Hombro"][:, 2]) < 1.6
    # model outputs are not markers
    assert "USERMO0" in c3d.outputs and "USERMO0" not in c3d.markers


def test_treadmill_events_and_model_outputs():
    rec = read_c3d(TREADMILL)
    assert rec.rate == 100.0 and rec.first_frame == 45 and rec.n_frames == 1206
    strikes = rec.event_frames("Foot Strike", "Right")
    assert len(strikes) == 11 and len(rec.events) == 43
    # the first right strike is at 0.50 s on the file's clock, frame 45 is at 0.44 s
    assert strikes[0] == pytest.approx(6.0, abs=1e-4)
    assert "RKneeAngles" in rec.outputs and "RKneeAngles" not in rec.markers
    # the right heel is near its lowest at right foot strikes (within 2 cm of its minimum height)
    heel = rec.markers["RHEE"][:, 2]
    at = heel[np.round(strikes).astype(int)]
    assert np.all(at - np.nanmin(heel) < 0.02)


def test_forward_auto_refuses_a_treadmill():
    rec = read_c3d(TREADMILL)
    with pytest.raises(ValueError, match="cannot tell the direction of progression"):
        to_lab_axes(rec, up="z", forward="auto")
    lab = to_lab_axes(rec, up="z", forward="x")
    assert lab.axes == "lab"


# ---------------------------------------------------------------- round trips


@pytest.mark.parametrize("units", ["mm", "m"])
def test_c3d_round_trip_with_gaps_and_events(tmp_path, units):
    m = _markers()
    m["RHEE"][5:8] = np.nan  # NaN gap
    m["RTOE"][10] = 0.0  # an exporter's (0, 0, 0)
    path = write_c3d(tmp_path / "t.c3d", m, 100.0, units=units, events=[("Foot Strike", "Right", 0.12)], first_frame=3)
    rec = read_c3d(path)
    assert rec.units == units and rec.rate == 100.0 and rec.first_frame == 3
    assert rec.missing == {"RHEE": 3, "RTOE": 1}
    ok = ~np.isnan(m["RHEE"][:, 0])
    # C3D stores float32: relative precision 6e-8
    assert np.allclose(rec.markers["RHEE"][ok], m["RHEE"][ok], rtol=2e-7, atol=0)
    assert rec.events[0].label == "Foot Strike" and rec.events[0].context == "Right"
    # frame 3 is at 0.02 s, so 0.12 s is data index 10
    assert rec.event_frames("foot strike", "right")[0] == pytest.approx(10.0, abs=1e-4)
    assert not list(tmp_path.glob(".*"))  # no temporary left behind


def test_trc_round_trip(tmp_path):
    m = _markers()
    m["RTOE"][3] = np.nan
    rec = read_trc(write_trc(tmp_path / "t.trc", m, 100.0, units="mm"))
    assert rec.missing == {"RHEE": 0, "RTOE": 1}
    assert np.allclose(rec.markers["RHEE"], m["RHEE"], atol=1e-12)


@pytest.mark.parametrize("sep", ["_", ".", " ", ":"])
def test_wide_csv_spellings(tmp_path, sep):
    m = _markers()
    cols = {"time": np.arange(40) / 50.0}
    for name, xyz in m.items():
        for k, axis in enumerate("xyz" if sep == "." else "XYZ"):
            cols[f"{name}{sep}{axis}"] = xyz[:, k] * 1000
    pd.DataFrame(cols).to_csv(tmp_path / "t.csv", index=False)
    rec = read_recording(tmp_path / "t.csv", units="mm")
    assert rec.rate == pytest.approx(50.0)
    assert np.allclose(rec.markers["RTOE"], m["RTOE"], atol=1e-12)


def test_fill_gaps_short_filled_long_reported():
    t = np.arange(100) / 100.0
    xyz = np.column_stack([np.sin(t), np.cos(t), t**3])
    gappy = xyz.copy()
    gappy[20:25] = np.nan  # 0.05 s: filled
    gappy[50:70] = np.nan  # 0.2 s: left
    rec, report = fill_gaps(Recording({"A": gappy}, rate=100.0), max_gap_s=0.1)
    assert report["A"].filled == ((20, 5),) and report["A"].left == ((50, 20),)
    assert np.abs(rec.markers["A"][20:25] - xyz[20:25]).max() < 1e-6
    assert np.isnan(rec.markers["A"][50:70]).all()
    assert rec.missing["A"] == 20


def test_lab_axes_opensim_y_up():
    rec = Recording({"A": np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 4.0]])}, rate=1.0)
    lab = to_lab_axes(rec, up="y", forward="z")
    assert np.allclose(lab.markers["A"][0], [3.0, 1.0, 2.0])  # X=file z, Y=file x (left), Z=file y
    with pytest.raises(ValueError, match="must be one of"):
        to_lab_axes(rec, up="w")
    with pytest.raises(ValueError, match="different axes"):
        to_lab_axes(rec, up="z", forward="-z")


# ---------------------------------------------------------------- untrusted files


def test_truncated_c3d_is_one_clear_error(tmp_path):
    cut = tmp_path / "cut.c3d"
    cut.write_bytes(CMJ_C3D.read_bytes()[:40_000])
    with pytest.raises(ValueError, match=r"cut\.c3d: truncated C3D file.*1600 frames"):
        read_c3d(cut)


def test_byte_flipped_c3d_never_crashes_the_run(tmp_path):
    """Byte flips in the header and parameter section of a real file: each copy reads or is one clear error.

    Read through IsolatedReader (as the commands do): ezc3d 1.7.2 segfaults on some
    corrupted files that pass every check made before it reads them.
    """
    raw = CMJ_C3D.read_bytes()
    rng = np.random.default_rng(0)
    outcomes = []
    with IsolatedReader() as read:
        for k in range(8):
            bad = bytearray(raw)
            for i in rng.integers(0, 15_000, size=4):  # header + parameter section (28 blocks)
                bad[i] ^= int(rng.integers(1, 256))
            path = tmp_path / f"flip{k}.c3d"
            path.write_bytes(bytes(bad))
            try:
                outcomes.append(read(path).n_frames)
            except ValueError as exc:
                assert str(path) in str(exc) and "\n" not in str(exc)
                outcomes.append("error")
        # one byte that makes ezc3d 1.7.2 crash the interpreter (found by a byte-flip campaign)
        bad = bytearray(raw)
        bad[7792] = 193
        crash = tmp_path / "crash.c3d"
        crash.write_bytes(bytes(bad))
        with pytest.raises(ValueError, match="crash.c3d"):
            read(crash)
        assert read(CMJ_C3D).n_frames == 1600  # the reader is back for the next file
    assert "error" in outcomes


def test_corrupted_parameter_counts_are_refused_before_ezc3d(tmp_path):
    raw = bytearray(CMJ_C3D.read_bytes())
    at = raw.index(b"OFFSET")  # ANALOG:OFFSET renamed: ezc3d 1.7.2 would dereference it blindly
    raw[at : at + 6] = b"OFFCET"
    (tmp_path / "a.c3d").write_bytes(bytes(raw))
    with pytest.raises(ValueError, match="ANALOG:OFFSET is missing"):
        read_c3d(tmp_path / "a.c3d")


def test_not_a_c3d(tmp_path):
    p = tmp_path / "x.c3d"
    p.write_text("hello" * 200)
    with pytest.raises(ValueError, match="not a C3D file"):
        read_c3d(p)


def test_ragged_trc_row(tmp_path):
    path = write_trc(tmp_path / "t.trc", _markers(), 100.0)
    lines = path.read_text().splitlines()
    lines[8] = "\t".join(lines[8].split("\t")[:-2])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"line 9: ragged row"):
        read_trc(path)


def test_text_in_csv_number_column(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("time,A_X,A_Y,A_Z\n0,1,2,3\n0.01,1,oops,3\n0.02,1,2,3\n")
    with pytest.raises(ValueError, match=r"line 3, column 3: 'oops' is not a number"):
        read_csv(p, units="mm")


def test_csv_needs_units_and_known_columns(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("time,A_X,A_Y,A_Z\n0,1,2,3\n0.01,1,2,3\n")
    with pytest.raises(ValueError, match="does not say its units"):
        read_csv(p)
    p.write_text("time,A_X,A_Y,A_Z,comment\n0,1,2,3,a\n0.01,1,2,3,b\n")
    with pytest.raises(ValueError, match="column 5 \\('comment'\\)"):
        read_csv(p, units="mm")


_CURVES_SCRIPT = """import sys
import mocapfda.cli

with open({runs!r}, "a") as fh:  # one line per execution of the script's top level
    fh.write("ran\\n")
{indent}sys.exit(mocapfda.cli.main(["curves", "--model", {model!r}, {file!r}, "--out", {out!r},
{indent}    "--subject-re", "(treadmill)", "--session-re", "(events)", "--trial-re", "(c3d)",
{indent}    "--progress", "off", "--no-figures"]))
"""


def _run_script(tmp_path: Path, name: str, guarded: bool) -> tuple[object, Path]:
    import os
    import subprocess
    import sys

    out = tmp_path / f"out_{name}"
    body = _CURVES_SCRIPT.format(
        indent="    " if guarded else "",
        model=str(Path(__file__).parent / "data" / "models" / "treadmill_knee.toml"),
        file=str(TREADMILL),
        out=str(out),
        runs=str(tmp_path / f"{name}.runs"),
    )
    if guarded:
        body = body.replace("\n    sys.exit", '\nif __name__ == "__main__":\n    sys.exit', 1)
    script = tmp_path / f"{name}.py"
    script.write_text(body)
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[1])}
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    return proc, out


@pytest.mark.slow
def test_a_script_without_the_main_guard_reads_its_files_and_runs_once(tmp_path):
    """A script calling mocapfda.cli.main at its top level, without the __main__ guard (issue 10).

    A multiprocessing child (spawn, forkserver) imports the calling script again: before, every good
    file was then reported as corrupted, and the script's top level ran a second time in the child.
    The reader's child is a fresh interpreter now, so the script works and runs once.
    """
    for name, guarded in (("unguarded", False), ("guarded", True)):
        proc, out = _run_script(tmp_path, name, guarded=guarded)
        text = proc.stdout + proc.stderr
        assert proc.returncode == 0, text
        assert "corrupted" not in text and "FAILED" not in text and "could not start" not in text
        assert (out / "curves.parquet").exists()
        assert (tmp_path / f"{name}.runs").read_text().splitlines() == ["ran"]  # the top level ran once


def _child_file(folder: Path, name: str = "treadmill_events") -> Path:
    """A file IsolatedReader sends to its child (a TRC; float C3D files are read in-process): real markers."""
    rec = read_c3d(TREADMILL)
    return write_trc(folder / f"{name}.trc", {n: rec.markers[n][:200] for n in list(rec.markers)[:8]}, rec.rate)


def test_isolated_reader_reads_float_c3d_in_process_and_the_rest_in_its_child(tmp_path):
    with IsolatedReader() as read:
        rec = read(TREADMILL)  # Intel-order float C3D: numpy, no ezc3d, nothing to isolate
        assert read._proc is None
        ref = read_c3d(TREADMILL)
        assert list(rec.markers) == list(ref.markers) and rec.events == ref.events
        assert all(np.array_equal(rec.markers[n], ref.markers[n], equal_nan=True) for n in ref.markers)
        trc = read(_child_file(tmp_path))
        assert read._proc is not None and trc.rate == ref.rate  # a TRC: read by the child


def test_reader_start_timeout_is_a_start_error_not_a_file_error(tmp_path):
    from mocapfda.io import ReaderStartError

    path = _child_file(tmp_path)
    with IsolatedReader(start_timeout_s=0.0) as read:
        with pytest.raises(
            ReaderStartError, match=r"did not report ready within 0 s.*not a fault of the files"
        ) as info:
            read(path)
    assert str(path) not in str(info.value) and "corrupted" not in str(info.value)


@pytest.mark.parametrize("command", ["curves", "angles"])
def test_commands_stop_once_when_the_reader_cannot_start(command, tmp_path, capsys, monkeypatch):
    from mocapfda.cli import main
    from mocapfda.io import ReaderStartError

    def refuse(self):
        raise ReaderStartError("the file reader's child process could not start (test)")

    monkeypatch.setattr(IsolatedReader, "_start", refuse)
    model = str(Path(__file__).parent / "data" / "models" / "treadmill_knee.toml")
    files = [_child_file(tmp_path, "treadmill_events"), _child_file(tmp_path, "vicon_CMJ")]  # read by the child
    argv = [command, "--model", model, str(files[0]), str(files[1]), "--out", str(tmp_path / "o")]
    if command == "curves":
        argv += [
            "--subject-re",
            "(\\w+)_",
            "--session-re",
            "(\\w+)",
            "--trial-re",
            "(treadmill|CMJ)",
            "--progress",
            "off",
        ]
    else:
        argv = argv[:4] + argv[5:]  # angles takes one file
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("could not start") == 1 and "FAILED" not in err and "corrupted" not in err
    assert not (tmp_path / "o").exists()  # stopped before any result: no empty output folder


def test_isolated_reader_doctest(monkeypatch):
    import doctest

    import mocapfda.io._isolated

    monkeypatch.chdir(Path(__file__).parents[1])  # the example reads the shipped real recording
    result = doctest.testmod(mocapfda.io._isolated)
    assert result.attempted >= 2 and result.failed == 0


def test_a_mocapfda_folder_in_the_current_directory_does_not_shadow_the_readers_own(tmp_path, monkeypatch):
    # e.g. running an installed mocapfda from inside a clone of an older version
    stub = tmp_path / "mocapfda" / "io"
    stub.mkdir(parents=True)
    (tmp_path / "mocapfda" / "__init__.py").write_text("")
    (stub / "__init__.py").write_text("raise ImportError('the shadow mocapfda in the current directory')\n")
    path = _child_file(tmp_path)
    monkeypatch.chdir(tmp_path)
    with IsolatedReader() as read:
        rec = read(path)
        assert read._proc is not None  # the child read it
    assert rec.rate == 100.0
