"""Recorded R outputs: one compressed ``.npz`` per case plus ``index.json``.

Layout of a fixtures directory::

    index.json           R, fda and rpy2 versions, date, and per case: its
                         settings, seed, variables and file name
    <case>.npz           ``in_argvals``, ``in_y`` (fit cases), ``r_<quantity>``

They are data the harness produced with R (``python -m crosscheck record``),
not R code. :func:`load_fixtures` checks that each recorded case's settings
still equal the case definition in :mod:`crosscheck.cases`, so a changed case
asks to be re-recorded instead of being compared with stale numbers.

Examples
--------
>>> import tempfile, numpy as np
>>> from crosscheck.cases import BASIS_CASES
>>> d = tempfile.mkdtemp()
>>> _ = save_fixtures(d, {"r_version": "4.2.2", "fda_version": "6.3.0", "rpy2_version": "3.5.17"},
...               [(BASIS_CASES[0], None, {"gram_inprod": np.eye(2)})])
>>> fx = load_fixtures(d)
>>> fx.versions["fda_version"], fx.cases["basis_fourier19"].r_outputs["gram_inprod"].shape
('6.3.0', (2, 2))
"""

from __future__ import annotations

import datetime as _dt
import json
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from crosscheck.cases import BASIS_CASES, FIT_CASES, BasisCase, CaseInputs, FitCase

__all__ = [
    "DEFAULT_DIR",
    "Fixtures",
    "RecordedCase",
    "load_fixtures",
    "read_index",
    "save_fixtures",
    "versions_of",
    "write_index",
]

DEFAULT_DIR = Path(__file__).resolve().parent / "fixtures"
_INDEX = "index.json"
_FORMAT = 1


@dataclass(frozen=True)
class RecordedCase:
    """One case as recorded: its definition, inputs (fit cases) and R's outputs."""

    case: FitCase | BasisCase
    inputs: CaseInputs | None
    r_outputs: dict[str, np.ndarray]


@dataclass(frozen=True)
class Fixtures:
    """All recorded cases plus the versions and date of the recording."""

    versions: dict[str, str]
    recorded: str
    cases: dict[str, RecordedCase]


class _Recordable(Protocol):
    name: str

    def settings(self) -> dict[str, Any]: ...


def write_index(
    directory: str | Path,
    versions: Mapping[str, str | None],
    cases: Iterable[tuple[str, Mapping[str, Any], Mapping[str, object]]],
) -> Path:
    """Write one ``<name>.npz`` per case and ``index.json``; returns the index path.

    The one writer of every fixtures folder (fit and basis cases, ``smooth/``,
    ``fdops/``, ``registration/``).

    Parameters
    ----------
    directory : path
        Created if needed.
    versions : mapping
        R, fda and rpy2 versions of the recording.
    cases : iterable of (name, arrays, entry)
        A case's arrays (``in_*`` inputs, ``r_*`` R outputs) and what the index
        says of it besides its file (``settings``, a fit case's seed...).
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    index: dict[str, Any] = {
        "format": _FORMAT,
        **versions,
        "recorded": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "cases": {},
    }
    for name, arrays, entry in cases:
        np.savez_compressed(out / f"{name}.npz", **arrays)
        index["cases"][name] = {"file": f"{name}.npz", **entry}
    path = out / _INDEX
    path.write_text(json.dumps(index, indent=1, sort_keys=True) + "\n")
    return path


def read_index(
    directory: str | Path, definitions: Iterable[_Recordable], what: str
) -> tuple[dict[str, Any], dict[str, tuple[Any, dict[str, Any], dict[str, np.ndarray]]]]:
    """``index.json`` and, per recorded case among ``definitions``, (case, its index entry, its arrays).

    Recorded cases not among ``definitions`` are ignored.

    Raises
    ------
    FileNotFoundError
        No ``index.json`` there (the message names ``what`` and how to record it).
    ValueError
        A recorded case's settings differ from its current definition (re-record it).
    """
    path = Path(directory) / _INDEX
    if not path.is_file():
        raise FileNotFoundError(
            f"no {what} at {path}; record them with `python -m crosscheck record` on a machine with R and fda"
        )
    index = json.loads(path.read_text())
    by_name = {c.name: c for c in definitions}
    loaded = {}
    for name, entry in index["cases"].items():
        case = by_name.get(name)
        if case is None:
            continue
        if _json_roundtrip(entry["settings"]) != _json_roundtrip(case.settings()):
            raise ValueError(
                f"fixture {name!r} ({what}) was recorded with settings "
                f"{entry['settings']} but the case is now {case.settings()}; re-record with "
                "`python -m crosscheck record`"
            )
        with np.load(Path(directory) / entry["file"]) as data:
            loaded[name] = (case, entry, {k: data[k] for k in data.files})
    return index, loaded


def versions_of(index: Mapping[str, Any]) -> dict[str, str | None]:
    """The R, fda and rpy2 versions an index was recorded with."""
    return {k: index.get(k) for k in ("r_version", "fda_version", "rpy2_version")}


def save_fixtures(
    directory: str | Path,
    versions: dict[str, str | None],
    recorded: list[tuple[FitCase | BasisCase, CaseInputs | None, dict[str, np.ndarray]]],
) -> Path:
    """Write the fit and basis cases' ``index.json`` and one ``.npz`` per case; returns the index path."""

    def entries() -> Iterator[tuple[str, dict[str, np.ndarray], dict[str, object]]]:
        for case, inputs, r_outputs in recorded:
            arrays = {f"r_{k}": np.asarray(v, dtype=float) for k, v in r_outputs.items()}
            entry: dict[str, object] = {"settings": case.settings()}
            if inputs is not None:
                arrays["in_argvals"] = np.asarray(inputs.argvals, float)
                arrays["in_y"] = np.asarray(inputs.y, float)
                entry.update(seed=inputs.seed, rangeval=list(inputs.rangeval), variables=list(inputs.variables))
            yield case.name, arrays, entry

    return write_index(directory, versions, entries())


def _json_roundtrip(settings: object) -> object:
    # tuples become lists in json; compare like with like
    return json.loads(json.dumps(settings, sort_keys=True))


def load_fixtures(
    directory: str | Path = DEFAULT_DIR,
    cases: tuple[FitCase | BasisCase, ...] | None = None,
) -> Fixtures:
    """Read recorded cases.

    Parameters
    ----------
    directory : path
        Defaults to the fixtures committed with the project.
    cases : tuple of cases, optional
        The definitions to match; defaults to :data:`crosscheck.cases.FIT_CASES`
        and :data:`~crosscheck.cases.BASIS_CASES`. Recorded cases not among them
        are ignored.

    Raises
    ------
    FileNotFoundError
        No ``index.json`` there.
    ValueError
        A recorded case's settings differ from its current definition.
    """
    definitions = cases if cases is not None else FIT_CASES + BASIS_CASES
    index, recorded = read_index(directory, definitions, "fixtures")
    loaded: dict[str, RecordedCase] = {}
    for name, (case, entry, arrays) in recorded.items():
        r_outputs = {k[2:]: v for k, v in arrays.items() if k.startswith("r_")}
        inputs = None
        if "in_y" in arrays:
            inputs = CaseInputs(
                argvals=arrays["in_argvals"],
                y=arrays["in_y"],
                rangeval=(float(entry["rangeval"][0]), float(entry["rangeval"][1])),
                seed=int(entry["seed"]),
                variables=tuple(entry["variables"]),
            )
        loaded[name] = RecordedCase(case=case, inputs=inputs, r_outputs=r_outputs)
    return Fixtures(versions=versions_of(index), recorded=str(index.get("recorded")), cases=loaded)
