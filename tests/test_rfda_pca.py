"""pca_fd invariants, against brute-force fine-grid eigen-decompositions done in the test."""

import numpy as np
import pytest
from scipy.integrate import simpson
from skfda.representation.basis import (
    BSplineBasis,
    FDataBasis,
    FourierBasis,
    VectorValuedBasis,
)

from mocapfda.rfda import (
    coefs_to_r,
    fd_from_r,
    fdpar,
    harmonic_acceleration,
    pca_fd,
    varmx_pca_fd,
)

X = np.linspace(0.0, 1.0, 2001)
W = simpson(np.eye(X.size), x=X)  # quadrature weights on the fine grid


def _values(fd, deriv=0):
    """Curves on the fine grid by scikit-fda, (n_samples, n_points[, nvar])."""
    f = fd.derivative(order=deriv) if deriv else fd
    v = f(X)
    return v[:, :, 0] if v.shape[2] == 1 else v


def _fd(basis, n=40, seed=0, nvar=None):
    rng = np.random.default_rng(seed)
    k = basis.n_basis
    scale = 1.0 / (1.0 + np.arange(k))  # decaying spectrum: distinct eigenvalues
    if nvar is None:
        return FDataBasis(basis, rng.normal(size=(n, k)) * scale + 0.5)
    return fd_from_r(basis, rng.normal(size=(k, n, nvar)) * scale[:, None, None] + 0.5)


def _grid_pca(values):
    """Eigenvalues of the covariance operator discretised with Simpson weights (brute force)."""
    sw = np.sqrt(W)
    mat = (values * sw) if values.ndim == 2 else (values * sw[None, :, None]).reshape(values.shape[0], -1)
    # nonzero eigenvalues of mat'mat / N are the squared singular values of mat / sqrt(N)
    return np.linalg.svd(mat / np.sqrt(values.shape[0]), compute_uv=False) ** 2


BASES = [FourierBasis((0, 1), 7), BSplineBasis((0, 1), 9)]


@pytest.mark.parametrize("basis", BASES, ids=["fourier", "bspline"])
def test_eigenvalues_match_brute_force_grid_pca(basis):
    fd = _fd(basis)
    pca = pca_fd(fd, nharm=3)
    values = _values(fd)
    ref = _grid_pca(values - values.mean(axis=0))
    np.testing.assert_allclose(pca.values[:5], ref[:5], rtol=1e-8)
    # eigenfunctions agree with the grid's up to sign
    centred = values - values.mean(axis=0)
    harm = _values(pca.harmonics)
    for h, lam in zip(harm, pca.values[:3]):
        applied = centred.T @ (centred @ (W * h)) / len(centred)  # covariance operator on h
        np.testing.assert_allclose(applied / lam, h, atol=1e-7 * np.abs(h).max())


@pytest.mark.parametrize("basis", BASES, ids=["fourier", "bspline"])
@pytest.mark.parametrize("lam", [0.0, 1e-4])
def test_harmonics_orthonormal_in_the_metric_and_signs(basis, lam):
    par = fdpar(basis, lambda_=lam)
    pca = pca_fd(_fd(basis), nharm=4, harmfdpar=par)
    h = _values(pca.harmonics)
    metric = (h * W) @ h.T
    if lam:
        weights = np.asarray(par.lfd.weights, float)
        lh = sum(w * _values(pca.harmonics, d) for d, w in enumerate(weights) if w)
        metric = metric + lam * (lh * W) @ lh.T
    np.testing.assert_allclose(metric, np.eye(4), atol=1e-7)
    # R's sign rule: in Cholesky coordinates (G = M'M) each eigenvector sums to >= 0
    phi = FDataBasis(basis, np.eye(basis.n_basis))
    pv = _values(phi)
    gram = (pv * W) @ pv.T
    if lam:
        lp = sum(w * _values(phi, d) for d, w in enumerate(weights) if w)
        gram = gram + lam * (lp * W) @ lp.T
    m_upper = np.linalg.cholesky(gram).T
    u = m_upper @ pca.harmonics.coefficients.T
    assert np.all(u.sum(axis=0) >= 0)


@pytest.mark.parametrize("basis", BASES, ids=["fourier", "bspline"])
def test_scores_mean_square_is_values_and_full_reconstruction(basis):
    fd = _fd(basis, seed=2)
    k = basis.n_basis
    pca = pca_fd(fd, nharm=k)
    np.testing.assert_allclose((pca.scores**2).mean(axis=0), pca.values, rtol=1e-9, atol=1e-14)
    np.testing.assert_allclose(pca.scores.mean(axis=0), 0.0, atol=1e-12)
    # every component together gives back the centred curves
    centred = fd.coefficients - fd.coefficients.mean(axis=0)
    np.testing.assert_allclose(pca.scores @ pca.harmonics.coefficients, centred, atol=1e-10)
    np.testing.assert_allclose(pca.meanfd.coefficients, fd.coefficients.mean(axis=0, keepdims=True))
    np.testing.assert_allclose(pca.varprop, pca.values[:k] / pca.values.sum())


def test_uncentred_is_the_second_moment_like_r():
    basis = BSplineBasis((0, 1), 8)
    fd = _fd(basis, seed=3)
    pca = pca_fd(fd, nharm=2, centerfns=False)
    np.testing.assert_allclose(pca.values[:4], _grid_pca(_values(fd))[:4], rtol=1e-8)
    np.testing.assert_allclose((pca.scores**2).mean(axis=0), pca.values[:2], rtol=1e-9)
    assert abs(pca.scores[:, 0].mean()) > 0.1  # not centred
    np.testing.assert_allclose(pca.meanfd.coefficients, fd.coefficients.mean(axis=0, keepdims=True))


def test_several_variables():
    basis = FourierBasis((0, 1), 7)
    fd = _fd(basis, n=30, seed=4, nvar=2)
    pca = pca_fd(fd, nharm=3)
    assert isinstance(pca.harmonics.basis, VectorValuedBasis)
    assert pca.scores.shape == (30, 3, 2) and pca.values.shape == (14,)
    values = _values(fd)
    np.testing.assert_allclose(pca.values[:6], _grid_pca(values - values.mean(axis=0))[:6], rtol=1e-8)
    total = pca.scores.sum(axis=2)  # R's harmscr summed over variables: the score
    np.testing.assert_allclose((total**2).mean(axis=0), pca.values[:3], rtol=1e-9)
    h = _values(pca.harmonics)  # (nharm, points, nvar)
    metric = np.einsum("ipv,p,jpv->ij", h, W, h)
    np.testing.assert_allclose(metric, np.eye(3), atol=1e-8)


def test_harmonic_basis_may_differ_from_data_basis_with_several_variables():
    data_basis = FourierBasis((0, 1), 5)
    fd = _fd(data_basis, n=25, seed=5, nvar=2)
    hbasis = BSplineBasis((0, 1), 12)
    pca = pca_fd(fd, nharm=2, harmfdpar=fdpar(hbasis))
    assert coefs_to_r(pca.harmonics).shape == (12, 2, 2)
    h = _values(pca.harmonics)
    np.testing.assert_allclose(np.einsum("ipv,p,jpv->ij", h, W, h), np.eye(2), atol=1e-8)
    np.testing.assert_allclose((pca.scores.sum(axis=2) ** 2).mean(axis=0), pca.values[:2], rtol=1e-9)
    # the 12 cubic B-splines nearly reproduce the 5 Fourier functions: close to the data-basis PCA
    ref = pca_fd(fd, nharm=2)
    np.testing.assert_allclose(pca.values[:2], ref.values[:2], rtol=1e-3)


def test_varimax_rotation():
    fd = _fd(FourierBasis((0, 1), 9), seed=6)
    pca = pca_fd(fd, nharm=3)
    rot = varmx_pca_fd(pca)
    np.testing.assert_allclose(rot.rotmat @ rot.rotmat.T, np.eye(3), atol=1e-6)
    np.testing.assert_allclose(rot.scores, pca.scores @ rot.rotmat, atol=1e-12)
    np.testing.assert_allclose(rot.harmonics.coefficients, rot.rotmat.T @ pca.harmonics.coefficients, atol=1e-12)
    np.testing.assert_allclose(rot.values, (rot.scores**2).mean(axis=0))
    assert rot.values.sum() == pytest.approx(pca.values[:3].sum(), rel=1e-6)
    assert rot.varprop.sum() == pytest.approx(pca.varprop.sum(), rel=1e-12)

    def criterion(h):
        return np.var(h**2, axis=1, ddof=1).sum()

    x = np.linspace(0, 1, 501)
    before = pca.harmonics(x)[:, :, 0]
    after = rot.harmonics(x)[:, :, 0]
    assert criterion(after) > criterion(before)
    with pytest.raises(TypeError, match="PcaFd"):
        varmx_pca_fd(fd)
    with pytest.raises(ValueError, match="nx"):
        varmx_pca_fd(pca, nx=1)


def test_errors():
    basis = FourierBasis((0, 1), 5)
    fd = _fd(basis)
    with pytest.raises(ValueError, match="without replications"):
        pca_fd(fd[:1])
    with pytest.raises(ValueError, match="nharm must be an integer between 1 and 5"):
        pca_fd(fd, nharm=6)
    with pytest.raises(ValueError, match="nharm"):
        pca_fd(fd, nharm=0)
    with pytest.raises(TypeError, match="harmfdpar"):
        pca_fd(fd, harmfdpar="fourier")
    with pytest.raises(TypeError, match="centerfns"):
        pca_fd(fd, centerfns="yes")
    with pytest.raises(ValueError, match="inprod must be"):
        pca_fd(fd, inprod="R")
    with pytest.raises(TypeError, match="FDataBasis"):
        pca_fd(np.ones((3, 5)))
    coefs = np.array(fd.coefficients, dtype=float)
    coefs[2, 1], coefs[4, 0] = np.nan, np.inf
    with pytest.raises(ValueError, match=r"NaN or infinite coefficients in curve\(s\) \[2, 4\]"):
        pca_fd(FDataBasis(basis, coefs))


def test_seeded_data_give_identical_results():
    basis = BSplineBasis((0, 1), 7)
    a = pca_fd(_fd(basis, seed=9), 2, fdpar(basis, lambda_=1e-3))
    b = pca_fd(_fd(basis, seed=9), 2, fdpar(basis, lambda_=1e-3))
    np.testing.assert_array_equal(a.scores, b.scores)
    assert harmonic_acceleration(1.0) is not None
