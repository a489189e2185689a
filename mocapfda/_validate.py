"""Shared input checks: one wording for the mistakes every public function can meet.

Each check raises ``TypeError`` (wrong kind of input) or ``ValueError`` (right
kind, unusable values) with a message that names the argument, says what is
wrong and what to do. Modules with their own, more specific checks keep them;
these cover what numpy would otherwise answer from deep inside (a
``ComplexWarning``, "Mean of empty slice", "invalid value encountered in cos",
an ``OverflowError``). :func:`one_line` and :func:`job_error` are the one wording of a failure
as a single line, for the commands and the Dask workers alike.

Examples
--------
>>> real_array([1, 2.5], "x")
array([1. , 2.5])
>>> real_array([1 + 2j], "markers")
Traceback (most recent call last):
...
TypeError: markers is complex (dtype complex128); positions, angles and curves are real numbers: pass the real part (x.real) if the imaginary part is zero, or fix what produced it
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["check_finite", "check_not_empty", "job_error", "one_line", "real_array", "real_number"]


def real_array(value: Any, name: str, *, what: str = "a numeric array", booleans: bool = True) -> NDArray[np.float64]:
    """``value`` as a float64 array; complex, text, object or ragged input is a ``TypeError``.

    ``np.asarray(x, dtype=float)`` would drop an imaginary part with only a
    warning, and turn ``"12"`` into 12.0; neither belongs in a measurement.
    ``booleans=False`` refuses True/False where they can only be a mistake (marker positions).
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged nested lists
        raise TypeError(f"{name} must be {what}; could not make an array of it ({exc})") from None
    if arr.dtype.kind == "c":
        raise TypeError(
            f"{name} is complex (dtype {arr.dtype}); positions, angles and curves are real numbers: pass the "
            "real part (x.real) if the imaginary part is zero, or fix what produced it"
        )
    if arr.dtype.kind == "b" and not booleans:  # True/False are no positions (a mask passed by mistake?)
        raise TypeError(f"{name} must be {what}, got booleans (dtype bool); pass the numbers, not a mask")
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be {what}, got dtype {arr.dtype} ({type(value).__name__}); pass numbers")
    return np.asarray(arr, dtype=np.float64)


def real_number(value: Any, name: str, *, hint: str = "") -> float:
    """One finite real number (bools, strings and complex numbers refused).

    Examples
    --------
    >>> real_number(3, "lambda")
    3.0
    >>> real_number("3", "lambda")
    Traceback (most recent call last):
    ...
    TypeError: lambda must be a real number, got str '3'
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}{hint}")
    x = float(value)
    if not np.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}{hint}")
    return x


def check_not_empty(arr: NDArray[Any], name: str, *, axes: str = "") -> None:
    """Refuse an array with no elements (``axes`` names the layout, e.g. ``"(n_sessions, n_points)"``)."""
    if arr.size == 0:
        layout = f" {axes}" if axes else ""
        raise ValueError(f"{name} is empty (shape {arr.shape}{layout}); pass at least one value along every axis")


def check_finite(arr: NDArray[np.float64], name: str, *, allow_nan: bool = False, hint: str = "") -> None:
    """Refuse infinite values (and NaN unless ``allow_nan``: NaN marks a gap where a function skips them).

    Examples
    --------
    >>> check_finite(np.array([0.0, np.nan]), "angles", allow_nan=True)
    >>> check_finite(np.array([0.0, np.inf, -np.inf]), "angles", allow_nan=True)
    Traceback (most recent call last):
    ...
    ValueError: angles has 2 infinite values (first at index 1); replace them by finite values or NaN (a gap)
    """
    bad = np.isinf(arr) if allow_nan else ~np.isfinite(arr)
    if bad.any():
        kind = "infinite" if allow_nan else "NaN or infinite"
        fix = "replace them by finite values or NaN (a gap)" if allow_nan else "drop or fill those values"
        if arr.ndim == 0:
            raise ValueError(f"{name} is {float(arr)}, not a finite number; {hint or fix}")
        first = np.argwhere(bad)[0]
        where = int(first[0]) if first.size == 1 else tuple(int(i) for i in first)
        raise ValueError(f"{name} has {int(bad.sum())} {kind} values (first at index {where}); {hint or fix}")


def job_error(job: Mapping[str, str], exc: BaseException) -> str:
    """A failed manifest row as one line that starts with its file (or its static trial, when that failed).

    A message that names the file only further on (a model-file error such as "model.toml: segments.x
    names marker 'm4', which FILE lacks") gets the file in front too, so every failure line leads with
    the recording it is about.
    """
    text = one_line(exc)
    if not text.startswith(job["file"]) and not (job.get("static") and text.startswith(job["static"])):
        text = f"{job['file']}: {text}"
    return text


def one_line(exc: BaseException) -> str:
    """An exception as one line; unexpected types keep their name."""
    text = " ".join(str(exc).split())
    if isinstance(exc, (ValueError, TypeError, OSError)):
        return text
    return f"internal error ({type(exc).__name__}: {text})"
