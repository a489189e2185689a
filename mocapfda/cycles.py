"""Cycle events, linear and dynamic-time-warping time normalisation, mean cycle.

A recording of a repeated movement (robot-arm flexion, gait strides) is cut at
*events*, e.g. the maxima of a marker's vertical position, and each cycle
``[events[i], events[i + 1]]`` is resampled to a common percentage-of-cycle time
base so that cycles can be averaged and fitted as curves.

Event positions are *float* sample indices (sub-sample precision); they are
converted to times by dividing by the sampling rate.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal as sps

from mocapfda._validate import real_array

__all__ = [
    "DTWResult",
    "ImplausibleEventsError",
    "dtw_normalise",
    "find_cycle_events",
    "mean_cycle",
    "time_normalise",
]


class ImplausibleEventsError(ValueError):
    """Events (or cycles) were found, but do not look like the repeated movement asked for.

    Raised instead of returning them, e.g. for a recording that is not
    walking, or a signal with no clear period; the message names the check
    that failed.  A ``ValueError``, so existing ``except ValueError`` still works.
    """


# ---------------------------------------------------------------- events


def _positive(value: object, name: str) -> float:
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a positive number, got {value!r}") from None
    if not out > 0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return out


def _dominant_period(x: NDArray[np.float64]) -> float:
    """Dominant period in samples from the autocorrelation of a detrended signal.

    The period is the lag of the first positive autocorrelation peak after
    the first zero crossing that reaches a tenth of the highest one there.
    Not simply the highest: when the speed varies, the cycles drift out of
    step and the one-cycle peak can come out far lower than a two- or
    three-cycle peak (a fifth of it on the robot-arm programme at 40 % speed
    variation), and a doubled period would then set a minimum peak distance
    that merges the fast cycles.  For a steady recording the first peak is
    also the highest, so nothing changes there; the tenth only keeps
    wiggles of a noisy autocorrelation from counting as the period.
    """
    n = x.shape[0]
    y = sps.detrend(x)
    if not np.abs(y).max() > 1e-12 * max(1.0, np.abs(x).max()):
        raise ValueError(
            "find_cycle_events: could not estimate the cycle period: the signal is constant (or linear); "
            "pick a coordinate that moves with the cycle"
        )
    nfft = 1 << int(np.ceil(np.log2(2 * n)))  # zero padding: linear, not circular, correlation
    spec = np.fft.rfft(y, nfft)
    acf = np.fft.irfft(spec * np.conj(spec), nfft)[: n // 2 + 1]
    below = np.flatnonzero(acf <= 0.0)
    if acf[0] <= 0 or below.size == 0:
        raise ValueError(
            "find_cycle_events: could not estimate the cycle period (the autocorrelation never drops "
            "below zero within half the recording: the signal is constant, too short for two cycles, or "
            "not periodic); pass min_period_s and smooth_hz explicitly"
        )
    first_zero = below[0]
    tail = acf[first_zero:]
    peaks, _ = sps.find_peaks(tail)
    peaks = peaks[tail[peaks] > 0.0]  # a real period shows as an interior peak with positive value
    if peaks.size == 0:
        raise ValueError(
            "find_cycle_events: the recording seems to hold fewer than two cycles (no autocorrelation "
            "peak within half its length); pass min_period_s and smooth_hz explicitly"
        )
    lag = first_zero + int(peaks[np.argmax(tail[peaks] >= 0.1 * tail[peaks].max())])
    # Parabolic refinement of the peak lag.
    y0, y1, y2 = acf[lag - 1], acf[lag], acf[lag + 1]
    den = y0 - 2 * y1 + y2
    return float(lag + (0.5 * (y0 - y2) / den if den < 0 else 0.0))


def _parabolic_peaks(y: NDArray[np.float64], idx: NDArray[np.intp]) -> NDArray[np.float64]:
    """Sub-sample positions of local maxima: vertex of the parabola through 3 samples."""
    inner = (idx > 0) & (idx < y.shape[0] - 1)
    pos = idx.astype(np.float64)
    i = idx[inner]
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    den = y0 - 2.0 * y1 + y2
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = np.where(den < 0, 0.5 * (y0 - y2) / den, 0.0)
    pos[inner] += np.clip(delta, -0.5, 0.5)
    return pos


def find_cycle_events(
    signal: ArrayLike,
    fs: float,
    *,
    kind: Literal["max", "min"] = "max",
    min_period_s: float | None = None,
    prominence: float | None = None,
    smooth_hz: float | None = None,
    refine: bool = True,
    check: bool = True,
) -> NDArray[np.float64] | NDArray[np.intp]:
    """Cycle events: the maxima (or minima) of a signal, one per cycle.

    Rule
    ----
    1. If ``min_period_s`` or ``smooth_hz`` is not given, estimate the dominant
       period ``T`` from the autocorrelation of the linearly detrended signal.
    2. Low-pass the signal with a zero-phase (forward-backward) 4th-order
       Butterworth filter with cut-off ``smooth_hz`` (default ``4 / T``: the
       fundamental and three harmonics survive, measurement noise does not).
       Zero phase means the events are not delayed.  ``smooth_hz=np.inf``
       disables filtering; a cut-off at or above 0.9 x Nyquist is skipped.
    3. Keep the local maxima of the filtered signal (of its negative for
       ``kind="min"``) that are at least ``min_period_s`` apart (default
       ``T / 2``, so a speed change of up to a factor two is tolerated) and have
       at least ``prominence`` (default a quarter of the filtered signal's 2-98 %
       range), using :func:`scipy.signal.find_peaks`.  Small noise bumps fail the
       prominence test and twin peaks of one cycle the distance test.
    4. With ``refine=True`` move each event to the vertex of the parabola through
       the three filtered samples around it (sub-sample precision).
    5. With ``check=True`` refuse a signal with no clear period
       (:class:`ImplausibleEventsError`): an estimated period shorter than
       ``MIN_PERIOD_SAMPLES`` (8) samples, or cycles whose depths (mean of the
       two bounding peaks minus the lowest value between them, on the
       filtered signal) vary with a coefficient of variation above
       ``MAX_DEPTH_CV`` (0.15) *and* a detrended filtered signal that does
       not repeat one median cycle later (autocorrelation below
       ``MIN_REPEAT``, 0.4).  Measured: white or low-passed noise (cut-offs
       1-40 Hz at 200 Hz) gives depth CVs 0.19-0.34 with autocorrelations
       -0.18-0.21 (white noise: a "period" of 3 samples and hundreds of
       events); a repeated movement gives depth CVs of a few per cent even
       when its speed varies (0.004 on the robot arm at 50 and 90 % speed
       variation, whose autocorrelations are only 0.04 and 0.30), foot
       markers of the real treadmill walk at most 0.04, and its pelvis
       markers, whose alternate steps differ, up to 0.21 but with
       autocorrelations of at least 0.57.  The interval between events is
       *not* checked: a movement whose speed varies has irregular intervals
       (coefficient of variation 0.77 on the robot arm at 90 % speed
       variation).

    Parameters
    ----------
    signal : array_like, shape (n_frames,)
        E.g. the vertical coordinate of a marker.  Must be finite (fill gaps first).
    fs : float
        Sampling rate in Hz.
    kind : {"max", "min"}
        Events at maxima or minima.
    min_period_s : float, optional
        Shortest plausible cycle in seconds.
    prominence : float, optional
        Minimum peak prominence in the signal's units.
    smooth_hz : float, optional
        Low-pass cut-off in Hz (``np.inf`` for none).
    refine : bool
        Return float sub-sample positions (default) or integer sample indices.
    check : bool
        Refuse signals without a clear period (step 5).

    Returns
    -------
    ndarray
        Event positions in samples (float with ``refine=True``, else int), increasing.
        Fewer than two events is possible (e.g. a short recording); the
        normalisation functions then raise.

    Raises
    ------
    ImplausibleEventsError
        (a ValueError) with ``check=True``, when the signal has no clear period.
    ValueError
        Bad input, or a period that cannot be estimated.

    Examples
    --------
    >>> import numpy as np
    >>> fs = 100.0
    >>> t = np.arange(0, 10, 1 / fs)
    >>> z = np.cos(2 * np.pi * 0.5 * t)          # maxima every 2 s, at samples 0, 200, ...
    >>> find_cycle_events(z, fs).round(3)         # the maximum at sample 0 is an endpoint, not a peak
    array([200., 400., 600., 800.])
    """
    x = real_array(signal, "signal", what="a 1-D numeric array")
    if x.ndim != 1:
        raise ValueError(
            f"signal must be a 1-D numeric array (one value per frame), got shape {np.shape(signal)}; "
            "pass a single coordinate, e.g. markers[:, 2]"
        )
    if not np.isfinite(x).all():
        raise ValueError(
            "signal contains NaN or inf; fill the gaps first (e.g. linear interpolation over the missing frames)"
        )
    if x.shape[0] < 8:
        raise ValueError(f"signal is too short ({x.shape[0]} frames) to find cycles in")
    fs = _positive(fs, "fs")
    if kind not in ("max", "min"):
        raise ValueError(f"kind must be 'max' or 'min', got {kind!r}")
    y = x if kind == "max" else -x

    # the dominant period (samples) is only needed for the defaults it sets
    period = _dominant_period(y) if (min_period_s is None or smooth_hz is None) else np.nan
    cutoff = _positive(smooth_hz, "smooth_hz") if smooth_hz is not None else 4.0 * fs / period
    distance = _positive(min_period_s, "min_period_s") * fs if min_period_s is not None else 0.5 * period
    nyquist = 0.5 * fs
    if np.isfinite(cutoff) and cutoff < 0.9 * nyquist:
        sos = sps.butter(4, cutoff / nyquist, output="sos")
        # scipy's default edge padding, shortened for very short signals
        y = sps.sosfiltfilt(sos, y, padlen=min(3 * (2 * sos.shape[0] + 1), y.shape[0] - 1))

    if prominence is None:
        lo, hi = np.percentile(y, [2.0, 98.0])
        prominence = 0.25 * (hi - lo)
    else:
        prominence = _positive(prominence, "prominence")
    peaks, _ = sps.find_peaks(y, distance=max(1.0, distance), prominence=prominence)
    if check:
        _check_cycles(y, peaks, period)
    return _parabolic_peaks(y, peaks) if refine else peaks


#: A cycle resolved by fewer samples than this is noise (or sampled far too slowly).
MIN_PERIOD_SAMPLES = 8
#: Coefficient of variation of cycle depths above this ...
MAX_DEPTH_CV = 0.15
#: ... together with an autocorrelation below this at the median cycle: no clear period (see find_cycle_events).
MIN_REPEAT = 0.4


def _check_cycles(y: NDArray[np.float64], peaks: NDArray[np.intp], period: float) -> None:
    """Raise ImplausibleEventsError when the peaks of ``y`` do not delimit similar cycles."""
    if np.isfinite(period) and period < MIN_PERIOD_SAMPLES:
        raise ImplausibleEventsError(
            f"find_cycle_events: no clear period: the dominant period is {period:.1f} samples (fewer than "
            f"{MIN_PERIOD_SAMPLES}), which is noise rather than a repeated movement; check the signal "
            "(a coordinate that moves with the cycle), or pass check=False to get the raw peaks"
        )
    if peaks.size < 3:
        return
    lows = np.minimum.reduceat(y, peaks)[:-1]  # lowest value in [peaks[i], peaks[i+1])
    depth = 0.5 * (y[peaks[:-1]] + y[peaks[1:]]) - lows
    cv = float(depth.std() / depth.mean()) if depth.mean() > 0 else np.inf
    if cv <= MAX_DEPTH_CV:
        return
    # uneven depths alone are not enough (alternate steps of a pelvis marker differ by ~20 %):
    # the signal must also fail to repeat itself one cycle later
    z = sps.detrend(y)
    lag = max(1, int(round(float(np.median(np.diff(peaks))))))
    n = z.shape[0]
    energy = float(z @ z)
    repeat = float(z[:-lag] @ z[lag:]) / (n - lag) / (energy / n) if energy > 0 and lag < n else 0.0
    if repeat < MIN_REPEAT:
        raise ImplausibleEventsError(
            f"find_cycle_events: no clear period: the {depth.size} cycles found differ in depth by a "
            f"coefficient of variation of {cv:.2f} (accepted up to {MAX_DEPTH_CV}) and the signal does not "
            f"repeat one cycle later (autocorrelation {repeat:.2f} at the median cycle, {lag} samples; "
            f"accepted from {MIN_REPEAT}); it looks like noise. Check the signal, set min_period_s / "
            "prominence, or pass check=False to get the raw peaks"
        )


# ---------------------------------------------------------------- linear normalisation


def _check_n_points(n_points: object) -> int:
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)):
        raise TypeError(f"n_points must be an integer, got {n_points!r}")
    if n_points < 2:
        raise ValueError(f"n_points must be at least 2 (the two ends of a cycle), got {n_points}")
    if n_points > 100_000:  # beyond this the arrays, not the cycles, decide the outcome (a MemoryError)
        raise ValueError(
            f"n_points {n_points} is more samples per cycle than any recording holds (at most 100000); "
            "101 (one per % of the cycle) is the usual choice"
        )
    return int(n_points)


def _interp_rows(x: NDArray[np.float64], pos: NDArray[np.float64]) -> NDArray[np.float64]:
    """Linear interpolation of ``x`` (n_frames, ...) at fractional frame positions ``pos`` (any shape)."""
    n = x.shape[0]
    i0 = np.clip(np.floor(pos).astype(np.intp), 0, n - 2)
    w = pos - i0
    w = w.reshape(w.shape + (1,) * (x.ndim - 1))
    # x[i0] (1 - w) + x[i0 + 1] w; exact for signals linear in the frame index.
    return x[i0] + w * (x[i0 + 1] - x[i0])


def _is_trial_list(x: object, events: object) -> bool:
    """Whether (x, events) are per-trial lists: events a list/tuple of 1-D event arrays."""
    if not isinstance(events, (list, tuple)) or not events:
        return False
    return all(np.ndim(e) == 1 for e in events) and isinstance(x, (list, tuple))


def time_normalise(
    x: ArrayLike | Sequence[ArrayLike],
    events: ArrayLike | Sequence[ArrayLike],
    n_points: int = 101,
    *,
    fs: float | None = None,
    endpoint: bool = True,
) -> NDArray[np.float64]:
    """Resample each cycle ``[events[i], events[i+1]]`` to ``n_points`` samples.

    Several trials of different lengths at once: pass ``x`` as a list of
    trials and ``events`` as a list with one event array per trial; the
    cycles of all trials come back stacked in trial order (trial ``k``
    contributes ``len(events[k]) - 1`` cycles), ready for :func:`mean_cycle`.
    A trial whose events delimit no cycle (fewer than two) contributes none;
    errors name the trial.

    Linear time normalisation: sample ``p`` of cycle ``i`` is ``x`` linearly
    interpolated at ``events[i] + u_p (events[i+1] - events[i])``, with
    ``u = linspace(0, 1, n_points, endpoint=endpoint)``.

    Endpoint convention: with ``endpoint=True`` (default) both 0 % and 100 % are
    kept, so ``n_points=101`` gives 1 % steps and the last sample of cycle ``i``
    equals the first of cycle ``i + 1`` (the same event).  A periodic Fourier
    basis then sees the duplicated endpoint as two observations of one point,
    which is harmless for least squares (they coincide in the periodic model).
    ``endpoint=False`` drops the 100 % sample, giving ``n_points`` samples at
    ``0, 1/n_points, ...`` of the cycle -- the natural grid for a periodic basis.

    Parameters
    ----------
    x : array_like, shape (n_frames,) or (n_frames, n_vars, ...), or a list of such trials
        The recording(s); NaN frames propagate into the cycles that use them.
        Trials in a list may differ in length, not in their trailing shape.
    events : array_like, shape (n_events,), or a list of them (one per trial)
        Increasing event positions in samples (floats allowed, e.g. from
        :func:`find_cycle_events`), or in seconds if ``fs`` is given.
    n_points : int
        Samples per cycle (at least 2).
    fs : float, optional
        Sampling rate in Hz; if given, ``events`` are times in seconds from the
        first frame (sample ``k`` is at ``k / fs``).
    endpoint : bool
        Keep the 100 % sample (see above).

    Returns
    -------
    ndarray, shape (n_events - 1, n_points) + x.shape[1:]
        (for a list of trials: (sum over trials of n_events - 1, n_points) + trailing shape)

    Examples
    --------
    >>> import numpy as np
    >>> x = np.arange(10.0) ** 2
    >>> time_normalise(x, [2, 5, 9], n_points=3)     # linear between samples 3 and 4
    array([[ 4. , 12.5, 25. ],
           [25. , 49. , 81. ]])
    >>> time_normalise(x, [2, 5, 9], n_points=2, endpoint=False)
    array([[ 4. , 12.5],
           [25. , 49. ]])

    Two trials of different lengths, two and one cycles:

    >>> trials = [np.arange(10.0), np.arange(7.0) * 2]
    >>> cycles = time_normalise(trials, [[0, 4, 8], [2, 6]], n_points=3)
    >>> cycles
    array([[ 0.,  2.,  4.],
           [ 4.,  6.,  8.],
           [ 4.,  8., 12.]])
    >>> mean_cycle(cycles)
    array([2.66666667, 5.33333333, 8.        ])
    """
    n_points = _check_n_points(n_points)
    if _is_trial_list(x, events):
        return _time_normalise_trials(x, events, n_points, fs=fs, endpoint=endpoint)  # type: ignore[arg-type]
    if isinstance(events, (list, tuple)) and events and all(np.ndim(e) == 1 for e in events):
        raise ValueError(
            f"events must be 1-D (one position per event) for a single trial, got a list of {len(events)} "
            "event array(s); for several trials pass x as a list of trials too (one per event array)"
        )
    arr = real_array(x, "x", what="a numeric array (n_frames, ...)")
    ev = real_array(events, "events", what="a numeric array of event frames")
    if arr.ndim < 1 or arr.shape[0] < 2:
        raise ValueError(f"x must have shape (n_frames, ...) with at least 2 frames, got {arr.shape}")
    if ev.ndim != 1:
        raise ValueError(f"events must be 1-D (one position per event), got shape {ev.shape}")
    if ev.shape[0] < 2:
        raise ValueError(
            f"need at least 2 events to delimit a cycle, got {ev.shape[0]}; check find_cycle_events' "
            "min_period_s / prominence, or record more cycles"
        )
    if fs is not None:
        ev = ev * _positive(fs, "fs")
    if not np.isfinite(ev).all():
        raise ValueError("events must be finite")
    if np.any(np.diff(ev) <= 0):
        raise ValueError("events must be strictly increasing; sort them and drop duplicates")
    if fs is None and np.diff(ev).min() < 2:  # events in seconds read as frames: a cycle of half a frame
        raise ValueError(
            f"events delimit a cycle of {np.diff(ev).min():g} frame(s), shorter than 2 samples; if the events are "
            "times in seconds, pass fs= (the sampling rate)"
        )
    last = arr.shape[0] - 1
    if ev[0] < 0 or ev[-1] > last:
        raise ValueError(
            f"events must lie within the recording, [0, {last}] samples"
            + (f" ([0, {last / fs:g}] s)" if fs is not None else "")
            + f"; got [{ev[0]:g}, {ev[-1]:g}]"
        )
    u = np.linspace(0.0, 1.0, n_points, endpoint=endpoint)
    start, length = ev[:-1, None], np.diff(ev)[:, None]
    pos = start + length * u  # (n_cycles, n_points)
    if endpoint:
        pos[:, -1] = ev[1:]  # exactly the next event, not start + length * 1 (rounding)
    return _interp_rows(arr, pos)


def _time_normalise_trials(
    trials: Sequence[ArrayLike],
    events: Sequence[ArrayLike],
    n_points: int,
    *,
    fs: float | None,
    endpoint: bool,
) -> NDArray[np.float64]:
    if len(trials) != len(events):
        raise ValueError(
            f"x has {len(trials)} trial(s) but events has {len(events)} event array(s); pass one per trial"
        )
    out = []
    tail = None
    for k, (xk, ek) in enumerate(zip(trials, events)):
        arr = real_array(xk, f"x[{k}] (trial {k})", what="a numeric array (n_frames, ...)")
        ev = real_array(ek, f"events[{k}] (trial {k})", what="a numeric array of event frames")
        if tail is None:
            tail = arr.shape[1:]
        elif arr.shape[1:] != tail:
            raise ValueError(
                f"trial {k} has shape {arr.shape} but trial 0 has trailing shape {tail}; trials may differ in "
                "length (frames), not in their variables"
            )
        if ev.shape[0] < 2:
            continue  # no whole cycle in this trial
        try:
            out.append(time_normalise(arr, ev, n_points, fs=fs, endpoint=endpoint))
        except (TypeError, ValueError) as exc:
            raise type(exc)(f"trial {k}: {exc}") from None
    if not out:
        raise ValueError("no trial has 2 or more events, so there is no cycle to normalise; check the event detection")
    return np.concatenate(out, axis=0)


# ---------------------------------------------------------------- mean cycle


def mean_cycle(cycles: ArrayLike | Sequence[ArrayLike]) -> NDArray[np.float64]:
    """NaN-aware mean over cycles.

    Parameters
    ----------
    cycles : array_like, shape (n_cycles, n_points, ...), or a list of such arrays
        E.g. the output of :func:`time_normalise` (of one trial or of a list
        of trials); a list of per-trial cycle arrays (different numbers of
        cycles) is pooled, every cycle weighing the same.  NaN samples are
        left out of the mean at their time point; a time point missing in
        every cycle is NaN.

    Returns
    -------
    ndarray, shape (n_points, ...)

    Raises
    ------
    ValueError
        If a cycle is entirely NaN (drop it: it carries no information and
        usually means a failed event or a gap), or the shape is wrong.

    Examples
    --------
    >>> import numpy as np
    >>> mean_cycle([[0.0, 1.0, 2.0], [2.0, np.nan, 4.0]])
    array([1., 1., 3.])
    """
    if isinstance(cycles, (list, tuple)) and cycles and all(np.ndim(c) >= 2 for c in cycles):
        # per-trial stacks of cycles: pool them (each must have the same points and variables)
        shapes = {np.shape(c)[1:] for c in cycles}
        if len(shapes) != 1:
            raise ValueError(
                f"the cycle arrays in the list differ in shape after the cycle axis ({sorted(shapes)}); "
                "normalise them with the same n_points"
            )
        cycles = np.concatenate([real_array(c, f"cycles[{k}]") for k, c in enumerate(cycles)], axis=0)
    c = real_array(cycles, "cycles", what="a numeric array (n_cycles, n_points, ...)")
    if c.ndim < 2 or c.shape[0] < 1 or c.shape[1] < 1:
        raise ValueError(f"cycles must have shape (n_cycles, n_points, ...) with at least one cycle, got {c.shape}")
    if np.isinf(c).any():
        k = int(np.argwhere(np.isinf(c))[0][0])
        raise ValueError(f"cycles: cycle {k} holds an infinite value; mark missing samples as NaN, not inf")
    nan = np.isnan(c)
    empty = nan.reshape(c.shape[0], -1).all(axis=1)
    if empty.any():
        raise ValueError(f"cycle(s) {np.flatnonzero(empty).tolist()} are entirely NaN; drop them before averaging")
    count = (~nan).sum(axis=0)
    total = np.where(nan, 0.0, c).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        # 0 / 0 -> NaN where no cycle is observed, without nanmean's RuntimeWarning
        return total / count


# ---------------------------------------------------------------- dynamic time warping


class DTWResult(NamedTuple):
    """Output of :func:`dtw_normalise` (unpacks as ``warped, paths, distance``)."""

    #: (n_cycles, n_points, ...) cycles on the template's time base
    warped: NDArray[np.float64]
    #: one (path_length, 2) int array per cycle: pairs (template index, cycle index)
    paths: list[NDArray[np.intp]]
    #: (n_cycles,) accumulated squared-difference cost along each optimal path
    distance: NDArray[np.float64]


def _as_cycle_stack(
    cycles: ArrayLike | Sequence[ArrayLike], n_points: int, name: str
) -> tuple[NDArray[np.float64], bool]:
    """(n_cycles, n_points, n_vars) float array, and whether the cycles were 1-D.

    Raw cycles of other lengths are linearly resampled to ``n_points``.
    """
    numeric_array = isinstance(cycles, np.ndarray) and cycles.dtype != object
    if numeric_array or (isinstance(cycles, Sequence) and not isinstance(cycles, str)):
        items = list(cycles)
    else:
        raise TypeError(f"{name} must be an array (n_cycles, n_samples[, n_vars]) or a list of 1-D/2-D arrays")
    if not items:
        raise ValueError(f"{name} is empty; pass at least one cycle")
    out = []
    for k, item in enumerate(items):
        a = real_array(item, f"{name}[{k}]", what="a numeric array (n_samples,) or (n_samples, n_vars)")
        if a.ndim == 1:
            a = a[:, None]
        if a.ndim != 2 or a.shape[0] < 2:
            raise ValueError(
                f"{name}[{k}] must have shape (n_samples,) or (n_samples, n_vars) with n_samples >= 2, got {a.shape}"
            )
        if not np.isfinite(a).all():
            raise ValueError(f"{name}[{k}] contains NaN or inf; DTW needs complete cycles (fill or drop it)")
        if a.shape[0] != n_points:
            a = time_normalise(a, [0.0, a.shape[0] - 1.0], n_points)[0]
        out.append(a)
    if len({a.shape[1] for a in out}) != 1:
        raise ValueError(f"all {name} must have the same number of variables")
    return np.stack(out), np.ndim(items[0]) == 1


def _accumulated_cost(cost: NDArray[np.float64], window: int) -> NDArray[np.float64]:
    """DTW accumulated cost D (batch, n, n) with steps (1,0), (0,1), (1,1) and a Sakoe-Chiba band.

    Row ``i`` solves ``D[i, j] = C[i, j] + min(D[i, j-1], m_j)`` with
    ``m_j = min(D[i-1, j], D[i-1, j-1])`` for all cycles at once: unrolled, this
    is ``D[i, j] = S_j + min_{k <= j}(m_k - S_{k-1})`` with ``S`` the running sum of
    ``C[i, lo..j]``, i.e. a cumulative sum and a cumulative minimum per row.
    """
    batch, n, m = cost.shape
    acc = np.full((batch, n, m), np.inf)
    for i in range(n):
        lo, hi = max(0, i - window), min(m, i + window + 1)  # the band's columns in row i
        c = cost[:, i, lo:hi]
        s = np.cumsum(c, axis=1)
        if i == 0:
            acc[:, 0, lo:hi] = s  # first row: only horizontal steps from (0, 0)
            continue
        prev = acc[:, i - 1]
        best = prev[:, lo:hi].copy()
        if lo > 0:
            np.minimum(best, prev[:, lo - 1 : hi - 1], out=best)
        else:
            np.minimum(best[:, 1:], prev[:, lo : hi - 1], out=best[:, 1:])
        s_before = np.concatenate([np.zeros((batch, 1)), s[:, :-1]], axis=1)
        acc[:, i, lo:hi] = s + np.minimum.accumulate(best - s_before, axis=1)
    return acc


def _backtrack(acc: NDArray[np.float64]) -> list[NDArray[np.intp]]:
    """Optimal paths from (n-1, m-1) back to (0, 0), all cycles stepped together."""
    batch, n, m = acc.shape
    i = np.full(batch, n - 1)
    j = np.full(batch, m - 1)
    steps = [np.stack([i, j], axis=1)]
    rows = np.arange(batch)
    padded = np.full((batch, n + 1, m + 1), np.inf)
    padded[:, 1:, 1:] = acc  # padded[i+1, j+1] = acc[i, j]; row/column 0 are the out-of-range guard
    for _ in range(n + m - 2):
        active = (i > 0) | (j > 0)
        if not active.any():
            break
        # candidates: diagonal, up (i-1), left (j-1); ties prefer the diagonal
        cand = np.stack([padded[rows, i, j], padded[rows, i, j + 1], padded[rows, i + 1, j]], axis=1)
        move = np.argmin(cand, axis=1)
        di = np.where(move == 2, 0, 1)
        dj = np.where(move == 1, 0, 1)
        i = np.where(active, i - di, i)
        j = np.where(active, j - dj, j)
        steps.append(np.stack([i, j], axis=1))
    path = np.stack(steps[::-1], axis=1)  # (batch, max_len, 2), leading repeats of (0, 0)
    out = []
    for b in range(batch):
        p = path[b]
        start = np.flatnonzero((p[:, 0] == 0) & (p[:, 1] == 0))[-1]
        out.append(p[start:])
    return out


def dtw_normalise(
    cycles: ArrayLike | Sequence[ArrayLike],
    template: ArrayLike | None = None,
    *,
    n_points: int = 101,
    window: int | None = None,
) -> DTWResult:
    """Nonlinear time normalisation of cycles to a template by dynamic time warping.

    Each cycle is first resampled linearly to ``n_points`` (if it has a different
    length), then aligned to the template by DTW with the squared Euclidean cost
    over variables, steps (1, 0), (0, 1), (1, 1), both ends pinned (0 % to 0 %,
    100 % to 100 %) and an optional Sakoe-Chiba band ``|i - j| <= window``.  The
    warped cycle at template sample ``i`` is the mean of the cycle samples
    matched to ``i``.

    We implement DTW here rather than depend on a DTW package: it is ~40 lines of
    numpy, vectorised over cycles, and we need exactly this path constraint
    (pinned ends, symmetric steps, band) and the mean-of-matches warping rule.

    Parameters
    ----------
    cycles : array_like, shape (n_cycles, n_samples[, n_vars]), or a list of such cycles
        Linearly normalised or raw cycles (raw ones may differ in length).
        Variables share one warp; scale them comparably first.
    template : array_like, shape (n_samples[, n_vars]), optional
        Target time course; default the mean of the linearly normalised cycles.
    n_points : int
        Length of the common time base.
    window : int, optional
        Sakoe-Chiba half-width in samples (None: unconstrained).  Limits the
        warp to ``window / (n_points - 1)`` of the cycle.

    Returns
    -------
    DTWResult
        ``warped`` (n_cycles, n_points[, n_vars]; 1-D input cycles give 2-D
        output), ``paths`` (list of (length, 2) int arrays of (template index,
        cycle index) pairs, both increasing from (0, 0) to (n_points-1,
        n_points-1)) and ``distance`` (n_cycles,).

    Examples
    --------
    >>> import numpy as np
    >>> u = np.linspace(0, 1, 21)
    >>> template = np.sin(np.pi * u) ** 2
    >>> late = np.sin(np.pi * u ** 1.5) ** 2               # same shape, peak later
    >>> res = dtw_normalise([late], template, n_points=21)
    >>> bool(np.abs(res.warped[0] - template).max() < np.abs(late - template).max())
    True
    """
    n_points = _check_n_points(n_points)
    stack, univariate = _as_cycle_stack(cycles, n_points, "cycles")
    if template is None:
        tmpl = stack.mean(axis=0)
    else:
        tmpl = _as_cycle_stack([template], n_points, "template")[0][0]
        if tmpl.shape[1] != stack.shape[2]:
            raise ValueError(f"template has {tmpl.shape[1]} variable(s) but the cycles have {stack.shape[2]}")
    if window is None:
        band = n_points
    else:
        if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 0:
            raise ValueError(f"window must be a non-negative integer number of samples or None, got {window!r}")
        band = int(window)
    # cost[b, i, j] = |template_i - cycle_b,j|^2 summed over variables
    cost = ((tmpl[None, :, None, :] - stack[:, None, :, :]) ** 2).sum(axis=-1)
    acc = _accumulated_cost(cost, band)
    paths = _backtrack(acc)
    n_cycles, n_vars = stack.shape[0], stack.shape[2]
    # mean of the cycle samples matched to each template index, all cycles at once
    owner = np.concatenate([np.full(p.shape[0], b) for b, p in enumerate(paths)])
    both = np.concatenate(paths)
    flat = owner * n_points + both[:, 0]
    sums = np.zeros((n_cycles * n_points, n_vars))
    np.add.at(sums, flat, stack[owner, both[:, 1]])
    counts = np.bincount(flat, minlength=n_cycles * n_points)[:, None]
    warped = (sums / counts).reshape(n_cycles, n_points, n_vars)
    if univariate:
        warped = warped[..., 0]
    return DTWResult(warped=warped, paths=paths, distance=acc[:, -1, -1].copy())
