"""Wall-clock timing for the benchmark: median of K runs after a warm-up.

The machine is shared and noisy, so one number per implementation is the
median of ``repeat`` runs, after one untimed warm-up run (imports, lazily built
caches, first-touch page faults and BLAS thread start-up are not what a user
pays per call). Ratios between implementations measured in the same process
are what the benchmark reports.

Examples
--------
>>> from crosscheck.bench_timing import median_time
>>> ticks = iter([0.0, 1.0, 1.0, 3.0, 3.0, 4.0])   # a fake clock: runs take 1, 2, 1 s
>>> timing = median_time(lambda: None, repeat=3, warmup=0, clock=lambda: next(ticks))
>>> timing.median_s, timing.runs_s
(1.0, [1.0, 2.0, 1.0])
"""

from __future__ import annotations

import gc
import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["SelfTimed", "Timing", "median_time", "median_times", "paired_ratio", "round_orders"]


@dataclass(frozen=True)
class Timing:
    """Result of :func:`median_time`.

    Attributes
    ----------
    median_s : float
        Median of the timed runs, seconds.
    runs_s : list of float
        Every timed run, seconds, in order.
    result : object
        What the last timed run returned (for correctness checks).
    """

    median_s: float
    runs_s: list[float]
    result: Any


def median_time(
    fn: Callable[[], Any],
    repeat: int,
    *,
    warmup: int = 1,
    clock: Callable[[], float] = time.perf_counter,
) -> Timing:
    """Run ``fn`` ``warmup`` times untimed, then ``repeat`` times timed.

    A garbage collection runs before each timed call, outside the timed
    region, so that one run's garbage is not charged to the next.

    Parameters
    ----------
    fn : callable
        Zero-argument callable doing exactly what is timed.
    repeat : int
        Number of timed runs, at least 1.
    warmup : int
        Untimed runs first, at least 0.
    clock : callable
        Seconds as a float; ``time.perf_counter`` by default.

    Returns
    -------
    Timing
    """
    return median_times({"fn": fn}, repeat, warmup=warmup, clock=clock)["fn"]


@dataclass(frozen=True)
class SelfTimed:
    """A runner that times itself: ``fn()`` returns ``(seconds, result)``.

    For work timed elsewhere, e.g. inside R with ``system.time``, so that
    the cost of calling into R is not charged.
    """

    fn: Callable[[], tuple[float, Any]]


def median_times(
    runners: Mapping[str, Callable[[], Any] | SelfTimed],
    repeat: int,
    *,
    warmup: int = 1,
    clock: Callable[[], float] = time.perf_counter,
    settle_s: float = 0.0,
    sleep: Callable[[float], None] = time.sleep,
) -> dict[str, Timing]:
    """Time several implementations of one job, interleaved round by round.

    Each round runs every implementation once, so that all of them see the
    same background load on a shared machine; the median over ``repeat``
    rounds is then taken per implementation. The orders of the rounds are
    the rows of a Williams design (:func:`round_orders`): over ``k`` rounds
    (``2k`` for an odd number ``k`` of implementations) each one follows
    each of the others equally often, so no ratio always carries the same
    neighbour's after-effects (a heavy peer's freed memory, its caches).
    Rotating one fixed order would not do that: it keeps every
    implementation behind the same neighbour in every round. Warm-up rounds
    come first, untimed. A :class:`SelfTimed` runner reports its own seconds.

    ``settle_s`` seconds of sleep come before every timed run (after its
    garbage collection, outside the timed region), the same for every
    implementation: OpenBLAS's worker threads spin-wait for a while after
    a multi-threaded call, so without a pause whatever runs right after a
    BLAS-threaded implementation shares the cores with threads that are
    still spinning.

    Examples
    --------
    >>> ticks = iter([0.0, 2.0, 2.0, 3.0])  # "a" reads the clock; round 2 runs "b" first
    >>> out = median_times({"a": lambda: "x", "b": SelfTimed(lambda: (0.5, "y"))}, 2, warmup=0,
    ...                    clock=lambda: next(ticks))
    >>> out["a"].runs_s, out["b"].runs_s, out["b"].result
    ([2.0, 1.0], [0.5, 0.5], 'y')
    """
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise ValueError(f"repeat must be an int >= 1, got {repeat!r}")
    if isinstance(warmup, bool) or not isinstance(warmup, int) or warmup < 0:
        raise ValueError(f"warmup must be an int >= 0, got {warmup!r}")
    if not runners:
        raise ValueError("runners must name at least one implementation to time")
    if not settle_s >= 0:
        raise ValueError(f"settle_s must be >= 0 seconds, got {settle_s!r}")
    runs: dict[str, list[float]] = {name: [] for name in runners}
    results: dict[str, Any] = dict.fromkeys(runners)
    names = list(runners)
    orders = round_orders(len(names))
    for round_no in range(warmup + repeat):
        for name in (names[i] for i in orders[round_no % len(orders)]):
            runner = runners[name]
            results[name] = None  # free the previous output before the next run allocates its own
            if round_no < warmup:
                results[name] = runner.fn()[1] if isinstance(runner, SelfTimed) else runner()
                continue
            gc.collect()
            if settle_s > 0:
                sleep(settle_s)
            if isinstance(runner, SelfTimed):
                seconds, results[name] = runner.fn()
            else:
                start = clock()
                results[name] = runner()
                seconds = clock() - start
            runs[name].append(float(seconds))
    return {
        name: Timing(median_s=float(statistics.median(r)), runs_s=r, result=results[name]) for name, r in runs.items()
    }


def round_orders(k: int) -> list[list[int]]:
    """A Williams design for ``k`` implementations: the orders of successive rounds.

    Row ``i`` is the first row ``0, 1, k-1, 2, k-2, ...`` plus ``i`` (mod
    ``k``); for odd ``k`` the reversed rows follow. Within the rows each
    implementation comes right after each other one equally often (once for
    even ``k``, twice over the ``2k`` rows for odd ``k``), the balance of
    first-order carry-over effects that crossover trials use.

    Examples
    --------
    >>> round_orders(4)
    [[0, 1, 3, 2], [1, 2, 0, 3], [2, 3, 1, 0], [3, 0, 2, 1]]
    >>> round_orders(1), round_orders(2)
    ([[0]], [[0, 1], [1, 0]])
    """
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise ValueError(f"k must be an int >= 1, got {k!r}")
    first = [0]
    for j in range(1, k):
        first.append((j + 1) // 2 if j % 2 else k - j // 2)
    rows = [[(v + i) % k for v in first] for i in range(k)]
    return rows if k % 2 == 0 or k == 1 else rows + [row[::-1] for row in rows]


def paired_ratio(numerator: list[float], denominator: list[float]) -> dict[str, Any] | None:
    """Round-by-round ratios ``numerator[i] / denominator[i]``: median, min, max and every round.

    Both lists come from :func:`median_times` on the same runners, so entry
    ``i`` of each was timed in the same round, under the same load: the
    ratio per round cancels most of what a busy shared machine adds to both,
    where a ratio of two medians mixes rounds. ``None`` if either is missing.

    Examples
    --------
    >>> paired_ratio([2.0, 9.0, 3.0], [1.0, 3.0, 2.0])
    {'median': 2.0, 'min': 1.5, 'max': 3.0, 'rounds': [2.0, 3.0, 1.5]}
    """
    if not numerator or not denominator:
        return None
    if len(numerator) != len(denominator):
        raise ValueError(f"paired ratios need the same rounds; got {len(numerator)} and {len(denominator)} runs")
    rounds = [float(a / b) if b > 0 else float("inf") for a, b in zip(numerator, denominator)]
    return {"median": float(statistics.median(rounds)), "min": min(rounds), "max": max(rounds), "rounds": rounds}
