"""Measurement noise of a Codamotion-like optical system, for the simulations.

The paper (Section II.A) quotes the Codamotion unit's resolution at 3 m: about
0.05 mm laterally (horizontally and vertically in the image) and about 0.3 mm in
distance (depth). We model each measured coordinate as the true one plus
independent zero-mean Gaussian noise, white over frames, whose standard deviation
is the quoted resolution for that axis. Treating a resolution as a standard
deviation is a modelling choice (the user guide gives no distribution); it keeps
the noise at the scale the paper reports, which is all the experiments need.

Laboratory axes follow the paper: X along the camera unit's long axis, Y the
perpendicular from the unit (the depth axis, ``depth_axis=1``), Z up. Positions
are in **metres** everywhere in mocapfda; the noise levels are given in
**millimetres** because that is how the paper and the user guide state them.

Examples
--------
>>> import numpy as np
>>> eps = codamotion_noise((20000, 3), seed=0)
>>> eps.shape
(20000, 3)
>>> np.round(eps.std(axis=0) * 1000, 2)  # mm: lateral X, depth Y, lateral Z
array([0.05, 0.3 , 0.05])
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np

from mocapfda._seeds import Seed, as_generator

__all__ = [
    "DEPTH_MM",
    "DEPTH_TO_LATERAL",
    "LATERAL_MM",
    "add_codamotion_noise",
    "codamotion_noise",
    "depth_sd_mm",
]

#: Lateral (in-image) resolution of the Codamotion unit at 3 m, in mm (paper, Section II.A).
LATERAL_MM: float = 0.05
#: Distance (depth) resolution of the Codamotion unit, in mm (paper, Section II.A).
DEPTH_MM: float = 0.3
#: Depth SD per unit of lateral SD; the ratio of the two quoted resolutions (0.3 / 0.05).
DEPTH_TO_LATERAL: float = DEPTH_MM / LATERAL_MM


def _check_sd(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number of millimetres, got {type(value).__name__}")
    value = float(value)
    if not np.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be a finite number >= 0 (millimetres), got {value}; use 0 to turn noise off")
    return value


def depth_sd_mm(lateral_mm: float, depth_mm: float | None = None) -> float:
    """Depth-axis noise SD in mm: ``depth_mm`` if given, else ``DEPTH_TO_LATERAL * lateral_mm``.

    This is how a single ``--noise-mm X`` option scales the whole model: X is the
    lateral SD and the depth SD is 6 X, so the default 0.05 gives the paper's
    0.3 mm and 0 turns the noise off.

    Examples
    --------
    >>> depth_sd_mm(0.05)
    0.3
    >>> depth_sd_mm(0.05, depth_mm=1.0)
    1.0
    """
    lateral_mm = _check_sd("lateral_mm", lateral_mm)
    if depth_mm is None:
        # round so that 6 * 0.05 prints as 0.3, not 0.30000000000000004
        return round(DEPTH_TO_LATERAL * lateral_mm, 12)
    return _check_sd("depth_mm", depth_mm)


def codamotion_noise(
    shape: int | Sequence[int],
    *,
    lateral_mm: float = LATERAL_MM,
    depth_mm: float | None = None,
    depth_axis: int = 1,
    seed: Seed,
) -> np.ndarray:
    """Draw Codamotion-like measurement noise, in metres.

    Parameters
    ----------
    shape : int or sequence of int
        Shape of the noise array; the last axis holds the 3 laboratory
        coordinates (X, Y, Z) and must have length 3, e.g. ``(n_frames, 3)`` or
        ``(n_sessions, n_frames, n_markers, 3)``.
    lateral_mm : float, default 0.05
        Standard deviation (mm) of the two lateral coordinates.
    depth_mm : float or None, default None
        Standard deviation (mm) along ``depth_axis``; None means
        ``6 * lateral_mm`` (the paper's 0.3 mm at the default), see
        :func:`depth_sd_mm`.
    depth_axis : {0, 1, 2}, default 1
        Which laboratory axis points away from the camera unit (the paper's Y).
    seed : int, Generator or SeedSequence
        Randomness, see :func:`as_generator`.

    Returns
    -------
    numpy.ndarray
        Independent Gaussian noise of the given shape, in metres.

    Examples
    --------
    >>> import numpy as np
    >>> bool(np.all(codamotion_noise((2, 3), lateral_mm=0.0, seed=1) == 0))
    True
    >>> codamotion_noise((5, 3), seed=2).std(axis=0).argmax()  # depth (Y) is the noisiest axis
    np.int64(1)
    """
    shape_t = (int(shape),) if isinstance(shape, numbers.Integral) else tuple(int(s) for s in shape)
    if len(shape_t) == 0 or shape_t[-1] != 3:
        raise ValueError(
            f"the last axis of shape must hold the 3 coordinates (X, Y, Z), got shape {shape_t}; "
            "pass e.g. (n_frames, 3)"
        )
    if any(s < 0 for s in shape_t):
        raise ValueError(f"shape must not have negative sizes, got {shape_t}")
    if isinstance(depth_axis, bool) or not isinstance(depth_axis, numbers.Integral) or depth_axis not in (0, 1, 2):
        raise ValueError(
            f"depth_axis must be 0, 1 or 2 (the lab axis pointing away from the camera), got {depth_axis!r}"
        )
    lateral = _check_sd("lateral_mm", lateral_mm)
    depth = depth_sd_mm(lateral, depth_mm)
    rng = as_generator(seed)
    sd = np.full(3, lateral * 1e-3)  # mm -> m
    sd[depth_axis] = depth * 1e-3
    # Always draw, even when the SD is 0, so that the stream consumed from a shared
    # generator (and so every later draw) does not depend on the noise level.
    return rng.standard_normal(shape_t) * sd


def add_codamotion_noise(
    points: np.ndarray,
    *,
    lateral_mm: float = LATERAL_MM,
    depth_mm: float | None = None,
    depth_axis: int = 1,
    seed: Seed,
) -> np.ndarray:
    """Return ``points`` (metres, last axis X, Y, Z) plus :func:`codamotion_noise` of the same shape.

    The input is not modified. NaN positions (occluded markers) stay NaN.

    Examples
    --------
    >>> import numpy as np
    >>> p = np.zeros((4, 3))
    >>> q = add_codamotion_noise(p, seed=0)
    >>> bool(np.all(np.abs(q) < 0.01)) and not np.shares_memory(p, q)
    True
    """
    points = np.asarray(points, dtype=float)
    return points + codamotion_noise(
        points.shape, lateral_mm=lateral_mm, depth_mm=depth_mm, depth_axis=depth_axis, seed=seed
    )
