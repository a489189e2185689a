"""Each claim of docs/skfda_to_r.md (scikit-fda's FPCA/smoothing vs R's pca.fd/smooth.basis), measured."""

import numpy as np
import pytest
from scipy.integrate import simpson
from skfda import FDataGrid
from skfda.misc.operators import LinearDifferentialOperator
from skfda.misc.regularization import L2Regularization
from skfda.preprocessing.dim_reduction import FPCA
from skfda.preprocessing.smoothing import BasisSmoother
from skfda.preprocessing.smoothing.validation import LinearSmootherGeneralizedCVScorer
from skfda.representation.basis import BSplineBasis, FDataBasis, FourierBasis

from mocapfda.rfda import (
    basis_matrix,
    eval_penalty,
    fdpar,
    harmonic_acceleration,
    pca_fd,
    smooth_basis,
)

N = 30


def _fd(basis, seed=0):
    rng = np.random.default_rng(seed)
    k = basis.n_basis
    return FDataBasis(basis, rng.normal(size=(N, k)) / (1 + np.arange(k)) + 0.5)


BASES = [BSplineBasis((0, 1), 9), FourierBasis((0, 1), 7)]
IDS = ["bspline", "fourier"]


@pytest.mark.parametrize("basis", BASES, ids=IDS)
def test_explained_variance_times_n_minus_1_over_n_is_values(basis):
    fd = _fd(basis)
    sk = FPCA(n_components=3).fit(fd)
    ours = pca_fd(fd, nharm=3)
    np.testing.assert_allclose(sk.explained_variance_ * (N - 1) / N, ours.values[:3], rtol=1e-10)
    np.testing.assert_allclose(sk.explained_variance_ratio_, ours.varprop, rtol=1e-10)


@pytest.mark.parametrize("basis", BASES, ids=IDS)
def test_sign_conventions(basis):
    fd = _fd(basis, seed=1)
    sk = FPCA(n_components=4).fit(fd)
    ours = pca_fd(fd, nharm=4)
    upper = np.linalg.cholesky(eval_penalty(basis, 0)).T  # G = M'M
    u_sk = upper @ sk.components_.coefficients.T  # Cholesky coordinates
    # scikit-learn's svd_flip: the largest-|.| entry of each component is positive
    idx = np.abs(u_sk).argmax(axis=0)
    assert np.all(u_sk[idx, np.arange(4)] > 0)
    # R's rule (entries sum to >= 0) applied to scikit-fda's components gives ours
    flip = np.where(u_sk.sum(axis=0) < 0, -1.0, 1.0)
    np.testing.assert_allclose(sk.components_.coefficients * flip[:, None], ours.harmonics.coefficients, atol=1e-10)
    np.testing.assert_allclose(sk.transform(fd) * flip, ours.scores, atol=1e-10)


def test_the_two_sign_rules_do_disagree_on_some_data():
    basis = BSplineBasis((0, 1), 9)
    fd = _fd(basis, seed=0)
    sk = FPCA(n_components=3).fit(fd)
    ours = pca_fd(fd, nharm=3)
    signs = np.sign((sk.components_.coefficients * ours.harmonics.coefficients).sum(axis=1))
    assert np.any(signs < 0) and np.any(signs > 0)


def test_centering_false_is_not_rs_centerfns_false():
    basis = BSplineBasis((0, 1), 9)
    fd = _fd(basis, seed=2)
    sk = FPCA(n_components=3, centering=False).fit(fd)
    centred = pca_fd(fd, nharm=3)
    uncentred = pca_fd(fd, nharm=3, centerfns=False)
    # scikit-learn's PCA re-centres whatever FPCA passes it: still the centred eigenvalues
    np.testing.assert_allclose(sk.explained_variance_ * (N - 1) / N, centred.values[:3], rtol=1e-10)
    assert uncentred.values[0] > 2 * centred.values[0]  # R's second moment is another thing


def test_grid_path_uses_simpson_weights():
    basis = BSplineBasis((0, 1), 9)
    fd = _fd(basis, seed=3)
    t = np.linspace(0, 1, 101)
    values = fd(t)[:, :, 0]
    sk = FPCA(n_components=3).fit(FDataGrid(values, t))
    w = simpson(np.eye(t.size), x=t)
    centred = values - values.mean(axis=0)
    simpson_values = np.linalg.svd(centred * np.sqrt(w) / np.sqrt(N), compute_uv=False)[:3] ** 2
    np.testing.assert_allclose(sk.explained_variance_ * (N - 1) / N, simpson_values, rtol=1e-10)
    # ... which differs from the exact integrals of pca_fd by the quadrature error
    rel = np.abs(sk.explained_variance_ * (N - 1) / N / pca_fd(fd, 3).values[:3] - 1)
    assert 1e-7 < rel.max() < 1e-3


@pytest.mark.parametrize(
    "basis, op",
    [(BSplineBasis((0, 1), 15), LinearDifferentialOperator(2)), (FourierBasis((0, 1), 11), harmonic_acceleration(1.0))],
)
def test_basis_smoother_equals_exact_smooth_basis(basis, op):
    t = np.linspace(0, 1, 41)
    y = np.sin(2 * np.pi * t)[:, None] * [1.0, 2.0] + np.random.default_rng(4).normal(0, 0.2, (41, 2))
    lam = 1e-5
    sk = BasisSmoother(basis, smoothing_parameter=lam, regularization=L2Regularization(op), return_basis=True)
    fitted = sk.fit_transform(FDataGrid(y.T, t))
    ours = smooth_basis(t, y, fdpar(basis, op, lam))
    np.testing.assert_allclose(fitted.coefficients, ours.fd.coefficients, atol=1e-12)


def test_gcv_scorer_is_not_rs_gcv():
    t = np.linspace(0, 1, 41)
    y = np.sin(2 * np.pi * t)[:, None] * [1.0, 1.5, 0.7] + np.random.default_rng(5).normal(0, 0.2, (41, 3))
    basis, lam = BSplineBasis((0, 1), 15), 1e-5
    smoother = BasisSmoother(
        basis, smoothing_parameter=lam, regularization=L2Regularization(LinearDifferentialOperator(2))
    )
    grid = FDataGrid(y.T, t)
    smoother.fit(grid)
    score = LinearSmootherGeneralizedCVScorer()(smoother, grid, grid)
    ours = smooth_basis(t, y, fdpar(basis, 2, lam))
    hat = basis_matrix(basis, t) @ ours.y2cmap
    h = np.diag(hat)
    resid = y - hat @ y
    n = t.size
    # R: per curve mean(r^2) / (1 - df/n)^2, with df = trace(hat)
    np.testing.assert_allclose(ours.gcv, (resid**2).mean(axis=0) / (1 - h.sum() / n) ** 2, rtol=1e-10)
    # scikit-fda: minus the mean of leave-one-out residuals squared, times the GCV factor
    assert score == pytest.approx(-np.mean((resid / (1 - h)[:, None]) ** 2) / (1 - h.mean()) ** 2, rel=1e-10)
    ratio = -score / ours.gcv.mean()
    assert ratio > 1.5  # the residuals are inflated twice: not R's GCV
