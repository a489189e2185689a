"""fda 6.3.0 ``demo/growth.R``, section 2 (monotone smoothing of the Berkeley heights) in Python.

Line for line (R's lines in the comments), the male and the female loops;
``children`` limits the loops to some children (the demo runs all 39 + 54,
minutes in R as here). Section 1 (unconstrained smoothing) and section 3
(registration) use functions ported and cross-checked elsewhere.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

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
