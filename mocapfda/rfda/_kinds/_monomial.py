"""Monomial bases ``1, t, ..., t^(K-1)`` (not shifted, as R's ``create.monomial.basis``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from skfda.representation.basis import MonomialBasis

from ._base import BasisKind, RInprod, register

if TYPE_CHECKING:
    from .._rmode import _RLfd


def monomialpen(exponents: NDArray, nderiv: int, rng: tuple[float, float]) -> NDArray[np.float64]:
    """R's ``monomialpen``: closed form, derivative order only (no weights)."""
    e = np.asarray(exponents, dtype=float)
    fac = np.ones_like(e)
    if nderiv > 0:
        fac = e.copy()
        for k in range(2, nderiv + 1):
            fac = fac * (e - k + 1)
    ipow = e[:, None] + e[None, :] - 2 * nderiv + 1
    with np.errstate(divide="ignore", invalid="ignore"):
        vals = (rng[1] ** ipow - rng[0] ** ipow) * fac[:, None] * fac[None, :] / ipow
    ok = (e[:, None] >= nderiv) & (e[None, :] >= nderiv)
    return np.where(ok, vals, 0.0)


@register(MonomialBasis)
class MonomialKind(BasisKind):
    """Adapter of scikit-fda's ``MonomialBasis``; exact-mode values come from scikit-fda itself.

    Examples
    --------
    >>> kind = MonomialKind(MonomialBasis(domain_range=(0, 1), n_basis=4))
    >>> kind.values(np.array([1.0]), 2)  # the second derivatives of 1, t, t^2, t^3 at 1
    array([[0., 0., 2., 6.]])
    >>> kind.r_values(np.array([1.0]), 2)  # fda 6.3.0's, with its factor d (d - 2)
    array([[0., 0., 0., 3.]])
    """

    r_type = "monom"

    @property
    def r_params(self) -> tuple[float, ...]:
        """R's exponents ``0, 1, ..., K - 1``."""
        return tuple(float(e) for e in range(self.nbasis))

    def polynomial_degree(self) -> int:
        return self.nbasis - 1

    def r_values(self, x: NDArray[np.float64], nderiv: int) -> NDArray[np.float64]:
        """R's ``monomial(x, exponents, nderiv)`` including its derivative factor.

        fda 6.3.0 multiplies ``degree * (degree-2) * ... * (degree-nderiv)``
        (it skips ``degree-1``); we keep that so the results match R.
        """
        exps = np.asarray(self.r_params)
        if nderiv == 0:
            return x[:, None] ** exps[None, :]
        fac = exps.copy()
        for ideriv in range(2, nderiv + 1):
            fac = fac * (exps - ideriv)
        mat = np.zeros((x.size, exps.size))
        keep = nderiv <= exps
        mat[:, keep] = fac[keep] * x[:, None] ** (exps[keep] - nderiv)
        return mat

    def r_penalty(self, lfd: _RLfd, rng: tuple[float, float], numeric: RInprod) -> NDArray[np.float64]:
        """R's ``monomialpen`` over the basis range (R's eval.penalty does not pass ``rng`` on)."""
        return monomialpen(np.asarray(self.r_params), lfd.nderiv, self.rangeval)
