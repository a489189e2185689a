"""The one-pass smooth_basis / pca_fd against a plain reference path computed here.

The reference is the textbook computation the fast path replaced: the basis
matrix, the normal equations solved for all curves at once, explicit
residuals, explicitly centred coefficients, the eigenproblem written out.
Blocks, threads and the banded B-spline products must change nothing beyond
rounding (1e-12); SSE and GCV come from the expanded square, whose relative
error is a few ``eps ||y||^2 / SSE`` (at most ``eps / _CANCEL``), as before.
"""

import numpy as np
import pytest
import scipy.linalg
from skfda.representation.basis import BSplineBasis, FourierBasis

from mocapfda.rfda import _pca, _smooth, basis_matrix, coefs_to_r, eval_penalty, fdpar, inprod, pca_fd, smooth_basis

T = np.linspace(0.0, 1.0, 101)


def _curves(n, seed=0, level=60.0):
    """Joint-angle-like cycles: a large mean level, smooth modes, noise (R layout)."""
    rng = np.random.default_rng(seed)
    modes = np.stack([np.sin(2 * np.pi * T), np.cos(4 * np.pi * T), T**2])
    return (
        level
        + 20 * np.sin(2 * np.pi * T)[:, None]
        + modes.T @ rng.normal(0, 3, (3, n))
        + rng.normal(0, 0.5, (T.size, n))
    )


def _reference_smooth(y, basis, lam, lfd, w=None):
    phi = basis_matrix(basis, T)
    wmat = np.eye(T.size) if w is None else (np.diag(w) if w.ndim == 1 else w)
    bmat = phi.T @ wmat @ phi + (lam * eval_penalty(basis, lfd) if lam > 0 else 0.0)
    y2cmap = np.linalg.solve(bmat, phi.T @ wmat)
    coef = y2cmap @ y
    sse = ((y - phi @ coef) ** 2).sum(axis=0)
    df = np.trace(y2cmap @ phi)
    return coef, sse, df, y2cmap


def _reference_pca(coef, basis, nharm, centred=True):
    c = coef.T  # (N, K)
    mean = c.mean(axis=0)
    cc = c - mean if centred else c
    gram = inprod(basis, basis)
    m = scipy.linalg.cholesky((gram + gram.T) / 2, lower=False)
    minv = np.linalg.inv(m)
    vmat = minv.T @ gram @ (cc.T @ cc / c.shape[0]) @ gram @ minv
    vals, vecs = np.linalg.eigh((vmat + vmat.T) / 2)
    vals, vecs = vals[::-1], vecs[:, ::-1][:, :nharm]
    vecs = vecs * np.where(vecs.sum(axis=0) < 0, -1.0, 1.0)
    harm = minv @ vecs  # (K, nharm)
    scores = cc @ gram @ harm
    return vals, harm, scores, mean


def _close(actual, expected, tol=1e-12):
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(np.asarray(actual) - expected)) <= tol * scale, np.max(np.abs(actual - expected)) / scale


CASES = [
    (FourierBasis((0, 1), 21), 1e-8),
    (BSplineBasis((0, 1), 30), 1e-4),
    (BSplineBasis((0, 1), 12), 0.0),
]


@pytest.mark.parametrize("basis, lam", CASES)
@pytest.mark.parametrize("threads", ["1", "2"])
def test_blocked_threaded_pass_matches_the_reference(basis, lam, threads, monkeypatch):
    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", threads)
    monkeypatch.setattr(_smooth, "_BLOCK", 256)  # many blocks (and an uneven last one) on small data
    monkeypatch.setattr(_pca, "_ROWS", 300)
    y = _curves(5 * 256 + 37, seed=1)
    par = fdpar(basis, lambda_=lam)
    fit = smooth_basis(T, y, par)
    coef, sse, df, y2cmap = _reference_smooth(y, basis, lam, par.lfd)
    _close(coefs_to_r(fit.fd), coef)
    _close(fit.y2cmap, y2cmap)
    assert fit.df == pytest.approx(df, rel=1e-12)
    n = T.size
    # the expanded square's own bound, curve by curve: tens of eps ||y||^2 / SSE
    bound = 50 * np.finfo(float).eps * (y**2).sum(axis=0) / sse
    assert np.all(np.abs(fit.gcv / (sse / n / ((n - df) / n) ** 2) - 1) <= bound)
    assert bound.max() < 1e-9 and fit.sse == pytest.approx(sse.sum(), rel=bound.max())
    for centred in (True, False):
        pca = pca_fd(fit.fd, nharm=4, centerfns=centred)
        vals, harm, scores, mean = _reference_pca(coef, basis, 4, centred)
        _close(pca.values[:4], vals[:4])
        _close(coefs_to_r(pca.harmonics), harm, 1e-10)  # eigenvectors: conditioned by the eigen-gaps
        _close(pca.scores, scores, 1e-10)
        _close(coefs_to_r(pca.meanfd)[:, 0], mean)


def test_banded_products_equal_the_dense_matmul(monkeypatch):
    basis = BSplineBasis((0, 1), 30)
    y = _curves(700, seed=2)
    w = np.random.default_rng(3).uniform(0.5, 2.0, T.size)
    system = _smooth._SmoothSystem(T, fdpar(basis, lambda_=1e-4), None, "exact")
    product = system.left("phi")
    assert product.banded  # cubic B-splines: 4 functions per point
    _close(product(y), system.phi.T @ y, 1e-14)
    assert not _smooth._LeftProduct(basis_matrix(FourierBasis((0, 1), 21), T).T).banded
    banded = smooth_basis(T, y, fdpar(basis, lambda_=1e-4), wtvec=w)
    monkeypatch.setattr(_smooth, "_BAND_PAYS", 0.0)
    dense = smooth_basis(T, y, fdpar(basis, lambda_=1e-4), wtvec=w)
    _close(banded.fd.coefficients, dense.fd.coefficients, 1e-13)
    np.testing.assert_allclose(banded.gcv, dense.gcv, rtol=1e-10)  # the expanded square: see above


def test_shifted_one_pass_moments_do_not_cancel():
    """A mean 1e6 times the spread: C'C/N - mm' would lose every digit; the shifted pass keeps them."""
    rng = np.random.default_rng(4)
    coef = 1e3 + rng.normal(0, 1e-3, (9000, 7))
    mean, second = _pca._moments(coef, True)
    centred = coef - coef.mean(axis=0)
    _close(second, centred.T @ centred / coef.shape[0], 1e-12)
    _close(mean, coef.mean(axis=0), 1e-14)
    naive = coef.T @ coef / coef.shape[0] - np.outer(coef.mean(axis=0), coef.mean(axis=0))
    assert np.max(np.abs(naive - second)) > 1e-3 * np.max(np.abs(second))  # the cancellation is real here


def test_remembered_matrices_are_fresh_copies_and_equal_recomputed_ones():
    from mocapfda.rfda import _memo
    from mocapfda.rfda._integrals import gram, penalty

    basis = BSplineBasis((0, 1), 9)
    first = _memo.penalty_memo(basis, 2, "exact")
    first[:] = 0.0  # the caller's copy
    again = _memo.penalty_memo(BSplineBasis((0, 1), 9), 2, "exact")
    np.testing.assert_array_equal(again, penalty(basis, 2))
    np.testing.assert_array_equal(
        _memo.gram_memo(basis, FourierBasis((0, 1), 5), "exact"), gram(basis, FourierBasis((0, 1), 5))
    )
    # another operator, another basis: other matrices
    assert not np.array_equal(_memo.penalty_memo(basis, 1, "exact"), again)
    assert _memo.penalty_memo(BSplineBasis((0, 1), 10), 2, "exact").shape == (10, 10)


@pytest.mark.parametrize("threads", ["1", "2"])
@pytest.mark.parametrize("centred", [True, False])
def test_blocked_scores_of_several_variables_match_the_plain_product(threads, centred, monkeypatch):
    """Scores in blocks on the pool (an uneven last block) equal (C_v - m_v) J h_v per variable."""
    from mocapfda.rfda import fd_from_r

    monkeypatch.setenv("MOCAPFDA_NUM_THREADS", threads)
    monkeypatch.setattr(_pca, "_ROWS", 300)
    basis = BSplineBasis((0, 1), 12)
    coef = np.stack([_curves(1337, seed=5)[::9][:12], _curves(1337, seed=6)[::9][:12]], axis=2)  # (12, N, 2)
    pca = pca_fd(fd_from_r(basis, coef), nharm=3, centerfns=centred)
    gram = inprod(basis, basis)
    harm = coefs_to_r(pca.harmonics)  # (12, 3, 2)
    for v in range(2):
        c = coef[:, :, v].T
        cc = c - c.mean(axis=0) if centred else c
        _close(pca.scores[:, :, v], cc @ gram @ harm[:, :, v], 1e-12)


def test_blas_single_threaded_nests_and_restores_the_thread_counts():
    from threadpoolctl import threadpool_info

    from mocapfda._parallel import blas_single_threaded

    def counts():
        return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]

    before = counts()
    with blas_single_threaded():
        assert set(counts()) == {1}
        with blas_single_threaded():
            assert set(counts()) == {1}
        assert set(counts()) == {1}  # the inner block restores what it found: one thread
        with blas_single_threaded(active=False):
            assert set(counts()) == {1}
    assert counts() == before


@pytest.mark.parametrize("basis, lam", CASES[:2])
def test_coefficients_laid_out_k_by_curves_give_the_same_pca_as_row_major(basis, lam, monkeypatch):
    """smooth_basis writes its coefficients K x curves (Fortran order); pca_fd reads either layout alike."""
    from skfda.representation.basis import FDataBasis

    monkeypatch.setattr(_smooth, "_BLOCK", 256)
    monkeypatch.setattr(_pca, "_ROWS", 300)
    fit = smooth_basis(T, _curves(3 * 256 + 11, seed=7), fdpar(basis, lambda_=lam))
    coefs = fit.fd.coefficients
    assert coefs.flags.f_contiguous and not coefs.flags.c_contiguous
    rows = FDataBasis(basis, np.ascontiguousarray(coefs))
    for centred in (True, False):
        a, b = pca_fd(fit.fd, nharm=3, centerfns=centred), pca_fd(rows, nharm=3, centerfns=centred)
        _close(a.values, b.values, 1e-13)
        _close(a.scores, b.scores, 1e-12)
        _close(a.harmonics.coefficients, b.harmonics.coefficients, 1e-11)


# --- the compiled kernels (mocapfda/rfda/_kernels.c) against the numpy paths ---------------------------------

from mocapfda.rfda import _compiled  # noqa: E402

needs_kernels = pytest.mark.skipif(
    _compiled._built is None, reason="mocapfda was installed without its C kernels (no C compiler at install time)"
)


def _both(monkeypatch, run):
    """``run()`` with the numpy paths, then with the compiled kernels."""
    monkeypatch.setenv("MOCAPFDA_KERNEL", "numpy")
    plain = run()
    monkeypatch.setenv("MOCAPFDA_KERNEL", "c")
    assert _compiled.kernel_name() == "c"
    return plain, run()


@needs_kernels
@pytest.mark.parametrize("basis, lam", CASES)
@pytest.mark.parametrize("n_curves", [1, 7, 8, 9, 16, 127, 128, 129, 1000])
def test_compiled_smoothing_and_pca_equal_the_numpy_paths(basis, lam, n_curves, monkeypatch):
    """Every tail the kernels handle (a partial tile of 8, a partial chunk of 128) gives numpy's numbers."""
    monkeypatch.setattr(_smooth, "_BLOCK", 256)  # several blocks, an uneven last one
    monkeypatch.setattr(_pca, "_ROWS", 300)
    y = _curves(n_curves, seed=11)

    def run():
        fit = smooth_basis(T, y, fdpar(basis, lambda_=lam))
        pca = pca_fd(fit.fd, nharm=min(3, basis.n_basis), centerfns=True) if n_curves > 1 else None
        return fit, pca

    (fit0, pca0), (fit1, pca1) = _both(monkeypatch, run)
    assert fit1.fd.coefficients.flags.f_contiguous or n_curves == 1
    _close(fit1.fd.coefficients, fit0.fd.coefficients, 1e-13)
    coef, sse, _, _ = _reference_smooth(y, basis, lam, fdpar(basis, lambda_=lam).lfd)
    bound = 50 * np.finfo(float).eps * (y**2).sum(axis=0) / sse  # the expanded square's own bound
    assert np.all(np.abs(fit1.gcv / fit0.gcv - 1) <= 2 * bound)
    if pca0 is not None:
        _close(pca1.values, pca0.values, 1e-12)
        _close(pca1.scores, pca0.scores, 1e-12)
        _close(pca1.meanfd.coefficients, pca0.meanfd.coefficients, 1e-13)


@needs_kernels
def test_compiled_moments_keep_the_shift_against_cancellation():
    """The kernel shifts in cache: a mean 1e6 times the spread keeps its digits, as the numpy path does."""
    rng = np.random.default_rng(4)
    coef = np.asfortranarray(1e3 + rng.normal(0, 1e-3, (9000, 7)))  # smooth_basis's layout
    mean, second = _pca._moments(coef, True)
    centred = coef - coef.mean(axis=0)
    _close(second, centred.T @ centred / coef.shape[0], 1e-12)
    _close(mean, coef.mean(axis=0), 1e-14)
    mean_u, second_u = _pca._moments(coef, False)
    _close(second_u, coef.T @ coef / coef.shape[0], 1e-14)


@needs_kernels
@pytest.mark.parametrize("centred", [True, False])
def test_compiled_scores_of_several_variables_equal_the_numpy_path(centred, monkeypatch):
    from skfda.representation.basis import FDataBasis, VectorValuedBasis

    basis = BSplineBasis((0, 1), 12)
    rng = np.random.default_rng(12)
    coefs = np.asfortranarray(rng.normal(size=(1001, 24)) + 5.0)  # two variables, curves with unit stride
    fd = FDataBasis(VectorValuedBasis([basis, basis]), coefs)
    plain, fast = _both(monkeypatch, lambda: pca_fd(fd, nharm=3, centerfns=centred))
    _close(fast.values, plain.values, 1e-12)
    _close(fast.scores, plain.scores, 1e-12)


@needs_kernels
def test_layouts_the_kernels_do_not_read_take_the_numpy_path_with_the_same_result(monkeypatch):
    """Reversed rows, strided columns, Fortran order: no kernel call, and numpy's numbers."""
    basis = FourierBasis((0, 1), 21)
    big = _curves(600, seed=13)
    calls = []
    real = _compiled._built.smooth_pass
    monkeypatch.setattr(_compiled._built, "smooth_pass", lambda *a, **k: (calls.append(1), real(*a, **k))[1])
    for y in (np.asfortranarray(big), big[:, ::2], big[::-1][::-1][:, 5:]):
        monkeypatch.setenv("MOCAPFDA_KERNEL", "numpy")
        plain = smooth_basis(T, y, fdpar(basis, lambda_=1e-8))
        monkeypatch.setenv("MOCAPFDA_KERNEL", "c")
        calls.clear()
        fast = smooth_basis(T, y, fdpar(basis, lambda_=1e-8))
        assert bool(calls) == _compiled.unit_stride_columns(y)
        _close(fast.fd.coefficients, plain.fd.coefficients, 1e-13)
    assert calls  # the last one, a column slice of a C-ordered array, is read in place by the kernel


@needs_kernels
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_the_compiled_pass_reports_non_finite_values_as_the_numpy_path_does(bad, monkeypatch):
    y = _curves(300, seed=14)
    y[50, 123] = bad
    for kernel in ("numpy", "c"):
        monkeypatch.setenv("MOCAPFDA_KERNEL", kernel)
        with pytest.raises(ValueError, match="y contains NaN or infinite values"):
            smooth_basis(T, y, fdpar(FourierBasis((0, 1), 21), lambda_=1e-8))


@needs_kernels
def test_the_kernels_refuse_arrays_they_cannot_read():
    k = _compiled._built
    y, cmapt, m2 = np.ones((5, 4)), np.ones((5, 3)), np.eye(3)
    coefs, yy, quad = np.empty((3, 4)), np.empty(4), np.empty(4)
    with pytest.raises(ValueError, match="y must be a 2-D float64 array with unit stride"):
        k.smooth_pass(y.astype(np.float32), cmapt, m2, coefs, yy, quad, 2)
    with pytest.raises(ValueError, match="y must be a 2-D float64 array with unit stride"):
        k.smooth_pass(np.asfortranarray(y), cmapt, m2, coefs, yy, quad, 2)
    with pytest.raises(ValueError, match="shapes must be"):
        k.smooth_pass(y, cmapt, m2, np.empty((3, 5)), yy, quad, 2)
    with pytest.raises(ValueError, match="read-only"):  # an output the kernel would write
        ro = np.empty((3, 4))
        ro.flags.writeable = False
        k.smooth_pass(y, cmapt, m2, ro, yy, quad, 2)
    with pytest.raises(ValueError, match="bw must be between 0 and K - 1 = 2, got 3"):
        k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 3)
    with pytest.raises(TypeError, match="shift, gram and sums together"):
        k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, shift=np.zeros(3))
    with pytest.raises(ValueError, match="shapes must be"):  # moments of the wrong size
        k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, shift=np.zeros(2), gram=np.empty((3, 3)), sums=np.empty(3))
    # folded: 5 points, 3 even rows and 2 odd ones
    mape, mapo = np.ones((3, 2)), np.ones((2, 1))
    comb = np.array([[0.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, -1.0], [1.0, 1.0, 0.0, 0.0]])
    k.smooth_pass(y, mape, m2, coefs, yy, quad, 2, cmapo=mapo, comb=comb)  # accepted as it is
    with pytest.raises(TypeError, match="cmapo and comb together"):
        k.smooth_pass(y, mape, m2, coefs, yy, quad, 2, cmapo=mapo)
    for bad in (2.0, -1.0, 0.5, np.nan):  # an index past its part, negative, not whole, not a number
        wrong = comb.copy()
        wrong[2, 0] = bad
        with pytest.raises(ValueError, match="comb's indices must be whole and name rows"):
            k.smooth_pass(y, mape, m2, coefs, yy, quad, 2, cmapo=mapo, comb=wrong)
    with pytest.raises(TypeError, match="cmapo and comb together"):
        k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, comb=comb)
    with pytest.raises(TypeError, match="shift, gram and sums together"):  # outputs without their shift
        k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, gram=np.empty((3, 3)), sums=np.empty(3))
    # banded: 3 functions on windows of 3 of the 5 points, a diagonal factor
    bmap, blo, lband = np.ones((3, 3)), np.array([0.0, 1.0, 2.0]), np.ones((1, 3))
    k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, bmap=bmap, blo=blo, lband=lband)  # accepted as it is
    np.testing.assert_allclose(coefs, np.stack([y[0:3].sum(0), y[1:4].sum(0), y[2:5].sum(0)]))
    with pytest.raises(TypeError, match="bmap, blo and lband together"):
        k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, bmap=bmap, blo=blo)
    with pytest.raises(TypeError, match="banded .* or folded .*, not both"):
        k.smooth_pass(y, mape, m2, coefs, yy, quad, 2, cmapo=mapo, comb=comb, bmap=bmap, blo=blo, lband=lband)
    for wrong_lo, wrong_l in (
        (np.array([0.0, 1.0, 3.0]), lband),
        (np.array([0.0, 0.5, 2.0]), lband),
        (blo, np.array([[1.0, 0.0, 1.0]])),
    ):  # past the points, not whole, a zero pivot
        with pytest.raises(ValueError, match="blo's starts whole"):
            k.smooth_pass(y, cmapt, m2, coefs, yy, quad, 2, bmap=bmap, blo=wrong_lo, lband=wrong_l)
    with pytest.raises(ValueError, match="shapes must be"):  # the even map must have n - n // 2 rows
        k.smooth_pass(y, np.ones((2, 2)), m2, coefs, yy, quad, 2, cmapo=mapo, comb=comb)
    with pytest.raises(ValueError, match="moments: shapes must be"):
        k.moments(np.ones((3, 10)), np.zeros(2), np.empty((3, 3)), np.empty(3))
    with pytest.raises(ValueError, match="scores: shapes must be"):
        k.scores(np.ones((3, 10)), np.ones((3, 2)), np.zeros(2), np.empty((10, 3)))


def test_kernel_choice_is_checked(monkeypatch):
    monkeypatch.setenv("MOCAPFDA_KERNEL", "fortran")
    with pytest.raises(ValueError, match="MOCAPFDA_KERNEL must be 'c' or 'numpy'"):
        _compiled.kernel_name()
    monkeypatch.setenv("MOCAPFDA_KERNEL", "c")
    monkeypatch.setattr(_compiled, "_built", None)
    with pytest.raises(RuntimeError, match="installed without its C kernels"):
        _compiled.kernels()
    monkeypatch.delenv("MOCAPFDA_KERNEL")
    assert _compiled.kernel_name() == "numpy"  # no kernels built: the numpy paths, silently


@needs_kernels
def test_the_kernels_run_by_default_only_on_cpus_with_avx512(monkeypatch):
    """Elsewhere their 64-byte vectors are emulated and slower than numpy's BLAS path."""
    monkeypatch.delenv("MOCAPFDA_KERNEL", raising=False)
    monkeypatch.setattr(_compiled._built, "avx512", 0)
    assert _compiled.kernel_name() == "numpy"
    monkeypatch.setenv("MOCAPFDA_KERNEL", "c")  # asked for: they run all the same
    assert _compiled.kernel_name() == "c"
    monkeypatch.setattr(_compiled._built, "avx512", 1)
    monkeypatch.delenv("MOCAPFDA_KERNEL")
    assert _compiled.kernel_name() == "c"


@needs_kernels
def test_unaligned_input_takes_the_numpy_path_with_the_same_result(monkeypatch):
    """numpy exports an unaligned float64 array as "=d", which the kernels refuse: they must not be called."""
    raw = bytearray(101 * 203 * 8 + 1)
    y = np.frombuffer(raw, np.float64, offset=1, count=101 * 203).reshape(101, 203)
    y[...] = _curves(203, seed=15)
    assert not y.flags.aligned and not _compiled.unit_stride_columns(y)
    plain, fast = _both(monkeypatch, lambda: smooth_basis(T, y, fdpar(FourierBasis((0, 1), 21), lambda_=1e-8)))
    _close(fast.fd.coefficients, plain.fd.coefficients, 1e-15)


def test_the_kernels_are_built_where_a_c_compiler_is():
    """The extension is optional; a machine with a compiler (CI's) must not lose it without notice."""
    import shutil
    import sysconfig

    compiler = (sysconfig.get_config_var("CC") or "cc").split()[0]
    if shutil.which(compiler) is None:
        pytest.skip(f"no C compiler ({compiler}) here: mocapfda runs its numpy paths")
    assert _compiled._built is not None, (
        f"a C compiler ({compiler}) is here, but mocapfda.rfda._kernels was not built: install with "
        "`pip install -e .` (the tests import the source tree) and read the build log"
    )


# --- the folded product over mirror pairs of points, and the moments taken in the pass ----------------------


def _signed_mirror_map(k, n, seed):
    """A random K x n map with the mirror symmetry (columns reversed = rows permuted and signed), by construction."""
    rng = np.random.default_rng(seed)
    perm, sign = np.arange(k), np.ones(k)
    # rows 0/1 and 2/3 swap (signs +1 and -1), row 4 is its own mirror and odd, the rest even
    perm[[0, 1, 2, 3]] = [1, 0, 3, 2]
    sign[[2, 3, 4]] = -1.0
    a = rng.normal(size=(k, n))
    # impose: a[p(j)] = s_j a[j][::-1]; for p(j) = j this makes a[j] (anti)symmetric
    for j in range(k):
        p = perm[j]
        if p > j:
            a[p] = sign[j] * a[j][::-1]
        elif p == j:
            a[j] = (a[j] + sign[j] * a[j][::-1]) / 2.0
    return a


@pytest.mark.parametrize("n", [2, 3, 6, 7, 101])
def test_mirror_fold_reproduces_the_map_by_its_even_and_odd_parts(n):
    a = _signed_mirror_map(7, n, seed=n)
    fold = _smooth.mirror_fold(a)
    assert fold is not None
    mape, mapo, comb = fold
    h = n // 2
    assert mape.shape[0] == n - h and mapo.shape[0] == h and mape.shape[1] + mapo.shape[1] < 2 * 7
    y = np.random.default_rng(1).normal(size=(n, 9))
    even = np.vstack([y[:h] + y[::-1][:h], y[h : n - h]])
    odd = y[:h] - y[::-1][:h]
    u, v = mape.T @ even, mapo.T @ odd
    u = np.vstack([u, np.zeros((1, 9))])  # weight-0 entries may name row 0 of an empty part
    v = np.vstack([v, np.zeros((1, 9))])
    c = np.stack([r[1] * u[int(r[0])] + r[3] * v[int(r[2])] for r in comb])
    _close(c, a @ y, 1e-14)


def test_mirror_fold_refuses_maps_without_the_symmetry():
    a = _signed_mirror_map(7, 11, seed=0)
    assert _smooth.mirror_fold(a) is not None
    a[5, 2] += 1e-9 * np.abs(a).max()  # far above rounding
    assert _smooth.mirror_fold(a) is None
    assert _smooth.mirror_fold(np.random.default_rng(0).normal(size=(5, 11))) is None
    assert _smooth.mirror_fold(np.zeros((3, 11))) is None
    assert _smooth.mirror_fold(np.ones((3, 1))) is None  # one point has no pairs


@needs_kernels
@pytest.mark.parametrize(
    "basis, lam, mode",
    [
        (FourierBasis((0, 1), 21), 1e-8, "folded"),
        (BSplineBasis((0, 1), 30), 1e-4, "banded"),  # cond(B) 45
        (BSplineBasis((0, 1), 30), 1e-3, "banded"),  # cond(B) 3.7e2, under _BAND_COND
        (BSplineBasis((0, 1), 30), 1e-2, "unbanded"),  # cond(B) 2.9e3: the map (folded where it can be)
        (BSplineBasis((0, 1), 12), 0.0, "folded"),  # long supports: banded would not pay
    ],
)
@pytest.mark.parametrize("points", [101, 100])
def test_the_folded_and_banded_passes_give_the_dense_numbers(basis, lam, mode, points, monkeypatch):
    """Each product the kernel can take gives the dense map's coefficients and SSE to rounding."""
    monkeypatch.setenv("MOCAPFDA_KERNEL", "c")  # the kernel path even where the suite runs with numpy
    t = np.linspace(0.0, 1.0, points)
    y = _curves(300, seed=5)[:points]
    calls = []
    real = _compiled._built.smooth_pass
    monkeypatch.setattr(_compiled._built, "smooth_pass", lambda *a, **k: (calls.append(k), real(*a, **k))[1])
    fast = smooth_basis(t, y, fdpar(basis, lambda_=lam))
    taken = {"folded": "cmapo", "banded": "bmap"}
    assert calls and all((taken[mode] in k) if mode in taken else "bmap" not in k for k in calls)
    assert calls[0]["gram"].shape == (basis.n_basis,) * 2  # it took the moments too
    monkeypatch.setattr(_smooth, "mirror_fold", lambda _: None)
    monkeypatch.setattr(_smooth, "band_plan", lambda *_: None)
    calls.clear()
    dense = smooth_basis(t, y, fdpar(basis, lambda_=lam))
    assert calls and not any(set(taken.values()) & set(k) for k in calls)
    _close(fast.fd.coefficients, dense.fd.coefficients, 1e-13)
    # SSE = ||y||^2 - c'Mc magnifies a relative change of the coefficients by ||y||^2 / SSE: the GCV
    # agree to what the coefficients do, times that (the bound of the kernel-against-numpy test, plus it)
    apart = np.abs(fast.fd.coefficients - dense.fd.coefficients).max() / np.abs(dense.fd.coefficients).max()
    sse = dense.gcv * (points - dense.df) ** 2 / points
    bound = (50 * np.finfo(float).eps + 4 * apart) * (y**2).sum(axis=0) / sse
    assert np.all(np.abs(fast.gcv / dense.gcv - 1) <= 2 * bound)


def test_band_plan_holds_the_supports_and_the_factor():
    basis = BSplineBasis((0, 1), 30)
    phi = basis_matrix(basis, T)
    bmat = phi.T @ phi + 1e-4 * eval_penalty(basis, 2)
    bmap, blo, lband = _smooth.band_plan(phi, bmat)
    lo = blo.astype(int)
    assert np.array_equal(lo, blo) and np.all(lo + bmap.shape[1] <= T.size) and lband.shape == (4, 30)
    rebuilt = np.zeros_like(phi)
    for j in range(30):
        rebuilt[lo[j] : lo[j] + bmap.shape[1], j] = bmap[j]
    assert np.array_equal(rebuilt, phi)  # every non-zero of Phi, and nothing else
    low = np.zeros((30, 30))
    for d in range(4):
        low += np.diag(lband[d, : 30 - d], -d)
    _close(low @ low.T, bmat, 1e-14)
    # dense bases, and functions with no data, are not banded
    fourier = FourierBasis((0, 1), 21)
    assert _smooth.band_plan(basis_matrix(fourier, T), np.eye(21)) is None
    assert _smooth.band_plan(basis_matrix(basis, T[:40]), bmat) is None


@needs_kernels
def test_unequal_points_and_bands_reach_the_kernel_as_they_are(monkeypatch):
    """Points with no mirror pairs are not folded (B-splines still banded); c'Mc runs over M's band only."""
    monkeypatch.setenv("MOCAPFDA_KERNEL", "c")  # the kernel path even where the suite runs with numpy
    calls = []
    real = _compiled._built.smooth_pass
    monkeypatch.setattr(_compiled._built, "smooth_pass", lambda *a, **k: (calls.append((a, k)), real(*a, **k))[1])
    y = _curves(50, seed=2)
    warped = T**1.3
    smooth_basis(warped, y, fdpar(BSplineBasis((0, 1), 30), lambda_=1e-4))
    ((args, kw),) = calls
    assert "cmapo" not in kw and "bmap" in kw and args[6] == 3  # cubic B-splines: M has 3 off-diagonals
    calls.clear()
    smooth_basis(warped, y, fdpar(FourierBasis((0, 1), 21), lambda_=1e-8))
    ((args, kw),) = calls
    assert "cmapo" not in kw and "bmap" not in kw and args[6] == 20  # Fourier on warped points: dense map, dense M
    calls.clear()
    smooth_basis(T, y, fdpar(FourierBasis((0, 1), 21), lambda_=1e-8))
    ((args, kw),) = calls
    assert "cmapo" in kw and args[6] == 20  # equally spaced: folded


@pytest.mark.parametrize("kernel", ["numpy", "c"])
def test_smooth_basis_coefficients_are_read_only(kernel, monkeypatch):
    if kernel == "c" and _compiled._built is None:
        pytest.skip("mocapfda was installed without its C kernels (no C compiler at install time)")
    monkeypatch.setenv("MOCAPFDA_KERNEL", kernel)
    fit = smooth_basis(T, _curves(20), fdpar(FourierBasis((0, 1), 9), lambda_=1e-6))
    coefs = fit.fd.coefficients
    assert not coefs.flags.writeable and not coefs.base.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        coefs[0, 0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        coefs.base[0, 0] = 1.0
    own = fit.fd.copy(coefficients=coefs.copy())  # the way to change them
    own.coefficients[0, 0] = 1.0
    assert own.coefficients[0, 0] == 1.0 and coefs[0, 0] != 1.0


@needs_kernels
@pytest.mark.parametrize("centred, level", [(True, 60.0), (False, 60.0), (True, 1e6)])
def test_pca_fd_from_the_moments_of_the_pass_equals_its_own_pass(centred, level, monkeypatch):
    """pca_fd on smooth_basis's fd uses the pass's moments; on a copy, its own: the same numbers.

    A mean 1e6 times the spread keeps the eigenvalues' digits (the shifted moments); the scores
    ``c'B - m'B`` themselves lose ``eps * level`` to cancellation, on either path.
    """
    from mocapfda.rfda import _coefmoments

    monkeypatch.setenv("MOCAPFDA_KERNEL", "c")  # the kernel path even where the suite runs with numpy

    monkeypatch.setattr(_smooth, "_BLOCK", 256)  # several blocks, each its own partial moments
    y = _curves(1001, seed=9, level=level)
    fit = smooth_basis(T, y, fdpar(BSplineBasis((0, 1), 30), lambda_=1e-4))
    assert _coefmoments.recall(fit.fd.coefficients) is not None
    again = fit.fd.copy(coefficients=np.array(fit.fd.coefficients))
    assert _coefmoments.recall(again.coefficients) is None
    used = []
    real = _pca._moments
    monkeypatch.setattr(_pca, "_moments", lambda *a: (used.append(1), real(*a))[1])
    fast = pca_fd(fit.fd, nharm=3, centerfns=centred)
    assert not used  # no pass of its own
    plain = pca_fd(again, nharm=3, centerfns=centred)
    assert used
    _close(fast.values, plain.values, 1e-12)
    _close(fast.scores, plain.scores, 1e-12 * max(1.0, level / 1e3))
    _close(fast.meanfd.coefficients, plain.meanfd.coefficients, 1e-14)
    vals, _, _, _ = _reference_pca(fit.fd.coefficients.T, BSplineBasis((0, 1), 30), 3, centred)
    _close(fast.values[:3], vals[:3], 1e-10)


def test_the_kept_moments_go_with_their_array():
    import gc

    from mocapfda.rfda import _coefmoments

    coefs = np.asfortranarray(np.random.default_rng(0).normal(size=(40, 3)))
    shift = coefs[:5].mean(axis=0)
    d = coefs - shift
    moments = _coefmoments.CoefMoments(shift, d.sum(axis=0), d.T @ d, 40)
    _coefmoments.remember(coefs, moments)
    assert _coefmoments.recall(coefs) is moments and not coefs.flags.writeable
    mean, second = moments.mean_and_second(True)
    _close(mean, coefs.mean(axis=0), 1e-14)
    _close(second, np.cov(coefs.T, bias=True), 1e-13)
    _close(moments.mean_and_second(False)[1], coefs.T @ coefs / 40, 1e-14)
    key = id(coefs)
    del coefs
    gc.collect()
    assert key not in _coefmoments._KNOWN
    with pytest.raises(ValueError, match="do not fit"):
        _coefmoments.remember(np.zeros((39, 3)), moments)
