"""Tests for mocapfda.metrics: hand-computed values, brute-force loops, failure paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from skfda import FDataBasis, FDataGrid
from skfda.representation.basis import MonomialBasis

from mocapfda.metrics import between_session_variance, rmse, variation_from_reference

GRID = np.linspace(0.0, 1.0, 4)


# --------------------------------------------------------------------------- variation


def test_variation_hand_computed() -> None:
    sessions = np.array([[2.0, 0.0, 1.0, 1.0], [1.0, 1.0, 1.0, 5.0]])
    reference = np.array([1.0, 1.0, 1.0, 1.0])
    # session 0: (1 + 1 + 0 + 0) / 4 = 0.5 ; session 1: (0 + 0 + 0 + 4) / 4 = 1.0
    assert variation_from_reference(sessions, reference) == pytest.approx(0.75)
    mean, each = variation_from_reference(sessions, reference, per_session=True)
    assert mean == pytest.approx(0.75)
    np.testing.assert_allclose(each, [0.5, 1.0])


def test_variation_matches_brute_force_loop_multivariate() -> None:
    rng = np.random.default_rng(3)
    sessions = rng.normal(size=(5, 7, 3))
    reference = rng.normal(size=(7, 3))
    expected_each = np.zeros((5, 3))
    for i in range(5):
        for v in range(3):
            total = 0.0
            for j in range(7):
                total += abs(sessions[i, j, v] - reference[j, v])
            expected_each[i, v] = total / 7
    mean, each = variation_from_reference(sessions, reference, per_session=True)
    np.testing.assert_allclose(each, expected_each, rtol=1e-13)
    np.testing.assert_allclose(mean, expected_each.mean(axis=0), rtol=1e-13)
    assert mean.shape == (3,)


def test_variation_fdatagrid_inputs_same_as_arrays() -> None:
    sessions = np.array([[2.0, 0.0, 1.0, 1.0], [1.0, 1.0, 1.0, 5.0]])
    fd = FDataGrid(sessions, grid_points=GRID)
    ref_grid = FDataGrid(np.ones((1, 4)), grid_points=GRID)
    assert variation_from_reference(fd, ref_grid) == pytest.approx(0.75)
    assert variation_from_reference(fd, np.ones(4)) == pytest.approx(0.75)


def test_variation_fdatabasis_reference_is_evaluated_on_the_grid() -> None:
    # reference r(t) = t on the grid 0, 1/3, 2/3, 1; sessions are zero
    ref = FDataBasis(MonomialBasis(domain_range=(0, 1), n_basis=2), [[0.0, 1.0]])
    sessions = FDataGrid(np.zeros((2, 4)), grid_points=GRID)
    assert variation_from_reference(sessions, ref) == pytest.approx((0 + 1 / 3 + 2 / 3 + 1) / 4)


def test_variation_failures() -> None:
    sessions = np.zeros((3, 4))
    with pytest.raises(ValueError, match="shape"):
        variation_from_reference(sessions, np.zeros(5))
    with pytest.raises(ValueError, match="shape"):
        variation_from_reference(np.zeros(4), np.zeros(4))
    bad = sessions.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        variation_from_reference(bad, np.zeros(4))
    with pytest.raises(ValueError, match="NaN"):
        variation_from_reference(sessions, np.array([0.0, np.nan, 0.0, 0.0]))
    fd = FDataGrid(sessions, grid_points=GRID)
    with pytest.raises(ValueError, match="exactly one curve"):
        variation_from_reference(fd, fd)
    with pytest.raises(ValueError, match="different grid"):
        variation_from_reference(fd, FDataGrid(np.zeros((1, 4)), grid_points=GRID**2))
    with pytest.raises(TypeError, match="FDataBasis"):
        variation_from_reference(fd.to_basis(MonomialBasis(n_basis=2)), np.zeros(4))
    with pytest.raises(TypeError, match="grid is known"):
        variation_from_reference(sessions, FDataGrid(np.zeros((1, 4)), grid_points=GRID))
    with pytest.raises(TypeError, match="numeric"):
        variation_from_reference([["a", "b"]], np.zeros(2))


# --------------------------------------------------------------------------- variance


def test_between_session_variance_hand_computed() -> None:
    sessions = np.array([[0.0, 1.0, 5.0], [2.0, 1.0, 1.0]])
    # pointwise ddof=1 variances: 2, 0, 8 -> mean 10/3 ; ddof=0: 1, 0, 4 -> 5/3
    assert between_session_variance(sessions) == pytest.approx(10 / 3)
    assert between_session_variance(sessions, ddof=0) == pytest.approx(5 / 3)


def test_between_session_variance_brute_force_multivariate_and_grid() -> None:
    rng = np.random.default_rng(11)
    sessions = rng.normal(size=(6, 5, 2))
    expected = np.zeros(2)
    for v in range(2):
        acc = 0.0
        for j in range(5):
            column = sessions[:, j, v]
            m = sum(column) / 6
            acc += sum((c - m) ** 2 for c in column) / 5
        expected[v] = acc / 5
    result = between_session_variance(sessions)
    assert result.shape == (2,)
    np.testing.assert_allclose(result, expected, rtol=1e-12)
    fd = FDataGrid(sessions, grid_points=np.linspace(0, 1, 5))
    np.testing.assert_allclose(between_session_variance(fd), expected, rtol=1e-12)
    assert isinstance(between_session_variance(fd.coordinates[0]), float)


def test_between_session_variance_failures() -> None:
    with pytest.raises(ValueError, match="more sessions than ddof"):
        between_session_variance(np.zeros((1, 3)))
    with pytest.raises(ValueError, match="ddof must be >= 0"):
        between_session_variance(np.zeros((3, 3)), ddof=-1)
    with pytest.raises(TypeError, match="ddof must be an int"):
        between_session_variance(np.zeros((3, 3)), ddof=1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="NaN"):
        between_session_variance(np.array([[0.0, np.inf], [1.0, 1.0]]))
    with pytest.raises(ValueError, match="shape"):
        between_session_variance(np.zeros((2, 3, 4, 5)))


# --------------------------------------------------------------------------- rmse


def test_rmse_is_mean_of_per_curve_rms() -> None:
    curves = np.array([[3.0, -3.0, 3.0, -3.0], [1.0, 0.0, 0.0, 0.0]])
    # curve 0: RMS 3 ; curve 1: sqrt(1/4) = 0.5 -> mean 1.75 (pooled RMS would be sqrt(37/8))
    assert rmse(curves, np.zeros(4)) == pytest.approx(1.75)
    assert rmse(curves, np.zeros(4)) != pytest.approx(math.sqrt(37 / 8))


def test_rmse_per_curve_truth_and_multivariate_loop() -> None:
    rng = np.random.default_rng(5)
    curves = rng.normal(size=(4, 6, 2))
    truth = rng.normal(size=(4, 6, 2))
    expected = np.zeros(2)
    for v in range(2):
        expected[v] = np.mean(
            [math.sqrt(sum((curves[i, j, v] - truth[i, j, v]) ** 2 for j in range(6)) / 6) for i in range(4)]
        )
    np.testing.assert_allclose(rmse(curves, truth), expected, rtol=1e-12)
    single = truth[0]
    expected_single = np.array(
        [np.mean([math.sqrt(np.sum((curves[i, :, v] - single[:, v]) ** 2) / 6) for i in range(4)]) for v in range(2)]
    )
    np.testing.assert_allclose(rmse(curves, single), expected_single, rtol=1e-12)
    fd = FDataGrid(curves, grid_points=np.linspace(0, 1, 6))
    np.testing.assert_allclose(rmse(fd, single), expected_single, rtol=1e-12)


def test_rmse_zero_for_identical_curves() -> None:
    curves = np.tile(np.sin(GRID), (3, 1))
    assert rmse(curves, np.sin(GRID)) == 0.0


def test_rmse_failures() -> None:
    curves = np.zeros((3, 4))
    with pytest.raises(ValueError, match="curves' shape"):
        rmse(curves, np.zeros((2, 4)))
    with pytest.raises(ValueError, match="shape"):
        rmse(curves, np.zeros(3))
    with pytest.raises(ValueError, match="NaN"):
        rmse(curves, np.full((3, 4), np.nan))
    with pytest.raises(ValueError, match="NaN"):
        rmse(np.full((3, 4), np.nan), np.zeros(4))


def test_docstring_examples_run() -> None:
    import doctest

    import mocapfda.metrics

    result = doctest.testmod(mocapfda.metrics)
    assert result.attempted >= 5
    assert result.failed == 0
