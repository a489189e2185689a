"""smooth_basis against direct least-squares solutions computed in the test."""


import numpy as np
import pytest
from skfda.representation.basis import BSplineBasis, FourierBasis, VectorValuedBasis

from mocapfda.rfda import basis_matrix, coefs_to_r, eval_penalty, fdpar, smooth_basis

T = np.linspace(0.0, 1.0, 41)


def _data(n_curves, seed=0, nvar=None):
    rng = np.random.default_rng(seed)
    shape = (T.size, n_curves) if nvar is None else (T.size, n_curves, nvar)
    signal = np.sin(2 * np.pi * T) + 0.3 * np.cos(6 * np.pi * T)
    signal = signal.reshape((-1,) + (1,) * (len(shape) - 1))
    return signal * rng.normal(1, 0.5, shape[1:]) + rng.normal(0, 0.2, shape)


def _phi(basis):
    # scikit-fda's own evaluation, independent of basis_matrix
    return basis(T)[:, :, 0].T


@pytest.mark.parametrize("basis", [FourierBasis((0, 1), 9), BSplineBasis((0, 1), 12)])
def test_unpenalised_fit_is_least_squares(basis):
    y = _data(5)
    fit = smooth_basis(T, y, basis)
    coef, *_ = np.linalg.lstsq(_phi(basis), y, rcond=None)
    np.testing.assert_allclose(coefs_to_r(fit.fd), coef, atol=1e-12)
    resid = y - _phi(basis) @ coef
    sse_i = (resid**2).sum(axis=0)
    n, k = T.size, basis.n_basis
    assert fit.df == pytest.approx(k, rel=1e-12)
    np.testing.assert_allclose(fit.gcv, (sse_i / n) / ((n - k) / n) ** 2, rtol=1e-10)
    assert fit.sse == pytest.approx(sse_i.sum(), rel=1e-10)
    assert fit.penmat is None


@pytest.mark.parametrize("basis, lam", [(FourierBasis((0, 1), 15), 1e-6), (BSplineBasis((0, 1), 30), 1e-5)])
def test_penalised_fit_solves_the_augmented_problem(basis, lam):
    # min ||y - Phi c||^2 + lam c'Rc  ==  lstsq on [Phi; sqrt(lam) S'] with R = S S'
    y = _data(4, seed=1)
    par = fdpar(basis, lambda_=lam)
    fit = smooth_basis(T, y, par)
    pen = eval_penalty(basis, par.lfd)
    np.testing.assert_array_equal(fit.penmat, pen)
    evals, evecs = np.linalg.eigh(pen)
    s = evecs * np.sqrt(np.clip(evals, 0, None))
    aug = np.vstack([_phi(basis), np.sqrt(lam) * s.T])
    coef, *_ = np.linalg.lstsq(aug, np.vstack([y, np.zeros((basis.n_basis, y.shape[1]))]), rcond=None)
    np.testing.assert_allclose(coefs_to_r(fit.fd), coef, rtol=1e-7, atol=1e-9 * np.abs(coef).max())
    hat = _phi(basis) @ np.linalg.solve(_phi(basis).T @ _phi(basis) + lam * pen, _phi(basis).T)
    assert fit.df == pytest.approx(np.trace(hat), rel=1e-10)
    assert 3 < fit.df < basis.n_basis
    resid = y - hat @ y
    n = T.size
    np.testing.assert_allclose(fit.gcv, (resid**2).sum(0) / n / ((n - fit.df) / n) ** 2, rtol=1e-8)
    np.testing.assert_allclose(fit.y2cmap @ y, coefs_to_r(fit.fd), atol=1e-10)


def test_weights():
    basis = BSplineBasis((0, 1), 10)
    y = _data(3, seed=2)
    w = np.random.default_rng(5).uniform(0.5, 2.0, T.size)
    fit = smooth_basis(T, y, basis, wtvec=w)
    sw = np.sqrt(w)[:, None]
    coef, *_ = np.linalg.lstsq(sw * _phi(basis), sw * y, rcond=None)
    np.testing.assert_allclose(coefs_to_r(fit.fd), coef, atol=1e-11)
    # R's SSE and GCV are unweighted
    resid = y - _phi(basis) @ coef
    assert fit.sse == pytest.approx((resid**2).sum(), rel=1e-10)
    # unit weights change nothing
    np.testing.assert_array_equal(
        smooth_basis(T, y, basis, wtvec=np.ones(T.size)).fd.coefficients, smooth_basis(T, y, basis).fd.coefficients
    )


def test_several_variables_are_separate_fits_in_r_layout():
    basis = FourierBasis((0, 1), 7)
    y = _data(6, seed=3, nvar=2)
    fit = smooth_basis(T, y, fdpar(basis, lambda_=1e-5))
    assert isinstance(fit.fd.basis, VectorValuedBasis) and fit.fd.n_samples == 6
    coefs = coefs_to_r(fit.fd)
    assert coefs.shape == (7, 6, 2) and fit.gcv.shape == (6, 2)
    for v in range(2):
        one = smooth_basis(T, y[:, :, v], fdpar(basis, lambda_=1e-5))
        np.testing.assert_allclose(coefs[:, :, v], coefs_to_r(one.fd), atol=1e-13)
        np.testing.assert_allclose(fit.gcv[:, v], one.gcv, rtol=1e-12)
    # Fortran-ordered input gives the same result
    fit_f = smooth_basis(T, np.asfortranarray(y), fdpar(basis, lambda_=1e-5))
    np.testing.assert_allclose(coefs_to_r(fit_f.fd), coefs, atol=1e-13)
    np.testing.assert_allclose(fit_f.gcv, fit.gcv, rtol=1e-12)


def test_vector_and_interpolation_cases():
    basis = BSplineBasis((0, 1), 8)
    t = np.linspace(0, 1, 8)
    y = np.cos(3 * t)
    fit = smooth_basis(t, y, basis)
    assert fit.gcv is None  # df == n: R returns NULL
    assert fit.df == pytest.approx(8)
    np.testing.assert_allclose(basis_matrix(basis, t) @ coefs_to_r(fit.fd)[:, 0], y, atol=1e-12)
    fit1 = smooth_basis(T, np.sin(T), basis)
    assert fit1.gcv.shape == (1,) and fit1.fd.n_samples == 1


def test_sse_is_exact_for_almost_perfect_fits():
    # a large offset and tiny noise: SSE ~ 1e-20 ||y||^2, far below the rounding
    # error (~1e-16 ||y||^2) of the expanded square ||y||^2 - 2c'Phi'y + c'Phi'Phi c
    basis = FourierBasis((0, 1), 7)
    rng = np.random.default_rng(7)
    y = (1e4 + np.sin(2 * np.pi * T))[:, None] * np.arange(1, 4) + rng.normal(0, 1e-6, (T.size, 3))
    fit = smooth_basis(T, y, basis)
    resid = y - _phi(basis) @ coefs_to_r(fit.fd)
    direct = (resid**2).sum(axis=0)
    n = T.size
    np.testing.assert_allclose(fit.gcv * ((n - 7) / n) ** 2 * n, direct, rtol=1e-4)
    assert fit.sse == pytest.approx(direct.sum(), rel=1e-4)


def test_huge_lambda_is_capped_like_r():
    basis = BSplineBasis((0, 1), 10)
    par = fdpar(basis, lambda_=1e20)
    pen = eval_penalty(basis, 2)
    b0 = _phi(basis).T @ _phi(basis)
    expected = 1e12 / (np.linalg.norm(pen) / np.linalg.norm(b0))
    with pytest.warns(UserWarning, match="lambda reduced"):
        fit = smooth_basis(T, _data(2), par)
    assert fit.lambda_ == pytest.approx(expected, rel=1e-12)


def test_errors():
    basis = FourierBasis((0, 1), 5)
    y = _data(3)
    t_short = np.linspace(0, 1, 4)
    with pytest.raises(ValueError, match=r"The number of basis functions = 5 exceeds 4 = the number of points"):
        smooth_basis(t_short, np.ones(4), basis)
    smooth_basis(t_short, np.ones(4), fdpar(basis, lambda_=1e-3))  # a penalty makes it well posed
    with pytest.raises(ValueError, match="points x curves"):
        smooth_basis(T, y.T, basis)
    with pytest.raises(ValueError, match="NaN or infinite"):
        bad = y.copy()
        bad[3, 1] = np.nan
        smooth_basis(T, bad, basis)
    with pytest.raises(ValueError, match="finite positive weights"):
        smooth_basis(T, y, basis, wtvec=-np.ones(T.size))
    with pytest.raises(ValueError, match="one per point"):
        smooth_basis(T, y, basis, wtvec=np.ones(3))
    with pytest.raises(ValueError, match="basis is defined on"):
        smooth_basis(T * 2, y, basis)
    with pytest.raises(ValueError, match=r"must have the shape of y's first 2 dimensions"):
        smooth_basis(np.tile(T, (2, 1)).T, y, basis)  # matrix argvals: one column per curve
    with pytest.raises(ValueError, match="method must be 'chol'"):
        smooth_basis(T, y, basis, method="svd")
    with pytest.raises(ValueError, match="inprod must be"):
        smooth_basis(T, y, basis, inprod="quad")
    with pytest.raises(TypeError, match="real numeric"):
        smooth_basis(T, y.astype(str), basis)
    with pytest.raises(TypeError, match="FdPar"):
        smooth_basis(T, y, "fourier")
    with pytest.raises(ValueError, match="n_points,"):
        smooth_basis(T, np.ones((T.size, 2, 2, 2)), basis)
    with pytest.raises(ValueError, match="not positive definite"):
        smooth_basis(np.full(10, 0.5), np.ones(10), BSplineBasis((0, 1), 6))
    # points on half the basis interval: the message says so
    with pytest.raises(ValueError, match=r"cover only \[0, 1\] of the basis interval \[0, 2\]"):
        smooth_basis(T, y, BSplineBasis((0, 2), 15))


def test_many_curves_in_threaded_blocks_match_one_thread_and_least_squares(monkeypatch):
    """Enough curves for several blocks on the thread pool: the same numbers as one thread."""
    from mocapfda.rfda import _smooth

    n_curves = 4 * _smooth._BLOCK + 37  # uneven last block
    y = _data(n_curves, seed=3)
    # one near-perfect fit (SSE ~ 1e-20 ||y||^2): the explicit-residual path inside a block
    y[:, 5 * _smooth._BLOCK // 2] = 1e4 + np.random.default_rng(4).normal(0, 1e-6, T.size)
    basis = BSplineBasis((0, 1), 12)
    par = fdpar(basis, lambda_=1e-5)
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "2")
    threaded = smooth_basis(T, y, par)
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "1")
    serial = smooth_basis(T, y, par)
    np.testing.assert_array_equal(threaded.fd.coefficients, serial.fd.coefficients)
    np.testing.assert_array_equal(threaded.gcv, serial.gcv)
    # and both are the penalised least-squares solution, curve by curve
    phi = _phi(basis)
    expected = np.linalg.solve(phi.T @ phi + 1e-5 * eval_penalty(basis, 2), phi.T @ y)
    np.testing.assert_allclose(coefs_to_r(threaded.fd), expected, rtol=1e-8, atol=1e-8)
    resid = y - phi @ coefs_to_r(threaded.fd)
    n, df = T.size, threaded.df
    np.testing.assert_allclose(threaded.gcv, (resid**2).sum(axis=0) / n / ((n - df) / n) ** 2, rtol=1e-6)


def test_nan_in_a_late_threaded_block_is_reported(monkeypatch):
    from mocapfda.rfda import _smooth

    y = _data(4 * _smooth._BLOCK + 1)
    y[3, -1] = np.nan
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "2")
    with pytest.raises(ValueError, match="y contains NaN or infinite values"):
        smooth_basis(T, y, FourierBasis((0, 1), 9))
