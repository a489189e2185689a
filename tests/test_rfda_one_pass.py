"""The one-pass smooth_basis / pca_fd against a plain reference path computed here.

The reference is the textbook computation the fast path replaced: the basis
matrix, the normal equations solved for all curves at once, explicit
residuals, explicitly centred coefficients, the eigenproblem written out.
Blocks, threads and the banded B-spline products must change nothing beyond
rounding (1e-12); SSE and GCV come from the expanded square where its error
estimate allows (a few ``eps ||y||^2 / SSE``), else from explicit residuals.
"""

import numpy as np
import pytest
import scipy.linalg
from skfda.representation.basis import BSplineBasis, FourierBasis

from mocapfda.rfda import _pca, _smooth, basis_matrix, coefs_to_r, eval_penalty, fdpar, inprod, pca_fd, smooth_basis

T = np.linspace(0.0, 1.0, 101)


def _curves(n, seed=0, level=60.0):
    """Joint-angle-like cycles: a large mean level, smooth modes, noise (R layout)."""
    rng = np.random.default_rng(seed)
    modes = np.stack([np.sin(2 * np.pi * T), np.cos(4 * np.pi * T), T**2])
    return (
        level
        + 20 * np.sin(2 * np.pi * T)[:, None]
        + modes.T @ rng.normal(0, 3, (3, n))
        + rng.normal(0, 0.5, (T.size, n))
    )


def _reference_smooth(y, basis, lam, lfd, w=None):
    phi = basis_matrix(basis, T)
    wmat = np.eye(T.size) if w is None else (np.diag(w) if w.ndim == 1 else w)
    bmat = phi.T @ wmat @ phi + (lam * eval_penalty(basis, lfd) if lam > 0 else 0.0)
    y2cmap = np.linalg.solve(bmat, phi.T @ wmat)
    coef = y2cmap @ y
    sse = ((y - phi @ coef) ** 2).sum(axis=0)
    df = np.trace(y2cmap @ phi)
    return coef, sse, df, y2cmap


def _reference_pca(coef, basis, nharm, centred=True):
    c = coef.T  # (N, K)
    mean = c.mean(axis=0)
    cc = c - mean if centred else c
    gram = inprod(basis, basis)
    m = scipy.linalg.cholesky((gram + gram.T) / 2, lower=False)
    minv = np.linalg.inv(m)
    vmat = minv.T @ gram @ (cc.T @ cc / c.shape[0]) @ gram @ minv
    vals, vecs = np.linalg.eigh((vmat + vmat.T) / 2)
    vals, vecs = vals[::-1], vecs[:, ::-1][:, :nharm]
    vecs = vecs * np.where(vecs.sum(axis=0) < 0, -1.0, 1.0)
    harm = minv @ vecs  # (K, nharm)
    scores = cc @ gram @ harm
    return vals, harm, scores, mean


def _close(actual, expected, tol=1e-12):
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(np.asarray(actual) - expected)) <= tol * scale, np.max(np.abs(actual - expected)) / scale


CASES = [
    (FourierBasis((0, 1), 21), 1e-8),
    (BSplineBasis((0, 1), 30), 1e-4),
    (BSplineBasis((0, 1), 12), 0.0),
]


@pytest.mark.parametrize("basis, lam", CASES)
@pytest.mark.parametrize("threads", ["1", "2"])
def test_blocked_threaded_pass_matches_the_reference(basis, lam, threads, monkeypatch):
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", threads)
    monkeypatch.setattr(_smooth, "_BLOCK", 256)  # many blocks (and an uneven last one) on small data
    monkeypatch.setattr(_pca, "_ROWS", 300)
    y = _curves(5 * 256 + 37, seed=1)
    par = fdpar(basis, lambda_=lam)
    fit = smooth_basis(T, y, par)
    coef, sse, df, y2cmap = _reference_smooth(y, basis, lam, par.lfd)
    _close(coefs_to_r(fit.fd), coef)
    _close(fit.y2cmap, y2cmap)
    assert fit.df == pytest.approx(df, rel=1e-12)
    n = T.size
    # the expanded square's own bound, curve by curve: tens of eps ||y||^2 / SSE
    bound = 50 * np.finfo(float).eps * (y**2).sum(axis=0) / sse
    assert np.all(np.abs(fit.gcv / (sse / n / ((n - df) / n) ** 2) - 1) <= bound)
    assert bound.max() < 1e-9 and fit.sse == pytest.approx(sse.sum(), rel=bound.max())
    for centred in (True, False):
        pca = pca_fd(fit.fd, nharm=4, centerfns=centred)
        vals, harm, scores, mean = _reference_pca(coef, basis, 4, centred)
        _close(pca.values[:4], vals[:4])
        _close(coefs_to_r(pca.harmonics), harm, 1e-10)  # eigenvectors: conditioned by the eigen-gaps
        _close(pca.scores, scores, 1e-10)
        _close(coefs_to_r(pca.meanfd)[:, 0], mean)


def test_banded_products_equal_the_dense_matmul(monkeypatch):
    basis = BSplineBasis((0, 1), 30)
    y = _curves(700, seed=2)
    w = np.random.default_rng(3).uniform(0.5, 2.0, T.size)
    system = _smooth._SmoothSystem(T, fdpar(basis, lambda_=1e-4), None, "exact")
    product = system.left("phi")
    assert product.banded  # cubic B-splines: 4 functions per point
    _close(product(y), system.phi.T @ y, 1e-14)
    assert not _smooth._LeftProduct(basis_matrix(FourierBasis((0, 1), 21), T).T).banded
    banded = smooth_basis(T, y, fdpar(basis, lambda_=1e-4), wtvec=w)
    monkeypatch.setattr(_smooth, "_BAND_PAYS", 0.0)
    dense = smooth_basis(T, y, fdpar(basis, lambda_=1e-4), wtvec=w)
    _close(banded.fd.coefficients, dense.fd.coefficients, 1e-13)
    np.testing.assert_allclose(banded.gcv, dense.gcv, rtol=1e-10)  # the expanded square: see above


def test_shifted_one_pass_moments_do_not_cancel():
    """A mean 1e6 times the spread: C'C/N - mm' would lose every digit; the shifted pass keeps them."""
    rng = np.random.default_rng(4)
    coef = 1e3 + rng.normal(0, 1e-3, (9000, 7))
    mean, second = _pca._moments(coef, True)
    centred = coef - coef.mean(axis=0)
    _close(second, centred.T @ centred / coef.shape[0], 1e-12)
    _close(mean, coef.mean(axis=0), 1e-14)
    naive = coef.T @ coef / coef.shape[0] - np.outer(coef.mean(axis=0), coef.mean(axis=0))
    assert np.max(np.abs(naive - second)) > 1e-3 * np.max(np.abs(second))  # the cancellation is real here


def test_remembered_matrices_are_fresh_copies_and_equal_recomputed_ones():
    from mocapfda.rfda import _memo
    from mocapfda.rfda._integrals import gram, penalty

    basis = BSplineBasis((0, 1), 9)
    first = _memo.penalty_memo(basis, 2, "exact")
    first[:] = 0.0  # the caller's copy
    again = _memo.penalty_memo(BSplineBasis((0, 1), 9), 2, "exact")
    np.testing.assert_array_equal(again, penalty(basis, 2))
    np.testing.assert_array_equal(
        _memo.gram_memo(basis, FourierBasis((0, 1), 5), "exact"), gram(basis, FourierBasis((0, 1), 5))
    )
    # another operator, another basis: other matrices
    assert not np.array_equal(_memo.penalty_memo(basis, 1, "exact"), again)
    assert _memo.penalty_memo(BSplineBasis((0, 1), 10), 2, "exact").shape == (10, 10)


@pytest.mark.parametrize("threads", ["1", "2"])
@pytest.mark.parametrize("centred", [True, False])
def test_blocked_scores_of_several_variables_match_the_plain_product(threads, centred, monkeypatch):
    """Scores in blocks on the pool (an uneven last block) equal (C_v - m_v) J h_v per variable."""
    from mocapfda.rfda import fd_from_r

    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", threads)
    monkeypatch.setattr(_pca, "_ROWS", 300)
    basis = BSplineBasis((0, 1), 12)
    coef = np.stack([_curves(1337, seed=5)[::9][:12], _curves(1337, seed=6)[::9][:12]], axis=2)  # (12, N, 2)
    pca = pca_fd(fd_from_r(basis, coef), nharm=3, centerfns=centred)
    gram = inprod(basis, basis)
    harm = coefs_to_r(pca.harmonics)  # (12, 3, 2)
    for v in range(2):
        c = coef[:, :, v].T
        cc = c - c.mean(axis=0) if centred else c
        _close(pca.scores[:, :, v], cc @ gram @ harm[:, :, v], 1e-12)


def test_blas_single_threaded_nests_and_restores_the_thread_counts():
    from threadpoolctl import threadpool_info

    from mocapfda._parallel import blas_single_threaded

    def counts():
        return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]

    before = counts()
    with blas_single_threaded():
        assert set(counts()) == {1}
        with blas_single_threaded():
            assert set(counts()) == {1}
        assert set(counts()) == {1}  # the inner block restores what it found: one thread
        with blas_single_threaded(active=False):
            assert set(counts()) == {1}
    assert counts() == before


@pytest.mark.parametrize("basis, lam", CASES[:2])
def test_coefficients_laid_out_k_by_curves_give_the_same_pca_as_row_major(basis, lam, monkeypatch):
    """smooth_basis writes its coefficients K x curves (Fortran order); pca_fd reads either layout alike."""
    from skfda.representation.basis import FDataBasis

    monkeypatch.setattr(_smooth, "_BLOCK", 256)
    monkeypatch.setattr(_pca, "_ROWS", 300)
    fit = smooth_basis(T, _curves(3 * 256 + 11, seed=7), fdpar(basis, lambda_=lam))
    coefs = fit.fd.coefficients
    assert coefs.flags.f_contiguous and not coefs.flags.c_contiguous
    rows = FDataBasis(basis, np.ascontiguousarray(coefs))
    for centred in (True, False):
        a, b = pca_fd(fit.fd, nharm=3, centerfns=centred), pca_fd(rows, nharm=3, centerfns=centred)
        _close(a.values, b.values, 1e-13)
        _close(a.scores, b.scores, 1e-12)
        _close(a.harmonics.coefficients, b.harmonics.coefficients, 1e-11)
