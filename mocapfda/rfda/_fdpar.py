"""R's ``fdPar``: a basis, a roughness operator and a smoothing parameter."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import real_array
from ._aliases import r_names
from ._kinds import kind_of
from ._lfd import as_lfd

__all__ = ["FdPar", "as_fdpar", "fdpar"]


@dataclass(frozen=True)
class FdPar:
    """A functional parameter: R's ``fdPar`` object.

    Attributes
    ----------
    basis : skfda Basis
        One-dimensional, scalar basis of the curves.
    lfd : LinearDifferentialOperator
        Roughness operator ``L``; the penalty is ``integral (L x)^2``.
    lambda_ : float
        Smoothing parameter (>= 0).
    penmat : ndarray of shape (K, K) or None
        R's ``penmat``: a penalty matrix to use instead of ``eval.penalty(basis, lfd)``.
    """

    basis: Basis
    lfd: LinearDifferentialOperator
    lambda_: float
    penmat: NDArray[np.float64] | None = field(default=None, compare=False)

    def penalty(self, mode: str = "exact") -> NDArray[np.float64]:
        """The roughness penalty matrix: ``penmat`` if given, else ``eval.penalty(basis, lfd)`` in ``mode``.

        R's ``smooth.basis`` takes it the same way. Returns a fresh copy.

        Examples
        --------
        >>> from skfda.representation.basis import BSplineBasis
        >>> float(fdpar(BSplineBasis((0, 1), 5), 2, penmat=np.eye(5)).penalty().trace())
        5.0
        """
        if self.penmat is not None:
            return self.penmat.copy()
        from ._memo import penalty_memo  # _memo computes through _integrals, which knows nothing of FdPar

        return penalty_memo(self.basis, self.lfd, mode)


@r_names(fdobj="basis")
def fdpar(
    basis: Basis | FDataBasis,
    lfd: int | LinearDifferentialOperator | None = None,
    lambda_: float = 0.0,
    penmat: ArrayLike | None = None,
) -> FdPar:
    """R's ``fdPar(basis, Lfdobj, lambda, penmat=)``.

    Parameters
    ----------
    basis : skfda Basis or FDataBasis
        The basis (an ``FDataBasis`` contributes its basis).
    lfd : int or LinearDifferentialOperator, optional
        Derivative order or operator (weights may be functions, see
        :func:`lfd`). R's names ``fdobj``, ``Lfdobj`` and ``lambda`` are
        accepted by keyword. ``None`` is R's default: harmonic
        acceleration ``omega^2 D + D^3`` with ``omega = 2 pi / width`` of the
        interval for a Fourier basis (R uses the interval width, which is the
        period unless one was set explicitly), ``D^(order-2)`` for a B-spline
        basis and ``D^0`` otherwise.
    lambda_ : float
        Smoothing parameter, >= 0. Its scale depends on the time units: with
        ``L = D^m`` rescaling time by ``s`` rescales the equivalent lambda by
        ``s^(2m-1)``.
    penmat : array_like of shape (K, K), optional
        R's ``penmat``: the penalty matrix :func:`smooth_basis` uses instead
        of ``eval_penalty(basis, lfd)`` (R checks only its size; so does
        this, plus that it is finite and symmetric).

    Returns
    -------
    FdPar

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> p = fdpar(FourierBasis((0, 1), 5), lambda_=1e-4)
    >>> [round(float(w), 4) for w in p.lfd.weights]
    [0.0, 39.4784, 0.0, 1.0]
    >>> fdpar(FourierBasis((0, 1), 5), lambda_=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: lambda_ must be a finite number >= 0; got -1.0
    """
    if isinstance(basis, FDataBasis):
        basis = basis.basis
    if isinstance(basis, VectorValuedBasis):
        raise TypeError(
            "fdpar takes the scalar basis of one variable; for several variables pass "
            "the common component basis (basis.basis_list[0])"
        )
    if not isinstance(basis, Basis):
        raise TypeError(f"basis must be a scikit-fda Basis or FDataBasis; got {type(basis).__name__}")
    if basis.dim_domain != 1 or basis.dim_codomain != 1:
        raise ValueError("basis must be one-dimensional and scalar-valued")
    kind = kind_of(basis)
    op = kind.default_lfd() if lfd is None else as_lfd(lfd)
    try:
        lam = float(lambda_)
    except (TypeError, ValueError):
        raise TypeError(f"lambda_ must be a number; got {type(lambda_).__name__}") from None
    if not np.isfinite(lam) or lam < 0:
        raise ValueError(f"lambda_ must be a finite number >= 0; got {lambda_!r}")
    kind.check_penalty_order(len(op.weights) - 1)
    return FdPar(basis=basis, lfd=op, lambda_=lam, penmat=None if penmat is None else _check_penmat(penmat, basis))


def _check_penmat(penmat: ArrayLike, basis: Basis) -> NDArray[np.float64]:
    mat = real_array(penmat, "penmat", what="a numeric (nbasis, nbasis) matrix")
    k = basis.n_basis
    if mat.shape != (k, k):
        raise ValueError(
            f"penmat must be nbasis x nbasis = ({k}, {k}) (R: 'Dimensions of PENMAT are not correct.'); got shape {mat.shape}"
        )
    if not np.all(np.isfinite(mat)):
        raise ValueError("penmat contains NaN or infinite values")
    if not np.allclose(mat, mat.T, rtol=1e-10, atol=1e-12 * float(np.abs(mat).max())):
        raise ValueError("penmat must be symmetric (a penalty c'Rc); symmetrise it with (R + R.T) / 2")
    out = np.array(mat, dtype=float)
    out.flags.writeable = False  # FdPar is frozen; penalty() hands out copies
    return out


def as_fdpar(obj: FdPar | Basis | FDataBasis, name: str = "fdpar") -> FdPar:
    """R's ``fdParcheck``: a basis or fd becomes an unpenalised fdPar."""
    if isinstance(obj, FdPar):
        return obj
    if isinstance(obj, (Basis, FDataBasis)):
        return fdpar(obj)
    raise TypeError(f"{name} must be an FdPar (see fdpar()), a Basis or an FDataBasis; got {type(obj).__name__}")
