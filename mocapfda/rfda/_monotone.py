"""R fda 6.3.0's monotone functions ``h(x) = integral exp W`` and their derivatives.

R's ``monfn``, ``mongrad`` and ``monhess`` integrate ``exp(W)`` (times basis
functions, for the derivatives with respect to W's coefficients) by trapezoid
refinement, 1, 2, 4, ... new midpoints per round, until a Romberg (Neville)
extrapolation over the last five rounds settles, and then return the
*cumulative trapezoid* on that grid, linearly interpolated at the requested
points. The grid is therefore chosen by the coefficients alone (not by the
points), and the values carry the trapezoid error of that grid (about
``width^2 / (12 n^2) * max|h''|`` with n >= 1024 intervals). This module
re-implements that scheme (no R code copied) so that registration reproduces R;
where R has a quirk it is reproduced and named:

* ``mongrad`` tests convergence on sums over *all* points so far rather than
  the new ones (so the test is effectively never passed before round 15, its
  forced stop): reproduced.
* ``monhess`` tests convergence on one scalar, the sum over all pairs of basis
  functions, looser (1e-4) and from round 7: reproduced.

Only helpers for :mod:`._registration`; not public API.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from skfda.representation.basis import Basis, FourierBasis

from ._bases import basis_matrix, domain_of

_JMAX = 15


def zerobasis(k: int) -> NDArray[np.float64]:
    """R's ``zerobasis(k)``: k x (k-1) orthonormal columns, each summing to zero.

    The columns are Fourier functions (period k) at the points 0.5, 1.5, ...,
    k - 0.5 without the constant, each scaled to unit length.
    """
    if k > 2:
        n = k if k % 2 else k + 1  # R's create.fourier.basis raises an even nbasis
        fmat = basis_matrix(FourierBasis((0.0, float(k)), n, period=float(k)), np.arange(k) + 0.5)[:, 1:k]
    else:
        fmat = np.array([[1.0], [-1.0]])
    return fmat / np.sqrt((fmat**2).sum(axis=0))


def polint0(xa: NDArray[np.float64], ya: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """R's ``polintmat(xa, ya, 0)``: Neville extrapolation to 0, (value, last correction), per column."""
    n = xa.size
    difx = xa.astype(float)
    ns = int(np.argmin(np.abs(difx)))  # 0-based: R's 1-based index minus one
    cs = ya.astype(float).copy()
    ds = cs.copy()
    y = cs[ns].copy()
    dy = np.zeros_like(y)
    for m in range(1, n):
        for i in range(n - m):
            ho, hp = difx[i], difx[i + m]
            w = (cs[i + 1] - ds[i]) / (ho - hp)
            ds[i] = hp * w
            cs[i] = ho * w
        if 2 * ns < n - m:
            dy = cs[ns].copy()
        else:
            dy = ds[ns - 1].copy()
            ns -= 1
        y = y + dy
    return y, dy


def _level_points(lo: float, hi: float, j: int) -> NDArray[np.float64]:
    """Points R adds in round j (1-based): the two ends, then 2^(j-2) midpoints."""
    if j == 1:
        return np.array([lo, hi])
    tnm = 2.0 ** (j - 2)
    delta = (hi - lo) / tnm
    return np.asarray(lo + delta / 2 + np.arange(int(tnm)) * delta, dtype=float)


class _Grid:
    """Basis values on R's refinement grid, round by round (R's ``basislist``)."""

    def __init__(self, basis: Basis):
        self.basis = basis
        self.lo, self.hi = domain_of(basis)

    def points(self, j: int) -> NDArray[np.float64]:
        return _level_points(self.lo, self.hi, j)

    def bmat(self, j: int) -> NDArray[np.float64]:
        return basis_matrix(self.basis, self.points(j))


def _cumulate(
    points: list[NDArray[np.float64]], values: list[NDArray[np.float64]], x: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Sort the grid, cumulative trapezoid, linear interpolation at x (R's approx)."""
    t = np.concatenate(points)
    f = np.concatenate(values, axis=0)
    order = np.argsort(t, kind="stable")
    t, f = t[order], f[order]
    delta = t[1] - t[0]
    cum = delta * (np.cumsum(f, axis=0) - 0.5 * (f[:1] + f))
    if cum.ndim == 1:
        return np.interp(x, t, cum)
    return np.column_stack([np.interp(x, t, cum[:, i]) for i in range(cum.shape[1])])


def monfn(x: NDArray[np.float64], basis: Basis, coef: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``monfn(x, fd(coef, basis))``: ``integral_lo^x exp(W)``."""
    grid = _Grid(basis)
    width = grid.hi - grid.lo
    h = np.ones(_JMAX + 1)
    h[1] = 0.25
    smat = np.zeros(_JMAX + 1)
    pts = [grid.points(1)]
    fx = np.exp(grid.bmat(1) @ coef)
    vals = [fx]
    smat[0] = width * fx.sum() / 2
    tnm = 0.5
    for j in range(2, _JMAX + 1):
        tnm *= 2
        pj = grid.points(j)
        fx = np.exp(grid.bmat(j) @ coef)
        pts.append(pj)
        vals.append(fx)
        smat[j - 1] = (smat[j - 2] + width * fx.sum() / tnm) / 2
        if j >= 11:
            ss, dss = polint0(h[j - 5 : j], smat[j - 5 : j, None])
            if np.all(np.abs(dss) < 1e-5 * np.max(np.abs(ss))):
                return _cumulate(pts, vals, np.asarray(x, float))
        smat[j] = smat[j - 1]
        h[j] = 0.25 * h[j - 1]
    raise ValueError(f"No convergence after {_JMAX} steps in monfn (R's error): W is too rough")


def mongrad(x: NDArray[np.float64], basis: Basis, coef: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``mongrad``: d h(x) / d coef, shape (n, nbasis)."""
    grid = _Grid(basis)
    width = grid.hi - grid.lo
    nb = basis.n_basis
    h = np.ones(_JMAX + 1)
    h[1] = 0.25
    smat = np.zeros((_JMAX + 1, nb))
    b = grid.bmat(1)
    pts = [grid.points(1)]
    vals = [np.exp(b @ coef)[:, None] * b]
    total = vals[0].sum(axis=0)  # R sums all rows accumulated so far (its quirk)
    smat[0] = width * total / 2
    tnm = 0.5
    for j in range(2, _JMAX + 1):
        tnm *= 2
        b = grid.bmat(j)
        g = np.exp(b @ coef)[:, None] * b
        pts.append(grid.points(j))
        vals.append(g)
        total = total + g.sum(axis=0)
        smat[j - 1] = (smat[j - 2] + width * total / tnm) / 2
        if j >= 11:
            ss, dss = polint0(h[j - 5 : j], smat[j - 5 : j])
            if np.all(np.abs(dss) < 1e-5 * np.max(np.abs(ss))) or j >= _JMAX:
                return _cumulate(pts, vals, np.asarray(x, float))
        smat[j] = smat[j - 1]
        h[j] = 0.25 * h[j - 1]
    raise AssertionError("unreachable")  # pragma: no cover


def pair_index(nb: int) -> list[tuple[int, int]]:
    """R's order of the pairs (i, j), j <= i, in monhess/reghess (0-based)."""
    return [(i, j) for i in range(nb) for j in range(i + 1)]


def monhess(x: NDArray[np.float64], basis: Basis, coef: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``monhess``: d^2 h(x) / d coef_i d coef_j for R's pairs, shape (n, nb (nb+1) / 2)."""
    grid = _Grid(basis)
    width = grid.hi - grid.lo
    pairs = pair_index(basis.n_basis)
    ii = np.array([p[0] for p in pairs])
    jj = np.array([p[1] for p in pairs])
    h = np.ones(_JMAX + 1)
    h[1] = 0.25
    smat = np.zeros((_JMAX + 1, len(pairs)))
    b = grid.bmat(1)
    d2 = np.exp(b @ coef)[:, None] * b[:, ii] * b[:, jj]
    pts = [grid.points(1)]
    vals = [d2]
    smat[0] = width * d2.sum() / 2  # one scalar for all pairs, as R
    tnm = 0.5
    for j in range(2, _JMAX + 1):
        tnm *= 2
        delta = width / tnm
        b = grid.bmat(j)
        d2 = np.exp(b @ coef)[:, None] * b[:, ii] * b[:, jj]
        pts.append(grid.points(j))
        vals.append(d2)
        smat[j - 1] = (smat[j - 2] + delta * d2.sum()) / 2
        if j >= 7:
            ss, dss = polint0(h[j - 5 : j], smat[j - 5 : j])
            if np.all(np.abs(dss) < 1e-4 * np.max(np.abs(ss))) or j >= _JMAX:
                return _cumulate(pts, vals, np.asarray(x, float))
        h[j] = 0.25 * h[j - 1]
    raise AssertionError("unreachable")  # pragma: no cover
