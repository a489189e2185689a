"""smooth_basis's SSE, df and GCV at any conditioning, exact-mode quadrature for every operator term.

The references are computed here from first principles, never from mocapfda: a 40-digit mpmath solution of
the same (float) inputs for the GCV, and scipy's piecewise polynomials (``BSpline`` -> ``PPoly``, products
and antiderivatives taken exactly) or mpmath quadrature for the penalties.
"""

from __future__ import annotations

import warnings

import mpmath as mp
import numpy as np
import pytest
from _mp_reference import exact_penalty
from scipy.interpolate import BSpline, PPoly
from skfda.representation.basis import BSplineBasis, FDataBasis, FourierBasis, MonomialBasis

from crosscheck.rbridge import r_status
from mocapfda.rfda import basis_matrix, eval_penalty, fdpar, lambda2gcv, lfd, pca_fd, smooth_basis, vec2lfd

# growth-study ages (the FDA book's growth data): unequal knots at the observation points
AGES = np.r_[np.arange(1.0, 2.01, 0.25), np.arange(3.0, 8.01, 1.0), np.arange(8.5, 18.01, 0.5)]


def growth_like(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    mean = 80 + 100 * (1 - np.exp(-(AGES - 1) / 5)) + 8 / (1 + np.exp(-(AGES - 13)))
    return mean[:, None] + rng.normal(0.0, 0.3, (AGES.size, 3))


def reference_fit(phi, pen, lam, y, w=None):
    """(GCV per curve, SSE per curve, df) of the exact solution, in 40 digits.

    ``pen``: a float matrix (taken as exact) or an mpmath one (:func:`exact_penalty`).
    """
    with mp.workdps(40):
        p = mp.matrix(phi.tolist())
        pw = p if w is None else mp.diag(mp.matrix(w.tolist())) * p
        if pen is not None and not isinstance(pen, mp.matrix):
            pen = mp.matrix(pen.tolist())
        b = pw.T * p + (mp.mpf(lam) * pen if pen is not None else 0)
        binv = b**-1
        n = phi.shape[0]
        hat = p * binv * pw.T
        df = sum(hat[i, i] for i in range(n))
        sse = []
        for j in range(y.shape[1]):
            yj = mp.matrix(y[:, j].tolist())
            r = yj - p * (binv * (pw.T * yj))
            sse.append(sum(v**2 for v in r))
        gcv = [(s / n) / ((n - df) / n) ** 2 for s in sse]
        return np.array([float(g) for g in gcv]), np.array([float(s) for s in sse]), float(df)


@pytest.mark.parametrize("inprod", ["r", "exact"])
@pytest.mark.parametrize("method", ["chol", "qr"])
@pytest.mark.parametrize("log10lambda", [-8.0, -4.0, -2.0, 0.0, 1.0, 2.0, 3.0, 4.0])
def test_gcv_of_ill_conditioned_fits_matches_a_40_digit_reference(inprod, method, log10lambda) -> None:
    """Order-6 B-splines on growth-like knots with a D^4 penalty: cond(B) from 2e4 to 7e12."""
    basis = BSplineBasis(domain_range=(1, 18), n_basis=AGES.size + 4, order=6, knots=AGES)
    y = growth_like(0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # R's lambda cap at 1e4
        fit = smooth_basis(AGES, y, fdpar(basis, 4, 10.0**log10lambda), inprod=inprod, method=method)
    phi = basis_matrix(basis, AGES)
    gcv, sse, df = reference_fit(phi, exact_penalty(AGES, 6, 4), fit.lambda_, y)
    cond = np.linalg.cond(phi.T @ phi + fit.lambda_ * fit.penmat)
    assert cond > 1e4  # the regime this test is about
    # Before the fix the default path was 7e-4 off at cond 1e10, R 1.5e-5; an exact solution is ~1e-13 off.
    # (The reference takes the exact integral as the penalty; the float matrix's rounding alone moved the
    # exact solution of the float inputs by up to 1.4e-11 in df here, measured.)
    assert abs(fit.df / df - 1) < 1e-12
    assert np.max(np.abs(fit.gcv / gcv - 1)) < 1e-10
    assert abs(fit.sse / sse.sum() - 1) < 1e-10


@pytest.mark.parametrize("norder, nderiv", [(6, 4), (4, 2), (7, 5)])
def test_twofold_penalty_is_the_exact_integral_to_twice_the_precision(norder, nderiv) -> None:
    from mocapfda.rfda._twofold import twofold_penalty

    basis = BSplineBasis(domain_range=(1, 18), n_basis=AGES.size + norder - 2, order=norder, knots=AGES)
    hi, lo = twofold_penalty(basis, nderiv)
    ref = exact_penalty(AGES, norder, nderiv)
    with mp.workdps(40):
        size = max(abs(ref[i, j]) for i in range(ref.rows) for j in range(ref.cols))
        err = max(
            abs(mp.mpf(hi[i, j]) + mp.mpf(lo[i, j]) - ref[i, j]) for i in range(ref.rows) for j in range(ref.cols)
        )
        err_float = max(abs(mp.mpf(float(hi[i, j])) - ref[i, j]) for i in range(ref.rows) for j in range(ref.cols))
    assert err / size < 1e-30  # twice the precision: float rounding alone is ~1e-17 of the size
    assert err_float / size > 1e-20  # the float word alone is not that accurate: the comparison could fail
    assert np.max(np.abs(hi - eval_penalty(basis, nderiv, inprod="exact"))) < 1e-14 * np.abs(hi).max()


def test_twofold_penalty_is_refused_where_it_is_not_the_integral() -> None:
    from mocapfda.rfda._twofold import twofold_penalty

    bs = BSplineBasis(domain_range=(0, 1), n_basis=8, order=4)
    assert twofold_penalty(FourierBasis((0, 1), 5), 2) is None
    assert twofold_penalty(bs, 3) is None  # D^3 of cubics: piecewise constant, R refuses it
    assert twofold_penalty(bs, lfd(2, [1.0, 0.0])) is None  # not plainly D^m
    assert twofold_penalty(BSplineBasis((0, 1), 7, order=4, knots=[0, 0.5, 0.5, 0.7, 1]), 2) is None  # repeated break
    assert twofold_penalty(bs, 2) is not None


def test_weighted_ill_conditioned_fit_and_lambda2gcv_match_the_reference() -> None:
    basis = BSplineBasis(domain_range=(1, 18), n_basis=AGES.size + 4, order=6, knots=AGES)
    y = growth_like(1)
    w = np.random.default_rng(2).uniform(0.5, 2.0, AGES.size)
    fit = smooth_basis(AGES, y, fdpar(basis, 4, 10.0), wtvec=w)
    pen = exact_penalty(AGES, 6, 4)
    gcv, _, df = reference_fit(basis_matrix(basis, AGES), pen, 10.0, y, w)
    assert abs(fit.df / df - 1) < 1e-12
    assert np.max(np.abs(fit.gcv / gcv - 1)) < 1e-10
    # lambda2gcv takes the same system
    grid = lambda2gcv([0.0, 2.0], AGES, y, fdpar(basis, 4, 1.0))
    for row, ll in zip(grid, [0.0, 2.0], strict=True):
        ref, _, _ = reference_fit(basis_matrix(basis, AGES), pen, 10.0**ll, y)
        assert np.max(np.abs(row / ref - 1)) < 1e-10


def test_well_conditioned_fit_keeps_the_expanded_square_and_agrees_with_explicit_residuals() -> None:
    """Small SSE against ||y||^2 (large offsets, little noise): the guard must catch the cancellation."""
    t = np.linspace(0, 1, 101)
    rng = np.random.default_rng(3)
    y = 1e4 + np.sin(2 * np.pi * t)[:, None] + rng.normal(0, 1e-6, (t.size, 50))
    fit = smooth_basis(t, y, fdpar(FourierBasis((0, 1), 21), 2, 1e-8))
    c = np.asarray(fit.fd.coefficients)
    resid = y - basis_matrix(FourierBasis((0, 1), 21), t) @ c.T
    assert np.allclose(fit.sse, np.sum(resid**2), rtol=1e-9, atol=0)


def test_coefficients_are_writeable_and_pca_reads_them_afresh() -> None:
    t = np.linspace(0, 1, 51)
    rng = np.random.default_rng(4)
    y = np.sin(2 * np.pi * t)[:, None] + rng.normal(0, 0.1, (t.size, 40))
    fit = smooth_basis(t, y, FourierBasis((0, 1), 7))
    assert fit.fd.coefficients.flags.writeable
    before = pca_fd(fit.fd, nharm=2).values[0]
    fit.fd.coefficients[0] += 10.0  # a changed curve must change the PCA: no stale moments anywhere
    after = pca_fd(fit.fd, nharm=2).values[0]
    assert after > before * 1.5


# --- exact-mode penalties: the quadrature is sized for every term of the operator ---


def bspline_ppolys(basis: BSplineBasis) -> list[PPoly]:
    """Each B-spline of a skfda basis as a scipy piecewise polynomial (an independent evaluation)."""
    lo, hi = basis.domain_range[0]
    inner = np.asarray(basis.knots, dtype=float)
    k = basis.order - 1
    knots = np.r_[[lo] * k, inner, [hi] * k]
    out = []
    for j in range(basis.n_basis):
        coef = np.zeros(basis.n_basis)
        coef[j] = 1.0
        out.append(PPoly.from_spline(BSpline(knots, coef, k)))
    return out


def ppoly_inner(a: PPoly, b: PPoly, lo: float, hi: float) -> float:
    """Exact integral of a * b over [lo, hi] for piecewise polynomials on the same breaks."""
    assert np.array_equal(a.x, b.x)
    total = 0.0
    for i in range(a.x.size - 1):
        x0, x1 = a.x[i], a.x[i + 1]
        if x1 <= lo or x0 >= hi or x1 == x0:
            continue
        pa = np.poly1d(a.c[:, i])
        pb = np.poly1d(b.c[:, i])
        anti = np.polyint(pa * pb)  # local coordinate s = x - x0
        total += anti(x1 - x0) - anti(0.0)
    return total


def operator_image(p: PPoly, weights: list) -> PPoly:
    """L p = sum_j w_j D^j p as one PPoly; each w_j a number or a polynomial (coefficients, highest power first)."""
    x = p.x
    pieces = [np.poly1d([0.0]) for _ in range(x.size - 1)]
    for j, w in enumerate(weights):
        d = p.derivative(j) if j else p
        for i in range(x.size - 1):
            # PPoly pieces are in the local coordinate s = x - x0: a weight w(x) becomes w(s + x0)
            wl = float(w) if np.isscalar(w) else np.polyval(np.poly1d(w), np.poly1d([1.0, x[i]]))
            pieces[i] = pieces[i] + np.poly1d(d.c[:, i]) * wl
    order = max(q.order for q in pieces)
    c = np.zeros((order + 1, x.size - 1))
    for i, q in enumerate(pieces):
        c[order + 1 - q.coeffs.size :, i] = q.coeffs
    return PPoly(c, x)


@pytest.mark.parametrize(
    "weights",
    [
        [(2 * np.pi) ** 2, 0.0, 1.0],  # vec2lfd([(2 pi)^2, 0]): the case (D^0 under-integrated)
        [0.0, 3.0, 1.0],
        [1.0, 0.0, 0.0, 1.0],
        [5.0, -2.0, 0.5, 0.0, 1.0],
        [0.0, 0.0, 1.0],
    ],
)
@pytest.mark.parametrize("order", [4, 6])
def test_bspline_penalty_with_constant_weights_is_exact(weights, order) -> None:
    lo, hi = 0.0, 2.0
    basis = BSplineBasis(domain_range=(lo, hi), n_basis=10 + order - 4, order=order)
    m = len(weights) - 1
    op = vec2lfd(weights[:-1], (lo, hi)) if m else 0
    images = [operator_image(p, weights) for p in bspline_ppolys(basis)]
    ref = np.array([[ppoly_inner(a, b, lo, hi) for b in images] for a in images])
    got = eval_penalty(basis, op)
    assert np.max(np.abs(got - ref)) < 1e-11 * np.abs(ref).max()


def test_bspline_penalty_with_a_polynomial_weight_is_exact() -> None:
    lo, hi = 0.0, 1.0
    basis = BSplineBasis(domain_range=(lo, hi), n_basis=9, order=4)
    # L = t^2 D^0 + (1 - t) D^1 + D^2, the weights as monomial-basis functions
    w0 = FDataBasis(MonomialBasis(domain_range=(lo, hi), n_basis=3), [[0.0, 0.0, 1.0]])
    w1 = FDataBasis(MonomialBasis(domain_range=(lo, hi), n_basis=2), [[1.0, -1.0]])
    op = lfd(2, [w0, w1])
    images = [operator_image(p, [[1.0, 0.0, 0.0], [-1.0, 1.0], 1.0]) for p in bspline_ppolys(basis)]
    ref = np.array([[ppoly_inner(a, b, lo, hi) for b in images] for a in images])
    got = eval_penalty(basis, op)
    assert np.max(np.abs(got - ref)) < 1e-11 * np.abs(ref).max()


def test_fourier_penalty_off_period_with_lower_terms_matches_adaptive_quadrature() -> None:
    """A Fourier basis whose period is not its interval (the quadrature path), L = 4 D^0 + D^2."""
    basis = FourierBasis((0.0, 1.0), 5, period=0.8)
    got = eval_penalty(basis, vec2lfd([4.0, 0.0], (0.0, 1.0)))
    omega = 2 * mp.pi / mp.mpf("0.8")

    def f(j, t, d):
        if j == 0:
            return (1 / mp.sqrt(mp.mpf("0.8") / 2) / mp.sqrt(2)) if d == 0 else 0
        k = (j + 1) // 2
        amp = 1 / mp.sqrt(mp.mpf("0.8") / 2)
        base = mp.sin if j % 2 else mp.cos
        return amp * mp.diff(lambda s: base(k * omega * s), t, d)

    def lphi(j, t):
        return 4 * f(j, t, 0) + f(j, t, 2)

    with mp.workdps(30):
        ref = np.array(
            [[float(mp.quad(lambda t: lphi(i, t) * lphi(j, t), [0, 0.5, 1])) for j in range(5)] for i in range(5)]
        )
    assert np.max(np.abs(got - ref)) < 1e-10 * np.abs(ref).max()


# --- live R: never further from the reference than R, and R's value wherever R's own solvers agree ---

FDA_OK, FDA_WHY = r_status(require_fda=True)


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
@pytest.mark.parametrize("norder, nderiv", [(6, 4), (4, 2)])
def test_live_r_ill_conditioned_gcv_is_no_further_from_the_reference_than_r(norder, nderiv) -> None:
    from crosscheck.rbridge import get_session

    r_fit = get_session().function(
        """function(ages, y, lam, norder, nderiv, method) {
          ages <- as.numeric(ages)
          b <- create.bspline.basis(range(ages), norder = norder, breaks = ages)
          s <- smooth.basis(ages, y, fdPar(b, nderiv, lam), method = method)
          list(gcv = as.numeric(s$gcv), pen = eval.penalty(b, nderiv))
        }"""
    )
    basis = BSplineBasis(domain_range=(1, 18), n_basis=AGES.size + norder - 2, order=norder, knots=AGES)
    phi = basis_matrix(basis, AGES)
    y = growth_like(5)
    pen = exact_penalty(AGES, norder, nderiv)
    agreeing = 0
    for ll in (-8.0, -6.0, -4.0, -2.0, 0.0, 1.0, 2.0, 3.0):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ours = smooth_basis(AGES, y, fdpar(basis, nderiv, 10.0**ll), inprod="r")
            chol = r_fit(AGES, y, ours.lambda_, norder, nderiv, "chol")
            qr = r_fit(AGES, y, ours.lambda_, norder, nderiv, "qr")
        if np.linalg.cond(phi.T @ phi + ours.lambda_ * ours.penmat) > 1e4:
            # refined against the exact penalty (rfda/_twofold.py): the criterion's minimiser is the reference
            ref_ours = ref_r = reference_fit(phi, pen, ours.lambda_, y)[0]
        else:  # the float system, as each side forms it (the exact penalty moves these by ~1e-14, measured)
            ref_ours = reference_fit(phi, ours.penmat, ours.lambda_, y)[0]
            ref_r = reference_fit(phi, np.asarray(chol["pen"]), ours.lambda_, y)[0]
        err_ours = np.max(np.abs(ours.gcv / ref_ours - 1))
        err_r = np.max(np.abs(chol["gcv"] / ref_r - 1))
        assert err_ours <= err_r + 1e-12, (ll, err_ours, err_r)
        if np.max(np.abs(qr["gcv"] / chol["gcv"] - 1)) < 1e-8:
            agreeing += 1
            assert np.max(np.abs(ours.gcv / chol["gcv"] - 1)) < 1e-8, ll
    assert agreeing >= 2  # the comparison with R's values ran
