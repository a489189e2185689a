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
# # From scikit-fda to R conventions
#
# scikit-fda's `FPCA` and R fda's `pca.fd` (here `mocapfda.rfda.pca_fd`) solve the same eigenproblem,
# `Cov x = λ x` for the covariance operator of the curves, but they *report* it differently:
# different divisors, different sign rules, a different meaning of "uncentred", and a different way
# of integrating when the curves are on a grid. (Their smoothing-parameter searches also use
# different GCV formulas: the next page.) This vignette takes a scikit-fda user's FPCA, redoes it with `pca_fd`, and
# measures every line of the mapping. The same mapping, as a reference table, is in
# [`docs/skfda_to_r.md`](../docs/skfda_to_r.md).
#
# | scikit-fda | R fda / `mocapfda.rfda` | relation (measured below) |
# |---|---|---|
# | `FPCA.explained_variance_` | `pca_fd(...).values` | `explained_variance_ × (N−1)/N = values` |
# | `FPCA.explained_variance_ratio_` | `.varprop` | equal |
# | `FPCA.components_` | `.harmonics` | equal up to the sign of each harmonic |
# | `FPCA.transform(X)` | `.scores` | equal up to the same signs |
# | `FPCA(centering=False)` | `pca_fd(centerfns=False)` | **not** the same analysis |
# | `FPCA` on an `FDataGrid` | `pca_fd` on an fd object | grid quadrature (Simpson) vs exact integrals |
# | `LinearSmootherGeneralizedCVScorer` | `smooth_basis(...).gcv`, `lambda2gcv` | different formulas (next page) |
#
# Layout: scikit-fda puts samples first (`(n_curves, n_points)`); `mocapfda.rfda` keeps R's
# points-first layout (`(n_points, n_curves)`), so the data are transposed once on the way in.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from skfda import FDataGrid
from skfda.preprocessing.dim_reduction import FPCA
from skfda.representation.basis import BSplineBasis, FourierBasis

from mocapfda import rfda

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
    from vignettes._shared import robot_arm_curves
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home
    from _shared import robot_arm_curves

pd.set_option("display.width", 140)


def rel_diff(ours, theirs) -> float:
    """max |ours - theirs| / max |theirs|: one number per quantity, stable next to zero entries."""
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    return float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))


# %% [markdown]
# ## 1. Data: ten robot-arm sessions
# Ten sessions of the robot arm with every marker moved by 2 cm, each reduced to its mean flexion
# cycle on 101 points (0 … 100 % of the cycle). A scikit-fda user holds them as an `FDataGrid`.

# %%
curves = robot_arm_curves(2.0, n_sessions=10, seed=0)  # cached: the GCV page uses the same sessions
t = curves.argvals
X = FDataGrid(curves.sessions, grid_points=t, domain_range=(0.0, 100.0))
N = X.n_samples
print(f"{N} curves on {t.size} points; skfda layout {X.data_matrix.shape[:2]}, R layout {curves.sessions.T.shape}")

# %% [markdown]
# ## 2. A scikit-fda user's FPCA, and the same with `pca_fd`
# Cubic B-splines with 23 functions (knots every 5 %). scikit-fda: `to_basis` (least squares), then
# `FPCA`. mocapfda: `smooth_basis` (R's `smooth.basis`, here without penalty, so the same least
# squares), then `pca_fd` (R's `pca.fd`). Five harmonics, so that the sign rules get a chance to differ.

# %%
basis = BSplineBasis(domain_range=(0.0, 100.0), n_basis=23, order=4)
n_harm = 5

# the scikit-fda way
Xb = X.to_basis(basis)
fpca = FPCA(n_components=n_harm).fit(Xb)
sk_scores = fpca.transform(Xb)

# the R way, in R's layout
fit = rfda.smooth_basis(t, curves.sessions.T, basis)
pca = rfda.pca_fd(fit.fd, nharm=n_harm)

print(
    f"same coefficients from to_basis and smooth_basis: max rel diff {rel_diff(Xb.coefficients, fit.fd.coefficients):.1e}"
)

# %% [markdown]
# ## 3. Eigenvalues: 1/(N−1) against 1/N
# scikit-fda hands the (whitened) coefficient matrix to scikit-learn's `PCA`, whose
# `explained_variance_` divides by N − 1. R's `pca.fd` divides the coefficient cross-product by N
# (`Wmat <- crossprod(t(ctemp))/nrep`), and `pca_fd` keeps R's choice. The proportions are ratios,
# so the divisor cancels.

# %%
eig = pd.DataFrame(
    {
        "skfda explained_variance_": fpca.explained_variance_,
        "x (N-1)/N": fpca.explained_variance_ * (N - 1) / N,
        "pca_fd values": pca.values[:n_harm],
        "skfda ratio": fpca.explained_variance_ratio_,
        "pca_fd varprop": pca.varprop,
    },
    index=[f"PC{k + 1}" for k in range(n_harm)],
)
print(eig.to_string(float_format=lambda v: f"{v:.6g}"))
print(
    f"values:  max rel diff of explained_variance_ x (N-1)/N = {rel_diff(eig['x (N-1)/N'], pca.values[:n_harm]):.1e}"
    f"  (without the factor: {rel_diff(fpca.explained_variance_, pca.values[:n_harm]):.1e} = 1/(N-1))"
)
print(f"varprop: max rel diff = {rel_diff(fpca.explained_variance_ratio_, pca.varprop):.1e}")

# %% [markdown]
# ## 4. Signs: scikit-learn's rule against R's
# An eigenvector's sign is arbitrary; each library fixes it by a rule applied to the eigenvector `u`
# of the whitened problem. With `G = LLᵀ` the Gram matrix of the basis (Cholesky) and `c` the
# harmonic's coefficients, `u = Lᵀc` in both libraries.
#
# * scikit-learn (`svd_flip`, version ≥ 1.5) makes the **largest-magnitude entry** of `u` positive.
# * R's `pca.fd` makes the **sum of the entries** of `u` non-negative
#   (`eigvecc[, sumvecc < 0] <- -eigvecc[, sumvecc < 0]`), and `pca_fd` does the same.
#
# So to bring scikit-fda's components to R's convention, recompute `u` and apply R's rule:


# %%
def r_sign_rule(coefficients: np.ndarray, gram: np.ndarray) -> np.ndarray:
    """Signs (+1/-1) that give harmonics R's convention: the whitened eigenvector sums to >= 0.

    ``coefficients`` is (n_harmonics, n_basis) as in ``FPCA.components_.coefficients``;
    ``gram`` is the basis' Gram matrix, whose Cholesky factor whitens the coefficients.
    """
    u = np.linalg.cholesky(gram).T @ coefficients.T  # (n_basis, n_harmonics)
    return np.where(u.sum(axis=0) < 0, -1.0, 1.0)


gram = basis.gram_matrix()
u = np.linalg.cholesky(gram).T @ fpca.components_.coefficients.T
signs = r_sign_rule(fpca.components_.coefficients, gram)
sign_table = pd.DataFrame(
    {
        "largest |u| entry (sklearn: > 0)": u[np.argmax(np.abs(u), axis=0), np.arange(n_harm)],
        "sum of u (R: >= 0)": u.sum(axis=0),
        "flip to R": signs < 0,
    },
    index=eig.index,
)
print(sign_table.to_string(float_format=lambda v: f"{v:.4f}"))

aligned = fpca.components_.coefficients * signs[:, None]
print(f"harmonics as they come: max rel diff {rel_diff(fpca.components_.coefficients, pca.harmonics.coefficients):.1e}")
print(f"after R's sign rule:    max rel diff {rel_diff(aligned, pca.harmonics.coefficients):.1e}")
print(f"scores after the same signs: max rel diff {rel_diff(sk_scores * signs, pca.scores):.1e}")
print(f"mean curve: max rel diff {rel_diff(fpca.mean_.coefficients, pca.meanfd.coefficients):.1e}")

# %% [markdown]
# The flipped harmonics are the ones whose largest entry and whose sum disagree in sign: a harmonic
# with a big negative lobe and a positive average. The figure shows scikit-fda's harmonics as they
# come (dashed) over `pca_fd`'s (thick), then after R's rule.

# %%
grid = np.linspace(0.0, 100.0, 201)
ours = rfda.eval_fd(grid, pca.harmonics)
theirs = fpca.components_(grid)[..., 0].T
fig, axes = plt.subplots(1, 2, figsize=(11, 3.5), sharey=True)
for ax, s, title in zip(axes, (np.ones(n_harm), signs), ("scikit-fda as it comes", "after R's sign rule")):
    for k in range(n_harm):
        line = ax.plot(grid, ours[:, k], lw=4, alpha=0.35)[0]
        ax.plot(grid, s[k] * theirs[:, k], "--", color=line.get_color(), lw=1.2, label=f"PC{k + 1}")
    ax.set(title=title, xlabel="cycle (%)")
axes[0].set_ylabel("harmonic (thick: pca_fd, dashed: FPCA)")
axes[1].legend(fontsize=8, ncol=2)
show()

# %% [markdown]
# How often the rules disagree, over a few seeds, both radii and both bases (five harmonics each):

# %%
rows = []
for seed in range(4):
    for radius in (1.0, 2.0):
        c = robot_arm_curves(radius, n_sessions=10, seed=seed)
        for b in (FourierBasis((0.0, 100.0), n_basis=21), basis):
            fd_b = rfda.smooth_basis(c.argvals, c.sessions.T, b).fd
            sk = FPCA(n_components=n_harm).fit(fd_b)
            flips = r_sign_rule(sk.components_.coefficients, b.gram_matrix()) < 0
            agree = rel_diff(
                sk.components_.coefficients * np.where(flips, -1, 1)[:, None],
                rfda.pca_fd(fd_b, nharm=n_harm).harmonics.coefficients,
            )
            rows.append(
                dict(
                    seed=seed,
                    radius_cm=radius,
                    basis=type(b).__name__,
                    flipped=[k + 1 for k in np.flatnonzero(flips)],
                    rel_diff_after=agree,
                )
            )
flip_table = pd.DataFrame(rows)
print(flip_table.to_string(index=False, float_format=lambda v: f"{v:.1e}"))
print(
    f"harmonics flipped: {sum(map(len, flip_table.flipped))} of {n_harm * len(flip_table)}; "
    f"worst difference after R's rule: {flip_table.rel_diff_after.max():.1e}"
)

# %% [markdown]
# ## 5. `centering=False` is not `centerfns=FALSE`
# R's `pca.fd(centerfns = FALSE)` skips the centring and eigen-decomposes the raw second moment
# `C'C/N` (the paper's equation 11): the first harmonic then carries the mean shape. scikit-fda's
# `FPCA(centering=False)` skips *its own* centring, but the coefficient matrix then goes to
# scikit-learn's `PCA`, which always centres its input. So its components are the *centred*
# ones; only `transform` differs (it projects the uncentred curves, so the scores carry the mean).

# %%
fpca_nc = FPCA(n_components=n_harm, centering=False).fit(Xb)
pca_nc = rfda.pca_fd(fit.fd, nharm=n_harm, centerfns=False)
s_c = r_sign_rule(fpca_nc.components_.coefficients, gram)[:, None]
centring = pd.DataFrame(
    {
        "FPCA(centering=False) vs FPCA()": [
            rel_diff(fpca_nc.components_.coefficients, fpca.components_.coefficients),
            rel_diff(fpca_nc.explained_variance_, fpca.explained_variance_),
        ],
        "FPCA(centering=False) vs pca_fd(centerfns=True)": [
            rel_diff(fpca_nc.components_.coefficients * s_c, pca.harmonics.coefficients),
            rel_diff(fpca_nc.explained_variance_ * (N - 1) / N, pca.values[:n_harm]),
        ],
        "FPCA(centering=False) vs pca_fd(centerfns=False)": [
            rel_diff(fpca_nc.components_.coefficients * s_c, pca_nc.harmonics.coefficients),
            rel_diff(fpca_nc.explained_variance_ * (N - 1) / N, pca_nc.values[:n_harm]),
        ],
    },
    index=["harmonics (R signs)", "eigenvalues (x (N-1)/N)"],
).T
print(centring.to_string(float_format=lambda v: f"{v:.1e}"))
print("leading eigenvalue: centred", round(pca.values[0], 2), "| uncentred (R)", round(pca_nc.values[0], 2))

# the uncentred first harmonic is (nearly) the mean curve, normalised to unit L2 norm
mean_curve = rfda.eval_fd(grid, pca.meanfd)[:, 0]
mean_unit = mean_curve / np.sqrt(rfda.inprod(pca.meanfd, pca.meanfd)[0, 0])
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.plot(grid, rfda.eval_fd(grid, pca_nc.harmonics)[:, 0], lw=4, alpha=0.4, label="pca_fd(centerfns=False) PC1")
ax.plot(grid, mean_unit, "k--", lw=1.2, label="mean curve / its L2 norm")
ax.plot(grid, (s_c[0] * fpca_nc.components_(grid)[..., 0])[0], lw=1.5, label="FPCA(centering=False) PC1")
ax.set(xlabel="cycle (%)", ylabel="first harmonic", title="Uncentred: R's analysis and scikit-fda's")
ax.legend(fontsize=8)
show()

# %% [markdown]
# To run R's uncentred f-PCA from scikit-fda objects, call `pca_fd(fd, centerfns=False)`:
# it takes the `FDataBasis` as it is.
#
# ## 6. The grid path: Simpson weights
# Fitted on an `FDataGrid`, `FPCA` replaces the integrals by a weighted sum over the grid, with
# Simpson's weights by default (for 101 equally spaced points: `h/3 × (1, 4, 2, 4, …, 4, 1)`): the
# eigenvalues of `W^½ C W^½`, with `C` the covariance of the grid values and `W` the diagonal of
# weights. The cell below writes that weighted eigenproblem out (`grid_eigenvalues`) with weights
# from `scipy.integrate.simpson` and checks it against `FPCA`'s public results, so the quadrature
# can then be swapped without touching scikit-fda's internals.
# `pca_fd` integrates the basis functions exactly. Two things separate the grid result from the
# basis one: the grid keeps whatever the basis fit left out (here the measurement noise), and
# Simpson's rule is exact only for cubics over each pair of grid intervals, while the integrands here
# (products of cubic splines) are piecewise sextics with kinks at the knots. To see the quadrature
# alone, evaluate the basis fits on grids of several sizes and run the grid FPCA on those values.

# %%
from scipy.integrate import simpson


def quadrature_weights(points, rule):
    """Weights w with sum(w * f(points)) = the rule's integral of f: Simpson (scipy) or trapezoid."""
    if rule == "simpson":
        return simpson(np.eye(points.size), x=points, axis=1)
    steps = np.diff(points)
    return np.r_[0.0, steps] / 2 + np.r_[steps, 0.0] / 2


def grid_eigenvalues(values, points, rule, n=n_harm):
    """R-convention eigenvalues (divisor N) of the covariance of grid curves (N, n_points) under a quadrature."""
    sw = np.sqrt(quadrature_weights(points, rule))
    centred = values - values.mean(axis=0)
    return np.linalg.eigvalsh((centred * sw).T @ (centred * sw) / values.shape[0])[::-1][:n]


fpca_grid = FPCA(n_components=n_harm).fit(X)
w = quadrature_weights(t, "simpson")
h = t[1] - t[0]
print("first Simpson weights / (h/3):", np.round(w[:7] / (h / 3), 6))
print(
    f"grid_eigenvalues with Simpson weights vs FPCA on the grid: max rel diff "
    f"{rel_diff(grid_eigenvalues(X.data_matrix[..., 0], t, 'simpson'), fpca_grid.explained_variance_ * (N - 1) / N):.1e}"
)
print(
    f"raw grid FPCA vs pca_fd on the B-spline fit: eigenvalue max rel diff "
    f"{rel_diff(fpca_grid.explained_variance_ * (N - 1) / N, pca.values[:n_harm]):.1e}"
)

rows = []
for n_points in (11, 21, 41, 81, 101, 161, 321):
    tg = np.linspace(0.0, 100.0, n_points)
    values = rfda.eval_fd(tg, fit.fd).T  # the B-spline fits on this grid, (N, n_points)
    for rule, label in (("simpson", "Simpson (skfda default)"), ("trapezoid", "trapezoid")):
        ev = grid_eigenvalues(values, tg, rule)
        rows.append(
            dict(n_points=n_points, rule=label, PC1=abs(ev[0] / pca.values[0] - 1), PC3=abs(ev[2] / pca.values[2] - 1))
        )
quad = pd.DataFrame(rows)
# the same check with the Fourier fit: its curves are trigonometric polynomials of degree 10
fd_f = rfda.smooth_basis(t, curves.sessions.T, FourierBasis((0.0, 100.0), n_basis=21)).fd
ev_f = FPCA(n_components=n_harm).fit(FDataGrid(rfda.eval_fd(t, fd_f).T, grid_points=t)).explained_variance_
print(
    f"Fourier(21) fit on the 101-point grid, Simpson: eigenvalue max rel diff "
    f"{rel_diff(ev_f * (N - 1) / N, rfda.pca_fd(fd_f, nharm=n_harm).values[:n_harm]):.1e}"
)
print("relative eigenvalue error of the grid FPCA against pca_fd's exact integrals:")
print(quad.pivot(index="n_points", columns="rule", values=["PC1", "PC3"]).to_string(float_format=lambda v: f"{v:.1e}"))

fig, ax = plt.subplots(figsize=(6.5, 3.8))
for (rule, group), marker in zip(quad.groupby("rule"), "os"):
    ax.loglog(group.n_points, group.PC1, marker + "-", label=f"{rule}, PC1")
    ax.loglog(group.n_points, group.PC3, marker + ":", label=f"{rule}, PC3")
ax.set(
    xlabel="grid points",
    ylabel="|grid eigenvalue / exact - 1|",
    title="Grid FPCA on the fitted curves: quadrature error only",
)
ax.legend(fontsize=8)
show()

# %% [markdown]
# On the default 101-point grid the quadrature error (the 101 row) is far below the difference the
# raw grid FPCA shows against `pca_fd` (printed above the table: the noise the basis fit leaves out);
# it matters for coarse grids, and for comparing with R digit for digit (use the basis path there).
# With a Fourier basis on an equally spaced grid spanning whole periods, Simpson's (and the
# trapezoid) rule is exact for the fitted curves (trigonometric polynomials of low degree; measured
# above to rounding), so there the grid path differs from `pca_fd` only by the basis-fit residual.

# %%
values_gap = rel_diff(eig["x (N-1)/N"], pca.values[:n_harm])
take_home(
    f"scikit-fda's FPCA is R's pca.fd once its eigenvalues are multiplied by (N-1)/N = {(N - 1) / N:.2f} "
    f"(then within {values_gap:.0e} of pca_fd) and each harmonic is given R's sign: the rules disagreed on "
    f"{sum(map(len, flip_table.flipped))} of {n_harm * len(flip_table)} harmonics over {len(flip_table)} data sets, "
    f"within {flip_table.rel_diff_after.max():.0e} after R's rule. FPCA(centering=False) is not R's uncentred "
    "analysis: use pca_fd(centerfns=False)."
)

# %% [markdown]
# ## Summary
# * divide scikit-fda's `explained_variance_` by N/(N−1) (multiply by (N−1)/N) to get R's `values`;
#   the proportions agree as they are;
# * flip each harmonic (and its scores) whose whitened eigenvector sums to a negative number;
# * `FPCA(centering=False)` still centres the components: R's uncentred analysis is `pca_fd(centerfns=False)`;
# * the grid path integrates with Simpson weights: close on fine grids, not R's numbers;
# * scikit-fda's GCV score is not R's GCV, nor its own documented one: the next page,
#   *scikit-fda's GCV scorer against R's GCV* (`skfda_gcv.py`), measures it.
