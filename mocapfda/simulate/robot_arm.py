"""The robot-arm experiment of Haratian et al. (2014), Section II.B, simulated with its ground truth.

Two rigid bodies joined by a hinge: RB1 (the upper segment, fixed in the
laboratory) and RB2 (the lower segment, carrying the grabber) which flexes about
the hinge by a programmed angle ``theta(t)`` between 0 (extension) and 130
degrees, several cycles in a 15 s recording at 200 Hz. Markers are laid out as
in the paper:

====== ======= ==================================================================
marker body    where (nominal)
====== ======= ==================================================================
``m1`` RB2     on RB2's long axis, 3 cm from its grabber end (the paper's marker #1)
``m2`` RB2     off RB2's long axis on its plate, at mid-length (fixes RB2's plane)
``m3`` shared  over the hinge; RB2's upper long-axis marker and RB1's plane marker
``m4`` RB1     on RB1's long axis, 3 cm from its hinge-side end
``m5`` RB1     on RB1's long axis, 3 cm from its other end
====== ======= ==================================================================

Segment frames (Gram-Schmidt, :data:`FRAME_MARKERS`): Z from the distal to the
proximal long-axis marker, Y the in-plane direction towards the plane marker
(``plane_axis="y"``), X = Y x Z along the hinge axis. Flexion is therefore a
rotation about the segments' common X axis, the first angle ``theta`` of the
paper's R = Rx(theta) Ry(phi) Rz(psi): a 130 degree flexion about X stays far
from the Cardan gimbal lock (which sits at 90 degrees of the *middle* angle).

Local coordinates of a body (:data:`nominal_local` positions) are in metres in
that body's frame with the origin at the hinge centre; RB1's frame is the
constant :data:`LAB_FROM_LOCAL` (hinge axis along lab -Y, i.e. pointing at the
camera; segment plane = lab X-Z plane, facing the camera, so in-plane marker
motion is seen laterally and the 6x larger depth noise is out of plane); RB2's
frame is ``LAB_FROM_LOCAL @ Rx(theta(t))``. Marker #1's height is
``hinge_z - d cos(theta)``, largest at maximal flexion, which is how the cycles
are found (as in the paper, from the Z position of marker #1).

A placement-error session moves every marker by exactly ``radius_m`` in a
uniformly random direction in its segment's plane (local Y-Z plane). The hinge
marker is moved once; once off the hinge axis it can only be stuck to one body
(``RobotArmGeometry.hinge_marker_body``, RB1 by default) so it no longer moves
rigidly with the other segment: this makes the error of the measured angle
depend on the flexion (``c0 + c1 cos theta + c2 sin theta`` to first order), not
only a constant offset. Markers moved rigidly with their own segment, by
contrast, only add a constant rotation about the hinge axis, i.e. a constant
offset of the measured angle.

Examples
--------
>>> rec = simulate_robot_arm(n_sessions=3, radius_m=0.01, noise_mm=0.05, seed=0)
>>> rec.markers.shape  # sessions, frames, markers, xyz (metres)
(3, 3000, 5, 3)
>>> import numpy as np
>>> moved = rec.local_positions - rec.nominal_local
>>> np.allclose(np.linalg.norm(moved, axis=-1), 0.01)  # every marker moved by exactly r
True
>>> float(rec.angle_deg.min()), float(rec.angle_deg.max().round(3))
(0.0, 130.0)
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from mocapfda._seeds import Seed, as_generator
from mocapfda.simulate.change import ROBOT_FLEXION, SessionChange
from mocapfda.simulate.noise import codamotion_noise

__all__ = [
    "FRAME_MARKERS",
    "LAB_FROM_LOCAL",
    "MARKER_NAMES",
    "PLANE_AXIS",
    "FlexionProgram",
    "RobotArmGeometry",
    "RobotArmRecordings",
    "body_rotations",
    "placement_displacements",
    "simulate_robot_arm",
]

#: Marker names, in the order of the marker axis of :attr:`RobotArmRecordings.markers`.
MARKER_NAMES: tuple[str, ...] = ("m1", "m2", "m3", "m4", "m5")

#: Per segment: (z_start, z_end, plane) marker names for :func:`mocapfda.frames.segment_frames`.
FRAME_MARKERS: dict[str, tuple[str, str, str]] = {
    "rb1": ("m4", "m5", "m3"),
    "rb2": ("m1", "m3", "m2"),
}

#: The plane marker fixes each segment's Y axis (X = Y x Z is then the hinge axis).
PLANE_AXIS: Literal["y"] = "y"

#: Columns = RB1's (and RB2's at theta = 0) X, Y, Z axes in lab coordinates:
#: X (hinge axis) = lab -Y (towards the camera), Y = lab X, Z = lab Z (up).
LAB_FROM_LOCAL: np.ndarray = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
LAB_FROM_LOCAL.setflags(write=False)


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    value = float(value)
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value}")
    return value


@dataclass(frozen=True)
class RobotArmGeometry:
    """Segment lengths and marker layout of the simulated arm (metres).

    The defaults are a plausible small industrial arm (the paper used a Denso
    robot; its dimensions are not given), chosen once and not tuned to the
    paper's numbers.

    Parameters
    ----------
    rb1_length_m, rb2_length_m : float
        Lengths of the upper (fixed) and lower (moving, grabber) segments.
    end_offset_m : float, default 0.03
        Long-axis markers sit this far from the segment ends (paper: 3 cm).
    hinge_offset_m : float, default 0.06
        In-plane distance from RB1's long axis to the hinge; the hinge marker
        must be off RB1's axis to serve as RB1's third, non-collinear marker.
    plate_offset_m : float, default 0.08
        In-plane distance of RB2's plane marker ``m2`` from RB2's long axis.

    Both offsets must stay well above twice the largest placement radius: two
    markers moved towards each other by r each must not become collinear with
    the long axis (Gram-Schmidt rejects frames below 5 degrees). The defaults
    keep every frame above ~12 degrees at r = 2 cm.
    face_offset_m : float, default 0.03
        Markers sit on the face turned to the camera, this far from the
        mid-plane along the hinge axis (it cancels in the frames).
    hinge_position_m : tuple of 3 floats
        Hinge centre in the laboratory, about 3 m in front of the camera unit
        (the Codamotion's optimal distance).
    hinge_marker_body : {"rb1", "rb2"}, default "rb1"
        The body a displaced hinge marker is stuck to.

    Examples
    --------
    >>> g = RobotArmGeometry()
    >>> g.nominal_local()[MARKER_NAMES.index("m1")]  # 3 cm from RB2's grabber end
    array([ 0.03,  0.  , -0.32])
    """

    rb1_length_m: float = 0.40
    rb2_length_m: float = 0.35
    end_offset_m: float = 0.03
    hinge_offset_m: float = 0.06
    plate_offset_m: float = 0.08
    face_offset_m: float = 0.03
    hinge_position_m: tuple[float, float, float] = (0.0, 3.0, 1.2)
    hinge_marker_body: Literal["rb1", "rb2"] = "rb1"

    def __post_init__(self) -> None:
        for name in ("rb1_length_m", "rb2_length_m", "end_offset_m", "hinge_offset_m", "plate_offset_m"):
            _positive(name, getattr(self, name))
        for name in ("rb1_length_m", "rb2_length_m"):
            if getattr(self, name) <= 2 * self.end_offset_m:
                raise ValueError(
                    f"{name}={getattr(self, name)} leaves no room for two markers {self.end_offset_m} m from its "
                    "ends; make the segment longer or end_offset_m smaller"
                )
        if not np.isfinite(self.face_offset_m):
            raise ValueError(f"face_offset_m must be finite, got {self.face_offset_m}")
        if np.shape(self.hinge_position_m) != (3,) or not np.all(np.isfinite(self.hinge_position_m)):
            raise ValueError(f"hinge_position_m must be 3 finite lab coordinates (m), got {self.hinge_position_m!r}")
        if self.hinge_marker_body not in ("rb1", "rb2"):
            raise ValueError(f"hinge_marker_body must be 'rb1' or 'rb2', got {self.hinge_marker_body!r}")

    def marker_bodies(self) -> tuple[str, ...]:
        """Body each marker is stuck to, in :data:`MARKER_NAMES` order."""
        return ("rb2", "rb2", self.hinge_marker_body, "rb1", "rb1")

    def nominal_local(self) -> np.ndarray:
        """Nominal marker positions (n_markers, 3) in their bodies' local frames (origin at the hinge)."""
        f, e = self.face_offset_m, self.end_offset_m
        return np.array(
            [
                [f, 0.0, -(self.rb2_length_m - e)],  # m1: RB2 long axis, near the grabber
                [f, self.plate_offset_m, -self.rb2_length_m / 2],  # m2: RB2 plate
                [f, 0.0, 0.0],  # m3: over the hinge axis
                [f, -self.hinge_offset_m, e],  # m4: RB1 long axis, hinge end
                [f, -self.hinge_offset_m, self.rb1_length_m - e],  # m5: RB1 long axis, far end
            ]
        )


@dataclass(frozen=True)
class FlexionProgram:
    """The programmed flexion ``theta(t) = range_deg * (1 - cos phi(t)) / 2`` (degrees).

    The phase runs at a slowly varying rate, ``phi'(t) = 2 pi (1 + a sin(2 pi t /
    D)) / T`` with ``a = speed_variation``, ``T = cycle_s`` and ``D =
    duration_s``: the arm speeds up in the first half of the recording and
    slows down in the second, so cycles differ in length (by up to about
    ``a``), as real recordings do. ``a = 0`` gives strictly periodic motion.
    Maximal flexion (``theta = range_deg``) is at ``phi = pi (2k + 1)``.

    Examples
    --------
    >>> p = FlexionProgram(speed_variation=0.0)
    >>> p.n_frames, p.max_flexion_times()  # 15 s at 200 Hz, one peak every 2.5 s
    (3000, array([ 1.25,  3.75,  6.25,  8.75, 11.25, 13.75]))
    """

    range_deg: float = 130.0
    cycle_s: float = 2.5
    speed_variation: float = 0.1
    duration_s: float = 15.0
    fs: float = 200.0

    def __post_init__(self) -> None:
        for name in ("range_deg", "cycle_s", "duration_s", "fs"):
            _positive(name, getattr(self, name))
        if self.range_deg >= 180:
            # beyond 180 deg marker #1's height is no longer monotone in theta and
            # its maximum stops marking maximal flexion
            raise ValueError(f"range_deg must be below 180 degrees, got {self.range_deg}")
        a = self.speed_variation
        if isinstance(a, bool) or not isinstance(a, numbers.Real) or not 0 <= a < 1:
            raise ValueError(f"speed_variation must be in [0, 1) (so the arm never stops or reverses), got {a!r}")
        if self.duration_s < 2 * self.cycle_s:
            raise ValueError(
                f"duration_s={self.duration_s} holds fewer than two cycles of cycle_s={self.cycle_s}; "
                "cycles go from one maximal flexion to the next, so record longer"
            )

    @property
    def n_frames(self) -> int:
        """Number of samples, ``round(duration_s * fs)``."""
        return round(self.duration_s * self.fs)

    def time(self) -> np.ndarray:
        """Sample times in seconds, ``arange(n_frames) / fs``."""
        return np.arange(self.n_frames) / self.fs

    def phase(self, t: np.ndarray) -> np.ndarray:
        """Phase ``phi(t)`` in radians (0 at t = 0, increasing)."""
        t = np.asarray(t, dtype=float)
        T, D, a = self.cycle_s, self.duration_s, self.speed_variation
        return 2 * np.pi * (t / T + a * D / (2 * np.pi * T) * (1 - np.cos(2 * np.pi * t / D)))

    def angle_deg(self, t: np.ndarray | None = None) -> np.ndarray:
        """Programmed flexion in degrees at times ``t`` (default: the sample times)."""
        t = self.time() if t is None else t
        return self.range_deg * (1 - np.cos(self.phase(t))) / 2

    def max_flexion_times(self) -> np.ndarray:
        """Exact times (s) of maximal flexion within the recording, increasing.

        Solved by vectorised bisection on the increasing phase (exact to
        floating-point precision), not found from samples.
        """
        t_end = (self.n_frames - 1) / self.fs
        k = np.arange(int(np.floor((self.phase(t_end) / np.pi - 1) / 2)) + 1)
        target = np.pi * (2 * k + 1)
        lo, hi = np.zeros_like(target), np.full_like(target, t_end)
        for _ in range(64):  # halves the bracket each time: 2**-64 of 15 s is below rounding
            mid = (lo + hi) / 2
            below = self.phase(mid) < target
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        return (lo + hi) / 2


def placement_displacements(n_sessions: int, n_markers: int, radius_m: float, *, seed: Seed) -> np.ndarray:
    """Random placement errors: each marker moved by exactly ``radius_m`` in its segment's plane.

    Parameters
    ----------
    n_sessions, n_markers : int
    radius_m : float
        Distance of every displacement (metres), >= 0.
    seed : int, Generator, SeedSequence or None

    Returns
    -------
    numpy.ndarray, shape (n_sessions, n_markers, 3)
        Displacements in the bodies' local frames: zero along the hinge axis
        (local X), direction uniform on the circle in the local Y-Z plane.

    Examples
    --------
    >>> import numpy as np
    >>> d = placement_displacements(2, 5, 0.02, seed=0)
    >>> d.shape, bool(np.allclose(np.hypot(d[..., 1], d[..., 2]), 0.02)), bool(np.all(d[..., 0] == 0))
    ((2, 5, 3), True, True)
    """
    for name, n in (("n_sessions", n_sessions), ("n_markers", n_markers)):
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 0:
            raise ValueError(f"{name} must be a non-negative int, got {n!r}")
    if isinstance(radius_m, bool) or not isinstance(radius_m, numbers.Real):
        raise TypeError(f"radius_m must be a real number of metres, got {type(radius_m).__name__}")
    if not np.isfinite(radius_m) or radius_m < 0:
        raise ValueError(f"radius_m must be a finite distance >= 0 in metres, got {radius_m}")
    direction = as_generator(seed).uniform(0.0, 2 * np.pi, size=(n_sessions, n_markers))
    out = np.zeros((n_sessions, n_markers, 3))
    out[..., 1] = radius_m * np.cos(direction)
    out[..., 2] = radius_m * np.sin(direction)
    return out


def body_rotations(angle_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """True segment frames: ``(R_rb1, R_rb2)``, each (n_frames, 3, 3), columns = axes in lab coordinates.

    ``R_rb1 = LAB_FROM_LOCAL`` and ``R_rb2 = LAB_FROM_LOCAL @ Rx(theta)``, so
    ``R_rb1.T @ R_rb2 = Rx(theta)``: the relative rotation is a pure flexion
    about the hinge (X) axis.

    Examples
    --------
    >>> import numpy as np
    >>> r1, r2 = body_rotations(np.array([0.0, 90.0]))
    >>> np.round(r1[1].T @ r2[1], 12)
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    theta = np.deg2rad(np.asarray(angle_deg, dtype=float))
    c, s = np.cos(theta), np.sin(theta)
    rx = np.zeros(theta.shape + (3, 3))
    rx[..., 0, 0] = 1.0
    rx[..., 1, 1], rx[..., 1, 2] = c, -s
    rx[..., 2, 1], rx[..., 2, 2] = s, c
    r1 = np.broadcast_to(LAB_FROM_LOCAL, theta.shape + (3, 3)).copy()
    return r1, LAB_FROM_LOCAL @ rx


@dataclass(frozen=True, eq=False)
class RobotArmRecordings:
    """Simulated recordings of one set of sessions, with the ground truth kept.

    Attributes
    ----------
    markers : ndarray, shape (n_sessions, n_frames, n_markers, 3)
        Measured marker positions in the laboratory (metres), noise included.
    angle_deg : ndarray, shape (n_frames,)
        The programmed flexion (the truth), the same in every session (without ``change``).
    session_angle_deg : ndarray, shape (n_sessions, n_frames)
        Each session's flexion: ``angle_deg`` plus the session's share of ``change``.
    time_s : ndarray, shape (n_frames,)
    local_positions : ndarray, shape (n_sessions, n_markers, 3)
        Where each marker was actually stuck, in its body's local frame.
    nominal_local : ndarray, shape (n_markers, 3)
        The nominal (reference) marker positions in the local frames.
    max_flexion_times_s : ndarray
        Exact times of maximal flexion (the true cycle events).
    radius_m, noise_mm : float
        Placement error radius and lateral noise SD (depth SD is 6x).
    geometry : RobotArmGeometry
    program : FlexionProgram
    marker_names : tuple of str
    """

    markers: np.ndarray
    angle_deg: np.ndarray
    time_s: np.ndarray
    local_positions: np.ndarray
    nominal_local: np.ndarray
    max_flexion_times_s: np.ndarray
    radius_m: float
    noise_mm: float
    geometry: RobotArmGeometry
    program: FlexionProgram
    marker_names: tuple[str, ...] = field(default=MARKER_NAMES)
    session_angle_deg: np.ndarray | None = None

    @property
    def n_sessions(self) -> int:
        return self.markers.shape[0]

    @property
    def fs(self) -> float:
        return self.program.fs

    def recordings(self, source: str = "robot-arm simulation") -> list:
        """One :class:`mocapfda.io.Recording` per session (markers in metres, lab axes).

        The form every recording takes in the package: the pipeline
        (:mod:`mocapfda.sessions` with the shipped ``robot_arm`` model) and
        :func:`mocapfda.io.write_c3d` take it from here.
        """
        from mocapfda.io import Recording

        return [
            Recording(
                {m: self.markers[s, :, k] for k, m in enumerate(self.marker_names)},
                rate=self.fs,
                source=f"{source}, session {s}",
                axes="lab",
            )
            for s in range(self.n_sessions)
        ]

    def marker(self, name: str) -> np.ndarray:
        """Trajectories of one marker, (n_sessions, n_frames, 3)."""
        if name not in self.marker_names:
            raise ValueError(f"unknown marker {name!r}; the markers are {', '.join(self.marker_names)}")
        return self.markers[:, :, self.marker_names.index(name)]

    def frame_markers(self, body: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(z_start, z_end, plane) trajectories of a segment's frame markers, each (n_sessions, n_frames, 3)."""
        if body not in FRAME_MARKERS:
            raise ValueError(f"unknown body {body!r}; use one of {', '.join(FRAME_MARKERS)}")
        z_start, z_end, plane = (self.marker(m) for m in FRAME_MARKERS[body])
        return z_start, z_end, plane


def _forward_kinematics(
    local: np.ndarray, bodies: tuple[str, ...], angle_deg: np.ndarray, hinge: np.ndarray
) -> np.ndarray:
    """Lab positions (n_sessions, n_frames, n_markers, 3) of markers fixed at ``local`` in their bodies."""
    moving = np.array([b == "rb2" for b in bodies])
    theta = np.deg2rad(angle_deg)[..., :, None] * moving  # (..., n_frames, n_markers): RB1 markers see 0
    c, s = np.cos(theta), np.sin(theta)
    if c.ndim == 2:  # one flexion for every session
        c, s = c[None], s[None]
    x, y, z = (local[:, None, :, i] for i in range(3))  # each (n_sessions, 1, n_markers)
    # Rx(theta) about the hinge axis written out per component (cheaper than a 3x3 product)
    rotated = np.stack(np.broadcast_arrays(x, c * y - s * z, s * y + c * z), axis=-1)
    return hinge + rotated @ LAB_FROM_LOCAL.T


def simulate_robot_arm(
    n_sessions: int = 1,
    radius_m: float = 0.0,
    *,
    noise_mm: float = 0.05,
    geometry: RobotArmGeometry | None = None,
    program: FlexionProgram | None = None,
    displacements: np.ndarray | None = None,
    seed: Seed,
    change: SessionChange | None = None,
) -> RobotArmRecordings:
    """Simulate ``n_sessions`` recordings of the robot arm with markers moved by ``radius_m``.

    Parameters
    ----------
    n_sessions : int, default 1
        Sessions of marker wearing; each gets its own random placement.
    radius_m : float, default 0.0
        Placement error: every marker moved by exactly this distance (metres)
        in a random in-plane direction; 0 is the reference session.
    noise_mm : float, default 0.05
        Codamotion measurement noise, lateral SD in mm (depth SD 6x, so 0.05
        gives the paper's 0.3 mm); 0 turns noise off.
    geometry : RobotArmGeometry, optional
    program : FlexionProgram, optional
    displacements : array_like, shape (n_sessions, n_markers, 3), optional
        Placement errors to use instead of random ones (local body
        coordinates, metres), e.g. to move a single marker; ``radius_m`` must
        then stay 0 and is recorded as the largest displacement.
    seed : int, Generator, SeedSequence or None
        One stream: the placements are drawn first, then the noise.
    change : SessionChange, optional
        A real change of the programmed flexion between sessions (``variable="flexion"``; its phase is
        the programme's cycle, 0 at extension, 0.5 at maximal flexion), the session's share of it by
        :meth:`~mocapfda.simulate.change.SessionChange.weights`; the random draws do not depend on it.

    Returns
    -------
    RobotArmRecordings

    Examples
    --------
    >>> rec = simulate_robot_arm(radius_m=0.0, noise_mm=0.0, seed=0)
    >>> import numpy as np
    >>> m1 = rec.marker("m1")[0]
    >>> int(np.argmax(m1[:, 2])) == int(np.argmax(rec.angle_deg))  # marker #1 highest at maximal flexion
    True
    """
    if isinstance(n_sessions, bool) or not isinstance(n_sessions, numbers.Integral) or n_sessions < 1:
        raise ValueError(f"n_sessions must be an int >= 1, got {n_sessions!r}")
    geometry = RobotArmGeometry() if geometry is None else geometry
    program = FlexionProgram() if program is None else program
    if not isinstance(geometry, RobotArmGeometry):
        raise TypeError(f"geometry must be a RobotArmGeometry, got {type(geometry).__name__}")
    if not isinstance(program, FlexionProgram):
        raise TypeError(f"program must be a FlexionProgram, got {type(program).__name__}")
    rng = as_generator(seed)
    nominal = geometry.nominal_local()
    # drawn even when overridden, so the noise stream does not depend on the choice
    moved = placement_displacements(n_sessions, len(MARKER_NAMES), radius_m, seed=rng)
    if displacements is not None:
        moved = np.asarray(displacements, dtype=float)
        if moved.shape != (n_sessions, len(MARKER_NAMES), 3) or not np.all(np.isfinite(moved)):
            raise ValueError(
                f"displacements must be a finite array of shape (n_sessions, n_markers, 3) = "
                f"({n_sessions}, {len(MARKER_NAMES)}, 3), got shape {moved.shape}"
            )
        if radius_m != 0:
            raise ValueError("give either radius_m (random placements) or displacements, not both")
        radius_m = float(np.linalg.norm(moved, axis=-1).max())
    local = nominal + moved
    angle = program.angle_deg()
    per_session = np.broadcast_to(angle, (n_sessions, angle.size))
    if change is not None:
        if change.variable != ROBOT_FLEXION:
            raise ValueError(f"the robot arm's change must be of variable={ROBOT_FLEXION!r}, got {change.variable!r}")
        cycles = program.phase(program.time()) / (2 * np.pi)

        def curve(p: np.ndarray) -> np.ndarray:
            return program.range_deg * (1 - np.cos(2 * np.pi * p)) / 2

        delta = change.delta_of(cycles, curve, program.range_deg / 2)
        per_session = angle + change.weights(n_sessions)[:, None] * delta
        if per_session.min() < 0 or per_session.max() >= 180:
            raise ValueError(
                f"the change takes the flexion to [{per_session.min():.1f}, {per_session.max():.1f}] deg; "
                "it must stay within [0, 180) (use a smaller size)"
            )
    markers = _forward_kinematics(
        local,
        geometry.marker_bodies(),
        per_session if change is not None else angle,
        np.asarray(geometry.hinge_position_m),
    )
    markers += codamotion_noise(markers.shape, lateral_mm=noise_mm, depth_axis=1, seed=rng)
    return RobotArmRecordings(
        markers=markers,
        angle_deg=angle,
        time_s=program.time(),
        local_positions=local,
        nominal_local=nominal,
        max_flexion_times_s=program.max_flexion_times(),
        radius_m=float(radius_m),
        noise_mm=float(noise_mm),
        geometry=geometry,
        program=program,
        session_angle_deg=np.array(per_session),
    )
