"""fda 6.3.0's demo scripts, third round (growth.R's sections 1 and 3, handwrit.R's first part), live beside R.

R runs the *installed* original (``run_r_demo``), with the literal substitutions a port lists where R
6.3.0 cannot run its own demo (each explained in the port's docstring and shown failing here).
``inprod="r"``: agreement within 1e-10 of each quantity's size unless a comment gives the measured
difference and its cause.
"""

from __future__ import annotations

from typing import Any

import mpmath as mp
import numpy as np
import pytest
from _r_compare import rel_to_r as _rel
from scipy.interpolate import BSpline

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]


# ---------------------------------------------------------------- growth.R, sections 1 and 3


def test_growth_demo_stops_in_r_itself_at_deriv() -> None:
    from crosscheck.demos import growth, run_r_demo

    # section 3's deriv(mean.fd(hgtffd), 1): fda 6.3.0 does not register deriv.fd as an S3 method, so R's
    # deriv is deriv.default, which refuses an fd (section 2 skipped and 2 girls, so that R gets there fast)
    skip = {k: v for k, v in growth.r_replace_rest(2).items() if not k.startswith("deriv(")}
    _, err = run_r_demo("growth", {"one": "1"}, skip)
    assert err == "invalid variable names"
    assert len(growth.r_replace_rest(2)) == 5


@pytest.mark.slow  # 21 s measured: R 7 s, here 12 s (93 smooths and 3 registrations; section 3 twice)
def test_growth_demo_sections_1_and_3_match_r() -> None:
    from crosscheck.demos import growth, run_r_demo
    from mocapfda import rfda

    n = 3  # of the 54 girls registered (register.fd of all 54 takes minutes in R)
    data = growth.load_data()
    r, err = run_r_demo("growth", growth.R_RESULTS_REST, growth.r_replace_rest(n))
    assert err == ""
    py = growth.run_rest(data, n)
    # section 1: 35 order-6 B-splines, D^4, lambda 1e-2, cond(Phi'Phi + lambda R) = 1.0e7, where smooth_basis
    # refines its solve and R does not (DEVELOPERS.md, "SSE and GCV at bad conditioning"; the same smooth as
    # growthreg.R's, tests/test_rfda_demos2.py). Measured: coefficients and heights 4.4e-10 (boys) and 4.5e-10
    # (girls); velocities 6.8e-9 and 5.7e-9, accelerations 1.2e-8 and 7.2e-9 (differentiating amplifies the
    # coefficients' rounding: the fine B-splines' slopes are ~10x their values per derivative)
    for key in ("hgtmfd", "hgtffd", "hgtmhat", "hgtfhat"):
        assert _rel(py[key], r[key]) < 2e-9, key
    for key in ("velmhat", "velfhat"):
        assert _rel(py[key], r[key]) < 3e-8, key
    for key in ("accmhat", "accfhat"):
        assert _rel(py[key], r[key]) < 5e-8, key
    # section 3 from that smooth: the registration carries the smooth's 4.5e-10 along (measured Wfd 1.7e-8,
    # yregfd 8.6e-9, yregmat 7.7e-9, warpmat 5.5e-10); below, from R's own smooth, it is compared alone
    for key in ("yregfd", "yregmat", "Wfd", "warpmat"):
        assert _rel(py[key], r[key]) < 1e-7, key
    basis = rfda.create_bspline_basis((1.0, 18.0), 35, 6, data["age"])
    hgtffd = rfda.fd(np.asarray(r["hgtffd"]).reshape(35, 54, order="F"), basis)
    py2 = growth.run_rest(data, n, hgtffd=hgtffd)
    # measured: Wfd 4.4e-13, yregfd 1.4e-13, yregmat 7.3e-14, warpmat 4.3e-14
    for key in ("yregfd", "yregmat", "Wfd", "warpmat"):
        assert _rel(py2[key], r[key]) < 1e-10, key
    assert np.max(np.abs(py2["Wfd"])) > 0.1  # the warps are not the identity: the comparison could fail
    assert len(py["figures"]) == 39 + 54 + n


# ---------------------------------------------------------------- handwrit.R


def test_bspline_penalty_at_handwrit_basis_matches_r() -> None:
    # handwrit.R's basis: 1406 order-7 B-splines on [0, 2300], D^5 (above 500 the penalty is one BLAS product
    # over the intervals, rfda/_kinds/_bspline.py; it took 20 s in a five-index einsum)
    from crosscheck.rbridge import get_session
    from mocapfda import rfda

    basis = rfda.create_bspline_basis((0.0, 2300.0), 1406, 7)
    ours = rfda.eval_penalty(basis, 5, inprod="r")
    theirs = get_session().function("function() eval.penalty(create.bspline.basis(c(0, 2300), 1406, 7), int2Lfd(5))")()
    assert _rel(ours, theirs) < 1e-10
    assert np.count_nonzero(np.asarray(theirs)) > 1406  # banded, not diagonal: the comparison could fail


@pytest.fixture(scope="module")
def handwrit_runs() -> tuple[dict[str, Any], str, dict[str, Any], dict[str, Any]]:
    """R's installed handwrit.R (to where the port ends) and the port, run once for the two tests below."""
    from crosscheck.demos import handwrit, run_r_demo

    r, err = run_r_demo("handwrit", handwrit.R_RESULTS, handwrit.R_REPLACE)
    data = handwrit.load_data()
    return r, err, data, handwrit.run(data)


@pytest.mark.slow  # 39-58 s wall measured on 2 busy shared cores, nearly all the fixture: R 25 s alone (its
# smooth and 65 pages), the port 8 s CPU (the refined smooth; it was 6 s before the exact penalty)
def test_handwrit_demo_first_part_against_r(handwrit_runs: Any) -> None:
    from crosscheck.demos import handwrit

    r, err, _, py = handwrit_runs
    assert err == handwrit.R_STOP  # R stopped before the PDA part (its test: tests/test_rfda_pda_forcing.py)
    # NOT within 1e-10: 1406 order-7 B-splines on 1401 points, D^5, lambda 1e8, cond(Phi'Phi + lambda R)
    # = 2.5e12. smooth_basis reaches the criterion's minimiser (2.4e-15, the next test); R's solve of its
    # float system is 5e-4 off it (its penalty matrix's rounding, rfda/_twofold.py). Measured differences
    # from R (of each quantity's size): coefficients 5.1e-4, df 5.8e-6, gcv 6.0e-4, the mean script 5.5e-4,
    # all at the ends (t = 0): on [82, 2218] ms the mean script differs by 1.6e-6 and the acceleration
    # magnitude by 1.3e-4; the mean's feature values 4.2e-8. (Before the exact penalty, with ours 7e-5 off
    # the minimiser: coefficients 4.4e-4, df 4.9e-6, gcv 5.4e-4, inner mean 1.4e-6, acceleration 6.3e-5.)
    assert _rel(py["df"], r["df"]) < 2e-5
    assert _rel(py["fdameanfeature"], r["fdameanfeature"]) < 1e-6
    inner = slice(50, 1351)  # t in [82, 2218] ms (1401 points, 1.64 ms apart)
    assert _rel(py["fdameanmat"][inner], np.asarray(r["fdameanmat"])[inner]) < 1e-5
    assert _rel(py["D2mag"][inner], np.asarray(r["D2mag"])[inner]) < 5e-4
    assert _rel(py["fdafd"], r["fdafd"]) < 2e-3
    assert _rel(py["gcv"], r["gcv"]) < 2e-3
    assert len(py["figures"]) == 1 + 1 + 21 + 20 + 2 + 20


class _HandwritCriterion:
    """R's criterion ``||y - Phi c||^2 + lambda int (D^5 x)^2`` for handwrit.R's basis, in 30-digit mpmath.

    Independent of both solvers: the B-spline values by the Cox-de Boor recursion and ``D^5 x`` by de Boor's
    derivative formula, both in mpmath from the float knots; ``D^5`` of an order-7 spline is piecewise linear,
    so its square integrates in closed form per knot interval (``h (a^2 + ab + b^2) / 3``). No penalty matrix
    is formed: ``c'Rc`` in floating point loses everything to cancellation at these coefficient sizes (R's
    float matrix gives c'Rc < 0 in exact arithmetic at both solutions: -1.4e-13 summed over the 40 curves
    against the integral's +9.5e-14, measured).
    """

    def __init__(self) -> None:
        self.breaks = np.linspace(0, 2300, 1401)  # R's seq(0, 2300, len=1401), equal to the bits
        knots = np.concatenate([np.zeros(6), self.breaks, np.full(6, 2300.0)])
        self.t = np.array([mp.mpf(float(v)) for v in knots], dtype=object)
        # the interval of each point (the right end in the last one) and its 7 B-splines' values
        self.j = np.minimum(np.searchsorted(knots, self.breaks, side="right") - 1, 1405)
        x = np.array([mp.mpf(float(v)) for v in self.breaks], dtype=object)
        vals = [np.full(x.size, mp.mpf(1), dtype=object)] + [None] * 6
        left, right = [None] * 7, [None] * 7
        for d in range(1, 7):
            left[d], right[d] = x - self.t[self.j + 1 - d], self.t[self.j + d] - x
            saved = np.full(x.size, mp.mpf(0), dtype=object)
            for q in range(d):
                temp = vals[q] / (right[q + 1] + left[d - q])
                vals[q], saved = saved + right[q + 1] * temp, left[d - q] * temp
            vals[d] = saved
        self.phi = np.stack(vals, axis=1)  # phi[:, m] is B_(j - 6 + m)
        self.stages = []  # D sum c_i B_i,k = sum (k - 1)(c_i - c_(i-1)) / (t_(i+k-1) - t_i) B_i,k-1
        for r in range(1, 6):
            tr, k = self.t[r - 1 : self.t.size - (r - 1)], 8 - r
            i = np.arange(1, 1406 - (r - 1))
            self.stages.append(np.array([mp.mpf(k - 1) / (tr[a + k - 1] - tr[a]) for a in i], dtype=object))
        self.h = self.t[7:1407] - self.t[6:1406]

    @staticmethod
    def exact(a: Any) -> Any:
        return np.vectorize(lambda v: mp.mpf(float(v)), otypes=[object])(a)

    def residual(self, c: Any, y: Any) -> Any:
        return self.exact(y) - sum(self.phi[:, m : m + 1] * c[self.j - 6 + m] for m in range(7))

    def d5(self, c: Any) -> Any:
        for a in self.stages:
            c = a[:, None] * (c[1:] - c[:-1])
        return c  # D^5 x at the 1401 breaks (order-2 B-spline coefficients)

    def roughness(self, c: Any) -> Any:
        """Per column: int (D^5 x)^2."""
        d = self.d5(c)
        return (self.h[:, None] * (d[:-1] ** 2 + d[:-1] * d[1:] + d[1:] ** 2) / 3).sum(axis=0)

    def value(self, c: Any, y: Any) -> Any:
        """Per column: the criterion (mpf)."""
        res = self.residual(c, y)
        return (res * res).sum(axis=0) + mp.mpf(1e8) * self.roughness(c)

    def gradient(self, c: Any, y: Any) -> Any:
        """Phi'(y - Phi c) - lambda R c, R c as D'(W (D c)) with W the hats' Gram matrix (half the gradient)."""
        res = self.residual(c, y)
        g = np.full(c.shape, mp.mpf(0), dtype=object)
        for m in range(7):
            np.add.at(g, self.j - 6 + m, self.phi[:, m : m + 1] * res)
        d, h = self.d5(c), self.h[:, None]
        w = np.full(d.shape, mp.mpf(0), dtype=object)
        w[:-1] += h * (2 * d[:-1] + d[1:]) / 6
        w[1:] += h * (d[:-1] + 2 * d[1:]) / 6
        for a in self.stages[::-1]:
            z = np.full((w.shape[0] + 1, w.shape[1]), mp.mpf(0), dtype=object)
            z[1:] += a[:, None] * w
            z[:-1] -= a[:, None] * w
            w = z
        return g - mp.mpf(1e8) * w


@pytest.mark.slow  # 4-8 s measured after the fixture (which the test above pays), 45-60 s run alone
def test_handwrit_smooth_reaches_the_criterions_minimiser_and_r_does_not(handwrit_runs: Any) -> None:
    """handwrit.R's smooth at cond 2.5e12 against the true minimiser of its criterion, two of the 40 curves.

    The curves are independent fits (one matrix), so script 1's X and Y (columns 0 and 20 of 40) are checked
    alone (each column of 40 costs 4 s in mpmath). The minimiser: Newton steps on the quadratic from our
    solution, the gradient in mpmath (_HandwritCriterion) and the float system (our penalty matrix) only as
    the preconditioner; measured on all 40 curves (50 digits, /tmp/illcond, not committed): ours
    is 2.4e-15 of the largest coefficient from it and its criterion 2e-16 above the minimum; R's coefficients are
    5.1e-4 off and its criterion 1.6e-4 above (curve by curve 9e-6 to 4.3e-4: the X coordinates 2.8e-4 to
    4.3e-4, the Y ones 9e-6 to 3.7e-5). Before the exact penalty (rfda/_twofold.py) ours was 7.3e-5 off and
    3.4e-6 above.
    """
    import scipy.linalg

    from mocapfda import rfda

    r, _, data, py = handwrit_runs
    cols = [0, 20]
    y = data["handwrit"].reshape(1401, 40, order="F")[:, cols]
    ours = np.asarray(py["fdafd"]).reshape(1406, 40, order="F")[:, cols]
    theirs = np.asarray(r["fdafd"]).reshape(1406, 40, order="F")[:, cols]
    basis = rfda.create_bspline_basis((0.0, 2300.0), 1406, 7)
    phi = np.asarray(rfda.eval_basis(np.linspace(0, 2300, 1401), basis))
    factor = scipy.linalg.cho_factor(phi.T @ phi + 1e8 * rfda.eval_penalty(basis, 5, inprod="r"))
    with mp.workdps(30):
        crit = _HandwritCriterion()
        # the evaluator integrates: random coefficients against scipy's D^5 at 4 Gauss points per interval
        rand = np.random.default_rng(7).standard_normal((1406, 1))
        gx, gw = np.polynomial.legendre.leggauss(4)
        a, h = crit.breaks[:-1, None], np.diff(crit.breaks)[:, None]
        d5 = BSpline(np.concatenate([np.zeros(6), crit.breaks, np.full(6, 2300.0)]), rand, 6).derivative(5)
        quad = float(np.sum(h * gw / 2 * d5((a + h * (gx + 1) / 2).ravel()).reshape(h.size, 4) ** 2))
        assert abs(float(crit.roughness(crit.exact(rand))[0]) / quad - 1) < 1e-12
        best = ours.copy()
        for _ in range(3):
            step = scipy.linalg.cho_solve(factor, crit.gradient(crit.exact(best), y).astype(float))
            best = best + step
        assert np.max(np.abs(step)) < 1e-15 * np.max(np.abs(best))  # converged: the minimiser to rounding
        fmin = crit.value(crit.exact(best), y)
        f_ours = crit.value(crit.exact(ours), y)
        f_r = crit.value(crit.exact(theirs), y)
    above_ours = np.array([float((f - m) / m) for f, m in zip(f_ours, fmin, strict=True)])
    above_r = np.array([float((f - m) / m) for f, m in zip(f_r, fmin, strict=True)])
    off_ours = np.max(np.abs(ours - best), axis=0) / np.max(np.abs(best), axis=0)
    off_r = np.max(np.abs(theirs - best), axis=0) / np.max(np.abs(best), axis=0)
    # measured: ours 1.7e-15 and 0 above, 2.3e-15 and 1.9e-15 off; R 4.0e-4 and 1.7e-5 above, 5.4e-4 and
    # 1.1e-4 off
    assert np.all(np.abs(above_ours) < 1e-13), above_ours
    assert np.all(off_ours < 1e-12), off_ours
    assert np.all(above_r > 1e-6), above_r  # R's solution is not the minimiser: the comparison could fail
    assert np.all(above_r < 1e-3) and np.all(off_r < 2e-3), (above_r, off_r)
