"""Issue 25 (the rest of R fda): monotone / positive smoothing, CCA, the small helpers, plots, the porting table.

Live tests compare with R fda 6.3.0 through rpy2 (data sets loaded from R at test time); the others check
constructed answers, the porting table against fda's NAMESPACE, and the failure paths.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest
from skfda.representation.basis import FDataBasis

import mocapfda.rfda as rf
from crosscheck.rbridge import r_status

ROOT = Path(__file__).resolve().parent.parent
FDA_OK, FDA_WHY = r_status(require_fda=True)
live = pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")


def _porting_script():
    spec = importlib.util.spec_from_file_location("porting_table", ROOT / "docs" / "porting_table.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _r(code: str):
    from crosscheck.rbridge import get_session

    return get_session().function(code)


# ---------------------------------------------------------------- the porting table


def test_porting_table_lists_every_export_of_fda_namespace() -> None:
    script = _porting_script()
    tarball = script.default_tarball()
    if not tarball.is_file():
        pytest.skip(f"fda's CRAN source tarball not found at {tarball} (set MOCAPFDA_R_SRC)")
    exports = script.namespace_exports(tarball)
    assert len(exports) > 150  # the parser found the export list, not a fragment
    assert set(exports) == set(rf._porting.PORTING)


@pytest.mark.live_r
@live
def test_porting_table_lists_what_installed_fda_exports() -> None:
    exports = _r('function() sort(getNamespaceExports("fda"))')()
    assert set(np.atleast_1d(exports).tolist()) == set(rf._porting.PORTING)


def test_porting_page_is_up_to_date() -> None:
    page = (ROOT / "docs" / "porting.md").read_text(encoding="utf-8")
    assert page == _porting_script().render(), "docs/porting.md is stale: run python docs/porting_table.py"
    assert len(re.findall(r"^\| `", page, flags=re.M)) == len(rf._porting.PORTING)


def test_ported_names_exist_and_are_public() -> None:
    defined = set(vars(rf))
    for r_name, (py, _) in rf._porting.PORTING.items():
        state, _ = rf._porting.status(r_name, defined)
        if state.startswith("ported"):
            assert py in rf.__all__, (r_name, py)
            assert callable(getattr(rf, py)), (r_name, py)


def test_missing_r_functions_say_so_and_point_to_the_table() -> None:
    for name in ("eigen.pda", "register_newfd", "CSTR2", "fdPar", "pda.overlay"):
        with pytest.raises(AttributeError, match=r"R fda's .* docs/porting\.md"):
            getattr(rf, name)
    with pytest.raises(AttributeError, match=r"fdPar is mocapfda\.rfda\.fdpar"):
        _ = rf.fdPar  # type: ignore[attr-defined]
    with pytest.raises(AttributeError, match=r"not ported \(the CSTR"):
        _ = rf.CSTR2  # type: ignore[attr-defined]
    with pytest.raises(AttributeError) as err:
        _ = rf.no_such_thing  # type: ignore[attr-defined]
    assert "porting" not in str(err.value)  # not an R name: the plain message
    # a planned name (in the table, not defined yet) says so
    message = rf._porting.missing_attribute("fRegress", set())
    assert "not ported yet (planned as fregress)" in message and "docs/porting.md" in message


def test_dotted_r_names_reach_their_port() -> None:
    assert getattr(rf, "smooth.basis") is rf.smooth_basis
    assert getattr(rf, "smooth.monotone") is rf.smooth_monotone
    assert getattr(rf, "sd.fd") is rf.sd_fd
    assert getattr(rf, "stddev.fd") is rf.sd_fd
    assert getattr(rf, "pda.fd") is rf.pda_fd
    with pytest.raises(AttributeError, match="is not ported"):
        getattr(rf, "register.newfd")


# ---------------------------------------------------------------- fd, fd2list, fdnames, sd_fd


def test_fd_is_fd_from_r_in_r_order_with_names() -> None:
    b = rf.create_bspline_basis((0, 1), 5)
    coef = np.arange(15.0).reshape(5, 3)
    f = rf.fd(coef, basisobj=b, fdnames=["Age", ["a", "b", "c"], "Height"])
    np.testing.assert_array_equal(f.coefficients, rf.fd_from_r(b, coef).coefficients)
    assert f.argument_names == ("Age",) and f.sample_names == ("a", "b", "c") and f.coordinate_names == ("Height",)
    three = rf.fd(np.zeros((5, 2, 2)), b, {"time": "t", "reps": "curves", "values": ["x", "y"]})
    assert three.coordinate_names == ("x", "y")
    assert rf.fd(basisobj=b).n_samples == 1  # R's default coef: one zero curve
    parts = rf.fd2list(f)
    assert [p.n_samples for p in parts] == [1, 1, 1]
    np.testing.assert_array_equal(np.vstack([p.coefficients for p in parts]), f.coefficients)


def test_fd_and_fd2list_refuse_bad_input() -> None:
    b = rf.create_bspline_basis((0, 1), 5)
    with pytest.raises(TypeError, match="basisobj"):
        rf.fd(np.zeros(5))
    with pytest.raises(ValueError, match="nbasis = 5"):
        rf.fd(np.zeros((4, 2)), b)
    with pytest.raises(TypeError, match="complex"):
        rf.fd(np.zeros(5) + 1j, b)
    with pytest.raises(ValueError, match="three entries"):
        rf.fd(np.zeros((5, 2)), b, ["t", "x"])
    with pytest.raises(ValueError, match="3 names for 2 curves"):
        rf.fd(np.zeros((5, 2)), b, ["t", ["a", "b", "c"], "x"])
    with pytest.raises(ValueError, match="not univariate"):
        rf.fd2list(rf.fd(np.zeros((5, 2, 2)), b))


def test_sd_fd_is_std_fd() -> None:
    rng = np.random.default_rng(5)
    f = rf.fd(rng.normal(size=(7, 6)), rf.create_fourier_basis((0, 1), 7))
    np.testing.assert_array_equal(rf.sd_fd(f).coefficients, rf.std_fd(f).coefficients)
    with pytest.raises(ValueError, match="two curves"):
        rf.sd_fd(f[0])


# ---------------------------------------------------------------- lambda2df, df2lambda, smooth_fdpar


def test_lambda2df_known_answers() -> None:
    b = rf.create_bspline_basis((0, 1), 10)
    t = np.linspace(0, 1, 40)
    assert rf.lambda2df(t, b) == 10.0  # lambda 0: every basis function is free
    # huge lambda with D^2: only straight lines survive, 2 degrees of freedom
    assert abs(rf.lambda2df(t, b, lambda_=1e7) - 2.0) < 1e-4
    # the df falls as lambda grows
    dfs = [rf.lambda2df(t, b, lfd=2, lambda_=lam) for lam in (1e-8, 1e-6, 1e-4, 1e-2)]
    assert all(a > c for a, c in zip(dfs, dfs[1:], strict=False))
    lam = rf.df2lambda(t, b, lfd=2, df=5.0)
    assert abs(rf.lambda2df(t, b, lfd=2, lambda_=lam) - 5.0) < 0.05  # R's search stops at 1e-3 in log10(lambda)
    assert rf.df2lambda(t, b, df=10) == 0.0


def test_lambda_df_refuse_bad_input() -> None:
    b = rf.create_bspline_basis((0, 1), 6)
    t = np.linspace(0, 1, 20)
    with pytest.raises(ValueError, match="WTVEC of wrong length"):
        rf.lambda2df(t, b, wtvec=np.ones(3), lambda_=1.0)
    with pytest.raises(ValueError, match="positive"):
        rf.lambda2df(t, b, wtvec=-np.ones(20), lambda_=1.0)
    with pytest.raises(ValueError, match=">= 0"):
        rf.lambda2df(t, b, lambda_=-1.0)
    with pytest.raises(TypeError, match="real number"):
        rf.df2lambda(t, b, df="5")
    with pytest.raises(ValueError, match="df must be > 0"):
        rf.df2lambda(t, b, df=-1)
    with pytest.raises(TypeError, match="scalar scikit-fda Basis"):
        rf.lambda2df(t, "basis", lambda_=1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="empty"):
        rf.lambda2df([], b, lambda_=1.0)
    with pytest.warns(RuntimeWarning, match="lambda reduced"):
        rf.lambda2df(t, b, lambda_=1e20)


def test_smooth_fdpar_known_answers_and_bad_input() -> None:
    b = rf.create_bspline_basis((0, 1), 8)
    rng = np.random.default_rng(2)
    f = rf.fd(rng.normal(size=(8, 3)), b)
    np.testing.assert_allclose(rf.smooth_fdpar(f, 2, 0.0).coefficients, f.coefficients, atol=1e-10)
    # a straight line has no second derivative: any lambda leaves it as it is
    line = rf.project_basis(np.linspace(1, 3, 50), np.linspace(0, 1, 50), b)
    np.testing.assert_allclose(rf.coefs_to_r(rf.smooth_fdpar(rf.fd(line, b), 2, 1e3))[:, 0], line, atol=1e-8)
    with pytest.raises(ValueError, match="lambda_"):
        rf.smooth_fdpar(f, 2, -1.0)
    with pytest.raises(TypeError, match="FDataBasis"):
        rf.smooth_fdpar(np.zeros(3), 2, 1.0)  # type: ignore[arg-type]


@pytest.mark.live_r
@live
def test_small_helpers_match_r() -> None:
    r = _r(
        """function(t, nb, lam, df, coef) {
      t <- as.numeric(t); b <- create.bspline.basis(c(0, 1), nb); f <- fd(coef, b)
      list(l2d = lambda2df(t, b, lambda = lam), l2d1 = lambda2df(t, b, Lfdobj = 1, lambda = lam),
           d2l = df2lambda(t, b, Lfdobj = 2, df = df), d2l0 = df2lambda(t, b, df = df),
           sfp = smooth.fdPar(f, 2, lam)$coefs, sd = sd.fd(f)$coefs, n = length(fd2list(f)))
    }"""
    )
    rng = np.random.default_rng(3)
    for nb, lam, df in [(8, 1e-3, 5.0), (15, 1e-6, 9.5), (23, 1e-8, 12.0)]:
        t = np.sort(rng.uniform(0, 1, 40))
        coef = rng.normal(size=(nb, 4))
        out = r(t, nb, lam, df, coef)
        b = rf.create_bspline_basis((0, 1), nb)
        f = rf.fd(coef, b)
        assert abs(rf.lambda2df(t, b, lambda_=lam, inprod="r") - out["l2d"][0]) < 1e-10 * nb
        assert abs(rf.lambda2df(t, b, lfd=1, lambda_=lam, inprod="r") - out["l2d1"][0]) < 1e-10 * nb
        # R's Brent search, step for step: the same evaluations, so the same lambda to rounding
        assert abs(rf.df2lambda(t, b, lfd=2, df=df, inprod="r") / out["d2l"][0] - 1) < 1e-10
        assert abs(rf.df2lambda(t, b, df=df, inprod="r") / out["d2l0"][0] - 1) < 1e-10
        np.testing.assert_allclose(
            rf.coefs_to_r(rf.smooth_fdpar(f, 2, lam, inprod="r")), out["sfp"], rtol=0, atol=1e-10
        )
        sd = np.asarray(out["sd"]).reshape(nb, 1)
        np.testing.assert_allclose(rf.coefs_to_r(rf.sd_fd(f)), sd, rtol=0, atol=1e-10)
        assert len(rf.fd2list(f)) == int(out["n"][0])


# ---------------------------------------------------------------- monotone smoothing


def test_smooth_monotone_recovers_a_monotone_curve() -> None:
    t = np.linspace(0, 1, 41)
    truth = 3 + 5 * (t + 0.3 * np.sin(2 * np.pi * t) / (2 * np.pi))  # increasing: derivative 5 (1 + 0.3 cos) > 0
    noisy = truth + np.random.default_rng(11).normal(0, 0.02, t.size)
    fit = rf.smooth_monotone(t, noisy, rf.fdpar(rf.create_bspline_basis((0, 1), 10), 2, 1e-6))
    yhat = fit.beta[0, 0] + fit.beta[1, 0] * rf.eval_monfd(t, fit.wfd)[:, 0]
    assert np.max(np.abs(yhat - truth)) < 0.05
    fine = np.linspace(0, 1, 501)
    assert np.all(np.diff(rf.eval_monfd(fine, fit.wfd)[:, 0]) > 0)
    # eval_monfd's derivatives: exp W, then the chain rule, against central differences of order 0
    h = 1e-4
    x = np.linspace(0.1, 0.9, 9)
    d0 = [rf.eval_monfd(x + s * h, fit.wfd, 1)[:, 0] for s in (-1, 1)]
    np.testing.assert_allclose(rf.eval_monfd(x, fit.wfd, 2)[:, 0], (d0[1] - d0[0]) / (2 * h), rtol=1e-5)


def test_smooth_monotone_refuses_bad_input() -> None:
    b = rf.create_bspline_basis((0, 1), 6)
    par = rf.fdpar(b, 2, 1e-4)
    t = np.linspace(0, 1, 10)
    with pytest.raises(ValueError, match="at least 3"):
        rf.smooth_monotone(t[:2], t[:2], par)
    with pytest.raises(ValueError, match="one row per argument value"):
        rf.smooth_monotone(t, np.zeros(9), par)
    with pytest.raises(ValueError, match="outside the basis interval"):
        rf.smooth_monotone(t * 2, t, par)
    with pytest.raises(ValueError, match="positive"):
        rf.smooth_monotone(t, t, par, wtvec=np.zeros(10))
    with pytest.raises(ValueError, match="finite"):
        rf.smooth_monotone(t, np.where(t > 0.5, np.inf, t), par)
    with pytest.raises(TypeError, match="wfdpar must be an FdPar"):
        rf.smooth_monotone(t, t, "basis")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="iterlim"):
        rf.smooth_monotone(t, t, par, iterlim=-1)
    with pytest.raises(ValueError, match="conv"):
        rf.smooth_monotone(t, t, par, conv=0)
    with pytest.raises(ValueError, match="zmat"):
        rf.smooth_monotone(t, t, par, zmat=np.ones((3, 1)))
    with pytest.raises(ValueError, match="active"):
        rf.smooth_monotone(t, t, par, active=[True] * 3)
    with pytest.raises(ValueError, match="ignores penmat"):  # R's smooth.monotone calls eval.penalty
        rf.smooth_monotone(t, t, rf.fdpar(b, 2, 1e-4, penmat=np.eye(6)))
    w = rf.fd(np.zeros(6), b)
    with pytest.raises(ValueError, match="up to 3"):
        rf.eval_monfd(t, w, 4)
    with pytest.raises(TypeError, match="FDataBasis"):
        rf.eval_monfd(t, np.zeros(6))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="plain derivative"):
        rf.eval_monfd(t, w, rf.harmonic_acceleration(1.0))


_GROWTH = """function(nb, lam, ncurve, wt, zm, act) {
  age <- growth$age; hgt <- growth$hgtf[, 1:ncurve, drop = FALSE]; n <- length(age)
  wb <- create.bspline.basis(range(age), nb, 4)
  fp <- fdPar(fd(matrix(0, nb, 1), wb), 2, lam)
  w <- if (wt) 1 + (age > 10) else rep(1, n)
  z <- if (zm) cbind(1, as.numeric(age > 12)) else NULL
  a <- if (act) rep(TRUE, nb) else c(FALSE, rep(TRUE, nb - 1))
  invisible(capture.output(res <- smooth.monotone(age, hgt, fp, w, z, active = a, dbglev = 0)))
  fl <- if (ncurve == 1) list(res$Flist) else res$Flist
  list(age = age, hgt = hgt, coef = res$Wfdobj$coefs, beta = res$beta,
       f = sapply(fl, function(x) x$f), grad = sapply(fl, function(x) x$grad),
       yhat = if (is.null(res$yhatfd)) NULL else res$yhatfd$coefs,
       y2c = if (ncurve == 1) res$y2cMap else res$y2cMap[[1]],
       h0 = eval.monfd(age, res$Wfdobj, 0), h1 = eval.monfd(age, res$Wfdobj, 1),
       h2 = eval.monfd(age, res$Wfdobj, 2), h3 = eval.monfd(age, res$Wfdobj, 3))
}"""


@pytest.mark.live_r
@live
@pytest.mark.parametrize(
    ("nb", "lam", "ncurve", "wt", "zm", "act", "tol"),
    [
        (8, 1e-1, 1, False, False, True, 1e-9),
        (12, 1e-2, 3, True, False, True, 1e-9),
        (20, 1e-3, 2, False, False, False, 1e-9),
        (12, 1e-2, 1, False, True, True, 1e-9),
        # zmat with 20 basis functions: ~40 Newton steps at cosine angles of 0.01-0.03 (R's own trace), the
        # criterion falls slowly along a flat valley and rounding differences grow along the path; measured
        # 7e-9 (coefficients) and 3e-11 (criterion), hence the looser bound
        (20, 1e-3, 2, False, True, True, 1e-6),
    ],
)
def test_smooth_monotone_matches_r(nb: int, lam: float, ncurve: int, wt: bool, zm: bool, act: bool, tol: float) -> None:
    out = _r(_GROWTH)(nb, lam, ncurve, wt, zm, act)
    age, hgt = np.asarray(out["age"]), np.asarray(out["hgt"]).reshape(-1, ncurve)
    b = rf.create_bspline_basis((age.min(), age.max()), nb, 4)
    fit = rf.smooth_monotone(
        age,
        hgt,
        rf.fdpar(b, 2, lam),
        wtvec=1 + (age > 10) if wt else None,
        zmat=np.column_stack([np.ones_like(age), (age > 12).astype(float)]) if zm else None,
        active=np.r_[act, np.ones(nb - 1, bool)],
        dbglev=0,
        inprod="r",
    )
    coef = rf.coefs_to_r(fit.wfd)
    rcoef = np.asarray(out["coef"]).reshape(coef.shape)
    # the same optimiser path: the Newton steps see R's monfn/mongrad values to rounding, and the
    # fit agrees to a few 1e-11 of the coefficients' size (measured <= 8e-11); tol leaves room for BLAS
    np.testing.assert_allclose(coef, rcoef, rtol=0, atol=tol * np.abs(rcoef).max())
    np.testing.assert_allclose(fit.beta, np.asarray(out["beta"]).reshape(fit.beta.shape), rtol=tol)
    np.testing.assert_allclose([s.f for s in fit.flist], np.asarray(out["f"]).ravel(), rtol=tol)
    rg = np.asarray(out["grad"]).reshape(nb, -1)
    np.testing.assert_allclose(np.column_stack([s.grad for s in fit.flist]), rg, rtol=0, atol=tol * 10)
    np.testing.assert_allclose(fit.y2cmap[0], out["y2c"], rtol=0, atol=tol * np.abs(out["y2c"]).max())
    if zm:
        assert fit.yhatfd is None and out["yhat"] is None
    else:
        assert fit.yhatfd is not None
        ry = np.asarray(out["yhat"]).reshape(coef.shape)
        np.testing.assert_allclose(rf.coefs_to_r(fit.yhatfd), ry, rtol=0, atol=tol * np.abs(ry).max())
    for order in range(4):
        mine = rf.eval_monfd(age, fit.wfd, order)
        theirs = np.asarray(out[f"h{order}"]).reshape(mine.shape)
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=tol * np.abs(theirs).max())


# ---------------------------------------------------------------- positive smoothing


def test_smooth_pos_recovers_a_positive_curve_and_refuses_bad_input() -> None:
    t = np.linspace(0, 1, 51)
    truth = np.exp(np.sin(2 * np.pi * t))
    fit = rf.smooth_pos(t, truth, rf.fdpar(rf.create_bspline_basis((0, 1), 13), 2, 1e-8))
    assert np.max(np.abs(rf.eval_posfd(t, fit.wfd)[:, 0] - truth)) < 1e-2
    # first derivative: W' exp W against a central difference
    x = np.linspace(0.1, 0.9, 9)
    d = (rf.eval_posfd(x + 1e-5, fit.wfd) - rf.eval_posfd(x - 1e-5, fit.wfd)) / 2e-5
    np.testing.assert_allclose(rf.eval_posfd(x, fit.wfd, 1), d, rtol=1e-5)
    par = rf.fdpar(rf.create_bspline_basis((0, 1), 5), 2, 1e-4)
    with pytest.raises(ValueError, match="at least 2"):
        rf.smooth_pos([0.5], [1.0], par)
    with pytest.raises(ValueError, match="weights"):
        rf.smooth_pos(t, truth, par, wtvec=np.ones(3))
    with pytest.raises(ValueError, match="up to order 1"):
        rf.eval_posfd(t, fit.wfd, 2)
    with pytest.raises(ValueError, match="one variable"):
        rf.eval_posfd(t, rf.fd(np.zeros((13, 1, 2)), rf.create_bspline_basis((0, 1), 13)))


@pytest.mark.live_r
@live
@pytest.mark.parametrize(("nb", "lam", "wt"), [(11, 1e4, False), (21, 1e3, True)])
def test_smooth_pos_matches_r(nb: int, lam: float, wt: bool) -> None:
    out = _r(
        """function(nb, lam, wt) {
      day.5 <- seq(0.5, 364.5, 1); y <- CanadianWeather$dailyAv[, "Vancouver", "Precipitation.mm"]
      b <- create.fourier.basis(c(0, 365), nb)
      fp <- fdPar(b, vec2Lfd(c(0, (2*pi/365)^2, 0), c(0, 365)), lam)
      w <- if (wt) 1 + (day.5 > 180) else rep(1, 365)
      invisible(capture.output(res <- smooth.pos(day.5, y, fp, w, dbglev = 0)))
      list(t = day.5, y = y, coef = res$Wfdobj$coefs, f = res$Flist$f,
           v = eval.posfd(day.5, res$Wfdobj), d = eval.posfd(day.5, res$Wfdobj, 1))
    }"""
    )(nb, lam, wt)
    t, y = np.asarray(out["t"]), np.asarray(out["y"])
    b = rf.create_fourier_basis((0, 365), nb)
    par = rf.fdpar(b, rf.vec2lfd([0, (2 * np.pi / 365) ** 2, 0], (0, 365)), lam)
    fit = rf.smooth_pos(t, y, par, wtvec=1 + (t > 180) if wt else None, inprod="r")
    rc = np.asarray(out["coef"]).reshape(nb, 1)
    np.testing.assert_allclose(rf.coefs_to_r(fit.wfd), rc, rtol=0, atol=1e-10 * np.abs(rc).max())
    assert abs(fit.flist[0].f - float(np.asarray(out["f"]).ravel()[0])) < 1e-10 * abs(fit.flist[0].f)
    np.testing.assert_allclose(rf.eval_posfd(t, fit.wfd), np.asarray(out["v"]).reshape(-1, 1), rtol=1e-10)
    d = np.asarray(out["d"]).reshape(-1, 1)
    np.testing.assert_allclose(rf.eval_posfd(t, fit.wfd, 1), d, rtol=0, atol=1e-10 * np.abs(d).max())


# ---------------------------------------------------------------- CCA


def test_cca_fd_known_answer_and_bad_input() -> None:
    rng = np.random.default_rng(4)
    b = rf.create_fourier_basis((0, 1), 5)
    c = rng.normal(size=(5, 60))
    # the second set is a fixed invertible linear map of the first: canonical correlations are all 1
    mix = np.eye(5) + 0.3 * rng.normal(size=(5, 5))
    res = rf.cca_fd(rf.fd(c, b), rf.fd(mix @ c, b), ncan=3, ccafdpar1=rf.fdpar(b, 2, 0.0))
    np.testing.assert_allclose(res.ccacorr[:3], 1.0, atol=1e-10)
    np.testing.assert_allclose(np.corrcoef(res.ccavar1[:, 0], res.ccavar2[:, 0])[0, 1] ** 2, 1.0, atol=1e-10)
    np.testing.assert_allclose(np.sum(rf.coefs_to_r(res.ccawtfd1) ** 2, axis=0), 1.0)
    with pytest.raises(ValueError, match="replications are not equal"):
        rf.cca_fd(rf.fd(c, b), rf.fd(c[:, :10], b))
    with pytest.raises(ValueError, match="two curves"):
        rf.cca_fd(rf.fd(c[:, :1], b))
    with pytest.raises(ValueError, match="ncan"):
        rf.cca_fd(rf.fd(c, b), ncan=0)
    with pytest.raises(TypeError, match="FDataBasis"):
        rf.cca_fd(c)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="one variable"):
        rf.cca_fd(rf.fd(np.zeros((5, 4, 2)), b))
    with pytest.raises(TypeError, match="CcaFd"):
        rf.varmx_cca_fd(res.ccavar1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="nx"):
        rf.varmx_cca_fd(res, nx=1)


@pytest.mark.live_r
@live
@pytest.mark.parametrize(("nb", "lam"), [(19, 1e-9), (11, 1e-6)])
def test_cca_fd_and_varmx_match_r_on_gait(nb: int, lam: float) -> None:
    o = _r(
        """function(nb, lam) {
      gaittime <- as.numeric(dimnames(gait)[[1]]) * 20; gaitrange <- c(0, 20)
      b <- create.fourier.basis(gaitrange, nb)
      hip <- smooth.basis(gaittime, gait[, , 1], b)$fd; knee <- smooth.basis(gaittime, gait[, , 2], b)$fd
      p <- fdPar(b, vec2Lfd(c(0, (2*pi/20)^2, 0), gaitrange), lam)
      cc <- cca.fd(hip, knee, 3, p, p); vc <- varmx.cca.fd(cc)
      list(hip = hip$coefs, knee = knee$coefs, w1 = cc$ccawtfd1$coefs, w2 = cc$ccawtfd2$coefs,
           corr = cc$ccacorr, v1 = cc$ccavar1, v2 = cc$ccavar2,
           rw1 = vc$weight1$coefs, rw2 = vc$weight2$coefs, var = vc$variates, rot = vc$rotation)
    }"""
    )(nb, lam)
    b = rf.create_fourier_basis((0, 20), nb)
    p = rf.fdpar(b, rf.vec2lfd([0, (2 * np.pi / 20) ** 2, 0], (0, 20)), lam)
    cc = rf.cca_fd(rf.fd(o["hip"], b), rf.fd(o["knee"], b), 3, p, p, inprod="r")
    np.testing.assert_allclose(cc.ccacorr, o["corr"], rtol=0, atol=1e-10)
    # singular vectors have an arbitrary sign (LAPACK's, in R as here): align each pair on R's
    w1 = rf.coefs_to_r(cc.ccawtfd1)
    sign = np.sign(np.sum(w1 * o["w1"], axis=0))
    for mine, key in ((w1, "w1"), (rf.coefs_to_r(cc.ccawtfd2), "w2"), (cc.ccavar1, "v1"), (cc.ccavar2, "v2")):
        np.testing.assert_allclose(mine * sign, o[key], rtol=0, atol=1e-10 * np.abs(o[key]).max())
    if np.all(sign > 0):  # the rotation is R's when the signs are (they were in every run measured)
        vc = rf.varmx_cca_fd(cc)
        np.testing.assert_allclose(vc.rotation, o["rot"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(rf.coefs_to_r(vc.ccawtfd1), o["rw1"], rtol=0, atol=1e-10)
        var = np.asarray(o["var"])
        np.testing.assert_allclose(np.stack([vc.ccavar1, vc.ccavar2], axis=2), var, atol=1e-10 * np.abs(var).max())


# ---------------------------------------------------------------- plots


def test_plots_draw_the_values() -> None:
    from matplotlib.figure import Figure

    rng = np.random.default_rng(8)
    b = rf.create_fourier_basis((0, 1), 5)
    f = rf.fd(rng.normal(size=(5, 12)), b, ["t", None, "angle"])
    fig = rf.plot_fd(f, lfd=1, nx=51)
    lines = fig.axes[0].lines
    assert len(lines) == 12
    np.testing.assert_allclose(lines[3].get_ydata(), rf.eval_fd(np.linspace(0, 1, 51), f, 1)[:, 3])
    assert fig.axes[0].get_ylabel() == "angle"
    own = Figure()
    ax = own.subplots()
    assert rf.plot_fd(f, axes=ax) is own  # draws on the Axes passed in
    p = rf.pca_fd(f, 3)
    pts = rf.plotscores(p, 3, labels=[str(i) for i in range(12)]).axes[0].collections[0].get_offsets()
    np.testing.assert_allclose(pts, p.scores[:, [0, 2]])
    cc = rf.cca_fd(f, rf.fd(rng.normal(size=(5, 12)), b), ncan=2, ccafdpar1=rf.fdpar(b, 2, 1e-3))
    cf = rf.plot_cca_fd(cc)
    np.testing.assert_allclose(cf.axes[3].lines[0].get_ydata(), rf.eval_fd(np.linspace(0, 1, 201), cc.ccawtfd2)[:, 1])
    with pytest.raises(ValueError, match="harmonic numbers in 1..3"):
        rf.plotscores(p, (1, 4))
    with pytest.raises(TypeError, match="PcaFd"):
        rf.plotscores(f)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="labels"):
        rf.plotscores(p, labels=["a"])
    with pytest.raises(ValueError, match="nx"):
        rf.plot_fd(f, nx=1)
    with pytest.raises(ValueError, match="needs 4 Axes"):
        rf.plot_cca_fd(cc, axes=[ax])
    with pytest.raises(TypeError, match="RegisterFd"):
        rf.plotreg_fd(cc)  # type: ignore[arg-type]


def test_new_names_return_scikit_fda_objects() -> None:
    b = rf.create_bspline_basis((0, 1), 6)
    assert isinstance(rf.fd(np.zeros(6), b), FDataBasis)


# ---------------------------------------------------------------- PDA


def test_pda_fd_known_answer_and_bad_input() -> None:
    # x'' = -omega^2 x is solved exactly by sin and cos: the weight of x is omega^2, that of x' zero
    t = np.linspace(0, 1, 401)
    omega = 3 * np.pi
    b = rf.create_bspline_basis((0, 1), 60, 7)
    x = rf.fd(rf.project_basis(np.column_stack([np.sin(omega * t), np.cos(omega * t), np.sin(omega * t + 1)]), t, b), b)
    const = rf.create_constant_basis((0, 1))
    res = rf.pda_fd(x, [const, const])
    assert abs(res.bwtlist[0].coefficients[0, 0] / omega**2 - 1) < 1e-6
    assert abs(res.bwtlist[1].coefficients[0, 0]) < 1e-4
    assert np.max(np.abs(rf.eval_fd(t, res.resfdlist[0]))) < 1e-3 * omega**2
    with pytest.raises(ValueError, match="ignores penmat"):
        rf.pda_fd(x, [rf.fdpar(const, 0, 1.0, penmat=np.eye(1))])
    with pytest.raises(ValueError, match="forcing functions"):
        rf.pda_fd(x, [const, const], awtlist=[const])
    with pytest.raises(ValueError, match="no coefficient functions"):
        rf.pda_fd(x, [])
    with pytest.raises(TypeError, match="FdPar"):
        rf.pda_fd(x, ["basis"])
    with pytest.raises(TypeError, match="xfdlist"):
        rf.pda_fd(np.zeros(3), [const])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="range"):
        rf.pda_fd(x, [rf.create_constant_basis((0, 2))])
    with pytest.raises(ValueError, match="Length of BWTLIST"):
        rf.pda_fd([x, x], [[[const], [const]]])
    # orders may differ (tests/test_rfda_pda_forcing.py); the same curves twice make the equations singular
    with pytest.raises(ValueError, match="singular"):
        rf.pda_fd([x, x], [[[const], [const, const]], [[const], [const]]])
    with pytest.raises(ValueError, match="same curves"):
        rf.pda_fd([x, x[:2]], [[[const], [const]], [[const], [const]]])


@pytest.mark.live_r
@live
@pytest.mark.parametrize(("nb", "nbw", "lam"), [(60, 11, 1e-8), (40, 7, 1e-4)])
def test_pda_fd_matches_r_on_handwriting(nb: int, nbw: int, lam: float) -> None:
    o = _r(
        """function(nb, nbw, lam) {
      fdatime <- seq(0, 2.3, len = 1401); rg <- c(0, 2.3)
      b <- create.bspline.basis(rg, nb, 6)
      X <- smooth.basis(fdatime, handwrit[, 1:5, 1], b)$fd; Y <- smooth.basis(fdatime, handwrit[, 1:5, 2], b)$fd
      p <- fdPar(fd(matrix(0, nbw, 1), create.bspline.basis(rg, nbw, 4)), 1, lam)
      pl <- list(p, p)
      res <- pda.fd(list(X, Y), list(list(pl, pl), list(pl, pl)))
      uni <- pda.fd(X, list(p, p))
      list(X = X$coefs, Y = Y$coefs,
           b = sapply(1:2, function(i) sapply(1:2, function(k) sapply(1:2, function(j) res$bwtlist[[i]][[k]][[j]]$fd$coefs))),
           r1 = res$resfdlist[[1]]$coefs, u = sapply(1:2, function(j) uni$bwtlist[[j]]$fd$coefs),
           ur = uni$resfdlist[[1]]$coefs)
    }"""
    )(nb, nbw, lam)
    b = rf.create_bspline_basis((0, 2.3), nb, 6)
    xfd, yfd = rf.fd(o["X"], b), rf.fd(o["Y"], b)
    p = rf.fdpar(rf.create_bspline_basis((0, 2.3), nbw, 4), 1, lam)
    res = rf.pda_fd([xfd, yfd], [[[p, p], [p, p]], [[p, p], [p, p]]], inprod="r")
    rb = np.asarray(o["b"]).reshape(nbw, 2, 2, 2, order="F")  # coefficient, order j, variable k, equation i
    mine = np.stack(
        [
            np.stack([np.stack([rf.coefs_to_r(res.bwtlist[i][k][j])[:, 0] for j in range(2)], 1) for k in range(2)], 2)
            for i in range(2)
        ],
        3,
    )
    # the same trapezoid normal equations: measured 4e-14 of the weights' size
    np.testing.assert_allclose(mine, rb, rtol=0, atol=1e-10 * np.abs(rb).max())
    np.testing.assert_allclose(rf.coefs_to_r(res.resfdlist[0]), o["r1"], rtol=0, atol=1e-10 * np.abs(o["r1"]).max())
    uni = rf.pda_fd(xfd, [p, p], inprod="r")
    u = np.column_stack([rf.coefs_to_r(w)[:, 0] for w in uni.bwtlist])
    np.testing.assert_allclose(u, o["u"], rtol=0, atol=1e-10 * np.abs(o["u"]).max())
    np.testing.assert_allclose(rf.coefs_to_r(uni.resfdlist[0]), o["ur"], rtol=0, atol=1e-10 * np.abs(o["ur"]).max())


def test_fdnames_reach_the_curves_of_data2fd_and_smooth_basis_par() -> None:
    t = np.linspace(0, 1, 11)
    y = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)])
    names = ["Time (s)", ["left", "right"], "Angle (deg)"]
    fit = rf.smooth_basis_par(t, y, lambda_=1e-6, fdnames=names)
    assert fit.fd.sample_names == ("left", "right") and fit.fd.argument_names == ("Time (s)",)
    np.testing.assert_array_equal(fit.fd.coefficients, rf.smooth_basis_par(t, y, lambda_=1e-6).fd.coefficients)
    assert rf.data2fd(t, y, fdnames=names).coordinate_names == ("Angle (deg)",)
    with pytest.raises(ValueError, match="three entries"):
        rf.data2fd(t, y, fdnames=["t"])


@pytest.mark.parametrize("name", ["_cca", "_fdextra", "_monsmooth", "_pda", "_plots2", "_porting"])
def test_doctests_of_the_new_modules(name: str) -> None:
    import doctest
    import importlib

    module = importlib.import_module(f"mocapfda.rfda.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0
