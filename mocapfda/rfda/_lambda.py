"""Choosing the smoothing parameter by GCV: R's ``lambda2gcv`` and a continuous search.

lambda is not unit-free: for ``L = D^m`` changing the time unit by a factor
``s`` (seconds -> milliseconds: ``s = 1000``) multiplies the equivalent lambda
by ``s^(2m - 1)`` (``s^5`` for harmonic acceleration's ``D^3`` term, which also
changes omega). Compare lambdas only for the same time axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar
from skfda.representation.basis import Basis, FDataBasis

from .._validate import check_finite, check_not_empty, real_array
from ._aliases import r_names
from ._fdpar import FdPar, as_fdpar
from ._integrals import check_mode
from ._smooth import _check_argvals, _check_weights, _check_y, _gcv, _SmoothSystem

__all__ = ["LambdaChoice", "lambda2gcv", "optimise_lambda"]

# 10 ** 308 is about the largest double: beyond, lambda overflows (and below -300 it is 0 to rounding)
_LOG10_LAMBDA_RANGE = 300.0


def _check_log10lambda(value: object, name: str) -> NDArray[np.float64]:
    """log10(lambda) values as floats: numbers, at least one, finite, within +-300 (lambda a finite double)."""
    arr = real_array(value, name, what="a number or an array of numbers (log10 of lambda)")
    check_not_empty(arr, name)
    check_finite(arr, name)
    big = np.abs(arr) > _LOG10_LAMBDA_RANGE
    if big.any():
        raise ValueError(
            f"{name} must lie in [-300, 300] (lambda = 10**{name} must be a finite double), got "
            f"{arr[big].ravel()[0]:g}; GCV optima usually lie within -10..4 for curves on a 0..1 interval"
        )
    return arr


@dataclass(frozen=True)
class LambdaChoice:
    """Result of :func:`optimise_lambda`.

    Attributes
    ----------
    lambda_ : float
        The GCV-optimal smoothing parameter.
    log10_lambda : float
    gcv : float
        Total GCV (sum over curves and variables) at ``lambda_``.
    df : float
        Degrees of freedom of the fit at ``lambda_``.
    grid_log10_lambda, grid_gcv : ndarray
        The coarse grid searched first and its total GCV.
    """

    lambda_: float
    log10_lambda: float
    gcv: float
    df: float
    grid_log10_lambda: NDArray[np.float64]
    grid_gcv: NDArray[np.float64]


class _GcvCurve:
    """R's per-curve GCV as a function of log10(lambda), reusing basis values and penalty."""

    def __init__(
        self, argvals: ArrayLike, y: ArrayLike, fdpar: FdPar | Basis | FDataBasis, wtvec: ArrayLike | None, inprod: str
    ):
        par = as_fdpar(fdpar)
        for name, value in (("argvals", argvals), ("y", y)):
            if real_array(value, name, what="a real numeric array").size == 0:
                raise ValueError(f"{name} is empty; pass at least one curve sampled at one point or more")
        t = _check_argvals(argvals, par.basis)
        self.y2d, self.shape, self.order = _check_y(y, t.size)
        self.system = _SmoothSystem(t, par, _check_weights(wtvec, t.size), check_mode(inprod))
        self.n = t.size

    def per_curve(self, log10lambda: float) -> tuple[NDArray[np.float64], float]:
        """(GCV per curve in the shape of R's ``smooth.basis(...)$gcv``, df); ``inf`` where ``df >= n``."""
        if not np.isfinite(log10lambda):
            raise ValueError(f"log10 lambda must be finite; got {log10lambda!r}")
        _, sse, df, _, _, _ = self.system.fit(self.y2d, 10.0 ** float(log10lambda))
        # R returns NULL there; inf keeps a grid rectangular and loses every minimum search
        return _gcv(sse, df, self.n, self.shape, self.order, undefined=np.inf), df

    def total(self, log10lambda: float) -> tuple[float, float]:
        """(Sum over curves and variables of the GCV, df): what a search minimises."""
        gcv, df = self.per_curve(log10lambda)
        return float(gcv.sum()), df


@r_names
def lambda2gcv(
    log10lambda: float | ArrayLike,
    argvals: ArrayLike,
    y: ArrayLike,
    fdpar: FdPar | Basis | FDataBasis,
    wtvec: ArrayLike | None = None,
    inprod: str = "exact",
) -> NDArray[np.float64]:
    """R's ``lambda2gcv``: the per-curve GCV of ``smooth_basis`` at ``lambda = 10**log10lambda``.

    As R, the result is ``smooth.basis(argvals, y, fdPar(..., lambda))$gcv``:
    one value per curve, shape ``(n_curves,)`` or ``(n_curves, n_vars)``,
    exactly as :func:`smooth_basis`'s ``gcv``. A search minimises its sum, ``np.sum(...)``
    as R's ``sum(lambda2gcv(...))``; :func:`optimise_lambda` does that.

    Unlike R, ``log10lambda`` may also be an array: the result then gains a
    leading axis over it, and the basis values and penalty are computed once
    for the whole grid. The operator and basis come from ``fdpar``; its own
    lambda is ignored. Arrays are in R's layout (points first).

    Returns
    -------
    ndarray
        ``shape(log10lambda) + shape(gcv)``; ``inf`` where ``df >= n``.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> t = np.linspace(0, 1, 41)
    >>> y = np.sin(2 * np.pi * t)[:, None] + np.random.default_rng(0).normal(0, 0.1, (41, 3))
    >>> lambda2gcv(-4, t, y, BSplineBasis((0, 1), 20)).shape    # one GCV per curve, as R
    (3,)
    >>> g = lambda2gcv([-8, -4, 0], t, y, BSplineBasis((0, 1), 20)).sum(axis=1)  # totals over a grid
    >>> g.shape, bool(g[1] < g[2])
    ((3,), True)
    """
    grid = _check_log10lambda(log10lambda, "log10lambda")
    curve = _GcvCurve(argvals, y, fdpar, wtvec, inprod)
    values = [curve.per_curve(v)[0] for v in grid.ravel()]
    return np.stack(values).reshape(grid.shape + values[0].shape)


@r_names
def optimise_lambda(
    argvals: ArrayLike,
    y: ArrayLike,
    fdpar: FdPar | Basis | FDataBasis,
    bounds: tuple[float, float] = (-10.0, 4.0),
    wtvec: ArrayLike | None = None,
    inprod: str = "exact",
    n_grid: int = 29,
) -> LambdaChoice:
    """The lambda minimising total GCV, by a grid over log10(lambda) then a bounded search.

    The criterion is the sum over curves (and variables) of R's per-curve GCV,
    R's ``sum(lambda2gcv(...))``. R has no such function (its users scan
    ``lambda2gcv`` by hand, or call ``optimize`` on that sum). The grid
    (``n_grid`` points over ``bounds``) finds the best basin; Brent's bounded
    method then refines log10(lambda) within the two neighbouring grid cells.
    lambda depends on the time units (see the module notes); ``bounds`` are in
    log10 units.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> t = np.linspace(0, 1, 41)
    >>> y = np.sin(2 * np.pi * t) + np.random.default_rng(0).normal(0, 0.1, 41)
    >>> best = optimise_lambda(t, y, BSplineBasis((0, 1), 20))
    >>> bool(best.gcv <= best.grid_gcv.min() + 1e-12), bool(3 < best.df < 20)
    (True, True)
    """
    b = _check_log10lambda(bounds, "bounds")
    if b.shape != (2,) or not b[0] < b[1]:
        raise ValueError(f"bounds must be two increasing log10 lambdas (lo, hi); got {bounds!r}")
    lo, hi = float(b[0]), float(b[1])
    if isinstance(n_grid, bool) or not isinstance(n_grid, (int, np.integer)) or n_grid < 3:
        raise ValueError(f"n_grid must be an integer >= 3; got {n_grid!r}")
    curve = _GcvCurve(argvals, y, fdpar, wtvec, inprod)
    grid = np.linspace(lo, hi, n_grid)
    values = np.array([curve.total(v)[0] for v in grid])
    if not np.any(np.isfinite(values)):
        raise ValueError(
            "GCV is undefined (df >= n) over the whole bounds; use fewer basis functions or larger lambdas"
        )
    i = int(np.nanargmin(values))
    left, right = grid[max(i - 1, 0)], grid[min(i + 1, n_grid - 1)]
    res = minimize_scalar(lambda v: curve.total(v)[0], bounds=(left, right), method="bounded", options={"xatol": 1e-6})
    best_x, best_g = (float(res.x), float(res.fun)) if res.fun <= values[i] else (float(grid[i]), float(values[i]))
    return LambdaChoice(
        lambda_=10.0**best_x,
        log10_lambda=best_x,
        gcv=best_g,
        df=curve.total(best_x)[1],
        grid_log10_lambda=grid,
        grid_gcv=values,
    )
