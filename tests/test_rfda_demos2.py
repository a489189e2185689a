"""fda 6.3.0's demo scripts, second round (crosscheck/demos/: gait, ...), run live beside R's own demo.

R runs the *installed* original (``run_r_demo``), with the literal substitutions a port's
``R_REPLACE`` lists where R 6.3.0 cannot run its own demo (each explained in the port's docstring
and shown failing here). ``inprod="r"``: agreement within 1e-10 of each quantity's size unless a
comment gives the measured difference and its cause.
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


def _signs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """b with each column's sign matched to a (eigenvectors have LAPACK's arbitrary sign)."""
    return b * np.sign(np.sum(a * b, axis=0))


# ---------------------------------------------------------------- gait.R


def test_gait_demo_stops_in_r_itself() -> None:
    from crosscheck.demos import run_r_demo
    from crosscheck.rbridge import get_session

    # the unchanged demo: eval.bifd refuses the 20 x 1 matrix of time points
    _, err = run_r_demo("gait", {"one": "1"})
    assert err == "First argument is not a vector."
    # the later lines the port's R_REPLACE changes: mean.fd and deriv.fd are not S3 methods in 6.3.0
    r = get_session()(
        """function() {
        f <- fd(matrix(1:6, 3, 2), create.fourier.basis(c(0, 20), 3))
        list(meanclass = class(suppressWarnings(mean(f))), deriv = tryCatch({deriv(f, 2); ""},
             error = function(e) conditionMessage(e)), plotreg = exists("plotreg.fd"))
        }"""
    )
    assert str(np.asarray(r["meanclass"]).ravel()[0]) == "numeric"
    assert "invalid variable names" in str(np.asarray(r["deriv"]).ravel()[0])
    assert not bool(np.asarray(r["plotreg"]).ravel()[0])


@pytest.mark.slow  # 15 s of CPU (the two demos, 17 smooths and a registration each), 27 s wall measured
def test_gait_demo_matches_r() -> None:
    from crosscheck.demos import gait, run_r_demo

    py = gait.run(gait.load_data(), cases=2)  # the per-case plot loops: 2 of 39 children (plots only)
    r, err = run_r_demo("gait", gait.R_RESULTS, gait.R_REPLACE)
    assert err == ""
    exact = [
        "gaitSmoothStats",  # measured 1.0e-12 (the GCV's SSE; DEVELOPERS.md "SSE and GCV")
        "gaitfd",
        "gaitvararray",
        "gaitCorArray",
        "values",
        "varprop",
        "hippropvar2",
        "ccacorr",
        "alphafd",
        "hipbetafd",
        "Rsqr",
        "D2alphafd",
        "D2hipbetafd",
        "D2Rsqr",
    ]
    for key in exact:
        assert _rel(py[key], r[key]) < 1e-10, key
    # eigen- and canonical vectors up to LAPACK's sign (measured: same signs, 1.5e-15 and 6.1e-15)
    harm = np.asarray(r["harmonics"]).reshape(py["harmonics"].shape, order="F")
    ours = py["harmonics"].transpose(0, 2, 1).reshape(-1, 4)  # (basis x variable, harmonic)
    assert _rel(ours, _signs(ours, harm.transpose(0, 2, 1).reshape(-1, 4))) < 1e-10
    for key in ("ccawtfd1", "ccawtfd2"):
        theirs = np.asarray(r[key]).reshape(py[key].shape)
        assert _rel(py[key], _signs(py[key], theirs)) < 1e-10, key
    # register.fd's Newton iterations (conv 1e-4) follow R step for step; rounding differences grow
    # along the path: measured shift 1.4e-11, W coefficients 1.3e-10, registered curves 9.9e-11
    assert _rel(py["shift"], r["shift"]) < 1e-10
    for key in ("Wfd", "regfd"):
        assert _rel(py[key], r[key]) < 1e-9, key
    # the R side's shifts are not zero: the comparison could fail
    assert np.max(np.abs(py["shift"])) > 0.1
    assert len(py["figures"]) == 2 + 7 + 9 + 5 + 2 * (2 + 2)


# ---------------------------------------------------------------- growthreg.R


def test_growthreg_demo_stops_in_r_itself() -> None:
    from crosscheck.demos import growthreg, run_r_demo

    # load("growthfd"): a file growthsmooth.R writes from growthsetup.R's ../data/hgtf.txt, not installed
    _, err = run_r_demo("growthreg", {"one": "1"})
    assert err == "cannot open the connection"
    _, err = run_r_demo("growthsetup", {"one": "1"})
    assert err == "cannot open the connection"
    assert len(growthreg.r_replace(3)) == 7


def test_growthreg_demo_matches_r_on_r_curves() -> None:
    from crosscheck.demos import growthreg, run_r_demo
    from mocapfda import rfda

    n = 3  # of 54 girls (5 take 22 s; register.fd of all 54, twice, takes minutes in R)
    data = growthreg.load_data()
    r, err = run_r_demo("growthreg", growthreg.R_RESULTS, growthreg.r_replace(n))
    assert err == ""
    # the heights' smooth: 35 order-6 B-splines, D^4, lambda 1e-2: cond(Phi'Phi + lambda R) = 1.0e7, where
    # smooth_basis refines its solve and R does not (DEVELOPERS.md, "SSE and GCV at bad conditioning");
    # measured 4.8e-10 of the coefficients' size (our two inprod modes differ by 4.9e-11)
    ours = rfda.coefs_to_r(growthreg.load_growthfd(data, n))
    assert _rel(ours, r["hgtffd"]) < 2e-9
    # the registrations from R's own smooth, so that they are compared alone (measured at 5 girls: Wfd2 1.8e-12,
    # the rest <= 2.5e-13)
    basis = rfda.create_bspline_basis((1.0, 18.0), 35, 6, data["age"])
    py = growthreg.run(data, ncasef=n, hgtffd=rfda.fd(np.asarray(r["hgtffd"]).reshape(35, n), basis))
    for key in ("yregfd", "Wfd", "warpmat", "yregfd2", "Wfd2", "warpmat2", "y0fd3"):
        assert _rel(py[key], r[key]) < 1e-10, key
    assert np.max(np.abs(py["Wfd"])) > 0.01  # the warps are not the identity: the comparison could fail
    assert len(py["figures"]) == 2 * n + 2


# ---------------------------------------------------------------- growthsmooth.R


def test_growthsmooth_demo_stops_in_r_itself() -> None:
    from crosscheck.demos import run_r_demo

    # load("growthdata"): growthsetup.R's file, from ../data/hgt*.txt, which fda does not install
    _, err = run_r_demo("growthsmooth", {"one": "1"})
    assert err == "cannot open the connection"


@pytest.mark.slow  # 2 boys and 2 girls: 8 s here, 15 s in R measured (all 93 children: minutes)
def test_growthsmooth_demo_matches_r() -> None:
    from crosscheck.demos import growthsmooth, run_r_demo

    nm, nf = 2, 2
    py = growthsmooth.run(growthsmooth.load_data(), children=(nm, nf))
    r, err = run_r_demo("growthsmooth", growthsmooth.R_RESULTS, growthsmooth.r_replace(nm, nf))
    assert err == ""
    # the unconstrained smooths: 35 order-6 B-splines, D^4, lambda 1e-2, cond 1.0e7 (as in growthreg.R's):
    # smooth_basis refines its solve, R does not; measured 4.2e-10 and 4.7e-10
    for key in ("hgtmfd", "hgtffd"):
        assert _rel(py[key], r[key]) < 2e-9, key
    # smooth.monotone's Newton path (conv 1e-4, 35 basis functions) step for step; rounding differences
    # grow along it, as in test_crosscheck_demos.py's growth.R case: measured cvec 1.4e-9 and 2.1e-9,
    # beta 2.2e-11 and 7.2e-11, RMSE 6.6e-10 and 3.2e-10
    for key in ("cvecm", "cvecf"):
        assert _rel(py[key], r[key]) < 3e-8, key
    for key in ("betam", "betaf", "RMSEm", "RMSEf"):
        assert _rel(py[key], r[key]) < 1e-8, key
    assert np.max(np.abs(py["cvecm"])) > 0.1  # W is not zero: the comparison could fail
    assert set(py["growthfd"]) == {"hgtmfdPar", "hgtffdPar"}
    assert len(py["figures"]) == 2 * (nm + nf)


# ---------------------------------------------------------------- goodsindex.R


@pytest.mark.slow  # R: 10 s; here about 12 s (smooth_basis on 976 order-6 B-splines, refined in double width)
def test_goodsindex_demo_matches_r() -> None:
    from crosscheck.demos import goodsindex, run_r_demo

    py = goodsindex.run(goodsindex.load_data())
    r, err = run_r_demo("goodsindex", goodsindex.R_RESULTS)
    assert err == ""
    # measured: lognondurhat 5.3e-13 (lsfit's QR and lstsq's SVD), the 976-function smooth 1.8e-12 of its
    # values, its derivatives <= 2.2e-13, seasonfit 8.9e-14, longtermfit 8.0e-15
    for key in goodsindex.R_RESULTS:
        assert _rel(py[key], r[key]) < 1e-10, key
    assert len(py["figures"]) == 7


# ---------------------------------------------------------------- lip.R, ElectricDemand.R
