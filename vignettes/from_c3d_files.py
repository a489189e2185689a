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
# # From C3D files to filtered session curves
#
# A gait lab hands over a folder of C3D files: trials per subject and session. This vignette goes
# from such files to joint angles, cycles, session curves and the f-PCA filter, first on a **real**
# Vicon treadmill recording (shipped in `tests/data/real/`, MIT, from the `gaitalytics` package on
# PyPI), then on a folder of **simulated** gait trials written as C3D files, where the truth is known.
#
# Three pieces do the work:
#
# * `mocapfda.io`: `read_c3d` / `read_trc` / `read_csv` give one `Recording` (markers in metres,
#   rate, events, missing samples as NaN);
# * a marker-model TOML file: which markers make which segment, which joints, how to cut cycles;
# * `mocapfda.sessions` and the commands `mocapfda angles`, `curves`, `filter`.

# %%
import json
import re
import tempfile
from pathlib import Path

import ezc3d
import matplotlib.pyplot as plt
import numpy as np
from scipy import stats

from mocapfda.cli import main as mocapfda
from mocapfda.io import read_c3d
from mocapfda.model import read_model
from mocapfda.sessions import curves_to_fdatagrid, process_recording, read_curves, recording_angles

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

TREADMILL = Path("tests/data/real/treadmill_events.c3d")
MODEL = Path("tests/data/models/treadmill_knee.toml")
work = Path(tempfile.mkdtemp(prefix="mocapfda-vignette-"))

# %% [markdown]
# ## 1. A real recording
# The C3D file holds 78 marker trajectories in millimetres, Plug-in-Gait's model outputs (joint angles,
# forces, moments, powers: these are kept apart from the markers, in `outputs`), and the EVENT group with
# foot strikes and foot offs. Not all 78 are markers on the skin: the cell below sorts them by the file's
# own POINT parameters. The reader converts to metres, turns missing samples into NaN and checks the data it
# read against the file's header (a truncated file is an error, not a short recording).

# %%
rec = read_c3d(TREADMILL)
print(
    f"{rec.n_frames} frames at {rec.rate:g} Hz, first frame {rec.first_frame}, {len(rec.markers)} markers, "
    f"{len(rec.outputs)} model outputs, {len(rec.events)} events"
)
print("first events:", rec.events[:3])
print("missing samples in markers:", sum(rec.missing.values()))

# what the 78 are: POINT:MODELED_MARKERS lists the points Plug-in-Gait computed (its virtual markers);
# the segment-axis points (origin O, anterior A, lateral L, proximal P of the pelvis, femur, tibia, foot
# and toe: PELO, RFEO, ...) are computed by the model too; the rest were on the subject
point_group = ezc3d.c3d(str(TREADMILL))["parameters"]["POINT"]
modelled = set(point_group["MODELED_MARKERS"]["value"])
axis_points = {m for m in rec.markers if re.fullmatch(r"(PEL|[LR](FE|TI|FO|TO))[OALP]", m)}
skin = [m for m in rec.markers if m not in modelled | axis_points]
print(
    f"POINT:USED {point_group['USED']['value'][0]} = {len(rec.markers)} marker trajectories + {len(rec.outputs)} "
    f"model outputs; of the {len(rec.markers)}: {len(modelled)} in POINT:MODELED_MARKERS, {len(axis_points)} "
    f"segment-axis points, {len(skin)} skin markers"
)
print("skin markers:", ", ".join(skin))

# %% [markdown]
# ## 2. The marker model
# The model file names the markers of each segment as the arguments of `segment_frames`, the joints
# with their angle sequence and names, and how cycles are cut. This one uses the femur and tibia
# axis points Plug-in-Gait itself writes, and the file's own right foot strikes. It is checked
# before anything is computed: a marker the file lacks is named together with the closest labels.

# %%
print(MODEL.read_text())
model = read_model(MODEL)
print("variables:", model.variables)

# %% [markdown]
# Our angles from those segment points reproduce Plug-in-Gait's own `RKneeAngles` (to the float32
# precision a C3D file stores), which checks the reader, the lab axes, the frames and the `yxz`
# decomposition at once.

# %%
angles = recording_angles(rec, model)
pig = rec.outputs["RKneeAngles"]
ours = angles[list(model.variables)].to_numpy()
print(f"largest difference from Plug-in-Gait's knee angles: {np.nanmax(np.abs(ours - pig)):.1e} deg")

res = process_recording(rec, model)
print("cycles:", res.report["cycles_found"], "found,", res.report["cycles_kept"], "kept")
# the session curve is the mean stride; the band says how well these strides pin it down
pct = np.linspace(0, 100, res.cycles.shape[1])
fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
axes[0].plot(angles["time"], angles["knee_r.flexion"], lw=1, label="mocapfda")
axes[0].plot(angles["time"], pig[:, 0], "--", lw=1, label="Plug-in-Gait")
axes[0].set(xlabel="time (s)", ylabel="knee flexion (deg)", xlim=(0, 4))
axes[0].legend()
strides = res.cycles[:, :, 0]
mean_stride = strides.mean(axis=0)
half = stats.t.ppf(0.975, strides.shape[0] - 1) * strides.std(axis=0, ddof=1) / np.sqrt(strides.shape[0])
axes[1].plot(pct, strides.T, lw=0.6, color="0.6")
axes[1].fill_between(
    pct, mean_stride - half, mean_stride + half, color="tab:blue", alpha=0.35, label="95 % CI of the mean"
)
axes[1].plot(pct, mean_stride, color="tab:blue", lw=1.5, label="mean stride")
axes[1].set(
    xlabel="% of stride (right foot strike to the next)",
    ylabel="knee flexion (deg, + flexed)",
    title=f"{strides.shape[0]} strides (grey) and their mean",
)
axes[1].legend(fontsize=8)
fig.tight_layout()
show()

# %% [markdown]
# The same from the command line writes `angles.csv` (a `time` column and one column per angle) and
# a figure:

# %%
status = mocapfda(["angles", "--model", str(MODEL), str(TREADMILL), "--out", str(work / "angles")])
print("exit status", status, "->", sorted(p.name for p in (work / "angles").iterdir()))

# %% [markdown]
# ## 3. A folder of trials
# The package's gait simulation writes its trials as C3D files (`mocapfda gait --write-c3d DIR`
# does the same for the full design): here 2 subjects x 3 sessions x 2 trials, markers misplaced by
# up to 2 cm in each session, a static standing trial per subject (the shipped `lower_limb` model
# calibrates its anatomical frames from it) and a `manifest.csv` saying which file is which.

# %%
from mocapfda.experiments.gait.curves import gait_session_curves
from mocapfda.simulate.gait import write_gait_c3d

manifest = write_gait_c3d(work / "c3d", n_subjects=2, n_sessions=3, n_trials=2, seed=7)
print(manifest.read_text().splitlines()[:4])

# %% [markdown]
# A damaged file among them costs one line and the run goes on (exit status 1 at the end, every
# failure listed; `--strict` would stop at the first).

# %%
good = work / "c3d" / "S01" / "01" / "T1.c3d"
(work / "broken.c3d").write_bytes(good.read_bytes()[:50_000])
with manifest.open("a") as fh:
    fh.write("../broken.c3d,S01,01,T9,S01/static.c3d\n")
status = mocapfda(["curves", "--model", "lower_limb", "--manifest", str(manifest), "--out", str(work / "curves")])
print("exit status", status)
report = json.loads((work / "curves" / "cycles.json").read_text())
print(
    report["processed"],
    "of",
    report["files"],
    "files processed; failed:",
    [Path(f["file"]).name for f in report["failed"]],
)

# %% [markdown]
# `curves.parquet` is the tidy table (subject, session, trial, cycle, joint, angle, pct, value).
# `curves_to_fdatagrid` turns one variable into an `FDataGrid` of session curves (the mean of each
# session's strides). Read back from the files, they equal the simulation's own in-memory session
# curves up to the float32 precision of C3D:

# %%
table = read_curves(work / "curves" / "curves.parquet")
print(table.head(3).to_string())
sessions_fd = curves_to_fdatagrid(table, "knee.y")
mem = gait_session_curves(n_subjects=2, n_sessions=3, n_trials=2, seed=7)
k = mem.variables.index("knee_y")
diff = np.abs(sessions_fd.data_matrix[..., 0] - mem.sessions[:, :, :, k].reshape(6, -1)).max()
print(f"files vs in-memory session curves, knee_y: max |difference| = {diff:.1e} deg")

# %% [markdown]
# ## 4. The filter
# `mocapfda filter` runs the f-PCA filter per subject and per variable on the session curves and
# reports the between-session variance before and after. As the README's table says, the paper's
# filter (keep the mean and the dominant mode) changes little here: across one subject's sessions
# the placement errors *are* the dominant mode, so keeping it keeps them.
#
# The names are the shipped `lower_limb` model's `<joint>.<axis>`: the rotation about the segment's X
# (forward), Y (to the left) or Z (up, along the limb) axis, right leg, Grood-Suntay order (flexion
# first). `knee.y` is knee flexion (+ flexed), `hip.y` hip flexion (negative: + is extension in these
# right-hand-rule signs), `ankle.y` plantarflexion (+; dorsiflexion negative); `*.x` are ab/adduction
# (knee: varus/valgus, ankle: inversion/eversion) and `*.z` internal/external rotation. The gait vignette
# tabulates all fifteen with their ranges.

# %%
status = mocapfda(["filter", str(work / "curves" / "curves.parquet"), "--out", str(work / "filtered"), "--no-figures"])
summary = json.loads((work / "filtered" / "summary.json").read_text())
for var in ("hip.y", "knee.y", "ankle.y"):
    for subject, g in summary["variables"][var].items():
        print(f"{var:8s} {subject}: variance {g['variance_before']:.2f} -> {g['variance_after']:.2f} deg^2")

filtered_fd = curves_to_fdatagrid(read_curves(work / "filtered" / "curves.parquet"), "knee.y")
fig, axes = plt.subplots(1, 2, figsize=(10, 3.2), sharey=True)
for ax, fd, title in ((axes[0], sessions_fd, "session curves"), (axes[1], filtered_fd, "after the f-PCA filter")):
    ax.plot(fd.grid_points[0], fd.data_matrix[:3, :, 0].T, lw=1)
    ax.set(title=f"subject S01, knee_y: {title}", xlabel="% of stride")
axes[0].set_ylabel("knee flexion (deg)")
fig.tight_layout()
show()

# %% [markdown]
# ## 5. A fitted filter on a new session
# A lab that has recorded a subject several times can fit the filter on those sessions and apply
# it to the next one: `FPCAFilter` is a scikit-learn transformer, so `fit` learns the sessions'
# mean and modes and `transform` treats a session it has not seen. Here one subject, eight
# sessions written as C3D files: fitted on the first seven, applied to the eighth. The simulation
# also measured each session with the markers on their nominal spots (`sessions_clean`), so the
# new session's error against its own clean-marker curve is known before and after. Both
# readings of the paper: keep the dominant mode (its text) or remove it (`keep="minor"`, its
# equation 17).

# %%
from mocapfda.filter import FPCAFilter

one = write_gait_c3d(work / "one", n_subjects=1, n_sessions=8, n_trials=1, seed=11)
status = mocapfda(
    ["curves", "--model", "lower_limb", "--manifest", str(one), "--out", str(work / "one-curves"), "--no-figures"]
)
assert status == 0, f"mocapfda curves exited with {status}"
knee = curves_to_fdatagrid(read_curves(work / "one-curves" / "curves.parquet"), "knee.y")
fitted_on, new_session = knee[:7], knee[7:]
print("sessions:", knee.sample_names, "-> fit on the first 7, apply to", new_session.sample_names[0])
clean = gait_session_curves(n_subjects=1, n_sessions=8, n_trials=1, seed=11)
clean_new = clean.sessions_clean[0, 7, :, clean.variables.index("knee_y")]


def rms_from_clean(fd):
    return float(np.sqrt(np.mean((fd.data_matrix[0, :, 0] - clean_new) ** 2)))


treated = {}
for keep in ("dominant", "minor"):
    filt = FPCAFilter(n_components=1, keep=keep).fit(fitted_on)
    treated[keep] = filt.transform(new_session)
    print(
        f"keep={keep!r:11s} new session, RMS error against its clean-marker curve: "
        f"{rms_from_clean(new_session):.2f} -> {rms_from_clean(treated[keep]):.2f} deg"
    )

fig, ax = plt.subplots(figsize=(6, 3.2))
ax.plot(knee.grid_points[0], clean_new, "k", lw=2, label="clean markers (truth)")
ax.plot(knee.grid_points[0], new_session.data_matrix[0, :, 0], lw=1, label="new session as measured")
for keep, style in (("dominant", "--"), ("minor", ":")):
    ax.plot(knee.grid_points[0], treated[keep].data_matrix[0, :, 0], style, lw=1.5, label=f"transform, keep={keep!r}")
ax.set(xlabel="% of stride", ylabel="knee flexion (deg)", title="S01, session 08, knee_y")
ax.legend(fontsize=8)
fig.tight_layout()
show()

# %% [markdown]
# One new session is one draw. Every one of the eight sessions can play the new one in turn (fitted on
# the other seven), which gives eight draws and an interval for the mean change of the RMS error:

# %%
from mocapfda.experiments._report import interval_95

clean_all = clean.sessions_clean[0, :, :, clean.variables.index("knee_y")]
change = {"dominant": [], "minor": []}
for s in range(8):
    held_out, others = knee[s : s + 1], knee[[i for i in range(8) if i != s]]
    before_s = np.sqrt(np.mean((held_out.data_matrix[0, :, 0] - clean_all[s]) ** 2))
    for keep in change:
        out = FPCAFilter(n_components=1, keep=keep).fit(others).transform(held_out)
        change[keep].append(np.sqrt(np.mean((out.data_matrix[0, :, 0] - clean_all[s]) ** 2)) - before_s)
for keep, values in change.items():
    print(f"keep={keep!r:11s} change of the held-out session's RMS error (deg): {np.round(values, 2)}")
minor = interval_95(change["minor"])
dominant = interval_95(change["dominant"])
take_home(
    f"Fitted on seven sessions of a subject and applied to the eighth, removing the learnt dominant mode "
    f"changes the new session's knee-flexion error by {minor.format('+.2f')} deg RMS (mean [95 % CI] over the "
    f"8 sessions in turn); keeping it, as the paper's text does, by {dominant.format('+.2f')} deg."
)

# %% [markdown]
# Removing the mode learnt from the seven sessions takes a large part of the new session's
# placement error away, because a new placement error is, to a good approximation, another
# draw along the same few directions; keeping the dominant mode, as the paper's text has it,
# keeps that error. Seven sessions of one subject are few to learn a mode from, and one new
# session is one draw: the gait vignette and `mocapfda gait --seeds 10` give the spread.

# %%
import shutil

shutil.rmtree(work)  # the vignette's files were written to a temporary folder: leave nothing behind
