"""The mocapfda side of every case: the same steps as :mod:`crosscheck.rside`.

Each function returns numpy arrays in R's layout under the names R's side
uses, computed with ``inprod="exact"`` or ``inprod="r"``.

Filtered curves come two ways: ``filtered`` is rebuilt from
:func:`mocapfda.rfda.pca_fd`'s output exactly as the R side rebuilds it from
``pca.fd``'s (mean when centred + scores @ harmonics); ``filtered_fpcafilter``
is :class:`mocapfda.FPCAFilter` (fitted on the smoothed curves, keeping
``nharm`` modes), only for cases without a harmonic penalty, which the filter
does not have. R's side of both is the same array.

Examples
--------
>>> from crosscheck.cases import BASIS_CASES
>>> mats = py_basis_case(BASIS_CASES[0], "exact")  # Fourier(19) on [0, 1]
>>> sorted(mats)
['gram_inprod', 'gram_penalty', 'penalty_default']
>>> bool(np.allclose(mats["gram_inprod"], np.eye(19), atol=1e-13))  # orthonormal, exactly
True
"""

from __future__ import annotations

import numpy as np
from skfda.representation.basis import Basis

from crosscheck.cases import BasisCase, BasisSpec, CaseInputs, FitCase

__all__ = ["make_basis", "py_basis_case", "py_fit_case"]


def make_basis(spec: BasisSpec, rangeval: tuple[float, float]) -> Basis:
    """The scikit-fda basis R's ``create.*.basis(rangeval, nbasis[, norder])`` means."""
    from mocapfda.rfda import create_bspline_basis, create_fourier_basis

    if spec.kind == "fourier":
        return create_fourier_basis(rangeval, spec.nbasis)
    return create_bspline_basis(rangeval, spec.nbasis, spec.norder)


def _filtered_from_pca(case: FitCase, pca, argvals: np.ndarray) -> np.ndarray:
    """Mean (when centred) + scores @ harmonics on the grid: R's side's formula."""
    from mocapfda import rfda

    harm = np.asarray(rfda.eval_fd(argvals, pca.harmonics), dtype=float)
    scores = np.asarray(pca.scores, dtype=float)
    mean = np.asarray(rfda.eval_fd(argvals, pca.meanfd), dtype=float)
    if harm.ndim == 2:
        out = harm @ scores.T
    else:
        total = scores.sum(axis=2)  # a replication's score on a mode: sum over variables
        out = np.einsum("phv,nh->pnv", harm, total)
    return out + mean if case.centerfns else out


def _filtered_by_fpcafilter(case: FitCase, fit_fd, argvals: np.ndarray, mode: str) -> np.ndarray:
    """:class:`mocapfda.FPCAFilter` keeping ``nharm`` modes, on the smoothed curves."""
    from mocapfda import rfda
    from mocapfda.filter import FPCAFilter

    filt = FPCAFilter(n_components=case.nharm, centering=case.centerfns, integration=mode)
    return np.asarray(rfda.eval_fd(argvals, filt.fit_transform(fit_fd)), dtype=float)


def py_fit_case(case: FitCase, inputs: CaseInputs, mode: str) -> dict[str, np.ndarray]:
    """Run mocapfda on a fit case (see :func:`crosscheck.rside.r_fit_case` for the keys)."""
    from mocapfda import rfda

    basis = make_basis(case.basis, inputs.rangeval)
    fit = rfda.smooth_basis(
        inputs.argvals,
        inputs.y,
        rfda.fdpar(basis, lambda_=case.smooth_lambda),
        inprod=mode,
    )
    pca = rfda.pca_fd(
        fit.fd,
        nharm=case.nharm,
        harmfdpar=rfda.fdpar(basis, lambda_=case.pca_lambda),
        centerfns=case.centerfns,
        inprod=mode,
    )
    argvals = np.asarray(inputs.argvals, float)
    out: dict[str, np.ndarray] = {
        "coefs": rfda.coefs_to_r(fit.fd),
        "df": np.atleast_1d(fit.df),
        "gcv": np.asarray(fit.gcv, float),
        "values_on_grid": np.asarray(rfda.eval_fd(argvals, fit.fd), float),
        "pca_values": np.asarray(pca.values, float),
        "varprop": np.asarray(pca.varprop, float),
        "harmonics": rfda.coefs_to_r(pca.harmonics),
        "harmonics_on_grid": np.asarray(rfda.eval_fd(argvals, pca.harmonics), float),
        "scores": np.asarray(pca.scores, float),
        "filtered": _filtered_from_pca(case, pca, argvals),
    }
    if case.pca_lambda == 0:  # the filter has no harmonic penalty
        out["filtered_fpcafilter"] = _filtered_by_fpcafilter(case, fit.fd, argvals, mode)
    if case.varimax:
        rot = rfda.varmx_pca_fd(pca)
        out["varmx_harmonics"] = rfda.coefs_to_r(rot.harmonics)
        out["varmx_scores"] = np.asarray(rot.scores, float)
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def py_basis_case(case: BasisCase, mode: str) -> dict[str, np.ndarray]:
    """mocapfda's Gram (``inprod``, ``eval_penalty(., 0)``) and default-operator penalty."""
    from mocapfda import rfda

    basis = make_basis(case.basis, case.basis.rangeval or (0.0, 1.0))
    default_lfd = rfda.fdpar(basis).lfd
    return {
        "gram_inprod": np.asarray(rfda.inprod(basis, basis, inprod=mode), float),
        "gram_penalty": np.asarray(rfda.eval_penalty(basis, 0, inprod=mode), float),
        "penalty_default": np.asarray(rfda.eval_penalty(basis, default_lfd, inprod=mode), float),
    }
