"""`mocapfda robot-arm`: options, the printed table, summary.json and the figure."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import pytest

from mocapfda.experiments import robot_arm as experiment

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
ROW_KEYS = {"radius_cm", "before_deg", "after_deg", "reduction_pct", "truth_before_deg", "truth_after_deg"}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mocapfda robot-arm")
    experiment.add_arguments(parser)
    return parser


def _run(argv: list[str]) -> int:
    return experiment.run(_parser().parse_args(argv))


def test_module_docstring_is_the_subcommand_description():
    first = experiment.__doc__.splitlines()[0]
    assert "robot-arm" in first and "Table I" in first


def test_writes_summary_with_the_documented_keys(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    out = tmp_path / "ra"
    assert _run(["--sessions", "4", "--seed", "3", "--out", str(out)]) == 0
    data = json.loads((out / "summary.json").read_text())
    assert {"rows", "reference_error_deg", "settings"} <= set(data)
    assert [row["radius_cm"] for row in data["rows"]] == [1.0, 2.0]
    for row in data["rows"]:
        assert ROW_KEYS <= set(row)
        # the reduction is the relative change of the two variations
        assert row["reduction_pct"] == pytest.approx(100 * (row["before_deg"] - row["after_deg"]) / row["before_deg"])
        assert row["before_deg"] > 0 and row["truth_before_deg"] > 0
    s = data["settings"]
    assert (s["n_sessions"], s["seed"], s["n_components"], s["noise_lateral_mm"]) == (4, 3, 1, 0.05)
    assert s["noise_depth_mm"] == pytest.approx(0.3)
    # with noise on, the reference differs from the programme by a little noise, not by nothing
    assert 1e-4 < data["reference_error_deg"] < 0.5
    png = (out / "robot_arm_curves.png").read_bytes()
    assert png[:8] == PNG_MAGIC and len(png) > 10_000
    printed = capsys.readouterr().out
    for paper_number in ("2.02", "0.76", "5.69", "2.10"):
        assert paper_number in printed  # the paper's Table I is printed next to ours
    assert f"{data['rows'][1]['before_deg']:.2f}" in printed


def test_noise_off_gives_reference_at_rounding_level(tmp_path: Path):
    out = tmp_path / "clean"
    argv = [
        "--radius-cm",
        "2",
        "--sessions",
        "3",
        "--noise-mm",
        "0",
        "--components",
        "2",
        "--uncentred",
        "--hinge-marker-on",
        "rb2",
    ]
    assert _run(argv + ["--out", str(out)]) == 0
    data = json.loads((out / "summary.json").read_text())
    assert data["reference_error_deg"] < 1e-9
    assert [row["radius_cm"] for row in data["rows"]] == [2.0]
    assert data["settings"]["centering"] is False and data["settings"]["n_components"] == 2
    assert data["settings"]["geometry"]["hinge_marker_body"] == "rb2"


def test_rigid_frames_make_the_error_a_constant_the_centred_filter_keeps(tmp_path: Path):
    """Hinge marker on RB2: each session is reference + a constant, so one centred mode keeps it all."""
    out = tmp_path / "rigid"
    argv = ["--radius-cm", "1", "--sessions", "5", "--noise-mm", "0", "--hinge-marker-on", "rb2"]
    assert _run(argv + ["--out", str(out)]) == 0
    row = json.loads((out / "summary.json").read_text())["rows"][0]
    assert row["before_deg"] > 0.1
    assert abs(row["reduction_pct"]) < 0.5


def test_zero_components_keeps_the_mean_only(tmp_path: Path, capsys):
    """L = 0: every session becomes the sessions' mean; uncentred there is nothing to keep."""
    out = tmp_path / "mean"
    assert _run(["--radius-cm", "1", "--sessions", "4", "--noise-mm", "0", "--components", "0", "--out", str(out)]) == 0
    row = json.loads((out / "summary.json").read_text())["rows"][0]
    one = tmp_path / "one"
    assert _run(["--radius-cm", "1", "--sessions", "4", "--noise-mm", "0", "--out", str(one)]) == 0
    row_l1 = json.loads((one / "summary.json").read_text())["rows"][0]
    assert row["before_deg"] == row_l1["before_deg"]
    assert row["after_deg"] < row_l1["after_deg"]  # the mean is the limit of pulling sessions together
    capsys.readouterr()
    assert _run(["--components", "0", "--uncentred", "--out", str(tmp_path / "u")]) == 2
    assert "--components 0 with --uncentred keeps nothing" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--sessions", "0"], "positive integer"),
        (["--components", "-1"], "non-negative integer"),
        (["--noise-mm", "-0.1"], "non-negative number"),
        (["--radius-cm", "one"], "non-negative number"),
        ([], "--out"),
    ],
)
def test_bad_options_are_rejected_by_the_parser(argv, message, capsys, tmp_path):
    if argv:
        argv = argv + ["--out", str(tmp_path)]
    with pytest.raises(SystemExit) as exc:
        _parser().parse_args(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_out_must_be_a_directory_and_one_session_is_refused(tmp_path: Path, capsys):
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    assert _run(["--out", str(a_file)]) == 2
    assert "not a folder" in capsys.readouterr().err
    assert _run(["--sessions", "1", "--out", str(tmp_path / "one")]) == 2
    assert "--sessions 1" in capsys.readouterr().err
    assert not (tmp_path / "one").exists()  # a refused run leaves no empty folder


def test_console_entry_point_runs_the_subcommand(tmp_path: Path):
    out = tmp_path / "cli"
    proc = subprocess.run(
        [sys.executable, "-m", "mocapfda", "robot-arm", "--radius-cm", "1", "--sessions", "3", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=Path(__file__).resolve().parents[1],
    )
    assert proc.returncode == 0, proc.stderr
    assert "paper" in proc.stdout
    assert json.loads((out / "summary.json").read_text())["rows"][0]["radius_cm"] == 1.0


def test_report_helpers_validate_and_convert():
    import math

    import numpy as np

    from mocapfda.experiments import _report

    with pytest.raises(ValueError, match="2 cells"):
        _report.format_table(["a", "b"], [[1]])
    with pytest.raises(ValueError, match="one format per column"):
        _report.format_table(["a", "b"], [[1, 2]], floatfmt=[".1f"])
    with pytest.raises(TypeError, match="JSON"):
        _report.to_jsonable({"x": object()})
    assert _report.to_jsonable({"a": (np.float32(0.5), np.nan, np.bool_(True))}) == {"a": [0.5, None, True]}
    assert math.isnan(_report.reduction_pct(0.0, 1.0))
    assert _report.reduction_pct(4.0, 1.0) == 75.0
    table = _report.format_table(["name", "x"], [["a", 1.0], ["bb", float("nan")]], floatfmt=".3f")
    assert table.splitlines()[2:] == ["a     1.000", "bb        -"]
