"""Registration cases: ``landmarkreg`` and ``register.fd`` in R fda and in mocapfda.

Each case simulates curves from a seed (gait-like knee cycles with a toe-off
landmark, growth-like velocity curves on an irregular age design, periodic
hip-like cycles with phase shifts), smooths them with the same basis on both
sides and registers them. The data are SIMULATED here (nothing of fda's
datasets is used or stored). Outputs are compared as R's coefficient arrays.

Tolerances (``inprod="r"``)
---------------------------
mocapfda ports R's optimisers step for step (``smooth.morph``'s Newton
iteration and line search; ``register.fd``'s Newton steps on R's expected
Hessian with its ``stepit`` line search), so both sides take the same steps
and stop at the same iteration. What is left is rounding amplified by the
conditioning of the steps, which depends on how well the data pin W down:
``smooth.morph`` solves with a Gauss-Newton Hessian of rank (number of
landmarks) in W's (nbasis - 1)-dimensional space, regularised only by the
W penalty; with R's ``lambda = 1e-10`` 1e-16 differences in the sums grow to
about 2e-9 in W's coefficients (measured on the ``landmarkreg`` doctest
curves; the registered curves, which see W only through h, 2e-10). On the
cases below the measured differences are 1e-14..5e-12 (``python -m crosscheck
parity`` lists them). The tolerance, :data:`R_TOL` = 1e-8, covers the badly
conditioned default; it holds only while no comparison inside the optimiser
(a line-search branch, the stopping test) falls within rounding of its
threshold, which would send the two runs down different paths.

``inprod="exact"`` changes only how penalty matrices are integrated. Where
the W basis has interior knots R's penalties are exact too and the exact mode
is held to the same tolerance; where it has none (R's ``landmarkreg``
default for two landmarks, and the 4-function W of R's own ``register.fd``
example) R's ``eval.penalty`` uses the penalty of the monomials instead (see
``mocapfda/rfda/_rmode.py``), a different criterion, and the exact mode is
not compared with R (the measured distance is in ``docs/skfda_to_r.md``).

Examples
--------
>>> case = REGISTRATION_CASES_BY_NAME["landmark_gait_knee"]
>>> inp = make_registration_inputs(case)
>>> inp["y"].shape, inp["ximarks"].shape
((101, 6), (6, 2))
>>> bool((make_registration_inputs(case)["y"] == inp["y"]).all())  # seeded
True
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from crosscheck.agreement import Check, max_rel_diff
from mocapfda._seeds import as_generator

__all__ = [
    "FIXTURE_DIR",
    "PORTING_SCRIPT_R",
    "REGISTRATION_CASES",
    "REGISTRATION_CASES_BY_NAME",
    "R_TOL",
    "RegistrationCase",
    "load_registration_fixtures",
    "make_registration_inputs",
    "porting_inputs",
    "py_registration_case",
    "r_porting_script",
    "r_registration_case",
    "record_porting_fixture",
    "record_registration_fixtures",
    "registration_checks",
]

FIXTURE_DIR = Path(__file__).resolve().parent / "fixtures" / "registration"
R_TOL = 1e-8


@dataclass(frozen=True)
class RegistrationCase:
    """One registration case.

    ``kind`` is ``"landmarkreg"`` or ``"register_fd"``; ``design`` the
    simulation (``"gait_knee"``, ``"growth_velocity"``, ``"gait_hip_periodic"``);
    ``basis`` (kind, nbasis, norder) of the curves (``"breaks"`` nbasis 0: the
    design's points as breaks); ``smooth_lambda`` with ``D^2``; ``w`` the W
    basis (nbasis, norder, lambda with ``D^2``), ``None`` for R's default;
    ``exact_comparable`` False where R's W penalty is the monomial one.
    """

    name: str
    kind: str
    design: str
    seed: int
    n_curves: int
    basis: tuple[str, int, int]
    smooth_lambda: float
    w: tuple[int, int, float] | None
    options: dict[str, Any] = field(default_factory=dict)
    exact_comparable: bool = True

    def settings(self) -> dict[str, Any]:
        """The case as plain data."""
        return json.loads(json.dumps(asdict(self)))

    def describe(self) -> str:
        """One line for the report."""
        w = "R's default W" if self.w is None else f"W B-spline({self.w[0]}, order {self.w[1]}), lambda={self.w[2]:g}"
        opts = ", ".join(f"{k}={v}" for k, v in self.options.items())
        return (
            f"{self.kind} on simulated {self.design.replace('_', ' ')} curves ({self.n_curves}, seed {self.seed}), "
            f"{w}{', ' + opts if opts else ''}"
            + (
                ""
                if self.exact_comparable
                else "; exact mode not compared (R penalises this W with the monomials' penalty)"
            )
        )

    def quantities(self) -> tuple[str, ...]:
        """Names of the compared outputs."""
        if self.kind == "landmarkreg":
            return ("regfd", "warpfd", "warpinvfd", "Wfd")
        return ("regfd", "warpfd", "Wfd", "shift") if self.options.get("periodic") else ("regfd", "warpfd", "Wfd")


REGISTRATION_CASES: tuple[RegistrationCase, ...] = (
    # R's default WfdPar (4 cubic B-splines, no interior knots): monomial penalty in R
    RegistrationCase(
        "landmark_gait_knee", "landmarkreg", "gait_knee", 11, 6, ("bspline", 23, 4), 0.0, None, exact_comparable=False
    ),
    # W and inverse-W bases with interior knots (WfdPar0 = WfdPar): R's penalties are exact
    RegistrationCase("landmark_gait_knee_w7", "landmarkreg", "gait_knee", 12, 5, ("bspline", 23, 4), 0.0, (7, 4, 1e-2)),
    # R's own register.fd example settings (4-function W, lambda 0.01) on growth-like velocities
    RegistrationCase(
        "register_growth_velocity",
        "register_fd",
        "growth_velocity",
        13,
        3,
        ("breaks", 0, 6),
        1e-2,
        (4, 4, 1e-2),
        exact_comparable=False,
    ),
    RegistrationCase(
        "register_gait_knee_crit1",
        "register_fd",
        "gait_knee",
        14,
        4,
        ("bspline", 23, 4),
        0.0,
        (6, 4, 1e-4),
        {"crit": 1},
    ),
    RegistrationCase(
        "register_gait_hip_periodic",
        "register_fd",
        "gait_hip_periodic",
        15,
        4,
        ("fourier", 15, 0),
        0.0,
        None,
        {"periodic": True},
    ),
)
REGISTRATION_CASES_BY_NAME = {c.name: c for c in REGISTRATION_CASES}

# An irregular age design like a longitudinal growth study (quarterly, then yearly, then half-yearly)
_AGES = np.r_[1.0, 1.25, 1.5, 1.75, np.arange(2.0, 8.0), np.arange(8.0, 18.01, 0.5)]


def _pchip_warp(knots_x: np.ndarray, knots_y: np.ndarray, t: np.ndarray) -> np.ndarray:
    from scipy.interpolate import PchipInterpolator

    return PchipInterpolator(knots_x, knots_y)(t)


def make_registration_inputs(case: RegistrationCase, seed: int | None = None) -> dict[str, np.ndarray]:
    """Simulated inputs in R's layout: ``argvals``, ``y`` (points x curves), landmarks for landmarkreg."""
    rng = as_generator(case.seed if seed is None else seed)
    n = case.n_curves
    if case.design == "gait_knee":
        t = np.linspace(0.0, 100.0, 101)

        def knee(u: np.ndarray) -> np.ndarray:  # loading-response bump, swing peak at 72 %
            return 5 + 12 * np.exp(-(((u - 15) / 8) ** 2)) + 55 * np.exp(-(((u - 72) / 11) ** 2))

        toe_off = rng.uniform(56, 64, n)
        peak = toe_off + rng.uniform(9, 15, n)
        y = np.empty((t.size, n))
        for i in range(n):
            # curve time -> template time, through (toe-off_i, 60) and (peak_i, 72)
            g = _pchip_warp(np.r_[0, toe_off[i], peak[i], 100], np.r_[0, 60, 72, 100], t)
            y[:, i] = knee(g) * rng.uniform(0.9, 1.1) + rng.normal(0, 0.5, t.size)
        return {"argvals": t, "y": y, "ximarks": np.c_[toe_off, peak], "x0marks": np.array([60.0, 72.0])}
    if case.design == "growth_velocity":
        a = _AGES
        phv = rng.uniform(12.5, 15.0, n)
        y = np.empty((a.size, n))
        for i in range(n):
            v = 18 * np.exp(-(a - 1) / 1.2) + 6 - 0.25 * a
            v += rng.uniform(5, 8) * np.exp(-(((a - phv[i]) / 1.1) ** 2))
            v *= 1 / (1 + np.exp((a - phv[i] - 2.5) / 0.6))
            y[:, i] = v + rng.normal(0, 0.2, a.size)
        return {"argvals": a, "y": y}
    if case.design == "gait_hip_periodic":
        t = np.linspace(0.0, 100.0, 101)
        shifts = rng.uniform(-6, 6, n)
        y = np.empty((t.size, n))
        for i in range(n):
            u = 2 * np.pi * (t - shifts[i]) / 100
            y[:, i] = 20 * np.sin(u) + rng.uniform(8, 12) * np.sin(2 * u + 1) + 5 * np.cos(3 * u)
            y[:, i] += rng.normal(0, 0.3, t.size)
        return {"argvals": t, "y": y}
    raise ValueError(f"unknown design {case.design!r}")


# ---------------------------------------------------------------------------
# R side
# ---------------------------------------------------------------------------

_R_CODE = """
function(argvals, y, bkind, nbasis, norder, slambda, wnbasis, wnorder, wlambda,
         kind, ximarks, x0marks, periodic, crit) {
  argvals <- as.vector(argvals)
  rng <- range(argvals)
  basis <- if (bkind == "fourier") create.fourier.basis(rng, nbasis) else
           if (bkind == "breaks") create.bspline.basis(rng, norder = norder, breaks = argvals) else
           create.bspline.basis(rng, nbasis, norder)
  par <- if (slambda > 0) fdPar(basis, 2, slambda) else basis
  fdobj <- smooth.basis(argvals, y, par)$fd
  WP <- NULL
  if (wnbasis > 0) {
    wb <- create.bspline.basis(rng, wnbasis, wnorder)
    WP <- fdPar(fd(matrix(0, wnbasis, 1), wb), 2, wlambda)
  }
  if (kind == "landmarkreg") {
    out <- utils::capture.output(reg <- landmarkreg(fdobj, ximarks, as.vector(x0marks), WfdPar = WP,
                                                    WfdPar0 = WP))
    return(list(regfd = reg$regfd$coefs, warpfd = reg$warpfd$coefs,
                warpinvfd = reg$warpinvfd$coefs, Wfd = reg$Wfd$coefs))
  }
  out <- utils::capture.output(reg <- register.fd(mean.fd(fdobj), fdobj, WP, dbglev = 0,
                                                  periodic = periodic, crit = crit))
  list(regfd = reg$regfd$coefs, warpfd = reg$warpfd$coefs, Wfd = reg$Wfd$coefs,
       shift = reg$shift)
}
"""


def _r_args(case: RegistrationCase, inputs: dict[str, np.ndarray]) -> dict[str, Any]:
    bkind, nbasis, norder = case.basis
    wnb, wno, wlam = case.w if case.w is not None else (0, 0, 0.0)
    return {
        "argvals": inputs["argvals"],
        "y": inputs["y"],
        "bkind": bkind,
        "nbasis": nbasis,
        "norder": norder,
        "slambda": case.smooth_lambda,
        "wnbasis": wnb,
        "wnorder": wno,
        "wlambda": wlam,
        "kind": case.kind,
        "ximarks": inputs.get("ximarks", np.zeros((1, 1))),
        "x0marks": inputs.get("x0marks", np.zeros(1)),
        "periodic": bool(case.options.get("periodic", False)),
        "crit": int(case.options.get("crit", 2)),
    }


def r_registration_case(case: RegistrationCase, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """R fda's outputs (needs R with fda; raises RUnavailable otherwise)."""
    from crosscheck.rbridge import get_session

    out = get_session(require_fda=True)(_R_CODE, **_r_args(case, inputs))
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


# ---------------------------------------------------------------------------
# mocapfda side
# ---------------------------------------------------------------------------


def py_registration_case(case: RegistrationCase, inputs: dict[str, np.ndarray], inprod: str) -> dict[str, np.ndarray]:
    """The same steps in mocapfda, same keys and layout as :func:`r_registration_case`."""
    from mocapfda import rfda

    t = np.asarray(inputs["argvals"], float)
    rng = (float(t[0]), float(t[-1]))
    bkind, nbasis, norder = case.basis
    basis: Any
    if bkind == "fourier":
        basis = rfda.create_fourier_basis(rng, nbasis)
    elif bkind == "breaks":
        basis = rfda.create_bspline_basis(rng, norder=norder, breaks=t)
    else:
        basis = rfda.create_bspline_basis(rng, nbasis, norder)
    par = rfda.fdpar(basis, 2, case.smooth_lambda) if case.smooth_lambda > 0 else basis
    fd = rfda.smooth_basis(t, inputs["y"], par, inprod=inprod).fd
    wpar = None
    if case.w is not None:
        wnb, wno, wlam = case.w
        wpar = rfda.fdpar(rfda.create_bspline_basis(rng, wnb, wno), 2, wlam)
    if case.kind == "landmarkreg":
        reg = rfda.landmarkreg(fd, inputs["ximarks"], inputs["x0marks"], wfdpar=wpar, wfdpar0=wpar, inprod=inprod)
        return {k: rfda.coefs_to_r(getattr(reg, k)) for k in ("regfd", "warpfd", "warpinvfd", "Wfd")}
    res = rfda.register_fd(
        rfda.mean_fd(fd),
        fd,
        wpar,
        periodic=bool(case.options.get("periodic", False)),
        crit=int(case.options.get("crit", 2)),
        inprod=inprod,
    )
    out = {k: rfda.coefs_to_r(getattr(res, k)) for k in ("regfd", "warpfd", "Wfd")}
    out["shift"] = res.shift
    return out


# ---------------------------------------------------------------------------
# fixtures and checks
# ---------------------------------------------------------------------------


def record_registration_fixtures(out: str | Path = FIXTURE_DIR) -> Path:
    """Run R on every registration case; write ``index.json`` and one ``.npz`` per case."""
    from crosscheck.rbridge import get_session
    from crosscheck.store import write_index

    session = get_session(require_fda=True)

    def entries() -> Iterator[tuple[str, dict[str, Any], dict[str, object]]]:
        for case in REGISTRATION_CASES:
            inputs = make_registration_inputs(case)
            r_out = r_registration_case(case, inputs)
            arrays = {f"in_{k}": v for k, v in inputs.items()} | {f"r_{k}": v for k, v in r_out.items()}
            yield case.name, arrays, {"settings": case.settings()}

    path = write_index(out, session.versions.as_dict(), entries())
    record_porting_fixture(Path(out) / PORTING_FIXTURE.name)
    return path


def load_registration_fixtures(
    directory: str | Path = FIXTURE_DIR,
) -> tuple[dict[str, str | None], dict[str, tuple[dict[str, np.ndarray], dict[str, np.ndarray]]]]:
    """(versions, {case: (inputs, R outputs)}); a changed case definition asks to re-record."""
    from crosscheck.store import read_index, versions_of

    index, recorded = read_index(directory, REGISTRATION_CASES, "registration fixtures")
    loaded = {}
    for name, (_, _, arrays) in recorded.items():
        inputs = {k[3:]: v for k, v in arrays.items() if k.startswith("in_")}
        loaded[name] = (inputs, {k[2:]: v for k, v in arrays.items() if k.startswith("r_")})
    return versions_of(index), loaded


def _why(case: RegistrationCase, mode: str) -> str:
    if mode == "r":
        return (
            "optimisers ported step by step; rounding amplified by the step conditioning "
            "(smooth.morph: lambda 1e-10 on a rank-deficient Gauss-Newton Hessian)"
        )
    return (
        "nothing numerical differs from R here: the W basis has interior knots, so R's penalties "
        "are exact too; same tolerance as the r mode"
    )


def registration_checks(
    mode: str = "fixtures",
    directory: str | Path = FIXTURE_DIR,
    cases: list[str] | None = None,
    seed: int | None = None,
) -> list[Check]:
    """Checks of every registration case, live (R now; ``seed`` gives fresh inputs) or against the fixtures."""
    names = [c.name for c in REGISTRATION_CASES] if cases is None else list(cases)
    if mode == "live":
        pairs = {}
        for name in names:
            case = REGISTRATION_CASES_BY_NAME[name]
            inputs = make_registration_inputs(case, seed)
            pairs[name] = (inputs, r_registration_case(case, inputs))
    else:
        pairs = load_registration_fixtures(directory)[1]
    checks: list[Check] = []
    for name in names:
        case = REGISTRATION_CASES_BY_NAME[name]
        if name not in pairs:
            checks.append(Check.missing(name, "fixture", "r", "no recorded fixture: re-record", R_TOL))
            continue
        inputs, r_out = pairs[name]
        for inprod in ("r", "exact") if case.exact_comparable else ("r",):
            ours = py_registration_case(case, inputs, inprod)
            for q in case.quantities():
                diff = max_rel_diff(ours[q], r_out[q])
                checks.append(Check(name, q, inprod, diff, R_TOL, bool(diff <= R_TOL), _why(case, inprod)))  # type: ignore[arg-type]
    return checks


# ---------------------------------------------------------------------------
# scikit-fda's registration on the same curves (docs/skfda_to_r.md quotes these numbers)
# ---------------------------------------------------------------------------


def skfda_comparison(directory: str | Path = FIXTURE_DIR) -> dict[str, float]:
    """R's recorded registrations next to scikit-fda's on the same simulated curves.

    Run ``python -c "from crosscheck.cases_registration import skfda_comparison as c; print(c())"``.
    Landmarks: R's ``landmarkreg`` against ``landmark_elastic_registration``
    (keys ``landmark_*``, on ``landmark_gait_knee_w7`` and, with R's default
    W, ``landmark_gait_knee``); shifts: R's ``register.fd(periodic=TRUE)``
    against ``LeastSquaresShiftRegistration`` (keys ``shift_*``, on
    ``register_gait_hip_periodic``). Warp and shift numbers are in % of the cycle.
    """
    import warnings

    from skfda.preprocessing.registration import (
        LeastSquaresShiftRegistration,
        landmark_elastic_registration,
        landmark_elastic_registration_warping,
    )

    from mocapfda import rfda

    _, cases = load_registration_fixtures(directory)
    out: dict[str, float] = {}
    g = np.linspace(0.0, 100.0, 101)
    for name, key in (("landmark_gait_knee_w7", "landmark"), ("landmark_gait_knee", "landmark_default")):
        inputs, r_out = cases[name]
        fd = rfda.smooth_basis(inputs["argvals"], inputs["y"], rfda.create_bspline_basis((0, 100), 23)).fd
        xi, x0 = inputs["ximarks"], inputs["x0marks"]
        r_reg = rfda.eval_fd(g, rfda.fd_from_r(fd.basis, r_out["regfd"]))
        r_warp = rfda.fd_from_r(fd.basis, r_out["warpfd"])
        grid = fd.to_grid(g)
        sk_warp = landmark_elastic_registration_warping(grid, xi, location=x0).data_matrix[..., 0].T
        sk_reg = landmark_elastic_registration(grid, xi, location=x0).data_matrix[..., 0].T
        sk_at = np.column_stack([np.interp(x0, g, sk_warp[:, i]) for i in range(xi.shape[0])]).T
        out[f"{key}_warp_max_abs_diff"] = float(np.abs(rfda.eval_fd(g, r_warp) - sk_warp).max())
        out[f"{key}_registered_rel_diff"] = max_rel_diff(sk_reg, r_reg)
        out[f"{key}_r_landmark_miss"] = float(np.abs(rfda.eval_fd(x0, r_warp).T - xi).max())
        out[f"{key}_skfda_landmark_miss"] = float(np.abs(sk_at - xi).max())
    inputs, r_out = cases["register_gait_hip_periodic"]
    fd = rfda.smooth_basis(inputs["argvals"], inputs["y"], rfda.create_fourier_basis((0, 100), 15)).fd
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        runs: dict[str, Any] = {
            "default": LeastSquaresShiftRegistration(extrapolation="periodic"),
            "converged": LeastSquaresShiftRegistration(extrapolation="periodic", max_iter=200, tol=1e-10),
            "fixed_target": LeastSquaresShiftRegistration(
                template=rfda.mean_fd(fd), extrapolation="periodic", max_iter=200, tol=1e-10
            ),
        }
        deltas = {}
        for k, reg in runs.items():
            reg.fit_transform(fd)
            deltas[k] = np.asarray(reg.deltas_, float)
    r_shift = np.asarray(r_out["shift"], float).ravel()
    r_crit1 = rfda.register_fd(rfda.mean_fd(fd), fd, periodic=True, crit=1, inprod="r")
    rng = as_generator(REGISTRATION_CASES_BY_NAME["register_gait_hip_periodic"].seed)
    truth = rng.uniform(-6, 6, REGISTRATION_CASES_BY_NAME["register_gait_hip_periodic"].n_curves)

    def centred(v: np.ndarray) -> np.ndarray:  # shifts are defined up to a common phase
        return v - v.mean()

    out["shift_r_vs_skfda_default"] = float(np.abs(centred(r_shift) - centred(deltas["default"])).max())
    out["shift_r_crit1_vs_skfda_fixed_target"] = float(
        np.abs(centred(r_crit1.shift) - centred(deltas["fixed_target"])).max()
    )
    out["shift_skfda_converged_common_drift"] = float(abs(deltas["converged"].mean()))
    out["shift_r_vs_truth"] = float(np.abs(centred(r_shift) - centred(truth)).max())
    out["shift_skfda_default_vs_truth"] = float(np.abs(centred(deltas["default"]) - centred(truth)).max())
    # R's periodic register.fd also warps (W linear): slope of h at the ends, 1 for a pure shift
    w = rfda.fd_from_r(rfda.create_bspline_basis((0, 100), 2, 2), np.asarray(r_out["Wfd"], float))
    out["shift_r_warp_W_slope_max"] = float(np.abs(np.diff(rfda.coefs_to_r(w), axis=0)).max())
    return out


# ---------------------------------------------------------------------------
# the "Porting an R fda script" vignette: one R analysis, recorded with the cases above
# ---------------------------------------------------------------------------

PORTING_CASE = RegistrationCase("porting_script", "script", "gait_knee", 21, 10, ("bspline", 23, 4), 10.0, (7, 4, 1e-2))

# The R script of vignettes/porting_r_script.py, as an R user writes it (written for this project).
PORTING_SCRIPT_R = """function(argvals, y, ximarks, x0marks) {
  argvals <- as.vector(argvals); x0marks <- as.vector(x0marks)
  # 1. smooth the knee cycles: cubic B-splines, roughness penalty on the acceleration
  basis    <- create.bspline.basis(c(0, 100), nbasis = 23, norder = 4)
  fdParobj <- fdPar(basis, Lfdobj = 2, lambda = 10)
  fit      <- smooth.basis(argvals, y, fdParobj)
  kneefd   <- fit$fd
  rms      <- sqrt(colMeans((y - eval.fd(argvals, kneefd))^2))   # what plotfit.fd prints
  # 2. landmark registration: toe-off to 60 %, swing peak to 72 %
  Wbasis <- create.bspline.basis(c(0, 100), 7)
  WfdPar <- fdPar(fd(matrix(0, 7, 1), Wbasis), 2, 1e-2)  # fdPar(Wbasis) would start from 7 curves
  log    <- capture.output(reg <- landmarkreg(kneefd, ximarks, x0marks, WfdPar = WfdPar, WfdPar0 = WfdPar))
  regfd  <- reg$regfd
  velfd  <- deriv.fd(regfd, 1)                                     # knee angular velocity, deg / %
  # 3. functional PCA before and after registration
  pca0 <- pca.fd(kneefd, nharm = 3)
  pca  <- pca.fd(regfd, nharm = 3)
  # 4. what plot.pca.fd(pca) draws: the mean +- 2 sqrt(eigenvalue) x harmonic at 128 points
  x     <- seq(0, 100, length = 128)
  meanv <- as.vector(eval.fd(x, pca$meanfd))
  harmv <- eval.fd(x, pca$harmonics)
  fac   <- 2 * sqrt(pca$values[1:3])
  list(coefs = kneefd$coefs, df = fit$df, gcv = fit$gcv, rms = rms,
       regcoefs = regfd$coefs, warpcoefs = reg$warpfd$coefs, velcoefs = velfd$coefs,
       values0 = pca0$values, varprop0 = pca0$varprop,
       values = pca$values, varprop = pca$varprop, harmonics = pca$harmonics$coefs,
       scores = pca$scores, plot_plus = meanv + harmv %*% diag(fac), plot_minus = meanv - harmv %*% diag(fac))
}"""

PORTING_FIXTURE = FIXTURE_DIR / "porting_script.npz"


def porting_inputs() -> dict[str, np.ndarray]:
    """The simulated knee cycles of the vignette (seeded)."""
    return make_registration_inputs(PORTING_CASE)


def r_porting_script(inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Run :data:`PORTING_SCRIPT_R` in R now (needs R with fda)."""
    from crosscheck.rbridge import get_session

    keep = {k: inputs[k] for k in ("argvals", "y", "ximarks", "x0marks")}
    out = get_session(require_fda=True)(PORTING_SCRIPT_R, **keep)
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def record_porting_fixture(path: str | Path = PORTING_FIXTURE) -> Path:
    """Record the vignette's R outputs (with its inputs) in one ``.npz``."""
    inputs = porting_inputs()
    r_out = r_porting_script(inputs)
    arrays: dict[str, Any] = {f"in_{k}": v for k, v in inputs.items()} | {f"r_{k}": v for k, v in r_out.items()}
    np.savez_compressed(path, **arrays)
    return Path(path)
