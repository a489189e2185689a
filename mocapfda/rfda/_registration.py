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

from ._aliases import r_names
from ._bases import basis_matrix, create_bspline_basis, domain_of
from ._fdops import eval_fd, mean_fd
from ._fdpar import FdPar, fdpar
from ._integrals import check_mode, penalty
from ._layout import coefs_to_r, split_basis
from ._linesearch import stepchk as _stepchk
from ._linesearch import stepit as _stepit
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


def _lnsrch(
    prob: _MorphProblem,
    xold: NDArray[np.float64],
    fold: float,
    g: NDArray[np.float64],
    p: NDArray[np.float64],
    stpmax: float = 10.0,
    itermax: int = 20,
    tolx: float = 1e-10,
) -> NDArray[np.float64]:
    """R's ``lnsrch_morph``: backtracking line search (quadratic, then cubic steps)."""
    alf = 1e-4
    psum = np.sqrt(np.sum(p**2))
    if psum > stpmax:
        p = p * (stpmax / psum)
    slope = float(np.sum(g * p))
    if slope >= 0:
        # R stops here ("Initial slope not negative"), which happens when the
        # start is already optimal, e.g. a curve whose landmarks equal the
        # target's: keep the start instead (documented deviation).
        return xold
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


@r_names(WfdPar="wfdpar")
def smooth_morph(
    x: ArrayLike,
    y: ArrayLike,
    ylim: ArrayLike,
    wfdpar: FdPar | Basis | FDataBasis,
    conv: float = 1e-4,
    iterlim: int = 20,
    inprod: str = "exact",
) -> FDataBasis:
    """R's ``smooth.morph``: the W of a monotone map of ``x`` onto ``y`` within ``ylim``.

    The map is ``f(x) = ylim[0] + (ylim[1] - ylim[0]) * H(x) / H(xmax)`` with
    ``H = integral exp W`` over the basis interval of ``wfdpar``; W minimises
    ``mean(wt (y - f(x))^2) + lambda c'Rc`` with weight 10 on the last point
    and coefficients summing to zero (R's ``zerobasis``).

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Points to map through; ``x[0]`` and ``x[-1]`` must be the ends of the
        W basis interval (within 1e-7, as R).
    ylim : (float, float)
        Interval of the values of the map.
    wfdpar : FdPar, Basis or FDataBasis
        Basis, operator and lambda of W (R's ``WfdPar``, accepted by keyword);
        an ``FDataBasis`` gives the starting coefficients (otherwise zero).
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
    par, coef0 = _wfdpar(wfdpar, "wfdpar")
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
            f"x must start and end at the W basis interval [{lo}, {hi}] (within 1e-7, as R); got {xv[0]} .. {xv[-1]}"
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
    pvec = _newton_step(hmat, grad)
    for _ in range(iterlim):
        bvec = _lnsrch(prob, zmat.T @ cvecold, fold, grad, pvec)
        f, grad, hmat = prob.evaluate(bvec)
        cvec = zmat @ bvec
        if abs(f - fold) < conv:
            break
        if f >= fold:
            warnings.warn("smooth_morph: current function value does not decrease fit (R's warning)", stacklevel=2)
            break
        pvec = _newton_step(hmat, grad)
        cosangle = -(grad @ pvec) / np.sqrt(np.sum(grad**2) * np.sum(pvec**2))
        if cosangle < 0:
            pvec = -grad
        fold, cvecold = f, cvec
    return FDataBasis(par.basis, cvec[None, :])


def _newton_step(hmat: NDArray[np.float64], grad: NDArray[np.float64]) -> NDArray[np.float64]:
    """``-solve(hmat, grad)`` as R; the least-norm step when hmat is exactly singular.

    That happens with an exact ``D^2`` penalty on a W basis without interior
    knots (R's default for two landmarks): the penalty's null space (lines)
    meets the Gauss-Newton Hessian's. R never gets there because its penalty
    for such a basis is the monomials' (see ``inprod="r"``).
    """
    try:
        return np.asarray(-np.linalg.solve(hmat, grad), dtype=float)
    except np.linalg.LinAlgError:
        return np.asarray(-np.linalg.lstsq(hmat, grad, rcond=None)[0], dtype=float)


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


_RANGE_TOL = 1e-7  # R's smooth.morph: x may miss the W basis interval by this much


def _check_w_range(wbasis: Basis, rangeval: tuple[float, float], name: str, tol: float) -> None:
    """Refuse a W basis whose interval is not the curves' (a warp must map the curves' interval onto itself)."""
    wrange = domain_of(wbasis)
    if max(abs(wrange[0] - rangeval[0]), abs(wrange[1] - rangeval[1])) > tol:
        raise ValueError(
            f"the basis of {name} (W) is on {wrange} but the curves are on {rangeval}: a warp maps the curves' "
            f"interval onto itself, so W must be defined over it. Build W's basis on {rangeval}: "
            f"create_bspline_basis({rangeval}, nbasis)"
        )


def _normalised_warp(
    x: NDArray[np.float64], basis: Basis, coef: NDArray[np.float64], lim: tuple[float, float]
) -> NDArray[np.float64]:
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


@r_names(WfdPar="wfdpar", WfdPar0="wfdpar0")
def landmarkreg(
    unregfd: FDataBasis,
    ximarks: ArrayLike,
    x0marks: ArrayLike,
    x0lim: ArrayLike | None = None,
    wfdpar: FdPar | Basis | FDataBasis | None = None,
    wfdpar0: FdPar | Basis | FDataBasis | None = None,
    ylambda: float = 1e-10,
    inprod: str = "exact",
) -> LandmarkReg:
    """R's ``landmarkreg``: register curves so that their landmarks move to the target's.

    For curve i a monotone ``h_i`` with ``h_i(x0marks) ~ ximarks[i]`` and
    ``h_i`` fixing the interval ends is fitted by :func:`smooth_morph`; the
    curve is resampled at ``h_i^{-1}`` (found with a second ``smooth_morph``)
    on ``min(101, 10 nbasis)`` points, and the registered curves are smoothed
    with ``fdpar(basis, 2, ylambda)``. R 6.3.0 fits both warps over the
    curves' interval, so an ``x0lim`` other than it, or a W basis on another
    interval, stops there (R's "out of bounds" error); mocapfda refuses them
    before computing, as it refuses landmarks that are not strictly increasing
    in time (R does not check them and returns a nearly flat warp).
    One deviation: a curve whose landmarks already equal the target's is left
    unwarped, where R stops with "Initial slope not negative".

    R's default W basis has no interior knots for two landmarks, and for such
    a basis R's penalty matrix is that of the monomials (see
    :mod:`mocapfda.rfda._rmode`); pass ``inprod="r"`` to reproduce R's warps,
    the default ``"exact"`` penalises the B-spline W itself (measured: the
    registered curves differ by up to 5 % of their size on the doctest below).

    Parameters
    ----------
    unregfd : FDataBasis
        Curves to register (one variable).
    ximarks : array_like, shape (ncurves, nmarks)
        Landmark times of each curve (a vector for one curve), strictly inside
        the interval, each row strictly increasing (in the order of ``x0marks``).
    x0marks : array_like, shape (nmarks,)
        Target landmark times, strictly increasing.
    x0lim : (float, float), optional
        Target interval; R's default is the curves' interval, the only one
        R 6.3.0 can register onto (within 1e-7).
    wfdpar, wfdpar0 : FdPar, Basis or FDataBasis, optional
        W of the warp and of its inverse (R's ``WfdPar``, ``WfdPar0``, accepted by
        keyword), on a basis over the curves' interval (within 1e-7, as R's
        ``smooth.morph``); R's default is a cubic B-spline basis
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
    if isinstance(x0lim, (FdPar, Basis, FDataBasis)):
        # R 6.3.0 put x0lim fourth, so older scripts (fda's demo/lip.R) pass WfdPar there by position
        raise TypeError(
            f"x0lim (the 4th argument) got a {type(x0lim).__name__}: the W of the warps goes in wfdpar. As in "
            "R fda 6.3.0, x0lim comes before WfdPar; pass it by name: landmarkreg(fd, ximarks, x0marks, wfdpar=...)"
        )
    lim0 = rangeval if x0lim is None else tuple(float(v) for v in np.asarray(x0lim, float).ravel())
    if len(lim0) != 2 or not lim0[0] < lim0[1]:
        raise ValueError(f"x0lim must be two increasing numbers; got {x0lim!r}")
    if max(abs(lim0[0] - rangeval[0]), abs(lim0[1] - rangeval[1])) > _RANGE_TOL:
        raise ValueError(
            f"x0lim {lim0} is not the curves' interval {rangeval}: R fda 6.3.0's landmarkreg fits the warps over "
            "the curves' interval and stops for any other target interval. Leave x0lim out and give x0marks on "
            f"the curves' interval {rangeval} (rescale them if they were measured on another)"
        )
    lim0 = rangeval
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
    if np.any(np.diff(x0) <= 0):
        raise ValueError(
            f"x0marks must be strictly increasing (the target's landmarks in time order); got {x0.tolist()}. "
            "Sort them, and put the columns of ximarks (each curve's landmarks) in the same order"
        )
    bad = np.flatnonzero(np.any(np.diff(xi, axis=1) <= 0, axis=1))
    if bad.size:
        raise ValueError(
            f"each row of ximarks must be strictly increasing (one curve's landmarks in time order, in the order "
            f"of x0marks); {bad.size} row(s) are not, the first is row {bad[0]}: {xi[bad[0]].tolist()}. "
            "Check those curves' landmarks, or drop the curves"
        )
    if np.any(xi <= rangeval[0]) or np.any(xi >= rangeval[1]):
        raise ValueError(f"ximarks must lie strictly inside the curves' interval {rangeval}")
    if np.any(x0 <= lim0[0]) or np.any(x0 >= lim0[1]):
        raise ValueError(f"x0marks must lie strictly inside the target interval {lim0}")
    wobj = _default_wpar(rangeval, x0.size, "wfdpar") if wfdpar is None else wfdpar
    wobj0 = _default_wpar(lim0, x0.size, "wfdpar0") if wfdpar0 is None else wfdpar0
    wpar, wpar0 = _wfdpar(wobj, "wfdpar")[0], _wfdpar(wobj0, "wfdpar0")[0]
    _check_w_range(wpar.basis, rangeval, "wfdpar", _RANGE_TOL)
    _check_w_range(wpar0.basis, rangeval, "wfdpar0", _RANGE_TOL)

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


# ---------------------------------------------------------------------------
# register.fd
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class RegisterFd:
    """What R's ``register.fd`` returns.

    Attributes
    ----------
    regfd : FDataBasis
        Registered curves in the curves' basis.
    warpfd : FDataBasis
        Warping functions ``h``, fitted by least squares in the W basis (as R:
        with R's default W basis, two order-2 B-splines, this is the straight
        line closest to ``h``).
    Wfd : FDataBasis
        The functions W (for ``periodic=True`` the first coefficient is the
        starting value again, and the fitted shift is in ``shift``).
    shift : ndarray, shape (ncurves,)
        Time shifts (zeros unless ``periodic``).
    y0fd, yfd : FDataBasis
        The target and the curves given.
    iterations : ndarray of int, shape (ncurves,)
        Iterations taken per curve (R prints them with ``dbglev >= 1``).
    criterion : ndarray, shape (ncurves,)
        Final criterion per curve.
    """

    regfd: FDataBasis
    warpfd: FDataBasis
    Wfd: FDataBasis
    shift: NDArray[np.float64]
    y0fd: FDataBasis
    yfd: FDataBasis
    iterations: NDArray[np.int64]
    criterion: NDArray[np.float64]


@dataclass
class _Crit:
    f: float
    grad: NDArray[np.float64]


def _shifty(x: NDArray[np.float64], y: NDArray[np.float64], shift: float) -> NDArray[np.float64]:
    """R's ``shifty``: periodic values of y at x + shift, by linear interpolation."""
    if shift == 0:
        return y
    n = x.size
    xlo, xhi = float(x.min()), float(x.max())
    wid = xhi - xlo
    if shift > 0:
        while shift > xhi:  # R compares with xhi, not the width
            shift -= wid
        x2 = np.concatenate([x, x[1:] + wid])
        y2 = np.concatenate([y, y[1:]], axis=0)
    else:
        while shift < xlo - wid:
            shift += wid
        x2 = np.concatenate([x[: n - 1] - wid, x])
        y2 = np.concatenate([y[: n - 1], y], axis=0)
    xs = x + shift
    if np.any(xs < x2[0]) or np.any(xs > x2[-1]):
        raise ValueError(f"register_fd: shift {shift} moves the curve beyond one period (R returns NA here)")
    return np.column_stack([np.interp(xs, x2, y2[:, j]) for j in range(y2.shape[1])])


def _project_penalised(
    y: NDArray[np.float64], argvals: NDArray[np.float64], basis: Basis, mode: str
) -> NDArray[np.float64]:
    """R's ``project.basis(y, argvals, basis, penalize=TRUE)``: (nbasis, ncols)."""
    bmat = basis_matrix(basis, argvals)
    gram = bmat.T @ bmat
    pen = penalty(basis, 0, mode)
    pen = pen + 1e-10 * pen.max() * np.eye(pen.shape[0])
    lam = 1e-4 * np.trace(gram) / np.trace(pen)
    cmat = gram + lam * pen
    cmat = (cmat + cmat.T) / 2
    return scipy.linalg.cho_solve(scipy.linalg.cho_factor(cmat), bmat.T @ y)


class _RegisterCurve:
    """One curve's registration problem (R's loop body of register.fd)."""

    def __init__(self, xfine, yfine, y0fine, ybasis, wbasis, kmat, periodic, crit, mode, ycoef):
        self.xfine = xfine
        self.yfine = yfine  # (nfine, 1)
        self.y0fine = y0fine  # (nfine, 1)
        self.ybasis = ybasis
        self.wbasis = wbasis
        self.kmat = kmat
        self.periodic = periodic
        self.crit = crit
        self.mode = mode
        self.ycoef = ycoef  # unregistered coefficients (nbasis,)
        lo, hi = float(xfine[0]), float(xfine[-1])
        self.lo, self.width = lo, hi - lo
        self.nb = wbasis.n_basis
        self.pairs = pair_index(self.nb)

    def warp(self, cvec: NDArray[np.float64]):
        """(ffine, Dffine, fmax, Dfmax, hfine, Dhfine) of W with coefficients cvec."""
        ffine = monfn(self.xfine, self.wbasis, cvec)
        dffine = mongrad(self.xfine, self.wbasis, cvec)
        fmax, dfmax = ffine[-1], dffine[-1]
        hfine = self.lo + self.width * ffine / fmax
        dhfine = self.width * (fmax * dffine - np.outer(ffine, dfmax)) / fmax**2
        hfine[0], hfine[-1] = self.xfine[0], self.xfine[-1]
        return ffine, dffine, fmax, dfmax, hfine, dhfine

    def d2h(self, cvec, ffine, dffine, fmax, dfmax) -> NDArray[np.float64]:
        """monhess normalised as register.fd does (pairs (j, k), j, k >= 2 in R's numbering)."""
        d2 = monhess(self.xfine, self.wbasis, cvec)
        d2fmax = d2[-1].copy()
        for m, (j, k) in enumerate(self.pairs):
            if k == 0:
                continue
            d2[:, m] = (
                self.width
                * (
                    2 * ffine * dfmax[j] * dfmax[k]
                    - fmax * (dffine[:, j] * dfmax[k] + dffine[:, k] * dfmax[j])
                    + fmax**2 * d2[:, m]
                    - ffine * fmax * d2fmax[m]
                )
                / fmax**3
            )
        return d2

    def register(self, hfine: NDArray[np.float64], cvec: NDArray[np.float64]) -> NDArray[np.float64]:
        """R's ``regyfn``: coefficients of the registered curve."""
        shift = cvec[0]
        rest = cvec.copy()
        rest[0] = 0.0
        if np.all(rest == 0) and (not self.periodic or shift == 0):
            return self.ycoef
        hinv = np.interp(self.xfine, hfine, self.xfine)
        hinv[0], hinv[-1] = self.xfine[0], self.xfine[-1]
        yfine = self.yfine
        if self.periodic and shift != 0:
            yfine = _shifty(self.xfine, yfine, float(shift))
        return _project_penalised(yfine, hinv, self.ybasis, self.mode)[:, 0]

    def _curves(self, ycoef):
        phi0 = basis_matrix(self.ybasis, self.xfine, 0)
        phi1 = basis_matrix(self.ybasis, self.xfine, 1)
        return phi0 @ ycoef, phi1 @ ycoef

    def criterion(self, dhwrtc, ycoef, cvec) -> _Crit:
        """R's ``regfngrad``."""
        dh = dhwrtc.copy()
        dh[:, 0] = 1.0 if self.periodic else 0.0
        yreg, dyreg = self._curves(ycoef)
        n = self.xfine.size
        y0 = self.y0fine[:, 0]
        aa, bb, cc = np.mean(y0**2), np.mean(y0 * yreg), np.mean(yreg**2)
        dywrtc = dyreg[:, None] * dh
        if self.crit == 1:
            res = y0 - yreg
            fval = aa - 2 * bb + cc
            gvec = -2 * dywrtc.T @ res / n
        else:
            ff = aa - cc
            dd = np.sqrt(ff**2 + 4 * bb**2)
            fval = aa + cc - dd
            dbb = dywrtc.T @ y0 / n
            dcc = 2.0 * dywrtc.T @ yreg / n
            ddd = (4 * bb * dbb - ff * dcc) / dd
            gvec = dcc - ddd
        if self.kmat is not None and self.nb > 1:
            ct = cvec[1:]
            kc = self.kmat @ ct
            fval = fval + ct @ kc
            gvec = gvec.copy()
            gvec[1:] += 2 * kc
        grad = np.asarray(gvec, float).copy()
        if not self.periodic:
            grad[0] = 0.0
        return _Crit(float(fval), grad)

    def hessian(self, dhfine, d2hwrtc, ycoef) -> NDArray[np.float64]:
        """R's ``reghess``: the expected Hessian."""
        nb = self.nb
        dh = dhfine.copy()
        dh[:, 0] = 1.0 if self.periodic else 0.0
        yreg, dyreg = self._curves(ycoef)
        n = self.xfine.size
        y0 = self.y0fine[:, 0]
        dywrtc = dyreg[:, None] * dh
        hess = np.zeros((nb, nb))
        if self.crit == 1:
            hess = 2 * dywrtc.T @ dywrtc / n
        else:
            d2h = d2hwrtc.copy()
            for m, (j, k) in enumerate(self.pairs):
                if m == 0:
                    d2h[:, m] = 0.0 if self.periodic else 1.0
                elif k == 0:
                    d2h[:, m] = dh[:, j] if self.periodic else 0.0
            d2yreg = basis_matrix(self.ybasis, self.xfine, 2) @ ycoef
            aa, bb, cc = np.mean(y0**2), np.mean(y0 * yreg), np.mean(yreg**2)
            dbb = dywrtc.T @ y0 / n
            dcc = 2.0 * dywrtc.T @ yreg / n
            ff = aa - cc
            dd = np.sqrt(ff * ff + 4 * bb * bb)
            for m, (j, k) in enumerate(self.pairs):
                temp = dh[:, j] * dh[:, k] * d2yreg + dyreg * d2h[:, m]
                d2bb = np.mean(y0 * temp)
                d2cc = 2 * np.mean(yreg * temp + dyreg**2 * dh[:, j] * dh[:, k])
                val = (
                    d2cc
                    - (4 * dbb[j] * dbb[k] + 4 * bb * d2bb + dcc[j] * dcc[k] - ff * d2cc) / dd
                    + (4 * bb * dbb[j] - ff * dcc[j]) * (4 * bb * dbb[k] - ff * dcc[k]) / dd**3
                )
                hess[j, k] = hess[k, j] = val
        if self.kmat is not None and nb > 1:
            hess[1:, 1:] += 2 * self.kmat
        if not self.periodic:
            hess[0, :] = 0.0
            hess[:, 0] = 0.0
            hess[0, 0] = 1.0
        return hess


def _newton_direction(flist: _Crit, hess: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``linesearch``: Newton direction, or steepest descent when it is not downhill."""
    deltac = -np.linalg.solve(hess, flist.grad)
    cosangle = -np.sum(flist.grad * deltac) / np.sqrt(np.sum(flist.grad**2) * np.sum(deltac**2))
    if cosangle < 1e-7:
        deltac = -flist.grad
    return np.asarray(deltac, dtype=float)


@r_names(WfdParobj="wfdparobj")
def register_fd(
    y0fd: FDataBasis | None = None,
    yfd: FDataBasis | None = None,
    wfdparobj: FdPar | Basis | FDataBasis | None = None,
    conv: float = 1e-4,
    iterlim: int = 20,
    dbglev: int = 0,
    periodic: bool = False,
    crit: int = 2,
    inprod: str = "exact",
) -> RegisterFd:
    """R's ``register.fd``: continuous registration of curves to a target.

    Each curve ``x_i`` gets a monotone warp ``h_i`` (W in a B-spline basis;
    ``h = lo + width * integral exp W / integral_range exp W``) chosen so that
    ``x_i(h_i(t))`` is close to the target ``x_0(t)`` in R's sense: with
    ``crit=2`` (R's default) the smaller eigenvalue of the cross-product
    matrix of (``x_0``, registered ``x_i``) on a fine grid is minimised (a
    registered curve may differ from the target by a factor), with
    ``crit=1`` the mean squared difference. R's optimiser is reproduced step
    for step (Newton on R's expected Hessian, R's cubic line search
    ``stepit``, coefficients kept within +-50, stop when the criterion
    changes by less than ``conv``).

    Parameters
    ----------
    y0fd : FDataBasis, optional
        Target: one curve, or one per curve of ``yfd``. As in R, when ``yfd``
        is not given the first argument is the curves and the target is their mean.
    yfd : FDataBasis
        Curves to register (one variable).
    wfdparobj : FdPar, Basis or FDataBasis, optional
        (R's ``WfdParobj``, accepted by keyword.) B-spline basis (order >= 2,
        >= 2 functions) on the curves' interval, operator and lambda of W;
        an ``FDataBasis`` gives starting coefficients (one curve, or one per
        curve). R's default: two order-2 B-splines (W linear), lambda 0.
    conv, iterlim : float, int
        R's stopping rule.
    dbglev : int
        R's iteration printout: 0 silent, >= 1 prints the criterion per iteration.
    periodic : bool
        Also fit a time shift (curves on a Fourier basis), returned in ``shift``.
    crit : {1, 2}
        1 least squares, 2 R's eigenvalue criterion.
    inprod : {"exact", "r"}
        How the penalty and Gram matrices are integrated.

    Returns
    -------
    RegisterFd
        ``regfd``, ``warpfd``, ``Wfd``, ``shift``, ``y0fd``, ``yfd``, plus
        ``iterations`` and ``criterion`` per curve.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, eval_fd, smooth_basis
    >>> t = np.linspace(0, 1, 101)
    >>> target = np.sin(2 * np.pi * t)
    >>> curve = np.sin(2 * np.pi * t ** 1.3)  # the same shape, time distorted
    >>> fit = smooth_basis(t, np.c_[target, curve], create_bspline_basis((0, 1), 23)).fd
    >>> reg = register_fd(fit[0], fit[1])
    >>> before = np.abs(eval_fd(t, fit[1]) - target[:, None]).max()
    >>> after = np.abs(eval_fd(t, reg.regfd) - target[:, None]).max()
    >>> bool(after < before / 3)
    True
    """
    mode = check_mode(inprod)
    if yfd is None:
        yfd, y0fd = y0fd, None
    if not isinstance(yfd, FDataBasis):
        raise TypeError(f"yfd must be an FDataBasis; got {type(yfd).__name__}")
    ybasis, nvar = split_basis(yfd)
    if nvar != 1:
        raise ValueError(
            "register_fd registers one variable; pass yfd.coordinates[j] (R's several-variable path is not ported)"
        )
    if crit not in (1, 2):
        raise ValueError(f"crit must be 1 (least squares) or 2 (R's eigenvalue criterion); got {crit!r}")
    if isinstance(iterlim, bool) or not isinstance(iterlim, (int, np.integer)) or iterlim < 1:
        raise ValueError(f"iterlim must be a positive integer; got {iterlim!r}")
    if periodic and not isinstance(ybasis, FourierBasis):
        raise ValueError("periodic=True needs curves on a Fourier basis (as R)")
    if y0fd is None:
        y0fd = mean_fd(yfd)
    if not isinstance(y0fd, FDataBasis):
        raise TypeError(f"y0fd must be an FDataBasis; got {type(y0fd).__name__}")
    y0basis, nvar0 = split_basis(y0fd)
    ncurve = yfd.n_samples
    if nvar0 != 1:
        raise ValueError("y0fd must have one variable, as yfd")
    if y0fd.n_samples not in (1, ncurve):
        raise ValueError(f"y0fd must have 1 curve or {ncurve} (one per curve of yfd); got {y0fd.n_samples}")
    yrange = domain_of(ybasis)
    if domain_of(y0basis) != yrange:
        raise ValueError(f"y0fd's interval {domain_of(y0basis)} does not match yfd's {yrange}")

    if wfdparobj is None:
        wfdparobj = fdpar(create_bspline_basis(yrange, 2, 2))
    # an FDataBasis of W gives the starting coefficients (one curve, or one per curve), as R's fdPar(Wfd)
    wpar = fdpar(split_basis(wfdparobj)[0]) if isinstance(wfdparobj, FDataBasis) else _wfdpar(wfdparobj, "wfdparobj")[0]
    wbasis = wpar.basis
    if not isinstance(wbasis, BSplineBasis):
        raise TypeError("the basis of W must be a B-spline basis (as R)")
    if wbasis.n_basis < 2 or wbasis.order < 2:
        raise ValueError("W needs at least two B-spline functions of order >= 2 (as R)")
    _check_w_range(wbasis, yrange, "wfdparobj", 0.0)  # exact, as R compares y0fd's interval with yfd's
    if isinstance(wfdparobj, FDataBasis):
        w0 = np.asarray(wfdparobj.coefficients, float)
        if w0.shape[0] == 1:
            w0 = np.repeat(w0, ncurve, axis=0)
        elif w0.shape[0] != ncurve:
            raise ValueError(f"wfdparobj has {w0.shape[0]} curves; give 1 or {ncurve}")
    else:
        w0 = np.zeros((ncurve, wbasis.n_basis))
    wcoef = w0.copy()
    rangex = domain_of(wbasis)

    nfine = max(201, 10 * ybasis.n_basis + 1)
    xfine = np.linspace(rangex[0], rangex[1], nfine)
    wcoef1 = wcoef[:, 0].copy()
    if periodic:
        active = np.arange(wbasis.n_basis)
        wcoef[0, 0] = 0.0  # R zeroes only the first curve's shift (wcoef[1])
    else:
        active = np.arange(1, wbasis.n_basis)
    kmat = None
    if wpar.lambda_ > 0:
        kmat = wpar.lambda_ * penalty(wbasis, wpar.lfd, mode)[1:, 1:]
    climit = 50.0 * np.r_[-np.ones(wbasis.n_basis), np.ones(wbasis.n_basis)]
    ycoefs = coefs_to_r(yfd)
    y0coefs = coefs_to_r(y0fd)
    yall = basis_matrix(ybasis, xfine) @ ycoefs
    y0all = basis_matrix(y0basis, xfine) @ y0coefs
    regcoef = ycoefs.copy()
    iters = np.zeros(ncurve, dtype=np.int64)
    crits = np.zeros(ncurve)
    maxstepiter, maxstep = 5, 100.0
    for i in range(ncurve):
        if dbglev >= 1 and ncurve > 1:
            print(f"\n-------  Curve  {i + 1}  --------")
        prob = _RegisterCurve(
            xfine,
            yall[:, [i]],
            y0all[:, [i if y0fd.n_samples > 1 else 0]],
            ybasis,
            wbasis,
            kmat,
            periodic,
            crit,
            mode,
            ycoefs[:, i],
        )
        cvec = wcoef[i].copy()
        ffine, dffine, fmax, dfmax, hfine, dhfine = prob.warp(cvec)
        yreg = prob.register(hfine, cvec)
        flist = prob.criterion(dhfine, yreg, cvec)
        d2h = prob.d2h(cvec, ffine, dffine, fmax, dfmax) if crit == 2 else None
        deltac = _newton_direction(flist, prob.hessian(dhfine, d2h, yreg))
        iternum = 0
        if dbglev >= 1:
            print(f"Iter.    Criterion   Grad Length\n0        {flist.f:.4f}      {np.linalg.norm(flist.grad):.4f}")
        trial, reset = 1.0, 0
        lm = np.zeros((3, 5))
        cvecold = cvec.copy()
        fold = flist
        for _ in range(iterlim):
            iternum += 1
            dblwrd, limwrd, ind, ips = [False, False], [False, False], 0, 0
            lm[1, 0] = np.sum(deltac * fold.grad)
            sdg = np.sqrt(np.sum(deltac**2))
            deltac = deltac / sdg
            lm[1, 0] /= sdg
            lm[:, 0:4] = np.array([0.0, lm[1, 0], flist.f])[:, None]
            if lm[1, 0] >= 0:
                break  # initial slope nonnegative
            if lm[1, 0] >= -min(1e-3, conv):
                break  # initial slope very small: converged
            lm[0, 4] = trial
            cvecnew = cvec.copy()
            for _step in range(maxstepiter):
                lm[0, 4], ind, limwrd = _stepchk(lm[0, 4], cvec, deltac, limwrd, ind, climit, active)
                if ind == 1 or lm[0, 4] <= 1e-7:
                    break
                cvecnew = cvec + lm[0, 4] * deltac
                ctmp = cvecnew.copy()
                ctmp[0] = 0.0
                ffine, dffine, fmax, dfmax, hfine, dhfine = prob.warp(ctmp)
                yreg = prob.register(hfine, cvecnew)
                flist = prob.criterion(dhfine, yreg, cvecnew)
                lm[2, 4] = flist.f
                lm[1, 4] = np.sum(deltac * flist.grad)
                ips, ind, dblwrd = _stepit(lm, ips, dblwrd, maxstep)
                trial = lm[0, 4]
                if ind in (0, 5):
                    break
            cvec = cvecnew
            if flist.f > fold.f:
                cvec = cvecold.copy()
                flist = fold
                deltac = -flist.grad
                if reset == 1:
                    break
                reset = 1
            else:
                if abs(fold.f - flist.f) < conv:
                    if dbglev >= 1:
                        print(f"{iternum}        {flist.f:.4f}      {np.linalg.norm(flist.grad):.4f}")
                    break
                cvecold = cvec.copy()
                fold = flist
                if crit == 2:
                    ctmp = cvec.copy()
                    ctmp[0] = 0.0
                    d2h = prob.d2h(ctmp, ffine, dffine, fmax, dfmax)
                deltac = _newton_direction(flist, prob.hessian(dhfine, d2h, yreg))
                reset = 0
            if dbglev >= 1:
                print(f"{iternum}        {flist.f:.4f}      {np.linalg.norm(flist.grad):.4f}")
        wcoef[i] = cvec
        regcoef[:, i] = yreg
        iters[i] = iternum
        crits[i] = flist.f
    shift = wcoef[:, 0].copy() if periodic else np.zeros(ncurve)
    if periodic:
        wcoef[:, 0] = wcoef1
    warpmat = np.column_stack([monfn(xfine, wbasis, wcoef[i]) for i in range(ncurve)])
    warpmat = rangex[0] + (rangex[1] - rangex[0]) * warpmat / warpmat[-1] + shift[None, :]
    warpfd = smooth_basis(xfine, warpmat, wbasis, inprod=mode).fd
    return RegisterFd(
        regfd=FDataBasis(ybasis, regcoef.T),
        warpfd=warpfd,
        Wfd=FDataBasis(wbasis, wcoef),
        shift=shift,
        y0fd=y0fd,
        yfd=yfd,
        iterations=iters,
        criterion=crits,
    )
