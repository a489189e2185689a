"""Shared bits of the file commands: model loading, reader options, one-line errors."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping, Sequence
from typing import Any

#: exit status for a problem found before any work (bad model, output folder, arguments)
EXIT_USAGE = 2
#: exit status when some input files failed
EXIT_FAILED = 1


def add_model_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--model",
        required=True,
        metavar="MODEL.toml",
        help="marker-model file, or a built-in: robot_arm, lower_limb, plug_in_gait_lower",
    )
    parser.add_argument(
        "--units",
        choices=("mm", "cm", "m"),
        default=None,
        help="units of wide CSV tables (C3D, TRC and Nexus CSV say their own)",
    )
    parser.add_argument(
        "--rate", type=float, default=None, help="sampling rate (Hz) of wide CSV tables without a time column"
    )


def reader_options(args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if args.units is not None:
        out["units"] = args.units
    if args.rate is not None:
        out["rate"] = args.rate
    return out


def say_error(message: str) -> None:
    """One line on stderr."""
    print(f"mocapfda: error: {' '.join(str(message).split())}", file=sys.stderr)


def job_inputs(jobs: Sequence[Mapping[str, str]], manifest: str | None) -> tuple[str, ...]:
    """Every file a curves run reads (recordings, static trials, the manifest): no output may replace one."""
    files = tuple(p for job in jobs for p in (job["file"], job.get("static", "")) if p)
    return files + ((manifest,) if manifest else ())


def print_reductions(summary: dict[str, Any]) -> None:
    """One line per variable of a filter summary: the mean between-session variance reduction over its groups."""
    for var, groups in summary["variables"].items():
        red = [g["reduction_pct"] for g in groups.values() if g["reduction_pct"] is not None]
        if red:
            print(
                f"{var}: between-session variance reduced by {sum(red) / len(red):.1f} % (mean over {len(red)} group(s))"
            )
