"""``python -m crosscheck parity``: mocapfda against R fda, quantity by quantity.

Modes:

``live``
    generate each case's inputs now (``--seed`` overrides every case's seed),
    run R fda through rpy2 and mocapfda on the same arrays.
``fixtures``
    compare mocapfda with R outputs recorded earlier (``crosscheck/fixtures``),
    on the recorded inputs.
``auto``
    ``live`` when R and fda load, else ``fixtures``; the report says which.

Each quantity is compared in both ``inprod`` modes of mocapfda ("exact" and
"r") with the tolerance and explanation of :func:`crosscheck.agreement.tolerance`.
The exit status is 0 only when every check passed.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser()
>>> add_arguments(parser)
>>> args = parser.parse_args(["--mode", "fixtures", "--out", "report"])
>>> args.mode, args.seed
('fixtures', None)
>>> run_parity(mode="fixtures", seed=1)
Traceback (most recent call last):
...
ValueError: --seed makes fresh inputs, which needs R: use --mode live, or drop --seed
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TypeVar

import numpy as np

from crosscheck.agreement import Check, compare_quantity, tolerance
from crosscheck.cases import (
    BASIS_CASES,
    FIT_CASES,
    BasisCase,
    BasisSpec,
    CaseInputs,
    FitCase,
    make_inputs,
)
from crosscheck.cases_analyses import ANALYSES_CASES_BY_NAME, analyses_case_checks
from crosscheck.cases_fdops import (
    FDOPS_CASES,
    FdopsCase,
    fdops_checks,
    fdops_inputs,
    load_fdops_fixtures,
)
from crosscheck.cases_registration import (
    REGISTRATION_CASES_BY_NAME,
    registration_checks,
)
from crosscheck.cases_smooth import SMOOTH_CASES_BY_NAME, SMOOTH_FIXTURES, smooth_checks
from crosscheck.rbridge import get_session, noting_r_warnings, r_status
from crosscheck.report import FigureData, ParityResult, write_report
from crosscheck.store import DEFAULT_DIR, load_fixtures

__all__ = ["FIGURE_CASES", "add_arguments", "run", "run_parity"]

MODES = ("exact", "r")
T = TypeVar("T")
# cases whose harmonics are drawn, R's over mocapfda's
FIGURE_CASES = ("robot2cm_fourier21_pen", "gait3_fourier21_pen")


@functools.lru_cache(maxsize=32)
def _integration_error_note(spec: BasisSpec, rangeval: tuple[float, float]) -> str:
    """R's own integration error for a basis, for the "why" of exact-mode checks.

    mocapfda's r mode reproduces R's Gram and penalty matrices to rounding
    (the basis cases pin that), so their distance to the exact matrices is
    R's integration error, computed here without R.
    """
    from crosscheck.agreement import max_rel_diff
    from mocapfda import rfda

    basis = spec.make(rangeval)
    lfd = rfda.fdpar(basis).lfd
    gram = max_rel_diff(rfda.inprod(basis, basis, inprod="r"), rfda.inprod(basis, basis, inprod="exact"))
    pen = max_rel_diff(
        rfda.eval_penalty(basis, lfd, inprod="r"),
        rfda.eval_penalty(basis, lfd, inprod="exact"),
    )
    return f" [R's integration error on this basis: inprod Gram {gram:.1e}, default penalty {pen:.1e}]"


def _with_r_warnings(fun: Callable[..., T], *args: object) -> tuple[T, str]:
    """Call an R-side function; R's warnings go into the report (and stay warnings)."""
    value, messages = noting_r_warnings(fun, *args)
    return value, (f"; {'; '.join(messages)}" if messages else "")


def _input_note(inputs: CaseInputs) -> str:
    variables = f", variables {', '.join(inputs.variables)}" if inputs.nvar > 1 else ""
    return f", seed {inputs.seed}, y {inputs.y.shape} (points x curves{' x variables' if inputs.nvar > 1 else ''}){variables}"


def _fit_checks(
    case: FitCase,
    inputs: CaseInputs,
    r_out: dict[str, np.ndarray],
    figures: list[FigureData],
) -> list[Check]:
    from crosscheck.agreement import max_rel_diff
    from crosscheck.pyside import py_fit_case

    outputs: dict[str, dict[str, np.ndarray]] = {}
    checks: list[Check] = []
    for mode in MODES:
        try:
            outputs[mode] = py_fit_case(case, inputs, mode)
        except Exception as exc:  # noqa: BLE001 - a crash is a failed check, reported with its message
            checks.append(Check.raised(case.name, "all", mode, exc))
    for mode, py_out in outputs.items():
        for quantity in py_out:
            # the filter's output is compared with the same R reconstruction
            r_key = "filtered" if quantity == "filtered_fpcafilter" else quantity
            if r_key not in r_out or quantity == "harmonics_on_grid":
                continue
            tol, why = tolerance(
                quantity,
                mode,
                basis_kind=case.basis.kind,
                smooth_lambda=case.smooth_lambda,
                pca_lambda=case.pca_lambda,
            )
            if mode == "exact":
                why += _integration_error_note(case.basis, inputs.rangeval)
                if "r" in outputs and quantity in outputs["r"]:
                    # the two modes differ only in how they integrate: when the r mode
                    # matches R, this number is the whole exact-vs-R difference
                    own = max_rel_diff(py_out[quantity], outputs["r"][quantity])
                    why += f" [mocapfda exact vs its r mode: {own:.1e}]"
            checks.append(compare_quantity(case.name, quantity, mode, py_out[quantity], r_out[r_key], tol, why))
        for quantity in (q for q in r_out if q not in py_out):
            checks.append(Check.missing(case.name, quantity, mode, "mocapfda did not produce it"))
    if "exact" in outputs and case.name in FIGURE_CASES:
        figures.append(
            FigureData(
                case.name,
                inputs.argvals,
                r_out["harmonics_on_grid"],
                outputs["exact"]["harmonics_on_grid"],
                inputs.variables,
            )
        )
    return checks


def _basis_checks(case: BasisCase, r_out: dict[str, np.ndarray]) -> list[Check]:
    from crosscheck.pyside import py_basis_case

    checks: list[Check] = []
    for mode in MODES:
        try:
            py_out = py_basis_case(case, mode)
        except Exception as exc:  # noqa: BLE001
            checks.append(Check.raised(case.name, "all", mode, exc))
            continue
        for quantity, theirs in r_out.items():
            tol, why = tolerance(quantity, mode, basis_kind=case.basis.kind)
            checks.append(compare_quantity(case.name, quantity, mode, py_out[quantity], theirs, tol, why))
    return checks


def run_parity(
    mode: str = "auto",
    seed: int | None = None,
    fixtures: str | Path = DEFAULT_DIR,
    cases: Sequence[str] | None = None,
) -> ParityResult:
    """Run the comparison.

    Parameters
    ----------
    mode : {"auto", "live", "fixtures"}
    seed : int, optional
        Fresh inputs for every fit case (live only).
    fixtures : path
        Directory of recorded outputs (fixtures mode).
    cases : sequence of str, optional
        Case names to run (default: all).

    Returns
    -------
    ParityResult

    Raises
    ------
    ValueError
        Unknown mode or case, or ``seed`` with fixtures.
    RUnavailable
        ``mode="live"`` without R / fda.
    """
    if mode not in ("auto", "live", "fixtures"):
        raise ValueError(f"mode must be 'auto', 'live' or 'fixtures', got {mode!r}")
    all_cases = {c.name: c for c in FIT_CASES + BASIS_CASES + FDOPS_CASES}
    smooth_names = list(SMOOTH_CASES_BY_NAME)  # smooth.basis arguments: crosscheck.cases_smooth
    wanted = list(all_cases) + smooth_names if cases is None else list(cases)
    # landmarkreg / register.fd: crosscheck.cases_registration
    registration = [
        n for n in (REGISTRATION_CASES_BY_NAME if cases is None else wanted) if n in REGISTRATION_CASES_BY_NAME
    ]
    # fRegress, permutation tests, monotone / positive smooths, CCA, PDA: crosscheck.cases_analyses
    analyses = [n for n in (ANALYSES_CASES_BY_NAME if cases is None else wanted) if n in ANALYSES_CASES_BY_NAME]
    wanted = [name for name in wanted if name not in REGISTRATION_CASES_BY_NAME and name not in analyses]
    unknown = [name for name in wanted if name not in all_cases and name not in smooth_names]
    if unknown:
        known = sorted(all_cases) + smooth_names + sorted(REGISTRATION_CASES_BY_NAME) + sorted(ANALYSES_CASES_BY_NAME)
        raise ValueError(f"unknown case(s) {unknown}; known: {known}")
    if mode == "auto":
        ok, why = r_status(require_fda=True)
        used = "live" if ok else "fixtures"
        note = (
            f"auto: R and fda load ({why})"
            if ok
            else f"auto: R/fda unavailable, used recorded fixtures ({why.split('. ')[0]})"
        )
    else:
        used, note = mode, f"{mode} requested"
    if used == "fixtures" and seed is not None:
        raise ValueError("--seed makes fresh inputs, which needs R: use --mode live, or drop --seed")
    if seed is not None and (not isinstance(seed, (int, np.integer)) or isinstance(seed, bool)):
        raise TypeError(f"seed must be an int, got {type(seed).__name__}")

    checks: list[Check] = []
    figures: list[FigureData] = []
    descriptions: dict[str, str] = {}
    if used == "live":
        session = get_session(require_fda=True)  # raises RUnavailable with install help
        versions = session.versions.as_dict()
        from crosscheck.rside import r_basis_case, r_fit_case

        for name in (n for n in wanted if n in all_cases):
            case = all_cases[name]
            descriptions[name] = case.describe()
            if isinstance(case, FdopsCase):  # issue-12 functions (crosscheck/cases_fdops.py)
                from crosscheck.cases_fdops import r_fdops_case

                fcase = case if seed is None else dataclasses.replace(case, seed=seed)
                inputs_f = fdops_inputs(fcase)
                r_out, r_warned = _with_r_warnings(r_fdops_case, fcase, inputs_f)
                descriptions[name] = fcase.describe() + r_warned
                checks += fdops_checks(fcase, inputs_f, r_out)
            elif isinstance(case, FitCase):
                try:
                    inputs = make_inputs(case, seed)
                except ValueError as exc:
                    checks.append(Check.missing(name, "inputs", "exact", str(exc)))
                    continue
                descriptions[name] += _input_note(inputs)
                r_out, r_warned = _with_r_warnings(r_fit_case, case, inputs)
                descriptions[name] += r_warned
                checks += _fit_checks(case, inputs, r_out, figures)
            else:
                r_out, r_warned = _with_r_warnings(r_basis_case, case)
                descriptions[name] += r_warned
                checks += _basis_checks(case, r_out)
    else:
        recorded = load_fixtures(fixtures)
        versions = dict(recorded.versions)
        note += f"; R outputs recorded {recorded.recorded}; the versions below are the recording's"
        fdops_recorded = {}
        if any(isinstance(all_cases.get(n), FdopsCase) for n in wanted):
            try:
                fdops_recorded = load_fdops_fixtures(Path(fixtures) / "fdops")[2]
            except FileNotFoundError:  # reported below as "no recorded fixture"
                pass
        for name in (n for n in wanted if n in all_cases):
            case = all_cases[name]
            descriptions[name] = case.describe()
            if isinstance(case, FdopsCase) and name in fdops_recorded:
                checks += fdops_checks(case, *fdops_recorded[name])
                continue
            if name not in recorded.cases and name not in fdops_recorded:
                checks.append(Check.missing_fixture(name))
                continue
            rec = recorded.cases[name]
            if isinstance(case, FitCase):
                assert rec.inputs is not None
                descriptions[name] += _input_note(rec.inputs)
                checks += _fit_checks(case, rec.inputs, rec.r_outputs, figures)
            else:
                checks += _basis_checks(case, rec.r_outputs)
    smooth_dir = Path(fixtures) / "smooth"
    smooth_dir = smooth_dir if (smooth_dir / "index.json").is_file() else SMOOTH_FIXTURES
    checks += smooth_checks(used, [n for n in wanted if n in smooth_names], descriptions, smooth_dir)
    if registration:  # crosscheck/cases_registration.py: landmarkreg and register.fd
        try:
            checks += registration_checks(used, Path(fixtures) / "registration", registration, seed)
        except FileNotFoundError as exc:
            checks.append(Check.missing("registration", "fixture", "r", str(exc)))
        descriptions.update({n: REGISTRATION_CASES_BY_NAME[n].describe() for n in registration})
    if analyses:
        checks += analyses_case_checks(used, Path(fixtures) / "analyses", analyses, seed)
        descriptions.update({n: ANALYSES_CASES_BY_NAME[n].describe() for n in analyses})
    return ParityResult(
        mode=used,
        versions=versions,
        note=note,
        seed=seed,
        checks=checks,
        cases=descriptions,
        figures=figures,
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the ``parity`` subcommand."""
    parser.add_argument(
        "--mode",
        choices=("auto", "live", "fixtures"),
        default="auto",
        help="live: run R now; fixtures: recorded R outputs; auto: live if R and fda load",
    )
    parser.add_argument("--seed", type=int, default=None, help="fresh inputs from this seed (live only)")
    parser.add_argument(
        "--out",
        required=True,
        help="directory for crosscheck.json, crosscheck.md and figures",
    )
    parser.add_argument("--fixtures", default=str(DEFAULT_DIR), help="recorded fixtures directory")
    parser.add_argument(
        "--case",
        action="append",
        dest="cases",
        default=None,
        help="run only this case (repeatable)",
    )


def run(args: argparse.Namespace) -> int:
    """Run parity, write the report, print the summary; 0 only when all passed."""
    from crosscheck.rbridge import RUnavailable

    try:
        result = run_parity(mode=args.mode, seed=args.seed, fixtures=args.fixtures, cases=args.cases)
    except (ValueError, TypeError, FileNotFoundError, RUnavailable) as exc:
        print(f"crosscheck parity: {exc}", file=sys.stderr)
        return 2
    paths = write_report(result, args.out)
    v = result.versions
    print(f"mode: {result.mode} ({result.note})")
    print(f"R {v.get('r_version')}, fda {v.get('fda_version')}, rpy2 {v.get('rpy2_version')}")
    from crosscheck.report import markdown_table

    print(markdown_table(result.checks))
    failed = [c for c in result.checks if not c.passed]
    for c in failed:
        print(f"FAILED {c.case} {c.quantity} [{c.inprod}]: {c.max_rel_diff:.2e} > {c.tolerance:.1e}: {c.why}")
    print(
        f"{'PASSED' if result.passed else 'FAILED'}: {len(result.checks) - len(failed)}/{len(result.checks)} "
        f"checks; report in {paths['md']}"
    )
    return 0 if result.passed else 1
