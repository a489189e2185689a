"""Bootstrap confidence bands (beyond R fda): for a functional mean and for the coefficients
of :func:`fregress`, pointwise and simultaneous.

R fda gives pointwise standard errors only (``fRegress.stderr``, from a residual covariance
the user supplies); a gait researcher usually wants to say *where* along the cycle an effect
is, which needs a band that holds over the whole cycle at once. Both bands come from one
**studentised (bootstrap-t) bootstrap** of the curves (cases resampled with replacement,
``nboot`` times, seeded):

- ``se(t)`` is the plug-in standard error of the estimate at ``t``: ``s(t) / sqrt(N)`` for a
  mean, the sandwich (heteroscedasticity-consistent, HC1-scaled ``N / (N - p)``) standard
  error for regression coefficients; every resample gets its own ``se_b(t)`` the same way;
- the **pointwise** band at ``t`` is ``estimate(t) +- c(t) se(t)``, ``c(t)`` the ``level``
  quantile of ``|T_b(t)|``, ``T_b(t) = (boot_b(t) - estimate(t)) / se_b(t)``;
- the **simultaneous** band uses one constant ``c``, the ``level`` quantile of
  ``max_t |T_b(t)|``, so that the whole true curve lies inside with probability ``level``
  (the max-t band, e.g. Degras 2011; Cuevas, Febrero and Fraiman 2006).

Studentising matters at gait sample sizes: the plain percentile version (``|boot - est|``
scaled by the bootstrap spread) covered the truth only 91 % of the time for a nominal 95 %
with N = 50 curves in our runs, because it misses the extra spread of an estimated variance.

The regression bootstrap refits the normal equations of :func:`fregress` (``inprod="exact"``)
without re-integrating: ``Cmat`` and ``Dmat`` are sums over observations of per-observation
integrals, computed once by exact quadrature and reweighted by the bootstrap counts. With a
roughness penalty the band is for the *penalised* estimate's expectation (the smoothing bias
is not in it); the tests check coverage of the truth without a penalty.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, FDataBasis

from .._seeds import Seed, as_generator
from .._validate import real_array
from . import _fdarith as fa
from ._bases import basis_matrix
from ._fdops import eval_penalty
from ._fdops import inprod as _ip
from ._fdpar import FdPar
from ._fregress import _arg_check, _RList

__all__ = ["BootstrapBand", "bootstrap_fregress_bands", "bootstrap_mean_band"]


@dataclass(frozen=True)
class BootstrapBand(_RList):
    """A pointwise and a simultaneous bootstrap band for one curve.

    Attributes
    ----------
    argvals : ndarray (npoints,)
    estimate, se : ndarray (npoints,)
        The estimate and its bootstrap standard error.
    lower_pointwise, upper_pointwise : ndarray (npoints,)
    lower_simultaneous, upper_simultaneous : ndarray (npoints,)
    simultaneous_crit : float
        The constant ``c`` of the simultaneous band (compare with 1.96 pointwise).
    level : float
    nboot : int
    """

    argvals: NDArray[np.float64]
    estimate: NDArray[np.float64]
    se: NDArray[np.float64]
    lower_pointwise: NDArray[np.float64]
    upper_pointwise: NDArray[np.float64]
    lower_simultaneous: NDArray[np.float64]
    upper_simultaneous: NDArray[np.float64]
    simultaneous_crit: float
    level: float
    nboot: int

    def covers(self, truth: ArrayLike, simultaneous: bool = True) -> NDArray[np.bool_]:
        """Whether ``truth`` (values at ``argvals``) lies inside the band, point by point."""
        v = np.asarray(truth, dtype=float)
        lo, hi = (
            (self.lower_simultaneous, self.upper_simultaneous)
            if simultaneous
            else (self.lower_pointwise, self.upper_pointwise)
        )
        return (v >= lo) & (v <= hi)


def _check_level(level: float) -> float:
    lv = float(level)
    if not 0 < lv < 1:
        raise ValueError(f"level must be strictly between 0 and 1 (e.g. 0.95); got {level!r}")
    return lv


def _check_nboot(nboot: int) -> int:
    if isinstance(nboot, bool) or not isinstance(nboot, (int, np.integer)) or nboot < 20:
        raise ValueError(f"nboot must be an int >= 20 (a band needs a tail of the bootstrap); got {nboot!r}")
    return int(nboot)


def _band(t: NDArray, est: NDArray, se: NDArray, boot: NDArray, boot_se: NDArray, level: float) -> BootstrapBand:
    """Bands from replicates ``boot`` (nboot, npoints) of ``est`` with their own ``boot_se``."""
    if np.any(se <= 0) or np.any(boot_se <= 0):
        raise ValueError(
            "the standard error is zero at some points (the curves do not vary there); a band needs "
            "variation at every point: drop those points from argvals"
        )
    dev = np.abs(boot - est) / boot_se
    cpt = np.quantile(dev, level, axis=0)
    csim = float(np.quantile(dev.max(axis=1), level))
    return BootstrapBand(
        argvals=t,
        estimate=est,
        se=se,
        lower_pointwise=est - cpt * se,
        upper_pointwise=est + cpt * se,
        lower_simultaneous=est - csim * se,
        upper_simultaneous=est + csim * se,
        simultaneous_crit=csim,
        level=level,
        nboot=boot.shape[0],
    )


def _counts(rng: np.random.Generator, n: int, nboot: int) -> NDArray[np.float64]:
    """Bootstrap multiplicities: each row draws n cases with replacement."""
    return rng.multinomial(n, np.full(n, 1.0 / n), size=nboot).astype(float)


def bootstrap_mean_band(
    fdobj: FDataBasis,
    argvals: ArrayLike | None = None,
    level: float = 0.95,
    nboot: int = 1000,
    *,
    seed: Seed,
) -> BootstrapBand:
    """Pointwise and simultaneous bootstrap bands for the mean of curves.

    Parameters
    ----------
    fdobj : FDataBasis
        N >= 3 curves of one variable.
    argvals : array_like, optional
        Points of the band (default 101 equally spaced over the interval).
    level : float
        Coverage probability (0.95).
    nboot : int
        Bootstrap resamples (>= 20).
    seed : int, SeedSequence or Generator
        Draws the resamples.

    Returns
    -------
    BootstrapBand

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> rng = np.random.default_rng(0)
    >>> fd = FDataBasis(FourierBasis((0, 1), 5), rng.normal(size=(40, 5)))
    >>> band = bootstrap_mean_band(fd, nboot=200, seed=1)
    >>> bool(band.simultaneous_crit > 1.96), bool(np.all(band.lower_simultaneous <= band.lower_pointwise))
    (True, True)
    """
    if not isinstance(fdobj, FDataBasis) or fdobj.dim_codomain != 1:
        raise TypeError("fdobj must be an FDataBasis of one variable")
    n = fdobj.n_samples
    if n < 3:
        raise ValueError(f"a bootstrap band needs at least 3 curves; got {n}")
    lv, nb = _check_level(level), _check_nboot(nboot)
    t = _points(argvals, fdobj.basis)
    x = fa.values(fdobj, t).T  # (n, npoints)
    m = _counts(as_generator(seed), n, nb)
    mean_b = m @ x / n
    # each resample's own s(t) / sqrt(N), from its weighted first and second moments
    var_b = np.maximum(m @ (x * x) / n - mean_b**2, 0.0) * n / (n - 1)
    return _band(t, x.mean(axis=0), x.std(axis=0, ddof=1) / np.sqrt(n), mean_b, np.sqrt(var_b / n), lv)


def _points(argvals: ArrayLike | None, basis: Basis) -> NDArray[np.float64]:
    lo, hi = fa.rangeval(basis)
    if argvals is None:
        return np.linspace(lo, hi, 101)
    t = real_array(argvals, "argvals", what="a vector of points").ravel()
    if t.size == 0 or not np.all(np.isfinite(t)) or t.min() < lo or t.max() > hi:
        raise ValueError(f"argvals must be finite points inside [{lo}, {hi}]")
    return t


def _contributions(
    yobj: FDataBasis | NDArray, xs: list[FDataBasis], betas: list[FdPar]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per-observation normal equations: C_i (n, K, K) and D_i (n, K), exact quadrature."""
    if isinstance(yobj, FDataBasis):
        lo, hi = fa.rangeval(yobj.basis)
        bases = [yobj.basis, *[x.basis for x in xs], *[b.basis for b in betas]]
        t, wq = fa._gauss_pieces(lo, hi, bases + bases)  # the integrand is a product of two such factors
        u = np.concatenate(
            [fa.values(x, t).T[:, :, None] * basis_matrix(b.basis, t)[None, :, :] for x, b in zip(xs, betas)],
            axis=2,
        )  # (n, nq, K): the design of observation i at t
        yv = fa.values(yobj, t).T  # (n, nq)
        c = np.einsum("iqk,q,iql->ikl", u, wq, u)
        d = np.einsum("iqk,q,iq->ik", u, wq, yv)
        return c, d
    z = np.hstack([fa.coefs(x).T @ _ip(x.basis, b.basis) for x, b in zip(xs, betas)])  # (n, K)
    return z[:, :, None] * z[:, None, :], z * np.asarray(yobj, dtype=float)[:, None]


def bootstrap_fregress_bands(
    y: FDataBasis | ArrayLike,
    xfdlist: Sequence[FDataBasis | ArrayLike] | FDataBasis,
    betalist: Sequence[FdPar | Basis | FDataBasis] | FdPar,
    wt: ArrayLike | None = None,
    argvals: ArrayLike | None = None,
    level: float = 0.95,
    nboot: int = 1000,
    *,
    seed: Seed,
) -> list[BootstrapBand]:
    """Pointwise and simultaneous bootstrap bands for every coefficient of :func:`fregress`.

    Observations (response with its covariates) are resampled with replacement; each
    resample's coefficients solve :func:`fregress`'s normal equations (exact integrals),
    reweighted by the resample's counts.

    Parameters
    ----------
    y, xfdlist, betalist, wt
        As :func:`fregress`.
    argvals : array_like, optional
        Points of the bands (default 101 over each coefficient's interval).
    level, nboot, seed
        As :func:`bootstrap_mean_band`.

    Returns
    -------
    list of BootstrapBand
        One per coefficient, in ``betalist``'s order.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> from mocapfda.rfda import fdpar
    >>> rng = np.random.default_rng(0)
    >>> b = FourierBasis((0, 1), 5)
    >>> z = rng.normal(size=40)
    >>> y = FDataBasis(b, np.outer(z, [1.0, 0, 0, 0, 0]) + rng.normal(size=(40, 5)))
    >>> bands = bootstrap_fregress_bands(y, [np.ones(40), z], [fdpar(b)] * 2, nboot=200, seed=1)
    >>> len(bands), bool(bands[1].covers(np.ones(101)).all())  # beta_1 = 1 everywhere
    (2, True)
    """
    yobj, xs, betas, w = _arg_check(y, xfdlist, betalist, wt)
    lv, nb = _check_level(level), _check_nboot(nboot)
    n = xs[0].n_samples
    c, d = _contributions(yobj, xs, betas)
    pen = scipy.linalg.block_diag(  # as fregress: penmat for an fd response, eval.penalty for a scalar one
        *[
            b.lambda_ * (b.penalty() if isinstance(yobj, FDataBasis) else eval_penalty(b.basis, b.lfd))
            if b.lambda_ > 0
            else np.zeros((b.basis.n_basis,) * 2)
            for b in betas
        ]
    )
    if isinstance(yobj, FDataBasis) and np.var(w) == 0:
        w = np.ones(n)  # as fregress (R): equal weights are ignored for an fd response, even against lambda
    c, d = c * w[:, None, None], d * w[:, None]
    p = len(xs)
    est, cov = _sandwich(np.ones((1, n)), c, d, pen, n, p)
    m = _counts(as_generator(seed), n, nb)
    boot, boot_cov = _sandwich(m, c, d, pen, n, p)
    out, start = [], 0
    for b in betas:
        k = b.basis.n_basis
        sl = slice(start, start + k)
        t = _points(argvals, b.basis)
        phi = basis_matrix(b.basis, t)
        se = np.sqrt(np.einsum("ta,ab,tb->t", phi, cov[0, sl, sl], phi))
        boot_se = np.sqrt(np.einsum("ta,nab,tb->nt", phi, boot_cov[:, sl, sl], phi))
        out.append(_band(t, phi @ est[0, sl], se, boot[:, sl] @ phi.T, boot_se, lv))
        start += k
    return out


def _sandwich(
    m: NDArray, c: NDArray, d: NDArray, pen: NDArray, n: int, p: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Coefficients and their HC1 sandwich covariance for each row of counts ``m`` (nb, n).

    ``b = (sum_i m_i C_i + P)^{-1} sum_i m_i D_i``; the score of observation i is
    ``D_i - C_i b``, and ``Var b = A^{-1} (sum_i m_i s_i s_i') A^{-1} N / (N - p)``.
    """
    a = np.einsum("bi,ikl->bkl", m, c) + pen
    b = np.linalg.solve(a, np.einsum("bi,ik->bk", m, d)[:, :, None])[:, :, 0]
    s = d[None, :, :] - np.einsum("ikl,bl->bik", c, b)  # (nb, n, K)
    meat = np.einsum("bi,bik,bil->bkl", m, s, s) * (n / (n - p))
    ainv = np.linalg.inv(a)
    return b, ainv @ meat @ ainv
