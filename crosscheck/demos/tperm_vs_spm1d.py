"""tperm_fd (R fda's permutation t-test) beside spm1d's SPM{t} (random field theory) on the same curves.

Run: ``R_LIBS_USER=... python crosscheck/demos/tperm_vs_spm1d.py`` (needs R's fda for the data sets,
loaded through rpy2, and ``pip install spm1d``). Prints the numbers quoted in docs/inference.md.

Both tests look at the same pointwise statistic: with equal group sizes, tperm_fd's
``|mean1 - mean2| / sqrt(var1/n1 + var2/n2)`` *is* the pooled two-sample t of spm1d's
``ttest2`` (``(v1 + v2) / n`` either way). They differ only in how the critical height for
``max_t |t(t)|`` is found: tperm_fd permutes group labels (the null distribution of the maximum
is taken from the data), SPM{t} uses the expected Euler characteristic of a smooth Gaussian
random field with the smoothness (FWHM) estimated from the residuals.
"""

from __future__ import annotations

import numpy as np
import spm1d
from skfda.representation.basis import BSplineBasis, FDataBasis, FourierBasis

from crosscheck.rbridge import get_session
from mocapfda import rfda


def _intervals(mask: np.ndarray, t: np.ndarray) -> list[tuple[float, float]]:
    out, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if (not m or i == mask.size - 1) and start is not None:
            end = i if m else i - 1
            out.append((round(float(t[start]), 3), round(float(t[end]), 3)))
            start = None
    return out


def compare(name: str, g1: FDataBasis, g2: FDataBasis, nperm: int = 10000, seed: int = 0) -> dict:
    """Both tests at 101 points, alpha = 0.05 two-sided."""
    tp = rfda.tperm_fd(g1, g2, nperm=nperm, q=0.05, seed=seed)
    t = tp.argvals
    a, b = rfda.eval_fd(t, g1).T, rfda.eval_fd(t, g2).T
    spm = spm1d.stats.ttest2(a, b, equal_var=True)
    inf = spm.inference(alpha=0.05, two_tailed=True)
    z = np.abs(np.asarray(spm.z))
    res = {
        "case": name,
        "n": (g1.n_samples, g2.n_samples),
        "max|t| tperm": round(tp.Tobs, 4),
        "max|t| spm1d": round(float(z.max()), 4),
        "threshold tperm (permutation 95% of max)": round(tp.qval, 3),
        "threshold spm1d (RFT)": round(float(inf.zstar), 3),
        "spm1d FWHM (points of 101)": round(float(spm.fwhm), 2),
        "p tperm (max statistic)": tp.pval,
        "p spm1d (clusters)": [round(float(c.P), 4) for c in inf.clusters],
        "regions tperm": _intervals(tp.Tvals > tp.qval, t),
        "regions spm1d": _intervals(z > inf.zstar, t),
        "pointwise threshold tperm (range)": (round(float(tp.qvals_pts.min()), 3), round(float(tp.qvals_pts.max()), 3)),
    }
    return res


def main() -> None:
    r = get_session()
    data = r(
        """function() list(age=growth$age, hgtm=growth$hgtm, hgtf=growth$hgtf,
                           hip=gait[,,1], knee=gait[,,2], gt=as.numeric(dimnames(gait)[[1]]))"""
    )
    age = np.asarray(data["age"], dtype=float)
    # growth: heights smoothed with order-6 B-splines at the ages (lambda 0.1 on D^4), velocities by deriv_fd
    basis = BSplineBasis((1.0, 18.0), order=6, knots=age)
    par = rfda.fdpar(basis, 4, 0.1)
    boys = rfda.deriv_fd(rfda.smooth_basis(age, data["hgtm"], par).fd, 1)
    girls = rfda.deriv_fd(rfda.smooth_basis(age, data["hgtf"], par).fd, 1)
    cases = [("growth velocity: 39 boys vs first 39 girls", boys, girls[:39])]
    # gait: knee angle of 39 children (fda's gait), Fourier 21 on the cycle [0, 1]
    gt = np.asarray(data["gt"], dtype=float)
    knee = rfda.smooth_basis(gt, data["knee"], FourierBasis((0.0, 1.0), 11)).fd
    cases.append(("knee angle, null split: children 1-19 vs 20-38", knee[:19], knee[19:38]))
    # a known effect: +4 degrees on children 20-38 between 60% and 80% of the cycle (smooth bump)
    bump = 4.0 * np.exp(-0.5 * ((gt - 0.7) / 0.05) ** 2)
    shifted = np.asarray(data["knee"], dtype=float).copy()
    shifted[:, 19:38] += bump[:, None]
    knee2 = rfda.smooth_basis(gt, shifted, FourierBasis((0.0, 1.0), 11)).fd
    cases.append(("knee angle + 4 deg bump at 0.6-0.8 on children 20-38", knee2[:19], knee2[19:38]))
    for name, g1, g2 in cases:
        for key, value in compare(name, g1, g2).items():
            print(f"{key}: {value}")
        print()
    # how often does each test reject on null splits? random halves of the 38 children, 200 splits
    rng = np.random.default_rng(7)
    rej_perm = rej_rft = 0
    nsplit = 200
    for s in range(nsplit):
        idx = rng.permutation(38)
        g1, g2 = knee[idx[:19]], knee[idx[19:]]
        tp = rfda.tperm_fd(g1, g2, nperm=1000, seed=s)
        t = tp.argvals
        inf = spm1d.stats.ttest2(rfda.eval_fd(t, g1).T, rfda.eval_fd(t, g2).T).inference(0.05, two_tailed=True)
        rej_perm += tp.pval < 0.05
        rej_rft += bool(inf.h0reject)
    print(
        f"null splits of the knee angles ({nsplit}): tperm rejects {rej_perm / nsplit:.3f}, spm1d {rej_rft / nsplit:.3f}"
    )


if __name__ == "__main__":
    main()
