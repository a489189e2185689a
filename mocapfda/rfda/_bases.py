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

The helpers below only spell R's argument names on top of scikit-fda.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import BSpline
from skfda.representation.basis import Basis, BSplineBasis, FourierBasis

__all__ = [
    "basis_matrix",
    "create_bspline_basis",
    "create_fourier_basis",
    "domain_of",
]


def _check_range(rangeval: ArrayLike) -> tuple[float, float]:
    rng = np.asarray(rangeval, dtype=float).ravel()
    if rng.shape != (2,) or not np.all(np.isfinite(rng)) or rng[0] >= rng[1]:
        raise ValueError(
            f"rangeval must be two finite increasing numbers (lower, upper); got {rangeval!r}"
        )
    return float(rng[0]), float(rng[1])


def create_fourier_basis(
    rangeval: ArrayLike = (0.0, 1.0), nbasis: int = 3, period: float | None = None
) -> FourierBasis:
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

    Returns
    -------
    FourierBasis

    Examples
    --------
    >>> b = create_fourier_basis((0, 1), 4)
    >>> b.n_basis
    5
    >>> round(float(basis_matrix(b, [0.0])[0, 0]), 6)  # constant 1/sqrt(period)
    1.0
    """
    lo, hi = _check_range(rangeval)
    if isinstance(nbasis, bool) or not isinstance(nbasis, (int, np.integer)) or nbasis < 1:
        raise ValueError(f"nbasis must be a positive integer; got {nbasis!r}")
    if period is None:
        period = hi - lo
    if not np.isfinite(period) or period <= 0:
        raise ValueError(f"period must be a positive number; got {period!r}")
    return FourierBasis(domain_range=(lo, hi), n_basis=int(nbasis), period=float(period))


def create_bspline_basis(
    rangeval: ArrayLike = (0.0, 1.0),
    nbasis: int | None = None,
    norder: int = 4,
    breaks: ArrayLike | None = None,
) -> BSplineBasis:
    """R's ``create.bspline.basis`` as a scikit-fda ``BSplineBasis``.

    Parameters
    ----------
    rangeval : (float, float)
        Interval of the functions.
    nbasis : int, optional
        Number of basis functions; with ``breaks`` given it must equal
        ``len(breaks) + norder - 2`` (R's rule), otherwise equally spaced
        breaks are used.
    norder : int
        Order (degree + 1); 4 gives cubic splines.
    breaks : array_like, optional
        Break points including both ends of ``rangeval``.

    Returns
    -------
    BSplineBasis

    Examples
    --------
    >>> b = create_bspline_basis((0, 1), nbasis=7, norder=4)
    >>> [float(k) for k in b.knots]
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    lo, hi = _check_range(rangeval)
    if isinstance(norder, bool) or not isinstance(norder, (int, np.integer)) or norder < 1:
        raise ValueError(f"norder must be a positive integer; got {norder!r}")
    if breaks is not None:
        brk = np.asarray(breaks, dtype=float).ravel()
        if brk.size < 2 or np.any(np.diff(brk) < 0) or brk[0] != lo or brk[-1] != hi:
            raise ValueError(
                "breaks must be non-decreasing and start and end at rangeval; "
                f"got {breaks!r} for rangeval ({lo}, {hi})"
            )
        expected = brk.size + norder - 2
        if nbasis is not None and nbasis != expected:
            raise ValueError(
                f"nbasis = {nbasis} does not match len(breaks) + norder - 2 = {expected}; "
                "drop nbasis or change breaks"
            )
        return BSplineBasis(domain_range=(lo, hi), n_basis=expected, order=int(norder), knots=brk)
    if nbasis is None:
        raise ValueError("give nbasis or breaks")
    if isinstance(nbasis, bool) or not isinstance(nbasis, (int, np.integer)) or nbasis < norder:
        raise ValueError(f"nbasis must be an integer >= norder = {norder}; got {nbasis!r}")
    return BSplineBasis(domain_range=(lo, hi), n_basis=int(nbasis), order=int(norder))


def domain_of(basis: Basis) -> tuple[float, float]:
    """The (lower, upper) interval of a one-dimensional basis."""
    (lo, hi), = basis.domain_range
    return float(lo), float(hi)


def _fourier_matrix(basis: FourierBasis, x: NDArray[np.float64], deriv: int) -> NDArray[np.float64]:
    period = float(basis.period)
    omega = 2.0 * np.pi / period
    nbasis = basis.n_basis
    out = np.empty((x.size, nbasis))
    out[:, 0] = 0.0 if deriv else 1.0 / np.sqrt(period)
    k = np.arange(1, (nbasis - 1) // 2 + 1)
    if k.size:
        freq = k * omega
        # d-th derivative of sin(a x) is a^d sin(a x + d pi / 2); same shift for cos.
        arg = np.multiply.outer(x, freq) + deriv * np.pi / 2.0
        scale = np.sqrt(2.0 / period) * freq**deriv
        out[:, 1::2] = np.sin(arg) * scale
        out[:, 2::2] = np.cos(arg) * scale
    return out


def _bspline_full_knots(basis: BSplineBasis) -> NDArray[np.float64]:
    brk = np.asarray(basis.knots, dtype=float)
    m = basis.order - 1
    return np.concatenate([np.repeat(brk[0], m), brk, np.repeat(brk[-1], m)])


def _bspline_matrix(basis: BSplineBasis, x: NDArray[np.float64], deriv: int) -> NDArray[np.float64]:
    order = basis.order
    nbasis = basis.n_basis
    if deriv >= order:
        return np.zeros((x.size, nbasis))
    spline = BSpline(_bspline_full_knots(basis), np.eye(nbasis), order - 1, extrapolate=True)
    return np.asarray(spline(x, nu=deriv))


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
    xs = np.asarray(x, dtype=float).ravel()
    if isinstance(basis, FourierBasis):
        return _fourier_matrix(basis, xs, int(deriv))
    if isinstance(basis, BSplineBasis):
        return _bspline_matrix(basis, xs, int(deriv))
    # other bases: scikit-fda's own derivative of the identity-coefficient fd
    from skfda.representation.basis import FDataBasis

    funcs = FDataBasis(basis, np.eye(basis.n_basis))
    if deriv:
        funcs = funcs.derivative(order=int(deriv))
    return np.asarray(funcs(xs))[:, :, 0].T


def _same_basis(a: Basis, b: Basis) -> bool:
    """True if two bases mean the same functions (scikit-fda's equality)."""
    return a is b or a == b


def breakpoints(basis: Basis) -> NDArray[np.float64]:
    """Points where the basis functions lose smoothness (B-spline breaks), with the ends."""
    lo, hi = domain_of(basis)
    if isinstance(basis, BSplineBasis):
        return np.unique(np.asarray(basis.knots, dtype=float))
    return np.array([lo, hi])


def polynomial_degree(basis: Basis) -> int | None:
    """Degree of the polynomial pieces, or None if the basis is not piecewise polynomial."""
    if isinstance(basis, BSplineBasis):
        return basis.order - 1
    from skfda.representation.basis import ConstantBasis, MonomialBasis

    if isinstance(basis, ConstantBasis):
        return 0
    if isinstance(basis, MonomialBasis):
        return basis.n_basis - 1
    return None


def max_frequency(basis: Basis) -> float:
    """Largest angular frequency of a Fourier basis (0 for others)."""
    if isinstance(basis, FourierBasis):
        return 2.0 * np.pi / float(basis.period) * ((basis.n_basis - 1) // 2)
    return 0.0


