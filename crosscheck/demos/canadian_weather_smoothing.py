"""fda 6.3.0 ``demo/canadian-weather.R``, its lines 1-816, in Python: the daily temperature and log10
precipitation of 35 Canadian stations smoothed with 65 Fourier functions and with the saturated 365 under
a harmonic acceleration penalty (GCV over lambda), ``plotfit.fd``, ``smooth.fdPar``, mean and standard
deviation, ``var.fd`` / ``eval.bifd`` / ``cor.fd`` surfaces, and the temperature-precipitation covariance and
correlation (up to and including "compute and plot the correlation between temp. and prec."). Lines 817-1588
(PCA, regression, positive smoothing) are ``canadian_weather_models.py``'s.

Line for line; R's lines are quoted in the comments. R runs its installed original, lines 1-816, with the
literal substitutions of :func:`r_replace`:

* ``if (FALSE) {`` ... ``}`` around lines 817-1588, so that R stops where this port stops;
* the saturated basis's penalty is computed once: ``penmat365 <- eval.penalty(daybasis365,
  harmaccelLfd365)`` after ``daybasis365`` is made, and every ``smooth.basisPar(...,
  Lfdobj=harmaccelLfd365, lambda=...)`` with that basis is given ``penmat=penmat365``. ``smooth.basis``
  uses an ``fdPar``'s ``penmat`` instead of calling ``eval.penalty`` itself (``smooth.basis1.R``: ``if
  (is.null(penmat)) penmat <- eval.penalty(basisobj, Lfdobj)``), so the numbers are the same; R's numerical
  integration of the 365 x 365 penalty takes about 2 s and the demo asks for it 48 times (two 15-value GCV
  loops and 18 more smooths), which made R's whole demo run for minutes. The live test checks the two
  give the same fit. The port does the same (``fdpar(..., penmat=penmat365)``);
* ``r_replace(loglam)`` can shorten both GCV loops (``Temp.loglam <- (-5):9``, ``Prec.loglam <- -5:9``),
  and ``run(loglam=...)`` runs the same values; the live test runs R's own loops. Each fit at lambda >= 100
  has condition number above 1e4 and takes mocapfda's refined solve (about 0.6 s of CPU; 29 of the 48 fits).

Nothing else is changed: R 6.3.0 runs these lines as shipped (``sum(CanadianWeather$precav==0)`` is 0
because ``CanadianWeather`` has no ``precav``; the port keeps R's answer). ``plotfit.fd`` returns
``invisible(NULL)`` in fda 6.3.0, so R's ``CanadianWea.MSE`` is ``NULL``; the port keeps
:class:`~mocapfda.rfda.PlotfitFd`'s ``mse``. ``axisIntervals(1)`` (month intervals on an axis, labels
``month.abb`` or ``monthLetters`` between the ticks) is drawn by :func:`axis_intervals` here, a plotting
helper of this demo only; ``qqnorm(..., datax=TRUE)`` is drawn with R's ``ppoints`` positions.

The plots are drawn on matplotlib Figures (never pyplot), kept in ``results["figures"]``; ``cases`` limits
the per-station loop (R: all 35 stations, two figures each).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from scipy.stats import norm
from skfda.representation.basis import FDataBasis

from mocapfda import rfda

# lines 817-1588 are canadian_weather_models.py's; R's whole demo runs these two lines last
_LAST = "wtvec <- wtcheck(length(VanPrecvarhat), 1/VanPrecvarhat)\nWfd2 <- smooth.pos(day.5, VanPrec, dayfdPar, wtvec)$Wfdobj"


LOGLAM = tuple(range(-5, 10))  # the GCV loops' Temp.loglam <- (-5):9 and Prec.loglam <- -5:9


def r_replace(loglam: Any = LOGLAM) -> dict[str, str]:
    """The literal substitutions R runs (module docstring): lines 1-816 only, the 365-basis penalty once;
    ``loglam`` other than R's ``-5:9`` shortens both GCV loops to those log10 lambdas (integers)."""
    values = [int(x) for x in loglam]
    loops = {}
    if values != list(LOGLAM):
        vec = "c(" + ", ".join(str(x) for x in values) + ")"
        loops = {"Temp.loglam <- (-5):9": f"Temp.loglam <- {vec}", "Prec.loglam <- -5:9": f"Prec.loglam <- {vec}"}
    return {
        **loops,
        "#               PCA of temperatures with varimax rotation": "if (FALSE) {",
        _LAST: _LAST + "\n}",
        "daybasis365 <- create.fourier.basis(c(0, 365), 365)": (
            "daybasis365 <- create.fourier.basis(c(0, 365), 365)\n"
            "penmat365 <- eval.penalty(daybasis365, harmaccelLfd365)"
        ),
        "Lfdobj=harmaccelLfd365, lambda=": "Lfdobj=harmaccelLfd365, penmat=penmat365, lambda=",
        "PrecSmooth6$fd, harmaccelLfd365, lambda=1e6)": "PrecSmooth6$fd, harmaccelLfd365, penmat=penmat365, lambda=1e6)",
    }


_TEMP_LAMBDAS = {
    "TempSmooth.01": 0.01,
    "TempSmooth.1": 0.1,
    "TempSmooth1": 1.0,
    "TempSmooth10": 10.0,
    "TempSmooth100": 100.0,
    "TempSmooth1000": 1000.0,
    "TempSmooth4": 1e4,
    "TempSmooth5": 1e5,
    "TempSmooth6": 1e6,
    "TempSmooth7": 1e7,
    "TempSmooth8": 1e8,
    "TempSmooth9": 1e9,
}
_PREC_LAMBDAS = {"PrecSmooth6": 1e6, "PrecSmooth0": 1.0, "PrecSmooth3": 1e3, "PrecSmooth4": 1e4, "PrecSmooth5": 1e5}
_PRECIP = 'CanadianWeather$dailyAv[,,"Precipitation.mm"]'

# the R expressions that read, after R ran lines 1-816, what run() returns under the same keys
R_RESULTS: dict[str, str] = {
    "quantile": f"unname(quantile({_PRECIP}))",
    "precav0": "sum(CanadianWeather$precav==0)",
    "diffs": f"sort(unique(diff(sort(unique({_PRECIP})))))",
    "diffs5": f"sort(unique(round(diff(sort(round(unique({_PRECIP}), 5) )),5)) )",
    "table_values": f"as.numeric(names(table({_PRECIP})))",
    "table_counts": f"as.vector(table({_PRECIP}))",
    "daytempfd": "daytempfd$coefs",
    "dayprecfd": "dayprecfd$coefs",
    "CanadianTempPrecip.fd": "CanadianTempPrecip.fd$coefs",
    "daytempfdSm": "daytempfdSm$coefs",
    "dayprecfdSm": "dayprecfdSm$coefs",
    "daytempSm": "daytempSm$coefs",
    "Temp.smoothStats": "as.matrix(Temp.smoothStats)",
    "Prec.smoothStats": "as.matrix(Prec.smoothStats)",
    **{f"{k}$fd": f"{k}$fd$coefs" for k in (*_TEMP_LAMBDAS, *_PREC_LAMBDAS)},
    **{f"{k}$df": f"{k}$df" for k in (*_TEMP_LAMBDAS, *_PREC_LAMBDAS)},
    **{f"{k}$gcv": f"{k}$gcv" for k in (*_TEMP_LAMBDAS, *_PREC_LAMBDAS)},
    "stderr.temp": "with(TempSmooth.01, sqrt(SSE/(35*(365-df))))",
    "stderr": "stderr",
    "cor.Temp1000": "cor.fd(weeks, TempSmooth1000$fd)",
    **{f"cor.Temp{k}": f"cor.fd(weeks, TempSmooth{k}$fd)" for k in (4, 5, 6, 7)},
    **{f"cor.Prec{k}": f"cor.fd(weeks, PrecSmooth{k}$fd)" for k in (0, 3, 4, 5, 6)},
    "cor.TempPrec": "cor.fd(weeks, TempSmooth6$fd, weeks, PrecSmooth6$fd)",
    "PRprecfd": "PRprecfd$fd$coefs",
    "PRprecvec": "PRprecvec",
    "tempmeanfd": "tempmeanfd$coefs",
    "tempstdvfd": "tempstdvfd$coefs",
    "tempvarmat": "tempvarmat",
    "tempcormat": "tempcormat",
    "precvarmat": "precvarmat",
    "preccormat": "preccormat",
    "covmat": "covmat",
    "cormat": "cormat",
}


def load_data() -> dict[str, Any]:
    """``CanadianWeather`` (``dailyAv``, 365 x 35 x 3, and ``place``) and fda's date helpers, from R."""
    from . import r_data

    cw = r_data("CanadianWeather")
    data: dict[str, Any] = {
        "dailyAv": np.asarray(cw["dailyAv"], dtype=float),
        "place": [str(p) for p in np.asarray(cw["place"]).ravel()],
    }
    for name in ("day.5", "weeks", "monthBegin.5", "monthEnd.5", "monthMid"):
        data[name] = np.asarray(r_data(name), dtype=float).ravel()
    data["monthLetters"] = [str(s) for s in np.asarray(r_data("monthLetters")).ravel()]
    data["month.abb"] = [str(s) for s in np.asarray(r_data("month.abb")).ravel()]
    return data


def axis_intervals(
    ax: Axes,
    side: int,
    at_tick1: np.ndarray,
    at_tick2: np.ndarray | None,
    at_labels: np.ndarray,
    labels: list[str],
) -> None:
    """R's ``axisIntervals(side, atTick1, atTick2, atLabels, labels)``: unlabelled ticks at the interval ends,
    labels (without ticks) between them; ``side`` 1 is the x axis, 2 the y axis.

    Written here because matplotlib has no interval axis: major ticks carry the ends, minor ticks (of
    length 0) the labels.
    """
    axis = ax.xaxis if side == 1 else ax.yaxis
    ends = at_tick1 if at_tick2 is None else np.union1d(at_tick1, at_tick2)
    axis.set_ticks(ends, labels=[""] * len(ends))
    axis.set_ticks(at_labels, labels=labels, minor=True)
    axis.set_tick_params(which="minor", length=0)


def _qqnorm(y: np.ndarray, title: str) -> Figure:
    """R's ``qqnorm(y, datax=TRUE)``: data on x, normal quantiles at R's ``ppoints(n)`` on y."""
    x = np.sort(np.ravel(y))
    n = x.size
    a = 3 / 8 if n <= 10 else 0.5  # ppoints' offset
    fig = Figure()
    ax = fig.subplots()
    ax.plot(x, norm.ppf((np.arange(1, n + 1) - a) / (n + 1 - 2 * a)), ".", markersize=1)
    ax.set(xlabel="Sample Quantiles", ylabel="Theoretical Quantiles", title=title)
    return fig


def _variable(fdobj: FDataBasis, basis: Any, j: int) -> FDataBasis:
    """R's ``fdobj[, j]``: one variable of a multivariate fd."""
    return rfda.fd(rfda.coefs_to_r(fdobj)[:, :, j], basis)


def _curve(fdobj: FDataBasis, i: int) -> FDataBasis:
    """R's ``fdobj[i]``: one curve."""
    return rfda.fd(rfda.coefs_to_r(fdobj)[:, [i]], fdobj.basis)


def run(data: dict[str, Any], cases: int | None = None, inprod: str = "r", loglam: Any = LOGLAM) -> dict[str, Any]:
    """Lines 1-816 of the demo; ``cases`` limits the per-station plot loop (R: all 35), ``loglam`` the two
    GCV loops' log10 lambdas (R: ``-5:9``; a shorter loop is :func:`r_replace`'s ``loglam``)."""
    av = data["dailyAv"]
    temp, precmm, logprec = av[:, :, 0], av[:, :, 1], av[:, :, 2]
    place = data["place"]
    day5, weeks = data["day.5"], data["weeks"]
    months = (data["monthBegin.5"], data["monthEnd.5"], data["monthMid"])
    figures: list[Figure] = []
    out: dict[str, Any] = {}

    def months_axis(ax: Axes, side: int, labels: list[str] | None = None) -> None:
        """axisIntervals(side) with its defaults (month.abb), or labels=monthLetters."""
        axis_intervals(ax, side, *months, labels if labels is not None else data["month.abb"])

    quarters = (np.linspace(0, 365, 5), None, np.arange(1 / 8, 1, 1 / 4) * 365, [f"Q {q}" for q in range(1, 5)])

    def quarters_axes(ax: Axes) -> None:
        """axisIntervals(1 and 2, atTick1=seq(0, 365, length=5), atTick2=NA, atLabels=..., labels=paste("Q", 1:4))."""
        axis_intervals(ax, 1, *quarters)
        axis_intervals(ax, 2, *quarters)

    def plot_fd(fdobj: FDataBasis, title: str | None = None) -> Figure:
        """plot(fdobj, axes=FALSE); axisIntervals(1); axis(2)."""
        fig = rfda.plot_fd(fdobj)
        months_axis(fig.axes[0], 1)
        if title:
            fig.axes[0].set_title(title)
        return fig

    def plotfit(y: np.ndarray, fdobj: FDataBasis, months_on: bool = True, **kw: Any) -> rfda.PlotfitFd:
        """plotfit.fd(y, day.5, fdobj, ...[, axes=FALSE]); axisIntervals(1); axis(2)."""
        res = rfda.plotfit_fd(y, day5, fdobj, **kw)
        if months_on:  # R draws one plot per curve: axisIntervals(1) labels the last one
            months_axis(res.figure.axes[-1], 1)
        figures.append(res.figure)
        return res

    def contour(surface: np.ndarray, title: str, labels: list[str] | None = None, levels: Any = None) -> Axes:
        """contour(weeks, weeks, surface, levels=lvl.1, axes=FALSE, main=...); axisIntervals(1 and 2)."""
        fig = Figure()
        ax = fig.subplots()
        ax.contour(weeks, weeks, surface.T, levels=levels)  # R's z[i, j] is at (x[i], y[j])
        ax.set_title(title)
        figures.append(fig)
        return ax

    def persp(surface: np.ndarray, title: str) -> None:
        """persp(weeks, weeks, surface, ...); mtext(title)."""
        fig = Figure()
        ax3 = fig.add_subplot(projection="3d")
        s, t = np.meshgrid(weeks, weeks, indexing="ij")
        ax3.plot_surface(s, t, surface)
        ax3.set(xlabel="Days", ylabel="Days", title=title)
        figures.append(fig)

    # daybasis65 <- create.fourier.basis(rangeval=c(0, 365), nbasis=65)
    daybasis65 = rfda.create_fourier_basis((0.0, 365.0), nbasis=65)
    # harmaccelLfd365 <- vec2Lfd(c(0,(2*pi/365)^2,0), c(0, 365))
    harmaccel = rfda.vec2lfd([0.0, (2 * np.pi / 365) ** 2, 0.0], (0.0, 365.0))
    figures.append(_qqnorm(temp, "Temperature.C"))  # qqnorm(CanadianWeather$dailyAv[,,"Temperature.C"], datax=TRUE)

    def smooth65(y: np.ndarray, fdnames: list[str] | None = None) -> FDataBasis:
        """smooth.basis(day.5, y, daybasis65[, fdnames=...])$fd."""
        fit = rfda.smooth_basis(day5, y, daybasis65, inprod=inprod).fd
        return rfda.with_fdnames(fit, fdnames) if fdnames else fit

    # daytempfd <- with(CanadianWeather, smooth.basis(day.5, dailyAv[,,"Temperature.C"], daybasis65,
    #                   fdnames=list("Day", "Station", "Deg C"))$fd )
    daytempfd = smooth65(temp, ["Day", "Station", "Deg C"])
    figures.append(plot_fd(daytempfd))  # plot(daytempfd, axes=FALSE); axisIntervals(1); axis(2)
    figures.append(_qqnorm(precmm, "Precipitation.mm"))  # qqnorm(...[,,"Precipitation.mm"], datax=TRUE)
    out["quantile"] = np.quantile(precmm, [0, 0.25, 0.5, 0.75, 1])  # quantile(...): R's type 7 is numpy's
    out["precav0"] = 0  # sum(CanadianWeather$precav==0): no such component, sum(logical(0)) is 0
    # sort(unique(diff(sort(unique(...))))): R's unique of a matrix is its distinct rows (all 365 here), so the
    # sorted values repeat and 0 is among the differences (the demo's "anomolies in 'unique'")
    rows = np.unique(precmm, axis=0)
    out["diffs"] = np.unique(np.diff(np.sort(rows, axis=None)))
    # sort(unique(round(diff(sort(round(unique(...), 5) )),5)) )
    out["diffs5"] = np.unique(np.round(np.diff(np.sort(np.round(rows, 5), axis=None)), 5))
    # table(CanadianWeather$dailyAv[,,"Precipitation.mm"])
    out["table_values"], out["table_counts"] = np.unique(precmm, return_counts=True)
    figures.append(_qqnorm(logprec, "log10precip"))  # qqnorm(...[,,"log10precip"], datax=TRUE)
    # dayprecfd <- with(CanadianWeather, smooth.basis(day.5, dailyAv[,,"log10precip"], daybasis65,
    #                   fdnames=list("Day", "Station", "log10(mm)"))$fd )
    dayprecfd = smooth65(logprec, ["Day", "Station", "log10(mm)"])
    figures.append(plot_fd(dayprecfd))
    # CanadianTempPrecip.fd <- with(CanadianWeather, smooth.basis(day.5, dailyAv[,,-2], daybasis65)$fd )
    tempprec = smooth65(av[:, :, [0, 2]])
    out["CanadianTempPrecip.fd"] = rfda.coefs_to_r(tempprec)
    # (CanadianWea.MSE <- plotfit.fd(y=dailyAv[,,"Temperature.C"], argvals=day.5,
    #                                fdobj=CanadianTempPrecip.fd[,1], index=1:7, axes=FALSE))
    out["CanadianWea.MSE"] = plotfit(temp, _variable(tempprec, daybasis65, 0), index=range(7)).mse
    # Same as from a univariate functional data object: fdobj=daytempfd, index=1:7
    out["CanadianWea.MSE.daytempfd"] = plotfit(temp, daytempfd, index=range(7)).mse
    for first in (7, 14, 21, 28):  # index=8:14, 15:21, 22:28, 29:35
        plotfit(temp, daytempfd, index=range(first, first + 7))
    # plotfit.fd(..., fdobj=daytempfd, index=c(1:3, 33:35), nfine=366, residual=TRUE, sortwrd=TRUE, axes=FALSE)
    plotfit(temp, daytempfd, index=[0, 1, 2, 32, 33, 34], nfine=366, residual=True, sortwrd=True)
    # plotfit.fd(y=dailyAv[,,"log10precip"], argvals=day.5, fdobj=dayprecfd, index=1 / 35, titles=place, ...)
    for i in (0, 34):
        plotfit(logprec, dayprecfd, index=[i], titles=place)

    # daytempfdSm <- smooth.fdPar(daytempfd, harmaccelLfd365, lambda=10)
    daytempfd_sm = rfda.smooth_fdpar(daytempfd, harmaccel, lambda_=10, inprod=inprod)
    # dayprecfdSm <- smooth.fdPar(dayprecfd, harmaccelLfd365, lambda=1e5)
    dayprecfd_sm = rfda.smooth_fdpar(dayprecfd, harmaccel, lambda_=1e5, inprod=inprod)
    # daytempSm <- smooth.fdPar(daytempfdSm, harmaccelLfd365, lambda=10)
    daytemp_sm = rfda.smooth_fdpar(daytempfd_sm, harmaccel, lambda_=10, inprod=inprod)
    plotfit(temp, daytemp_sm, months_on=False, titles=place)  # plotfit.fd(y=..., argvals=day.5, fdobj=daytempSm, ...)
    # plotfit.fd(..., daytempSm, index=c(1,2,3,33,34,35), sortwrd=TRUE, residual=TRUE, titles=place, axes=FALSE)
    plotfit(temp, daytemp_sm, index=[0, 1, 2, 32, 33, 34], sortwrd=True, residual=True, titles=place)
    plotfit(temp, daytemp_sm, months_on=False, rng=(0, 31), titles=place)  # rng=c(0,31)
    # for (i in 1:length(CanadianWeather$place)): the points and each smoothed curve (par(mfrow=c(2,1)))
    fine = np.linspace(0, 365, 501)
    tvals, pvals = rfda.eval_fd(fine, daytemp_sm), rfda.eval_fd(fine, dayprecfd_sm)
    for i in range(len(place) if cases is None else cases):
        fig = Figure(layout="constrained")
        ax = fig.subplots(2, 1)
        for a, y, v, what in ((ax[0], temp, tvals, "temperature"), (ax[1], logprec, pvals, "precipitation")):
            a.plot(day5, y[:, i], "o", markersize=2)  # plot(day.5, dailyAv[,i,...], type="p", xlim=c(0, 365))
            a.plot(fine, v[:, i])  # lines(daytempSm[i]) / lines(dayprecfdSm[i])
            a.set(xlim=(0, 365), xlabel="Day", title=f"{place[i]} {what}")
        figures.append(fig)
    fig = Figure(layout="constrained")  # op <- par(mfrow=c(2,1))
    ax = fig.subplots(2, 1)
    for a, f, title in ((ax[0], daytempfd_sm, "Temperature"), (ax[1], dayprecfd_sm, "Precipitation")):
        plot_fd_on = rfda.plot_fd(f, axes=a)  # plot(daytempfdSm, main="Temperature", axes=FALSE)
        months_axis(a, 1)
        a.set_title(title)
    figures.append(plot_fd_on)

    # ---- Choose level of smoothing using the generalized cross-validation criterion
    _wtvec = np.ones(365)  # wtvec <- rep(1,365) (not used by the lines that follow)
    daybasis365 = rfda.create_fourier_basis((0.0, 365.0), 365)  # create.fourier.basis(c(0, 365), 365)
    # R_REPLACE's penmat365 <- eval.penalty(daybasis365, harmaccelLfd365): the same penalty, computed once
    penmat365 = rfda.eval_penalty(daybasis365, harmaccel, inprod=inprod)

    def smooth365(y: np.ndarray, lam: float, basis: Any = daybasis365) -> rfda.SmoothBasisResult:
        """smooth.basisPar(argvals=day.5, y=y, fdobj=daybasis365, Lfdobj=harmaccelLfd365, lambda=lam)."""
        return rfda.smooth_basis(day5, y, rfda.fdpar(basis, harmaccel, lam, penmat=penmat365), inprod=inprod)

    def gcv_table(y: np.ndarray) -> np.ndarray:
        """sapply(-5:9, function(x) c(loglam=x, df=df, gcv=sum(gcv))) as R's data frame t(...)."""
        rows = []
        for x in np.asarray(loglam, dtype=float):  # Temp.loglam <- (-5):9 (Prec.loglam <- -5:9)
            fit = smooth365(y, 10.0**x)  # lam <- 10^x; smoothList <- smooth.basisPar(...)
            rows.append((x, fit.df, np.sum(fit.gcv)))
        return np.array(rows, dtype=float)

    def gcv_figure(stats: np.ndarray, what: str, gcv_log: bool) -> None:
        """plot(loglam, gcv, type="b"[, log="y"]); plot(loglam, df, type="b", log="y")."""
        fig = Figure(layout="constrained")
        ax = fig.subplots(2, 1)
        (ax[0].semilogy if gcv_log else ax[0].plot)(stats[:, 0], stats[:, 2], "o-")
        ax[0].set(xlabel="Log_10 lambda", ylabel="GCV Criterion", title=f"{what} Smoothing")
        ax[1].semilogy(stats[:, 0], stats[:, 1], "o-")
        ax[1].set(xlabel="Log_10 lambda", ylabel="Degrees of freedom", title=f"{what} Smoothing")
        figures.append(fig)

    out["Temp.smoothStats"] = gcv_table(temp)  # (Temp.smoothStats <- as.data.frame(t(Temp.smoothSt)))
    gcv_figure(out["Temp.smoothStats"], "Temperature", gcv_log=False)
    # TempSmooth.01 <- smooth.basisPar(argvals=day.5, y=dailyAv[,, "Temperature.C"], fdobj=daybasis365,
    #                                  Lfdobj=harmaccelLfd365, lambda=0.01), and so on to TempSmooth9 (1e9)
    smooths = {name: smooth365(temp, lam) for name, lam in _TEMP_LAMBDAS.items()}
    ts01 = smooths["TempSmooth.01"]
    out["stderr.temp"] = np.sqrt(ts01.sse / (35 * (365 - ts01.df)))  # with(TempSmooth.01, sqrt(SSE/(35*(365-df))))
    plotfit(temp, ts01.fd, titles=place)  # plotfit.fd(dailyAv[,,"Temperature.C"], day.5, TempSmooth.01$fd, ...)
    for name, lam in _TEMP_LAMBDAS.items():
        # plotfit.fd(..., TempSmooth<k>$fd, index=c(1,35), titles=place, axes=FALSE); lines(TempSmooth<k>$fd,
        # lty=1, lwd=2); title("Canadian Annual Temperature Cycle;  lambda = <k>") (R draws no lines for 0.1)
        res = plotfit(temp, smooths[name].fd, index=[0, 34], titles=place)
        if name != "TempSmooth.1":
            res.figure.axes[-1].plot(fine, rfda.eval_fd(fine, smooths[name].fd), linewidth=2)
            res.figure.suptitle(f"Canadian Annual Temperature Cycle;  lambda = {lam:g}")
    lvl1 = np.arange(-10, 11) / 10  # lvl.1 <- (-10:10)/10
    out["cor.Temp1000"] = rfda.cor_fd(weeks, smooths["TempSmooth1000"].fd)  # contour(cor.fd(weeks, ...), levels=lvl.1)
    contour(out["cor.Temp1000"], "", levels=lvl1)
    for k in (4, 5, 6, 7):  # op <- par(mfrow=c(2,2)): contour(weeks, weeks, cor.fd(weeks, TempSmooth<k>$fd), ...)
        out[f"cor.Temp{k}"] = rfda.cor_fd(weeks, smooths[f"TempSmooth{k}"].fd)
        ax = contour(out[f"cor.Temp{k}"], f"Temperature correlations, smoothing = 1e{k}", levels=lvl1)
        months_axis(ax, 1, data["monthLetters"])  # axisIntervals(1, labels=monthLetters)
        months_axis(ax, 2, data["monthLetters"])

    # ---- smooth precipitation
    out["Prec.smoothStats"] = gcv_table(logprec)  # (Prec.smoothStats <- as.data.frame(t(Prec.smoothSt)))
    gcv_figure(out["Prec.smoothStats"][7:16], "Precipitation", gcv_log=True)  # with(Prec.smoothStats[8:16,], ...)
    # PrecSmooth6 <- smooth.basisPar(argvals=day.5, y=dailyAv[,,"log10precip"], fdobj=daybasis365,
    #                                Lfdobj=harmaccelLfd365, lambda=1e6); then PrecSmooth0, 3, 4, 5
    smooths.update({name: smooth365(logprec, lam) for name, lam in _PREC_LAMBDAS.items()})
    ps6 = smooths["PrecSmooth6"]
    out["stderr"] = np.sqrt(ps6.sse / (35 * (365 - ps6.df)))  # (stderr <- with(PrecSmooth6, sqrt(SSE/(35*(365-df)))))
    out["cor.Prec0"] = rfda.cor_fd(weeks, smooths["PrecSmooth0"].fd)  # contour(cor.fd(weeks, PrecSmooth0$fd), ...)
    contour(out["cor.Prec0"], "", levels=lvl1)
    for k in (3, 4, 5, 6):  # contour(weeks, weeks, cor.fd(weeks, PrecSmooth<k>$fd), levels=lvl.1, ...)
        out[f"cor.Prec{k}"] = rfda.cor_fd(weeks, smooths[f"PrecSmooth{k}"].fd)
        ax = contour(out[f"cor.Prec{k}"], f"Precipitation correlations, smoothing 1e{k}", levels=lvl1)
        months_axis(ax, 1, data["monthLetters"])
        months_axis(ax, 2, data["monthLetters"])
    # cross correlations: contour(weeks, weeks, cor.fd(weeks, TempSmooth6$fd, weeks, PrecSmooth6$fd), ...)
    out["cor.TempPrec"] = rfda.cor_fd(weeks, smooths["TempSmooth6"].fd, weeks, ps6.fd)
    ax = contour(out["cor.TempPrec"], "Canadian Weather Correlations", levels=lvl1)
    months_axis(ax, 1)
    months_axis(ax, 2)
    plotfit(temp, smooths["TempSmooth6"].fd, months_on=False, titles=place)  # plotfit.fd(..., TempSmooth6$fd, ...)
    plotfit(logprec, ps6.fd, months_on=False, titles=place)  # plotfit.fd(..., PrecSmooth6$fd, titles=place)
    plotfit(logprec, ps6.fd, months_on=False, titles=place, index=[0, 1])  # index=1:2
    plotfit(logprec, ps6.fd, months_on=False, titles=place, index=[1, 34])  # index=c(2, 35)
    # PRprecfd <- smooth.basisPar(day.5, CanadianWeather$dailyAv[,29,"log10precip"], PrecSmooth6$fd,
    #                             harmaccelLfd365, lambda=1e6)  (the fd contributes its basis)
    prprecfd = smooth365(logprec[:, 28], 1e6, basis=ps6.fd.basis)
    out["PRprecvec"] = rfda.predict_fd(prprecfd.fd, day5)  # PRprecvec <- predict(PRprecfd, day.5)
    fig = Figure()
    ax = fig.subplots()
    ax.plot(day5, logprec[:, 28], "o", markersize=2)  # plot(day.5, ...[,29,"log10precip"], type="p", ...)
    ax.plot(day5, out["PRprecvec"], linewidth=2)  # lines(day.5, PRprecvec, lwd=2)
    ax.set(xlabel="Day", ylabel="Precipitation (mm)", title="Prince Rupert")
    figures.append(fig)

    # ---- Descriptive Statistics Functions
    figures.append(_qqnorm(temp, "Temperature.C"))  # qqnorm(CanadianWeather$dailyAv[,,"Temperature.C"], datax=TRUE)
    # Recreate daytempfd, dayprecfd created above
    daytempfd = smooth65(temp, ["Day", "Station", "Deg C"])
    dayprecfd = smooth65(logprec, ["Day", "Station", "log10(mm)"])
    tempmeanfd = rfda.mean_fd(daytempfd)  # (tempmeanfd <- mean.fd(daytempfd))
    tempstdvfd = rfda.sd_fd(daytempfd)  # (tempstdvfd <- sd.fd(daytempfd))
    fig = Figure(layout="constrained")  # op <- par(mfrow=c(2,1))
    ax = fig.subplots(2, 1)
    rfda.plot_fd(tempmeanfd, axes=ax[0])  # plot(tempmeanfd, main="Mean")
    ax[0].set_title("Mean")
    rfda.plot_fd(tempstdvfd, axes=ax[1])  # plot(tempstdvfd, main="Standard Deviation", log="y")
    ax[1].set(title="Standard Deviation", yscale="log")
    figures.append(fig)
    tempvarbifd = rfda.var_fd(daytempfd)  # str(tempvarbifd <- var.fd(daytempfd))
    tempvarmat = rfda.eval_bifd(weeks, weeks, tempvarbifd)  # str(tempvarmat <- eval.bifd(weeks,weeks,tempvarbifd))
    quarters_axes(contour(tempvarmat, "Variance function across locations\n for Canadian Anual Temperature Cycle"))
    persp(tempvarmat, "Temperature Covariance")  # persp(weeks, weeks, tempvarmat, ...); mtext(...)
    tempstddev = np.sqrt(np.diag(tempvarmat))  # tempstddev <- sqrt(diag(tempvarmat))
    tempcormat = tempvarmat / np.outer(tempstddev, tempstddev)  # tempvarmat/outer(tempstddev,tempstddev), twice
    quarters_axes(contour(tempcormat, ""))  # contour(weeks, weeks, tempcormat, ...); axisIntervals(1, 2, ...)
    persp(tempcormat, "Temperature Correlation")
    precvarbifd = rfda.var_fd(dayprecfd)  # precvarbifd <- var.fd(dayprecfd)
    precvarmat = rfda.eval_bifd(weeks, weeks, precvarbifd)  # precvarmat <- eval.bifd(weeks,weeks,precvarbifd)
    quarters_axes(contour(precvarmat, ""))
    persp(precvarmat, "Precipitation Covariance")
    precstddev = np.sqrt(np.diag(precvarmat))  # precstddev <- sqrt(diag(precvarmat))
    preccormat = precvarmat / np.outer(precstddev, precstddev)  # precvarmat/(precstddev %o% precstddev)
    quarters_axes(contour(preccormat, "Precipitation Correlation"))  # contour(preccormat, ...) (R: on 0..1 axes)
    persp(preccormat, "Precipitation Correlation")
    # ---- compute and plot the covariance between temp. and prec.
    covbifd = rfda.var_fd(daytempfd, dayprecfd)  # covbifd <- var.fd(daytempfd, dayprecfd)
    covmat = rfda.eval_bifd(weeks, weeks, covbifd)  # covmat <- eval.bifd(weeks,weeks,covbifd)
    ax = contour(covmat, "")  # contour(weeks, weeks, covmat, xlab="Weeks", ylab="Weeks", axes=FALSE)
    months_axis(ax, 1)
    months_axis(ax, 2)
    persp(covmat, "Temperature-Precipitation Covariance")
    # ---- compute and plot the correlation between temp. and prec.
    cormat = covmat / np.outer(tempstddev, precstddev)  # cormat <- covmat/(tempstddev %o% precstddev)
    ax = contour(cormat, "")
    months_axis(ax, 1)
    months_axis(ax, 2)
    persp(cormat, "Temperature-Precipitation Correlation")  # persp(cormat, ...); mtext(...)

    out.update(
        {
            "daytempfd": rfda.coefs_to_r(daytempfd),
            "dayprecfd": rfda.coefs_to_r(dayprecfd),
            "daytempfdSm": rfda.coefs_to_r(daytempfd_sm),
            "dayprecfdSm": rfda.coefs_to_r(dayprecfd_sm),
            "daytempSm": rfda.coefs_to_r(daytemp_sm),
            **{f"{k}$fd": rfda.coefs_to_r(v.fd) for k, v in smooths.items()},
            **{f"{k}$df": v.df for k, v in smooths.items()},
            **{f"{k}$gcv": v.gcv for k, v in smooths.items()},
            "PRprecfd": rfda.coefs_to_r(prprecfd.fd),
            "tempmeanfd": rfda.coefs_to_r(tempmeanfd),
            "tempstdvfd": rfda.coefs_to_r(tempstdvfd),
            "tempvarmat": tempvarmat,
            "tempcormat": tempcormat,
            "precvarmat": precvarmat,
            "preccormat": preccormat,
            "covmat": covmat,
            "cormat": cormat,
            "figures": figures,
        }
    )
    return out
