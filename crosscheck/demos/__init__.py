"""fda 6.3.0's demo scripts (``demo/*.R``) ported line for line, and the means to run the originals in R.

``pinch.py``, ``handwrit_pda.py``, ``handwrit.py``, ``growth.py``, ``gait.py``, ``growthreg.py``,
``growthsmooth.py``, ``goodsindex.py``, ``lip.py``, ``electric_demand.py``, and ``canadian_weather_smoothing.py``
with ``canadian_weather_models.py`` (``canadian-weather.R``'s lines 1-816 and 817-1588, run in R in parts) share one layout (``weatherANOVA.py`` and
``tperm_vs_spm1d.py`` are scripts, see their docstrings): each ports ``demo/<name>.R`` (dots become underscores:
``handwrit.pda.R`` -> ``handwrit_pda.py``): ``load_data()`` takes the data set
from R through rpy2 (fda's data are never committed here), ``run(data)``
executes the port and returns the demo's results by their R names, and
``R_RESULTS`` maps the same names to the R expressions that read them after
R has run the installed original demo (:func:`run_r_demo`). The live tests
(``tests/test_crosscheck_demos.py``, ``tests/test_rfda_demos2.py``, ``tests/test_rfda_demos3.py``,
``tests/test_rfda_demos4.py``, ``tests/test_rfda_canadian_weather_1.py``, ``tests/test_rfda_canadian_weather_2.py``)
compare the two. Where R 6.3.0
cannot run its own demo, the port's ``R_REPLACE`` (or ``r_replace()``) lists the literal
substitutions R runs instead, each explained in the port's docstring.

Plots are drawn on matplotlib Figures (never pyplot); ``run(data)`` keeps them
in ``results["figures"]``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["r_data", "run_r_demo"]

# sources an installed demo in a fresh environment: no plot window (pdf(NULL)), no pauses
# (par(ask = TRUE) is dropped by a local par()), console output captured
_RUN_DEMO = """function(name, exprs, keys, old, new) {
  env <- new.env(parent = globalenv())
  env$par <- function(...) { a <- list(...); a$ask <- NULL; if (length(a)) do.call(graphics::par, a) else graphics::par() }
  grDevices::pdf(NULL)
  on.exit(grDevices::dev.off(), add = TRUE)
  path <- system.file("demo", paste0(name, ".R"), package = "fda")
  if (!nzchar(path)) stop(paste("fda has no demo", name))
  if (length(old)) {
    # R's original with a few literal substitutions (each must occur, so a changed demo is noticed)
    text <- paste(readLines(path), collapse = "\n")
    for (i in seq_along(old)) {
      if (!grepl(old[i], text, fixed = TRUE)) stop(paste("the demo has no line", old[i]))
      text <- gsub(old[i], new[i], text, fixed = TRUE)
    }
    path <- tempfile(fileext = ".R")
    writeLines(text, path)
  }
  err <- tryCatch({
    invisible(utils::capture.output(suppressWarnings(sys.source(path, envir = env))))
    ""
  }, error = function(e) conditionMessage(e))
  # a named list: rbridge hands an unnamed R list of arrays back empty
  list(values = setNames(lapply(exprs, function(e) eval(parse(text = e), envir = env)), keys), error = err)
}"""


def run_r_demo(name: str, results: dict[str, str], replace: dict[str, str] | None = None) -> tuple[dict[str, Any], str]:
    """Run fda's installed ``demo/<name>.R`` in R: ``({key: value of R expression}, R's error or "")``.

    ``replace`` maps literal pieces of the demo's text to what R runs instead
    (for a demo that stops in R 6.3.0 itself, e.g. ``gait.R``'s matrix time
    points given to ``eval.bifd``); every piece must occur in the demo.

    Some of fda's demos stop with an error before their end (e.g. ``pinch.R``
    on its last line); the values are read from what ran, and the error is
    returned so that a test can say which line R could not run.
    """
    from rpy2.rinterface_lib import callbacks

    from crosscheck.rbridge import get_session

    keys = list(results)
    before = callbacks.consoleread
    callbacks.consoleread = lambda prompt: ""  # plotfit.fd's "Hit <Return>": answer at once, print nothing
    try:
        old, new = (list(replace), list(replace.values())) if replace else ([], [])
        out = get_session().function(_RUN_DEMO)(
            name,
            np.array([results[k] for k in keys]),
            np.array(keys),
            np.array(old, dtype=str),
            np.array(new, dtype=str),
        )
    finally:
        callbacks.consoleread = before
    got = out["values"]
    values = {k: (None if got.get(k) is None else np.asarray(got[k])) for k in keys}
    return values, str(np.asarray(out["error"]).ravel()[0])


def r_data(expr: str) -> Any:
    """The value of an R expression after ``library(fda)`` (a data set, e.g. ``"pinch"``)."""
    from crosscheck.rbridge import get_session

    return get_session().function(f"function() {expr}")()
