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
# what the paper could not: the distance to the *programmed* angle.
#
# The steps, each one public function of mocapfda:
#
# 1. simulate the marker trajectories (`mocapfda.simulate.robot_arm`);
# 2. segment frames by Gram-Schmidt (`segment_frames`) and the flexion angle from the paper's
#    R = Rx·Ry·Rz decomposition (`joint_angles`);
# 3. cycles from maximal flexion to maximal flexion, found from marker #1's height
#    (`find_cycle_events`), linearly time-normalised (`time_normalise`) and averaged per session
#    (`mean_cycle`);
# 4. the f-PCA filter across sessions (`FPCAFilter`) and the paper's "variation" metric.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import mocapfda
from mocapfda.simulate.robot_arm import FRAME_MARKERS, PLANE_AXIS, simulate_robot_arm

# %% [markdown]
# ## 1. Markers
# One reference session (nominal marker spots) and ten sessions with every marker moved by exactly
# 2 cm in its segment's plane; measurement noise follows the paper's Codamotion figures
# (0.05 mm lateral, 0.3 mm in depth). Positions are in metres.

# %%
reference = simulate_robot_arm(1, 0.0, seed=1)
sessions = simulate_robot_arm(10, 0.02, seed=2)
print("markers:", sessions.marker_names, "array", sessions.markers.shape, "(sessions, frames, markers, xyz)")
print("frame markers (z_start, z_end, plane):", FRAME_MARKERS)

# %% [markdown]
# ## 2. Frames and angles
# Each segment's frame comes from three markers: Z from `z_start` to `z_end`, the plane marker fixing
# the other axis by Gram-Schmidt. The relative rotation RB1 → RB2 is decomposed with the paper's
# sequence; its first angle is the flexion about the hinge.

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
print(f"reference vs programmed angle: max |error| = {np.abs(ref_flexion - reference.angle_deg).max():.4f} deg")
print(f"perturbed sessions vs programmed angle: max |error| = {np.abs(ses_flexion - sessions.angle_deg).max():.2f} deg")

fig, ax = plt.subplots(figsize=(8, 3))
ax.plot(reference.time_s, reference.angle_deg, "k", lw=2, label="programmed")
ax.plot(sessions.time_s, ses_flexion[:3].T, lw=0.8)
ax.set(xlabel="time (s)", ylabel="flexion (deg)", title="Programmed angle and three 2 cm sessions")
ax.legend()
plt.show()

# %% [markdown]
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

# %% [markdown]
# ## 4. The f-PCA filter
# `FPCAFilter` fits the sessions with a basis, runs `pca_fd` across them, and rebuilds each
# from the mean and the `L` dominant modes. With grid input it removes the discarded modes and
# nothing else (the basis-fit residual is added back), so keeping every mode is the identity.
# The filter's default basis is cubic B-splines (safe for curves that are not periodic); these
# cycles run from maximal flexion to maximal flexion, so we pass a Fourier basis, as the experiment does.

# %%
from skfda import FDataGrid
from skfda.representation.basis import FourierBasis

X = FDataGrid(curves, grid_points=pct, domain_range=(0, 100))
filt = mocapfda.FPCAFilter(n_components=1, basis=FourierBasis((0, 100), n_basis=51)).fit(X)
filtered = filt.transform(X).data_matrix[..., 0]
print("variance proportions:", np.round(filt.pca_.varprop[:4], 3))
before = mocapfda.variation_from_reference(curves, ref_curve)
after = mocapfda.variation_from_reference(filtered, ref_curve)
print(f"variation from the reference: {before:.2f} -> {after:.2f} deg")

fig, axes = plt.subplots(1, 2, figsize=(10, 3.5), sharey=True)
for ax, data, title in zip(axes, (curves, filtered), ("before", "after (L = 1)")):
    ax.plot(pct, data.T, lw=0.8)
    ax.plot(pct, ref_curve, "k", lw=2, label="reference")
    ax.set(title=title, xlabel="cycle (%)")
axes[0].set_ylabel("flexion (deg)")
axes[0].legend()
plt.show()

# %% [markdown]
# ## Table I with this package's numbers
# `run_robot_arm` runs the whole pipeline above for both radii (independent seeds per radius).

# %%
from mocapfda.experiments.robot_arm import format_table_i, run_robot_arm

result = run_robot_arm(radii=(1.0, 2.0), seed=0)
print(format_table_i(result))

# %% [markdown]
# ## What L and centring do
# Centred f-PCA (R's `pca.fd` default, and the paper's text) keeps the mean and pulls sessions towards
# it along the discarded modes. Uncentred f-PCA (the paper's equation 11) lets the first mode carry
# the mean shape, so a constant offset is partly absorbed into that shape's scale. The sweep shows
# both against the reference and against the programmed truth.

# `L = 0` (centred only) keeps the mean alone: every session becomes the sessions' mean, the limit
# of pulling sessions together. Because the rigid segments turn each session's placement error into a
# smooth function of the angle (a constant plus cos/sin of it), that error is exactly what the dominant
# modes describe: keeping them keeps it, and only `L = 0` (or, partly, the uncentred L = 1) comes near
# the paper's 63 %.

# %%
rows = []
for centerfns in (True, False):
    for L in ((0, 1, 2, 3) if centerfns else (1, 2, 3)):
        res = run_robot_arm(radii=(1.0, 2.0), seed=0, components=L, centerfns=centerfns)
        for row in res.rows:
            rows.append(
                dict(centred=centerfns, L=L, radius_cm=row.radius_cm, before=row.before_deg,
                     after=row.after_deg, reduction_pct=row.reduction_pct,
                     truth_before=row.truth_before_deg, truth_after=row.truth_after_deg)
            )
sweep = pd.DataFrame(rows)
print(sweep.round(2).to_string(index=False))

fig, ax = plt.subplots(figsize=(6, 3.5))
for (centerfns, radius), group in sweep.groupby(["centred", "radius_cm"]):
    ax.plot(group["L"], group["reduction_pct"], "o-", label=f"{'centred' if centerfns else 'uncentred'}, {radius:g} cm")
ax.axhline(63, color="grey", ls=":", label="paper: 63 %")
ax.set(xlabel="modes kept L", ylabel="reduction of variation (%)", title="Filter settings")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## Against the truth
# The reference session itself sits on the programmed angle (up to measurement noise), so "closer to
# the reference" and "closer to the truth" nearly coincide here. What no filter can remove is the
# error the sessions share: their mean error. The filter only acts on how sessions differ from each
# other.

# %%
truth_gap = result.curves[1].sessions.mean(axis=0) - result.curves[1].truth
print(f"2 cm: mean session error vs truth, averaged over the cycle: {np.mean(np.abs(truth_gap)):.2f} deg")
