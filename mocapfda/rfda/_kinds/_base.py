"""What rfda asks of a basis, answered once per basis kind.

Each kind of scikit-fda basis that rfda supports has one adapter class, in
one file of this package, holding all of that kind's maths: its values and
derivatives, the facts exact quadrature needs (break points, polynomial
degree, frequency), closed-form Gram matrices, R's default roughness
operator, and R fda 6.3.0's own evaluation and penalty (``inprod="r"``).
The rest of rfda asks the adapter (:func:`kind_of`) instead of switching on
the basis type, so a new basis is one file and one line in ``__init__``.

The adapters are internal and made on the fly from the user's scikit-fda
basis: users keep passing scikit-fda's own basis objects.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, ConstantBasis

if TYPE_CHECKING:  # only for annotations: _rmode imports this package
    from .._rmode import _RLfd

__all__ = ["KNOT_NUDGE", "BasisKind", "RInprod", "kind_of", "register"]

# R moves the inner ends of sub-ranges this far away from repeated knots.
KNOT_NUDGE = 1e-10

# R's numerical inner product inprod(basis, basis, L, L, rng), handed in by
# _rmode so that the kinds need not import the Romberg engine.
RInprod = Callable[["BasisKind", "_RLfd", tuple[float, float]], NDArray[np.float64]]

_REGISTRY: dict[type, type[BasisKind]] = {}


def register(skfda_type: type) -> Callable[[type[BasisKind]], type[BasisKind]]:
    """Class decorator: the adapter of bases of ``skfda_type`` (and its subclasses)."""

    def deco(cls: type[BasisKind]) -> type[BasisKind]:
        _REGISTRY[skfda_type] = cls
        return cls

    return deco


def kind_of(basis: Basis) -> BasisKind:
    """The adapter of a one-dimensional scikit-fda basis.

    The most specific registered class in the basis's MRO wins; a basis of
    an unregistered type gets the generic adapter (exact mode through
    scikit-fda's own evaluation, no R counterpart).

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> kind_of(FourierBasis((0, 2), 3)).period
    2.0
    """
    for cls in type(basis).__mro__:
        adapter = _REGISTRY.get(cls)
        if adapter is not None:
            return adapter(basis)
    return BasisKind(basis)


class BasisKind:
    """The generic adapter: what every kind answers, with the defaults of a smooth, non-periodic basis.

    Parameters
    ----------
    basis : skfda Basis
        One-dimensional, scalar-valued.
    """

    #: R's ``basisobj$type`` ("fourier", "bspline", "const", "monom"); None: no R counterpart.
    r_type: ClassVar[str | None] = None

    def __init__(self, basis: Basis):
        self.basis = basis

    # ------------------------------------------------------------ shared facts

    @property
    def rangeval(self) -> tuple[float, float]:
        """The (lower, upper) interval."""
        ((lo, hi),) = self.basis.domain_range
        return float(lo), float(hi)

    @property
    def nbasis(self) -> int:
        """Number of functions."""
        return int(self.basis.n_basis)

    @property
    def full(self) -> BasisKind:
        """The adapter of the basis before any ``dropind`` (itself here)."""
        return self

    @property
    def keep(self) -> NDArray[np.int_] | None:
        """0-based indices of ``full``'s functions kept (None: all of them)."""
        return None

    @property
    def period(self) -> float | None:
        """The period of a periodic basis, else None."""
        return None

    @property
    def norder(self) -> int:
        """B-spline order (R's ``norder``); 0 for other kinds."""
        return 0

    @property
    def r_params(self) -> tuple[float, ...]:
        """R's ``basisobj$params`` (period, interior breaks or exponents)."""
        return ()

    # ------------------------------------------------------------ exact mode

    def values(self, x: NDArray[np.float64], deriv: int) -> NDArray[np.float64]:
        """Values of the functions' ``deriv``-th derivative at ``x``, points x functions."""
        # No closed form known here: scikit-fda's derivative of the identity-coefficient fd.
        from skfda.representation.basis import FDataBasis

        funcs = FDataBasis(self.basis, np.eye(self.nbasis))
        if deriv:
            funcs = funcs.derivative(order=int(deriv))
        return np.asarray(funcs(x))[:, :, 0].T

    def breakpoints(self) -> NDArray[np.float64]:
        """Points where the functions lose smoothness, with the ends."""
        return np.array(self.rangeval)

    def polynomial_degree(self) -> int | None:
        """Degree of the polynomial pieces, or None if the functions are not piecewise polynomial."""
        return None

    def max_frequency(self) -> float:
        """Largest angular frequency of the functions (0 if they do not oscillate)."""
        return 0.0

    def closed_gram(
        self, other: BasisKind, lfd1: LinearDifferentialOperator, lfd2: LinearDifferentialOperator
    ) -> NDArray[np.float64] | None:
        """``integral (L1 phi_j)(L2 psi_k)`` in closed form, or None to integrate numerically.

        Only asked for operators with constant weights.
        """
        return None

    def unit_function(self) -> Basis:
        """R's stand-in for "the constant function" of ``inprod(fdobj)`` on this basis's interval."""
        return ConstantBasis(domain_range=self.rangeval)

    def r_unit_function(self) -> Basis:
        """The same stand-in as R's ``inprod`` builds it (``inprod="r"``)."""
        return self.unit_function()

    # ------------------------------------------------------------ fdPar

    def default_lfd(self) -> LinearDifferentialOperator:
        """R's ``fdPar`` default operator for this kind: ``int2Lfd(0)``."""
        return LinearDifferentialOperator(0)

    def check_penalty_order(self, nderiv: int) -> None:
        """Raise if a roughness penalty of derivative ``nderiv`` cannot smooth this basis."""

    # ------------------------------------------------------------ R mode

    def r_values(self, x: NDArray[np.float64], nderiv: int) -> NDArray[np.float64]:
        """R's ``getbasismatrix(x, basisobj, nderiv)``, in R's operation order."""
        raise self._no_r()

    def r_penalty(self, lfd: _RLfd, rng: tuple[float, float], numeric: RInprod) -> NDArray[np.float64]:
        """R's ``eval.penalty(basisobj, Lfdobj, rng)`` before it symmetrises."""
        raise self._no_r()

    def r_knot_splits(self) -> list[float]:
        """R's ``knotmultchk``: where R's ``inprod`` splits the range (repeated knots)."""
        return []

    def _no_r(self, name: str = "basis") -> TypeError:
        return TypeError(
            f"{name}: {type(self.basis).__name__} has no R fda counterpart here; use "
            "FourierBasis, BSplineBasis, ConstantBasis or MonomialBasis.",
        )
