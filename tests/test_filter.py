"""Tests for mocapfda.filter.FPCAFilter.

Expected values come from independent computations: an SVD of the sampled
curves (on a periodic grid where a full Fourier basis interpolates exactly and
the discrete inner product is 1/m times the L2 one), numerical quadrature for
orthonormality, and curves with a designed covariance structure.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from skfda import FDataBasis, FDataGrid
from skfda.representation.basis import (
    BSplineBasis,
    FourierBasis,
    MonomialBasis,
    VectorValuedBasis,
)
from sklearn.base import clone
from sklearn.exceptions import NotFittedError

from mocapfda import rfda
from mocapfda.filter import FPCAFilter, default_n_basis
from mocapfda.metrics import between_session_variance, rmse

# --------------------------------------------------------------------------- data


def periodic_grid(m: int) -> np.ndarray:
    """m equispaced points on [0, 1) (the period), so Fourier with m functions interpolates."""
    return np.arange(m) / m


def fourier(n_basis: int) -> FourierBasis:
    """Fourier basis on the period [0, 1) of :func:`periodic_grid` (the filter's default is B-splines)."""
    return FourierBasis(domain_range=(0, 1), n_basis=n_basis)


def smooth_sessions(seed: int, n: int, m: int, n_vars: int = 1, n_freq: int = 4) -> FDataGrid:
    """Sessions: a shared mean shape plus random low-frequency deviations, per variable."""
    rng = np.random.default_rng(seed)
    t = periodic_grid(m)
    k = np.arange(1, n_freq + 1)
    mean = 10 * np.cos(2 * np.pi * t)[None, :, None] + np.arange(n_vars)[None, None, :]
    a = rng.normal(size=(n, n_freq, n_vars)) / k[None, :, None]
    b = rng.normal(size=(n, n_freq, n_vars)) / k[None, :, None]
    wave = np.einsum("nkv,kp->npv", a, np.sin(2 * np.pi * np.outer(k, t))) + np.einsum(
        "nkv,kp->npv", b, np.cos(2 * np.pi * np.outer(k, t))
    )
    values = mean + wave + 0.05 * rng.normal(size=(n, m, n_vars))  # white noise: some fit residual
    return FDataGrid(values, grid_points=t, domain_range=(0, 1))


def svd_filter(values: np.ndarray, n_keep: int, centred: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Brute-force PCA filter on sampled curves concatenated over variables.

    Returns the rank-``n_keep`` reconstruction (n, m, n_vars), the squared
    singular values, and the right singular vectors (rows).
    """
    n, m, v = values.shape
    flat = values.reshape(n, m * v) if v == 1 else np.concatenate([values[:, :, j] for j in range(v)], axis=1)
    mean = flat.mean(axis=0) if centred else np.zeros(m * v)
    u, s, vt = np.linalg.svd(flat - mean, full_matrices=False)
    recon_flat = mean + (u[:, :n_keep] * s[:n_keep]) @ vt[:n_keep]
    recon = np.stack([recon_flat[:, j * m : (j + 1) * m] for j in range(v)], axis=2)
    return recon, s**2, vt


# --------------------------------------------------------------------------- identity


@pytest.mark.parametrize("centering", [True, False])
@pytest.mark.parametrize(("n", "n_basis", "n_vars"), [(8, None, 1), (12, 5, 1), (6, None, 3), (9, 3, 2)])
def test_keeping_every_mode_returns_grid_input(centering: bool, n: int, n_basis: int | None, n_vars: int) -> None:
    X = smooth_sessions(1, n, 40, n_vars)
    K = default_n_basis(40) if n_basis is None else n_basis
    expected_available = min(K * n_vars, n - 1 if centering else n)
    filt = FPCAFilter(n_components=expected_available, centering=centering, n_basis=n_basis).fit(X)
    assert filt.n_available_ == expected_available
    Y = filt.transform(X)
    assert isinstance(Y, FDataGrid)
    np.testing.assert_array_equal(Y.grid_points[0], X.grid_points[0])
    np.testing.assert_allclose(Y.data_matrix, X.data_matrix, rtol=0, atol=1e-10)
    # the check is not vacuous: dropping one mode changes the curves
    fewer = (
        FPCAFilter(n_components=expected_available - 1, centering=centering, n_basis=n_basis)
        if expected_available > 1
        else None
    )
    if fewer is not None:
        assert np.max(np.abs(fewer.fit_transform(X).data_matrix - X.data_matrix)) > 1e-3


@pytest.mark.parametrize("centering", [True, False])
@pytest.mark.parametrize("n_vars", [1, 2])
def test_keeping_every_mode_returns_basis_input(centering: bool, n_vars: int) -> None:
    # B-splines are not orthonormal, so this also checks that the L2 Gram matrix is used.
    rng = np.random.default_rng(2)
    scalar = BSplineBasis(domain_range=(0, 2), n_basis=9, order=4)
    basis = scalar if n_vars == 1 else VectorValuedBasis([scalar] * n_vars)
    X = FDataBasis(basis, rng.normal(size=(7, 9 * n_vars)), sample_names=[f"s{i}" for i in range(7)])
    available = min(9 * n_vars, 6 if centering else 7)
    filt = FPCAFilter(n_components=available, centering=centering).fit(X)
    Y = filt.transform(X)
    assert isinstance(Y, FDataBasis)
    assert Y.basis == X.basis
    assert Y.sample_names == X.sample_names
    np.testing.assert_allclose(Y.coefficients, X.coefficients, rtol=0, atol=1e-10)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    n=st.integers(2, 9),
    m=st.integers(4, 30),
    n_vars=st.integers(1, 3),
    centering=st.booleans(),
    seed=st.integers(0, 2**16),
)
def test_identity_property(n: int, m: int, n_vars: int, centering: bool, seed: int) -> None:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0, m)
    X = FDataGrid(rng.normal(size=(n, m, n_vars)), grid_points=t)
    K = default_n_basis(m)
    available = min(K * n_vars, n - 1 if centering else n)
    filt = FPCAFilter(n_components=available, centering=centering).fit(X)
    assert filt.n_available_ == available
    np.testing.assert_allclose(filt.transform(X).data_matrix, X.data_matrix, rtol=0, atol=1e-10)


# --------------------------------------------------------------------------- against an SVD


@pytest.mark.parametrize("centering", [True, False])
@pytest.mark.parametrize("n_vars", [1, 3])
def test_matches_svd_of_concatenated_samples(centering: bool, n_vars: int) -> None:
    # m odd and K = m: the Fourier fit interpolates, so the filter is exactly a
    # PCA of the sampled curves with variables concatenated (multivariate
    # f-PCA = PCA on the concatenation).
    m, n, n_keep = 15, 10, 2
    X = smooth_sessions(3, n, m, n_vars)
    filt = FPCAFilter(n_components=n_keep, centering=centering, basis=fourier(m)).fit(X)
    recon, s2, _ = svd_filter(X.data_matrix, n_keep, centering)
    np.testing.assert_allclose(filt.transform(X).data_matrix, recon, rtol=0, atol=1e-9)
    # eigenvalues: (1/N) sum of squared L2 scores; L2 = (1/m) * discrete inner product
    np.testing.assert_allclose(filt.explained_variance_, s2[:n_keep] / (n * m), rtol=1e-9)
    np.testing.assert_allclose(filt.explained_variance_ratio_, s2[:n_keep] / s2.sum(), rtol=1e-9)
    np.testing.assert_allclose(np.sort(filt.pca_.values)[::-1][: s2.size], s2 / (n * m), rtol=1e-8, atol=1e-12)


def test_new_curves_are_projected_on_fitted_modes() -> None:
    m, n_keep = 15, 2
    train = smooth_sessions(4, 10, m)
    new = smooth_sessions(5, 3, m)
    filt = FPCAFilter(n_components=n_keep, basis=fourier(m)).fit(train)
    flat = train.data_matrix[:, :, 0]
    mean = flat.mean(axis=0)
    _, _, vt = np.linalg.svd(flat - mean, full_matrices=False)
    proj = vt[:n_keep].T @ vt[:n_keep]
    expected = mean + (new.data_matrix[:, :, 0] - mean) @ proj
    np.testing.assert_allclose(filt.transform(new).data_matrix[:, :, 0], expected, rtol=0, atol=1e-9)
    # scores in L2 units: discrete scores / sqrt(m), up to the sign of each mode
    discrete = (new.data_matrix[:, :, 0] - mean) @ vt[:n_keep].T / np.sqrt(m)
    np.testing.assert_allclose(np.abs(filt.project(new)), np.abs(discrete), rtol=0, atol=1e-9)


# --------------------------------------------------------------------------- filtering works


def test_filter_reduces_between_session_spread_of_placement_noise() -> None:
    # truth: mean shape + a_i * one mode; sessions add small smooth "placement" deviations
    rng = np.random.default_rng(6)
    n, m = 12, 60
    t = np.linspace(0, 1, m)
    mode = np.sqrt(2) * np.cos(2 * np.pi * t)
    truth = 30 * np.sin(2 * np.pi * t) + 8 * rng.normal(size=(n, 1)) * mode
    placement = 0.8 * (
        rng.normal(size=(n, 1)) * np.sin(6 * np.pi * t) + rng.normal(size=(n, 1)) * np.cos(8 * np.pi * t)
    )
    observed = truth + placement + 0.01 * rng.normal(size=(n, m))
    X = FDataGrid(observed, grid_points=t, domain_range=(0, 1))
    Y = FPCAFilter(n_components=1).fit_transform(X).data_matrix[:, :, 0]
    before = rmse(observed, truth)
    after = rmse(Y, truth)
    assert after < 0.5 * before
    # the spread left is the true mode's spread, not the placement noise ...
    assert between_session_variance(Y) == pytest.approx(between_session_variance(truth), rel=0.05)
    # ... which shrinks by more than 90% (what remains is the mode estimate's
    # tilt towards the noise from only 12 sessions, and their mean error,
    # which no between-session method can see)
    assert between_session_variance(Y - truth) < 0.1 * between_session_variance(observed - truth)


def test_keep_residual_false_returns_basis_fit() -> None:
    X = smooth_sessions(7, 8, 30)
    K = 7
    filt = FPCAFilter(n_components=7, basis=fourier(K), keep_residual=False).fit(X)
    t = X.grid_points[0]
    # independent least squares on an explicit orthonormal Fourier design
    cols = [np.ones_like(t)]
    for k in range(1, (K - 1) // 2 + 1):
        cols += [np.sqrt(2) * np.sin(2 * np.pi * k * t), np.sqrt(2) * np.cos(2 * np.pi * k * t)]
    design = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(design, X.data_matrix[:, :, 0].T, rcond=None)
    np.testing.assert_allclose(filt.transform(X).data_matrix[:, :, 0], (design @ coef).T, rtol=0, atol=1e-9)
    assert np.max(np.abs(filt.transform(X).data_matrix - X.data_matrix)) > 1e-3


# --------------------------------------------------------------------------- choosing L


def designed_basis_data(variances: list[float], n: int = 10, K: int = 7, seed: int = 8) -> FDataBasis:
    """Centred coefficients whose covariance has eigenvalues ``variances`` (orthonormal basis)."""
    rng = np.random.default_rng(seed)
    r = len(variances)
    raw = rng.normal(size=(n, r))
    raw -= raw.mean(axis=0)
    u, _ = np.linalg.qr(raw)  # orthonormal columns, each orthogonal to the ones vector
    v, _ = np.linalg.qr(rng.normal(size=(K, r)))
    coef = (u * np.sqrt(np.asarray(variances) * n)) @ v.T + rng.normal(size=K)  # plus a common mean
    return FDataBasis(FourierBasis(domain_range=(0, 1), n_basis=K), coef)


@pytest.mark.parametrize(
    ("threshold", "expected_l"),
    [(0.5, 1), (0.6, 1), (0.61, 2), (0.85, 2), (0.851, 3), (0.95, 3), (0.951, 4), (0.999, 4)],
)
def test_variance_proportion_picks_smallest_l(threshold: float, expected_l: int) -> None:
    X = designed_basis_data([0.6, 0.25, 0.1, 0.05])
    filt = FPCAFilter(n_components=threshold).fit(X)
    assert filt.n_components_ == expected_l
    np.testing.assert_allclose(filt.explained_variance_ratio_, [0.6, 0.25, 0.1, 0.05][:expected_l], atol=1e-12)
    np.testing.assert_allclose(filt.explained_variance_, [0.6, 0.25, 0.1, 0.05][:expected_l], atol=1e-12)


# --------------------------------------------------------------------------- consistency with pca_fd


@pytest.mark.parametrize("n_vars", [1, 2])
def test_attributes_consistent_with_pca_fd(n_vars: int) -> None:
    X = smooth_sessions(9, 9, 33, n_vars)
    filt = FPCAFilter(n_components=3, basis=fourier(9)).fit(X)
    y = np.moveaxis(X.data_matrix, 0, 1)
    if n_vars == 1:
        y = y[..., 0]
    fd = rfda.smooth_basis(X.grid_points[0], y, rfda.fdpar(FourierBasis(domain_range=(0, 1), n_basis=9))).fd
    pca = rfda.pca_fd(fd, nharm=3)
    scores = np.asarray(pca.scores)
    scores = scores.sum(axis=2) if scores.ndim == 3 else scores
    np.testing.assert_allclose(filt.scores_, scores, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(filt.components_.coefficients, pca.harmonics.coefficients, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(filt.explained_variance_, np.asarray(pca.values)[:3], rtol=1e-12)
    np.testing.assert_allclose(filt.mean_.coefficients, pca.meanfd.coefficients, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(filt.project(X), filt.scores_, rtol=1e-9, atol=1e-9)
    assert filt.components_.n_samples == 3
    assert filt.basis_ == fd.basis


@pytest.mark.parametrize(
    "basis", [BSplineBasis(domain_range=(0, 2), n_basis=9, order=4), FourierBasis(domain_range=(0, 1), n_basis=7)]
)
@pytest.mark.parametrize("n_keep", [1, 3])
def test_basis_input_matches_scikit_fda_fpca(basis, n_keep: int) -> None:
    # scikit-fda's own FPCA (an independent implementation) on basis data:
    # reconstruction from L components is the same filter.
    from skfda.preprocessing.dim_reduction import FPCA

    rng = np.random.default_rng(22)
    X = FDataBasis(basis, rng.normal(size=(12, basis.n_basis)))
    ours = FPCAFilter(n_components=n_keep).fit(X)
    theirs = FPCA(n_components=n_keep).fit(X)
    np.testing.assert_allclose(
        ours.transform(X).coefficients, theirs.inverse_transform(theirs.transform(X)).coefficients, atol=1e-10
    )
    np.testing.assert_allclose(ours.explained_variance_ratio_, theirs.explained_variance_ratio_, atol=1e-12)
    # R divides by N, scikit-fda by N - 1
    np.testing.assert_allclose(ours.explained_variance_ * 12 / 11, theirs.explained_variance_, rtol=1e-10)


def test_components_orthonormal_by_quadrature() -> None:
    rng = np.random.default_rng(10)
    basis = BSplineBasis(domain_range=(0, 1), n_basis=8)
    X = FDataBasis(basis, rng.normal(size=(9, 8)))
    filt = FPCAFilter(n_components=4).fit(X)
    s = np.linspace(0, 1, 20001)
    h = filt.components_(s)[:, :, 0]
    gram = np.trapezoid(h[:, None, :] * h[None, :, :], s, axis=2)
    np.testing.assert_allclose(gram, np.eye(4), atol=1e-6)


def test_uncentred_mean_is_zero_and_centred_mean_is_sample_mean() -> None:
    X = smooth_sessions(11, 6, 21)
    unc = FPCAFilter(centering=False).fit(X)
    assert unc.mean_.n_samples == 1
    np.testing.assert_array_equal(unc.mean_.coefficients, 0.0)
    cen = FPCAFilter(basis=fourier(21)).fit(X)  # interpolating fit: mean of the fits = mean of the samples
    np.testing.assert_allclose(cen.mean_(X.grid_points[0])[0, :, 0], X.data_matrix[:, :, 0].mean(axis=0), atol=1e-10)


@pytest.mark.parametrize("n_vars", [1, 2])
def test_no_modes_keeps_the_mean_only(n_vars: int) -> None:
    """L = 0: every curve becomes the sessions' mean (plus its own basis-fit residual on grids)."""
    X = smooth_sessions(21, 7, 25, n_vars)
    filt = FPCAFilter(n_components=0, keep_residual=False).fit(X)
    assert filt.n_components_ == 0 and filt.scores_.shape == (7, 0) and filt.components_.n_samples == 0
    mean_values = filt.mean_(X.grid_points[0])
    np.testing.assert_allclose(
        filt.transform(X).data_matrix, np.broadcast_to(mean_values, X.data_matrix.shape), atol=1e-12
    )
    # with the residual kept, each curve moves by exactly its distance from the mean fit
    full = FPCAFilter(n_components=0).fit(X).transform(X).data_matrix
    fitted = FPCAFilter(n_components=filt.n_available_, keep_residual=False).fit(X).transform(X).data_matrix
    np.testing.assert_allclose(full - mean_values, X.data_matrix - fitted, atol=1e-10)
    assert np.max(between_session_variance(filt.transform(X))) < 1e-20


def test_reconstruct_curves_from_scores() -> None:
    X = smooth_sessions(12, 8, 25, 2)
    filt = FPCAFilter(n_components=2, keep_residual=False).fit(X)
    back = filt.reconstruct(filt.scores_)
    assert isinstance(back, FDataGrid)
    np.testing.assert_allclose(back.data_matrix, filt.transform(X).data_matrix, atol=1e-10)
    per_var = filt.reconstruct(np.asarray(filt.pca_.scores)[:, :2, :])
    np.testing.assert_allclose(per_var.data_matrix, back.data_matrix, atol=1e-12)
    zero = filt.reconstruct(np.zeros((1, 2)))
    np.testing.assert_allclose(zero.data_matrix, filt.mean_(X.grid_points[0]), atol=1e-12)
    Xb = designed_basis_data([0.7, 0.3])
    fb = FPCAFilter(n_components=2).fit(Xb)
    np.testing.assert_allclose(fb.reconstruct(fb.scores_).coefficients, Xb.coefficients, atol=1e-10)
    with pytest.raises(ValueError, match="scores must have shape"):
        fb.reconstruct(np.zeros((3, 5)))


def test_transform_keeps_metadata() -> None:
    X = smooth_sessions(13, 5, 20)
    X = X.copy(sample_names=["a", "b", "c", "d", "e"], dataset_name="knee")
    Y = FPCAFilter().fit_transform(X)
    assert Y.sample_names == X.sample_names
    assert Y.dataset_name == "knee"


# --------------------------------------------------------------------------- sklearn


def test_sklearn_clone_get_set_params() -> None:
    filt = FPCAFilter(n_components=2, n_basis=7, centering=False)
    params = filt.get_params()
    assert params["n_components"] == 2 and params["n_basis"] == 7 and params["centering"] is False
    assert set(params) == {
        "n_components",
        "centering",
        "keep",
        "basis",
        "n_basis",
        "smoothing",
        "lfd",
        "integration",
        "keep_residual",
    }
    X = smooth_sessions(14, 6, 20)
    filt.fit(X)
    twin = clone(filt)
    assert twin.get_params() == params
    assert not hasattr(twin, "pca_")
    twin.set_params(n_components=3)
    assert twin.fit(X).n_components_ == 3
    assert filt.n_components_ == 2


def test_deterministic() -> None:
    X = smooth_sessions(15, 7, 24)
    a = FPCAFilter(n_components=2).fit_transform(X).data_matrix
    b = FPCAFilter(n_components=2).fit_transform(X).data_matrix
    np.testing.assert_array_equal(a, b)


# --------------------------------------------------------------------------- failures


def test_bad_parameters() -> None:
    X = smooth_sessions(16, 6, 20)
    with pytest.raises(TypeError, match="n_components must be an int >= 0 .* or a float in"):
        FPCAFilter(n_components=None).fit(X)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="n_components must be an int"):
        FPCAFilter(n_components=True).fit(X)
    with pytest.raises(ValueError, match=r"must be in \(0, 1\), got 1.5"):
        FPCAFilter(n_components=1.5).fit(X)
    with pytest.raises(ValueError, match=r"must be in \(0, 1\), got 1.0.*pass an int"):
        FPCAFilter(n_components=1.0).fit(X)
    with pytest.raises(ValueError, match=r"must be in \(0, 1\)"):
        FPCAFilter(n_components=0.0).fit(X)
    with pytest.raises(ValueError, match="n_components must be >= 0"):
        FPCAFilter(n_components=-1).fit(X)
    with pytest.raises(ValueError, match="n_components=0 with centering=False would keep nothing"):
        FPCAFilter(n_components=0, centering=False).fit(X)
    with pytest.raises(ValueError, match="only 5 modes"):
        FPCAFilter(n_components=6).fit(X)
    with pytest.raises(ValueError, match="n_basis must be an int >= 1"):
        FPCAFilter(n_basis=0).fit(X)
    with pytest.raises(ValueError, match="not both"):
        FPCAFilter(basis=FourierBasis(n_basis=5), n_basis=5).fit(X)
    with pytest.raises(TypeError, match="scalar scikit-fda Basis"):
        FPCAFilter(basis="fourier").fit(X)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="smaller basis"):
        FPCAFilter(basis=BSplineBasis(domain_range=(0, 1), n_basis=25)).fit(X)
    with pytest.raises(ValueError, match="smoothing must be"):
        FPCAFilter(smoothing=-1.0).fit(X)
    with pytest.raises(TypeError, match="centering must be True or False"):
        FPCAFilter(centering="yes").fit(X)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="keep must be 'dominant'"):
        FPCAFilter(keep="major").fit(X)


def test_bad_data() -> None:
    X = smooth_sessions(17, 6, 20)
    with pytest.raises(TypeError, match="FDataGrid or FDataBasis"):
        FPCAFilter().fit(X.data_matrix)
    with pytest.raises(ValueError, match="at least 2 curves"):
        FPCAFilter().fit(X[:1])
    bad = X.data_matrix.copy()
    bad[3, 4, 0] = np.nan
    with pytest.raises(ValueError, match=r"NaN or infinite values \(first at index \(3, 4"):
        FPCAFilter().fit(X.copy(data_matrix=bad))
    filt = FPCAFilter().fit(X)
    with pytest.raises(ValueError, match="NaN"):
        filt.transform(X.copy(data_matrix=bad))
    other_grid = FDataGrid(X.data_matrix, grid_points=X.grid_points[0] ** 2, domain_range=(0, 1))
    with pytest.raises(ValueError, match="different grid"):
        filt.transform(other_grid)
    with pytest.raises(ValueError, match="different grid"):
        filt.transform(FDataGrid(X.data_matrix[:, :10], grid_points=X.grid_points[0][:10], domain_range=(0, 1)))
    with pytest.raises(ValueError, match="2 variables but the filter was fitted on 1"):
        filt.transform(smooth_sessions(17, 6, 20, 2))
    with pytest.raises(TypeError, match="fitted on FDataGrid"):
        filt.transform(X.to_basis(FourierBasis(domain_range=(0, 1), n_basis=5)))
    with pytest.raises(NotFittedError, match="not fitted"):
        FPCAFilter().transform(X)
    Xb = designed_basis_data([0.7, 0.3])
    with pytest.raises(ValueError, match="analysed on its own basis"):
        FPCAFilter(smoothing=1.0).fit(Xb)
    fb = FPCAFilter().fit(Xb)
    with pytest.raises(ValueError, match="different basis"):
        fb.transform(FDataBasis(MonomialBasis(domain_range=(0, 1), n_basis=7), Xb.coefficients))
    with pytest.raises(TypeError, match="fitted on FDataBasis"):
        fb.transform(X)
    mixed = FDataBasis(VectorValuedBasis([FourierBasis(n_basis=3), BSplineBasis(n_basis=3, order=3)]), np.ones((4, 6)))
    with pytest.raises(ValueError, match="same basis for every variable"):
        FPCAFilter().fit(mixed)


def test_roughness_penalty_fit_still_identity_when_keeping_every_mode() -> None:
    X = smooth_sessions(18, 7, 30)
    K = 11
    filt = FPCAFilter(n_components=6, basis=fourier(K), smoothing=1e-4, lfd=2).fit(X)
    np.testing.assert_allclose(filt.transform(X).data_matrix, X.data_matrix, rtol=0, atol=1e-10)
    # without the residual it is the penalised fit: (Phi'Phi + lambda R)^{-1} Phi'y, with
    # R = integral of products of second derivatives, here diagonal (2 pi k)^4 for Fourier
    t = X.grid_points[0]
    cols, rough = [np.ones_like(t)], [0.0]
    for k in range(1, (K - 1) // 2 + 1):
        cols += [np.sqrt(2) * np.sin(2 * np.pi * k * t), np.sqrt(2) * np.cos(2 * np.pi * k * t)]
        rough += [(2 * np.pi * k) ** 4] * 2
    phi = np.stack(cols, axis=1)
    coef = np.linalg.solve(phi.T @ phi + 1e-4 * np.diag(rough), phi.T @ X.data_matrix[:, :, 0].T)
    smooth = FPCAFilter(n_components=6, basis=fourier(K), smoothing=1e-4, lfd=2, keep_residual=False).fit(X)
    np.testing.assert_allclose(smooth.transform(X).data_matrix[:, :, 0], (phi @ coef).T, rtol=0, atol=1e-9)


@pytest.mark.parametrize("keep_residual", [True, False])
def test_filter_is_a_projection(keep_residual: bool) -> None:
    # filtering already-filtered curves (training or new ones) changes nothing
    X = smooth_sessions(20, 9, 32, 2)
    new = smooth_sessions(21, 4, 32, 2)
    filt = FPCAFilter(n_components=2, keep_residual=keep_residual).fit(X)
    for curves in (X, new):
        once = filt.transform(curves)
        np.testing.assert_allclose(filt.transform(once).data_matrix, once.data_matrix, rtol=0, atol=1e-10)
        assert np.max(np.abs(once.data_matrix - curves.data_matrix)) > 1e-2


def test_bad_integration_mode() -> None:
    with pytest.raises(ValueError, match="integration must be"):
        FPCAFilter(integration="trapezoid").fit(smooth_sessions(19, 5, 20))


def test_package_exports_filter_lazily() -> None:
    import mocapfda

    assert mocapfda.FPCAFilter is FPCAFilter


def test_default_n_basis_rule() -> None:
    assert [default_n_basis(p) for p in (2, 3, 4, 7, 8, 9, 10, 40, 101, 1000)] == [2, 3, 4, 4, 4, 4, 5, 20, 50, 50]
    with pytest.raises(ValueError, match="at least 2 sample points"):
        default_n_basis(1)


# --------------------------------------------------------------------------- recorded R fda outputs

# Recorded with R 4.2.2, fda 6.3.0 (R's own functions, no mocapfda code):
#   t <- seq(0, 1, length.out = 21); i <- 0:5
#   y  <- outer(t, i, function(tt, ii) cos(2*pi*tt)*(1 + 0.1*ii) + 0.05*ii^2*sin(4*pi*tt) + 0.02*cos(ii*7*tt))
#   y2 <- outer(t, i, function(tt, ii) sin(2*pi*tt)*(0.5 + 0.2*ii) - 0.03*ii*cos(6*pi*tt) + 0.01*ii^1.5)
#   fd <- smooth.basis(t, y, basis)$fd; p <- pca.fd(fd, nharm = L, centering = center)
#   filtered = eval.basis(t, basis) %*% (mean coefs + harmonics$coefs %*% t(scores)) + (y - eval.fd(t, fd))
# (for two variables: y, y2 stacked as a (21, 6, 2) array, scores summed over variables),
# with basis create.fourier.basis(c(0,1), 7) or create.bspline.basis(c(0,1), 8, 4).
# Arrays are R's column-major flattening of the (points, curves[, variables]) result.


def r_example_curves(n_vars: int) -> FDataGrid:
    t = np.linspace(0, 1, 21)
    i = np.arange(6)[:, None]
    y = np.cos(2 * np.pi * t) * (1 + 0.1 * i) + 0.05 * i**2 * np.sin(4 * np.pi * t) + 0.02 * np.cos(i * 7 * t)
    y2 = np.sin(2 * np.pi * t) * (0.5 + 0.2 * i) - 0.03 * i * np.cos(6 * np.pi * t) + 0.01 * i**1.5
    values = y[:, :, None] if n_vars == 1 else np.stack([y, y2], axis=2)
    return FDataGrid(values, grid_points=t)


def from_r(flat: np.ndarray, n_vars: int) -> np.ndarray:
    """R column-major (points, curves[, vars]) -> scikit-fda (curves, points, vars)."""
    shape = (21, 6) if n_vars == 1 else (21, 6, n_vars)
    arr = flat.reshape(shape, order="F")
    return np.moveaxis(arr if n_vars > 1 else arr[:, :, None], 0, 1)


@pytest.mark.parametrize(
    ("basis", "n_keep", "centering", "n_vars", "expected", "values"),
    [
        (FourierBasis(domain_range=(0, 1), n_basis=7), 2, True, 1, "R_FOURIER_CENTRED_L2", "R_FOURIER_VALUES"),
        (
            BSplineBasis(domain_range=(0, 1), n_basis=8, order=4),
            1,
            False,
            1,
            "R_BSPLINE_UNCENTRED_L1",
            "R_BSPLINE_VALUES",
        ),
        (FourierBasis(domain_range=(0, 1), n_basis=7), 2, True, 2, "R_MULTI_CENTRED_L2", "R_MULTI_VALUES"),
    ],
)
def test_matches_recorded_r_fda(basis, n_keep: int, centering: bool, n_vars: int, expected: str, values: str) -> None:
    X = r_example_curves(n_vars)
    r_filtered = from_r(globals()[expected], n_vars)
    r_values = globals()[values]
    # integration="r" reproduces R's own quadrature, including its scores: R's
    # Romberg run of inprod(centred curves, harmonics), one per variable. The
    # recorded values carry 12 significant digits, so ~5e-12 is the floor.
    atol = 2e-11
    filt = FPCAFilter(n_components=n_keep, basis=basis, centering=centering, integration="r").fit(X)
    np.testing.assert_allclose(filt.transform(X).data_matrix, r_filtered, rtol=0, atol=atol)
    np.testing.assert_allclose(np.asarray(filt.pca_.values)[: r_values.size], r_values, rtol=1e-7, atol=1e-12)
    # integration="exact" differs from R only by R's quadrature error: pca.fd's
    # inprod() runs Romberg integration to a relative 1e-4 (fda 6.3.0,
    # inprod.R, EPS), so agreement is to about that level, not rounding.
    exact = FPCAFilter(n_components=n_keep, basis=basis, centering=centering, integration="exact").fit(X)
    np.testing.assert_allclose(exact.transform(X).data_matrix, r_filtered, rtol=0, atol=5e-3)


# recorded numbers: one block per array, as R printed them
# fmt: off
R_FOURIER_CENTRED_L2 = np.array([
    1.01570684767e+00, 9.68771741391e-01, 8.28232646132e-01, 6.06694859910e-01, 3.26113053519e-01,
    1.53553314208e-02, -2.93827500687e-01, -5.71021042015e-01, -7.90220685363e-01, -9.31389426436e-01,
    -9.81183629355e-01, -9.33819227179e-01, -7.92374780745e-01, -5.69801401444e-01, -2.88449321426e-01,
    2.25191365016e-02, 3.31272672716e-01, 6.07560862870e-01, 8.25724913138e-01, 9.66123380584e-01,
    1.01570684767e+00, 1.13167364234e+00, 1.10384164507e+00, 9.59095498491e-01, 7.08233215160e-01,
    3.76431263116e-01, 8.08135636905e-04, -3.74285138082e-01, -7.03921274111e-01, -9.50113467360e-01,
    -1.08825166471e+00, -1.11032796282e+00, -1.02379670639e+00, -8.46760360922e-01, -6.01857391207e-01,
    -3.11668307593e-01, 2.69043124676e-03, 3.20150659667e-01, 6.17469837885e-01, 8.68504857671e-01,
    1.04618508738e+00, 1.12675168742e+00, 1.21579964339e+00, 1.26339062287e+00, 1.15238887147e+00,
    8.80062218027e-01, 4.75451814501e-01, -4.34369932610e-03, -4.84452507459e-01, -8.88021959342e-01,
    -1.15454930608e+00, -1.25521580978e+00, -1.19882382913e+00, -1.02471862204e+00, -7.84960148424e-01,
    -5.23757199633e-01, -2.63952623016e-01, -6.59187452955e-03, 2.57601776087e-01, 5.32260526998e-01,
    8.03895010446e-01, 1.04031786983e+00, 1.19853438775e+00, 1.31447126054e+00, 1.51476131750e+00,
    1.47866398477e+00, 1.17681963787e+00, 6.49891591590e-01, -5.95999439667e-03, -6.62830515659e-01,
    -1.18950314993e+00, -1.48468603736e+00, -1.50926625699e+00, -1.30208256959e+00, -9.64438342772e-01,
    -6.15000175869e-01, -3.37498344035e-01, -1.50511064660e-01, -1.42233619511e-02, 1.35228360745e-01,
    3.47659643465e-01, 6.35773418012e-01, 9.69935888643e-01, 1.28351667534e+00, 1.42058338324e+00,
    1.80443336039e+00, 1.87219541939e+00, 1.57018438285e+00, 9.14198636659e-01, 1.12931680350e-02,
    -9.16296361320e-01, -1.60465503322e+00, -1.89092082185e+00, -1.78228011699e+00, -1.39681742864e+00,
    -8.79253577901e-01, -3.80268522092e-01, -4.68089511650e-02, 4.96292196554e-02, -1.49772258847e-02,
    -6.00567782349e-02, 6.40015448415e-02, 3.90905792552e-01, 8.63870737715e-01, 1.38133126591e+00,
    1.52176522283e+00, 2.15800476951e+00, 2.38348214132e+00, 2.08209219700e+00, 1.21728958451e+00,
    -9.74415526912e-03, -1.20214635584e+00, -2.04828952075e+00, -2.39946662029e+00, -2.18291944041e+00,
    -1.49680286406e+00, -6.72720652466e-01, -3.32285047007e-02, 2.95328357966e-01, 2.88940029037e-01,
    9.13991241262e-03, -2.90224512211e-01, -3.07716887112e-01, 4.72626077432e-02, 6.89532073495e-01,
    1.48369137872e+00,
])

R_FOURIER_VALUES = np.array([
    1.12133807954e-01, 1.13124611322e-03, 2.41830394588e-05, 1.10201384782e-05, 1.36797798695e-06,
])

R_BSPLINE_UNCENTRED_L1 = np.array([
    8.41733119908e-01, 1.04296708880e+00, 1.02558760565e+00, 8.20254240335e-01, 4.65378448989e-01,
    1.27242898730e-02, -4.52101113388e-01, -8.35770110097e-01, -1.04791600663e+00, -1.03031213647e+00,
    -8.38515527472e-01, -5.63704048411e-01, -3.06637426438e-01, -1.48895367441e-01, -6.66378230636e-02,
    -1.33639098751e-02, 5.44662984766e-02, 1.71684671520e-01, 3.41251808566e-01, 5.63052327154e-01,
    8.44722731096e-01, 9.62168959539e-01, 1.18697253419e+00, 1.17102168753e+00, 9.39355302687e-01,
    5.32702105941e-01, 1.29153988390e-02, -5.19176183464e-01, -9.54951303232e-01, -1.19348196288e+00,
    -1.17379818438e+00, -9.57065528341e-01, -6.45653995886e-01, -3.52749000650e-01, -1.69007985985e-01,
    -7.28713039982e-02, -1.35966507083e-02, 6.06439053119e-02, 1.92828224716e-01, 3.89128838058e-01,
    6.46252925468e-01, 9.62790890063e-01, 1.08886871589e+00, 1.32452281647e+00, 1.31922211813e+00,
    1.06902185275e+00, 6.07782894621e-01, 1.03900812970e-02, -5.96745890426e-01, -1.08260972315e+00,
    -1.33905949285e+00, -1.31328201844e+00, -1.07266244960e+00, -7.29893351265e-01, -4.05830303295e-01,
    -1.92467331361e-01, -7.77779204121e-02, -1.09680876046e-02, 6.82381978760e-02, 2.12090980956e-01,
    4.36451228727e-01, 7.33742226612e-01, 1.08235950282e+00, 1.26474669560e+00, 1.54445871988e+00,
    1.53970605418e+00, 1.23965200075e+00, 6.95782827955e-01, 9.21303881814e-03, -6.86164462349e-01,
    -1.24605547604e+00, -1.54841363428e+00, -1.53737171535e+00, -1.26474388728e+00, -8.59139019079e-01,
    -4.71225763175e-01, -2.07693188892e-01, -7.62670010311e-02, -1.34959885588e-02, 6.80367123647e-02,
    2.35200925415e-01, 5.09341521910e-01, 8.67233040207e-01, 1.25345579647e+00, 1.49000210905e+00,
    1.77373996998e+00, 1.78850599565e+00, 1.47635639081e+00, 8.49273952507e-01, 6.89200219090e-03,
    -8.52534288309e-01, -1.49341620408e+00, -1.78153704240e+00, -1.74111767585e+00, -1.46010909663e+00,
    -1.04100564851e+00, -5.92179818754e-01, -2.30910404828e-01, -4.86352986867e-02, -2.00976100582e-03,
    5.70823196018e-02, 2.50205987802e-01, 5.98443805886e-01, 1.03639235512e+00, 1.45348678137e+00,
    1.75458303335e+00, 2.04133961591e+00, 2.09190260431e+00, 1.76506889993e+00, 1.00070591706e+00,
    -3.27578806566e-02, -1.01235322851e+00, -1.71203887841e+00, -2.07022456363e+00, -2.06585823357e+00,
    -1.70454704352e+00, -1.18791910331e+00, -7.07604066340e-01, -2.97184956525e-01, -4.02764885627e-02,
    2.61614318495e-02, 5.74840807003e-02, 2.67533468627e-01, 6.99791140908e-01, 1.23201633763e+00,
    1.69081835698e+00,
])

R_BSPLINE_VALUES = np.array([
    9.40439362039e-01, 6.26877767274e-02, 4.38069092742e-05, 1.48969493666e-05,
])

R_MULTI_CENTRED_L2 = np.array([
    1.01941175024e+00, 9.72381957837e-01, 8.31279334413e-01, 6.08659969664e-01, 3.26567062658e-01,
    1.40869775752e-02, -2.96762461928e-01, -5.75347333741e-01, -7.95539524441e-01, -9.37255717212e-01,
    -9.87132134249e-01, -9.39363518820e-01, -7.97030126968e-01, -5.73158160097e-01, -2.90269268711e-01,
    2.22461440324e-02, 3.32356760509e-01, 6.09710863895e-01, 8.28650452473e-01, 9.69570660863e-01,
    1.01941175024e+00, 1.12181626798e+00, 1.09475040162e+00, 9.51807762051e-01, 7.03448904673e-01,
    3.74615096009e-01, 2.26847748415e-03, -3.69460999807e-01, -6.96032132077e-01, -9.39940656956e-01,
    -1.07694408519e+00, -1.09909407484e+00, -1.01358492205e+00, -8.38133571335e-01, -5.95124494557e-01,
    -3.07135821454e-01, 4.57909329135e-03, 3.18931498021e-01, 6.12967160210e-01, 8.61108978609e-01,
    1.03688670634e+00, 1.11689431307e+00, 1.21897568782e+00, 1.26619059543e+00, 1.15453044532e+00,
    8.81477061737e-01, 4.76147499316e-01, -4.40468846530e-03, -4.85348652616e-01, -8.89756963757e-01,
    -1.15694273317e+00, -1.25791642582e+00, -1.20145580187e+00, -1.02705110422e+00, -7.86961456519e-01,
    -5.25484656847e-01, -2.65366470746e-01, -7.45236177087e-03, 2.57653026176e-01, 5.33477860979e-01,
    8.06223646367e-01, 1.04335924411e+00, 1.20171043219e+00, 1.31818196357e+00, 1.51806815549e+00,
    1.48122380836e+00, 1.17852588258e+00, 6.50726208239e-01, -6.05523639378e-03, -6.63944197417e-01,
    -1.19162310280e+00, -1.48758059644e+00, -1.51250760948e+00, -1.30522062961e+00, -9.67198308878e-01,
    -6.17344992824e-01, -3.39500780249e-01, -1.52137143522e-01, -1.52097488707e-02, 1.35286184707e-01,
    3.49055603789e-01, 6.38455182680e-01, 9.73459717436e-01, 1.28722737836e+00, 1.42244570283e+00,
    1.80612813385e+00, 1.87353732948e+00, 1.57109440906e+00, 9.14642006318e-01, 1.12265407607e-02,
    -9.16914967337e-01, -1.60580380312e+00, -1.89246278208e+00, -1.78398259979e+00, -1.39844325642e+00,
    -8.80660632944e-01, -3.81440434677e-01, -4.77906829009e-02, 4.88407816460e-02, -1.54562742635e-02,
    -6.00350744815e-02, 6.46711333808e-02, 3.92210274459e-01, 8.65609105015e-01, 1.38319358550e+00,
    1.51916862756e+00, 2.15568421251e+00, 2.38167988194e+00, 2.08088028311e+00, 1.21667807135e+00,
    -9.71328486018e-03, -1.20140709994e+00, -2.04684864387e+00, -2.39749064522e+00, -2.18071627782e+00,
    -1.49469238659e+00, -6.70888641838e-01, -3.16819104293e-02, 2.96663845134e-01, 2.90055854785e-01,
    9.85016537698e-03, -2.90220216162e-01, -3.08647093305e-01, 4.54180649742e-02, 6.87079603892e-01,
    1.48109478346e+00, -5.52246136501e-04, 1.53055896601e-01, 2.91436098979e-01, 4.01280099945e-01,
    4.72005907967e-01, 4.96653235950e-01, 4.72595452028e-01, 4.01973103743e-01, 2.91661140704e-01,
    1.52627322664e-01, -1.28125080958e-03, -1.54889393547e-01, -2.93269595926e-01, -4.03113596891e-01,
    -4.73839404913e-01, -4.98486732896e-01, -4.74428948974e-01, -4.03806600690e-01, -2.93494637650e-01,
    -1.54460819610e-01, -5.52246136501e-04, -1.90566238086e-02, 2.11519695071e-01, 4.35676410051e-01,
    6.11424395405e-01, 7.07208291883e-01, 7.16827512894e-01, 6.57425300643e-01, 5.52900951800e-01,
    4.16660914903e-01, 2.47689011523e-01, 4.24783683745e-02, -1.88097950505e-01, -4.12254665485e-01,
    -5.88002650839e-01, -6.83786547317e-01, -6.93405768328e-01, -6.34003556077e-01, -5.29479207234e-01,
    -3.93239170337e-01, -2.24267266957e-01, -1.90566238086e-02, -3.15708310261e-02, 2.70760513518e-01,
    5.74883991017e-01, 8.12072201775e-01, 9.31216971153e-01, 9.26825957603e-01, 8.34473239197e-01,
    6.98343114537e-01, 5.37931144534e-01, 3.41048899638e-01, 8.80109399206e-02, -2.14320404623e-01,
    -5.18443882123e-01, -7.55632092880e-01, -8.74776862259e-01, -8.70385848708e-01, -7.78033130303e-01,
    -6.41903005642e-01, -4.81491035640e-01, -2.84608790744e-01, -3.15708310261e-02, -3.84405573924e-02,
    3.37990986620e-01, 7.24694785130e-01, 1.02533127586e+00, 1.16860042295e+00, 1.14974127750e+00,
    1.02336112957e+00, 8.54592255631e-01, 6.69218339783e-01, 4.43513558008e-01, 1.41085138667e-01,
    -2.35346405345e-01, -6.22050203856e-01, -9.22686694587e-01, -1.06595584167e+00, -1.04709669623e+00,
    -9.20716548299e-01, -7.51947674356e-01, -5.66573758509e-01, -3.40868976733e-01, -3.84405573924e-02,
    -4.06045541072e-02, 4.10292848109e-01, 8.79984472820e-01, 1.24438233874e+00, 1.41189490896e+00,
    1.37849623641e+00, 1.21792074542e+00, 1.01635206131e+00, 8.05893021085e-01, 5.51223473226e-01,
    1.99160869506e-01, -2.51736532710e-01, -7.21428157421e-01, -1.08582602334e+00, -1.25333859356e+00,
    -1.21993992101e+00, -1.05936443002e+00, -8.57795745908e-01, -6.47336705687e-01, -3.92667157827e-01,
    -4.06045541072e-02, -3.77259931797e-02, 4.88027857148e-01, 1.04114259757e+00, 1.46963628121e+00,
    1.66151943668e+00, 1.61350497399e+00, 1.41855477779e+00, 1.18401424125e+00, 9.48338499625e-01,
    6.64552259072e-01, 2.62595128691e-01, -2.63158721637e-01, -8.16273462064e-01, -1.24476714570e+00,
    -1.43665030117e+00, -1.38863583848e+00, -1.19368564228e+00, -9.59145105738e-01, -7.23469364114e-01,
    -4.39683123561e-01, -3.77259931797e-02,
])

R_MULTI_VALUES = np.array([
    1.70839499293e-01, 3.59398907431e-03, 2.92565224778e-05, 2.33365182742e-05, 1.60636910142e-06,
])


def test_docstring_examples_run() -> None:
    import doctest

    import mocapfda.filter

    result = doctest.testmod(mocapfda.filter)
    assert result.attempted >= 5
    assert result.failed == 0
# fmt: on
