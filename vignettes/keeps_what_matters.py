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
# # Does the filter keep what matters?
#
# A filter for marker placement error is only useful if it removes the error *and* keeps every real
# change between sessions: the recovery after surgery, the effect of a brace. The paper's experiments
# (and this package's other vignettes) have no real change, so a filter that collapses every session
# onto the sessions' mean looks perfect there. Here the simulated subjects walk with **4 degrees more
# knee flexion in mid-swing in their later sessions**, and we know both truths apart: the placement
# error (measured minus perfectly placed markers) and the change (perfectly placed markers with minus
# without the change). Each filter gets two numbers (`mocapfda.metrics.filter_score`):
#
# * **error removed**: the share of the placement error's between-session spread it removes;
# * **change kept**: its change (its output minus its output on the same sessions without the change),
#   projected on the true change, as a share of it.
#
# One seed, `SEED`, and three subjects keep this page quick; `mocapfda change --seeds 5` gives the
# intervals over seeds for more changes (the README's table).

# %%
import matplotlib.pyplot as plt

from mocapfda.experiments.change import METHODS, gait_change_curves, score_run
from mocapfda.filter import PlacementFilter, placement_share
from mocapfda.inference import session_effect_test
from mocapfda.simulate.change import SessionChange

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

SEED = 0
CHANGE = SessionChange("bump", "knee_y", 4.0, centre=0.75, width=0.06)  # later half of the sessions
curves = gait_change_curves(CHANGE, SEED, n_subjects=3, n_sessions=10, n_trials=2, radius_cm=2.0)
knee = curves.variables.index("knee_y")
pct = curves.argvals
print("sessions:", curves.sessions.shape, "(subjects, sessions, points, variables)")

# %% [markdown]
# ## What the sessions look like
# Knee flexion of one subject's ten sessions: as measured (left), with perfectly placed markers
# (middle: the real change is now visible, later sessions in orange), and the change itself (right).
# The placement error moves whole sessions up and down by several degrees, more than the change.

# %%
later = CHANGE.weights(curves.n_sessions) > 0.5
fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharex=True)
panels = [
    (curves.sessions[0, :, :, knee], "measured (placement error + change)"),
    (curves.sessions_clean[0, :, :, knee], "perfectly placed markers (change only)"),
    (curves.change_truth[0, :, :, knee], "the real change"),
]
for ax, (data, title) in zip(axes, panels):
    for s in range(curves.n_sessions):
        ax.plot(pct, data[s], color="C1" if later[s] else "C0", lw=1)
    ax.set(title=title, xlabel="stride (% from right heel strike)", ylabel="knee flexion (deg, + flexed)")
plt.tight_layout()
show()

# %% [markdown]
# ## Every method, both numbers
# The baselines (no filter, each session's own offset removed, the sessions' mean), the f-PCA filter in
# the paper's readings (keep the mean and L = 1 dominant mode, as its text says; remove the L dominant
# modes, as its equation 17 reads; L chosen by leave-one-session-out cross-validation), and the
# placement filter (`PlacementFilter`: each session's constant segment rotations undone, least squares
# and robust), the placement-space filter (`PlacementSpaceFilter`: offsets and cross-talk of the joint's
# own flexion), and two published cross-talk corrections of the knee within each session (Baudet et al.
# 2014, Rivest 2005; they touch the knee only, so their error removed is over all 15 variables small by
# construction). *Detected*: the share of subjects whose knee flexion shows a session effect (later
# against earlier sessions, permutation test, p < 0.05) after the method.

# %%
records = score_run(curves, CHANGE, list(METHODS), seed=SEED)
print(f"{'method':44s} {'error removed %':>16s} {'change kept %':>14s} {'RMSE between':>13s} {'detected %':>11s}")
for r in records:
    print(
        f"{r['method']:44s} {r['error_removed']:16.1f} {r['change_kept']:14.1f} {r['rmse_between']:13.2f} "
        f"{r['detected']:11.0f}"
    )

# %%
fig, ax = plt.subplots(figsize=(6.5, 4.5))
markers = "os^"
for k, r in enumerate(records):
    ax.scatter(
        r["error_removed"], r["change_kept"], color=f"C{k % 10}", marker=markers[k // 10], s=40, label=r["method"]
    )
ax.axvline(90, color="0.6", ls="--", lw=0.8)
ax.axhline(90, color="0.6", ls="--", lw=0.8)
ax.set(xlabel="placement error removed (%)", ylabel="real change kept (%)", xlim=(-5, 105), ylim=(-5, 110))
ax.legend(fontsize=7, loc="lower left")
plt.tight_layout()
show()

# %% [markdown]
# **Read it this way.** The sessions' mean removes all the error and all the change. f-PCA that keeps
# the dominant mode keeps the error (the dominant mode *is* the placement error here); f-PCA that
# removes it removes most of the error but also a large part of the change, and removing two modes
# (or as many as cross-validation finds) removes the change entirely. Removing each session's offset is
# a strong baseline, but it also removes the change's own mean (the bump's mean is about a fifth of its
# energy) and puts that back as a new offset between sessions. Only the robust placement filter keeps
# the upper-right corner: it can undo only what a constant rotation of a segment can do, and it
# down-weights the part of the cycle where a session departs from the others in a way no rotation
# explains. The placement-space filter, made for markers that segments share or that slide as the joint
# flexes (the robot arm's hinge marker), is too flexible for the knee: cosine and sine of the knee's own
# flexion follow a swing bump closely, and it takes most of the bump with the error. The two published
# corrections work within each session on cross-talk alone: they keep the change and leave the
# between-session error where it was.
#
# ### The winner's numbers, subject by subject
# One seed and three subjects: how firm are the robust placement filter's two numbers? Scored per
# subject (each an independent draw of a walker and of ten sessions' placement errors), with a
# t-interval over the three. Three is few, so the interval is wide; `mocapfda change --seeds 5`
# narrows it.

# %%
import numpy as np

from mocapfda.experiments._report import interval_95
from mocapfda.metrics import filter_score

x, c, d = (np.asarray(a) for a in (curves.sessions, curves.sessions_clean, curves.change_truth))
robust = METHODS["placement (robust)"]
f_x, f_0 = robust(curves, x)[0], robust(curves, x - d)[0]
per_subject = [
    filter_score(x[i : i + 1], f_x[i : i + 1], c[i : i + 1], d[i : i + 1], f_0[i : i + 1]) for i in range(x.shape[0])
]
by_method = {r["method"]: r for r in records}
keep_removed = by_method["f-PCA keep L=1 (paper's text)"]["error_removed"]
remove_kept = by_method["f-PCA remove L=1 (eq. 17)"]["change_kept"]
removed = interval_95([100 * sc.error_removed_all for sc in per_subject])
kept = interval_95([100 * sc.change_kept_all for sc in per_subject])
print("per subject, error removed (%):", [round(100 * sc.error_removed_all, 1) for sc in per_subject])
print("per subject, change kept (%):  ", [round(100 * sc.change_kept_all, 1) for sc in per_subject])
take_home(
    f"The robust placement filter removes {removed.format('.1f')} % of the between-session placement error "
    f"and keeps {kept.format('.0f')} % of a real 4-degree swing change (mean [95 % CI] over "
    f"{removed.n} subjects, seed {SEED}).\nf-PCA either keeps the error (keep the dominant mode: "
    f"{keep_removed:.0f} % removed) or loses much of the change (remove it: {remove_kept:.0f} % kept)."
)

# %% [markdown]
# Two things no method here can do, by construction: remove the mean placement error common to all
# sessions (nothing in the sessions separates it from the subject's true curve), and keep a constant
# real change (an offset change looks exactly like placement error; the README's table shows it).

# %% [markdown]
# ## For a lab without the truth
# Two diagnostics need no simulation: how much of a joint's between-session spread constant segment
# rotations explain (`placement_share`), and whether a session effect shows before and after filtering
# (`session_effect_test`, a permutation test that stays exact after a filter that treats the sessions
# alike).

# %%
knee_cols = [curves.variables.index(f"knee_{a}") for a in "xyz"]
measured = curves.sessions[0][..., knee_cols]
without_change = (curves.sessions - curves.change_truth)[0][..., knee_cols]
print(f"placement share, knee, with the change:    {placement_share(measured, 'yxz'):.3f}")
print(f"placement share, knee, without the change: {placement_share(without_change, 'yxz'):.3f}")
filtered = PlacementFilter("yxz").fit_transform(measured)
groups = later.astype(int)
before = session_effect_test(measured[..., 1], groups, 999, seed=SEED)
after = session_effect_test(filtered[..., 1], groups, 999, seed=SEED)
print(f"session effect on knee flexion: p = {before.p_value:.3f} before, p = {after.p_value:.3f} after the filter")

# %% [markdown]
# The placement share hardly moves with the change: the placement spread of the knee is several times
# the change's, so a share of the *spread* cannot reveal a change this size. The permutation test can,
# once the filter has taken the placement spread out: before filtering the change is buried in it.

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 3.6), sharey=True)
for ax, data, title in ((axes[0], measured, "measured"), (axes[1], filtered, "placement filter (robust)")):
    for s in range(curves.n_sessions):
        ax.plot(pct, data[s, :, 1], color="C1" if later[s] else "C0", lw=1)
    ax.set(
        title=f"knee flexion, {title}",
        xlabel="stride (% from right heel strike)",
        ylabel="knee flexion (deg, + flexed)",
    )
plt.tight_layout()
show()
