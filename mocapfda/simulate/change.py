"""Real between-session changes with known shape and size, for simulations that must keep them.

Placement error is not the only thing that differs between sessions: a patient recovers, a brace is fitted, a
training programme changes the swing. A filter is only useful if it removes the first and keeps the second,
and that can only be measured where both are known. :class:`SessionChange` describes one change of a generated
gait angle, by shape, size and which sessions carry it; :func:`mocapfda.experiments.gait.curves.gait_session_curves`
applies it to the subject's walking (so it reaches the markers, the pipeline and every measured angle, as a
real change would) and returns the measured change apart from the placement error.

Shapes (``kind``), each a function of the gait phase ``p`` (strides, 0 = right initial contact):

* ``"bump"``: a phase-local change, ``size * exp(-((p - centre) / width)^2 / 2)`` (periodic in p), e.g. 4 deg
  more knee flexion in mid-swing;
* ``"offset"``: ``size`` degrees everywhere (a constant change: indistinguishable from placement error without
  an anatomical reference, see :mod:`mocapfda.experiments.change`);
* ``"timing"``: the curve delayed by ``size`` percent of the stride (``theta(p - size / 100)``);
* ``"amplitude"``: the curve's deviation from its stride mean scaled by ``1 + size / 100``.

Which sessions (``sessions``): ``"later"`` (the second half of the sessions carry the full change, the first half
none: before / after an intervention), ``"progressive"`` (a linear ramp from 0 in the first session to the full
change in the last), ``"one"`` (the last session only).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mocapfda.simulate.gait_model import GENERATED_VARIABLES, normative_angles, shift_phase

__all__ = ["CHANGE_KINDS", "CHANGE_SESSIONS", "ROBOT_FLEXION", "SessionChange"]

CHANGE_KINDS = ("bump", "offset", "timing", "amplitude")
#: The robot arm's one programmed angle, as a ``variable``.
ROBOT_FLEXION = "flexion"
CHANGE_SESSIONS = ("later", "progressive", "one")


@dataclass(frozen=True)
class SessionChange:
    """A real change of one generated gait angle between sessions.

    Parameters
    ----------
    kind : {"bump", "offset", "timing", "amplitude"}
        The shape (module docstring).
    variable : str
        One of :data:`~mocapfda.simulate.gait_model.GENERATED_VARIABLES` (``"knee_y"``: knee flexion), or
        ``"flexion"``: the robot arm's programmed flexion (:func:`mocapfda.simulate.robot_arm.simulate_robot_arm`).
    size : float
        Degrees (bump peak, offset), percent of the stride (timing), or percent of the amplitude (amplitude).
    centre, width : float
        Bump centre and SD, in strides (default: 0.75 +- 0.06, mid-swing).
    sessions : {"later", "progressive", "one"}
        Which sessions carry it, and how much (module docstring).

    Examples
    --------
    >>> ch = SessionChange("bump", "knee_y", 4.0)
    >>> ch.weights(4).tolist()
    [0.0, 0.0, 1.0, 1.0]
    >>> d = ch.delta(np.linspace(0, 1, 101), np.zeros((12, 13)))
    >>> round(float(d.max()), 6), int(np.argmax(d))
    (4.0, 75)
    """

    kind: str
    variable: str = "knee_y"
    size: float = 4.0
    centre: float = 0.75
    width: float = 0.06
    sessions: str = "later"

    def __post_init__(self) -> None:
        if self.kind not in CHANGE_KINDS:
            raise ValueError(f"kind must be one of {CHANGE_KINDS}, got {self.kind!r}")
        if self.variable not in GENERATED_VARIABLES + (ROBOT_FLEXION,):
            raise ValueError(
                f"variable must be a generated gait angle, one of {GENERATED_VARIABLES}, or {ROBOT_FLEXION!r} "
                f"(the robot arm), got {self.variable!r}"
            )
        if self.sessions not in CHANGE_SESSIONS:
            raise ValueError(f"sessions must be one of {CHANGE_SESSIONS}, got {self.sessions!r}")
        for name in ("size", "centre", "width"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
        if not self.width > 0:
            raise ValueError(f"width must be positive (strides), got {self.width!r}")

    @property
    def column(self) -> int:
        """Index of the changed variable among the generated gait angles."""
        if self.variable == ROBOT_FLEXION:
            raise ValueError("the robot arm's flexion is not a generated gait angle")
        return GENERATED_VARIABLES.index(self.variable)

    def weights(self, n_sessions: int) -> NDArray[np.float64]:
        """How much of the change each of ``n_sessions`` sessions carries (0 to 1)."""
        if isinstance(n_sessions, bool) or not isinstance(n_sessions, (int, np.integer)) or n_sessions < 2:
            raise ValueError(f"a change between sessions needs at least 2 sessions, got {n_sessions!r}")
        if self.sessions == "later":
            return (np.arange(n_sessions) >= n_sessions // 2).astype(float)
        if self.sessions == "progressive":
            return np.linspace(0.0, 1.0, n_sessions)
        w = np.zeros(n_sessions)
        w[-1] = 1.0
        return w

    def delta(self, phase: NDArray[np.float64], coefficients: NDArray[np.float64]) -> NDArray[np.float64]:
        """The full change of a gait variable (degrees) at ``phase``, for curves with these Fourier coefficients.

        ``coefficients``: (..., 12, 2H + 1), broadcasting against ``phase`` (per-trial curves); the
        timing and amplitude changes depend on the curve they change.
        """
        coef = np.asarray(coefficients, dtype=float)

        def curve(p: NDArray[np.float64]) -> NDArray[np.float64]:
            return normative_angles(p, coef)[..., self.column]

        def delayed(p: NDArray[np.float64], d: float) -> NDArray[np.float64]:
            return normative_angles(p, shift_phase(coef, d))[..., self.column]

        return self.delta_of(np.asarray(phase, dtype=float), curve, coef[..., self.column, 0], delayed)

    def delta_of(
        self,
        phase: NDArray[np.float64],
        curve: Callable[[NDArray[np.float64]], NDArray[np.float64]],
        mean: float | NDArray[np.float64],
        delayed: Callable[[NDArray[np.float64], float], NDArray[np.float64]] | None = None,
    ) -> NDArray[np.float64]:
        """The full change of any cyclic curve: ``curve(phase)`` (phase in cycles), its mean over a cycle.

        ``delayed(p, d)`` is the curve delayed by ``d`` cycles (default ``curve(p - d)``).
        """
        p = np.asarray(phase, dtype=float)
        if self.kind == "bump":
            d = (p - self.centre + 0.5) % 1.0 - 0.5  # periodic distance to the centre
            return self.size * np.exp(-0.5 * (d / self.width) ** 2)
        if self.kind == "offset":
            return np.full(p.shape, float(self.size))
        own = curve(p)
        if self.kind == "timing":
            later = curve(p - self.size / 100.0) if delayed is None else delayed(p, self.size / 100.0)
            return later - own
        return (own - mean) * (self.size / 100.0)
