"""crosscheck cases of the issue-12 functions: recorded fixtures (always) and live R (skipped without fda)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from crosscheck import cases_fdops
from crosscheck.cases_fdops import (
    FDOPS_CASES,
    FDOPS_CASES_BY_NAME,
    FDOPS_DIR,
    fdops_checks,
    fdops_inputs,
    load_fdops_fixtures,
    py_fdops_case,
)
from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
live = pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def recorded():
    return load_fdops_fixtures()


def test_fixtures_are_small_versioned_and_hold_their_inputs(recorded) -> None:
    versions, _, cases = recorded
    assert versions["fda_version"] == "6.3.0" and versions["r_version"].startswith("4.")
    assert set(cases) == {c.name for c in FDOPS_CASES}
    assert sum(p.stat().st_size for p in FDOPS_DIR.iterdir()) < 150_000
    index = json.loads((FDOPS_DIR / "index.json").read_text())
    assert all("settings" in entry for entry in index["cases"].values())
    for case in FDOPS_CASES:
        inputs, r_out = cases[case.name]
        fresh = fdops_inputs(case)
        assert set(inputs) == set(fresh)
        for key in fresh:  # the seed still makes the recorded inputs
            np.testing.assert_allclose(inputs[key], fresh[key], rtol=0, atol=1e-13 * max(1.0, np.abs(fresh[key]).max()))
        assert not any(k.startswith("input_") for k in r_out)


def test_every_recorded_quantity_passes_in_both_modes(recorded) -> None:
    _, _, cases = recorded
    for case in FDOPS_CASES:
        checks = fdops_checks(case, *cases[case.name])
        failed = [(c.quantity, c.inprod, c.max_rel_diff, c.tolerance) for c in checks if not c.passed]
        assert not failed, (case.name, failed)
        assert {c.inprod for c in checks} == {"exact", "r"}
        r_checks = [c for c in checks if c.inprod == "r"]
        limit = cases_fdops.GROWTH_R_TOL if case.data == "growth" else cases_fdops.R_MODE_TOL
        assert max(c.max_rel_diff for c in r_checks) <= limit


def test_exact_mode_distance_is_r_integration_error_where_r_integrates(recorded) -> None:
    _, _, cases = recorded
    case = FDOPS_CASES_BY_NAME["fdops_irregular"]
    checks = {(c.quantity, c.inprod): c for c in fdops_checks(case, *cases[case.name])}
    # R's Romberg on a weighted B-spline penalty: visibly off the exact integral ...
    assert checks[("weighted_penalty", "exact")].max_rel_diff > 1e-4
    assert "Romberg" in checks[("weighted_penalty", "exact")].why
    # ... while quantities without a numerical integral agree to rounding in both modes
    assert checks[("deriv1_coefs", "exact")].max_rel_diff < 1e-10
    assert checks[("eval_matrix", "exact")].max_rel_diff < 1e-10


def test_harness_catches_scikit_fda_derivative_instead_of_r(monkeypatch: pytest.MonkeyPatch, recorded) -> None:
    # scikit-fda's derivative is exact but on a lower-order basis: evaluated back on R's
    # basis by projection it is not R's deriv.fd on the growth design
    from mocapfda import rfda

    real = rfda.deriv_fd

    def skfda_deriv(fdobj, lfd=1, **kwargs):
        order = kwargs.get("Lfdobj", lfd)
        if not isinstance(order, int):
            return real(fdobj, order)
        d = fdobj.derivative(order=order)
        x = np.linspace(*fdobj.basis.domain_range[0], 1001)
        coefs = rfda.project_basis(d(x)[:, :, 0].T, x, fdobj.basis)  # a fine projection, not R's
        return rfda.fd_from_r(fdobj.basis, coefs)

    monkeypatch.setattr(rfda, "deriv_fd", skfda_deriv)
    _, _, cases = recorded
    case = FDOPS_CASES_BY_NAME["fdops_growth"]
    checks = {(c.quantity, c.inprod): c for c in fdops_checks(case, *cases[case.name])}
    assert not checks[("acceleration_coefs", "r")].passed
    assert checks[("acceleration_coefs", "r")].max_rel_diff > 1e-6


def test_a_crash_is_a_failed_check(monkeypatch: pytest.MonkeyPatch, recorded) -> None:
    def boom(case, inputs, mode):
        raise RuntimeError("broken")

    monkeypatch.setattr(cases_fdops, "py_fdops_case", boom)
    _, _, cases = recorded
    case = FDOPS_CASES[2]
    checks = fdops_checks(case, *cases[case.name])
    assert {c.inprod for c in checks if c.quantity == "all" and not c.passed} == {"exact", "r"}
    assert "broken" in checks[0].why


def test_python_side_keys_match_r_side(recorded) -> None:
    _, _, cases = recorded
    for case in FDOPS_CASES:
        inputs, r_out = cases[case.name]
        assert set(py_fdops_case(case, inputs, "exact")) == set(r_out)


@live
def test_recorded_fdops_fixtures_reproduce_in_r_now(recorded) -> None:
    from crosscheck.cases_fdops import r_fdops_case

    _, _, cases = recorded
    case = FDOPS_CASES_BY_NAME["fdops_periodic"]
    inputs, r_out = cases[case.name]
    now = r_fdops_case(case, inputs)
    for key, value in r_out.items():
        np.testing.assert_allclose(now[key].ravel(), value.ravel(), rtol=0, atol=1e-12 * max(1.0, np.abs(value).max()))


@live
def test_live_fdops_parity_with_fresh_seed_passes() -> None:
    from crosscheck.parity import run_parity

    result = run_parity("live", seed=20261216, cases=["fdops_irregular", "fdops_periodic"])
    failed = [(c.case, c.quantity, c.inprod, c.max_rel_diff) for c in result.checks if not c.passed]
    assert not failed
    assert all("seed 20261216" in result.cases[name] for name in ("fdops_irregular", "fdops_periodic"))


def test_scikit_fda_derivative_is_not_r_deriv_fd(recorded) -> None:
    # docs/skfda_to_r.md, "Derivatives": on the growth design scikit-fda's exact derivative
    # (a lower-order spline) is ~1e-3 away from R's deriv.fd; rfda.deriv_fd is R's
    from crosscheck.agreement import max_rel_diff
    from mocapfda import rfda

    inputs, r_out = recorded[2]["fdops_growth"]
    age, grid = inputs["age"], inputs["grid"]
    gb = rfda.create_bspline_basis((1, 18), norder=6, breaks=age)
    fd = rfda.smooth_basis_par(age, inputs["hgt"], gb, Lfdobj=4, lambda_=1e-2, inprod="r").fd
    for m, key, skfda_gap in ((1, "velocity_coefs", 7.3e-4), (2, "acceleration_coefs", 5.1e-3)):
        r_vals = rfda.eval_fd(grid, rfda.fd_from_r(gb, r_out[key]))
        sk = fd.derivative(order=m)(grid)[:, :, 0].T
        assert max_rel_diff(sk, r_vals) == pytest.approx(skfda_gap, rel=0.05)
        assert max_rel_diff(rfda.eval_fd(grid, rfda.deriv_fd(fd, m)), r_vals) < 1e-7
