"""Does the filter keep what matters? Placement error removed and real change kept, every method side by side.

The paper's experiments, and this package's until now, measured the filters on sessions that differ by
placement error alone, where a filter that collapses the sessions onto their mean wins by construction. Here
the gait simulation (:func:`mocapfda.experiments.gait.curves.gait_session_curves`) carries a real change between
sessions as well (:class:`mocapfda.simulate.change.SessionChange`: a phase-local flexion change, an offset,
a timing or amplitude change, in the later sessions, progressively, or in one session), applied to the
walking itself, so it reaches the markers and every measured angle, and both truths are kept apart: the
placement error is the measured minus the clean sessions, the change the clean sessions minus the same
clean sessions simulated without it. Each method is scored by :func:`mocapfda.metrics.filter_score`:

* **error removed**: the share of the placement error's between-session spread the method removes;
* **change kept**: the method's change (its output minus its output on the same sessions without the
  change) projected on the true change, as a share of it;
* **RMSE between**: the between-session error left (deg), and **detected**: the share of subjects whose
  changed variable shows a session effect (:func:`mocapfda.inference.session_effect_test`, later vs earlier
  sessions, p < 0.05) after the method; without a change, the false-positive rate.

The mean placement error over sessions is not identifiable from the sessions (nothing separates it from the
subject's true curve), so every measure uses deviations from the session mean; its size is reported apart
(``rmse_floor``). For the same reason a constant real change (``offset``) is indistinguishable from
placement error to every method here: it is in the table to show that, not as a failure to fix.

Methods: no filter; each session's constant offset removed; the sessions' mean; the f-PCA filter as the
paper's text reads (centred, keep the mean and L = 1 dominant mode), as its equation 17 reads (remove
L = 1, and L = 2), and removing as many modes as leave-one-session-out cross-validation finds
(:func:`mocapfda.filter.loso_n_components`); the placement filter (:class:`mocapfda.filter.PlacementFilter`:
each session's constant segment rotations undone), least squares and robust (the default), and the
placement-space filter (:class:`mocapfda.filter.PlacementSpaceFilter`: offsets and cross-talk of the
joint's own flexion); and two published corrections of the changed joint's cross-talk, each within one
session: Baudet et al. (2014, the flexion axis onto the first principal axis of flexion-adduction) and Rivest
(2005, the distal axes turned so the joint moves most like a hinge).

Examples
--------
>>> rows = run_change(["swing-bump"], seeds=[0], n_subjects=1, n_sessions=4, n_trials=1,
...                   methods=["no filter", "mean only", "placement (robust)"])
>>> [(r["method"], round(r["change_kept"].mean, 2)) for r in rows]  # doctest: +SKIP
[('no filter', 1.0), ('mean only', 0.0), ('placement (robust)', ...)]


Layout: ``api`` (the experiment), ``report`` (tables and figures), ``cli`` (the command line).
"""

from mocapfda.experiments.change.api import (
    CHANGES,
    DEFAULT_CHANGES,
    EXPERIMENTS,
    METHODS,
    VALUES,
    ChangeCurves,
    change_curves,
    gait_change_curves,
    robot_arm_change_curves,
    run_change,
    score_run,
)
from mocapfda.experiments.change.cli import add_arguments, run
from mocapfda.experiments.change.report import format_rows, plot_tradeoff

__all__ = [
    "CHANGES",
    "ChangeCurves",
    "DEFAULT_CHANGES",
    "EXPERIMENTS",
    "METHODS",
    "VALUES",
    "add_arguments",
    "change_curves",
    "format_rows",
    "gait_change_curves",
    "plot_tradeoff",
    "robot_arm_change_curves",
    "run",
    "run_change",
    "score_run",
]
