"""Tests of ``python -m crosscheck bench``: it runs at tiny sizes and writes its files.

This is a benchmark, not a timed test: nothing here asserts a speed. The
tests check the pieces the numbers rest on (median-of-K timing, the seeded
inputs, the one-pass floor, the kinematics baseline against the known truth,
that scikit-fda is set up to compute what mocapfda computes, the memory
probe's input size) and that a tiny run writes ``bench.json`` with the issue's
keys and ``bench.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

from crosscheck import bench
from crosscheck.bench_data import N_POINTS, make_curves, make_markers
from crosscheck.bench_fda import (
    FDA_CASES,
    floor_callable,
    mocapfda_callable,
    rel_diff,
    skfda_callable,
)
from crosscheck.bench_kinematics import (
    angle_error_deg,
    kinematics_peers,
    scipy_callable,
)
from crosscheck.bench_memory import _child_env, measure_in_subprocess
from crosscheck.bench_report import evaluate_targets
from crosscheck.bench_timing import SelfTimed, median_time, median_times, paired_ratio, round_orders

CASE_KEYS = {
    "name",
    "n_curves",
    "mocapfda_s",
    "skfda_s",
    "rfda_s",
    "ratio_vs_skfda",
    "ratio_vs_r",
    "mocapfda_peak_bytes",
    "input_bytes",
}


def _parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    return parser.parse_args(argv)


# ---------------------------------------------------------------- timing


def test_median_time_warms_up_then_takes_the_median_of_the_timed_runs() -> None:
    calls: list[int] = []
    # warm-up is not timed, so the clock is read only around the 3 timed runs
    ticks = iter([10.0, 10.5, 20.0, 23.0, 30.0, 30.25])

    timing = median_time(lambda: calls.append(1) or len(calls), 3, warmup=2, clock=lambda: next(ticks))

    assert len(calls) == 5
    assert timing.runs_s == [0.5, 3.0, 0.25]
    assert timing.median_s == 0.5
    assert timing.result == 5  # what the last run returned


@pytest.mark.parametrize("repeat", [0, -1, 1.5, True])
def test_median_time_rejects_a_bad_repeat(repeat: object) -> None:
    with pytest.raises(ValueError, match="repeat must be an int >= 1"):
        median_time(lambda: None, repeat)  # type: ignore[arg-type]


def test_median_times_interleaves_rounds_and_trusts_self_timed_runners() -> None:
    order: list[str] = []
    ticks = iter([0.0, 4.0, 10.0, 11.0])  # only "wall" reads the clock, in its 2 timed rounds
    runners = {
        "wall": lambda: order.append("wall"),
        "inside": SelfTimed(lambda: (order.append("inside"), (0.125, "r"))[1]),
    }
    out = median_times(runners, 2, warmup=1, clock=lambda: next(ticks))
    # one warm-up round, then two timed rounds, in the orders of round_orders(2)
    assert order == ["wall", "inside", "inside", "wall", "wall", "inside"]
    assert out["wall"].runs_s == [4.0, 1.0] and out["wall"].median_s == 2.5
    assert out["inside"].runs_s == [0.125, 0.125] and out["inside"].result == "r"


def test_median_times_settles_before_every_timed_run_only() -> None:
    events: list[object] = []
    runners = {"a": lambda: events.append("a"), "b": SelfTimed(lambda: (events.append("b"), (1.0, None))[1])}
    median_times(runners, 2, warmup=1, settle_s=0.25, sleep=events.append, clock=lambda: 0.0)
    # warm-up round without pauses, then a pause before each of the 2 x 2 timed runs (round_orders(2))
    assert events == ["a", "b"] + [0.25, "b", 0.25, "a"] + [0.25, "a", 0.25, "b"]
    with pytest.raises(ValueError, match="settle_s must be >= 0"):
        median_times(runners, 1, settle_s=-1.0)


@pytest.mark.parametrize("k", range(1, 9))
def test_round_orders_put_each_implementation_after_each_other_equally_often(k: int) -> None:
    from collections import Counter

    rows = round_orders(k)
    assert len(rows) == (k if k % 2 == 0 or k == 1 else 2 * k)
    assert all(sorted(row) == list(range(k)) for row in rows)
    follows = Counter((row[i], row[i + 1]) for row in rows for i in range(k - 1))
    assert len(follows) == k * (k - 1) and len(set(follows.values())) <= 1  # every ordered pair, as often
    for bad in (0, -1, 2.0, True):
        with pytest.raises(ValueError, match="k must be an int >= 1"):
            round_orders(bad)  # type: ignore[arg-type]


def test_median_times_follows_the_design_round_by_round() -> None:
    order: list[str] = []
    runners = {name: (lambda n=name: order.append(n)) for name in "abcd"}
    median_times(runners, 4, warmup=0, clock=lambda: 0.0)
    assert [order[i : i + 4] for i in range(0, 16, 4)] == [["abcd"[j] for j in row] for row in round_orders(4)]


def test_paired_ratio_is_taken_round_by_round() -> None:
    # a slow round slows both: the per-round ratio stays 2, the ratio of the medians would not
    out = paired_ratio([2.0, 20.0, 4.0, 2.2], [1.0, 10.0, 2.0, 1.0])
    assert out is not None and out["rounds"] == [2.0, 2.0, 2.0, 2.2]
    assert out["median"] == 2.0 and (out["min"], out["max"]) == (2.0, 2.2)
    assert paired_ratio([], [1.0]) is None
    with pytest.raises(ValueError, match="same rounds"):
        paired_ratio([1.0], [1.0, 2.0])


def test_load_above_the_core_count_is_flagged() -> None:
    above, peak, note = bench._load_note([[0.5, 0.4, 0.3], None, [3.5, 1.0, 1.0]], 2)
    assert above is True and peak == 3.5 and "3.50 on 2 usable CPUs" in note
    assert bench._load_note([[1.9, 1.0, 1.0]], 2) == (False, 1.9, None)
    assert bench._load_note([None], 2) == (None, None, None)


def test_band_floor_is_the_banded_product_and_only_for_b_splines() -> None:
    from crosscheck.bench_fda import band_floor_callable
    from mocapfda.rfda import basis_matrix

    curves = make_curves(30, seed=0)
    fourier, bspline = FDA_CASES
    assert band_floor_callable(fourier, curves) is None
    phi = basis_matrix(bspline.skfda_basis(), curves.argvals)
    np.testing.assert_allclose(band_floor_callable(bspline, curves)(), phi.T @ curves.y, rtol=1e-12, atol=1e-12)


def test_read_floor_reads_every_value_once() -> None:
    from crosscheck.bench_fda import read_floor_callable

    curves = make_curves(5000, seed=1)  # several blocks of smooth_basis's width
    np.testing.assert_allclose(read_floor_callable(curves)(), curves.y.sum(axis=0), rtol=1e-13)


def test_floor_kind_names_the_faster_floor() -> None:
    from crosscheck.bench_timing import Timing

    dense, band = Timing(0.0106, [0.0106], None), Timing(0.0201, [0.0201], None)
    assert bench._floor_kind(dense, band) == "dense matmul"  # a B-spline case where the dense matmul won
    assert bench._floor_kind(band, dense) == "banded product"
    assert bench._floor_kind(dense, None) == "dense matmul"


def test_median_times_needs_a_runner() -> None:
    with pytest.raises(ValueError, match="at least one implementation"):
        median_times({}, 3)


# ---------------------------------------------------------------- data


def test_curves_are_seeded_in_r_layout_and_differ_between_seeds() -> None:
    a, b, c = make_curves(7, seed=3), make_curves(7, seed=3), make_curves(7, seed=4)
    assert a.y.shape == (N_POINTS, 7) and a.y.flags.c_contiguous
    np.testing.assert_array_equal(a.y, b.y)
    assert not np.array_equal(a.y, c.y)
    np.testing.assert_array_equal(a.argvals, np.linspace(0, 1, N_POINTS))
    gen = make_curves(7, seed=np.random.default_rng(3))
    np.testing.assert_array_equal(gen.y, a.y)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"n_curves": 0}, ValueError, "n_curves must be at least 1"),
        ({"n_curves": 2.5}, TypeError, "n_curves must be an int"),
        (
            {"n_curves": 3, "seed": "zero"},
            TypeError,
            "seed must be an int >= 0, a numpy.random.SeedSequence or a numpy.random.Generator",
        ),
        ({"n_curves": 3, "seed": -1}, ValueError, "seed must be a non-negative int"),
    ],
)
def test_make_curves_rejects_bad_arguments(kwargs: dict, error: type, message: str) -> None:
    with pytest.raises(error, match=message):
        make_curves(**kwargs)


def test_markers_encode_the_known_segment_frames() -> None:
    markers = make_markers(200, seed=5)
    # an independent Gram-Schmidt, written out, on the parent's markers ...
    p = markers.parent
    z = p["z_end"] - p["z_start"]
    z /= np.linalg.norm(z, axis=1)[:, None]
    v = p["plane"] - p["z_start"]
    x = v - (v * z).sum(axis=1)[:, None] * z
    x /= np.linalg.norm(x, axis=1)[:, None]
    # ... must give orthonormal axes, and the child's long axis is rigidly attached at the knee
    np.testing.assert_allclose((x * z).sum(axis=1), 0.0, atol=1e-12)
    np.testing.assert_array_equal(markers.child["z_start"], p["z_end"])
    assert markers.nbytes == 6 * 200 * 3 * 8
    head = markers.head(10)
    assert head.n_frames == 10
    np.testing.assert_array_equal(head.child["plane"], markers.child["plane"][:10])


def test_scipy_baseline_recovers_the_true_angles() -> None:
    markers = make_markers(500, seed=2)
    angles = scipy_callable(markers)()
    assert angle_error_deg(angles, markers.angles_deg) < 1e-9
    assert np.ptp(markers.angles_deg[:, 0]) > 30  # a real flexion range, not a trivial pose


def test_mocapfda_kinematics_agrees_with_the_truth() -> None:
    from crosscheck.bench_kinematics import mocapfda_callable as kinematics_callable

    markers = make_markers(500, seed=2)
    assert angle_error_deg(kinematics_callable(markers)(), markers.angles_deg) < 1e-9


def test_kinematics_peers_always_include_scipy_and_explain_missing_ones() -> None:
    peers, missing = kinematics_peers()
    assert any(name.startswith("scipy ") for name in peers)
    for name, (build, slow) in peers.items():
        markers = make_markers(50, seed=1)
        assert angle_error_deg(build(markers)(), markers.angles_deg) < 1e-9, name
        assert isinstance(slow, bool)
    for reason in missing.values():
        assert "pip install" in reason


def test_angle_error_wraps_around_360_degrees() -> None:
    assert angle_error_deg(np.array([[359.5, 0.0, 10.0]]), np.array([[-0.5, 0.0, 9.0]])) == pytest.approx(1.0)


# ---------------------------------------------------------------- fda cases


def test_floor_is_the_least_squares_projection_of_the_data() -> None:
    case = FDA_CASES[0]
    curves = make_curves(20, seed=0)
    phi = np.asarray(case.skfda_basis()(curves.argvals))[:, :, 0].T  # (points, nbasis)
    expected = np.linalg.lstsq(phi, curves.y, rcond=None)[0]
    np.testing.assert_allclose(floor_callable(case, curves)(), expected, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("case", FDA_CASES, ids=lambda c: c.name)
def test_skfda_is_set_up_to_compute_what_mocapfda_computes(case) -> None:
    curves = make_curves(40, seed=1)
    ours = mocapfda_callable(case, curves)()
    theirs = skfda_callable(case, curves)()
    assert ours.shape == theirs.shape == (case.nharm,)
    assert np.all(np.diff(theirs) <= 0) and theirs[-1] > 0
    assert rel_diff(ours, theirs) < 1e-8


def test_rel_diff_is_max_abs_difference_over_max_abs_reference() -> None:
    assert rel_diff(np.array([1.0, 3.0]), np.array([2.0, 4.0])) == 0.25
    assert rel_diff(None, np.ones(2)) is None
    with pytest.raises(ValueError, match="cannot compare arrays of shapes"):
        rel_diff(np.ones(2), np.ones(3))


# ---------------------------------------------------------------- memory


def test_memory_probe_reports_the_input_size_and_a_positive_peak() -> None:
    out = measure_in_subprocess("fourier21", 60, seed=0)
    assert out["input_bytes"] == N_POINTS * 60 * 8
    assert out["peak_bytes"] >= out["tracemalloc_peak_bytes"] > 0


def test_memory_probe_explains_a_failing_child() -> None:
    with pytest.raises(RuntimeError, match="unknown case 'nope'"):
        measure_in_subprocess("nope", 10, seed=0)


def test_child_env_puts_this_interpreters_lib_first(monkeypatch: pytest.MonkeyPatch) -> None:
    # what rpy2 does to the environment when it loads R on Debian
    monkeypatch.setenv("LD_LIBRARY_PATH", "/usr/lib/R/lib:/usr/lib/x86_64-linux-gnu")
    own = os.path.join(sys.base_prefix, "lib")
    env = _child_env()
    if os.path.isdir(own):
        assert env["LD_LIBRARY_PATH"].split(os.pathsep)[0] == own
    assert env["LD_LIBRARY_PATH"].endswith("/usr/lib/R/lib:/usr/lib/x86_64-linux-gnu")


# ---------------------------------------------------------------- targets and CLI


def test_targets_are_judged_at_n_100000_only() -> None:
    cases = [
        {"family": "fourier21", "n_curves": 1000, "mocapfda_s": 0.001, "ratio_vs_skfda": 99.0},
        {
            "family": "fourier21",
            "n_curves": 100_000,
            "mocapfda_s": 0.09,
            "ratio_vs_skfda": 3.0,
            "ratio_vs_r": None,
            "peak_over_input": 1.2,
        },
    ]
    by_target = {t["target"]: t for t in evaluate_targets(cases)}
    assert by_target["Fourier: mocapfda smooth + pca_fd <= 0.08 s at N=100000"] == {
        "target": "Fourier: mocapfda smooth + pca_fd <= 0.08 s at N=100000",
        "measured": 0.09,
        "met": False,
    }
    assert by_target["Fourier: >= 3x faster than scikit-fda"]["met"] is True
    assert by_target["Fourier: > 10x faster than R fda"]["met"] is None  # R absent: not judged
    assert by_target["B-spline: >= 3x faster than scikit-fda"]["met"] is None  # not run


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--sizes", "10,abc"], "--sizes must be comma-separated positive integers"),
        (["--sizes", "0"], "each >= 1"),
        (["--repeat", "0"], "expected an integer >= 1"),
        (["--frames", "-5"], "expected a non-negative integer"),
    ],
)
def test_bad_options_are_rejected_with_a_clear_message(argv, message, capsys) -> None:
    with pytest.raises(SystemExit):
        _parse(argv + ["--out", "x"])
    assert message in capsys.readouterr().err


def test_unknown_case_is_rejected(tmp_path: Path) -> None:
    args = _parse(["--sizes", "10", "--cases", "fourier21,wavelet", "--out", str(tmp_path)])
    with pytest.raises(ValueError, match=r"unknown --cases \['wavelet'\]; choose from"):
        bench.run(args)


def test_namespace_from_python_is_validated(tmp_path: Path) -> None:
    args = _parse(["--out", str(tmp_path)])
    args.repeat = 0
    with pytest.raises(ValueError, match="repeat must be an int >= 1"):
        bench.run(args)


@pytest.mark.slow
def test_tiny_run_without_r_writes_json_and_markdown(tmp_path: Path, capsys) -> None:
    args = _parse(
        [
            "--sizes",
            "40",
            "--repeat",
            "2",
            "--frames",
            "300",
            "--r",
            "off",
            "--no-memory",
            "--pipeline-trials",
            "4",
            "--out",
            str(tmp_path),
        ]
    )
    assert bench.run(args) == 0
    printed = capsys.readouterr().out
    assert "R fda column is null: R disabled with --r off" in printed

    report = json.loads((tmp_path / "bench.json").read_text())
    assert set(report) >= {"machine", "cases", "targets"}
    assert {"cpu_model", "cpu_count", "numpy", "scipy", "blas", "r"} <= set(report["machine"])
    assert report["pipeline"]["n_trials"] == 4 and report["pipeline"]["max_abs_diff_deg"] < 1e-9
    assert report["machine"]["r"] == {"available": False, "reason": "R disabled with --r off"}
    fda = [c for c in report["cases"] if c["family"] != "kinematics"]
    assert sorted((c["family"], c["n_curves"]) for c in fda) == sorted((case.name, 40) for case in FDA_CASES)
    for c in report["cases"]:
        assert CASE_KEYS <= set(c)
        assert c["rfda_s"] is None and c["ratio_vs_r"] is None
        assert c["mocapfda_s"] > 0
    for c in fda:
        assert c["input_bytes"] == N_POINTS * c["n_curves"] * 8
        rounds = [a / b for a, b in zip(c["runs_s"]["skfda"], c["runs_s"]["mocapfda"])]
        assert c["ratio_vs_skfda"] == pytest.approx(float(np.median(rounds)))  # paired, round by round
        assert c["ratio_vs_skfda_spread"] == pytest.approx([min(rounds), max(rounds)])
        assert c["rounds"] == 2 and len(c["runs_s"]["floor"]) == 2
        assert c["rfda_null_reason"] == "R disabled with --r off"
        assert c["agreement"]["values_rel_diff_mocapfda_vs_skfda"] < 1e-8
    bspline = next(c for c in fda if c["family"] == "bspline30")
    assert bspline["band_floor_s"] > 0 and bspline["floor_s"] <= bspline["dense_floor_s"]
    for c in fda:  # one read of y, paired like the rest
        reads = [a / b for a, b in zip(c["runs_s"]["mocapfda"], c["runs_s"]["read"])]
        assert c["read_s"] > 0 and c["ratio_vs_read"] == pytest.approx(float(np.median(reads)))
    assert report["machine"]["load_above_cores"] in (True, False)
    kin = [c for c in report["cases"] if c["family"] == "kinematics"]
    assert kin and all(c["n_frames"] == 300 and c["angle_error_deg"]["mocapfda"] < 1e-9 for c in kin)

    md = (tmp_path / "bench.md").read_text()
    assert "| case | N | mocapfda s | scikit-fda s | R fda s |" in md
    assert "| fourier21_n40 | 40 |" in md and "R fda not used: R disabled with --r off" in md
    assert (tmp_path / "bench_time.png").stat().st_size > 1000


@pytest.mark.slow
@pytest.mark.live_r
def test_tiny_run_with_live_r_times_r_inside_r(tmp_path: Path) -> None:
    from crosscheck.bench_r import r_availability

    ok, reason = r_availability()
    if not ok:
        pytest.skip(f"R fda not available: {reason}")
    args = _parse(
        [
            "--sizes",
            "40",
            "--repeat",
            "2",
            "--frames",
            "0",
            "--no-memory",
            "--pipeline-trials",
            "0",
            "--cases",
            "fourier21",
            "--out",
            str(tmp_path),
        ]
    )
    assert bench.run(args) == 0
    report = json.loads((tmp_path / "bench.json").read_text())
    (case,) = report["cases"]
    assert case["rfda_s"] > 0 and len(case["runs_s"]["rfda"]) == 2
    rounds = [a / b for a, b in zip(case["runs_s"]["rfda"], case["runs_s"]["mocapfda"])]
    assert case["ratio_vs_r"] == pytest.approx(float(np.median(rounds)))  # paired, round by round
    # R computed the same eigenvalues (R integrates numerically: not to machine precision)
    assert case["agreement"]["values_rel_diff_mocapfda_vs_r"] < 1e-6
    assert report["machine"]["r"]["fda_version"]


@pytest.mark.slow
def test_the_avx2_path_is_timed_in_a_worker_with_openblas_haswell_kernels(tmp_path: Path) -> None:
    """--avx2 on: the worker loads OpenBLAS's Haswell (AVX2) kernels and gives the in-process numbers."""
    args = _parse(
        ["--sizes", "30", "--repeat", "2", "--frames", "0", "--r", "off", "--no-memory", "--pipeline-trials", "0",
         "--avx2", "on", "--cases", "fourier21", "--out", str(tmp_path)]
    )  # fmt: skip
    assert bench.run(args) == 0
    report = json.loads((tmp_path / "bench.json").read_text())
    (case,) = [c for c in report["cases"] if c["family"] == "fourier21"]
    assert set(case["avx2_blas"]) == {"Haswell"} and case["mocapfda_avx2_s"] > 0  # numpy's and scipy's OpenBLAS
    assert len(case["runs_s"]["mocapfda_avx2"]) == 2 and case["avx2_ratio_vs_floor"] > 0
    assert report["machine"]["engine"] == "numpy" and "AVX2" in report["machine"]["cpu_vector_features"]
    assert "AVX2 path/floor" in (tmp_path / "bench.md").read_text()
    # off: no worker, no column values
    args = _parse(["--sizes", "30", "--repeat", "1", "--frames", "0", "--r", "off", "--no-memory",
                   "--pipeline-trials", "0", "--avx2", "off", "--cases", "fourier21", "--out", str(tmp_path / "o")])  # fmt: skip
    assert bench.run(args) == 0
    (case,) = json.loads((tmp_path / "o" / "bench.json").read_text())["cases"]
    assert case["mocapfda_avx2_s"] is None and case["avx2_blas"] is None
