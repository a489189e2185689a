"""Simulated recordings written as C3D files with a manifest, as a lab would hand them over."""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable
from pathlib import Path

from mocapfda.io import Recording, write_c3d

__all__ = ["write_recordings"]


def write_recordings(
    out: str | os.PathLike[str],
    entries: Iterable[tuple[Recording, str, str, str]],
    *,
    statics: dict[str, Recording] | None = None,
    units: str = "mm",
) -> Path:
    """Write recordings as ``<subject>/<session>/<trial>.c3d`` and a ``manifest.csv`` for ``mocapfda curves``.

    Parameters
    ----------
    out : path
        Folder (created).
    entries : iterable of (Recording, subject, session, trial)
    statics : dict subject -> Recording, optional
        Static standing trials, written as ``<subject>/static.c3d`` and named
        in the manifest's ``static`` column.
    units : {"mm", "m"}
        Units stored in the files.

    Returns
    -------
    Path
        The manifest.  C3D stores float32: markers come back to about 6e-8 of
        their value (0.1 micrometre at 1 m).
    """
    from mocapfda.io._outputs import atomic_write_text, make_dirs  # outputs renamed together inside a command

    root = make_dirs(out)
    static_paths: dict[str, str] = {}
    for subject, rec in (statics or {}).items():
        p = root / subject / "static.c3d"
        make_dirs(p.parent)
        write_c3d(p, rec.markers, rec.rate, units=units)
        static_paths[subject] = p.relative_to(root).as_posix()
    rows = []
    for rec, subject, session, trial in entries:
        p = root / subject / session / f"{trial}.c3d"
        make_dirs(p.parent)
        write_c3d(p, rec.markers, rec.rate, units=units, events=rec.events, first_frame=rec.first_frame)
        rows.append([p.relative_to(root).as_posix(), subject, session, trial, static_paths.get(subject, "")])
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["file", "subject", "session", "trial", "static"])
    w.writerows(rows)
    manifest = root / "manifest.csv"
    atomic_write_text(manifest, buf.getvalue())
    return manifest
