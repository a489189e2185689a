"""Files -> cycles -> session curves: the tidy curves table of many recordings."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

DESCRIPTION = """Files -> joint angles -> cycles -> session curves, by a marker model.

Which file is which subject/session/trial comes from --manifest (a CSV with columns
file, subject, session, trial, and optionally static: the subject's static standing trial
for models with calibration = "static"; relative paths are relative to the manifest), or
from regexes on each path (--subject-re, --session-re, --trial-re: the first group, or
the whole match; the trial defaults to the file name).

Writes to --out:
  curves.parquet, curves.csv  the tidy table of the cycles: subject, session, trial,
                              cycle, joint, angle, pct (0-100), value (deg)
  cycles.json                 per file: cycles found, kept per joint, dropped and why;
                              and every file that failed, with the reason
  <joint>.<angle>.png         the session curves (mean over each session's cycles)

A bad file is one line on stderr naming it and what is wrong; the others go on, every
failure is listed at the end and the exit status is 1 (--strict: stop at the first).
The output folder is checked before any work. Rerunning into a folder that holds
results is refused unless --overwrite (which replaces them; there is no resume).
Every output is written to a temporary name and renamed when complete, so an
interrupted run never leaves a truncated curves.parquet.
With --scheduler (sync, threads, processes, or a dask.distributed scheduler's address such as
tcp://host:8786; needs the `dask` extra) the files go to Dask tasks (--batch-size files each)
and the workers write curves.parquet as a Parquet dataset folder partitioned by subject
(curves.parquet/subject=<S>/part-*.parquet), never gathered in one process; cycles.json as
above; no curves.csv and no figures. Such a run resumes: rerun into the same --out, finished
batches are kept and only the files not yet done run (--overwrite starts afresh).
Exit status: 0 all files done, 1 some failed, 2 bad model/arguments/output folder, or the file reader's
child process could not start (a Python that cannot import mocapfda.io in a fresh process)."""

OUTPUTS = ("curves.parquet", "curves.csv", "cycles.json")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from mocapfda.commands._common import add_model_arguments

    parser.add_argument("files", nargs="*", metavar="FILE", help="recordings (.c3d, .trc, .csv); or give --manifest")
    add_model_arguments(parser)
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument(
        "--manifest", metavar="CSV", default=None, help="CSV with columns file, subject, session, trial[, static]"
    )
    parser.add_argument("--subject-re", default=None, metavar="REGEX", help="subject from the path, e.g. '(S\\d+)'")
    parser.add_argument("--session-re", default=None, metavar="REGEX", help="session from the path")
    parser.add_argument(
        "--trial-re", default=None, metavar="REGEX", help="trial from the path (default: the file name)"
    )
    parser.add_argument("--strict", action="store_true", help="stop at the first bad file")
    parser.add_argument("--overwrite", action="store_true", help="replace the results of an earlier run in --out")
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument(
        "--progress",
        choices=("auto", "on", "off"),
        default="auto",
        help="progress bar over files (auto: when stderr is a terminal)",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="{sync,threads,processes,ADDRESS}",
        help="run on Dask (a local scheduler, or a dask.distributed address): writes a dataset, resumes; "
        "default: a plain in-process run",
    )
    parser.add_argument(
        "--batch-size", type=int, default=None, metavar="N", help="files per Dask task (default: about 4 per core)"
    )


def _jobs(args: argparse.Namespace) -> list[dict[str, str]]:
    """(file, subject, session, trial, static) per input, from the manifest or the path regexes."""
    import pandas as pd

    from mocapfda.sessions import labels_from_path

    if args.manifest:
        m = Path(args.manifest)
        if not m.is_file():
            raise ValueError(f"--manifest {m}: no such file")
        try:
            # skipinitialspace: "file, subject, session" (', ' separators) is a valid CSV as people write it
            df = pd.read_csv(m, dtype=str, keep_default_na=False, skipinitialspace=True)
        except pd.errors.EmptyDataError:
            raise ValueError(
                f"--manifest {m}: is empty; it needs a header file,subject,session,trial and a row per file"
            ) from None
        except Exception as exc:  # noqa: BLE001 - pandas raises many types on a bad CSV
            raise ValueError(f"--manifest {m}: cannot read as CSV ({exc})") from None
        df.columns = [str(c).strip() for c in df.columns]
        df = df.apply(lambda col: col.str.strip())
        missing = [c for c in ("file", "subject", "session", "trial") if c not in df.columns]
        if missing:
            raise ValueError(
                f"--manifest {m}: lacks column(s) {missing}; it needs file, subject, session, trial[, static]"
            )
        if df.empty:
            raise ValueError(f"--manifest {m}: lists no files (a header and no rows); add a row per recording")
        rows = []
        for k, r in df.iterrows():
            for col in ("file", "subject", "session", "trial"):
                if not str(r[col]).strip():
                    raise ValueError(f"--manifest {m}: line {int(k) + 2} has no {col}; fill it in (or delete the line)")
            f = Path(r["file"])
            f = f if f.is_absolute() else m.parent / f
            s = str(r.get("static", "")).strip()
            static = "" if not s else str(Path(s) if Path(s).is_absolute() else m.parent / s)
            rows.append(
                {
                    "file": str(f),
                    "subject": r["subject"],
                    "session": r["session"],
                    "trial": r["trial"],
                    "static": static,
                }
            )
        _check_jobs(rows, f"--manifest {m}", first_line=2)
        if args.files:
            listed = {str(Path(r["file"]).resolve()) for r in rows}
            unlisted = [f for f in args.files if str(Path(f).resolve()) not in listed]
            if unlisted:
                raise ValueError(
                    f"--manifest {m}: does not list {', '.join(unlisted[:3])}"
                    + (f" (and {len(unlisted) - 3} more)" if len(unlisted) > 3 else "")
                    + "; add them to the manifest, or give only files it lists"
                )
            wanted = {str(Path(f).resolve()) for f in args.files}
            rows = [r for r in rows if str(Path(r["file"]).resolve()) in wanted]
        return rows
    if not args.files:
        raise ValueError("no input files: give FILE ... or --manifest CSV")
    patterns = {
        k: v for k, v in (("subject", args.subject_re), ("session", args.session_re), ("trial", args.trial_re)) if v
    }
    for key, pat in patterns.items():
        import re

        try:
            re.compile(pat)
        except re.error as exc:
            raise ValueError(f"--{key}-re {pat!r}: not a valid regular expression ({exc})") from None
    jobs = [{"file": f, **labels_from_path(f, patterns), "static": ""} for f in args.files]
    _check_jobs(jobs, "FILE arguments", first_line=None)
    return jobs


def _check_jobs(jobs: list[dict[str, str]], source: str, first_line: int | None) -> None:
    """One row per file and per subject/session/trial: a copy would count its cycles twice, silently."""

    def where(k: int) -> str:
        return f"line {k + first_line}" if first_line is not None else f"argument {k + 1}"

    files: dict[str, int] = {}
    trials: dict[tuple[str, str, str], int] = {}
    for k, job in enumerate(jobs):
        key = str(Path(job["file"]).resolve())
        if key in files:
            raise ValueError(
                f"{source}: {where(k)} repeats {job['file']} ({where(files[key])}); its cycles would count twice: "
                "delete the copy"
            )
        files[key] = k
        label = (job["subject"], job["session"], job["trial"])
        if label in trials:
            j = trials[label]
            hint = (
                "give each its own trial name"
                if first_line is not None
                else "tell them apart with --session-re/--trial-re, or use --manifest"
            )
            raise ValueError(
                f"{source}: {jobs[j]['file']} and {job['file']} are both subject {label[0]!r} session {label[1]!r} "
                f"trial {label[2]!r}, so their cycles would merge; {hint}"
            )
        trials[label] = k


def run(args: argparse.Namespace) -> int:
    import sys

    import pandas as pd
    from tqdm import tqdm  # plain bar on stderr: tqdm.auto warns (IProgress) in kernels without ipywidgets

    from mocapfda._validate import job_error, one_line
    from mocapfda.cli import atomic_write_text, check_out_dir, make_out_dir
    from mocapfda.commands._common import EXIT_FAILED, EXIT_USAGE, job_inputs, reader_options, say_error
    from mocapfda.io import IsolatedReader, ReaderStartError
    from mocapfda.model import load_model
    from mocapfda.sessions import process_job, write_curves

    try:
        model = load_model(args.model)
        if model.cycles is None:
            raise ValueError(f"{model.source}: the model has no [cycles] table; say how to cut cycles")
        jobs = _jobs(args)
        if args.scheduler is not None:  # Dask: the dataset path (mocapfda.scale)
            from mocapfda.commands._scale import run_curves

            return run_curves(args, model, jobs)
        # made when the first result is written, so a run stopped before that leaves no empty folder
        out = check_out_dir(
            args.out, OUTPUTS, overwrite=args.overwrite, inputs=job_inputs(jobs, args.manifest), create=False
        )
    except ValueError as exc:
        say_error(one_line(exc))
        return EXIT_USAGE
    opts = reader_options(args)
    tables: list[pd.DataFrame] = []
    reports: list[dict[str, Any]] = []
    failures: list[dict[str, str]] = []
    calibrations: dict[str, Any] = {}
    disable = {"auto": None, "on": False, "off": True}[args.progress]
    reader = IsolatedReader()  # a reader crash on a corrupted file costs that file, not the run
    bar = tqdm(jobs, desc="files", unit="file", file=sys.stderr, disable=disable)
    try:
        for job in bar:
            try:
                table, report = process_job(job, model, calibrations=calibrations, reader_options=opts, reader=reader)
            except ReaderStartError as exc:  # not the file's fault, and every file would fail the same: stop
                say_error(str(exc))
                return EXIT_USAGE
            except Exception as exc:  # noqa: BLE001 - a bad file costs one line, never the run
                text = job_error(job, exc)
                tqdm.write(f"mocapfda: FAILED {text}", file=sys.stderr)
                failures.append({"file": job["file"], "error": text})
                if args.strict:
                    break
                continue
            tables.append(table)
            reports.append(report)
    finally:
        bar.close()
        reader.close()
    from mocapfda.sessions import COLUMNS

    curves = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame({c: [] for c in COLUMNS})
    make_out_dir(out)
    if tables:
        write_curves(curves, out / "curves.parquet")
        write_curves(curves, out / "curves.csv")
    summary = {
        "model": model.source,
        "files": len(jobs),
        "processed": len(reports),
        "failed": failures,
        "per_file": reports,
    }
    atomic_write_text(out / "cycles.json", json.dumps(summary, indent=2) + "\n")
    if tables and not args.no_figures:
        _figures(curves, out, model.cycles.normalisation)
    n_cycles = sum(r["cycles_found"] for r in reports)
    print(f"{len(reports)} of {len(jobs)} files -> {n_cycles} cycles -> {out / 'curves.parquet'}")
    if failures:
        print(
            f"{len(failures)} file(s) failed" + (" (--strict: stopped at the first)" if args.strict else "") + ":",
            file=sys.stderr,
        )
        for f in failures:
            print(f"  {f['error']}", file=sys.stderr)
        return EXIT_FAILED
    return 0


def _figures(curves: Any, out: Path, normalisation: str) -> None:
    # a Figure of its own, not pyplot: switching the process to Agg would turn off every
    # inline figure of a notebook that runs this after (the from_c3d_files vignette lost two)
    from matplotlib.figure import Figure

    from mocapfda.cli import atomic_savefig
    from mocapfda.sessions import session_curves, variables_of

    sess = session_curves(curves, normalisation=normalisation)
    for var in variables_of(sess):
        joint, angle = var.split(".", 1)
        sel = sess[(sess.joint == joint) & (sess.angle == angle)]
        fig = Figure(figsize=(6, 3.5))
        ax = fig.subplots()
        for (subject, session), g in sel.groupby(["subject", "session"], sort=False):
            # "/" alone when neither is labelled: name only what is there
            label = "/".join(str(v) for v in (subject, session) if str(v)) or "unlabelled"
            ax.plot(g["pct"], g["value"], lw=1, label=label)
        ax.set_xlabel("% of cycle")
        ax.set_ylabel(f"{var} (deg)")
        ax.set_title(f"{var}: session curves")
        if sel.groupby(["subject", "session"]).ngroups <= 12:
            ax.legend(fontsize="x-small")
        fig.tight_layout()
        atomic_savefig(fig, out / f"{var}.png", dpi=100)
