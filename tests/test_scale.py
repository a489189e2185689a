"""Cohort scale on Dask (mocapfda.scale, `curves`/`filter --scheduler`): files -> dataset, resume, out-of-core f-PCA."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("dask")

from mocapfda.cli import main  # noqa: E402
from mocapfda.sessions import COLUMNS, read_curves  # noqa: E402

KEY = ["subject", "session", "trial", "cycle", "joint", "angle", "pct"]


def _sorted(table: pd.DataFrame) -> pd.DataFrame:
    return table[list(COLUMNS)].sort_values(KEY).reset_index(drop=True)


@pytest.fixture(scope="module")
def gait(tmp_path_factory):
    """Simulated gait C3D: 2 subjects x 3 sessions x 1 trial (3 s), and the in-process run's table."""
    from mocapfda.simulate.gait import write_gait_c3d

    root = tmp_path_factory.mktemp("scale")
    manifest = write_gait_c3d(root / "c3d", n_subjects=2, n_sessions=3, n_trials=1, seed=5, duration_s=3.0)
    args = ["curves", "--model", "lower_limb", "--manifest", str(manifest), "--no-figures", "--progress", "off"]
    assert main([*args, "--out", str(root / "mem")]) == 0
    return root, manifest, args, read_curves(root / "mem" / "curves.parquet")


def test_dataset_equals_the_in_process_table_and_names_the_bad_file(gait, tmp_path, capsys):
    root, manifest, args, mem = gait
    # a broken copy of one trial joins the manifest: reported by name, the others finish
    man = pd.read_csv(manifest, dtype=str, keep_default_na=False)
    bad = tmp_path / "broken.c3d"
    bad.write_bytes((manifest.parent / man.loc[0, "file"]).read_bytes()[:3000])
    extra = man.iloc[[0]].assign(file=str(bad), session="99")
    man2 = tmp_path / "manifest.csv"
    pd.concat(
        [
            man.assign(
                file=[str(manifest.parent / f) for f in man["file"]],
                static=[str(manifest.parent / s) for s in man["static"]],
            ),
            extra.assign(static=str(manifest.parent / extra["static"].iloc[0])),
        ]
    ).to_csv(man2, index=False)
    args2 = [a if a != str(manifest) else str(man2) for a in args]
    code = main([*args2, "--out", str(tmp_path / "out"), "--scheduler", "threads", "--batch-size", "2"])
    err = capsys.readouterr().err
    assert code == 1
    assert "broken.c3d" in err and err.count("failed:") == 1
    ds = tmp_path / "out" / "curves.parquet"
    assert ds.is_dir() and sorted(p.name for p in ds.glob("subject=*")) == ["subject=S01", "subject=S02"]
    # pandas reads the dataset as such (subject from the partition folders)
    assert set(pd.read_parquet(ds)["subject"].astype(str)) == {"S01", "S02"}
    from mocapfda.scale import read_dataset

    got = _sorted(read_dataset(ds))
    want = _sorted(mem)
    pd.testing.assert_frame_equal(got, want, check_dtype=False)
    report = json.loads((tmp_path / "out" / "cycles.json").read_text())
    assert report["processed"] == 6 and [f["file"] for f in report["failed"]] == [str(bad)]
    # the in-memory filter reads the dataset folder too
    assert main(["filter", str(ds), "--out", str(tmp_path / "f"), "--no-figures"]) == 0
    # the dataset filter never replaces its own input, even with --overwrite
    capsys.readouterr()
    argv = ["filter", str(ds), "--out", str(tmp_path / "out"), "--scheduler", "sync", "--by", "none", "--overwrite"]
    assert main(argv) == 2
    assert "is the input" in capsys.readouterr().err
    # nor writes its results into the input dataset's own folder
    assert main(["filter", str(ds), "--out", str(ds), "--scheduler", "sync", "--no-figures"]) == 2
    assert "is inside the input" in capsys.readouterr().err
    assert sorted(p.name for p in ds.iterdir() if not p.name.startswith(("_", "."))) == [
        "subject=S01",
        "subject=S02",
    ]


def test_interrupted_run_continues_without_duplicates(gait, tmp_path):
    root, manifest, args, mem = gait
    out = tmp_path / "out"
    ds = out / "curves.parquet"
    cmd = [sys.executable, "-m", "mocapfda", *args, "--out", str(out), "--scheduler", "sync", "--batch-size", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if (ds / "_batches").is_dir() and any((ds / "_batches").glob("*.json")):
                break
            time.sleep(0.01)
        proc.send_signal(signal.SIGKILL)  # as a killed job: no clean-up runs
    finally:
        proc.wait(timeout=30)
    markers = sorted((ds / "_batches").glob("*.json"))
    assert 1 <= len(markers) < 6, "the run should have been stopped after its first batch"
    kept = {p: p.stat().st_mtime_ns for m in markers for p in (ds / q for q in json.loads(m.read_text())["parts"])}
    # what a batch killed while writing leaves: a temporary and a part without marker
    part_dir = ds / "subject=S02"
    part_dir.mkdir(exist_ok=True)
    (part_dir / ".part-x.parquet.part1").write_bytes(b"half")
    orphan = part_dir / "part-0123456789abcdef.parquet"
    mem[mem.subject == "S02"].drop(columns="subject").to_parquet(orphan)
    assert main([*args, "--out", str(out), "--scheduler", "sync", "--batch-size", "1"]) == 0
    report = json.loads((out / "cycles.json").read_text())
    assert report["resumed"] == len(markers) and report["batches"] == 6 - len(markers)
    assert all(p.stat().st_mtime_ns == t for p, t in kept.items()), "finished partitions were rewritten"
    assert not orphan.exists() and not list(ds.rglob(".*"))
    from mocapfda.scale import read_dataset

    got = _sorted(read_dataset(ds))
    assert not got.duplicated(KEY).any()
    pd.testing.assert_frame_equal(got, _sorted(mem), check_dtype=False)
    # a finished run, rerun: nothing to do, nothing duplicated
    assert main([*args, "--out", str(out), "--scheduler", "sync"]) == 0
    assert json.loads((out / "cycles.json").read_text())["batches"] == 0
    assert len(read_dataset(ds)) == len(mem)


def _session_table(n_subjects: int, n_sessions: int, seed: int) -> pd.DataFrame:
    """Session curves of two variables with a few modes and noise, as a curves table."""
    rng = np.random.default_rng(seed)
    pct = np.linspace(0, 100, 51)
    t = pct / 100
    rows = []
    for v, (joint, angle) in enumerate((("knee_r", "flexion"), ("hip_r", "flexion"))):
        n = n_subjects * n_sessions
        a, b, c = rng.normal(size=(3, n, 1))
        x = 30 * np.sin(2 * np.pi * t + v) + 40 + 5 * a + 2 * b * np.cos(2 * np.pi * t) + c * t**2
        x = x + 0.3 * rng.normal(size=x.shape)
        subj = np.repeat([f"P{i:03d}" for i in range(n_subjects)], n_sessions)
        sess = np.tile([f"{k:02d}" for k in range(n_sessions)], n_subjects)
        rows.append(
            pd.DataFrame(
                {
                    "subject": np.repeat(subj, pct.size),
                    "session": np.repeat(sess, pct.size),
                    "trial": "",
                    "cycle": -1,
                    "joint": joint,
                    "angle": angle,
                    "pct": np.tile(pct, n),
                    "value": x.reshape(-1),
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


def test_out_of_core_fpca_equals_in_memory_pca_fd(tmp_path):
    from skfda import FDataBasis

    from mocapfda import rfda
    from mocapfda.pipeline import filter_table
    from mocapfda.scale import _fit_map, filter_dataset, fpca_dataset, read_dataset, write_dataset
    from mocapfda.sessions import curves_to_fdatagrid

    table = _session_table(n_subjects=7, n_sessions=5, seed=2)
    ds = write_dataset(table, tmp_path / "ds")
    fitted = fpca_dataset(ds, n_components=2, scheduler="sync")
    for var in ("knee_r.flexion", "hip_r.flexion"):
        # in memory: the same fit (smooth_basis's map on the filter's basis), then pca_fd on all curves
        fd = curves_to_fdatagrid(table.sort_values(["subject", "session"], kind="stable"), var)
        basis, y2cmap, _ = _fit_map(tuple(fd.grid_points[0]), None)
        coef = fd.data_matrix[..., 0] @ y2cmap.T
        ref = rfda.pca_fd(FDataBasis(basis, coef), nharm=4)
        pca = fitted[var]["filter"].pca_
        scale = np.abs(ref.values).max()
        assert np.abs(pca.values - ref.values).max() < 1e-10 * scale
        h, r = np.asarray(pca.harmonics.coefficients[:4]), np.asarray(ref.harmonics.coefficients)
        assert np.abs(h - r).max() < 1e-10 * np.abs(r).max()
        assert np.abs(np.asarray(pca.meanfd.coefficients) - np.asarray(ref.meanfd.coefficients)).max() < 1e-10
        fitted[var]["ref_scores"] = ref.scores[:, :2]
    summary = filter_dataset(ds, tmp_path / "f", n_components=2, by="none", scheduler="sync")
    scores = read_dataset_scores(tmp_path / "f" / "scores.parquet")
    for var in ("knee_r.flexion", "hip_r.flexion"):
        joint, angle = var.split(".")
        s = scores[(scores.joint == joint) & (scores.angle == angle)].sort_values(["subject", "session", "component"])
        got = s["score"].to_numpy().reshape(-1, 2)
        ref = fitted[var]["ref_scores"]
        assert np.abs(got - ref).max() < 1e-10 * np.abs(ref).max()
    want, want_summary = filter_table(table, 2, "none")
    got = read_dataset(tmp_path / "f" / "curves.parquet")
    k = ["subject", "session", "joint", "angle", "pct"]
    a, b = want.sort_values(k).reset_index(drop=True), got.sort_values(k).reset_index(drop=True)
    assert (a[k].to_numpy() == b[k].to_numpy()).all()
    assert np.abs(a["value"].to_numpy() - b["value"].to_numpy()).max() < 1e-10 * np.abs(a["value"]).max()
    for var, g in want_summary["variables"].items():
        for key in ("variance_before", "variance_after"):
            assert summary["variables"][var]["all"][key] == pytest.approx(g["all"][key], rel=1e-10)
    # by subject: every partition through the in-memory filter, written back
    sub = filter_dataset(ds, tmp_path / "g", n_components=1, by="subject", scheduler="threads")
    want, want_summary = filter_table(table, 1, "subject")
    got = read_dataset(tmp_path / "g" / "curves.parquet")
    a, b = want.sort_values(k).reset_index(drop=True), got.sort_values(k).reset_index(drop=True)
    assert np.abs(a["value"].to_numpy() - b["value"].to_numpy()).max() < 1e-9
    assert sub["variables"] == want_summary["variables"]


def read_dataset_scores(root: Path) -> pd.DataFrame:
    return pd.read_parquet(root).assign(subject=lambda d: d["subject"].astype(str))


def test_bad_arguments_are_clear(tmp_path, gait, capsys):
    from mocapfda.model import load_model
    from mocapfda.scale import curves_dataset, dataset_partitions, fpca_dataset, write_dataset

    model = load_model("lower_limb")
    with pytest.raises(TypeError, match="scheduler must be"):
        curves_dataset([], model, tmp_path / "a", scheduler=3)
    with pytest.raises(ValueError, match="batch_size"):
        curves_dataset([], model, tmp_path / "a", scheduler="sync", batch_size=0)
    with pytest.raises(ValueError, match="lacks 'trial'"):
        curves_dataset([{"file": "x", "subject": "s", "session": "1"}], model, tmp_path / "a", scheduler="sync")
    with pytest.raises(ValueError, match="no subject=<S> partition"):
        dataset_partitions(tmp_path)
    # a dataset begun with one model is not continued with another
    curves_dataset([], model, tmp_path / "b", scheduler="sync")
    with pytest.raises(ValueError, match="another model"):
        curves_dataset([], load_model("robot_arm"), tmp_path / "b", scheduler="sync")
    table = _session_table(2, 2, 0)
    write_dataset(table, tmp_path / "c")
    with pytest.raises(ValueError, match="n_components=9"):
        fpca_dataset(tmp_path / "c", n_components=9, scheduler="sync")
    _, _, args, _ = gait
    assert main([*args, "--out", str(tmp_path / "d"), "--scheduler", "sync", "--strict"]) == 2
    assert "--strict" in capsys.readouterr().err


@pytest.mark.slow
def test_local_cluster_both_steps_survive_a_killed_worker(gait, tmp_path):
    distributed = pytest.importorskip("distributed")
    from mocapfda.model import load_model
    from mocapfda.pipeline import filter_table
    from mocapfda.scale import curves_dataset, filter_dataset, read_dataset

    root, manifest, _, mem = gait
    man = pd.read_csv(manifest, dtype=str, keep_default_na=False)
    jobs = [
        {**r, "file": str(manifest.parent / r["file"]), "static": str(manifest.parent / r["static"])}
        for r in man.to_dict("records")
    ]
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0", silence_logs=50
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        pids = client.run(os.getpid)  # worker address -> pid
        killed: list[tuple[int, tuple[str, ...]]] = []

        def kill_one(done: int, total: int) -> None:
            if killed:
                return
            # after the first batch: kill a worker that holds a task right now, so that task must be rerun
            busy = {addr: keys for addr, keys in client.processing().items() if keys}
            if busy:
                addr, keys = next(iter(busy.items()))
                os.kill(pids[addr], signal.SIGKILL)
                killed.append((pids[addr], tuple(str(k) for k in keys)))

        result = curves_dataset(
            jobs, load_model("lower_limb"), tmp_path / "ds", scheduler=client, batch_size=1, progress=kill_one
        )
        # a worker died holding a task, and still every file was processed once and none failed
        assert killed and killed[0][1], "no worker was busy when one was to be killed"
        assert result["failed"] == [] and result["processed"] == 6
        got = _sorted(read_dataset(tmp_path / "ds"))
        pd.testing.assert_frame_equal(got, _sorted(mem), check_dtype=False)
        summary = filter_dataset(
            tmp_path / "ds", tmp_path / "f", n_components=1, by="none", scheduler=cluster.scheduler_address
        )
    want, want_summary = filter_table(mem, 1, "none")
    out = read_dataset(tmp_path / "f" / "curves.parquet")
    k = ["subject", "session", "joint", "angle", "pct"]
    a, b = want.sort_values(k).reset_index(drop=True), out.sort_values(k).reset_index(drop=True)
    assert np.abs(a["value"].to_numpy() - b["value"].to_numpy()).max() < 1e-9
    var = next(iter(want_summary["variables"]))
    assert summary["variables"][var]["all"]["variance_after"] == pytest.approx(
        want_summary["variables"][var]["all"]["variance_after"], rel=1e-9
    )
    shutil.rmtree(tmp_path / "ds")


def test_docstring_examples():
    import doctest

    import mocapfda.scale

    result = doctest.testmod(mocapfda.scale, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
