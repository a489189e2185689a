"""Does the filter keep what matters? (error removed and real change kept, for every method): tables, summaries and figures of a result (no computing)."""

from __future__ import annotations

from collections.abc import Sequence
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

__all__ = ["format_rows", "plot_tradeoff"]


def format_rows(rows: Sequence[dict[str, Any]], *, markdown: bool = False) -> str:
    """The table: every change and method, mean [95 % interval of the mean] over seeds."""
    headers = ["change", "method", "error removed %", "change kept %", "RMSE between (deg)", "detected %"]
    body = [
        [
            r["change"],
            r["method"] + (f" (L = {r['mean_L'].mean:.1f})" if r.get("mean_L") is not None else ""),
            r["error_removed"],
            r["change_kept"],
            r["rmse_between"],
            r["detected"],
        ]
        for r in rows
    ]
    if markdown:
        return format_markdown_table(headers, body, floatfmt=".1f")
    text = [[c.format(".1f") if isinstance(c, Interval) else ("-" if c is None else c) for c in b] for b in body]
    return format_table(headers, text)


def plot_tradeoff(rows: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Error removed (x) against change kept (y), one point per method, one panel per change, with intervals."""
    changes = [
        c for c in dict.fromkeys(r["change"] for r in rows) if any(r["change_kept"] for r in rows if r["change"] == c)
    ]
    fig, axes = new_figure(1, max(len(changes), 1), panel_size=(4.2, 3.8))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    colours = {m: f"C{k % 10}" for k, m in enumerate(methods)}
    for ax, change in zip(axes.ravel(), changes, strict=False):
        for r in rows:
            if r["change"] != change or r["change_kept"] is None:
                continue
            ex, ky = r["error_removed"], r["change_kept"]
            xerr = None if np.isnan(ex.low) else [[ex.mean - ex.low], [ex.high - ex.mean]]
            yerr = None if np.isnan(ky.low) else [[ky.mean - ky.low], [ky.high - ky.mean]]
            ax.errorbar(ex.mean, ky.mean, xerr=xerr, yerr=yerr, fmt="o", color=colours[r["method"]], label=r["method"])
        ax.axvline(90, color="0.6", lw=0.8, ls="--")
        ax.axhline(90, color="0.6", lw=0.8, ls="--")
        ax.set(title=change, xlabel="placement error removed (%)", ylabel="real change kept (%)")
    handles, labels = axes.ravel()[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.subplots_adjust(bottom=0.3)
    return save_figure(fig, path)
