"""Tests of ``mocapfda.rfda._rmode``: R fda 6.3.0's numerical inner products.

Expected values come from closed forms, Gauss-Legendre quadrature of
scikit-fda's own basis evaluation, brute-force Romberg tables written here, or
R outputs recorded once with R 4.2.2 / fda 6.3.0 (``R_RECORDED`` below; the R
calls are listed next to it).  The live tests at the end re-run R through rpy2
and skip when R's fda cannot be loaded.
"""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest
from numpy.polynomial.legendre import leggauss
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation import FDataBasis
from skfda.representation.basis import (
    BSplineBasis,
    ConstantBasis,
    FourierBasis,
    MonomialBasis,
    VectorValuedBasis,
)

from mocapfda.rfda._rmode import r_eval_basis, r_eval_penalty, r_inprod

# --------------------------------------------------------------------------
# independent references
# --------------------------------------------------------------------------


def harmonic_acceleration(width: float) -> LinearDifferentialOperator:
    omega = 2 * np.pi / width
    return LinearDifferentialOperator(weights=[0.0, omega**2, 0.0, 1.0])


def gauss_legendre_gram(basis, lfd, breaks, npts: int = 20) -> np.ndarray:
    """int (L b_i)(L b_j) by Gauss-Legendre per interval, scikit-fda evaluation."""
    xg, wg = leggauss(npts)
    lo, hi = np.asarray(breaks[:-1]), np.asarray(breaks[1:])
    x = ((hi - lo)[:, None] / 2 * xg + (hi + lo)[:, None] / 2).ravel()
    w = ((hi - lo)[:, None] / 2 * wg).ravel()
    op = LinearDifferentialOperator(lfd) if isinstance(lfd, int) else lfd
    vals = op(basis)(x)[..., 0]
    return (vals * w) @ vals.T


def relmax(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def trapezoid_levels(f, lo: float, hi: float, nlevels: int) -> list[float]:
    """Trapezoid sums with 2, 3, 5, 9, ... equally spaced points (brute force)."""
    return [
        float(np.trapezoid(f(np.linspace(lo, hi, 2**j + 1)), np.linspace(lo, hi, 2**j + 1))) for j in range(nlevels)
    ]


def extrapolate_to_zero(levels: list[float], first: int) -> float:
    """Polynomial in h^2 through 5 trapezoid levels, evaluated at h = 0 (Lagrange)."""
    h2 = np.array([4.0 ** (-j) for j in range(first, first + 5)])
    vals = np.array(levels[first : first + 5])
    weights = [np.prod([-h2[m] / (h2[k] - h2[m]) for m in range(5) if m != k]) for k in range(5)]
    return float(np.dot(weights, vals))


# --------------------------------------------------------------------------
# recorded R 4.2.2 / fda 6.3.0 outputs
#   f5 <- create.fourier.basis(c(0, 1), 5); b6 <- create.bspline.basis(c(0, 1), 6, 4)
#   rk <- create.bspline.basis(c(0, 1), 8, 3, c(0, .2, .4, .4, .6, .6, .8, 1))
#   ha <- vec2Lfd(c(0, (2 * pi)^2, 0), c(0, 1))
#   inprod_fourier5 = inprod(f5, f5);  inprod_bspline6 = inprod(b6, b6)
#   inprod_bspline6_d2 = inprod(b6, b6, 2, 2)
#   penalty_fourier5_harmacc = eval.penalty(f5, ha);  penalty_bspline6_d2 = eval.penalty(b6, 2)
#   inprod_repknots_rng = inprod(rk, rk, rng = c(0.5, 0.9))
#   penalty_repknots_d1 = eval.penalty(rk, 1);  inprod_fourier5_bspline6 = inprod(f5, b6)
#   inprod_repknots_rng_backwards = inprod(rk, rk, rng = c(0.3, 0.5))
#     (R 4.2.2's `&&` keeps both splits 0.4, 0.6, so the last piece runs from 0.6 back to 0.5)
# --------------------------------------------------------------------------

R_RECORDED = {
    "inprod_repknots_rng_backwards": np.array(
        [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0003125000000000007, 0.002187500000000004, 0.0016666666666666687, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.002187500000000004, 0.017395833333333357, 0.01791666666666668, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                0.0,
                0.0016666666666666687,
                0.01791666666666668,
                0.07749999979999994,
                0.016249999999999994,
                0.0033333333333333344,
                0.0,
                0.0,
                0.0,
            ],
            [0.0, 0.0, 0.0, 0.016249999999999994, 0.013333333333333338, 0.0037499999980939273, 0.0, 0.0, 0.0],
            [
                0.0,
                0.0,
                0.0,
                0.0033333333333333344,
                0.0037499999980939273,
                0.0012499998076242816,
                -1.9060761676458305e-12,
                -2.3825954075875725e-22,
                0.0,
            ],
            [0.0, 0.0, 0.0, 0.0, 0.0, -1.9060761676458305e-12, -1.9060763265465763e-21, -2.3825956062135228e-31, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, -2.3825954075875725e-22, -2.3825956062135228e-31, -2.9782447553047986e-41, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ]
    ),
    "inprod_fourier5": np.array(
        [
            [
                0.9999999999999998,
                4.585481783140746e-17,
                -3.854214082565472e-17,
                -4.7939581473456976e-18,
                -3.309557223214234e-17,
            ],
            [
                4.585481783140746e-17,
                0.9999999999999998,
                3.537072192469544e-17,
                5.210629305377416e-17,
                -4.62226269601521e-17,
            ],
            [
                -3.854214082565472e-17,
                3.537072192469544e-17,
                0.9999999999999998,
                -1.2527010702171578e-18,
                -1.3503277856409072e-16,
            ],
            [
                -4.7939581473456976e-18,
                5.210629305377416e-17,
                -1.2527010702171578e-18,
                0.9999986167306428,
                5.910924407081337e-17,
            ],
            [
                -3.309557223214234e-17,
                -4.62226269601521e-17,
                -1.3503277856409072e-16,
                5.910924407081337e-17,
                1.0000013832693568,
            ],
        ]
    ),
    "inprod_bspline6": np.array(
        [
            [0.04761917926350227, 0.029165943904417235, 0.0061510784530283465, 0.0003971317123854749, 0.0, 0.0],
            [
                0.029165943904417235,
                0.0738118800529245,
                0.05208217578107903,
                0.011458087141106441,
                0.0001485797871394651,
                0.0,
            ],
            [
                0.0061510784530283465,
                0.05208217578107903,
                0.10892859611190665,
                0.070982930800494,
                0.01145808714110644,
                0.00039713171238547505,
            ],
            [
                0.0003971317123854749,
                0.011458087141106441,
                0.070982930800494,
                0.10892859611190661,
                0.052082175781079015,
                0.006151078453028347,
            ],
            [
                0.0,
                0.0001485797871394651,
                0.01145808714110644,
                0.052082175781079015,
                0.0738118800529245,
                0.029165943904417235,
            ],
            [0.0, 0.0, 0.00039713171238547505, 0.006151078453028347, 0.029165943904417235, 0.04761917926350227],
        ]
    ),
    "inprod_bspline6_d2": np.array(
        [
            [323.4010084033613, -444.45176470588234, 93.9509243697479, 27.09983193277311, 0.0, 0.0],
            [-444.45176470588234, 646.2404621848739, -181.46382352941177, -30.374999999999993, 10.050126050420166, 0.0],
            [
                93.9509243697479,
                -181.46382352941177,
                121.38768907563025,
                -30.59962184873948,
                -30.374999999999996,
                27.099831932773103,
            ],
            [
                27.09983193277311,
                -30.374999999999993,
                -30.59962184873948,
                121.38768907563022,
                -181.46382352941166,
                93.95092436974787,
            ],
            [0.0, 10.050126050420166, -30.374999999999996, -181.46382352941166, 646.2404621848735, -444.4517647058821],
            [0.0, 0.0, 27.099831932773103, 93.95092436974787, -444.4517647058821, 323.4010084033612],
        ]
    ),
    "penalty_fourier5_harmacc": np.array(
        [
            [0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 8.738495540868886e-28, 3.3798996871033875e-29, -2.760311783409852e-13, 4.9274725948728665e-12],
            [0.0, 3.3798996871033875e-29, 6.052230649377207e-28, 5.648553383450189e-12, -3.6408138604183805e-12],
            [0.0, -2.760311783409852e-13, 5.648553383450189e-12, 2215043.765995428, -1.855634833983615e-10],
            [0.0, 4.9274725948728665e-12, -3.6408138604183805e-12, -1.855634833983615e-10, 2215037.637999573],
        ]
    ),
    "penalty_bspline6_d2": np.array(
        [
            [324.0, -445.5, 94.5, 27.0, 0.0, 0.0],
            [-445.5, 648.0, -182.25, -30.375000000000007, 10.124999999999996, 0.0],
            [94.5, -182.25, 121.5, -30.37499999999998, -30.375000000000014, 26.999999999999986],
            [27.0, -30.375000000000007, -30.37499999999998, 121.49999999999989, -182.2499999999999, 94.49999999999986],
            [0.0, 10.124999999999996, -30.375000000000014, -182.2499999999999, 647.9999999999998, -445.4999999999997],
            [0.0, 0.0, 26.999999999999986, 94.49999999999986, -445.4999999999997, 323.9999999999997],
        ]
    ),
    "inprod_repknots_rng": np.array(
        [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.001250000000000001, 0.003749991354566519, 0.003333341978766814, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.003749991354566519, 0.013333367915067257, 0.01625004322716741, 0.0, 0.0, 0.0],
            [
                0.0,
                0.0,
                0.0,
                0.003333341978766814,
                0.01625004322716741,
                0.0787497579278625,
                0.023333376560500746,
                0.003333341978766818,
                0.0,
            ],
            [
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.023333376560500746,
                0.06635420989383409,
                0.037812478386416284,
                0.0016666709893834054,
            ],
            [
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.003333341978766818,
                0.037812478386416284,
                0.04927085062420029,
                0.00541666234394992,
            ],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0016666709893834054, 0.00541666234394992, 0.0012499999999999976],
        ]
    ),
    "penalty_repknots_d1": np.array(
        [
            [6.666666656666666, -4.999993073653222, -1.6666735830134451, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                -4.999993073653222,
                6.666638991279553,
                2.7665387114679708e-05,
                -1.6666735830134454,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                -1.6666735830134451,
                2.7665387114679708e-05,
                6.666638991279552,
                -4.999993073653221,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [
                0.0,
                -1.6666735830134454,
                -4.999993073653221,
                13.33333331333333,
                -3.3333333233333318,
                -3.3333333333333335,
                0.0,
                0.0,
                0.0,
            ],
            [0.0, 0.0, 0.0, -3.3333333233333318, 6.666666646666666, -3.333333323333333, 0.0, 0.0, 0.0],
            [
                0.0,
                0.0,
                0.0,
                -3.3333333333333335,
                -3.333333323333333,
                13.333333313333327,
                -4.999993073653216,
                -1.6666735830134454,
                0.0,
            ],
            [
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                -4.999993073653216,
                6.666638991279548,
                2.7665387114129567e-05,
                -1.6666735830134454,
            ],
            [
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                -1.6666735830134454,
                2.7665387114129567e-05,
                6.666638991279551,
                -4.99999307365322,
            ],
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.6666735830134454, -4.99999307365322, 6.666666656666667],
        ]
    ),
    "inprod_fourier5_bspline6": np.array(
        [
            [
                0.08333333333333331,
                0.16666666666666663,
                0.24999999999999994,
                0.2499999999999999,
                0.1666666666666666,
                0.08333333333333334,
            ],
            [
                0.04451040531818602,
                0.17537609550572317,
                0.13249512982248587,
                -0.13249512982248574,
                -0.17537609550572317,
                -0.044510405318186064,
            ],
            [
                0.10190342977764419,
                0.06347052843489874,
                -0.16537395821254292,
                -0.16537395821254292,
                0.06347052843489866,
                0.10190342977764415,
            ],
            [
                0.06609033243512073,
                0.07564689535306199,
                -0.037157440411962284,
                0.037157440411962256,
                -0.07564689535306195,
                -0.0660903324351208,
            ],
            [
                0.06682336980291032,
                -0.05649323877480573,
                -0.010329152908961973,
                -0.010329152908961917,
                -0.056493238774805735,
                0.06682336980291027,
            ],
        ]
    ),
}

F5 = FourierBasis((0.0, 1.0), n_basis=5)
B6 = BSplineBasis((0.0, 1.0), n_basis=6, order=4)
RK = BSplineBasis((0.0, 1.0), order=3, knots=[0, 0.2, 0.4, 0.4, 0.6, 0.6, 0.8, 1])

RECORDED_CASES = {
    "inprod_fourier5": lambda: r_inprod(F5, F5),
    "inprod_bspline6": lambda: r_inprod(B6, B6),
    "inprod_bspline6_d2": lambda: r_inprod(B6, B6, 2, 2),
    "penalty_fourier5_harmacc": lambda: r_eval_penalty(F5, harmonic_acceleration(1.0)),
    "penalty_bspline6_d2": lambda: r_eval_penalty(B6, 2),
    "inprod_repknots_rng": lambda: r_inprod(RK, RK, rng=(0.5, 0.9)),
    "penalty_repknots_d1": lambda: r_eval_penalty(RK, 1),
    "inprod_fourier5_bspline6": lambda: r_inprod(F5, B6),
    "inprod_repknots_rng_backwards": lambda: r_inprod(RK, RK, rng=(0.3, 0.5)),
}


@pytest.mark.parametrize("name", sorted(RECORDED_CASES))
def test_matches_recorded_r_output(name: str) -> None:
    mine = RECORDED_CASES[name]()
    expected = R_RECORDED[name]
    assert mine.shape == expected.shape
    assert relmax(mine, expected) < 1e-13


# --------------------------------------------------------------------------
# R's numbers are inexact in the documented way, and symmetric
# --------------------------------------------------------------------------


@pytest.mark.parametrize("nbasis", [19, 21])
def test_fourier_gram_has_rs_romberg_error(nbasis: int) -> None:
    gram = r_inprod(FourierBasis((0.0, 20.0), n_basis=nbasis), FourierBasis((0.0, 20.0), n_basis=nbasis))
    err = np.abs(gram - np.eye(nbasis)).max()  # exact: orthonormal over one period
    assert 1e-7 < err < 1e-5
    np.testing.assert_array_equal(gram, gram.T)


def test_fourier_gram_penalty_is_closed_form() -> None:
    # eval.penalty(basis, 0) takes fourierpen's closed form, unlike inprod
    np.testing.assert_allclose(r_eval_penalty(FourierBasis((0.0, 20.0), n_basis=21), 0), np.eye(21), atol=1e-15)


def test_harmonic_acceleration_penalty_near_closed_form() -> None:
    omega = 2 * np.pi
    k = np.repeat(np.arange(1, 11), 2)
    exact = np.diag(np.r_[0.0, omega**6 * k**2 * (1 - k**2) ** 2])
    pen = r_eval_penalty(FourierBasis((0.0, 1.0), n_basis=21), harmonic_acceleration(1.0))
    rel = relmax(pen, exact)
    assert 1e-6 < rel < 1e-3  # R integrates numerically here: ~1e-4 of the largest entry
    np.testing.assert_array_equal(pen, pen.T)


def test_bspline_gram_inprod_close_to_exact_but_not_exact() -> None:
    basis = BSplineBasis((0.0, 1.0), n_basis=30, order=4)
    exact = gauss_legendre_gram(basis, 0, np.asarray(basis.knots))
    via_inprod = r_inprod(basis, basis)
    assert 1e-7 < relmax(via_inprod, exact) < 1e-3
    # bsplinepen's polynomial branch is exact
    assert relmax(r_eval_penalty(basis, 0), exact) < 1e-13


@pytest.mark.parametrize("nderiv", [0, 1, 2])
def test_bspline_exact_penalty_nonuniform_knots(nderiv: int) -> None:
    knots = np.sort(np.r_[0.0, 3.0, np.random.default_rng(5).uniform(0, 3, 9)])
    basis = BSplineBasis((0.0, 3.0), order=5, knots=knots)
    exact = gauss_legendre_gram(basis, nderiv, knots)
    assert relmax(r_eval_penalty(basis, nderiv), exact) < 1e-12


def test_polynomial_integrands_are_integrated_exactly() -> None:
    # 5 trapezoid levels extrapolated in h^2 are exact for degree <= 9
    basis = MonomialBasis(domain_range=(0.0, 2.0), n_basis=5)
    i = np.arange(5)
    exact = 2.0 ** (i[:, None] + i[None, :] + 1) / (i[:, None] + i[None, :] + 1)
    assert relmax(r_inprod(basis, basis), exact) < 1e-14


def test_result_is_rombergs_extrapolation_of_trapezoid_levels() -> None:
    # the sin(k w t) sin(k w t) entry of a Fourier Gram: R's answer is the
    # 5-level extrapolation of some trapezoid levels, and not the exact 1
    basis = FourierBasis((0.0, 1.0), n_basis=5)
    got = r_inprod(basis, basis)[3, 3]

    def f(x):
        return (np.sin(4 * np.pi * x) / np.sqrt(0.5)) ** 2

    levels = trapezoid_levels(f, 0.0, 1.0, 14)
    candidates = [extrapolate_to_zero(levels, first) for first in range(10)]
    assert min(abs(c - got) for c in candidates) < 1e-13
    assert abs(got - 1.0) > 1e-7


def test_fd_objects_with_coefficients_equal_coef_transforms() -> None:
    # with coefficients R integrates the curves themselves; the result is
    # close to C1' G C2 but its own Romberg run (stopping on curve values)
    rng = np.random.default_rng(3)
    fb = FourierBasis((0.0, 1.0), n_basis=9)
    bb = BSplineBasis((0.0, 1.0), n_basis=8, order=4)
    c1, c2 = rng.normal(size=(9, 6)), rng.normal(size=(8, 3))
    scores = r_inprod(fb, bb, coef1=c1, coef2=c2)
    exact = c1.T @ gauss_legendre_gram_cross(fb, bb) @ c2
    assert scores.shape == (6, 3)
    assert relmax(scores, exact) < 1e-4
    fd1 = FDataBasis(fb, c1.T)
    fd2 = FDataBasis(bb, c2.T)
    np.testing.assert_array_equal(r_inprod(fd1, fd2), scores)


def gauss_legendre_gram_cross(b1, b2, npts: int = 40) -> np.ndarray:
    xg, wg = leggauss(npts)
    edges = np.linspace(0.0, 1.0, 17)
    x = np.concatenate([(b - a) / 2 * xg + (a + b) / 2 for a, b in pairwise(edges)])
    w = np.concatenate([(b - a) / 2 * wg for a, b in pairwise(edges)])
    return (b1(x)[..., 0] * w) @ b2(x)[..., 0].T


def test_zero_coefficients_give_zeros() -> None:
    out = r_inprod(F5, B6, coef1=np.zeros((5, 2)), coef2=np.ones((6, 3)))
    np.testing.assert_array_equal(out, np.zeros((2, 3)))


def test_default_second_argument_is_rs_constant() -> None:
    # R: inprod(fd) integrates against 1/sqrt(width) for a Fourier basis
    fb = FourierBasis((0.0, 4.0), n_basis=5)
    got = r_inprod(fb, None)
    exact_integrals = np.array([4.0 / np.sqrt(4.0), 0, 0, 0, 0])  # const = 1/sqrt(4)
    np.testing.assert_allclose(got[:, 0], exact_integrals / np.sqrt(4.0), atol=1e-5)
    mono = MonomialBasis(domain_range=(0.0, 2.0), n_basis=3)
    np.testing.assert_allclose(r_inprod(mono, None)[:, 0], [2.0, 2.0, 8.0 / 3.0], rtol=1e-14)


# --------------------------------------------------------------------------
# R's quirks, reproduced on purpose
# --------------------------------------------------------------------------


def test_fourierpen_integrates_over_one_period_only() -> None:
    basis = FourierBasis((0.0, 2.0), n_basis=7, period=1.0)  # two periods
    true_gram = gauss_legendre_gram(basis, 0, np.linspace(0.0, 2.0, 9))
    np.testing.assert_allclose(true_gram, 2 * np.eye(7), atol=1e-12)
    np.testing.assert_allclose(r_eval_penalty(basis, 0), np.eye(7), atol=1e-15)


def test_constant_basis_ignores_derivatives_like_r() -> None:
    const = ConstantBasis(domain_range=(0.0, 3.0))
    assert r_inprod(const, const, 1, 1)[0, 0] == pytest.approx(3.0, rel=1e-14)
    assert r_eval_penalty(const, 2)[0, 0] == 3.0


def test_bspline_without_interior_knots_uses_monomial_penalty() -> None:
    basis = BSplineBasis((0.0, 1.0), n_basis=4, order=4)  # Bernstein polynomials
    i = np.arange(4)
    monomial_gram = 1.0 / (i[:, None] + i[None, :] + 1)  # int_0^1 t^i t^j
    np.testing.assert_allclose(r_eval_penalty(basis, 0), monomial_gram, rtol=1e-15)
    bernstein_gram = gauss_legendre_gram(basis, 0, [0.0, 1.0])
    assert relmax(monomial_gram, bernstein_gram) > 0.5


def test_right_end_highest_derivative_is_zero_like_r() -> None:
    basis = BSplineBasis((0.0, 1.0), n_basis=8, order=4)
    x = np.array([0.3, 1.0])
    ours = r_eval_basis(x, basis, 3)
    skfda_vals = basis.derivative(order=3)(x)[..., 0].T
    np.testing.assert_allclose(ours[0], skfda_vals[0], rtol=1e-12)
    np.testing.assert_array_equal(ours[1], np.zeros(8))
    assert np.abs(skfda_vals[1]).max() > 1.0  # scikit-fda: the left limit


def test_monomial_second_derivative_keeps_rs_factor() -> None:
    # fda 6.3.0's monomial(): D^2 t^3 = 3 * (3 - 2) t = 3t (true: 6t); D^2 t^2 = 0
    basis = MonomialBasis(domain_range=(0.0, 2.0), n_basis=4)
    x = np.array([0.5, 1.5])
    got = r_eval_basis(x, basis, 2)
    np.testing.assert_allclose(got, np.column_stack([0 * x, 0 * x, 0 * x, 3 * x]), rtol=1e-15)


def test_non_convergence_warns_and_returns_last_estimate(monkeypatch: pytest.MonkeyPatch) -> None:
    from mocapfda.rfda import _rmode

    monkeypatch.setattr(_rmode, "_EPS", 0.0)  # the stopping test can never pass
    basis = MonomialBasis(domain_range=(0.0, 1.0), n_basis=2)
    with pytest.warns(RuntimeWarning, match="did not converge in 15 rounds"):
        got = r_inprod(basis, basis)
    np.testing.assert_allclose(got, [[1.0, 0.5], [0.5, 1.0 / 3.0]], rtol=1e-13)


def test_integrand_outside_second_range_is_an_error() -> None:
    # R's eval.fd makes values outside basis2's range NA and inprod then stops
    wide = FourierBasis((0.0, 2.0), n_basis=3)
    with pytest.raises(ValueError, match="NaN"):
        r_inprod(wide, F5)


# --------------------------------------------------------------------------
# basis conventions: R's evaluation vs scikit-fda's
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "basis",
    [
        FourierBasis((0.0, 1.0), n_basis=7),
        FourierBasis((-1.0, 3.0), n_basis=9, period=3.0),
        BSplineBasis((0.0, 2.0), n_basis=9, order=4),
        BSplineBasis((0.0, 1.0), order=3, knots=[0, 0.3, 0.3, 0.5, 1]),
        MonomialBasis(domain_range=(0.0, 2.0), n_basis=4),
    ],
    ids=["fourier", "fourier-period", "bspline", "bspline-repeated", "monomial"],
)
@pytest.mark.parametrize("nderiv", [0, 1])
def test_evaluation_matches_scikit_fda(basis, nderiv: int) -> None:
    lo, hi = basis.domain_range[0]
    x = np.linspace(lo, hi, 23)
    expected = basis.derivative(order=nderiv)(x)[..., 0].T
    scale = max(1.0, float(np.abs(expected).max()))
    np.testing.assert_allclose(r_eval_basis(x, basis, nderiv), expected, atol=1e-13 * scale)


def test_operator_evaluation_is_weighted_sum_of_derivatives() -> None:
    basis = FourierBasis((0.0, 1.0), n_basis=5)
    weight = FDataBasis(MonomialBasis(domain_range=(0.0, 1.0), n_basis=2), [[0.5, 2.0]])
    op = LinearDifferentialOperator(weights=[weight, 3.0, 1.0])
    x = np.linspace(0.0, 1.0, 11)
    expected = (
        (0.5 + 2.0 * x)[:, None] * basis(x)[..., 0].T
        + 3.0 * basis.derivative(order=1)(x)[..., 0].T
        + basis.derivative(order=2)(x)[..., 0].T
    )
    np.testing.assert_allclose(r_eval_basis(x, basis, op), expected, rtol=1e-12, atol=1e-10)


# --------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------


def test_unsupported_basis_is_a_type_error() -> None:
    vector = VectorValuedBasis([F5, F5])
    with pytest.raises((TypeError, ValueError), match="univariate|no R fda counterpart"):
        r_inprod(vector, vector)
    with pytest.raises(TypeError, match="scikit-fda basis"):
        r_eval_penalty("fourier")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("lfd", "error", "match"),
    [
        (-1, ValueError, "non-negative"),
        (1.5, TypeError, "int derivative order"),
        (LinearDifferentialOperator(weights=[0.0, 0.0, 3.0]), ValueError, "highest derivative must be the constant 1"),
        (LinearDifferentialOperator(weights=[np.sin, 1.0]), TypeError, "number or an FDataBasis"),
    ],
)
def test_bad_operators(lfd, error, match: str) -> None:
    with pytest.raises(error, match=match):
        r_inprod(F5, F5, lfd, 0)


def test_bad_coefficients_and_ranges() -> None:
    with pytest.raises(ValueError, match=r"\(nbasis, ncurves\) = \(5, n\)"):
        r_inprod(F5, F5, coef1=np.ones((3, 5)))
    with pytest.raises(ValueError, match="NaN"):
        r_inprod(F5, F5, coef1=np.full((5, 1), np.nan))
    with pytest.raises(ValueError, match="outside basis1's range"):
        r_inprod(F5, F5, rng=(-0.5, 0.5))
    with pytest.raises(ValueError, match="increasing"):
        r_inprod(F5, F5, rng=(0.7, 0.2))
    with pytest.raises(ValueError, match="do not pass coef"):
        r_inprod(FDataBasis(F5, np.eye(5)), F5, coef1=np.eye(5))
    with pytest.raises(ValueError, match="1-D"):
        r_eval_basis(np.zeros((2, 2)), F5)
    with pytest.raises(ValueError, match="sub-range"):
        r_eval_penalty(B6, 2, rng=(0.5, 2.0))


def test_penalty_orders_r_refuses() -> None:
    with pytest.raises(ValueError, match="raise the order to 5"):
        r_eval_penalty(B6, 3)  # D^3 of cubic splines: R stops
    with pytest.raises(ValueError, match="cannot penalise derivative 4"):
        r_eval_penalty(B6, 4)


# --------------------------------------------------------------------------
# live R (skipped without R's fda)
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rfda():
    # R is started through the crosscheck bridge, the project's one way in:
    # it gives the install help when R or fda is missing, and undoes rpy2's
    # change to the loader path that Python subprocesses of later tests need.
    from crosscheck.rbridge import r_status

    ok, why = r_status(require_fda=True)
    if not ok:
        pytest.skip(f"R package fda not available: {why}")
    import rpy2.robjects as ro
    from rpy2.robjects.packages import importr

    return ro, importr("fda")


def _r_basis(ro, fda, basis):
    lo, hi = (float(v) for v in basis.domain_range[0])
    rng = ro.FloatVector([lo, hi])
    if isinstance(basis, FourierBasis):
        return fda.create_fourier_basis(rng, float(basis.n_basis), float(basis.period))
    return fda.create_bspline_basis(
        rng,
        float(basis.n_basis),
        float(basis.order),
        ro.FloatVector([float(k) for k in basis.knots]),
    )


def _r_lfd(ro, fda, lfd):
    if isinstance(lfd, int):
        return fda.int2Lfd(lfd)
    return fda.vec2Lfd(ro.FloatVector([float(w) for w in lfd.weights[:-1]]))


LIVE_CASES = [
    ("fourier19", FourierBasis((0.0, 20.0), n_basis=19), 0),
    ("fourier21-harmacc", FourierBasis((0.0, 1.0), n_basis=21), harmonic_acceleration(1.0)),
    ("fourier-period", FourierBasis((0.0, 1.0), n_basis=9, period=0.8), 2),
    ("bspline30", BSplineBasis((0.0, 1.0), n_basis=30, order=4), 0),
    ("bspline30-d2", BSplineBasis((0.0, 1.0), n_basis=30, order=4), 2),
    ("bspline-order6-harmacc", BSplineBasis((0.0, 1.0), n_basis=20, order=6), harmonic_acceleration(1.0)),
    ("bspline-repeated-d1", BSplineBasis((0.0, 1.0), order=4, knots=[0, 0.2, 0.4, 0.4, 0.7, 1]), 1),
    ("bspline-order1", BSplineBasis((0.0, 1.0), n_basis=12, order=1), 0),
]


@pytest.mark.live_r
@pytest.mark.parametrize(("name", "basis", "lfd"), LIVE_CASES, ids=[c[0] for c in LIVE_CASES])
def test_live_r_inprod_and_eval_penalty(rfda, name, basis, lfd) -> None:
    ro, fda = rfda
    rb, rl = _r_basis(ro, fda, basis), _r_lfd(ro, fda, lfd)
    expected = np.asarray(fda.inprod(rb, rb, rl, rl))
    assert relmax(r_inprod(basis, basis, lfd, lfd), expected) < 1e-12
    expected_pen = np.asarray(fda.eval_penalty(rb, rl))
    assert relmax(r_eval_penalty(basis, lfd), expected_pen) < 1e-12


@pytest.mark.live_r
def test_live_r_scores_with_coefficients(rfda) -> None:
    ro, fda = rfda
    rng = np.random.default_rng(11)
    fb = FourierBasis((0.0, 1.0), n_basis=21)
    bb = BSplineBasis((0.0, 1.0), n_basis=15, order=4)
    c1, c2 = rng.normal(size=(21, 40)), rng.normal(size=(15, 4))

    def fd(coef, basis):
        mat = ro.r.matrix(ro.FloatVector(coef.ravel(order="F")), nrow=coef.shape[0])
        return fda.fd(mat, _r_basis(ro, fda, basis))

    expected = np.asarray(fda.inprod(fd(c1, fb), fd(c2, bb)))
    assert relmax(r_inprod(fb, bb, coef1=c1, coef2=c2), expected) < 1e-12
