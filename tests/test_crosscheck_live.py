"""Live checks against R's fda package; skipped with the reason when fda cannot be loaded.

CI has base R without fda, so these skip there (the base-R bridge tests in
test_crosscheck_rbridge.py and the fixture tests still run).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from crosscheck.rbridge import RError, r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
pytestmark = [
    pytest.mark.live_r,
    pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
]


def test_live_parity_with_a_fresh_seed_passes() -> None:
    from crosscheck.parity import run_parity

    cases = [
        "robot2cm_fourier21_pen",
        "robot1cm_bspline23_pen_uncentred",
        "gait3_fourier21_pen",
        "basis_fourier21",
    ]
    result = run_parity("live", seed=20261212, cases=cases)
    assert result.mode == "live" and result.versions["fda_version"]
    assert result.note == "live requested"
    failed = [(c.case, c.quantity, c.inprod, c.max_rel_diff) for c in result.checks if not c.passed]
    assert not failed
    # fresh inputs really were fresh: the recorded seeds differ
    assert all("seed 20261212" in result.cases[name] for name in cases[:3])


def test_recorded_fixtures_reproduce_in_r_now() -> None:
    # R is deterministic: the committed recording must equal what R computes today
    from crosscheck.rside import r_basis_case, r_fit_case
    from crosscheck.store import load_fixtures

    fx = load_fixtures()
    for name in ("robot1cm_fourier21_lam0", "gait3_bspline20_lam0_uncentred"):
        rec = fx.cases[name]
        now = r_fit_case(rec.case, rec.inputs)
        for key, value in rec.r_outputs.items():
            np.testing.assert_allclose(now[key], value, rtol=0, atol=1e-12 * max(1.0, np.abs(value).max()))
    rec = fx.cases["basis_bspline_cubic20"]
    for key, value in r_basis_case(rec.case).items():
        np.testing.assert_array_equal(value, rec.r_outputs[key])


def test_record_writes_loadable_fixtures(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from crosscheck import record
    from crosscheck.cases import BASIS_CASES, FIT_CASES_BY_NAME
    from crosscheck.store import load_fixtures

    case = FIT_CASES_BY_NAME["synthetic_fourier11_lam0"]
    monkeypatch.setattr(record, "FIT_CASES", (case,))
    monkeypatch.setattr(record, "BASIS_CASES", BASIS_CASES[:1])
    record.record_fixtures(tmp_path)
    fx = load_fixtures(tmp_path, cases=(case, BASIS_CASES[0]))
    assert fx.versions["fda_version"] and set(fx.cases) == {
        case.name,
        BASIS_CASES[0].name,
    }
    assert fx.cases[case.name].inputs.seed == case.seed


def test_fda_errors_come_back_with_r_message() -> None:
    from crosscheck.rbridge import get_session

    session = get_session()
    code = """function(n) {
      basis <- create.bspline.basis(c(0, 1), nbasis = n)
      smooth.basis(seq(0, 1, length = 5), rnorm(5), basis)$df
    }"""
    assert session(code, 5)[0] == pytest.approx(5.0)
    # more basis functions than points and no penalty: R refuses
    with pytest.raises(RError, match="(?i)fewer|exceed|singular|less than"):
        session(code, 9)
