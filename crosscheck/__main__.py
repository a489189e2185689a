"""``python -m crosscheck {parity,record,bench,compare}``.

Examples
--------
>>> parser = build_parser(["parity"])
>>> parser.parse_args(["parity", "--mode", "fixtures", "--out", "x"]).mode
'fixtures'
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

__all__ = ["build_parser", "main"]

# subcommand -> (module, help); modules are imported only when their subcommand
# runs (bench is written separately and may pull in heavier dependencies).
_COMMANDS: dict[str, tuple[str, str]] = {
    "parity": (
        "crosscheck.parity",
        "compare mocapfda with R fda (live or recorded) and write a report",
    ),
    "record": (
        "crosscheck.record",
        "record R fda's outputs for the fixed cases as fixtures",
    ),
    "bench": ("crosscheck.bench", "benchmarks side by side with R fda and scikit-fda"),
    "compare": (
        "crosscheck.compare_cli",
        "your curves file against R fda (and --export-r: a plain-R script that checks mocapfda)",
    ),
}


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; only the chosen subcommand's module is imported.

    Parameters
    ----------
    argv : sequence of str, optional
        Used to find the chosen subcommand so that only its options are loaded.
    """
    parser = argparse.ArgumentParser(prog="python -m crosscheck", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="{parity,record,bench,compare}")
    chosen = next((a for a in (argv or []) if a in _COMMANDS), None)
    for name, (module, help_text) in _COMMANDS.items():
        p = sub.add_parser(name, help=help_text)
        if name == chosen:
            # the chosen module must load: let its ImportError speak
            importlib.import_module(module).add_arguments(p)
        elif chosen is None:
            try:
                importlib.import_module(module).add_arguments(p)
            except ImportError as exc:  # e.g. bench not written yet: say so in --help
                p.description = f"unavailable here: {exc}"
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(args_list)
    args = parser.parse_args(args_list)
    module = importlib.import_module(_COMMANDS[args.command][0])
    return int(module.run(args))


if __name__ == "__main__":
    sys.exit(main())
