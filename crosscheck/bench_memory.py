"""Peak memory of one mocapfda run, measured in a fresh Python process.

A fresh process makes the numbers independent of what the benchmark did
before (imports, other libraries' caches, fragmentation). In it:

1. the input is generated and the mocapfda callable built (not measured);
2. one warm-up run (imports, lazily built caches, BLAS buffers);
3. the peak resident set size is reset (Linux: ``/proc/self/clear_refs``),
   one run, and ``VmHWM - VmRSS before`` is the *RSS peak delta*: every byte
   the run touched, BLAS workspaces included;
4. one run under :mod:`tracemalloc`, whose peak counts Python and numpy
   allocations (numpy reports its array buffers to tracemalloc) but not
   BLAS-internal buffers.

Both are reported, with the input's size; ``mocapfda_peak_bytes`` in
``bench.json`` is the larger of the two (freed pages are handed back to the
OS with glibc's ``malloc_trim`` before the RSS measurement, so that the run
cannot hide in pages the warm-up left resident).

Run by :func:`measure_in_subprocess`; the command line is internal::

    python -m crosscheck.bench_memory --case fourier21 --n 1000 --seed 0
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import subprocess
import sys
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["KINEMATICS_CASE", "measure_in_subprocess"]

#: Case name of the kinematics job (the others are the names in ``FDA_CASES``).
KINEMATICS_CASE = "kinematics"

_REPO_ROOT = Path(__file__).resolve().parent.parent


def _status_bytes(field: str) -> int | None:
    """A ``VmXXX:`` line of /proc/self/status in bytes, or None off Linux."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024  # reported in kB
    except OSError:
        return None
    return None


def _reset_peak_rss() -> bool:
    """Reset VmHWM to the current RSS (Linux >= 4.0); False where impossible."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        return False
    return True


def _release_free_memory() -> None:
    """Hand freed heap pages back to the OS (glibc ``malloc_trim``), if possible.

    Without it, pages the warm-up freed stay resident and are reused by the
    measured run, which then looks (wrongly) almost free.
    """
    try:
        import ctypes

        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass


def _build(case: str, n: int, seed: int) -> tuple[Callable[[], Any], int]:
    """The mocapfda callable for ``case`` on size ``n`` and its input's bytes."""
    if case == KINEMATICS_CASE:
        from crosscheck.bench_data import make_markers
        from crosscheck.bench_kinematics import mocapfda_callable as kinematics_callable

        markers = make_markers(n, seed=seed)
        return kinematics_callable(markers), markers.nbytes
    from crosscheck.bench_data import make_curves
    from crosscheck.bench_fda import FDA_CASES, mocapfda_callable

    by_name = {c.name: c for c in FDA_CASES}
    if case not in by_name:
        raise ValueError(f"unknown case {case!r}; expected one of {sorted(by_name) + [KINEMATICS_CASE]}")
    curves = make_curves(n, seed=seed)
    return mocapfda_callable(by_name[case], curves), curves.y.nbytes


def _measure(case: str, n: int, seed: int) -> dict[str, Any]:
    fn, input_bytes = _build(case, n, seed)
    fn()  # warm-up
    gc.collect()
    _release_free_memory()
    rss_delta: int | None = None
    if _reset_peak_rss():
        before = _status_bytes("VmRSS")
        result = fn()
        peak = _status_bytes("VmHWM")
        del result
        if before is not None and peak is not None:
            rss_delta = peak - before
    gc.collect()
    tracemalloc.start()
    result = fn()
    _, traced_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    del result
    return {
        "input_bytes": int(input_bytes),
        "rss_peak_delta_bytes": rss_delta,
        "tracemalloc_peak_bytes": int(traced_peak),
        # each method can miss something (RSS: reused resident pages;
        # tracemalloc: BLAS-internal buffers), so the larger one is reported
        "peak_bytes": int(max(rss_delta or 0, traced_peak)),
        "peak_method": "rss" if (rss_delta or 0) >= traced_peak else "tracemalloc",
    }


def _child_env() -> dict[str, str]:
    """This process's environment, made safe for starting Python again.

    Loading R through rpy2 prepends R's library directories to
    ``LD_LIBRARY_PATH`` (on Debian they include ``/usr/lib/x86_64-linux-gnu``,
    which holds the *system* ``libpython3.11``); LD_LIBRARY_PATH beats the
    interpreter's RUNPATH, so a child started from a process that loaded R
    would run against the wrong libpython and find no site-packages. Putting
    this interpreter's own ``lib`` directory first undoes that.
    """
    env = dict(os.environ)
    own_lib = os.path.join(sys.base_prefix, "lib")
    if env.get("LD_LIBRARY_PATH") and os.path.isdir(own_lib):
        env["LD_LIBRARY_PATH"] = own_lib + os.pathsep + env["LD_LIBRARY_PATH"]
    return env


def measure_in_subprocess(case: str, n: int, seed: int, timeout_s: float = 600.0) -> dict[str, Any]:
    """Peak memory of the mocapfda run of ``case`` at size ``n``, in a new process.

    Parameters
    ----------
    case : str
        An ``FDA_CASES`` name or ``"kinematics"``.
    n : int
        Number of curves (or frames, for kinematics).
    seed : int
        Data seed (the same data the timings use).
    timeout_s : float
        The child is killed after this long.

    Returns
    -------
    dict
        ``input_bytes``, ``rss_peak_delta_bytes`` (None where the peak cannot
        be reset), ``tracemalloc_peak_bytes``, ``peak_bytes``, ``peak_method``.

    Raises
    ------
    RuntimeError
        The child failed; the message carries its stderr.
    """
    cmd = [sys.executable, "-m", "crosscheck.bench_memory", "--case", case, "--n", str(n), "--seed", str(seed)]
    done = subprocess.run(
        cmd, cwd=_REPO_ROOT, capture_output=True, text=True, timeout=timeout_s, check=False, env=_child_env()
    )
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1:] or ["no error output"]
        raise RuntimeError(f"memory measurement of {case} (n={n}) failed in the child process: {last[0]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="internal: peak memory of one mocapfda benchmark run")
    parser.add_argument("--case", required=True)
    parser.add_argument("--n", type=int, required=True)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    print(json.dumps(_measure(args.case, args.n, args.seed)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
