"""Relative rotations between segments and their Cardan/Euler angle decompositions.

Conventions
-----------
Rotation matrices act on column vectors and their columns are a segment's axes
in the reference (parent or laboratory) frame.  The elementary rotations are the
paper's equations (1)-(3)::

    Rx(t) = [[1, 0, 0], [0, cos t, -sin t], [0, sin t, cos t]]
    Ry(t) = [[cos t, 0, sin t], [0, 1, 0], [-sin t, 0, cos t]]
    Rz(t) = [[cos t, -sin t, 0], [sin t, cos t, 0], [0, 0, 1]]

A *sequence* names three axes, e.g. ``"xyz"``, and angles ``(a, b, c)`` go with
them in order.

* **intrinsic** (rotating axes; the biomechanics default): ``"xyz"`` means rotate
  by ``a`` about X, then by ``b`` about the *new* Y, then by ``c`` about the
  *newest* Z, i.e. ``R = Rx(a) @ Ry(b) @ Rz(c)``.  This is scipy's upper-case
  ``Rotation.from_euler("XYZ", ...)``.
* **extrinsic** (fixed axes): ``"xyz"`` means rotate about the fixed X, then the
  fixed Y, then the fixed Z, i.e. ``R = Rz(c) @ Ry(b) @ Rx(a)``.  This is scipy's
  lower-case ``from_euler("xyz", ...)``.

The paper's equation (4), ``R = Rx Ry Rz`` with angles (theta, phi, psi) about
X, Y, Z, is :data:`PAPER_SEQUENCE` (intrinsic ``"xyz"``) and the default of
:func:`joint_angles`.

Angle ranges (before unwrapping): first and third angles in (-180, 180]; the
middle angle in [-90, 90] for Cardan (Tait-Bryan) sequences and [0, 180] for
proper Euler sequences.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mocapfda._validate import check_finite, real_array
from mocapfda.frames import (
    SegmentFrames,
    _describe_indices,
    dot3,
    for_each_block,
    is_constructed_rotation,
)

__all__ = [
    "CLINICAL_SEQUENCES",
    "PAPER_SEQUENCE",
    "SEQUENCES",
    "BranchSwitchWarning",
    "FarBranchWarning",
    "GimbalLockWarning",
    "RotationSequence",
    "angles_to_rotation",
    "avoiding_sequence",
    "joint_angles",
    "relative_rotation",
    "rotation_to_angles",
]

#: The 6 Cardan (Tait-Bryan) sequences followed by the 6 proper Euler sequences.
SEQUENCES: tuple[str, ...] = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz")

_AXIS = {"x": 0, "y": 1, "z": 2}

#: Frames whose middle-angle "distance to the singularity" (|cos b| for Cardan,
#: |sin b| for Euler) is below this use the gimbal-lock convention (third angle
#: 0).  sqrt(machine epsilon) balances the two errors: the general formulas lose
#: about eps/|cos b| there, the convention misfits R by about |cos b|.
_SINGULAR = float(np.sqrt(np.finfo(np.float64).eps))


class GimbalLockWarning(UserWarning):
    """The middle angle is close to the singular value of the sequence.

    There the first and third angles are ill-conditioned (only their sum or
    difference is well defined); consider another sequence.
    """


class FarBranchWarning(GimbalLockWarning):
    """The joint's middle rotation stays beyond (or near) the sequence's singularity for most of the recording.

    A Cardan middle angle is kept within +-90 degrees; a joint whose middle rotation is really beyond 90
    for the whole trial (axes of two segments defined differently, e.g. a model whose thigh's Z is the
    pelvis' Y) is decomposed on the other branch: first and third angles near +-180 and a middle angle
    folded back, with no crossing for :class:`BranchSwitchWarning` to see. Raised when the first and third
    angles are both beyond 135 degrees in more than half the frames, or the middle angle within 15 degrees
    of its singular value there; the message names a sequence to try.
    """


class BranchSwitchWarning(GimbalLockWarning):
    """The decomposition switched branch: the joint rotated through the sequence's singularity.

    Seen as the first and third angles swinging by about 180 degrees while the
    middle one turns back near +-90 (Cardan) or 0/180 (Euler), also when the
    middle angle passes the singularity between two frames or a few degrees
    away from it (so that :class:`GimbalLockWarning`'s tolerance misses it).
    The message names the frames and a sequence that avoids it
    (:func:`avoiding_sequence`).  A subclass of :class:`GimbalLockWarning`,
    so filters for that catch this too.
    """


def _check_sequence(sequence: object) -> str:
    if not isinstance(sequence, str):
        raise TypeError(f"sequence must be a string such as 'xyz', got {type(sequence).__name__}")
    if sequence.lower() in SEQUENCES and sequence not in SEQUENCES:
        # Upper case means "intrinsic" in scipy; accepting it here while
        # intrinsic= says otherwise would silently mix conventions.
        raise ValueError(
            f"rotation sequence {sequence!r}: use lower case and say the convention with intrinsic=: "
            f"scipy's {sequence.upper()!r} (rotating axes) is sequence={sequence.lower()!r}, intrinsic=True; "
            f"scipy's {sequence.lower()!r} (fixed axes) is intrinsic=False"
        )
    if sequence not in SEQUENCES:
        raise ValueError(
            f"unknown rotation sequence {sequence!r}; valid sequences are {', '.join(SEQUENCES)} "
            "(Cardan/Tait-Bryan then proper Euler)"
        )
    return sequence


@dataclass(frozen=True)
class RotationSequence:
    """An angle sequence with its convention, e.g. ``RotationSequence("xyz", intrinsic=True)``."""

    sequence: str
    intrinsic: bool = True

    def __post_init__(self) -> None:
        _check_sequence(self.sequence)


#: The paper's equation (4): ``R = Rx(theta) Ry(phi) Rz(psi)``, intrinsic "xyz".
#:
#: Safe where the rotation about the *middle* axis (Y) stays well inside
#: +-90 degrees, or the large rotation is about X: the paper's robot arm
#: (130 degrees of flexion about the hinge, X, the first angle), and hip,
#: knee and ankle in level walking (flexion about Y: knee up to ~65, hip
#: -10..+35 degrees).  Not safe for knee or hip flexion beyond ~80 degrees
#: (squats, jumps, stairs, sitting): there the middle angle folds back at 90
#: and the other two swing by ~180 (a :class:`BranchSwitchWarning`); nor for
#: the foot relative to the lab, whose pitch (the middle angle here) peaks
#: at 54-65 degrees in the simulated walking with nominal markers, where
#: heading and roll, the first and third angles, swing over 1.7-3 times
#: their pitch-first range, and at up to 87 degrees with 2-cm placement
#: errors, within 3 degrees of the singularity (both measured in
#: ``tests/test_angles_branches.py``).  Use
#: :data:`CLINICAL_SEQUENCES` (the built-in ``lower_limb`` model does).
PAPER_SEQUENCE = RotationSequence("xyz", intrinsic=True)

#: Clinical (flexion-first) intrinsic sequences per joint, in the package's
#: segment axes (X anterior, Y to the subject's left, Z up / along the limb,
#: as in :mod:`mocapfda.simulate.gait_model` and the paper), child relative to
#: parent:
#:
#: ========  ======  ===========================================================
#: joint     seq     angles, in order
#: ========  ======  ===========================================================
#: hip       "yxz"   flexion, ab/adduction, internal/external rotation
#: knee      "yxz"   flexion, varus/valgus, internal/external rotation
#: ankle     "yxz"   dorsi/plantarflexion, inversion/eversion, int./ext. rotation
#: pelvis    "zxy"   rotation, obliquity, tilt (pelvis relative to the lab)
#: foot      "yxz"   pitch, roll, progression (foot relative to the lab)
#: ========  ======  ===========================================================
#:
#: Hip, knee and ankle: the joint coordinate system of Grood and Suntay (J
#: Biomech Eng 1983) as adopted by the ISB (Wu et al., J Biomech 2002):
#: flexion about the proximal segment's medio-lateral axis, rotation about
#: the distal segment's long axis, ab/adduction about the floating axis
#: between them, which is intrinsic "yxz" in these axes (the ISB letters
#: differ: its Z is medio-lateral and Y the long axis).  The large rotation
#: comes first, where an intrinsic Cardan sequence has no range limit; the
#: middle (ab/adduction) stays small, far from the +-90 singularity.
#: Pelvis: rotation-obliquity-tilt as argued by Baker (Gait Posture 2001);
#: Plug-in Gait reports tilt first ("yxz"); pelvic angles are small in
#: walking, so either is safe there.  Foot: pitch first, like the other
#: joints' sagittal angle, because the foot's pitch in the lab is its large
#: rotation (in swing it peaks at 58-78 degrees in the simulated gait), so
#: it must not be the middle angle, as it is in "zyx" or the paper's "xyz",
#: where heading and roll become ill-conditioned; with "yxz" the middle
#: (roll) stays within about 30 degrees.
CLINICAL_SEQUENCES: Mapping[str, str] = MappingProxyType(
    {"hip": "yxz", "knee": "yxz", "ankle": "yxz", "pelvis": "zxy", "foot": "yxz"}
)


def _resolve(sequence: str | RotationSequence, intrinsic: bool | None) -> tuple[str, bool]:
    """Accept either a sequence string plus ``intrinsic`` or a RotationSequence."""
    if isinstance(sequence, RotationSequence):
        if intrinsic is not None and intrinsic != sequence.intrinsic:
            raise ValueError(
                f"intrinsic={intrinsic} contradicts the RotationSequence {sequence}; pass one or the other"
            )
        return sequence.sequence, sequence.intrinsic
    return _check_sequence(sequence), True if intrinsic is None else bool(intrinsic)


def _as_rotations(r: ArrayLike, name: str) -> tuple[NDArray[np.float64], bool]:
    """``(n, 3, 3)`` float view of ``r``; the flag says whether a single (3, 3) was given."""
    arr = real_array(r, name, what="a numeric array of rotation matrices")
    check_finite(arr, name, allow_nan=True)
    single = arr.ndim == 2
    if single:
        arr = arr[np.newaxis]
    if arr.ndim != 3 or arr.shape[1:] != (3, 3):
        raise ValueError(f"{name} must have shape (n_frames, 3, 3) or (3, 3), got {np.shape(r)}")
    return arr, single


def relative_rotation(r_parent: ArrayLike, r_child: ArrayLike) -> NDArray[np.float64]:
    """Child frame expressed in the parent frame: ``R_parent^T @ R_child`` per frame.

    Parameters
    ----------
    r_parent, r_child : array_like, shape (n_frames, 3, 3) or (3, 3)
        Segment rotations in laboratory coordinates (axes as columns).  A single
        matrix broadcasts against ``n_frames``.

    Returns
    -------
    ndarray, shape (n_frames, 3, 3)  (or (3, 3) if both inputs were single)

    Examples
    --------
    >>> import numpy as np
    >>> rz = angles_to_rotation([0, 0, 30])
    >>> np.allclose(relative_rotation(rz, rz), np.eye(3))
    True
    """
    p, sp = _as_rotations(r_parent, "r_parent")
    c, sc = _as_rotations(r_child, "r_child")
    if p.shape[0] != c.shape[0] and 1 not in (p.shape[0], c.shape[0]):
        raise ValueError(f"r_parent and r_child must have the same number of frames, got {p.shape[0]} and {c.shape[0]}")
    out = np.matmul(np.swapaxes(p, 1, 2), c)
    return out[0] if (sp and sc) else out


def _elementary(axis: int, t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Stack of elementary rotations about ``axis`` (equations (1)-(3)), shape (n, 3, 3)."""
    n = t.shape[0]
    c, s = np.cos(t), np.sin(t)
    m = np.zeros((n, 3, 3))
    i, j = [k for k in range(3) if k != axis]  # the two axes that rotate, in increasing order
    m[:, axis, axis] = 1.0
    m[:, i, i] = c
    m[:, j, j] = c
    # Rx, Rz have -sin above the diagonal (m[y, z], m[x, y]); Ry has it below
    # (m[z, x]) because the cyclic order in Y's plane is z -> x, not x -> z.
    sign = -1.0 if axis != 1 else 1.0
    m[:, i, j] = sign * s
    m[:, j, i] = -sign * s
    return m


def angles_to_rotation(
    angles: ArrayLike,
    sequence: str | RotationSequence = "xyz",
    *,
    intrinsic: bool | None = None,
    degrees: bool = True,
) -> NDArray[np.float64]:
    """Rotation matrices from three angles per frame.

    Parameters
    ----------
    angles : array_like, shape (n_frames, 3) or (3,)
        Angles ``(a, b, c)`` about the axes of ``sequence``, in that order.
    sequence : str or RotationSequence
        One of :data:`SEQUENCES` (lower case; the convention is ``intrinsic``,
        not the letter case as in scipy), or :data:`PAPER_SEQUENCE`.
    intrinsic : bool, optional
        True (the default for a string): rotating axes, ``"xyz"`` is
        ``Rx(a) @ Ry(b) @ Rz(c)``.  False: fixed axes, ``"xyz"`` is
        ``Rz(c) @ Ry(b) @ Rx(a)``.
    degrees : bool
        Angles in degrees (default) or radians.

    Returns
    -------
    ndarray, shape (n_frames, 3, 3) (or (3, 3) for a single triple)

    Examples
    --------
    >>> import numpy as np
    >>> r = angles_to_rotation([90, 0, 0])          # 90 degrees about X
    >>> np.round(r @ [0, 1, 0], 12) + 0.0
    array([0., 0., 1.])
    >>> np.allclose(angles_to_rotation([10, 20, 30], "xyz", intrinsic=False),
    ...             angles_to_rotation([30, 20, 10], "zyx"))
    True
    """
    seq, intr = _resolve(sequence, intrinsic)
    ang = real_array(angles, "angles", what="numeric, shape (n_frames, 3)")
    check_finite(ang, "angles", allow_nan=True)  # cos(inf) is NaN with a numpy warning; NaN frames are gaps
    single = ang.ndim == 1
    if single:
        ang = ang[np.newaxis]
    if ang.ndim != 2 or ang.shape[1] != 3:
        raise ValueError(f"angles must have shape (n_frames, 3) or (3,), got {np.shape(angles)}")
    if degrees:
        ang = np.deg2rad(ang)
    mats = [_elementary(_AXIS[ax], ang[:, k]) for k, ax in enumerate(seq)]
    # Intrinsic composes in the order given; extrinsic (fixed axes) in reverse.
    first, second, third = mats if intr else mats[::-1]
    out = first @ second @ third
    return out[0] if single else out


# An "entry getter" returns R[:, row, col] for a block of frames, using row
# `slot` of the block's scratch array if it has to compute it.  Passing a getter
# instead of the matrix lets joint_angles form only the five entries of
# R_parent^T R_child that a decomposition reads, instead of all nine.
_Entry = Callable[[int, int, int], NDArray[np.float64]]

#: scratch rows a decomposition block needs: five entries and one temporary
_SCRATCH_ROWS = 6


def _decompose_block(
    entry: _Entry,
    seq: str,
    intrinsic: bool,
    out: NDArray[np.float64],
    cond: NDArray[np.float64],
    scratch: NDArray[np.float64],
) -> None:
    """Angles (radians, wrapped) of one block into ``out`` (3, m), conditioning into ``cond`` (m,).

    ``out`` is angle-major so that every ufunc writes a contiguous run, and all
    intermediates go through ``scratch`` (6, m) (see ``frames.dot3`` for why).
    ``cond`` is |cos b| (Cardan) or |sin b| (Euler): 0 at gimbal lock, 1 far from it.
    """
    # Extrinsic "ijk" with angles (a, b, c) is R = Rk(c) Rj(b) Ri(a), i.e. the
    # intrinsic sequence "kji" with angles (c, b, a).
    axes = [_AXIS[ch] for ch in (seq if intrinsic else seq[::-1])]
    i, j = axes[0], axes[1]
    k = 3 - i - j  # the axis not among the first two
    # Sign of the permutation (i, j, k): +1 for the cyclic orders xyz, yzx, zxy.
    e = 1.0 if (j - i) % 3 == 1 else -1.0
    cardan = axes[2] != i
    a_out, b_out, c_out = (out[0], out[1], out[2]) if intrinsic else (out[2], out[1], out[0])
    tmp = scratch[5]
    r_ii = entry(i, i, 0)
    r_ij = entry(i, j, 1)
    r_ik = entry(i, k, 2)
    if cardan:
        # R = Ri(a) Rj(b) Rk(c): R[i,k] = e sin b, R[i,i] = cos b cos c,
        # R[i,j] = -e cos b sin c, R[j,k] = -e sin a cos b, R[k,k] = cos a cos b.
        np.multiply(r_ii, r_ii, out=cond)
        np.multiply(r_ij, r_ij, out=tmp)
        cond += tmp
        np.sqrt(cond, out=cond)  # |cos b|; np.hypot is 3x slower
        # atan2 form of b: accurate near +-90 where arcsin loses half the digits.
        # Signs are applied afterwards: atan2(-y, x) = -atan2(y, x) exactly.
        np.arctan2(r_ik, cond, out=b_out)
        np.arctan2(entry(j, k, 3), entry(k, k, 4), out=a_out)
        np.arctan2(r_ij, r_ii, out=c_out)
        if e > 0:
            np.negative(a_out, out=a_out)
            np.negative(c_out, out=c_out)
        else:
            np.negative(b_out, out=b_out)
    else:
        # R = Ri(a) Rj(b) Ri(c): R[i,i] = cos b, R[i,j] = sin b sin c,
        # R[i,k] = e sin b cos c, R[j,i] = sin a sin b, R[k,i] = -e cos a sin b.
        np.multiply(r_ij, r_ij, out=cond)
        np.multiply(r_ik, r_ik, out=tmp)
        cond += tmp
        np.sqrt(cond, out=cond)  # |sin b|
        np.arctan2(cond, r_ii, out=b_out)
        r_ji = entry(j, i, 4)
        r_ki = entry(k, i, 3)  # computed last: getters may use `tmp` as their own scratch
        np.multiply(r_ki, -e, out=tmp)
        np.arctan2(r_ji, tmp, out=a_out)
        np.multiply(r_ik, e, out=tmp)
        np.arctan2(r_ij, tmp, out=c_out)
    singular = np.flatnonzero(cond < _SINGULAR)
    if singular.size:
        # Gimbal lock: only a +- c is defined.  Convention: c = 0, and a then
        # follows from column j of R = Ri(a) Rj(b), which is Ri(a) e_j.
        r_kj = entry(k, j, 0)[singular]
        r_jj = entry(j, j, 1)[singular]
        a_out[singular] = np.arctan2(e * r_kj, r_jj)
        c_out[singular] = 0.0


def _unwrap_inplace(x: NDArray[np.float64]) -> None:
    """``np.unwrap`` (period 2 pi) of a NaN-free series, in place.

    Several times faster than ``np.unwrap`` on long series, and more accurate:
    the wraps are counted as integers and multiplied by 2 pi once, instead of
    accumulating rounded multiples of 2 pi.  Wraps are rare (joint angles cross
    +-180 seldom), so the running total is built from the wrap positions only
    rather than by a cumulative sum over every frame.
    """
    n = x.shape[0]
    two_pi = 2.0 * np.pi
    wraps = np.empty(n - 1)

    def work(lo: int, hi: int) -> None:
        d = wraps[lo:hi]
        np.subtract(x[lo + 1 : hi + 1], x[lo:hi], out=d)
        d *= 1.0 / two_pi
        np.rint(d, out=d)  # a jump of more than half a turn is a wrap

    for_each_block(n - 1, work)
    at = np.flatnonzero(wraps)
    if at.size == 0:
        return
    turns = np.cumsum(wraps[at])  # total turns removed after each wrap
    # Frames at[m] + 1 .. at[m + 1] (inclusive) are shifted by turns[m].
    bounds = np.append(at + 1, n)
    x[at[0] + 1 :] -= two_pi * np.repeat(turns, np.diff(bounds))


def _unwrap(x: NDArray[np.float64]) -> None:
    """Unwrap a column in place; NaN frames stay NaN and the gaps are bridged."""
    if not np.isnan(x.sum()):  # one fast reduction instead of a NaN mask in the common case
        _unwrap_inplace(x)
        return
    ok = ~np.isnan(x)
    if ok.sum() > 1:
        # np.unwrap would turn everything after a NaN into NaN.
        y = x[ok]
        _unwrap_inplace(y)
        x[ok] = y


def avoiding_sequence(sequence: str, intrinsic: bool = True) -> str:
    """The intrinsic Cardan sequence that puts the rotation which hit the singularity first.

    A branch switch of ``sequence`` means the joint turned far about its
    *middle* axis (Cardan: past +-90 degrees) or stayed near the first
    axis (Euler: middle near 0 or 180).  The first angle of an intrinsic
    Cardan sequence has no range limit, so the suggestion starts with that
    axis: middle axis first for Cardan (``"xyz"`` -> ``"yxz"``, the
    clinical knee sequence in the lab's axes), first axis then the middle
    for Euler (``"zxz"`` -> ``"zxy"``).

    Examples
    --------
    >>> avoiding_sequence("xyz"), avoiding_sequence("zxz"), avoiding_sequence("xyz", intrinsic=False)
    ('yxz', 'zxy', 'yzx')
    """
    seq = _check_sequence(sequence)
    seq = seq if intrinsic else seq[::-1]  # extrinsic "ijk" is intrinsic "kji"
    if seq[0] != seq[2]:
        return seq[1] + seq[0] + seq[2]
    rest = ({"x", "y", "z"} - {seq[0], seq[1]}).pop()
    return seq[0] + seq[1] + rest


#: Frames whose middle angle is within this of the singular value count as "near" it
#: when looking for branch switches (well beyond the gimbal warning's 3 degrees: a
#: joint that passes the singularity a few degrees away still swings the other two angles).
_BRANCH_ZONE_DEG = 30.0
#: Both outer angles must change by more than this across a visit near the singularity.
_BRANCH_JUMP = np.deg2rad(90.0)
#: ... while the middle angle changes by at most this per frame (a sampled motion):
#: independent rotations, one per frame, swing every angle and are no branch switch.
_BRANCH_MAX_STEP = np.deg2rad(15.0)


def _branch_switches(ang: NDArray[np.float64], cond: NDArray[np.float64]) -> list[tuple[int, int, int, float, float]]:
    """Passages near the singularity across which the first and third angles both swing by > 90 degrees.

    ``ang`` (3, n) wrapped radians, ``cond`` |cos b| (Cardan) or |sin b| (Euler).
    A *visit* is a run of consecutive frames within 30 degrees of the
    singularity (``cond < sin 30``) whose middle angle moves by at most 15
    degrees per frame (a sampled motion, not unrelated rotations), taken with
    the frame on either side, which must be outside the zone (so the motion
    is seen on both sides).  Each closest approach inside a visit (a minimum
    of ``cond``, prominence 0.03) is one candidate; the outer angles'
    changes are summed from the frame before it to the frame after it where
    ``cond`` peaks again or leaves the zone.  So a joint that passes the
    singularity and comes back (two switches inside one visit) shows both,
    and one that passes it between two frames (the minimum then spans the
    two) too.  Returns ``(first, last, closest, change_a, change_c)`` per
    switch (frames, radians).
    """
    from scipy.signal import find_peaks

    edge = float(np.sin(np.deg2rad(_BRANCH_ZONE_DEG)))
    n = cond.shape[0]
    with np.errstate(invalid="ignore"):
        zone = cond < edge  # NaN frames are not in the zone
        smooth = np.abs(np.diff(ang[1])) <= _BRANCH_MAX_STEP  # NaN steps are not smooth
    if not zone[1:-1].any():
        return []
    # visits: zone runs linked by smooth steps, including the smooth steps in and out of the zone
    link = zone[:-1] & zone[1:] & smooth
    first = np.flatnonzero(zone & ~np.concatenate([[False], link]))
    last = np.flatnonzero(zone & ~np.concatenate([link, [False]]))
    # step in from outside the zone (or the recording starts in it), and out likewise
    ok = (first == 0) | (~zone[first - 1] & smooth[first - 1])
    ok &= (last == n - 1) | (~zone[np.minimum(last + 1, n - 1)] & smooth[np.minimum(last, n - 2)])
    first, last = first[ok], last[ok]
    if not first.size:
        return []
    # the visits' frames (with the outside frame each side), one after the other: a short array
    starts, stops = np.maximum(first - 1, 0), np.minimum(last + 1, n - 1)
    frames = np.concatenate([np.arange(f, e + 1) for f, e in zip(starts, stops)])
    values = np.minimum(cond[frames], edge)  # outside frames read as the zone's edge
    closest, _ = find_peaks(-values, prominence=0.03)  # minima of cond
    if not closest.size:
        return []
    tops, _ = find_peaks(values, prominence=0.03)
    ends = np.cumsum(stops - starts + 1)
    visit_ends = np.concatenate([ends - (stops - starts + 1), ends - 1])  # first and last position of each visit
    bounds = np.union1d(np.union1d(np.flatnonzero(values >= edge), tops), visit_ends)
    pos = np.searchsorted(bounds, closest)
    inside = (pos > 0) & (pos < bounds.size) & ~np.isin(closest, bounds)  # seen on both sides
    closest, pos = closest[inside], pos[inside]
    lo, hi, at = frames[bounds[pos - 1]], frames[bounds[pos]], frames[closest]

    out = []
    for a, b, c in zip(lo, hi, at):  # few: one per closest approach
        # frame-to-frame changes wrapped to [-pi, pi), summed across the approach
        step = (np.diff(ang[[0, 2], a : b + 1], axis=1) + np.pi) % (2.0 * np.pi) - np.pi
        da, dc = np.nansum(step, axis=1)
        if abs(da) > _BRANCH_JUMP and abs(dc) > _BRANCH_JUMP:
            out.append((int(a), int(b), int(c), float(da), float(dc)))
    return out


def _far_branch(
    ang: NDArray[np.float64], cond: NDArray[np.float64], seq: str, intrinsic: bool, kind: str, stacklevel: int
) -> None:
    """:class:`FarBranchWarning` where most frames sit on the far branch or near the singularity."""
    outer = (np.abs(ang[0]) > np.deg2rad(135.0)) & (np.abs(ang[2]) > np.deg2rad(135.0))
    close = cond < np.sin(np.deg2rad(15.0))
    for share, what in (
        (outer.mean(), "its first and third angles are both beyond 135 degrees"),
        (close.mean(), f"its middle angle is within 15 degrees of {kind}"),
    ):
        if share > 0.5:
            better = avoiding_sequence(seq, intrinsic)
            warnings.warn(
                f"sequence {seq!r}: in {100 * share:.0f} % of the frames {what}, so the joint's middle rotation "
                f"is near or beyond the sequence's singularity for most of the recording and the angles are "
                f"on a branch that reads far from the clinical ones (no crossing shows it). Check that the two "
                f"segments' axes follow one convention, or use sequence={better!r} (intrinsic)",
                FarBranchWarning,
                stacklevel=stacklevel,
            )
            return


def _finish(
    ang: NDArray[np.float64],
    cond: NDArray[np.float64],
    seq: str,
    intrinsic: bool,
    *,
    degrees: bool,
    unwrap: bool,
    gimbal_tol_deg: float,
    stacklevel: int,
) -> NDArray[np.float64]:
    """Gimbal / branch warnings, unwrapping and units (the parts that need the whole series) on ``ang`` (3, n)."""
    # |cos b| (Cardan) or |sin b| (Euler) below sin(tol) <=> b within tol of the singular value.
    near = np.flatnonzero(cond < np.sin(np.deg2rad(gimbal_tol_deg)))
    switches = _branch_switches(ang, cond) if ang.shape[1] > 1 else []
    kind = "+-90" if seq[0] != seq[2] else "0 or 180"
    parts = []
    if switches:
        better = avoiding_sequence(seq, intrinsic)
        where = "; ".join(
            f"frames {a}-{b} (closest at frame {c}, middle angle {np.rad2deg(ang[1, c]):.1f}; first angle "
            f"{np.rad2deg(da):+.0f}, third {np.rad2deg(dc):+.0f} degrees)"
            for a, b, c, da, dc in switches[:5]
        ) + (f"; ... ({len(switches)} in total)" if len(switches) > 5 else "")
        parts.append(
            f"decomposition branch switch: the middle angle of sequence {seq!r} turns back near {kind} while the "
            f"first and third angles swing by about 180 degrees, in {where}. The joint rotated through the "
            f"sequence's singularity, which {seq!r} cannot follow (the middle angle folds back). Use "
            f"sequence={better!r} (intrinsic), which puts that rotation first; for lower-limb joints see "
            "mocapfda.angles.CLINICAL_SEQUENCES."
        )
    if near.size:
        parts.append(
            f"gimbal lock: the middle angle of sequence {seq!r} is within {gimbal_tol_deg:g} degrees of {kind} "
            f"in frames {_describe_indices(near)}; the first and third angles are ill-conditioned there "
            "(where exactly singular the third angle is set to 0). Consider another sequence."
        )
    if parts:
        warnings.warn(
            " ".join(parts),
            BranchSwitchWarning if switches else GimbalLockWarning,
            stacklevel=stacklevel,
        )
    elif ang.shape[1] > 1:
        _far_branch(ang, cond, seq, intrinsic, kind, stacklevel + 1)
    if unwrap and ang.shape[1] > 1:
        _unwrap(ang[0])
        _unwrap(ang[2])
    if degrees:
        np.rad2deg(ang, out=ang)
    # (n, 3) view of the angle-major buffer: no copy; np.ascontiguousarray it if C order matters
    return ang.T


def _check_options(gimbal_tol_deg: float) -> float:
    try:
        tol = float(gimbal_tol_deg)
    except (TypeError, ValueError):
        raise TypeError(f"gimbal_tol_deg must be a number of degrees, got {gimbal_tol_deg!r}") from None
    if not 0.0 <= tol < 90.0:
        raise ValueError(f"gimbal_tol_deg must be in [0, 90) degrees, got {gimbal_tol_deg!r}")
    return tol


def _not_rotation_block(r: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Frames of a block (m, 3, 3) that are not proper rotations to 1e-6 (NaN frames pass).

    Orthonormal with det +1 <=> |X| = |Y| = 1, X . Y = 0 and Z = X x Y, which
    costs a third of forming R^T R and a determinant.
    """
    x, y, z = r.transpose(2, 1, 0)  # (3, m) component stacks of the three axes
    err, t, u = np.empty((3, r.shape[0]))

    def worst(value: NDArray[np.float64]) -> None:
        np.abs(value, out=value)
        np.maximum(err, value, out=err)

    err.fill(0.0)
    for a, b, target in ((x, x, 1.0), (y, y, 1.0), (x, y, 0.0)):
        dot3(a, b, t, u)
        t -= target
        worst(t)
    for r_, p, q in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):  # Z - X x Y, component r_
        np.multiply(x[p], y[q], out=t)
        np.multiply(x[q], y[p], out=u)
        t -= u
        t -= z[r_]
        worst(t)
    return err > 1e-6  # NaN compares False: gaps are not an error


def _check_rotations(r: NDArray[np.float64], name: str) -> None:
    """Raise unless every frame of ``r`` is a rotation; output of segment_frames passes unchecked."""
    if is_constructed_rotation(r):
        return
    bad = np.empty(r.shape[0], dtype=bool)

    def work(lo: int, hi: int) -> None:
        with np.errstate(invalid="ignore"):
            bad[lo:hi] = _not_rotation_block(r[lo:hi])

    for_each_block(r.shape[0], work)
    if bad.any():
        raise ValueError(
            f"{name} is not a rotation matrix (orthonormal, det +1, to 1e-6) in frames "
            f"{_describe_indices(np.flatnonzero(bad))}; build frames with segment_frames(), check that "
            "the axes are the columns (not the rows), or re-orthonormalise (scipy Rotation.from_matrix)"
        )


def rotation_to_angles(
    r: ArrayLike,
    sequence: str | RotationSequence = "xyz",
    *,
    intrinsic: bool | None = None,
    degrees: bool = True,
    unwrap: bool = True,
    gimbal_tol_deg: float = 3.0,
    check: bool = True,
) -> NDArray[np.float64]:
    """Decompose rotation matrices into three angles of ``sequence``.

    Parameters
    ----------
    r : array_like, shape (n_frames, 3, 3) or (3, 3)
        Rotation matrices.
    sequence, intrinsic
        As in :func:`angles_to_rotation` (intrinsic unless ``intrinsic=False``).
    degrees : bool
        Return degrees (default) or radians.
    unwrap : bool
        Unwrap the first and third angles along frames (as ``np.unwrap`` in
        radians), so a series crossing +-180 stays continuous and may leave
        (-180, 180].  The middle angle is never unwrapped: it is confined to
        [-90, 90] (Cardan) or [0, 180] (Euler) by the decomposition itself, and a
        motion through its limit shows as a reflection of the middle angle with
        jumps of 180 in the other two.  NaN frames stay NaN and are bridged.
    gimbal_tol_deg : float
        Issue one :class:`GimbalLockWarning` listing the frames whose middle
        angle is within this many degrees of +-90 (Cardan) or of 0 or 180
        (Euler).  The returned angles there are still exact decompositions;
        only where the middle angle is singular to about 1e-8 rad is the
        third angle set to 0, the first then carrying the whole rotation.
    check : bool
        Verify that each matrix is orthonormal with det +1 (to 1e-6); rotations
        made by :func:`~mocapfda.frames.segment_frames` are known to be and
        are not re-checked.

    Returns
    -------
    ndarray, shape (n_frames, 3) (or (3,) for one matrix)
        A transposed view of an angle-major buffer (each angle series contiguous).

    Examples
    --------
    >>> import numpy as np
    >>> r = angles_to_rotation([10.0, -20.0, 30.0], "zxz")
    >>> np.round(rotation_to_angles(r, "zxz"), 10)
    array([-170.,   20., -150.])
    >>> np.round(rotation_to_angles(angles_to_rotation([10.0, 20.0, 30.0]), "xyz"), 10)
    array([10., 20., 30.])
    """
    seq, intr = _resolve(sequence, intrinsic)
    tol = _check_options(gimbal_tol_deg)
    rot, single = _as_rotations(r, "r")
    if check:
        _check_rotations(rot, "r")
    n = rot.shape[0]
    ang = np.empty((3, n))
    cond = np.empty(n)

    def work(lo: int, hi: int) -> None:
        blk = rot[lo:hi]
        scratch = np.empty((_SCRATCH_ROWS, hi - lo))
        with np.errstate(invalid="ignore"):  # NaN frames are expected
            _decompose_block(lambda row, col, slot: blk[:, row, col], seq, intr, ang[:, lo:hi], cond[lo:hi], scratch)

    for_each_block(n, work)
    out = _finish(ang, cond, seq, intr, degrees=degrees, unwrap=unwrap, gimbal_tol_deg=tol, stacklevel=3)
    return out[0] if single else out


def joint_angles(
    r_parent: ArrayLike | SegmentFrames,
    r_child: ArrayLike | SegmentFrames,
    sequence: str | RotationSequence = PAPER_SEQUENCE,
    *,
    intrinsic: bool | None = None,
    degrees: bool = True,
    unwrap: bool = True,
    gimbal_tol_deg: float = 3.0,
    check: bool = True,
) -> NDArray[np.float64]:
    """Joint angles: the child segment's rotation relative to the parent, decomposed.

    Equivalent to ``rotation_to_angles(relative_rotation(r_parent, r_child), ...)``
    but computes only the five entries of ``R_parent^T R_child`` the
    decomposition needs, block by block, which is what makes it fast.

    Parameters
    ----------
    r_parent, r_child : SegmentFrames or array_like, shape (n_frames, 3, 3)
        Segment frames in laboratory coordinates: outputs of
        :func:`~mocapfda.frames.segment_frames` or their ``rotation`` arrays
        (or views of them; these are orthonormal by construction and read-only,
        so ``check`` skips them), or any rotation arrays.  One of them may be a
        single (3, 3) matrix (e.g. the laboratory frame).
    sequence : str or RotationSequence
        Default :data:`PAPER_SEQUENCE`, the paper's ``R = Rx Ry Rz``.
    intrinsic, degrees, unwrap, gimbal_tol_deg, check
        As in :func:`rotation_to_angles`; ``check`` verifies both inputs.

    Returns
    -------
    ndarray, shape (n_frames, 3)
        Angles ``(a, b, c)`` about the sequence's axes (for the paper: theta about
        X, phi about Y, psi about Z).  A transposed view of an angle-major buffer
        (each angle series contiguous); ``np.ascontiguousarray`` it if C order matters.

    Examples
    --------
    >>> import numpy as np
    >>> parent = angles_to_rotation([[0, 0, 40.0], [0, 0, 45.0]])
    >>> child = parent @ angles_to_rotation([[30.0, 5.0, -2.0], [35.0, 5.0, -2.0]])
    >>> np.round(joint_angles(parent, child), 10)
    array([[30.,  5., -2.],
           [35.,  5., -2.]])

    From markers (thigh and shank frames by Gram-Schmidt):

    >>> from mocapfda.frames import segment_frames
    >>> thigh = segment_frames([0, 0, 0.5], [0, 0, 1.0], [0.1, 0, 0.7])     # knee, hip, front
    >>> s, c = np.sin(np.deg2rad(30)), np.cos(np.deg2rad(30))
    >>> shank = segment_frames([0, 0.4 * s, 0.5 - 0.4 * c], [0, 0, 0.5],  # ankle, knee,
    ...                        [0.1, 0.2 * s, 0.5 - 0.2 * c])             # front
    >>> np.round(joint_angles(thigh, shank), 9) + 0.0  # 30 degrees about X
    array([[30.,  0.,  0.]])
    """
    seq, intr = _resolve(sequence, intrinsic)
    tol = _check_options(gimbal_tol_deg)
    p, _ = _as_rotations(r_parent.rotation if isinstance(r_parent, SegmentFrames) else r_parent, "r_parent")
    c, _ = _as_rotations(r_child.rotation if isinstance(r_child, SegmentFrames) else r_child, "r_child")
    if p.shape[0] != c.shape[0] and 1 not in (p.shape[0], c.shape[0]):
        raise ValueError(f"r_parent and r_child must have the same number of frames, got {p.shape[0]} and {c.shape[0]}")
    if check:
        _check_rotations(p, "r_parent")
        _check_rotations(c, "r_child")
    n = max(p.shape[0], c.shape[0])
    p = np.broadcast_to(p, (n, 3, 3))
    c = np.broadcast_to(c, (n, 3, 3))
    ang = np.empty((3, n))
    cond = np.empty(n)

    def work(lo: int, hi: int) -> None:
        # (3, m) component stacks of each axis: axis[col][r] = R[:, r, col]
        pb = p[lo:hi].transpose(2, 1, 0)
        cb = c[lo:hi].transpose(2, 1, 0)
        scratch = np.empty((_SCRATCH_ROWS, hi - lo))

        def entry(row: int, col: int, slot: int) -> NDArray[np.float64]:
            # (P^T C)[row, col] = parent axis `row` . child axis `col`
            return dot3(pb[row], cb[col], scratch[slot], scratch[5])

        with np.errstate(invalid="ignore"):  # NaN frames are expected
            _decompose_block(entry, seq, intr, ang[:, lo:hi], cond[lo:hi], scratch)

    for_each_block(n, work)
    return _finish(ang, cond, seq, intr, degrees=degrees, unwrap=unwrap, gimbal_tol_deg=tol, stacklevel=3)
