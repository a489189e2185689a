"""Bivariate functional data: R's ``bifd``, ``var.fd``, ``cor.fd`` and ``eval.bifd``.

Representation. A surface ``v(s, t) = phi(s)' C psi(t)`` is kept as
:class:`Bifd`, R's ``bifd``: the coefficient array in R's layout plus the two
bases. scikit-fda can hold the same surface as an ``FDataBasis`` over a
``TensorBasis([sbasis, tbasis])`` (:meth:`Bifd.to_skfda` converts; its
coefficients are ``C`` flattened row by row), but that form has no place for
R's per-pair layout of several variables (``coefs[:, :, 1, pair]``) and its
evaluation takes a list of ``(s, t)`` points without an operator on each
argument, which ``eval.bifd(s, t, bifd, sLfdobj, tLfdobj)`` needs. So the
rfda functions work on :class:`Bifd` and hand scikit-fda objects out on request.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, TensorBasis, VectorValuedBasis

from ._aliases import r_names
from ._bases import domain_of
from ._exact import apply_lfd_matrix
from ._layout import coef_cube, split_basis
from ._lfd import as_lfd

__all__ = ["Bifd", "cor_fd", "eval_bifd", "var_fd"]


@dataclass(frozen=True)
class Bifd:
    """R's ``bifd``: ``v(s, t) = sum_jk coefs[j, k] phi_j(s) psi_k(t)``.

    Attributes
    ----------
    coefs : ndarray
        (Ks, Kt), or R's (Ks, Kt, nrep) / (Ks, Kt, 1, npair) for several surfaces;
        :func:`var_fd` of several variables gives (K, K, 1, nvar (nvar + 1) / 2),
        pairs ordered (1,1), (2,1), (2,2), (3,1), ... as R.
    sbasis, tbasis : skfda Basis
        Bases of the first and second argument.
    """

    coefs: NDArray[np.float64]
    sbasis: Basis
    tbasis: Basis

    def __post_init__(self) -> None:
        c = np.asarray(self.coefs, dtype=float)
        if c.ndim not in (2, 3, 4):
            raise ValueError(f"bifd coefs must have 2, 3 or 4 dimensions; got shape {c.shape}")
        if c.shape[:2] != (self.sbasis.n_basis, self.tbasis.n_basis):
            raise ValueError(
                f"bifd coefs start with shape {c.shape[:2]} but the bases have "
                f"({self.sbasis.n_basis}, {self.tbasis.n_basis}) functions"
            )
        object.__setattr__(self, "coefs", c)

    def to_skfda(self) -> FDataBasis:
        """The surface(s) as a scikit-fda ``FDataBasis`` over ``TensorBasis([sbasis, tbasis])``.

        One sample per surface (R's trailing dimensions, flattened in R's order).
        """
        c = self.coefs.reshape(self.coefs.shape[0], self.coefs.shape[1], -1, order="F")
        flat = np.stack([c[:, :, i].ravel() for i in range(c.shape[2])])
        return FDataBasis(TensorBasis([self.sbasis, self.tbasis]), flat)


def _scalar_fd(obj: object, name: str) -> tuple[Basis, int]:
    if not isinstance(obj, FDataBasis):
        raise TypeError(f"{name} must be an FDataBasis; got {type(obj).__name__}")
    return split_basis(obj)


def var_fd(fdobj1: FDataBasis, fdobj2: FDataBasis | None = None) -> Bifd:
    """R's ``var.fd``: the (cross-)covariance surface of curves, divisor N - 1.

    For one variable the coefficients are ``cov(C1, C2)`` of the two
    coefficient matrices (curves as observations), so that
    ``v(s, t) = phi1(s)' cov(C1, C2) phi2(t)``. For several variables (a
    ``VectorValuedBasis`` fd) R returns every pair ``(i, j <= i)`` of
    variables of ``fdobj1`` in a (K, K, 1, npair) array and ignores
    ``fdobj2``; so does this function (a ``fdobj2`` other than ``fdobj1`` is a ValueError).

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> rng = np.random.default_rng(0)
    >>> fd = FDataBasis(FourierBasis((0, 1), 3), rng.normal(size=(20, 3)))
    >>> v = var_fd(fd)
    >>> bool(np.allclose(v.coefs, np.cov(fd.coefficients.T)))
    True
    """
    basis1, nvar1 = _scalar_fd(fdobj1, "fdobj1")
    multi = isinstance(fdobj1.basis, VectorValuedBasis)
    if fdobj2 is None:
        fdobj2 = fdobj1
    basis2, _ = _scalar_fd(fdobj2, "fdobj2")
    if fdobj1.n_samples != fdobj2.n_samples:
        raise ValueError(
            f"the two fd objects must have the same number of curves (replications); got "
            f"{fdobj1.n_samples} and {fdobj2.n_samples}"
        )
    n = fdobj1.n_samples
    if n < 2:
        raise ValueError("var_fd needs at least two curves (it divides by N - 1)")
    if multi or isinstance(fdobj2.basis, VectorValuedBasis):
        if fdobj2 is not fdobj1:
            raise ValueError(
                "for several variables R's var.fd uses fdobj1 only (all pairs of its variables); "
                "call var_fd(fdobj1) or pass one variable each (fd.coordinates[j])"
            )
        cube = coef_cube(fdobj1)  # (N, nvar, K)
        centred = cube - cube.mean(axis=0, keepdims=True)
        pairs = [(i, j) for i in range(nvar1) for j in range(i + 1)]
        out = np.zeros((basis1.n_basis, basis1.n_basis, 1, len(pairs)))
        for m, (i, j) in enumerate(pairs):  # a handful of pairs, each one BLAS product
            out[:, :, 0, m] = centred[:, i, :].T @ centred[:, j, :] / (n - 1)
        return Bifd(out, basis1, basis1)
    c1 = np.asarray(fdobj1.coefficients, dtype=float)
    c2 = np.asarray(fdobj2.coefficients, dtype=float)
    c1 = c1 - c1.mean(axis=0)
    c2 = c2 - c2.mean(axis=0)
    return Bifd(c1.T @ c2 / (n - 1), basis1, basis2)


def _points(arg: ArrayLike, basis: Basis, name: str) -> NDArray[np.float64]:
    x = np.asarray(arg, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"{name} must be a vector of points; got shape {x.shape}")
    lo, hi = domain_of(basis)
    if not np.all(np.isfinite(x)) or (x.size and (x.min() < lo or x.max() > hi)):
        raise ValueError(f"{name} must be finite points inside [{lo}, {hi}]")
    return x


@r_names
def eval_bifd(
    sevalarg: ArrayLike,
    tevalarg: ArrayLike,
    bifd: Bifd,
    slfd: int | LinearDifferentialOperator = 0,
    tlfd: int | LinearDifferentialOperator = 0,
) -> NDArray[np.float64]:
    """R's ``eval.bifd``: ``(L_s L_t v)(s_i, t_j)`` on a grid, shape (ns, nt[, ...]).

    ``slfd`` / ``tlfd`` (R's ``sLfdobj`` / ``tLfdobj``, accepted) are operators
    on each argument; trailing dimensions of ``bifd.coefs`` stay trailing.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> b = FourierBasis((0, 1), 3)
    >>> v = Bifd(np.diag([1.0, 0.0, 0.0]), b, b)  # the constant 1 * 1
    >>> eval_bifd([0.2, 0.4], [0.5], v)
    array([[1.],
           [1.]])
    """
    if not isinstance(bifd, Bifd):
        raise TypeError(f"bifd must be a Bifd (see var_fd); got {type(bifd).__name__}")
    s = _points(sevalarg, bifd.sbasis, "sevalarg")
    t = _points(tevalarg, bifd.tbasis, "tevalarg")
    smat = apply_lfd_matrix(bifd.sbasis, s, as_lfd(slfd, "slfd"))
    tmat = apply_lfd_matrix(bifd.tbasis, t, as_lfd(tlfd, "tlfd"))
    return np.einsum("sj,jk...,tk->st...", smat, bifd.coefs, tmat)


def cor_fd(
    evalarg1: ArrayLike,
    fdobj1: FDataBasis,
    evalarg2: ArrayLike | None = None,
    fdobj2: FDataBasis | None = None,
) -> NDArray[np.float64]:
    """R's ``cor.fd``: the correlation surface of curves at points, (n1, n2).

    Without ``fdobj2`` the auto-correlation of ``fdobj1`` at ``evalarg1`` x
    ``evalarg1`` (for several variables R's (n, n, 1, npair) array, every pair
    ``(i, j <= i)``); with it the cross-correlation of ``fdobj1`` at
    ``evalarg1`` and ``fdobj2`` at ``evalarg2`` (default ``evalarg1``).

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> rng = np.random.default_rng(1)
    >>> fd = FDataBasis(FourierBasis((0, 1), 5), rng.normal(size=(30, 5)))
    >>> r = cor_fd([0.1, 0.6], fd)
    >>> np.round(np.diag(r), 12).tolist()
    [1.0, 1.0]
    """
    x1 = np.asarray(evalarg1, dtype=float)
    var1 = var_fd(fdobj1)
    ev1 = eval_bifd(x1, x1, var1)
    if fdobj2 is None:
        if ev1.ndim == 2:
            s1 = np.sqrt(np.diag(ev1))
            return ev1 / np.outer(s1, s1)
        nvar = split_basis(fdobj1)[1]
        diag_index = [(i + 1) * (i + 2) // 2 - 1 for i in range(nvar)]  # pair (i, i)
        sds = np.stack([np.sqrt(np.diag(ev1[:, :, 0, m])) for m in diag_index], axis=1)
        out = np.empty_like(ev1)
        m = 0
        for i in range(nvar):
            for j in range(i + 1):
                out[:, :, 0, m] = ev1[:, :, 0, m] / np.outer(sds[:, i], sds[:, j])
                m += 1
        return out
    x2 = x1 if evalarg2 is None else np.asarray(evalarg2, dtype=float)
    ev2 = eval_bifd(x2, x2, var_fd(fdobj2))
    ev12 = eval_bifd(x1, x2, var_fd(fdobj1, fdobj2))
    if ev12.ndim != 2:
        raise ValueError("cor_fd of two fd objects needs one variable each (as R)")
    return ev12 / np.outer(np.sqrt(np.diag(ev1)), np.sqrt(np.diag(ev2)))
