"""Reading untrusted files in a child process, so a crashing reader costs one file, not the run."""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from typing import Any

from mocapfda.io._recording import Recording

__all__ = ["IsolatedReader", "ReaderStartError"]

_GUARD_HINT = (
    "The likely cause: a script that runs mocapfda (mocapfda.cli.main, IsolatedReader) at its top level "
    'without the `if __name__ == "__main__":` guard; the reader\'s child process imports the script again and '
    "fails there, as with multiprocessing. Put the script's code under that guard (or run the mocapfda command). "
    "This is not a fault of the files"
)


class ReaderStartError(RuntimeError):
    """The reader's child process could not start: a problem of the run, not of any file; the run stops."""


def _serve(conn: Any) -> None:  # pragma: no cover - runs in the child
    try:
        from mocapfda.io import read_recording
    except Exception as exc:  # noqa: BLE001 - the parent reports it as a failed start
        conn.send(("start-error", f"{type(exc).__name__}: {exc}"))
        return
    conn.send(("ready", os.getpid()))  # the parent waits for this before sending any file
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        path, options = msg
        try:
            conn.send(("ok", read_recording(path, **options)))
        except Exception as exc:  # noqa: BLE001 - every failure goes back as one message
            text = str(exc) if isinstance(exc, (ValueError, TypeError, OSError)) else f"{type(exc).__name__}: {exc}"
            conn.send(("error", text))


class IsolatedReader:
    """:func:`mocapfda.io.read_recording` in a long-lived child process.

    ezc3d 1.7.2 can crash the interpreter (a segmentation fault) or loop for
    minutes on some corrupted C3D files that pass every check made before it
    reads them (a byte-flip campaign on a real file hit both).  Reading in a
    child process turns either into a ``ValueError`` naming the file: a crash
    ends the child, which is started again for the next file; a read that
    takes longer than ``timeout_s`` kills it.  The child starts once (with
    ``forkserver`` where available) and serves every file, so the cost is the
    transfer of the arrays.

    The child says it is ready before any file is sent. If it never does (it
    died while starting, typically because the calling script lacks the
    ``if __name__ == "__main__":`` guard and the child re-imports it), the
    call raises :class:`ReaderStartError`, which names that cause: no file is
    reported as corrupted, and the commands stop the run there rather than
    read in-process, which would drop the crash isolation without a word.

    Parameters
    ----------
    timeout_s : float
        Longest time one file may take to read.
    start_timeout_s : float
        Longest wait for the child's ready message (it imports numpy and ezc3d).

    Examples
    --------
    >>> with IsolatedReader() as read:                                  # doctest: +SKIP
    ...     rec = read("tests/data/real/treadmill_events.c3d")
    """

    def __init__(self, timeout_s: float = 120.0, start_timeout_s: float = 120.0) -> None:
        self.timeout_s = float(timeout_s)
        self.start_timeout_s = float(start_timeout_s)
        methods = mp.get_all_start_methods()
        self._ctx: Any = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
        self._proc: Any = None
        self._conn: Any = None

    def _start(self) -> None:
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(target=_serve, args=(child,), daemon=True, name="mocapfda-reader")
        try:
            proc.start()
        except (RuntimeError, OSError, EOFError) as exc:  # e.g. multiprocessing's "bootstrapping phase" error
            parent.close()
            child.close()
            raise ReaderStartError(
                f"the file reader's child process could not start ({type(exc).__name__}: "
                f"{' '.join(str(exc).split())[:160]}). {_GUARD_HINT}"
            ) from None
        child.close()
        self._proc, self._conn = proc, parent
        msg: Any = None
        ended = False
        deadline = time.monotonic() + self.start_timeout_s
        try:
            while time.monotonic() < deadline:
                if parent.poll(0.1):
                    msg = parent.recv()
                    break
                if not proc.is_alive():
                    ended = True
                    break
        except (EOFError, OSError):  # the child's end closed: it is ending
            ended = True
        if isinstance(msg, tuple) and msg and msg[0] == "ready":
            return
        if isinstance(msg, tuple) and msg and msg[0] == "start-error":
            why = f"it failed while importing mocapfda.io: {msg[1]}"
        elif ended:
            proc.join(timeout=5)
            why = f"it ended before reporting ready, exit code {proc.exitcode}"
        else:
            why = f"it did not report ready within {self.start_timeout_s:g} s"
        self._stop(kill=True)
        raise ReaderStartError(f"the file reader's child process could not start ({why}). {_GUARD_HINT}")

    def _stop(self, kill: bool = False) -> None:
        if self._proc is None:
            return
        try:
            if kill:
                self._proc.kill()
            else:
                self._conn.send(None)
        except (OSError, ValueError):
            pass
        self._proc.join(timeout=5)
        if self._proc.is_alive():
            self._proc.kill()
            self._proc.join(timeout=5)
        self._conn.close()
        self._proc = self._conn = None

    def __call__(self, path: str | os.PathLike[str], **options: Any) -> Recording:
        """Read one file; raises ValueError naming it on any failure, including a crash of the reader.

        Raises :class:`ReaderStartError` (not about the file) if the reader's
        child process cannot start.
        """
        if self._proc is None or not self._proc.is_alive():
            self._start()
        try:
            self._conn.send((str(path), options))
            if not self._conn.poll(self.timeout_s):
                self._stop(kill=True)
                raise ValueError(f"{path}: reading took longer than {self.timeout_s:g} s (a corrupted file?); skipped")
            status, payload = self._conn.recv()
        except (EOFError, OSError, BrokenPipeError):
            code = self._proc.exitcode if self._proc is not None else None
            self._stop(kill=True)
            raise ValueError(
                f"{path}: the file reader crashed on this file (exit code {code}); the file is corrupted "
                "(copy it again from the source)"
            ) from None
        if status == "ok":
            return payload  # type: ignore[no-any-return]
        raise ValueError(payload if str(path) in payload else f"{path}: {payload}")

    def close(self) -> None:
        """Stop the child process."""
        self._stop()

    def __enter__(self) -> IsolatedReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
