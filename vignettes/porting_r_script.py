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
# # Porting an R fda script
#
# A typical R fda analysis of gait cycles, and its port to Python line by line with
# `mocapfda.rfda`: smooth the knee-flexion cycles (`smooth.basis`), check the fit
# (`plotfit.fd`), register them on two landmarks, toe-off and the swing peak
# (`landmarkreg`), take the angular velocity of the registered cycles (`deriv.fd`),
# and compare the functional principal components before and after
# registration (`pca.fd`, `plot.pca.fd`). Every number R produces is compared with the
# port, in both integration modes of `mocapfda.rfda`.
#
# **Data.** The knee cycles are SIMULATED (`crosscheck.cases_registration`, seed 21):
# a loading-response bump and a swing peak whose timing is moved per cycle by a
# monotone time warp through each cycle's toe-off (56-64 % of the cycle) and swing peak
# (9-15 % later), with a random amplitude and 0.5° noise. The landmark times are known
# from the simulation, as they would be from force plates and the angle curve. They
# stand in for fda's own growth and weather analyses because fda's data sets are not
# redistributed with this package: nothing from the fda package is committed here.
#
# **R.** The R script runs live through the `crosscheck` harness's rpy2 bridge when R
# and fda are installed; otherwise the vignette uses the R outputs recorded with the
# same harness (`crosscheck/fixtures/registration/porting_script.npz`, recorded by
# `python -m crosscheck record`) and says so below. Set `MOCAPFDA_VIGNETTE_R=off` to see
# the recorded path on a machine with R.

# %%
import os

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from IPython.display import display

from crosscheck.agreement import max_rel_diff
from crosscheck.cases_registration import (
    PORTING_FIXTURE,
    PORTING_SCRIPT_R,
    porting_inputs,
    r_porting_script,
)
from crosscheck.rbridge import r_status
from mocapfda import rfda

pd.set_option("display.width", 140)
MODES = ("exact", "r")

if os.environ.get("MOCAPFDA_VIGNETTE_R", "").lower() == "off":
    LIVE, why = False, "MOCAPFDA_VIGNETTE_R=off was set"
else:
    LIVE, why = r_status(require_fda=True)
with np.load(PORTING_FIXTURE) as data:
    recorded = {k[2:]: data[k] for k in data.files if k.startswith("r_")}
    recorded_inputs = {k[3:]: data[k] for k in data.files if k.startswith("in_")}
inputs = porting_inputs()
print("inputs equal the recorded ones:", all(np.array_equal(inputs[k], recorded_inputs[k]) for k in recorded_inputs))
if LIVE:
    print(f"R is live here: {why}")
    R = r_porting_script(inputs)
    print(
        "live R equals the recording to",
        f"{max(max_rel_diff(R[k], recorded[k]) for k in recorded):.1e} (relative, worst quantity)",
    )
else:
    print(f"skipped: live R ({why.split('. ')[0]}); using the R outputs recorded in {PORTING_FIXTURE.name}")
    R = recorded

argvals, y = inputs["argvals"], inputs["y"]
ximarks, x0marks = inputs["ximarks"], inputs["x0marks"]
print(f"y: {y.shape} (points x curves, R's layout); landmarks per curve: {ximarks.shape}")

# %% [markdown]
# ## The R script
# As an R user writes it (the harness passes `argvals`, `y`, `ximarks`, `x0marks` in):

# %%
print(PORTING_SCRIPT_R)

# %% [markdown]
# ## The port, line by line
#
# | R | Python (`from mocapfda import rfda`) |
# |---|---|
# | `basis <- create.bspline.basis(c(0, 100), nbasis = 23, norder = 4)` | `basis = rfda.create_bspline_basis((0, 100), nbasis=23, norder=4)` |
# | `fdParobj <- fdPar(basis, Lfdobj = 2, lambda = 10)` | `fdParobj = rfda.fdpar(basis, 2, lambda_=10)` (`lambda` is a Python keyword) |
# | `fit <- smooth.basis(argvals, y, fdParobj)` | `fit = rfda.smooth_basis(argvals, y, fdParobj, inprod=mode)` |
# | `kneefd <- fit$fd`; `fit$df`, `fit$gcv` | `kneefd = fit.fd`; `fit.df`, `fit.gcv` |
# | `plotfit.fd(y, argvals, kneefd)` (prints the RMS residual per curve) | `rfda.plotfit_fd(y, argvals, kneefd)` (`.rms`, `.figure`) |
# | `Wbasis <- create.bspline.basis(c(0, 100), 7)` | `Wbasis = rfda.create_bspline_basis((0, 100), 7)` |
# | `WfdPar <- fdPar(fd(matrix(0, 7, 1), Wbasis), 2, 1e-2)` | `WfdPar = rfda.fdpar(Wbasis, 2, 1e-2)` (W starts at 0) |
# | `reg <- landmarkreg(kneefd, ximarks, x0marks, WfdPar = WfdPar, WfdPar0 = WfdPar)` | `reg = rfda.landmarkreg(kneefd, ximarks, x0marks, WfdPar=WfdPar, WfdPar0=WfdPar, inprod=mode)` (R's names by keyword; the Python names are `wfdpar`, `wfdpar0`) |
# | `regfd <- reg$regfd`; `reg$warpfd` | `regfd = reg.regfd`; `reg.warpfd` |
# | `velfd <- deriv.fd(regfd, 1)` | `velfd = rfda.deriv_fd(regfd, 1)` (R's derivative, projected back on the same basis) |
# | `pca <- pca.fd(regfd, nharm = 3)` | `pca = rfda.pca_fd(regfd, nharm=3, inprod=mode)` |
# | `pca$values`, `pca$varprop`, `pca$scores`, `pca$harmonics$coefs` | `pca.values`, `pca.varprop`, `pca.scores`, `rfda.coefs_to_r(pca.harmonics)` |
# | `plot.pca.fd(pca)` | `rfda.plot_pca_fd(pca)` (returns the matplotlib figure) |
# | `fd$coefs` (nbasis x curves) | `rfda.coefs_to_r(fd)` (scikit-fda stores curves x nbasis) |
#
# `inprod` chooses how integrals are taken: `"exact"` (the default, closed forms) or `"r"`
# (R fda 6.3.0's own numerical scheme, to reproduce R). Both are run.


# %%
def port(mode: str) -> dict:
    basis = rfda.create_bspline_basis((0, 100), nbasis=23, norder=4)
    fdParobj = rfda.fdpar(basis, 2, lambda_=10)
    fit = rfda.smooth_basis(argvals, y, fdParobj, inprod=mode)
    kneefd = fit.fd
    check = rfda.plotfit_fd(y, argvals, kneefd)
    Wbasis = rfda.create_bspline_basis((0, 100), 7)
    WfdPar = rfda.fdpar(Wbasis, 2, 1e-2)
    reg = rfda.landmarkreg(kneefd, ximarks, x0marks, WfdPar=WfdPar, WfdPar0=WfdPar, inprod=mode)
    regfd = reg.regfd
    velfd = rfda.deriv_fd(regfd, 1)
    pca0 = rfda.pca_fd(kneefd, nharm=3, inprod=mode)
    pca = rfda.pca_fd(regfd, nharm=3, inprod=mode)
    fig = rfda.plot_pca_fd(pca)
    # the '+' and '-' curves as drawn: read back from the figure's lines
    plus = np.column_stack([ax.get_lines()[1].get_ydata() for ax in fig.axes])
    minus = np.column_stack([ax.get_lines()[2].get_ydata() for ax in fig.axes])
    return {
        "objects": {"kneefd": kneefd, "reg": reg, "pca0": pca0, "pca": pca, "plotfit": check, "pcafig": fig},
        "coefs": rfda.coefs_to_r(kneefd),
        "df": fit.df,
        "gcv": fit.gcv,
        "rms": check.rms,
        "regcoefs": rfda.coefs_to_r(regfd),
        "warpcoefs": rfda.coefs_to_r(reg.warpfd),
        "velcoefs": rfda.coefs_to_r(velfd),
        "values0": pca0.values,
        "varprop0": pca0.varprop,
        "values": pca.values,
        "varprop": pca.varprop,
        "harmonics": rfda.coefs_to_r(pca.harmonics),
        "scores": pca.scores,
        "plot_plus": plus,
        "plot_minus": minus,
    }


ours = {mode: port(mode) for mode in MODES}

# %% [markdown]
# ## Every number compared
# `max |Python - R| / max |R|` per quantity (one number for a whole array).

# %%
rows = {}
for q in R:
    rows[q] = {f"inprod='{m}'": max_rel_diff(np.atleast_1d(np.asarray(ours[m][q], float)), R[q]) for m in MODES}
table = pd.DataFrame(rows).T
print(table.to_string(float_format=lambda v: f"{v:.1e}"))
worst_r = table["inprod='r'"].max()
print(f"\nworst quantity with inprod='r': {worst_r:.1e}")
assert worst_r < 1e-8, "the r mode must reproduce R (crosscheck tolerance 1e-8)"

# %% [markdown]
# With `inprod="r"` every quantity comes back to rounding: R's smoothing, its monotone
# warps (integrated with R's own trapezoid-Romberg scheme and fitted with R's Newton
# iteration, ported step for step) and its numerical inner products in `pca.fd`.
#
# With the default `inprod="exact"` the smoothing, the warps, the registered curves and their derivative
# are R's as well (for these bases R's penalties are exact integrals too: the W basis
# has interior knots). What differs is `pca.fd`: R integrates the cross products of the
# harmonic and data bases (`Jmat`) and the scores numerically, with a Romberg iteration
# over the whole interval that stops at a relative change of 1e-4, and B-splines' kinks
# at the knots keep it from converging tightly; that error is R's, and it is what the
# exact column shows on eigenvalues, harmonics, scores and the plotted curves.

# %%
exact_vs_r = {
    q: max_rel_diff(np.atleast_1d(np.asarray(ours["exact"][q], float)), np.atleast_1d(np.asarray(ours["r"][q], float)))
    for q in R
}
check = pd.DataFrame({"exact vs R": table["inprod='exact'"], "exact vs r mode": pd.Series(exact_vs_r)})
print(check.to_string(float_format=lambda v: f"{v:.1e}"))
print(
    "\nThe exact-mode distance to R equals mocapfda's own exact-vs-r distance, i.e. R's integration error:",
    bool(np.allclose(check["exact vs R"], check["exact vs r mode"], rtol=0.05, atol=1e-9)),
)

# %% [markdown]
# ## What registration did
# Toe-off and the swing peak now sit at 60 % and 72 % in every cycle; the timing
# variation that dominated the first principal component before registration is gone,
# and what is left is mostly amplitude.

# %%
o = ours["r"]["objects"]
grid = np.linspace(0, 100, 201)
fig, axes = plt.subplots(1, 3, figsize=(14, 3.6), layout="constrained")
axes[0].plot(grid, rfda.eval_fd(grid, o["kneefd"]), lw=1)
axes[0].set_title("smoothed knee cycles")
axes[1].plot(grid, rfda.eval_fd(grid, o["reg"].regfd), lw=1)
for x in x0marks:
    axes[1].axvline(x, color="0.6", ls="--")
axes[1].set_title("registered (landmarks at 60 %, 72 %)")
axes[2].plot(grid, rfda.eval_fd(grid, o["reg"].warpfd) - grid[:, None], lw=1)
axes[2].set_title("warp h(t) - t  [% of cycle]")
for ax in axes:
    ax.set_xlabel("% of cycle")
plt.show()

vp = pd.DataFrame(
    {
        "before registration": R["varprop0"],
        "after registration": R["varprop"],
        "after (Python, r)": ours["r"]["varprop"],
    },
    index=["PC1", "PC2", "PC3"],
)
print((100 * vp).round(2).to_string())
peak = np.linspace(50, 90, 801)
print("swing peak of each registered cycle (%):", np.round(peak[rfda.eval_fd(peak, o["reg"].regfd).argmax(axis=0)], 1))

# %% [markdown]
# `plot.pca.fd(pca)` on matplotlib: the mean (line) and the mean plus and minus two standard
# deviations of each component's scores times the harmonic (`+` and `-`), one panel per
# harmonic, the title giving its share of the variance, exactly as R draws it; and
# `plotfit.fd`'s check of the smoothing for the first three cycles.

# %%
display(o["pcafig"])
display(rfda.plotfit_fd(y, argvals, o["kneefd"], index=[0, 1, 2]).figure)
