"""Benchmarks side by side with R fda and scikit-fda: ``python -m crosscheck bench``.

For each N (curves of 101 points, synthetic, seeded) it times smoothing +
f-PCA with a 21-function Fourier basis and a 30-function cubic B-spline basis
(lambda > 0, R's default operators, 4 harmonics) in mocapfda, scikit-fda and
R fda; then the kinematics path (segment frames for two segments + one
joint's angles over ``--frames`` frames) in mocapfda and its peers; files to
session curves (:mod:`crosscheck.bench_pipeline`, ``--pipeline-trials``)
against a plain ezc3d + scipy script; and the
peak memory of each mocapfda run against its input's size. It writes
``DIR/bench.json``, ``DIR/bench.md`` and the log-log plot ``DIR/bench_time.png``.

Usage::

    python -m crosscheck bench --sizes 1000,10000,100000 --repeat 7 --out results/bench

Every round times each implementation once on the same data; a speed-up is
the median over rounds of the per-round ratio, reported with its min-max
spread, and each time with the spread of its rounds. The 1-minute load
average is read after every case; the report flags a run where it rose above
the number of usable CPUs (other work competed for the cores).

Where R or its fda package cannot be loaded, R's column is null and the
reason is printed and written to the report. Modules: data in
:mod:`crosscheck.bench_data`, the cases in :mod:`crosscheck.bench_fda`,
:mod:`crosscheck.bench_r` and :mod:`crosscheck.bench_kinematics`, timing in
:mod:`crosscheck.bench_timing`, memory in :mod:`crosscheck.bench_memory`,
output in :mod:`crosscheck.bench_report`.

Examples
--------
>>> import argparse
>>> from crosscheck import bench
>>> parser = argparse.ArgumentParser()
>>> bench.add_arguments(parser)
>>> args = parser.parse_args(["--sizes", "50,100", "--out", "out/bench"])
>>> args.sizes, args.repeat
([50, 100], 7)
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from crosscheck.bench_data import Curves, Markers, make_curves, make_markers
from crosscheck.bench_fda import (
    FDA_CASES,
    FdaCase,
    band_floor_callable,
    floor_callable,
    mocapfda_callable,
    read_floor_callable,
    rel_diff,
    skfda_callable,
)
from crosscheck.bench_timing import SelfTimed, Timing, median_times, paired_ratio

if TYPE_CHECKING:
    from crosscheck.bench_r import RCurves

__all__ = ["add_arguments", "run"]

_PLOT_NAME = "bench_time.png"

# Seconds of idle before every timed run, the same for every implementation
# (see median_times): OpenBLAS's workers spin-wait after a threaded call (the
# dense floor, scikit-fda), and the implementation timed next would otherwise
# share the cores with them. They spin for about 2^28 cycles (OpenBLAS's
# default THREAD_TIMEOUT), some 0.1 s: measured on 2 CPUs, 100 000 curves,
# mocapfda's compiled smoothing pass right after a threaded matmul took
# 21.6 / 27.1 / 17.1 / 17.0 / 15.8 ms after 0.03 / 0.06 / 0.1 / 0.2 / 0.4 s
# of pause, and 17.0 ms with no threaded BLAS call before it.
_SETTLE_S = 0.2


def _positive_int_list(text: str) -> list[int]:
    """argparse type: ``"1000,10000"`` -> ``[1000, 10000]``, each >= 1."""
    try:
        values = [int(part.replace("_", "")) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--sizes must be comma-separated positive integers such as 1000,10000,100000; got {text!r}"
        ) from None
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(
            f"--sizes must list at least one size, each >= 1 (e.g. 1000,10000,100000); got {text!r}"
        )
    return values


def _non_negative_int(text: str) -> int:
    try:
        value = int(text.replace("_", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    value = _non_negative_int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``bench`` subcommand's options to ``parser``."""
    parser.add_argument(
        "--sizes",
        type=_positive_int_list,
        default=[1000, 10000, 100000],
        help="comma-separated numbers of curves (default 1000,10000,100000)",
    )
    parser.add_argument(
        "--repeat",
        type=_positive_int,
        default=7,
        help="timed rounds, after one warm-up round; each round times every implementation once "
        "on the same data, ratios are taken per round and their median reported (default 7)",
    )
    parser.add_argument("--out", required=True, help="directory for bench.json, bench.md and the plot")
    parser.add_argument("--seed", type=_non_negative_int, default=0, help="seed of the synthetic data (default 0)")
    parser.add_argument(
        "--frames",
        type=_non_negative_int,
        default=1_000_000,
        help="frames for the kinematics benchmark; 0 skips it (default 1000000)",
    )
    parser.add_argument(
        "--peer-frames",
        type=_positive_int,
        default=100_000,
        help="at most this many frames for slow kinematics peers (kineticstoolkit; default 100000)",
    )
    parser.add_argument(
        "--r",
        choices=("auto", "off"),
        default="auto",
        help="auto: time R fda when it loads (else its column is null, with the reason); off: skip R",
    )
    parser.add_argument(
        "--no-memory",
        action="store_true",
        help="skip the peak-memory measurements (each runs in a fresh Python process)",
    )
    parser.add_argument(
        "--pipeline-trials",
        type=_non_negative_int,
        default=40,
        help="simulated C3D gait trials for the files-to-session-curves benchmark; 0 skips it (default 40)",
    )
    parser.add_argument(
        "--scale-trials",
        type=_non_negative_int,
        default=0,
        help="simulated C3D trials for the Dask files-to-curves benchmark (mocapfda.scale); 0 skips it",
    )
    parser.add_argument(
        "--scale-curves",
        type=_non_negative_int,
        default=0,
        help="curves for the out-of-core f-PCA benchmark on Parquet (mocapfda.scale); 0 skips it",
    )
    parser.add_argument(
        "--avx2",
        choices=("auto", "on", "off"),
        default="auto",
        help="also time mocapfda with OpenBLAS's AVX2 (Haswell) kernels in a worker process, in the same rounds: "
        "auto (default) where the CPU has AVX-512 (elsewhere the run already is the AVX2 or another path), on, off",
    )
    parser.add_argument(
        "--cases",
        default=",".join(c.name for c in FDA_CASES),
        help=f"comma-separated smoothing cases (default {','.join(c.name for c in FDA_CASES)})",
    )


def _select_cases(text: str) -> list[FdaCase]:
    by_name = {c.name: c for c in FDA_CASES}
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise ValueError(f"unknown --cases {unknown}; choose from {sorted(by_name)} (comma-separated)")
    return [by_name[n] for n in names]


def _validate(args: argparse.Namespace) -> None:
    """Checks for a Namespace not built by our parser (e.g. from Python)."""
    sizes = getattr(args, "sizes", None)
    if not isinstance(sizes, list) or not sizes or not all(isinstance(s, int) and s >= 1 for s in sizes):
        raise ValueError(f"sizes must be a non-empty list of ints >= 1, got {sizes!r}")
    if not isinstance(args.repeat, int) or args.repeat < 1:
        raise ValueError(f"repeat must be an int >= 1, got {args.repeat!r}")
    if not isinstance(args.frames, int) or args.frames < 0:
        raise ValueError(f"frames must be an int >= 0 (0 skips kinematics), got {args.frames!r}")
    if args.r not in ("auto", "off"):
        raise ValueError(f"r must be 'auto' or 'off', got {args.r!r}")
    if getattr(args, "avx2", "auto") not in ("auto", "on", "off"):
        raise ValueError(f"avx2 must be 'auto', 'on' or 'off', got {args.avx2!r}")


def _try_build(build: Callable[[], Callable[[], Any]], what: str, notes: list[str]) -> Callable[[], Any] | None:
    """Build a runner; on ImportError/AttributeError record why and return None."""
    try:
        return build()
    except (ImportError, AttributeError) as exc:
        message = f"{what} not timed: {type(exc).__name__}: {exc}"
        if message not in notes:
            notes.append(message)
            print(message)
        return None


def _memory(case: str, n: int, seed: int, enabled: bool, notes: list[str]) -> dict[str, Any]:
    if not enabled:
        return {}
    from crosscheck.bench_memory import measure_in_subprocess

    try:
        return measure_in_subprocess(case, n, seed)
    except (RuntimeError, OSError) as exc:  # subprocess.TimeoutExpired is not caught: a hang is a bug
        notes.append(f"peak memory of {case} at n={n} not measured: {exc}")
        print(notes[-1])
        return {}


def _ratio(other: float | None, ours: float | None) -> float | None:
    return None if other is None or ours is None or ours <= 0 else other / ours


def _spread(timing: Timing | None) -> list[float] | None:
    return None if timing is None else [min(timing.runs_s), max(timing.runs_s)]


def _floor_kind(dense: Timing, band: Timing | None) -> str:
    """The floor that was faster over the rounds (median); each round's floor is the faster in that round."""
    return "dense matmul" if band is None or dense.median_s <= band.median_s else "banded product"


def _paired(num: Timing | None, den: Timing | None) -> dict[str, Any] | None:
    return None if num is None or den is None else paired_ratio(num.runs_s, den.runs_s)


def _fda_record(
    case: FdaCase,
    curves: Curves,
    args: argparse.Namespace,
    r_curves: RCurves | None,
    r_reason: str,
    notes: list[str],
    avx2: Any = None,
) -> dict[str, Any]:
    runners: dict[str, Callable[[], Any] | SelfTimed] = {}
    ours_fn = _try_build(lambda: mocapfda_callable(case, curves), "mocapfda", notes)
    if ours_fn is not None:
        runners["mocapfda"] = ours_fn
    if avx2 is not None:
        runners["mocapfda_avx2"] = avx2.runner(case.name)
    runners["skfda"] = skfda_callable(case, curves)
    runners["floor"] = floor_callable(case, curves)
    band = _try_build(lambda: band_floor_callable(case, curves), "banded floor", notes)
    if band is not None:
        runners["band_floor"] = band
    runners["read"] = read_floor_callable(curves)
    if r_curves is not None:
        runners["rfda"] = r_curves.runner(case)
    timings = median_times(runners, args.repeat, settle_s=_SETTLE_S)
    ours, theirs, floor, r_t = (timings.get(k) for k in ("mocapfda", "skfda", "floor", "rfda"))
    assert theirs is not None and floor is not None
    # The floor of a round: the faster of the dense matmul and (B-splines) the banded product.
    band_t = timings.get("band_floor")
    floor_runs = floor.runs_s if band_t is None else [min(a, b) for a, b in zip(floor.runs_s, band_t.runs_s)]
    floor_best = Timing(median_s=float(np.median(floor_runs)), runs_s=floor_runs, result=None)
    vs_skfda, vs_r, vs_floor = _paired(theirs, ours), _paired(r_t, ours), _paired(ours, floor_best)
    read_t = timings.get("read")
    vs_read = _paired(ours, read_t)
    avx2_t = timings.get("mocapfda_avx2")
    avx2_vs_floor = _paired(avx2_t, floor_best)
    mem = _memory(case.name, curves.n_curves, args.seed, not args.no_memory and ours is not None, notes)
    ours_s = ours.median_s if ours else None
    r_s = r_t.median_s if r_t else None
    ours_values: NDArray[np.float64] | None = ours.result if ours else None
    r_values, r_df = r_t.result if r_t else (None, None)
    peak = mem.get("peak_bytes")
    from crosscheck.bench_report import load_average

    load = load_average()
    return {
        "name": f"{case.name}_n{curves.n_curves}",
        "family": case.name,
        "label": case.label,
        "n_curves": curves.n_curves,
        "n_points": int(curves.y.shape[0]),
        "rounds": args.repeat,
        "mocapfda_s": ours_s,
        "skfda_s": theirs.median_s,
        "rfda_s": r_s,
        "mocapfda_spread_s": _spread(ours),
        # mocapfda has one engine (numpy over BLAS); which vector code ran is in the run's machine record
        "engine": "numpy",
        # the same job with OpenBLAS's AVX2 (Haswell) kernels, in a worker process, in the same rounds
        "mocapfda_avx2_s": avx2_t.median_s if avx2_t else None,
        "avx2_blas": None if avx2 is None else avx2.blas,
        "avx2_ratio_vs_floor": None if avx2_vs_floor is None else avx2_vs_floor["median"],
        "avx2_ratio_vs_floor_spread": None if avx2_vs_floor is None else [avx2_vs_floor["min"], avx2_vs_floor["max"]],
        "skfda_spread_s": _spread(theirs),
        "rfda_spread_s": _spread(r_t),
        # speed-ups: median over rounds of the per-round ratio, with its spread
        "ratio_vs_skfda": None if vs_skfda is None else vs_skfda["median"],
        "ratio_vs_r": None if vs_r is None else vs_r["median"],
        "ratio_vs_skfda_spread": None if vs_skfda is None else [vs_skfda["min"], vs_skfda["max"]],
        "ratio_vs_r_spread": None if vs_r is None else [vs_r["min"], vs_r["max"]],
        "rfda_null_reason": None if r_curves is not None else r_reason,
        "floor_kind": _floor_kind(floor, band_t),
        "floor_s": floor_best.median_s,
        "dense_floor_s": floor.median_s,
        "band_floor_s": None if band_t is None else band_t.median_s,
        "ratio_vs_floor": None if vs_floor is None else vs_floor["median"],
        "ratio_vs_floor_spread": None if vs_floor is None else [vs_floor["min"], vs_floor["max"]],
        # one read of y and nothing else: what a one-pass method cannot beat
        "read_s": None if read_t is None else read_t.median_s,
        "ratio_vs_read": None if vs_read is None else vs_read["median"],
        "ratio_vs_read_spread": None if vs_read is None else [vs_read["min"], vs_read["max"]],
        "mocapfda_peak_bytes": peak,
        "input_bytes": int(curves.y.nbytes),
        "peak_over_input": None if peak is None else peak / curves.y.nbytes,
        "memory": mem or None,
        "runs_s": {name: t.runs_s for name, t in timings.items()},
        "load_average_after": load,
        # The three computed the same thing: their first eigenvalues agree.
        "agreement": {
            "values_rel_diff_mocapfda_vs_skfda": rel_diff(ours_values, theirs.result),
            "values_rel_diff_mocapfda_vs_r": rel_diff(ours_values, r_values),
            "values_rel_diff_skfda_vs_r": rel_diff(theirs.result, r_values),
            "r_df": r_df,
        },
    }


def _kinematics_records(args: argparse.Namespace, notes: list[str]) -> list[dict[str, Any]]:
    from crosscheck.bench_kinematics import angle_error_deg, kinematics_peers
    from crosscheck.bench_kinematics import mocapfda_callable as kinematics_callable

    markers: Markers = make_markers(args.frames, seed=args.seed)
    ours_fn = _try_build(lambda: kinematics_callable(markers), "mocapfda kinematics", notes)
    if ours_fn is None:
        return []
    peers, missing = kinematics_peers()
    for name, reason in missing.items():
        notes.append(f"kinematics peer {name}: {reason}")
        print(notes[-1])
    subsets = {
        name: markers.head(min(args.frames, args.peer_frames)) if slow else markers for name, (_, slow) in peers.items()
    }
    runners = {"mocapfda": ours_fn, **{name: build(subsets[name]) for name, (build, _) in peers.items()}}
    timings = median_times(runners, args.repeat, settle_s=_SETTLE_S)
    ours = timings["mocapfda"]
    mem = _memory("kinematics", args.frames, args.seed, not args.no_memory, notes)
    from crosscheck.bench_report import load_average

    load = load_average()
    records = []
    for name in peers:
        subset, theirs = subsets[name], timings[name]
        ours_rate = args.frames / ours.median_s
        their_rate = subset.n_frames / theirs.median_s
        peak = mem.get("peak_bytes")
        # paired per round: (our frames/s) / (their frames/s) = (their s / their frames) * (our frames / our s)
        vs_peer = paired_ratio([t * args.frames / subset.n_frames for t in theirs.runs_s], ours.runs_s)
        assert vs_peer is not None
        records.append(
            {
                "name": f"kinematics_vs_{name.split()[0]}",
                "family": "kinematics",
                "label": "segment frames x 2 + joint angles (intrinsic xyz)",
                "n_curves": None,
                "n_frames": args.frames,
                "mocapfda_s": ours.median_s,
                "skfda_s": None,
                "rfda_s": None,
                "ratio_vs_skfda": None,
                "ratio_vs_r": None,
                "peer": name,
                "peer_s": theirs.median_s,
                "peer_n_frames": subset.n_frames,
                "mocapfda_frames_per_s": ours_rate,
                "peer_frames_per_s": their_rate,
                "ratio_vs_peer": vs_peer["median"],
                "ratio_vs_peer_spread": [vs_peer["min"], vs_peer["max"]],
                "mocapfda_spread_s": _spread(ours),
                "peer_spread_s": _spread(theirs),
                "mocapfda_peak_bytes": peak,
                "input_bytes": markers.nbytes,
                "peak_over_input": None if peak is None else peak / markers.nbytes,
                "memory": mem or None,
                "runs_s": {"mocapfda": ours.runs_s, "peer": theirs.runs_s},
                "load_average_after": load,
                "angle_error_deg": {
                    "mocapfda": angle_error_deg(ours.result, markers.angles_deg),
                    "peer": angle_error_deg(theirs.result, subset.angles_deg),
                },
            }
        )
    return records


def _print_progress(record: dict[str, Any]) -> None:
    def s(v: float | None) -> str:
        return "   -   " if v is None else f"{v:7.4f}"

    if record["family"] == "kinematics":
        print(
            f"{record['name']:>28} frames={record['n_frames']:>8}  mocapfda {s(record['mocapfda_s'])} s  "
            f"{record['peer']} {s(record['peer_s'])} s ({record['peer_n_frames']} frames)"
        )
    else:
        print(
            f"{record['family']:>12} N={record['n_curves']:>7}  mocapfda {s(record['mocapfda_s'])} s  "
            f"scikit-fda {s(record['skfda_s'])} s  R {s(record['rfda_s'])} s  floor {s(record['floor_s'])} s"
        )


def _floor_note(cases: list[dict[str, Any]]) -> list[str]:
    """How far the largest Fourier/B-spline runs are from one pass over the data."""
    notes = []
    for family in dict.fromkeys(c["family"] for c in cases if c["family"] != "kinematics"):
        rows = [c for c in cases if c["family"] == family and c["mocapfda_s"] is not None]
        if not rows:
            continue
        big = max(rows, key=lambda c: c["n_curves"])
        spec = next(c for c in FDA_CASES if c.name == family)
        gflop = 2 * spec.nbasis * big["n_points"] * big["n_curves"] / 1e9
        text = (
            f"{family} at N={big['n_curves']}: one pass over the data is {big['input_bytes'] / 1e6:.0f} MB and "
            f"{gflop:.2f} GFLOP as a dense matmul, which took {big['dense_floor_s']:.4f} s here "
            f"({big['input_bytes'] / big['dense_floor_s'] / 1e9:.1f} GB/s, {gflop / big['dense_floor_s']:.1f} GFLOP/s)"
        )
        if big.get("band_floor_s") is not None:
            band_gflop = 2 * spec.norder * big["n_points"] * big["n_curves"] / 1e9
            text += (
                f"; the banded product (at most {spec.norder} B-splines are non-zero at a point: about "
                f"{band_gflop:.2f} GFLOP) took {big['band_floor_s']:.4f} s"
            )
        lo, hi = big["ratio_vs_floor_spread"]
        text += (
            f". The floor of each round is the faster of the two ({big['floor_kind']} here, median "
            f"{big['floor_s']:.4f} s); mocapfda took {big['ratio_vs_floor']:.2f}x it (paired rounds, "
            f"min-max {lo:.2f}-{hi:.2f})."
        )
        if big.get("ratio_vs_read") is not None:
            rlo, rhi = big["ratio_vs_read_spread"]
            text += (
                f" One read of y and nothing else (per-curve sums, on the same threads) took "
                f"{big['read_s']:.4f} s; mocapfda took {big['ratio_vs_read']:.2f}x that (min-max "
                f"{rlo:.2f}-{rhi:.2f})."
            )
        notes.append(text)
    return notes


def _load_note(loads: list[list[float] | None], cpus: int | None) -> tuple[bool | None, float | None, str | None]:
    """(load above cores?, max 1-minute load, note) from the load averages read during the run."""
    ones = [x[0] for x in loads if x]
    if not ones or not cpus:
        return None, None, None
    peak = max(ones)
    if peak <= cpus:
        return False, peak, None
    return (
        True,
        peak,
        (
            f"LOAD: the 1-minute load average reached {peak:.2f} on {cpus} usable CPUs during this run: other work "
            "competed for the cores, so absolute times are inflated; the paired ratios (same round, same load) "
            "are the numbers to read, with their spread."
        ),
    )


def run(args: argparse.Namespace) -> int:
    """Run the benchmark described by ``args`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0 when the benchmark ran and wrote its files (targets missed are
        reported, not failures).
    """
    from crosscheck.bench_report import (
        evaluate_targets,
        load_average,
        machine_info,
        plot_times,
        write_json,
        write_markdown,
    )

    _validate(args)
    load_at_start = load_average()
    fda_cases = _select_cases(args.cases)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    notes: list[str] = []

    if args.r == "off":
        r_ok, r_reason = False, "R disabled with --r off"
    else:
        from crosscheck.bench_r import r_availability

        r_ok, r_reason = r_availability()
    if r_ok:
        from crosscheck.bench_r import r_machine_info

        r_info: dict[str, Any] = {"available": True, **r_machine_info()}
    else:
        r_info = {"available": False, "reason": r_reason}
        print(f"R fda column is null: {r_reason}")
        notes.append(f"R fda column is null: {r_reason}")

    cases: list[dict[str, Any]] = []
    for n in args.sizes:
        curves = make_curves(n, seed=args.seed)
        r_curves = None
        if r_ok:
            from crosscheck.bench_r import RCurves

            r_curves = RCurves(curves)
        avx2 = None
        from crosscheck.bench_avx2 import AVX2Worker, has_avx512

        mode = getattr(args, "avx2", "auto")
        if mode == "on" or (mode == "auto" and has_avx512()):
            avx2 = AVX2Worker(n, args.seed)
        try:
            for case in fda_cases:
                cases.append(_fda_record(case, curves, args, r_curves, r_reason, notes, avx2))
                _print_progress(cases[-1])
        finally:
            if r_curves is not None:
                r_curves.close()
            if avx2 is not None:
                avx2.close()
        del curves
    if args.frames:
        for record in _kinematics_records(args, notes):
            cases.append(record)
            _print_progress(record)

    pipeline = None
    if getattr(args, "pipeline_trials", 0):
        from crosscheck.bench_pipeline import pipeline_record

        pipeline = pipeline_record(args.pipeline_trials, args.repeat, args.seed, notes)
        print(
            f"{'pipeline':>12} trials={pipeline['n_trials']}  mocapfda {pipeline['mocapfda_trials_per_s']:.1f} trials/s  "
            f"plain ezc3d+scipy {pipeline['plain_trials_per_s']:.1f} trials/s  ratio {pipeline['ratio_vs_plain']:.2f}  "
            f"--scheduler processes {pipeline['processes_trials_per_s']:.1f} trials/s  "
            f"x{pipeline['processes_vs_one_process']:.2f} of one process (2-process ceiling now "
            f"x{pipeline['parallel_ceiling']:.2f})"
        )

    scale = None
    if getattr(args, "scale_trials", 0) or getattr(args, "scale_curves", 0):
        from crosscheck.bench_scale import scale_record

        scale = scale_record(args.scale_trials, args.scale_curves, args.seed, notes)

    targets = evaluate_targets(cases)
    notes = _floor_note(cases) + notes
    machine = machine_info(r_info, load_at_start)
    loads = [load_at_start] + [c.get("load_average_after") for c in cases] + [machine["load_average_end"]]
    above, peak, load_note = _load_note(loads, machine["cpus_usable"])
    machine["load_above_cores"], machine["load_max_1min"] = above, peak
    if load_note:
        notes.insert(0, load_note)
        print(load_note)
    plot_name = None
    if any(c["family"] != "kinematics" for c in cases):
        plot_times(out / _PLOT_NAME, cases)
        plot_name = _PLOT_NAME
    extra = {"repeat": args.repeat, "seed": args.seed, "targets": targets, "notes": notes}
    if pipeline is not None:
        extra["pipeline"] = pipeline
    if scale is not None:
        extra["scale"] = scale
    write_json(out / "bench.json", machine, cases, extra)
    write_markdown(out / "bench.md", machine, cases, targets, notes, plot_name, args.repeat)
    if pipeline is not None:
        from crosscheck.bench_pipeline import markdown as pipeline_markdown

        with (out / "bench.md").open("a") as fh:
            fh.write(pipeline_markdown(pipeline))
    if scale is not None:
        from crosscheck.bench_scale import markdown as scale_markdown

        with (out / "bench.md").open("a") as fh:
            fh.write(scale_markdown(scale))
        print(scale_markdown(scale))
    print(f"wrote {out / 'bench.json'} and {out / 'bench.md'}")
    return 0
