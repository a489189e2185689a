"""R fda 6.3.0's ``odesolv``: solutions of the homogeneous equation ``L u = 0`` a ``pda_fd`` fit defines.

``L u = w_0 u + w_1 D u + ... + w_(m-1) D^(m-1) u + D^m u``, written as m first-order equations for
``(u, Du, ..., D^(m-1) u)``, is integrated from each column of ``ystart`` by R's own stepper, ported
step for step so that the accepted steps and values are R's: the Cash-Karp Runge-Kutta step (R's
``rkck``, Numerical Recipes' coefficients) with R's step-size control (``rkqs``: shrink by
``0.9 errmax^(-1/4)``, at most tenfold, until ``errmax <= 1``; grow by ``0.9 errmax^(-1/5)``, at most
fivefold), the error scaled by ``|y| + |h dy/dt| + 1e-30`` over the entries of ``ystart`` above 1e-10,
and the last step cut to end at the interval's end.

scipy's ``solve_ivp(method="RK45")`` is a different pair (Dormand-Prince) with another error norm and
step rule, so its steps and values would not be R's; hence this port of R's 100 lines.

R's ``rkck`` has one wrong coefficient: its sixth stage weighs the second by ``575/512`` where Cash and
Karp's is ``175/512``. The fifth-order solution and the error estimate then no longer belong to one
Runge-Kutta pair, and the solution is far less accurate than ``EPS`` (measured, R and this port alike:
``D^2 u = -u`` over one period from ``(1, 0)`` at ``EPS`` 1e-6 takes 1423 steps and ends 6.3e-3 off
``cos t``). ``cash_karp=True`` uses the published coefficient (then 1e-6 takes 23 steps and ends
3.6e-6 off); the default keeps R's, so that the steps and values are R's.

Two more of R's details are kept because they decide the steps: ``ystart``'s entries at or below 1e-10 do
not count in the first error estimate of a step, but after a rejected step R divides *all* the errors
by the counted scales, recycled (``yerr/yscal`` with a shorter ``yscal``), and so does this. Differences
from R: R prints progress dots (not here); R ends with a warning and no result after ``MAXSTP`` steps,
here a ValueError says to raise ``maxstp``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import check_finite, real_array, real_number
from ._aliases import r_names
from ._bases import basis_matrix, domain_of
from ._layout import split_basis

__all__ = ["OdeSolv", "odesolv"]

_MAXWARN = 10  # R's MAXWARN: steps forced up to hmin before it stops


class OdeSolv(NamedTuple):
    """R's ``odesolv`` list ``(tp, yp)``: ``res[0]``, ``res[1]`` as R's ``odeList[[1]]``, ``[[2]]``.

    Attributes
    ----------
    tp : ndarray, shape (n_points,)
        The times of the accepted steps, from the start to the end of the range.
    yp : ndarray, shape (m, n_solutions, n_points)
        ``yp[d, s, k]``: the ``d``-th derivative of solution ``s`` at ``tp[k]`` (R's layout).
    """

    tp: NDArray[np.float64]
    yp: NDArray[np.float64]


class _Weights:
    """``(w_0(t), ..., w_(m-1)(t))`` at one time: one basis row per distinct basis times the coefficients."""

    def __init__(self, fds: list[FDataBasis]) -> None:
        self.groups: list[tuple[Basis, list[int], NDArray[np.float64]]] = []
        for j, f in enumerate(fds):
            basis, _ = split_basis(f)
            for b, idx, _c in self.groups:
                if b == basis:
                    idx.append(j)
                    break
            else:
                self.groups.append((basis, [j], np.empty(0)))
        self.groups = [
            (b, idx, np.column_stack([np.asarray(fds[j].coefficients[0], dtype=float) for j in idx]))
            for b, idx, _ in self.groups
        ]
        self.m = len(fds)

    def __call__(self, t: float) -> NDArray[np.float64]:
        w = np.empty(self.m)
        at = np.array([t])
        for b, idx, c in self.groups:
            w[idx] = basis_matrix(b, at)[0] @ c
        return w


def _check_bwtlist(bwtlist: object) -> list[FDataBasis]:
    if not isinstance(bwtlist, (list, tuple)) or not bwtlist:
        raise TypeError("bwtlist must be a non-empty list of weight functions w_0, ..., w_(m-1) (pda_fd's bwtlist)")
    out = []
    for j, w in enumerate(bwtlist):
        fdw = getattr(w, "fd", w)  # a fixed_weight holds its curve in .fd, as R's fdPar
        if not isinstance(fdw, FDataBasis):
            raise TypeError(
                f"bwtlist[{j}] must be a weight function (an FDataBasis, as pda_fd returns); got {type(w).__name__}. "
                "An FdPar carries no coefficients: pass the fitted weights"
            )
        if isinstance(fdw.basis, VectorValuedBasis) or fdw.dim_codomain != 1 or fdw.n_samples != 1:
            raise ValueError(f"bwtlist[{j}] must be one curve of one variable; got {fdw.n_samples} curves")
        out.append(fdw)
    rng = domain_of(out[0].basis)
    for j, f in enumerate(out[1:], start=1):
        if domain_of(f.basis) != rng:
            raise ValueError(f"bwtlist[{j}] has the range {domain_of(f.basis)}, bwtlist[0] {rng}; ranges must agree")
    return out


def _positive(value: float | None, default: float, name: str) -> float:
    if value is None:
        return default
    v = real_number(value, name)
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a finite number > 0; got {value!r}")
    return v


@r_names(EPS="eps", MAXSTP="maxstp")
def odesolv(
    bwtlist: Sequence[FDataBasis],
    ystart: ArrayLike | None = None,
    h0: float | None = None,
    hmin: float | None = None,
    hmax: float | None = None,
    eps: float = 1e-4,
    maxstp: int = 1000,
    cash_karp: bool = False,
) -> OdeSolv:
    """R's ``odesolv(bwtlist, ystart, h0, hmin, hmax, EPS, MAXSTP)``: solve ``L u = 0`` (module docstring).

    Parameters
    ----------
    bwtlist : list of FDataBasis
        The weights ``w_0, ..., w_(m-1)`` of ``L`` (``pda_fd(...).bwtlist`` of one variable); m is
        the order. Their common range is the interval solved over.
    ystart : array_like, shape (m, n), optional
        Initial values: each column gives ``u, Du, ..., D^(m-1) u`` at the start (a vector is one
        column). Default: the identity, m solutions (R's default).
    h0, hmin, hmax : float, optional
        First trial step, smallest and largest step. Defaults (R's): width/100, width*1e-10, width/2.
    eps : float
        Error tolerance (R's ``EPS``, also accepted by that name).
    maxstp : int
        Most steps (R's ``MAXSTP``).
    cash_karp : bool
        ``True``: Cash and Karp's coefficient ``175/512`` in the sixth stage instead of R's ``575/512``
        (module docstring); the default ``False`` reproduces R.

    Returns
    -------
    OdeSolv
        ``(tp, yp)``, R's two results.

    Examples
    --------
    ``D^2 u + (2 pi)^2 u = 0`` on [0, 1] from ``u = 0, Du = 2 pi``: ``u = sin(2 pi t)``, within EPS with
    the published coefficients, far less closely with R's (module docstring).

    >>> from mocapfda.rfda import create_constant_basis, fd
    >>> const = create_constant_basis((0, 1))
    >>> bw = [fd([[(2 * np.pi) ** 2]], const), fd([[0.0]], const)]
    >>> tp, yp = odesolv(bw, [[0.0], [2 * np.pi]], eps=1e-8, cash_karp=True)
    >>> float(tp[-1]), bool(np.max(np.abs(yp[0, 0] - np.sin(2 * np.pi * tp))) < 1e-6)
    (1.0, True)
    >>> tp, yp = odesolv(bw, [[0.0], [2 * np.pi]], eps=1e-4)  # R's
    >>> tp.size, bool(np.max(np.abs(yp[0, 0] - np.sin(2 * np.pi * tp))) > 1e-3)
    (136, True)
    """
    fds = _check_bwtlist(bwtlist)
    norder = len(fds)
    tbeg, tend = domain_of(fds[0].basis)
    width = tend - tbeg
    if ystart is None:
        ystart = np.eye(norder)
    ys = real_array(ystart, "ystart", what="an (m, n) matrix of initial values")
    if ys.ndim == 1:
        ys = ys[:, None]
    if ys.ndim != 2 or ys.shape[0] != norder or ys.shape[1] < 1:
        raise ValueError(
            f"ystart must have m = {norder} rows, one per derivative 0..m-1 (R: 'YSTART has incorrect dimensions'); "
            f"got shape {np.shape(ystart)}"
        )
    check_finite(ys, "ystart")
    h0v = _positive(h0, width / 100, "h0")
    hminv = _positive(hmin, width * 1e-10, "hmin")
    hmaxv = _positive(hmax, width * 0.5, "hmax")
    epsv = _positive(eps, 1e-4, "eps")
    if isinstance(maxstp, bool) or not isinstance(maxstp, (int, np.integer, float)) or maxstp < 1:
        raise ValueError(f"maxstp must be a positive whole number of steps; got {maxstp!r}")
    if isinstance(maxstp, float) and not float(maxstp).is_integer():
        raise ValueError(f"maxstp must be a whole number of steps; got {maxstp!r}")
    weights = _Weights(fds)
    b62 = 175 / 512 if cash_karp else 575 / 512

    def derivs(t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """R's ``derivs``: ``dy/dt = W(t) y``, W the companion matrix of L (ones above the diagonal)."""
        dy = np.empty_like(y)
        dy[:-1] = y[1:]
        dy[-1] = -weights(t) @ y
        return dy

    index = np.abs(ys.ravel(order="F")) > 1e-10  # R: index <- abs(c(ystart)) > 1e-10, fixed at the start
    y = ys.copy()
    tnow = tbeg
    h = min(h0v, hmaxv)
    tp = [tnow]
    yp = [y.copy()]
    iwarn = 0
    for nstp in range(1, int(maxstp) + 1):
        dydt = derivs(tnow, y)
        yscal = (np.abs(y) + np.abs(h * dydt) + 1e-30).ravel(order="F")[index]
        if nstp > 1:
            tp.append(tnow)
            yp.append(y.copy())
        if (tnow + h - tend) * (tnow + h - tbeg) > 0:
            h = tend - tnow
        tnow, y, h, hnext = _rkqs(y, dydt, tnow, h, derivs, yscal, index, epsv, b62)
        if (tnow - tend) * (tend - tbeg) >= 0:
            tp.append(tnow)
            yp.append(y.copy())
            return OdeSolv(np.asarray(tp), np.stack(yp, axis=2))
        if abs(hnext) < hminv:
            warnings.warn("Stepsize smaller than minimum (R's warning)", RuntimeWarning, stacklevel=2)
            hnext = hminv
            iwarn += 1
            if iwarn >= _MAXWARN:
                raise ValueError(
                    f"odesolv: the step fell below hmin {_MAXWARN} times (R: 'Too many warnings.'); "
                    "the equation is stiff or eps too small: raise eps or lower hmin"
                )
        h = min(hnext, hmaxv)
    raise ValueError(
        f"odesolv took maxstp = {maxstp} steps and reached t = {tnow:.6g} of [{tbeg:.6g}, {tend:.6g}] "
        "(R: warning 'Too many steps.' and no result); raise maxstp or eps"
    )


def _rkqs(
    y: NDArray[np.float64],
    dydt: NDArray[np.float64],
    tnow: float,
    htry: float,
    derivs: object,
    yscal: NDArray[np.float64],
    index: NDArray[np.bool_],
    eps: float,
    b62: float,
) -> tuple[float, NDArray[np.float64], float, float]:
    """R's ``rkqs``: one accepted step ``(t, y, h, h_next)`` of R's step-size control."""
    h = htry
    ytemp, yerr = _rkck(y, dydt, tnow, h, derivs, b62)
    errmax = float(np.max(np.abs(yerr.ravel(order="F")[index] / yscal))) / eps
    while errmax > 1:
        htemp = 0.9 * h * (errmax**-0.25)
        h = max(abs(htemp), 0.1 * abs(h))
        tnew = tnow + h
        if tnew == tnow:
            raise ValueError("stepsize underflow in rkqs (R's message): raise eps")
        ytemp, yerr = _rkck(y, dydt, tnow, h, derivs, b62)
        # R divides every error by the counted scales, recycled: yerr/yscal with yerr unsubscripted
        flat = yerr.ravel(order="F")
        errmax = float(np.max(np.abs(flat / np.resize(yscal, flat.size)))) / eps
    hnext = 0.9 * h * (errmax**-0.2) if errmax > 1.89e-4 else 5.0 * h
    return tnow + h, ytemp, h, hnext


_C1, _C3, _C4, _C6 = 37 / 378, 250 / 621, 125 / 594, 512 / 1771
_DC5 = -277 / 14336
_DC1, _DC3, _DC4, _DC6 = _C1 - 2825 / 27648, _C3 - 18575 / 48384, _C4 - 13525 / 55296, _C6 - 0.25


def _rkck(
    y: NDArray[np.float64], dydt: NDArray[np.float64], tnow: float, h: float, derivs: object, b62: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """R's ``rkck``: one Cash-Karp step and its error estimate (R's operation order, for R's rounding)."""
    f = derivs
    assert callable(f)
    ytemp = y + h * 0.2 * dydt
    ak2 = f(tnow + 0.2 * h, ytemp)
    ytemp = y + h * (0.075 * dydt + 0.225 * ak2)
    ak3 = f(tnow + 0.3 * h, ytemp)
    ytemp = y + h * (0.3 * dydt - 0.9 * ak2 + 1.2 * ak3)
    ak4 = f(tnow + 0.6 * h, ytemp)
    ytemp = y + h * (-11 * dydt / 54 + 2.5 * ak2 + (-70 * ak3 + 35 * ak4) / 27)
    ak5 = f(tnow + h, ytemp)
    ytemp = y + h * (1631 * dydt / 55296 + b62 * ak2 + 575 * ak3 / 13824 + 44275 * ak4 / 110592 + 253 * ak5 / 4096)
    ak6 = f(tnow + 0.875 * h, ytemp)
    yout = y + h * (_C1 * dydt + _C3 * ak3 + _C4 * ak4 + _C6 * ak6)
    yerr = h * (_DC1 * dydt + _DC3 * ak3 + _DC4 * ak4 + _DC5 * ak5 + _DC6 * ak6)
    return yout, yerr
