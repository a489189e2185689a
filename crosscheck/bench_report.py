"""Machine description, targets and the ``bench.json`` / ``bench.md`` output.

Examples
--------
>>> from crosscheck.bench_report import format_seconds
>>> format_seconds(0.01234), format_seconds(None)
('0.0123', '-')
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "TARGETS",
    "evaluate_targets",
    "format_seconds",
    "load_average",
    "machine_info",
    "write_json",
    "write_markdown",
]

#: Size at which the issue's targets are stated.
TARGET_N = 100_000

#: (description, case name, field, comparison, threshold); the field is read
#: from the case at TARGET_N curves (or the kinematics case at any size).
TARGETS: tuple[tuple[str, str, str, str, float], ...] = (
    ("Fourier: mocapfda smooth + pca_fd <= 0.08 s at N=100000", "fourier21", "mocapfda_s", "<=", 0.08),
    ("Fourier: >= 3x faster than scikit-fda", "fourier21", "ratio_vs_skfda", ">=", 3.0),
    ("Fourier: smooth + pca_fd within 2.5x of the floor (one dense matmul)", "fourier21", "ratio_vs_floor", "<=", 2.5),
    (
        "B-spline: smooth + pca_fd within 2.5x of the floor (the banded product)",
        "bspline30",
        "ratio_vs_floor",
        "<=",
        2.5,
    ),
    ("Fourier: > 10x faster than R fda", "fourier21", "ratio_vs_r", ">", 10.0),
    ("B-spline: >= 3x faster than scikit-fda", "bspline30", "ratio_vs_skfda", ">=", 3.0),
    ("Fourier: peak memory <= 3x input", "fourier21", "peak_over_input", "<=", 3.0),
    ("B-spline: peak memory <= 3x input", "bspline30", "peak_over_input", "<=", 3.0),
    ("Kinematics: >= 10 M frames/s per joint", "kinematics", "mocapfda_frames_per_s", ">=", 1e7),
    ("Kinematics: peak memory <= 3x input", "kinematics", "peak_over_input", "<=", 3.0),
)


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _git_commit() -> str | None:
    try:
        done = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() or None


def _blas_info() -> list[dict[str, Any]]:
    """Loaded BLAS/OpenMP libraries with their thread counts (threadpoolctl)."""
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        return []
    keep = ("internal_api", "version", "num_threads", "architecture", "threading_layer", "filepath")
    return [{k: lib.get(k) for k in keep} for lib in threadpool_info()]


def cpu_vector_features() -> list[str]:
    """The vector instruction sets this CPU has, as numpy detects them at run time (AVX2, AVX512F, ASIMD, ...).

    With the BLAS core type (``blas`` -> ``architecture``: OpenBLAS picks its kernels by CPU features at
    load time, and ``OPENBLAS_CORETYPE=Haswell`` makes an AVX-512 machine run its AVX2 kernels), it says
    which vector code mocapfda's one engine ran.
    """
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # pragma: no cover - numpy < 2 or another layout
        return []
    prefixes = ("SSE4", "AVX", "FMA", "ASIMD", "NEON", "SVE", "VSX", "VX")
    return sorted(k for k, v in features.items() if v and k.startswith(prefixes))


def load_average() -> list[float] | None:
    """1, 5 and 15 minute load averages (None where the OS has none)."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except (AttributeError, OSError):
        return None


def machine_info(r_info: dict[str, Any], load_at_start: list[float] | None = None) -> dict[str, Any]:
    """Everything needed to read the numbers: hardware, versions, BLAS, R, load.

    Parameters
    ----------
    r_info : dict
        R's versions and BLAS, or ``{"available": False, "reason": ...}``.
    load_at_start : list of float, optional
        Load averages when the benchmark started; with the ones at the end
        they tell how busy the shared machine was.
    """
    import importlib.metadata

    import numpy
    import scipy

    def version(dist: str) -> str | None:
        try:
            return importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            return None

    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    return {
        "date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "platform": platform.platform(),
        "cpu_model": _cpu_model(),
        "cpu_count": os.cpu_count(),
        "cpus_usable": usable,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "scikit-fda": version("scikit-fda"),
        "kineticstoolkit": version("kineticstoolkit"),
        "mocapfda_commit": _git_commit(),
        "blas": _blas_info(),
        "cpu_vector_features": cpu_vector_features(),
        "engine": "numpy",
        "load_average_start": load_at_start,
        "load_average_end": load_average(),
        "r": r_info,
    }


def _compare(value: float, op: str, threshold: float) -> bool:
    return {"<=": value <= threshold, ">=": value >= threshold, ">": value > threshold}[op]


def evaluate_targets(cases: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each target with the measured value and whether it is met.

    ``met`` is ``None`` (and ``measured`` ``None``) when the run did not
    include the target's size or the value is missing (e.g. R absent).
    """
    out = []
    for text, name, field, op, threshold in TARGETS:
        matches = [c for c in cases if c["family"] == name and (name == "kinematics" or c.get("n_curves") == TARGET_N)]
        value = matches[0].get(field) if matches else None
        out.append(
            {
                "target": text,
                "measured": value,
                "met": None if value is None else _compare(float(value), op, threshold),
            }
        )
    return out


def write_json(path: Path, machine: dict[str, Any], cases: list[dict[str, Any]], extra: dict[str, Any]) -> None:
    """Write ``bench.json``: ``{"machine", "cases", **extra}``."""
    path.write_text(json.dumps({"machine": machine, "cases": cases, **extra}, indent=2, default=float) + "\n")


def format_seconds(value: float | None) -> str:
    """Seconds with 3 significant digits, '-' for missing."""
    return "-" if value is None else f"{value:.3g}"


def _ratio(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f}x"


def _with_spread(value: float | None, spread: Sequence[float] | None, ratio: bool = False) -> str:
    """``median [min-max]`` for a time (s) or a ratio (x)."""
    if value is None:
        return "-"
    if ratio:
        shown = f"{value:.2f}x"
        return shown if not spread else f"{shown} [{spread[0]:.2f}-{spread[1]:.2f}]"
    shown = format_seconds(value)
    return shown if not spread else f"{shown} [{format_seconds(spread[0])}-{format_seconds(spread[1])}]"


def _mb(value: int | None) -> str:
    return "-" if value is None else f"{value / 1e6:.1f}"


def fda_table(cases: Sequence[dict[str, Any]]) -> str:
    """The markdown table of the smoothing + f-PCA cases: medians [min-max over rounds]."""
    rows = [
        "| case | N | mocapfda s | scikit-fda s | R fda s | vs skfda | vs R | floor s | mocapfda/floor "
        "| one read s | mocapfda/read | AVX2 path s | AVX2 path/floor | peak MB | input MB | peak/input |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for c in cases:
        if c["family"] == "kinematics":
            continue
        floor = _with_spread(c["floor_s"], None)
        if c.get("floor_kind"):
            floor += f" ({c['floor_kind']})"
        rows.append(
            f"| {c['name']} | {c['n_curves']} | {_with_spread(c['mocapfda_s'], c.get('mocapfda_spread_s'))} | "
            f"{_with_spread(c['skfda_s'], c.get('skfda_spread_s'))} | "
            f"{_with_spread(c['rfda_s'], c.get('rfda_spread_s'))} | "
            f"{_with_spread(c['ratio_vs_skfda'], c.get('ratio_vs_skfda_spread'), True)} | "
            f"{_with_spread(c['ratio_vs_r'], c.get('ratio_vs_r_spread'), True)} | {floor} | "
            f"{_with_spread(c['ratio_vs_floor'], c.get('ratio_vs_floor_spread'), True)} | "
            f"{_with_spread(c.get('read_s'), None)} | "
            f"{_with_spread(c.get('ratio_vs_read'), c.get('ratio_vs_read_spread'), True)} | "
            f"{_with_spread(c.get('mocapfda_avx2_s'), None)} | "
            f"{_with_spread(c.get('avx2_ratio_vs_floor'), c.get('avx2_ratio_vs_floor_spread'), True)} | "
            f"{_mb(c['mocapfda_peak_bytes'])} | {_mb(c['input_bytes'])} | "
            f"{'-' if c['peak_over_input'] is None else format(c['peak_over_input'], '.2f')} |"
        )
    return "\n".join(rows)


def kinematics_table(cases: Sequence[dict[str, Any]]) -> str:
    """The markdown table of the kinematics cases."""
    rows = [
        "| peer | frames (mocapfda / peer) | mocapfda s | peer s | mocapfda M frames/s | peer M frames/s "
        "| speed-up | max error vs truth, deg (mocapfda / peer) | peak MB | input MB |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for c in cases:
        if c["family"] != "kinematics":
            continue
        err = c["angle_error_deg"]
        rows.append(
            f"| {c['peer']} | {c['n_frames']} / {c['peer_n_frames']} | "
            f"{_with_spread(c['mocapfda_s'], c.get('mocapfda_spread_s'))} | "
            f"{_with_spread(c['peer_s'], c.get('peer_spread_s'))} | {c['mocapfda_frames_per_s'] / 1e6:.2f} | "
            f"{c['peer_frames_per_s'] / 1e6:.3g} | {_with_spread(c['ratio_vs_peer'], c.get('ratio_vs_peer_spread'), True)} | "
            f"{err['mocapfda']:.1e} / {err['peer']:.1e} | {_mb(c['mocapfda_peak_bytes'])} | {_mb(c['input_bytes'])} |"
        )
    return "\n".join(rows)


def targets_table(targets: Sequence[dict[str, Any]]) -> str:
    """The markdown table of the targets."""
    rows = ["| target | measured | met |", "|---|---:|---|"]
    for t in targets:
        v = t["measured"]
        shown = "-" if v is None else (f"{v:.3g}" if abs(v) < 1e4 else f"{v:.3e}")
        met = "not measured" if t["met"] is None else ("yes" if t["met"] else "**no**")
        rows.append(f"| {t['target']} | {shown} | {met} |")
    return "\n".join(rows)


def plot_times(path: Path, cases: Sequence[dict[str, Any]]) -> None:
    """Log-log plot of time against N, one panel per basis."""
    # a Figure of its own, not pyplot: switching the process to Agg would turn off every
    # inline figure of a notebook that runs this after (the from_c3d_files vignette lost two)
    from matplotlib.figure import Figure

    families = [f for f in dict.fromkeys(c["family"] for c in cases) if f != "kinematics"]
    fig = Figure(figsize=(5.5 * max(len(families), 1), 4))
    axes = fig.subplots(1, max(len(families), 1), squeeze=False)
    series = (
        ("mocapfda_s", "mocapfda", "o-"),
        ("skfda_s", "scikit-fda", "s-"),
        ("rfda_s", "R fda", "^-"),
        ("floor_s", "one BLAS pass (floor)", "k:"),
    )
    for ax, family in zip(axes[0], families):
        rows = sorted((c for c in cases if c["family"] == family), key=lambda c: c["n_curves"])
        for field, label, style in series:
            pts = [(c["n_curves"], c[field]) for c in rows if c.get(field) is not None]
            if pts:
                ax.loglog(*zip(*pts), style, label=label)
        ax.set_title(rows[0]["label"] if rows else family, fontsize=9)
        ax.set_xlabel("N curves (101 points each)")
        ax.set_ylabel("seconds (median)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def write_markdown(
    path: Path,
    machine: dict[str, Any],
    cases: Sequence[dict[str, Any]],
    targets: Sequence[dict[str, Any]],
    notes: Sequence[str],
    plot_name: str | None,
    repeat: int,
) -> None:
    """Write ``bench.md``: what is compared and timed, the tables, the plot."""
    r = machine["r"]
    r_line = (
        f"R {r.get('r_version')}, fda {r.get('fda_version')}, rpy2 {r.get('rpy2_version')}, R BLAS `{r.get('blas')}`"
        if r.get("available", True)
        else f"R fda not used: {r.get('reason')}"
    )
    blas = (
        "; ".join(
            f"{b.get('internal_api')} {b.get('version')} ({b.get('num_threads')} threads, {b.get('architecture')})"
            for b in machine["blas"]
        )
        or "unknown"
    )
    lines = [
        "# mocapfda benchmark",
        "",
        f"Machine: {machine['cpu_model']}, {machine['cpus_usable']} usable CPUs; Python {machine['python']}, "
        f"numpy {machine['numpy']}, scipy {machine['scipy']}, scikit-fda {machine['scikit-fda']}; "
        f"numpy BLAS: {blas}; CPU vector features {', '.join(machine.get('cpu_vector_features') or []) or 'unknown'} "
        f"(mocapfda's engine: {machine.get('engine', 'numpy')}). {r_line}. mocapfda commit {machine['mocapfda_commit']}, {machine['date_utc']}. "
        f"Load average (1, 5, 15 min) at start {machine['load_average_start']}, at end "
        f"{machine['load_average_end']} (on {machine['cpus_usable']} CPUs: above that, other work competed).",
        "",
        f"{repeat} timed rounds after one warm-up round; each round times every implementation once on the same "
        "data. Times are the median over rounds [min-max]. Speed-ups are *other's time / mocapfda's time* "
        "(> 1: mocapfda faster), taken round by round (paired: both under the same load) and reported as the "
        "median over rounds [min-max]; on a shared machine these paired ratios, not the absolute times, are "
        "what carries over. "
        + (
            f"**The 1-minute load average reached {machine.get('load_max_1min')} on {machine['cpus_usable']} "
            "CPUs during the run (above the core count: other work competed).**"
            if machine.get("load_above_cores")
            else "The 1-minute load average stayed at or below the core count during the run."
            if machine.get("load_above_cores") is False
            else ""
        ),
        "",
        "## Smoothing + f-PCA",
        "",
        "Same job for all three: the same seeded curves (101 points, generated once per N; R gets the same "
        "array), the same basis span (21 Fourier functions of period 1, or 30 cubic B-splines with equally "
        "spaced knots, on [0, 1]), the same lambda > 0 and R's default operator (harmonic acceleration / D^2), "
        "then f-PCA of the centred fits with 4 harmonics and no harmonic penalty, scores included. "
        'Timed: mocapfda `fdpar` + `smooth_basis(inprod="exact")` + `pca_fd` on the (points, curves) array, '
        "(its one engine, numpy over BLAS: the vector code that ran is the machine section's BLAS core and "
        "numpy's CPU features); "
        "scikit-fda `FDataGrid` construction from the (curves, points) array + `BasisSmoother.fit_transform` + "
        "`FPCA(4).fit_transform`; R `fdPar` + `smooth.basis` + `pca.fd` inside R's `system.time` (the rpy2 "
        "transfer of the array into R and of the results back is *not* timed). Basis objects are built once, "
        "untimed, everywhere. *floor*: the single pass over the data any linear smoother needs, timed in the same "
        "round: one `(nbasis x 101) @ (101 x N)` BLAS matmul on the same array, or, for B-splines, the faster "
        "of that and the banded product `Phi' y` (at most norder non-zero functions per point, by numpy's "
        "grouped band products: mocapfda's weighted smooth_basis path, alone). *one read*: per-curve sums of y "
        "on the same threads, nothing else: what no one-pass method can beat, shown beside the floor (not "
        "the target). Peak memory: mocapfda run in a fresh process, "
        "after a warm-up, as the peak RSS increase (includes BLAS buffers and the outputs).",
        "",
        fda_table(cases),
        "",
    ]
    if plot_name:
        lines += [f"![time against N]({plot_name})", ""]
    if any(c["family"] == "kinematics" for c in cases):
        lines += [
            "## Kinematics: segment frames for two segments + one joint's angles",
            "",
            "Same markers for all (three per segment, seeded, exact: built from known rotations). mocapfda "
            "`segment_frames` x 2 + `joint_angles` (paper's intrinsic xyz, degrees, defaults incl. checks and "
            "unwrapping); scipy: numpy Gram-Schmidt with `np.cross` + `Rotation.from_matrix(...).as_euler('XYZ')`; "
            "kineticstoolkit: `create_transform_series(z=..., xz=...)` x 2 + `get_local_coordinates` + "
            "`get_angles('XYZ')`, including building its homogeneous (N, 4) inputs. A slow peer may be timed on "
            "fewer frames; the speed-up compares frames per second.",
            "",
            kinematics_table(cases),
            "",
        ]
    lines += ["## Targets (the issue's, at N = 100 000)", "", targets_table(targets), ""]
    if notes:
        lines += ["## Notes", ""] + [f"- {n}" for n in notes] + [""]
    path.write_text("\n".join(lines))
