"""Fixture-mode parity and the harness' own logic: runs everywhere, R or not.

The R side here is the committed recording of R fda 6.3.0's outputs
(``crosscheck/fixtures``), produced by ``python -m crosscheck record``.
"""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from crosscheck import parity, pyside
from crosscheck.__main__ import main
from crosscheck.agreement import (
    Check,
    compare_quantity,
    max_rel_diff,
    sign_aligned_rel_diff,
    tolerance,
)
from crosscheck.cases import (
    BASIS_CASES,
    FIT_CASES,
    FIT_CASES_BY_NAME,
    BasisSpec,
    FitCase,
    make_inputs,
)
from crosscheck.store import DEFAULT_DIR, load_fixtures, save_fixtures

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def fixture_report(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, dict, Path]:
    out = tmp_path_factory.mktemp("parity")
    status = main(["parity", "--mode", "fixtures", "--out", str(out)])
    return status, json.loads((out / "crosscheck.json").read_text()), out


# ------------------------------------------------------------------ fixtures


def test_fixtures_are_small_and_versioned() -> None:
    total = sum(p.stat().st_size for p in DEFAULT_DIR.iterdir())
    assert total < 1_000_000
    index = json.loads((DEFAULT_DIR / "index.json").read_text())
    assert index["fda_version"] == "6.3.0"
    assert index["r_version"].startswith("4.")
    assert index["rpy2_version"] == "3.5.17"
    fit_entries = [index["cases"][c.name] for c in FIT_CASES]
    assert [e["seed"] for e in fit_entries] == [c.seed for c in FIT_CASES]


def test_every_case_is_recorded_with_inputs_in_r_layout() -> None:
    fx = load_fixtures()
    assert set(fx.cases) == {c.name for c in FIT_CASES + BASIS_CASES}
    for case in FIT_CASES:
        rec = fx.cases[case.name]
        n_points, n_curves = rec.inputs.y.shape[:2]
        assert rec.inputs.argvals.shape == (n_points,)
        assert rec.r_outputs["coefs"].shape[:2] == (case.basis.nbasis, n_curves)
        assert rec.r_outputs["scores"].shape[:2] == (n_curves, case.nharm)
        if rec.inputs.y.ndim == 3:  # several variables: R's 3-D arrays
            assert rec.r_outputs["coefs"].shape[2] == rec.inputs.y.shape[2]
            assert rec.r_outputs["harmonics"].shape[2] == rec.inputs.y.shape[2]


def test_recorded_cases_cover_the_issue() -> None:
    cases = FIT_CASES
    assert {"robot_arm_1cm", "robot_arm_2cm", "gait"} <= {c.source for c in cases}
    assert {c.basis.kind for c in cases} == {"fourier", "bspline"}
    assert any(c.smooth_lambda == 0 for c in cases) and any(c.smooth_lambda > 0 for c in cases)
    assert any(c.pca_lambda > 0 for c in cases)
    assert {c.centerfns for c in cases} == {True, False}
    assert any(c.varimax for c in cases)
    gait = [c for c in cases if c.source == "gait"]
    assert gait and all(len(c.source_args["variables"]) >= 2 for c in gait)
    assert {c.basis.nbasis for c in BASIS_CASES if c.basis.kind == "fourier"} == {
        19,
        21,
    }


def test_stale_fixture_asks_to_re_record(tmp_path: Path) -> None:
    case = FIT_CASES_BY_NAME["synthetic_fourier11_lam0"]
    inputs = make_inputs(case)
    save_fixtures(
        tmp_path,
        {"r_version": "x", "fda_version": "y", "rpy2_version": "z"},
        [(case, inputs, {"df": np.array([3.0])})],
    )
    changed = FitCase(case.name, case.source, BasisSpec("fourier", 13), 0.0, 0.0, 3, True, False, 0)
    with pytest.raises(ValueError, match="re-record"):
        load_fixtures(tmp_path, cases=(changed,))
    with pytest.raises(FileNotFoundError, match="crosscheck record"):
        load_fixtures(tmp_path / "nowhere")


def test_synthetic_inputs_are_seeded() -> None:
    case = FIT_CASES_BY_NAME["synthetic3_bspline12_pen"]
    a, b = make_inputs(case, seed=5), make_inputs(case, seed=5)
    np.testing.assert_array_equal(a.y, b.y)
    assert not np.array_equal(a.y, make_inputs(case, seed=6).y)
    gen = make_inputs(case, seed=np.random.default_rng(9))
    np.testing.assert_array_equal(gen.y, make_inputs(case, seed=gen.seed).y)
    # mocapfda._seeds' one rule: a SeedSequence is a seed too, reduced to the one int the fixture records
    sequence = make_inputs(case, seed=np.random.SeedSequence(9))
    np.testing.assert_array_equal(sequence.y, make_inputs(case, seed=sequence.seed).y)
    with pytest.raises(TypeError, match="seed must be an int >= 0, a numpy.random.SeedSequence"):
        make_inputs(case, seed=1.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="seed must be a non-negative int"):
        make_inputs(case, seed=-1)


# ------------------------------------------------------------- parity report


def test_fixture_parity_passes_and_reports(
    fixture_report: tuple[int, dict, Path],
) -> None:
    status, doc, out = fixture_report
    assert status == 0
    assert doc["mode"] == "fixtures" and doc["passed"] is True
    assert doc["fda_version"] == "6.3.0" and doc["rpy2_version"] and doc["r_version"]
    keys = {"case", "quantity", "inprod", "max_rel_diff", "tolerance", "passed", "why"}
    assert all(set(c) == keys for c in doc["checks"])
    # every fit case, every quantity, both modes
    seen = {(c["case"], c["quantity"], c["inprod"]) for c in doc["checks"]}
    for case in FIT_CASES:
        for quantity in (
            "coefs",
            "df",
            "gcv",
            "values_on_grid",
            "pca_values",
            "varprop",
            "harmonics",
            "scores",
            "filtered",
        ):
            assert {(case.name, quantity, "exact"), (case.name, quantity, "r")} <= seen
    assert all(c["why"] for c in doc["checks"])
    md = (out / "crosscheck.md").read_text()
    assert "R 4." in md and "fda 6.3.0" in md and "| quantity | inprod |" in md
    assert list(out.glob("harmonics_*.png"))


def test_r_mode_agrees_near_1e10_and_exact_mode_is_explained(
    fixture_report: tuple[int, dict, Path],
) -> None:
    _, doc, _ = fixture_report
    r_checks = [c for c in doc["checks"] if c["inprod"] == "r" and c["case"] != "fdops_growth"]
    assert max(c["max_rel_diff"] for c in r_checks) < 1e-9
    # the growth design (order-6 splines, D^4) is ill-conditioned: R's own limit, stated in its tolerance
    growth = [c for c in doc["checks"] if c["inprod"] == "r" and c["case"] == "fdops_growth"]
    assert growth and max(c["max_rel_diff"] for c in growth) < 2e-7
    exact = [c for c in doc["checks"] if c["inprod"] == "exact"]
    # R's numerical integrals show: some exact-mode differences are far above rounding, with a reason
    assert max(c["max_rel_diff"] for c in exact) > 1e-5
    assert all("Romberg" in c["why"] or "nothing numerical" in c["why"] for c in exact)


def test_harness_catches_a_wrong_mocapfda(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    real = pyside.py_fit_case

    def perturbed(case, inputs, mode):  # coefficients off by one part in a million
        out = real(case, inputs, mode)
        out["coefs"] = out["coefs"] * (1 + 1e-6)
        return out

    monkeypatch.setattr(pyside, "py_fit_case", perturbed)
    result = parity.run_parity("fixtures", cases=["robot1cm_fourier21_lam0"])
    bad = [c for c in result.checks if not c.passed]
    assert {(c.quantity, c.inprod) for c in bad} == {("coefs", "r"), ("coefs", "exact")}
    assert not result.passed
    out = tmp_path / "report"
    assert (
        main(
            [
                "parity",
                "--mode",
                "fixtures",
                "--case",
                "robot1cm_fourier21_lam0",
                "--out",
                str(out),
            ]
        )
        == 1
    )
    assert json.loads((out / "crosscheck.json").read_text())["passed"] is False


def test_auto_uses_fixtures_without_r_and_says_so(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(parity, "r_status", lambda require_fda=True: (False, "fda missing. install it"))
    result = parity.run_parity("auto", cases=["basis_fourier19"])
    assert result.mode == "fixtures"
    assert "unavailable" in result.note and "fda missing" in result.note
    assert result.passed


def test_parity_argument_errors(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="mode must be"):
        parity.run_parity("sometimes")
    with pytest.raises(ValueError, match="unknown case"):
        parity.run_parity("fixtures", cases=["no_such_case"])
    with pytest.raises(ValueError, match="--seed"):
        parity.run_parity("fixtures", seed=3)
    assert main(["parity", "--mode", "fixtures", "--seed", "3", "--out", str(tmp_path)]) == 2


def test_bench_is_dispatched_lazily(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []
    fake = types.ModuleType("crosscheck.bench")
    fake.add_arguments = lambda p: p.add_argument("--size", type=int, default=1)  # type: ignore[attr-defined]
    fake.run = lambda args: calls.append(f"size={args.size}") or 7  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "crosscheck.bench", fake)
    assert main(["bench", "--size", "3"]) == 7
    assert calls == ["size=3"]


# ------------------------------------------------------------------- compare


def test_max_rel_diff_definition() -> None:
    theirs = np.array([[0.0, 4.0], [-2.0, 1.0]])
    ours = theirs + np.array([[1e-3, 0.0], [0.0, -2e-3]])
    assert max_rel_diff(ours, theirs) == pytest.approx(2e-3 / 4.0, rel=1e-12)
    assert max_rel_diff(np.array([1e-3]), np.array([0.0])) == pytest.approx(1e-3)  # absolute at zero
    assert max_rel_diff(np.array([np.nan]), np.array([1.0])) == float("inf")
    with pytest.raises(ValueError, match="shapes differ"):
        max_rel_diff(np.ones((2, 3)), np.ones((3, 2)))


def test_sign_flip_is_reported_not_hidden() -> None:
    rng = np.random.default_rng(2)
    r_harm = rng.normal(size=(7, 3))
    ours = r_harm.copy()
    ours[:, 1] *= -1
    aligned, flipped = sign_aligned_rel_diff(ours, r_harm)
    assert flipped == [1] and aligned == 0.0
    check = compare_quantity("c", "harmonics", "r", ours, r_harm, 1e-10, "reason")
    assert not check.passed and "SIGN FLIP needed on harmonic(s) [2]" in check.why


def test_tolerances_follow_what_r_integrates_numerically() -> None:
    tight, why = tolerance("coefs", "exact", basis_kind="fourier", smooth_lambda=0.0)
    assert tight <= 1e-8 and "no integral" in why
    loose, why = tolerance("coefs", "exact", basis_kind="fourier", smooth_lambda=1.0)
    assert loose > tight and "harmonic-acceleration" in why
    bs, why = tolerance("coefs", "exact", basis_kind="bspline", smooth_lambda=1.0)
    assert bs == tight and "bsplinepen" in why
    pca, why = tolerance("scores", "exact", basis_kind="bspline")
    assert pca > tight and "Romberg" in why and "N" in why
    r_tol, why = tolerance("scores", "r", basis_kind="fourier")
    assert r_tol == 1e-10 and "rounding" in why
    with pytest.raises(ValueError, match="unknown quantity"):
        tolerance("colour", "r", basis_kind="fourier")
    with pytest.raises(ValueError, match="mode must be"):
        tolerance("df", "approximate", basis_kind="fourier")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="basis_kind"):
        tolerance("df", "r", basis_kind="wavelet")


def test_check_serialises_for_json() -> None:
    c = Check("case", "df", "exact", 1e-12, 1e-8, True, "why")
    assert json.loads(json.dumps(c.as_dict()))["quantity"] == "df"


def test_r_warnings_are_reported_and_still_warned() -> None:
    import warnings

    from crosscheck.rbridge import RWarning

    def r_side(x: int) -> int:
        warnings.warn(RWarning("R warning: Failure to converge."), stacklevel=1)
        return x + 1

    with pytest.warns(RWarning, match="Failure to converge"):
        value, note = parity._with_r_warnings(r_side, 4)
    assert value == 5 and note == "; R warning: Failure to converge."
    assert parity._with_r_warnings(lambda: 1) == (1, "")


def test_live_and_record_without_r_exit_2_with_install_help(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from crosscheck import record
    from crosscheck.rbridge import INSTALL_HELP, RUnavailable

    def no_r(require_fda: bool = True) -> None:
        raise RUnavailable("R package fda is not installed. " + INSTALL_HELP)

    monkeypatch.setattr(parity, "get_session", no_r)
    monkeypatch.setattr(record, "get_session", no_r)
    assert main(["parity", "--mode", "live", "--out", str(tmp_path / "p")]) == 2
    assert main(["record", "--out", str(tmp_path / "f")]) == 2
    err = capsys.readouterr().err
    assert err.count('install.packages("fda")') >= 2 and "rpy2==3.5.17" in err
    assert not (tmp_path / "f" / "index.json").exists()


def test_a_case_without_a_fixture_fails_and_says_how_to_record_it() -> None:
    from crosscheck.agreement import Check

    check = Check.missing_fixture("some_case")
    assert (check.case, check.quantity, check.passed) == ("some_case", "fixture", False)
    assert check.max_rel_diff == float("inf")
    assert "python -m crosscheck record" in check.why


def test_a_mocapfda_step_that_raises_is_a_failed_check_with_its_message() -> None:
    from crosscheck.agreement import Check

    check = Check.raised("case", "all", "r", ValueError("bad basis"))
    assert (check.case, check.quantity, check.inprod, check.passed) == ("case", "all", "r", False)
    assert check.why == "mocapfda raised ValueError: bad basis"
