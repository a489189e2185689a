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
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import real_array
from ._bases import domain_of
from ._exact import exact_gram
from ._kinds import kind_of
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
    if kind_of(b1).keep is not None or kind_of(b2).keep is not None:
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
    kind = kind_of(basis)
    full, keep = kind.full.basis, kind.keep
    if keep is None:
        return basis, coef
    sel = np.zeros((full.n_basis, keep.size))
    sel[keep, np.arange(keep.size)] = 1.0
    return full, sel if coef is None else sel @ coef


def check_rng(rng: object, basis: Basis, name: str = "rng") -> tuple[float, float] | None:
    """R's ``rng``: two increasing numbers inside the basis interval (None: the whole interval)."""
    if rng is None:
        return None
    lo, hi = domain_of(basis)
    arr = real_array(rng, name, what="two numbers (lower, upper)").ravel()
    if arr.shape != (2,) or not np.all(np.isfinite(arr)) or not arr[0] < arr[1]:
        raise ValueError(f"{name} must be two finite increasing numbers (lower, upper); got {rng!r}")
    if arr[0] < lo or arr[1] > hi:
        raise ValueError(
            f"{name} {(float(arr[0]), float(arr[1]))} lies outside the basis interval [{lo}, {hi}] "
            "(R: 'Limits of integration are inadmissible.'); integrate inside it"
        )
    return float(arr[0]), float(arr[1])


def check_wtfd(wtfd: object, basis: Basis) -> FDataBasis | None:
    """R's ``wtfd``: 0 (no weight) or one scalar function covering the basis interval."""
    if wtfd is None or (isinstance(wtfd, (int, float, np.integer, np.floating)) and wtfd == 0):
        return None
    if not isinstance(wtfd, FDataBasis):
        raise TypeError(
            f"wtfd must be 0 (no weight) or a one-curve FDataBasis (R's weight fd); got {type(wtfd).__name__}"
            + (
                ": R ignores a number other than 0 here, so pass a constant function as an FDataBasis"
                if isinstance(wtfd, (int, float))
                else ""
            )
        )
    if wtfd.n_samples != 1 or isinstance(wtfd.basis, VectorValuedBasis) or wtfd.dim_codomain != 1:
        raise ValueError(
            f"wtfd must be ONE scalar weight function; got {wtfd.n_samples} curve(s) with "
            f"{wtfd.dim_codomain} value(s) each: take one with wtfd[i]"
        )
    if domain_of(wtfd.basis) != domain_of(basis):
        raise ValueError(
            f"wtfd is defined on {domain_of(wtfd.basis)} but the curves on {domain_of(basis)}; "
            "give the weight a basis on the curves' interval"
        )
    return wtfd


def cross(
    b1: Basis,
    b2: Basis | None,
    lfd1: int | LinearDifferentialOperator = 0,
    lfd2: int | LinearDifferentialOperator = 0,
    mode: str = "exact",
    coef1: NDArray[np.float64] | None = None,
    coef2: NDArray[np.float64] | None = None,
    rng: tuple[float, float] | None = None,
    wtfd: FDataBasis | None = None,
) -> NDArray[np.float64]:
    """R's ``inprod(fdobj1, fdobj2, Lfd1, Lfd2, rng, wtfd)`` on fd objects.

    ``coef1``/``coef2`` are R-layout coefficients (nbasis, ncurves); ``None``
    means the basis functions themselves. ``b2=None`` is R's constant
    function. In mode "r" R integrates the fd objects themselves (its
    stopping rule looks at the curves' values), so the coefficients go to
    ``_rmode`` rather than multiplying a basis Gram matrix. ``rng``, ``wtfd``:
    checked by :func:`check_rng` and :func:`check_wtfd`.
    """
    op1, op2 = as_lfd(lfd1, "lfd1"), as_lfd(lfd2, "lfd2")
    full1, coef1 = _selection(b1, coef1)
    assert full1 is not None
    b1 = full1
    b2, coef2 = _selection(b2, coef2)
    if check_mode(mode) == "r":
        kwargs: dict[str, object] = {}
        if coef1 is not None:
            kwargs["coef1"] = coef1
        if coef2 is not None:
            kwargs["coef2"] = coef2
        if rng is not None:
            kwargs["rng"] = rng
        if wtfd is not None:
            kwargs["wtfd"] = wtfd
        return np.asarray(_rmode().r_inprod(b1, b2, op1, op2, **kwargs), dtype=float)
    mat = exact_gram(b1, kind_of(b1).unit_function() if b2 is None else b2, op1, op2, rng, wtfd)
    if coef1 is not None:
        mat = coef1.T @ mat
    if coef2 is not None:
        mat = mat @ coef2
    return mat


def penalty(
    basis: Basis,
    lfd: int | LinearDifferentialOperator = 0,
    mode: str = "exact",
    rng: tuple[float, float] | None = None,
) -> NDArray[np.float64]:
    """R's ``eval.penalty(basis, Lfd, rng)``: symmetric (K, K) penalty (Gram for ``lfd=0``).

    ``rng`` (default: the whole interval) is integrated exactly in mode
    "exact"; mode "r" passes it to R's scheme, which uses it for B-spline
    bases only (as R's ``eval.penalty``).
    """
    op = as_lfd(lfd)
    kind = kind_of(basis)
    full, keep = kind.full.basis, kind.keep
    if check_mode(mode) == "r":
        args = () if rng is None else (rng,)
        mat = np.asarray(_rmode().r_eval_penalty(full, op, *args), dtype=float)
    else:
        mat = exact_gram(full, full, op, op, rng)
    if keep is not None:  # R's eval.penalty: full penalty, then drop rows and columns
        mat = mat[np.ix_(keep, keep)]
    # R symmetrises too; it keeps Cholesky factorisations well defined.
    return (mat + mat.T) / 2.0
