"""The gait experiment (the paper's Figures 5 and 6): tables, summaries and figures of a result (no computing)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from mocapfda.experiments._report import (
    Interval,
    format_markdown_table,
    format_table,
    new_figure,
    save_figure,
)
from mocapfda.experiments.gait.api import PAPER_REDUCTION_PCT, GaitResult
from mocapfda.experiments.gait.curves import GaitSessionCurves
from mocapfda.simulate.gait_model import AXES, JOINTS

__all__ = ["format_seeds_table", "format_table_gait", "plot_bands", "plot_sessions", "summary"]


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
        f"{'centred' if s['centering'] else 'uncentred'} f-PCA, {s['normalisation']} time normalisation"
        f"{', dominant modes REMOVED (not the paper)' if s.get('keep') == 'minor' else ''}\n"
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
