"""The gait experiment's per-variable f-PCA filter and metrics, on curves with known structure."""

from __future__ import annotations

import numpy as np
import pytest

from mocapfda.experiments.gait import evaluate, run_gait
from mocapfda.experiments.gait.curves import GaitSessionCurves
from mocapfda.filter import periodic_basis
from mocapfda.pipeline import filter_sessions as pipeline_filter
from mocapfda.simulate.gait_model import VARIABLES


def filter_sessions(curves, *, n_components=1, centering=True, n_basis=11, keep="dominant"):
    # the experiment's filter: the pipeline's, on n_basis Fourier functions over the stride
    basis = periodic_basis((curves.argvals[0], curves.argvals[-1]), n_basis)
    return pipeline_filter(
        curves.sessions, curves.argvals, n_components=n_components, keep=keep, centering=centering, basis=basis
    )


T = np.linspace(0.0, 100.0, 101)
W = 2 * np.pi * T / 100.0


def _curves(sessions: np.ndarray, truth: np.ndarray) -> GaitSessionCurves:
    n_sub, n_ses = sessions.shape[:2]
    return GaitSessionCurves(
        argvals=T,
        variables=VARIABLES,
        sessions=sessions,
        sessions_clean=np.broadcast_to(truth[:, None], sessions.shape),
        truth_markers=truth,
        truth_generating=truth,
        n_strides=np.full((n_sub, n_ses), 4),
        contact_error_frames=np.zeros(1),
        settings={"n_subjects": n_sub, "n_sessions": n_ses, "fs": 200.0},
    )


def _orthogonal_scores(n: int, k: int, seed: int) -> np.ndarray:
    """k centred, mutually orthogonal score vectors over n sessions (sample-uncorrelated)."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, k))
    a -= a.mean(axis=0)
    q, _ = np.linalg.qr(a)
    return q * np.sqrt(n)


@pytest.fixture(scope="module")
def structured():
    """Two subjects; per variable: truth + big mode (cos) + small mode (sin 2w), uncorrelated scores."""
    n_sub, n_ses = 2, 8
    truth = np.empty((n_sub, T.size, 15))
    sessions = np.empty((n_sub, n_ses, T.size, 15))
    big_part = np.empty_like(sessions)
    for i in range(n_sub):
        for v in range(15):
            truth[i, :, v] = 10 * np.sin(W + v) + v
            s = _orthogonal_scores(n_ses, 2, seed=100 * i + v)
            big = 3.0 * s[:, :1] * np.cos(W)[None]
            small = 0.5 * s[:, 1:] * np.sin(2 * W)[None]
            big_part[i, :, :, v] = big
            sessions[i, :, :, v] = truth[i, :, v] + big + small
    return _curves(sessions, truth), big_part


def test_keeping_the_dominant_mode_removes_exactly_the_other(structured):
    curves, big_part = structured
    out = filter_sessions(curves, n_components=1, centering=True, n_basis=11)
    expected = curves.truth_markers[:, None] + big_part  # the scores are centred, so the mean is the truth
    np.testing.assert_allclose(out, expected, atol=1e-8)


def test_keeping_every_mode_is_the_identity(structured):
    curves, _ = structured
    n_ses = curves.n_sessions
    out = filter_sessions(curves, n_components=n_ses - 1, centering=True, n_basis=11)
    np.testing.assert_allclose(out, curves.sessions, atol=1e-8)
    out = filter_sessions(curves, n_components=n_ses, centering=False, n_basis=11)
    np.testing.assert_allclose(out, curves.sessions, atol=1e-8)


def test_variables_are_filtered_independently(structured):
    curves, _ = structured
    base = filter_sessions(curves, n_components=1, n_basis=11)
    changed = curves.sessions.copy()
    changed[..., 3] += np.random.default_rng(0).normal(size=changed[..., 3].shape)
    other = filter_sessions(_curves(changed, curves.truth_markers), n_components=1, n_basis=11)
    np.testing.assert_array_equal(np.delete(other, 3, axis=-1), np.delete(base, 3, axis=-1))
    assert np.abs(other[..., 3] - base[..., 3]).max() > 0.1


def test_metrics_match_brute_force_loops(structured):
    curves, _ = structured
    filtered = filter_sessions(curves, n_components=1, n_basis=11)
    rows, mean_red = evaluate(curves, filtered)
    assert [r.variable for r in rows] == list(VARIABLES)
    for v, row in enumerate(rows):
        bsv_b, bsv_a, red, rm_b, rm_a = [], [], [], [], []
        for i in range(curves.n_subjects):
            x, y, t = curves.sessions[i, :, :, v], filtered[i, :, :, v], curves.truth_markers[i, :, v]
            vb = np.mean([np.var(x[:, p], ddof=1) for p in range(T.size)])
            va = np.mean([np.var(y[:, p], ddof=1) for p in range(T.size)])
            bsv_b.append(vb)
            bsv_a.append(va)
            red.append(100 * (vb - va) / vb)
            rm_b.append(np.mean([np.sqrt(np.mean((x[s] - t) ** 2)) for s in range(x.shape[0])]))
            rm_a.append(np.mean([np.sqrt(np.mean((y[s] - t) ** 2)) for s in range(y.shape[0])]))
        assert row.before == pytest.approx(np.mean(bsv_b), rel=1e-12)
        assert row.after == pytest.approx(np.mean(bsv_a), rel=1e-9, abs=1e-12)
        assert row.reduction_pct == pytest.approx(np.mean(red), rel=1e-9)
        assert row.truth_rmse_before_deg == pytest.approx(np.mean(rm_b), rel=1e-12)
        assert row.truth_rmse_after_deg == pytest.approx(np.mean(rm_a), rel=1e-9)
    assert mean_red == pytest.approx(np.mean([r.reduction_pct for r in rows]))
    # closed form for the structured data: only the cos mode is left; the pointwise
    # variance of 3 s cos(w) with sum(s^2) = n averages 9 n/(n-1) * mean(cos^2)
    n = curves.n_sessions
    expected_after = 9.0 * n / (n - 1) * np.mean(np.cos(W) ** 2)
    assert rows[0].after == pytest.approx(expected_after, rel=1e-8)


def test_run_gait_on_given_curves_and_bad_arguments(structured):
    curves, _ = structured
    res = run_gait(curves=curves, n_components=1, n_basis=11)
    assert res.settings["n_components"] == 1 and res.settings["centering"] is True
    assert res.filtered.shape == curves.sessions.shape
    with pytest.raises(ValueError, match="n_basis must be an odd int"):
        filter_sessions(curves, n_basis=10)
    with pytest.raises(ValueError, match="n_components must be an int >= 0"):
        run_gait(curves=curves, n_components=-1)
    one = _curves(curves.sessions[:, :1], curves.truth_markers)
    with pytest.raises(ValueError, match="at least 2 sessions"):
        run_gait(curves=one)


def test_removing_the_dominant_mode_leaves_truth_plus_the_small_mode(structured):
    curves, big_part = structured
    out = filter_sessions(curves, n_components=1, n_basis=11, keep="minor")
    small_part = curves.sessions - curves.truth_markers[:, None] - big_part
    np.testing.assert_allclose(out, curves.truth_markers[:, None] + small_part, atol=1e-8)


def test_sweep_rows_agree_with_single_runs(structured):
    from mocapfda.experiments.gait import sweep

    curves, _ = structured
    rows = sweep(curves, n_components=(1,), centering=(True,), keep=("dominant", "minor"), n_basis=11)
    assert [(r["n_components"], r["centering"], r["keep"]) for r in rows] == [
        (1, True, "dominant"),
        (1, True, "minor"),
    ]
    for r in rows:
        single = run_gait(curves=curves, n_components=1, n_basis=11, keep=r["keep"])
        assert r["mean_reduction_pct"] == pytest.approx(single.mean_reduction_pct, rel=1e-12)
        assert r["truth_rmse_after_deg"] == pytest.approx(np.mean([x.truth_rmse_after_deg for x in single.rows]))
    # keeping the big mode leaves its variance; removing it leaves the small one's
    assert rows[0]["mean_reduction_pct"] < 10 < 90 < rows[1]["mean_reduction_pct"]
