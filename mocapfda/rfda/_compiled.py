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

    By default the kernels run where they are built and the CPU has AVX-512:
    they hold 64-byte vectors, which other CPUs emulate (an SSE2 or AVX2 build
    measured 10-40x slower than the numpy path). ``MOCAPFDA_KERNEL=c`` runs
    them anyway, ``MOCAPFDA_KERNEL=numpy`` never.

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
    if choice == "numpy":
        return None
    if choice == "c":
        if _built is None:
            raise RuntimeError(
                "MOCAPFDA_KERNEL=c, but mocapfda was installed without its C kernels (no C compiler at install "
                "time); reinstall with one, or unset MOCAPFDA_KERNEL to use the numpy paths"
            )
        return _built
    return _built if _built is not None and bool(getattr(_built, "avx512", False)) else None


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
    columns of a larger array qualifies), and it must be aligned; anything else
    takes the numpy path.
    """
    import numpy as np

    if not isinstance(a, np.ndarray) or a.ndim != 2 or a.dtype != np.float64:
        return False
    rows, cols = a.strides
    # aligned: the kernels load float64 from it (numpy exports an unaligned array as "=d", which they refuse)
    return a.flags.aligned and cols == a.itemsize and rows >= 0 and rows % a.itemsize == 0
