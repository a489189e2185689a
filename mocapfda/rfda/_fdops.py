"""Evaluation, inner products and summaries of fd objects: R's eval.fd, inprod,
eval.penalty, mean.fd, center.fd and std.fd."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from ._bases import basis_matrix, domain_of
from ._exact import apply_lfd_matrix
from ._integrals import check_mode, cross, penalty
from ._layout import coef_cube, coef_mean, fd_from_r, split_basis
from ._lfd import as_lfd

__all__ = ["center_fd", "eval_fd", "eval_penalty", "inprod", "mean_fd", "std_fd"]


def _like(fd: FDataBasis, cube: NDArray[np.float64]) -> FDataBasis:
    """An FDataBasis on fd's basis from a (ncurves, nvar, nbasis) coefficient cube."""
    return FDataBasis(fd.basis, cube.reshape(cube.shape[0], -1))


def eval_fd(
    evalarg: ArrayLike, fdobj: FDataBasis, lfd: int | LinearDifferentialOperator = 0
) -> NDArray[np.float64]:
    """R's ``eval.fd``: values of ``L x`` at points, in R's layout.

    Parameters
    ----------
    evalarg : array_like, shape (n_points,)
        Points inside the basis interval.
    fdobj : FDataBasis
        Curves (a ``VectorValuedBasis`` for several variables).
    lfd : int or LinearDifferentialOperator
        Derivative order or operator applied before evaluating.

    Returns
    -------
    ndarray
        (n_points, n_curves), or (n_points, n_curves, n_vars) for several variables.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> fd = FDataBasis(FourierBasis((0, 1), 3), [[1.0, 0.0, 0.0]])
    >>> eval_fd([0.0, 0.5], fd)
    array([[1.],
           [1.]])
    """
    basis, nvar = split_basis(fdobj)
    x = np.asarray(evalarg, dtype=float).ravel()
    lo, hi = domain_of(basis)
    if not np.all(np.isfinite(x)) or (x.size and (x.min() < lo or x.max() > hi)):
        raise ValueError(f"evalarg must be finite points inside the basis interval [{lo}, {hi}]")
    values = apply_lfd_matrix(basis, x, as_lfd(lfd))
    cube = coef_cube(fdobj)
    if nvar == 1 and not isinstance(fdobj.basis, VectorValuedBasis):
        return values @ cube[:, 0, :].T
    return np.einsum("pk,nvk->pnv", values, cube)


def _as_fd_or_basis(obj: object, name: str) -> tuple[Basis, NDArray[np.float64] | None]:
    if isinstance(obj, FDataBasis):
        basis, nvar = split_basis(obj)
        if nvar != 1 or isinstance(obj.basis, VectorValuedBasis):
            raise ValueError(
                f"{name} has several variables; inprod works on one variable at a time "
                "(take one with fd.coordinates[j])"
            )
        return basis, np.asarray(obj.coefficients, dtype=float)
    if isinstance(obj, Basis) and not isinstance(obj, VectorValuedBasis):
        return obj, None
    raise TypeError(f"{name} must be an FDataBasis or a scalar Basis; got {type(obj).__name__}")


def inprod(
    fdobj1: FDataBasis | Basis,
    fdobj2: FDataBasis | Basis | None = None,
    lfd1: int | LinearDifferentialOperator = 0,
    lfd2: int | LinearDifferentialOperator = 0,
    inprod: str = "exact",
) -> NDArray[np.float64]:
    """R's ``inprod``: matrix of ``integral (L1 x_i)(t) (L2 y_j)(t) dt``.

    Parameters
    ----------
    fdobj1, fdobj2 : FDataBasis or Basis
        Curves or bases (a basis stands for its basis functions). Without
        ``fdobj2`` R's "constant function" is used: the constant 1, but for a
        Fourier ``fdobj1`` R's one-function Fourier basis ``1/sqrt(width)``
        (so the result is the integral divided by ``sqrt(width)``, as in R).
    lfd1, lfd2 : int or LinearDifferentialOperator
        Operators applied to each side.
    inprod : {"exact", "r"}
        Exact integrals, or R fda 6.3.0's numerical ones.

    R's ``rng`` (integrate over a sub-interval) and ``wtfd`` (a weight
    function) are not supported: the integral is over the whole basis interval.

    Returns
    -------
    ndarray, shape (n1, n2)
        ``n`` is the number of curves of an FDataBasis, or of functions of a basis.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> b = FourierBasis((0, 1), 3)
    >>> np.round(inprod(b, b), 12)
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    mode = check_mode(inprod)
    basis1, coef1 = _as_fd_or_basis(fdobj1, "fdobj1")
    basis2, coef2 = (None, None) if fdobj2 is None else _as_fd_or_basis(fdobj2, "fdobj2")
    return cross(
        basis1,
        basis2,
        lfd1,
        lfd2,
        mode,
        None if coef1 is None else coef1.T,
        None if coef2 is None else coef2.T,
    )


def eval_penalty(
    basis: Basis | FDataBasis, lfd: int | LinearDifferentialOperator = 0, inprod: str = "exact"
) -> NDArray[np.float64]:
    """R's ``eval.penalty``: ``integral (L phi_j)(t) (L phi_k)(t) dt``, shape (K, K).

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> p = eval_penalty(FourierBasis((0, 2 * np.pi), 3), 1)
    >>> np.round(p, 12)
    array([[0., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    if isinstance(basis, FDataBasis):
        basis = split_basis(basis)[0]
    if not isinstance(basis, Basis) or isinstance(basis, VectorValuedBasis):
        raise TypeError(f"basis must be a scalar scikit-fda Basis; got {type(basis).__name__}")
    return penalty(basis, lfd, check_mode(inprod))


def mean_fd(fdobj: FDataBasis) -> FDataBasis:
    """R's ``mean.fd``: the curve whose coefficients are the mean coefficients (one sample).

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> fd = FDataBasis(FourierBasis((0, 1), 3), [[1.0, 2, 3], [3.0, 2, 1]])
    >>> mean_fd(fd).coefficients
    array([[2., 2., 2.]])
    """
    cube = coef_cube(fdobj)
    if cube.shape[0] < 1:
        raise ValueError("mean_fd needs at least one curve")
    return _like(fdobj, coef_mean(cube))


def center_fd(fdobj: FDataBasis) -> FDataBasis:
    """R's ``center.fd``: subtract the mean curve from every curve.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> fd = FDataBasis(FourierBasis((0, 1), 3), [[1.0, 2, 3], [3.0, 2, 1]])
    >>> center_fd(fd).coefficients
    array([[-1.,  0.,  1.],
           [ 1.,  0., -1.]])
    """
    cube = coef_cube(fdobj)
    return _like(fdobj, cube - coef_mean(cube))


def std_fd(fdobj: FDataBasis) -> FDataBasis:
    """R's ``std.fd``: pointwise standard deviation (divisor N - 1), refitted in the basis.

    As R: the curves are evaluated at ``max(201, 10 K + 1)`` equally spaced
    points, the standard deviation is taken point by point, and the result is
    projected on the basis by unpenalised least squares.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> fd = FDataBasis(FourierBasis((0, 1), 3), [[1.0, 0, 0], [3.0, 0, 0]])
    >>> float(np.round(eval_fd([0.3], std_fd(fd))[0, 0], 12))  # sd of 1 and 3
    1.414213562373
    """
    basis, nvar = split_basis(fdobj)
    if fdobj.n_samples < 2:
        raise ValueError("std_fd needs at least two curves (it divides by N - 1)")
    lo, hi = domain_of(basis)
    x = np.linspace(lo, hi, max(201, 10 * basis.n_basis + 1))
    values = eval_fd(x, fdobj)
    if values.ndim == 2:
        values = values[:, :, None]
    sd = values.std(axis=1, ddof=1)  # (n_points, nvar)
    phi = basis_matrix(basis, x)
    coefs, *_ = np.linalg.lstsq(phi, sd, rcond=None)  # (K, nvar)
    if nvar == 1 and not isinstance(fdobj.basis, VectorValuedBasis):
        return FDataBasis(basis, coefs.T)
    return fd_from_r(basis, coefs[:, None, :])
