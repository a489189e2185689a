"""The one place every Gram, penalty and cross-product matrix comes from.

``inprod="exact"`` uses :mod:`._exact`; ``inprod="r"`` reproduces R fda 6.3.0's
own numerical scheme through :mod:`._rmode` (R's ``inprod`` for cross
products of two bases, R's ``eval.penalty`` for penalty and Gram matrices),
so that callers only choose *which R quantity* they need.

Bases with ``dropind`` (:class:`._bases.DropIndBasis`) are handled here once:
every matrix is computed on the full basis and the kept functions selected
(R's ``eval.penalty`` does the same; R's ``inprod`` evaluates the kept
functions, which in mode "r" is the full basis times a 0/1 coefficient
matrix, giving R's numbers bit for bit).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis

from ._bases import undrop
from ._exact import exact_gram
from ._lfd import as_lfd

__all__ = ["InprodMode", "check_mode", "cross", "gram", "penalty"]

InprodMode = Literal["exact", "r"]


def check_mode(mode: object) -> str:
    """Validate the ``inprod`` switch."""
    if mode not in ("exact", "r"):
        raise ValueError(
            f"inprod must be 'exact' (closed forms / exact quadrature) or 'r' "
            f"(R fda 6.3.0's numerical scheme); got {mode!r}"
        )
    return str(mode)


def _rmode():  # imported lazily: it is optional and written separately
    try:
        from . import _rmode as module
    except ImportError as exc:  # pragma: no cover - depends on the checkout
        raise NotImplementedError(
            "inprod='r' needs mocapfda.rfda._rmode, which is not available in this installation; use inprod='exact'"
        ) from exc
    return module


def gram(
    b1: Basis,
    b2: Basis,
    lfd1: int | LinearDifferentialOperator = 0,
    lfd2: int | LinearDifferentialOperator = 0,
    mode: str = "exact",
) -> NDArray[np.float64]:
    """R's ``inprod(basis1, basis2, Lfd1, Lfd2)``: (K1, K2) matrix of inner products."""
    if isinstance(undrop(b1)[1], np.ndarray) or isinstance(undrop(b2)[1], np.ndarray):
        return cross(b1, b2, lfd1, lfd2, mode)
    op1, op2 = as_lfd(lfd1, "lfd1"), as_lfd(lfd2, "lfd2")
    if check_mode(mode) == "r":
        return np.asarray(_rmode().r_inprod(b1, b2, op1, op2), dtype=float)
    return exact_gram(b1, b2, op1, op2)


def _selection(
    basis: Basis | None, coef: NDArray[np.float64] | None
) -> tuple[Basis | None, NDArray[np.float64] | None]:
    """A dropind basis as (full basis, full-basis R-layout coefficients); others unchanged."""
    if basis is None:
        return None, coef
    full, keep = undrop(basis)
    if keep is None:
        return basis, coef
    sel = np.zeros((full.n_basis, keep.size))
    sel[keep, np.arange(keep.size)] = 1.0
    return full, sel if coef is None else sel @ coef


def _unit_function_basis(basis: Basis) -> Basis:
    """R's stand-in for "the constant function" in ``inprod(fdobj)``.

    R integrates against ``create.fourier.basis(range, 1)`` (the function
    ``1/sqrt(width)``) for a Fourier ``fdobj`` and against the constant 1
    otherwise; both modes follow R here.
    """
    from skfda.representation.basis import ConstantBasis, FourierBasis

    from ._bases import domain_of

    lo, hi = domain_of(basis)
    if isinstance(basis, FourierBasis):
        return FourierBasis(domain_range=(lo, hi), n_basis=1, period=hi - lo)
    return ConstantBasis(domain_range=(lo, hi))


def cross(
    b1: Basis,
    b2: Basis | None,
    lfd1: int | LinearDifferentialOperator = 0,
    lfd2: int | LinearDifferentialOperator = 0,
    mode: str = "exact",
    coef1: NDArray[np.float64] | None = None,
    coef2: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """R's ``inprod(fdobj1, fdobj2, Lfd1, Lfd2)`` on fd objects.

    ``coef1``/``coef2`` are R-layout coefficients (nbasis, ncurves); ``None``
    means the basis functions themselves. ``b2=None`` is R's constant
    function. In mode "r" R integrates the fd objects themselves (its
    stopping rule looks at the curves' values), so the coefficients go to
    ``_rmode`` rather than multiplying a basis Gram matrix.
    """
    op1, op2 = as_lfd(lfd1, "lfd1"), as_lfd(lfd2, "lfd2")
    full1, coef1 = _selection(b1, coef1)
    assert full1 is not None
    b1 = full1
    b2, coef2 = _selection(b2, coef2)
    if check_mode(mode) == "r":
        kwargs = {}
        if coef1 is not None:
            kwargs["coef1"] = coef1
        if coef2 is not None:
            kwargs["coef2"] = coef2
        return np.asarray(_rmode().r_inprod(b1, b2, op1, op2, **kwargs), dtype=float)
    mat = exact_gram(b1, _unit_function_basis(b1) if b2 is None else b2, op1, op2)
    if coef1 is not None:
        mat = coef1.T @ mat
    if coef2 is not None:
        mat = mat @ coef2
    return mat


def penalty(basis: Basis, lfd: int | LinearDifferentialOperator = 0, mode: str = "exact") -> NDArray[np.float64]:
    """R's ``eval.penalty(basis, Lfd)``: symmetric (K, K) penalty (Gram for ``lfd=0``)."""
    op = as_lfd(lfd)
    full, keep = undrop(basis)
    if check_mode(mode) == "r":
        mat = np.asarray(_rmode().r_eval_penalty(full, op), dtype=float)
    else:
        mat = exact_gram(full, full, op, op)
    if keep is not None:  # R's eval.penalty: full penalty, then drop rows and columns
        mat = mat[np.ix_(keep, keep)]
    # R symmetrises too; it keeps Cholesky factorisations well defined.
    return (mat + mat.T) / 2.0
