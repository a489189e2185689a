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
# # Linear time normalisation or dynamic time warping
#
# Before curves can be averaged or filtered, each stride is put on a common 0-100 % cycle. Linear
# time normalisation (`time_normalise`) stretches each stride uniformly between its heel strikes;
# dynamic time warping (`dtw_normalise`) aligns each stride to a template, moving its features
# (the swing peak, the loading bump) to where the template has them. The question of this page:
# *how much of the stride-to-stride spread is timing, and does aligning it change the mean curve?*
#
# Both on the same strides: six simulated walking trials of one subject (nominal markers, default
# Codamotion noise), right knee flexion (`knee_y`, + flexed), the heel contacts detected from the
# markers, and DTW limited to a band of 10 % of the stride, as `gait_session_curves(normalisation="dtw")`
# does. The gait page's session curves use the linear normalisation.

# %%
import matplotlib.pyplot as plt
import numpy as np

from mocapfda import dtw_normalise, time_normalise
from mocapfda._seeds import as_generator
from mocapfda.gait_events import heel_contacts_batch
from mocapfda.simulate.gait import draw_subjects, simulate_trials, trial_markers
from mocapfda.simulate.gait_model import VARIABLES

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

SEED = 0
t = np.linspace(0.0, 100.0, 101)  # % of the stride from right heel strike
subject = draw_subjects(1, seed=SEED)[0]
trials = simulate_trials(subject, 6, seed=SEED)
markers = trial_markers(trials, seed=SEED)
angles = subject.model.angles_from_markers(markers)  # (trials, frames, 15 variables), degrees
model = subject.model
pelvis = markers[..., [model.marker_index(m) for m in model.segment_markers["pelvis"]], :].mean(axis=-2)
contacts = heel_contacts_batch(markers[..., model.marker_index("RHEE"), :], pelvis, trials.fs)
k = VARIABLES.index("knee_y")
linear = np.concatenate([time_normalise(a[:, k], ev, n_points=101) for a, ev in zip(angles, contacts)])
warped = np.asarray(dtw_normalise(linear, linear.mean(axis=0), n_points=101, window=10).warped)
sd_linear = linear.std(axis=0, ddof=1).mean()
sd_warped = warped.std(axis=0, ddof=1).mean()
mean_gap = np.abs(linear.mean(axis=0) - warped.mean(axis=0)).max()
print(
    f"{linear.shape[0]} strides; pointwise SD across strides, mean over the stride: linear "
    f"{sd_linear:.2f} deg, DTW {sd_warped:.2f} deg; the two mean curves differ by at most {mean_gap:.2f} deg"
)

# %% [markdown]
# ## The strides, before and after warping
# The strides differ by tenths of a degree on a 0-55 degree curve, so each is drawn as its
# difference from the mean stride.

# %%
fig, axes = plt.subplots(1, 2, figsize=(10, 3.5), sharey=True)
for ax, data, title in zip(axes, (linear, warped), ("linear time normalisation", "dynamic time warping")):
    ax.plot(t, (data - data.mean(axis=0)).T, color="tab:grey", lw=0.6)
    ax.axhline(0, color="k", lw=1.2, label="mean stride")
    ax.set(title=f"knee_y, {data.shape[0]} strides: {title}", xlabel="stride (% from right heel strike)")
axes[0].set_ylabel("stride − mean stride (deg)")
axes[0].legend(fontsize=8)
fig.tight_layout()
show()

# %% [markdown]
# DTW removes the timing differences between strides, so the strides line up and their spread
# shrinks. Not all of the shrinkage is timing: where one template sample is matched to many stride
# samples, the warped stride is their mean and shows a flat step, so DTW also averages away some
# amplitude differences (the band limits how much).
#
# ## The mean curve
# What a report would show, the mean stride, under both normalisations, and where they differ:

# %%
fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 4.6), sharex=True, height_ratios=(3, 1.3))
top.plot(t, linear.mean(axis=0), color="C0", lw=2.5, label="linear")
top.plot(t, warped.mean(axis=0), color="C1", lw=1.2, ls="--", label="DTW (band 10 %)")
top.set_ylabel("knee flexion (deg, + flexed)")
top.legend(fontsize=8)
bottom.plot(t, warped.mean(axis=0) - linear.mean(axis=0), color="C3")
bottom.axhline(0, color="k", lw=0.5)
bottom.set(xlabel="stride (% from right heel strike)", ylabel="DTW − linear (deg)")
fig.tight_layout()
show()

# %% [markdown]
# ## What to remember
# The spread's interval is a bootstrap over strides (resampling whole strides, seeded), so it says
# how firmly these few strides pin the number down; the strides keep the warp to the template of
# all strides (not re-warped per resample), so the interval is a little narrow.

# %%
rng = as_generator(SEED)
draws = rng.integers(0, linear.shape[0], size=(2000, linear.shape[0]))
ratio = np.array([warped[d].std(axis=0, ddof=1).mean() / linear[d].std(axis=0, ddof=1).mean() for d in draws])
lo, hi = np.percentile(100 * (1 - ratio), [2.5, 97.5])
take_home(
    f"Dynamic time warping cut the stride-to-stride spread of knee flexion from {sd_linear:.2f} to {sd_warped:.2f} deg "
    f"({100 * (1 - sd_warped / sd_linear):.0f} % less; bootstrap 95 % interval over the {linear.shape[0]} strides "
    f"{lo:.0f}-{hi:.0f} %), while the mean curve moved by at most {mean_gap:.2f} deg on a curve of "
    f"{np.ptp(linear.mean(axis=0)):.0f} deg range: one subject, one seed."
)
