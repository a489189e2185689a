"""A command's outputs, renamed into place together when it ends (issue 28).

The writers of outputs (:func:`atomic_write_text`, :func:`atomic_savefig`,
:func:`mocapfda.sessions.write_curves`, :func:`mocapfda.io.write_c3d`, the
simulations' C3D folders) all end in :func:`replace_when_done`. Outside a
command that renames at once; inside one run by :func:`mocapfda.cli.main`
(which opens a :func:`run` around it), the renames wait for the command to
finish, so a Ctrl-C halfway leaves every output as it was. It lives in the
library (``mocapfda.io``) because library writers call it, and nothing below
the commands may import them.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["atomic_savefig", "atomic_write_text", "make_dirs", "replace_when_done"]


class _Outputs:
    """The files one command writes, kept under temporary names and renamed into place together at its end.

    Each writer still writes to a temporary name beside its target (never a
    half-written file), but inside :func:`mocapfda.cli.main` the rename waits for the
    command to finish: a Ctrl-C (or a crash) halfway leaves every output as it
    was before the run, and a rerun without ``--overwrite`` is not refused
    over results no run finished. The renames at the end run with SIGINT
    held back, so they happen all or (before the first) none.
    """

    def __init__(self) -> None:
        self.staged: dict[Path, Path] = {}  # final -> temporary
        self.made: list[Path] = []

    def add(self, tmp: Path, final: Path) -> None:
        earlier = self.staged.pop(final, None)
        if earlier is not None and earlier != tmp:
            earlier.unlink(missing_ok=True)  # the same output written twice: the last one counts
        self.staged[final] = tmp

    def commit(self) -> None:
        import shutil
        import signal

        hold = hasattr(signal, "pthread_sigmask")
        if hold:
            old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            for final, tmp in self.staged.items():
                if final.is_dir() and not tmp.is_dir():
                    shutil.rmtree(final)  # a dataset folder of an earlier --scheduler run, replaced by a file
                os.replace(tmp, final)
            self.staged.clear()
        finally:
            if hold:
                signal.pthread_sigmask(signal.SIG_SETMASK, old)

    def discard(self) -> None:
        for tmp in self.staged.values():
            tmp.unlink(missing_ok=True)
        self.staged.clear()
        for folder in sorted(set(self.made), key=lambda q: len(q.parts), reverse=True):
            try:
                folder.rmdir()  # only when empty: an interrupted run leaves no folder it made
            except OSError:
                pass


_RUN: _Outputs | None = None


def start() -> _Outputs:
    """Begin a command's outputs (called by :func:`mocapfda.cli.main`)."""
    global _RUN
    _RUN = _Outputs()
    return _RUN


def stop() -> None:
    """End it: writers rename at once again."""
    global _RUN
    _RUN = None


def made(folders: list[Path]) -> None:
    """Folders a command created: removed again (when empty) if it is interrupted."""
    if _RUN is not None:
        _RUN.made.extend(folders)


def make_dirs(path: str | os.PathLike[str]) -> Path:
    """``mkdir -p``, remembered by the running command (see :func:`made`)."""
    p = Path(path)
    new = [a for a in (p, *p.parents) if not a.exists()]
    p.mkdir(parents=True, exist_ok=True)
    made(new)
    return p


def replace_when_done(tmp: str | Path, final: str | Path) -> Path:
    """``os.replace(tmp, final)``, or, inside a command run by :func:`mocapfda.cli.main`, when the command ends.

    The one rename every writer of outputs goes through (:func:`atomic_write_text`,
    :func:`atomic_savefig`, :func:`mocapfda.sessions.write_curves`,
    :func:`mocapfda.io.write_c3d`), so a command's outputs appear together or not at all.
    """
    tmp, final = Path(tmp), Path(final)
    if _RUN is None:
        os.replace(tmp, final)
    else:
        _RUN.add(tmp, final)
    return final


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to a temporary name beside ``path``, then rename: never a half-written file."""
    p = Path(path)
    tmp = p.with_name(f".{p.name}.part{os.getpid()}")
    try:
        tmp.write_text(text, encoding="utf-8")
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return replace_when_done(tmp, p)


def atomic_savefig(fig: object, path: str | Path, **kwargs: object) -> Path:
    """``fig.savefig`` to a temporary name, then rename."""
    p = Path(path)
    tmp = p.with_name(f".{p.stem}.part{os.getpid()}{p.suffix}")
    try:
        fig.savefig(tmp, **kwargs)  # type: ignore[attr-defined]
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return replace_when_done(tmp, p)
