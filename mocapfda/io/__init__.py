"""Reading motion-capture files: C3D (ezc3d), OpenSim TRC and wide CSV tables, as one :class:`Recording`.

:func:`read_recording` picks the reader from the file name's extension.
"""

from __future__ import annotations

import os
from pathlib import Path

from mocapfda.io._c3d import C3DError, read_c3d, write_c3d
from mocapfda.io._forceplates import (
    Contact,
    ForcePlate,
    ForcePlateWarning,
    assign_feet,
    plate_contacts,
    plate_wrench,
    read_force_plates,
)
from mocapfda.io._isolated import IsolatedReader, ReaderStartError
from mocapfda.io._recording import Event, GapReport, Recording, fill_gaps, to_lab_axes
from mocapfda.io._text import read_csv, read_trc, write_trc

__all__ = [
    "C3DError",
    "Contact",
    "Event",
    "ForcePlate",
    "ForcePlateWarning",
    "GapReport",
    "IsolatedReader",
    "ReaderStartError",
    "Recording",
    "assign_feet",
    "fill_gaps",
    "plate_contacts",
    "plate_wrench",
    "read_c3d",
    "read_csv",
    "read_force_plates",
    "read_recording",
    "read_trc",
    "to_lab_axes",
    "write_c3d",
    "write_trc",
]

READERS = {".c3d": "c3d", ".trc": "trc", ".csv": "csv", ".txt": "csv", ".tsv": "csv"}


def read_recording(path: str | os.PathLike[str], **csv_options: object) -> Recording:
    """Read a C3D, TRC or CSV file by its extension (``csv_options`` go to :func:`read_csv`)."""
    p = Path(path)
    kind = READERS.get(p.suffix.lower())
    if kind is None:
        raise ValueError(f"{p}: unknown file type {p.suffix!r}; expected one of {', '.join(READERS)}")
    if kind == "c3d":
        return read_c3d(p)
    if kind == "trc":
        return read_trc(p)
    return read_csv(p, **csv_options)  # type: ignore[arg-type]
