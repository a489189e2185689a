"""The R fda functions of issue 12 (part 1): properties and failure paths, without R.

Agreement with R itself is checked by crosscheck/cases_fdops.py (fixtures in
test_crosscheck_fixtures.py, live in test_crosscheck_fdops_live.py).
"""

import numpy as np
import pytest
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import (
    BSplineBasis,
    FDataBasis,
    FourierBasis,
    TensorBasis,
)

from mocapfda import rfda
from mocapfda.rfda import (
    Bifd,
    DropIndBasis,
    basis_matrix,
    cor_fd,
    create_bspline_basis,
    create_constant_basis,
    create_fourier_basis,
    create_monomial_basis,
    data2fd,
    deriv_fd,
    eval_bifd,
    eval_fd,
    eval_penalty,
    fd_from_r,
    fdpar,
    harmonic_acceleration,
    int2lfd,
    lfd,
    predict_fd,
    smooth_basis,
    smooth_basis_par,
    var_fd,
    vec2lfd,
)


def _fd(basis, n=4, seed=0):
    return FDataBasis(basis, np.random.default_rng(seed).normal(size=(n, basis.n_basis)))


def _weight(coefs=(1.0, 2.0), rng=(0.0, 1.0)):
    return FDataBasis(create_monomial_basis(rng, len(coefs)), [list(coefs)])  # w(t) = 1 + 2 t


# ------------------------------------------------------------------ operators


def test_int2lfd_vec2lfd_and_lfd_build_r_operators():
    assert [float(w) for w in int2lfd(3).weights] == [0.0, 0.0, 0.0, 1.0]
    ha = vec2lfd([0.0, (2 * np.pi / 5) ** 2, 0.0], (0, 5))
    assert [float(w) for w in ha.weights] == [float(w) for w in harmonic_acceleration(5.0).weights]
    assert vec2lfd(ha) is ha and int2lfd(ha) is ha
    assert [float(w) for w in vec2lfd(np.array([[1.0, 2.0]])).weights] == [1.0, 2.0, 1.0]
    op = lfd(2, [_weight(), None])
    assert isinstance(op.weights[0], FDataBasis) and float(op.weights[1]) == 0.0
    with pytest.raises(ValueError, match="bwtlist must have nderiv = 2"):
        lfd(2, [1.0])
    with pytest.raises(ValueError, match="nderiv must be a non-negative integer"):
        lfd(-1)
    with pytest.raises(ValueError, match="ONE scalar function"):
        lfd(1, [_fd(FourierBasis((0, 1), 3), n=2)])
    with pytest.raises(TypeError, match="weight 0 must be a number"):
        lfd(1, ["t"])
    with pytest.raises(ValueError, match="vector of constant weights"):
        vec2lfd(np.ones((2, 2)))
    with pytest.raises(ValueError, match="rangeval"):
        vec2lfd([1.0], (1, 0))


def test_function_weight_in_eval_fd_and_exact_penalty():
    basis = BSplineBasis((0, 1), 8)
    fd = _fd(basis, n=3)
    op = lfd(2, [_weight(), None])  # (1 + 2t) x + D^2 x
    t = np.linspace(0, 1, 9)
    manual = (1 + 2 * t)[:, None] * eval_fd(t, fd) + eval_fd(t, fd, 2)
    np.testing.assert_allclose(eval_fd(t, fd, op), manual, rtol=0, atol=1e-12 * np.abs(manual).max())
    # exact penalty against a brute-force trapezoid on a fine grid (independent of the quadrature rule)
    x = np.linspace(0, 1, 40001)
    lphi = (1 + 2 * x)[:, None] * basis_matrix(basis, x) + basis_matrix(basis, x, 2)
    brute = np.trapezoid(lphi[:, :, None] * lphi[:, None, :], x, axis=0)
    pen = eval_penalty(basis, op)
    np.testing.assert_allclose(pen, brute, rtol=0, atol=1e-7 * np.abs(brute).max())
    # r mode follows R's Romberg: close to the exact value, but not equal to it
    pen_r = eval_penalty(basis, op, inprod="r")
    assert 1e-9 < np.abs(pen_r - pen).max() / np.abs(pen).max() < 1e-2
    with pytest.raises(ValueError, match="weight function of the operator is defined on"):
        eval_fd(2 * t, FDataBasis(BSplineBasis((0, 2), 8), fd.coefficients), lfd(1, [_weight()]))


def test_function_weight_in_smoothing_both_modes():
    t = np.linspace(0, 1, 31)
    y = np.sin(2 * np.pi * t)[:, None] + np.linspace(0, 1, 3)
    op = lfd(2, [_weight(), 0.0])
    fits = {m: smooth_basis(t, y, fdpar(BSplineBasis((0, 1), 12), op, 1e-4), inprod=m) for m in ("exact", "r")}
    const = smooth_basis(t, y, fdpar(BSplineBasis((0, 1), 12), 2, 1e-4))
    scale = np.abs(fits["r"].fd.coefficients).max()
    diff = np.abs(fits["exact"].fd.coefficients - fits["r"].fd.coefficients).max() / scale
    assert 1e-9 < diff < 1e-2  # R's Romberg error on a weighted B-spline penalty
    # the weight changes the fit (it is not silently dropped)
    assert np.abs(fits["exact"].fd.coefficients - const.fd.coefficients).max() > 1e-6


# ------------------------------------------------------------------ eval, predict, deriv


def test_eval_fd_matrix_evalarg_is_curve_by_column():
    fd = _fd(FourierBasis((0, 2), 5), n=3)
    pts = np.sort(np.random.default_rng(4).uniform(0, 2, size=(6, 3)), axis=0)
    out = eval_fd(pts, fd, 1)
    for i in range(3):
        np.testing.assert_allclose(out[:, i], eval_fd(pts[:, i], fd[i], 1)[:, 0], atol=1e-14)
    padded = pts.copy()
    padded[4:, 1] = np.nan
    out_nan = eval_fd(padded, fd)
    assert np.isnan(out_nan[4:, 1]).all() and np.isfinite(out_nan[:, [0, 2]]).all()
    np.testing.assert_array_equal(eval_fd(pts[:, :1], fd), eval_fd(pts[:, 0], fd))  # one column = vector
    multi = fd_from_r(FourierBasis((0, 2), 5), np.random.default_rng(1).normal(size=(5, 3, 2)))
    assert eval_fd(pts, multi).shape == (6, 3, 2)
    with pytest.raises(ValueError, match="one column per curve"):
        eval_fd(pts[:, :2], fd)
    with pytest.raises(ValueError, match="all values are NaN for curve"):
        eval_fd(np.where(np.arange(3) == 2, np.nan, pts), fd)
    with pytest.raises(ValueError, match="NaN padding"):
        eval_fd([0.1, np.nan], fd)


def test_deriv_fd_is_r_projection_on_the_same_basis():
    fourier = _fd(FourierBasis((0, 1), 7))
    d = deriv_fd(fourier, 2)
    assert d.basis == fourier.basis
    exact = fourier.derivative(order=2)  # Fourier derivatives stay in the basis: both agree
    np.testing.assert_allclose(d.coefficients, exact.coefficients, atol=1e-9 * np.abs(exact.coefficients).max())
    spline = _fd(BSplineBasis((0, 1), 10, order=5))
    ds = deriv_fd(spline, Lfdobj=1)
    assert ds.basis == spline.basis  # scikit-fda's derivative is on an order-4 basis
    t = np.linspace(0, 1, 101)
    true = spline.derivative()(t)[:, :, 0].T
    gap = np.abs(eval_fd(t, ds) - true).max() / np.abs(true).max()
    assert 1e-8 < gap < 0.1  # a projection, not the exact derivative
    # the projection is least squares on 10 K + 1 points: residual orthogonal to the basis
    x = np.linspace(0, 1, 101)
    resid = spline.derivative()(x)[:, :, 0].T - eval_fd(x, ds)
    np.testing.assert_allclose(basis_matrix(spline.basis, x).T @ resid, 0.0, atol=1e-9)
    multi = fd_from_r(FourierBasis((0, 1), 5), np.random.default_rng(2).normal(size=(5, 3, 2)))
    assert rfda.coefs_to_r(deriv_fd(multi)).shape == (5, 3, 2)


def test_predict_fd_defaults():
    b = create_bspline_basis((0, 3), breaks=[0, 1, 2, 3])
    fd = _fd(b, n=2)
    np.testing.assert_allclose(predict_fd(fd), eval_fd([0.0, 1.0, 2.0, 3.0], fd))
    f = _fd(FourierBasis((0, 2), 3), n=2)
    np.testing.assert_allclose(predict_fd(f, Lfdobj=1), eval_fd([0.0, 2.0], f, 1))
    np.testing.assert_allclose(predict_fd(f, [0.5]), eval_fd([0.5], f))


# ------------------------------------------------------------------ bases


def test_bspline_r_defaults_and_dropind():
    assert create_bspline_basis().n_basis == 4 and create_bspline_basis().domain_range == ((0.0, 1.0),)
    assert create_bspline_basis(2.0, 6).domain_range == ((0.0, 2.0),)
    b = create_bspline_basis([0.0, 0.3, 1.0, 2.0], norder=3)
    assert b.n_basis == 5 and b.domain_range == ((0.0, 2.0),)
    assert create_bspline_basis(breaks=[1.0, 2.0, 4.0]).domain_range == ((1.0, 4.0),)
    with pytest.raises(ValueError, match="breaks cannot be given together"):
        create_bspline_basis([0, 1, 2], breaks=[0, 2])
    drop = create_bspline_basis((0, 1), 8, dropind=[1, 8])
    assert isinstance(drop, DropIndBasis) and drop.n_basis == 6 and drop.dropind == (1, 8)
    x = np.linspace(0, 1, 7)
    np.testing.assert_array_equal(basis_matrix(drop, x, 1), basis_matrix(drop.full, x, 1)[:, 1:7])
    # the dropped end functions force every fit to 0 at both ends
    t = np.linspace(0, 1, 25)
    fit = smooth_basis(t, np.cos(3 * t)[:, None] + 1, fdpar(drop, 2, 1e-6))
    np.testing.assert_allclose(eval_fd([0.0, 1.0], fit.fd), 0.0, atol=1e-14)
    full_pen = eval_penalty(drop.full, 2)
    for mode in ("exact", "r"):
        np.testing.assert_allclose(eval_penalty(drop, 2, inprod=mode), full_pen[1:7, 1:7], rtol=1e-12, atol=1e-9)
    fd = FDataBasis(drop, np.ones((1, 6)))
    np.testing.assert_allclose(fd(x)[0, :, 0], basis_matrix(drop, x).sum(axis=1))  # scikit-fda evaluates it too
    with pytest.raises(ValueError, match="dropind must lie in 1..8"):
        create_bspline_basis((0, 1), 8, dropind=[0])
    with pytest.raises(ValueError, match="more than once"):
        create_bspline_basis((0, 1), 8, dropind=[2, 2])
    with pytest.raises(ValueError, match="every basis function"):
        create_fourier_basis((0, 1), 3, dropind=[1, 2, 3])


def test_fourier_dropind_inner_products_both_modes():
    drop = create_fourier_basis((0, 1), 7, dropind=[1])
    for mode in ("exact", "r"):
        g = rfda.inprod(drop, drop, inprod=mode)
        np.testing.assert_allclose(g, np.eye(6), atol=1e-5)
    fd = _fd(drop, n=3)
    np.testing.assert_allclose(rfda.inprod(fd), 0.0, atol=1e-12)  # no constant left: zero integrals


def test_constant_and_monomial_bases():
    c = create_constant_basis(3.0)
    assert c.domain_range == ((0.0, 3.0),) and eval_penalty(c, 0)[0, 0] == pytest.approx(3.0)
    m = create_monomial_basis((0, 2), 3)
    np.testing.assert_allclose(eval_penalty(m, 1), [[0, 0, 0], [0, 2, 4], [0, 4, 32 / 3]], atol=1e-12)
    assert create_monomial_basis().n_basis == 2
    assert create_monomial_basis(exponents=[0, 1, 2]).n_basis == 3
    with pytest.raises(ValueError, match="not 0, 1, ..., nbasis - 1"):
        create_monomial_basis((0, 1), exponents=[0, 2])
    with pytest.raises(ValueError, match="single rangeval must be a positive"):
        create_constant_basis(-1.0)


# ------------------------------------------------------------------ data2fd, smooth_basis_par


def test_smooth_basis_par_equals_smooth_basis_of_its_fdpar():
    t = np.linspace(0, 1, 21)
    y = np.column_stack([np.sin(4 * t), t**2])
    b = BSplineBasis((0, 1), 9)
    par = smooth_basis_par(t, y, b, Lfdobj=2, lambda_=1e-3)
    ref = smooth_basis(t, y, fdpar(b, 2, 1e-3))
    np.testing.assert_allclose(par.fd.coefficients, ref.fd.coefficients, rtol=1e-13)
    default = smooth_basis_par(t, y, 5, lambda_=1e-6)  # an order: breaks at every point
    assert default.fd.basis.order == 5 and default.fd.basis.n_basis == t.size + 3
    with pytest.raises(TypeError, match="fdobj must be None"):
        smooth_basis_par(t, y, "bspline")
    with pytest.raises(ValueError, match="positive integer"):
        smooth_basis_par(t, y, 0)


def test_data2fd_default_lambda_and_basis():
    t = np.linspace(0, 2, 15)
    y = np.sin(t)
    fd = data2fd(t, y)
    assert fd.basis.n_basis == 17  # cubic, a break at each point
    ref = smooth_basis(t, y, fdpar(fd.basis, None, 3e-8 / 2.0)).fd
    np.testing.assert_allclose(fd.coefficients, ref.coefficients, rtol=1e-12)
    fb = FourierBasis((0, 1), 5)
    yy = np.cos(2 * np.pi * np.linspace(0, 1, 11))
    np.testing.assert_allclose(
        data2fd(None, yy, fb).coefficients, data2fd(np.linspace(0, 1, 11), yy, basisobj=fb).coefficients
    )
    with pytest.raises(ValueError, match="argvals=None needs a basis"):
        data2fd(None, yy)
    with pytest.raises(ValueError, match="first dimension"):
        data2fd(t, np.ones((14, 2)), fb.__class__((0, 2), 5))


# ------------------------------------------------------------------ bivariate


def test_var_fd_eval_bifd_and_cor_fd():
    b = FourierBasis((0, 1), 5)
    fd = _fd(b, n=40, seed=3)
    v = var_fd(fd)
    np.testing.assert_allclose(v.coefs, np.cov(fd.coefficients.T), rtol=1e-12)
    s, t = np.linspace(0, 1, 6), np.linspace(0, 1, 4)
    vals = eval_fd(s, fd), eval_fd(t, fd)
    pointwise = np.cov(np.vstack([vals[0], vals[1]]))[:6, 6:]
    np.testing.assert_allclose(eval_bifd(s, t, v), pointwise, atol=1e-12)
    ds = eval_bifd(s, t, v, sLfdobj=1)
    np.testing.assert_allclose(ds, np.cov(np.vstack([eval_fd(s, fd, 1), vals[1]]))[:6, 6:], atol=1e-10)
    r = cor_fd(s, fd)
    np.testing.assert_allclose(r, np.corrcoef(vals[0]), atol=1e-12)
    other = _fd(BSplineBasis((0, 1), 6), n=40, seed=4)
    cross = cor_fd(s, fd, t, other)
    np.testing.assert_allclose(cross, np.corrcoef(vals[0], eval_fd(t, other))[:6, 6:], atol=1e-12)
    # scikit-fda form of the same surface
    sk = v.to_skfda()
    assert isinstance(sk.basis, TensorBasis)
    grid = np.array([[a, c] for a in s for c in t])
    np.testing.assert_allclose(np.asarray(sk(grid))[0, :, 0], eval_bifd(s, t, v).ravel(), atol=1e-12)
    with pytest.raises(ValueError, match="same number of curves"):
        var_fd(fd, other[:5])
    with pytest.raises(ValueError, match="at least two curves"):
        var_fd(fd[:1])
    with pytest.raises(ValueError, match="functions"):
        Bifd(np.ones((4, 5)), b, b)
    with pytest.raises(TypeError, match="must be a Bifd"):
        eval_bifd(s, t, np.eye(5))


def test_var_fd_several_variables_gives_r_pairs():
    b = FourierBasis((0, 1), 3)
    coefs = np.random.default_rng(5).normal(size=(3, 25, 2))
    fd = fd_from_r(b, coefs)
    v = var_fd(fd)
    assert v.coefs.shape == (3, 3, 1, 3)  # pairs (1,1), (2,1), (2,2)
    np.testing.assert_allclose(v.coefs[:, :, 0, 1], np.cov(coefs[:, :, 1], coefs[:, :, 0])[:3, 3:], atol=1e-12)
    r = cor_fd([0.2, 0.7], fd)
    np.testing.assert_allclose(np.diagonal(r[:, :, 0, 0]), 1.0)
    with pytest.raises(ValueError, match="fdobj1 only"):
        var_fd(fd, fd_from_r(b, coefs.copy()))


# ------------------------------------------------------------------ R argument names


def test_r_argument_names_are_accepted_by_keyword():
    t = np.linspace(0, 1, 21)
    y = np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t), t])
    b = FourierBasis((0, 1), 5)
    par = fdpar(fdobj=b, Lfdobj=2, **{"lambda": 1e-4})
    assert par.lambda_ == 1e-4 and len(par.lfd.weights) == 3
    fit = smooth_basis(t, y, fdParobj=par)
    np.testing.assert_array_equal(fit.fd.coefficients, smooth_basis(t, y, par).fd.coefficients)
    pca = rfda.pca_fd(fit.fd, nharm=2, harmfdPar=fdpar(b))
    np.testing.assert_array_equal(pca.scores, rfda.pca_fd(fit.fd, 2, fdpar(b)).scores)
    np.testing.assert_array_equal(eval_fd(t, fit.fd, Lfdobj=1), eval_fd(t, fit.fd, 1))
    np.testing.assert_array_equal(eval_penalty(basisobj=b, Lfdobj=1), eval_penalty(b, 1))
    np.testing.assert_array_equal(rfda.inprod(b, b, Lfdobj1=1, Lfdobj2=1), rfda.inprod(b, b, 1, 1))
    assert rfda.lambda2gcv(-4.0, t, y, fdParobj=par).shape == (3,)
    with pytest.raises(TypeError, match="got both 'Lfdobj'"):
        eval_fd(t, fit.fd, Lfdobj=1, lfd=1)
    with pytest.raises(TypeError, match="already a parameter name"):
        rfda.r_names(lfd="lfd")(lambda lfd: lfd)
    with pytest.raises(TypeError, match="has no parameter"):
        rfda.r_names(Zobj="zz")(lambda lfd: lfd)
    assert eval_fd.r_names == {"Lfdobj": "lfd"}
    # R's first-argument names of the S3 methods: deriv.fd(expr), predict.fd(object), mean.fd(x), std.fd(x)
    np.testing.assert_array_equal(deriv_fd(expr=fit.fd).coefficients, deriv_fd(fit.fd).coefficients)
    np.testing.assert_array_equal(predict_fd(object=fit.fd), predict_fd(fit.fd))
    np.testing.assert_array_equal(rfda.mean_fd(x=fit.fd).coefficients, rfda.mean_fd(fit.fd).coefficients)
    np.testing.assert_array_equal(rfda.std_fd(x=fit.fd).coefficients, rfda.std_fd(fit.fd).coefficients)


def test_operator_is_a_plain_scikit_fda_operator():
    # no wrapper class: what lfd() returns is scikit-fda's operator, usable by scikit-fda too
    op = lfd(1, [2.0])
    assert isinstance(op, LinearDifferentialOperator)
    fd = _fd(FourierBasis((0, 1), 3), n=1)
    t = np.linspace(0, 1, 5)
    np.testing.assert_allclose(op(fd)(t)[0, :, 0], eval_fd(t, fd, op)[:, 0], atol=1e-12)


def test_fdpar_default_operator_ignores_dropind_as_r():
    f = fdpar(create_fourier_basis((0, 2), 5, dropind=[1]))
    assert [float(w) for w in f.lfd.weights] == [float(w) for w in harmonic_acceleration(2.0).weights]
    b = fdpar(create_bspline_basis((0, 1), 8, norder=5, dropind=[1]))
    assert len(b.lfd.weights) == 4  # D^(norder - 2)


def test_function_weighted_operator_in_fpcafilter_both_integrations():
    # the filter takes its operator through rfda.fdpar, so R's Lfd with fd weights works there too
    from skfda import FDataGrid

    from mocapfda import FPCAFilter

    t = np.linspace(0, 1, 41)
    rng = np.random.default_rng(7)
    X = FDataGrid(np.sin(2 * np.pi * t)[None, :] * rng.normal(1, 0.2, (12, 1)) + 0.01 * rng.normal(size=(12, 41)), t)
    op = lfd(2, [_weight(), 0.0])
    out = {
        m: FPCAFilter(2, basis=BSplineBasis((0, 1), 10), smoothing=1e-4, lfd=op, integration=m).fit_transform(X)
        for m in ("exact", "r")
    }
    gap = np.abs(out["exact"].data_matrix - out["r"].data_matrix).max()
    assert 0 < gap < 1e-3 * np.abs(out["exact"].data_matrix).max()
