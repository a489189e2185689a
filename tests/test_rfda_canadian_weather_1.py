"""fda 6.3.0's ``demo/canadian-weather.R``, lines 1-816 (``crosscheck/demos/canadian_weather_smoothing.py``),
run live beside R's installed original.

R runs the original's lines 1-816 with the literal substitutions of ``r_replace()`` (explained in the port's
docstring: the lines after 816 gated off, the 365-basis penalty computed once). ``inprod="r"``: every
quantity agrees within 1e-10 of its size (measured: at most 1.0e-11, the GCV of the lambda = 0.01 smooth,
whose SSE is a sum of small residuals of a fit with 255 degrees of freedom; everything else 1.6e-13 or less).
"""

from __future__ import annotations

import numpy as np
import pytest
from _r_compare import rel_to_r as _rel

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]

# the two GCV loops at R's own -5:9: every smooth at lambda >= 100 has cond > 1e4 and takes mocapfda's
# refined solve (about 0.6 s each since its products became exact BLAS products; DEVELOPERS.md "SSE and GCV")
LOGLAM = tuple(range(-5, 10))


@pytest.mark.slow  # R integrates the 365 x 365 penalty twice: about 5 s of CPU, 15 s wall measured
def test_penalty_computed_once_gives_r_the_same_fit() -> None:
    """r_replace()'s ``penmat=penmat365`` changes nothing in R's smooth.basisPar (it only saves time)."""
    from crosscheck.rbridge import get_session

    r = get_session()(
        """function() {
        b <- create.fourier.basis(c(0, 365), 365)
        L <- vec2Lfd(c(0, (2*pi/365)^2, 0), c(0, 365))
        y <- CanadianWeather$dailyAv[, 1:3, "log10precip"]
        s1 <- smooth.basisPar(argvals=day.5, y=y, fdobj=b, Lfdobj=L, lambda=1e6)
        P <- eval.penalty(b, L)
        s2 <- smooth.basisPar(argvals=day.5, y=y, fdobj=b, Lfdobj=L, penmat=P, lambda=1e6)
        # penmat is used: twice the penalty at half the lambda is the same system, at the same lambda not
        s3 <- smooth.basisPar(argvals=day.5, y=y, fdobj=b, Lfdobj=L, penmat=2*P, lambda=5e5)
        s4 <- smooth.basisPar(argvals=day.5, y=y, fdobj=b, Lfdobj=L, penmat=2*P, lambda=1e6)
        c(max(abs(s1$fd$coefs - s2$fd$coefs)), abs(s1$df - s2$df), max(abs(s1$gcv - s2$gcv)),
          max(abs(s1$fd$coefs - s3$fd$coefs)), max(abs(s1$fd$coefs - s4$fd$coefs)))
        }"""
    )
    same = np.asarray(r, dtype=float)
    assert np.all(same[:4] == 0.0)
    assert same[4] > 1e-3  # measured 0.049 (the largest coefficient is 11)


def test_r_replace_shortens_both_loops() -> None:
    from crosscheck.demos import canadian_weather_smoothing as cw

    full = cw.r_replace()
    assert "Temp.loglam <- (-5):9" not in full  # R's own loops unless asked
    assert cw.r_replace(LOGLAM) == full  # the live test runs R's loops as shipped
    short = cw.r_replace((-5, 0, 6))
    assert short["Temp.loglam <- (-5):9"] == "Temp.loglam <- c(-5, 0, 6)"
    assert short["Prec.loglam <- -5:9"] == "Prec.loglam <- c(-5, 0, 6)"


def test_axis_intervals_puts_labels_between_the_ticks() -> None:
    from matplotlib.figure import Figure

    from crosscheck.demos.canadian_weather_smoothing import axis_intervals

    ax = Figure().subplots()
    axis_intervals(ax, 1, np.array([0.0, 10.0]), np.array([20.0]), np.array([5.0, 15.0]), ["a", "b"])
    assert list(ax.get_xticks()) == [0.0, 10.0, 20.0]
    assert [t.get_text() for t in ax.get_xticklabels(minor=True)] == ["a", "b"]
    assert list(ax.get_xticks(minor=True)) == [5.0, 15.0]


# Over the ~30 s aim, measured 107 s of CPU (124 s wall on 2 shared cores), R's lines about 12 s of it:
# the port's 15 fits at lambda >= 100 (cond > 1e4) take mocapfda's refined solve, about 5 s each, mostly
# refining y2cmap against the double-width normal matrix; each is a smooth the demo's later lines use.
@pytest.mark.slow
def test_canadian_weather_lines_1_816_match_r() -> None:
    from crosscheck.demos import canadian_weather_smoothing as cw
    from crosscheck.demos import run_r_demo

    data = cw.load_data()
    # the per-station loop draws 2 of 35 stations (plots only); the GCV loops: R's own -5:9
    py = cw.run(data, cases=2, loglam=LOGLAM)
    r, err = run_r_demo("canadian-weather", cw.R_RESULTS, cw.r_replace(LOGLAM))
    assert err == ""
    assert len(py["figures"]) > 60
    # the data inspections: R's quantile, table and unique-of-a-matrix differences, exactly
    for key in ("quantile", "precav0", "diffs", "diffs5", "table_values", "table_counts"):
        assert _rel(py[key], r[key]) == 0.0, key
    assert float(np.asarray(r["diffs"]).ravel()[0]) == 0.0  # the demo's "anomolies in 'unique'"
    for key in cw.R_RESULTS:
        assert r[key] is not None, key
        assert _rel(py[key], r[key]) < 1e-10, (key, _rel(py[key], r[key]))
    # the GCV tables: loglam, df and gcv columns; the minima where the demo's comments put them
    temp, prec = np.asarray(r["Temp.smoothStats"]), np.asarray(r["Prec.smoothStats"])
    assert temp.shape == prec.shape == (len(LOGLAM), 3)
    assert py["Temp.smoothStats"][np.argmin(py["Temp.smoothStats"][:, 2]), 0] == -2  # "0.01 ... minimum GCV"
    # the demo's own annotations: "0.26 deg C" and PrecSmooth6's "0.198"
    assert round(float(py["stderr.temp"]), 2) == 0.26
    assert round(float(py["stderr"]), 3) == 0.198
    # an independent check of R's covariance surface: the sample covariance of the evaluated curves
    from mocapfda import rfda

    weeks = data["weeks"]
    basis = rfda.create_fourier_basis((0.0, 365.0), 65)
    vals = rfda.eval_fd(weeks, rfda.smooth_basis(data["day.5"], data["dailyAv"][:, :, 0], basis).fd)
    assert _rel(np.cov(vals), r["tempvarmat"]) < 1e-12
