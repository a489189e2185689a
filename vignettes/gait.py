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
# # Ten sessions of gait
#
# The paper's main experiment: ten subjects, ten sessions of marker wearing each, six walking trials a
# session, markers re-placed before every session with random errors within 2 cm of the landmarks.
# Fifteen kinematic variables (pelvis, hip, knee, ankle and foot about X, Y and Z) are filtered per
# subject and per variable across the sessions. The paper reports the mean between-session variance
# falling by 95.76 % (least 88.15 % for pelvis Y, most 99.59 % for knee Y).
#
# Our simulation keeps two truths: the angles measured from *unperturbed* markers, and the
# generating angles. So besides "are the sessions closer to each other?" we can ask "are they closer to
# the truth?".

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from mocapfda.experiments.gait import (
    PAPER_REDUCTION_PCT,
    format_table_gait,
    run_gait,
    sweep,
)
from mocapfda.simulate.gait import gait_session_curves

# %% [markdown]
# ## Simulate the full design once
# Lower-limb model → marker trajectories with session-specific placement errors and Codamotion
# noise → segment frames by Gram-Schmidt → joint angles (R = Rx·Ry·Rz) → right heel contacts detected
# from the markers → strides, linearly time-normalised → each session's curve is the mean over its
# trials' strides. The arrays are `(subjects, sessions, points, variables)`.

# %%
curves = gait_session_curves(n_subjects=10, n_sessions=10, n_trials=6, radius_cm=2.0, seed=0)
print("sessions:", curves.sessions.shape, "variables:", ", ".join(curves.variables))
errors_ms = curves.contact_error_frames / curves.settings["fs"] * 1000
print(f"heel contacts: {errors_ms.size} matched, detection error mean {errors_ms.mean():+.1f} ms, "
      f"max |error| {np.abs(errors_ms).max():.1f} ms")

# %% [markdown]
# ## Figures 5 and 6 redrawn
# One subject's ten sessions, before and after the filter (centred f-PCA, L = 1, Fourier basis),
# with the unperturbed-marker truth dashed.

# %%
result = run_gait(curves=curves, n_components=1)


def panels(data, title):
    fig, axes = plt.subplots(5, 3, figsize=(10, 12), sharex=True)
    for v, name in enumerate(curves.variables):
        ax = axes[v // 3, v % 3]
        ax.plot(curves.argvals, data[0, :, :, v].T, lw=0.7)
        ax.plot(curves.argvals, curves.truth_markers[0, :, v], "k--", lw=1.2)
        ax.set_title(name, fontsize="small")
    for ax in axes[-1]:
        ax.set_xlabel("stride (%)")
    fig.suptitle(title)
    fig.tight_layout()
    plt.show()


panels(curves.sessions, "Subject 0, ten sessions before the filter (cf. Figure 5)")
panels(result.filtered, "Subject 0, ten sessions after the filter (cf. Figure 6)")

# %% [markdown]
# ## The per-variable table
# Between-session variance (deg², mean over the stride of the pointwise variance across sessions)
# before and after, its reduction, and the RMS error against the unperturbed-marker truth; all
# averaged over subjects.

# %%
print(format_table_gait(result))
table = pd.DataFrame([r.__dict__ for r in result.rows]).set_index("variable")
table["paper_reduction_pct"] = [PAPER_REDUCTION_PCT.get(v, np.nan) for v in table.index]
table[["before", "after", "reduction_pct", "paper_reduction_pct", "truth_rmse_before_deg", "truth_rmse_after_deg"]].round(2)

# %% [markdown]
# ## Where the filter helps and where it does not
# A marker moved on a rigid segment turns that segment's measured frame by a constant rotation, and
# joint angles then carry (nearly) constant offsets and cross-talk between axes. With ten sessions
# those session-specific errors *are* the dominant modes of variation, so a centred filter that keeps
# the first mode keeps much of the placement error. The sweep below shows the trade-off for centring
# and L, against both the between-session variance and the truth.

# %%
grid = pd.DataFrame(sweep(curves, components=(1, 2, 3), centring=(True, False)))
print(grid.round(2).to_string(index=False))

fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
for centred, group in grid.groupby("centerfns"):
    label = "centred" if centred else "uncentred"
    axes[0].plot(group["n_components"], group["mean_reduction_pct"], "o-", label=label)
    axes[1].plot(group["n_components"], group["truth_rmse_after_deg"], "o-", label=label)
axes[0].axhline(PAPER_REDUCTION_PCT["mean"], color="grey", ls=":", label="paper")
axes[1].axhline(grid["truth_rmse_before_deg"].iloc[0], color="grey", ls=":", label="before filtering")
axes[0].set(xlabel="modes kept L", ylabel="mean variance reduction (%)")
axes[1].set(xlabel="modes kept L", ylabel="RMSE vs truth (deg)")
for ax in axes:
    ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Removing the dominant modes instead (not the paper's filter)
# If the placement error is what the first modes carry, reconstructing *without* them should pull the
# sessions together. `remove_dominant=True` (the filter's `keep="minor"`) keeps the mean and every mode except
# the L dominant ones, the literal reading of the paper's equation 17, which names the sum of the minor modes x^(filtered).
# This is a diagnostic, not the method the paper describes; it is shown because its numbers are the
# ones that look like the paper's.

# %%
removed = pd.DataFrame(sweep(curves, components=(1, 2, 3), centring=(True,), remove=(False, True)))
print(removed.round(2).to_string(index=False))
one = removed[(removed["n_components"] == 1) & removed["remove_dominant"]].iloc[0]
print(f"removing the first mode: mean variance reduction {one['mean_reduction_pct']:.1f} % "
      f"(paper: {PAPER_REDUCTION_PCT['mean']} %), RMSE vs truth {one['truth_rmse_before_deg']:.2f} -> "
      f"{one['truth_rmse_after_deg']:.2f} deg")

# %% [markdown]
# ## Closer to each other, or closer to the truth?
# The best any filter that only pulls sessions together can do is replace every session by the
# sessions' mean; its distance to the truth is the error the sessions *share*, which no
# between-session method can see.

# %%
closer = pd.DataFrame(
    {
        "truth RMSE before": [r.truth_rmse_before_deg for r in result.rows],
        "after (L=1)": [r.truth_rmse_after_deg for r in result.rows],
        "session mean (yardstick)": [r.truth_rmse_session_mean_deg for r in result.rows],
    },
    index=curves.variables,
)
ax = closer.plot.bar(figsize=(10, 3.5), rot=45)
ax.set_ylabel("deg")
ax.set_title("RMSE against the unperturbed-marker truth")
plt.tight_layout()
plt.show()
closer.round(2)
