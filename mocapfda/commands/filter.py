"""The f-PCA filter (Haratian et al. 2014) on a curves table, per group and per variable."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

DESCRIPTION = """The f-PCA filter on a curves table (from `mocapfda curves`), per group and per variable.

The session curves (the mean over each session's cycles; taken as they are if the table
already holds session curves) of each group (--by subject: the sessions of one subject;
--by none: all sessions together) are filtered variable by variable with FPCAFilter
(keep the mean and the --components dominant modes; --keep minor removes them instead).
FPCAFilter's default basis (cubic B-splines) fits non-periodic curves too.

Writes to --out:
  curves.parquet, curves.csv  the filtered session curves, same columns (trial "", cycle -1)
  summary.json                between-session variance before and after, and its reduction,
                              per variable and group
  <joint>.<angle>.png         before/after figures (first group)

The output folder is checked before any work; rerunning into a folder that holds results
is refused unless --overwrite. Outputs are written to a temporary name and renamed.
With --scheduler (sync, threads, processes, or a dask.distributed address; needs the `dask`
extra) CURVES may be the dataset folder of `mocapfda curves --scheduler`: each subject
partition is one Dask task; with --by none the f-PCA runs out of core (per-partition sums,
one small eigenproblem), and curves.parquet and scores.parquet are written per partition as
dataset folders (no curves.csv, no figures). A dataset folder without --scheduler is read
into memory and filtered as a table.
Exit status: 0 done, 1 a group could not be filtered, 2 bad arguments/input/output folder."""

OUTPUTS = ("curves.parquet", "curves.csv", "summary.json")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("curves", metavar="CURVES", help="curves.parquet or curves.csv written by `mocapfda curves`")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument(
        "--components",
        type=_components,
        default=1,
        metavar="L",
        help="dominant modes kept: an integer (default 1; 0: the mean only), or a proportion of variance in (0, 1)",
    )
    parser.add_argument(
        "--keep",
        choices=("dominant", "minor"),
        default="dominant",
        help="keep the mean and the L dominant modes (the paper's filter, default) or remove them (keep the rest)",
    )
    parser.add_argument(
        "--method",
        choices=("fpca", "placement"),
        default="fpca",
        help="fpca: the paper's f-PCA filter per variable (default); placement: undo each session's constant "
        "segment rotations per joint (PlacementFilter, robust), which keeps real changes rotations cannot express",
    )
    parser.add_argument(
        "--model",
        default=None,
        metavar="MODEL",
        help="--method placement: the marker model (a built-in name or a .toml file) the angles were computed "
        "with, for each joint's sequence, angle names, signs and parent; default: clinical sequences, angles "
        "named by their axes (x, y, z)",
    )
    parser.add_argument(
        "--by",
        choices=("subject", "none"),
        default="subject",
        help="filter each subject's sessions apart (default) or all together",
    )
    parser.add_argument("--overwrite", action="store_true", help="replace the results of an earlier run in --out")
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="{sync,threads,processes,ADDRESS}",
        help="filter a curves dataset on Dask, one task per subject partition (default: in memory)",
    )


def _components(text: str) -> int | float:
    """argparse type for --components: an int >= 0, or a float in (0, 1)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--components must be an integer >= 0 or a proportion in (0, 1), got {text!r}"
        ) from None
    if value.is_integer() and value >= 0 and "." not in text:
        return int(value)
    if 0 < value < 1:
        return value
    raise argparse.ArgumentTypeError(f"--components must be an integer >= 0 or a proportion in (0, 1), got {text!r}")


def filter_table(
    table: Any,
    components: int | float = 1,
    by: str = "subject",
    keep: str = "dominant",
    method: str = "fpca",
    model: Any = None,
) -> tuple[Any, dict[str, Any]]:
    """Filter the session curves of a curves table; returns (filtered session curves, summary dict).

    Parameters
    ----------
    table : DataFrame
        A curves table (:data:`mocapfda.sessions.COLUMNS`); cycle rows are
        averaged into session curves first (:func:`mocapfda.sessions.session_curves`).
    components : int or float
        ``n_components`` of :class:`mocapfda.filter.FPCAFilter`: a number of
        dominant modes, or a proportion of variance in (0, 1).
    keep : {"dominant", "minor"}
        ``keep`` of :class:`mocapfda.filter.FPCAFilter`.
    by : {"subject", "none"}
        Groups filtered apart.
    method : {"fpca", "placement"}
        The f-PCA filter per variable, or :func:`mocapfda.placement.filter_joints` per joint (robust
        :class:`~mocapfda.placement.PlacementFilter`; ``components`` and ``keep`` are then unused).
    model : MarkerModel, optional
        For ``method="placement"``: the model the angles were computed with
        (:func:`mocapfda.placement.joint_angles_of`).
    """
    import numpy as np
    import pandas as pd

    from mocapfda.experiments._report import check_n_components
    from mocapfda.filter import FPCAFilter, default_n_basis
    from mocapfda.metrics import between_session_variance
    from mocapfda.sessions import (
        COLUMNS,
        SESSION_CYCLE,
        SESSION_TRIAL,
        curves_to_fdatagrid,
        session_curves,
        variables_of,
    )

    if isinstance(components, bool) or not isinstance(components, (int, float)) or components < 0:
        raise ValueError(f"components must be an integer >= 0 or a proportion in (0, 1), got {components!r}")
    if method not in ("fpca", "placement"):
        raise ValueError(f"method must be 'fpca' or 'placement', got {method!r}")
    sess = session_curves(table)
    groups = [("all", sess)] if by == "none" else [(str(s), g) for s, g in sess.groupby("subject", sort=False)]
    out_rows = []
    summary: dict[str, Any] = {"method": method, "by": by, "variables": {}}
    if method == "fpca":
        summary.update(components=components, keep=keep)
    variables = variables_of(sess)
    placed: dict[str, dict[str, Any]] = {}
    if method == "placement":
        placed, summary["placement_share"] = _placement_groups(groups, variables, model)
    for var in variables:
        per_group = {}
        for name, g in groups:
            fd = curves_to_fdatagrid(g, var)
            if fd.n_samples < 2:
                raise ValueError(f"group {name!r}, {var}: {fd.n_samples} session(s); the filter needs at least 2")
            if np.isnan(fd.data_matrix).any():
                raise ValueError(f"group {name!r}, {var}: a session curve has NaN (no cycle kept at some points)")
            if method == "placement":
                filtered = fd.copy(data_matrix=placed[name][var][..., None])
            else:
                if isinstance(components, int):  # a number of modes: refuse one that keeps them all
                    check_n_components(
                        components,
                        fd.n_samples,
                        centering=True,
                        n_basis=default_n_basis(len(fd.grid_points[0])),
                        keep=keep,
                        where=f"group {name!r}, {var}: ",
                    )
                filtered = FPCAFilter(n_components=components, keep=keep).fit_transform(fd)
            before = float(between_session_variance(fd))
            after = float(between_session_variance(filtered))
            per_group[name] = {
                "sessions": int(fd.n_samples),
                "variance_before": before,
                "variance_after": after,
                "reduction_pct": 100.0 * (1.0 - after / before) if before > 0 else None,
            }
            pct = fd.grid_points[0]
            for k, label in enumerate(fd.sample_names):
                subject, session = label.split("/", 1)
                joint, angle = var.split(".", 1)
                out_rows.append(
                    pd.DataFrame(
                        {
                            "subject": subject,
                            "session": session,
                            "trial": SESSION_TRIAL,
                            "cycle": SESSION_CYCLE,
                            "joint": joint,
                            "angle": angle,
                            "pct": pct,
                            "value": filtered.data_matrix[k, :, 0],
                        }
                    )
                )
        summary["variables"][var] = per_group
    filtered_table = pd.concat(out_rows, ignore_index=True)[list(COLUMNS)] if out_rows else sess.iloc[:0]
    return filtered_table, summary


def _placement_groups(
    groups: list[tuple[str, Any]], variables: list[str], model: Any
) -> tuple[dict[str, dict[str, Any]], dict[str, dict[str, float]]]:
    """Every group's sessions through the placement filter, joint by joint: ({group: {variable: (sessions,
    points)}}, {group: {joint: placement share}})."""
    import numpy as np

    from mocapfda.placement import filter_joints, joint_angles_of
    from mocapfda.sessions import curves_to_fdatagrid

    joints = joint_angles_of(model)
    covered = {f"{j}.{n}" for j, spec in joints.items() for n in spec.names}
    if not covered & set(variables):
        hint = "pass --model with the marker model the angles were computed with" if model is None else ""
        raise ValueError(
            f"no joint of the table has the three angles the placement filter needs ({', '.join(variables[:6])} "
            f"...); {hint or 'check that the model is the one the curves were computed with'}"
        )
    out: dict[str, dict[str, Any]] = {}
    shares: dict[str, dict[str, float]] = {}
    for name, g in groups:
        grids = [curves_to_fdatagrid(g, v) for v in variables]
        order = list(grids[0].sample_names)
        if any(list(fd.sample_names) != order for fd in grids):
            raise ValueError(f"group {name!r}: the variables do not have the same sessions; the placement filter "
                             "needs every angle of a joint in every session")  # fmt: skip
        stack = np.stack([fd.data_matrix[..., 0] for fd in grids], axis=-1)
        if np.isnan(stack).any():
            raise ValueError(f"group {name!r}: a session curve has NaN (no cycle kept at some points)")
        filtered, shares[name] = filter_joints(stack, variables, joints)
        out[name] = {v: filtered[..., k] for k, v in enumerate(variables)}
    return out, shares


def run(args: argparse.Namespace) -> int:
    from mocapfda.cli import atomic_write_text, check_out_dir
    from mocapfda.commands._common import EXIT_FAILED, EXIT_USAGE, one_line, print_reductions, say_error
    from mocapfda.sessions import read_curves, write_curves

    if args.scheduler is not None and args.method != "fpca":
        say_error("--method placement runs in memory only; drop --scheduler (a subject's sessions are small)")
        return EXIT_USAGE
    if args.scheduler is not None:  # Dask over a dataset (mocapfda.scale)
        from mocapfda.commands._scale import run_filter

        return run_filter(args)
    try:
        if Path(args.curves).is_dir():  # a dataset of `curves --scheduler`, small enough for memory
            from mocapfda.scale import read_dataset

            table = read_dataset(args.curves)
        else:
            table = read_curves(args.curves)
        if table.empty:
            raise ValueError(f"{args.curves}: the curves table is empty")
        out = check_out_dir(args.out, OUTPUTS, overwrite=args.overwrite, inputs=(args.curves,))
    except ValueError as exc:
        say_error(one_line(exc))
        return EXIT_USAGE
    try:
        model = None
        if args.method == "placement" and args.model is not None:
            from mocapfda.model import load_model

            model = load_model(args.model)
        filtered, summary = filter_table(table, args.components, args.by, args.keep, args.method, model)
    except Exception as exc:  # noqa: BLE001 - one line, never a traceback
        say_error(one_line(exc))
        return EXIT_FAILED
    summary["input"] = str(args.curves)
    write_curves(filtered, out / "curves.parquet")
    write_curves(filtered, out / "curves.csv")
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    if not args.no_figures:
        _figures(table, filtered, out)
    print_reductions(summary)
    return 0


def _figures(before: Any, after: Any, out: Path) -> None:
    # a Figure of its own, not pyplot: switching the process to Agg would turn off every
    # inline figure of a notebook that runs this after (the from_c3d_files vignette lost two)
    from matplotlib.figure import Figure

    from mocapfda.cli import atomic_savefig
    from mocapfda.sessions import session_curves, variables_of

    sess = session_curves(before)
    first = str(sess["subject"].iloc[0])
    for var in variables_of(after):
        joint, angle = var.split(".", 1)
        fig = Figure(figsize=(9, 3.5))
        axes = fig.subplots(1, 2, sharey=True)
        for ax, tab, title in ((axes[0], sess, "before"), (axes[1], after, "after")):
            sel = tab[(tab.joint == joint) & (tab.angle == angle) & (tab.subject == first)]
            for _, g in sel.groupby("session", sort=False):
                ax.plot(g["pct"], g["value"], lw=1)
            ax.set_title(f"{title} (subject {first})")
            ax.set_xlabel("% of cycle")
        axes[0].set_ylabel(f"{var} (deg)")
        fig.tight_layout()
        atomic_savefig(fig, out / f"{var}.png", dpi=100)
