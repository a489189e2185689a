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
# # The parity harness: every case against R, each tolerance with its reason
#
# **The question.** The tutorial *Validating mocapfda against R's fda package* follows one data set
# through `smooth.basis`, GCV and `pca.fd`. Does the agreement hold for every basis, penalty and
# option the package supports, and how large may each difference be before it means a bug?
#
# **The answer.** `crosscheck.parity.run_parity` (the Python API behind `python -m crosscheck
# parity`) runs every case of the harness in both `inprod` modes and checks each quantity against a
# tolerance that carries its reason. The page prints how many checks pass, the largest difference
# in R's mode (rounding), and shows that the exact mode's largest differences, in the harmonics of
# B-spline bases, are predicted by R's integration error before R is even run.
#
# The table and figures keep to the cases of the tutorial's functions (`smooth.basis`, GCV,
# `pca.fd`, the filter): the fit cases (robot arm at 1 and 2 cm, gait with three joint angles,
# synthetic curves; Fourier and B-spline bases; with and without penalties; centred and uncentred;
# with varimax) and the basis cases. The harness's other cases (R functions of the other pages) are
# summed up in one line. `mode="auto"` runs R live when R and fda load, and the recorded fixtures
# otherwise; `MOCAPFDA_VIGNETTE_R=off` forces the recorded path.

# %%
import importlib.util
import sys
from pathlib import Path

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
    from vignettes._rside import forced_off, r_live
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home
    from _rside import forced_off, r_live

if importlib.util.find_spec("crosscheck") is None:
    # a plain run puts vignettes/, not the checkout, first on sys.path; crosscheck lives at its top
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from crosscheck.cases import FIT_CASES_BY_NAME
from crosscheck.parity import run_parity
from crosscheck.store import load_fixtures
from mocapfda import rfda

pd.set_option("display.width", 140)
MODES = ("exact", "r")
FORCED_OFF = forced_off()
LIVE, why = r_live()
fixtures = load_fixtures()
case = FIT_CASES_BY_NAME["robot2cm_fourier21_pen"]  # the tutorial's featured case

# %%
result = run_parity(mode="fixtures" if FORCED_OFF else "auto")
if result.mode != "live":
    print(
        f"skipped: live parity ({why.split('. ')[0]}); compared with the R outputs recorded {fixtures.recorded} instead"
    )
print(
    f"mode: {result.mode}; R {result.versions['r_version']}, fda {result.versions['fda_version']}"
    + (f"; {result.note}" if result.note else "")
)
every_check = pd.DataFrame([c.as_dict() for c in result.checks])
print(
    f"{'PASSED' if result.passed else 'FAILED'}: {int(every_check.passed.sum())}/{len(every_check)} checks "
    f"over {every_check.case.nunique()} cases"
)
ours_cases = every_check.case.isin(FIT_CASES_BY_NAME) | every_check.case.str.startswith("basis_")
checks, other = every_check[ours_cases], every_check[~ours_cases]
n_fit = int(checks.case.isin(FIT_CASES_BY_NAME).groupby(checks.case).first().sum())
print(
    f"this vignette's functions: {int(checks.passed.sum())}/{len(checks)} checks over {n_fit} fit cases and "
    f"{checks.case.nunique() - n_fit} basis cases"
)
if len(other):
    print(
        f"other R functions: {int(other.passed.sum())}/{len(other)} checks over {other.case.nunique()} cases, "
        f"largest difference / tolerance {(other.max_rel_diff / other.tolerance).max():.2f}"
    )
r_mode = checks[checks.inprod == "r"]
print(
    f"inprod='r', this vignette's functions: largest difference {r_mode.max_rel_diff.max():.1e} "
    f"({r_mode.loc[r_mode.max_rel_diff.idxmax(), 'quantity']})"
)
summary = (
    checks.assign(ratio=checks.max_rel_diff / checks.tolerance)
    .sort_values("ratio")
    .groupby(["quantity", "inprod"], sort=False)
    .tail(1)
    .pivot(index="quantity", columns="inprod", values=["max_rel_diff", "tolerance", "case"])
)
order = [q for q in checks.quantity.unique() if q in summary.index]
print("worst case per quantity and mode:")
print(summary.loc[order].to_string(float_format=lambda v: f"{v:.1e}"))

# %% [markdown]
# Every difference on one log scale: each dot is one case; the bar of the same colour is that
# mode's tolerance. Exact-mode differences sit where R's integration error puts them (up to ~1e-3
# for harmonics, scores and reconstructions; rounding where R integrates nothing, e.g. `df` without
# a penalty or `gram_penalty`); r-mode differences are rounding (the largest is printed above).

# %%
fig, ax = plt.subplots(figsize=(9, 5))
for offset, (m, marker) in zip((-0.17, 0.17), zip(MODES, "os")):
    sub = checks[checks.inprod == m]
    pos = np.array([order.index(q) for q in sub.quantity]) + offset
    ax.scatter(np.maximum(sub.max_rel_diff, 1e-17), pos, marker=marker, s=18, alpha=0.7, label=f"inprod='{m}'")
    tol = sub.groupby("quantity").tolerance.max()
    ax.scatter(
        tol.values, [order.index(q) + offset for q in tol.index], marker="|", s=120, lw=2, color=f"C{MODES.index(m)}"
    )
ax.set_xscale("log")
ax.set_yticks(range(len(order)), order)
ax.invert_yaxis()
ax.set(
    xlabel="max |mocapfda - R| / max |R|  (bars: tolerance)",
    ylabel="quantity compared",
    title=f"Parity with R fda ({result.mode})",
)
ax.legend(fontsize=8, loc="lower right")
show()

# %% [markdown]
# Harmonics of the three-angle gait case as the harness draws them (R thick, mocapfda dashed):

# %%
gait_fig = next(f for f in result.figures if f.case.startswith("gait"))
n_var = len(gait_fig.variables)
fig, axes = plt.subplots(1, n_var, figsize=(4 * n_var, 3.3), sharey=True)
for j, ax in enumerate(np.atleast_1d(axes)):
    for kk in range(gait_fig.r_harmonics.shape[1]):
        line = ax.plot(gait_fig.argvals, gait_fig.r_harmonics[:, kk, j], lw=4, alpha=0.35)[0]
        ax.plot(
            gait_fig.argvals, gait_fig.py_harmonics[:, kk, j], "--", color=line.get_color(), lw=1.2, label=f"PC{kk + 1}"
        )
    ax.set(title=f"{gait_fig.case}: {gait_fig.variables[j]}", xlabel="gait cycle (%)")
np.atleast_1d(axes)[0].set_ylabel("harmonic (unit L2 norm over the variables, 1/√%)")
np.atleast_1d(axes)[0].legend(fontsize=8)
show()

# %% [markdown]
# ### Harmonics: the exact-mode difference predicted
# The largest exact-mode differences are in the harmonics of the B-spline cases. The mechanism of
# the tutorial's `pca.fd` section predicts their size without R: `max |G⁻¹ΔJ|`, with `ΔJ` the distance between R's
# numerical Gram matrix (reproduced by `inprod="r"`, which matched R's to 0 above) and the exact one.

# %%
rows = []
for name in checks.case.unique():
    if name not in FIT_CASES_BY_NAME:
        continue
    spec = FIT_CASES_BY_NAME[name].basis
    rangeval = fixtures.cases[name].inputs.rangeval
    b = (
        rfda.create_fourier_basis(rangeval, spec.nbasis)
        if spec.kind == "fourier"
        else rfda.create_bspline_basis(rangeval, spec.nbasis, spec.norder)
    )
    gram0 = rfda.eval_penalty(b, 0)
    predicted = np.abs(np.linalg.solve(gram0, rfda.inprod(b, b, inprod="r") - gram0)).max()
    measured = checks[(checks.case == name) & (checks.quantity == "harmonics") & (checks.inprod == "exact")]
    rows.append(
        dict(
            case=name,
            basis=spec.label(),
            predicted_G_inv_dJ=predicted,
            harmonics_rel_diff=float(measured.max_rel_diff.iloc[0]),
        )
    )
prediction = pd.DataFrame(rows).sort_values("predicted_G_inv_dJ")
prediction["measured / predicted"] = prediction.harmonics_rel_diff / prediction.predicted_G_inv_dJ
print(prediction.to_string(index=False, float_format=lambda v: f"{v:.1e}"))
above = prediction[prediction["measured / predicted"] > 1]
print(
    f"measured <= predicted in {len(prediction) - len(above)} of {len(prediction)} cases; "
    f"measured/predicted from {prediction['measured / predicted'].min():.1e} to {prediction['measured / predicted'].max():.2f}"
    + (f"; above the prediction: {', '.join(above.case)}" if len(above) else "")
)
rank = prediction[["predicted_G_inv_dJ", "harmonics_rel_diff"]].rank()
print(f"rank correlation of predicted and measured: {rank.corr().iloc[0, 1]:.2f}")

# %% [markdown]
# The prediction is an order-of-magnitude bound, not an inequality: the measured differences rise
# with it, basis by basis (B-splines have the larger Romberg errors, and their Gram matrix amplifies
# them), most sit at or below it, and the few above it exceed it by a fraction of itself (the lines
# above give the counts and ratios). The harness's exact-mode tolerances, 1e-2 for harmonics, sit
# well above the largest of these, so what they allow is R's integration error and nothing of ours.
#
# ### What each tolerance stands for
# Every check carries its reason; here are those of the featured case in exact mode (the full list
# is in the `crosscheck.md` that `python -m crosscheck parity --out DIR` writes):

# %%
featured = checks[(checks.case == case.name) & (checks.inprod == "exact")].copy()
# each reason ends with this check's own measured gap to the r mode; the rest is shared by quantities
featured["reason"] = featured.why.str.split(" [mocapfda exact vs its r mode", regex=False).str[0]
for reason, group in featured.groupby("reason", sort=False):
    print("; ".join(f"{r.quantity} {r.max_rel_diff:.1e} <= {r.tolerance:.0e}" for r in group.itertuples()))
    print(f"    why: {reason}\n")

# %% [markdown]
# ## What to remember

# %%
worst_exact = checks[checks.inprod == "exact"]
take_home(
    f"{'PASSED' if result.passed else 'FAILED'}: {int(every_check.passed.sum())}/{len(every_check)} checks over "
    f"{every_check.case.nunique()} cases ({result.mode}). With inprod='r' the largest difference is "
    f"{r_mode.max_rel_diff.max():.0e} (rounding); with the exact default the largest is "
    f"{worst_exact.max_rel_diff.max():.0e} ({worst_exact.loc[worst_exact.max_rel_diff.idxmax(), 'quantity']}), "
    f"and R's own integration error predicts the harmonics' gap (rank correlation {rank.corr().iloc[0, 1]:.2f} "
    f"over {len(prediction)} fit cases)."
)
