"""A B-spline roughness penalty in twice the working precision, for refining badly conditioned smooths.

``Phi'W Phi + lambda R`` with a float ``R`` is off the exact integral by about ``eps ||R||`` in every entry,
and that rounding does not respect ``R``'s null space (the polynomials of degree below ``m``). Where
``lambda ||R||`` is many orders above the data's part of the matrix (handwrit.R: 1406 order-7 B-splines, D^5,
lambda 1e8, cond 2.5e12), the minimiser of the float criterion is off the minimiser of the integral by up to ``eps cond`` (measured
3.7e-4 of the largest coefficient with R's matrix), and R's own float penalty is not even positive on the
fitted curves (its ``c'Rc`` in exact arithmetic, summed over the 40 curves, is -1.4e-13 at R's solution and at
the exact one, where the integral is +9.5e-14). Here ``R`` is computed exactly
from the float knots (fixed-point binary with 200 fractional bits in Python integers) and handed over as the pair ``hi + lo``,
``hi = fl(R)``, ``lo = fl(R - hi)``: ``smooth_basis``'s refinement (``_smooth._ExactNormal``) then solves the
criterion ``||y - Phi c||^2 + lambda int (D^m x)^2`` itself.

Why not a library: numpy has no float wider than x86's 80-bit long double (which would leave
``1e-19 cond`` = 3e-7 here), mpmath is only a test dependency, and :mod:`fractions` took 13 s CPU at
1406 B-splines (its denominators grow with every division) where these integers take 0.3 s; paid only by
badly conditioned B-spline fits, and remembered per basis.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis

from ._kinds import kind_of
from ._kinds._bspline import BSplineKind
from ._memo import _basis_key, _lfd_key, _remembered
from ._rmode import _as_rlfd

__all__ = ["twofold_penalty"]


def twofold_penalty(
    basis: Basis, lfd: int | LinearDifferentialOperator
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """``(hi, lo)`` with ``hi + lo`` the exact ``int D^m B_i D^m B_j`` to about 1e-32, or None where not available.

    Available for B-spline bases (all functions kept, distinct interior breaks) and the plain operator
    ``D^m`` with ``m <= norder - 2``; ``hi`` is the correctly rounded integral.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> from fractions import Fraction
    >>> hi, lo = twofold_penalty(BSplineBasis((0, 1), 4, order=3), 1)
    >>> exact = Fraction(8, 3)  # int_0^1/2 (d/dt (1 - 2t)^2)^2 dt
    >>> float(hi[0, 0]) == float(exact), float(abs(Fraction(hi[0, 0]) + Fraction(lo[0, 0]) - exact)) < 1e-31
    (True, True)
    >>> twofold_penalty(BSplineBasis((0, 1), 4, order=3), 2) is None  # D^2 of quadratics: R refuses it
    True
    """
    kind = kind_of(basis)
    if not isinstance(kind, BSplineKind) or kind.keep is not None:
        return None
    rlfd = _as_rlfd(lfd)
    m, k = rlfd.nderiv, kind.norder
    breaks = np.asarray(kind.breaks, dtype=np.float64)
    if not rlfd.is_integer or m > k - 2 or breaks.size < 2 or not np.all(np.diff(breaks) > 0):
        return None
    pair = _remembered(("twofold_penalty", _basis_key(basis), _lfd_key(lfd)), lambda: _exact_pair(breaks, k, m))
    return pair[0], pair[1]


# Fixed-point binary: a number v is the integer round(v 2^_BITS) (Python ints, exact sums and products). The
# knots are first scaled by a power of two to about [0, 1] (exact), so every quantity is far above 2^-_BITS
# and each rounding (one per product or quotient) is below 1e-45 of it.
_BITS = 200


def _mul(a: Any, b: Any) -> Any:
    return (a * b) >> _BITS


def _div(a: Any, b: Any) -> Any:
    return (a << _BITS) // b


def _exact_pair(breaks: NDArray[np.float64], k: int, m: int) -> NDArray[np.float64]:
    """The (2, K, K) stack ``hi, lo`` of the penalty (see :func:`twofold_penalty`)."""
    scale = int(np.frexp(max(abs(breaks[0]), abs(breaks[-1]), breaks[-1] - breaks[0]))[1])  # 2^scale > |t|
    full = np.ldexp(np.concatenate([np.repeat(breaks[0], k - 1), breaks, np.repeat(breaks[-1], k - 1)]), -scale)
    knots = np.array([int(Fraction(float(v)) * 2**_BITS) for v in full], dtype=object)  # exact above 2^-147
    nbasis = knots.size - k
    q = k - m  # D^m of an order-k spline is an order-q spline on knots[m : len - m]
    band = _derivative_band(knots, k, m, nbasis)  # (nbasis - m, m + 1): D[r, s] multiplies c[r + s]
    nint = breaks.size - 1
    first = np.arange(nint)  # interval `first`: B_first .. B_first+k-1 and N_first .. N_first+q-1 live on it
    gloc = _local_gram(knots[m : knots.size - m], q, nint)
    # T = Gloc Dloc (q x k), Dloc[rho, i] = D[first + rho, i - rho]; local = Dloc' T (k x k)
    dloc = [[band[first + rho, i - rho] if 0 <= i - rho <= m else None for i in range(k)] for rho in range(q)]
    tmat = [[_dot([(gloc[rho][sig], dloc[sig][i]) for sig in range(q)]) for i in range(k)] for rho in range(q)]
    diags = [np.zeros(nbasis - o, dtype=object) for o in range(k)]  # exact[i, i + o]
    for a in range(k):
        for b in range(a, k):
            local = _dot([(dloc[rho][a], tmat[rho][b]) for rho in range(q)])
            if local is not None:
                diags[b - a][first + a] += local  # first + a is distinct across intervals: no repeated index
    hi = np.zeros((nbasis, nbasis))
    lo = np.zeros((nbasis, nbasis))
    denom = 2**_BITS
    back = -scale * (2 * m - 1)  # int (D_t^m f)^2 dt = 2^(-scale (2m - 1)) int (D_u^m f)^2 du, u = t 2^-scale
    for o, d in enumerate(diags):
        dh = np.array([v / denom for v in d])  # int / int: correctly rounded
        dl = np.array([(v - int(Fraction(x) * denom)) / denom for v, x in zip(d, dh, strict=True)])
        idx = np.arange(nbasis - o)
        hi[idx, idx + o] = hi[idx + o, idx] = np.ldexp(dh, back)
        lo[idx, idx + o] = lo[idx + o, idx] = np.ldexp(dl, back)
    return np.stack([hi, lo])


def _dot(terms: list[tuple[Any, Any]]) -> Any:
    """Sum of elementwise fixed-point products of per-interval object arrays, skipping absent (zero) factors."""
    out: Any = None
    for a, b in terms:
        if a is None or b is None:
            continue
        out = _mul(a, b) if out is None else out + _mul(a, b)
    return out


def _derivative_band(knots: NDArray[np.object_], k: int, m: int, nbasis: int) -> NDArray[np.object_]:
    """D^m's map from order-k coefficients to order-(k - m) ones as a band (de Boor's derivative formula).

    ``D sum c_i B_i,k = sum (k - 1)(c_i - c_(i-1)) / (t_(i+k-1) - t_i) B_i,k-1`` on the knots without their ends.
    """
    band: Any = np.full((nbasis, 1), 2**_BITS, dtype=object)
    for r in range(1, m + 1):
        order = k - r + 1
        tr = knots[r - 1 : knots.size - (r - 1)]
        n = nbasis - (r - 1)
        i = np.arange(1, n)
        a = _div(np.full(n - 1, (order - 1) << _BITS, dtype=object), tr[i + order - 1] - tr[i])
        zero = np.zeros((n, 1), dtype=object)
        shifted = np.hstack([zero, band])  # shifted[i, j] = band[i, j - 1]
        own = np.hstack([band, zero])
        band = _mul(a[:, None], shifted[1:] - own[:-1])
    return band


def _local_gram(qknots: NDArray[np.object_], q: int, nint: int) -> list[list[Any]]:
    """Per interval, ``int N_r N_s`` of its q order-q B-splines, by the closed Newton-Cotes rule on 2q - 1 points.

    That rule is exact to degree 2q - 2 (the products' degree) and its nodes and weights are rational.
    """
    npts = 2 * q - 1
    weights = [int(w * 2**_BITS) for w in _newton_cotes(npts)]
    j = np.arange(nint) + q - 1  # interval [qknots[j], qknots[j+1]]
    left, h = qknots[j], qknots[j + 1] - qknots[j]
    gram: list[list[Any]] = [[0] * q for _ in range(q)]
    for s, w in enumerate(weights):
        vals = _cox_de_boor(qknots, j, left + (h * s) // (npts - 1), q)
        wh = _mul(h, w)
        for r in range(q):
            for c in range(r, q):
                gram[r][c] = gram[r][c] + _mul(wh, _mul(vals[r], vals[c]))
    return [[gram[min(r, c)][max(r, c)] for c in range(q)] for r in range(q)]


def _newton_cotes(npts: int) -> list[Fraction]:
    """Weights on ``s / (npts - 1)``, s = 0 .. npts - 1, integrating ``u^p`` over [0, 1] exactly for p < npts."""
    nodes = [Fraction(s, npts - 1) for s in range(npts)]
    mat = [[nd**p for nd in nodes] + [Fraction(1, p + 1)] for p in range(npts)]
    for col in range(npts):  # Gauss-Jordan on a small exact system
        piv = next(r for r in range(col, npts) if mat[r][col] != 0)
        mat[col], mat[piv] = mat[piv], mat[col]
        mat[col] = [v / mat[col][col] for v in mat[col]]
        for r in range(npts):
            if r != col and mat[r][col] != 0:
                f = mat[r][col]
                mat[r] = [a - f * b for a, b in zip(mat[r], mat[col], strict=True)]
    return [mat[r][npts] for r in range(npts)]


def _cox_de_boor(t: NDArray[np.object_], j: NDArray[np.int_], x: NDArray[np.object_], q: int) -> list[Any]:
    """Values of the order-q B-splines N_(j-q+1) .. N_j at x (each interval's own polynomial piece), fixed point."""
    vals: list[Any] = [np.full(x.shape, 2**_BITS, dtype=object)] + [None] * (q - 1)
    left: list[Any] = [None] * q
    right: list[Any] = [None] * q
    for d in range(1, q):
        left[d] = x - t[j + 1 - d]
        right[d] = t[j + d] - x
        saved: Any = np.zeros(x.shape, dtype=object)
        for r in range(d):
            temp = _div(vals[r], right[r + 1] + left[d - r])
            vals[r] = saved + _mul(right[r + 1], temp)
            saved = _mul(left[d - r], temp)
        vals[d] = saved
    return vals
