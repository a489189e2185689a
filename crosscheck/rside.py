"""The R side of every case and of your analysis: R fda (and base R) called through :mod:`crosscheck.rbridge`.

The R code is kept short and written for this harness; each function returns
plain numpy arrays in R's layout under the same names :mod:`crosscheck.pyside`
uses, so :mod:`crosscheck.agreement` can pair them key by key. One R code
generator (:func:`r_analysis_code`) writes the steps of an analysis
(``smooth.basis`` -> ``pca.fd`` -> the filter's reconstruction): a fixed fit
case runs it here, :func:`crosscheck.compare` runs it on your curves
(:func:`run_r`) and :func:`crosscheck.export.export_r` puts the very same
text in a stand-alone script.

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

from typing import TYPE_CHECKING, Any

import numpy as np
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import FourierBasis

from crosscheck.cases import BasisCase, CaseInputs, FitCase
from crosscheck.rbridge import get_session, noting_r_warnings

if TYPE_CHECKING:
    from crosscheck.analysis import Analysis

__all__ = [
    "FIT_QUANTITIES",
    "r_analysis_code",
    "r_basis_case",
    "r_fit_case",
    "run_r",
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

# varimax cases: pca.fd's harmonics rotated by varmx.pca.fd, after r_analysis_code's steps
_R_VARMX = """
rot <- varmx.pca.fd(pca)
out$varmx_harmonics <- unname(rot$harmonics$coefs)
out$varmx_scores <- unname(rot$scores)"""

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

    The case's R code is :func:`r_analysis_code` of its analysis (the code
    ``crosscheck compare`` runs on your curves), plus ``varmx.pca.fd`` for a
    varimax case.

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
    out = _run_analysis(case.analysis(inputs), _R_VARMX if case.varimax else "")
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


# ------------------------------------------ the analysis in R (fit cases and your curves)


def _num(x: float) -> str:
    # repr is the shortest text that reads back as the same double, in R too
    return repr(float(x))


def _vec(values: Any) -> str:
    return "c(" + ", ".join(_num(v) for v in np.ravel(values)) + ")"


def _r_basis(basis: Any) -> str:
    lo, hi = basis.domain_range[0]
    rng = f"c({_num(lo)}, {_num(hi)})"
    if isinstance(basis, FourierBasis):
        return f"create.fourier.basis({rng}, {basis.n_basis}, period = {_num(basis.period)})"
    knots = np.asarray(basis.knots, dtype=np.float64)
    equal = np.linspace(lo, hi, knots.size)
    if knots.size == equal.size and np.allclose(knots, equal, rtol=0, atol=1e-13 * (hi - lo)):
        return f"create.bspline.basis({rng}, {basis.n_basis}, {basis.order})"
    return f"create.bspline.basis({rng}, {basis.n_basis}, {basis.order}, breaks = {_vec(knots)})"


def _r_fdpar(basis_name: str, lfd: LinearDifferentialOperator | None, lam: float) -> str:
    from mocapfda.rfda._lfd import lfd_weights

    if lfd is None:
        return f"fdPar({basis_name}, lambda = {_num(lam)})"
    weights = lfd_weights(lfd)
    m = weights.size - 1
    if not np.any(weights[:-1]):
        return f"fdPar({basis_name}, int2Lfd({m}), {_num(lam)})"
    return f"fdPar({basis_name}, vec2Lfd({_vec(weights[:-1])}, {basis_name}$rangeval), {_num(lam)})"


def r_analysis_code(spec: Analysis) -> str:
    """R statements that, given ``argvals`` and ``y``, leave the results in ``out``.

    The same text runs live through rpy2 and in the exported script, so the
    two cannot drift apart. ``out`` holds R's numbers under the quantity
    names of :data:`QUANTITIES` (``filtered`` once, for both reconstructions)
    plus ``harmonics_on_grid``.
    """
    lines = [f"basis <- {_r_basis(spec.basis)}"]
    lines.append(f"fdParobj <- {_r_fdpar('basis', spec.lfd, spec.lambda_)}")
    if spec.harm_basis is None and spec.harm_lfd is None and spec.harm_lambda == 0:
        lines.append("harmfdPar <- fdPar(basis)  # pca.fd's default, fdPar(fdobj): lambda 0")
    else:
        name = "basis"
        if spec.harm_basis is not None:
            lines.append(f"harmbasis <- {_r_basis(spec.harm_basis)}")
            name = "harmbasis"
        lines.append(f"harmfdPar <- {_r_fdpar(name, spec.harm_lfd, spec.harm_lambda)}")
    centred = "TRUE" if spec.centerfns else "FALSE"
    lines += [
        "fit <- smooth.basis(argvals, y, fdParobj)",
        (f"pca <- pca.fd(fit$fd, nharm = {spec.nharm}, harmfdPar = harmfdPar, centerfns = {centred})"),
        "harm <- eval.fd(argvals, pca$harmonics)",
        "mu <- eval.fd(argvals, pca$meanfd)",
        "# the filter's reconstruction from pca.fd alone: mean (when centred) + scores x harmonics;",
        "# with several variables a curve's score on a mode is the sum of its per-variable parts",
    ]
    if spec.nvar == 1:
        lines.append("filtered <- harm %*% t(pca$scores)")
        if spec.centerfns:
            lines.append("filtered <- filtered + as.vector(mu)")
    else:
        lines += [
            "total <- apply(pca$scores, c(1, 2), sum)",
            "filtered <- array(0, dim(y))",
            "for (j in seq_len(dim(y)[3])) {",
            "  filtered[, , j] <- harm[, , j] %*% t(total)" + (" + as.vector(mu[, 1, j])" if spec.centerfns else ""),
            "}",
        ]
    lines += [
        "out <- list(coefs = unname(fit$fd$coefs), df = fit$df, gcv = unname(fit$gcv),",
        "            values_on_grid = unname(eval.fd(argvals, fit$fd)),",
        "            pca_values = pca$values, varprop = pca$varprop,",
        "            harmonics = unname(pca$harmonics$coefs), harmonics_on_grid = unname(harm),",
        "            scores = unname(pca$scores), filtered = unname(filtered))",
    ]
    return "\n".join(lines)


def _run_analysis(spec: Analysis, more: str = "") -> dict[str, Any]:
    """R's ``out`` of :func:`r_analysis_code` (then ``more``) on the analysis' ``argvals`` and ``y``."""
    code = "function(argvals, y) {\n  argvals <- as.vector(argvals)\n" + r_analysis_code(spec) + more + "\n  out\n}"
    return dict(get_session(require_fda=True)(code, argvals=spec.argvals, y=spec.y))


def run_r(spec: Analysis) -> tuple[dict[str, np.ndarray | None], list[str]]:
    """R fda on the analysis (live, through the bridge); R's numbers and warnings.

    Raises
    ------
    crosscheck.rbridge.RUnavailable
        rpy2, R or fda missing; the message says what to install.
    """
    out, messages = noting_r_warnings(_run_analysis, spec, reissue=False)
    return (
        {k: None if v is None else np.asarray(v, dtype=float) for k, v in out.items()},
        messages,
    )
