"""R's ``fdPar``: a basis, a roughness operator and a smoothing parameter."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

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
    """

    basis: Basis
    lfd: LinearDifferentialOperator
    lambda_: float


@r_names(fdobj="basis")
def fdpar(
    basis: Basis | FDataBasis,
    lfd: int | LinearDifferentialOperator | None = None,
    lambda_: float = 0.0,
) -> FdPar:
    """R's ``fdPar(basis, Lfdobj, lambda)``.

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
    return FdPar(basis=basis, lfd=op, lambda_=lam)


def as_fdpar(obj: FdPar | Basis | FDataBasis, name: str = "fdpar") -> FdPar:
    """R's ``fdParcheck``: a basis or fd becomes an unpenalised fdPar."""
    if isinstance(obj, FdPar):
        return obj
    if isinstance(obj, (Basis, FDataBasis)):
        return fdpar(obj)
    raise TypeError(f"{name} must be an FdPar (see fdpar()), a Basis or an FDataBasis; got {type(obj).__name__}")
