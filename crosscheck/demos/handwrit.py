"""fda 6.3.0 ``demo/handwrit.R`` in Python, line for line (R's lines in the comments).

First part: the order-7 smooth of all 20 scripts on 1406 B-splines, ``D^5``, lambda 1e8, its degrees
of freedom and GCV, the mean script and its cycle and feature points, the first three derivatives, and
the acceleration magnitude. Second part (from ``difeorder <- 3``, :func:`run_pda`): for each coordinate
the principal differential analysis of a third-order equation forced by a constant and by time
(``pda.fd`` with ``awtlist`` and ``ufdlist``), first with constant weights (MSY), then with 125
B-spline weights (RSQ), the fitted weights and residuals, ``odesolv`` from the mean script's starting
values, and the ``lsfit`` of each script on the equation's solutions.

R 6.3.0 cannot run its own demo to the end. After the X coordinate's two PDAs, ``resmeanfd <-
mean(resfd)`` is ``mean.default`` of a list (fda exports ``mean.fd`` but does not register it as an
S3 method: R warns "argument is not numeric or logical: returning NA"), and the next line,
``eval.fd(fdatime, resmeanfd)``, stops with "$ operator is invalid for atomic vectors" (``NA$basis``).
:data:`R_REPLACE_PDA` has R run ``mean.fd(resfd)`` instead, as the port does (the gait port's same
swap). R then runs to the end.

Port notes:

* ``fdPar(fdafd, 5, lambda)`` of R's 1406 x 20 x 2 zero fd: ``rfda.fdpar`` takes the basis of one
  variable (the two coordinates share it), the same fdPar.
* ``pda.fd(xfdlist, bwtlist, awtlist, ufdlist, difeorder)``: R passes ``difeorder`` (3) as ``nfine``,
  which R raises to 5 x 1406 = 7030 grid points; so does the port (``nfine=difeorder``).
* ``plot(betafdPar$fd)``: R's bwtlist entries are fdPar objects, ``rfda.pda_fd``'s the fitted curves.
* R's ``umatx[,3] <- approx(tX, t(yX[1,2,]), fdatime)$y`` repeats the second solution (the demo's
  slip, kept: the third column of ``zmat`` duplicates the second, and ``lsfit``'s fitted values do
  not depend on it); ``lsfit``'s fitted values are the least-squares projection (``numpy.linalg.lstsq``).
* ``odesolv(..., EPS=EPSval, MAXSTP=1e6)``: ``rfda.odesolv`` is R's stepper step for step; R takes
  3534 steps at the demo's EPS 1e-4 on the X weights (14 s, measured).

The live test (``tests/test_rfda_pda_forcing.py``) runs this part on a lighter demo, both sides alike
(:func:`r_replace_small`: 5 scripts, 206 B-splines), because R's own run at the demo's size takes minutes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# R stopped where the first part ends (the test of the first part, which is the fast one)
R_STOP = "the port ends before the principal differential analysis"
R_REPLACE = {"difeorder  <- 3  #  order of equation": f'stop("{R_STOP}")'}

# R's own stop after the X coordinate's PDA (module docstring), and the swap that lets it continue
R_ERROR = "$ operator is invalid for atomic vectors"
R_REPLACE_PDA = {"resmeanfd  <- mean(resfd)": "resmeanfd  <- mean.fd(resfd)"}

# The live test runs R's demo lighter: R's pda.fd spends 96 % of its time smoothing the residuals on
# the curves' basis (smooth.basis of 1406 B-splines at 7030 points; Rprof, measured), 42-60 s per call
# whatever the number of scripts, and the demo calls it four times (R's whole demo: 6 min at 5 scripts).
# These swaps keep every line and setting but two: the first 5 scripts (the demo writes 20 in 7
# places) and 206 order-7 B-splines for the smooth instead of 1406; R then takes 30 s. One more swap
# keeps the X section's results that the Y section overwrites (MSY, RSQ, wcoef, aestwtlist, resfd).
SMALL_SCRIPTS = 5
SMALL_NBASIS = 206


def r_replace_small(nscripts: int = SMALL_SCRIPTS, nbasis: int = SMALL_NBASIS) -> dict[str, str]:
    """:data:`R_REPLACE_PDA` and the swaps of the lighter run (the comment above); the port's side is
    ``run({"handwrit": handwrit[:, :nscripts]}, pda=True, nbasis=nbasis)``."""
    n = int(nscripts)
    keep_x = (
        "MSY_X <- MSY; RSQ_X <- RSQ; wcoef_X <- wcoef; resfd_X <- resfd$coefs\n"
        "aest_X <- c(aestwtlist[[1]]$fd$coefs, aestwtlist[[2]]$fd$coefs)\n"
    )
    return R_REPLACE_PDA | {
        "fdaarray = handwrit": f"fdaarray = handwrit[, 1:{n}, ]",
        "nbasis   <- 1406": f"nbasis   <- {int(nbasis)}",
        "c(nbasis,20,2)": f"c(nbasis,{n},2)",
        "for (i in 1:20)": f"for (i in 1:{n})",
        "matrix(1,1,20)": f"matrix(1,1,{n})",
        "matrix(0,2,20)": f"matrix(0,2,{n})",
        "index  <- 1:20": f"index  <- 1:{n}",
        "array(0,c(1401,20,2))": f"array(0,c(1401,{n},2))",
        "#                   Analysis for coordinate Y": keep_x + "#                   Analysis for coordinate Y",
    }


# both sections' results, by R's names (the port's keys end in _X where R reuses the name for Y)
R_RESULTS_XY = {
    "fdafd": "fdafd$coefs",
    "fdafdX": "fdafdX$coefs",
    "fdafdY": "fdafdY$coefs",
    "fdameanmat": "fdameanmat",
    "D1fdameanmat": "D1fdameanmat",
    "D2fdameanmat": "D2fdameanmat",
    "D3fdameanmat": "D3fdameanmat",
    "MSY_X": "MSY_X",
    "RSQ_X": "RSQ_X",
    "bestwtlist_X": "wcoef_X",
    "aestwtlist_X": "aest_X",
    "resfd_X": "resfd_X",
    "MSY": "MSY",
    "RSQ": "RSQ",
    "bestwtlist": "wcoef",
    "aestwtlist": "c(aestwtlist[[1]]$fd$coefs, aestwtlist[[2]]$fd$coefs)",
    "resfd": "resfd$coefs",
    "b2vecX": "b2vecX",
    "b2vecY": "b2vecY",
    "tX": "tX",
    "yX": "yX",
    "tY": "tY",
    "yY": "yY",
    "umatx": "umatx",
    "Dumatx": "Dumatx",
    "D2umatx": "D2umatx",
    "umaty": "umaty",
    "Dumaty": "Dumaty",
    "D2umaty": "D2umaty",
    "xhat": "xhat",
    "yhat": "yhat",
}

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


def run(data: dict[str, Any], pda: bool = False, nbasis: int = 1406, **pda_args: Any) -> dict[str, Any]:
    """The demo: its first part, and with ``pda=True`` the rest too (:func:`run_pda`, its arguments).

    ``nbasis`` (the demo's 1406) is the smooth's number of order-7 B-splines; a smaller one is
    :func:`r_replace_small`'s lighter run (the live test's, for time).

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
    # nbasis   <- 1406  (the argument's default)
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
    out = {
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
    if pda:
        state = {"fdafd": fdafd, "fdapar": fdapar, "cycle": cycle, "featureindex": featureindex}
        state |= {"fdameanmat": fdameanmat, "D1fdameanmat": d1fdameanmat, "D2fdameanmat": d2fdameanmat}
        state["D3fdameanmat"] = d3fdameanmat
        pda_out = run_pda(data, state, **pda_args)
        out["figures"] += pda_out.pop("figures")
        out |= pda_out
    return out


def run_pda(
    data: dict[str, Any],
    first: dict[str, Any],
    curves: tuple[Any, ...] | None = None,
    eps: float = 1e-4,
    coordinates: tuple[str, ...] = ("X", "Y"),
) -> dict[str, Any]:
    """The demo from ``difeorder <- 3`` to its end (module docstring).

    Parameters
    ----------
    data : dict
        :func:`load_data`'s.
    first : dict
        The first part's objects: ``fdafd``, ``fdapar``, ``cycle``, ``featureindex``, ``fdameanmat``,
        ``D1fdameanmat``, ``D2fdameanmat``, ``D3fdameanmat`` (:func:`run` hands them over).
    curves : (FDataBasis, FDataBasis), optional
        The X and Y smooths (``fdafdX``, ``fdafdY``) to use instead of smoothing again, e.g. R's own.
    eps : float
        ``EPSval`` of ``odesolv`` (the demo's 1e-4).
    coordinates : tuple of str
        ``("X",)`` runs the X section only (where the live test stops R, for time); the closing plot of
        both coordinates' weights needs both.

    Returns
    -------
    dict
        By R's names; ``MSY``, ``RSQ``, ``bestwtlist`` and ``aestwtlist`` are the Y coordinate's (R
        reuses the names), ``MSY_X`` etc. the X coordinate's; ``figures``.
    """
    from matplotlib.figure import Figure

    fdaarray = data["handwrit"]
    nrep = fdaarray.shape[1]
    fdatime = np.linspace(0, 2300, 1401)
    fdarange = (0.0, 2300.0)
    fdafd, fdapar, cycle, featureindex = first["fdafd"], first["fdapar"], first["cycle"], first["featureindex"]
    figures: list[Any] = []
    difeorder = 3  # difeorder  <- 3  #  order of equation
    constbasis = rfda.create_constant_basis(fdarange)  # constbasis <- create.constant.basis(fdarange)
    constfd = rfda.fd(np.ones((1, nrep)), constbasis)  # constfd    <- fd(matrix(1,1,20), constbasis)
    linbasis = rfda.create_monomial_basis(fdarange, 2)  # linbasis   <- create.monomial.basis(fdarange, 2)
    lincoef = np.zeros((2, nrep))  # lincoef    <- matrix(0,2,20)
    lincoef[1] = 1  # lincoef[2,] <- 1
    ufdlist = [constfd, rfda.fd(lincoef, linbasis)]  # ufdlist[[1]] <- constfd; ufdlist[[2]] <- fd(lincoef, linbasis)
    constfdpar = rfda.fdpar(constbasis)  # constfdPar <- fdPar(fd(1, constbasis))
    awtlist = [constfdpar, constfdpar]  # awtlist[[1]] <- constfdPar; awtlist[[2]] <- constfdPar
    wbasis125 = rfda.create_bspline_basis(fdarange, 125)  # wbasis125 <- create.bspline.basis(fdarange, 125)
    out: dict[str, Any] = {}
    b2vecs: list[Any] = []
    fdafds: list[Any] = []
    if coordinates not in (("X",), ("X", "Y")):
        raise ValueError(f"coordinates must be ('X',) or ('X', 'Y'), the demo's order; got {coordinates!r}")
    for k, name in enumerate(coordinates):  # the demo's two sections, "Analysis for coordinate X" / "Y"
        if curves is not None:
            fdafdk = curves[k]
        else:  # fdafdX <- smooth.basis(fdatime, fdaarray[,,1], fdaPar)$fd
            fdafdk = rfda.smooth_basis(fdatime, fdaarray[:, :, k], fdapar, inprod="r").fd
        fdafds.append(fdafdk)
        xfdlist = [fdafdk]  # xfdlist[[1]] <- fdafdX
        bfdpar = rfda.fdpar(constbasis, 1, 0.0)  # bfdPar <- fdPar(fd(matrix(0,1,1), constbasis), 1, 0)
        bwtlist = [bfdpar, bfdpar, bfdpar]  # bwtlist[[1..3]] <- bfdPar
        pdalist = rfda.pda_fd(
            xfdlist, bwtlist, awtlist, ufdlist, inprod="r"
        )  # pda.fd(xfdlist, bwtlist, awtlist, ufdlist); Y's passes difeorder as nfine, raised to 5 nbasis alike
        resfd = pdalist.resfdlist[0]  # resfd  <- resfdlist[[1]]
        resmat = rfda.eval_fd(fdatime, resfd)  # resmat <- eval.fd(fdatime, resfd)
        msy = float(np.mean(resmat**2))  # MSY <- mean(resmat^2)
        bfdpar = rfda.fdpar(wbasis125, 1, 0.0)  # bfdPar  <- fdPar(fd(matrix(0,125,1), wbasis125), 1, 0)
        bwtlist = [bfdpar, bfdpar, bfdpar]
        # pda.fd(xfdlist, bwtlist, awtlist, ufdlist, difeorder): difeorder lands on nfine (module docstring)
        pdalist = rfda.pda_fd(xfdlist, bwtlist, awtlist, ufdlist, nfine=difeorder, inprod="r")
        bestwtlist, aestwtlist = pdalist.bwtlist, pdalist.awtlist  # bestwtlist <- pdaList$bwtlist; aestwtlist ...
        resfd = pdalist.resfdlist[0]  # resfd  <- resfdlist[[1]]
        resmat = rfda.eval_fd(fdatime, resfd)  # resmat <- eval.fd(fdatime, resfd)
        mse = float(np.mean(resmat**2))  # MSE <- mean(resmat^2)
        rsq = (msy - mse) / msy  # RSQ <- (MSY-MSE)/MSY
        fig = Figure(figsize=(7, 8), layout="constrained")  # par(mfrow=c(3,1)); for (j in 1:3) plot(betafdPar$fd, ...)
        for j, ax in enumerate(fig.subplots(3, 1)):
            rfda.plot_fd(bestwtlist[j], axes=ax, ylab=f"Weight function  {j}")
        figures.append(fig)
        b2fd = bestwtlist[1]  # b2fdX <- b2fdParX$fd (b2fdParX <- bestwtlist[[2]])
        b2vec = rfda.eval_fd(fdatime, b2fd)[:, 0]  # b2vecX <- eval.fd(fdatime, b2fdX)
        b2mean = float(np.mean(b2vec))  # b2meanX <- mean(b2vecX)
        b2vecs.append((b2vec, b2mean))
        fig = Figure(figsize=(8, 5), layout="constrained")
        ax = fig.subplots()
        ax.plot(fdatime, b2vec)  # plot(fdatime, b2vecX, type="l", xlim=c(0, 2300), ylim=c(0, 6e-3))
        ax.axhline(b2mean, linestyle=":")  # abline(h=b2meanX, lty=3)
        _cycle_lines(ax, cycle, featureindex)
        ax.set(xlim=(0, 2300), ylim=(0, 6e-3))
        figures.append(fig)
        acoefs = [rfda.coefs_to_r(a).ravel() for a in aestwtlist]  # aestwtlist[[1]]$fd$coefs, [[2]]
        d3mean = first["D3fdameanmat"][:, k]
        fig = Figure(figsize=(8, 5), layout="constrained")  # matplot(fdatime, 1e9*resmat, ...)
        ax = fig.subplots()
        ax.plot(fdatime, 1e9 * resmat)
        ax.plot(fdatime, 1e9 * d3mean, "--")  # lines(fdatime, 1e9*D3fdameanmat[,1], lty=2)
        ax.set(xlim=(0, 2300), ylim=(-200, 200), xlabel="Milliseconds", ylabel="Meters/sec/sec/sec")
        figures.append(fig)
        resmeanfd = rfda.mean_fd(resfd)  # resmeanfd  <- mean(resfd): R's mean.fd (module docstring)
        resmeanvec = rfda.eval_fd(fdatime, resmeanfd)[:, 0]  # resmeanvec <- eval.fd(fdatime, resmeanfd)
        fig = Figure(figsize=(8, 5), layout="constrained")
        ax = fig.subplots()
        ax.plot(fdatime, 1e9 * resmeanvec, color="red")  # plot(fdatime, 1e9*resmeanvec, col=2, ...)
        ax.plot(fdatime, 1e9 * d3mean, "--", color="green")  # lines(fdatime, 1e9*D3fdameanmat[,1], lty=2, col=3)
        ax.set(xlim=(0, 2300), ylim=(-200, 200), xlabel="Milliseconds", ylabel="Meters/sec/sec/sec")
        figures.append(fig)
        # wcoef <- cbind(wcoef1, wcoef2, wcoef3); wfd <- fd(wcoef, wbasis125)
        wcoef = np.column_stack([rfda.coefs_to_r(w).ravel() for w in bestwtlist])
        wfd = rfda.fd(wcoef, wbasis125)
        fdalfd = rfda.lfd(difeorder, rfda.fd2list(wfd))  # fdaLfd <- Lfd(difeorder, fd2list(wfd)) (unused, as R)
        ystart = np.zeros((3, 3))  # ystart <- matrix(0,3,3)
        ystart[0, 0] = first["fdameanmat"][0, k]  # ystart[1,1] <-   fdameanmat[1,1]
        ystart[1, 1] = first["D1fdameanmat"][0, k]  # ystart[2,2] <- D1fdameanmat[1,1]
        ystart[2, 2] = first["D2fdameanmat"][0, k]  # ystart[3,3] <- D2fdameanmat[1,1]
        epsval = eps  # EPSval = 1e-4
        tode, yode = rfda.odesolv(bestwtlist, ystart, EPS=epsval, MAXSTP=1e6)  # odeList <- odesolv(...)
        fig = Figure(figsize=(7, 8), layout="constrained")  # par(mfrow=c(3,1)); three matplots of yX[d,,]
        for d, (ax, title) in enumerate(zip(fig.subplots(3, 1), ("Function", "Derivative", "Derivative"), strict=True)):
            ax.plot(tode, yode[d].T)
            ax.set(ylim=(yode[d].min(), yode[d].max()), title=title)
            ax.axhline(0, linestyle="--")
        figures.append(fig)
        umat = np.column_stack([np.interp(fdatime, tode, yode[0, s]) for s in (0, 1, 1)])  # umatx[,1..3] (slip kept)
        dumat = np.column_stack([np.interp(fdatime, tode, yode[1, s]) for s in range(3)])  # Dumatx[,1..3]
        d2umat = np.column_stack([np.interp(fdatime, tode, yode[2, s]) for s in range(3)])  # D2umatx[,1..3]
        if k == 0:
            fdamat = rfda.eval_fd(fdatime, fdafd)  # fdamat <- eval.fd(fdatime, fdafd)
        else:  # fdamat[,,1] <- eval.fd(fdatime, fdafdX); fdamat[,,2] <- eval.fd(fdatime, fdafdY)
            fdamat = np.stack([rfda.eval_fd(fdatime, f) for f in fdafds], axis=2)
        zmat = np.column_stack([fdatime - 1150, umat])  # zmat <- cbind(fdatime-1150, umatx)
        design = np.column_stack([np.ones(fdatime.size), zmat])  # lsfit's intercept
        fits = []
        for i in range(nrep):  # for (i in index): xhat <- fdamat[,i,1] - lsfit(zmat, fdamat[,i,1])$residual
            yi = fdamat[:, i, k]
            xhat = design @ np.linalg.lstsq(design, yi, rcond=None)[0]
            fits.append(xhat)
            fig = Figure(figsize=(8, 5), layout="constrained")
            ax = fig.subplots()
            ax.plot(fdatime, xhat)  # matplot(fdatime, cbind(xhat, fdamat[,i,1]), lty=c(1,3), ...)
            ax.plot(fdatime, yi, ":")
            ax.set(xlim=(0, 2300), ylim=(-0.04, 0.04), title=f"{name} curve  {i + 1}")
            figures.append(fig)
        suffix = "" if name == "Y" else "_X"  # R's names end holding Y's values
        out |= {
            f"MSY{suffix}": msy,
            f"RSQ{suffix}": rsq,
            f"bestwtlist{suffix}": wcoef,
            f"aestwtlist{suffix}": np.concatenate(acoefs),
            f"resfd{suffix}": rfda.coefs_to_r(resfd),
            f"fdaLfd{suffix}": fdalfd,
            f"t{name}": tode,
            f"y{name}": yode,
            f"umat{name.lower()}": umat,
            f"Dumat{name.lower()}": dumat,
            f"D2umat{name.lower()}": d2umat,
            f"{name.lower()}hat": np.column_stack(fits),
            f"b2vec{name}": b2vecs[k][0],
        }
    if len(coordinates) == 1:
        out["figures"] = figures
        return out
    fig = Figure(figsize=(8, 5), layout="constrained")  # matplot(fdatime, cbind(b2vecX, b2vecY), col=c(2,4))
    ax = fig.subplots()
    for (vec, mean), colour in zip(b2vecs, ("red", "blue"), strict=True):
        ax.plot(fdatime, vec, color=colour)
        ax.axhline(mean, linestyle=":", color=colour)  # abline(h=b2meanX, lty=3, col=2); ... col=4
    _cycle_lines(ax, cycle, featureindex)
    ax.set(xlim=(0, 2300), ylim=(0, 6e-3))
    figures.append(fig)
    out["figures"] = figures
    return out
