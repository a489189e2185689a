"""Lower-limb model for the gait experiment: normative curves, anthropometry, markers.

The model has seven rigid segments (pelvis, right and left thigh, shank and
foot) joined by spherical joints, and a marker set in the spirit of the
Codamotion / Helen Hayes gait sets: markers on bony landmarks, wands on the
thigh and shank, heel and toe markers on the foot.

Conventions (the package's, and the paper's laboratory axes):

* Laboratory: X along the walkway (direction of progression), Y to the
  subject's left, Z up (right-handed).
* Every segment frame has X anterior, Y to the subject's left and Z up when the
  subject stands in the neutral posture (all segment frames equal the
  laboratory axes there), so every angle below is zero in neutral standing.
* Variables ``<joint>_<axis>`` (right side):

  ========  =============================================
  pelvis    pelvis relative to the laboratory
  hip       right thigh relative to the pelvis
  knee      right shank relative to the right thigh
  ankle     right foot relative to the right shank
  foot      right foot relative to the laboratory
  ========  =============================================

  composed and decomposed with the clinical sequences
  (:data:`mocapfda.angles.CLINICAL_SEQUENCES`: ``"yxz"``, flexion or pitch
  first, for hip, knee, ankle and foot; ``"zxy"`` for the pelvis), angles in
  degrees, always reported in x, y, z order per joint: the paper's 15
  variables, each the rotation about one axis.  The paper's equation (4),
  ``R = Rx(x) Ry(y) Rz(z)`` (intrinsic ``"xyz"``,
  ``mocapfda.angles.PAPER_SEQUENCE``), stays available by name
  (``sequence="xyz"``); it is safe for hip, knee and ankle in walking (their
  middle, sagittal angle stays below ~65 degrees) but not for the foot
  relative to the laboratory, whose pitch peaks at 54-65 degrees as the
  middle angle of ``"xyz"`` (nominal markers; up to 87 degrees, a gimbal-lock
  warning, under 2-cm placement errors): heading and roll then become
  ill-conditioned (measured in ``tests/test_angles_branches.py``).
* Signs follow the right-hand rule about the laboratory-aligned axes, so for
  the right leg: ``hip_y`` < 0 is hip *flexion*, ``knee_y`` > 0 is knee
  flexion, ``ankle_y`` < 0 is dorsiflexion, ``pelvis_y`` > 0 is anterior tilt,
  ``*_x`` > 0 is adduction / varus / inversion (pelvis: left side up),
  ``*_z`` > 0 is internal rotation (pelvis: turning to the left).

Segment frames from markers: each segment's three markers give a *technical*
frame by Gram-Schmidt (:func:`mocapfda.frames.segment_frames`); a constant
rotation, computed once from the nominal marker positions in the segment frame,
turns it into the anatomical (model) frame.  Because Gram-Schmidt is
equivariant under rigid motions, unperturbed markers give back the model's
segment frames exactly (to rounding), so the clean-marker angles equal the
generating angles; misplaced markers tilt the technical frame, which is the
effect the experiment studies.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mocapfda.frames import segment_frames

if TYPE_CHECKING:
    from mocapfda.angles import RotationSequence

__all__ = [
    "AXES",
    "CLINICAL_TO_MODEL_SIGN",
    "GENERATED_VARIABLES",
    "JOINTS",
    "NORMATIVE_FOURIER",
    "SEGMENTS",
    "VARIABLES",
    "Anthropometry",
    "LowerLimbModel",
    "build_model",
    "fourier_design",
    "normative_angles",
    "normative_coefficients",
    "shift_phase",
]

JOINTS: tuple[str, ...] = ("pelvis", "hip", "knee", "ankle", "foot")
AXES: tuple[str, ...] = ("x", "y", "z")
#: The 15 reported variables, joint-major: pelvis_x, pelvis_y, ..., foot_z.
VARIABLES: tuple[str, ...] = tuple(f"{j}_{a}" for j in JOINTS for a in AXES)
#: The 12 generated (driving) angles; the foot angles follow from them.
GENERATED_VARIABLES: tuple[str, ...] = VARIABLES[:12]

# Normative adult walking curves over one stride (phase 0 = right initial
# contact), as real Fourier coefficients (a0, a1, b1, a2, b2, ..., a6, b6) of
#     angle(p) = a0 + sum_h a_h cos(2 pi h p) + b_h sin(2 pi h p),  p in [0, 1),
# in *clinical* sign convention (flexion, adduction, internal rotation,
# dorsiflexion, inversion, anterior tilt, right-side-up obliquity, right-side-
# forward rotation positive).  They are least-squares fits to key points
# (peaks, troughs and their timing) read off textbook normative gait curves of
# the kind tabulated by Winter (Biomechanics and Motor Control of Human
# Movement), Perry (Gait Analysis) and Kadaba et al. (J Orthop Res 1990):
# sagittal hip +33..-10, knee 4..60, ankle -17..+11 degrees; frontal and
# transverse ranges of a few degrees.  They aim at realistic shape and range,
# not at any one laboratory's reference data.  The ankle_z mean includes
# about 12 degrees of external tibial torsion so that the foot progression
# angle (foot_z) in stance is near zero, as in adults.
NORMATIVE_FOURIER: Mapping[str, tuple[float, ...]] = MappingProxyType(
    {
        "pelvis_x": (0.000, 1.193, 2.711, 0.000, 0.000, -1.097, 0.612, 0.000, 0.000, -0.073, -0.040, 0.000, 0.000),
        "pelvis_y": (11.384, 0.000, 0.000, -0.312, 1.062, 0.000, 0.000, -0.060, -0.005, 0.000, 0.000, -0.011, -0.012),
        "pelvis_z": (0.000, 4.928, 1.971, 0.000, 0.000, 0.061, -0.024, 0.000, 0.000, 0.008, 0.003, 0.000, 0.000),
        "hip_x": (1.193, 0.701, 6.011, 0.185, -0.526, -1.158, 0.211, 0.126, 0.056, -0.029, -0.041, -0.005, -0.012),
        "hip_y": (15.231, 20.138, -2.663, -5.144, -2.020, -0.120, 0.652, -0.144, 0.068, 0.074, -0.005, 0.000, -0.052),
        "hip_z": (-0.029, 3.486, 3.996, -0.367, -0.530, -0.089, 0.137, 0.002, -0.014, -0.003, -0.003, 0.003, 0.001),
        "knee_x": (2.947, 0.113, -1.825, -2.289, 0.693, 0.093, 0.689, 0.156, -0.094, -0.039, -0.034, 0.014, 0.018),
        "knee_y": (22.600, -0.947, -19.142, -14.856, 6.564, -0.380, 3.257, -0.991, 0.204, -0.243, 0.212, -0.248, 0.315),
        "knee_z": (-0.700, -0.808, 6.611, 0.077, 0.524, -0.324, -0.413, -0.191, -0.026, -0.037, 0.005, -0.005, -0.004),
        "ankle_x": (0.832, -0.395, -5.569, 0.094, 0.573, 1.440, -0.114, -0.089, -0.392, 0.045, 0.125, 0.054, -0.013),
        "ankle_y": (0.734, -2.054, 5.174, 1.144, -8.130, -2.735, 0.556, 3.011, 0.062, -0.446, -1.371, 0.063, 0.671),
        "ankle_z": (
            -14.003,
            -0.592,
            5.055,
            -0.103,
            -2.285,
            -0.382,
            0.398,
            0.100,
            -0.015,
            -0.013,
            0.008,
            -0.002,
            -0.003,
        ),
    }
)

#: Clinical sign -> model sign (right-hand rule about X forward, Y left, Z up)
#: for the right leg, in ``GENERATED_VARIABLES`` order.  Right hip flexion tilts
#: the thigh's long axis backwards at the top, a negative rotation about +Y;
#: knee flexion is positive about +Y; dorsiflexion lifts the toe, negative
#: about +Y; right-side-up pelvic obliquity is negative about +X.
CLINICAL_TO_MODEL_SIGN: NDArray[np.float64] = np.array([-1, 1, 1, 1, -1, 1, 1, 1, 1, 1, -1, 1], dtype=np.float64)
CLINICAL_TO_MODEL_SIGN.flags.writeable = False

#: Sign flips turning right-leg model angles into the mirrored left leg's
#: (x and z change sign under the sagittal mirror, y does not).
_MIRROR = np.array([-1.0, 1.0, -1.0])

#: Segments in model order.  Parents: pelvis <- lab; thigh <- pelvis; shank <- thigh; foot <- shank.
SEGMENTS: tuple[str, ...] = ("pelvis", "r_thigh", "r_shank", "r_foot", "l_thigh", "l_shank", "l_foot")

N_HARMONICS = 6

#: With this model's geometry the key-point curves above put the right heel on
#: the floor (the lowest sole point, see :mod:`mocapfda.simulate.gait`) at
#: 96.2 % of their nominal cycle, not at 0 %; the normative coefficients are
#: delayed by this much so that phase 0 is the model's own initial contact.
CONTACT_PHASE_SHIFT = 0.038


def fourier_design(phase: ArrayLike, n_harmonics: int = N_HARMONICS) -> NDArray[np.float64]:
    """Real Fourier design matrix ``[1, cos 2 pi p, sin 2 pi p, ..., sin 2 pi H p]``.

    Parameters
    ----------
    phase : array_like
        Gait phase in strides (1 = one full stride; values outside [0, 1) wrap).
    n_harmonics : int
        Number of harmonics H.

    Returns
    -------
    ndarray, shape ``phase.shape + (2 H + 1,)``

    Examples
    --------
    >>> fourier_design([0.0, 0.25], 1).round(12)
    array([[1., 1., 0.],
           [1., 0., 1.]])
    """
    p = np.asarray(phase, dtype=np.float64)
    h = np.arange(1, n_harmonics + 1)
    arg = 2.0 * np.pi * p[..., np.newaxis] * h
    out = np.empty(p.shape + (2 * n_harmonics + 1,))
    out[..., 0] = 1.0
    out[..., 1::2] = np.cos(arg)
    out[..., 2::2] = np.sin(arg)
    return out


def normative_coefficients() -> NDArray[np.float64]:
    """The normative curves as model-sign coefficients, shape (12, 2 H + 1).

    Rows follow :data:`GENERATED_VARIABLES`; see :data:`NORMATIVE_FOURIER`.

    Examples
    --------
    >>> c = normative_coefficients()
    >>> c.shape
    (12, 13)
    >>> bool(c[4, 0] < 0)  # hip_y: flexion is negative in model signs
    True
    """
    table = np.array([NORMATIVE_FOURIER[v] for v in GENERATED_VARIABLES])
    return shift_phase(table * CLINICAL_TO_MODEL_SIGN[:, np.newaxis], CONTACT_PHASE_SHIFT)


def shift_phase(coefficients: ArrayLike, delta: float) -> NDArray[np.float64]:
    """Coefficients of the curves delayed by ``delta`` strides: ``g(p) = f(p - delta)``.

    Examples
    --------
    >>> c = np.array([[0.0, 1.0, 0.0]])  # cos(2 pi p)
    >>> shift_phase(c, 0.25).round(12) + 0.0  # cos(2 pi (p - 1/4)) = sin(2 pi p)
    array([[0., 0., 1.]])
    """
    c = np.asarray(coefficients, dtype=np.float64)
    n_h = (c.shape[-1] - 1) // 2
    phi = 2.0 * np.pi * np.arange(1, n_h + 1) * float(delta)
    a, b = c[..., 1::2], c[..., 2::2]
    out = c.copy()
    out[..., 1::2] = a * np.cos(phi) - b * np.sin(phi)
    out[..., 2::2] = a * np.sin(phi) + b * np.cos(phi)
    return out


def normative_angles(phase: ArrayLike, coefficients: ArrayLike | None = None) -> NDArray[np.float64]:
    """Generated angles (degrees, model signs) at the given gait phases.

    Parameters
    ----------
    phase : array_like
        Phase in strides, any shape ``S``.
    coefficients : array_like, shape (12, 2 H + 1) or ``S + (12, 2 H + 1)``, optional
        Fourier coefficients in model signs (default: :func:`normative_coefficients`).
        Extra leading dimensions broadcast against ``phase`` (per-trial curves).

    Returns
    -------
    ndarray, shape ``S + (12,)``
        Columns follow :data:`GENERATED_VARIABLES`.

    Examples
    --------
    >>> a = normative_angles(np.linspace(0, 1, 101))
    >>> a.shape
    (101, 12)
    >>> knee = a[:, 7]  # knee_y, flexion positive
    >>> bool(50 < knee.max() < 65 and 0 < knee.min() < 10)
    True
    """
    coef = normative_coefficients() if coefficients is None else np.asarray(coefficients, dtype=np.float64)
    if coef.ndim < 2 or coef.shape[-2] != 12 or (coef.shape[-1] - 1) % 2:
        raise ValueError(
            f"coefficients must have shape (..., 12, 2H+1) (12 generated angles, odd number of Fourier terms); "
            f"got {coef.shape}"
        )
    n_h = (coef.shape[-1] - 1) // 2
    design = fourier_design(phase, n_h)
    # (..., k) x (..., 12, k) -> (..., 12); broadcasting handles per-trial coefficients
    return np.einsum("...k,...vk->...v", design, coef)


@dataclass(frozen=True)
class Anthropometry:
    """Segment dimensions (metres) scaled from body height with Winter's ratios.

    Winter (Biomechanics and Motor Control of Human Movement, Fig. 4.1) gives
    segment lengths as fractions of height H: thigh (hip to knee) 0.245 H,
    shank (knee to ankle) 0.246 H, foot length 0.152 H, ankle height 0.039 H.
    The pelvis uses an inter-ASIS distance of 0.14 H and a sacrum-to-ASIS depth
    of 0.10 H; the hip joint centre sits, from the mid-ASIS point, 19 %
    posterior, 30 % inferior and 36 % lateral of the inter-ASIS distance
    (Bell et al., J Biomech 1990).

    Examples
    --------
    >>> a = Anthropometry.from_height(1.70)
    >>> round(a.thigh, 4), round(a.shank, 4)
    (0.4165, 0.4182)
    """

    height: float
    thigh: float
    shank: float
    foot: float
    ankle_height: float
    asis_width: float
    pelvis_depth: float

    @classmethod
    def from_height(cls, height_m: float) -> Anthropometry:
        """Dimensions of a subject of the given height (metres)."""
        h = float(height_m)
        if not np.isfinite(h) or not 1.0 <= h <= 2.5:
            raise ValueError(f"height must be in metres between 1.0 and 2.5, got {height_m!r}")
        return cls(
            height=h,
            thigh=0.245 * h,
            shank=0.246 * h,
            foot=0.152 * h,
            ankle_height=0.039 * h,
            asis_width=0.14 * h,
            pelvis_depth=0.10 * h,
        )

    def hip_centre(self, side: int) -> NDArray[np.float64]:
        """Hip joint centre in the pelvis frame; ``side`` is -1 (right) or +1 (left)."""
        w = self.asis_width
        return np.array([-0.19 * w, 0.36 * w * side, -0.30 * w])


# Marker set.  For every segment: the markers in technical-frame order
# (z_start, z_end, plane), so the frame of each segment is
# segment_frames(z_start, z_end, plane) followed by a constant calibration.
# Names follow the Helen Hayes / Codamotion habit (R/L prefix for the side).
_SEGMENT_MARKERS: dict[str, tuple[str, str, str]] = {
    "pelvis": ("RASI", "LASI", "SACR"),
    "r_thigh": ("RKNE", "RGTR", "RTHI"),  # lateral epicondyle -> greater trochanter, anterior wand
    "r_shank": ("RANK", "RFIB", "RTIB"),  # lateral malleolus -> fibular head, anterior wand
    "r_foot": ("RHEE", "RTOE", "RMDF"),  # heel -> 2nd metatarsal head, dorsal midfoot
    "l_thigh": ("LKNE", "LGTR", "LTHI"),
    "l_shank": ("LANK", "LFIB", "LTIB"),
    "l_foot": ("LHEE", "LTOE", "LMDF"),
}


def _local_markers(anthro: Anthropometry) -> dict[str, NDArray[np.float64]]:
    """Nominal marker positions (3, 3) per segment, in that segment's frame."""
    a = anthro
    s = a.height / 1.7  # soft-tissue offsets scale mildly with body size
    out: dict[str, NDArray[np.float64]] = {
        # origin: mid-ASIS point; ASIS and sacrum at the same height define "no tilt"
        "pelvis": np.array(
            [[0.0, -0.5 * a.asis_width, 0.0], [0.0, 0.5 * a.asis_width, 0.0], [-a.pelvis_depth, 0.0, 0.0]]
        ),
    }
    for side, name in ((-1, "r"), (1, "l")):
        out[f"{name}_thigh"] = np.array(  # origin: hip joint centre
            [
                [0.0, side * 0.050 * s, -a.thigh],
                [0.0, side * 0.080 * s, -0.03 * s],
                [0.10 * s, side * 0.06 * s, -0.5 * a.thigh],
            ]
        )
        out[f"{name}_shank"] = np.array(  # origin: knee joint centre
            [
                [0.0, side * 0.035 * s, -a.shank],
                [0.0, side * 0.045 * s, -0.04 * s],
                [0.09 * s, side * 0.04 * s, -0.5 * a.shank],
            ]
        )
        out[f"{name}_foot"] = np.array(  # origin: ankle joint centre
            [
                [-0.22 * a.foot - 0.01 * s, 0.0, -a.ankle_height + 0.025 * s],
                [0.55 * a.foot, side * 0.005 * s, -a.ankle_height + 0.015 * s],
                # dorsal midfoot marker high on the instep, about 6 cm off the
                # heel-toe line: the lever that fixes the foot's roll
                [0.25 * a.foot, side * 0.03 * s, 0.01 * s],
            ]
        )
    return out


def _technical_rotation(markers: NDArray[np.float64]) -> NDArray[np.float64]:
    """Technical frames from (..., 3 markers, 3) arrays, shape (..., 3, 3)."""
    lead = markers.shape[:-2]
    m = markers.reshape(-1, 3, 3)
    rot = segment_frames(m[:, 0], m[:, 1], m[:, 2]).rotation
    return np.asarray(rot).reshape(lead + (3, 3))


@dataclass(frozen=True)
class LowerLimbModel:
    """A subject's lower-limb geometry and marker set.

    Attributes
    ----------
    anthropometry : Anthropometry
    marker_names : tuple of str
        All markers, segment by segment (three per segment, in
        ``segment_markers`` order).
    local_markers : ndarray, shape (n_markers, 3)
        Nominal marker positions in their segment's frame (metres).
    marker_segment : ndarray of int, shape (n_markers,)
        Index into :data:`SEGMENTS` of each marker's segment.
    calibration : ndarray, shape (n_segments, 3, 3)
        Constant rotation from technical to anatomical frame per segment:
        ``R_anatomical = R_technical @ calibration``.

    Examples
    --------
    >>> m = build_model(1.70)
    >>> len(m.marker_names), m.calibration.shape
    (21, (7, 3, 3))
    """

    anthropometry: Anthropometry
    marker_names: tuple[str, ...]
    local_markers: NDArray[np.float64]
    marker_segment: NDArray[np.intp]
    calibration: NDArray[np.float64]
    segment_markers: Mapping[str, tuple[str, str, str]] = field(
        default_factory=lambda: MappingProxyType(_SEGMENT_MARKERS)
    )

    @property
    def n_markers(self) -> int:
        """Number of markers."""
        return len(self.marker_names)

    def marker_index(self, name: str) -> int:
        """Column of marker ``name`` in marker arrays."""
        try:
            return self.marker_names.index(name)
        except ValueError:
            raise ValueError(f"unknown marker {name!r}; the model's markers are {self.marker_names}") from None

    # -- kinematics -------------------------------------------------------------------------

    def segment_rotations(
        self,
        right: ArrayLike,
        left: ArrayLike | None = None,
        *,
        sequence: str | RotationSequence | Mapping[str, str] = "clinical",
    ) -> NDArray[np.float64]:
        """Segment orientations from generated angles, shape (..., 7, 3, 3).

        Parameters
        ----------
        right : array_like, shape (..., 12)
            Pelvis, right hip, knee and ankle angles (degrees, model signs,
            :data:`GENERATED_VARIABLES` order: x, y, z per joint).
        left : array_like, shape (..., 9), optional
            Left hip, knee and ankle angles in *right-leg* signs (the mirror is
            applied here); default: the right leg's, i.e. a symmetric stance.
        sequence : str, RotationSequence or mapping
            The sequence the angles compose in: ``"clinical"`` (default,
            :data:`mocapfda.angles.CLINICAL_SEQUENCES`: the normative curves
            are clinical angles, flexion first), one sequence for every joint
            (the paper's ``"xyz"``: then ``right`` is in the sequence's order),
            or a mapping joint -> Cardan sequence (angles still in x, y, z order).
        """
        from mocapfda.angles import angles_to_rotation

        right = np.asarray(right, dtype=np.float64)
        left = right[..., 3:] if left is None else np.asarray(left, dtype=np.float64)
        lead = right.shape[:-1]
        # mirroring in the sagittal plane negates the x and z angles of any sequence
        mirrored = left.reshape(lead + (3, 3)) * _MIRROR
        ang = np.concatenate([right.reshape(lead + (4, 3)), mirrored], axis=-2)  # pelvis, r hip/knee/ankle, l ...
        per_joint = _per_joint_sequences(sequence, JOINTS[:4])
        if per_joint is None:
            rel = np.asarray(angles_to_rotation(ang.reshape(-1, 3), sequence, degrees=True))  # type: ignore[arg-type]
            rel = rel.reshape(lead + (7, 3, 3))
        else:
            rel = np.empty(lead + (7, 3, 3))
            slots = ("pelvis", "hip", "knee", "ankle", "hip", "knee", "ankle")
            for seq in set(per_joint.values()):
                # all slots that compose in this sequence in one call, angles in its order
                idx = [k for k, joint in enumerate(slots) if per_joint[joint] == seq]
                sub = ang[..., idx, :][..., [AXES.index(c) for c in seq]]
                rel[..., idx, :, :] = np.asarray(angles_to_rotation(sub.reshape(-1, 3), seq, degrees=True)).reshape(
                    lead + (len(idx), 3, 3)
                )
        out = np.empty_like(rel)
        out[..., 0, :, :] = rel[..., 0, :, :]
        for first in (1, 4):  # chain pelvis -> thigh -> shank -> foot for each leg
            parent = out[..., 0, :, :]
            for k in range(first, first + 3):
                parent = parent @ rel[..., k, :, :]
                out[..., k, :, :] = parent
        return out

    def joint_centres(self, pelvis_origin: ArrayLike, rotations: NDArray[np.float64]) -> NDArray[np.float64]:
        """Segment origins in the laboratory, shape (..., 7, 3).

        Origins: mid-ASIS point (pelvis), hip, knee and ankle joint centres.
        """
        a = self.anthropometry
        p0 = np.asarray(pelvis_origin, dtype=np.float64)
        out = np.empty(rotations.shape[:-2] + (3,))
        out[..., 0, :] = p0
        for first, side in ((1, -1), (4, 1)):
            # R @ v for a fixed v: a weighted sum of R's columns (cheaper than
            # broadcasting matmul over millions of 3x3 matrices)
            hip = p0 + rotations[..., 0, :, :] @ a.hip_centre(side)
            knee = hip - a.thigh * rotations[..., first, :, 2]
            ankle = knee - a.shank * rotations[..., first + 1, :, 2]
            out[..., first, :], out[..., first + 1, :], out[..., first + 2, :] = hip, knee, ankle
        return out

    def markers(
        self,
        origins: NDArray[np.float64],
        rotations: NDArray[np.float64],
        displacement: ArrayLike | None = None,
    ) -> NDArray[np.float64]:
        """Laboratory marker positions, shape (..., n_markers, 3).

        Parameters
        ----------
        origins, rotations : ndarray, shapes (..., 7, 3) and (..., 7, 3, 3)
            From :meth:`joint_centres` and :meth:`segment_rotations`.
        displacement : array_like, shape (n_markers, 3) or broadcastable to (..., n_markers, 3), optional
            Placement error of each marker in its segment's frame (metres): the
            marker sits at ``local_markers + displacement`` on the segment.
        """
        local = self.local_markers if displacement is None else self.local_markers + np.asarray(displacement)
        n_seg = len(SEGMENTS)
        # markers are stored segment by segment, three each (build_model), so
        # one batched matmul places them all: row m of (P @ R^T) is R @ p_m
        local = np.broadcast_to(local, local.shape[:-2] + (self.n_markers, 3))
        local = local.reshape(local.shape[:-2] + (n_seg, 3, 3))
        placed = origins[..., :, np.newaxis, :] + np.matmul(local, np.swapaxes(rotations, -1, -2))
        return placed.reshape(rotations.shape[:-3] + (self.n_markers, 3))

    # -- markers -> angles ------------------------------------------------------------------

    def rotations_from_markers(self, markers: ArrayLike) -> NDArray[np.float64]:
        """Anatomical segment frames from marker positions, shape (..., 7, 3, 3).

        Each segment's technical frame is :func:`mocapfda.frames.segment_frames`
        of its (z_start, z_end, plane) markers; the model's calibration rotates
        it to the anatomical frame.
        """
        m = np.asarray(markers, dtype=np.float64)
        if m.ndim < 2 or m.shape[-2:] != (self.n_markers, 3):
            raise ValueError(
                f"markers must have shape (..., {self.n_markers}, 3) (the model's markers: {self.marker_names}); "
                f"got {m.shape}"
            )
        tech = _technical_rotation(m.reshape(m.shape[:-2] + (len(SEGMENTS), 3, 3)))
        return tech @ self.calibration

    def angles_from_rotations(
        self,
        rotations: NDArray[np.float64],
        *,
        sequence: str | RotationSequence | Mapping[str, str] = "clinical",
    ) -> NDArray[np.float64]:
        """The 15 right-side variables (degrees) from segment frames (..., 7, 3, 3) -> (..., 15).

        Angle series are unwrapped along the frames axis (the last of the
        leading axes) of each trial separately.

        ``sequence`` is ``"clinical"`` (default:
        :data:`mocapfda.angles.CLINICAL_SEQUENCES`, flexion or pitch first for
        hip, knee, ankle and foot, rotation first for the pelvis), a mapping
        joint -> Cardan sequence, or one sequence for every joint (the paper's
        ``"xyz"``; columns then in the sequence's order).  Per-joint
        sequences come back in axis order, so ``knee_y`` is the rotation
        about Y (flexion) whichever sequence decomposed it.
        """
        from mocapfda.angles import joint_angles

        per_joint = _per_joint_sequences(sequence, JOINTS)

        lead = rotations.shape[:-3]
        n_frames = lead[-1] if lead else 1
        r = rotations.reshape((-1, n_frames, 7, 3, 3))
        flat = r.reshape(-1, 7, 3, 3)
        eye = np.eye(3)[np.newaxis]  # the laboratory frame, broadcast over frames
        pairs = ((None, 0), (0, 1), (1, 2), (2, 3), (None, 3))  # pelvis, hip, knee, ankle, foot
        out = np.empty((flat.shape[0], 15))
        for j, (parent, child) in enumerate(pairs):
            rp = eye if parent is None else flat[:, parent]
            # all trials in one call; unwrapping is done per trial below, so no
            # 360-degree jump can leak from one trial into the next
            if per_joint is None:
                out[:, 3 * j : 3 * j + 3] = joint_angles(rp, flat[:, child], sequence, unwrap=False)  # type: ignore[arg-type]
            else:
                seq = per_joint[JOINTS[j]]
                ang = joint_angles(rp, flat[:, child], seq, unwrap=False)
                out[:, [3 * j + AXES.index(ax) for ax in seq]] = ang  # back to axis order x, y, z
        out = out.reshape(r.shape[0], n_frames, 15)
        out = np.unwrap(out, period=360.0, axis=1)
        return out.reshape(lead + (15,))

    def angles_from_markers(
        self, markers: ArrayLike, *, sequence: str | RotationSequence | Mapping[str, str] = "clinical"
    ) -> NDArray[np.float64]:
        """The 15 right-side variables (degrees) from markers (..., n_frames, n_markers, 3); ``sequence`` as in
        :meth:`angles_from_rotations`."""
        return self.angles_from_rotations(self.rotations_from_markers(markers), sequence=sequence)


def _per_joint_sequences(
    sequence: str | RotationSequence | Mapping[str, str], joints: tuple[str, ...]
) -> Mapping[str, str] | None:
    """``sequence`` as joint -> Cardan sequence (``"clinical"`` or a mapping), or None for one sequence for all.

    A mapping must name every one of ``joints`` (it may name the others of
    :data:`JOINTS` too) and nothing else.
    """
    from mocapfda.angles import CLINICAL_SEQUENCES

    if isinstance(sequence, str) and sequence == "clinical":
        return CLINICAL_SEQUENCES
    if not isinstance(sequence, Mapping):
        return None
    unknown = set(sequence) - set(JOINTS)
    missing = set(joints) - set(sequence)
    if unknown or missing:
        optional = [j for j in JOINTS if j not in joints]
        raise ValueError(
            f"sequence mapping must name exactly the joints {joints}"
            + (f" (and may name {optional})" if optional else "")
            + f"; unknown {sorted(unknown)}, missing {sorted(missing)}"
        )
    for joint, seq in sequence.items():
        if not isinstance(seq, str) or sorted(seq) != ["x", "y", "z"]:
            raise ValueError(f"sequence for {joint!r} must be a Cardan sequence such as 'yxz', got {seq!r}")
    return sequence


def build_model(height_m: float) -> LowerLimbModel:
    """The lower-limb model of a subject of the given height (metres).

    Examples
    --------
    >>> m = build_model(1.68)
    >>> m.marker_names[:3]
    ('RASI', 'LASI', 'SACR')
    >>> m.calibration[0].round(12) + 0.0  # pelvis: technical Z (RASI -> LASI) is anatomical Y
    array([[-1.,  0.,  0.],
           [ 0.,  0.,  1.],
           [ 0.,  1.,  0.]])
    """
    anthro = Anthropometry.from_height(height_m)
    local = _local_markers(anthro)
    names: list[str] = []
    coords: list[NDArray[np.float64]] = []
    seg_index: list[int] = []
    for k, seg in enumerate(SEGMENTS):
        names.extend(_SEGMENT_MARKERS[seg])
        coords.append(local[seg])
        seg_index.extend([k] * 3)
    local_all = np.concatenate(coords)
    # The technical frame of the nominal markers, expressed in the segment
    # frame, is constant; its transpose maps technical to anatomical axes.
    tech_local = _technical_rotation(local_all.reshape(len(SEGMENTS), 3, 3))
    calibration = np.swapaxes(tech_local, -1, -2).copy()
    for arr in (local_all, calibration):
        arr.flags.writeable = False
    seg_arr = np.asarray(seg_index, dtype=np.intp)
    seg_arr.flags.writeable = False
    return LowerLimbModel(anthro, tuple(names), local_all, seg_arr, calibration)
