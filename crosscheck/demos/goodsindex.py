"""fda 6.3.0 ``demo/goodsindex.R`` in Python: the US nondurable goods index 1919-2000, its log10
smoothed on 976 B-splines, the seasonal trend, and the phase-plane plot of 1964.

Line for line; R's lines are quoted in the comments; R runs its own demo to the end.
``lsfit(durtime, lognondur)$residuals`` is the least-squares straight line's residuals
(numpy ``lstsq``: a two-column design, no library of its own needed).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

R_RESULTS = {
    "lognondurhat": "lognondurhat",
    "lognondursmthvec": "lognondursmthvec",
    "seasonfit": "seasonfit",
    "longtermfit": "longtermfit$coefs",
    "D1f": "D1f",
    "D2f": "D2f",
    "D1c": "D1c",
    "D2c": "D2c",
}


def load_data() -> dict[str, Any]:
    """``nondurables`` (the monthly index, 1919-2000) from R's fda."""
    from . import r_data

    return {"nondurables": np.asarray(r_data("as.numeric(nondurables)"), dtype=float)}


def run(data: dict[str, Any], inprod: str = "r") -> dict[str, Any]:
    from matplotlib.figure import Figure

    nondurables = data["nondurables"]
    figures: list[Any] = []

    def panel(xlabel: str, ylabel: str, xlim: Any = None, ylim: Any = None) -> Any:
        fig = Figure()
        ax = fig.subplots()
        ax.set(xlabel=xlabel, ylabel=ylabel)
        if xlim is not None:
            ax.set_xlim(*xlim)
        if ylim is not None:
            ax.set_ylim(*ylim)
        figures.append(fig)
        return ax

    ndur = 12  # ndur <- 12
    # durtime <- rep((0:(ndur-1))/12,81) + rep(1919:1999,1,each=ndur)
    durtime = np.tile(np.arange(ndur) / 12, 81) + np.repeat(np.arange(1919, 2000), ndur)
    goodsrange = (1919.0, 2000.0)  # goodsrange <- c(1919,2000)
    monthlabs = ["j", "f", "m", "A", "M", "J", "J", "A", "S", "O", "N", "D"]  # monthlabs <- c(...)
    lognondur = np.log10(nondurables[:972])  # lognondur <- log10(nondurables[1:972])
    # lognondurhat <- lognondur - lsfit(durtime, lognondur)$residuals
    design = np.column_stack([np.ones_like(durtime), durtime])
    coef = np.linalg.lstsq(design, lognondur, rcond=None)[0]
    lognondurhat = lognondur - (lognondur - design @ coef)
    ax = panel("Year", "Nondurable Goods Index", goodsrange, (0, 120))  # plot(durtime, nondurables[1:972], ...)
    ax.plot(durtime, nondurables[:972])
    ax = panel("Year", "Log10 Nondurable Goods Index", goodsrange, (0.7, 2.2))  # plot(durtime, lognondur, ...)
    ax.plot(durtime, lognondur)
    ax.plot(durtime, lognondurhat, ":")  # lines(durtime, lognondurhat, lty=3)
    lambda_ = 10 ** (-11)  # lambda     <- 10^(-11)
    _wtvec = np.ones(ndur)  # wtvec      <- rep(1,ndur) (not used by the demo)
    goodsbasis = rfda.create_bspline_basis(goodsrange, 81 * ndur + 4, 6)  # create.bspline.basis(goodsrange,81*ndur+4,6)
    goodsfdpar = rfda.fdpar(goodsbasis, 4, lambda_)  # goodsfdPar <- fdPar(goodsbasis, 4, lambda)
    # lognondursmthfd <- smooth.basis(durtime, lognondur, goodsfdPar)$fd
    lognondursmthfd = rfda.smooth_basis(durtime, lognondur, goodsfdpar, inprod=inprod).fd
    durfine = 1919 + np.arange(3241) * 0.025  # durfine <- seq(1919,2000,0.025): from + (0:n)*by, as R
    lognondursmthvec = rfda.eval_fd(durfine, lognondursmthfd)  # eval.fd(durfine, lognondursmthfd)
    index = (durtime >= 1964) & (durtime <= 1967)  # index <- durtime >= 1964 & durtime <= 1967
    ax = panel("Year", "Log10 NGI", (1964, 1967), (1.61, 1.73))  # plot(durtime[index], lognondur[index], ...)
    ax.plot(durtime[index], lognondur[index], "o")
    index = (durfine >= 1964) & (durfine <= 1967)  # index <- durfine >= 1964 & durfine <= 1967
    ax.plot(durfine[index], lognondursmthvec[index, 0])  # lines(durfine[index], lognondursmthvec[index], lwd=2)
    ax.axvline(1965, linestyle="--")  # lines(c(1965,1965),c(1.61,1.73),lty=2)
    ax.axvline(1966, linestyle="--")  # lines(c(1966,1966),c(1.61,1.73),lty=2)
    longtermbasis = rfda.create_bspline_basis(goodsrange, 83)  # longtermbasis <- create.bspline.basis(goodsrange, 83)
    # longtermfit <- smooth.basis(durtime, lognondur, longtermbasis)$fd
    longtermfit = rfda.smooth_basis(durtime, lognondur, longtermbasis, inprod=inprod).fd
    seasonfit = lognondur - rfda.eval_fd(durtime, longtermfit)[:, 0]  # lognondur - eval.fd(durtime, longtermfit)
    ax = panel("Year", "Seasonal Trend", goodsrange, (-0.08, 0.08))  # plot(durtime, seasonfit, type="l", ...)
    ax.plot(durtime, seasonfit)
    ax.axhline(0, linestyle="--")  # lines(goodsrange, c(0,0), lty=2)
    tval = np.linspace(0, 1, 101)  # tval <- seq(0,1,0.01)
    xval = np.sin(2 * np.pi * tval)  # xval <- sin(2*pi*tval)
    ax = panel("Time", "Horizontal Position")  # plot(tval, xval, type="l", ...)
    ax.plot(tval, xval)
    ax.axhline(0, linestyle="--")  # lines(c(0,1), c(0,0), lty=2)
    dxval = (2 * np.pi) * np.cos(2 * np.pi * tval)  # Dxval  <-  (2*pi)*cos(2*pi*tval)
    d2xval = -((2 * np.pi) ** 2) * np.sin(2 * np.pi * tval)  # D2xval <- -(2*pi)^2*sin(2*pi*tval)
    ax = panel("Velocity", "Acceleration")  # plot(Dxval, D2xval, type="l", ...)
    ax.plot(dxval, d2xval)
    ax.axhline(0, linestyle="--")  # lines(c(-2*pi,2*pi), c(0,0), lty=2)
    ax.axvline(0, linestyle="--")  # lines(c(0,0), c(-(2*pi)^2,(2*pi)^2), lty=2)
    nyr = 1  # nyr       <-  1
    startyr = 64  # startyr   <- 64
    yearindex = startyr + 1900 - 1919  # yearindex <- startyr + 1900 - 1919
    index_i = np.arange(1, nyr * 12 + 2) + yearindex * 12 - 1  # index <- (1:(nyr*12+1)) + yearindex*12 (0-based)
    durrange = (durtime[index_i].min(), durtime[index_i].max())  # durrange <- c(min(...), max(...))
    durfine = np.linspace(durrange[0], durrange[1], 401)  # durfine  <- seq(durrange[1],durrange[2],len=401)
    durcrse = np.linspace(durrange[0], durrange[1], nyr * 12 + 1)  # durcrse <- seq(..., len=nyr*12+1)
    d1f = rfda.eval_fd(durfine, lognondursmthfd, 1)  # D1f <- eval.fd(durfine, lognondursmthfd, 1)
    d2f = rfda.eval_fd(durfine, lognondursmthfd, 2)  # D2f <- eval.fd(durfine, lognondursmthfd, 2)
    d1c = rfda.eval_fd(durcrse, lognondursmthfd, 1)  # D1c <- eval.fd(durcrse, lognondursmthfd, 1)
    d2c = rfda.eval_fd(durcrse, lognondursmthfd, 2)  # D2c <- eval.fd(durcrse, lognondursmthfd, 2)
    ax = panel("Velocity", "Acceleration", (-0.75, 0.75), (-12, 12))  # plot(c(-.75,.75),c(-12,12), type="n")
    ax.axvline(0, linestyle="--")  # lines(c(0,0), c(-12,12), lty=2)
    ax.axhline(0, linestyle="--")  # lines(c(-.75,.75), c(0,0), lty=2)
    x0 = durrange[0]  # x0 <- durrange[1]
    indj = (durfine >= x0) & (durfine <= x0 + 1)  # indj <- durfine >= x0 & durfine <= x0+1
    ax.plot(d1f[indj, 0], d2f[indj, 0])  # lines(D1f[indj], D2f[indj])
    for k in range(12):  # for (k in 1:12)
        ax.plot(d1c[k, 0], d2c[k, 0], "o")  # points(D1c[indexc[k]], D2c[indexc[k]])
        ax.text(d1c[k, 0] + 0.05, d2c[k, 0] + 0.5, monthlabs[k])  # text(..., monthlabs[k])
    ax.set_title(f"Year {startyr + 1900}")  # title(paste("Year", startyr + 1900))
    return {
        "lognondurhat": lognondurhat,
        "lognondursmthvec": lognondursmthvec,
        "seasonfit": seasonfit,
        "longtermfit": rfda.coefs_to_r(longtermfit),
        "D1f": d1f,
        "D2f": d2f,
        "D1c": d1c,
        "D2c": d2c,
        "figures": figures,
    }
