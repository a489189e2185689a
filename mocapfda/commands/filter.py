"""The f-PCA filter (Haratian et al. 2014) on a curves table, per group and per variable."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

DESCRIPTION = """The f-PCA filter on a curves table (from `mocapfda curves`), per group and per variable.

The session curves (the mean over each session's cycles; taken as they are if the table
already holds session curves) of each group (--by subject: the sessions of one subject;
--by none: all sessions together) are filtered variable by variable with FPCAFilter
(keep the mean and the --components dominant modes; --keep minor removes them instead).
FPCAFilter's default basis (cubic B-splines) fits non-periodic curves too.

Writes to --out:
  curves.parquet, curves.csv  the filtered session curves, same columns (trial "", cycle -1)
  summary.json                between-session variance before and after, and its reduction,
                              per variable and group
  <joint>.<angle>.png         before/after figures (first group)

The output folder is checked before any work; rerunning into a folder that holds results
is refused unless --overwrite. Outputs are written to a temporary name and renamed.
With --scheduler (sync, threads, processes, or a dask.distributed address; needs the `dask`
extra) CURVES may be the dataset folder of `mocapfda curves --scheduler`: each subject
partition is one Dask task; with --by none the f-PCA runs out of core (per-partition sums,
one small eigenproblem), and curves.parquet and scores.parquet are written per partition as
dataset folders (no curves.csv, no figures). A dataset folder without --scheduler is read
into memory and filtered as a table.
Exit status: 0 done, 1 a group could not be filtered, 2 bad arguments/input/output folder."""

OUTPUTS = ("curves.parquet", "curves.csv", "summary.json")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("curves", metavar="CURVES", help="curves.parquet or curves.csv written by `mocapfda curves`")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument(
        "--components",
        type=_components,
        default=1,
        metavar="L",
        help="dominant modes kept: an integer (default 1; 0: the mean only), or a proportion of variance in (0, 1)",
    )
    parser.add_argument(
        "--keep",
        choices=("dominant", "minor"),
        default="dominant",
        help="keep the mean and the L dominant modes (the paper's filter, default) or remove them (keep the rest)",
    )
    parser.add_argument(
        "--method",
        choices=("fpca", "placement"),
        default="fpca",
        help="fpca: the paper's f-PCA filter per variable (default); placement: undo each session's constant "
        "segment rotations per joint (PlacementFilter, robust), which keeps real changes rotations cannot express",
    )
    parser.add_argument(
        "--model",
        default=None,
        metavar="MODEL",
        help="--method placement: the marker model (a built-in name or a .toml file) the angles were computed "
        "with, for each joint's sequence, angle names, signs and parent; default: clinical sequences, angles "
        "named by their axes (x, y, z)",
    )
    parser.add_argument(
        "--by",
        choices=("subject", "none"),
        default="subject",
        help="filter each subject's sessions apart (default) or all together",
    )
    parser.add_argument("--overwrite", action="store_true", help="replace the results of an earlier run in --out")
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="{sync,threads,processes,ADDRESS}",
        help="filter a curves dataset on Dask, one task per subject partition (default: in memory)",
    )


def _components(text: str) -> int | float:
    """argparse type for --components: an int >= 0, or a float in (0, 1)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--components must be an integer >= 0 or a proportion in (0, 1), got {text!r}"
        ) from None
    if value.is_integer() and value >= 0 and "." not in text:
        return int(value)
    if 0 < value < 1:
        return value
    raise argparse.ArgumentTypeError(f"--components must be an integer >= 0 or a proportion in (0, 1), got {text!r}")


def run(args: argparse.Namespace) -> int:
    from mocapfda._validate import one_line
    from mocapfda.cli import atomic_write_text, check_out_dir
    from mocapfda.commands._common import EXIT_FAILED, EXIT_USAGE, print_reductions, say_error
    from mocapfda.pipeline import filter_table
    from mocapfda.sessions import read_curves, write_curves

    if args.scheduler is not None and args.method != "fpca":
        say_error("--method placement runs in memory only; drop --scheduler (a subject's sessions are small)")
        return EXIT_USAGE
    if args.scheduler is not None:  # Dask over a dataset (mocapfda.scale)
        from mocapfda.commands._scale import run_filter

        return run_filter(args)
    try:
        if Path(args.curves).is_dir():  # a dataset of `curves --scheduler`, small enough for memory
            from mocapfda.scale import read_dataset

            table = read_dataset(args.curves)
        else:
            table = read_curves(args.curves)
        if table.empty:
            raise ValueError(f"{args.curves}: the curves table is empty")
        out = check_out_dir(args.out, OUTPUTS, overwrite=args.overwrite, inputs=(args.curves,))
    except ValueError as exc:
        say_error(one_line(exc))
        return EXIT_USAGE
    try:
        model = None
        if args.method == "placement" and args.model is not None:
            from mocapfda.model import load_model

            model = load_model(args.model)
        filtered, summary = filter_table(table, args.components, args.by, args.keep, args.method, model)
    except Exception as exc:  # noqa: BLE001 - one line, never a traceback
        say_error(one_line(exc))
        return EXIT_FAILED
    summary["input"] = str(args.curves)
    write_curves(filtered, out / "curves.parquet")
    write_curves(filtered, out / "curves.csv")
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    if not args.no_figures:
        _figures(table, filtered, out)
    print_reductions(summary)
    return 0


def _figures(before: Any, after: Any, out: Path) -> None:
    # a Figure of its own, not pyplot: switching the process to Agg would turn off every
    # inline figure of a notebook that runs this after (the from_c3d_files vignette lost two)
    from matplotlib.figure import Figure

    from mocapfda.cli import atomic_savefig
    from mocapfda.sessions import session_curves, variables_of

    sess = session_curves(before)
    first = str(sess["subject"].iloc[0])
    for var in variables_of(after):
        joint, angle = var.split(".", 1)
        fig = Figure(figsize=(9, 3.5))
        axes = fig.subplots(1, 2, sharey=True)
        for ax, tab, title in ((axes[0], sess, "before"), (axes[1], after, "after")):
            sel = tab[(tab.joint == joint) & (tab.angle == angle) & (tab.subject == first)]
            for _, g in sel.groupby("session", sort=False):
                ax.plot(g["pct"], g["value"], lw=1)
            ax.set_title(f"{title} (subject {first})")
            ax.set_xlabel("% of cycle")
        axes[0].set_ylabel(f"{var} (deg)")
        fig.tight_layout()
        atomic_savefig(fig, out / f"{var}.png", dpi=100)
