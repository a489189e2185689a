"""R's ``smooth.basis``: (penalised) least-squares basis fits, paper eqs. (7) and (10)."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, FDataBasis

from .._parallel import blas_single_threaded, for_each_block
from .._validate import real_array
from ._aliases import r_names
from ._bases import basis_matrix, domain_of
from ._exact_products import exact_matmul, product_count, two_prod, two_sum
from ._fdpar import FdPar, as_fdpar
from ._integrals import check_mode
from ._layout import fd_from_r
from ._twofold import twofold_penalty

__all__ = ["SmoothBasisResult", "smooth_basis"]

# Columns of y fitted per block (_block_size): about an eighth of them, at
# least _MIN_BLOCK and at most _BLOCK, so that two threads share eight blocks
# and no n x ncurves temporary is ever held. Long blocks pay because the pass
# is bound by reading y from memory and a block's rows are read as runs of its
# width (the widths measured: crosscheck/README.md, "smooth_basis block width").
_MIN_BLOCK = 2048
_BLOCK = 16384
_BLOCKS_PER_PASS = 8

# Curves with their own sampling points (matrix argvals) fitted per batch:
# their basis matrices (batch x n_points x nbasis) are held at once.
_EACH_BLOCK = 512

# The SSE of a fit, ||y - Phi c||^2, is taken as the expanded square ||y||^2 - c'(2B - G)c (no n x curves
# residual) only where its estimated rounding error is below this fraction of the SSE; elsewhere from explicit
# residuals (see _SSEGuard).
_SSE_RTOL = 1e-10

# Fits with cond(B) above this take their map y2cmap = B^-1 Phi'W refined against B formed in twice the working
# precision (_ExactNormal), and their SSE from explicit residuals: the float map carries an error of about
# eps * cond(B), which reaches df and, when lambda > 0, the SSE at first order. Below it that is under 2e-12.
_REFINE_COND = 1e4

# Where _ExactNormal's products take the exact BLAS splitting (_exact_products, about 15 BLAS products) and
# where the elementwise Dot2 loop over nonzero entries: a cost model with the costs measured here (one
# thread): a Python iteration of the loop ~30 us, an entry of its updates ~25 ns (B's rows) / ~9 ns (the
# refinement's columns), and BLAS taken at 1e10 flop/s, below the 4e10 measured, for slower machines.
# Dense bases take BLAS (365 Fourier functions at 365 points: the product 60 ms against 2.1-2.6 s for the
# loop); handwrit.R's 1406 order-7 B-splines keep the loop (its whole fit 7.2 s CPU, 23 s forced onto BLAS).
_ITERATION_NS = 30e3
_ROW_NS = 25.0
_COLUMN_NS = 9.0
_FLOP_NS = 0.1


def _dense_pays(iterations: int, entries: int, entry_ns: float, m: int, n: int, p: int) -> bool:
    """Whether the exact BLAS product (m x n) @ (n x p) is cheaper than the loop of ``iterations`` over ``entries``."""
    return product_count(n) * 2.0 * m * n * p * _FLOP_NS < iterations * _ITERATION_NS + entries * entry_ns


# R caps lambda * ||penalty|| / ||Phi'W Phi|| at this value (smooth.basis1).
_R_COND_CAP = 1e12

# Banded products: rows (points) per group, and the share of the dense work
# below which the grouped band products replace one dense matmul.
_BAND_ROWS = 8
_BAND_PAYS = 0.5

_METHODS = ("chol", "qr")


def _block_size(n_cols: int) -> int:
    """Columns per block of a pass over ``n_cols`` columns (see ``_BLOCK``)."""
    return min(max(-(-n_cols // _BLOCKS_PER_PASS), _MIN_BLOCK), _BLOCK)


# What a pass runs on each block of columns: work(lo, hi).
_Work = Callable[[int, int], None]


@dataclass(frozen=True)
class SmoothBasisResult:
    """What R's ``smooth.basis`` returns.

    Attributes
    ----------
    fd : FDataBasis
        The fitted curves (over a ``VectorValuedBasis`` for several variables).
    df : float
        Degrees of freedom ``trace(y2cmap @ Phi)``. With matrix ``argvals``
        (each curve its own points) it is the first curve's, as R's.
    gcv : ndarray or None
        R's per-curve GCV ``(SSE_i / n) / ((n - df) / n)^2``, shape (ncurves,)
        or (ncurves, nvar); ``None`` when ``df >= n`` (R returns NULL). In the
        interpolating case ``n = nbasis`` (lambda = 0) mocapfda sets
        ``df = n`` exactly; R takes ``df = trace(y2cMap Phi)`` in floating point,
        which can land a rounding error below ``n``, and then reports GCV
        values that are rounding noise (e.g. 8.5e-09) instead of NULL. With
        matrix ``argvals`` each curve's GCV uses its own df (R reports the
        first curve's only: ``gcv[0]``).
    sse : float
        Total unweighted residual sum of squares over all curves (R's ``SSE``;
        with matrix ``argvals`` R reports the first curve's only).
    y2cmap : ndarray, shape (nbasis, n)
        Linear map from data values to coefficients (the first curve's with
        matrix ``argvals``, as R).
    penmat : ndarray or None
        The penalty matrix used (``None`` without penalty).
    lambda_ : float
        The smoothing parameter used (R lowers a huge one, with a warning).
    beta : ndarray or None
        R's ``beta``: the coefficients of the scalar ``covariates``, shape
        (q, ncurves) or (q, ncurves, nvar) in R's layout ((q,) for one curve
        given as a vector; R drops one covariate's to an (ncurves, 1) column);
        ``None`` without covariates.
    """

    fd: FDataBasis
    df: float
    gcv: NDArray[np.float64] | None
    sse: float
    y2cmap: NDArray[np.float64]
    penmat: NDArray[np.float64] | None
    lambda_: float
    beta: NDArray[np.float64] | None = None


def _check_method(method: object) -> str:
    if method not in _METHODS:
        raise ValueError(
            f"method must be 'chol' (normal equations, R's default) or 'qr' (QR of the "
            f"augmented basis matrix); got {method!r}"
        )
    return str(method)


def _check_argvals(argvals: ArrayLike, basis: Basis) -> NDArray[np.float64]:
    t = np.asarray(argvals, dtype=float)
    if t.ndim == 2 and 1 in t.shape:
        t = t.ravel()
    if t.ndim != 1:
        raise ValueError(
            "argvals must be one vector of points shared by all curves, shape (n_points,); "
            f"got shape {t.shape}. Resample curves with their own grids first"
        )
    return _check_points(t, basis)


def _check_points(t: NDArray[np.float64], basis: Basis) -> NDArray[np.float64]:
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
    # Finiteness is checked on the sums of squares later (NaN and inf
    # propagate into them), which saves a pass over the data.
    return arr.reshape(n, -1, order=order), arr.shape, order


def _check_weights(wtvec: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    """R's ``wtcheck``: None (unit weights), a vector of n weights, or an n x n SPD matrix."""
    if wtvec is None:
        return None
    w = np.asarray(wtvec, dtype=float)
    if w.ndim == 2 and w.shape == (n, n) and n > 1:
        if not np.all(np.isfinite(w)):
            raise ValueError("the weight matrix wtvec contains NaN or infinite values")
        if not np.allclose(w, w.T, rtol=1e-12, atol=1e-14 * np.abs(w).max()):
            raise ValueError("the weight matrix wtvec must be symmetric (R takes it as a covariance-like SPD matrix)")
        if np.linalg.eigvalsh(w).min() <= 0:
            raise ValueError(
                "the weight matrix wtvec is not positive definite (R's 'Weight matrix is not positive definite.')"
            )
        return None if np.array_equal(w, np.eye(n)) else w
    if w.ndim == 2 and 1 in w.shape:
        w = w.ravel()
    if w.ndim == 0 or w.shape == (1,):  # R: a single weight is repeated n times
        w = np.full(n, float(w.ravel()[0]))
    if w.shape != (n,):
        raise ValueError(
            f"wtvec must be a vector of {n} weights (one per point) or an {n} x {n} weight matrix; got shape {w.shape}"
        )
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ValueError("wtvec must contain finite positive weights")
    return None if np.all(w == 1.0) else w


def _weighted(phi: NDArray[np.float64], w: NDArray[np.float64] | None) -> NDArray[np.float64]:
    """``W Phi`` for no weights, a weight vector or a weight matrix (R's ``basisw``)."""
    if w is None:
        return phi
    return w @ phi if w.ndim == 2 else phi * w[:, None]


def _wtfac(w: NDArray[np.float64] | None, n: int) -> NDArray[np.float64] | None:
    """R's weight factor for the QR method: ``chol(W)`` (upper) or ``diag(sqrt(w))`` (as a vector)."""
    if w is None:
        return None
    return scipy.linalg.cholesky(w, lower=False) if w.ndim == 2 else np.sqrt(w)


class _LeftProduct:
    """``mat @ block`` for a fixed (K, n) matrix and many blocks of columns.

    B-spline bases have at most ``norder`` non-zero functions at each point,
    so ``Phi'`` is banded: grouping a few consecutive points, each group
    touches only a narrow range of basis functions, and the product becomes
    a few small matmuls on the rows of the block that are in cache
    (``norder`` / ``nbasis`` of the dense work plus the group overlaps).
    Used only where that is at most ``_BAND_PAYS`` of the dense work; Fourier
    bases (no zeros) keep the one dense BLAS matmul.
    """

    def __init__(self, mat: NDArray[np.float64]):
        self.mat = np.ascontiguousarray(mat)
        self.groups = _band_groups(self.mat)

    @property
    def banded(self) -> bool:
        return self.groups is not None

    def __call__(self, block: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.groups is None:
            return self.mat @ block
        out = np.zeros((self.mat.shape[0], block.shape[1]))
        for r0, r1, c0, c1, sub in self.groups:
            out[c0:c1] += sub @ block[r0:r1]
        return out


def _band_groups(
    mat: NDArray[np.float64],
) -> list[tuple[int, int, int, int, NDArray[np.float64]]] | None:
    """Groups (rows, column span, sub-matrix) of the band of ``mat``, or None when dense pays."""
    k, n = mat.shape
    nz = mat != 0.0
    if n == 0 or not nz.any(axis=0).all():  # a point where every function is zero: keep it simple
        return None
    first = np.argmax(nz, axis=0)
    last = k - np.argmax(nz[::-1], axis=0)  # one past the last non-zero row of each column
    groups = []
    work = 0
    for r0 in range(0, n, _BAND_ROWS):
        r1 = min(r0 + _BAND_ROWS, n)
        c0, c1 = int(first[r0:r1].min()), int(last[r0:r1].max())
        work += (r1 - r0) * (c1 - c0)
        groups.append((c0, c1, r0, r1))
    if work > _BAND_PAYS * k * n:
        return None
    return [(r0, r1, c0, c1, np.ascontiguousarray(mat[c0:c1, r0:r1])) for c0, c1, r0, r1 in groups]


class _SmoothSystem:
    """Everything about a fit that does not depend on y: one basis evaluation and one factorisation."""

    def __init__(
        self,
        argvals: NDArray[np.float64],
        par: FdPar,
        wtvec: NDArray[np.float64] | None,
        mode: str,
        method: str = "chol",
    ):
        self.par = par
        self.mode = mode
        self.method = method
        self.argvals = argvals
        self.phi = basis_matrix(par.basis, argvals)
        self.w = wtvec
        self.phiw = _weighted(self.phi, wtvec)
        self.b0 = self.phiw.T @ self.phi
        self._penmat: NDArray[np.float64] | None = None
        self._left: dict[str, _LeftProduct] = {}
        # set by solve(): B as factorised (symmetrised), its largest eigenvalue and cond(B), and B in twice the
        # precision where cond(B) is above _REFINE_COND
        self.bmat: NDArray[np.float64] | None = None
        self.norm_b = 0.0
        self.cond = 1.0
        self.exact: _ExactNormal | None = None

    @property
    def n(self) -> int:
        return self.phi.shape[0]

    @property
    def nbasis(self) -> int:
        return self.phi.shape[1]

    def left(self, which: str) -> _LeftProduct:
        """The products ``Phi'W y`` ("phiw") and ``Phi'y`` ("phi"), made once."""
        if which not in self._left:
            self._left[which] = _LeftProduct((self.phiw if which == "phiw" else self.phi).T)
        return self._left[which]

    def penmat(self) -> NDArray[np.float64]:
        if self._penmat is None:
            # smooth.basis takes fdPar's penmat, else eval.penalty
            self._penmat = self.par.penalty(self.mode)
        return self._penmat

    def solve(
        self, lam: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float, float, NDArray[np.float64] | None]:
        """(inverse of the normal matrix, y2cmap, df, lambda used, penalty or None).

        In the interpolating case (n = nbasis, lambda = 0) the first entry maps
        ``Phi'W y`` to the coefficients.
        """
        n, k = self.n, self.nbasis
        pen = None
        self.cond, self.exact = 1.0, None
        if lam > 0:
            pen = self.penmat()
            if self.method == "chol":  # R caps lambda in its Cholesky branch only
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
        eig = np.linalg.eigvalsh(bmat)
        self.bmat, self.norm_b = bmat, float(eig[-1])
        self.cond = float(eig[-1] / eig[0]) if eig[0] > 0 else np.inf
        if self.cond > _REFINE_COND:
            # the penalty as the exact integral (hi + lo) where it can be had: the float matrix's own rounding,
            # eps ||R|| in every entry, moves the solution by up to eps cond(B) (_twofold's docstring)
            pair = None if pen is None or self.par.penmat is not None else twofold_penalty(self.par.basis, self.par.lfd)
            self.exact = _ExactNormal(self.phiw, self.phi, float(lam), pen if pair is None else pair, factor)
            binv = self.exact.refine(binv, np.eye(k))
            y2cmap = self.exact.refine(y2cmap, self.phiw.T)
            df = _exact_trace(y2cmap, self.phi)
        else:
            df = float(np.einsum("ij,ji->", y2cmap, self.phi))
        return binv, y2cmap, df, float(lam), pen

    def qr_map(self, lam: float) -> NDArray[np.float64]:
        """R's ``method="qr"`` coefficients as a (K, n) map of y: least squares on the augmented matrix.

        R stacks ``W^(1/2) Phi`` (``chol(W) Phi`` for a weight matrix) over
        ``sqrt(lambda) F'``, with ``F F'`` the penalty's eigen-expansion without
        its ``nderiv`` smallest eigenvalues, and takes ``qr.coef`` of
        ``[W^(1/2) y; 0]``.
        """
        n, k = self.n, self.nbasis
        fac = _wtfac(self.w, n)
        aug = self.phi if fac is None else (fac @ self.phi if fac.ndim == 2 else fac[:, None] * self.phi)
        if lam > 0:
            vals, vecs = np.linalg.eigh(self.penmat())
            vals, vecs = vals[::-1], vecs[:, ::-1]  # R's eigen: decreasing
            neiglow = k - (len(self.par.lfd.weights) - 1)
            if neiglow < 1 or vals[neiglow - 1] <= 0:
                raise ValueError(
                    "Eigenvalue(NBASIS-NDERIV) of penalty matrix is not positive; check penalty matrix "
                    "(R's smooth.basis, method='qr'). Use method='chol' or another operator"
                )
            penfac = vecs[:, :neiglow] * np.sqrt(vals[:neiglow])
            aug = np.vstack([aug, np.sqrt(lam) * penfac.T])
        q, r = np.linalg.qr(aug)  # reduced: q (n + neiglow, K), r (K, K)
        try:
            coef_of_wy = scipy.linalg.solve_triangular(r, q[:n].T, lower=False, check_finite=False)
        except np.linalg.LinAlgError:
            raise ValueError(
                "the augmented basis matrix is rank deficient: the basis cannot be identified from these "
                "points. Use fewer basis functions, spread the points, or increase lambda_"
            ) from None
        if fac is None:
            return coef_of_wy
        return coef_of_wy @ fac if fac.ndim == 2 else coef_of_wy * fac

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

    def fit(
        self, y2d: NDArray[np.float64], lam: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float, float, NDArray[np.float64], NDArray[np.float64] | None]:
        """(coefs (ncols, K), per-column unweighted SSE, df, lambda used, y2cmap, penalty)."""
        # The K x K algebra is tiny: BLAS threads only add start-up and
        # spin-wait costs to it (on a busy machine far more than the work).
        with blas_single_threaded():
            binv, y2cmap, df, lam_used, pen = self.solve(lam)
            interpolating = pen is None and self.n == self.nbasis
            direct = None
            if self.method == "qr" and not interpolating:
                direct = self.qr_map(lam_used)
                if self.exact is not None:  # the same exact solution as the normal equations'
                    direct = self.exact.refine(direct, self.phiw.T)
            elif interpolating or self.exact is not None:
                # ill-conditioned (cond(B) > _REFINE_COND): the refined map and explicit residuals
                direct = y2cmap
            guard = None if direct is not None else _SSEGuard(self, y2cmap)
        n_cols = y2d.shape[1]
        # curves x K as FDataBasis stores it, laid out K x curves (Fortran
        # order): each block's coefficients are written by BLAS in place
        coefs_t = np.empty((self.nbasis, n_cols)).T
        sse = np.empty(n_cols)
        block = _MIN_BLOCK if direct is not None else _block_size(n_cols)
        if direct is not None:
            work = self._direct_work(y2d, direct, coefs_t, sse)
        elif self.w is None:
            assert guard is not None
            work = self._plain_work(y2d, y2cmap, coefs_t, sse, guard)
        else:
            assert guard is not None
            work = self._weighted_work(y2d, binv, coefs_t, sse, guard)
        # One pass over y, a block of columns at a time: from each block its
        # one n_points-long product (y2cmap y with unit weights, Phi'W y
        # otherwise), ||y||^2 and any explicit residuals are taken, and no
        # temporary grows with the number of curves (the block does not stay
        # in L2 through OpenBLAS's packing, so ||y||^2 reads it again from
        # memory: see crosscheck/README.md). Blocks run on the shared thread
        # pool (the sums of squares are numpy loops, single-threaded on their
        # own), with BLAS kept to one thread meanwhile, and with fewer blocks
        # too: BLAS threads' spin-waiting costs more than a product this small.
        # The direct (QR, interpolating) path forms explicit residuals, two n_points x block temporaries
        # per thread: it keeps the narrow blocks, where those stay small.
        with blas_single_threaded():
            for_each_block(n_cols, work, block)
        return coefs_t, sse, df, lam_used, y2cmap, pen

    def _plain_work(
        self,
        y2d: NDArray[np.float64],
        y2cmap: NDArray[np.float64],
        coefs_t: NDArray[np.float64],
        sse: NDArray[np.float64],
        guard: _SSEGuard,
    ) -> _Work:
        """Unit weights, normal equations: the hot path.

        The coefficients are one BLAS product of the block with ``y2cmap =
        B^-1 Phi'`` (K x n, dense for every basis). Measured in the loop over
        100 000 curves on one thread, that product took about what ``Phi'y``
        alone did (14-17 ms), while ``Phi'y`` by band products (13 ms) plus
        ``B^-1 (Phi'y)`` for 30 B-splines (11-14 ms: a (b x 30) x (30 x 30)
        product runs at a third of BLAS's speed) took about twice that. The
        SSE is ``||y||^2 - c'(2B - G)c`` with ``G = Phi'Phi``: the expanded
        square ``||y||^2 - 2c'Phi'y + c'Gc`` with ``Phi'y = Bc``, checked by
        :class:`_SSEGuard`.
        """
        cmap = np.ascontiguousarray(y2cmap)
        mmat = 2.0 * guard.bmat - guard.gram
        mmat = (mmat + mmat.T) / 2.0

        def work(lo: int, hi: int) -> None:
            block = y2d[:, lo:hi]
            coefs = np.matmul(cmap, block, out=coefs_t[lo:hi].T)  # (K, b), R's coef, in place
            yy = _sumsq(block)  # after the product: 7% less CPU time than before it (one thread, in the loop)
            cmc = np.einsum("ij,ij->j", coefs, mmat @ coefs)
            sse[lo:hi] = yy - cmc
            guard.check(block, coefs, yy, cmc, sse[lo:hi], substituted=True)

        return work

    def _weighted_work(
        self,
        y2d: NDArray[np.float64],
        binv: NDArray[np.float64],
        coefs_t: NDArray[np.float64],
        sse: NDArray[np.float64],
        guard: _SSEGuard,
    ) -> _Work:
        """Weights: ``c = B^-1 Phi'W y``; the unweighted SSE as ``||y||^2 - c'(2 Phi'y - G c)``."""
        product, unweighted = self.left("phiw"), self.left("phi")
        gram = guard.gram

        def work(lo: int, hi: int) -> None:
            block = y2d[:, lo:hi]
            yy = _sumsq(block)
            dmat = product(block)
            c = np.matmul(binv, dmat, out=coefs_t[lo:hi].T)  # (K, b), in place
            cmc = np.einsum("ij,ij->j", c, 2.0 * unweighted(block) - gram @ c)
            sse[lo:hi] = yy - cmc
            guard.check(block, c, yy, cmc, sse[lo:hi], substituted=False)

        return work

    def _direct_work(
        self,
        y2d: NDArray[np.float64],
        cmap: NDArray[np.float64],
        coefs_t: NDArray[np.float64],
        sse: NDArray[np.float64],
    ) -> _Work:
        """Coefficients as one map of y (QR method, interpolation); SSE from explicit residuals."""
        product = _LeftProduct(cmap)

        def work(lo: int, hi: int) -> None:
            block = y2d[:, lo:hi]
            _sumsq(block)  # the finiteness check
            coefs = product(block)
            coefs_t[lo:hi].T[...] = coefs
            resid = block - self.phi @ coefs
            sse[lo:hi] = np.einsum("ij,ij->j", resid, resid)

        return work


class _SSEGuard:
    """When the expanded-square SSE of a block's columns can be trusted; explicit residuals where not.

    ``||y||^2 - c'(2B - G)c`` (``Phi'y`` replaced by ``Bc``) saves the
    n x curves residual, but it is exact only where ``c`` solves the normal
    equations exactly. In floating point ``c = fl(y2cmap y)`` misses them,
    which reaches the SSE at first order where the map's residual ``B y2cmap - Phi'`` is not small,
    and the subtraction itself loses ``eps (||y||^2 + |c'Mc|)``.
    With ``Phi'y`` taken directly (the weighted path) only the second term
    remains. A column's expanded square is kept where that error estimate is
    below ``_SSE_RTOL`` of its value; elsewhere the SSE is taken from explicit
    residuals ``||y - Phi c||^2``. (Fits with ``cond(B) > _REFINE_COND`` do not
    come here: they take the refined map and explicit residuals throughout.)
    """

    def __init__(self, system: _SmoothSystem, y2cmap: NDArray[np.float64]):
        assert system.bmat is not None  # solve() ran
        self.system = system
        self.bmat = system.bmat  # what solve() factorised
        self.gram = system.b0 if system.w is None else system.phi.T @ system.phi  # G = Phi'Phi
        self.eps = float(np.finfo(float).eps)
        # c'(Bc - Phi'y) = c'(B y2cmap - Phi')y + c'B (c - y2cmap y): the map's residual, and the rounding of
        # the product that forms c (a backward-stable solve keeps the first near eps ||B|| ||y2cmap|| too)
        resid = self.bmat @ y2cmap - system.phiw.T
        self.map_error = float(np.linalg.norm(resid, 2) + self.eps * system.norm_b * np.linalg.norm(y2cmap, 2))

    def check(
        self,
        block: NDArray[np.float64],
        coefs: NDArray[np.float64],
        yy: NDArray[np.float64],
        cmc: NDArray[np.float64],
        out: NDArray[np.float64],
        substituted: bool,
    ) -> None:
        """Recompute ``out`` from explicit residuals where the expanded square is not trusted (``coefs``: (K, b)).

        The estimate, ``4 eps (||y||^2 + |c'Mc|)`` plus (substituted) ``2 e ||c|| ||y||`` with ``e`` the
        map's error above, measured 10-80x above the actual error on the bench's curves (actual: median
        1.3e-12 / 4e-13 of the SSE, Fourier 21 / B-spline 30), so ``_SSE_RTOL = 1e-10`` keeps it near 1e-11.
        """
        err = (yy + np.abs(cmc)) * (4.0 * self.eps)
        if substituted:
            err += (2.0 * self.map_error) * np.sqrt(np.einsum("ij,ij->j", coefs, coefs) * yy)
        bad = np.flatnonzero(~(err <= _SSE_RTOL * out))
        if bad.size:
            resid = block[:, bad] - self.system.phi @ coefs[:, bad]
            out[bad] = np.einsum("ij,ij->j", resid, resid)


class _Sum2:
    """A sum of products carried in twice the working precision (Ogita, Rump and Oishi's Dot2, vectorised)."""

    def __init__(self, start: NDArray[np.float64]):
        self.s = np.array(start, dtype=float)
        self.c = np.zeros_like(self.s)

    def add(self, x: NDArray[np.float64]) -> None:
        self.s, err = two_sum(self.s, x)
        self.c += err

    def add_product(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> None:
        p, e = two_prod(a, b)
        self.add(p)
        self.c += e

    def add_product_at(self, where: Any, a: NDArray[np.float64], b: NDArray[np.float64]) -> None:
        """:meth:`add_product` on the entries ``where`` only (the others would add exact zeros).

        A zero product leaves both words exactly as they were, so skipping the entries where ``a``
        or ``b`` is zero gives the same bits as the full update: B-spline rows and a banded ``B``
        have ``order`` nonzeros, and this is what keeps a 976-function fit from costing minutes.
        """
        p, e = two_prod(a, b)
        t, err = two_sum(self.s[where], p)
        self.c[where] = (self.c[where] + err) + e
        self.s[where] = t

    def pair(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        hi = self.s + self.c
        return hi, (self.s - hi) + self.c


class _ExactNormal:
    """``B = Phi'W Phi + lambda R`` as the exact function of its float inputs, to refine maps ``B^-1 X``.

    At cond(B) of 1e8-1e10 (growth-like knots, order-6 B-splines, D^4
    penalties) the float solution ``B^-1 Phi'W`` is off by ``eps cond(B)``,
    and so are df and the GCV (measured: 7e-4 from a 40-digit reference,
    where R was 1.5e-5 off). Forming ``B`` in twice the working precision
    and refining the map with residuals taken in that precision (mixed-
    precision iterative refinement, which converges where ``eps cond(B) <
    1``) gives the map of the exact problem to working precision: GCV within
    ~1e-13 of the reference in the same cases. Everything is K x K or
    K x n (the curves never pass through it), so it costs nothing beside
    the pass over y.

    The twice-precision products ``Phi'W Phi`` and ``B M`` take one of two
    routes of the same accuracy (``_dense_pays``): on dense bases the exact
    splitting into BLAS products (:func:`._exact_products.exact_matmul`;
    CanadianWeather's 365 Fourier functions: 0.7 s CPU for the fit, 15-18 s
    with the loop), on B-splines the elementwise Dot2 over the nonzero
    entries only (handwrit.R's 1406 functions: the fit takes 7.2 s CPU
    so, 23 s forced onto dense BLAS; both give the same coefficients).
    """

    def __init__(
        self,
        phiw: NDArray[np.float64],
        phi: NDArray[np.float64],
        lam: float,
        pen: NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]] | None,
        factor: tuple[NDArray[np.float64], bool],
    ):
        k = phi.shape[1]
        nz_w, nz = phiw != 0.0, phi != 0.0
        pairs = int(np.count_nonzero(nz_w, axis=1) @ np.count_nonzero(nz, axis=1))  # the loop's nonzero products
        acc = _Sum2(np.zeros((k, k)))
        if _dense_pays(phi.shape[0], pairs, _ROW_NS, k, phi.shape[0], k):
            acc.s, acc.c = exact_matmul(phiw.T, phi)
        else:
            # B-spline rows (order nonzeros each): the elementwise Dot2 on the nonzero products only
            for i in range(phi.shape[0]):
                rows, cols = np.flatnonzero(nz_w[i]), np.flatnonzero(nz[i])
                acc.add_product_at(np.ix_(rows, cols), phiw[i, rows][:, None], phi[i, cols][None, :])
        if pen is not None and lam > 0:
            # a pair is the penalty in twice the precision (hi + lo, _twofold): both words enter B
            for part in pen if isinstance(pen, tuple) else (pen,):
                acc.add_product(np.full((k, k), lam), part)
        self.hi, self.lo = acc.pair()
        self.nnz = int(np.count_nonzero(self.hi))
        self.factor = factor

    def refine(self, m: NDArray[np.float64], rhs: NDArray[np.float64], steps: int = 3) -> NDArray[np.float64]:
        """``B^-1 rhs`` refined from the estimate ``m`` (K x p).

        Each step shrinks the error by about ``eps cond(B)`` (the float factor is the preconditioner): three
        steps reach the exact penalty's solution at handwrit.R's cond 2.5e12 too (coefficients 2.4e-15 off
        a 50-digit minimiser, measured; eight steps gave the same).
        """
        for _ in range(steps):
            m = m + scipy.linalg.cho_solve(self.factor, self.residual(m, rhs), check_finite=False)
        return m

    def residual(self, m: NDArray[np.float64], rhs: NDArray[np.float64]) -> NDArray[np.float64]:
        """``rhs - (hi + lo) m`` with the product in twice the precision, rounded once (K x p)."""
        k, p = self.hi.shape[0], m.shape[1]
        acc = _Sum2(rhs)
        if _dense_pays(k, self.nnz * p, _COLUMN_NS, k, k, p):
            prod_hi, prod_lo = exact_matmul(self.hi, m)
            acc.add(-prod_hi)
            acc.c -= prod_lo
        else:
            # a banded B: the elementwise Dot2 over its nonzero columns' entries
            for j in range(k):
                rows = np.flatnonzero(self.hi[:, j])
                acc.add_product_at(rows, -self.hi[rows, j : j + 1], m[j : j + 1, :])
        acc.add(-(self.lo @ m))
        return acc.s + acc.c


def _exact_trace(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """``trace(a @ b)`` correctly rounded (the products split exactly, summed by ``math.fsum``)."""
    p, e = two_prod(a, b.T)
    return math.fsum(np.concatenate([p.ravel(), e.ravel()]).tolist())


def _sumsq(block: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per-column ``||y||^2`` of a block; raises on NaN/inf (they propagate into it)."""
    yy = np.einsum("ij,ij->j", block, block)
    _check_finite(yy, block)
    return yy


def _check_finite(yy: NDArray[np.float64], block: NDArray[np.float64]) -> None:
    """Raise if the block has NaN/inf; ``yy``, its per-column ``||y||^2``, is the cheap first test.

    (``yy`` can also overflow to inf on finite values of about 1e154, hence the second test.)
    """
    if not np.isfinite(yy).all() and not np.isfinite(block).all():
        raise ValueError("y contains NaN or infinite values; remove or interpolate them first")


def _gcv(
    sse_cols: NDArray[np.float64],
    df: float | NDArray[np.float64],
    n: int,
    shape: tuple[int, ...],
    order: str,
    undefined: float | None = None,
) -> NDArray[np.float64] | None:
    """R's per-curve GCV ``(SSE_i / n) / ((n - df) / n)^2`` in the shape of ``smooth.basis(...)$gcv``.

    When ``df >= n`` it is undefined: ``None`` (R's NULL), or every entry set
    to ``undefined`` when given. ``df`` may be one number per column.
    """
    if np.max(df) >= n:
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


def _own_points(argvals: ArrayLike, y: ArrayLike, basis: Basis) -> NDArray[np.float64] | None:
    """argvals as (n, ncols) when every curve has its own points (R's smooth.basis2/3), else None.

    The columns follow y's (curve, variable) order in Fortran order, as R.
    """
    t = np.asarray(argvals, dtype=float)
    if t.ndim < 2 or (t.ndim == 2 and 1 in t.shape):
        return None
    arr = np.asarray(y)
    if t.ndim > 3:
        raise ValueError(f"argvals must be a vector, a matrix (points x curves) or a 3-D array; got shape {t.shape}")
    if arr.ndim < t.ndim or arr.shape[: t.ndim] != t.shape:
        raise ValueError(
            f"matrix argvals (each curve its own points) must have the shape of y's first {t.ndim} "
            f"dimensions; got argvals {t.shape} and y {arr.shape}"
        )
    _check_points(t.ravel(), basis)
    if t.ndim == 2 and arr.ndim == 3:  # each curve's points shared by its variables
        t = np.repeat(t[:, :, None], arr.shape[2], axis=2)
    return t.reshape(t.shape[0], -1, order="F")


def _smooth_own_points(
    targs: NDArray[np.float64],
    y: ArrayLike,
    par: FdPar,
    w: NDArray[np.float64] | None,
    mode: str,
    method: str,
) -> SmoothBasisResult:
    """Each column of y fitted at its own points (R's smooth.basis2 / smooth.basis3), in batches."""
    n = targs.shape[0]
    y2d, shape, _ = _check_y(y, n)
    y2d = np.asarray(y, dtype=float).reshape(n, -1, order="F") if len(shape) == 3 else y2d
    first = _SmoothSystem(targs[:, 0], par, w, mode, method)
    with blas_single_threaded():
        _, y2cmap, df0, lam_used, pen = first.solve(par.lambda_)
    k = first.nbasis
    ncols = y2d.shape[1]
    coefs_t = np.empty((ncols, k))
    sse = np.empty(ncols)
    dfs = np.empty(ncols)
    capped = False
    for lo in range(0, ncols, _EACH_BLOCK):
        hi = min(lo + _EACH_BLOCK, ncols)
        coefs_t[lo:hi], sse[lo:hi], dfs[lo:hi], cap = _fit_batch(targs[:, lo:hi], y2d[:, lo:hi], first, lo)
        capped |= cap
    if capped:
        warnings.warn("lambda reduced to prevent overflow for some curves (as R's smooth.basis)", stacklevel=3)
    fd = _assemble(par.basis, coefs_t, shape, "F")
    return SmoothBasisResult(
        fd=fd,
        df=df0,
        gcv=_gcv(sse, dfs, n, shape, "F"),
        sse=float(sse.sum()),
        y2cmap=y2cmap,
        penmat=pen,
        lambda_=lam_used,
    )


def _fit_batch(
    t: NDArray[np.float64], y: NDArray[np.float64], system: _SmoothSystem, offset: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], bool]:
    """Coefficients (b, K), SSE (b,), df (b,) of b curves, each at its own points (columns of t)."""
    n, b = t.shape
    par, w, k = system.par, system.w, system.nbasis
    if not np.all(np.isfinite(y)):
        raise ValueError("y contains NaN or infinite values; remove or interpolate them first")
    phis = basis_matrix(par.basis, t.T.ravel()).reshape(b, n, k)
    phiw = phis if w is None else (np.einsum("ij,bjk->bik", w, phis) if w.ndim == 2 else phis * w[None, :, None])
    b0 = np.einsum("bnk,bnl->bkl", phiw, phis)
    lam = par.lambda_
    capped = False
    if lam <= 0 and n < k:
        system.solve(0.0)  # raises R's error
    if lam <= 0 and n == k:
        try:
            coefs = np.linalg.solve(phis, y.T[:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            raise ValueError(
                "the basis matrix at some curve's points is singular; use fewer basis functions "
                "or add a penalty (lambda_ > 0)"
            ) from None
        resid = y - np.einsum("bnk,bk->nb", phis, coefs)
        return coefs, np.einsum("ij,ij->j", resid, resid), np.full(b, float(k)), False
    pen = system.penmat() if lam > 0 else np.zeros((k, k))
    lams = np.full(b, float(lam))
    if lam > 0 and system.method == "chol":
        condno = np.linalg.norm(pen) / np.linalg.norm(b0, axis=(1, 2))
        over = lams * condno > _R_COND_CAP
        lams[over] = _R_COND_CAP / condno[over]
        capped = bool(over.any())
    bmat = b0 + lams[:, None, None] * pen
    bmat = (bmat + np.swapaxes(bmat, 1, 2)) / 2.0
    try:
        chol = np.linalg.cholesky(bmat)  # lower, B = L L'
    except np.linalg.LinAlgError:
        bad = [offset + i for i in range(b) if np.linalg.eigvalsh(bmat[i]).min() <= 0][:5]
        raise ValueError(
            f"the (penalised) cross-product matrix is not positive definite for curve(s) {bad}: the basis "
            "cannot be identified from their points. Use fewer basis functions, spread the points, or increase lambda_"
        ) from None
    linv = np.linalg.inv(chol)
    binv = np.swapaxes(linv, 1, 2) @ linv  # R's Lmatinv %*% t(Lmatinv) for its upper factor
    dfs = np.einsum("bkl,blk->b", binv, b0)  # trace(y2cMap Phi) = trace(Binv Phi'W Phi)
    if system.method == "qr":
        coefs = _qr_batch(phis, y, system, lam)
    else:
        dmat = np.einsum("bnk,nb->bk", phiw, y)
        coefs = np.einsum("bkl,bl->bk", binv, dmat)
    resid = y - np.einsum("bnk,bk->nb", phis, coefs)
    return coefs, np.einsum("ij,ij->j", resid, resid), dfs, capped


def _qr_batch(
    phis: NDArray[np.float64], y: NDArray[np.float64], system: _SmoothSystem, lam: float
) -> NDArray[np.float64]:
    """R's method="qr" for a batch of curves with their own basis matrices (b, n, K)."""
    b, n, k = phis.shape
    fac = _wtfac(system.w, n)
    if fac is None:
        aug, wy = phis, y
    elif fac.ndim == 2:
        aug, wy = np.einsum("ij,bjk->bik", fac, phis), fac @ y
    else:
        aug, wy = phis * fac[None, :, None], y * fac[:, None]
    if lam > 0:
        vals, vecs = np.linalg.eigh(system.penmat())
        vals, vecs = vals[::-1], vecs[:, ::-1]
        neiglow = k - (len(system.par.lfd.weights) - 1)
        if neiglow < 1 or vals[neiglow - 1] <= 0:
            raise ValueError(
                "Eigenvalue(NBASIS-NDERIV) of penalty matrix is not positive; check penalty matrix "
                "(R's smooth.basis, method='qr'). Use method='chol' or another operator"
            )
        penfac = (vecs[:, :neiglow] * np.sqrt(vals[:neiglow])).T * np.sqrt(lam)
        aug = np.concatenate([aug, np.broadcast_to(penfac, (b,) + penfac.shape)], axis=1)
    q, r = np.linalg.qr(aug)
    rhs = np.einsum("bmk,mb->bk", q[:, :n], wy)
    return np.linalg.solve(r, rhs[:, :, None])[:, :, 0]


def _check_covariates(covariates: ArrayLike, n: int) -> NDArray[np.float64]:
    z = real_array(covariates, "covariates", what="a numeric (n_points, q) matrix")
    if z.ndim == 1:
        z = z[:, None]  # one covariate
    if z.ndim != 2 or z.shape[0] != n or z.shape[1] < 1:
        raise ValueError(
            f"covariates must be an (n_points, q) matrix with one row per point of argvals (n_points = {n}); "
            f"got shape {z.shape}"
        )
    if not np.all(np.isfinite(z)):
        raise ValueError("covariates contain NaN or infinite values; remove or impute them first")
    return np.array(z, dtype=float)


def _smooth_covariates(
    t: NDArray[np.float64],
    y: ArrayLike,
    par: FdPar,
    w: NDArray[np.float64] | None,
    mode: str,
    z: NDArray[np.float64],
) -> SmoothBasisResult:
    """R's ``smooth.basis1`` with ``covariates`` (method "chol"): the basis matrix augmented by ``z``.

    The covariates' coefficients ``beta`` are fitted jointly with the curve's
    and are not penalised. A separate, plain path: the fits it serves are
    small (one design, few curves), so the blocked pass and the conditioning
    refinement of :class:`_SmoothSystem` are not used.
    """
    n = t.size
    y2d, shape, order = _check_y(y, n)
    if not np.all(np.isfinite(y2d)):
        raise ValueError("y contains NaN or infinite values; remove or interpolate them first")
    phi = basis_matrix(par.basis, t)
    k, q = phi.shape[1], z.shape[1]
    aug = np.hstack([phi, z])
    augw = _weighted(aug, w)
    b0 = augw.T @ aug
    lam = par.lambda_
    pen = None
    if lam > 0:
        pen = par.penalty(mode)
        # R's cap compares the unaugmented penalty with the augmented cross-product
        condno = np.linalg.norm(pen) / np.linalg.norm(b0)
        if lam * condno > _R_COND_CAP:
            lam = _R_COND_CAP / condno
            warnings.warn(f"lambda reduced to {lam} to prevent overflow (as R's smooth.basis)", stacklevel=3)
        pen_aug = np.zeros((k + q, k + q))
        pen_aug[:k, :k] = pen
        bmat = b0 + lam * pen_aug
    elif n > k + q:
        bmat = b0
    elif n == k + q:
        try:
            y2cmap = np.linalg.solve(aug, np.eye(n))
        except np.linalg.LinAlgError:
            raise ValueError(
                "the basis matrix augmented by the covariates is singular at argvals; use fewer basis functions "
                "or covariates, or add a penalty (lambda_ > 0)"
            ) from None
        return _covariate_result(par, y2d, shape, order, phi, aug, y2cmap @ y2d, y2cmap, None, 0.0, k, np.ndim(y))
    else:
        raise ValueError(
            f"The number of basis functions = {k} plus covariates = {q} exceeds {n} = the number of points to be "
            "smoothed. Use fewer basis functions or covariates, or add a roughness penalty (lambda_ > 0 in fdpar)"
        )
    bmat = (bmat + bmat.T) / 2.0
    try:
        factor = scipy.linalg.cho_factor(bmat, lower=False)
    except np.linalg.LinAlgError:
        raise ValueError(
            "the (penalised) cross-product of the basis matrix augmented by the covariates is not positive "
            "definite: the covariates are collinear with the basis (a constant covariate and any basis that "
            "holds constants, for instance) or the points cannot identify the basis. Drop or centre covariates, "
            "use fewer basis functions, or increase lambda_"
        ) from None
    y2cmap = scipy.linalg.cho_solve(factor, augw.T)
    return _covariate_result(par, y2d, shape, order, phi, aug, y2cmap @ y2d, y2cmap, pen, float(lam), k, np.ndim(y))


def _covariate_result(
    par: FdPar,
    y2d: NDArray[np.float64],
    shape: tuple[int, ...],
    order: str,
    phi: NDArray[np.float64],
    aug: NDArray[np.float64],
    coef: NDArray[np.float64],
    y2cmap: NDArray[np.float64],
    pen: NDArray[np.float64] | None,
    lam: float,
    k: int,
    ndim: int,
) -> SmoothBasisResult:
    n = phi.shape[0]
    df = float(np.einsum("ij,ji->", y2cmap, aug))
    # R's SSE and GCV measure the curve part only: yhat = Phi c, without the covariates' z beta
    resid = y2d - phi @ coef[:k]
    sse_cols = np.einsum("ij,ij->j", resid, resid)
    beta = coef[k:]
    beta_r = beta[:, 0] if ndim == 1 else beta.reshape((beta.shape[0],) + shape[1:], order=order)
    return SmoothBasisResult(
        fd=_assemble(par.basis, np.ascontiguousarray(coef[:k].T), shape, order),
        df=df,
        gcv=_gcv(sse_cols, df, n, shape, order),
        sse=float(sse_cols.sum()),
        y2cmap=y2cmap,
        penmat=pen,
        lambda_=lam,
        beta=beta_r,
    )


@r_names  # R's spellings (fdParobj=) by keyword
def smooth_basis(
    argvals: ArrayLike,
    y: ArrayLike,
    fdpar: FdPar | Basis | FDataBasis,
    wtvec: ArrayLike | None = None,
    inprod: str = "exact",
    method: str = "chol",
    covariates: ArrayLike | None = None,
) -> SmoothBasisResult:
    """R's ``smooth.basis``: fit basis expansions to discrete curves.

    Computes ``c = (Phi' W Phi + lambda R)^{-1} Phi' W y`` (paper eq. (10);
    eq. (7) for ``lambda = 0``) for every curve at once, where ``Phi`` holds the
    basis values at ``argvals`` and ``R`` is the penalty of ``fdpar.lfd``.
    Arrays keep R's layout: **points first**, then curves, then variables.

    Parameters
    ----------
    argvals : array_like
        Common sampling points of all curves, shape (n_points,); or, as R's
        ``smooth.basis`` with a matrix, each curve's own points: shape
        (n_points, n_curves) (shared by a curve's variables), or
        (n_points, n_curves, n_vars) like ``y`` (each curve and variable its
        own; R fda 6.3.0's ``smooth.basis3`` stops there with "object 'dima'
        not found", so this has no R result to match).
    y : array_like
        (n_points,), (n_points, n_curves) or (n_points, n_curves, n_vars).
        float64 C- or Fortran-contiguous input is used without a copy.
    fdpar : FdPar, Basis or FDataBasis
        Basis, roughness operator and lambda (a basis means lambda = 0).
    wtvec : array_like, optional
        Positive weights of the points, shape (n_points,) (a single number
        is repeated, as R), or a symmetric positive definite (n_points,
        n_points) weight matrix ``W``: the fit minimises ``(y - Phi c)' W
        (y - Phi c) + lambda c'Rc``. SSE and GCV stay unweighted, as R's.
    inprod : {"exact", "r"}
        How the penalty matrix is integrated: exactly, or with R fda 6.3.0's
        numerical scheme (to reproduce R to rounding).
    method : {"chol", "qr"}
        R's ``method``: the normal equations by Cholesky (R's default, fast),
        or a QR decomposition of the basis matrix stacked over the square
        root of the penalty (R drops the penalty's ``nderiv`` smallest
        eigenvalues there, and does not cap a huge lambda). ``df``,
        ``y2cmap`` are the same for both, as in R.

    Returns
    -------
    SmoothBasisResult
        ``fd``, ``df``, ``gcv``, ``sse``, ``y2cmap``, ``penmat``, ``lambda_``,
        ``beta`` (with ``covariates``).
        ``sse`` and ``gcv`` hold at any conditioning of the fit: the SSE is
        taken from explicit residuals wherever the cheaper expanded square
        could be off by more than ``1e-10`` of it (``_SSEGuard``), and fits
        with ``cond(B) > 1e4`` take ``y2cmap`` refined against ``B`` formed in
        twice the working precision, with explicit residuals throughout
        (``_ExactNormal``: GCV within ~1e-13 of a 40-digit reference at
        cond(B) up to 1e12, where R's is up to 4e-4 off).

    Raises
    ------
    ValueError
        More basis functions than points without a penalty (R's error), bad
        shapes, non-finite values, a negative or non-positive weight, a weight
        matrix that is not symmetric positive definite, an unknown method.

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

    Each curve at its own points (R's matrix ``argvals``), by QR:

    >>> tt = np.column_stack([t, t ** 1.2])
    >>> own = smooth_basis(tt, np.sin(2 * np.pi * tt), FourierBasis((0, 1), 5), method="qr")
    >>> np.round(own.fd.coefficients[:, 1], 3) + 0.0
    array([0.707, 0.707])
    """
    for name, value in (("argvals", argvals), ("y", y)):
        arr = real_array(value, name, what="a real numeric array")  # numpy: "could not convert", ComplexWarning
        if arr.size == 0:  # numpy would answer "cannot reshape array of size 0" from deep inside
            raise ValueError(
                f"{name} is empty (shape {arr.shape}); pass at least one curve sampled at one point or more"
            )

    mode = check_mode(inprod)
    meth = _check_method(method)
    par = as_fdpar(fdpar)
    if covariates is not None:
        if meth != "chol":
            raise ValueError("covariates are fitted with method='chol' here; drop method='qr'")
        if _own_points(argvals, y, par.basis) is not None:
            raise ValueError(
                "covariates need argvals shared by all curves (a vector); fit curves with their own points "
                "one group of common points at a time"
            )
        t = _check_argvals(argvals, par.basis)
        return _smooth_covariates(t, y, par, _check_weights(wtvec, t.size), mode, _check_covariates(covariates, t.size))
    own = _own_points(argvals, y, par.basis)
    if own is not None:
        targs = own
        if np.all(targs == targs[:, :1]):  # the same points for every curve: the one-system path
            argvals = targs[:, 0]
        else:
            return _smooth_own_points(targs, y, par, _check_weights(wtvec, targs.shape[0]), mode, meth)
    t = _check_argvals(argvals, par.basis)
    y2d, shape, order = _check_y(y, t.size)
    system = _SmoothSystem(t, par, _check_weights(wtvec, t.size), mode, meth)
    coefs_t, sse_cols, df, lam_used, y2cmap, pen = system.fit(y2d, par.lambda_)
    fd = _assemble(par.basis, coefs_t, shape, order)
    return SmoothBasisResult(
        fd=fd,
        df=df,
        gcv=_gcv(sse_cols, df, t.size, shape, order),
        sse=float(sse_cols.sum()),
        y2cmap=y2cmap,
        penmat=pen,
        lambda_=lam_used,
    )
