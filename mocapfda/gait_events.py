"""Heel-contact (initial contact) detection from marker trajectories.

The rule is the coordinate-based one of Zeni, Richards and Higginson (Gait &
Posture 27, 2008): at initial contact the heel is furthest in front of the
pelvis, so heel contacts are the maxima of

    s(t) = (heel(t) - pelvis(t)) . d

where ``d`` is the horizontal direction of progression (estimated from the
pelvis' mean velocity unless given).  Compared with heel-height or heel-
velocity rules it needs no floor level or threshold, and its peaks are large
(half a step length) next to marker noise.  On this package's gait simulation
it lands within about 0.02 stride of the model's known contacts (see
``tests/test_gait_events.py``).

Robustness to noise: the signal is low-pass filtered (zero-phase Butterworth,
``smooth_hz``) before peak picking, peaks must be at least 60 % of the dominant
stride period apart (estimated from the autocorrelation of ``s`` unless
``min_stride_s`` is given) and lie in the upper half of the signal's range,
and each peak is refined to sub-frame precision by a
parabola through the three samples around it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.signal import butter, find_peaks, sosfiltfilt

__all__ = ["heel_contacts", "heel_contacts_batch", "progression_signal"]


def _as_track(x: ArrayLike, name: str) -> NDArray[np.float64]:
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a numeric array of shape (n_frames, 3)") from None
    if a.ndim < 2 or a.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (n_frames, 3) (laboratory X, Y, Z per frame), got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains NaN or inf; fill marker gaps (e.g. interpolate) before detecting contacts")
    return a


def progression_signal(heel: ArrayLike, pelvis: ArrayLike, direction: ArrayLike | None = None) -> NDArray[np.float64]:
    """Heel position in front of the pelvis along the direction of progression (metres).

    Parameters
    ----------
    heel, pelvis : array_like, shape (..., n_frames, 3)
        Heel marker and a pelvis point (e.g. the mean of the ASIS and sacrum
        markers) in laboratory coordinates; leading axes are trials.
    direction : array_like, shape (3,), optional
        Direction of progression; default, per trial, the horizontal (X-Y)
        part of the pelvis' displacement from the first to the last frame.

    Returns
    -------
    ndarray, shape (..., n_frames)

    Examples
    --------
    >>> t = np.linspace(0, 2, 5)[:, None]
    >>> pelvis = np.hstack([1.2 * t, 0 * t, 0 * t + 1])
    >>> heel = pelvis + [0.3, 0.0, -0.9]
    >>> progression_signal(heel, pelvis).round(6)
    array([0.3, 0.3, 0.3, 0.3, 0.3])
    """
    h = _as_track(heel, "heel")
    p = _as_track(pelvis, "pelvis")
    if h.shape != p.shape:
        raise ValueError(
            f"heel and pelvis must have the same shape (same number of frames), got {h.shape} and {p.shape}"
        )
    if direction is None:
        d = p[..., -1, :] - p[..., 0, :]
        d[..., 2] = 0.0
    else:
        d = np.asarray(direction, dtype=np.float64).reshape(-1)
        if d.shape != (3,):
            raise ValueError(f"direction must be a 3-vector, got shape {d.shape}")
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    if not np.all(norm > 0):
        raise ValueError(
            "cannot tell the direction of progression: the pelvis does not move horizontally; "
            "pass direction=[1, 0, 0] (or the walkway direction) explicitly"
        )
    unit = d / norm
    return np.einsum("...fi,...i->...f", h - p, unit)


def _dominant_periods(signals: NDArray[np.float64], min_lag: int) -> NDArray[np.float64]:
    """Per row, the lag (frames) of the highest autocorrelation peak beyond ``min_lag`` (NaN if none)."""
    x = signals - signals.mean(axis=-1, keepdims=True)
    n = x.shape[-1]
    spec = np.fft.rfft(x, 2 * n, axis=-1)
    ac = np.fft.irfft(spec * np.conj(spec), axis=-1)[:, : 2 * n // 3]
    out = np.full(x.shape[0], np.nan)
    for k, row in enumerate(ac):  # per trial: 1-D peak search on the autocorrelation
        if row[0] <= 0:
            continue
        peaks, _ = find_peaks(row)
        peaks = peaks[peaks >= min_lag]
        if peaks.size:
            out[k] = peaks[np.argmax(row[peaks])]
    return out


def heel_contacts(
    heel: ArrayLike,
    pelvis: ArrayLike,
    fs: float,
    *,
    direction: ArrayLike | None = None,
    smooth_hz: float | None = 6.0,
    min_stride_s: float | None = None,
) -> NDArray[np.float64]:
    """Initial-contact frames of one foot, as fractional frame indices.

    Parameters
    ----------
    heel, pelvis : array_like, shape (n_frames, 3)
        Heel marker of the foot of interest and a pelvis point, metres.
    fs : float
        Sampling rate (Hz).
    direction : array_like, shape (3,), optional
        Direction of progression (see :func:`progression_signal`).
    smooth_hz : float or None
        Cut-off of the zero-phase 4th-order Butterworth low-pass applied first
        (None: no filtering).  Walking kinematics live below ~6 Hz.
    min_stride_s : float, optional
        Shortest plausible stride (s); default 60 % of the dominant period of
        the signal (autocorrelation), or 0.5 s if no period is found.

    Returns
    -------
    ndarray of float
        Increasing frame indices (``index / fs`` is the time in seconds) of the
        detected contacts; contacts closer than one frame to either end of the
        recording cannot be seen as maxima and are not returned.

    Raises
    ------
    ValueError
        Bad shapes, NaNs, non-positive ``fs``, or a stationary pelvis without
        ``direction``.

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
        heel, pelvis, fs, direction=direction, smooth_hz=smooth_hz, min_stride_s=min_stride_s
    )[0]


def _check_single(x: ArrayLike, name: str) -> None:
    if _as_track(x, name).ndim != 2:
        raise ValueError(
            f"{name} must have shape (n_frames, 3), got {np.shape(x)}; use heel_contacts_batch for several trials"
        )


@lru_cache(maxsize=16)
def _lowpass(cutoff_hz: float, rate: float) -> NDArray[np.float64]:
    return butter(4, cutoff_hz, fs=rate, output="sos")


def heel_contacts_batch(
    heel: ArrayLike,
    pelvis: ArrayLike,
    fs: float,
    *,
    direction: ArrayLike | None = None,
    smooth_hz: float | None = 6.0,
    min_stride_s: float | None = None,
) -> list[NDArray[np.float64]]:
    """:func:`heel_contacts` for many trials of the same length at once.

    Parameters
    ----------
    heel, pelvis : array_like, shape (n_trials, n_frames, 3) or (n_frames, 3)
    fs, direction, smooth_hz, min_stride_s
        As in :func:`heel_contacts`; the filtering and period estimate are
        vectorised over trials, only the peak picking loops.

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
    try:
        rate = float(fs)
    except (TypeError, ValueError):
        raise TypeError(f"fs must be a number (Hz), got {fs!r}") from None
    if not (np.isfinite(rate) and rate > 0):
        raise ValueError(f"fs must be a positive sampling rate in Hz, got {fs!r}")
    s = progression_signal(heel, pelvis, direction)
    s = s.reshape(-1, s.shape[-1])
    n = s.shape[-1]
    if n < 3:
        raise ValueError(f"need at least 3 frames to find contacts, got {n}")
    if smooth_hz is not None:
        if not (0 < smooth_hz < rate / 2):
            raise ValueError(f"smooth_hz must be in (0, fs/2) = (0, {rate / 2}), got {smooth_hz!r}")
        sos = _lowpass(float(smooth_hz), rate)
        # filtfilt pads by reflection; short recordings get a shorter pad
        s = sosfiltfilt(sos, s, axis=-1, padlen=min(3 * (2 * sos.shape[0] + 1), n - 1))
    if min_stride_s is None:
        periods = _dominant_periods(s, min_lag=max(2, int(0.3 * rate)))
        distances = np.where(np.isnan(periods), 0.5 * rate, 0.6 * periods)
    else:
        if not min_stride_s > 0:
            raise ValueError(f"min_stride_s must be positive (seconds), got {min_stride_s!r}")
        distances = np.full(s.shape[0], min_stride_s * rate)
    # a height threshold (upper half of the range) rather than a prominence:
    # prominence is measured against the recording's ends, so it would reject
    # a genuine contact a few frames before the last sample
    heights = 0.5 * (s.min(axis=-1) + s.max(axis=-1))
    out = []
    for row, distance, height in zip(s, distances, heights):  # per trial: 1-D peak search
        peaks, _ = find_peaks(row, distance=max(1.0, float(distance)), height=height)
        peaks = peaks[(peaks > 0) & (peaks < n - 1)]
        # parabola through (k-1, k, k+1): vertex offset in (-1/2, 1/2) frames
        y0, y1, y2 = row[peaks - 1], row[peaks], row[peaks + 1]
        denom = y0 - 2.0 * y1 + y2
        with np.errstate(divide="ignore", invalid="ignore"):
            offset = np.where(denom < 0, 0.5 * (y0 - y2) / denom, 0.0)
        out.append(peaks + np.clip(offset, -0.5, 0.5))
    return out
