"""Crosscheck cases of the analyses ported for issue 25, recorded for the offline run.

One :class:`AnalysesCase` per data shape R users meet, each running several of
the issue-25 functions on the same SYNTHETIC curves (generated here from the
case's seed; nothing of fda's data sets is used or stored), R side and mocapfda
side by the same steps:

``growth``
    SIMULATED growth-like heights (Preece-Baines curves plus noise) on the
    Berkeley study's age design: ``smooth.monotone`` / ``eval.monfd``,
    ``tperm.fd`` of the velocities of two groups with R's permutations (drawn
    in R by ``sample`` after ``set.seed`` and recorded), ``lambda2df`` /
    ``df2lambda``, ``smooth.fdPar``, ``sd.fd``, ``fd(coef, basisobj)`` and
    ``eval.basis`` with R's argument names.
``weather``
    SYNTHETIC weather-like periodic curves (a temperature and a positive
    precipitation per station, every 5 days on [0, 365], stations in four
    zones): ``fRegress`` with a functional response on zone indicators (the
    weatherANOVA design) and ``fRegress.stderr``, ``fRegress`` with a scalar
    response (log annual precipitation on the temperature curve) and its
    standard errors, ``fRegress.CV`` (both responses), ``Fperm.fd`` (both
    responses, R's permutations), ``linmod``, ``smooth.pos`` / ``eval.posfd``,
    ``inprod(rng=, wtfd=)``, ``eval.penalty(rng=)``, ``fdPar(penmat=)`` and
    ``smooth.basis(covariates=)``.
``gait``
    SYNTHETIC gait-like hip and knee cycles (20 points per cycle on [0, 20],
    as fda's gait data): the gait demo's concurrent ``fRegress`` of the knee on
    the hip, ``cca.fd`` / ``varmx.cca.fd``, ``pda.fd`` without forcing
    functions (one and two variables) and, on the hip, with handwrit.R's
    forcing functions (a constant and time, constant weights estimated),
    then ``odesolv`` on that fit's weights (R's default identity start,
    ``EPS = 1e-3``: R's step times and values).

The inputs are recorded with R's outputs (``crosscheck/fixtures/analyses/``,
``python -m crosscheck record --only analyses``) so the offline comparison
uses the very numbers R saw; :func:`analyses_checks` compares mocapfda in both
``inprod`` modes with the tolerances below (measured, see
:data:`R_MODE_TOL` and :func:`analyses_tolerance`).

Examples
--------
>>> [c.name for c in ANALYSES_CASES]
['analyses_growth', 'analyses_weather', 'analyses_gait']
>>> inputs = analyses_inputs(ANALYSES_CASES[1])
>>> inputs["temp"].shape, inputs["zmat"].shape  # 73 days x 20 stations; 20 + 1 constraint rows
((73, 20), (21, 5))
>>> bool((analyses_inputs(ANALYSES_CASES[1])["temp"] == inputs["temp"]).all())  # seeded
True
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, Literal, cast

import numpy as np

from crosscheck.agreement import Check, compare_quantity, max_rel_diff
from mocapfda._seeds import as_generator

__all__ = [
    "ANALYSES_CASES",
    "ANALYSES_CASES_BY_NAME",
    "ANALYSES_DIR",
    "R_MODE_TOL",
    "AnalysesCase",
    "analyses_case_checks",
    "analyses_checks",
    "analyses_inputs",
    "analyses_tolerance",
    "load_analyses_fixtures",
    "py_analyses_case",
    "r_analyses_case",
    "record_analyses",
]

ANALYSES_DIR = Path(__file__).resolve().parent / "fixtures" / "analyses"


@dataclass(frozen=True)
class AnalysesCase:
    """One data shape and the R functions run on it (see the module docstring)."""

    name: str
    data: Literal["growth", "weather", "gait"]
    seed: int
    n_curves: int
    nperm: int

    def settings(self) -> dict[str, Any]:
        """The case as plain data (stored next to recorded fixtures)."""
        return asdict(self)

    def describe(self) -> str:
        """One line for a report."""
        what = {
            "growth": "SIMULATED growth-like heights: smooth.monotone/eval.monfd, tperm.fd (R's permutations), "
            "lambda2df/df2lambda, smooth.fdPar, sd.fd, fd(coef, basisobj), eval.basis",
            "weather": "SYNTHETIC weather-like periodic curves: fRegress (fd and scalar response), fRegress.stderr, "
            "fRegress.CV, Fperm.fd, linmod, smooth.pos/eval.posfd, inprod(rng, wtfd), eval.penalty(rng), "
            "fdPar(penmat), smooth.basis(covariates)",
            "gait": "SYNTHETIC gait-like hip/knee cycles: concurrent fRegress, cca.fd/varmx.cca.fd, pda.fd "
            "(no forcing; forcing by a constant and time), odesolv on the forced fit's weights",
        }[self.data]
        return f"{what}; seed {self.seed}, {self.n_curves} curves, {self.nperm} permutations"


ANALYSES_CASES: tuple[AnalysesCase, ...] = (
    AnalysesCase("analyses_growth", "growth", 2501, 12, 40),
    AnalysesCase("analyses_weather", "weather", 2502, 20, 40),
    AnalysesCase("analyses_gait", "gait", 2503, 16, 0),
)
ANALYSES_CASES_BY_NAME = {c.name: c for c in ANALYSES_CASES}

# The ages of the Berkeley growth study design (the design only; the heights are simulated).
_AGES = np.concatenate([np.arange(1.0, 2.01, 0.25), np.arange(3.0, 8.01, 1.0), np.arange(8.5, 18.01, 0.5)])
_ZONE_SIZES = (6, 5, 5, 4)  # weather stations per zone (20 stations)


def analyses_inputs(case: AnalysesCase) -> dict[str, np.ndarray]:
    """The case's input arrays (R's layout: points x curves), from its seed."""
    rng = as_generator(case.seed)
    n = case.n_curves
    if case.data == "growth":
        # Preece-Baines model 1: h1 - 2 (h1 - htheta) / (exp(s0 (t - theta)) + exp(s1 (t - theta)))
        h1 = rng.normal(175, 7, n)
        htheta = h1 - rng.normal(12, 2, n)
        s0, s1 = rng.normal(0.11, 0.01, n), rng.normal(1.2, 0.1, n)
        theta = rng.normal(13.5, 1.0, n)
        z = _AGES[:, None] - theta
        hgt = h1 - 2 * (h1 - htheta) / (np.exp(s0 * z) + np.exp(s1 * z)) + 0.3 * rng.normal(size=(_AGES.size, n))
        return {
            "age": _AGES.copy(),
            "hgt": hgt,
            "coef": rng.normal(size=(12, 3)),
            "evalx": np.linspace(1.0, 18.0, 18),
            "tgrid": np.linspace(1.0, 18.0, 35),
        }
    if case.data == "weather":
        day = np.arange(2.5, 365.0, 5.0)  # 73 days
        zone = np.repeat(np.arange(4), _ZONE_SIZES)
        w = 2 * np.pi * day[:, None] / 365
        mean = np.array([-2.0, 4.0, 8.0, 1.0])[zone] + rng.normal(0, 1.5, n)
        amp = np.array([14.0, 11.0, 7.0, 16.0])[zone] + rng.normal(0, 1.0, n)
        temp = mean - amp * np.cos(w - 0.3) + rng.normal(0, 1.0, n) * np.sin(2 * w) + rng.normal(0, 0.6, (day.size, n))
        logp = rng.normal(0.4, 0.2, n) + rng.normal(0.25, 0.08, n) * np.cos(w + rng.uniform(-0.5, 0.5, n))
        precip = np.exp(logp + 0.15 * rng.normal(size=(day.size, n)))  # positive, mm per day
        zmat = np.zeros((n + 1, 5))
        zmat[:n, 0] = 1.0
        zmat[np.arange(n), zone + 1] = 1.0
        zmat[n, 1:] = 1.0  # the zone effects sum to zero (fda's weatherANOVA constraint row)
        a = rng.normal(size=(10, 10))
        cov = rng.normal(size=(day.size, 2))
        ycov = temp[:, :6] + cov @ rng.normal(0, 2.0, (2, 6))
        return {
            "day": day,
            "temp": temp,
            "precip": precip,
            "zmat": zmat,
            "pen": a @ a.T / 10 + np.eye(10),
            "cov": cov,
            "ycov": ycov,
        }
    t = np.arange(0.5, 20.0, 1.0)  # gaittime
    w = 2 * np.pi * t[:, None] / 20
    k = np.arange(1, 4)
    hip = 20 + 25 * np.cos(w + rng.normal(0, 0.1, n)) + rng.normal(0, 3, n) * np.sin(2 * w)
    knee = (
        35
        + 0.6 * hip
        + (rng.normal(size=(3, n)) * (8 / k[:, None]) * np.sin(np.outer(w[:, 0], k)[:, :, None] + 1)).sum(1)
        + rng.normal(0, 1.0, (t.size, n))
    )
    hip = hip + rng.normal(0, 1.0, (t.size, n))
    return {"gtime": t, "hip": hip, "knee": knee}


# ---------------------------------------------------------------- R side

_R_CODE = {
    "growth": """
function(age, hgt, coef, evalx, tgrid, seed, nperm) {
  age <- as.numeric(age); evalx <- as.numeric(evalx); tgrid <- as.numeric(tgrid); rng <- range(age); n <- ncol(hgt)
  wb <- create.bspline.basis(rng, 10, 4)
  invisible(capture.output(ms <- smooth.monotone(age, hgt[, 1:2], fdPar(fd(matrix(0, 10, 1), wb), 2, 1e-2),
                                                 dbglev = 0)))
  gb <- create.bspline.basis(rng, 12, 4)
  hfd <- smooth.basis(age, hgt, gb)$fd
  vel <- deriv.fd(hfd)
  g1 <- vel[1:(n %/% 2)]; g2 <- vel[(n %/% 2 + 1):n]
  # tperm.fd draws sample(n) once per permutation: the same draws, kept for the Python side
  set.seed(seed); perms <- t(replicate(nperm, sample(n))) - 1L
  set.seed(seed); tp <- tperm.fd(g1, g2, nperm = nperm, q = 0.1, argvals = tgrid, plotres = FALSE)
  b13 <- create.bspline.basis(rng, 13)
  f <- fd(coef, gb)
  list(monotone_coefs = ms$Wfdobj$coefs, monotone_beta = ms$beta,
       monotone_f = sapply(ms$Flist, function(x) x$f), monotone_yhat = ms$yhatfd$coefs,
       monfd_0 = eval.monfd(evalx, ms$Wfdobj, 0), monfd_1 = eval.monfd(evalx, ms$Wfdobj, 1),
       monfd_2 = eval.monfd(evalx, ms$Wfdobj, 2),
       tperm_perms = perms, tperm_pval = tp$pval, tperm_qval = tp$qval, tperm_Tobs = tp$Tobs,
       tperm_Tnull = tp$Tnull, tperm_Tvals = tp$Tvals, tperm_Tnullvals = tp$Tnullvals,
       tperm_qvals_pts = tp$qvals.pts, tperm_pvals_pts = tp$pvals.pts, tperm_argvals = tp$argvals,
       lambda2df = lambda2df(age, b13, Lfdobj = 2, lambda = 1e-2), lambda2df_default = lambda2df(age, b13, lambda = 1e-3),
       df2lambda = df2lambda(age, b13, Lfdobj = 2, df = 8), df2lambda_default = df2lambda(age, b13, df = 9),
       smooth_fdpar_coefs = smooth.fdPar(hfd, 2, 1e-2)$coefs, sd_velocity_coefs = sd.fd(vel)$coefs,
       fd_values = eval.fd(evalx, f), eval_basis_d0 = eval.basis(evalx, gb),
       eval_basis_d1 = eval.basis(evalx, gb, 1), eval_basis_d2 = eval.basis(evalx, basisobj = gb, Lfdobj = 2))
}
""",
    "weather": """
function(day, temp, precip, zmat, pen, cov, ycov, seed, nperm) {
  day <- as.numeric(day); n <- ncol(temp); rg <- c(0, 365)
  hl <- vec2Lfd(c(0, (2 * pi / 365)^2, 0), rg)
  # weatherANOVA: temperature on zones, one zero curve for the constraint row
  b15 <- create.fourier.basis(rg, 15)
  sl <- smooth.basis(day, temp, b15)
  fdo <- sl$fd; fdo$coefs <- cbind(fdo$coefs, matrix(0, 15, 1))
  xf <- lapply(1:ncol(zmat), function(j) zmat[, j])
  bp <- fdPar(create.fourier.basis(rg, 7), hl, 10)
  fr <- fRegress(fdo, xf, rep(list(bp), ncol(zmat)))
  res <- eval.fd(day, fdo)[, 1:n] - eval.fd(day, fr$yhatfdobj)[, 1:n]
  SigmaE <- var(t(res))
  se <- fRegress.stderr(fr, sl$y2cMap, SigmaE)
  xf3 <- lapply(1:3, function(j) zmat[1:n, j])
  bl3 <- rep(list(fdPar(create.fourier.basis(rg, 7), hl, 10)), 3)
  cvf <- fRegress.CV(sl$fd, xf3, bl3, CVobs = c(2, 9, 17))
  set.seed(seed + 1); fperm_fd_perms <- t(replicate(8, sample(n))) - 1L
  set.seed(seed + 1); fp <- Fperm.fd(sl$fd, xf3, bl3, nperm = 8, plotres = FALSE)
  # scalar response: log annual precipitation on the temperature curve
  tfd <- smooth.basis(day, temp, create.fourier.basis(rg, 25))$fd
  y <- log10(colSums(precip) * 5)
  bl <- list(fdPar(create.constant.basis(c(0, 1))), fdPar(create.fourier.basis(rg, 5), hl, 1e12))
  xs <- list(rep(1, n), tfd)
  frs <- fRegress(y, xs, bl)
  SigmaEs <- diag(rep(mean((y - frs$yhatfdobj)^2), n))
  frs2 <- fRegress(y, xs, bl, y2cMap = diag(n), SigmaE = SigmaEs)
  cvs <- fRegress.CV(y, xs, bl, CVobs = 1:5)
  cb <- fdPar(create.constant.basis(c(0, 1)))
  set.seed(seed); fperm_perms <- t(replicate(nperm, sample(n))) - 1L
  set.seed(seed); fs <- Fperm.fd(y, list(rep(1, n), (1:n) %% 2), list(cb, cb), nperm = nperm, plotres = FALSE)
  # linmod: log precipitation curves on temperature curves
  b11 <- create.fourier.basis(rg, 11); b5 <- create.fourier.basis(rg, 5)
  pfd <- smooth.basis(day, log10(precip), b11)$fd; t11 <- smooth.basis(day, temp, b11)$fd
  lm <- linmod(t11, pfd, list(fdPar(b5, hl, 1e3), bifdPar(bifd(matrix(0, 5, 5), b5, b5), hl, hl, 1e4, 1e4)))
  invisible(capture.output(sp <- smooth.pos(day, precip[, 1], fdPar(b11, hl, 1e3), dbglev = 0)))
  # R's argument names (issue 25); derivative orders as doubles (an R integer takes a failing branch)
  w <- fd(c(1, 0.002), create.monomial.basis(rg, 2))
  bb <- create.bspline.basis(rg, 12, 4)
  pm <- smooth.basis(day, temp, fdPar(create.bspline.basis(rg, 10), 2, 1, penmat = pen))
  sc <- smooth.basis(day, ycov, fdPar(create.bspline.basis(rg, 9), 2, 1e4), covariates = cov)
  list(fr_beta = sapply(fr$betaestlist, function(b) b$fd$coefs), fr_yhat = fr$yhatfdobj$coefs,
       fr_Cmat = fr$Cmat, fr_Dmat = fr$Dmat,
       se_beta = sapply(se$betastderrlist, function(b) b$coefs), se_yhat = se$YhatStderr[seq(1, nrow(se$YhatStderr), 25), ],
       se_Bvar = se$Bvar,
       cvf_sse = cvf$SSE.CV, cvf_err_values = eval.fd(day, cvf$errfd.cv),
       fperm_fd_perms = fperm_fd_perms, fperm_fd_pval = fp$pval, fperm_fd_qval = fp$qval, fperm_fd_Fobs = fp$Fobs,
       fperm_fd_Fnull = fp$Fnull, fperm_fd_Fvals = fp$Fvals, fperm_fd_Fnullvals = fp$Fnullvals,
       fperm_fd_qvals_pts = fp$qvals.pts, fperm_fd_pvals_pts = fp$pvals.pts,
       frs_b1 = frs$betaestlist[[1]]$fd$coefs, frs_b2 = frs$betaestlist[[2]]$fd$coefs, frs_yhat = frs$yhatfdobj,
       frs_df = frs$df, frs_GCV = frs$GCV, frs_OCV = frs$OCV,
       frs_se1 = frs2$betastderrlist[[1]]$coefs, frs_se2 = frs2$betastderrlist[[2]]$coefs, frs_bvar = frs2$bvar,
       frs_c2b = frs2$c2bMap, cvs_sse = cvs$SSE.CV, cvs_err = cvs$errfd.cv,
       fperm_perms = fperm_perms, fperm_pval = fs$pval, fperm_qval = fs$qval, fperm_Fobs = fs$Fobs,
       fperm_Fnull = fs$Fnull, fperm_Fvals = fs$Fvals, fperm_Fnullvals = fs$Fnullvals,
       linmod_beta0 = lm$beta0estfd$coefs, linmod_beta1 = lm$beta1estbifd$coefs, linmod_yhat = lm$yhatfdobj$coefs,
       pos_coefs = sp$Wfdobj$coefs, pos_f = sp$Flist$f, pos_values = eval.posfd(day, sp$Wfdobj),
       pos_d1 = eval.posfd(day, sp$Wfdobj, 1),
       inprod_fd_rng_wtfd = inprod(t11[1:3], bb, 1, 0, rng = c(60, 300), wtfd = w),
       inprod_wtfd = inprod(bb, bb, 0, 2, wtfd = w), inprod_rng = inprod(bb, bb, 1, 1, rng = c(30, 200)),
       penalty_rng = eval.penalty(bb, 2, rng = c(50, 250)),
       penmat_coefs = pm$fd$coefs, penmat_df = pm$df, penmat_gcv = pm$gcv,
       cov_coefs = sc$fd$coefs, cov_beta = sc$beta, cov_df = sc$df, cov_gcv = sc$gcv, cov_SSE = sc$SSE)
}
""",
    "gait": """
function(gtime, hip, knee) {
  gtime <- as.numeric(gtime); rg <- c(0, 20); n <- ncol(hip)
  gb <- create.fourier.basis(rg, 21)
  hl <- vec2Lfd(c(0, (2 * pi / 20)^2, 0), rg)
  hipfd <- smooth.basis(gtime, hip, fdPar(gb, hl, 1e-2))$fd
  kneefd <- smooth.basis(gtime, knee, fdPar(gb, hl, 1e-2))$fd
  constfd <- fd(matrix(1, 1, n), create.constant.basis(rg))
  fr <- fRegress(kneefd, list(constfd, hipfd), list(fdPar(gb, hl), fdPar(gb, hl)))
  b11 <- create.fourier.basis(rg, 11)
  h11 <- smooth.basis(gtime, hip, b11)$fd; k11 <- smooth.basis(gtime, knee, b11)$fd
  p <- fdPar(b11, hl, 1)
  cc <- cca.fd(h11, k11, 3, p, p); vc <- varmx.cca.fd(cc)
  bw <- fdPar(fd(matrix(0, 5, 1), create.bspline.basis(rg, 5, 4)), 1, 1e-4)
  pl <- list(bw, bw)
  uni <- pda.fd(hipfd, pl)
  biv <- pda.fd(list(hipfd, kneefd), list(list(pl, pl), list(pl, pl)))
  # handwrit.R's forcing: a constant and time (one variable, every curve), constant weights estimated
  cb <- create.constant.basis(rg)
  u <- list(fd(matrix(1, 1, n), cb), fd(rbind(rep(0, n), rep(1, n)), create.monomial.basis(rg, 2)))
  a <- list(fdPar(fd(1, cb)), fdPar(fd(1, cb)))
  frc <- pda.fd(hipfd, pl, a, u)
  # L u = 0 for the forced fit's weights, from the identity (R's default start); EPS 1e-3 keeps it short
  invisible(capture.output(ode <- odesolv(frc$bwtlist, EPS = 1e-3)))
  list(fr_beta = sapply(fr$betaestlist, function(b) b$fd$coefs), fr_yhat = fr$yhatfdobj$coefs,
       cca_corr = cc$ccacorr, cca_w1 = cc$ccawtfd1$coefs, cca_w2 = cc$ccawtfd2$coefs,
       cca_v1 = cc$ccavar1, cca_v2 = cc$ccavar2,
       varmx_w1 = vc$weight1$coefs, varmx_w2 = vc$weight2$coefs, varmx_variates = vc$variates,
       varmx_rotation = vc$rotation,
       pda_uni_bwt = sapply(1:2, function(j) uni$bwtlist[[j]]$fd$coefs), pda_uni_res = uni$resfdlist[[1]]$coefs,
       pda_biv_bwt = sapply(1:2, function(i) sapply(1:2, function(k) sapply(1:2, function(j)
         biv$bwtlist[[i]][[k]][[j]]$fd$coefs))),
       pda_biv_res1 = biv$resfdlist[[1]]$coefs, pda_biv_res2 = biv$resfdlist[[2]]$coefs,
       pda_force_bwt = sapply(1:2, function(j) frc$bwtlist[[j]]$fd$coefs),
       pda_force_awt = sapply(1:2, function(k) frc$awtlist[[k]]$fd$coefs), pda_force_res = frc$resfdlist[[1]]$coefs,
       odesolv_tp = ode[[1]], odesolv_yp = ode[[2]])
}
""",
}


def r_analyses_case(case: AnalysesCase, inputs: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Run R fda on a case; plain arrays in R's layout, keyed like :func:`py_analyses_case`."""
    from crosscheck.rbridge import get_session

    session = get_session(require_fda=True)
    args: dict[str, Any] = {k: np.asarray(v, float) for k, v in (inputs or analyses_inputs(case)).items()}
    if case.data != "gait":
        args.update(seed=int(case.seed), nperm=int(case.nperm))
    out = session(_R_CODE[case.data], **args)
    return {key: np.asarray(value, dtype=float) for key, value in out.items()}


# ----------------------------------------------------------- mocapfda side


def _coefs(fds: list[Any]) -> np.ndarray:
    return np.column_stack([f.coefficients[0] for f in fds])


def _growth(inputs: dict[str, np.ndarray], r_out: dict[str, np.ndarray], case: AnalysesCase, mode: str) -> dict:
    from mocapfda import rfda

    age, hgt, evalx = inputs["age"], inputs["hgt"], inputs["evalx"]
    rng = (float(age.min()), float(age.max()))
    n = hgt.shape[1]
    ms = rfda.smooth_monotone(
        age, hgt[:, :2], rfda.fdpar(rfda.create_bspline_basis(rng, 10, 4), 2, 1e-2), dbglev=0, inprod=mode
    )
    gb = rfda.create_bspline_basis(rng, 12, 4)
    hfd = rfda.smooth_basis(age, hgt, gb, inprod=mode).fd
    vel = rfda.deriv_fd(hfd)
    tp = rfda.tperm_fd(
        vel[: n // 2], vel[n // 2 :], q=0.1, argvals=inputs["tgrid"], perms=r_out["tperm_perms"].astype(int)
    )
    b13 = rfda.create_bspline_basis(rng, 13)
    f = rfda.fd(inputs["coef"], gb)
    assert ms.yhatfd is not None  # no zmat: R returns the fitted curves
    out: dict[str, Any] = {
        "monotone_coefs": rfda.coefs_to_r(ms.wfd),
        "monotone_beta": ms.beta,
        "monotone_f": [s.f for s in ms.flist],
        "monotone_yhat": rfda.coefs_to_r(ms.yhatfd),
        **{f"monfd_{m}": rfda.eval_monfd(evalx, ms.wfd, m) for m in range(3)},
        "tperm_perms": tp.perms,
        **{f"tperm_{k}": tp[k] for k in ("pval", "qval", "Tobs", "Tnull", "Tvals", "Tnullvals", "argvals")},
        "tperm_qvals_pts": tp["qvals.pts"],
        "tperm_pvals_pts": tp["pvals.pts"],
        "lambda2df": rfda.lambda2df(age, b13, lfd=2, lambda_=1e-2, inprod=mode),
        "lambda2df_default": rfda.lambda2df(age, b13, lambda_=1e-3, inprod=mode),
        "df2lambda": rfda.df2lambda(age, b13, lfd=2, df=8, inprod=mode),
        "df2lambda_default": rfda.df2lambda(age, b13, df=9, inprod=mode),
        "smooth_fdpar_coefs": rfda.coefs_to_r(rfda.smooth_fdpar(hfd, 2, 1e-2, inprod=mode)),
        "sd_velocity_coefs": rfda.coefs_to_r(rfda.sd_fd(vel)),
        "fd_values": rfda.eval_fd(evalx, f),
        "eval_basis_d0": rfda.eval_basis(evalx, gb),
        "eval_basis_d1": rfda.eval_basis(evalx, gb, 1),
        "eval_basis_d2": rfda.eval_basis(evalx, basisobj=gb, Lfdobj=2),
    }
    return out


def _weather(inputs: dict[str, np.ndarray], r_out: dict[str, np.ndarray], case: AnalysesCase, mode: str) -> dict:
    from skfda.representation.basis import FDataBasis

    from mocapfda import rfda

    day, temp, precip, zmat = inputs["day"], inputs["temp"], inputs["precip"], inputs["zmat"]
    n = temp.shape[1]
    rg = (0.0, 365.0)
    hl = rfda.harmonic_acceleration(365)
    b15 = rfda.create_fourier_basis(rg, 15)
    sl = rfda.smooth_basis(day, temp, b15, inprod=mode)
    fdo = rfda.fd(np.column_stack([rfda.coefs_to_r(sl.fd), np.zeros(15)]), b15)
    xf = [zmat[:, j] for j in range(zmat.shape[1])]
    b7 = rfda.create_fourier_basis(rg, 7)
    fr = rfda.fregress(fdo, xf, [rfda.fdpar(b7, hl, 10.0)] * len(xf), inprod=mode)
    res = rfda.eval_fd(day, fdo)[:, :n] - rfda.eval_fd(day, fr.yhatfdobj)[:, :n]
    sigma = np.cov(res)  # R's var(t(res)): points x points, N - 1
    se = rfda.fregress_stderr(fr, sl.y2cmap, sigma)
    xf3 = [zmat[:n, j] for j in range(3)]
    bl3 = [rfda.fdpar(b7, hl, 10.0)] * 3
    cvf = rfda.fregress_cv(sl.fd, xf3, bl3, cvobs=[1, 8, 16], inprod=mode)
    fp = rfda.fperm_fd(sl.fd, xf3, bl3, perms=r_out["fperm_fd_perms"].astype(int), inprod=mode)
    tfd = rfda.smooth_basis(day, temp, rfda.create_fourier_basis(rg, 25), inprod=mode).fd
    y = np.log10(precip.sum(axis=0) * 5)
    cb = rfda.fdpar(rfda.create_constant_basis((0, 1)))
    bl = [cb, rfda.fdpar(rfda.create_fourier_basis(rg, 5), hl, 1e12)]
    xs = [np.ones(n), tfd]
    frs = rfda.fregress(y, xs, bl, inprod=mode)
    sig_s = np.diag(np.full(n, np.mean((y - np.ravel(frs.yhatfdobj)) ** 2)))
    frs2 = rfda.fregress(y, xs, bl, y2cmap=np.eye(n), sigmae=sig_s, inprod=mode)
    cvs = rfda.fregress_cv(y, xs, bl, cvobs=np.arange(5), inprod=mode)
    fs = rfda.fperm_fd(y, [np.ones(n), np.arange(1, n + 1) % 2.0], [cb, cb], perms=r_out["fperm_perms"].astype(int))
    b11, b5 = rfda.create_fourier_basis(rg, 11), rfda.create_fourier_basis(rg, 5)
    pfd = rfda.smooth_basis(day, np.log10(precip), b11, inprod=mode).fd
    t11 = rfda.smooth_basis(day, temp, b11, inprod=mode).fd
    bi = rfda.bifdpar(rfda.Bifd(np.zeros((5, 5)), b5, b5), hl, hl, 1e4, 1e4)
    lm = rfda.linmod(t11, pfd, [rfda.fdpar(b5, hl, 1e3), bi], inprod=mode)
    sp = rfda.smooth_pos(day, precip[:, 0], rfda.fdpar(b11, hl, 1e3), dbglev=0, inprod=mode)
    w = FDataBasis(rfda.create_monomial_basis(rg, 2), [[1.0, 0.002]])
    bb = rfda.create_bspline_basis(rg, 12, 4)
    pm = rfda.smooth_basis(day, temp, rfda.fdpar(rfda.create_bspline_basis(rg, 10), 2, 1.0, penmat=inputs["pen"]))
    sc = rfda.smooth_basis(
        day, inputs["ycov"], rfda.fdpar(rfda.create_bspline_basis(rg, 9), 2, 1e4), covariates=inputs["cov"], inprod=mode
    )
    assert se.YhatStderr is not None and frs2.betastderrlist is not None and se.betastderrlist is not None
    assert isinstance(cvf.errfd_cv, FDataBasis)
    out: dict[str, Any] = {
        "fr_beta": _coefs(fr.betaestlist),
        "fr_yhat": rfda.coefs_to_r(fr.yhatfdobj),
        "fr_Cmat": fr.Cmat,
        "fr_Dmat": fr.Dmat,
        "se_beta": _coefs(se.betastderrlist),
        "se_yhat": np.asarray(se.YhatStderr)[::25],
        "se_Bvar": se.Bvar,
        "cvf_sse": cvf.SSE_CV,
        "cvf_err_values": rfda.eval_fd(day, cvf.errfd_cv),
        "fperm_fd_perms": fp.perms,
        **{f"fperm_fd_{k}": fp[k] for k in ("pval", "qval", "Fobs", "Fnull", "Fvals", "Fnullvals")},
        "fperm_fd_qvals_pts": fp["qvals.pts"],
        "fperm_fd_pvals_pts": fp["pvals.pts"],
        "frs_b1": frs.betaestlist[0].coefficients.ravel(),
        "frs_b2": frs.betaestlist[1].coefficients.ravel(),
        "frs_yhat": frs.yhatfdobj,
        "frs_df": frs.df,
        "frs_GCV": frs.GCV,
        "frs_OCV": frs.OCV,
        "frs_se1": frs2.betastderrlist[0].coefficients.ravel(),
        "frs_se2": frs2.betastderrlist[1].coefficients.ravel(),
        "frs_bvar": frs2.bvar,
        "frs_c2b": frs2.c2bMap,
        "cvs_sse": cvs.SSE_CV,
        "cvs_err": np.asarray(cvs.errfd_cv)[:5],  # R's vector stops at the last index left out
        "fperm_perms": fs.perms,
        **{f"fperm_{k}": fs[k] for k in ("pval", "qval", "Fobs", "Fnull", "Fvals", "Fnullvals")},
        "linmod_beta0": lm.beta0estfd.coefficients.ravel(),
        "linmod_beta1": lm.beta1estbifd.coefs,
        "linmod_yhat": rfda.coefs_to_r(lm.yhatfdobj),
        "pos_coefs": rfda.coefs_to_r(sp.wfd),
        "pos_f": sp.flist[0].f,
        "pos_values": rfda.eval_posfd(day, sp.wfd),
        "pos_d1": rfda.eval_posfd(day, sp.wfd, 1),
        "inprod_fd_rng_wtfd": rfda.inprod(t11[:3], bb, 1, 0, rng=(60, 300), wtfd=w, inprod=mode),
        "inprod_wtfd": rfda.inprod(bb, bb, 0, 2, wtfd=w, inprod=mode),
        "inprod_rng": rfda.inprod(bb, bb, 1, 1, rng=(30, 200), inprod=mode),
        "penalty_rng": rfda.eval_penalty(bb, 2, rng=(50, 250), inprod=mode),
        "penmat_coefs": rfda.coefs_to_r(pm.fd),
        "penmat_df": pm.df,
        "penmat_gcv": pm.gcv,
        "cov_coefs": rfda.coefs_to_r(sc.fd),
        "cov_beta": sc.beta,
        "cov_df": sc.df,
        "cov_gcv": sc.gcv,
        "cov_SSE": sc.sse,
    }
    return out


def _gait(inputs: dict[str, np.ndarray], r_out: dict[str, np.ndarray], case: AnalysesCase, mode: str) -> dict:
    from skfda.representation.basis import FDataBasis

    from mocapfda import rfda

    t, hip, knee = inputs["gtime"], inputs["hip"], inputs["knee"]
    rg = (0.0, 20.0)
    n = hip.shape[1]
    gb = rfda.create_fourier_basis(rg, 21)
    hl = rfda.harmonic_acceleration(20)
    hipfd = rfda.smooth_basis(t, hip, rfda.fdpar(gb, hl, 1e-2), inprod=mode).fd
    kneefd = rfda.smooth_basis(t, knee, rfda.fdpar(gb, hl, 1e-2), inprod=mode).fd
    const = FDataBasis(rfda.create_constant_basis(rg), np.ones((n, 1)))
    fr = rfda.fregress(kneefd, [const, hipfd], [rfda.fdpar(gb, hl)] * 2, inprod=mode)
    b11 = rfda.create_fourier_basis(rg, 11)
    h11 = rfda.smooth_basis(t, hip, b11, inprod=mode).fd
    k11 = rfda.smooth_basis(t, knee, b11, inprod=mode).fd
    p = rfda.fdpar(b11, hl, 1.0)
    cc = rfda.cca_fd(h11, k11, 3, p, p, inprod=mode)
    vc = rfda.varmx_cca_fd(cc)
    bw = rfda.fdpar(rfda.create_bspline_basis(rg, 5, 4), 1, 1e-4)
    pl = [bw, bw]
    uni = rfda.pda_fd(hipfd, pl, inprod=mode)
    biv = rfda.pda_fd([hipfd, kneefd], [[pl, pl], [pl, pl]], inprod=mode)
    uni_w = cast(list[FDataBasis], uni.bwtlist)  # one variable: a list of weight functions
    biv_w = cast(list[list[list[FDataBasis]]], biv.bwtlist)  # equation i, variable k, order j
    cb = rfda.create_constant_basis(rg)
    u = [
        FDataBasis(cb, np.ones((n, 1))),
        FDataBasis(rfda.create_monomial_basis(rg, 2), np.column_stack([np.zeros(n), np.ones(n)])),
    ]
    frc = rfda.pda_fd(hipfd, pl, [rfda.fdpar(cb), rfda.fdpar(cb)], u, inprod=mode)
    frc_w = cast(list[FDataBasis], frc.bwtlist)
    ode = rfda.odesolv(frc_w, eps=1e-3)
    # R's sapply nesting: coefficient, order j, variable k, equation i (column-major)
    bwt = np.stack(
        [
            np.stack([np.stack([rfda.coefs_to_r(biv_w[i][k][j])[:, 0] for j in range(2)], 1) for k in range(2)], 2)
            for i in range(2)
        ],
        3,
    )
    out: dict[str, Any] = {
        "fr_beta": _coefs(fr.betaestlist),
        "fr_yhat": rfda.coefs_to_r(fr.yhatfdobj),
        "cca_corr": cc.ccacorr,
        "cca_w1": rfda.coefs_to_r(cc.ccawtfd1),
        "cca_w2": rfda.coefs_to_r(cc.ccawtfd2),
        "cca_v1": cc.ccavar1,
        "cca_v2": cc.ccavar2,
        "varmx_w1": rfda.coefs_to_r(vc.ccawtfd1),
        "varmx_w2": rfda.coefs_to_r(vc.ccawtfd2),
        "varmx_variates": np.stack([vc.ccavar1, vc.ccavar2], axis=2),
        "varmx_rotation": vc.rotation,
        "pda_uni_bwt": np.column_stack([rfda.coefs_to_r(w)[:, 0] for w in uni_w]),
        "pda_uni_res": rfda.coefs_to_r(uni.resfdlist[0]),
        "pda_biv_bwt": bwt.reshape(-1, 2, order="F"),
        "pda_biv_res1": rfda.coefs_to_r(biv.resfdlist[0]),
        "pda_biv_res2": rfda.coefs_to_r(biv.resfdlist[1]),
        "pda_force_bwt": np.column_stack([rfda.coefs_to_r(w)[:, 0] for w in frc_w]),
        "pda_force_awt": np.concatenate([rfda.coefs_to_r(w)[:, 0] for w in frc.awtlist]),
        "pda_force_res": rfda.coefs_to_r(frc.resfdlist[0]),
        "odesolv_tp": ode.tp,
        "odesolv_yp": ode.yp,
    }
    return out


_PY_SIDE = {"growth": _growth, "weather": _weather, "gait": _gait}


def py_analyses_case(
    case: AnalysesCase, inputs: dict[str, np.ndarray], r_out: dict[str, np.ndarray], mode: str
) -> dict[str, np.ndarray]:
    """mocapfda's side of a case: the same steps as R's, by R's names where they differ.

    ``r_out`` supplies only R's recorded permutations (``*_perms``), which
    ``tperm.fd`` and ``Fperm.fd`` draw with R's ``sample``.
    """
    out = _PY_SIDE[case.data](inputs, r_out, case, mode)
    return {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in out.items()}


# ------------------------------------------------------------- tolerances

#: ``inprod="r"``: same formulas and integration scheme as R; rounding only.
R_MODE_TOL = 1e-10

# r-mode exceptions: eval.monfd's derivatives of smooth.monotone's W. Both sides take the same Newton
# steps, but the fit's rounding (measured 5e-12 of W's coefficients) grows through exp(W) and its
# derivatives; 10x the measured distance, rounded up.
_MONFD_WHY = (
    "inprod='r' reproduces R's integrals; smooth.monotone's Newton path agrees to ~5e-12 and each derivative "
    "of exp(W) amplifies that rounding"
)
_R_MODE_LOOSER: dict[tuple[str, str], tuple[float, str]] = {
    ("growth", "monfd_1"): (2e-10, _MONFD_WHY),  # r measured 1.6e-11
    ("growth", "monfd_2"): (5e-10, _MONFD_WHY),  # r measured 4.2e-11
}

# exact-mode tolerances where R integrates numerically, keyed (data, quantity): 10x the distance
# measured on these cases (mocapfda exact vs the recording), rounded up; every other quantity is
# held to 1e-8 in exact mode.
_EXACT: dict[tuple[str, str], float] = {
    ("growth", "smooth_fdpar_coefs"): 5e-02,  # exact measured 4.3e-03
    ("weather", "fr_beta"): 3e-03,  # exact measured 2.9e-04
    ("weather", "fr_yhat"): 3e-03,  # exact measured 2.4e-04
    ("weather", "fr_Cmat"): 2e-05,  # exact measured 1.4e-06
    ("weather", "fr_Dmat"): 7e-04,  # exact measured 6.8e-05
    ("weather", "se_beta"): 7e-06,  # exact measured 6.9e-07
    ("weather", "se_yhat"): 2e-05,  # exact measured 1.5e-06
    ("weather", "se_Bvar"): 1e-05,  # exact measured 9.8e-07
    ("weather", "cvf_sse"): 7e-02,  # exact measured 6.2e-03
    ("weather", "cvf_err_values"): 2e-03,  # exact measured 1.0e-04
    ("weather", "fperm_fd_qval"): 9e-03,  # exact measured 8.1e-04
    ("weather", "fperm_fd_Fobs"): 9e-05,  # exact measured 8.6e-06
    ("weather", "fperm_fd_Fnull"): 1e-02,  # exact measured 9.5e-04
    ("weather", "fperm_fd_Fvals"): 2e-04,  # exact measured 2.0e-05
    ("weather", "fperm_fd_Fnullvals"): 2e-02,  # exact measured 1.8e-03
    ("weather", "fperm_fd_qvals_pts"): 2e-02,  # exact measured 1.5e-03
    ("weather", "frs_b1"): 3e-07,  # exact measured 2.2e-08
    ("weather", "frs_b2"): 3e-05,  # exact measured 2.0e-06
    ("weather", "frs_yhat"): 4e-07,  # exact measured 3.3e-08
    ("weather", "frs_df"): 5e-07,  # exact measured 4.1e-08
    ("weather", "frs_GCV"): 9e-08,  # exact measured 8.2e-09
    ("weather", "frs_OCV"): 2e-06,  # exact measured 1.9e-07
    ("weather", "frs_se1"): 9e-08,  # exact measured 8.4e-09
    ("weather", "frs_se2"): 7e-07,  # exact measured 6.2e-08
    ("weather", "frs_bvar"): 2e-07,  # exact measured 1.7e-08
    ("weather", "frs_c2b"): 8e-06,  # exact measured 7.1e-07
    ("weather", "cvs_sse"): 2e-05,  # exact measured 1.4e-06
    ("weather", "cvs_err"): 2e-05,  # exact measured 1.4e-06
    ("weather", "linmod_beta0"): 2e-05,  # exact measured 1.7e-06
    ("weather", "linmod_beta1"): 9e-06,  # exact measured 8.4e-07
    ("weather", "linmod_yhat"): 4e-06,  # exact measured 3.9e-07
    ("weather", "pos_coefs"): 5e-06,  # exact measured 4.3e-07
    ("weather", "pos_f"): 4e-06,  # exact measured 3.0e-07
    ("weather", "pos_values"): 3e-06,  # exact measured 2.6e-07
    ("weather", "pos_d1"): 3e-05,  # exact measured 2.9e-06
    ("weather", "inprod_fd_rng_wtfd"): 2e-03,  # exact measured 1.6e-04
    ("weather", "inprod_wtfd"): 2e-02,  # exact measured 1.7e-03
    ("weather", "inprod_rng"): 2e-02,  # exact measured 1.7e-03
    ("weather", "penalty_rng"): 2e-02,  # exact measured 1.6e-03
    ("gait", "fr_beta"): 6e-02,  # exact measured 5.4e-03
    ("gait", "fr_yhat"): 6e-03,  # exact measured 5.0e-04
    ("gait", "cca_corr"): 4e-04,  # exact measured 3.6e-05
    ("gait", "cca_w1"): 6e-04,  # exact measured 5.2e-05
    ("gait", "cca_w2"): 4e-04,  # exact measured 3.3e-05
    ("gait", "cca_v1"): 3e-04,  # exact measured 2.7e-05
    ("gait", "cca_v2"): 1e-04,  # exact measured 9.9e-06
    ("gait", "varmx_w1"): 5e-04,  # exact measured 4.1e-05
    ("gait", "varmx_w2"): 5e-04,  # exact measured 4.9e-05
    ("gait", "varmx_variates"): 4e-04,  # exact measured 3.3e-05
    ("gait", "varmx_rotation"): 4e-04,  # exact measured 3.9e-05
    ("gait", "pda_uni_bwt"): 5e-04,  # exact measured 4.3e-05
    ("gait", "pda_uni_res"): 3e-03,  # exact measured 2.8e-04
    ("gait", "pda_biv_bwt"): 8e-04,  # exact measured 7.1e-05
    ("gait", "pda_biv_res1"): 4e-03,  # exact measured 3.0e-04
    ("gait", "pda_biv_res2"): 2e-03,  # exact measured 1.3e-04
    ("gait", "pda_force_bwt"): 2e-03,  # exact measured 1.2e-04
    ("gait", "pda_force_awt"): 8e-05,  # exact measured 7.2e-06
    ("gait", "pda_force_res"): 4e-03,  # exact measured 3.0e-04
    ("gait", "odesolv_tp"): 4e-05,  # exact measured 3.1e-06 (the same 72 steps)
    ("gait", "odesolv_yp"): 7e-04,  # exact measured 6.3e-05
}
_EXACT_WHY = (
    "R integrates this numerically and mocapfda exact integrates exactly: inprod's Romberg iteration (stopping at "
    "a relative change of 1e-4, over the whole range in one piece) for the harmonic-acceleration penalty of a "
    "Fourier basis (fRegress/Fperm.fd/linmod/smooth.pos/cca.fd betas), fRegress's products of covariate and "
    "coefficient bases, SSE.CV's integrated squared errors, smooth.fdPar's <phi, x>, inprod(rng=, wtfd=) and "
    "eval.penalty(rng=); pda.fd's trapezoid rule on its fine grid (with forcing functions too), and odesolv's steps "
    "and values on the weights so fitted"
)


def analyses_tolerance(case: AnalysesCase, quantity: str, mode: str) -> tuple[float, str]:
    """Tolerance and reason for one quantity of a case (relative to the quantity's largest entry)."""
    if mode == "r":
        return _R_MODE_LOOSER.get(
            (case.data, quantity), (R_MODE_TOL, "inprod='r' reproduces R's integrals; rounding only")
        )
    if (case.data, quantity) in _EXACT:
        return _EXACT[(case.data, quantity)], _EXACT_WHY
    tol, why = _R_MODE_LOOSER.get((case.data, quantity), (R_MODE_TOL, ""))
    return max(tol, 1e-8), "nothing numerical in R here (basis values, closed-form or exact polynomial penalties)"


def analyses_checks(case: AnalysesCase, inputs: dict[str, np.ndarray], r_out: dict[str, np.ndarray]) -> list[Check]:
    """Both inprod modes of mocapfda against R's outputs, one Check per quantity."""
    checks: list[Check] = []
    outputs: dict[str, dict[str, np.ndarray]] = {}
    for mode in ("exact", "r"):
        try:
            outputs[mode] = py_analyses_case(case, inputs, r_out, mode)
        except Exception as exc:  # noqa: BLE001 - a crash is a failed check, reported with its message
            checks.append(Check.raised(case.name, "all", mode, exc))  # type: ignore[arg-type]
    for mode, py_out in outputs.items():
        for quantity, theirs in r_out.items():
            tol, why = analyses_tolerance(case, quantity, mode)
            if quantity not in py_out:
                checks.append(Check.missing(case.name, quantity, mode, "mocapfda did not produce it", tol))  # type: ignore[arg-type]
                continue
            ours = py_out[quantity]
            if mode == "exact" and "r" in outputs:
                why += f" [mocapfda exact vs its r mode: {max_rel_diff(ours, outputs['r'][quantity]):.1e}]"
            theirs_shaped = theirs.reshape(ours.shape) if theirs.size == ours.size else theirs
            checks.append(compare_quantity(case.name, quantity, mode, ours, theirs_shaped, tol, why))  # type: ignore[arg-type]
    return checks


# --------------------------------------------------------------- fixtures

_INPUT = "in_"
_R = "r_"


def record_analyses(out: str | Path = ANALYSES_DIR) -> Path:
    """Run R on every case and write ``index.json`` + one ``.npz`` per case (inputs and R's outputs)."""
    from crosscheck.rbridge import get_session
    from crosscheck.store import write_index

    session = get_session(require_fda=True)

    def entries() -> Iterator[tuple[str, dict[str, Any], dict[str, object]]]:
        for case in ANALYSES_CASES:
            inputs = analyses_inputs(case)
            arrays: dict[str, Any] = {_R + k: v for k, v in r_analyses_case(case, inputs).items()}
            arrays.update({_INPUT + k: np.asarray(v, float) for k, v in inputs.items()})
            yield case.name, arrays, {"settings": case.settings(), "data": "SYNTHETIC (seeded; not fda's data sets)"}

    return write_index(out, session.versions.as_dict(), entries())


def load_analyses_fixtures(
    directory: str | Path = ANALYSES_DIR,
) -> tuple[dict[str, str | None], str, dict[str, tuple[dict[str, np.ndarray], dict[str, np.ndarray]]]]:
    """(versions, recording date, {case: (inputs, R outputs)}); a stale case raises ``ValueError``."""
    from crosscheck.store import read_index, versions_of

    index, recorded = read_index(directory, ANALYSES_CASES, "analyses fixtures")  # type: ignore[arg-type]
    cases = {}
    for name, (_, _, arrays) in recorded.items():
        inputs = {k[len(_INPUT) :]: v for k, v in arrays.items() if k.startswith(_INPUT)}
        r_out = {k[len(_R) :]: v for k, v in arrays.items() if k.startswith(_R)}
        cases[name] = (inputs, r_out)
    return versions_of(index), str(index.get("recorded")), cases


def analyses_case_checks(
    mode: str = "fixtures",
    directory: str | Path = ANALYSES_DIR,
    names: list[str] | None = None,
    seed: int | None = None,
) -> list[Check]:
    """Checks of the analyses cases, live (R now; ``seed`` gives fresh inputs) or against their recording
    (``directory``, falling back to the committed one); as :func:`crosscheck.cases_registration.registration_checks`."""
    names = [c.name for c in ANALYSES_CASES] if names is None else list(names)
    directory = Path(directory)
    if mode == "live":
        pairs = {}
        for name in names:
            case = ANALYSES_CASES_BY_NAME[name]
            case = case if seed is None else replace(case, seed=seed)
            inputs = analyses_inputs(case)
            pairs[name] = (case, inputs, r_analyses_case(case, inputs))
    else:
        directory = directory if (directory / "index.json").is_file() else ANALYSES_DIR
        try:
            recorded = load_analyses_fixtures(directory)[2]
        except FileNotFoundError as exc:
            return [Check.missing("analyses", "fixture", "r", str(exc))]
        pairs = {n: (ANALYSES_CASES_BY_NAME[n], *recorded[n]) for n in names if n in recorded}
    checks: list[Check] = []
    for name in names:
        if name not in pairs:
            checks.append(Check.missing_fixture(name))
            continue
        case, inputs, r_out = pairs[name]
        checks += analyses_checks(case, inputs, r_out)
    return checks
