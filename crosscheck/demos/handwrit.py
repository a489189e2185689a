"""fda 6.3.0 ``demo/handwrit.R`` in Python, its first part: smoothing the handwriting and its acceleration.

Line for line (R's lines in the comments) through the acceleration-magnitude plots (the demo's lines up to
``difeorder <- 3``): the order-7 smooth of all 20 scripts on 1406 B-splines, ``D^5``, lambda 1e8, its
degrees of freedom and GCV, the mean script and its cycle and feature points, the first three
derivatives, and the acceleration magnitude. Not ported (the port stops there, and R is made to stop
there too, :data:`R_REPLACE`):

* the principal differential analysis: ``pda.fd(xfdlist, bwtlist, awtlist, ufdlist)`` with forcing
  functions (``awtlist``, ``ufdlist``), which ``rfda.pda_fd`` refuses (docs/porting.md);
* ``odesolv`` (not ported) and the ``lsfit`` fits of the ODE's solutions that follow it.

``fdPar(fdafd, 5, lambda)`` of R's 1406 x 20 x 2 zero fd: ``rfda.fdpar`` takes the basis of one
variable (the two coordinates share it), the same fdPar.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# where the port ends, R stops too (module docstring)
R_STOP = "the port ends before the principal differential analysis"
R_REPLACE = {"difeorder  <- 3  #  order of equation": f'stop("{R_STOP}")'}

# the R expressions giving, where R stops, the same results as run
R_RESULTS = {
    "fdafd": "fdafd$coefs",
    "df": "df",
    "gcv": "gcv",
    "RMSgcv": "RMSgcv",
    "fdameanmat": "fdameanmat",
    "fdameanfeature": "fdameanfeature",
    "D1fdameanmat": "D1fdameanmat",
    "D2fdameanmat": "D2fdameanmat",
    "D3fdameanmat": "D3fdameanmat",
    "D2mag": "D2mag",
    "D2magmean": "D2magmean",
}


def load_data() -> dict[str, Any]:
    """``handwrit`` (1401 x 20 x 2) from R's fda."""
    from . import r_data

    return {"handwrit": np.asarray(r_data("handwrit"), dtype=float)}


def _cycle_lines(ax: Any, cycle: Any, featureindex: Any) -> None:
    """``for (k ...) abline(v=cycle[k], lty=2)``; ``for (j ...) abline(v=cycle[featureindex[j]], lty=1)``."""
    for c in cycle:
        ax.axvline(c, linestyle="--", linewidth=0.5)
    for j in featureindex:
        ax.axvline(cycle[j], linewidth=0.8)


def run(data: dict[str, Any]) -> dict[str, Any]:
    """The demo's first part (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 2300, 1401)
    >>> arr = np.stack([np.sin(t / 300)[:, None] * [1, 2], np.cos(t / 300)[:, None] * [1, 2]], axis=2) / 100
    >>> out = run({"handwrit": arr})
    >>> out["D2mag"].shape
    (1401, 2)
    """
    from matplotlib.figure import Figure

    fdaarray = data["handwrit"]  # fdaarray = handwrit
    nrep = fdaarray.shape[1]
    fdatime = np.linspace(0, 2300, 1401)  # fdatime  <- seq(0, 2300, len=1401)
    fdarange = (0.0, 2300.0)  # fdarange <- c(0, 2300)
    nbasis = 1406  # nbasis   <- 1406
    norder = 7  # norder   <-    7
    fdabasis = rfda.create_bspline_basis(fdarange, nbasis, norder)  # create.bspline.basis(fdarange, nbasis, norder)
    lambda_ = 1e8  # lambda <- 1e8
    # fdafd <- fd(array(0, c(nbasis,20,2)), fdabasis); fdaPar <- fdPar(fdafd, 5, lambda): the basis of one
    # coordinate (module docstring)
    fdapar = rfda.fdpar(fdabasis, 5, lambda_)
    smooth_list = rfda.smooth_basis(fdatime, fdaarray, fdapar, inprod="r")  # smooth.basis(fdatime, fdaarray, fdaPar)
    fdafd = smooth_list.fd  # fdafd <- smoothList$fd
    df = smooth_list.df  # df    <- smoothList$df
    gcv = smooth_list.gcv  # gcv   <- smoothList$gcv
    totalgcv = float(np.sum(gcv))  # totalgcv <- sum(gcv)
    rmsgcv = np.sqrt(totalgcv) * 1000  # RMSgcv <- sqrt(totalgcv)*1000 # about 0.3 mm
    figures = []
    figures.append(rfda.plotfit_fd(fdaarray, fdatime, fdafd).figure)  # plotfit.fd(fdaarray, fdatime, fdafd)
    fig = Figure(figsize=(8, 6), layout="constrained")  # plot(fdafd)
    for k, ax in enumerate(fig.subplots(2, 1)):
        rfda.plot_fd(fdafd.coordinates[k], axes=ax)
    figures.append(fig)
    fdamat = rfda.eval_fd(fdatime, fdafd)  # fdamat     <- eval.fd(fdatime, fdafd)
    fdameanmat = fdamat.mean(axis=1)  # fdameanmat <- apply(fdamat, c(1,3), mean)
    cycle = np.arange(0, 2300 + 1, 119.0)  # cycle  <- seq(0,2300,119)
    fdamatcycle = rfda.eval_fd(cycle, fdafd)  # fdamatcycle     <- eval.fd(cycle, fdafd)
    fdameanmatcycle = fdamatcycle.mean(axis=1)  # fdameanmatcycle <- apply(fdamatcycle,c(1,3),mean)
    featureindex = np.array([3, 5, 7, 10, 13, 16, 19]) - 1  # featureindex   <- c(3, 5, 7, 10, 13, 16, 19)
    fdafeature = fdamatcycle[featureindex]  # fdafeature     <- fdamatcycle[featureindex,,]
    fdameanfeature = fdameanmatcycle[featureindex]  # fdameanfeature <- fdameanmatcycle[featureindex,]
    other = np.setdiff1d(np.arange(cycle.size), featureindex)  # -featureindex
    for i in [None, *range(nrep)]:  # the mean script, then for (i in 1:20) each script over it
        fig = Figure(figsize=(6, 6), layout="constrained")
        ax = fig.subplots()
        if i is not None:
            ax.plot(fdamat[:, i, 0], fdamat[:, i, 1], linewidth=2)  # plot(fdamat[,i,1], fdamat[,i,2], ...)
            ax.plot(fdamatcycle[other, i, 0], fdamatcycle[other, i, 1], "o", color="red")
            ax.plot(fdafeature[:, i, 0], fdafeature[:, i, 1], "o", color="green")
        style = "-." if i is not None else "-"  # lines(fdameanmat[,1], fdameanmat[,2], lty=4)
        ax.plot(fdameanmat[:, 0], fdameanmat[:, 1], style, linewidth=1 if i is not None else 2)
        ax.plot(fdameanmatcycle[other, 0], fdameanmatcycle[other, 1], "o", color="red")
        ax.plot(fdameanfeature[:, 0], fdameanfeature[:, 1], "o", color="green")
        ax.set(xlabel="Metres", ylabel="Metres", xlim=(-0.04, 0.04), ylim=(-0.04, 0.04))
        ax.set_title("Mean script" if i is None else f"Script {i + 1}")
        figures.append(fig)
    d1fdamat = rfda.eval_fd(fdatime, fdafd, 1)  # D1fdamat <- eval.fd(fdatime, fdafd, 1)
    d2fdamat = rfda.eval_fd(fdatime, fdafd, 2)  # D2fdamat <- eval.fd(fdatime, fdafd, 2)
    d3fdamat = rfda.eval_fd(fdatime, fdafd, 3)  # D3fdamat <- eval.fd(fdatime, fdafd, 3)
    d1fdameanmat = d1fdamat.mean(axis=1)  # D1fdameanmat <- apply(D1fdamat, c(1,3), mean)
    d2fdameanmat = d2fdamat.mean(axis=1)  # D2fdameanmat <- apply(D2fdamat, c(1,3), mean)
    d3fdameanmat = d3fdamat.mean(axis=1)  # D3fdameanmat <- apply(D3fdamat, c(1,3), mean)
    for i in range(nrep):  # for (i in 1:20): the two accelerations, cycles and features
        fig = Figure(figsize=(8, 5), layout="constrained")
        ax = fig.subplots()
        ax.plot(fdatime, 1e6 * d2fdamat[:, i, 0], color="red", label="X")
        ax.plot(fdatime, 1e6 * d2fdamat[:, i, 1], color="blue", label="Y")
        ax.axhline(0, linestyle="--")
        _cycle_lines(ax, cycle, featureindex)
        ax.set(xlim=(0, 2300), ylim=(-12, 12), xlabel="Milliseconds", ylabel="Meters/msec/msec")
        ax.set_title(f"Curve  {i + 1}")
        ax.legend()
        figures.append(fig)
    d2mag = np.sqrt(d2fdamat[:, :, 0] ** 2 + d2fdamat[:, :, 1] ** 2)  # D2mag  <- sqrt(D2fdamat[,,1]^2 + ...)
    d2magmean = d2mag.mean(axis=1)  # D2magmean <- apply(D2mag,1,mean)
    for values, ylim, title in ((d2mag, 12, "Acceleration Magnitude"), (d2magmean, 8, "Mean acceleration Magnitude")):
        fig = Figure(figsize=(8, 5), layout="constrained")
        ax = fig.subplots()
        ax.plot(fdatime, 1e6 * values)  # matplot(fdatime, 1e6*D2mag, ...); plot(fdatime, 1e6*D2magmean, ...)
        _cycle_lines(ax, cycle, featureindex)
        ax.set(xlim=(0, 2300), ylim=(0, ylim), xlabel="Milliseconds", ylabel="Metres/sec/sec", title=title)
        figures.append(fig)
    for i in range(nrep):  # for (i in 1:20): each script's magnitude over the mean's
        fig = Figure(figsize=(8, 5), layout="constrained")
        ax = fig.subplots()
        ax.plot(fdatime, 1e6 * d2mag[:, i])
        ax.plot(fdatime, 1e6 * d2magmean, ":")  # lines(fdatime,  1e6*D2magmean, lty=3)
        _cycle_lines(ax, cycle, featureindex)
        ax.set(xlim=(0, 2300), ylim=(0, 12), xlabel="Milliseconds", ylabel="Metres/sec/sec")
        ax.set_title(f"Script  {i + 1}")
        figures.append(fig)
    return {
        "fdafd": rfda.coefs_to_r(fdafd),
        "df": df,
        "gcv": gcv,
        "RMSgcv": rmsgcv,
        "fdameanmat": fdameanmat,
        "fdameanfeature": fdameanfeature,
        "D1fdameanmat": d1fdameanmat,
        "D2fdameanmat": d2fdameanmat,
        "D3fdameanmat": d3fdameanmat,
        "D2mag": d2mag,
        "D2magmean": d2magmean,
        "figures": figures,
    }
