"""Writing a parity result: ``crosscheck.json``, ``crosscheck.md`` and harmonic figures.

Examples
--------
>>> import tempfile, json
>>> from crosscheck.agreement import Check
>>> result = ParityResult(mode="fixtures", versions={"r_version": "4.2.2", "fda_version": "6.3.0",
...                       "rpy2_version": "3.5.17"}, note="demo", seed=None,
...                       checks=[Check("c", "df", "r", 1e-13, 1e-10, True, "rounding")],
...                       cases={"c": "a demo case"})
>>> d = tempfile.mkdtemp()
>>> paths = write_report(result, d)
>>> json.load(open(paths["json"]))["passed"]
True
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from crosscheck.agreement import Check

__all__ = ["FigureData", "ParityResult", "markdown_table", "write_report"]


@dataclass(frozen=True)
class FigureData:
    """Harmonics of one case on its grid, R's and mocapfda's (exact mode)."""

    case: str
    argvals: np.ndarray
    r_harmonics: np.ndarray  # (npoints, nharm[, nvar])
    py_harmonics: np.ndarray
    variables: tuple[str, ...]


@dataclass
class ParityResult:
    """Everything a parity run found."""

    mode: str
    versions: dict[str, str | None]
    note: str
    seed: int | None
    checks: list[Check]
    cases: dict[str, str]
    figures: list[FigureData] = field(default_factory=list)

    @property
    def sign_flips(self) -> list[str]:
        """Checks that agreed only after negating harmonics (R's sign rule not matched)."""
        return [f"{c.case}/{c.quantity}/{c.inprod}" for c in self.checks if "SIGN FLIP" in c.why]

    @property
    def passed(self) -> bool:
        """True when there were checks and all of them passed."""
        return bool(self.checks) and all(c.passed for c in self.checks)

    def as_dict(self) -> dict[str, object]:
        """The json document."""
        return {
            "mode": self.mode,
            **self.versions,
            "note": self.note,
            "seed": self.seed,
            "cases": self.cases,
            "sign_flips_needed": self.sign_flips,
            "checks": [c.as_dict() for c in self.checks],
            "passed": self.passed,
        }


def _fmt(x: float) -> str:
    return "inf" if not np.isfinite(x) else f"{x:.1e}"


def markdown_table(checks: list[Check]) -> str:
    """Summary: per quantity and mode, the worst case, its difference and tolerance."""
    rows: dict[tuple[str, str], list[Check]] = {}
    for c in checks:
        rows.setdefault((c.quantity, c.inprod), []).append(c)
    lines = [
        "| quantity | inprod | cases | worst max_rel_diff (case) | tolerance | passed |",
        "|---|---|---|---|---|---|",
    ]
    for (quantity, mode), group in rows.items():
        worst = max(
            group,
            key=lambda c: (c.max_rel_diff / c.tolerance) if c.tolerance else c.max_rel_diff,
        )
        ok = sum(c.passed for c in group)
        lines.append(
            f"| {quantity} | {mode} | {len(group)} | {_fmt(worst.max_rel_diff)} ({worst.case}) | "
            f"{_fmt(worst.tolerance)} | {ok}/{len(group)} |"
        )
    return "\n".join(lines)


def _detail_table(checks: list[Check]) -> str:
    lines = [
        "| case | quantity | inprod | max_rel_diff | tolerance | passed | why |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in checks:
        lines.append(
            f"| {c.case} | {c.quantity} | {c.inprod} | {_fmt(c.max_rel_diff)} | {_fmt(c.tolerance)} | "
            f"{'yes' if c.passed else '**NO**'} | {c.why} |"
        )
    return "\n".join(lines)


def _figure(fig: FigureData, path: Path) -> None:
    # a Figure of its own, not pyplot: switching the process to Agg would turn off every
    # inline figure of a notebook that runs this after (the from_c3d_files vignette lost two)
    from matplotlib.figure import Figure

    r = fig.r_harmonics if fig.r_harmonics.ndim == 3 else fig.r_harmonics[:, :, None]
    p = fig.py_harmonics if fig.py_harmonics.ndim == 3 else fig.py_harmonics[:, :, None]
    nvar = r.shape[2]
    fig_ = Figure(figsize=(4.5 * nvar, 3.5))
    axes = fig_.subplots(1, nvar, squeeze=False)
    for j, ax in enumerate(axes[0]):
        for k in range(r.shape[1]):
            line = ax.plot(fig.argvals, r[:, k, j], lw=3, alpha=0.4, label=f"R PC{k + 1}")[0]
            ax.plot(
                fig.argvals,
                p[:, k, j],
                "--",
                color=line.get_color(),
                lw=1.2,
                label=f"mocapfda PC{k + 1}",
            )
        ax.set_title(
            f"{fig.case}: {fig.variables[j] if j < len(fig.variables) else j}",
            fontsize=9,
        )
        ax.set_xlabel("argument")
    axes[0][0].legend(fontsize=7)
    fig_.tight_layout()
    fig_.savefig(path, dpi=110)


def write_report(result: ParityResult, out: str | Path) -> dict[str, Path]:
    """Write the json, markdown and figures into ``out``; returns their paths."""
    directory = Path(out)
    directory.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {
        "json": directory / "crosscheck.json",
        "md": directory / "crosscheck.md",
    }
    paths["json"].write_text(json.dumps(result.as_dict(), indent=1) + "\n")
    figure_lines = []
    for fig in result.figures:
        path = directory / f"harmonics_{fig.case}.png"
        _figure(fig, path)
        paths[f"figure:{fig.case}"] = path
        figure_lines.append(f"![{fig.case}]({path.name})")
    v = result.versions
    md = [
        "# mocapfda vs R fda: parity report",
        "",
        f"- mode: **{result.mode}** ({result.note})",
        f"- R {v.get('r_version')}, fda {v.get('fda_version')}, rpy2 {v.get('rpy2_version')}",
        f"- seed: {result.seed if result.seed is not None else 'each case its own (fixed)'}",
        (
            f"- overall: **{'PASSED' if result.passed else 'FAILED'}** "
            f"({sum(c.passed for c in result.checks)}/{len(result.checks)} checks)"
        ),
        "",
        (
            "- sign alignment of harmonics needed: "
            f"{', '.join(result.sign_flips) if result.sign_flips else 'none (compared as returned; R sign rule matched)'}"
        ),
        "",
        "max_rel_diff = max|mocapfda - R| / max|R| over the whole quantity (stable next to zero entries).",
        "`r`: inprod='r' (R's numerical integrals reproduced); `exact`: mocapfda's exact integrals.",
        "",
        "## Summary",
        "",
        markdown_table(result.checks),
        "",
        "## Cases",
        "",
        *[f"- `{name}`: {text}" for name, text in result.cases.items()],
        "",
        "## Figures",
        "",
        *figure_lines,
        "",
        "## Every check",
        "",
        _detail_table(result.checks),
        "",
    ]
    paths["md"].write_text("\n".join(md))
    return paths
