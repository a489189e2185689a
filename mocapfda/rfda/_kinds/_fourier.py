"""Fourier bases: ``1/sqrt(T), sin(k w t)/sqrt(T/2), cos(k w t)/sqrt(T/2)``, ``w = 2 pi / T``.

scikit-fda and R fda mean the same functions, in the same order
(const, sin1, cos1, sin2, ...), with an odd count and no shift by the range
start; they differ only in rounding (R forms ``(w t) k``, scikit-fda
``(w k) t``), which :meth:`FourierKind.r_values` reproduces.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FourierBasis

from ._base import BasisKind, RInprod, register

if TYPE_CHECKING:
    from .._rmode import _RLfd


@register(FourierBasis)
class FourierKind(BasisKind):
    """Adapter of scikit-fda's ``FourierBasis`` (R's ``create.fourier.basis``).

    Examples
    --------
    >>> kind = FourierKind(FourierBasis((0, 1), 3))
    >>> kind.values(np.array([0.0, 0.25]), 0).round(4)
    array([[1.    , 0.    , 1.4142],
           [1.    , 1.4142, 0.    ]])
    >>> kind.default_lfd().weights[1] == (2 * np.pi) ** 2  # harmonic acceleration
    True
    """

    r_type = "fourier"
    basis: FourierBasis

    @property
    def period(self) -> float:
        return float(self.basis.period)

    @property
    def r_params(self) -> tuple[float, ...]:
        return (self.period,)

    # ------------------------------------------------------------ exact mode

    def values(self, x: NDArray[np.float64], deriv: int) -> NDArray[np.float64]:
        """Closed form: the d-th derivative of ``sin(a x)`` is ``a^d sin(a x + d pi / 2)``; same for cos."""
        period = self.period
        omega = 2.0 * np.pi / period
        out = np.empty((x.size, self.nbasis))
        out[:, 0] = 0.0 if deriv else 1.0 / np.sqrt(period)
        k = np.arange(1, (self.nbasis - 1) // 2 + 1)
        if k.size:
            freq = k * omega
            arg = np.multiply.outer(x, freq) + deriv * np.pi / 2.0
            scale = np.sqrt(2.0 / period) * freq**deriv
            out[:, 1::2] = np.sin(arg) * scale
            out[:, 2::2] = np.cos(arg) * scale
        return out

    def max_frequency(self) -> float:
        return 2.0 * np.pi / self.period * ((self.nbasis - 1) // 2)

    def _orthonormal(self) -> bool:
        lo, hi = self.rangeval
        return bool(np.isclose(self.period, hi - lo, rtol=1e-14, atol=0.0))

    def closed_gram(
        self, other: BasisKind, lfd1: LinearDifferentialOperator, lfd2: LinearDifferentialOperator
    ) -> NDArray[np.float64] | None:
        """``A1' A2`` when both bases are orthonormal (period = width) with the same period.

        Differentiation maps each sin/cos pair onto itself, so ``L phi = phi A``.
        """
        if not (isinstance(other, FourierKind) and self._orthonormal() and other._orthonormal()):
            return None
        if self.basis.period != other.basis.period:
            return None
        a1 = self._lfd_coefs(lfd1)
        a2 = other._lfd_coefs(lfd2)
        k = min(self.nbasis, other.nbasis)
        return a1[:k].T @ a2[:k]

    def _lfd_coefs(self, lfd: LinearDifferentialOperator) -> NDArray[np.float64]:
        """Matrix ``A`` with ``L phi = phi A`` (columns: images of phi_j)."""
        from .._lfd import lfd_weights

        weights = lfd_weights(lfd)
        nbasis = self.nbasis
        omega = 2.0 * np.pi / self.period
        a = np.zeros((nbasis, nbasis))
        a[0, 0] = weights[0]
        for k in range(1, (nbasis - 1) // 2 + 1):
            s, c = 2 * k - 1, 2 * k
            freq = k * omega
            # D^d [sin, cos] = freq^d [[cos(d pi/2), -sin(d pi/2)], [sin(d pi/2), cos(d pi/2)]] in (sin, cos) coords
            for order, weight in enumerate(weights):
                if weight == 0.0:
                    continue
                cs, sn = np.cos(order * np.pi / 2.0), np.sin(order * np.pi / 2.0)
                cs, sn = round(cs), round(sn)  # exact 0/+-1
                f = weight * freq**order
                a[s, s] += f * cs
                a[c, s] += f * sn
                a[s, c] += -f * sn
                a[c, c] += f * cs
        return a

    def unit_function(self) -> Basis:
        """R integrates ``inprod(fdobj)`` against ``create.fourier.basis(range, 1)``: ``1/sqrt(width)``."""
        lo, hi = self.rangeval
        return FourierBasis(domain_range=(lo, hi), n_basis=1, period=hi - lo)

    # ------------------------------------------------------------ fdPar

    def default_lfd(self) -> LinearDifferentialOperator:
        """Harmonic acceleration; R's fdPar takes omega from the width of rangeval, not the period."""
        from .._lfd import harmonic_acceleration

        lo, hi = self.rangeval
        return harmonic_acceleration(hi - lo)

    # ------------------------------------------------------------ R mode

    def r_values(self, x: NDArray[np.float64], nderiv: int) -> NDArray[np.float64]:
        """R's ``fourier(x, nbasis, period, nderiv)``, same operation order."""
        period = self.period
        nbasis = self.nbasis + 1 - self.nbasis % 2  # R makes the count odd
        omega = 2 * np.pi / period
        omegax = omega * x
        k = np.arange(1, (nbasis - 1) // 2 + 1, dtype=float)
        args = omegax[:, None] * k[None, :]  # R: outer(omegax, k)
        mat = np.zeros((x.size, nbasis))
        if nderiv == 0:
            mat[:, 0] = 1 / np.sqrt(2)
            mat[:, 1::2] = np.sin(args)
            mat[:, 2::2] = np.cos(args)
        else:
            sign = -1.0 if (nderiv // 2) % 2 else 1.0  # (-1)^mval
            fac = sign * (k * omega) ** nderiv
            if nderiv % 2 == 0:
                mat[:, 1::2] = fac * np.sin(args)
                mat[:, 2::2] = fac * np.cos(args)
            else:
                mat[:, 1::2] = fac * np.cos(args)
                mat[:, 2::2] = -fac * np.sin(args)
        return mat / np.sqrt(period / 2)

    def r_penalty(self, lfd: _RLfd, rng: tuple[float, float], numeric: RInprod) -> NDArray[np.float64]:
        """R's ``fourierpen``: closed-form diagonal or numerical ``inprod``; ``rng`` is not used (R's eval.penalty)."""
        width = self.rangeval[1] - self.rangeval[0]
        period = self.period
        ratio = width / period
        if ratio == round(ratio) and lfd.is_integer:
            nbasis = self.nbasis + 1 - self.nbasis % 2
            if nbasis < 3:
                raise ValueError(
                    "R's fourierpen fails for a 1-function Fourier basis "
                    "(seq(2, 0, 2) is an error); use at least 3 functions.",
                )
            omega = 2 * np.pi / period
            halfper = period / 2
            pendiag = np.zeros(nbasis)
            pendiag[0] = period / 2.0 if lfd.nderiv == 0 else 0.0
            j = np.arange(2, nbasis, 2, dtype=float)  # R's 1-based sin columns
            fac = halfper * (j * omega / 2) ** (2 * lfd.nderiv)
            pendiag[1::2] = fac
            pendiag[2::2] = fac
            # the integral over ONE period, whatever the number of periods
            return np.diag(2 * pendiag / period)
        return numeric(self, lfd, self.rangeval)
