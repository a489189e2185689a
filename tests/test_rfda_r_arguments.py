"""R's argument names that used to raise TypeError (issue 25): ``inprod(rng=, wtfd=)``,
``eval_penalty(rng=)``, ``fdpar(penmat=)``, ``smooth_basis(covariates=)`` and ``eval_basis``.

Each is checked live against R fda (rpy2) at more than one setting, against an
independent computation (scipy's adaptive quadrature on scikit-fda's own basis
evaluation, or a constructed fit with a known answer), and on bad input.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
import scipy.sparse
from skfda.representation.basis import BSplineBasis, FDataBasis, FourierBasis, MonomialBasis

from crosscheck.agreement import max_rel_diff
from crosscheck.rbridge import r_status
from mocapfda._seeds import as_generator
from mocapfda.rfda import (
    create_bspline_basis,
    create_fourier_basis,
    eval_basis,
    eval_penalty,
    fdpar,
    harmonic_acceleration,
    inprod,
    smooth_basis,
)

FDA_OK, FDA_WHY = r_status(require_fda=True)

# r mode reproduces R's own numbers (same scheme, same rounding); the exact mode is checked against
# scipy's adaptive quadrature, and against R within R's Romberg error (its stopping test is 1e-4
# relative to the largest entry; _rmode's table measures up to 1.6e-3 for a cubic B-spline D2 penalty).
R_TOL = 1e-12
QUAD_TOL = 1e-10
ROMBERG_TOL = 5e-3


def _r():
    from crosscheck.rbridge import get_session

    return get_session()


def _skfda_values(basis, x, deriv):
    """scikit-fda's own evaluation of the basis functions' derivative (independent of rfda), points x functions."""
    funcs = FDataBasis(basis, np.eye(basis.n_basis))
    if deriv:
        funcs = funcs.derivative(order=deriv)
    return np.asarray(funcs(np.atleast_1d(x)))[:, :, 0].T


def _quad_matrix(integrand, lo, hi, points=()):
    """Adaptive quadrature of a matrix-valued integrand over [lo, hi], split at ``points``."""
    inner = [p for p in points if lo < p < hi]
    edges = [lo, *sorted(inner), hi]
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        value, _ = scipy.integrate.quad_vec(integrand, a, b, epsabs=1e-14, epsrel=1e-13)
        total = total + value
    return np.asarray(total)


# --------------------------------------------------------------------------- inprod(rng=, wtfd=)

_R_INPROD = """
function(kind, nbasis, lo, hi, rng, wcoef, wkind, d1, d2) {
  rng <- as.numeric(rng)
  b <- if (kind == "bspline") create.bspline.basis(c(lo, hi), nbasis, 4) else create.fourier.basis(c(lo, hi), nbasis)
  wb <- if (wkind == "monom") create.monomial.basis(c(lo, hi), 3) else create.bspline.basis(c(lo, hi), 5, 3)
  w <- fd(as.numeric(wcoef), wb)
  list(plain = inprod(b, b, d1, d2, rng = rng),
       weighted = inprod(b, b, d1, d2, wtfd = w),
       both = inprod(b, b, d1, d2, rng = rng, wtfd = w))
}
"""

_INPROD_SETTINGS = [
    # basis kind, nbasis, interval, rng, weight kind, weight coefficients, derivatives
    ("bspline", 8, (0.0, 1.0), (0.15, 0.8), "monom", [1.0, 2.0, 3.0], 0, 0),
    ("bspline", 9, (0.0, 2.0), (0.3, 1.7), "bspline", [1.0, 0.5, 2.0, 1.5, 0.7], 1, 2),
    ("fourier", 7, (0.0, 2.0), (0.3, 1.7), "monom", [2.0, -0.5, 0.25], 0, 1),
]


def _python_bases(kind, nbasis, lo, hi, wkind, wcoef):
    b = create_bspline_basis((lo, hi), nbasis, 4) if kind == "bspline" else create_fourier_basis((lo, hi), nbasis)
    wb = MonomialBasis(domain_range=(lo, hi), n_basis=3) if wkind == "monom" else BSplineBasis((lo, hi), 5, 3)
    return b, FDataBasis(wb, [wcoef])


@pytest.mark.parametrize("setting", _INPROD_SETTINGS, ids=lambda s: f"{s[0]}{s[1]}-{s[4]}-D{s[6]}D{s[7]}")
def test_inprod_rng_and_wtfd_exact_equal_independent_quadrature(setting) -> None:
    kind, nbasis, (lo, hi), rng, wkind, wcoef, d1, d2 = setting
    b, w = _python_bases(kind, nbasis, lo, hi, wkind, wcoef)
    knots = list(np.unique(b.knots)) if kind == "bspline" else []
    wknots = list(np.unique(w.basis.knots)) if wkind == "bspline" else []

    def weight(x):
        return float((_skfda_values(w.basis, x, 0) @ np.asarray(wcoef))[0])

    def plain(x):
        return _skfda_values(b, x, d1)[0][:, None] * _skfda_values(b, x, d2)[0][None, :]

    ours = inprod(b, b, d1, d2, rng=rng)
    assert max_rel_diff(ours, _quad_matrix(plain, *rng, knots)) < QUAD_TOL
    ours_w = inprod(b, b, d1, d2, wtfd=w)
    ref_w = _quad_matrix(lambda x: plain(x) * weight(x), lo, hi, knots + wknots)
    assert max_rel_diff(ours_w, ref_w) < QUAD_TOL
    both = inprod(b, b, d1, d2, rng=rng, wtfd=w)
    assert max_rel_diff(both, _quad_matrix(lambda x: plain(x) * weight(x), *rng, knots + wknots)) < QUAD_TOL
    # the weight and the range really change the integral
    assert max_rel_diff(both, inprod(b, b, d1, d2)) > 1e-2


@pytest.mark.parametrize("setting", _INPROD_SETTINGS, ids=lambda s: f"{s[0]}{s[1]}-{s[4]}-D{s[6]}D{s[7]}")
@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_inprod_rng_and_wtfd(setting) -> None:
    kind, nbasis, (lo, hi), rng, wkind, wcoef, d1, d2 = setting
    b, w = _python_bases(kind, nbasis, lo, hi, wkind, wcoef)
    # derivative orders as R doubles: an R integer takes inprod's B-spline branch, which fails in fda 6.3.0
    r = _r()(_R_INPROD, kind, nbasis, lo, hi, np.asarray(rng), np.asarray(wcoef), wkind, float(d1), float(d2))
    cases = {
        "plain": {"rng": rng},
        "weighted": {"wtfd": w},
        "both": {"rng": rng, "wtfd": w},
    }
    for key, kwargs in cases.items():
        assert max_rel_diff(inprod(b, b, d1, d2, inprod="r", **kwargs), r[key]) < R_TOL, key
        assert max_rel_diff(inprod(b, b, d1, d2, inprod="exact", **kwargs), r[key]) < ROMBERG_TOL, key


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_inprod_of_fd_objects_with_rng_and_wtfd_takes_r_names() -> None:
    gen = as_generator(2612)
    coef = gen.normal(size=(8, 4))
    b = create_bspline_basis((0, 1), 8, 4)
    wb = MonomialBasis(domain_range=(0, 1), n_basis=2)
    r = _r()(
        """function(coef) {
             b <- create.bspline.basis(c(0, 1), 8, 4)
             w <- fd(c(1, 0.5), create.monomial.basis(c(0, 1), 2))
             inprod(fd(coef, b), b, Lfdobj1 = 1, Lfdobj2 = 0, rng = c(0.2, 0.9), wtfd = w)
           }""",
        coef,
    )
    ours = inprod(
        FDataBasis(b, coef.T), b, Lfdobj1=1, Lfdobj2=0, rng=(0.2, 0.9), wtfd=FDataBasis(wb, [[1.0, 0.5]]), inprod="r"
    )
    assert max_rel_diff(ours, r) < R_TOL


def test_inprod_rng_and_wtfd_refuse_bad_input() -> None:
    b = create_bspline_basis((0, 1), 6)
    w = FDataBasis(MonomialBasis(domain_range=(0, 1), n_basis=2), [[1.0, 1.0]])
    with pytest.raises(ValueError, match="outside the basis interval"):
        inprod(b, b, rng=(0.5, 1.5))
    with pytest.raises(ValueError, match="two finite increasing numbers"):
        inprod(b, b, rng=(0.7, 0.2))
    with pytest.raises(ValueError, match="two finite increasing numbers"):
        inprod(b, b, rng=(0.1, 0.2, 0.3))
    with pytest.raises(TypeError, match="rng must be"):
        inprod(b, b, rng=("a", "b"))
    with pytest.raises(TypeError, match="R ignores a number other than 0"):
        inprod(b, b, wtfd=2.0)
    with pytest.raises(ValueError, match="ONE scalar weight function"):
        inprod(b, b, wtfd=FDataBasis(w.basis, [[1.0, 1.0], [2.0, 0.0]]))
    with pytest.raises(ValueError, match="give the weight a basis on the curves' interval"):
        inprod(b, b, wtfd=FDataBasis(MonomialBasis(domain_range=(0, 2), n_basis=2), [[1.0, 1.0]]))
    with pytest.raises(TypeError, match="wtfd must be 0"):
        inprod(b, b, wtfd="t")
    # 0 (R's default) is no weight
    np.testing.assert_array_equal(inprod(b, b, wtfd=0), inprod(b, b))


# --------------------------------------------------------------------------- eval_penalty(rng=)

_R_PENALTY = """
function(kind, nbasis, lo, hi, rng, lfd) {
  b <- if (kind == "bspline") create.bspline.basis(c(lo, hi), nbasis, 5) else create.fourier.basis(c(lo, hi), nbasis)
  eval.penalty(b, lfd, rng = as.numeric(rng))
}
"""

_PENALTY_SETTINGS = [
    ("bspline", 10, (0.0, 1.0), (0.2, 0.7), 2),
    ("bspline", 12, (0.0, 3.0), (0.0, 2.1), 0),
    ("fourier", 7, (0.0, 2.0), (0.3, 1.1), 1),
]


def _penalty_basis(kind, nbasis, lo, hi):
    return create_bspline_basis((lo, hi), nbasis, 5) if kind == "bspline" else create_fourier_basis((lo, hi), nbasis)


@pytest.mark.parametrize("setting", _PENALTY_SETTINGS, ids=lambda s: f"{s[0]}{s[1]}-D{s[4]}")
def test_eval_penalty_rng_exact_equals_independent_quadrature(setting) -> None:
    kind, nbasis, (lo, hi), rng, m = setting
    b = _penalty_basis(kind, nbasis, lo, hi)
    knots = list(np.unique(b.knots)) if kind == "bspline" else []

    def integrand(x):
        v = _skfda_values(b, x, m)[0]
        return v[:, None] * v[None, :]

    ours = eval_penalty(b, m, rng=rng)
    assert max_rel_diff(ours, _quad_matrix(integrand, *rng, knots)) < QUAD_TOL
    assert max_rel_diff(ours, eval_penalty(b, m)) > 1e-2  # the sub-range matters


@pytest.mark.parametrize("setting", _PENALTY_SETTINGS, ids=lambda s: f"{s[0]}{s[1]}-D{s[4]}")
@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_eval_penalty_rng(setting) -> None:
    kind, nbasis, (lo, hi), rng, m = setting
    b = _penalty_basis(kind, nbasis, lo, hi)
    r = _r()(_R_PENALTY, kind, nbasis, lo, hi, np.asarray(rng), m)
    assert max_rel_diff(eval_penalty(b, Lfdobj=m, inprod="r", rng=rng), r) < R_TOL
    if kind == "fourier":
        # R's fourierpen does not look at rng: its penalty is over the whole interval, and so is mode "r"
        assert max_rel_diff(r, eval_penalty(b, m)) < 1e-12
    else:
        assert max_rel_diff(eval_penalty(b, m, rng=rng), r) < ROMBERG_TOL


def test_eval_penalty_rng_refuses_bad_input() -> None:
    b = create_bspline_basis((0, 1), 6)
    with pytest.raises(ValueError, match="outside the basis interval"):
        eval_penalty(b, 2, rng=(-0.5, 0.5))
    with pytest.raises(ValueError, match="two finite increasing numbers"):
        eval_penalty(b, 2, rng=(0.5, 0.5))
    with pytest.raises(ValueError, match="two finite increasing numbers"):
        eval_penalty(b, 2, rng=(0.1, np.nan))


# --------------------------------------------------------------------------- fdpar(penmat=)

_R_PENMAT = """
function(kind, nbasis, argvals, y, lambda, penmat) {
  argvals <- as.numeric(argvals)
  b <- if (kind == "bspline") create.bspline.basis(c(0, 1), nbasis, 4) else create.fourier.basis(c(0, 1), nbasis)
  fit <- smooth.basis(argvals, y, fdPar(b, 2, lambda, penmat = penmat))
  list(coefs = fit$fd$coefs, df = fit$df, gcv = fit$gcv, SSE = fit$SSE, y2cMap = fit$y2cMap, penmat = fit$penmat)
}
"""


def _num(value) -> float:
    return float(np.asarray(value).ravel()[0])


def _spd(k: int, seed: int) -> np.ndarray:
    a = as_generator(seed).normal(size=(k, k))
    return a @ a.T / k + np.eye(k)


def _curves(n: int, ncurves: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    gen = as_generator(seed)
    t = np.linspace(0, 1, n)
    phase = gen.uniform(0, 2 * np.pi, ncurves)
    y = np.sin(2 * np.pi * t[:, None] + phase[None, :]) + 0.1 * gen.normal(size=(n, ncurves))
    return t, y


@pytest.mark.parametrize(("kind", "nbasis", "lam"), [("bspline", 12, 1e-3), ("fourier", 9, 1e-2)])
def test_fdpar_penmat_replaces_the_penalty_in_smooth_basis(kind, nbasis, lam) -> None:
    t, y = _curves(41, 3, 7)
    b = create_bspline_basis((0, 1), nbasis, 4) if kind == "bspline" else create_fourier_basis((0, 1), nbasis)
    pmat = _spd(nbasis, 11)
    fit = smooth_basis(t, y, fdpar(b, 2, lam, penmat=pmat))
    # a constructed answer: the penalised normal equations with this matrix, solved directly
    phi = eval_basis(t, b)
    coefs = np.linalg.solve(phi.T @ phi + lam * pmat, phi.T @ y)
    assert max_rel_diff(fit.fd.coefficients.T, coefs) < 1e-10
    np.testing.assert_array_equal(fit.penmat, pmat)
    default = smooth_basis(t, y, fdpar(b, 2, lam))
    assert max_rel_diff(fit.fd.coefficients, default.fd.coefficients) > 1e-3


@pytest.mark.parametrize(("kind", "nbasis", "lam"), [("bspline", 12, 1e-3), ("fourier", 9, 1e-2)])
@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_fdpar_penmat(kind, nbasis, lam) -> None:
    t, y = _curves(41, 3, 7)
    b = create_bspline_basis((0, 1), nbasis, 4) if kind == "bspline" else create_fourier_basis((0, 1), nbasis)
    pmat = _spd(nbasis, 11)
    r = _r()(_R_PENMAT, kind, nbasis, t, y, lam, pmat)
    par = fdpar(fdobj=b, Lfdobj=2, penmat=pmat, **{"lambda": lam})  # R's names
    for mode in ("exact", "r"):  # penmat is used as given: the integration mode does not enter
        fit = smooth_basis(t, y, par, inprod=mode)
        assert max_rel_diff(fit.fd.coefficients.T, r["coefs"]) < 1e-10
        assert abs(fit.df - _num(r["df"])) < 1e-10 * fit.df
        assert max_rel_diff(fit.gcv, r["gcv"]) < 1e-10
        assert abs(fit.sse - _num(r["SSE"])) < 1e-10 * fit.sse
        assert max_rel_diff(fit.y2cmap, r["y2cMap"]) < 1e-10
        assert max_rel_diff(fit.penmat, r["penmat"]) == 0.0


def test_fdpar_penmat_refuses_bad_input() -> None:
    b = create_bspline_basis((0, 1), 6)
    with pytest.raises(ValueError, match=r"nbasis x nbasis = \(6, 6\)"):
        fdpar(b, 2, 1e-3, penmat=np.eye(5))
    with pytest.raises(ValueError, match="NaN or infinite"):
        fdpar(b, 2, 1e-3, penmat=np.full((6, 6), np.nan))
    with pytest.raises(ValueError, match="symmetric"):
        fdpar(b, 2, 1e-3, penmat=np.triu(np.ones((6, 6))))
    with pytest.raises(TypeError, match="penmat must be"):
        fdpar(b, 2, 1e-3, penmat=[["a"] * 6] * 6)
    par = fdpar(b, 2, 1e-3, penmat=np.eye(6))
    par.penalty()[0, 0] = 5.0  # a copy: the FdPar keeps its matrix
    assert par.penalty()[0, 0] == 1.0


# --------------------------------------------------------------------------- smooth_basis(covariates=)

_R_COVARIATES = """
function(kind, nbasis, argvals, y, lambda, z, wt) {
  argvals <- as.numeric(argvals)
  b <- if (kind == "bspline") create.bspline.basis(c(0, 1), nbasis, 4) else create.fourier.basis(c(0, 1), nbasis)
  w <- if (length(wt) > 1) as.numeric(wt) else NULL
  fit <- smooth.basis(argvals, y, fdPar(b, 2, lambda), wtvec = w, covariates = z)
  list(coefs = fit$fd$coefs, beta = fit$beta, df = fit$df, gcv = fit$gcv, SSE = fit$SSE, y2cMap = fit$y2cMap)
}
"""

_COVARIATE_SETTINGS = [
    ("bspline", 11, 1e-4, 2, False),
    ("fourier", 7, 0.0, 1, False),
    ("bspline", 9, 1e-2, 3, True),
]


def _covariate_data(q: int, weighted: bool):
    t, y = _curves(37, 4, 23)
    gen = as_generator(29)
    z = gen.normal(size=(t.size, q))
    y = y + z @ gen.normal(size=(q, y.shape[1]))
    wt = gen.uniform(0.5, 2.0, t.size) if weighted else None
    return t, y, z, wt


@pytest.mark.parametrize("setting", _COVARIATE_SETTINGS, ids=lambda s: f"{s[0]}{s[1]}-q{s[3]}-w{int(s[4])}")
@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_smooth_basis_covariates(setting) -> None:
    kind, nbasis, lam, q, weighted = setting
    t, y, z, wt = _covariate_data(q, weighted)
    b = create_bspline_basis((0, 1), nbasis, 4) if kind == "bspline" else create_fourier_basis((0, 1), nbasis)
    r = _r()(_R_COVARIATES, kind, nbasis, t, y, lam, z, np.zeros(1) if wt is None else wt)
    for mode in ("r", "exact"):
        fit = smooth_basis(t, y, fdParobj=fdpar(b, 2, lam), wtvec=wt, covariates=z, inprod=mode)
        tol = 1e-10 if mode == "r" or lam == 0 else ROMBERG_TOL
        assert max_rel_diff(fit.fd.coefficients.T, r["coefs"]) < tol
        # (q, ncurves); R drops a single covariate's beta to an (ncurves, 1) column
        assert max_rel_diff(fit.beta, np.reshape(r["beta"], (q, -1))) < tol
        assert abs(fit.df - _num(r["df"])) < tol * fit.df
        assert max_rel_diff(fit.gcv, r["gcv"]) < tol
        assert abs(fit.sse - _num(r["SSE"])) < tol * fit.sse
        assert max_rel_diff(fit.y2cmap, r["y2cMap"]) < tol


def test_smooth_basis_covariates_recover_a_constructed_fit() -> None:
    # y = Phi c + Z beta exactly: an unpenalised fit with covariates gives c and beta back
    gen = as_generator(31)
    b = create_bspline_basis((0, 1), 8, 4)
    t = np.linspace(0, 1, 30)
    c = gen.normal(size=(8, 3))
    z = np.column_stack([gen.normal(size=30), np.cos(40 * t)])
    beta = gen.normal(size=(2, 3))
    y = eval_basis(t, b) @ c + z @ beta
    fit = smooth_basis(t, y, b, covariates=z)
    assert max_rel_diff(fit.fd.coefficients.T, c) < 1e-10
    assert max_rel_diff(fit.beta, beta) < 1e-10
    assert abs(fit.df - 10.0) < 1e-10  # K + q parameters
    # three variables: beta in R's (q, ncurves, nvar) layout
    y3 = np.stack([y, 2 * y, -y], axis=2)
    fit3 = smooth_basis(t, y3, b, covariates=z)
    assert fit3.beta is not None and fit3.beta.shape == (2, 3, 3)
    assert max_rel_diff(fit3.beta[:, :, 1], 2 * beta) < 1e-10
    # one curve as a vector, one covariate as a vector
    one = smooth_basis(t, y[:, 0] - z[:, 1] * beta[1, 0], b, covariates=z[:, 0])
    assert one.beta is not None and one.beta.shape == (1,)
    assert abs(one.beta[0] - beta[0, 0]) < 1e-10


def test_smooth_basis_covariates_refuse_bad_input() -> None:
    b = create_bspline_basis((0, 1), 8, 4)
    t, y = _curves(30, 2, 3)
    z = as_generator(5).normal(size=(30, 2))
    with pytest.raises(ValueError, match="one row per point"):
        smooth_basis(t, y, b, covariates=z[:20])
    with pytest.raises(ValueError, match="NaN or infinite"):
        smooth_basis(t, y, b, covariates=np.where(z > 1, np.nan, z))
    with pytest.raises(ValueError, match="method='chol'"):
        smooth_basis(t, y, b, covariates=z, method="qr")
    with pytest.raises(ValueError, match="argvals shared by all curves"):
        smooth_basis(np.column_stack([t, t**1.1]), y, b, covariates=z)
    with pytest.raises(ValueError, match="collinear"):
        smooth_basis(t, y, b, covariates=np.ones((30, 1)))  # B-splines sum to one
    with pytest.raises(ValueError, match="exceeds 9"):
        smooth_basis(t[:9], y[:9], b, covariates=z[:9])
    with pytest.raises(TypeError, match="covariates must be"):
        smooth_basis(t, y, b, covariates=[["a", "b"]] * 30)


# --------------------------------------------------------------------------- eval_basis

_R_EVAL_BASIS = """
function(x) {
  x <- as.numeric(x)
  bs <- create.bspline.basis(c(0, 2), 9, 5)
  fb <- create.fourier.basis(c(0, 2), 7)
  list(b0 = eval.basis(x, bs), b1 = eval.basis(x, bs, 1), b3 = eval.basis(x, bs, Lfdobj = 3),
       f2 = eval.basis(x, fb, 2), fh = eval.basis(x, fb, vec2Lfd(c(0, (2 * pi / 2)^2, 0), c(0, 2))),
       sparse = as.matrix(eval.basis(x, bs, 1, returnMatrix = TRUE)))
}
"""


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_eval_basis_with_r_names() -> None:
    x = np.r_[0.0, np.sort(as_generator(41).uniform(0, 2, 25)), 2.0]
    r = _r()(_R_EVAL_BASIS, x)
    bs = create_bspline_basis((0, 2), 9, 5)
    fb = create_fourier_basis((0, 2), 7)
    assert max_rel_diff(eval_basis(x, bs), r["b0"]) < 1e-13
    assert max_rel_diff(eval_basis(x, basisobj=bs, Lfdobj=1), r["b1"]) < 1e-13
    assert max_rel_diff(eval_basis(x, bs, 3), r["b3"]) < 1e-12
    assert max_rel_diff(eval_basis(x, fb, 2), r["f2"]) < 1e-12
    assert max_rel_diff(eval_basis(x, fb, harmonic_acceleration(2.0)), r["fh"]) < 1e-12
    sparse = eval_basis(x, bs, 1, returnMatrix=True)
    assert scipy.sparse.issparse(sparse)
    assert max_rel_diff(sparse.toarray(), r["sparse"]) < 1e-13


def test_eval_basis_equals_scikit_fda_evaluation() -> None:
    x = np.linspace(0.0, 1.0, 13)
    for basis in (BSplineBasis((0, 1), 7, 4), FourierBasis((0, 1), 5), MonomialBasis(domain_range=(0, 1), n_basis=4)):
        for d in (0, 1, 2):
            assert max_rel_diff(eval_basis(x, basis, d), _skfda_values(basis, x, d)) < 1e-11


def test_eval_basis_refuses_bad_input() -> None:
    b = create_bspline_basis((0, 1), 6)
    with pytest.raises(ValueError, match="inside the basis interval"):
        eval_basis([0.5, 1.5], b)
    with pytest.raises(ValueError, match="inside the basis interval"):
        eval_basis([0.5, np.nan], b)
    with pytest.raises(ValueError, match="vector of points"):
        eval_basis(np.zeros((3, 2)), b)
    with pytest.raises(TypeError, match="for curves use eval_fd"):
        eval_basis([0.5], FDataBasis(b, np.ones((1, 6))))
    with pytest.raises(TypeError, match="return_matrix must be True or False"):
        eval_basis([0.5], b, return_matrix="yes")
    with pytest.raises(TypeError, match="evalarg must be"):
        eval_basis(["a"], b)
    with pytest.raises(ValueError, match="derivative order and must be >= 0"):
        eval_basis([0.5], b, -1)
