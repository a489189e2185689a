"""The kinematics benchmark: segment frames for two segments + one joint's angles.

The job, for every implementation: from three markers on each of two
segments over ``n_frames`` frames, build both segment frames (Z from
``z_start`` to ``z_end``, X the part of ``plane - z_start`` orthogonal to Z,
Y = Z x X) and decompose the child's rotation relative to the parent into the
paper's intrinsic ``xyz`` angles (R = Rx Ry Rz), in degrees.

Implementations:

* ``mocapfda``: ``segment_frames`` twice + ``joint_angles`` (defaults, which
  include unwrapping and the orthonormality / gimbal checks);
* ``scipy``: the plain way, numpy Gram-Schmidt with ``np.cross`` then
  ``Rotation.from_matrix(R_p^T R_c).as_euler("XYZ")``;
* ``kineticstoolkit`` when it imports: ``geometry.create_transform_series``
  (``z`` and ``xz`` vectors, the same construction) twice,
  ``get_local_coordinates`` and ``get_angles(..., "XYZ")``; its 4-element
  homogeneous inputs are built inside the timed call, because a user of it
  has to build them.

Every implementation's output is also compared with the true angles.

Examples
--------
>>> from crosscheck.bench_data import make_markers
>>> from crosscheck.bench_kinematics import scipy_callable
>>> angles = scipy_callable(make_markers(5, seed=0))()
>>> angles.shape
(5, 3)
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from crosscheck.bench_data import Markers

__all__ = ["angle_error_deg", "kinematics_peers", "mocapfda_callable", "scipy_callable"]

Runner = Callable[[], NDArray[np.float64]]


def mocapfda_callable(markers: Markers) -> Runner:
    """Zero-argument callable: mocapfda frames for both segments + joint angles."""
    from mocapfda.angles import joint_angles
    from mocapfda.frames import segment_frames

    def run() -> NDArray[np.float64]:
        parent = segment_frames(**markers.parent)
        child = segment_frames(**markers.child)
        return joint_angles(parent.rotation, child.rotation)

    return run


def _numpy_frames(
    z_start: NDArray[np.float64], z_end: NDArray[np.float64], plane: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Gram-Schmidt frames the obvious numpy way; columns are X, Y, Z."""
    z = z_end - z_start
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    v = plane - z_start
    x = v - np.sum(v * z, axis=1, keepdims=True) * z
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=2)


def scipy_callable(markers: Markers) -> Runner:
    """Zero-argument callable: numpy Gram-Schmidt + scipy ``Rotation`` angles."""
    from scipy.spatial.transform import Rotation

    def run() -> NDArray[np.float64]:
        r_parent = _numpy_frames(**markers.parent)
        r_child = _numpy_frames(**markers.child)
        relative = np.matmul(r_parent.transpose(0, 2, 1), r_child)
        return Rotation.from_matrix(relative).as_euler("XYZ", degrees=True)

    return run


def _ktk_callable(markers: Markers) -> Runner:
    import kineticstoolkit as ktk

    def homogeneous(a: NDArray[np.float64], w: float) -> NDArray[np.float64]:
        return np.concatenate([a, np.full((a.shape[0], 1), w)], axis=1)

    def frames(
        z_start: NDArray[np.float64], z_end: NDArray[np.float64], plane: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        return ktk.geometry.create_transform_series(
            positions=homogeneous(z_start, 1.0),
            z=homogeneous(z_end - z_start, 0.0),
            xz=homogeneous(plane - z_start, 0.0),
        )

    def run() -> NDArray[np.float64]:
        relative = ktk.geometry.get_local_coordinates(frames(**markers.child), frames(**markers.parent))
        return ktk.geometry.get_angles(relative, "XYZ", degrees=True)

    return run


def kinematics_peers() -> tuple[dict[str, tuple[Callable[[Markers], Runner], bool]], dict[str, str]]:
    """The peer implementations that run here, and why any is missing.

    Returns
    -------
    peers : dict
        Peer name with version -> ``(build, slow)``: ``build(markers)`` gives
        the zero-argument runner; ``slow`` peers (kineticstoolkit: about
        25 microseconds a frame here) may be timed on fewer frames.
    missing : dict
        Peer name -> reason it is not in the comparison.
    """
    import importlib.metadata

    import scipy

    peers: dict[str, tuple[Callable[[Markers], Runner], bool]] = {f"scipy {scipy.__version__}": (scipy_callable, False)}
    missing: dict[str, str] = {}
    try:
        import kineticstoolkit  # noqa: F401 - import check only

        peers[f"kineticstoolkit {importlib.metadata.version('kineticstoolkit')}"] = (_ktk_callable, True)
    except Exception as exc:  # noqa: BLE001 - any import-time failure just drops the peer
        missing["kineticstoolkit"] = (
            f"not importable here ({type(exc).__name__}: {exc}); "
            "`pip install kineticstoolkit` to add it to the comparison"
        )
    return peers, missing


def angle_error_deg(angles: NDArray[np.float64], truth: NDArray[np.float64]) -> float:
    """Largest absolute difference in degrees, modulo 360.

    Examples
    --------
    >>> import numpy as np
    >>> angle_error_deg(np.array([[179.0, 0, 0]]), np.array([[-179.0, 0, 0]]))
    2.0
    """
    diff = (np.asarray(angles) - np.asarray(truth) + 180.0) % 360.0 - 180.0
    return float(np.max(np.abs(diff)))
