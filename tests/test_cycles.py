"""Tests for mocapfda.cycles: events, linear and DTW normalisation, mean cycle."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.signal import find_peaks

from mocapfda.cycles import (
    DTWResult,
    dtw_normalise,
    find_cycle_events,
    mean_cycle,
    time_normalise,
)

FS = 200.0


def _true_maxima(phase_fn, duration: float, fs: float, shape_fn) -> np.ndarray:
    """Maxima of the noise-free signal, located on a 50x finer grid (in samples)."""
    td = np.arange(0.0, duration, 1.0 / (50 * fs))
    peaks, _ = find_peaks(shape_fn(phase_fn(td)), prominence=0.5)
    return td[peaks] * fs


def _gait_like(phase: np.ndarray) -> np.ndarray:
    # asymmetric cycle: fundamental plus a second harmonic
    return np.cos(phase) + 0.3 * np.cos(2 * phase + 1.0)


# ---------------------------------------------------------------- events


@pytest.mark.parametrize("seed", range(5))
def test_events_constant_speed_with_noise(seed: int) -> None:
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 15.0, 1.0 / FS)
    phase_fn = lambda s: 2 * np.pi * 0.8 * s
    z = _gait_like(phase_fn(t)) + rng.normal(0.0, 0.02, t.size)
    events = find_cycle_events(z, FS)
    truth = _true_maxima(phase_fn, 15.0, FS, _gait_like)
    assert events.shape == truth.shape  # no spurious or missed cycles
    assert np.abs(events - truth).max() < 1.5


@pytest.mark.parametrize("seed", range(5))
def test_events_varying_speed_chirp(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    t = np.arange(0.0, 15.0, 1.0 / FS)
    phase_fn = lambda s: 2 * np.pi * (0.6 * s + 0.02 * s**2)
    z = _gait_like(phase_fn(t)) + rng.normal(0.0, 0.02, t.size)
    events = find_cycle_events(z, FS)
    truth = _true_maxima(phase_fn, 15.0, FS, _gait_like)
    assert events.shape == truth.shape
    assert np.abs(events - truth).max() < 2.0


def test_events_noise_free_are_subsample_accurate() -> None:
    t = np.arange(0.0, 10.0, 1.0 / FS)
    phase_fn = lambda s: 2 * np.pi * 0.7 * s + 0.4
    events = find_cycle_events(np.cos(phase_fn(t)), FS)
    truth = (2 * np.pi * np.arange(1, 7) - 0.4) / (2 * np.pi * 0.7) * FS  # cos maxima: phase = 2 pi k
    np.testing.assert_allclose(events, truth, atol=0.1)
    integer = find_cycle_events(np.cos(phase_fn(t)), FS, refine=False)
    assert integer.dtype.kind == "i"
    np.testing.assert_array_equal(integer, np.rint(truth).astype(int))


def test_minima_and_explicit_options() -> None:
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 12.0, 1.0 / FS)
    z = np.cos(2 * np.pi * 0.5 * t) + rng.normal(0, 0.01, t.size)
    minima = find_cycle_events(z, FS, kind="min", min_period_s=1.0, smooth_hz=3.0, prominence=0.5)
    np.testing.assert_allclose(minima, (np.arange(6) + 0.5) * 2.0 * FS, atol=1.5)  # cos minima at 1, 3, 5 s


def test_small_bumps_do_not_create_events() -> None:
    # A secondary bump (not noise) of 10 % amplitude between the main peaks must not count.
    t = np.arange(0.0, 10.0, 1.0 / FS)
    z = np.cos(2 * np.pi * 0.5 * t) + 0.1 * np.exp(-(((t % 2.0) - 1.0) ** 2) / 0.005)
    events = find_cycle_events(z, FS, smooth_hz=np.inf)
    np.testing.assert_allclose(events, [400.0, 800.0, 1200.0, 1600.0], atol=0.1)
    # with a tiny prominence the bumps do count: the default is what rejects them
    assert find_cycle_events(z, FS, smooth_hz=np.inf, prominence=1e-3, min_period_s=0.2).size > 4


@pytest.mark.parametrize(
    ("call", "exc", "pattern"),
    [
        (lambda: find_cycle_events(np.zeros((10, 2)), FS), ValueError, "1-D"),
        (lambda: find_cycle_events(np.r_[np.zeros(50), np.nan], FS), ValueError, "fill the gaps"),
        (lambda: find_cycle_events(np.zeros(5), FS), ValueError, "too short"),
        (lambda: find_cycle_events(np.ones(500), FS), ValueError, "could not estimate the cycle period"),
        (lambda: find_cycle_events(np.sin(np.linspace(0, 3, 500)), FS), ValueError, "fewer than two cycles"),
        (lambda: find_cycle_events(np.sin(np.arange(500.0)), -1.0), ValueError, "fs must be positive"),
        (lambda: find_cycle_events(np.sin(np.arange(500.0)), FS, kind="peak"), ValueError, "kind must be"),
        (lambda: find_cycle_events(["a", "b"], FS), TypeError, "numeric"),
    ],
)
def test_event_failure_paths(call, exc: type, pattern: str) -> None:
    with pytest.raises(exc, match=pattern):
        call()


# ---------------------------------------------------------------- linear normalisation


def test_time_normalise_exact_on_linear_signals() -> None:
    n = 500
    frames = np.arange(n, dtype=float)
    x = np.column_stack([3.0 + 0.25 * frames, -2.0 * frames])  # linear in the frame index
    events = np.array([10.3, 120.0, 201.75, 390.5])
    cycles = time_normalise(x, events, n_points=101)
    assert cycles.shape == (3, 101, 2)
    for i in range(3):
        pos = events[i] + (events[i + 1] - events[i]) * np.arange(101) / 100.0
        np.testing.assert_allclose(cycles[i, :, 0], 3.0 + 0.25 * pos, rtol=0, atol=1e-12)
        np.testing.assert_allclose(cycles[i, :, 1], -2.0 * pos, rtol=0, atol=1e-11)


def test_time_normalise_matches_np_interp() -> None:
    rng = np.random.default_rng(0)
    x = rng.normal(size=300)
    events = np.sort(rng.uniform(0, 299, 6))
    cycles = time_normalise(x, events, n_points=37)
    for i in range(5):
        grid = np.linspace(events[i], events[i + 1], 37)
        np.testing.assert_allclose(cycles[i], np.interp(grid, np.arange(300), x), atol=1e-13)


def test_endpoint_convention() -> None:
    x = np.sin(np.arange(400) / 17.0)
    events = [5.5, 100.0, 250.25, 399.0]
    cycles = time_normalise(x, events, n_points=101)
    # 100 % of cycle i and 0 % of cycle i + 1 are the same event
    np.testing.assert_array_equal(cycles[:-1, -1], cycles[1:, 0])
    np.testing.assert_allclose(cycles[-1, -1], x[399])
    open_cycles = time_normalise(x, events, n_points=100, endpoint=False)
    assert open_cycles.shape == (3, 100)
    np.testing.assert_allclose(open_cycles, cycles[:, :100], atol=1e-13)  # 1 % steps either way


def test_events_in_seconds() -> None:
    x = np.arange(1000.0)
    by_sample = time_normalise(x, [100.0, 300.0, 700.0], 11)
    by_time = time_normalise(x, [0.5, 1.5, 3.5], 11, fs=200.0)
    np.testing.assert_allclose(by_time, by_sample)


def test_nan_propagates_only_into_affected_cycles() -> None:
    x = np.arange(300.0)
    x[150] = np.nan
    cycles = time_normalise(x, [0, 100, 200, 299], 51)
    assert np.isfinite(cycles[[0, 2]]).all()
    assert np.isnan(cycles[1]).any() and np.isfinite(cycles[1, 0])


@pytest.mark.parametrize(
    ("kwargs", "exc", "pattern"),
    [
        ({"events": [10.0]}, ValueError, "at least 2 events"),
        ({"events": [10.0, 5.0, 20.0]}, ValueError, "strictly increasing"),
        ({"events": [10.0, 10.0]}, ValueError, "strictly increasing"),
        ({"events": [-1.0, 50.0]}, ValueError, "within the recording"),
        ({"events": [10.0, 100.0]}, ValueError, r"within the recording, \[0, 99\]"),
        ({"events": [[1.0, 2.0]]}, ValueError, "events must be 1-D"),
        ({"n_points": 1}, ValueError, "n_points must be at least 2"),
        ({"n_points": 10.5}, TypeError, "n_points must be an integer"),
        ({"x": np.zeros(1)}, ValueError, "at least 2 frames"),
        ({"x": "abc"}, TypeError, "numeric"),
        ({"fs": 0.0}, ValueError, "fs must be positive"),
    ],
)
def test_time_normalise_failure_paths(kwargs: dict, exc: type, pattern: str) -> None:
    args = {"x": np.zeros(100), "events": [0.0, 50.0, 99.0], "n_points": 101}
    args.update(kwargs)
    fs = args.pop("fs", None)
    with pytest.raises(exc, match=pattern):
        time_normalise(args["x"], args["events"], args["n_points"], fs=fs)


# ---------------------------------------------------------------- mean cycle


def test_mean_cycle_nan_aware() -> None:
    c = np.array([[1.0, 2.0, np.nan], [3.0, np.nan, np.nan], [5.0, 6.0, np.nan]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = mean_cycle(c)
    np.testing.assert_allclose(m[:2], [3.0, 4.0])
    assert np.isnan(m[2])  # no cycle observed at that time point
    rng = np.random.default_rng(1)
    full = rng.normal(size=(7, 11, 2))
    np.testing.assert_allclose(mean_cycle(full), full.mean(axis=0))


def test_mean_cycle_errors() -> None:
    with pytest.raises(ValueError, match=r"cycle\(s\) \[1\] are entirely NaN"):
        mean_cycle([[1.0, 2.0], [np.nan, np.nan]])
    with pytest.raises(ValueError, match="at least one cycle"):
        mean_cycle(np.zeros(5))
    with pytest.raises(TypeError, match="numeric"):
        mean_cycle([["a", "b"]])


# ---------------------------------------------------------------- DTW


def _dtw_brute_force(a: np.ndarray, b: np.ndarray, window: int | None = None) -> float:
    n, m = len(a), len(b)
    d = np.full((n + 1, m + 1), np.inf)
    d[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            if window is not None and abs(i - j) > window:
                continue
            d[i, j] = (a[i - 1] - b[j - 1]) ** 2 + min(d[i - 1, j], d[i, j - 1], d[i - 1, j - 1])
    return d[n, m]


def _shape(s: np.ndarray) -> np.ndarray:
    return np.sin(2 * np.pi * s) + 0.5 * np.sin(4 * np.pi * s)


def test_dtw_recovers_known_warp_better_than_linear() -> None:
    u = np.linspace(0.0, 1.0, 101)
    template = _shape(u)
    warps = [u**1.3, u**0.8, u + 0.08 * np.sin(2 * np.pi * u)]
    cycles = np.array([_shape(w) for w in warps])
    res = dtw_normalise(cycles, template)
    assert isinstance(res, DTWResult) and res.warped.shape == (3, 101)
    for k, w in enumerate(warps):
        linear_err = np.abs(cycles[k] - template).max()
        dtw_err = np.abs(res.warped[k] - template).max()
        assert dtw_err < 0.25 * linear_err
        # The path maps template time u to cycle time w^{-1}(u): cycle sample j at
        # template sample i means w(j / 100) ~ i / 100.
        i, j = res.paths[k].T
        assert np.abs(np.interp(j / 100.0, u, w) - i / 100.0).max() < 0.05


def test_dtw_distance_matches_brute_force_with_and_without_band() -> None:
    rng = np.random.default_rng(3)
    cycles = rng.normal(size=(3, 30))
    template = rng.normal(size=30)
    free = dtw_normalise(cycles, template, n_points=30)
    banded = dtw_normalise(cycles, template, n_points=30, window=3)
    for k in range(3):
        assert free.distance[k] == pytest.approx(_dtw_brute_force(template, cycles[k]), rel=1e-12)
        assert banded.distance[k] == pytest.approx(_dtw_brute_force(template, cycles[k], 3), rel=1e-12)
        p = banded.paths[k]
        assert np.abs(p[:, 0] - p[:, 1]).max() <= 3
        # path is monotone, connected, pinned at both ends, and its cost is the distance
        steps = np.diff(p, axis=0)
        assert ((steps == [1, 0]) | (steps == [0, 1]) | (steps == [1, 1])).all(axis=1).all()
        assert p[0].tolist() == [0, 0] and p[-1].tolist() == [29, 29]
        assert ((template[p[:, 0]] - cycles[k][p[:, 1]]) ** 2).sum() == pytest.approx(banded.distance[k])


def test_dtw_identity_and_default_template() -> None:
    u = np.linspace(0, 1, 51)
    same = np.array([_shape(u)] * 4)
    res = dtw_normalise(same, n_points=51)  # template = mean = the common cycle
    np.testing.assert_allclose(res.warped, same, atol=1e-12)
    for p in res.paths:
        np.testing.assert_array_equal(p, np.column_stack([np.arange(51), np.arange(51)]))


def test_dtw_raw_cycles_of_different_length_and_multivariate() -> None:
    raw = [np.column_stack([_shape(np.linspace(0, 1, n)), np.cos(2 * np.pi * np.linspace(0, 1, n))]) for n in (80, 120)]
    res = dtw_normalise(raw, n_points=61)
    assert res.warped.shape == (2, 61, 2)
    u = np.linspace(0, 1, 61)
    np.testing.assert_allclose(res.warped[0, :, 1], np.cos(2 * np.pi * u), atol=1e-2)


@pytest.mark.parametrize(
    ("call", "exc", "pattern"),
    [
        (lambda: dtw_normalise([]), ValueError, "empty"),
        (lambda: dtw_normalise([np.r_[1.0, np.nan, 2.0]]), ValueError, "NaN"),
        (lambda: dtw_normalise(np.zeros((2, 10)), window=-1), ValueError, "window must be"),
        (lambda: dtw_normalise(np.zeros((2, 10)), np.zeros((10, 2)), n_points=10), ValueError, "variable"),
        (lambda: dtw_normalise(np.zeros((2, 10)), n_points=1), ValueError, "n_points"),
        (lambda: dtw_normalise(5.0), TypeError, "must be an array"),
        (lambda: dtw_normalise([np.zeros((3, 3, 3))]), ValueError, r"cycles\[0\] must have shape"),
    ],
)
def test_dtw_failure_paths(call, exc: type, pattern: str) -> None:
    with pytest.raises(exc, match=pattern):
        call()


def test_time_normalise_trailing_dimensions() -> None:
    # e.g. markers (n_frames, n_markers, 3): every trailing entry is normalised alike
    rng = np.random.default_rng(2)
    x = rng.normal(size=(200, 4, 3))
    events = [3.5, 90.0, 180.25]
    cycles = time_normalise(x, events, 21)
    assert cycles.shape == (2, 21, 4, 3)
    flat = time_normalise(x.reshape(200, 12), events, 21)
    np.testing.assert_array_equal(cycles.reshape(2, 21, 12), flat)
    grid = np.linspace(events[1], events[2], 21)
    np.testing.assert_allclose(cycles[1, :, 2, 1], np.interp(grid, np.arange(200), x[:, 2, 1]), atol=1e-13)


def test_events_feed_time_normalise() -> None:
    # end to end: events of a cosine at its maxima -> cycles that start and end at the maximum
    t = np.arange(0.0, 10.0, 1.0 / FS)
    z = np.cos(2 * np.pi * 0.5 * t)
    cycles = time_normalise(z, find_cycle_events(z, FS), 101)
    assert cycles.shape == (3, 101)
    np.testing.assert_allclose(cycles[:, [0, -1]], 1.0, atol=1e-6)
    np.testing.assert_allclose(cycles[:, 50], -1.0, atol=1e-3)  # the minimum at 50 % of the cycle


@pytest.mark.parametrize("speed_variation", [0.0, 0.3, 0.5, 0.9])
def test_robot_arm_events_survive_strong_speed_variation(speed_variation: float) -> None:
    """The arm's instantaneous speed swings by +/- speed_variation over a recording.

    Up to 0.3 the highest autocorrelation peak used to sit at two cycles, which
    merged the fast cycles (4 events found of 6); the period is now the first
    clear peak.
    """
    from mocapfda.simulate.robot_arm import FlexionProgram, simulate_robot_arm

    rec = simulate_robot_arm(
        3, 0.01, program=FlexionProgram(speed_variation=speed_variation), seed=int(10 * speed_variation)
    )
    truth = rec.max_flexion_times_s * rec.fs
    for z in rec.marker("m1")[..., 2]:
        events = find_cycle_events(z, rec.fs, kind="max")
        assert events.shape == truth.shape
        assert np.abs(events - truth).max() < 1.0


# ---------------------------------------------------------------- signals with no clear period


def test_white_noise_is_refused() -> None:
    from mocapfda.cycles import ImplausibleEventsError

    z = np.random.default_rng(0).standard_normal(1000)
    with pytest.raises(ImplausibleEventsError, match="no clear period.*3.6 samples"):
        find_cycle_events(z, FS)
    assert find_cycle_events(z, FS, check=False).size == 212  # what it used to return


@pytest.mark.parametrize("cutoff_hz", [40.0, 10.0, 3.0])
def test_low_passed_noise_is_refused(cutoff_hz: float) -> None:
    from scipy import signal as sps

    from mocapfda.cycles import ImplausibleEventsError

    z = np.random.default_rng(int(cutoff_hz)).standard_normal(3000)
    z = sps.sosfiltfilt(sps.butter(4, cutoff_hz, fs=FS, output="sos"), z)
    with pytest.raises(ImplausibleEventsError, match="no clear period"):
        find_cycle_events(z, FS)


def test_refusal_is_a_value_error_and_explicit_settings_are_checked_too() -> None:
    z = np.random.default_rng(3).standard_normal(2000)
    with pytest.raises(ValueError, match="differ in depth"):
        find_cycle_events(z, FS, min_period_s=0.5, smooth_hz=5.0)


# ---------------------------------------------------------------- lists of trials


def test_time_normalise_list_of_unequal_trials_and_mean_cycle() -> None:
    rng = np.random.default_rng(5)
    trials, events, expected = [], [], []
    for k, n in enumerate((900, 1300, 700)):
        t = np.arange(n) / FS
        period = 1.0 + 0.1 * k
        x = np.column_stack([np.cos(2 * np.pi * t / period), np.sin(2 * np.pi * t / period)])
        x += rng.normal(0, 1e-3, x.shape)
        ev = find_cycle_events(x[:, 0], FS)
        trials.append(x)
        events.append(ev)
        expected.append(time_normalise(x, ev, 51))
    cycles = time_normalise(trials, events, 51)
    assert cycles.shape == (sum(e.size - 1 for e in events), 51, 2)
    np.testing.assert_array_equal(cycles, np.concatenate(expected))
    # every cycle is one period of cos/sin from its maximum: the mean is one too
    u = np.linspace(0, 1, 51)
    np.testing.assert_allclose(
        mean_cycle(cycles), np.column_stack([np.cos(2 * np.pi * u), np.sin(2 * np.pi * u)]), atol=0.02
    )
    # mean over a list of per-trial cycle arrays pools them
    np.testing.assert_allclose(mean_cycle(expected), mean_cycle(cycles), atol=1e-15)
    # in seconds
    np.testing.assert_allclose(time_normalise(trials, [e / FS for e in events], 51, fs=FS), cycles, atol=1e-9)


def test_time_normalise_list_errors_name_the_trial() -> None:
    a, b = np.zeros((100, 2)), np.zeros((80, 2))
    with pytest.raises(ValueError, match="trial 1: events must lie within the recording"):
        time_normalise([a, b], [[0, 50, 99], [0, 90]], 11)
    with pytest.raises(ValueError, match="x has 2 trial.*events has 1"):
        time_normalise([a, b], [[0, 50]], 11)
    with pytest.raises(ValueError, match="trial 1 has shape .* trailing shape"):
        time_normalise([a, np.zeros((80, 3))], [[0, 50], [0, 40]], 11)
    with pytest.raises(ValueError, match="no trial has 2 or more events"):
        time_normalise([a, b], [[10], []], 11)
    with pytest.raises(ValueError, match="pass x as a list of trials"):
        time_normalise(a, [[0, 50], [0, 40]], 11)
    # a trial with one event contributes no cycle, the others still do
    assert time_normalise([a, b], [[0, 50, 99], [3]], 11).shape == (2, 11, 2)
    with pytest.raises(ValueError, match="differ in shape after the cycle axis"):
        mean_cycle([np.zeros((2, 11)), np.zeros((3, 12))])


def test_real_treadmill_markers_are_cyclic() -> None:
    """Uneven cycle depths alone do not refuse: the pelvis' alternate steps differ but repeat."""
    from pathlib import Path

    ezc3d = pytest.importorskip("ezc3d")
    c = ezc3d.c3d(str(Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"))
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    points = c["data"]["points"][:3].transpose(2, 1, 0) / 1000.0
    for name in ("RHEE", "LMT2", "LASIS", "RPSIS"):
        for axis in (1, 2):  # along the belt and vertical
            for kind in ("max", "min"):
                events = find_cycle_events(points[:, labels.index(name), axis], 100.0, kind=kind)
                assert events.size >= 9, (name, axis, kind)
