"""The numpy reader of float C3D files (``mocapfda.io._c3d._read_float_c3d``) against ezc3d, on every C3D held.

The reader replaces ezc3d for Intel-order float files (most of ``mocapfda curves``' time per file was
ezc3d's parse); ezc3d is the reference here: the same points (NaN where a sample is missing), the same
parameter values for every parameter the file holds, and the same :class:`~mocapfda.io.Recording`.
"""

from __future__ import annotations

import struct
from pathlib import Path

import ezc3d
import numpy as np
import pytest

from mocapfda._seeds import as_generator
from mocapfda.io import read_c3d, write_c3d
from mocapfda.io._c3d import _check_header, _from_ezc3d, _read_float_c3d

HERE = Path(__file__).parent
REAL = sorted((HERE / "data" / "real").glob("*.c3d"))


@pytest.fixture(scope="module")
def written(tmp_path_factory) -> list[Path]:
    """Files ezc3d wrote: gaps, events, a first frame, metres and millimetres, and a simulated gait trial."""
    from mocapfda.simulate.gait import write_gait_c3d

    root = tmp_path_factory.mktemp("fast-c3d")
    rng = as_generator(7)
    x = 0.5 + 0.001 * rng.normal(size=(80, 3))  # slow: no implausible-jump warning
    x[[3, 40, 41]] = np.nan
    out = [
        write_c3d(root / "mm.c3d", {"A": x, "B": x + 1.0}, 120.0, events=[("Foot Strike", "Left", 0.2)], first_frame=9),
        write_c3d(root / "m.c3d", {"A": x[::-1].copy()}, 50.0, units="m"),
    ]
    manifest = write_gait_c3d(root / "gait", n_subjects=1, n_sessions=1, n_trials=1, seed=2)
    out += sorted(manifest.parent.rglob("*.c3d"))
    return out


def _float_files(paths: list[Path]) -> list[Path]:
    return [p for p in paths if (lay := _check_header(p)) is not None and lay.scale < 0]


def _same_value(a: object, b: object) -> bool:
    if isinstance(a, list):
        return a == b
    return np.shape(a) == np.shape(b) and np.array_equal(np.asarray(a), np.asarray(b))


def test_real_files_include_float_ones() -> None:
    assert len(_float_files(REAL)) >= 2  # else the comparisons below would test nothing real


@pytest.mark.parametrize("which", ["real", "written"])
def test_points_and_parameters_equal_ezc3d(which: str, written: list[Path]) -> None:
    for path in _float_files(REAL if which == "real" else written):
        layout = _check_header(path)
        assert layout is not None
        ours = _read_float_c3d(path, layout)
        ref = ezc3d.c3d(str(path))
        assert np.array_equal(ours["data"]["points"], ref["data"]["points"][:3], equal_nan=True), path.name
        assert ours["header"]["points"]["first_frame"] == ref["header"]["points"]["first_frame"]
        compared = 0
        for group, entries in ours["parameters"].items():
            for name, entry in entries.items():
                assert _same_value(entry["value"], ref["parameters"][group][name]["value"]), (path.name, group, name)
                compared += 1
        assert compared > 10


@pytest.mark.parametrize("which", ["real", "written"])
def test_recording_equals_the_ezc3d_read(which: str, written: list[Path]) -> None:
    for path in _float_files(REAL if which == "real" else written):
        layout = _check_header(path)
        assert layout is not None
        ours = read_c3d(path)
        ref = _from_ezc3d(ezc3d.c3d(str(path)), path, layout.n_frames)
        assert list(ours.markers) == list(ref.markers) and list(ours.outputs) == list(ref.outputs)
        for a, b in zip(
            [*ours.markers.values(), *ours.outputs.values()], [*ref.markers.values(), *ref.outputs.values()]
        ):
            assert np.array_equal(a, b, equal_nan=True)
        assert (ours.rate, ours.first_frame, ours.events, ours.units) == (
            ref.rate,
            ref.first_frame,
            ref.events,
            ref.units,
        )
        assert ours.meta == ref.meta


def test_data_start_disagreeing_with_point_data_start_is_refused(written: list[Path], tmp_path: Path) -> None:
    raw = bytearray(written[0].read_bytes())
    (start,) = struct.unpack("<H", raw[16:18])
    raw[16:18] = struct.pack("<H", start - 1)  # the frames would be read one block early
    bad = tmp_path / "moved.c3d"
    bad.write_bytes(bytes(raw))
    with pytest.raises(ValueError, match="POINT:DATA_START"):
        read_c3d(bad)


def test_a_label_that_is_not_text_is_refused(written: list[Path], tmp_path: Path) -> None:
    raw = written[0].read_bytes()
    at = raw.index(b"LABELS")  # POINT:LABELS comes first; its data ("AB") follow the name, type and dims
    data_at = raw.index(b"AB", at + len(b"LABELS"))
    bad = tmp_path / "label.c3d"
    bad.write_bytes(raw[:data_at] + b"\xff" + raw[data_at + 1 :])
    assert ezc3d.c3d(str(bad))["parameters"]["POINT"]["LABELS"]["value"][0] == "\udcff"  # ezc3d's decoding
    with pytest.raises(ValueError, match="point 1's label .* non-printable"):
        read_c3d(bad)
