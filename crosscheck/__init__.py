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
``cases``
    the fixed cases: seeded inputs made with mocapfda's simulations, and the
    basis / lambda / centring / number-of-variables settings of each case.
``rside`` / ``pyside``
    the same computation done by R fda and by mocapfda, returning the same
    named quantities in R's array layout.
``compare``
    relative differences, the tolerance of each quantity in each ``inprod``
    mode, and the reason for every difference.
``fixtures``
    R's outputs recorded by ``record`` and compared by ``parity --mode fixtures``
    when R or fda is not available.
``parity`` / ``record`` / ``report``
    the subcommands and their json / markdown / figure output.
``userdata`` / ``export``
    ``compare`` on your own curves, and its plain-R twin ``export_r``.
"""

from typing import Any

# importing the module binds ``crosscheck.compare``; called, it runs
# crosscheck.userdata.compare (see the end of compare.py)
from crosscheck import compare

__all__ = ["compare", "export_r"]


def export_r(*args: Any, **kwargs: Any) -> Any:
    """A plain-R script + data redoing an analysis: see :func:`crosscheck.export.export_r`."""
    from crosscheck.export import export_r as _export_r

    return _export_r(*args, **kwargs)
