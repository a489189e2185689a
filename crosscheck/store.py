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
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crosscheck.cases import BASIS_CASES, FIT_CASES, BasisCase, CaseInputs, FitCase

__all__ = ["DEFAULT_DIR", "Fixtures", "RecordedCase", "load_fixtures", "save_fixtures"]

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


def save_fixtures(
    directory: str | Path,
    versions: dict[str, str | None],
    recorded: list[tuple[FitCase | BasisCase, CaseInputs | None, dict[str, np.ndarray]]],
) -> Path:
    """Write ``index.json`` and one ``.npz`` per case; returns the index path."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    index: dict[str, object] = {
        "format": _FORMAT,
        **versions,
        "recorded": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "cases": {},
    }
    for case, inputs, r_outputs in recorded:
        arrays = {f"r_{k}": np.asarray(v, dtype=float) for k, v in r_outputs.items()}
        entry: dict[str, object] = {
            "file": f"{case.name}.npz",
            "settings": case.settings(),
        }
        if inputs is not None:
            arrays["in_argvals"] = np.asarray(inputs.argvals, float)
            arrays["in_y"] = np.asarray(inputs.y, float)
            entry.update(
                seed=inputs.seed,
                rangeval=list(inputs.rangeval),
                variables=list(inputs.variables),
            )
        np.savez_compressed(out / f"{case.name}.npz", **arrays)
        index["cases"][case.name] = entry  # type: ignore[index]
    path = out / _INDEX
    path.write_text(json.dumps(index, indent=1, sort_keys=True) + "\n")
    return path


def _json_roundtrip(settings: dict[str, object]) -> object:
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
    path = Path(directory) / _INDEX
    if not path.is_file():
        raise FileNotFoundError(
            f"no fixtures index at {path}; record one with `python -m crosscheck record --out {directory}` "
            "on a machine with R and fda"
        )
    index = json.loads(path.read_text())
    definitions = {c.name: c for c in (cases if cases is not None else FIT_CASES + BASIS_CASES)}
    loaded: dict[str, RecordedCase] = {}
    for name, entry in index["cases"].items():
        if name not in definitions:
            continue
        case = definitions[name]
        if _json_roundtrip(entry["settings"]) != _json_roundtrip(case.settings()):
            raise ValueError(
                f"fixture {name!r} was recorded with settings {entry['settings']} but the case is now "
                f"{case.settings()}; re-record with `python -m crosscheck record --out {directory}`"
            )
        with np.load(Path(directory) / entry["file"]) as data:
            arrays = {k: data[k] for k in data.files}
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
    versions = {k: index.get(k) for k in ("r_version", "fda_version", "rpy2_version")}
    return Fixtures(versions=versions, recorded=str(index.get("recorded")), cases=loaded)
