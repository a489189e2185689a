"""The bad-input campaign: every public function answers a mistake with what is wrong and what to do.

Each case is (call, exception type, fragments the message must contain). The
fragments are the "what is wrong" and "what to do" parts, so a message that
loses either fails. Commands are covered in tests/test_cli_robustness.py.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from skfda import FDataGrid
from skfda.representation.basis import BSplineBasis, FourierBasis

import mocapfda as m
from mocapfda import _validate, rfda
from mocapfda.filter import FPCAFilter

RNG = np.random.default_rng(0)
T = np.linspace(0, 1, 21)
B = BSplineBasis((0, 1), 10)
Y = np.sin(2 * np.pi * T)[:, None] + RNG.normal(0, 0.1, (21, 4))
IDENTICAL = np.tile(np.sin(2 * np.pi * T)[:, None], (1, 5))  # five identical curves, R layout
PTS = RNG.normal(size=(20, 3))
SIG = np.cos(2 * np.pi * np.arange(600) / 100)
SESS = RNG.normal(size=(5, 21))


def _fd(y):
    return rfda.smooth_basis(T, y, B).fd


CASES = {
    # --- the cases the campaign of issue 13 found
    "fdpar: lfd above the B-spline order (R stops too)": (
        lambda: rfda.fdpar(BSplineBasis((0, 1), 10, order=4), 5, 1.0),
        ValueError,
        ["derivative of order 5", "order 4", "smooth nothing", "lfd <= 3"],
    ),
    "fdpar: lfd equal to the order": (lambda: rfda.fdpar(B, 4, 1.0), ValueError, ["order 4", "lfd <= 3"]),
    "pca_fd: five identical curves": (
        lambda: rfda.pca_fd(_fd(IDENTICAL), nharm=2),
        ValueError,
        ["5 curves do not vary", "equals their mean", "curves that differ"],
    ),
    "pca_fd: zero curves, uncentred": (
        lambda: rfda.pca_fd(_fd(0 * IDENTICAL), nharm=2, centerfns=False),
        ValueError,
        ["do not vary", "every curve is 0"],
    ),
    "FPCAFilter: five identical sessions": (
        lambda: FPCAFilter(1).fit(FDataGrid(IDENTICAL.T, T)),
        ValueError,
        ["do not vary", "curves that differ"],
    ),
    "variation_from_reference: no sessions": (
        lambda: m.variation_from_reference(np.empty((0, 101)), np.zeros(101)),
        ValueError,
        ["sessions is empty", "(0, 101", "at least one curve"],
    ),
    "rmse: no curves": (lambda: m.rmse(np.empty((0, 101)), np.zeros(101)), ValueError, ["curves is empty"]),
    "between_session_variance: no points": (
        lambda: m.between_session_variance(np.empty((3, 0))),
        ValueError,
        ["empty", "at least one sample"],
    ),
    "between_session_variance: smooth_basis's points x sessions layout": (
        lambda: m.between_session_variance(RNG.normal(size=(101, 10))),
        ValueError,
        ["(101, 10)", "101 curves of only 10 points", "sessions.T", "FDataGrid"],
    ),
    "variation_from_reference: transposed sessions": (
        lambda: m.variation_from_reference(RNG.normal(size=(101, 10)), np.zeros(101)),
        ValueError,
        ["(10,)", "transpose"],
    ),
    "metrics: complex sessions": (
        lambda: m.between_session_variance(np.ones((3, 4)) * 1j),
        TypeError,
        ["sessions is complex", "x.real"],
    ),
    "lambda2gcv: log10 lambda 400 overflows": (
        lambda: rfda.lambda2gcv(400, T, Y, B),
        ValueError,
        ["log10lambda must lie in [-300, 300]", "400"],
    ),
    "lambda2gcv: no lambdas": (lambda: rfda.lambda2gcv([], T, Y, B), ValueError, ["log10lambda is empty"]),
    "lambda2gcv: a string": (lambda: rfda.lambda2gcv("big", T, Y, B), TypeError, ["log10lambda", "pass numbers"]),
    "lambda2gcv: NaN": (lambda: rfda.lambda2gcv(np.nan, T, Y, B), ValueError, ["log10lambda", "not a finite"]),
    "optimise_lambda: bounds that overflow": (
        lambda: rfda.optimise_lambda(T, Y, B, bounds=(400, 500)),
        ValueError,
        ["bounds must lie in [-300, 300]"],
    ),
    "optimise_lambda: decreasing bounds": (
        lambda: rfda.optimise_lambda(T, Y, B, bounds=(2, -2)),
        ValueError,
        ["two increasing"],
    ),
    "optimise_lambda: string argvals": (
        lambda: rfda.optimise_lambda("abc", Y, B),
        TypeError,
        ["argvals", "pass numbers"],
    ),
    "smooth_basis: empty arrays": (
        lambda: rfda.smooth_basis([], np.empty((0, 3)), B),
        ValueError,
        ["argvals is empty", "at least one curve"],
    ),
    "smooth_basis: no curves": (
        lambda: rfda.smooth_basis(T, np.empty((21, 0)), B),
        ValueError,
        ["y is empty", "(21, 0)"],
    ),
    "smooth_basis: complex argvals": (lambda: rfda.smooth_basis(T + 0j, Y, B), TypeError, ["argvals is complex"]),
    "lambda2gcv: empty y": (lambda: rfda.lambda2gcv(-2, T, np.empty((21, 0)), B), ValueError, ["y is empty"]),
    "eval_basis: a point outside the basis": (
        lambda: rfda.eval_basis([0.5, 2.0], B),
        ValueError,
        ["inside the basis interval [0.0, 1.0]", "[0.5, 2.0]"],
    ),
    "inprod: rng outside the basis": (
        lambda: rfda.inprod(B, B, rng=(0.5, 1.5)),
        ValueError,
        ["rng (0.5, 1.5)", "outside the basis interval", "integrate inside it"],
    ),
    "fdpar: penmat of the wrong size": (
        lambda: rfda.fdpar(B, 2, 1.0, penmat=np.eye(3)),
        ValueError,
        ["penmat must be nbasis x nbasis = (10, 10)", "got shape (3, 3)"],
    ),
    "smooth_basis: covariates with other rows": (
        lambda: rfda.smooth_basis(T, Y, B, covariates=np.ones((5, 1))),
        ValueError,
        ["one row per point of argvals (n_points = 21)", "(5, 1)"],
    ),
    "segment_frames: complex markers": (
        lambda: m.segment_frames(PTS + 0j, PTS + [0, 0, 1], PTS + [1, 0, 0]),
        TypeError,
        ["z_start is complex", "x.real"],
    ),
    "segment_frames: infinite marker": (
        lambda: m.segment_frames(np.vstack([PTS[:-1], [np.inf, 0, 0]]), PTS + [0, 0, 1], PTS + [1, 0, 0]),
        ValueError,
        ["z_start has 1 infinite values", "index (19, 0)", "NaN (a gap)"],
    ),
    "angles_to_rotation: infinite angle": (
        lambda: m.angles_to_rotation([[np.inf, 0, 0]]),
        ValueError,
        ["angles has 1 infinite values", "NaN (a gap)"],
    ),
    "rotation_to_angles: infinite matrix": (
        lambda: m.rotation_to_angles(np.full((2, 3, 3), np.inf)),
        ValueError,
        ["r has 18 infinite values"],
    ),
    "joint_angles: complex rotations": (
        lambda: m.joint_angles(np.eye(3) + 0j, np.eye(3)),
        TypeError,
        ["r_parent is complex"],
    ),
    # --- widened: the other public functions
    "find_cycle_events: complex signal": (
        lambda: m.find_cycle_events(SIG + 0j, 100.0),
        TypeError,
        ["signal is complex"],
    ),
    "find_cycle_events: text": (lambda: m.find_cycle_events("abc", 100.0), TypeError, ["signal", "pass numbers"]),
    "time_normalise: complex x": (
        lambda: m.time_normalise(SIG + 0j, [0, 100, 200], 51),
        TypeError,
        ["x is complex"],
    ),
    "time_normalise: text events": (
        lambda: m.time_normalise(SIG, ["a", "b"], 51),
        TypeError,
        ["events", "pass numbers"],
    ),
    "mean_cycle: complex cycles": (lambda: m.mean_cycle(np.ones((2, 5)) * 1j), TypeError, ["cycles is complex"]),
    "dtw_normalise: complex template": (
        lambda: m.dtw_normalise([SIG[:90], SIG[:110]], SIG[:100] + 0j),
        TypeError,
        ["template[0] is complex"],
    ),
    "dtw_normalise: text cycle": (
        lambda: m.dtw_normalise([SIG[:90], "abc"]),
        TypeError,
        ["cycles[1]", "pass numbers"],
    ),
    "FPCAFilter: an array instead of curves": (
        lambda: FPCAFilter(1).fit(SESS),
        TypeError,
        ["FDataGrid", "FDataBasis"],
    ),
    "FPCAFilter: a proportion >= 1": (
        lambda: FPCAFilter(1.5).fit(FDataGrid(SESS, T)),
        ValueError,
        ["proportion of variance", "(0, 1)"],
    ),
    "FPCAFilter: more modes than sessions": (
        lambda: FPCAFilter(10, basis=FourierBasis((0, 1), 5)).fit(FDataGrid(SESS, T)),
        ValueError,
        ["n_components=10", "n_components <= 4"],
    ),
    "create_fourier_basis: text rangeval": (
        lambda: rfda.create_fourier_basis("ab", 5),
        TypeError,
        ["rangeval must be two numbers", "pass numbers"],
    ),
    "create_bspline_basis: text breaks": (
        lambda: rfda.create_bspline_basis((0, 1), 8, breaks=["a", "b"]),
        TypeError,
        ["breaks must be numbers", "pass numbers"],
    ),
    "create_fourier_basis: complex rangeval": (
        lambda: rfda.create_fourier_basis(np.array([0, 1j]), 5),
        TypeError,
        ["rangeval is complex"],
    ),
    "basis_matrix: text points": (lambda: rfda.basis_matrix(B, "abc"), TypeError, ["x must be", "pass numbers"]),
    "eval_fd: complex points": (lambda: rfda.eval_fd(T + 0j, _fd(Y)), TypeError, ["evalarg is complex"]),
    "harmonic_acceleration: text period": (
        lambda: rfda.harmonic_acceleration("100"),
        TypeError,
        ["period must be a real number", "e.g. 100"],
    ),
    "harmonic_acceleration: infinite period": (
        lambda: rfda.harmonic_acceleration(float("inf")),
        ValueError,
        ["period must be finite"],
    ),
    "rmse: truth of another length": (lambda: m.rmse(SESS, np.zeros(7)), ValueError, ["(21,)", "(7,)"]),
    "between_session_variance: one session": (
        lambda: m.between_session_variance(SESS[:1]),
        ValueError,
        ["more sessions than ddof=1", "more sessions"],
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_gets_a_message_saying_what_and_what_to_do(case):
    call, exc_type, fragments = CASES[case]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy warning on the way to the error
        with pytest.raises(exc_type) as info:
            call()
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"


def test_nan_stays_a_gap_where_it_was_one():
    """The checks refuse infinities but keep NaN's meaning (a missing frame) where the API gives it one."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rot = m.angles_to_rotation([[np.nan, 0.0, 0.0], [10.0, 0.0, 0.0]])
    assert np.isnan(rot[0]).any() and np.isfinite(rot[1]).all()
    z_start = PTS.copy()
    z_start[3] = np.nan
    frames = m.segment_frames(z_start, PTS + [0, 0, 1], PTS + [1, 0, 0])
    assert np.isnan(frames.rotation[3]).all() and np.isfinite(frames.rotation[4]).all()


def test_more_sessions_than_points_is_fine_as_fdatagrid():
    """The layout check only second-guesses plain arrays: an FDataGrid's grid says which axis is time."""
    many = RNG.normal(size=(101, 10))
    value = m.between_session_variance(FDataGrid(many, np.linspace(0, 1, 10)))
    assert value == pytest.approx(many.var(axis=0, ddof=1).mean())
    assert m.between_session_variance(RNG.normal(size=(20, 5))) > 0  # a few sessions of few points stay fine


def test_validate_helpers_directly():
    assert _validate.real_array(np.arange(3, dtype=np.int32), "x").dtype == np.float64
    with pytest.raises(TypeError, match="x must be a numeric array, got dtype object"):
        _validate.real_array([object()], "x")
    with pytest.raises(TypeError, match="could not make an array"):
        _validate.real_array([[1, 2], [3]], "x")
    with pytest.raises(ValueError, match=r"x is empty \(shape \(2, 0\) \(rows, cols\)\)"):
        _validate.check_not_empty(np.empty((2, 0)), "x", axes="(rows, cols)")
    with pytest.raises(ValueError, match="2 NaN or infinite values"):
        _validate.check_finite(np.array([np.nan, np.inf, 0.0]), "x")
    with pytest.raises(TypeError, match="lambda must be a real number, got bool"):
        _validate.real_number(True, "lambda")
    with pytest.raises(ValueError, match="must be finite"):
        _validate.real_number(float("inf"), "lambda")
