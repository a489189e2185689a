"""Simulate the paper's human gait experiment, f-PCA-filter each variable's sessions, compare with Figures 5 and 6.

Pipeline (Haratian et al. 2014, Sections II.B-C and III): ten subjects, ten
sessions of marker wearing each, six 5-s walking trials per session at 200 Hz,
markers re-placed before every session with random errors within 2 cm
(:func:`mocapfda.simulate.gait.gait_session_curves`: lower-limb model,
Gram-Schmidt segment frames, clinical-sequence angles (flexion or pitch
first: :data:`mocapfda.angles.CLINICAL_SEQUENCES`; the paper's R = Rx Ry Rz
puts the foot's large swing pitch in the middle, near its singularity), heel contacts
from the markers, strides between consecutive right heel contacts, linear time
normalisation, each session's curve the mean over its trials' strides) ->
per subject and per variable, the ten session curves as a scikit-fda
``FDataGrid`` filtered by :class:`mocapfda.filter.FPCAFilter` on a Fourier
basis, keeping the L dominant modes -> per variable, averaged over subjects:

* ``before`` / ``after``: the mean between-session variance (deg^2), the mean
  over the stride of the pointwise variance across sessions
  (:func:`mocapfda.metrics.between_session_variance`, ``ddof=1``);
* ``reduction_pct``: the mean over subjects of each subject's reduction
  ``100 (before - after) / before`` (the paper's "averaged improvement");
* ``truth_rmse_before_deg`` / ``truth_rmse_after_deg``: RMS error of the
  session curves against the subject's truth measured with unperturbed
  markers (:func:`mocapfda.metrics.rmse`, mean of per-session RMS errors);
  ``generating_rmse_*`` the same against the generating curves, and
  ``truth_rmse_session_mean_deg`` the error of the mean of the sessions (what
  a filter that only pulls sessions together could reach at best).

The paper reports a mean reduction of 95.76 % (least 88.15 % for pelvis Y,
most 99.59 % for knee Y).

What the filter can and cannot do here (measured with the defaults, seed 0):
a marker moved on a rigid segment turns that segment's measured frame by a
constant rotation for the whole session.  Joint angles then gain a constant
offset (about 99 % of the between-session variance of pelvis, hip and ankle
angles is a per-session constant) plus crosstalk proportional to the other
angles (e.g. knee flexion leaking into knee_x when the thigh wand is off).
These placement effects *are* the dominant between-session modes, so keeping
the L dominant modes keeps them: centred, L = 1 removes only ~5 % of the
between-session variance and moves sessions ~4 % closer to the truth;
uncentred L = 1 removes ~33 % (it folds offsets into the common shape) but
moves some variables away from the truth.  Removing the dominant mode instead
(``remove_dominant=True``, not the paper's method) removes ~95 % and halves
the error against the truth; no filter that only pulls sessions together can
remove the error common to all sessions (``truth_rmse_session_mean_deg``).

Examples
--------
>>> res = run_gait(n_subjects=1, n_sessions=4, n_trials=1, seed=0)
>>> [r.variable for r in res.rows][:4]
['pelvis_x', 'pelvis_y', 'pelvis_z', 'hip_x']
>>> all(r.after <= r.before for r in res.rows)
True
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from skfda import FDataGrid
from skfda.representation.basis import FourierBasis

from mocapfda._seeds import Seed
from mocapfda.cli import atomic_write_text, check_out_dir, make_out_dir
from mocapfda.experiments._report import (
    EQ17_NOTE,
    Interval,
    check_n_components,
    format_markdown_table,
    format_table,
    new_figure,
    nonnegative_float,
    over_seeds,
    positive_int,
    readings,
    save_figure,
    seed_range,
    seed_rows_jsonable,
    write_json,
)
from mocapfda.filter import FPCAFilter
from mocapfda.metrics import between_session_variance, rmse
from mocapfda.simulate.gait import (
    NORMALISATIONS,
    GaitSessionCurves,
    gait_session_curves,
)
from mocapfda.simulate.gait_model import AXES, JOINTS

__all__ = [
    "PAPER_REDUCTION_PCT",
    "GaitResult",
    "GaitRow",
    "add_arguments",
    "evaluate",
    "filter_sessions",
    "format_seeds_table",
    "format_table_gait",
    "plot_bands",
    "plot_sessions",
    "run",
    "run_gait",
    "seeds_gait",
    "summary",
    "sweep",
]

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


class SessionArrays(Protocol):
    """What :func:`filter_sessions` reads: the grid, the (subjects, sessions, points, variables) curves."""

    @property
    def argvals(self) -> NDArray[np.float64]: ...

    @property
    def sessions(self) -> NDArray[np.float64]: ...

    @property
    def variables(self) -> tuple[str, ...]: ...

    @property
    def n_subjects(self) -> int: ...


def filter_sessions(
    curves: SessionArrays,
    *,
    n_components: int = 1,
    centerfns: bool = True,
    n_basis: int = DEFAULT_N_BASIS,
    remove_dominant: bool = False,
    centering: bool | None = None,
) -> NDArray[np.float64]:
    """The f-PCA filter per subject and per variable over the sessions.

    Each (subject, variable) lot of ``n_sessions`` curves becomes an
    ``FDataGrid`` on the stride (0-100 %) and is filtered by
    ``FPCAFilter(n_components, centering=centerfns, keep=..., basis=FourierBasis((0, 100), n_basis))``.

    Parameters
    ----------
    remove_dominant : bool
        False (the paper's filter): ``keep="dominant"``, keep the L dominant
        modes.  True: ``keep="minor"``, each curve minus its L dominant modes
        (see :class:`~mocapfda.filter.FPCAFilter`).  Not the paper's filter as
        its text describes it, but the literal reading of its equation (17)
        and the one that reproduces its numbers here, because in this
        simulation the dominant modes *are* the placement error (see the
        module docstring).
    centering : bool, optional
        FPCAFilter's spelling of ``centerfns``; when given it wins.

    Returns
    -------
    ndarray, shape like ``curves.sessions``
    """
    if centering is not None:
        centerfns = centering
    if n_basis % 2 == 0 or n_basis < 3:
        raise ValueError(f"n_basis must be an odd number >= 3 (a Fourier basis), got {n_basis}")
    argvals = curves.argvals
    basis = FourierBasis(domain_range=(float(argvals[0]), float(argvals[-1])), n_basis=n_basis)
    keep = "minor" if remove_dominant else "dominant"
    out = np.empty_like(curves.sessions)
    for i in range(curves.n_subjects):
        for v in range(len(curves.variables)):
            grid = FDataGrid(curves.sessions[i, :, :, v], grid_points=argvals)
            filt = FPCAFilter(n_components, centering=centerfns, keep=keep, basis=basis)
            out[i, :, :, v] = filt.fit_transform(grid).data_matrix[..., 0]
    return out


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
    centerfns: bool = True,
    n_points: int = 101,
    n_basis: int = DEFAULT_N_BASIS,
    normalisation: str = "linear",
    noise_mm: float | None = None,
    remove_dominant: bool = False,
    curves: GaitSessionCurves | None = None,
    progress: bool = False,
) -> GaitResult:
    """Run the gait experiment end to end (simulation, filter, metrics).

    Parameters
    ----------
    n_subjects, n_sessions, n_trials, radius_cm, seed, n_points, normalisation, noise_mm
        See :func:`mocapfda.simulate.gait.gait_session_curves`.
    n_components : int
        L, the f-PCA modes kept (the paper keeps the most dominant: 1).
    centerfns : bool
        Centred f-PCA (default, R's ``pca.fd``) or uncentred (the paper's eq. 11).
    n_basis : int
        Odd number of Fourier functions for the session curves.
    remove_dominant : bool
        Remove the L dominant modes instead of keeping them (not the paper's
        filter; see :func:`filter_sessions`).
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
    if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)) or n_components < 1:
        raise ValueError(f"n_components must be a positive int, got {n_components!r}")
    filtered = filter_sessions(
        curves, n_components=int(n_components), centerfns=centerfns, n_basis=n_basis, remove_dominant=remove_dominant
    )
    rows, mean_red = evaluate(curves, filtered)
    settings = dict(curves.settings)
    settings.update(
        {
            "n_components": int(n_components),
            "centerfns": bool(centerfns),
            "n_basis": int(n_basis),
            "remove_dominant": bool(remove_dominant),
        }
    )
    return GaitResult(rows, mean_red, curves, filtered, settings)


def sweep(
    curves: GaitSessionCurves,
    components: tuple[int, ...] = (1, 2, 3),
    centring: tuple[bool, ...] = (True, False),
    n_basis: int = DEFAULT_N_BASIS,
    remove: tuple[bool, ...] = (False,),
) -> list[dict[str, Any]]:
    """Mean reduction and truth RMSE (over variables) for several L, centrings and keep/remove.

    Returns
    -------
    list of dict
        Keys ``n_components``, ``centerfns``, ``remove_dominant``, ``mean_reduction_pct``,
        ``truth_rmse_before_deg``, ``truth_rmse_after_deg`` (means over the 15
        variables), ``n_closer_to_truth`` (variables whose truth RMSE fell).
    """
    out = []
    for rem in remove:
        for centred in centring:
            for n_comp in components:
                filtered = filter_sessions(
                    curves, n_components=n_comp, centerfns=centred, n_basis=n_basis, remove_dominant=rem
                )
                rows, mean_red = evaluate(curves, filtered)
                out.append(
                    {
                        "n_components": n_comp,
                        "centerfns": centred,
                        "remove_dominant": rem,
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
            filtered = filter_sessions(
                c,
                n_components=reading.n_components,
                centering=reading.centering,
                n_basis=n_basis,
                remove_dominant=reading.keep == "minor",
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


def format_seeds_table(rows: list[dict[str, Any]], *, variable: str | None = "mean", markdown: bool = False) -> str:
    """Over-seeds table, each figure as ``mean [95 % interval]``.

    ``variable="mean"`` (default): one line per reading, means over the 15
    variables; ``variable=None``: the paper's filter, one line per variable.
    """
    if variable is None:
        chosen = [r for r in rows if r["paper"]] or [r for r in rows if r["reading"] == rows[0]["reading"]]
        first = ["variable"]
        lead = [[r["variable"]] for r in chosen]
    else:
        chosen = [r for r in rows if r["variable"] == variable]
        first = ["reading"]
        lead = [[r["reading"]] for r in chosen]
    headers = first + ["var before", "var after", "reduction %", "paper %", "RMSE truth before", "RMSE truth after"]
    fmts = [".2f", ".2f", ".2f", ".1f", ".2f", ".2f", ".2f"]
    body = []
    for head, r in zip(lead, chosen):
        paper = PAPER_REDUCTION_PCT.get(r["variable"])
        line = head + [
            r["before"],
            r["after"],
            r["reduction_pct"],
            paper,
            r["truth_rmse_before_deg"],
            r["truth_rmse_after_deg"],
        ]
        body.append([c.format(f) if isinstance(c, Interval) else c for c, f in zip(line, fmts)])
    if markdown:
        return format_markdown_table(headers, body, floatfmt=".2f")
    return format_table(headers, body, floatfmt=fmts)


# --------------------------------------------------------------------------- report


def format_table_gait(result: GaitResult) -> str:
    """The per-variable table with the paper's numbers alongside."""
    headers = ["variable", "var before", "var after", "reduction %", "paper %", "RMSE truth before", "RMSE truth after"]
    body = [
        [
            r.variable,
            r.before,
            r.after,
            r.reduction_pct,
            PAPER_REDUCTION_PCT.get(r.variable),
            r.truth_rmse_before_deg,
            r.truth_rmse_after_deg,
        ]
        for r in result.rows
    ]
    body.append(
        [
            "mean",
            np.mean([r.before for r in result.rows]),
            np.mean([r.after for r in result.rows]),
            result.mean_reduction_pct,
            PAPER_REDUCTION_PCT["mean"],
            np.mean([r.truth_rmse_before_deg for r in result.rows]),
            np.mean([r.truth_rmse_after_deg for r in result.rows]),
        ]
    )
    s = result.settings
    title = (
        f"Gait: {s['n_subjects']} subjects x {s['n_sessions']} sessions x {s['n_trials']} trials, "
        f"placement error within {s['radius_cm']:g} cm, L = {s['n_components']}, "
        f"{'centred' if s['centerfns'] else 'uncentred'} f-PCA, {s['normalisation']} time normalisation"
        f"{', dominant modes REMOVED (not the paper)' if s.get('remove_dominant') else ''}\n"
        "between-session variance in deg^2 (mean over the stride), RMSE in deg against unperturbed-marker truth\n"
    )
    return title + format_table(headers, body, floatfmt=".2f")


def summary(result: GaitResult, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The ``summary.json`` content."""
    rows = [
        {
            "variable": r.variable,
            "before": r.before,
            "after": r.after,
            "reduction_pct": r.reduction_pct,
            "truth_rmse_before_deg": r.truth_rmse_before_deg,
            "truth_rmse_after_deg": r.truth_rmse_after_deg,
            "generating_rmse_before_deg": r.generating_rmse_before_deg,
            "generating_rmse_after_deg": r.generating_rmse_after_deg,
            "truth_rmse_session_mean_deg": r.truth_rmse_session_mean_deg,
        }
        for r in result.rows
    ]
    c = result.curves
    out: dict[str, Any] = {
        "rows": rows,
        "mean_reduction_pct": result.mean_reduction_pct,
        "paper_reduction_pct": dict(PAPER_REDUCTION_PCT),
        "settings": result.settings,
        "strides_per_session": {
            "min": int(c.n_strides.min()),
            "mean": float(c.n_strides.mean()),
            "max": int(c.n_strides.max()),
        },
        "heel_contact_error_ms": _contact_summary(c),
    }
    if extra:
        out.update(extra)
    return out


def _contact_summary(curves: GaitSessionCurves) -> dict[str, float | None]:
    e = curves.contact_error_frames / curves.settings["fs"] * 1000.0
    if e.size == 0:
        return {"mean": None, "max_abs": None, "n": 0}
    return {"mean": float(e.mean()), "max_abs": float(np.abs(e).max()), "n": int(e.size)}


def plot_sessions(result: GaitResult, path: str | Path, *, subject: int = 0, after: bool = False) -> Path:
    """Figure 5 (before) or 6 (after): 15 panels, one subject's sessions overlaid."""
    c = result.curves
    data = (result.filtered if after else c.sessions)[subject]
    fig, axes = new_figure(len(JOINTS), len(AXES), panel_size=(3.6, 2.3))
    for v, name in enumerate(c.variables):
        ax = axes[v // 3, v % 3]
        ax.plot(c.argvals, data[:, :, v].T, lw=0.8, alpha=0.8)
        ax.plot(c.argvals, c.truth_markers[subject, :, v], "k--", lw=1.2, label="truth (unperturbed markers)")
        ax.set_title(name, fontsize="small")
        if v % 3 == 0:
            ax.set_ylabel("deg")
        if v >= 12:
            ax.set_xlabel("stride (%)")
    axes[0, 0].legend(loc="best", fontsize="x-small")
    which = "after" if after else "before"
    fig.suptitle(f"Subject {subject}: {c.n_sessions} marker-wearing sessions {which} the f-PCA filter")
    return save_figure(fig, path)


def plot_bands(result: GaitResult, path: str | Path, *, subject: int = 0) -> Path:
    """Mean +- SD across sessions, before and after the filter, for the 15 variables."""
    c = result.curves
    fig, axes = new_figure(len(JOINTS), len(AXES), panel_size=(3.6, 2.3))
    for v, name in enumerate(c.variables):
        ax = axes[v // 3, v % 3]
        # the "before" mean is drawn wider: centred f-PCA keeps the mean, so the
        # two means coincide and the narrower "after" line sits on top
        for data, colour, label, width in (
            (c.sessions, "tab:red", "before", 2.5),
            (result.filtered, "tab:blue", "after", 1.0),
        ):
            d = data[subject, :, :, v]
            m, s = d.mean(axis=0), d.std(axis=0, ddof=1)
            ax.fill_between(c.argvals, m - s, m + s, color=colour, alpha=0.25, lw=0)
            ax.plot(c.argvals, m, color=colour, lw=width, label=f"{label}: mean +- SD")
        ax.plot(c.argvals, c.truth_markers[subject, :, v], "k--", lw=1.0, label="truth")
        ax.set_title(name, fontsize="small")
        if v >= 12:
            ax.set_xlabel("stride (%)")
    axes[0, 0].legend(loc="best", fontsize="x-small")
    fig.suptitle(f"Subject {subject}: between-session mean +- SD before and after the f-PCA filter")
    return save_figure(fig, path)


# --------------------------------------------------------------------------- CLI


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``mocapfda gait``."""
    parser.add_argument("--subjects", type=positive_int, default=10, metavar="N", help="subjects (default 10)")
    parser.add_argument(
        "--sessions", type=positive_int, default=10, metavar="N", help="sessions per subject (default 10)"
    )
    parser.add_argument(
        "--trials", type=positive_int, default=6, metavar="N", help="walking trials per session (default 6)"
    )
    parser.add_argument(
        "--radius-cm",
        type=nonnegative_float,
        default=2.0,
        metavar="R",
        help="placement errors uniform within this radius in cm (default 2)",
    )
    parser.add_argument("--components", type=positive_int, default=1, metavar="L", help="f-PCA modes kept (default 1)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="root random seed (default 0)")
    parser.add_argument(
        "--points", type=positive_int, default=101, metavar="P", help="samples per stride (default 101)"
    )
    parser.add_argument(
        "--basis",
        type=positive_int,
        default=DEFAULT_N_BASIS,
        metavar="K",
        help=f"odd number of Fourier basis functions (default {DEFAULT_N_BASIS})",
    )
    parser.add_argument(
        "--normalisation",
        choices=NORMALISATIONS,
        default="linear",
        help="time normalisation of strides: linear (default) or DTW to the session mean",
    )
    parser.add_argument(
        "--uncentred",
        action="store_true",
        help="uncentred f-PCA (the paper's equation 11) instead of centred (R's pca.fd default)",
    )
    parser.add_argument(
        "--remove-dominant",
        action="store_true",
        help="remove the L dominant modes instead of keeping them (NOT the paper's filter; a diagnostic)",
    )
    parser.add_argument(
        "--sweep",
        action="store_true",
        help="also tabulate L = 1, 2, 3, centred and uncentred, keeping and removing the dominant modes",
    )
    parser.add_argument(
        "--seeds",
        type=positive_int,
        default=1,
        metavar="K",
        help="also run seeds S..S+K-1 and report every figure as mean and 95 %% interval over them, for the "
        "paper's filter and each reading of its ambiguities (writes seeds.md, a markdown table); default 1",
    )
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--out", required=True, type=str, metavar="DIR", help="directory for summary.json and figures")

    parser.add_argument(
        "--write-c3d",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write the simulated trials (and a static trial per subject) as C3D files and a manifest.csv "
        "for `mocapfda curves --model lower_limb`",
    )


def _check_cli(args: argparse.Namespace) -> None:
    """Refuse, before simulating, options whose result would be meaningless (messages name the options)."""
    if args.seed < 0:
        raise ValueError(f"--seed must be a non-negative int, got {args.seed}")
    if getattr(args, "write_c3d", None) is not None:
        check_out_dir(args.write_c3d, create=False, option="--write-c3d")  # the C3D folder too, before computing
    if args.basis < 3 or args.basis % 2 == 0:
        raise ValueError(
            f"--basis {args.basis}: a Fourier basis is a constant plus sine/cosine pairs, so --basis must be odd "
            f"and >= 3 (default {DEFAULT_N_BASIS})"
        )
    if args.points < args.basis:
        raise ValueError(
            f"--points {args.points} gives fewer samples per stride than the --basis {args.basis} functions to "
            f"fit; pass --points {args.basis} or more (default 101), or a smaller odd --basis (>= 3)"
        )
    if args.sessions < 2:
        raise ValueError(f"--sessions {args.sessions}: need at least 2 sessions per subject to filter and compare them")
    check_n_components(
        args.components,
        args.sessions,
        centering=not args.uncentred,
        n_basis=args.basis,
        keep="minor" if args.remove_dominant else "dominant",
    )


def run(args: argparse.Namespace) -> int:
    """Run from parsed CLI options: write summary.json and the figures, then print the tables.

    Options and the output folder are checked before anything is simulated;
    the folder is made only when results are written, and the files are
    written before the tables are printed (``| head`` cuts the printout only).
    """
    start = time.perf_counter()
    try:
        _check_cli(args)
        out = check_out_dir(args.out, create=False)  # made only when the results are written
        result = run_gait(
            args.subjects,
            args.sessions,
            args.trials,
            args.radius_cm,
            args.components,
            args.seed,
            centerfns=not args.uncentred,
            n_points=args.points,
            n_basis=args.basis,
            normalisation=args.normalisation,
            remove_dominant=args.remove_dominant,
            progress=not args.no_progress,
        )
        seed_rows: list[dict[str, Any]] = []
        if args.seeds > 1:
            seed_rows, _ = seeds_gait(
                seed_range(args.seed, args.seeds),
                args.subjects,
                args.sessions,
                args.trials,
                args.radius_cm,
                args.components,
                n_points=args.points,
                n_basis=args.basis,
                normalisation=args.normalisation,
                curves={args.seed: result.curves},
                progress=not args.no_progress,
            )
    except ValueError as err:
        print(f"mocapfda gait: error: {err}", file=sys.stderr)
        return 2
    extra: dict[str, Any] = {}
    sweep_rows: list[dict[str, Any]] = []
    if args.sweep:
        sweep_rows = sweep(result.curves, n_basis=args.basis, remove=(False, True))
        extra["sweep"] = sweep_rows
    if seed_rows:
        extra["over_seeds"] = {
            "seeds": list(seed_range(args.seed, args.seeds)),
            "interval": "95 % confidence interval of the mean over seeds (Student t)",
            "note": EQ17_NOTE,
            "rows": seed_rows_jsonable(seed_rows),
        }
    make_out_dir(out)
    written = [write_json(out / "summary.json", summary(result, extra))]
    if seed_rows:
        md = out / "seeds.md"
        atomic_write_text(md, _seeds_markdown(args, seed_rows))
        written.append(md)
    if not args.no_figures:
        written.append(plot_sessions(result, out / "figure5_before.png"))
        written.append(plot_sessions(result, out / "figure6_after.png", after=True))
        written.append(plot_bands(result, out / "mean_sd_bands.png"))
    print(format_table_gait(result))
    if sweep_rows:
        print(
            "\nSweep over L, centring, and keeping (the paper) or removing the L dominant modes (means over the 15 variables):"
        )
        print(
            format_table(
                ["L", "centred", "modes", "reduction %", "RMSE truth before", "RMSE truth after", "closer to truth"],
                [
                    [
                        r["n_components"],
                        str(r["centerfns"]),
                        "removed" if r["remove_dominant"] else "kept",
                        r["mean_reduction_pct"],
                        r["truth_rmse_before_deg"],
                        r["truth_rmse_after_deg"],
                        f"{r['n_closer_to_truth']}/15",
                    ]
                    for r in sweep_rows
                ],
            )
        )
    if seed_rows:
        span = f"seeds {args.seed}..{args.seed + args.seeds - 1}"
        print(f"\nOver {span}: mean [95 % interval of the mean]; every reading, means over the 15 variables:")
        print(format_seeds_table(seed_rows))
        print(f"\nThe paper's filter per variable over {span}:")
        print(format_seeds_table(seed_rows, variable=None))
        print(EQ17_NOTE)
    print(f"wrote {', '.join(str(p) for p in written)} ({time.perf_counter() - start:.1f} s)")
    if getattr(args, "write_c3d", None) is not None:
        from mocapfda.simulate.gait import write_gait_c3d

        manifest = write_gait_c3d(args.write_c3d, args.subjects, args.sessions, args.trials, args.radius_cm, args.seed)
        print(f"wrote the trials as C3D files, listed in {manifest}")
    return 0


def _seeds_markdown(args: argparse.Namespace, rows: list[dict[str, Any]]) -> str:
    command = " ".join(
        ["mocapfda gait", "--seeds", str(args.seeds)]
        + (["--seed", str(args.seed)] if args.seed else [])
        + (["--subjects", str(args.subjects)] if args.subjects != 10 else [])
        + (["--sessions", str(args.sessions)] if args.sessions != 10 else [])
        + (["--trials", str(args.trials)] if args.trials != 6 else [])
        + (["--components", str(args.components)] if args.components != 1 else [])
    )
    return (
        f"Gait, {args.subjects} subjects x {args.sessions} sessions x {args.trials} trials, mean between-session "
        f"variance (deg^2) and RMSE against the truth (deg), means over the 15 variables; mean [95 % interval of "
        f"the mean] over seeds {args.seed}..{args.seed + args.seeds - 1} (`{command}`).\n\n"
        + format_seeds_table(rows, markdown=True)
        + "\n\n"
        + EQ17_NOTE
        + "\n"
    )
