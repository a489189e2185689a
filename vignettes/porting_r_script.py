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

from crosscheck.agreement import max_rel_diff
from crosscheck.cases_registration import (
    PORTING_FIXTURE,
    PORTING_SCRIPT_R,
    porting_inputs,
    r_porting_script,
)
from crosscheck.rbridge import r_status
from mocapfda import rfda

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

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
# The inputs are simulated again here from their seed; another machine's libm may round the last bit of
# an exp() differently from the recording machine's, so "the same inputs" means equal to rounding:
input_gap = max(max_rel_diff(inputs[k], recorded_inputs[k]) for k in recorded_inputs)
print(f"inputs vs the recorded ones: largest relative difference {input_gap:.1e} (rounding is below 1e-12)")
assert input_gap < 1e-12, "the simulated inputs are not the recorded ones: re-record the fixture"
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
# Toe-off and the swing peak now sit at 60 % and 72 % in every cycle (the grey dashed lines). The
# warps `h(t) - t` on the right say how far each cycle's clock was moved: up to several percent of the
# cycle around toe-off and the swing peak.

# %%
o = ours["r"]["objects"]
grid = np.linspace(0, 100, 201)
fig, axes = plt.subplots(1, 3, figsize=(14, 3.6), layout="constrained")
axes[0].plot(grid, rfda.eval_fd(grid, o["kneefd"]), lw=1)
axes[0].set(title="smoothed knee cycles", ylabel="knee flexion (deg)")
axes[1].plot(grid, rfda.eval_fd(grid, o["reg"].regfd), lw=1)
for x in x0marks:
    axes[1].axvline(x, color="0.6", ls="--")
axes[1].set(title="registered (landmarks at 60 %, 72 %)", ylabel="knee flexion (deg)")
axes[2].plot(grid, rfda.eval_fd(grid, o["reg"].warpfd) - grid[:, None], lw=1)
axes[2].set(title="warp h(t) - t", ylabel="time shift (% of cycle)")
for ax in axes:
    ax.set_xlabel("registered time (% of cycle)" if ax is not axes[0] else "% of cycle")
show()
peak = np.linspace(50, 90, 801)
print("swing peak of each registered cycle (%):", np.round(peak[rfda.eval_fd(peak, o["reg"].regfd).argmax(axis=0)], 1))

# %% [markdown]
# ### What the principal components are, before and after
# A component is "timing" when it looks like the derivative of the mean curve (shifting a curve by δ
# adds about -δ·μ'(t)) and "amplitude" when it looks like the mean itself (scaling a curve by 1 + a adds
# a·μ(t)). So each direction's share of the variation is measured directly: project every cycle's
# deviation from the mean on μ (amplitude), on μ' before 40 % (the loading-response bump's timing) and on
# μ' after 40 % (the swing's timing), and divide the projected sum of squares by the total. These
# shares come from the curves, not from the PCA, so they check what the harmonics' shapes suggest.
# The interval is a bootstrap over the ten cycles (registration treats each cycle alone, so resampling
# the registered cycles is legitimate).

# %%
from mocapfda._seeds import as_generator

fine = np.linspace(0, 100, 1001)


def direction_shares(curves_pc: np.ndarray) -> dict[str, float]:
    """Share (%) of the sum of squared deviations from the mean along μ, μ'·[t<40], μ'·[t>=40]."""
    mu = curves_pc.mean(axis=1)
    dev = curves_pc - mu[:, None]
    dmu = np.gradient(mu, fine)
    directions = {
        "amplitude (μ)": mu,
        "bump timing (μ', t<40)": dmu * (fine < 40),
        "swing timing (μ', t≥40)": dmu * (fine >= 40),
    }
    total = (dev**2).sum()
    return {name: float(100 * ((d @ dev) ** 2).sum() / (d @ d) / total) for name, d in directions.items()}


before_pc, after_pc = rfda.eval_fd(fine, o["kneefd"]), rfda.eval_fd(fine, o["reg"].regfd)
shares = pd.DataFrame(
    {"before registration": direction_shares(before_pc), "after registration": direction_shares(after_pc)}
)
print("share of the between-cycle variation along each direction (%):")
print(shares.round(1).to_string())
rng = as_generator(0)
boot = np.array([direction_shares(after_pc[:, rng.integers(0, 10, 10)])["amplitude (μ)"] for _ in range(400)])
amp_low, amp_high = np.percentile(boot, [2.5, 97.5])
print(
    f"after registration, amplitude: {shares.iloc[0, 1]:.0f} % (bootstrap 95 % interval {amp_low:.0f}-{amp_high:.0f} %)"
)

vp = pd.DataFrame(
    {
        "before registration": R["varprop0"],
        "after registration": R["varprop"],
        "after (Python, r)": ours["r"]["varprop"],
    },
    index=["PC1", "PC2", "PC3"],
)
print((100 * vp).round(2).to_string())

fig, axes = plt.subplots(1, 2, figsize=(12, 3.6), sharey=True, layout="constrained")
for ax, pca_k, curves_pc, title in (
    (axes[0], o["pca0"], before_pc, "before registration"),
    (axes[1], o["pca"], after_pc, "after registration"),
):
    harm = rfda.eval_fd(fine, pca_k.harmonics)
    mu = curves_pc.mean(axis=1)
    for k in range(3):
        ax.plot(fine, harm[:, k], lw=1.4, label=f"PC{k + 1} ({100 * pca_k.varprop[k]:.1f} %)")
    dmu = np.gradient(mu, fine)
    ax.plot(
        fine,
        dmu / np.sqrt(np.mean(dmu**2)) * np.sqrt(np.mean(harm[:, 0] ** 2)),
        "k:",
        lw=1,
        label="μ' (timing), scaled",
    )
    ax.plot(
        fine,
        mu / np.sqrt(np.mean(mu**2)) * np.sqrt(np.mean(harm[:, 0] ** 2)),
        "k--",
        lw=1,
        label="μ (amplitude), scaled",
    )
    ax.set(title=f"harmonics {title}", xlabel="% of cycle")
    ax.legend(fontsize=7)
axes[0].set_ylabel("harmonic (1/√(% of cycle))")
show()

# %% [markdown]
# Before registration PC1 is the swing's timing: it has the shape of μ' around the swing peak, and
# the swing-timing direction carries most of the variation (the table). Registration removes that:
# the swing-timing share falls to a few percent. What is left is *not* all amplitude, though. The
# amplitude direction carries the share printed above, and the rest is mostly the timing of the
# loading-response bump near 15 %: no landmark pins it, and the smooth 7-function warp, fitted to the
# two landmarks, aligns it only roughly. Registered PC2 (27 %) is mostly that bump timing. A third
# landmark at the bump's peak would be the next step of this analysis.

# %%
take_home(
    f"After landmark registration the swing-timing share of the variation falls from "
    f"{shares.iloc[2, 0]:.0f} % to {shares.iloc[2, 1]:.0f} %; amplitude carries {shares.iloc[0, 1]:.0f} % "
    f"(bootstrap 95 % interval {amp_low:.0f}-{amp_high:.0f} %) and the unregistered bump timing "
    f"{shares.iloc[1, 1]:.0f} %.\n"
    f"Every number of the R script comes back from the port to {worst_r:.0e} (relative, worst quantity, inprod='r')."
)

# %% [markdown]
# `plot.pca.fd(pca)` on matplotlib: the mean (line) and the mean plus and minus two standard
# deviations of each component's scores times the harmonic (`+` and `-`), one panel per
# harmonic, the title giving its share of the variance, exactly as R draws it; and
# `plotfit.fd`'s check of the smoothing for the first three cycles.

# %%
for ax in o["pcafig"].axes:
    ax.set(xlabel="registered time (% of cycle)", ylabel=f"knee flexion (deg); {ax.get_ylabel()}")
show(o["pcafig"])
fitcheck = rfda.plotfit_fd(y, argvals, o["kneefd"], index=[0, 1, 2]).figure
for ax in fitcheck.axes:
    ax.set(ylabel="knee flexion (deg)", title=f"{ax.get_xlabel()} deg")
    ax.set_xlabel("% of cycle")
show(fitcheck)

# %% [markdown]
# ### Residuals
# The smoothing's residuals, all ten cycles: they should look like the simulation's 0.5° white noise,
# with no structure left along the cycle (a systematic bump would say λ = 10 smooths away signal).

# %%
resid = y - rfda.eval_fd(argvals, o["kneefd"])
sd_resid = resid.std(ddof=1)
lag1 = np.mean([np.corrcoef(r[:-1], r[1:])[0, 1] for r in resid.T])
print(f"residual SD {sd_resid:.3f} deg (the simulation's noise: 0.5 deg); mean lag-1 autocorrelation {lag1:+.2f}")
fig, axes = plt.subplots(1, 2, figsize=(11, 3.2), layout="constrained", width_ratios=(3, 1))
axes[0].plot(argvals, resid, ".", ms=2, color="tab:blue", alpha=0.5)
axes[0].plot(argvals, resid.mean(axis=1), "k", lw=1.2, label="mean over cycles")
axes[0].axhspan(-2 * sd_resid, 2 * sd_resid, color="0.9", zorder=0, label="± 2 SD")
axes[0].set(xlabel="% of cycle", ylabel="residual (deg)", title="smooth.basis residuals, 10 cycles")
axes[0].legend(fontsize=8)
axes[1].hist(resid.ravel(), bins=30, color="tab:blue", alpha=0.7)
axes[1].set(xlabel="residual (deg)", ylabel="count", title="all residuals")
show()
