"""R's ``smooth.basis``: (penalised) least-squares basis fits, paper eqs. (7) and (10)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, FDataBasis

from .._parallel import blas_single_threaded, for_each_block, threaded
from ._aliases import r_names
from ._bases import basis_matrix, domain_of
from ._fdpar import FdPar, as_fdpar
from ._integrals import check_mode, penalty
from ._layout import fd_from_r

__all__ = ["SmoothBasisResult", "smooth_basis"]

# Columns of y fitted per block: big enough for BLAS efficiency, small enough
# that a block of 101-point curves (1.6 MB) stays in cache for the products
# taken from it, and the n x ncurves fitted-value matrix is never held in memory.
_BLOCK = 2048

# Expanded-square SSE is trusted only while SSE >= _CANCEL * ||y||^2 (see _sse).
_CANCEL = 1e-5

# R caps lambda * ||penalty|| / ||Phi'W Phi|| at this value (smooth.basis1).
_R_COND_CAP = 1e12


@dataclass(frozen=True)
class SmoothBasisResult:
    """What R's ``smooth.basis`` returns.

    Attributes
    ----------
    fd : FDataBasis
        The fitted curves (over a ``VectorValuedBasis`` for several variables).
    df : float
        Degrees of freedom ``trace(y2cmap @ Phi)``.
    gcv : ndarray or None
        R's per-curve GCV ``(SSE_i / n) / ((n - df) / n)^2``, shape (ncurves,)
        or (ncurves, nvar); ``None`` when ``df >= n`` (R returns NULL). In the
        interpolating case ``n = nbasis`` (lambda = 0) mocapfda sets
        ``df = n`` exactly; R takes ``df = trace(y2cMap Phi)`` in floating point,
        which can land a rounding error below ``n``, and then reports GCV
        values that are rounding noise (e.g. 8.5e-09) instead of NULL.
    sse : float
        Total unweighted residual sum of squares over all curves (R's ``SSE``).
    y2cmap : ndarray, shape (nbasis, n)
        Linear map from data values to coefficients.
    penmat : ndarray or None
        The penalty matrix used (``None`` without penalty).
    lambda_ : float
        The smoothing parameter used (R lowers a huge one, with a warning).
    """

    fd: FDataBasis
    df: float
    gcv: NDArray[np.float64] | None
    sse: float
    y2cmap: NDArray[np.float64]
    penmat: NDArray[np.float64] | None
    lambda_: float


def _check_argvals(argvals: ArrayLike, basis: Basis) -> NDArray[np.float64]:
    t = np.asarray(argvals, dtype=float)
    if t.ndim == 2 and 1 in t.shape:
        t = t.ravel()
    if t.ndim != 1:
        raise ValueError(
            "argvals must be one vector of points shared by all curves, shape (n_points,); "
            f"got shape {t.shape}. Resample curves with their own grids first"
        )
    if not np.all(np.isfinite(t)):
        raise ValueError("argvals contains NaN or infinite values")
    lo, hi = domain_of(basis)
    if t.size and (t.min() < lo or t.max() > hi):
        raise ValueError(
            f"argvals span [{t.min()}, {t.max()}] but the basis is defined on [{lo}, {hi}]; "
            "use a basis whose interval covers the points"
        )
    return t


def _check_y(y: ArrayLike, n: int) -> tuple[NDArray[np.float64], tuple[int, ...], str]:
    """y as a 2-D (n, ncols) view (no copy for float64 C- or F-contiguous input)."""
    arr = np.asarray(y)
    if not np.issubdtype(arr.dtype, np.number) or np.iscomplexobj(arr):
        raise TypeError(f"y must be a real numeric array; got dtype {arr.dtype}")
    arr = np.asarray(arr, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim not in (2, 3):
        raise ValueError(
            "y must be (n_points,), (n_points, n_curves) or (n_points, n_curves, n_vars) "
            f"in R's layout; got shape {arr.shape}"
        )
    if arr.shape[0] != n:
        raise ValueError(
            f"y has {arr.shape[0]} points in its first dimension but argvals has {n}; "
            "y is laid out points x curves as in R (transpose a curves x points array)"
        )
    order = "F" if (arr.flags.f_contiguous and not arr.flags.c_contiguous) else "C"
    # Finiteness is checked on Phi'W y later (NaN and inf propagate into it),
    # which saves a pass over the data.
    return arr.reshape(n, -1, order=order), arr.shape, order


def _check_weights(wtvec: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    if wtvec is None:
        return None
    w = np.asarray(wtvec, dtype=float)
    if w.ndim == 2 and 1 in w.shape:
        w = w.ravel()
    if w.shape != (n,):
        raise ValueError(f"wtvec must be a vector of {n} weights (one per point); got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ValueError("wtvec must contain finite positive weights")
    return None if np.all(w == 1.0) else w


class _SmoothSystem:
    """Everything about a fit that does not depend on y: one basis evaluation and one factorisation."""

    def __init__(self, argvals: NDArray[np.float64], par: FdPar, wtvec: NDArray[np.float64] | None, mode: str):
        self.par = par
        self.mode = mode
        self.argvals = argvals
        self.phi = basis_matrix(par.basis, argvals)
        self.w = wtvec
        self.phiw = self.phi if wtvec is None else self.phi * wtvec[:, None]
        self.phiw_t = np.ascontiguousarray(self.phiw.T)  # BLAS-friendly left factor
        self.b0 = self.phiw.T @ self.phi
        self._penmat: NDArray[np.float64] | None = None

    @property
    def n(self) -> int:
        return self.phi.shape[0]

    @property
    def nbasis(self) -> int:
        return self.phi.shape[1]

    def penmat(self) -> NDArray[np.float64]:
        if self._penmat is None:
            # smooth.basis takes its penalty from eval.penalty
            self._penmat = penalty(self.par.basis, self.par.lfd, self.mode)
        return self._penmat

    def solve(self, lam: float) -> tuple[NDArray[np.float64], NDArray[np.float64], float, float, NDArray[np.float64] | None]:
        """(inverse of the normal matrix, y2cmap, df, lambda used, penalty or None)."""
        n, k = self.n, self.nbasis
        pen = None
        if lam > 0:
            pen = self.penmat()
            condno = np.linalg.norm(pen) / np.linalg.norm(self.b0)
            if lam * condno > _R_COND_CAP:
                lam = _R_COND_CAP / condno
                warnings.warn(f"lambda reduced to {lam} to prevent overflow (as R's smooth.basis)", stacklevel=3)
            bmat = self.b0 + lam * pen
        elif n > k:
            bmat = self.b0
        elif n == k:
            # interpolation, as R's solve(basismat, y)
            try:
                y2cmap = np.linalg.solve(self.phi, np.eye(n))
            except np.linalg.LinAlgError:
                raise ValueError(
                    "the basis matrix at argvals is singular: the points cannot identify the "
                    "basis. Use fewer basis functions or add a penalty (lambda_ > 0)"
                ) from None
            return y2cmap @ np.linalg.inv(self.phiw.T), y2cmap, float(k), 0.0, None
        else:
            raise ValueError(
                f"The number of basis functions = {k} exceeds {n} = the number of points to be "
                "smoothed. Use at most as many basis functions as points, or add a roughness "
                "penalty (lambda_ > 0 in fdpar)"
            )
        bmat = (bmat + bmat.T) / 2.0
        try:
            factor = scipy.linalg.cho_factor(bmat, lower=False, check_finite=False)
        except np.linalg.LinAlgError:
            raise ValueError(
                "the (penalised) cross-product matrix Phi'W Phi + lambda R is not positive "
                "definite: the basis cannot be identified from these points. "
                f"{self._coverage_hint()}Use fewer basis functions, spread the points, or increase lambda_"
            ) from None
        binv = scipy.linalg.cho_solve(factor, np.eye(k), check_finite=False)
        y2cmap = binv @ self.phiw.T
        df = float(np.einsum("ij,ji->", y2cmap, self.phi))
        return binv, y2cmap, df, float(lam), pen

    def _coverage_hint(self) -> str:
        """Why a basis may have no data: the points cover only part of its interval."""
        lo, hi = domain_of(self.par.basis)
        a, b = float(self.argvals.min()), float(self.argvals.max())
        width = hi - lo
        if a - lo > 1e-9 * width or hi - b > 1e-9 * width:
            return (
                f"The points cover only [{a:g}, {b:g}] of the basis interval [{lo:g}, {hi:g}], so basis "
                "functions outside them are not determined by the data: use a basis on the data's range. "
            )
        return ""

    def fit(self, y2d: NDArray[np.float64], lam: float) -> tuple[NDArray[np.float64], NDArray[np.float64], float, float, NDArray[np.float64], NDArray[np.float64] | None]:
        """(coefs (ncols, K), per-column unweighted SSE, df, lambda used, y2cmap, penalty)."""
        binv, y2cmap, df, lam_used, pen = self.solve(lam)
        n_cols = y2d.shape[1]
        coefs_t = np.empty((n_cols, self.nbasis))  # curves x K: the layout FDataBasis stores
        sse = np.empty(n_cols)
        phiphi = self.phi.T @ self.phi

        # One pass over y, a block of columns at a time: while a block is in
        # cache, its Phi'W y (the only n_points-long product), ||y||^2 and any
        # explicit residuals are all taken from it, so y crosses memory once
        # and no temporary grows with the number of curves. Blocks run on the
        # shared thread pool (the sums of squares are numpy loops, single-
        # threaded on their own), with BLAS kept to one thread meanwhile.
        def work(lo: int, hi: int) -> None:
            block = y2d[:, lo:hi]
            dmat = self.phiw_t @ block  # R's Dmat = Phi'W y, (K, b)
            if not np.isfinite(dmat).all():
                raise ValueError("y contains NaN or infinite values; remove or interpolate them first")
            coefs = binv @ dmat  # R's coef = Bmat^{-1} Dmat
            d_unw = dmat if self.w is None else self.phi.T @ block
            sse[lo:hi] = _sse(block, self.phi, coefs, d_unw, phiphi)
            coefs_t[lo:hi] = coefs.T

        with blas_single_threaded(threaded(n_cols, _BLOCK)):
            for_each_block(n_cols, work, _BLOCK)
        return coefs_t, sse, df, lam_used, y2cmap, pen


def _sse(
    y: NDArray[np.float64],
    phi: NDArray[np.float64],
    coefs: NDArray[np.float64],
    phity: NDArray[np.float64],
    phiphi: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Per-column ``||y - Phi c||^2`` of one block, without forming the fitted values.

    ``y`` is (n_points, b); ``coefs`` and ``phity = Phi'y`` are (K, b).
    Expanding the square, ``||y||^2 - 2 c'Phi'y + c'Phi'Phi c``, loses about
    ``eps * ||y||^2 / SSE`` in relative precision. Columns where that could
    exceed ~1e-11 (SSE below ``_CANCEL * ||y||^2``) are recomputed from
    explicit residuals (cheap: the block is still in cache).
    """
    yy = np.einsum("ij,ij->j", y, y)
    sse = yy - np.einsum("ij,ij->j", coefs, 2.0 * phity - phiphi @ coefs)
    bad = np.flatnonzero(sse < _CANCEL * yy)
    if bad.size:
        resid = y[:, bad] - phi @ coefs[:, bad]
        sse[bad] = np.einsum("ij,ij->j", resid, resid)
    return sse


def _gcv(
    sse_cols: NDArray[np.float64],
    df: float,
    n: int,
    shape: tuple[int, ...],
    order: str,
    undefined: float | None = None,
) -> NDArray[np.float64] | None:
    """R's per-curve GCV ``(SSE_i / n) / ((n - df) / n)^2`` in the shape of ``smooth.basis(...)$gcv``.

    When ``df >= n`` it is undefined: ``None`` (R's NULL), or every entry set
    to ``undefined`` when given.
    """
    if df >= n:
        if undefined is None:
            return None
        gcv = np.full(sse_cols.shape, float(undefined))
    else:
        gcv = (sse_cols / n) / ((n - df) / n) ** 2
    return gcv.reshape(shape[1:], order=order) if len(shape) == 3 else gcv


def _assemble(basis: Basis, coefs_t: NDArray[np.float64], shape: tuple[int, ...], order: str) -> FDataBasis:
    if len(shape) <= 2:
        return FDataBasis(basis, coefs_t)
    k = coefs_t.shape[1]
    return fd_from_r(basis, coefs_t.T.reshape((k,) + shape[1:], order=order))


@r_names  # R's spellings (fdParobj=) by keyword
def smooth_basis(
    argvals: ArrayLike,
    y: ArrayLike,
    fdpar: FdPar | Basis | FDataBasis,
    wtvec: ArrayLike | None = None,
    inprod: str = "exact",
) -> SmoothBasisResult:
    """R's ``smooth.basis``: fit basis expansions to discrete curves.

    Computes ``c = (Phi' W Phi + lambda R)^{-1} Phi' W y`` (paper eq. (10);
    eq. (7) for ``lambda = 0``) for every curve at once, where ``Phi`` holds the
    basis values at ``argvals`` and ``R`` is the penalty of ``fdpar.lfd``.
    Arrays keep R's layout: **points first**, then curves, then variables.

    Parameters
    ----------
    argvals : array_like, shape (n_points,)
        Common sampling points of all curves.
    y : array_like
        (n_points,), (n_points, n_curves) or (n_points, n_curves, n_vars).
        float64 C- or Fortran-contiguous input is used without a copy.
    fdpar : FdPar, Basis or FDataBasis
        Basis, roughness operator and lambda (a basis means lambda = 0).
    wtvec : array_like, shape (n_points,), optional
        Positive weights of the points.
    inprod : {"exact", "r"}
        How the penalty matrix is integrated: exactly, or with R fda 6.3.0's
        numerical scheme (to reproduce R to rounding).

    Returns
    -------
    SmoothBasisResult
        ``fd``, ``df``, ``gcv``, ``sse``, ``y2cmap``, ``penmat``, ``lambda_``.

    Raises
    ------
    ValueError
        More basis functions than points without a penalty (R's error), bad
        shapes, non-finite values, a negative or non-positive weight.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> t = np.linspace(0, 1, 21)
    >>> y = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)])
    >>> fit = smooth_basis(t, y, FourierBasis((0, 1), 5))
    >>> np.round(fit.fd.coefficients[0], 3) + 0.0  # + 0.0 turns -0.0 into 0.0
    array([0.   , 0.707, 0.   , 0.   , 0.   ])
    >>> fit.gcv.shape, round(fit.df, 6)
    ((2,), 5.0)
    """
    mode = check_mode(inprod)
    par = as_fdpar(fdpar)
    t = _check_argvals(argvals, par.basis)
    y2d, shape, order = _check_y(y, t.size)
    system = _SmoothSystem(t, par, _check_weights(wtvec, t.size), mode)
    coefs_t, sse_cols, df, lam_used, y2cmap, pen = system.fit(y2d, par.lambda_)
    return SmoothBasisResult(
        fd=_assemble(par.basis, coefs_t, shape, order),
        df=df,
        gcv=_gcv(sse_cols, df, t.size, shape, order),
        sse=float(sse_cols.sum()),
        y2cmap=y2cmap,
        penmat=pen,
        lambda_=lam_used,
    )
