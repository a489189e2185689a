"""The exact BLAS products (Ozaki et al. 2012 splitting) behind smooth_basis's refined solve, against exact rationals."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import scipy.linalg

from mocapfda.rfda import _smooth
from mocapfda.rfda._exact_products import (
    _CHUNK,
    _COLUMNS,
    _slices,
    exact_matmul,
    product_count,
    slice_count,
    split_bits,
)

EPS = 2.0**-53  # unit roundoff


def exact_product(a: np.ndarray, b: np.ndarray) -> list[list[Fraction]]:
    """``a @ b`` in rationals: every float is a Fraction exactly."""
    fa = [[Fraction(float(v)) for v in row] for row in a]
    fb = [[Fraction(float(v)) for v in row] for row in b.T]
    return [[sum((x * y for x, y in zip(ra, cb, strict=True)), Fraction(0)) for cb in fb] for ra in fa]


def worst_error(a: np.ndarray, b: np.ndarray, hi: np.ndarray, lo: np.ndarray) -> float:
    """The largest ``|hi + lo - a b|`` over ``n max|a[r]| max|b[:, c]|`` (the documented bound's scale)."""
    exact = exact_product(a, b)
    n = a.shape[1]
    worst = 0.0
    for r in range(a.shape[0]):
        for c in range(b.shape[1]):
            scale = n * np.abs(a[r]).max() * np.abs(b[:, c]).max()
            err = abs(Fraction(float(hi[r, c])) + Fraction(float(lo[r, c])) - exact[r][c])
            if scale > 0:
                worst = max(worst, float(err / Fraction(float(scale))))
            else:
                assert err == 0
    return worst


def test_products_that_float_rounds_are_exact_in_two_words() -> None:
    # (1 + l 2^-40)(1 - l 2^-40) = 1 - l^2 2^-80: the sum n - 2^-80 sum l^2 needs 80+ bits, hi + lo holds it
    n = 300
    lvals = np.arange(n, dtype=float)
    a = (1.0 + lvals * 2.0**-40)[None, :]
    b = (1.0 - lvals * 2.0**-40)[:, None]
    hi, lo = exact_matmul(a, b)
    exact = Fraction(n) - Fraction(sum(int(v) ** 2 for v in range(n)), 2**80)
    assert Fraction(float(hi[0, 0])) + Fraction(float(lo[0, 0])) == exact
    assert Fraction(float((a @ b)[0, 0])) != exact  # the float product cannot hold it (the test could fail)


def test_cancellation_leaves_the_exact_small_remainder() -> None:
    # x y - x y + t u: the float product sums 1e16-sized terms and loses t u entirely
    x, y, t, u = 1e8 + 1.0, 1e8 - 3.0, 3.0e-5, 7.0e-4
    a = np.array([[x, -x, t]])
    b = np.array([[y], [y], [u]])
    hi, lo = exact_matmul(a, b)
    exact = Fraction(t) * Fraction(u)
    err = abs(Fraction(float(hi[0, 0])) + Fraction(float(lo[0, 0])) - exact)
    assert err <= Fraction(2.0**-106) * 3 * x * y
    assert abs(float(hi[0, 0]) - float(exact)) <= 1e-15 * float(exact)


@pytest.mark.parametrize("spread", [0.0, 30.0, 300.0])
def test_random_products_within_the_documented_bound(spread: float) -> None:
    # entries over 2^-spread .. 2^spread within a row and a column: the bound is relative to the row's largest
    rng = np.random.default_rng(3)
    a = rng.normal(size=(5, 60)) * np.exp2(rng.uniform(-spread, spread, (5, 60)))
    b = rng.normal(size=(60, 4)) * np.exp2(rng.uniform(-spread, spread, (60, 4)))
    hi, lo = exact_matmul(a, b)
    assert worst_error(a, b, hi, lo) < 2.0**-106
    assert np.array_equal(hi, hi + lo)  # hi is the rounded value, lo the rest


@pytest.mark.parametrize("shift", [-1000, -900, -600, 500, 900])
def test_extreme_exponents_scale_exactly(shift: int) -> None:
    # rows of a scaled by 2^shift: the result is the unscaled one times 2^shift, bit for bit, far from 1
    rng = np.random.default_rng(4)
    a = rng.normal(size=(4, 50))
    b = rng.normal(size=(50, 3))
    hi, lo = exact_matmul(a, b)
    hi2, lo2 = exact_matmul(np.ldexp(a, shift), b)
    assert np.array_equal(hi2, np.ldexp(hi, shift))
    if shift >= -900:
        assert np.array_equal(lo2, np.ldexp(lo, shift))
        assert worst_error(np.ldexp(a, shift), b, hi2, lo2) < 2.0**-106
    else:  # the result near 1e-301: lo is subnormal, off by at most its spacing 2^-1074 (an inherent limit)
        exact = exact_product(np.ldexp(a, shift), b)
        for (r, c), v in np.ndenumerate(hi2):
            assert abs(Fraction(float(v)) + Fraction(float(lo2[r, c])) - exact[r][c]) <= Fraction(2.0**-1074)


def test_rows_of_very_different_size_each_keep_their_own_accuracy() -> None:
    # 1e-280 and 1e300 in one matrix, columns 1 and 1e-10: each entry's error relative to its own row and column
    a = np.array([[1e-280, 3e-281, -2e-280], [1e300, -7e299, 2e299], [0.0, 0.0, 0.0]]) * np.array([1.0, 1 + 2**-50, 1])
    b = np.array([[1.0 + 2**-52, 1e-10], [3.0, -1e-10], [1.0, 1e-10 * (1 + 2**-40)]])
    hi, lo = exact_matmul(a, b)
    assert worst_error(a, b, hi, lo) < 2.0**-106
    assert np.all(hi[2] == 0.0) and np.all(lo[2] == 0.0)


def test_zeros_and_empty_dimensions() -> None:
    a = np.zeros((3, 4))
    a[1, 2] = 5.0
    b = np.zeros((4, 2))
    b[2, 0] = 2.0**-30
    hi, lo = exact_matmul(a, b)
    assert np.array_equal(hi, [[0, 0], [5 * 2.0**-30, 0], [0, 0]]) and np.all(lo == 0.0)
    for shape_a, shape_b in [((3, 0), (0, 2)), ((0, 4), (4, 2)), ((3, 4), (4, 0))]:
        hi, lo = exact_matmul(np.zeros(shape_a), np.zeros(shape_b))
        assert hi.shape == lo.shape == (shape_a[0], shape_b[1]) and not hi.any() and not lo.any()


def test_long_inner_dimensions_take_narrower_slices_and_chunks() -> None:
    assert split_bits(1) == 26 and split_bits(365) == 22 and split_bits(4096) == 20
    assert 2 * split_bits(_CHUNK) + np.log2(_CHUNK) <= 53 < 2 * (split_bits(_CHUNK) + 1) + np.log2(_CHUNK)
    assert slice_count(4) < slice_count(365) <= slice_count(_CHUNK)
    assert product_count(10**6) == product_count(_CHUNK)  # the inner dimension is cut into chunks
    # n = 9000 > _CHUNK: five chunks; (1 + l 2^-40)(1 - l 2^-40) again, exact in two words
    n = 9000
    lvals = np.arange(n, dtype=float)
    a = np.vstack([1.0 + lvals * 2.0**-40, np.sin(lvals)])
    b = np.column_stack([1.0 - lvals * 2.0**-40, np.cos(lvals) * 2.0**-20])
    hi, lo = exact_matmul(a, b)
    exact = Fraction(n) - Fraction(sum(v * v for v in range(n)), 2**80)
    assert Fraction(float(hi[0, 0])) + Fraction(float(lo[0, 0])) == exact
    assert worst_error(a, b, hi, lo) < 2.0**-106


def test_wide_results_are_taken_in_column_blocks_of_the_same_accuracy() -> None:
    rng = np.random.default_rng(8)
    a = rng.normal(size=(2, 50))
    b = rng.normal(size=(50, 2 * _COLUMNS + 100)) * np.exp2(rng.uniform(-40, 40, 2 * _COLUMNS + 100))
    hi, lo = exact_matmul(a, b)
    cols = [0, _COLUMNS - 1, _COLUMNS, 2 * _COLUMNS + 99]  # either side of each block's edge
    assert worst_error(a, b[:, cols], hi[:, cols], lo[:, cols]) < 2.0**-106


def test_slices_are_on_their_grids_and_sum_back_exactly() -> None:
    rng = np.random.default_rng(5)
    mat = rng.uniform(-1, 1, (6, 7)) * np.exp2(rng.integers(-60, 0, (6, 7)))
    mat /= 2.0 * np.abs(mat).max(axis=1, keepdims=True)  # |mat| <= 1/2, as scaled
    beta, s = split_bits(365), slice_count(365)
    parts, tails = _slices(mat, beta, s)
    for i, part in enumerate(parts, start=1):
        ints = np.ldexp(part, i * beta)
        assert np.array_equal(ints, np.round(ints)) and np.abs(ints).max() <= 2.0**beta
    total = sum((Fraction(float(p[2, 3])) for p in parts), Fraction(0)) + Fraction(float(tails[-1][2, 3]))
    assert total == Fraction(float(mat[2, 3]))
    assert np.abs(tails[-1]).max() <= 2.0 ** (-s * beta - 1)


def test_bad_inputs_are_refused_with_what_to_do() -> None:
    with pytest.raises(ValueError, match=r"\(m, n\) and \(n, p\)"):
        exact_matmul(np.ones((2, 3)), np.ones((2, 3)))
    with pytest.raises(ValueError, match="finite"):
        exact_matmul(np.array([[np.nan]]), np.ones((1, 1)))
    with pytest.raises(ValueError, match="finite"):
        exact_matmul(np.ones((1, 1)), np.array([[np.inf]]))
    with pytest.raises(ValueError, match="positive integer"):
        split_bits(0)


def _small_system(seed: int) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """A small penalised system with an ill-conditioned B (phi, penalty, lambda, factor input)."""
    rng = np.random.default_rng(seed)
    n, k = 9, 6
    phi = rng.normal(size=(n, k)) * np.exp2(rng.integers(-8, 8, (n, k)))
    phi[rng.random((n, k)) < 0.2] = 0.0
    d = np.diff(np.eye(k), 2, axis=0)
    pen = d.T @ d * (1 + 1e-3 * rng.random((k, k)))
    pen = (pen + pen.T) / 2
    return phi, pen, 1e6, phi.T @ phi + 1e6 * pen


@pytest.mark.parametrize("dense", [True, False])
def test_normal_matrix_and_residual_against_exact_rationals(dense: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    """_ExactNormal's B (both routes) and its residual rhs - B m, each against the exact rational value."""
    monkeypatch.setattr(_smooth, "_dense_pays", lambda *args: dense)
    phi, pen, lam, bmat = _small_system(6)
    factor = scipy.linalg.cho_factor((bmat + bmat.T) / 2)
    exact_b = _smooth._ExactNormal(phi, phi, lam, pen, factor)
    k = phi.shape[1]
    gram = exact_product(phi.T, phi)
    fl = Fraction(lam)
    ref = [[gram[i][j] + fl * Fraction(float(pen[i, j])) for j in range(k)] for i in range(k)]
    size = max(abs(v) for row in ref for v in row)
    err_b = max(
        abs(Fraction(float(exact_b.hi[i, j])) + Fraction(float(exact_b.lo[i, j])) - ref[i][j])
        for i in range(k)
        for j in range(k)
    )
    assert err_b / size < Fraction(2.0**-100)
    # residual of a near-solution: heavy cancellation, then one rounding of the exact value
    rng = np.random.default_rng(7)
    rhs = rng.normal(size=(k, 3))
    m = scipy.linalg.cho_solve(factor, rhs)
    resid = exact_b.residual(m, rhs)
    for i in range(k):
        for c in range(3):
            bm = sum(
                (
                    (Fraction(float(exact_b.hi[i, j])) + Fraction(float(exact_b.lo[i, j]))) * Fraction(float(m[j, c]))
                    for j in range(k)
                ),
                Fraction(0),
            )
            true = Fraction(float(rhs[i, c])) - bm
            scale = Fraction(float(np.abs(exact_b.hi[i]).max() * np.abs(m[:, c]).max()))
            # one rounding of the true residual, plus the product's twice-precision error
            assert abs(Fraction(float(resid[i, c])) - true) <= 2 * EPS * abs(true) + 2.0**-100 * k * scale
    # and the float residual would not do: it is off by far more (the comparison could fail)
    float_resid = rhs - exact_b.hi @ m
    assert np.max(np.abs(float_resid - resid)) > 1e3 * EPS * np.max(np.abs(resid))
