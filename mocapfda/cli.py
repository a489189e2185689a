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

from mocapfda.io import _outputs
from mocapfda.io._outputs import atomic_savefig, atomic_write_text, replace_when_done

__all__ = [
    "EXIT_INTERRUPTED",
    "OutputFolderError",
    "atomic_savefig",
    "atomic_write_text",
    "check_out_dir",
    "main",
    "make_out_dir",
    "replace_when_done",
]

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
    option: str = "--out",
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
    out --overwrite``). ``option`` is the command-line option the messages
    name (``"--write-c3d"`` for the C3D folder of the experiments).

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
        raise OutputFolderError(f"{option} is empty; give a folder path, e.g. {option} results")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise OutputFolderError(f"{option} {path}: exists and is not a folder; pick another {option}")
    ancestor = path
    while not ancestor.exists():
        if ancestor.parent == ancestor:  # pragma: no cover - the root always exists
            break
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputFolderError(
            f"{option} {path}: {ancestor} is a file, so no folder can be made under it; pick another {option}"
        )
    folder = path.resolve()
    targets = {name: (path / name).resolve() for name in outputs}
    for given in inputs:
        source = Path(given).resolve()
        if source.is_dir() and (folder == source or source in folder.parents):
            raise OutputFolderError(
                f"{option} {path}: is inside the input {given}, whose contents the run would change; pick another {option}"
            )
        for name, target in targets.items():
            if source == target or target in source.parents:
                raise OutputFolderError(
                    f"{option} {path}: its {name} is the input {given}, which the run would replace; pick another {option}"
                )
    present = [name for name in outputs if (path / name).exists()]
    if present and not overwrite:
        raise OutputFolderError(
            f"{option} {path}: already holds {', '.join(present)} from an earlier run; "
            "pass --overwrite to replace them, or pick another {option}"
        )
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".mocapfda-write-test-", dir=ancestor))
    except OSError as exc:
        raise OutputFolderError(
            f"{option} {path}: cannot write in {ancestor} ({exc.strerror or exc}); pick a folder you can write to"
        ) from None
    if create:
        make_out_dir(path, option=option)
    return path


def make_out_dir(path: str | Path, *, option: str = "--out") -> Path:
    """Create the (checked) output folder with its parents, when the first result is written.

    Inside a command run by :func:`main`, the folders it creates are removed
    again (when still empty) if the command is interrupted.
    """
    path = Path(path)
    new = [a for a in (path, *path.parents) if not a.exists()]
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputFolderError(f"{option} {path}: cannot create it ({exc.strerror or exc})") from None
    _outputs.made(new)
    return path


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


#: Exit status of a command stopped by Ctrl-C: 128 + SIGINT, as a shell reports a command the signal killed.
EXIT_INTERRUPTED = 130


def main(argv: list[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except KeyboardInterrupt:  # Ctrl-C while the subcommands' modules import
        print("mocapfda: interrupted; nothing was written", file=sys.stderr)
        return EXIT_INTERRUPTED
    outputs = _outputs.start()
    try:
        status = int(args._run(args) or 0)
        outputs.commit()
        return status
    except KeyboardInterrupt:
        # Ctrl-C: one line, no traceback; the outputs stay as they were before the run
        outputs.discard()
        print(
            f"mocapfda {args.command}: interrupted; no output was left half-written (run the same command again to finish)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # `mocapfda ... | head`: the reader closed the pipe. Stop quietly (no traceback), and point
        # stdout at devnull so the interpreter's final flush does not raise again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        outputs.commit()  # the results are complete; only the reader of the printout went away
        return EXIT_BROKEN_PIPE
    except BaseException:
        outputs.discard()
        raise
    finally:
        _outputs.stop()


if __name__ == "__main__":
    sys.exit(main())
