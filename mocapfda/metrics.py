"""Metrics of the paper's experiments: variation, between-session variance, RMSE.

All three work on *sampled* curves: arrays with sessions (or curves) first,
``(n_sessions, n_points)`` for one variable or ``(n_sessions, n_points,
n_vars)`` for several, or an :class:`skfda.FDataGrid`, whose ``data_matrix``
already has that layout. Every sample counts equally, as in the paper, which
fits time-normalised cycles on a uniform grid; nothing is integrated.

Missing values are an error rather than something silently skipped: a NaN in
one session would otherwise either poison the result or change how many
samples a mean runs over, and both hide a problem upstream (a lost marker, a
failed time normalisation).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda import FDataBasis, FDataGrid

from mocapfda._validate import check_finite, real_array

__all__ = ["FilterScore", "between_session_variance", "filter_score", "rmse", "variation_from_reference"]

_FloatArray = NDArray[np.float64]

_NO_GAPS = "these metrics do not skip missing samples: fill or drop the affected curves first"

# A plain array with more rows than columns and more rows than this is taken for a transposed
# (n_points, n_sessions) array by between_session_variance (an FDataGrid is never second-guessed).
_FEW_CURVES = 20


def _as_samples(x: ArrayLike | FDataGrid, name: str, *, check_layout: bool = False) -> tuple[_FloatArray, bool]:
    """Return ``x`` as a float array ``(n, n_points, n_vars)`` and whether it had a variable axis.

    The flag lets the public functions give back a scalar for one variable
    and a ``(n_vars,)`` array for several, mirroring the input layout.
    ``check_layout`` refuses plain arrays with more curves than points (see
    :func:`between_session_variance`, the one metric without a reference
    curve whose length would reveal a transposed array).
    """
    if isinstance(x, FDataBasis):
        raise TypeError(
            f"{name} is an FDataBasis; these metrics work on sampled curves. "
            f"Evaluate it on your grid first, e.g. {name}.to_grid(grid_points)."
        )
    if isinstance(x, FDataGrid):
        if x.dim_domain != 1:
            raise ValueError(f"{name} must have a one-dimensional domain (time), got dim_domain={x.dim_domain}.")
        data = real_array(x.data_matrix, name)
        has_vars = x.dim_codomain > 1
        if not has_vars:
            data = data[..., :1]
    else:
        data = real_array(x, name, what="a numeric array or an FDataGrid")
        if data.ndim not in (2, 3):
            raise ValueError(
                f"{name} must have shape (n_sessions, n_points) or (n_sessions, n_points, n_vars), "
                f"got shape {data.shape}."
            )
        if check_layout and data.shape[0] > max(data.shape[1], _FEW_CURVES):
            # more curves than samples per curve, and many of them: far more often R's / smooth_basis's
            # points x curves layout (e.g. 101 x 10) than real data, and the numbers would be silently wrong
            raise ValueError(
                f"{name} has shape {data.shape}: {data.shape[0]} curves of only {data.shape[1]} points each. "
                f"These metrics take curves first, (n_sessions, n_points); for R's / smooth_basis's "
                f"(n_points, n_sessions) layout pass {name}.T. If you do have more curves than points, pass "
                "an FDataGrid, whose grid makes the layout unambiguous."
            )
        has_vars = data.ndim == 3
        if not has_vars:
            data = data[..., np.newaxis]
    if data.shape[0] == 0 or data.shape[1] == 0:
        raise ValueError(f"{name} is empty (shape {data.shape}); pass at least one curve with at least one sample")
    check_finite(data, name, hint=_NO_GAPS)
    return data, has_vars


def _as_reference(
    ref: ArrayLike | FDataGrid | FDataBasis,
    name: str,
    n_points: int,
    n_vars: int,
    grid: _FloatArray | None,
) -> _FloatArray:
    """Return a single reference curve as ``(n_points, n_vars)``.

    A functional reference is evaluated on ``grid`` (the sessions' grid) when
    it is an FDataBasis; an FDataGrid reference must already share that grid,
    because interpolating it silently would change the numbers compared.
    """
    if isinstance(ref, (FDataGrid, FDataBasis)):
        if ref.n_samples != 1:
            raise ValueError(f"{name} must hold exactly one curve, got {ref.n_samples}.")
        if grid is None:
            raise TypeError(
                f"{name} is functional data but the sessions are a plain array; pass both as arrays "
                f"or both as FDataGrid so the grid is known."
            )
        if isinstance(ref, FDataBasis):
            values = np.asarray(ref(grid), dtype=float)[0]
        else:
            ref_grid = np.asarray(ref.grid_points[0], dtype=float)
            if ref_grid.shape != grid.shape or not np.allclose(ref_grid, grid, rtol=0, atol=1e-12):
                raise ValueError(
                    f"{name} is sampled on a different grid from the sessions; pass its values at the "
                    f"sessions' grid points instead (e.g. {name}(grid)[0] as an array), or an FDataBasis, "
                    f"which is evaluated on that grid."
                )
            values = np.asarray(ref.data_matrix, dtype=float)[0]
    else:
        values = real_array(ref, name, what="a numeric array or functional data")
        if values.ndim == 1:
            values = values[:, np.newaxis]
    if values.shape != (n_points, n_vars):
        expected = f"({n_points},)" if n_vars == 1 else f"({n_points}, {n_vars})"
        given = values.shape if isinstance(ref, (FDataGrid, FDataBasis)) else np.shape(ref)
        raise ValueError(
            f"{name} must have shape {expected} to match the sessions, got {given}; the sessions are "
            "curves first, (n_sessions, n_points): transpose R's / smooth_basis's (n_points, n_sessions) layout."
        )
    check_finite(values, name, hint=_NO_GAPS)
    return values


def _grid_of(x: ArrayLike | FDataGrid) -> _FloatArray | None:
    return np.asarray(x.grid_points[0], dtype=float) if isinstance(x, FDataGrid) else None


def _unwrap(values: _FloatArray, has_vars: bool) -> float | _FloatArray:
    """``(n_vars,)`` stays an array when the input had a variable axis; else a float."""
    return values if has_vars else float(values[0])


@overload
def variation_from_reference(
    sessions: ArrayLike | FDataGrid,
    reference: ArrayLike | FDataGrid | FDataBasis,
    *,
    per_session: Literal[False] = ...,
) -> float | _FloatArray: ...


@overload
def variation_from_reference(
    sessions: ArrayLike | FDataGrid,
    reference: ArrayLike | FDataGrid | FDataBasis,
    *,
    per_session: Literal[True],
) -> tuple[float | _FloatArray, _FloatArray]: ...


def variation_from_reference(
    sessions: ArrayLike | FDataGrid,
    reference: ArrayLike | FDataGrid | FDataBasis,
    *,
    per_session: bool = False,
) -> float | _FloatArray | tuple[float | _FloatArray, _FloatArray]:
    """The paper's robot-arm "variation" of sessions around a reference curve.

    For each session, the sum of absolute differences between its curve and
    the reference, divided by the number of samples (the mean absolute
    deviation); then the average over sessions. The result is in the curves'
    units (degrees for joint angles), as in the paper's Table 1.

    Parameters
    ----------
    sessions : array_like or FDataGrid
        ``(n_sessions, n_points)`` or ``(n_sessions, n_points, n_vars)``, or an
        FDataGrid (its ``data_matrix`` is used).
    reference : array_like, FDataGrid or FDataBasis
        One curve: ``(n_points,)`` or ``(n_points, n_vars)``. A functional
        reference needs functional ``sessions``: an FDataBasis is evaluated on
        the sessions' grid, an FDataGrid must be sampled on that same grid.
    per_session : bool, default False
        Also return the per-session values.

    Returns
    -------
    variation : float or ndarray of shape (n_vars,)
        Mean over sessions; a float for one variable.
    per_session_values : ndarray of shape (n_sessions,) or (n_sessions, n_vars)
        Only when ``per_session=True``: ``(variation, per_session_values)``.

    Raises
    ------
    ValueError
        Shapes that do not match, a reference with more than one curve, NaNs.
    TypeError
        Non-numeric input, or an FDataBasis for ``sessions``.

    Examples
    --------
    >>> import numpy as np
    >>> sessions = np.array([[1.0, 2.0, 3.0], [1.0, 1.0, 7.0]])
    >>> variation_from_reference(sessions, np.array([1.0, 1.0, 1.0]))
    1.5
    >>> variation_from_reference(sessions, np.zeros(3), per_session=True)
    (2.5, array([2., 3.]))
    """
    data, has_vars = _as_samples(sessions, "sessions")
    ref = _as_reference(reference, "reference", data.shape[1], data.shape[2], _grid_of(sessions))
    each = np.abs(data - ref).mean(axis=1)  # (n_sessions, n_vars)
    result = _unwrap(each.mean(axis=0), has_vars)
    if per_session:
        return result, (each if has_vars else each[:, 0])
    return result


def between_session_variance(sessions: ArrayLike | FDataGrid, ddof: int = 1) -> float | _FloatArray:
    """Mean over the cycle of the pointwise variance across sessions.

    At each sample point the variance over sessions is taken (with ``ddof``
    degrees of freedom removed, as :func:`numpy.var`), then averaged over the
    points: the "mean variance between curves" of the paper's gait experiment.

    Parameters
    ----------
    sessions : array_like or FDataGrid
        ``(n_sessions, n_points)`` or ``(n_sessions, n_points, n_vars)``. A
        plain array with more than 20 sessions and more sessions than points
        is refused, as it is far more often R's points x curves layout
        (e.g. 101 points x 10 sessions); pass an FDataGrid when you do have
        more sessions than points.
    ddof : int, default 1
        Delta degrees of freedom; 1 gives the unbiased sample variance, 0 the
        maximum-likelihood one. Needs ``n_sessions > ddof``.

    Returns
    -------
    float or ndarray of shape (n_vars,)

    Raises
    ------
    ValueError
        Too few sessions for ``ddof``, a negative ``ddof``, bad shapes, NaNs.
    TypeError
        Non-integer ``ddof`` or non-numeric input.

    Examples
    --------
    >>> import numpy as np
    >>> between_session_variance(np.array([[0.0, 0.0], [2.0, 4.0]]))
    5.0
    >>> between_session_variance(np.array([[0.0, 0.0], [2.0, 4.0]]), ddof=0)
    2.5
    """
    if isinstance(ddof, bool) or not isinstance(ddof, (int, np.integer)):
        raise TypeError(f"ddof must be an int, got {type(ddof).__name__}.")
    if ddof < 0:
        raise ValueError(f"ddof must be >= 0, got {ddof}.")
    data, has_vars = _as_samples(sessions, "sessions", check_layout=True)
    if data.shape[0] <= ddof:
        raise ValueError(
            f"between_session_variance needs more sessions than ddof={ddof}; got {data.shape[0]}. "
            f"Pass more sessions or a smaller ddof."
        )
    return _unwrap(data.var(axis=0, ddof=int(ddof)).mean(axis=0), has_vars)


def rmse(curves: ArrayLike | FDataGrid, truth: ArrayLike | FDataGrid | FDataBasis) -> float | _FloatArray:
    """Root-mean-square error against the true curve, averaged over curves.

    Definition (the mean of per-curve RMS errors)::

        rmse = mean_i sqrt( mean_j (curves[i, j] - truth[j])**2 )

    We average per-curve RMS errors rather than pooling all samples of all
    curves, so each session weighs the same and the number reads as "the
    typical session is this far from the truth". The pooled RMS is never
    smaller (power-mean inequality); the two agree when all curves have the
    same error.

    Parameters
    ----------
    curves : array_like or FDataGrid
        ``(n_curves, n_points)`` or ``(n_curves, n_points, n_vars)``.
    truth : array_like, FDataGrid or FDataBasis
        One curve, ``(n_points,)`` or ``(n_points, n_vars)``, compared with
        every curve, or an array with the same shape as ``curves`` (one truth
        per curve). Functional truths follow :func:`variation_from_reference`.

    Returns
    -------
    float or ndarray of shape (n_vars,)

    Raises
    ------
    ValueError
        Shapes that do not match, NaNs.
    TypeError
        Non-numeric input.

    Examples
    --------
    >>> import numpy as np
    >>> rmse(np.array([[3.0, -3.0], [1.0, 1.0]]), np.zeros(2))
    2.0
    """
    data, has_vars = _as_samples(curves, "curves")
    input_ndim = 3 if has_vars else 2
    truth_arr = None if isinstance(truth, (FDataGrid, FDataBasis)) else real_array(truth, "truth")
    if truth_arr is not None and truth_arr.ndim == input_ndim:
        # Same rank as the curves: one truth per curve, so shapes must agree exactly.
        target = (
            np.asarray(truth_arr, dtype=float).reshape(data.shape[0], -1, data.shape[2])
            if truth_arr.shape == data.shape[:input_ndim]
            else None
        )
        if target is None:
            raise ValueError(
                f"truth with one curve per row must have the curves' shape {data.shape[:input_ndim]}, "
                f"got {truth_arr.shape}; pass a single curve of shape {data.shape[1:input_ndim]} instead "
                f"to compare every curve with it."
            )
        check_finite(target, "truth", hint=_NO_GAPS)
    else:
        target = _as_reference(truth, "truth", data.shape[1], data.shape[2], _grid_of(curves))
    per_curve = np.sqrt(((data - target) ** 2).mean(axis=1))  # (n_curves, n_vars)
    return _unwrap(per_curve.mean(axis=0), has_vars)


@dataclass(frozen=True)
class FilterScore:
    """What a filter did to sessions whose placement error and real change are both known (:func:`filter_score`).

    Attributes
    ----------
    error_removed : ndarray, shape (n_vars,)
        Share of the placement error's between-session spread that the filter removed (1 = all; 0 = none;
        negative: it added spread). NaN for a variable without placement error.
    change_kept : ndarray, shape (n_vars,)
        The filtered between-session change projected on the true one, as a share of it (1 = kept whole,
        0 = removed). NaN for a variable without real change.
    rmse_between : ndarray, shape (n_vars,)
        RMS of the filtered sessions' deviations from their mean against the truth's (degrees): the
        between-session error left, the part any filter can act on.
    rmse_truth : ndarray, shape (n_vars,)
        RMS of filtered minus true session curves, the error common to all sessions included.
    rmse_floor : ndarray, shape (n_vars,)
        RMS of the mean placement error over sessions: the part of ``rmse_truth`` no filter can remove
        without an anatomical reference.
    error_removed_all, change_kept_all : float
        The same two shares pooled over the variables (over those with a change, for the second).
    """

    error_removed: _FloatArray
    change_kept: _FloatArray
    rmse_between: _FloatArray
    rmse_truth: _FloatArray
    rmse_floor: _FloatArray
    error_removed_all: float
    change_kept_all: float


def _groups(x: ArrayLike, name: str, shape: tuple[int, ...] | None) -> _FloatArray:
    """``x`` as (n_groups, n_sessions, n_points, n_vars); ``shape`` the first argument's, to match."""
    arr = real_array(x, name)
    if arr.ndim == 2:
        arr = arr[None, :, :, None]
    elif arr.ndim == 3:
        arr = arr[None]
    elif arr.ndim != 4:
        raise ValueError(
            f"{name} must have shape (n_sessions, n_points), (n_sessions, n_points, n_vars) or "
            f"(n_groups, n_sessions, n_points, n_vars) (groups: subjects); got {arr.shape}"
        )
    if shape is not None and arr.shape != shape:
        raise ValueError(f"{name} has shape {arr.shape} but measured has {shape}: pass the same sessions")
    check_finite(arr, name, hint=_NO_GAPS)
    return arr


def filter_score(
    measured: ArrayLike,
    filtered: ArrayLike,
    clean: ArrayLike,
    change: ArrayLike | None = None,
    filtered_without_change: ArrayLike | None = None,
) -> FilterScore:
    """Placement error removed and real change kept, for sessions where both are known.

    With ``X`` the measured sessions, ``C`` the same sessions measured with perfectly placed markers (the
    truth, real change included), ``D`` the real change itself and ``F`` the filtered sessions, and
    ``dZ = Z - mean over sessions of Z`` (per group and variable; sums run over groups, sessions and
    points)::

        change_kept   k = sum <dF, dD> / sum <dD, dD>
        error_removed r = 1 - sum |dF - dC - (k - 1) dD|^2 / sum |dX - dC|^2

    ``k`` is the filtered change projected on the true one. Given ``filtered_without_change`` (the same
    filter on ``X - D``: the same sessions without the change), the filtered change is taken as the
    difference of the two outputs, ``dF - dF0``, which takes the placement error's chance correlation
    with the change out of ``k`` (with few subjects that noise is large: a filter that does nothing would
    otherwise score anything from 0.5 to 1.5); without it, ``dF`` itself. ``r`` compares the between-session error left
    with the placement error's spread ``X - C``; the change the filter lost is charged to ``k`` only
    (``(k - 1) dD`` is taken out of the residual), so the two numbers do not count one loss twice. Both
    use deviations from the session mean because the mean placement error over sessions is not
    identifiable from the sessions alone (no filter that sees only them can remove it); its size is
    ``rmse_floor``, and ``rmse_truth`` includes it.

    Parameters
    ----------
    measured, filtered, clean : array_like
        ``(n_sessions, n_points)``, ``(n_sessions, n_points, n_vars)`` or ``(n_groups, n_sessions,
        n_points, n_vars)`` (groups: subjects, each with its own sessions), all the same shape.
    change : array_like, optional
        The real change ``D`` in each session, same shape (``GaitSessionCurves.change_truth``); omitted:
        none (``change_kept`` is NaN).
    filtered_without_change : array_like, optional
        The same filter's output on ``measured - change`` (recommended; see above).

    Returns
    -------
    FilterScore

    Examples
    --------
    Sessions that differ by a constant offset each (placement-like) and, in the second half, by a bump:

    >>> t = np.linspace(0, 1, 101)
    >>> bump = 4 * np.exp(-0.5 * ((t - 0.75) / 0.06) ** 2)
    >>> change = np.stack([0 * t, 0 * t, bump, bump])
    >>> clean = 20 * np.sin(2 * np.pi * t) + change
    >>> measured = clean + np.array([[-2.0], [1.0], [0.5], [1.5]])
    >>> s = filter_score(measured, measured - measured.mean(axis=1, keepdims=True) + measured.mean(), clean, change)
    >>> round(float(s.error_removed[0]), 3), round(float(s.change_kept[0]), 3)
    (0.961, 0.789)

    Subtracting each session's mean removes the offsets, and the bump's mean with them: 21 % of the bump's
    energy (``mean(b)^2 / mean(b^2)``) is lost from the change, and comes back as a new offset between the
    sessions, which is error.
    >>> s = filter_score(measured, np.broadcast_to(measured.mean(axis=0), measured.shape), clean, change)
    >>> round(float(s.change_kept[0]), 3)  # the sessions' mean keeps no change at all
    0.0
    """
    x = _groups(measured, "measured", None)
    f = _groups(filtered, "filtered", x.shape)
    c = _groups(clean, "clean", x.shape)
    d = np.zeros_like(x) if change is None else _groups(change, "change", x.shape)
    f0 = (
        None
        if filtered_without_change is None
        else _groups(filtered_without_change, "filtered_without_change", x.shape)
    )
    if f0 is not None and change is None:
        raise ValueError("filtered_without_change needs change (the sessions' real change) too")
    if x.shape[1] < 2:
        raise ValueError(f"filter_score needs at least 2 sessions per group, got {x.shape[1]}")

    def dev(z: _FloatArray) -> _FloatArray:
        return z - z.mean(axis=1, keepdims=True)

    dx, df, dc, dd = dev(x), dev(f), dev(c), dev(d)
    dchange = df if f0 is None else df - dev(f0)  # the filtered change
    axes = (0, 1, 2)
    dd2 = np.sum(dd * dd, axis=axes)
    has_change = dd2 > 1e-12 * np.maximum(np.sum(dc * dc, axis=axes), 1e-300)
    with np.errstate(invalid="ignore", divide="ignore"):
        kept = np.where(has_change, np.sum(dchange * dd, axis=axes) / np.where(has_change, dd2, 1.0), np.nan)
    k = np.where(has_change, kept, 1.0)
    resid = df - dc - (k - 1.0) * dd
    err = np.sum((dx - dc) ** 2, axis=axes)
    left = np.sum(resid**2, axis=axes)
    with np.errstate(invalid="ignore", divide="ignore"):
        removed = np.where(err > 0, 1.0 - left / np.where(err > 0, err, 1.0), np.nan)
    count = x.shape[0] * x.shape[1] * x.shape[2]
    floor = np.sqrt(np.mean((x - c).mean(axis=1) ** 2, axis=(0, 1)))
    total_err = float(err.sum())
    return FilterScore(
        error_removed=removed,
        change_kept=kept,
        rmse_between=np.sqrt(np.sum((df - dc) ** 2, axis=axes) / count),
        rmse_truth=np.sqrt(np.mean((f - c) ** 2, axis=axes)),
        rmse_floor=floor,
        error_removed_all=float("nan") if total_err == 0 else 1.0 - float(left.sum()) / total_err,
        change_kept_all=float(np.sum((dchange * dd)[..., has_change]) / dd2[has_change].sum())
        if has_change.any()
        else float("nan"),
    )
