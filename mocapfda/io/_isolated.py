"""Reading untrusted files in a child process, so a crashing reader costs one file, not the run."""

from __future__ import annotations

import multiprocessing as mp
import os
from typing import Any

from mocapfda.io._recording import Recording

__all__ = ["IsolatedReader"]


def _serve(conn: Any) -> None:  # pragma: no cover - runs in the child
    from mocapfda.io import read_recording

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

    Examples
    --------
    >>> with IsolatedReader() as read:                                  # doctest: +SKIP
    ...     rec = read("tests/data/real/treadmill_events.c3d")
    """

    def __init__(self, timeout_s: float = 120.0) -> None:
        self.timeout_s = float(timeout_s)
        methods = mp.get_all_start_methods()
        self._ctx: Any = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
        self._proc: Any = None
        self._conn: Any = None

    def _start(self) -> None:
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(target=_serve, args=(child,), daemon=True, name="mocapfda-reader")
        proc.start()
        child.close()
        self._proc, self._conn = proc, parent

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
        """Read one file; raises ValueError naming it on any failure, including a crash of the reader."""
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
