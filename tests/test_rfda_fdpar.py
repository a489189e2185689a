"""fdpar: R's defaults and argument checks."""

import numpy as np
import pytest
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import (
    BSplineBasis,
    FDataBasis,
    FourierBasis,
    MonomialBasis,
    VectorValuedBasis,
)

from mocapfda.rfda import basis_matrix, fdpar, harmonic_acceleration


def test_fourier_default_is_harmonic_acceleration_from_the_range_width():
    # R's fdPar: vec2Lfd(c(0, (2 pi / diff(rangeval))^2, 0)), whatever the period
    p = fdpar(FourierBasis((0, 2), 5, period=1.0))
    np.testing.assert_allclose(np.asarray(p.lfd.weights, float), [0, (2 * np.pi / 2) ** 2, 0, 1])
    assert p.lambda_ == 0.0


@pytest.mark.parametrize("order, expected", [(4, 2), (2, 0), (1, 0), (6, 4)])
def test_bspline_default_is_derivative_order_minus_two(order, expected):
    p = fdpar(BSplineBasis((0, 1), 8, order=order))
    assert p.lfd == LinearDifferentialOperator(expected)


def test_other_bases_default_to_identity_and_int_lfd():
    assert fdpar(MonomialBasis(domain_range=(0, 1), n_basis=3)).lfd == LinearDifferentialOperator(0)
    assert fdpar(FourierBasis((0, 1), 3), 2).lfd == LinearDifferentialOperator(2)


def test_fd_contributes_its_basis():
    b = BSplineBasis((0, 1), 6)
    assert fdpar(FDataBasis(b, np.ones((2, 6))), lambda_=1.0).basis == b


def test_harmonic_acceleration_annihilates_first_harmonic():
    period = 1.3
    b = FourierBasis((0, 2.6), 7, period=period)
    t = np.linspace(0, 2.6, 50)
    w = np.asarray(harmonic_acceleration(period).weights, float)
    applied = sum(wd * basis_matrix(b, t, d) for d, wd in enumerate(w))
    np.testing.assert_allclose(applied[:, :3], 0.0, atol=1e-10)
    assert np.abs(applied[:, 3:]).max() > 1.0
    assert harmonic_acceleration(b) == harmonic_acceleration(period)


@pytest.mark.parametrize("lam", [-1.0, np.nan, np.inf])
def test_bad_lambda(lam):
    with pytest.raises(ValueError, match="lambda_ must be a finite number >= 0"):
        fdpar(FourierBasis((0, 1), 3), lambda_=lam)


def test_bad_arguments():
    b = FourierBasis((0, 1), 3)
    with pytest.raises(TypeError, match="lambda_ must be a number"):
        fdpar(b, lambda_="big")
    with pytest.raises(ValueError, match="derivative order and must be >= 0"):
        fdpar(b, -1)
    with pytest.raises(TypeError, match="non-negative int"):
        fdpar(b, 1.5)
    with pytest.raises(TypeError, match="scalar basis of one variable"):
        fdpar(VectorValuedBasis([b, b]))
    with pytest.raises(TypeError, match="scikit-fda Basis"):
        fdpar([1, 2, 3])
    with pytest.raises(ValueError, match="positive number"):
        harmonic_acceleration(0.0)
    with pytest.raises(TypeError, match="period or a FourierBasis"):
        harmonic_acceleration(BSplineBasis((0, 1), 5))
