"""One adapter per basis kind (see :mod:`._base`); importing a kind's module registers it."""

from . import _bspline, _constant, _dropind, _fourier, _monomial  # noqa: F401  (registration)
from ._base import KNOT_NUDGE, BasisKind, RInprod, kind_of
from ._dropind import DropIndBasis

__all__ = ["KNOT_NUDGE", "BasisKind", "DropIndBasis", "RInprod", "kind_of"]
