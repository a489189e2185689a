"""What one ``fregress`` / ``fregress_cv`` / ``fperm_fd`` call would otherwise compute again and again.

``fregress_cv`` refits the regression once per left-out observation and ``fperm_fd`` once per
permutation; even one ``fregress`` takes the same fd product ``x_j * x_k`` on the same product basis
for every pair of covariates. What such a refit recomputes without need depends on the bases and the
grids alone, never on which observations are in: the basis values at a grid, the least-squares
projection on R's product basis (its normal matrix and Cholesky factor), the inner products of two
bases and the roughness penalties -- in ``inprod="r"`` mode R's numerical integrals, the costly ones.
A :class:`Work` keeps them for **one call** (it is made inside the call and dropped at its end), so a
result is the one the same operations give without it, bit for bit: the stored array is the one the
computation would return again. :mod:`._memo` keeps exact-mode matrices across calls; R's numerical
scheme is recomputed per call there, as R does, and that rule stays.

Entries are keyed on what defines them, not on objects' identity: a basis by its definition (scikit-fda
bases hash and compare by type, range, size and parameters; :func:`._memo._basis_key`), an operator by
its constant weights (:func:`._memo._lfd_key`; functional weights are not stored), a grid by its bytes,
an fdPar by its basis, operator and ``penmat``. So another basis, operator or grid can never meet an
entry of an earlier one. Stored arrays are read-only: a caller that changed one would change every later
fit's.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis

from . import _fdarith as fa
from ._bases import basis_matrix
from ._fdops import eval_penalty
from ._fdops import inprod as _ip
from ._fdpar import FdPar
from ._memo import _basis_key, _lfd_key

__all__ = ["Work"]


def _grid_key(x: NDArray[np.float64]) -> Hashable:
    arr = np.ascontiguousarray(x, dtype=float)
    return (arr.shape, arr.tobytes())


def _frozen(value: Any) -> Any:
    """Make stored arrays (also inside tuples, as a Cholesky factor's) read-only."""
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif isinstance(value, tuple):
        for part in value:
            _frozen(part)
    return value


class Work:
    """A store of basis-only quantities for the fits of one call (see the module docstring).

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> work = Work()
    >>> b = FourierBasis((0, 1), 5)
    >>> x = np.linspace(0, 1, 11)
    >>> work.basis_matrix(b, x) is work.basis_matrix(FourierBasis((0, 1), 5), x)  # the same definition
    True
    >>> work.basis_matrix(FourierBasis((0, 1), 5, period=2.0), x) is work.basis_matrix(b, x)  # another one
    False
    >>> bool(np.array_equal(work.basis_matrix(b, x), basis_matrix(b, x)))
    True
    """

    def __init__(self) -> None:
        self._store: dict[Hashable, Any] = {}
        self.computed = 0  # how many entries were computed (stored or not): what a test counts

    def once(self, key: tuple[Hashable | None, ...], compute: Callable[[], Any]) -> Any:
        """``compute()``, stored under ``key`` unless a part of the key is ``None`` (not rememberable)."""
        if any(part is None for part in key):
            self.computed += 1
            return compute()
        if key not in self._store:
            self.computed += 1
            self._store[key] = _frozen(compute())
        return self._store[key]

    def basis_matrix(self, basis: Basis, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """:func:`._bases.basis_matrix` of ``basis`` at ``x`` (points x functions)."""
        return self.once(("basis_matrix", _basis_key(basis), _grid_key(x)), lambda: basis_matrix(basis, x))

    def projector(self, basis: Basis, x: NDArray[np.float64], penalize: bool) -> tuple[NDArray, tuple[NDArray, bool]]:
        """The basis values and the Cholesky factor of :func:`._fdarith.project`'s normal matrix."""
        return self.once(
            ("projector", _basis_key(basis), _grid_key(x), bool(penalize)),
            lambda: fa.projector(basis, x, penalize, self),
        )

    def inprod(self, b1: Basis, b2: Basis, mode: str) -> NDArray[np.float64]:
        """R's ``inprod(basis1, basis2)`` of two bases (no operators, no weight) in ``mode``."""
        return self.once(("inprod", _basis_key(b1), _basis_key(b2), mode), lambda: _ip(b1, b2, inprod=mode))

    def eval_penalty(self, basis: Basis, lfd: int | LinearDifferentialOperator, mode: str) -> NDArray[np.float64]:
        """R's ``eval.penalty(basis, Lfd)`` in ``mode``."""
        return self.once(
            ("eval_penalty", _basis_key(basis), _lfd_key(lfd), mode), lambda: eval_penalty(basis, lfd, inprod=mode)
        )

    def fdpar_penalty(self, bp: FdPar, mode: str) -> NDArray[np.float64]:
        """:meth:`FdPar.penalty` (its ``penmat`` if it has one, as R's fRegress.fd)."""
        pen = "no penmat" if bp.penmat is None else ("penmat", _grid_key(np.asarray(bp.penmat, dtype=float)))
        return self.once(("fdpar_penalty", _basis_key(bp.basis), _lfd_key(bp.lfd), pen, mode), lambda: bp.penalty(mode))
