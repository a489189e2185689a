"""Crosscheck cases of the R fda functions ported in issue 12 (part 1).

One :class:`FdopsCase` per data shape R users meet, each exercising several
functions on the same curves, R side and mocapfda side by the same steps:

``irregular``
    smooth curves on irregular points in [0, 1]: ``Data2fd`` with R's default
    basis (a break at every point, ``lambda = 3e-8 / width``),
    ``smooth.basisPar`` with an order given as a number, ``deriv.fd``,
    ``eval.fd`` with a matrix ``evalarg``, ``predict.fd``, an operator with a
    *function* weight (``Lfd(2, list(fd, 0))``) in ``eval.fd``,
    ``eval.penalty`` and ``smooth.basis``, a B-spline basis with ``dropind``,
    monomial and constant bases, ``var.fd`` / ``eval.bifd`` / ``cor.fd`` and
    ``create.bspline.basis``'s defaults.
``growth``
    the growth design on SIMULATED growth-like heights (Preece-Baines curves
    plus noise; not fda's data): order-6 B-splines with a break at every age,
    a ``D^4`` penalty, velocity and acceleration by ``deriv.fd``, ``pca.fd``
    of the velocities (B-spline harmonics: R's scores carry its Romberg
    error), ``var.fd`` / ``cor.fd`` of the velocities.
``periodic``
    periodic curves with a harmonic-acceleration operator from ``vec2Lfd``,
    ``deriv.fd`` with that operator, a function-weighted operator on a
    Fourier basis, a Fourier basis with ``dropind``, ``int2Lfd`` and ``Data2fd``
    on a given basis.

The inputs are generated here from a seed (labelled SYNTHETIC) and recorded
with R's outputs, so fixture comparisons use the very numbers R saw.

Examples
--------
>>> [c.name for c in FDOPS_CASES]
['fdops_irregular', 'fdops_growth', 'fdops_periodic']
>>> inputs = fdops_inputs(FDOPS_CASES[1])
>>> inputs["age"].shape, inputs["hgt"].shape  # the growth design, 10 simulated children
((31,), (31, 10))
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from crosscheck.agreement import Check, compare_quantity
from mocapfda._seeds import as_generator

__all__ = [
    "FDOPS_CASES",
    "FDOPS_CASES_BY_NAME",
    "FDOPS_DIR",
    "FdopsCase",
    "fdops_checks",
    "fdops_inputs",
    "load_fdops_fixtures",
    "py_fdops_case",
    "r_fdops_case",
    "record_fdops",
]

FDOPS_DIR = Path(__file__).resolve().parent / "fixtures" / "fdops"
_INPUT = "input_"  # recorded inputs are stored next to R's outputs under this prefix


@dataclass(frozen=True)
class FdopsCase:
    """One data shape and the R functions run on it (see the module docstring)."""

    name: str
    data: Literal["irregular", "growth", "periodic"]
    seed: int
    n_curves: int

    def settings(self) -> dict[str, Any]:
        """The case as plain data (stored next to recorded fixtures)."""
        return asdict(self)

    def describe(self) -> str:
        """One line for the report."""
        what = {
            "irregular": "smooth curves on irregular points (SYNTHETIC): Data2fd, smooth.basisPar, deriv.fd, "
            "eval.fd matrix evalarg, predict.fd, function-weighted Lfd, dropind, monomial/constant bases, "
            "var.fd/cor.fd/eval.bifd",
            "growth": "growth design, order-6 B-splines, D^4 penalty, on SIMULATED Preece-Baines heights: "
            "deriv.fd velocity/acceleration, pca.fd of velocities, var.fd/cor.fd",
            "periodic": "periodic curves (SYNTHETIC), Fourier(13), harmonic acceleration via vec2Lfd: "
            "deriv.fd, function-weighted Lfd, Fourier dropind, int2Lfd, Data2fd",
        }[self.data]
        return f"{what}; seed {self.seed}, {self.n_curves} curves"


FDOPS_CASES: tuple[FdopsCase, ...] = (
    FdopsCase("fdops_irregular", "irregular", 1201, 6),
    FdopsCase("fdops_growth", "growth", 1202, 10),
    FdopsCase("fdops_periodic", "periodic", 1203, 5),
)
FDOPS_CASES_BY_NAME = {c.name: c for c in FDOPS_CASES}

# The ages of the Berkeley growth study design (the design only; the heights are simulated).
_AGES = np.concatenate([np.arange(1.0, 2.01, 0.25), np.arange(3.0, 8.01, 1.0), np.arange(8.5, 18.01, 0.5)])


def fdops_inputs(case: FdopsCase) -> dict[str, np.ndarray]:
    """The case's input arrays (R's layout: points x curves), from its seed."""
    rng = as_generator(case.seed)
    n = case.n_curves
    if case.data == "irregular":
        t = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0.02, 0.98, 28)]))
        amp, phase, quad = rng.normal(1, 0.3, n), rng.uniform(0, 2 * np.pi, n), rng.normal(0, 1, n)
        y = amp * np.sin(2 * np.pi * t[:, None] + phase) + quad * t[:, None] ** 2
        y = y + 0.05 * rng.normal(size=y.shape)
        evalmat = np.sort(rng.uniform(0.0, 1.0, size=(15, n)), axis=0)
        return {"argvals": t, "y": y, "evalmat": evalmat, "grid": np.linspace(0, 1, 21), "w0coef": np.array([1.0, 2.0])}
    if case.data == "growth":
        # Preece-Baines model 1: h1 - 2 (h1 - htheta) / (exp(s0 (t - theta)) + exp(s1 (t - theta)))
        h1 = rng.normal(175, 7, n)
        htheta = h1 - rng.normal(12, 2, n)
        s0, s1 = rng.normal(0.11, 0.01, n), rng.normal(1.2, 0.1, n)
        theta = rng.normal(13.5, 1.0, n)
        z = _AGES[:, None] - theta
        hgt = h1 - 2 * (h1 - htheta) / (np.exp(s0 * z) + np.exp(s1 * z))
        hgt = hgt + 0.3 * rng.normal(size=hgt.shape)
        return {"age": _AGES.copy(), "hgt": hgt, "grid": np.linspace(1, 18, 35)}
    t = np.linspace(0, 1, 51)[:-1] + 0.01
    k = np.arange(1, 4)
    modes = np.concatenate([np.sin(2 * np.pi * np.outer(t, k)), np.cos(2 * np.pi * np.outer(t, k))], axis=1)
    y = modes @ (rng.normal(size=(6, n)) / np.r_[k, k][:, None] ** 2) + 0.05 * rng.normal(size=(t.size, n))
    return {"t": t, "y": y + 3.0, "grid": np.linspace(0, 1, 26), "wcoef": np.array([2.0, 0.5, -0.3])}


# ---------------------------------------------------------------- R side

_R_CODE = {
    "irregular": """
function(argvals, y, evalmat, grid, w0coef) {
  argvals <- as.vector(argvals); grid <- as.vector(grid); w0coef <- as.vector(w0coef)
  rng <- range(argvals)
  fd0 <- Data2fd(argvals, y)
  sp <- smooth.basisPar(argvals, y, fdobj = 4L, Lfdobj = 2, lambda = 1e-6)
  wl <- Lfd(2, list(fd(w0coef, create.monomial.basis(rng, 2)), fd(0, create.constant.basis(rng))))
  b10 <- create.bspline.basis(rng, 10)
  smw <- smooth.basis(argvals, y, fdPar(b10, wl, 1e-5))
  # fda 6.3.0's basisfd tests any(diff(dropind)) on doubles and warns for every dropind of length > 1
  bdrop <- suppressWarnings(create.bspline.basis(rng, 10, dropind = c(1, 10)))
  smd <- smooth.basis(argvals, y, fdPar(bdrop, 2, 1e-5))
  pd <- pca.fd(smd$fd, nharm = 2)
  mb <- create.monomial.basis(rng, 4)
  cb <- create.constant.basis(rng)
  v <- var.fd(fd0)
  fdm <- Data2fd(argvals, array(c(y, y^2), c(nrow(y), ncol(y), 2)))
  list(data2fd_coefs = fd0$coefs,
       basispar_coefs = sp$fd$coefs, basispar_df = sp$df, basispar_gcv = sp$gcv,
       deriv1_coefs = deriv.fd(fd0, 1)$coefs, deriv2_coefs = deriv.fd(fd0, 2)$coefs,
       eval_matrix = eval.fd(evalmat, fd0), eval_matrix_d1 = eval.fd(evalmat, fd0, 1),
       predict_default = predict(fd0),
       weighted_eval = eval.fd(grid, fd0, wl), weighted_penalty = eval.penalty(b10, wl),
       weighted_smooth_coefs = smw$fd$coefs, weighted_smooth_df = smw$df,
       dropind_coefs = smd$fd$coefs, dropind_values = eval.fd(grid, smd$fd),
       dropind_penalty = eval.penalty(bdrop, 2), dropind_pca_values = pd$values,
       dropind_pca_scores = pd$scores, dropind_default_penalty = eval.penalty(bdrop, fdPar(bdrop)$Lfd),
       monomial_coefs = smooth.basis(argvals, y, mb)$fd$coefs, monomial_penalty = eval.penalty(mb, 1),
       constant_coefs = smooth.basis(argvals, y[, 1], cb)$fd$coefs,  # R fails on several curves
       var_coefs = v$coefs, var_surface = eval.bifd(grid, grid, v),
       var_surface_ds = eval.bifd(grid, grid, v, 1, 0), cor_surface = cor.fd(grid, fd0),
       multi_var_coefs = var.fd(fdm)$coefs, multi_cor_surface = cor.fd(grid, fdm),
       bspline_defaults = c(create.bspline.basis(argvals)$nbasis, create.bspline.basis(norder = 3)$nbasis,
                            create.bspline.basis(c(0, 2, 5, 7, 10), norder = 6)$nbasis,
                            create.bspline.basis(breaks = c(0, 1, 3))$nbasis))
}
""",
    "growth": """
function(age, hgt, grid) {
  age <- as.vector(age); grid <- as.vector(grid)
  gb <- create.bspline.basis(range(age), norder = 6, breaks = age)
  sm <- smooth.basisPar(age, hgt, gb, Lfdobj = 4, lambda = 1e-2)
  vel <- deriv.fd(sm$fd, 1)
  acc <- deriv.fd(sm$fd, 2)
  pca <- pca.fd(vel, nharm = 3)
  v <- var.fd(vel)
  list(coefs = sm$fd$coefs, df = sm$df, gcv = sm$gcv,
       velocity_coefs = vel$coefs, acceleration_coefs = acc$coefs,
       acceleration_values = eval.fd(grid, sm$fd, 2),
       velocity_pca_values = pca$values, velocity_harmonics = pca$harmonics$coefs,
       velocity_scores = pca$scores,
       velocity_var_surface = eval.bifd(grid, grid, v), velocity_cor_surface = cor.fd(grid, vel))
}
""",
    "periodic": """
function(t, y, grid, wcoef) {
  t <- as.vector(t); grid <- as.vector(grid); wcoef <- as.vector(wcoef)
  fb <- create.fourier.basis(c(0, 1), 13)
  harm <- vec2Lfd(c(0, (2 * pi)^2, 0), c(0, 1))
  sm <- smooth.basisPar(t, y, fb, harm, lambda = 1e-7)
  wl <- Lfd(2, list(fd(wcoef, create.fourier.basis(c(0, 1), 3)), fd(0, create.constant.basis(c(0, 1)))))
  smw <- smooth.basis(t, y, fdPar(fb, wl, 1e-6))
  fdrop <- create.fourier.basis(c(0, 1), 13, dropind = 1)
  smd <- smooth.basis(t, y - 3, fdPar(fdrop, 2, 1e-8))
  pd <- pca.fd(smd$fd, nharm = 2, harmfdPar = fdPar(fdrop, 2, 1e-6))
  pw <- pca.fd(sm$fd, nharm = 2, harmfdPar = fdPar(fb, wl, 1e-6))
  list(coefs = sm$fd$coefs, df = sm$df, gcv = sm$gcv,
       deriv_harmacc_coefs = deriv.fd(sm$fd, harm)$coefs,
       weighted_eval = eval.fd(grid, sm$fd, wl), weighted_penalty = eval.penalty(fb, wl),
       weighted_smooth_coefs = smw$fd$coefs, weighted_smooth_df = smw$df,
       weighted_deriv_coefs = deriv.fd(sm$fd, wl)$coefs,
       weighted_inprod = inprod(sm$fd, sm$fd, wl, 0), weighted_pca_values = pw$values,
       weighted_pca_scores = pw$scores,
       dropind_coefs = smd$fd$coefs, dropind_penalty = eval.penalty(fdrop, 2),
       dropind_values = eval.fd(grid, smd$fd), dropind_pca_values = pd$values,
       dropind_pca_harmonics = pd$harmonics$coefs, dropind_pca_scores = pd$scores,
       int2lfd_penalty = eval.penalty(fb, int2Lfd(2)), data2fd_coefs = Data2fd(t, y, fb)$coefs)
}
""",
}


def r_fdops_case(case: FdopsCase, inputs: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """Run R fda on a case; plain arrays in R's layout, keyed like :func:`py_fdops_case`."""
    from crosscheck.rbridge import get_session

    session = get_session(require_fda=True)
    args = fdops_inputs(case) if inputs is None else inputs
    out = session(_R_CODE[case.data], **{k: np.asarray(v, float) for k, v in args.items()})
    return {key: np.asarray(value, dtype=float) for key, value in out.items()}


# ----------------------------------------------------------- mocapfda side


def _monomial_weight(coef: np.ndarray, rng: tuple[float, float]):
    from skfda.representation.basis import FDataBasis

    from mocapfda import rfda

    return FDataBasis(rfda.create_monomial_basis(rng, 2), [list(coef)])


def py_fdops_case(case: FdopsCase, inputs: dict[str, np.ndarray], mode: str) -> dict[str, np.ndarray]:
    """mocapfda's side of a case: the same steps as R's, by R's names where they differ."""
    from skfda.representation.basis import FDataBasis

    from mocapfda import rfda

    out: dict[str, Any] = {}
    if case.data == "irregular":
        t, y, grid = inputs["argvals"], inputs["y"], inputs["grid"]
        rng = (float(t.min()), float(t.max()))
        fd0 = rfda.data2fd(t, y, inprod=mode)
        sp = rfda.smooth_basis_par(t, y, fdobj=4, Lfdobj=2, lambda_=1e-6, inprod=mode)
        wl = rfda.lfd(2, [_monomial_weight(inputs["w0coef"], rng), None])
        b10 = rfda.create_bspline_basis(rng, 10)
        smw = rfda.smooth_basis(t, y, rfda.fdpar(b10, wl, 1e-5), inprod=mode)
        bdrop = rfda.create_bspline_basis(rng, 10, dropind=[1, 10])
        smd = rfda.smooth_basis(t, y, rfda.fdpar(bdrop, 2, 1e-5), inprod=mode)
        pd = rfda.pca_fd(smd.fd, nharm=2, inprod=mode)
        mb = rfda.create_monomial_basis(rng, 4)
        cb = rfda.create_constant_basis(rng)
        v = rfda.var_fd(fd0)
        fdm = rfda.data2fd(t, np.stack([y, y**2], axis=2), inprod=mode)  # two variables
        out = {
            "data2fd_coefs": rfda.coefs_to_r(fd0),
            "basispar_coefs": rfda.coefs_to_r(sp.fd),
            "basispar_df": sp.df,
            "basispar_gcv": sp.gcv,
            "deriv1_coefs": rfda.coefs_to_r(rfda.deriv_fd(fd0, 1)),
            "deriv2_coefs": rfda.coefs_to_r(rfda.deriv_fd(fd0, Lfdobj=2)),
            "eval_matrix": rfda.eval_fd(inputs["evalmat"], fd0),
            "eval_matrix_d1": rfda.eval_fd(inputs["evalmat"], fd0, 1),
            "predict_default": rfda.predict_fd(fd0),
            "weighted_eval": rfda.eval_fd(grid, fd0, wl),
            "weighted_penalty": rfda.eval_penalty(b10, wl, inprod=mode),
            "weighted_smooth_coefs": rfda.coefs_to_r(smw.fd),
            "weighted_smooth_df": smw.df,
            "dropind_coefs": rfda.coefs_to_r(smd.fd),
            "dropind_values": rfda.eval_fd(grid, smd.fd),
            "dropind_penalty": rfda.eval_penalty(bdrop, 2, inprod=mode),
            "dropind_pca_values": pd.values,
            "dropind_pca_scores": pd.scores,
            "dropind_default_penalty": rfda.eval_penalty(bdrop, rfda.fdpar(bdrop).lfd, inprod=mode),
            "monomial_coefs": rfda.coefs_to_r(rfda.smooth_basis(t, y, mb, inprod=mode).fd),
            "monomial_penalty": rfda.eval_penalty(mb, 1, inprod=mode),
            "constant_coefs": rfda.coefs_to_r(rfda.smooth_basis(t, y[:, 0], cb, inprod=mode).fd),
            "var_coefs": v.coefs,
            "var_surface": rfda.eval_bifd(grid, grid, v),
            "var_surface_ds": rfda.eval_bifd(grid, grid, v, sLfdobj=1, tLfdobj=0),
            "cor_surface": rfda.cor_fd(grid, fd0),
            "multi_var_coefs": rfda.var_fd(fdm).coefs,
            "multi_cor_surface": rfda.cor_fd(grid, fdm),
            "bspline_defaults": [
                rfda.create_bspline_basis(t).n_basis,
                rfda.create_bspline_basis(norder=3).n_basis,
                rfda.create_bspline_basis([0, 2, 5, 7, 10], norder=6).n_basis,
                rfda.create_bspline_basis(breaks=[0, 1, 3]).n_basis,
            ],
        }
    elif case.data == "growth":
        age, hgt, grid = inputs["age"], inputs["hgt"], inputs["grid"]
        gb = rfda.create_bspline_basis((age.min(), age.max()), norder=6, breaks=age)
        sm = rfda.smooth_basis_par(age, hgt, gb, Lfdobj=4, lambda_=1e-2, inprod=mode)
        vel = rfda.deriv_fd(sm.fd, 1)
        acc = rfda.deriv_fd(sm.fd, 2)
        pca = rfda.pca_fd(vel, nharm=3, inprod=mode)
        v = rfda.var_fd(vel)
        out = {
            "coefs": rfda.coefs_to_r(sm.fd),
            "df": sm.df,
            "gcv": sm.gcv,
            "velocity_coefs": rfda.coefs_to_r(vel),
            "acceleration_coefs": rfda.coefs_to_r(acc),
            "acceleration_values": rfda.eval_fd(grid, sm.fd, 2),
            "velocity_pca_values": pca.values,
            "velocity_harmonics": rfda.coefs_to_r(pca.harmonics),
            "velocity_scores": pca.scores,
            "velocity_var_surface": rfda.eval_bifd(grid, grid, v),
            "velocity_cor_surface": rfda.cor_fd(grid, vel),
        }
    else:
        t, y, grid = inputs["t"], inputs["y"], inputs["grid"]
        fb = rfda.create_fourier_basis((0, 1), 13)
        harm = rfda.vec2lfd([0.0, (2 * np.pi) ** 2, 0.0], (0, 1))
        sm = rfda.smooth_basis_par(t, y, fb, harm, lambda_=1e-7, inprod=mode)
        weight = FDataBasis(rfda.create_fourier_basis((0, 1), 3), [list(inputs["wcoef"])])
        wl = rfda.lfd(2, [weight, 0.0])
        smw = rfda.smooth_basis(t, y, rfda.fdpar(fb, wl, 1e-6), inprod=mode)
        fdrop = rfda.create_fourier_basis((0, 1), 13, dropind=[1])
        smd = rfda.smooth_basis(t, y - 3, rfda.fdpar(fdrop, 2, 1e-8), inprod=mode)
        pd = rfda.pca_fd(smd.fd, nharm=2, harmfdPar=rfda.fdpar(fdrop, 2, 1e-6), inprod=mode)
        pw = rfda.pca_fd(sm.fd, nharm=2, harmfdPar=rfda.fdpar(fb, wl, 1e-6), inprod=mode)
        out = {
            "coefs": rfda.coefs_to_r(sm.fd),
            "df": sm.df,
            "gcv": sm.gcv,
            "deriv_harmacc_coefs": rfda.coefs_to_r(rfda.deriv_fd(sm.fd, harm)),
            "weighted_eval": rfda.eval_fd(grid, sm.fd, wl),
            "weighted_penalty": rfda.eval_penalty(fb, wl, inprod=mode),
            "weighted_smooth_coefs": rfda.coefs_to_r(smw.fd),
            "weighted_smooth_df": smw.df,
            "weighted_deriv_coefs": rfda.coefs_to_r(rfda.deriv_fd(sm.fd, wl)),
            "weighted_inprod": rfda.inprod(sm.fd, sm.fd, wl, 0, inprod=mode),
            "weighted_pca_values": pw.values,
            "weighted_pca_scores": pw.scores,
            "dropind_coefs": rfda.coefs_to_r(smd.fd),
            "dropind_penalty": rfda.eval_penalty(fdrop, 2, inprod=mode),
            "dropind_values": rfda.eval_fd(grid, smd.fd),
            "dropind_pca_values": pd.values,
            "dropind_pca_harmonics": rfda.coefs_to_r(pd.harmonics),
            "dropind_pca_scores": pd.scores,
            "int2lfd_penalty": rfda.eval_penalty(fb, rfda.int2lfd(2), inprod=mode),
            "data2fd_coefs": rfda.coefs_to_r(rfda.data2fd(t, y, fb, inprod=mode)),
        }
    return {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in out.items()}


# ------------------------------------------------------------- tolerances

# r mode: same formulas, different summation order and LAPACK routines.
R_MODE_TOL = 1e-10
GROWTH_R_TOL = 2e-7

# Which quantities go through a numerical integral in R (Romberg in inprod,
# called by eval.penalty for weighted operators and by pca.fd for Jmat and the
# scores); the others use no integral or one of R's closed forms.
_ROMBERG = {
    ("irregular", "weighted_penalty"),
    ("irregular", "weighted_smooth_coefs"),
    ("irregular", "weighted_smooth_df"),
    ("growth", "velocity_pca_values"),
    ("growth", "velocity_harmonics"),
    ("growth", "velocity_scores"),
    ("irregular", "dropind_pca_values"),
    ("irregular", "dropind_pca_scores"),
    ("periodic", "weighted_inprod"),
    ("periodic", "weighted_pca_values"),
    ("periodic", "weighted_pca_scores"),
    ("periodic", "dropind_pca_values"),
    ("periodic", "dropind_pca_harmonics"),
    ("periodic", "dropind_pca_scores"),
    ("periodic", "coefs"),
    ("periodic", "df"),
    ("periodic", "gcv"),
    ("periodic", "deriv_harmacc_coefs"),
    ("periodic", "weighted_eval"),
    ("periodic", "weighted_penalty"),
    ("periodic", "weighted_smooth_coefs"),
    ("periodic", "weighted_smooth_df"),
    ("periodic", "weighted_deriv_coefs"),
    ("periodic", "data2fd_coefs"),
}
# exact-mode tolerance of those: 10x the largest distance measured on these
# cases (see the README's table; `python -m crosscheck parity --case fdops_...`).
_ROMBERG_TOL = {"growth": 1e-3, "irregular": 2e-2, "periodic": 3e-3}


def fdops_tolerance(case: FdopsCase, quantity: str, mode: str) -> tuple[float, str]:
    """Tolerance and reason for one quantity of a case."""
    # Growth: order-6 B-splines with a break at every age and a D^4 penalty.
    # R's exact order-6 penalty carries ~3e-13 rounding (its ppBspline and our
    # Taylor form differ there), the normal equations have condition 1.0e7,
    # so coefficients agree to ~5e-10, and each derivative (deriv.fd) roughly
    # multiplies that relative difference by 10 (measured 1.2e-8 velocity,
    # 4.7e-8 acceleration): R's own conditioning limit.
    if mode == "r":
        if case.data == "growth":
            return GROWTH_R_TOL, (
                "inprod='r' reproduces R's integrals; rounding of R's order-6 penalty (~3e-13) through "
                "normal equations of condition 1e7, amplified by each derivative"
            )
        return R_MODE_TOL, "inprod='r' reproduces R's integrals; rounding only"
    amplified = GROWTH_R_TOL if case.data == "growth" else R_MODE_TOL
    if (case.data, quantity) in _ROMBERG:
        return _ROMBERG_TOL[case.data], (
            "R integrates this numerically (Romberg in inprod, stopping at a relative change of 1e-4: "
            "weighted operators in eval.penalty, pca.fd's Jmat and scores); mocapfda exact integrates exactly"
        )
    return max(amplified, 1e-8), "nothing numerical in R here (basis values, closed-form or exact polynomial penalties)"


def fdops_checks(case: FdopsCase, inputs: dict[str, np.ndarray], r_out: dict[str, np.ndarray]) -> list[Check]:
    """Both inprod modes of mocapfda against R's outputs, one Check per quantity."""
    from crosscheck.agreement import max_rel_diff

    checks: list[Check] = []
    outputs: dict[str, dict[str, np.ndarray]] = {}
    for mode in ("exact", "r"):
        try:
            outputs[mode] = py_fdops_case(case, inputs, mode)
        except Exception as exc:  # noqa: BLE001 - a crash is a failed check, reported with its message
            checks.append(Check.raised(case.name, "all", mode, exc))
    for mode, py_out in outputs.items():
        for quantity, theirs in r_out.items():
            if quantity.startswith(_INPUT):
                continue
            tol, why = fdops_tolerance(case, quantity, mode)
            if quantity not in py_out:
                checks.append(Check.missing(case.name, quantity, mode, "mocapfda did not produce it", tol))
                continue
            if mode == "exact" and "r" in outputs:
                own = max_rel_diff(py_out[quantity], outputs["r"][quantity])
                why += f" [mocapfda exact vs its r mode: {own:.1e}]"
            ours = py_out[quantity]
            checks.append(
                compare_quantity(
                    case.name,
                    quantity,
                    mode,
                    ours,
                    theirs.reshape(ours.shape) if theirs.size == ours.size else theirs,
                    tol,
                    why,
                )
            )
    return checks


# --------------------------------------------------------------- fixtures


def record_fdops(out: str | Path = FDOPS_DIR) -> Path:
    """Run R on every case and save inputs + outputs (``crosscheck.store`` format)."""
    from crosscheck.rbridge import get_session
    from crosscheck.store import save_fixtures

    session = get_session(require_fda=True)
    recorded = []
    for case in FDOPS_CASES:
        inputs = fdops_inputs(case)
        r_out = r_fdops_case(case, inputs)
        r_out.update({_INPUT + k: v for k, v in inputs.items()})
        recorded.append((case, None, r_out))
    return save_fixtures(out, session.versions.as_dict(), recorded)  # type: ignore[arg-type]


def load_fdops_fixtures(
    directory: str | Path = FDOPS_DIR,
) -> tuple[dict[str, str | None], str, dict[str, tuple[dict[str, np.ndarray], dict[str, np.ndarray]]]]:
    """(versions, recording date, {case: (inputs, R outputs)}) of the recorded cases."""
    from crosscheck.store import load_fixtures

    fx = load_fixtures(directory, cases=FDOPS_CASES)  # type: ignore[arg-type]
    cases = {}
    for name, rec in fx.cases.items():
        inputs = {k[len(_INPUT) :]: v for k, v in rec.r_outputs.items() if k.startswith(_INPUT)}
        r_out = {k: v for k, v in rec.r_outputs.items() if not k.startswith(_INPUT)}
        cases[name] = (inputs, r_out)
    return fx.versions, fx.recorded, cases
