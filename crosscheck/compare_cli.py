"""``python -m crosscheck compare``: your curves file against R fda, and ``--export-r``.

Parses the options, reads the curves (:func:`crosscheck.curves.load_curves`),
checks the analysis (:func:`crosscheck.analysis.prepare`), then writes the
plain-R script (:func:`crosscheck.export.export_analysis`) and/or runs the
comparison (:func:`crosscheck.comparison.run_comparison`) and prints it.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser()
>>> add_arguments(parser)
>>> parser.parse_args(["--curves", "c.csv", "--basis", "fourier:7", "--nharm", "3"]).nharm
3
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Any

import pandas as pd

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the ``compare`` subcommand."""
    parser.add_argument(
        "--curves",
        required=True,
        help="curves file: the table of `mocapfda curves` (.parquet or .csv), or a CSV of "
        "points x curves (first column argvals)",
    )
    parser.add_argument(
        "--variable",
        action="append",
        dest="variables",
        default=None,
        help="joint.angle to compare, e.g. knee_r.flexion (repeat for several variables)",
    )
    parser.add_argument("--basis", required=True, help="bspline:NBASIS[:NORDER] or fourier:NBASIS[:PERIOD]")
    parser.add_argument("--lambda", dest="lambda_", type=float, default=0.0, help="smoothing lambda (>= 0)")
    parser.add_argument("--lfd", type=int, default=None, help="penalised derivative order (default: R's fdPar default)")
    parser.add_argument("--nharm", type=int, default=2, help="harmonics of pca.fd (R's default 2)")
    parser.add_argument("--harm-lambda", type=float, default=0.0, help="lambda of the harmonics (pca.fd's harmfdPar)")
    parser.add_argument(
        "--level",
        choices=("session", "cycle"),
        default="session",
        help="curves table: one curve per session (session curve or mean of its cycles) or per cycle",
    )
    parser.add_argument("--uncentred", action="store_true", help="pca.fd(centerfns = FALSE)")
    parser.add_argument("--out", default=None, help="directory for compare.json, compare.md, harmonics.png")
    parser.add_argument(
        "--export-r",
        default=None,
        metavar="DIR",
        help="write a plain-R script + data redoing the analysis and checking mocapfda's numbers (needs no R here)",
    )


def run(args: argparse.Namespace) -> int:
    """Run the ``compare`` subcommand: 0 all agree, 1 some check failed, 2 bad input or no R."""
    from crosscheck.analysis import prepare
    from crosscheck.comparison import run_comparison
    from crosscheck.curves import load_curves
    from crosscheck.export import export_analysis
    from crosscheck.rbridge import RUnavailable

    prog = "crosscheck compare"
    if args.out is None and args.export_r is None:
        print(f"{prog}: give --out DIR (compare with R here) and/or --export-r DIR", file=sys.stderr)
        return 2
    from mocapfda.cli import check_out_dir

    # the folders are checked before any work (mocapfda's one --out check), made only when written
    for option, value in (("--out", args.out), ("--export-r", args.export_r)):
        if value is None:
            continue
        try:
            check_out_dir(value, create=False)
        except ValueError as exc:
            print(f"{prog}: {str(exc).replace('--out', option, 1)}", file=sys.stderr)
            return 2
    try:
        argvals, y, names, curves = load_curves(args.curves, args.variables, args.level)
        spec_args: dict[str, Any] = {
            "lfd": args.lfd,
            "lambda_": args.lambda_,
            "nharm": args.nharm,
            "centerfns": not args.uncentred,
            "harmfdpar": args.harm_lambda if args.harm_lambda else None,
        }
        spec = prepare(argvals, y, args.basis, **spec_args)
        spec = dataclasses.replace(spec, variables=names, curves=curves)
    except (ValueError, TypeError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    if args.export_r is not None:
        script = export_analysis(spec, args.export_r)
        print(f"R script written: Rscript {script} (needs only R and fda)")
    if args.out is None:
        return 0
    try:
        result = run_comparison(spec)
    except RUnavailable as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    paths = result.write(args.out)
    with pd.option_context("display.max_colwidth", 60, "display.width", 160):
        print(result.report.drop(columns="explanation").to_string(index=False))
    print(f"{'PASSED' if result.passed else 'FAILED'}; report in {paths['md']}")
    return 0 if result.passed else 1
