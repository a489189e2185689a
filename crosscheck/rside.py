"""The R side of every case: R fda (and base R) called through :mod:`crosscheck.rbridge`.

The R code is kept short and written for this harness; each function returns
plain numpy arrays in R's layout under the same names :mod:`crosscheck.pyside`
uses, so :mod:`crosscheck.compare` can pair them key by key.

Examples
--------
>>> from crosscheck.rbridge import r_status
>>> ok, _ = r_status(require_fda=False)
>>> if ok:
...     w = r_symmetric_eigen(np.array([[2.0, 1.0], [1.0, 2.0]]))["values"]
... else:  # no R here
...     w = np.array([3.0, 1.0])
>>> np.round(w, 12).tolist()
[3.0, 1.0]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from crosscheck.cases import BasisCase, CaseInputs, FitCase
from crosscheck.rbridge import get_session

__all__ = [
    "FIT_QUANTITIES",
    "r_basis_case",
    "r_fit_case",
    "r_spline_design",
    "r_symmetric_eigen",
]

# Quantities a fit case produces, in the order the report lists them.
FIT_QUANTITIES: tuple[str, ...] = (
    "coefs",
    "df",
    "gcv",
    "values_on_grid",
    "pca_values",
    "varprop",
    "harmonics",
    "scores",
    "filtered",
    "varmx_harmonics",
    "varmx_scores",
)

# Builds the basis as R users do; the Fourier period defaults to the width.
# numpy2ri hands 1-D arrays over with a dim attribute, which fda's argument
# checks (is.vector) reject: drop it first.
_R_BASIS = """
  rangeval <- as.vector(rangeval)
  basis <- if (kind == "fourier") create.fourier.basis(rangeval, nbasis) else
           create.bspline.basis(rangeval, nbasis, norder)
"""

# smooth.basis -> pca.fd -> (varmx.pca.fd) -> filter reconstruction, with R's
# default operators (fdPar(basis) picks them). The filtered curves are the mean
# (when centred) plus the nharm kept modes, built only from pca.fd's output;
# with several variables a replication's score on a mode is the sum of its
# per-variable parts (pca.fd returns them split by variable).
_R_FIT = (
    """
function(argvals, y, kind, rangeval, nbasis, norder, smooth_lambda, pca_lambda,
         nharm, centerfns, varimax) {
"""
    + _R_BASIS
    + """
  argvals <- as.vector(argvals)
  fit <- smooth.basis(argvals, y, fdPar(basis, lambda = smooth_lambda))
  pca <- pca.fd(fit$fd, nharm = nharm, harmfdPar = fdPar(basis, lambda = pca_lambda),
                centerfns = centerfns)
  harm <- eval.fd(argvals, pca$harmonics)
  mu <- eval.fd(argvals, pca$meanfd)
  if (length(dim(y)) == 2) {
    filtered <- harm %*% t(pca$scores)
    if (centerfns) filtered <- filtered + as.vector(mu)
  } else {
    total <- apply(pca$scores, c(1, 2), sum)
    filtered <- array(0, c(length(argvals), dim(y)[2], dim(y)[3]))
    for (j in seq_len(dim(y)[3])) {
      filtered[, , j] <- harm[, , j] %*% t(total)
      if (centerfns) filtered[, , j] <- filtered[, , j] + as.vector(mu[, 1, j])
    }
  }
  out <- list(coefs = unname(fit$fd$coefs), df = fit$df, gcv = unname(fit$gcv),
              values_on_grid = unname(eval.fd(argvals, fit$fd)),
              pca_values = pca$values, varprop = pca$varprop,
              harmonics = unname(pca$harmonics$coefs), harmonics_on_grid = unname(harm),
              scores = unname(pca$scores), filtered = unname(filtered))
  if (varimax) {
    rot <- varmx.pca.fd(pca)
    out$varmx_harmonics <- unname(rot$harmonics$coefs)
    out$varmx_scores <- unname(rot$scores)
  }
  out
}
"""
)

# inprod on two basis objects is R's numerical (Romberg) integral even for
# B-splines; eval.penalty(basis, 0) takes the closed forms where R has them.
_R_BASIS_MATS = (
    """
function(kind, rangeval, nbasis, norder) {
"""
    + _R_BASIS
    + """
  list(gram_inprod = inprod(basis, basis), gram_penalty = eval.penalty(basis, 0),
       penalty_default = eval.penalty(basis, fdPar(basis)$Lfd))
}
"""
)


def _basis_args(basis_kind: str, rangeval: tuple[float, float], nbasis: int, norder: int) -> dict[str, Any]:
    return {
        "kind": basis_kind,
        "rangeval": np.asarray(rangeval, dtype=float),
        "nbasis": int(nbasis),
        "norder": int(norder),
    }


def r_fit_case(case: FitCase, inputs: CaseInputs) -> dict[str, np.ndarray]:
    """Run R fda on a fit case; every array in R's layout.

    Returns
    -------
    dict
        ``coefs`` (nbasis, ncurves[, nvar]), ``df`` scalar, ``gcv``
        (ncurves[, nvar]), ``values_on_grid`` (npoints, ncurves[, nvar]),
        ``pca_values`` (all eigenvalues), ``varprop`` (nharm,), ``harmonics``
        (nbasis, nharm[, nvar]), ``harmonics_on_grid``, ``scores`` (ncurves,
        nharm[, nvar]), ``filtered`` like ``y``, and with ``case.varimax``
        ``varmx_harmonics`` / ``varmx_scores``.
    """
    session = get_session(require_fda=True)
    out = session(
        _R_FIT,
        argvals=np.asarray(inputs.argvals, float),
        y=np.asarray(inputs.y, float),
        smooth_lambda=float(case.smooth_lambda),
        pca_lambda=float(case.pca_lambda),
        nharm=int(case.nharm),
        centerfns=bool(case.centerfns),
        varimax=bool(case.varimax),
        **_basis_args(case.basis.kind, inputs.rangeval, case.basis.nbasis, case.basis.norder),
    )
    return {key: np.asarray(value, dtype=float) for key, value in out.items()}


def r_basis_case(case: BasisCase) -> dict[str, np.ndarray]:
    """R's ``inprod(basis, basis)``, ``eval.penalty(basis, 0)`` and default-operator penalty."""
    session = get_session(require_fda=True)
    rangeval = case.basis.rangeval or (0.0, 1.0)
    out = session(
        _R_BASIS_MATS,
        **_basis_args(case.basis.kind, rangeval, case.basis.nbasis, case.basis.norder),
    )
    return {key: np.asarray(value, dtype=float) for key, value in out.items()}


def r_spline_design(knots: np.ndarray, x: np.ndarray, order: int, deriv: int = 0) -> np.ndarray:
    """Base R's ``splines::splineDesign(knots, x, ord, derivs)``: (len(x), n_basis).

    Needs only base R (the splines package ships with R), not fda.
    """
    session = get_session(require_fda=False)
    code = """function(knots, x, ord, deriv) {
      splines::splineDesign(knots, x, ord = ord, derivs = rep(deriv, length(x)), outer.ok = FALSE)
    }"""
    return np.asarray(
        session(
            code,
            knots=np.asarray(knots, float),
            x=np.asarray(x, float),
            ord=int(order),
            deriv=int(deriv),
        ),
        dtype=float,
    )


def r_symmetric_eigen(matrix: np.ndarray) -> dict[str, np.ndarray]:
    """Base R's ``eigen(m, symmetric = TRUE)``: ``values`` (descending) and ``vectors``."""
    m = np.asarray(matrix, dtype=float)
    if m.ndim != 2 or m.shape[0] != m.shape[1]:
        raise ValueError(f"matrix must be square, got shape {m.shape}")
    session = get_session(require_fda=False)
    out = session(
        "function(m) { e <- eigen(m, symmetric = TRUE); list(values = e$values, vectors = e$vectors) }",
        m,
    )
    return {
        "values": np.asarray(out["values"], float),
        "vectors": np.asarray(out["vectors"], float),
    }
