"""Linear differential operators: R's ``int2Lfd``/``vec2Lfd`` on scikit-fda's operator."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FourierBasis

__all__ = ["as_lfd", "harmonic_acceleration", "lfd_weights"]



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
    if isinstance(period, FourierBasis):
        value = float(period.period)
    elif isinstance(period, Basis):
        raise TypeError("harmonic_acceleration takes a period or a FourierBasis; "
                        f"got a {type(period).__name__}: pass its period explicitly")
    else:
        value = float(period)
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"period must be a positive number; got {period!r}")
    omega = 2.0 * np.pi / value
    return LinearDifferentialOperator(weights=[0.0, omega**2, 0.0, 1.0])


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


def lfd_weights(lfd: LinearDifferentialOperator) -> NDArray[np.float64]:
    """Constant weights ``w_0 .. w_m`` of ``L = sum_d w_d D^d``.

    Raises a ``ValueError`` for operators with functional weights, which the
    exact integrals here do not support.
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
