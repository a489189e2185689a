"""R's functional regression: ``fRegress`` (fd and scalar responses), ``fRegress.stderr``,
``fRegress.CV`` and ``linmod``.

The results keep R's component names (``betaestlist``, ``yhatfdobj``, ``Cmat``, ``y2cMap``,
``betastderrlist``, ...) as attributes, and ``result["Cmat"]`` works too. One difference
in kind: R's ``betaestlist`` holds fdPar objects whose ``$fd`` is the estimate; an
:class:`FdPar` here carries no coefficients, so ``betaestlist`` holds the estimated
curves (``FDataBasis``) and ``betalist`` the fdPar objects that were fitted.

``inprod="r"`` reproduces R fda 6.3.0's numbers (its weighted integrals, fd products
and grids, see :mod:`mocapfda.rfda._fdarith`); ``"exact"`` (the default, as everywhere in
:mod:`mocapfda.rfda`) integrates the same normal equations by exact quadrature, with the
products of curves taken exactly instead of projected.

One call keeps what depends on the bases and grids alone (basis values, R's product-basis
projections, basis inner products, penalties; :mod:`._fregress_work`), so ``fregress_cv``'s
left-out fits and ``fperm_fd``'s permutations (which also share ``Cmat``) integrate the bases once;
the integrals weighted by the data (R's ``inprod(..., wtfd)`` of the sums of products) change with
the observations and are taken per fit, as R does.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, ConstantBasis, FDataBasis

from .._parallel import blas_single_threaded
from .._validate import real_array
from . import _fdarith as fa
from ._aliases import r_names
from ._bifd import Bifd
from ._fdops import eval_penalty
from ._fdops import inprod as _ip
from ._fdpar import FdPar, as_fdpar
from ._fregress_work import Work
from ._integrals import check_mode
from ._lfd import as_lfd
from ._smooth import smooth_basis

__all__ = [
    "BifdPar",
    "FRegress",
    "FRegressCV",
    "Linmod",
    "bifdpar",
    "fregress",
    "fregress_cv",
    "fregress_stderr",
    "linmod",
]


class _RList:
    """Attribute access plus R's ``result$name`` spelled ``result["name"]``."""

    def __getitem__(self, name: str) -> Any:
        if name not in {f.name for f in fields(self)}:  # type: ignore[arg-type]
            raise KeyError(f"{type(self).__name__} has no component {name!r}")
        return getattr(self, name)

    def keys(self) -> list[str]:
        return [f.name for f in fields(self)]  # type: ignore[arg-type]


@dataclass(frozen=True)
class FRegress(_RList):
    """What R's ``fRegress`` (and ``fRegress.stderr``) return; R's component names.

    Attributes
    ----------
    yfdobj : FDataBasis or ndarray
        The response (R names it ``yvec`` for a scalar response; so does :attr:`yvec`).
    xfdlist : list of FDataBasis
        Covariates; a scalar covariate becomes a constant-basis fd, as in R.
    betalist : list of FdPar
        The coefficient fdPar objects fitted.
    betaestlist : list of FDataBasis
        The estimated coefficient functions (R: fdPar objects holding them).
    yhatfdobj : FDataBasis or ndarray
        Fitted curves, or the (N, 1) fitted values of a scalar response.
    Cmat, Dmat, Cmatinv : ndarray
        The normal equations ``Cmat b = Dmat`` and ``Cmat``'s inverse.
    wt : ndarray
        Weights of the observations.
    df, GCV, OCV : float or None
        Scalar response only: trace of the hat matrix, generalised and ordinary CV.
    y2cMap, SigmaE : ndarray or None
        As passed (for standard errors).
    betastderrlist : list of FDataBasis or None
        Pointwise standard errors of the coefficients.
    bvar : ndarray or None
        Covariance of the stacked coefficient vector (``Bvar`` after ``fregress_stderr``).
    c2bMap : ndarray or None
        Map from the response coefficients to the coefficient vector.
    YhatStderr : ndarray or None
        ``fregress_stderr`` only: standard errors of the fit, (nplot, N) or (N, 1).
    """

    yfdobj: FDataBasis | NDArray[np.float64]
    xfdlist: list[FDataBasis]
    betalist: list[FdPar]
    betaestlist: list[FDataBasis]
    yhatfdobj: FDataBasis | NDArray[np.float64]
    Cmat: NDArray[np.float64]
    Dmat: NDArray[np.float64]
    Cmatinv: NDArray[np.float64]
    wt: NDArray[np.float64]
    df: float | None = None
    GCV: float | None = None
    OCV: float | None = None
    y2cMap: NDArray[np.float64] | None = None
    SigmaE: NDArray[np.float64] | None = None
    betastderrlist: list[FDataBasis] | None = None
    bvar: NDArray[np.float64] | None = None
    c2bMap: NDArray[np.float64] | None = None
    YhatStderr: NDArray[np.float64] | None = None
    inprod: str = field(default="exact", repr=False)

    @property
    def yvec(self) -> FDataBasis | NDArray[np.float64]:
        """R's name of the response for a scalar response."""
        return self.yfdobj

    @property
    def Bvar(self) -> NDArray[np.float64] | None:  # noqa: N802 - R's name
        """R's ``Bvar`` (``fRegress.stderr``): the same as :attr:`bvar`."""
        return self.bvar


# ----------------------------------------------------------------------------- checks


def _check_fd(obj: object, name: str) -> FDataBasis:
    if not isinstance(obj, FDataBasis):
        raise TypeError(f"{name} must be an FDataBasis; got {type(obj).__name__}")
    if obj.dim_codomain != 1 or obj.basis.dim_domain != 1:
        raise ValueError(f"{name} must be one variable on one argument (R: 'is not univariate')")
    return obj


def _arg_check(
    y: object, xfdlist: object, betalist: object, wt: ArrayLike | None
) -> tuple[FDataBasis | NDArray[np.float64], list[FDataBasis], list[FdPar], NDArray[np.float64]]:
    """R's ``fRegressArgCheck``: lists, scalar covariates as constant-basis fd, weights."""
    if isinstance(y, FdPar):
        raise TypeError("y must be an FDataBasis or a numeric vector (an FdPar carries no data)")
    yobj: FDataBasis | NDArray[np.float64]
    if isinstance(y, FDataBasis):
        yobj = _check_fd(y, "y")
        n = yobj.n_samples
        rng = fa.rangeval(yobj.basis)
    else:
        yv = real_array(y, "y", what="an FDataBasis or a numeric vector of responses")
        if yv.ndim == 2 and yv.shape[1] == 1:
            yv = yv[:, 0]
        if yv.ndim != 1 or yv.size < 2 or not np.all(np.isfinite(yv)):
            raise ValueError(f"a scalar response y must be a finite vector of >= 2 values; got shape {yv.shape}")
        yobj, n = yv, yv.size
        rng = (0.0, 1.0)  # R's choice for the constant basis of scalar covariates
    if isinstance(xfdlist, (FDataBasis, np.ndarray)):
        xfdlist = [xfdlist]
    if not isinstance(xfdlist, (list, tuple)) or len(xfdlist) == 0:
        raise TypeError("xfdlist must be a non-empty list of FDataBasis covariates or numeric vectors")
    if isinstance(betalist, (FdPar, Basis, FDataBasis)):
        betalist = [betalist]
    if not isinstance(betalist, (list, tuple)):
        raise TypeError("betalist must be a list of FdPar (or Basis) objects, one per covariate")
    if len(betalist) != len(xfdlist):
        raise ValueError(
            f"betalist has {len(betalist)} entries but xfdlist has {len(xfdlist)} covariates; give one coefficient each"
        )
    xs: list[FDataBasis] = []
    for j, x in enumerate(xfdlist):
        if isinstance(x, FDataBasis):
            x = _check_fd(x, f"xfdlist[{j}]")
            if x.n_samples != n:
                raise ValueError(f"xfdlist[{j}] has {x.n_samples} curves but the response has {n} observations")
            xs.append(x)
            continue
        v = real_array(x, f"xfdlist[{j}]", what="an FDataBasis or a numeric vector")
        if v.ndim == 2 and v.shape[1] == 1:
            v = v[:, 0]
        if v.ndim != 1 or v.size != n or not np.all(np.isfinite(v)):
            raise ValueError(f"xfdlist[{j}] must be an FDataBasis or a finite vector of length {n}; got {v.shape}")
        xs.append(FDataBasis(ConstantBasis(rng), v[:, None]))
    betas = [as_fdpar(b, f"betalist[{j}]") for j, b in enumerate(betalist)]
    if wt is None:
        w = np.ones(n)
    else:
        w = real_array(wt, "wt", what="a numeric vector of weights").ravel()
        if w.size != n:
            raise ValueError(f"wt has {w.size} weights but there are {n} observations (R: 'not equal to N')")
        if not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError("wt must hold finite, non-negative weights (R: 'Negative weights found.')")
    return yobj, xs, betas, w


def _eigchk(cmat: NDArray[np.float64]) -> None:
    """R's ``eigchk``: refuse a singular or indefinite coefficient matrix, warn when near singular."""
    if not np.all(np.isfinite(cmat)):
        raise ValueError("the coefficient matrix Cmat has NaN or infinite values; check the covariates")
    ev = np.linalg.eigvalsh((cmat + cmat.T) / 2)
    if ev[0] <= 0:
        raise ValueError(
            "the coefficient matrix Cmat is singular or indefinite (smallest eigenvalue "
            f"{ev[0]:.3g}): the covariates cannot identify all coefficients; use fewer basis "
            "functions for beta, a roughness penalty (lambda > 0), or drop a redundant covariate"
        )
    if np.log10(ev[-1]) - np.log10(ev[0]) > 12:
        warnings.warn("Near singularity in coefficient matrix (R's warning).", RuntimeWarning, stacklevel=3)


def _penalty(bp: FdPar, mode: str) -> NDArray[np.float64]:
    """The fd response's penalty: the fdPar's ``penmat`` if it has one (R's fRegress.fd; the scalar
    fRegress.double always calls eval.penalty)."""
    return bp.penalty(mode)


def _blocks(betas: Sequence[FdPar]) -> list[slice]:
    out, start = [], 0
    for bp in betas:
        out.append(slice(start, start + bp.basis.n_basis))
        start += bp.basis.n_basis
    return out


def _grid(basis: Basis, n: int) -> NDArray[np.float64]:
    lo, hi = fa.rangeval(basis)
    return np.linspace(lo, hi, n)


def _smooth(t: NDArray, y: NDArray, basis: Basis, mode: str) -> FDataBasis:
    return smooth_basis(t, y, basis, inprod=mode).fd


def _stderr_fd(bvarj: NDArray, basis: Basis, t: NDArray, mode: str, work: Work) -> FDataBasis:
    phi = work.basis_matrix(basis, t)
    se = np.sqrt(np.einsum("ta,ab,tb->t", phi, bvarj, phi))
    return _smooth(t, se, basis, mode)


# ----------------------------------------------------------------------------- fRegress


@r_names(y2cMap="y2cmap", SigmaE="sigmae")
def fregress(
    y: FDataBasis | ArrayLike,
    xfdlist: Sequence[FDataBasis | ArrayLike] | FDataBasis,
    betalist: Sequence[FdPar | Basis | FDataBasis] | FdPar,
    wt: ArrayLike | None = None,
    y2cmap: ArrayLike | None = None,
    sigmae: ArrayLike | None = None,
    inprod: str = "exact",
) -> FRegress:
    """R's ``fRegress``: a functional or scalar response on functional and scalar covariates.

    The model is ``y_i(t) = sum_j x_ij(t) beta_j(t) + e_i(t)`` for an fd response (a
    scalar covariate is a constant function), or ``y_i = sum_j integral x_ij(t) beta_j(t) dt
    + e_i`` for a scalar response; each ``beta_j`` lives on its fdPar's basis, with
    roughness penalty ``lambda_j integral (L_j beta_j)^2``. The coefficients solve the
    penalised (weighted) least-squares normal equations ``Cmat b = Dmat`` (R: Cholesky).

    Parameters
    ----------
    y : FDataBasis or array_like
        N response curves, or N numbers.
    xfdlist : list of FDataBasis or array_like
        The covariates: N curves each, or N numbers (``np.ones(N)`` is the intercept).
    betalist : list of FdPar (or Basis)
        One fdPar per covariate: basis, roughness operator and lambda of its coefficient.
    wt : array_like, optional
        Non-negative weights of the observations (default all 1).
    y2cmap, sigmae : array_like, optional
        R's ``y2cMap`` (map from the response's data to its coefficients, from
        :func:`smooth_basis`) and ``SigmaE`` (residual covariance of those data); with both,
        the standard errors ``betastderrlist`` are computed (as R's fRegress does).
    inprod : {"exact", "r"}
        ``"r"`` reproduces R fda 6.3.0's numerical integrals and fd products.

    Returns
    -------
    FRegress

    Examples
    --------
    >>> from skfda.representation.basis import ConstantBasis, FourierBasis
    >>> from mocapfda.rfda import fdpar
    >>> t = np.linspace(0, 1, 41)
    >>> grp = np.repeat([0.0, 1.0], 5)
    >>> curves = np.sin(2 * np.pi * t)[:, None] + 2 * np.cos(2 * np.pi * t)[:, None] * grp
    >>> yfd = smooth_basis(t, curves, FourierBasis((0, 1), 5)).fd
    >>> fit = fregress(yfd, [np.ones(10), grp], [fdpar(FourierBasis((0, 1), 5))] * 2)
    >>> np.round(fit.betaestlist[1](np.array([0.0, 0.5])).ravel(), 6) + 0.0  # 2 cos(2 pi t)
    array([ 2., -2.])
    """
    mode = check_mode(inprod)
    yobj, xs, betas, w = _arg_check(y, xfdlist, betalist, wt)
    # one store for the call: the pairs of covariates share product bases, the betas often one fdPar
    work = Work()
    if isinstance(yobj, FDataBasis):
        return _fregress_fd(yobj, xs, betas, w, y2cmap, sigmae, mode, work)
    return _fregress_scalar(yobj, xs, betas, w, y2cmap, sigmae, mode, work)


def _solve_chol(cmat: NDArray[np.float64]) -> NDArray[np.float64]:
    """R's ``Lmat = chol(Cmat); Lmatinv = solve(Lmat); Cmatinv = Lmatinv %*% t(Lmatinv)``."""
    lmat = scipy.linalg.cholesky(cmat, lower=False)
    linv = scipy.linalg.solve_triangular(lmat, np.eye(lmat.shape[0]), lower=False)
    return linv @ linv.T


def _weight_fd(xj: FDataBasis, other: FDataBasis, w: NDArray, wtconst: bool, work: Work) -> FDataBasis:
    """R's ``sum(xfdj * other)`` (weights folded into xfdj when they vary)."""
    left = xj if wtconst else fa.scale(xj, w)
    return fa.total(fa.times(left, other, work))


def _exact_weight(xj: FDataBasis, other: FDataBasis, w: NDArray, work: Work):  # noqa: ANN202 - a closure
    """``t -> sum_i w_i x_ij(t) other_i(t)`` without projecting the products."""
    cj, co = fa.coefs(xj), fa.coefs(other)

    def f(t: NDArray) -> NDArray:
        return ((work.basis_matrix(xj.basis, t) @ cj) * (work.basis_matrix(other.basis, t) @ co)) @ w

    return f


@dataclass(frozen=True)
class _FdNormal:
    """The fd response's ``Cmat`` (penalised, symmetrised) and its inverse: they depend on the
    covariates, the coefficients' fdPar and the weights, not on the response (``fperm_fd`` reuses them)."""

    blocks: list[slice]
    cmat: NDArray[np.float64]
    cinv: NDArray[np.float64]


def _fd_normal(xs: list[FDataBasis], betas: list[FdPar], w: NDArray, mode: str, work: Work) -> _FdNormal:
    """R's fRegress.fd loop over the pairs of covariates, then ``eigchk`` and ``chol``."""
    n = xs[0].n_samples
    wtconst = bool(np.var(w) == 0)
    # every coefficient is estimated: an FdPar has no estimate flag (R's estimate=FALSE is not ported here)
    blocks = _blocks(betas)
    ncoef = sum(bp.basis.n_basis for bp in betas)
    cmat = np.zeros((ncoef, ncoef))
    wn = w if not wtconst else np.ones(n)
    for j, bpj in enumerate(betas):
        bj = bpj.basis
        for k in range(j + 1):
            bk = betas[k].basis
            if mode == "r":
                cjk = fa.weighted_inprod(bj, bk, _weight_fd(xs[j], xs[k], w, wtconst, work), "r")
            else:
                g = _exact_weight(xs[j], xs[k], wn, work)
                cjk = fa.weighted_inprod(bj, bk, g, "exact", [xs[j].basis, xs[k].basis], work)
            cmat[blocks[j], blocks[k]] = cjk
            cmat[blocks[k], blocks[j]] = cjk.T
        if bpj.lambda_ > 0:
            cmat[blocks[j], blocks[j]] += bpj.lambda_ * work.fdpar_penalty(bpj, mode)
    cmat = (cmat + cmat.T) / 2
    _eigchk(cmat)
    return _FdNormal(blocks, cmat, _solve_chol(cmat))


def _fregress_fd(
    yfd: FDataBasis,
    xs: list[FDataBasis],
    betas: list[FdPar],
    w: NDArray,
    y2cmap: ArrayLike | None,
    sigmae: ArrayLike | None,
    mode: str,
    work: Work | None = None,
    normal: _FdNormal | None = None,
    fitted: bool = True,
) -> FRegress:
    """R's fRegress.fd. ``work``: the call's store of basis-only quantities (a fresh one if None);
    ``normal``: ``Cmat`` of these covariates, betas and weights, already formed (``fperm_fd``);
    ``fitted=False`` leaves out the fitted curves (``yhatfdobj`` is then None; ``fregress_cv``
    uses the coefficients only)."""
    work = Work() if work is None else work
    n = yfd.n_samples
    ybasis = yfd.basis
    lo, hi = fa.rangeval(ybasis)
    wtconst = bool(np.var(w) == 0)
    onesfd = FDataBasis(ConstantBasis((lo, hi)), [[1.0]])
    nrm = _fd_normal(xs, betas, w, mode, work) if normal is None else normal
    blocks, cmat, cinv = nrm.blocks, nrm.cmat, nrm.cinv
    dmat = np.zeros(cmat.shape[0])
    wn = w if not wtconst else np.ones(n)
    for j, bpj in enumerate(betas):
        bj = bpj.basis
        if mode == "r":
            dmat[blocks[j]] = fa.weighted_inprod(bj, onesfd, _weight_fd(xs[j], yfd, w, wtconst, work), "r")[:, 0]
        else:
            f = _exact_weight(xs[j], yfd, wn, work)
            dmat[blocks[j]] = fa.weighted_inprod(bj, onesfd, f, "exact", [xs[j].basis, ybasis], work)[:, 0]
    bcoef = cinv @ dmat
    betaest = [FDataBasis(bp.basis, bcoef[s][None, :]) for bp, s in zip(betas, blocks)]
    yhatfd: Any = None
    tfine = np.linspace(lo, hi, max(501, 10 * ybasis.n_basis + 1))
    if fitted:
        yhat = np.zeros((tfine.size, n))
        for j in range(len(xs)):
            yhat += fa.values(xs[j], tfine, work) * fa.values(betaest[j], tfine, work)
        yhatfd = _smooth(tfine, yhat, ybasis, mode)
    stderr: list[FDataBasis] | None = None
    bvar = c2b = None
    y2c = sig = None
    if y2cmap is not None and sigmae is not None:
        y2c, sig = _check_y2c(y2cmap, sigmae, ybasis.n_basis)
        bprod = _basisprod(tfine, ybasis, xs, betas, work)
        c2b = np.linalg.solve(cmat, bprod)
        bvar = c2b @ np.kron(y2c @ sig @ y2c.T, np.eye(n)) @ c2b.T
        stderr = [_stderr_fd(bvar[s, s], betas[j].basis, tfine, mode, work) for j, s in enumerate(_blocks(betas))]
    return FRegress(
        yfdobj=yfd,
        xfdlist=xs,
        betalist=list(betas),
        betaestlist=betaest,
        yhatfdobj=yhatfd,
        Cmat=cmat,
        Dmat=dmat,
        Cmatinv=cinv,
        wt=w,
        y2cMap=y2c,
        SigmaE=sig,
        betastderrlist=stderr,
        bvar=bvar,
        c2bMap=c2b,
        inprod=mode,
    )


def _check_y2c(y2cmap: ArrayLike, sigmae: ArrayLike, ynbasis: int | None) -> tuple[NDArray, NDArray]:
    y2c = real_array(y2cmap, "y2cmap", what="a numeric matrix (R's y2cMap)")
    sig = real_array(sigmae, "sigmae", what="a numeric matrix (R's SigmaE)")
    if y2c.ndim == 1:
        y2c = y2c[None, :]
    if sig.ndim != 2 or sig.shape[0] != sig.shape[1]:
        raise ValueError(f"sigmae must be a square covariance matrix; got shape {sig.shape}")
    if y2c.ndim != 2 or y2c.shape[1] != sig.shape[0] or (ynbasis is not None and y2c.shape[0] != ynbasis):
        raise ValueError(
            f"y2cmap has shape {y2c.shape} but must be ({ynbasis or 'nbasis'}, {sig.shape[0]}): rows the "
            "response basis, columns the points of sigmae (R: 'Dimensions of Y2CMAP not correct.')"
        )
    return y2c, sig


def _basisprod(t: NDArray, ybasis: Basis, xs: list[FDataBasis], betas: list[FdPar], work: Work) -> NDArray:
    """R's ``basisprodmat``: Riemann sums (step ``deltat``) of beta basis x y basis x covariate."""
    n = xs[0].n_samples
    ymat = work.basis_matrix(ybasis, t)
    delta = t[1] - t[0]
    rows = []
    for x, bp in zip(xs, betas):
        bmat = work.basis_matrix(bp.basis, t)
        rows.append(delta * np.einsum("ta,tk,ti->aki", bmat, ymat, fa.values(x, t, work)).reshape(bmat.shape[1], -1))
    out = np.vstack(rows)
    assert out.shape[1] == ybasis.n_basis * n
    return out


def _fregress_scalar(
    yvec: NDArray,
    xs: list[FDataBasis],
    betas: list[FdPar],
    w: NDArray,
    y2cmap: ArrayLike | None,
    sigmae: ArrayLike | None,
    mode: str,
    work: Work | None = None,
) -> FRegress:
    """R's fRegress.double. ``work``: the call's store of basis-only quantities (a fresh one if None)."""
    work = Work() if work is None else work
    n = yvec.size
    zcols, rblocks = [], []
    for x, bp in zip(xs, betas):
        zcols.append(fa.coefs(x).T @ work.inprod(x.basis, bp.basis, mode))
        if bp.lambda_ > 0:
            rblocks.append(bp.lambda_ * work.eval_penalty(bp.basis, bp.lfd, mode))
        else:
            rblocks.append(np.zeros((bp.basis.n_basis,) * 2))
    zmat = np.hstack(zcols)
    rmat = scipy.linalg.block_diag(*rblocks)
    ymat = yvec[:, None]
    if np.any(w != 1):
        rt = np.sqrt(w)[:, None]
        cmat = (zmat * rt).T @ (zmat * rt) + rmat
        dmat = (zmat * rt).T @ (ymat * rt)
    else:
        cmat = zmat.T @ zmat + rmat
        dmat = zmat.T @ ymat
    _eigchk(cmat)
    cinv = np.linalg.inv(cmat)
    bcoef = cinv @ dmat
    hat = np.einsum("ia,ab,ib->i", zmat, cinv, zmat)
    blocks = _blocks(betas)
    betaest = [FDataBasis(bp.basis, bcoef[s, 0][None, :]) for bp, s in zip(betas, blocks)]
    yhat = np.zeros((n, 1))
    for x, b in zip(xs, betaest):
        tf = _grid(x.basis, max(501, 10 * x.basis.n_basis + 1))
        xm, bm = fa.values(x, tf, work), fa.values(b, tf, work)
        # R's trapezoid rule: Riemann sum minus half the end points
        yhat += (tf[1] - tf[0]) * (xm.T @ bm - 0.5 * (np.outer(xm[0], bm[0]) + np.outer(xm[-1], bm[-1])))
    res = ymat - yhat
    ocv = float(np.sum(res**2 / (1 - hat[:, None]) ** 2))
    gcv = float(np.sum(res**2) / np.sum(1 - hat) ** 2)
    stderr: list[FDataBasis] | None = None
    bvar = c2b = None
    y2c = sig = None
    if y2cmap is not None and sigmae is not None:
        y2c, sig = _check_y2c(y2cmap, sigmae, None)
        if sig.shape[0] != n:
            raise ValueError(f"sigmae must be ({n}, {n}) for a scalar response of {n} values; got {sig.shape}")
        c2b = cinv @ zmat.T
        bvar = c2b @ sig @ c2b.T
        stderr = []
        for bp, s in zip(betas, blocks):
            tf = _grid(bp.basis, max(501, 10 * bp.basis.n_basis + 1))
            stderr.append(_stderr_fd(bvar[s, s], bp.basis, tf, mode, work))
    return FRegress(
        yfdobj=yvec,
        xfdlist=xs,
        betalist=list(betas),
        betaestlist=betaest,
        yhatfdobj=yhat,
        Cmat=cmat,
        Dmat=dmat,
        Cmatinv=cinv,
        wt=w,
        df=float(hat.sum()),
        GCV=gcv,
        OCV=ocv,
        y2cMap=y2c,
        SigmaE=sig,
        betastderrlist=stderr,
        bvar=bvar,
        c2bMap=c2b,
        inprod=mode,
    )


# ----------------------------------------------------------------------------- fRegress.stderr


@r_names(y="fit", y2cMap="y2cmap", SigmaE="sigmae")
def fregress_stderr(fit: FRegress, y2cmap: ArrayLike, sigmae: ArrayLike) -> FRegress:
    """R's ``fRegress.stderr``: standard errors of the coefficients and of the fit.

    With ``c2bMap`` the linear map from the response's coefficients to the regression
    coefficients, ``Bvar = c2bMap (y2cMap SigmaE y2cMap' (x) I_N) c2bMap'`` (fd response; R's
    Riemann sums on ``max(501, 10 K + 1)`` points) or ``Cmatinv Z' SigmaE Z Cmatinv`` (scalar
    response). The standard-error curves are R's: pointwise ``sqrt(diag(Psi Bvar Psi'))``
    smoothed onto each coefficient's basis, on ``max(51, 10 K + 1)`` points for an fd response.

    Parameters
    ----------
    fit : FRegress
        A :func:`fregress` result.
    y2cmap : array_like
        R's ``y2cMap``: (K_y, n) for an fd response (from :func:`smooth_basis`), any
        (., N) for a scalar one (R checks only its columns).
    sigmae : array_like
        R's ``SigmaE``: (n, n) residual covariance of the data (N x N for a scalar response).

    Returns
    -------
    FRegress
        ``fit`` with ``betastderrlist``, ``YhatStderr``, ``bvar`` (R's ``Bvar``), ``y2cMap``,
        ``SigmaE`` (and ``c2bMap`` for a scalar response; R keeps the fit's for an fd one).

    Examples
    --------
    >>> from skfda.representation.basis import ConstantBasis
    >>> from mocapfda.rfda import fdpar
    >>> x = np.arange(6.0)
    >>> yv = 1.0 + 2.0 * x + np.array([0.1, -0.1, 0.2, -0.2, 0.05, -0.05])
    >>> b = [fdpar(ConstantBasis((0, 1)))] * 2
    >>> fit = fregress(yv, [np.ones(6), x], b)
    >>> se = fregress_stderr(fit, np.eye(6), 0.01 * np.eye(6))
    >>> X = np.column_stack([np.ones(6), x])  # the textbook OLS standard error
    >>> bool(np.isclose(np.sqrt(se.bvar[1, 1]), np.sqrt(0.01 * np.linalg.inv(X.T @ X)[1, 1])))
    True
    """
    if not isinstance(fit, FRegress):
        raise TypeError(f"fit must be an FRegress (the result of fregress); got {type(fit).__name__}")
    mode = fit.inprod
    xs, betas, p = fit.xfdlist, fit.betalist, len(fit.xfdlist)
    blocks = _blocks(betas)
    work = Work()  # the betas often share a basis: its values and integrals once
    if isinstance(fit.yfdobj, FDataBasis):
        yfd = fit.yfdobj
        n, ybasis = yfd.n_samples, yfd.basis
        tinteg = _grid(ybasis, max(501, 10 * ybasis.n_basis + 1))
        bprod = _basisprod(tinteg, ybasis, xs, betas, work)
        y2c, sig = _check_y2c(y2cmap, sigmae, ybasis.n_basis)
        c2b = fit.Cmatinv @ bprod
        bvar = c2b @ np.kron(y2c @ sig @ y2c.T, np.eye(n)) @ c2b.T
        tplot = _grid(ybasis, max(51, 10 * ybasis.n_basis + 1))
        stderr = [_stderr_fd(bvar[blocks[j], blocks[j]], betas[j].basis, tplot, mode, work) for j in range(p)]
        # the fit's variance at each plotting point: M(t) = [x_j(t) psi_j(t)'] stacked over j
        m = np.concatenate(
            [
                fa.values(xs[j], tplot, work)[:, :, None] * work.basis_matrix(betas[j].basis, tplot)[:, None, :]
                for j in range(p)
            ],
            axis=2,
        )
        yhatse = np.sqrt(np.einsum("tia,ab,tib->ti", m, bvar, m))
        c2b_out = fit.c2bMap  # R returns the fit's own c2bMap here (its local one is C2BMap)
    else:
        n = fit.yfdobj.shape[0]
        zmat = np.hstack([fa.coefs(x).T @ work.inprod(x.basis, bp.basis, mode) for x, bp in zip(xs, betas)])
        y2c, sig = _check_y2c(y2cmap, sigmae, None)
        if sig.shape != (n, n):
            raise ValueError(f"sigmae must be ({n}, {n}) for a scalar response of {n} values; got {sig.shape}")
        c2b = fit.Cmatinv @ zmat.T
        bvar = c2b @ sig @ c2b.T
        stderr = []
        for j, bp in enumerate(betas):
            tf = _grid(bp.basis, max(501, 10 * bp.basis.n_basis + 1))
            stderr.append(_stderr_fd(bvar[blocks[j], blocks[j]], bp.basis, tf, mode, work))
        b2y = np.hstack([_ip(x, bp.basis, inprod=mode) for x, bp in zip(xs, betas)])
        yhatse = np.sqrt(np.einsum("ia,ab,ib->i", b2y, bvar, b2y))[:, None]
        c2b_out = c2b
    return dataclasses.replace(
        fit, y2cMap=y2c, SigmaE=sig, betastderrlist=stderr, YhatStderr=yhatse, bvar=bvar, c2bMap=c2b_out
    )


# ----------------------------------------------------------------------------- fRegress.CV


@dataclass(frozen=True)
class FRegressCV(_RList):
    """What R's ``fRegress.CV`` returns.

    Attributes
    ----------
    SSE_CV : float
        R's ``SSE.CV``: the sum over left-out observations of the squared prediction error
        (``integral e_i(t)^2 dt`` for an fd response).
    errfd_cv : FDataBasis or ndarray
        R's ``errfd.cv``: the prediction errors (curves, or an (N,) vector with NaN where an
        observation was not left out).
    """

    SSE_CV: float
    errfd_cv: FDataBasis | NDArray[np.float64]

    def __getitem__(self, name: str) -> Any:
        return super().__getitem__(name.replace(".", "_"))


@r_names(CVobs="cvobs")
def fregress_cv(
    y: FDataBasis | ArrayLike,
    xfdlist: Sequence[FDataBasis | ArrayLike] | FDataBasis,
    betalist: Sequence[FdPar | Basis | FDataBasis] | FdPar,
    wt: ArrayLike | None = None,
    cvobs: ArrayLike | None = None,
    inprod: str = "exact",
) -> FRegressCV:
    """R's ``fRegress.CV``: leave-one-out prediction error of :func:`fregress`.

    Parameters
    ----------
    y, xfdlist, betalist, wt, inprod
        As :func:`fregress`.
    cvobs : array_like of int, optional
        R's ``CVobs`` (accepted by that name too): **0-based** indices of the observations to leave out in turn (R's ``CVobs``,
        1-based there); default all.

    Returns
    -------
    FRegressCV

    Notes
    -----
    For a scalar response the prediction of observation ``i`` is R's trapezoid rule on
    ``max(501, 10 K + 1)`` points of each coefficient's range; R evaluates the covariate
    there too, so a scalar covariate (a constant on ``[0, 1]``) needs its coefficient's
    basis on ``[0, 1]`` as well -- R returns NA otherwise, and this function raises.
    For an fd response the prediction ``sum_k x_ik beta_k`` and the error ``y_i - yhat_i``
    use R's fd arithmetic in ``"r"`` mode (products and sums projected on R's product bases, with
    R's small ridge); in ``"exact"`` mode the error is formed point by point and projected once, by
    least squares, on R's product basis of the response's and the coefficients' bases.

    Examples
    --------
    >>> from skfda.representation.basis import ConstantBasis
    >>> from mocapfda.rfda import fdpar
    >>> x = np.arange(8.0)
    >>> yv = 1.0 + 2.0 * x + np.array([0.1, -0.1, 0.2, -0.2, 0.05, -0.05, 0.1, 0.0])
    >>> cv = fregress_cv(yv, [np.ones(8), x], [fdpar(ConstantBasis((0, 1)))] * 2)
    >>> X = np.column_stack([np.ones(8), x])  # the PRESS statistic of ordinary least squares
    >>> H = X @ np.linalg.solve(X.T @ X, X.T)
    >>> bool(np.isclose(cv.SSE_CV, np.sum(((yv - H @ yv) / (1 - np.diag(H))) ** 2)))
    True
    """
    mode = check_mode(inprod)
    yobj, xs, betas, w = _arg_check(y, xfdlist, betalist, wt)
    n = xs[0].n_samples
    if cvobs is None:
        obs = np.arange(n)
    else:
        obs = np.asarray(cvobs)
        if obs.dtype.kind not in "iu" or obs.ndim != 1 or obs.size == 0 or obs.min() < 0 or obs.max() >= n:
            raise ValueError(f"cvobs must be a non-empty vector of 0-based indices in [0, {n - 1}]")
    # Small matrices (tens of basis functions): BLAS's threads cost more than they bring on a shared
    # machine (a 65 x 65 solve of 34 curves: 33 ms of CPU with 2 threads, 0.3 ms with one, here).
    with blas_single_threaded():
        return _fregress_cv(yobj, xs, betas, w, obs, mode)


def _fregress_cv(
    yobj: FDataBasis | NDArray[np.float64],
    xs: list[FDataBasis],
    betas: list[FdPar],
    w: NDArray[np.float64],
    obs: NDArray[np.intp],
    mode: str,
) -> FRegressCV:
    n = xs[0].n_samples
    # The refits differ in their observations only: the bases' values, integrals, penalties and
    # projections are taken once for all of them (see _fregress_work).
    work = Work()
    if not isinstance(yobj, FDataBasis):
        yv = np.asarray(yobj, dtype=float)
        err = np.full(n, np.nan)
        for i in obs:
            keep = np.arange(n) != i
            xi = [FDataBasis(x.basis, np.asarray(x.coefficients)[keep]) for x in xs]
            fit = _fregress_scalar(yv[keep], xi, betas, w[keep], None, None, mode, work)
            yhat = 0.0
            for x, b in zip(xs, fit.betaestlist):
                tf = _grid(b.basis, max(501, 10 * b.basis.n_basis + 1))
                lo, hi = fa.rangeval(x.basis)
                if tf[0] < lo - 1e-10 or tf[-1] > hi + 1e-10:
                    raise ValueError(
                        f"a coefficient's basis range {fa.rangeval(b.basis)} is not its covariate's {(lo, hi)}: "
                        "R's fRegress.CV evaluates the covariate there and returns NA; give a scalar covariate's "
                        "coefficient a basis on [0, 1]"
                    )
                xv = fa.values(FDataBasis(x.basis, np.asarray(x.coefficients)[[i]]), tf, work)[:, 0]
                bv = fa.values(b, tf, work)[:, 0]
                yhat += (tf[1] - tf[0]) * (np.sum(xv * bv) - 0.5 * (xv[0] * bv[0] + xv[-1] * bv[-1]))
            err[i] = yv[i] - yhat
        return FRegressCV(SSE_CV=float(np.nansum(err[obs] ** 2)), errfd_cv=err)
    errs: list[FDataBasis] = []
    sse = 0.0
    for i in obs:
        keep = np.arange(n) != i
        yi = FDataBasis(yobj.basis, np.asarray(yobj.coefficients)[keep])
        xi = [FDataBasis(x.basis, np.asarray(x.coefficients)[keep]) for x in xs]
        # the fitted curves are not needed here: only the coefficients predict the left-out one
        fit = _fregress_fd(yi, xi, betas, w[keep], None, None, mode, work, fitted=False)
        one = [FDataBasis(x.basis, np.asarray(x.coefficients)[[i]]) for x in xs]
        y_i = FDataBasis(yobj.basis, np.asarray(yobj.coefficients)[[i]])
        if mode == "r":
            yhat_i = fa.times(one[0], fit.betaestlist[0], work)
            for x, b in zip(one[1:], fit.betaestlist[1:]):
                yhat_i = fa.plus(yhat_i, fa.times(x, b, work), work)
            e = fa.minus(y_i, yhat_i, work)
            sse += float(_ip(e, e, inprod="r")[0, 0])
        else:
            e = _exact_error(y_i, one, fit.betaestlist, work)
            sse += float(_ip(e, e, inprod="exact")[0, 0])
        errs.append(e)
    if len({(type(e.basis), e.basis.n_basis) for e in errs}) != 1:
        raise RuntimeError("the cross-validation errors came out on different bases")  # cannot happen: same formula
    errfd = FDataBasis(errs[0].basis, np.vstack([np.asarray(e.coefficients) for e in errs]))
    return FRegressCV(SSE_CV=sse, errfd_cv=errfd)


def _exact_error(y_i: FDataBasis, xs: list[FDataBasis], betas: list[FDataBasis], work: Work) -> FDataBasis:
    """``y_i - sum_k x_ik beta_k`` on y's basis, by least squares on a fine grid (exact mode)."""
    lo, hi = fa.rangeval(y_i.basis)
    nb = max([y_i.basis.n_basis] + [b.basis.n_basis for b in betas])
    t = np.linspace(lo, hi, max(501, 20 * nb + 1))
    v = fa.values(y_i, t, work)
    for x, b in zip(xs, betas):
        v = v - fa.values(x, t, work) * fa.values(b, t, work)
    basis = y_i.basis
    for b in betas:  # the error lives on the sum of the bases: take R's product basis of them
        basis = fa.product_basis(basis, b.basis) if not fa.same_basis(basis, b.basis) else basis
    return fa.fd_of(basis, fa.project(v, t, basis, work=work))


# ----------------------------------------------------------------------------- linmod


@dataclass(frozen=True)
class BifdPar:
    """R's ``bifdPar``: a bivariate coefficient with roughness penalties in ``s`` and ``t``."""

    bifd: Bifd
    lfds: Any
    lfdt: Any
    lambdas: float
    lambdat: float


def bifdpar(bifd: Bifd, lfds: Any = 2, lfdt: Any = 2, lambdas: float = 0.0, lambdat: float = 0.0) -> BifdPar:
    """R's ``bifdPar(bifdobj, Lfdobjs, Lfdobjt, lambdas, lambdat)``.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> b = FourierBasis((0, 1), 3)
    >>> bifdpar(Bifd(np.zeros((3, 3)), b, b), lambdas=1e-2).lambdas
    0.01
    """
    if not isinstance(bifd, Bifd):
        raise TypeError(f"bifd must be a Bifd; got {type(bifd).__name__}")
    lams = []
    for name, v in (("lambdas", lambdas), ("lambdat", lambdat)):
        try:
            lam = float(v)
        except (TypeError, ValueError):
            raise TypeError(f"{name} must be a number; got {type(v).__name__}") from None
        if not np.isfinite(lam) or lam < 0:
            raise ValueError(f"{name} must be a finite number >= 0; got {v!r}")
        lams.append(lam)
    return BifdPar(bifd, as_lfd(lfds, "lfds"), as_lfd(lfdt, "lfdt"), lams[0], lams[1])


@dataclass(frozen=True)
class Linmod(_RList):
    """What R's ``linmod`` returns: ``beta0estfd``, ``beta1estbifd``, ``yhatfdobj``."""

    beta0estfd: FDataBasis
    beta1estbifd: Bifd
    yhatfdobj: FDataBasis


@r_names(betaList="betalist")
def linmod(
    xfdobj: FDataBasis,
    yfdobj: FDataBasis,
    betalist: Sequence[FdPar | BifdPar],
    wtvec: ArrayLike | None = None,
    inprod: str = "exact",
) -> Linmod:
    """R's ``linmod``: ``y_i(t) = alpha(t) + integral x_i(s) beta(s, t) ds + e_i(t)``.

    Parameters
    ----------
    xfdobj, yfdobj : FDataBasis
        N covariate and N response curves.
    betalist : [FdPar, BifdPar]
        R's ``betaList``: the intercept's fdPar and the bivariate coefficient's
        :func:`bifdpar` (its ``bifd`` gives the s and t bases).
    wtvec : array_like, optional
        Positive weights of the curves. R fda 6.3.0's linmod fails with any ``wtvec``
        ("requires numeric/complex matrix/vector arguments": its ``wtcheck`` returns a list),
        and its formula counts the curves unweighted in the intercept block; here the weighted
        least-squares criterion is used throughout (integer weights = repeated curves).
    inprod : {"exact", "r"}
        ``"r"`` reproduces R fda 6.3.0's numerical integrals.

    Returns
    -------
    Linmod

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> from mocapfda.rfda import fdpar
    >>> b = FourierBasis((0, 1), 3)
    >>> rng = np.random.default_rng(0)
    >>> x = FDataBasis(b, rng.normal(size=(20, 3)))
    >>> y = FDataBasis(b, np.tile([1.0, 0.0, 0.0], (20, 1)))  # y = 1: beta = 0, alpha = 1
    >>> fit = linmod(x, y, [fdpar(b), bifdpar(Bifd(np.zeros((3, 3)), b, b))])
    >>> bool(np.allclose(fit.beta1estbifd.coefs, 0, atol=1e-10))
    True
    """
    mode = check_mode(inprod)
    xfd, yfd = _check_fd(xfdobj, "xfdobj"), _check_fd(yfdobj, "yfdobj")
    n = xfd.n_samples
    if yfd.n_samples != n:
        raise ValueError(f"xfdobj has {n} curves but yfdobj has {yfd.n_samples}; give one response per covariate")
    if not isinstance(betalist, (list, tuple)) or len(betalist) != 2:
        raise TypeError("betalist must be [FdPar of the intercept, BifdPar of beta(s, t)] (R: 'not of length 2')")
    apar, bpar = betalist
    if not isinstance(apar, FdPar):
        raise TypeError(f"betalist[0] must be an FdPar; got {type(apar).__name__}")
    if not isinstance(bpar, BifdPar):
        raise TypeError(f"betalist[1] must be a BifdPar (see bifdpar); got {type(bpar).__name__}")
    ybasis, xbasis = yfd.basis, xfd.basis
    abasis, sbasis, tbasis = apar.basis, bpar.bifd.sbasis, bpar.bifd.tbasis
    for what, b, ref in (("the intercept", abasis, ybasis), ("beta's s", sbasis, xbasis), ("beta's t", tbasis, ybasis)):
        if fa.rangeval(b) != fa.rangeval(ref):
            raise ValueError(f"{what} basis has range {fa.rangeval(b)}, not its data's {fa.rangeval(ref)}")
    w = None
    if wtvec is not None:
        w = real_array(wtvec, "wtvec", what="a numeric vector of weights").ravel()
        if w.size != n or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"wtvec must hold {n} finite positive weights")
    ycoef, xcoef = fa.coefs(yfd), fa.coefs(xfd)
    fmat = ycoef.T @ _ip(ybasis, abasis, inprod=mode)
    gmat = ycoef.T @ _ip(ybasis, tbasis, inprod=mode)
    hmat = xcoef.T @ _ip(xbasis, sbasis, inprod=mode)
    if w is None:
        hh, hg, h1, f1 = hmat.T @ hmat, hmat.T @ gmat, hmat.sum(axis=0)[:, None], fmat.sum(axis=0)[:, None]
    else:
        hh, hg = hmat.T @ (w[:, None] * hmat), hmat.T @ (w[:, None] * gmat)
        h1, f1 = hmat.T @ w[:, None], fmat.T @ w[:, None]
    att = _ip(abasis, abasis, inprod=mode)
    bta = _ip(tbasis, abasis, inprod=mode)
    bss = _ip(sbasis, sbasis, inprod=mode)
    btt = _ip(tbasis, tbasis, inprod=mode)
    na, ns, nt = abasis.n_basis, sbasis.n_basis, tbasis.n_basis
    nb = ns * nt
    cmat = np.zeros((na + nb, na + nb))
    dmat = np.zeros(na + nb)
    # R writes ncurves here even with weights, which makes Cmat indefinite; R's linmod cannot run with
    # weights at all (wtcheck returns a list), so the consistent weighted sum is used: sum(w) = N unweighted
    cmat[:na, :na] = (n if w is None else float(w.sum())) * att
    if apar.lambda_ > 0:
        cmat[:na, :na] += apar.lambda_ * eval_penalty(abasis, apar.lfd, inprod=mode)
    cmat[:na, na:] = np.kron(h1, bta).T
    cmat[na:, :na] = cmat[:na, na:].T
    cmat[na:, na:] = np.kron(hh, btt)
    if bpar.lambdas > 0:
        cmat[na:, na:] += bpar.lambdas * np.kron(eval_penalty(sbasis, bpar.lfds, inprod=mode), btt)
    if bpar.lambdat > 0:
        cmat[na:, na:] += bpar.lambdat * np.kron(bss, eval_penalty(tbasis, bpar.lfdt, inprod=mode))
    dmat[:na] = f1[:, 0]
    dmat[na:] = hg.T.ravel(order="F")  # R's matrix(t(HGCP), betan, 1): column-major
    cmat = (cmat + cmat.T) / 2
    try:
        coef = scipy.linalg.cho_solve(scipy.linalg.cho_factor(cmat), dmat)  # R's symsolve
    except np.linalg.LinAlgError:
        raise ValueError(
            "linmod's coefficient matrix is not positive definite: use fewer basis functions or lambda > 0"
        ) from None
    alpha = FDataBasis(abasis, coef[:na][None, :])
    bcoef = coef[na:].reshape(nt, ns, order="F")  # R's matrix(coefvec, betatnbasis, betasnbasis)
    beta = Bifd(bcoef.T, sbasis, tbasis)
    xbeta = fa.fd_of(tbasis, bcoef @ hmat.T)
    tfine = _grid(ybasis, max(201, 10 * ybasis.n_basis + 1))
    yhat = fa.values(alpha, tfine) @ np.ones((1, n)) + fa.values(xbeta, tfine)
    return Linmod(beta0estfd=alpha, beta1estbifd=beta, yhatfdobj=_smooth(tfine, yhat, ybasis, mode))
