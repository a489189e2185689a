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
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["Timing", "median_time"]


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
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise ValueError(f"repeat must be an int >= 1, got {repeat!r}")
    if isinstance(warmup, bool) or not isinstance(warmup, int) or warmup < 0:
        raise ValueError(f"warmup must be an int >= 0, got {warmup!r}")
    result: Any = None
    for _ in range(warmup):
        result = fn()
    runs: list[float] = []
    for _ in range(repeat):
        result = None  # drop the previous output before the next run allocates its own
        gc.collect()
        start = clock()
        result = fn()
        runs.append(clock() - start)
    return Timing(median_s=float(statistics.median(runs)), runs_s=runs, result=result)
