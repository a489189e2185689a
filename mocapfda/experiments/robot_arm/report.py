"""The robot-arm experiment (the paper's Table I): tables, summaries and figures of a result (no computing)."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from mocapfda.experiments._report import (
    Interval,
    format_markdown_table,
    format_table,
    new_figure,
    reduction_pct,
    save_figure,
)
from mocapfda.experiments.robot_arm.api import PAPER_TABLE_I, RobotArmResult

__all__ = ["format_seeds_table", "format_table_i", "plot_curves", "summary"]


def format_seeds_table(rows: list[dict[str, Any]], *, markdown: bool = False) -> str:
    """The over-seeds table: one line per (radius, reading), each figure as ``mean [95 % interval]``."""
    headers = [
        "radius",
        "reading",
        "before",
        "after",
        "reduction %",
        "paper red. %",
        "truth before",
        "truth after",
        "truth red. %",
    ]
    body = []
    for row in rows:
        paper = PAPER_TABLE_I.get(row["radius_cm"])
        body.append(
            [
                f"{row['radius_cm']:g} cm",
                row["reading"],
                *(row[k] for k in ("before_deg", "after_deg", "reduction_pct")),
                None if paper is None else reduction_pct(*paper),
                *(row[k] for k in ("truth_before_deg", "truth_after_deg", "truth_reduction_pct")),
            ]
        )
    fmts = [".2f", ".2f", ".2f", ".2f", ".1f", ".1f", ".2f", ".2f", ".1f"]
    cells = [[c.format(f) if isinstance(c, Interval) else c for c, f in zip(line, fmts)] for line in body]
    if markdown:
        return format_markdown_table(headers, cells, floatfmt=".1f")
    return format_table(headers, cells, floatfmt=fmts)


def format_table_i(result: RobotArmResult) -> str:
    """Table I next to the paper's numbers, plus a line of settings."""
    headers = [
        "radius",
        "before",
        "after",
        "reduction %",
        "paper before",
        "paper after",
        "paper red. %",
        "truth before",
        "truth after",
    ]
    rows = [
        [
            f"{r.radius_cm:g} cm",
            r.before_deg,
            r.after_deg,
            r.reduction_pct,
            r.paper_before_deg,
            r.paper_after_deg,
            r.paper_reduction_pct,
            r.truth_before_deg,
            r.truth_after_deg,
        ]
        for r in result.rows
    ]
    s = result.settings
    note = (
        f"{s['n_sessions']} sessions per radius, seed {s['seed']}, L = {s['n_components']} "
        f"({'centred' if s['centering'] else 'uncentred'} f-PCA), noise {s['noise_lateral_mm']:g} mm lateral / "
        f"{s['noise_depth_mm']:g} mm depth, {s['n_points']} points per cycle; "
        f"reference vs programmed angle: max |error| {result.reference_error_deg:.3g} deg"
    )
    title = "Variation around the reference action (deg): ours vs the paper's Table I; 'truth' = vs programmed angle"
    fmts = [".2f", ".2f", ".2f", ".1f", ".2f", ".2f", ".1f", ".2f", ".2f"]
    return "\n".join([title, format_table(headers, rows, floatfmt=fmts), note])


def summary(result: RobotArmResult) -> dict[str, Any]:
    """The ``summary.json`` content: rows, reference error and settings.

    Examples
    --------
    >>> s = summary(run_robot_arm(radii=(2.0,), n_sessions=3, noise_mm=0.0))
    >>> sorted(s), sorted(s["rows"][0])[:4]
    (['reference_error_deg', 'rows', 'settings'], ['after_deg', 'before_deg', 'paper_after_deg', 'paper_before_deg'])
    """
    return {
        "rows": [asdict(r) for r in result.rows],
        "reference_error_deg": result.reference_error_deg,
        "settings": result.settings,
    }


def plot_curves(result: RobotArmResult, path: str | Path) -> Path:
    """PNG: one column per radius; rows: curves before, after, and their deviation from the reference."""
    fig, axes = new_figure(3, len(result.curves))
    for j, (c, after) in enumerate(zip(result.curves, result.filtered)):
        for i, (label, data) in enumerate((("before", c.sessions), ("after", after))):
            ax = axes[i, j]
            ax.plot(c.argvals, data.T, lw=0.8, alpha=0.7)
            ax.plot(c.argvals, c.reference, color="k", lw=1.8, label="reference")
            ax.plot(c.argvals, c.truth, color="tab:red", ls="--", lw=1.2, label="programmed")
            ax.set_title(f"{c.radius_cm:g} cm, {label} the filter")
            ax.set_ylabel("flexion (deg)")
        ax = axes[2, j]
        ax.axhline(0.0, color="k", lw=1)
        ax.plot(c.argvals, (c.sessions - c.reference).T, color="tab:gray", lw=0.8, alpha=0.8)
        ax.plot(c.argvals, (after - c.reference).T, color="tab:blue", lw=0.8, alpha=0.8)
        ax.set_title(f"{c.radius_cm:g} cm: minus reference (grey before, blue after)", fontsize="medium")
        ax.set_ylabel("deg")
        ax.set_xlabel("cycle (%)")
    axes[0, 0].legend(loc="upper center", fontsize="small")
    return save_figure(fig, path)
