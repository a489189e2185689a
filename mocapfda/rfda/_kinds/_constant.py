"""The constant basis: the one function 1 (R's ``create.constant.basis``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from skfda.representation.basis import ConstantBasis

from ._base import BasisKind, RInprod, register

if TYPE_CHECKING:
    from .._rmode import _RLfd


@register(ConstantBasis)
class ConstantKind(BasisKind):
    """Adapter of scikit-fda's ``ConstantBasis``; exact-mode values come from scikit-fda itself.

    Examples
    --------
    >>> kind = ConstantKind(ConstantBasis((0, 2)))
    >>> kind.values(np.array([0.5, 1.5]), 0).ravel().tolist(), kind.polynomial_degree()
    ([1.0, 1.0], 0)
    """

    r_type = "const"

    def polynomial_degree(self) -> int:
        return 0

    def r_values(self, x: NDArray[np.float64], nderiv: int) -> NDArray[np.float64]:
        """R ignores the derivative order for this basis (here and in ``eval.penalty``)."""
        return np.ones((x.size, 1))

    def r_penalty(self, lfd: _RLfd, rng: tuple[float, float], numeric: RInprod) -> NDArray[np.float64]:
        """R's ``eval.penalty``: the width of the basis range as a 1 x 1 matrix, whatever the operator."""
        return np.array([[self.rangeval[1] - self.rangeval[0]]])
