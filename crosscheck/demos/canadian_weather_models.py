"""fda 6.3.0 ``demo/canadian-weather.R``, second half (its lines 817-1588), line for line.

The half covers: the varimax-rotated f-PCA of the temperatures (``pca.fd``, ``varmx.pca.fd``,
``plot.pca.fd``); temperature on climate zone (``fRegress``, ``predict``, ``fRegress.stderr``,
``tperm.fd``, ``Fperm.fd``); log precipitation on zone and temperature residuals; log annual
precipitation on the temperature profile (a scalar response, ``fRegress.CV`` over lambdas,
``fRegress.stderr`` with a ``NULL`` ``y2cMap``, ``Fperm.fd``); the full functional linear model
(``linmod``); and positive smoothing of Vancouver's precipitation (``smooth.pos``, ``eval.posfd``).

Self-contained: the half uses ``daybasis65``, ``harmaccelLfd365`` and ``daytempfd`` made earlier in
the script, so both R and :func:`run` first run the script's own set-up lines 87, 91 and 691-692
(:data:`SETUP_LINES`; copied into :func:`run` with their R text in the comments). ``day.5`` and
``weeks`` are fda's data (read from R by :func:`load_data`).

``predict(yhatfdobj, day.5)`` is ``predict.fd`` (``fRegressList$yhatfdobj`` is an ``fd``), i.e.
``eval.fd(day.5, yhatfdobj)``: :func:`mocapfda.rfda.predict_fd` (the live test checks in R that the
two are identical); ``predict.fRegress`` is not involved.

R 6.3.0 cannot run this half as shipped. :func:`r_replace` lists the literal substitutions R runs
instead (each must occur in the text; measured errors in quotes):

* ``fRegressStderr`` (3 calls) does not exist in fda 6.3.0 ("could not find function"); it is
  ``fRegress.stderr``. Likewise ``fRegressCV`` is ``fRegress.CV``, which returns a list, so
  ``$SSE.CV`` is read from it.
* ``daytempeigvals <- daytemppcaobjVM[[2]]``: the rotated object keeps only the 4 rotated variances,
  so ``lsfit(5:20, log10(daytempeigvals[5:20]))`` stops ("only 0 cases, but 2 variables"); the
  eigenvalues plotted are the unrotated ``daytemppcaobj[[2]]``.
* ``title(zlabels[[j]])`` in the two loops over ``p <- 6`` coefficients: ``zlabels`` has 5 entries
  ("subscript out of bounds"); ``zlabels[[6]]`` is set beside ``prednames``.
* ``fRegress.stderr(fRegressList, NULL, SigmaE)`` on the scalar response reads ``y$yfdobj``, which a
  scalar fit names ``yvec`` ("'data' must be of a vector type, was 'NULL'"); R is given
  ``fRegressList$yfdobj <- annualprec`` first. :func:`mocapfda.rfda.fregress_stderr` needs no such
  step; ``y2cMap`` is unused for a scalar response (R's formula is ``Cmatinv Z' SigmaE Z Cmatinv``).
* ``linmod(daytempfd, lnprecfd, wtvec, xLfdobj, yLfdobj, xlambda, ylambda)`` is fda 2.x's
  interface ("unused arguments"); fda 6.3.0's is ``linmod(xfd, yfd, betaList)`` with an
  unpenalised ``fdPar`` for the intercept and a ``bifdPar`` carrying ``xLfdobj``, ``yLfdobj``,
  ``xlambda``, ``ylambda``; its results are ``beta0estfd``, ``beta1estbifd``, ``yhatfdobj``
  (``$alphafd`` and ``$regfd`` swapped, ``$yhatfd`` matches by R's partial matching). ``wtvec``
  (all ones) is dropped: R 6.3.0's linmod fails with any ``wtvec``. The bivariate basis is
  ``linmod_nbasis`` Fourier functions in s and t (65 in the demo: ``daytempfd``'s and
  ``lnprecfd``'s bases; R takes about a minute there, so the live test uses 11).
* ``mean(lnprecfd)``: fda 6.3.0 exports ``mean.fd`` without registering it as an S3 method, so R's
  ``mean.default`` answers NA ("argument is not numeric or logical: returning NA"); ``mean.fd`` is
  called by name.
* ``wtvec <- wtcheck(n, 1/VanPrecvarhat)`` (the last block) gives wtcheck's list, which
  ``smooth.pos`` refuses ("WTVEC of wrong length"); its ``$wtvec`` is taken.
* The permutation tests are seeded (``set.seed(1)``, ``(2)``, ``(3)`` before ``tperm.fd`` and the
  two ``Fperm.fd``) and ``nperm`` may be lowered; :func:`run` is given R's permutations
  (``t(replicate(nperm, sample(n))) - 1``), so the null distributions agree exactly.
* ``loglam <- seq(5,15,0.5)``: the step may be raised (21 cross-validated fits in the demo).

The half runs in parts (:data:`SECTIONS`: ``pca``, ``zones``, ``zones_inference``,
``log_precipitation``, ``annual_precipitation``, ``linmod_positive``), so that a test can run some of
them: R's parts not run are wrapped in ``if (FALSE) { ... }``, and :func:`run` skips the same.

The plots are drawn on matplotlib ``Figure`` objects (never pyplot), kept in ``results["figures"]``.
"""

from __future__ import annotations

from collections.abc import Collection
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from skfda.representation.basis import FDataBasis

from mocapfda import rfda

# the script's own set-up lines run before the ported half (1-based, inclusive), with their first words
SETUP_LINES = ((87, 87, "daybasis65 <- "), (91, 91, "harmaccelLfd365 <- "), (691, 692, "daytempfd <- "))
PORTED_LINES = (817, 1588, "#  -----")

# the half's parts (R's first line of each, unique in the demo); a test may run some of them
SECTIONS_START = {
    "pca": "#               PCA of temperatures with varimax rotation",
    "zones": "#             Predicting temperature from climate zone",
    "zones_inference": "#  Repeat regression, this time outputting results for",
    "log_precipitation": "#         predict log precipitation from climate zone and temperature",
    "annual_precipitation": "#      log annual precipitation predicted by temperature profile",
    "linmod_positive": "#         predict log precipitation from temperature",
}
SECTIONS = tuple(SECTIONS_START)


def _check_sections(sections: Collection[str]) -> None:
    """Known names, and the two parts that use the zone regression's objects only with it."""
    unknown = sorted(set(sections) - set(SECTIONS))
    if unknown:
        raise ValueError(f"unknown sections {unknown}: choose from {list(SECTIONS)}")
    for part in ("zones_inference", "log_precipitation"):
        if part in sections and "zones" not in sections:
            raise ValueError(f"section {part!r} uses the zone regression's objects: add 'zones' to sections")


# (a unique line of the demo, the R results captured just before it runs): name -> R expression
_CAPTURES: tuple[tuple[str, dict[str, str]], ...] = (
    (
        "#  plot harmonics",
        {
            "daytempfd": "daytempfd$coefs",
            "pca_harm": "daytemppcaobj$harmonics$coefs",
            "pca_values": "daytemppcaobj$values",
            "pca_scores": "daytemppcaobj$scores",
            "vm_harm": "daytemppcaobjVM$harmonics$coefs",
            "vm_scores": "unname(daytemppcaobjVM$scores)",
            "vm_varprop": "daytemppcaobjVM$varprop",
            "vm_rotmat": "daytemppcaobjVM$rotmat",
        },
    ),
    (
        "#  plot covariance surface for errors",
        {
            "z_tempfd": "tempfd$coefs",
            "z_y2cMap": "y2cMap",
            "z_beta": "sapply(fRegressList$betaestlist, function(b) b$fd$coefs)",
            "z_yhat": "yhatfdobj$coefs",
            "z_SigmaE": "SigmaE",
            "z_predict_is_eval": "identical(predict(yhatfdobj, day.5), eval.fd(day.5, yhatfdobj))",
        },
    ),
    ("# Now a couple of permutation tests", {"z_se": "sapply(betastderrlist, function(b) b$coefs)"}),
    (
        "#         predict log precipitation from climate zone and temperature",
        {
            "t_Tobs": "t.res$Tobs",
            "t_Tnull": "t.res$Tnull",
            "t_Tvals": "t.res$Tvals",
            "t_qval": "t.res$qval",
            "t_pval": "t.res$pval",
            "t_n": "length(c(atlindex, pacindex))",
            "F_Fobs": "F.res$Fobs",
            "F_Fnull": "F.res$Fnull",
            "F_Fvals": "F.res$Fvals",
            "F_qval": "F.res$qval",
            "F_pval": "F.res$pval",
        },
    ),
    (
        "#      log annual precipitation predicted by temperature profile",
        {
            "p_precfd": "precfd$coefs",
            "p_logprec_nan": "sum(is.na(logprecmat))",
            "p_lnprecfd": "lnprecfd$coefs",
            "p_temprfd": "temprfdobj$coefs",
            "p_beta": "sapply(betaestlist, function(b) b$fd$coefs)",
            "p_yhat": "yhatfdobj$coefs",
            "p_SigmaE": "SigmaE",
            "p_se": "sapply(betastderrlist, function(b) b$coefs)",
        },
    ),
    (
        "#  compute cross-validated SSE",
        {
            "s_annualprec": "as.numeric(annualprec)",
            "s1_alpha": "alphafdPar$fd$coefs",
            "s1_beta": "betafd$coefs",
            "s1_yhat": "as.numeric(annualprechat)",
            "s1_df": "fRegressList$df",
        },
    ),
    ("#  analysis with minimum CV smoothing", {"s_loglam": "loglam", "s_SSE_CV": "as.numeric(unlist(SSE.CV))"}),
    (
        "# We can F-test this as well",
        {
            "s2_alpha": "alphafdPar$fd$coefs",
            "s2_beta": "betafd$coefs",
            "s2_yhat": "as.numeric(annualprechat)",
            "s2_df": "fRegressList$df",
            "s2_Rsqrd": "Rsqrd",
            "s2_sigma2": "SigmaE[1, 1]",
            "s2_se1": "betastderr1$coefs",
            "s2_se2": "betastderrfd$coefs",
            "s2_sevec": "betastderrvec",
        },
    ),
    (
        "#         predict log precipitation from temperature",
        {
            "F2_Fobs": "F.res2$Fobs",
            "F2_Fnull": "F.res2$Fnull",
            "F2_qval": "F.res2$qval",
            "F2_pval": "F.res2$pval",
        },
    ),
    (
        "#  plot the intercept function",
        {
            "l_lnprecfd": "lnprecfd$coefs",
            "l_alpha": "afd$coefs",
            "l_beta": "bfd$coefs",
            "l_yhat": "linmodstr$yhatfdobj$coefs",
        },
    ),
    (
        "#              Smooth Vancouver's precipitation with a",
        {"l_bfdmat": "bfdmat", "l_RSQ": "RSQall"},
    ),
    (
        'legend(100, 8, c("Weighted", "Unweighted"),',
        {
            "v_fd": "VanPrecfd$coefs",
            "v_W1": "Wfd1$coefs",
            "v_pos": "as.numeric(VanPrecposvec)",
            "v_W": "Wfd$coefs",
            "v_var": "as.numeric(VanPrecvarhat)",
            "v_W2": "Wfd2$coefs",
            "v_pos2": "as.numeric(VanPrecposvec2)",
        },
    ),
)
# captured after the demo's last line
_CAPTURES_END = {"e_W1": "Wfd1$coefs", "e_W": "Wfd$coefs", "e_W2": "Wfd2$coefs", "e_var": "as.numeric(VanPrecvarhat)"}

_LINMOD_OLD = """linmodstr <- linmod(daytempfd, lnprecfd, wtvec,
                    xLfdobj, yLfdobj, xlambda, ylambda)"""


def r_replace(nperm: int = 200, loglam_step: float = 0.5, linmod_nbasis: int = 65) -> dict[str, str]:
    """The literal substitutions R runs (module docstring); ``nperm`` for both ``Fperm.fd``."""
    fb = f"create.fourier.basis(c(0, 365), {linmod_nbasis})"
    return {  # in this order: the scalar response's call before the other two
        "stderrList <- fRegressStderr(fRegressList, NULL, SigmaE)": (
            "fRegressList$yfdobj <- annualprec; stderrList <- fRegress.stderr(fRegressList, NULL, SigmaE)"
        ),
        "fRegressStderr(": "fRegress.stderr(",
        "daytempeigvals <- daytemppcaobjVM[[2]]": "daytempeigvals <- daytemppcaobj[[2]]",
        'prednames <- c(zonenames, "tempres ")': 'prednames <- c(zonenames, "tempres "); zlabels[[6]] <- "tempres "',
        "t.res = tperm.fd(tempfd[atlindex],tempfd[pacindex])": (
            "set.seed(1); t.res = tperm.fd(tempfd[atlindex],tempfd[pacindex])"
        ),
        "F.res = Fperm.fd(tempfd, xfdlist, betalist,cex.axis=1.5,cex.lab=1.5)": (
            f"set.seed(2); F.res = Fperm.fd(tempfd, xfdlist, betalist, nperm={nperm}, cex.axis=1.5,cex.lab=1.5)"
        ),
        "fRegressCV(annualprec, xfdlist, betalisti)": "fRegress.CV(annualprec, xfdlist, betalisti)$SSE.CV",
        "loglam <- seq(5,15,0.5)": f"loglam <- seq(5,15,{loglam_step!r})",
        "F.res2 = Fperm.fd(annualprec, xfdlist, betalist)": (
            f"set.seed(3); F.res2 = Fperm.fd(annualprec, xfdlist, betalist, nperm={nperm})"
        ),
        _LINMOD_OLD: (
            "linmodstr <- linmod(daytempfd, lnprecfd, list(fdPar(lnprecfd$basis), bifdPar(bifd(matrix(0, "
            f"{linmod_nbasis}, {linmod_nbasis}), {fb}, {fb}), xLfdobj, yLfdobj, xlambda, ylambda)))"
        ),
        "linmodstr$alphafd": "linmodstr$beta0estfd",
        "linmodstr$regfd": "linmodstr$beta1estbifd",
        "lnprecmeanfd <- mean(lnprecfd)": "lnprecmeanfd <- mean.fd(lnprecfd)",
        "    RSQ <- (SSY-SSE)/SSY": "    RSQ <- (SSY-SSE)/SSY; RSQall[i] <- RSQ",
        "plotrange    <- c(min(lnprecmat),max(lnprecmat))": (
            "plotrange    <- c(min(lnprecmat),max(lnprecmat)); RSQall <- numeric(35)"
        ),
        "wtvec <- wtcheck(length(VanPrecvarhat), 1/VanPrecvarhat)": (
            "wtvec <- wtcheck(length(VanPrecvarhat), 1/VanPrecvarhat)$wtvec"
        ),
    }


def r_text(replace: dict[str, str], sections: Collection[str] = SECTIONS) -> str:
    """The R code run: the set-up lines and lines 817-1588 of the installed demo, swapped and captured.

    Every swap and every capture's anchor must occur in the text (a capture's exactly once), so a
    changed demo is noticed (ValueError). The captures store their values in ``.cw``, read at the end.
    """
    from . import r_data

    path = Path(str(np.asarray(r_data('system.file("demo", "canadian-weather.R", package = "fda")')).ravel()[0]))
    lines = path.read_text().splitlines()
    picked = []
    for first, last, head in (*SETUP_LINES, PORTED_LINES):
        if not lines[first - 1].startswith(head):
            raise ValueError(f"demo/canadian-weather.R line {first} no longer starts with {head!r}: update SETUP_LINES")
        picked.extend(lines[first - 1 : last])
    text = "\n".join(picked)
    # the swaps first: a capture may sit on a swapped line's neighbour, never on its text
    for old, new in replace.items():
        if old not in text:
            raise ValueError(f"the demo has no text {old!r}: remove or update that swap")
        text = text.replace(old, new)
    for anchor, exprs in _CAPTURES:
        if text.count(anchor) != 1:
            raise ValueError(
                f"the capture point {anchor!r} occurs {text.count(anchor)} times, not once: update _CAPTURES"
            )
        keep = "\n".join(f".cw${k} <- {v}" for k, v in exprs.items())
        text = text.replace(anchor, f"{keep}\n{anchor}")
    # a part not run is wrapped in if (FALSE) { ... }, its captures with it (they precede the next start)
    _check_sections(sections)
    starts = list(SECTIONS_START.values())
    for i, name in enumerate(SECTIONS):
        if name not in sections:
            if text.count(starts[i]) != 1:
                raise ValueError(f"the section start {starts[i]!r} is not unique: update SECTIONS_START")
            text = text.replace(starts[i], f"if (FALSE) {{\n{starts[i]}")
            text = text.replace(starts[i + 1], f"}}\n{starts[i + 1]}") if i + 1 < len(starts) else f"{text}\n}}"
    end = "\n".join(f".cw${k} <- {v}" for k, v in _CAPTURES_END.items()) if "linmod_positive" in sections else ""
    return f".cw <- list()\n{text}\n{end}\n"


_RUN = """function(text) {
  env <- new.env(parent = globalenv())
  env$par <- function(...) { a <- list(...); a$ask <- NULL; if (length(a)) do.call(graphics::par, a) else graphics::par() }
  grDevices::pdf(NULL)
  on.exit(grDevices::dev.off(), add = TRUE)
  path <- tempfile(fileext = ".R")
  writeLines(text, path)
  err <- tryCatch({
    invisible(utils::capture.output(suppressWarnings(sys.source(path, envir = env))))
    ""
  }, error = function(e) conditionMessage(e))
  list(values = if (exists(".cw", envir = env)) env$.cw else list(), error = err)
}"""


def run_r(replace: dict[str, str], sections: Collection[str] = SECTIONS) -> tuple[dict[str, Any], str]:
    """Run the half (the ``sections`` of it) in R (:func:`r_text`): ``({capture name: value}, R's error or "")``."""
    from rpy2.rinterface_lib import callbacks

    from crosscheck.rbridge import get_session

    before = callbacks.consoleread
    callbacks.consoleread = lambda prompt: ""  # plotfit.fd's "Hit <Return>": answer at once
    try:
        out = get_session().function(_RUN)(r_text(replace, sections))
    finally:
        callbacks.consoleread = before
    got = out["values"]
    return {k: np.asarray(v) for k, v in dict(got).items()}, str(np.asarray(out["error"]).ravel()[0])


def r_perms(seed: int, nperm: int, n: int) -> np.ndarray:
    """R's permutations after ``set.seed(seed)``: ``t(replicate(nperm, sample(n))) - 1`` (0-based)."""
    from crosscheck.rbridge import get_session

    f = get_session().function("function(seed, nperm, n) { set.seed(seed); t(replicate(nperm, sample(n))) - 1L }")
    return np.asarray(f(seed, nperm, n), dtype=np.intp).reshape(nperm, n)


def load_data() -> dict[str, Any]:
    """CanadianWeather's daily averages, regions and places, and fda's ``day.5`` and ``weeks``, from R."""
    from . import r_data

    cw = r_data(
        """list(temp=CanadianWeather$dailyAv[,,"Temperature.C"], prec=CanadianWeather$dailyAv[,,"Precipitation.mm"],
                log10prec=CanadianWeather$dailyAv[,,"log10precip"], region=as.character(CanadianWeather$region),
                place=as.character(CanadianWeather$place), day5=as.numeric(day.5), weeks=as.numeric(weeks))"""
    )
    out: dict[str, Any] = {k: np.asarray(cw[k], dtype=float) for k in ("temp", "prec", "log10prec", "day5", "weeks")}
    out["region"] = [str(s) for s in np.asarray(cw["region"]).ravel()]
    out["place"] = [str(s) for s in np.asarray(cw["place"]).ravel()]
    return out


def _with_zero_curve(fdobj: FDataBasis) -> FDataBasis:
    """R: ``coef36 <- cbind(coef, matrix(0, nbasis, 1)); fd$coefs <- coef36`` (a 36th, zero curve)."""
    return FDataBasis(fdobj.basis, np.vstack([fdobj.coefficients, np.zeros((1, fdobj.basis.n_basis))]))


def _curves(fig: Figure, t: np.ndarray, y: np.ndarray, title: str = "", xlabel: str = "", ylabel: str = "") -> None:
    ax = fig.subplots()
    ax.plot(t, y)
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)


def run(
    data: dict[str, Any],
    perms: dict[str, np.ndarray],
    loglam_step: float = 0.5,
    linmod_nbasis: int = 65,
    inprod: str = "r",
    sections: Collection[str] = SECTIONS,
) -> dict[str, Any]:
    """The half, on :func:`load_data`'s arrays; results by the names of :func:`r_text`'s captures.

    ``perms`` holds the permutations (0-based rows) of the three tests, keys ``"tperm"``, ``"Fperm"``
    and ``"Fperm2"`` (R's after ``set.seed(1)``, ``(2)``, ``(3)``: :func:`r_perms`), as far as
    ``sections`` run them; ``loglam_step`` and ``linmod_nbasis`` as :func:`r_replace`'s;
    ``sections`` (of :data:`SECTIONS`) the parts of the half run, as :func:`r_text`'s.
    """
    _check_sections(sections)
    needed = {"zones_inference": ("tperm", "Fperm"), "annual_precipitation": ("Fperm2",)}
    missing = sorted({k for sec, keys in needed.items() if sec in sections for k in keys} - set(perms))
    if missing:
        raise ValueError(f"perms lacks {missing}: pass R's permutations of the tests run (r_perms)")
    figs: list[Figure] = []
    out: dict[str, Any] = {}
    day5, weeks, temp, prec = data["day5"], data["weeks"], data["temp"], data["prec"]
    place, region = data["place"], np.asarray(data["region"])
    rng = (0.0, 365.0)
    # --- the script's set-up lines 87, 91, 691-692
    daybasis65 = rfda.create_fourier_basis(rng, 65)  # daybasis65 <- create.fourier.basis(rangeval=c(0, 365), nbasis=65)
    harmaccel = rfda.vec2lfd(
        [0, (2 * np.pi / 365) ** 2, 0], rng
    )  # harmaccelLfd365 <- vec2Lfd(c(0,(2*pi/365)^2,0), ...)
    # daytempfd <- smooth.basis(day.5, CanadianWeather$dailyAv[,,"Temperature.C"], daybasis65, fdnames=...)$fd
    daytempfd = rfda.with_fdnames(
        rfda.smooth_basis(day5, temp, daybasis65, inprod=inprod).fd, ["Day", "Station", "Deg C"]
    )
    out["daytempfd"] = rfda.coefs_to_r(daytempfd)
    # (dayprecfd, lines 694-695, is not used by lines 817-1588: neither side makes it)

    if "pca" in sections:
        # --- PCA of temperatures with varimax rotation
        harmfdpar = rfda.fdpar(daybasis65, harmaccel, 1e5)  # harmfdPar <- fdPar(daybasis65, harmaccelLfd365, 1e5)
        pca = rfda.pca_fd(
            daytempfd, 4, harmfdpar, inprod=inprod
        )  # daytemppcaobj <- pca.fd(daytempfd, nharm=4, harmfdPar)
        vm = rfda.varmx_pca_fd(pca)  # daytemppcaobjVM <- varmx.pca.fd(daytemppcaobj)
        out.update(
            pca_harm=rfda.coefs_to_r(pca.harmonics),
            pca_values=pca.values,
            pca_scores=pca.scores,
            vm_harm=rfda.coefs_to_r(vm.harmonics),
            vm_scores=vm.scores,
            vm_varprop=vm.varprop,
            vm_rotmat=vm.rotmat,
        )
        figs.append(rfda.plot_pca_fd(vm))  # plot.pca.fd(daytemppcaobjVM) (twice in R: one panel, then 2 x 2)
        daytempeigvals = pca.values  # daytempeigvals <- daytemppcaobj[[2]] (R: ...VM[[2]], docstring)
        fig = Figure()
        ax = fig.subplots()
        ax.plot(
            np.arange(1, 21), np.log10(daytempeigvals[:20]), "o-"
        )  # plot(1:20, log10(daytempeigvals[1:20]), type="b")
        slope, intercept = np.polyfit(np.arange(5, 21), np.log10(daytempeigvals[4:20]), 1)  # lsfit(5:20, log10(...))
        ax.axline((0.0, intercept), slope=slope, linestyle="--")  # abline(..., lty=2)
        ax.set(xlabel="Eigenvalue Number", ylabel="Log 10 Eigenvalue")
        figs.append(fig)
        harmscr = vm.scores  # harmscr <- daytemppcaobjVM[[3]]
        for i, j in ((0, 1), (2, 3)):  # plot(harmscr[,1], harmscr[,2]); text(..., CanadianWeather$place, col=4)
            fig = Figure()
            ax = fig.subplots()
            ax.scatter(harmscr[:, i], harmscr[:, j], s=4)
            for k, name in enumerate(place):
                ax.annotate(name, (harmscr[k, i], harmscr[k, j]), color="blue", fontsize=6)
            ax.set(xlabel=f"Harmonic {i + 1}", ylabel=f"Harmonic {j + 1}")
            figs.append(fig)

    if "zones" in sections:
        # --- predicting temperature from climate zone
        smallbasis = rfda.create_fourier_basis(rng, 65)  # smallbasis <- create.fourier.basis(c(0, 365), 65)
        tempfd = rfda.smooth_basis(day5, temp, smallbasis, inprod=inprod).fd  # smooth.basis(day.5, ..., smallbasis)$fd
        smallbasismat = rfda.eval_basis(day5, smallbasis)  # smallbasismat <- eval.basis(day.5, smallbasis)
        y2cmap = np.linalg.solve(smallbasismat.T @ smallbasismat, smallbasismat.T)  # solve(crossprod(B), t(B))
        zonenames = ["Canada  ", "Atlantic", "Pacific ", "Contintal", "Arctic  "]
        index = np.arange(35)  # index = 1:35
        atlindex = index[region == "Atlantic"]  # index[CanadianWeather$region == "Atlantic"]
        pacindex = index[region == "Pacific"]
        conindex = index[region == "Continental"]
        artindex = index[region == "Arctic"]
        zmat = np.zeros((35, 5))  # zmat <- matrix(0,35,5)
        zmat[:, 0] = 1  # zmat[        ,1] <- 1
        zmat[atlindex, 1] = 1
        zmat[pacindex, 2] = 1
        zmat[conindex, 3] = 1
        zmat[artindex, 4] = 1
        zlabels = ["Constant", "Atlantic", "Pacific", "Continental", "Arctic"]
        z36 = np.ones((1, 5))  # z36 <- matrix(1,1,5)
        z36[0, 0] = 0  # z36[1] <- 0
        zmat = np.vstack([zmat, z36])  # zmat <- rbind(zmat, z36): the zone effects sum to zero
        tempfd = _with_zero_curve(tempfd)  # tempfd$coefs <- cbind(coef,matrix(0,65,1))
        p = 5
        xfdlist: list[Any] = [zmat[:, j] for j in range(p)]  # for (j in 1:p) xfdlist[[j]] <- zmat[,j]
        nbetabasis = 11
        betabasis = rfda.create_fourier_basis(rng, nbetabasis)  # betabasis <- create.fourier.basis(c(0, 365), 11)
        betafd = rfda.fd(np.zeros((nbetabasis, 1)), betabasis)  # betafd <- fd(matrix(0,nbetabasis,1), betabasis)
        betafdpar = rfda.fdpar(betafd, harmaccel, 0.0)  # fdPar(betafd, harmaccelLfd365, lambda, estimate)
        betalist: list[Any] = [betafdpar] * p
        fit = rfda.fregress(
            tempfd, xfdlist, betalist, inprod=inprod
        )  # fRegressList <- fRegress(tempfd, xfdlist, betalist)
        betaestlist = fit.betaestlist
        fig = Figure(layout="constrained")
        for ax, beta, zname, zlab in zip(fig.subplots(3, 2).ravel(), betaestlist, zonenames, zlabels):
            rfda.plot_fd(beta, xlab="Day", ylab="Temp.", axes=ax)  # plot(betaestParfdj$fd, ...)
            ax.set_title(f"{zname}\n{zlab}")
        figs.append(fig)
        yhatfdobj = fit.yhatfdobj
        figs.append(rfda.plot_fd(yhatfdobj))  # plot(yhatfdobj, main='Predicted Temperature')
        yhatmat = rfda.predict_fd(yhatfdobj, day5)  # predict(yhatfdobj, day.5): predict.fd = eval.fd
        ymat = rfda.eval_fd(day5, tempfd)  # ymat <- eval.fd(day.5, tempfd)
        temprmat = ymat[:, :35] - yhatmat[:, :35]
        sigma_e = np.cov(temprmat)  # SigmaE <- var(t(temprmat)): the days are the variables
        out.update(
            z_tempfd=rfda.coefs_to_r(tempfd),
            z_y2cMap=y2cmap,
            z_beta=np.column_stack([rfda.coefs_to_r(b)[:, 0] for b in betaestlist]),
            z_yhat=rfda.coefs_to_r(yhatfdobj),
            z_SigmaE=sigma_e,
        )
        fig = Figure()
        ax = fig.subplots()
        ax.contour(sigma_e)  # contour(SigmaE, xlab="Day", ylab="Day")
        figs.append(fig)
        stddev_e = np.sqrt(np.diag(sigma_e))  # stddevE <- sqrt(diag(SigmaE))
        fig = Figure()
        _curves(fig, day5, stddev_e, xlabel="Day", ylabel="Standard error (deg C)")
        figs.append(fig)

    if "zones_inference" in sections:
        stderr = rfda.fregress_stderr(fit, y2cmap, sigma_e)  # fRegress.stderr(fRegressList, y2cMap, SigmaE)
        betastderrlist = stderr.betastderrlist
        assert betastderrlist is not None
        out["z_se"] = np.column_stack([rfda.coefs_to_r(b)[:, 0] for b in betastderrlist])
        figs.append(_bands(day5, betaestlist, betastderrlist, zonenames, zlabels, 3, 2))
        # permutation t-test between atlantic and pacific; a permutation F-test for the regression
        t_res = rfda.tperm_fd(tempfd[atlindex], tempfd[pacindex], perms=perms["tperm"])
        f_res = rfda.fperm_fd(tempfd, xfdlist, betalist, perms=perms["Fperm"], inprod=inprod)
        out.update(t_res=t_res, F_res=f_res)
        figs.append(_perm_figure(t_res.argvals, t_res.Tvals, t_res.qvals_pts, t_res.qval, "t-statistic"))
        figs.append(_perm_figure(f_res.argvals, f_res.Fvals, f_res.qvals_pts, f_res.qval, "F-statistic"))

    if "log_precipitation" in sections:
        # --- log precipitation from climate zone and temperature
        precfd = rfda.smooth_basis(day5, prec, smallbasis, inprod=inprod).fd
        logprecmat = np.log10(rfda.eval_fd(day5, precfd))  # log10(eval.fd(day.5, precfd))
        # lnprecfd$fdnames <- "Days", "Station", "log.{10} mm"
        lnprecfd = rfda.with_fdnames(
            rfda.smooth_basis(day5, logprecmat, smallbasis, inprod=inprod).fd, ["Days", "Station", "log.{10} mm"]
        )
        figs.append(rfda.plot_fd(lnprecfd))  # plot(lnprecfd); title("Log Precipitation Functions")
        out["p_precfd"], out["p_logprec_nan"] = rfda.coefs_to_r(precfd), int(np.isnan(logprecmat).sum())
        lnprecfd = _with_zero_curve(lnprecfd)
        p = 6
        xfdlist = [zmat[:, j] for j in range(5)]  # for (j in 1:5) xfdlist[[j]] <- zmat[,j]
        fdparobj = rfda.fdpar(smallbasis, harmaccel, 1e5)  # fdParobj <- fdPar(smallbasis, harmaccelLfd365, 1e5)
        temprfdobj = rfda.smooth_basis(day5, temprmat, fdparobj, inprod=inprod).fd  # smooth.basis(day.5, temprmat, ...)
        figs.append(rfda.plot_fd(temprfdobj))  # plot(temprfdobj)
        temprfdobj = _with_zero_curve(temprfdobj)
        xfdlist.append(temprfdobj)  # xfdlist[[6]] <- temprfdobj (betalist[[6]] is replaced below)
        nbetabasis = 13
        betabasis = rfda.create_fourier_basis(rng, nbetabasis)
        betafd = rfda.fd(np.zeros((nbetabasis, p)), betabasis)  # betafd <- fd(matrix(0,nbetabasis,p), betabasis)
        betafdpar = rfda.fdpar(betafd, harmaccel, 0.0)
        betalist = [betafdpar] * p  # for (j in 1:p) betalist[[j]] <- betafdPar
        fit = rfda.fregress(lnprecfd, xfdlist, betalist, inprod=inprod)  # fRegress(lnprecfd, xfdlist, betalist)
        betaestlist, yhatfdobj = fit.betaestlist, fit.yhatfdobj
        prednames = [*zonenames, "tempres "]
        zlabels6 = [*zlabels, "tempres "]  # R: zlabels[[6]] set beside prednames (docstring)
        fig = Figure(layout="constrained")
        for ax, beta, pname in zip(fig.subplots(2, 3).ravel(), betaestlist, prednames):
            rfda.plot_fd(beta, axes=ax)  # plot(betafdj); title(prednames[j])
            ax.set_title(pname)
        figs.append(fig)
        figs.append(rfda.plot_fd(yhatfdobj))  # plot(yhatfdobj)
        yhatmat = rfda.predict_fd(yhatfdobj, day5)  # predict(yhatfdobj, day.5)
        ymat = rfda.eval_fd(day5, lnprecfd)
        lnprecrmat = ymat[:, :35] - yhatmat[:, :35]
        sigma_e = np.cov(lnprecrmat)  # SigmaE <- var(t(lnprecrmat))
        fig = Figure()
        fig.subplots().contour(sigma_e)  # contour(SigmaE)
        figs.append(fig)
        stderr = rfda.fregress_stderr(fit, y2cmap, sigma_e)  # fRegress.stderr(fRegressList, y2cMap, SigmaE)
        betastderrlist = stderr.betastderrlist
        assert betastderrlist is not None
        figs.append(_bands(day5, betaestlist, betastderrlist, prednames, zlabels6, 2, 3))
        out.update(
            p_lnprecfd=rfda.coefs_to_r(lnprecfd),
            p_temprfd=rfda.coefs_to_r(temprfdobj),
            p_beta=np.column_stack([rfda.coefs_to_r(b)[:, 0] for b in betaestlist]),
            p_yhat=rfda.coefs_to_r(yhatfdobj),
            p_SigmaE=sigma_e,
            p_se=np.column_stack([rfda.coefs_to_r(b)[:, 0] for b in betastderrlist]),
        )

    if "annual_precipitation" in sections:
        # --- log annual precipitation predicted by temperature profile (a scalar response)
        annualprec = np.log10(prec.sum(axis=0))  # log10(apply(CanadianWeather$dailyAv[,,"Precipitation.mm"], 2, sum))
        smallbasis = rfda.create_fourier_basis(rng, 65)
        tempfd = rfda.smooth_basis(day5, temp, smallbasis, inprod=inprod).fd
        # smallbasismat, y2cMap <- solve(crossprod(smallbasismat)) %*% t(smallbasismat): as above; unused below
        constbasis = rfda.create_constant_basis(rng)
        constantfd = rfda.fd(
            np.ones((1, 35)), constbasis
        )  # constantfd <- fd(matrix(1,1,35), create.constant.basis(...))
        xfdlist = [constantfd, tempfd[:35]]  # xfdlist[[1]] <- constantfd; xfdlist[[2]] <- tempfd[1:35]
        betafdpar1 = rfda.fdpar(rfda.fd(np.zeros((1, 1)), constbasis))  # fdPar(fd(0, create.constant.basis(c(0, 365))))
        nbetabasis = 35
        betabasis2 = rfda.create_fourier_basis(rng, nbetabasis)
        betafd2 = rfda.fd(np.zeros((nbetabasis, 1)), betabasis2)  # betafd2 <- fd(matrix(0,nbetabasis,1), betabasis2)
        betalist = [
            betafdpar1,
            rfda.fdpar(betafd2, harmaccel, 10.0),
        ]  # betafdPar2 <- fdPar(betafd2, harmaccelLfd365, 10)
        fit = rfda.fregress(annualprec, xfdlist, betalist, inprod=inprod)  # fRegress(annualprec, xfdlist, betalist)
        out.update(
            s_annualprec=annualprec,
            s1_alpha=rfda.coefs_to_r(fit.betaestlist[0]),  # alphafdPar$fd$coefs
            s1_beta=rfda.coefs_to_r(fit.betaestlist[1]),
            s1_yhat=np.asarray(fit.yhatfdobj).ravel(),
            s1_df=fit.df,
        )
        figs.append(_scalar_figures(day5, fit, annualprec))
        # cross-validated SSE's for a range of smoothing parameters
        loglam = np.arange(5.0, 15.0 + 1e-9, loglam_step)  # loglam <- seq(5,15,0.5)
        sse_cv = np.zeros(loglam.size)  # SSE.CV <- matrix(0,nlam,1)
        for ilam, ll in enumerate(loglam):  # for (ilam in 1:nlam)
            betalisti = [betafdpar1, rfda.fdpar(betafd2, harmaccel, 10.0**ll)]  # betafdPar2$lambda <- lambda
            sse_cv[ilam] = rfda.fregress_cv(annualprec, xfdlist, betalisti, inprod=inprod).SSE_CV
        out.update(s_loglam=loglam, s_SSE_CV=sse_cv)
        fig = Figure()
        ax = fig.subplots()
        ax.plot(loglam, sse_cv, "o-", linewidth=2)  # plot(loglam, SSE.CV, type="b", lwd=2)
        ax.set(xlabel="log smoothing parameter lambda", ylabel="Cross-validation score")
        figs.append(fig)
        # analysis with minimum CV smoothing
        betalist = [betafdpar1, rfda.fdpar(betafd2, harmaccel, 10**12.5)]  # fdPar(betafd2, harmaccelLfd365, 10^12.5)
        fit = rfda.fregress(annualprec, xfdlist, betalist, inprod=inprod)
        annualprechat = np.asarray(fit.yhatfdobj).ravel()
        figs.append(_scalar_figures(day5, fit, annualprec))
        covmat = np.cov(
            np.column_stack([annualprec, annualprechat]), rowvar=False
        )  # var(cbind(annualprec, annualprechat))
        rsqrd = covmat[0, 1] ** 2 / (covmat[0, 0] * covmat[1, 1])
        resid = annualprec - annualprechat
        assert fit.df is not None
        sigma2 = float(np.sum(resid**2) / (35 - fit.df))  # SigmaE <- sum(resid^2)/(35-fRegressList$df)
        sigma_e = sigma2 * np.eye(35)  # SigmaE <- SigmaE*diag(rep(1,35))
        # fRegressStderr(fRegressList, NULL, SigmaE): a scalar response does not use y2cMap (docstring)
        stderr = rfda.fregress_stderr(fit, np.eye(35), sigma_e)
        betastderrlist = stderr.betastderrlist
        assert betastderrlist is not None
        betavec = rfda.eval_fd(day5, fit.betaestlist[1])[:, 0]  # betavec <- eval.fd(day.5, betafd)
        betastderrvec = rfda.eval_fd(day5, betastderrlist[1])[:, 0]  # eval.fd(day.5, betastderrfd)
        fig = Figure()
        ax = fig.subplots()
        ax.plot(day5, np.column_stack([betavec, betavec + 2 * betastderrvec, betavec - 2 * betastderrvec]), linewidth=2)
        ax.axhline(0.0, linestyle="--")  # lines(c(0, 365),c(0,0),lty=2)
        ax.set(xlabel="Day", ylabel="Temperature Reg. Coeff.")
        figs.append(fig)
        out.update(
            s2_alpha=rfda.coefs_to_r(fit.betaestlist[0]),
            s2_beta=rfda.coefs_to_r(fit.betaestlist[1]),
            s2_yhat=annualprechat,
            s2_df=fit.df,
            s2_Rsqrd=rsqrd,
            s2_sigma2=sigma2,
            s2_se1=rfda.coefs_to_r(betastderrlist[0]),
            s2_se2=rfda.coefs_to_r(betastderrlist[1]),
            s2_sevec=betastderrvec,
        )
        f_res2 = rfda.fperm_fd(annualprec, xfdlist, betalist, perms=perms["Fperm2"], inprod=inprod)
        out["F_res2"] = f_res2
        fig = Figure()
        ax = fig.subplots()
        ax.hist(f_res2.Fnull)  # Fperm.fd's plot for a scalar response: the null histogram and the observed F
        ax.axvline(f_res2.Fobs, color="red")
        ax.axvline(f_res2.qval, linestyle="--", color="blue")
        figs.append(fig)

    if "linmod_positive" in sections:
        # --- log precipitation from temperature: the full functional linear model
        smallbasis = rfda.create_fourier_basis(rng, 65)  # smallbasis <- create.fourier.basis(c(0, 365), 65)
        tempfd = rfda.smooth_basis(day5, temp, smallbasis, inprod=inprod).fd
        prectmp = np.where(prec == 0, 0.05, prec)  # prectmp[index,j] <- 0.05 where prectmp[,j] == 0
        logprecmat = np.log10(prectmp)
        lnprecfd = rfda.with_fdnames(
            rfda.smooth_basis(day5, logprecmat, smallbasis, inprod=inprod).fd, ["Days", "Station", "log.{10} mm"]
        )
        figs.append(rfda.plot_fd(lnprecfd))  # plot(lnprecfd); title("Log Precipitation Functions")
        xlambda, ylambda = 1e9, 1e7  # xlambda <- 1e9; ylambda <- 1e7 (xLfdobj, yLfdobj: harmaccelLfd365)
        lbasis = rfda.create_fourier_basis(rng, linmod_nbasis)  # daytempfd's and lnprecfd's bases at 65 (docstring)
        bifdpar = rfda.bifdpar(
            rfda.Bifd(np.zeros((linmod_nbasis, linmod_nbasis)), lbasis, lbasis), harmaccel, harmaccel, xlambda, ylambda
        )
        lm = rfda.linmod(daytempfd, lnprecfd, [rfda.fdpar(lnprecfd.basis), bifdpar], inprod=inprod)
        afd, bfd = lm.beta0estfd, lm.beta1estbifd  # linmodstr$beta0estfd, linmodstr$beta1estbifd
        figs.append(rfda.plot_fd(afd, xlab="Day", ylab="Intercept function"))  # plot(afd, ...)
        bfdmat = rfda.eval_bifd(weeks, weeks, bfd)  # bfdmat <- eval.bifd(weeks, weeks, bfd)
        fig = Figure()
        ax3 = fig.add_subplot(projection="3d")
        sw, tw = np.meshgrid(weeks, weeks, indexing="ij")
        ax3.plot_surface(sw, tw, bfdmat)  # persp(weeks, weeks, bfdmat, xlab="Day(t)", ylab="Day(s)")
        figs.append(fig)
        lnprechatfd = lm.yhatfdobj  # lnprechatfd <- linmodstr$yhatfd
        lnprechat0 = rfda.eval_fd(weeks, rfda.mean_fd(lnprecfd))[:, 0]  # eval.fd(weeks, mean.fd(lnprecfd))
        lnprecmat = rfda.eval_fd(weeks, lnprecfd)
        lnprechatmat = rfda.eval_fd(weeks, lnprechatfd)
        plotrange = (lnprecmat.min(), lnprecmat.max())
        # R's loop over the 35 stations, vectorised: SSE, SSY and RSQ per station
        sse = ((lnprecmat - lnprechatmat) ** 2).sum(axis=0)
        ssy = ((lnprecmat - lnprechat0[:, None]) ** 2).sum(axis=0)
        rsq = (ssy - sse) / ssy
        for i in range(35):
            fig = Figure()
            ax = fig.subplots()
            ax.plot(weeks, lnprecmat[:, i], linestyle="-.")  # plot(weeks, lnprecmat[,i], type="l", lty=4, ...)
            ax.plot(weeks, lnprechatmat[:, i])  # lines(weeks, lnprechatmat[,i])
            ax.set(ylim=plotrange, xlabel="Day", ylabel="Log Precipitation", title=f"{place[i]}  R^2 = {rsq[i]:.3f}")
            figs.append(fig)
        out.update(
            l_lnprecfd=rfda.coefs_to_r(lnprecfd),
            l_alpha=rfda.coefs_to_r(afd),
            l_beta=bfd.coefs,
            l_yhat=rfda.coefs_to_r(lnprechatfd),
            l_bfdmat=bfdmat,
            l_RSQ=rsq,
        )

        # --- smooth Vancouver's precipitation with a positive function
        van = place.index("Vancouver")  # index <- (1:35)[CanadianWeather$place == "Vancouver"]
        vanprec = prec[:, van]
        dayfdpar = rfda.fdpar(smallbasis, harmaccel, 1e4)  # fdParobj <- fdPar(smallbasis, harmaccelLfd365, 1e4)
        vanprecfd = rfda.smooth_basis(day5, vanprec, dayfdpar, inprod=inprod).fd
        figs.append(rfda.plotfit_fd(vanprec, day5, vanprecfd, titles=[place[van]]).figure)
        wfd1 = rfda.smooth_pos(day5, vanprec, dayfdpar, dbglev=0, inprod=inprod).wfd  # smooth.pos(...)$Wfdobj
        vanprecvec = rfda.eval_fd(day5, vanprecfd)[:, 0]
        vanprecposvec = rfda.eval_posfd(day5, wfd1)[:, 0]  # eval.posfd(day.5, Wfd1)
        figs.append(
            _points_lines(day5, vanprec, (vanprecposvec, vanprecvec), ("Positive smooth", "Unrestricted smooth"))
        )
        vanprecres = vanprec - vanprecposvec
        dayfdpar = rfda.fdpar(smallbasis, harmaccel, 1e3)  # lambda <- 1e3
        wfd = rfda.smooth_pos(day5, vanprecres**2, dayfdpar, dbglev=0, inprod=inprod).wfd
        vanprecvarhat = rfda.eval_posfd(day5, wfd)[:, 0]  # VanPrecvarhat <- eval.posfd(day.5, Wfd)
        figs.append(_points_lines(day5, vanprecres**2, (vanprecvarhat,), ("variance",)))
        wtvec = 1 / vanprecvarhat  # wtvec <- 1/VanPrecvarhat
        wfd2 = rfda.smooth_pos(day5, vanprec, dayfdpar, wtvec, dbglev=0, inprod=inprod).wfd
        vanprecposvec2 = rfda.eval_posfd(day5, wfd2)[:, 0]
        figs.append(_points_lines(day5, vanprec, (vanprecposvec2, vanprecposvec), ("Weighted", "Unweighted")))
        out.update(
            v_fd=rfda.coefs_to_r(vanprecfd),
            v_W1=rfda.coefs_to_r(wfd1),
            v_pos=vanprecposvec,
            v_W=rfda.coefs_to_r(wfd),
            v_var=vanprecvarhat,
            v_W2=rfda.coefs_to_r(wfd2),
            v_pos2=vanprecposvec2,
        )
        # the demo's last blocks: daytempfd again (the set-up line's fit) with three plotfit.fd, then the
        # Vancouver smooths again, all three at lambda 1000
        for idx in ([0], [1, 34], [1, 34]):
            figs.append(rfda.plotfit_fd(temp, day5, daytempfd, index=idx, titles=place).figure)
        dayfdpar = rfda.fdpar(smallbasis, harmaccel, 1000.0)
        wfd1 = rfda.smooth_pos(day5, vanprec, dayfdpar, dbglev=0, inprod=inprod).wfd
        vanprecres = vanprec - rfda.eval_posfd(day5, wfd1)[:, 0]
        wfd = rfda.smooth_pos(day5, vanprecres**2, dayfdpar, dbglev=0, inprod=inprod).wfd
        vanprecvarhat = rfda.eval_posfd(day5, wfd)[:, 0]
        wtvec = 1 / vanprecvarhat  # wtcheck(length(VanPrecvarhat), 1/VanPrecvarhat)$wtvec
        wfd2 = rfda.smooth_pos(day5, vanprec, dayfdpar, wtvec, dbglev=0, inprod=inprod).wfd
        out.update(
            e_W1=rfda.coefs_to_r(wfd1), e_W=rfda.coefs_to_r(wfd), e_W2=rfda.coefs_to_r(wfd2), e_var=vanprecvarhat
        )

    out["figures"] = figs
    return out


def _bands(
    t: np.ndarray, betas: list[FDataBasis], ses: list[FDataBasis], names: list[str], labels: list[str], nr: int, nc: int
) -> Figure:
    """R's loop ``matplot(day.5, cbind(betaj, betaj+2*betastderrj, betaj-2*betastderrj), lty=c(1,4,4))``."""
    fig = Figure(layout="constrained")
    for ax, beta, se, name, lab in zip(fig.subplots(nr, nc).ravel(), betas, ses, names, labels):
        b, s = rfda.eval_fd(t, beta)[:, 0], rfda.eval_fd(t, se)[:, 0]
        ax.plot(t, b)
        ax.plot(t, np.column_stack([b + 2 * s, b - 2 * s]), linestyle="-.")
        ax.set(xlabel="Day", ylabel="Reg. Coeff.", title=f"{name}\n{lab}")
    return fig


def _perm_figure(t: Any, obs: np.ndarray, qpts: np.ndarray, q: float, name: str) -> Figure:
    """tperm.fd's and Fperm.fd's plot: the observed statistic, pointwise and maximum null quantiles."""
    fig = Figure()
    ax = fig.subplots()
    ax.plot(t, obs, color="red", linewidth=2, label=f"Observed {name}")
    ax.plot(t, qpts, color="blue", linestyle="--", label="pointwise 0.05 critical value")
    ax.axhline(q, color="blue", linestyle=":", label="maximum 0.05 critical value")
    ax.legend()
    return fig


def _scalar_figures(t: np.ndarray, fit: Any, y: np.ndarray) -> Figure:
    """``plot(betafd)`` and ``plot(annualprechat, annualprec); lines(annualprechat, annualprechat)``."""
    fig = Figure(layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    rfda.plot_fd(fit.betaestlist[1], axes=ax1)
    ax1.set_title("Regression coefficient for temperature")
    yhat = np.asarray(fit.yhatfdobj).ravel()
    ax2.plot(yhat, y, "o")
    ax2.plot(np.sort(yhat), np.sort(yhat), linestyle="-.")
    return fig


def _points_lines(t: np.ndarray, y: np.ndarray, curves: tuple[np.ndarray, ...], labels: tuple[str, ...]) -> Figure:
    fig = Figure()
    ax = fig.subplots()
    ax.plot(t, y, "o", markersize=2)
    for c, lab in zip(curves, labels):
        ax.plot(t, c, linewidth=2, label=lab)
    ax.legend()
    return fig


if __name__ == "__main__":
    # the demo's settings: 200 permutations, 21 lambdas, linmod on 65 x 65 Fourier functions (minutes)
    dat = load_data()
    n_t = sum(z in ("Atlantic", "Pacific") for z in dat["region"])  # tperm.fd permutes both zones' stations
    res = run(dat, {"tperm": r_perms(1, 200, n_t), "Fperm": r_perms(2, 200, 36), "Fperm2": r_perms(3, 200, 35)})
    print(f"Atlantic vs Pacific: Tobs {res['t_res'].Tobs:.3f}, p = {res['t_res'].pval:.3f}")
    print(f"zone F test: Fobs {res['F_res'].Fobs:.3f}, p = {res['F_res'].pval:.3f}")
    print(
        f"annual precipitation: R^2 {res['s2_Rsqrd']:.4f}, CV minimum at log10 lambda {res['s_loglam'][np.argmin(res['s_SSE_CV'])]}"
    )
    print(f"{len(res['figures'])} figures drawn")
