"""Exact inner products of (differentiated) basis functions.

* Closed forms where a basis kind has one (``closed_gram`` of its adapter in
  :mod:`._kinds`: Fourier with Fourier of the same period, orthonormal).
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
from skfda.representation.basis import Basis, FDataBasis

from ._bases import basis_matrix, domain_of
from ._kinds import kind_of
from ._lfd import lfd_order, lfd_terms, lfd_weight_bases, weight_values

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


def _lowest_order(lfd: LinearDifferentialOperator) -> int:
    """The lowest derivative order among an operator's nonzero terms: it sets the degree of ``L phi``.

    ``vec2lfd([w0, 0])`` is ``D^2 + w0 D^0``: its image of a cubic B-spline is
    cubic, not linear, so sizing the rule from the highest order alone
    under-integrates it.
    """
    orders = [j for j, _ in lfd_terms(lfd)]
    return min(orders) if orders else lfd_order(lfd)


def _quadrature_nodes(
    b1: Basis,
    b2: Basis,
    d1: int,
    d2: int,
    weight_bases: tuple[Basis, ...] = (),
    rng: tuple[float, float] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss-Legendre nodes and weights on every knot interval of ``rng``, exact for the products of ``L phi``.

    ``d1``, ``d2``: the lowest derivative order of each operator's terms (see :func:`_lowest_order`).
    ``weight_bases``: bases of functions multiplying the integrand (operator weights, ``inprod``'s
    ``wtfd``). ``rng``: a sub-interval (default: the interval of ``b1``).
    """
    lo, hi = domain_of(b1) if rng is None else rng
    k1, k2 = kind_of(b1), kind_of(b2)
    kw = [kind_of(b) for b in weight_bases]
    brk = np.unique(np.concatenate([k.breakpoints() for k in (k1, k2, *kw)]))
    brk = brk[(brk >= lo) & (brk <= hi)]
    brk = np.unique(np.concatenate([[lo], brk, [hi]]))
    p1, p2 = k1.polynomial_degree(), k2.polynomial_degree()
    pw = [k.polynomial_degree() for k in kw]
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
        freq = max(k1.max_frequency(), k2.max_frequency())
        if weight_bases:  # products of oscillations: frequencies add up
            freq = k1.max_frequency() + k2.max_frequency() + sum(k.max_frequency() for k in kw)
        poly = (p1 or 0) + (p2 or 0) + sum(p or 0 for p in pw)
        nodes = int(np.ceil(freq * width)) + poly // 2 + _EXTRA_NODES
    t, w = np.polynomial.legendre.leggauss(nodes)
    left, right = brk[:-1], brk[1:]
    half = (right - left) / 2.0
    x = (left[:, None] + half[:, None] * (t[None, :] + 1.0)).ravel()
    wt = (half[:, None] * w[None, :]).ravel()
    return x, wt


def exact_gram(
    b1: Basis,
    b2: Basis,
    lfd1: LinearDifferentialOperator,
    lfd2: LinearDifferentialOperator,
    rng: tuple[float, float] | None = None,
    wtfd: FDataBasis | None = None,
) -> NDArray[np.float64]:
    """``integral (L1 phi1_j)(t) (L2 phi2_k)(t) w(t) dt`` over ``rng`` (default: the interval of ``b1``), (K1, K2).

    ``wtfd``: a one-curve weight function ``w`` (default 1).
    """
    if domain_of(b1) != domain_of(b2):
        raise ValueError(
            f"the two bases are defined on different intervals {domain_of(b1)} and "
            f"{domain_of(b2)}; inner products need a common interval"
        )
    if rng is not None and tuple(rng) == domain_of(b1):
        rng = None
    wbases = tuple(lfd_weight_bases(lfd1) + lfd_weight_bases(lfd2))
    if wtfd is not None:
        wbases = (*wbases, wtfd.basis)
    if not wbases and rng is None:
        closed = kind_of(b1).closed_gram(kind_of(b2), lfd1, lfd2)
        if closed is not None:
            return closed
    x, wt = _quadrature_nodes(b1, b2, _lowest_order(lfd1), _lowest_order(lfd2), wbases, rng)
    v1 = apply_lfd_matrix(b1, x, lfd1)
    v2 = apply_lfd_matrix(b2, x, lfd2)
    if wtfd is not None:
        v2 = np.asarray(weight_values(wtfd, x))[:, None] * v2
    return v1.T @ (wt[:, None] * v2)
