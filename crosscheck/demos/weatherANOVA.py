"""fda 6.3.0's ``demo/weatherANOVA.R`` ported line for line: functional ANOVA of Canadian temperature
and precipitation by climate zone (``fRegress``, ``fRegress.stderr``).

Run: ``R_LIBS_USER=... python crosscheck/demos/weatherANOVA.py`` (CanadianWeather is loaded from R
through rpy2). ``tests/test_rfda_demos.py`` runs this and the R demo and compares the numbers.

The R demo does not run unchanged in fda 6.3.0. The port follows what the demo means:

- it calls ``fRegressStderr``, which fda 6.3.0 no longer has; the function is ``fRegress.stderr``
  (:func:`mocapfda.rfda.fregress_stderr`);
- its precipitation part reads ``weatherdata$precav``, which no fda data set holds; the average daily
  precipitation is ``CanadianWeather$dailyAv[,,"Precipitation.mm"]``;
- ``save(weatherANOVA, file="weatherANOVA")`` is left out (the result is returned instead).

The plots are drawn on matplotlib ``Figure`` objects (returned, never shown), one per R plot call
group, so the script runs headless.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from skfda.representation.basis import FDataBasis

from mocapfda import rfda


def load_data() -> dict[str, Any]:
    """CanadianWeather's daily averages and station names, from R."""
    from crosscheck.rbridge import get_session

    return get_session()(
        """function() list(temp=CanadianWeather$dailyAv[,,"Temperature.C"],
                           prec=CanadianWeather$dailyAv[,,"Precipitation.mm"],
                           station=CanadianWeather$station)"""
    )


def _with_zero_curve(fd: FDataBasis) -> FDataBasis:
    """R: ``coef36 <- cbind(coef, matrix(0, nbasis, 1)); fd$coefs <- coef36``."""
    return FDataBasis(fd.basis, np.vstack([fd.coefficients, np.zeros((1, fd.basis.n_basis))]))


def _anova(
    dayfd: FDataBasis, y2cmap: np.ndarray, daytime: np.ndarray, zmat: np.ndarray, inprod: str, figs: list[Figure]
) -> dict[str, Any]:
    """The part the demo runs twice, for temperature and for precipitation."""
    dayrange = (0.0, 365.0)
    p = 5  # p <- 5
    xfdlist = [zmat[:, j] for j in range(p)]  # for (j in 1:p) xfdlist[[j]] <- zmat[,j]
    nbetabasis = 13  # nbetabasis <- 13
    betabasis = rfda.create_fourier_basis(dayrange, nbetabasis)  # create.fourier.basis(dayrange, nbetabasis)
    harmaccel_lfd = rfda.vec2lfd([0, (2 * np.pi / 365) ** 2, 0], dayrange)  # vec2Lfd(c(0,(2*pi/365)^2,0), dayrange)
    lambda_ = 0.0  # lambda <- 0
    betafdpar = rfda.fdpar(betabasis, harmaccel_lfd, lambda_)  # fdPar(betafd, harmaccelLfd, lambda, estimate)
    betalist = [betafdpar] * p  # for (j in 1:p) betalist[[j]] <- betafdPar
    fregress_list = rfda.fregress(dayfd, xfdlist, betalist, inprod=inprod)  # fRegress(daytempfd, xfdlist, betalist)
    betaestlist = fregress_list.betaestlist  # fRegressList$betaestlist
    fig = Figure()
    for ax, beta in zip(fig.subplots(3, 2).ravel(), betaestlist):  # par(mfrow=c(3,2)); plot(betaestParfdj$fd)
        ax.plot(daytime, rfda.eval_fd(daytime, beta))
    figs.append(fig)
    yhatfdobj = fregress_list.yhatfdobj  # fRegressList$yhatfdobj
    yhatmat = rfda.eval_fd(daytime, yhatfdobj)  # eval.fd(daytime, yhatfdobj)
    ymat = rfda.eval_fd(daytime, dayfd)  # eval.fd(daytime, daytempfd)
    resmat = ymat[:, :35] - yhatmat[:, :35]  # ymat[,1:35] - yhatmat[,1:35]
    sigma_e = np.cov(resmat)  # var(t(tempresmat)): days are the variables
    fig = Figure()
    fig.subplots().contour(sigma_e)  # contour(SigmaE, xlab="Day", ylab="Day")
    figs.append(fig)
    stddev_e = np.sqrt(np.diag(sigma_e))  # sqrt(diag(SigmaE))
    fig = Figure()
    fig.subplots().plot(daytime, stddev_e)  # plot(daytime, stddevE, type="l")
    figs.append(fig)
    stderr_list = rfda.fregress_stderr(fregress_list, y2cmap, sigma_e)  # fRegressStderr(fRegressList, y2cMap, SigmaE)
    betastderrlist = stderr_list.betastderrlist  # stderrList$betastderrlist
    fig = Figure()
    for ax, se in zip(fig.subplots(2, 3).ravel(), betastderrlist):  # plot(daytime, betastderrj, type="l")
        ax.plot(daytime, rfda.eval_fd(daytime, se))
    figs.append(fig)
    fig = Figure()
    for ax, beta, se in zip(fig.subplots(2, 3).ravel(), betaestlist, betastderrlist):
        betaj = rfda.eval_fd(daytime, beta)[:, 0]  # eval.fd(daytime, betafdj)
        betastderrj = rfda.eval_fd(daytime, se)[:, 0]  # eval.fd(daytime, betastderrlist[[j]])
        ax.plot(daytime, np.column_stack([betaj, betaj + 2 * betastderrj, betaj - 2 * betastderrj]))  # matplot
    figs.append(fig)
    return {
        "fit": fregress_list,
        "stderr": stderr_list,
        "SigmaE": sigma_e,
        "resmat": resmat,
        "harmaccelLfd": harmaccel_lfd,
    }


def run(data: dict[str, Any], inprod: str = "r") -> dict[str, Any]:
    """The demo, on ``load_data()``'s arrays; returns its results and figures."""
    figs: list[Figure] = []
    # zone indicators: Atlantic, Continental, Pacific, Arctic stations (R's 1-based ranges)
    atlindex, conindex, pacindex, artindex = np.arange(0, 15), np.arange(15, 24), np.arange(24, 31), np.arange(31, 35)
    zmat = np.zeros((35, 5))  # zmat <- matrix(0,35,5)
    zmat[:, 0] = 1  # zmat[,1] <- 1
    zmat[atlindex, 1] = 1
    zmat[pacindex, 2] = 1
    zmat[conindex, 3] = 1
    zmat[artindex, 4] = 1
    z36 = np.ones((1, 5))  # z36 <- matrix(1,1,5)
    z36[0, 0] = 0  # z36[1] <- 0
    zmat = np.vstack([zmat, z36])  # rbind(zmat, z36): the zone effects sum to zero
    daytime = np.arange(365) + 0.5  # (0:364) + 0.5
    dayrange = (0.0, 365.0)
    # --- temperature
    daybasis15 = rfda.create_fourier_basis(dayrange, 15)
    smooth_list = rfda.smooth_basis(daytime, data["temp"], daybasis15, inprod=inprod)
    daytempfd = _with_zero_curve(smooth_list.fd)
    tempy2cmap = smooth_list.y2cmap
    temp = _anova(daytempfd, tempy2cmap, daytime, zmat, inprod, figs)
    lambda_ = 1e5  # lambda <- 1e5
    fdparobj = rfda.fdpar(daybasis15, temp["harmaccelLfd"], lambda_)  # fdPar(daybasis15, harmaccelLfd, lambda)
    tempresfdobj = rfda.smooth_basis(daytime, temp["resmat"], fdparobj, inprod=inprod).fd
    fig = Figure()
    fig.subplots().plot(daytime, rfda.eval_fd(daytime, tempresfdobj))  # plot(tempresfdobj)
    figs.append(fig)
    # --- precipitation (R: weatherdata$precav, see the module docstring)
    daybasis21 = rfda.create_fourier_basis(dayrange, 21)
    smooth_list = rfda.smooth_basis(daytime, data["prec"], daybasis21, inprod=inprod)
    dayprecfd = _with_zero_curve(smooth_list.fd)
    precy2cmap = smooth_list.y2cmap
    prec = _anova(dayprecfd, precy2cmap, daytime, zmat, inprod, figs)
    fdparobj = rfda.fdpar(daybasis21, prec["harmaccelLfd"], lambda_)  # fdPar(daybasis21, harmaccelLfd, lambda)
    precresfdobj = rfda.smooth_basis(daytime, prec["resmat"], fdparobj, inprod=inprod).fd
    fig = Figure()
    fig.subplots().plot(daytime, rfda.eval_fd(daytime, precresfdobj))
    figs.append(fig)
    return {
        "temp": temp,
        "prec": prec,
        "weatherANOVA": {"tempresfd": tempresfdobj, "precpresfd": precresfdobj},
        "figures": figs,
    }


if __name__ == "__main__":
    out = run(load_data())
    for name in ("temp", "prec"):
        fit = out[name]["fit"]
        beta = rfda.eval_fd(np.array([15.5, 196.5]), fit.betaestlist[1])[:, 0]
        print(f"{name}: Atlantic effect on 15 Jan and 15 Jul: {np.round(beta, 3)}")
    print(f"{len(out['figures'])} figures drawn")
