"""fda 6.3.0 ``demo/growthsmooth.R`` in Python: the Berkeley heights smoothed without and with monotonicity.

Line for line; R's lines are quoted in the comments. R 6.3.0 cannot run its own demo:

* its first line ``load("growthdata")`` reads the file ``demo/growthsetup.R`` writes from
  ``../data/hgtm.txt`` and ``../data/hgtf.txt``, which the package does not install ("cannot open
  the connection"); ``ncasem`` and ``ncasef`` are set there too. :func:`r_replace` has R take fda's
  ``growth`` data set instead (the same ages and heights) and set the two counts;
  :func:`load_data` takes the same data set.
* ``save(growthfd, file="growthfd")`` would write a file into R's working directory (for
  ``growthreg.R``); R runs nothing there, and the port returns ``growthfd`` instead.

``children=(nm, nf)`` limits the boys and girls (the demo: 39 and 54; the monotone smooths take
minutes in R, as here); :func:`r_replace` gives R the same children.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

R_RESULTS = {
    "hgtmfd": "hgtmfd$coefs",
    "hgtffd": "hgtffd$coefs",
    "cvecm": "cvecm",
    "betam": "betam",
    "RMSEm": "RMSEm",
    "cvecf": "cvecf",
    "betaf": "betaf",
    "RMSEf": "RMSEf",
}


def r_replace(nm: int = 39, nf: int = 54) -> dict[str, str]:
    """The literal substitutions that let R run the demo (module docstring), for the first nm boys and nf girls."""
    return {
        'load("growthdata")': (
            f"growthdata <- list(age = growth$age, hgtm = growth$hgtm[, 1:{nm}, drop=FALSE],"
            f" hgtf = growth$hgtf[, 1:{nf}, drop=FALSE]); ncasem <- {nm}; ncasef <- {nf}"
        ),
        'save(growthfd, file="growthfd")': "",
    }


def load_data() -> dict[str, Any]:
    """``growth`` (age, hgtm, hgtf) from R's fda."""
    from . import r_data

    g = r_data("growth")
    return {k: np.asarray(g[k], dtype=float) for k in ("age", "hgtm", "hgtf")}


def _four_panels(
    title: str, age: Any, agefine: Any, hgt: Any, hat: Any, fit: Any, vel: Any, acc: Any, before: Any = None
) -> Any:
    """One child's par(mfrow=c(2,2)) page: heights and fit, residuals, velocity, acceleration.

    ``before`` = (fit, velocity, acceleration) of the non-monotone smooth, drawn in green as R does."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 6), layout="constrained")
    ax = fig.subplots(2, 2).ravel()
    ax[0].plot(age, hgt, "o")  # plot(age, hgt[,i], ylim=c(60,200), main=paste("Height for male",i))
    ax[0].plot(agefine, hat, color="C0")  # lines(agefine, hgtmhat, col=4)
    ax[0].set(ylim=(60, 200), title=title)
    resi = hgt - fit  # resi <- hgtm[,i] - hgtmfit
    ind = (resi >= -0.7) & (resi <= 0.7)  # ind <- resi >= -.7 & resi <= .7
    ax[1].plot(age[ind], resi[ind], "o-")  # plot(age[ind], resi[ind], type="b", ylim=c(-.7,.7))
    ax[1].axhline(0, linestyle="--")  # abline(h=0, lty=2)
    ax[1].set(ylim=(-0.7, 0.7), title="Residuals")
    for k, (curve, lo, hi, name) in enumerate(((vel, 0, 20, "Velocity"), (acc, -6, 6, "Acceleration"))):
        ind = (curve >= lo) & (curve <= hi)  # ind <- velmhat >= 0 & velmhat <= 20
        ax[2 + k].plot(agefine[ind], curve[ind], color="C0")
        ax[2 + k].set(ylim=(lo, hi), title=name)
    if before is not None:
        resin = hgt - before[0]  # resiN <- hgtm[,i] - hgtmfitN[,i]
        indn = (resin >= -0.7) & (resin <= 0.7)
        ax[1].plot(age[indn], resin[indn], "o-", color="C2")  # points(...); lines(..., col=3)
        for k, (curve, lo, hi) in enumerate(((before[1], 0, 20), (before[2], -6, 6))):
            indn = (curve >= lo) & (curve <= hi)  # indN <- velmhatN[,i] >= 0 & velmhatN[,i] <= 20
            ax[2 + k].plot(agefine[indn], curve[indn], color="C2")  # lines(..., col=3)
    ax[3].axhline(0, linestyle="--")  # abline(h=0, lty=2)
    return fig


def run(data: dict[str, Any], children: tuple[int, int] | None = None, inprod: str = "r") -> dict[str, Any]:
    """The demo; ``children=(nm, nf)`` takes the first nm boys and nf girls (the demo: all)."""
    nm, nf = (data["hgtm"].shape[1], data["hgtf"].shape[1]) if children is None else children
    age = data["age"]  # age  <- growthdata$age
    hgt = {"male": data["hgtm"][:, :nm], "female": data["hgtf"][:, :nf]}  # hgtm <- growthdata$hgtm; hgtf <- ...
    nage = age.size  # nage <- length(age)
    rng = (1.0, 18.0)  # rng      <- c(1,18)
    knots = age  # knots    <- age
    norder = 6  # norder   <- 6
    nbasis = knots.size + norder - 2  # nbasis   <- length(knots) + norder - 2
    hgtbasis = rfda.create_bspline_basis(rng, nbasis, norder, knots)  # create.bspline.basis(rng, nbasis, norder, knots)
    agefine = np.linspace(1, 18, 101)  # agefine  <- seq(1,18,length=101)
    lfdobj = 4  # Lfdobj    <- 4
    lambda_ = 1e-2  # lambda    <- 1e-2
    growfdpar = rfda.fdpar(hgtbasis, lfdobj, lambda_)  # growfdPar <- fdPar(hgtbasis, Lfdobj, lambda)
    figures: list[Any] = []
    smooth: dict[str, Any] = {}
    for sex in ("male", "female"):
        # hgtmfd <- smooth.basis(age, hgtm, growfdPar)$fd
        hgtfd = rfda.smooth_basis(age, hgt[sex], growfdpar, inprod=inprod).fd
        fit_n = rfda.eval_fd(age, hgtfd)  # hgtmfitN <- eval.fd(age,     hgtmfd)
        hat_n = rfda.eval_fd(agefine, hgtfd)  # hgtmhatN <- eval.fd(agefine, hgtmfd)
        vel_n = rfda.eval_fd(agefine, hgtfd, 1)  # velmhatN <- eval.fd(agefine, hgtmfd, 1)
        acc_n = rfda.eval_fd(agefine, hgtfd, 2)  # accmhatN <- eval.fd(agefine, hgtmfd, 2)
        for i in range(hgt[sex].shape[1]):  # for (i in children)
            figures.append(
                _four_panels(
                    f"Height for {sex} {i + 1}", age, agefine, hgt[sex][:, i], hat_n[:, i], fit_n[:, i],
                    vel_n[:, i], acc_n[:, i],
                )
            )  # fmt: skip
        smooth[sex] = (hgtfd, fit_n, vel_n, acc_n)
    # hgtmfdPar <- fdPar(hgtmfd, Lfdobj, lambda); hgtffdPar <- fdPar(hgtffd, Lfdobj, lambda)
    # growthfd <- list(hgtmfdPar = hgtmfdPar, hgtffdPar = hgtffdPar); save(growthfd, file="growthfd")
    growthfd = {f"hgt{s[0]}fdPar": rfda.fdpar(smooth[s][0], lfdobj, lambda_) for s in ("male", "female")}
    rng = (1.0, 18.0)  # rng     <- c(1,18)
    norder = 6  # norder  <- 6
    nbasis = nage + norder - 2  # nbasis  <- nage + norder - 2
    wbasis = rfda.create_bspline_basis(
        rng, nbasis, norder, age
    )  # wbasis  <- create.bspline.basis(rng, nbasis, norder, age)
    agefine = np.linspace(1, 18, 101)  # agefine <- seq(1,18,length=101)
    wgt = np.ones(nage)  # wgt <- rep(1,nage)
    cvec0 = np.zeros((nbasis, 1))  # cvec0 <- matrix(0,nbasis,1)
    wfd0 = rfda.fd(cvec0, wbasis)  # Wfd0  <- fd(cvec0, wbasis)
    lfdobj = 3  # Lfdobj    <- 3
    lambda_ = 10 ** (-1)  # lambda    <- 10^(-1)
    growfdpar = rfda.fdpar(wfd0, lfdobj, lambda_)  # growfdPar <- fdPar(Wfd0, Lfdobj, lambda)
    out: dict[str, Any] = {"hgtmfd": rfda.coefs_to_r(smooth["male"][0]), "hgtffd": rfda.coefs_to_r(smooth["female"][0])}
    for sex in ("male", "female"):
        ncase = hgt[sex].shape[1]
        cvec = np.zeros((nbasis, ncase))  # cvecm <- matrix(0, nbasis, ncasem)
        beta_all = np.zeros((2, ncase))  # betam <- matrix(0, 2,      ncasem)
        rmse_all = np.zeros((1, ncase))  # RMSEm <- matrix(0, 1,      ncasem)
        for icase in range(ncase):  # for (icase in children)
            y = hgt[sex][:, icase]  # hgt     <- hgtm[,icase]
            smooth_list = rfda.smooth_monotone(age, y, growfdpar, dbglev=0, inprod=inprod)
            wfd = smooth_list.wfd  # Wfd     <- smoothList$Wfdobj
            beta = smooth_list.beta[:, 0]  # beta    <- smoothList$beta
            cvec[:, icase] = rfda.coefs_to_r(wfd)[:, 0]  # cvecm[,icase] <- Wfd$coefs
            beta_all[:, icase] = beta  # betam[,icase] <- beta
            hgthat = beta[0] + beta[1] * rfda.eval_monfd(age, wfd)[:, 0]  # beta[1] + beta[2]*monfn(age, Wfd)
            rmse_all[0, icase] = np.sqrt(np.mean((y - hgthat) ** 2 * wgt) / np.mean(wgt))  # RMSE <- sqrt(...)
        key = sex[0]  # m, f
        out[f"cvec{key}"], out[f"beta{key}"], out[f"RMSE{key}"] = cvec, beta_all, rmse_all
    for sex in ("male", "female"):
        key = sex[0]
        _, fit_n, vel_n, acc_n = smooth[sex]
        for i in range(hgt[sex].shape[1]):  # for (i in children)
            wfd = rfda.fd(out[f"cvec{key}"][:, i], wbasis)  # Wfd  <- fd(cvecm[,i],wbasis)
            beta = out[f"beta{key}"][:, i]  # beta <- betam[,i]
            fit = beta[0] + beta[1] * rfda.eval_monfd(age, wfd)[:, 0]  # hgtmfit <- beta[1] + beta[2]*monfn(age, Wfd)
            hat = beta[0] + beta[1] * rfda.eval_monfd(agefine, wfd)[:, 0]  # hgtmhat <- ...monfn(agefine, Wfd)
            vel = beta[1] * rfda.eval_monfd(agefine, wfd, 1)[:, 0]  # velmhat <- beta[2]*eval.monfd(agefine, Wfd, 1)
            acc = beta[1] * rfda.eval_monfd(agefine, wfd, 2)[:, 0]  # accmhat <- beta[2]*eval.monfd(agefine, Wfd, 2)
            before = (fit_n[:, i], vel_n[:, i], acc_n[:, i])
            title = f"Height for {sex} {i + 1}"
            figures.append(_four_panels(title, age, agefine, hgt[sex][:, i], hat, fit, vel, acc, before))
    out["growthfd"] = growthfd
    out["figures"] = figures
    return out
