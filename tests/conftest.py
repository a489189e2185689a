"""Suite-wide rules: live R tests that skip fail in CI, and every vignette run is a slow test.

With MOCAPFDA_REQUIRE_LIVE_R=1 (set by .ci/run) a live R test that skips is a failure.

Live R tests skip, with the reason, where R's fda is not installed, so that the suite runs anywhere. CI
installs fda, and there a skip means the live checks silently stopped running: this turns it into a failure.
"""

from __future__ import annotations

import os

import pytest

_R_SKIPS = ("R package fda not available", "R cannot be loaded", "Rscript not installed")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):  # noqa: ANN001, ANN201 - pytest's hook signature
    outcome = yield
    report = outcome.get_result()
    if os.environ.get("MOCAPFDA_REQUIRE_LIVE_R") != "1" or not report.skipped:
        return
    reason = str(report.longrepr[-1]) if isinstance(report.longrepr, tuple) else str(report.longrepr)
    if "live_r" in item.keywords or any(s in reason for s in _R_SKIPS):
        report.outcome = "failed"
        report.longrepr = f"MOCAPFDA_REQUIRE_LIVE_R=1 but this live R test skipped: {reason}"


def pytest_collection_modifyitems(config, items):  # noqa: ANN001, ANN201 - pytest's hook signature
    # A vignette executes a whole tutorial (10-50 s each): slow by nature, so `-m "not slow"` (the
    # development run, DEVELOPERS.md) leaves them to CI, which runs everything.
    for item in items:
        if item.path.name.startswith("test_vignettes"):
            item.add_marker(pytest.mark.slow)
