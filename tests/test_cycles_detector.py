"""``[cycles] detector``: the heel-strike rule of ``method = "heel_contacts"`` (issue 24), on simulations and the real treadmill walk."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from mocapfda.io import Recording, read_c3d
from mocapfda.model import HEEL_DETECTORS, ModelError, load_model, parse_model
from mocapfda.sessions import cycle_events, prepare_recording
from mocapfda.simulate.walking import simulate_walking

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

TREADMILL = Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"

MODEL = """
[model]
name = "heel"
[virtual]
PELVIS = {{ mean = ["{p1}", "{p2}", "{p3}", "{p4}"] }}
[segments.pelvis]
z_start = "{p2}"
z_end = "{p1}"
plane = "{p3}"
[joints.pelvis]
parent = "lab"
child = "pelvis"
sequence = "zxy"
names = ["rotation", "obliquity", "tilt"]
[cycles]
method = "heel_contacts"
side = "right"
heel = "{heel}"
pelvis = "PELVIS"
"""


def _model(detector: str | None, pelvis=("LASI", "RASI", "LPSI", "RPSI"), heel="RHEE"):
    doc = tomllib.loads(MODEL.format(p1=pelvis[0], p2=pelvis[1], p3=pelvis[2], p4=pelvis[3], heel=heel))
    if detector is not None:
        doc["cycles"]["detector"] = detector
    return parse_model(doc, "heel.toml")


def _errors_ms(found: np.ndarray, truth_s: np.ndarray, fs: float) -> np.ndarray:
    """Detected minus known (ms) for each known event, the nearest detection."""
    d = found[:, None] / fs - truth_s[None, :]
    return 1000.0 * d[np.abs(d).argmin(axis=0), np.arange(truth_s.size)]


def test_default_is_zeni_and_shipped_models_keep_it():
    """The pipeline's numbers (README's seeds tables) come from Zeni's rule: no shipped model changes it."""
    assert _model(None).cycles.detector == "zeni"
    for name in ("lower_limb", "plug_in_gait_lower"):
        cycles = load_model(name).cycles
        assert cycles is not None and cycles.detector == "zeni"


@pytest.mark.parametrize("detector", HEEL_DETECTORS)
@pytest.mark.parametrize("treadmill", [False, True])
def test_detectors_find_the_simulated_strikes(detector, treadmill):
    """Every known right heel strike inside the walk found, within 70 ms (docs/gait_events.md: the simulated
    heel's landing speed puts both extremum rules about 40 ms early)."""
    model = _model(detector)
    for seed in range(3):
        walk = simulate_walking(duration_s=10.0, treadmill=treadmill, seed=seed)
        rec, _ = prepare_recording(Recording(dict(walk.markers), rate=walk.fs), model)
        found = cycle_events(rec, model)
        truth = walk.strikes["right"]
        inside = truth[(truth > 0.3) & (truth < walk.time[-1] - 0.3)]
        err = _errors_ms(found, inside, walk.fs)
        assert found.size >= inside.size
        assert np.abs(err).max() < 70.0, (detector, treadmill, seed, err)


def test_the_detectors_differ():
    """The option is not a no-op: the two rules put the strikes at different frames."""
    walk = simulate_walking(duration_s=10.0, seed=4)
    rec = Recording(dict(walk.markers), rate=walk.fs)
    a = cycle_events(prepare_recording(rec, _model("zeni"))[0], _model("zeni"))
    b = cycle_events(prepare_recording(rec, _model("highpass"))[0], _model("highpass"))
    assert a.size == b.size and np.abs(a - b).max() > 0.5


def _treadmill_strikes(detector: str, side: str) -> tuple[np.ndarray, np.ndarray]:
    """The pipeline's strikes of one foot (frames) and the file's annotated Foot Strikes (frames)."""
    heel = {"left": "LHEE", "right": "RHEE"}[side]
    model = _model(detector, pelvis=("LASIS", "RASIS", "LPSIS", "RPSIS"), heel=heel)
    rec = read_c3d(TREADMILL)
    found = cycle_events(prepare_recording(rec, model)[0], model)
    annotated = rec.event_frames("Foot Strike", side)
    return found, annotated


@pytest.mark.parametrize("side", ["left", "right"])
def test_treadmill_strikes_against_the_annotation(side):
    """Both rules find every annotated strike, 20-30 ms early (docs/gait_events.md: the annotation's 20 N)."""
    medians = {}
    for detector in HEEL_DETECTORS:
        found, annotated = _treadmill_strikes(detector, side)
        assert found.size == annotated.size == 11
        err = _errors_ms(found, annotated / 100.0, 100.0)
        medians[detector] = float(np.median(err))
        assert -32.0 < medians[detector] < -20.0 and np.abs(err).max() < 40.0, (detector, err)
    assert medians["highpass"] > medians["zeni"]  # the high-pass rule is the less early one here


def test_unknown_detector_refused():
    doc = tomllib.loads(MODEL.format(p1="LASI", p2="RASI", p3="LPSI", p4="RPSI", heel="RHEE"))
    doc["cycles"]["detector"] = "desailly"
    with pytest.raises(ModelError, match=r"heel\.toml: cycles\.detector must be zeni or highpass.*'desailly'"):
        parse_model(doc, "heel.toml")


def test_detector_without_heel_contacts_refused():
    doc = tomllib.loads(MODEL.format(p1="LASI", p2="RASI", p3="LPSI", p4="RPSI", heel="RHEE"))
    doc["cycles"] = {"method": "extremum", "marker": "RHEE", "detector": "highpass"}
    with pytest.raises(ModelError, match=r'cycles\.detector is used only with cycles\.method = "heel_contacts"'):
        parse_model(doc, "heel.toml")


def test_detector_not_a_string_refused():
    doc = tomllib.loads(MODEL.format(p1="LASI", p2="RASI", p3="LPSI", p4="RPSI", heel="RHEE"))
    doc["cycles"]["detector"] = 3
    with pytest.raises(ModelError, match=r"cycles\.detector"):
        parse_model(doc, "heel.toml")
