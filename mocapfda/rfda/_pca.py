"""R's ``pca.fd``: functional principal components of curves in a basis."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._parallel import blas_single_threaded, for_each_block
from ._aliases import r_names
from ._fdpar import FdPar, as_fdpar
from ._integrals import check_mode, cross
from ._layout import coef_cube, split_basis
from ._memo import gram_memo, penalty_memo

__all__ = ["PcaFd", "pca_fd"]


@dataclass(frozen=True)
class PcaFd:
    """What R's ``pca.fd`` returns.

    Attributes
    ----------
    harmonics : FDataBasis
        ``nharm`` eigenfunctions (over a ``VectorValuedBasis`` for several
        variables), orthonormal in the metric ``<x, y> + lambda <L x, L y>``.
    values : ndarray
        Every eigenvalue of the (penalised) covariance operator, divided by N
        (not N - 1), as R.
    scores : ndarray
        (n_curves, nharm); for several variables (n_curves, nharm, n_vars),
        whose sum over the last axis is the total score (R's ``harmscr``).
    varprop : ndarray, shape (nharm,)
        ``values[:nharm] / sum(values)``.
    meanfd : FDataBasis
        Mean curve (always the mean, even with ``centerfns=False``).
    rotmat : ndarray or None
        Varimax rotation (only after :func:`varmx_pca_fd`).
    """

    harmonics: FDataBasis
    values: NDArray[np.float64]
    scores: NDArray[np.float64]
    varprop: NDArray[np.float64]
    meanfd: FDataBasis
    rotmat: NDArray[np.float64] | None = None


@r_names  # R's spellings (harmfdPar=) by keyword
def pca_fd(
    fdobj: FDataBasis,
    nharm: int = 2,
    harmfdpar: FdPar | None = None,
    centerfns: bool = True,
    inprod: str = "exact",
) -> PcaFd:
    """R's ``pca.fd``: functional PCA by the eigen-decomposition of a K x K matrix.

    With ``G`` the Gram matrix of the harmonic basis (plus ``lambda`` times its
    roughness penalty), ``G = M'M`` (Cholesky), ``J`` the cross Gram matrix of
    harmonic and data bases and ``W = C'C / N`` the coefficient second moment,
    the eigenvectors ``u`` of ``M^{-T} J W J' M^{-1}`` give harmonics with
    coefficients ``M^{-1} u``; each ``u`` is signed so that its entries sum to
    >= 0 (R's rule) and harmonics are orthonormal in the metric ``G``.

    Parameters
    ----------
    fdobj : FDataBasis
        The curves; several variables as an FDataBasis over
        ``VectorValuedBasis([basis] * nvar)``.
    nharm : int
        Number of harmonics to keep.
    harmfdpar : FdPar, optional
        Basis, operator and lambda of the harmonics; default ``fdpar(data basis)``
        (lambda = 0). Unlike R, a harmonic basis different from the data
        basis also works with several variables.
    centerfns : bool
        Subtract the mean first; ``False`` analyses the uncentred second
        moment, as R.
    inprod : {"exact", "r"}
        Exact integrals, or R fda 6.3.0's numerical ones.

    Returns
    -------
    PcaFd

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> rng = np.random.default_rng(0)
    >>> fd = FDataBasis(FourierBasis((0, 1), 5), rng.normal(size=(50, 5)))
    >>> pca = pca_fd(fd, nharm=2)
    >>> pca.scores.shape, pca.values.shape
    ((50, 2), (5,))
    >>> bool(np.allclose((pca.scores ** 2).mean(axis=0), pca.values[:2]))
    True
    """
    mode = check_mode(inprod)
    basis, nvar = split_basis(fdobj)
    multivariate = isinstance(fdobj.basis, VectorValuedBasis)
    cube = coef_cube(fdobj)  # (N, nvar, K)
    nrep = cube.shape[0]
    if nrep < 2:
        raise ValueError("PCA not possible without replications: fdobj has fewer than 2 curves")
    par = as_fdpar(basis if harmfdpar is None else harmfdpar, "harmfdpar")
    hbasis = par.basis
    nh = hbasis.n_basis
    if isinstance(nharm, bool) or not isinstance(nharm, (int, np.integer)) or not 1 <= nharm <= nvar * nh:
        raise ValueError(
            f"nharm must be an integer between 1 and {nvar * nh} (variables x harmonic basis size); got {nharm!r}"
        )
    if not isinstance(centerfns, (bool, np.bool_)):
        raise TypeError(f"centerfns must be True or False; got {centerfns!r}")

    # Products over many curves are memory-bound: BLAS threads add nothing to
    # them, and their spin-waiting afterwards slows the numpy work that
    # follows. The K x K algebra (Cholesky, eigh) is tiny, and on a busy
    # machine BLAS threads cost it more than the work: one thread throughout.
    with blas_single_threaded():
        return _pca(fdobj, cube, basis, nvar, multivariate, nharm, par, centerfns, mode)


def _pca(
    fdobj: FDataBasis,
    cube: NDArray[np.float64],
    basis: Basis,
    nvar: int,
    multivariate: bool,
    nharm: int,
    par: FdPar,
    centerfns: bool,
    mode: str,
) -> PcaFd:
    nrep = cube.shape[0]
    hbasis = par.basis
    nh = hbasis.n_basis
    # One pass over the coefficients for the mean and the second moment.
    mean, wmat = _moments(cube.reshape(nrep, -1), bool(centerfns))
    mean = mean.reshape((1,) + cube.shape[1:])
    if not np.isfinite(mean).all():  # any NaN/inf coefficient reaches the mean: one cheap test
        bad = np.flatnonzero(~np.isfinite(cube.reshape(nrep, -1)).all(axis=1))
        shown = ", ".join(str(i) for i in bad[:5]) + (f", ... ({bad.size} in total)" if bad.size > 5 else "")
        raise ValueError(
            f"fdobj has NaN or infinite coefficients in curve(s) [{shown}]; drop or refit those curves before pca_fd"
        )
    meanfd = FDataBasis(fdobj.basis, mean.reshape(1, -1))  # R's mean.fd
    # The harmonics' metric, from eval.penalty as in R's pca.fd.
    lmat = penalty_memo(hbasis, 0, mode)
    if par.lambda_ > 0:
        lmat = lmat + par.lambda_ * penalty_memo(hbasis, par.lfd, mode)
    lmat = (lmat + lmat.T) / 2.0
    try:
        mmat = scipy.linalg.cholesky(lmat, lower=False)
    except np.linalg.LinAlgError:
        raise ValueError("the Gram matrix of the harmonic basis is not positive definite; check the basis") from None
    mmatinv = scipy.linalg.solve_triangular(mmat, np.eye(nh), lower=False)
    # Cross Gram matrix harmonic x data basis: R's inprod(harmbasis, basisobj).
    jmat = gram_memo(hbasis, basis, mode)
    mijw = mmatinv.T @ jmat  # (nh, K)

    # Block (i, j) of the stacked matrix is MIJW W_ij MIJW': one sandwich with
    # the block-diagonal kron(I, MIJW).
    big = np.kron(np.eye(nvar), mijw)
    cmat = big @ wmat @ big.T
    cmat = (cmat + cmat.T) / 2.0
    eigval, eigvec = np.linalg.eigh(cmat)
    eigval, eigvec = eigval[::-1], eigvec[:, ::-1]
    vecs = eigvec[:, :nharm].copy()
    vecs[:, vecs.sum(axis=0) < 0] *= -1.0  # R's sign rule, in Cholesky coordinates
    if not eigval.max() > _ROUNDING_VARIANCE * max(float(np.sum(mean * mean)), 0.0):
        # identical curves (centred) or zero curves (uncentred): R returns varprop 0/0 = NaN
        raise ValueError(
            f"the {nrep} curves do not vary ({'every curve equals their mean' if centerfns else 'every curve is 0'}"
            f", total variance {max(float(eigval.sum()), 0.0):.3g}), so there are no modes of variation and the "
            "variance proportions would be 0/0 (NaN in R's pca.fd); pass curves that differ"
        )
    varprop = eigval[:nharm] / eigval.sum()

    harmcoef = np.einsum("hg,vgm->mvh", mmatinv, vecs.reshape(nvar, nh, nharm))  # (nharm, nvar, nh)
    harm_basis = VectorValuedBasis([hbasis] * nvar) if multivariate else hbasis
    harmonics = FDataBasis(harm_basis, harmcoef.reshape(nharm, nvar * nh))
    # Scores: R's inprod(fdobj, harmfd), one variable at a time.
    if mode == "exact":
        jdata = gram_memo(basis, hbasis, mode)  # (K, nh)
        # <c_i - m, h> = c_i'B - m'B with B = J h: one (N, K) x (K, nharm)
        # product per variable on the data as given (the last pass over
        # them, in blocks on the thread pool), no centred copy of them
        bmats = [jdata @ harmcoef[:, v, :].T for v in range(nvar)]
        offsets = [mean[0, v] @ bmats[v] if centerfns else None for v in range(nvar)]
        scores = np.empty((nrep, nharm, nvar))

        def work(lo: int, hi: int) -> None:
            for v in range(nvar):
                block = cube[lo:hi, v, :] @ bmats[v]
                if offsets[v] is not None:
                    block -= offsets[v]
                scores[lo:hi, :, v] = block

        for_each_block(nrep, work, _ROWS)
    else:
        # R's numerical inprod stops on a test of the integrand itself, so it
        # must see the centred curves that R's pca.fd integrates
        coefs = cube - mean if centerfns else cube
        scores = np.stack(
            [cross(basis, hbasis, 0, 0, mode, coefs[:, v, :].T, harmcoef[:, v, :].T) for v in range(nvar)],
            axis=2,
        )
    if not multivariate:
        scores = scores[:, :, 0]
    return PcaFd(harmonics=harmonics, values=eigval, scores=scores, varprop=varprop, meanfd=meanfd)


# Variance below this fraction of the mean's squared coefficients is rounding: the curves are identical.
_ROUNDING_VARIANCE = 1e-20

# Curves per block in _moments: a block of coefficients stays in cache while
# it is shifted, summed and multiplied.
_ROWS = 4096


def _moments(flat: NDArray[np.float64], centred: bool) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(mean, second moment / N) of the rows of ``flat`` (N, P) in one blocked pass.

    Centred: R's ``crossprod`` of the centred coefficients over N. The naive
    one-pass ``C'C/N - mm'`` cancels catastrophically when the mean is large
    against the spread (joint angles: a mean of 60 degrees, sessions 1
    degree apart). Shifting every row by ``s``, the mean of the first block,
    first makes it exact to rounding: ``sum (c - s)(c - s)' / N - d d'``
    with ``d = m - s``, and ``|d|`` is a small fraction of the spread
    (about ``1/sqrt(block)`` of it for exchangeable curves), so the correction
    cancels nothing. Uncentred: ``C'C / N``. Blocks go to the shared thread
    pool, each into its own partial sums, added in block order.
    """
    n, p = flat.shape
    with np.errstate(invalid="ignore", over="ignore"):
        shift = flat[:_ROWS].mean(axis=0) if centred else np.zeros(p)
    starts = range(0, n, _ROWS)
    sums = np.empty((len(starts), p))
    prods = np.empty((len(starts), p, p))
    ones = np.ones(min(n, _ROWS))
    # smooth_basis's coefficients are laid out K x curves (Fortran order):
    # then the blocks are taken as (P, rows) slices of that layout.
    columns = flat.T if flat.flags.f_contiguous and not flat.flags.c_contiguous else None

    def work(lo: int, hi: int) -> None:
        with np.errstate(invalid="ignore", over="ignore"):  # NaN/inf curves are reported by the caller
            i = lo // _ROWS
            if columns is not None:
                block_t = columns[:, lo:hi]
                if centred:
                    block_t = block_t - shift[:, None]
                np.matmul(block_t, ones[: hi - lo], out=sums[i])
                np.matmul(block_t, block_t.T, out=prods[i])
                return
            block = flat[lo:hi] - shift if centred else flat[lo:hi]
            np.matmul(ones[: hi - lo], block, out=sums[i])  # BLAS: faster than block.sum(axis=0) on a tall block
            np.matmul(block.T, block, out=prods[i])

    for_each_block(n, work, _ROWS)
    # partial sums added in block order: the same numbers on any number of threads
    d = sums.sum(axis=0) / n
    second = prods.sum(axis=0) / n
    if centred:
        second = second - np.outer(d, d)
    return shift + d, second


# R's varmx treats |tan 4 phi| (or |cot 4 phi|) below this as zero.
_VARMX_EPS = 0.0011
# R's varmx uses this 7-digit rounding of 1/sqrt(2) (its rotations are
# therefore orthogonal only to ~1e-7; reproduced so that results match R).
_R_SQRT_HALF = 0.7071068


def _varmx_rotation(num: float, den: float) -> tuple[float, float]:
    """(cos, sin) of the planar rotation R fda's ``varmx`` applies to one pair of columns.

    ``num = D - 2AB/n`` and ``den = C - (A^2 - B^2)/n`` are Kaiser's (1958)
    numerator and denominator of ``tan 4 phi``. R's rule: a base angle
    ``q`` in [0, pi/2] is ``atan|num/den|`` when ``num < den`` and
    ``atan|den/num|`` when ``num > den`` (ratios below 0.0011 snap to 0 or
    pi/2; equality gives pi/4, with R's rounded cos = sin = 0.7071068); the
    rotation is by ``q/4`` (via half-angle square roots) when ``den > 0``,
    otherwise by ``pi/4 - q/4`` built with the rounded 1/sqrt(2); it is
    negated when ``num <= 0``.
    """
    ratio = abs(num / den) if den != 0.0 else np.inf
    if num == den:
        cos4, sin4 = _R_SQRT_HALF, _R_SQRT_HALF
    elif num < den:
        if ratio >= _VARMX_EPS:
            cos4 = 1.0 / np.sqrt(1.0 + ratio**2)
            sin4 = ratio * cos4
        elif den < 0:
            cos4, sin4 = _R_SQRT_HALF, _R_SQRT_HALF
        else:
            cos4, sin4 = 1.0, 0.0
    else:
        inv = ratio  # here |num/den| plays the role of cot(q)
        if inv >= _VARMX_EPS:
            sin4 = 1.0 / np.sqrt(1.0 + inv**2)
            cos4 = inv * sin4
        else:
            cos4, sin4 = 0.0, 1.0
    cos2 = np.sqrt((1.0 + cos4) / 2.0)
    sin2 = sin4 / (2.0 * cos2)
    cos1 = np.sqrt((1.0 + cos2) / 2.0)
    sin1 = sin2 / (2.0 * cos1)
    if den > 0:
        c, s = cos1, sin1
    else:
        c, s = _R_SQRT_HALF * (cos1 + sin1), _R_SQRT_HALF * abs(cos1 - sin1)
    return float(c), float(-s if num <= 0 else s)


def _varimax(amat: NDArray[np.float64], tol: float = 1e-7, max_sweeps: int = 51) -> NDArray[np.float64]:
    """Varimax by pairwise planar rotations (R's ``varmx``); returns the rotation matrix.

    Every pair of columns is rotated by :func:`_varmx_rotation`, sweeping until
    the criterion (sum over columns of the variance of squared loadings)
    changes by less than ``tol`` or after ``max_sweeps`` sweeps, as R does.
    """
    n, k = amat.shape
    rot = np.eye(k)
    if k == 1:
        return rot
    a = amat.copy()

    def criterion(m: NDArray[np.float64]) -> float:
        return float(np.var(m**2, axis=0, ddof=1).sum())

    old, now = 0.0, criterion(a)
    sweeps = 0
    while abs(now - old) > tol and sweeps < max_sweeps:
        sweeps += 1
        for j in range(k - 1):
            for m in range(j + 1, k):
                u = a[:, j] ** 2 - a[:, m] ** 2
                v = 2.0 * a[:, j] * a[:, m]
                num = 2.0 * np.dot(u, v) - 2.0 * u.sum() * v.sum() / n
                den = np.dot(u, u) - np.dot(v, v) - (u.sum() ** 2 - v.sum() ** 2) / n
                c, s = _varmx_rotation(float(num), float(den))
                # rotate the pair of loading columns and the matching rotation columns together
                pair = np.array([[c, -s], [s, c]])
                a[:, [j, m]] = a[:, [j, m]] @ pair
                rot[:, [j, m]] = rot[:, [j, m]] @ pair
        old, now = now, criterion(a)
    return rot


def varmx_pca_fd(pcafd: PcaFd, nharm: int | None = None, nx: int = 501) -> PcaFd:
    """R's ``varmx.pca.fd``: varimax rotation of the first ``nharm`` harmonics.

    The harmonics are evaluated at ``nx`` equally spaced points (variables
    stacked), rotated by varimax, and the same rotation is applied to the
    harmonic coefficients and to the scores. ``values`` become the mean
    squared rotated scores and ``varprop`` shares ``sum(varprop)`` among the
    rotated harmonics, as in R.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> rng = np.random.default_rng(1)
    >>> fd = FDataBasis(FourierBasis((0, 1), 5), rng.normal(size=(40, 5)))
    >>> rot = varmx_pca_fd(pca_fd(fd, nharm=3))
    >>> bool(np.allclose(rot.rotmat @ rot.rotmat.T, np.eye(3), atol=1e-6))
    True
    """
    from ._bases import domain_of
    from ._fdops import eval_fd

    if not isinstance(pcafd, PcaFd):
        raise TypeError(f"pcafd must be the PcaFd returned by pca_fd; got {type(pcafd).__name__}")
    total = pcafd.scores.shape[1]
    if nharm is not None and (isinstance(nharm, bool) or not isinstance(nharm, (int, np.integer)) or nharm > total):
        raise ValueError(f"nharm must be an integer <= {total} (the harmonics pcafd holds); got {nharm!r}")
    nharm = total if nharm is None else int(nharm)
    if nharm < 1:
        raise ValueError(f"nharm must be >= 1; got {nharm}")
    if isinstance(nx, bool) or not isinstance(nx, (int, np.integer)) or nx < 2:
        raise ValueError(f"nx must be an integer >= 2; got {nx!r}")
    hbasis, nvar = split_basis(pcafd.harmonics)
    lo, hi = domain_of(hbasis)
    values = eval_fd(np.linspace(lo, hi, nx), pcafd.harmonics)  # (nx, nharm[, nvar])
    if values.ndim == 3:
        values = np.transpose(values, (0, 2, 1)).reshape(nx * nvar, total)
    rot = _varimax(values[:, :nharm])

    cube = coef_cube(pcafd.harmonics).copy()  # (nharm_total, nvar, nh)
    cube[:nharm] = np.einsum("hvk,hg->gvk", cube[:nharm], rot)
    harmonics = FDataBasis(pcafd.harmonics.basis, cube.reshape(total, -1))
    scores = pcafd.scores.copy()
    if scores.ndim == 2:
        scores[:, :nharm] = scores[:, :nharm] @ rot
        rotvar = (scores**2).mean(axis=0)
    else:
        scores[:, :nharm, :] = np.einsum("nhv,hg->ngv", scores[:, :nharm, :], rot)
        rotvar = (scores**2).mean(axis=(0, 2))
    varprop = pcafd.varprop.sum() * rotvar / rotvar.sum()
    return replace(pcafd, harmonics=harmonics, scores=scores, varprop=varprop, values=rotvar, rotmat=rot)
