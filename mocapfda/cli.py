"""The ``mocapfda`` command line: one subcommand per experiment.

Each experiment module exposes ``add_arguments(parser)`` and ``run(args) -> int``;
this module only wires them to subcommands, so an experiment's options live
next to the code that uses them.
"""

from __future__ import annotations

import argparse
import importlib
import sys

# subcommand -> (module, one-line help)
_COMMANDS = {
    "robot-arm": ("mocapfda.experiments.robot_arm", "the paper's robot-arm experiment (Table I)"),
    "gait": ("mocapfda.experiments.gait", "the paper's gait experiment (Figures 5 and 6)"),
}


def build_parser() -> argparse.ArgumentParser:
    from mocapfda import __version__

    parser = argparse.ArgumentParser(
        prog="mocapfda",
        description="Simulate motion-capture sessions with marker placement error and filter them with f-PCA.",
    )
    parser.add_argument("--version", action="version", version=f"mocapfda {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (module_name, help_text) in _COMMANDS.items():
        module = importlib.import_module(module_name)
        command = sub.add_parser(name, help=help_text, description=module.__doc__.splitlines()[0])
        module.add_arguments(command)
        command.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args._run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
