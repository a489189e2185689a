"""A filter built from the physics of marker placement error: undo each session's constant segment rotations.

A marker moved on a rigid segment turns that segment's measured frame by a fixed small rotation for the whole
session. A joint's measured rotation is the relative rotation of its two segments, ``R = P' D``, so with the
proximal frame off by ``Q_p`` and the distal by ``Q_d`` the session measures ``R_s(t) = Q_p' R(t) Q_d``: the
true rotation with one constant rotation on each side. Its three Cardan angles then change by terms in a small
space (a constant offset per angle plus cross-talk that follows the session's own angles), not by an arbitrary
curve. :class:`PlacementFilter` estimates, per session, the two constant rotations ``A_s, B_s`` that bring its
rotations closest to a reference (``A_s R_s(t) B_s ~ Rbar(t)``, six parameters per joint and session) and returns
the angles of ``A_s R_s(t) B_s``. What two constant rotations cannot express (a phase-local change of
flexion, a change of timing or amplitude) survives; what they can (a constant offset) is removed, whether it
came from the markers or from the subject: without an anatomical reference the two cannot be told apart.

Prior work this follows and differs from: Rivest (2005, J Biomech 38: 1604-1611) corrects knee axis
misalignment by estimating constant rotations of the joint's axes that minimise cross-talk within one
trial; Baudet et al. (2014, PLoS ONE 9: e102098) remove cross-talk by rotating the flexion axis onto the first
principal component of the angles; Haratian et al. (2014) filter the between-session modes of the angle curves
(:class:`mocapfda.filter.FPCAFilter`). Here the rotations are estimated *between sessions* (each session aligned
to the sessions' reference), which is what placement error changes, and the fit is robust by default (Tukey's
biweight over the cycle, iteratively reweighted): placement error moves the whole cycle in the shape its
rotations dictate, a real change usually moves part of it, and down-weighting the part of the cycle a session
does not share with the others keeps that part out of the estimated rotations. The reference is the sessions'
own chordal mean, re-estimated from the aligned sessions (generalised Procrustes), with the mean rotation
correction held at the identity: the error common to all sessions is not identifiable and stays.

One joint at a time (three angles); segment rotations are not shared between the joints of one segment here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation
from skfda import FDataGrid
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted

from mocapfda._validate import check_finite, real_array
from mocapfda.angles import angles_to_rotation, rotation_to_angles

__all__ = [
    "JointAngles",
    "PlacementFilter",
    "PlacementSpaceFilter",
    "filter_joints",
    "joint_angles_of",
    "placement_share",
]

_FloatArray = NDArray[np.float64]

# The MAD-to-SD factor of the robust scale.
_MAD_SD = 1.4826

# PlacementFilter's Gauss-Newton steps skip directions whose curvature is below this share of the largest.
_WEAK = 1e-6


def _polar(m: _FloatArray) -> _FloatArray:
    """The rotations closest to each (…, 3, 3) matrix (orthogonal Procrustes, det +1)."""
    u, _, vt = np.linalg.svd(m)
    d = np.sign(np.linalg.det(u @ vt))
    u = u.copy()
    u[..., :, 2] *= d[..., None]
    return u @ vt


def _tukey_weights(size: _FloatArray, c: float) -> _FloatArray:
    """Tukey's biweight of residual sizes over the cycle (axis 1), the scale their MAD-based robust SD."""
    scale = _MAD_SD * np.median(size, axis=1, keepdims=True)
    u = size / np.maximum(float(c) * scale, 1e-12)
    return np.where(u < 1.0, (1.0 - u**2) ** 2, 0.0)


def _check_robust(robust: object, tukey_c: object) -> None:
    if not isinstance(robust, (bool, np.bool_)):
        raise TypeError(f"robust must be True or False, got {robust!r}")
    c = tukey_c
    if isinstance(c, bool) or not isinstance(c, (int, float, np.floating)) or not (np.isfinite(c) and c > 0):
        raise ValueError(f"tukey_c must be a positive number of robust SDs, got {c!r}")


def _chordal_mean(r: _FloatArray, axis: int = 0) -> _FloatArray:
    """The chordal L2 mean of rotations along ``axis``: the rotation closest to their arithmetic mean."""
    return _polar(r.mean(axis=axis))


class PlacementFilter(TransformerMixin, BaseEstimator):  # type: ignore[misc]
    """Undo each session's constant proximal and distal segment rotations of one joint.

    Parameters
    ----------
    sequence : str, default "yxz"
        The Cardan sequence the angles were computed with (mocapfda's clinical
        knee, hip and ankle sequence; ``"zxy"`` for the pelvis).
    columns : str, default "xyz"
        Which axis each of the input's three columns is an angle about
        (mocapfda's curves tables keep ``<joint>_x, _y, _z``).
    intrinsic : bool, default True
        The sequence's convention (:class:`mocapfda.angles.RotationSequence`).
    proximal : bool, default True
        Estimate the proximal rotation ``A_s``. False for a segment's orientation in the laboratory (the
        pelvis, the foot's progression angles): no marker moves the lab's frame, so ``A_s = I``, and three
        parameters fewer leave more of a real change alone.
    robust : bool, default True
        Tukey's biweight over the cycle (module docstring): the lab-safe setting, which keeps phase-local
        real changes out of the estimated rotations. False: plain least squares.
    tukey_c : float, default 2.0
        The biweight's cut-off in robust SDs (MAD of the cycle's residuals): points of the cycle further
        from the reference get no weight. Smaller keeps more of a phase-local change; the textbook 4.685
        (95 % efficiency for normal errors) let 15-20 % of a 4-degree swing bump into the rotations in the
        gait simulation (:mod:`mocapfda.experiments.change` compares them).
    max_iter : int, default 30
        Gauss-Newton (and, robust, reweighting) steps per estimate.
    n_reference_iter : int, default 3
        Re-estimations of the reference from the aligned sessions in ``fit``.

    Attributes
    ----------
    reference_ : ndarray, shape (n_points, 3, 3)
        The reference rotations ``Rbar(t)`` the sessions are aligned to.
    proximal_, distal_ : ndarray, shape (n_sessions, 3, 3)
        ``A_s`` and ``B_s`` of the sessions given to ``fit``.
    placement_share_ : float
        The share of the fitted sessions' between-session spread that the rotations explain
        (:func:`placement_share`).

    Examples
    --------
    >>> from mocapfda.angles import angles_to_rotation, rotation_to_angles
    >>> t = np.linspace(0, 1, 101)
    >>> true = np.column_stack([2 * np.sin(2 * np.pi * t), 30 + 25 * np.sin(2 * np.pi * t), np.zeros_like(t)])
    >>> r = angles_to_rotation(true[:, [1, 0, 2]], "yxz")
    >>> tilt = angles_to_rotation([[3.0, -2.0, 1.0]], "yxz")[0]
    >>> sessions = np.stack([true, rotation_to_angles(tilt.T @ r, "yxz")[:, [1, 0, 2]]])
    >>> out = PlacementFilter().fit_transform(sessions)
    >>> bool(np.abs(out[0] - out[1]).max() < 1e-6)  # the tilt is undone; only the common error stays
    True
    """

    def __init__(
        self,
        sequence: str = "yxz",
        columns: str = "xyz",
        intrinsic: bool = True,
        proximal: bool = True,
        robust: bool = True,
        tukey_c: float = 2.0,
        max_iter: int = 30,
        n_reference_iter: int = 3,
    ):
        self.sequence = sequence
        self.columns = columns
        self.intrinsic = intrinsic
        self.proximal = proximal
        self.robust = robust
        self.tukey_c = tukey_c
        self.max_iter = max_iter
        self.n_reference_iter = n_reference_iter

    # --- input and output -------------------------------------------------------------------------------

    def _check_params(self) -> None:
        for name in ("sequence", "columns"):
            value = getattr(self, name)
            if not isinstance(value, str) or sorted(value) != ["x", "y", "z"]:
                raise ValueError(f"{name} must name the axes x, y, z once each (e.g. 'yxz'), got {value!r}")
        for name in ("intrinsic", "proximal"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise TypeError(f"{name} must be True or False, got {getattr(self, name)!r}")
        _check_robust(self.robust, self.tukey_c)
        for name, low in (("max_iter", 1), ("n_reference_iter", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")

    def _angles(self, x: ArrayLike | FDataGrid) -> tuple[_FloatArray, FDataGrid | None]:
        grid = x if isinstance(x, FDataGrid) else None
        raw = grid.data_matrix if grid is not None else x
        data = real_array(raw, "X", what="a numeric array or an FDataGrid")
        if data.ndim != 3 or data.shape[2] != 3:
            raise ValueError(
                "X must hold one joint's three angles per session: shape (n_sessions, n_points, 3) or an FDataGrid "
                f"with three outputs; got shape {data.shape}. Filter each joint on its own"
            )
        if data.shape[1] < 2:
            raise ValueError(f"X needs at least 2 points per curve, got {data.shape[1]}")
        check_finite(data, "X", hint="fill or drop gaps before filtering")
        return data, grid

    def _rotations(self, angles: _FloatArray) -> _FloatArray:
        order = [self.columns.index(a) for a in self.sequence]  # sequence order from the input's columns
        flat = angles[..., order].reshape(-1, 3)
        return angles_to_rotation(flat, self.sequence, intrinsic=self.intrinsic).reshape(angles.shape[:2] + (3, 3))

    def _to_angles(self, rot: _FloatArray, like: _FloatArray) -> _FloatArray:
        back = [self.sequence.index(a) for a in self.columns]
        n_s, n_t = rot.shape[:2]
        out = np.empty((n_s, n_t, 3))
        for s in range(n_s):  # per session: unwrapping runs along each curve
            seq = rotation_to_angles(rot[s], self.sequence, intrinsic=self.intrinsic, check=False)
            out[s] = seq[:, back]
        # keep each angle on the input's branch (a 360 deg wrap is the same rotation)
        out += 360.0 * np.round((like - out).mean(axis=1, keepdims=True) / 360.0)
        return out

    # --- estimation ---------------------------------------------------------------------------------------

    def _align(self, rot: _FloatArray, ref: _FloatArray) -> tuple[_FloatArray, _FloatArray]:
        """(A_s, B_s) per session: minimise sum_t w_t |log(Rbar(t)' A R_s(t) B)|^2 (weights: Tukey if robust).

        Gauss-Newton on the six small-rotation parameters: with ``e_t`` the rotation vector of
        ``Rbar_t' A R_s(t) B``, turning A by ``a`` and B by ``b`` changes it by ``Rbar_t' a + b`` to first
        order, a weighted linear least-squares problem per session, solved without the directions the
        data hardly determine (A and B turning oppositely about the axis of a joint that turns about one
        axis only). Alternating
        Procrustes steps instead crawled along that valley (200 steps to converge on a knee).
        """
        n_s, n_t = rot.shape[:2]
        a = np.broadcast_to(np.eye(3), (n_s, 3, 3)).copy()
        b = a.copy()
        w = np.ones((n_s, n_t))
        ref_t = np.swapaxes(ref, 1, 2)  # Rbar_t'
        n_par = 6 if self.proximal else 3
        jac = np.concatenate([ref_t, np.broadcast_to(np.eye(3), ref_t.shape)], axis=2)[..., 6 - n_par :]  # (t, 3, p)
        for _ in range(int(self.max_iter)):
            resid_rot = ref_t[None] @ a[:, None] @ rot @ b[:, None]
            e = Rotation.from_matrix(resid_rot.reshape(-1, 3, 3)).as_rotvec().reshape(n_s, n_t, 3)
            if self.robust:
                w = _tukey_weights(np.linalg.norm(e, axis=2), float(self.tukey_c))
            normal = np.einsum("st,tip,tiq->spq", w, jac, jac)
            grad = np.einsum("st,tip,sti->sp", w, jac, e)
            # Directions the data hardly determine (A and B turning oppositely about the axis of a joint
            # that is nearly a hinge) get no step: relative curvature below _WEAK. Minimum-norm steps
            # with a smaller cut let A and B drift along that valley by tens of degrees and, as the
            # joint is not quite a hinge, distort its other angles (seen on the robot arm).
            step = -np.einsum("spq,sq->sp", np.linalg.pinv(normal, rcond=_WEAK, hermitian=True), grad)
            if self.proximal:
                a = Rotation.from_rotvec(step[:, :3]).as_matrix() @ a
            b = b @ Rotation.from_rotvec(step[:, -3:]).as_matrix()
            if np.abs(step).max() < 1e-10:
                break
        return a, b

    def fit(self, X: ArrayLike | FDataGrid, y: Any = None) -> PlacementFilter:
        """Estimate the reference from the sessions and each session's two rotations.

        Parameters
        ----------
        X : array_like (n_sessions, n_points, 3) or FDataGrid
            One joint's angles (degrees) in every session, on a common time-normalised grid.
        y : ignored
        """
        self._check_params()
        angles, _ = self._angles(X)
        if angles.shape[0] < 2:
            raise ValueError(f"PlacementFilter needs at least 2 sessions to compare, got {angles.shape[0]}")
        rot = self._rotations(angles)
        ref = _chordal_mean(rot, axis=0)
        a = b = np.broadcast_to(np.eye(3), (rot.shape[0], 3, 3))
        for _ in range(int(self.n_reference_iter) + 1):
            a, b = self._align(rot, ref)
            # hold the mean correction at the identity: the error common to all sessions is not identifiable
            if self.proximal:
                a = _chordal_mean(a, axis=0).T[None] @ a
            b = b @ _chordal_mean(b, axis=0).T[None]
            ref = _chordal_mean(a[:, None] @ rot @ b[:, None], axis=0)
        self.reference_ = ref
        self.proximal_, self.distal_ = a, b
        self.n_points_ = angles.shape[1]
        aligned = self._to_angles(a[:, None] @ rot @ b[:, None], angles)
        self.placement_share_ = _share(angles, aligned)
        return self

    def transform(self, X: ArrayLike | FDataGrid) -> _FloatArray | FDataGrid:
        """Each session's angles with its own two rotations, estimated against the reference, undone."""
        check_is_fitted(self, "reference_")
        self._check_params()
        angles, grid = self._angles(X)
        if angles.shape[1] != self.n_points_:
            raise ValueError(f"X has {angles.shape[1]} points per curve but the filter was fitted on {self.n_points_}")
        rot = self._rotations(angles)
        a, b = self._align(rot, self.reference_)
        out = self._to_angles(a[:, None] @ rot @ b[:, None], angles)
        if grid is not None:
            return grid.copy(data_matrix=out)
        return out


def _share(before: _FloatArray, after: _FloatArray) -> float:
    """1 - (between-session variance after) / (before), pooled over points and angles."""
    from mocapfda.metrics import between_session_variance

    def pooled(x: _FloatArray) -> float:
        # an FDataGrid: its layout is never second-guessed (many sessions of few points are fine)
        return float(np.sum(between_session_variance(FDataGrid(x, grid_points=np.arange(x.shape[1])))))

    total = pooled(before)
    return float("nan") if total == 0.0 else 1.0 - pooled(after) / total


def placement_share(
    X: ArrayLike | FDataGrid,
    sequence: str = "yxz",
    columns: str = "xyz",
    intrinsic: bool = True,
    proximal: bool = True,
) -> float:
    """How much of one joint's between-session spread constant segment rotations explain (0 to 1).

    The diagnostic for a lab without the truth: the least-squares :class:`PlacementFilter` (no down-weighting)
    is fitted, and the share of the between-session sum of squares it removes is returned. Near 1: the
    sessions differ the way misplaced markers make them differ (and a constant real change would look the
    same); well below 1: part of the spread is something rotations cannot express (a phase-local or timing
    change, or noise), which a placement filter leaves in place.

    Examples
    --------
    >>> t = np.linspace(0, 1, 51)
    >>> base = np.column_stack([np.zeros_like(t), 30 + 25 * np.sin(2 * np.pi * t), np.zeros_like(t)])
    >>> offsets = np.stack([base + [0.0, d, 0.0] for d in (-2.0, 0.0, 2.0)])
    >>> round(placement_share(offsets), 6)
    1.0
    """
    return PlacementFilter(sequence, columns, intrinsic, proximal, robust=False).fit(X).placement_share_


@dataclass(frozen=True)
class JointAngles:
    """How one joint's three angle variables were computed: what :func:`filter_joints` needs to undo rotations.

    ``names`` are the variables' angle names in the order of ``sequence`` (``names[k]`` is the angle about
    axis ``sequence[k]``), ``signs`` the model's sign per angle, ``proximal`` False for a joint whose parent
    is the laboratory.
    """

    sequence: str
    names: tuple[str, str, str]
    signs: tuple[float, float, float] = (1.0, 1.0, 1.0)
    proximal: bool = True
    intrinsic: bool = True


def joint_angles_of(model: Any = None, sequences: dict[str, str] | None = None) -> dict[str, JointAngles]:
    """The :class:`JointAngles` of every joint of a marker model, or of joints named by axis (``<joint>_x``).

    With ``model`` (a :class:`mocapfda.model.MarkerModel`): its joints' sequences, angle names and signs,
    and ``proximal = parent != "lab"``. Without: ``sequences`` (default
    :data:`mocapfda.angles.CLINICAL_SEQUENCES`), angles named by their axes, signs +1, proximal.
    """
    if model is not None:
        return {
            name: JointAngles(
                str(getattr(j.sequence, "sequence", j.sequence)),  # a string or a RotationSequence
                tuple(j.names),
                (float(j.signs[0]), float(j.signs[1]), float(j.signs[2])),
                j.parent != "lab",
                bool(getattr(j.sequence, "intrinsic", True)),
            )
            for name, j in model.joints.items()
        }
    from mocapfda.angles import CLINICAL_SEQUENCES

    seqs = dict(CLINICAL_SEQUENCES) if sequences is None else dict(sequences)
    return {joint: JointAngles(seq, (seq[0], seq[1], seq[2])) for joint, seq in seqs.items()}


def filter_joints(
    sessions: ArrayLike,
    variables: tuple[str, ...] | list[str],
    joints: dict[str, JointAngles],
    space: bool = False,
    **params: Any,
) -> tuple[_FloatArray, dict[str, float]]:
    """:class:`PlacementFilter` on every joint of one subject's sessions; (filtered, placement share per joint).

    ``space=True``: :class:`PlacementSpaceFilter` instead (offsets and cross-talk of the joint's own
    flexion, which also covers shared and sliding markers); its share is computed the same way.

    Parameters
    ----------
    sessions : array_like, shape (n_sessions, n_points, n_vars)
    variables : sequence of str
        ``<joint>.<angle>`` (or ``<joint>_<angle>``) per column.
    joints : mapping joint -> JointAngles
        :func:`joint_angles_of`; a joint whose three angles are not all among ``variables`` is refused, and
        variables of joints not named are returned unchanged.
    **params
        Other :class:`PlacementFilter` parameters (``robust``, ``tukey_c``, ...).
    """
    data = real_array(sessions, "sessions")
    if data.ndim != 3 or data.shape[2] != len(variables):
        raise ValueError(
            f"sessions must be (n_sessions, n_points, n_vars) with one variable name per column; got shape "
            f"{data.shape} and {len(variables)} names"
        )
    index = {v.replace("_", ".", 1) if "." not in v else v: k for k, v in enumerate(variables)}
    out = data.copy()
    shares: dict[str, float] = {}
    for joint, spec in joints.items():
        wanted = [f"{joint}.{n}" for n in spec.names]
        found = [w for w in wanted if w in index]
        if not found:
            continue
        if len(found) != 3:
            raise ValueError(
                f"joint {joint!r}: the placement filter needs all three of its angles {wanted}; the table has {found}"
            )
        cols = [index[w] for w in wanted]
        if space:
            space_filter = PlacementSpaceFilter(**params)
            out[:, :, cols] = space_filter.fit_transform(data[:, :, cols])
            shares[joint] = _share(data[:, :, cols], out[:, :, cols])
            continue
        signs = np.asarray(spec.signs, dtype=float)
        raw = data[:, :, cols] * signs  # signs are +-1: the model's angles back to the sequence's
        filt = PlacementFilter(spec.sequence, spec.sequence, spec.intrinsic, proximal=spec.proximal, **params)
        out[:, :, cols] = filt.fit_transform(raw) * signs
        shares[joint] = filt.placement_share_
    return out, shares


class PlacementSpaceFilter(TransformerMixin, BaseEstimator):  # type: ignore[misc]
    """Remove from each session only what lies in the placement space: offsets and cross-talk of its own motion.

    To first order a misplaced marker changes each angle of a joint by ``a + b cos(theta(t)) + c sin(theta(t))``,
    with ``theta`` the joint's dominant angle (its flexion) in the same session: a constant offset from a
    frame turned about the flexion axis, and cross-talk that follows the flexion from a frame turned about
    another axis. The same form also covers what :class:`PlacementFilter`'s rigid rotations cannot: a marker
    that two segments share, or one that slides with the skin as the joint flexes (the robot arm's hinge
    marker). Per session and angle, the deviation from the sessions' reference is regressed on those three
    functions (Tukey's biweight by default, as :class:`PlacementFilter`), and only the fitted part is
    removed; the mean correction over sessions is held at zero (the common error is not identifiable).

    Parameters
    ----------
    dominant : int or None, default None
        The column of the dominant angle; None: the one whose reference curve has the largest range.
    robust : bool, default True
    tukey_c : float, default 2.0
    n_iter : int, default 3
        Re-estimations of the reference from the corrected sessions.

    Attributes
    ----------
    reference_ : ndarray, shape (n_points, n_angles)
    coef_ : ndarray, shape (n_sessions, n_angles, 3)
        ``(a, b, c)`` removed from each session given to ``fit``.
    dominant_ : int

    Examples
    --------
    >>> t = np.linspace(0, 1, 101)
    >>> theta = 65 - 65 * np.cos(2 * np.pi * t)
    >>> err = np.array([[0.5, -1.0, 0.3], [-0.2, 0.4, 0.8], [0.0, 0.6, -0.9]])
    >>> r = np.radians(theta)
    >>> X = np.stack([theta + a + b * np.cos(r) + c * np.sin(r) for a, b, c in err])[..., None]
    >>> out = PlacementSpaceFilter(robust=False).fit_transform(X)
    >>> bool(np.abs(out - out.mean(axis=0)).max() < 0.05)  # first order: the small second-order rest stays
    True
    """

    def __init__(self, dominant: int | None = None, robust: bool = True, tukey_c: float = 2.0, n_iter: int = 3):
        self.dominant = dominant
        self.robust = robust
        self.tukey_c = tukey_c
        self.n_iter = n_iter

    def _data(self, x: ArrayLike | FDataGrid) -> tuple[_FloatArray, FDataGrid | None]:
        grid = x if isinstance(x, FDataGrid) else None
        data = real_array(grid.data_matrix if grid is not None else x, "X", what="a numeric array or an FDataGrid")
        if data.ndim == 2:
            data = data[..., None]
        if data.ndim != 3 or data.shape[1] < 4:
            raise ValueError(
                f"X must be (n_sessions, n_points) or (n_sessions, n_points, n_angles) with at least 4 points, "
                f"got shape {data.shape}"
            )
        check_finite(data, "X", hint="fill or drop gaps before filtering")
        return data, grid

    def _check_params(self) -> None:
        _check_robust(self.robust, self.tukey_c)
        if isinstance(self.n_iter, bool) or not isinstance(self.n_iter, (int, np.integer)) or self.n_iter < 1:
            raise ValueError(f"n_iter must be an integer >= 1, got {self.n_iter!r}")

    def _fit_sessions(self, data: _FloatArray, ref: _FloatArray, dom: int) -> _FloatArray:
        """(a, b, c) per session and angle: the placement-space fit of ``data - ref``."""
        r = np.radians(data[:, :, dom])
        design = np.stack([np.ones_like(r), np.cos(r), np.sin(r)], axis=2)  # (s, t, 3)
        dev = data - ref[None]  # (s, t, v)
        w = np.ones(dev.shape)
        coef = np.zeros((data.shape[0], data.shape[2], 3))
        for _ in range(20 if self.robust else 1):
            normal = np.einsum("stv,stp,stq->svpq", w, design, design)
            rhs = np.einsum("stv,stp,stv->svp", w, design, dev)
            coef = np.linalg.solve(normal + 1e-12 * np.eye(3), rhs[..., None])[..., 0]
            if not self.robust:
                break
            w = _tukey_weights(np.abs(dev - np.einsum("stp,svp->stv", design, coef)), float(self.tukey_c))
        return coef

    def _removed(self, data: _FloatArray, coef: _FloatArray, dom: int) -> _FloatArray:
        r = np.radians(data[:, :, dom])
        design = np.stack([np.ones_like(r), np.cos(r), np.sin(r)], axis=2)
        return np.einsum("stp,svp->stv", design, coef)

    def fit(self, X: ArrayLike | FDataGrid, y: Any = None) -> PlacementSpaceFilter:
        """Estimate the reference and each session's placement-space terms."""
        self._check_params()
        data, _ = self._data(X)
        if data.shape[0] < 2:
            raise ValueError(f"PlacementSpaceFilter needs at least 2 sessions to compare, got {data.shape[0]}")
        ref = data.mean(axis=0)
        if self.dominant is None:
            dom = int(np.argmax(np.ptp(ref, axis=0)))
        else:
            if isinstance(self.dominant, bool) or not isinstance(self.dominant, (int, np.integer)):
                raise ValueError(f"dominant must be a column index or None, got {self.dominant!r}")
            if not 0 <= self.dominant < data.shape[2]:
                raise ValueError(f"dominant={self.dominant} but X has {data.shape[2]} angle column(s)")
            dom = int(self.dominant)
        coef = np.zeros((data.shape[0], data.shape[2], 3))
        for _ in range(int(self.n_iter)):
            coef = self._fit_sessions(data, ref, dom)
            removed = self._removed(data, coef, dom)
            removed -= removed.mean(axis=0)  # the mean correction stays at zero
            ref = (data - removed).mean(axis=0)
        self.reference_, self.coef_, self.dominant_ = ref, coef, dom
        self.n_points_ = data.shape[1]
        return self

    def transform(self, X: ArrayLike | FDataGrid) -> _FloatArray | FDataGrid:
        """Each session minus its own placement-space terms against the reference."""
        check_is_fitted(self, "reference_")
        self._check_params()
        data, grid = self._data(X)
        if data.shape[1] != self.n_points_ or data.shape[2] != self.reference_.shape[1]:
            raise ValueError(
                f"X has shape {data.shape[1:]} per session but the filter was fitted on {self.reference_.shape}"
            )
        coef = self._fit_sessions(data, self.reference_, self.dominant_)
        out = data - self._removed(data, coef, self.dominant_)
        if isinstance(X, FDataGrid):
            return X.copy(data_matrix=out)
        return out[..., 0] if np.asarray(X).ndim == 2 else out


def baudet_crosstalk(angles: ArrayLike, flexion: int = 1, adduction: int = 0) -> _FloatArray:
    """Baudet et al. (2014, PLoS ONE 9: e102098): remove knee cross-talk by PCA of the flexion-adduction plane.

    Implemented from the published description: per curve, the (flexion, adduction) samples over the cycle
    are centred and their first principal axis found; a flexion axis misaligned by ``alpha`` tilts that axis
    by ``alpha`` away from the flexion coordinate, so both coordinates are rotated back by ``-alpha``. It
    corrects cross-talk within each curve (no reference between sessions) and leaves offsets alone.

    Parameters
    ----------
    angles : array_like, shape (n_curves, n_points, n_angles)
    flexion, adduction : int
        The columns of flexion and adduction (mocapfda's ``knee_y`` and ``knee_x``: 1 and 0).

    Returns
    -------
    ndarray, the same shape: the two columns rotated, the others as given.
    """
    data = real_array(angles, "angles")
    if data.ndim != 3 or max(flexion, adduction) >= data.shape[2] or flexion == adduction:
        raise ValueError("angles must be (n_curves, n_points, n_angles) with distinct flexion and adduction columns")
    check_finite(data, "angles")
    out = data.copy()
    f, a = data[:, :, flexion], data[:, :, adduction]
    fc, ac = f - f.mean(axis=1, keepdims=True), a - a.mean(axis=1, keepdims=True)
    # first principal axis of each curve's (f, a) cloud: alpha = atan2(v_a, v_f), half the angle of the covariance
    sff, saa, sfa = (fc * fc).sum(axis=1), (ac * ac).sum(axis=1), (fc * ac).sum(axis=1)
    alpha = 0.5 * np.arctan2(2.0 * sfa, sff - saa)
    c, s = np.cos(alpha)[:, None], np.sin(alpha)[:, None]
    out[:, :, flexion] = c * f + s * a
    out[:, :, adduction] = -s * f + c * a
    return out


def rivest_alignment(angles: ArrayLike, sequence: str = "yxz", columns: str = "xyz", flexion: str = "y") -> _FloatArray:
    """Rivest (2005, J Biomech 38: 1604-1611): realign the knee's axes so that it moves most like a hinge.

    Implemented from the published description's principle: per curve, the constant rotation of the distal
    frame about its two non-flexion axes (two parameters: a turn about the flexion axis itself changes only
    the flexion offset, which the criterion cannot see) that makes the two secondary angles vary least over
    the cycle (the knee's
    flexion axis misaligned makes flexion leak into them) is estimated by least squares
    (:func:`scipy.optimize.least_squares`) and undone. Within each curve, with no reference between sessions;
    a constant offset about the flexion axis is not identifiable and is left alone.

    Parameters
    ----------
    angles : array_like, shape (n_curves, n_points, 3)
        One joint's three angles in ``columns`` order, computed with ``sequence``.
    sequence, columns : str
        As :class:`PlacementFilter`.
    flexion : str
        The flexion axis (its angle is not in the criterion).

    Returns
    -------
    ndarray, the same shape.
    """
    from scipy.optimize import least_squares

    filt = PlacementFilter(sequence, columns)
    filt._check_params()
    data, _ = filt._angles(angles)
    rot = filt._rotations(data)
    if flexion not in ("x", "y", "z"):
        raise ValueError(f"flexion must be the axis 'x', 'y' or 'z', got {flexion!r}")
    secondary = [k for k, axis in enumerate(columns) if axis != flexion]
    others = np.eye(3)[["xyz".index(a) for a in "xyz" if a != flexion]]  # (2, 3): the proximal frame's other axes
    out = np.empty_like(data)
    for i in range(data.shape[0]):

        def turn(p: _FloatArray, r: _FloatArray = rot[i]) -> _FloatArray:
            return Rotation.from_rotvec(p @ others).as_matrix() @ r

        def resid(p: _FloatArray, k: int = i) -> _FloatArray:
            sec = filt._to_angles(turn(p)[None], data[k : k + 1])[0][:, secondary]
            return (sec - sec.mean(axis=0)).ravel()

        fit = least_squares(resid, np.zeros(2), x_scale=0.05)
        out[i] = filt._to_angles(turn(fit.x)[None], data[i : i + 1])[0]
    return out
