"""The CLI's answers to bad output folders, broken pipes and meaningless settings: one line, exit 2, no leftovers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from mocapfda import cli
from mocapfda.cli import OutputFolderError, check_out_dir, main

ROOT = Path(__file__).resolve().parents[1]
# the cheapest runs of each experiment (validation happens before any simulation anyway)
FAST = {
    "robot-arm": ["robot-arm", "--radius-cm", "1", "--sessions", "3"],
    "gait": ["gait", "--subjects", "1", "--sessions", "3", "--trials", "1", "--no-progress", "--no-figures"],
}


def _err_line(capsys: pytest.CaptureFixture[str]) -> str:
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err  # one line, no traceback
    assert "Traceback" not in captured.err
    return lines[0]


@pytest.mark.parametrize("command", sorted(FAST))
@pytest.mark.parametrize(
    "make_out, message",
    [
        (lambda tmp: "", "--out is empty"),
        (lambda tmp: "/proc/mocapfda-x", "cannot write"),
        (lambda tmp: (tmp / "f.txt").write_text("x") and str(tmp / "f.txt" / "sub"), "is a file"),
        (lambda tmp: (tmp / "g.txt").write_text("x") and str(tmp / "g.txt"), "not a folder"),
    ],
    ids=["empty", "proc", "file-parent", "file"],
)
def test_bad_out_is_one_line_exit_2_before_computing(command, make_out, message, tmp_path, capsys, monkeypatch):
    def must_not_run(*args, **kwargs):  # the folder is checked before anything is simulated
        raise AssertionError("simulated before checking --out")

    monkeypatch.setattr(
        f"mocapfda.experiments.{command.replace('-', '_')}.run_{command.replace('-', '_')}", must_not_run
    )
    before = set(os.listdir(tmp_path))
    out = make_out(tmp_path)
    assert main(FAST[command] + ["--out", out]) == 2
    line = _err_line(capsys)
    assert line.startswith(f"mocapfda {command}: error: --out") and message in line
    assert set(os.listdir(tmp_path)) - before <= {"f.txt", "g.txt"}


def test_read_only_folder_is_refused(tmp_path, monkeypatch):
    """A folder where nothing can be created; simulated, since root may write anywhere."""
    ro = tmp_path / "ro"
    ro.mkdir()

    def no_write(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(cli.tempfile, "mkdtemp", no_write)
    with pytest.raises(OutputFolderError, match=r"cannot write in .*ro \(Permission denied\)"):
        check_out_dir(ro / "results")


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root can write into a 0o555 folder")
def test_read_only_folder_is_refused_for_real(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(FAST["robot-arm"] + ["--out", str(ro / "x")]) == 2
        assert "cannot write" in _err_line(capsys)
    finally:
        ro.chmod(0o755)


def test_check_out_dir_refuses_earlier_results_unless_overwrite(tmp_path):
    (tmp_path / "summary.json").write_text("{}")
    with pytest.raises(OutputFolderError, match="--overwrite"):
        check_out_dir(tmp_path, ("summary.json",), overwrite=False)
    assert check_out_dir(tmp_path, ("summary.json",), overwrite=True) == tmp_path
    assert not check_out_dir(tmp_path / "c", create=False).exists()
    made = check_out_dir(tmp_path / "a" / "b")  # created by default
    assert made.is_dir()


@pytest.mark.parametrize(
    "argv, fragments",
    [
        (FAST["robot-arm"][:3] + ["--sessions", "2"], ["--sessions 2 keeps every mode", "--components 0"]),
        (FAST["robot-arm"] + ["--points", "3"], ["--points 3", "a constant", "--points 4"]),
        (FAST["robot-arm"] + ["--components", "100"], ["--components 100", "at most 2", "--components 1 or fewer"]),
        (FAST["robot-arm"] + ["--uncentred", "--components", "3"], ["keeps every mode", "--components 2"]),
        (FAST["gait"] + ["--points", "2"], ["--points 2", "--basis 21", "odd --basis (>= 3)"]),
        (FAST["gait"] + ["--basis", "4"], ["--basis 4", "odd and >= 3"]),
        (FAST["gait"] + ["--components", "100"], ["--components 100", "at most 2"]),
        (FAST["gait"][:3] + ["--sessions", "2", "--trials", "1", "--no-progress"], ["keeps every mode"]),
        (FAST["gait"] + ["--seed", "-1"], ["--seed"]),
        (FAST["robot-arm"] + ["--seed", "-3"], ["--seed"]),
    ],
    ids=lambda v: " ".join(v) if isinstance(v, list) and v and v[0] in FAST else None,
)
def test_meaningless_settings_say_so_and_name_existing_options(argv, fragments, tmp_path, capsys):
    out = tmp_path / "never"
    assert main(argv + ["--out", str(out)]) == 2
    line = _err_line(capsys)
    for fragment in fragments:
        assert fragment in line
    assert not out.exists()  # nothing was created for a refused run
    # every option the advice names is an option of that command
    options = {a for a in line.replace("(", " ").replace(",", " ").split() if a.startswith("--")}
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[argv[0]]
    known = {s for action in sub._actions for s in action.option_strings}
    assert options <= known, options - known


def test_noise_too_large_blames_the_noise(tmp_path, capsys):
    out = tmp_path / "n"
    assert main(["robot-arm", "--radius-cm", "1", "--sessions", "3", "--noise-mm", "100", "--out", str(out)]) == 2
    line = _err_line(capsys)
    assert "--noise-mm" in line and "reference session" in line and "radius" not in line.split("reference")[0]
    assert not out.exists()


def test_piped_into_head_gives_no_traceback_and_complete_files(tmp_path):
    out = tmp_path / "pipe"
    code = (
        "import sys; from mocapfda.cli import main; "
        f"sys.exit(main(['robot-arm', '--radius-cm', '1', '--sessions', '3', '--out', {str(out)!r}]))"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader went away before reading anything, as `| head -0` would
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert proc.returncode == cli.EXIT_BROKEN_PIPE
    # results are written before the table is printed, so the cut printout lost nothing
    assert json.loads((out / "summary.json").read_text())["rows"][0]["radius_cm"] == 1.0
