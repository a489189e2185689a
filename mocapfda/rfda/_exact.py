"""Exact inner products of (differentiated) basis functions.

* Fourier with Fourier of the same period: differentiation maps each
  sin/cos pair onto itself, so ``L phi = phi A`` for a coefficient matrix
  ``A``; with the period equal to the interval width the basis is
  orthonormal and the Gram matrix of ``L1 phi1, L2 phi2`` is ``A1' A2``
  (a closed form).
* Piecewise polynomials (B-splines): Gauss-Legendre on every knot interval
  with enough nodes to integrate the product polynomial exactly.
* Anything involving a Fourier basis otherwise: Gauss-Legendre on every knot
  interval with enough nodes for the oscillation (converges to rounding
  error well before the node count used here).
* Operators with functional weights (R's ``Lfd(m, list of fd)``): the same
  Gauss-Legendre rule, with the weights' break points added to the intervals
  and their polynomial degree / frequency added to the node count, so
  polynomial and B-spline weights are still integrated exactly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FourierBasis

from ._bases import (
    basis_matrix,
    breakpoints,
    domain_of,
    max_frequency,
    polynomial_degree,
)
from ._lfd import lfd_order, lfd_terms, lfd_weight_bases, lfd_weights, weight_values

__all__ = ["apply_lfd_matrix", "exact_gram"]

# Gauss-Legendre nodes beyond the oscillation count when a Fourier basis is
# involved: 20 extra nodes take the error of a band-limited integrand far
# below double rounding.
_EXTRA_NODES = 20


def apply_lfd_matrix(basis: Basis, x: NDArray[np.float64], lfd: LinearDifferentialOperator) -> NDArray[np.float64]:
    """``(L phi_j)(x_i)`` as an (n, nbasis) matrix; weights may be numbers or functions."""
    out = np.zeros((x.size, basis.n_basis))
    for order, weight in lfd_terms(lfd):
        w = weight_values(weight, x)
        out += (w if isinstance(w, float) else w[:, None]) * basis_matrix(basis, x, order)
    return out


def _fourier_lfd_coefs(basis: FourierBasis, lfd: LinearDifferentialOperator) -> NDArray[np.float64]:
    """Matrix ``A`` with ``L phi = phi A`` for a Fourier basis (columns: images of phi_j)."""
    weights = lfd_weights(lfd)
    nbasis = basis.n_basis
    omega = 2.0 * np.pi / float(basis.period)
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


def _orthonormal_fourier(basis: Basis) -> bool:
    if not isinstance(basis, FourierBasis):
        return False
    lo, hi = domain_of(basis)
    return bool(np.isclose(float(basis.period), hi - lo, rtol=1e-14, atol=0.0))


def _lowest_order(lfd: LinearDifferentialOperator) -> int:
    """The lowest derivative order among an operator's nonzero terms: it sets the degree of ``L phi``.

    ``vec2lfd([w0, 0])`` is ``D^2 + w0 D^0``: its image of a cubic B-spline is
    cubic, not linear, so sizing the rule from the highest order alone
    under-integrates it.
    """
    orders = [j for j, _ in lfd_terms(lfd)]
    return min(orders) if orders else lfd_order(lfd)


def _quadrature_nodes(
    b1: Basis, b2: Basis, d1: int, d2: int, weight_bases: tuple[Basis, ...] = ()
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss-Legendre nodes and weights on every knot interval, exact for the products of ``L phi``.

    ``d1``, ``d2``: the lowest derivative order of each operator's terms (see :func:`_lowest_order`).
    """
    lo, hi = domain_of(b1)
    brk = np.unique(np.concatenate([breakpoints(b) for b in (b1, b2, *weight_bases)]))
    brk = brk[(brk >= lo) & (brk <= hi)]
    brk = np.unique(np.concatenate([[lo], brk, [hi]]))
    p1, p2 = polynomial_degree(b1), polynomial_degree(b2)
    pw = [polynomial_degree(b) for b in weight_bases]
    if p1 is not None and p2 is not None and all(p is not None for p in pw):
        # a functional weight multiplies a lower derivative: bound the degree
        # of each side by the undifferentiated basis plus the weights' degree
        wdeg = sum(p for p in pw if p is not None)
        if weight_bases:
            degree = p1 + p2 + wdeg
        else:
            degree = max(p1 - d1, 0) + max(p2 - d2, 0)
        nodes = degree // 2 + 1
    else:
        width = float(np.max(np.diff(brk)))
        freq = max(max_frequency(b1), max_frequency(b2))
        if weight_bases:  # products of oscillations: frequencies add up
            freq = max_frequency(b1) + max_frequency(b2) + sum(max_frequency(b) for b in weight_bases)
        poly = (p1 or 0) + (p2 or 0) + sum(p or 0 for p in pw)
        nodes = int(np.ceil(freq * width)) + poly // 2 + _EXTRA_NODES
    t, w = np.polynomial.legendre.leggauss(nodes)
    left, right = brk[:-1], brk[1:]
    half = (right - left) / 2.0
    x = (left[:, None] + half[:, None] * (t[None, :] + 1.0)).ravel()
    wt = (half[:, None] * w[None, :]).ravel()
    return x, wt


def exact_gram(
    b1: Basis, b2: Basis, lfd1: LinearDifferentialOperator, lfd2: LinearDifferentialOperator
) -> NDArray[np.float64]:
    """``integral (L1 phi1_j)(t) (L2 phi2_k)(t) dt`` over the interval of ``b1``, shape (K1, K2)."""
    if domain_of(b1) != domain_of(b2):
        raise ValueError(
            f"the two bases are defined on different intervals {domain_of(b1)} and "
            f"{domain_of(b2)}; inner products need a common interval"
        )
    wbases = tuple(lfd_weight_bases(lfd1) + lfd_weight_bases(lfd2))
    if not wbases and _orthonormal_fourier(b1) and _orthonormal_fourier(b2) and b1.period == b2.period:
        a1 = _fourier_lfd_coefs(b1, lfd1)
        a2 = _fourier_lfd_coefs(b2, lfd2)
        k = min(b1.n_basis, b2.n_basis)
        return a1[:k].T @ a2[:k]
    x, wt = _quadrature_nodes(b1, b2, _lowest_order(lfd1), _lowest_order(lfd2), wbases)
    v1 = apply_lfd_matrix(b1, x, lfd1)
    v2 = apply_lfd_matrix(b2, x, lfd2)
    return v1.T @ (wt[:, None] * v2)
