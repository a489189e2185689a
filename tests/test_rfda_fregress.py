"""fregress, fregress_stderr, fregress_cv, linmod, tperm_fd, fperm_fd against R fda, live, on R's own data.

R's data sets (CanadianWeather, growth) are loaded from R at test time. ``inprod="r"`` must match R
to 1e-10 relative (R's own solvers agree to rounding here: we measure ~1e-14); ``"exact"`` differs by
R's numerical integration error (R's weighted Romberg stops at a relative correction of 1e-4), which
is checked to stay small but is not zero. Known answers (OLS, PRESS) and bad input run without R.
"""

from __future__ import annotations

import numpy as np
import pytest
from skfda.representation.basis import BSplineBasis, ConstantBasis, FDataBasis, FourierBasis

from crosscheck.rbridge import r_status
from mocapfda import rfda

FDA_OK, FDA_WHY = r_status(require_fda=True)
live = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
]


def rel(a: object, b: object) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.size == b.size:  # R returns 1-vectors and column matrices where we return scalars and vectors
        a, b = a.ravel(), b.ravel()
    assert a.shape == b.shape, (a.shape, b.shape)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def coefs(fds: list[FDataBasis]) -> np.ndarray:
    return np.column_stack([f.coefficients[0] for f in fds])


HL = rfda.harmonic_acceleration(365)
R_HL = "hl <- vec2Lfd(c(0,(2*pi/365)^2,0), c(0,365))"
R_ZONES = """zmat <- matrix(0,35,5); zmat[,1] <- 1; zmat[1:15,2] <- 1; zmat[25:31,3] <- 1
 zmat[16:24,4] <- 1; zmat[32:35,5] <- 1; zmat <- rbind(zmat, c(0,1,1,1,1))"""


@pytest.fixture(scope="module")
def r():  # noqa: ANN201 - the R session
    from crosscheck.rbridge import get_session

    return get_session()


@pytest.fixture(scope="module")
def anova(r):  # noqa: ANN001, ANN201
    """fda's weatherANOVA: temperature on climate zones (36th row: zone effects sum to 0)."""
    return r(
        f"""function() {{
 {R_ZONES}
 daytime <- (0:364)+0.5
 b15 <- create.fourier.basis(c(0,365), 15)
 sl <- smooth.basis(daytime, CanadianWeather$dailyAv[,,"Temperature.C"], b15)
 fdo <- sl$fd; fdo$coefs <- cbind(fdo$coefs, matrix(0,15,1))
 xf <- lapply(1:5, function(j) zmat[,j])
 {R_HL}
 bp <- fdPar(fd(matrix(0,13,1), create.fourier.basis(c(0,365), 13)), hl, 0, TRUE)
 fr <- fRegress(fdo, xf, rep(list(bp),5))
 res <- eval.fd(daytime, fdo)[,1:35] - eval.fd(daytime, fr$yhatfdobj)[,1:35]
 SigmaE <- var(t(res))
 se <- fRegress.stderr(fr, sl$y2cMap, SigmaE)
 wt <- c(1:35, 1)
 fw <- fRegress(fdo, xf, rep(list(fdPar(create.fourier.basis(c(0,365), 7), hl, 100)),5), wt=wt)
 list(ycoef=fdo$coefs, y2c=sl$y2cMap, zmat=zmat, SigmaE=SigmaE, Cmat=fr$Cmat, Dmat=fr$Dmat,
   Cmatinv=fr$Cmatinv, beta=sapply(fr$betaestlist, function(b) b$fd$coefs), yhat=fr$yhatfdobj$coefs,
   se=sapply(se$betastderrlist, function(b) b$coefs), yse=se$YhatStderr, Bvar=se$Bvar,
   wbeta=sapply(fw$betaestlist, function(b) b$fd$coefs), wyhat=fw$yhatfdobj$coefs, wt=wt)
}}"""
    )


@pytest.fixture(scope="module")
def prec(r):  # noqa: ANN001, ANN201
    """fda's fRegress help example: log annual precipitation on the temperature curve."""
    return r(
        f"""function() {{
 tempfd <- smooth.basis(day.5, CanadianWeather$dailyAv[,,"Temperature.C"],
                        create.fourier.basis(c(0,365), 65))$fd
 y <- log10(apply(CanadianWeather$dailyAv[,,"Precipitation.mm"], 2, sum))
 {R_HL}
 bl <- list(fdPar(create.constant.basis(c(0,1))), fdPar(create.fourier.basis(c(0,365), 5), hl, 10^12.5))
 xf <- list(rep(1,35), tempfd)
 fr <- fRegress(y, xf, bl)
 SigmaE <- diag(rep(mean((y - fr$yhatfdobj)^2), 35))
 fr2 <- fRegress(y, xf, bl, y2cMap=diag(35), SigmaE=SigmaE)
 cv <- fRegress.CV(y, xf, bl, CVobs=1:6)
 wt <- seq(0.5, 2, length=35)
 fw <- fRegress(y, xf, bl, wt=wt)
 list(tcoef=tempfd$coefs, y=y, b1=fr$betaestlist[[1]]$fd$coefs, b2=fr$betaestlist[[2]]$fd$coefs,
  yhat=fr$yhatfdobj, df=fr$df, GCV=fr$GCV, OCV=fr$OCV, Cmat=fr$Cmat, Dmat=fr$Dmat, SigmaE=SigmaE,
  se1=fr2$betastderrlist[[1]]$coefs, se2=fr2$betastderrlist[[2]]$coefs, bvar=fr2$bvar, c2b=fr2$c2bMap,
  cvsse=cv$SSE.CV, cverr=cv$errfd.cv, wt=wt, wb2=fw$betaestlist[[2]]$fd$coefs, wgcv=fw$GCV)
}}"""
    )


def _anova_inputs(anova: dict) -> tuple[FDataBasis, list[np.ndarray]]:
    return FDataBasis(FourierBasis((0, 365), 15), anova["ycoef"].T), [anova["zmat"][:, j] for j in range(5)]


def _live(f):  # noqa: ANN001, ANN202 - decorator
    for m in live:
        f = m(f)
    return f


@_live
def test_fregress_fd_response_matches_r(anova: dict) -> None:
    yfd, xf = _anova_inputs(anova)
    bp = rfda.fdpar(FourierBasis((0, 365), 13), HL, 0.0)
    fr = rfda.fregress(yfd, xf, [bp] * 5, inprod="r")
    assert rel(fr.Cmat, anova["Cmat"]) < 1e-10
    assert rel(fr["Dmat"], anova["Dmat"].ravel()) < 1e-10
    assert rel(fr.Cmatinv, anova["Cmatinv"]) < 1e-10
    assert rel(coefs(fr.betaestlist), anova["beta"]) < 1e-10
    assert rel(fr.yhatfdobj.coefficients.T, anova["yhat"]) < 1e-10
    se = rfda.fregress_stderr(fr, anova["y2c"], anova["SigmaE"])
    assert rel(coefs(se.betastderrlist), anova["se"]) < 1e-10
    assert rel(se.YhatStderr, anova["yse"]) < 1e-10
    assert rel(se.Bvar, anova["Bvar"]) < 1e-10
    # exact integrals: R's weighted Romberg carries a relative error of up to ~1e-4 in Dmat
    ex = rfda.fregress(yfd, xf, [bp] * 5)
    assert 1e-9 < rel(ex.Dmat, anova["Dmat"].ravel()) < 1e-3
    assert rel(coefs(ex.betaestlist), anova["beta"]) < 1e-3


@_live
def test_fregress_fd_response_with_weights_and_penalty_matches_r(anova: dict) -> None:
    yfd, xf = _anova_inputs(anova)
    bp = rfda.fdpar(FourierBasis((0, 365), 7), HL, 100.0)
    fw = rfda.fregress(yfd, xf, [bp] * 5, wt=anova["wt"], inprod="r")
    assert rel(coefs(fw.betaestlist), anova["wbeta"]) < 1e-10
    assert rel(fw.yhatfdobj.coefficients.T, anova["wyhat"]) < 1e-10


def _prec_inputs(prec: dict) -> tuple[np.ndarray, list, list]:
    tfd = FDataBasis(FourierBasis((0, 365), 65), prec["tcoef"].T)
    bl = [rfda.fdpar(ConstantBasis((0, 1))), rfda.fdpar(FourierBasis((0, 365), 5), HL, 10**12.5)]
    return prec["y"], [np.ones(35), tfd], bl


@_live
def test_fregress_scalar_response_matches_r(prec: dict) -> None:
    y, xf, bl = _prec_inputs(prec)
    fr = rfda.fregress(y, xf, bl, inprod="r")
    assert rel(fr.betaestlist[0].coefficients.ravel(), prec["b1"].ravel()) < 1e-10
    assert rel(fr.betaestlist[1].coefficients.ravel(), prec["b2"].ravel()) < 1e-10
    assert rel(fr.yhatfdobj, prec["yhat"]) < 1e-10
    assert rel(fr.Cmat, prec["Cmat"]) < 1e-10 and rel(fr.Dmat, prec["Dmat"]) < 1e-10
    for ours, theirs in ((fr.df, "df"), (fr.GCV, "GCV"), (fr.OCV, "OCV")):
        assert rel(ours, prec[theirs]) < 1e-10
    fr2 = rfda.fregress(y, xf, bl, y2cMap=np.eye(35), SigmaE=prec["SigmaE"], inprod="r")
    assert rel(fr2.betastderrlist[0].coefficients.ravel(), prec["se1"].ravel()) < 1e-10
    assert rel(fr2.betastderrlist[1].coefficients.ravel(), prec["se2"].ravel()) < 1e-10
    assert rel(fr2.bvar, prec["bvar"]) < 1e-10 and rel(fr2.c2bMap, prec["c2b"]) < 1e-10
    # R's fRegress.stderr fails on a scalar response ('data' must be of a vector type: it reads
    # y$yfdobj, which a scalar fit names yvec); ours gives fRegress's own standard errors
    se = rfda.fregress_stderr(fr, np.eye(35), prec["SigmaE"])
    assert rel(se.bvar, prec["bvar"]) < 1e-10
    fw = rfda.fregress(y, xf, bl, wt=prec["wt"], inprod="r")
    assert rel(fw.betaestlist[1].coefficients.ravel(), prec["wb2"].ravel()) < 1e-10
    assert rel(fw.GCV, prec["wgcv"]) < 1e-10


@_live
def test_fregress_cv_scalar_matches_r(prec: dict) -> None:
    y, xf, bl = _prec_inputs(prec)
    cv = rfda.fregress_cv(y, xf, bl, cvobs=np.arange(6), inprod="r")
    assert rel(cv.SSE_CV, prec["cvsse"]) < 1e-10
    assert rel(cv["errfd.cv"][:6], prec["cverr"]) < 1e-10
    assert np.isnan(cv.errfd_cv[6:]).all()  # not left out (R's vector stops at the last index)


@_live
def test_concurrent_model_of_the_gait_demo_and_on_bsplines_matches_r(r) -> None:  # noqa: ANN001
    # fda's demo/gait.R: knee angle on a constant and the hip angle (Fourier 21 on [0, 20]);
    # then the same on B-splines (R's product basis of two B-spline bases, knots merged)
    # (mean.fd by name: called through rpy2, mean() does not dispatch to it)
    out = r(
        """function() {
 gaittime <- seq(0.5, 19.5, 1)
 gaitbasis <- create.fourier.basis(c(0,20), 21)
 harmaccelLfd <- vec2Lfd(c(0, (2*pi/20)^2, 0), c(0,20))
 gaitfd <- smooth.basis(gaittime, gait, fdPar(gaitbasis, harmaccelLfd, 1e-2))$fd
 hipfd <- gaitfd[,1]; kneefd <- gaitfd[,2]
 betalist <- list(fdPar(gaitbasis, harmaccelLfd), fdPar(gaitbasis, harmaccelLfd))
 constfd <- fd(matrix(1,1,39), create.constant.basis(c(0,20)))
 fr <- fRegress(kneefd, list(constfd, hipfd), betalist)
 gaitfine <- seq(0,20,len=101)
 kneemat <- eval.fd(gaitfine, kneefd); kneehatmat <- predict(fr$yhatfd, gaitfine)
 SSE0 <- apply((kneemat - outer(as.vector(eval.fd(gaitfine, mean.fd(kneefd))), rep(1,39)))^2, 1, sum)
 SSE1 <- apply((kneemat - kneehatmat)^2, 1, sum)
 bb <- create.bspline.basis(c(0,20), 11, 4); b7 <- create.bspline.basis(c(0,20), 7, 4)
 h2 <- smooth.basis(gaittime, gait[,,1], bb)$fd; k2 <- smooth.basis(gaittime, gait[,,2], bb)$fd
 fb <- fRegress(k2, list(rep(1,39), h2), list(fdPar(b7, 2, 1), fdPar(b7, 2, 10)))
 list(hip=hipfd$coefs, knee=kneefd$coefs, beta=sapply(fr$betaestlist, function(b) b$fd$coefs),
      Rsqr=(SSE0-SSE1)/SSE0, h2=h2$coefs, k2=k2$coefs, bbeta=sapply(fb$betaestlist, function(b) b$fd$coefs),
      byhat=fb$yhatfdobj$coefs)
}"""
    )
    gb = FourierBasis((0, 20), 21)
    hip, knee = FDataBasis(gb, out["hip"].T), FDataBasis(gb, out["knee"].T)
    hl = rfda.harmonic_acceleration(20)
    const = FDataBasis(ConstantBasis((0, 20)), np.ones((39, 1)))
    fr = rfda.fregress(knee, [const, hip], [rfda.fdpar(gb, hl)] * 2, inprod="r")
    assert rel(coefs(fr.betaestlist), out["beta"]) < 1e-10
    fine = np.linspace(0, 20, 101)
    kneemat, hat = rfda.eval_fd(fine, knee), rfda.eval_fd(fine, fr.yhatfdobj)
    sse0 = ((kneemat - kneemat.mean(axis=1, keepdims=True)) ** 2).sum(axis=1)
    assert rel((sse0 - ((kneemat - hat) ** 2).sum(axis=1)) / sse0, out["Rsqr"]) < 1e-10
    bb, b7 = BSplineBasis((0, 20), n_basis=11, order=4), BSplineBasis((0, 20), n_basis=7, order=4)
    h2, k2 = FDataBasis(bb, out["h2"].T), FDataBasis(bb, out["k2"].T)
    fb = rfda.fregress(k2, [np.ones(39), h2], [rfda.fdpar(b7, 2, 1.0), rfda.fdpar(b7, 2, 10.0)], inprod="r")
    assert rel(coefs(fb.betaestlist), out["bbeta"]) < 1e-10
    assert rel(fb.yhatfdobj.coefficients.T, out["byhat"]) < 1e-10
    # exact mode against an independent integral (trapezoid on 400 001 points of the true products):
    # R's product basis cannot hold the product of two cubic splines (its knots are simple, so it is
    # smoother than the product) and its Romberg stops at 1e-4: Cmat is 7e-4 off, beta 2.4 % (cond 2e5)
    ex = rfda.fregress(k2, [np.ones(39), h2], [rfda.fdpar(b7, 2, 1.0), rfda.fdpar(b7, 2, 10.0)])
    t = np.linspace(0, 20, 400001)
    w = np.full(t.size, t[1] - t[0])
    w[[0, -1]] /= 2
    phi, hv, kv = rfda.basis_matrix(b7, t), rfda.eval_fd(t, h2), rfda.eval_fd(t, k2)
    u = [np.ones_like(hv), hv]
    cm = np.block([[(phi.T * (w * (a * b).sum(axis=1))) @ phi for b in u] for a in u])
    cm += np.kron(np.diag([1.0, 10.0]), rfda.eval_penalty(b7, 2))
    dm = np.concatenate([phi.T @ (w * (a * kv).sum(axis=1)) for a in u])
    truth = np.linalg.solve(cm, dm).reshape(2, 7).T
    assert rel(coefs(ex.betaestlist), truth) < 1e-8
    assert 1e-3 < rel(coefs(fb.betaestlist), truth) < 0.1


@pytest.mark.parametrize("name", ["_fregress", "_perm", "_bands"])
def test_docstring_examples_run(name: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(f"mocapfda.rfda.{name}"), optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0


@_live
def test_fregress_cv_fd_and_linmod_match_r(r) -> None:  # noqa: ANN001
    out = r(
        f"""function() {{
 {R_ZONES}
 {R_HL}
 fdo <- smooth.basis(day.5, CanadianWeather$dailyAv[,,"Temperature.C"], create.fourier.basis(c(0,365), 15))$fd
 xf <- lapply(1:3, function(j) zmat[1:35,j])
 bl <- rep(list(fdPar(create.fourier.basis(c(0,365), 7), hl, 10)),3)
 cv <- fRegress.CV(fdo, xf, bl, CVobs=c(2,20,33))
 b11 <- create.fourier.basis(c(0,365), 11); b5 <- create.fourier.basis(c(0,365), 5)
 pfd <- smooth.basis(day.5, CanadianWeather$dailyAv[,,"log10precip"], b11)$fd
 tfd <- smooth.basis(day.5, CanadianWeather$dailyAv[,,"Temperature.C"], b11)$fd
 bi <- bifdPar(bifd(matrix(0,5,5), b5, b5), hl, hl, 1e4, 1e4)
 lm <- linmod(tfd, pfd, list(fdPar(b5, hl, 1e3), bi))
 list(ycoef=fdo$coefs, zmat=zmat[1:35,], cvsse=cv$SSE.CV, cverr=cv$errfd.cv$coefs, cvnb=cv$errfd.cv$basis$nbasis,
  pcoef=pfd$coefs, tcoef=tfd$coefs, a=lm$beta0estfd$coefs, b=lm$beta1estbifd$coefs, yhat=lm$yhatfdobj$coefs)
}}"""
    )
    yfd = FDataBasis(FourierBasis((0, 365), 15), out["ycoef"].T)
    bl = [rfda.fdpar(FourierBasis((0, 365), 7), HL, 10.0)] * 3
    cv = rfda.fregress_cv(yfd, [out["zmat"][:, j] for j in range(3)], bl, cvobs=[1, 19, 32], inprod="r")
    assert rel(cv.SSE_CV, out["cvsse"]) < 1e-10
    assert cv.errfd_cv.basis.n_basis == int(out["cvnb"][0])  # R's product basis of the sum
    assert rel(cv.errfd_cv.coefficients.T, out["cverr"]) < 1e-10
    b11, b5 = FourierBasis((0, 365), 11), FourierBasis((0, 365), 5)
    tfd, pfd = FDataBasis(b11, out["tcoef"].T), FDataBasis(b11, out["pcoef"].T)
    betal = [rfda.fdpar(b5, HL, 1e3), rfda.bifdpar(rfda.Bifd(np.zeros((5, 5)), b5, b5), HL, HL, 1e4, 1e4)]
    lm = rfda.linmod(tfd, pfd, betal, inprod="r")
    assert rel(lm.beta0estfd.coefficients.ravel(), out["a"].ravel()) < 1e-10
    assert rel(lm["beta1estbifd"].coefs, out["b"]) < 1e-10
    assert rel(lm.yhatfdobj.coefficients.T, out["yhat"]) < 1e-10
    # R's linmod fails with any wtvec (wtcheck returns a list; "requires numeric/complex matrix/vector
    # arguments"); ours: integer weights are repeated curves
    wt = np.ones(35)
    wt[:5] = 2.0
    lw = rfda.linmod(tfd, pfd, betal, wtvec=wt, inprod="r")
    rep = np.r_[np.arange(35), np.arange(5)]
    dup = rfda.linmod(FDataBasis(b11, out["tcoef"].T[rep]), FDataBasis(b11, out["pcoef"].T[rep]), betal, inprod="r")
    np.testing.assert_allclose(lw.beta1estbifd.coefs, dup.beta1estbifd.coefs, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(lw.beta0estfd.coefficients, dup.beta0estfd.coefficients, rtol=1e-9, atol=1e-12)
    assert rel(lw.beta1estbifd.coefs, out["b"]) > 1e-4
    ex = rfda.linmod(tfd, pfd, betal)  # exact integrals: R's Romberg error, small
    assert rel(ex.beta1estbifd.coefs, out["b"]) < 1e-4


@_live
def test_tperm_and_fperm_give_r_statistics_and_null_with_rs_permutations(r, anova: dict) -> None:  # noqa: ANN001
    perm = r.function("function(seed, nperm, n) { set.seed(seed); t(replicate(nperm, sample(n))) - 1L }")
    out = r(
        f"""function() {{
 {R_ZONES}
 {R_HL}
 gb <- create.bspline.basis(c(1,18), 12, 4)
 hm <- smooth.basis(growth$age, growth$hgtm, gb)$fd; hf <- smooth.basis(growth$age, growth$hgtf, gb)$fd
 # velocity: the groups overlap, so the null distribution is not degenerate
 # girls' velocities in two groups of 20: no true difference, so a non-degenerate null
 vf <- deriv.fd(hf); vm <- vf[1:20]; vf <- vf[21:40]
 set.seed(7); tp <- tperm.fd(vm, vf, nperm=40, q=0.1, plotres=FALSE)
 fdo <- smooth.basis(day.5, CanadianWeather$dailyAv[,,"Temperature.C"], create.fourier.basis(c(0,365), 15))$fd
 bl <- rep(list(fdPar(create.fourier.basis(c(0,365), 7), hl, 10)),3)
 xf <- lapply(1:3, function(j) zmat[1:35,j])
 set.seed(3); fp <- Fperm.fd(fdo, xf, bl, nperm=6, plotres=FALSE)
 y <- log10(apply(CanadianWeather$dailyAv[,,"Precipitation.mm"],2,sum))
 cb <- fdPar(create.constant.basis(c(0,1)))
 # odd against even station numbers: no real effect, a non-degenerate null
 set.seed(11); fs <- Fperm.fd(y, list(rep(1,35), (1:35) %% 2), list(cb, cb), nperm=60, plotres=FALSE)
 keys <- c("pval","qval","Fobs","Fnull","Fvals","Fnullvals")
 list(vm=vm$coefs, vf=vf$coefs, fy=fdo$coefs, zmat=zmat[1:35,], y=y,
  tp=tp[c("pval","qval","Tobs","Tnull","Tvals","Tnullvals","qvals.pts","pvals.pts","argvals")],
  fp=fp[c(keys, "qvals.pts", "pvals.pts")], fs=fs[keys])
}}"""
    )
    gb = BSplineBasis((1, 18), n_basis=12, order=4)
    tp = rfda.tperm_fd(
        FDataBasis(gb, out["vm"].T), FDataBasis(gb, out["vf"].T), q=0.1, perms=np.asarray(perm(7, 40, 40), int)
    )
    assert 0 < tp.pval < 1  # a non-degenerate test
    for key, value in out["tp"].items():
        assert rel(tp[key], value) < 1e-10, key
    yfd = FDataBasis(FourierBasis((0, 365), 15), out["fy"].T)
    bl = [rfda.fdpar(FourierBasis((0, 365), 7), HL, 10.0)] * 3
    zm = out["zmat"]
    fp = rfda.fperm_fd(yfd, [zm[:, j] for j in range(3)], bl, perms=np.asarray(perm(3, 6, 35), int), inprod="r")
    for key, value in out["fp"].items():
        v = np.asarray(value, dtype=float)
        if np.max(np.abs(v)) == 0:
            assert np.all(np.asarray(fp[key]) == 0), key
        else:
            assert rel(np.asarray(fp[key]).reshape(v.shape), v) < 1e-10, key
    cb = rfda.fdpar(ConstantBasis((0, 1)))
    fs = rfda.fperm_fd(
        out["y"], [np.ones(35), np.arange(1, 36) % 2.0], [cb, cb], perms=np.asarray(perm(11, 60, 35), int)
    )
    assert 0 < fs.pval < 1
    for key, value in out["fs"].items():
        v = np.asarray(value, dtype=float)
        assert rel(np.asarray(fs[key]).reshape(v.shape), v) < 1e-10, key


def test_tperm_vs_spm1d_script_statistics_agree() -> None:
    # spm1d is not a mocapfda dependency (pip install spm1d): skipped without it, R not needed
    spm1d = pytest.importorskip("spm1d")
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "crosscheck" / "demos" / "tperm_vs_spm1d.py"
    spec = importlib.util.spec_from_file_location("tperm_vs_spm1d", path)
    assert spec is not None and spec.loader is not None
    demo = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(demo)
    rng = np.random.default_rng(1)
    b = FourierBasis((0, 1), 7)
    g1, g2 = FDataBasis(b, rng.normal(size=(12, 7))), FDataBasis(b, rng.normal(size=(12, 7)))
    res = demo.compare("null", g1, g2, nperm=500, seed=0)
    # equal group sizes: tperm_fd's statistic is spm1d's pooled t
    assert res["max|t| tperm"] == res["max|t| spm1d"]
    assert spm1d.__version__


# ----------------------------------------------------------------------------- without R


def test_scalar_fregress_is_ordinary_least_squares_and_cv_is_press() -> None:
    rng = np.random.default_rng(3)
    x = rng.normal(size=(30, 2))
    yv = 1.0 + x @ [2.0, -1.0] + rng.normal(scale=0.3, size=30)
    cb = rfda.fdpar(ConstantBasis((0, 1)))
    fit = rfda.fregress(yv, [np.ones(30), x[:, 0], x[:, 1]], [cb] * 3)
    design = np.column_stack([np.ones(30), x])
    ols, *_ = np.linalg.lstsq(design, yv, rcond=None)
    np.testing.assert_allclose([b.coefficients[0, 0] for b in fit.betaestlist], ols, rtol=1e-10)
    hat = design @ np.linalg.solve(design.T @ design, design.T)
    assert fit.df == pytest.approx(3.0, rel=1e-10)
    press = np.sum(((yv - hat @ yv) / (1 - np.diag(hat))) ** 2)
    assert fit.OCV == pytest.approx(press, rel=1e-10)
    cv = rfda.fregress_cv(yv, [np.ones(30), x[:, 0], x[:, 1]], [cb] * 3)
    assert cv.SSE_CV == pytest.approx(press, rel=1e-9)


def test_fd_fregress_recovers_coefficients_in_the_basis() -> None:
    # y_i(t) = beta0(t) + z_i beta1(t) exactly: the estimate must be the truth (exact and R mode)
    b = FourierBasis((0, 1), 5)
    z = np.linspace(-1, 1, 12)
    beta0, beta1 = np.array([1.0, 0.5, 0, 0.2, 0]), np.array([0.0, -1.0, 0.3, 0, 0.1])
    y = FDataBasis(b, beta0 + np.outer(z, beta1))
    fit = rfda.fregress(y, [np.ones(12), z], [rfda.fdpar(b)] * 2)
    np.testing.assert_allclose(coefs(fit.betaestlist).T, [beta0, beta1], atol=1e-12)
    # R's scheme carries its integration error (Romberg stopped at a 1e-4 relative correction)
    fit = rfda.fregress(y, [np.ones(12), z], [rfda.fdpar(b)] * 2, inprod="r")
    err = np.abs(coefs(fit.betaestlist).T - [beta0, beta1]).max()
    assert 1e-9 < err < 1e-3


def test_fperm_and_tperm_are_seeded_and_reproducible() -> None:
    b = FourierBasis((0, 1), 3)
    rng = np.random.default_rng(0)
    g1, g2 = FDataBasis(b, rng.normal(size=(8, 3))), FDataBasis(b, rng.normal(size=(9, 3)))
    a, c = rfda.tperm_fd(g1, g2, nperm=30, seed=4), rfda.tperm_fd(g1, g2, nperm=30, seed=4)
    np.testing.assert_array_equal(a.Tnull, c.Tnull)
    again = rfda.tperm_fd(g1, g2, perms=a.perms)
    np.testing.assert_array_equal(again.Tnull, a.Tnull)
    assert not np.array_equal(rfda.tperm_fd(g1, g2, nperm=30, seed=5).Tnull, a.Tnull)
    # under the null the p-value is not degenerate
    assert 0 < a.pval < 1


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda d: rfda.fregress(d["y"], [np.ones(5)], d["bl"][:1]), ValueError, "length 6"),
        (lambda d: rfda.fregress(d["y"], [np.ones(6), np.ones(6)], d["bl"][:1]), ValueError, "one coefficient each"),
        (lambda d: rfda.fregress(d["y"], [np.ones(6)], d["bl"][:1], wt=-np.ones(6)), ValueError, "non-negative"),
        (lambda d: rfda.fregress(d["y"], [np.ones(6)], d["bl"][:1], wt=np.ones(3)), ValueError, "weights"),
        (lambda d: rfda.fregress(d["y"], [np.ones(6)], ["basis"]), TypeError, "FdPar"),
        (lambda d: rfda.fregress(d["y"], [np.ones(6), np.ones(6)], d["bl"]), ValueError, "singular"),
        (lambda d: rfda.fregress(d["y"], "x", d["bl"][:1]), TypeError, "xfdlist"),
        (lambda d: rfda.fregress(d["y"], [np.ones(6)], d["bl"][:1], inprod="fast"), ValueError, "inprod"),
        (
            lambda d: rfda.fregress(np.ones(6), [np.ones(6)], d["cb"], y2cMap=np.eye(6)[:2], SigmaE=np.eye(6)),
            None,
            None,
        ),
        (
            lambda d: rfda.fregress(d["y"], [np.ones(6)], d["bl"][:1], y2cmap=np.eye(3), sigmae=np.eye(4)),
            ValueError,
            "y2cmap",
        ),
        (lambda d: rfda.fregress_stderr("fit", np.eye(2), np.eye(2)), TypeError, "FRegress"),
        (lambda d: rfda.fregress_cv(np.ones(6), [np.ones(6)], d["cb"], cvobs=[7]), ValueError, "cvobs"),
        (lambda d: rfda.fregress_cv(np.arange(6.0), [np.ones(6)], d["cb365"]), ValueError, "different intervals"),
        (lambda d: rfda.linmod(d["y"], d["y"], [d["bl"][0]]), TypeError, "betalist"),
        (lambda d: rfda.linmod(d["y"], d["y5"], d["lb"]), ValueError, "curves"),
        (lambda d: rfda.bifdpar(rfda.Bifd(np.zeros((3, 3)), d["b"], d["b"]), lambdas=-1), ValueError, "lambdas"),
        (lambda d: rfda.tperm_fd(d["y"], d["y"], nperm=5), TypeError, "seed"),
        (lambda d: rfda.tperm_fd(d["y"], d["y"], perms=[[0, 1, 2]]), ValueError, "perms"),
        (lambda d: rfda.tperm_fd(d["y"], d["y"], perms=np.zeros((2, 12), int)), ValueError, "permutation"),
        (lambda d: rfda.tperm_fd(d["y"], d["y"], q=1.5, seed=0), ValueError, "q must"),
        (lambda d: rfda.tperm_fd(d["y"], np.ones(3), seed=0), TypeError, "x2fd"),
        (lambda d: rfda.tperm_fd(d["y"], d["y2"], seed=0), ValueError, "same range"),
        (lambda d: rfda.fperm_fd(d["y"], [np.ones(6)], d["bl"][:1], nperm=0, seed=0), ValueError, "nperm"),
        (lambda d: rfda.fstat_fd(d["y"], np.ones(6)), TypeError, "both"),
    ],
)
def test_bad_input_is_refused_with_a_clear_message(call, exc, match) -> None:  # noqa: ANN001
    b = FourierBasis((0, 1), 3)
    rng = np.random.default_rng(0)
    d = {
        "b": b,
        "y": FDataBasis(b, rng.normal(size=(6, 3))),
        "y5": FDataBasis(b, rng.normal(size=(5, 3))),
        "y2": FDataBasis(FourierBasis((0, 2), 3), rng.normal(size=(6, 3))),
        "bl": [rfda.fdpar(b), rfda.fdpar(b)],
        "cb": [rfda.fdpar(ConstantBasis((0, 1)))],
        "cb365": [rfda.fdpar(ConstantBasis((0, 365)))],
        "lb": [rfda.fdpar(b), rfda.bifdpar(rfda.Bifd(np.zeros((3, 3)), b, b))],
    }
    if exc is None:  # a scalar response checks only y2cMap's columns, as R: accepted
        call(d)
        return
    with pytest.raises(exc, match=match):
        call(d)
