"""The gait experiment (the paper's Figures 5 and 6): the command line (options, checks before computing, output folder, printing)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from mocapfda.cli import atomic_write_text, check_out_dir, make_out_dir
from mocapfda.experiments._report import (
    EQ17_NOTE,
    format_table,
    nonnegative_float,
    nonnegative_int,
    positive_int,
    seed_range,
    seed_rows_jsonable,
    write_json,
)
from mocapfda.experiments.gait.api import DEFAULT_N_BASIS, run_gait, seeds_gait, sweep
from mocapfda.experiments.gait.curves import NORMALISATIONS
from mocapfda.experiments.gait.report import format_seeds_table, format_table_gait, plot_bands, plot_sessions, summary
from mocapfda.filter import check_n_components

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``mocapfda gait``."""
    parser.add_argument("--subjects", type=positive_int, default=10, metavar="N", help="subjects (default 10)")
    parser.add_argument(
        "--sessions", type=positive_int, default=10, metavar="N", help="sessions per subject (default 10)"
    )
    parser.add_argument(
        "--trials", type=positive_int, default=6, metavar="N", help="walking trials per session (default 6)"
    )
    parser.add_argument(
        "--radius-cm",
        type=nonnegative_float,
        default=2.0,
        metavar="R",
        help="placement errors uniform within this radius in cm (default 2)",
    )
    parser.add_argument(
        "--components",
        type=nonnegative_int,
        default=1,
        metavar="L",
        help="f-PCA modes kept (default 1; 0: the sessions' mean only)",
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="root random seed (default 0)")
    parser.add_argument(
        "--points", type=positive_int, default=101, metavar="P", help="samples per stride (default 101)"
    )
    parser.add_argument(
        "--basis",
        type=positive_int,
        default=DEFAULT_N_BASIS,
        metavar="K",
        help=f"odd number of Fourier basis functions (default {DEFAULT_N_BASIS})",
    )
    parser.add_argument(
        "--normalisation",
        choices=NORMALISATIONS,
        default="linear",
        help="time normalisation of strides: linear (default) or DTW to the session mean",
    )
    parser.add_argument(
        "--uncentred",
        action="store_true",
        help="uncentred f-PCA (the paper's equation 11) instead of centred (R's pca.fd default)",
    )
    parser.add_argument(
        "--remove-dominant",
        action="store_true",
        help="remove the L dominant modes instead of keeping them (NOT the paper's filter; a diagnostic)",
    )
    parser.add_argument(
        "--sweep",
        action="store_true",
        help="also tabulate L = 1, 2, 3, centred and uncentred, keeping and removing the dominant modes",
    )
    parser.add_argument(
        "--seeds",
        type=positive_int,
        default=1,
        metavar="K",
        help="also run seeds S..S+K-1 and report every figure as mean and 95 %% interval over them, for the "
        "paper's filter and each reading of its ambiguities (writes seeds.md, a markdown table); default 1",
    )
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--out", required=True, type=str, metavar="DIR", help="directory for summary.json and figures")

    parser.add_argument(
        "--write-c3d",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write the simulated trials (and a static trial per subject) as C3D files and a manifest.csv "
        "for `mocapfda curves --model lower_limb`",
    )


def _check_cli(args: argparse.Namespace) -> None:
    """Refuse, before simulating, options whose result would be meaningless (messages name the options)."""
    if args.seed < 0:
        raise ValueError(f"--seed must be a non-negative int, got {args.seed}")
    if getattr(args, "write_c3d", None) is not None:
        check_out_dir(args.write_c3d, create=False, option="--write-c3d")  # the C3D folder too, before computing
    if args.basis < 3 or args.basis % 2 == 0:
        raise ValueError(
            f"--basis {args.basis}: a Fourier basis is a constant plus sine/cosine pairs, so --basis must be odd "
            f"and >= 3 (default {DEFAULT_N_BASIS})"
        )
    if args.points < args.basis:
        raise ValueError(
            f"--points {args.points} gives fewer samples per stride than the --basis {args.basis} functions to "
            f"fit; pass --points {args.basis} or more (default 101), or a smaller odd --basis (>= 3)"
        )
    if args.sessions < 2:
        raise ValueError(f"--sessions {args.sessions}: need at least 2 sessions per subject to filter and compare them")
    check_n_components(
        args.components,
        args.sessions,
        centering=not args.uncentred,
        n_basis=args.basis,
        keep="minor" if args.remove_dominant else "dominant",
    )


def run(args: argparse.Namespace) -> int:
    """Run from parsed CLI options: write summary.json and the figures, then print the tables.

    Options and the output folder are checked before anything is simulated;
    the folder is made only when results are written, and the files are
    written before the tables are printed (``| head`` cuts the printout only).
    """
    start = time.perf_counter()
    try:
        _check_cli(args)
        out = check_out_dir(args.out, create=False)  # made only when the results are written
        result = run_gait(
            args.subjects,
            args.sessions,
            args.trials,
            args.radius_cm,
            args.components,
            args.seed,
            centering=not args.uncentred,
            n_points=args.points,
            n_basis=args.basis,
            normalisation=args.normalisation,
            keep="minor" if args.remove_dominant else "dominant",
            progress=not args.no_progress,
        )
        seed_rows: list[dict[str, Any]] = []
        if args.seeds > 1:
            seed_rows, _ = seeds_gait(
                seed_range(args.seed, args.seeds),
                args.subjects,
                args.sessions,
                args.trials,
                args.radius_cm,
                args.components,
                n_points=args.points,
                n_basis=args.basis,
                normalisation=args.normalisation,
                curves={args.seed: result.curves},
                progress=not args.no_progress,
            )
    except ValueError as err:
        print(f"mocapfda gait: error: {err}", file=sys.stderr)
        return 2
    extra: dict[str, Any] = {}
    sweep_rows: list[dict[str, Any]] = []
    if args.sweep:
        sweep_rows = sweep(result.curves, n_basis=args.basis, keep=("dominant", "minor"))
        extra["sweep"] = sweep_rows
    if seed_rows:
        extra["over_seeds"] = {
            "seeds": list(seed_range(args.seed, args.seeds)),
            "interval": "95 % confidence interval of the mean over seeds (Student t)",
            "note": EQ17_NOTE,
            "rows": seed_rows_jsonable(seed_rows),
        }
    make_out_dir(out)
    written = [write_json(out / "summary.json", summary(result, extra))]
    if seed_rows:
        md = out / "seeds.md"
        atomic_write_text(md, _seeds_markdown(args, seed_rows))
        written.append(md)
    if not args.no_figures:
        written.append(plot_sessions(result, out / "figure5_before.png"))
        written.append(plot_sessions(result, out / "figure6_after.png", after=True))
        written.append(plot_bands(result, out / "mean_sd_bands.png"))
    print(format_table_gait(result))
    if sweep_rows:
        print(
            "\nSweep over L, centring, and keeping (the paper) or removing the L dominant modes (means over the 15 variables):"
        )
        print(
            format_table(
                ["L", "centred", "modes", "reduction %", "RMSE truth before", "RMSE truth after", "closer to truth"],
                [
                    [
                        r["n_components"],
                        str(r["centering"]),
                        "removed" if r["keep"] == "minor" else "kept",
                        r["mean_reduction_pct"],
                        r["truth_rmse_before_deg"],
                        r["truth_rmse_after_deg"],
                        f"{r['n_closer_to_truth']}/15",
                    ]
                    for r in sweep_rows
                ],
            )
        )
    if seed_rows:
        span = f"seeds {args.seed}..{args.seed + args.seeds - 1}"
        print(f"\nOver {span}: mean [95 % interval of the mean]; every reading, means over the 15 variables:")
        print(format_seeds_table(seed_rows))
        print(f"\nThe paper's filter per variable over {span}:")
        print(format_seeds_table(seed_rows, variable=None))
        print(EQ17_NOTE)
    print(f"wrote {', '.join(str(p) for p in written)} ({time.perf_counter() - start:.1f} s)")
    if getattr(args, "write_c3d", None) is not None:
        from mocapfda.simulate.gait import write_gait_c3d

        manifest = write_gait_c3d(args.write_c3d, args.subjects, args.sessions, args.trials, args.radius_cm, args.seed)
        print(f"wrote the trials as C3D files, listed in {manifest}")
    return 0


def _seeds_markdown(args: argparse.Namespace, rows: list[dict[str, Any]]) -> str:
    command = " ".join(
        ["mocapfda gait", "--seeds", str(args.seeds)]
        + (["--seed", str(args.seed)] if args.seed else [])
        + (["--subjects", str(args.subjects)] if args.subjects != 10 else [])
        + (["--sessions", str(args.sessions)] if args.sessions != 10 else [])
        + (["--trials", str(args.trials)] if args.trials != 6 else [])
        + (["--components", str(args.components)] if args.components != 1 else [])
    )
    return (
        f"Gait, {args.subjects} subjects x {args.sessions} sessions x {args.trials} trials, mean between-session "
        f"variance (deg^2) and RMSE against the truth (deg), means over the 15 variables; mean [95 % interval of "
        f"the mean] over seeds {args.seed}..{args.seed + args.seeds - 1} (`{command}`).\n\n"
        + format_seeds_table(rows, markdown=True)
        + "\n\n"
        + EQ17_NOTE
        + "\n"
    )
