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
import tempfile
from pathlib import Path

# subcommand -> (module, one-line help)
_COMMANDS = {
    "robot-arm": ("mocapfda.experiments.robot_arm", "the paper's robot-arm experiment (Table I)"),
    "gait": ("mocapfda.experiments.gait", "the paper's gait experiment (Figures 5 and 6)"),
    "change": (
        "mocapfda.experiments.change",
        "placement error removed and real change kept, every filter side by side (gait simulation)",
    ),
    "angles": ("mocapfda.commands.angles", "joint angles of one recording (C3D, TRC, CSV) by a marker model"),
    "curves": ("mocapfda.commands.curves", "files -> cycles -> session curves (curves.parquet)"),
    "filter": ("mocapfda.commands.filter", "the f-PCA filter on a curves table, per group and variable"),
}


class OutputFolderError(ValueError):
    """The output folder cannot be used as asked (empty path, a file, not writable, holds earlier results)."""


def check_out_dir(
    out: str | Path,
    outputs: tuple[str, ...] = (),
    *,
    overwrite: bool = True,
    create: bool = True,
    inputs: tuple[str | Path, ...] = (),
) -> Path:
    """Check an output folder before any work starts; the one check every subcommand's ``--out`` gets.

    Refuses an empty path, a path that is (or runs through) a file, a place
    where no folder can be created or written (``/proc/x``, a read-only
    folder) and, unless ``overwrite``, a folder already holding any of
    ``outputs``. ``create=True`` (default) makes the folder now;
    ``create=False`` creates nothing, and the run makes the folder when it
    writes its results (:func:`make_out_dir`), so a run that fails while
    computing leaves no empty folder behind (the experiments do this).
    ``inputs``: files or folders the run reads; an output that is one of
    them, or holds one, is refused even with ``overwrite`` (replacing it
    would destroy the input, e.g. ``mocapfda filter out/curves.parquet --out
    out --overwrite``).

    Writability is probed by creating (and removing) a temporary folder in the
    deepest existing ancestor, which is what the run will do; permission bits
    alone would say yes to root on a read-only file system.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = check_out_dir(Path(d) / "new" / "sub", create=False)
    ...     p.name, p.exists()
    ('sub', False)
    >>> check_out_dir("")
    Traceback (most recent call last):
    ...
    mocapfda.cli.OutputFolderError: --out is empty; give a folder path, e.g. --out results
    """
    if str(out).strip() == "":
        raise OutputFolderError("--out is empty; give a folder path, e.g. --out results")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise OutputFolderError(f"--out {path}: exists and is not a folder; pick another --out")
    ancestor = path
    while not ancestor.exists():
        if ancestor.parent == ancestor:  # pragma: no cover - the root always exists
            break
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputFolderError(
            f"--out {path}: {ancestor} is a file, so no folder can be made under it; pick another --out"
        )
    folder = path.resolve()
    targets = {name: (path / name).resolve() for name in outputs}
    for given in inputs:
        source = Path(given).resolve()
        if source.is_dir() and (folder == source or source in folder.parents):
            raise OutputFolderError(
                f"--out {path}: is inside the input {given}, whose contents the run would change; pick another --out"
            )
        for name, target in targets.items():
            if source == target or target in source.parents:
                raise OutputFolderError(
                    f"--out {path}: its {name} is the input {given}, which the run would replace; pick another --out"
                )
    present = [name for name in outputs if (path / name).exists()]
    if present and not overwrite:
        raise OutputFolderError(
            f"--out {path}: already holds {', '.join(present)} from an earlier run; "
            "pass --overwrite to replace them, or pick another --out"
        )
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".mocapfda-write-test-", dir=ancestor))
    except OSError as exc:
        raise OutputFolderError(
            f"--out {path}: cannot write in {ancestor} ({exc.strerror or exc}); pick a folder you can write to"
        ) from None
    if create:
        make_out_dir(path)
    return path


def make_out_dir(path: str | Path) -> Path:
    """Create the (checked) output folder with its parents, when the first result is written."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputFolderError(f"--out {path}: cannot create it ({exc.strerror or exc})") from None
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


#: Exit status when the reader of our output went away (``mocapfda ... | head``): 128 + SIGPIPE, as a
#: command killed by the signal reports it.
EXIT_BROKEN_PIPE = 141


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except BrokenPipeError:
        # `mocapfda ... | head`: the reader closed the pipe. Stop quietly (no traceback), and point
        # stdout at devnull so the interpreter's final flush does not raise again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE


if __name__ == "__main__":
    sys.exit(main())
