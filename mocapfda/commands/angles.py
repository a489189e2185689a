"""Joint angles of one recording by a marker model: angles.csv and a figure."""

from __future__ import annotations

import argparse
from pathlib import Path

DESCRIPTION = """Joint angles of one recording (C3D, OpenSim TRC, CSV) by a marker model.

Writes to --out:
  angles.csv   a 'time' column (s) and one column per joint angle, '<joint>.<angle>'
               (e.g. knee_r.flexion), degrees; empty (NaN) where a marker is missing
  angles.png   the angles over time

Short gaps are filled first (the model's [gaps] max_gap_s, default 0.1 s).
Models with joint-centre regressions (plug_in_gait_lower) need the subject's measurements: read from
the C3D's PROCESSING group (LLegLength, RKneeWidth, ...), else the model's [subject] table, else
--subject right_leg_length_mm=905 (repeatable; millimetres; wins over both).
Rerunning into a folder that already holds these files is refused unless --overwrite;
files are written to a temporary name and renamed when complete.
Exit status: 0 done, 1 the file could not be processed, 2 bad model/arguments/output folder, or the file
reader's child process could not start (a Python that cannot import mocapfda.io in a fresh process)."""

OUTPUTS = ("angles.csv", "angles.png")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from mocapfda.commands._common import add_model_arguments

    parser.add_argument("file", metavar="FILE", help="a .c3d, .trc or .csv recording")
    add_model_arguments(parser)
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument(
        "--static", metavar="FILE", default=None, help='static standing trial (models with calibration = "static")'
    )
    parser.add_argument(
        "--subject",
        action="append",
        default=[],
        metavar="KEY=MM",
        help="a subject measurement in mm (e.g. left_knee_width_mm=105), over the file's and the model's",
    )
    parser.add_argument("--overwrite", action="store_true", help="replace outputs of an earlier run in --out")


def parse_subject(items: list[str]) -> dict[str, float]:
    """``["right_leg_length_mm=905", ...]`` -> ``{"right_leg_length_mm": 905.0}``; a clear ValueError else."""
    from mocapfda.model import MEASUREMENTS

    out: dict[str, float] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or key not in MEASUREMENTS:
            raise ValueError(
                f"--subject {item!r}: give KEY=MM with KEY one of {', '.join(MEASUREMENTS)} (e.g. --subject "
                "right_leg_length_mm=905)"
            )
        try:
            number = float(value)
        except ValueError:
            raise ValueError(f"--subject {item!r}: {value.strip()!r} is not a number of millimetres") from None
        if not (number > 0 and number < float("inf")):
            raise ValueError(f"--subject {item!r}: a measurement must be a positive number of millimetres")
        out[key] = number
    return out


def run(args: argparse.Namespace) -> int:
    from mocapfda._validate import one_line
    from mocapfda.cli import atomic_savefig, atomic_write_text, check_out_dir, make_out_dir
    from mocapfda.commands._common import EXIT_FAILED, EXIT_USAGE, reader_options, say_error
    from mocapfda.model import load_model

    try:
        model = load_model(args.model)
        measurements = parse_subject(args.subject)
        # made when the result is written: a file that fails leaves no empty folder behind
        out = check_out_dir(args.out, OUTPUTS, overwrite=args.overwrite, inputs=(args.file,), create=False)
    except ValueError as exc:
        say_error(one_line(exc))
        return EXIT_USAGE
    try:
        from mocapfda.io import IsolatedReader, ReaderStartError
        from mocapfda.sessions import recording_angles, static_calibration

        opts = reader_options(args)
        with IsolatedReader() as read:  # a reader crash on a corrupted file is an error line, not a crash
            calibration = static_calibration(read(args.static, **opts), model, measurements) if args.static else None
            angles = recording_angles(
                read(args.file, **opts), model, calibration=calibration, measurements=measurements
            )
    except ReaderStartError as exc:  # not the file's fault: say so, without naming it as the culprit
        say_error(str(exc))
        return EXIT_USAGE
    except Exception as exc:  # noqa: BLE001 - a bad file: one line, never a traceback
        say_error(f"{args.file}: {one_line(exc)}" if str(args.file) not in str(exc) else one_line(exc))
        return EXIT_FAILED
    make_out_dir(out)
    atomic_write_text(out / "angles.csv", angles.to_csv(index=False, float_format="%.10g", na_rep="NaN"))
    _plot(angles, out / "angles.png", Path(args.file).name, atomic_savefig)
    print(f"{args.file}: {len(angles)} frames, {angles.shape[1] - 1} angles -> {out / 'angles.csv'}")
    return 0


def _plot(angles, path, title, save) -> None:  # type: ignore[no-untyped-def]
    # a Figure of its own, not pyplot: switching the process to Agg would turn off every
    # inline figure of a notebook that runs this after (the from_c3d_files vignette lost two)
    from matplotlib.figure import Figure

    joints = list(dict.fromkeys(c.split(".")[0] for c in angles.columns[1:]))
    fig = Figure(figsize=(8, 2.2 * len(joints)))
    axes = fig.subplots(len(joints), 1, sharex=True, squeeze=False)
    for ax, joint in zip(axes[:, 0], joints):
        for col in [c for c in angles.columns if c.startswith(joint + ".")]:
            ax.plot(angles["time"], angles[col], lw=1, label=col.split(".", 1)[1])
        ax.set_ylabel(f"{joint} (deg)")
        ax.legend(loc="upper right", fontsize="small")
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path, dpi=100)
