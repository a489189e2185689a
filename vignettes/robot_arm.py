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
# 5. the modelling choices, basis size and smoothing.
#
# The page follows one seed, `SEED`, throughout; the next page, *The robot arm over 20 seeds*, runs
# the same over twenty seeds, for every reading of the paper's filter, and shows where this seed
# sits among them.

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
)
from mocapfda.filter import loso_n_components
from mocapfda.simulate.robot_arm import FRAME_MARKERS, PLANE_AXIS, simulate_robot_arm

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
    from vignettes._shared import robot_arm_curves
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home
    from _shared import robot_arm_curves

SEED = 0  # the walk-through's seed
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
experiment = robot_arm_curves(RADIUS_CM, n_sessions=10, seed=SEED)  # cached: the next page uses it too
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
# roughness penalty; section 7 shows that neither choice matters here.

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
# "placement error is what differs between sessions"; the next page measures it over 20 seeds.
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
# ## 7. The modelling choices: basis size and smoothing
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
# ## What to remember
# One seed is one draw of the placement errors; the next page, *The robot arm over 20 seeds*
# (`robot_arm_seeds.py`), puts this seed among twenty, reads Table I with its intervals and
# discusses the simulation's calibration gap against the paper. Here the interval is over this
# seed's ten sessions (a t-interval of the per-session reduction of the variation).

# %%
per_session_before = np.abs(curves - ref_curve).mean(axis=1)
per_session_after = np.abs(filtered - ref_curve).mean(axis=1)
per_session = 100 * (1 - per_session_after / per_session_before)
half = stats.t.ppf(0.975, per_session.size - 1) * per_session.std(ddof=1) / np.sqrt(per_session.size)
take_home(
    f"On one draw of 2 cm placement errors (seed {SEED}) the paper's filter (centred, keep L = 1) takes the variation "
    f"from the reference from {before:.2f} to {after:.2f} deg, {100 * (before - after) / before:.1f} % (the sessions "
    f"differ: their own reductions average {per_session.mean():.1f} %, 95 % CI {per_session.mean() - half:.1f} to "
    f"{per_session.mean() + half:.1f} %, {per_session.size} sessions; the spread over seeds is the next page's): it "
    "keeps the dominant mode, and the dominant mode is the placement error. "
    f"Cross-validation finds L = {L_cv} predictable modes; GCV's lambda moves the curves by at most "
    f"{np.abs(shift).max():.3f} deg."
)
