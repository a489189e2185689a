# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Validating mocapfda against R's fda package
#
# **The question.** You have an R fda analysis (smooth the curves, choose λ by GCV, run `pca.fd`) and
# you want to run it in Python. Will the Python numbers be R's, and where they are not, does the
# difference change anything a statistician would report?
#
# **The answer, in short.** With `inprod="r"` mocapfda reproduces R fda 6.3.0 to rounding. With the
# default `inprod="exact"` it integrates exactly where R integrates numerically, so it differs from R
# by R's own integration error: about 1e-6 to 1e-3 relative, far below the sampling variability of any
# quantity here. The last section puts that in the units of an analysis (degrees of a filtered curve).
#
# **How to read this page.** Each section asks one question a statistician porting an R analysis
# would ask, answers it in one sentence, and prints the number that supports the answer (a line
# starting `answer:`), computed from the same ten robot-arm curves on both sides. The R line and
# the Python line stand side by side. Four things explain every difference:
#
# * **numerical inner products**: R integrates most inner products with a Romberg iteration that
#   stops at a relative change of 1e-4; mocapfda integrates exactly by default;
# * **the `inprod` switch**: `inprod="r"` makes mocapfda run R's numerical scheme, so that R's numbers
#   come back to rounding;
# * **1/N**: `pca.fd` divides by N (not N − 1), and so does `pca_fd`;
# * **signs**: both apply R's sign rule to the harmonics, so nothing is flipped after the fact.
#
# R runs live (through the `crosscheck` harness's rpy2 bridge) when R and fda are installed, and
# otherwise the page uses R outputs recorded with the same harness and says so. The R code is plain
# text written for this page. `MOCAPFDA_VIGNETTE_R=off` shows the recorded path on a machine with R.
# The harness's every case and tolerance, for maintainers, are the next page, *The parity harness*.

# %%
import importlib.util
import sys
from pathlib import Path

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
    from vignettes._rside import max_rel_diff, r_live
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home
    from _rside import max_rel_diff, r_live

if importlib.util.find_spec("crosscheck") is None:
    # `python vignettes/validating_against_r.py` puts vignettes/, not the checkout, first on sys.path;
    # crosscheck lives at the top of the checkout (a notebook kernel started there finds it already)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from crosscheck.agreement import compare_quantity
from crosscheck.cases import FIT_CASES_BY_NAME
from crosscheck.rbridge import get_session
from crosscheck.store import load_fixtures
from mocapfda import rfda
from mocapfda.experiments.robot_arm import robot_arm_session_curves

pd.set_option("display.width", 140)
MODES = ("exact", "r")


def flipped_harmonics(ours, theirs) -> list[int]:
    """Harmonics (1-based columns of R's layout) that match R better with the opposite sign."""
    ours, theirs = np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float)
    return [
        k + 1
        for k in range(ours.shape[1])
        if np.abs(ours[:, k] + theirs[:, k]).max() < np.abs(ours[:, k] - theirs[:, k]).max()
    ]


LIVE, why = r_live()
fixtures = load_fixtures()


def run_r(code: str, fixture_case: str, keys: tuple[str, ...], **args) -> dict[str, np.ndarray]:
    """Run an R function live through the harness, or return the recorded outputs of a case."""
    if LIVE:
        out = get_session(require_fda=True).function(code)(**args)
        return {k: np.asarray(out[k], dtype=float) for k in keys}
    recorded = fixtures.cases[fixture_case].r_outputs
    return {k: np.asarray(recorded[k], dtype=float) for k in keys}


# %% [markdown]
# ## 1. Which curves do both sides see?
# **Answer:** the inputs recorded for the harness's case `robot2cm_fourier21_pen`; the curves
# regenerated here from its seed agree with them to the printed amount, and both sides then get
# the recorded arrays bit for bit.
#
# Ten sessions of the robot arm with every marker moved by 2 cm (`robot_arm_session_curves`), each
# reduced to its mean flexion cycle on 101 points. These are the inputs of the harness's case
# `robot2cm_fourier21_pen` (same seed), so the recorded R outputs belong to these numbers; the cell
# checks that. R's layout is points × curves.

# %%
case = FIT_CASES_BY_NAME["robot2cm_fourier21_pen"]
print("case:", case.name, "-", case.describe())
curves = robot_arm_session_curves(2.0, n_sessions=10, seed=case.seed)
argvals, y = curves.argvals, np.ascontiguousarray(curves.sessions.T)
recorded_y = fixtures.cases[case.name].inputs.y
print(f"y {y.shape} (points x curves); max |y - recorded inputs| = {np.abs(y - recorded_y).max():.1e} deg")
print(f"answer: the regenerated curves are within {np.abs(y - recorded_y).max():.0e} deg of the recorded inputs")
# Both sides get the recorded arrays, so that live R, recorded R and mocapfda all see the same bits
# (same seed, but kinematics code changed since the recording may move the last bits).
y = recorded_y

# %% [markdown]
# ## 2. Does `smooth_basis` give R's coefficients?
# **Answer:** with `inprod="r"`, to rounding; with the exact default, to R's own error in the
# penalty matrix, which the second cell measures against a closed form that neither package computes.
#
# A Fourier basis of 21 functions on [0, 100], penalised by R's default operator for a Fourier basis
# (harmonic acceleration, `(2π/100)² D + D³`), lambda = 100.
#
# | R | mocapfda |
# |---|---|
# | `basis <- create.fourier.basis(c(0, 100), 21)` | `basis = rfda.create_fourier_basis((0, 100), 21)` |
# | `fit <- smooth.basis(argvals, y, fdPar(basis, lambda = 100))` | `fit = rfda.smooth_basis(argvals, y, rfda.fdpar(basis, lambda_=100))` |
# | `fit$fd$coefs`, `fit$df`, `fit$gcv` | `rfda.coefs_to_r(fit.fd)`, `fit.df`, `fit.gcv` |

# %%
R_SMOOTH = """
function(argvals, y, lam) {
  # numpy vectors arrive with a dim attribute, which fda's checks reject
  argvals <- as.vector(argvals)
  basis <- create.fourier.basis(c(0, 100), 21)
  fit <- smooth.basis(argvals, y, fdPar(basis, lambda = lam))
  list(coefs = unname(fit$fd$coefs), df = fit$df, gcv = unname(fit$gcv))
}
"""
r_fit = run_r(R_SMOOTH, case.name, ("coefs", "df", "gcv"), argvals=argvals, y=y, lam=case.smooth_lambda)

basis = rfda.create_fourier_basis((0.0, 100.0), 21)
fits = {
    mode: rfda.smooth_basis(argvals, y, rfda.fdpar(basis, lambda_=case.smooth_lambda), inprod=mode) for mode in MODES
}
ours = {mode: {"coefs": rfda.coefs_to_r(f.fd), "df": f.df, "gcv": f.gcv} for mode, f in fits.items()}

smooth_table = pd.DataFrame(
    {f"rel diff, inprod='{m}'": {q: max_rel_diff(np.atleast_1d(ours[m][q]), r_fit[q]) for q in r_fit} for m in MODES}
)
print(f"df: R {float(r_fit['df'][0]):.12f} | exact {fits['exact'].df:.12f} | r {fits['r'].df:.12f}")
print(smooth_table.to_string(float_format=lambda v: f"{v:.1e}"))

# %% [markdown]
# The fit is `c = (Φ'Φ + λR)⁻¹ Φ'y`. `Φ` holds basis values, identical on both sides; the penalty
# matrix `R` is where the two exact-mode numbers part. Harmonic acceleration is not a plain
# derivative, so R's `eval.penalty` integrates it numerically, while `mocapfda` has its closed form.
# For this orthonormal Fourier basis on [0, 1] the closed form is easy to write down independently:
# `L sin(kωt) = ω³ k (1 − k²) cos(kωt)`, so the penalty is diagonal with entries `ω⁶ k² (k² − 1)²`
# (twice for each k, sine and cosine; 0 for the constant). The harness records R's matrix for 19
# functions on [0, 1]:

# %%
R_PENALTY = """
function(nbasis) {
  basis <- create.fourier.basis(c(0, 1), nbasis)
  list(penalty_default = eval.penalty(basis, fdPar(basis)$Lfd))
}
"""
r_pen = run_r(R_PENALTY, "basis_fourier19", ("penalty_default",), nbasis=19)["penalty_default"]
omega = 2 * np.pi
k = np.repeat(np.arange(1, 10), 2)
closed_form = np.diag(np.r_[0.0, omega**6 * k**2 * (k**2 - 1) ** 2])
basis19 = rfda.create_fourier_basis((0.0, 1.0), 19)
ours_pen = {m: rfda.eval_penalty(basis19, rfda.fdpar(basis19).lfd, inprod=m) for m in MODES}
print(f"R's eval.penalty vs the closed form:      {max_rel_diff(r_pen, closed_form):.1e}  <- R's integration error")
print(f"mocapfda exact vs the closed form:        {max_rel_diff(ours_pen['exact'], closed_form):.1e}")
print(f"mocapfda inprod='r' vs R's eval.penalty:  {max_rel_diff(ours_pen['r'], r_pen):.1e}")
print(
    f"answer: coefficients, df and GCV within {smooth_table.iloc[:, 1].max():.0e} of R (inprod='r') and "
    f"{smooth_table.iloc[:, 0].max():.0e} (exact); R's penalty matrix is {max_rel_diff(r_pen, closed_form):.0e} "
    "from the closed form, ours exact"
)

# %% [markdown]
# ## 3. Does GCV choose R's λ?
# **Answer:** the same λ to a few 1e-4 in log10 units, and it matters little which: the criterion is
# nearly flat over four decades of λ (the `answer:` line and the figure).
#
# R's `smooth.basis` returns the per-curve GCV, `(SSE_i / n) / ((n − df)/n)²`; R's `lambda2gcv`
# returns that same per-curve vector at `lambda = 10^log10lambda`, and so does mocapfda's. A search
# minimises the sum over curves, `sum(lambda2gcv(...))`. R has no optimiser for lambda (users scan a
# grid, or call `optimize`); mocapfda's `optimise_lambda` scans a grid and refines with Brent's
# method. mocapfda's `lambda2gcv` also accepts a whole grid at once (one row per lambda).
#
# | R | mocapfda |
# |---|---|
# | `lambda2gcv(2, argvals, y, fdPar(basis))` | `rfda.lambda2gcv(2, argvals, y, rfda.fdpar(basis))` |
# | `sapply(grid, function(l) sum(lambda2gcv(l, argvals, y, fdPar(basis))))` | `rfda.lambda2gcv(grid, argvals, y, rfda.fdpar(basis)).sum(axis=1)` |
# | `optimize(function(l) sum(lambda2gcv(l, argvals, y, fdPar(basis))), c(-2, 5))` | `rfda.optimise_lambda(argvals, y, rfda.fdpar(basis), bounds=(-2, 5))` |

# %%
per_curve = {m: fits[m].gcv for m in MODES}
print(
    f"per-curve GCV at lambda = 100: rel diff exact {max_rel_diff(per_curve['exact'], r_fit['gcv']):.1e}, "
    f"r {max_rel_diff(per_curve['r'], r_fit['gcv']):.1e}"
)
ours_at_2 = rfda.lambda2gcv(2.0, argvals, y, rfda.fdpar(basis), inprod="r")
print(
    f"lambda2gcv(2) per curve, as R's: rel diff to R's smooth.basis gcv {max_rel_diff(ours_at_2, r_fit['gcv']):.1e}; "
    f"their sum, R {r_fit['gcv'].sum():.10e} | mocapfda {ours_at_2.sum():.10e}"
)

grid = np.linspace(-2.0, 5.0, 29)
ours_gcv = {m: rfda.lambda2gcv(grid, argvals, y, rfda.fdpar(basis), inprod=m).sum(axis=1) for m in MODES}
best = {m: rfda.optimise_lambda(argvals, y, rfda.fdpar(basis), bounds=(-2.0, 5.0), inprod=m) for m in MODES}
R_GCV = """
function(argvals, y, grid) {
  argvals <- as.vector(argvals)
  par <- fdPar(create.fourier.basis(c(0, 100), 21))
  total <- function(l) sum(lambda2gcv(l, argvals, y, par))
  best <- optimize(total, c(-2, 5))
  list(gcv = sapply(as.vector(grid), total), best_log10 = best$minimum, per_curve_at_2 = lambda2gcv(2, argvals, y, par))
}
"""
if LIVE:
    r_gcv = get_session(require_fda=True).function(R_GCV)(argvals=argvals, y=y, grid=grid)
    print(
        f"R's lambda2gcv(2, ...) returns {np.size(r_gcv['per_curve_at_2'])} numbers (one per curve); "
        f"mocapfda's {ours_at_2.size}, rel diff {max_rel_diff(ours_at_2, np.ravel(r_gcv['per_curve_at_2'])):.1e}"
    )
    scan = pd.DataFrame(
        {
            "log10 lambda": grid,
            "R sum(lambda2gcv)": r_gcv["gcv"],
            **{f"rel diff {m}": np.abs(ours_gcv[m] / r_gcv["gcv"] - 1) for m in MODES},
        }
    )
    print(scan.iloc[::4].to_string(index=False, float_format=lambda v: f"{v:.3e}"))
    print(
        f"optimum log10 lambda: R optimize {np.ravel(r_gcv['best_log10'])[0]:.4f} | mocapfda exact "
        f"{best['exact'].log10_lambda:.4f} | r {best['r'].log10_lambda:.4f}"
    )
else:
    r_gcv = None
    print(
        "skipped: the R GCV scan needs live R (fixtures hold R's per-curve GCV at lambda = 100 only, "
        "compared above); showing mocapfda's scan alone"
    )
    print(f"optimum log10 lambda: mocapfda exact {best['exact'].log10_lambda:.4f} | r {best['r'].log10_lambda:.4f}")

inside = (grid >= -2) & (grid <= 2)
flat = 100 * (ours_gcv["r"][inside].max() / ours_gcv["r"][inside].min() - 1)
print(
    f"total GCV over log10 lambda in [-2, 2]: max/min - 1 = {flat:.1f} % (inprod='r', i.e. R's numbers); "
    f"over the whole scan [-2, 5]: {100 * (ours_gcv['r'].max() / ours_gcv['r'].min() - 1):.0f} %"
)

shown = grid <= 3  # beyond, the oversmoothed fits' GCV climbs by orders of magnitude and flattens the rest
fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
if r_gcv is not None:
    axes[0].plot(
        grid[shown],
        np.asarray(r_gcv["gcv"], dtype=float)[shown],
        "o",
        ms=7,
        mfc="none",
        color="k",
        label="R sum(lambda2gcv)",
    )
for m, style in zip(MODES, ("-", "--")):
    axes[0].plot(grid[shown], ours_gcv[m][shown], style, label=f"mocapfda, inprod='{m}'")
    if r_gcv is not None:
        axes[1].semilogy(
            grid, np.maximum(np.abs(ours_gcv[m] / r_gcv["gcv"] - 1), 1e-17), style, marker=".", label=f"inprod='{m}'"
        )
axes[0].axvline(best["exact"].log10_lambda, color="grey", ls=":", label="optimise_lambda")
axes[0].set(
    xlabel="log10 lambda",
    ylabel="total GCV (deg²)",
    ylim=(0, 1.2 * ours_gcv["r"][shown].max()),
    title="GCV over lambda (linear axis, log10 lambda <= 3)",
)
axes[0].legend(fontsize=8)
if r_gcv is not None:
    axes[1].set(xlabel="log10 lambda", ylabel="|mocapfda / R - 1|", title="relative difference from R")
    axes[1].legend(fontsize=8)
else:
    axes[1].bar(list(MODES), [max_rel_diff(per_curve[m], r_fit["gcv"]) for m in MODES], log=True)
    axes[1].set(
        xlabel="inprod mode", ylabel="rel diff of per-curve GCV", title="against the recorded R GCV at lambda = 100"
    )
show()
print(
    f"answer: optimal log10 lambda exact {best['exact'].log10_lambda:.4f} vs R's scheme {best['r'].log10_lambda:.4f} "
    f"(gap {abs(best['exact'].log10_lambda - best['r'].log10_lambda):.1e}); the total GCV varies by {flat:.1f} % "
    "over log10 lambda in [-2, 2]"
)

# %% [markdown]
# On a linear axis the criterion changes by only a few percent over four decades of λ (the line
# above; it rises steeply only beyond log10 λ ≈ 3, where the fit is oversmoothed): the data
# determine λ only weakly, and the filter vignettes' choice of λ = 0 costs nothing measurable
# (the robot-arm and gait vignettes show how little their results depend on λ and the basis).
#
# In exact mode the GCV differs from R by up to ~2e-5 relative, around the optimum: it inherits
# R's penalty-matrix integration error (2e-4, section 2). At small λ the penalty drops out and the
# two sides agree to ~1e-10; at large λ the fit approaches the penalty's null space (constant and
# first harmonic), which that error does not move, and the difference falls again. The optimal
# lambda agrees to 2e-4 in log10 units. In r mode the difference is rounding throughout.
#
# ## 4. Are `pca_fd`'s eigenvalues, harmonics and scores R's?
# **Answer:** yes, to rounding in R's mode; in the exact mode the harmonics differ by ~1e-7 and the
# scores by ~6e-5 relative, R's integration error again (the three subsections say where it comes
# from, why the eigenvalues are R's 1/N ones and why no sign is flipped).
#
# Three harmonics of the smoothed curves, centred, with the harmonics themselves penalised
# (harmonic acceleration, lambda = 10), then R's varimax rotation.
#
# | R | mocapfda |
# |---|---|
# | `pca <- pca.fd(fit$fd, nharm = 3, harmfdPar = fdPar(basis, lambda = 10))` | `pca = rfda.pca_fd(fit.fd, nharm=3, harmfdpar=rfda.fdpar(basis, lambda_=10))` |
# | `pca$values`, `pca$varprop`, `pca$scores` | `pca.values`, `pca.varprop`, `pca.scores` |
# | `pca$harmonics$coefs` | `rfda.coefs_to_r(pca.harmonics)` |
# | `varmx.pca.fd(pca)` | `rfda.varmx_pca_fd(pca)` |

# %%
R_PCA = """
function(argvals, y, smooth_lambda, pca_lambda, nharm) {
  argvals <- as.vector(argvals)
  basis <- create.fourier.basis(c(0, 100), 21)
  fit <- smooth.basis(argvals, y, fdPar(basis, lambda = smooth_lambda))
  pca <- pca.fd(fit$fd, nharm = nharm, harmfdPar = fdPar(basis, lambda = pca_lambda))
  rot <- varmx.pca.fd(pca)
  list(pca_values = pca$values, varprop = pca$varprop, scores = unname(pca$scores),
       harmonics = unname(pca$harmonics$coefs), harmonics_on_grid = unname(eval.fd(argvals, pca$harmonics)),
       varmx_harmonics = unname(rot$harmonics$coefs), varmx_scores = unname(rot$scores))
}
"""
pca_keys = ("pca_values", "varprop", "scores", "harmonics", "harmonics_on_grid", "varmx_harmonics", "varmx_scores")
r_pca = run_r(
    R_PCA,
    case.name,
    pca_keys,
    argvals=argvals,
    y=y,
    smooth_lambda=case.smooth_lambda,
    pca_lambda=case.pca_lambda,
    nharm=case.nharm,
)

pcas, ours_pca = {}, {}
for m in MODES:
    pcas[m] = rfda.pca_fd(fits[m].fd, nharm=case.nharm, harmfdpar=rfda.fdpar(basis, lambda_=case.pca_lambda), inprod=m)
    rot = rfda.varmx_pca_fd(pcas[m])
    ours_pca[m] = {
        "pca_values": pcas[m].values,
        "varprop": pcas[m].varprop,
        "scores": pcas[m].scores,
        "harmonics": rfda.coefs_to_r(pcas[m].harmonics),
        "harmonics_on_grid": rfda.eval_fd(argvals, pcas[m].harmonics),
        "varmx_harmonics": rfda.coefs_to_r(rot.harmonics),
        "varmx_scores": rot.scores,
    }
pca_table = pd.DataFrame(
    {f"rel diff, inprod='{m}'": {q: max_rel_diff(ours_pca[m][q], r_pca[q]) for q in pca_keys} for m in MODES}
)
pca_table["harmonics flipped to match R"] = [
    flipped_harmonics(ours_pca["exact"][q], r_pca[q])
    if q in ("scores", "harmonics", "varmx_harmonics", "varmx_scores")
    else "-"
    for q in pca_keys
]
print(
    "values (first 4): R",
    np.round(r_pca["pca_values"][:4], 4),
    "| mocapfda exact",
    np.round(pcas["exact"].values[:4], 4),
)
print(pca_table.to_string(float_format=lambda v: f"{v:.1e}"))
print(
    f"answer: largest difference {pca_table.iloc[:, 1].max():.0e} (inprod='r'), "
    f"{pca_table.iloc[:, 0].max():.0e} (exact, {pca_table.iloc[:, 0].idxmax()})"
)

# %% [markdown]
# The harmonics overlaid (R thick and translucent, mocapfda dashed), and the pointwise difference
# on a log scale for both modes:

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 3.6))
for j in range(case.nharm):
    line = axes[0].plot(argvals, r_pca["harmonics_on_grid"][:, j], lw=4, alpha=0.35, label=f"R PC{j + 1}")[0]
    axes[0].plot(
        argvals,
        ours_pca["exact"]["harmonics_on_grid"][:, j],
        "--",
        color=line.get_color(),
        lw=1.2,
        label=f"mocapfda PC{j + 1}",
    )
    for m, style in zip(MODES, ("-", ":")):
        d = np.abs(ours_pca[m]["harmonics_on_grid"][:, j] - r_pca["harmonics_on_grid"][:, j])
        axes[1].semilogy(argvals, np.maximum(d, 1e-18), style, color=line.get_color(), label=f"PC{j + 1}, {m}")
axes[0].set(xlabel="cycle (%)", ylabel="harmonic", title="pca.fd harmonics: R and mocapfda")
axes[0].legend(fontsize=7, ncol=2)
axes[1].set(xlabel="cycle (%)", ylabel="|mocapfda - R|", title="difference (solid: exact, dotted: inprod='r')")
axes[1].legend(fontsize=7, ncol=3)
show()

# %% [markdown]
# ### Why does the exact mode differ from R at all?
# `pca.fd` takes the harmonics' metric `G` from `eval.penalty` (closed forms in R), but the
# cross-product `J = inprod(harmonic basis, data basis)` and the scores `inprod(fd, harmonics)` from
# R's numerical `inprod`: a Romberg iteration over the whole interval in one piece, stopping once
# successive refinements change by less than 1e-4 relative. With the same basis on both sides `J`
# should equal `G`; R's `J` is off by its integration error `ΔJ`, and the harmonic coefficients
# inherit about `G⁻¹ΔJ`. For this orthonormal Fourier basis (`G = I`) that is ~1e-6, and the
# harmonics above agree to ~1e-7. The scores are separate Romberg integrals, one per curve and
# harmonic, whose error is set by the 1e-4 stopping rule itself: ~6e-5 here. `inprod="r"` runs R's
# Romberg scheme (same refinements, same stopping rule), and all of it drops to rounding.
#
# The integration error itself, on the simplest inner product of all: the Gram matrix of a cubic
# B-spline basis (20 functions on [0, 1]). An independent exact value: Gauss-Legendre with 4 nodes
# per knot interval integrates the piecewise sextic products exactly, with scipy's B-splines.

# %%
from scipy.interpolate import BSpline

R_GRAM = """
function(nbasis) {
  basis <- create.bspline.basis(c(0, 1), nbasis, 4)
  list(gram_inprod = inprod(basis, basis))
}
"""
r_gram = run_r(R_GRAM, "basis_bspline_cubic20", ("gram_inprod",), nbasis=20)["gram_inprod"]
breaks = np.linspace(0.0, 1.0, 18)
knots = np.r_[[0.0] * 3, breaks, [1.0] * 3]
nodes, weights = np.polynomial.legendre.leggauss(4)
half = np.diff(breaks) / 2
x = (breaks[:-1] + half)[:, None] + half[:, None] * nodes  # (n_intervals, 4)
w = (half[:, None] * weights).ravel()
phi = BSpline.design_matrix(x.ravel(), knots, 3).toarray()
exact_gram = phi.T @ (w[:, None] * phi)
bs20 = rfda.create_bspline_basis((0.0, 1.0), 20, 4)
ours_gram = {m: rfda.inprod(bs20, bs20, inprod=m) for m in MODES}
print(f"R's inprod vs Gauss-Legendre:          {max_rel_diff(r_gram, exact_gram):.1e}  <- R's Romberg error")
print(f"mocapfda exact vs Gauss-Legendre:      {max_rel_diff(ours_gram['exact'], exact_gram):.1e}")
print(f"mocapfda inprod='r' vs R's inprod:     {max_rel_diff(ours_gram['r'], r_gram):.1e}")

equal = int((ours_gram["r"] == r_gram).sum())
print(f"mocapfda inprod='r' equals R's inprod bit for bit in {equal} of {r_gram.size} entries")
print(
    f"answer: R's Romberg integrals are {max_rel_diff(r_gram, exact_gram):.0e} from the exact Gram matrix; "
    "that error, not a different method, is the exact mode's gap"
)

err = np.abs(r_gram - exact_gram)
fig, ax = plt.subplots(figsize=(5.5, 4.2), layout="constrained")
im = ax.imshow(np.log10(np.maximum(err, 1e-17)), cmap="viridis")
ax.set(
    title="R's inprod Gram matrix: |R − exact|",
    xlabel="basis function j",
    ylabel="basis function i",
    xticks=range(0, 20, 4),
    yticks=range(0, 20, 4),
)
fig.colorbar(im, ax=ax, label="log10 |difference| (floor 1e-17)")
show()

# %% [markdown]
# ### Does `pca_fd` divide by N or by N − 1?
# **Answer:** by N, as R does (the brute-force eigenvalues below pick the divisor).
#
# R's `pca.fd` divides the coefficient cross-product by N (`crossprod(...)/nrep`), so its `values`
# are eigenvalues of the covariance operator with divisor N; scikit-fda and `prcomp` report
# divisor N − 1 (factor N/(N−1) = 1.11 for ten curves; see the *From scikit-fda to R conventions*
# vignette). An independent check on R's own numbers for the unpenalised case
# `robot1cm_fourier21_lam0`: the eigenvalues of the discretised covariance of R's smoothed curves
# (R's `eval.fd` values on the 101-point grid; the trapezoidal rule is exact for these periodic
# trigonometric polynomials).

# %%
case0 = FIT_CASES_BY_NAME["robot1cm_fourier21_lam0"]
inputs0 = fixtures.cases[case0.name].inputs  # the recorded arrays, live or not (as in section 1)
R_VALUES = """
function(argvals, y) {
  argvals <- as.vector(argvals)
  fit <- smooth.basis(argvals, y, create.fourier.basis(c(0, 100), 21))
  list(values_on_grid = unname(eval.fd(argvals, fit$fd)), pca_values = pca.fd(fit$fd, nharm = 3)$values)
}
"""
r0 = run_r(R_VALUES, case0.name, ("values_on_grid", "pca_values"), argvals=inputs0.argvals, y=inputs0.y)
v = r0["values_on_grid"]  # (points, curves)
n_curves = v.shape[1]
h = inputs0.argvals[1] - inputs0.argvals[0]
trap = np.full(v.shape[0], h)
trap[[0, -1]] /= 2
centred = v - v.mean(axis=1, keepdims=True)
sw = np.sqrt(trap)[:, None]
brute = {ddof: np.linalg.eigvalsh((sw * centred) @ (sw * centred).T / (n_curves - ddof))[::-1][:3] for ddof in (0, 1)}
ours0 = rfda.pca_fd(rfda.smooth_basis(inputs0.argvals, inputs0.y, basis).fd, nharm=3).values[:3]
print(
    pd.DataFrame(
        {
            "R pca.fd values": r0["pca_values"][:3],
            "brute force, divisor N": brute[0],
            "brute force, divisor N-1": brute[1],
            "mocapfda pca_fd": ours0,
        },
        index=["PC1", "PC2", "PC3"],
    ).to_string(float_format=lambda v: f"{v:.6f}")
)
print(
    f"R vs divisor N: {max_rel_diff(brute[0], r0['pca_values'][:3]):.1e}; "
    f"R vs divisor N-1: {max_rel_diff(brute[1], r0['pca_values'][:3]):.1e}; "
    f"mocapfda vs R: {max_rel_diff(ours0, r0['pca_values'][:3]):.1e}"
)
print(
    f"answer: divisor N (R within {max_rel_diff(brute[0], r0['pca_values'][:3]):.0e} of it, "
    f"{max_rel_diff(brute[1], r0['pca_values'][:3]):.0e} from N - 1)"
)

# %% [markdown]
# ### Can a harmonic come out with the other sign?
# **Answer:** no: both apply R's sign rule, and the check would name the harmonic if one did.
#
# An eigenvector's sign is arbitrary. R's `pca.fd` signs the whitened eigenvector `u = Mc`
# (`G = M'M`, `G` the Gram matrix of the harmonic basis plus lambda times its penalty) so that its
# entries sum to ≥ 0, and `pca_fd` applies the same rule, which is why the table above needed no
# flips. The harness still checks: if a harmonic came out with the other sign, `compare_quantity`
# would fail and say which one to flip, as here with R's second harmonic negated on purpose.

# %%
lfd = rfda.fdpar(basis).lfd
G = rfda.eval_penalty(basis, 0) + case.pca_lambda * rfda.eval_penalty(basis, lfd)
u = np.linalg.cholesky(G).T @ r_pca["harmonics"]
print("R's harmonics: sum of the whitened eigenvector entries:", np.round(u.sum(axis=0), 4))
tampered = r_pca["harmonics"] * np.array([1.0, -1.0, 1.0])
check = compare_quantity(case.name, "harmonics", "exact", ours_pca["exact"]["harmonics"], tampered, 1e-2, "demo")
print(f"passed={check.passed}, max_rel_diff={check.max_rel_diff:.2f}: {check.why}")
print(
    f"answer: every whitened harmonic of R sums to >= 0 ({bool((u.sum(axis=0) >= 0).all())}), so R's rule holds and no flip is needed"
)

# %% [markdown]
# ## 5. Does the difference change what an analysis concludes?
# **Answer:** no: the filtered curves move by thousandths of a degree or less, against a filter
# effect of degrees and a draw-to-draw spread of percentage points (the take-home box).
#
# Relative differences of 1e-4 say little until they are put in the analysis's units. The f-PCA
# filter of the robot-arm vignette (centred, L = 1, Fourier(21)) on these ten sessions, once with exact
# integrals and once with R's scheme (`FPCAFilter(integration="r")`, which projects with R's own
# `inprod`): how far apart are the filtered curves, in degrees, compared with how far the filter moves
# the curves, and with the spread of its result from one random draw of sessions to the next?

# %%
from skfda import FDataGrid

from mocapfda import FPCAFilter, variation_from_reference
from mocapfda.experiments._report import interval_95

X_sessions = FDataGrid(y.T, grid_points=argvals)
filtered = {
    m: FPCAFilter(1, basis=rfda.create_fourier_basis((0, 100), 21), integration=m)
    .fit_transform(X_sessions)
    .data_matrix[..., 0]
    for m in MODES
}
mode_gap = np.abs(filtered["exact"] - filtered["r"]).max()
filter_effect = np.abs(filtered["exact"] - y.T).mean()
reduction = {
    m: 100
    * (1 - variation_from_reference(filtered[m], curves.reference) / variation_from_reference(y.T, curves.reference))
    for m in MODES
}
print(f"filtered curves, exact vs R's integration: max |difference| {mode_gap:.1e} deg")
print(
    f"how far the filter moves a curve, on average: {filter_effect:.2f} deg ({filter_effect / mode_gap:.0f} times more)"
)
print(
    f"reduction of the variation from the reference: exact {reduction['exact']:.4f} %, R's scheme {reduction['r']:.4f} %"
)
draws = interval_95(
    [
        100
        * (
            1
            - variation_from_reference(
                FPCAFilter(1, basis=rfda.create_fourier_basis((0, 100), 21))
                .fit_transform(c.to_fdatagrid())
                .data_matrix[..., 0],
                c.reference,
            )
            / variation_from_reference(c.sessions, c.reference)
        )
        for c in (robot_arm_session_curves(2.0, n_sessions=10, seed=seed) for seed in range(5))
    ]
)
print(f"the same reduction over 5 random draws of the sessions: {draws.format('.1f')} % (SD {draws.sd:.1f} points)")

fig, ax = plt.subplots(figsize=(7, 3.3))
ax.plot(argvals, (filtered["exact"] - filtered["r"]).T, lw=0.8)
ax.set(xlabel="cycle (%)", ylabel="exact − R's scheme (deg)", title="The filtered sessions under the two integrations")
show()

# %%
take_home(
    f"mocapfda with inprod='r' gives R fda's numbers to rounding; with exact integrals the filtered curves "
    f"move by at most {mode_gap:.0e} deg, the filter's reduction by {abs(reduction['exact'] - reduction['r']):.0e} "
    f"points, against a draw-to-draw SD of {draws.sd:.1f} points ({draws.format('.1f')} %, mean [95 % CI] over "
    f"{draws.n} draws): the choice of integration does not change what this analysis concludes."
)

# %% [markdown]
# ## What to remember
# * **To get R's numbers**, pass `inprod="r"` (and `FPCAFilter(integration="r")`): coefficients, df,
#   GCV, values, harmonics, scores, varimax and the filter's reconstruction come back to rounding.
# * **The default, `inprod="exact"`, is the better integral**, not a different method: what separates
#   it from R is R's own integration error (checked above against closed forms and Gauss-Legendre,
#   independently of both packages), up to ~1e-3 relative in harmonics of B-spline bases.
# * **In an analysis's units that is nothing**: thousandths of a degree on a filtered curve, against a
#   filter effect of degrees and a draw-to-draw spread of several percentage points (section 5). Report
#   either; say which.
# * No 1/N vs N−1 difference and no sign flips: both use R's conventions (scikit-fda's differ: see
#   *From scikit-fda to R conventions*).
