"""Segment frames from markers by Gram-Schmidt (the paper's "embedded vector basis").

Three markers fix a rigid segment: two give the long axis Z (``z_start -> z_end``)
and a third, off the long axis, fixes a plane.  Gram-Schmidt orthogonalisation of
``plane - z_start`` against Z gives the second axis (X by default, the paper's
anterior-posterior axis) and a cross product completes a right-handed frame.

A frame is stored as a rotation matrix whose *columns* are the unit X, Y, Z axes
in laboratory coordinates (the package-wide convention), so ``R @ p_local + origin``
is the laboratory position of a point given in segment coordinates.

The computation is written component by component on blocks of frames: on
millions of frames this is several times faster than ``np.cross``/``einsum`` on
``(n, 3)`` arrays, because every temporary stays in the CPU cache and numpy never
allocates (and page-faults) frame-sized scratch arrays.  Blocks of long inputs
run on a small thread pool (``MOCAPFDA_NUM_THREADS``, default the usable CPUs up
to 4; set it to 1 to stay single-threaded).
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mocapfda import _parallel
from mocapfda._validate import check_finite, real_array

__all__ = ["SegmentFrames", "axes_frames", "segment_frames"]

#: Frames processed per block by the component-wise kernels: 32 Ki frames keep a
#: block's inputs, outputs and scratch (~20 vectors of 256 KiB) in L2/L3 cache
#: while making numpy's per-call overhead (~1 us) and the threads' hand-overs of
#: the GIL between calls negligible (measured on 2 cores, 1 M frames: 16 Ki
#: frames per block 43 ms for segment_frames and 45 ms for joint_angles, 32 Ki
#: 35 and 35 ms; 64 Ki no better).
CHUNK = 32768


def for_each_block(n: int, work: Callable[[int, int], None]) -> None:
    """Call ``work(lo, hi)`` for consecutive blocks of ``CHUNK`` frames, on the shared pool."""
    _parallel.for_each_block(n, work, CHUNK)


#: Read-only rotation buffers made by segment_frames, by id (entries vanish with the buffers).
_CONSTRUCTED: weakref.WeakValueDictionary[int, np.ndarray] = weakref.WeakValueDictionary()


def is_constructed_rotation(r: np.ndarray) -> bool:
    """Whether ``r`` is (a view of) rotations made by :func:`segment_frames`.

    Those are orthonormal with det +1 by construction (or NaN) and read-only,
    so consumers such as ``joint_angles`` need not re-check them.  Copies,
    hand-made arrays and anything writeable are not recognised.
    """
    owner = r if r.base is None else r.base  # numpy collapses view chains to the owning array
    return isinstance(owner, np.ndarray) and not owner.flags.writeable and _CONSTRUCTED.get(id(owner)) is owner


_ORIGINS = ("z_start", "z_end", "midpoint", "plane")
_PLANE_AXES = ("x", "y")


def _describe_indices(idx: NDArray[np.intp], limit: int = 5) -> str:
    """Short human-readable list of frame indices: the first few and a count."""
    shown = ", ".join(str(int(i)) for i in idx[:limit])
    more = f", ... ({idx.size} frames in total)" if idx.size > limit else f" ({idx.size} frame(s))"
    return f"[{shown}{more}]"


def as_points(value: ArrayLike, name: str) -> NDArray[np.float64]:
    """Validate marker positions: ``(n_frames, 3)`` or a single ``(3,)`` point.

    Returns a float64 ``(n_frames, 3)`` array (a ``(3,)`` input becomes ``(1, 3)``).
    """
    arr = real_array(value, name, what="a numeric array of marker positions with shape (n_frames, 3)", booleans=False)
    check_finite(arr, name, allow_nan=True)  # NaN marks a frame where the marker was not seen
    if arr.ndim == 1:
        arr = arr[np.newaxis, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(
            f"{name} must have shape (n_frames, 3) (or (3,) for one frame), got {np.shape(value)}; "
            "pass one row of x, y, z laboratory coordinates per frame"
        )
    return arr


@dataclass(frozen=True)
class SegmentFrames:
    """Segment coordinate frames over time.

    Attributes
    ----------
    rotation : ndarray, shape (n_frames, 3, 3)
        ``rotation[t][:, 0]``, ``[:, 1]``, ``[:, 2]`` are the segment's unit X, Y, Z
        axes in laboratory coordinates at frame ``t`` (orthonormal, det = +1).
        Frames whose markers had NaN are all-NaN.  The array is read-only and
        may be a non-contiguous view (it is laid out axis-major for speed);
        ``np.ascontiguousarray`` it if an API needs C order.
    origin : ndarray, shape (n_frames, 3)
        The segment origin in laboratory coordinates (read-only).

    Examples
    --------
    >>> import numpy as np
    >>> f = SegmentFrames(np.eye(3)[np.newaxis], np.array([[1.0, 2.0, 3.0]]))
    >>> f.to_local([[1.0, 2.0, 4.0]])
    array([[0., 0., 1.]])
    >>> f.to_global([[0.0, 0.0, 1.0]])
    array([[1., 2., 4.]])
    """

    rotation: NDArray[np.float64]
    origin: NDArray[np.float64]

    def __post_init__(self) -> None:
        rot = np.asarray(self.rotation, dtype=np.float64)
        org = np.asarray(self.origin, dtype=np.float64)
        if rot.ndim != 3 or rot.shape[1:] != (3, 3):
            raise ValueError(f"rotation must have shape (n_frames, 3, 3), got {rot.shape}")
        if org.shape != (rot.shape[0], 3):
            raise ValueError(
                f"origin must have shape (n_frames, 3) = ({rot.shape[0]}, 3) to match rotation, got {org.shape}"
            )
        # Freeze the data as well as the attributes: a frozen dataclass whose
        # arrays can be edited in place would not be frozen in any useful sense.
        rot = rot.view()
        org = org.view()
        rot.flags.writeable = False
        org.flags.writeable = False
        object.__setattr__(self, "rotation", rot)
        object.__setattr__(self, "origin", org)

    def __len__(self) -> int:
        return self.rotation.shape[0]

    @property
    def x_axis(self) -> NDArray[np.float64]:
        """Unit X axis per frame, ``(n_frames, 3)``."""
        return self.rotation[:, :, 0]

    @property
    def y_axis(self) -> NDArray[np.float64]:
        """Unit Y axis per frame, ``(n_frames, 3)``."""
        return self.rotation[:, :, 1]

    @property
    def z_axis(self) -> NDArray[np.float64]:
        """Unit Z axis per frame, ``(n_frames, 3)``."""
        return self.rotation[:, :, 2]

    def _points(self, points: ArrayLike) -> NDArray[np.float64]:
        p = as_points(points, "points")
        if p.shape[0] not in (1, len(self)):
            raise ValueError(f"points must have one row per frame ({len(self)}) or a single row, got {p.shape[0]} rows")
        return p

    def to_local(self, points: ArrayLike) -> NDArray[np.float64]:
        """Laboratory points -> segment coordinates, ``R^T (p - origin)`` per frame.

        ``points`` is ``(n_frames, 3)`` or one ``(3,)`` point used for every frame.
        """
        p = self._points(points) - self.origin
        # R^T v for each frame: component j is the dot product of axis j with v.
        return np.einsum("nkj,nk->nj", self.rotation, p)

    def to_global(self, points: ArrayLike) -> NDArray[np.float64]:
        """Segment coordinates -> laboratory points, ``R p + origin`` per frame."""
        p = self._points(points)
        return np.einsum("njk,nk->nj", self.rotation, np.broadcast_to(p, self.origin.shape)) + self.origin


def dot3(
    a: NDArray[np.float64], b: NDArray[np.float64], out: NDArray[np.float64], tmp: NDArray[np.float64]
) -> NDArray[np.float64]:
    """``out = a[0] b[0] + a[1] b[1] + a[2] b[2]`` for (3, m) component stacks, without temporaries.

    The block kernels pass every intermediate through ``out=`` buffers: numpy
    allocates a fresh array for each unbuffered operation, and for blocks of
    this size each allocation costs about as much as several arithmetic passes
    (large blocks are fetched from the OS and page-faulted in every time).
    """
    np.multiply(a[0], b[0], out=out)
    np.multiply(a[1], b[1], out=tmp)
    out += tmp
    np.multiply(a[2], b[2], out=tmp)
    out += tmp
    return out


def _gram_schmidt_block(
    zs: NDArray[np.float64],
    ze: NDArray[np.float64],
    pl: NDArray[np.float64],
    sin2_min: float,
    plane_is_x: bool,
    out: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Frames for one block of markers (m, 3), written into ``out`` (shape (3, 3, m)).

    ``out[r, c]`` is row ``r`` of column (axis) ``c``.  Returns the mask of frames
    whose markers are coincident or closer to collinear than the threshold.
    """
    # column fixed by the plane marker, and the column that the cross product fills
    col_plane, col_cross = (0, 1) if plane_is_x else (1, 0)
    z = out[:, 2]  # (3, m) views into the output: the axes are built in place
    v = out[:, col_plane]
    np.subtract(ze.T, zs.T, out=z)  # long axis d = z_end - z_start (not yet unit)
    np.subtract(pl.T, zs.T, out=v)
    dd, vv, pp, tmp = np.empty((4, zs.shape[0]))
    dot3(z, z, dd, tmp)
    dot3(v, v, vv, tmp)
    # Gram-Schmidt: v_perp = v - (v . d / d . d) d.
    dot3(v, z, pp, tmp)
    pp /= dd
    for k in range(3):  # the three components
        np.multiply(z[k], pp, out=tmp)
        v[k] -= tmp
    dot3(v, v, pp, tmp)
    # |v_perp|^2 / |v|^2 = sin^2(angle between v and the Z line); this catches
    # v nearly parallel *or* anti-parallel to Z, and dd == 0 catches z_start == z_end.
    vv *= sin2_min
    bad = pp <= vv
    bad |= dd == 0.0
    # pp is NaN when any of the three markers is, so adding 0 * pp makes the
    # whole frame NaN (Z too), not just the axes that depend on the plane marker.
    np.multiply(pp, 0.0, out=tmp)
    dd += tmp
    np.sqrt(dd, out=dd)
    z /= dd
    np.sqrt(pp, out=pp)
    v /= pp
    # Right-handed (X x Y = Z): Y = Z x X when the plane fixes X, X = Y x Z when it fixes Y.
    u, w = (z, v) if plane_is_x else (v, z)
    cross = out[:, col_cross]
    for r, p, q in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        np.multiply(u[p], w[q], out=cross[r])
        np.multiply(u[q], w[p], out=tmp)
        cross[r] -= tmp
    return bad


def segment_frames(
    z_start: ArrayLike,
    z_end: ArrayLike,
    plane: ArrayLike,
    *,
    origin: Literal["z_start", "z_end", "midpoint", "plane"] | ArrayLike = "z_start",
    plane_axis: Literal["x", "y"] = "x",
    min_angle_deg: float = 5.0,
) -> SegmentFrames:
    """Segment frames from three markers by Gram-Schmidt orthogonalisation.

    The long axis is ``Z = unit(z_end - z_start)``.  With ``plane_axis="x"`` (the
    paper's convention: X anterior-posterior, Y medio-lateral) ``X`` is the unit
    component of ``plane - z_start`` orthogonal to Z, and ``Y = Z x X``; with
    ``plane_axis="y"`` the plane marker fixes ``Y`` instead and ``X = Y x Z``.
    Either way the frame is right-handed (``X x Y = Z``, det = +1).

    Parameters
    ----------
    z_start, z_end : array_like, shape (n_frames, 3) or (3,)
        Markers defining the long axis, pointing from ``z_start`` to ``z_end``.
    plane : array_like, shape (n_frames, 3) or (3,)
        Off-axis marker fixing the plane that contains Z and the ``plane_axis``
        axis; the ``plane_axis`` axis points towards this marker's side.
    origin : {"z_start", "z_end", "midpoint", "plane"} or array_like, shape (n_frames, 3)
        Segment origin: one of the markers, the midpoint of the two Z markers,
        or explicit positions.
    plane_axis : {"x", "y"}
        Which axis the plane marker fixes.
    min_angle_deg : float
        Frames where the angle between the Z line and ``plane - z_start`` is below
        this (in (0, 90) degrees), or where markers coincide, are rejected: the
        in-plane axis would be dominated by marker noise there.

    Returns
    -------
    SegmentFrames
        ``rotation`` (n_frames, 3, 3) with the X, Y, Z axes as columns, and ``origin``.

    Raises
    ------
    ValueError
        On bad shapes, bad options, or near-collinear/coincident markers (the message
        names the first offending frames and their count).  Frames containing NaN are
        not an error: they come out all-NaN, so gaps in marker data pass through.
    TypeError
        If an input is not numeric.

    Notes
    -----
    Inputs with a single frame are broadcast against multi-frame inputs, e.g. a
    fixed plane marker.

    Examples
    --------
    A segment along the laboratory Z axis with the plane marker in front (+x):

    >>> f = segment_frames([0, 0, 0], [0, 0, 2], [1, 0, 1])
    >>> f.rotation[0]
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    >>> segment_frames([0, 0, 0], [0, 0, 2], [1, 0, 1], plane_axis="y").rotation[0]
    array([[ 0.,  1.,  0.],
           [-1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    zs = as_points(z_start, "z_start")
    ze = as_points(z_end, "z_end")
    pl = as_points(plane, "plane")
    if plane_axis not in _PLANE_AXES:
        raise ValueError(f"plane_axis must be 'x' or 'y', got {plane_axis!r}")
    try:
        min_angle = float(min_angle_deg)
    except (TypeError, ValueError):
        raise TypeError(f"min_angle_deg must be a number of degrees, got {min_angle_deg!r}") from None
    if not 0.0 < min_angle < 90.0:
        raise ValueError(f"min_angle_deg must be in (0, 90) degrees, got {min_angle_deg!r}")

    lengths = {zs.shape[0], ze.shape[0], pl.shape[0]}
    n = max(lengths)
    if not lengths <= {1, n}:
        raise ValueError(
            "z_start, z_end and plane must have the same number of frames (or a single frame to broadcast); "
            f"got {zs.shape[0]}, {ze.shape[0]} and {pl.shape[0]}"
        )
    zs, ze, pl = (np.broadcast_to(a, (n, 3)) for a in (zs, ze, pl))

    if isinstance(origin, str):
        if origin not in _ORIGINS:
            raise ValueError(f"origin must be one of {_ORIGINS} or an (n_frames, 3) array, got {origin!r}")
        org = {
            "z_start": lambda: zs.copy(),
            "z_end": lambda: ze.copy(),
            "plane": lambda: pl.copy(),
            "midpoint": lambda: 0.5 * (zs + ze),
        }[origin]()
    else:
        org = as_points(origin, "origin")
        if org.shape[0] not in (1, n):
            raise ValueError(f"origin must have shape ({n}, 3) to match the markers, got {org.shape}")
        org = np.array(np.broadcast_to(org, (n, 3)))

    # Axis-major buffer: each of the 9 entries is a contiguous run over frames,
    # which is what the component-wise kernels (here and in angles.py) want.
    buf = np.empty((3, 3, n))
    bad = np.empty(n, dtype=bool)
    sin2_min = float(np.sin(np.deg2rad(min_angle)) ** 2)

    def work(lo: int, hi: int) -> None:
        with np.errstate(invalid="ignore", divide="ignore"):  # NaN frames are expected
            bad[lo:hi] = _gram_schmidt_block(
                zs[lo:hi], ze[lo:hi], pl[lo:hi], sin2_min, plane_axis == "x", buf[:, :, lo:hi]
            )

    for_each_block(n, work)
    if bad.any():
        idx = np.flatnonzero(bad)
        raise ValueError(
            f"segment_frames: markers are coincident or nearly collinear in frames {_describe_indices(idx)}: "
            f"the angle between the long axis (z_start -> z_end) and plane - z_start is below "
            f"min_angle_deg={min_angle:g}. Check which markers were assigned to z_start/z_end/plane, "
            "set those frames to NaN to skip them, or lower min_angle_deg."
        )
    buf.flags.writeable = False
    _CONSTRUCTED[id(buf)] = buf
    return SegmentFrames(rotation=buf.transpose(2, 0, 1), origin=org)


_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}


def _signed_axis(value: object, name: str) -> tuple[int, float]:
    if not isinstance(value, str) or value.strip().lower().lstrip("+-") not in _AXIS_INDEX or len(value.strip()) > 2:
        raise ValueError(f"{name} must be one of x, y, z, -x, -y, -z, got {value!r}")
    v = value.strip().lower()
    return _AXIS_INDEX[v.lstrip("+-")], -1.0 if v.startswith("-") else 1.0


def axes_frames(
    primary: ArrayLike,
    secondary: ArrayLike,
    primary_axis: str = "z",
    secondary_axis: str = "x",
) -> NDArray[np.float64]:
    """Rotations from two direction vectors per frame, any axis assignment (flips and swaps included).

    The segment axis ``primary_axis`` points along ``primary``; the axis
    ``secondary_axis`` along the component of ``secondary`` perpendicular to
    it (Gram-Schmidt); the third axis completes a right-handed frame.  A
    leading ``-`` flips an axis: ``primary_axis="-y"`` makes ``primary`` point
    along the segment's negative Y.  This is how a model file says "Y from
    the right ASIS to the left one, X forward" (Plug-in-Gait's pelvis), which
    :func:`segment_frames` (always Z first) cannot.

    Parameters
    ----------
    primary, secondary : array_like, shape (n_frames, 3)
        Direction vectors in laboratory coordinates (any length; a zero or
        NaN vector, or parallel vectors, give a NaN frame).
    primary_axis, secondary_axis : {"x", "y", "z", "-x", "-y", "-z"}
        Two different axes.

    Returns
    -------
    ndarray, shape (n_frames, 3, 3)
        Columns are the segment's unit X, Y, Z axes in laboratory coordinates.

    Examples
    --------
    >>> r = axes_frames([[0.0, 1.0, 0.0]], [[2.0, 0.5, 0.0]], primary_axis="y", secondary_axis="x")
    >>> (r[0] + 0.0).tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    p = as_points(primary, "primary")
    q = as_points(secondary, "secondary")
    if p.shape[0] != q.shape[0]:
        raise ValueError(
            f"primary and secondary must have the same number of frames, got {p.shape[0]} and {q.shape[0]}"
        )
    i, si = _signed_axis(primary_axis, "primary_axis")
    j, sj = _signed_axis(secondary_axis, "secondary_axis")
    if i == j:
        raise ValueError(
            f"primary_axis {primary_axis!r} and secondary_axis {secondary_axis!r} are the same segment axis; "
            "give two different axes (e.g. z and x)"
        )
    k = 3 - i - j
    with np.errstate(invalid="ignore", divide="ignore"):
        a = si * p / np.linalg.norm(p, axis=1, keepdims=True)
        b = q - np.sum(q * a, axis=1, keepdims=True) * a
        b = sj * b / np.linalg.norm(b, axis=1, keepdims=True)
    # e_i x e_j = +e_k for cyclic (i, j, k), -e_k otherwise
    third = np.cross(a, b) * (1.0 if (j - i) % 3 == 1 else -1.0)
    out = np.empty((p.shape[0], 3, 3))
    out[:, :, i], out[:, :, j], out[:, :, k] = a, b, third
    bad = ~np.isfinite(out).all(axis=(1, 2)) | (np.linalg.norm(third, axis=1) < 0.5)
    out[bad] = np.nan
    return out
