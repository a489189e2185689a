"""Gait events from marker trajectories: heel strikes and toe-offs, overground, on a treadmill, out-and-back.

Methods (``gait_events(..., method=)``), each implemented from its publication
(the choices the papers leave open are ours and said in the helpers' docstrings):

* ``"highpass"`` (**default**), Desailly, Daniel, Sardain and Lacouture, "Foot
  contact event detection using kinematic data in cerebral palsy children and
  normal adults gait" (Gait & Posture 29(1), 2009): the heel's and toe's
  positions along the direction of progression, high-pass filtered (cut-off
  at half the stride frequency) so that only the stride oscillation stays;
  strike = maximum of the heel, toe-off = minimum of the toe.  No pelvis.
* ``"zeni"``, Zeni, Richards and Higginson, "Two simple methods for
  determining gait events during treadmill and overground walking using
  kinematic data" (Gait & Posture 27(4), 2008): strike = maximum of the
  heel's lead over the pelvis, toe-off = minimum of the toe's.  Known to
  strike early on slow gait (issue 24: 68-110 ms at 0.42 m/s): it warns
  :class:`SlowGaitWarning` below 0.6 leg lengths per second, and so does
  the high-pass rule, which finds the same instant on the simulations.
* ``"velocity"``, O'Connor, Thorpe, O'Malley and Vaughan, "Automatic
  detection of gait events using kinematic data" (Gait & Posture 25(3),
  2007), the foot-velocity algorithm: strike = trough, toe-off = crest of the
  vertical velocity of the foot centre (midpoint of heel and toe).

The default is the method with the smallest worst median error in the table
of ``docs/gait_events.md`` (every real recording the tests hold, against
annotated events and force plates; ``python tests/test_gait_events_real.py``
prints it): high-pass, heel strikes -25 ms (treadmill) and +2 ms (out-and-back,
gaitmap), toe-offs +4 and -11 ms; Zeni -28 / +46 and +5 / -35 ms.
Each extremum is refined to sub-frame precision by a parabola through the
three samples around it.

Direction of progression (when ``direction`` is not given), see
:func:`walking_direction`: overground, the pelvis' horizontal travel over the
trial (when it exceeds the feet's swing about the pelvis); on a treadmill (the
pelvis drifts a few cm, either way), the axis along which the feet swing about
the pelvis, signed by the swing/stance asymmetry: a foot moves forward
relative to the pelvis fast and briefly (swing, ~40 % of the stride) and
backwards slowly and long (stance, ~60 %), so the heel's velocity relative
to the pelvis is skewed towards the front.  When neither cue is clear the
functions raise and ask for ``direction=``.

Out-and-back walks and turns: :func:`straight_passes` splits a trial by the
pelvis' horizontal heading (low-passed below the step frequency; a pass turns
slower than 30 deg/s for at least 2 s), :func:`gait_events_by_pass` finds the
events of each pass with its own direction and drops the turns.
:func:`gait_events` refuses a trial of several passes instead of reading a
walk that ends near its start as a treadmill walk.

Plausibility (``check=True``, see :func:`check_gait_events`): strikes and
toe-offs alternate on each foot, left and right strikes alternate, strides
last 0.5-3.0 s (cadence 40-240 steps/min), every stride is within
0.67-1.5 x the median stride, the heel signal repeats (autocorrelation at the
stride lag at least 0.5) and, with both feet, the feet swing in antiphase.
Input that is not walking -- a countermovement jump, noise -- raises
:class:`~mocapfda.cycles.ImplausibleEventsError` (a ``ValueError``) naming
the check that failed, instead of returning events.

:func:`heel_contacts` (used by :mod:`mocapfda.sessions`) keeps Zeni's rule.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.signal import butter, find_peaks, sosfiltfilt

from mocapfda._validate import real_number
from mocapfda.cycles import ImplausibleEventsError

__all__ = [
    "GaitEvents",
    "ImplausibleEventsError",
    "check_gait_events",
    "gait_events",
    "heel_contacts",
    "heel_contacts_batch",
    "METHODS",
    "Pass",
    "SlowGaitWarning",
    "gait_events_by_pass",
    "progression_signal",
    "straight_passes",
    "walking_direction",
]

#: Human walking (and running) strides: cadence 40-240 steps/min.
STRIDE_TIME_RANGE_S: tuple[float, float] = (0.5, 3.0)
#: A stride further than this factor from the trial's median stride is irregular.
_IRREGULAR = 1.5
#: |skewness| of the feet's relative velocity below this is not a direction cue
#: (0.6-1.0 per marker on the real treadmill walk of the tests, 1.0-1.5 in
#: mocapfda.simulate.walking; see walking_direction).
_MIN_SKEW = 0.15
#: Normalised autocorrelation of the heel signal at the stride lag (walking: > 0.8).
_MIN_PERIODICITY = 0.5

_SIDES = ("left", "right")


def _as_track(x: ArrayLike, name: str) -> NDArray[np.float64]:
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a numeric array of shape (n_frames, 3)") from None
    if a.ndim < 2 or a.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (n_frames, 3) (laboratory X, Y, Z per frame), got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains NaN or inf; fill marker gaps (e.g. interpolate) before detecting events")
    return a


def _rate(fs: object) -> float:
    try:
        rate = float(fs)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise TypeError(f"fs must be a number (Hz), got {fs!r}") from None
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"fs must be a positive sampling rate in Hz, got {fs!r}")
    return rate


def _given_direction(direction: ArrayLike) -> NDArray[np.float64]:
    """Unit horizontal vector from a user's ``direction`` (Z is up)."""
    try:
        d = np.asarray(direction, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise TypeError(f"direction must be a numeric 3-vector, e.g. [1, 0, 0], got {direction!r}") from None
    if d.shape != (3,):
        raise ValueError(f"direction must be a 3-vector, got shape {d.shape}")
    if not np.isfinite(d).all():
        raise ValueError(f"direction must be finite, got {d.tolist()}")
    if not np.any(d):
        raise ValueError(
            "direction is zero ([0, 0, 0]); pass the walking direction as a horizontal vector, "
            "e.g. direction=[1, 0, 0] for walking towards +X"
        )
    h = d.copy()
    h[2] = 0.0
    norm = np.linalg.norm(h)
    if not norm > 1e-9 * np.linalg.norm(d):
        raise ValueError(
            f"direction {d.tolist()} is vertical; the direction of progression is horizontal "
            "(laboratory Z is up), e.g. direction=[1, 0, 0]"
        )
    return h / norm


def _dominant_period(x: NDArray[np.float64], min_lag: int) -> tuple[float, float]:
    """(lag in frames, normalised autocorrelation there) of the highest autocorrelation peak beyond ``min_lag``.

    (NaN, 0) if there is none within two thirds of the recording.
    """
    y = x - x.mean()
    n = y.shape[0]
    spec = np.fft.rfft(y, 2 * n)
    ac = np.fft.irfft(spec * np.conj(spec))[: 2 * n // 3]
    if not ac[0] > 0:
        return np.nan, 0.0
    peaks, _ = find_peaks(ac)
    peaks = peaks[peaks >= min_lag]
    if not peaks.size:
        return np.nan, 0.0
    # the lag from the biased estimate (it decays with the lag, so one stride
    # beats two); the periodicity from the unbiased one (each lag averaged
    # over the n - lag products it has), 1 for an exactly repeating signal
    best = int(peaks[np.argmax(ac[peaks])])
    return float(best), float(ac[best] / (n - best) / (ac[0] / n))


def _skewness(v: NDArray[np.float64]) -> float:
    v = v - v.mean()
    m2 = float(np.mean(v**2))
    return float(np.mean(v**3) / m2**1.5) if m2 > 0 else 0.0


@dataclass(frozen=True)
class _Direction:
    unit: NDArray[np.float64]
    source: str


def _infer_direction(pelvis: NDArray[np.float64], feet: list[NDArray[np.float64]]) -> _Direction:
    """See :func:`walking_direction` (inputs already validated, same shape)."""
    rel = np.stack([f - pelvis for f in feet])[..., :2]  # (n_feet, n_frames, 2): horizontal only
    n = pelvis.shape[0]
    centred = rel - rel.mean(axis=1, keepdims=True)
    cov = np.einsum("fti,ftj->ij", centred, centred) / (len(feet) * n)
    evals, evecs = np.linalg.eigh(cov)  # ascending
    tiny = 1e-9 * max(1.0, float(np.abs(rel).max()), float(np.abs(pelvis).max()))
    moving_feet = bool(evals[1] > tiny**2)
    axis = evecs[:, 1]
    swing = 4.0 * np.sqrt(max(float(evals[1]), 0.0))  # ~ peak-to-peak excursion of the feet about the pelvis
    travel = pelvis[-1, :2] - pelvis[0, :2]
    foot_sign, skew = 0.0, 0.0
    if moving_feet:
        # the feet's speed relative to the pelvis along the swing axis, over ~4 % of a stride
        along = centred @ axis  # (n_feet, n_frames)
        period, _ = _dominant_period(along[0], min_lag=4)
        lag = max(1, round(0.04 * period)) if np.isfinite(period) else max(1, n // 100)
        vel = along[:, 2 * lag :] - along[:, : -2 * lag]
        skew = float(np.mean([_skewness(v) for v in vel]))
        foot_sign = float(np.sign(skew)) if abs(skew) >= _MIN_SKEW else 0.0
    distance = float(np.linalg.norm(travel))
    if distance > max(swing, tiny):
        unit = np.array([travel[0], travel[1], 0.0]) / distance
        if foot_sign != 0 and foot_sign * float(unit[:2] @ axis) < -0.5:
            raise ValueError(
                "cannot tell the direction of progression: the pelvis travels one way but the feet swing "
                "as if walking the other way (walking backwards?); pass direction= explicitly"
            )
        return _Direction(unit, "pelvis travel")
    if not moving_feet:
        raise ValueError(
            "cannot tell the direction of progression: the pelvis does not travel and the feet do not move "
            "relative to it; pass direction=[1, 0, 0] (or the walkway direction) explicitly"
        )
    if evals[0] > 0.5 * evals[1]:
        raise ValueError(
            "cannot tell the direction of progression: the pelvis hardly moves (treadmill?) and the feet "
            "do not swing along one horizontal axis; pass direction=[1, 0, 0] (or the walking direction) "
            "explicitly"
        )
    if foot_sign == 0:
        raise ValueError(
            "cannot tell the direction of progression: the pelvis hardly moves (treadmill?) and the feet's "
            f"forward and backward swings look alike (skewness {skew:+.2f} of their velocity about the "
            "pelvis; a real treadmill walk gives 0.6-1.0); pass direction= explicitly, e.g. direction=[1, 0, 0]"
        )
    unit = np.array([axis[0], axis[1], 0.0]) * foot_sign
    return _Direction(unit, "foot swing")


def walking_direction(pelvis: ArrayLike, *feet: ArrayLike) -> NDArray[np.float64]:
    """Horizontal unit direction of progression, from the pelvis and one or more foot markers.

    Two cues, so that overground and treadmill walking both work without
    being told the direction:

    1. **Overground**: if the pelvis' horizontal travel from the first to the
       last frame is longer than the feet's swing about the pelvis (about
       4 standard deviations of their relative position), the direction is
       that travel.  If the feet clearly swing the other way (walking
       backwards), it raises instead of guessing.
    2. **Treadmill** (the pelvis stays, or drifts a few cm either way): the
       axis along which the feet swing about the pelvis (principal axis of
       their horizontal relative positions), pointing to where the feet move
       *fast*: relative to the pelvis a foot swings forward in ~40 % of the
       stride and goes back in stance in ~60 %, so its relative velocity is
       skewed forwards (skewness 0.6-1.0 per heel or toe marker on the
       real treadmill walk of the tests).  If the skewness is below 0.15, or the feet do not swing along one axis, it raises and
       asks for ``direction=``.

    Parameters
    ----------
    pelvis : array_like, shape (n_frames, 3)
        A pelvis point (e.g. the mean of the ASIS and PSIS markers), laboratory
        coordinates with Z up; any length unit.
    *feet : array_like, shape (n_frames, 3)
        Heel and/or toe markers (at least one).

    Returns
    -------
    ndarray, shape (3,)
        Unit vector with zero Z component.

    Examples
    --------
    On a treadmill: the pelvis stays put, the heel moves forward (+Y) fast and
    back slowly:

    >>> t = np.arange(1000) / 100.0
    >>> phase = (t / 1.1) % 1.0
    >>> lead = np.where(phase < 0.6, 0.3 - phase, -0.3 + 1.5 * (phase - 0.6))  # stance, then swing
    >>> pelvis = np.column_stack([0 * t, 0.002 * t, 0 * t + 1.0])
    >>> heel = pelvis + np.column_stack([0 * t, lead, 0 * t - 0.9])
    >>> walking_direction(pelvis, heel).round(6) + 0.0
    array([0., 1., 0.])
    """
    p = _as_track(pelvis, "pelvis")
    if p.ndim != 2:
        raise ValueError(f"pelvis must have shape (n_frames, 3), got {p.shape}")
    if not feet:
        raise TypeError("walking_direction needs at least one foot marker (heel or toe) after the pelvis")
    tracks = [_as_track(f, f"feet[{k}]") for k, f in enumerate(feet)]
    for k, f in enumerate(tracks):
        if f.shape != p.shape:
            raise ValueError(f"feet[{k}] has shape {f.shape} but pelvis has {p.shape}; they must match")
    if p.shape[0] < 3:
        raise ValueError(f"need at least 3 frames to tell the walking direction, got {p.shape[0]}")
    return _infer_direction(p, tracks).unit


def progression_signal(heel: ArrayLike, pelvis: ArrayLike, direction: ArrayLike | None = None) -> NDArray[np.float64]:
    """Heel position in front of the pelvis along the direction of progression (input units).

    Parameters
    ----------
    heel, pelvis : array_like, shape (..., n_frames, 3)
        Heel (or toe) marker and a pelvis point (e.g. the mean of the ASIS and
        sacrum markers) in laboratory coordinates; leading axes are trials.
    direction : array_like, shape (3,), optional
        Direction of progression (its horizontal part is used); default, per
        trial, :func:`walking_direction` of the pelvis and this marker.

    Returns
    -------
    ndarray, shape (..., n_frames)

    Examples
    --------
    >>> t = np.linspace(0, 2, 5)[:, None]
    >>> pelvis = np.hstack([1.2 * t, 0 * t, 0 * t + 1])
    >>> heel = pelvis + [0.3, 0.0, -0.9]
    >>> progression_signal(heel, pelvis).round(6)  # direction: the pelvis' travel, +X
    array([0.3, 0.3, 0.3, 0.3, 0.3])
    """
    h = _as_track(heel, "heel")
    p = _as_track(pelvis, "pelvis")
    if h.shape != p.shape:
        raise ValueError(
            f"heel and pelvis must have the same shape (same number of frames), got {h.shape} and {p.shape}"
        )
    if direction is None:
        flat_h, flat_p = h.reshape(-1, *h.shape[-2:]), p.reshape(-1, *p.shape[-2:])
        if flat_h.shape[1] < 3:
            raise ValueError(f"need at least 3 frames to tell the walking direction, got {flat_h.shape[1]}")
        unit = np.stack([_infer_direction(pp, [hh]).unit for hh, pp in zip(flat_h, flat_p)])
        unit = unit.reshape(h.shape[:-2] + (3,))
    else:
        unit = _given_direction(direction)
    return np.einsum("...fi,...i->...f", h - p, unit)


@lru_cache(maxsize=16)
def _lowpass(cutoff_hz: float, rate: float) -> NDArray[np.float64]:
    return butter(4, cutoff_hz, fs=rate, output="sos")


def _check_smooth(smooth_hz: float | None, rate: float) -> None:
    if smooth_hz is None:
        return
    try:
        ok = 0 < float(smooth_hz) < rate / 2
    except (TypeError, ValueError):
        raise TypeError(f"smooth_hz must be a number (Hz) or None, got {smooth_hz!r}") from None
    if not ok:
        raise ValueError(f"smooth_hz must be in (0, fs/2) = (0, {rate / 2}), got {smooth_hz!r}")


def _smooth(s: NDArray[np.float64], smooth_hz: float | None, rate: float) -> NDArray[np.float64]:
    if smooth_hz is None:
        return s
    _check_smooth(smooth_hz, rate)
    sos = _lowpass(float(smooth_hz), rate)
    n = s.shape[-1]
    # filtfilt pads by reflection; short recordings get a shorter pad
    return sosfiltfilt(sos, s, axis=-1, padlen=min(3 * (2 * sos.shape[0] + 1), n - 1))


def _extrema(row: NDArray[np.float64], distance: float, kind: Literal["max", "min"]) -> NDArray[np.float64]:
    """Sub-frame maxima (or minima) in the upper (lower) half of the range, ``distance`` frames apart."""
    y = row if kind == "max" else -row
    n = y.shape[0]
    # a height threshold (upper half of the range) rather than a prominence:
    # prominence is measured against the recording's ends, so it would reject
    # a genuine event a few frames before the last sample
    peaks, _ = find_peaks(y, distance=max(1.0, float(distance)), height=0.5 * (y.min() + y.max()))
    peaks = peaks[(peaks > 0) & (peaks < n - 1)]
    # parabola through (k-1, k, k+1): vertex offset in (-1/2, 1/2) frames
    y0, y1, y2 = y[peaks - 1], y[peaks], y[peaks + 1]
    denom = y0 - 2.0 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.where(denom < 0, 0.5 * (y0 - y2) / denom, 0.0)
    return peaks + np.clip(offset, -0.5, 0.5)


def _stride_frames(s: NDArray[np.float64], rate: float, min_stride_s: float | None) -> tuple[float, float, float]:
    """(minimum peak distance, stride period, periodicity) in frames for one signal."""
    period, periodicity = _dominant_period(s, min_lag=max(2, int(0.3 * rate)))
    if min_stride_s is None:
        distance = 0.5 * rate if np.isnan(period) else 0.6 * period
    else:
        if not min_stride_s > 0:
            raise ValueError(f"min_stride_s must be positive (seconds), got {min_stride_s!r}")
        distance = min_stride_s * rate
    return distance, period, periodicity


def _check_strikes(strikes: NDArray[np.float64], rate: float, periodicity: float, side: str) -> list[str]:
    """Names of the failed checks for one foot's strikes (empty list: plausible)."""
    failed = []
    if periodicity < _MIN_PERIODICITY:
        failed.append(
            f"{side}: the heel's lead over the pelvis does not repeat (autocorrelation {periodicity:.2f} at the "
            f"best stride lag; walking gives > 0.8)"
        )
    if strikes.size < 2:
        failed.append(f"{side}: fewer than two heel strikes ({strikes.size}), so not one whole stride")
        return failed
    strides = np.diff(strikes) / rate
    lo, hi = STRIDE_TIME_RANGE_S
    out = np.flatnonzero((strides < lo) | (strides > hi))
    if out.size:
        failed.append(
            f"{side}: stride time(s) {np.round(strides[out], 2).tolist()} s outside the human range "
            f"{lo}-{hi} s (cadence 40-240 steps/min)"
        )
    med = float(np.median(strides))
    odd = np.flatnonzero((strides > _IRREGULAR * med) | (strides < med / _IRREGULAR))
    if odd.size:
        failed.append(
            f"{side}: irregular strides: {np.round(strides[odd], 2).tolist()} s against a median of {med:.2f} s "
            f"(each stride must be within {1 / _IRREGULAR:.2f}-{_IRREGULAR:.2f} x the median)"
        )
    return failed


def _raise_if(failed: list[str], what: str) -> None:
    if failed:
        raise ImplausibleEventsError(
            f"{what} do not look like walking: " + "; ".join(failed) + ". Check the markers (heel, toe, pelvis) "
            "and that the recording is walking; to get the raw extrema anyway pass check=False"
        )


def heel_contacts(
    heel: ArrayLike,
    pelvis: ArrayLike,
    fs: float,
    *,
    direction: ArrayLike | None = None,
    smooth_hz: float | None = 6.0,
    min_stride_s: float | None = None,
    check: bool = True,
) -> NDArray[np.float64]:
    """Heel-strike (initial-contact) frames of one foot, as fractional frame indices.

    The Zeni et al. (2008) rule (see the module docstring); for heel strikes
    *and* toe-offs of both feet use :func:`gait_events`.

    Parameters
    ----------
    heel, pelvis : array_like, shape (n_frames, 3)
        Heel marker of the foot of interest and a pelvis point, any length unit.
    fs : float
        Sampling rate (Hz).
    direction : array_like, shape (3,), optional
        Direction of progression; default :func:`walking_direction` of the
        pelvis and the heel (pelvis travel overground, the heel's swing on a
        treadmill).
    smooth_hz : float or None
        Cut-off of the zero-phase 4th-order Butterworth low-pass applied first
        (None: no filtering).  Walking kinematics live below ~6 Hz.
    min_stride_s : float, optional
        Shortest plausible stride (s); default 60 % of the dominant period of
        the signal (autocorrelation), or 0.5 s if no period is found.
    check : bool
        Refuse input that does not look like walking: heel signal not
        periodic, fewer than two strikes, strides outside 0.5-3.0 s or
        irregular (see :func:`check_gait_events`).

    Returns
    -------
    ndarray of float
        Increasing frame indices (``index / fs`` is the time in seconds) of the
        detected contacts; contacts closer than one frame to either end of the
        recording cannot be seen as maxima and are not returned.

    Raises
    ------
    ImplausibleEventsError
        (a ValueError) with ``check=True``, when the result is not walking.
    ValueError
        Bad shapes, NaNs, non-positive ``fs``, a zero ``direction``, or a
        direction that cannot be told without ``direction=``.

    Examples
    --------
    A heel swinging 0.3 m in front of and behind a pelvis walking at 1.2 m/s,
    one stride per second, contacts at t = 0.25 + k s:

    >>> fs = 200.0
    >>> t = np.arange(int(4 * fs)) / fs
    >>> pelvis = np.column_stack([1.2 * t, 0 * t, 0 * t + 1.0])
    >>> heel = pelvis + np.column_stack([0.3 * np.sin(2 * np.pi * t), 0 * t, 0 * t - 0.9])
    >>> (heel_contacts(heel, pelvis, fs) / fs).round(3)
    array([0.25, 1.25, 2.25, 3.25])
    """
    _check_single(heel, "heel")
    return heel_contacts_batch(
        heel, pelvis, fs, direction=direction, smooth_hz=smooth_hz, min_stride_s=min_stride_s, check=check
    )[0]


def _check_single(x: ArrayLike, name: str) -> None:
    if _as_track(x, name).ndim != 2:
        raise ValueError(
            f"{name} must have shape (n_frames, 3), got {np.shape(x)}; use heel_contacts_batch for several trials"
        )


def heel_contacts_batch(
    heel: ArrayLike,
    pelvis: ArrayLike,
    fs: float,
    *,
    direction: ArrayLike | None = None,
    smooth_hz: float | None = 6.0,
    min_stride_s: float | None = None,
    check: bool = True,
) -> list[NDArray[np.float64]]:
    """:func:`heel_contacts` for many trials of the same length at once.

    Parameters
    ----------
    heel, pelvis : array_like, shape (n_trials, n_frames, 3) or (n_frames, 3)
    fs, direction, smooth_hz, min_stride_s, check
        As in :func:`heel_contacts`; the filtering is vectorised over trials,
        the direction, period estimate and peak picking loop over them.

    Returns
    -------
    list of ndarray
        One array of fractional frame indices per trial.

    Examples
    --------
    >>> fs = 200.0
    >>> t = np.arange(int(3 * fs)) / fs
    >>> pelvis = np.column_stack([1.2 * t, 0 * t, 0 * t + 1.0])
    >>> lead = np.column_stack([0.3 * np.sin(2 * np.pi * t), 0 * t, 0 * t])
    >>> found = heel_contacts_batch(np.stack([pelvis + lead, pelvis - lead]), np.stack([pelvis, pelvis]), fs)
    >>> [(f / fs).round(2).tolist() for f in found]
    [[0.25, 1.25, 2.25], [0.75, 1.75, 2.75]]
    """
    rate = _rate(fs)
    _check_smooth(smooth_hz, rate)
    if min_stride_s is not None and not min_stride_s > 0:
        raise ValueError(f"min_stride_s must be positive (seconds), got {min_stride_s!r}")
    h = _as_track(heel, "heel")
    p = _as_track(pelvis, "pelvis")
    if h.shape != p.shape:
        raise ValueError(
            f"heel and pelvis must have the same shape (same number of frames), got {h.shape} and {p.shape}"
        )
    if h.shape[-2] < 3:
        raise ValueError(f"need at least 3 frames to find contacts, got {h.shape[-2]}")
    if direction is None:
        # overground this is the pelvis' travel, as Zeni et al.; the feet decide on a treadmill; a walk
        # of several passes has no one direction (it would read as a treadmill walk): refused
        for hh, pp in zip(h.reshape(-1, *h.shape[-2:]), p.reshape(-1, *p.shape[-2:])):
            _refuse_several_passes(pp, [hh], rate)
        s = progression_signal(h, p)
    else:
        s = progression_signal(h, p, direction)
    s = _smooth(s.reshape(-1, s.shape[-1]), smooth_hz, rate)
    out = []
    for k, row in enumerate(s):  # per trial: 1-D period estimate and peak search
        distance, _, periodicity = _stride_frames(row, rate, min_stride_s)
        strikes = _extrema(row, distance, "max")
        if check:
            _raise_if(
                _check_strikes(strikes, rate, periodicity, "heel" if s.shape[0] == 1 else f"trial {k}"),
                "the heel contacts",
            )
        out.append(strikes)
    return out


@dataclass(frozen=True)
class GaitEvents:
    """Heel strikes and toe-offs per foot, as fractional frame indices.

    Attributes
    ----------
    strikes, toe_offs : dict {"left", "right"} -> ndarray of float
        Increasing frame indices (``/ fs`` for seconds) of each foot's heel
        strikes and toe-offs; only the feet given are present.
    fs : float
        Sampling rate (Hz).
    direction : ndarray, shape (3,)
        The horizontal unit direction of progression used.
    direction_source : {"given", "pelvis travel", "foot swing", "pass heading"}
        Where it came from (see :func:`walking_direction`; "pass heading":
        the straight pass's, from :func:`gait_events_by_pass`).
    periodicity : dict {"left", "right"} -> float
        Normalised autocorrelation of each heel signal at the stride lag.
    """

    strikes: Mapping[str, NDArray[np.float64]]
    toe_offs: Mapping[str, NDArray[np.float64]]
    fs: float
    direction: NDArray[np.float64]
    direction_source: str
    periodicity: Mapping[str, float] = field(default_factory=dict)

    def labelled(self) -> list[tuple[float, str, str]]:
        """All events as ``(time_s, context, label)`` sorted by time, in the C3D EVENT group's words.

        Context is ``"Left"``/``"Right"``, label ``"Foot Strike"``/``"Foot Off"``.
        """
        rows = [
            (float(f) / self.fs, side.capitalize(), label)
            for kind, label in ((self.strikes, "Foot Strike"), (self.toe_offs, "Foot Off"))
            for side, frames in kind.items()
            for f in frames
        ]
        return sorted(rows)


def _alternate(first: NDArray[np.float64], second: NDArray[np.float64]) -> bool:
    """Whether exactly one ``second`` event lies between consecutive ``first`` events (edges excepted)."""
    if first.size < 2:
        return True
    counts = np.diff(np.searchsorted(second, first))
    return bool(np.all(counts == 1))


def _phase_in(events: NDArray[np.float64], strikes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Phase (0-1) of each event inside the stride of ``strikes`` that contains it (events outside dropped)."""
    idx = np.searchsorted(strikes, events) - 1
    inside = (idx >= 0) & (idx < strikes.size - 1)
    i = idx[inside]
    return (events[inside] - strikes[i]) / (strikes[i + 1] - strikes[i])


def check_gait_events(events: GaitEvents) -> None:
    """Raise :class:`~mocapfda.cycles.ImplausibleEventsError` unless ``events`` look like walking.

    The checks, each named in the message when it fails:

    * per foot: the heel signal repeats (normalised autocorrelation at the
      stride lag >= 0.5; walking > 0.8); at least two strikes; stride times
      within 0.5-3.0 s (cadence 40-240 steps/min, slow pathological walking
      to running); each stride within 0.67-1.5 x the median (walking varies
      by a few per cent, and changes of speed within a trial by less than
      this);
    * per foot: strikes and toe-offs alternate (exactly one toe-off between
      consecutive strikes, one strike between consecutive toe-offs), and
      each toe-off falls at 30-85 % of its stride (stance: ~60 % walking,
      ~35 % running);
    * both feet: left and right strikes alternate, each left strike at
      25-75 % of the right stride (~50 % in walking; hemiparetic step-time
      asymmetry stays inside).

    Parameters
    ----------
    events : GaitEvents

    Examples
    --------
    >>> ev = GaitEvents({"right": np.array([10.0, 110.0, 210.0])}, {"right": np.array([70.0, 170.0])},
    ...                 100.0, np.array([1.0, 0, 0]), "given", {"right": 0.9})
    >>> check_gait_events(ev)  # strides of 1 s, toe-off at 60 %: fine
    >>> bad = GaitEvents({"right": np.array([10.0, 30.0, 210.0])}, {"right": np.array([70.0, 170.0])},
    ...                  100.0, np.array([1.0, 0, 0]), "given", {"right": 0.9})
    >>> check_gait_events(bad)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    mocapfda.cycles.ImplausibleEventsError: the gait events do not look like walking: right: stride time(s) [0.2] s ...
    """
    rate = events.fs
    failed: list[str] = []
    for side, hs in events.strikes.items():
        failed += _check_strikes(hs, rate, events.periodicity.get(side, 1.0), side)
        to = events.toe_offs.get(side)
        if to is None or hs.size < 2:
            continue
        if not (_alternate(hs, to) and _alternate(to, hs)):
            failed.append(f"{side}: heel strikes and toe-offs do not alternate")
            continue
        # stance fraction of each stride that has a toe-off inside it
        frac = _phase_in(to, hs)
        bad = np.flatnonzero((frac < 0.3) | (frac > 0.85))
        if bad.size:
            failed.append(
                f"{side}: toe-off at {np.round(100 * frac[bad]).astype(int).tolist()} % of the stride "
                "(walking ~60 %, running ~35 %; accepted 30-85 %)"
            )
    if len(events.strikes) == 2:
        left, right = events.strikes["left"], events.strikes["right"]
        if not (_alternate(left, right) and _alternate(right, left)):
            failed.append("left and right heel strikes do not alternate")
        else:
            frac = _phase_in(left, right)
            bad = np.flatnonzero((frac < 0.25) | (frac > 0.75))
            if bad.size:
                failed.append(
                    f"left heel strikes at {np.round(100 * frac[bad]).astype(int).tolist()} % of the right "
                    "stride (walking ~50 %; accepted 25-75 %)"
                )
    _raise_if(failed, "the gait events")


#: Methods of :func:`gait_events`; the default is chosen from the accuracy table of docs/gait_events.md.
METHODS = ("zeni", "velocity", "highpass")
DEFAULT_METHOD = "highpass"
#: Walking speed over leg length (1/s) below which Zeni's rule is known to strike early (see SlowGaitWarning).
SLOW_GAIT_PER_S = 0.6


class SlowGaitWarning(UserWarning):
    """A heel-position method on slow gait: its heel strikes come early (issue 24: Zeni 68-110 ms at 0.42 m/s).

    Zeni's rule takes the strike where the heel is furthest in front of the
    pelvis, the high-pass rule where it is furthest in front of the steady
    progression: both where the heel's forward speed falls to the walking
    speed, which on slow gait (the foot placed down, or drawn back, while the
    body hardly moves on) comes well before contact.  On
    :mod:`mocapfda.simulate.walking` the two find the same instant whatever
    the heel's landing speed (tested), so both are warned about; the
    foot-velocity method (``method="velocity"``) does not use the heel's
    position, and its error there does not change with the landing speed
    (no real slow recording is held to measure it).
    """


def _speed_per_leg(
    pelvis: NDArray[np.float64], heels: list[NDArray[np.float64]], unit: NDArray[np.float64], rate: float
) -> float:
    """Walking speed divided by the pelvis' height above the heels (1/s; unit-free, about speed / leg length).

    The speed is that of the pelvis relative to the foot in stance: the
    derivative of ``(pelvis - heel) . d`` is the walking speed while the heel
    is on the ground (overground the heel stands, on a treadmill the pelvis
    does), and stance is ~60 % of the stride, so the median over frames falls
    in stance.
    """
    speeds = [float(np.median(np.gradient((pelvis - h) @ unit) * rate)) for h in heels]
    height = float(np.median(pelvis[:, 2] - np.mean([h[:, 2] for h in heels], axis=0)))
    if not height > 0:
        return float("nan")
    return float(np.median(speeds)) / height


def _refine(y: NDArray[np.float64], k: NDArray[np.intp]) -> NDArray[np.float64]:
    """Sub-frame vertex of a parabola through (k-1, k, k+1) for maxima of ``y``."""
    k = k[(k > 0) & (k < y.size - 1)]
    y0, y1, y2 = y[k - 1], y[k], y[k + 1]
    denom = y0 - 2.0 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.where(denom < 0, 0.5 * (y0 - y2) / denom, 0.0)
    return k + np.clip(offset, -0.5, 0.5)


def _velocity_events(
    heel: NDArray[np.float64],
    toe: NDArray[np.float64],
    unit: NDArray[np.float64],
    rate: float,
    smooth_hz: float | None,
    period: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """O'Connor et al. (2007) foot-velocity algorithm for one foot: (strikes, toe-offs) in frames.

    The foot centre is the midpoint of heel and toe; its vertical velocity has
    a trough at foot strike (the heel has stopped, the forefoot still falls)
    and a peak at toe-off (the foot leaves the ground).  Each stride's swing is
    anchored at the peak of the foot centre's forward velocity (mid-swing):
    the strike is the vertical-velocity minimum within 40 % of a stride after
    it, the toe-off the maximum within 40 % of a stride before it.
    """
    centre = _smooth(0.5 * (heel + toe).T, smooth_hz, rate)  # (3, n)
    vz = np.gradient(centre[2])
    vf = np.gradient(unit @ centre)
    distance = 0.6 * period if np.isfinite(period) else 0.5 * rate
    mid, _ = find_peaks(vf, distance=max(1.0, distance), height=0.5 * (vf.min() + vf.max()))
    window = int(round(0.4 * (period if np.isfinite(period) else rate)))
    troughs, _ = find_peaks(-vz)
    crests, _ = find_peaks(vz)
    strikes, offs = [], []
    for m in mid:
        # strike: the first trough after the terminal-swing crest that follows mid-swing (late swing
        # has an earlier trough, the foot's descent, before the foot's last lift and landing)
        crest = crests[(crests > m) & (crests <= m + window)]
        start = crest[0] if crest.size else m
        after = troughs[(troughs > start) & (troughs <= m + window)]
        if after.size:
            strikes.append(int(after[0]))
        # toe-off: the largest crest of the vertical velocity before mid-swing
        before = crests[(crests >= m - window) & (crests < m)]
        if before.size:
            offs.append(int(before[np.argmax(vz[before])]))
    hs = _refine(-vz, np.unique(np.array(strikes, dtype=np.intp)))
    to = _refine(vz, np.unique(np.array(offs, dtype=np.intp)))
    return hs, to


def _highpass_events(
    heel: NDArray[np.float64],
    toe: NDArray[np.float64] | None,
    unit: NDArray[np.float64],
    rate: float,
    smooth_hz: float | None,
    period: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """Desailly et al. (2009) high-pass algorithm for one foot: (strikes, toe-offs) in frames.

    The heel's and toe's positions along the direction of progression are
    high-pass filtered (zero-phase 4th-order Butterworth, cut-off at half the
    stride frequency, so that the walking's progression goes and the stride
    oscillation stays); strikes are the maxima of the filtered heel, toe-offs
    the minima of the filtered toe.  The linear trend is removed first so the
    filter's ends do not ring.
    """
    stride_hz = rate / period if np.isfinite(period) and period > 0 else 1.0
    cut = 0.5 * stride_hz
    if not 0 < cut < rate / 2:
        raise ValueError(f"cannot high-pass at {cut:.3g} Hz with fs={rate}")
    sos = butter(4, cut, btype="highpass", fs=rate, output="sos")
    rows = [heel @ unit] + ([toe @ unit] if toe is not None else [])
    sig = np.stack(rows)
    t = np.arange(sig.shape[1])
    coef = np.polynomial.polynomial.polyfit(t, sig.T, 1)  # (2, rows)
    sig = sig - (coef[0][:, None] + coef[1][:, None] * t)
    sig = sosfiltfilt(sos, sig, axis=-1, padlen=min(3 * (2 * sos.shape[0] + 1), sig.shape[1] - 1))
    sig = _smooth(sig, smooth_hz, rate)
    distance = 0.6 * period if np.isfinite(period) else 0.5 * rate
    hs = _extrema(sig[0], distance, "max")
    to = _extrema(sig[1], distance, "min") if toe is not None else None
    return hs, to


@dataclass(frozen=True)
class Pass:
    """One straight pass of an overground walk: frames ``start`` to ``stop`` (exclusive), its direction.

    Attributes
    ----------
    start, stop : int
        Frame range (Python slice) of the pass.
    direction : ndarray (3,)
        Horizontal unit walking direction during the pass.
    """

    start: int
    stop: int
    direction: NDArray[np.float64]


def straight_passes(
    pelvis: ArrayLike,
    fs: float,
    *,
    max_turn_deg_s: float = 30.0,
    min_pass_s: float = 2.0,
    smooth_hz: float = 0.5,
) -> list[Pass]:
    """Split an overground walk into straight passes by the pelvis' horizontal heading; drop the turns.

    The pelvis' horizontal velocity is low-passed at ``smooth_hz`` (0.5 Hz:
    below the step frequency, so the side-to-side sway of each step goes) and
    its heading angle followed over time.  A frame belongs to a straight pass
    while the pelvis moves (speed above a fifth of the trial's 90th
    percentile) and turns slower than ``max_turn_deg_s``; a pass is a run of
    such frames at least ``min_pass_s`` long, its direction the mean heading.
    A treadmill walk (the pelvis stays) has no pass.

    Parameters
    ----------
    pelvis : array_like (n_frames, 3)
        A pelvis point, Z up.
    fs : float
        Sampling rate (Hz).
    max_turn_deg_s : float
        Largest turning rate (deg/s) inside a pass; a 180-deg turn at the end
        of a walkway takes 1.5-3 s, 60-120 deg/s.
    min_pass_s : float
        Shortest pass kept (two strides at slow walking).
    smooth_hz : float
        Low-pass cut-off of the pelvis' velocity (Hz).

    Returns
    -------
    list of Pass

    Examples
    --------
    Ten metres towards +X, a half circle, ten metres back:

    >>> fs = 100.0
    >>> leg = np.linspace(0, 10, 800)
    >>> arc = np.linspace(-np.pi / 2, np.pi / 2, 300)
    >>> x = np.concatenate([leg, 10 + 0.5 * np.cos(arc), leg[::-1]])
    >>> y = np.concatenate([0 * leg, 0.5 + 0.5 * np.sin(arc), 1 + 0 * leg])
    >>> passes = straight_passes(np.column_stack([x, y, 1 + 0 * x]), fs)
    >>> [(p.direction.round(2) + 0.0).tolist() for p in passes]
    [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]
    """
    rate = _rate(fs)
    p = _as_track(pelvis, "pelvis")
    if p.ndim != 2:
        raise ValueError(f"pelvis must have shape (n_frames, 3), got {p.shape}")
    turn = real_number(max_turn_deg_s, "max_turn_deg_s")
    shortest = real_number(min_pass_s, "min_pass_s")
    if not turn > 0:
        raise ValueError(f"max_turn_deg_s must be positive (deg/s), got {max_turn_deg_s!r}")
    if not shortest > 0:
        raise ValueError(f"min_pass_s must be positive (s), got {min_pass_s!r}")
    _check_smooth(smooth_hz, rate)
    if p.shape[0] < 8:
        raise ValueError(f"need at least 8 frames to find passes, got {p.shape[0]}")
    v = _smooth(np.gradient(p[:, :2], axis=0).T * rate, smooth_hz, rate)  # (2, n)
    speed = np.hypot(v[0], v[1])
    top = float(np.percentile(speed, 90))
    if not top > 0:
        return []
    moving = speed > 0.2 * top
    heading = np.unwrap(np.arctan2(v[1], v[0]))
    rate_deg = np.abs(np.gradient(heading)) * rate * 180.0 / np.pi
    straight = moving & (rate_deg < turn)
    edges = np.diff(np.concatenate([[0], straight.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    out = []
    for a, b in zip(starts, stops):
        if (b - a) / rate < shortest:
            continue
        u = v[:, a:b] / speed[a:b]
        mean = u.mean(axis=1)
        travel = p[b - 1, :2] - p[a, :2]
        # a pass walks somewhere: its net travel is most of its path (a slow pirouette is not a pass)
        if float(np.linalg.norm(travel)) < 0.5 * float(speed[a:b].sum() / rate):
            continue
        unit = np.array([mean[0], mean[1], 0.0]) / float(np.linalg.norm(mean))
        out.append(Pass(int(a), int(b), unit))
    return out


def _refuse_several_passes(pelvis: NDArray[np.float64], feet: list[NDArray[np.float64]], rate: float) -> None:
    """Raise if an overground walk has several straight passes (no one direction of progression fits).

    Only a pelvis whose smoothed horizontal path is longer than twice the
    feet's swing about it is looked at (a treadmill walk's pelvis drifts
    a few cm), so treadmill trials cost one filter.
    """
    if pelvis.shape[0] <= 16:
        return
    rel = np.stack([f - pelvis for f in feet])[..., :2]
    swing = 4.0 * float(np.sqrt(np.max(np.var(rel, axis=1))))
    smooth = _smooth(pelvis[:, :2].T, 0.5, rate)
    path = float(np.linalg.norm(np.diff(smooth, axis=1), axis=0).sum())
    if not path > 2.0 * swing:
        return
    passes = straight_passes(pelvis, rate)
    if len(passes) > 1:
        raise ValueError(
            f"this walk has {len(passes)} straight passes in different directions (out-and-back or turns), "
            "so no one direction of progression fits; use gait_events_by_pass(...) for events per pass, "
            "or cut the trial and pass direction="
        )


def gait_events(
    pelvis: ArrayLike,
    fs: float,
    *,
    left_heel: ArrayLike | None = None,
    left_toe: ArrayLike | None = None,
    right_heel: ArrayLike | None = None,
    right_toe: ArrayLike | None = None,
    direction: ArrayLike | None = None,
    method: str = DEFAULT_METHOD,
    smooth_hz: float | None = 6.0,
    check: bool = True,
) -> GaitEvents:
    """Heel strikes and toe-offs of each foot, overground or on a treadmill, by one of three marker methods.

    Parameters
    ----------
    pelvis : array_like, shape (n_frames, 3)
        A pelvis point, e.g. the mean of LASI, RASI, LPSI, RPSI (or the
        sacrum), laboratory coordinates with Z up; any length unit.
    fs : float
        Sampling rate (Hz).
    left_heel, left_toe, right_heel, right_toe : array_like, shape (n_frames, 3), optional
        Heel and toe (e.g. second metatarsal head) markers.  A foot's strikes
        need its heel, its toe-offs its toe; give at least one heel.
        ``method="velocity"`` needs heel and toe of every foot given.
    direction : array_like, shape (3,), optional
        Direction of progression (its horizontal part); default
        :func:`walking_direction` of the pelvis and all the given foot markers.
        A walk of several straight passes (out-and-back) is refused here:
        use :func:`gait_events_by_pass`.
    method : {"velocity", "highpass", "zeni"}
        ``"zeni"``: Zeni et al. (2008), extrema of the heel's and toe's lead
        over the pelvis.
        ``"velocity"``: O'Connor et al. (2007), extrema of the foot centre's
        vertical velocity.  ``"highpass"``: Desailly et al. (2009), extrema of
        the high-passed heel and toe positions.  The default is the most
        accurate in the table of ``docs/gait_events.md``.  ``"zeni"`` and
        ``"highpass"`` warn :class:`SlowGaitWarning` on slow gait.
    smooth_hz : float or None
        Zero-phase 4th-order Butterworth low-pass cut-off applied to the
        signals before finding extrema (None: none).
    check : bool
        Run :func:`check_gait_events` (and refuse the toe-offs' own
        non-walking signs) before returning.

    Returns
    -------
    GaitEvents

    Raises
    ------
    ImplausibleEventsError
        (a ValueError) with ``check=True``, naming what is not walking-like.
    ValueError
        Bad shapes, NaNs, a zero or vertical ``direction``, an ambiguous
        direction (then pass ``direction=``), an unknown method, or several
        passes.

    Warns
    -----
    SlowGaitWarning
        ``method="zeni"`` or ``"highpass"`` on gait slower than 0.6 leg
        lengths per second (about 0.55 m/s for a 0.9 m pelvis height).

    Examples
    --------
    >>> from mocapfda.simulate.walking import simulate_walking
    >>> walk = simulate_walking(duration_s=6.0, fs=100.0, direction="-y", seed=1)
    >>> ev = gait_events(walk.pelvis, walk.fs, **walk.feet)
    >>> ev.direction.round(2) + 0.0
    array([ 0., -1.,  0.])
    >>> err = ev.strikes["right"][:, None] - walk.strikes["right"][None, :] * walk.fs
    >>> bool(np.abs(err).min(axis=1).max() < 5)  # frames (50 ms)
    True
    """
    rate = _rate(fs)
    _check_smooth(smooth_hz, rate)
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(repr(m) for m in METHODS)}, got {method!r}")
    p = _as_track(pelvis, "pelvis")
    if p.ndim != 2:
        raise ValueError(f"pelvis must have shape (n_frames, 3), got {p.shape}")
    given = {
        name: _as_track(x, name)
        for name, x in (
            ("left_heel", left_heel),
            ("left_toe", left_toe),
            ("right_heel", right_heel),
            ("right_toe", right_toe),
        )
        if x is not None
    }
    for name, x in given.items():
        if x.shape != p.shape:
            raise ValueError(f"{name} has shape {x.shape} but pelvis has {p.shape}; they must match")
    if not any(name.endswith("heel") for name in given):
        raise ValueError("gait_events needs at least one heel marker (left_heel= or right_heel=)")
    if p.shape[0] < 8:
        raise ValueError(f"need at least 8 frames to find gait events, got {p.shape[0]}")
    for side in _SIDES:
        if f"{side}_toe" in given and f"{side}_heel" not in given:
            raise ValueError(f"{side}_toe given without {side}_heel; toe-offs are cut into strides by strikes")
        if method == "velocity" and f"{side}_heel" in given and f"{side}_toe" not in given:
            raise ValueError(
                f"method='velocity' needs {side}_toe as well as {side}_heel (the foot centre is their midpoint); "
                "pass it, or use method='highpass' or 'zeni' for strikes from the heel alone"
            )
    if direction is None:
        _refuse_several_passes(p, list(given.values()), rate)
        found = _infer_direction(p, list(given.values()))
        unit, source = found.unit, found.source
    else:
        unit, source = _given_direction(direction), "given"
    names = list(given)
    signals = _smooth(np.stack([(given[n] - p) @ unit for n in names]), smooth_hz, rate)
    sig = dict(zip(names, signals))
    strikes: dict[str, NDArray[np.float64]] = {}
    toe_offs: dict[str, NDArray[np.float64]] = {}
    periodicity: dict[str, float] = {}
    for side in _SIDES:
        heel = sig.get(f"{side}_heel")
        toe = sig.get(f"{side}_toe")
        if heel is None:
            continue
        distance, period, periodicity[side] = _stride_frames(heel, rate, None)
        if method == "zeni":
            strikes[side] = _extrema(heel, distance, "max")
            if toe is not None:
                toe_offs[side] = _extrema(toe, distance, "min")
        elif method == "velocity":
            strikes[side], toe_offs[side] = _velocity_events(
                given[f"{side}_heel"], given[f"{side}_toe"], unit, rate, smooth_hz, period
            )
        else:
            hs, to = _highpass_events(given[f"{side}_heel"], given.get(f"{side}_toe"), unit, rate, smooth_hz, period)
            strikes[side] = hs
            if to is not None:
                toe_offs[side] = to
    events = GaitEvents(strikes, toe_offs, rate, unit, source, periodicity)
    if check:
        failed: list[str] = []
        if "left_heel" in sig and "right_heel" in sig:
            r = float(np.corrcoef(sig["left_heel"], sig["right_heel"])[0, 1])
            if r > -0.3:
                failed.append(
                    f"the left and right heels do not swing in antiphase (correlation {r:+.2f} of their lead "
                    "over the pelvis; walking gives about -0.9)"
                )
        _raise_if(failed, "the gait events")
        check_gait_events(events)
    # warned once the events are walking (a jump is refused above, not warned about)
    if method in ("zeni", "highpass"):
        heels = [given[f"{s}_heel"] for s in _SIDES if f"{s}_heel" in given]
        slow = _speed_per_leg(p, heels, unit, rate)
        if np.isfinite(slow) and 0 < slow < SLOW_GAIT_PER_S:
            warnings.warn(
                f"slow gait ({slow:.2f} leg lengths per second, below {SLOW_GAIT_PER_S}): method={method!r} "
                "finds heel strikes where the heel is furthest in front, which on slow gait comes well before "
                "it lands (Zeni's rule: 68-110 ms early at 0.42 m/s); method='velocity' does not use the "
                "heel's position (docs/gait_events.md)",
                SlowGaitWarning,
                stacklevel=2,
            )
    return events


def gait_events_by_pass(
    pelvis: ArrayLike,
    fs: float,
    *,
    left_heel: ArrayLike | None = None,
    left_toe: ArrayLike | None = None,
    right_heel: ArrayLike | None = None,
    right_toe: ArrayLike | None = None,
    method: str = DEFAULT_METHOD,
    smooth_hz: float | None = 6.0,
    check: bool = True,
    max_turn_deg_s: float = 30.0,
    min_pass_s: float = 2.0,
) -> list[tuple[Pass, GaitEvents]]:
    """Gait events of each straight pass of an overground walk (out-and-back, turns dropped).

    :func:`straight_passes` splits the trial; :func:`gait_events` runs on
    each pass with that pass's direction.  Event frames count from the start
    of the whole trial.  Events within 10 % of a stride of a pass's ends are
    kept only if the method finds them inside the pass (a turn's steps are
    not walking straight, so they are not reported).

    Parameters
    ----------
    pelvis, fs, left_heel, left_toe, right_heel, right_toe, method, smooth_hz, check
        As in :func:`gait_events`.
    max_turn_deg_s, min_pass_s
        As in :func:`straight_passes`.

    Returns
    -------
    list of (Pass, GaitEvents)

    Raises
    ------
    ValueError
        No straight pass (a treadmill trial: use :func:`gait_events`).

    Examples
    --------
    >>> from mocapfda.simulate.walking import simulate_out_and_back
    >>> walk = simulate_out_and_back(pass_s=7.0, seed=2)
    >>> found = gait_events_by_pass(walk.pelvis, walk.fs, **walk.feet)
    >>> [(p.direction.round(1) + 0.0).tolist() for p, _ in found]
    [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]
    """
    rate = _rate(fs)
    p = _as_track(pelvis, "pelvis")
    passes = straight_passes(p, rate, max_turn_deg_s=max_turn_deg_s, min_pass_s=min_pass_s)
    if not passes:
        raise ValueError(
            "no straight pass found: the pelvis does not travel (treadmill?) or keeps turning; "
            "use gait_events(...) for a treadmill trial"
        )
    feet = {"left_heel": left_heel, "left_toe": left_toe, "right_heel": right_heel, "right_toe": right_toe}
    out = []
    for ps in passes:
        part = {k: _as_track(v, k)[ps.start : ps.stop] for k, v in feet.items() if v is not None}
        ev = gait_events(
            p[ps.start : ps.stop], rate, direction=ps.direction, method=method, smooth_hz=smooth_hz, check=check, **part
        )
        shifted = GaitEvents(
            {k: v + ps.start for k, v in ev.strikes.items()},
            {k: v + ps.start for k, v in ev.toe_offs.items()},
            rate,
            ev.direction,
            "pass heading",
            ev.periodicity,
        )
        out.append((ps, shifted))
    return out
