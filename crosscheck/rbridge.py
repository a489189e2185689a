"""The one door to R: loading, locking, conversion, and R's warnings and errors.

Everything in :mod:`crosscheck` that talks to R goes through :func:`get_session`
and :meth:`RSession.function`, so that

* R is loaded once per process, and a missing piece (rpy2, R itself, or the
  fda package) gives one :class:`RUnavailable` error saying what to install;
* numpy arrays cross the border with a *local* converter
  (``localconverter(default_converter + numpy2ri.converter)``), never rpy2's
  deprecated global ``numpy2ri.activate()``, which would change how every other
  rpy2 user in the process sees R objects;
* R runs behind one process-wide lock: the embedded R interpreter is not
  thread-safe;
* an R warning or message comes back as an :class:`RWarning` and an R error as
  an :class:`RError`, both carrying R's own message (the R side catches them
  with ``withCallingHandlers`` / ``tryCatch``), and anything else R writes to
  its console during a call (``cat``, ``print``) becomes an :class:`RWarning`
  too, so nothing is printed behind the caller's back.

Examples
--------
>>> import numpy as np
>>> from crosscheck.rbridge import get_session, r_status
>>> ok, reason = r_status(require_fda=False)  # no R here: `reason` says what to install
>>> if ok:
...     double = get_session(require_fda=False).function("function(x) 2 * x")
...     print(double(np.array([1.0, 2.5])).tolist())
... else:
...     print([2.0, 5.0])
[2.0, 5.0]
"""

from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

__all__ = [
    "INSTALL_HELP",
    "RError",
    "RSession",
    "RUnavailable",
    "RVersions",
    "RWarning",
    "get_session",
    "noting_r_warnings",
    "r_status",
]

INSTALL_HELP = (
    "To run live cross-checks install R (Debian/Ubuntu: `apt-get install r-base-core`), "
    'then the fda package from within R: `install.packages("fda")`, and rpy2 in Python: '
    "`pip install rpy2==3.5.17` (rpy2 3.6 needs R >= 4.5; 3.5.17 is the newest that loads "
    "R < 4.5). Without them, run `python -m crosscheck parity --mode fixtures`, which "
    "compares against R outputs recorded earlier."
)


class RUnavailable(RuntimeError):
    """R, rpy2 or the fda package cannot be loaded; the message says what to install."""


class RError(RuntimeError):
    """An error raised inside R; ``str(err)`` is R's own message."""


class RWarning(UserWarning):
    """A warning raised inside R; the message is R's own."""


@dataclass(frozen=True)
class RVersions:
    """Versions the harness prints in every report.

    ``fda`` is ``None`` when the session was opened without fda (base R only).
    """

    r: str
    fda: str | None
    rpy2: str

    def as_dict(self) -> dict[str, str | None]:
        """The versions under the keys the reports use."""
        return {"r_version": self.r, "fda_version": self.fda, "rpy2_version": self.rpy2}


# The embedded R is a single, non-reentrant interpreter: one lock for the
# process. Re-entrant so that a converter callback may call back into R.
_R_LOCK = threading.RLock()

# R code, in our own words: call .f, collect (and muffle) its warnings and
# messages, and turn an error into data so that Python raises it with R's message.
_CAPTURE = """
function(.f) function(...) {
  .warned <- character(0)
  .said <- character(0)
  .out <- withCallingHandlers(
    tryCatch(list(ok = TRUE, value = .f(...)),
             error = function(e) list(ok = FALSE, message = conditionMessage(e))),
    warning = function(w) {
      .warned <<- c(.warned, conditionMessage(w))
      invokeRestart("muffleWarning")
    },
    message = function(m) {
      .said <<- c(.said, sub("\\n$", "", conditionMessage(m)))
      invokeRestart("muffleMessage")
    })
  c(.out, list(warnings = .warned, messages = .said))
}
"""


@contextmanager
def _console_as_warnings() -> Iterator[None]:
    """Route whatever R writes to its console meanwhile into one :class:`RWarning`.

    rpy2 prints R's console output itself (``R[write to console]: ...`` on
    the log / stderr), outside Python's warning machinery, so it would leak
    past pytest's capture and show at the end of a run. Its console callbacks
    are module attributes meant to be replaced; they are swapped for a
    collector for the duration of one R interaction (under the R lock).
    """
    from rpy2.rinterface_lib import callbacks

    written: list[str] = []
    saved = (callbacks.consolewrite_print, callbacks.consolewrite_warnerror)
    callbacks.consolewrite_print = written.append
    callbacks.consolewrite_warnerror = written.append
    try:
        yield
    finally:
        callbacks.consolewrite_print, callbacks.consolewrite_warnerror = saved
        text = "".join(written).strip()
        if text:
            warnings.warn(RWarning(f"R console: {text}"), stacklevel=3)


def _import_rpy2() -> tuple[Any, Any, str]:
    """Import rpy2's robjects layer, which starts the embedded R.

    Returns ``(robjects, converter, rpy2_version)``; raises
    :class:`RUnavailable` when rpy2 is missing or cannot start R (rpy2 reports
    a missing or incompatible libR with many exception types, so all of them
    are translated here).
    """
    loader_path = os.environ.get("LD_LIBRARY_PATH")
    try:
        import rpy2
        from rpy2 import robjects
        from rpy2.robjects import default_converter, numpy2ri
    except ImportError as exc:
        raise RUnavailable(f"rpy2 could not be imported ({exc}). {INSTALL_HELP}") from exc
    except Exception as exc:
        raise RUnavailable(
            f"rpy2 is installed but could not start R ({type(exc).__name__}: {exc}). {INSTALL_HELP}"
        ) from exc
    finally:
        _restore_loader_path(loader_path)
    return robjects, default_converter + numpy2ri.converter, str(rpy2.__version__)


def _restore_loader_path(before: str | None) -> None:
    """Undo rpy2's change to ``LD_LIBRARY_PATH`` once libR is loaded.

    rpy2 prepends R's library directories (on Debian they include
    ``/usr/lib/x86_64-linux-gnu``, home of the *system* libpython) so that libR
    can be opened. This process does not need it afterwards (the loader reads
    the variable only at start-up), but every Python child it starts would
    inherit it and run against the wrong libpython, without its site-packages.
    """
    if before is None:
        os.environ.pop("LD_LIBRARY_PATH", None)
    else:
        os.environ["LD_LIBRARY_PATH"] = before


def _require_package(robjects: Any, package: str, r_version: str) -> None:
    """Attach an R package, or raise :class:`RUnavailable` saying where R looked and how to fix it.

    The message lists R's ``.libPaths()`` and, besides the install help, how
    to point R at a library that already holds the package (``R_LIBS_USER``).
    """
    if not package.replace(".", "").isalnum():
        raise ValueError(f"not an R package name: {package!r}")
    installed = bool(robjects.r(f'isTRUE(requireNamespace("{package}", quietly = TRUE))')[0])
    if not installed:
        # R looks only in .libPaths(): a package installed in another library is "not installed" to it
        paths = [str(p) for p in robjects.r(".libPaths()")]
        raise RUnavailable(
            f"R {r_version} is available but the R package {package} is not installed in the libraries R "
            f"searches (.libPaths(): {', '.join(paths)}); to install it, in R: "
            f'install.packages("{package}"). If {package} is installed in another library, point R '
            "at it instead of reinstalling: set R_LIBS_USER=/path/to/that/library (R skips a folder that does "
            "not exist) before starting Python "
            "(or add it with .libPaths() in ~/.Rprofile). " + INSTALL_HELP
        )
    robjects.r(f"suppressPackageStartupMessages(library({package}))")


def _to_python(obj: Any) -> Any:
    """Turn what the local converter hands back into plain Python/numpy.

    Named R lists become dicts, unnamed lists become lists, ``NULL`` becomes
    ``None``, and atomic vectors (including the logical vectors numpy2ri leaves
    as R objects) become numpy arrays.
    """
    from rpy2.rinterface_lib import sexp
    from rpy2.rlike.container import OrdDict

    if isinstance(obj, OrdDict):
        keys = list(obj.keys())
        if all(k is None for k in keys):
            return [_to_python(v) for v in obj.values()]
        return {str(k): _to_python(v) for k, v in obj.items()}
    if obj is None or isinstance(obj, sexp.NULLType):
        return None
    if isinstance(obj, np.ndarray):
        return obj
    if isinstance(obj, sexp.Sexp) and hasattr(obj, "__len__"):
        return np.asarray(list(obj))
    return obj


class RSession:
    """A handle on the embedded R interpreter (use :func:`get_session`).

    Parameters
    ----------
    require_fda : bool
        Load the fda package too, and fail with :class:`RUnavailable` if it is
        not installed.
    """

    def __init__(self, require_fda: bool = True) -> None:
        robjects, converter, rpy2_version = _import_rpy2()
        self._robjects = robjects
        self._converter = converter
        with _R_LOCK, _console_as_warnings():
            # R defers warnings raised outside a captured call (warn = 0) and prints them as
            # "Warning messages:" when the process ends, past every capture. warn = 1 prints them
            # at once, while the console is routed into RWarning.
            robjects.r("options(warn = 1)")
            r_version = str(robjects.r("paste(R.version$major, R.version$minor, sep = '.')")[0])
            fda_version: str | None = None
            if require_fda:
                _require_package(robjects, "fda", r_version)
                fda_version = str(robjects.r('as.character(packageVersion("fda"))')[0])
            self._capture = robjects.r(_CAPTURE)
        self.versions = RVersions(r=r_version, fda=fda_version, rpy2=rpy2_version)

    def function(self, code: str) -> Callable[..., Any]:
        """Compile R code that evaluates to a function; return a Python callable.

        The callable takes numpy arrays, numbers, strings and bools (positional
        or keyword, with R's argument names), runs under the R lock with the
        local numpy converter, and returns plain Python/numpy (named lists
        become dicts). R warnings are re-issued as :class:`RWarning`; an R
        error raises :class:`RError` with R's message.

        Parameters
        ----------
        code : str
            R source whose value is a function, e.g. ``"function(x) sum(x)"``.

        Returns
        -------
        callable
        """
        if not isinstance(code, str) or not code.strip():
            raise TypeError("code must be a non-empty string of R source evaluating to a function")
        from rpy2.robjects.conversion import localconverter

        with _R_LOCK, localconverter(self._converter), _console_as_warnings():
            try:
                fun = self._robjects.r(code)
            except Exception as exc:  # rpy2's RRuntimeError on a parse error
                raise RError(f"R could not evaluate the function source: {exc}") from exc
            if not isinstance(fun, self._robjects.functions.Function):
                raise TypeError(f"R code does not evaluate to a function: {code[:60]!r}")
            wrapped = self._capture(fun)

        def call(*args: Any, **kwargs: Any) -> Any:
            with _R_LOCK, localconverter(self._converter), _console_as_warnings():
                out = _to_python(wrapped(*args, **kwargs))
            warned = out.get("warnings")
            for message in [] if warned is None else np.atleast_1d(warned).tolist():
                warnings.warn(RWarning(f"R warning: {message}"), stacklevel=2)
            said = out.get("messages")
            for message in [] if said is None else np.atleast_1d(said).tolist():
                warnings.warn(RWarning(f"R message: {message}"), stacklevel=2)
            if not bool(np.asarray(out["ok"]).ravel()[0]):
                raise RError(str(np.asarray(out["message"]).ravel()[0]))
            return out.get("value")

        return call

    def __call__(self, code: str, *args: Any, **kwargs: Any) -> Any:
        """Compile ``code`` (an R function) and call it once; see :meth:`function`."""
        return self.function(code)(*args, **kwargs)


_SESSIONS: dict[bool, RSession] = {}


def get_session(require_fda: bool = True) -> RSession:
    """The process's R session, loaded on first use.

    Parameters
    ----------
    require_fda : bool, default True
        Also require (and attach) R's fda package. ``False`` gives base R only,
        which is what CI machines have.

    Returns
    -------
    RSession

    Raises
    ------
    RUnavailable
        rpy2 is missing, cannot start R, or (``require_fda=True``) fda is not
        installed in R. The message says what to install.
    """
    with _R_LOCK:
        if require_fda not in _SESSIONS:
            if not require_fda and True in _SESSIONS:
                _SESSIONS[False] = _SESSIONS[True]
            else:
                _SESSIONS[require_fda] = RSession(require_fda=require_fda)
        return _SESSIONS[require_fda]


def r_status(require_fda: bool = True) -> tuple[bool, str]:
    """Whether R (and fda) load here, and a one-line reason when they do not.

    Examples
    --------
    >>> ok, reason = r_status(require_fda=False)
    >>> isinstance(ok, bool) and isinstance(reason, str)
    True
    """
    try:
        session = get_session(require_fda=require_fda)
    except RUnavailable as exc:
        return False, str(exc)
    v = session.versions
    return True, f"R {v.r}, fda {v.fda}, rpy2 {v.rpy2}"


T = TypeVar("T")


def noting_r_warnings(fun: Callable[..., T], *args: object, reissue: bool = True) -> tuple[T, list[str]]:
    """``fun(*args)`` and the distinct messages of the :class:`RWarning` it raised, sorted.

    Parameters
    ----------
    fun : callable
        An R-side function (its R warnings arrive as :class:`RWarning`).
    reissue : bool, default True
        Warn every caught warning again, so that noting them for a report does
        not swallow them (``parity``); ``False`` keeps them only in the list
        (:func:`crosscheck.compare` reports them in its ``r_warnings``).

    Examples
    --------
    >>> def r_side():
    ...     warnings.warn(RWarning("R warning: Failure to converge."), stacklevel=1)
    ...     return 1
    >>> noting_r_warnings(r_side, reissue=False)
    (1, ['R warning: Failure to converge.'])
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RWarning)
        value = fun(*args)
    if reissue:
        for w in caught:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return value, sorted({str(w.message) for w in caught if issubclass(w.category, RWarning)})
