"""Figures and take-home boxes that work however a vignette is run.

A vignette is run three ways: as a notebook (Jupyter, ``python -m vignettes.render``, the test
suite's nbclient kernel), as a plain script (``python vignettes/NAME.py``), or imported piece by
piece in an IPython terminal. ``plt.show()`` alone does the right thing only in the first: under
a plain script on a machine without a display the backend is Agg and the figure is lost. So the
vignettes call :func:`show` instead, which

* in a notebook kernel displays the figure inline (as a PNG output, which the tests count) and
  closes it, so it is drawn once;
* anywhere else saves it as ``NAME_files/NAME_01.png`` beside the vignette, or in the folder
  named by the environment variable ``MOCAPFDA_FIGURES_DIR``, prints where it went, and also
  shows it when matplotlib runs a GUI backend.

Neither path changes the matplotlib backend: that is the user's choice (``MPLBACKEND``).

Examples
--------
>>> from vignettes._pages import boxed
>>> print(boxed("Take-home", "3.2 % (95 % CI 1.0-5.4)"))
+--------------------------------+
| Take-home                      |
| 3.2 % (95 % CI 1.0-5.4)        |
+--------------------------------+
"""

from __future__ import annotations

import html
import os
import sys
import textwrap
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
from matplotlib.figure import Figure

FIGURES_ENV = "MOCAPFDA_FIGURES_DIR"
TAKE_HOME = "Take-home"

# matplotlib's non-interactive backends (savefig only); anything else can open a window
_FILE_BACKENDS = {"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"}
_saved = 0  # figures saved by this process, numbered in order


def in_kernel() -> bool:
    """True inside a Jupyter/nbclient kernel (where a displayed figure becomes an output)."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    shell = ipython.get_ipython()
    return shell is not None and hasattr(shell, "kernel")


def figure_dir() -> Path:
    """Where a plain run saves its figures: ``$MOCAPFDA_FIGURES_DIR`` or ``NAME_files/`` beside the script."""
    chosen = os.environ.get(FIGURES_ENV)
    if chosen:
        return Path(chosen)
    main = getattr(sys.modules.get("__main__"), "__file__", None)
    if main is None:  # python -c or an interactive session: the working directory
        return Path.cwd() / "vignette_files"
    script = Path(main).resolve()
    return script.with_name(script.stem + "_files")


def _stem() -> str:
    main = getattr(sys.modules.get("__main__"), "__file__", None)
    return Path(main).stem if main else "vignette"


def show(fig: Figure | None = None) -> None:
    """Display ``fig`` (default: every open pyplot figure) inline, or save it beside the script.

    Parameters
    ----------
    fig : matplotlib.figure.Figure, optional
        A figure, pyplot-managed or not (``mocapfda.rfda.plot_pca_fd`` returns its own). Without
        it every open pyplot figure is shown, as ``plt.show()`` would.
    """
    global _saved
    if fig is not None and not isinstance(fig, Figure):
        raise TypeError(f"show() takes a matplotlib Figure, not {type(fig).__name__}; pass fig or nothing")
    figures = [fig] if fig is not None else [plt.figure(n) for n in plt.get_fignums()]
    if in_kernel():
        from IPython.display import display

        for f in figures:
            display(f)
            plt.close(f)  # else the inline backend draws pyplot's figures a second time at the cell's end
        return
    out = figure_dir()
    out.mkdir(parents=True, exist_ok=True)
    for f in figures:
        _saved += 1
        path = out / f"{_stem()}_{_saved:02d}.png"
        f.savefig(path, dpi=100)
        print(f"[figure {_saved} saved: {path}]")
    if matplotlib.get_backend().lower() not in _FILE_BACKENDS:
        plt.show()
    for f in figures:
        plt.close(f)


def boxed(title: str, text: str, width: int = 30) -> str:
    """The plain-text box a take-home message is printed in (its lines wrapped to ``width``)."""
    lines = [title] + [w for part in text.splitlines() for w in (textwrap.wrap(part, width) or [""])]
    inner = max(width, *(len(line) for line in lines))
    rule = "+" + "-" * (inner + 2) + "+"
    return "\n".join([rule, *(f"| {line:<{inner}} |" for line in lines), rule])


def take_home(text: str) -> None:
    """Show a vignette's take-home message (its number and interval, computed in the cell) in a box.

    In a notebook the box is HTML (with a plain-text copy, which the tests read); elsewhere it is
    printed.
    """
    if not text.strip():
        raise ValueError("take_home() needs the message itself; got empty text")
    plain = boxed(TAKE_HOME, text, width=96)
    if not in_kernel():
        print(plain)
        return
    from IPython.display import display

    body = "<br>".join(html.escape(line) for line in text.splitlines())
    box = (
        '<div style="border:2px solid #2b7a4b;border-radius:6px;padding:0.6em 1em;margin:0.8em 0;'
        f'background:#f2faf5"><b>{TAKE_HOME}</b><br>{body}</div>'
    )
    display({"text/html": box, "text/plain": plain}, raw=True)
