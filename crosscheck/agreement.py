"""How far mocapfda and R agree, how far they may differ, and why.

The helpers every comparison uses: the fixed cases of ``python -m crosscheck
parity`` and :func:`crosscheck.compare` on your own curves.

Relative difference
-------------------
For a quantity with R's array ``b`` and mocapfda's ``a`` (same shape)::

    max_rel_diff = max |a - b| / max |b|

one number per quantity, relative to the quantity's largest entry. Dividing by
``max |b|`` rather than entry by entry keeps the number stable next to entries
that are zero (Fourier Gram off-diagonals, trailing eigenvalues of a rank
deficient covariance, scores near zero), where an elementwise ratio would
report rounding noise as huge relative errors.

Tolerances
----------
``inprod="r"`` reproduces R fda 6.3.0's own numerical integrals, so every
quantity should agree to rounding: the tolerance is :data:`R_MODE_TOL`.

``inprod="exact"`` integrates exactly, so it differs from R wherever R
integrates numerically. Which R steps are numerical (R fda 6.3.0 sources):

* ``smooth.basis`` forms ``Phi' Phi`` from basis values (no integral) and the
  penalty with ``eval.penalty``: for a Fourier basis with the harmonic
  acceleration operator (not an integer derivative) ``fourierpen`` falls back
  to ``inprod``'s Romberg iteration (stopping at a relative change of 1e-4),
  1.2e-4..2.3e-4 of the largest entry off the exact matrix (Fourier 21 / 19); for a B-spline basis ``bsplinepen``
  integrates the piecewise polynomials exactly.
* ``pca.fd`` takes the harmonics' Gram matrix from ``eval.penalty(basis, 0)``
  (closed forms for both bases), but the cross-product ``Jmat =
  inprod(harmbasis, basis)`` and the scores ``inprod(fd, harmfd)`` are always
  numerical: in fda 6.3.0 ``inprod``'s exact B-spline path
  (``inprod.bspline``) is never reached, and the Romberg iteration runs over
  the whole range in one piece (not knot interval by knot interval), so it
  stops with errors of about 1.4e-6 of the largest entry for Fourier bases and
  1.5e-5..2.7e-4 for cubic B-splines, whose kinks at the knots defeat the
  extrapolation (measured; see also ``mocapfda/rfda/_rmode.py``).

Because mocapfda's two modes differ only in how they integrate, and the r mode
matches R to ~1e-10, each exact-mode "why" also quotes the distance between
mocapfda's own exact and r modes: it accounts for the whole exact-vs-R
difference.
* ``values`` are divided by N in R and in mocapfda (no 1/N vs N-1 difference);
  ``std.fd`` (N-1) is not involved.

The exact-mode tolerance of a quantity is therefore tight when none of its
ingredients is numerical in R, and set from the measured size of R's
integration error otherwise (see :func:`tolerance`).

Examples
--------
>>> import numpy as np
>>> max_rel_diff(np.array([1.0, 2.0 + 1e-9]), np.array([1.0, 2.0]))  # doctest: +ELLIPSIS
5.0000...e-10
>>> tol, why = tolerance("coefs", "exact", basis_kind="bspline", smooth_lambda=1.0, pca_lambda=0.0)
>>> tol
1e-08
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

import numpy as np

__all__ = [
    "FIT_QUANTITIES",
    "R_MODE_TOL",
    "USER_QUANTITIES",
    "Check",
    "compare_quantity",
    "max_rel_diff",
    "sign_aligned_rel_diff",
    "tolerance",
]

Mode = Literal["exact", "r"]

# r mode: both sides evaluate the same formulas in a different order (BLAS
# sums, LAPACK eigen vs numpy's eigh); rounding of a few condition numbers
# times 1e-16 is what is left.
R_MODE_TOL = 1e-10
_R_MODE_WHY = (
    "inprod='r' reproduces R fda 6.3.0's numerical integrals; what remains is "
    "floating-point rounding (different summation order in BLAS/LAPACK)"
)

# exact mode, quantity depends on none of R's inexact integrals
_TIGHT_TOL = 1e-8
# exact mode, quantity depends on R's Romberg integrals (~1e-6 on the
# matrices); the propagated size was measured with R fda 6.3.0 on the cases here
# and the tolerance leaves a margin of about 10x over the largest measurement.
_NUMERIC_TOL: dict[str, float] = {
    # measured worst over the fit cases with seeds (default, 1..4) and the basis cases -> tolerance
    "coefs": 1e-5,  # 1.3e-6
    "df": 1e-5,  # 2.3e-7
    "gcv": 3e-4,  # 3.9e-5
    "values_on_grid": 1e-5,  # 8.5e-7
    "pca_values": 1e-4,  # 1.3e-5
    "varprop": 1e-4,  # 1.1e-5
    "harmonics": 1e-2,  # 2.2e-3: eigenvectors amplify R's errors by 1/eigen-gap
    "scores": 1e-2,  # 2.6e-3
    "filtered": 1e-2,  # 1.4e-3
    "filtered_fpcafilter": 1e-2,  # 1.4e-3
    "varmx_harmonics": 2e-3,  # 1.6e-4
    "varmx_scores": 1e-2,  # 2.4e-3
    "gram_inprod": 1e-3,  # 1.2e-4 (cubic B-spline, 20 functions)
    "gram_penalty": 1e-8,  # closed forms on both sides
    "penalty_default": 1e-3,  # 2.3e-4 (Fourier 19, harmonic acceleration)
}

_SMOOTH = ("coefs", "df", "gcv", "values_on_grid")
_PCA = ("pca_values", "varprop", "harmonics", "scores", "filtered")
_VARMX = ("varmx_harmonics", "varmx_scores")
#: What a fixed fit case compares, in report order.
FIT_QUANTITIES: tuple[str, ...] = _SMOOTH + _PCA + _VARMX
#: What :func:`crosscheck.compare` compares on your curves, in report order: no varimax;
#: ``filtered_fpcafilter`` is mocapfda.FPCAFilter's output, compared with the same R
#: reconstruction as ``filtered`` (mean when centred + scores x harmonics from pca.fd).
USER_QUANTITIES: tuple[str, ...] = _SMOOTH + _PCA + ("filtered_fpcafilter",)
_SMOOTH_QUANTITIES = frozenset(_SMOOTH)
_PCA_QUANTITIES = frozenset(_PCA + _VARMX + ("filtered_fpcafilter",))
_VARMX_WHY = (
    "varimax: both sides run R's varmx rotation rule on the harmonics evaluated at 501 points, so "
    "varmx differences are those of the harmonics and scores they rotate"
)
# r mode, quantities whose rounding floor sits near 1e-10 (measured up to 7e-11
# over the cases and seeds 0-4), with the reason
_R_MODE_FLOOR: dict[str, tuple[float, str]] = {
    "harmonics": (
        1e-9,
        "eigenvectors amplify rounding by the inverse relative eigen-gap (small trailing modes)",
    ),
    "varmx_harmonics": (
        1e-9,
        "rotated eigenvectors: rounding amplified by the inverse relative eigen-gap",
    ),
    "gcv": (
        1e-9,
        (
            "mocapfda forms SSE as ||y||^2 - 2c'Phi'y + c'Phi'Phi c and recomputes explicit residuals only where "
            "that cancellation could exceed ~1e-11 (a speed trade-off, by design); R sums squared residuals"
        ),
    ),
}
_BASIS_QUANTITIES = frozenset({"gram_inprod", "gram_penalty", "penalty_default"})


@dataclass(frozen=True)
class Check:
    """One line of the parity report (the json's ``checks`` entries)."""

    case: str
    quantity: str
    inprod: Mode
    max_rel_diff: float
    tolerance: float
    passed: bool
    why: str

    def as_dict(self) -> dict[str, object]:
        """Plain dict for json."""
        return asdict(self)

    @classmethod
    def raised(cls, case: str, quantity: str, mode: Mode, exc: BaseException) -> Check:
        """The failed check of a mocapfda step that raised: reported with its message, never a crash."""
        return cls(case, quantity, mode, float("inf"), 0.0, False, f"mocapfda raised {type(exc).__name__}: {exc}")

    @classmethod
    def missing(cls, case: str, quantity: str, mode: Mode, why: str, tolerance: float = 0.0) -> Check:
        """The failed check of a quantity one side produced and the other did not."""
        return cls(case, quantity, mode, float("inf"), tolerance, False, why)

    @classmethod
    def missing_fixture(cls, case: str) -> Check:
        """The failed check of a case that has no recorded fixture."""
        return cls.missing(
            case, "fixture", "exact", f"no recorded fixture for {case}: re-run `python -m crosscheck record`"
        )


def _pair(ours: np.ndarray, theirs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(ours, dtype=float)
    b = np.asarray(theirs, dtype=float)
    # R hands scalars back as length-1 vectors; treat them alike
    if a.size == b.size == 1:
        return a.reshape(1), b.reshape(1)
    if a.shape != b.shape:
        raise ValueError(f"shapes differ: mocapfda {a.shape} vs R {b.shape}; both sides must use R's layout")
    return a, b


def max_rel_diff(ours: np.ndarray, theirs: np.ndarray) -> float:
    """``max |ours - theirs| / max |theirs|`` (absolute when ``theirs`` is all zero).

    Parameters
    ----------
    ours, theirs : array_like
        mocapfda's and R's values, same shape (R's layout).

    Returns
    -------
    float
        ``inf`` when any entry is not finite on either side.
    """
    a, b = _pair(ours, theirs)
    if a.size == 0:
        return 0.0
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return float("inf")
    scale = float(np.max(np.abs(b)))
    diff = float(np.max(np.abs(a - b)))
    return diff / scale if scale > 0 else diff


def sign_aligned_rel_diff(ours: np.ndarray, theirs: np.ndarray, axis: int = 1) -> tuple[float, list[int]]:
    """The relative difference after flipping whole harmonics to match R.

    Harmonics and scores carry the harmonic index on ``axis`` (R's layouts
    (nbasis, nharm[, nvar]) and (ncurves, nharm[, nvar])). Each slice along
    ``axis`` is negated when that brings it closer to R. R's sign rule should
    make this unnecessary; the flipped indices are reported if not.

    Returns
    -------
    (float, list of int)
        The aligned difference and the 0-based indices that had to be flipped.
    """
    a, b = _pair(ours, theirs)
    a = np.moveaxis(a, axis, 0).reshape(a.shape[axis], -1)
    b = np.moveaxis(b, axis, 0).reshape(b.shape[axis], -1)
    plain = np.max(np.abs(a - b), axis=1)
    flipped = np.max(np.abs(a + b), axis=1)
    flip = flipped < plain
    a = np.where(flip[:, None], -a, a)
    return max_rel_diff(a, b), [int(i) for i in np.flatnonzero(flip)]


def tolerance(
    quantity: str,
    mode: Mode,
    *,
    basis_kind: str,
    smooth_lambda: float = 0.0,
    pca_lambda: float = 0.0,
) -> tuple[float, str]:
    """Tolerance and the reason for any difference, for one quantity in one mode.

    Parameters
    ----------
    quantity : str
        A fit-case quantity (``coefs``, ``df``, ``gcv``, ``values_on_grid``,
        ``pca_values``, ``varprop``, ``harmonics``, ``scores``, ``filtered``,
        ``varmx_harmonics``, ``varmx_scores``) or a basis-case matrix
        (``gram_inprod``, ``gram_penalty``, ``penalty_default``).
    mode : {"exact", "r"}
    basis_kind : {"fourier", "bspline"}
    smooth_lambda, pca_lambda : float
        Penalties of the case (a zero penalty takes its matrix out of play).

    Returns
    -------
    (float, str)
    """
    known = _SMOOTH_QUANTITIES | _PCA_QUANTITIES | _BASIS_QUANTITIES
    if quantity not in known:
        raise ValueError(f"unknown quantity {quantity!r}; expected one of {sorted(known)}")
    if mode not in ("exact", "r"):
        raise ValueError(f"mode must be 'exact' or 'r', got {mode!r}")
    if basis_kind not in ("fourier", "bspline"):
        raise ValueError(f"basis_kind must be 'fourier' or 'bspline', got {basis_kind!r}")
    if mode == "r":
        if quantity in _R_MODE_FLOOR:
            floor, reason = _R_MODE_FLOOR[quantity]
            return floor, f"{_R_MODE_WHY}; {reason}"
        return R_MODE_TOL, _R_MODE_WHY

    fourier = basis_kind == "fourier"
    romberg = (
        "R's inprod Romberg iteration (whole range in one piece, relative stop 1e-4) is off the exact integral by "
        "~1e-6 (Fourier Gram) to ~1e-4 (B-spline Gram, harmonic-acceleration penalty) of the largest entry"
    )
    reasons: list[str] = []
    if quantity == "gram_inprod":
        numeric = True
        reasons.append(f"inprod(basis, basis) is numerical for every basis: {romberg}")
    elif quantity == "gram_penalty":
        numeric = False
        reasons.append(
            "eval.penalty(basis, 0) is a closed form in R (fourierpen diagonal / bsplinepen polynomial integral)"
        )
    elif quantity == "penalty_default":
        numeric = fourier
        reasons.append(
            "harmonic acceleration is not a plain derivative, so fourierpen falls back to numerical inprod: " + romberg
            if fourier
            else "bsplinepen integrates D2 of the piecewise polynomials exactly"
        )
    else:
        numeric = quantity in _PCA_QUANTITIES or (fourier and smooth_lambda > 0)
        if smooth_lambda > 0 and fourier:
            reasons.append(
                "smooth.basis' harmonic-acceleration penalty is R's numerical (Romberg) inprod, ~1e-4 off exact"
            )
        elif smooth_lambda > 0:
            reasons.append("smooth.basis' D2 penalty is exact in R (bsplinepen)")
        else:
            reasons.append("lambda=0: smooth.basis uses basis values only, no integral")
        if quantity in _PCA_QUANTITIES:
            reasons.append(f"pca.fd's Jmat=inprod(harmbasis, basis) and scores=inprod(fd, harmfd): {romberg}")
            if pca_lambda > 0 and fourier:
                reasons.append("its harmonic-acceleration penalty too")
            reasons.append("values divide by N on both sides (no 1/N vs N-1)")
            if quantity.startswith("varmx_"):
                reasons.append(_VARMX_WHY)
    if not numeric:
        reasons.append("nothing numerical in R here, so only rounding remains")
    tol = _NUMERIC_TOL[quantity] if numeric else _TIGHT_TOL
    return tol, "; ".join(reasons)


def compare_quantity(
    case: str,
    quantity: str,
    mode: Mode,
    ours: np.ndarray,
    theirs: np.ndarray,
    tol: float,
    why: str,
) -> Check:
    """Build the :class:`Check` of one quantity, noting any sign flip needed.

    Harmonics and scores are compared as they come (R's sign rule applied by
    both sides); if flipping some harmonics would be needed to agree, the check
    fails and ``why`` says which.
    """
    try:
        diff = max_rel_diff(ours, theirs)
    except ValueError as exc:
        return Check(case, quantity, mode, float("inf"), tol, False, f"{exc}")
    if quantity in ("harmonics", "scores", "varmx_harmonics", "varmx_scores") and diff > tol:
        aligned, flipped = sign_aligned_rel_diff(ours, theirs, axis=1)
        if flipped and aligned <= tol:
            why = (
                f"SIGN FLIP needed on harmonic(s) {[i + 1 for i in flipped]} "
                f"(aligned diff {aligned:.2e}): the sign rule differs from R's. " + why
            )
    return Check(case, quantity, mode, diff, tol, bool(diff <= tol), why)
