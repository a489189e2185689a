"""The smoothing + f-PCA benchmark cases, one callable per library.

Every library gets the same job, built to mean the same thing:

* the same data (generated once per size, :func:`crosscheck.bench_data.make_curves`);
* the same basis: 21 Fourier functions of period 1 on ``[0, 1]`` or 30 cubic
  B-splines with equally spaced knots on ``[0, 1]`` (scikit-fda's
  ``FourierBasis`` / ``BSplineBasis`` span exactly R's ``create.fourier.basis``
  / ``create.bspline.basis``; their normalisations may differ, which changes
  no fitted curve and no f-PCA result, because the penalised least-squares fit
  and the functional eigenproblem depend on the span only);
* the same roughness penalty and ``lambda`` > 0: R's default operators,
  harmonic acceleration ``(2 pi)^2 D + D^3`` for Fourier and ``D^2`` for
  cubic B-splines;
* the same f-PCA: 4 harmonics of the centred curves, no penalty on the
  harmonics (R's ``pca.fd`` default), scores included.

What is timed (per call, see :mod:`crosscheck.bench_timing`):

* mocapfda: ``fdpar`` + ``smooth_basis(..., inprod="exact")`` + ``pca_fd`` on
  the ``(n_points, n_curves)`` array (its one engine: numpy over BLAS);
* scikit-fda: ``FDataGrid`` construction from the ``(n_curves, n_points)``
  array + ``BasisSmoother(...).fit_transform`` + ``FPCA(4).fit_transform``;
* R fda: ``fdPar`` + ``smooth.basis`` + ``pca.fd``, timed inside R (see
  :mod:`crosscheck.bench_r`), so moving the array into R is not charged.

Basis objects are built once, untimed, in every library (microseconds).

Examples
--------
>>> from crosscheck.bench_data import make_curves
>>> from crosscheck.bench_fda import FDA_CASES, skfda_callable
>>> case = FDA_CASES[0]
>>> values = skfda_callable(case, make_curves(30, seed=0))()
>>> values.shape
(4,)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from crosscheck.bench_data import Curves

__all__ = [
    "FDA_CASES",
    "FdaCase",
    "band_floor_callable",
    "floor_callable",
    "mocapfda_callable",
    "read_floor_callable",
    "rel_diff",
    "skfda_callable",
]


@dataclass(frozen=True)
class FdaCase:
    """One smoothing + f-PCA configuration.

    Attributes
    ----------
    name : str
        Case name used in ``bench.json``.
    kind : {"fourier", "bspline"}
        Basis family.
    nbasis : int
        Number of basis functions.
    lambda_ : float
        Smoothing parameter (> 0), for time in cycles on ``[0, 1]``.
    nharm : int
        Number of harmonics.
    norder : int
        B-spline order (4 = cubic); unused for Fourier.
    """

    name: str
    kind: Literal["fourier", "bspline"]
    nbasis: int
    lambda_: float
    nharm: int = 4
    norder: int = 4

    @property
    def label(self) -> str:
        """Human-readable description for the report."""
        if self.kind == "fourier":
            return f"Fourier {self.nbasis}, harmonic acceleration, lambda={self.lambda_:g}"
        return f"cubic B-spline {self.nbasis}, D^2, lambda={self.lambda_:g}"

    def skfda_basis(self) -> Any:
        """The scikit-fda basis spanning R's basis on ``[0, 1]``."""
        from skfda.representation.basis import BSplineBasis, FourierBasis

        if self.kind == "fourier":
            return FourierBasis(domain_range=(0.0, 1.0), n_basis=self.nbasis, period=1.0)
        return BSplineBasis(domain_range=(0.0, 1.0), n_basis=self.nbasis, order=self.norder)

    def skfda_operator(self) -> Any:
        """R's default roughness operator as a scikit-fda operator."""
        from skfda.misc.operators import LinearDifferentialOperator

        if self.kind == "fourier":
            # harmonic acceleration: weights of D^0 .. D^3, omega = 2 pi / period
            return LinearDifferentialOperator(weights=[0.0, (2 * np.pi) ** 2, 0.0, 1.0])
        return LinearDifferentialOperator(self.norder - 2)


# Measured with R's smooth.basis on these curves, lambda gives about 15
# (Fourier, of 21) and 12 (B-spline, of 30) effective degrees of freedom:
# real smoothing, far from both interpolation and the penalty's null space.
FDA_CASES: tuple[FdaCase, ...] = (
    FdaCase(name="fourier21", kind="fourier", nbasis=21, lambda_=1e-8),
    FdaCase(name="bspline30", kind="bspline", nbasis=30, lambda_=1e-4),
)


def _mocapfda_basis(case: FdaCase) -> Any:
    """mocapfda's R-meaning basis helper when it exists, else scikit-fda's class."""
    from mocapfda import rfda

    if case.kind == "fourier" and hasattr(rfda, "create_fourier_basis"):
        return rfda.create_fourier_basis((0.0, 1.0), case.nbasis)
    if case.kind == "bspline" and hasattr(rfda, "create_bspline_basis"):
        return rfda.create_bspline_basis((0.0, 1.0), case.nbasis, case.norder)
    return case.skfda_basis()


def mocapfda_callable(case: FdaCase, curves: Curves) -> Callable[[], NDArray[np.float64]]:
    """Zero-argument callable: mocapfda ``smooth_basis`` + ``pca_fd`` (exact mode).

    Returns the first ``nharm`` eigenvalues (R's ``values``, divided by N).
    """
    from mocapfda.rfda import fdpar, pca_fd, smooth_basis

    basis = _mocapfda_basis(case)
    argvals, y = curves.argvals, curves.y

    def fit_and_pca() -> NDArray[np.float64]:
        fit = smooth_basis(argvals, y, fdpar(basis, lambda_=case.lambda_), inprod="exact")
        pca = pca_fd(fit.fd, nharm=case.nharm, centerfns=True)
        return np.asarray(pca.values[: case.nharm], dtype=float)

    return fit_and_pca


def skfda_callable(case: FdaCase, curves: Curves) -> Callable[[], NDArray[np.float64]]:
    """Zero-argument callable: scikit-fda ``BasisSmoother`` + ``FPCA``.

    Returns the first ``nharm`` eigenvalues rescaled to R's convention
    (scikit-fda divides by N - 1, R by N).
    """
    import skfda
    from skfda.misc.regularization import L2Regularization
    from skfda.preprocessing.dim_reduction import FPCA
    from skfda.preprocessing.smoothing import BasisSmoother

    basis, operator = case.skfda_basis(), case.skfda_operator()
    # scikit-fda's natural layout is samples first; the copy is made once, untimed.
    y_samples_first = np.ascontiguousarray(curves.y.T)
    argvals, n = curves.argvals, curves.n_curves

    def run() -> NDArray[np.float64]:
        grid = skfda.FDataGrid(y_samples_first, grid_points=argvals)
        smoother = BasisSmoother(
            basis,
            smoothing_parameter=case.lambda_,
            regularization=L2Regularization(operator),
            return_basis=True,
        )
        fd = smoother.fit_transform(grid)
        fpca = FPCA(n_components=case.nharm)
        fpca.fit_transform(fd)
        return np.asarray(fpca.explained_variance_, dtype=float) * (n - 1) / n

    return run


def floor_callable(case: FdaCase, curves: Curves) -> Callable[[], NDArray[np.float64]]:
    """The one-pass floor: a single ``(nbasis, n_points) @ (n_points, n_curves)`` matmul.

    Any method must read every value once and, for a linear smoother, do
    about ``2 * nbasis * n_points * n_curves`` flops; this is that pass,
    done by the same BLAS, with nothing else.
    """
    phi = np.asarray(case.skfda_basis()(curves.argvals)).reshape(case.nbasis, -1)
    projector = np.linalg.pinv(phi.T)  # (nbasis, n_points)
    y = curves.y

    def run() -> NDArray[np.float64]:
        return projector @ y

    return run


def band_floor_callable(case: FdaCase, curves: Curves) -> Callable[[], NDArray[np.float64]] | None:
    """The banded floor of a B-spline case: ``Phi' y`` by band products, and nothing else.

    A B-spline basis has at most ``norder`` non-zero functions at each point,
    so the one pass over the data needs only about ``2 * norder * n_points *
    n_curves`` flops: what is left is reading y once. This runs the banded
    product of mocapfda's ``_smooth._LeftProduct`` (groups of points, each a
    small BLAS matmul on the block in cache, blocks on the shared thread pool
    with BLAS on one thread; ``smooth_basis`` uses it for weighted fits),
    without the sums of squares, the solve or the f-PCA. ``None`` for a basis
    without band structure (Fourier).
    """
    from mocapfda._parallel import blas_single_threaded, for_each_block, threaded
    from mocapfda.rfda import _smooth
    from mocapfda.rfda._bases import basis_matrix

    product = _smooth._LeftProduct(basis_matrix(_mocapfda_basis(case), curves.argvals).T)
    if not product.banded:
        return None
    y, n = curves.y, curves.n_curves
    block = _smooth._block_size(n)  # the blocks smooth_basis takes
    out = np.empty((case.nbasis, n))

    def work(lo: int, hi: int) -> None:
        out[:, lo:hi] = product(y[:, lo:hi])

    def run() -> NDArray[np.float64]:
        with blas_single_threaded(threaded(n, block)):
            for_each_block(n, work, block)
        return out

    return run


def read_floor_callable(curves: Curves) -> Callable[[], NDArray[np.float64]]:
    """One read of the data and nothing else: per-curve sums of y, in smooth_basis's blocks on its threads.

    What no one-pass method can beat: once the products no longer bound the
    pass (mocapfda's banded B-spline and folded Fourier products do a fifth
    and a half of the dense matmul's multiply-adds), reading y from memory
    is what is left. Reported beside the matmul floor, not as the target.
    """
    from mocapfda._parallel import for_each_block
    from mocapfda.rfda import _smooth

    y, n = curves.y, curves.n_curves
    block = _smooth._block_size(n)
    out = np.empty(n)

    def work(lo: int, hi: int) -> None:
        np.add.reduce(y[:, lo:hi], axis=0, out=out[lo:hi])  # row after row: a streaming read

    def run() -> NDArray[np.float64]:
        for_each_block(n, work, block)
        return out

    return run


def rel_diff(a: NDArray[np.float64] | None, b: NDArray[np.float64] | None) -> float | None:
    """``max |a - b| / max |b|`` (``None`` if either is missing).

    Examples
    --------
    >>> import numpy as np
    >>> rel_diff(np.array([1.0, 2.0]), np.array([1.0, 4.0]))
    0.5
    """
    if a is None or b is None:
        return None
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"cannot compare arrays of shapes {a.shape} and {b.shape}")
    scale = float(np.max(np.abs(b)))
    return float(np.max(np.abs(a - b)) / scale) if scale > 0 else float(np.max(np.abs(a - b)))
