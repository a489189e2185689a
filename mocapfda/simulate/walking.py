"""Simulated walking with known heel strikes and toe-offs: overground (any direction, varying speed) or treadmill.

A light kinematic model for testing gait-event detection (not the lower-limb
model of :mod:`mocapfda.simulate.gait`): a pelvis and, per foot, a heel and a
toe marker (second metatarsal head) on a rigid foot of length ``foot_m``.

Per stride of each foot (phase 0 = heel strike):

* 0-10 %: loading response, the foot rotates about the heel from 15 deg
  toe-up to flat;
* 10-45 %: foot flat on the ground;
* 45 %-toe-off (``stance`` of the stride, default 60 %): the heel rises, the
  foot rotating about the toe to 50 deg toe-down;
* swing: heel and foot pitch follow quintic (minimum-jerk-like) paths to the
  next footprint, the heel arriving with a small forward speed, with a few cm
  of foot clearance.

Overground the footprints are fixed on the ground, the pelvis moves at the
walking speed (which may change linearly over the trial, ``speed_change``)
and each heel lands ``lead_m`` in front of it.  On a treadmill the same gait
happens in the belt's frame and the laboratory sees it shifted back by the
belt travel, so a foot in stance moves backwards at the belt speed and the
pelvis stays, apart from a slow drift (``drift_m`` over the trial, e.g. a few
cm backwards) and its sway.  The heel strike is the instant the heel touches
the ground, toe-off the instant the toe leaves it: these are the known events.

Laboratory axes: Z up; the walking direction is ``"+x"``, ``"-x"``, ``"+y"``,
``"-y"`` or an angle in degrees from +X.  Lengths in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mocapfda._seeds import Seed, as_generator

__all__ = ["SimulatedWalk", "simulate_out_and_back", "simulate_walking"]

_DIRECTIONS = {"+x": 0.0, "x": 0.0, "-x": 180.0, "+y": 90.0, "y": 90.0, "-y": 270.0}


@dataclass(frozen=True)
class SimulatedWalk:
    """Markers and known events of one simulated walk.

    Attributes
    ----------
    fs : float
    time : ndarray (n_frames,), seconds
    pelvis : ndarray (n_frames, 3)
        Mean of the four pelvis markers.
    markers : dict name -> ndarray (n_frames, 3)
        ``LASI RASI LPSI RPSI LHEE RHEE LTOE RTOE``.
    strikes, toe_offs : dict {"left", "right"} -> ndarray
        Known event times (s) inside the recording.
    direction : ndarray (3,)
        Unit walking direction in the laboratory.
    treadmill : bool
    """

    fs: float
    time: NDArray[np.float64]
    pelvis: NDArray[np.float64]
    markers: dict[str, NDArray[np.float64]]
    strikes: dict[str, NDArray[np.float64]]
    toe_offs: dict[str, NDArray[np.float64]]
    direction: NDArray[np.float64]
    treadmill: bool

    @property
    def feet(self) -> dict[str, NDArray[np.float64]]:
        """Keyword arguments for :func:`mocapfda.gait_events.gait_events`."""
        m = self.markers
        return {"left_heel": m["LHEE"], "left_toe": m["LTOE"], "right_heel": m["RHEE"], "right_toe": m["RTOE"]}


def _quintic(
    s: NDArray[np.float64],
    x0: NDArray[np.float64],
    x1: NDArray[np.float64],
    v0: NDArray[np.float64],
    v1: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Quintic Hermite on s in [0, 1]: positions x0 -> x1, slopes v0, v1 (per unit s), zero end curvature."""
    s2, s3 = s * s, s * s * s
    h0 = 1 - 10 * s3 + 15 * s3 * s - 6 * s3 * s2
    h1 = s - 6 * s3 + 8 * s3 * s - 3 * s3 * s2
    h4 = -4 * s3 + 7 * s3 * s - 3 * s3 * s2
    return h0 * x0 + (1 - h0) * x1 + h1 * v0 + h4 * v1


def _minjerk(s: NDArray[np.float64]) -> NDArray[np.float64]:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def _foot_track(
    t: NDArray[np.float64],
    hs: NDArray[np.float64],
    stance: float,
    foot: float,
    footprint: NDArray[np.float64],
    hs_speed: NDArray[np.float64],
    landing: float = 0.7,
) -> tuple[NDArray[np.float64], ...]:
    """Heel (x, z) and toe (x, z) along the progression axis in the ground (belt) frame.

    ``hs`` are this foot's strike times (covering the whole of ``t``),
    ``footprint`` the heel's ground position at each strike, ``hs_speed`` the
    pelvis speed at each strike (sets the heel's speeds at toe-off and landing).
    """
    k = np.clip(np.searchsorted(hs, t, side="right") - 1, 0, hs.size - 2)
    T = hs[k + 1] - hs[k]
    ph = (t - hs[k]) / T
    X = footprint[k]
    pitch = np.zeros_like(t)
    hx = np.empty_like(t)
    hz = np.zeros_like(t)
    up, down = np.deg2rad(15.0), np.deg2rad(-50.0)
    # loading response: rotate about the heel
    a = ph < 0.1
    pitch[a] = up * (1 - _minjerk(ph[a] / 0.1))
    hx[a] = X[a]
    b = (ph >= 0.1) & (ph < 0.45)
    hx[b] = X[b]
    # heel rise: rotate about the toe, fixed at X + foot
    c = (ph >= 0.45) & (ph < stance)
    pitch[c] = down * _minjerk((ph[c] - 0.45) / (stance - 0.45))
    hx[c] = X[c] + foot - foot * np.cos(pitch[c])
    hz[c] = foot * np.sin(-pitch[c])
    # swing: from the toe-off pose to the next footprint
    d = ph >= stance
    s = (ph[d] - stance) / (1 - stance)
    tsw = (1 - stance) * T[d]
    x0 = X[d] + foot - foot * np.cos(down)
    z0 = foot * np.sin(-down)
    v_pelvis = hs_speed[k[d]]
    hx[d] = _quintic(s, x0, footprint[k[d] + 1], 1.0 * v_pelvis * tsw, landing * v_pelvis * tsw)
    hz[d] = z0 * (1 - _minjerk(s)) + 0.05 * np.sin(np.pi * s) ** 2
    pitch[d] = down + (up - down) * _minjerk(s)
    tx = hx + foot * np.cos(pitch)
    tz = hz + foot * np.sin(pitch)
    return hx, hz, tx, tz


def simulate_walking(
    *,
    duration_s: float = 8.0,
    fs: float = 100.0,
    direction: str | float = "+x",
    speed: float = 1.2,
    speed_change: float = 0.0,
    stride_s: float = 1.1,
    stance: float = 0.6,
    treadmill: bool = False,
    drift_m: float = -0.03,
    noise_mm: float = 0.5,
    lead_m: float | None = None,
    landing_speed: float = 0.7,
    seed: Seed = 0,
) -> SimulatedWalk:
    """One walk with known heel strikes and toe-offs of both feet.

    Parameters
    ----------
    duration_s, fs : float
        Length (s) and sampling rate (Hz).
    direction : {"+x", "-x", "+y", "-y"} or float
        Walking direction in the laboratory (an angle in degrees from +X).
    speed : float
        Walking (overground) or belt (treadmill) speed, m/s, at the start.
    speed_change : float
        Overground: relative change of speed by the end of the trial (e.g.
        0.3 walks 30 % faster at the end; stride length follows the speed,
        stride time changes by a third as much, as in people).
    stride_s : float
        Stride time at the start (s).
    stance : float
        Toe-off as a fraction of the stride (0.45-0.8).
    treadmill : bool
        Treadmill: the pelvis stays, apart from ``drift_m`` over the trial.
    drift_m : float
        Treadmill: pelvis travel along the walking direction over the trial
        (negative: drifting backwards).
    noise_mm : float
        Standard deviation of white marker noise (mm).
    lead_m : float, optional
        Heel in front of the pelvis at strike (m); default 19 % of the stride
        length (0.25 m at 1.2 m/s and 1.1 s strides), so that slow gait
        (e.g. ``speed=0.42, stride_s=1.6``) takes short steps.
    landing_speed : float
        The heel's forward speed as it lands, as a fraction of the walking
        speed (0.7; 0 places the foot straight down, negative draws it back
        before contact, as in slow and pathological gait).
    seed : int or numpy.random.Generator
        Noise, and the small stride-to-stride variability (sd 1.5 % of the
        stride time).

    Returns
    -------
    SimulatedWalk

    Examples
    --------
    >>> walk = simulate_walking(duration_s=5.0, treadmill=True, direction="-y", seed=3)
    >>> walk.pelvis.shape, sorted(walk.strikes)
    ((500, 3), ['left', 'right'])
    >>> bool(np.ptp(walk.pelvis[:, 1]) < 0.1)  # the pelvis stays on a treadmill
    True
    """
    return _walk(
        duration_s=duration_s,
        fs=fs,
        direction=direction,
        speed=speed,
        speed_change=speed_change,
        stride_s=stride_s,
        stance=stance,
        treadmill=treadmill,
        drift_m=drift_m,
        noise_mm=noise_mm,
        lead_m=lead_m,
        landing_speed=landing_speed,
        turn=None,
        seed=seed,
    )


def simulate_out_and_back(
    *,
    pass_s: float = 8.0,
    radius_m: float = 0.6,
    fs: float = 100.0,
    direction: str | float = "+x",
    speed: float = 1.2,
    stride_s: float = 1.1,
    stance: float = 0.6,
    noise_mm: float = 0.5,
    lead_m: float | None = None,
    landing_speed: float = 0.7,
    seed: Seed = 0,
) -> SimulatedWalk:
    """An overground walk out, a half-circle turn to the left, and back, with known events throughout.

    The gait of :func:`simulate_walking` (constant speed) is laid along a
    path: a straight pass of ``pass_s`` seconds, a half circle of radius
    ``radius_m`` (1.9 m at 0.6 m, 1.6 s at 1.2 m/s: a turning rate of about
    115 deg/s), and the same pass back, ``2 radius_m`` to the side of the
    first.  Markers keep their lateral offsets from the path; the events are
    those of the gait, in the turn too.

    Parameters
    ----------
    pass_s : float
        Duration of each straight pass (s).
    radius_m : float
        Radius of the turn (m).
    fs, direction, speed, stride_s, stance, noise_mm, lead_m, landing_speed, seed
        As in :func:`simulate_walking`; ``direction`` is that of the first
        pass.

    Returns
    -------
    SimulatedWalk
        ``direction`` is the first pass's.

    Examples
    --------
    >>> walk = simulate_out_and_back(pass_s=6.0, seed=1)
    >>> end_to_start = np.linalg.norm(walk.pelvis[-1, :2] - walk.pelvis[0, :2])
    >>> bool(end_to_start < 1.5)  # it ends beside where it started
    True
    """
    if not pass_s > 0 or not radius_m > 0:
        raise ValueError(f"pass_s and radius_m must be positive, got {pass_s!r} and {radius_m!r}")
    length = speed * pass_s
    duration = (2 * length + np.pi * radius_m) / speed
    return _walk(
        duration_s=duration,
        fs=fs,
        direction=direction,
        speed=speed,
        speed_change=0.0,
        stride_s=stride_s,
        stance=stance,
        treadmill=False,
        drift_m=0.0,
        noise_mm=noise_mm,
        lead_m=lead_m,
        landing_speed=landing_speed,
        turn=(length, radius_m),
        seed=seed,
    )


def _path(
    along: NDArray[np.float64], lateral: NDArray[np.float64], turn: tuple[float, float]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(x, y) of a point ``along`` the out-and-back path, ``lateral`` to its left."""
    length, r = turn
    phi = np.clip((along - length) / r, 0.0, np.pi)
    first, back = along < length, along >= length + np.pi * r
    px = np.where(first, along, np.where(back, length - (along - length - np.pi * r), length + r * np.sin(phi)))
    py = np.where(first, 0.0, np.where(back, 2 * r, r - r * np.cos(phi)))
    tx = np.where(first, 1.0, np.where(back, -1.0, np.cos(phi)))
    ty = np.where(first | back, 0.0, np.sin(phi))
    return px - ty * lateral, py + tx * lateral


def _walk(
    *,
    duration_s: float,
    fs: float,
    direction: str | float,
    speed: float,
    speed_change: float,
    stride_s: float,
    stance: float,
    treadmill: bool,
    drift_m: float,
    noise_mm: float,
    lead_m: float | None,
    landing_speed: float,
    turn: tuple[float, float] | None,
    seed: Seed,
) -> SimulatedWalk:
    rng = as_generator(seed)
    if not (0.45 < stance < 0.8):
        raise ValueError(f"stance must be in (0.45, 0.8) of the stride, got {stance!r}")
    if isinstance(direction, str):
        if direction.lower() not in _DIRECTIONS:
            raise ValueError(
                f"direction must be one of {sorted(_DIRECTIONS)} or an angle in degrees, got {direction!r}"
            )
        angle = np.deg2rad(_DIRECTIONS[direction.lower()])
    else:
        angle = np.deg2rad(float(direction))
    n = round(duration_s * fs)
    t = np.arange(n) / fs
    foot = 0.2
    # heel in front of the pelvis at strike (m): 19 % of the stride length (0.25 m at 1.2 m/s, 1.1 s)
    lead = 0.25 * speed * stride_s / 1.32 if lead_m is None else float(lead_m)

    def speed_at(time: NDArray[np.float64]) -> NDArray[np.float64]:
        return speed * (1.0 + (0.0 if treadmill else speed_change) * time / duration_s)

    def travel(time: NDArray[np.float64]) -> NDArray[np.float64]:  # integral of speed_at
        rate = 0.0 if treadmill else speed_change
        return speed * (time + rate * time**2 / (2 * duration_s))

    # right strikes from before the start to after the end; stride time follows speed^(1/3)
    strikes = [-1.5 * stride_s + rng.uniform(0, stride_s)]
    while strikes[-1] < duration_s + 1.5 * stride_s:
        tt = strikes[-1]
        tk = stride_s * (speed_at(np.array([max(tt, 0.0)]))[0] / speed) ** (-1 / 3)
        strikes.append(tt + tk * (1 + 0.015 * rng.standard_normal()))
    right = np.array(strikes)
    left = 0.5 * (right[:-1] + right[1:])  # contralateral strike half a stride later
    sway = 0.015 * np.sin(2 * np.pi * np.interp(t, right, np.arange(right.size)))  # one side-to-side per stride
    bounce = 0.02 * np.cos(4 * np.pi * np.interp(t, right, np.arange(right.size)))
    x_pelvis_ground = travel(t)  # pelvis along the progression axis, ground (belt) frame
    tracks = {}
    for side, hs, y0 in (("R", right, -0.09), ("L", left, 0.09)):
        footprint = travel(hs) + lead
        hx, hz, tx, tz = _foot_track(t, hs, stance, foot, footprint, speed_at(hs), landing_speed)
        tracks[side] = (hx, hz, tx, tz, y0)
    shift = speed * t if treadmill else 0.0  # the belt carries the ground frame backwards
    drift = drift_m * t / duration_s if treadmill else 0.0
    shift = shift - drift
    pelvis_x = x_pelvis_ground - shift
    c, s = np.cos(angle), np.sin(angle)

    def to_lab(
        along: NDArray[np.float64], lateral: NDArray[np.float64] | float, z: NDArray[np.float64] | float
    ) -> NDArray[np.float64]:
        along = np.broadcast_to(along, t.shape)
        lateral = np.broadcast_to(lateral, t.shape)
        if turn is not None:
            along, lateral = _path(along, lateral, turn)  # (x, y) in the first pass' frame
        return np.column_stack([c * along - s * lateral, s * along + c * lateral, np.broadcast_to(z, t.shape)])

    markers = {
        "LASI": to_lab(pelvis_x + 0.05, sway + 0.12, 0.95 + bounce),
        "RASI": to_lab(pelvis_x + 0.05, sway - 0.12, 0.95 + bounce),
        "LPSI": to_lab(pelvis_x - 0.12, sway + 0.05, 1.0 + bounce),
        "RPSI": to_lab(pelvis_x - 0.12, sway - 0.05, 1.0 + bounce),
    }
    for side, (hx, hz, tx, tz, y0) in tracks.items():
        markers[f"{side}HEE"] = to_lab(hx - shift, y0 + 0.3 * sway, 0.03 + hz)
        markers[f"{side}TOE"] = to_lab(tx - shift, y0 + 0.3 * sway + np.sign(y0) * 0.02, 0.02 + tz)
    if noise_mm:
        for name, value in markers.items():
            markers[name] = value + rng.normal(0.0, noise_mm / 1000.0, value.shape)
    pelvis = np.mean([markers[k] for k in ("LASI", "RASI", "LPSI", "RPSI")], axis=0)

    def inside(x: NDArray[np.float64]) -> NDArray[np.float64]:
        return x[(x >= 0) & (x <= t[-1])]

    return SimulatedWalk(
        fs=float(fs),
        time=t,
        pelvis=pelvis,
        markers=markers,
        strikes={"left": inside(left), "right": inside(right)},
        toe_offs={
            "left": inside(left[:-1] + stance * np.diff(left)),
            "right": inside(right[:-1] + stance * np.diff(right)),
        },
        direction=np.array([c, s, 0.0]),
        treadmill=bool(treadmill),
    )
