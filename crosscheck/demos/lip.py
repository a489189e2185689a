"""fda 6.3.0 ``demo/lip.R`` in Python: lower-lip movement saying "bob" (20 records, 51 points),
smoothing, landmark registration, f-PCA and principal differential analysis.

Line for line; R's lines are quoted in the comments. R 6.3.0 stops on the demo's first smooth,
and three later lines stop or go wrong too; :data:`R_REPLACE` has R run these literal swaps:

* ``smooth.basisPar(liptime, lip)$fd``: "The number of basis functions = 53 exceeds 51 = the
  number of points to be smoothed." The default basis (a cubic B-spline break at each of the 51
  points: 53 functions) is only well defined with a penalty, and fda 6.3.0's ``smooth.basisPar``
  defaults to ``lambda = 0``. When the script was written (2008) the default was
  ``lambda = 1/diff(range(argvals))`` (an earlier fda's ``smooth.basisPar``), and the script's
  next comment, "Too much smoothing. SOLUTION: Use much less smoothing than the default", reads
  that positive default: at 1/0.35 the fit has 2.0 degrees of freedom (measured 2.0019), straight
  lines, as the comment says. R runs ``lambda=1/diff(range(liptime))``, as the port does.
* ``landmarkreg(lipfd, as.matrix(lipmarks), lipmeanmarks, WfdPar)``: "'list' object cannot be
  coerced to type 'double'". fda 6.3.0 put ``x0lim`` fourth in ``landmarkreg``'s arguments, so
  the positional ``WfdPar`` lands in ``x0lim``; R runs ``WfdPar=WfdPar`` (the port passes it by
  name).
* ``lipmeanfd <- mean(lipfd)``: fda 6.3.0 exports ``mean.fd`` but does not register it as an S3
  method (as in gait.R), so ``mean(lipfd)`` is ``NA`` with a warning and the mean is never drawn;
  R runs ``mean.fd(lipfd)``.
* ``pcafdPar <- fdPar(lipbasis, 2, lambda)``: "object 'lipbasis' not found"; the demo never
  defines ``lipbasis``. Its evident intent is the basis of the curves analysed, ``lipfd$basis``
  (``pca.fd``'s harmonics are on that basis), which R runs and the port uses.

With these R runs to the end, and so does the port: after the PDA, ``odesolv(bwtestlist)`` solves
the estimated equation ``L u = 0`` from the identity start (two solutions, :func:`mocapfda.rfda.odesolv`,
R's stepper step for step at R's defaults ``EPS = 1e-4``, ``MAXSTP = 1000``), and each record is fitted
by the two solutions' positions (``approx`` is linear interpolation, :func:`numpy.interp` here;
``lsfit(umat, x, int=FALSE)``'s fitted values are the least-squares projection,
:func:`numpy.linalg.lstsq`). R keeps only the last record's ``xhat``; the port returns all 20.
R's two solutions take 249 steps and are 2.9e-2 (function) and 1.6e-2 (derivative) off the equation's
own solutions (measured against scipy's DOP853 at rtol 1e-10 on R's weights): EPS 1e-4 and ``rkck``'s
coefficient ``575/512`` (:func:`mocapfda.rfda.odesolv`). The port takes R's steps, so it shares that
error instead of adding one (the live test).

``plotfit.fd`` draws one figure per record in R; the port draws them on one
:class:`~mocapfda.rfda.PlotfitFd` each. R's last loop draws two panels per record
(``par(mfrow=c(1,2))``, ``ask=TRUE``): the port one figure of two panels per record.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# R's original with these literal substitutions runs to its end (see the module docstring)
R_REPLACE = {
    "smooth.basisPar(liptime, lip)$fd": "smooth.basisPar(liptime, lip, lambda=1/diff(range(liptime)))$fd",
    "lipmeanmarks, WfdPar)": "lipmeanmarks, WfdPar=WfdPar)",
    "lipmeanfd <- mean(lipfd)": "lipmeanfd <- mean.fd(lipfd)",
    "fdPar(lipbasis, 2, lambda)": "fdPar(lipfd$basis, 2, lambda)",
}

R_RESULTS = {
    "lipfd3": "lipfd3$coefs",
    "lipfd3.12": "lipfd3.12$coefs",
    "lipfd5": "lipfd5$coefs",
    "lipfd": "lipfd$coefs",
    "lipmeanmarks": "lipmeanmarks",
    "WfdParEqual": "isTRUE(all.equal(WfdPar, WfdPar.))",
    "regfd": "lipregfd$coefs",
    "warpfd": "lipwarpfd$coefs",
    "hmat": "hmat",
    "defmat": "defmat",
    "lipmeanfd": "lipmeanfd$coefs",
    "harmonics": "lippca.fd$harmonics$coefs",
    "values": "lippca.fd$values",
    "varprop": "lippca.fd$varprop",
    "scores": "lippca.fd$scores",
    "bwt1": "bwtestlist[[1]]$fd$coefs",
    "bwt2": "bwtestlist[[2]]$fd$coefs",
    "force": "force",
    "lipaccel": "lipaccel",
    "lipmeanaccel": "lipmeanaccel",
    "forcemean": "forcemean",
    "xp": "xp",
    "yp": "yp",
    "lipmat": "lipmat",
    "D2lipmat": "D2lipmat",
    "umat": "umat",
    "xhat": "xhat",  # the last record's (R's loop overwrites it)
    # every record's fit, by R's own lsfit on R's umat and lipmat (the demo's loop body)
    "xhat_all": "sapply(1:20, function(i) lipmat[,i] - lsfit(umat, lipmat[,i], int=FALSE)$residual)",
}


def load_data() -> dict[str, Any]:
    """``lip`` (51 x 20, mm), ``liptime`` (51 points in seconds) and ``lipmarks`` (20 x 2) from R's fda."""
    from . import r_data

    return {
        "lip": np.asarray(r_data("lip"), dtype=float),
        "liptime": np.asarray(r_data("as.numeric(liptime)"), dtype=float),
        "lipmarks": np.asarray(r_data("as.matrix(lipmarks)"), dtype=float),
    }


def _three_panels(fdobj: Any, ylabs: tuple[str, str, str], figures: list[Any]) -> None:
    """``op <- par(mfrow=c(3,1)); plot(fd, main=...); plot(fd, Lfd=1, ...); plot(fd, Lfd=2, ...)``."""
    from matplotlib.figure import Figure

    fig = Figure(layout="constrained")
    ax = fig.subplots(3, 1)
    for k, (title, ylab) in enumerate(zip(("Lip Position", "Lip Velocity", "Lip Acceleration"), ylabs, strict=True)):
        rfda.plot_fd(fdobj, k, ylab=ylab, axes=ax[k])
        ax[k].set_title(title)
    figures.append(fig)


def run(data: dict[str, Any], inprod: str = "r", lipfd: Any = None) -> dict[str, Any]:
    """The demo to its end (module docstring); results by their R names (``xhat_all``: every record).

    ``lipfd`` (an FDataBasis), if given, replaces the demo's own smooth of section 1.4 from there on
    (the registration, f-PCA, PDA and ``odesolv``), so that those can be compared alone starting from R's curves.
    """
    from matplotlib.figure import Figure

    lip, liptime, lipmarks = data["lip"], data["liptime"], data["lipmarks"]
    figures: list[Any] = []
    names = ["time(seconds)", "replications", "mm"]
    # lipfd3 <- smooth.basisPar(liptime, lip)$fd   (R runs lambda=1/diff(range(liptime)): module docstring)
    lam0 = 1 / float(np.ptp(liptime))
    lipfit3 = rfda.smooth_basis_par(liptime, lip, lambda_=lam0, inprod=inprod)
    lipfd3 = lipfit3.fd
    lipfd3 = rfda.with_fdnames(lipfd3, names)  # names(lipfd3$fdnames) <- c("time(seconds)", "replications", "mm")
    _three_panels(lipfd3, ("mm", "mm / sec", "mm / sec / sec"), figures)  # plot(lipfd3, ...) x 3
    # lipfd3.12 <- smooth.basisPar(liptime, lip, lambda=1e-12)$fd
    lipfd3_12 = rfda.with_fdnames(rfda.smooth_basis_par(liptime, lip, lambda_=1e-12, inprod=inprod).fd, names)
    _three_panels(lipfd3_12, ("mm", "mm/sec", "mm/sec/sec"), figures)
    # lipfd5 <- smooth.basisPar(liptime, lip, 6, lambda=1e-12)$fd
    lipfd5 = rfda.with_fdnames(rfda.smooth_basis_par(liptime, lip, 6, lambda_=1e-12, inprod=inprod).fd, names)
    _three_panels(lipfd5, ("mm", "mm / sec", "mm / sec / sec"), figures)
    # lipfd <- smooth.basisPar(liptime, lip, 6, Lfdobj=int2Lfd(4), lambda=1e-12)$fd
    lipfd_own = rfda.smooth_basis_par(liptime, lip, 6, lfd=rfda.int2lfd(4), lambda_=1e-12, inprod=inprod).fd
    lipfd = rfda.with_fdnames(lipfd_own if lipfd is None else lipfd, names)
    _three_panels(lipfd, ("mm", "mm / sec", "mm / sec / sec"), figures)
    figures.append(rfda.plotfit_fd(lip, liptime, lipfd).figure)  # plotfit.fd(lip, liptime, lipfd)
    # plotfit.fd(lip, liptime, lipfd, residual=TRUE, type='b', sortwrd=TRUE)
    figures.append(rfda.plotfit_fd(lip, liptime, lipfd, residual=True, sortwrd=True).figure)

    lipmeanmarks = lipmarks.mean(axis=0)  # lipmeanmarks <- apply(lipmarks,2,mean)
    wnbasis = 6  # wnbasis <- 6
    wnorder = 4  # wnorder <- 4
    wbreaks = np.r_[0.0, lipmeanmarks, 0.35]  # wbreaks <- c(0,lipmeanmarks,0.35)
    # warpbasis <- create.bspline.basis(nbasis=wnbasis, norder=wnorder, breaks=wbreaks)
    warpbasis = rfda.create_bspline_basis(nbasis=wnbasis, norder=wnorder, breaks=wbreaks)
    rfda.fd(None, warpbasis)  # fd(basisobj=warpbasis): one zero curve
    wfdpar = rfda.fdpar(rfda.fd(None, warpbasis), 2, 1e-4)  # WfdPar <- fdPar(fd(basisobj=warpbasis), 2, 1e-4)
    # WfdPar. <- fdPar(fd(matrix(0,wnbasis,1), warpbasis), 2, 1e-4); all.equal(WfdPar, WfdPar.)
    wfdpar_ = rfda.fdpar(rfda.fd(np.zeros((wnbasis, 1)), warpbasis), 2, 1e-4)
    wfdpar_equal = wfdpar == wfdpar_  # an FdPar holds the basis, operator and lambda (no coefficients)
    # lipreglist <- landmarkreg(lipfd, as.matrix(lipmarks), lipmeanmarks, WfdPar)  (WfdPar=: module docstring)
    lipreglist = rfda.landmarkreg(lipfd, lipmarks, lipmeanmarks, wfdpar=wfdpar, inprod=inprod)
    lipregfd = lipreglist.regfd  # lipregfd   <- lipreglist$regfd
    lipwarpfd = lipreglist.warpfd  # lipwarpfd  <- lipreglist$warpfd
    lipmeanfd = rfda.mean_fd(lipfd)  # lipmeanfd <- mean(lipfd)   (mean.fd: module docstring)
    fig = Figure(layout="constrained")  # par(mfrow=c(1,2), pty="s")
    ax = fig.subplots(1, 2)
    tfine = np.linspace(0, 0.35, 501)
    for k, (curves, title) in enumerate(((lipfd, "Unregistered"), (lipregfd, "Registered"))):
        rfda.plot_fd(curves, axes=ax[k])  # plot(lipfd, main="Unregistered") / plot(lipregfd, ...)
        ax[k].plot(tfine, rfda.eval_fd(tfine, lipmeanfd)[:, 0], "k--")  # lines(lipmeanfd, lty=2)
        for m in lipmeanmarks:  # abline(v=lipmeanmarks,lty=2)
            ax[k].axvline(m, linestyle="--")
        ax[k].set_title(title)
    figures.append(fig)
    fig = Figure(layout="constrained")  # par(mfrow=c(1,2), pty="s")
    ax = fig.subplots(1, 2)
    rfda.plot_fd(lipwarpfd, axes=ax[0])  # plot(lipwarpfd, href=FALSE, main="Warping Functions")
    ax[0].set_title("Warping Functions")
    ax[0].axline((0, 0), slope=1, linestyle="--")  # abline(0,1,lty=2)
    hmat = rfda.eval_fd(liptime, lipwarpfd)  # hmat <- eval.fd(liptime, lipwarpfd)
    defmat = hmat - np.outer(liptime, np.ones(20))  # defmat <- hmat - outer(liptime,rep(1,20))
    ax[1].plot(liptime, defmat, "-")  # matplot(liptime,defmat,type="l",lty=1, ...)
    ax[1].set(xlabel="Normalized time", ylabel="Warped Normalized time", title="Deformation Functions")
    ax[1].axhline(0, linestyle="--")  # abline(h=0,lty=2)
    figures.append(fig)

    lambda_ = 1e-6  # lambda    <- 1e-6
    pcafdpar = rfda.fdpar(lipfd.basis, 2, lambda_)  # pcafdPar  <- fdPar(lipbasis, 2, lambda)  (lipfd$basis)
    lippca = rfda.pca_fd(lipfd, nharm=3, harmfdpar=pcafdpar, inprod=inprod)  # pca.fd(lipfd, nharm=3, pcafdPar)
    figures.append(rfda.plot_pca_fd(lippca))  # plot.pca.fd(lippca.fd)
    lipeigvals = lippca.values  # lipeigvals <- lippca.fd[[2]]
    fig = Figure()  # plot(1:19, log10(lipeigvals[1:19]), type="b", ...)
    ax1 = fig.subplots()
    ax1.plot(np.arange(1, 20), np.log10(lipeigvals[:19]), "o-")
    ax1.set(xlabel="Eigenvalue Number", title="Log10 Eigenvalues")
    figures.append(fig)

    liprange = (float(liptime.min()), float(liptime.max()))  # liprange = range(liptime)
    nbasis = 21  # nbasis     <- 21
    pdabasisfd = rfda.create_bspline_basis(liprange, nbasis)  # pdabasisfd <- create.bspline.basis(liprange, nbasis)
    betafdpar = rfda.fdpar(rfda.fd(np.zeros((nbasis, 1)), pdabasisfd))  # fdPar(fd(matrix(0,nbasis,1),pdabasisfd))
    bwtlist = [betafdpar, betafdpar]  # bwtlist = vector("list", 2); bwtlist[[1]] <- ...; bwtlist[[2]] <- ...
    xfdlist = [lipfd]  # xfdlist <- list(lipfd)
    pdalist = rfda.pda_fd(xfdlist, bwtlist, inprod=inprod)  # pdaList <- pda.fd(xfdlist, bwtlist)
    bwtestlist = pdalist.bwtlist  # bwtestlist <- pdaList$bwtlist (R: fdPar objects; here their fd)
    fig = Figure(layout="constrained")  # par(mfrow=c(2,1),pty="m")
    ax = fig.subplots(2, 1)
    for j in range(2):  # for (j in 1:2)
        bvals = rfda.eval_fd(liptime, bwtestlist[j])  # bvals = eval.fd(liptime,bwtestlist[[j]]$fd)
        ax[j].plot(liptime, bvals[:, 0])  # plot(liptime,bvals,type='l')
    figures.append(fig)
    lfdest = rfda.lfd(2, bwtestlist)  # Lfdest <- Lfd(2, bwtestlist)
    force = rfda.eval_fd(liptime, lipfd, lfdest)  # force        <- eval.fd(liptime, lipfd, Lfdest)
    lipaccel = rfda.eval_fd(liptime, lipfd, 2)  # lipaccel     <- eval.fd(liptime, lipfd, 2)
    lipmeanaccel = lipaccel.mean(axis=1)  # lipmeanaccel <- apply(lipaccel, 1, mean)
    # yrange <- c(min(min(lipmeanaccel),min(force)), max(max(lipmeanaccel),max(force)))
    yrange = (min(lipmeanaccel.min(), force.min()), max(lipmeanaccel.max(), force.max()))
    fig = Figure()  # matplot(liptime, force, type="l", lty=1, ylim=yrange)
    ax1 = fig.subplots()
    ax1.plot(liptime, force, "-")
    ax1.plot(liptime, lipmeanaccel, "-.", linewidth=2)  # lines(liptime, lipmeanaccel, lty=4, lwd=2)
    ax1.set_ylim(*yrange)
    figures.append(fig)
    forcemean = force.mean(axis=1)  # forcemean <- apply(force, 1, mean)
    fig = Figure()  # plot(liptime, forcemean, type="l", lty=1, ylim=yrange)
    ax1 = fig.subplots()
    ax1.plot(liptime, forcemean, "-")
    ax1.plot(liptime, lipmeanaccel, "-.")  # lines(liptime, lipmeanaccel, lty=4)
    ax1.set_ylim(*yrange)
    figures.append(fig)
    result = rfda.odesolv(bwtestlist)  # result <- odesolv(bwtestlist)
    xp = result[0]  # xp <- result[[1]]
    yp = result[1]  # yp <- result[[2]]
    fig = Figure(layout="constrained")  # par(mfrow=c(2,1),pty="m")
    ax = fig.subplots(2, 1)
    for d, title in enumerate(("Function", "Derivative")):
        # pltrng <- c(min(yp[d,,]), max(yp[d,,])); matplot(xp,t(yp[d,,]), type="l", lty=1, ylim=pltrng, main=...)
        ax[d].plot(xp, yp[d].T, "-")
        ax[d].set_ylim(float(yp[d].min()), float(yp[d].max()))
        ax[d].set_title(title)
        ax[d].axhline(0, linestyle="--")  # abline(h=0, lty=2)
    figures.append(fig)
    lipmat = rfda.eval_fd(liptime, lipfd)  # lipmat   <- eval.fd(liptime, lipfd)
    d2lipmat = rfda.eval_fd(liptime, lipfd, 2)  # D2lipmat <- eval.fd(liptime, lipfd, 2)
    umat = np.zeros((liptime.size, 2))  # umat <- matrix(0,length(liptime),2)
    umat[:, 0] = np.interp(liptime, xp, yp[0, 0])  # umat[,1] <- approx(xp, t(yp[1,1,]), liptime)$y
    umat[:, 1] = np.interp(liptime, xp, yp[0, 1])  # umat[,2] <- approx(xp, t(yp[1,2,]), liptime)$y
    # xhat <- lipmat[,i] - lsfit(umat, lipmat[,i], int=FALSE)$residual: all records in one solve
    xhat = umat @ np.linalg.lstsq(umat, lipmat, rcond=None)[0]
    for i in range(lipmat.shape[1]):  # par(mfrow=c(1,2),pty="s",ask=TRUE); for (i in index)
        fig = Figure(layout="constrained")
        ax = fig.subplots(1, 2)
        ax[0].plot(liptime, force[:, i], "-")  # plot(liptime, force[,i], type="l", ylim=c(-1000,1000), ...)
        ax[0].set(ylim=(-1000, 1000), xlabel="Normalized Time", title=f"Record {i + 1} Forcing Fn.")
        ax[0].plot(liptime, d2lipmat[:, i], "-.")  # lines(liptime, D2lipmat[,i],lty=4)
        ax[0].axhline(0, linestyle="--")  # abline(h=0,lty=2)
        ax[1].plot(liptime, xhat[:, i], "-")  # matplot(liptime, cbind(xhat, lipmat[,i]), lty=c(1,2), ...)
        ax[1].plot(liptime, lipmat[:, i], "--")
        ax[1].set(xlabel="Normalized Time", title="Function")
        figures.append(fig)
    return {
        "lipfd3": rfda.coefs_to_r(lipfd3),
        "df3": lipfit3.df,  # not kept by the demo: the docstring's "straight lines" (2.0 degrees of freedom)
        "lipfd3.12": rfda.coefs_to_r(lipfd3_12),
        "lipfd5": rfda.coefs_to_r(lipfd5),
        "lipfd": rfda.coefs_to_r(lipfd),
        "lipmeanmarks": lipmeanmarks,
        "WfdParEqual": wfdpar_equal,
        "regfd": rfda.coefs_to_r(lipregfd),
        "warpfd": rfda.coefs_to_r(lipwarpfd),
        "hmat": hmat,
        "defmat": defmat,
        "lipmeanfd": rfda.coefs_to_r(lipmeanfd),
        "harmonics": rfda.coefs_to_r(lippca.harmonics),
        "values": lippca.values,
        "varprop": lippca.varprop,
        "scores": lippca.scores,
        "bwt1": rfda.coefs_to_r(bwtestlist[0]),
        "bwt2": rfda.coefs_to_r(bwtestlist[1]),
        "force": force,
        "lipaccel": lipaccel,
        "lipmeanaccel": lipmeanaccel,
        "forcemean": forcemean,
        "xp": xp,
        "yp": yp,
        "lipmat": lipmat,
        "D2lipmat": d2lipmat,
        "umat": umat,
        "xhat": xhat[:, -1],
        "xhat_all": xhat,
        "figures": figures,
    }
