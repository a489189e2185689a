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
# # scikit-fda's GCV scorer against R's GCV
#
# Choosing the smoothing parameter λ by generalised cross-validation should give the same λ in R
# fda and in scikit-fda. It does not: scikit-fda's `LinearSmootherGeneralizedCVScorer` computes a
# different criterion from the one its docstring (and R, and Craven and Wahba 1979) states. This
# page writes both formulas down, reproduces the scorer's value on a tiny example from the hat
# matrix alone, and shows which λ each picks on ten robot-arm sessions (the data of *From
# scikit-fda to R conventions*, shared through a cache, not simulated twice).

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from skfda import FDataGrid
from skfda.misc.regularization import L2Regularization
from skfda.preprocessing.smoothing import BasisSmoother
from skfda.preprocessing.smoothing.validation import (
    LinearSmootherGeneralizedCVScorer,
    SmoothingParameterSearch,
)
from skfda.representation.basis import BSplineBasis, FourierBasis

from mocapfda import rfda

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
    from vignettes._shared import robot_arm_curves
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home
    from _shared import robot_arm_curves

pd.set_option("display.width", 140)
curves = robot_arm_curves(2.0, n_sessions=10, seed=0)  # the sessions of skfda_to_r.py
t = curves.argvals
X = FDataGrid(curves.sessions, grid_points=t, domain_range=(0.0, 100.0))
N = X.n_samples
print(f"{N} robot-arm sessions (2 cm placement error) on {t.size} points")

# %% [markdown]
# ## 1. Two formulas
# R's `smooth.basis` reports, per curve, `GCV_i = (SSE_i / n) / ((n − df)/n)²`; R's `lambda2gcv`
# returns that vector, and so does `mocapfda.rfda.lambda2gcv`; a search minimises its sum over
# curves (in R, `sum(lambda2gcv(...))`; here `optimise_lambda`). scikit-fda's
# `LinearSmootherGeneralizedCVScorer` (0.10.1) returns minus
#
# `mean over curves and points of ((y − ŷ) / (1 − h_mm))²  ×  (1 − tr(H)/n)⁻²`,
#
# i.e. the leave-one-out residuals *and* the GCV denominator. **Its own docstring says otherwise**: it
# documents `GCV(h) = Ξ(S(h)) · (1/M) Σ_m (x(t_m) − x̂(t_m; h))²` with `Ξ(S) = (1 − tr(S)/M)⁻²`, the
# textbook GCV (Craven and Wahba 1979, and R's), whose residuals are *not* divided by `1 − h_mm`. The
# code divides each residual by `1 − h_mm` as well, so the score is the leave-one-out CV score times
# the GCV penalty: it penalises twice, and no published criterion is that product. A minimal
# reproduction is at the end of this section.
# Both are evaluated below on the same smoother (Fourier(21), harmonic-acceleration penalty, R's
# default operator); first a check that scikit-fda's `BasisSmoother` with that regularization is the
# same linear smoother as `smooth_basis`.

# %%
fbasis = FourierBasis((0.0, 100.0), n_basis=21)
par = rfda.fdpar(fbasis)  # R's default operator: (2 pi / 100)^2 D + D^3
smoother = BasisSmoother(
    fbasis, smoothing_parameter=100.0, regularization=L2Regularization(par.lfd), method="cholesky"
).fit(X)
fit100 = rfda.smooth_basis(t, curves.sessions.T, rfda.fdpar(fbasis, lambda_=100.0))
hat_r = rfda.basis_matrix(fbasis, t) @ fit100.y2cmap
print(
    f"lambda = 100: df skfda {np.trace(smoother.hat_matrix_):.6f}, R {fit100.df:.6f}; "
    f"hat matrices max |diff| {np.abs(smoother.hat_matrix_ - hat_r).max():.1e}"
)


def r_gcv_from_skfda(smoother: BasisSmoother, X: FDataGrid) -> float:
    """sum(R's per-curve GCV), i.e. sum(lambda2gcv(...)), from a fitted scikit-fda smoother."""
    resid = X.data_matrix[..., 0] - smoother.transform(X).data_matrix[..., 0]
    n = resid.shape[1]
    return float(np.sum((resid**2).sum(axis=1) / n) / (1.0 - np.trace(smoother.hat_matrix_) / n) ** 2)


print(
    f"R's GCV from scikit-fda's smoother {r_gcv_from_skfda(smoother, X):.6e}; lambda2gcv "
    f"{rfda.lambda2gcv(2.0, t, curves.sessions.T, par).sum():.6e}"
)

# %%
log_lams = np.linspace(-2.0, 5.0, 29)
search = SmoothingParameterSearch(
    BasisSmoother(fbasis, regularization=L2Regularization(par.lfd), method="cholesky"),
    10.0**log_lams,
    scoring=LinearSmootherGeneralizedCVScorer(),
).fit(X)
sk_gcv = -search.cv_results_["mean_test_score"]
r_total = rfda.lambda2gcv(log_lams, t, curves.sessions.T, par).sum(axis=1)
dfs = np.array([rfda.smooth_basis(t, curves.sessions.T, rfda.fdpar(fbasis, lambda_=10.0**v)).df for v in log_lams])
best_r = rfda.optimise_lambda(t, curves.sessions.T, par, bounds=(-2.0, 5.0))
gcv_table = pd.DataFrame(
    {
        "log10 lambda": log_lams,
        "R total GCV": r_total,
        "R mean per curve": r_total / N,
        "skfda GCV score": sk_gcv,
        "skfda / R mean": sk_gcv / (r_total / N),
        "df": dfs,
        "(1 - df/n)^-2": (1.0 - dfs / t.size) ** -2,
    }
)
print(gcv_table.iloc[::4].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
print(
    f"R-GCV-optimal log10 lambda (optimise_lambda): {best_r.log10_lambda:.3f} (df {best_r.df:.2f}); "
    f"on the grid: {log_lams[np.argmin(r_total)]:.2f}"
)
print(f"scikit-fda's search picks log10 lambda {np.log10(search.best_params_['smoothing_parameter']):.2f}")

# Each criterion relative to its own minimum, on a linear axis and up to log10 lambda = 3 (beyond,
# both climb by orders of magnitude, which on a log axis is all one sees): the minima show.
shown = log_lams <= 3
fig, ax = plt.subplots(figsize=(7, 3.8))
ax.plot(log_lams[shown], (r_total / r_total.min())[shown], "o-", ms=3, label="R: sum of the per-curve GCV")
ax.plot(
    log_lams[shown], (sk_gcv / sk_gcv.min())[shown], "s-", ms=3, label="scikit-fda: -LinearSmootherGeneralizedCVScorer"
)
ax.axvline(best_r.log10_lambda, color="C0", ls=":", label="R optimum (optimise_lambda)")
ax.axvline(np.log10(search.best_params_["smoothing_parameter"]), color="C1", ls=":", label="scikit-fda optimum (grid)")
ax.set(xlabel="log10 lambda", ylabel="criterion / its minimum", title="Same smoother, two GCV criteria (linear axis)")
ax.legend(fontsize=8)
show()

# %% [markdown]
# The ratio of the two criteria is about `(1 − df/n)⁻²` (the last two columns: the leave-one-out
# factor when all leverages `h_mm` equal df/n, nearly the case for a Fourier basis on an
# equispaced grid), so it grows
# with df as lambda shrinks, pushing scikit-fda's optimum towards more smoothing. To choose lambda
# as R users do, use `lambda2gcv`/`optimise_lambda`, or `r_gcv_from_skfda` above on a scikit-fda
# smoother.
#
# ## 2. The scorer's formula, reproduced
# One curve, eleven points, a B-spline basis of five functions, no penalty: the hat matrix is
# `H = Φ (Φ'Φ)⁻¹ Φ'`, computed here with numpy from the basis values alone. The scorer's value against
# the docstring's formula and against the same formula with residuals divided by `1 − h_mm`:

# %%
tiny_t = np.linspace(0.0, 1.0, 11)
tiny = FDataGrid(np.sin(2 * np.pi * tiny_t) + 0.1 * np.cos(7 * tiny_t), grid_points=tiny_t)
tiny_basis = BSplineBasis((0.0, 1.0), n_basis=5)
tiny_smoother = BasisSmoother(tiny_basis, method="cholesky").fit(tiny)
phi = tiny_basis(tiny_t)[..., 0].T  # (points, basis)
H = phi @ np.linalg.solve(phi.T @ phi, phi.T)
r = tiny.data_matrix[0, :, 0] - H @ tiny.data_matrix[0, :, 0]
M = tiny_t.size
penalty = (1 - np.trace(H) / M) ** -2
documented = penalty * np.mean(r**2)
as_coded = penalty * np.mean((r / (1 - np.diag(H))) ** 2)
score = -LinearSmootherGeneralizedCVScorer()(tiny_smoother, tiny, tiny)
print(f"hat matrix: numpy vs scikit-fda's max |diff| {np.abs(H - tiny_smoother.hat_matrix_).max():.1e}")
print(f"scikit-fda's GCV score           {score:.10f}")
print(f"docstring: Ξ · mean(r²)          {documented:.10f}  (relative gap {abs(score / documented - 1):.1e})")
print(f"code: Ξ · mean((r/(1 - h_mm))²)  {as_coded:.10f}  (relative gap {abs(score / as_coded - 1):.1e})")
assert abs(score / as_coded - 1) < 1e-10 < abs(score / documented - 1)
gcv_ratio = score / documented

# %% [markdown]
# ## What to remember

# %%
take_home(
    f"scikit-fda's LinearSmootherGeneralizedCVScorer is not the GCV its docstring states: it divides each "
    f"residual by (1 - h_mm) too, so on five B-splines and eleven points it is {gcv_ratio:.2f} times the "
    f"documented GCV, and on the robot-arm sessions it picks log10 lambda "
    f"{np.log10(search.best_params_['smoothing_parameter']):.2f} where R's GCV picks {best_r.log10_lambda:.2f}.\n"
    "For R's numbers use lambda2gcv / optimise_lambda (or r_gcv_from_skfda above)."
)
