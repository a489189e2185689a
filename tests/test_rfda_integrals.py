"""Exact Gram / penalty / cross-product matrices against scipy.integrate.quad,
and the routing of inprod="r" to the R-mode quantities each function needs."""

import numpy as np
import pytest
from scipy.integrate import quad, quad_vec
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import BSplineBasis, FDataBasis, FourierBasis

from mocapfda.rfda import (
    eval_penalty,
    fdpar,
    harmonic_acceleration,
    inprod,
    pca_fd,
    smooth_basis,
)


def _skfda_values(basis, t, weights):
    """(L phi)(t) evaluated by scikit-fda itself (independent of our basis code)."""
    funcs = FDataBasis(basis, np.eye(basis.n_basis))
    out = np.zeros(basis.n_basis)
    for order, w in enumerate(weights):
        if w:
            f = funcs.derivative(order=order) if order else funcs
            out = out + w * f(np.array([t]))[:, 0, 0]
    return out


def _quad_gram(b1, b2, w1, w2, points=None):
    lo, hi = b1.domain_range[0]
    edges = [lo] + list(points or []) + [hi]
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:]):  # smooth pieces between breaks
        f = lambda t: np.outer(_skfda_values(b1, t, w1), _skfda_values(b2, t, w2))
        total = total + quad_vec(f, a, b, epsabs=1e-13, epsrel=1e-12)[0]
    return total


CASES = [
    ("fourier D0", FourierBasis((0, 1), 5), FourierBasis((0, 1), 5), [1], [1], None),
    (
        "fourier period!=width D1",
        FourierBasis((0, 1), 5, period=0.8),
        FourierBasis((0, 1), 5, period=0.8),
        [0, 1],
        [0, 1],
        None,
    ),
    ("bspline D2", BSplineBasis((0, 1), 6), BSplineBasis((0, 1), 6), [0, 0, 1], [0, 0, 1], [1 / 3, 2 / 3]),
    ("bspline x fourier", BSplineBasis((0, 1), 5, order=3), FourierBasis((0, 1), 5), [1], [0, 1], [0.5]),
    ("two bsplines", BSplineBasis((0, 1), 5, order=3), BSplineBasis((0, 1), 6, order=4), [1], [1], [1 / 3, 0.5, 2 / 3]),
]


@pytest.mark.parametrize("name, b1, b2, w1, w2, points", CASES, ids=[c[0] for c in CASES])
def test_exact_cross_products_match_quad(name, b1, b2, w1, w2, points):
    op1 = LinearDifferentialOperator(weights=w1)
    op2 = LinearDifferentialOperator(weights=w2)
    got = inprod(b1, b2, op1, op2)
    ref = _quad_gram(b1, b2, w1, w2, points)
    np.testing.assert_allclose(got, ref, atol=1e-9 * max(1.0, np.abs(ref).max()))


def test_harmonic_acceleration_penalty_closed_form():
    # L sin(k w t) = k w (w^2 - k^2 w^2) cos(k w t): penalty diagonal (k w)^2 (w^2 - (k w)^2)^2
    width = 2.0
    b = FourierBasis((0, width), 7)
    w = 2 * np.pi / width
    k = np.repeat(np.arange(1, 4), 2)
    expected = np.diag(np.concatenate([[0.0], (k * w) ** 2 * (w**2 - (k * w) ** 2) ** 2]))
    got = eval_penalty(b, harmonic_acceleration(width))
    np.testing.assert_allclose(got, expected, atol=1e-8 * expected.max())


def test_penalty_symmetric_and_positive_semidefinite():
    p = eval_penalty(BSplineBasis((0, 1), 12), 2)
    assert np.array_equal(p, p.T)
    assert np.linalg.eigvalsh(p).min() > -1e-9 * np.abs(p).max()


def test_fd_inner_products_are_coefficient_sandwiches():
    rng = np.random.default_rng(3)
    b = BSplineBasis((0, 1), 7)
    c1, c2 = rng.normal(size=(3, 7)), rng.normal(size=(2, 7))
    f1, f2 = FDataBasis(b, c1), FDataBasis(b, c2)
    ref = np.array(
        [
            [
                quad(lambda t: f1(np.array([t]))[i, 0, 0] * f2(np.array([t]))[j, 0, 0], 0, 1, points=[0.25, 0.5, 0.75])[
                    0
                ]
                for j in range(2)
            ]
            for i in range(3)
        ]
    )
    np.testing.assert_allclose(inprod(f1, f2), ref, atol=1e-10)


def test_inprod_without_second_argument_follows_r():
    rng = np.random.default_rng(4)
    c = rng.normal(size=(2, 5))
    # B-spline: the integral
    bs = BSplineBasis((0, 2), 5)
    fd = FDataBasis(bs, c)
    ref = [quad(lambda t: fd(np.array([t]))[i, 0, 0], 0, 2, points=[2 / 3, 4 / 3])[0] for i in range(2)]
    np.testing.assert_allclose(inprod(fd)[:, 0], ref, atol=1e-12)
    # Fourier: R integrates against its one-function Fourier basis 1/sqrt(width)
    fb = FourierBasis((0, 2), 5)
    fd = FDataBasis(fb, c)
    ref = [quad(lambda t: fd(np.array([t]))[i, 0, 0], 0, 2)[0] / np.sqrt(2) for i in range(2)]
    np.testing.assert_allclose(inprod(fd)[:, 0], ref, atol=1e-12)


def test_bad_arguments():
    b = FourierBasis((0, 1), 3)
    with pytest.raises(ValueError, match="inprod must be 'exact'"):
        inprod(b, b, inprod="numeric")
    with pytest.raises(ValueError, match="different intervals"):
        inprod(b, FourierBasis((0, 2), 3))
    # a functional weight (R's Lfd with fd weights) is supported: the constant function
    # 1 (Fourier constant 1/sqrt(1) * 1) as weight equals the number 1
    fun = eval_penalty(b, LinearDifferentialOperator(weights=[FDataBasis(b, [[1.0, 0, 0]]), 1]))
    num = eval_penalty(b, LinearDifferentialOperator(weights=[1.0, 1]))
    np.testing.assert_allclose(fun, num, atol=1e-12)
    with pytest.raises(TypeError, match="weight 0 must be a number or a one-curve FDataBasis"):
        eval_penalty(b, LinearDifferentialOperator(weights=[np.sin, 1]))
    with pytest.raises(TypeError, match="FDataBasis or a scalar Basis"):
        inprod(np.eye(3))
    with pytest.raises(ValueError, match="several variables"):
        from mocapfda.rfda import fd_from_r

        inprod(fd_from_r(b, np.ones((3, 2, 2))))


class _Recorder:
    """Stand-in for mocapfda.rfda._rmode that records which R quantity is asked for."""

    def __init__(self):
        self.calls = []

    def r_inprod(self, b1, b2=None, lfd1=0, lfd2=0, *, coef1=None, coef2=None):
        self.calls.append(("inprod", b1, b2, lfd1, lfd2, coef1 is not None, coef2 is not None))
        from mocapfda.rfda._exact import exact_gram

        mat = exact_gram(b1, b2, lfd1, lfd2)
        if coef1 is not None:
            mat = np.asarray(coef1).T @ mat
        if coef2 is not None:
            mat = mat @ np.asarray(coef2)
        return mat

    def r_eval_penalty(self, basis, lfd):
        self.calls.append(("penalty", basis, lfd))
        from mocapfda.rfda._exact import exact_gram

        return exact_gram(basis, basis, lfd, lfd)


@pytest.fixture
def recorder(monkeypatch):
    import mocapfda.rfda._integrals as integrals

    rec = _Recorder()
    monkeypatch.setattr(integrals, "_rmode", lambda: rec)
    return rec


def test_r_mode_smooth_basis_uses_eval_penalty_only(recorder):
    b = FourierBasis((0, 1), 7)
    t = np.linspace(0, 1, 30)
    y = np.sin(2 * np.pi * t)[:, None] + np.zeros((1, 3))
    fit_r = smooth_basis(t, y, fdpar(b, lambda_=1e-4), inprod="r")
    assert [c[0] for c in recorder.calls] == ["penalty"]
    assert recorder.calls[0][2] == harmonic_acceleration(1.0)
    fit_e = smooth_basis(t, y, fdpar(b, lambda_=1e-4))
    np.testing.assert_allclose(fit_r.fd.coefficients, fit_e.fd.coefficients, atol=1e-12)


def test_r_mode_pca_fd_uses_rs_quantities(recorder):
    rng = np.random.default_rng(0)
    data_basis = FourierBasis((0, 1), 5)
    harm_basis = BSplineBasis((0, 1), 8)
    fd = FDataBasis(data_basis, rng.normal(size=(10, 5)))
    par = fdpar(harm_basis, 2, lambda_=1e-3)
    pca_fd(fd, 2, par, inprod="r")
    kinds = [c[0] for c in recorder.calls]
    assert kinds == ["penalty", "penalty", "inprod", "inprod"]
    assert recorder.calls[0][2] == LinearDifferentialOperator(0)  # Gram through eval.penalty(harmbasis, 0)
    assert recorder.calls[1][2] == LinearDifferentialOperator(2)
    assert recorder.calls[2][1:3] == (harm_basis, data_basis)  # Jmat = inprod(harmbasis, basisobj)
    assert recorder.calls[3][1:3] == (data_basis, harm_basis) and recorder.calls[3][5:] == (True, True)
