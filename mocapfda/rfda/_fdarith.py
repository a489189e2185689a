"""R fda's fd arithmetic and weighted inner products, as fRegress and its relatives use them.

R's ``fRegress`` forms its normal equations from fd *products* (``xfd * yfd``), their
``sum`` over replications and ``inprod(basis1, basis2, 0, 0, rng, wtfd)`` with that
sum as a weight function; ``fRegress.CV`` adds and subtracts fd objects on different
bases. R's fd arithmetic has no public counterpart in :mod:`mocapfda.rfda` (fd objects
have no R-style ``*``, ``+``, ``-``, ``sum``), so it lives here, written from R's
documented algorithm; the weighted integral itself is rfda's ``inprod(wtfd=)``:

- ``times``/``plus``/``minus`` (R's ``times.fd``, ``plus.fd``, ``minus.fd``): both
  sides evaluated on ``seq(range, length = neval)`` and projected by least squares on
  R's *product basis* (``*.basisfd``); ``plus``/``minus`` on different bases add R's
  small ridge (``project.basis(..., penalize = TRUE)``: ``1e-4 trace(B) / trace(P)``
  times the Gram matrix), which moves the result by about 1e-4 relative -- so it is
  reproduced, not improved.
- ``weighted_inprod`` (R's ``inprod`` with ``wtfd``): in ``"r"`` mode :func:`mocapfda.rfda.inprod`
  with ``wtfd=`` and ``inprod="r"`` (R's trapezoid refinement with polynomial extrapolation, stopped at a
  1e-4 relative correction, so it keeps R's integration error of 1e-6..1e-8); ``"exact"`` mode takes the
  weight as a *function* (the true sum of products, not R's projection of it) and integrates by
  Gauss-Legendre quadrature on the union of the B-spline break points (exact for piecewise
  polynomials, to rounding for Fourier terms).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from skfda.representation.basis import (
    Basis,
    BSplineBasis,
    ConstantBasis,
    FDataBasis,
    FourierBasis,
)

from ._bases import basis_matrix
from ._fdops import eval_penalty
from ._fdops import inprod as _inprod

if TYPE_CHECKING:  # the store imports this module
    from ._fregress_work import Work


def rangeval(basis: Basis) -> tuple[float, float]:
    lo, hi = basis.domain_range[0]
    return float(lo), float(hi)


def interior_knots(basis: BSplineBasis) -> list[float]:
    knots = [float(k) for k in basis.knots]
    return knots[1:-1]


def same_basis(b1: Basis, b2: Basis) -> bool:
    """R's ``==.basisfd``: type, range, nbasis and parameters."""
    if type(b1) is not type(b2) or rangeval(b1) != rangeval(b2) or b1.n_basis != b2.n_basis:
        return False
    if isinstance(b1, BSplineBasis):
        assert isinstance(b2, BSplineBasis)
        return interior_knots(b1) == interior_knots(b2) and b1.order == b2.order
    if isinstance(b1, FourierBasis):
        assert isinstance(b2, FourierBasis)
        return float(b1.period) == float(b2.period)
    return True


def product_basis(b1: Basis, b2: Basis) -> Basis:
    """R's ``*.basisfd``: the basis R projects a product (or a sum on different bases) on."""
    r1, r2 = rangeval(b1), rangeval(b2)
    if r1 != r2:
        raise ValueError(f"the fd objects have different ranges {r1} and {r2}; R's product needs equal ranges")
    if isinstance(b1, ConstantBasis):
        return b2
    if isinstance(b2, ConstantBasis):
        return b1
    if isinstance(b1, BSplineBasis) and isinstance(b2, BSplineBasis):
        k1, k2 = interior_knots(b1), interior_knots(b2)
        allknots: list[float] = []
        for u in sorted(set(k1) | set(k2)):
            allknots += [u] * max(k1.count(u), k2.count(u))
        order = min(b1.order + b2.order - 1, 20)
        return BSplineBasis(r1, order=order, knots=[r1[0], *allknots, r1[1]])
    if isinstance(b1, FourierBasis) and isinstance(b2, FourierBasis) and float(b1.period) == float(b2.period):
        return FourierBasis(r1, n_basis=b1.n_basis + b2.n_basis - 1, period=float(b1.period))
    if isinstance(b1, BSplineBasis) or isinstance(b2, BSplineBasis):
        order = 8
        for b in (b1, b2):
            if isinstance(b, BSplineBasis):
                order = min(b.order + 2, order)
    else:
        order = min(8, b1.n_basis + b2.n_basis)
    return BSplineBasis(r1, n_basis=max(b1.n_basis + b2.n_basis, order + 1), order=order)


def coefs(fd: FDataBasis) -> NDArray[np.float64]:
    """R's coefficient matrix (nbasis, ncurves) of a one-variable fd."""
    return np.asarray(fd.coefficients, dtype=float).T


def fd_of(basis: Basis, coef: NDArray[np.float64]) -> FDataBasis:
    """An fd from R's (nbasis, ncurves) coefficients."""
    return FDataBasis(basis, np.asarray(coef, dtype=float).reshape(basis.n_basis, -1).T)


def _phi(basis: Basis, x: NDArray[np.float64], work: Work | None) -> NDArray[np.float64]:
    return basis_matrix(basis, x) if work is None else work.basis_matrix(basis, x)


def values(fd: FDataBasis, x: NDArray[np.float64], work: Work | None = None) -> NDArray[np.float64]:
    """``eval.fd(x, fd)``: (n_points, ncurves); ``work`` keeps the basis values for the next fit."""
    return _phi(fd.basis, x, work) @ coefs(fd)


def projector(
    basis: Basis, x: NDArray[np.float64], penalize: bool = False, work: Work | None = None
) -> tuple[NDArray[np.float64], tuple[NDArray[np.float64], bool]]:
    """:func:`project`'s basis values and Cholesky factor: they depend on the basis and the points alone."""
    phi = _phi(basis, x, work)
    bmat = phi.T @ phi
    if penalize:
        pen = eval_penalty(basis, 0, inprod="r")
        pen = pen + 1e-10 * pen.max() * np.eye(pen.shape[0])
        bmat = bmat + (1e-4 * np.trace(bmat) / np.trace(pen)) * pen
    bmat = (bmat + bmat.T) / 2  # symsolve symmetrises
    return phi, scipy.linalg.cho_factor(bmat)


def project(
    y: NDArray[np.float64], x: NDArray[np.float64], basis: Basis, penalize: bool = False, work: Work | None = None
) -> NDArray:
    """R's ``project.basis`` (``symsolve`` of the normal equations, R's optional small ridge).

    With ``work`` (one call's store, :class:`._fregress_work.Work`) the factor is taken once per
    basis and grid: the same numbers, since the same factor solves the same right-hand side.
    """
    phi, factor = projector(basis, x, penalize) if work is None else work.projector(basis, x, penalize)
    return scipy.linalg.cho_solve(factor, phi.T @ y)


def _broadcast(c1: NDArray, c2: NDArray) -> tuple[NDArray, NDArray]:
    """R's replication rule: one curve against N repeats the one."""
    n1, n2 = c1.shape[1], c2.shape[1]
    if n1 == 1 and n2 > 1:
        c1 = np.repeat(c1, n2, axis=1)
    elif n2 == 1 and n1 > 1:
        c2 = np.repeat(c2, n1, axis=1)
    elif n1 != n2:
        raise ValueError(f"the fd objects have {n1} and {n2} curves; R needs equal numbers (or one)")
    return c1, c2


def times(fd1: FDataBasis, fd2: FDataBasis, work: Work | None = None) -> FDataBasis:
    """R's ``times.fd(e1, e2)`` for two one-variable fd objects (``work``: as :func:`project`)."""
    c1, c2 = _broadcast(coefs(fd1), coefs(fd2))
    basis = product_basis(fd1.basis, fd2.basis)
    lo, hi = rangeval(fd1.basis)
    x = np.linspace(lo, hi, max(10 * max(fd1.basis.n_basis, fd2.basis.n_basis) + 1, 201))
    prod = (_phi(fd1.basis, x, work) @ c1) * (_phi(fd2.basis, x, work) @ c2)
    return fd_of(basis, project(prod, x, basis, work=work))


def scale(fd: FDataBasis, fac: NDArray[np.float64] | float) -> FDataBasis:
    """R's ``numeric * fd``: coefficients times a factor per curve (exact)."""
    return fd_of(fd.basis, coefs(fd) * np.asarray(fac, dtype=float))


def _plus_minus(fd1: FDataBasis, fd2: FDataBasis, sign: float, work: Work | None) -> FDataBasis:
    c1, c2 = _broadcast(coefs(fd1), coefs(fd2))
    if same_basis(fd1.basis, fd2.basis):
        return fd_of(fd1.basis, c1 + sign * c2)
    basis = product_basis(fd1.basis, fd2.basis)
    lo, hi = rangeval(fd1.basis)
    x = np.linspace(lo, hi, max(10 * (fd1.basis.n_basis + fd2.basis.n_basis) + 1, 201))
    total = _phi(fd1.basis, x, work) @ c1 + sign * (_phi(fd2.basis, x, work) @ c2)
    return fd_of(basis, project(total, x, basis, penalize=True, work=work))


def plus(fd1: FDataBasis, fd2: FDataBasis, work: Work | None = None) -> FDataBasis:
    """R's ``plus.fd`` (``work``: as :func:`project`)."""
    return _plus_minus(fd1, fd2, 1.0, work)


def minus(fd1: FDataBasis, fd2: FDataBasis, work: Work | None = None) -> FDataBasis:
    """R's ``minus.fd`` (``work``: as :func:`project`)."""
    return _plus_minus(fd1, fd2, -1.0, work)


def total(fd: FDataBasis) -> FDataBasis:
    """R's ``sum.fd``: the sum of the curves (coefficients summed)."""
    return fd_of(fd.basis, coefs(fd).sum(axis=1, keepdims=True))


def _gauss_pieces(lo: float, hi: float, bases: list[Basis]) -> tuple[NDArray, NDArray]:
    """Gauss-Legendre nodes and weights exact for the products of ``bases`` (see module doc)."""
    breaks = {lo, hi}
    order_sum, fourier_n = 0, 0
    for b in bases:
        if isinstance(b, BSplineBasis):
            breaks |= {float(k) for k in b.knots}
            order_sum += b.order
        elif not isinstance(b, ConstantBasis):
            fourier_n = max(fourier_n, b.n_basis)
    edges = np.array(sorted(u for u in breaks if lo <= u <= hi))
    if fourier_n:  # trigonometric factors: refine so every piece holds a fraction of a period
        edges = np.unique(np.concatenate([edges, np.linspace(lo, hi, 2 * fourier_n + 1)]))
    nodes, weights = np.polynomial.legendre.leggauss(max(order_sum + 8, 24))
    left, right = edges[:-1, None], edges[1:, None]
    x = (left + right) / 2 + (right - left) / 2 * nodes
    w = (right - left) / 2 * weights
    return x.ravel(), w.ravel()


def weighted_inprod(
    basis1: Basis,
    basis2: Basis | FDataBasis,
    weight: FDataBasis | Callable[[NDArray[np.float64]], NDArray[np.float64]],
    mode: str,
    weight_bases: Sequence[Basis] = (),
    work: Work | None = None,
) -> NDArray[np.float64]:
    """R's ``inprod(basis1, basis2, 0, 0, range, wtfd)``: ``integral phi_a(t) psi_b(t) w(t) dt``.

    ``basis2`` may be an fd (R's ``onesfd``): then its curves stand in for the basis functions.
    ``weight`` is an fd (R's ``wtfd``) or, in ``"exact"`` mode, a function of the points whose
    factors live on ``weight_bases`` (so the quadrature can be chosen exact for it). ``work`` keeps the
    exact mode's basis values at the quadrature nodes (as :func:`project`); R's scheme is not affected.
    """
    lo, hi = rangeval(basis1)
    b2 = basis2.basis if isinstance(basis2, FDataBasis) else basis2
    c2 = coefs(basis2) if isinstance(basis2, FDataBasis) else None

    def side2(x: NDArray) -> NDArray:
        m = _phi(b2, x, work)
        return m if c2 is None else m @ c2

    def wvals(x: NDArray) -> NDArray:
        if isinstance(weight, FDataBasis):
            return _phi(weight.basis, x, work) @ coefs(weight)[:, 0]
        return weight(x)

    def integrand(x: NDArray) -> NDArray:
        return basis_matrix(basis1, x).T @ (wvals(x)[:, None] * side2(x))

    if mode == "exact":
        wb = [weight.basis] if isinstance(weight, FDataBasis) else list(weight_bases)
        x, wq = _gauss_pieces(lo, hi, [basis1, b2, *wb])
        return _phi(basis1, x, work).T @ ((wq * wvals(x))[:, None] * side2(x))
    if not isinstance(weight, FDataBasis):
        raise TypeError("R's weighted inprod needs the weight as an fd object (R's wtfd)")
    # R's own scheme (Romberg, its stopping rule and knot splits) is rfda's inprod(wtfd=, inprod="r")
    return _inprod(basis1, basis2, inprod="r", wtfd=weight)
