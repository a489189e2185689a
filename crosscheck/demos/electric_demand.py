"""fda 6.3.0 ``demo/ElectricDemand.R`` in Python: half-hourly electricity demand in Adelaide
(South Australia, 3556 days), smoothing by GCV, and the concurrent regression of Sunday demand on
Sunday temperature at the airport.

Line for line; R's lines are quoted in the comments. The data are not fda's own: ``SAelectdemand``,
``sundaydemand``, ``tempairport``, ``sundaytempairport`` and the other weekday temperatures come from
the package ``fds`` (1.9 here), which fda imports and attaches, so the script reads them as installed;
:func:`load_data` takes them from R through rpy2 (``fds::``).

R 6.3.0 stops on the demo's last loop: ``yhatfd = fRegressResult$yhatfd$fd`` and then
``eval.fd(tfine, yhatfd[i])`` gives "invalid 'times' argument". ``fRegress`` returns the fitted
curves as ``yhatfdobj``, an fd object; ``$yhatfd`` reaches it by R's partial matching of list names,
and ``$fd`` on an fd object (components ``coefs``, ``basis``, ``fdnames``) partially matches
``fdnames``, so ``yhatfd`` is the list of names; ``eval.fd`` (whose class check is commented out in
6.3.0) then takes ``nbasis`` from a missing basis and stops in ``rep(1, nbasis)``. The script reads
the fitted curves the way the ``betaestlist`` entries are read (fdPar objects whose ``$fd`` is the
curve); its evident intent is the fitted curves themselves: :data:`R_REPLACE` has R run
``yhatfd = fRegressResult$yhatfdobj``, and the port takes :func:`mocapfda.rfda.fregress`'s
``yhatfdobj``. With this one swap R runs to its end.

``plotfit.fd`` draws one figure per curve in R (3556 for the first call); the port draws
``cases`` panels of each :class:`~mocapfda.rfda.PlotfitFd` and ``cases`` figures of the final
per-Sunday loop (R: all 503), all of them by default, as R (measured: one PlotfitFd of 503 panels takes
11 s to draw here, so the whole demo's figures take minutes; ``cases=3`` draws 21 figures in all).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# R's original with this literal substitution runs to its end (see the module docstring)
R_REPLACE = {"yhatfd = fRegressResult$yhatfd$fd": "yhatfd = fRegressResult$yhatfdobj"}

R_RESULTS = {
    "yfd": "yfd$coefs",
    "loglam": "loglam",
    "df": "df",
    "gcv": "gcv",
    "sunelectfd": "sunelectfd$coefs",
    "suntempfd": "suntempfd$coefs",
    "betaestfd1": "betaestfd1$fd$coefs",
    "betaestfd2": "betaestfd2$fd$coefs",
    "yhatfd": "yhatfd$coefs",
    "yveci": "yveci",
    "yhati": "yhati",
}

# the fds data sets the demo reads (R names)
DATA = (
    "SAelectdemand",
    "sundaydemand",
    "tempairport",
    "mondaytempairport",
    "tuesdaytempairport",
    "wednesdaytempairport",
    "thursdaytempairport",
    "fridaytempairport",
    "saturdaytempairport",
    "sundaytempairport",
)


def load_data() -> dict[str, Any]:
    """The ``$y`` matrix (48 half-hours x days) of each of :data:`DATA`, from R's package fds."""
    from . import r_data

    return {name: np.asarray(r_data(f"unname(fds::{name}$y)"), dtype=float) for name in DATA}


def gcv_table(tobs: Any, y: Any, ebasis: Any, loglam: Any, inprod: str = "r") -> tuple[Any, Any]:
    """The demo's loop ``for (ilam in 1:nloglam)``: ``df`` and the mean ``gcv`` at each ``10^loglam``."""
    df = np.zeros(len(loglam))  # df  = rep(0,nloglam)
    gcv = np.zeros(len(loglam))  # gcv = rep(0,nloglam)
    for ilam, loglambda in enumerate(loglam):  # for (ilam in 1:nloglam)
        efdpar = rfda.fdpar(ebasis, 2, 10**loglambda)  # lambda = 10^loglam[ilam]; efdPar = fdPar(ebasis, 2, lambda)
        fdsmooth = rfda.smooth_basis(tobs, y, efdpar, inprod=inprod)  # fdsmooth  = smooth.basis(tobs, ymat, efdPar)
        df[ilam] = fdsmooth.df  # df[ilam]  = fdsmooth$df
        gcv[ilam] = np.mean(fdsmooth.gcv)  # gcv[ilam] = mean(fdsmooth$gcv)
    return df, gcv


def run(data: dict[str, Any], cases: int | None = None, inprod: str = "r") -> dict[str, Any]:
    """The whole demo; ``cases`` limits the per-curve figures (module docstring); results by R names."""
    from matplotlib.figure import Figure

    figures: list[Any] = []
    ymat = data["SAelectdemand"]  # ymat = SAelectdemand$y
    fig = Figure()  # plot(1:96, ymat[1:96], type="p")
    fig.subplots().plot(np.arange(1, 97), ymat.ravel(order="F")[:96], "o")
    figures.append(fig)
    fig = Figure()  # matplot(1:48, ymat[,1:7], type="b")
    fig.subplots().plot(np.arange(1, 49), ymat[:, :7], "o-")
    figures.append(fig)
    nweek = 12  # nweek = 12
    n2 = 0  # n2 = 0
    for week in range(1, nweek + 1):  # for (week in 1:nweek)
        n1 = n2 + 1  # n1 = n2 + 1
        n2 = n2 + 7  # n2 = n2 + 7
        fig = Figure()  # matplot(1:48, ymat[,n1:n2], type="b", xlim=c(0,48), ylim=c(800,1900), main=...)
        ax = fig.subplots()
        ax.plot(np.arange(1, 49), ymat[:, n1 - 1 : n2], "o-")
        ax.set(xlim=(0, 48), ylim=(800, 1900), title=f"week {week}")
        ax.plot([24, 24], [800, 1900], "--")  # lines(c(24,24),c(800,1900), lty=2)
        figures.append(fig)
    tobs = np.arange(1, 49) - 0.5  # tobs = matrix((1:48) - 0.5,48,1)
    rng = (0.0, 48.0)  # rng = c(0,48)
    nbasis = 51  # nbasis = 51
    ebasis = rfda.create_bspline_basis(rng, nbasis)  # ebasis = create.bspline.basis(rng, nbasis)
    lambda_ = 1e-4  # lambda = 1e-4
    efdpar = rfda.fdpar(ebasis, 2, lambda_)  # efdPar = fdPar(ebasis, 2, lambda)
    _yfd = rfda.smooth_basis(tobs, ymat, efdpar, inprod=inprod)  # yfd = smooth.basis(tobs, ymat, efdPar)
    loglam = np.arange(-4, 0.0001, 0.5)  # loglam = seq(-4,0,0.5)
    df_all, gcv_all = gcv_table(tobs, ymat, ebasis, loglam, inprod)  # the loop over all 3556 days
    lambda_ = 1e-2  # lambda = 1e-2
    efdpar = rfda.fdpar(ebasis, 2, lambda_)  # efdPar = fdPar(ebasis, 2, lambda)
    yfd = rfda.smooth_basis(tobs, ymat, efdpar, inprod=inprod).fd  # yfd = smooth.basis(tobs, ymat, efdPar)$fd
    index = None if cases is None else np.arange(cases)
    figures.append(rfda.plotfit_fd(ymat, tobs, yfd, index=index).figure)  # plotfit.fd(ymat, tobs, yfd)
    _xmat = data["tempairport"]  # xmat = tempairport$y
    _weekdays = [data[f"{d}tempairport"] for d in ("monday", "tuesday", "wednesday", "thursday", "friday")]
    _xmatsat = data["saturdaytempairport"]  # xmatMon = mondaytempairport$y ... xmatSat = saturdaytempairport$y
    _xmatsun = data["sundaytempairport"]  # xmatSun = sundaytempairport$y
    sundaydemand = data["sundaydemand"]
    loglam = np.arange(-4, 0.0001, 0.5)  # loglam = seq(-4,0,0.5)
    df_sun, gcv_sun = gcv_table(tobs, sundaydemand, ebasis, loglam, inprod)  # the Sunday demand loop
    _table = np.round(np.column_stack([loglam, df_sun, gcv_sun]), 1)  # round(cbind(loglam, df, gcv),1)
    lambda_ = 10 ** loglam[4]  # lambda = 10^loglam[5]
    efdpar = rfda.fdpar(ebasis, 2, lambda_)  # efdPar = fdPar(ebasis, 2, lambda)
    sunelectfd = rfda.smooth_basis(tobs, sundaydemand, efdpar, inprod=inprod).fd  # smooth.basis(...)$fd
    figures.append(rfda.plotfit_fd(sundaydemand, tobs, sunelectfd, index=index).figure)  # plotfit.fd(...)
    suntemp = data["sundaytempairport"]
    loglam = np.arange(-2, 2.0001, 0.5)  # loglam = seq(-2,2,0.5)
    df, gcv = gcv_table(tobs, suntemp, ebasis, loglam, inprod)  # the Sunday temperature loop
    _table = np.round(np.column_stack([loglam, df, gcv]), 2)  # round(cbind(loglam, df, gcv),2)
    lambda_ = 10 ** loglam[3]  # lambda = 10^loglam[4]
    efdpar = rfda.fdpar(ebasis, 2, lambda_)  # efdPar = fdPar(ebasis, 2, lambda)
    suntempfd = rfda.smooth_basis(tobs, suntemp, efdpar, inprod=inprod).fd  # suntempfd = smooth.basis(...)$fd
    figures.append(rfda.plotfit_fd(suntemp, tobs, suntempfd, index=index).figure)  # plotfit.fd(...)
    drop = np.array([2, 6, 64, 65, 66]) - 1  # c(2,6,64,65,66), 1-based in R
    suntempmat = np.delete(suntemp, drop, axis=1)  # suntempmat = suntempmat[,-c(2,6,64,65,66)]
    sunelectmat = np.delete(sundaydemand, drop, axis=1)  # sunelectmat = sunelectmat[,-c(2,6,64,65,66)]
    lambda_ = 10 ** loglam[3]  # lambda = 10^loglam[4]
    efdpar = rfda.fdpar(ebasis, 2, lambda_)  # efdPar = fdPar(ebasis, 2, lambda)
    suntempfd = rfda.smooth_basis(tobs, suntempmat, efdpar, inprod=inprod).fd  # smooth.basis(tobs, suntempmat, ...)
    lambda_ = 10 ** loglam[4]  # lambda = 10^loglam[5]  (of the temperature loglam: 10^0, as R)
    efdpar = rfda.fdpar(ebasis, 2, lambda_)  # efdPar = fdPar(ebasis, 2, lambda)
    sunelectfd = rfda.smooth_basis(tobs, sunelectmat, efdpar, inprod=inprod).fd  # smooth.basis(tobs, sunelectmat,..)
    bbasis = rfda.create_bspline_basis(rng, nbasis)  # bbasis = create.bspline.basis(rng, nbasis)
    lambda_ = 10**-0.5  # lambda = 10^-0.5
    bfdpar = rfda.fdpar(bbasis, 2, lambda_)  # bfdPar = fdPar(bbasis, 2, lambda)
    cbasis = rfda.create_constant_basis(rng)  # cbasis  = create.constant.basis(rng)
    constfd = rfda.fd(np.ones((1, 503)), cbasis)  # constfd = fd(matrix(1,1,503),cbasis)
    xfdlist = [constfd, suntempfd]  # xfdlist[[1]] = constfd; xfdlist[[2]] = suntempfd
    betalist = [bfdpar, bfdpar]  # betalist[[1]] = bfdPar; betalist[[2]] = bfdPar
    fregressresult = rfda.fregress(sunelectfd, xfdlist, betalist, inprod=inprod)  # fRegress(sunelectfd, ...)
    betaestfd1, betaestfd2 = fregressresult.betaestlist  # betaestfd1 = fRegressResult$betaestlist[[1]] ...
    fig = Figure(layout="constrained")  # par(mfrow=c(2,1), ask=FALSE)
    ax = fig.subplots(2, 1)
    rfda.plot_fd(betaestfd1, axes=ax[0])  # plot(betaestfd1)
    ax[0].set_title("Intercept")  # title("Intercept")
    rfda.plot_fd(betaestfd2, axes=ax[1])  # plot(betaestfd2)
    ax[1].set_title("Regression on temperature")  # title("Regression on temperature")
    figures.append(fig)
    yhatfd = fregressresult.yhatfdobj  # yhatfd = fRegressResult$yhatfd$fd   (yhatfdobj: module docstring)
    tfine = np.linspace(0, 48, 201)  # tfine = seq(0,48,len=201)
    yvec = rfda.eval_fd(tfine, sunelectfd)  # eval.fd(tfine, sunelectfd[i]) for every i at once
    yhat = rfda.eval_fd(tfine, yhatfd)  # eval.fd(tfine, yhatfd[i])
    for i in range(503 if cases is None else cases):  # for (i in 1:503)
        fig = Figure()  # matplot(tfine, cbind(yveci,yhati), type="l", lty=1, col=c(1,2), ylim=..., main=...)
        ax1 = fig.subplots()
        ax1.plot(tfine, yvec[:, i], "-", color="k")
        ax1.plot(tfine, yhat[:, i], "-", color="C3")
        ax1.set(ylim=(800, 1800), title=f"Sunday {i + 1}")
        figures.append(fig)
    return {
        "yfd": rfda.coefs_to_r(yfd),
        "df_all": df_all,
        "gcv_all": gcv_all,
        "df_sun": df_sun,
        "gcv_sun": gcv_sun,
        "loglam": loglam,
        "df": df,
        "gcv": gcv,
        "sunelectfd": rfda.coefs_to_r(sunelectfd),
        "suntempfd": rfda.coefs_to_r(suntempfd),
        "betaestfd1": rfda.coefs_to_r(betaestfd1),
        "betaestfd2": rfda.coefs_to_r(betaestfd2),
        "yhatfd": rfda.coefs_to_r(yhatfd),
        "yveci": yvec[:, [502]],  # the loop's last i (503): what R's yveci holds at its end
        "yhati": yhat[:, [502]],
        "figures": figures,
    }
