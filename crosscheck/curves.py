"""Your curves in R's layout: from the tidy curves table or a file.

:func:`curves_from_table` turns the tidy table of ``mocapfda curves`` (or a
table grouped by hand with only some of its key columns) into R's points x
curves (x variables) array; :func:`load_curves` reads a file for ``python -m
crosscheck compare``: a curves table through :func:`mocapfda.sessions.read_curves`
(the one reader of curves files) or a points x curves CSV.

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> p = Path(tempfile.mkdtemp()) / "wide.csv"
>>> _ = p.write_text("time,left,right\\n0,1.0,2.0\\n50,1.5,2.5\\n100,1.0,2.0\\n")
>>> argvals, y, names, curves = load_curves(p)
>>> argvals.tolist(), y.shape, names, curves
([0.0, 50.0, 100.0], (3, 2), ('y',), ('left', 'right'))
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["VARIABLE_COLUMNS", "curves_from_table", "load_curves"]

#: The columns a curves table needs at least: joint + angle name the variable, pct and value its samples.
VARIABLE_COLUMNS: tuple[str, ...] = ("joint", "angle", "pct", "value")

Curves = tuple[np.ndarray, np.ndarray, tuple[str, ...], tuple[str, ...]]


def _variable_of_rows(table: pd.DataFrame) -> pd.Series:
    """Each row's ``"joint.angle"``."""
    return table["joint"].astype(str) + "." + table["angle"].astype(str)


def curves_from_table(table: pd.DataFrame, variables: str | Sequence[str], level: str = "session") -> Curves:
    """Curves of the tidy ``mocapfda curves`` table in R's layout.

    Parameters
    ----------
    table : pandas.DataFrame
        The table of ``mocapfda curves`` / ``mocapfda filter`` (columns
        ``subject, session, trial, cycle, joint, angle, pct, value``), read
        with :func:`mocapfda.sessions.curves_to_fdatagrid` at ``level``. A
        table with only some of the key columns (``joint``, ``angle``,
        ``pct``, ``value`` are required) is grouped instead: every
        combination of the key columns present is one curve.
    variables : str or sequence of str
        ``"joint.angle"`` names, e.g. ``"knee_r.flexion"``.
    level : {"session", "cycle"}
        Full tables only: one curve per session (the session curves, or the
        mean of each session's cycles) or one per cycle.

    Returns
    -------
    (argvals, y, variables, curves)
        ``y`` is points x curves, or points x curves x variables for several.

    Examples
    --------
    >>> rows = [("s1", c + 1, "knee_r", "flexion", p, c + p) for c in (0, 1) for p in (0.0, 50.0, 100.0)]
    >>> table = pd.DataFrame(rows, columns=["subject", "cycle", "joint", "angle", "pct", "value"])
    >>> argvals, y, names, curves = curves_from_table(table, "knee_r.flexion")
    >>> y.tolist(), curves
    ([[0.0, 1.0], [50.0, 51.0], [100.0, 101.0]], ('subject=s1 cycle=1', 'subject=s1 cycle=2'))
    """
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"table must be a pandas DataFrame, got {type(table).__name__}")
    missing = [c for c in VARIABLE_COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(
            f"the curves table lacks column(s) {missing}; expected the table of `mocapfda curves` "
            "(subject, session, trial, cycle, joint, angle, pct, value)"
        )
    wanted = [variables] if isinstance(variables, str) else list(variables)
    if not wanted or not all(isinstance(v, str) for v in wanted):
        raise ValueError("name the variable(s) to compare as 'joint.angle', e.g. 'knee_r.flexion'")
    if len(set(wanted)) != len(wanted):
        raise ValueError(f"variables repeat: {wanted}")
    name = _variable_of_rows(table)
    available = sorted(set(name))
    unknown = [v for v in wanted if v not in available]
    if unknown:
        raise ValueError(f"variable(s) {unknown} not in the curves table; available: {available}")
    from mocapfda import sessions

    if all(c in table.columns for c in sessions.COLUMNS):
        return _curves_by_sessions_helper(table, wanted, level)
    if "cycle" in table.columns:
        # `mocapfda curves` writes cycle rows (cycle >= 0), `mocapfda filter` session curves
        # (cycle == -1, the mean of a session's cycles): never pool the two kinds
        is_session = pd.to_numeric(table["cycle"], errors="coerce") == sessions.SESSION_CYCLE
        if is_session.any() and not is_session.all():
            raise ValueError(
                "the curves table holds both cycle curves and session curves (cycle == -1); compare "
                "one kind: table[table.cycle == -1] for the session curves, table[table.cycle >= 0] for cycles"
            )
    keys = [c for c in table.columns if c not in VARIABLE_COLUMNS]
    chosen = table.loc[name.isin(wanted)].assign(_variable=name[name.isin(wanted)])
    if not keys:  # no key columns: the table holds one curve
        chosen = chosen.assign(_curve="curve")
        keys = ["_curve"]
    index = [*keys, "_variable", "pct"]
    if chosen.duplicated(index).any():
        raise ValueError(
            "the curves table has several values for one curve, variable and pct; key columns "
            f"{keys} do not identify a curve"
        )
    series = chosen.set_index(index)["value"]
    pct = np.unique(chosen["pct"].to_numpy(dtype=float))
    # rows: one per curve (sorted by its keys); columns: (variable, pct) in the order asked
    wide = series.unstack(["_variable", "pct"]).reindex(
        columns=pd.MultiIndex.from_product([wanted, pct], names=["_variable", "pct"])
    )
    values = wide.to_numpy(dtype=float)
    if np.isnan(values).any():
        raise ValueError(
            "the curves are not all sampled at the same pct values (or a variable is missing "
            "for some curve); time-normalise them to one grid first"
        )
    y = values.reshape(len(wide), len(wanted), pct.size).transpose(2, 0, 1)
    labels = tuple(
        "curve"
        if keys == ["_curve"]
        else " ".join(f"{k}={v}" for k, v in zip(keys, idx if isinstance(idx, tuple) else (idx,)))
        for idx in wide.index
    )
    argvals = pct
    return argvals, (y[:, :, 0] if len(wanted) == 1 else y), tuple(wanted), labels


def _curves_by_sessions_helper(table: pd.DataFrame, wanted: list[str], level: str) -> Curves:
    """A full curves table through mocapfda.sessions.curves_to_fdatagrid, one variable at a time."""
    from mocapfda.sessions import curves_to_fdatagrid

    grids = []
    for v in wanted:
        grids.append(curves_to_fdatagrid(table, v, level=level))
    first = grids[0]
    order = list(first.sample_names)
    columns = []
    for v, g in zip(wanted, grids):
        names = list(g.sample_names)
        if sorted(names) != sorted(order) or not np.array_equal(g.grid_points[0], first.grid_points[0]):
            raise ValueError(
                f"{v} and {wanted[0]} are not recorded on the same curves and pct values; "
                "compare variables of the same curves"
            )
        # each variable's curves come in the table's first-seen order: align them by name
        position = {n: i for i, n in enumerate(names)}
        values = np.asarray(g.data_matrix, dtype=float)[..., 0]
        columns.append(values[[position[n] for n in order]].T)
    y = np.stack(columns, axis=2)
    if np.isnan(y).any():
        raise ValueError(
            "the curves are not all sampled at the same pct values (or a variable is missing "
            "for some curve); time-normalise them to one grid first"
        )
    argvals = np.asarray(first.grid_points[0], dtype=float)
    labels = tuple(str(n) for n in first.sample_names)
    return argvals, (y[:, :, 0] if len(wanted) == 1 else y), tuple(wanted), labels


def _has_variable_columns(path: Path) -> bool:
    """Whether a CSV's header names a curves table (else it is points x curves)."""
    try:
        header = pd.read_csv(path, nrows=0).columns
    except Exception:  # noqa: BLE001 - a damaged file: mocapfda.sessions.read_curves says why
        return True
    return set(VARIABLE_COLUMNS) <= set(header)


def load_curves(path: str | Path, variables: str | Sequence[str] | None = None, level: str = "session") -> Curves:
    """Curves from a file: the tidy table (``.parquet`` / ``.csv``) or a points x curves ``.csv``.

    A file with columns ``joint, angle, pct, value`` is a curves table, read
    by :func:`mocapfda.sessions.read_curves` (then ``variables`` is required
    and :func:`curves_from_table` picks them). Any other CSV is points x
    curves: the first column is ``argvals``, every other column one curve
    (its header is the curve's label).

    Returns
    -------
    (argvals, y, variables, curves)

    Raises
    ------
    ValueError
        A file :func:`~mocapfda.sessions.read_curves` refuses, a table without
        ``variables`` (the message lists them), a points x curves CSV with
        ``variables``, fewer than two curves or text below its header.
    """
    from mocapfda.sessions import read_curves

    p = Path(path)
    if not (p.suffix.lower() == ".csv" and p.is_file() and not _has_variable_columns(p)):
        table = read_curves(p, columns=VARIABLE_COLUMNS)
        if variables is None or (not isinstance(variables, str) and not variables):
            raise ValueError(
                f"{p} is a curves table: choose the variable(s) to compare (--variable), one of {sorted(set(_variable_of_rows(table)))}"
            )
        return curves_from_table(table, variables, level)
    if variables:
        raise ValueError(f"{p} is a points x curves CSV (first column argvals), not a curves table: drop --variable")
    table = pd.read_csv(p)
    if table.shape[1] < 3:
        raise ValueError(f"{p}: a points x curves CSV needs the argvals column and at least two curve columns")
    try:
        values = table.to_numpy(dtype=float)
    except ValueError:
        raise ValueError(f"{p}: a points x curves CSV must be all numbers below its header row") from None
    return values[:, 0], values[:, 1:], ("y",), tuple(str(c) for c in table.columns[1:])
