"""``smooth.basis`` arguments R users pass: weight matrices, matrix ``argvals``, ``method="qr"``.

Each :class:`SmoothCase` is a small seeded data set (irregular points, a few
curves) smoothed by R fda's ``smooth.basis`` and by mocapfda's
:func:`~mocapfda.rfda.smooth_basis` with the same basis, R's default operator
and lambda, in both ``inprod`` modes. Compared: the coefficients, ``df``,
``y2cMap`` and, where R's number means a residual sum, the GCV.

Where R's own output is not comparable, the case says so and the quantity is
left out (never loosened):

* ``method="qr"`` with non-unit weights: R's qr branch overwrites ``y`` with
  ``W^(1/2) y`` before its SSE/GCV, so those are ``sum((W^(1/2) y - Phi c)^2)``
  (weighted data against the unweighted fit); mocapfda keeps the unweighted
  residuals of R's chol branch for both methods.
* matrix ``argvals`` (R's ``smooth.basis2``): R returns the first curve's
  ``df``, ``gcv``, ``SSE`` and ``y2cMap`` with every curve's coefficients;
  mocapfda returns every curve's GCV, whose first entry is compared.

Fixtures live in ``crosscheck/fixtures/smooth/`` (``index.json`` with the R
versions and every case's settings, one ``.npz`` per case: inputs and R's
outputs), written by ``python -m crosscheck record``.

Examples
--------
>>> [case.name for case in SMOOTH_CASES][:2]
['smooth_wtmatrix_bspline12', 'smooth_wtmatrix_fourier9_qr']
>>> inputs = make_smooth_inputs(SMOOTH_CASES[4])
>>> inputs["argvals"].shape, inputs["y"].shape  # each curve its own points
((25, 5), (25, 5))
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from crosscheck.agreement import Check, compare_quantity, tolerance
from mocapfda._seeds import as_generator

__all__ = [
    "SMOOTH_CASES",
    "SMOOTH_CASES_BY_NAME",
    "SMOOTH_FIXTURES",
    "SmoothCase",
    "load_smooth_fixtures",
    "make_smooth_inputs",
    "py_smooth_case",
    "r_smooth_case",
    "record_smooth_fixtures",
    "smooth_checks",
]

#: Where the recorded R outputs of these cases are kept.
SMOOTH_FIXTURES = Path(__file__).resolve().parent / "fixtures" / "smooth"


@dataclass(frozen=True)
class SmoothCase:
    """One ``smooth.basis`` call with R's optional arguments.

    Attributes
    ----------
    name : str
    kind : {"fourier", "bspline"}
    nbasis : int
    lambda_ : float
        Smoothing parameter with R's default operator (``fdPar(basis, lambda=)``).
    weights : {None, "vector", "matrix"}
        No weights, one weight per point, or an SPD weight matrix (a diagonal
        plus an exponentially decaying covariance between neighbouring points).
    argvals : {"shared", "matrix"}
        One vector of irregular points for all curves, or each curve its own.
    method : {"chol", "qr"}
    nvar : int
        Variables per curve (``y`` 3-D when > 1).
    ncurves, npoints, seed : int
    """

    name: str
    kind: Literal["fourier", "bspline"]
    nbasis: int
    lambda_: float
    weights: Literal["vector", "matrix"] | None = None
    argvals: Literal["shared", "matrix"] = "shared"
    method: Literal["chol", "qr"] = "chol"
    nvar: int = 1
    ncurves: int = 5
    npoints: int = 25
    seed: int = 0

    def settings(self) -> dict[str, Any]:
        """The definition, for the fixtures index (a stale fixture is detected by it)."""
        return asdict(self)

    @property
    def r_sse_meaningful(self) -> bool:
        """False where R's SSE/GCV are not residual sums (qr with non-unit weights)."""
        return not (self.method == "qr" and self.weights is not None)

    def describe(self) -> str:
        """One line for the report."""
        text = (
            f"smooth.basis on {self.ncurves} curves x {self.npoints} irregular points"
            f"{f' x {self.nvar} variables' if self.nvar > 1 else ''}, {self.kind} {self.nbasis}, "
            f"lambda={self.lambda_:g} (R's default operator), weights={self.weights or 'none'}, "
            f"argvals={self.argvals}, method={self.method}"
        )
        if not self.r_sse_meaningful:
            text += (
                "; GCV not compared: R's qr branch computes it from W^(1/2) y against the unweighted fit, "
                "mocapfda from the unweighted residuals (R's chol definition)"
            )
        if self.argvals == "matrix":
            text += "; R returns the first curve's df, gcv and y2cMap (smooth.basis2), compared with mocapfda's first"
        return text


SMOOTH_CASES: tuple[SmoothCase, ...] = (
    SmoothCase("smooth_wtmatrix_bspline12", "bspline", 12, 1e-4, weights="matrix"),
    SmoothCase("smooth_wtmatrix_fourier9_qr", "fourier", 9, 1e-6, weights="matrix", method="qr", seed=1),
    SmoothCase("smooth_qr_bspline12", "bspline", 12, 1e-3, method="qr", seed=2),
    SmoothCase("smooth_qr_wtvec_bspline10_lam0", "bspline", 10, 0.0, weights="vector", method="qr", seed=3),
    SmoothCase("smooth_argmatrix_bspline10_wtvec", "bspline", 10, 1e-4, weights="vector", argvals="matrix", seed=4),
    SmoothCase("smooth_argmatrix_fourier7_qr_2var", "fourier", 7, 1e-6, argvals="matrix", method="qr", nvar=2, seed=5),
)
SMOOTH_CASES_BY_NAME = {c.name: c for c in SMOOTH_CASES}


def _points(rng: np.random.Generator, n: int) -> np.ndarray:
    """Irregular points on [0, 1], both ends included (the basis interval is covered)."""
    inner = np.sort(rng.uniform(0.0, 1.0, n - 2))
    return np.concatenate([[0.0], inner, [1.0]])


def make_smooth_inputs(case: SmoothCase, seed: int | None = None) -> dict[str, Any]:
    """Seeded inputs in R's layout: ``argvals`` (n,) or (n, ncurves), ``y``, ``wtvec`` (or None)."""
    rng = as_generator(case.seed if seed is None else seed)
    n, m = case.npoints, case.ncurves
    if case.argvals == "matrix":
        t = np.column_stack([_points(rng, n) for _ in range(m)])
    else:
        t = _points(rng, n)
    grid = t if t.ndim == 2 else t[:, None]
    amp = rng.normal(1.0, 0.3, (1, m))
    y = 10.0 + amp * np.sin(2 * np.pi * grid) + 0.5 * np.cos(4 * np.pi * grid) + rng.normal(0, 0.2, (n, m))
    if case.nvar > 1:
        y = np.stack([y * (1 + j) + rng.normal(0, 0.1, (n, m)) for j in range(case.nvar)], axis=2)
    wtvec = None
    if case.weights == "vector":
        wtvec = rng.uniform(0.5, 2.0, n)
    elif case.weights == "matrix":
        d = np.abs(np.subtract.outer(np.arange(n), np.arange(n)))
        wtvec = np.diag(rng.uniform(0.5, 2.0, n)) + 0.2 * np.exp(-d / 2.0)
    return {"argvals": t, "y": y, "wtvec": wtvec}


_R_SMOOTH = """
function(argvals, y, kind, nbasis, lambda, wtvec, has_wt, method) {
  basis <- if (kind == "fourier") create.fourier.basis(c(0, 1), nbasis) else create.bspline.basis(c(0, 1), nbasis)
  if (length(dim(argvals)) < 2 || min(dim(argvals)) == 1) argvals <- as.vector(argvals)
  wt <- NULL
  if (has_wt) wt <- if (length(dim(wtvec)) == 2 && min(dim(wtvec)) > 1) wtvec else as.vector(wtvec)
  fit <- smooth.basis(argvals, y, fdPar(basis, lambda = lambda), wtvec = wt, method = method)
  list(coefs = unname(fit$fd$coefs), df = fit$df, gcv = unname(fit$gcv), y2cmap = unname(fit$y2cMap))
}
"""


def r_smooth_case(case: SmoothCase, inputs: dict[str, Any]) -> dict[str, np.ndarray]:
    """R fda's ``smooth.basis`` on the case (needs R with fda): R's outputs in R's layout."""
    from crosscheck.rbridge import get_session

    session = get_session(require_fda=True)
    w = inputs["wtvec"]
    # positional: R's argument is called lambda, which is no Python keyword
    out = session(
        _R_SMOOTH,
        np.asarray(inputs["argvals"], float),
        np.asarray(inputs["y"], float),
        case.kind,
        int(case.nbasis),
        float(case.lambda_),
        np.zeros(1) if w is None else np.asarray(w, float),
        w is not None,
        case.method,
    )
    result = {key: np.asarray(value, dtype=float) for key, value in out.items()}
    if not case.r_sse_meaningful:
        result.pop("gcv", None)
    return result


def py_smooth_case(case: SmoothCase, inputs: dict[str, Any], mode: str) -> dict[str, np.ndarray]:
    """mocapfda's ``smooth_basis`` on the case, reported as R reports it (same keys and layout)."""
    from mocapfda.rfda import coefs_to_r, create_bspline_basis, create_fourier_basis, fdpar, smooth_basis

    basis = (
        create_fourier_basis((0.0, 1.0), case.nbasis)
        if case.kind == "fourier"
        else create_bspline_basis((0.0, 1.0), case.nbasis)
    )
    fit = smooth_basis(
        inputs["argvals"],
        inputs["y"],
        fdpar(basis, lambda_=case.lambda_),
        wtvec=inputs["wtvec"],
        inprod=mode,
        method=case.method,
    )
    out = {"coefs": coefs_to_r(fit.fd), "df": np.asarray(fit.df), "y2cmap": fit.y2cmap}
    if case.r_sse_meaningful and fit.gcv is not None:
        gcv = np.asarray(fit.gcv)
        out["gcv"] = (
            gcv[:1] if (case.argvals == "matrix" and gcv.ndim == 1) else (gcv[0] if case.argvals == "matrix" else gcv)
        )
    return out


# exact mode, y2cMap under R's numerical (Romberg) penalty: measured 3.4e-5 on
# smooth_argmatrix_fourier7_qr_2var (seed 5), tolerance with a 10x margin
_Y2CMAP_NUMERIC_TOL = 3e-4
_Y2CMAP_WHY = "; y2cMap (single points' weights) measured up to 3.4e-5 off R with the Fourier penalty"


def smooth_checks_for(case: SmoothCase, r_out: dict[str, np.ndarray], inputs: dict[str, Any]) -> list[Check]:
    """Every quantity of one case in both inprod modes."""
    checks = []
    for mode in ("exact", "r"):
        try:
            ours = py_smooth_case(case, inputs, mode)
        except Exception as exc:  # noqa: BLE001 - a failing mocapfda is a failed check, reported
            checks.append(Check.raised(case.name, "smooth_basis", mode, exc))
            continue
        for quantity, theirs in r_out.items():
            # y2cMap maps y to the coefficients: it carries the coefficients' tolerance and reason
            tol, why = tolerance(
                "coefs" if quantity == "y2cmap" else quantity,
                mode,
                basis_kind=case.kind,
                smooth_lambda=case.lambda_,
            )
            if quantity == "y2cmap" and tol > _Y2CMAP_NUMERIC_TOL / 100 and mode == "exact":
                # one point's weight in one coefficient feels R's penalty error more than a whole fit does
                tol, why = _Y2CMAP_NUMERIC_TOL, why + _Y2CMAP_WHY
            if quantity not in ours:
                checks.append(Check.missing(case.name, quantity, mode, "mocapfda returned no value where R did", tol))
                continue
            checks.append(compare_quantity(case.name, quantity, mode, ours[quantity], theirs, tol, why))
    return checks


def record_smooth_fixtures(out: str | Path = SMOOTH_FIXTURES) -> Path:
    """Run R on every case and write ``index.json`` + one ``.npz`` per case; returns the index path."""
    from crosscheck.rbridge import get_session
    from crosscheck.store import write_index

    session = get_session(require_fda=True)

    def entries() -> Iterator[tuple[str, dict[str, Any], dict[str, object]]]:
        for case in SMOOTH_CASES:
            inputs = make_smooth_inputs(case)
            arrays = {f"r_{k}": v for k, v in r_smooth_case(case, inputs).items()}
            arrays["in_argvals"], arrays["in_y"] = inputs["argvals"], inputs["y"]
            if inputs["wtvec"] is not None:
                arrays["in_wtvec"] = inputs["wtvec"]
            yield case.name, arrays, {"settings": case.settings()}

    return write_index(out, session.versions.as_dict(), entries())


def load_smooth_fixtures(
    directory: str | Path = SMOOTH_FIXTURES,
) -> dict[str, tuple[dict[str, Any], dict[str, np.ndarray]]]:
    """``{name: (inputs, R outputs)}`` from recorded fixtures; a stale case raises ``ValueError``."""
    from crosscheck.store import read_index

    loaded = {}
    for name, (_, _, arrays) in read_index(directory, SMOOTH_CASES, "smooth-case fixtures")[1].items():
        inputs = {"argvals": arrays["in_argvals"], "y": arrays["in_y"], "wtvec": arrays.get("in_wtvec")}
        loaded[name] = (inputs, {k[2:]: v for k, v in arrays.items() if k.startswith("r_")})
    return loaded


def smooth_checks(
    used: str, names: list[str], descriptions: dict[str, str], directory: str | Path = SMOOTH_FIXTURES
) -> list[Check]:
    """The checks of the named cases, live (``used == "live"``) or against the fixtures."""
    checks: list[Check] = []
    recorded = None if used == "live" or not names else load_smooth_fixtures(directory)
    for name in names:
        case = SMOOTH_CASES_BY_NAME[name]
        descriptions[name] = case.describe()
        if recorded is None:
            inputs = make_smooth_inputs(case)
            r_out = r_smooth_case(case, inputs)
        elif name in recorded:
            inputs, r_out = recorded[name]
        else:
            checks.append(Check.missing_fixture(name))
            continue
        checks += smooth_checks_for(case, r_out, inputs)
    return checks
