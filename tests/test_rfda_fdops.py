"""eval_fd, mean/center/std_fd, eval_penalty and the R-layout helpers."""

import numpy as np
import pytest
from skfda.representation.basis import (
    BSplineBasis,
    FDataBasis,
    FourierBasis,
    VectorValuedBasis,
)

from mocapfda.rfda import (
    center_fd,
    coefs_to_r,
    eval_fd,
    eval_penalty,
    fd_from_r,
    mean_fd,
    std_fd,
)


def _fd(basis, n=5, seed=0):
    return FDataBasis(basis, np.random.default_rng(seed).normal(size=(n, basis.n_basis)))


@pytest.mark.parametrize("basis", [FourierBasis((0, 2), 7), BSplineBasis((0, 2), 8)])
@pytest.mark.parametrize("deriv", [0, 1, 2])
def test_eval_fd_matches_scikit_fda_in_r_layout(basis, deriv):
    fd = _fd(basis)
    t = np.linspace(0, 2, 13)
    ref = (fd.derivative(order=deriv) if deriv else fd)(t)[:, :, 0].T
    np.testing.assert_allclose(eval_fd(t, fd, deriv), ref, atol=1e-10 * np.abs(ref).max())


def test_eval_fd_several_variables():
    b = FourierBasis((0, 1), 5)
    coefs = np.random.default_rng(1).normal(size=(5, 4, 3))
    fd = fd_from_r(b, coefs)
    t = np.linspace(0, 1, 6)
    vals = eval_fd(t, fd)
    assert vals.shape == (6, 4, 3)
    for v in range(3):
        np.testing.assert_allclose(vals[:, :, v], eval_fd(t, fd_from_r(b, coefs[:, :, v])), atol=1e-14)
    np.testing.assert_allclose(vals, np.transpose(fd(t), (1, 0, 2)), atol=1e-12)
    with pytest.raises(ValueError, match="inside the basis interval"):
        eval_fd([1.5], fd)


def test_mean_and_center():
    b = BSplineBasis((0, 1), 6)
    fd = _fd(b, n=7)
    np.testing.assert_allclose(mean_fd(fd).coefficients, fd.coefficients.mean(axis=0, keepdims=True))
    c = center_fd(fd)
    np.testing.assert_allclose(c.coefficients.sum(axis=0), 0.0, atol=1e-14)
    np.testing.assert_allclose(fd.coefficients - c.coefficients, np.repeat(mean_fd(fd).coefficients, 7, 0))
    multi = fd_from_r(b, np.random.default_rng(2).normal(size=(6, 7, 2)))
    assert coefs_to_r(mean_fd(multi)).shape == (6, 1, 2)
    np.testing.assert_allclose(coefs_to_r(center_fd(multi)).sum(axis=1), 0.0, atol=1e-14)


def test_std_fd_divides_by_n_minus_one():
    b = FourierBasis((0, 1), 5)
    # curves x_i = a_i * 1/sqrt(T) + shared shape: the pointwise sd is the sd of a_i, a constant
    a = np.array([1.0, 2.0, 4.0, 7.0])
    coefs = np.zeros((4, 5))
    coefs[:, 0] = a
    coefs[:, 1] = 3.0
    sd = std_fd(FDataBasis(b, coefs))
    np.testing.assert_allclose(eval_fd(np.linspace(0, 1, 9), sd)[:, 0], np.std(a, ddof=1), rtol=1e-12)
    multi = fd_from_r(b, np.stack([coefs.T, 2 * coefs.T], axis=2))
    vals = eval_fd([0.3], std_fd(multi))
    np.testing.assert_allclose(vals[0, 0], [np.std(a, ddof=1), 2 * np.std(a, ddof=1)], rtol=1e-12)
    with pytest.raises(ValueError, match="at least two curves"):
        std_fd(FDataBasis(b, coefs[:1]))


def test_eval_penalty_fourier_derivative_closed_form():
    b = FourierBasis((0, 2 * np.pi), 7)
    np.testing.assert_allclose(eval_penalty(b, 2), np.diag([0, 1, 1, 16, 16, 81, 81]), atol=1e-10)
    with pytest.raises(TypeError, match="scalar scikit-fda Basis"):
        eval_penalty(VectorValuedBasis([b, b]))


def test_r_layout_round_trip_and_errors():
    b = BSplineBasis((0, 1), 5)
    c2 = np.arange(15.0).reshape(5, 3)
    assert np.array_equal(coefs_to_r(fd_from_r(b, c2)), c2)
    c3 = np.arange(30.0).reshape(5, 3, 2)
    fd3 = fd_from_r(b, c3)
    # scikit-fda's VectorValuedBasis concatenates the variables' coefficients
    np.testing.assert_array_equal(fd3.coefficients[1], np.concatenate([c3[:, 1, 0], c3[:, 1, 1]]))
    assert np.array_equal(coefs_to_r(fd3), c3)
    assert coefs_to_r(fd_from_r(b, np.ones(5))).shape == (5, 1)
    with pytest.raises(ValueError, match="nbasis = 5"):
        fd_from_r(b, np.ones((4, 2)))
    with pytest.raises(TypeError, match="scalar scikit-fda Basis"):
        fd_from_r(VectorValuedBasis([b, b]), np.ones((5, 2)))
    with pytest.raises(ValueError, match="different component bases"):
        coefs_to_r(FDataBasis(VectorValuedBasis([b, FourierBasis((0, 1), 5)]), np.ones((1, 10))))
    with pytest.raises(TypeError, match="FDataBasis"):
        coefs_to_r(np.ones((5, 2)))
