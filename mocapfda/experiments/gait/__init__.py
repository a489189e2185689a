"""Simulate the paper's human gait experiment, f-PCA-filter each variable's sessions, compare with Figures 5 and 6.

Pipeline (Haratian et al. 2014, Sections II.B-C and III): ten subjects, ten
sessions of marker wearing each, six 5-s walking trials per session at 200 Hz,
markers re-placed before every session with random errors within 2 cm
(:func:`mocapfda.experiments.gait.curves.gait_session_curves`: lower-limb model,
Gram-Schmidt segment frames, clinical-sequence angles (flexion or pitch
first: :data:`mocapfda.angles.CLINICAL_SEQUENCES`; the paper's R = Rx Ry Rz
puts the foot's large swing pitch in the middle, near its singularity), heel contacts
from the markers, strides between consecutive right heel contacts, linear time
normalisation, each session's curve the mean over its trials' strides) ->
per subject and per variable, the ten session curves as a scikit-fda
``FDataGrid`` filtered by :class:`mocapfda.filter.FPCAFilter` on a Fourier
basis, keeping the L dominant modes -> per variable, averaged over subjects:

* ``before`` / ``after``: the mean between-session variance (deg^2), the mean
  over the stride of the pointwise variance across sessions
  (:func:`mocapfda.metrics.between_session_variance`, ``ddof=1``);
* ``reduction_pct``: the mean over subjects of each subject's reduction
  ``100 (before - after) / before`` (the paper's "averaged improvement");
* ``truth_rmse_before_deg`` / ``truth_rmse_after_deg``: RMS error of the
  session curves against the subject's truth measured with unperturbed
  markers (:func:`mocapfda.metrics.rmse`, mean of per-session RMS errors);
  ``generating_rmse_*`` the same against the generating curves, and
  ``truth_rmse_session_mean_deg`` the error of the mean of the sessions (what
  a filter that only pulls sessions together could reach at best).

The paper reports a mean reduction of 95.76 % (least 88.15 % for pelvis Y,
most 99.59 % for knee Y).

What the filter can and cannot do here (measured with the defaults, seed 0):
a marker moved on a rigid segment turns that segment's measured frame by a
constant rotation for the whole session.  Joint angles then gain a constant
offset (about 99 % of the between-session variance of pelvis, hip and ankle
angles is a per-session constant) plus crosstalk proportional to the other
angles (e.g. knee flexion leaking into knee_x when the thigh wand is off).
These placement effects *are* the dominant between-session modes, so keeping
the L dominant modes keeps them: centred, L = 1 removes only ~5 % of the
between-session variance and moves sessions ~4 % closer to the truth;
uncentred L = 1 removes ~33 % (it folds offsets into the common shape) but
moves some variables away from the truth.  Removing the dominant mode instead
(``keep="minor"``, not the paper's method) removes ~95 % and halves
the error against the truth; no filter that only pulls sessions together can
remove the error common to all sessions (``truth_rmse_session_mean_deg``).

Examples
--------
>>> res = run_gait(n_subjects=1, n_sessions=4, n_trials=1, seed=0)
>>> [r.variable for r in res.rows][:4]
['pelvis_x', 'pelvis_y', 'pelvis_z', 'hip_x']
>>> all(r.after <= r.before for r in res.rows)
True


Layout: ``curves`` (simulated markers measured into session curves), ``api`` (the experiment), ``report`` (tables and figures), ``cli`` (the command line).
"""

from mocapfda.experiments.gait.api import (
    DEFAULT_N_BASIS,
    PAPER_REDUCTION_PCT,
    SEED_VALUES,
    GaitResult,
    GaitRow,
    evaluate,
    run_gait,
    seeds_gait,
    sweep,
)
from mocapfda.experiments.gait.cli import add_arguments, run
from mocapfda.experiments.gait.curves import NORMALISATIONS, GaitSessionCurves, gait_session_curves, lower_limb_model
from mocapfda.experiments.gait.report import format_seeds_table, format_table_gait, plot_bands, plot_sessions, summary

__all__ = [
    "DEFAULT_N_BASIS",
    "GaitResult",
    "GaitRow",
    "GaitSessionCurves",
    "NORMALISATIONS",
    "PAPER_REDUCTION_PCT",
    "SEED_VALUES",
    "add_arguments",
    "evaluate",
    "format_seeds_table",
    "format_table_gait",
    "gait_session_curves",
    "lower_limb_model",
    "plot_bands",
    "plot_sessions",
    "run",
    "run_gait",
    "seeds_gait",
    "summary",
    "sweep",
]
