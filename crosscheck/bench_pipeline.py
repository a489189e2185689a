"""Files to session curves: ``mocapfda curves``' pipeline against a plain ezc3d + scipy script.

Both read the same simulated gait C3D files (written by
:func:`mocapfda.simulate.gait.write_gait_c3d`: 21 markers, 200 Hz, 5 s
trials, a static trial per subject) and produce the same thing: the 15
right-side angles of the ``lower_limb`` model per frame, strides between right
heel contacts (Zeni et al. 2008: maxima of the heel's lead over the pelvis,
6 Hz low-pass), linearly time-normalised to 101 points, and the mean stride
per session.

* mocapfda: :func:`mocapfda.sessions.process_file` per file (reader checks,
  model validation, gap filling, the tidy table) and
  :func:`mocapfda.sessions.session_curves`.
* plain: what one writes by hand with ezc3d, numpy and
  ``scipy.spatial.transform.Rotation`` (``as_euler("YXZ")`` is the intrinsic
  ``"yxz"`` sequence: the model's clinical sequences), ``scipy.signal`` for the
  contacts, ``np.interp`` for the normalisation; no checks.

The record gives trials per second for each, in one run, their ratio, and the
largest difference between the two sets of session curves.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["PLAIN_SEQUENCES", "pipeline_record", "plain_session_curves"]

#: scipy's names for the intrinsic sequences the lower-limb model uses, per joint (pelvis, hip, knee,
#: ankle, foot): written out here, not read from mocapfda, so the plain script stays independent
PLAIN_SEQUENCES = ("ZXY", "YXZ", "YXZ", "YXZ", "YXZ")

_SEGMENTS = {
    "pelvis": ("RASI", "LASI", "SACR"),
    "r_thigh": ("RKNE", "RGTR", "RTHI"),
    "r_shank": ("RANK", "RFIB", "RTIB"),
    "r_foot": ("RHEE", "RTOE", "RMDF"),
}
_JOINTS = (("lab", "pelvis"), ("pelvis", "r_thigh"), ("r_thigh", "r_shank"), ("r_shank", "r_foot"), ("lab", "r_foot"))


def _read(path: str) -> tuple[dict[str, np.ndarray], float]:
    import ezc3d

    c = ezc3d.c3d(path)
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    pts = c["data"]["points"][:3] / 1000.0  # mm -> m
    return {name: pts[:, k].T for k, name in enumerate(labels)}, float(c["parameters"]["POINT"]["RATE"]["value"][0])


def _frames(m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    out = {}
    for seg, (a, b, c) in _SEGMENTS.items():
        z = m[b] - m[a]
        z /= np.linalg.norm(z, axis=-1, keepdims=True)
        x = m[c] - m[a]
        x -= np.sum(x * z, axis=-1, keepdims=True) * z
        x /= np.linalg.norm(x, axis=-1, keepdims=True)
        out[seg] = np.stack([x, np.cross(z, x), z], axis=-1)
    return out


def plain_session_curves(manifest: str | Path) -> dict[tuple[str, str], np.ndarray]:
    """The job done by hand: {(subject, session): (101, 15) mean stride}."""
    import pandas as pd
    from scipy.signal import butter, find_peaks, sosfiltfilt
    from scipy.spatial.transform import Rotation

    man = pd.read_csv(manifest, dtype=str, keep_default_na=False)
    root = Path(manifest).parent
    calib: dict[str, dict[str, np.ndarray]] = {}
    strides: dict[tuple[str, str], list[np.ndarray]] = {}
    u = np.linspace(0.0, 1.0, 101)
    for row in man.itertuples():
        if row.static not in calib:
            m, _ = _read(str(root / row.static))
            calib[row.static] = {s: f.mean(axis=0).T for s, f in _frames(m).items()}  # static: anatomical = lab
        m, fs = _read(str(root / row.file))
        rot = {s: f @ calib[row.static][s] for s, f in _frames(m).items()}
        eye = np.eye(3)
        angles = []
        for (parent, child), seq in zip(_JOINTS, PLAIN_SEQUENCES):
            p = eye if parent == "lab" else rot[parent]
            c = rot[child]
            rel = np.swapaxes(p, -1, -2) @ c if parent != "lab" else c
            ang = np.unwrap(Rotation.from_matrix(rel).as_euler(seq, degrees=True), period=360.0, axis=0)
            angles.append(ang[:, [seq.index(a) for a in "XYZ"]])  # columns back in x, y, z order
        ang = np.concatenate(angles, axis=1)
        pelvis = (m["RASI"] + m["LASI"] + m["SACR"]) / 3.0
        d = pelvis[-1] - pelvis[0]
        d[2] = 0.0
        s = (m["RHEE"] - pelvis) @ (d / np.linalg.norm(d))
        s = sosfiltfilt(butter(4, 6.0, fs=fs, output="sos"), s)
        peaks, _ = find_peaks(s, distance=0.5 * fs, height=0.5 * (s.min() + s.max()))
        y0, y1, y2 = s[peaks - 1], s[peaks], s[peaks + 1]
        ev = peaks + np.clip(0.5 * (y0 - y2) / (y0 - 2 * y1 + y2), -0.5, 0.5)
        frames = np.arange(ang.shape[0])
        for a, b in zip(ev[:-1], ev[1:]):
            t = a + (b - a) * u
            strides.setdefault((row.subject, row.session), []).append(
                np.column_stack([np.interp(t, frames, ang[:, k]) for k in range(ang.shape[1])])
            )
    return {k: np.mean(v, axis=0) for k, v in strides.items()}


def _ours(manifest: Path) -> Any:
    import pandas as pd

    from mocapfda.io import read_recording
    from mocapfda.model import load_model
    from mocapfda.sessions import process_file, session_curves, static_calibration

    model = load_model("lower_limb")
    man = pd.read_csv(manifest, dtype=str, keep_default_na=False)
    root = manifest.parent
    cal: dict[str, Any] = {}
    tables = []
    for row in man.itertuples():
        if row.static not in cal:
            cal[row.static] = static_calibration(read_recording(root / row.static), model)
        table, _ = process_file(
            root / row.file,
            model,
            subject=row.subject,
            session=row.session,
            trial=row.trial,
            calibration=cal[row.static],
        )
        tables.append(table)
    return session_curves(pd.concat(tables, ignore_index=True))


def _processes(manifest: Path, root: Path) -> Any:
    """``mocapfda curves --scheduler processes``' path: Dask worker processes write the dataset, then session means."""
    import pandas as pd

    from mocapfda.model import load_model
    from mocapfda.scale import curves_dataset, read_dataset
    from mocapfda.sessions import session_curves

    man = pd.read_csv(manifest, dtype=str, keep_default_na=False)
    jobs = [
        {**r, "file": str(manifest.parent / r["file"]), "static": str(manifest.parent / r["static"])}
        for r in man.to_dict("records")
    ]
    res = curves_dataset(jobs, load_model("lower_limb"), root, scheduler="processes", overwrite=True)
    if res["failed"]:
        raise RuntimeError(f"the processes run failed on {res['failed'][:2]}")
    return session_curves(read_dataset(root))


def _spin(n: int) -> int:
    """Pure CPU work, no memory traffic: what two processes can gain on this machine's free cores."""
    s = 0
    for i in range(n):
        s += i * i
    return s


def _parallel_ceiling(n: int = 2_000_000) -> float:
    """Speed-up of 2 forked processes over one on the same pure-CPU loop, measured now (~0.3 s).

    On a shared machine the second core may be taken: this is the most any two-process run
    could gain in the same round, so the ``processes`` ratio is read against it.
    """
    import multiprocessing

    t0 = time.perf_counter()
    _spin(n)
    one = time.perf_counter() - t0
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    with multiprocessing.get_context(method).Pool(2) as pool:
        pool.map(_spin, [1000, 1000])  # started, and warm, before the clock
        t0 = time.perf_counter()
        pool.map(_spin, [n // 2, n // 2])
        two = time.perf_counter() - t0
    return one / two


def _max_diff(table: Any, curves: dict[tuple[str, str], np.ndarray]) -> float:
    """Largest |table - curves| over every (subject, session, variable) of ``curves``."""
    from mocapfda.simulate.gait_model import VARIABLES

    diff = 0.0
    for (subject, session), curve in curves.items():
        for k, var in enumerate(VARIABLES):
            joint, angle = var.split("_")
            sel = table[
                (table.subject == subject)
                & (table.session == session)
                & (table.joint == joint)
                & (table.angle == angle)
            ]
            diff = max(diff, float(np.abs(sel["value"].to_numpy() - curve[:, k]).max()))
    return diff


def pipeline_record(
    n_trials: int = 20,
    repeat: int = 3,
    seed: int = 0,
    notes: list[str] | None = None,
    *,
    processes: bool = True,
) -> dict[str, Any]:
    """Time the three on ``n_trials`` simulated C3D trials (2 subjects); the median of ``repeat`` rounds each.

    Each round runs mocapfda in this process, the plain script, and (``processes``)
    ``curves_dataset(..., scheduler="processes")`` (worker processes on every core, the
    dataset written and read back, then the session means), back to back on the same files,
    so the per-round ratios share the machine's load; both wall time (``perf_counter``) and
    this process' CPU time (``process_time``, which excludes the workers) are kept.
    """
    from mocapfda.simulate.gait import write_gait_c3d

    n_sessions = max(1, n_trials // 4)
    kinds = ["mocapfda", "plain"] + (["processes"] if processes else [])
    with tempfile.TemporaryDirectory(prefix="mocapfda-bench-") as tmp:
        manifest = write_gait_c3d(Path(tmp) / "c3d", n_subjects=2, n_sessions=n_sessions, n_trials=2, seed=seed)
        total = 2 * n_sessions * 2
        run = {
            "mocapfda": lambda: _ours(manifest),
            "plain": lambda: plain_session_curves(manifest),
            "processes": lambda: _processes(manifest, Path(tmp) / "dataset"),
        }
        times: dict[str, list[float]] = {k: [] for k in kinds}
        cpu: dict[str, list[float]] = {k: [] for k in kinds}
        out: dict[str, Any] = {k: run[k]() for k in kinds}  # warm-up: imports, caches
        ceiling: list[float] = []
        for _ in range(repeat):
            for k in kinds:
                t0, c0 = time.perf_counter(), time.process_time()
                out[k] = run[k]()
                times[k].append(time.perf_counter() - t0)
                cpu[k].append(time.process_time() - c0)
            if processes:
                ceiling.append(_parallel_ceiling())
    diff = _max_diff(out["mocapfda"], out["plain"])
    med = {k: float(np.median(v)) for k, v in times.items()}
    per_round = [p / m for p, m in zip(times["plain"], times["mocapfda"])]
    rec: dict[str, Any] = {
        "name": "pipeline_c3d_to_session_curves",
        "n_trials": total,
        "frames_per_trial": 1000,
        "mocapfda_s": med["mocapfda"],
        "plain_s": med["plain"],
        "mocapfda_trials_per_s": total / med["mocapfda"],
        "plain_trials_per_s": total / med["plain"],
        "ratio_vs_plain": med["plain"] / med["mocapfda"],
        "ratio_vs_plain_per_round": per_round,
        "cpu_ratio_vs_plain": float(np.median(cpu["plain"])) / float(np.median(cpu["mocapfda"])),
        "max_abs_diff_deg": diff,
        "runs_s": times,
        "cpu_s": cpu,
    }
    if processes:
        rec |= {
            "processes_s": med["processes"],
            "processes_trials_per_s": total / med["processes"],
            "processes_vs_one_process": med["mocapfda"] / med["processes"],
            "processes_vs_one_process_per_round": [m / p for m, p in zip(times["mocapfda"], times["processes"])],
            "processes_vs_plain": med["plain"] / med["processes"],
            "processes_max_abs_diff_deg": _max_diff(out["processes"], out["plain"]),
            "parallel_ceiling_per_round": ceiling,
            "parallel_ceiling": float(np.median(ceiling)),
        }
    if notes is not None and diff > 1e-6:
        notes.append(
            f"pipeline: mocapfda and the plain script differ by up to {diff:.2g} deg (different stride events?)"
        )
    return rec


def markdown(record: dict[str, Any]) -> str:
    """A short section for bench.md."""
    return (
        "\n## Files to session curves (C3D -> angles -> strides -> session means)\n\n"
        f"{record['n_trials']} simulated gait trials (21 markers, {record['frames_per_trial']} frames, 15 angles), "
        "median of the timed runs:\n\n"
        "| | trials/s | s |\n|---|---|---|\n"
        + f"| mocapfda (`mocapfda.sessions`) | {record['mocapfda_trials_per_s']:.1f} | {record['mocapfda_s']:.3f} |\n"
        f"| plain ezc3d + scipy Rotation script | {record['plain_trials_per_s']:.1f} | {record['plain_s']:.3f} |\n"
        + (
            f"| mocapfda, `--scheduler processes` (Dask workers, dataset written and read) | "
            f"{record['processes_trials_per_s']:.1f} | {record['processes_s']:.3f} |\n"
            if "processes_s" in record
            else ""
        )
        + f"\nmocapfda / plain speed ratio: {record['ratio_vs_plain']:.2f} (per round "
        f"{', '.join(f'{r:.2f}' for r in record['ratio_vs_plain_per_round'])}; CPU time "
        f"{record['cpu_ratio_vs_plain']:.2f}); largest difference between the two sets of "
        f"session curves: {record['max_abs_diff_deg']:.2g} deg.\n"
        + (
            f"\n`--scheduler processes` / one process: {record['processes_vs_one_process']:.2f} (per round "
            f"{', '.join(f'{r:.2f}' for r in record['processes_vs_one_process_per_round'])}); / plain: "
            f"{record['processes_vs_plain']:.2f}; its session curves differ from the plain script's by up to "
            f"{record['processes_max_abs_diff_deg']:.2g} deg. Two processes on a pure-CPU loop, in the same rounds: "
            f"{record['parallel_ceiling']:.2f}x one (the most this machine gave a second process then).\n"
            if "processes_s" in record
            else ""
        )
    )
