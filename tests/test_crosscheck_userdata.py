"""crosscheck.compare / export_r / `python -m crosscheck compare` on the user's own curves.

Input handling, bad input and the no-R paths always run; the live comparison
and the exported script run by Rscript need R's fda (skipped with the reason
otherwise). The base-R check of the exported script (no fda -> exit 2 with the
install hint) runs wherever Rscript exists, as in CI.
"""

from __future__ import annotations

import doctest
import inspect
import json
import os
import shutil
import subprocess
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from skfda import FDataGrid

import crosscheck
from crosscheck import agreement, analysis, compare_cli, comparison, curves, export, pyside, rside
from crosscheck.__main__ import main
from crosscheck.export import SCRIPT_NAME, export_r
from crosscheck.rbridge import INSTALL_HELP, RUnavailable, r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)
live = pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}")
RSCRIPT = shutil.which("Rscript")


def _curves(seed: int, n_points: int = 41, n_curves: int = 9, n_vars: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Random smooth curves on 0..100 % (R's layout) with a little noise."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 100.0, n_points)
    s = 2 * np.pi * t / 100
    modes = np.stack([np.sin(s), np.cos(2 * s), np.sin(3 * s) * (1 + s / 10)], axis=1)
    amp = rng.normal(size=(n_vars, 3, n_curves)) * np.array([3.0, 1.0, 0.5])[None, :, None]
    y = np.einsum("pm,vmc->pcv", modes, amp) + 0.05 * rng.normal(size=(n_points, n_curves, n_vars))
    y += 20 * np.arange(1, n_vars + 1)
    return t, (y[:, :, 0] if n_vars == 1 else y)


def _table(t: np.ndarray, y: np.ndarray, names: tuple[str, ...]) -> pd.DataFrame:
    """The tidy table of `mocapfda curves` for curves (points x curves x vars), rows shuffled."""
    y3 = y if y.ndim == 3 else y[:, :, None]
    rows = []
    for c in range(y3.shape[1]):
        subject, session, cycle = f"s{c % 2}", c // 2 % 2 + 1, c // 4 + 1
        for v, name in enumerate(names):
            joint, angle = name.split(".")
            for p, pct in enumerate(t):
                rows.append((subject, session, 1, cycle, joint, angle, pct, y3[p, c, v]))
    table = pd.DataFrame(rows, columns=["subject", "session", "trial", "cycle", "joint", "angle", "pct", "value"])
    return table.sample(frac=1.0, random_state=0).reset_index(drop=True)


@pytest.mark.parametrize("module", [agreement, curves, analysis, rside, pyside, comparison, compare_cli, export])
def test_docstring_examples_run(module: object) -> None:
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)  # type: ignore[arg-type]
    assert result.failed == 0 and result.attempted > 0


def test_compare_is_a_function_of_the_package_not_a_module() -> None:
    from crosscheck import compare

    assert inspect.isfunction(compare) and compare is crosscheck.compare
    assert compare.__module__ == "crosscheck.comparison" and "compare" in dir(crosscheck)
    assert not any(isinstance(getattr(crosscheck, n, None), types.ModuleType) for n in ("compare", "export_r"))
    with pytest.raises(AttributeError, match="no attribute 'comparre'"):
        crosscheck.comparre  # noqa: B018


# ----------------------------------------------------------------- inputs


def test_curves_table_gives_the_curves_it_was_built_from() -> None:
    t, y = _curves(1, n_points=11, n_curves=6, n_vars=2)
    table = _table(t, y, ("knee_r.flexion", "hip_r.flexion"))
    both = ["hip_r.flexion", "knee_r.flexion"]
    argvals, got, names, labels = curves.curves_from_table(table, both, level="cycle")
    np.testing.assert_array_equal(argvals, t)
    assert names == ("hip_r.flexion", "knee_r.flexion") and got.shape == (11, 6, 2)
    # find each built curve among them by its label (mocapfda.sessions' subject/session/trial/cycle)
    for c in range(6):
        k = labels.index(f"s{c % 2}/{c // 2 % 2 + 1}/1/{c // 4 + 1}")
        np.testing.assert_array_equal(got[:, k, 0], y[:, c, 1])
        np.testing.assert_array_equal(got[:, k, 1], y[:, c, 0])
    # session level (the default): one curve per session, the mean of its cycles
    argvals, means, _, sessions = curves.curves_from_table(table, both)
    assert means.shape == (11, 4, 2)
    k = sessions.index("s0/1")  # cycles 0 and 4 of the built curves
    np.testing.assert_allclose(means[:, k, 1], (y[:, 0, 0] + y[:, 4, 0]) / 2, rtol=1e-13)
    # a table with only some of the key columns: every combination present is one curve
    partial = table.drop(columns=["trial"])
    assert curves.curves_from_table(partial, "knee_r.flexion")[1].shape == (11, 6)


def test_curves_table_bad_input_says_what_is_wrong() -> None:
    t, y = _curves(2, n_points=5, n_curves=3)
    table = _table(t, y, ("knee_r.flexion",))
    with pytest.raises(
        ValueError, match=r"\['ankle_r.flexion'\] not in the curves table; available: \['knee_r.flexion'\]"
    ):
        curves.curves_from_table(table, "ankle_r.flexion")
    with pytest.raises(ValueError, match="lacks column"):
        curves.curves_from_table(table.drop(columns="pct"), "knee_r.flexion")
    with pytest.raises(ValueError, match="same pct values"):
        curves.curves_from_table(table.iloc[1:], "knee_r.flexion")
    sessions = table.groupby(["subject", "session", "joint", "angle", "pct"], as_index=False)["value"].mean()
    mixed = pd.concat([table, sessions.assign(trial="", cycle=-1)], ignore_index=True)
    # a full table: the session curves are the session level, the cycles the cycle level
    _, y_mixed, _, names_mixed = curves.curves_from_table(mixed, "knee_r.flexion")
    _, y_cycles, _, names_cycles = curves.curves_from_table(table, "knee_r.flexion")
    assert sorted(names_mixed) == sorted(names_cycles)  # each in its table's order
    at = [list(names_cycles).index(n) for n in names_mixed]
    np.testing.assert_allclose(y_mixed, y_cycles[:, at], rtol=1e-13)
    assert curves.curves_from_table(mixed, "knee_r.flexion", level="cycle")[1].shape == (5, 3)
    # grouped by hand (not all key columns), the two kinds are never pooled
    with pytest.raises(ValueError, match="both cycle curves and session curves"):
        curves.curves_from_table(mixed.drop(columns="trial"), "knee_r.flexion")
    with pytest.raises(ValueError, match="several values for one curve"):
        curves.curves_from_table(table.drop(columns="subject"), "knee_r.flexion")


def test_a_curves_file_reads_as_the_table_it_holds(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a table grouped by hand (no trial column), labels that look like numbers
    t, y = _curves(13, n_points=9, n_curves=4)
    table = _table(t, y, ("knee_r.flexion",)).drop(columns="trial")
    table["session"] = "00" + table["session"].astype(str)
    table.to_csv(tmp_path / "mine.csv", index=False)
    argvals, got, names, labels = curves.load_curves(tmp_path / "mine.csv", "knee_r.flexion")
    want = curves.curves_from_table(table, "knee_r.flexion")
    np.testing.assert_array_equal(argvals, want[0])
    np.testing.assert_array_equal(got, want[1])
    assert names == want[2] and labels == want[3] and "session=001" in labels[0]
    # the file is read by mocapfda.sessions.read_curves: its refusals, in its words, one line
    args = ["compare", "--basis", "bspline:6", "--export-r", str(tmp_path / "r")]
    for name, message in (("absent.parquet", "no such curves file"), ("mine.txt", "are .parquet or .csv files")):
        (tmp_path / "mine.txt").write_text("x")
        assert main([*args, "--curves", str(tmp_path / name)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0] and name in err[0]
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    "spec, message",
    [
        ("spline:30", "the kind must be 'bspline' or 'fourier'"),
        ("bspline:thirty", "NBASIS must be an integer"),
        ("bspline:30:4:1", "expected KIND:NBASIS"),
        ("bspline", "expected KIND:NBASIS"),
        ("bspline:3:4", "nbasis must be an integer >= norder"),
        ("fourier:21:-1", "period must be a positive number"),
    ],
)
def test_basis_spec_that_does_not_parse_is_refused(spec: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        analysis.parse_basis(spec, (0.0, 100.0))


def test_bad_arguments_are_refused_before_any_r() -> None:
    t, y = _curves(3)
    with pytest.raises(ValueError, match="lambda_ must be a finite number >= 0"):
        analysis.prepare(t, y, "bspline:12", lambda_=-1e-4)
    with pytest.raises(ValueError, match="lambda_ must be a finite number >= 0"):
        analysis.prepare(t, y, "bspline:12", lambda_=float("nan"))
    with pytest.raises(ValueError, match="nharm must be an integer from 1 to 12"):
        analysis.prepare(t, y, "bspline:12", nharm=13)
    with pytest.raises(ValueError, match=r"nharm=9 but only 8 modes can be nonzero"):
        analysis.prepare(t, y, "bspline:12", nharm=9)
    assert analysis.prepare(t, y, "bspline:12", nharm=9, centerfns=False).nharm == 9
    with pytest.raises(ValueError, match="points x curves"):
        analysis.prepare(t, y.T, "bspline:12")
    with pytest.raises(ValueError, match="at least 2 curves"):
        analysis.prepare(t, y[:, :1], "bspline:12")
    with pytest.raises(ValueError, match="only 41 points"):
        analysis.prepare(t, y, "bspline:45")
    with pytest.raises(TypeError, match="spec string"):
        analysis.prepare(t, y, 12)
    with pytest.raises(ValueError, match="pass variables="):
        analysis.prepare(None, _table(t, y, ("knee_r.flexion",)), "bspline:12")
    with pytest.raises(ValueError, match="leading coefficient 1"):
        from skfda.misc.operators import LinearDifferentialOperator

        analysis.prepare(t, y, "bspline:12", lfd=LinearDifferentialOperator(weights=[0.0, 0.0, 2.0]))


def _phase_shifted_sines(seed: int, n_curves: int = 7, third: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Pure sines with random phases on 0..100 (a sin + b cos: rank 2), plus ``third`` x a third shape."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 100.0, 51)
    s = 2 * np.pi * t / 100
    y = np.sin(s[:, None] + rng.uniform(0, 2 * np.pi, n_curves))
    return t, y + third * np.outer(np.sin(3 * s), rng.normal(size=n_curves))


def test_harmonics_the_data_do_not_determine_are_refused_before_any_r(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    # rank-2 curves: pca.fd's third eigenvalue is rounding, so harmonic 3 would be a null-space
    # vector picked by rounding (R's and mocapfda's differ), and R's scores move with it
    _no_r(monkeypatch)  # refused up front: the R side is never reached
    t, y = _phase_shifted_sines(0)
    for centerfns, around in ((True, "around their mean "), (False, "")):
        with pytest.raises(ValueError, match=r"nharm=3 but the data determine only 2 mode\(s\)") as info:
            analysis.prepare(t, y, "bspline:12", lambda_=1e-4, nharm=3, centerfns=centerfns)
        message = str(info.value)
        assert f"vary {around}in only 2 dimension" in message and "rounding level (below 1e-12" in message
        assert "use nharm=2 (--nharm 2 on the command line)" in message
        rel = float(message.split("eigenvalue 3 is ")[1].split(" of the first")[0])
        assert 0 <= rel < 1e-14  # the rounding level the threshold's comment quotes, far below 1e-12
        assert analysis.prepare(t, y, "bspline:12", lambda_=1e-4, nharm=2, centerfns=centerfns).nharm == 2
    with pytest.raises(ValueError, match="determine only 2 mode"):
        crosscheck.compare(t, y, "bspline:12", lambda_=1e-4, nharm=3)
    with pytest.raises(ValueError, match="determine only 2 mode"):
        export_r(t, y, "bspline:12", lambda_=1e-4, nharm=3, out=tmp_path / "r")
    assert not (tmp_path / "r").exists()
    # several variables: the curves of both vary in the same 2 dimensions
    with pytest.raises(ValueError, match="determine only 2 mode"):
        analysis.prepare(t, np.stack([y, 3 * y + 1], axis=2), "fourier:9", nharm=3)
    # a third shape at 1e-3 of the others is small but real data (eigenvalue ~1e-6 of the first): kept
    t, y3 = _phase_shifted_sines(0, third=1e-3)
    assert analysis.prepare(t, y3, "bspline:12", lambda_=1e-4, nharm=3).nharm == 3
    # the command line: exit 2, one line naming the nharm to use, nothing written
    pd.DataFrame(y, columns=[f"c{i}" for i in range(7)]).assign(t=t)[["t", *[f"c{i}" for i in range(7)]]].to_csv(
        tmp_path / "pts.csv", index=False, float_format="%.17g"
    )
    args = ["compare", "--curves", str(tmp_path / "pts.csv"), "--basis", "bspline:12", "--lambda", "1e-4"]
    out = ["--out", str(tmp_path / "out"), "--export-r", str(tmp_path / "r")]
    assert main([*args, "--nharm", "3", *out]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("crosscheck compare: nharm=3") and "--nharm 2" in err[0]
    assert not (tmp_path / "out").exists() and not (tmp_path / "r").exists()
    assert main([*args, "--nharm", "2", "--export-r", str(tmp_path / "r")]) == 0


def test_a_barely_determined_harmonic_is_named_in_the_r_mode_explanations() -> None:
    # a third shape at 1e-5 of the others: eigenvalue 3 is ~1e-10 of the first, above the rounding
    # level (kept), but rounding amplified by 1/gap (~2e-6) exceeds the r-mode harmonics tolerance
    def explanations(third: float, nharm: int) -> pd.Series:
        t, y = _phase_shifted_sines(1, third=third)
        spec = analysis.prepare(t, y, "bspline:12", lambda_=1e-4, nharm=nharm)
        ours = {mode: pyside.run_mocapfda(spec, mode) for mode in analysis.MODES}
        report = comparison.report_rows(spec, dict(ours["r"]), ours)  # R's side: any numbers will do here
        return report.set_index(["quantity", "mode"])["explanation"]

    noted = explanations(1e-5, 3)
    for quantity in ("harmonics", "scores", "filtered", "filtered_fpcafilter"):
        assert "smallest relative eigen-gap is" in noted[quantity, "r"] and "(harmonic 3)" in noted[quantity, "r"]
        assert "eigen-gap is" not in noted[quantity, "exact"]
    assert "eigen-gap is" not in noted["pca_values", "r"]
    rel_gap = float(noted["harmonics", "r"].split("eigen-gap is ")[1].split(" ")[0])
    assert 1e-12 < rel_gap < 1e-9
    # well separated modes (a third shape at 1e-2, nharm 3; or nharm 2): no note
    for third, nharm in ((1e-2, 3), (1e-5, 2)):
        assert not explanations(third, nharm).str.contains("eigen-gap is").any()


def test_array_fdatagrid_and_table_are_the_same_analysis() -> None:
    t, y = _curves(4, n_vars=2)
    from_array = analysis.prepare(t, y, "fourier:11", lambda_=1e-3, nharm=3)
    grid = FDataGrid(np.moveaxis(y, 1, 0), grid_points=t, coordinate_names=("a.x", "b.x"))
    from_grid = analysis.prepare(None, grid, "fourier:11", lambda_=1e-3, nharm=3)
    table = _table(t, y, ("a.x", "b.x"))
    from_table = analysis.prepare(
        None, table, "fourier:11", lambda_=1e-3, nharm=3, variables=["a.x", "b.x"], level="cycle"
    )
    np.testing.assert_array_equal(from_grid.y, from_array.y)
    assert from_grid.variables == ("a.x", "b.x")
    # the table sorts curves by their keys: same curves, possibly another order
    assert sorted(map(tuple, from_table.y[:, :, 0].T)) == sorted(map(tuple, y[:, :, 0].T))
    assert r_code_without_data(from_array) == r_code_without_data(from_table)
    assert analysis.prepare(t, y, "fourier:11", variables=["knee", "hip"]).variables == ("knee", "hip")
    with pytest.raises(ValueError, match="names 1 variable"):
        analysis.prepare(t, y, "fourier:11", variables="knee")
    with pytest.raises(ValueError, match="argvals differ"):
        analysis.prepare(t + 1, grid, "fourier:11")


def r_code_without_data(spec: analysis.Analysis) -> str:
    return rside.r_analysis_code(spec)


def test_r_code_spells_the_analysis_as_an_r_user_would() -> None:
    from mocapfda import rfda

    t, y = _curves(5)
    default = rside.r_analysis_code(analysis.prepare(t, y, "bspline:12:4", lambda_=1e-4))
    assert "create.bspline.basis(c(0.0, 100.0), 12, 4)\n" in default
    assert "fdParobj <- fdPar(basis, lambda = 0.0001)" in default
    assert "harmfdPar <- fdPar(basis)" in default and "centerfns = TRUE" in default
    # the default operator given explicitly is still R's default
    explicit = rfda.fdpar(rfda.create_bspline_basis((0, 100), 12), lambda_=1e-4)
    assert analysis.prepare(t, y, "bspline:12", lfd=explicit.lfd, lambda_=1e-4).lfd is None
    code = rside.r_analysis_code(
        analysis.prepare(
            t,
            y,
            rfda.create_bspline_basis((0, 100), norder=4, breaks=[0, 10, 50, 100]),
            lfd=3,
            lambda_=2.5,
            centerfns=False,
            harmfdpar=rfda.fdpar(rfda.create_fourier_basis((0, 100), 7), lambda_=1e-3),
        )
    )
    assert "breaks = c(0.0, 10.0, 50.0, 100.0)" in code
    assert "fdPar(basis, int2Lfd(3), 2.5)" in code
    omega2 = repr((2 * np.pi / 100) ** 2)
    assert "harmfdPar <- fdPar(harmbasis, lambda = 0.001)" in code, code
    assert "centerfns = FALSE" in code and omega2 not in code
    op = rfda.harmonic_acceleration(50.0)  # not the default of a basis on 0..100
    fourier = rside.r_analysis_code(analysis.prepare(t, y, "fourier:9", lfd=op, lambda_=1.0))
    assert f"vec2Lfd(c(0.0, {(2 * np.pi / 50) ** 2!r}, 0.0), basis$rangeval)" in fourier


# ------------------------------------------------------------------ no R


def _no_r(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(require_fda: bool = True) -> None:
        raise RUnavailable(f"R {4.2} is available but the R package fda is not installed. {INSTALL_HELP}")

    monkeypatch.setattr(rside, "get_session", refuse)  # the R side: the first to need R


def test_without_fda_compare_gives_one_error_with_install_help(monkeypatch: pytest.MonkeyPatch) -> None:
    _no_r(monkeypatch)
    t, y = _curves(6)
    with pytest.raises(RUnavailable, match=r'install.packages\("fda"\)'):
        crosscheck.compare(t, y, "bspline:12:4", lambda_=1e-4)


def test_without_fda_the_cli_says_so_and_export_still_works(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    _no_r(monkeypatch)
    t, y = _curves(7)
    table = _table(t, y, ("knee_r.flexion",))
    table.to_parquet(tmp_path / "curves.parquet")
    args = [
        "compare",
        "--curves",
        str(tmp_path / "curves.parquet"),
        "--variable",
        "knee_r.flexion",
        "--basis",
        "bspline:12:4",
        "--lambda",
        "1e-4",
        "--nharm",
        "3",
    ]
    assert main([*args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "install.packages" in err[0] and err[0].startswith("crosscheck compare:")
    assert not (tmp_path / "out").exists()
    assert main([*args, "--export-r", str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / SCRIPT_NAME).is_file()


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--variable", "knee_l.flexion"], "not in the curves table"),
        (["--variable", "knee_r.flexion", "--basis", "bspline:x"], "NBASIS must be an integer"),
        (["--variable", "knee_r.flexion", "--lambda", "-1"], "lambda_ must be a finite number >= 0"),
        ([], "choose the variable"),
        (["--variable", "knee_r.flexion", "--export-r", "{tmp}/curves.csv"], "exists and is not a folder"),
        (["--variable", "knee_r.flexion", "--export-r", ""], "--export-r is empty"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    t, y = _curves(8, n_points=9, n_curves=4)
    _table(t, y, ("knee_r.flexion",)).to_csv(tmp_path / "curves.csv", index=False)
    extra = [e.replace("{tmp}", str(tmp_path)) for e in extra]
    args = [
        "compare",
        "--curves",
        str(tmp_path / "curves.csv"),
        "--basis",
        "bspline:6",
        "--export-r",
        str(tmp_path / "r"),
        *extra,
    ]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not (tmp_path / "r").exists()


def test_exported_files_hold_the_data_and_mocapfdas_numbers_exactly(tmp_path: Path) -> None:
    t, y = _curves(9, n_vars=2)
    script = export_r(t, y, "bspline:10:4", lambda_=1e-3, nharm=2, out=tmp_path)
    back = pd.read_csv(tmp_path / "y.csv").to_numpy().reshape(y.shape, order="F")
    np.testing.assert_array_equal(back, y)
    np.testing.assert_array_equal(pd.read_csv(tmp_path / "argvals.csv")["argvals"], t)
    numbers = pd.read_csv(tmp_path / "mocapfda_numbers.csv")
    ours = pyside.run_mocapfda(analysis.prepare(t, y, "bspline:10:4", lambda_=1e-3, nharm=2), "r")
    harm = numbers.query("quantity == 'harmonics' and mode == 'r'")["value"].to_numpy()
    np.testing.assert_array_equal(harm, np.ravel(ours["harmonics"], order="F"))
    checks = pd.read_csv(tmp_path / "checks.csv")
    assert set(checks["mode"]) == {"exact", "r"}
    assert (checks.query("mode == 'r'")["tolerance"] == 1e-8).all()
    text = script.read_text()
    assert "rpy2" not in text and "library(fda)" in text and "dim(y) <- c(41, 9, 2)" in text
    assert rside.r_analysis_code(analysis.prepare(t, y, "bspline:10:4", lambda_=1e-3, nharm=2)) in text


@pytest.mark.skipif(RSCRIPT is None, reason="Rscript not installed")
def test_exported_script_without_fda_exits_2_with_the_install_hint(tmp_path: Path) -> None:
    t, y = _curves(10, n_points=11, n_curves=4)
    script = export_r(t, y, "fourier:5", nharm=1, out=tmp_path)
    env = {**os.environ, "R_LIBS_USER": str(tmp_path / "no-library")}
    done = subprocess.run([RSCRIPT, str(script)], check=False, env=env, capture_output=True, text=True, timeout=60)
    if done.returncode != 2 and "install.packages" not in done.stderr:
        pytest.skip("fda is installed in R's site library here, so it cannot be hidden")
    assert done.returncode == 2 and 'install.packages("fda")' in done.stderr


# ------------------------------------------------------------------- live


@live
@pytest.mark.live_r
@pytest.mark.parametrize(
    "basis, lam, n_vars, harm",
    [("fourier:11", 1e-2, 1, None), ("bspline:14:4", 1e-3, 1, 1e-4), ("bspline:12:4", 0.0, 3, None)],
)
def test_live_compare_on_random_curves(basis: str, lam: float, n_vars: int, harm: float | None) -> None:
    t, y = _curves(11 + n_vars, n_vars=n_vars)
    report = crosscheck.compare(t, y, basis, lambda_=lam, nharm=3, harmfdpar=harm)
    assert list(report.columns) == list(comparison.REPORT_COLUMNS)
    assert report.attrs["versions"]["fda_version"]
    compared = report.dropna(subset=["passed"])
    assert compared["passed"].all(), compared.loc[~compared["passed"]]
    r_mode = compared.query("mode == 'r'")
    assert len(r_mode) >= 9 and r_mode["max_rel_diff"].max() < 1e-9
    # exact mode really differs from R where R integrates numerically (pca.fd's inprod)
    exact = compared.query("mode == 'exact'").set_index("quantity")["max_rel_diff"]
    assert exact["harmonics"] > 1e-9
    skipped = set(report.loc[report["passed"].isna(), "quantity"])
    assert skipped == ({"filtered_fpcafilter"} if harm else set())


@live
@pytest.mark.live_r
def test_live_compare_on_rank_deficient_curves_with_the_modes_they_determine() -> None:
    # nharm=3 is refused on these rank-2 curves (above); nharm=2, the modes they determine, agrees with R
    t, y = _phase_shifted_sines(0)
    report = crosscheck.compare(t, y, "bspline:12", lambda_=1e-4, nharm=2)
    assert report["passed"].notna().all() and report["passed"].all(), report
    assert report.query("mode == 'r'")["max_rel_diff"].max() < 1e-9


@live
@pytest.mark.live_r
def test_live_cli_on_a_curves_table_writes_the_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t, y = _curves(20, n_vars=2)
    _table(t, y, ("knee_r.flexion", "hip_r.flexion")).to_parquet(tmp_path / "curves.parquet")
    rc = main(
        [
            "compare",
            "--curves",
            str(tmp_path / "curves.parquet"),
            "--variable",
            "knee_r.flexion",
            "--variable",
            "hip_r.flexion",
            "--level",
            "cycle",
            "--basis",
            "bspline:14:4",
            "--lambda",
            "1e-4",
            "--nharm",
            "4",
            "--out",
            str(tmp_path / "out"),
        ]
    )
    assert rc == 0, capsys.readouterr()
    doc = json.loads((tmp_path / "out" / "compare.json").read_text())
    assert doc["passed"] and doc["settings"]["variables"] == ["knee_r.flexion", "hip_r.flexion"]
    assert len(doc["checks"]) == 20 and doc["fda_version"]
    assert "| harmonics | r |" in (tmp_path / "out" / "compare.md").read_text()
    assert (tmp_path / "out" / "harmonics.png").stat().st_size > 1000


@live
@pytest.mark.live_r
@pytest.mark.skipif(RSCRIPT is None, reason="Rscript not installed")
def test_live_exported_script_reproduces_mocapfdas_numbers(tmp_path: Path) -> None:
    t, y = _curves(30, n_vars=2)
    script = export_r(t, y, "fourier:13", lambda_=1e-2, nharm=3, out=tmp_path / "ok")
    env = {**os.environ, "R_LIBS_USER": os.environ.get("R_LIBS_USER", "")}
    done = subprocess.run(
        [RSCRIPT, str(script)], check=False, env=env, capture_output=True, text=True, timeout=120, cwd=tmp_path
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "ALL AGREE" in done.stdout
    agreement = pd.read_csv(tmp_path / "ok" / "agreement.csv")
    assert len(agreement) == 20 and agreement.query("mode == 'r'")["max_rel_diff"].max() <= 1e-8
    # the script really checks: one number of mocapfda's changed by 1e-6 is caught
    numbers_path = tmp_path / "ok" / "mocapfda_numbers.csv"
    numbers = pd.read_csv(numbers_path)
    row = numbers.index[(numbers["quantity"] == "scores") & (numbers["mode"] == "r")][0]
    numbers.loc[row, "value"] *= 1 + 1e-6
    numbers.to_csv(numbers_path, index=False, float_format="%.17g")
    bad = subprocess.run([RSCRIPT, str(script)], check=False, env=env, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 1 and "DISAGREE: scores/r" in bad.stdout


def test_cli_exports_a_points_x_curves_csv_with_every_option(tmp_path: Path) -> None:
    t, y = _curves(12, n_points=21, n_curves=5)
    wide = pd.DataFrame(y, columns=[f"trial{i}" for i in range(5)]).assign(time=t)
    wide[["time", *wide.columns[:5]]].to_csv(tmp_path / "wide.csv", index=False, float_format="%.17g")
    rc = main(
        [
            "compare",
            "--curves",
            str(tmp_path / "wide.csv"),
            "--basis",
            "fourier:7",
            "--lambda",
            "0.5",
            "--lfd",
            "2",
            "--nharm",
            "2",
            "--harm-lambda",
            "1e-3",
            "--uncentred",
            "--export-r",
            str(tmp_path / "r"),
        ]
    )
    assert rc == 0
    np.testing.assert_array_equal(pd.read_csv(tmp_path / "r" / "y.csv").to_numpy(), y)
    assert list(pd.read_csv(tmp_path / "r" / "y.csv").columns) == [f"trial{i}" for i in range(5)]
    text = (tmp_path / "r" / SCRIPT_NAME).read_text()
    assert "fdPar(basis, int2Lfd(2), 0.5)" in text and "harmfdPar <- fdPar(basis, lambda = 0.001)" in text
    assert "centerfns = FALSE" in text
    # with a harmonic penalty FPCAFilter (which has none) is not part of the comparison
    assert "filtered_fpcafilter" not in set(pd.read_csv(tmp_path / "r" / "checks.csv")["quantity"])
