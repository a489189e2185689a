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
# the truth?". One seed, `SEED`, for the whole vignette: simulating the full design once takes the
# time printed below (measured on the machine that ran this page; the whole experiment over ten
# seeds takes about ten times as long, plus the filters), so the uncertainty shown here is the spread
# over the ten simulated subjects (each an independent draw of subject and placement errors); the
# robot-arm vignette and `mocapfda gait --seeds 10` show the spread over seeds.

# %%
import time

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator
from scipy import stats
from skfda import FDataGrid
from skfda.representation.basis import FourierBasis

from mocapfda import FPCAFilter, rfda
from mocapfda.experiments.gait import DEFAULT_N_BASIS, PAPER_REDUCTION_PCT, run_gait, sweep
from mocapfda.experiments.gait.curves import gait_session_curves
from mocapfda.filter import loso_n_components
from mocapfda.metrics import between_session_variance

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

SEED = 0
SUBJECT = 0  # the subject drawn in the figures
VARIABLE = "hip_x"  # the variable whose modes are drawn

# %% [markdown]
# ## Simulate the full design once
# Lower-limb model → marker trajectories with session-specific placement errors and Codamotion
# noise → segment frames by Gram-Schmidt → joint angles in the clinical sequences (flexion or pitch
# first; the paper's R = Rx·Ry·Rz would put the foot's large swing pitch in the middle, where
# misplaced markers take it to the singularity, see `mocapfda.angles.CLINICAL_SEQUENCES`) → right heel contacts detected
# from the markers → strides, linearly time-normalised → each session's curve is the mean over its
# trials' strides. The arrays are `(subjects, sessions, points, variables)`.

# %%
started = time.perf_counter()
curves = gait_session_curves(n_subjects=10, n_sessions=10, n_trials=6, radius_cm=2.0, seed=SEED)
print(f"one seed of the design (10 x 10 x 6 trials) simulated in {time.perf_counter() - started:.1f} s here")
print("sessions:", curves.sessions.shape, "variables:", ", ".join(curves.variables))
errors_ms = curves.contact_error_frames / curves.settings["fs"] * 1000
print(
    f"heel contacts: {errors_ms.size} matched, detection error mean {errors_ms.mean():+.1f} ms, "
    f"max |error| {np.abs(errors_ms).max():.1f} ms"
)

# %% [markdown]
# ## What the 15 names mean
# A variable is `<joint>_<axis>`: the rotation about that axis of the segment frames (X forward, Y to
# the subject's left, Z up or along the limb), right leg, signs by the right-hand rule in those axes
# (`mocapfda.simulate.gait_model`, "model signs"). Hip, knee and ankle are the child segment relative
# to its parent in the Grood-Suntay joint coordinate system (flexion first, `yxz`); the pelvis is
# relative to the laboratory (`zxy`: rotation, obliquity, tilt) and the foot too (`yxz`). Where the
# model sign differs from the clinical convention, the clinical name is negative:

# %%
MEANING = {
    "pelvis_x": ("pelvic obliquity", "left side up (right side down)"),
    "pelvis_y": ("pelvic tilt", "anterior tilt"),
    "pelvis_z": ("pelvic rotation", "right side forward"),
    "hip_x": ("hip ab/adduction", "adduction"),
    "hip_y": ("hip flexion/extension", "extension (flexion is negative)"),
    "hip_z": ("hip internal/external rotation", "internal rotation"),
    "knee_x": ("knee varus/valgus", "varus (adduction)"),
    "knee_y": ("knee flexion/extension", "flexion"),
    "knee_z": ("knee internal/external rotation", "internal rotation"),
    "ankle_x": ("ankle inversion/eversion", "inversion"),
    "ankle_y": ("ankle dorsi/plantarflexion", "plantarflexion (dorsiflexion is negative)"),
    "ankle_z": ("ankle internal/external rotation", "internal rotation"),
    "foot_x": ("foot roll in the lab", "medial edge up"),
    "foot_y": ("foot pitch in the lab", "toe down"),
    "foot_z": ("foot progression in the lab", "toe in (internal)"),
}
truth = curves.truth_markers.mean(axis=0)  # unperturbed-marker curves, mean of the ten subjects
names = pd.DataFrame(
    [(v, *MEANING[v], truth[:, i].min(), truth[:, i].max()) for i, v in enumerate(curves.variables)],
    columns=["variable", "anatomical angle", "positive means", "min over stride (deg)", "max (deg)"],
).set_index("variable")
print(names.to_string(float_format=lambda x: f"{x:.1f}"))
# the signs, checked on the simulated walking (mean truth curve of the ten subjects): the knee flexes
# to about 60 deg in swing, the hip is flexed (negative) at heel strike, the ankle plantarflexes at toe-off
sw = (curves.argvals > 60) & (curves.argvals < 90)
ix = {v: i for i, v in enumerate(curves.variables)}
print(
    f"knee_y peak in swing {truth[sw, ix['knee_y']].max():.1f} deg; hip_y at heel strike {truth[0, ix['hip_y']]:.1f} deg; "
    f"ankle_y largest at {curves.argvals[truth[:, ix['ankle_y']].argmax()]:.0f} % of the stride"
)

# %% [markdown]
# ## Figures 5 and 6 redrawn
# One subject's ten sessions, before and after the filter (centred f-PCA, L = 1, Fourier basis of
# 21 functions), with the unperturbed-marker truth dashed. Each variable keeps the same y range in
# both figures, so before and after compare panel by panel.

# %%
result = run_gait(curves=curves, n_components=1)
both = np.concatenate([curves.sessions[SUBJECT], result.filtered[SUBJECT]])
limits = [(both[..., v].min() - 1, both[..., v].max() + 1) for v in range(len(curves.variables))]


def panels(data, title):
    fig, axes = plt.subplots(5, 3, figsize=(10, 12), sharex=True)
    for v, name in enumerate(curves.variables):
        ax = axes[v // 3, v % 3]
        ax.plot(curves.argvals, data[SUBJECT, :, :, v].T, lw=0.7)
        ax.plot(curves.argvals, curves.truth_markers[SUBJECT, :, v], "k--", lw=1.2)
        ax.set_title(f"{name}: {MEANING[name][0]}", fontsize="small")
        ax.set_ylim(limits[v])
        ax.set_ylabel("deg, + " + MEANING[name][1].split(" (")[0], fontsize="x-small")
    for ax in axes[-1]:
        ax.set_xlabel("stride (% from right heel strike)")
    handles = [plt.Line2D([], [], color="tab:blue", lw=0.7), plt.Line2D([], [], color="k", ls="--", lw=1.2)]
    fig.legend(handles, ["one line per session", "truth (unperturbed markers)"], loc="lower center", ncol=2, fontsize=9)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.025, 1, 0.98))
    show()


panels(curves.sessions, f"Subject {SUBJECT}, ten sessions before the filter (cf. Figure 5)")
panels(result.filtered, f"Subject {SUBJECT}, ten sessions after the filter, centred L = 1 (cf. Figure 6)")

# %% [markdown]
# ## The per-variable table
# Between-session variance (deg², mean over the stride of the pointwise variance across sessions)
# before and after, its reduction, and the RMS error against the unperturbed-marker truth; all
# averaged over subjects.

# %%
table = pd.DataFrame([r.__dict__ for r in result.rows]).set_index("variable")
table["paper_reduction_pct"] = [PAPER_REDUCTION_PCT.get(v, np.nan) for v in table.index]
table = table[
    ["before", "after", "reduction_pct", "paper_reduction_pct", "truth_rmse_before_deg", "truth_rmse_after_deg"]
]
print(table.to_string(float_format=lambda v: f"{v:.2f}", na_rep="-"))
ratio_of_means = 100 * (table.before.mean() - table.after.mean()) / table.before.mean()
print(
    f"\nmean over the 15 variables of the per-variable reductions: {result.mean_reduction_pct:.2f} % "
    f"(paper: {PAPER_REDUCTION_PCT['mean']} %)"
)
print(f"reduction of the mean variance (the 'before' and 'after' columns averaged first): {ratio_of_means:.2f} %")

# %% [markdown]
# Two "mean" reductions, and which is which: the paper's figure is an *averaged improvement*, the
# mean over variables (and here over subjects) of each one's percentage reduction; that is
# `result.mean_reduction_pct`, the first line above. Averaging the variances first and then taking
# the reduction (second line) weights each variable by its variance, so the high-variance variables
# (foot_x, ankle_x, knee_z), where the filter removes little, dominate it. The paper's convention is
# the first; we follow it and print the second so the table's own columns can be checked.
#
# Either way the paper's filter (keep the dominant mode) removes a few percent, not 95 %. How
# much that varies between subjects, each an independent draw:

# %%
before_s = np.array([between_session_variance(s, ddof=1) for s in curves.sessions])  # (subjects, 15)
after_s = np.array([between_session_variance(s, ddof=1) for s in result.filtered])
per_subject = (100 * (before_s - after_s) / before_s).mean(axis=1)
half = stats.t.ppf(0.975, per_subject.size - 1) * per_subject.std(ddof=1) / np.sqrt(per_subject.size)
print("mean reduction over the 15 variables, per subject (%):", np.round(per_subject, 2))
print(
    f"over the {per_subject.size} subjects: mean {per_subject.mean():.2f} %, SD {per_subject.std(ddof=1):.2f}, "
    f"range {per_subject.min():.2f}-{per_subject.max():.2f}, 95 % CI of the mean "
    f"{per_subject.mean() - half:.2f}-{per_subject.mean() + half:.2f} %"
)

# %% [markdown]
# The spread over seeds (whole new designs) is what `mocapfda gait --seeds 10` measures
# (`seeds_gait`; the README's gait table comes from it): it runs the design ten times, so about ten
# times the simulation time printed at the top of this page plus the filters, too long for a vignette.
#
# ## The modes: placement error *is* the dominant mode
# For one subject and one variable (`VARIABLE`), the filter's f-PCA: a perturbation plot as R's
# `plot.pca.fd` draws it (`rfda.plot_pca_fd`: the mean, and mean ± 2 √value_k · harmonic_k), the
# scree, and the scores of PC1 against PC2 with the sessions labelled.

# %%
v = curves.variables.index(VARIABLE)
basis = FourierBasis((0.0, 100.0), n_basis=DEFAULT_N_BASIS)
Xv = FDataGrid(curves.sessions[SUBJECT, :, :, v], grid_points=curves.argvals)
fv = FPCAFilter(n_components=1, basis=basis).fit(Xv)
pca = fv.pca_
t = curves.argvals
# R's plot.pca.fd: '+' and '-' mark mean ± 2 √value · harmonic; plot_pca_fd returns the Figure (shown below)
perturbation = rfda.plot_pca_fd(pca, nx=t, harm=[1, 2, 3])
for ax in perturbation.axes:
    ax.set(xlabel="stride (%)", ylabel=f"{VARIABLE} (deg)")
perturbation.suptitle(f"Subject {SUBJECT}, {VARIABLE} ({MEANING[VARIABLE][0]}): the first three modes")
show(perturbation)

# %%
modes = np.arange(1, fv.n_available_ + 1)
share = pca.values[: modes.size] / pca.values.sum()
fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
axes[0].bar(modes, 100 * share, color="tab:grey", label="per mode")
axes[0].plot(modes, 100 * np.cumsum(share), "ko-", label="cumulative")
axes[0].set(xlabel="mode", ylabel="variance (%)", xticks=modes, ylim=(0, 105), title=f"Scree, {VARIABLE}")
axes[0].legend(fontsize=8)
axes[1].axhline(0, color="grey", lw=0.5)
axes[1].axvline(0, color="grey", lw=0.5)
axes[1].scatter(pca.scores[:, 0], pca.scores[:, 1])
for i, (s1, s2) in enumerate(pca.scores[:, :2]):
    axes[1].annotate(f"{i + 1}", (s1, s2), textcoords="offset points", xytext=(4, 3), fontsize=8)
axes[1].set(xlabel="PC1 score (deg·√%)", ylabel="PC2 score (deg·√%)", title="Scores (labels: session)")
fig.tight_layout()
show()

# %% [markdown]
# The simulation knows each session's placement error exactly: the same trials and noise measured
# with the markers on their nominal spots (`sessions_clean`) differ from the sessions by the
# placement alone. Two checks, for every variable of this subject: how much of the between-session
# variance is placement error (its between-session variance over the sessions'), and how closely the
# PC1 scores follow each session's mean placement error (correlation).

# %%
rows = []
for j, name in enumerate(curves.variables):
    sessions_j = curves.sessions[SUBJECT, :, :, j]
    error_j = sessions_j - curves.sessions_clean[SUBJECT, :, :, j]
    f = FPCAFilter(n_components=1, basis=basis).fit(FDataGrid(sessions_j, grid_points=t))
    rows.append(
        {
            "variable": name,
            "PC1 varprop (%)": 100 * f.pca_.varprop[0],
            "placement share of the variance (%)": 100
            * between_session_variance(error_j)
            / between_session_variance(sessions_j),
            "corr(PC1 score, mean placement error)": np.corrcoef(f.pca_.scores[:, 0], error_j.mean(axis=1))[0, 1],
        }
    )
modes_table = pd.DataFrame(rows).set_index("variable")
print(modes_table.to_string(float_format=lambda x: f"{x:.3f}"))
print(
    f"|corr| >= 0.95 for {int((modes_table.iloc[:, 2].abs() >= 0.95).sum())} of 15 variables; "
    f"PC1 carries {modes_table.iloc[:, 0].min():.0f}-{modes_table.iloc[:, 0].max():.0f} % of the variance"
)

# %% [markdown]
# The between-session variance is placement error (the share is about 100 %: the clean sessions
# vary little), the first mode carries most of it, and its scores follow each session's mean
# placement offset (the correlations above). Keeping the dominant mode keeps the error; this is the
# whole story of the small reductions.
# (A share slightly above 100 % means the error and the trial-to-trial variation happen to partly
# cancel.)
#
# ## L, centring, and keeping or removing the dominant modes
# The sweep below, on the same sessions: the paper's filter (keep the L dominant modes, centred or
# uncentred), and the complement, which keeps the mean and *removes* the L dominant modes
# (`FPCAFilter(keep="minor")`; `keep=("minor",)` in `sweep`, `--remove-dominant` on the CLI). Equation
# 17 of the paper names the sum of the minor modes `x^(filtered)` while its text says the dominant
# mode is kept: removing is the literal reading of that term, and it is the reading whose numbers
# look like the paper's.

# %%
grid = pd.DataFrame(
    sweep(curves, n_components=(1, 2, 3), centering=(True, False))
    + sweep(curves, n_components=(1, 2, 3), centering=(True,), keep=("minor",))
)
print(grid.round(2).to_string(index=False))

fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
for (kept, centred), group in grid.groupby(["keep", "centering"]):
    remove = kept == "minor"
    label = f"{'remove' if remove else 'keep'} L dominant, {'centred' if centred else 'uncentred'}"
    style = "s--" if remove else ("o-" if centred else "^-")
    axes[0].plot(group["n_components"], group["mean_reduction_pct"], style, label=label)
    axes[1].plot(group["n_components"], group["truth_rmse_after_deg"], style, label=label)
axes[0].axhline(PAPER_REDUCTION_PCT["mean"], color="grey", ls=":", label=f"paper: {PAPER_REDUCTION_PCT['mean']} %")
axes[1].axhline(grid["truth_rmse_before_deg"].iloc[0], color="grey", ls=":", label="before filtering")
axes[0].set(xlabel="modes L", ylabel="mean variance reduction (%)", ylim=(0, 100))
axes[1].set(xlabel="modes L", ylabel="RMSE vs truth (deg)", ylim=(0, 1.15 * grid["truth_rmse_before_deg"].max()))
for ax in axes:
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend(fontsize=7)
fig.tight_layout()
show()
one = grid[(grid["n_components"] == 1) & (grid["keep"] == "minor")].iloc[0]
print(
    f"removing the first mode: mean variance reduction {one['mean_reduction_pct']:.1f} % "
    f"(paper: {PAPER_REDUCTION_PCT['mean']} %), RMSE vs truth {one['truth_rmse_before_deg']:.2f} -> "
    f"{one['truth_rmse_after_deg']:.2f} deg"
)

# %% [markdown]
# ### How many modes do the sessions have? Cross-validated L
# `loso_n_components` leaves each session out in turn, fits the filter on the other nine, estimates
# the held-out session's scores from half its points and predicts the other half. Its minimum is the
# number of modes that predict a new session: here, how many shapes the placement error has.

# %%
cv_rows = []
for j, name in enumerate(curves.variables):
    L_cv, cv_err = loso_n_components(
        FDataGrid(curves.sessions[SUBJECT, :, :, j], grid_points=t), max_components=4, basis=basis
    )
    cv_rows.append((name, L_cv, cv_err))
L_chosen = np.array([L for _, L, _ in cv_rows])
print(f"subject {SUBJECT}, cross-validated L per variable:", {name: int(L) for name, L, _ in cv_rows})
fig, ax = plt.subplots(figsize=(6.5, 3.4))
for name, L_cv, cv_err in cv_rows:
    ax.plot(
        np.arange(cv_err.size),
        cv_err / cv_err[0],
        "-",
        lw=1.6 if name == VARIABLE else 0.6,
        color="tab:red" if name == VARIABLE else "0.6",
    )
    ax.plot(L_cv, cv_err[L_cv] / cv_err[0], "o", ms=3, color="tab:red" if name == VARIABLE else "0.4")
ax.set(
    xlabel="modes L",
    ylabel="CV prediction error / error at L = 0",
    yscale="log",
    title=f"Leave-one-session-out CV, subject {SUBJECT} (red: {VARIABLE}; dots: minima)",
)
ax.xaxis.set_major_locator(MaxNLocator(integer=True))
fig.tight_layout()
show()
relative = np.array([e / e[0] for _, _, e in cv_rows])  # (variables, L = 0..4)
print(f"L chosen: median {np.median(L_chosen):.0f}, range {L_chosen.min()}-{L_chosen.max()} over the 15 variables")
print(
    f"CV error left at L = 1: {100 * relative[:, 1].min():.1f}-{100 * relative[:, 1].max():.1f} % of L = 0's; "
    f"at L = 2: {100 * relative[:, 2].min():.2f}-{100 * relative[:, 2].max():.2f} %"
)

# %% [markdown]
# The CV minimum sits at or near the largest L tried, but the curve is flat long before: one mode
# takes away most of the prediction error and two leave well under 1 % of it (the lines above). The
# session curves are means over six trials, so noise is tiny and every placement-error shape is
# "predictable"; the practical reading is the elbow, one or two modes, the placement error's own
# shapes. CV is a guide to how many modes to *remove* when only placement error differs between
# sessions; with a real change between sessions it would count the change as a mode too (the
# vignette on what the filter keeps).

# %%
remove1 = grid[(grid["n_components"] == 1) & (grid["keep"] == "minor")].iloc[0]
take_home(
    f"The paper's filter as its text reads (keep the mean and the dominant mode) removes "
    f"{per_subject.mean():.1f} % of the between-session variance (95 % CI {per_subject.mean() - half:.1f}-"
    f"{per_subject.mean() + half:.1f} % over the {per_subject.size} subjects of seed {SEED}), not the paper's "
    f"{PAPER_REDUCTION_PCT['mean']} %.\nRemoving the dominant mode instead (its equation 17) removes "
    f"{remove1['mean_reduction_pct']:.1f} %: the dominant mode is the placement error."
)

# %% [markdown]
# ## The modelling choices: basis size and smoothing
# The gait filter fits each session curve with a Fourier basis of 21 functions (10 harmonics) and no
# roughness penalty. GCV for the chosen subject and variable, on a linear axis:

# %%
par = rfda.fdpar(basis)
log_lams = np.linspace(-4.0, 2.0, 25)
y = curves.sessions[SUBJECT, :, :, v].T  # R layout: points x sessions
gcv = rfda.lambda2gcv(log_lams, t, y, par).sum(axis=1)
best = rfda.optimise_lambda(t, y, par, bounds=(-4.0, 4.0))
shift = rfda.eval_fd(t, rfda.smooth_basis(t, y, rfda.fdpar(basis, lambda_=best.lambda_)).fd) - rfda.eval_fd(
    t, rfda.smooth_basis(t, y, par).fd
)
inside = (log_lams >= -2) & (log_lams <= 2)
print(
    f"{VARIABLE}: total GCV changes by {100 * (gcv[inside].max() / gcv[inside].min() - 1):.1f} % over log10 lambda "
    f"in [-2, 2]; optimum log10 lambda {best.log10_lambda:.2f}; that fit differs from lambda = 0 by at most "
    f"{np.abs(shift).max():.3f} deg"
)
fig, ax = plt.subplots(figsize=(6.5, 3.3))
ax.plot(log_lams, gcv, "o-", ms=3)
ax.axvline(best.log10_lambda, color="grey", ls=":", label="optimise_lambda")
ax.set(
    xlabel="log10 lambda",
    ylabel="total GCV (deg²)",
    ylim=(0, 1.1 * gcv.max()),
    title=f"GCV, subject {SUBJECT} {VARIABLE}, Fourier({DEFAULT_N_BASIS})",
)
ax.legend(fontsize=8)
fig.tight_layout()
show()

# %% [markdown]
# λ is weakly determined (the data are smooth: what the criterion trades is less than a hundredth
# of a degree, printed above), and the filter keeps the fit residual anyway. The number of basis
# functions, for the paper's filter and its complement (L = 1, centred; 21 is the sweep's):

# %%
by_basis = pd.DataFrame(
    [
        r | {"n_basis": nb}
        for nb in (11, 41)
        for r in sweep(curves, n_components=(1,), centering=(True,), n_basis=nb, keep=("dominant", "minor"))
    ]
    + [r | {"n_basis": DEFAULT_N_BASIS} for r in grid.to_dict("records") if r["n_components"] == 1 and r["centering"]]
).sort_values(["keep", "n_basis"])
print(by_basis[["n_basis", "keep", "mean_reduction_pct", "truth_rmse_after_deg"]].round(2).to_string(index=False))

# %% [markdown]
# ## Linear time normalisation or dynamic time warping
# The session curves above come from linearly normalised strides; the page *Linear time
# normalisation or dynamic time warping* (`time_normalisation.py`) compares the two on one
# subject's strides. The placement error is a per-session offset in angle, not a timing difference,
# so DTW is not expected to change the filter's story; `mocapfda gait --normalisation dtw` runs the
# whole experiment that way.
#
# ## Closer to each other, or closer to the truth?
# The best any filter that only pulls sessions together can do is replace every session by the
# sessions' mean; its distance to the truth is the error the sessions *share*, which no
# between-session method can see.

# %%
from mocapfda.experiments._report import interval_95
from mocapfda.metrics import rmse

# per subject (each an independent draw), so each bar gets its 95 % interval over the ten subjects
per_subject_rmse = {
    "truth RMSE before": [rmse(x, tr) for x, tr in zip(curves.sessions, curves.truth_markers)],
    "after (keep L = 1)": [rmse(x, tr) for x, tr in zip(result.filtered, curves.truth_markers)],
    "session mean (yardstick)": [
        rmse(x.mean(axis=0, keepdims=True), tr) for x, tr in zip(curves.sessions, curves.truth_markers)
    ],
}
means = pd.DataFrame({k: np.mean(v, axis=0) for k, v in per_subject_rmse.items()}, index=curves.variables)
halfwidth = pd.DataFrame(
    {
        k: [(lambda iv: iv.high - iv.mean)(interval_95(np.asarray(v)[:, j])) for j in range(15)]
        for k, v in per_subject_rmse.items()
    },
    index=curves.variables,
)
table_means = [r.truth_rmse_before_deg for r in result.rows]
print(
    f"these means vs the table's truth_rmse_before_deg: max |difference| {np.abs(means.iloc[:, 0] - table_means).max():.1e} deg"
)
ax = means.plot.bar(yerr=halfwidth, capsize=2, figsize=(10, 3.5), rot=45)
ax.set_ylabel("RMSE against the truth (deg)")
ax.set_xlabel("variable")
ax.set_title("RMSE against the unperturbed-marker truth: mean over 10 subjects, bars 95 % CI")
plt.tight_layout()
show()
print(means.mean().round(2).to_string())
