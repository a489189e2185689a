"""B-spline bases.

R's ``create.bspline.basis(rangeval, nbasis, norder, breaks)`` has the same
knot convention as scikit-fda's ``BSplineBasis(domain_range, n_basis, order,
knots=breaks)``: the breaks include both ends, the end knots are repeated
``norder`` times, pieces are right-continuous inside and take the left limit
at the right end. Values come from scipy's B-splines.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import BSpline
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import BSplineBasis

from ._base import KNOT_NUDGE, BasisKind, RInprod, register
from ._monomial import monomialpen

if TYPE_CHECKING:
    from .._rmode import _RLfd

# R's bsplineS accepts arguments this far outside the breaks.
_BSPLINE_TOL = 1e-14


@register(BSplineBasis)
class BSplineKind(BasisKind):
    """Adapter of scikit-fda's ``BSplineBasis`` (R's ``create.bspline.basis``).

    Examples
    --------
    >>> kind = BSplineKind(BSplineBasis((0, 1), 5))
    >>> kind.breakpoints().tolist(), kind.polynomial_degree(), kind.r_params
    ([0.0, 0.5, 1.0], 3, (0.5,))
    """

    r_type = "bspline"
    basis: BSplineBasis

    @property
    def norder(self) -> int:
        return int(self.basis.order)

    @property
    def r_params(self) -> tuple[float, ...]:
        """R's interior breaks (repeats included)."""
        knots = tuple(float(k) for k in self.basis.knots)
        return knots[1:-1]

    @property
    def breaks(self) -> NDArray[np.float64]:
        """R's break points ``c(rangeval[1], params, rangeval[2])``."""
        lo, hi = self.rangeval
        return np.array([lo, *self.r_params, hi])

    def _splines(self, knots_from: NDArray[np.float64]) -> BSpline:
        """All B-splines as one vector-valued scipy spline on the breaks ``knots_from`` (ends repeated)."""
        m = self.norder - 1
        knots = np.concatenate([np.repeat(knots_from[0], m), knots_from, np.repeat(knots_from[-1], m)])
        return BSpline(knots, np.eye(self.nbasis), m, extrapolate=True)

    # ------------------------------------------------------------ exact mode

    def values(self, x: NDArray[np.float64], deriv: int) -> NDArray[np.float64]:
        if deriv >= self.norder:
            return np.zeros((x.size, self.nbasis))
        spline = self._splines(np.asarray(self.basis.knots, dtype=float))
        return np.asarray(spline(x, nu=deriv))

    def breakpoints(self) -> NDArray[np.float64]:
        return np.unique(np.asarray(self.basis.knots, dtype=float))

    def polynomial_degree(self) -> int:
        return self.norder - 1

    def r_unit_function(self) -> BSplineBasis:
        """R's ``create.bspline.basis(range, 1, 1)``: the constant 1 as a B-spline of order 1."""
        return BSplineBasis(domain_range=self.rangeval, n_basis=1, order=1)

    # ------------------------------------------------------------ fdPar

    def default_lfd(self) -> LinearDifferentialOperator:
        """R's fdPar: ``int2Lfd(max(0, norder - 2))``."""
        return LinearDifferentialOperator(max(0, self.norder - 2))

    def check_penalty_order(self, nderiv: int) -> None:
        # R stops here too (bsplinepen: "Derivative of order m cannot be taken for B-spline of order k"):
        # that derivative of a piecewise polynomial of degree k - 1 is zero, so lambda would smooth nothing
        order = self.norder
        if nderiv >= order:
            raise ValueError(
                f"lfd takes the derivative of order {nderiv}, which is zero for B-splines of order {order}, so "
                f"the penalty would smooth nothing; pass lfd <= {order - 1} (default {max(0, order - 2)}), "
                f"or a B-spline basis of order >= {nderiv + 1}"
            )

    # ------------------------------------------------------------ R mode

    def r_values(self, x: NDArray[np.float64], nderiv: int) -> NDArray[np.float64]:
        """R's ``bsplineS(x, breaks, norder, nderiv)`` (spline.des design)."""
        breaks = self.breaks
        norder = self.norder
        if nderiv >= norder:  # bsplineS returns zeros here
            return np.zeros((x.size, self.nbasis))
        outside = (x < breaks[0] - _BSPLINE_TOL) | (x > breaks[-1] + _BSPLINE_TOL)
        mat = self._splines(breaks)(x, nu=nderiv)
        at_end = x >= breaks[-1]
        if norder == 1:
            # scipy's degree-0 spline is 0 at the right end; R (like every higher
            # order) takes the last piece there.
            mat[at_end] = np.eye(self.nbasis)[-1]
        elif nderiv == norder - 1:
            # R's splines C code returns 0 for the (norder-1)-th derivative at the
            # right boundary ("value is arbitrary"); scikit-fda/scipy give the
            # left limit.  This changes R's Romberg end-point term.
            mat[at_end] = 0.0
        mat[outside] = np.nan
        return mat

    def r_knot_splits(self) -> list[float]:
        """R's ``knotmultchk``: repeated interior breaks (all of them for order 1)."""
        params = list(self.r_params)
        if self.norder == 1:
            return params
        return [params[i] for i in range(1, len(params)) if params[i] == params[i - 1]]

    def _exact_pen(self, nderiv: int) -> NDArray[np.float64]:
        """Exact integral of products of D^m B-splines, interval by interval.

        Exact equivalent of R's piecewise-polynomial branch: each function's
        Taylor coefficients at the left break of every interval (right-continuous
        derivatives), products integrated in closed form in local coordinates.
        """
        breaks = self.breaks
        spline = self._splines(breaks)
        left, delta = breaks[:-1], np.diff(breaks)
        powers = np.arange(self.norder - nderiv)
        factorial = np.cumprod(np.concatenate([[1.0], powers[1:]]))
        # taylor[k, f, p] = B_f^(m+p)(left_k) / p!
        taylor = np.stack(
            [spline(left, nu=nderiv + p) / factorial[p] for p in powers],
            axis=-1,
        )
        expo = powers[:, None] + powers[None, :] + 1
        hilbert = delta[:, None, None] ** expo / expo  # int_0^delta u^(p+q) du
        if self.nbasis <= 500:
            # the five-index loop's summation order, which the ill-conditioned GCV checks against R were
            # measured with (tests/test_rfda_conditioning.py: a BLAS order moves GCV by 1e-12 there)
            return np.einsum("kfp,kpq,kgq->fg", taylor, hilbert, taylor)
        # above 500 B-splines: sum over intervals k and powers p, q as one matrix product (BLAS): numpy's
        # einsum does not reorder a three-operand contraction, and looped over k, f, g, p, q it took 20 s at
        # 1406 B-splines (handwrit.R's basis); this is well under a second there
        weighted = np.einsum("kfp,kpq->fkq", taylor, hilbert).reshape(self.nbasis, -1)
        return weighted @ taylor.transpose(0, 2, 1).reshape(-1, self.nbasis)

    def r_penalty(self, lfd: _RLfd, rng: tuple[float, float], numeric: RInprod) -> NDArray[np.float64]:
        """R's ``bsplinepen`` dispatch (exact, midpoint, monomial or inprod)."""
        nderiv, norder = lfd.nderiv, self.norder
        params = self.r_params
        if len(params) == 0:
            # R swaps in the monomials 1, t, ..., t^(K-1) -- not the B-splines.
            return monomialpen(np.arange(self.nbasis), nderiv, rng)
        if nderiv >= norder:
            raise ValueError(
                f"R's bsplinepen cannot penalise derivative {nderiv} of B-splines of "
                f"order {norder}; use a higher order or a lower derivative.",
            )
        if nderiv > 0 and nderiv == norder - 1:
            raise ValueError(
                f"R's bsplinepen refuses derivative {nderiv} for B-splines of order "
                f"{norder} (piecewise constant); raise the order to {norder + 1}.",
            )
        breaks = self.breaks
        if lfd.is_integer and nderiv == norder - 1:  # order 1, no derivative
            mids = (breaks[1:] + breaks[:-1]) / 2
            half = self.r_values(mids, nderiv)
            return half.T @ np.diag(np.diff(breaks)) @ half
        intbreaks = np.array([rng[0], *params, rng[1]])
        intbreaks = intbreaks[(intbreaks >= rng[0]) & (intbreaks <= rng[1])]
        unique = bool(np.min(np.diff(intbreaks)) > 0)
        full = rng[0] == self.rangeval[0] and rng[1] == self.rangeval[1]
        if lfd.is_integer and full and unique:
            return self._exact_pen(nderiv)
        if unique:
            return numeric(self, lfd, rng)
        # repeated breaks: integrate between them, 1e-10 inside each end
        rngvec = [rng[0]]
        for i in range(1, breaks.size):
            if breaks[i] == breaks[i - 1]:
                rngvec.append(float(breaks[i]))
        rngvec = list(dict.fromkeys(rngvec))  # R's unique() keeps first-seen order
        if rngvec[-1] < rng[1]:
            rngvec.append(rng[1])
        total = np.zeros((self.nbasis, self.nbasis))
        for i in range(1, len(rngvec)):
            sub = (rngvec[i - 1] + KNOT_NUDGE, rngvec[i] - KNOT_NUDGE)
            total = total + numeric(self, lfd, sub)
        return total
