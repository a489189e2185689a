"""fda 6.3.0 ``demo/gait.R`` in Python: hip and knee angles of 39 children, smoothing by GCV,
variance and correlation surfaces, f-PCA with varimax, CCA, periodic registration and the
concurrent regression of knee on hip angle (and of their accelerations).

Line for line; R's lines are quoted in the comments. R 6.3.0 cannot run its own demo to the end:

* ``gaittime <- as.matrix((0:19)+0.5)`` makes the time points a 20 x 1 matrix, and
  ``eval.bifd(gaittime, gaittime, ...)`` stops ("First argument is not a vector."); the port's
  time points are the same 20 numbers as a vector (:data:`R_REPLACE` has R run that).
* ``plotreg.fd`` is not in fda 6.3.0 ("could not find function"); the port draws
  :func:`mocapfda.rfda.plotreg_fd`, R runs nothing there.
* ``mean(kneefd)``, ``deriv(kneefd, 2)``: fda 6.3.0 exports ``mean.fd`` and ``deriv.fd`` but does
  not register them as S3 methods, so ``mean(kneefd)`` is ``NA`` (and the next line stops with
  "$ operator is invalid for atomic vectors") and ``deriv(kneefd, 2)`` is ``deriv.default``'s
  "invalid variable names"; R runs ``mean.fd`` / ``deriv.fd`` instead, as the port does.

One difference: ``register.fd(D2gaitmeanfd, D2gaitfd[1:5,], ...)`` is given both angles'
accelerations, but R 6.3.0 fits the warps to the first variable (the hip) only: its criterion
``regfngrad`` takes the number of variables from ``dim(y0fine)``, a points x variables matrix, so
``nvar`` is 1 (measured: the shifts and W coefficients of that call and of ``register.fd`` on the hip
curves alone, ``D2gaitfd$coefs[,1:5,1]``, differ by 0.0). :func:`mocapfda.rfda.register_fd` registers
one variable (R's several-variable path is not ported), so the port registers the hip acceleration,
which gives R's warps; it does not warp the knee curves (R's ``regfd[,,2]``).

``plotfit.fd`` draws one figure per curve in R (39 x 2 here); the port draws them on one
:class:`~mocapfda.rfda.PlotfitFd` each. The per-case loops ``for (i in 1:ncurve)`` draw
``cases`` figures (all 39 by default).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# R's original with these literal substitutions runs to its end (see the module docstring)
R_REPLACE = {
    "gaittime  <- as.matrix((0:19)+0.5)": "gaittime  <- (0:19)+0.5",
    "plotreg.fd(gaitreglist)": "",
    "mean(kneefd)": "mean.fd(kneefd)",
    "deriv(kneefd, 2)": "deriv.fd(kneefd, 2)",
    "deriv(hipfd, 2)": "deriv.fd(hipfd, 2)",
    "mean(D2kneefd)": "mean.fd(D2kneefd)",
}

R_RESULTS = {
    "gaitSmoothStats": "unname(gaitSmoothStats)",
    "gaitfd": "gaitfd$coefs",
    "gaitvararray": "gaitvararray",
    "gaitCorArray": "gaitCorArray",
    "harmonics": "gaitpca.fd$harmonics$coefs",
    "values": "gaitpca.fd$values",
    "varprop": "gaitpca.fd$varprop",
    "scores": "gaitpca.fd$scores",
    "hippropvar2": "hippropvar2",
    "ccacorr": "ccafd$ccacorr",
    "ccawtfd1": "ccafd$ccawtfd1$coefs",
    "ccawtfd2": "ccafd$ccawtfd2$coefs",
    # R's registration of both angles is the hip angle's alone (module docstring): the port's hip warps
    "shift": "gaitreglist$shift",
    "Wfd": "gaitreglist$Wfd$coefs",
    "regfd": "gaitreglist$regfd$coefs[, , 1]",
    "alphafd": "alphafd$coefs",
    "hipbetafd": "hipbetafd$coefs",
    "Rsqr": "Rsqr",
    "D2alphafd": "D2alphafd$coefs",
    "D2hipbetafd": "D2hipbetafd$coefs",
    "D2Rsqr": "D2Rsqr",
}


def load_data() -> dict[str, Any]:
    """``gait`` (20 x 39 x 2: hip, knee) from R's fda."""
    from . import r_data

    return {"gait": np.asarray(r_data("gait"), dtype=float)}


def _variable(fdobj: Any, basis: Any, j: int) -> Any:
    """R's ``fdobj[, j]``: one variable of a multivariate fd."""
    return rfda.fd(rfda.coefs_to_r(fdobj)[:, :, j], basis)


def run(data: dict[str, Any], cases: int | None = None, inprod: str = "r") -> dict[str, Any]:
    """The whole demo; ``cases`` limits the two per-case plot loops (R: all 39)."""
    from matplotlib.figure import Figure

    gait = data["gait"]
    figures: list[Any] = []
    gaittime = np.arange(20) + 0.5  # gaittime <- as.matrix((0:19)+0.5)
    gaitrange = (0.0, 20.0)  # gaitrange <- c(0,20)
    _ranges = np.stack([gait.min(axis=(0, 1)), gait.max(axis=(0, 1))])  # apply(gait, 3, range)
    # harmaccelLfd <- vec2Lfd(c(0, (2*pi/20)^2, 0), rangeval=gaitrange)
    harmaccel = rfda.vec2lfd([0.0, (2 * np.pi / 20) ** 2, 0.0], gaitrange)
    gaitbasis = rfda.create_fourier_basis(gaitrange, nbasis=21)  # create.fourier.basis(gaitrange, nbasis=21)
    gaitloglam = np.arange(-4, 0.0001, 0.25)  # gaitLoglam <- seq(-4,0,0.25)
    nglam = gaitloglam.size  # nglam <- length(gaitLoglam)
    stats = np.full((nglam, 3), np.nan)  # gaitSmoothStats <- array(NA, dim=c(nglam, 3), ...)
    stats[:, 0] = gaitloglam  # gaitSmoothStats[, 1] <- gaitLoglam
    for ilam in range(nglam):  # for (ilam in 1:nglam)
        smooth = rfda.smooth_basis_par(
            gaittime, gait, gaitbasis, lfd=harmaccel, lambda_=10 ** gaitloglam[ilam], inprod=inprod
        )
        stats[ilam, 1] = smooth.df  # gaitSmoothStats[ilam, "df"] <- gaitSmooth$df
        stats[ilam, 2] = np.sum(smooth.gcv)  # gaitSmoothStats[ilam, "gcv"] <- sum(gaitSmooth$gcv)
    fig = Figure()  # plot(gaitSmoothStats[, 1], gaitSmoothStats[, 3])
    fig.subplots().plot(stats[:, 0], stats[:, 2], "o")
    figures.append(fig)
    fig = Figure(layout="constrained")  # op <- par(mfrow=c(2,1))
    ax = fig.subplots(2, 1)
    ax[0].semilogy(gaitloglam, stats[:, 2], "o-")  # plot(..., "gcv", type="b", log="y")
    ax[0].set(xlabel="Log_10 lambda", ylabel="GCV Criterion", title="Gait Smoothing")
    ax[1].plot(gaitloglam, stats[:, 1], "o-")  # plot(..., "df", type="b")
    ax[1].set(xlabel="Log_10 lambda", ylabel="Degrees of freedom", title="Gait Smoothing")
    figures.append(fig)
    # gaitfd <- smooth.basisPar(gaittime, gait, gaitbasis, Lfdobj=harmaccelLfd, lambda=1e-2)$fd
    gaitfd = rfda.smooth_basis_par(gaittime, gait, gaitbasis, lfd=harmaccel, lambda_=1e-2, inprod=inprod).fd
    # names(gaitfd$fdnames) <- c("Normalized time", "Child", "Angle"); gaitfd$fdnames[[3]] <- c("Hip", "Knee")
    gaitfd = rfda.with_fdnames(gaitfd, ["Normalized time", "Child", ["Hip", "Knee"]])
    figures.append(rfda.plot_fd(gaitfd))  # plot(gaitfd, cex=1.2)
    figures.append(rfda.plotfit_fd(gait, gaittime, gaitfd).figure)  # plotfit.fd(gait, gaittime, gaitfd)
    # plotfit.fd(gait, gaittime, gaitfd, residual=TRUE, sort=TRUE, cex=1.2)
    figures.append(rfda.plotfit_fd(gait, gaittime, gaitfd, residual=True, sortwrd=True).figure)
    figures.append(rfda.plot_fd(gaitfd, 1))  # plot(gaitfd, Lfdobj=1)
    gaitmeanfd = rfda.mean_fd(gaitfd)  # gaitmeanfd <- mean.fd(gaitfd)
    for lfd in (0, 1, 2):  # plot(gaitmeanfd, Lfdobj=0/1/2)
        figures.append(rfda.plot_fd(gaitmeanfd, lfd))
    gaitvarbifd = rfda.var_fd(gaitfd)  # gaitvarbifd <- var.fd(gaitfd)
    gaitvararray = rfda.eval_bifd(gaittime, gaittime, gaitvarbifd)  # eval.bifd(gaittime, gaittime, gaitvarbifd)
    gaitcorarray = rfda.cor_fd(gaittime, gaitfd)  # gaitCorArray <- cor.fd(gaittime, gaitfd)
    _quantiles = np.quantile(gaitcorarray, [0, 0.25, 0.5, 0.75, 1])  # quantile(gaitCorArray)
    # filled.contour / persp / contour of [,,1,k], k = 1..3, titled as R titles them
    for surface, kind in ((gaitvararray, "contourf"), (gaitvararray, "surface"), (gaitcorarray, "contour")):
        for k, title in enumerate(("Knee - Knee", "Knee - Hip", "Hip - Hip")):
            fig = Figure()
            if kind == "surface":
                ax3 = fig.add_subplot(projection="3d")
                s, t = np.meshgrid(gaittime, gaittime, indexing="ij")
                ax3.plot_surface(s, t, surface[:, :, 0, k])
                ax3.set_title(title)
            else:
                ax2 = fig.subplots()
                getattr(ax2, kind)(gaittime, gaittime, surface[:, :, 0, k].T)
                ax2.set_title(title)
            figures.append(fig)
    gaitfdpar = rfda.fdpar(gaitbasis, harmaccel, 1e-2)  # gaitfdPar <- fdPar(gaitbasis, harmaccelLfd, lambda=1e-2)
    gaitpca = rfda.pca_fd(gaitfd, nharm=4, harmfdpar=gaitfdpar, inprod=inprod)  # pca.fd(gaitfd, nharm=4, gaitfdPar)
    gaitpca = rfda.varmx_pca_fd(gaitpca)  # gaitpca.fd <- varmx.pca.fd(gaitpca.fd)
    figures.append(rfda.plot_pca_fd(gaitpca, cycle=True))  # plot.pca.fd(gaitpca.fd, cycle=TRUE)
    gaitharmmat = rfda.eval_fd(gaittime, gaitpca.harmonics)  # gaitharmmat = eval.fd(gaittime, gaitpca.fd$harmonics)
    hipharmmat = gaitharmmat[:, :, 0]  # hipharmmat  = gaitharmmat[,,1]
    kneeharmmat = gaitharmmat[:, :, 1]  # kneeharmmat = gaitharmmat[,,2]
    hipharml2 = np.mean(hipharmmat**2, axis=0)  # hipharmL2 = apply(hipharmmat^2,2,mean)
    kneeharml2 = np.mean(kneeharmmat**2, axis=0)  # kneeharmL2 = apply(kneeharmmat^2,2,mean)
    hippropvar2 = hipharml2 / (hipharml2 + kneeharml2)  # hippropvar2 = hipharmL2/(hipharmL2+kneeharmL2)
    kneepropvar2 = 1 - hippropvar2  # kneepropvar2 = 1-hippropvar2
    _percentages = np.round(100 * np.column_stack([hippropvar2, kneepropvar2]), 1)  # print(round(100*cbind(...),1))
    hipfd = _variable(gaitfd, gaitbasis, 0)  # hipfd  <- gaitfd[,1]
    kneefd = _variable(gaitfd, gaitbasis, 1)  # kneefd <- gaitfd[,2]
    hipfdpar = rfda.fdpar(hipfd, harmaccel, 1e2)  # hipfdPar  <- fdPar(hipfd,  harmaccelLfd, 1e2)
    kneefdpar = rfda.fdpar(kneefd, harmaccel, 1e2)  # kneefdPar <- fdPar(kneefd, harmaccelLfd, 1e2)
    ccafd = rfda.cca_fd(hipfd, kneefd, 3, hipfdpar, kneefdpar, inprod=inprod)  # cca.fd(hipfd, kneefd, ncan=3, ...)
    figures.append(rfda.plot_cca_fd(ccafd))  # plot.cca.fd(ccafd, cex=1.2)
    _corr = np.round(ccafd.ccacorr[:6], 3)  # round(ccafd$ccacorr[1:6],3)
    fig = Figure()  # plot(1:6, ccafd$ccacorr[1:6], type="b")
    fig.subplots().plot(np.arange(1, 7), ccafd.ccacorr[:6], "o-")
    figures.append(fig)
    d2gaitfd = rfda.deriv_fd(gaitfd, 2)  # D2gaitfd <- deriv.fd(gaitfd,2)
    d2gaitfd = rfda.with_fdnames(d2gaitfd, ["Normalized time", "Child", ["Hip", "Knee"]])
    d2gaitmeanfd = rfda.mean_fd(d2gaitfd)  # D2gaitmeanfd <- mean.fd(D2gaitfd)
    nwbasis = 7  # nwbasis <- 7
    wbasis = rfda.create_bspline_basis(gaitrange, nwbasis, 3)  # wbasis <- create.bspline.basis(gaitrange,nwbasis,3)
    warpfd = rfda.fd(np.zeros((nwbasis, 5)), wbasis)  # Warpfd <- fd(matrix(0,nwbasis,5),wbasis)
    warpfdpar = rfda.fdpar(warpfd)  # WarpfdPar <- fdPar(Warpfd)
    # gaitreglist <- register.fd(D2gaitmeanfd, D2gaitfd[1:5,], WarpfdPar, periodic=TRUE): both angles in R;
    # register_fd registers one variable, so the port registers the hip angle (module docstring)
    gaitreglist = rfda.register_fd(
        _variable(d2gaitmeanfd, gaitbasis, 0),
        _variable(d2gaitfd, gaitbasis, 0)[:5],
        warpfdpar,
        periodic=True,
        inprod=inprod,
    )
    figures.append(rfda.plotreg_fd(gaitreglist))  # plotreg.fd(gaitreglist)
    _shift = np.round(gaitreglist.shift, 1)  # print(round(gaitreglist$shift,1))
    fig = Figure()  # hist(gaitreglist$shift,xlab="Normalized time")
    fig.subplots().hist(gaitreglist.shift)
    figures.append(fig)
    ncurve = rfda.coefs_to_r(kneefd).shape[1]  # ncurve <- dim(kneefd$coefs)[2]
    kneemeanfd = rfda.mean_fd(kneefd)  # kneemeanfd <- mean(kneefd)
    betafdpar = rfda.fdpar(gaitbasis, harmaccel)  # betafdPar <- fdPar(gaitbasis, harmaccelLfd)
    betalist = [betafdpar, betafdpar]  # betalist  <- list(betafdPar,betafdPar)
    conbasis = rfda.create_constant_basis((0.0, 20.0))  # conbasis <- create.constant.basis(c(0,20))
    constfd = rfda.fd(np.ones((1, ncurve)), conbasis)  # constfd  <- fd(matrix(1,1,ncurve), conbasis)
    gaitfine = np.linspace(0, 20, 101)  # gaitfine <- seq(0,20,len=101)
    out: dict[str, Any] = {}
    for prefix, yfd, xfd, ylim in (("", kneefd, hipfd, (0, 80)), ("D2", None, None, (-20, 20))):
        if prefix == "D2":
            yfd = rfda.deriv_fd(kneefd, 2)  # D2kneefd <- deriv(kneefd, 2)
            xfd = rfda.deriv_fd(hipfd, 2)  # D2hipfd <- deriv(hipfd, 2)
        meanfd = kneemeanfd if prefix == "" else rfda.mean_fd(yfd)  # D2kneemeanfd <- mean(D2kneefd)
        xfdlist = [constfd, xfd]  # xfdlist <- list(constfd, hipfd)
        fregressout = rfda.fregress(yfd, xfdlist, betalist, inprod=inprod)  # fRegress(kneefd, xfdlist, betalist)
        kneehatfd = fregressout.yhatfdobj  # kneehatfd <- fRegressout$yhatfd
        alphafd, hipbetafd = fregressout.betaestlist  # alphafd <- betaestlist[[1]]$fd; hipbetafd <- ...[[2]]$fd
        fig = Figure(layout="constrained")  # op <- par(mfrow=c(2,1), ask=FALSE)
        ax = fig.subplots(2, 1)
        rfda.plot_fd(alphafd, ylab=f"{prefix}Intercept", axes=ax[0])  # plot(alphafd, ylab="Intercept")
        rfda.plot_fd(hipbetafd, ylab=f"{prefix}Hip coefficient", axes=ax[1])
        figures.append(fig)
        kneemat = rfda.eval_fd(gaitfine, yfd)  # kneemat <- eval.fd(gaitfine, kneefd)
        kneehatmat = rfda.predict_fd(kneehatfd, gaitfine)  # kneehatmat <- predict(kneehatfd, gaitfine)
        kneemeanvec = rfda.eval_fd(gaitfine, meanfd).ravel()  # as.vector(eval.fd(gaitfine, kneemeanfd))
        sse0 = np.sum((kneemat - kneemeanvec[:, None]) ** 2, axis=1)  # apply((kneemat - outer(...))^2, 1, sum)
        sse1 = np.sum((kneemat - kneehatmat) ** 2, axis=1)  # SSE1 <- apply((kneemat - kneehatmat)^2, 1, sum)
        rsqr = (sse0 - sse1) / sse0  # Rsqr <- (SSE0-SSE1)/SSE0
        fig = Figure()  # plot(gaitfine, Rsqr, type="l", ylim=c(0,0.4))
        axr = fig.subplots()
        axr.plot(gaitfine, rsqr)
        axr.set_ylim(0, 0.4 if prefix == "" else 0.5)
        figures.append(fig)
        for i in range(ncurve if cases is None else cases):  # for (i in 1:ncurve)
            fig = Figure()
            axc = fig.subplots()
            axc.plot(gaitfine, kneemat[:, i], "-", color="C0")  # plot(gaitfine, kneemat[,i], ...)
            axc.plot(gaitfine, kneemeanvec, "--", color="C3")  # lines(gaitfine, kneemeanvec, lty=2, col=2)
            axc.plot(gaitfine, kneehatmat[:, i], ":", color="C0")  # lines(gaitfine, kneehatmat[,i], lty=3, col=4)
            if prefix == "D2":
                axc.axhline(0, linestyle="--", color="C3")  # lines(c(0,20), c(0,0), lty=2, col=2)
            axc.set_ylim(*ylim)
            axc.set_title(f"Case {i + 1}")  # title(paste("Case",i))
            figures.append(fig)
        out[f"{prefix}alphafd"] = rfda.coefs_to_r(alphafd)
        out[f"{prefix}hipbetafd"] = rfda.coefs_to_r(hipbetafd)
        out[f"{prefix}Rsqr"] = rsqr
    out.update(
        gaitSmoothStats=stats,
        gaitfd=rfda.coefs_to_r(gaitfd),
        gaitvararray=gaitvararray,
        gaitCorArray=gaitcorarray,
        harmonics=rfda.coefs_to_r(gaitpca.harmonics),
        values=gaitpca.values,
        varprop=gaitpca.varprop,
        scores=gaitpca.scores,
        hippropvar2=hippropvar2,
        ccacorr=ccafd.ccacorr,
        ccawtfd1=rfda.coefs_to_r(ccafd.ccawtfd1),
        ccawtfd2=rfda.coefs_to_r(ccafd.ccawtfd2),
        shift=gaitreglist.shift,
        regfd=rfda.coefs_to_r(gaitreglist.regfd),
        Wfd=rfda.coefs_to_r(gaitreglist.Wfd),
        figures=figures,
    )
    return out
