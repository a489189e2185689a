"""fda 6.3.0 ``demo/handwrit.pda.R`` in Python: principal differential analysis of handwriting.

Line for line; R's lines are quoted in the comments. The demo fits the
bivariate system twice: with ``pdaParlist = list(pdaPar)`` each equation has
one weight per variable (a first-order system), then with
``pdaParlist = list(pdaPar, pdaPar)`` two (the second-order system).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mocapfda import rfda

# bwtlistout[[i]][[k]][[j]]$fd for the second fit, and the residuals
R_RESULTS = {
    "Xfd": "Xfd$coefs",
    "Yfd": "Yfd$coefs",
    "bwt": "sapply(1:2, function(i) sapply(1:2, function(k) sapply(1:2, function(j) bwtlistout[[i]][[k]][[j]]$fd$coefs)))",
    "res1": "reslist[[1]]$coefs",
    "res2": "reslist[[2]]$coefs",
}


def load_data() -> dict[str, Any]:
    """``handwrit`` (1401 x 20 x 2) from R's fda."""
    from . import r_data

    return {"handwrit": np.asarray(r_data("handwrit"), dtype=float)}


def _plot_weights(bwtlistout: list[Any], j: int) -> Any:
    """R's par(mfrow=c(2,2)); plot(bwtfd11) ... with the demo's titles."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 6), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    titles = [
        ("Weight for variable X in equation 1", 0, 0),
        ("Weight for variable Y in equation 1", 1, 0),
        ("Weight for variable X in equation 2", 0, 1),
        ("Weight for variable Y in equation 2", 1, 1),
    ]
    for ax, (title, i, k) in zip(axes, titles, strict=True):
        rfda.plot_fd(bwtlistout[i][k][j], axes=ax)  # bwtfd_ik = bwtlistout[[i]][[k]][[j]]$fd
        ax.set_title(title)
    return fig


def _plot_residuals(reslist: list[Any]) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 6), layout="constrained")
    for ax, res, name in zip(fig.subplots(2, 1), reslist, "XY", strict=True):
        rfda.plot_fd(res, axes=ax)  # plot(reslist[[1]])
        ax.set_title(f"Residual function for variable {name}")
    return fig


def run(data: dict[str, Any], curves: tuple[Any, Any] | None = None) -> dict[str, Any]:
    """The demo; ``curves=(Xfd, Yfd)`` skips its two smooth.basis calls (2 x ~2 minutes here at 505
    basis functions and 1401 points) and analyses the curves given, e.g. R's own."""
    fdaarray = data["handwrit"]  # fdaarray = handwrit
    fdatime = np.linspace(0, 2.3, 1401)  # fdatime <- seq(0, 2.3, len=1401)
    fdarange = (0.0, 2.3)  # fdarange <- c(0, 2.3)
    breaks = np.linspace(0, 2.3, 501)  # breaks = seq(0,2.3,length.out=501)
    norder = 6  # norder = 6
    fdabasis = rfda.create_bspline_basis(fdarange, norder=norder, breaks=breaks)
    fdapar = rfda.fdpar(fdabasis, rfda.int2lfd(4), 1e-8)  # fdaPar = fdPar(fdabasis,int2Lfd(4),1e-8)
    if curves is None:
        xfd = rfda.smooth_basis(fdatime, fdaarray[:, :, 0], fdapar, inprod="r").fd  # Xfd = smooth.basis(...)$fd
        yfd = rfda.smooth_basis(fdatime, fdaarray[:, :, 1], fdapar, inprod="r").fd  # Yfd = smooth.basis(...)$fd
    else:
        xfd, yfd = curves
    xfdlist = [xfd, yfd]  # xfdlist = list(Xfd, Yfd)
    nbasis = 51  # nbasis = 51
    fdabasis2 = rfda.create_bspline_basis(fdarange, norder=norder, nbasis=nbasis)
    pdapar = rfda.fdpar(fdabasis2, 1, 1e-8)  # pdaPar = fdPar(fd(matrix(0,nbasis,1),fdabasis2),1,1e-8)
    figures = []
    # first fit: pdaParlist = list(pdaPar); bwtlist = list(list(pdaParlist,pdaParlist), list(...))
    pdaparlist = [pdapar]
    bwtlist = [[pdaparlist, pdaparlist], [pdaparlist, pdaparlist]]
    pdalist = rfda.pda_fd(xfdlist, bwtlist, inprod="r")  # pdaList = pda.fd(xfdlist, bwtlist)
    figures.append(_plot_weights(pdalist.bwtlist, 0))  # type: ignore[arg-type]
    figures.append(_plot_residuals(pdalist.resfdlist))  # reslist = pdaList$resfdlist
    # second fit: pdaParlist = list(pdaPar, pdaPar)
    pdaparlist = [pdapar, pdapar]
    bwtlist = [[pdaparlist, pdaparlist], [pdaparlist, pdaparlist]]
    pdalist = rfda.pda_fd(xfdlist, bwtlist, inprod="r")
    bwtlistout = pdalist.bwtlist  # bwtlistout = pdaList$bwtlist
    figures.append(_plot_weights(bwtlistout, 0))  # type: ignore[arg-type]
    figures.append(_plot_weights(bwtlistout, 1))  # type: ignore[arg-type]
    reslist = pdalist.resfdlist  # reslist = pdaList$resfdlist
    figures.append(_plot_residuals(reslist))
    # R's sapply order: coefficient, j (order), k (variable), i (equation)
    bwt = np.stack(
        [
            np.stack(
                [np.stack([rfda.coefs_to_r(bwtlistout[i][k][j])[:, 0] for j in range(2)], axis=1) for k in range(2)],
                axis=2,
            )  # type: ignore[index]
            for i in range(2)
        ],
        axis=3,
    )
    return {
        "Xfd": rfda.coefs_to_r(xfd),
        "Yfd": rfda.coefs_to_r(yfd),
        "bwt": bwt,
        "res1": rfda.coefs_to_r(reslist[0]),
        "res2": rfda.coefs_to_r(reslist[1]),
        "figures": figures,
    }
