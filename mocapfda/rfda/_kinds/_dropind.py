"""Bases with some functions left out: R's ``dropind``.

scikit-fda bases have no ``dropind``, so :class:`DropIndBasis` keeps the full
basis and the indices kept; its adapter answers every question from the full
basis's adapter and selects, which is what R does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis

from ._base import BasisKind, kind_of, register


class DropIndBasis(Basis):
    """A basis with some functions left out: R's ``dropind``.

    scikit-fda bases have no ``dropind``, so this thin wrapper keeps the full
    basis (``full``) and the 0-based indices kept (``keep``). Its functions are
    ``full``'s functions ``keep``; every rfda function (evaluation, Gram and
    penalty matrices in both ``inprod`` modes, smoothing, PCA) works on it by
    computing on ``full`` and selecting, which is what R does.

    Build it with ``create_bspline_basis(..., dropind=)``,
    ``create_fourier_basis(..., dropind=)`` or :func:`drop_basis`.
    """

    def __init__(self, full: Basis, keep: ArrayLike):
        keep_arr = np.asarray(keep, dtype=int).ravel()
        if isinstance(full, DropIndBasis):
            raise TypeError("full must be a basis without dropind")
        self.full = full
        self.keep = tuple(int(k) for k in keep_arr)
        super().__init__(domain_range=full.domain_range, n_basis=len(self.keep))

    @property
    def dropind(self) -> tuple[int, ...]:
        """R's 1-based ``dropind``."""
        return tuple(i + 1 for i in range(self.full.n_basis) if i not in self.keep)

    def _evaluate(self, eval_points):  # type: ignore[no-untyped-def]
        values = self.full(eval_points)  # (nbasis_full, n_points, 1)
        return values[list(self.keep)]

    def _derivative_basis_and_coefs(self, coefs, order):  # type: ignore[no-untyped-def]
        full_coefs = np.zeros((coefs.shape[0], self.full.n_basis))
        full_coefs[:, list(self.keep)] = coefs
        return self.full._derivative_basis_and_coefs(full_coefs, order)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, DropIndBasis) and other.full == self.full and other.keep == self.keep

    def __hash__(self) -> int:
        return hash((self.full, self.keep))

    def __repr__(self) -> str:
        return f"DropIndBasis({self.full!r}, dropind={list(self.dropind)})"


@register(DropIndBasis)
class DropIndKind(BasisKind):
    """Adapter of :class:`DropIndBasis`: the full basis's answers, restricted to the kept functions.

    Matrices are selected from the full basis's by the callers that need the
    full one too (``_integrals``: R's ``inprod`` evaluates the kept functions
    as the full basis times a 0/1 coefficient matrix); R mode has no direct
    counterpart (``r_type`` None).

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> kind = DropIndKind(DropIndBasis(BSplineBasis((0, 1), 4, order=2), keep=[1, 2]))
    >>> kind.values(np.array([0.0, 0.5, 1.0]), 0).round(4).tolist()
    [[0.0, 0.0], [0.5, 0.5], [0.0, 0.0]]
    >>> kind.keep.tolist(), type(kind.full).__name__
    ([1, 2], 'BSplineKind')
    """

    basis: DropIndBasis

    def __init__(self, basis: DropIndBasis):
        super().__init__(basis)
        self._full = kind_of(basis.full)

    @property
    def full(self) -> BasisKind:
        return self._full

    @property
    def keep(self) -> NDArray[np.int_]:
        return np.asarray(self.basis.keep, dtype=int)

    @property
    def period(self) -> float | None:
        return self._full.period

    def values(self, x: NDArray[np.float64], deriv: int) -> NDArray[np.float64]:
        return self._full.values(x, deriv)[:, list(self.basis.keep)]

    def breakpoints(self) -> NDArray[np.float64]:
        return self._full.breakpoints()

    def polynomial_degree(self) -> int | None:
        return self._full.polynomial_degree()

    def max_frequency(self) -> float:
        return self._full.max_frequency()

    def unit_function(self) -> Basis:
        return self._full.unit_function()

    def r_unit_function(self) -> Basis:
        return self._full.r_unit_function()

    def default_lfd(self) -> LinearDifferentialOperator:
        """R decides by the basis type, dropind or not."""
        return self._full.default_lfd()

    def check_penalty_order(self, nderiv: int) -> None:
        self._full.check_penalty_order(nderiv)
