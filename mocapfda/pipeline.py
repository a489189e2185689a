"""The filter over sessions, per group and per variable: the one place the pipeline filters.

:func:`filter_sessions` runs the f-PCA filter over every (group, variable) lot of session
curves held in an array; :func:`filter_table` does the same on the tidy curves table
(:data:`mocapfda.sessions.COLUMNS`: cycles averaged into session curves, groups by subject or
none, the placement filter per joint as an alternative) and summarises the between-session
variance before and after. The ``mocapfda filter`` command, the Dask path
(:mod:`mocapfda.scale`) and the experiments (robot arm, gait, change) all filter through
these two functions; the commands and experiments only choose the basis, parse and report.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from skfda import FDataGrid
from skfda.representation.basis import Basis

from mocapfda._validate import check_finite, real_array
from mocapfda.filter import FPCAFilter, Keep, check_n_components, default_n_basis
from mocapfda.metrics import between_session_variance
from mocapfda.sessions import COLUMNS, SESSION_CYCLE, SESSION_TRIAL, curves_to_fdatagrid, session_curves, variables_of

__all__ = ["filter_sessions", "filter_table"]

_FloatArray = NDArray[np.float64]


def filter_sessions(
    sessions: ArrayLike,
    argvals: ArrayLike,
    *,
    n_components: int | float = 1,
    keep: Keep = "dominant",
    centering: bool = True,
    basis: Basis | None = None,
) -> _FloatArray:
    """The f-PCA filter over the sessions of every group and variable of an array.

    Each lot of ``n_sessions`` curves (one group, one variable) is filtered apart by
    ``FPCAFilter(n_components, keep=keep, centering=centering, basis=basis)``.

    Parameters
    ----------
    sessions : array_like, shape (n_sessions, n_points), (n_sessions, n_points, n_variables) or (n_groups, ..., n_sessions, n_points, n_variables)
        Session curves sampled at ``argvals``. With three or more axes the last one holds the
        variables; every axis before the sessions' is a group (subjects, radii, ...).
    argvals : array_like, shape (n_points,)
        The common sampling points (e.g. percent of the cycle).
    n_components, keep, centering, basis
        As :class:`~mocapfda.filter.FPCAFilter` (basis None: its default cubic B-splines).

    Returns
    -------
    ndarray, the shape of ``sessions``

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> t = np.linspace(0, 100, 101)
    >>> shape = np.sin(2 * np.pi * t / 100)[:, None]  # (points, 1)
    >>> x = shape + rng.normal(size=(2, 6, 1, 3))  # 2 groups x 6 sessions, each session offset, 3 variables
    >>> out = filter_sessions(x, t, n_components=0)  # the mean only: every session becomes its group's mean
    >>> out.shape, bool(np.allclose(out, x.mean(axis=1, keepdims=True)))
    ((2, 6, 101, 3), True)
    """
    grid = real_array(argvals, "argvals").astype(float).ravel()
    data = real_array(sessions, "sessions").astype(float)
    if data.ndim < 2:
        raise ValueError(f"sessions must have at least 2 axes (sessions, points), got shape {data.shape}")
    check_finite(data, "sessions", hint="a session curve must be finite at every point; drop or refill that session")
    single = data.ndim == 2
    lots = data[..., None] if single else data
    if lots.shape[-2] != grid.size:
        raise ValueError(f"sessions have {lots.shape[-2]} points per curve but argvals has {grid.size}")
    n_ses, n_pts, n_var = lots.shape[-3:]
    flat = lots.reshape(-1, n_ses, n_pts, n_var)  # (groups, sessions, points, variables)
    out = np.empty_like(flat)
    for g in range(flat.shape[0]):
        for v in range(n_var):
            fd = FDataGrid(flat[g, :, :, v], grid_points=grid)
            filt = FPCAFilter(n_components=n_components, keep=keep, centering=centering, basis=basis)
            out[g, :, :, v] = filt.fit_transform(fd).data_matrix[..., 0]
    out = out.reshape(lots.shape)
    return out[..., 0] if single else out


def filter_table(
    table: pd.DataFrame,
    n_components: int | float = 1,
    by: Literal["subject", "none"] = "subject",
    keep: Keep = "dominant",
    method: Literal["fpca", "placement"] = "fpca",
    model: Any = None,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Filter the session curves of a curves table; returns (filtered session curves, summary).

    Parameters
    ----------
    table : DataFrame
        A curves table (:data:`mocapfda.sessions.COLUMNS`); cycle rows are averaged into session
        curves first (:func:`mocapfda.sessions.session_curves`).
    n_components : int or float
        ``n_components`` of :class:`mocapfda.filter.FPCAFilter`: a number of dominant modes, or a
        proportion of variance in (0, 1). A number that keeps every mode of a group is refused
        (the filter would change nothing).
    by : {"subject", "none"}
        Groups filtered apart.
    keep : {"dominant", "minor"}
        ``keep`` of :class:`mocapfda.filter.FPCAFilter`.
    method : {"fpca", "placement"}
        The f-PCA filter per variable, or :func:`mocapfda.placement.filter_joints` per joint (robust
        :class:`~mocapfda.placement.PlacementFilter`; ``n_components`` and ``keep`` are then unused).
    model : MarkerModel, optional
        For ``method="placement"``: the model the angles were computed with
        (:func:`mocapfda.placement.joint_angles_of`).

    Returns
    -------
    filtered : DataFrame
        The filtered session curves, same columns (trial ``""``, cycle ``-1``).
    summary : dict
        ``{"method", "by", "variables": {variable: {group: {"sessions", "variance_before",
        "variance_after", "reduction_pct"}}}}`` (plus ``n_components`` and ``keep``, or the
        placement share per group and joint).
    """
    if isinstance(n_components, bool) or not isinstance(n_components, (int, float)) or n_components < 0:
        raise ValueError(f"n_components must be an integer >= 0 or a proportion in (0, 1), got {n_components!r}")
    if method not in ("fpca", "placement"):
        raise ValueError(f"method must be 'fpca' or 'placement', got {method!r}")
    if by not in ("subject", "none"):
        raise ValueError(f"by must be 'subject' or 'none', got {by!r}")
    sess = session_curves(table)
    _check_same_points(sess)
    groups = [("all", sess)] if by == "none" else [(str(s), g) for s, g in sess.groupby("subject", sort=False)]
    out_rows = []
    summary: dict[str, Any] = {"method": method, "by": by, "variables": {}}
    if method == "fpca":
        summary.update(n_components=n_components, keep=keep)
    variables = variables_of(sess)
    placed: dict[str, dict[str, Any]] = {}
    if method == "placement":
        placed, summary["placement_share"] = _placement_groups(groups, variables, model)
    for var in variables:
        per_group = {}
        for name, g in groups:
            fd = curves_to_fdatagrid(g, var)
            if fd.n_samples < 2:
                raise ValueError(f"group {name!r}, {var}: {fd.n_samples} session(s); the filter needs at least 2")
            if np.isnan(fd.data_matrix).any():
                raise ValueError(f"group {name!r}, {var}: a session curve has NaN (no cycle kept at some points)")
            pct = fd.grid_points[0]
            if method == "placement":
                values = placed[name][var]
            else:
                if isinstance(n_components, int):  # a number of modes: refuse one that keeps them all
                    check_n_components(
                        n_components,
                        fd.n_samples,
                        centering=True,
                        n_basis=default_n_basis(len(pct)),
                        keep=keep,
                        where=f"group {name!r}, {var}: ",
                    )
                values = filter_sessions(fd.data_matrix[..., 0], pct, n_components=n_components, keep=keep)
            before = float(between_session_variance(fd))
            after = float(between_session_variance(fd.copy(data_matrix=values[..., None])))
            per_group[name] = {
                "sessions": int(fd.n_samples),
                "variance_before": before,
                "variance_after": after,
                "reduction_pct": 100.0 * (1.0 - after / before) if before > 0 else None,
            }
            joint, angle = var.split(".", 1)
            for k, label in enumerate(fd.sample_names):
                subject, session = label.split("/", 1)
                out_rows.append(
                    pd.DataFrame(
                        {
                            "subject": subject,
                            "session": session,
                            "trial": SESSION_TRIAL,
                            "cycle": SESSION_CYCLE,
                            "joint": joint,
                            "angle": angle,
                            "pct": pct,
                            "value": values[k],
                        }
                    )
                )
        summary["variables"][var] = per_group
    filtered_table = pd.concat(out_rows, ignore_index=True)[list(COLUMNS)] if out_rows else sess.iloc[:0]
    return filtered_table, summary


def _check_same_points(sess: pd.DataFrame) -> None:
    """Refuse session curves sampled at different numbers of points (they would meet as NaN gaps)."""
    counts = sess.groupby(["subject", "session", "joint", "angle"], sort=False)["pct"].nunique()
    if counts.empty or counts.nunique() == 1:
        return
    common = int(counts.mode().iloc[0])
    odd = counts[counts != common]
    (subject, session, joint, angle), n = odd.index[0], int(odd.iloc[0])
    raise ValueError(
        f"the session curves are not sampled at the same points: {len(odd)} of {len(counts)} (e.g. subject "
        f"{subject!r}, session {session!r}, {joint}.{angle}: {n} points) against {common} for the others; "
        "time-normalise every cycle to the same number of points (the model's [cycles] n_points) before filtering"
    )


def _placement_groups(
    groups: list[tuple[str, pd.DataFrame]], variables: list[str], model: Any
) -> tuple[dict[str, dict[str, _FloatArray]], dict[str, dict[str, float]]]:
    """Every group's sessions through the placement filter, joint by joint: ({group: {variable:
    (sessions, points)}}, {group: {joint: placement share}})."""
    from mocapfda.placement import filter_joints, joint_angles_of

    joints = joint_angles_of(model)
    covered = {f"{j}.{n}" for j, spec in joints.items() for n in spec.names}
    if not covered & set(variables):
        hint = "pass --model with the marker model the angles were computed with" if model is None else ""
        raise ValueError(
            f"no joint of the table has the three angles the placement filter needs ({', '.join(variables[:6])} "
            f"...); {hint or 'check that the model is the one the curves were computed with'}"
        )
    out: dict[str, dict[str, _FloatArray]] = {}
    shares: dict[str, dict[str, float]] = {}
    for name, g in groups:
        grids = [curves_to_fdatagrid(g, v) for v in variables]
        order = list(grids[0].sample_names)
        if any(list(fd.sample_names) != order for fd in grids):
            raise ValueError(
                f"group {name!r}: the variables do not have the same sessions; the placement filter needs every "
                "angle of a joint in every session"
            )
        stack = np.stack([fd.data_matrix[..., 0] for fd in grids], axis=-1)
        if np.isnan(stack).any():
            raise ValueError(f"group {name!r}: a session curve has NaN (no cycle kept at some points)")
        filtered, shares[name] = filter_joints(stack, variables, joints)
        out[name] = {v: filtered[..., k] for k, v in enumerate(variables)}
    return out, shares
