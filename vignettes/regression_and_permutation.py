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
# # Where along the cycle does a factor matter? Permutation tests and bands
#
# Two groups of knee-flexion curves, or knee flexion against walking speed: the question is not
# only *whether* the factor matters but *where* in the gait cycle. Asking it at each of 101 points
# with a pointwise 5 % test finds "effects" almost anywhere by chance; the one idea of this page
# is that the threshold must hold **over the whole cycle at once**: the 95 % quantile of the
# *maximum* statistic (R fda's `tperm.fd`, here `mocapfda.rfda.tperm_fd`), or a simultaneous band
# for a regression coefficient (`fregress` with `bootstrap_fregress_bands`).
#
# The curves are mocapfda's own simulated subjects (`mocapfda.simulate.gait.draw_subjects`: each
# subject's knee flexion from the normative curve with individual offsets and amplitudes) plus
# known effects we add, so every answer can be checked against the truth. No R is needed.

# %%
import matplotlib.pyplot as plt
import numpy as np
from skfda.representation.basis import FourierBasis

from mocapfda import rfda
from mocapfda._seeds import as_generator, child, root_seed
from mocapfda.simulate.gait import draw_subjects
from mocapfda.simulate.gait_model import GENERATED_VARIABLES, normative_angles

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

SEED = 0
N = 40  # subjects: 20 per group
NPERM = 2000
NBOOT = 1000
root = root_seed(SEED)
KNEE = GENERATED_VARIABLES.index("knee_y")
t = np.linspace(0.0, 1.0, 101)  # fraction of the gait cycle from heel strike
subjects = draw_subjects(N, seed=child(root, 0))
natural = np.array([normative_angles(t, s.coefficients)[:, KNEE] for s in subjects])  # (N, 101), deg
noise = as_generator(child(root, 1)).normal(0.0, 0.5, size=natural.shape)  # 0.5 deg measurement noise


def bump(centre: float, width: float) -> np.ndarray:
    return np.exp(-0.5 * ((t - centre) / width) ** 2)


# the known effects: group B flexes 4 deg more around 70 % of the cycle (mid-swing)
group = np.repeat([0.0, 1.0], N // 2)
GROUP_EFFECT = 4.0 * bump(0.70, 0.05)
# and, for the regression, each SD of walking speed adds 2.5 deg around 15 % (loading response)
speed = np.array([s.speed_m_s for s in subjects])
z = (speed - speed.mean()) / speed.std(ddof=1)
BETA_SPEED = 2.5 * bump(0.15, 0.06)

basis = FourierBasis((0.0, 1.0), 21)  # 10 harmonics: the 0.05-wide bump needs more than the curves' 6


def to_fd(values: np.ndarray):
    """Curves (N, 101) -> FDataBasis, least squares on the Fourier basis (R: smooth.basis, lambda 0)."""
    return rfda.smooth_basis(t, values.T, basis).fd


print(
    f"{N} subjects, speed {speed.min():.2f}-{speed.max():.2f} m/s; knee flexion {natural.min():.0f} to {natural.max():.0f} deg"
)

# %% [markdown]
# ## 1. No effect at all: how often does a pointwise test cry wolf?
#
# First the null case: the two groups are the same simulated population (no effect added). A 5 %
# test at each point should find nothing, yet with 101 correlated points the pointwise thresholds
# (`qvals_pts`, the per-point 95 % quantiles of the permutation distribution) are crossed
# somewhere far more often than 5 % of the time. We count it over 100 random splits of the 40
# null curves.

# %%
null_fd = to_fd(natural + noise)
rng = as_generator(child(root, 2))
crossed_pointwise = crossed_max = 0
N_SPLITS = 100
for k in range(N_SPLITS):
    idx = rng.permutation(N)
    res = rfda.tperm_fd(null_fd[idx[: N // 2]], null_fd[idx[N // 2 :]], nperm=500, seed=child(root, 3, k))
    crossed_pointwise += bool(np.any(res.Tvals > res.qvals_pts))
    crossed_max += bool(res.Tobs > res.qval)
share_pointwise, share_max = crossed_pointwise / N_SPLITS, crossed_max / N_SPLITS


def binomial_ci(share: float, n: int) -> tuple[float, float]:
    """95 % Wilson interval of a proportion (n trials)."""
    zc = 1.959964
    centre = (share + zc**2 / (2 * n)) / (1 + zc**2 / n)
    half = zc * np.sqrt(share * (1 - share) / n + zc**2 / (4 * n**2)) / (1 + zc**2 / n)
    return centre - half, centre + half


lo_p, hi_p = binomial_ci(share_pointwise, N_SPLITS)
lo_m, hi_m = binomial_ci(share_max, N_SPLITS)
print(f"null splits with a 'significant' point: pointwise thresholds {share_pointwise:.0%} [{lo_p:.0%}, {hi_p:.0%}]")
print(
    f"                                         the maximum's threshold {share_max:.0%} [{lo_m:.0%}, {hi_m:.0%}] (nominal 5 %)"
)

# %% [markdown]
# ## 2. Two groups with a real difference: `tperm_fd`
#
# Now group B gets its known extra 4 degrees of mid-swing flexion. `tperm_fd` computes the
# Welch-type statistic `|m1(t) - m2(t)| / sqrt(v1(t)/n1 + v2(t)/n2)` at each point, permutes the
# group labels `NPERM` times and takes the 95 % quantile of the permuted *maxima* as one threshold
# for the whole cycle. Where the observed statistic is above it, the groups differ.

# %%
curves = natural + noise + np.outer(group, GROUP_EFFECT)
fd = to_fd(curves)
res = rfda.tperm_fd(fd[: N // 2], fd[N // 2 :], nperm=NPERM, seed=child(root, 4))


def regions(mask: np.ndarray) -> list[tuple[float, float]]:
    """Runs of True as (first, last) % of the cycle."""
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(int), 0]))
    return [(float(t[a] * 100), float(t[b - 1] * 100)) for a, b in zip(edges[::2], edges[1::2])]


found = regions(res.Tvals > res.qval)
true_region = GROUP_EFFECT > 0.5  # where the added effect exceeds 0.5 deg
print(f"max |t| = {res.Tobs:.2f}, threshold of the maximum = {res.qval:.2f}, p = {res.pval:.4f} ({NPERM} permutations)")
print(f"pointwise thresholds range {res.qvals_pts.min():.2f}-{res.qvals_pts.max():.2f}")
print("regions found (% of cycle):", [f"{a:.0f}-{b:.0f}" for a, b in found])
print("true effect above 0.5 deg (% of cycle):", [f"{a:.0f}-{b:.0f}" for a, b in regions(true_region)])
pointwise_found = regions(res.Tvals > res.qvals_pts)
print("regions the pointwise thresholds would report:", [f"{a:.0f}-{b:.0f}" for a, b in pointwise_found])

fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4))
pct = t * 100
for g, colour, label in ((0, "C0", "group A"), (1, "C1", "group B (+ known effect)")):
    rows = curves[group == g]
    left.plot(pct, rows.T, color=colour, lw=0.5, alpha=0.35)
    left.plot(pct, rows.mean(axis=0), color=colour, lw=2.5, label=f"{label}, mean")
left.set_xlabel("gait cycle (% from heel strike)")
left.set_ylabel("knee flexion (deg, + flexed)")
left.legend(fontsize=8)
right.plot(pct, res.Tvals, color="k", label="observed |t(t)|")
right.axhline(res.qval, color="C3", label=f"threshold of the maximum ({res.qval:.2f})")
right.plot(pct, res.qvals_pts, color="C3", ls=":", label="pointwise thresholds")
for a, b in found:
    right.axvspan(a, b, color="C3", alpha=0.15)
right.set_xlabel("gait cycle (% from heel strike)")
right.set_ylabel("|t| (Welch statistic)")
right.legend(fontsize=8)
fig.tight_layout()
show(fig)

# %% [markdown]
# The maximum's threshold finds the one real region, narrower than the 60-80 % where the added
# effect exceeds half a degree: at its edges the effect is small against the subjects' spread, and
# 20 curves a group cannot resolve it there. The dotted pointwise thresholds also "find" the
# regions printed above, where nothing was added (pre-swing, and late swing across heel strike):
# the false alarms of section 1, seen on one data set.
#
# ### Beside SPM{t}
#
# Statistical parametric mapping (spm1d's `ttest2`) computes the same statistic when the groups
# have equal size, and takes its threshold from random field theory instead of permutations
# (a smooth Gaussian field with a smoothness estimated from the residuals). `docs/inference.md`
# compares the two on R's data sets; here is the same comparison on these curves.

# %%
try:
    import spm1d
except ImportError:
    print('skipped: spm1d is not installed (pip install ".[test]" or pip install spm1d)')
else:
    values = rfda.eval_fd(res.argvals, fd)  # (101, N), the points tperm_fd used
    spm = spm1d.stats.ttest2(values[:, N // 2 :].T, values[:, : N // 2].T, equal_var=True)
    inference = spm.inference(alpha=0.05, two_tailed=True)
    spm_regions = regions(np.abs(np.asarray(spm.z)) > inference.zstar)
    print(
        f"SPM{{t}}: max |t| = {np.abs(spm.z).max():.2f} (tperm_fd {res.Tobs:.2f}), RFT threshold {inference.zstar:.2f} "
        f"(permutation {res.qval:.2f}), FWHM {spm.fwhm:.1f} points"
    )
    print("SPM regions (% of cycle):", [f"{a:.0f}-{b:.0f}" for a, b in spm_regions])

# %% [markdown]
# ## 3. A continuous covariate: functional regression with a simultaneous band
#
# Knee flexion against standardised walking speed, `y_i(t) = beta_0(t) + z_i beta_1(t) + e_i(t)`
# (`rfda.fregress`, R's `fRegress`), where we added a known `beta_1`: 2.5 degrees per SD of speed
# around 15 % of the cycle (loading response). R gives pointwise standard errors only;
# `bootstrap_fregress_bands` resamples subjects and gives a pointwise band and a simultaneous one
# (one constant times the standard error, from the bootstrap distribution of the maximum
# studentised deviation). Only the simultaneous band licenses a statement about the whole curve.

# %%
y = natural + noise + np.outer(z, BETA_SPEED)
yfd = to_fd(y)
betas = [rfda.fdpar(basis)] * 2
fit = rfda.fregress(yfd, [np.ones(N), z], betas)
bands = rfda.bootstrap_fregress_bands(yfd, [np.ones(N), z], betas, nboot=NBOOT, seed=child(root, 5))
band = bands[1]
truth = np.interp(band.argvals, t, BETA_SPEED)
fitted = fit.betaestlist[1](band.argvals).ravel()
covers_sim = bool(band.covers(truth, simultaneous=True).all())
covers_pt = float(band.covers(truth, simultaneous=False).mean())
excludes_zero = regions((band.lower_simultaneous > 0) | (band.upper_simultaneous < 0))
print(f"fregress and the band's estimate agree to {np.abs(fitted - band.estimate).max():.1e} deg")
print(f"simultaneous constant {band.simultaneous_crit:.2f} (pointwise 1.96 would be the normal value)")
print(
    f"the simultaneous band holds the true beta_1 over the whole cycle: {covers_sim}; the pointwise one at {covers_pt:.0%} of points"
)
print("where the simultaneous band excludes 0 (% of cycle):", [f"{a:.0f}-{b:.0f}" for a, b in excludes_zero])
print("true beta_1 above 0.5 deg (% of cycle):", [f"{a:.0f}-{b:.0f}" for a, b in regions(BETA_SPEED > 0.5)])

fig, ax = plt.subplots(figsize=(8, 4))
ax.fill_between(
    band.argvals * 100,
    band.lower_simultaneous,
    band.upper_simultaneous,
    color="C0",
    alpha=0.2,
    label=f"simultaneous 95 % band (c = {band.simultaneous_crit:.2f})",
)
ax.fill_between(
    band.argvals * 100, band.lower_pointwise, band.upper_pointwise, color="C0", alpha=0.35, label="pointwise 95 % band"
)
ax.plot(band.argvals * 100, band.estimate, color="C0", label="estimate (fregress)")
ax.plot(band.argvals * 100, truth, color="k", ls="--", label="true beta_1 (added)")
ax.axhline(0, color="0.5", lw=0.5)
ax.set_xlabel("gait cycle (% from heel strike)")
ax.set_ylabel("beta_1(t): deg of knee flexion per SD of speed")
ax.legend(fontsize=8)
fig.tight_layout()
show(fig)

# %% [markdown]
# The simultaneous band is wider than the pointwise one by the ratio of its constant to the
# pointwise quantile; that is the price of a statement about the whole cycle. It excludes zero
# only around the loading response, where the speed effect was put, and nowhere else.
#
# ## What to remember

# %%
take_home(
    f"On null curves a pointwise 5 % test flagged some point of the cycle in {share_pointwise:.0%} of "
    f"{N_SPLITS} splits (95 % CI {lo_p:.0%}-{hi_p:.0%}); the maximum's threshold in {share_max:.0%} "
    f"({lo_m:.0%}-{hi_m:.0%}), near the nominal 5 %.\n"
    f"With a known 4 deg mid-swing difference, tperm_fd (threshold {res.qval:.2f}, p = {res.pval:.4f}) found "
    + ", ".join(f"{a:.0f}-{b:.0f} %" for a, b in found)
    + " of the cycle (true effect above 0.5 deg: "
    + ", ".join(f"{a:.0f}-{b:.0f} %" for a, b in regions(true_region))
    + f"). The simultaneous band of a speed coefficient (c = {band.simultaneous_crit:.2f}, not 1.96) "
    f"{'covers' if covers_sim else 'misses'} the true coefficient over the whole cycle."
)
