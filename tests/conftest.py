"""Suite-wide fixtures."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest


@pytest.fixture(autouse=True)
def _loader_path_as_before() -> Iterator[None]:
    """Give every test the ``LD_LIBRARY_PATH`` it started with.

    Tests that import rpy2 directly (to ask R something) let it prepend R's
    library directories; on Debian those hold the system libpython, and any
    Python subprocess a later test starts (the CLI, the vignette kernels) would
    then load it and find no site-packages. ``crosscheck.rbridge`` restores
    the variable itself; this covers the direct imports.
    """
    before = os.environ.get("LD_LIBRARY_PATH")
    yield
    if before is None:
        os.environ.pop("LD_LIBRARY_PATH", None)
    else:
        os.environ["LD_LIBRARY_PATH"] = before
