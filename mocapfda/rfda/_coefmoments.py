"""The coefficient moments that smooth_basis's compiled pass takes, kept for pca_fd.

``pca_fd`` needs the mean and second moment of the coefficient vectors. Where
``smooth_basis`` runs its compiled kernel it forms them in the same pass as
the coefficients, while each chunk of them is still in cache (see
``_kernels.c``), and :func:`remember` keeps them beside the coefficient array;
``pca_fd`` then skips its own pass over the coefficients (:func:`recall`).

They stay valid because the array cannot change: ``smooth_basis``'s
coefficients are read-only (:func:`freeze`), and :func:`recall` answers only
for the very array they were taken from, while it and its base are still
read-only. Any other array (a copy, a slice, a new object with new values)
gets ``None``, and pca_fd takes its own pass.
"""

from __future__ import annotations

import threading
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["CoefMoments", "freeze", "recall", "remember"]


@dataclass(frozen=True)
class CoefMoments:
    """Moments of ``n`` coefficient vectors ``c``, shifted by a pilot mean ``s``.

    ``sums = sum (c - s)`` and ``gram = sum (c - s)(c - s)'`` (full, symmetric):
    the shift keeps the centred moments exact to rounding where the mean is
    large against the spread (see ``_pca._moments``).
    """

    shift: NDArray[np.float64]
    sums: NDArray[np.float64]
    gram: NDArray[np.float64]
    n: int

    @classmethod
    def from_blocks(
        cls,
        shift: NDArray[np.float64],
        sums: NDArray[np.float64],
        grams: NDArray[np.float64],
        n: int,
        lower: bool = False,
    ) -> CoefMoments:
        """The moments from per-block partial sums (blocks, K) and Gram matrices (blocks, K, K), added in block order.

        ``lower``: each Gram matrix holds its lower triangle only (the compiled kernels').
        """
        gram = grams.sum(axis=0)
        if lower:
            gram = np.tril(gram) + np.tril(gram, -1).T
        return cls(shift, sums.sum(axis=0), gram, n)

    def mean_and_second(self, centred: bool) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(mean, second moment / N): centred ``sum (c - m)(c - m)' / N``, or uncentred ``sum c c' / N``."""
        d = self.sums / self.n
        second = self.gram / self.n
        if centred:
            second = second - np.outer(d, d)
        else:  # c c' = (c - s)(c - s)' + (c - s) s' + s (c - s)' + s s'
            second = second + np.outer(d, self.shift) + np.outer(self.shift, d) + np.outer(self.shift, self.shift)
        return self.shift + d, second


# id(array) -> (weak reference to the array, its moments); an entry goes with its array
_KNOWN: dict[int, tuple[weakref.ref[NDArray[np.float64]], CoefMoments]] = {}
_LOCK = threading.Lock()


def freeze(a: NDArray[np.float64]) -> None:
    """Make ``a`` and every array it is a view of read-only, so that no write can reach its values."""
    node: object = a
    while isinstance(node, np.ndarray):
        node.flags.writeable = False
        node = node.base


def remember(coefs: NDArray[np.float64], moments: CoefMoments) -> None:
    """Keep ``moments`` for the rows of ``coefs`` (N, K), and make ``coefs`` read-only."""
    if coefs.ndim != 2 or coefs.shape[0] != moments.n or coefs.shape[1] != moments.sums.size:
        raise ValueError(f"moments of {moments.n} x {moments.sums.size} coefficients do not fit {coefs.shape}")
    freeze(coefs)
    key = id(coefs)

    def forget(_: object) -> None:
        with _LOCK:
            entry = _KNOWN.get(key)
            if entry is not None and entry[0]() is None:
                del _KNOWN[key]

    with _LOCK:
        _KNOWN[key] = (weakref.ref(coefs, forget), moments)


def recall(coefs: object) -> CoefMoments | None:
    """The moments kept for this very array, while it and its base are read-only; else ``None``."""
    with _LOCK:
        entry = _KNOWN.get(id(coefs))
    if entry is None or entry[0]() is not coefs:
        return None
    node: object = coefs
    while isinstance(node, np.ndarray):
        if node.flags.writeable:  # made writeable again: its values may have changed
            return None
        node = node.base
    return entry[1]
