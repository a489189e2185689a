"""R fda's side of the benchmark, timed inside R.

The array crosses into R once per call through :mod:`crosscheck.rbridge`
(untimed); then R runs one warm-up and ``repeat`` timed runs of
``fdPar`` + ``smooth.basis`` + ``pca.fd`` with ``system.time`` (elapsed time,
after a garbage collection, R's ``gcFirst = TRUE``). Only what happens inside
``system.time`` is charged to R: not the rpy2 transfer, not building the
basis object, not converting the results back.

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

__all__ = ["r_availability", "r_machine_info", "time_in_r"]

# R source, our own words: build R's basis, then time fdPar + smooth.basis +
# pca.fd `repeats + 1` times (the first run is the warm-up and is dropped).
_TIMED_R = """
function(argvals, y, kind, nbasis, norder, lambda, nharm, repeats) {
  argvals <- as.vector(argvals)
  rng <- c(0, 1)
  basis <- if (kind == "fourier") create.fourier.basis(rng, nbasis, period = 1)
           else create.bspline.basis(rng, nbasis, norder)
  elapsed <- numeric(repeats + 1)
  for (i in seq_len(repeats + 1)) {
    elapsed[i] <- system.time({
      fit <- smooth.basis(argvals, y, fdPar(basis, lambda = lambda))
      pca <- pca.fd(fit$fd, nharm = nharm)
    }, gcFirst = TRUE)[["elapsed"]]
  }
  list(elapsed = elapsed[-1], values = pca$values[seq_len(nharm)], df = fit$df)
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


def time_in_r(case: FdaCase, curves: Curves, repeat: int) -> dict[str, Any]:
    """Time R fda on ``curves`` for ``case``; R must load (see :func:`r_availability`).

    Returns
    -------
    dict
        ``median_s`` (median of the timed runs, seconds), ``runs_s``,
        ``values`` (R's first ``nharm`` eigenvalues) and ``df``.
    """
    from crosscheck.rbridge import get_session

    timed = get_session(require_fda=True).function(_TIMED_R)
    out = timed(
        curves.argvals, curves.y, case.kind, case.nbasis, case.norder, case.lambda_, case.nharm, repeat
    )
    runs = np.atleast_1d(np.asarray(out["elapsed"], dtype=float))
    return {
        "median_s": float(np.median(runs)),
        "runs_s": runs.tolist(),
        "values": np.atleast_1d(np.asarray(out["values"], dtype=float)),
        "df": float(np.asarray(out["df"]).ravel()[0]),
    }
