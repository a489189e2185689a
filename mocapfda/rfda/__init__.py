"""R-fda-compatible functional data core on scikit-fda objects.

Names are R fda's in snake_case (``smooth.basis`` -> :func:`smooth_basis`,
``pca.fd`` -> :func:`pca_fd`, ...). Arrays that R lays out points x curves
(x variables) keep that layout here; every fd object in and out is a
scikit-fda ``FDataBasis`` (several variables: over a ``VectorValuedBasis`` of
identical bases; see :func:`coefs_to_r` and :func:`fd_from_r`).

Integrals come in two modes, chosen by ``inprod=``: ``"exact"`` (closed forms
and exact quadrature; the default, more accurate than R) and ``"r"`` (R fda
6.3.0's own numerical scheme, to reproduce R's numbers).
"""

from __future__ import annotations

from ._bases import basis_matrix, create_bspline_basis, create_fourier_basis
from ._fdops import center_fd, eval_fd, eval_penalty, inprod, mean_fd, std_fd
from ._fdpar import FdPar, fdpar
from ._lambda import LambdaChoice, lambda2gcv, optimise_lambda
from ._layout import coefs_to_r, fd_from_r
from ._lfd import harmonic_acceleration
from ._pca import PcaFd, pca_fd, varmx_pca_fd
from ._plots import PlotfitFd, plot_pca_fd, plotfit_fd
from ._registration import (
    LandmarkReg,
    RegisterFd,
    landmarkreg,
    register_fd,
    smooth_morph,
)
from ._smooth import SmoothBasisResult, smooth_basis

__all__ = [
    "FdPar",
    "LambdaChoice",
    "LandmarkReg",
    "PcaFd",
    "PlotfitFd",
    "RegisterFd",
    "SmoothBasisResult",
    "basis_matrix",
    "center_fd",
    "coefs_to_r",
    "create_bspline_basis",
    "create_fourier_basis",
    "eval_fd",
    "eval_penalty",
    "fd_from_r",
    "fdpar",
    "harmonic_acceleration",
    "inprod",
    "lambda2gcv",
    "landmarkreg",
    "mean_fd",
    "optimise_lambda",
    "pca_fd",
    "plot_pca_fd",
    "plotfit_fd",
    "register_fd",
    "smooth_basis",
    "smooth_morph",
    "std_fd",
    "varmx_pca_fd",
]
