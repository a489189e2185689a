"""R-fda-compatible functional data core on scikit-fda objects.

Names are R fda's in snake_case (``smooth.basis`` -> :func:`smooth_basis`,
``pca.fd`` -> :func:`pca_fd`, ...). Arrays that R lays out points x curves
(x variables) keep that layout here; every fd object in and out is a
scikit-fda ``FDataBasis`` (several variables: over a ``VectorValuedBasis`` of
identical bases; see :func:`coefs_to_r` and :func:`fd_from_r`).

Integrals come in two modes, chosen by ``inprod=``: ``"exact"`` (closed forms
and exact quadrature; the default, more accurate than R) and ``"r"`` (R fda
6.3.0's own numerical scheme, to reproduce R's numbers).

Namespace rule: R fda's functions live here, in ``mocapfda.rfda``, and only
here; the top-level ``mocapfda`` package holds the motion-capture pipeline and
none of them (``from mocapfda import rfda``). Every function R fda 6.3.0
exports is listed in ``docs/porting.md`` (ported, ported with differences,
planned, or not ported and why; generated from ``_porting.PORTING``). Asking
this module for an R function it lacks (``rfda.fRegress``, ``rfda.fdPar``)
raises an AttributeError that names the port or the reason and points to that
table; R's dotted names reach their port by ``getattr(rfda, "smooth.basis")``.
"""

from __future__ import annotations

from ._aliases import R_NAMES, r_names
from ._bands import BootstrapBand, bootstrap_fregress_bands, bootstrap_mean_band
from ._bases import (
    DropIndBasis,
    basis_matrix,
    create_bspline_basis,
    create_constant_basis,
    create_fourier_basis,
    create_monomial_basis,
)
from ._bifd import Bifd, cor_fd, eval_bifd, var_fd
from ._data2fd import data2fd, smooth_basis_par
from ._fdops import (
    center_fd,
    deriv_fd,
    eval_basis,
    eval_fd,
    eval_penalty,
    inprod,
    mean_fd,
    predict_fd,
    project_basis,
    std_fd,
)
from ._fdpar import FdPar, fdpar
from ._fregress import BifdPar, FRegress, FRegressCV, Linmod, bifdpar, fregress, fregress_cv, fregress_stderr, linmod
from ._lambda import LambdaChoice, lambda2gcv, optimise_lambda
from ._layout import coefs_to_r, fd_from_r
from ._lfd import harmonic_acceleration, int2lfd, lfd, vec2lfd
from ._pca import PcaFd, pca_fd, varmx_pca_fd
from ._perm import FPermFd, TPermFd, fperm_fd, fstat_fd, tperm_fd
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
    "BootstrapBand",
    "bootstrap_fregress_bands",
    "bootstrap_mean_band",
    "FPermFd",
    "TPermFd",
    "fperm_fd",
    "fstat_fd",
    "tperm_fd",
    "BifdPar",
    "FRegress",
    "FRegressCV",
    "Linmod",
    "bifdpar",
    "fregress",
    "fregress_cv",
    "fregress_stderr",
    "linmod",
    "R_NAMES",
    "Bifd",
    "DropIndBasis",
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
    "cor_fd",
    "create_bspline_basis",
    "create_constant_basis",
    "create_fourier_basis",
    "create_monomial_basis",
    "data2fd",
    "deriv_fd",
    "eval_basis",
    "eval_bifd",
    "eval_fd",
    "eval_penalty",
    "fd_from_r",
    "fdpar",
    "harmonic_acceleration",
    "inprod",
    "int2lfd",
    "lambda2gcv",
    "landmarkreg",
    "lfd",
    "mean_fd",
    "optimise_lambda",
    "pca_fd",
    "plot_pca_fd",
    "plotfit_fd",
    "predict_fd",
    "project_basis",
    "r_names",
    "register_fd",
    "smooth_basis",
    "smooth_basis_par",
    "smooth_morph",
    "std_fd",
    "var_fd",
    "varmx_pca_fd",
    "vec2lfd",
]

# issue 25: the rest of R fda's analyses (monotone and positive smoothing, CCA, small helpers, plots)
# and the porting table behind the AttributeError for what R has and mocapfda lacks
from ._cca import CcaFd, cca_fd, varmx_cca_fd
from ._fdextra import df2lambda, fd, fd2list, lambda2df, sd_fd, smooth_fdpar, with_fdnames
from ._monsmooth import FitState, SmoothMonotone, SmoothPos, eval_monfd, eval_posfd, smooth_monotone, smooth_pos
from ._odesolv import OdeSolv, odesolv
from ._pda import FixedWeight, PdaFd, fixed_weight, pda_fd
from ._plots2 import plot_cca_fd, plot_fd, plotreg_fd, plotscores
from ._porting import missing_attribute as _missing_attribute
from ._porting import resolve as _resolve

__all__ += [
    "CcaFd",
    "FitState",
    "PdaFd",
    "SmoothMonotone",
    "SmoothPos",
    "cca_fd",
    "df2lambda",
    "eval_monfd",
    "eval_posfd",
    "fd",
    "fd2list",
    "lambda2df",
    "pda_fd",
    "plot_cca_fd",
    "plot_fd",
    "plotreg_fd",
    "plotscores",
    "sd_fd",
    "smooth_fdpar",
    "smooth_monotone",
    "smooth_pos",
    "varmx_cca_fd",
    "with_fdnames",
]
__all__ += ["FixedWeight", "fixed_weight", "OdeSolv", "odesolv"]


def __getattr__(name: str) -> object:
    """R's dotted names reach their port (``getattr(rfda, "smooth.basis")``); an R function that is not
    here is an AttributeError that says so and points to the porting table (docs/porting.md)."""
    defined = set(globals())
    target = _resolve(name, defined)
    if target is not None:
        return globals()[target]
    raise AttributeError(_missing_attribute(name, defined))
