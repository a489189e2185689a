"""A permutation test of a session effect: do groups of sessions differ by more than sessions do among themselves?

The lab's question without the truth: did the curves change between the sessions before and after an
intervention, beyond the spread that re-placing the markers gives every session? Under no effect the
sessions of one subject are exchangeable (each session's placement error is drawn afresh), so permuting
the group labels gives the statistic's null distribution exactly, whatever the curves' shape. Filtering
first keeps that exactness when the filter treats the sessions alike (``FPCAFilter`` and
``PlacementFilter`` are fitted on all sessions and do not look at the labels), and gains power when it
removes the placement spread but not the effect.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mocapfda._seeds import Seed, as_generator
from mocapfda._validate import check_finite, real_array

__all__ = ["SessionTest", "session_effect_test"]


@dataclass(frozen=True)
class SessionTest:
    """Result of :func:`session_effect_test`.

    Attributes
    ----------
    statistic : float
        The integrated F ratio: between-group over within-group sum of squares, summed over the cycle and
        the variables, each divided by its degrees of freedom.
    p_value : float
        ``(1 + #{null >= statistic}) / (1 + n_permutations)``: never 0, exact for exchangeable sessions.
    null : ndarray, shape (n_permutations,)
        The statistic under each permutation of the labels.
    """

    statistic: float
    p_value: float
    null: NDArray[np.float64]


def _f_ratio(y: NDArray[np.float64], onehot: NDArray[np.float64]) -> NDArray[np.float64]:
    """Integrated F for each labelling: y (n, m) flattened curves, onehot (..., n, g)."""
    n, g = onehot.shape[-2:]
    counts = onehot.sum(axis=-2)  # (..., g)
    means = np.einsum("...ng,nm->...gm", onehot, y) / counts[..., None]
    grand = y.mean(axis=0)
    ssb = np.einsum("...g,...gm->...", counts, (means - grand) ** 2)
    fitted = np.einsum("...ng,...gm->...nm", onehot, means)
    ssw = np.sum((y - fitted) ** 2, axis=(-2, -1))
    with np.errstate(divide="ignore", invalid="ignore"):
        return (ssb / (g - 1)) / (ssw / (n - g))


def session_effect_test(
    sessions: ArrayLike, groups: ArrayLike, n_permutations: int = 999, seed: Seed = 0
) -> SessionTest:
    """Permutation test that groups of sessions differ (one subject's session curves).

    Parameters
    ----------
    sessions : array_like
        ``(n_sessions, n_points)`` or ``(n_sessions, n_points, n_vars)``: one curve per session (the mean
        cycle), on a common time-normalised grid.
    groups : array_like, shape (n_sessions,)
        A label per session (e.g. 0 before and 1 after an intervention); at least two groups, and more
        sessions than groups.
    n_permutations : int, default 999
        Random relabellings (without replacement within each; the same seed, the same relabellings).
    seed : int or Generator, default 0

    Returns
    -------
    SessionTest

    Examples
    --------
    >>> t = np.linspace(0, 1, 51)
    >>> rng = np.random.default_rng(1)
    >>> base = np.sin(2 * np.pi * t) + rng.normal(0, 0.3, (10, 1))  # sessions differ by offsets
    >>> shifted = base + np.r_[[0.0] * 5, [1.0] * 5][:, None] * np.exp(-((t - 0.7) / 0.05) ** 2)
    >>> groups = [0] * 5 + [1] * 5
    >>> bool(session_effect_test(shifted, groups, seed=0).p_value > 0.05)  # the offsets hide the bump
    True
    >>> bool(session_effect_test(shifted - shifted.mean(axis=1, keepdims=True), groups, seed=0).p_value < 0.01)
    True
    """
    y = real_array(sessions, "sessions")
    if y.ndim not in (2, 3):
        raise ValueError(
            f"sessions must have shape (n_sessions, n_points) or (n_sessions, n_points, n_vars), got {y.shape}"
        )
    check_finite(y, "sessions")
    labels = np.asarray(groups)
    if labels.shape != (y.shape[0],):
        raise ValueError(f"groups needs one label per session ({y.shape[0]}), got shape {labels.shape}")
    names, codes = np.unique(labels, return_inverse=True)
    if names.size < 2:
        raise ValueError("groups has a single label: a session effect needs at least two groups of sessions")
    if y.shape[0] <= names.size:
        raise ValueError(f"{y.shape[0]} sessions in {names.size} groups leave no within-group spread to compare with")
    if isinstance(n_permutations, bool) or not isinstance(n_permutations, (int, np.integer)) or n_permutations < 1:
        raise ValueError(f"n_permutations must be a positive integer, got {n_permutations!r}")
    flat = y.reshape(y.shape[0], -1)
    eye = np.eye(names.size)
    observed = float(_f_ratio(flat, eye[codes]))
    if not np.isfinite(observed):
        raise ValueError("the sessions do not vary within the groups (zero within-group spread); nothing to test")
    rng = as_generator(seed)
    perms = np.argsort(rng.random((int(n_permutations), y.shape[0])), axis=1)
    null = _f_ratio(flat, eye[codes[perms]])
    p = (1.0 + float(np.sum(null >= observed * (1.0 - 1e-12)))) / (1.0 + int(n_permutations))
    return SessionTest(observed, p, null)
