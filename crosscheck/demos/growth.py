"""fda 6.3.0 ``demo/growth.R`` in Python: all three sections, line for line (R's lines in the comments).

* :func:`run`: section 2 (monotone smoothing of the Berkeley heights), the male and the female loops;
  ``children`` limits the loops to some children (the demo runs all 39 + 54, minutes in R as here).
* :func:`run_rest`: section 1 (unconstrained order-6 smooths of all 39 boys and 54 girls, ``D^4``,
  lambda 1e-2, and their four panels per child) and section 3 (continuous registration of the girls'
  velocities to the mean velocity of all 54). ``nchildren`` (54 in the demo) limits the girls registered:
  ``register.fd`` of 54 curves takes minutes in R.

To run sections 1 and 3 alone, R runs the original with :func:`r_replace_rest`'s literal substitutions:

* section 2 is skipped (wrapped in ``if (FALSE) { ... }``): its 93 monotone fits take minutes and are
  compared by their own test;
* ``children <- 1:54`` becomes ``children <- 1:nchildren`` (section 3's subset, above);
* ``deriv(...)`` becomes ``deriv.fd(...)``: fda 6.3.0 exports ``deriv.fd`` without registering it as an
  S3 method, so R's ``deriv`` is ``deriv.default``, which stops on an fd ("invalid variable names", measured); the port
  calls ``deriv_fd`` as R's ``deriv.fd``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# the R expressions giving, after the demo's sections 1 and 3, the same results as run_rest
R_RESULTS_REST = {
    "hgtmfd": "hgtmfd$coefs",
    "hgtffd": "hgtffd$coefs",
    "hgtmhat": "hgtmhat",
    "velmhat": "velmhat",
    "accmhat": "accmhat",
    "hgtfhat": "hgtfhat",
    "velfhat": "velfhat",
    "accfhat": "accfhat",
    "yregfd": "yregfd$coefs",
    "yregmat": "yregmat",
    "Wfd": "Wfd$coefs",
    "warpmat": "warpmat",
}


def r_replace_rest(nchildren: int = 54) -> dict[str, str]:
    """The literal substitutions R runs for sections 1 and 3 alone, ``nchildren`` girls registered (docstring)."""
    return {
        "### 2.  Smooth the data monotonically  ": "if (FALSE) {",
        "### 3.  Register the velocity curves for the girls": "}",
        "children <- 1:54": f"children <- 1:{nchildren}",
        "deriv(mean.fd(hgtffd),  1)": "deriv.fd(mean.fd(hgtffd),  1)",
        "deriv(hgtffd[children], 1)": "deriv.fd(hgtffd[children], 1)",
    }


# the R expressions giving, after the demo's section 2, the same results
R_RESULTS = {"cvecm": "cvecm", "betam": "betam", "RMSEm": "RMSEm", "cvecf": "cvecf", "betaf": "betaf", "RMSEf": "RMSEf"}


def load_data() -> dict[str, Any]:
    """``growth`` (age, hgtm, hgtf) from R's fda."""
    from . import r_data

    g = r_data("growth")
    return {k: np.asarray(g[k], dtype=float) for k in ("age", "hgtm", "hgtf")}


def _fit(age: Any, hgt: Any, growfdpar: Any, wgt: Any, zmat: Any) -> tuple[Any, Any, float, Any]:
    smooth_list = rfda.smooth_monotone(age, hgt, growfdpar, wgt, zmat, conv=0.001, dbglev=0, inprod="r")
    wfd = smooth_list.wfd  # Wfd <- smoothList$Wfdobj
    beta = smooth_list.beta  # beta <- smoothList$beta
    hgthat = beta[0, 0] + beta[1, 0] * rfda.eval_monfd(age, wfd)[:, 0]  # beta[1] + beta[2]*monfn(age, Wfd)
    rmse = float(np.sqrt(np.mean((hgt - hgthat) ** 2 * wgt) / np.mean(wgt)))
    return rfda.coefs_to_r(wfd)[:, 0], beta[:, 0], rmse, smooth_list.flist[0]


def run(data: dict[str, Any], children: tuple[int, int] | None = None) -> dict[str, Any]:
    """The demo's section 2; ``children=(nm, nf)`` runs only the first nm boys and nf girls."""
    from matplotlib.figure import Figure

    age, hgtm, hgtf = data["age"], data["hgtm"], data["hgtf"]
    nage = age.size  # (nage <- length(age))
    ncasem, ncasef = (hgtm.shape[1], hgtf.shape[1]) if children is None else children
    rng = (float(age.min()), float(age.max()))  # rng = range(age)
    agefine = np.linspace(rng[0], rng[1], 101)  # agefine <- seq(ageRng[1],ageRng[2],length=101)
    norder = 6  # norder <- 6
    nbasis = nage + norder - 2  # nbasis <- nage + norder - 2
    wbasis = rfda.create_bspline_basis(rng, nbasis, norder, age)  # create.bspline.basis(rng, nbasis, norder, age)
    cvec0 = np.zeros((nbasis, 1))  # cvec0 <- matrix(0,nbasis,1)
    wfd0 = rfda.fd(cvec0, wbasis)  # Wfd0 <- fd(cvec0, wbasis)
    lfdobj = 3  # Lfdobj <- 3
    lambda_ = 10 ** (-0.5)  # lambda <- 10^(-0.5)
    # growfdPar <- fdPar(Wfd0, Lfdobj, lambda): W0's coefficients are zeros, the fdpar's default start
    growfdpar = rfda.fdpar(wfd0, lfdobj, lambda_)
    zmat = np.ones((nage, 1))  # zmat <- matrix(1,nage,1)
    wgt = np.ones(nage)  # wgt <- rep(1,nage)
    out: dict[str, Any] = {}
    figures = []
    for sex, hgt_all, ncase in (("m", hgtm, ncasem), ("f", hgtf, ncasef)):
        cvec = np.zeros((nbasis, ncase))  # cvecm <- matrix(0, nbasis, ncasem)
        beta = np.zeros((2, ncase))  # betam <- matrix(0, 2, ncasem)
        rmse = np.zeros((1, ncase))  # RMSEm <- matrix(0, 1, ncasem)
        for icase in range(ncase):  # for (icase in children)
            cvec[:, icase], beta[:, icase], rmse[0, icase], _ = _fit(age, hgt_all[:, icase], growfdpar, wgt, zmat)
        out[f"cvec{sex}"], out[f"beta{sex}"], out[f"RMSE{sex}"] = cvec, beta, rmse
        for i in range(ncase):  # the demo's four panels per child
            wfd = rfda.fd(cvec[:, i], wbasis)  # Wfd <- fd(cvecm[,i],wbasis)
            b = beta[:, i]
            hgtfit = b[0] + b[1] * rfda.eval_monfd(age, wfd)[:, 0]
            hgthat = b[0] + b[1] * rfda.eval_monfd(agefine, wfd)[:, 0]
            velhat = b[1] * rfda.eval_monfd(agefine, wfd, 1)[:, 0]
            acchat = b[1] * rfda.eval_monfd(agefine, wfd, 2)[:, 0]
            fig = Figure(figsize=(8, 6), layout="constrained")
            ax = fig.subplots(2, 2).ravel()
            ax[0].plot(age, hgt_all[:, i], "o")
            ax[0].plot(agefine, hgthat, color="red")
            ax[0].set_ylim(60, 200)
            ax[0].set_title(f"Height for {'male' if sex == 'm' else 'female'} {i + 1}")
            resi = hgt_all[:, i] - hgtfit
            ind = (resi >= -0.7) & (resi <= 0.7)
            ax[1].plot(age[ind], resi[ind], "o-")
            ax[1].set_ylim(-0.7, 0.7)
            ax[1].axhline(0, linestyle="--")
            ax[1].set_title("Residuals")
            ind = (velhat >= 0) & (velhat <= 20)
            ax[2].plot(agefine[ind], velhat[ind])
            ax[2].set_ylim(0, 20)
            ax[2].set_title("Velocity")
            ind = (acchat >= -6) & (acchat <= 6)
            ax[3].plot(agefine[ind], acchat[ind])
            ax[3].set_ylim(-6, 6)
            ax[3].axhline(0, linestyle="--")
            ax[3].set_title("Acceleration")
            figures.append(fig)
    out["figures"] = figures
    return out


def _panels(
    figure_cls: Any, title: str, age: Any, hgt: Any, fit: Any, agefine: Any, hat: Any, vel: Any, acc: Any
) -> Any:
    """Section 1's four panels for one child: data and smooth, residuals, velocity, acceleration."""
    fig = figure_cls(figsize=(8, 6), layout="constrained")
    ax = fig.subplots(2, 2).ravel()
    ax[0].plot(age, hgt, "o")  # plot(age, hgtm[,i], ylim=c(60,200), ...)
    ax[0].plot(agefine, hat, color="red")  # lines(agefine, hgtmhat[,i], col=2)
    ax[0].set(ylim=(60, 200), xlabel="Years", title=title)
    resi = hgt - fit  # resi <- hgtm[,i] - hgtmfit[,i]
    ind = (resi >= -0.7) & (resi <= 0.7)  # ind  <- resi >= -.7 & resi <= .7
    ax[1].plot(age[ind], resi[ind], "o-")
    ax[1].set(ylim=(-0.7, 0.7), xlabel="Years", title="Residuals")
    ax[1].axhline(0, linestyle="--")
    ind = (vel >= 0) & (vel <= 20)  # ind <- velmhat[,i] >= 0 & velmhat[,i] <= 20
    ax[2].plot(agefine[ind], vel[ind])
    ax[2].set(ylim=(0, 20), xlabel="Years", title="Velocity")
    ax[2].axhline(0, linestyle="--")
    ind = (acc >= -6) & (acc <= 6)  # ind <- accmhat[,i] >= -6 & accmhat[,i] <= 6
    ax[3].plot(agefine[ind], acc[ind])
    ax[3].set(ylim=(-6, 6), xlabel="Years", title="Acceleration")
    ax[3].axhline(0, linestyle="--")
    return fig


def run_rest(data: dict[str, Any], nchildren: int = 54, inprod: str = "r", hgtffd: Any = None) -> dict[str, Any]:
    """The demo's sections 1 and 3, the first ``nchildren`` girls registered; ``hgtffd`` replaces the girls' smooth.

    Examples
    --------
    >>> import numpy as np
    >>> age = np.array([1.0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 16, 18])
    >>> hgt = np.column_stack([70 + 6 * age + k for k in range(3)])
    >>> out = run_rest({"age": age, "hgtm": hgt, "hgtf": hgt}, nchildren=2)
    >>> out["warpmat"].shape
    (101, 2)
    """
    from matplotlib.figure import Figure

    age, hgtm, hgtf = data["age"], data["hgtm"], data["hgtf"]
    ncasem, ncasef = hgtm.shape[1], hgtf.shape[1]  # (ncasem <- ncol(hgtm)); (ncasef <- ncol(hgtf))
    age_rng = (float(age.min()), float(age.max()))  # (ageRng <- range(age))
    agefine = np.linspace(age_rng[0], age_rng[1], 101)  # agefine <- seq(ageRng[1],ageRng[2],length=101)
    rng = age_rng  # rng = range(age)
    # --- section 1
    knots = age  # knots  <- growth$age
    norder = 6  # norder <- 6
    nbasis = knots.size + norder - 2  # nbasis <- length(knots) + norder - 2
    hgtbasis = rfda.create_bspline_basis(rng, nbasis, norder, knots)  # create.bspline.basis(range(knots), ...)
    growfdpar = rfda.fdpar(hgtbasis, 4, 1e-2)  # Lfdobj <- 4; lambda <- 1e-2; fdPar(hgtbasis, Lfdobj, lambda)
    hgtmfd = rfda.smooth_basis(age, hgtm, growfdpar, inprod=inprod).fd  # smooth.basis(growth$age, growth$hgtm, ...)$fd
    if hgtffd is None:
        hgtffd = rfda.smooth_basis(age, hgtf, growfdpar, inprod=inprod).fd  # smooth.basis(..., growth$hgtf, ...)$fd
    out: dict[str, Any] = {"hgtmfd": rfda.coefs_to_r(hgtmfd), "hgtffd": rfda.coefs_to_r(hgtffd)}
    figures = []
    for sex, word, hgt_all, fdobj, ncase in (
        ("m", "male", hgtm, hgtmfd, ncasem),
        ("f", "female", hgtf, hgtffd, ncasef),
    ):
        fit = rfda.eval_fd(age, fdobj)  # hgtmfit <- eval.fd(age,     hgtmfd)
        hat = rfda.eval_fd(agefine, fdobj)  # hgtmhat <- eval.fd(agefine, hgtmfd)
        vel = rfda.eval_fd(agefine, fdobj, 1)  # velmhat <- eval.fd(agefine, hgtmfd, 1)
        acc = rfda.eval_fd(agefine, fdobj, 2)  # accmhat <- eval.fd(agefine, hgtmfd, 2)
        out[f"hgt{sex}hat"], out[f"vel{sex}hat"], out[f"acc{sex}hat"] = hat, vel, acc
        for i in range(ncase):  # for (i in children)
            args = (age, hgt_all[:, i], fit[:, i], agefine, hat[:, i], vel[:, i], acc[:, i])
            figures.append(_panels(Figure, f"Height for {word} {i + 1}", *args))
    # --- section 3
    nbasisw = 15  # nbasisw <- 15
    norderw = 5  # norder  <- 5
    basisw = rfda.create_bspline_basis(rng, nbasisw, norderw)  # basisw  <- create.bspline.basis(rng, nbasisw, norder)
    children = list(range(nchildren))  # children <- 1:54; nchildren <- length(children)
    agefine = np.linspace(1, 18, 101)  # agefine <- seq(1, 18, len=101)
    y0fd = rfda.deriv_fd(rfda.mean_fd(hgtffd), 1)  # y0fd <- deriv(mean.fd(hgtffd),  1): the mean of all girls
    yfd = rfda.deriv_fd(hgtffd[children], 1)  # yfd  <- deriv(hgtffd[children], 1)
    y0vec = rfda.eval_fd(agefine, y0fd)[:, 0]  # y0vec <- eval.fd(agefine, y0fd)
    yvec = rfda.eval_fd(agefine, yfd)  # yvec  <- eval.fd(agefine, yfd)
    coef0 = np.zeros((nbasisw, nchildren))  # coef0 <- matrix(0,nbasisw,length(children))
    wfd0 = rfda.fd(coef0, basisw)  # Wfd0  <- fd(coef0, basisw)
    wfdpar = rfda.fdpar(wfd0, 2, 1.0)  # lambda <- 1; WfdPar <- fdPar(Wfd0, 2, lambda)
    reglist = rfda.register_fd(y0fd, yfd, wfdpar, inprod=inprod)  # reglist <- register.fd(y0fd, yfd, WfdPar)
    yregfd = reglist.regfd  # yregfd  <- reglist$regfd
    yregmat = rfda.eval_fd(agefine, yregfd)  # yregmat <- eval.fd(agefine, yregfd)
    wfd = reglist.Wfd  # Wfd     <- reglist$Wfd
    warpmat = rfda.eval_monfd(agefine, wfd)  # warpmat <- eval.monfd(agefine, Wfd)
    warpmat = 1 + 17 * warpmat / warpmat[100]  # 1 + 17*warpmat/(matrix(1,101,1)%*%warpmat[101,])
    for i in range(nchildren):  # for (i in children): two panels per girl
        fig = Figure(figsize=(8, 4), layout="constrained")
        ax = fig.subplots(1, 2)
        ax[0].plot(agefine, yvec[:, i])  # plot (agefine, yvec[,i], type="l", ylim=c(0,20), ...)
        ax[0].plot(agefine, y0vec, "--", color="red")  # lines(agefine, y0vec, lty=2, col=2)
        ax[0].plot(agefine, yregmat[:, i], color="green")  # lines(agefine, yregmat[,i],  col=3)
        ax[0].set(ylim=(0, 20), xlabel="Year", ylabel="Velocity", title=f"Case {i + 1}")
        ax[1].plot(agefine, warpmat[:, i])  # plot (agefine, warpmat[,i], type="l", ...)
        ax[1].axline((0, 0), slope=1, linestyle="--")  # abline(0,1,lty=2)
        ax[1].set(xlabel="Clock year", ylabel="Biological Year")
        figures.append(fig)
    out.update(yregfd=rfda.coefs_to_r(yregfd), yregmat=yregmat, Wfd=rfda.coefs_to_r(wfd), warpmat=warpmat)
    out["figures"] = figures
    return out
