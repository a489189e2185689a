"""Your analysis, checked: the arguments of :func:`crosscheck.compare` in R's layout.

:func:`prepare` checks the curves, basis, operators, lambdas and ``nharm``
of an analysis and returns an :class:`Analysis`, which both sides compute
(:mod:`crosscheck.analysis_r`, :mod:`crosscheck.analysis_py`). Input curves
come three ways:

* an array in R's layout, points x curves (x variables), with ``argvals``;
* a scikit-fda ``FDataGrid`` (samples first; its grid is ``argvals``);
* the tidy curves table of ``mocapfda curves`` (columns ``subject, session,
  trial, cycle, joint, angle, pct, value``), with ``variables`` naming one or
  several ``"joint.angle"``; every combination of the other key columns is
  one curve, ``pct`` is ``argvals`` (:func:`crosscheck.curves.curves_from_table`).

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0, 1, 21)
>>> y = np.sin(2 * np.pi * np.outer(t, np.arange(1, 5)))  # 21 points x 4 curves
>>> spec = prepare(t, y, "fourier:7", lambda_=1e-4, nharm=2)
>>> spec.y.shape, spec.variables, spec.basis.n_basis
((21, 4), ('y',), 7)
>>> prepare(t, y, "fourier:7", lambda_=-1)
Traceback (most recent call last):
...
ValueError: lambda_ must be a finite number >= 0 (R's fdPar lambda), got -1
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from skfda import FDataGrid
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, BSplineBasis, FourierBasis

from crosscheck.agreement import USER_QUANTITIES
from crosscheck.curves import curves_from_table

__all__ = [
    "MODES",
    "QUANTITIES",
    "ROUNDING_LEVEL",
    "Analysis",
    "basis_label",
    "parse_basis",
    "prepare",
]

#: What is compared, in report order (see :data:`crosscheck.agreement.USER_QUANTITIES`).
QUANTITIES: tuple[str, ...] = USER_QUANTITIES
#: mocapfda's two ``inprod`` modes, both compared with R.
MODES: tuple[str, ...] = ("exact", "r")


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

    def fit(self, inprod: str) -> tuple[Any, Any]:
        """mocapfda's ``smooth.basis`` -> ``pca.fd`` of the analysis in one ``inprod`` mode: (fit, pca)."""
        from mocapfda import rfda

        harm_basis = self.basis if self.harm_basis is None else self.harm_basis
        fit = rfda.smooth_basis(
            self.argvals, self.y, rfda.fdpar(self.basis, lfd=self.lfd, lambda_=self.lambda_), inprod=inprod
        )
        pca = rfda.pca_fd(
            fit.fd,
            nharm=self.nharm,
            harmfdpar=rfda.fdpar(harm_basis, lfd=self.harm_lfd, lambda_=self.harm_lambda),
            centerfns=self.centerfns,
            inprod=inprod,
        )
        return fit, pca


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


# ----------------------------------------------------------------- checks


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
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the comparison itself runs these steps again, and warns there
        _, pca = spec.fit("exact")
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
