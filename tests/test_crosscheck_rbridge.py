"""The rpy2 bridge against base R (runs on CI, where R is installed without fda).

Expected values come from numpy/scipy/scikit-fda computed here, never from the
bridge itself.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from crosscheck import rbridge
from crosscheck.rbridge import (
    INSTALL_HELP,
    RError,
    RUnavailable,
    RWarning,
    get_session,
    r_status,
)

R_OK, R_WHY = r_status(require_fda=False)
needs_r = pytest.mark.skipif(not R_OK, reason=f"R cannot be loaded through rpy2: {R_WHY}")


def _run_python(code: str, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """``python -c code`` from the repository root in a fresh interpreter with ``env``."""
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=Path(__file__).resolve().parents[1],
        env=env,
    )


def test_install_help_names_every_piece() -> None:
    for piece in (
        "r-base-core",
        'install.packages("fda")',
        "rpy2==3.5.17",
        "R >= 4.5",
        "--mode fixtures",
    ):
        assert piece in INSTALL_HELP


def test_missing_rpy2_is_one_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    # a None entry in sys.modules makes `import rpy2` raise ImportError
    monkeypatch.setitem(sys.modules, "rpy2", None)
    with pytest.raises(RUnavailable, match=r"rpy2 could not be imported.*r-base-core.*rpy2==3\.5\.17"):
        rbridge._import_rpy2()


@needs_r
def test_missing_r_package_says_how_to_install() -> None:
    session = get_session(require_fda=False)
    with pytest.raises(RUnavailable, match=r'install\.packages\("notAnInstalledPkg123"\)'):
        rbridge._require_package(session._robjects, "notAnInstalledPkg123", session.versions.r)
    with pytest.raises(ValueError, match="not an R package name"):
        rbridge._require_package(session._robjects, "x); system('ls')", session.versions.r)


@needs_r
def test_missing_r_package_names_rs_libraries_and_how_to_point_r_at_another(tmp_path: Path) -> None:
    """A package installed in a library R does not search is "not installed" to R: say where R looked.

    In a fresh interpreter (R reads R_LIBS_USER only when it starts) with R_LIBS_USER set to an
    empty library, the message lists that library among R's .libPaths() and says how to point R at
    the library that holds the package, besides the install help.
    """
    import os

    library = tmp_path / "my-R-library"
    library.mkdir()
    code = (
        "from crosscheck import rbridge\n"
        "s = rbridge.get_session(require_fda=False)\n"
        "try:\n"
        "    rbridge._require_package(s._robjects, 'notAnInstalledPkg123', s.versions.r)\n"
        "except rbridge.RUnavailable as exc:\n"
        "    print(exc)\n"
    )
    env = {**os.environ, "R_LIBS_USER": str(library)}
    proc = _run_python(code, env)
    assert proc.returncode == 0, proc.stderr
    message = proc.stdout
    assert "notAnInstalledPkg123 is not installed in the libraries R searches" in message
    listed = message.split(".libPaths(): ", 1)[1].split(";", 1)[0].split(", ")
    assert str(library.resolve()) in [str(Path(p).resolve()) for p in listed]
    assert "R_LIBS_USER=/path/to/that/library" in message and ".libPaths() in ~/.Rprofile" in message
    assert 'install.packages("notAnInstalledPkg123")' in message and INSTALL_HELP in message


@needs_r
def test_versions_are_reported() -> None:
    import rpy2

    v = get_session(require_fda=False).versions
    assert v.rpy2 == rpy2.__version__
    major, minor, *_ = v.r.split(".")
    assert int(major) >= 4 and minor.isdigit()
    assert set(v.as_dict()) == {"r_version", "fda_version", "rpy2_version"}


@needs_r
def test_arrays_round_trip_with_r_layout() -> None:
    rng = np.random.default_rng(4)
    cube = rng.normal(size=(3, 4, 2))
    out = get_session(require_fda=False)("function(a) list(d = dim(a), v = a[2, 3, 1], s = a * 2)", cube)
    assert out["d"].tolist() == [3, 4, 2]
    assert out["v"][0] == cube[1, 2, 0]
    np.testing.assert_array_equal(out["s"], 2 * cube)


@needs_r
def test_r_warning_becomes_python_warning_with_r_message() -> None:
    f = get_session(require_fda=False).function('function(x) { warning("x is suspicious: ", x); x + 1 }')
    with pytest.warns(RWarning, match="x is suspicious: 3"):
        out = f(3.0)
    assert out[0] == 4.0


@needs_r
def test_r_messages_and_console_output_become_warnings_not_console_lines(
    capfd: pytest.CaptureFixture[str], caplog: pytest.LogCaptureFixture
) -> None:
    f = get_session(require_fda=False).function(
        'function(x) { message("fitting ", x); cat("progress 50%\\n"); print("done"); x * 2 }'
    )
    with pytest.warns(RWarning) as record:
        out = f(2.0)
    assert out[0] == 4.0
    texts = [str(w.message) for w in record]
    assert "R message: fitting 2" in texts
    assert any(t.startswith("R console:") and "progress 50%" in t and "done" in t for t in texts)
    captured = capfd.readouterr()
    assert "R[write to console]" not in captured.out + captured.err + caplog.text
    assert "progress" not in captured.out + captured.err


@needs_r
def test_r_error_becomes_exception_with_r_message() -> None:
    f = get_session(require_fda=False).function('function(k) if (k > 1) stop("k must be <= 1, got ", k) else k')
    assert f(1.0)[0] == 1.0
    with pytest.raises(RError, match="k must be <= 1, got 2"):
        f(2.0)


@needs_r
def test_bad_code_is_reported() -> None:
    session = get_session(require_fda=False)
    with pytest.raises(TypeError, match="does not evaluate to a function"):
        session.function("1 + 1")
    with pytest.raises(RError, match="could not evaluate"):
        session.function("function(x) {")
    with pytest.raises(TypeError, match="non-empty string"):
        session.function("")


@needs_r
def test_concurrent_calls_are_serialised_and_correct() -> None:
    from concurrent.futures import ThreadPoolExecutor

    f = get_session(require_fda=False).function("function(x) sum(x * x)")
    rng = np.random.default_rng(8)
    vectors = [rng.normal(size=1000) for _ in range(24)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        got = list(pool.map(lambda v: float(f(v)[0]), vectors))
    np.testing.assert_allclose(got, [float(v @ v) for v in vectors], rtol=1e-13)


@needs_r
def test_no_global_numpy_conversion_is_left_active() -> None:
    # the bridge must not activate numpy2ri globally: outside it, R vectors stay rpy2 objects
    import rpy2.robjects as ro

    get_session(require_fda=False)("function(x) x", np.arange(3.0))
    assert not isinstance(ro.r("c(1, 2)"), np.ndarray)


_BREAKS = np.array([0.0, 0.1, 0.35, 0.5, 0.8, 1.0])


def _skfda_and_r(order: int, deriv: int, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from skfda.representation.basis import BSplineBasis

    from crosscheck.rside import r_spline_design

    basis = BSplineBasis((0.0, 1.0), order=order, knots=_BREAKS)
    fun = basis.derivative(order=deriv) if deriv else basis
    ours = fun(x)[:, :, 0].T  # (n_points, n_basis), R's layout
    knots = np.r_[[0.0] * (order - 1), _BREAKS, [1.0] * (order - 1)]
    return ours, r_spline_design(knots, x, order, deriv)


@needs_r
@pytest.mark.parametrize(("order", "deriv"), [(o, d) for o in (2, 3, 4, 5) for d in range(min(o, 3))])
def test_bspline_values_match_r_splinedesign(order: int, deriv: int) -> None:
    x = np.concatenate([np.linspace(0.0, 1.0, 37), _BREAKS])
    if deriv == order - 1:
        # piecewise-constant derivative: the right end is pinned separately below
        x = x[x < 1.0]
    ours, theirs = _skfda_and_r(order, deriv, x)
    assert theirs.shape == ours.shape
    scale = max(1.0, float(np.abs(theirs).max()))
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-12 * scale)


@needs_r
@pytest.mark.parametrize("order", [2, 3, 4])
def test_highest_derivative_at_right_end_differs_from_splinedesign(order: int) -> None:
    # Found with this harness: at the right end point, for the piecewise-constant
    # derivative of order (order - 1), scikit-fda returns the left limit while
    # splines::splineDesign returns zeros. Just inside the end both agree.
    x = np.array([1.0 - 1e-9, 1.0])
    ours, theirs = _skfda_and_r(order, order - 1, x)
    np.testing.assert_allclose(ours[0], theirs[0], rtol=1e-6)
    np.testing.assert_allclose(ours[1], ours[0], rtol=1e-6)  # left limit
    np.testing.assert_array_equal(theirs[1], 0.0)
    assert np.abs(ours[1]).max() > 1.0


@needs_r
def test_symmetric_eigen_matches_numpy() -> None:
    from crosscheck.rside import r_symmetric_eigen

    rng = np.random.default_rng(11)
    a = rng.normal(size=(7, 7))
    m = a @ a.T + np.diag(np.arange(7.0))
    r = r_symmetric_eigen(m)
    w, v = np.linalg.eigh(m)
    w, v = w[::-1], v[:, ::-1]  # R orders eigenvalues decreasingly
    np.testing.assert_allclose(r["values"], w, rtol=1e-12)
    # eigenvectors are defined up to sign: compare |v' v_R| with the identity
    np.testing.assert_allclose(np.abs(v.T @ r["vectors"]), np.eye(7), atol=1e-10)
    with pytest.raises(ValueError, match="square"):
        r_symmetric_eigen(np.ones((2, 3)))


def test_python_children_still_work_after_r_is_loaded() -> None:
    """rpy2 prepends R's library path (with the system libpython on Debian) to LD_LIBRARY_PATH.

    The bridge restores it, so a Python process started after R loaded (the
    CLI, a vignette kernel, the bench's memory probe) finds its own libpython
    and site-packages. Checked in a fresh interpreter, where rpy2 really
    starts R.
    """
    import os

    code = (
        "import os, subprocess, sys\n"
        "before = os.environ.get('LD_LIBRARY_PATH')\n"
        "from crosscheck import rbridge\n"
        "try:\n"
        "    rbridge._import_rpy2()\n"
        "except rbridge.RUnavailable:\n"
        "    pass\n"
        "assert os.environ.get('LD_LIBRARY_PATH') == before, os.environ.get('LD_LIBRARY_PATH')\n"
        "sys.exit(subprocess.run([sys.executable, '-c', 'import numpy']).returncode)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    proc = _run_python(code, env)
    assert proc.returncode == 0, proc.stderr


@needs_r
def test_r_prints_warnings_at_once_so_none_wait_for_the_end_of_the_run() -> None:
    # with R's default warn = 0, a warning raised outside a captured call (e.g. by library())
    # is deferred and printed as "Warning messages:" when the process ends, past pytest's capture
    warn = get_session(require_fda=False)("function() getOption('warn')")
    assert float(np.asarray(warn).ravel()[0]) == 1.0
