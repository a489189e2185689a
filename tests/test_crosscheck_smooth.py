"""smooth.basis arguments (weight matrix, matrix argvals, method="qr") against R fda.

The fixture tests always run (recorded R outputs in crosscheck/fixtures/smooth);
the live tests skip with the reason where R's fda package cannot be loaded.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from crosscheck import cases_smooth
from crosscheck.cases_smooth import (
    SMOOTH_CASES,
    SMOOTH_FIXTURES,
    load_smooth_fixtures,
    make_smooth_inputs,
    smooth_checks,
)
from crosscheck.rbridge import r_status

NAMES = [c.name for c in SMOOTH_CASES]


def test_fixtures_are_small_current_and_cover_every_argument() -> None:
    recorded = load_smooth_fixtures()
    assert sorted(recorded) == sorted(NAMES)
    assert sum(p.stat().st_size for p in SMOOTH_FIXTURES.glob("*")) < 200_000
    index = json.loads((SMOOTH_FIXTURES / "index.json").read_text())
    assert index["fda_version"] == "6.3.0"
    kinds = {(c.weights, c.argvals, c.method, c.nvar > 1) for c in SMOOTH_CASES}
    assert {w for w, *_ in kinds} == {None, "vector", "matrix"}
    assert {"matrix"} <= {a for _, a, *_ in kinds} and {"chol", "qr"} <= {m for *_, m, _ in kinds}
    for name, (inputs, r_out) in recorded.items():
        np.testing.assert_array_equal(inputs["y"], make_smooth_inputs(cases_smooth.SMOOTH_CASES_BY_NAME[name])["y"])
        assert {"coefs", "df", "y2cmap"} <= set(r_out)


def test_recorded_r_agrees_in_both_modes_and_r_mode_to_rounding() -> None:
    descriptions: dict[str, str] = {}
    checks = smooth_checks("fixtures", NAMES, descriptions)
    failed = [c for c in checks if not c.passed]
    assert not failed, failed
    seen = {(c.case, c.quantity, c.inprod) for c in checks}
    for case in SMOOTH_CASES:
        for quantity in ("coefs", "df", "y2cmap") + (("gcv",) if case.r_sse_meaningful else ()):
            assert {(case.name, quantity, "exact"), (case.name, quantity, "r")} <= seen
        if not case.r_sse_meaningful:
            assert (case.name, "gcv", "r") not in seen and "GCV not compared" in descriptions[case.name]
    assert max(c.max_rel_diff for c in checks if c.inprod == "r") < 1e-11  # measured: 1.1e-12 (gcv), others < 1e-14


def test_harness_catches_a_wrong_mocapfda(monkeypatch: pytest.MonkeyPatch) -> None:
    honest = cases_smooth.py_smooth_case

    def off_by_a_bit(case, inputs, mode):  # type: ignore[no-untyped-def]
        out = honest(case, inputs, mode)
        out["coefs"] = out["coefs"] * (1 + 1e-7)
        return out

    monkeypatch.setattr(cases_smooth, "py_smooth_case", off_by_a_bit)
    checks = smooth_checks("fixtures", NAMES[:1], {})
    # 1e-7 is above both modes' coefficient tolerances (1e-10 r, 1e-8 exact for this B-spline case)
    assert sorted((c.quantity, c.inprod) for c in checks if not c.passed) == [("coefs", "exact"), ("coefs", "r")]


def test_stale_fixture_asks_to_re_record(tmp_path: Path) -> None:
    shutil.copytree(SMOOTH_FIXTURES, tmp_path / "smooth")
    index = json.loads((tmp_path / "smooth" / "index.json").read_text())
    index["cases"][NAMES[0]]["settings"]["lambda_"] = 1.0
    (tmp_path / "smooth" / "index.json").write_text(json.dumps(index))
    with pytest.raises(ValueError, match="re-record with `python -m crosscheck record`"):
        load_smooth_fixtures(tmp_path / "smooth")
    with pytest.raises(FileNotFoundError, match="record them"):
        load_smooth_fixtures(tmp_path / "nothing")


def test_parity_includes_the_smooth_cases_and_filters_them() -> None:
    from crosscheck.parity import run_parity

    result = run_parity(mode="fixtures", cases=NAMES[:2])
    assert {c.case for c in result.checks} == set(NAMES[:2]) and all(c.passed for c in result.checks)
    assert "weights=matrix" in result.cases[NAMES[0]]


FDA_OK, FDA_WHY = r_status(require_fda=True)


@pytest.mark.live_r
@pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_live_r_agrees_and_reproduces_the_fixtures() -> None:
    checks = smooth_checks("live", NAMES, {})
    assert all(c.passed for c in checks), [c for c in checks if not c.passed]
    recorded = load_smooth_fixtures()
    for case in SMOOTH_CASES:
        inputs, r_then = recorded[case.name]
        r_now = cases_smooth.r_smooth_case(case, inputs)
        for key, value in r_then.items():
            np.testing.assert_allclose(r_now[key], value, rtol=1e-13, atol=1e-13 * np.abs(value).max())
