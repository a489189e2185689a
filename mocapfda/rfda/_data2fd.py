"""R's ``smooth.basisPar`` and ``Data2fd``: smoothing in one call, with R's defaults.

Both build the ``fdPar`` themselves and call :func:`smooth_basis`, as R does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from ._aliases import r_names
from ._bases import create_bspline_basis, domain_of
from ._fdextra import with_fdnames
from ._fdpar import FdPar, fdpar
from ._smooth import SmoothBasisResult, smooth_basis

__all__ = ["data2fd", "smooth_basis_par"]


def _basis_from(fdobj: object, argvals: np.ndarray, name: str) -> Basis:
    """R's reading of ``fdobj``: None -> B-splines with a break at every argval; int -> that order."""
    if fdobj is None or (isinstance(fdobj, (int, np.integer)) and not isinstance(fdobj, bool)):
        norder = 4 if fdobj is None else int(fdobj)
        if norder <= 0:
            raise ValueError(f"{name} as a number is a B-spline order and must be a positive integer; got {fdobj}")
        brk = np.unique(argvals)
        if brk.size < 2:
            raise ValueError(
                f"the default basis puts a break at every argval, which needs >= 2 distinct argvals; got {brk.size}"
            )
        # R: create.bspline.basis(argvals, norder = .): every argument value is a break
        return create_bspline_basis(brk if brk.size > 2 else (brk[0], brk[-1]), norder=norder)
    if isinstance(fdobj, FdPar):
        return fdobj.basis
    if isinstance(fdobj, FDataBasis):
        fdobj = fdobj.basis
    if isinstance(fdobj, VectorValuedBasis):
        raise TypeError(f"{name} must be the scalar basis of one variable, not a VectorValuedBasis")
    if isinstance(fdobj, Basis):
        return fdobj
    raise TypeError(
        f"{name} must be None (R's default B-spline basis), a B-spline order (int), a scikit-fda "
        f"Basis, an FDataBasis or an FdPar; got {type(fdobj).__name__}"
    )


def _argvals_vector(argvals: ArrayLike) -> np.ndarray:
    t = np.asarray(argvals, dtype=float)
    if t.ndim == 2 and 1 in t.shape:
        t = t.ravel()
    return t


@r_names
def smooth_basis_par(
    argvals: ArrayLike,
    y: ArrayLike,
    fdobj: Basis | FDataBasis | FdPar | int | None = None,
    lfd: int | LinearDifferentialOperator | None = None,
    lambda_: float = 0.0,
    wtvec: ArrayLike | None = None,
    inprod: str = "exact",
    fdnames: Sequence[Any] | Mapping[str, Any] | None = None,
) -> SmoothBasisResult:
    """R's ``smooth.basisPar``: :func:`smooth_basis` with the ``fdPar`` built from its parts.

    Parameters
    ----------
    argvals : array_like, shape (n_points,)
        Sampling points.
    y : array_like
        (n_points,), (n_points, n_curves) or (n_points, n_curves, n_vars), R's layout.
    fdobj : Basis, FDataBasis, FdPar, int or None
        The basis. R's defaults: ``None`` is a cubic B-spline basis with a
        break at every argval; an int ``k`` is that basis of order ``k``. (A
        repeated argval gives one break here; R would repeat the break and
        lower the continuity there.) Only the basis of an FDataBasis or FdPar is used.
    lfd : int or LinearDifferentialOperator, optional
        Roughness operator (R's ``Lfdobj``); ``None`` is :func:`fdpar`'s
        default (``D^(norder-2)`` for B-splines, harmonic acceleration for Fourier).
    lambda_ : float
        Smoothing parameter (R's ``lambda``).
    wtvec : array_like, optional
        Weights of the points.
    inprod : {"exact", "r"}
        Integration of the penalty, as in :func:`smooth_basis`.
    fdnames : list of three, optional
        R's names of the argument, the curves and the variables, given to the
        result's fd (see :func:`fd` and :func:`with_fdnames`).

    R's ``estimate``, ``penmat``, ``covariates``, ``method`` and
    ``dfscale`` are not taken (``method`` and matrix ``argvals``/``wtvec`` are
    :func:`smooth_basis`'s).

    Returns
    -------
    SmoothBasisResult

    Examples
    --------
    >>> t = np.linspace(0, 1, 11)
    >>> fit = smooth_basis_par(t, np.sin(2 * np.pi * t), lambda_=1e-6)
    >>> fit.fd.basis.n_basis  # a break at each of the 11 points, cubic: 11 + 2
    13
    >>> bool(fit.df < 11)
    True
    """
    t = _argvals_vector(argvals)
    basis = _basis_from(fdobj, t, "fdobj")
    par = fdpar(basis, lfd, lambda_)
    result = smooth_basis(t, y, par, wtvec=wtvec, inprod=inprod)
    if fdnames is None:
        return result
    return dataclasses.replace(result, fd=with_fdnames(result.fd, fdnames))  # R's fdnames= (see fd())


@r_names
def data2fd(
    argvals: ArrayLike | None,
    y: ArrayLike,
    basisobj: Basis | FDataBasis | FdPar | int | None = None,
    nderiv: int | LinearDifferentialOperator | None = None,
    lambda_: float | None = None,
    inprod: str = "exact",
    fdnames: Sequence[Any] | Mapping[str, Any] | None = None,
) -> FDataBasis:
    """R's ``Data2fd``: discrete values to an fd object with a light roughness penalty.

    ``Data2fd(argvals, y, basisobj, nderiv, lambda)`` is
    ``smooth.basisPar(argvals, y, basisobj, Lfdobj = nderiv, lambda)$fd`` with
    R's default ``lambda = 3e-8 / diff(range(argvals))``: just enough penalty
    to make the fit well defined when there are more basis functions than
    points, small enough to leave well-determined fits practically unchanged.

    Parameters
    ----------
    argvals : array_like or None
        Sampling points, shape (n_points,). ``None``: equally spaced over the
        basis interval, one per row of ``y`` (R's behaviour for a missing
        ``argvals``; needs ``basisobj``).
    y : array_like
        (n_points,), (n_points, n_curves) or (n_points, n_curves, n_vars).
    basisobj : Basis, FDataBasis, FdPar, int or None
        As ``fdobj`` of :func:`smooth_basis_par` (``None``: cubic B-splines
        with a break at every argval).
    nderiv : int or LinearDifferentialOperator, optional
        Penalised operator; ``None`` is :func:`fdpar`'s default.
    lambda_ : float, optional
        Default ``3e-8 / (max(argvals) - min(argvals))``, as R.
    inprod : {"exact", "r"}
    fdnames : list of three, optional
        R's names of the argument, the curves and the variables (see :func:`fd`).

    R's guesses for swapped ``argvals`` and ``y`` (it prints a message and
    swaps them when the shapes suggest so) are **not** reproduced: ``y``'s
    first dimension must match ``argvals``, else a ValueError says so.

    Returns
    -------
    FDataBasis

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, eval_fd
    >>> t = np.linspace(0, 1, 21)[:-1]
    >>> fd = data2fd(t, np.cos(2 * np.pi * t), create_fourier_basis((0, 1), 5))
    >>> float(np.round(eval_fd([0.0], fd)[0, 0], 6))
    1.0
    """
    if argvals is None:
        if basisobj is None or isinstance(basisobj, (int, np.integer)):
            raise ValueError("argvals=None needs a basis (basisobj) to spread the points over its interval")
        basis = _basis_from(basisobj, np.zeros(0), "basisobj")
        n = np.asarray(y).shape[0]
        lo, hi = domain_of(basis)
        t = np.linspace(lo, hi, n)
    else:
        t = _argvals_vector(argvals)
    if t.size == 0 or not np.all(np.isfinite(t)):
        raise ValueError("argvals must be finite numbers")
    if lambda_ is None:
        width = float(t.max() - t.min())
        if width <= 0:
            raise ValueError("argvals span no interval (all equal); R's default lambda divides by their range")
        lambda_ = 3e-8 / width
    return smooth_basis_par(t, y, basisobj, nderiv, lambda_, inprod=inprod, fdnames=fdnames).fd
