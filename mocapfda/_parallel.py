"""Blocks of a long axis on a small thread pool, shared by the hot paths.

numpy releases the GIL inside its loops and BLAS calls, so consecutive blocks
of frames (kinematics) or of curves (basis fits) can run on several cores at
once; each block's temporaries stay in cache. ``MOCAPFDA_NUM_THREADS`` sets
the pool size (default: the usable CPUs, at most 4; 1 keeps everything on the
calling thread).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any

__all__ = ["blas_single_threaded", "for_each_block", "n_threads", "threaded"]

_POOL: tuple[tuple[int, int], ThreadPoolExecutor] | None = None  # ((pid, threads), pool)
# threadpoolctl's controllers of the BLAS libraries, found on first use (after numpy's BLAS is loaded)
_BLAS: list[Any] | None = None


def n_threads() -> int:
    """Worker threads for block kernels: ``MOCAPFDA_NUM_THREADS`` or the usable CPUs (at most 4)."""
    env = os.environ.get("MOCAPFDA_NUM_THREADS")
    if env:
        try:
            return max(1, int(env))
        except ValueError:
            raise ValueError(f"MOCAPFDA_NUM_THREADS must be a positive integer, got {env!r}") from None
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cpus = os.cpu_count() or 1
    return min(cpus, 4)


def threaded(n: int, chunk: int) -> bool:
    """Whether :func:`for_each_block` spreads ``n`` items in blocks of ``chunk`` over several threads."""
    return len(range(0, n, chunk)) >= 4 and n_threads() > 1


def for_each_block(n: int, work: Callable[[int, int], None], chunk: int) -> None:
    """Call ``work(lo, hi)`` for consecutive blocks of ``chunk`` items covering ``range(n)``.

    Four blocks or more are spread over the thread pool; each ``work`` must
    write only its own slice of the outputs, and set its own
    ``np.errstate`` (error state is per thread). Exceptions propagate to the
    caller.
    """
    global _POOL
    starts = range(0, n, chunk)
    threads = n_threads() if threaded(n, chunk) else 1
    if threads == 1:
        for lo in starts:
            work(lo, min(lo + chunk, n))
        return
    key = (os.getpid(), threads)
    if _POOL is None or _POOL[0] != key:
        # A new pool when the thread setting changes, and in a forked child
        # (multiprocessing workers): the parent's pool threads do not exist
        # there, and submitting to that pool would hang.
        if _POOL is not None and _POOL[0][0] == key[0]:
            _POOL[1].shutdown(wait=False)  # same process, other size: release its idle threads
        _POOL = (key, ThreadPoolExecutor(max_workers=threads, thread_name_prefix="mocapfda"))
    for _ in _POOL[1].map(lambda lo: work(lo, min(lo + chunk, n)), starts):
        pass


@contextlib.contextmanager
def blas_single_threaded(active: bool = True) -> Iterator[None]:
    """Limit BLAS to one thread inside the block while our own threads share the cores.

    Without it each of our threads would start BLAS's threads too and the
    cores would be oversubscribed (measured on 2 cores: the threaded basis
    fit of 100 000 curves took 43 ms with BLAS threads, 22 ms without).
    The BLAS libraries are looked up once (threadpoolctl); entering and
    leaving then costs two calls into each of them (about 3 us), where
    ``threadpool_limits`` re-reads every library's state (about 0.2 ms, paid
    several times per smoothing and f-PCA call).
    """
    if not active:
        yield
        return
    libs = _blas_libraries()
    saved = [lib.get_num_threads() for lib in libs]
    for lib, n in zip(libs, saved):
        if n != 1:
            lib.set_num_threads(1)
    try:
        yield
    finally:
        for lib, n in zip(libs, saved):
            if n != 1:
                lib.set_num_threads(n)


def _blas_libraries() -> list[Any]:
    """threadpoolctl's controllers of the loaded BLAS libraries, found on first use."""
    global _BLAS
    if _BLAS is None:
        from threadpoolctl import ThreadpoolController

        _BLAS = list(ThreadpoolController().select(user_api="blas").lib_controllers)
    return list(_BLAS)
