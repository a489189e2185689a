"""Force plates of a C3D file: forces, moments and centre of pressure in the laboratory frame; foot contacts.

What is read
------------
The C3D ``FORCE_PLATFORM`` group (``USED``, ``TYPE``, ``CORNERS``,
``ORIGIN``, ``CHANNEL``, ``CAL_MATRIX``) and the analog channels it points
to (``ANALOG`` values as ezc3d returns them, i.e. with ``SCALE``, ``GEN_SCALE``
and ``OFFSET`` applied: the Kistler files' forces then match BioWare's).  Types:

* **2** (AMTI-like, six channels ``Fx Fy Fz Mx My Mz`` in the plate's axes,
  moments about the transducer origin);
* **4** (as type 2 but six raw channels, turned into forces and moments by
  the 6 x 6 ``CAL_MATRIX``: ``[F; M] = C @ channels``);
* **3** (Kistler-like, eight channels ``fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4``;
  ``ORIGIN`` holds the sensor offsets ``a``, ``b`` and ``az0``): ``Fx = fx12 +
  fx34``, ``Fy = fy14 + fy23``, ``Fz = fz1 + ... + fz4``, ``Mx = b (fz1 + fz2
  - fz3 - fz4)``, ``My = a (-fz1 + fz2 + fz3 - fz4)``, ``Mz = b (-fx12 + fx34)
  + a (fy14 - fy23)`` (Kistler's formulas, sensors 1-4 in the plate's
  quadrants +x+y, -x+y, -x-y, +x-y).

Conventions (the C3D format's; checked against ezc3d's own extraction on the
two Vicon recordings of the tests, to 1e-9 N, and against Kistler BioWare's
export on the two Kistler ones):

* the plate's axes from its corners (corner k in quadrant k of the plate):
  x along corner 2 -> 1, y along corner 4 -> 1, z = x cross y (downwards on
  the Vicon files, upwards on the Kistler ones);
* ``ORIGIN`` is the vector from the centre of the plate's top surface to the
  transducer origin, in plate axes; for type 3 it is ``(a, b, az0)``, the
  sensors' offsets, and the moments of Kistler's formulas are about the
  centre of the sensors' plane, ``|az0|`` below the surface (its sign differs
  between exporters, so only its size is used);
* the centre of pressure on the top surface, in plate axes relative to the
  transducer origin: ``x = (-My - oz Fx) / Fz``, ``y = (Mx - oz Fy) / Fz``;
  the free moment ``Tz = Mz - (x Fy - y Fx)``.

Outputs are SI (N, N m, m) in the laboratory axes of the file; ``force`` is
what the channels give turned into the laboratory frame, for the usual plates
the ground reaction on the subject (vertical component positive, about body
weight in stance); ``moment`` is about the centre of the plate's surface.
The centre of pressure is NaN where the vertical force is below
``cop_threshold_n`` (20 N by default, Vicon's), where it is numerically
meaningless.

ezc3d and where it fails
------------------------
``read_force_plates(..., engine="auto")`` uses ezc3d's extraction
(``ezc3d.c3d(path, extract_forceplat_data=True)``) and falls back to this
module's own computation where ezc3d refuses the file: ezc3d 1.7.2 raises
``"TYPE parameter is not an INT"`` when ``FORCE_PLATFORM:TYPE`` is stored as
floating point (some exporters write every parameter as REAL).  ``"auto"``
also computes here, without asking ezc3d, for type 3 plates and for files
without ``POINT:UNITS``: on the Kistler BioWare files of the tests
(``kistler_COP.c3d``, ``kistler_DJ_2plates.c3d``: type 3, no points) ezc3d
takes the plate positions as metres although they are millimetres, and even
in consistent units its centre of pressure has the opposite sign and a
different ``az0`` from BioWare's own export, which this module's matches to
0.1 mm (median).  ``engine="mocapfda"`` always computes here (the tests
compare both engines where ezc3d holds: the Vicon type 2 files, and a type 4
copy of one); ``engine="ezc3d"`` never falls back.

``FORCE_PLATFORM:ZERO`` (baseline frames) is not applied, as neither ezc3d
nor Kistler BioWare applies it (biomdp's ``kistler_CMJ_1plate.c3d``, not kept
in the tests, has ``ZERO = [1, 10]`` and, in BioWare's export, body weight on
the plate from its first sample).

Contacts
--------
:func:`plate_contacts` finds each contact on one plate from its vertical
force with hysteresis: a contact starts where the force rises above
``threshold_n`` (20 N) and ends where it falls below ``release_n`` (10 N), and
lasts at least ``min_duration_s`` (50 ms; shorter blips are noise or a
touch).  Onset and offset are the crossings of ``threshold_n``, refined
linearly between the two samples around them.  :func:`assign_feet`
gives each contact to the foot whose marker is nearest (horizontally) to the
centre of pressure at mid-contact.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mocapfda._validate import real_array, real_number

__all__ = [
    "Contact",
    "ForcePlate",
    "ForcePlateWarning",
    "assign_feet",
    "plate_contacts",
    "plate_wrench",
    "read_force_plates",
]

#: metres per unit of the FORCE_PLATFORM positions (POINT:UNITS)
_LENGTH = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
_MOMENT = {"nmm": 1e-3, "n.mm": 1e-3, "nm": 1.0, "n.m": 1.0, "ncm": 1e-2}


@dataclass(frozen=True)
class ForcePlate:
    """One force plate's outputs in the laboratory frame (SI units).

    Attributes
    ----------
    index : int
        0-based number of the plate in ``FORCE_PLATFORM``.
    type : int
        C3D plate type (2, 3 or 4).
    rate : float
        Analog sampling rate (Hz); sample ``j`` is at ``j / rate`` s from the
        first point frame.
    corners : ndarray (4, 3)
        Corners in the laboratory (m), in the file's order.
    origin : ndarray (3,)
        ``FORCE_PLATFORM:ORIGIN`` in plate axes (m).
    force : ndarray (n_samples, 3)
        Force (N), laboratory axes.
    moment : ndarray (n_samples, 3)
        Moment about the centre of the plate's surface (N m), laboratory axes.
    cop : ndarray (n_samples, 3)
        Centre of pressure (m), laboratory; NaN where the vertical force is
        below the threshold.
    free_moment : ndarray (n_samples, 3)
        Free moment about the vertical through the centre of pressure (N m),
        laboratory axes (only its plate-normal component is non-zero).
    engine : {"ezc3d", "mocapfda"}
        Which computation produced the values.
    """

    index: int
    type: int
    rate: float
    corners: NDArray[np.float64]
    origin: NDArray[np.float64]
    force: NDArray[np.float64]
    moment: NDArray[np.float64]
    cop: NDArray[np.float64]
    free_moment: NDArray[np.float64]
    engine: str

    @property
    def time(self) -> NDArray[np.float64]:
        """Seconds from the first point frame, one per analog sample."""
        return np.arange(self.force.shape[0]) / self.rate

    @property
    def vertical(self) -> NDArray[np.float64]:
        """Vertical force (N): the laboratory Z component (Z up)."""
        return self.force[:, 2]


@dataclass(frozen=True)
class Contact:
    """One foot contact on one plate.

    Attributes
    ----------
    plate : int
    on, off : float
        Seconds from the first point frame (threshold crossings, linearly
        interpolated between analog samples).
    peak_n : float
        Largest vertical force during the contact (N).
    foot : str or None
        Set by :func:`assign_feet` (``"left"``, ``"right"``...), else None.
    distance_m : float
        Horizontal distance from the centre of pressure at mid-contact to
        the assigned foot's marker (NaN before assignment).
    """

    plate: int
    on: float
    off: float
    peak_n: float
    foot: str | None = None
    distance_m: float = float("nan")


class ForcePlateWarning(UserWarning):
    """A force plate's parameters needed a repair (e.g. its corners listed out of quadrant order)."""


def _plate_axes(corners: NDArray[np.float64], name: str = "force plate") -> NDArray[np.float64]:
    """Rotation whose columns are the plate's x, y, z axes in the laboratory (from the corner order).

    Corner k lies in the plate's quadrant k (+x+y, -x+y, -x-y, +x-y), so x runs
    from corner 2 to 1 and y from corner 4 to 1.  Some exporters list corners
    3 and 4 the other way round (Kistler BioWare's second plate in
    ``kistler_DJ_2plates.c3d``): then corner 3 -> 1 is the perpendicular side,
    it is used, with a :class:`ForcePlateWarning`.
    """
    x = corners[0] - corners[1]
    nx = np.linalg.norm(x)
    if not nx > 0:
        raise ValueError(f"{name}: corners 1 and 2 coincide; FORCE_PLATFORM:CORNERS must describe a rectangle")
    x = x / nx
    y = None
    for k, label in ((3, None), (2, "3 and 4 look swapped")):
        side = corners[0] - corners[k]
        ns = np.linalg.norm(side)
        if ns > 0 and abs(float(side @ x)) < 0.01 * ns:
            y = side / ns
            if label is not None:
                warnings.warn(
                    f"{name}: corners {label} (corner 4 -> 1 is not perpendicular to 2 -> 1, corner 3 -> 1 is); "
                    "the plate's y axis is taken along corner 3 -> 1",
                    ForcePlateWarning,
                    stacklevel=4,
                )
            break
    if y is None:
        raise ValueError(
            f"{name}: corners are not a rectangle (no side from corner 1 is perpendicular to corner 2 -> 1); "
            "check FORCE_PLATFORM:CORNERS"
        )
    z = np.cross(x, y)
    return np.column_stack([x, np.cross(z, x), z])


def _type3_wrench(ch: NDArray[np.float64], origin: NDArray[np.float64]) -> NDArray[np.float64]:
    """Kistler's eight channels (8, n) -> Fx Fy Fz Mx My Mz (6, n) about the sensors' plane centre."""
    fx12, fx34, fy14, fy23, fz1, fz2, fz3, fz4 = ch
    a, b = abs(origin[0]), abs(origin[1])
    return np.stack(
        [
            fx12 + fx34,
            fy14 + fy23,
            fz1 + fz2 + fz3 + fz4,
            b * (fz1 + fz2 - fz3 - fz4),
            a * (-fz1 + fz2 + fz3 - fz4),
            b * (-fx12 + fx34) + a * (fy14 - fy23),
        ]
    )


def plate_wrench(
    wrench: ArrayLike,
    corners: ArrayLike,
    origin: ArrayLike,
    *,
    cop_threshold: float = 20.0,
    name: str = "force plate",
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Plate-axes forces and moments about the transducer origin -> laboratory force, moment, COP, free moment.

    Any consistent units (N and N m with m, or N and N mm with mm).

    Parameters
    ----------
    wrench : array_like (6, n_samples)
        ``Fx Fy Fz Mx My Mz`` in the plate's axes, moments about the
        transducer origin.
    corners : array_like (4, 3)
        Plate corners in the laboratory, corner k in the plate's quadrant k.
    origin : array_like (3,)
        Centre of the top surface -> transducer origin, plate axes.
    cop_threshold : float
        |vertical force| below which the centre of pressure is NaN.

    Returns
    -------
    force, moment, cop, free_moment : ndarray (n_samples, 3)
        Laboratory axes; ``moment`` about the centre of the top surface.

    Examples
    --------
    A 700 N vertical load 0.1 m along the plate's x from the centre of a plate
    whose axes are the laboratory's turned upside down (z down):

    >>> corners = np.array([[0.2, 0.3, 0.0], [-0.2, 0.3, 0.0], [-0.2, -0.3, 0.0], [0.2, -0.3, 0.0]])
    >>> corners[:, 1] *= -1  # plate y = -lab y, so plate z = -lab z
    >>> w = np.array([[0.0], [0.0], [700.0], [0.0], [-0.1 * 700.0], [0.0]])  # My = -x Fz
    >>> force, moment, cop, free = plate_wrench(w, corners, [0.0, 0.0, 0.0])
    >>> force.round(6).tolist(), cop.round(6).tolist()
    ([[0.0, 0.0, -700.0]], [[0.1, 0.0, 0.0]])
    """
    w = real_array(wrench, "wrench")
    if w.ndim != 2 or w.shape[0] != 6:
        raise ValueError(f"wrench must have shape (6, n_samples) (Fx Fy Fz Mx My Mz), got {w.shape}")
    c = real_array(corners, "corners")
    if c.shape != (4, 3):
        raise ValueError(f"corners must have shape (4, 3), got {c.shape}")
    o = real_array(origin, "origin").reshape(-1)
    if o.shape != (3,):
        raise ValueError(f"origin must be a 3-vector, got shape {o.shape}")
    rot = _plate_axes(c, name)
    f, m = w[:3], w[3:]
    oz = o[2]
    fz = f[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        # centre of pressure on the top surface (z = -oz from the transducer origin)
        px = (-m[1] - oz * f[0]) / fz
        py = (m[0] - oz * f[1]) / fz
    loaded = np.abs(fz) >= cop_threshold
    px = np.where(loaded, px, np.nan)
    py = np.where(loaded, py, np.nan)
    tz = np.where(loaded, m[2] - (px * f[1] - py * f[0]), 0.0)
    # moment about the surface centre: M + o x F (the centre is at -o from the transducer origin)
    m_centre = m + np.cross(o, f.T).T
    centre = c.mean(axis=0)
    cop_plate = np.stack([px + o[0], py + o[1], np.zeros_like(px)])
    cop = centre + (rot @ cop_plate).T
    free = (rot @ np.stack([np.zeros_like(tz), np.zeros_like(tz), tz])).T
    return (rot @ f).T, (rot @ m_centre).T, cop, free


def _values(params: Mapping[str, Any], group: str, name: str) -> NDArray[Any] | None:
    g = params.get(group, {})
    if name not in g:
        return None
    return np.asarray(g[name]["value"])


def _numbers(params: Mapping[str, Any], group: str, name: str) -> NDArray[np.float64]:
    """A numeric parameter as a flat float array (empty if absent)."""
    v = _values(params, group, name)
    return np.zeros(0) if v is None else np.ravel(v).astype(float)


def _analog_rate(params: Mapping[str, Any]) -> float:
    rate = _values(params, "ANALOG", "RATE")
    if rate is None or not np.size(rate):
        raise ValueError("no ANALOG:RATE; the force plates' sampling rate is unknown")
    return float(np.ravel(rate)[0])


def _own_plates(c3d: Mapping[str, Any], source: str, cop_threshold_n: float) -> list[ForcePlate]:
    """Force plates from the FORCE_PLATFORM parameters and the analog channels (no ezc3d extraction)."""
    params = c3d["parameters"]
    used = _values(params, "FORCE_PLATFORM", "USED")
    if used is None or not np.size(used) or int(np.ravel(used)[0]) == 0:
        return []
    n = int(np.ravel(used)[0])
    types = _numbers(params, "FORCE_PLATFORM", "TYPE").astype(float)
    corners = np.asarray(_values(params, "FORCE_PLATFORM", "CORNERS"), dtype=float)
    origin = np.asarray(_values(params, "FORCE_PLATFORM", "ORIGIN"), dtype=float)
    channel = np.asarray(_values(params, "FORCE_PLATFORM", "CHANNEL"), dtype=float)
    if types.size < n or corners.size < 12 * n or origin.size < 3 * n or channel.size < 6 * n:
        raise ValueError(
            f"{source}: FORCE_PLATFORM:USED is {n} but TYPE, CORNERS, ORIGIN or CHANNEL describe fewer plates"
        )
    corners = corners.reshape(3, 4, -1)
    origin = origin.reshape(3, -1)
    channel = channel.reshape(channel.shape[0], -1)
    cal = _values(params, "FORCE_PLATFORM", "CAL_MATRIX")
    analogs = np.asarray(c3d["data"]["analogs"], dtype=float)[0]  # (n_channels, n_samples)
    rate = _analog_rate(params)
    punits = _values(params, "POINT", "UNITS")
    lunit = str(np.ravel(punits)[0]).strip().lower() if punits is not None and np.size(punits) else "mm"
    length = _LENGTH.get(lunit)
    if length is None:
        raise ValueError(f"{source}: unknown POINT:UNITS {lunit!r} for the force plate positions (mm, cm or m)")
    plates = []
    for k in range(n):
        ptype = int(types[k])
        if types[k] != ptype or ptype not in (2, 3, 4):
            raise ValueError(
                f"{source}: force plate {k + 1} has TYPE {types[k]:g}; mocapfda reads types 2, 3 and 4 "
                "(forces and moments, Kistler's eight channels, calibrated raw channels)"
            )
        need = 8 if ptype == 3 else 6
        if channel.shape[0] < need:
            raise ValueError(f"{source}: force plate {k + 1} (type {ptype}) needs {need} channels in CHANNEL")
        idx = channel[:need, k].astype(int) - 1  # CHANNEL is 1-based
        if idx.min() < 0 or idx.max() >= analogs.shape[0]:
            raise ValueError(
                f"{source}: force plate {k + 1} names analog channels {(idx + 1).tolist()} but the file "
                f"has {analogs.shape[0]}"
            )
        ch = analogs[idx]
        o = origin[:, k].copy()
        if ptype == 3:
            w = _type3_wrench(ch, o)
            # the moments are about the sensors' plane centre, offset az0 from the surface, below it
            o = np.array([0.0, 0.0, abs(o[2])])
        elif ptype == 4:
            if cal is None or np.size(cal) < 36 * (k + 1):
                raise ValueError(f"{source}: force plate {k + 1} is type 4 but CAL_MATRIX has no 6 x 6 matrix for it")
            mat = np.asarray(cal, dtype=float).reshape(6, 6, -1)[:, :, k]
            w = mat @ ch
        else:
            w = ch
        # forces in N; moments in the ANALOG units of Mx (N mm for Vicon), positions in POINT units
        w = w.copy()
        munits = _values(params, "ANALOG", "UNITS")
        mscale = length  # default: moments in N x position unit
        if ptype != 3 and munits is not None and np.size(munits) > idx[3]:
            mscale = _MOMENT.get(str(np.ravel(munits)[idx[3]]).strip().lower().replace(" ", ""), length)
        if ptype != 3:
            w[3:] *= mscale
        else:
            w[3:] *= length  # a, b in position units
        c_m = corners[:, :, k].T * length
        o_m = o * length
        force, moment, cop, free = plate_wrench(
            w, c_m, o_m, cop_threshold=cop_threshold_n, name=f"{source}: force plate {k + 1}"
        )
        plates.append(ForcePlate(k, ptype, rate, c_m, origin[:, k] * length, force, moment, cop, free, "mocapfda"))
    return plates


def _ezc3d_plates(path: str, cop_threshold_n: float) -> list[ForcePlate]:
    import ezc3d

    c3d = ezc3d.c3d(path, extract_forceplat_data=True)
    params = c3d["parameters"]
    rate = _analog_rate(params)
    types = _numbers(params, "FORCE_PLATFORM", "TYPE")
    plates = []
    for k, p in enumerate(c3d["data"]["platform"]):
        length = _LENGTH[str(p["unit_position"]).strip().lower()]
        mscale = _MOMENT.get(str(p["unit_moment"]).strip().lower().replace(" ", ""), length)
        force = np.asarray(p["force"], dtype=float).T
        cop = np.asarray(p["center_of_pressure"], dtype=float).T * length
        cop[np.abs(force[:, 2]) < cop_threshold_n] = np.nan
        free = np.asarray(p["Tz"], dtype=float).T * mscale
        free[np.abs(force[:, 2]) < cop_threshold_n] = 0.0
        corners = np.asarray(p["corners"], dtype=float).T * length
        # ezc3d keeps -ORIGIN (surface centre from the transducer); ours is ORIGIN itself
        plates.append(
            ForcePlate(
                k,
                int(types[k]),
                rate,
                corners,
                -np.asarray(p["origin"], dtype=float).ravel() * length,
                force,
                np.asarray(p["moment"], dtype=float).T * mscale,
                cop,
                free,
                "ezc3d",
            )
        )
    return plates


def read_force_plates(
    path: str | os.PathLike[str],
    *,
    engine: Literal["auto", "ezc3d", "mocapfda"] = "auto",
    cop_threshold_n: float = 20.0,
) -> tuple[ForcePlate, ...]:
    """Every force plate of a C3D file, in the laboratory frame (see the module docstring).

    Parameters
    ----------
    path : str or path-like
        A C3D file.
    engine : {"auto", "ezc3d", "mocapfda"}
        ``"auto"``: ezc3d's extraction, this module's where ezc3d refuses the
        file (e.g. ``TYPE parameter is not an INT``); ``"ezc3d"``: only
        ezc3d; ``"mocapfda"``: only this module's.
    cop_threshold_n : float
        Vertical force (N) below which the centre of pressure is NaN.

    Returns
    -------
    tuple of ForcePlate
        Empty if the file has no FORCE_PLATFORM group or ``USED`` is 0.

    Examples
    --------
    >>> plates = read_force_plates("tests/data/real/treadmill_events.c3d")  # doctest: +SKIP
    >>> [(p.type, p.rate, p.force.shape) for p in plates]                   # doctest: +SKIP
    [(2, 1000.0, (12060, 3)), (2, 1000.0, (12060, 3))]
    """
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{p}: no such file")
    if engine not in ("auto", "ezc3d", "mocapfda"):
        raise ValueError(f"engine must be 'auto', 'ezc3d' or 'mocapfda', got {engine!r}")
    threshold = real_number(cop_threshold_n, "cop_threshold_n")
    if threshold < 0:
        raise ValueError(f"cop_threshold_n must be >= 0 (N), got {cop_threshold_n!r}")
    import ezc3d

    try:
        raw = ezc3d.c3d(str(p), extract_forceplat_data=False)
    except Exception as exc:  # noqa: BLE001 - ezc3d raises RuntimeError/IndexError/... on bad files
        raise ValueError(f"{p}: cannot read as C3D ({type(exc).__name__}: {exc})") from None
    used = _values(raw["parameters"], "FORCE_PLATFORM", "USED")
    if used is None or not np.size(used) or int(np.ravel(used)[0]) == 0:
        return ()
    types = _numbers(raw["parameters"], "FORCE_PLATFORM", "TYPE")
    no_units = _values(raw["parameters"], "POINT", "UNITS") is None
    # ezc3d 1.7.2 on type 3 (Kistler) plates disagrees with Kistler BioWare's own export (sign and
    # az0 of the centre of pressure), and without POINT:UNITS it takes the plate positions as metres
    ezc3d_fits = not no_units and not np.any(types.astype(float) == 3)
    if engine == "ezc3d" or (engine == "auto" and ezc3d_fits):
        try:
            return tuple(_ezc3d_plates(str(p), threshold))
        except Exception as exc:  # noqa: BLE001 - ezc3d's refusals are RuntimeError or std::invalid_argument
            if engine == "ezc3d":
                raise ValueError(f"{p}: ezc3d cannot extract the force plates ({exc}); try engine='mocapfda'") from None
    return tuple(_own_plates(raw, str(p), threshold))


def plate_contacts(
    plate: ForcePlate,
    *,
    threshold_n: float = 20.0,
    release_n: float = 10.0,
    min_duration_s: float = 0.05,
) -> list[Contact]:
    """Contacts on one plate from its vertical force, with hysteresis.

    A contact starts where the vertical force rises above ``threshold_n`` and
    ends where it next falls below ``release_n``; contacts shorter than
    ``min_duration_s`` are dropped, and a contact already under way at the
    start or still under way at the end of the recording is dropped (its
    onset or offset is not seen).  The reported ``on``/``off`` are the
    crossings of ``threshold_n`` at the contact's two edges, interpolated
    linearly between the analog samples around them.

    Parameters
    ----------
    plate : ForcePlate
    threshold_n : float
        Loading threshold (N); 20 N is Vicon's and the usual choice: above
        the noise of a plate (a few N), a small fraction of body weight.
    release_n : float
        Unloading threshold (N), at most ``threshold_n``; the gap keeps noise
        around the threshold from splitting one contact.
    min_duration_s : float

    Returns
    -------
    list of Contact

    Examples
    --------
    >>> rate = 1000.0
    >>> t = np.arange(2000) / rate
    >>> fz = np.where((t > 0.5) & (t < 1.2), 700.0 * np.sin(np.pi * (t - 0.5) / 0.7), 0.0)
    >>> z = np.zeros((t.size, 3))
    >>> plate = ForcePlate(0, 2, rate, np.zeros((4, 3)), np.zeros(3), np.column_stack([0 * t, 0 * t, fz]),
    ...                    z, z, z, "mocapfda")
    >>> [(round(c.on, 3), round(c.off, 3)) for c in plate_contacts(plate)]
    [(0.506, 1.194)]
    """
    if not isinstance(plate, ForcePlate):
        raise TypeError(f"plate must be a ForcePlate (from read_force_plates), got {type(plate).__name__}")
    on_n = real_number(threshold_n, "threshold_n")
    off_n = real_number(release_n, "release_n")
    dur = real_number(min_duration_s, "min_duration_s")
    if not (0 < off_n <= on_n):
        raise ValueError(f"need 0 < release_n <= threshold_n, got release_n={release_n!r}, threshold_n={threshold_n!r}")
    if dur < 0:
        raise ValueError(f"min_duration_s must be >= 0 s, got {min_duration_s!r}")
    fz = np.nan_to_num(plate.vertical, nan=0.0)
    n = fz.size
    above = fz > on_n
    below = fz < off_n
    # hysteresis state, vectorised: the state follows the last sample that was either above or below
    # hysteresis, vectorised: between the thresholds the state is that of the last sample outside them
    decided = np.where(above, 1, np.where(below, 0, -1))
    last = np.maximum.accumulate(np.where(decided >= 0, np.arange(n), -1))
    state = (last >= 0) & (decided[np.maximum(last, 0)] == 1)
    edges = np.diff(state.astype(np.int8))
    starts = np.flatnonzero(edges == 1) + 1
    ends = np.flatnonzero(edges == -1) + 1
    if state[0]:
        ends = ends[1:]  # already loaded at the start: onset unseen
    if state[-1]:
        starts = starts[:-1]  # still loaded at the end: offset unseen
    out = []
    for s, e in zip(starts, ends):
        # threshold crossings: first sample above on_n from s, last above on_n before e
        seg = fz[s:e]
        up = s + int(np.argmax(seg > on_n))
        down = s + int(np.flatnonzero(seg > on_n)[-1])
        t_on = (up - 1 + (on_n - fz[up - 1]) / (fz[up] - fz[up - 1])) / plate.rate
        nxt = min(down + 1, n - 1)
        frac = (fz[down] - on_n) / (fz[down] - fz[nxt]) if fz[down] != fz[nxt] else 0.0
        t_off = (down + frac) / plate.rate
        if t_off - t_on >= dur:
            out.append(Contact(plate.index, float(t_on), float(t_off), float(seg.max())))
    return out


def assign_feet(
    contacts: Sequence[Contact],
    plates: Sequence[ForcePlate],
    feet: Mapping[str, ArrayLike],
    rate: float,
) -> list[Contact]:
    """Give each contact to the foot whose marker is horizontally nearest the centre of pressure at mid-contact.

    Parameters
    ----------
    contacts : sequence of Contact
    plates : sequence of ForcePlate
        The plates the contacts came from (``contact.plate`` indexes them).
    feet : mapping name -> array_like (n_frames, 3)
        One marker trajectory per foot in metres, laboratory axes, e.g.
        ``{"left": midpoint of LHEE and LTOE, "right": ...}``; NaN gaps
        allowed (a foot missing at mid-contact is not a candidate).
    rate : float
        Point (marker) sampling rate (Hz).

    Returns
    -------
    list of Contact
        Copies with ``foot`` and ``distance_m`` set (``foot`` None where no
        marker is seen at mid-contact).

    Examples
    --------
    >>> plate = ForcePlate(0, 2, 1000.0, np.zeros((4, 3)), np.zeros(3), np.zeros((1000, 3)), np.zeros((1000, 3)),
    ...                    np.tile([0.5, 0.1, 0.0], (1000, 1)), np.zeros((1000, 3)), "mocapfda")
    >>> feet = {"left": np.tile([0.5, 0.2, 0.05], (100, 1)), "right": np.tile([0.6, -0.1, 0.05], (100, 1))}
    >>> assign_feet([Contact(0, 0.2, 0.8, 700.0)], [plate], feet, 100.0)[0].foot
    'left'
    """
    fs = real_number(rate, "rate")
    if not fs > 0:
        raise ValueError(f"rate must be a positive sampling rate (Hz), got {rate!r}")
    if not feet:
        raise ValueError("feet is empty; pass one marker per foot, e.g. {'left': LHEE, 'right': RHEE}")
    tracks = {}
    for name, x in feet.items():
        a = real_array(x, f"feet[{name!r}]")
        if a.ndim != 2 or a.shape[1] != 3:
            raise ValueError(f"feet[{name!r}] must have shape (n_frames, 3), got {a.shape}")
        tracks[name] = a
    out = []
    for c in contacts:
        if not 0 <= c.plate < len(plates):
            raise ValueError(f"contact on plate {c.plate} but only {len(plates)} plates were given")
        plate = plates[c.plate]
        mid = 0.5 * (c.on + c.off)
        # the centre of pressure over the middle third of the contact (stance), its median
        j0, j1 = (
            int(round((c.on + (c.off - c.on) / 3) * plate.rate)),
            int(round((c.off - (c.off - c.on) / 3) * plate.rate)),
        )
        cop = np.nanmedian(plate.cop[j0 : max(j1, j0 + 1), :2], axis=0)
        frame = int(round(mid * fs))
        best, dist = None, float("inf")
        for name, a in tracks.items():
            if not 0 <= frame < a.shape[0] or not np.isfinite(a[frame]).all() or not np.isfinite(cop).all():
                continue
            d = float(np.linalg.norm(a[frame, :2] - cop))
            if d < dist:
                best, dist = name, d
        out.append(Contact(c.plate, c.on, c.off, c.peak_n, best, dist if best is not None else float("nan")))
    return out
