"""R fda's argument names, accepted by keyword: one table and one decorator.

The Python names of :mod:`mocapfda.rfda` are R's in snake case (``Lfdobj`` ->
``lfd``, ``fdParobj`` -> ``fdpar``, ``lambda`` -> ``lambda_`` because
``lambda`` is a Python keyword). R's own spellings are *accepted aliases*:
``eval_fd(t, fd, Lfdobj=2)`` is ``eval_fd(t, fd, lfd=2)``. So an R call ports
by keyword without renaming, while Python code, signatures, docs and type
checkers keep one PEP 8 name per argument.

:data:`R_NAMES` is the whole table; :func:`r_names` applies the entries whose
Python name is a parameter of the decorated function (plus per-function
extras, for R names that mean a different Python parameter there). Passing
both spellings of one argument is a ``TypeError``, as Python does for a
duplicated argument.

Examples
--------
>>> @r_names
... def f(fdobj, lfd=0, lambda_=0.0):
...     return lfd, lambda_
>>> f(None, Lfdobj=2, **{"lambda": 0.5})
(2, 0.5)
>>> f(None, Lfdobj=2, lfd=1)
Traceback (most recent call last):
...
TypeError: f() got both 'Lfdobj' (R's name) and 'lfd' for the same argument; pass one
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["R_NAMES", "r_names"]

F = TypeVar("F", bound=Callable[..., Any])

# R fda spelling -> the Python parameter it means (where that parameter exists).
R_NAMES: dict[str, str] = {
    "Lfdobj": "lfd",
    "Lfdobj1": "lfd1",
    "Lfdobj2": "lfd2",
    "sLfdobj": "slfd",
    "tLfdobj": "tlfd",
    "fdParobj": "fdpar",
    "harmfdPar": "harmfdpar",
    "basisobj": "basis",
    "lambda": "lambda_",
}


def _rename(name: str, mapping: dict[str, str], kwargs: dict[str, Any]) -> dict[str, Any]:
    if not any(key in kwargs for key in mapping):
        return kwargs
    out = dict(kwargs)
    for r_name, py_name in mapping.items():
        if r_name in out:
            if py_name in out:
                raise TypeError(
                    f"{name}() got both {r_name!r} (R's name) and {py_name!r} for the same argument; pass one"
                )
            out[py_name] = out.pop(r_name)
    return out


def r_names(func: F | None = None, /, **extra: str) -> Any:
    """Accept R fda's argument names by keyword (decorator).

    Parameters
    ----------
    func : callable
        Used bare (``@r_names``): the :data:`R_NAMES` entries whose Python
        name is one of ``func``'s parameters.
    **extra : str
        ``R_name="python_name"`` entries for this function only, e.g.
        ``@r_names(fdobj="basis")`` where R's ``fdobj`` is a basis.

    Returns
    -------
    callable
        The function, which also takes the R spellings; its signature is
        unchanged and ``wrapper.r_names`` lists the accepted aliases.
    """

    def decorate(f: F) -> F:
        params = inspect.signature(f).parameters
        for r_name, py_name in extra.items():
            if r_name == py_name or r_name in params:
                raise TypeError(f"r_names: alias {r_name!r} of {f.__name__} is already a parameter name")
            if py_name not in params:
                raise TypeError(f"r_names: {f.__name__} has no parameter {py_name!r} (alias {r_name!r})")
        mapping = {r: p for r, p in R_NAMES.items() if p in params and r not in params and r != p}
        mapping.update(extra)

        @functools.wraps(f)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            return f(*args, **_rename(f.__name__, mapping, kwargs))

        wrapper.r_names = dict(mapping)  # type: ignore[attr-defined]
        return wrapper  # type: ignore[return-value]

    if func is not None:
        return decorate(func)
    return decorate
