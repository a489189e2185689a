"""Bootstrap bands: coverage of a known truth over seeded repetitions, within a binomial tolerance.

The constructed cases have their truth inside the basis (no smoothing bias), Gaussian
coefficient noise and N = 50 curves (a gait study's size). Over R repetitions the number of
bands that cover the truth is Binomial(R, level) if the band is honest, so the observed rate
must lie within 3 binomial standard deviations of the nominal level.
"""

from __future__ import annotations

import numpy as np
import pytest
from skfda.representation.basis import FDataBasis, FourierBasis

from mocapfda import rfda
from mocapfda._seeds import as_generator, child, root_seed

BASIS = FourierBasis((0, 1), 7)
MU = np.array([1.0, 0.5, -0.3, 0.2, 0.0, 0.1, 0.0])
SD = np.array([1.0, 0.8, 0.8, 0.5, 0.5, 0.3, 0.3])
BETA1 = np.array([0.5, -1.0, 0.4, 0.0, 0.3, 0.0, 0.0])
T = np.linspace(0, 1, 101)
REPS, N, NBOOT, LEVEL = 200, 50, 300, 0.95


def _tolerance() -> float:
    return 3 * np.sqrt(LEVEL * (1 - LEVEL) / REPS)


def test_mean_and_regression_bands_cover_the_truth_at_the_nominal_rate() -> None:
    root = root_seed(20261224)
    truth0 = rfda.basis_matrix(BASIS, T) @ MU
    truth1 = rfda.basis_matrix(BASIS, T) @ BETA1
    hits = {"mean_sim": 0, "mean_pt": 0.0, "beta_sim": 0, "beta_pt": 0.0}
    for r in range(REPS):
        g = as_generator(child(root, r, 0))
        band = rfda.bootstrap_mean_band(
            FDataBasis(BASIS, MU + SD * g.normal(size=(N, 7))), T, LEVEL, NBOOT, seed=child(root, r, 1)
        )
        hits["mean_sim"] += bool(band.covers(truth0).all())
        hits["mean_pt"] += float(band.covers(truth0, simultaneous=False).mean())
        z = g.normal(size=N)
        y = FDataBasis(BASIS, MU + np.outer(z, BETA1) + SD * g.normal(size=(N, 7)))
        bands = rfda.bootstrap_fregress_bands(
            y, [np.ones(N), z], [rfda.fdpar(BASIS)] * 2, argvals=T, level=LEVEL, nboot=NBOOT, seed=child(root, r, 2)
        )
        hits["beta_sim"] += bool(bands[1].covers(truth1).all())
        hits["beta_pt"] += float(bands[1].covers(truth1, simultaneous=False).mean())
    rates = {k: v / REPS for k, v in hits.items()}
    for name, rate in rates.items():
        assert abs(rate - LEVEL) < _tolerance(), (name, rate, rates)


def test_simultaneous_band_is_wider_than_pointwise_and_estimate_is_fregress() -> None:
    g = np.random.default_rng(5)
    z = g.normal(size=N)
    y = FDataBasis(BASIS, MU + np.outer(z, BETA1) + SD * g.normal(size=(N, 7)))
    betal = [rfda.fdpar(BASIS, rfda.harmonic_acceleration(1.0), 1e-6)] * 2
    bands = rfda.bootstrap_fregress_bands(y, [np.ones(N), z], betal, nboot=200, seed=3)
    fit = rfda.fregress(y, [np.ones(N), z], betal)
    for band, beta in zip(bands, fit.betaestlist):
        np.testing.assert_allclose(band.estimate, beta(band.argvals).ravel(), rtol=1e-9, atol=1e-12)
        assert band.simultaneous_crit > np.quantile(np.abs(g.normal(size=100000)), 0.95)  # above 1.96
        assert np.all(band.upper_simultaneous - band.lower_simultaneous >= band.upper_pointwise - band.lower_pointwise)
    again = rfda.bootstrap_fregress_bands(y, [np.ones(N), z], betal, nboot=200, seed=3)
    np.testing.assert_array_equal(again[1].upper_simultaneous, bands[1].upper_simultaneous)
    # a scalar response: coefficient bands of a functional covariate
    x = FDataBasis(BASIS, g.normal(size=(N, 7)))
    yv = x.coefficients @ BETA1 + 0.1 * g.normal(size=N)  # orthonormal basis: integral x beta = c_x . c_beta
    sb = rfda.bootstrap_fregress_bands(yv, [x], [rfda.fdpar(BASIS)], nboot=200, seed=4)
    assert sb[0].covers(rfda.basis_matrix(BASIS, sb[0].argvals) @ BETA1).mean() > 0.5


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda fd: rfda.bootstrap_mean_band(fd, seed=None), TypeError, "seed"),
        (lambda fd: rfda.bootstrap_mean_band(fd, level=1.0, seed=0), ValueError, "level"),
        (lambda fd: rfda.bootstrap_mean_band(fd, nboot=5, seed=0), ValueError, "nboot"),
        (lambda fd: rfda.bootstrap_mean_band(fd[:2], seed=0), ValueError, "at least 3"),
        (lambda fd: rfda.bootstrap_mean_band(fd, argvals=[2.0], seed=0), ValueError, "inside"),
        (lambda fd: rfda.bootstrap_mean_band(np.ones(3), seed=0), TypeError, "FDataBasis"),
        (lambda fd: rfda.bootstrap_fregress_bands(fd, [np.ones(4)], [rfda.fdpar(BASIS)], seed=0), ValueError, "length"),
    ],
)
def test_bad_input_is_refused(call, exc, match) -> None:  # noqa: ANN001
    fd = FDataBasis(BASIS, np.random.default_rng(0).normal(size=(10, 7)))
    with pytest.raises(exc, match=match):
        call(fd)
