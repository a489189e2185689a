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

    n_curves = 4 * _smooth._MIN_BLOCK + 37  # five blocks, an uneven last one
    assert _smooth._block_size(n_curves) == _smooth._MIN_BLOCK
    y = _data(n_curves, seed=3)
    # one near-perfect fit (SSE ~ 1e-20 ||y||^2): the explicit-residual path inside a block
    y[:, 5 * _smooth._MIN_BLOCK // 2] = 1e4 + np.random.default_rng(4).normal(0, 1e-6, T.size)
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

    y = _data(4 * _smooth._MIN_BLOCK + 1)
    y[3, -1] = np.nan
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", "2")
    with pytest.raises(ValueError, match="y contains NaN or infinite values"):
        smooth_basis(T, y, FourierBasis((0, 1), 9))


# ------------------------------------------------- R's optional smooth.basis arguments


def _spd(n, seed=0):
    d = np.abs(np.subtract.outer(np.arange(n), np.arange(n)))
    return np.diag(np.random.default_rng(seed).uniform(0.5, 2.0, n)) + 0.2 * np.exp(-d / 2.0)


def test_weight_matrix_is_generalised_least_squares():
    basis = BSplineBasis((0, 1), 10)
    y = _data(4, seed=6)
    w = _spd(T.size)
    lam = 1e-4
    fit = smooth_basis(T, y, fdpar(basis, lambda_=lam), wtvec=w)
    phi, pen = _phi(basis), eval_penalty(basis, 2)
    expected = np.linalg.solve(phi.T @ w @ phi + lam * pen, phi.T @ w @ y)
    np.testing.assert_allclose(coefs_to_r(fit.fd), expected, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(fit.y2cmap @ y, expected, atol=1e-10)
    assert fit.df == pytest.approx(np.trace(fit.y2cmap @ phi), rel=1e-12)
    # SSE and GCV stay unweighted, as R's
    assert fit.sse == pytest.approx(((y - phi @ expected) ** 2).sum(), rel=1e-9)
    # a diagonal matrix is the weight vector; the identity is no weights
    diag = np.diag(np.diag(w))
    np.testing.assert_allclose(
        smooth_basis(T, y, basis, wtvec=diag).fd.coefficients,
        smooth_basis(T, y, basis, wtvec=np.diag(w)).fd.coefficients,
        rtol=1e-12,
        atol=1e-13,
    )
    np.testing.assert_array_equal(
        smooth_basis(T, y, basis, wtvec=np.eye(T.size)).fd.coefficients, smooth_basis(T, y, basis).fd.coefficients
    )
    # R repeats a single weight
    np.testing.assert_allclose(
        smooth_basis(T, y, basis, wtvec=3.0).fd.coefficients,
        smooth_basis(T, y, basis).fd.coefficients,
        rtol=1e-12,
        atol=1e-13,
    )


@pytest.mark.parametrize("weights", [None, "vector", "matrix"])
@pytest.mark.parametrize(
    "basis, lam", [(FourierBasis((0, 1), 9), 1e-6), (BSplineBasis((0, 1), 12), 1e-4), (BSplineBasis((0, 1), 12), 0.0)]
)
def test_qr_method_gives_the_cholesky_fit(weights, basis, lam):
    y = _data(3, seed=7)
    w = {None: None, "vector": np.random.default_rng(8).uniform(0.5, 2.0, T.size), "matrix": _spd(T.size, 1)}[weights]
    par = fdpar(basis, lambda_=lam)
    chol = smooth_basis(T, y, par, wtvec=w)
    qr = smooth_basis(T, y, par, wtvec=w, method="qr")
    # R drops the penalty's null-space eigenvalues (rounding noise) in its qr branch: equal to rounding
    np.testing.assert_allclose(qr.fd.coefficients, chol.fd.coefficients, rtol=1e-8, atol=1e-9)
    assert qr.df == chol.df and np.array_equal(qr.y2cmap, chol.y2cmap)  # R takes both from the chol system
    np.testing.assert_allclose(qr.gcv, chol.gcv, rtol=1e-7)


def test_qr_needs_a_penalty_of_full_rank_outside_its_null_space():
    # D^0 on a 5-function B-spline basis: nderiv = 0, all 5 eigenvalues must be > 0 - they are;
    # the harmonic acceleration on Fourier 3 leaves nothing outside its 3-dim null space
    y = _data(2)
    with pytest.raises(ValueError, match="Eigenvalue\\(NBASIS-NDERIV\\) of penalty matrix is not positive"):
        smooth_basis(T, y, fdpar(FourierBasis((0, 1), 3), lambda_=1.0), method="qr")
    smooth_basis(T, y, fdpar(BSplineBasis((0, 1), 5), lfd=0, lambda_=1.0), method="qr")


@pytest.mark.parametrize("method", ["chol", "qr"])
def test_matrix_argvals_fit_each_curve_at_its_own_points(method):
    rng = np.random.default_rng(9)
    n, m = 30, 5
    tt = np.column_stack([np.sort(np.concatenate([[0, 1], rng.uniform(0, 1, n - 2)])) for _ in range(m)])
    y = np.sin(2 * np.pi * tt) + rng.normal(0, 0.1, (n, m))
    basis = BSplineBasis((0, 1), 8)
    par = fdpar(basis, lambda_=1e-4)
    w = rng.uniform(0.5, 2, n)
    fit = smooth_basis(tt, y, par, wtvec=w, method=method)
    singles = [smooth_basis(tt[:, i], y[:, i], par, wtvec=w, method=method) for i in range(m)]
    np.testing.assert_allclose(
        coefs_to_r(fit.fd), np.column_stack([coefs_to_r(s.fd)[:, 0] for s in singles]), rtol=1e-10, atol=1e-12
    )
    np.testing.assert_allclose(fit.gcv, [s.gcv[0] for s in singles], rtol=1e-9)
    assert fit.sse == pytest.approx(sum(s.sse for s in singles), rel=1e-9)
    # R (smooth.basis2) returns the first curve's df and y2cMap
    assert fit.df == pytest.approx(singles[0].df, rel=1e-12)
    np.testing.assert_allclose(fit.y2cmap, singles[0].y2cmap, rtol=1e-12, atol=1e-14)
    # several variables: the curve's points serve each variable; a 3-D argvals gives each its own
    y3 = np.stack([y, 2 * y], axis=2)
    fit3 = smooth_basis(tt, y3, par, method=method)
    assert coefs_to_r(fit3.fd).shape == (8, m, 2) and fit3.gcv.shape == (m, 2)
    np.testing.assert_allclose(
        coefs_to_r(fit3.fd)[:, :, 1], 2 * coefs_to_r(smooth_basis(tt, y, par, method=method).fd), rtol=1e-10, atol=1e-12
    )
    own3 = smooth_basis(np.stack([tt, tt[:, ::-1]], axis=2), y3, par, method=method)
    np.testing.assert_allclose(
        coefs_to_r(own3.fd)[:, 0, 1],
        coefs_to_r(smooth_basis(tt[:, -1], 2 * y[:, 0], par, method=method).fd)[:, 0],
        rtol=1e-10,
        atol=1e-12,
    )
    # the same points for every curve: the one-system path, same numbers
    same = smooth_basis(np.tile(tt[:, :1], (1, m)), y, par)
    np.testing.assert_array_equal(same.fd.coefficients, smooth_basis(tt[:, 0], y, par).fd.coefficients)


def test_errors_of_the_new_arguments():
    basis = BSplineBasis((0, 1), 8)
    y = _data(3)
    w = _spd(T.size)
    with pytest.raises(ValueError, match="must be symmetric"):
        smooth_basis(T, y, basis, wtvec=w + np.triu(np.ones_like(w), 1) * 0.1)
    with pytest.raises(ValueError, match="not positive definite"):
        smooth_basis(T, y, basis, wtvec=w - 5 * np.eye(T.size))
    with pytest.raises(ValueError, match="NaN or infinite"):
        bad = w.copy()
        bad[0, 0] = np.nan
        smooth_basis(T, y, basis, wtvec=bad)
    tt = np.tile(T[:, None], (1, 3)) ** np.array([1.0, 1.1, 1.2])
    with pytest.raises(ValueError, match="The number of basis functions = 8 exceeds 5"):
        smooth_basis(tt[:5], y[:5], basis)
    with pytest.raises(ValueError, match="NaN or infinite"):
        bad_y = y.copy()
        bad_y[2, 2] = np.inf
        smooth_basis(tt, bad_y, basis)
    with pytest.raises(ValueError, match="basis is defined on"):
        smooth_basis(tt * 2, y, basis)
    with pytest.raises(ValueError, match="a vector, a matrix"):
        smooth_basis(tt[:, :, None, None], y, basis)
