"""Reading untrusted files in a child process, so a crashing reader costs one file, not the run."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from mocapfda.io._recording import Recording

__all__ = ["IsolatedReader", "ReaderStartError"]

# The child is a fresh interpreter running this, not a multiprocessing child: multiprocessing's spawn and
# forkserver import the caller's __main__ again in the child, which runs a script's top-level code a
# second time (writing its files again, calling mocapfda again) when it lacks the __main__ guard.
# `del sys.path[0]`: -c puts the current folder first, where another mocapfda (a clone) would win over
# the caller's; the caller's own folder comes through PYTHONPATH when it is not a site folder.
_CHILD = (
    "import sys; del sys.path[0]; "
    "from mocapfda.io._isolated import _child_main; _child_main(int(sys.argv[1]), int(sys.argv[2]))"
)


def _default_paths() -> set[str]:
    """The site-packages folders a fresh interpreter puts on its path without being told."""
    import site

    paths = list(site.getsitepackages()) + [site.getusersitepackages()]
    return {str(Path(p).resolve()) for p in paths}


class ReaderStartError(RuntimeError):
    """The reader's child process could not start: a problem of the run, not of any file; the run stops."""


class _Duplex:
    """Two one-way pipes as one connection: pickled messages, ``poll`` with a timeout."""

    def __init__(self, read_fd: int, write_fd: int) -> None:
        self._in = Connection(read_fd, writable=False)
        self._out = Connection(write_fd, readable=False)

    def send(self, obj: Any) -> None:
        self._out.send(obj)

    def recv(self) -> Any:
        return self._in.recv()

    def poll(self, timeout: float) -> bool:
        return self._in.poll(timeout)

    def close(self) -> None:
        for c in (self._in, self._out):
            try:
                c.close()
            except OSError:  # pragma: no cover - already closed
                pass


def _child_main(read_fd: int, write_fd: int) -> None:  # pragma: no cover - runs in the child
    import signal

    # Ctrl-C is the parent's to handle: it stops the child itself, with no second traceback from here
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _serve(_Duplex(read_fd, write_fd))


class _SpawnedChild:  # pragma: no cover - Windows only, where a child cannot be handed file descriptors
    """A ``multiprocessing`` spawn child behind the part of ``subprocess.Popen``'s interface used here."""

    def __init__(self) -> None:
        import multiprocessing as mp

        ctx = mp.get_context("spawn")
        parent, child = ctx.Pipe()
        self._proc = ctx.Process(target=_serve, args=(child,), daemon=True, name="mocapfda-reader")
        self._proc.start()
        child.close()
        self.conn = parent

    def poll(self) -> int | None:
        return None if self._proc.is_alive() else self._proc.exitcode

    def wait(self, timeout: float | None = None) -> int | None:
        self._proc.join(timeout)
        if self._proc.is_alive():
            raise subprocess.TimeoutExpired("mocapfda-reader", timeout or 0.0)
        return self._proc.exitcode

    def kill(self) -> None:
        self._proc.kill()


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
            import warnings

            with warnings.catch_warnings(record=True) as caught:  # sent back: the parent warns them again
                warnings.simplefilter("always")
                rec = read_recording(path, **options)
            conn.send(("ok", (rec, [(w.category.__name__, str(w.message)) for w in caught])))
        except Exception as exc:  # noqa: BLE001 - every failure goes back as one message
            text = str(exc) if isinstance(exc, (ValueError, TypeError, OSError)) else f"{type(exc).__name__}: {exc}"
            conn.send(("error", text))


def _needs_no_child(path: str | os.PathLike[str]) -> bool:
    """A C3D file that :func:`mocapfda.io.read_c3d` reads with numpy, never with ezc3d (Intel order, float data).

    The child process exists for ezc3d's crashes and endless loops; the numpy
    reader has neither (every count and offset it uses is checked against the
    file first, its loops are bounded), so these files are read here, with no
    process hop and no pickling of the recording.  The header walk here is
    pure Python on at most the parameter section; any doubt (not a C3D, not
    readable, a damaged header) leaves the file to the child as before.
    """
    p = Path(path)
    if p.suffix.lower() != ".c3d":
        return False
    from mocapfda.io._c3d import _check_header

    try:
        layout = _check_header(p)
    except (OSError, ValueError, IndexError):
        return False  # the child reads it and says what is wrong, as for any file
    return layout is not None and layout.scale < 0


class IsolatedReader:
    """:func:`mocapfda.io.read_recording` in a long-lived child process.

    ezc3d 1.7.2 can crash the interpreter (a segmentation fault) or loop for
    minutes on some corrupted C3D files that pass every check made before it
    reads them (a byte-flip campaign on a real file hit both).  Reading in a
    child process turns either into a ``ValueError`` naming the file: a crash
    ends the child, which is started again for the next file; a read that
    takes longer than ``timeout_s`` kills it.  The child starts once and
    serves every file, so the cost is the transfer of the arrays.  Float C3D
    files in Intel byte order (most exports), which :func:`~mocapfda.io.read_c3d`
    reads with numpy and not with ezc3d, are read in this process: nothing
    there can crash or loop, and no child is started for them.

    The child is a fresh interpreter (``sys.executable``, the parent's
    ``mocapfda`` first on its path) talking over two pipes, not a
    ``multiprocessing`` child: those import the calling script again, so a
    script without the ``if __name__ == "__main__":`` guard would run twice.
    Here no guard is needed.  The child says it is ready before any file is
    sent; if it never does, the call raises :class:`ReaderStartError`, which
    says so: no file is reported as corrupted, and the commands stop the run
    there rather than read in-process, which would drop the crash isolation
    without a word.  On Windows, where file descriptors cannot be handed
    to a child, it falls back to a ``multiprocessing`` spawn child (there
    the calling script needs the guard).

    Parameters
    ----------
    timeout_s : float
        Longest time one file may take to read.
    start_timeout_s : float
        Longest wait for the child's ready message (it imports numpy and ezc3d).

    Examples
    --------
    >>> with IsolatedReader() as read:
    ...     rec = read("tests/data/real/treadmill_events.c3d")
    >>> rec.rate
    100.0
    """

    def __init__(self, timeout_s: float = 120.0, start_timeout_s: float = 120.0) -> None:
        self.timeout_s = float(timeout_s)
        self.start_timeout_s = float(start_timeout_s)
        self._proc: Any = None  # subprocess.Popen, or _SpawnedChild on Windows
        self._conn: Any = None

    def _start(self) -> None:
        if os.name == "nt":  # pragma: no cover - no pass_fds on Windows: a multiprocessing child there
            try:
                spawned = _SpawnedChild()
            except (RuntimeError, OSError) as exc:
                raise ReaderStartError(
                    f"the file reader's child process could not start ({exc}); on Windows, a script that runs "
                    'mocapfda must keep its code under `if __name__ == "__main__":`. This is not a fault of the files'
                ) from None
            self._wait_ready(spawned, spawned.conn)
            return
        to_child_r, to_child_w = os.pipe()
        from_child_r, from_child_w = os.pipe()
        env = dict(os.environ)
        here = str(Path(__file__).resolve().parents[2])  # the folder holding this mocapfda package
        if here not in _default_paths():
            # a source checkout or a path the caller added: the child must import this same mocapfda
            # (a site-packages folder is on its path anyway, and must not go ahead of the standard library)
            env["PYTHONPATH"] = os.pathsep.join(p for p in (here, env.get("PYTHONPATH", "")) if p)
        try:
            proc = subprocess.Popen(
                [sys.executable, "-c", _CHILD, str(to_child_r), str(from_child_w)],
                pass_fds=(to_child_r, from_child_w),
                stdin=subprocess.DEVNULL,
                env=env,
            )
        except OSError as exc:
            for fd in (to_child_r, to_child_w, from_child_r, from_child_w):
                os.close(fd)
            raise ReaderStartError(
                f"the file reader's child process could not start ({exc.strerror or exc}; {sys.executable}). "
                "This is not a fault of the files"
            ) from None
        os.close(to_child_r)  # the child's ends: only the child holds them now, so its exit shows as EOF
        os.close(from_child_w)
        self._wait_ready(proc, _Duplex(from_child_r, to_child_w))

    def _wait_ready(self, proc: Any, conn: Any) -> None:
        """Keep the started child and wait for its ready message; ReaderStartError if it does not come."""
        self._proc, self._conn = proc, conn
        msg: Any = None
        ended = False
        deadline = time.monotonic() + self.start_timeout_s
        try:
            while time.monotonic() < deadline:
                if conn.poll(0.1):
                    msg = conn.recv()
                    break
                if proc.poll() is not None:
                    ended = True
                    break
        except (EOFError, OSError):  # the child's end closed: it is ending
            ended = True
        if isinstance(msg, tuple) and msg and msg[0] == "ready":
            return
        if isinstance(msg, tuple) and msg and msg[0] == "start-error":
            why = f"it failed while importing mocapfda.io: {msg[1]}"
        elif ended:
            try:
                code = proc.wait(timeout=5)
            except subprocess.TimeoutExpired:  # pragma: no cover - the pipe closed but the process lingers
                code = None
            why = f"it ended before reporting ready, exit code {code}"
        else:
            why = f"it did not report ready within {self.start_timeout_s:g} s"
        self._stop(kill=True)
        raise ReaderStartError(
            f"the file reader's child process could not start ({why}; {sys.executable} -c 'import mocapfda.io' "
            "must work in this environment). This is not a fault of the files"
        )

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
        try:
            self._proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait(timeout=5)
        self._conn.close()
        self._proc = self._conn = None

    def __call__(self, path: str | os.PathLike[str], **options: Any) -> Recording:
        """Read one file; raises ValueError naming it on any failure, including a crash of the reader.

        Raises :class:`ReaderStartError` (not about the file) if the reader's
        child process cannot start.
        """
        if _needs_no_child(path):
            from mocapfda.io import read_recording

            return read_recording(path, **options)
        if self._proc is None or self._proc.poll() is not None:
            if self._proc is not None:  # ended after an earlier file: release its pipes first
                self._stop(kill=True)
            self._start()
        try:
            self._conn.send((str(path), options))
            if not self._conn.poll(self.timeout_s):
                self._stop(kill=True)
                raise ValueError(f"{path}: reading took longer than {self.timeout_s:g} s (a corrupted file?); skipped")
            status, payload = self._conn.recv()
        except KeyboardInterrupt:
            self._stop(kill=True)  # the child ignores SIGINT and may be mid-file: stop it now, not in 5 s
            raise
        except (EOFError, OSError, BrokenPipeError):
            code = None
            if self._proc is not None:
                try:
                    code = self._proc.wait(timeout=5)
                except subprocess.TimeoutExpired:  # pragma: no cover - its pipe closed, the process lingers
                    pass
            self._stop(kill=True)
            raise ValueError(
                f"{path}: the file reader crashed on this file (exit code {code}); the file is corrupted "
                "(copy it again from the source)"
            ) from None
        if status == "ok":
            rec, said = payload
            if said:
                import warnings

                from mocapfda.io import _recording

                for name, text in said:  # the child's warnings (an ImplausibleMotionWarning), in this process
                    category = getattr(_recording, name, UserWarning)
                    warnings.warn(text, category if isinstance(category, type) else UserWarning, stacklevel=2)
            return rec  # type: ignore[no-any-return]
        raise ValueError(payload if str(path) in payload else f"{path}: {payload}")

    def close(self) -> None:
        """Stop the child process."""
        self._stop()

    def __enter__(self) -> IsolatedReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
