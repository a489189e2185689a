"""Gait events on real recordings: a Vicon treadmill walk against its own annotated events and
force plates, and a countermovement jump that must be refused.

Run ``python tests/test_gait_events_real.py`` for the error table quoted in
``mocapfda.gait_events``' docstring.

Tolerances, at 100 Hz (one frame = 10 ms), stride ~1.13 s:

* the annotation itself agrees with the force plates' loading onsets (20 N)
  to a frame (median; at most 4 frames, tested below), so nothing better than ~2 frames can be
  claimed;
* Zeni's heel strike is known to come slightly early (the heel is furthest
  in front just before it lands); here -2.8 frames on average, so we allow a
  mean within 4 frames and every strike within 5 frames (50 ms, 4.4 % of the
  stride);
* toe-offs within 3 frames each and 2 on average;
* what these tolerances exclude: the bug this replaces (direction taken from
  the pelvis' backwards drift) put "heel contacts" 8 frames before toe-off,
  i.e. 30+ frames from the strikes, and a missed or extra event is a whole
  step (55 frames) off.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mocapfda.cycles import ImplausibleEventsError
from mocapfda.gait_events import gait_events, heel_contacts, walking_direction

ezc3d = pytest.importorskip("ezc3d")

DATA = Path(__file__).parent / "data" / "real"
TREADMILL = DATA / "treadmill_events.c3d"
CMJ = DATA / "vicon_CMJ_kinem_kinet_emg.c3d"


def _load(path: Path) -> dict:
    """Markers (metres), rate, first frame, events and analogs of a C3D file; i10's reader is separate."""
    c = ezc3d.c3d(str(path))
    p = c["parameters"]
    labels = p["POINT"]["LABELS"]["value"]
    scale = {"mm": 1e-3, "m": 1.0}[p["POINT"]["UNITS"]["value"][0]]
    points = c["data"]["points"][:3].transpose(2, 1, 0) * scale
    out = {
        "markers": {name: points[:, k] for k, name in enumerate(labels)},
        "fs": float(p["POINT"]["RATE"]["value"][0]),
        "first": int(c["header"]["points"]["first_frame"]),
        "events": {},
    }
    if "TIMES" in p.get("EVENT", {}):
        times = p["EVENT"]["TIMES"]["value"][1]
        for t, label, ctx in zip(times, p["EVENT"]["LABELS"]["value"], p["EVENT"]["CONTEXTS"]["value"]):
            # Vicon event times count from frame 1: 0-based index = time * rate + 1 - (first_frame + 1)
            out["events"].setdefault((ctx, label), []).append(t * out["fs"] - out["first"])
        out["events"] = {k: np.sort(v) for k, v in out["events"].items()}
    analog_labels = p["ANALOG"]["LABELS"]["value"]
    out["analogs"] = {name: c["data"]["analogs"][0, k] for k, name in enumerate(analog_labels)}
    out["analog_fs"] = float(p["ANALOG"]["RATE"]["value"][0])
    return out


@pytest.fixture(scope="module")
def treadmill() -> dict:
    return _load(TREADMILL)


def _pelvis(m: dict, names: tuple[str, ...]) -> np.ndarray:
    return np.mean([m[n] for n in names], axis=0)


def _treadmill_events(rec: dict):
    m = rec["markers"]
    pelvis = _pelvis(m, ("LASIS", "RASIS", "LPSIS", "RPSIS"))
    return gait_events(
        pelvis, rec["fs"], left_heel=m["LHEE"], left_toe=m["LMT2"], right_heel=m["RHEE"], right_toe=m["RMT2"]
    )


def _errors(found: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """found - nearest reference, frames; every reference matched once (asserted)."""
    d = found[:, None] - reference[None, :]
    nearest = np.abs(d).argmin(axis=1)
    assert np.unique(nearest).size == found.size, "two detections matched one annotated event"
    return d[np.arange(found.size), nearest]


def error_table(rec: dict) -> dict[str, np.ndarray]:
    ev = _treadmill_events(rec)
    table = {}
    for attr, label in (("strikes", "Foot Strike"), ("toe_offs", "Foot Off")):
        for side in ("left", "right"):
            ref = rec["events"][(side.capitalize(), label)]
            found = getattr(ev, attr)[side]
            # events only the annotation or only we could see: within a stride of the ends
            assert found.size == ref.size, (attr, side, found.size, ref.size)
            table[f"{label} {side}"] = _errors(found, ref)
    return table


def _plate_onsets(rec: dict, channel: str, threshold_n: float = 20.0) -> np.ndarray:
    """Frames (point rate) where the vertical force first exceeds ``threshold_n`` (loading onsets)."""
    load = -rec["analogs"][channel] > threshold_n  # Vicon plates: Fz negative under load
    on = np.flatnonzero(np.diff(load.astype(int)) == 1) + 1
    return on * rec["fs"] / rec["analog_fs"]


def test_annotation_agrees_with_force_plates(treadmill: dict) -> None:
    """The EVENT group is a fair reference: plate 1 is the left belt, plate 2 the right one."""
    for side, channel in (("Left", "Force.Fz1"), ("Right", "Force.Fz2")):
        strikes = treadmill["events"][(side, "Foot Strike")]
        n_frames = treadmill["markers"]["LHEE"].shape[0]
        strikes = strikes[strikes < n_frames - 20]  # an onset needs some frames after it to be seen
        assert strikes.size >= 10
        onsets = _plate_onsets(treadmill, channel)
        gap = np.abs(strikes[:, None] - onsets[None, :]).min(axis=1)
        assert np.median(gap) <= 1.0 and gap.max() <= 4.0, (side, gap)


def test_treadmill_direction_is_found_despite_backward_drift(treadmill: dict) -> None:
    m = treadmill["markers"]
    pelvis = _pelvis(m, ("LASIS", "RASIS", "LPSIS", "RPSIS"))
    drift = pelvis[-1] - pelvis[0]
    assert drift[1] > 0.02  # the pelvis drifts 3 cm towards +Y ...
    d = walking_direction(pelvis, m["LHEE"], m["RHEE"])
    np.testing.assert_allclose(d, [0.0, -1.0, 0.0], atol=0.02)  # ... while the subject faces -Y
    ev = _treadmill_events(treadmill)
    assert ev.direction_source == "foot swing"


def test_treadmill_events_match_annotation(treadmill: dict) -> None:
    table = error_table(treadmill)
    strikes = np.concatenate([table["Foot Strike left"], table["Foot Strike right"]])
    offs = np.concatenate([table["Foot Off left"], table["Foot Off right"]])
    assert strikes.size >= 20 and offs.size >= 20
    assert abs(strikes.mean()) <= 4.0 and np.abs(strikes).max() <= 5.0
    assert abs(offs.mean()) <= 2.0 and np.abs(offs).max() <= 3.0


def test_heel_contacts_on_treadmill_are_strikes(treadmill: dict) -> None:
    """The issue's case: heel_contacts with the default direction returned frames before toe-off."""
    m = treadmill["markers"]
    pelvis = _pelvis(m, ("LASIS", "RASIS", "LPSIS", "RPSIS"))
    found = heel_contacts(m["RHEE"], pelvis, treadmill["fs"])
    ref = treadmill["events"][("Right", "Foot Strike")]
    err = _errors(found, ref)
    assert found.size == ref.size
    assert np.abs(err).max() <= 5.0


def test_countermovement_jump_is_refused() -> None:
    rec = _load(CMJ)
    m = rec["markers"]
    pelvis = _pelvis(m, ("LASI", "RASI", "LPSI", "RPSI"))
    with pytest.raises(ImplausibleEventsError, match="do not look like walking.*does not repeat"):
        heel_contacts(m["Right_TalonInf"], pelvis, rec["fs"])
    with pytest.raises(ImplausibleEventsError, match="do not look like walking"):
        gait_events(pelvis, rec["fs"], right_heel=m["Right_TalonInf"], right_toe=m["Right_Meta"])
    # told a direction, it is still not walking
    for direction in ([1, 0, 0], [0, 1, 0], [0, -1, 0]):
        with pytest.raises(ImplausibleEventsError, match="do not look like walking"):
            heel_contacts(m["Right_TalonInf"], pelvis, rec["fs"], direction=direction)
    # check=False gives the raw extrema (the old behaviour), for whoever wants them
    assert heel_contacts(m["Right_TalonInf"], pelvis, rec["fs"], direction=[1, 0, 0], check=False).size >= 2


if __name__ == "__main__":
    rec = _load(TREADMILL)
    ms = 1000.0 / rec["fs"]
    print(f"{'event':<18}{'n':>4}{'mean (frames)':>15}{'mean (ms)':>11}{'max |e| (frames)':>18}{'max (ms)':>10}")
    table = error_table(rec)
    for kind in ("Foot Strike", "Foot Off"):
        both = np.concatenate([table[f"{kind} left"], table[f"{kind} right"]])
        for name, e in (
            (f"{kind} left", table[f"{kind} left"]),
            (f"{kind} right", table[f"{kind} right"]),
            (f"{kind} both", both),
        ):
            print(
                f"{name:<18}{e.size:>4}{e.mean():>15.2f}{e.mean() * ms:>11.1f}{np.abs(e).max():>18.2f}"
                f"{np.abs(e).max() * ms:>10.1f}"
            )
