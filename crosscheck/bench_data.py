"""Seeded synthetic inputs for ``python -m crosscheck bench``.

Two kinds of input, each generated once per size and handed unchanged to every
library in the comparison:

* curves: ``n_curves`` joint-angle-like cycles of 101 points, in R's layout
  ``(n_points, n_curves)``: a smooth mean, a few smooth random modes and white
  noise, so that smoothing and f-PCA have real work to do;
* markers: two rigid segments (parent and child, three markers each) moving
  over ``n_frames`` frames, built from known rotations so that every
  kinematics implementation can also be checked against the truth.

Examples
--------
>>> from crosscheck.bench_data import make_curves
>>> curves = make_curves(5, seed=1)
>>> curves.y.shape, curves.argvals.shape
((101, 5), (101,))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from mocapfda._seeds import Seed, as_generator

__all__ = ["Curves", "Markers", "make_curves", "make_markers"]

#: Points per curve: one per percent of a time-normalised cycle, 0 % to 100 %.
N_POINTS = 101


def _check_count(value: int, name: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}")
    if value < 1:
        raise ValueError(f"{name} must be at least 1, got {value}")
    return int(value)


@dataclass(frozen=True)
class Curves:
    """Synthetic curves in R's layout.

    Attributes
    ----------
    argvals : ndarray, shape (n_points,)
        Sampling times on ``[0, 1]`` (one cycle).
    y : ndarray, shape (n_points, n_curves)
        C-contiguous float64 values, R's ``points x curves`` layout.
    """

    argvals: NDArray[np.float64]
    y: NDArray[np.float64]

    @property
    def n_curves(self) -> int:
        """Number of curves (columns of ``y``)."""
        return int(self.y.shape[1])


def make_curves(n_curves: int, seed: Seed = 0) -> Curves:
    """Seeded joint-angle-like curves: mean + 4 random smooth modes + noise.

    Parameters
    ----------
    n_curves : int
        Number of curves, at least 1.
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Same seed, same curves.

    Returns
    -------
    Curves

    Examples
    --------
    >>> import numpy as np
    >>> a, b = make_curves(3, seed=7), make_curves(3, seed=7)
    >>> bool(np.array_equal(a.y, b.y))
    True
    """
    n_curves = _check_count(n_curves, "n_curves")
    rng = as_generator(seed)
    t = np.linspace(0.0, 1.0, N_POINTS)
    # Degrees, the size of a knee flexion curve: a periodic mean with a
    # second harmonic, then modes of decreasing spread (a periodic offset-free
    # set plus one localised bump, which a Fourier basis must work for).
    mean = 30.0 * np.sin(2 * np.pi * t) + 8.0 * np.cos(4 * np.pi * t)
    modes = np.stack(
        [
            np.sin(2 * np.pi * t),
            np.cos(2 * np.pi * t),
            np.sin(6 * np.pi * t),
            np.exp(-0.5 * ((t - 0.6) / 0.08) ** 2),
        ],
        axis=1,
    )
    spread = np.array([5.0, 3.0, 1.5, 2.0])
    scores = rng.standard_normal((modes.shape[1], n_curves)) * spread[:, None]
    y = rng.standard_normal((N_POINTS, n_curves))
    y *= 0.5  # measurement noise, degrees
    y += mean[:, None]
    y += modes @ scores
    return Curves(argvals=t, y=np.ascontiguousarray(y))


@dataclass(frozen=True)
class Markers:
    """Three markers on each of two segments, and the true joint angles.

    Each segment has markers ``z_start``, ``z_end`` (long axis Z from start to
    end) and ``plane`` (fixes X: the part of ``plane - z_start`` orthogonal to
    Z), the arguments of :func:`mocapfda.frames.segment_frames`.

    Attributes
    ----------
    parent, child : dict of str to ndarray (n_frames, 3)
        Marker trajectories, keys ``"z_start"``, ``"z_end"``, ``"plane"``.
    angles_deg : ndarray, shape (n_frames, 3)
        The true intrinsic ``xyz`` angles (R_rel = Rx Ry Rz, the paper's
        sequence) of the child relative to the parent, degrees.
    """

    parent: dict[str, NDArray[np.float64]]
    child: dict[str, NDArray[np.float64]]
    angles_deg: NDArray[np.float64]

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return int(self.angles_deg.shape[0])

    @property
    def nbytes(self) -> int:
        """Bytes of the six marker arrays (the kinematics input)."""
        return sum(a.nbytes for seg in (self.parent, self.child) for a in seg.values())

    def head(self, n_frames: int) -> Markers:
        """The first ``n_frames`` frames (views, no copy)."""
        n_frames = _check_count(n_frames, "n_frames")
        return Markers(
            parent={k: v[:n_frames] for k, v in self.parent.items()},
            child={k: v[:n_frames] for k, v in self.child.items()},
            angles_deg=self.angles_deg[:n_frames],
        )


def _segment_markers(
    rotation: NDArray[np.float64], origin: NDArray[np.float64], length: float
) -> dict[str, NDArray[np.float64]]:
    """Markers that make ``segment_frames`` return exactly ``rotation``."""
    x_axis, z_axis = rotation[:, :, 0], rotation[:, :, 2]
    return {
        "z_start": origin,
        "z_end": origin + length * z_axis,
        # off the long axis, with a Z component Gram-Schmidt has to remove
        "plane": origin + 0.08 * x_axis + 0.3 * length * z_axis,
    }


def make_markers(n_frames: int, seed: Seed = 0, fs: float = 100.0) -> Markers:
    """Seeded marker trajectories of a two-segment chain (thigh and shank).

    The parent swings about the laboratory; the child's rotation relative to
    it follows known angles (flexion 0-70 degrees, a few degrees of the other
    two), so the exact answer is known.

    Parameters
    ----------
    n_frames : int
        Number of frames, at least 1.
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        Same seed, same markers.
    fs : float
        Sampling rate in Hz (only shapes the motion's time course).

    Returns
    -------
    Markers

    Examples
    --------
    >>> m = make_markers(10, seed=0)
    >>> m.parent["z_start"].shape, m.angles_deg.shape
    ((10, 3), (10, 3))
    """
    n_frames = _check_count(n_frames, "n_frames")
    rng = as_generator(seed)
    time = np.arange(n_frames) / fs
    phase = 2 * np.pi * 1.0 * time + rng.uniform(0, 2 * np.pi)
    # parent (thigh) orientation in the laboratory, intrinsic xyz degrees
    parent_deg = np.stack([25 * np.sin(phase), 5 * np.sin(phase + 1.0), 10 + 3 * np.cos(phase)], axis=1)
    parent_deg += rng.normal(0.0, 0.5, size=3)
    rel_deg = np.stack([35 - 35 * np.cos(phase + 0.5), 4 * np.sin(phase), -6 + 5 * np.sin(2 * phase)], axis=1)
    r_parent = Rotation.from_euler("XYZ", parent_deg, degrees=True).as_matrix()
    r_rel = Rotation.from_euler("XYZ", rel_deg, degrees=True).as_matrix()
    r_child = r_parent @ r_rel
    hip = np.stack([0.02 * time, 0.05 * np.sin(phase), 0.9 + 0.02 * np.cos(2 * phase)], axis=1)
    parent = _segment_markers(r_parent, hip, 0.4)
    child = _segment_markers(r_child, parent["z_end"], 0.38)
    return Markers(parent=parent, child=child, angles_deg=rel_deg)
