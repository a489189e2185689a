"""The wheel carries crosscheck: built, installed into a fresh venv outside the repository, imported there.

Slow-ish (a wheel build and a venv, ~10 s): marked ``slow``. The venv sees
the dependencies already installed (numpy, scikit-fda, rpy2...) and gets the
wheel with ``--no-deps``, so nothing is downloaded; the test runs from a
directory outside the repository so the import can only come from the wheel.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import site
import subprocess
import sys
import venv
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]

_PROBE = """
import json, sys, tempfile
import numpy as np
import crosscheck, crosscheck.agreement, crosscheck.store
from crosscheck.store import load_fixtures
fx = load_fixtures()  # the recorded R outputs travel as package data
t = np.linspace(0, 1, 21)
y = np.sin(2 * np.pi * np.outer(t, [1.0, 1.2, 0.8, 1.1]))
script = crosscheck.export_r(t, y, "fourier:5", nharm=1, out=tempfile.mkdtemp())
from pathlib import Path
here = Path(crosscheck.__file__).parent
files = sorted(str(p.relative_to(here)) for p in (here / "fixtures").rglob("*") if p.is_file())
import mocapfda
print(json.dumps({"file": crosscheck.__file__, "fixtures": sorted(fx.cases), "files": files,
                  "callable": callable(crosscheck.compare), "script": script.name,
                  "mocapfda": mocapfda.__file__}))
"""


def _run(args: list[str], cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(args, check=False, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"{args}: {done.stdout}\n{done.stderr}"
    return done


def _can_build_offline() -> bool:
    # --no-build-isolation builds with this interpreter's setuptools (and wheel, for
    # setuptools < 70.1) instead of downloading them
    return all(importlib.util.find_spec(m) is not None for m in ("setuptools", "wheel"))


def _wheel_in_venv(tmp_path: Path) -> tuple[Path, Path, dict[str, str], Path]:
    """Build the wheel from a copy of the checkout, install it into a fresh venv: (venv, its python, env, wheel)."""
    # build from a copy so the worktree gets no build/ or egg-info litter
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.so", "*.pyd")
    for package in ("mocapfda", "crosscheck"):
        shutil.copytree(ROOT / package, src / package, ignore=ignore)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    _run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(tmp_path / "dist"),
            str(src),
        ],
        cwd=tmp_path,
        env=env,
    )
    (wheel,) = (tmp_path / "dist").glob("mocapfda-*.whl")

    target = tmp_path / "venv"
    venv.EnvBuilder(system_site_packages=False, with_pip=False).create(target)
    python = target / "bin" / "python"
    # the dependencies (and pip) come from this interpreter's site-packages, listed
    # *after* the venv's own, so crosscheck and mocapfda can only come from the wheel;
    # a plain path line does not run the .pth files there (no editable installs, whose
    # finder would serve this checkout's modules)
    (own_site,) = target.glob("lib/python*/site-packages")
    (own_site / "outer.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    base_pip = [str(python), "-m", "pip"]
    # --ignore-installed: when this interpreter already has mocapfda installed (as CI's
    # install leaves it), pip would call the wheel "already satisfied" and skip it;
    # this installs into the venv without touching the outer copy
    _run([*base_pip, "install", "--no-deps", "--ignore-installed", "-q", str(wheel)], cwd=tmp_path, env=env)
    return target, python, env, wheel


@pytest.mark.skipif(
    not _can_build_offline(),
    reason="setuptools/wheel not installed here; building the wheel would download them",
)
def test_installed_wheel_carries_crosscheck_and_its_fixtures(tmp_path: Path) -> None:
    target, python, env, wheel = _wheel_in_venv(tmp_path)
    # one engine, pure Python over numpy: the same wheel for every CPU and platform
    assert wheel.name.endswith("-py3-none-any.whl"), wheel.name
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    done = _run([str(python), "-c", _PROBE], cwd=outside, env=env)
    found = json.loads(done.stdout.strip().splitlines()[-1])
    assert Path(found["file"]).is_relative_to(target), found["file"]
    assert "robot1cm_fourier21_lam0" in found["fixtures"] and found["callable"]
    # every recorded fixture of the repository travels in the wheel (subfolders too)
    fixtures = ROOT / "crosscheck"
    expected = sorted(str(p.relative_to(fixtures)) for p in (fixtures / "fixtures").rglob("*") if p.is_file())
    assert found["files"] == expected
    assert found["script"] == "compare_with_mocapfda.R"
    assert Path(found["mocapfda"]).is_relative_to(target), found["mocapfda"]
    helped = _run([str(python), "-m", "crosscheck", "compare", "--help"], cwd=outside, env=env)
    assert "--export-r" in helped.stdout
