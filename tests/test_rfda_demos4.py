"""fda 6.3.0's demo scripts lip.R and ElectricDemand.R (crosscheck/demos/lip.py, electric_demand.py), live beside R.

Both stop in R 6.3.0 itself: each test first shows R's own error and its exact cause, then R runs the
*installed* original with the port's ``R_REPLACE`` (the minimal literal swaps, explained in the port's
docstring) and every computed quantity is compared with the port. ``inprod="r"``: agreement within 1e-10
of each quantity's size unless a comment gives the measured difference and its cause.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import pytest
from _r_compare import rel_to_r as _rel

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]


def _first(x: Any) -> Any:
    return np.asarray(x).ravel()[0]


# ---------------------------------------------------------------- lip.R


@pytest.mark.slow  # three partial runs of R's demo: 12 s wall measured (with R's start)
def test_lip_demo_stops_in_r_itself_and_why() -> None:
    from crosscheck.demos import lip, run_r_demo
    from crosscheck.rbridge import get_session

    # the unchanged demo stops on its first smooth
    _, err = run_r_demo("lip", {"one": "1"})
    assert err == "The number of basis functions = 53 exceeds 51 = the number of points to be smoothed."
    # why: the default basis has a break at each of the 51 points (53 cubic B-splines) and 6.3.0's
    # smooth.basisPar defaults to lambda = 0, so nothing makes the fit well defined
    r = get_session()(
        """function() list(nbasis = create.bspline.basis(liptime)$nbasis, n = length(liptime),
              lambda = formals(smooth.basisPar)$lambda, x0lim = names(formals(landmarkreg))[4],
              meanclass = class(suppressWarnings(mean(fd(matrix(1:10, 5, 2), create.bspline.basis(c(0, 1), 5))))),
              lipbasis = exists("lipbasis"))"""
    )
    assert (int(_first(r["nbasis"])), int(_first(r["n"])), float(_first(r["lambda"]))) == (53, 51, 0.0)
    # each later swap is needed: with the first alone R stops at landmarkreg, where 6.3.0's 4th argument is
    # x0lim (the demo's positional WfdPar lands there); with the first two at the undefined lipbasis
    first = dict(list(lip.R_REPLACE.items())[:1])
    _, err = run_r_demo("lip", {"one": "1"}, first)
    assert err == "'list' object cannot be coerced to type 'double'"
    assert str(_first(r["x0lim"])) == "x0lim"
    two = dict(list(lip.R_REPLACE.items())[:2])
    _, err = run_r_demo("lip", {"one": "1"}, two)
    assert err == "object 'lipbasis' not found"
    assert not bool(_first(r["lipbasis"]))
    # mean(fd) does not reach mean.fd in 6.3.0 (exported, not registered as an S3 method): NA, not an fd
    assert str(_first(r["meanclass"])) == "numeric"


def test_landmarkreg_names_the_misplaced_wfdpar() -> None:
    """The demo's positional call in Python: a clear TypeError (R: "'list' object cannot be coerced")."""
    from mocapfda import rfda

    t = np.linspace(0, 1, 51)
    peaks = np.array([0.4, 0.5, 0.6])
    curves = rfda.smooth_basis(t, np.exp(-(((t[:, None] - peaks) / 0.08) ** 2)), rfda.create_bspline_basis((0, 1), 23))
    w = rfda.fdpar(rfda.create_bspline_basis((0, 1), 6), 2, 1e-4)
    with pytest.raises(TypeError, match=r"x0lim \(the 4th argument\) got a FdPar.*wfdpar="):
        rfda.landmarkreg(curves.fd, np.c_[peaks - 0.1, peaks], [0.4, 0.5], w)
    # by name it registers (the landmarks move to the target)
    reg = rfda.landmarkreg(curves.fd, np.c_[peaks - 0.1, peaks], [0.4, 0.5], wfdpar=w)
    grid = np.linspace(0, 1, 1001)
    assert np.allclose(grid[rfda.eval_fd(grid, reg.regfd).argmax(axis=0)], 0.5, atol=0.01)


def _refined(phi: np.ndarray, pen: Any, lam: float, y: np.ndarray) -> np.ndarray:
    """The exact solution of (Phi'Phi + lam R) c = Phi'y: iterative refinement with the matrix, right side
    and residuals formed in 50-digit mpmath (an independent solver). ``pen``: a double matrix (taken as
    exact) or an mpmath one (the penalty integral itself, ``_mp_reference.exact_penalty``)."""
    import mpmath

    with mpmath.workdps(50):
        p = mpmath.matrix(phi.tolist())
        pm = pen if isinstance(pen, mpmath.matrix) else mpmath.matrix(pen.tolist())
        bm = p.T * p + mpmath.mpf(lam) * pm
        rhs = p.T * mpmath.matrix(y.tolist())
        bf = np.array(bm.tolist(), dtype=float)
        c = mpmath.matrix(np.linalg.solve(bf, np.array(rhs.tolist(), dtype=float)).tolist())
        for _ in range(4):  # cond ~ 1e8: each step gains ~8 digits
            c = c + mpmath.matrix(np.linalg.solve(bf, np.array((rhs - bm * c).tolist(), dtype=float)).tolist())
        return np.array(c.tolist(), dtype=float)


def test_lip_smooths_ours_at_the_minimiser_r_off_by_its_penalty_rounding() -> None:
    """lip.R's two ill-conditioned smooths: where ours and R's differ by 1e-8, and why (measured).

    Above cond 1e4 smooth_basis refines against the B-spline penalty as the exact integral
    (rfda/_twofold.py), so it reaches the minimiser of the criterion R defines; R solves its float
    matrices, whose last bits times the condition number move the solution by ~5e-9.
    """
    from _mp_reference import exact_penalty

    from crosscheck.demos import lip
    from crosscheck.rbridge import get_session
    from mocapfda import rfda

    data = lip.load_data()
    t, y = data["liptime"], data["lip"]
    for norder, nderiv, lam, bound in ((4, 2, 1 / 0.35, 3e-8), (6, 4, 1e-12, 3e-8)):
        r = get_session()(
            f"""function() {{ b <- create.bspline.basis(liptime, norder={norder})
            f <- smooth.basisPar(liptime, lip, {norder}, Lfdobj=int2Lfd({nderiv}), lambda={lam!r})
            list(phi = eval.basis(liptime, b), pen = eval.penalty(b, {nderiv}), c = f$fd$coefs) }}"""
        )
        phi_r, pen_r, c_r = (np.asarray(r[k], dtype=float) for k in ("phi", "pen", "c"))
        basis = rfda.create_bspline_basis((0.0, 0.35), t.size + norder - 2, norder, t)
        phi, pen = np.asarray(rfda.eval_basis(t, basis)), rfda.eval_penalty(basis, nderiv, inprod="r")
        ours = rfda.coefs_to_r(rfda.smooth_basis_par(t, y, norder, lfd=nderiv, lambda_=lam, inprod="r").fd)
        assert np.linalg.cond(phi.T @ phi + lam * pen) > 1e7  # measured 3.5e8 and 6.0e7
        # the basis matrices are identical; the float penalty matrices differ in their last bits
        # (measured 4.3e-16 and 4.1e-16 of their size)
        assert np.array_equal(phi, phi_r)
        assert 0 < np.max(np.abs(pen - pen_r)) / np.max(np.abs(pen_r)) < 2e-15
        minimiser = _refined(phi, exact_penalty(t, norder, nderiv), lam, y)
        exact_r, exact_ours = _refined(phi_r, pen_r, lam, y), _refined(phi, pen, lam, y)
        size = np.max(np.abs(minimiser))
        # ours is the minimiser of the criterion itself (measured 1.5e-15 and 7.6e-16; R's 1.5e-8 and 5.3e-9) ...
        assert np.max(np.abs(ours - minimiser)) / size < 1e-12
        # ... the exact solutions of either side's float system are not: the penalties' last bits times
        # the condition number move them, and R's solve is further still from its own system's solution
        assert np.max(np.abs(exact_r - minimiser)) / size > 1e-11
        assert np.max(np.abs(exact_ours - minimiser)) / size > 1e-11
        assert np.max(np.abs(c_r - exact_r)) / size > 1e-11
        assert np.max(np.abs(exact_r - exact_ours)) / size < bound
        assert _rel(ours, c_r) < bound


@pytest.mark.slow  # R's demo 9 s, the port 5 s, the port again from R's curves 5 s (measured wall)
def test_lip_demo_matches_r() -> None:
    from crosscheck.demos import lip, run_r_demo
    from mocapfda import rfda

    data = lip.load_data()
    py = lip.run(data)
    r, err = run_r_demo("lip", lip.R_RESULTS, lip.R_REPLACE)
    assert err == ""
    assert bool(_first(r["WfdParEqual"])) and py["WfdParEqual"]
    assert _rel(py["lipmeanmarks"], r["lipmeanmarks"]) == 0.0
    # run whole: the smooths at cond 3.5e8 (lipfd3) and 6.0e7 (lipfd5, lipfd: 6.3.0's default penalty for
    # order 6 is already D^4, so both are the same fit) differ from R's by 1.1e-8 and 6.1e-9, the penalty
    # matrices' last-bit rounding (test above); everything computed from lipfd carries that: measured
    # regfd 6.1e-9, harmonics 2.3e-9, values 1.2e-10, scores 3.7e-10, PDA weights 2.0e-8, force 1.4e-8;
    # odesolv takes R's 249 steps, its times 1.5e-8 and solutions 3.4e-8 off R's (the weights' difference,
    # since the step control is continuous in them), umat 2.2e-8, lipmat 5.3e-9, D2lipmat 1.3e-8, xhat 5.4e-9
    assert _rel(py["lipfd3.12"], r["lipfd3.12"]) < 1e-10  # cond 1.4e4: measured 1.3e-12
    for key in lip.R_RESULTS:
        if key not in ("lipmeanmarks", "WfdParEqual"):
            assert _rel(py[key], r[key]) < 1e-7, key
    assert len(py["figures"]) == 13 + 1 + 20  # ... the two solutions, one figure per record's fit
    assert py["xp"].size == np.asarray(r["xp"]).size == 249
    # the swapped-in lambda (1/0.35, the earlier default) is what the script's next comment describes:
    # "lines too straight ... Too much smoothing" (2.0 degrees of freedom: straight lines)
    assert 2.0 < py["df3"] < 2.1
    # from R's own lipfd, everything after the smooth agrees (measured: harmonics 5.5e-11, scores 1.2e-11,
    # values 2.5e-12, regfd 1.0e-13, PDA weights 3.4e-14, force 4.7e-13; odesolv's times 9.2e-15 and
    # solutions 7.8e-14, umat 1.9e-14, xhat 5.4e-15)
    basis = rfda.create_bspline_basis((0.0, 0.35), 55, 6, data["liptime"])
    py2 = lip.run(data, lipfd=rfda.fd(np.asarray(r["lipfd"]).reshape(55, 20), basis))
    for key in list(lip.R_RESULTS)[4:]:
        if key != "WfdParEqual":
            assert _rel(py2[key], r[key]) < 1e-10, key
    # the comparisons could fail: the warps move the landmarks and the PDA weights are not zero
    assert np.max(np.abs(py2["defmat"])) > 1e-3
    assert min(np.max(np.abs(py2["bwt1"])), np.max(np.abs(py2["bwt2"]))) > 1.0
    _lip_ode_tolerance(py2, r)


def _lip_ode_tolerance(py: dict[str, Any], r: dict[str, Any]) -> None:
    """What R's own solver allows: its odesolv (EPS 1e-4, R's coefficients) against an independent solve."""
    from scipy.integrate import solve_ivp

    from mocapfda import rfda

    basis = rfda.create_bspline_basis((0.0, 0.35), 21)
    coef = np.column_stack([np.asarray(r["bwt1"]).ravel(), np.asarray(r["bwt2"]).ravel()])
    xp = np.asarray(r["xp"]).ravel()
    yp = np.asarray(r["yp"]).reshape(2, 2, -1, order="F")

    def rhs(t: float, y: np.ndarray) -> list[float]:  # u'' = -w0 u - w1 u' on R's weights
        w = rfda.eval_basis(np.array([t]), basis)[0] @ coef
        return [y[1], -w[0] * y[0] - w[1] * y[1]]

    ref = np.stack(
        [
            solve_ivp(rhs, (0.0, 0.35), y0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True).sol(xp)
            for y0 in ([1.0, 0.0], [0.0, 1.0])
        ],
        axis=1,
    )
    # R's solutions are 2.9e-2 (function) and 1.6e-2 (derivative) off the equation's solutions (measured):
    # EPS 1e-4 and rkck's 575/512 (mocapfda.rfda.odesolv's docstring). Agreement with R is then limited
    # by R's step control, not by this error: the port takes R's steps and matches R to 1e-13 on R's curves
    err = [np.max(np.abs(yp[d] - ref[d])) / np.max(np.abs(ref[d])) for d in range(2)]
    assert 1e-3 < min(err) and max(err) < 0.1, err
    # and the port, from R's weights' curves, is as far off the equation as R is (the same steps)
    ours = [np.max(np.abs(py["yp"][d] - ref[d])) / np.max(np.abs(ref[d])) for d in range(2)]
    np.testing.assert_allclose(ours, err, rtol=1e-6)


# ---------------------------------------------------------------- ElectricDemand.R


@pytest.mark.slow  # R's demo runs to its last loop: 11 s wall measured
def test_electricdemand_demo_stops_in_r_itself_and_why() -> None:
    from crosscheck.demos import run_r_demo
    from crosscheck.rbridge import get_session

    _, err = run_r_demo("ElectricDemand", {"one": "1"})
    assert err == "invalid 'times' argument"
    # why: $yhatfd partially matches fRegress's yhatfdobj (an fd), whose $fd partially matches fdnames;
    # eval.fd on that list takes nbasis from a missing basis: rep(1, NULL)
    r = get_session()(
        """function() { f <- fd(matrix(1:10, 5, 2), create.bspline.basis(c(0, 1), 5))
        res <- list(yhatfdobj = f, betaestlist = list())
        y <- res$yhatfd$fd
        list(isnames = identical(y, f$fdnames), err = tryCatch({eval.fd(0.5, y[1]); ""},
             error = function(e) conditionMessage(e)), rep = tryCatch({rep(1, NULL); ""},
             error = function(e) conditionMessage(e))) }"""
    )
    assert bool(_first(r["isnames"]))
    assert str(_first(r["err"])) == str(_first(r["rep"])) == "invalid 'times' argument"


def _printed_tables() -> list[np.ndarray]:
    """The three (loglam, df, gcv) tables the installed demo's comments show (R's printed output)."""
    from crosscheck.demos import r_data

    path = str(_first(r_data('system.file("demo", "ElectricDemand.R", package = "fda")')))
    rows = re.findall(
        r"^#\s*\[(\d+),\]\s+(\S+)\s+(\S+)\s+(\S+)\s*\**\s*$", open(path, encoding="utf-8").read(), flags=re.M
    )
    table = np.array([[float(v) for v in row[1:]] for row in rows])
    return [table[k : k + 9] for k in range(0, len(table), 9)]


@pytest.mark.slow  # data from R 6 s, the port 3 s, R's demo 7 s, R's two loops 3 s (measured wall)
def test_electricdemand_demo_matches_r() -> None:
    from crosscheck.demos import electric_demand, run_r_demo
    from crosscheck.rbridge import get_session

    py = electric_demand.run(electric_demand.load_data(), cases=3)  # 3 of the per-curve figures (plots only)
    r, err = run_r_demo("ElectricDemand", electric_demand.R_RESULTS, electric_demand.R_REPLACE)
    assert err == ""
    # measured: smooths <= 5.4e-15, df 4.1e-15, gcv 7.8e-13 (the GCV's SSE; DEVELOPERS.md "SSE and GCV"),
    # the regression's coefficients 5.0e-14 and 2.4e-13, fitted curves 1.1e-13
    for key in electric_demand.R_RESULTS:
        assert _rel(py[key], r[key]) < 1e-10, key
    # the demo overwrites df and gcv of its first two loops (all days, Sunday demand): R runs them alone
    loops = get_session()(
        """function() { ebasis <- create.bspline.basis(c(0, 48), 51); tobs <- matrix((1:48) - 0.5, 48, 1)
        one <- function(y) sapply(seq(-4, 0, 0.5), function(l) {
          f <- smooth.basis(tobs, y, fdPar(ebasis, 2, 10^l)); c(f$df, mean(f$gcv)) })
        list(all = one(SAelectdemand$y), sun = one(sundaydemand$y)) }"""
    )
    for name in ("all", "sun"):
        theirs = np.asarray(loops[name]).reshape(2, 9, order="F")
        assert _rel(py[f"df_{name}"], theirs[0]) < 1e-10
        assert _rel(py[f"gcv_{name}"], theirs[1]) < 1e-10
    # and the tables the demo's comments print (an earlier R's output, rounded) are reproduced to their digits
    printed = _printed_tables()
    assert len(printed) == 3
    for table, (df, gcv, digits) in zip(
        printed,
        ((py["df_all"], py["gcv_all"], 1), (py["df_sun"], py["gcv_sun"], 1), (py["df"], py["gcv"], 2)),
        strict=True,
    ):
        assert np.array_equal(np.round(df, 1 if digits == 1 else 2), table[:, 1])
        assert np.array_equal(np.round(gcv, digits), table[:, 2])
    assert len(py["figures"]) == 2 + 12 + 3 + 1 + 3
