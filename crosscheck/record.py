"""``python -m crosscheck record``: record R fda's outputs for the fixed cases.

Runs R (it must be available: this subcommand has no fallback) on every case
of :mod:`crosscheck.cases` with the case's own seed and writes the inputs, R's
outputs and the R / fda / rpy2 versions with :func:`crosscheck.store.save_fixtures`.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser()
>>> add_arguments(parser)
>>> parser.parse_args(["--out", "somewhere"]).out
'somewhere'
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from crosscheck.cases import BASIS_CASES, FIT_CASES, make_inputs
from crosscheck.cases_analyses import ANALYSES_CASES, record_analyses
from crosscheck.cases_fdops import FDOPS_CASES, record_fdops
from crosscheck.cases_smooth import SMOOTH_CASES, record_smooth_fixtures
from crosscheck.rbridge import RUnavailable, get_session
from crosscheck.rside import r_basis_case, r_fit_case
from crosscheck.store import DEFAULT_DIR, save_fixtures

__all__ = ["add_arguments", "record_fixtures", "run"]


def record_fixtures(out: str | Path = DEFAULT_DIR, only: str = "all") -> Path:
    """Run R on every fixed case and save the fixtures; returns the index path.

    ``only="fdops"`` records just the cases of :mod:`crosscheck.cases_fdops`
    (into ``out/fdops``), leaving the other fixtures as they are.

    Raises
    ------
    RUnavailable
        R, rpy2 or fda cannot be loaded.
    """
    session = get_session(require_fda=True)
    fdops_index = record_fdops(Path(out) / "fdops")
    if only == "fdops":
        return fdops_index
    recorded = []
    for case in FIT_CASES:
        inputs = make_inputs(case)
        recorded.append((case, inputs, r_fit_case(case, inputs)))
    for basis_case in BASIS_CASES:
        recorded.append((basis_case, None, r_basis_case(basis_case)))
    record_smooth_fixtures(Path(out) / "smooth")  # smooth.basis arguments: crosscheck.cases_smooth
    return save_fixtures(out, session.versions.as_dict(), recorded)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the ``record`` subcommand."""
    parser.add_argument(
        "--out",
        default=str(DEFAULT_DIR),
        help="fixtures directory (default: crosscheck/fixtures)",
    )
    parser.add_argument(
        "--only",
        choices=("all", "fdops", "registration", "analyses"),
        default="all",
        help="fdops / registration / analyses: record only the issue-12 function cases (crosscheck/cases_fdops.py), "
        "the registration cases (crosscheck/cases_registration.py) or the issue-25 analyses "
        "(crosscheck/cases_analyses.py, into out/analyses)",
    )


def run(args: argparse.Namespace) -> int:
    """Record; exit status 0 on success, 2 when R or fda is missing."""
    from crosscheck.cases_registration import record_registration_fixtures

    try:
        only = getattr(args, "only", "all")
        if only == "registration":  # crosscheck/cases_registration.py, into out/registration
            index = record_registration_fixtures(Path(args.out) / "registration")
        elif only == "analyses":  # crosscheck/cases_analyses.py, into out/analyses
            index = record_analyses(Path(args.out) / "analyses")
        else:
            index = record_fixtures(args.out, only)
            if only == "all":
                record_registration_fixtures(Path(args.out) / "registration")
                record_analyses(Path(args.out) / "analyses")
    except RUnavailable as exc:
        print(f"crosscheck record: {exc}", file=sys.stderr)
        return 2
    total = sum(p.stat().st_size for p in index.parent.glob("*.npz")) + index.stat().st_size
    from crosscheck.cases_registration import REGISTRATION_CASES

    counts = (
        f"{len(REGISTRATION_CASES)} registration cases and the porting vignette's script"
        if getattr(args, "only", "all") == "registration"
        else f"{len(ANALYSES_CASES)} issue-25 analyses cases"
        if getattr(args, "only", "all") == "analyses"
        else f"{len(FDOPS_CASES)} function cases"
        if getattr(args, "only", "all") == "fdops"
        else f"{len(FIT_CASES)} fit cases, {len(BASIS_CASES)} basis cases, {len(FDOPS_CASES)} function cases "
        f"and {len(SMOOTH_CASES)} smooth.basis-argument cases"
    )
    print(f"recorded {counts} into {index.parent} ({total / 1024:.0f} KiB)")
    return 0
