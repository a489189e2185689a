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


def pipeline_record(
    n_trials: int = 20, repeat: int = 3, seed: int = 0, notes: list[str] | None = None
) -> dict[str, Any]:
    """Time both on ``n_trials`` simulated C3D trials (2 subjects); the median of ``repeat`` runs each."""
    from mocapfda.simulate.gait import write_gait_c3d
    from mocapfda.simulate.gait_model import VARIABLES

    n_sessions = max(1, n_trials // 4)
    with tempfile.TemporaryDirectory(prefix="mocapfda-bench-") as tmp:
        manifest = write_gait_c3d(Path(tmp) / "c3d", n_subjects=2, n_sessions=n_sessions, n_trials=2, seed=seed)
        total = 2 * n_sessions * 2
        times: dict[str, list[float]] = {"mocapfda": [], "plain": []}
        ours = plain = None
        _ours(manifest), plain_session_curves(manifest)  # warm-up: imports, caches
        for _ in range(repeat):
            t0 = time.perf_counter()
            ours = _ours(manifest)
            times["mocapfda"].append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            plain = plain_session_curves(manifest)
            times["plain"].append(time.perf_counter() - t0)
    diff = 0.0
    for (subject, session), curve in plain.items():  # type: ignore[union-attr]
        for k, var in enumerate(VARIABLES):
            joint, angle = var.split("_")
            sel = ours[
                (ours.subject == subject) & (ours.session == session) & (ours.joint == joint) & (ours.angle == angle)
            ]  # type: ignore[index]
            diff = max(diff, float(np.abs(sel["value"].to_numpy() - curve[:, k]).max()))
    med = {k: float(np.median(v)) for k, v in times.items()}
    rec = {
        "name": "pipeline_c3d_to_session_curves",
        "n_trials": total,
        "frames_per_trial": 1000,
        "mocapfda_s": med["mocapfda"],
        "plain_s": med["plain"],
        "mocapfda_trials_per_s": total / med["mocapfda"],
        "plain_trials_per_s": total / med["plain"],
        "ratio_vs_plain": med["plain"] / med["mocapfda"],
        "max_abs_diff_deg": diff,
        "runs_s": times,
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
        f"| mocapfda (`mocapfda.sessions`) | {record['mocapfda_trials_per_s']:.1f} | {record['mocapfda_s']:.3f} |\n"
        f"| plain ezc3d + scipy Rotation script | {record['plain_trials_per_s']:.1f} | {record['plain_s']:.3f} |\n\n"
        f"mocapfda / plain speed ratio: {record['ratio_vs_plain']:.2f}; largest difference between the two sets of "
        f"session curves: {record['max_abs_diff_deg']:.2g} deg.\n"
    )
