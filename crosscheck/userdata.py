"""Validate your own analysis against R fda: :func:`compare` on your curves.

The fixed cases of ``python -m crosscheck parity`` check mocapfda on the
project's simulations. This module does the same on *your* curves, basis and
lambdas: R fda (through :mod:`crosscheck.rbridge`) and mocapfda in both
``inprod`` modes run ``smooth.basis`` -> ``pca.fd`` -> the f-PCA filter's
reconstruction on exactly the same numbers, and a tidy report says, quantity
by quantity, how far they are apart, how far they may be, and why.

Input curves come three ways:

* an array in R's layout, points x curves (x variables), with ``argvals``;
* a scikit-fda ``FDataGrid`` (samples first; its grid is ``argvals``);
* the tidy curves table of ``mocapfda curves`` (columns ``subject, session,
  trial, cycle, joint, angle, pct, value``), with ``variables`` naming one or
  several ``"joint.angle"``; every combination of the other key columns is
  one curve, ``pct`` is ``argvals``.

One R code generator (:func:`r_analysis_code`) writes the R steps; the live
comparison runs it through rpy2 and :func:`crosscheck.export.export_r` puts
the very same text in a stand-alone script.

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0, 1, 21)
>>> y = np.sin(2 * np.pi * np.outer(t, np.arange(1, 5)))  # 21 points x 4 curves
>>> spec = prepare(t, y, "fourier:7", lambda_=1e-4, nharm=2)
>>> spec.y.shape, spec.variables, spec.basis.n_basis
((21, 4), ('y',), 7)
>>> print(r_analysis_code(spec).splitlines()[0])
basis <- create.fourier.basis(c(0.0, 1.0), 7, period = 1.0)
>>> prepare(t, y, "fourier:7", lambda_=-1)
Traceback (most recent call last):
...
ValueError: lambda_ must be a finite number >= 0 (R's fdPar lambda), got -1
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import numbers
import sys
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from skfda import FDataGrid
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, BSplineBasis, FourierBasis

from crosscheck.compare import compare_quantity, max_rel_diff, tolerance
from crosscheck.rbridge import RWarning, get_session

__all__ = [
    "QUANTITIES",
    "REPORT_COLUMNS",
    "ROUNDING_LEVEL",
    "Analysis",
    "Comparison",
    "add_arguments",
    "compare",
    "compare_details",
    "curves_from_table",
    "parse_basis",
    "prepare",
    "r_analysis_code",
    "read_curves",
    "run",
]

# What is compared, in report order. ``filtered_fpcafilter`` is
# mocapfda.FPCAFilter's output, compared with the same R reconstruction as
# ``filtered`` (mean when centred + scores x harmonics from pca.fd).
QUANTITIES: tuple[str, ...] = (
    "coefs",
    "df",
    "gcv",
    "values_on_grid",
    "pca_values",
    "varprop",
    "harmonics",
    "scores",
    "filtered",
    "filtered_fpcafilter",
)
REPORT_COLUMNS: tuple[str, ...] = (
    "quantity",
    "mode",
    "max_rel_diff",
    "tolerance",
    "passed",
    "explanation",
)
MODES: tuple[str, ...] = ("exact", "r")
# The key columns of `mocapfda curves`' tidy table; joint + angle name the variable.
_VALUE_COLUMNS = ("pct", "value")
_VARIABLE_COLUMNS = ("joint", "angle")


@dataclass(frozen=True)
class Analysis:
    """One analysis, checked and in R's layout: what both sides compute.

    Attributes
    ----------
    argvals : ndarray (n_points,)
    y : ndarray (n_points, n_curves) or (n_points, n_curves, n_vars)
    variables, curves : tuple of str
        Names of the variables and labels of the curves (replications).
    basis : skfda FourierBasis or BSplineBasis
    lfd : LinearDifferentialOperator or None
        Smoothing operator; ``None`` is R's default of ``fdPar(basis)``.
    lambda_ : float
    nharm : int
    centerfns : bool
    harm_basis : Basis or None
        Harmonic basis (``None``: the data basis, R's ``fdPar(fdobj)``).
    harm_lfd : LinearDifferentialOperator or None
    harm_lambda : float
    """

    argvals: np.ndarray
    y: np.ndarray
    variables: tuple[str, ...]
    curves: tuple[str, ...]
    basis: Basis
    lfd: LinearDifferentialOperator | None
    lambda_: float
    nharm: int
    centerfns: bool
    harm_basis: Basis | None = None
    harm_lfd: LinearDifferentialOperator | None = None
    harm_lambda: float = 0.0

    @property
    def nvar(self) -> int:
        """Number of variables."""
        return 1 if self.y.ndim == 2 else int(self.y.shape[2])

    @property
    def basis_kind(self) -> str:
        """``"fourier"`` or ``"bspline"``."""
        return "fourier" if isinstance(self.basis, FourierBasis) else "bspline"

    @property
    def filter_applies(self) -> bool:
        """FPCAFilter has no harmonic penalty and uses the data basis."""
        return self.harm_lambda == 0 and (self.harm_basis is None or self.harm_basis == self.basis)

    def settings(self) -> dict[str, Any]:
        """The analysis as plain data (for the json report)."""
        return {
            "basis": basis_label(self.basis),
            "lfd": _lfd_label(self.lfd),
            "lambda": self.lambda_,
            "nharm": self.nharm,
            "centerfns": self.centerfns,
            "harmfdpar": None
            if self.harm_basis is None and self.harm_lambda == 0
            else {
                "basis": basis_label(self.harm_basis or self.basis),
                "lfd": _lfd_label(self.harm_lfd),
                "lambda": self.harm_lambda,
            },
            "n_points": int(self.y.shape[0]),
            "n_curves": int(self.y.shape[1]),
            "variables": list(self.variables),
        }


# ----------------------------------------------------------------- inputs


def parse_basis(spec: str, rangeval: tuple[float, float]) -> Basis:
    """A basis from a spec ``"bspline:NBASIS[:NORDER]"`` or ``"fourier:NBASIS[:PERIOD]"``.

    Parameters
    ----------
    spec : str
        ``bspline:30:4`` is R's ``create.bspline.basis(rangeval, 30, 4)``
        (order 4 = cubic, the default); ``fourier:21`` is
        ``create.fourier.basis(rangeval, 21)`` (period = the range's width
        unless given).
    rangeval : (float, float)
        The domain (the range of ``argvals``).

    Returns
    -------
    skfda Basis

    Examples
    --------
    >>> parse_basis("bspline:30:4", (0, 100)).n_basis
    30
    >>> parse_basis("spline:30", (0, 1))
    Traceback (most recent call last):
    ...
    ValueError: basis spec 'spline:30': the kind must be 'bspline' or 'fourier' (e.g. bspline:30:4 or fourier:21)
    """
    from mocapfda.rfda import create_bspline_basis, create_fourier_basis

    if not isinstance(spec, str):
        raise TypeError(f"basis spec must be a string, got {type(spec).__name__}")
    parts = spec.strip().lower().split(":")
    hint = "(e.g. bspline:30:4 or fourier:21)"
    if parts[0] not in ("bspline", "fourier"):
        raise ValueError(f"basis spec {spec!r}: the kind must be 'bspline' or 'fourier' {hint}")
    if not 2 <= len(parts) <= 3:
        raise ValueError(
            f"basis spec {spec!r}: expected KIND:NBASIS[:{'NORDER' if parts[0] == 'bspline' else 'PERIOD'}] {hint}"
        )
    try:
        nbasis = int(parts[1])
    except ValueError:
        raise ValueError(f"basis spec {spec!r}: NBASIS must be an integer, got {parts[1]!r} {hint}") from None
    try:
        if parts[0] == "bspline":
            norder = int(parts[2]) if len(parts) == 3 else 4
            return create_bspline_basis(rangeval, nbasis, norder)
        period = float(parts[2]) if len(parts) == 3 else None
        return create_fourier_basis(rangeval, nbasis, period)
    except ValueError as exc:
        raise ValueError(f"basis spec {spec!r}: {exc}") from None


def curves_from_table(
    table: pd.DataFrame, variables: str | Sequence[str], level: str = "session"
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """Curves of the tidy ``mocapfda curves`` table in R's layout.

    Parameters
    ----------
    table : pandas.DataFrame
        The table of ``mocapfda curves`` / ``mocapfda filter`` (columns
        ``subject, session, trial, cycle, joint, angle, pct, value``), read
        with :func:`mocapfda.sessions.curves_to_fdatagrid` at ``level``. A
        table with only some of the key columns (``joint``, ``angle``,
        ``pct``, ``value`` are required) is grouped instead: every
        combination of the key columns present is one curve.
    variables : str or sequence of str
        ``"joint.angle"`` names, e.g. ``"knee_r.flexion"``.
    level : {"session", "cycle"}
        Full tables only: one curve per session (the session curves, or the
        mean of each session's cycles) or one per cycle.

    Returns
    -------
    (argvals, y, variables, curves)
        ``y`` is points x curves, or points x curves x variables for several.

    Examples
    --------
    >>> rows = [("s1", c + 1, "knee_r", "flexion", p, c + p) for c in (0, 1) for p in (0.0, 50.0, 100.0)]
    >>> table = pd.DataFrame(rows, columns=["subject", "cycle", "joint", "angle", "pct", "value"])
    >>> argvals, y, names, curves = curves_from_table(table, "knee_r.flexion")
    >>> y.tolist(), curves
    ([[0.0, 1.0], [50.0, 51.0], [100.0, 101.0]], ('subject=s1 cycle=1', 'subject=s1 cycle=2'))
    """
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"table must be a pandas DataFrame, got {type(table).__name__}")
    missing = [c for c in _VARIABLE_COLUMNS + _VALUE_COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(
            f"the curves table lacks column(s) {missing}; expected the table of `mocapfda curves` "
            "(subject, session, trial, cycle, joint, angle, pct, value)"
        )
    wanted = [variables] if isinstance(variables, str) else list(variables)
    if not wanted or not all(isinstance(v, str) for v in wanted):
        raise ValueError("name the variable(s) to compare as 'joint.angle', e.g. 'knee_r.flexion'")
    if len(set(wanted)) != len(wanted):
        raise ValueError(f"variables repeat: {wanted}")
    name = table["joint"].astype(str) + "." + table["angle"].astype(str)
    available = sorted(set(name))
    unknown = [v for v in wanted if v not in available]
    if unknown:
        raise ValueError(f"variable(s) {unknown} not in the curves table; available: {available}")
    from mocapfda import sessions

    if all(c in table.columns for c in sessions.COLUMNS):
        return _curves_by_sessions_helper(table, wanted, level)
    if "cycle" in table.columns:
        # `mocapfda curves` writes cycle rows (cycle >= 0), `mocapfda filter` session curves
        # (cycle == -1, the mean of a session's cycles): never pool the two kinds
        is_session = pd.to_numeric(table["cycle"], errors="coerce") == sessions.SESSION_CYCLE
        if is_session.any() and not is_session.all():
            raise ValueError(
                "the curves table holds both cycle curves and session curves (cycle == -1); compare "
                "one kind: table[table.cycle == -1] for the session curves, table[table.cycle >= 0] for cycles"
            )
    keys = [c for c in table.columns if c not in _VARIABLE_COLUMNS + _VALUE_COLUMNS]
    chosen = table.loc[name.isin(wanted)].assign(_variable=name[name.isin(wanted)])
    if not keys:  # no key columns: the table holds one curve
        chosen = chosen.assign(_curve="curve")
        keys = ["_curve"]
    index = [*keys, "_variable", "pct"]
    if chosen.duplicated(index).any():
        raise ValueError(
            "the curves table has several values for one curve, variable and pct; key columns "
            f"{keys} do not identify a curve"
        )
    series = chosen.set_index(index)["value"]
    pct = np.unique(chosen["pct"].to_numpy(dtype=float))
    # rows: one per curve (sorted by its keys); columns: (variable, pct) in the order asked
    wide = series.unstack(["_variable", "pct"]).reindex(
        columns=pd.MultiIndex.from_product([wanted, pct], names=["_variable", "pct"])
    )
    values = wide.to_numpy(dtype=float)
    if np.isnan(values).any():
        raise ValueError(
            "the curves are not all sampled at the same pct values (or a variable is missing "
            "for some curve); time-normalise them to one grid first"
        )
    y = values.reshape(len(wide), len(wanted), pct.size).transpose(2, 0, 1)
    labels = tuple(
        "curve"
        if keys == ["_curve"]
        else " ".join(f"{k}={v}" for k, v in zip(keys, idx if isinstance(idx, tuple) else (idx,)))
        for idx in wide.index
    )
    argvals = pct
    return argvals, (y[:, :, 0] if len(wanted) == 1 else y), tuple(wanted), labels


def _curves_by_sessions_helper(
    table: pd.DataFrame, wanted: list[str], level: str
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """A full curves table through mocapfda.sessions.curves_to_fdatagrid, one variable at a time."""
    from mocapfda.sessions import curves_to_fdatagrid

    grids = []
    for v in wanted:
        grids.append(curves_to_fdatagrid(table, v, level=level))
    first = grids[0]
    order = list(first.sample_names)
    columns = []
    for v, g in zip(wanted, grids):
        names = list(g.sample_names)
        if sorted(names) != sorted(order) or not np.array_equal(g.grid_points[0], first.grid_points[0]):
            raise ValueError(
                f"{v} and {wanted[0]} are not recorded on the same curves and pct values; "
                "compare variables of the same curves"
            )
        # each variable's curves come in the table's first-seen order: align them by name
        position = {n: i for i, n in enumerate(names)}
        values = np.asarray(g.data_matrix, dtype=float)[..., 0]
        columns.append(values[[position[n] for n in order]].T)
    y = np.stack(columns, axis=2)
    if np.isnan(y).any():
        raise ValueError(
            "the curves are not all sampled at the same pct values (or a variable is missing "
            "for some curve); time-normalise them to one grid first"
        )
    argvals = np.asarray(first.grid_points[0], dtype=float)
    labels = tuple(str(n) for n in first.sample_names)
    return argvals, (y[:, :, 0] if len(wanted) == 1 else y), tuple(wanted), labels


def read_curves(
    path: str | Path, variables: str | Sequence[str] | None = None, level: str = "session"
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """Curves from a file: the tidy table (``.parquet`` / ``.csv``) or a points x curves ``.csv``.

    A CSV with columns ``joint, angle, pct, value`` is read as the tidy table
    of ``mocapfda curves`` (then ``variables`` is required). Any other CSV is
    points x curves: the first column is ``argvals``, every other column one
    curve (its header is the curve's label).

    Returns
    -------
    (argvals, y, variables, curves)
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"curves file {p} does not exist")
    suffix = p.suffix.lower()
    if suffix == ".parquet":
        table = pd.read_parquet(p)
    elif suffix == ".csv":
        table = pd.read_csv(p)
    else:
        raise ValueError(
            f"curves file {p}: expected .parquet or .csv (the table of `mocapfda curves`, "
            "or a CSV of points x curves), got {suffix or 'no extension'!r}"
        )
    if set(_VARIABLE_COLUMNS + _VALUE_COLUMNS) <= set(table.columns):
        if variables is None or (not isinstance(variables, str) and not variables):
            names = sorted(set(table["joint"].astype(str) + "." + table["angle"].astype(str)))
            raise ValueError(f"{p} is a curves table: choose the variable(s) to compare (--variable), one of {names}")
        return curves_from_table(table, variables, level)
    if suffix == ".parquet":
        raise ValueError(f"{p} lacks the columns joint, angle, pct, value of `mocapfda curves`' table")
    if variables:
        raise ValueError(f"{p} is a points x curves CSV (first column argvals), not a curves table: drop --variable")
    if table.shape[1] < 3:
        raise ValueError(f"{p}: a points x curves CSV needs the argvals column and at least two curve columns")
    try:
        values = table.to_numpy(dtype=float)
    except ValueError:
        raise ValueError(f"{p}: a points x curves CSV must be all numbers below its header row") from None
    return (
        values[:, 0],
        values[:, 1:],
        ("y",),
        tuple(str(c) for c in table.columns[1:]),
    )


def _check_lfd(lfd: object, basis: Basis, name: str) -> LinearDifferentialOperator | None:
    """The operator, or ``None`` when it is R's default for the basis (fdPar's own)."""
    from mocapfda.rfda import fdpar
    from mocapfda.rfda._lfd import as_lfd, lfd_weights

    if lfd is None:
        return None
    op = as_lfd(lfd, name)
    weights = lfd_weights(op)  # ValueError for functional weights
    default = lfd_weights(fdpar(basis).lfd)
    if weights.shape == default.shape and np.array_equal(weights, default):
        return None
    if weights[-1] != 1.0:
        raise ValueError(
            f"{name}: R's Lfd objects have leading coefficient 1 (D^m + ...); got {weights[-1]!r} "
            "for the highest derivative. Divide the operator by it and multiply lambda by its square"
        )
    return op


def _check_basis(basis: object, rangeval: tuple[float, float], name: str) -> Basis:
    if isinstance(basis, str):
        return parse_basis(basis, rangeval)
    if isinstance(basis, (FourierBasis, BSplineBasis)) and basis.dim_domain == 1:
        return basis
    raise TypeError(
        f"{name} must be a spec string ('bspline:30:4', 'fourier:21') or a scikit-fda "
        f"FourierBasis / BSplineBasis (e.g. from mocapfda.rfda.create_bspline_basis); got {type(basis).__name__}"
    )


def _check_lambda(value: object, name: str) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, numbers.Real)
        or not np.isfinite(float(value))
        or float(value) < 0
    ):
        raise ValueError(f"{name} must be a finite number >= 0 (R's fdPar lambda), got {value!r}")
    return float(value)


def prepare(
    argvals: Any,
    y: Any,
    basis: Any,
    lfd: Any = None,
    lambda_: float = 0.0,
    nharm: int = 2,
    centerfns: bool = True,
    harmfdpar: Any = None,
    variables: str | Sequence[str] | None = None,
    level: str = "session",
) -> Analysis:
    """Check the arguments of :func:`compare` and bring the curves to R's layout.

    See :func:`compare` for the parameters. Besides the arguments themselves,
    the curves are checked to determine ``nharm`` modes: mocapfda's
    ``pca.fd`` runs once here, and an eigenvalue below :data:`ROUNDING_LEVEL`
    times the first among the ``nharm`` kept is refused (ValueError naming
    the ``nharm`` to use).

    Returns
    -------
    Analysis
    """
    from mocapfda.rfda import FdPar

    curves: tuple[str, ...] | None = None
    names: tuple[str, ...] | None = None
    if isinstance(y, pd.DataFrame):
        if variables is None:
            raise ValueError("y is a curves table: pass variables='joint.angle' (one or several) to choose the curves")
        grid, values, names, curves = curves_from_table(y, variables, level)
    elif isinstance(y, FDataGrid):
        if y.dim_domain != 1:
            raise ValueError(f"y must hold curves (dim_domain 1), got {y.dim_domain}")
        grid = np.asarray(y.grid_points[0], dtype=float)
        data = np.moveaxis(np.asarray(y.data_matrix, dtype=float), 0, 1)
        values = data[..., 0] if data.shape[2] == 1 else data
        coordinate_names: list[str | None] = list(y.coordinate_names)
        if values.ndim == 2:
            names = (coordinate_names[0] or "y",)
        else:
            names = tuple(n or f"var{i + 1}" for i, n in enumerate(coordinate_names))
    else:
        if argvals is None:
            raise ValueError("argvals is required when y is an array (R's points x curves)")
        values = np.asarray(y, dtype=float)
        grid = None
    if grid is not None and argvals is not None:
        given = np.asarray(argvals, dtype=float).ravel()
        if given.shape != grid.shape or not np.allclose(given, grid, rtol=1e-12, atol=0):
            raise ValueError("argvals differ from the grid that y carries; pass argvals=None to use y's own")
    argv = np.asarray(grid if grid is not None else argvals, dtype=float)
    if argv.ndim != 1 or argv.size < 2:
        raise ValueError(f"argvals must be a 1-D array of >= 2 points, got shape {argv.shape}")
    if not np.all(np.isfinite(argv)) or np.any(np.diff(argv) <= 0):
        raise ValueError("argvals must be finite and strictly increasing")
    if values.ndim not in (2, 3) or values.shape[0] != argv.size:
        raise ValueError(
            f"y must be points x curves (x variables) in R's layout with {argv.size} points "
            f"(len(argvals)); got shape {values.shape}"
        )
    if values.shape[1] < 2:
        raise ValueError(f"f-PCA needs at least 2 curves, got {values.shape[1]}")
    if not np.all(np.isfinite(values)):
        raise ValueError("y has NaN or infinite values; fill or drop those curves first")
    nvar = 1 if values.ndim == 2 else values.shape[2]
    if variables is not None and not isinstance(y, pd.DataFrame):
        # with an array or FDataGrid, `variables` only names the variables
        given_names = (variables,) if isinstance(variables, str) else tuple(variables)
        if len(given_names) != nvar:
            raise ValueError(f"variables names {len(given_names)} variable(s) but y has {nvar}")
        names = tuple(str(n) for n in given_names)
    if names is None:
        names = ("y",) if nvar == 1 else tuple(f"var{j + 1}" for j in range(nvar))
    if curves is None:
        curves = tuple(f"curve{i + 1}" for i in range(values.shape[1]))
    rangeval = (float(argv[0]), float(argv[-1]))
    b = _check_basis(basis, rangeval, "basis")
    lo, hi = b.domain_range[0]
    if argv[0] < lo or argv[-1] > hi:
        raise ValueError(f"argvals span [{argv[0]:g}, {argv[-1]:g}] but the basis covers [{lo:g}, {hi:g}]")
    if b.n_basis > argv.size and _check_lambda(lambda_, "lambda_") == 0:
        raise ValueError(
            f"the basis has {b.n_basis} functions but the curves only {argv.size} points: with "
            "lambda_=0 the fit is not determined; use fewer basis functions or lambda_ > 0"
        )
    lam = _check_lambda(lambda_, "lambda_")
    op = _check_lfd(lfd, b, "lfd")
    if not isinstance(centerfns, (bool, np.bool_)):
        raise TypeError(f"centerfns must be True or False, got {centerfns!r}")
    harm_basis: Basis | None = None
    harm_lfd = None
    harm_lambda = 0.0
    if harmfdpar is not None:
        if isinstance(harmfdpar, FdPar):
            harm_basis = _check_basis(harmfdpar.basis, rangeval, "harmfdpar.basis")
            if harm_basis.domain_range != b.domain_range:
                raise ValueError("harmfdpar's basis must cover the data basis' range")
            harm_lfd = _check_lfd(harmfdpar.lfd, harm_basis, "harmfdpar.lfd")
            harm_lambda = _check_lambda(harmfdpar.lambda_, "harmfdpar.lambda_")
            if harm_basis == b:
                harm_basis = None
        elif isinstance(harmfdpar, numbers.Real) and not isinstance(harmfdpar, bool):
            harm_lambda = _check_lambda(harmfdpar, "harmfdpar")
        else:
            raise TypeError(
                "harmfdpar must be None (R's fdPar(fdobj)), a lambda for the harmonics on the data "
                f"basis with its default operator, or mocapfda.rfda.fdpar(...); got {type(harmfdpar).__name__}"
            )
    n_harm_basis = (harm_basis or b).n_basis
    if isinstance(nharm, bool) or not isinstance(nharm, numbers.Integral) or not 1 <= int(nharm) <= nvar * n_harm_basis:
        raise ValueError(
            f"nharm must be an integer from 1 to {nvar * n_harm_basis} (variables x harmonic basis size), got {nharm!r}"
        )
    n_curves = values.shape[1]
    n_modes = min(nvar * n_harm_basis, n_curves - 1 if centerfns else n_curves)
    if nharm > n_modes:
        raise ValueError(
            f"nharm={nharm} but only {n_modes} modes can be nonzero here (min(variables x nbasis, "
            f"{'curves - 1, centred' if centerfns else 'curves, uncentred'})); harmonics beyond them are "
            f"arbitrary in R and mocapfda alike and cannot be compared: use nharm <= {n_modes}"
        )
    spec = Analysis(
        argvals=argv,
        y=np.ascontiguousarray(values),
        variables=names,
        curves=curves,
        basis=b,
        lfd=op,
        lambda_=lam,
        nharm=int(nharm),
        centerfns=bool(centerfns),
        harm_basis=harm_basis,
        harm_lfd=harm_lfd,
        harm_lambda=harm_lambda,
    )
    _check_modes_determined(spec)
    return spec


# An eigenvalue of pca.fd below this fraction of the first is floating-point
# rounding, not data. Rounding leaves the eigenvalues of a K x K symmetric
# eigenproblem within about K * eps of the largest (eps = 2.2e-16), so 1e-12 is
# above that for any K up to 4500 (variables x harmonic basis size); the null
# eigenvalues of rank-deficient curves sit at 5e-17 (R) and 1.3e-16 (mocapfda)
# of the first (7 phase-shifted sines on 0..100, bspline:12, lambda 1e-4). A
# mode at 1e-12 of the first has an amplitude of 1e-6 of it, far below what
# motion capture resolves, so no mode that carries signal is refused.
ROUNDING_LEVEL = 1e-12


def _determined_modes(spec: Analysis) -> tuple[int, np.ndarray]:
    """How many f-PCA modes the data determine, and pca.fd's eigenvalues relative to the first.

    Runs mocapfda's ``smooth.basis`` -> ``pca.fd`` (exact integrals: the rank
    of the curves does not depend on how the integrals are computed) and
    counts the eigenvalues above :data:`ROUNDING_LEVEL` times the first.
    Curves that do not vary at all are refused by :func:`mocapfda.rfda.pca_fd`
    itself (ValueError).

    Returns
    -------
    (int, ndarray)
        The number of determined modes and every eigenvalue divided by the first.
    """
    from mocapfda import rfda

    harm_basis = spec.basis if spec.harm_basis is None else spec.harm_basis
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the comparison itself runs these steps again, and warns there
        fit = rfda.smooth_basis(spec.argvals, spec.y, rfda.fdpar(spec.basis, lfd=spec.lfd, lambda_=spec.lambda_))
        pca = rfda.pca_fd(
            fit.fd,
            nharm=spec.nharm,
            harmfdpar=rfda.fdpar(harm_basis, lfd=spec.harm_lfd, lambda_=spec.harm_lambda),
            centerfns=spec.centerfns,
        )
    relative = np.asarray(pca.values, dtype=float) / float(pca.values[0])
    below = np.flatnonzero(~(relative > ROUNDING_LEVEL))
    return (int(below[0]) if below.size else relative.size), relative


def _check_modes_determined(spec: Analysis) -> None:
    """Refuse an ``nharm`` beyond the modes the data determine (see :data:`ROUNDING_LEVEL`)."""
    k, relative = _determined_modes(spec)
    if spec.nharm <= k:
        return
    around = " around their mean" if spec.centerfns else ""
    raise ValueError(
        f"nharm={spec.nharm} but the data determine only {k} mode(s): pca.fd's eigenvalue {k + 1} is "
        f"{relative[k]:.1e} of the first, at floating-point rounding level (below {ROUNDING_LEVEL:g}; the "
        f"curves vary{around} in only {k} dimension(s)). Harmonic {k + 1} onwards would be null-space vectors "
        "picked by rounding, different in R and mocapfda, and R's numerical scores of the determined harmonics "
        f"move with them; use nharm={k} (--nharm {k} on the command line)"
    )


# ------------------------------------------------------------------ R code


def _num(x: float) -> str:
    # repr is the shortest text that reads back as the same double, in R too
    return repr(float(x))


def _vec(values: Any) -> str:
    return "c(" + ", ".join(_num(v) for v in np.ravel(values)) + ")"


def basis_label(basis: Any) -> str:
    """``"fourier(21, period 1.0) on [0, 1]"`` / ``"bspline(30, order 4) on [0, 100]"``."""
    lo, hi = basis.domain_range[0]
    if isinstance(basis, FourierBasis):
        return f"fourier({basis.n_basis}, period {basis.period:g}) on [{lo:g}, {hi:g}]"
    return f"bspline({basis.n_basis}, order {basis.order}) on [{lo:g}, {hi:g}]"


def _lfd_label(lfd: LinearDifferentialOperator | None) -> str:
    if lfd is None:
        return "R's default of fdPar(basis)"
    from mocapfda.rfda._lfd import lfd_weights

    return "weights " + ", ".join(f"{w:g}" for w in lfd_weights(lfd)) + " on D^0..D^m"


def _r_basis(basis: Any) -> str:
    lo, hi = basis.domain_range[0]
    rng = f"c({_num(lo)}, {_num(hi)})"
    if isinstance(basis, FourierBasis):
        return f"create.fourier.basis({rng}, {basis.n_basis}, period = {_num(basis.period)})"
    knots = np.asarray(basis.knots, dtype=np.float64)
    equal = np.linspace(lo, hi, knots.size)
    if knots.size == equal.size and np.allclose(knots, equal, rtol=0, atol=1e-13 * (hi - lo)):
        return f"create.bspline.basis({rng}, {basis.n_basis}, {basis.order})"
    return f"create.bspline.basis({rng}, {basis.n_basis}, {basis.order}, breaks = {_vec(knots)})"


def _r_fdpar(basis_name: str, lfd: LinearDifferentialOperator | None, lam: float) -> str:
    from mocapfda.rfda._lfd import lfd_weights

    if lfd is None:
        return f"fdPar({basis_name}, lambda = {_num(lam)})"
    weights = lfd_weights(lfd)
    m = weights.size - 1
    if not np.any(weights[:-1]):
        return f"fdPar({basis_name}, int2Lfd({m}), {_num(lam)})"
    return f"fdPar({basis_name}, vec2Lfd({_vec(weights[:-1])}, {basis_name}$rangeval), {_num(lam)})"


def r_analysis_code(spec: Analysis) -> str:
    """R statements that, given ``argvals`` and ``y``, leave the results in ``out``.

    The same text runs live through rpy2 and in the exported script, so the
    two cannot drift apart. ``out`` holds R's numbers under the quantity
    names of :data:`QUANTITIES` (``filtered`` once, for both reconstructions)
    plus ``harmonics_on_grid``.
    """
    lines = [f"basis <- {_r_basis(spec.basis)}"]
    lines.append(f"fdParobj <- {_r_fdpar('basis', spec.lfd, spec.lambda_)}")
    if spec.harm_basis is None and spec.harm_lfd is None and spec.harm_lambda == 0:
        lines.append("harmfdPar <- fdPar(basis)  # pca.fd's default, fdPar(fdobj): lambda 0")
    else:
        name = "basis"
        if spec.harm_basis is not None:
            lines.append(f"harmbasis <- {_r_basis(spec.harm_basis)}")
            name = "harmbasis"
        lines.append(f"harmfdPar <- {_r_fdpar(name, spec.harm_lfd, spec.harm_lambda)}")
    centred = "TRUE" if spec.centerfns else "FALSE"
    lines += [
        "fit <- smooth.basis(argvals, y, fdParobj)",
        (f"pca <- pca.fd(fit$fd, nharm = {spec.nharm}, harmfdPar = harmfdPar, centerfns = {centred})"),
        "harm <- eval.fd(argvals, pca$harmonics)",
        "mu <- eval.fd(argvals, pca$meanfd)",
        "# the filter's reconstruction from pca.fd alone: mean (when centred) + scores x harmonics;",
        "# with several variables a curve's score on a mode is the sum of its per-variable parts",
    ]
    if spec.nvar == 1:
        lines.append("filtered <- harm %*% t(pca$scores)")
        if spec.centerfns:
            lines.append("filtered <- filtered + as.vector(mu)")
    else:
        lines += [
            "total <- apply(pca$scores, c(1, 2), sum)",
            "filtered <- array(0, dim(y))",
            "for (j in seq_len(dim(y)[3])) {",
            "  filtered[, , j] <- harm[, , j] %*% t(total)" + (" + as.vector(mu[, 1, j])" if spec.centerfns else ""),
            "}",
        ]
    lines += [
        "out <- list(coefs = unname(fit$fd$coefs), df = fit$df, gcv = unname(fit$gcv),",
        "            values_on_grid = unname(eval.fd(argvals, fit$fd)),",
        "            pca_values = pca$values, varprop = pca$varprop,",
        "            harmonics = unname(pca$harmonics$coefs), harmonics_on_grid = unname(harm),",
        "            scores = unname(pca$scores), filtered = unname(filtered))",
    ]
    return "\n".join(lines)


def run_r(spec: Analysis) -> tuple[dict[str, np.ndarray | None], list[str]]:
    """R fda on the analysis (live, through the bridge); R's numbers and warnings.

    Raises
    ------
    crosscheck.rbridge.RUnavailable
        rpy2, R or fda missing; the message says what to install.
    """
    session = get_session(require_fda=True)
    code = "function(argvals, y) {\n  argvals <- as.vector(argvals)\n" + r_analysis_code(spec) + "\n  out\n}"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RWarning)
        out = session(code, argvals=spec.argvals, y=spec.y)
    messages = sorted({str(w.message) for w in caught if issubclass(w.category, RWarning)})
    return (
        {k: None if v is None else np.asarray(v, dtype=float) for k, v in out.items()},
        messages,
    )


# --------------------------------------------------------------- mocapfda


def run_mocapfda(spec: Analysis, mode: str) -> dict[str, np.ndarray | None]:
    """mocapfda on the analysis in one ``inprod`` mode, every array in R's layout."""
    from mocapfda import rfda
    from mocapfda.filter import FPCAFilter

    fit = rfda.smooth_basis(
        spec.argvals,
        spec.y,
        rfda.fdpar(spec.basis, lfd=spec.lfd, lambda_=spec.lambda_),
        inprod=mode,
    )
    harm_basis = spec.basis if spec.harm_basis is None else spec.harm_basis
    pca = rfda.pca_fd(
        fit.fd,
        nharm=spec.nharm,
        harmfdpar=rfda.fdpar(harm_basis, lfd=spec.harm_lfd, lambda_=spec.harm_lambda),
        centerfns=spec.centerfns,
        inprod=mode,
    )
    t = spec.argvals
    harm = np.asarray(rfda.eval_fd(t, pca.harmonics), dtype=float)
    scores = np.asarray(pca.scores, dtype=float)
    mean = np.asarray(rfda.eval_fd(t, pca.meanfd), dtype=float)
    if harm.ndim == 2:
        filtered = harm @ scores.T
    else:  # a curve's score on a mode: the sum over variables (R's harmscr)
        filtered = np.einsum("phv,nh->pnv", harm, scores.sum(axis=2))
    if spec.centerfns:
        filtered = filtered + mean
    out: dict[str, np.ndarray | None] = {
        "coefs": rfda.coefs_to_r(fit.fd),
        "df": np.atleast_1d(float(fit.df)),
        "gcv": None if fit.gcv is None else np.asarray(fit.gcv, dtype=float),
        "values_on_grid": np.asarray(rfda.eval_fd(t, fit.fd), dtype=float),
        "pca_values": np.asarray(pca.values, dtype=float),
        "varprop": np.asarray(pca.varprop, dtype=float),
        "harmonics": rfda.coefs_to_r(pca.harmonics),
        "harmonics_on_grid": harm,
        "scores": scores,
        "filtered": filtered,
    }
    if spec.filter_applies:
        filt = FPCAFilter(n_components=spec.nharm, centering=spec.centerfns, integration=mode)
        out["filtered_fpcafilter"] = np.asarray(rfda.eval_fd(t, filt.fit_transform(fit.fd)), dtype=float)
    return out


# ----------------------------------------------------------------- report


# What rounding leaves of an eigenvector is about eps / (its relative eigen-gap),
# in the harmonics and in what is computed from them.
_EPS = float(np.finfo(float).eps)
_GAP_QUANTITIES = frozenset({"harmonics", "scores", "filtered", "filtered_fpcafilter"})


def _smallest_eigen_gap(values: np.ndarray, nharm: int) -> tuple[float, int] | None:
    """The smallest gap between a kept eigenvalue and its neighbours, relative to the first; and its harmonic.

    Examples
    --------
    >>> _smallest_eigen_gap(np.array([4.0, 1.0, 1e-9, 0.0]), 3)
    (2.5e-10, 3)
    """
    if values.size < 2 or not values[0] > 0:
        return None
    rel = values / values[0]
    gaps = [min(abs(rel[j] - rel[i]) for i in (j - 1, j + 1) if 0 <= i < rel.size) for j in range(min(nharm, rel.size))]
    j = int(np.argmin(gaps))
    return float(gaps[j]), j + 1


def _not_compared(quantity: str, mode: str, why: str) -> dict[str, Any]:
    return {
        "quantity": quantity,
        "mode": mode,
        "max_rel_diff": float("nan"),
        "tolerance": float("nan"),
        "passed": pd.NA,
        "explanation": f"not compared: {why}",
    }


def report_rows(
    spec: Analysis,
    r_out: dict[str, np.ndarray | None],
    py_out: dict[str, dict[str, np.ndarray | None]],
) -> pd.DataFrame:
    """The tidy report: one row per quantity and mode (see :data:`REPORT_COLUMNS`)."""
    rows: list[dict[str, Any]] = []
    values = py_out["r"].get("pca_values")
    gap = None if values is None else _smallest_eigen_gap(np.asarray(values, dtype=float), spec.nharm)
    harmonics_tol = tolerance("harmonics", "r", basis_kind=spec.basis_kind)[0]
    for mode in MODES:
        ours = py_out[mode]
        for quantity in QUANTITIES:
            if quantity == "filtered_fpcafilter" and quantity not in ours:
                rows.append(
                    _not_compared(
                        quantity,
                        mode,
                        "FPCAFilter has no harmonic penalty or basis of its own (harmfdpar is not the default)",
                    )
                )
                continue
            theirs = r_out.get("filtered" if quantity == "filtered_fpcafilter" else quantity)
            mine = ours.get(quantity)
            if quantity == "gcv" and (theirs is None or mine is None):
                rows.append(
                    _not_compared(
                        quantity,
                        mode,
                        f"df >= n (the fit interpolates): GCV undefined (R: {'NULL' if theirs is None else 'rounding noise'}, "
                        f"mocapfda: {'None' if mine is None else 'a value'})",
                    )
                )
                continue
            assert theirs is not None and mine is not None
            tol, why = tolerance(
                quantity,
                mode,  # type: ignore[arg-type]
                basis_kind=spec.basis_kind,
                smooth_lambda=spec.lambda_,
                pca_lambda=spec.harm_lambda,
            )
            if mode == "exact":
                other = py_out["r"].get(quantity)
                if other is not None:
                    own = max_rel_diff(mine, other)
                    why += (
                        f" [mocapfda exact vs its r mode: {own:.1e}; the two modes differ only in how "
                        "they integrate, so this is the part of the difference R's integration error explains]"
                    )
                if spec.lfd is not None or spec.harm_lfd is not None:
                    why += " [a user operator: the tolerance assumes R's default operator, so it may be loose]"
            elif quantity in _GAP_QUANTITIES and gap is not None and _EPS / gap[0] > harmonics_tol:
                why += (
                    f" [the kept harmonics' smallest relative eigen-gap is {gap[0]:.1e} (harmonic {gap[1]}): "
                    f"rounding amplified by its inverse can reach about {_EPS / gap[0]:.0e} in the harmonics "
                    f"(above their tolerance {harmonics_tol:g}; less in the scores and curves made from them); "
                    "the data barely determine that harmonic]"
                )
            check = compare_quantity("your data", quantity, mode, mine, theirs, tol, why)  # type: ignore[arg-type]
            rows.append(
                {
                    "quantity": quantity,
                    "mode": mode,
                    "max_rel_diff": check.max_rel_diff,
                    "tolerance": check.tolerance,
                    "passed": check.passed,
                    "explanation": check.why,
                }
            )
    report = pd.DataFrame(rows, columns=list(REPORT_COLUMNS))
    # "passed" is NA where a quantity could not be compared (said in "explanation")
    report["passed"] = report["passed"].astype("boolean")
    return report


@dataclass
class Comparison:
    """Everything :func:`compare_details` found; ``report`` is what :func:`compare` returns."""

    analysis: Analysis
    report: pd.DataFrame
    r: dict[str, np.ndarray | None]
    mocapfda: dict[str, dict[str, np.ndarray | None]]
    versions: dict[str, str | None]
    r_warnings: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        """Every compared quantity within its tolerance (NA rows were not compared)."""
        return bool(self.report["passed"].dropna().all())

    def as_dict(self) -> dict[str, Any]:
        """The json document."""
        records = self.report.astype(object).where(self.report.notna(), None)
        return {
            **self.versions,
            "settings": self.analysis.settings(),
            "r_warnings": self.r_warnings,
            "passed": self.passed,
            "checks": records.to_dict(orient="records"),
        }

    def to_markdown(self) -> str:
        """The report as a Markdown document."""
        v = self.versions
        s = self.analysis.settings()
        h = s["harmfdpar"]
        harm = f"{h['basis']}, lambda {h['lambda']:g}" if h else "fdPar(basis) (lambda 0)"
        lines = [
            "# Your analysis: mocapfda vs R fda",
            "",
            f"- R {v.get('r_version')}, fda {v.get('fda_version')}, rpy2 {v.get('rpy2_version')}",
            f"- curves: {s['n_curves']} x {s['n_points']} points, variable(s) {', '.join(s['variables'])}",
            (
                f"- basis {s['basis']}, Lfd {s['lfd']}, lambda {s['lambda']:g}, nharm {s['nharm']}, "
                f"{'centred' if s['centerfns'] else 'uncentred'}, harmonics {harm}"
            ),
            f"- R warnings: {'; '.join(self.r_warnings) if self.r_warnings else 'none'}",
            f"- overall: **{'PASSED' if self.passed else 'FAILED'}**",
            "",
            (
                "max_rel_diff = max|mocapfda - R| / max|R| over the whole quantity. `r`: inprod='r' "
                "(R's numerical integrals reproduced); `exact`: mocapfda's exact integrals."
            ),
            "",
            "| quantity | mode | max_rel_diff | tolerance | passed | explanation |",
            "|---|---|---|---|---|---|",
        ]
        for row in self.report.itertuples(index=False):
            diff = "-" if np.isnan(row.max_rel_diff) else f"{row.max_rel_diff:.1e}"
            tol = "-" if np.isnan(row.tolerance) else f"{row.tolerance:.0e}"
            ok = "-" if pd.isna(row.passed) else ("yes" if row.passed else "**NO**")
            lines.append(f"| {row.quantity} | {row.mode} | {diff} | {tol} | {ok} | {row.explanation} |")
        lines += ["", "![harmonics](harmonics.png)", ""]
        return "\n".join(lines)

    def write(self, out: str | Path) -> dict[str, Path]:
        """Write ``compare.json``, ``compare.md`` and ``harmonics.png`` into ``out``."""
        from crosscheck.report import FigureData, _figure

        directory = Path(out)
        directory.mkdir(parents=True, exist_ok=True)
        paths = {
            "json": directory / "compare.json",
            "md": directory / "compare.md",
            "figure": directory / "harmonics.png",
        }
        paths["json"].write_text(json.dumps(self.as_dict(), indent=1) + "\n")
        paths["md"].write_text(self.to_markdown())
        r_harm = self.r["harmonics_on_grid"]
        py_harm = self.mocapfda["r"]["harmonics_on_grid"]
        assert r_harm is not None and py_harm is not None
        _figure(
            FigureData(
                "R (wide) vs mocapfda inprod='r' (dashed)",
                self.analysis.argvals,
                r_harm,
                py_harm,
                self.analysis.variables,
            ),
            paths["figure"],
        )
        return paths


def compare_details(
    argvals: Any,
    y: Any,
    basis: Any,
    lfd: Any = None,
    lambda_: float = 0.0,
    nharm: int = 2,
    centerfns: bool = True,
    harmfdpar: Any = None,
    *,
    variables: str | Sequence[str] | None = None,
    level: str = "session",
) -> Comparison:
    """:func:`compare`, keeping both sides' numbers (:class:`Comparison`)."""
    spec = prepare(argvals, y, basis, lfd, lambda_, nharm, centerfns, harmfdpar, variables, level)
    r_out, r_warned = run_r(spec)  # first: without R this fails before any work
    py_out = {mode: run_mocapfda(spec, mode) for mode in MODES}
    report = report_rows(spec, r_out, py_out)
    versions = get_session(require_fda=True).versions.as_dict()
    report.attrs.update(versions=versions, settings=spec.settings(), r_warnings=r_warned)
    return Comparison(spec, report, r_out, py_out, versions, r_warned)


def compare(
    argvals: Any,
    y: Any,
    basis: Any,
    lfd: Any = None,
    lambda_: float = 0.0,
    nharm: int = 2,
    centerfns: bool = True,
    harmfdpar: Any = None,
    *,
    variables: str | Sequence[str] | None = None,
    level: str = "session",
) -> pd.DataFrame:
    """Run your analysis in R fda and in mocapfda (both ``inprod`` modes) and compare.

    ``smooth.basis(argvals, y, fdPar(basis, lfd, lambda))`` -> ``pca.fd(fd,
    nharm, harmfdPar, centerfns)`` -> the f-PCA filter's reconstruction, on
    exactly the same numbers on both sides. Also callable as
    ``crosscheck.compare(...)``.

    Parameters
    ----------
    argvals : array_like (n_points,) or None
        The sample points; ``None`` when ``y`` carries its grid (FDataGrid,
        curves table).
    y : ndarray, FDataGrid or pandas.DataFrame
        R's points x curves (x variables) array; a scikit-fda ``FDataGrid``;
        or the tidy table of ``mocapfda curves`` (then ``variables`` chooses
        the curves).
    basis : str or skfda FourierBasis / BSplineBasis
        ``"bspline:30:4"``, ``"fourier:21"`` (on the range of ``argvals``),
        or a basis from :func:`mocapfda.rfda.create_bspline_basis` /
        :func:`~mocapfda.rfda.create_fourier_basis`.
    lfd : int or LinearDifferentialOperator, optional
        Smoothing operator (R's ``Lfdobj``); ``None`` is ``fdPar``'s default
        (harmonic acceleration for Fourier, ``D^(norder-2)`` for B-splines).
    lambda_ : float, default 0
        Smoothing parameter, >= 0.
    nharm : int, default 2
        Harmonics of ``pca.fd`` (R's default 2); the filter keeps as many. At
        most the number of modes the data determine: a harmonic whose
        eigenvalue is at rounding level (below :data:`ROUNDING_LEVEL` times the
        first, as for curves that vary in fewer dimensions than ``nharm``) is
        refused, since R and mocapfda would each pick it by rounding.
    centerfns : bool, default True
    harmfdpar : None, float or FdPar
        ``None`` is R's ``fdPar(fdobj)`` (lambda 0); a float is a lambda for
        the harmonics on the data basis with its default operator; or a
        :func:`mocapfda.rfda.fdpar`.
    variables : str or sequence of str, optional
        With a curves table: the ``"joint.angle"`` name(s) to compare;
        several give a multivariate analysis (R's 3-D arrays). With an
        array or FDataGrid: names for its variables (for the report).
    level : {"session", "cycle"}, default "session"
        With a curves table: one curve per session (its session curve, or
        the mean of its cycles) or one per cycle
        (:func:`mocapfda.sessions.curves_to_fdatagrid`).

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity, mode, max_rel_diff, tolerance, passed,
        explanation``; one row per quantity (coefs, df, gcv, values_on_grid,
        pca_values, varprop, harmonics, scores, filtered,
        filtered_fpcafilter) and mode ("exact", "r"). ``attrs`` holds the R /
        fda / rpy2 versions, the settings and R's warnings.

    Raises
    ------
    ValueError, TypeError
        Bad input (unknown variable, unparsable basis spec, negative lambda,
        ``nharm`` beyond the modes the data determine, ...), before R runs.
    crosscheck.rbridge.RUnavailable
        R, rpy2 or fda missing (the message says what to install); use
        :func:`crosscheck.export.export_r` to check with R elsewhere.

    Examples
    --------
    >>> import numpy as np
    >>> from crosscheck.rbridge import r_status
    >>> t = np.linspace(0, 1, 41)
    >>> rng = np.random.default_rng(0)
    >>> y = np.sin(2 * np.pi * t)[:, None] * rng.normal(1, 0.2, 8) + 0.02 * rng.normal(size=(41, 8))
    >>> if r_status()[0]:
    ...     report = compare(t, y, "bspline:12:4", lambda_=1e-5, nharm=2)
    ...     ok = bool(report.query("mode == 'r'")["passed"].all())
    ... else:  # no R fda here
    ...     ok = True
    >>> ok
    True
    """
    return compare_details(
        argvals, y, basis, lfd, lambda_, nharm, centerfns, harmfdpar, variables=variables, level=level
    ).report


# -------------------------------------------------------------------- CLI


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the ``compare`` subcommand."""
    parser.add_argument(
        "--curves",
        required=True,
        help="curves file: the table of `mocapfda curves` (.parquet or .csv), or a CSV of "
        "points x curves (first column argvals)",
    )
    parser.add_argument(
        "--variable",
        action="append",
        dest="variables",
        default=None,
        help="joint.angle to compare, e.g. knee_r.flexion (repeat for several variables)",
    )
    parser.add_argument("--basis", required=True, help="bspline:NBASIS[:NORDER] or fourier:NBASIS[:PERIOD]")
    parser.add_argument("--lambda", dest="lambda_", type=float, default=0.0, help="smoothing lambda (>= 0)")
    parser.add_argument("--lfd", type=int, default=None, help="penalised derivative order (default: R's fdPar default)")
    parser.add_argument("--nharm", type=int, default=2, help="harmonics of pca.fd (R's default 2)")
    parser.add_argument("--harm-lambda", type=float, default=0.0, help="lambda of the harmonics (pca.fd's harmfdPar)")
    parser.add_argument(
        "--level",
        choices=("session", "cycle"),
        default="session",
        help="curves table: one curve per session (session curve or mean of its cycles) or per cycle",
    )
    parser.add_argument("--uncentred", action="store_true", help="pca.fd(centerfns = FALSE)")
    parser.add_argument("--out", default=None, help="directory for compare.json, compare.md, harmonics.png")
    parser.add_argument(
        "--export-r",
        default=None,
        metavar="DIR",
        help="write a plain-R script + data redoing the analysis and checking mocapfda's numbers (needs no R here)",
    )


def run(args: argparse.Namespace) -> int:
    """Run the ``compare`` subcommand: 0 all agree, 1 some check failed, 2 bad input or no R."""
    from crosscheck.export import export_analysis
    from crosscheck.rbridge import RUnavailable

    prog = "crosscheck compare"
    if args.out is None and args.export_r is None:
        print(f"{prog}: give --out DIR (compare with R here) and/or --export-r DIR", file=sys.stderr)
        return 2
    from mocapfda.cli import check_out_dir

    # the folders are checked before any work (mocapfda's one --out check), made only when written
    for option, value in (("--out", args.out), ("--export-r", args.export_r)):
        if value is None:
            continue
        try:
            check_out_dir(value, create=False)
        except ValueError as exc:
            print(f"{prog}: {str(exc).replace('--out', option, 1)}", file=sys.stderr)
            return 2
    try:
        argvals, y, names, curves = read_curves(args.curves, args.variables, args.level)
        spec_args: dict[str, Any] = {
            "lfd": args.lfd,
            "lambda_": args.lambda_,
            "nharm": args.nharm,
            "centerfns": not args.uncentred,
            "harmfdpar": args.harm_lambda if args.harm_lambda else None,
        }
        spec = prepare(argvals, y, args.basis, **spec_args)
        spec = dataclasses.replace(spec, variables=names, curves=curves)
    except (ValueError, TypeError, FileNotFoundError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    if args.export_r is not None:
        script = export_analysis(spec, args.export_r)
        print(f"R script written: Rscript {script} (needs only R and fda)")
    if args.out is None:
        return 0
    try:
        r_out, r_warned = run_r(spec)
    except RUnavailable as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    py_out = {mode: run_mocapfda(spec, mode) for mode in MODES}
    versions = get_session(require_fda=True).versions.as_dict()
    result = Comparison(spec, report_rows(spec, r_out, py_out), r_out, py_out, versions, r_warned)
    paths = result.write(args.out)
    with pd.option_context("display.max_colwidth", 60, "display.width", 160):
        print(result.report.drop(columns="explanation").to_string(index=False))
    print(f"{'PASSED' if result.passed else 'FAILED'}; report in {paths['md']}")
    return 0 if result.passed else 1
