"""R's permutation tests of functional data: ``tperm.fd`` (two groups) and ``Fperm.fd``
(a functional regression).

Both follow R's scheme step for step, so that **the same permutations give R's statistic
and null distribution exactly**: R draws ``sample(n)`` once per permutation, in a loop
with no other random draws in between, so ``set.seed(s); replicate(nperm, sample(n))``
in R gives the permutations ``tperm.fd`` / ``Fperm.fd`` use after ``set.seed(s)``; pass
them (minus 1) as ``perms``. Without ``perms`` the permutations are drawn from ``seed``
(numpy's generator, so other numbers than R's for the same integer). R's plots
(``plotres``) are not drawn.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, FDataBasis

from .._parallel import blas_single_threaded
from .._seeds import Seed, as_generator
from .._validate import real_array
from . import _fdarith as fa
from ._aliases import r_names
from ._fdpar import FdPar
from ._fregress import FRegress, _arg_check, _fd_normal, _fregress_fd, _fregress_scalar, _RList
from ._fregress_work import Work
from ._integrals import check_mode

__all__ = ["FPermFd", "TPermFd", "fperm_fd", "fstat_fd", "tperm_fd"]


def _permutations(perms: ArrayLike | None, nperm: int, n: int, seed: Seed | None) -> NDArray[np.intp]:
    if perms is None:
        if isinstance(nperm, bool) or not isinstance(nperm, (int, np.integer)) or nperm < 1:
            raise ValueError(f"nperm must be a positive int; got {nperm!r}")
        if seed is None:
            raise TypeError(
                "seed is required when perms is not given (mocapfda never draws OS entropy itself): pass "
                "seed=0, or the permutations themselves as perms"
            )
        return as_generator(seed).permuted(np.tile(np.arange(n), (int(nperm), 1)), axis=1)
    p = np.asarray(perms)
    if p.ndim != 2 or p.shape[1] != n or p.dtype.kind not in "iu":
        raise ValueError(f"perms must be an integer array (nperm, {n}) of 0-based permutations; got shape {p.shape}")
    if not np.all(np.sort(p, axis=1) == np.arange(n)):
        raise ValueError(f"every row of perms must be a permutation of 0..{n - 1} (0-based; R's sample() minus 1)")
    return p.astype(np.intp)


def _quantile(a: NDArray, q: float, axis: int | None = None) -> NDArray:
    return np.quantile(a, q, axis=axis)  # numpy's default "linear" is R's quantile type 7


def _check_q(q: float) -> float:
    qq = float(q)
    if not 0 < qq < 1:
        raise ValueError(f"q must be a level strictly between 0 and 1 (e.g. 0.05); got {q!r}")
    return qq


def _argvals(argvals: ArrayLike | None, basis: Basis) -> NDArray[np.float64]:
    lo, hi = fa.rangeval(basis)
    if argvals is None:
        return np.linspace(lo, hi, 101)
    t = real_array(argvals, "argvals", what="a vector of points").ravel()
    if t.size == 0 or not np.all(np.isfinite(t)) or t.min() < lo or t.max() > hi:
        raise ValueError(f"argvals must be finite points inside [{lo}, {hi}]")
    return t


@dataclass(frozen=True)
class TPermFd(_RList):
    """What R's ``tperm.fd`` returns (``qvals.pts`` spelled ``qvals_pts``; ``res["qvals.pts"]`` works).

    Attributes
    ----------
    pval, qval, Tobs : float
        Permutation p-value of the maximum statistic, its (1 - q) null quantile, its observed value.
    Tnull : ndarray (nperm,)
        Maximum of the statistic in each permutation.
    Tvals : ndarray (npoints,)
        Observed ``|mean1 - mean2| / sqrt(var1/n1 + var2/n2)`` at ``argvals``.
    Tnullvals : ndarray (npoints, nperm)
        The statistic in each permutation.
    qvals_pts, pvals_pts : ndarray (npoints,)
        Pointwise null quantiles and p-values.
    argvals : ndarray
        The evaluation points.
    perms : ndarray (nperm, n1 + n2)
        The permutations used (0-based), to reproduce the run.
    """

    pval: float
    qval: float
    Tobs: float
    Tnull: NDArray[np.float64]
    Tvals: NDArray[np.float64]
    Tnullvals: NDArray[np.float64]
    qvals_pts: NDArray[np.float64]
    pvals_pts: NDArray[np.float64]
    argvals: NDArray[np.float64]
    perms: NDArray[np.intp]

    def __getitem__(self, name: str) -> Any:
        return super().__getitem__(name.replace(".", "_"))


def _welch(x: NDArray, n1: int) -> NDArray:
    """``|mean1 - mean2| / sqrt(var1/n1 + var2/n2)`` over the last axis split at n1 (R: var with N - 1)."""
    a, b = x[..., :n1], x[..., n1:]
    se = np.sqrt(a.var(axis=-1, ddof=1) / n1 + b.var(axis=-1, ddof=1) / b.shape[-1])
    return np.abs(a.mean(axis=-1) - b.mean(axis=-1)) / se


def tperm_fd(
    x1fd: FDataBasis,
    x2fd: FDataBasis,
    nperm: int = 200,
    q: float = 0.05,
    argvals: ArrayLike | None = None,
    *,
    seed: Seed | None = None,
    perms: ArrayLike | None = None,
) -> TPermFd:
    """R's ``tperm.fd``: permutation t-test of two groups of curves, pointwise and by its maximum.

    Parameters
    ----------
    x1fd, x2fd : FDataBasis
        The two groups (same interval).
    nperm : int
        Number of permutations (ignored when ``perms`` is given).
    q : float
        Level: ``qval`` is the ``1 - q`` quantile of the null maxima.
    argvals : array_like, optional
        Evaluation points (default 101 equally spaced, as R).
    seed : int, SeedSequence or Generator
        Draws the permutations; required unless ``perms`` is given.
    perms : array_like, optional
        (nperm, n1 + n2) 0-based permutations of the pooled curves (group 1 first), e.g.
        R's ``replicate(nperm, sample(n1 + n2)) - 1`` transposed, to reproduce R's run.

    Returns
    -------
    TPermFd

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> b = FourierBasis((0, 1), 3)
    >>> rng = np.random.default_rng(1)
    >>> g1 = FDataBasis(b, rng.normal(size=(10, 3)))
    >>> g2 = FDataBasis(b, rng.normal(size=(10, 3)) + [3.0, 0, 0])
    >>> res = tperm_fd(g1, g2, nperm=100, seed=0)
    >>> res.pval, res.Tnullvals.shape
    (0.0, (101, 100))
    """
    for name, x in (("x1fd", x1fd), ("x2fd", x2fd)):
        if not isinstance(x, FDataBasis):
            raise TypeError(f"{name} must be an FDataBasis (R: 'must both be functional data objects')")
        if x.n_samples < 2:
            raise ValueError(f"{name} needs at least 2 curves (the test divides by n - 1)")
    if fa.rangeval(x1fd.basis) != fa.rangeval(x2fd.basis):
        raise ValueError("x1fd and x2fd do not have the same range (R's message); evaluate them on one interval")
    qq = _check_q(q)
    t = _argvals(argvals, x1fd.basis)
    n1, n2 = x1fd.n_samples, x2fd.n_samples
    xmat = np.hstack([fa.values(x1fd, t), fa.values(x2fd, t)])  # (npoints, n1 + n2), R's Xmat
    p = _permutations(perms, nperm, n1 + n2, seed)
    tnullvals = _welch(xmat[:, p], n1)  # (npoints, nperm)
    tnull = tnullvals.max(axis=0)
    tvals = _welch(xmat, n1)
    tobs = float(tvals.max())
    return TPermFd(
        pval=float(np.mean(tobs < tnull)),
        qval=float(_quantile(tnull, 1 - qq)),
        Tobs=tobs,
        Tnull=tnull,
        Tvals=tvals,
        Tnullvals=tnullvals,
        qvals_pts=_quantile(tnullvals, 1 - qq, axis=1),
        pvals_pts=np.mean(tvals[:, None] < tnullvals, axis=1),
        argvals=t,
        perms=p,
    )


def fstat_fd(
    y: FDataBasis | ArrayLike, yhat: FDataBasis | ArrayLike, argvals: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """R's ``Fstat.fd``: ``var(yhat) / mean((y - yhat)^2)``, pointwise for curves.

    Returns ``(F, argvals)`` (``argvals`` is ``None`` for a scalar response).

    Examples
    --------
    >>> F, _ = fstat_fd(np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 2.5]))
    >>> round(float(F[0]), 12)  # var(yhat) = 7/12, mean residual^2 = 1/12
    7.0
    """
    if isinstance(y, FDataBasis) != isinstance(yhat, FDataBasis):
        raise TypeError("y and yhat must both be either scalars or functional data objects (R's message)")
    if isinstance(y, FDataBasis) and isinstance(yhat, FDataBasis):
        if fa.rangeval(y.basis) != fa.rangeval(yhat.basis):
            raise ValueError("y and yhat do not have the same range (R's message)")
        t = _argvals(argvals, y.basis)
        yv, yh = fa.values(y, t), fa.values(yhat, t)
        return yh.var(axis=1, ddof=1) / np.mean((yv - yh) ** 2, axis=1), t
    yv = real_array(y, "y", what="a numeric vector").ravel()
    yh = real_array(yhat, "yhat", what="a numeric vector").ravel()
    if yv.shape != yh.shape:
        raise ValueError(f"y has {yv.size} values but yhat has {yh.size}")
    return np.array([yh.var(ddof=1) / np.mean((yv - yh) ** 2)]), None


@dataclass(frozen=True)
class FPermFd(_RList):
    """What R's ``Fperm.fd`` returns (``fRegressList`` is the **last permutation's** fit, as in R)."""

    pval: float
    qval: float
    Fobs: float
    Fnull: NDArray[np.float64]
    Fvals: NDArray[np.float64]
    Fnullvals: NDArray[np.float64]
    pvals_pts: NDArray[np.float64]
    qvals_pts: NDArray[np.float64]
    fRegressList: FRegress
    argvals: NDArray[np.float64] | None
    perms: NDArray[np.intp]

    def __getitem__(self, name: str) -> Any:
        return super().__getitem__(name.replace(".", "_"))


@r_names(yfdPar="yfdpar")
def fperm_fd(
    yfdpar: FDataBasis | ArrayLike,
    xfdlist: Sequence[FDataBasis | ArrayLike] | FDataBasis,
    betalist: Sequence[FdPar | Basis | FDataBasis] | FdPar,
    wt: ArrayLike | None = None,
    nperm: int = 200,
    argvals: ArrayLike | None = None,
    q: float = 0.05,
    *,
    seed: Seed | None = None,
    perms: ArrayLike | None = None,
    inprod: str = "exact",
) -> FPermFd:
    """R's ``Fperm.fd``: permutation F-test of a functional regression.

    The response's observations are permuted (R's ``yfdPar[sample(n)]``), :func:`fregress`
    refitted, and :func:`fstat_fd` taken, pointwise for curves; the test statistic is its
    maximum. As in R, ``wt`` is accepted but **not used** (R's Fperm.fd never passes it on).

    Parameters
    ----------
    yfdpar : FDataBasis or array_like
        The response (R's ``yfdPar``, accepted by that name too).
    xfdlist, betalist
        As :func:`fregress`.
    wt : array_like, optional
        Ignored, as in R.
    nperm, argvals, q, seed, perms
        As :func:`tperm_fd` (``perms`` of the n observations).
    inprod : {"exact", "r"}
        Passed to :func:`fregress` (``"r"`` to reproduce R's numbers).

    Returns
    -------
    FPermFd

    Examples
    --------
    >>> from skfda.representation.basis import ConstantBasis
    >>> from mocapfda.rfda import fdpar
    >>> x = np.arange(12.0)
    >>> yv = 0.5 * x + np.sin(x)
    >>> res = fperm_fd(yv, [np.ones(12), x], [fdpar(ConstantBasis((0, 1)))] * 2, nperm=50, seed=0)
    >>> res.pval
    0.0
    """
    qq = _check_q(q)
    mode = check_mode(inprod)
    yobs, xs, betas, w = _arg_check(yfdpar, xfdlist, betalist, None)  # R's Fperm.fd drops wt
    n = yobs.n_samples if isinstance(yobs, FDataBasis) else yobs.shape[0]
    p = _permutations(perms, nperm, n, seed)
    # Every refit has the same covariates, coefficients and weights: the bases' integrals and, for
    # curves, the whole coefficient matrix Cmat (and its inverse) are formed once; only Dmat changes.
    # Small matrices: one BLAS thread (see fregress_cv).
    with blas_single_threaded():
        work = Work()
        normal = _fd_normal(xs, betas, w, mode, work) if isinstance(yobs, FDataBasis) else None

        def refit(y: FDataBasis | NDArray) -> FRegress:
            if isinstance(y, FDataBasis):
                return _fregress_fd(y, xs, betas, w, None, None, mode, work, normal)
            return _fregress_scalar(y, xs, betas, w, None, None, mode, work)

        fit = refit(yobs)
        fvals, t = fstat_fd(yobs, fit.yhatfdobj, argvals)
        rows = []
        for perm in p:
            if isinstance(yobs, FDataBasis):
                ty: FDataBasis | NDArray = FDataBasis(yobs.basis, np.asarray(yobs.coefficients)[perm])
            else:
                ty = np.asarray(yobs)[perm]
            fit = refit(ty)
            rows.append(fstat_fd(ty, fit.yhatfdobj, t)[0])
    fnullvals = np.column_stack(rows)  # (npoints, nperm)
    fnull = fnullvals.max(axis=0)
    fobs = float(fvals.max())
    return FPermFd(
        pval=float(np.mean(fobs < fnull)),
        qval=float(_quantile(fnull, 1 - qq)),
        Fobs=fobs,
        Fnull=fnull,
        Fvals=fvals,
        Fnullvals=fnullvals,
        pvals_pts=np.mean(fvals[:, None] < fnullvals, axis=1),
        qvals_pts=_quantile(fnullvals, 1 - qq, axis=1),
        fRegressList=fit,
        argvals=t,
        perms=p,
    )
