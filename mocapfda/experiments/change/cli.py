"""Does the filter keep what matters? (error removed and real change kept, for every method): the command line (options, checks before computing, output folder, printing)."""

from __future__ import annotations

import argparse
import sys
import time

from mocapfda.cli import atomic_write_text, check_out_dir, make_out_dir
from mocapfda.experiments._report import (
    nonnegative_float,
    positive_int,
    seed_range,
    seed_rows_jsonable,
    write_json,
)
from mocapfda.experiments.change.api import CHANGES, DEFAULT_CHANGES, EXPERIMENTS, run_change
from mocapfda.experiments.change.report import format_rows, plot_tradeoff

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``mocapfda change``."""
    parser.add_argument(
        "--changes",
        default=None,
        metavar="NAMES",
        help="comma-separated changes (default: gait "
        + ",".join(DEFAULT_CHANGES["gait"])
        + "; robot-arm "
        + ",".join(DEFAULT_CHANGES["robot-arm"])
        + f"); known: {', '.join(CHANGES)}",
    )
    parser.add_argument(
        "--experiment",
        choices=EXPERIMENTS,
        default="gait",
        help="gait (default: the change in right knee flexion) or robot-arm (in its programmed flexion)",
    )
    parser.add_argument("--seeds", type=positive_int, default=5, metavar="K", help="seeds S..S+K-1 (default 5)")
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="first seed (default 0)")
    parser.add_argument("--subjects", type=positive_int, default=5, metavar="N", help="subjects (default 5)")
    parser.add_argument("--sessions", type=positive_int, default=10, metavar="N", help="sessions (default 10)")
    parser.add_argument("--trials", type=positive_int, default=3, metavar="N", help="trials per session (default 3)")
    parser.add_argument(
        "--radius-cm", type=nonnegative_float, default=2.0, metavar="R", help="placement radius, cm (default 2)"
    )
    parser.add_argument("--methods", default=None, metavar="NAMES", help="comma-separated methods (default: all)")
    parser.add_argument("--no-figures", action="store_true", help="skip the figure")
    parser.add_argument("--no-progress", action="store_true", help="no per-run timings on stderr")
    parser.add_argument("--out", required=True, metavar="DIR", help="folder for change.md, summary.json, tradeoff.png")


def run(args: argparse.Namespace) -> int:
    """Run from parsed CLI options: write change.md, summary.json and the figure, then print the table."""
    start = time.perf_counter()
    try:
        text = ",".join(DEFAULT_CHANGES[args.experiment]) if args.changes is None else args.changes
        changes = [c.strip() for c in text.split(",") if c.strip()]
        methods = None if args.methods is None else [m.strip() for m in args.methods.split(",") if m.strip()]
        if not changes:
            raise ValueError("--changes names no change")
        if args.sessions < 3:
            raise ValueError(
                f"--sessions must be at least 3 (a change needs sessions before and after), got {args.sessions}"
            )
        out = check_out_dir(args.out, create=False)
        seeds = seed_range(args.seed, args.seeds)
        rows = run_change(
            changes,
            seeds,
            args.subjects,
            args.sessions,
            args.trials,
            args.radius_cm,
            methods,
            not args.no_progress,
            args.experiment,
        )
    except ValueError as err:
        print(f"mocapfda change: error: {err}", file=sys.stderr)
        return 2
    make_out_dir(out)
    if args.experiment == "gait":
        design = (
            f"Gait simulation, {args.subjects} subjects x {args.sessions} sessions x {args.trials} trials, placement "
            f"error within {args.radius_cm:g} cm, real change in right knee flexion"
        )
    else:
        design = (
            f"Robot arm, {args.sessions} sessions, every marker moved by {args.radius_cm:g} cm, real change in the "
            "programmed flexion"
        )
    head = (
        f"{design}; mean [95 % interval of the mean] over seeds {seeds[0]}..{seeds[-1]} "
        f"(`mocapfda change --experiment {args.experiment}`).\n\n"
    )
    md = out / "change.md"
    settings = {k: v for k, v in vars(args).items() if isinstance(v, (int, float, str, bool, type(None)))}
    atomic_write_text(md, head + format_rows(rows, markdown=True) + "\n")
    written = [
        md,
        write_json(out / "summary.json", {"settings": settings, "rows": seed_rows_jsonable(rows)}),
    ]
    if not args.no_figures and any(r["change_kept"] is not None for r in rows):  # no change: nothing to plot
        written.append(plot_tradeoff(rows, out / "tradeoff.png"))
    print(format_rows(rows))
    print(f"wrote {', '.join(str(p) for p in written)} ({time.perf_counter() - start:.1f} s)")
    return 0
