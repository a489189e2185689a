"""FPCAFilter as a scikit-learn / scikit-fda estimator, its ``keep`` readings and its default basis.

scikit-learn's own checks (``sklearn.utils.estimator_checks``) run one by one:
the ones that apply to an estimator of FData pass; the ones that feed numpy
arrays cannot apply (the filter refuses arrays with a TypeError naming
FDataGrid), and each is listed below with the reason and, where the check's
intent carries over, the FData test that covers it.
"""

from __future__ import annotations

import functools
import pickle
import warnings
from pathlib import Path

import numpy as np
import pytest
from skfda import FDataBasis, FDataGrid
from skfda.preprocessing.dim_reduction import FPCA
from skfda.representation.basis import BSplineBasis, FourierBasis
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.model_selection import GridSearchCV, KFold
from sklearn.pipeline import Pipeline
from sklearn.utils.validation import check_is_fitted

from mocapfda.filter import FPCAFilter, PeriodicMisfitWarning

estimator_checks = pytest.importorskip("sklearn.utils.estimator_checks")

# --------------------------------------------------------------------------- sklearn's checks

APPLICABLE_CHECKS = (
    "check_estimator_cloneable",
    "check_estimator_tags_renamed",
    "check_valid_tag_types",
    "check_estimator_repr",
    "check_no_attributes_set_in_init",
    "check_estimators_unfitted",
    "check_do_not_raise_errors_in_init_or_set_params",
    "check_mixin_order",
    "check_transformers_unfitted",
    "check_transformer_n_iter",
    "check_parameters_default_constructible",
    "check_get_params_invariance",
    "check_set_params",
)

_ARRAYS = "feeds numpy arrays; the filter takes FDataGrid/FDataBasis and refuses arrays with a TypeError"
NOT_APPLICABLE_CHECKS = {
    "check_fit_score_takes_y": _ARRAYS + " (fit takes y=None: test_fit_returns_self_and_ignores_y)",
    "check_estimators_overwrite_params": _ARRAYS + " (test_fit_leaves_parameters_alone)",
    "check_dont_overwrite_parameters": _ARRAYS + " (test_fit_leaves_parameters_alone)",
    "check_estimators_fit_returns_self": _ARRAYS + " (test_fit_returns_self_and_ignores_y)",
    "check_readonly_memmap_input": _ARRAYS + " (memmaps of raw arrays)",
    "check_n_features_in_after_fitting": _ARRAYS + "; curves have no n_features_in_ (grid_points_ / basis_ instead)",
    "check_n_features_in": _ARRAYS + "; curves have no n_features_in_",
    "check_positive_only_tag_during_fit": _ARRAYS,
    "check_estimators_dtypes": _ARRAYS + " (float32 FData: test_float32_is_kept)",
    "check_transformer_preserve_dtypes": _ARRAYS + " (test_float32_is_kept)",
    "check_complex_data": _ARRAYS,
    "check_dtype_object": _ARRAYS,
    "check_estimators_empty_data_messages": _ARRAYS + " (fewer than 2 curves: test_bad_data in test_filter.py)",
    "check_pipeline_consistency": _ARRAYS + " (test_pipeline_with_scikit_fda_fpca)",
    "check_estimators_nan_inf": _ARRAYS + " (NaN curves: test_bad_data in test_filter.py)",
    "check_estimator_sparse_tag": "sparse matrices are not curves",
    "check_estimator_sparse_array": "sparse matrices are not curves",
    "check_estimator_sparse_matrix": "sparse matrices are not curves",
    "check_estimators_pickle": _ARRAYS + " (test_pickle_round_trip)",
    "check_array_api_input": "array-API arrays are not curves (and it needs SCIPY_ARRAY_API)",
    "check_f_contiguous_array_estimator": _ARRAYS,
    "check_transformer_data_not_an_array": _ARRAYS + " (a list-like that is not an array)",
    "check_transformer_general": _ARRAYS
    + " (fit_transform = fit then transform: test_fit_transform_is_fit_then_transform)",
    "check_methods_sample_order_invariance": _ARRAYS + " (test_sample_order_and_subset_invariance)",
    "check_methods_subset_invariance": _ARRAYS + " (test_sample_order_and_subset_invariance)",
    "check_fit2d_1sample": _ARRAYS + " (one curve is refused: test_bad_data in test_filter.py)",
    "check_fit2d_1feature": _ARRAYS,
    "check_dict_unchanged": _ARRAYS + " (test_sample_order_and_subset_invariance calls transform twice)",
    "check_fit_idempotent": _ARRAYS + " (test_fit_is_idempotent)",
    "check_fit_check_is_fitted": _ARRAYS + " (test_check_is_fitted)",
    "check_fit1d": _ARRAYS,
    "check_fit2d_predict1d": _ARRAYS,
}


def _sklearn_checks() -> dict[str, list]:
    generator = getattr(estimator_checks, "estimator_checks_generator", None)
    if generator is None:  # scikit-learn < 1.6
        pytest.skip("sklearn.utils.estimator_checks.estimator_checks_generator needs scikit-learn >= 1.6")
    found: dict[str, list] = {}
    for estimator, check in generator(FPCAFilter(), legacy=True, mark=None):
        func = check.func if isinstance(check, functools.partial) else check
        found.setdefault(func.__name__, []).append((estimator, check))
    return found


@pytest.mark.parametrize("name", APPLICABLE_CHECKS)
def test_applicable_sklearn_checks_pass(name: str) -> None:
    checks = _sklearn_checks()
    assert name in checks, f"scikit-learn no longer yields {name}; update APPLICABLE_CHECKS"
    for estimator, check in checks[name]:
        check(estimator)


def test_every_sklearn_check_is_classified() -> None:
    # a check added by a newer scikit-learn shows up here, to be sorted into one list
    names = set(_sklearn_checks())
    assert not set(APPLICABLE_CHECKS) & set(NOT_APPLICABLE_CHECKS)
    assert names <= set(APPLICABLE_CHECKS) | set(NOT_APPLICABLE_CHECKS), (
        names - set(APPLICABLE_CHECKS) - set(NOT_APPLICABLE_CHECKS)
    )


def test_array_input_is_refused_with_a_way_out() -> None:
    with pytest.raises(TypeError, match=r"FDataGrid or FDataBasis, got ndarray; wrap arrays"):
        FPCAFilter().fit(np.zeros((5, 10)))


# --------------------------------------------------------------------------- data


def sessions(seed: int = 0, n: int = 12, m: int = 51) -> tuple[FDataGrid, np.ndarray]:
    """Observed curves and their truth: mean + one true mode + smaller 'placement' modes + noise."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, m)
    truth = 30 * np.sin(2 * np.pi * t) + 8 * rng.normal(size=(n, 1)) * np.sqrt(2) * np.cos(2 * np.pi * t)
    placement = 0.8 * (
        rng.normal(size=(n, 1)) * np.sin(6 * np.pi * t) + rng.normal(size=(n, 1)) * np.cos(8 * np.pi * t)
    )
    observed = truth + placement + 0.01 * rng.normal(size=(n, m))
    return FDataGrid(observed, grid_points=t, domain_range=(0, 1)), truth


# --------------------------------------------------------------------------- the sklearn contract on FData


def test_check_is_fitted() -> None:
    X, _ = sessions()
    with pytest.raises(NotFittedError):
        check_is_fitted(FPCAFilter())
    with pytest.raises(NotFittedError, match="not fitted yet; call fit"):
        FPCAFilter().project(X)
    with pytest.raises(NotFittedError):
        FPCAFilter().reconstruct(np.zeros((1, 1)))
    check_is_fitted(FPCAFilter().fit(X))  # does not raise


def test_no_inverse_transform_and_no_set_output() -> None:
    # transform returns curves, so nothing may be called inverse_transform and take scores;
    # output is FData, not a table, so set_output is not offered
    filt = FPCAFilter().fit(sessions()[0])
    assert not hasattr(filt, "inverse_transform")
    assert not hasattr(filt, "set_output")


def test_fit_returns_self_and_ignores_y() -> None:
    X, truth = sessions()
    filt = FPCAFilter(n_components=2)
    assert filt.fit(X) is filt
    np.testing.assert_array_equal(
        FPCAFilter(n_components=2).fit(X, truth).transform(X).data_matrix, filt.transform(X).data_matrix
    )


def test_fit_leaves_parameters_alone() -> None:
    basis = BSplineBasis(domain_range=(0, 1), n_basis=12)
    filt = FPCAFilter(n_components=0.9, centering=False, keep="minor", basis=basis, smoothing=1e-6, lfd=2)
    before = filt.get_params()
    filt.fit(sessions()[0])
    after = filt.get_params()
    assert after.keys() == before.keys()
    assert all(after[k] is before[k] or after[k] == before[k] for k in before)
    assert filt.n_components == 0.9 and isinstance(filt.n_components_, int)


def test_fit_is_idempotent() -> None:
    X, _ = sessions(1)
    other, _ = sessions(2)
    filt = FPCAFilter(n_components=2)
    first = filt.fit(X).transform(X).data_matrix
    filt.fit(other)
    np.testing.assert_array_equal(filt.fit(X).transform(X).data_matrix, first)


def test_fit_transform_is_fit_then_transform() -> None:
    X, _ = sessions(3)
    np.testing.assert_allclose(
        FPCAFilter(2).fit_transform(X).data_matrix, FPCAFilter(2).fit(X).transform(X).data_matrix, rtol=0, atol=1e-12
    )


def test_sample_order_and_subset_invariance() -> None:
    X, _ = sessions(4)
    filt = FPCAFilter(n_components=2).fit(X)
    full = filt.transform(X).data_matrix
    order = np.random.default_rng(0).permutation(X.n_samples)
    np.testing.assert_allclose(filt.transform(X[order]).data_matrix, full[order], rtol=0, atol=1e-12)
    np.testing.assert_allclose(filt.transform(X[3:7]).data_matrix, full[3:7], rtol=0, atol=1e-12)
    np.testing.assert_allclose(filt.project(X[3:7]), filt.project(X)[3:7], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(filt.transform(X).data_matrix, full)  # transform changed nothing in the filter


def test_clone_and_pickle_round_trip() -> None:
    X, _ = sessions(5)
    filt = FPCAFilter(n_components=2, keep="minor", basis=FourierBasis((0, 1), n_basis=15)).fit(X)
    twin = clone(filt)
    assert twin.get_params() == filt.get_params() and not hasattr(twin, "pca_")
    copy = pickle.loads(pickle.dumps(filt))
    np.testing.assert_array_equal(copy.transform(X).data_matrix, filt.transform(X).data_matrix)
    np.testing.assert_array_equal(copy.project(X), filt.project(X))


def test_pipeline_with_scikit_fda_fpca() -> None:
    X, _ = sessions(6)
    pipe = Pipeline([("filter", FPCAFilter(n_components=3)), ("fpca", FPCA(n_components=2))]).fit(X)
    by_hand = FPCA(n_components=2).fit(FPCAFilter(n_components=3).fit_transform(X))
    np.testing.assert_allclose(
        pipe.transform(X), by_hand.transform(FPCAFilter(n_components=3).fit(X).transform(X)), rtol=0, atol=1e-9
    )
    # the filtered curves keep the mean and 3 modes (plus the small fit residual), so
    # scikit-fda's FPCA on them finds almost all their variance in 3 components
    assert FPCA(n_components=3).fit(pipe[0].transform(X)).explained_variance_ratio_.sum() > 0.999


def test_grid_search_over_n_components_finds_the_true_mode_count() -> None:
    # scorer: minus the RMSE of the filtered held-out curves to their truth (passed as y);
    # the truth has one mode, the rest is placement error, so L = 1 should win
    X, truth = sessions(7, n=30)

    def minus_rmse_to_truth(estimator: FPCAFilter, X_test: FDataGrid, y_test: np.ndarray) -> float:
        filtered = estimator.transform(X_test).data_matrix[..., 0]
        return -float(np.sqrt(np.mean((filtered - y_test) ** 2)))

    search = GridSearchCV(
        FPCAFilter(), {"n_components": [0, 1, 2, 3, 4]}, scoring=minus_rmse_to_truth, cv=KFold(5)
    ).fit(X, truth)
    assert search.best_params_ == {"n_components": 1}
    scores = search.cv_results_["mean_test_score"]
    assert scores[1] > scores[0] and scores[1] > scores[3]


@pytest.mark.parametrize("kind", ["grid", "basis"])
def test_float32_is_kept(kind: str) -> None:
    X, _ = sessions(8)
    if kind == "basis":
        X = X.to_basis(BSplineBasis(domain_range=(0, 1), n_basis=15))
        X32 = X.copy(coefficients=X.coefficients.astype(np.float32))
        values = lambda fd: fd.coefficients  # noqa: E731
    else:
        X32 = X.copy(data_matrix=X.data_matrix.astype(np.float32))
        values = lambda fd: fd.data_matrix  # noqa: E731
    out = FPCAFilter(n_components=2).fit(X32).transform(X32)
    assert values(out).dtype == np.float32
    ref = FPCAFilter(n_components=2).fit(X).transform(X)
    assert values(ref).dtype == np.float64
    np.testing.assert_allclose(values(out), values(ref), rtol=1e-5, atol=1e-4)


def test_variance_proportion_is_sklearn_pca_rule() -> None:
    X, _ = sessions(9)
    full = FPCAFilter(n_components=X.n_samples - 1).fit(X)
    cumulative = np.cumsum(full.explained_variance_ratio_)
    for proportion in (0.5, 0.9, 0.99, 0.999):
        expected = int(np.flatnonzero(cumulative >= proportion)[0]) + 1
        assert FPCAFilter(n_components=proportion).fit(X).n_components_ == expected


# --------------------------------------------------------------------------- keep="dominant" | "minor"


def test_keep_minor_removes_the_dominant_modes() -> None:
    X, _ = sessions(10)
    dom = FPCAFilter(n_components=1, keep_residual=False).fit(X)
    minor = FPCAFilter(n_components=1, keep="minor").fit(X)
    # the formula experiments/gait.py used before the option existed: x - (filtered - its mean over sessions)
    kept = dom.transform(X).data_matrix
    np.testing.assert_allclose(
        minor.transform(X).data_matrix, X.data_matrix - (kept - kept.mean(axis=0)), rtol=0, atol=1e-10
    )
    # on the training curves: mean + every other mode (the minor modes), plus the fit residual
    everything = FPCAFilter(n_components=dom.n_available_, keep_residual=False).fit(X).transform(X).data_matrix
    np.testing.assert_allclose(
        FPCAFilter(n_components=1, keep="minor", keep_residual=False).fit(X).transform(X).data_matrix,
        everything - (kept - dom.mean_(X.grid_points[0])),
        rtol=0,
        atol=1e-10,
    )
    # the same modes are learned either way; keep only changes which part is returned
    np.testing.assert_allclose(minor.scores_, dom.scores_, atol=1e-12)
    # removing no mode changes nothing; removing the dominant mode pulls sessions together here
    np.testing.assert_allclose(
        FPCAFilter(n_components=0, keep="minor").fit(X).transform(X).data_matrix, X.data_matrix, atol=1e-10
    )
    spread = lambda a: float(a.var(axis=0).mean())  # noqa: E731
    assert spread(minor.transform(X).data_matrix) < 0.1 * spread(X.data_matrix)


def test_keep_minor_on_basis_input_and_uncentred() -> None:
    rng = np.random.default_rng(11)
    Xb = FDataBasis(BSplineBasis(domain_range=(0, 1), n_basis=8), rng.normal(size=(9, 8)))
    for centering in (True, False):
        dom = FPCAFilter(n_components=2, centering=centering).fit(Xb)
        minor = FPCAFilter(n_components=2, centering=centering, keep="minor").fit(Xb)
        np.testing.assert_allclose(
            minor.transform(Xb).coefficients + dom.transform(Xb).coefficients - dom.mean_.coefficients,
            Xb.coefficients,
            atol=1e-10,
        )


# --------------------------------------------------------------------------- the default basis


def stance_like(n: int = 8, m: int = 101, seed: int = 12) -> FDataGrid:
    """Smooth non-periodic knee-flexion-like curves, about 6 deg at 0 % and 43 deg at 100 %."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, m)
    amp, shift = 1 + 0.1 * rng.normal(size=(2, n, 1))
    curves = (
        6
        + 37 * t**2
        + 12 * amp * np.exp(-(((t - 0.15 * shift) / 0.1) ** 2))
        - 12 * np.exp(-((0.15 / 0.1) ** 2)) * (1 - t)
    )
    return FDataGrid(curves, grid_points=100 * t, domain_range=(0, 100))


def test_default_basis_fits_non_periodic_curves_within_a_tenth_of_a_degree() -> None:
    X = stance_like()
    assert X.data_matrix[:, 0, 0].mean() == pytest.approx(6, abs=1) and X.data_matrix[:, -1, 0].mean() == pytest.approx(
        43, abs=1
    )
    filt = FPCAFilter(n_components=X.n_samples - 1, keep_residual=False).fit(X)
    assert isinstance(filt.basis_, BSplineBasis)
    misfit = np.abs(filt.transform(X).data_matrix - X.data_matrix)
    assert misfit.max() < 0.1, misfit.max()
    assert misfit[:, [0, -1]].max() < 0.1  # ends included
    # not vacuous: the old default (Fourier, 51 functions) misses the ends by degrees, and says so
    fourier = FPCAFilter(n_components=X.n_samples - 1, keep_residual=False, basis=FourierBasis((0, 100), n_basis=51))
    with pytest.warns(PeriodicMisfitWarning, match=r"end at another value.*misses them near the ends by"):
        fourier.fit(X)
    assert np.abs(fourier.transform(X).data_matrix - X.data_matrix)[:, [0, -1]].max() > 5


def test_fourier_on_periodic_or_noisy_curves_does_not_warn() -> None:
    rng = np.random.default_rng(4)
    t = np.linspace(0, 100, 101)
    fourier = FourierBasis((0, 100), n_basis=21)
    cycles = 30 * np.sin(2 * np.pi * t / 100 + rng.normal(0, 0.2, size=(8, 1))) + rng.normal(0, 0.3, size=(8, 101))
    noise = rng.normal(size=(8, 101))  # the ends differ, but no more than the inside: nothing systematic
    with warnings.catch_warnings():
        warnings.simplefilter("error", PeriodicMisfitWarning)
        for y in (cycles, noise):
            FPCAFilter(basis=fourier).fit(FDataGrid(y, grid_points=t))


REAL = Path(__file__).parent / "data" / "real" / "treadmill_events.c3d"


def real_right_knee_flexion(phase: str) -> FDataGrid:
    """Plug-in-Gait RKneeAngles flexion of the real treadmill walk, cut at its own C3D events, 101 points."""
    ezc3d = pytest.importorskip("ezc3d")
    c3d = ezc3d.c3d(str(REAL))
    params = c3d["parameters"]
    labels = np.array(params["EVENT"]["LABELS"]["value"])
    sides = np.array(params["EVENT"]["CONTEXTS"]["value"])
    times = np.asarray(params["EVENT"]["TIMES"]["value"])[1]
    rate = float(params["POINT"]["RATE"]["value"][0])
    first = int(c3d["header"]["points"]["first_frame"])
    knee = c3d["data"]["points"][0, params["POINT"]["LABELS"]["value"].index("RKneeAngles")]
    strikes = np.sort(times[(labels == "Foot Strike") & (sides == "Right")])
    offs = np.sort(times[(labels == "Foot Off") & (sides == "Right")])
    if phase == "stance":
        spans = [(a, offs[offs > a][0]) for a in strikes if (offs > a).any()]
    else:
        spans = list(zip(strikes[:-1], strikes[1:]))
    frames = np.arange(knee.size)
    curves = [np.interp(np.linspace(a * rate - first, b * rate - first, 101), frames, knee) for a, b in spans]
    return FDataGrid(np.array(curves), grid_points=np.linspace(0, 100, 101), domain_range=(0, 100))


@pytest.mark.parametrize("phase", ["stance", "stride"])
def test_default_basis_fits_real_knee_curves(phase: str) -> None:
    # real stance phases run from ~14 deg to ~53 deg: not periodic
    X = real_right_knee_flexion(phase)
    assert X.n_samples >= 8
    filt = FPCAFilter(n_components=X.n_samples - 1, keep_residual=False).fit(X)
    assert np.abs(filt.transform(X).data_matrix - X.data_matrix).max() < 0.1
    fourier = FPCAFilter(n_components=X.n_samples - 1, keep_residual=False, basis=FourierBasis((0, 100), n_basis=51))
    if phase == "stance":
        with pytest.warns(PeriodicMisfitWarning):
            fourier.fit(X)
        assert np.abs(fourier.transform(X).data_matrix - X.data_matrix).max() > 5
    else:  # whole strides of the real walk start and end near the same angle: a Fourier basis is fine
        with warnings.catch_warnings():
            warnings.simplefilter("error", PeriodicMisfitWarning)
            fourier.fit(X)


def test_docstring_examples_run() -> None:
    import doctest

    import mocapfda.filter

    result = doctest.testmod(mocapfda.filter, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 10 and result.failed == 0
