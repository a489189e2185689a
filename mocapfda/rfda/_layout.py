"""Conversion between scikit-fda's ``FDataBasis`` and R's coefficient layout.

R stores coefficients as (nbasis, ncurves) or, for several variables,
(nbasis, ncurves, nvar). scikit-fda stores (ncurves, nbasis), and several
variables as an ``FDataBasis`` over ``VectorValuedBasis([basis] * nvar)``
whose coefficient rows concatenate the variables' coefficients.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

__all__ = ["coef_cube", "coef_mean", "coefs_to_r", "fd_from_r", "split_basis"]


def split_basis(fd: FDataBasis) -> tuple[Basis, int]:
    """(component basis, number of variables) of an fd, checking the components agree."""
    if not isinstance(fd, FDataBasis):
        raise TypeError(f"expected a scikit-fda FDataBasis; got {type(fd).__name__}")
    basis = fd.basis
    if isinstance(basis, VectorValuedBasis):
        comps = list(basis.basis_list)
        if any(c != comps[0] for c in comps[1:]):
            raise ValueError(
                "the VectorValuedBasis has different component bases; R's multivariate fd "
                "needs one basis for all variables"
            )
        return comps[0], len(comps)
    if basis.dim_domain != 1 or basis.dim_codomain != 1:
        raise ValueError("only curves of one argument are supported")
    return basis, 1


def coef_cube(fd: FDataBasis) -> NDArray[np.float64]:
    """Coefficients as (ncurves, nvar, nbasis), a view of ``fd.coefficients`` when possible."""
    basis, nvar = split_basis(fd)
    coefs = np.asarray(fd.coefficients, dtype=float)
    return coefs.reshape(coefs.shape[0], nvar, basis.n_basis)


def coef_mean(cube: NDArray[np.float64]) -> NDArray[np.float64]:
    """Mean over curves of a (ncurves, nvar, nbasis) cube, shape (1, nvar, nbasis).

    One BLAS vector-matrix product: several times faster than
    ``cube.mean(axis=0)`` on many curves, whose reduction walks the short
    axis of a tall array.
    """
    n = cube.shape[0]
    return (np.ones(n) @ cube.reshape(n, -1) / n).reshape((1,) + cube.shape[1:])


def coefs_to_r(fd: FDataBasis) -> NDArray[np.float64]:
    """R's ``fd$coefs``: (nbasis, ncurves), or (nbasis, ncurves, nvar) for several variables.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> b = FourierBasis((0, 1), 3)
    >>> fd = fd_from_r(b, np.arange(12.0).reshape(3, 2, 2))
    >>> coefs_to_r(fd).shape
    (3, 2, 2)
    >>> bool(np.array_equal(coefs_to_r(fd), np.arange(12.0).reshape(3, 2, 2)))
    True
    """
    basis, nvar = split_basis(fd)
    cube = coef_cube(fd)
    if nvar == 1 and not isinstance(fd.basis, VectorValuedBasis):
        return cube[:, 0, :].T
    return np.transpose(cube, (2, 0, 1))


def fd_from_r(basis: Basis, coefs: ArrayLike) -> FDataBasis:
    """An ``FDataBasis`` from R's coefficient array.

    Parameters
    ----------
    basis : skfda Basis
        Scalar basis of every variable.
    coefs : array_like
        (nbasis,), (nbasis, ncurves) or (nbasis, ncurves, nvar) as in R; a 3-D
        array gives an ``FDataBasis`` over ``VectorValuedBasis([basis] * nvar)``.

    Returns
    -------
    FDataBasis

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> fd = fd_from_r(BSplineBasis((0, 1), 5), np.ones((5, 3)))
    >>> fd.n_samples, fd.coefficients.shape
    (3, (3, 5))
    """
    if not isinstance(basis, Basis) or isinstance(basis, VectorValuedBasis):
        raise TypeError("basis must be a scalar scikit-fda Basis (not a VectorValuedBasis)")
    arr = np.asarray(coefs, dtype=float)
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim not in (2, 3) or arr.shape[0] != basis.n_basis:
        raise ValueError(
            f"coefs must be (nbasis, ncurves[, nvar]) with nbasis = {basis.n_basis}; got shape {arr.shape}"
        )
    if arr.ndim == 2:
        return FDataBasis(basis, arr.T)
    nbasis, ncurves, nvar = arr.shape
    flat = np.transpose(arr, (1, 2, 0)).reshape(ncurves, nvar * nbasis)
    return FDataBasis(VectorValuedBasis([basis] * nvar), flat)
