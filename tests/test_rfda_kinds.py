"""The basis adapters of mocapfda.rfda._kinds: one per basis kind, looked up from the scikit-fda basis."""

from __future__ import annotations

import doctest
import importlib

import numpy as np
import numpy.polynomial.chebyshev as cheb
import pytest
from skfda.representation.basis import Basis, BSplineBasis, ConstantBasis, FourierBasis, MonomialBasis

from mocapfda.rfda import create_bspline_basis, eval_basis, eval_penalty, fdpar, inprod, smooth_basis
from mocapfda.rfda._kinds import BasisKind, kind_of
from mocapfda.rfda._kinds import _base as kinds_base
from mocapfda.rfda._kinds._bspline import BSplineKind
from mocapfda.rfda._kinds._constant import ConstantKind
from mocapfda.rfda._kinds._dropind import DropIndKind
from mocapfda.rfda._kinds._fourier import FourierKind
from mocapfda.rfda._kinds._monomial import MonomialKind


@pytest.mark.parametrize("name", ["_base", "_fourier", "_bspline", "_constant", "_monomial", "_dropind"])
def test_kind_doctests(name: str) -> None:
    module = importlib.import_module(f"mocapfda.rfda._kinds.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0


def test_each_scikit_fda_basis_finds_its_adapter() -> None:
    cases = [
        (FourierBasis((0, 1), 5), FourierKind, "fourier"),
        (BSplineBasis((0, 1), 6), BSplineKind, "bspline"),
        (ConstantBasis((0, 1)), ConstantKind, "const"),
        (MonomialBasis(domain_range=(0, 1), n_basis=3), MonomialKind, "monom"),
        (create_bspline_basis((0, 1), 6, dropind=[1]), DropIndKind, None),
    ]
    for basis, cls, r_type in cases:
        kind = kind_of(basis)
        assert type(kind) is cls and kind.r_type == r_type and kind.basis is basis
    dropped = kind_of(create_bspline_basis((0, 1), 6, dropind=[1, 6]))
    assert type(dropped.full) is BSplineKind and dropped.keep.tolist() == [1, 2, 3, 4]
    assert dropped.default_lfd().weights == dropped.full.default_lfd().weights  # R decides by the full basis


class _Chebyshev(Basis):
    """Chebyshev polynomials T_0 .. T_(K-1) on [-1, 1]: a basis kind rfda does not ship."""

    def __init__(self, n_basis: int):
        super().__init__(domain_range=(-1.0, 1.0), n_basis=n_basis)

    def _evaluate(self, eval_points):  # type: ignore[no-untyped-def]
        x = np.asarray(eval_points, dtype=float).ravel()
        return cheb.chebvander(x, self.n_basis - 1).T[:, :, None]


class _ChebyshevKind(BasisKind):
    """Its adapter: the one file a new basis needs (values in closed form, degree for exact quadrature)."""

    def values(self, x, deriv):  # type: ignore[no-untyped-def]
        eye = np.eye(self.nbasis)
        return np.column_stack([cheb.chebval(x, cheb.chebder(eye[j], deriv)) for j in range(self.nbasis)])

    def polynomial_degree(self) -> int:
        return self.nbasis - 1


def test_a_new_basis_is_one_adapter(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(kinds_base._REGISTRY, _Chebyshev, _ChebyshevKind)
    basis = _Chebyshev(6)
    assert type(kind_of(basis)) is _ChebyshevKind
    # its penalty, integrated by rfda's exact quadrature, equals numpy's exact polynomial integrals
    eye = np.eye(6)
    expected = np.empty((6, 6))
    for i in range(6):
        for j in range(6):
            prod = cheb.chebmul(cheb.chebder(eye[i], 2), cheb.chebder(eye[j], 2))
            anti = cheb.chebint(prod)
            expected[i, j] = cheb.chebval(1.0, anti) - cheb.chebval(-1.0, anti)
    np.testing.assert_allclose(eval_penalty(basis, 2), expected, rtol=1e-12, atol=1e-10)
    # smoothing works through the adapter: a cubic in the basis is reproduced
    t = np.linspace(-1, 1, 25)
    y = (t**3 - 0.5 * t)[:, None]
    fit = smooth_basis(t, y, fdpar(basis, 2, 1e-8))
    np.testing.assert_allclose(eval_basis(t, basis) @ fit.fd.coefficients[0], y[:, 0], atol=1e-6)
    # no R counterpart: mode "r" says so
    with pytest.raises(TypeError, match="_Chebyshev has no R fda counterpart"):
        inprod(basis, basis, inprod="r")


def test_an_unregistered_basis_gets_the_generic_adapter() -> None:
    kind = kind_of(_Chebyshev(4))
    assert type(kind) is BasisKind and kind.r_type is None and kind.polynomial_degree() is None
    # the generic values come from scikit-fda itself
    x = np.linspace(-1, 1, 7)
    np.testing.assert_allclose(kind.values(x, 0), cheb.chebvander(x, 3), atol=1e-14)
    assert list(kind.default_lfd().weights) == [1]  # R's int2Lfd(0)
