"""Curve registration as R fda 6.3.0 does it: ``landmarkreg`` and ``register.fd``.

Both warp each curve's time with a strictly monotone function
``h(t) = lo + width * integral exp W / integral_over_range exp W`` and return the
registered curves ``x(h(t))`` refitted in the curve basis.

* :func:`landmarkreg` fits ``h`` through the landmarks (target times ->
  curve times, plus the interval ends) with R's monotone smoother
  ``smooth.morph`` (a Newton iteration with a backtracking line search on a
  weighted least-squares criterion, the last point weighted 10), inverts it
  with a second ``smooth.morph`` and resamples the curve; R 6.3.0 no longer
  uses plain ``smooth.basis`` for the warp because it too often broke
  monotonicity (its comment of March 2022).
* :func:`register_fd` chooses ``W`` to minimise R's criterion against a target:
  the smaller eigenvalue of the 2 x 2 cross-product matrix of (target,
  registered curve) (``crit=2``, the default) or the mean squared difference
  (``crit=1``), with R's optimiser (Newton steps on R's expected Hessian, R's
  ``stepit`` cubic line search, R's coefficient limits and stopping rules).

Everything R integrates here goes through R's own schemes (:mod:`._monotone`),
so ``inprod`` only selects how the penalty and Gram matrices are computed, as
elsewhere in :mod:`mocapfda.rfda`. The optimisers are ported step for step so
that, given the same inputs, they take the same steps as R; what limits the
agreement is measured in ``docs/skfda_to_r.md`` and the crosscheck cases.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, BSplineBasis, FDataBasis, FourierBasis

from ._bases import basis_matrix, create_bspline_basis, domain_of
from ._fdops import eval_fd, mean_fd
from ._fdpar import FdPar, fdpar
from ._integrals import check_mode, penalty
from ._layout import coefs_to_r, split_basis
from ._monotone import monfn, mongrad, monhess, pair_index, zerobasis
from ._smooth import smooth_basis

__all__ = ["LandmarkReg", "RegisterFd", "landmarkreg", "register_fd", "smooth_morph"]


# ---------------------------------------------------------------------------
# smooth.morph: a monotone map through points
# ---------------------------------------------------------------------------


@dataclass
class _MorphProblem:
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    ylim: tuple[float, float]
    wt: NDArray[np.float64]
    kmat: NDArray[np.float64] | None
    basis: Basis
    zmat: NDArray[np.float64]

    def evaluate(self, bvec: NDArray[np.float64]) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
        """R's ``fngrad_morph``: (criterion, gradient, Hessian) in the reduced coordinates."""
        cvec = self.zmat @ bvec
        lo, hi = domain_of(self.basis)
        pts = np.concatenate([self.x, [hi, lo]])
        # the grid depends on the coefficients only, so one call gives h(x), h(hi), h(lo)
        hall = monfn(pts, self.basis, cvec)
        dall = mongrad(pts, self.basis, cvec)
        n = self.x.size
        hraw, hmax, hmin = hall[:n], hall[n], hall[n + 1]
        dhraw, dhmax, dhmin = dall[:n], dall[n], dall[n + 1]
        hwidth = hmax - hmin
        ywidth = self.ylim[1] - self.ylim[0]
        hval = (self.ylim[0] - hmin) + hraw * (ywidth / hwidth)
        res = self.y - hval
        f = float(np.mean(res**2 * self.wt))
        dh = ywidth * (dhraw * hwidth - np.outer(hraw, dhmax - dhmin)) / hwidth**2
        grad = -2.0 * (dh * self.wt[:, None]).T @ res / n
        if self.kmat is not None:
            grad = grad + 2.0 * self.kmat @ cvec
            f = f + float(cvec @ self.kmat @ cvec)
        grad = self.zmat.T @ grad
        temp = dh * np.sqrt(self.wt)[:, None]
        hmat = 2.0 * temp.T @ temp / n
        if self.kmat is not None:
            hmat = hmat + 2.0 * self.kmat
        return f, grad, self.zmat.T @ hmat @ self.zmat


def _lnsrch(prob: _MorphProblem, xold: NDArray[np.float64], fold: float, g: NDArray[np.float64], p: NDArray[np.float64],
            stpmax: float = 10.0, itermax: int = 20, tolx: float = 1e-10) -> NDArray[np.float64]:
    """R's ``lnsrch_morph``: backtracking line search (quadratic, then cubic steps)."""
    alf = 1e-4
    psum = np.sqrt(np.sum(p**2))
    if psum > stpmax:
        p = p * (stpmax / psum)
    slope = float(np.sum(g * p))
    if slope >= 0:
        raise ValueError("smooth_morph: initial slope not negative (R's error)")
    test = float(np.max(np.abs(p) / np.maximum(np.abs(xold), 1.0)))
    alamin = tolx / test
    alam, alam2, f2 = 1.0, 0.0, 0.0
    x = xold
    for _ in range(itermax + 1):
        x = xold + alam * p
        f = prob.evaluate(x)[0]
        if alam < alamin:
            return xold
        if f <= fold + alf * alam * slope:
            return x
        if alam == 1.0:
            tmplam = -slope / (2.0 * (f - fold - slope))
        else:
            rhs1 = f - fold - alam * slope
            rhs2 = f2 - fold - alam2 * slope
            a = (rhs1 / alam**2 - rhs2 / alam2**2) / (alam - alam2)
            b = (-alam2 * rhs1 / alam**2 + alam * rhs2 / (alam * alam2)) / (alam - alam2)
            if a == 0:
                tmplam = -slope / (2.0 * b)
            else:
                disc = b * b - 3.0 * a * slope
                if disc < 0:
                    tmplam = 0.5 * alam
                elif b <= 0:
                    tmplam = (-b + np.sqrt(disc)) / (3.0 * a)
                else:
                    tmplam = -slope / (b + np.sqrt(disc))
                tmplam = min(tmplam, 0.5 * alam)
        alam2, f2 = alam, f
        alam = max(tmplam, 0.1 * alam)
    return x


def smooth_morph(
    x: ArrayLike,
    y: ArrayLike,
    ylim: ArrayLike,
    WfdPar: FdPar | Basis | FDataBasis,
    conv: float = 1e-4,
    iterlim: int = 20,
    inprod: str = "exact",
) -> FDataBasis:
    """R's ``smooth.morph``: the W of a monotone map of ``x`` onto ``y`` within ``ylim``.

    The map is ``f(x) = ylim[0] + (ylim[1] - ylim[0]) * H(x) / H(xmax)`` with
    ``H = integral exp W`` over the basis interval of ``WfdPar``; W minimises
    ``mean(wt (y - f(x))^2) + lambda c'Rc`` with weight 10 on the last point
    and coefficients summing to zero (R's ``zerobasis``).

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Points to map through; ``x[0]`` and ``x[-1]`` must be the ends of the
        W basis interval (within 1e-7, as R).
    ylim : (float, float)
        Interval of the values of the map.
    WfdPar : FdPar, Basis or FDataBasis
        Basis, operator and lambda of W; an ``FDataBasis`` gives the starting
        coefficients (otherwise zero).
    conv, iterlim : float, int
        R's stopping rule: stop when the criterion changes by less than ``conv``.
    inprod : {"exact", "r"}
        How the penalty matrix is integrated.

    Returns
    -------
    FDataBasis
        R's ``$Wfdobj``: one curve W.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> W = smooth_morph([0, 0.4, 1], [0, 0.6, 1], (0, 1), fdpar(BSplineBasis((0, 1), 4), 2, 1e-10))
    >>> from mocapfda.rfda._monotone import monfn
    >>> h = monfn(np.array([0.0, 0.4, 1.0]), W.basis, W.coefficients[0])
    >>> np.round(h / h[-1], 2)
    array([0. , 0.6, 1. ])
    """
    mode = check_mode(inprod)
    par, coef0 = _wfdpar(WfdPar, "WfdPar")
    xv = np.asarray(x, float).ravel().copy()
    yv = np.asarray(y, float).ravel()
    if xv.size != yv.size:
        raise ValueError(f"x and y must have the same length; got {xv.size} and {yv.size}")
    lim = np.asarray(ylim, float).ravel()
    if lim.size != 2 or not lim[0] < lim[1]:
        raise ValueError(f"ylim must be two strictly increasing numbers; got {ylim!r}")
    lo, hi = domain_of(par.basis)
    if abs(xv[0] - lo) > 1e-7 or abs(xv[-1] - hi) > 1e-7:
        raise ValueError(
            f"x must start and end at the W basis interval [{lo}, {hi}] (within 1e-7, as R); "
            f"got {xv[0]} .. {xv[-1]}"
        )
    xv[0], xv[-1] = lo, hi
    wt = np.ones(xv.size)
    wt[-1] = 10.0
    zmat = zerobasis(par.basis.n_basis)
    kmat = par.lambda_ * penalty(par.basis, par.lfd, mode) if par.lambda_ > 0 else None
    prob = _MorphProblem(xv, yv, (float(lim[0]), float(lim[1])), wt, kmat, par.basis, zmat)
    cvec = zmat @ (zmat.T @ coef0)
    f, grad, hmat = prob.evaluate(zmat.T @ cvec)
    fold, cvecold = f, cvec
    pvec = -np.linalg.solve(hmat, grad)
    for _ in range(iterlim):
        bvec = _lnsrch(prob, zmat.T @ cvecold, fold, grad, pvec)
        f, grad, hmat = prob.evaluate(bvec)
        cvec = zmat @ bvec
        if abs(f - fold) < conv:
            break
        if f >= fold:
            warnings.warn("smooth_morph: current function value does not decrease fit (R's warning)", stacklevel=2)
            break
        pvec = -np.linalg.solve(hmat, grad)
        cosangle = -(grad @ pvec) / np.sqrt(np.sum(grad**2) * np.sum(pvec**2))
        if cosangle < 0:
            pvec = -grad
        fold, cvecold = f, cvec
    return FDataBasis(par.basis, cvec[None, :])


def _wfdpar(obj: FdPar | Basis | FDataBasis, name: str) -> tuple[FdPar, NDArray[np.float64]]:
    """(fdPar, starting coefficients of one curve): R's fdParcheck on a W argument."""
    if isinstance(obj, FdPar):
        return obj, np.zeros(obj.basis.n_basis)
    if isinstance(obj, FDataBasis):
        basis, nvar = split_basis(obj)
        if nvar != 1:
            raise ValueError(f"{name} must be one scalar function W")
        return fdpar(basis), np.asarray(obj.coefficients, float)[0].copy()
    if isinstance(obj, Basis):
        return fdpar(obj), np.zeros(obj.n_basis)
    raise TypeError(f"{name} must be an FdPar, a Basis or an FDataBasis; got {type(obj).__name__}")


def _normalised_warp(x: NDArray[np.float64], basis: Basis, coef: NDArray[np.float64], lim: tuple[float, float]) -> NDArray[np.float64]:
    """monfn rescaled so that its first and last values are lim (landmarkreg's a + b h)."""
    h = monfn(x, basis, coef)
    b = (lim[1] - lim[0]) / (h[-1] - h[0])
    h = lim[0] - b * h[0] + b * h
    return h


# ---------------------------------------------------------------------------
# landmarkreg
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class LandmarkReg:
    """What R's ``landmarkreg`` returns.

    Attributes
    ----------
    regfd : FDataBasis
        Registered curves (curve basis, penalty ``D^2`` with ``ylambda``).
    warpfd : FDataBasis
        Warping functions ``h`` (target time -> curve time) in the curve basis.
    warpinvfd : FDataBasis
        Inverse warping functions on a cubic B-spline basis over ``x0lim``
        with as many functions as the curve basis.
    Wfd : FDataBasis
        The functions W defining the warps (one per curve).
    """

    regfd: FDataBasis
    warpfd: FDataBasis
    warpinvfd: FDataBasis
    Wfd: FDataBasis


def _default_wpar(rangeval: tuple[float, float], nmarks: int, what: str) -> FdPar:
    nb = nmarks + 2
    if nb < 4:
        raise ValueError(
            f"R's default {what} is a cubic B-spline basis with nmarks + 2 = {nb} functions, fewer than "
            "its order 4 (R stops here too). With a single landmark pass your own, e.g. "
            "fdpar(create_bspline_basis(rangeval, 4), 2, 1e-10)"
        )
    return fdpar(create_bspline_basis(rangeval, nb), 2, 1e-10)


def landmarkreg(
    unregfd: FDataBasis,
    ximarks: ArrayLike,
    x0marks: ArrayLike,
    x0lim: ArrayLike | None = None,
    WfdPar: FdPar | Basis | FDataBasis | None = None,
    WfdPar0: FdPar | Basis | FDataBasis | None = None,
    ylambda: float = 1e-10,
    inprod: str = "exact",
) -> LandmarkReg:
    """R's ``landmarkreg``: register curves so that their landmarks move to the target's.

    For curve i a monotone ``h_i`` with ``h_i(x0marks) ~ ximarks[i]`` and
    ``h_i`` fixing the interval ends is fitted by :func:`smooth_morph`; the
    curve is resampled at ``h_i^{-1}`` (found with a second ``smooth_morph``)
    on ``min(101, 10 nbasis)`` points, and the registered curves are smoothed
    with ``fdpar(basis, 2, ylambda)``. As in R 6.3.0, ``x0lim`` other than the
    curves' interval stops in the inverse fit (R's "out of bounds" error).

    Parameters
    ----------
    unregfd : FDataBasis
        Curves to register (one variable).
    ximarks : array_like, shape (ncurves, nmarks)
        Landmark times of each curve (a vector for one curve), strictly inside
        the interval.
    x0marks : array_like, shape (nmarks,)
        Target landmark times.
    x0lim : (float, float), optional
        Target interval; R's default is the curves' interval.
    WfdPar, WfdPar0 : FdPar, Basis or FDataBasis, optional
        W of the warp and of its inverse; R's default is a cubic B-spline basis
        with ``nmarks + 2`` functions, ``D^2`` penalty, lambda 1e-10 (so at
        least two landmarks, as in R).
    ylambda : float
        Smoothing parameter of the registered curves.
    inprod : {"exact", "r"}
        How penalty matrices are integrated.

    Returns
    -------
    LandmarkReg
        ``regfd``, ``warpfd``, ``warpinvfd``, ``Wfd``.

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis, eval_fd, smooth_basis
    >>> t = np.linspace(0, 1, 51)
    >>> peaks = np.array([0.4, 0.5, 0.6])
    >>> y = np.exp(-((t[:, None] - peaks) / 0.08) ** 2)
    >>> fd = smooth_basis(t, y, create_bspline_basis((0, 1), 23)).fd
    >>> reg = landmarkreg(fd, np.c_[peaks - 0.1, peaks], [0.4, 0.5])
    >>> # the registered peaks sit at the target 0.5
    >>> grid = np.linspace(0, 1, 1001)
    >>> np.round(grid[eval_fd(grid, reg.regfd).argmax(axis=0)], 2)
    array([0.5, 0.5, 0.5])
    """
    mode = check_mode(inprod)
    ybasis, nvar = split_basis(unregfd)
    if nvar != 1:
        raise ValueError("landmarkreg registers one variable; pass fd.coordinates[j]")
    rangeval = domain_of(ybasis)
    lim0 = rangeval if x0lim is None else tuple(float(v) for v in np.asarray(x0lim, float).ravel())
    if len(lim0) != 2 or not lim0[0] < lim0[1]:
        raise ValueError(f"x0lim must be two increasing numbers; got {x0lim!r}")
    xi = np.asarray(ximarks, dtype=float)
    if xi.ndim == 1:
        xi = xi[None, :]
    x0 = np.asarray(x0marks, dtype=float).ravel()
    if xi.ndim != 2 or xi.shape[1] != x0.size:
        raise ValueError(
            f"ximarks must be (ncurves, nmarks) with nmarks = len(x0marks) = {x0.size}; got shape {xi.shape}"
        )
    if xi.shape[0] != unregfd.n_samples:
        raise ValueError(f"ximarks has {xi.shape[0]} rows but unregfd has {unregfd.n_samples} curves")
    if not (np.all(np.isfinite(xi)) and np.all(np.isfinite(x0))):
        raise ValueError("ximarks and x0marks must be finite")
    if np.any(xi <= rangeval[0]) or np.any(xi >= rangeval[1]):
        raise ValueError(f"ximarks must lie strictly inside the curves' interval {rangeval}")
    if np.any(x0 <= lim0[0]) or np.any(x0 >= lim0[1]):
        raise ValueError(f"x0marks must lie strictly inside the target interval {lim0}")
    wobj = _default_wpar(rangeval, x0.size, "WfdPar") if WfdPar is None else WfdPar
    wobj0 = _default_wpar(lim0, x0.size, "WfdPar0") if WfdPar0 is None else WfdPar0
    wpar, wpar0 = _wfdpar(wobj, "WfdPar")[0], _wfdpar(wobj0, "WfdPar0")[0]

    nbasis = ybasis.n_basis
    nfine = min(101, 10 * nbasis)
    xfine = np.linspace(rangeval[0], rangeval[1], nfine)
    xfine0 = np.linspace(lim0[0], lim0[1], nfine)
    yfine = eval_fd(xfine, unregfd)
    ncurve = xi.shape[0]
    yregmat = np.empty_like(yfine)
    hfunmat = np.empty((nfine, ncurve))
    hinvmat = np.empty((nfine, ncurve))
    wcoef = np.empty((ncurve, wpar.basis.n_basis))
    xval = np.concatenate([[lim0[0]], x0, [lim0[1]]])
    for i in range(ncurve):
        yval = np.concatenate([[rangeval[0]], xi[i], [rangeval[1]]])
        wfd = smooth_morph(xval, yval, rangeval, wobj, inprod=mode)
        hfun = _normalised_warp(xfine, wpar.basis, wfd.coefficients[0], rangeval)
        hfun[[0, -1]] = rangeval
        wcoef[i] = wfd.coefficients[0]
        hfunmat[:, i] = hfun
        wfdinv = smooth_morph(hfun, xfine, lim0, wobj0, inprod=mode)
        hinv = _normalised_warp(xfine, wpar0.basis, wfdinv.coefficients[0], lim0)
        hinv[[0, -1]] = rangeval  # R sets the ends to the curves' interval here
        hinvmat[:, i] = hinv
        yregfd = smooth_basis(hinv, yfine[:, i], ybasis, inprod=mode).fd
        yregmat[:, i] = eval_fd(xfine, yregfd)[:, 0]
    regfd = smooth_basis(xfine, yregmat, fdpar(ybasis, 2, ylambda), inprod=mode).fd
    warpfd = smooth_basis(xfine, hfunmat, ybasis, inprod=mode).fd
    ybasis0 = create_bspline_basis(lim0, nbasis)
    warpinvfd = smooth_basis(xfine0, hinvmat, ybasis0, inprod=mode).fd
    return LandmarkReg(regfd=regfd, warpfd=warpfd, warpinvfd=warpinvfd, Wfd=FDataBasis(wpar.basis, wcoef))
