"""Exact Gram and penalty matrices remembered per (bases, operators).

They depend on nothing but the bases and the operators, and a B-spline
penalty by exact quadrature costs milliseconds: more than smoothing a
thousand curves. ``smooth_basis`` and ``pca_fd`` called again on the same
basis (a lambda search, a filter refitted per session, a benchmark) reuse
them. Only ``inprod="exact"`` is remembered (R's numerical scheme is
recomputed each time, as R does), and only operators with constant weights;
every call returns a fresh copy, so a caller may change what it gets.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis

from ._integrals import gram, penalty
from ._lfd import as_lfd, lfd_weights

__all__ = ["gram_memo", "penalty_memo"]

_SIZE = 32
_CACHE: OrderedDict[Hashable, NDArray[np.float64]] = OrderedDict()
_LOCK = threading.Lock()


def _basis_key(basis: Basis) -> Hashable | None:
    try:
        hash(basis)  # scikit-fda bases hash and compare by their definition
    except TypeError:
        return None
    return (type(basis), basis)


def _lfd_key(lfd: int | LinearDifferentialOperator) -> Hashable | None:
    try:
        return tuple(float(w) for w in lfd_weights(as_lfd(lfd)))
    except (TypeError, ValueError):  # functional weights: not remembered
        return None


def _remembered(key: tuple[Hashable | None, ...], compute: Callable[[], NDArray[np.float64]]) -> NDArray[np.float64]:
    if any(part is None for part in key):
        return compute()
    with _LOCK:
        hit = _CACHE.get(key)
        if hit is not None:
            _CACHE.move_to_end(key)
            return hit.copy()
    value = np.array(compute(), dtype=float)
    with _LOCK:
        _CACHE[key] = value
        while len(_CACHE) > _SIZE:
            _CACHE.popitem(last=False)
    return value.copy()


def penalty_memo(basis: Basis, lfd: int | LinearDifferentialOperator, mode: str) -> NDArray[np.float64]:
    """:func:`~._integrals.penalty`, remembered in exact mode.

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> b = BSplineBasis((0, 1), 8)
    >>> first = penalty_memo(b, 2, "exact")
    >>> first[0, 0] = -1.0  # a copy: the remembered matrix is untouched
    >>> bool(np.array_equal(penalty_memo(BSplineBasis((0, 1), 8), 2, "exact"), penalty(b, 2)))
    True
    """
    if mode != "exact":
        return penalty(basis, lfd, mode)
    return _remembered(("penalty", _basis_key(basis), _lfd_key(lfd)), lambda: penalty(basis, lfd, mode))


def gram_memo(b1: Basis, b2: Basis, mode: str) -> NDArray[np.float64]:
    """:func:`~._integrals.gram` of the functions themselves (no operator), remembered in exact mode."""
    if mode != "exact":
        return gram(b1, b2, 0, 0, mode)
    return _remembered(("gram", _basis_key(b1), _basis_key(b2)), lambda: gram(b1, b2, 0, 0, mode))
