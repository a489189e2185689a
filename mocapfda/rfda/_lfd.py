"""Linear differential operators: R's ``Lfd``/``int2Lfd``/``vec2Lfd`` on scikit-fda's operator.

R's ``Lfd(m, bwtlist)`` is ``L x = w_0 x + ... + w_(m-1) D^(m-1) x + D^m x``
with each ``w_j`` a number or a function (an fd object). scikit-fda's
``LinearDifferentialOperator(weights=[w_0, ..., w_(m-1), 1])`` means the same
operator, and its weights may be functions too, so it is used directly: a
functional weight is a one-curve ``FDataBasis``. There is no separate operator
class here, so every function that takes an operator takes these.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import real_number

__all__ = [
    "as_lfd",
    "harmonic_acceleration",
    "int2lfd",
    "lfd",
    "lfd_terms",
    "lfd_weight_bases",
    "lfd_weights",
    "vec2lfd",
    "weight_values",
]

Weight = float | FDataBasis


def _check_weight(weight: object, j: int) -> Weight:
    """A number or a one-curve scalar FDataBasis (R's fd weight), else a clear error."""
    if isinstance(weight, FDataBasis):
        if weight.n_samples != 1 or isinstance(weight.basis, VectorValuedBasis) or weight.dim_codomain != 1:
            raise ValueError(
                f"weight {j} must be ONE scalar function (a one-curve FDataBasis); "
                f"got {weight.n_samples} curve(s) with {weight.dim_codomain} value(s) each"
            )
        return weight
    if isinstance(weight, (bool, np.bool_)) or not isinstance(weight, numbers.Real):
        raise TypeError(
            f"weight {j} must be a number or a one-curve FDataBasis (R's fd weight); got {type(weight).__name__}"
        )
    if not np.isfinite(float(weight)):
        raise ValueError(f"weight {j} must be finite; got {weight!r}")
    return float(weight)


def lfd(nderiv: int, bwtlist: Sequence[float | FDataBasis | None] | None = None) -> LinearDifferentialOperator:
    """R's ``Lfd(nderiv, bwtlist)``: ``L x = sum_j w_j D^j x + D^m x``.

    Parameters
    ----------
    nderiv : int
        Order ``m`` of the leading derivative (its weight is 1, as in R).
    bwtlist : sequence of length ``nderiv``, optional
        Weights ``w_0 .. w_(m-1)``: numbers, one-curve ``FDataBasis`` functions
        (R's fd weights) or ``None`` for zero. Default: all zero, i.e. ``D^m``.

    Returns
    -------
    LinearDifferentialOperator
        Works wherever an operator is taken: :func:`eval_fd`, :func:`deriv_fd`,
        :func:`eval_penalty`, :func:`inprod`, :func:`fdpar`, smoothing and
        ``pca_fd``, in both ``inprod`` modes.

    Examples
    --------
    >>> from skfda.representation.basis import FDataBasis, MonomialBasis
    >>> w0 = FDataBasis(MonomialBasis(domain_range=(0, 1), n_basis=2), [[0.0, 1.0]])  # w0(t) = t
    >>> op = lfd(2, [w0, None])  # t x + D^2 x
    >>> len(op.weights), float(op.weights[2])
    (3, 1.0)
    >>> lfd(2, [1.0])
    Traceback (most recent call last):
    ...
    ValueError: bwtlist must have nderiv = 2 entries (weights of D^0 .. D^1); got 1
    """
    if isinstance(nderiv, (bool, np.bool_)) or not isinstance(nderiv, (int, np.integer)) or nderiv < 0:
        raise ValueError(f"nderiv must be a non-negative integer; got {nderiv!r}")
    m = int(nderiv)
    if bwtlist is None:
        return LinearDifferentialOperator(m)
    if isinstance(bwtlist, (FDataBasis, numbers.Real)):
        bwtlist = [bwtlist]
    items = list(bwtlist)
    if len(items) != m:
        raise ValueError(f"bwtlist must have nderiv = {m} entries (weights of D^0 .. D^{m - 1}); got {len(items)}")
    weights = [0.0 if w is None else _check_weight(w, j) for j, w in enumerate(items)]
    return LinearDifferentialOperator(weights=[*weights, 1.0])


def int2lfd(m: int | LinearDifferentialOperator = 0) -> LinearDifferentialOperator:
    """R's ``int2Lfd``: the operator ``D^m`` (an operator passes through unchanged).

    Examples
    --------
    >>> [float(w) for w in int2lfd(2).weights]
    [0.0, 0.0, 1.0]
    >>> int2lfd(-1)
    Traceback (most recent call last):
    ...
    ValueError: m is a derivative order and must be >= 0; got -1
    """
    return as_lfd(m, "m")


def vec2lfd(bwtvec: ArrayLike, rangeval: ArrayLike = (0.0, 1.0)) -> LinearDifferentialOperator:
    """R's ``vec2Lfd``: constant weights ``bwtvec = (w_0, .., w_(m-1))`` and ``D^m`` with ``m = len(bwtvec)``.

    ``rangeval`` is checked as R does but does not change the operator
    (constant weights are the same on every interval).

    Examples
    --------
    >>> op = vec2lfd([0.0, (2 * np.pi) ** 2, 0.0])  # harmonic acceleration, period 1
    >>> [round(float(w), 4) for w in op.weights]
    [0.0, 39.4784, 0.0, 1.0]
    """
    if isinstance(bwtvec, LinearDifferentialOperator):
        return bwtvec
    arr = np.asarray(bwtvec, dtype=float)
    if arr.ndim > 2 or (arr.ndim == 2 and 1 not in arr.shape):
        raise ValueError(f"bwtvec must be a vector of constant weights; got shape {arr.shape}")
    rng = np.asarray(rangeval, dtype=float).ravel()
    if rng.shape != (2,) or not rng[0] < rng[1]:
        raise ValueError(f"rangeval must be two increasing numbers; got {rangeval!r}")
    arr = arr.ravel()
    if not np.all(np.isfinite(arr)):
        raise ValueError("bwtvec must contain finite numbers")
    if arr.size == 0:
        return LinearDifferentialOperator(0)
    return LinearDifferentialOperator(weights=[*(float(v) for v in arr), 1.0])


def harmonic_acceleration(period: float | Basis) -> LinearDifferentialOperator:
    """The harmonic acceleration operator ``omega^2 D + D^3``, ``omega = 2 pi / period``.

    It annihilates ``1, sin(omega t), cos(omega t)``, so penalising it shrinks a
    curve towards a pure first harmonic rather than towards a constant.

    Parameters
    ----------
    period : float or FourierBasis
        The period; for a ``FourierBasis`` its ``period`` is used.

    Returns
    -------
    LinearDifferentialOperator
        Constant weights ``(0, omega**2, 0, 1)`` on ``D^0 .. D^3``.

    Examples
    --------
    >>> op = harmonic_acceleration(2 * np.pi)
    >>> [float(w) for w in op.weights]
    [0.0, 1.0, 0.0, 1.0]
    """
    own = _basis_period(period) if isinstance(period, Basis) else None
    if own is not None:
        value = own
    elif isinstance(period, Basis):
        raise TypeError(
            "harmonic_acceleration takes a period or a FourierBasis; "
            f"got a {type(period).__name__}: pass its period explicitly"
        )
    else:
        value = real_number(period, "period", hint="; pass the period of the curves, e.g. 100 for 0..100 %")
    if value <= 0:
        raise ValueError(f"period must be a positive number; got {period!r}")
    omega = 2.0 * np.pi / value
    return LinearDifferentialOperator(weights=[0.0, omega**2, 0.0, 1.0])


def _basis_period(basis: Basis) -> float | None:
    from ._kinds import kind_of  # the kinds import this module

    return kind_of(basis).period


def as_lfd(lfd: object, name: str = "lfd") -> LinearDifferentialOperator:
    """An int (derivative order) or an operator, as a scikit-fda operator (R's ``int2Lfd``)."""
    if isinstance(lfd, LinearDifferentialOperator):
        return lfd
    if isinstance(lfd, (bool, np.bool_)) or not isinstance(lfd, (int, np.integer)):
        raise TypeError(
            f"{name} must be a non-negative int (derivative order) or a "
            f"skfda LinearDifferentialOperator; got {type(lfd).__name__}"
        )
    if lfd < 0:
        raise ValueError(f"{name} is a derivative order and must be >= 0; got {lfd}")
    return LinearDifferentialOperator(int(lfd))


def lfd_terms(op: LinearDifferentialOperator) -> list[tuple[int, Weight]]:
    """The nonzero terms ``(j, w_j)`` of ``L = sum_j w_j D^j``; ``w_j`` a float or a one-curve FDataBasis."""
    terms: list[tuple[int, Weight]] = []
    for j, weight in enumerate(op.weights):
        w = _check_weight(weight, j)
        if isinstance(w, FDataBasis):
            if np.any(np.asarray(w.coefficients) != 0.0):
                terms.append((j, w))
        elif w != 0.0:
            terms.append((j, w))
    return terms


def lfd_weight_bases(op: LinearDifferentialOperator) -> list[Basis]:
    """Bases of the functional weights of an operator (empty for constant weights)."""
    return [w.basis for _, w in lfd_terms(op) if isinstance(w, FDataBasis)]


def lfd_order(op: LinearDifferentialOperator) -> int:
    """Highest derivative order of the operator."""
    return len(op.weights) - 1


def weight_values(weight: Weight, x: NDArray[np.float64]) -> NDArray[np.float64] | float:
    """A weight at points ``x``: the number itself, or the function's values (shape (n,))."""
    if not isinstance(weight, FDataBasis):
        return float(weight)
    from ._bases import basis_matrix, domain_of

    lo, hi = domain_of(weight.basis)
    if x.size and (x.min() < lo - 1e-10 * (hi - lo) or x.max() > hi + 1e-10 * (hi - lo)):
        raise ValueError(
            f"a weight function of the operator is defined on [{lo}, {hi}] but is needed on "
            f"[{x.min()}, {x.max()}]; give the weight a basis covering the curves' interval"
        )
    return basis_matrix(weight.basis, np.clip(x, lo, hi)) @ np.asarray(weight.coefficients[0], dtype=float)


def lfd_weights(lfd: LinearDifferentialOperator) -> NDArray[np.float64]:
    """Constant weights ``w_0 .. w_m`` of ``L = sum_d w_d D^d``.

    Raises a ``ValueError`` for operators with functional weights (see
    :func:`lfd_terms` for those).
    """
    try:
        weights = lfd.constant_weights()
    except (TypeError, ValueError):  # functional weights do not form a numeric array
        weights = None
    if weights is None:
        raise ValueError(
            "only linear differential operators with constant weights are supported; "
            "build it as LinearDifferentialOperator(weights=[w0, w1, ...]) with numbers"
        )
    return np.atleast_1d(np.asarray(weights, dtype=float))
