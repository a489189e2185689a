"""The paper's f-PCA filter as an sklearn-style transformer.

Haratian et al. (2014, eq. 17) split each session curve into the part carried
by the ``L`` dominant functional principal components ("global") and the rest
("filtered" out), and keep the former: marker-placement errors change from
session to session in ways the dominant modes of the motion do not.

:class:`FPCAFilter` fits the curves with a basis (R-compatible
:func:`mocapfda.rfda.smooth_basis`), runs :func:`mocapfda.rfda.pca_fd` over
the sessions, and returns the curves rebuilt from the mean (when centred) and
the kept modes, as the same kind of scikit-fda object that came in.

Design decisions (also in the class docstring):

* **Centring is the default** (``centerfns=True``, as R's ``pca.fd``). The
  paper's equation (11) is an uncentred second moment, but its text says the
  mean is usually subtracted, and centring is what makes "keep L modes" mean
  "keep the mean motion plus the L largest ways sessions differ from it";
  uncentred, the first mode mostly reproduces the mean shape and one mode of
  between-session variation fewer is kept for the same ``L``.
* **Grid input is filtered subtractively**: ``filtered = X - (discarded
  modes)``, which equals mean + kept modes + the basis-fit residual on the
  grid. The filter then removes between-session modes and nothing else; it
  does not smooth, and keeping every mode returns the input exactly.
  ``keep_residual=False`` drops the fit residual too (filter *and* smooth).
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda import FDataBasis, FDataGrid
from skfda.representation.basis import Basis, FourierBasis, VectorValuedBasis
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.exceptions import NotFittedError

from mocapfda import rfda

__all__ = ["FPCAFilter", "default_n_basis"]

_FloatArray = NDArray[np.float64]

# Cumulative variance proportions are sums of rounded numbers; a threshold hit
# "exactly" (e.g. 1.0, or 0.85 from modes of 0.6 and 0.25) must count as hit.
_THRESHOLD_SLACK = 1e-12

# Upper bound for the default Fourier basis: 25 harmonics describe gait and
# robot-arm cycles with room to spare (their spectra die out by ~10).
_MAX_DEFAULT_N_BASIS = 51


def default_n_basis(n_points: int) -> int:
    """Number of Fourier functions used when no basis is given.

    The odd number ``2 * (n_points // 4) + 1`` (about half the points),
    capped at 51. Half the points keeps the least-squares fit well determined
    (two samples per coefficient or more, so it does not interpolate noise),
    and odd is what a Fourier basis needs (a constant plus sine/cosine pairs).

    Parameters
    ----------
    n_points : int
        Number of sample points per curve (at least 2).

    Returns
    -------
    int

    Examples
    --------
    >>> default_n_basis(101)
    51
    >>> default_n_basis(21)
    11
    >>> default_n_basis(3)
    1
    """
    if n_points < 2:
        raise ValueError(f"curves need at least 2 sample points to fit a basis, got {n_points}.")
    return min(2 * (n_points // 4) + 1, _MAX_DEFAULT_N_BASIS)


class FPCAFilter(TransformerMixin, BaseEstimator):
    """Functional-PCA filter: keep the mean and the ``L`` dominant modes.

    ``fit`` learns the modes of variation across the sessions (curves) of one
    variable, or of several variables at once (multivariate f-PCA, as R's
    ``pca.fd`` on a 3-D coefficient array); ``transform`` rebuilds curves
    from the mean and the kept modes and returns the same kind of FData as
    its input.

    Parameters
    ----------
    n_components : int or None, default 1
        Number ``L`` of modes kept. ``None`` selects ``L`` with
        ``variance_threshold``. Exactly one of the two must be given.
        ``0`` (centred only) keeps the mean curve alone: every curve is
        replaced by the sessions' mean, the limit of the filter and a
        yardstick for what any ``L`` can gain.
    variance_threshold : float in (0, 1] or None, default None
        Keep the smallest ``L`` whose cumulative proportion of variance
        (``pca_.values`` over their sum, R's ``varprop``) reaches it.
    centerfns : bool, default True
        Subtract the mean curve before the PCA (R's ``pca.fd`` default, and
        the paper's text). ``False`` is the paper's equation (11), an
        uncentred second moment; then ``mean_`` is the zero function.
    basis : skfda Basis or None, default None
        Basis on which grid input is fitted (one scalar basis, used for every
        variable). ``None``: a :class:`~skfda.representation.basis.FourierBasis`
        over the grid's domain with :func:`default_n_basis` functions. Must be
        ``None`` for FDataBasis input, which is analysed on its own basis.
    n_basis : int or None, default None
        Size of the default Fourier basis (odd). Only with ``basis=None``.
    lambda_ : float, default 0.0
        Roughness penalty of the basis fit (:func:`mocapfda.rfda.fdpar`).
        Grid input only.
    lfd : int, LinearDifferentialOperator or None, default None
        Penalised derivative for ``lambda_ > 0``; ``None`` is ``fdpar``'s
        default. Grid input only.
    inprod : {"exact", "r"}, default "exact"
        Inner-product method forwarded to :func:`mocapfda.rfda.pca_fd`. With
        ``"r"`` the projections (``scores_``, ``transform``, ``project``) are
        R's numerical ``inprod`` of the centred curves against the kept
        harmonics, so the filtered curves reproduce a reconstruction from
        R's ``pca.fd(fd, nharm = L)`` to rounding (measured: 3e-13 relative).
    keep_residual : bool, default True
        Grid input only: add the basis-fit residual back, so the filter
        removes the discarded modes and nothing else (and keeping every mode
        is the identity). ``False`` returns the basis reconstruction: it
        smooths as well as filters.

    Attributes
    ----------
    n_components_ : int
        ``L``, the number of modes kept.
    n_available_ : int
        Number of modes that can be nonzero: ``min(K * n_vars, N)``
        uncentred, ``min(K * n_vars, N - 1)`` centred, for ``K`` basis
        functions, ``n_vars`` variables and ``N`` curves. Keeping all of
        them reproduces the fitted curves.
    components_ : FDataBasis
        The ``L`` kept harmonics (eigenfunctions), orthonormal in L2 (summed
        over variables for several variables).
    explained_variance_ : ndarray of shape (L,)
        Their eigenvalues (R's ``values``: divided by ``N``, not ``N - 1``).
    explained_variance_ratio_ : ndarray of shape (L,)
        Eigenvalues over the sum of all eigenvalues (R's ``varprop``).
    scores_ : ndarray of shape (N, L)
        Scores of the training curves on the kept modes. For several
        variables these are the totals over variables; R's per-variable
        scores are ``pca_.scores``.
    mean_ : FDataBasis
        Mean curve (one sample); the zero function when ``centerfns=False``.
    pca_ : mocapfda.rfda.PcaFd
        The full :func:`~mocapfda.rfda.pca_fd` result, with all
        ``n_available_`` harmonics and every eigenvalue.
    basis_ : Basis
        Basis the curves are represented on (a ``VectorValuedBasis`` of
        identical components for several variables).
    grid_points_ : ndarray or None
        Grid of the training curves (``None`` for FDataBasis input).

    Notes
    -----
    With ``c_i`` the basis coefficients of curve ``i``, ``m`` the mean (zero
    if uncentred) and ``h_1..h_L`` the kept harmonics, the filtered curve is
    ``m + sum_l <c_i - m, h_l> h_l`` (inner products in L2), plus the basis
    fit residual on the grid when ``keep_residual=True``. New curves are
    projected on the fitted mean and harmonics. With ``lambda_=0`` the filter
    is a projection: filtering filtered curves changes nothing.

    ``transform`` and :meth:`project` use one Gram matrix for every input, so
    they are a fixed linear map. In the default ``inprod="exact"`` mode
    ``project(X_train)`` equals ``scores_`` (and ``pca_.scores``) to
    rounding; with ``inprod="r"`` and several variables, R's scores carry the
    error of R's per-variable Romberg quadrature (relative ~1e-7) and the two
    differ by that much.

    Examples
    --------
    Ten sessions of one joint angle that differ by an offset (the dominant
    mode) and by a small sine-shaped placement error:

    >>> import numpy as np
    >>> from skfda import FDataGrid
    >>> t = np.linspace(0, 1, 51)
    >>> rng = np.random.default_rng(0)
    >>> a, b = rng.normal(size=(2, 10, 1))
    >>> curves = 20 * np.cos(2 * np.pi * t) + 5 * a + 0.5 * b * np.sin(4 * np.pi * t)
    >>> X = FDataGrid(curves, grid_points=t, domain_range=(0, 1))
    >>> filt = FPCAFilter(n_components=1).fit(X)
    >>> filt.n_components_, bool(filt.explained_variance_ratio_[0] > 0.99)
    (1, True)
    >>> Y = filt.transform(X)
    >>> type(Y).__name__, Y.data_matrix.shape
    ('FDataGrid', (10, 51, 1))

    The sine-shaped errors' between-session variance drops by more than half
    (not to zero: with 10 sessions the estimated mode leans a little towards
    the noise):

    >>> from mocapfda.metrics import between_session_variance
    >>> before = between_session_variance(curves - 5 * a)
    >>> after = between_session_variance(Y.data_matrix[..., 0] - 5 * a)
    >>> bool(after < 0.5 * before)
    True

    Keeping every mode (``n_available_``) returns the input:

    >>> filt.n_available_
    9
    >>> full = FPCAFilter(n_components=9).fit(X)
    >>> bool(np.allclose(full.transform(X).data_matrix, X.data_matrix, rtol=0, atol=1e-10))
    True
    """

    def __init__(
        self,
        n_components: int | None = 1,
        *,
        variance_threshold: float | None = None,
        centerfns: bool = True,
        basis: Basis | None = None,
        n_basis: int | None = None,
        lambda_: float = 0.0,
        lfd: Any = None,
        inprod: str = "exact",
        keep_residual: bool = True,
    ) -> None:
        # sklearn convention: store the arguments untouched; check them in fit.
        self.n_components = n_components
        self.variance_threshold = variance_threshold
        self.centerfns = centerfns
        self.basis = basis
        self.n_basis = n_basis
        self.lambda_ = lambda_
        self.lfd = lfd
        self.inprod = inprod
        self.keep_residual = keep_residual

    # ------------------------------------------------------------------ fit

    def fit(self, X: FDataGrid | FDataBasis, y: Any = None) -> FPCAFilter:
        """Fit the basis (grid input) and the functional PCA over the curves.

        Parameters
        ----------
        X : FDataGrid or FDataBasis
            ``N >= 2`` curves (sessions) of one or several variables.
        y : ignored
            Present for sklearn pipelines.

        Returns
        -------
        self : FPCAFilter
        """
        self._check_params()
        _check_fdata(X, "X")
        if X.n_samples < 2:
            raise ValueError(
                f"FPCAFilter needs at least 2 curves to find modes of variation across them, got {X.n_samples}."
            )
        if isinstance(X, FDataGrid):
            fd = self._fit_grid(X)
        else:
            fd = self._fit_basis(X)

        n_vars = fd.dim_codomain
        n_scalar = self._scalar_basis.n_basis
        n_curves = fd.n_samples
        self.n_vars_ = n_vars
        self.n_available_ = min(n_scalar * n_vars, n_curves - (1 if self.centerfns else 0))
        if self.n_available_ < 1:  # pragma: no cover - excluded by the N >= 2 check
            raise ValueError("no mode of variation is available; pass more curves.")

        self.pca_ = rfda.pca_fd(fd, nharm=self.n_available_, centerfns=self.centerfns, inprod=self.inprod)
        values = np.asarray(self.pca_.values, dtype=float)
        total = float(values.sum())
        ratio = values / total if total > 0 else np.zeros_like(values)
        self.n_components_ = self._choose_n_components(ratio)
        n_keep = self.n_components_

        # Harmonic coefficients in scikit-fda layout, (n_available, n_vars * K).
        harm_coef = np.asarray(self.pca_.harmonics.coefficients, dtype=float)
        self._harm_coef = harm_coef[:n_keep]
        self.components_ = self.pca_.harmonics[:n_keep]
        self.explained_variance_ = values[:n_keep].copy()
        self.explained_variance_ratio_ = ratio[:n_keep].copy()
        self.scores_ = _total_scores(np.asarray(self.pca_.scores, dtype=float))[:, :n_keep]

        if self.centerfns:
            self._mean_coef = np.asarray(self.pca_.meanfd.coefficients, dtype=float).reshape(1, -1)
        else:
            self._mean_coef = np.zeros((1, harm_coef.shape[1]))
        self.mean_ = FDataBasis(self.basis_, self._mean_coef.copy())
        if self.inprod == "r":
            # R's numerical scores depend on which harmonics are integrated at
            # once: recompute them against the kept ones, as transform will
            # (and as R's pca.fd with nharm = L returns them)
            self._gram = None
            self.scores_ = self._project(np.asarray(fd.coefficients, dtype=float))
        else:
            # exact Gram matrix of the scalar basis: projections of new curves
            # use the inner product pca_fd used for the training scores
            self._gram = self._scalar_gram()
        return self

    def _fit_grid(self, X: FDataGrid) -> FDataBasis:
        """Smooth grid curves on the basis; remember what transform needs to repeat it."""
        if X.dim_domain != 1:
            raise ValueError(f"X must be curves (dim_domain=1), got dim_domain={X.dim_domain}.")
        data = np.asarray(X.data_matrix, dtype=float)
        _check_finite(data, "X")
        grid = np.asarray(X.grid_points[0], dtype=float)
        if self.basis is None:
            n_basis = default_n_basis(grid.size) if self.n_basis is None else self.n_basis
            scalar = FourierBasis(domain_range=X.domain_range[0], n_basis=n_basis)
        else:
            scalar = self.basis
        if scalar.n_basis > grid.size:
            raise ValueError(
                f"the basis has {scalar.n_basis} functions but the curves only {grid.size} points; "
                f"use a smaller basis (n_basis <= {grid.size})."
            )
        par = rfda.fdpar(scalar, lfd=self.lfd, lambda_=float(self.lambda_))
        # R layout: points x curves [x variables].
        y = np.moveaxis(data, 0, 1)
        if X.dim_codomain == 1:
            y = y[..., 0]
        result = rfda.smooth_basis(grid, y, par)
        fd = result.fd
        self._scalar_basis = scalar
        self.basis_ = fd.basis
        self.grid_points_ = grid
        self._domain_range = X.domain_range
        # y2cmap maps sampled values to coefficients; reusing it makes the fit
        # of new curves identical to smooth_basis on them, without refitting.
        self._y2cmap = np.asarray(result.y2cmap, dtype=float)
        self._phi = np.asarray(rfda.basis_matrix(scalar, grid), dtype=float)  # (n_points, K), as smooth_basis
        return fd

    def _fit_basis(self, X: FDataBasis) -> FDataBasis:
        if self.basis is not None or self.n_basis is not None or self.lambda_ != 0 or self.lfd is not None:
            raise ValueError(
                "basis, n_basis, lambda_ and lfd configure the fit of grid data; FDataBasis input is "
                "analysed on its own basis. Leave them at their defaults, or convert first with "
                "X.to_basis(your_basis)."
            )
        _check_finite(np.asarray(X.coefficients, dtype=float), "X")
        basis = X.basis
        if isinstance(basis, VectorValuedBasis):
            components = list(basis.basis_list)
            if any(c != components[0] for c in components[1:]):
                raise ValueError(
                    "multivariate FDataBasis input must use the same basis for every variable "
                    "(a VectorValuedBasis of identical components); refit the variables on one basis."
                )
            scalar = components[0]
        else:
            scalar = basis
        self._scalar_basis = scalar
        self.basis_ = basis
        self.grid_points_ = None
        return X

    # ------------------------------------------------------------ transform

    def transform(self, X: FDataGrid | FDataBasis) -> FDataGrid | FDataBasis:
        """Filter curves: mean plus the kept modes (plus grid residual).

        Parameters
        ----------
        X : FDataGrid or FDataBasis
            The kind of data ``fit`` saw: an FDataGrid on the same grid, or an
            FDataBasis on the same basis, with the same number of variables.
            May be new curves; they are projected on the fitted modes.

        Returns
        -------
        FDataGrid or FDataBasis
            Same kind, grid or basis, and metadata as ``X``.
        """
        coef, residual = self._coefficients(X)
        kept = self._mean_coef + self._project(coef) @ self._harm_coef
        if isinstance(X, FDataBasis):
            return X.copy(coefficients=kept)
        values = self._evaluate(kept)
        if self.keep_residual:
            values = values + residual
        return X.copy(data_matrix=values)

    def project(self, X: FDataGrid | FDataBasis) -> _FloatArray:
        """Scores of curves on the kept modes, ``<x_i - mean, h_l>``.

        Parameters
        ----------
        X : FDataGrid or FDataBasis
            As for :meth:`transform`.

        Returns
        -------
        ndarray of shape (n_samples, n_components_)
            For the training curves this equals ``scores_``.
        """
        coef, _ = self._coefficients(X)
        return self._project(coef)

    def inverse_transform(self, scores: ArrayLike) -> FDataGrid | FDataBasis:
        """Curves from scores: ``mean_ + scores @ components_``.

        Parameters
        ----------
        scores : array_like of shape (n, n_components_) or (n, n_components_, n_vars_)
            Scores on the kept modes; a per-variable array (R's layout, as in
            ``pca_.scores``) is summed over variables first.

        Returns
        -------
        FDataGrid or FDataBasis
            An FDataGrid on ``grid_points_`` when fitted on grid data (the
            basis reconstruction: no residual is known for bare scores),
            otherwise an FDataBasis on ``basis_``.
        """
        self._check_fitted()
        s = np.asarray(scores, dtype=float)
        if s.ndim == 3 and s.shape[2] == self.n_vars_:
            s = s.sum(axis=2)
        if s.ndim != 2 or s.shape[1] != self.n_components_:
            raise ValueError(
                f"scores must have shape (n, {self.n_components_}) (or (n, {self.n_components_}, "
                f"{self.n_vars_}) per variable), got {s.shape}."
            )
        _check_finite(s, "scores")
        coef = self._mean_coef + s @ self._harm_coef
        if self.grid_points_ is None:
            return FDataBasis(self.basis_, coef)
        return FDataGrid(self._evaluate(coef), grid_points=self.grid_points_, domain_range=self._domain_range)

    # -------------------------------------------------------------- helpers

    def _coefficients(self, X: FDataGrid | FDataBasis) -> tuple[_FloatArray, _FloatArray | None]:
        """Coefficients ``(n, n_vars * K)`` of ``X`` on ``basis_``, and the grid residual."""
        self._check_fitted()
        _check_fdata(X, "X")
        if X.dim_codomain != self.n_vars_:
            raise ValueError(
                f"X has {X.dim_codomain} variables but the filter was fitted on {self.n_vars_}; "
                f"pass curves of the same variables."
            )
        if isinstance(X, FDataBasis):
            if self.grid_points_ is not None:
                raise TypeError(
                    "the filter was fitted on FDataGrid; pass an FDataGrid on the same grid "
                    "(e.g. X.to_grid(filt.grid_points_)), or refit on FDataBasis."
                )
            if X.basis != self.basis_:
                raise ValueError(
                    f"X is on a different basis ({X.basis}) from the fitted one ({self.basis_}); "
                    f"convert it with X.to_basis(filt.basis_) or refit."
                )
            coef = np.asarray(X.coefficients, dtype=float)
            _check_finite(coef, "X")
            return coef, None
        if self.grid_points_ is None:
            raise TypeError(
                "the filter was fitted on FDataBasis; pass an FDataBasis on the same basis "
                "(e.g. X.to_basis(filt.basis_)), or refit on FDataGrid."
            )
        grid = np.asarray(X.grid_points[0], dtype=float)
        if grid.shape != self.grid_points_.shape or not np.allclose(grid, self.grid_points_, rtol=1e-12, atol=0):
            raise ValueError(
                "X is sampled on a different grid from the curves the filter was fitted on; "
                "resample it on filt.grid_points_ (e.g. with mocapfda.time_normalise) or refit."
            )
        data = np.asarray(X.data_matrix, dtype=float)
        _check_finite(data, "X")
        # (K, n_points) @ (n, n_points, n_vars) -> (n, n_vars, K) -> blocks per variable.
        coef = np.einsum("kp,npv->nvk", self._y2cmap, data).reshape(data.shape[0], -1)
        residual = data - self._evaluate(coef)
        return coef, residual

    def _project(self, coef: _FloatArray) -> _FloatArray:
        """L2 scores ``<c - mean, h>`` summed over variables.

        Exact mode: the Gram matrix acts per variable block. ``inprod="r"``:
        R's numerical ``inprod(x - mean, h)`` per variable, as R's ``pca.fd``
        computes its scores: R's integration stops on a test of the integrands
        themselves, so only integrating these curves against these harmonics
        reproduces R's scores (a Gram-matrix projection differs from them by
        R's integration error, ~1e-4 relative on B-splines).
        """
        n = coef.shape[0]
        centred = (coef - self._mean_coef).reshape(n, self.n_vars_, -1)
        if self.inprod != "r":
            return (centred @ self._gram).reshape(n, -1) @ self._harm_coef.T
        harm = self._harm_coef.reshape(self._harm_coef.shape[0], self.n_vars_, -1)
        scores = np.zeros((n, harm.shape[0]))
        if harm.shape[0] == 0:
            return scores
        for v in range(self.n_vars_):
            scores += rfda.inprod(
                FDataBasis(self._scalar_basis, centred[:, v, :]),
                FDataBasis(self._scalar_basis, harm[:, v, :]),
                inprod="r",
            )
        return scores

    def _evaluate(self, coef: _FloatArray) -> _FloatArray:
        """Values ``(n, n_points, n_vars)`` of block coefficients on the training grid."""
        n = coef.shape[0]
        blocks = coef.reshape(n, self.n_vars_, -1)
        return np.einsum("pk,nvk->npv", self._phi, blocks)

    def _scalar_gram(self) -> _FloatArray:
        """Exact L2 Gram matrix of the scalar basis, as ``pca_fd``'s exact-mode scores use it."""
        return np.asarray(rfda.inprod(self._scalar_basis, self._scalar_basis), dtype=float)

    def _choose_n_components(self, ratio: _FloatArray) -> int:
        available = self.n_available_
        if self.n_components is not None:
            if self.n_components > available:
                raise ValueError(
                    f"n_components={self.n_components} but only {available} modes can be nonzero here "
                    f"(min(K*n_vars, N{' - 1' if self.centerfns else ''}) = {available}); pass "
                    f"n_components <= {available}, or a variance_threshold."
                )
            return int(self.n_components)
        if not ratio.any():
            raise ValueError(
                "all curves are identical (total variance 0), so variance_threshold cannot choose "
                "a number of modes; pass n_components instead."
            )
        cumulative = np.cumsum(ratio[:available])
        reached = np.flatnonzero(cumulative >= self.variance_threshold - _THRESHOLD_SLACK)
        return int(reached[0]) + 1 if reached.size else available

    def _check_params(self) -> None:
        n, thr = self.n_components, self.variance_threshold
        if (n is None) == (thr is None):
            raise ValueError(
                "give exactly one of n_components (an int) and variance_threshold (in (0, 1]); "
                f"got n_components={n!r}, variance_threshold={thr!r}. For a threshold use "
                "FPCAFilter(n_components=None, variance_threshold=0.9)."
            )
        if n is not None:
            if isinstance(n, bool) or not isinstance(n, numbers.Integral):
                raise TypeError(f"n_components must be an int or None, got {type(n).__name__}.")
            if n < 0:
                raise ValueError(f"n_components must be >= 0, got {n}.")
            if n == 0 and not self.centerfns:
                raise ValueError(
                    "n_components=0 with centerfns=False would keep nothing (the uncentred filter has no "
                    "mean to fall back on); pass n_components >= 1, or centerfns=True to keep the mean only."
                )
        if thr is not None:
            if isinstance(thr, bool) or not isinstance(thr, numbers.Real):
                raise TypeError(f"variance_threshold must be a float in (0, 1], got {type(thr).__name__}.")
            if not 0 < thr <= 1:
                raise ValueError(f"variance_threshold must be in (0, 1], got {thr}.")
        for name in ("centerfns", "keep_residual"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise TypeError(f"{name} must be True or False, got {getattr(self, name)!r}.")
        if self.basis is not None:
            if not isinstance(self.basis, Basis) or isinstance(self.basis, VectorValuedBasis):
                raise TypeError(
                    "basis must be one scalar scikit-fda Basis (it is used for every variable), "
                    f"got {type(self.basis).__name__}."
                )
            if self.basis.dim_domain != 1 or self.basis.dim_codomain != 1:
                raise ValueError("basis must map time to one value (dim_domain=1, dim_codomain=1).")
            if self.n_basis is not None:
                raise ValueError("n_basis sizes the default Fourier basis; pass either basis or n_basis, not both.")
        if self.n_basis is not None:
            nb = self.n_basis
            if isinstance(nb, bool) or not isinstance(nb, numbers.Integral) or nb < 1 or nb % 2 == 0:
                raise ValueError(
                    f"n_basis must be an odd int >= 1 (a Fourier basis is a constant plus sine/cosine "
                    f"pairs), got {nb!r}."
                )
        lam = self.lambda_
        if isinstance(lam, bool) or not isinstance(lam, numbers.Real) or not np.isfinite(lam) or lam < 0:
            raise ValueError(f"lambda_ must be a finite number >= 0, got {lam!r}.")

    def _check_fitted(self) -> None:
        # sklearn's check_is_fitted would treat the *parameter* lambda_ as a
        # fitted attribute (trailing underscore), so check pca_ directly.
        if not hasattr(self, "pca_"):
            raise NotFittedError("this FPCAFilter is not fitted yet; call fit(X) first.")


def _check_fdata(X: Any, name: str) -> None:
    if not isinstance(X, (FDataGrid, FDataBasis)):
        raise TypeError(
            f"{name} must be an skfda FDataGrid or FDataBasis, got {type(X).__name__}; wrap arrays "
            f"with skfda.FDataGrid(values, grid_points=t)."
        )


def _check_finite(values: _FloatArray, name: str) -> None:
    bad = ~np.isfinite(values)
    if bad.any():
        curves = np.unique(np.nonzero(bad)[0])
        raise ValueError(
            f"{name} contains NaN or infinite values (in curves {curves.tolist()[:10]}); the filter "
            f"needs complete curves. Interpolate the gaps or drop those curves first."
        )


def _total_scores(scores: _FloatArray) -> _FloatArray:
    """R's per-variable scores ``(N, nharm, nvar)`` summed to scores on the joint modes."""
    return scores.sum(axis=2) if scores.ndim == 3 else scores
