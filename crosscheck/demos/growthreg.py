"""fda 6.3.0 ``demo/growthreg.R`` in Python: continuous registration of the girls' growth velocities, twice.

Line for line; R's lines are quoted in the comments. R 6.3.0 cannot run its own demo:

* its first line ``load("growthfd")`` reads a file that ``demo/growthsmooth.R`` writes, which in turn
  ``load``\\ s a file ``demo/growthsetup.R`` writes from ``../data/hgtf.txt``, a file the package does
  not install ("cannot open the connection"). :data:`R_REPLACE` has R build ``growthfd`` as
  ``growthsmooth.R`` does (``smooth.basis`` of ``growth$hgtf`` on order-6 B-splines with knots at the
  ages, ``D^4``, lambda 1e-2), from fda's ``growth`` data set; :func:`load_data` and the port do the same.
* ``mean(hgtffd)``, ``deriv(hgtffd, 1)``: fda 6.3.0 exports ``mean.fd`` and ``deriv.fd`` without
  registering them as S3 methods (``mean`` gives ``NA``, ``deriv`` is ``deriv.default``); R runs
  ``mean.fd`` / ``deriv.fd``, as the port does.

``ncasef`` (54 in the demo) limits the girls: ``register.fd`` of 54 curves, twice, takes minutes in
R; the live test registers the first few (R_REPLACE sets the same ``ncasef``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda


def r_replace(ncasef: int = 54) -> dict[str, str]:
    """The literal substitutions that let R run the demo (module docstring), for the first ``ncasef`` girls."""
    growthfd = (
        f"growthfd <- list(hgtffdPar = fdPar(smooth.basis(growth$age, growth$hgtf[, 1:{ncasef}, drop=FALSE],"
        " fdPar(create.bspline.basis(c(1,18), 35, 6, growth$age), 4, 1e-2))$fd, 4, 1e-2))"
    )
    return {
        'load("growthfd")': growthfd,
        "ncasef <- 54": f"ncasef <- {ncasef}",
        "mean(hgtffd)": "mean.fd(hgtffd)",
        "deriv(hgtfmeanfd,  1)": "deriv.fd(hgtfmeanfd,  1)",
        "deriv(hgtffd, 1)": "deriv.fd(hgtffd, 1)",
        "mean(yregfd)": "mean.fd(yregfd)",
        "mean(yregfd2)": "mean.fd(yregfd2)",
    }


R_RESULTS = {
    "hgtffd": "hgtffd$coefs",
    "yregfd": "yregfd$coefs",
    "Wfd": "Wfd$coefs",
    "warpmat": "warpmat",
    "yregfd2": "yregfd2$coefs",
    "Wfd2": "Wfd2$coefs",
    "warpmat2": "warpmat2",
    "y0fd3": "y0fd3$coefs",
}


def load_data() -> dict[str, Any]:
    """``growth`` (age, hgtf) from R's fda."""
    from . import r_data

    g = r_data("growth")
    return {k: np.asarray(g[k], dtype=float) for k in ("age", "hgtf")}


def load_growthfd(data: dict[str, Any], ncasef: int = 54, inprod: str = "r") -> Any:
    """``load("growthfd")``: growthsmooth.R's non-monotone smooth of the girls' heights (module docstring)."""
    hgtbasis = rfda.create_bspline_basis((1.0, 18.0), 35, 6, data["age"])
    return rfda.smooth_basis(data["age"], data["hgtf"][:, :ncasef], rfda.fdpar(hgtbasis, 4, 1e-2), inprod=inprod).fd


def run(data: dict[str, Any], ncasef: int = 54, inprod: str = "r", hgtffd: Any = None) -> dict[str, Any]:
    """The demo for the first ``ncasef`` girls (the demo: all 54); ``hgtffd`` replaces the smooth (R's, say)."""
    from matplotlib.figure import Figure

    if hgtffd is None:
        hgtffd = load_growthfd(data, ncasef, inprod)  # hgtffd <- hgtffdPar$fd
    # age <- c( seq(1, 2, 0.25), seq(3, 8, 1), seq(8.5, 18, 0.5)); nage <- length(age) (not used below)
    rng = (1.0, 18.0)  # rng <- c(1,18)
    nbasisw = 15  # nbasisw <- 15
    norder = 5  # norder  <- 5
    basisw = rfda.create_bspline_basis(rng, nbasisw, norder)  # basisw <- create.bspline.basis(rng, nbasisw, norder)
    hgtfmeanfd = rfda.mean_fd(hgtffd)  # hgtfmeanfd <- mean(hgtffd)
    y0fd = rfda.deriv_fd(hgtfmeanfd, 1)  # y0fd <- deriv(hgtfmeanfd,  1)
    yfd = rfda.deriv_fd(hgtffd, 1)  # yfd  <- deriv(hgtffd, 1)
    coef0 = np.zeros((nbasisw, ncasef))  # coef0  <- matrix(0,nbasisw,ncasef)
    wfd0 = rfda.fd(coef0, basisw)  # Wfd0   <- fd(coef0, basisw)
    lambda_ = 10.0  # lambda <- 10
    wfdpar = rfda.fdpar(wfd0, 2, lambda_)  # WfdPar <- fdPar(Wfd0, 2, lambda)
    reglist = rfda.register_fd(y0fd, yfd, wfdpar, inprod=inprod)  # reglist <- register.fd(y0fd, yfd, WfdPar)
    yregfd = reglist.regfd  # yregfd  <- reglist$regfd
    wfd = reglist.Wfd  # Wfd     <- reglist$Wfd
    agefine = np.linspace(1, 18, 101)  # agefine <- seq(1, 18, len=101)
    ymat = rfda.eval_fd(agefine, yfd)  # ymat    <- eval.fd(agefine, yfd)
    y0vec = rfda.eval_fd(agefine, y0fd)[:, 0]  # y0vec   <- eval.fd(agefine, y0fd)
    yregmat = rfda.eval_fd(agefine, yregfd)  # yregmat <- eval.fd(agefine, yregfd)
    warpmat = rfda.eval_monfd(agefine, wfd)  # warpmat <- eval.monfd(agefine, Wfd)
    warpmat = 1 + 17 * warpmat / warpmat[100]  # 1 + 17*warpmat/(matrix(1,101,1)%*%warpmat[101,])
    figures: list[Any] = []

    def case_figure(i: int, y0: Any, warp: Any, earlier: Any, now: Any) -> None:
        fig = Figure(layout="constrained")  # par(mfrow=c(1,2),pty="s",ask=T)
        ax = fig.subplots(1, 2)
        ax[0].plot(agefine, ymat[:, i], color="C0")  # plot(agefine, ymat[,i], type="l", ylim=c(0,20), ...)
        ax[0].plot(agefine, y0, "--", color="C3")  # lines(agefine, y0vec, lty=2, col=2)
        if earlier is not None:
            ax[0].plot(agefine, earlier[:, i], ":", color="C2")  # lines(agefine, yregmat[,i], col=3, lty=3)
        ax[0].plot(agefine, now[:, i], color="C2")  # lines(agefine, yregmat[,i],  col=3)
        ax[0].set(ylim=(0, 20), xlabel="Year", ylabel="Velocity", title=f"Case {i + 1}")
        ax[1].plot(agefine, warp[:, i])  # plot(agefine, warpmat[,i], type="l", ...)
        ax[1].axline((0, 0), slope=1, linestyle="--")  # abline(0,1,lty=2)
        ax[1].set(xlabel="Clock year", ylabel="Biological Year")
        figures.append(fig)

    for i in range(ncasef):  # for (i in 1:ncasef)
        case_figure(i, y0vec, warpmat, None, yregmat)
    y0fd2 = rfda.mean_fd(yregfd)  # y0fd2 <- mean(yregfd)
    fig = rfda.plot_fd(y0fd2, xlab="Year", ylab="Mean Velocity")  # plot(y0fd2, col=4, ...)
    rfda.plot_fd(y0fd, axes=fig.axes[0])  # lines(y0fd, col=3)
    fig.axes[0].legend(["Registered", "Unregistered"])  # legend(10,15, ...)
    figures.append(fig)
    yfd2 = yregfd  # yfd2 <- yregfd
    reglist2 = rfda.register_fd(y0fd2, yfd2, wfdpar, inprod=inprod)  # reglist2 <- register.fd(y0fd2, yfd2, WfdPar)
    yregfd2 = reglist2.regfd  # yregfd2  <- reglist2$regfd
    wfd2 = reglist2.Wfd  # Wfd2     <- reglist2$Wfd
    y0vec2 = rfda.eval_fd(agefine, y0fd2)[:, 0]  # y0vec2   <- eval.fd(agefine, y0fd2)
    yregmat2 = rfda.eval_fd(agefine, yregfd2)  # yregmat2 <- eval.fd(agefine, yregfd2)
    warpmat2 = rfda.eval_monfd(agefine, wfd2)  # warpmat2 <- eval.monfd(agefine, Wfd2)
    warpmat2 = 1 + 17 * warpmat2 / warpmat2[100]  # 1 + 17*warpmat2/(matrix(1,101,1)%*%warpmat2[101,])
    for i in range(ncasef):  # for (i in 1:ncasef)
        case_figure(i, y0vec2, warpmat2, yregmat, yregmat2)
    y0fd3 = rfda.mean_fd(yregfd2)  # y0fd3 <- mean(yregfd2)
    fig = rfda.plot_fd(y0fd3, xlab="Year", ylab="Mean Velocity")  # plot(y0fd3, col=4, ...)
    rfda.plot_fd(y0fd2, axes=fig.axes[0])  # lines(y0fd2, col=3)
    rfda.plot_fd(y0fd, axes=fig.axes[0])  # lines(y0fd, col=3, lty=3)
    fig.axes[0].legend(["Registered twice", "Registered once", "Unregistered"])
    figures.append(fig)
    return {
        "hgtffd": rfda.coefs_to_r(hgtffd),
        "yregfd": rfda.coefs_to_r(yregfd),
        "Wfd": rfda.coefs_to_r(wfd),
        "warpmat": warpmat,
        "yregfd2": rfda.coefs_to_r(yregfd2),
        "Wfd2": rfda.coefs_to_r(wfd2),
        "warpmat2": warpmat2,
        "y0fd3": rfda.coefs_to_r(y0fd3),
        "figures": figures,
    }
