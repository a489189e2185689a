"""Gait events on real recordings, by every method, against annotated events and force plates; and a
countermovement jump that must be refused.

Run ``PYTHONPATH=$PWD python tests/test_gait_events_real.py`` for the accuracy table of
``docs/gait_events.md`` (median and max error in ms, heel strike and toe-off, per recording, reference and
method).

Recordings (``tests/data/real/README.md``):

* ``treadmill_events.c3d`` (gaitalytics): Vicon, instrumented treadmill, 100 Hz, 10-11 strides per foot;
  references: its EVENT group (Foot Strike / Foot Off), and the contacts of its two belt plates
  (20 N, :func:`mocapfda.io.plate_contacts`; a contact longer than 1.15 x the median is two feet on one
  belt and is left out; each contact given to a foot by :func:`mocapfda.io.assign_feet`);
* ``gaitmap_mocap_sample.csv`` (gaitmap): foot markers (heel ``FCC``, toe ``TOE``) at 100 Hz of a 20 m
  walk out, a turn and back; reference: gaitmap's own stride events (``ic``, ``tc``, at 204.8 Hz).  It
  has no pelvis markers: the mean of the four foot markers stands for the pelvis (passes, direction;
  Zeni's rule then measures the heel against the feet's centre, not the pelvis).

Every reference event inside the recording (inside a straight pass for the out-and-back) is matched to
the nearest detection within 300 ms; the table counts the matched ones.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from mocapfda.cycles import ImplausibleEventsError
from mocapfda.gait_events import METHODS, gait_events, gait_events_by_pass, heel_contacts, walking_direction
from mocapfda.io import assign_feet, plate_contacts, read_force_plates

ezc3d = pytest.importorskip("ezc3d")

DATA = Path(__file__).parent / "data" / "real"
TREADMILL = DATA / "treadmill_events.c3d"
CMJ = DATA / "vicon_CMJ_kinem_kinet_emg.c3d"
GAITMAP = DATA / "gaitmap_mocap_sample.csv"
GAITMAP_EVENTS = DATA / "gaitmap_stride_events_sample.csv"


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


def _treadmill_events(rec: dict, method: str = "zeni", check: bool = True):
    m = rec["markers"]
    pelvis = _pelvis(m, ("LASIS", "RASIS", "LPSIS", "RPSIS"))
    return gait_events(
        pelvis,
        rec["fs"],
        left_heel=m["LHEE"],
        left_toe=m["LMT2"],
        right_heel=m["RHEE"],
        right_toe=m["RMT2"],
        method=method,
        check=check,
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


@pytest.mark.parametrize("method", METHODS)
def test_countermovement_jump_is_refused_by_every_method(method: str) -> None:
    rec = _load(CMJ)
    m = rec["markers"]
    pelvis = _pelvis(m, ("LASI", "RASI", "LPSI", "RPSI"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # refused, not warned about
        with pytest.raises(ImplausibleEventsError, match="do not look like walking"):
            gait_events(pelvis, rec["fs"], right_heel=m["Right_TalonInf"], right_toe=m["Right_Meta"], method=method)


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


def _matched(found: np.ndarray, reference: np.ndarray, tol: float) -> np.ndarray:
    """found - reference (frames) for each reference event with a detection within ``tol`` frames."""
    if not found.size or not reference.size:
        return np.zeros(0)
    d = found[:, None] - reference[None, :]
    k = np.abs(d).argmin(axis=0)
    e = d[k, np.arange(reference.size)]
    return e[np.abs(e) < tol]


def treadmill_plate_events(rec: dict) -> dict[tuple[str, str], np.ndarray]:
    """Foot strikes ("hs") and foot offs ("to") of each foot from the treadmill's plates, in frames."""
    m = rec["markers"]
    plates = read_force_plates(TREADMILL)
    contacts = [c for p in plates for c in plate_contacts(p)]
    feet = {"left": 0.5 * (m["LHEE"] + m["LMT2"]), "right": 0.5 * (m["RHEE"] + m["RMT2"])}
    contacts = assign_feet(contacts, plates, feet, rec["fs"])
    median = float(np.median([c.off - c.on for c in contacts]))
    clean = [c for c in contacts if c.off - c.on < 1.15 * median]
    return {
        (side, kind): np.array([getattr(c, attr) for c in clean if c.foot == side]) * rec["fs"]
        for side in ("left", "right")
        for kind, attr in (("hs", "on"), ("to", "off"))
    }


def _annotated(rec: dict) -> dict[tuple[str, str], np.ndarray]:
    return {
        (side, kind): rec["events"][(side.capitalize(), label)]
        for side in ("left", "right")
        for kind, label in (("hs", "Foot Strike"), ("to", "Foot Off"))
    }


def load_gaitmap() -> tuple[dict[str, np.ndarray], dict[tuple[str, str], np.ndarray]]:
    """gaitmap's foot markers (m) and its reference events (frames at 100 Hz)."""
    import pandas as pd

    table = pd.read_csv(GAITMAP, header=[0, 1], index_col=0)
    markers = {name: table[name].to_numpy() / 1000.0 for name in ("L_FCC", "L_TOE", "R_FCC", "R_TOE")}
    ev = pd.read_csv(GAITMAP_EVENTS)
    to_frames = 100.0 / 204.8  # the events are IMU samples at 204.8 Hz, the markers 100 Hz
    ref = {}
    for side in ("left", "right"):
        e = ev[ev.foot == side]
        ref[(side, "hs")] = np.unique(np.concatenate([e.ic.to_numpy(), e.pre_ic.to_numpy()])) * to_frames
        ref[(side, "to")] = np.unique(e.tc.to_numpy()) * to_frames
    return markers, ref


def gaitmap_events(method: str, check: bool = True):
    markers, _ = load_gaitmap()
    proxy = np.mean(list(markers.values()), axis=0)
    return gait_events_by_pass(
        proxy,
        100.0,
        left_heel=markers["L_FCC"],
        left_toe=markers["L_TOE"],
        right_heel=markers["R_FCC"],
        right_toe=markers["R_TOE"],
        method=method,
        check=check,
    )


def accuracy_table() -> list[dict]:
    """One row per recording, reference, method and event: n, median and max |error| (ms)."""
    rows = []
    rec = _load(TREADMILL)
    ms = 1000.0 / rec["fs"]
    refs = {"annotation": _annotated(rec), "force plates": treadmill_plate_events(rec)}
    for method in METHODS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ev = _treadmill_events(rec, method, check=False)
        for ref_name, ref in refs.items():
            for kind, attr in (("hs", "strikes"), ("to", "toe_offs")):
                e = np.concatenate([_matched(getattr(ev, attr)[s], ref[(s, kind)], 30.0) for s in ("left", "right")])
                n_ref = sum(ref[(s, kind)].size for s in ("left", "right"))
                rows.append(_row("treadmill_events.c3d", ref_name, method, kind, e * ms, n_ref))
    markers, ref = load_gaitmap()
    for method in METHODS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            found = gaitmap_events(method, check=False)
        for kind, attr in (("hs", "strikes"), ("to", "toe_offs")):
            errors, n_ref = [], 0
            for side in ("left", "right"):
                r = ref[(side, kind)]
                r = r[np.any([(r >= p.start) & (r < p.stop) for p, _ in found], axis=0)]
                n_ref += r.size
                f = np.concatenate([getattr(e, attr)[side] for _, e in found])
                errors.append(_matched(f, r, 30.0))
            rows.append(
                _row("gaitmap_mocap_sample.csv", "gaitmap events", method, kind, np.concatenate(errors) * 10.0, n_ref)
            )
    return rows


def _row(recording: str, reference: str, method: str, kind: str, e_ms: np.ndarray, n_ref: int) -> dict:
    return {
        "recording": recording,
        "reference": reference,
        "method": method,
        "event": "heel strike" if kind == "hs" else "toe-off",
        "n": int(e_ms.size),
        "n_ref": int(n_ref),
        "median_ms": float(np.median(e_ms)),
        "max_abs_ms": float(np.abs(e_ms).max()),
    }


@pytest.fixture(scope="module")
def table() -> dict[tuple[str, str, str, str], dict]:
    return {(r["recording"], r["reference"], r["method"], r["event"]): r for r in accuracy_table()}


# (recording, reference, method, event): (median ms, max |error| ms) as docs/gait_events.md reports them;
# the test allows 5 ms on the median and 10 ms on the max (one frame at 100 Hz, and a half)
TABLE = {
    ("treadmill_events.c3d", "annotation", "highpass", "heel strike"): (-24.8, 35.5),
    ("treadmill_events.c3d", "annotation", "highpass", "toe-off"): (4.3, 23.4),
    ("treadmill_events.c3d", "annotation", "zeni", "heel strike"): (-27.8, 33.4),
    ("treadmill_events.c3d", "annotation", "zeni", "toe-off"): (4.5, 10.6),
    ("treadmill_events.c3d", "annotation", "velocity", "heel strike"): (30.8, 46.3),
    ("treadmill_events.c3d", "annotation", "velocity", "toe-off"): (-6.9, 18.6),
    ("gaitmap_mocap_sample.csv", "gaitmap events", "highpass", "heel strike"): (1.5, 40.8),
    ("gaitmap_mocap_sample.csv", "gaitmap events", "highpass", "toe-off"): (-11.2, 20.4),
    ("gaitmap_mocap_sample.csv", "gaitmap events", "zeni", "heel strike"): (46.3, 82.5),
    ("gaitmap_mocap_sample.csv", "gaitmap events", "velocity", "heel strike"): (55.7, 63.7),
}


@pytest.mark.parametrize("key", list(TABLE))
def test_accuracy_as_the_table_reports(table: dict, key: tuple[str, str, str, str]) -> None:
    median, worst = TABLE[key]
    row = table[key]
    assert row["n"] >= 0.9 * row["n_ref"] and row["n"] >= 20, row  # (nearly) every reference event found
    assert abs(row["median_ms"] - median) <= 5.0, row
    assert row["max_abs_ms"] <= worst + 10.0, row


def test_default_is_the_most_accurate_method(table: dict) -> None:
    """The default method has the smallest worst |median| over the recordings' annotated references."""
    from mocapfda.gait_events import DEFAULT_METHOD

    refs = [("treadmill_events.c3d", "annotation"), ("gaitmap_mocap_sample.csv", "gaitmap events")]
    worst = {
        m: max(abs(table[(r, ref, m, ev)]["median_ms"]) for r, ref in refs for ev in ("heel strike", "toe-off"))
        for m in METHODS
    }
    assert DEFAULT_METHOD == min(worst, key=worst.__getitem__), worst


def test_force_plate_contacts_agree_with_the_annotation(table: dict) -> None:
    """Plates and annotation are two references of one walk: the methods' errors against both agree."""
    rec = _load(TREADMILL)
    plates, ann = treadmill_plate_events(rec), _annotated(rec)
    for side in ("left", "right"):
        assert plates[(side, "hs")].size >= 4
        gap = _matched(plates[(side, "hs")], ann[(side, "hs")], 10.0)
        assert gap.size == plates[(side, "hs")].size and np.abs(gap).max() <= 4.0, gap  # frames
    for m in METHODS:
        a = table[("treadmill_events.c3d", "annotation", m, "heel strike")]["median_ms"]
        p = table[("treadmill_events.c3d", "force plates", m, "heel strike")]["median_ms"]
        assert abs(a - p) <= 10.0, (m, a, p)


def test_out_and_back_is_split_and_refused_whole() -> None:
    markers, ref = load_gaitmap()
    proxy = np.mean(list(markers.values()), axis=0)
    found = gaitmap_events("highpass")  # check=True: each pass is plausible walking
    assert len(found) == 2
    d0, d1 = found[0][0].direction, found[1][0].direction
    assert d0 @ d1 < -0.99  # out and back
    # the whole trial has no one direction: refused, not read as a treadmill
    with pytest.raises(ValueError, match="2 straight passes.*gait_events_by_pass"):
        gait_events(proxy, 100.0, left_heel=markers["L_FCC"], right_heel=markers["R_FCC"])
    # the turn is dropped: no reported strike between the passes
    gap = (found[0][0].stop, found[1][0].start)
    for _, ev in found:
        for hs in ev.strikes.values():
            assert not np.any((hs > gap[0]) & (hs < gap[1]))


if __name__ == "__main__":
    print("| recording | reference | method | event | n / reference | median (ms) | max abs (ms) |")
    print("|---|---|---|---|---|---|---|")
    for r in accuracy_table():
        print(
            f"| {r['recording']} | {r['reference']} | {r['method']} | {r['event']} | {r['n']} / {r['n_ref']} | "
            f"{r['median_ms']:+.1f} | {r['max_abs_ms']:.1f} |"
        )
