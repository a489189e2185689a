"""Cohort scale on Dask (:mod:`mocapfda.scale`): files -> curves and out-of-core f-PCA, measured.

* Files to session curves: ``n`` simulated gait C3D trials (written by
  :func:`mocapfda.simulate.gait.write_gait_c3d`) through ``mocapfda curves``
  in-process, with ``--scheduler processes`` and on a 2-worker
  ``dask.distributed.LocalCluster`` (one thread each; its start-up is timed
  apart): trials per second, the speed-ups, and each worker's peak RSS.
* Out-of-core f-PCA: ``N`` session curves of 101 points written to a Parquet
  dataset (1000 per subject partition), filtered by
  :func:`mocapfda.scale.filter_dataset` (``by="none"``, 2 components) on the
  LocalCluster, against in-memory :func:`mocapfda.rfda.pca_fd` on the same
  curves as one array: time, peak memory (workers' RSS; the in-memory run's
  numpy allocations by ``tracemalloc``), and agreement of the eigenvalues and
  harmonics.

Run through ``python -m crosscheck bench --scale-trials 200 --scale-curves 200000 ...``.
"""

from __future__ import annotations

import resource
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

__all__ = ["markdown", "scale_record"]

_PER_PART = 1000


def _peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _curves(k: int, seed: int) -> np.ndarray:
    """Partition k's curves: (1000, 101), a few smooth modes and noise (degrees)."""
    rng = np.random.default_rng([seed, k])
    t = np.linspace(0, 1, 101)
    a, b, c = rng.normal(size=(3, _PER_PART, 1))
    return (
        40
        + 30 * np.sin(2 * np.pi * t)
        + 5 * a
        + 2 * b * np.cos(2 * np.pi * t)
        + c * t**2
        + 0.3 * rng.normal(size=(_PER_PART, t.size))
    )


def _write_curve_dataset(root: Path, n_parts: int, seed: int) -> None:
    from mocapfda.scale import write_dataset

    pct = np.linspace(0, 100, 101)
    for k in range(n_parts):
        x = _curves(k, seed)
        n = x.shape[0]
        table = pd.DataFrame(
            {
                "subject": f"P{k:05d}",
                "session": np.repeat([f"{i:04d}" for i in range(n)], pct.size),
                "trial": "",
                "cycle": -1,
                "joint": "knee_r",
                "angle": "flexion",
                "pct": np.tile(pct, n),
                "value": x.reshape(-1),
            }
        )
        write_dataset(table, root)


def _files_part(tmp: Path, n_trials: int, seed: int, client: Any) -> dict[str, Any]:
    tmp.mkdir(parents=True, exist_ok=True)
    from mocapfda.cli import main
    from mocapfda.model import load_model
    from mocapfda.scale import curves_dataset
    from mocapfda.simulate.gait import write_gait_c3d

    n_subjects = max(1, n_trials // 10)
    manifest = write_gait_c3d(tmp / "c3d", n_subjects=n_subjects, n_sessions=min(10, n_trials), n_trials=1, seed=seed)
    n = n_subjects * min(10, n_trials)
    base = ["curves", "--model", "lower_limb", "--manifest", str(manifest), "--no-figures", "--progress", "off"]
    rec: dict[str, Any] = {"n_trials": n}
    t0 = time.perf_counter()
    assert main([*base, "--out", str(tmp / "mem")]) == 0
    rec["inprocess_trials_per_s"] = n / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    assert main([*base, "--out", str(tmp / "proc"), "--scheduler", "processes"]) == 0
    rec["processes_trials_per_s"] = n / (time.perf_counter() - t0)
    man = pd.read_csv(manifest, dtype=str, keep_default_na=False)
    jobs = [
        {**r, "file": str(manifest.parent / r["file"]), "static": str(manifest.parent / r["static"])}
        for r in man.to_dict("records")
    ]
    t0 = time.perf_counter()
    res = curves_dataset(jobs, load_model("lower_limb"), tmp / "sync", scheduler="sync")
    rec["sync_dataset_trials_per_s"] = n / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    res = curves_dataset(jobs, load_model("lower_limb"), tmp / "cluster", scheduler=client)
    rec["cluster_trials_per_s"] = n / (time.perf_counter() - t0)
    assert not res["failed"]
    rec["speedup_processes"] = rec["processes_trials_per_s"] / rec["inprocess_trials_per_s"]
    rec["speedup_cluster"] = rec["cluster_trials_per_s"] / rec["inprocess_trials_per_s"]
    rec["speedup_cluster_vs_sync_dataset"] = rec["cluster_trials_per_s"] / rec["sync_dataset_trials_per_s"]
    rec["cluster_worker_peak_rss_mib"] = sorted(client.run(_peak_rss_mib).values())
    return rec


def _fpca_part(tmp: Path, n_curves: int, seed: int, client: Any) -> dict[str, Any]:
    tmp.mkdir(parents=True, exist_ok=True)
    import tracemalloc

    from skfda import FDataBasis

    from mocapfda import rfda
    from mocapfda.scale import _fit_map, filter_dataset, fpca_dataset

    n_parts = max(2, n_curves // _PER_PART)
    t0 = time.perf_counter()
    _write_curve_dataset(tmp / "ds", n_parts, seed)
    rec: dict[str, Any] = {"n_curves": n_parts * _PER_PART, "write_s": time.perf_counter() - t0}
    t0 = time.perf_counter()
    filter_dataset(tmp / "ds", tmp / "f", components=2, by="none", scheduler=client)
    rec["out_of_core_s"] = time.perf_counter() - t0
    rec["out_of_core_worker_peak_rss_mib"] = sorted(client.run(_peak_rss_mib).values())
    fitted = fpca_dataset(tmp / "ds", components=2, scheduler=client)["knee_r.flexion"]["filter"].pca_
    # in memory: the same curves as one array, the filter's basis fit, pca_fd
    tracemalloc.start()
    t0 = time.perf_counter()
    x = np.vstack([_curves(k, seed) for k in range(n_parts)])
    basis, y2cmap, _ = _fit_map(tuple(np.linspace(0, 100, 101)), None)
    ref = rfda.pca_fd(FDataBasis(basis, x @ y2cmap.T), nharm=2)
    rec["in_memory_s"] = time.perf_counter() - t0
    rec["in_memory_peak_mib"] = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    rec["values_rel_diff"] = float(np.abs(fitted.values[:2] - ref.values[:2]).max() / ref.values[0])
    h = np.asarray(fitted.harmonics.coefficients[:2])
    r = np.asarray(ref.harmonics.coefficients)
    rec["harmonics_max_diff"] = float(np.abs(h - r).max())
    return rec


def _cluster() -> Any:
    import distributed

    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0", silence_logs=40
    )
    return cluster, distributed.Client(cluster)


def scale_record(n_trials: int, n_curves: int, seed: int, notes: list[str]) -> dict[str, Any] | None:
    """Both measurements, each on a fresh 2-worker LocalCluster; ``None`` (and a note) without dask.distributed.

    The f-PCA runs at ``n_curves / 10`` and at ``n_curves`` (a fresh cluster
    each, so the workers' peak memory is that run's alone).
    """
    try:
        import distributed  # noqa: F401
    except ImportError as exc:
        notes.append(f"scale bench skipped: {exc} (pip install 'mocapfda[dask]')")
        return None
    rec: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="mocapfda-scale-") as tmp:
        if n_trials:
            t0 = time.perf_counter()
            cluster, client = _cluster()
            rec["cluster_start_s"] = time.perf_counter() - t0
            try:
                rec["files"] = _files_part(Path(tmp) / "files", n_trials, seed, client)
            finally:
                client.close()
                cluster.close()
        rec["fpca"] = []
        for n in sorted({max(2 * _PER_PART, n_curves // 10), n_curves}) if n_curves else []:
            cluster, client = _cluster()
            try:
                rec["fpca"].append(_fpca_part(Path(tmp) / f"fpca{n}", n, seed, client))
            finally:
                client.close()
                cluster.close()
    return rec


def markdown(rec: dict[str, Any]) -> str:
    lines = ["", "## Cohort scale on Dask (mocapfda.scale)", ""]
    f = rec.get("files")
    if f:
        lines += [
            f"Files to session curves, {f['n_trials']} simulated C3D gait trials (2 cores, shared): in-process "
            f"`mocapfda curves` {f['inprocess_trials_per_s']:.2f} trials/s; `--scheduler processes` "
            f"{f['processes_trials_per_s']:.2f} ({f['speedup_processes']:.2f}x); the dataset path on one thread "
            f"(`sync`) {f['sync_dataset_trials_per_s']:.2f}; 2-worker LocalCluster {f['cluster_trials_per_s']:.2f} "
            f"({f['speedup_cluster']:.2f}x the in-process run, {f['speedup_cluster_vs_sync_dataset']:.2f}x `sync`; "
            f"start-up {rec['cluster_start_s']:.1f} s, not counted); worker peak RSS "
            f"{', '.join(f'{v:.0f}' for v in f['cluster_worker_peak_rss_mib'])} MiB.",
            "",
        ]
    for p in rec.get("fpca", []):
        lines += [
            f"Out-of-core f-PCA, {p['n_curves']} curves x 101 points (Parquet, {_PER_PART} per partition, written in "
            f"{p['write_s']:.1f} s): {p['out_of_core_s']:.1f} s on the LocalCluster (both passes, scores and "
            f"filtered curves written), worker peak RSS "
            f"{', '.join(f'{v:.0f}' for v in p['out_of_core_worker_peak_rss_mib'])} MiB; in-memory pca_fd on one "
            f"array {p['in_memory_s']:.1f} s, numpy peak {p['in_memory_peak_mib']:.0f} MiB; eigenvalues agree to "
            f"{p['values_rel_diff']:.1e} (relative), harmonics to {p['harmonics_max_diff']:.1e}.",
            "",
        ]
    return "\n".join(lines)
