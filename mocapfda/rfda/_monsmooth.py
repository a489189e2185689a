"""R fda 6.3.0's ``smooth.monotone`` / ``eval.monfd`` and ``smooth.pos`` / ``eval.posfd``.

Monotone smoothing fits ``y ~ beta0 + beta1 h(t)`` with ``h = integral exp W``
(W in a basis) by minimising the penalised mean squared error over W's
coefficients; positive smoothing fits ``y ~ exp W``. Both are R's own
iterative optimiser, ported step for step (no R code copied) so that a fit
follows R's path: a Newton direction from R's approximate Hessian, R's
``stepchk`` (coefficient limits) and ``stepit`` (cubic-interpolation line
search), and R's stopping rules. :func:`~._monotone.monfn` and
:func:`~._monotone.mongrad` reproduce R's trapezoid-Romberg integrals, so the
values R's optimiser sees are R's values to rounding.

R's quirks kept, each named where it is kept: ``y2cmap`` of
``smooth.monotone`` uses ``lambda^2`` times the penalty (R multiplies its
already-scaled ``Kmat`` by ``lambda`` again); ``stepchk`` recycles a short
logical index when some coefficients are inactive; ``smooth.pos`` scales its
convergence test by the mean square of *all* curves of the variable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import check_finite, check_not_empty, real_array, real_number
from ._aliases import r_names
from ._bases import basis_matrix, domain_of
from ._fdops import eval_penalty, project_basis
from ._fdpar import FdPar, fdpar
from ._layout import coefs_to_r, fd_from_r, split_basis
from ._lfd import as_lfd, lfd_weights
from ._linesearch import stepchk as _stepchk
from ._linesearch import stepit as _stepit
from ._monotone import monfn, mongrad

__all__ = ["FitState", "SmoothMonotone", "SmoothPos", "eval_monfd", "eval_posfd", "smooth_monotone", "smooth_pos"]


@dataclass(frozen=True)
class FitState:
    """R's ``Flist`` entry of one curve: criterion, gradient and gradient norm at the solution."""

    f: float
    grad: NDArray[np.float64]
    norm: float


@dataclass(frozen=True)
class SmoothMonotone:
    """R's ``monfd`` list: the result of :func:`smooth_monotone`.

    Attributes
    ----------
    wfd : FDataBasis
        R's ``Wfdobj``: W of every curve (``h = integral exp W``).
    beta : ndarray
        (ncov + 1, ncurve[, nvar]): the regression coefficients, the last row
        multiplying ``h`` (without ``zmat``: intercept and slope).
    yhatfd : FDataBasis or None
        ``beta0 + beta1 h`` projected on W's basis (``None`` with ``zmat``, as R).
    flist : list of FitState
        One per curve (variables outer, curves inner, as R).
    y2cmap : list of ndarray
        One (nbasis, n) map per curve, R's formula (see the module note).
    argvals, y : ndarray
        The data, as R keeps them.
    """

    wfd: FDataBasis
    beta: NDArray[np.float64]
    yhatfd: FDataBasis | None
    flist: list[FitState]
    y2cmap: list[NDArray[np.float64]]
    argvals: NDArray[np.float64]
    y: NDArray[np.float64]


@dataclass(frozen=True)
class SmoothPos:
    """R's ``posfd`` list: the result of :func:`smooth_pos` (``y ~ exp W``)."""

    wfd: FDataBasis
    flist: list[FitState]
    argvals: NDArray[np.float64]
    y: NDArray[np.float64]


def _symsolve(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``symsolve``: symmetrise, then solve through the Cholesky factor."""
    import scipy.linalg

    if np.max(np.abs(a - a.T)) / np.max(np.abs(a)) > 1e-10:
        raise ValueError("the Hessian is not symmetric (R's symsolve: 'Argument not symmetric.')")
    a = (a + a.T) / 2
    return np.asarray(scipy.linalg.cho_solve(scipy.linalg.cho_factor(a), b))


# ---------------------------------------------------------------- input checks


def _check_argvals(argvals: ArrayLike, basis: Basis, least: int) -> NDArray[np.float64]:
    t = real_array(argvals, "argvals").ravel()
    if t.size < least:
        raise ValueError(f"argvals has {t.size} values; R needs at least {least}: pass more observation points")
    check_finite(t, "argvals")
    lo, hi = domain_of(basis)
    if t.min() < lo - 1e-10 or t.max() > hi + 1e-10:
        raise ValueError(
            f"argvals run from {t.min()} to {t.max()}, outside the basis interval [{lo}, {hi}]; "
            "pass a basis whose range covers the points"
        )
    return t


def _check_y(y: ArrayLike, n: int) -> NDArray[np.float64]:
    """y as (n, ncurve, nvar), as R's ``ycheck`` accepts (vector, matrix, 3-D array)."""
    arr = real_array(y, "y")
    check_not_empty(arr, "y", axes="(n_points[, n_curves[, n_variables]])")
    check_finite(arr, "y")
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim > 3 or arr.shape[0] != n:
        raise ValueError(
            f"y must have one row per argument value ({n}) and at most 3 dimensions "
            f"(points x curves [x variables]); got shape {arr.shape}"
        )
    return arr if arr.ndim == 3 else arr[:, :, None]


def _check_weights(wtvec: ArrayLike | None, n: int) -> NDArray[np.float64]:
    if wtvec is None:
        return np.ones(n)
    w = real_array(wtvec, "wtvec").ravel()
    if w.size != n:
        raise ValueError(f"wtvec has {w.size} weights for {n} points; pass one weight per point")
    check_finite(w, "wtvec")
    if np.any(w <= 0):
        raise ValueError("wtvec has weights <= 0; every weight must be positive (drop the point instead)")
    return w


def _check_wfdpar(
    wfdpar: FdPar | Basis | FDataBasis, ncurve: int, nvar: int
) -> tuple[Basis, LinearDifferentialOperator, float, NDArray[np.float64]]:
    """(basis, lfd, lambda, starting coefficients (nbasis, ncurve, nvar)) as R's fdParcheck."""
    if isinstance(wfdpar, FDataBasis):
        basis, _ = split_basis(wfdpar)
        start = coefs_to_r(wfdpar)
        start = start if start.ndim == 3 else start[:, :, None]
        # R keeps the fd's coefficients as starting values when their shape fits, zeros otherwise
        if start.shape[1:] != (ncurve, nvar):
            start = np.zeros((basis.n_basis, ncurve, nvar))
        return basis, fdpar(basis).lfd, 0.0, np.array(start, dtype=float)
    if isinstance(wfdpar, Basis) and not isinstance(wfdpar, VectorValuedBasis):
        wfdpar = fdpar(wfdpar)
    if not isinstance(wfdpar, FdPar):
        raise TypeError(
            f"wfdpar must be an FdPar (fdpar(basis, lfd, lambda_)), a scalar Basis or an FDataBasis of "
            f"starting values; got {type(wfdpar).__name__}"
        )
    no_penmat(wfdpar, "monotone and positive smoothing")
    return wfdpar.basis, wfdpar.lfd, wfdpar.lambda_, np.zeros((wfdpar.basis.n_basis, ncurve, nvar))


def no_penmat(par: FdPar, what: str) -> None:
    """Refuse an fdPar's ``penmat`` where R computes ``eval.penalty(basis, Lfd)`` and ignores it."""
    if getattr(par, "penmat", None) is not None:
        raise ValueError(
            f"{what} uses the penalty of the fdpar's lfd (R's eval.penalty) and ignores penmat, as R does; "
            "pass the roughness as lfd instead of penmat"
        )


def _basis_of(wfdpar: object) -> Basis:
    """W's basis, before the data are checked (the points must lie in its interval)."""
    if isinstance(wfdpar, FdPar):
        return wfdpar.basis
    if isinstance(wfdpar, FDataBasis):
        return split_basis(wfdpar)[0]
    if isinstance(wfdpar, Basis) and not isinstance(wfdpar, VectorValuedBasis):
        return wfdpar
    raise TypeError(
        f"wfdpar must be an FdPar (fdpar(basis, lfd, lambda_)), a scalar Basis or an FDataBasis of "
        f"starting values; got {type(wfdpar).__name__}"
    )


def _check_options(conv: float, iterlim: int, dbglev: int) -> tuple[float, int]:
    c = real_number(conv, "conv")
    if c <= 0:
        raise ValueError(f"conv must be > 0 (the change in the criterion that stops the iterations); got {conv!r}")
    if isinstance(iterlim, bool) or not isinstance(iterlim, (int, np.integer)) or iterlim < 0:
        raise ValueError(f"iterlim must be an integer >= 0 (the number of iterations); got {iterlim!r}")
    if isinstance(dbglev, bool) or not isinstance(dbglev, (int, np.integer)):
        raise TypeError(f"dbglev must be an integer (R's print level; nothing is printed here); got {dbglev!r}")
    return c, int(iterlim)


def _lstsq_weighted(x: NDArray[np.float64], y: NDArray[np.float64], w: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``lsfit(x, y, wt=w, intercept=FALSE)$coef``: Householder QR of sqrt(w) x, as R's LINPACK dqrdc2.

    A QR (not numpy's SVD-based lstsq) so that rounding follows R's where the
    criterion is flat in W (covariates in ``zmat``) and small differences grow
    over the iterations.
    """
    import scipy.linalg

    r = np.sqrt(w)
    q, rr = np.linalg.qr(x * r[:, None])
    return np.asarray(scipy.linalg.solve_triangular(rr, q.T @ (y * r)))


# ---------------------------------------------------------------- monotone smoothing


class _Monotone:
    """R's ``fngrad.smooth.monotone`` and ``hesscal.smooth.monotone`` for one curve."""

    def __init__(
        self,
        t: NDArray[np.float64],
        basis: Basis,
        zmat: NDArray[np.float64] | None,
        w: NDArray[np.float64],
        lam: float,
        kmat: NDArray[np.float64],
        inact: NDArray[np.bool_],
    ):
        self.t, self.basis, self.zmat, self.w, self.lam, self.kmat, self.inact = t, basis, zmat, w, lam, kmat, inact
        self.n = t.size
        self.lead = np.ones((self.n, 1)) if zmat is None else zmat
        self.wroot = np.sqrt(w)

    def fngrad(
        self, y: NDArray[np.float64], c: NDArray[np.float64]
    ) -> tuple[FitState, NDArray[np.float64], NDArray[np.float64]]:
        h = monfn(self.t, self.basis, c)
        dyhat = mongrad(self.t, self.basis, c)  # (n, nbasis)
        xmat = np.column_stack([self.lead, h])
        beta = _lstsq_weighted(xmat, y, self.w)
        res = y - xmat @ beta
        f = float(np.mean(res**2 * self.w))
        # R's gradient loop over basis functions, vectorised: only the last column of X depends
        # on W, so dX_j b = b_last * dyhat[:, j] and grad_j = 2 b' X' W dX_j b - 2 y' W dX_j b
        wx = xmat * self.w[:, None]
        grad = 2 * beta[-1] * ((wx @ beta) @ dyhat - (self.w * y) @ dyhat) / self.n
        if self.lam > 0:
            grad = grad + 2 * self.kmat @ c
            f = f + float(c @ self.kmat @ c)
        grad[self.inact] = 0
        return FitState(f, grad, float(np.sqrt(np.sum(grad**2)))), beta, dyhat

    def hess(self, beta: NDArray[np.float64], dyhat: NDArray[np.float64]) -> NDArray[np.float64]:
        temp = beta[-1] * dyhat * self.wroot[:, None]
        hess = 2 * temp.T @ temp / self.n
        if self.lam > 0:
            hess = hess + 2 * self.kmat
        if np.any(self.inact):
            hess[self.inact, :] = 0
            hess[:, self.inact] = 0
            hess[np.ix_(self.inact, self.inact)] = np.eye(int(self.inact.sum()))
        return hess


@r_names(WfdParobj="wfdpar")
def smooth_monotone(
    argvals: ArrayLike,
    y: ArrayLike,
    wfdpar: FdPar | Basis | FDataBasis,
    wtvec: ArrayLike | None = None,
    zmat: ArrayLike | None = None,
    conv: float = 1e-4,
    iterlim: int = 50,
    active: ArrayLike | None = None,
    dbglev: int = 1,
    inprod: str = "exact",
) -> SmoothMonotone:
    """R's ``smooth.monotone``: fit ``y ~ beta0 + beta1 integral exp W`` (a monotone curve).

    Parameters
    ----------
    argvals : array_like, shape (n,)
        Observation points (at least 3), inside W's basis interval.
    y : array_like, shape (n,), (n, ncurve) or (n, ncurve, nvar)
        Observations, R's layout.
    wfdpar : FdPar, Basis or FDataBasis
        W's basis, roughness operator and lambda (R's ``WfdParobj``; an
        FDataBasis gives starting coefficients and lambda 0, as R).
    wtvec : array_like, optional
        Positive weight per point (default 1).
    zmat : array_like, shape (n, ncov), optional
        Covariates that replace the intercept column (R's ``zmat``).
    conv : float
        Stop when the criterion changes by less than this.
    iterlim : int
        Maximum number of Newton iterations per curve.
    active : array_like of bool, shape (nbasis,), optional
        Coefficients that are estimated (default all); the others stay at their start.
    dbglev : int
        R's print level; accepted for R calls, nothing is printed.
    inprod : {"exact", "r"}
        How the penalty matrix is integrated (R fda's scheme with ``"r"``).

    Returns
    -------
    SmoothMonotone

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis, fdpar
    >>> t = np.linspace(0, 1, 21)
    >>> y = 2 + 3 * t**2
    >>> fit = smooth_monotone(t, y, fdpar(create_bspline_basis((0, 1), 5), 2, 1e-4))
    >>> bool(np.all(np.diff(eval_monfd(t, fit.wfd)[:, 0]) > 0))
    True
    """
    c_conv, c_iterlim = _check_options(conv, iterlim, dbglev)
    t = _check_argvals(argvals, _basis_of(wfdpar), 3)
    n = t.size
    yy = _check_y(y, n)
    ndim = np.asarray(y).ndim
    _, ncurve, nvar = yy.shape
    basis, lfd, lam, coef0 = _check_wfdpar(wfdpar, ncurve, nvar)
    nbasis = basis.n_basis
    w = _check_weights(wtvec, n)
    z = None
    if zmat is not None:
        z = real_array(zmat, "zmat")
        z = z[:, None] if z.ndim == 1 else z
        if z.ndim != 2 or z.shape[0] != n:
            raise ValueError(f"zmat must be (n, ncov) with n = {n} rows, one per point; got shape {z.shape}")
        check_finite(z, "zmat")
    if active is None:
        act = np.ones(nbasis, dtype=bool)
    else:
        act = np.asarray(active)
        if act.dtype != bool or act.shape != (nbasis,):
            raise ValueError(f"active must be {nbasis} booleans, one per coefficient of W; got {active!r}")
    kmat = lam * eval_penalty(basis, lfd, inprod=inprod) if lam > 0 else np.zeros((nbasis, nbasis))
    model = _Monotone(t, basis, z, w, lam, kmat, ~act)
    climit = np.concatenate([-100 * np.ones(nbasis), 100 * np.ones(nbasis)])
    ncovp1 = (1 if z is None else z.shape[1]) + 1
    coef = np.zeros((nbasis, ncurve, nvar))
    beta = np.zeros((ncovp1, ncurve, nvar))
    flist: list[FitState] = []
    y2cmap: list[NDArray[np.float64]] = []
    for ivar in range(nvar):
        for icurve in range(ncurve):
            yi = yy[:, icurve, ivar]
            c, b, state, dyhat = _monotone_curve(
                model, yi, coef0[:, icurve, ivar].copy(), c_conv, c_iterlim, climit, act, dbglev
            )
            coef[:, icurve, ivar] = c
            beta[:, icurve, ivar] = b
            flist.append(state)
            # R: solve(crossprod(Dyhat) + lambda*Kmat) %*% t(Dyhat)/sqrt(n), with Kmat already
            # lambda times the penalty (so lambda^2 here): R's formula, kept
            y2cmap.append(np.linalg.solve(dyhat.T @ dyhat + lam * kmat, dyhat.T) / np.sqrt(n))
    wfd = fd_from_r(basis, coef[:, :, 0] if ndim < 3 else coef)
    yhatfd = None
    if z is None:
        lo, hi = domain_of(basis)
        evalarg = np.linspace(lo, hi, 10 * nbasis + 1)
        hmat = eval_monfd(evalarg, wfd)
        hmat = hmat if hmat.ndim == 3 else hmat[:, :, None]
        yhat = beta[0][None] + beta[1][None] * hmat
        yc = project_basis(yhat.reshape(evalarg.size, -1), evalarg, basis).reshape(nbasis, ncurve, nvar)
        yhatfd = fd_from_r(basis, yc[:, :, 0] if ndim < 3 else yc)
    out_beta = beta[:, :, 0] if ndim < 3 else beta
    out_y = yy[:, :, 0] if ndim < 3 else yy
    return SmoothMonotone(wfd, out_beta, yhatfd, flist, y2cmap, t, out_y)


def _monotone_curve(
    model: _Monotone,
    yi: NDArray[np.float64],
    cveci: NDArray[np.float64],
    conv: float,
    iterlim: int,
    climit: NDArray[np.float64],
    active: NDArray[np.bool_],
    dbglev: int,
) -> tuple[NDArray[np.float64], NDArray[np.float64], FitState, NDArray[np.float64]]:
    """R's iteration loop of ``smooth.monotone`` for one curve."""

    def direction(state: FitState, beta: NDArray[np.float64], dy: NDArray[np.float64]) -> NDArray[np.float64]:
        # R's linesearch.smooth.monotone: Newton direction; steepest descent when the angle to
        # -grad is near 90 degrees, a fallback R applies only at dbglev >= 2 (kept)
        d = -_symsolve(model.hess(beta, dy), state.grad)
        if dbglev >= 2:
            cos = -float(state.grad @ d) / np.sqrt(float(state.grad @ state.grad) * float(d @ d))
            if cos < 1e-7:
                d = -state.grad
        return d

    flisti, betai, dyhat = model.fngrad(yi, cveci)
    deltac = direction(flisti, betai, dyhat)
    maxstepiter, maxstep = 10, 100.0
    trial = 1.0
    reset = False
    lm = np.zeros((3, 5))
    betaold, cvecold, fold = betai, cveci, flisti
    for _ in range(iterlim):
        dblwrd = [False, False]
        limwrd = [False, False]
        ind, ips = 0, 0
        lm[1, 0] = float(deltac @ flisti.grad)
        sdg = float(np.sqrt(np.sum(deltac**2)))
        deltac = deltac / sdg
        lm[1, 0] /= sdg
        lm[:, 0:4] = np.array([0.0, lm[1, 0], flisti.f])[:, None]
        if lm[1, 0] >= -1e-7:  # initial slope nonnegative or too small: R stops
            break
        lm[0, 4] = trial
        cvecnew = cveci
        for _step in range(maxstepiter):
            lm[0, 4], ind, limwrd = _stepchk(lm[0, 4], cveci, deltac, limwrd, ind, climit, active)
            if lm[0, 4] <= 1e-7:
                flisti = fold
                cvecnew = cveci
                break
            cvecnew = cveci + lm[0, 4] * deltac
            flisti, betai, dyhat = model.fngrad(yi, cvecnew)
            lm[2, 4] = flisti.f
            lm[1, 4] = float(deltac @ flisti.grad)
            ips, ind, dblwrd = _stepit(lm, ips, dblwrd, maxstep)
            trial = lm[0, 4]
            if ind in (0, 5):
                break
        cveci = cvecnew
        if flisti.f > fold.f:  # criterion increased: back to the last point, steepest descent
            betai, cveci, flisti = betaold, cvecold, fold
            deltac = -flisti.grad
            if reset:
                break
            reset = True
        else:
            if abs(fold.f - flisti.f) < conv:
                break
            cvecold, betaold, fold = cveci, betai, flisti
            deltac = direction(flisti, betai, dyhat)
            reset = False
    return cveci, betai, flisti, dyhat


def _check_wfd(wfd: object, name: str = "wfd") -> tuple[Basis, NDArray[np.float64], bool]:
    """(basis, coefficients (nbasis, ncurve, nvar), several variables?) of W."""
    if not isinstance(wfd, FDataBasis):
        raise TypeError(f"{name} must be an FDataBasis (W, e.g. smooth_monotone(...).wfd); got {type(wfd).__name__}")
    basis, _ = split_basis(wfd)
    c = coefs_to_r(wfd)
    multi = c.ndim == 3
    return basis, (c if multi else c[:, :, None]), multi


def _integer_order(lfd: object, most: int, what: str) -> int:
    """The order m of an integer operator D^m (R's ``is.integerLfd``), 0..most."""
    op = as_lfd(lfd)
    weights = lfd_weights(op)
    m = weights.size - 1
    if np.any(weights[:-1] != 0) or weights[-1] != 1:
        raise ValueError(f"lfd must be a plain derivative D^m (R's integer operator) for {what}; got weights {weights}")
    if m > most:
        raise ValueError(f"lfd must be a derivative order 0..{most} for {what}; got {m}")
    return m


@r_names(Wfdobj="wfd")
def eval_monfd(evalarg: ArrayLike, wfd: FDataBasis, lfd: int | LinearDifferentialOperator = 0) -> NDArray[np.float64]:
    """R's ``eval.monfd``: ``h = integral exp W`` (order 0) or its derivatives 1..3 at ``evalarg``.

    Order 0 is R's trapezoid-Romberg integral (R's ``monfn``); orders 1-3 are
    ``exp W``, ``W' exp W`` and ``(W'' + W'^2) exp W``.

    Returns
    -------
    ndarray
        (n, ncurve), or (n, ncurve, nvar) for several variables.

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis, fd
    >>> w = fd(np.zeros(4), create_bspline_basis((0, 2), 4))  # W = 0: h(t) = t
    >>> np.round(eval_monfd([0.0, 1.0, 2.0], w)[:, 0], 10)
    array([0., 1., 2.])
    """
    basis, c, multi = _check_wfd(wfd)
    m = _integer_order(lfd, 3, "eval_monfd (R implements derivatives up to 3)")
    x = real_array(evalarg, "evalarg").ravel()
    check_finite(x, "evalarg")
    nb, ncurve, nvar = c.shape
    flat = c.reshape(nb, -1)
    if m == 0:
        out = np.column_stack([monfn(x, basis, flat[:, k]) for k in range(flat.shape[1])])
    else:
        ew = np.exp(basis_matrix(basis, x) @ flat)
        if m == 1:
            out = ew
        elif m == 2:
            out = (basis_matrix(basis, x, 1) @ flat) * ew
        else:
            out = (basis_matrix(basis, x, 2) @ flat + (basis_matrix(basis, x, 1) @ flat) ** 2) * ew
    out = out.reshape(x.size, ncurve, nvar)
    return out if multi else out[:, :, 0]


# ---------------------------------------------------------------- positive smoothing


@r_names(WfdParobj="wfdpar")
def smooth_pos(
    argvals: ArrayLike,
    y: ArrayLike,
    wfdpar: FdPar | Basis | FDataBasis,
    wtvec: ArrayLike | None = None,
    conv: float = 1e-4,
    iterlim: int = 50,
    dbglev: int = 1,
    inprod: str = "exact",
) -> SmoothPos:
    """R's ``smooth.pos``: fit ``y ~ exp W`` (a positive curve), R's Newton iterations.

    Parameters are :func:`smooth_monotone`'s (no ``zmat`` or ``active``; R's
    coefficient limits are +-400 here).

    Returns
    -------
    SmoothPos

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis, fdpar
    >>> t = np.linspace(0, 1, 31)
    >>> fit = smooth_pos(t, np.exp(np.sin(3 * t)), fdpar(create_bspline_basis((0, 1), 7), 2, 1e-6))
    >>> bool(np.max(np.abs(eval_posfd(t, fit.wfd)[:, 0] - np.exp(np.sin(3 * t)))) < 1e-2)
    True
    """
    c_conv, c_iterlim = _check_options(conv, iterlim, dbglev)
    t = _check_argvals(argvals, _basis_of(wfdpar), 2)
    n = t.size
    yy = _check_y(y, n)
    _, ncurve, nvar = yy.shape
    basis, lfd, lam, coef0 = _check_wfdpar(wfdpar, ncurve, nvar)
    nbasis = basis.n_basis
    w = _check_weights(wtvec, n)
    kmat = lam * eval_penalty(basis, lfd, inprod=inprod) if lam > 0 else np.zeros((nbasis, nbasis))
    phi = basis_matrix(basis, t)
    climit = np.concatenate([-400 * np.ones(nbasis), 400 * np.ones(nbasis)])
    active = np.ones(nbasis, dtype=bool)

    def pensse(yi: NDArray[np.float64], c: NDArray[np.float64]) -> FitState:
        ew = np.exp(phi @ c)
        res = yi - ew
        f = float(np.mean(w * res**2) + c @ kmat @ c)
        g = -2 * phi.T @ (w * res * ew) / n + 2 * kmat @ c
        return FitState(f, g, float(np.sqrt(np.mean(g**2))))

    def hess(c: NDArray[np.float64]) -> NDArray[np.float64]:
        ew = np.exp(phi @ c)
        return np.asarray(2 * (phi * (w * ew**2)[:, None]).T @ phi / n + 2 * kmat)

    coef = np.zeros((nbasis, ncurve, nvar))
    flist: list[FitState] = []
    for ivar in range(nvar):
        # R scales the convergence test by the mean square of all curves of the variable
        sclfac = float(np.mean(yy[:, :, ivar] ** 2))
        for icurve in range(ncurve):
            yi = yy[:, icurve, ivar]
            cveci = coef0[:, icurve, ivar].copy()
            fold = pensse(yi, cveci)
            deltac = np.asarray(-np.linalg.solve(hess(cveci), fold.grad), dtype=np.float64)
            maxstepiter, maxstep = 10, 400.0
            trial = 1.0
            lm = np.zeros((3, 5))
            flisti = fold
            gvec = fold.grad
            for _ in range(c_iterlim):
                dblwrd = [False, False]
                limwrd = [False, False]
                ind, ips = 0, 0
                lm[1, 0] = float(deltac @ flisti.grad)
                sdg = float(np.sqrt(np.sum(deltac**2)))
                deltac = deltac / sdg
                lm[1, 0] /= sdg
                lm[:, 0:4] = np.array([0.0, lm[1, 0], flisti.f])[:, None]
                if lm[1, 0] >= -1e-5:  # slope nonnegative or too small (R's -1e-5 here)
                    break
                lm[0, 4] = trial
                cvecnew, gvecnew = cveci, gvec
                for _step in range(maxstepiter):
                    lm[0, 4], ind, limwrd = _stepchk(lm[0, 4], cveci, deltac, limwrd, ind, climit, active)
                    if lm[0, 4] <= 1e-7:
                        flisti = fold
                        cvecnew, gvecnew = cveci, gvec
                        break
                    cvecnew = cveci + lm[0, 4] * deltac
                    flisti = pensse(yi, cvecnew)
                    gvecnew = flisti.grad
                    lm[2, 4] = flisti.f
                    lm[1, 4] = float(deltac @ gvecnew)
                    ips, ind, dblwrd = _stepit(lm, ips, dblwrd, maxstep)
                    trial = lm[0, 4]
                    if ind in (0, 5):
                        break
                cveci, gvec = cvecnew, gvecnew
                if abs(flisti.f - fold.f) < sclfac * c_conv:
                    break
                if flisti.f >= fold.f:
                    break
                deltac = np.asarray(-np.linalg.solve(hess(cveci), gvec), dtype=np.float64)
                cosangle = -float(gvec @ deltac) / np.sqrt(float(gvec @ gvec) * float(deltac @ deltac))
                if cosangle < 0:
                    deltac = -gvec
                fold = flisti
            coef[:, icurve, ivar] = cveci
            flist.append(flisti)
    wfd = fd_from_r(basis, coef[:, :, 0] if np.asarray(y).ndim < 3 else coef)
    out_y = yy[:, :, 0] if np.asarray(y).ndim < 3 else yy
    return SmoothPos(wfd, flist, t, out_y)


@r_names(Wfdobj="wfd")
def eval_posfd(evalarg: ArrayLike, wfd: FDataBasis, lfd: int | LinearDifferentialOperator = 0) -> NDArray[np.float64]:
    """R's ``eval.posfd``: ``exp W`` (order 0) or its first derivative ``W' exp W`` at ``evalarg``.

    As R, points more than 1e-10 outside W's interval are dropped. R's
    formula for higher orders, ``exp(W) * (L W)``, is not the derivative of
    ``exp W`` beyond the first, so orders above 1 are refused here.

    Returns
    -------
    ndarray, shape (n, ncurve)

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis, fd
    >>> w = fd(np.zeros(4), create_bspline_basis((0, 1), 4))
    >>> eval_posfd([0.0, 0.5], w)[:, 0]
    array([1., 1.])
    """
    basis, c, multi = _check_wfd(wfd)
    if multi:
        raise ValueError("eval_posfd takes W of one variable (R's eval.posfd has no 3-D case)")
    m = _integer_order(lfd, 1, "eval_posfd (R's formula is the derivative only up to order 1)")
    x = real_array(evalarg, "evalarg").ravel()
    check_finite(x, "evalarg")
    lo, hi = domain_of(basis)
    x = x[(x >= lo - 1e-10) & (x <= hi + 1e-10)]
    flat = c[:, :, 0]
    out = np.exp(basis_matrix(basis, x) @ flat)
    if m == 1:
        out = out * (basis_matrix(basis, x, 1) @ flat)
    return np.asarray(out)
