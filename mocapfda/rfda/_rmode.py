r"""R fda 6.3.0's numerical inner products: the ``inprod="r"`` integration mode.

R's fda package computes many Gram, penalty and cross-product matrices by
numerical integration rather than in closed form.  The "exact" mode of
:mod:`mocapfda.rfda` integrates exactly; this module reproduces what R fda
6.3.0 (on R 4.2.2) *actually returns*, rounding and all, so that results of
``smooth_basis``/``pca_fd`` with ``inprod="r"`` agree with R to about 1e-12.
It is an independent re-implementation of R's documented algorithm (no R
code is copied); where R has a quirk or a bug we reproduce it and say so.

Public functions
----------------
``r_inprod(basis1, basis2, lfd1, lfd2, *, coef1, coef2, rng, wtfd)``
    R's ``inprod(fdobj1, fdobj2, Lfdobj1, Lfdobj2, rng, wtfd)``.
``r_eval_penalty(basis, lfd, rng=None)``
    R's ``eval.penalty(basisobj, Lfdobj, rng)`` (``fourierpen`` /
    ``bsplinepen`` / ``monomialpen`` / constant dispatch).
``r_eval_basis(evalarg, basis, lfd)``
    R's ``eval.basis``: basis values with a linear differential operator
    applied, computed the way R computes them.

Bases are scikit-fda ``FourierBasis``, ``BSplineBasis``, ``ConstantBasis`` and
``MonomialBasis``; each kind's R evaluation and penalty (``fourier``/``bsplineS``/
``monomial``, ``fourierpen``/``bsplinepen``/``monomialpen``) live in its adapter in
:mod:`._kinds`, and this module holds what they share (R's ``Lfd``, ``eval.fd``,
the Romberg ``inprod``); operators are an ``int`` derivative order or a
``skfda.misc.operators.LinearDifferentialOperator`` whose leading weight is 1
(R's ``Lfd`` convention ``Lx = w_0 x + ... + w_{m-1} D^{m-1}x + D^m x``).

Which R quantity each R function uses (call the same one in the core)
---------------------------------------------------------------------
======================  =========================================================
R function              inner products it uses
======================  =========================================================
``smooth.basis``        basis matrix ``eval.basis(argvals, basis, 0)``; Gram of
                        basis *values* ``t(basisw) %*% basismat`` (a plain matrix
                        product, no integral); roughness penalty
                        ``fdPar$penmat`` if given, else
                        ``eval.penalty(basis, Lfd)``.  Note ``fdPar``'s default
                        Lfd: Fourier -> harmonic acceleration
                        ``vec2Lfd(c(0, (2*pi/diff(rangeval))^2, 0))``
                        (omega from the *range*, not the period); B-spline ->
                        ``int2Lfd(max(0, norder - 2))``; other -> ``int2Lfd(0)``.
``pca.fd``              ``Lmat = eval.penalty(harmbasis, 0)`` (closed form for a
                        Fourier basis with integer width/period, exact polynomial
                        integral for B-splines); if lambda > 0 add
                        ``lambda * eval.penalty(harmbasis, harmLfd)``;
                        ``Jmat = inprod(harmbasis, databasis)`` -- numerical
                        (Romberg) **always**, even when both bases are
                        identical B-splines (see below); scores
                        ``inprod(fdobj_centred, harmfd)`` -- numerical, with the
                        coefficient arrays (``r_inprod(.., coef1=, coef2=)``).
                        For several variables each ``(curves_j, harm_j)`` pair
                        goes through ``inprod``; R builds ``harmfdj`` on the
                        *data* basis (a bug when harmbasis != data basis).
``varmx.pca.fd``        no integrals: evaluates harmonics on
                        ``seq(range, length=nx)`` (nx=501) with ``eval.fd``,
                        varimax on that matrix, rotates coefs and scores.
``mean.fd``             coefficient means only (``apply(coef, 1, mean)``).
``center.fd``           coefficient means only (``sweep``).
``std.fd``              evaluates on ``seq(range, length=max(201, 10*nbasis+1))``,
                        sd with divisor N-1, then ``project.basis`` (least
                        squares on basis *values*, ``crossprod(basismat)``, no
                        integral).
``eval.fd``             ``eval.basis(evalarg, basis, Lfd) %*% coef``; values
                        outside ``rangeval +- 1e-10`` become NA.
======================  =========================================================

What R does in each case
------------------------
``inprod``
    * R's own fast path ``inprod.bspline`` (exact piecewise-polynomial
      integral) is guarded by ``is.integer(Lfdobj1) && is.integer(Lfdobj2)``.
      The defaults are ``int2Lfd(0)`` objects (not integers), so the guard is
      false; and if a user passes ``0L`` the guard is true but the next line
      ``Lfdobj1$nderiv`` fails ("$ operator is invalid for atomic vectors",
      checked live).  So in fda 6.3.0 **every** ``inprod`` call integrates
      numerically, for B-splines as well as Fourier bases.
    * Numerical scheme: trapezoid refinement with polynomial (Neville)
      extrapolation to h=0 on the last 5 trapezoid sums (Romberg), h sequence
      1, 1/4, 1/16, ...; first estimate from the two end points, then 1, 2,
      4, ... new midpoints (``seq(a+del/2, b-del/2, del)``), JMIN=5,
      JMAX=15, stop as soon as ``max|last correction| / max|estimate| < 1e-4``
      over the *whole matrix*.  Because the stopping test is relative to the
      largest entry and loose (1e-4), the result keeps errors of roughly
      1e-6..1e-8 of the largest entry (measured below); it warns "Failure to
      converge." after 15 rounds (8193 points per sub-interval).
    * The whole range is integrated in one piece, *not* knot interval by knot
      interval, unless a B-spline basis has repeated interior knots (order 1:
      all interior knots); then the range is split there and each inner end is
      moved 1e-10 inwards.  The subset of those split points is taken with
      ``knotmult > rng[1] && knotmult < rng[2]``: on R 4.2.2 ``&&`` only looks at
      the first split point (with a warning), so either all or none are used
      -- even split points outside ``rng``, so that a piece can run backwards
      (e.g. splits 0.4, 0.6 with ``rng = c(0.3, 0.5)`` integrate 0.3..0.4,
      0.4..0.6 and 0.6..0.5).  R >= 4.3 stops with an error there.
      Reproduced as on 4.2.2.
    * ``fdobj2=NULL`` means the constant function: for a Fourier ``fdobj1`` R
      uses ``create.fourier.basis(range, 1)`` whose only function is
      ``1/sqrt(width)``, so ``inprod(fd)`` is the integral divided by
      sqrt(width) (reproduced: pass ``basis2=None``).
    * Evaluation (``eval.fd`` -> ``eval.basis``): ``D^m B + sum_j w_j(t) D^j B``
      accumulated in order j = 0..m-1, each weight function evaluated with its
      own basis; ``crossprod`` is a BLAS product (sequential sums with the
      reference BLAS R uses here; we sum sequentially too).
``eval.penalty``
    Always returns ``(P + t(P)) / 2``.
    * Fourier (``fourierpen``): if ``width/period`` is an integer *and* the
      operator is a plain derivative ``D^m``, the closed-form diagonal
      ``(k*omega)^(2m)`` (1 for the constant when m=0).  Note this is the
      integral over **one period**: with width = 2 periods R's "Gram" is the
      identity although the true integral is 2 I.  Otherwise (non-integer
      ratio, or any weighted operator such as harmonic acceleration) it calls
      numerical ``inprod``.
    * B-spline (``bsplinepen``): plain ``D^m``, ``rng`` = range and no repeated
      breaks -> exact piecewise-polynomial integral (we use an exact
      equivalent: Taylor coefficients at each break, products integrated in
      closed form; agrees with R to rounding).  m = norder - 1 with m > 0 is an
      error in R (m = 0 with norder = 1 uses the midpoint rule, exact for step
      functions).  Weighted operators, a sub-range, or repeated breaks ->
      numerical ``inprod`` (over sub-ranges between repeated breaks, each end
      moved 1e-10 inwards).  **No interior knots**: R replaces the basis by the
      monomials ``1, t, ..., t^(K-1)`` and returns *their* penalty
      (``monomialpen``, ignoring any weights) -- not the B-spline penalty.
    * Constant basis: ``width`` as a 1 x 1 matrix, whatever the operator
      (R ignores derivatives of a constant basis here and in ``eval.basis``,
      so ``inprod(const, const, 1, 1)`` is also ``width``).
    * Monomial (``monomialpen``): closed form ``(b^p - a^p) i! j! / p`` style
      formula with the derivative order only (weights ignored).  R's monomial
      *evaluation* of derivatives of order >= 2 is wrong in fda 6.3.0 (factor
      ``d (d-2) (d-3) ...`` instead of ``d (d-1) (d-2) ...``); reproduced.

Basis conventions (R vs scikit-fda)
-----------------------------------
* Fourier: both use ``1/sqrt(T)``, ``sin(k w t)/sqrt(T/2)``,
  ``cos(k w t)/sqrt(T/2)`` with ``w = 2 pi / T`` and *no* shift by the range
  start, same order (const, sin1, cos1, sin2, ...), odd count.  They differ
  only in rounding: R forms ``(w t) k`` and scikit-fda ``(w k) t``.
* B-spline: R's ``rangeval`` + ``params`` (interior breaks) + ``norder`` is
  scikit-fda's ``knots`` + ``order``; both use ``norder`` coincident boundary
  knots, right-continuous pieces inside and the left limit at the right end.
* scikit-fda has no ``dropind``; R bases with ``dropind`` are not covered.

Measured against live R 4.2.2 / fda 6.3.0 (rpy2, reference BLAS)
----------------------------------------------------------------
Worst relative difference ``max|ours - R| / max|R|`` of this module vs R:

* ``inprod`` (Romberg), all cases tried -- Fourier 19/21 Gram on [0, 1] and
  [0, 20], period != width, D2, harmonic acceleration; cubic/order-2/3/6
  B-spline Gram, D1, D2, harmonic acceleration, uniform and random breaks,
  repeated knots, order 1 (split at every knot), ``rng`` sub-ranges,
  Fourier x B-spline cross products, fd objects with 50 random curves,
  weight *functions* in the operator, ``fdobj2=NULL``: **0 (bit-identical)
  to 5e-16**.
* ``eval.penalty``: Fourier closed form and numerical branches 0 to 1e-16;
  B-spline exact polynomial branch 2e-16 to 7e-15 for orders <= 4 and up to
  3e-13 for orders 5-6 with random breaks (our Taylor-coefficient
  formulation and R's ``ppBspline`` both carry ~1e-13 rounding there, against
  Gauss-Legendre); B-spline numerical branches 1e-16 to 6e-16; monomial,
  constant, no-interior-knot B-spline 0.
* A random sweep of 288 comparisons (Fourier 3-31 functions, periods
  != width, B-spline orders 1-6 with random and repeated breaks, D0-D2,
  harmonic acceleration, ``w0 + D``, fd cross products with ``rng``
  sub-ranges): worst 1.5e-13 (B-spline exact penalty), all ``inprod`` <= 9e-16.
* ``eval.basis``: Fourier identical (0); B-spline values and derivatives
  2e-16 to 4e-16 (scipy's de Boor vs R's ``splines`` C code).
* End to end through :mod:`mocapfda.rfda` with ``inprod="r"`` (39 curves x 20
  points; Fourier 21 on [0, 20] with harmonic acceleration, lambda=1e-2;
  cubic B-spline 15 with D2, lambda=0.1; ``pca_fd`` 4 harmonics):
  coefficients 5e-16/1e-15, GCV 7e-13/1e-13, eigenvalues 4e-16/2e-15,
  harmonics 1e-14/2e-14, scores 6e-15/7e-15.  With ``inprod="exact"`` the
  same quantities differ from R by 3.5e-6 (Fourier coefficients), 1.2e-4
  (GCV), 3.9e-4 (Fourier scores), 1.0e-4 (B-spline scores).

Where R's numbers differ from exact integrals (``max|R - exact| / max|exact|``,
exact = 20-point Gauss-Legendre per knot interval):

=================================  ==============  ====================
matrix                             R ``inprod``    R ``eval.penalty``
=================================  ==============  ====================
Fourier 19 Gram, [0, 1] or [0,20]  1.4e-6          exact (closed form)
Fourier 21 Gram                    1.4e-6          exact (closed form)
Fourier 21 harmonic acceleration   1.2e-4          1.2e-4 (numerical)
cubic B-spline 30 Gram             4.3e-5          6e-15 (exact branch)
cubic B-spline 30 D2 penalty       1.6e-3          8e-15 (exact branch)
order-6 B-spline 20 harm. acc.     1.8e-4          1.8e-4 (numerical)
=================================  ==============  ====================

So in ``pca.fd`` the Fourier harmonic metric ``Lmat`` is exact but
``Jmat = inprod(harmbasis, basis)`` and the scores carry the Romberg error;
for B-splines ``Jmat`` and the scores carry ~1e-5..1e-4 errors.  A weighted
(harmonic-acceleration) penalty is always numerical in R.

Known limits: R's stopping test is a threshold (1e-4); if a case sits right
at it, an ulp-level difference in the integrand could change the number of
Romberg rounds and the result by ~1e-6 (not seen in any case tried).  R
linked to another BLAS (OpenBLAS/MKL) sums in a different order and differs
from us (and from reference-BLAS R) at the 1e-16 level.  scikit-fda's own
Fourier evaluation differs from R's by up to 7e-15 relative (argument
rounding); its B-spline derivatives fail ("not differentiable") where
repeated knots lower the continuity, while R (and this module) return the
piecewise values.  No ``dropind`` here (``_integrals`` selects from the full
basis, as R does).

Examples
--------
>>> import numpy as np
>>> from skfda.representation.basis import FourierBasis
>>> basis = FourierBasis((0.0, 1.0), n_basis=5)
>>> gram = r_inprod(basis, basis)
>>> bool(np.allclose(gram, np.eye(5), atol=1e-5))
True
>>> bool(np.abs(gram - np.eye(5)).max() > 1e-12)   # R's Romberg is inexact
True
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation import FDataBasis
from skfda.representation.basis import Basis, ConstantBasis

from ._kinds import KNOT_NUDGE, BasisKind, kind_of

__all__ = ["r_eval_basis", "r_eval_penalty", "r_inprod"]

LfdLike = int | LinearDifferentialOperator
BasisLike = Basis | FDataBasis

# R's inprod constants (fda 6.3.0, R/inprod.R).
_JMAX = 15
_JMIN = 5
_EPS = 1e-4
# eval.fd turns arguments further than this outside the range into NA.
_EVAL_FD_FUZZ = 1e-10
# Points per chunk when summing products sequentially (bounds memory).
_CHUNK_ELEMENTS = 2_000_000


# --------------------------------------------------------------------------
# R's view of a basis and of a linear differential operator
# --------------------------------------------------------------------------


# R's view of a basis is its adapter (mocapfda.rfda._kinds): rangeval, nbasis,
# R's params and norder, and R's evaluation and penalty for its kind.
_RBasis = BasisKind


def _as_rbasis(basis: object, name: str = "basis") -> _RBasis:
    """The adapter of a scikit-fda basis with an R counterpart."""
    if not isinstance(basis, Basis):
        raise TypeError(
            f"{name} must be a scikit-fda basis (FourierBasis, BSplineBasis, "
            f"ConstantBasis or MonomialBasis), got {type(basis).__name__}.",
        )
    if basis.dim_domain != 1 or basis.dim_codomain != 1:
        raise ValueError(
            f"{name} must be a univariate basis (R's inprod works on one variable); call r_inprod once per variable.",
        )
    kind = kind_of(basis)
    if kind.r_type is None:
        raise TypeError(
            f"{name}: {type(basis).__name__} has no R fda counterpart here; use "
            "FourierBasis, BSplineBasis, ConstantBasis or MonomialBasis.",
        )
    return kind


@dataclass(frozen=True)
class _RLfd:
    """R's ``Lfd``: order m and the weights of D^0 .. D^(m-1).

    A weight is ``None`` when identically zero (R skips those), otherwise the
    weight function as an R basis with its coefficient vector.
    """

    nderiv: int
    bwt: tuple[tuple[_RBasis, NDArray[np.float64]] | None, ...]

    @property
    def is_integer(self) -> bool:
        """R's ``is.integerLfd``: no nonzero weight, i.e. plainly D^m."""
        return all(w is None for w in self.bwt)


def _weight_to_r(weight: object, j: int) -> tuple[_RBasis, NDArray] | None:
    if isinstance(weight, numbers.Real) and not isinstance(weight, bool):
        if float(weight) == 0.0:
            return None
        return (kind_of(ConstantBasis(domain_range=(0.0, 1.0))), np.array([float(weight)]))
    if isinstance(weight, FDataBasis):
        if weight.n_samples != 1 or weight.dim_codomain != 1:
            raise ValueError(
                f"weight {j} of the operator must be one univariate function (got {weight.n_samples} samples).",
            )
        coefs = np.asarray(weight.coefficients[0], dtype=float)
        if np.all(coefs == 0.0):
            return None
        return (_as_rbasis(weight.basis, f"weight {j}"), coefs)
    raise TypeError(
        f"weight {j} of the operator is a {type(weight).__name__}; R's Lfd "
        "weights are fd objects, so pass a number or an FDataBasis.",
    )


def _as_rlfd(lfd: object, name: str = "lfd") -> _RLfd:
    """Translate an int or a LinearDifferentialOperator into R's ``Lfd``."""
    if isinstance(lfd, numbers.Integral) and not isinstance(lfd, bool):
        if lfd < 0:
            raise ValueError(f"{name} must be a non-negative derivative order, got {lfd}.")
        return _RLfd(int(lfd), (None,) * int(lfd))
    if not isinstance(lfd, LinearDifferentialOperator):
        raise TypeError(
            f"{name} must be an int derivative order or a LinearDifferentialOperator, got {type(lfd).__name__}.",
        )
    *lower, leading = lfd.weights
    lead_ok = (isinstance(leading, numbers.Real) and float(leading) == 1.0) or (
        isinstance(leading, FDataBasis)
        and kind_of(leading.basis).r_type == "const"
        and leading.n_samples == 1
        and float(np.asarray(leading.coefficients).ravel()[0]) == 1.0
    )
    if not lead_ok:
        raise ValueError(
            f"{name}: the weight of the highest derivative must be the "
            f"constant 1 (R's Lfd is w_0 x + ... + w_(m-1) D^(m-1) x + D^m x); "
            f"got {leading!r}. Divide the operator by its leading weight.",
        )
    return _RLfd(len(lower), tuple(_weight_to_r(w, j) for j, w in enumerate(lower)))


# --------------------------------------------------------------------------
# Basis evaluation as R does it (getbasismatrix / eval.basis / eval.fd)
# --------------------------------------------------------------------------


def _eval_basis(x: NDArray, rb: _RBasis, lfd: _RLfd) -> NDArray:
    """R's ``eval.basis``: D^m B plus the weighted lower derivatives, in order."""
    mat = rb.r_values(x, lfd.nderiv)
    for j, weight in enumerate(lfd.bwt):
        if weight is None:
            continue
        wbasis, wcoef = weight
        wvals = _seq_matmul(wbasis.r_values(x, 0), wcoef[:, None])
        mat = mat + wvals * rb.r_values(x, j)
    return mat


def _seq_matmul(a: NDArray, b: NDArray) -> NDArray:
    """``a @ b`` summed in index order, as the reference BLAS R links does.

    The loop runs over the (few) basis functions, vectorised over points and
    curves, so it is not a per-point or per-curve loop.
    """
    out = a[:, :1] * b[:1, :]
    for col in range(1, a.shape[1]):
        out = out + a[:, col : col + 1] * b[col : col + 1, :]
    return out


def _eval_fd(x: NDArray, rb: _RBasis, coef: NDArray | None, lfd: _RLfd) -> NDArray:
    """R's ``eval.fd(x, fd(coef, basis), Lfd)`` (``coef=None``: identity)."""
    lo, hi = rb.rangeval
    x = np.where((x < lo - _EVAL_FD_FUZZ) | (x > hi + _EVAL_FD_FUZZ), np.nan, x)
    mat = _eval_basis(x, rb, lfd)
    # Multiplying by an identity coefficient matrix is exact, so skip it.
    return mat if coef is None else _seq_matmul(mat, coef)


def r_eval_basis(evalarg: ArrayLike, basis: Basis, lfd: LfdLike = 0) -> NDArray:
    """Basis values with an operator applied, as R's ``eval.basis`` returns.

    Parameters
    ----------
    evalarg : array_like
        Points at which to evaluate (1-D).
    basis : skfda Basis
        ``FourierBasis``, ``BSplineBasis``, ``ConstantBasis`` or
        ``MonomialBasis``.
    lfd : int or LinearDifferentialOperator
        Derivative order or operator with unit leading weight.

    Returns
    -------
    ndarray of shape (len(evalarg), n_basis)
        R's layout: points in rows, basis functions in columns.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> r_eval_basis([0.0, 0.25], FourierBasis((0, 1), n_basis=3)).round(4)
    array([[1.    , 0.    , 1.4142],
           [1.    , 1.4142, 0.    ]])
    """
    x = _as_points(evalarg)
    return _eval_basis(x, _as_rbasis(basis), _as_rlfd(lfd))


def _as_points(evalarg: ArrayLike) -> NDArray:
    x = np.asarray(evalarg, dtype=float)
    if x.ndim != 1:
        raise ValueError(
            f"evalarg must be a 1-D array of points, got shape {x.shape}; flatten it first.",
        )
    if not np.all(np.isfinite(x)):
        raise ValueError("evalarg contains NaN or infinite values; remove them.")
    return x


# --------------------------------------------------------------------------
# R's Romberg integration (inprod)
# --------------------------------------------------------------------------


def _r_mean2(a: float, b: float) -> float:
    """R's ``mean(c(a, b))``: long-double sum, divide, one correction pass."""
    ld = np.longdouble
    s = (ld(a) + ld(b)) / ld(2)
    t = (ld(a) - s) + (ld(b) - s)
    return float(s + t / ld(2))


def _r_seq_by(start: float, stop: float, by: float) -> NDArray:
    """R's ``seq(start, stop, by)`` for doubles (``seq.default``)."""
    span = stop - start
    if span == 0 and stop == 0:
        return np.array([stop])
    if abs(span) / max(abs(stop), abs(start)) < 100 * np.finfo(float).eps:
        return np.array([start])
    n = int(span / by + 1e-10)
    x = start + np.arange(n + 1) * by
    # a negative step happens when R's knot splits run backwards (see r_inprod)
    return np.minimum(x, stop) if by > 0 else np.maximum(x, stop)


def _crossprod_fd(
    x: NDArray,
    side1: tuple[_RBasis, NDArray | None, _RLfd],
    side2: tuple[_RBasis, NDArray | None, _RLfd],
    weight: tuple[_RBasis, NDArray] | None = None,
) -> NDArray:
    """``crossprod(eval.fd(x, fd1, L1), eval.fd(x, fd2, L2))``.

    ``weight`` (R's ``wtfd``: basis, one-column coefficients) multiplies the
    second side's values first, as R's ``inprod`` does.

    The sum over points runs in point order (as the reference BLAS does) by
    a cumulative sum carried across chunks of points; chunks bound memory
    when there are many curves.
    """
    rb1, c1, L1 = side1
    rb2, c2, L2 = side2
    r1 = rb1.nbasis if c1 is None else c1.shape[1]
    r2 = rb2.nbasis if c2 is None else c2.shape[1]
    chunk = max(1, _CHUNK_ELEMENTS // max(r1 * r2, r1 + r2))
    acc = np.zeros((r1, r2))
    for start in range(0, x.size, chunk):
        xs = x[start : start + chunk]
        f1 = _eval_fd(xs, rb1, c1, L1)
        f2 = _eval_fd(xs, rb2, c2, L2)
        if weight is not None:
            f2 = _eval_fd(xs, weight[0], weight[1], _RLfd(0, ())) * f2
        prods = f1[:, :, None] * f2[:, None, :]
        prods[0] += acc
        acc = np.cumsum(prods, axis=0)[-1]
    return acc


def _neville_at_zero(xa: NDArray, ya: list[NDArray]) -> tuple[NDArray, NDArray]:
    """Extrapolate ``ya(xa)`` to ``x = 0`` (Numerical Recipes ``polint``).

    Returns the estimate and the last correction, in R's operation order.
    """
    n = len(xa)
    ns = int(np.argmin(np.abs(xa)))  # first index of the smallest |h|
    c = list(ya)
    d = list(ya)
    y = ya[ns]
    for m in range(1, n):
        for i in range(n - m):
            ho, hp = xa[i], xa[i + m]
            w = (c[i + 1] - d[i]) / (ho - hp)
            d[i] = hp * w
            c[i] = ho * w
        if 2 * ns < n - m:
            dy = c[ns]
        else:
            dy = d[ns - 1]
            ns -= 1
        y = y + dy
    return y, dy


def _romberg(lo: float, hi: float, crossprod_at: Callable[[NDArray], NDArray]) -> NDArray:
    """R's trapezoid-refinement + extrapolation loop on one sub-interval."""
    width = hi - lo
    h = np.ones(_JMAX + 1)
    h[1] = 0.25
    s: list[NDArray] = [width * crossprod_at(np.array([lo, hi])) / 2]
    tnm = 0.5
    for it in range(2, _JMAX + 1):  # R's iteration counter
        tnm = tnm * 2
        if it == 2:
            x = np.array([_r_mean2(lo, hi)])
        else:
            step = width / tnm
            x = _r_seq_by(lo + step / 2, hi - step / 2, step)
        chs = width * crossprod_at(x) / tnm
        s.append((s[-1] + chs) / 2)
        if it >= 5:
            est, dy = _neville_at_zero(h[it - 5 : it], s[it - 5 : it])
            errval = float(np.max(np.abs(dy)))
            ssqval = float(np.max(np.abs(est)))
            crit = errval / ssqval if ssqval > 0 else errval
            if not np.isfinite(crit):
                raise ValueError(
                    "r_inprod: the integrand is NaN somewhere in "
                    f"[{lo}, {hi}] (R stops here too); check rng and the "
                    "bases' ranges.",
                )
            if crit < _EPS and it >= _JMIN:
                return est
        # R stores the current sum as the start of the next round.
        h[it] = 0.25 * h[it - 1]
    warnings.warn(
        "r_inprod: Romberg integration did not converge in 15 rounds "
        "(R warns 'Failure to converge.'); returning the last estimate.",
        RuntimeWarning,
        stacklevel=3,
    )
    return est


def _as_coef(coef: ArrayLike | None, rb: _RBasis, name: str) -> NDArray | None:
    if coef is None:
        return None
    arr = np.asarray(coef, dtype=float)
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[0] != rb.nbasis:
        raise ValueError(
            f"{name} must have R's layout (nbasis, ncurves) = ({rb.nbasis}, n); "
            f"got shape {arr.shape}. Transpose scikit-fda coefficients "
            "(samples first) with .T.",
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values.")
    return arr


def _split_fd(obj: object, coef: ArrayLike | None, name: str) -> tuple[_RBasis, NDArray | None]:
    """Accept a basis (+ optional R-layout coefs) or a univariate FDataBasis."""
    if isinstance(obj, FDataBasis):
        if coef is not None:
            raise ValueError(
                f"{name} is an FDataBasis, which carries its own coefficients; do not pass coef for it as well.",
            )
        if obj.dim_codomain != 1:
            raise ValueError(
                f"{name} must be univariate (R's inprod rejects multivariate "
                "fd objects); call r_inprod once per variable.",
            )
        rb = _as_rbasis(obj.basis, name)
        return rb, _as_coef(np.asarray(obj.coefficients).T, rb, name)
    rb = _as_rbasis(obj, name)
    return rb, _as_coef(coef, rb, f"coef for {name}")


def r_inprod(
    basis1: BasisLike,
    basis2: BasisLike | None = None,
    lfd1: LfdLike = 0,
    lfd2: LfdLike = 0,
    *,
    coef1: ArrayLike | None = None,
    coef2: ArrayLike | None = None,
    rng: tuple[float, float] | None = None,
    wtfd: FDataBasis | None = None,
) -> NDArray:
    """Inner products exactly as R fda 6.3.0's ``inprod`` computes them.

    Integrates ``(L1 f_i)(t) (L2 g_j)(t)`` over ``rng`` with R's Romberg
    scheme (see the module docstring): the same sub-intervals, points,
    extrapolation and stopping rule, so the result carries R's ~1e-6
    relative integration error and matches R to rounding.

    Parameters
    ----------
    basis1, basis2 : skfda Basis or univariate FDataBasis
        R's ``fdobj1``/``fdobj2``.  A basis stands for the fd object with
        identity coefficients (R's ``fdchk``).  ``basis2=None`` is R's default
        constant function (``1/sqrt(width)`` for a Fourier ``basis1``).
    lfd1, lfd2 : int or LinearDifferentialOperator
        Operators applied before multiplying (unit leading weight).
    coef1, coef2 : array_like of shape (nbasis, ncurves), optional
        Coefficients in R's layout (basis functions in rows), for bases.
    rng : (float, float), optional
        Integration limits, inside ``basis1``'s range (default: that range).
    wtfd : univariate one-curve FDataBasis, optional
        R's weight function: the integrand is multiplied by its values.

    Returns
    -------
    ndarray of shape (ncurves1, ncurves2)

    Examples
    --------
    >>> from skfda.representation.basis import BSplineBasis
    >>> b = BSplineBasis((0.0, 1.0), n_basis=5, order=2)
    >>> g = r_inprod(b, b)
    >>> g.shape, bool(np.allclose(g, g.T))
    ((5, 5), True)
    >>> round(float(g[0, 0]), 6)            # exact value 0.25 / 3
    0.083333
    """
    rb1, c1 = _split_fd(basis1, coef1, "basis1")
    if basis2 is None:
        if coef2 is not None:
            raise ValueError("coef2 given without basis2; pass the basis too.")
        rb2, c2 = kind_of(rb1.r_unit_function()), None
    else:
        rb2, c2 = _split_fd(basis2, coef2, "basis2")
    L1, L2 = _as_rlfd(lfd1, "lfd1"), _as_rlfd(lfd2, "lfd2")
    range1 = rb1.rangeval
    if rng is None:
        lo, hi = range1
    else:
        lo, hi = (float(v) for v in rng)
        if not lo < hi:
            raise ValueError(f"rng must be increasing (lo < hi), got {rng}.")
    if lo < range1[0] or hi > range1[1]:
        raise ValueError(
            f"rng {(lo, hi)} lies outside basis1's range {range1} (R: 'Limits of integration are inadmissible.').",
        )
    nrep1 = rb1.nbasis if c1 is None else c1.shape[1]
    nrep2 = rb2.nbasis if c2 is None else c2.shape[1]

    if (c1 is not None and np.all(c1 == 0)) or (c2 is not None and np.all(c2 == 0)):
        return np.zeros((nrep1, nrep2))
    weight = None
    if wtfd is not None:
        if not isinstance(wtfd, FDataBasis) or wtfd.n_samples != 1:
            raise TypeError("wtfd must be a one-curve FDataBasis (R's weight fd object), or None for no weight.")
        rbw, cw = _split_fd(wtfd, None, "wtfd")
        assert cw is not None
        weight = (rbw, cw)
    return _integrate((rb1, c1, L1), (rb2, c2, L2), lo, hi, weight)


_Side = tuple[_RBasis, "NDArray | None", _RLfd]


def _integrate(
    side1: _Side, side2: _Side, lo: float, hi: float, weight: tuple[_RBasis, NDArray] | None = None
) -> NDArray:
    """R's ``inprod`` loop: Romberg over the pieces between repeated knots."""
    splits = sorted(set(side1[0].r_knot_splits() + side2[0].r_knot_splits()))
    # R 4.2.2 evaluates `knotmult > rng[1] && knotmult < rng[2]` on the first
    # element only (R >= 4.3 errors): all splits are kept or none.
    if splits and not (lo < splits[0] < hi):
        splits = []
    rngvec = [lo, *splits, hi]

    def crossprod_at(x: NDArray) -> NDArray:
        return _crossprod_fd(x, side1, side2, weight)

    total: NDArray | float = 0.0
    nrng = len(rngvec)
    for irng in range(1, nrng):
        a, b = rngvec[irng - 1], rngvec[irng]
        if irng > 1:  # step off the repeated knot, as R does
            a = a + KNOT_NUDGE
        if irng < nrng - 1:
            b = b - KNOT_NUDGE
        total = total + _romberg(a, b, crossprod_at)
    return np.asarray(total)


# --------------------------------------------------------------------------
# R's penalty matrices (eval.penalty -> fourierpen / bsplinepen / ...)
# --------------------------------------------------------------------------


def _inprod_rb(rb: _RBasis, lfd: _RLfd, rng: tuple[float, float]) -> NDArray:
    """Numerical ``inprod(basis, basis, Lfd, Lfd, rng)`` on an R basis (the kinds' fallback)."""
    return _integrate((rb, None, lfd), (rb, None, lfd), *rng)


def r_eval_penalty(
    basis: Basis,
    lfd: LfdLike = 0,
    rng: tuple[float, float] | None = None,
) -> NDArray:
    """Penalty (or Gram) matrix exactly as R fda 6.3.0's ``eval.penalty``.

    Dispatches like R: Fourier -> ``fourierpen`` (closed-form diagonal when
    width/period is an integer and the operator is a plain derivative, else
    numerical ``inprod``); B-spline -> ``bsplinepen`` (exact polynomial
    integral for a plain derivative, numerical ``inprod`` for weighted
    operators, sub-ranges or repeated breaks, and R's monomial substitute when
    there are no interior knots); monomial -> ``monomialpen``; constant ->
    ``width``.  The result is symmetrised ``(P + P.T) / 2`` as R does.

    Parameters
    ----------
    basis : skfda Basis
        ``FourierBasis``, ``BSplineBasis``, ``ConstantBasis`` or ``MonomialBasis``.
    lfd : int or LinearDifferentialOperator
        The operator L of ``int (L b_i)(L b_j)``; unit leading weight.
    rng : (float, float), optional
        Integration range; R uses it for B-spline bases only.

    Returns
    -------
    ndarray of shape (n_basis, n_basis)

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> r_eval_penalty(FourierBasis((0, 1), n_basis=3), 1).round(4)
    array([[ 0.    ,  0.    ,  0.    ],
           [ 0.    , 39.4784,  0.    ],
           [ 0.    ,  0.    , 39.4784]])
    """
    rb = _as_rbasis(basis)
    L = _as_rlfd(lfd)
    if rng is None:
        rng_t = rb.rangeval
    else:
        rng_t = (float(rng[0]), float(rng[1]))
        if not (rb.rangeval[0] <= rng_t[0] < rng_t[1] <= rb.rangeval[1]):
            raise ValueError(
                f"rng {rng} must be an increasing sub-range of the basis range {rb.rangeval}.",
            )
    pen = rb.r_penalty(L, rng_t, _inprod_rb)
    return (pen + pen.T) / 2
