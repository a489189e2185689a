"""The ``mocapfda`` command line: one subcommand per experiment.

Each experiment module exposes ``add_arguments(parser)`` and ``run(args) -> int``;
this module only wires them to subcommands, so an experiment's options live
next to the code that uses them.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path

# subcommand -> (module, one-line help)
_COMMANDS = {
    "robot-arm": ("mocapfda.experiments.robot_arm", "the paper's robot-arm experiment (Table I)"),
    "gait": ("mocapfda.experiments.gait", "the paper's gait experiment (Figures 5 and 6)"),
    "angles": ("mocapfda.commands.angles", "joint angles of one recording (C3D, TRC, CSV) by a marker model"),
    "curves": ("mocapfda.commands.curves", "files -> cycles -> session curves (curves.parquet)"),
    "filter": ("mocapfda.commands.filter", "the f-PCA filter on a curves table, per group and variable"),
}


class OutputFolderError(ValueError):
    """The output folder cannot be used as asked (exists with results, is a file, not writable)."""


def check_out_dir(out: str | Path, outputs: tuple[str, ...], *, overwrite: bool) -> Path:
    """Check (and create) an output folder before any work starts.

    Refuses a path that is a file, a folder that cannot be written, and a
    folder already holding any of ``outputs`` unless ``overwrite`` (then they
    are replaced, each atomically, when the new ones are complete).
    """
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise OutputFolderError(f"--out {path}: exists and is not a folder; pick another --out")
    present = [name for name in outputs if (path / name).exists()]
    if present and not overwrite:
        raise OutputFolderError(
            f"--out {path}: already holds {', '.join(present)} from an earlier run; "
            "pass --overwrite to replace them, or pick another --out"
        )
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputFolderError(f"--out {path}: cannot write there ({exc.strerror or exc})") from None
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to a temporary name beside ``path``, then rename: never a half-written file."""
    p = Path(path)
    tmp = p.with_name(f".{p.name}.part{os.getpid()}")
    try:
        tmp.write_text(text)
        os.replace(tmp, p)
    finally:
        if tmp.exists():
            tmp.unlink()
    return p


def atomic_savefig(fig: object, path: str | Path, **kwargs: object) -> Path:
    """``fig.savefig`` to a temporary name, then rename."""
    p = Path(path)
    tmp = p.with_name(f".{p.stem}.part{os.getpid()}{p.suffix}")
    try:
        fig.savefig(tmp, **kwargs)  # type: ignore[attr-defined]
        os.replace(tmp, p)
    finally:
        if tmp.exists():
            tmp.unlink()
    return p


def build_parser() -> argparse.ArgumentParser:
    from mocapfda import __version__

    parser = argparse.ArgumentParser(
        prog="mocapfda",
        description="Simulate motion-capture sessions with marker placement error and filter them with f-PCA; "
        "read C3D/TRC/CSV recordings into joint angles and session curves.",
    )
    parser.add_argument("--version", action="version", version=f"mocapfda {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (module_name, help_text) in _COMMANDS.items():
        module = importlib.import_module(module_name)
        command = sub.add_parser(
            name,
            help=help_text,
            description=getattr(module, "DESCRIPTION", module.__doc__.splitlines()[0]),
            formatter_class=argparse.RawDescriptionHelpFormatter
            if hasattr(module, "DESCRIPTION")
            else argparse.HelpFormatter,
        )
        module.add_arguments(command)
        command.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args._run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
