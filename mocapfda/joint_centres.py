"""Joint-centre regressions: hip centres from the pelvis markers, knee and ankle centres by the chord function.

Every function works frame by frame on ``(n_frames, 3)`` marker arrays in
metres (the package's unit) and returns ``(n_frames, 3)`` centres in the same
axes; subject measurements are in metres too.
NaN in any input marker gives NaN in that frame.

The pelvis frame of the hip regressions (Davis et al. 1991; Vicon
Plug-in-Gait):

* origin ``O`` the midpoint of the two anterior superior iliac spines (ASIS),
* ``Y`` along ``RASI -> LASI`` (to the subject's left),
* ``X`` the component of ``SACR -> O`` perpendicular to ``Y`` (forward),
* ``Z = X x Y`` (up).

Davis et al. (1991), "A gait analysis data collection and reduction technique",
Human Movement Science 10:575-587, place the hip centre in that frame at::

    C  = 0.115 L_mean - 15.3 mm            (L_mean: mean leg length of both sides)
    A  = 0.1288 L_side - 48.56 mm          (ASIS-to-trochanter distance of that side)
    r  = marker diameter / 2               (the markers sit on the skin, centres off it)
    theta = 0.5 rad, beta = 0.314 rad
    X  = C cos(theta) sin(beta) - (A + r) cos(beta)
    Y  = +-(W / 2 - C sin(theta))          (W: inter-ASIS distance; + left, - right)
    Z  = -C cos(theta) cos(beta) - (A + r) sin(beta)

which is how Plug-in-Gait computes it (the constants are in millimetres; this
module scales them to the unit of the markers).

Bell, Pedersen and Brand (1990), "A comparison of the accuracy of several hip
center location prediction methods", J Biomech 23:617-621, scale the centre
with the inter-ASIS distance ``W`` alone: ``X = -0.19 W``, ``Y = +-0.36 W``,
``Z = -0.30 W`` from the ASIS midpoint (the percentages as tabulated by
Harrington et al. 2007, J Biomech 40:595-602).

The chord function (Vicon Plug-in-Gait's knee and ankle centres, after Davis
et al. 1991) places the centre ``J`` of the distal joint in the plane of the
proximal centre ``P``, the lateral marker ``M`` and the wand marker ``T``,
at the distance ``d = width / 2 + r`` from ``M`` (half the joint's width
plus the marker radius), with ``P -> J`` perpendicular to ``J -> M`` (the
joint's flexion axis is perpendicular to the segment's long axis).  ``J``
lies on the circle over the chord ``PM`` (Thales), so the angle at ``M``
between ``M -> P`` and ``M -> J`` has ``cos(phi) = d / |P - M|``::

    u = (P - M) / |P - M|
    w = the unit component of (T - M) perpendicular to u
    J = M + d (cos(phi) u - sin(phi) w)

(``J`` on the far side of ``PM`` from the wand, which stands out laterally).

Examples
--------
>>> import numpy as np
>>> hjc = np.array([[0.0, 0.0, 0.9]]); kne = np.array([[0.0, -0.05, 0.5]])
>>> thi = np.array([[0.0, -0.12, 0.7]])
>>> j = chord_centre(hjc, kne, thi, 0.05)
>>> bool(np.isclose(np.linalg.norm(j - kne), 0.05)), bool(abs(np.dot((hjc - j)[0], (kne - j)[0])) < 1e-12)
(True, True)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mocapfda._validate import check_finite, real_number

__all__ = ["bell_hip_centre", "chord_centre", "davis_hip_centre", "hip_pelvis_frame"]

_THETA = 0.5  # rad, Davis et al. 1991
_BETA = 0.314  # rad


def _pts(value: ArrayLike, name: str) -> NDArray[np.float64]:
    from mocapfda.frames import as_points

    return as_points(value, name)


def _same_frames(*arrays: NDArray[np.float64], names: tuple[str, ...]) -> None:
    sizes = {a.shape[0] for a in arrays}
    if len(sizes) > 1:
        shown = ", ".join(f"{n} {a.shape[0]}" for n, a in zip(names, arrays))
        raise ValueError(f"the markers must have the same number of frames, got {shown}; pass one trial's markers")


def _length(value: object, name: str, most: float) -> float:
    v = real_number(value, name)
    if not v > 0:
        raise ValueError(f"{name} must be a positive length in metres (e.g. 0.9 for a 900 mm leg), got {v!r}")
    if v > most:  # a length in millimetres would give centres metres away, silently
        raise ValueError(f"{name} is {v:g} m, more than {most:g} m: pass metres (millimetres / 1000)")
    return v


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _side(side: object) -> float:
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    return 1.0 if side == "left" else -1.0


def hip_pelvis_frame(
    lasi: ArrayLike, rasi: ArrayLike, sacr: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The pelvis frame of the hip regressions: origin (n, 3) and rotation (n, 3, 3).

    The rotation's columns are the pelvis X (forward), Y (left), Z (up) in the
    markers' axes (see the module docstring).

    Examples
    --------
    >>> o, r = hip_pelvis_frame([0.1, 0.12, 1.0], [0.1, -0.12, 1.0], [-0.05, 0.0, 1.0])
    >>> o.tolist(), (r[0] + 0.0).tolist()
    ([[0.1, 0.0, 1.0]], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    """
    la, ra, sa = _pts(lasi, "lasi"), _pts(rasi, "rasi"), _pts(sacr, "sacr")
    _same_frames(la, ra, sa, names=("lasi", "rasi", "sacr"))
    origin = 0.5 * (la + ra)
    y = _unit(la - ra)
    back = origin - sa
    x = _unit(back - np.sum(back * y, axis=1, keepdims=True) * y)
    z = np.cross(x, y)
    return origin, np.stack([x, y, z], axis=-1)


def _inter_asis(lasi: NDArray[np.float64], rasi: NDArray[np.float64], inter_asis: float | None) -> float:
    if inter_asis is not None:
        return _length(inter_asis, "inter_asis", 1.0)
    d = np.linalg.norm(lasi - rasi, axis=1)
    d = d[np.isfinite(d)]
    if d.size == 0:
        raise ValueError("lasi and rasi are never both seen, so the inter-ASIS distance is unknown; pass inter_asis")
    # the trial's median: one pelvis width for the whole trial, as a static trial would give
    return float(np.median(d))


def davis_hip_centre(
    lasi: ArrayLike,
    rasi: ArrayLike,
    sacr: ArrayLike,
    *,
    side: str,
    leg_length: float,
    mean_leg_length: float | None = None,
    marker_diameter: float = 0.014,
    inter_asis: float | None = None,
) -> NDArray[np.float64]:
    """Hip joint centre by Davis et al. (1991), as Plug-in-Gait computes it.

    Parameters
    ----------
    lasi, rasi, sacr : array_like, shape (n_frames, 3)
        Left and right ASIS markers and the sacrum (or the midpoint of the two
        posterior superior iliac spine markers).
    side : {"left", "right"}
    leg_length : float
        That side's leg length (ASIS to medial malleolus), metres.
    mean_leg_length : float, optional
        The mean of both sides' leg lengths (``C`` uses it); default ``leg_length``.
    marker_diameter : float
        Metres; default 0.014 (14 mm markers).
    inter_asis : float, optional
        The inter-ASIS distance; default the trial's median distance of the markers.

    Returns
    -------
    ndarray, shape (n_frames, 3)

    Examples
    --------
    >>> lasi, rasi, sacr = [0.0, 0.12, 1.0], [0.0, -0.12, 1.0], [-0.15, 0.0, 1.0]
    >>> davis_hip_centre(lasi, rasi, sacr, side="right", leg_length=0.9).round(4)
    array([[-0.0468, -0.0777,  0.9034]])
    """
    la, ra, sa = _pts(lasi, "lasi"), _pts(rasi, "rasi"), _pts(sacr, "sacr")
    sign = _side(side)
    ll = _length(leg_length, "leg_length", 3.0)
    mean_ll = ll if mean_leg_length is None else _length(mean_leg_length, "mean_leg_length", 3.0)
    radius = 0.5 * _length(marker_diameter, "marker_diameter", 0.1)
    mm = 1e-3  # the published constants are in millimetres; the package's lengths are metres
    origin, rot = hip_pelvis_frame(la, ra, sa)
    w = _inter_asis(la, ra, inter_asis)
    c = 0.115 * mean_ll - 15.3 * mm
    a = 0.1288 * ll - 48.56 * mm
    local = np.array(
        [
            c * np.cos(_THETA) * np.sin(_BETA) - (a + radius) * np.cos(_BETA),
            sign * (0.5 * w - c * np.sin(_THETA)),
            -c * np.cos(_THETA) * np.cos(_BETA) - (a + radius) * np.sin(_BETA),
        ]
    )
    return origin + rot @ local


def bell_hip_centre(
    lasi: ArrayLike, rasi: ArrayLike, sacr: ArrayLike, *, side: str, inter_asis: float | None = None
) -> NDArray[np.float64]:
    """Hip joint centre by Bell, Pedersen and Brand (1990): proportions of the inter-ASIS distance.

    ``(-0.19 W, +-0.36 W, -0.30 W)`` from the ASIS midpoint in the pelvis frame
    (module docstring); ``W`` default the trial's median inter-ASIS distance.

    Examples
    --------
    >>> bell_hip_centre([0.0, 0.1, 1.0], [0.0, -0.1, 1.0], [-0.15, 0.0, 1.0], side="left").round(3)
    array([[-0.038,  0.072,  0.94 ]])
    """
    la, ra, sa = _pts(lasi, "lasi"), _pts(rasi, "rasi"), _pts(sacr, "sacr")
    sign = _side(side)
    origin, rot = hip_pelvis_frame(la, ra, sa)
    w = _inter_asis(la, ra, inter_asis)
    return origin + rot @ (w * np.array([-0.19, sign * 0.36, -0.30]))


def chord_centre(proximal: ArrayLike, lateral: ArrayLike, wand: ArrayLike, distance: float) -> NDArray[np.float64]:
    """Distal joint centre by the chord function (module docstring).

    Parameters
    ----------
    proximal : array_like, shape (n_frames, 3)
        The segment's proximal joint centre (the hip centre for the knee, the
        knee centre for the ankle).
    lateral : array_like, shape (n_frames, 3)
        The lateral marker on the joint (knee or ankle marker).
    wand : array_like, shape (n_frames, 3)
        The segment's wand marker (thigh or tibia), which with the other two
        spans the plane of the joint's flexion axis.
    distance : float
        From the lateral marker to the centre: half the knee or ankle width
        plus the marker radius.

    Returns
    -------
    ndarray, shape (n_frames, 3)
        NaN where the three points are collinear or where ``distance``
        exceeds ``|proximal - lateral|`` (no such right angle exists).
    """
    p, m, t = _pts(proximal, "proximal"), _pts(lateral, "lateral"), _pts(wand, "wand")
    _same_frames(p, m, t, names=("proximal", "lateral", "wand"))
    d = _length(distance, "distance", 0.5)
    span = p - m
    length = np.linalg.norm(span, axis=1, keepdims=True)
    u = _unit(span)
    tm = t - m
    w = _unit(tm - np.sum(tm * u, axis=1, keepdims=True) * u)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_phi = d / length
        sin_phi = np.sqrt(1.0 - cos_phi**2)  # NaN when d > |P - M|: no such centre
    out = m + d * (cos_phi * u - sin_phi * w)
    check_finite(out, "chord centre", allow_nan=True)
    return out
