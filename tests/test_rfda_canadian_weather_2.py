"""fda 6.3.0's ``demo/canadian-weather.R``, lines 817-1588, live beside R (``crosscheck/demos/canadian_weather_models.py``).

R runs the installed demo's own lines (set-up lines 87, 91, 691-692, then 817-1588) with the port's
literal substitutions (its docstring; the first two of R's own stops are shown here). The half runs in
parts (the port's ``sections``), each test's in R and here, on a subset that keeps each run short: 5 permutations per
``Fperm.fd`` (200 in the demo; ``tperm.fd`` keeps its 200), 3 lambdas in the cross-validation
(``seq(5, 15, 5)``; the demo's step is 0.5) and 11 Fourier functions in s and t for ``linmod``
(65 in the demo, where R alone takes about a minute). At the demo's own settings (200 permutations, 21
lambdas, 65 x 65) the whole half took R 184 s and the port 209 s here (32 s, 18 s of CPU, once fregress_cv and fperm_fd
integrated the bases once per call; 195 s, 142 s of CPU, before, measured together), with the same agreement (at most
1.3e-12, apart from the lambda-10 fit below). The permutations are R's
(``set.seed(k); t(replicate(nperm, sample(n))) - 1``), so the null distributions agree exactly.
``inprod="r"``: within 1e-10 of each quantity's size unless a comment gives the measured difference
and its cause.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from _r_compare import rel_to_r as _rel

from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
    pytest.mark.filterwarnings("ignore::RuntimeWarning"),
]

NPERM, STEP, NBASIS = 5, 5.0, 11


def _both(*sections: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """R's run of these parts of the half and the port's, with R's permutations."""
    from crosscheck.demos import canadian_weather_models as cw

    r, err = cw.run_r(cw.r_replace(NPERM, STEP, NBASIS), sections)
    assert err == ""
    perms = {}
    if "zones_inference" in sections:
        perms["tperm"] = cw.r_perms(1, 200, int(r["t_n"].ravel()[0]))
        perms["Fperm"] = cw.r_perms(2, NPERM, 36)  # 35 stations and the zero curve
    if "annual_precipitation" in sections:
        perms["Fperm2"] = cw.r_perms(3, NPERM, 35)
    return r, cw.run(cw.load_data(), perms, STEP, NBASIS, sections=sections)


@pytest.fixture(scope="module")
def zones() -> tuple[dict[str, Any], dict[str, Any]]:
    return _both("pca", "zones", "zones_inference")


def _check(py: dict[str, Any], r: dict[str, Any], keys: tuple[str, ...], tol: float = 1e-10) -> None:
    for key in keys:
        assert _rel(py[key], r[key]) < tol, (key, _rel(py[key], r[key]))


def test_r_stops_on_the_half_as_shipped_and_the_swaps_are_checked() -> None:
    from crosscheck.demos import canadian_weather_models as cw

    swaps = cw.r_replace(NPERM, STEP, NBASIS)
    # as shipped: varmx.pca.fd keeps only the 4 rotated variances, so lsfit on eigenvalues 5:20 stops
    _, err = cw.run_r({})
    assert err == "only 0 cases, but 2 variables"
    # with that swap alone, R reaches the first fRegressStderr, which fda 6.3.0 does not have
    eig = "daytempeigvals <- daytemppcaobjVM[[2]]"
    _, err = cw.run_r({eig: swaps[eig]})
    assert err == 'could not find function "fRegressStderr"'
    # a swap whose text the demo lacks is refused (a changed demo is noticed)
    with pytest.raises(ValueError, match="the demo has no text"):
        cw.r_text({"no such line in the demo": ""})
    with pytest.raises(ValueError, match="perms lacks"):
        cw.run(cw.load_data(), {"tperm": np.zeros((1, 20), int)})
    with pytest.raises(ValueError, match="add 'zones'"):
        cw.r_text(swaps, ("log_precipitation",))
    with pytest.raises(ValueError, match="unknown sections"):
        cw.run(cw.load_data(), {}, sections=("zone",))


@pytest.mark.slow
def test_pca_and_varimax_match_r(zones: tuple[dict[str, Any], dict[str, Any]]) -> None:
    r, py = zones
    # measured: 5e-15 at most
    _check(py, r, ("daytempfd", "pca_harm", "pca_values", "pca_scores", "vm_harm", "vm_scores", "vm_varprop"))
    _check(py, r, ("vm_rotmat",))
    assert np.max(np.abs(np.asarray(py["vm_rotmat"]) - np.eye(4))) > 0.1  # the rotation is not the identity


@pytest.mark.slow
def test_temperature_on_climate_zone_matches_r(zones: tuple[dict[str, Any], dict[str, Any]]) -> None:
    r, py = zones
    # predict(yhatfdobj, day.5) on an fd is predict.fd, i.e. eval.fd (checked in R)
    assert bool(np.asarray(r["z_predict_is_eval"]).ravel()[0])
    # measured: 3e-14 at most
    _check(py, r, ("z_tempfd", "z_y2cMap", "z_beta", "z_yhat", "z_SigmaE", "z_se"))
    assert np.max(np.abs(py["z_se"])) > 0


@pytest.mark.slow
def test_permutation_tests_give_rs_statistics_and_null(zones: tuple[dict[str, Any], dict[str, Any]]) -> None:
    r, py = zones
    t, f = py["t_res"], py["F_res"]
    # measured: 6e-15 (tperm.fd), 8e-14 (Fperm.fd)
    for ours, key in ((t.Tobs, "t_Tobs"), (t.Tnull, "t_Tnull"), (t.Tvals, "t_Tvals"), (t.qval, "t_qval")):
        assert _rel(ours, r[key]) < 1e-10, key
    for ours, key in ((f.Fobs, "F_Fobs"), (f.Fnull, "F_Fnull"), (f.Fvals, "F_Fvals"), (f.qval, "F_qval")):
        assert _rel(ours, r[key]) < 1e-10, key
    assert t.pval == float(np.asarray(r["t_pval"]).ravel()[0])
    assert f.pval == float(np.asarray(r["F_pval"]).ravel()[0])
    assert np.ptp(t.Tnull) > 0 and np.ptp(f.Fnull) > 0  # the permutations differ: the comparison could fail


@pytest.mark.slow
def test_log_precipitation_on_zone_and_temperature_residuals_matches_r() -> None:
    r, py = _both("zones", "log_precipitation")
    assert "z_se" not in r and "z_se" not in py  # the zones' inference was skipped on both sides
    assert py["p_logprec_nan"] == int(np.asarray(r["p_logprec_nan"]).ravel()[0])
    # measured: 4e-14 at most
    _check(py, r, ("p_precfd", "p_lnprecfd", "p_temprfd", "p_beta", "p_yhat", "p_SigmaE", "p_se"))


@pytest.mark.slow
def test_annual_precipitation_on_temperature_matches_r() -> None:
    r, py = _both("annual_precipitation")
    _check(py, r, ("s_annualprec", "s_loglam", "s_SSE_CV", "s1_alpha", "s1_df"))  # measured 1.1e-12 at most
    # the first fit's lambda = 10 on 35 Fourier functions leaves the normal equations at cond(Cmat) 3.1e9
    # (measured): both sides solve the same matrix, and the forward error allowed is cond * eps = 3.5e-7.
    # Measured: beta 1.8e-10, fitted values 3.5e-11; at lambda 10^12.5 (cond 6.7e5) 1.1e-13
    _check(py, r, ("s1_beta", "s1_yhat"), 1e-8)
    _check(py, r, ("s2_alpha", "s2_beta", "s2_yhat", "s2_df", "s2_Rsqrd", "s2_sigma2", "s2_se1", "s2_se2", "s2_sevec"))
    f2 = py["F_res2"]
    for ours, key in ((f2.Fobs, "F2_Fobs"), (f2.Fnull, "F2_Fnull"), (f2.qval, "F2_qval")):
        assert _rel(ours, r[key]) < 1e-10, key  # measured 7e-14


@pytest.mark.slow
def test_linmod_and_positive_smoothing_match_r() -> None:
    r, py = _both("linmod_positive")
    # measured: linmod 1.6e-13 at most (R^2 per station), positive smooths 2.3e-15
    _check(py, r, ("l_lnprecfd", "l_alpha", "l_beta", "l_yhat", "l_bfdmat", "l_RSQ"))
    _check(py, r, ("v_fd", "v_W1", "v_pos", "v_W", "v_var", "v_W2", "v_pos2", "e_W1", "e_W", "e_W2", "e_var"))
    assert _rel(py["v_W2"], r["v_W1"]) > 1e-3  # the weights change the fit: the comparison could fail
    assert len(py["figures"]) > 40  # 35 stations' linmod fits among them
