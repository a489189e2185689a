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
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # matplotlib is imported lazily: `mocapfda --help` must stay fast
    from matplotlib.figure import Figure

__all__ = [
    "MISSING",
    "format_table",
    "new_figure",
    "nonnegative_float",
    "nonnegative_int",
    "output_dir",
    "positive_float",
    "positive_int",
    "reduction_pct",
    "save_figure",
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
        out = [
            v.rjust(w) if (align_numbers and num) else v.ljust(w) for v, w, num in zip(values, widths, numeric)
        ]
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
    path = Path(path)
    path.write_text(json.dumps(to_jsonable(data), indent=2) + "\n", encoding="utf-8")
    return path


def output_dir(out: str | Path) -> Path:
    """Create (with parents) and return the output directory; a clear error if it is a file.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     output_dir(Path(d) / "a" / "b").is_dir()
    True
    """
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise ValueError(f"--out {str(path)!r} exists and is not a directory; give a directory path")
    path.mkdir(parents=True, exist_ok=True)
    return path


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
    path = Path(path)
    fig.savefig(path, dpi=dpi, format="png")
    return path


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
