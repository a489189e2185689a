"""`mocapfda angles`, `curves`, `filter` on files, and the simulations written as C3D (`--write-c3d`)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mocapfda.cli import main
from mocapfda.io import Recording
from mocapfda.model import load_model
from mocapfda.sessions import (
    curves_to_fdatagrid,
    process_recording,
    read_curves,
    static_calibration,
)

HERE = Path(__file__).parent
TREADMILL = HERE / "data" / "real" / "treadmill_events.c3d"
KNEE_MODEL = HERE / "data" / "models" / "treadmill_knee.toml"


def _as_stored(rec: Recording) -> Recording:
    """The recording as a C3D file in mm holds it: float32 millimetres."""
    return rec.with_markers({k: np.float32(v / 0.001).astype(np.float64) * 0.001 for k, v in rec.markers.items()})


@pytest.fixture(scope="module")
def robot_files(tmp_path_factory):
    from mocapfda.experiments.robot_arm import write_robot_arm_c3d

    root = tmp_path_factory.mktemp("robot")
    manifest = write_robot_arm_c3d(root / "c3d", radii=(1.0,), n_sessions=3, seed=0)
    assert main(["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(root / "out")]) == 0
    return root, manifest


def test_robot_arm_files_give_the_in_memory_curves(robot_files):
    from mocapfda.experiments.robot_arm import robot_arm_session_curves, simulate_radius

    root, _ = robot_files
    table = read_curves(root / "out" / "curves.parquet")
    fd = curves_to_fdatagrid(table, "elbow.flexion")
    assert fd.sample_names == ("r1cm/ref", "r1cm/01", "r1cm/02", "r1cm/03")
    # the experiment's own in-memory curves: equal up to C3D's float32 storage
    mem = robot_arm_session_curves(1.0, n_sessions=3, seed=0)
    assert np.abs(fd.data_matrix[1:, :, 0] - mem.sessions).max() < 1e-4
    assert np.abs(fd.data_matrix[0, :, 0] - mem.reference).max() < 1e-4
    # the same recordings as stored, through the in-memory pipeline: identical to 1e-9 deg
    ref, rec = simulate_radius(1.0, 3, 0)
    model = load_model("robot_arm")
    recs = [ref.recordings()[0]] + rec.recordings()
    mem_tables = [
        process_recording(_as_stored(r), model).table("r1cm", s, "T1") for r, s in zip(recs, ["ref", "01", "02", "03"])
    ]
    mem_fd = curves_to_fdatagrid(pd.concat(mem_tables), "elbow.flexion")
    assert np.abs(fd.data_matrix - mem_fd.data_matrix).max() < 1e-9
    report = json.loads((root / "out" / "cycles.json").read_text())
    assert report["processed"] == 4 and report["failed"] == []
    assert {r["cycles_found"] for r in report["per_file"]} == {5}
    assert (root / "out" / "elbow.flexion.png").stat().st_size > 0


def test_gait_files_through_the_lower_limb_model(tmp_path):
    """Simulated gait as C3D + static trials -> mocapfda curves == the simulation's session curves."""
    from mocapfda.experiments.gait.curves import gait_session_curves
    from mocapfda.simulate.gait import write_gait_c3d

    manifest = write_gait_c3d(tmp_path / "c3d", n_subjects=1, n_sessions=2, n_trials=1, seed=3)
    assert (tmp_path / "c3d" / "S01" / "static.c3d").is_file()
    assert (
        main(
            [
                "curves",
                "--model",
                "lower_limb",
                "--manifest",
                str(manifest),
                "--out",
                str(tmp_path / "out"),
                "--no-figures",
            ]
        )
        == 0
    )
    table = read_curves(tmp_path / "out" / "curves.parquet")
    mem = gait_session_curves(n_subjects=1, n_sessions=2, n_trials=1, seed=3)
    # the simulation's own float64 curves: equal up to C3D's float32 storage (measured: 9e-5 deg at most)
    for k, var in enumerate(mem.variables):
        fd = curves_to_fdatagrid(table, var.replace("_", "."))
        assert np.abs(fd.data_matrix[..., 0] - mem.sessions[0, :, :, k]).max() < 2e-4, var
    # the same recordings as stored (float32 mm), static trial included, through the in-memory pipeline:
    # identical to 1e-9 deg, so the files path adds nothing but the storage rounding
    from mocapfda._seeds import child, root_seed
    from mocapfda.sessions import session_curves
    from mocapfda.simulate.gait import draw_subjects, static_recording, subject_markers, trial_recordings

    root = root_seed(3)
    subj = draw_subjects(1, seed=np.random.default_rng(child(root, 0)))[0]
    trials, _, placed = subject_markers(subj, root, 2, 1, 2.0)
    model = load_model("lower_limb")
    calibration = static_calibration(_as_stored(static_recording(subj.model)), model)
    tables = [
        process_recording(_as_stored(rec), model, calibration=calibration).table("S01", f"{k + 1:02d}", "T1")
        for k, rec in enumerate(trial_recordings(placed, subj.model, trials.fs))
    ]
    replay = session_curves(pd.concat(tables, ignore_index=True))
    for var in model.variables:
        files_fd, replay_fd = curves_to_fdatagrid(table, var), curves_to_fdatagrid(replay, var)
        assert files_fd.sample_names == replay_fd.sample_names
        assert np.abs(files_fd.data_matrix - replay_fd.data_matrix).max() < 1e-9, var


def test_bad_files_one_line_each_and_the_run_goes_on(robot_files, tmp_path, capsys):
    root, _ = robot_files
    files = sorted((root / "c3d").rglob("T1.c3d"))
    good = files[0]
    cut = tmp_path / "cut.c3d"
    cut.write_bytes(good.read_bytes()[:20_000])
    text = tmp_path / "notes.csv"
    text.write_text("time,A_X,A_Y,A_Z\n0,1,2,3\n0.01,1,x,3\n")
    argv = ["curves", "--model", "robot_arm", str(good), str(cut), str(text), "--units", "mm", "--out"]
    capsys.readouterr()
    assert main(argv + [str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert f"FAILED {cut}: truncated C3D file" in err
    assert f"FAILED {text}: line 3, column 3: 'x' is not a number" in err
    assert "2 file(s) failed" in err and "Traceback" not in err
    report = json.loads((tmp_path / "out" / "cycles.json").read_text())
    assert report["processed"] == 1 and len(report["failed"]) == 2
    assert read_curves(tmp_path / "out" / "curves.parquet")["trial"].unique().tolist() == ["T1"]
    # --strict stops at the first failure
    assert main(argv + [str(tmp_path / "strict"), "--strict"]) == 1
    report = json.loads((tmp_path / "strict" / "cycles.json").read_text())
    assert report["processed"] == 1 and len(report["failed"]) == 1


def test_output_folder_checked_before_work(robot_files, tmp_path, capsys):
    root, manifest = robot_files
    out = root / "out"
    assert main(["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(out)]) == 2
    assert "already holds curves.parquet" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert main(["curves", "--model", "robot_arm", "--manifest", str(manifest), "--out", str(tmp_path / "file")]) == 2
    assert "is not a folder" in capsys.readouterr().err
    again = tmp_path / "again"
    shutil.copytree(out, again)
    assert (
        main(
            [
                "curves",
                "--model",
                "robot_arm",
                "--manifest",
                str(manifest),
                "--out",
                str(again),
                "--overwrite",
                "--no-figures",
            ]
        )
        == 0
    )
    assert not [p for p in again.iterdir() if p.name.startswith(".")]  # no temporaries left


def test_bad_model_and_manifest_exit_2(tmp_path, capsys):
    bad = tmp_path / "m.toml"
    bad.write_text('[model]\nname = "x"\n[segments.a]\nz_start = "A"\n')
    assert main(["curves", "--model", str(bad), str(TREADMILL), "--out", str(tmp_path / "o")]) == 2
    assert "lacks z_end" in capsys.readouterr().err
    man = tmp_path / "man.csv"
    man.write_text("file,subject\nx.c3d,S1\n")
    assert main(["curves", "--model", "robot_arm", "--manifest", str(man), "--out", str(tmp_path / "o2")]) == 2
    assert "lacks column(s) ['session', 'trial']" in capsys.readouterr().err


def test_path_regexes(tmp_path, robot_files):
    root, _ = robot_files
    src = sorted((root / "c3d").rglob("T1.c3d"))[1]
    dst = tmp_path / "P07" / "visit2" / "walk_3.c3d"
    dst.parent.mkdir(parents=True)
    shutil.copy(src, dst)
    argv = [
        "curves",
        "--model",
        "robot_arm",
        str(dst),
        "--subject-re",
        r"(P\d+)",
        "--session-re",
        r"visit(\d+)",
        "--trial-re",
        r"walk_(\d+)",
        "--out",
        str(tmp_path / "out"),
        "--no-figures",
    ]
    assert main(argv) == 0
    tab = read_curves(tmp_path / "out" / "curves.csv")
    assert tab[["subject", "session", "trial"]].drop_duplicates().values.tolist() == [["P07", "2", "3"]]


def test_angles_command_on_the_real_treadmill(tmp_path):
    assert main(["angles", "--model", str(KNEE_MODEL), str(TREADMILL), "--out", str(tmp_path)]) == 0
    df = pd.read_csv(tmp_path / "angles.csv")
    assert list(df.columns) == ["time", "knee_r.flexion", "knee_r.adduction", "knee_r.rotation"]
    # the file's clock: its first frame is frame 45 at 100 Hz, the clock its events use (issue 24, item 8)
    assert len(df) == 1206 and df["time"].iloc[0] == pytest.approx(0.44) and df["time"].iloc[1] == pytest.approx(0.45)
    assert (tmp_path / "angles.png").stat().st_size > 0


def test_filter_command(robot_files, tmp_path, capsys):
    root, _ = robot_files
    out = tmp_path / "f"
    assert main(["filter", str(root / "out" / "curves.parquet"), "--out", str(out), "--components", "1"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    group = summary["variables"]["elbow.flexion"]["r1cm"]
    # the printed line is the summary's reduction, for the one group
    said = capsys.readouterr().out
    assert (
        f"elbow.flexion: between-session variance reduced by {group['reduction_pct']:.1f} % (mean over 1 group(s))"
        in said
    )
    assert group["sessions"] == 4 and group["variance_after"] < group["variance_before"]
    filtered = read_curves(out / "curves.parquet")
    assert set(filtered["cycle"]) == {-1} and set(filtered["trial"]) == {""}
    # the filter keeps the sessions' mean (centred f-PCA)
    before = curves_to_fdatagrid(read_curves(root / "out" / "curves.parquet"), "elbow.flexion").data_matrix
    after = curves_to_fdatagrid(filtered, "elbow.flexion").data_matrix
    assert np.allclose(before.mean(axis=0), after.mean(axis=0), atol=1e-8)
    assert main(["filter", str(tmp_path / "none.parquet"), "--out", str(tmp_path / "g")]) == 2
    # a proportion of variance, and the remove-dominant reading
    minor = tmp_path / "minor"
    argv = ["filter", str(root / "out" / "curves.parquet"), "--out", str(minor), "--components", "0.9"]
    assert main([*argv, "--keep", "minor", "--no-figures"]) == 0
    summary = json.loads((minor / "summary.json").read_text())
    assert summary["keep"] == "minor" and summary["n_components"] == 0.9
    with pytest.raises(SystemExit):
        main(["filter", "x.parquet", "--out", str(tmp_path / "h"), "--components", "1.5"])


def test_filter_into_the_folder_of_its_input_is_refused_even_with_overwrite(robot_files, tmp_path, capsys):
    root, _ = robot_files
    work = tmp_path / "work"
    shutil.copytree(root / "out", work)
    source = work / "curves.parquet"
    before = source.read_bytes()
    capsys.readouterr()
    assert main(["filter", str(source), "--out", str(work), "--overwrite", "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert f"its curves.parquet is the input {source}" in err and "pick another --out" in err
    assert source.read_bytes() == before  # the cycle table is untouched
    # a recording in the output folder of `angles`, under the name angles.csv, likewise
    rec = tmp_path / "angles.csv"
    rec.write_text("time,A_X,A_Y,A_Z\n0,1,2,3\n")
    argv = ["angles", str(rec), "--model", "robot_arm", "--out", str(tmp_path), "--overwrite"]
    assert main(argv) == 2
    assert "is the input" in capsys.readouterr().err


def test_interrupted_write_leaves_no_file(tmp_path, monkeypatch):
    from mocapfda import sessions

    table = process_recording(_robot_one(), load_model("robot_arm")).table("s", "1", "t")

    def broken(self, path, *a, **k):
        Path(path).write_bytes(b"PAR1 half")
        raise KeyboardInterrupt

    monkeypatch.setattr(pd.DataFrame, "to_parquet", broken)
    with pytest.raises(KeyboardInterrupt):
        sessions.write_curves(table, tmp_path / "curves.parquet")
    assert list(tmp_path.iterdir()) == []


def _robot_one() -> Recording:
    from mocapfda.simulate.robot_arm import simulate_robot_arm

    return simulate_robot_arm(n_sessions=1, radius_m=0.01, noise_mm=0.05, seed=0).recordings()[0]


def test_static_calibration_recovers_the_gait_model():
    from mocapfda.simulate.gait import draw_subjects, static_recording
    from mocapfda.simulate.gait_model import SEGMENTS

    model = draw_subjects(1, seed=0)[0].model
    cal = static_calibration(static_recording(model), load_model("lower_limb"))
    for k, seg in enumerate(SEGMENTS):
        assert np.abs(cal[seg] - model.calibration[k]).max() < 1e-12


def test_robot_arm_command_writes_c3d(tmp_path, capsys):
    argv = ["robot-arm", "--radius-cm", "1", "--sessions", "3", "--out", str(tmp_path / "run")]
    assert main([*argv, "--write-c3d", str(tmp_path / "c3d")]) == 0
    manifest = pd.read_csv(tmp_path / "c3d" / "manifest.csv", dtype=str)
    assert manifest[["subject", "session"]].values.tolist() == [
        ["r1cm", "ref"],
        ["r1cm", "01"],
        ["r1cm", "02"],
        ["r1cm", "03"],
    ]
    assert all((tmp_path / "c3d" / f).is_file() for f in manifest["file"])
    assert "manifest.csv" in capsys.readouterr().out


def test_a_failure_line_leads_with_the_recording_even_when_the_model_file_is_at_fault(tmp_path, capsys):
    rec = tmp_path / "S1_01_T1.csv"
    rec.write_text("time,A_X,A_Y,A_Z\n0,1,2,3\n0.01,1,2,3\n")
    argv = ["curves", "--model", "robot_arm", str(rec), "--units", "mm", "--out", str(tmp_path / "o")]
    capsys.readouterr()
    assert main([*argv, "--progress", "off"]) == 1
    err = capsys.readouterr().err
    assert f"FAILED {rec}: " in err and "robot_arm.toml: segments." in err and "names marker" in err


def test_filter_command_with_the_placement_method(robot_files, tmp_path, capsys):
    root, _ = robot_files
    source = str(root / "out" / "curves.parquet")
    out = tmp_path / "placement"
    argv = ["filter", source, "--out", str(out), "--method", "placement", "--model", "robot_arm", "--no-figures"]
    assert main(argv) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "placement" and set(summary["placement_share"]["r1cm"]) == {"elbow"}
    share = summary["placement_share"]["r1cm"]["elbow"]
    assert 0.0 < share <= 1.0
    before = curves_to_fdatagrid(read_curves(source), "elbow.flexion").data_matrix
    after = curves_to_fdatagrid(read_curves(out / "curves.parquet"), "elbow.flexion").data_matrix
    assert after.shape == before.shape and np.var(after, axis=0).mean() < np.var(before, axis=0).mean()
    capsys.readouterr()
    # angles not named by their axes need the model that computed them: refused, with what to do
    assert main(["filter", source, "--out", str(tmp_path / "nomodel"), "--method", "placement"]) == 1
    assert "pass --model" in capsys.readouterr().err
    assert main([*argv[:3], str(tmp_path / "dask"), *argv[4:], "--scheduler", "sync"]) == 2
    assert "in memory only" in capsys.readouterr().err


def test_filter_refuses_components_that_keep_every_mode(robot_files, tmp_path, capsys):
    """Two sessions have one centred mode: keeping it keeps everything, which must not pass as a 0 % result."""
    from mocapfda.sessions import write_curves

    root, _ = robot_files
    table = read_curves(root / "out" / "curves.parquet")
    two = table[table["session"].isin(sorted(set(table["session"]))[:2])]
    source = tmp_path / "two.parquet"
    write_curves(two, source)
    capsys.readouterr()
    assert main(["filter", str(source), "--out", str(tmp_path / "f"), "--components", "1", "--no-figures"]) == 1
    err = capsys.readouterr().err
    assert "keeps every mode of variation" in err and "--keep minor" in err
    # removing the one mode, or keeping the mean only, is a real filter
    assert main(["filter", str(source), "--out", str(tmp_path / "m"), "--keep", "minor", "--no-figures"]) == 0
    assert main(["filter", str(source), "--out", str(tmp_path / "z"), "--components", "0", "--no-figures"]) == 0


def test_commands_draw_without_switching_the_matplotlib_backend(robot_files, tmp_path, monkeypatch):
    """A notebook's inline backend must survive `mocapfda angles/curves/filter` run in its process."""
    import matplotlib

    root, manifest = robot_files
    calls = []
    monkeypatch.setattr(matplotlib, "use", lambda *a, **k: calls.append(a))
    before = matplotlib.get_backend()
    c3d = sorted((root / "c3d").rglob("*.c3d"))[0]
    assert main(["angles", "--model", "robot_arm", str(c3d), "--out", str(tmp_path / "a")]) == 0
    assert main(["filter", str(root / "out" / "curves.parquet"), "--out", str(tmp_path / "f")]) == 0
    assert (tmp_path / "a" / "angles.png").stat().st_size > 1000 and list((tmp_path / "f").glob("*.png"))
    assert calls == [] and matplotlib.get_backend() == before
