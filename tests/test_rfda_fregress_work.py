"""One call's store of basis-only quantities (``rfda._fregress_work.Work``) in fregress, fregress_cv and fperm_fd.

What is checked: an entry is found again only for the same definition (another basis, grid, operator or
penalty matrix is computed afresh, never served a stale entry); stored arrays cannot be changed; the refit
loops give exactly what they give when nothing is stored; and the basis integrals and projections are
computed once per call, not once per left-out observation or permutation.
"""

from __future__ import annotations

import doctest
import importlib
from typing import Any

import numpy as np
import pytest
from skfda.representation.basis import BSplineBasis, FDataBasis, FourierBasis

from mocapfda import rfda
from mocapfda.rfda import _fdarith, _fregress_work
from mocapfda.rfda._bases import basis_matrix
from mocapfda.rfda._fregress_work import Work

RNG = (0.0, 1.0)


def test_doctests() -> None:
    result = doctest.testmod(importlib.import_module("mocapfda.rfda._fregress_work"))
    assert result.failed == 0 and result.attempted > 0


@pytest.mark.parametrize(
    ("first", "second"),
    [
        (lambda: FourierBasis(RNG, 5), lambda: FourierBasis(RNG, 5, period=2.0)),  # the period only
        (lambda: FourierBasis(RNG, 5), lambda: FourierBasis((0.0, 2.0), 5)),  # the range only
        (lambda: FourierBasis(RNG, 5), lambda: FourierBasis(RNG, 7)),
        (lambda: BSplineBasis(RNG, 6), lambda: BSplineBasis(RNG, order=4, knots=[0.0, 0.1, 0.5, 1.0])),  # knots
        (lambda: BSplineBasis(RNG, 6, order=4), lambda: BSplineBasis(RNG, 6, order=3)),
        (lambda: BSplineBasis(RNG, 6), lambda: rfda.create_bspline_basis(RNG, 6, dropind=[1])),  # dropind
    ],
)
def test_another_basis_never_meets_an_earlier_entry(first: Any, second: Any) -> None:
    x = np.linspace(0.0, 1.0, 13)
    work = Work()
    a = work.basis_matrix(first(), x)
    b = work.basis_matrix(second(), x)
    assert work.computed == 2
    np.testing.assert_array_equal(a, basis_matrix(first(), x))
    np.testing.assert_array_equal(b, basis_matrix(second(), x))
    assert work.basis_matrix(first(), x) is a  # the same definition, built anew, is found again
    assert work.computed == 2


def test_another_grid_or_operator_or_penmat_is_computed_afresh() -> None:
    b = FourierBasis((0.0, 365.0), 7)
    work = Work()
    x1, x2 = np.linspace(0, 365, 21), np.linspace(0, 365, 22)
    assert work.basis_matrix(b, x1).shape == (21, 7)
    assert work.basis_matrix(b, x2).shape == (22, 7)
    x3 = x1.copy()
    x3[5] += 1e-9  # one point moved: another grid
    np.testing.assert_array_equal(work.basis_matrix(b, x3), basis_matrix(b, x3))
    assert work.computed == 3
    harm = rfda.vec2lfd([0, (2 * np.pi / 365) ** 2, 0], (0, 365))
    harm2 = rfda.vec2lfd([0, (2 * np.pi / 180) ** 2, 0], (0, 365))
    for mode in ("exact", "r"):
        p2 = work.fdpar_penalty(rfda.fdpar(b, 2, 1.0), mode)
        ph = work.fdpar_penalty(rfda.fdpar(b, harm, 1.0), mode)
        ph2 = work.fdpar_penalty(rfda.fdpar(b, harm2, 1.0), mode)
        np.testing.assert_array_equal(p2, rfda.fdpar(b, 2, 1.0).penalty(mode))
        np.testing.assert_array_equal(ph, rfda.fdpar(b, harm, 1.0).penalty(mode))
        np.testing.assert_array_equal(ph2, rfda.fdpar(b, harm2, 1.0).penalty(mode))
        assert not np.array_equal(ph, ph2)
        # the same fdPar with another lambda shares the penalty (lambda multiplies it later)
        assert work.fdpar_penalty(rfda.fdpar(b, harm, 5.0), mode) is ph
    pen_a, pen_b = np.eye(7), 2.0 * np.eye(7)
    np.testing.assert_array_equal(work.fdpar_penalty(rfda.fdpar(b, 2, 1.0, penmat=pen_a), "r"), pen_a)
    np.testing.assert_array_equal(work.fdpar_penalty(rfda.fdpar(b, 2, 1.0, penmat=pen_b), "r"), pen_b)


def test_an_unkeyable_entry_is_computed_every_time() -> None:
    work = Work()
    assert work.once(("x", None), lambda: np.zeros(2)) is not work.once(("x", None), lambda: np.zeros(2))
    assert work.computed == 2


def test_stored_arrays_are_read_only() -> None:
    work = Work()
    b = BSplineBasis(RNG, 6)
    phi = work.basis_matrix(b, np.linspace(0, 1, 9))
    with pytest.raises(ValueError, match="read-only"):
        phi[0, 0] = 1.0
    proj_phi, (factor, _lower) = work.projector(b, np.linspace(0, 1, 9), False)
    with pytest.raises(ValueError, match="read-only"):
        factor[0, 0] = 1.0
    assert work.projector(b, np.linspace(0, 1, 9), False)[1][0] is factor


# ----------------------------------------------------------------------------- the refit loops


def _design(n: int, seed: int) -> dict[str, Any]:
    """Curves on a Fourier basis; intercept, a group and a functional covariate; three coefficient
    bases of the same range (two B-splines of the same size and order but other knots, one Fourier)."""
    rng = np.random.default_rng(seed)
    ybasis = FourierBasis(RNG, 7)
    xbasis = BSplineBasis(RNG, 7)
    grp = (np.arange(n) % 2).astype(float)
    yfd = FDataBasis(ybasis, rng.normal(size=(n, 7)))
    xfd = FDataBasis(xbasis, rng.normal(size=(n, 7)))
    betas = [
        rfda.fdpar(BSplineBasis(RNG, 5), 2, 1e-3),
        rfda.fdpar(BSplineBasis(RNG, order=4, knots=[0.0, 0.2, 1.0]), 2, 1e-3),  # 5 functions, other knots
        rfda.fdpar(FourierBasis(RNG, 3), 2, 1e-4),
    ]
    yv = rng.normal(size=n)
    sbetas = [rfda.fdpar(rfda.create_constant_basis(RNG)), rfda.fdpar(FourierBasis(RNG, 5), 2, 1e-2)]
    return {
        "yfd": yfd,
        "xs": [np.ones(n), grp, xfd],
        "betas": betas,
        "yv": yv,
        "sxs": [np.ones(n), xfd],
        "sbetas": sbetas,
    }


def _nothing_stored(monkeypatch: pytest.MonkeyPatch) -> None:
    def once(self: Work, key: Any, compute: Any) -> Any:
        self.computed += 1
        return compute()

    monkeypatch.setattr(Work, "once", once)


def _cv(d: dict[str, Any], mode: str) -> tuple[Any, ...]:
    fd = rfda.fregress_cv(d["yfd"], d["xs"], d["betas"], inprod=mode)
    sc = rfda.fregress_cv(d["yv"], d["sxs"], d["sbetas"], inprod=mode)
    return fd.SSE_CV, np.asarray(fd.errfd_cv.coefficients), sc.SSE_CV, sc.errfd_cv


@pytest.mark.parametrize("mode", ["exact", "r"])
def test_fregress_cv_is_what_it_is_with_nothing_stored(mode: str, monkeypatch: pytest.MonkeyPatch) -> None:
    d = _design(7, 1)
    stored = _cv(d, mode)
    _nothing_stored(monkeypatch)
    fresh = _cv(d, mode)
    for a, b in zip(stored, fresh):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("mode", ["exact", "r"])
def test_fregress_cv_integrates_the_bases_once_per_call(mode: str, monkeypatch: pytest.MonkeyPatch) -> None:
    calls = {"inprod": 0, "penalty": 0, "projector": 0}

    def counting(name: str, f: Any) -> Any:
        def wrapped(*args: Any, **kwargs: Any) -> Any:
            calls[name] += 1
            return f(*args, **kwargs)

        return wrapped

    monkeypatch.setattr(_fregress_work, "_ip", counting("inprod", _fregress_work._ip))
    monkeypatch.setattr(_fregress_work, "eval_penalty", counting("penalty", _fregress_work.eval_penalty))
    monkeypatch.setattr(_fdarith, "projector", counting("projector", _fdarith.projector))
    counts = []
    for n in (6, 9):
        for key in calls:
            calls[key] = 0
        d = _design(n, 2)
        rfda.fregress_cv(d["yv"], d["sxs"], d["sbetas"], inprod=mode)
        # scalar response: one inner product per covariate, one penalty for the penalised coefficient
        assert (calls["inprod"], calls["penalty"]) == (2, 1)
        rfda.fregress_cv(d["yfd"], d["xs"], d["betas"], inprod=mode)
        counts.append(calls["projector"])
    assert counts[0] == counts[1] > 0  # as many projections for 9 left-out fits as for 6


@pytest.mark.parametrize("mode", ["exact", "r"])
def test_fperm_fd_null_is_the_public_refits(mode: str) -> None:
    """Cmat formed once for all permutations: the null F values are those of fregress refitted per permutation."""
    d = _design(8, 3)
    perms = np.stack([np.random.default_rng(s).permutation(8) for s in range(3)])
    for y, xs, betas in ((d["yfd"], d["xs"], d["betas"]), (d["yv"], d["sxs"], d["sbetas"])):
        res = rfda.fperm_fd(y, xs, betas, perms=perms, inprod=mode)
        rows = []
        for perm in perms:
            ty = FDataBasis(y.basis, np.asarray(y.coefficients)[perm]) if isinstance(y, FDataBasis) else y[perm]
            fit = rfda.fregress(ty, xs, betas, inprod=mode)
            rows.append(rfda.fstat_fd(ty, fit.yhatfdobj, res.argvals)[0])
        # BLAS's thread count (one thread in fperm_fd's loop) moves the last bits only
        np.testing.assert_allclose(res.Fnullvals, np.column_stack(rows), rtol=1e-12, atol=0)
