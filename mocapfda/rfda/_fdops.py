"""Evaluation, inner products and summaries of fd objects: R's eval.basis, eval.fd,
predict.fd, deriv.fd, inprod, eval.penalty, mean.fd, center.fd and std.fd."""

from __future__ import annotations

import numpy as np
import scipy.sparse
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import real_array
from ._aliases import r_names
from ._bases import basis_matrix, domain_of
from ._exact import apply_lfd_matrix
from ._integrals import check_mode, check_rng, check_wtfd, cross, penalty
from ._kinds import kind_of
from ._layout import coef_cube, coef_mean, fd_from_r, split_basis
from ._lfd import as_lfd

__all__ = [
    "center_fd",
    "deriv_fd",
    "eval_basis",
    "eval_fd",
    "eval_penalty",
    "inprod",
    "mean_fd",
    "predict_fd",
    "project_basis",
    "std_fd",
]


def _like(fd: FDataBasis, cube: NDArray[np.float64]) -> FDataBasis:
    """An FDataBasis on fd's basis from a (ncurves, nvar, nbasis) coefficient cube."""
    return FDataBasis(fd.basis, cube.reshape(cube.shape[0], -1))


@r_names
def eval_fd(evalarg: ArrayLike, fdobj: FDataBasis, lfd: int | LinearDifferentialOperator = 0) -> NDArray[np.float64]:
    """R's ``eval.fd``: values of ``L x`` at points, in R's layout.

    Parameters
    ----------
    evalarg : array_like, shape (n_points,) or (n_points, n_curves)
        Points inside the basis interval. A matrix gives each curve its own
        points, **curve i at column i** (R's matrix ``evalarg``); NaN entries
        (padding for curves with fewer points) give NaN values.
    fdobj : FDataBasis
        Curves (a ``VectorValuedBasis`` for several variables).
    lfd : int or LinearDifferentialOperator
        Derivative order or operator applied before evaluating; its weights
        may be functions (see :func:`lfd`). R's name ``Lfdobj`` is accepted.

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
    >>> fd2 = FDataBasis(FourierBasis((0, 1), 3), [[1.0, 0, 0], [2.0, 0, 0]])
    >>> eval_fd([[0.1, 0.2], [0.3, np.nan]], fd2)  # curve i at column i
    array([[ 1.,  2.],
           [ 1., nan]])
    """
    basis, nvar = split_basis(fdobj)
    x = real_array(evalarg, "evalarg", what="a numeric array of points")
    if x.ndim == 2 and x.shape[1] == 1:
        x = x[:, 0]  # R: a one-column matrix is a vector
    if x.ndim > 2:
        raise ValueError(f"evalarg must be a vector or a (n_points, n_curves) matrix; got shape {x.shape}")
    lo, hi = domain_of(basis)
    finite = x[np.isfinite(x)]
    if x.ndim == 1 and finite.size != x.size:
        raise ValueError("evalarg contains NaN or infinite values (only a matrix evalarg may hold NaN padding)")
    if np.any(np.isinf(x)) or (finite.size and (finite.min() < lo or finite.max() > hi)):
        raise ValueError(f"evalarg must be finite points inside the basis interval [{lo}, {hi}]")
    op = as_lfd(lfd, "lfd")
    cube = coef_cube(fdobj)
    vector_valued = not (nvar == 1 and not isinstance(fdobj.basis, VectorValuedBasis))
    if x.ndim == 1:
        values = apply_lfd_matrix(basis, x, op)
        if not vector_valued:
            return values @ cube[:, 0, :].T
        return np.einsum("pk,nvk->pnv", values, cube)
    n_points, n_cols = x.shape
    if n_cols != cube.shape[0]:
        raise ValueError(
            f"a matrix evalarg needs one column per curve: it has {n_cols} columns but fdobj has {cube.shape[0]} curves"
        )
    ok = np.isfinite(x)
    if np.any(ok.sum(axis=0) == 0):
        raise ValueError(f"all values are NaN for curve(s) {np.flatnonzero(ok.sum(axis=0) == 0).tolist()}")
    mats = np.zeros((x.size, basis.n_basis))
    mats[ok.ravel()] = apply_lfd_matrix(basis, x[ok], op)
    out = np.einsum("pnk,nvk->pnv", mats.reshape(n_points, n_cols, -1), cube)
    out[~ok] = np.nan
    return out if vector_valued else out[:, :, 0]


@r_names(object="fdobj")
def predict_fd(
    fdobj: FDataBasis, newdata: ArrayLike | None = None, lfd: int | LinearDifferentialOperator = 0
) -> NDArray[np.float64]:
    """R's ``predict.fd``: :func:`eval_fd` with R's default points.

    Without ``newdata`` the curves are evaluated at the B-spline break points
    (R's ``unique(knots(basis, interior = FALSE))``), or at the two ends of the
    interval for other bases.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> fd = FDataBasis(BSplineBasis((0, 1), 5), [[1.0, 1.0, 1.0, 1.0, 1.0]])
    >>> predict_fd(fd).ravel().tolist()  # breaks 0, 0.5, 1 of a cubic 5-function basis
    [1.0, 1.0, 1.0]
    """
    if newdata is None:
        newdata = kind_of(split_basis(fdobj)[0]).breakpoints()
    return eval_fd(newdata, fdobj, lfd)


def project_basis(y: ArrayLike, argvals: ArrayLike, basis: Basis) -> NDArray[np.float64]:
    """R's ``project.basis`` (unpenalised): least-squares coefficients of ``y`` on ``basis``.

    ``y`` is points x curves (x variables), as R; the result is R's
    coefficient layout (nbasis, ncurves[, nvar]). Solved as R's ``symsolve``:
    a Cholesky factor of ``Phi'Phi``.
    """
    x = np.asarray(argvals, dtype=float).ravel()
    phi = basis_matrix(basis, x)
    bmat = phi.T @ phi
    bmat = (bmat + bmat.T) / 2.0
    yarr = np.asarray(y, dtype=float)
    if yarr.shape[0] != x.size:
        raise ValueError(f"y has {yarr.shape[0]} points but argvals has {x.size}")
    import scipy.linalg

    try:
        factor = scipy.linalg.cho_factor(bmat, lower=False)
    except np.linalg.LinAlgError:
        raise ValueError(
            "Phi'Phi is not positive definite: the points cannot identify the basis; use more points"
        ) from None
    flat = yarr.reshape(x.size, -1)
    coefs = scipy.linalg.cho_solve(factor, phi.T @ flat)
    return coefs.reshape((basis.n_basis,) + yarr.shape[1:])


@r_names(expr="fdobj")
def deriv_fd(fdobj: FDataBasis, lfd: int | LinearDifferentialOperator = 1) -> FDataBasis:
    """R's ``deriv.fd``: ``L x`` projected back on the **same** basis.

    As R: ``L x`` is evaluated at ``10 K + 1`` equally spaced points of the
    interval (K basis functions) and projected on the basis by least squares.
    So the result is an approximation of ``L x`` in ``x``'s basis (exact when
    ``L x`` lies in the basis, e.g. a Fourier basis and a constant-weight
    operator). scikit-fda's ``fd.derivative()`` instead returns the exact
    derivative in a *lower-order* B-spline basis; on B-splines the two differ
    (by about 3e-4 relative on growth-like data).

    Parameters
    ----------
    fdobj : FDataBasis
        Curves (several variables over a ``VectorValuedBasis`` too).
    lfd : int or LinearDifferentialOperator
        Derivative order or operator (weights may be functions); R's name
        ``Lfdobj`` is accepted. Default: the first derivative.

    Returns
    -------
    FDataBasis
        On ``fdobj``'s basis.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> fd = FDataBasis(FourierBasis((0, 2 * np.pi), 3), [[0.0, 1.0, 0.0]])  # sin(t)/sqrt(pi)
    >>> np.round(deriv_fd(fd).coefficients, 12) + 0.0  # its derivative cos(t)/sqrt(pi)
    array([[0., 0., 1.]])
    """
    basis, _ = split_basis(fdobj)
    lo, hi = domain_of(basis)
    x = np.linspace(lo, hi, 10 * basis.n_basis + 1)
    values = eval_fd(x, fdobj, lfd)
    coefs = project_basis(values, x, basis)
    if values.ndim == 2:
        return FDataBasis(fdobj.basis, coefs.T)
    return fd_from_r(basis, coefs)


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


@r_names
def inprod(
    fdobj1: FDataBasis | Basis,
    fdobj2: FDataBasis | Basis | None = None,
    lfd1: int | LinearDifferentialOperator = 0,
    lfd2: int | LinearDifferentialOperator = 0,
    inprod: str = "exact",
    rng: ArrayLike | None = None,
    wtfd: FDataBasis | float | None = 0,
) -> NDArray[np.float64]:
    """R's ``inprod``: matrix of ``integral (L1 x_i)(t) (L2 y_j)(t) w(t) dt`` over ``rng``.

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
    rng : (float, float), optional
        R's ``rng``: the limits of integration, inside ``fdobj1``'s interval
        (default: that interval).
    wtfd : FDataBasis or 0
        R's ``wtfd``: a one-curve weight function ``w`` on the same interval,
        or ``0`` (R's default) for none. R ignores a number here, so any
        number but 0 is refused: pass a constant function instead.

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
    >>> float(inprod(b, rng=(0, 0.5), inprod="exact")[0, 0])  # R: a Fourier fdobj1 alone meets 1/sqrt(width)
    0.5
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
        rng=check_rng(rng, basis1),
        wtfd=check_wtfd(wtfd, basis1),
    )


@r_names
def eval_penalty(
    basis: Basis | FDataBasis,
    lfd: int | LinearDifferentialOperator = 0,
    inprod: str = "exact",
    rng: ArrayLike | None = None,
) -> NDArray[np.float64]:
    """R's ``eval.penalty``: ``integral (L phi_j)(t) (L phi_k)(t) dt`` over ``rng``, shape (K, K).

    ``rng`` (R's; default the whole interval) is a sub-interval. With
    ``inprod="exact"`` it is integrated exactly for every basis; with
    ``inprod="r"`` it is passed on as R does, which uses it for B-spline
    bases only (R's Fourier, constant and monomial penalties are over the
    whole interval whatever ``rng`` says).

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
    return penalty(basis, lfd, check_mode(inprod), check_rng(rng, basis))


@r_names(returnMatrix="return_matrix")
def eval_basis(
    evalarg: ArrayLike,
    basis: Basis,
    lfd: int | LinearDifferentialOperator = 0,
    return_matrix: bool = False,
) -> NDArray[np.float64] | scipy.sparse.csr_array:
    """R's ``eval.basis(evalarg, basisobj, Lfdobj, returnMatrix)``: ``(L phi_j)(t_i)``, points x functions.

    Parameters
    ----------
    evalarg : array_like, shape (n_points,)
        Points inside the basis interval.
    basis : skfda Basis
        A scalar basis (R's name ``basisobj`` is accepted).
    lfd : int or LinearDifferentialOperator
        Derivative order or operator (weights may be functions); R's name ``Lfdobj``.
    return_matrix : bool
        R's ``returnMatrix``: True gives a scipy sparse matrix (R gives a
        ``Matrix`` object, sparse for B-splines).

    Returns
    -------
    ndarray or scipy.sparse.csr_array, shape (n_points, nbasis)

    Notes
    -----
    The values are the exact ones (as :func:`basis_matrix`). They agree with
    R's to rounding for Fourier, B-spline and constant bases and plain
    derivatives, except where R is wrong: R returns 1 for every derivative
    of a constant basis, and fda 6.3.0's monomial derivatives of order >= 2
    carry a wrong factor; :func:`mocapfda.rfda._rmode.r_eval_basis` keeps
    R's numbers there.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> eval_basis([0.0, 0.5, 1.0], BSplineBasis((0, 1), 3, order=2))
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    >>> eval_basis([2.0], BSplineBasis((0, 1), 3, order=2))
    Traceback (most recent call last):
    ...
    ValueError: evalarg must be finite points inside the basis interval [0.0, 1.0]; got values in [2.0, 2.0]
    """
    if isinstance(basis, FDataBasis) or not isinstance(basis, Basis) or isinstance(basis, VectorValuedBasis):
        raise TypeError(f"basis must be a scalar scikit-fda Basis; got {type(basis).__name__} (for curves use eval_fd)")
    x = np.atleast_1d(real_array(evalarg, "evalarg", what="a numeric vector of points"))
    if x.ndim == 2 and 1 in x.shape:
        x = x.ravel()  # R: a one-row or one-column matrix is a vector
    if x.ndim != 1:
        raise ValueError(f"evalarg must be a vector of points; got shape {x.shape}")
    lo, hi = domain_of(basis)
    if x.size and (not np.all(np.isfinite(x)) or x.min() < lo or x.max() > hi):
        raise ValueError(
            f"evalarg must be finite points inside the basis interval [{lo}, {hi}]; "
            f"got values in [{np.nanmin(x)}, {np.nanmax(x)}]"
        )
    if not isinstance(return_matrix, (bool, np.bool_)):
        raise TypeError(f"return_matrix must be True or False; got {type(return_matrix).__name__}")
    values = apply_lfd_matrix(basis, x, as_lfd(lfd, "lfd"))
    return scipy.sparse.csr_array(values) if return_matrix else values


@r_names(x="fdobj")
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


@r_names(x="fdobj")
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
