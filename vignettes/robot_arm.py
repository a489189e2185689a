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
# # Marker placement error and the f-PCA filter on a robot arm
#
# Haratian et al. (2014) moved the markers of a two-segment robot arm by 1 or 2 cm between sessions,
# recorded the same programmed flexion each time, and showed that an f-PCA filter brings the sessions
# back towards the reference recording (their Table I). A simulation lets us do the same and measure
# what the paper could not: the distance to the *programmed* angle, and how much the result changes
# from one random draw of the placement errors to the next.
#
# The steps, each one public function of mocapfda:
#
# 1. simulate the marker trajectories (`mocapfda.simulate.robot_arm`);
# 2. segment frames by Gram-Schmidt (`segment_frames`) and the flexion angle from the paper's
#    R = Rx·Ry·Rz decomposition (`joint_angles`);
# 3. cycles from maximal flexion to maximal flexion, found from marker #1's height
#    (`find_cycle_events`), linearly time-normalised (`time_normalise`) and averaged per session
#    (`mean_cycle`);
# 4. the f-PCA filter across sessions (`FPCAFilter`) and the paper's "variation" metric;
# 5. the same over 20 seeds (`robot_arm_session_curves`), for every reading of the paper's filter.
#
# Sections 1-6 follow one seed, `SEED`, the same one throughout; section 7 shows where it sits
# among 20.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats
from skfda import FDataGrid
from skfda.representation.basis import FourierBasis

import mocapfda
from mocapfda import rfda
from mocapfda.experiments.robot_arm import (
    PAPER_TABLE_I,
    format_seeds_table,
    robot_arm_session_curves,
    seeds_robot_arm,
    sweep_robot_arm,
)
from mocapfda.filter import loso_n_components
from mocapfda.simulate.robot_arm import FRAME_MARKERS, PLANE_AXIS, simulate_robot_arm

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

SEED = 0  # the walk-through's seed (sections 1-6)
N_SEEDS = 20  # seeds 0 .. 19 for the results over seeds (section 7)
RADIUS_CM = 2.0  # the walk-through's placement error

# %% [markdown]
# ## 1. Markers
# One reference session (nominal marker spots) and ten sessions with every marker moved by exactly
# 2 cm in its segment's plane; measurement noise follows the paper's Codamotion figures
# (0.05 mm lateral, 0.3 mm in depth). Positions are in metres. The random streams are the ones
# `robot_arm_session_curves(2.0, seed=SEED)` uses (its docstring: the reference session draws from
# the child seed with spawn key `(0,)`, radius r from `(1, round(r * 10000))`), so the step-by-step
# curves below are the experiment's.

# %%
reference = simulate_robot_arm(1, 0.0, seed=np.random.SeedSequence(SEED, spawn_key=(0,)))
sessions = simulate_robot_arm(
    10, RADIUS_CM / 100, seed=np.random.SeedSequence(SEED, spawn_key=(1, round(RADIUS_CM * 10_000)))
)
print("markers:", sessions.marker_names, "array", sessions.markers.shape, "(sessions, frames, markers, xyz)")
print("frame markers (z_start, z_end, plane):", FRAME_MARKERS)

# %% [markdown]
# ## 2. Frames and angles
# Each segment's frame comes from three markers: Z from `z_start` to `z_end`, the plane marker fixing
# the other axis by Gram-Schmidt. The relative rotation RB1 → RB2 is decomposed with the paper's
# sequence; its first angle is the flexion about the hinge. The errors are a few degrees on a
# 0-130° movement, so the figure draws them as measured minus programmed angle.

# %%
print(mocapfda.PAPER_SEQUENCE)


def flexion(recordings):
    """Flexion angle (degrees) of every session: frames -> relative rotation -> Rx·Ry·Rz angles."""
    rotations = []
    for body in ("rb1", "rb2"):
        z_start, z_end, plane = (m.reshape(-1, 3) for m in recordings.frame_markers(body))
        rotations.append(mocapfda.segment_frames(z_start, z_end, plane, plane_axis=PLANE_AXIS).rotation)
    angles = mocapfda.joint_angles(rotations[0], rotations[1], unwrap=False)
    return angles[:, 0].reshape(recordings.n_sessions, -1)


ref_flexion = flexion(reference)[0]
ses_flexion = flexion(sessions)
ref_err = ref_flexion - reference.angle_deg
ses_err = ses_flexion - sessions.angle_deg
print(f"reference vs programmed angle: max |error| = {np.abs(ref_err).max():.4f} deg")
print(f"perturbed sessions vs programmed angle: max |error| = {np.abs(ses_err).max():.2f} deg")

fig, axes = plt.subplots(2, 1, figsize=(8, 4.5), sharex=True, height_ratios=(1, 2))
axes[0].plot(reference.time_s, reference.angle_deg, "k", lw=1.5)
axes[0].set(ylabel="flexion (deg)", title="Programmed flexion")
for i in range(3):
    axes[1].plot(sessions.time_s, ses_err[i], lw=0.9, label=f"2 cm session {i + 1}")
axes[1].plot(reference.time_s, ref_err, "k", lw=1.2, label="reference (nominal markers)")
axes[1].axhline(0, color="grey", lw=0.6)
axes[1].set(xlabel="time (s)", ylabel="measured − programmed (deg)", title="Error of the measured flexion")
axes[1].legend(fontsize=8, ncol=2)
fig.tight_layout()
show()

# %% [markdown]
# Each session's error changes with the angle (largest at full flexion here): the displaced hinge
# marker is stuck to RB1, so RB2's measured frame does not move rigidly with RB2 and the error takes
# the form `c0 + c1 cos θ + c2 sin θ` (module docstring of `mocapfda.simulate.robot_arm`); markers
# moved with their own segment only add the constant `c0`.
#
# ## 3. Cycles
# Maximal flexion is where marker #1 (next to the grabber) is highest. The detector low-passes the
# height and requires a minimum distance derived from the dominant period, so measurement noise
# gives no extra cycles. Each cycle is resampled to 101 points (0 % and 100 % both kept: they are the
# same event, so a periodic basis sees the end point twice, which least squares handles naturally).


# %%
def session_curves(recordings, angles):
    height = recordings.marker("m1")[..., 2]
    curves = []
    for i in range(recordings.n_sessions):
        events = mocapfda.find_cycle_events(height[i], recordings.fs, kind="max")
        cycles = mocapfda.time_normalise(angles[i], events, n_points=101)
        curves.append(mocapfda.mean_cycle(cycles))
    return np.array(curves)


ref_curve = session_curves(reference, ref_flexion[None])[0]
curves = session_curves(sessions, ses_flexion)
events = mocapfda.find_cycle_events(sessions.marker("m1")[0, :, 2], sessions.fs, kind="max")
print(f"{len(events)} maximal-flexion events found; true events: {len(sessions.max_flexion_times_s)}")
pct = np.linspace(0, 100, 101)
experiment = robot_arm_session_curves(RADIUS_CM, n_sessions=10, seed=SEED)
print(
    f"step by step vs robot_arm_session_curves(2.0, seed={SEED}): max |difference| "
    f"{max(np.abs(curves - experiment.sessions).max(), np.abs(ref_curve - experiment.reference).max()):.1e} deg"
)

# %% [markdown]
# ## 4. The f-PCA filter
# `FPCAFilter` fits the sessions with a basis, runs `pca_fd` across them, and rebuilds each from the
# mean and the `L` dominant modes. With grid input it removes the discarded modes and nothing else
# (the basis-fit residual is added back), so keeping every mode is the identity. The paper's
# filter: centred, `L = 1`. The basis is the robot-arm experiment's: Fourier (the cycles run from
# maximal flexion to maximal flexion, so they are periodic) with 51 functions for 101 points and no
# roughness penalty; section 8 shows that neither choice matters here.

# %%
FOURIER51 = FourierBasis((0.0, 100.0), n_basis=51)
X = FDataGrid(curves, grid_points=pct, domain_range=(0, 100))
filt = mocapfda.FPCAFilter(n_components=1, basis=FOURIER51).fit(X)
filtered = filt.transform(X).data_matrix[..., 0]
before = mocapfda.variation_from_reference(curves, ref_curve)
after = mocapfda.variation_from_reference(filtered, ref_curve)
print(
    f"variation from the reference: {before:.2f} -> {after:.2f} deg, "
    f"a reduction of {100 * (before - after) / before:.1f} % (paper, 2 cm: {PAPER_TABLE_I[2.0][0]} -> "
    f"{PAPER_TABLE_I[2.0][1]} deg, {100 * (1 - PAPER_TABLE_I[2.0][1] / PAPER_TABLE_I[2.0][0]):.1f} %)"
)
print(
    f"the filter moves the session curves by {np.abs(filtered - curves).mean():.2f} deg on average "
    f"(at most {np.abs(filtered - curves).max():.2f} deg)"
)

fig, axes = plt.subplots(1, 2, figsize=(10, 3.5), sharey=True)
for ax, data, title in zip(axes, (curves, filtered), ("before the filter", "after (centred, L = 1)")):
    ax.plot(pct, (data - ref_curve).T, lw=0.8)
    ax.axhline(0, color="k", lw=1.5, label="reference")
    ax.set(title=title, xlabel="cycle (%)")
axes[0].set_ylabel("session − reference (deg)")
axes[0].legend(fontsize=8)
fig.tight_layout()
show()

# %% [markdown]
# After the filter the sessions are parallel: each is the mean plus a multiple of the first mode,
# which is mostly a constant offset (section 5 measures how much). The shapes that modes 2 and up gave them are gone, but the
# offsets stay, and they are most of the variation from the reference. Section 5 shows why.
#
# ## 5. The modes: placement error *is* the dominant modes
# `filt.pca_` holds the whole `pca_fd` result (every available harmonic). Three views, as R's
# `plot.pca.fd` and a scree plot would give them:
#
# * **perturbation plot**: mean ± 2 √value_k · harmonic_k, drawn here as the perturbation itself
#   (± 2 √value_k · harmonic_k, degrees) because a few degrees vanish on a 130° curve;
# * **scree**: each mode's proportion of the between-session variance and the cumulative proportion;
# * **scores**: PC1 against PC2, one point per session.

# %%
pca = filt.pca_
harm = rfda.eval_fd(pct, pca.harmonics)  # (points, modes)
n_show = 3
fig, axes = plt.subplots(1, n_show, figsize=(11, 3), sharey=True)
for k, ax in enumerate(axes):
    step = 2 * np.sqrt(pca.values[k]) * harm[:, k]
    ax.plot(pct, step, "-", color="tab:red", marker="+", markevery=5, label="+ 2√value · harmonic")
    ax.plot(pct, -step, "-", color="tab:blue", marker="_", markevery=5, label="− 2√value · harmonic")
    ax.axhline(0, color="k", lw=1, label="mean")
    ax.set(title=f"PC{k + 1}: {100 * pca.varprop[k]:.1f} % of the variance", xlabel="cycle (%)")
axes[0].set_ylabel("perturbation of the mean (deg)")
axes[0].legend(fontsize=7)
fig.tight_layout()
show()

varprop_all = pca.values / pca.values.sum()
fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
modes = np.arange(1, filt.n_available_ + 1)  # N - 1 = 9 modes can be nonzero for ten centred curves
axes[0].bar(modes, 100 * varprop_all[: modes.size], color="tab:grey", label="per mode")
axes[0].plot(modes, 100 * np.cumsum(varprop_all[: modes.size]), "ko-", label="cumulative")
axes[0].set(xlabel="mode", ylabel="variance (%)", xticks=modes, title="Scree", ylim=(0, 105))
axes[0].legend(fontsize=8)
scores = pca.scores
axes[1].axhline(0, color="grey", lw=0.5)
axes[1].axvline(0, color="grey", lw=0.5)
axes[1].scatter(scores[:, 0], scores[:, 1], color="tab:blue")
for i, (s1, s2) in enumerate(scores[:, :2]):
    axes[1].annotate(f"{i + 1}", (s1, s2), textcoords="offset points", xytext=(4, 3), fontsize=8)
axes[1].set(xlabel="PC1 score (deg·√%)", ylabel="PC2 score (deg·√%)", title="Scores (labels: session)")
axes[1].set_aspect("equal", adjustable="datalim")
fig.tight_layout()
show()

# %% [markdown]
# Now the claim itself, checked: if the placement error of every session is
# `c0 + c1 cos θ(t) + c2 sin θ(t)`, the deviations of the sessions from their mean lie in the span
# of the three functions 1, cos θ(t), sin θ(t), with θ(t) the programmed cycle. A least-squares fit
# of each session's deviation on those three functions measures how much of the between-session
# variation they explain, and the same fit of each harmonic says whether the modes are those
# functions.

# %%
theta = np.deg2rad(experiment.truth)
design = np.column_stack([np.ones_like(theta), np.cos(theta), np.sin(theta)])


def share_in_span(columns):
    """Fraction of the sum of squares of the columns that the span of 1, cos θ, sin θ reproduces."""
    fitted = design @ np.linalg.lstsq(design, columns, rcond=None)[0]
    return 1 - ((columns - fitted) ** 2).sum() / (columns**2).sum()


deviations = (curves - curves.mean(axis=0)).T  # (points, sessions)
print(f"between-session deviations explained by 1, cos θ, sin θ: {100 * share_in_span(deviations):.3f} %")
print("share of each harmonic in that span (%):", [round(float(100 * share_in_span(harm[:, k])), 2) for k in range(4)])
print(f"share of PC1 that is a constant offset: {100 * harm[:, 0].mean() ** 2 / np.mean(harm[:, 0] ** 2):.1f} %")
print(
    f"the first {n_show} modes carry {100 * varprop_all[:n_show].sum():.2f} % of the between-session variance; "
    f"L = 1 keeps {100 * varprop_all[0]:.1f} % of it"
)

# %% [markdown]
# So the between-session variation is (almost all of it) the placement-error shape, and its first
# mode alone is most of it: keeping the mean and the dominant mode keeps most of the error, which is
# why the reduction above is small. Removing the modes would be the consistent reading of
# "placement error is what differs between sessions"; section 7 measures it.
#
# ## 6. Choosing L
# `FPCAFilter`'s `n_components` is a fixed `L` (an int) or a variance proportion (a float in (0, 1):
# the smallest L whose cumulative proportion reaches it), as in scikit-learn's `PCA`. With a proportion, L follows the data: the table shows the L each
# threshold picks for these sessions, the variance the kept modes carry, and the result. Any
# threshold that keeps the dominant mode keeps most of the placement error; only L = 0 (the mean
# alone) removes it. Cross-validation (the last line) answers a different question: how many modes
# predict a held-out session, which here is how many shapes the placement error has.

# %%
choices = []
for label, n_components in [(f"L = {L}", L) for L in (0, 1, 2, 3)] + [
    (f"variance >= {p:g}", p) for p in (0.5, 0.8, 0.9, 0.95, 0.99)
]:
    f = mocapfda.FPCAFilter(n_components, basis=FOURIER51).fit(X)
    a = mocapfda.variation_from_reference(f.transform(X).data_matrix[..., 0], ref_curve)
    choices.append(
        {
            "setting": label,
            "L": f.n_components_,
            "variance kept (%)": 100 * varprop_all[: f.n_components_].sum(),
            "after (deg)": a,
            "reduction (%)": 100 * (before - a) / before,
        }
    )
print(pd.DataFrame(choices).to_string(index=False, float_format=lambda v: f"{v:.2f}"))
L_cv, cv_err = loso_n_components(X, max_components=4, basis=FOURIER51)
print(
    f"leave-one-session-out cross-validation (loso_n_components) finds L = {L_cv}: the number of "
    f"predictable modes, i.e. of placement-error shapes; CV error by L: {np.round(cv_err / cv_err[0], 3)}"
)

# %% [markdown]
# ## 7. Table I over 20 seeds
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
    f"seed {SEED} (sections 1-6) ranks {rank[1.0]} of {N_SEEDS} at 1 cm and {rank[2.0]} of {N_SEEDS} at 2 cm "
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
# ## 7b. The calibration gap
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
# ## 8. The modelling choices: basis size and smoothing
# The filter above used a Fourier basis of 51 functions with no roughness penalty (λ = 0), as the
# robot-arm experiment does. Would R users' criterion, generalised cross-validation (`lambda2gcv`,
# harmonic-acceleration penalty), choose differently? The GCV curve, on a linear axis:

# %%
par51 = rfda.fdpar(FOURIER51)
log_lams = np.linspace(-4.0, 2.0, 25)
gcv = rfda.lambda2gcv(log_lams, pct, curves.T, par51).sum(axis=1)
best = rfda.optimise_lambda(pct, curves.T, par51, bounds=(-4.0, 4.0))
fit0 = rfda.smooth_basis(pct, curves.T, par51)
fit_best = rfda.smooth_basis(pct, curves.T, rfda.fdpar(FOURIER51, lambda_=best.lambda_))
shift = rfda.eval_fd(pct, fit_best.fd) - rfda.eval_fd(pct, fit0.fd)
print(
    f"GCV-optimal log10 lambda {best.log10_lambda:.2f} (df {best.df:.1f}; lambda = 0: df {fit0.df:.0f}); "
    f"total GCV {best.gcv:.3g} there vs {gcv[0]:.3g} at log10 lambda -4"
)
print(
    f"per-curve GCV ~ residual variance: sqrt(GCV / {curves.shape[0]}) = {np.sqrt(best.gcv / curves.shape[0]):.3f} deg"
)
print(
    f"the GCV-optimal fit differs from the lambda = 0 fit by at most {np.abs(shift).max():.3f} deg "
    f"(RMS {np.sqrt(np.mean(shift**2)):.3f} deg); the placement errors are degrees"
)

fig, ax = plt.subplots(figsize=(6.5, 3.5))
ax.plot(log_lams, gcv, "o-", ms=3)
ax.axvline(best.log10_lambda, color="grey", ls=":", label="optimise_lambda")
ax.set(
    xlabel="log10 lambda",
    ylabel="total GCV (deg²)",
    ylim=(0, 1.1 * gcv.max()),
    title="GCV of the 2 cm sessions, Fourier(51), harmonic acceleration",
)
ax.legend(fontsize=8)
fig.tight_layout()
show()

# %% [markdown]
# GCV does pick a λ, but what it trades is measurement noise of the order of 0.01 deg (printed
# above), two orders of magnitude below the placement errors; on that scale λ is weakly determined
# and does not matter. It matters even less to the filter, which adds the basis-fit residual back
# (`keep_residual=True`): the basis and λ only change the curves the modes are estimated from.

# %% [markdown]
# The filter's result, centred L = 1, over the first five seeds, for several basis sizes and λ
# (mean reduction over the seeds, in %):

# %%
sens = []
for seed in range(5):
    for radius in (1.0, 2.0):
        c = robot_arm_session_curves(radius, n_sessions=10, seed=seed)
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
# ## 9. Against the truth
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
