"""The robot-arm experiment (the paper's Table I): the command line (options, checks before computing, output folder, printing)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from mocapfda.cli import atomic_write_text, check_out_dir, make_out_dir
from mocapfda.experiments._report import (
    EQ17_NOTE,
    nonnegative_float,
    nonnegative_int,
    positive_int,
    seed_range,
    seed_rows_jsonable,
    write_json,
)
from mocapfda.experiments.robot_arm.api import run_robot_arm, seeds_robot_arm, write_robot_arm_c3d
from mocapfda.experiments.robot_arm.report import format_seeds_table, format_table_i, plot_curves, summary
from mocapfda.filter import check_n_components, default_n_basis
from mocapfda.simulate.robot_arm import (
    RobotArmGeometry,
)

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``mocapfda robot-arm``."""
    parser.add_argument(
        "--radius-cm",
        type=nonnegative_float,
        nargs="+",
        default=[1.0, 2.0],
        metavar="R",
        help="placement error radii in cm (default: 1 2, as the paper's Table I)",
    )
    parser.add_argument(
        "--sessions", type=positive_int, default=10, metavar="N", help="sessions per radius (default 10)"
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="root random seed (default 0)")
    parser.add_argument(
        "--components",
        type=nonnegative_int,
        default=1,
        metavar="L",
        help="f-PCA modes kept (default 1); 0 keeps the sessions' mean only (centred f-PCA only)",
    )
    parser.add_argument(
        "--noise-mm",
        type=nonnegative_float,
        default=0.05,
        metavar="X",
        help="lateral measurement-noise SD in mm; depth SD is 6X (default 0.05 -> 0.3 mm); 0 turns noise off",
    )
    parser.add_argument("--points", type=positive_int, default=101, metavar="P", help="samples per cycle (default 101)")
    parser.add_argument(
        "--uncentred",
        action="store_true",
        help="uncentred f-PCA (the paper's equation 11) instead of centred (R's pca.fd default)",
    )
    parser.add_argument(
        "--hinge-marker-on",
        choices=("rb1", "rb2"),
        default="rb1",
        help="body a displaced hinge marker is stuck to (default rb1; with rb2 every segment frame is rigid "
        "and the placement error is a pure constant offset)",
    )
    parser.add_argument(
        "--seeds",
        type=positive_int,
        default=1,
        metavar="K",
        help="also run seeds S..S+K-1 and report every figure as mean and 95 %% interval over them, for the "
        "paper's filter and each reading of its ambiguities (writes seeds.md, a markdown table); default 1",
    )
    parser.add_argument("--out", required=True, type=str, metavar="DIR", help="directory for summary.json and figures")

    parser.add_argument(
        "--write-c3d",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write the simulated recordings as C3D files and a manifest.csv for `mocapfda curves --model robot_arm`",
    )


def _check_cli(args: argparse.Namespace) -> None:
    """Refuse, before computing, settings whose result would be meaningless (messages name the options)."""
    n_basis = default_n_basis(args.points, periodic=True)
    if n_basis < 3:
        raise ValueError(
            f"--points {args.points} gives a Fourier basis of {n_basis} function (a constant), which cannot "
            "separate a session's shape from its offset; pass --points 4 or more (default 101)"
        )
    if args.sessions < 2:
        raise ValueError(f"--sessions {args.sessions}: f-PCA needs at least 2 sessions per radius to compare")
    check_n_components(args.components, args.sessions, centering=not args.uncentred, n_basis=n_basis)
    if args.seed < 0:
        raise ValueError(f"--seed must be a non-negative int, got {args.seed}")
    if getattr(args, "write_c3d", None) is not None:
        check_out_dir(args.write_c3d, create=False, option="--write-c3d")  # the C3D folder too, before computing


def run(args: argparse.Namespace) -> int:
    """Run the experiment from parsed CLI options; write summary.json and the figures; print the tables.

    The output folder and the options are checked before anything is
    computed; the folder is made only when the results are written, and the
    files are written before the tables are printed (so ``| head`` cuts the
    printout, not the results).
    """
    start = time.perf_counter()
    try:
        _check_cli(args)
        out = check_out_dir(args.out, create=False)  # made only when the results are written
        geometry = RobotArmGeometry(hinge_marker_body=args.hinge_marker_on)
        result = run_robot_arm(
            radii=tuple(args.radius_cm),
            n_sessions=args.sessions,
            seed=args.seed,
            n_components=args.components,
            noise_mm=args.noise_mm,
            n_points=args.points,
            centering=not args.uncentred,
            geometry=geometry,
        )
        seed_rows: list[dict[str, Any]] = []
        if args.seeds > 1:
            seed_rows, _ = seeds_robot_arm(
                radii=tuple(args.radius_cm),
                seeds=seed_range(args.seed, args.seeds),
                n_sessions=args.sessions,
                n_components=args.components,
                noise_mm=args.noise_mm,
                n_points=args.points,
                geometry=geometry,
            )
    except ValueError as err:
        print(f"mocapfda robot-arm: error: {err}", file=sys.stderr)
        return 2
    make_out_dir(out)
    data = summary(result)
    written = []
    if seed_rows:
        data["over_seeds"] = {
            "seeds": list(seed_range(args.seed, args.seeds)),
            "interval": "95 % confidence interval of the mean over seeds (Student t)",
            "note": EQ17_NOTE,
            "rows": seed_rows_jsonable(seed_rows),
        }
        md = out / "seeds.md"
        atomic_write_text(md, _seeds_markdown(args, seed_rows))
        written.append(md)
    written.insert(0, write_json(out / "summary.json", data))
    written.append(plot_curves(result, out / "robot_arm_curves.png"))
    print(format_table_i(result))
    if seed_rows:
        print(
            f"\nOver seeds {args.seed}..{args.seed + args.seeds - 1}: mean [95 % interval of the mean], every reading"
        )
        print(format_seeds_table(seed_rows))
        print(EQ17_NOTE)
    print(f"wrote {', '.join(str(p) for p in written)} ({time.perf_counter() - start:.1f} s)")
    if getattr(args, "write_c3d", None) is not None:
        manifest = write_robot_arm_c3d(
            args.write_c3d,
            tuple(args.radius_cm),
            args.sessions,
            args.seed,
            args.noise_mm,
            geometry=RobotArmGeometry(hinge_marker_body=args.hinge_marker_on),
        )
        print(f"wrote the recordings as C3D files, listed in {manifest}")
    return 0


def _seeds_markdown(args: argparse.Namespace, rows: list[dict[str, Any]]) -> str:
    command = " ".join(
        ["mocapfda robot-arm", "--seeds", str(args.seeds)]
        + (["--seed", str(args.seed)] if args.seed else [])
        + (["--sessions", str(args.sessions)] if args.sessions != 10 else [])
        + (["--components", str(args.components)] if args.components != 1 else [])
    )
    return (
        f"Robot arm, {args.sessions} sessions per radius, variation from the reference in deg, "
        f"mean [95 % interval of the mean] over seeds {args.seed}..{args.seed + args.seeds - 1} "
        f"(`{command}`).\n\n" + format_seeds_table(rows, markdown=True) + "\n\n" + EQ17_NOTE + "\n"
    )
