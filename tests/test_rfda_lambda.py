"""lambda2gcv / optimise_lambda, and the documented time-unit scaling of lambda."""

import numpy as np
import pytest
from skfda.representation.basis import BSplineBasis

from mocapfda.rfda import coefs_to_r, fdpar, lambda2gcv, optimise_lambda, smooth_basis

T = np.linspace(0, 1, 51)
Y = np.sin(2 * np.pi * T)[:, None] * [1.0, 2.0, 0.5] + np.random.default_rng(0).normal(0, 0.2, (51, 3))
BASIS = BSplineBasis((0, 1), 25)


def test_lambda2gcv_is_smooth_basis_gcv_per_curve_as_r():
    # R: lambda2gcv(l, ...) is smooth.basis(..., fdPar(..., lambda = 10^l))$gcv
    for g in (-7.0, -5.0, -3.0):
        ref = smooth_basis(T, Y, fdpar(BASIS, lambda_=10.0**g)).gcv
        got = lambda2gcv(g, T, Y, BASIS)
        assert got.shape == ref.shape == (3,)
        np.testing.assert_allclose(got, ref, rtol=1e-12)
    grid = np.array([-7.0, -5.0, -3.0])
    stacked = lambda2gcv(grid, T, Y, BASIS)  # an array of lambdas adds a leading axis
    assert stacked.shape == (3, 3)
    np.testing.assert_allclose(stacked[1], lambda2gcv(-5.0, T, Y, BASIS), rtol=1e-14)
    # one curve and several variables: the shapes of smooth_basis's gcv
    assert lambda2gcv(-5.0, T, Y[:, 0], BASIS).shape == smooth_basis(T, Y[:, 0], BASIS).gcv.shape == (1,)
    y3 = np.stack([Y, 2 * Y], axis=2)
    ref3 = smooth_basis(T, y3, fdpar(BASIS, lambda_=1e-5)).gcv
    np.testing.assert_allclose(lambda2gcv(-5.0, T, y3, BASIS), ref3, rtol=1e-12)
    assert lambda2gcv([-5.0, -4.0], T, y3, BASIS).shape == (2, 3, 2)


def test_optimise_lambda_finds_the_minimum():
    best = optimise_lambda(T, Y, BASIS, bounds=(-9, 1))
    fine = np.linspace(best.log10_lambda - 0.5, best.log10_lambda + 0.5, 41)
    scan = lambda2gcv(fine, T, Y, BASIS).sum(axis=1)  # R: sum(lambda2gcv(...))
    assert best.gcv <= scan.min() * (1 + 1e-9)
    assert best.gcv == pytest.approx(float(lambda2gcv(best.log10_lambda, T, Y, BASIS).sum()), rel=1e-12)
    fit = smooth_basis(T, Y, fdpar(BASIS, lambda_=best.lambda_))
    assert best.df == pytest.approx(fit.df, rel=1e-12)
    assert best.lambda_ == pytest.approx(10.0**best.log10_lambda)
    assert -9 < best.log10_lambda < 1 and best.grid_gcv.shape == best.grid_log10_lambda.shape


def test_lambda_scales_with_time_units_as_documented():
    # L = D^2: stretching time by s multiplies the equivalent lambda by s^(2m-1) = s^3
    s, lam = 10.0, 1e-5
    stretched = BSplineBasis((0, s), 25)
    a = smooth_basis(T, Y, fdpar(BASIS, 2, lam))
    b = smooth_basis(T * s, Y, fdpar(stretched, 2, lam * s**3))
    np.testing.assert_allclose(coefs_to_r(b.fd), coefs_to_r(a.fd), rtol=1e-7, atol=1e-9)
    assert b.df == pytest.approx(a.df, rel=1e-9)


def test_errors():
    with pytest.raises(ValueError, match="bounds"):
        optimise_lambda(T, Y, BASIS, bounds=(2, 1))
    with pytest.raises(ValueError, match="n_grid"):
        optimise_lambda(T, Y, BASIS, n_grid=2)
    with pytest.raises(ValueError, match="finite"):
        lambda2gcv(np.nan, T, Y, BASIS)
