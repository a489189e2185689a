"""The Dask paths of ``mocapfda curves`` and ``mocapfda filter`` (``--scheduler``): orchestration only."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def run_curves(args: argparse.Namespace, model: Any, jobs: list[dict[str, str]]) -> int:
    """``mocapfda curves --scheduler ...``: files -> the Parquet dataset, cycles.json; exit status."""
    from tqdm import tqdm  # plain bar on stderr: tqdm.auto warns (IProgress) in kernels without ipywidgets

    from mocapfda._validate import one_line
    from mocapfda.cli import atomic_write_text, check_out_dir
    from mocapfda.commands._common import EXIT_FAILED, EXIT_USAGE, job_inputs, reader_options, say_error
    from mocapfda.scale import curves_dataset

    try:
        if args.strict:
            raise ValueError("--strict stops at the first bad file, which only the in-process run does; drop one")
        if args.batch_size is not None and args.batch_size < 1:
            raise ValueError(f"--batch-size must be a positive integer, got {args.batch_size}")
        # the dataset resumes (see curves_dataset); --overwrite replaces curves.parquet/, never an input
        out = check_out_dir(args.out, ("curves.parquet",), overwrite=True, inputs=job_inputs(jobs, args.manifest))
        disable = {"auto": None, "on": False, "off": True}[args.progress]
        bar = tqdm(total=None, desc="batches", unit="batch", file=sys.stderr, disable=disable)

        def progress(done: int, total: int) -> None:
            bar.total = total
            bar.n = done
            bar.refresh()

        try:
            result = curves_dataset(
                jobs,
                model,
                out / "curves.parquet",
                scheduler=args.scheduler,
                batch_size=args.batch_size,
                reader_options=reader_options(args),
                overwrite=args.overwrite,
                progress=progress,
            )
        finally:
            bar.close()
    except (ValueError, TypeError, OSError) as exc:
        say_error(one_line(exc))
        return EXIT_USAGE
    summary = {"model": model.source, "scheduler": str(args.scheduler), **result}
    atomic_write_text(out / "cycles.json", json.dumps(summary, indent=2) + "\n")
    n_cycles = sum(r["cycles_found"] for r in result["per_file"])
    resumed = f" ({result['resumed']} batch(es) kept from an earlier run)" if result["resumed"] else ""
    print(f"{result['processed']} of {result['files']} files -> {n_cycles} cycles -> {out / 'curves.parquet'}{resumed}")
    if result["failed"]:
        print(f"{len(result['failed'])} file(s) failed:", file=sys.stderr)
        for f in result["failed"]:
            print(f"  {f['error']}", file=sys.stderr)
        return EXIT_FAILED
    return 0


def run_filter(args: argparse.Namespace) -> int:
    """``mocapfda filter DATASET --scheduler ...``: the filter over a dataset, written per partition."""
    from mocapfda._validate import one_line
    from mocapfda.cli import atomic_write_text, check_out_dir
    from mocapfda.commands._common import EXIT_FAILED, EXIT_USAGE, print_reductions, say_error
    from mocapfda.scale import dataset_partitions, filter_dataset

    try:
        dataset_partitions(args.curves)
        out = check_out_dir(
            args.out,
            ("curves.parquet", "scores.parquet", "summary.json"),
            overwrite=args.overwrite,
            inputs=(args.curves,),
        )
    except ValueError as exc:
        say_error(one_line(exc))
        return EXIT_USAGE
    try:
        summary = filter_dataset(
            args.curves, out, n_components=args.components, keep=args.keep, by=args.by, scheduler=args.scheduler
        )
    except Exception as exc:  # noqa: BLE001 - one line, never a traceback
        say_error(one_line(exc))
        return EXIT_FAILED
    summary["input"] = str(args.curves)
    summary["scheduler"] = str(args.scheduler)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    print_reductions(summary)
    return 0
