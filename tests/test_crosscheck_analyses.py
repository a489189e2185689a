"""The issue-25 analyses against recorded R fda outputs (offline, always) and against R itself (live).

The recording (``crosscheck/fixtures/analyses/``, ``python -m crosscheck record --only analyses``)
holds SYNTHETIC seeded inputs and R's outputs for :mod:`crosscheck.cases_analyses`. Offline, every
recorded quantity is checked in both ``inprod`` modes; live, R is re-run on the recorded inputs so a
stale fixture fails, and once on fresh seeds so the tolerances are not tuned to one data set.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from crosscheck import cases_analyses
from crosscheck.agreement import max_rel_diff
from crosscheck.cases_analyses import (
    ANALYSES_CASES,
    ANALYSES_CASES_BY_NAME,
    ANALYSES_DIR,
    R_MODE_TOL,
    analyses_checks,
    analyses_inputs,
    analyses_tolerance,
    load_analyses_fixtures,
    py_analyses_case,
)
from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
live = [pytest.mark.live_r, pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")]
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def _live(f):  # noqa: ANN001, ANN202 - decorator
    for m in live:
        f = m(f)
    return f


@pytest.fixture(scope="module")
def recorded():  # noqa: ANN201
    return load_analyses_fixtures()


@pytest.fixture(scope="module")
def checks(recorded):  # noqa: ANN001, ANN201 - one run of every case, both modes
    _, _, cases = recorded
    return {case.name: analyses_checks(case, *cases[case.name]) for case in ANALYSES_CASES}


# --------------------------------------------------------------------------- the recording


def test_fixtures_are_small_versioned_synthetic_and_hold_their_inputs(recorded) -> None:  # noqa: ANN001
    versions, _, cases = recorded
    assert versions["fda_version"] == "6.3.0" and str(versions["r_version"]).startswith("4.")
    assert set(cases) == {c.name for c in ANALYSES_CASES}
    assert sum(p.stat().st_size for p in ANALYSES_DIR.iterdir()) < 150_000
    index = json.loads((ANALYSES_DIR / "index.json").read_text())
    assert all(entry["data"].startswith("SYNTHETIC") for entry in index["cases"].values())
    for case in ANALYSES_CASES:
        inputs, _ = cases[case.name]
        fresh = analyses_inputs(case)
        assert set(inputs) == set(fresh)
        for key in fresh:  # the seed still makes the recorded inputs
            np.testing.assert_allclose(inputs[key], fresh[key], rtol=0, atol=1e-13 * max(1.0, np.abs(fresh[key]).max()))


def test_a_changed_case_asks_to_be_re_recorded(tmp_path: Path) -> None:
    copy = tmp_path / "analyses"
    shutil.copytree(ANALYSES_DIR, copy)
    index = json.loads((copy / "index.json").read_text())
    index["cases"]["analyses_gait"]["settings"]["seed"] += 1
    (copy / "index.json").write_text(json.dumps(index))
    with pytest.raises(ValueError, match="re-record"):
        load_analyses_fixtures(copy)
    with pytest.raises(FileNotFoundError, match="crosscheck record"):
        load_analyses_fixtures(tmp_path / "nowhere")


# name of the issue-25 function (mocapfda.rfda) -> a recorded quantity that goes through it
COVERED = {
    "fregress (fd response)": ("weather", "fr_beta"),
    "fregress (scalar response)": ("weather", "frs_b2"),
    "fregress (concurrent, gait)": ("gait", "fr_beta"),
    "fregress_stderr": ("weather", "se_Bvar"),
    "fregress_cv (fd response)": ("weather", "cvf_sse"),
    "fregress_cv (scalar response)": ("weather", "cvs_sse"),
    "linmod": ("weather", "linmod_beta1"),
    "tperm_fd": ("growth", "tperm_Tnullvals"),
    "fperm_fd (fd response)": ("weather", "fperm_fd_Fnullvals"),
    "fperm_fd (scalar response)": ("weather", "fperm_Fnull"),
    "smooth_monotone": ("growth", "monotone_coefs"),
    "eval_monfd": ("growth", "monfd_2"),
    "smooth_pos": ("weather", "pos_coefs"),
    "eval_posfd": ("weather", "pos_d1"),
    "cca_fd": ("gait", "cca_w1"),
    "varmx_cca_fd": ("gait", "varmx_rotation"),
    "pda_fd (no forcing)": ("gait", "pda_biv_bwt"),
    "pda_fd (forcing functions, weights)": ("gait", "pda_force_bwt"),
    "pda_fd (forcing functions, their weights)": ("gait", "pda_force_awt"),
    "odesolv (step times)": ("gait", "odesolv_tp"),
    "odesolv (values)": ("gait", "odesolv_yp"),
    "lambda2df": ("growth", "lambda2df"),
    "df2lambda": ("growth", "df2lambda"),
    "smooth_fdpar": ("growth", "smooth_fdpar_coefs"),
    "sd_fd": ("growth", "sd_velocity_coefs"),
    "eval_basis (R's names)": ("growth", "eval_basis_d2"),
    "inprod(rng=, wtfd=)": ("weather", "inprod_fd_rng_wtfd"),
    "eval_penalty(rng=)": ("weather", "penalty_rng"),
    "fdpar(penmat=)": ("weather", "penmat_coefs"),
    "smooth_basis(covariates=)": ("weather", "cov_beta"),
    "fd(coef, basisobj)": ("growth", "fd_values"),
}


def test_every_issue_25_function_is_recorded(recorded) -> None:  # noqa: ANN001
    _, _, cases = recorded
    for what, (data, quantity) in COVERED.items():
        r_out = cases[f"analyses_{data}"][1]
        assert quantity in r_out, what
        assert np.all(np.isfinite(r_out[quantity])) and np.any(r_out[quantity] != 0), what


def test_permutation_tests_are_not_degenerate_and_use_rs_draws(recorded) -> None:  # noqa: ANN001
    _, _, cases = recorded
    growth, weather = cases["analyses_growth"][1], cases["analyses_weather"][1]
    # R's p-values (no real group difference): strictly between 0 and 1, so the null is exercised
    assert 0 < growth["tperm_pval"][0] < 1 and 0 < weather["fperm_pval"][0] < 1
    for perms, n in ((growth["tperm_perms"], 12), (weather["fperm_perms"], 20), (weather["fperm_fd_perms"], 20)):
        np.testing.assert_array_equal(np.sort(perms, axis=1), np.broadcast_to(np.arange(n), perms.shape))


# --------------------------------------------------------------------------- mocapfda against the recording


@pytest.mark.parametrize("name", [c.name for c in ANALYSES_CASES])
def test_every_recorded_quantity_passes_in_both_modes(checks, recorded, name: str) -> None:  # noqa: ANN001
    case_checks = checks[name]
    failed = [(c.quantity, c.inprod, c.max_rel_diff, c.tolerance) for c in case_checks if not c.passed]
    assert not failed, failed
    r_out = recorded[2][name][1]
    assert {(c.quantity, c.inprod) for c in case_checks} == {(q, m) for q in r_out for m in ("exact", "r")}
    # r mode: R's own integration scheme, rounding only (two eval.monfd derivatives excepted, see the module)
    worst = max(c.max_rel_diff for c in case_checks if c.inprod == "r")
    assert worst <= 5e-10


def test_exact_mode_tolerances_are_needed_not_slack(checks) -> None:  # noqa: ANN001
    # each loosened exact-mode tolerance is 10x a distance that is really there (R's numerical
    # integration): the measured distance is within a factor 30 of its tolerance, and the r mode of the
    # same quantity agrees with R to rounding
    by_key = {(ANALYSES_CASES_BY_NAME[n].data, c.quantity, c.inprod): c for n, cs in checks.items() for c in cs}
    loosened = cases_analyses._EXACT
    assert loosened
    for (data, quantity), tol in loosened.items():
        exact, rmode = by_key[(data, quantity, "exact")], by_key[(data, quantity, "r")]
        assert tol / 30 < exact.max_rel_diff <= tol, (data, quantity, exact.max_rel_diff, tol)
        assert rmode.max_rel_diff <= R_MODE_TOL, (data, quantity)
        assert "Romberg" in exact.why


def test_sse_cv_distance_is_rs_integration_error(recorded) -> None:  # noqa: ANN001
    # SSE.CV integrates the left-out error curves. On the 73 equispaced days of a period the
    # trapezoid rule integrates a trigonometric polynomial of degree < 73 exactly, so the recorded
    # values of R's error curves (Fourier, degree 10; squared: 20) give their exact integral:
    # R's number is off it by its Romberg error; mocapfda's exact mode is its own curves' integral
    from mocapfda import rfda

    inputs, r_out = recorded[2]["analyses_weather"]
    r_integral = 5.0 * np.sum(r_out["cvf_err_values"] ** 2)
    assert 1e-3 < abs(r_out["cvf_sse"].item() / r_integral - 1) < 2e-2
    day, temp, zmat = inputs["day"], inputs["temp"], inputs["zmat"]
    sl = rfda.smooth_basis(day, temp, rfda.create_fourier_basis((0, 365), 15))
    bl = [rfda.fdpar(rfda.create_fourier_basis((0, 365), 7), rfda.harmonic_acceleration(365), 10.0)] * 3
    cv = rfda.fregress_cv(sl.fd, [zmat[:20, j] for j in range(3)], bl, cvobs=[1, 8, 16])
    own = 5.0 * np.sum(rfda.eval_fd(day, cv.errfd_cv) ** 2)  # degree 16, squared 32 < 73: exact
    assert abs(cv.SSE_CV / own - 1) < 1e-10


def test_harness_catches_a_wrong_sd_fd(monkeypatch: pytest.MonkeyPatch, recorded) -> None:  # noqa: ANN001
    # the divisor N instead of R's N - 1: a 4 % change the comparison must see
    from skfda.representation.basis import FDataBasis

    from mocapfda import rfda

    real = rfda.sd_fd

    def biased(fdobj):  # noqa: ANN001, ANN202
        sd = real(fdobj)
        n = fdobj.n_samples
        return FDataBasis(sd.basis, sd.coefficients * np.sqrt((n - 1) / n))

    monkeypatch.setattr(rfda, "sd_fd", biased)
    case = ANALYSES_CASES_BY_NAME["analyses_growth"]
    found = {(c.quantity, c.inprod): c for c in analyses_checks(case, *recorded[2][case.name])}
    assert not found[("sd_velocity_coefs", "r")].passed
    assert found[("sd_velocity_coefs", "r")].max_rel_diff > 1e-2
    assert found[("tperm_Tobs", "r")].passed  # the rest is untouched


def test_forced_pda_and_odesolv_records_are_not_degenerate(recorded) -> None:  # noqa: ANN001
    # R's forced fit: both forcing weights estimated (nonzero), the weights differ from the unforced fit's
    # (the constant forcing takes the level off w_0), and odesolv walks [0, 20] in many accepted steps
    r_out = recorded[2]["analyses_gait"][1]
    assert r_out["pda_force_awt"].shape == (2,) and np.all(r_out["pda_force_awt"] != 0)
    assert max_rel_diff(r_out["pda_force_bwt"], r_out["pda_uni_bwt"]) > 1e-2
    tp, yp = r_out["odesolv_tp"], r_out["odesolv_yp"]
    assert tp[0] == 0.0 and tp[-1] == 20.0 and tp.size > 20 and np.all(np.diff(tp) > 0)
    assert yp.shape == (2, 2, tp.size)
    np.testing.assert_array_equal(yp[:, :, 0], np.eye(2))  # R's default start: the identity


def test_harness_catches_cash_karps_coefficient_and_a_dropped_forcing(
    monkeypatch: pytest.MonkeyPatch,
    recorded,  # noqa: ANN001
) -> None:
    # the recorded steps are R's (its sixth-stage 575/512): the published Cash-Karp pair takes other
    # steps, so the comparison must fail on odesolv and nothing else
    from mocapfda import rfda

    real_ode, real_pda = rfda.odesolv, rfda.pda_fd
    monkeypatch.setattr(rfda, "odesolv", lambda *a, **k: real_ode(*a, **k, cash_karp=True))
    case = ANALYSES_CASES_BY_NAME["analyses_gait"]
    inputs, r_out = recorded[2][case.name]
    found = {(c.quantity, c.inprod): c for c in analyses_checks(case, inputs, r_out)}
    assert not found[("odesolv_tp", "r")].passed and not found[("odesolv_yp", "r")].passed
    assert found[("pda_force_bwt", "r")].passed
    # a forcing weight dropped from the fit (time's): the forced weights must fail
    monkeypatch.setattr(rfda, "odesolv", real_ode)

    def one_forcing(x, b, awtlist=None, ufdlist=None, **k):  # noqa: ANN001, ANN003, ANN202
        return real_pda(x, b, awtlist[:1], ufdlist[:1], **k) if awtlist else real_pda(x, b, **k)

    monkeypatch.setattr(rfda, "pda_fd", one_forcing)
    ours = py_analyses_case(case, inputs, r_out, "r")
    assert max_rel_diff(ours["pda_force_bwt"], r_out["pda_force_bwt"]) > 1e-3
    assert max_rel_diff(ours["pda_uni_bwt"], r_out["pda_uni_bwt"]) <= R_MODE_TOL  # the unforced fit untouched


def test_harness_catches_permutations_other_than_rs(monkeypatch: pytest.MonkeyPatch, recorded) -> None:  # noqa: ANN001
    inputs, r_out = recorded[2]["analyses_growth"]
    rng = np.random.default_rng(5)
    shuffled = dict(r_out, tperm_perms=np.array([rng.permutation(12) for _ in range(40)], float))
    case = ANALYSES_CASES_BY_NAME["analyses_growth"]
    ours = py_analyses_case(case, inputs, shuffled, "r")
    assert max_rel_diff(ours["tperm_Tnullvals"], r_out["tperm_Tnullvals"]) > 1e-2
    np.testing.assert_allclose(ours["tperm_Tvals"], r_out["tperm_Tvals"], rtol=1e-10)  # observed: no draws


def test_a_crash_is_a_failed_check(monkeypatch: pytest.MonkeyPatch, recorded) -> None:  # noqa: ANN001
    def boom(case, inputs, r_out, mode):  # noqa: ANN001, ANN202
        raise RuntimeError("broken")

    monkeypatch.setattr(cases_analyses, "py_analyses_case", boom)
    case = ANALYSES_CASES[2]
    found = analyses_checks(case, *recorded[2][case.name])
    assert {c.inprod for c in found if c.quantity == "all" and not c.passed} == {"exact", "r"}
    assert "broken" in found[0].why


def test_record_command_offers_the_analyses() -> None:
    from crosscheck.__main__ import build_parser

    args = build_parser(["record"]).parse_args(["record", "--only", "analyses", "--out", "x"])
    assert args.only == "analyses"


# --------------------------------------------------------------------------- live R


@_live
@pytest.mark.parametrize("name", [c.name for c in ANALYSES_CASES])
def test_recorded_fixtures_are_what_r_gives_now(recorded, name: str) -> None:  # noqa: ANN001
    from crosscheck.cases_analyses import r_analyses_case

    case = ANALYSES_CASES_BY_NAME[name]
    inputs, r_out = recorded[2][name]
    now = r_analyses_case(case, inputs)
    assert set(now) == set(r_out)
    for key, value in r_out.items():
        # the same R on the same inputs: rounding at most (another BLAS), never a changed definition
        assert max_rel_diff(now[key].reshape(value.shape), value) <= analyses_tolerance(case, key, "r")[0], key


@_live
@pytest.mark.parametrize("name", [c.name for c in ANALYSES_CASES])
def test_live_r_on_a_fresh_seed_agrees_in_r_mode(name: str) -> None:
    from crosscheck.cases_analyses import r_analyses_case

    case = dataclasses.replace(ANALYSES_CASES_BY_NAME[name], seed=ANALYSES_CASES_BY_NAME[name].seed + 1000)
    inputs = analyses_inputs(case)
    r_out = r_analyses_case(case, inputs)
    ours = py_analyses_case(case, inputs, r_out, "r")
    for key, theirs in r_out.items():
        tol = analyses_tolerance(case, key, "r")[0]
        assert max_rel_diff(ours[key], theirs.reshape(ours[key].shape)) <= tol, key


def test_module_doctests_run() -> None:
    import doctest

    result = doctest.testmod(cases_analyses, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0
