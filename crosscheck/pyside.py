"""The mocapfda side of every case and of your analysis: the same steps as :mod:`crosscheck.rside`.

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

from typing import TYPE_CHECKING

import numpy as np

from crosscheck.cases import BasisCase, CaseInputs, FitCase

if TYPE_CHECKING:
    from crosscheck.analysis import Analysis

__all__ = ["py_basis_case", "py_fit_case", "run_mocapfda"]


def run_mocapfda(spec: Analysis, mode: str, *, varimax: bool = False) -> dict[str, np.ndarray | None]:
    """mocapfda on an analysis in one ``inprod`` mode, every array in R's layout.

    The keys are those of :func:`crosscheck.rside.run_r` (and ``r_fit_case``):
    ``coefs``, ``df``, ``gcv`` (``None`` when the fit interpolates),
    ``values_on_grid``, ``pca_values``, ``varprop``, ``harmonics``,
    ``harmonics_on_grid``, ``scores``, ``filtered``; ``filtered_fpcafilter``
    where the filter applies (no harmonic penalty or basis of its own); with
    ``varimax``, ``varmx_harmonics`` and ``varmx_scores``.
    """
    from mocapfda import rfda
    from mocapfda.filter import FPCAFilter

    fit, pca = spec.fit(mode)
    t = spec.argvals
    harm = np.asarray(rfda.eval_fd(t, pca.harmonics), dtype=float)
    scores = np.asarray(pca.scores, dtype=float)
    mean = np.asarray(rfda.eval_fd(t, pca.meanfd), dtype=float)
    # R's side's formula: mean (when centred) + scores @ harmonics on the grid
    if harm.ndim == 2:
        filtered = harm @ scores.T
    else:  # a curve's score on a mode: the sum over variables (R's harmscr)
        filtered = np.einsum("phv,nh->pnv", harm, scores.sum(axis=2))
    if spec.centerfns:
        filtered = filtered + mean
    out: dict[str, np.ndarray | None] = {
        "coefs": rfda.coefs_to_r(fit.fd),
        "df": np.atleast_1d(float(fit.df)),
        "gcv": None if fit.gcv is None else np.asarray(fit.gcv, dtype=float),
        "values_on_grid": np.asarray(rfda.eval_fd(t, fit.fd), dtype=float),
        "pca_values": np.asarray(pca.values, dtype=float),
        "varprop": np.asarray(pca.varprop, dtype=float),
        "harmonics": rfda.coefs_to_r(pca.harmonics),
        "harmonics_on_grid": harm,
        "scores": scores,
        "filtered": filtered,
    }
    if spec.filter_applies:
        filt = FPCAFilter(n_components=spec.nharm, centering=spec.centerfns, integration=mode)
        out["filtered_fpcafilter"] = np.asarray(rfda.eval_fd(t, filt.fit_transform(fit.fd)), dtype=float)
    if varimax:
        rot = rfda.varmx_pca_fd(pca)
        out["varmx_harmonics"] = rfda.coefs_to_r(rot.harmonics)
        out["varmx_scores"] = np.asarray(rot.scores, dtype=float)
    return out


def py_fit_case(case: FitCase, inputs: CaseInputs, mode: str) -> dict[str, np.ndarray]:
    """Run mocapfda on a fit case (see :func:`crosscheck.rside.r_fit_case` for the keys)."""
    out = run_mocapfda(case.analysis(inputs), mode, varimax=case.varimax)
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def py_basis_case(case: BasisCase, mode: str) -> dict[str, np.ndarray]:
    """mocapfda's Gram (``inprod``, ``eval_penalty(., 0)``) and default-operator penalty."""
    from mocapfda import rfda

    basis = case.basis.make(case.basis.rangeval or (0.0, 1.0))
    default_lfd = rfda.fdpar(basis).lfd
    return {
        "gram_inprod": np.asarray(rfda.inprod(basis, basis, inprod=mode), float),
        "gram_penalty": np.asarray(rfda.eval_penalty(basis, 0, inprod=mode), float),
        "penalty_default": np.asarray(rfda.eval_penalty(basis, default_lfd, inprod=mode), float),
    }
