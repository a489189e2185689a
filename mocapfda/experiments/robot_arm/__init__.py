"""Simulate the paper's robot-arm experiment, f-PCA-filter the sessions and compare with Table I.

Pipeline (Haratian et al. 2014, Sections II.B-C and III): for each placement
error radius, a reference session (markers on their nominal spots) and N
sessions with every marker moved by exactly r in its segment's plane
(:mod:`mocapfda.simulate.robot_arm`, as :class:`mocapfda.io.Recording`
objects) -> the files pipeline :mod:`mocapfda.sessions` with the shipped
``robot_arm`` marker model (``mocapfda/models/robot_arm.toml``): segment frames by Gram-Schmidt
(:func:`mocapfda.frames.segment_frames`) -> flexion = first angle of the
paper's R = Rx Ry Rz (:func:`mocapfda.angles.joint_angles`) -> cycles from
maximal flexion to maximal flexion, found from marker #1's height
(:func:`mocapfda.cycles.find_cycle_events`) -> linear time normalisation and
the mean cycle of each session (:mod:`mocapfda.cycles`) -> the f-PCA filter
across the sessions (:class:`mocapfda.filter.FPCAFilter`) -> the paper's
"variation" from the reference, before and after
(:func:`mocapfda.metrics.variation_from_reference`), and the same measure
against the programmed angle, which only a simulation knows.

Curves are functions of the cycle in percent (``argvals`` 0..100); angles in
degrees. The reference session is one recording shared by all radii, as in
the paper.

Seeds: the run's ``seed`` is the root of a ``numpy.random.SeedSequence``; the
reference session uses the child with spawn key ``(0,)`` and the sessions of
radius r the child ``(1, round(r * 10000))`` (r in units of 1 um), so adding or
reordering radii does not change any other radius' numbers.

What the filter can and cannot do here: a marker moved rigidly with its own
segment turns that segment's measured frame by a constant rotation about the
hinge axis, which adds a constant to the measured flexion; the displaced hinge
marker (stuck to RB1 but used for RB2's long axis) adds an error of the form
``c0 + c1 cos(theta) + c2 sin(theta)``. A constant offset is indistinguishable
from a session that really flexed further: centred f-PCA keeps it whenever it
is the dominant mode (the filter only pulls sessions to the mean along the
discarded modes), and uncentred f-PCA absorbs it into the scale of the common
shape. Neither can remove what is common to all sessions (their mean error).

Measured (defaults, 10 sessions, averaged over seeds 0-19, ``mocapfda robot-arm
--seeds 20``, which prints every reading with its 95 % interval): variation before
1.85 deg at 1 cm and 3.70 deg at 2 cm (paper: 2.02 and 5.69); the three
functions 1, cos(theta), sin(theta) explain > 99.9 % of the session-to-session
deviations, so centred f-PCA has about three nonzero modes, all of them
placement error. Reductions: centred L = 1 about 7-10 %, uncentred L = 1
about 26-31 %, L >= 2 below 1 %; replacing every session by the session mean
(what "keep no mode" would give) 68-74 %, the only choice near the paper's
63 %. Measurement noise at the Codamotion level changes these by < 0.1 point,
and so does the basis (Fourier with 5 or the default number of functions,
cubic B-splines with 13, with or without the fit residual): the deviations are
smooth, so no basis separates them from the motion.
With the hinge marker stuck to RB2 instead (``--hinge-marker-on rb2``) both
measured frames are rigid with their segments, every session's error is a
constant, the between-session variation has rank one, and centred L = 1
removes nothing (0 %); uncentred L = 1 gives 21-27 %.

Examples
--------
>>> res = run_robot_arm(radii=(1.0,), n_sessions=4, seed=1)
>>> row = res.rows[0]
>>> row.radius_cm, row.before_deg > row.after_deg
(1.0, True)


Layout: ``api`` (the experiment), ``report`` (tables and figures), ``cli`` (the command line).
"""

from mocapfda.experiments.robot_arm.api import (
    CYCLE_MARKER,
    PAPER_TABLE_I,
    SEED_VALUES,
    RobotArmCurves,
    RobotArmResult,
    RobotArmRow,
    measure_angles,
    robot_arm_model,
    robot_arm_session_curves,
    run_robot_arm,
    seeds_robot_arm,
    session_mean_cycles,
    simulate_radius,
    sweep_robot_arm,
    write_robot_arm_c3d,
)
from mocapfda.experiments.robot_arm.cli import add_arguments, run
from mocapfda.experiments.robot_arm.report import format_seeds_table, format_table_i, plot_curves, summary

__all__ = [
    "CYCLE_MARKER",
    "PAPER_TABLE_I",
    "RobotArmCurves",
    "RobotArmResult",
    "RobotArmRow",
    "SEED_VALUES",
    "add_arguments",
    "format_seeds_table",
    "format_table_i",
    "measure_angles",
    "plot_curves",
    "robot_arm_model",
    "robot_arm_session_curves",
    "run",
    "run_robot_arm",
    "seeds_robot_arm",
    "session_mean_cycles",
    "simulate_radius",
    "summary",
    "sweep_robot_arm",
    "write_robot_arm_c3d",
]
