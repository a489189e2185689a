"""What the two R pages share: is R live here, the recorded fixtures otherwise, and one difference measure.

``validating_against_r.py`` (the tutorial) and ``parity_harness.py`` (every case of the harness) both
run R live through the ``crosscheck`` harness when R and fda load, and otherwise use the R outputs
recorded by the same harness; :func:`r_live` decides once and prints which, so nothing is skipped
silently. ``MOCAPFDA_VIGNETTE_R=off`` shows the recorded path on a machine with R.

Examples
--------
>>> from vignettes._rside import max_rel_diff
>>> max_rel_diff([1.0, 2.0], [1.0, 2.5])
0.2
"""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import ArrayLike

R_ENV = "MOCAPFDA_VIGNETTE_R"


def forced_off() -> bool:
    """True when ``MOCAPFDA_VIGNETTE_R=off`` asks for the recorded path even where R is installed."""
    return os.environ.get(R_ENV, "").lower() == "off"


def r_live() -> tuple[bool, str]:
    """(live, why): whether R with fda runs here, announced in one printed line either way."""
    from crosscheck.rbridge import r_status
    from crosscheck.store import load_fixtures

    if forced_off():
        live, why = False, f"{R_ENV}=off was set"
    else:
        live, why = r_status(require_fda=True)
    if live:
        print(f"R is live here: {why}")
    else:
        fixtures = load_fixtures()
        print(
            f"skipped: live R ({why.split('. ')[0]}); showing the recorded fixtures instead "
            f"(R {fixtures.versions['r_version']}, fda {fixtures.versions['fda_version']}, recorded {fixtures.recorded})"
        )
    return live, why


def max_rel_diff(ours: ArrayLike, theirs: ArrayLike) -> float:
    """max |ours - theirs| / max |theirs|: one number per quantity, stable next to zero entries."""
    a, b = np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float)
    scale = np.max(np.abs(b))
    return float(np.max(np.abs(a - b)) / (scale if scale > 0 else 1.0))
