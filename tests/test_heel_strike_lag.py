"""Why the treadmill heel strikes come ~25 ms early (issue 24; docs/gait_events.md, "The treadmill's 25 ms").

The file's annotated Foot Strikes sit where the belt plate's vertical force reaches about 20 N; the
first load (5 N above the unloaded plate, about one noise s.d.) comes 15-20 ms before, and the marker
rules are much closer to it than to the annotation.  Checked here with the package's own readers,
against the plates, so the explanation in the docs can fail.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mocapfda.gait_events import gait_events
from mocapfda.io import read_c3d, read_force_plates

TREADMILL = Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"
SIDES = {"left": 0, "right": 1}  # plate 1 is the left belt, plate 2 the right (test_gait_events_real.py)


def _onsets(fz: np.ndarray, analog_rate: float, point_rate: float, above_n: float) -> np.ndarray:
    """Frames where the load first exceeds ``above_n`` over the unloaded level, for contacts of >= 100 ms."""
    unloaded = float(np.median(fz[fz < 20.0]))
    load = fz > unloaded + above_n
    starts = np.flatnonzero(np.diff(load.astype(int)) == 1) + 1
    hold = int(0.1 * analog_rate)
    starts = np.array([s for s in starts if load[s : s + hold].all()])
    return starts * point_rate / analog_rate


def _nearest_ms(found: np.ndarray, reference: np.ndarray, rate: float, within_ms: float = 100.0) -> np.ndarray:
    """found - reference (ms), for each reference with a detection within ``within_ms``."""
    d = (found[:, None] - reference[None, :]) / rate * 1000.0
    e = d[np.abs(d).argmin(axis=0), np.arange(reference.size)]
    return e[np.abs(e) < within_ms]


@pytest.fixture(scope="module")
def walk():
    rec = read_c3d(TREADMILL)
    plates = read_force_plates(TREADMILL)
    m = rec.markers
    pelvis = np.mean([m[k] for k in ("LASIS", "RASIS", "LPSIS", "RPSIS")], axis=0)
    events = {
        method: gait_events(pelvis, rec.rate, left_heel=m["LHEE"], right_heel=m["RHEE"], method=method)
        for method in ("zeni", "highpass")
    }
    return rec, plates, events


@pytest.mark.parametrize("side", ["left", "right"])
def test_annotation_is_the_twenty_newton_crossing_not_the_first_load(walk, side):
    rec, plates, _ = walk
    plate = plates[SIDES[side]]
    fz = plate.force[:, 2]
    assert np.median(fz[fz > 20]) > 300  # the reaction points up: a loaded belt reads hundreds of N
    annotated = rec.event_frames("Foot Strike", side)
    first = _nearest_ms(_onsets(fz, plate.rate, rec.rate, 5.0), annotated, rec.rate)
    twenty = _nearest_ms(_onsets(fz, plate.rate, rec.rate, 20.0), annotated, rec.rate)
    assert first.size >= 8 and twenty.size >= 8
    assert -25.0 < np.median(first) < -10.0  # the first load: 10-25 ms before the annotation
    assert abs(np.median(twenty)) <= 8.0  # the annotation: the 20 N crossing


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("method", ["zeni", "highpass"])
def test_marker_strikes_are_closer_to_the_first_load(walk, side, method):
    rec, plates, events = walk
    plate = plates[SIDES[side]]
    strikes = events[method].strikes[side]
    first_load = _onsets(plate.force[:, 2], plate.rate, rec.rate, 5.0)
    to_first = _nearest_ms(strikes, first_load, rec.rate)
    to_annotation = _nearest_ms(strikes, rec.event_frames("Foot Strike", side), rec.rate)
    assert np.median(to_annotation) < -20.0  # the 25 ms of the docs' table
    assert abs(np.median(to_first)) < 15.0  # ... of which 5-12 ms remain against the first load
    assert abs(np.median(to_first)) < abs(np.median(to_annotation)) - 10.0
