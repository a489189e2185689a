"""landmarkreg / register_fd / smooth_morph: R's behaviour, recorded R outputs, bad input."""

from __future__ import annotations

import doctest
import importlib
import warnings

import numpy as np
import pytest

from crosscheck.agreement import max_rel_diff
from crosscheck.cases_registration import (
    R_TOL,
    REGISTRATION_CASES_BY_NAME,
    load_registration_fixtures,
    make_registration_inputs,
    py_registration_case,
    registration_checks,
)
from crosscheck.rbridge import r_status
from mocapfda.rfda import (
    create_bspline_basis,
    create_fourier_basis,
    eval_fd,
    fdpar,
    landmarkreg,
    register_fd,
    smooth_basis,
    smooth_morph,
)
from mocapfda.rfda._monotone import monfn, mongrad, polint0, zerobasis

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.mark.parametrize("name", ["_registration", "_plots", "_monotone"])
def test_doctests(name: str) -> None:
    module = importlib.import_module(f"mocapfda.rfda.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0


# ------------------------------------------------------------- building blocks


def test_zerobasis_is_orthonormal_with_zero_column_sums() -> None:
    for k in (2, 3, 4, 7):
        z = zerobasis(k)
        assert z.shape == (k, k - 1)
        np.testing.assert_allclose(z.T @ z, np.eye(k - 1), atol=1e-14)
        np.testing.assert_allclose(z.sum(axis=0), 0.0, atol=1e-14)


def test_polint_extrapolates_a_polynomial_in_h_exactly() -> None:
    h = 0.25 ** np.arange(5)
    value, correction = polint0(h, (3.0 + 2 * h - h**3)[:, None])
    assert value[0] == pytest.approx(3.0, abs=1e-12)
    assert abs(correction[0]) < 1e-3


def test_monfn_integrates_exp_w_and_mongrad_is_its_derivative() -> None:
    basis = create_bspline_basis((0, 2), 5)
    coef = np.array([0.3, -0.2, 0.5, 0.1, -0.4])
    x = np.linspace(0, 2, 9)
    h = monfn(x, basis, coef)
    # exp(W) integrated by an independent quadrature
    from scipy.integrate import quad

    from mocapfda.rfda import basis_matrix

    def ew(t: float) -> float:
        return float(np.exp(basis_matrix(basis, [t]) @ coef)[0])

    ref = np.array([quad(ew, 0, xi)[0] for xi in x])
    np.testing.assert_allclose(h, ref, rtol=0, atol=1e-6)  # R's cumulative trapezoid, >= 1024 steps
    eps = 1e-6
    g = mongrad(x, basis, coef)
    numeric = np.column_stack(
        [(monfn(x, basis, coef + eps * e) - monfn(x, basis, coef - eps * e)) / (2 * eps) for e in np.eye(5)]
    )
    # mongrad integrates on R's finest grid (its convergence test is never passed before round 15),
    # monfn on the first converged one (round 11): their trapezoid errors differ by ~1e-6
    np.testing.assert_allclose(g, numeric, atol=1e-5)


def test_smooth_morph_passes_through_the_points() -> None:
    par = fdpar(create_bspline_basis((0, 1), 6), 2, 1e-8)
    x, y = np.array([0, 0.3, 0.7, 1.0]), np.array([0, 0.45, 0.8, 1.0])
    w = smooth_morph(x, y, (0, 1), par)
    h = monfn(x, w.basis, w.coefficients[0])
    np.testing.assert_allclose(h / h[-1], y, atol=1e-3)
    assert abs(w.coefficients.sum()) < 1e-12  # R's zerobasis constraint


# ------------------------------------------------------------- behaviour


def _knee_case(n: int = 4):
    case = REGISTRATION_CASES_BY_NAME["landmark_gait_knee"]
    inputs = make_registration_inputs(case)
    t = inputs["argvals"]
    fd = smooth_basis(t, inputs["y"][:, :n], create_bspline_basis((0, 100), 23)).fd
    return t, fd, inputs["ximarks"][:n], inputs["x0marks"]


def test_landmarkreg_moves_each_landmark_to_the_target() -> None:
    _t, fd, xi, x0 = _knee_case()
    # R's default W for two landmarks (4 cubic B-splines, no interior knot) meets the landmarks too,
    # but with wild warps in between (h(10) = 42 on curve 1), which its inverse cannot follow
    default = landmarkreg(fd, xi, x0, inprod="r")
    np.testing.assert_allclose(eval_fd(x0, default.warpfd).T, xi, atol=0.05)
    w = fdpar(create_bspline_basis((0, 100), 7), 2, 1e-2)
    reg = landmarkreg(fd, xi, x0, wfdpar=w, wfdpar0=w, inprod="r")
    # the warp maps target times to curve times: h(x0) = xi
    h = eval_fd(x0, reg.warpfd)
    np.testing.assert_allclose(h.T, xi, atol=0.01)
    # the swing peak (2nd landmark) of every registered curve is at the target 72 %
    grid = np.linspace(50, 90, 801)
    peaks = grid[eval_fd(grid, reg.regfd).argmax(axis=0)]
    np.testing.assert_allclose(peaks, x0[1], atol=0.3)
    unreg = grid[eval_fd(grid, fd).argmax(axis=0)]
    assert np.abs(unreg - x0[1]).max() > 2.0  # it was not there before
    # warps are strictly increasing and fix the ends
    hv = eval_fd(np.linspace(0, 100, 201), reg.warpfd)
    assert np.all(np.diff(hv, axis=0) > 0)
    # the ends are fixed on the fine grid; warpfd is their least-squares fit in the curve basis
    np.testing.assert_allclose(hv[[0, -1]], [[0.0] * 4, [100.0] * 4], atol=1e-4)


def test_landmarkreg_keeps_a_curve_already_at_the_target() -> None:
    # R stops with "Initial slope not negative" here; mocapfda leaves the curve unwarped
    t, fd, xi, x0 = _knee_case(2)
    xi = xi.copy()
    xi[1] = x0
    reg = landmarkreg(fd, xi, x0, inprod="r")
    v = eval_fd(t, reg.regfd)[:, 1] - eval_fd(t, fd)[:, 1]
    assert np.abs(v).max() < 1e-6 * np.abs(eval_fd(t, fd)).max() + 1e-6


def test_register_fd_reduces_the_distance_to_the_target_and_finds_shifts() -> None:
    case = REGISTRATION_CASES_BY_NAME["register_gait_hip_periodic"]
    inputs = make_registration_inputs(case)
    t = inputs["argvals"]
    fd = smooth_basis(t, inputs["y"], create_fourier_basis((0, 100), 15)).fd
    target = fd[0]
    reg = register_fd(target, fd[1:], periodic=True, crit=1, conv=1e-8)
    tv = eval_fd(t, target)
    before = np.abs(eval_fd(t, fd[1:]) - tv).max()
    after = np.abs(eval_fd(t, reg.regfd) - tv).max()
    assert after < before / 3
    rng = np.random.default_rng(case.seed)
    true_shift = rng.uniform(-6, 6, case.n_curves)
    # curve(t) is the template at t - s_i; registered to curve 0: shift s_i - s_0
    np.testing.assert_allclose(reg.shift, true_shift[1:] - true_shift[0], atol=0.5)


def test_register_fd_first_argument_alone_registers_to_the_mean() -> None:
    case = REGISTRATION_CASES_BY_NAME["register_gait_knee_crit1"]
    inputs = make_registration_inputs(case)
    fd = smooth_basis(inputs["argvals"], inputs["y"][:, :2], create_bspline_basis((0, 100), 23)).fd
    a = register_fd(fd, crit=1)
    b = register_fd(None, fd, crit=1)
    np.testing.assert_array_equal(a.regfd.coefficients, b.regfd.coefficients)
    assert a.iterations.shape == (2,) and np.all(a.iterations >= 1)
    np.testing.assert_array_equal(a.shift, 0.0)


def test_registration_inputs_are_checked() -> None:
    _t, fd, xi, x0 = _knee_case(2)
    with pytest.raises(ValueError, match="strictly inside"):
        landmarkreg(fd, np.c_[xi[:, 0], np.full(2, 100.0)], x0)
    with pytest.raises(ValueError, match="nmarks"):
        landmarkreg(fd, xi[:, :1], x0)
    with pytest.raises(ValueError, match="rows"):
        landmarkreg(fd, xi[:1], x0)
    with pytest.raises(ValueError, match="single landmark|order 4"):
        landmarkreg(fd, xi[:, :1], x0[:1])
    with pytest.raises(ValueError, match="inprod"):
        landmarkreg(fd, xi, x0, inprod="R")
    with pytest.raises(TypeError, match="FDataBasis"):
        register_fd(np.zeros(3))
    with pytest.raises(ValueError, match="crit"):
        register_fd(fd, crit=3)
    with pytest.raises(ValueError, match="Fourier"):
        register_fd(fd, periodic=True)
    with pytest.raises(TypeError, match="B-spline"):
        register_fd(fd, wfdparobj=create_fourier_basis((0, 100), 3))
    with pytest.raises(ValueError, match="iterlim"):
        register_fd(fd, iterlim=0)
    with pytest.raises(ValueError, match="interval"):
        smooth_morph([0.1, 0.5, 1], [0, 0.5, 1], (0, 1), create_bspline_basis((0, 1), 4))


def test_registration_refuses_unordered_landmarks_and_w_on_another_interval() -> None:
    # R checks none of these; decreasing target landmarks gave a nearly flat warp without a word (issue 12)
    _t, fd, xi, x0 = _knee_case(2)
    with pytest.raises(ValueError, match=r"x0marks must be strictly increasing.*\[72.0, 60.0\].*Sort them"):
        landmarkreg(fd, xi[:, ::-1], x0[::-1])
    with pytest.raises(ValueError, match="x0marks must be strictly increasing"):
        landmarkreg(fd, xi, [60.0, 60.0])
    swapped = xi.copy()
    swapped[1] = swapped[1, ::-1]
    with pytest.raises(ValueError, match=r"ximarks must be strictly increasing.*1 row\(s\).*row 1"):
        landmarkreg(fd, swapped, x0)
    with pytest.raises(ValueError, match="ximarks must be strictly increasing.*row 0"):
        landmarkreg(fd[0], xi[0, ::-1], x0)  # one curve, its landmarks as a vector
    with pytest.raises(ValueError, match=r"x0lim \(0.0, 90.0\) is not the curves' interval \(0.0, 100.0\)"):
        landmarkreg(fd, xi, [50.0, 60.0], x0lim=(0, 90))
    on_200 = fdpar(create_bspline_basis((0, 200), 7), 2, 1e-2)
    on_100 = fdpar(create_bspline_basis((0, 100), 7), 2, 1e-2)
    with pytest.raises(ValueError, match=r"basis of wfdpar \(W\) is on \(0.0, 200.0\).*curves are on \(0.0, 100.0\)"):
        landmarkreg(fd, xi, x0, wfdpar=on_200, wfdpar0=on_100)
    with pytest.raises(ValueError, match=r"basis of wfdpar0 \(W\) is on \(0.0, 200.0\)"):
        landmarkreg(fd, xi, x0, wfdpar=on_100, wfdpar0=on_200)
    with pytest.raises(ValueError, match=r"basis of wfdpar \(W\) is on \(0.0, 200.0\)"):
        landmarkreg(fd, xi, x0, WfdPar=create_bspline_basis((0, 200), 7))  # R's name, a bare basis
    with pytest.raises(ValueError, match=r"basis of wfdparobj \(W\) is on \(0.0, 200.0\)"):
        register_fd(fd[0], fd[1], wfdparobj=create_bspline_basis((0, 200), 2, 2), crit=1)
    from skfda.representation.basis import FDataBasis

    with pytest.raises(ValueError, match=r"basis of wfdparobj \(W\) is on \(-1.0, 100.0\)"):
        register_fd(fd[0], fd[1], wfdparobj=FDataBasis(create_bspline_basis((-1, 100), 2, 2), [[0.0, 0.0]]))
    # the interval given as x0lim explicitly, and W bases on it, still register
    ok = landmarkreg(fd, xi, x0, x0lim=(0, 100), wfdpar=on_100, wfdpar0=on_100)
    np.testing.assert_allclose(eval_fd(x0, ok.warpfd).T, xi, atol=0.05)


# ------------------------------------------------------------- against R


def test_recorded_r_registrations_are_reproduced() -> None:
    checks = registration_checks("fixtures")
    assert {c.case for c in checks} == set(REGISTRATION_CASES_BY_NAME)
    assert len(checks) >= 20
    bad = [(c.case, c.quantity, c.inprod, c.max_rel_diff) for c in checks if not c.passed]
    assert not bad
    versions, _ = load_registration_fixtures()
    assert versions["fda_version"] == "6.3.0"


def test_exact_mode_departs_from_r_where_r_penalises_the_monomials() -> None:
    # R's default landmarkreg W (4 cubic B-splines, no interior knots): R's eval.penalty is the
    # monomials' penalty, so the exact mode answers a different question (documented)
    _, cases = load_registration_fixtures()
    inputs, r_out = cases["landmark_gait_knee"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ours = py_registration_case(REGISTRATION_CASES_BY_NAME["landmark_gait_knee"], inputs, "exact")
    assert max_rel_diff(ours["regfd"], r_out["regfd"]) > 100 * R_TOL


def test_harness_catches_a_wrong_warp(monkeypatch: pytest.MonkeyPatch) -> None:
    import mocapfda.rfda._registration as reg

    real = reg.monfn
    monkeypatch.setattr(reg, "monfn", lambda x, b, c: real(x, b, c * (1 + 1e-6)))
    checks = registration_checks("fixtures", cases=["register_gait_knee_crit1"])
    assert any(not c.passed for c in checks)


FDA_OK, FDA_WHY = r_status(require_fda=True)


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_registration_agrees() -> None:
    checks = registration_checks("live", cases=["register_gait_knee_crit1", "register_growth_velocity"])
    assert checks and all(c.passed for c in checks)


def test_skfda_registration_differs_from_r_as_documented() -> None:
    # the claims of docs/skfda_to_r.md, "Registration"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from crosscheck.cases_registration import skfda_comparison

        c = skfda_comparison()
    assert c["landmark_skfda_landmark_miss"] < 1e-10 < c["landmark_r_landmark_miss"] < 1e-3
    assert 1.0 < c["landmark_warp_max_abs_diff"] < 10.0
    assert 1e-2 < c["landmark_registered_rel_diff"] < 0.2
    assert c["landmark_default_warp_max_abs_diff"] > 10.0
    assert c["landmark_default_registered_rel_diff"] > 0.1
    assert 0.1 < c["shift_r_vs_skfda_default"] < 1.0
    assert 0.1 < c["shift_r_crit1_vs_skfda_fixed_target"] < 1.0
    assert c["shift_skfda_converged_common_drift"] > 1.0
    assert c["shift_r_warp_W_slope_max"] > 0.05
    assert max(c["shift_r_vs_truth"], c["shift_skfda_default_vs_truth"]) < 0.5


_R_GROWTH_EXAMPLE = """
function() {
  # R's register.fd help example (Berkeley boys' growth velocities), as in man/register.fd.Rd
  nage <- length(growth$age)
  basis <- create.bspline.basis(range(growth$age), nage + 4, 6, growth$age)
  hgt <- smooth.basis(growth$age, growth$hgtm, fdPar(fd(matrix(0, nage + 4, 1), basis), 2, 0.03))$fd
  smBv <- deriv.fd(hgt, 1)[1:2]
  Wbasis <- create.bspline.basis(range(growth$age), 4)
  WP <- fdPar(fd(matrix(0, 4, 1), Wbasis), Lfdobj = 2, lambda = 0.01)
  out <- utils::capture.output({
    r0 <- register.fd(mean.fd(smBv), smBv, dbglev = 0)
    r1 <- register.fd(mean.fd(smBv), smBv, WP, dbglev = 0)
  })
  list(age = growth$age, coefs = smBv$coefs, reg0 = r0$regfd$coefs, W0 = r0$Wfd$coefs,
       reg1 = r1$regfd$coefs, W1 = r1$Wfd$coefs, warp1 = r1$warpfd$coefs)
}
"""


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_own_register_fd_example() -> None:
    # the data stay in R: only the velocity curves' coefficients come over, nothing is stored
    from crosscheck.rbridge import get_session
    from mocapfda.rfda import coefs_to_r, fd_from_r, mean_fd

    r = get_session()(_R_GROWTH_EXAMPLE)
    age = np.asarray(r["age"], float)
    basis = create_bspline_basis((age[0], age[-1]), norder=6, breaks=age)
    fd = fd_from_r(basis, np.asarray(r["coefs"], float))
    r0 = register_fd(mean_fd(fd), fd, inprod="r")
    assert max_rel_diff(coefs_to_r(r0.regfd), r["reg0"]) < 1e-10
    assert max_rel_diff(coefs_to_r(r0.Wfd), r["W0"]) < 1e-10
    w = fdpar(create_bspline_basis((age[0], age[-1]), 4), 2, 0.01)
    r1 = register_fd(mean_fd(fd), fd, w, inprod="r")
    for ours, key in ((r1.regfd, "reg1"), (r1.Wfd, "W1"), (r1.warpfd, "warp1")):
        assert max_rel_diff(coefs_to_r(ours), r[key]) < R_TOL


def test_register_fd_takes_starting_w_coefficients() -> None:
    from skfda.representation.basis import FDataBasis

    t = np.linspace(0, 1, 101)
    fit = smooth_basis(t, np.c_[np.sin(2 * np.pi * t), np.sin(2 * np.pi * t**1.3)], create_bspline_basis((0, 1), 23)).fd
    wb = create_bspline_basis((0, 1), 2, 2)
    zero = register_fd(fit[0], fit[1], FDataBasis(wb, [[0.0, 0.0]]))
    np.testing.assert_array_equal(zero.regfd.coefficients, register_fd(fit[0], fit[1]).regfd.coefficients)
    started = register_fd(fit[0], fit[1], FDataBasis(wb, [[0.0, 0.3]]))
    assert started.Wfd.coefficients[0, 1] != zero.Wfd.coefficients[0, 1]  # another path
    with pytest.raises(ValueError, match="give 1 or 1"):
        register_fd(fit[0], fit[1], FDataBasis(wb, np.zeros((3, 2))))


_R_LIP_DEMO = """
function() {
  # R fda's demo/lip.R, its landmark registration (the lip data stay in R). The demo passes
  # WfdPar as the 4th positional argument, which is x0lim since fda 6 (R stops there): by name here.
  lipfd <- smooth.basisPar(liptime, lip, 6, Lfdobj = int2Lfd(4), lambda = 1e-12)$fd
  lipmeanmarks <- apply(lipmarks, 2, mean)
  wbreaks <- c(0, lipmeanmarks, 0.35)
  warpbasis <- create.bspline.basis(nbasis = 6, norder = 4, breaks = wbreaks)
  WfdPar <- fdPar(fd(matrix(0, 6, 1), warpbasis), 2, 1e-4)
  log <- utils::capture.output(reg <- landmarkreg(lipfd, as.matrix(lipmarks), lipmeanmarks, WfdPar = WfdPar))
  list(coefs = lipfd$coefs, breaks = lipfd$basis$params, rangeval = lipfd$basis$rangeval,
       norder = norder(lipfd$basis), marks = as.matrix(lipmarks), meanmarks = lipmeanmarks, wbreaks = wbreaks,
       regfd = reg$regfd$coefs, warpfd = reg$warpfd$coefs, warpinvfd = reg$warpinvfd$coefs, Wfd = reg$Wfd$coefs)
}
"""


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
def test_live_r_own_lip_demo_landmarkreg() -> None:
    from crosscheck.rbridge import get_session
    from mocapfda.rfda import coefs_to_r, fd_from_r

    r = get_session()(_R_LIP_DEMO)
    rng = tuple(float(v) for v in np.asarray(r["rangeval"], float))
    inner = np.asarray(r["breaks"], float)
    basis = create_bspline_basis(
        rng, norder=int(np.asarray(r["norder"]).ravel()[0]), breaks=np.r_[rng[0], inner, rng[1]]
    )
    fd = fd_from_r(basis, np.asarray(r["coefs"], float))
    w = fdpar(create_bspline_basis(rng, 6, 4, breaks=np.asarray(r["wbreaks"], float)), 2, 1e-4)
    reg = landmarkreg(fd, np.asarray(r["marks"], float), np.asarray(r["meanmarks"], float), WfdPar=w, inprod="r")
    for key in ("regfd", "warpfd", "warpinvfd", "Wfd"):
        assert max_rel_diff(coefs_to_r(getattr(reg, key)), np.asarray(r[key], float)) < R_TOL, key


def test_r_argument_names_are_accepted_by_keyword() -> None:
    t, fd, xi, x0 = _knee_case(2)
    w = fdpar(create_bspline_basis((0, 100), 7), 2, 1e-2)
    a = landmarkreg(fd, xi, x0, WfdPar=w, WfdPar0=w)
    b = landmarkreg(fd, xi, x0, wfdpar=w, wfdpar0=w)
    np.testing.assert_array_equal(a.regfd.coefficients, b.regfd.coefficients)
    with pytest.raises(TypeError, match="both"):
        landmarkreg(fd, xi, x0, WfdPar=w, wfdpar=w)
    wb = create_bspline_basis((0, 100), 2, 2)
    c = register_fd(fd[0], fd[1], WfdParobj=wb, crit=1)
    d = register_fd(fd[0], fd[1], wfdparobj=wb, crit=1)
    np.testing.assert_array_equal(c.Wfd.coefficients, d.Wfd.coefficients)
