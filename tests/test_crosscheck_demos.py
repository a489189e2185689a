"""fda 6.3.0's demo scripts ported line for line (crosscheck/demos), run live against R.

R runs the *installed* original demo (``system.file("demo", ..., package = "fda")``, never
committed here) where that takes seconds; where the original takes minutes, R runs the same
section on a subset, written as a short R function here.
"""

from __future__ import annotations

import numpy as np
import pytest

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]


def _signs(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """b with each column's sign matched to a (eigen- and singular vectors have LAPACK's arbitrary sign)."""
    return b * np.sign(np.sum(a * b, axis=0))


def test_pinch_demo_matches_r() -> None:
    from crosscheck.demos import pinch, run_r_demo

    py = pinch.run(pinch.load_data())
    r, err = run_r_demo("pinch", pinch.R_RESULTS)
    # R's demo stops on its last line: varmx.pca.fd left 3 values, and lsfit(4:19, ...) gets 16 NA
    assert "0 cases" in err
    np.testing.assert_allclose(py["pinchfd"], r["pinchfd"], rtol=0, atol=1e-10 * np.abs(r["pinchfd"]).max())
    # pca_fd on this 153-function basis agrees with R to ~1.5e-8 before the rotation too (measured:
    # harmonics 1.3e-8, values 1.5e-8, in both inprod modes): the conditioning of the penalised
    # eigenproblem, not the demo; 1e-7 bounds it
    for key in ("harmonics", "scores"):
        np.testing.assert_allclose(
            py[key], _signs(py[key], r[key].reshape(py[key].shape)), rtol=0, atol=1e-7 * np.abs(r[key]).max()
        )
    for key in ("values", "varprop"):
        np.testing.assert_allclose(py[key], r[key].ravel(), rtol=1e-7)
    np.testing.assert_allclose(np.abs(py["rotmat"]), np.abs(r["rotmat"]), rtol=0, atol=1e-7)
    assert len(py["figures"]) == 3


def test_handwrit_pda_demo_matches_r_on_r_curves() -> None:
    from crosscheck.demos import handwrit_pda, run_r_demo
    from mocapfda import rfda

    r, err = run_r_demo("handwrit.pda", handwrit_pda.R_RESULTS)
    assert err == ""
    basis = rfda.create_bspline_basis((0.0, 2.3), norder=6, breaks=np.linspace(0, 2.3, 501))
    curves = (rfda.fd(r["Xfd"], basis), rfda.fd(r["Yfd"], basis))
    py = handwrit_pda.run(handwrit_pda.load_data(), curves=curves)
    bwt = np.asarray(r["bwt"]).reshape(py["bwt"].shape, order="F")
    # the same trapezoid normal equations as R: measured 4e-14 of the weights' size
    np.testing.assert_allclose(py["bwt"], bwt, rtol=0, atol=1e-10 * np.abs(bwt).max())
    for key in ("res1", "res2"):
        np.testing.assert_allclose(py[key], r[key], rtol=0, atol=1e-9 * np.abs(r[key]).max())
    assert len(py["figures"]) == 5


@pytest.mark.slow
def test_handwrit_pda_demo_whole_against_r() -> None:
    # the demo's own smooth.basis at 505 order-6 B-splines, D^4, lambda 1e-8 on 1401 points: cond(B) is
    # 3.3e12, where the float penalty's rounding times the condition number moves the minimiser; ours
    # refines against the exact penalty integral (rfda/_twofold.py) and is 1.4e-15 off the true minimiser,
    # R's 2.7e-4 (measured at 50 digits on 3 curves); against R: Xfd 2.8e-4, weights 2.1e-4, residuals 7.1e-4
    from crosscheck.demos import handwrit_pda, run_r_demo

    py = handwrit_pda.run(handwrit_pda.load_data())
    r, _ = run_r_demo("handwrit.pda", handwrit_pda.R_RESULTS)
    np.testing.assert_allclose(py["Xfd"], r["Xfd"], rtol=0, atol=1e-3 * np.abs(r["Xfd"]).max())
    bwt = np.asarray(r["bwt"]).reshape(py["bwt"].shape, order="F")
    np.testing.assert_allclose(py["bwt"], bwt, rtol=0, atol=1e-3 * np.abs(bwt).max())


_GROWTH_R = """function(nm, nf) {
  age <- growth$age; nage <- length(age); rng <- range(age)
  wbasis <- create.bspline.basis(rng, nage + 4, 6, age)
  growfdPar <- fdPar(fd(matrix(0, nage + 4, 1), wbasis), 3, 10^(-0.5))
  zmat <- matrix(1, nage, 1); wgt <- rep(1, nage)
  one <- function(hgt) {
    s <- smooth.monotone(age, hgt, growfdPar, wgt, zmat, conv = 0.001, dbglev = 0)
    hgthat <- s$beta[1] + s$beta[2] * monfn(age, s$Wfdobj)
    list(c = s$Wfdobj$coefs, b = s$beta, r = sqrt(mean((hgt - hgthat)^2 * wgt) / mean(wgt)))
  }
  invisible(capture.output({m <- lapply(1:nm, function(i) one(growth$hgtm[, i]));
                            f <- lapply(1:nf, function(i) one(growth$hgtf[, i]))}))
  list(cvecm = sapply(m, `[[`, "c"), betam = sapply(m, `[[`, "b"), RMSEm = sapply(m, `[[`, "r"),
       cvecf = sapply(f, `[[`, "c"), betaf = sapply(f, `[[`, "b"), RMSEf = sapply(f, `[[`, "r"))
}"""


def test_growth_demo_monotone_section_matches_r() -> None:
    from crosscheck.demos import growth
    from crosscheck.rbridge import get_session

    nm, nf = 2, 2
    py = growth.run(growth.load_data(), children=(nm, nf))
    r = get_session().function(_GROWTH_R)(nm, nf)
    for key in ("cvecm", "cvecf"):
        theirs = np.asarray(r[key]).reshape(py[key].shape)
        # R's optimiser step for step; measured 1.2e-9 and 3.3e-9 (35 basis functions, conv 1e-3: rounding
        # differences grow over the Newton path, as in test_rfda_rest.py's zmat case), beta and RMSE <= 8e-10
        np.testing.assert_allclose(py[key], theirs, rtol=0, atol=3e-8 * np.abs(theirs).max())
    for key in ("betam", "betaf", "RMSEm", "RMSEf"):
        np.testing.assert_allclose(py[key], np.asarray(r[key]).reshape(py[key].shape), rtol=1e-8)
    assert len(py["figures"]) == nm + nf
