"""Heel strikes and toe-offs on simulated walking (mocapfda.simulate.walking): treadmill with belt and
pelvis drift, overground in either direction along either axis at varying speed; and every refusal.

Tolerance on the simulation: every known event found once and nothing else,
strikes within 50 ms and toe-offs within 35 ms of the known instants.  The
simulated heel slows before landing, so its lead over the pelvis peaks ~40 ms
before contact (toe-offs ~25 ms late); what the tolerance excludes is a wrong
direction (the events then move by a third of a stride, 300+ ms) or a
missed / extra event (half a stride between feet).  The same walk must give
the same events in every direction and on a treadmill (to a frame).
"""

from __future__ import annotations

import doctest
import warnings

import numpy as np
import pytest

import mocapfda.gait_events
import mocapfda.simulate.walking
from mocapfda.cycles import ImplausibleEventsError
from mocapfda.gait_events import (
    METHODS,
    GaitEvents,
    SlowGaitWarning,
    check_gait_events,
    gait_events,
    gait_events_by_pass,
    heel_contacts,
    progression_signal,
    straight_passes,
    walking_direction,
)
from mocapfda.simulate.walking import simulate_out_and_back, simulate_walking

CASES = {
    "overground +x": {"direction": "+x"},
    "overground -x faster": {"direction": "-x", "speed_change": 0.3},
    "overground +y slower": {"direction": "+y", "speed": 1.4, "speed_change": -0.3},
    "overground -y": {"direction": "-y", "speed": 1.0, "stride_s": 1.2},
    "overground 200 deg": {"direction": 200.0, "speed": 1.5, "stride_s": 1.0},
    "treadmill +x drift back": {"treadmill": True, "drift_m": -0.03},
    "treadmill -y drift back": {"treadmill": True, "direction": "-y", "drift_m": -0.05},
    "treadmill +y drift forward": {"treadmill": True, "direction": "+y", "drift_m": 0.04, "speed": 0.9},
    "treadmill -x": {"treadmill": True, "direction": "-x", "drift_m": -0.03, "noise_mm": 2.0},
}


def _match(found_s: np.ndarray, known_s: np.ndarray, fs: float) -> np.ndarray:
    """Errors (s) found - known; asserts a one-to-one match (edge events may be missing)."""
    d = found_s[:, None] - known_s[None, :]
    near = np.abs(d) < 0.25
    # a detection may match nothing only within 0.1 s of an end (its event lies outside the recording)
    inner = (found_s > 0.1) & (found_s < found_s.max() - 0.1) if found_s.size else found_s > 0
    assert np.all(near.sum(axis=1)[inner] == 1), "a detection matches no known event (or two)"
    assert np.all(near.sum(axis=1) <= 1)
    assert np.all(near.sum(axis=0) <= 1), "a known event is matched twice"
    # a known event is only missing if it is within a quarter stride of an end
    missed = known_s[near.sum(axis=0) == 0]
    assert np.all((missed < 0.3) | (missed > (found_s.max() + 0.3))), missed
    return d[near]


@pytest.mark.parametrize("name", list(CASES))
def test_events_match_the_simulation(name: str) -> None:
    walk = simulate_walking(seed=len(name), **CASES[name])
    ev = gait_events(walk.pelvis, walk.fs, method="zeni", **walk.feet)
    np.testing.assert_allclose(ev.direction, walk.direction, atol=0.02)
    assert ev.direction_source == ("foot swing" if walk.treadmill else "pelvis travel")
    for side in ("left", "right"):
        e_hs = _match(ev.strikes[side] / walk.fs, walk.strikes[side], walk.fs)
        e_to = _match(ev.toe_offs[side] / walk.fs, walk.toe_offs[side], walk.fs)
        assert e_hs.size >= 5 and e_to.size >= 5
        assert np.abs(e_hs).max() < 0.050
        assert np.abs(e_to).max() < 0.035


@pytest.mark.parametrize("method", METHODS)
def test_same_walk_same_events_in_every_direction_and_on_a_treadmill(method: str) -> None:
    ref = None
    for kw in (
        {"direction": "+x"},
        {"direction": "-x"},
        {"direction": "+y"},
        {"direction": "-y"},
        {"direction": 123.0},
        {"treadmill": True, "direction": "-y"},
        {"treadmill": True, "direction": "+x"},
    ):
        walk = simulate_walking(seed=5, noise_mm=0.0, **kw)
        ev = gait_events(walk.pelvis, walk.fs, method=method, **walk.feet)
        got = np.concatenate([ev.strikes["right"], ev.toe_offs["left"]])
        if ref is None:
            ref = got
        np.testing.assert_allclose(got, ref, atol=1.0)  # frames


# (strike, toe-off) |error| bounds (s) of each method on the simulation, measured on CASES: the simulated
# foot lands softly (its vertical speed eases to zero, a real heel lands at ~0.3 m/s), so the foot-velocity
# method's troughs and crests come 50-85 ms late and 80-100 ms early there; what the bounds exclude is a
# missed or extra event (half a stride, 550 ms) or a wrong direction (a third of a stride)
BOUNDS = {"zeni": (0.050, 0.035), "highpass": (0.090, 0.070), "velocity": (0.140, 0.110)}


@pytest.mark.parametrize("method", ["highpass", "velocity"])
@pytest.mark.parametrize("name", list(CASES))
def test_other_methods_match_the_simulation(name: str, method: str) -> None:
    walk = simulate_walking(seed=len(name), **CASES[name])
    ev = gait_events(walk.pelvis, walk.fs, method=method, **walk.feet)
    hs_bound, to_bound = BOUNDS[method]
    for side in ("left", "right"):
        e_hs = _match(ev.strikes[side] / walk.fs, walk.strikes[side], walk.fs)
        e_to = _match(ev.toe_offs[side] / walk.fs, walk.toe_offs[side], walk.fs)
        assert e_hs.size >= 5 and e_to.size >= 5
        assert np.abs(e_hs).max() < hs_bound, (side, e_hs)
        assert np.abs(e_to).max() < to_bound, (side, e_to)


@pytest.mark.parametrize("treadmill", [False, True])
def test_slow_gait_warns_for_the_heel_position_methods(treadmill: bool) -> None:
    """0.42 m/s, the issue's slow pathological walk: Zeni's and the high-pass rule warn, foot velocity not."""
    walk = simulate_walking(seed=8, speed=0.42, stride_s=1.6, stance=0.68, treadmill=treadmill, duration_s=12.0)
    for method in ("zeni", "highpass"):
        with pytest.warns(SlowGaitWarning, match=f"slow gait .* leg lengths per second.*method='{method}'"):
            gait_events(walk.pelvis, walk.fs, method=method, **walk.feet)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SlowGaitWarning)
        ev = gait_events(walk.pelvis, walk.fs, method="velocity", **walk.feet)
    e = _match(ev.strikes["right"] / walk.fs, walk.strikes["right"], walk.fs)
    assert e.size >= 5 and np.abs(e).max() < 0.1
    # normal speed: no warning
    normal = simulate_walking(seed=8, treadmill=treadmill)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SlowGaitWarning)
        for method in METHODS:
            gait_events(normal.pelvis, normal.fs, method=method, **normal.feet)


def test_why_both_heel_position_methods_are_warned() -> None:
    """A heel placed down (landing speed 0) or drawn back (-0.3) before contact: Zeni's and the high-pass
    strikes move earlier together (to -70..-80 ms), the foot-velocity method's error stays where it was."""
    median = {}
    for landing in (0.7, 0.0, -0.3):
        walk = simulate_walking(seed=3, duration_s=12.0, speed=0.42, stride_s=1.6, stance=0.68, landing_speed=landing)
        for method in METHODS:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", SlowGaitWarning)
                ev = gait_events(walk.pelvis, walk.fs, method=method, **walk.feet)
            e = np.concatenate([_match(ev.strikes[s] / walk.fs, walk.strikes[s], walk.fs) for s in ("left", "right")])
            median[(landing, method)] = float(np.median(e))
    for landing in (0.7, 0.0, -0.3):
        assert abs(median[(landing, "zeni")] - median[(landing, "highpass")]) < 0.005
    assert median[(-0.3, "zeni")] < median[(0.0, "zeni")] - 0.005 < median[(0.7, "zeni")] - 0.03
    assert abs(median[(-0.3, "velocity")] - median[(0.7, "velocity")]) < 0.005


@pytest.mark.parametrize("method", METHODS)
def test_out_and_back_events_per_pass(method: str) -> None:
    walk = simulate_out_and_back(pass_s=8.0, seed=4, direction=30.0)
    # the whole walk ends near its start: refused with the way out named, not read as a treadmill
    with pytest.raises(ValueError, match="2 straight passes.*gait_events_by_pass"):
        gait_events(walk.pelvis, walk.fs, method=method, **walk.feet)
    with pytest.raises(ValueError, match="2 straight passes.*gait_events_by_pass"):
        heel_contacts(walk.markers["RHEE"], walk.pelvis, walk.fs)
    found = gait_events_by_pass(walk.pelvis, walk.fs, method=method, **walk.feet)
    assert len(found) == 2
    np.testing.assert_allclose(found[0][0].direction, walk.direction, atol=0.03)
    np.testing.assert_allclose(found[1][0].direction, -walk.direction, atol=0.03)
    hs_bound, to_bound = BOUNDS[method]
    turn = (found[0][0].stop / walk.fs, found[1][0].start / walk.fs)
    assert 1.0 < turn[1] - turn[0] < 3.0  # the 1.6 s half circle, give or take the smoothing
    for ps, ev in found:
        assert ev.direction_source == "pass heading"
        for side in ("left", "right"):
            inside = walk.strikes[side][
                (walk.strikes[side] > ps.start / walk.fs) & (walk.strikes[side] < ps.stop / walk.fs)
            ]
            e = _match(ev.strikes[side] / walk.fs, inside, walk.fs)
            assert e.size >= 4 and np.abs(e).max() < hs_bound + 0.03, (side, e)


def test_straight_passes_of_a_treadmill_walk_and_refusals() -> None:
    walk = simulate_walking(seed=1, treadmill=True)
    assert straight_passes(walk.pelvis, walk.fs) == []
    with pytest.raises(ValueError, match="no straight pass found.*treadmill"):
        gait_events_by_pass(walk.pelvis, walk.fs, **walk.feet)
    one = straight_passes(simulate_walking(seed=1).pelvis, 100.0)
    assert len(one) == 1 and one[0].stop - one[0].start > 600
    with pytest.raises(ValueError, match="max_turn_deg_s must be positive"):
        straight_passes(walk.pelvis, walk.fs, max_turn_deg_s=0.0)
    with pytest.raises(ValueError, match="min_pass_s must be positive"):
        straight_passes(walk.pelvis, walk.fs, min_pass_s=-1.0)
    with pytest.raises(TypeError, match="min_pass_s must be a real number"):
        straight_passes(walk.pelvis, walk.fs, min_pass_s="2")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="at least 8 frames"):
        straight_passes(walk.pelvis[:5], walk.fs)
    with pytest.raises(ValueError, match="pass_s and radius_m must be positive"):
        simulate_out_and_back(pass_s=0.0)


def test_method_refusals() -> None:
    walk = simulate_walking(seed=0, duration_s=4.0)
    with pytest.raises(ValueError, match="method must be one of 'zeni', 'velocity', 'highpass'"):
        gait_events(walk.pelvis, walk.fs, method="oconnor", **walk.feet)
    with pytest.raises(ValueError, match="method='velocity' needs left_toe as well as left_heel"):
        gait_events(walk.pelvis, walk.fs, method="velocity", left_heel=walk.markers["LHEE"])
    # heel alone is enough for the other two
    for method in ("zeni", "highpass"):
        ev = gait_events(walk.pelvis, walk.fs, method=method, right_heel=walk.markers["RHEE"])
        assert ev.strikes["right"].size >= 3 and "right" not in ev.toe_offs


def test_heel_contacts_on_the_treadmill_and_batch() -> None:
    walk = simulate_walking(seed=2, treadmill=True, direction="-x", drift_m=-0.03)
    one = heel_contacts(walk.markers["RHEE"], walk.pelvis, walk.fs)
    _match(one / walk.fs, walk.strikes["right"], walk.fs)
    # given the direction, the same
    np.testing.assert_allclose(
        heel_contacts(walk.markers["RHEE"], walk.pelvis, walk.fs, direction=[-1, 0, 0]), one, atol=0.05
    )


def test_labelled_events_are_sorted_c3d_words() -> None:
    walk = simulate_walking(seed=1, duration_s=5.0)
    ev = gait_events(walk.pelvis, walk.fs, **walk.feet)
    rows = ev.labelled()
    times = [r[0] for r in rows]
    assert times == sorted(times)
    assert {r[1] for r in rows} == {"Left", "Right"} and {r[2] for r in rows} == {"Foot Strike", "Foot Off"}
    assert len(rows) == sum(v.size for v in ev.strikes.values()) + sum(v.size for v in ev.toe_offs.values())


# ---------------------------------------------------------------- refusals


def _symmetric_treadmill(n: int = 1000, fs: float = 100.0):
    """Feet swinging sinusoidally about a still pelvis: forward and back look alike."""
    t = np.arange(n) / fs
    pelvis = np.column_stack([0 * t, 0 * t, 0 * t + 1.0])
    lead = 0.3 * np.sin(2 * np.pi * t / 1.1)
    right = pelvis + np.column_stack([lead, 0 * t - 0.1, 0 * t - 0.9])
    left = pelvis + np.column_stack([-lead, 0 * t + 0.1, 0 * t - 0.9])
    return pelvis, left, right, fs


def test_ambiguous_direction_asks_for_direction() -> None:
    pelvis, left, right, fs = _symmetric_treadmill()
    with pytest.raises(ValueError, match="cannot tell the direction.*pass direction="):
        gait_events(pelvis, fs, left_heel=left, right_heel=right)
    with pytest.raises(ValueError, match="cannot tell the direction.*pass direction="):
        heel_contacts(right, pelvis, fs)
    with pytest.raises(ValueError, match="forward and backward swings look alike"):
        walking_direction(pelvis, left, right)
    # told, it works: strikes at the maxima of the lead
    ev = gait_events(pelvis, fs, left_heel=left, right_heel=right, direction=[1, 0, 0], method="zeni")
    np.testing.assert_allclose(ev.strikes["right"][:3] / fs, 0.275 + 1.1 * np.arange(3), atol=0.01)
    assert ev.direction_source == "given"


def test_walking_backwards_is_ambiguous() -> None:
    walk = simulate_walking(seed=3, direction="+x")
    flip = np.array([-1.0, 1.0, 1.0])
    # mirror the feet's motion about the pelvis but keep the pelvis' travel: feet swing "the other way"
    feet = {k: (v - walk.pelvis) * flip + walk.pelvis for k, v in walk.feet.items()}
    with pytest.raises(ValueError, match="walking backwards"):
        gait_events(walk.pelvis, walk.fs, **feet)


def test_zero_and_vertical_direction() -> None:
    walk = simulate_walking(seed=0, duration_s=4.0)
    with pytest.raises(ValueError, match=r"direction is zero \(\[0, 0, 0\]\)"):
        gait_events(walk.pelvis, walk.fs, **walk.feet, direction=[0, 0, 0])
    with pytest.raises(ValueError, match="direction is zero"):
        heel_contacts(walk.markers["RHEE"], walk.pelvis, walk.fs, direction=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="is vertical"):
        progression_signal(walk.markers["RHEE"], walk.pelvis, direction=[0, 0, 2])
    with pytest.raises(ValueError, match="3-vector"):
        gait_events(walk.pelvis, walk.fs, **walk.feet, direction=[1, 0])


def test_still_feet_cannot_give_a_direction() -> None:
    pelvis = np.tile([0.0, 0.0, 1.0], (300, 1))
    with pytest.raises(ValueError, match="does not travel and the feet do not move relative to it"):
        heel_contacts(pelvis + [0.1, 0, -0.9], pelvis, 100.0)


def test_noise_is_not_walking() -> None:
    rng = np.random.default_rng(0)
    pelvis = np.tile([0.0, 0.0, 1.0], (1000, 1)) + rng.normal(0, 0.001, (1000, 3))
    heel = pelvis + [0.1, 0.0, -0.9] + rng.normal(0, 0.01, (1000, 3))
    with pytest.raises(ImplausibleEventsError, match="do not look like walking"):
        heel_contacts(heel, pelvis, 100.0, direction=[1, 0, 0])


def test_feet_in_phase_are_not_walking() -> None:
    """Both feet moving together (a hop, a jump): refused with the antiphase check named."""
    walk = simulate_walking(seed=4)
    feet = dict(walk.feet)
    feet["left_heel"] = walk.markers["RHEE"] + [0.0, 0.18, 0.0]
    feet["left_toe"] = walk.markers["RTOE"] + [0.0, 0.18, 0.0]
    with pytest.raises(ImplausibleEventsError, match="antiphase"):
        gait_events(walk.pelvis, walk.fs, **feet)


def test_check_names_each_failure() -> None:
    d, good = np.array([1.0, 0, 0]), {"right": 0.95, "left": 0.95}
    hs = np.array([10.0, 120.0, 230.0, 340.0])
    to = hs[:-1] + 66.0
    check_gait_events(GaitEvents({"right": hs}, {"right": to}, 100.0, d, "given", good))
    cases = [
        ({"right": hs}, {"right": to[:1]}, good, "do not alternate"),
        ({"right": hs}, {"right": hs[:-1] + 10.0}, good, r"toe-off at \[9, 9, 9\] % of the stride"),
        ({"right": hs * 4}, {}, good, "outside the human range"),
        ({"right": np.array([10.0, 120.0, 230.0, 420.0])}, {}, good, "irregular strides"),
        ({"right": hs}, {}, {"right": 0.1}, "does not repeat"),
        ({"right": hs[:1]}, {}, good, "fewer than two heel strikes"),
        ({"right": hs, "left": hs + 5.0}, {}, good, r"left heel strikes at \[5, 5, 5\] % of the right stride"),
        (
            {"right": hs, "left": np.array([40.0, 60.0, 300.0])},
            {},
            good,
            "left and right heel strikes do not alternate",
        ),
    ]
    for strikes, offs, periodicity, pattern in cases:
        with pytest.raises(ImplausibleEventsError, match=pattern):
            check_gait_events(GaitEvents(strikes, offs, 100.0, d, "given", periodicity))


def test_bad_arguments() -> None:
    walk = simulate_walking(seed=0, duration_s=3.0)
    with pytest.raises(ValueError, match="at least one heel"):
        gait_events(walk.pelvis, walk.fs, right_toe=walk.markers["RTOE"])
    with pytest.raises(ValueError, match="right_toe given without right_heel"):
        gait_events(walk.pelvis, walk.fs, left_heel=walk.markers["LHEE"], right_toe=walk.markers["RTOE"])
    with pytest.raises(ValueError, match="left_heel has shape"):
        gait_events(walk.pelvis, walk.fs, left_heel=walk.markers["LHEE"][:-1])
    with pytest.raises(ValueError, match="positive sampling rate"):
        gait_events(walk.pelvis, -1.0, **walk.feet)
    with pytest.raises(ValueError, match="smooth_hz"):
        gait_events(walk.pelvis, walk.fs, **walk.feet, smooth_hz=80.0)
    with pytest.raises(TypeError, match="at least one foot marker"):
        walking_direction(walk.pelvis)
    with pytest.raises(ValueError, match="stance must be"):
        simulate_walking(stance=0.9)
    with pytest.raises(ValueError, match="direction must be one of"):
        simulate_walking(direction="north")


def test_same_seed_same_walk() -> None:
    a, b = simulate_walking(seed=9), simulate_walking(seed=9)
    np.testing.assert_array_equal(a.markers["RHEE"], b.markers["RHEE"])
    np.testing.assert_array_equal(a.strikes["left"], b.strikes["left"])
    assert not np.array_equal(a.markers["RHEE"], simulate_walking(seed=10).markers["RHEE"])


@pytest.mark.parametrize("module", [mocapfda.gait_events, mocapfda.simulate.walking])
def test_doctests(module) -> None:
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0
