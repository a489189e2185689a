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
# # The robot arm over 20 seeds: Table I with its intervals, and the calibration gap
#
# One simulated seed is one random draw of the ten sessions' placement directions and noise, and
# the filter's reduction moves a lot from draw to draw. This page answers the paper's Table I over
# seeds 0-19, for every reading of the paper's filter, with a 95 % interval for each mean; it then
# compares the simulation's "before" values with the paper's (the calibration gap) and asks whether
# any reading's interval holds the paper's 62-63 %. The walk-through of one seed, every step of the
# pipeline, is the previous page (*Marker placement error and the f-PCA filter on a robot arm*).

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats
from skfda.representation.basis import FourierBasis

import mocapfda
from mocapfda.experiments.robot_arm import (
    PAPER_TABLE_I,
    format_seeds_table,
    seeds_robot_arm,
    sweep_robot_arm,
)

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
    from vignettes._shared import robot_arm_curves
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home
    from _shared import robot_arm_curves

SEED = 0  # the walk-through's seed, placed among the others
N_SEEDS = 20  # seeds 0 .. 19
RADIUS_CM = 2.0
experiment = robot_arm_curves(RADIUS_CM, n_sessions=10, seed=SEED)  # cached by the walk-through page

# %% [markdown]
# ## 1. Table I over 20 seeds
# One seed is one random draw of the ten sessions' placement directions (and noise); the reductions
# move a lot from draw to draw, so Table I is given over seeds 0-19: the mean, the SD and the range,
# with a 95 % t-interval for the mean. `seeds_robot_arm` (the function behind
# `mocapfda robot-arm --seeds 20`, whose table the README quotes) runs every reading of the paper's
# filter on the same simulated sessions:
#
# * **centred, keep L = 1 dominant**: the paper's text (R's `pca.fd` default), the package default;
# * **uncentred, keep L = 1**: the paper's equation 11;
# * **remove the L = 1 dominant mode** (`FPCAFilter(keep="minor")`): keep the mean and every mode
#   *except* the first. Equation 17 names the sum of the minor modes `x^(filtered)` while the text
#   says the dominant mode is kept; this is the literal reading of that term. Uncentred, the
#   dominant mode is the common shape itself, and removing it removes the motion;
# * **mean only (L = 0)**: every session replaced by the sessions' mean.
#
# `sweep_robot_arm` adds L = 2 and 3 (centred and uncentred) on the same seeds.

# %%
seed_rows, seed_records = seeds_robot_arm(seeds=tuple(range(N_SEEDS)))
print(format_seeds_table(seed_rows))
more = sweep_robot_arm(seeds=tuple(range(N_SEEDS)), n_components=(2, 3), centering=(True, False), noise_mm=(0.05,))
runs = pd.concat(
    [
        pd.DataFrame(seed_records).assign(
            L=lambda d: np.where(d.reading.str.startswith("mean only"), 0, 1),
            centred=lambda d: ~d.reading.str.startswith("uncentred"),
            keep=lambda d: np.where(d.reading.str.contains("remove"), "minor", "dominant"),
        ),
        more.assign(
            reading=lambda d: np.where(d.centering, "centred", "uncentred") + ", keep L=" + d.n_components.astype(str),
            L=more.n_components,
            centred=more.centering,
            keep="dominant",
        ),
    ],
    ignore_index=True,
)[["seed", "radius_cm", "reading", "L", "centred", "keep", "before_deg", "after_deg", "reduction_pct"]]


def spread(values):
    """mean, SD, range and a 95 % t-interval for the mean over seeds."""
    v = np.asarray(values, dtype=float)
    half = stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size)
    return pd.Series(
        {
            "mean": v.mean(),
            "SD": v.std(ddof=1),
            "min": v.min(),
            "max": v.max(),
            "95% CI low": v.mean() - half,
            "95% CI high": v.mean() + half,
        }
    )


# %%
by_reading = runs.groupby(["reading", "radius_cm"], sort=False).reduction_pct.apply(spread).unstack()
print(f"reduction of the variation from the reference (%), {N_SEEDS} seeds:")
print(by_reading.to_string(float_format=lambda v: f"{v:.1f}"))
paper = runs[runs.reading.str.startswith("paper")]
rank = {
    r: int(paper[paper.radius_cm == r].set_index("seed").reduction_pct.rank(ascending=False)[SEED]) for r in (1.0, 2.0)
}
print(
    f"seed {SEED} (the walk-through's) ranks {rank[1.0]} of {N_SEEDS} at 1 cm and {rank[2.0]} of {N_SEEDS} at 2 cm "
    "by the paper's-filter reduction (1 = largest)"
)
keeping = runs[(runs.keep == "dominant") & (runs.L >= 1)]
worst = keeping.loc[keeping.reduction_pct.idxmax()]
print(
    f"largest reduction in any seed by a reading that keeps the dominant mode: {worst.reduction_pct:.1f} % "
    f"({worst.reading}, {worst.radius_cm:g} cm, seed {worst.seed})"
)

# %% [markdown]
# Read as a statistician would: with the paper's filter (centred, keep L = 1) the reduction is a few
# percent on average, with a seed-to-seed SD of the same size as the mean, so one seed says little
# (seed 0 at 1 cm, the largest of the 20, is no guide to the rest). No reading that keeps the
# dominant mode reaches the paper's 62-63 % in any seed (the line above). Only the readings that
# drop the dominant mode (mean only, or removing mode 1 from centred curves) come near the paper,
# and their spread over seeds is wide too. The figure shows every seed (dots) and the mean ± SD
# (bars) per setting; the uncentred remove reading (thousands of percent worse) is left off it.

# %%
fig, ax = plt.subplots(figsize=(8.5, 4.2))
colours = {1.0: "tab:blue", 2.0: "tab:orange"}
REMOVE_X = 4.5  # its own slot: removing mode 1 keeps modes 2, 3, ... so it has no "L kept"
for (centred, radius), g in runs[runs.keep == "dominant"].groupby(["centred", "radius_cm"]):
    m = g.groupby("L").reduction_pct.agg(["mean", "std"])
    shift = (-0.08 if radius == 1.0 else 0.08) + (0.0 if centred else 0.02)
    ax.scatter(g.L + shift, g.reduction_pct, s=6, color=colours[radius], alpha=0.3)
    ax.errorbar(
        m.index + shift,
        m["mean"],
        yerr=m["std"],
        fmt="o-" if centred else "s",
        ms=5,
        capsize=3,
        color=colours[radius],
        mfc="white" if not centred else colours[radius],
        label=f"{'centred' if centred else 'uncentred'}, {radius:g} cm",
    )
for radius, (b, a) in PAPER_TABLE_I.items():
    ax.axhline(
        100 * (1 - a / b),
        color=colours[radius],
        ls=":",
        lw=1.2,
        label=f"paper, {radius:g} cm: {100 * (1 - a / b):.1f} %",
    )
rm = runs[(runs.keep == "minor") & runs.centred]
for radius, g in rm.groupby("radius_cm"):
    x = REMOVE_X + (-0.08 if radius == 1.0 else 0.08)
    ax.scatter(np.full(len(g), x), g.reduction_pct, s=6, color=colours[radius], alpha=0.3)
    ax.errorbar(
        [x],
        [g.reduction_pct.mean()],
        yerr=[g.reduction_pct.std()],
        fmt="D",
        color=colours[radius],
        capsize=3,
        label=f"centred, remove mode 1, {radius:g} cm",
    )
ax.axvline(3.75, color="0.5", lw=0.8)
ax.set_xticks(
    [0, 1, 2, 3, REMOVE_X], ["mean only\n(L = 0)", "keep L = 1", "keep L = 2", "keep L = 3", "remove\nmode 1"]
)
ax.set(
    xlabel="filter setting (left: the mean and the L dominant modes kept; right: mode 1 removed, the rest kept)",
    ylabel="reduction of variation (%)",
    ylim=(-5, 100),
    title=f"Filter settings over {N_SEEDS} seeds (dots: seeds; bars: mean ± SD)",
)
ax.legend(fontsize=7, ncol=2, loc="upper right")
fig.tight_layout()
show()

# %% [markdown]
# ## 2. The calibration gap
# A simulation can only stand in for the paper's robot if its "before" numbers match: the variation of
# the perturbed sessions from the reference *before* any filter depends on the geometry (marker
# spots, segment lengths, how far each marker moves) and not on the filter. Ours is built from the
# paper's description, and it does not match: the table compares the mean over seeds, with its 95 %
# interval, with Table I.

# %%
from mocapfda.experiments._report import interval_95

paper_rows = runs[runs.reading.str.startswith("paper")]
gap = []
for radius, (paper_before, paper_after) in PAPER_TABLE_I.items():
    iv = interval_95(paper_rows[paper_rows.radius_cm == radius].groupby("seed").before_deg.first())
    gap.append(
        {
            "radius (cm)": radius,
            "simulated before (deg)": iv.format(".2f"),
            "paper before (deg)": paper_before,
            "simulated / paper": iv.mean / paper_before,
            "_mean": iv.mean,
        }
    )
gap = pd.DataFrame(gap)
print(gap.drop(columns="_mean").to_string(index=False, float_format=lambda v: f"{v:.2f}"))
growth_sim = gap._mean.iloc[1] / gap._mean.iloc[0]
growth_paper = PAPER_TABLE_I[2.0][0] / PAPER_TABLE_I[1.0][0]
print(f"doubling the displacement multiplies 'before' by {growth_sim:.2f} here and by {growth_paper:.2f} in the paper")

contains = []
for (reading, radius), g in runs.groupby(["reading", "radius_cm"], sort=False):
    iv = interval_95(g.reduction_pct)
    b, a = PAPER_TABLE_I[radius]
    target = 100 * (1 - a / b)
    contains.append(
        {
            "reading": reading,
            "radius (cm)": radius,
            "reduction % [95 % CI]": iv.format(".1f"),
            "paper %": target,
            "CI contains paper": iv.low <= target <= iv.high,
        }
    )
contains = pd.DataFrame(contains)
print(contains.to_string(index=False, float_format=lambda v: f"{v:.1f}"))
covering = contains[contains["CI contains paper"]]
print(
    f"readings whose interval contains the paper's reduction: {len(covering)} of {len(contains)}",
    [f"{r} at {c:g} cm" for r, c in zip(covering.reading, covering["radius (cm)"])],
)

# %% [markdown]
# At 1 cm the simulated sessions start close to the paper's (about 0.9 of its 2.02 deg); at 2 cm they
# start at about two thirds of its 5.69 deg. The reason is visible in the growth line: a small-displacement
# error is linear in the displacement, so doubling it doubles "before", as the simulation does
# (2.00); the paper's "before" grows 2.8-fold. Something in the real experiment grows faster than the
# displacement (larger misplacement in depth, marker spots that change the segment frames' plane,
# or the reference recording's own error), and the paper does not describe it well enough to simulate.
# So the simulation answers "what does this filter do to placement errors of *this* geometry", not
# "what did the paper's robot give".
#
# The second table is the sharper statement (its last line counts): no reading that *filters*, keeping or
# removing modes, has a 95 % interval that contains the paper's 62-63 % at either radius. Those that keep
# the dominant mode are far below it; removing mode 1 from centred curves comes closest and still stays
# below. Only the mean alone (L = 0: every session replaced by the sessions' mean, which removes every
# difference between sessions, real or not) covers it, at 1 cm, and overshoots it at 2 cm. Whatever the
# paper computed, it is not one of these readings applied to sessions like ours.

# %%
paper_2cm = interval_95(paper_rows[paper_rows.radius_cm == 2.0].reduction_pct)
paper_1cm = interval_95(paper_rows[paper_rows.radius_cm == 1.0].reduction_pct)
take_home(
    f"The paper's filter (centred, keep L = 1) reduces the variation from the reference by "
    f"{paper_1cm.format('.1f')} % at 1 cm and {paper_2cm.format('.1f')} % at 2 cm "
    f"(mean [95 % CI] over {N_SEEDS} seeds), not the paper's 62-63 %: the dominant mode it keeps *is* the "
    f"placement error. The simulated 'before' is {gap._mean.iloc[0]:.2f} and {gap._mean.iloc[1]:.2f} deg against "
    f"the paper's 2.02 and 5.69."
)

# %% [markdown]
# ## 3. Basis size and smoothing over seeds
# The filter's result, centred L = 1, over the first five seeds, for several basis sizes and λ
# (mean reduction over the seeds, in %):

# %%
sens = []
for seed in range(5):
    for radius in (1.0, 2.0):
        c = robot_arm_curves(radius, n_sessions=10, seed=seed)
        Xs, b = c.to_fdatagrid(), mocapfda.variation_from_reference(c.sessions, c.reference)
        for n_basis in (5, 11, 21, 51):
            for lam in (0.0, 1.0, 100.0):
                basis = FourierBasis((0.0, 100.0), n_basis=n_basis)
                out = mocapfda.FPCAFilter(1, basis=basis, smoothing=lam).fit_transform(Xs).data_matrix[..., 0]
                a = mocapfda.variation_from_reference(out, c.reference)
                sens.append(dict(seed=seed, radius_cm=radius, n_basis=n_basis, lam=lam, reduction=100 * (b - a) / b))
sens = pd.DataFrame(sens)
print(
    sens.pivot_table(index=["radius_cm", "n_basis"], columns="lam", values="reduction", aggfunc="mean")
    .rename(columns=lambda v: f"lambda {v:g}")
    .to_string(float_format=lambda v: f"{v:.2f}")
)
spread_basis = sens.groupby(["seed", "radius_cm"]).reduction.agg(lambda v: v.max() - v.min())
print(
    f"largest change of the reduction across these bases and lambdas, within one seed and radius: "
    f"{spread_basis.max():.2f} points (seed-to-seed SD of the same reduction: "
    f"{paper.groupby('radius_cm').reduction_pct.std().min():.1f}-{paper.groupby('radius_cm').reduction_pct.std().max():.1f})"
)

# %% [markdown]
# ## 4. Against the truth
# The reference session itself sits on the programmed angle (up to measurement noise), so "closer to
# the reference" and "closer to the truth" nearly coincide here. What no filter can remove is the
# error the sessions share: their mean error. The filter only acts on how sessions differ from each
# other.

# %%
truth_gap = experiment.sessions.mean(axis=0) - experiment.truth
print(f"2 cm, seed {SEED}: mean session error vs truth, averaged over the cycle: {np.mean(np.abs(truth_gap)):.2f} deg")
per_seed = pd.DataFrame(seed_records)
mean_only = (
    per_seed[per_seed.reading.str.startswith("mean only")]
    .groupby("radius_cm")[["truth_before_deg", "truth_after_deg"]]
    .mean()
)
print("mean over seeds of the variation from the programmed angle, before and with the mean only (deg):")
print(mean_only.to_string(float_format=lambda v: f"{v:.2f}"))
