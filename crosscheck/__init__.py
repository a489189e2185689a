"""Cross-checks of mocapfda against R's fda package, through rpy2.

Installed with mocapfda (``pip install "mocapfda[crosscheck]"`` adds rpy2)::

    python -m crosscheck compare --curves curves.parquet --variable knee_r.flexion \
        --basis bspline:30:4 --lambda 1e-4 --nharm 4 --out DIR [--export-r DIR]
    python -m crosscheck parity --mode auto --out results/crosscheck
    python -m crosscheck record --out crosscheck/fixtures
    python -m crosscheck bench ...

and from Python ``crosscheck.compare(argvals, y, basis, lfd=None, lambda_=0,
nharm=2, centerfns=True, harmfdpar=None)`` (your curves against R fda, a tidy
report) and ``crosscheck.export_r(..., out=DIR)`` (a plain-R script that
checks mocapfda's numbers).

Modules, in the order the data flows:

``rbridge``
    loads R (and fda) once, serialises every R call behind one lock, converts
    numpy arrays with a *local* rpy2 converter, and turns R warnings and errors
    into Python warnings and exceptions carrying R's own message.
``cases`` (and ``cases_smooth``, ``cases_fdops``, ``cases_registration``)
    the fixed cases: seeded inputs made with mocapfda's simulations, and the
    basis / lambda / centring / number-of-variables settings of each case.
``curves`` / ``analysis``
    your curves (array, ``FDataGrid``, curves table or file) in R's layout,
    and the checked :class:`~crosscheck.analysis.Analysis` both sides compute.
``rside`` / ``pyside``
    the same computation done by R fda and by mocapfda, for a fixed case or
    your analysis, returning the same named quantities in R's array layout.
``agreement``
    relative differences, the tolerance of each quantity in each ``inprod``
    mode, and the reason for every difference.
``comparison`` / ``export``
    ``compare`` on your own curves (the report), and its plain-R twin
    ``export_r``.
``fixtures`` / ``store``
    R's outputs recorded by ``record`` and compared by ``parity --mode fixtures``
    when R or fda is not available.
``parity`` / ``record`` / ``report`` / ``compare_cli`` / ``bench``
    the subcommands and their json / markdown / figure output.
"""

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from crosscheck.comparison import compare
    from crosscheck.export import export_r

__all__ = ["compare", "export_r"]

# Imported on first use, so `import crosscheck` (and `python -m crosscheck --help`) stays light:
# the comparison pulls in pandas, scikit-fda and mocapfda.
_LAZY = {"compare": "crosscheck.comparison", "export_r": "crosscheck.export"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value  # looked up once
        return value
    raise AttributeError(f"module 'crosscheck' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
