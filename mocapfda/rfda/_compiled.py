"""The optional compiled kernels (``_kernels.c``) and the choice between them and numpy.

``setup.py`` builds ``mocapfda.rfda._kernels`` when a C compiler is at hand at
install time; without one the package installs and runs its numpy paths, which
give the same numbers to rounding (``tests/test_rfda_one_pass.py`` compares
the two). ``MOCAPFDA_KERNEL=numpy`` selects the numpy paths even when the
kernels are built, to compare the two or to rule the kernels out.
"""

from __future__ import annotations

import os
from types import ModuleType

try:
    from . import _kernels as _built  # type: ignore[attr-defined]  # a C extension: no stub
except ImportError:  # pragma: no cover - an install without a C compiler
    _built = None

__all__ = ["kernel_name", "kernels", "unit_stride_columns"]


def kernels() -> ModuleType | None:
    """The compiled kernels module, or ``None`` when the numpy paths are to run.

    Raises
    ------
    ValueError
        ``MOCAPFDA_KERNEL`` is set to something other than ``c`` or ``numpy``.
    RuntimeError
        ``MOCAPFDA_KERNEL=c`` but the kernels were not built.
    """
    choice = os.environ.get("MOCAPFDA_KERNEL", "").strip().lower()
    if choice not in ("", "c", "numpy"):
        raise ValueError(f"MOCAPFDA_KERNEL must be 'c' or 'numpy' (or unset); got {choice!r}")
    if choice == "c" and _built is None:
        raise RuntimeError(
            "MOCAPFDA_KERNEL=c, but mocapfda was installed without its C kernels (no C compiler at install "
            "time); reinstall with one, or unset MOCAPFDA_KERNEL to use the numpy paths"
        )
    return None if choice == "numpy" else _built


def kernel_name() -> str:
    """``"c"`` when smooth_basis and pca_fd run the compiled kernels, else ``"numpy"``.

    Examples
    --------
    >>> kernel_name() in ("c", "numpy")
    True
    """
    return "numpy" if kernels() is None else "c"


def unit_stride_columns(a: object) -> bool:
    """Whether a 2-D float64 array has the layout the kernels read: unit stride along its columns (axis 1).

    Its rows may be any whole, non-negative number of float64 apart (a block of
    columns of a larger array qualifies); anything else takes the numpy path.
    """
    import numpy as np

    if not isinstance(a, np.ndarray) or a.ndim != 2 or a.dtype != np.float64:
        return False
    rows, cols = a.strides
    return cols == a.itemsize and rows >= 0 and rows % a.itemsize == 0
