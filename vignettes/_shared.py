"""Simulations two pages need, computed once and cached on disk, so a split page costs nothing twice.

Each page runs in its own kernel, so an in-memory cache cannot be shared; the arrays go to an
``.npz`` file (no pickle: every field is an array or a number) under ``build/vignette-cache/`` of
the checkout, or the folder named by ``MOCAPFDA_VIGNETTE_CACHE``. The key holds the arguments and a
hash of every ``mocapfda`` source file, numpy's version and Python's, so an edit to the package can
never be answered with a stale result; a missing or unreadable file is simply recomputed.

Examples
--------
>>> from vignettes._shared import cache_key
>>> cache_key("robot_arm", 2.0, 10, 0) == cache_key("robot_arm", 2.0, 10, 0)
True
>>> cache_key("robot_arm", 2.0, 10, 0) == cache_key("robot_arm", 2.0, 10, 1)
False
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import platform
from functools import cache
from pathlib import Path

import numpy as np

import mocapfda
from mocapfda.experiments.robot_arm import RobotArmCurves, robot_arm_session_curves

CACHE_ENV = "MOCAPFDA_VIGNETTE_CACHE"
_ROOT = Path(__file__).resolve().parents[1]


@cache
def _source_hash() -> str:
    package = Path(mocapfda.__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        h.update(str(path.relative_to(package)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def cache_key(*parts: object) -> str:
    """A file-name-safe key of ``parts`` and the code that computes them."""
    text = "|".join(map(repr, parts)) + f"|{_source_hash()}|numpy {np.__version__}|python {platform.python_version()}"
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def cache_dir() -> Path:
    """``$MOCAPFDA_VIGNETTE_CACHE`` or ``build/vignette-cache`` of the checkout."""
    chosen = os.environ.get(CACHE_ENV)
    return Path(chosen) if chosen else _ROOT / "build" / "vignette-cache"


def robot_arm_curves(radius_cm: float, n_sessions: int, seed: int) -> RobotArmCurves:
    """``robot_arm_session_curves(radius_cm, n_sessions=n_sessions, seed=seed)``, cached on disk."""
    path = cache_dir() / f"robot_arm_{cache_key('robot_arm', float(radius_cm), int(n_sessions), int(seed))}.npz"
    names = [f.name for f in dataclasses.fields(RobotArmCurves)]
    try:
        with np.load(path, allow_pickle=False) as stored:
            return RobotArmCurves(**{n: stored[n] if stored[n].ndim else stored[n].item() for n in names})
    except (OSError, KeyError, ValueError):  # not there yet, or not readable: compute it
        pass
    curves = robot_arm_session_curves(radius_cm, n_sessions=n_sessions, seed=seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_suffix(f".{os.getpid()}.tmp.npz")
    np.savez(partial, **{n: np.asarray(getattr(curves, n)) for n in names})
    partial.replace(path)  # atomic: a page running at the same time never reads half a file
    return curves
