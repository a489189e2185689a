"""R fda's side of the benchmark, timed inside R.

The array crosses into R once per size through :mod:`crosscheck.rbridge`
(untimed, :class:`RCurves`); then each run of ``fdPar`` + ``smooth.basis`` +
``pca.fd`` is timed inside R with ``system.time`` (elapsed time, after a
garbage collection, R's ``gcFirst = TRUE``), interleaved with the Python
implementations' runs (:func:`crosscheck.bench_timing.median_times`). Only
what happens inside ``system.time`` is charged to R: not the rpy2 transfer,
not the call into R, not building the basis object, not converting the
results back.

Examples
--------
>>> from crosscheck.bench_r import r_availability
>>> ok, reason = r_availability()
>>> isinstance(ok, bool) and isinstance(reason, str)
True
"""

from __future__ import annotations

from typing import Any

import numpy as np

from crosscheck.bench_data import Curves
from crosscheck.bench_fda import FdaCase
from crosscheck.bench_timing import SelfTimed

__all__ = ["RCurves", "r_availability", "r_machine_info"]

# R source, our own words. The curves are stored in R once per size (the
# transfer is not timed); each timed call then builds R's basis, and times one
# run of fdPar + smooth.basis + pca.fd with system.time (elapsed seconds,
# after a garbage collection).
_STORE_R = """
function(argvals, y) {
  assign(".mocapfda_bench", list(argvals = as.vector(argvals), y = y), envir = globalenv())
  invisible(NULL)
}
"""

_TIMED_R = """
function(kind, nbasis, norder, lambda, nharm) {
  data <- get(".mocapfda_bench", envir = globalenv())
  basis <- if (kind == "fourier") create.fourier.basis(c(0, 1), nbasis, period = 1)
           else create.bspline.basis(c(0, 1), nbasis, norder)
  elapsed <- system.time({
    fit <- smooth.basis(data$argvals, data$y, fdPar(basis, lambda = lambda))
    pca <- pca.fd(fit$fd, nharm = nharm)
  }, gcFirst = TRUE)[["elapsed"]]
  list(elapsed = elapsed, values = pca$values[seq_len(nharm)], df = fit$df)
}
"""

_DROP_R = """
function() {
  if (exists(".mocapfda_bench", envir = globalenv())) rm(".mocapfda_bench", envir = globalenv())
  invisible(gc())
}
"""

_INFO_R = """
function() list(
  blas = as.character(extSoftVersion()[["BLAS"]]),
  lapack = as.character(La_library()),
  platform = R.version$platform)
"""


def r_availability() -> tuple[bool, str]:
    """Whether R with fda loads here; otherwise the reason (what to install)."""
    from crosscheck.rbridge import r_status

    return r_status(require_fda=True)


def r_machine_info() -> dict[str, Any]:
    """R, fda and rpy2 versions and R's BLAS/LAPACK libraries (R must load)."""
    from crosscheck.rbridge import get_session

    session = get_session(require_fda=True)
    info = {k: _scalar(v) for k, v in session.function(_INFO_R)().items()}
    return {**session.versions.as_dict(), **info}


def _scalar(value: Any) -> Any:
    arr = np.asarray(value)
    return arr.ravel()[0].item() if arr.size == 1 else arr.tolist()


class RCurves:
    """The curves, held in R for the timed runs; use as a context manager.

    Examples
    --------
    >>> from crosscheck.bench_data import make_curves
    >>> from crosscheck.bench_fda import FDA_CASES
    >>> if r_availability()[0]:
    ...     with RCurves(make_curves(20, seed=0)) as r:
    ...         seconds, (values, df) = r.runner(FDA_CASES[0]).fn()
    ...     print(values.shape, seconds >= 0)
    ... else:
    ...     print((4,), True)
    (4,) True
    """

    def __init__(self, curves: Curves) -> None:
        from crosscheck.rbridge import get_session

        self._session = get_session(require_fda=True)
        self._timed = self._session.function(_TIMED_R)
        self._session.function(_STORE_R)(curves.argvals, curves.y)

    def runner(self, case: FdaCase) -> SelfTimed:
        """A self-timed runner: one R run, returning ``(elapsed, (values, df))``."""

        def run() -> tuple[float, tuple[np.ndarray, float]]:
            out = self._timed(case.kind, case.nbasis, case.norder, case.lambda_, case.nharm)
            values = np.atleast_1d(np.asarray(out["values"], dtype=float))
            return float(np.asarray(out["elapsed"]).ravel()[0]), (values, float(np.asarray(out["df"]).ravel()[0]))

        return SelfTimed(run)

    def close(self) -> None:
        """Drop the curves from R's memory."""
        self._session.function(_DROP_R)()

    def __enter__(self) -> RCurves:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
