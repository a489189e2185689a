"""Comparing mocapfda's arrays with what R handed back through rpy2 (shared by the live demo tests)."""

from __future__ import annotations

from typing import Any

import numpy as np

from crosscheck.agreement import max_rel_diff

__all__ = ["rel_to_r"]


def rel_to_r(ours: Any, theirs: Any) -> float:
    """``max |ours - theirs| / max |theirs|``, R's array read in R's (column-major) order.

    rpy2 may hand an R array back flattened or with another shape: it is read into ours' shape in
    column-major order, then compared by :func:`crosscheck.agreement.max_rel_diff`.
    """
    a = np.asarray(ours, dtype=float)
    b = np.asarray(theirs, dtype=float)
    assert a.size == b.size, (a.shape, b.shape)
    return max_rel_diff(a, b if b.shape == a.shape else b.reshape(a.shape, order="F"))
