"""The paper's f-PCA filter as a scikit-learn / scikit-fda transformer.

Haratian et al. (2014, eq. 17) split each session curve into the part carried
by the ``L`` dominant functional principal components ("global") and the rest
("filtered"), and keep the former: marker-placement errors change from
session to session in ways the dominant modes of the motion do not.

:class:`FPCAFilter` fits the curves with a basis (R-compatible
:func:`mocapfda.rfda.smooth_basis`), runs :func:`mocapfda.rfda.pca_fd` over
the sessions, and returns the filtered curves as the same kind of scikit-fda
object that came in.

Design decisions (also in the class docstring):

* **Centring is the default** (``centering=True``, as R's ``pca.fd`` and
  scikit-fda's ``FPCA``). The paper's equation (11) is an uncentred second
  moment, but its text says the mean is usually subtracted, and centring is
  what makes "keep L modes" mean "keep the mean motion plus the L largest
  ways sessions differ from it".
* **Grid input is filtered subtractively**: ``filtered = X - (discarded
  modes)``, which equals mean + kept modes + the basis-fit residual on the
  grid. The filter then removes between-session modes and nothing else; it
  does not smooth, and keeping every mode returns the input exactly.
  ``keep_residual=False`` drops the fit residual too (filter *and* smooth).
* **The default basis is a cubic B-spline basis**, safe for curves that are
  not periodic (a stance phase, a jump, a reach). A Fourier basis forces the
  fit to join its two ends and misfits curves whose ends differ (by up to
  25 deg at the ends on a real 6 -> 43 deg stance-phase knee curve); pass
  ``basis=FourierBasis(...)`` for periodic cycles, as the gait and robot-arm
  experiments do.
* **Two readings of "keep"** (``keep``): ``"dominant"`` is the paper's filter
  as its text describes it (keep the mean and the ``L`` dominant modes);
  ``"minor"`` removes the ``L`` dominant modes and keeps the rest. The paper's
  equation (17) names the sum of the *minor* modes ``x^(filtered)``, so
  ``"minor"`` is the literal reading of that term, and it is the reading that
  reproduces the paper's gait numbers in our simulation (see
  :mod:`mocapfda.experiments.gait`); it is not the filter the paper's text
  describes.
"""

from __future__ import annotations

import numbers
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda import FDataBasis, FDataGrid
from skfda.representation.basis import Basis, BSplineBasis, FourierBasis, VectorValuedBasis
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted

from mocapfda import rfda
from mocapfda._validate import check_finite
from mocapfda.placement import PlacementFilter, PlacementSpaceFilter, placement_share

__all__ = [
    "FPCAFilter",
    "Keep",
    "PeriodicMisfitWarning",
    "PlacementFilter",
    "PlacementSpaceFilter",
    "check_n_components",
    "default_n_basis",
    "loso_n_components",
    "periodic_basis",
    "placement_share",
]

_FloatArray = NDArray[np.float64]

# Cumulative variance proportions are sums of rounded numbers; a proportion hit
# "exactly" (e.g. 0.85 from modes of 0.6 and 0.25) must count as hit.
_THRESHOLD_SLACK = 1e-12

# Upper bound for the default B-spline basis (default_n_basis says why).
_MAX_DEFAULT_N_BASIS = 50

# A periodic basis on curves whose ends differ: warn when some curve's ends differ by more than
# _END_JUMP_SHARE of the variable's range, the fit's error near the ends is more than _END_MISFIT_SHARE
# of that range, AND more than _END_MISFIT_RATIO times its typical error inside (a systematic misfit at
# the ends, not noise). Measured: stance-phase knee curves (6 -> 43 deg) are missed near the ends by
# ~50 % of their range; the simulated gait cycles' Fourier fits by at most 2 %.
_END_JUMP_SHARE = 0.10
_END_MISFIT_SHARE = 0.05
_END_MISFIT_RATIO = 3.0

#: The two readings of "keep" (:class:`FPCAFilter`'s ``keep``).
Keep = Literal["dominant", "minor"]
_KEEP: tuple[Keep, ...] = ("dominant", "minor")

_COMPLETE = "the filter needs complete curves: interpolate the gaps or drop those curves first"


class PeriodicMisfitWarning(UserWarning):
    """A periodic (Fourier) basis was fitted to curves whose two ends differ.

    A Fourier basis forces the same value at both ends of the domain, so on
    curves that start and end at different values (a stance phase, a reach)
    its fit is off at the ends by about half the difference, and the modes
    are learnt from that misfit. Use a B-spline basis (``basis=None``, the
    default), or cut the curves so that their ends agree.
    """


_INTEGRATION = ("exact", "r")


def default_n_basis(n_points: int, *, periodic: bool = False) -> int:
    """The number of basis functions mocapfda fits to curves of ``n_points`` samples: one rule.

    About half the points, so the least-squares fit stays well determined (two samples per
    coefficient: it does not interpolate noise). B-splines (the filter's default basis):
    ``n_points // 2``, at least ``min(n_points, 4)`` and at most 50; the basis is cubic (order
    4), or of order ``n_basis`` when fewer than 4 functions fit the points. ``periodic=True``
    (a Fourier basis: a constant plus sine/cosine pairs, so an odd number):
    ``2 * (n_points // 4) + 1``, at most 51. 50 cubic B-splines (or 51 Fourier functions)
    follow gait, reach and jump curves sampled at 101 points to well under 0.01 deg.

    Parameters
    ----------
    n_points : int
        Number of sample points per curve (at least 2; 1 with ``periodic``).
    periodic : bool
        The size of a Fourier basis instead of a B-spline one.

    Returns
    -------
    int

    Examples
    --------
    >>> default_n_basis(101), default_n_basis(21), default_n_basis(3)
    (50, 10, 3)
    >>> default_n_basis(101, periodic=True), default_n_basis(21, periodic=True), default_n_basis(3, periodic=True)
    (51, 11, 1)
    """
    if periodic:
        if n_points < 1:
            raise ValueError(f"curves need at least 1 sample point to fit a Fourier basis, got {n_points}.")
        return min(2 * (int(n_points) // 4) + 1, _MAX_DEFAULT_N_BASIS + 1)
    if n_points < 2:
        raise ValueError(f"curves need at least 2 sample points to fit a basis, got {n_points}.")
    return min(max(n_points // 2, min(n_points, 4)), _MAX_DEFAULT_N_BASIS)


def check_n_components(
    n_components: int,
    n_sessions: int,
    *,
    centering: bool,
    n_basis: int,
    keep: str = "dominant",
    where: str = "",
) -> None:
    """Refuse, before any computing, an ``L`` that keeps every mode (the filter would change nothing).

    Centred f-PCA of N sessions on K basis functions has ``min(K, N - 1)``
    modes that can be nonzero, uncentred ``min(K, N)``. Keeping all of them
    returns the sessions unchanged, so a 0 % reduction would be printed beside
    the paper's numbers without meaning anything (with ``keep="minor"``,
    removing every mode leaves the mean: allowed). The message names the CLI
    options; ``where`` (e.g. ``"group 'S01', knee.flexion: "``) says the
    sessions come from data, and asks for more of them instead of ``--sessions``.

    Examples
    --------
    >>> check_n_components(1, 10, centering=True, n_basis=51)
    >>> check_n_components(1, 2, centering=True, n_basis=51)
    Traceback (most recent call last):
    ...
    ValueError: --components 1 with --sessions 2 keeps every mode of variation (centred f-PCA of 2 sessions has at most 1), so the filter would change nothing; pass --sessions 3 or more, or --components 0 (keep the sessions' mean only)
    """
    available = min(int(n_basis), int(n_sessions) - (1 if centering else 0))
    kind = "centred" if centering else "uncentred"
    if n_components == 0 and not centering and keep == "dominant":
        raise ValueError(
            f"{where}--components 0 with --uncentred keeps nothing (the uncentred filter has no mean to fall back "
            "on); pass --components 1 or more, or drop --uncentred to keep the sessions' mean only"
        )
    more = "more sessions" if where else "more --sessions"
    if n_components > available:
        raise ValueError(
            f"{where}--components {n_components}: {kind} f-PCA of {n_sessions} sessions on {n_basis} basis functions "
            f"has at most {available} modes of variation; pass --components {max(available - 1, 0)} or fewer "
            "(0 keeps the sessions' mean only)" + (f", or {more}" if available < n_basis else "")
        )
    if n_components == available and keep == "dominant":
        fewer = "0 (keep the sessions' mean only)" if centering else str(max(available - 1, 1))
        sessions = f"{n_sessions} sessions" if where else f"--sessions {n_sessions}"
        ask = f"{n_sessions + 1} or more sessions" if where else f"--sessions {n_sessions + 1} or more"
        raise ValueError(
            f"{where}--components {n_components} with {sessions} keeps every mode of variation ({kind} "
            f"f-PCA of {n_sessions} sessions has at most {available}), so the filter would change nothing; pass "
            f"{ask}, --components {fewer}, or --keep minor"
            if where
            else f"--components {n_components} with {sessions} keeps every mode of variation ({kind} "
            f"f-PCA of {n_sessions} sessions has at most {available}), so the filter would change nothing; pass "
            f"{ask}, or --components {fewer}"
        )


def default_basis(domain_range: tuple[float, float], n_basis: int) -> BSplineBasis:
    """The filter's default basis: ``n_basis`` B-splines of order ``min(4, n_basis)``, equal knots."""
    return BSplineBasis(domain_range=domain_range, n_basis=n_basis, order=min(4, n_basis))


def periodic_basis(
    domain_range: tuple[float, float], n_basis: int | None = None, *, n_points: int = 101
) -> FourierBasis:
    """A Fourier basis for periodic cycles (the robot arm's, the gait stride's) over ``domain_range``.

    ``n_basis`` None: :func:`default_n_basis` ``(n_points, periodic=True)``. Refuses an even
    number or fewer than 1 (a Fourier basis is a constant plus sine/cosine pairs).

    Examples
    --------
    >>> periodic_basis((0.0, 100.0), 21).n_basis
    21
    >>> periodic_basis((0.0, 100.0), 20)
    Traceback (most recent call last):
    ...
    ValueError: n_basis must be an odd int >= 1 (a Fourier basis: a constant plus sine/cosine pairs), got 20
    """
    size = default_n_basis(n_points, periodic=True) if n_basis is None else n_basis
    if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size < 1 or size % 2 == 0:
        raise ValueError(
            f"n_basis must be an odd int >= 1 (a Fourier basis: a constant plus sine/cosine pairs), got {size}"
        )
    return FourierBasis(domain_range=(float(domain_range[0]), float(domain_range[1])), n_basis=int(size))


class FPCAFilter(TransformerMixin, BaseEstimator):
    """Functional-PCA filter: keep the mean and the ``L`` dominant modes (or remove them).

    ``fit`` learns the modes of variation across the sessions (curves) of one
    variable, or of several variables at once (multivariate f-PCA, as R's
    ``pca.fd`` on a 3-D coefficient array); ``transform`` returns the
    filtered curves, the same kind of FData as its input.

    Parameters
    ----------
    n_components : int >= 0 or float in (0, 1), default 1
        As scikit-learn's ``PCA``: an int is the number ``L`` of modes; a
        float selects the smallest ``L`` whose cumulative proportion of
        variance (``pca_.values`` over their sum, R's ``varprop``) reaches it.
        ``0`` (centred only) with ``keep="dominant"`` keeps the mean curve
        alone: every curve is replaced by the sessions' mean, the limit of
        the filter and a yardstick for what any ``L`` can gain. To keep every
        mode pass the int ``n_available_``.
    centering : bool, default True
        Subtract the mean curve before the PCA (R's ``pca.fd`` default, the
        paper's text, and scikit-fda's ``FPCA(centering=True)``). ``False`` is
        the paper's equation (11), an uncentred second moment (R's
        ``centerfns = FALSE``, which is *not* what scikit-fda's
        ``centering=False`` computes); then ``mean_`` is the zero function.
    keep : {"dominant", "minor"}, default "dominant"
        ``"dominant"``: the paper's filter as its text describes it, mean plus
        the ``L`` dominant modes. ``"minor"``: the curve minus its ``L``
        dominant modes, i.e. mean plus every other mode. ``"minor"`` is NOT
        the paper's filter as described; it is the literal reading of the
        paper's equation (17), which names the sum of the minor modes
        ``x^(filtered)``, and the reading that reproduces the paper's gait
        numbers in our simulation (``mocapfda gait --remove-dominant``).
    basis : skfda Basis or None, default None
        Basis on which grid input is fitted (one scalar basis, used for every
        variable). ``None``: cubic B-splines with equally spaced knots over
        the grid's domain, :func:`default_n_basis` of them, which fit
        periodic and non-periodic curves alike. Pass a
        :class:`~skfda.representation.basis.FourierBasis` for periodic cycles
        only: it joins the two ends of the fit. Must be ``None`` for
        FDataBasis input, which is analysed on its own basis.
    n_basis : int or None, default None
        Size of the default B-spline basis (its order is ``min(4, n_basis)``).
        Only with ``basis=None``.
    smoothing : float, default 0.0
        Roughness penalty ``lambda`` of the basis fit (R's ``lambda`` in
        ``fdPar``, :func:`mocapfda.rfda.fdpar`'s ``lambda_``). Grid input
        only. Named ``smoothing``, not ``regularization``: in scikit-fda
        ``regularization`` is an ``L2Regularization`` object, and a float
        under that name would mislead.
    lfd : int, LinearDifferentialOperator or None, default None
        Penalised derivative for ``smoothing > 0``; ``None`` is ``fdpar``'s
        default. Grid input only.
    integration : {"exact", "r"}, default "exact"
        How inner products are integrated, forwarded to
        :func:`mocapfda.rfda.pca_fd` (its ``inprod``). ``"exact"``: exact
        integrals. ``"r"``: R's numerical ``inprod``, also for the projections
        (``scores_``, ``transform``, ``project``), so the filtered curves
        reproduce a reconstruction from R's ``pca.fd(fd, nharm = L)`` to
        rounding (measured: 3e-13 relative).
    keep_residual : bool, default True
        Grid input only: add the basis-fit residual back, so the filter
        removes the discarded modes and nothing else (and keeping every mode
        is the identity). ``False`` returns the basis reconstruction: it
        smooths as well as filters.

    Attributes
    ----------
    n_components_ : int
        ``L``, the number of dominant modes (kept, or removed with
        ``keep="minor"``).
    n_available_ : int
        Number of modes that can be nonzero: ``min(K * n_vars, N)``
        uncentred, ``min(K * n_vars, N - 1)`` centred, for ``K`` basis
        functions, ``n_vars`` variables and ``N`` curves. Keeping all of
        them reproduces the fitted curves.
    components_ : FDataBasis
        The ``L`` dominant harmonics (eigenfunctions), orthonormal in L2
        (summed over variables for several variables).
    explained_variance_ : ndarray of shape (L,)
        Their eigenvalues (R's ``values``: divided by ``N``, not ``N - 1``).
    explained_variance_ratio_ : ndarray of shape (L,)
        Eigenvalues over the sum of all eigenvalues (R's ``varprop``).
    scores_ : ndarray of shape (N, L)
        Scores of the training curves on the ``L`` dominant modes. For several
        variables these are the totals over variables; R's per-variable
        scores are ``pca_.scores``.
    mean_ : FDataBasis
        Mean curve (one sample); the zero function when ``centering=False``.
    pca_ : mocapfda.rfda.PcaFd
        The full :func:`~mocapfda.rfda.pca_fd` result, with all
        ``n_available_`` harmonics and every eigenvalue.
    basis_ : Basis
        Basis the curves are represented on (a ``VectorValuedBasis`` of
        identical components for several variables).
    grid_points_ : ndarray or None
        Grid of the training curves (``None`` for FDataBasis input).
    n_vars_ : int
        Number of variables (``dim_codomain``) of the training curves.

    See Also
    --------
    skfda.preprocessing.dim_reduction.FPCA : scikit-fda's f-PCA, whose
        ``transform`` returns scores.

    Notes
    -----
    With ``c_i`` the basis coefficients of curve ``i``, ``m`` the mean (zero
    if uncentred) and ``h_1..h_L`` the dominant harmonics, the filtered curve
    is ``m + sum_l <c_i - m, h_l> h_l`` (``keep="dominant"``) or
    ``c_i - sum_l <c_i - m, h_l> h_l`` (``keep="minor"``; on the training
    curves this is ``m`` plus the other modes), plus the basis fit residual
    on the grid when ``keep_residual=True``. New curves are projected on the
    fitted mean and harmonics. With ``smoothing=0`` the filter is a
    projection: filtering filtered curves changes nothing.

    **Method names.** ``transform`` returns filtered *curves*, so the filter
    does not follow scikit-fda's ``FPCA`` (whose ``transform`` returns scores
    and ``inverse_transform`` curves from scores), and it has no
    ``inverse_transform``: no method that takes scores may carry a name that
    promises the inverse of ``transform``. Scores of curves are
    :meth:`project` (``FPCA.transform``'s job) and curves from scores
    :meth:`reconstruct` (``FPCA.inverse_transform``'s job).

    **dtype.** float64 throughout (as R); ``transform`` returns its input's dtype.
    **set_output** is not supported (no feature names: the output is FData).
    **scikit-learn checks**: those that feed numpy arrays cannot apply;
    ``tests/test_filter.py`` lists every check with its reason.

    ``transform`` and :meth:`project` use one Gram matrix for every input, so
    they are a fixed linear map. In the default ``integration="exact"`` mode
    ``project(X_train)`` equals ``scores_`` (and ``pca_.scores``) to
    rounding; with ``integration="r"`` and several variables, R's scores carry
    the error of R's per-variable Romberg quadrature (relative ~1e-7) and the
    two differ by that much.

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

    Scores and back: ``project`` gives the scores, ``reconstruct`` the basis
    curves they stand for (``transform`` without the fit residual):

    >>> s = filt.project(X)
    >>> s.shape
    (10, 1)
    >>> back = filt.reconstruct(s)
    >>> bool(np.max(np.abs(back.data_matrix - Y.data_matrix)) < 0.01)
    True

    A float ``n_components`` is a proportion of variance; keeping every mode
    (``n_available_``) returns the input:

    >>> FPCAFilter(n_components=0.99).fit(X).n_components_
    1
    >>> filt.n_available_
    9
    >>> full = FPCAFilter(n_components=9).fit(X)
    >>> bool(np.allclose(full.transform(X).data_matrix, X.data_matrix, rtol=0, atol=1e-10))
    True
    """

    # fitted attributes that are None in one of the two input modes (annotations only: nothing is set here)
    grid_points_: _FloatArray | None
    _gram: _FloatArray | None

    def __init__(
        self,
        n_components: int | float = 1,
        *,
        centering: bool = True,
        keep: str = "dominant",
        basis: Basis | None = None,
        n_basis: int | None = None,
        smoothing: float = 0.0,
        lfd: Any = None,
        integration: str = "exact",
        keep_residual: bool = True,
    ) -> None:
        # sklearn convention: store the arguments untouched; check them in fit.
        self.n_components = n_components
        self.centering = centering
        self.keep = keep
        self.basis = basis
        self.n_basis = n_basis
        self.smoothing = smoothing
        self.lfd = lfd
        self.integration = integration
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
        self.n_available_ = min(n_scalar * n_vars, n_curves - (1 if self.centering else 0))
        if self.n_available_ < 1:  # pragma: no cover - excluded by the N >= 2 check
            raise ValueError("no mode of variation is available; pass more curves.")

        self.pca_ = rfda.pca_fd(fd, nharm=self.n_available_, centerfns=self.centering, inprod=self.integration)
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

        if self.centering:
            self._mean_coef = np.asarray(self.pca_.meanfd.coefficients, dtype=float).reshape(1, -1)
        else:
            self._mean_coef = np.zeros((1, harm_coef.shape[1]))
        self.mean_ = FDataBasis(self.basis_, self._mean_coef.copy())
        if self.integration == "r":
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
        check_finite(data, "X", hint=_COMPLETE)
        grid = np.asarray(X.grid_points[0], dtype=float)
        if self.basis is None:
            n_basis = default_n_basis(grid.size) if self.n_basis is None else self.n_basis
            scalar: Basis = default_basis(X.domain_range[0], n_basis)
        else:
            scalar = self.basis
        if scalar.n_basis > grid.size:
            raise ValueError(
                f"the basis has {scalar.n_basis} functions but the curves only {grid.size} points; "
                f"use a smaller basis (n_basis <= {grid.size})."
            )
        par = rfda.fdpar(scalar, lfd=self.lfd, lambda_=float(self.smoothing))
        # R layout: points x curves [x variables].
        y = np.moveaxis(data, 0, 1)
        if X.dim_codomain == 1:
            y = y[..., 0]
        result = rfda.smooth_basis(grid, y, par)
        fd = result.fd
        phi = np.asarray(rfda.basis_matrix(scalar, grid), dtype=float)  # (n_points, K), as smooth_basis
        if isinstance(scalar, FourierBasis):
            _warn_periodic_misfit(data, fd, phi)
        self._scalar_basis = scalar
        self.basis_ = fd.basis
        self.grid_points_ = grid
        self._domain_range = X.domain_range
        # y2cmap maps sampled values to coefficients; reusing it makes the fit
        # of new curves identical to smooth_basis on them, without refitting.
        self._y2cmap = np.asarray(result.y2cmap, dtype=float)
        self._phi = phi
        return fd

    def _fit_basis(self, X: FDataBasis) -> FDataBasis:
        if self.basis is not None or self.n_basis is not None or self.smoothing != 0 or self.lfd is not None:
            raise ValueError(
                "basis, n_basis, smoothing and lfd configure the fit of grid data; FDataBasis input is "
                "analysed on its own basis. Leave them at their defaults, or convert first with "
                "X.to_basis(your_basis)."
            )
        check_finite(np.asarray(X.coefficients, dtype=float), "X", hint=_COMPLETE)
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
            Same kind, grid, metadata and floating dtype as ``X``.
        """
        coef, residual = self._coefficients(X)
        dominant = self._project(coef) @ self._harm_coef
        kept = self._mean_coef + dominant if self.keep == "dominant" else coef - dominant
        if isinstance(X, FDataBasis):
            return X.copy(coefficients=kept.astype(_out_dtype(X.coefficients), copy=False))
        values = self._evaluate(kept)
        if self.keep_residual and residual is not None:
            values = values + residual
        return X.copy(data_matrix=values.astype(_out_dtype(X.data_matrix), copy=False))

    def project(self, X: FDataGrid | FDataBasis) -> _FloatArray:
        """Scores of curves on the ``L`` dominant modes, ``<x_i - mean, h_l>``.

        scikit-fda's ``FPCA.transform`` does this job; here ``transform``
        returns filtered curves, so the scores get their own name.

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

    def reconstruct(self, scores: ArrayLike) -> FDataGrid | FDataBasis:
        """Curves from scores on the dominant modes: ``mean_ + scores @ components_``.

        scikit-fda's ``FPCA.inverse_transform`` does this job; the name is not
        used here because this is not the inverse of :meth:`transform`
        (which takes curves and returns curves).

        Parameters
        ----------
        scores : array_like of shape (n, n_components_) or (n, n_components_, n_vars_)
            Scores on the dominant modes; a per-variable array (R's layout, as
            in ``pca_.scores``) is summed over variables first.

        Returns
        -------
        FDataGrid or FDataBasis
            An FDataGrid on ``grid_points_`` when fitted on grid data (the
            basis reconstruction: no residual is known for bare scores),
            otherwise an FDataBasis on ``basis_``. With ``keep="dominant"``
            and ``keep_residual=False``, ``reconstruct(project(X))`` equals
            ``transform(X)``.
        """
        self._check_fitted()
        s = np.asarray(scores, dtype=float)
        if s.ndim == 3 and s.shape[2] == self.n_vars_:
            s = s.sum(axis=2)
        if s.ndim != 2 or s.shape[1] != self.n_components_:
            raise ValueError(
                f"scores must have shape (n, {self.n_components_}) (or (n, {self.n_components_}, "
                f"{self.n_vars_}) per variable), got {s.shape}; project(X) gives scores of that shape."
            )
        check_finite(s, "scores", hint=_COMPLETE)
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
            check_finite(coef, "X", hint=_COMPLETE)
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
        check_finite(data, "X", hint=_COMPLETE)
        # (K, n_points) @ (n, n_points, n_vars) -> (n, n_vars, K) -> blocks per variable.
        coef = np.einsum("kp,npv->nvk", self._y2cmap, data).reshape(data.shape[0], -1)
        residual = data - self._evaluate(coef)
        return coef, residual

    def _project(self, coef: _FloatArray) -> _FloatArray:
        """L2 scores ``<c - mean, h>`` summed over variables.

        Exact mode: the Gram matrix acts per variable block. ``integration="r"``:
        R's numerical ``inprod(x - mean, h)`` per variable, as R's ``pca.fd``
        computes its scores: R's integration stops on a test of the integrands
        themselves, so only integrating these curves against these harmonics
        reproduces R's scores (a Gram-matrix projection differs from them by
        R's integration error, ~1e-4 relative on B-splines).
        """
        n = coef.shape[0]
        centred = (coef - self._mean_coef).reshape(n, self.n_vars_, -1)
        if self.integration != "r":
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
        n = self.n_components
        if isinstance(n, numbers.Integral):
            if n > available:
                raise ValueError(
                    f"n_components={n} but only {available} modes can be nonzero here "
                    f"(min(K*n_vars, N{' - 1' if self.centering else ''}) = {available}); pass "
                    f"n_components <= {available}, or a proportion of variance in (0, 1), e.g. 0.9."
                )
            return int(n)
        if not ratio.any():
            raise ValueError(
                "all curves are identical (total variance 0), so a proportion of variance cannot choose "
                "a number of modes; pass an int n_components instead."
            )
        cumulative = np.cumsum(ratio[:available])
        reached = np.flatnonzero(cumulative >= float(n) - _THRESHOLD_SLACK)
        return int(reached[0]) + 1 if reached.size else available

    def _check_params(self) -> None:
        n = self.n_components
        if isinstance(n, bool) or not isinstance(n, numbers.Real):
            raise TypeError(
                f"n_components must be an int >= 0 (number of modes) or a float in (0, 1) (proportion of "
                f"variance), got {type(n).__name__}."
            )
        if isinstance(n, numbers.Integral):
            if n < 0:
                raise ValueError(f"n_components must be >= 0, got {n}.")
            if n == 0 and not self.centering and self.keep == "dominant":
                raise ValueError(
                    "n_components=0 with centering=False would keep nothing (the uncentred filter has no "
                    "mean to fall back on); pass n_components >= 1, or centering=True to keep the mean only."
                )
        elif not 0 < n < 1:
            raise ValueError(
                f"a float n_components is a proportion of variance and must be in (0, 1), got {n}; "
                f"for a number of modes pass an int (every mode: the int n_available_ after a fit)."
            )
        if self.keep not in _KEEP:
            raise ValueError(
                f"keep must be 'dominant' (the paper's filter: keep the L dominant modes) or 'minor' "
                f"(remove them), got {self.keep!r}."
            )
        if self.integration not in _INTEGRATION:
            raise ValueError(
                f"integration must be 'exact' (exact integrals) or 'r' (R fda's numerical inprod), "
                f"got {self.integration!r}."
            )
        for name in ("centering", "keep_residual"):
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
                raise ValueError("n_basis sizes the default B-spline basis; pass either basis or n_basis, not both.")
        if self.n_basis is not None:
            nb = self.n_basis
            if isinstance(nb, bool) or not isinstance(nb, numbers.Integral) or nb < 1:
                raise ValueError(f"n_basis must be an int >= 1 (number of B-splines), got {nb!r}.")
        lam = self.smoothing
        if isinstance(lam, bool) or not isinstance(lam, numbers.Real) or not np.isfinite(lam) or lam < 0:
            raise ValueError(f"smoothing must be a finite number >= 0 (R's lambda), got {lam!r}.")

    def _check_fitted(self) -> None:
        # no parameter ends in "_", so sklearn's own test of fitted attributes works
        check_is_fitted(self, msg="this FPCAFilter is not fitted yet; call fit(X) first.")


def _check_fdata(X: Any, name: str) -> None:
    if not isinstance(X, (FDataGrid, FDataBasis)):
        raise TypeError(
            f"{name} must be an skfda FDataGrid or FDataBasis, got {type(X).__name__}; wrap arrays "
            f"with skfda.FDataGrid(values, grid_points=t)."
        )


def _total_scores(scores: _FloatArray) -> _FloatArray:
    """R's per-variable scores ``(N, nharm, nvar)`` summed to scores on the joint modes."""
    return scores.sum(axis=2) if scores.ndim == 3 else scores


def _out_dtype(values: Any) -> Any:
    """The input's floating dtype (float32 stays float32); float64 for anything else."""
    dtype = np.asarray(values).dtype
    return dtype if np.issubdtype(dtype, np.floating) else np.float64


def _warn_periodic_misfit(data: _FloatArray, fd: FDataBasis, phi: _FloatArray) -> None:
    """Warn (:class:`PeriodicMisfitWarning`) when a Fourier fit misses non-periodic curves at their ends."""
    import warnings

    n, n_points, n_vars = data.shape
    if n_points < 8:  # too few points to tell the ends from the inside
        return
    coef = np.asarray(fd.coefficients, dtype=float).reshape(n, n_vars, -1)
    resid = np.abs(np.einsum("pk,nvk->npv", phi, coef) - data)
    spread = np.ptp(data, axis=(0, 1))  # each variable's range over all curves
    # the ends as the first and last 5 % of the points, averaged, so one noisy sample decides nothing;
    # a periodic fit's misfit there spreads over several points (its ripple), noise does not
    k = max(2, n_points // 20)
    jump = np.abs(data[:, -k:, :].mean(axis=1) - data[:, :k, :].mean(axis=1))  # (n, n_vars)
    at_ends = np.maximum(resid[:, :k, :].mean(axis=1), resid[:, -k:, :].mean(axis=1))
    # the inside's typical error, robust to the ripple a misfit spreads into it: 1.4826 x median = SD for noise
    inside = 1.4826 * np.median(resid[:, k:-k, :], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        bad = (
            (jump > _END_JUMP_SHARE * spread)
            & (at_ends > _END_MISFIT_SHARE * spread)
            & (at_ends > _END_MISFIT_RATIO * inside)
            & (spread > 0)
        )
    if not bad.any():
        return
    curve, var = np.unravel_index(int(np.argmax(np.where(bad, at_ends, -np.inf))), bad.shape)
    warnings.warn(
        f"the Fourier basis is periodic but {int(bad.sum())} curve(s) end at another value than they start "
        f"(curve {curve}{f', variable {var}' if n_vars > 1 else ''}: {data[curve, 0, var]:.4g} -> "
        f"{data[curve, -1, var]:.4g}); the fit misses them near the ends by {at_ends[curve, var]:.3g} on average "
        f"({100 * at_ends[curve, var] / spread[var]:.0f} % of the curves' range), and the modes are learnt from "
        "that misfit. Use a B-spline basis (basis=None, the default) or cut the curves so their ends agree.",
        PeriodicMisfitWarning,
        stacklevel=4,  # the caller of fit / fit_transform
    )


def loso_n_components(X: FDataGrid, max_components: int = 4, **filter_params: Any) -> tuple[int, _FloatArray]:
    """Choose the number of f-PCA modes by leave-one-session-out cross-validation.

    Each session in turn is left out; :class:`FPCAFilter` (``filter_params``, centred by default) is fitted
    on the others; the held-out session's scores on the first L modes are estimated from half of its
    points (every other sample) and its other half predicted from them, and the other way round. The
    prediction error summed over sessions, for L = 0 .. ``max_components``, is the CV curve; the choice is
    its minimum. Predicting points the scores were not estimated from is what makes the curve turn up
    again: reconstructing the whole held-out session from its own scores only ever improves with L.

    What it measures is how many modes the *sessions* have that are predictable (smooth, shared
    structure) rather than noise. Placement error is such structure, so with placement error alone it
    keeps about as many modes as the error has (1-3 on the gait simulation); a real change adds one.
    It says how many modes there are, not which of them are error: used to choose how many to *remove*
    (``keep="minor"``), it removes a real change with the error (:mod:`mocapfda.experiments.change`).

    Parameters
    ----------
    X : FDataGrid
        The sessions' curves (at least 3 sessions and 4 points), one variable.
    max_components : int, default 4
        The largest L tried (capped at the number of sessions minus 2).
    **filter_params
        Passed to :class:`FPCAFilter` (``basis``, ``centering``, ...).

    Returns
    -------
    (int, ndarray of shape (max_components + 1,))
        The chosen L and the CV errors for L = 0, 1, ...

    Examples
    --------
    >>> t = np.linspace(0, 1, 41)
    >>> rng = np.random.default_rng(0)
    >>> X = FDataGrid(np.sin(2 * np.pi * t) + rng.normal(0, 1, (8, 1)) * np.cos(2 * np.pi * t)
    ...               + rng.normal(0, 0.05, (8, 41)), grid_points=t)
    >>> loso_n_components(X, basis=FourierBasis((0, 1), 7))[0]
    1
    """
    if not isinstance(X, FDataGrid):
        raise TypeError(f"X must be an FDataGrid of session curves, got {type(X).__name__}")
    if X.dim_codomain != 1:
        raise ValueError("loso_n_components works on one variable at a time; pass X.coordinates[i]")
    n = X.n_samples
    if n < 3:
        raise ValueError(f"cross-validation over sessions needs at least 3 sessions, got {n}")
    grid = np.asarray(X.grid_points[0], dtype=float)
    if grid.size < 4:
        raise ValueError(f"cross-validation over points needs at least 4 points per curve, got {grid.size}")
    if isinstance(max_components, bool) or not isinstance(max_components, (int, np.integer)) or max_components < 0:
        raise ValueError(f"max_components must be an integer >= 0, got {max_components!r}")
    top = min(int(max_components), n - 2)
    data = np.asarray(X.data_matrix[..., 0], dtype=float)
    halves = (np.arange(grid.size) % 2 == 0, np.arange(grid.size) % 2 == 1)
    errors = np.zeros(top + 1)
    for s in range(n):
        rest = FDataGrid(np.delete(data, s, axis=0), grid_points=grid)
        filt = FPCAFilter(top, **filter_params).fit(rest)
        mean = filt.mean_(grid)[0, :, 0]
        modes = filt.components_(grid)[..., 0].T if top else np.zeros((grid.size, 0))  # (points, top)
        dev = data[s] - mean
        for L in range(top + 1):
            for fit_on, predict in (halves, halves[::-1]):
                if L:
                    scores, *_ = np.linalg.lstsq(modes[fit_on, :L], dev[fit_on], rcond=None)
                    pred = modes[predict, :L] @ scores
                else:
                    pred = 0.0
                errors[L] += float(np.sum((dev[predict] - pred) ** 2))
    return int(np.argmin(errors)), errors
