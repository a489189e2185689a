"""Matrix products in twice the working precision through BLAS: error-free splitting (Ozaki et al. 2012).

``A @ B`` is returned as a pair ``hi + lo`` whose error in each entry is the remainder's rounding, below
``2^-106`` of ``n max|A_r| max|B^c|`` (``A_r`` row ``r`` of ``A``, ``B^c`` column ``c`` of ``B``, ``n`` the inner
dimension), plus the double-double sum's, a few ``eps^2`` of ``|A @ B|`` per product summed (measured: at most
``2^-109.6`` of ``n max|A_r| max|B^c|`` on the tests' random cases). Ogita, Rump and
Oishi's Dot2, which ``_smooth`` runs elementwise on sparse bases, bounds its error by ``n^2 eps^2 |A||B|``
entry by entry instead: the same where an entry's terms are like its row's and column's largest, weaker here
for an entry whose terms are all far below them. The refinements that use it need only the normwise bound
(a residual error ``delta`` moves the solution by ``||B^-1|| delta``). It runs at the speed of 15 BLAS products
instead of a Python loop of elementwise error-free products: a 365 x 365 x 365 product took 60 ms on one
thread here, the loop 2.1-2.6 s.

The method (Ozaki, Ogita, Oishi & Rump 2012, "Error-free transformations of matrix multiplication by using
fast routines of matrix multiplication and its applications", Numer. Algorithms 59): each row of ``A`` and
each column of ``B`` is scaled by a power of two to a largest magnitude in ``[1/2, 1)`` (exact), then cut
into slices ``A = A_1 + A_2 + ... + A_s + T_s`` whose entries are integer multiples of ``2^(-i beta)`` below
``2^beta`` of that unit. With ``2 beta + log2(n) <= 53`` every partial sum of ``A_i @ B_j`` is an integer
multiple of the unit below ``2^53`` of it: the floating-point product is exact whatever the order of
summation, blocking or FMA of the BLAS. The pairs with ``i + j <= s + 1`` are taken exactly and summed in
double-double (TwoSum); the rest, ``sum_i A_i @ T^B_(s+1-i) + T^A_s @ B``, is below ``(s + 1) n 2^(-s beta)``
of the scaled product and is taken in floating point (one BLAS product), so its rounding is
``eps (s + 1)^2 n^2 2^(-s beta)``; ``s`` is chosen so that this is below ``2^-106``.

Why not a library: numpy has no float wider than the 80-bit long double, mpmath and :mod:`fractions` are
element by element (minutes at these sizes), and none of the project's dependencies offers Ozaki's scheme; it
is a few lines over numpy's matmul.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["exact_matmul", "product_count", "slice_count", "split_bits", "two_prod", "two_sum"]

# The inner dimension is cut into chunks of at most this many terms: beta depends on the chunk's length only
# (2 beta + log2(chunk) <= 53), and the flops do not change with the chunking. 2048 is the longest chunk
# that still takes 4 slices (4096 takes 5: 21 products instead of 15).
_CHUNK = 2048

# Columns of the result per block: the slices of b and its block's remainder product are held at once,
# 2 (s + 1) copies of n x _COLUMNS (of the (K, n) map of a smooth over many points, not all n columns).
_COLUMNS = 2048

# The floating-point remainder's rounding is kept below 2^-_TARGET_BITS of the scaled product.
_TARGET_BITS = 106


def split_bits(n_terms: int) -> int:
    """``beta``, the bits per slice for products summing ``n_terms`` terms exactly: ``2 beta + log2(n) <= 53``.

    Examples
    --------
    >>> split_bits(1), split_bits(365), split_bits(4096)
    (26, 22, 20)
    """
    if n_terms < 1:
        raise ValueError(f"n_terms must be a positive integer, got {n_terms}")
    return (53 - math.ceil(math.log2(n_terms))) // 2


def slice_count(n_terms: int) -> int:
    """``s``, the slices per matrix: the remainder's rounding ``eps (s+1)^2 n^2 2^(-s beta)`` below 2^-106.

    Examples
    --------
    >>> slice_count(365)
    4
    """
    beta = split_bits(n_terms)
    s = 1
    while s * beta < _TARGET_BITS - 53 + 2 * math.log2((s + 1) * n_terms):
        s += 1
    return s


def product_count(n_inner: int) -> int:
    """The work of :func:`exact_matmul` over an inner dimension ``n_inner``, in plain ``a @ b`` products.

    The exact pairs ``s (s + 1) / 2`` and the remainder's one product of inner dimension ``(s + 1) n``.

    Examples
    --------
    >>> product_count(365)
    15
    """
    s = slice_count(max(min(n_inner, _CHUNK), 1))
    return s * (s + 1) // 2 + s + 1


def two_sum(a: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``a + b = s + e`` exactly, elementwise (Knuth's TwoSum: no ordering of the magnitudes needed).

    Examples
    --------
    >>> s, e = two_sum(np.array([1.0]), np.array([2.0**-60]))
    >>> float(s[0]), float(e[0]) == 2.0**-60
    (1.0, True)
    """
    s = a + b
    z = s - a
    return s, (a - (s - z)) + (b - z)


def two_prod(a: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``a * b = p + e`` exactly, elementwise (Dekker's product; no FMA needed).

    Examples
    --------
    >>> p, e = two_prod(np.array([1.0 + 2.0**-30]), np.array([1.0 + 2.0**-30]))
    >>> float(p[0]) == 1.0 + 2.0**-29, float(e[0]) == 2.0**-60
    (True, True)
    """
    p = a * b
    split = 134217729.0  # 2^27 + 1
    ta, tb = split * a, split * b
    ah = ta - (ta - a)
    bh = tb - (tb - b)
    al, bl = a - ah, b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def _scaled(mat: NDArray[np.float64], axis: int) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """``mat`` with each row (axis=1) or column (axis=0) scaled by a power of two to a maximum in [1/2, 1).

    Exact, except for entries more than 2^-1022 below their row's largest, which are far below the
    product's error bound. Zero rows keep exponent 0.
    """
    _, exps = np.frexp(np.max(np.abs(mat), axis=axis, keepdims=True))
    return np.ldexp(mat, -exps), exps


def _slices(mat: NDArray[np.float64], beta: int, s: int) -> tuple[list[NDArray[np.float64]], list[NDArray[np.float64]]]:
    """The slices ``mat = M_1 + ... + M_s + T_s`` of a scaled matrix (``|mat| < 1``) and the remainders ``T_i``.

    ``M_i`` holds integer multiples of ``2^(-i beta)``: ``fl(T + sigma) - sigma`` with ``sigma = 1.5 *
    2^(52 - i beta)`` rounds ``T`` to that grid, and since ``|T| <= 2^(51 - i beta)`` the sum stays in
    sigma's binade, so both operations are exact, and so is ``T - M_i``.
    """
    parts, tails = [], []
    rest = mat
    for i in range(1, s + 1):
        sigma = 1.5 * 2.0 ** (52 - i * beta)
        part = (rest + sigma) - sigma
        rest = rest - part
        parts.append(part)
        tails.append(rest)
    return parts, tails


def exact_matmul(a: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``a @ b`` in twice the working precision: ``(hi, lo)`` with ``hi = fl(hi + lo)``.

    The error of ``hi + lo`` is about ``2^-106 n max|a[r]| max|b[:, c]|`` or below in entry ``(r, c)``
    (module docstring), far below what moves the solve of a refinement that uses it.

    Parameters
    ----------
    a, b : ndarray
        Finite float matrices, ``(m, n)`` and ``(n, p)``.

    Returns
    -------
    hi, lo : ndarray
        ``(m, p)`` each; ``hi`` is ``a @ b`` rounded (to within one unit in the last place), ``lo`` the rest.

    Examples
    --------
    >>> a = np.array([[1.0, 2.0**-60], [3.0, 0.0]])
    >>> hi, lo = exact_matmul(a, np.array([[1.0], [1.0]]))
    >>> hi.ravel().tolist(), lo.ravel().tolist() == [2.0**-60, 0.0]
    ([1.0, 3.0], True)
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[0]:
        raise ValueError(f"exact_matmul needs matrices (m, n) and (n, p), got shapes {a.shape} and {b.shape}")
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise ValueError("exact_matmul needs finite matrices: remove NaN or infinite entries first")
    m, n = a.shape
    p = b.shape[1]
    if n == 0 or m == 0 or p == 0:
        return np.zeros((m, p)), np.zeros((m, p))
    a_s, ea = _scaled(a, axis=1)
    b_s, eb = _scaled(b, axis=0)
    hi = np.zeros((m, p))
    lo = np.zeros((m, p))
    for k0 in range(0, n, _CHUNK):
        k1 = min(k0 + _CHUNK, n)
        beta, s = split_bits(k1 - k0), slice_count(k1 - k0)
        a_parts, a_tails = _slices(a_s[:, k0:k1], beta, s)
        left = np.hstack([*a_parts, a_tails[-1]])  # for the remainder's one product
        for c0 in range(0, p, _COLUMNS):
            c1 = min(c0 + _COLUMNS, p)
            _add_block(a_parts, left, b_s[k0:k1, c0:c1], beta, s, hi[:, c0:c1], lo[:, c0:c1])
    hi, lo = two_sum(hi, lo)
    scale = ea + eb  # (m, 1) + (1, p)
    return np.ldexp(hi, scale), np.ldexp(lo, scale)


def _add_block(
    a_parts: list[NDArray[np.float64]],
    left: NDArray[np.float64],
    b: NDArray[np.float64],
    beta: int,
    s: int,
    hi: NDArray[np.float64],
    lo: NDArray[np.float64],
) -> None:
    """Add the scaled product of a chunk (``a``'s slices) and a block ``b`` to ``hi + lo`` in place (views)."""
    b_parts, b_tails = _slices(b.T, beta, s)  # columns of b as rows: the same grid per column
    # exact products, the largest first (level i + j), each summed into the pair by TwoSum
    for level in range(2, s + 2):
        for i in range(1, level):
            exact = a_parts[i - 1] @ b_parts[level - i - 1].T
            hi[...], err = two_sum(hi, exact)
            lo += err
    # the remainder, sum_i A_i T^B_(s+1-i) + T^A_s B, as one floating-point product
    right = np.hstack([*(b_tails[s - i] for i in range(1, s + 1)), b.T])
    lo += left @ right.T
