"""Bases: R's conventions on scikit-fda classes, and fast evaluation."""

import numpy as np
import pytest
from skfda.representation.basis import (
    BSplineBasis,
    FDataBasis,
    FourierBasis,
    MonomialBasis,
)

from mocapfda.rfda import basis_matrix, create_bspline_basis, create_fourier_basis


def test_fourier_basis_functions_are_rs_closed_form():
    # R's fourier(): const 1/sqrt(T), then sin(k w t), cos(k w t) scaled by sqrt(2/T)
    period = 1.7
    b = create_fourier_basis((0.0, 2.0), 7, period=period)
    t = np.linspace(0.0, 2.0, 9)
    w = 2 * np.pi / period
    expected = [np.full_like(t, 1 / np.sqrt(period))]
    for k in (1, 2, 3):
        expected += [np.sin(k * w * t) * np.sqrt(2 / period), np.cos(k * w * t) * np.sqrt(2 / period)]
    np.testing.assert_allclose(basis_matrix(b, t), np.column_stack(expected), atol=1e-14)


def test_even_nbasis_is_raised_to_odd_like_r():
    assert create_fourier_basis((0, 1), 4).n_basis == 5
    assert create_fourier_basis((0, 3), 6).period == 3.0


def test_bspline_breaks_convention():
    b = create_bspline_basis((0, 2), norder=4, breaks=[0, 0.5, 1.5, 2])
    assert b.n_basis == 4 + 4 - 2
    t = np.linspace(0, 2, 37)
    m = basis_matrix(b, t)
    np.testing.assert_allclose(m.sum(axis=1), 1.0, atol=1e-14)  # partition of unity
    assert m[0, 0] == pytest.approx(1.0) and m[-1, -1] == pytest.approx(1.0)
    # equally spaced breaks by default, as R
    np.testing.assert_allclose(create_bspline_basis((0, 1), 7).knots, [0, 0.25, 0.5, 0.75, 1])


@pytest.mark.parametrize("basis", [FourierBasis((0, 2), 9, period=1.5), BSplineBasis((0, 2), 10, order=5)])
@pytest.mark.parametrize("deriv", [0, 1, 2, 3])
def test_basis_matrix_matches_scikit_fda(basis, deriv):
    t = np.linspace(0, 2, 23)
    ref = FDataBasis(basis, np.eye(basis.n_basis)).derivative(order=deriv)(t)[:, :, 0].T
    np.testing.assert_allclose(basis_matrix(basis, t, deriv), ref, atol=1e-9 * max(1, np.abs(ref).max()))


def test_other_bases_go_through_scikit_fda():
    t = np.array([0.0, 0.5, 2.0])
    m = basis_matrix(MonomialBasis(domain_range=(0, 2), n_basis=3), t, 1)
    np.testing.assert_allclose(m, np.column_stack([0 * t, 1 + 0 * t, 2 * t]))


def test_bspline_derivative_beyond_degree_is_zero():
    b = BSplineBasis((0, 1), 6, order=3)
    assert np.all(basis_matrix(b, [0.1, 0.7], 3) == 0.0)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: create_fourier_basis((1, 0), 3), "increasing"),
        (lambda: create_fourier_basis((0, 1), 0), "positive integer"),
        (lambda: create_fourier_basis((0, 1), 3, period=-1), "period"),
        (lambda: create_bspline_basis((0, 1), 3, norder=4), "nbasis must be an integer >= norder"),
        (lambda: create_bspline_basis((0, 1), 9, norder=4, breaks=[0, 0.5, 1]), "does not match"),
        (lambda: create_bspline_basis((0, 1), norder=4, breaks=[0, 0.5, 0.9]), "start and end"),
        (lambda: create_bspline_basis([0, 0.5, 0.2, 1]), "non-decreasing"),
        (lambda: basis_matrix(FourierBasis((0, 1), 3), [0.5], deriv=-1), "non-negative"),
    ],
)
def test_bad_arguments(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_basis_matrix_needs_a_basis():
    with pytest.raises(TypeError, match="scikit-fda Basis"):
        basis_matrix("fourier", [0.0])
