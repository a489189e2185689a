"""Basis construction with R's meaning, and fast evaluation of basis matrices.

scikit-fda and R fda mean the same functions for the two bases the package
uses (checked against R fda 6.3.0):

* Fourier: both order the functions ``const, sin1, cos1, sin2, cos2, ...``,
  the constant is ``1/sqrt(period)`` and the sines and cosines are scaled by
  ``sqrt(2/period)``; both raise an even ``nbasis`` to the next odd number.
* B-spline: R's ``create.bspline.basis(rangeval, nbasis, norder, breaks)``
  has the same knot convention as scikit-fda's
  ``BSplineBasis(domain_range, n_basis, order, knots=breaks)``: the breaks
  include both ends and the end knots are repeated ``norder`` times.

The helpers below only spell R's argument names on top of scikit-fda; each
kind's maths (evaluation, Gram and penalty matrices) lives in its adapter in
:mod:`._kinds`.
"""

from __future__ import annotations

from typing import overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, BSplineBasis, FourierBasis

from .._validate import real_array
from ._kinds import DropIndBasis, kind_of

__all__ = [
    "DropIndBasis",
    "basis_matrix",
    "create_bspline_basis",
    "create_constant_basis",
    "create_fourier_basis",
    "create_monomial_basis",
    "domain_of",
    "drop_basis",
]


def _check_range(rangeval: ArrayLike) -> tuple[float, float]:
    rng = real_array(rangeval, "rangeval", what="two numbers (lower, upper)").ravel()
    if rng.shape != (2,) or not np.all(np.isfinite(rng)) or rng[0] >= rng[1]:
        raise ValueError(f"rangeval must be two finite increasing numbers (lower, upper); got {rangeval!r}")
    return float(rng[0]), float(rng[1])


@overload
def create_fourier_basis(
    rangeval: ArrayLike = ..., nbasis: int = ..., period: float | None = ..., dropind: None = ...
) -> FourierBasis: ...
@overload
def create_fourier_basis(
    rangeval: ArrayLike = ..., nbasis: int = ..., period: float | None = ..., *, dropind: ArrayLike
) -> DropIndBasis: ...
def create_fourier_basis(
    rangeval: ArrayLike = (0.0, 1.0),
    nbasis: int = 3,
    period: float | None = None,
    dropind: ArrayLike | None = None,
) -> Basis:
    """R's ``create.fourier.basis`` as a scikit-fda ``FourierBasis``.

    Parameters
    ----------
    rangeval : (float, float)
        Interval of the functions.
    nbasis : int
        Number of basis functions; an even number is raised by one, as R and
        scikit-fda both do.
    period : float, optional
        Period; R's default is the width of ``rangeval``.
    dropind : sequence of int, optional
        1-based indices (R's convention) of functions to leave out; the result
        is then a :class:`DropIndBasis`.

    Returns
    -------
    FourierBasis or DropIndBasis

    Examples
    --------
    >>> b = create_fourier_basis((0, 1), 4)
    >>> b.n_basis
    5
    >>> round(float(basis_matrix(b, [0.0])[0, 0]), 6)  # constant 1/sqrt(period)
    1.0
    """
    lo, hi = _as_rangeval(rangeval)
    if isinstance(nbasis, bool) or not isinstance(nbasis, (int, np.integer)) or nbasis < 1:
        raise ValueError(f"nbasis must be a positive integer; got {nbasis!r}")
    if period is None:
        period = hi - lo
    if not np.isfinite(period) or period <= 0:
        raise ValueError(f"period must be a positive number; got {period!r}")
    full = FourierBasis(domain_range=(lo, hi), n_basis=int(nbasis), period=float(period))
    return full if dropind is None else drop_basis(full, dropind)


def _as_rangeval(rangeval: ArrayLike) -> tuple[float, float]:
    """R's rangeval: a single positive number ``r`` means ``(0, r)``."""
    rng = real_array(rangeval, "rangeval", what="two numbers (lower, upper) or one (upper)").ravel()
    if rng.size == 1:
        if not (np.isfinite(rng[0]) and rng[0] > 0):
            raise ValueError(f"a single rangeval must be a positive number (meaning (0, r)); got {rangeval!r}")
        return 0.0, float(rng[0])
    return _check_range(rng)


@overload
def create_bspline_basis(
    rangeval: ArrayLike | None = ...,
    nbasis: int | None = ...,
    norder: int = ...,
    breaks: ArrayLike | None = ...,
    dropind: None = ...,
) -> BSplineBasis: ...
@overload
def create_bspline_basis(
    rangeval: ArrayLike | None = ...,
    nbasis: int | None = ...,
    norder: int = ...,
    breaks: ArrayLike | None = ...,
    *,
    dropind: ArrayLike,
) -> DropIndBasis: ...
def create_bspline_basis(
    rangeval: ArrayLike | None = None,
    nbasis: int | None = None,
    norder: int = 4,
    breaks: ArrayLike | None = None,
    dropind: ArrayLike | None = None,
) -> Basis:
    """R's ``create.bspline.basis`` as a scikit-fda ``BSplineBasis``, with R's defaults.

    Parameters
    ----------
    rangeval : array_like, optional
        Interval ``(lower, upper)``. As in R: ``None`` means the range of
        ``breaks``, or ``(0, 1)``; one positive number ``r`` means ``(0, r)``;
        more than two numbers are the **breaks** (non-decreasing), and the
        interval is their range.
    nbasis : int, optional
        Number of basis functions. Default (R's): ``len(breaks) + norder - 2``,
        or ``norder`` (no interior knots) when there are no breaks either.
        With ``breaks`` given it must equal ``len(breaks) + norder - 2``;
        without, equally spaced breaks are used.
    norder : int
        Order (degree + 1); 4 gives cubic splines.
    breaks : array_like, optional
        Break points including both ends of ``rangeval``.
    dropind : sequence of int, optional
        1-based indices (R's convention) of basis functions to leave out, e.g.
        ``[1]`` to force curves to 0 at the left end. The result is a
        :class:`DropIndBasis` over the full B-spline basis.

    Returns
    -------
    BSplineBasis or DropIndBasis

    Examples
    --------
    >>> b = create_bspline_basis((0, 1), nbasis=7, norder=4)
    >>> [float(k) for k in b.knots]
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> create_bspline_basis([0, 0.2, 0.5, 1.0], norder=6).n_basis  # rangeval taken as breaks
    8
    >>> create_bspline_basis(norder=3).n_basis  # R's default: nbasis = norder on (0, 1)
    3
    >>> create_bspline_basis((0, 1), 6, dropind=[1, 6]).n_basis
    4
    """
    if isinstance(norder, bool) or not isinstance(norder, (int, np.integer)) or norder < 1:
        raise ValueError(f"norder must be a positive integer; got {norder!r}")
    if rangeval is not None and np.asarray(rangeval).size > 2:
        if breaks is not None:
            raise ValueError(
                "breaks cannot be given together with a rangeval of more than two numbers "
                "(R takes such a rangeval as the breaks); pass one of them"
            )
        breaks = real_array(rangeval, "rangeval", what="numbers (a range or breakpoints)").ravel()
        if np.any(np.diff(breaks) < 0):
            raise ValueError(
                "a rangeval of more than two numbers is taken as breaks and must be non-decreasing; sort it"
            )
        rangeval = (breaks[0], breaks[-1])
    if rangeval is None:
        if breaks is None:
            rangeval = (0.0, 1.0)
        else:
            brk0 = real_array(breaks, "breaks", what="numbers (the breakpoints)").ravel()
            rangeval = (float(brk0.min()), float(brk0.max())) if brk0.size else (0.0, 1.0)
    lo, hi = _as_rangeval(rangeval)
    if breaks is not None:
        brk = real_array(breaks, "breaks", what="numbers (the breakpoints)").ravel()
        if brk.size < 2 or not np.all(np.isfinite(brk)) or np.any(np.diff(brk) < 0) or brk[0] != lo or brk[-1] != hi:
            raise ValueError(
                "breaks must be finite, non-decreasing and start and end at rangeval; "
                f"got {breaks!r} for rangeval ({lo}, {hi})"
            )
        expected = brk.size + norder - 2
        if nbasis is not None and nbasis != expected:
            raise ValueError(
                f"nbasis = {nbasis} does not match len(breaks) + norder - 2 = {expected}; drop nbasis or change breaks"
            )
        full = BSplineBasis(domain_range=(lo, hi), n_basis=expected, order=int(norder), knots=brk)
    else:
        if nbasis is None:
            nbasis = norder  # R's default: no interior knots
        if isinstance(nbasis, bool) or not isinstance(nbasis, (int, np.integer)) or nbasis < norder:
            raise ValueError(f"nbasis must be an integer >= norder = {norder}; got {nbasis!r}")
        full = BSplineBasis(domain_range=(lo, hi), n_basis=int(nbasis), order=int(norder))
    return full if dropind is None else drop_basis(full, dropind)


def create_constant_basis(rangeval: ArrayLike = (0.0, 1.0)) -> Basis:
    """R's ``create.constant.basis``: the one function 1 on ``rangeval``.

    Examples
    --------
    >>> b = create_constant_basis((0, 2))
    >>> b.n_basis, basis_matrix(b, [0.5, 1.5]).ravel().tolist()
    (1, [1.0, 1.0])
    """
    from skfda.representation.basis import ConstantBasis

    return ConstantBasis(domain_range=_as_rangeval(rangeval))


def create_monomial_basis(
    rangeval: ArrayLike = (0.0, 1.0),
    nbasis: int | None = None,
    exponents: ArrayLike | None = None,
    dropind: ArrayLike | None = None,
) -> Basis:
    """R's ``create.monomial.basis``: ``1, t, ..., t^(nbasis-1)`` (not shifted, as R).

    Parameters
    ----------
    rangeval : array_like
        Interval (one positive number ``r`` means ``(0, r)``).
    nbasis : int, optional
        Default 2 (R's), or ``len(exponents)``.
    exponents : sequence of int, optional
        Only ``0, 1, ..., nbasis - 1`` (scikit-fda's ``MonomialBasis``);
        other exponent sets raise a ValueError.
    dropind : sequence of int, optional
        1-based indices of functions to leave out (see :class:`DropIndBasis`).

    Examples
    --------
    >>> b = create_monomial_basis((0, 2), 3)
    >>> basis_matrix(b, [2.0]).tolist()
    [[1.0, 2.0, 4.0]]
    """
    from skfda.representation.basis import MonomialBasis

    rng = _as_rangeval(rangeval)
    if exponents is not None:
        exps = np.asarray(exponents, dtype=float).ravel()
        if nbasis is not None and nbasis != exps.size:
            raise ValueError(f"len(exponents) = {exps.size} must equal nbasis = {nbasis}")
        if not np.array_equal(exps, np.arange(exps.size)):
            raise ValueError(
                f"exponents {exps.tolist()} are not 0, 1, ..., nbasis - 1: scikit-fda's MonomialBasis "
                "(used here) has only those; use nbasis alone, or dropind to leave powers out"
            )
        nbasis = exps.size
    if nbasis is None:
        nbasis = 2
    if isinstance(nbasis, bool) or not isinstance(nbasis, (int, np.integer)) or nbasis < 1:
        raise ValueError(f"nbasis must be a positive integer; got {nbasis!r}")
    full = MonomialBasis(domain_range=rng, n_basis=int(nbasis))
    return full if dropind is None else drop_basis(full, dropind)


def drop_basis(full: Basis, dropind: ArrayLike) -> DropIndBasis:
    """``full`` without the functions at the 1-based indices ``dropind`` (R's convention)."""
    idx = np.asarray(dropind).ravel()
    if idx.size == 0:
        raise ValueError("dropind is empty; pass None to keep every function")
    if not np.issubdtype(idx.dtype, np.number) or np.any(idx % 1 != 0):
        raise ValueError(f"dropind must be integers (1-based, as in R); got {dropind!r}")
    idx = idx.astype(int)
    if np.any(idx < 1) or np.any(idx > full.n_basis):
        raise ValueError(f"dropind must lie in 1..{full.n_basis} (1-based, as in R); got {idx.tolist()}")
    if np.unique(idx).size != idx.size:
        raise ValueError(f"dropind lists a function more than once: {idx.tolist()}")
    if idx.size >= full.n_basis:
        raise ValueError("dropind would remove every basis function")
    keep = np.setdiff1d(np.arange(full.n_basis), idx - 1)
    return DropIndBasis(full, keep)


def undrop(basis: Basis) -> tuple[Basis, NDArray[np.int_] | None]:
    """(full basis, kept 0-based indices or None)."""
    kind = kind_of(basis)
    return kind.full.basis, kind.keep


def domain_of(basis: Basis) -> tuple[float, float]:
    """The (lower, upper) interval of a one-dimensional basis."""
    ((lo, hi),) = basis.domain_range
    return float(lo), float(hi)


def basis_matrix(basis: Basis, x: ArrayLike, deriv: int = 0) -> NDArray[np.float64]:
    """Values of the basis functions (or a derivative) at ``x``, points x functions.

    This is R's ``eval.basis`` layout: one row per point, one column per basis
    function. Fourier and B-spline bases are evaluated in closed form /
    by scipy's B-splines; other scikit-fda bases through scikit-fda.

    Parameters
    ----------
    basis : skfda Basis
        A one-dimensional basis.
    x : array_like
        Points, shape (n,).
    deriv : int
        Derivative order.

    Returns
    -------
    ndarray, shape (n, nbasis)

    Examples
    --------
    >>> b = create_fourier_basis((0, 2 * np.pi), 3)
    >>> np.round(basis_matrix(b, [np.pi / 2], deriv=1), 4)
    array([[ 0.    ,  0.    , -0.5642]])
    """
    if not isinstance(basis, Basis):
        raise TypeError(f"basis must be a scikit-fda Basis; got {type(basis).__name__}")
    if basis.dim_domain != 1 or basis.dim_codomain != 1:
        raise ValueError("only one-dimensional, scalar-valued bases are supported here")
    if isinstance(deriv, bool) or not isinstance(deriv, (int, np.integer)) or deriv < 0:
        raise ValueError(f"deriv must be a non-negative integer; got {deriv!r}")
    xs = real_array(x, "x", what="a numeric array of points").ravel()
    return kind_of(basis).values(xs, int(deriv))
