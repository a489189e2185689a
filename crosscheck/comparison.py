"""Validate your own analysis against R fda: :func:`compare` on your curves.

The fixed cases of ``python -m crosscheck parity`` check mocapfda on the
project's simulations. :func:`compare` does the same on *your* curves, basis
and lambdas: R fda (:func:`crosscheck.rside.run_r`) and mocapfda in both
``inprod`` modes (:func:`crosscheck.pyside.run_mocapfda`) run ``smooth.basis``
-> ``pca.fd`` -> the f-PCA filter's reconstruction on exactly the same
numbers, and a tidy report says, quantity by quantity, how far they are
apart, how far they may be, and why. The arguments are checked first
(:func:`crosscheck.analysis.prepare`), before R runs.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from crosscheck.agreement import compare_quantity, max_rel_diff, tolerance
from crosscheck.analysis import MODES, QUANTITIES, Analysis, prepare
from crosscheck.pyside import run_mocapfda
from crosscheck.rbridge import get_session
from crosscheck.rside import run_r

__all__ = ["REPORT_COLUMNS", "Comparison", "compare", "report_rows", "run_comparison"]

REPORT_COLUMNS: tuple[str, ...] = (
    "quantity",
    "mode",
    "max_rel_diff",
    "tolerance",
    "passed",
    "explanation",
)

# What rounding leaves of an eigenvector is about eps / (its relative eigen-gap),
# in the harmonics and in what is computed from them.
_EPS = float(np.finfo(float).eps)
_GAP_QUANTITIES = frozenset({"harmonics", "scores", "filtered", "filtered_fpcafilter"})


def _smallest_eigen_gap(values: np.ndarray, nharm: int) -> tuple[float, int] | None:
    """The smallest gap between a kept eigenvalue and its neighbours, relative to the first; and its harmonic.

    Examples
    --------
    >>> _smallest_eigen_gap(np.array([4.0, 1.0, 1e-9, 0.0]), 3)
    (2.5e-10, 3)
    """
    if values.size < 2 or not values[0] > 0:
        return None
    rel = values / values[0]
    gaps = [min(abs(rel[j] - rel[i]) for i in (j - 1, j + 1) if 0 <= i < rel.size) for j in range(min(nharm, rel.size))]
    j = int(np.argmin(gaps))
    return float(gaps[j]), j + 1


def _not_compared(quantity: str, mode: str, why: str) -> dict[str, Any]:
    return {
        "quantity": quantity,
        "mode": mode,
        "max_rel_diff": float("nan"),
        "tolerance": float("nan"),
        "passed": pd.NA,
        "explanation": f"not compared: {why}",
    }


def report_rows(
    spec: Analysis,
    r_out: dict[str, np.ndarray | None],
    py_out: dict[str, dict[str, np.ndarray | None]],
) -> pd.DataFrame:
    """The tidy report: one row per quantity and mode (see :data:`REPORT_COLUMNS`)."""
    rows: list[dict[str, Any]] = []
    values = py_out["r"].get("pca_values")
    gap = None if values is None else _smallest_eigen_gap(np.asarray(values, dtype=float), spec.nharm)
    harmonics_tol = tolerance("harmonics", "r", basis_kind=spec.basis_kind)[0]
    for mode in MODES:
        ours = py_out[mode]
        for quantity in QUANTITIES:
            if quantity == "filtered_fpcafilter" and quantity not in ours:
                rows.append(
                    _not_compared(
                        quantity,
                        mode,
                        "FPCAFilter has no harmonic penalty or basis of its own (harmfdpar is not the default)",
                    )
                )
                continue
            theirs = r_out.get("filtered" if quantity == "filtered_fpcafilter" else quantity)
            mine = ours.get(quantity)
            if quantity == "gcv" and (theirs is None or mine is None):
                rows.append(
                    _not_compared(
                        quantity,
                        mode,
                        f"df >= n (the fit interpolates): GCV undefined (R: {'NULL' if theirs is None else 'rounding noise'}, "
                        f"mocapfda: {'None' if mine is None else 'a value'})",
                    )
                )
                continue
            assert theirs is not None and mine is not None
            tol, why = tolerance(
                quantity,
                mode,  # type: ignore[arg-type]
                basis_kind=spec.basis_kind,
                smooth_lambda=spec.lambda_,
                pca_lambda=spec.harm_lambda,
            )
            if mode == "exact":
                other = py_out["r"].get(quantity)
                if other is not None:
                    own = max_rel_diff(mine, other)
                    why += (
                        f" [mocapfda exact vs its r mode: {own:.1e}; the two modes differ only in how "
                        "they integrate, so this is the part of the difference R's integration error explains]"
                    )
                if spec.lfd is not None or spec.harm_lfd is not None:
                    why += " [a user operator: the tolerance assumes R's default operator, so it may be loose]"
            elif quantity in _GAP_QUANTITIES and gap is not None and _EPS / gap[0] > harmonics_tol:
                why += (
                    f" [the kept harmonics' smallest relative eigen-gap is {gap[0]:.1e} (harmonic {gap[1]}): "
                    f"rounding amplified by its inverse can reach about {_EPS / gap[0]:.0e} in the harmonics "
                    f"(above their tolerance {harmonics_tol:g}; less in the scores and curves made from them); "
                    "the data barely determine that harmonic]"
                )
            check = compare_quantity("your data", quantity, mode, mine, theirs, tol, why)  # type: ignore[arg-type]
            rows.append(
                {
                    "quantity": quantity,
                    "mode": mode,
                    "max_rel_diff": check.max_rel_diff,
                    "tolerance": check.tolerance,
                    "passed": check.passed,
                    "explanation": check.why,
                }
            )
    report = pd.DataFrame(rows, columns=list(REPORT_COLUMNS))
    # "passed" is NA where a quantity could not be compared (said in "explanation")
    report["passed"] = report["passed"].astype("boolean")
    return report


@dataclass
class Comparison:
    """Everything :func:`run_comparison` found; ``report`` is what :func:`compare` returns."""

    analysis: Analysis
    report: pd.DataFrame
    r: dict[str, np.ndarray | None]
    mocapfda: dict[str, dict[str, np.ndarray | None]]
    versions: dict[str, str | None]
    r_warnings: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        """Every compared quantity within its tolerance (NA rows were not compared)."""
        return bool(self.report["passed"].dropna().all())

    def as_dict(self) -> dict[str, Any]:
        """The json document."""
        records = self.report.astype(object).where(self.report.notna(), None)
        return {
            **self.versions,
            "settings": self.analysis.settings(),
            "r_warnings": self.r_warnings,
            "passed": self.passed,
            "checks": records.to_dict(orient="records"),
        }

    def to_markdown(self) -> str:
        """The report as a Markdown document."""
        v = self.versions
        s = self.analysis.settings()
        h = s["harmfdpar"]
        harm = f"{h['basis']}, lambda {h['lambda']:g}" if h else "fdPar(basis) (lambda 0)"
        lines = [
            "# Your analysis: mocapfda vs R fda",
            "",
            f"- R {v.get('r_version')}, fda {v.get('fda_version')}, rpy2 {v.get('rpy2_version')}",
            f"- curves: {s['n_curves']} x {s['n_points']} points, variable(s) {', '.join(s['variables'])}",
            (
                f"- basis {s['basis']}, Lfd {s['lfd']}, lambda {s['lambda']:g}, nharm {s['nharm']}, "
                f"{'centred' if s['centerfns'] else 'uncentred'}, harmonics {harm}"
            ),
            f"- R warnings: {'; '.join(self.r_warnings) if self.r_warnings else 'none'}",
            f"- overall: **{'PASSED' if self.passed else 'FAILED'}**",
            "",
            (
                "max_rel_diff = max|mocapfda - R| / max|R| over the whole quantity. `r`: inprod='r' "
                "(R's numerical integrals reproduced); `exact`: mocapfda's exact integrals."
            ),
            "",
            "| quantity | mode | max_rel_diff | tolerance | passed | explanation |",
            "|---|---|---|---|---|---|",
        ]
        for row in self.report.itertuples(index=False):
            diff = "-" if np.isnan(row.max_rel_diff) else f"{row.max_rel_diff:.1e}"
            tol = "-" if np.isnan(row.tolerance) else f"{row.tolerance:.0e}"
            ok = "-" if pd.isna(row.passed) else ("yes" if row.passed else "**NO**")
            lines.append(f"| {row.quantity} | {row.mode} | {diff} | {tol} | {ok} | {row.explanation} |")
        lines += ["", "![harmonics](harmonics.png)", ""]
        return "\n".join(lines)

    def write(self, out: str | Path) -> dict[str, Path]:
        """Write ``compare.json``, ``compare.md`` and ``harmonics.png`` into ``out``."""
        from crosscheck.report import FigureData, _figure

        directory = Path(out)
        directory.mkdir(parents=True, exist_ok=True)
        paths = {
            "json": directory / "compare.json",
            "md": directory / "compare.md",
            "figure": directory / "harmonics.png",
        }
        paths["json"].write_text(json.dumps(self.as_dict(), indent=1) + "\n")
        paths["md"].write_text(self.to_markdown())
        r_harm = self.r["harmonics_on_grid"]
        py_harm = self.mocapfda["r"]["harmonics_on_grid"]
        assert r_harm is not None and py_harm is not None
        _figure(
            FigureData(
                "R (wide) vs mocapfda inprod='r' (dashed)",
                self.analysis.argvals,
                r_harm,
                py_harm,
                self.analysis.variables,
            ),
            paths["figure"],
        )
        return paths


def run_comparison(spec: Analysis) -> Comparison:
    """Both sides on a checked analysis, and the report (:class:`Comparison`; R first).

    Raises
    ------
    crosscheck.rbridge.RUnavailable
        R, rpy2 or fda missing: raised before mocapfda computes anything.
    """
    r_out, r_warned = run_r(spec)  # first: without R this fails before any work
    py_out = {mode: run_mocapfda(spec, mode) for mode in MODES}
    report = report_rows(spec, r_out, py_out)
    versions = get_session(require_fda=True).versions.as_dict()
    report.attrs.update(versions=versions, settings=spec.settings(), r_warnings=r_warned)
    return Comparison(spec, report, r_out, py_out, versions, r_warned)


def compare(
    argvals: Any,
    y: Any,
    basis: Any,
    lfd: Any = None,
    lambda_: float = 0.0,
    nharm: int = 2,
    centerfns: bool = True,
    harmfdpar: Any = None,
    *,
    variables: str | Sequence[str] | None = None,
    level: str = "session",
) -> pd.DataFrame:
    """Run your analysis in R fda and in mocapfda (both ``inprod`` modes) and compare.

    ``smooth.basis(argvals, y, fdPar(basis, lfd, lambda))`` -> ``pca.fd(fd,
    nharm, harmfdPar, centerfns)`` -> the f-PCA filter's reconstruction, on
    exactly the same numbers on both sides. Also callable as
    ``crosscheck.compare(...)``.

    Parameters
    ----------
    argvals : array_like (n_points,) or None
        The sample points; ``None`` when ``y`` carries its grid (FDataGrid,
        curves table).
    y : ndarray, FDataGrid or pandas.DataFrame
        R's points x curves (x variables) array; a scikit-fda ``FDataGrid``;
        or the tidy table of ``mocapfda curves`` (then ``variables`` chooses
        the curves).
    basis : str or skfda FourierBasis / BSplineBasis
        ``"bspline:30:4"``, ``"fourier:21"`` (on the range of ``argvals``),
        or a basis from :func:`mocapfda.rfda.create_bspline_basis` /
        :func:`~mocapfda.rfda.create_fourier_basis`.
    lfd : int or LinearDifferentialOperator, optional
        Smoothing operator (R's ``Lfdobj``); ``None`` is ``fdPar``'s default
        (harmonic acceleration for Fourier, ``D^(norder-2)`` for B-splines).
    lambda_ : float, default 0
        Smoothing parameter, >= 0.
    nharm : int, default 2
        Harmonics of ``pca.fd`` (R's default 2); the filter keeps as many. At
        most the number of modes the data determine: a harmonic whose
        eigenvalue is at rounding level (below :data:`ROUNDING_LEVEL` times the
        first, as for curves that vary in fewer dimensions than ``nharm``) is
        refused, since R and mocapfda would each pick it by rounding.
    centerfns : bool, default True
    harmfdpar : None, float or FdPar
        ``None`` is R's ``fdPar(fdobj)`` (lambda 0); a float is a lambda for
        the harmonics on the data basis with its default operator; or a
        :func:`mocapfda.rfda.fdpar`.
    variables : str or sequence of str, optional
        With a curves table: the ``"joint.angle"`` name(s) to compare;
        several give a multivariate analysis (R's 3-D arrays). With an
        array or FDataGrid: names for its variables (for the report).
    level : {"session", "cycle"}, default "session"
        With a curves table: one curve per session (its session curve, or
        the mean of its cycles) or one per cycle
        (:func:`mocapfda.sessions.curves_to_fdatagrid`).

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity, mode, max_rel_diff, tolerance, passed,
        explanation``; one row per quantity (coefs, df, gcv, values_on_grid,
        pca_values, varprop, harmonics, scores, filtered,
        filtered_fpcafilter) and mode ("exact", "r"). ``attrs`` holds the R /
        fda / rpy2 versions, the settings and R's warnings.

    Raises
    ------
    ValueError, TypeError
        Bad input (unknown variable, unparsable basis spec, negative lambda,
        ``nharm`` beyond the modes the data determine, ...), before R runs.
    crosscheck.rbridge.RUnavailable
        R, rpy2 or fda missing (the message says what to install); use
        :func:`crosscheck.export.export_r` to check with R elsewhere.

    Examples
    --------
    >>> import numpy as np
    >>> from crosscheck.rbridge import r_status
    >>> t = np.linspace(0, 1, 41)
    >>> rng = np.random.default_rng(0)
    >>> y = np.sin(2 * np.pi * t)[:, None] * rng.normal(1, 0.2, 8) + 0.02 * rng.normal(size=(41, 8))
    >>> if r_status()[0]:
    ...     report = compare(t, y, "bspline:12:4", lambda_=1e-5, nharm=2)
    ...     ok = bool(report.query("mode == 'r'")["passed"].all())
    ... else:  # no R fda here
    ...     ok = True
    >>> ok
    True
    """
    spec = prepare(argvals, y, basis, lfd, lambda_, nharm, centerfns, harmfdpar, variables, level)
    return run_comparison(spec).report
