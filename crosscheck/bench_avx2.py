"""The AVX2 path on a machine that has AVX-512: mocapfda timed in a worker whose OpenBLAS runs its Haswell kernels.

mocapfda's one engine is numpy over BLAS, and OpenBLAS picks its kernels by CPU feature when it loads:
SkylakeX (AVX-512) kernels on an AVX-512 machine, Haswell (AVX2) ones on the CPUs most users have. A
machine with AVX-512 can run the AVX2 kernels too, if ``OPENBLAS_CORETYPE=Haswell`` is set before OpenBLAS
loads, so this module starts one worker process with it, which builds the same seeded curves and times
``smooth_basis`` + ``pca_fd`` whenever the bench's round asks (a :class:`~crosscheck.bench_timing.SelfTimed`
runner, so the worker's times pair with the in-process ones round by round). The worker reports the BLAS
core it loaded, so the record says which kernels ran.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from typing import Any

from crosscheck.bench_timing import SelfTimed

__all__ = ["AVX2Worker", "has_avx512"]

_WORKER = r"""
import json, sys, time
from crosscheck.bench_data import make_curves
from crosscheck.bench_fda import FDA_CASES, mocapfda_callable
from threadpoolctl import threadpool_info
n, seed = int(sys.argv[1]), int(sys.argv[2])
curves = make_curves(n, seed=seed)
runs = {c.name: mocapfda_callable(c, curves) for c in FDA_CASES}
blas = [i.get("architecture") for i in threadpool_info() if i.get("internal_api") == "openblas"]
print(json.dumps({"ready": True, "blas": blas}), flush=True)
for line in sys.stdin:
    name = line.strip()
    start = time.perf_counter()
    values = runs[name]()
    print(json.dumps({"s": time.perf_counter() - start, "values": [float(v) for v in values]}), flush=True)
"""


def has_avx512() -> bool:
    """Whether this CPU has AVX-512F, as numpy detects it at run time."""
    from crosscheck.bench_report import cpu_vector_features

    return "AVX512F" in cpu_vector_features()


class AVX2Worker:
    """One worker process with ``OPENBLAS_CORETYPE=Haswell`` holding the bench's curves of one size.

    Parameters
    ----------
    n_curves, seed : int
        The curves :func:`crosscheck.bench_data.make_curves` builds, the same as the bench's.
    """

    def __init__(self, n_curves: int, seed: int) -> None:
        env = {**os.environ, "OPENBLAS_CORETYPE": "Haswell"}
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH", "")) if p)
        self._proc = subprocess.Popen(
            [sys.executable, "-c", _WORKER, str(int(n_curves)), str(int(seed))],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
        )
        hello = self._read()
        self.blas: list[str | None] = hello.get("blas", [])

    def _read(self) -> dict[str, Any]:
        assert self._proc.stdout is not None
        line = self._proc.stdout.readline()
        if not line:
            code = self._proc.wait()
            raise RuntimeError(f"the AVX2 bench worker exited (code {code}) before answering")
        return dict(json.loads(line))

    def runner(self, case_name: str) -> SelfTimed:
        """A runner that times ``case_name`` once in the worker."""

        def run() -> tuple[float, Any]:
            assert self._proc.stdin is not None
            self._proc.stdin.write(case_name + "\n")
            self._proc.stdin.flush()
            answer = self._read()
            return float(answer["s"]), answer["values"]

        return SelfTimed(run)

    def close(self) -> None:
        """End the worker."""
        if self._proc.stdin is not None:
            self._proc.stdin.close()
        try:
            self._proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self._proc.kill()
