"""Force plates against independent computations: ezc3d's own extraction (types 2 and 4, where it holds),
Kistler BioWare's own export of the same trials (type 3), and physics (centre of pressure on the plate,
mean vertical force = body weight over whole strides, nothing in flight); contacts and feet; every refusal.

Files: ``tests/data/real/`` (README.md there): two Vicon files with type 2 plates, two Kistler BioWare
files with type 3 plates and BioWare's ``.txt`` export beside them; type 4 and a REAL-typed TYPE
parameter are made from the Vicon treadmill file here.
"""

from __future__ import annotations

import struct
import warnings
from pathlib import Path

import numpy as np
import pytest

from mocapfda.io import (
    Contact,
    ForcePlate,
    ForcePlateWarning,
    assign_feet,
    plate_contacts,
    plate_wrench,
    read_force_plates,
    write_c3d,
)

ezc3d = pytest.importorskip("ezc3d")

DATA = Path(__file__).parent / "data" / "real"
TREADMILL = DATA / "treadmill_events.c3d"
CMJ = DATA / "vicon_CMJ_kinem_kinet_emg.c3d"
KISTLER = {"kistler_COP": 1, "kistler_DJ_2plates": 2}


def _same(a: ForcePlate, b: ForcePlate, atol_n: float = 1e-9, atol_m: float = 1e-9) -> None:
    for name, tol in (("force", atol_n), ("moment", atol_n), ("free_moment", atol_n), ("cop", atol_m)):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        np.testing.assert_array_equal(np.isnan(x), np.isnan(y), err_msg=name)
        np.testing.assert_allclose(np.nan_to_num(x), np.nan_to_num(y), rtol=0, atol=tol, err_msg=name)
    np.testing.assert_allclose(a.corners, b.corners, atol=1e-12)
    np.testing.assert_allclose(a.origin, b.origin, atol=1e-12)


@pytest.mark.parametrize("path", [TREADMILL, CMJ], ids=["treadmill", "cmj"])
def test_type2_agrees_with_ezc3d(path: Path) -> None:
    ours = read_force_plates(path, engine="mocapfda")
    theirs = read_force_plates(path, engine="ezc3d")
    assert len(ours) == len(theirs) == 2
    assert [p.engine for p in ours] == ["mocapfda"] * 2 and [p.engine for p in theirs] == ["ezc3d"] * 2
    for a, b in zip(ours, theirs):
        assert a.type == 2 and a.rate == b.rate
        _same(a, b, atol_n=1e-9, atol_m=1e-12)
    assert [p.engine for p in read_force_plates(path)] == ["ezc3d"] * 2  # auto: ezc3d holds here


def _type4_copy(src: Path, dst: Path, seed: int) -> np.ndarray:
    """The treadmill file with its six channels per plate replaced by raw ones and a CAL_MATRIX (type 4)."""
    c = ezc3d.c3d(str(src))
    rng = np.random.default_rng(seed)
    cal = np.eye(6) + 0.2 * rng.standard_normal((6, 6))  # not symmetric: a transposed reading would show
    analogs = c["data"]["analogs"].copy()
    for k in range(2):
        rows = np.arange(6) + 6 * k
        analogs[0, rows] = np.linalg.solve(cal, analogs[0, rows])
    c["data"]["analogs"] = analogs
    c["parameters"]["FORCE_PLATFORM"]["TYPE"]["value"] = np.array([4, 4])
    c["parameters"]["FORCE_PLATFORM"]["CAL_MATRIX"]["value"] = np.stack([cal, cal], axis=-1)
    c.write(str(dst))
    return cal


def test_type4_calibration_matrix(tmp_path: Path) -> None:
    dst = tmp_path / "type4.c3d"
    _type4_copy(TREADMILL, dst, seed=3)
    reference = read_force_plates(TREADMILL, engine="mocapfda")
    for engine in ("mocapfda", "ezc3d"):
        plates = read_force_plates(dst, engine=engine)
        assert [p.type for p in plates] == [4, 4]
        for a, b in zip(plates, reference):
            # the raw channels are stored as float32: 1e-7 of ~600 N and ~1e5 N mm
            _same(a, b, atol_n=0.05, atol_m=1e-5)


def _float_type_copy(src: Path, dst: Path) -> None:
    """Copy of a C3D file whose FORCE_PLATFORM:TYPE is stored as REAL (float32) instead of INT.

    The parameter grows by two bytes per plate; as many bytes of the zero padding at the end of the
    parameter section go, so every other offset stays.
    """
    b = bytearray(src.read_bytes())
    start = (b[0] - 1) * 512
    end = start + b[start + 2] * 512
    i, groups = start + 4, {}
    while True:
        nlen = struct.unpack("<b", b[i : i + 1])[0]
        if nlen == 0:
            break
        gid = struct.unpack("<b", b[i + 1 : i + 2])[0]
        name = b[i + 2 : i + 2 + abs(nlen)].decode()
        j = i + 2 + abs(nlen)
        offset = struct.unpack("<h", b[j : j + 2])[0]
        if gid < 0:
            groups[-gid] = name
        elif groups.get(gid) == "FORCE_PLATFORM" and name == "TYPE":
            k = j + 2
            assert b[k] == 2  # INT
            ndim = b[k + 1]
            n = int(np.prod(list(b[k + 2 : k + 2 + ndim])))
            d0 = k + 2 + ndim
            values = struct.unpack(f"<{n}h", b[d0 : d0 + 2 * n])
            new = struct.pack(f"<{n}f", *map(float, values))
            extra = len(new) - 2 * n
            assert not any(b[end - extra : end])
            b[k] = 4  # REAL
            b[j : j + 2] = struct.pack("<h", offset + extra)
            b[d0 : d0 + 2 * n] = new
            del b[end : end + extra]
            break
        if offset == 0:
            break
        i = j + offset
    dst.write_bytes(bytes(b))


def test_real_typed_type_parameter_falls_back_from_ezc3d(tmp_path: Path) -> None:
    """The issue's file: ezc3d refuses the plates ("TYPE parameter is not an INT"); auto computes here."""
    dst = tmp_path / "real_type.c3d"
    _float_type_copy(TREADMILL, dst)
    assert ezc3d.c3d(str(dst))["parameters"]["FORCE_PLATFORM"]["TYPE"]["type"] == 4
    with pytest.raises(Exception, match="TYPE parameter is not an INT"):
        ezc3d.c3d(str(dst), extract_forceplat_data=True)
    with pytest.raises(ValueError, match="ezc3d cannot extract the force plates.*engine='mocapfda'"):
        read_force_plates(dst, engine="ezc3d")
    plates = read_force_plates(dst)
    assert [p.engine for p in plates] == ["mocapfda"] * 2
    for a, b in zip(plates, read_force_plates(TREADMILL, engine="ezc3d")):
        _same(a, b, atol_n=1e-9, atol_m=1e-12)


def _bioware(name: str) -> np.ndarray:
    """Kistler BioWare's export: time, then per plate Fx Fy Fz Fx12 Fx34 Fy14 Fy23 Fz1-4 Mx My Mz Tz Ax Ay."""
    return np.loadtxt(DATA / f"{name}.txt", skiprows=19)


@pytest.mark.parametrize("name", list(KISTLER))
def test_type3_agrees_with_kistler_bioware(name: str) -> None:
    txt = _bioware(name)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plates = read_force_plates(DATA / f"{name}.c3d")
    assert len(plates) == KISTLER[name]
    assert all(p.engine == "mocapfda" and p.type == 3 for p in plates)  # auto: ezc3d does not hold on type 3
    swapped = [w for w in caught if issubclass(w.category, ForcePlateWarning)]
    # kistler_DJ_2plates lists plate 2's corners 3 and 4 the other way round
    assert len(swapped) == (1 if name == "kistler_DJ_2plates" else 0)
    if swapped:
        assert "force plate 2: corners 3 and 4 look swapped" in str(swapped[0].message)
    for k, plate in enumerate(plates):
        ref = txt[:, 1 + 17 * k : 18 + 17 * k]
        step = round(plate.rate * (txt[1, 0] - txt[0, 0]))  # kistler_COP's export is at 50 Hz
        x = plate.corners[0] - plate.corners[1]
        x /= np.linalg.norm(x)
        z = np.array([0.0, 0.0, 1.0]) if plate.vertical[::step].mean() > 0 else np.array([0.0, 0.0, -1.0])
        rot = np.column_stack([x, np.cross(z, x), z])  # plate axes (x from corner 2 to 1, z vertical)
        force = plate.force[::step][: len(ref)] @ rot
        cop = (plate.cop[::step][: len(ref)] - plate.corners.mean(axis=0)) @ rot
        loaded = ref[:, 2] > 100.0
        assert loaded.sum() > 300
        np.testing.assert_allclose(force[loaded], ref[loaded, :3], atol=0.5)  # N
        err = np.abs(cop[loaded, :2] - ref[loaded, 15:17]) * 1000.0  # mm
        assert np.median(err) < 0.2 and err.max() < 7.0, (np.median(err), err.max())
        np.testing.assert_allclose(plate.free_moment[::step][: len(ref)][loaded] @ z, ref[loaded, 14], atol=0.2)


def test_ezc3d_on_type3_is_not_what_bioware_says() -> None:
    """Why auto computes type 3 here: ezc3d takes the millimetre plate positions of these files as metres."""
    theirs = read_force_plates(DATA / "kistler_COP.c3d", engine="ezc3d")[0]
    ours = read_force_plates(DATA / "kistler_COP.c3d", engine="mocapfda")[0]
    np.testing.assert_allclose(theirs.force, ours.force, atol=1e-9)  # the forces agree ...
    assert np.nanmax(np.abs(theirs.cop - ours.cop)) > 1.0  # ... the centre of pressure is metres off


@pytest.mark.parametrize("path", [TREADMILL, CMJ, DATA / "kistler_COP.c3d"], ids=["treadmill", "cmj", "kistler"])
def test_centre_of_pressure_is_on_the_plate(path: Path) -> None:
    for plate in read_force_plates(path):
        loaded = plate.vertical > 100.0
        if not loaded.any():
            continue
        cop = plate.cop[loaded]
        lo, hi = plate.corners.min(axis=0), plate.corners.max(axis=0)
        assert np.all((cop[:, :2] >= lo[:2] - 1e-9) & (cop[:, :2] <= hi[:2] + 1e-9))
        np.testing.assert_allclose(cop[:, 2], plate.corners[:, 2].mean(), atol=1e-12)  # on the surface
        assert np.isnan(plate.cop[np.abs(plate.vertical) < 20.0]).all()


def test_mean_vertical_force_over_strides_is_body_weight() -> None:
    """Newton over whole strides: the mean ground reaction is the weight (PROCESSING:Bodymass 55.3 kg)."""
    c = ezc3d.c3d(str(TREADMILL))
    mass = float(c["parameters"]["PROCESSING"]["Bodymass"]["value"][0])
    first = int(c["header"]["points"]["first_frame"])
    plates = read_force_plates(TREADMILL)
    total = plates[0].vertical + plates[1].vertical
    times = np.asarray(c["parameters"]["EVENT"]["TIMES"]["value"])[1]
    labels = c["parameters"]["EVENT"]["LABELS"]["value"]
    contexts = c["parameters"]["EVENT"]["CONTEXTS"]["value"]
    strikes = np.sort([t for t, lab, ctx in zip(times, labels, contexts) if lab == "Foot Strike" and ctx == "Left"])
    a, b = (round((t * 100 - first) * 10) for t in (strikes[0], strikes[-1]))  # analog samples at 1 kHz
    assert abs(total[a:b].mean() / (mass * 9.81) - 1.0) < 0.03
    assert 0.7 < total[a:b].min() / (mass * 9.81) and total[a:b].max() / (mass * 9.81) < 1.5


def test_countermovement_jump_weight_then_flight() -> None:
    plates = read_force_plates(CMJ)
    total = plates[0].vertical + plates[1].vertical
    still = total[:1000]  # half a second of quiet standing (2 kHz)
    assert still.std() < 0.05 * still.mean() and 400 < still.mean() < 1500
    flight = total < 20.0
    assert 0.03 < flight.mean() < 0.2  # in the air for a few hundred ms
    assert np.abs(total[flight]).max() < 50.0


def _plate(fz: np.ndarray, rate: float = 1000.0, cop: np.ndarray | None = None) -> ForcePlate:
    z = np.zeros((fz.size, 3))
    force = np.column_stack([0 * fz, 0 * fz, fz])
    return ForcePlate(0, 2, rate, np.zeros((4, 3)), np.zeros(3), force, z, z if cop is None else cop, z, "mocapfda")


def test_contacts_with_hysteresis_on_constructed_forces() -> None:
    rate = 1000.0
    t = np.arange(4000) / rate
    fz = np.zeros_like(t)
    for on, off in ((0.5, 1.2), (2.0, 2.6)):
        inside = (t > on) & (t < off)
        fz[inside] = 700.0 * np.sin(np.pi * (t[inside] - on) / (off - on))
    expected = [(0.5 + 0.7 * np.arcsin(20 / 700) / np.pi, 1.2 - 0.7 * np.arcsin(20 / 700) / np.pi)]
    expected.append((2.0 + 0.6 * np.arcsin(20 / 700) / np.pi, 2.6 - 0.6 * np.arcsin(20 / 700) / np.pi))
    fz[3000:3010] = 15.0  # a 10 ms touch: dropped (min_duration_s)
    found = plate_contacts(_plate(fz))
    assert len(found) == 2
    for c, (on, off) in zip(found, expected):
        assert abs(c.on - on) < 2e-4 and abs(c.off - off) < 2e-4
        assert 690 < c.peak_n <= 700
    # a contact under way at the start or the end is not reported (its edge is unseen)
    assert len(plate_contacts(_plate(fz[700:]))) == 1
    assert len(plate_contacts(_plate(fz[:2300]))) == 1
    # hysteresis: a dip to 15 N (between release 10 N and threshold 20 N) does not end the contact
    dip = fz.copy()
    dip[700:720] = 15.0
    assert len(plate_contacts(_plate(dip))) == 2
    dip[700:720] = 5.0  # below release: two contacts
    assert len(plate_contacts(_plate(dip))) == 3


def test_feet_on_the_treadmill_belts() -> None:
    """Plate 1 is the left belt, plate 2 the right one: each contact goes to the foot over it."""
    c = ezc3d.c3d(str(TREADMILL))
    labels = c["parameters"]["POINT"]["LABELS"]["value"]
    pts = c["data"]["points"][:3].transpose(2, 1, 0) / 1000.0
    m = {n: pts[:, k] for k, n in enumerate(labels)}
    plates = read_force_plates(TREADMILL)
    contacts = [k for p in plates for k in plate_contacts(p)]
    assert len(contacts) >= 16
    feet = {"left": 0.5 * (m["LHEE"] + m["LMT2"]), "right": 0.5 * (m["RHEE"] + m["RMT2"])}
    assigned = assign_feet(contacts, plates, feet, 100.0)
    assert [k.foot for k in assigned] == ["left" if k.plate == 0 else "right" for k in assigned]
    assert np.median([k.distance_m for k in assigned]) < 0.06


def test_refusals(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no such file"):
        read_force_plates(tmp_path / "missing.c3d")
    with pytest.raises(ValueError, match="engine must be"):
        read_force_plates(TREADMILL, engine="btk")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="cop_threshold_n must be >= 0"):
        read_force_plates(TREADMILL, cop_threshold_n=-1.0)
    with pytest.raises(TypeError, match="cop_threshold_n must be a real number"):
        read_force_plates(TREADMILL, cop_threshold_n="20")  # type: ignore[arg-type]
    bad = tmp_path / "bad.c3d"
    bad.write_bytes(b"not a c3d file at all" * 40)
    with pytest.raises(ValueError, match="cannot read as C3D"):
        read_force_plates(bad)
    # a file without force plates has none
    markers = write_c3d(tmp_path / "markers.c3d", {"A": np.zeros((10, 3)) + 0.1}, 100.0)
    assert read_force_plates(markers) == ()
    corners = np.array([[0.2, 0.3, 0], [-0.2, 0.3, 0], [-0.2, -0.3, 0], [0.2, -0.3, 0]], dtype=float)
    w = np.zeros((6, 5))
    with pytest.raises(ValueError, match=r"wrench must have shape \(6, n_samples\)"):
        plate_wrench(np.zeros((5, 5)), corners, np.zeros(3))
    with pytest.raises(ValueError, match=r"corners must have shape \(4, 3\)"):
        plate_wrench(w, corners[:3], np.zeros(3))
    with pytest.raises(ValueError, match="origin must be a 3-vector"):
        plate_wrench(w, corners, np.zeros(2))
    with pytest.raises(ValueError, match="corners 1 and 2 coincide"):
        plate_wrench(w, np.zeros((4, 3)), np.zeros(3))
    skew = corners.copy()
    skew[2:, 0] += 0.1  # a parallelogram
    with pytest.raises(ValueError, match="corners are not a rectangle"):
        plate_wrench(w, skew, np.zeros(3))
    with pytest.raises(TypeError, match="wrench is complex"):
        plate_wrench(w + 1j, corners, np.zeros(3))
    plate = _plate(np.zeros(100))
    with pytest.raises(TypeError, match="plate must be a ForcePlate"):
        plate_contacts("plate")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="release_n <= threshold_n"):
        plate_contacts(plate, threshold_n=20.0, release_n=30.0)
    with pytest.raises(ValueError, match="min_duration_s must be >= 0"):
        plate_contacts(plate, min_duration_s=-0.1)
    with pytest.raises(ValueError, match="positive sampling rate"):
        assign_feet([], [plate], {"left": np.zeros((10, 3))}, 0.0)
    with pytest.raises(ValueError, match="feet is empty"):
        assign_feet([], [plate], {}, 100.0)
    with pytest.raises(ValueError, match=r"feet\['left'\] must have shape"):
        assign_feet([], [plate], {"left": np.zeros((10, 2))}, 100.0)
    with pytest.raises(ValueError, match="contact on plate 3"):
        assign_feet([Contact(3, 0.1, 0.5, 600.0)], [plate], {"left": np.zeros((10, 3))}, 100.0)


def test_plate_wrench_constructed_load() -> None:
    """A known point load: vertical 700 N and a horizontal 100 N at (x0, y0) on the surface, 40 mm above the
    transducer; the moments it makes about the transducer give back the point, the force and the free moment."""
    corners = np.array([[0.2, 0.3, 0], [-0.2, 0.3, 0], [-0.2, -0.3, 0], [0.2, -0.3, 0]], dtype=float)
    corners[:, :2] += [1.0, 2.0]  # plate axes = lab axes (z up here), centre at (1, 2, 0)
    origin = np.array([0.01, -0.02, 0.04])  # surface centre -> transducer, plate axes
    x0, y0, tz = 0.05, -0.12, 3.0
    f = np.array([100.0, -40.0, 700.0])
    r = np.array([x0, y0, 0.0]) - origin  # load point from the transducer origin
    m = np.cross(r, f) + [0.0, 0.0, tz]
    force, moment, cop, free = plate_wrench(np.concatenate([f, m])[:, None], corners, origin)
    np.testing.assert_allclose(force[0], f, atol=1e-12)
    np.testing.assert_allclose(cop[0], [1.0 + x0, 2.0 + y0, 0.0], atol=1e-12)
    np.testing.assert_allclose(free[0], [0.0, 0.0, tz], atol=1e-12)
    np.testing.assert_allclose(moment[0], np.cross([x0, y0, 0.0], f) + [0, 0, tz], atol=1e-12)


def test_doctests() -> None:
    import doctest

    import mocapfda.io._forceplates as module

    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0
