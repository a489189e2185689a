"""Shared helpers for the experiment reports: plain-text tables, JSON summaries, figures, CLI types.

Kept free of any experiment's details so the robot-arm and gait experiments
print, save and plot in the same way.

Examples
--------
>>> print(format_table(["radius", "before"], [["1 cm", 2.0213], ["2 cm", None]], floatfmt=".2f"))
radius  before
------  ------
1 cm      2.02
2 cm         -
"""

from __future__ import annotations

import argparse
import json
import math
import numbers
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # matplotlib and scikit-fda are imported lazily: `mocapfda --help` must stay fast
    from matplotlib.figure import Figure

    from mocapfda.filter import Keep

__all__ = [
    "CONFIDENCE",
    "EQ17_NOTE",
    "MISSING",
    "Interval",
    "Reading",
    "format_markdown_table",
    "format_table",
    "interval_95",
    "new_figure",
    "nonnegative_float",
    "nonnegative_int",
    "over_seeds",
    "positive_float",
    "positive_int",
    "readings",
    "reduction_pct",
    "save_figure",
    "seed_range",
    "seed_rows_jsonable",
    "to_jsonable",
    "write_json",
]

#: How a missing value (None or NaN) is shown in a table.
MISSING = "-"


def _cell(value: Any, floatfmt: str) -> str:
    is_float = isinstance(value, numbers.Real) and not isinstance(value, numbers.Integral)
    if value is None or (is_float and math.isnan(value)):
        return MISSING
    if isinstance(value, numbers.Real) and not isinstance(value, (bool, numbers.Integral)):
        return format(float(value), floatfmt)
    return str(value)


def format_table(
    headers: Sequence[str], rows: Iterable[Sequence[Any]], *, floatfmt: str | Sequence[str] = ".2f"
) -> str:
    """A plain-text table: text columns left-aligned, numbers right-aligned, ``-`` for None/NaN.

    Parameters
    ----------
    headers : sequence of str
    rows : iterable of sequences, each as long as ``headers``
    floatfmt : str or sequence of str, default ".2f"
        ``format`` spec for non-integer numbers, or one spec per column.

    Returns
    -------
    str
        The table, without a trailing newline.

    Examples
    --------
    >>> print(format_table(["L", "after", "%"], [[1, 0.5, 61.234], [2, 0.25, 80.0]], floatfmt=[".2f", ".2f", ".1f"]))
    L  after     %
    -  -----  ----
    1   0.50  61.2
    2   0.25  80.0
    """
    headers = [str(h) for h in headers]
    rows = [list(r) for r in rows]
    for r in rows:
        if len(r) != len(headers):
            raise ValueError(f"every row needs {len(headers)} cells (one per header), got {len(r)}: {r!r}")
    fmts = [floatfmt] * len(headers) if isinstance(floatfmt, str) else [str(f) for f in floatfmt]
    if len(fmts) != len(headers):
        raise ValueError(f"floatfmt needs one format per column ({len(headers)}), got {len(fmts)}")
    cells = [[_cell(v, f) for v, f in zip(r, fmts)] for r in rows]
    numeric = [
        all(isinstance(r[j], numbers.Real) or r[j] is None for r in rows) and bool(rows) for j in range(len(headers))
    ]
    widths = [max([len(headers[j])] + [len(c[j]) for c in cells]) for j in range(len(headers))]

    def line(values: Sequence[str], align_numbers: bool) -> str:
        out = [v.rjust(w) if (align_numbers and num) else v.ljust(w) for v, w, num in zip(values, widths, numeric)]
        return "  ".join(out).rstrip()

    lines = [line(headers, True), line(["-" * w for w in widths], False)]
    lines += [line(c, True) for c in cells]
    return "\n".join(lines)


def reduction_pct(before: float, after: float) -> float:
    """Percentage reduction ``100 * (before - after) / before`` (NaN when ``before`` is 0).

    Examples
    --------
    >>> round(reduction_pct(2.02, 0.76), 1)
    62.4
    """
    before, after = float(before), float(after)
    return math.nan if before == 0 else 100.0 * (before - after) / before


def to_jsonable(value: Any) -> Any:
    """Convert numpy scalars/arrays, tuples, Paths and dataclass-free mappings to JSON types; NaN -> None.

    Examples
    --------
    >>> import numpy as np
    >>> to_jsonable({"a": np.float64(1.5), "b": (np.int64(2), float("nan")), "c": np.arange(2)})
    {'a': 1.5, 'b': [2, None], 'c': [0, 1]}
    """
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        value = float(value)
        return None if not math.isfinite(value) else value  # JSON has no NaN/Infinity
    if isinstance(value, Path):
        return str(value)
    if value is None or isinstance(value, str):
        return value
    raise TypeError(f"cannot write a {type(value).__name__} to JSON; convert it to numbers, strings or lists first")


def write_json(path: str | Path, data: Mapping[str, Any]) -> Path:
    """Write ``data`` (via :func:`to_jsonable`) as indented UTF-8 JSON; returns the path.

    Examples
    --------
    >>> import json, tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = write_json(Path(d) / "s.json", {"x": np.float64(0.5), "y": float("nan")})
    ...     json.loads(p.read_text())
    {'x': 0.5, 'y': None}
    """
    from mocapfda.cli import atomic_write_text  # inside a command: renamed into place when it ends

    return atomic_write_text(path, json.dumps(to_jsonable(data), indent=2) + "\n")


def new_figure(n_rows: int, n_cols: int, *, panel_size: tuple[float, float] = (4.5, 3.2)) -> tuple[Figure, np.ndarray]:
    """A figure on the non-interactive Agg canvas, with a 2-D array of axes (shared x).

    Uses ``matplotlib.figure.Figure`` directly rather than pyplot, so no global
    state or GUI backend is touched (safe in tests and on headless machines).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(panel_size[0] * n_cols, panel_size[1] * n_rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(n_rows, n_cols, squeeze=False, sharex=True)
    return fig, axes


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 120) -> Path:
    """Save a figure as PNG and return the path."""
    from mocapfda.cli import atomic_savefig  # inside a command: renamed into place when it ends

    return atomic_savefig(fig, path, dpi=dpi, format="png")


def _number(kind: type, minimum: float, strict: bool) -> Any:
    name = ("positive " if strict else "non-negative ") + ("integer" if kind is int else "number")

    def parse(text: str) -> Any:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a {name}, got {text!r}") from None
        if not math.isfinite(value) or value < minimum or (strict and value == minimum):
            raise argparse.ArgumentTypeError(f"expected a {name}, got {text!r}")
        return value

    parse.__name__ = name.replace(" ", "_")
    return parse


#: argparse ``type=`` helpers with messages that say what was expected.
positive_int = _number(int, 0, strict=True)
nonnegative_int = _number(int, 0, strict=False)
positive_float = _number(float, 0.0, strict=True)
nonnegative_float = _number(float, 0.0, strict=False)


# --------------------------------------------------------------------------- results over seeds

#: Confidence level of the intervals over seeds.
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Interval:
    """Mean over seeds and a 95 % confidence interval of that mean (Student t, ``n - 1`` d.f.).

    ``low``/``high`` are NaN for a single seed (no spread to estimate);
    ``sd`` is the seed-to-seed standard deviation (``ddof=1``).

    Examples
    --------
    >>> iv = interval_95([1.0, 2.0, 3.0])
    >>> iv.mean, round(iv.low, 3), round(iv.high, 3), iv.n
    (2.0, -0.484, 4.484, 3)
    >>> iv.format(".1f")
    '2.0 [-0.5, 4.5]'
    >>> interval_95([4.0]).format(".1f")
    '4.0'
    """

    mean: float
    low: float
    high: float
    sd: float
    n: int

    def format(self, fmt: str = ".2f") -> str:
        """``mean [low, high]``, or just the mean when there is no interval (one seed) ; ``-`` for NaN."""
        if math.isnan(self.mean):
            return MISSING
        if math.isnan(self.low):
            return format(self.mean, fmt)
        return f"{self.mean:{fmt}} [{self.low:{fmt}}, {self.high:{fmt}}]"

    def to_dict(self) -> dict[str, float | int]:
        return {"mean": self.mean, "ci95_low": self.low, "ci95_high": self.high, "sd": self.sd, "n_seeds": self.n}


def interval_95(values: Iterable[float]) -> Interval:
    """:class:`Interval` of the values over seeds (NaNs are an error: a seed that failed must say so).

    The interval is for the *mean* over seeds, ``mean +- t(0.975, n - 1) sd / sqrt(n)``:
    it says how well K seeds pin down what the experiment gives on average,
    and shrinks as K grows; the seed-to-seed spread is ``sd``.
    """
    from scipy.stats import t as student_t

    x = np.asarray(list(values), dtype=float)
    if x.size == 0:
        raise ValueError("no values to summarise over seeds; run at least one seed")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"some seeds gave a non-finite value ({x.tolist()}); look at those seeds' runs")
    mean = float(x.mean())
    if x.size == 1:
        return Interval(mean, math.nan, math.nan, math.nan, 1)
    sd = float(x.std(ddof=1))
    half = float(student_t.ppf(0.5 + CONFIDENCE / 2, x.size - 1)) * sd / math.sqrt(x.size)
    return Interval(mean, mean - half, mean + half, sd, int(x.size))


def seed_range(first: int, k: int) -> tuple[int, ...]:
    """The seeds of a ``--seed S --seeds K`` run: ``S, S + 1, ..., S + K - 1``.

    Examples
    --------
    >>> seed_range(3, 4)
    (3, 4, 5, 6)
    """
    if isinstance(k, bool) or not isinstance(k, numbers.Integral) or k < 1:
        raise ValueError(f"the number of seeds must be an int >= 1, got {k!r}")
    if isinstance(first, bool) or not isinstance(first, numbers.Integral) or first < 0:
        raise ValueError(f"the first seed must be an int >= 0, got {first!r}")
    return tuple(range(int(first), int(first) + int(k)))


@dataclass(frozen=True)
class Reading:
    """One reading of the paper's filter: how many modes, centred or not, keep or remove them."""

    label: str
    n_components: int
    centering: bool
    keep: Keep  # "dominant" (the paper's text) or "minor" (eq. 17's x^(filtered))

    @property
    def is_paper(self) -> bool:
        """The filter as the paper's text describes it (centred, keep the L dominant modes, L >= 1)."""
        return self.centering and self.keep == "dominant" and self.n_components >= 1


def readings(n_components: int = 1) -> tuple[Reading, ...]:
    """The paper's filter and each reading of its ambiguities, at ``L = n_components``.

    Equation (17) of the paper names the sum of the *minor* modes
    ``x^(filtered)`` while its text says the dominant mode is kept; removing
    the dominant modes (``keep="minor"``) is the literal reading of that term.
    Centred vs uncentred: the text subtracts the mean, equation (11) does not.
    "Mean only" (L = 0, centred) is what keeping no mode gives. ``L = 0``
    gives the mean-only reading alone.

    Examples
    --------
    >>> [r.label for r in readings(1)][:2]
    ['paper: centred, keep L=1 dominant', 'uncentred, keep L=1 dominant']
    >>> [r.label for r in readings(0)]
    ['mean only (L=0, centred)']
    """
    mean_only = Reading("mean only (L=0, centred)", 0, True, "dominant")
    if n_components == 0:
        return (mean_only,)
    L = int(n_components)
    return (
        Reading(f"paper: centred, keep L={L} dominant", L, True, "dominant"),
        Reading(f"uncentred, keep L={L} dominant", L, False, "dominant"),
        Reading(f"centred, remove L={L} dominant (eq. 17)", L, True, "minor"),
        Reading(f"uncentred, remove L={L} dominant (eq. 17)", L, False, "minor"),
        mean_only,
    )


#: The note printed wherever the readings are compared.
EQ17_NOTE = (
    "Readings: the paper's text keeps the mean and the L dominant modes; its equation 17 names the sum of the "
    "minor modes x^(filtered), so removing the dominant modes ('remove', keep='minor') is the literal reading "
    "of that term; its equation 11 is uncentred; mean only = every session replaced by the sessions' mean."
)


def over_seeds(
    records: Iterable[Mapping[str, Any]],
    by: Sequence[str],
    values: Sequence[str],
    optional: Sequence[str] = (),
) -> list[dict[str, Any]]:
    """Group per-seed records by the ``by`` keys (first-seen order) and summarise each value over seeds.

    Parameters
    ----------
    records : iterable of mappings
        One per (seed, group): the ``by`` keys, a ``seed`` key and the ``values``.
    by : sequence of str
        Keys that name a group (e.g. radius and reading).
    values : sequence of str
        Keys summarised by :func:`interval_95`.
    optional : sequence of str
        Those of ``values`` a group may lack: missing from its records, or NaN in every seed (a quantity
        undefined there, e.g. a change kept where there is no change), give ``None``; NaN in some seeds
        only is still an error.

    Returns
    -------
    list of dict
        One per group: its ``by`` keys, ``seeds`` (the seeds seen) and an
        :class:`Interval` per value.

    Examples
    --------
    >>> recs = [{"r": 1, "seed": s, "x": float(s)} for s in (0, 1, 2)] + [{"r": 2, "seed": 0, "x": 5.0}]
    >>> rows = over_seeds(recs, ["r"], ["x"])
    >>> [(row["r"], row["x"].mean, row["seeds"]) for row in rows]
    [(1, 1.0, [0, 1, 2]), (2, 5.0, [0])]
    """
    groups: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for rec in records:
        groups.setdefault(tuple(rec[k] for k in by), []).append(rec)
    out = []
    for key, recs in groups.items():
        row: dict[str, Any] = dict(zip(by, key))
        row["seeds"] = [rec["seed"] for rec in recs]
        for v in values:
            got = [rec.get(v, math.nan) for rec in recs] if v in optional else [rec[v] for rec in recs]
            row[v] = None if v in optional and all(math.isnan(x) for x in got) else interval_95(got)
        out.append(row)
    return out


def seed_rows_jsonable(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """:func:`over_seeds` rows with each :class:`Interval` as a dict (for ``summary.json``)."""
    return [{k: (v.to_dict() if isinstance(v, Interval) else v) for k, v in row.items()} for row in rows]


def format_markdown_table(headers: Sequence[str], rows: Iterable[Sequence[Any]], *, floatfmt: str = ".2f") -> str:
    """A GitHub markdown table (cells as :func:`format_table` shows them; Intervals as ``mean [low, high]``).

    Examples
    --------
    >>> print(format_markdown_table(["a", "b"], [["x", interval_95([1.0, 3.0])], ["y", None]], floatfmt=".1f"))
    | a | b |
    |---|---|
    | x | 2.0 [-10.7, 14.7] |
    | y | - |
    """
    lines = ["| " + " | ".join(str(h) for h in headers) + " |", "|" + "---|" * len(headers)]
    for r in rows:
        cells = [v.format(floatfmt) if isinstance(v, Interval) else _cell(v, floatfmt) for v in r]
        if len(cells) != len(headers):
            raise ValueError(f"every row needs {len(headers)} cells (one per header), got {len(cells)}: {r!r}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
