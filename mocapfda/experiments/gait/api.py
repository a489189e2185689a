"""The gait experiment (the paper's Figures 5 and 6): the experiment's API (simulated sessions -> curves -> filter -> metrics)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from skfda import FDataGrid

from mocapfda._seeds import Seed
from mocapfda.experiments._report import (
    over_seeds,
    readings,
)
from mocapfda.experiments.gait.curves import GaitSessionCurves, gait_session_curves
from mocapfda.filter import Keep, periodic_basis
from mocapfda.metrics import between_session_variance, rmse
from mocapfda.pipeline import filter_sessions

__all__ = ["GaitResult", "GaitRow", "PAPER_REDUCTION_PCT", "evaluate", "run_gait", "seeds_gait", "sweep"]


#: The paper's reported reductions of the mean between-session variance (%):
#: the mean over variables, and the two extremes it names.
PAPER_REDUCTION_PCT = {"mean": 95.76, "pelvis_y": 88.15, "knee_y": 99.59}


#: Default Fourier basis size for the 101-point session curves: 21 functions
#: (10 harmonics) represent the simulated curves (6 harmonics plus the foot's
#: nonlinear mixing) to a small fraction of a degree; the subtractive filter
#: keeps the fit residual anyway.
DEFAULT_N_BASIS = 21


@dataclass(frozen=True)
class GaitRow:
    """Metrics of one variable, averaged over subjects (see the module docstring)."""

    variable: str
    before: float
    after: float
    reduction_pct: float
    truth_rmse_before_deg: float
    truth_rmse_after_deg: float
    generating_rmse_before_deg: float
    generating_rmse_after_deg: float
    truth_rmse_session_mean_deg: float


@dataclass(frozen=True)
class GaitResult:
    """Outcome of :func:`run_gait`.

    Attributes
    ----------
    rows : tuple of GaitRow
        One per variable, in :data:`~mocapfda.simulate.gait_model.VARIABLES` order.
    mean_reduction_pct : float
        Mean of the rows' ``reduction_pct`` (the paper's 95.76 %).
    curves : GaitSessionCurves
        The simulated session curves and truths.
    filtered : ndarray, shape (n_subjects, n_sessions, n_points, 15)
        Session curves after the filter (degrees).
    settings : dict
    """

    rows: tuple[GaitRow, ...]
    mean_reduction_pct: float
    curves: GaitSessionCurves
    filtered: NDArray[np.float64]
    settings: dict = field(default_factory=dict)


def _filter(
    curves: GaitSessionCurves, *, n_components: int, centering: bool, n_basis: int, keep: Keep
) -> NDArray[np.float64]:
    # the experiment's basis: n_basis Fourier functions over the stride (its cycles are periodic)
    grid = curves.argvals
    basis = periodic_basis((grid[0], grid[-1]), n_basis)
    return filter_sessions(
        curves.sessions, grid, n_components=n_components, keep=keep, centering=centering, basis=basis
    )


def evaluate(curves: GaitSessionCurves, filtered: NDArray[np.float64]) -> tuple[tuple[GaitRow, ...], float]:
    """Per-variable metrics before and after, averaged over subjects (module docstring)."""
    # as FDataGrid: its grid fixes the layout, so many sessions of few points are accepted
    grid = curves.argvals
    before = np.array([between_session_variance(FDataGrid(s, grid), ddof=1) for s in curves.sessions])
    after = np.array([between_session_variance(FDataGrid(s, grid), ddof=1) for s in filtered])
    red = 100.0 * (before - after) / before
    tb = np.array([rmse(s, t) for s, t in zip(curves.sessions, curves.truth_markers)])
    ta = np.array([rmse(s, t) for s, t in zip(filtered, curves.truth_markers)])
    gb = np.array([rmse(s, t) for s, t in zip(curves.sessions, curves.truth_generating)])
    ga = np.array([rmse(s, t) for s, t in zip(filtered, curves.truth_generating)])
    # a yardstick: every session replaced by the mean of the sessions, the
    # closest any filter that only pulls sessions together can get
    sm = np.array([rmse(s.mean(axis=0, keepdims=True), t) for s, t in zip(curves.sessions, curves.truth_markers)])
    rows = tuple(
        GaitRow(
            variable=name,
            before=float(before[:, v].mean()),
            after=float(after[:, v].mean()),
            reduction_pct=float(red[:, v].mean()),
            truth_rmse_before_deg=float(tb[:, v].mean()),
            truth_rmse_after_deg=float(ta[:, v].mean()),
            generating_rmse_before_deg=float(gb[:, v].mean()),
            generating_rmse_after_deg=float(ga[:, v].mean()),
            truth_rmse_session_mean_deg=float(sm[:, v].mean()),
        )
        for v, name in enumerate(curves.variables)
    )
    return rows, float(np.mean([r.reduction_pct for r in rows]))


def run_gait(
    n_subjects: int = 10,
    n_sessions: int = 10,
    n_trials: int = 6,
    radius_cm: float = 2.0,
    n_components: int = 1,
    seed: Seed = 0,
    *,
    centering: bool = True,
    n_points: int = 101,
    n_basis: int = DEFAULT_N_BASIS,
    normalisation: str = "linear",
    noise_mm: float | None = None,
    keep: Keep = "dominant",
    curves: GaitSessionCurves | None = None,
    progress: bool = False,
) -> GaitResult:
    """Run the gait experiment end to end (simulation, filter, metrics).

    Parameters
    ----------
    n_subjects, n_sessions, n_trials, radius_cm, seed, n_points, normalisation, noise_mm
        See :func:`mocapfda.experiments.gait.curves.gait_session_curves`.
    n_components : int
        L, the f-PCA modes kept (the paper keeps the most dominant: 1).
    centering : bool
        Centred f-PCA (default, R's ``pca.fd``) or uncentred (the paper's eq. 11).
    n_basis : int
        Odd number of Fourier functions for the session curves.
    keep : {"dominant", "minor"}
        Keep the L dominant modes (the paper's filter) or remove them (``"minor"``: the
        literal reading of the paper's eq. 17; see :class:`~mocapfda.filter.FPCAFilter`).
    curves : GaitSessionCurves, optional
        Reuse simulated curves (then the simulation arguments are ignored).
    progress : bool
        Progress bar on stderr while simulating.
    """
    if curves is None:
        curves = gait_session_curves(
            n_subjects,
            n_sessions,
            n_trials,
            radius_cm,
            seed,
            n_points,
            normalisation,
            noise_mm=noise_mm,
            progress=progress,
        )
    if curves.n_sessions < 2:
        raise ValueError(f"need at least 2 sessions per subject to filter and compare them, got {curves.n_sessions}")
    if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)) or n_components < 0:
        raise ValueError(f"n_components must be an int >= 0 (0: the sessions' mean only), got {n_components!r}")
    filtered = _filter(curves, n_components=int(n_components), centering=centering, n_basis=n_basis, keep=keep)
    rows, mean_red = evaluate(curves, filtered)
    settings = dict(curves.settings)
    settings.update(
        {
            "n_components": int(n_components),
            "centering": bool(centering),
            "n_basis": int(n_basis),
            "keep": keep,
        }
    )
    return GaitResult(rows, mean_red, curves, filtered, settings)


def sweep(
    curves: GaitSessionCurves,
    n_components: tuple[int, ...] = (1, 2, 3),
    centering: tuple[bool, ...] = (True, False),
    n_basis: int = DEFAULT_N_BASIS,
    keep: tuple[Keep, ...] = ("dominant",),
) -> list[dict[str, Any]]:
    """Mean reduction and truth RMSE (over variables) for several L, centrings and keep/remove.

    Returns
    -------
    list of dict
        Keys ``n_components``, ``centering``, ``keep``, ``mean_reduction_pct``,
        ``truth_rmse_before_deg``, ``truth_rmse_after_deg`` (means over the 15
        variables), ``n_closer_to_truth`` (variables whose truth RMSE fell).
    """
    out = []
    for kept in keep:
        for centred in centering:
            for n_comp in n_components:
                filtered = _filter(curves, n_components=n_comp, centering=centred, n_basis=n_basis, keep=kept)
                rows, mean_red = evaluate(curves, filtered)
                out.append(
                    {
                        "n_components": n_comp,
                        "centering": centred,
                        "keep": kept,
                        "mean_reduction_pct": mean_red,
                        "truth_rmse_before_deg": float(np.mean([r.truth_rmse_before_deg for r in rows])),
                        "truth_rmse_after_deg": float(np.mean([r.truth_rmse_after_deg for r in rows])),
                        "n_closer_to_truth": int(sum(r.truth_rmse_after_deg < r.truth_rmse_before_deg for r in rows)),
                    }
                )
    return out


#: Figures summarised over seeds, per reading and variable ("mean": over the 15 variables).
SEED_VALUES = ("before", "after", "reduction_pct", "truth_rmse_before_deg", "truth_rmse_after_deg")


def seeds_gait(
    seeds: tuple[int, ...] = tuple(range(10)),
    n_subjects: int = 10,
    n_sessions: int = 10,
    n_trials: int = 6,
    radius_cm: float = 2.0,
    n_components: int = 1,
    *,
    n_points: int = 101,
    n_basis: int = DEFAULT_N_BASIS,
    normalisation: str = "linear",
    noise_mm: float | None = None,
    curves: dict[int, GaitSessionCurves] | None = None,
    progress: bool = False,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Every reported figure of the gait experiment over seeds, for the paper's filter and each reading.

    Each seed simulates the same curves as :func:`run_gait` with that seed
    (``curves`` may hand some in, keyed by seed, to skip their simulation),
    and every reading of :func:`~mocapfda.experiments._report.readings`
    (``L = n_components``) filters those same curves.

    Returns
    -------
    rows : list of dict
        One per (reading, variable), variables in table order then
        ``"mean"`` (over the 15 variables): ``reading``, ``paper``,
        ``variable``, ``seeds``, and an
        :class:`~mocapfda.experiments._report.Interval` for each of
        :data:`SEED_VALUES`.
    records : list of dict
        The per-seed values behind them.

    Examples
    --------
    >>> rows, _ = seeds_gait(seeds=(0, 1), n_subjects=1, n_sessions=4, n_trials=1)
    >>> mean = [r for r in rows if r["variable"] == "mean"]
    >>> [r["reading"] for r in mean][0], mean[0]["reduction_pct"].n
    ('paper: centred, keep L=1 dominant', 2)
    """
    curves = dict(curves or {})
    records: list[dict[str, Any]] = []
    for seed in seeds:
        c = curves.pop(seed, None)
        if c is None:
            c = gait_session_curves(
                n_subjects,
                n_sessions,
                n_trials,
                radius_cm,
                seed,
                n_points,
                normalisation,
                noise_mm=noise_mm,
                progress=progress,
            )
        for reading in readings(n_components):
            filtered = _filter(
                c, n_components=reading.n_components, centering=reading.centering, n_basis=n_basis, keep=reading.keep
            )
            rows, mean_red = evaluate(c, filtered)
            per_variable = [
                {
                    "variable": r.variable,
                    "before": r.before,
                    "after": r.after,
                    "reduction_pct": r.reduction_pct,
                    "truth_rmse_before_deg": r.truth_rmse_before_deg,
                    "truth_rmse_after_deg": r.truth_rmse_after_deg,
                }
                for r in rows
            ]
            means = {k: float(np.mean(np.asarray([row[k] for row in per_variable], dtype=float))) for k in SEED_VALUES}
            means["reduction_pct"] = mean_red
            for row in per_variable + [{"variable": "mean", **means}]:
                records.append({"seed": int(seed), "reading": reading.label, "paper": reading.is_paper, **row})
    return over_seeds(records, ["reading", "paper", "variable"], SEED_VALUES), records
