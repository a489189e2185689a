"""fda 6.3.0's demo scripts, third round (growth.R's sections 1 and 3, handwrit.R's first part), live beside R.

R runs the *installed* original (``run_r_demo``), with the literal substitutions a port lists where R
6.3.0 cannot run its own demo (each explained in the port's docstring and shown failing here).
``inprod="r"``: agreement within 1e-10 of each quantity's size unless a comment gives the measured
difference and its cause.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]


def _rel(ours: Any, theirs: Any) -> float:
    """max |ours - theirs| / max |theirs|, R's array read in R's (column-major) order."""
    a = np.asarray(ours, dtype=float)
    b = np.asarray(theirs, dtype=float)
    assert a.size == b.size, (a.shape, b.shape)
    return float(np.max(np.abs(a - b.reshape(a.shape, order="F"))) / np.max(np.abs(b)))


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


@pytest.mark.slow  # 27 s measured: R 25 s alone (its smooth and 65 pages), here 15 s, run in parallel
def test_handwrit_demo_first_part_against_r() -> None:
    from crosscheck.demos import handwrit, run_r_demo
    from mocapfda import rfda

    r, err = run_r_demo("handwrit", handwrit.R_RESULTS, handwrit.R_REPLACE)
    assert err == handwrit.R_STOP  # R stopped where the port ends (the PDA with forcing functions, odesolv)
    data = handwrit.load_data()
    py = handwrit.run(data)
    # NOT within 1e-10: 1406 order-7 B-splines on 1401 points, D^5, lambda 1e8, cond(Phi'Phi + lambda R)
    # = 2.5e12 (measured with numpy). Measured differences (of each quantity's size): coefficients 4.4e-4,
    # df 4.9e-6, gcv 5.4e-4, the mean script 4.7e-4, all at the ends (t = 0): on [82, 2218] ms the mean
    # script differs by 1.4e-6 and the acceleration magnitude by 6.3e-5 (8% and 13% for the mean's second
    # and third derivatives at the ends). Neither solve is accurate there: both leave a normal-equation
    # residual of 5e-5 (R 6.3e-5, ours 5.3e-5), and R's penalised SSE is the lower, 9.447e-5 against our
    # 9.694e-5 (2.6%): at this conditioning smooth_basis's refinement does not reach R's minimiser.
    assert _rel(py["df"], r["df"]) < 2e-5
    assert _rel(py["fdameanfeature"], r["fdameanfeature"]) < 1e-6
    inner = slice(50, 1351)  # t in [82, 2218] ms (1401 points, 1.64 ms apart)
    assert _rel(py["fdameanmat"][inner], np.asarray(r["fdameanmat"])[inner]) < 1e-5
    assert _rel(py["D2mag"][inner], np.asarray(r["D2mag"])[inner]) < 5e-4
    assert _rel(py["fdafd"], r["fdafd"]) < 2e-3
    assert _rel(py["gcv"], r["gcv"]) < 2e-3
    # the penalised SSE of both solutions, computed here with numpy from the data and R's criterion
    y = data["handwrit"].reshape(1401, -1)
    basis = rfda.create_bspline_basis((0.0, 2300.0), 1406, 7)
    phi = np.asarray(rfda.eval_basis(np.linspace(0, 2300, 1401), basis))
    pen = rfda.eval_penalty(basis, 5, inprod="r")

    def pensse(c: Any) -> float:
        c = np.asarray(c, dtype=float).reshape(1406, -1)  # (basis, script, coordinate) as y
        return float(np.sum((phi @ c - y) ** 2) + 1e8 * np.einsum("ij,ik,kj->", c, pen, c))

    ours, theirs = pensse(py["fdafd"]), pensse(r["fdafd"])
    assert theirs <= ours < 1.05 * theirs
    assert len(py["figures"]) == 1 + 1 + 21 + 20 + 2 + 20
