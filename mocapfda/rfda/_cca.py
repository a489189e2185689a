"""R fda 6.3.0's ``cca.fd`` and ``varmx.cca.fd``: functional canonical correlation analysis."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from ._bases import domain_of
from ._fdops import center_fd, eval_fd, eval_penalty
from ._fdpar import FdPar, as_fdpar, fdpar
from ._layout import coefs_to_r, fd_from_r, split_basis
from ._monsmooth import no_penmat
from ._pca import _varimax

__all__ = ["CcaFd", "cca_fd", "varmx_cca_fd"]


@dataclass(frozen=True)
class CcaFd:
    """R's ``cca.fd`` list.

    Attributes
    ----------
    ccawtfd1, ccawtfd2 : FDataBasis
        Canonical weight functions of each set (``ncan`` curves), coefficients of unit length.
    ccacorr : ndarray
        All canonical correlations, largest first (R keeps them all).
    ccavar1, ccavar2 : ndarray, shape (ncurves, ncan)
        Canonical variate scores.
    rotation : ndarray or None
        The varimax rotation (only after :func:`varmx_cca_fd`).
    """

    ccawtfd1: FDataBasis
    ccawtfd2: FDataBasis
    ccacorr: NDArray[np.float64]
    ccavar1: NDArray[np.float64]
    ccavar2: NDArray[np.float64]
    rotation: NDArray[np.float64] | None = None


def _univariate(fd: object, name: str) -> tuple[Basis, NDArray[np.float64]]:
    if not isinstance(fd, FDataBasis):
        raise TypeError(f"{name} must be an FDataBasis (R: 'Argument {name.upper()} not a functional data object')")
    basis, nvar = split_basis(fd)
    if nvar != 1 or isinstance(fd.basis, VectorValuedBasis):
        raise ValueError(f"{name} has several variables; cca_fd takes one variable per set (R's rule)")
    return basis, coefs_to_r(fd)


def _geigen(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """R's ``geigen``: singular values and vectors of ``B^-1/2 A C^-1/2`` through Cholesky factors."""
    for mat, label in ((b, "the first set's"), (c, "the second set's")):
        if np.max(np.abs(mat - mat.T)) / np.max(np.abs(mat)) > 1e-10:
            raise ValueError(f"{label} penalised variance matrix is not symmetric")
    b, c = (b + b.T) / 2, (c + c.T) / 2
    try:
        bfac, cfac = scipy.linalg.cholesky(b), scipy.linalg.cholesky(c)
    except np.linalg.LinAlgError:
        raise ValueError(
            "a penalised variance matrix is not positive definite: more basis functions than curves "
            "need lambda > 0 in ccafdpar1/ccafdpar2 (R's default is 1e-10 with D^2)"
        ) from None
    binv, cinv = scipy.linalg.inv(bfac), scipy.linalg.inv(cfac)
    d = binv.T @ a @ cinv
    if b.shape[0] >= c.shape[0]:
        u, s, vt = np.linalg.svd(d, full_matrices=False)
        return s, binv @ u, cinv @ vt.T
    u, s, vt = np.linalg.svd(d.T, full_matrices=False)
    return s, binv @ vt.T, cinv @ u


def cca_fd(
    fdobj1: FDataBasis,
    fdobj2: FDataBasis | None = None,
    ncan: int = 2,
    ccafdpar1: FdPar | Basis | FDataBasis | None = None,
    ccafdpar2: FdPar | Basis | FDataBasis | None = None,
    centerfns: bool = True,
    inprod: str = "exact",
) -> CcaFd:
    """R's ``cca.fd``: canonical correlations and weight functions of two sets of curves.

    Parameters
    ----------
    fdobj1, fdobj2 : FDataBasis
        Two sets of the same curves' count, one variable each (``fdobj2``
        defaults to ``fdobj1``, as R).
    ncan : int
        Number of canonical pairs kept.
    ccafdpar1, ccafdpar2 : FdPar, optional
        Roughness penalties of the weight functions; default R's
        ``fdPar(basis1, 2, 1e-10)``, and ``ccafdpar2`` defaults to ``ccafdpar1``.
    centerfns : bool
        Centre the curves first.
    inprod : {"exact", "r"}
        How Gram and penalty matrices are integrated.

    Returns
    -------
    CcaFd
        Singular vectors carry an arbitrary sign (LAPACK's), as in R.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, fd
    >>> rng = np.random.default_rng(0)
    >>> c = rng.normal(size=(5, 30))
    >>> b = create_fourier_basis((0, 1), 5)
    >>> res = cca_fd(fd(c, b), fd(c + 0.01 * rng.normal(size=(5, 30)), b), ncan=1)
    >>> bool(res.ccacorr[0] > 0.99)
    True
    """
    basis1, _ = _univariate(fdobj1, "fdobj1")
    if fdobj2 is None:
        fdobj2 = fdobj1
    basis2, _ = _univariate(fdobj2, "fdobj2")
    if fdobj1.n_samples != fdobj2.n_samples:
        raise ValueError(
            f"fdobj1 has {fdobj1.n_samples} curves and fdobj2 {fdobj2.n_samples}; CCA pairs curve i of one "
            "set with curve i of the other (R: 'Numbers of replications are not equal')"
        )
    nrep = fdobj1.n_samples
    if nrep < 2:
        raise ValueError("CCA needs at least two curves (R: 'CCA not possible without replications')")
    if isinstance(ncan, bool) or not isinstance(ncan, (int, np.integer)) or ncan < 1:
        raise ValueError(f"ncan must be a positive integer (number of canonical pairs); got {ncan!r}")
    if ncan > min(basis1.n_basis, basis2.n_basis):
        raise ValueError(
            f"ncan = {ncan} exceeds the number of basis functions ({min(basis1.n_basis, basis2.n_basis)}); "
            "ask for fewer canonical pairs"
        )
    if not isinstance(centerfns, (bool, np.bool_)):
        raise TypeError(f"centerfns must be True or False; got {centerfns!r}")
    if centerfns:
        fdobj1, fdobj2 = center_fd(fdobj1), center_fd(fdobj2)
    coef1, coef2 = coefs_to_r(fdobj1), coefs_to_r(fdobj2)
    jx = (eval_penalty(basis1, 0, inprod=inprod) @ coef1).T
    jy = (eval_penalty(basis2, 0, inprod=inprod) @ coef2).T
    pvxx = jx.T @ jx / nrep
    pvyy = jy.T @ jy / nrep
    vxy = jx.T @ jy / nrep
    par1 = fdpar(basis1, 2, 1e-10) if ccafdpar1 is None else as_fdpar(ccafdpar1, "ccafdpar1")
    par2 = par1 if ccafdpar2 is None else as_fdpar(ccafdpar2, "ccafdpar2")
    no_penmat(par1, "cca_fd")
    no_penmat(par2, "cca_fd")
    if par1.basis.n_basis != basis1.n_basis or par2.basis.n_basis != basis2.n_basis:
        raise ValueError("ccafdpar1/ccafdpar2 must be on the bases of fdobj1/fdobj2")
    if par1.lambda_ > 0:
        pvxx = pvxx + par1.lambda_ * eval_penalty(basis1, par1.lfd, inprod=inprod)
    if par2.lambda_ > 0:
        pvyy = pvyy + par2.lambda_ * eval_penalty(basis2, par2.lfd, inprod=inprod)
    corrs, lmat, mmat = _geigen(vxy, pvxx, pvyy)
    w1 = lmat[:, :ncan] / np.sqrt(np.sum(lmat[:, :ncan] ** 2, axis=0))
    w2 = mmat[:, :ncan] / np.sqrt(np.sum(mmat[:, :ncan] ** 2, axis=0))
    return CcaFd(fd_from_r(basis1, w1), fd_from_r(basis2, w2), corrs, jx @ w1, jy @ w2)


def varmx_cca_fd(ccafd: CcaFd, nx: int = 201) -> CcaFd:
    """R's ``varmx.cca.fd``: one varimax rotation of both sets' weight functions.

    The rotation is R's ``varmx`` of the two sets' weight functions evaluated
    at ``nx`` points of the first basis's interval and stacked; the
    canonical variates are rotated with it (``ccacorr`` is kept).

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, fd
    >>> rng = np.random.default_rng(1)
    >>> b = create_fourier_basis((0, 1), 5)
    >>> res = varmx_cca_fd(cca_fd(fd(rng.normal(size=(5, 40)), b), fd(rng.normal(size=(5, 40)), b)))
    >>> res.rotation.shape
    (2, 2)
    """
    if not isinstance(ccafd, CcaFd):
        raise TypeError(f"ccafd must be the result of cca_fd (a CcaFd); got {type(ccafd).__name__}")
    if isinstance(nx, bool) or not isinstance(nx, (int, np.integer)) or nx < 2:
        raise ValueError(f"nx must be an integer >= 2 (evaluation points); got {nx!r}")
    basis1, _ = split_basis(ccafd.ccawtfd1)
    basis2, _ = split_basis(ccafd.ccawtfd2)
    lo, hi = domain_of(basis1)
    x = np.linspace(lo, hi, int(nx))
    amat = np.vstack([eval_fd(x, ccafd.ccawtfd1), eval_fd(x, ccafd.ccawtfd2)])
    rot = _varimax(amat)
    return CcaFd(
        fd_from_r(basis1, coefs_to_r(ccafd.ccawtfd1) @ rot),
        fd_from_r(basis2, coefs_to_r(ccafd.ccawtfd2) @ rot),
        ccafd.ccacorr,
        ccafd.ccavar1 @ rot,
        ccafd.ccavar2 @ rot,
        rot,
    )
