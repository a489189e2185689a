"""fda 6.3.0 ``demo/pinch.R`` in Python: pinch-force curves, smoothing, f-PCA with varimax.

Line for line; R's lines are quoted in the comments. The eigenvalue plot's
``abline(lsfit(...))`` is the least-squares line of log10 eigenvalues 4..19.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

R_RESULTS = {
    "pinchfd": "pinchfd$coefs",
    "harmonics": "pinchpca.fd$harmonics$coefs",
    "values": "pinchpca.fd$values",
    "scores": "pinchpca.fd$scores",
    "varprop": "pinchpca.fd$varprop",
    "rotmat": "pinchpca.fd$rotmat",
}


def load_data() -> dict[str, Any]:
    """``pinch`` (151 x 20) from R's fda."""
    from . import r_data

    return {"pinch": np.asarray(r_data("pinch"), dtype=float)}


def run(data: dict[str, Any]) -> dict[str, Any]:
    from matplotlib.figure import Figure

    pinchmat = data["pinch"]  # pinchmat <- pinch
    pinchtime = np.linspace(0, 150, 151) / 600  # pinchtime <- seq(0,150,len=151)/600
    pinchrange = (0.0, 0.25)  # pinchrange <- c(0,0.25)
    nbasis = 153  # nbasis <- 153
    norder = 4  # norder <- 4
    pinchbasis = rfda.create_bspline_basis(pinchrange, nbasis, norder)
    lambda_ = 1e-6  # lambda <- 1e-6
    pinchfdpar = rfda.fdpar(pinchbasis, 2, lambda_)
    pinchfd = rfda.smooth_basis(pinchtime, pinchmat, pinchfdpar, inprod="r").fd  # smooth.basis(...)$fd
    # names(pinchfd$fdnames) <- c("Arg. No.", "Replicates", "Force (N)")
    pinchfd = rfda.with_fdnames(pinchfd, ["Arg. No.", "Replicates", "Force (N)"])
    fig_curves = rfda.plot_fd(pinchfd)  # plot(pinchfd)
    fig_curves.axes[0].set_title("Pinch Force Curves")  # title("Pinch Force Curves")
    rfda.plotfit_fd(pinchmat, pinchtime, pinchfd)  # plotfit.fd(pinchmat, pinchtime, pinchfd)
    rfda.plotfit_fd(pinchmat, pinchtime, pinchfd, residual=True, sortwrd=True)
    lambda_ = 1e-4  # lambda <- 1e-4
    pcafdpar = rfda.fdpar(pinchbasis, 2, lambda_)
    pinchpca = rfda.pca_fd(pinchfd, nharm=3, harmfdpar=pcafdpar, inprod="r")
    pinchpca = rfda.varmx_pca_fd(pinchpca)  # pinchpca.fd <- varmx.pca.fd(pinchpca.fd)
    fig_pca = rfda.plot_pca_fd(pinchpca)  # plot.pca.fd(pinchpca.fd)
    pincheigvals = pinchpca.values  # pincheigvals <- pinchpca.fd[[2]]
    # varmx.pca.fd replaced the eigenvalues by the 3 rotated variances, so R's pincheigvals[1:19] is
    # 3 numbers and 16 NA: R plots the 3, and its lsfit(4:19, ...) on 16 NA stops the demo with an error
    # ("0 responses"). The port draws the same points and, like R, has no line to draw.
    padded = np.full(19, np.nan)
    padded[: min(19, pincheigvals.size)] = pincheigvals[:19]
    fig_eig = Figure()
    ax = fig_eig.subplots()
    ax.plot(np.arange(1, 20), np.log10(padded), "o-")
    ax.set_xlabel("Eigenvalue Number")
    ax.set_ylabel("Log 10 Eigenvalue")
    tail = np.log10(padded[3:19])
    if np.isfinite(tail).sum() >= 2:  # abline(lsfit(4:19, log10(pincheigvals[4:19])), lty=2)
        ok = np.isfinite(tail)
        slope, intercept = np.polyfit(np.arange(4, 20)[ok], tail[ok], 1)
        ax.axline((0, intercept), slope=slope, linestyle="--")
    return {
        "pinchfd": rfda.coefs_to_r(pinchfd),
        "harmonics": rfda.coefs_to_r(pinchpca.harmonics),
        "values": pinchpca.values,
        "scores": pinchpca.scores,
        "varprop": pinchpca.varprop,
        "rotmat": pinchpca.rotmat,
        "figures": [fig_curves, fig_pca, fig_eig],
    }
