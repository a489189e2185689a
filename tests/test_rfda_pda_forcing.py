"""``pda_fd`` with forcing functions and fixed weights, and ``odesolv``: live against R fda 6.3.0 and
against an independent least-squares solve.

The curves are constructed in R (levels, drifts and oscillations, no randomness) and their coefficients
handed to Python, so both sides fit the same curves. Where R's own code does not compute its documented
criterion (fixed weights, several variables with forcing and several curves, order 0), the test shows
R's error and checks ours against ``numpy.linalg.lstsq`` on the same trapezoid-weighted criterion,
written out here row by row (not through the normal equations ``pda_fd`` forms).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import pytest
from skfda.representation.basis import FDataBasis

import mocapfda.rfda as rf
from crosscheck.rbridge import r_status

FDA_OK, FDA_WHY = r_status(require_fda=True)


def live(test: Any) -> Any:
    """A live test: runs R (CI has it; MOCAPFDA_REQUIRE_LIVE_R turns the skip into a failure)."""
    for mark in (
        pytest.mark.live_r,
        pytest.mark.skipif(not FDA_OK, reason=f"R package fda not available: {FDA_WHY}"),
        pytest.mark.filterwarnings("ignore::DeprecationWarning"),
    ):
        test = mark(test)
    return test


# the constructed curves and weights, in R; Python rebuilds the same objects from X's coefficients
_SETUP = """
  rg <- c(0, 1); t <- seq(0, 1, len = 201); xb <- create.bspline.basis(rg, 30, 6)
  N <- 6
  Y <- sapply(1:N, function(i) 1 + 0.5 * i * t + sin(2 * pi * t + i) + 0.2 * cos(6 * t * i))
  X <- smooth.basis(t, Y, xb)$fd
  X2 <- smooth.basis(t, sapply(1:N, function(i) cos(3 * pi * t * (1 + 0.1 * i)) + 0.3 * t^2), xb)$fd
  cb <- create.constant.basis(rg); wb <- create.bspline.basis(rg, 5)
  u <- list(fd(matrix(1, 1, N), cb), fd(rbind(rep(0, N), rep(1, N)), create.monomial.basis(rg, 2)))
  a <- list(fdPar(fd(0, cb)), fdPar(fd(matrix(0, 5, 1), wb), 2, 1e-3))
  b <- list(fdPar(fd(matrix(0, 5, 1), wb), 2, 1e-4), fdPar(fd(matrix(0, 5, 1), wb)), fdPar(fd(0, cb)))
  cp <- fdPar(fd(0, cb)); bc <- list(cp, cp)  # constant weights: one curve identifies them
  # named: rbridge hands an unnamed R list of arrays back empty
  coefs <- function(l) setNames(lapply(l, function(p) as.numeric(p$fd$coefs)), paste0("w", seq_along(l)))
"""


def _r(body: str) -> Any:
    from crosscheck.rbridge import get_session

    return get_session().function("function() {" + _SETUP + body + "}")()


def _py_setup(xc: Any, x2c: Any | None = None) -> dict[str, Any]:
    rg = (0.0, 1.0)
    xb = rf.create_bspline_basis(rg, 30, 6)
    cb, wb = rf.create_constant_basis(rg), rf.create_bspline_basis(rg, 5)
    n = 6
    out = {
        "X": rf.fd(np.asarray(xc), xb),
        "u": [rf.fd(np.ones((1, n)), cb), rf.fd(np.vstack([np.zeros(n), np.ones(n)]), rf.create_monomial_basis(rg, 2))],
        "a": [rf.fdpar(cb), rf.fdpar(wb, 2, 1e-3)],
        "b": [rf.fdpar(wb, 2, 1e-4), rf.fdpar(wb), rf.fdpar(cb)],
        "cb": cb,
        "wb": wb,
    }
    if x2c is not None:
        out["X2"] = rf.fd(np.asarray(x2c), xb)
    return out


def _ws(named: Any) -> list[np.ndarray]:
    """R's ``coefs(list)`` (named w1, w2, ...) in order."""
    return [np.asarray(named[f"w{k + 1}"], dtype=float) for k in range(len(named))]


def _c(w: Any) -> np.ndarray:
    return np.asarray(rf.coefs_to_r(w), dtype=float).ravel()


def _close(ours: Any, theirs: Any, tol: float = 1e-10) -> float:
    ours, theirs = np.asarray(ours, dtype=float).ravel(), np.asarray(theirs, dtype=float).ravel()
    rel = float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))
    assert rel < tol, rel
    if os.environ.get("PDA_PRINT"):
        print(f"rel {rel:.2g}")
    return rel


def _r_error(call: str) -> str:
    """R's error message for a pda.fd call on the constructed objects ('' if it ran)."""
    out = _r(f'msg <- tryCatch({{ {call}; "" }}, error = function(e) conditionMessage(e)); msg')
    return str(np.asarray(out).ravel()[0])


# ---------------------------------------------------------------- an independent solve


def _lstsq_pda(
    xs: list[Any],
    terms: list[tuple[str, Any, Any]],
    ivar: int,
    order: int,
    nfine: int,
) -> list[np.ndarray]:
    """The minimiser of mean_i sum_t trapezoid(t) (L x_i)(t)^2 + penalties, by lstsq on stacked rows.

    ``terms``: ``("b", (var, j), par_or_fixed_fd)`` or ``("a", ufd, par_or_fixed_fd)``; a fixed weight is
    an FDataBasis. One row per (time, curve), scaled by sqrt(trapezoid weight / ncurve); each penalised
    weight adds the rows sqrt(lambda) R^(1/2) (R^(1/2) from eigh of the penalty matrix).
    """
    lo, hi = (float(v) for v in xs[0].basis.domain_range[0])
    tx = np.linspace(lo, hi, nfine)
    ncurve = xs[0].n_samples
    tw = np.full(nfine, (hi - lo) / (nfine - 1))
    tw[[0, -1]] /= 2
    scale = np.sqrt(np.repeat(tw, ncurve) / ncurve)  # rows ordered (time, curve)

    def vals(f: Any, deriv: int = 0) -> np.ndarray:
        v = np.asarray(rf.eval_fd(tx, f, deriv)).reshape(nfine, -1)
        return np.broadcast_to(v, (nfine, ncurve))

    response = vals(xs[ivar], order).ravel()
    blocks, pens = [], []
    for kind, what, w in terms:
        z = vals(xs[what[0]], what[1]) if kind == "b" else -vals(what)
        if isinstance(w, rf.FdPar):
            phi = rf.basis_matrix(w.basis, tx)
            blocks.append((phi[:, None, :] * z[:, :, None]).reshape(nfine * ncurve, -1))
            pens.append(w)
        else:
            response = response + (vals(w.fd if isinstance(w, rf.FixedWeight) else w) * z).ravel()
    design = np.hstack(blocks) * scale[:, None]
    rows = [design]
    rhs = [-response * scale]
    start = 0
    for p, blk in zip(pens, blocks, strict=True):
        k = blk.shape[1]
        if p.lambda_ > 0:
            ev, vec = np.linalg.eigh(rf.eval_penalty(p.basis, p.lfd, inprod="r"))
            half = (vec * np.sqrt(np.clip(ev, 0, None))).T * np.sqrt(p.lambda_)
            pad = np.zeros((k, design.shape[1]))
            pad[:, start : start + k] = half
            rows.append(pad)
            rhs.append(np.zeros(k))
        start += k
    sol = np.linalg.lstsq(np.vstack(rows), np.concatenate(rhs), rcond=None)[0]
    out, start = [], 0
    for blk in blocks:
        out.append(sol[start : start + blk.shape[1]])
        start += blk.shape[1]
    return out


# ---------------------------------------------------------------- one variable, live


@live
@pytest.mark.parametrize("nested", [False, True])
def test_one_variable_forcing_matches_r(nested: bool) -> None:
    o = _r("""
      r <- pda.fd(X, b, a, u)
      list(X = X$coefs, b = coefs(r$bwtlist), a = coefs(r$awtlist), res = r$resfdlist[[1]]$coefs)
    """)
    s = _py_setup(o["X"])
    awt, ufd = ([s["a"]], [s["u"]]) if nested else (s["a"], s["u"])  # R's list(list(...)) form
    res = rf.pda_fd(s["X"], s["b"], awt, ufd, inprod="r")
    # R's trapezoid normal equations and Cholesky solve: measured at most 6.7e-14
    for j in range(3):
        _close(_c(res.bwtlist[j]), _ws(o["b"])[j])
    for k in range(2):
        _close(_c(res.awtlist[k]), _ws(o["a"])[k])
    _close(rf.coefs_to_r(res.resfdlist[0]), o["res"])
    assert len(res.awtlist) == 2 and isinstance(res.awtlist[0], FDataBasis)


@live
def test_fixed_weights_reproduce_the_free_fit_where_r_stops_or_errs() -> None:
    # holding one weight at R's free estimate must leave the others at theirs (the free optimum is
    # stationary in the remaining weights): a known answer that R itself does not reach
    o = _r("""
      r <- pda.fd(X, b, a, u)
      list(X = X$coefs, b = coefs(r$bwtlist), a = coefs(r$awtlist))
    """)
    s = _py_setup(o["X"])
    cb, wb = s["cb"], s["wb"]
    held_b = rf.fixed_weight(rf.fd(np.asarray(_ws(o["b"])[1]).reshape(-1, 1), wb))
    res = rf.pda_fd(s["X"], [s["b"][0], held_b, s["b"][2]], s["a"], s["u"], inprod="r")
    for j in (0, 2):
        _close(_c(res.bwtlist[j]), _ws(o["b"])[j], 1e-9)
    for k in range(2):
        _close(_c(res.awtlist[k]), _ws(o["a"])[k], 1e-9)
    assert res.bwtlist[1] is held_b.fd
    held_a = rf.fixed_weight(rf.fd(np.asarray(_ws(o["a"])[0]).reshape(1, 1), cb))
    res = rf.pda_fd(s["X"], s["b"], [held_a, s["a"][1]], s["u"], inprod="r")
    for j in range(3):
        _close(_c(res.bwtlist[j]), _ws(o["b"])[j], 1e-9)
    _close(_c(res.awtlist[1]), _ws(o["a"])[1], 1e-9)
    # R on the same problems (measured): a fixed middle weight writes its products into the previous
    # weight's rows, a fixed first weight has no rows to write into, a fixed forcing weight is handed to
    # trapzmat as a basis object
    fix_b2 = "bf <- b; bf[[2]] <- fdPar(r$bwtlist[[2]]$fd, estimate = FALSE); pda.fd(X, bf, a, u)"
    fix_b1 = "bf <- b; bf[[1]] <- fdPar(r$bwtlist[[1]]$fd, estimate = FALSE); pda.fd(X, bf, a, u)"
    fix_a1 = "af <- a; af[[1]] <- fdPar(r$awtlist[[1]]$fd, estimate = FALSE); pda.fd(X, b, af, u)"
    free = "r <- pda.fd(X, b, a, u); "
    assert _r_error(free + fix_b2) == "Argument not symmetric."
    assert "bbasismatij1" in _r_error(free + fix_b1)
    assert _r_error(free + fix_a1) == "X and Y do not have same number of rows."


@live
def test_one_variable_cases_r_cannot_run_against_lstsq() -> None:
    o = _r("list(X = X$coefs)")
    s = _py_setup(o["X"])
    x, a, b, u, wb = s["X"], s["a"], s["b"], s["u"], s["wb"]
    # order 0 with forcing (R's pointwise linear model x = a_1 u_1 + a_2 u_2): R stops
    assert _r_error("pda.fd(X, NULL, a, u)") == "invalid argument type"
    res = rf.pda_fd(x, [], a, u, inprod="r")
    want = _lstsq_pda([x], [("a", u[0], a[0]), ("a", u[1], a[1])], 0, 0, 501)
    for k in range(2):
        _close(_c(res.awtlist[k]), want[k], 1e-8)
    # a forcing function with one curve for all six: R recycles it in the fit, then its residuals stop
    one = rf.fd(np.ones((1, 1)), s["cb"])
    assert _r_error("pda.fd(X, b, a, list(fd(1, cb), u[[2]]))") == "non-conformable arrays"
    res1 = rf.pda_fd(x, b, a, [one, u[1]], inprod="r")
    res6 = rf.pda_fd(x, b, a, u, inprod="r")
    for w1, w6 in zip(res1.bwtlist + res1.awtlist, res6.bwtlist + res6.awtlist, strict=True):
        _close(_c(w1), _c(w6), 1e-12)
    # fixed first and middle weights, and one without a term (None), against the row-by-row solve
    fixed = rf.fixed_weight(rf.fd(np.linspace(1, 3, 5).reshape(-1, 1), wb))
    res = rf.pda_fd(x, [fixed, None, b[2]], a, u, inprod="r")
    want = _lstsq_pda([x], [("a", u[0], a[0]), ("a", u[1], a[1]), ("b", (0, 0), fixed), ("b", (0, 2), b[2])], 0, 3, 501)
    got = [_c(res.awtlist[0]), _c(res.awtlist[1]), _c(res.bwtlist[2])]
    for g, w in zip(got, [want[0], want[1], want[2]], strict=True):
        _close(g, w, 1e-7)
    assert res.bwtlist[1] is None


# ---------------------------------------------------------------- several variables


@live
def test_two_variables_with_forcing_one_curve_match_r() -> None:
    # one curve each: the case R's multivariable forcing code runs (each equation with the same
    # forcing functions, which its u-x products assume)
    o = _r("""
      u1 <- lapply(u, function(f) f[1]); bb <- list(list(bc, bc), list(bc, bc))
      r <- pda.fd(list(X[1], X2[1]), bb, list(bc, bc), list(u1, u1))
      list(X = X$coefs, X2 = X2$coefs,
           b = setNames(lapply(1:8, function(k) { i <- (k - 1) %/% 4 + 1; v <- ((k - 1) %/% 2) %% 2 + 1;
                                j <- (k - 1) %% 2 + 1; as.numeric(r$bwtlist[[i]][[v]][[j]]$fd$coefs) }),
                        paste0("w", 1:8)),
           a = setNames(lapply(1:4, function(k) as.numeric(r$awtlist[[(k - 1) %/% 2 + 1]][[(k - 1) %% 2 + 1]]$fd$coefs)),
                        paste0("w", 1:4)),
           r1 = r$resfdlist[[1]]$coefs, r2 = r$resfdlist[[2]]$coefs)
    """)
    s = _py_setup(o["X"], o["X2"])
    bc = [rf.fdpar(s["cb"]), rf.fdpar(s["cb"])]
    u1 = [f[0] for f in s["u"]]
    res = rf.pda_fd([s["X"][0], s["X2"][0]], [[bc, bc], [bc, bc]], [bc, bc], [u1, u1], inprod="r")
    mine_b = [_c(res.bwtlist[i][v][j]) for i in range(2) for v in range(2) for j in range(2)]
    mine_a = [_c(res.awtlist[i][k]) for i in range(2) for k in range(2)]
    # R's LU solve of the same normal equations: measured 3e-14
    for got, want in zip(mine_b + mine_a, _ws(o["b"]) + _ws(o["a"]), strict=True):
        _close(got, want)
    # one curve fits almost exactly: the residual is ~5e3 times smaller than the D^2 x it cancels, so the
    # weights' rounding shows 5e3-fold there (measured 6.3e-10 of the residual's size)
    _close(rf.coefs_to_r(res.resfdlist[0]), o["r1"], 5e-9)
    _close(rf.coefs_to_r(res.resfdlist[1]), o["r2"], 5e-9)


@live
def test_two_variables_r_cannot_fit_against_lstsq() -> None:
    o = _r("""
      bb <- list(list(b[1:2], b[1:2]), list(b[1:2], b[1:2]))
      msg <- tryCatch({ pda.fd(list(X, X2), bb, list(a, a), list(u, u)); "" }, error = function(e) conditionMessage(e))
      # unequal orders: equation 1 of order 2, equation 2 of order 1; R runs it (and indexes its
      # products with the last equation's order)
      bu <- list(list(b[1:2], b[1:1]), list(b[1:1], b[1:1]))
      ru <- pda.fd(list(X, X2), bu)
      list(X = X$coefs, X2 = X2$coefs, msg = msg, u11 = as.numeric(ru$bwtlist[[1]][[1]][[2]]$fd$coefs))
    """)
    assert str(np.asarray(o["msg"]).ravel()[0]) == "non-conformable arrays"  # several curves with forcing
    s = _py_setup(o["X"], o["X2"])
    x, x2, a, u, b = s["X"], s["X2"], s["a"], s["u"], s["b"]
    b2 = b[:2]
    res = rf.pda_fd([x, x2], [[b2, b2], [b2, b2]], [a, a], [u, u], inprod="r")
    terms = [("a", u[0], a[0]), ("a", u[1], a[1])] + [("b", (v, j), b[j]) for v in range(2) for j in range(2)]
    for ivar in range(2):
        want = _lstsq_pda([x, x2], terms, ivar, 2, 501)
        got = [_c(res.awtlist[ivar][k]) for k in range(2)]
        got += [_c(res.bwtlist[ivar][v][j]) for v in range(2) for j in range(2)]
        for g, w in zip(got, want, strict=True):
            _close(g, w, 1e-7)
    # unequal orders
    res = rf.pda_fd([x, x2], [[b[:2], b[:1]], [b[:1], b[:1]]], inprod="r")
    want0 = _lstsq_pda([x, x2], [("b", (0, 0), b[0]), ("b", (0, 1), b[1]), ("b", (1, 0), b[0])], 0, 2, 501)
    want1 = _lstsq_pda([x, x2], [("b", (0, 0), b[0]), ("b", (1, 0), b[0])], 1, 1, 501)
    for g, w in zip([_c(res.bwtlist[0][0][0]), _c(res.bwtlist[0][0][1]), _c(res.bwtlist[0][1][0])], want0, strict=True):
        _close(g, w, 1e-7)
    for g, w in zip([_c(res.bwtlist[1][0][0]), _c(res.bwtlist[1][1][0])], want1, strict=True):
        _close(g, w, 1e-7)
    # R's answer for the weight of Dx_1 in equation 1 is not the minimiser (measured: off by 3 of its size)
    assert np.max(np.abs(np.asarray(o["u11"]) - want0[1])) > 0.1 * np.max(np.abs(want0[1]))


# ---------------------------------------------------------------- odesolv


_ODE = """function(eps, ys) {
  rg <- c(0, 10); wb <- create.bspline.basis(rg, 13)
  w0 <- fd(matrix(4 + sin(seq(0, 3, len = 13)), 13, 1), wb)
  w1 <- fd(matrix(0.1 * cos(seq(0, 5, len = 13)), 13, 1), wb)
  w2 <- fd(matrix(0.3, 13, 1), wb)
  invisible(capture.output(o <- odesolv(list(fdPar(w0), fdPar(w1), fdPar(w2)), ys, EPS = eps, MAXSTP = 1e5)))
  list(tp = o[[1]], yp = o[[2]], w = cbind(w0$coefs, w1$coefs, w2$coefs))
}"""


@live
@pytest.mark.parametrize(
    "ystart",
    [np.diag([1.0, 2.0, 0.5]), np.array([[1.0, 0.0], [0.0, -1.0], [0.3, 2.0]])],
    ids=["diagonal", "two-full-columns"],
)
def test_odesolv_takes_rs_steps(ystart: np.ndarray) -> None:
    # a third-order equation with varying weights on [0, 10], EPS 1e-4 (R 1.7 s): the diagonal start has
    # entries below 1e-10, so R's recycled error scales on rejected steps are exercised
    from crosscheck.rbridge import get_session

    r = get_session().function(_ODE)(1e-4, ystart)
    wb = rf.create_bspline_basis((0, 10), 13)
    w = np.asarray(r["w"])
    res = rf.odesolv([rf.fd(w[:, j : j + 1], wb) for j in range(3)], ystart, EPS=1e-4, MAXSTP=100000)
    tp = np.asarray(r["tp"]).ravel()
    yp = np.asarray(r["yp"]).reshape(res.yp.shape[0], res.yp.shape[1], -1, order="F")
    # the same accepted steps (618 for the diagonal start), times to 7e-14 of the range, values to 1e-14
    assert res.tp.shape == tp.shape and tp.size > 100
    np.testing.assert_allclose(res.tp, tp, rtol=0, atol=1e-12 * 10)
    np.testing.assert_allclose(res.yp, yp, rtol=0, atol=1e-10 * np.abs(yp).max())
    assert res.tp[0] == 0.0 and res.tp[-1] == 10.0


def test_odesolv_known_solution_and_bad_input() -> None:
    # D^2 u = -u: from (1, 0) the solution is cos t, its derivative -sin t
    const = rf.create_constant_basis((0, 2 * np.pi))
    bw = [rf.fd([[1.0]], const), rf.fd([[0.0]], const)]
    # R's sixth-stage coefficient 575/512 (Cash-Karp: 175/512) makes R's solution far less accurate than
    # EPS: 1423 steps at EPS 1e-6 and 6.3e-3 off cos t at the end, in R as here (measured)
    tp, yp = rf.odesolv(bw, eps=1e-6, maxstp=5000)
    assert tp.size == 1423 and 1e-3 < np.max(np.abs(yp[0, 0] - np.cos(tp))) < 1e-2
    tp, yp = rf.odesolv(bw, eps=1e-6, cash_karp=True)  # the published pair: 23 steps, 3.6e-6
    assert np.max(np.abs(yp[0, 0] - np.cos(tp))) < 1e-5 and np.max(np.abs(yp[1, 0] + np.sin(tp))) < 1e-5
    assert np.max(np.abs(yp[0, 1] - np.sin(tp))) < 1e-5  # the identity start: second column from (0, 1)
    with pytest.raises(ValueError, match="incorrect dimensions"):
        rf.odesolv(bw, np.eye(3))
    with pytest.raises(TypeError, match="FdPar carries no coefficients"):
        rf.odesolv([rf.fdpar(const), rf.fdpar(const)])
    with pytest.raises(ValueError, match="raise maxstp"):
        rf.odesolv(bw, maxstp=3)
    with pytest.raises(ValueError, match="eps must be"):
        rf.odesolv(bw, eps=0)
    with pytest.raises(ValueError, match="ranges must agree"):
        rf.odesolv([bw[0], rf.fd([[0.0]], rf.create_constant_basis((0, 1)))])
    with pytest.raises(TypeError, match="non-empty list"):
        rf.odesolv([])


def test_pda_fd_forcing_bad_input() -> None:
    t = np.linspace(0, 1, 101)
    b = rf.create_bspline_basis((0, 1), 20, 6)
    x = rf.fd(rf.project_basis(np.column_stack([np.sin(6 * t), np.cos(5 * t), t]), t, b), b)
    const = rf.create_constant_basis((0, 1))
    one = rf.fd(np.ones((1, 3)), const)
    with pytest.raises(ValueError, match="give both ufdlist"):
        rf.pda_fd(x, [const], ufdlist=[one])
    with pytest.raises(ValueError, match="AWTLIST is incorrect"):
        rf.pda_fd(x, [const], [const, const], [one])
    with pytest.raises(ValueError, match="URANGE"):
        rf.pda_fd(x, [const], [const], [rf.fd(np.ones((1, 3)), rf.create_constant_basis((0, 2)))])
    with pytest.raises(ValueError, match="one forcing curve per curve"):
        rf.pda_fd(x, [const], [const], [rf.fd(np.ones((1, 2)), const)])
    with pytest.raises(TypeError, match="not a functional data object"):
        rf.pda_fd(x, [const], [const], ["u"])
    with pytest.raises(ValueError, match="Number of equations to solve"):
        rf.pda_fd(x, [rf.fixed_weight(rf.fd([[1.0]], const))])
    with pytest.raises(ValueError, match="no coefficient functions"):
        rf.pda_fd(x, [], [], [])
    with pytest.raises(ValueError, match="one curve"):
        rf.fixed_weight(one)
    with pytest.raises(ValueError, match="UFDLIST does not match"):
        rf.pda_fd([x, x], [[[const], [const]], [[const], [const]]], [[const]], [[one]])
    with pytest.raises(ValueError, match="both be lists or both None"):
        rf.pda_fd([x, x], [[[const], [const]], [[const], [const]]], [[const], None], [[one], [one]])


# ---------------------------------------------------------------- demo/handwrit.R from difeorder <- 3


@live
def test_handwrit_demo_stops_in_r_at_mean_of_an_fd() -> None:
    # R's full run stops after the X coordinate's PDA: mean(resfd) is mean.default of a list (fda exports
    # mean.fd without registering it), NA with a warning, and eval.fd(fdatime, NA) then says NA$basis is
    # "$ operator is invalid for atomic vectors"; shown here on a small fd, and the demo has those lines
    from crosscheck.demos import handwrit
    from crosscheck.rbridge import get_session

    out = get_session().function("""function() {
      f <- fd(matrix(1:10, 5, 2), create.bspline.basis(c(0, 1), 5))
      w <- ""; m <- withCallingHandlers(mean(f), warning = function(e) { w <<- conditionMessage(e); invokeRestart("muffleWarning") })
      msg <- tryCatch({ eval.fd(seq(0, 1, len = 5), m); "" }, error = function(e) conditionMessage(e))
      text <- paste(readLines(system.file("demo", "handwrit.R", package = "fda")), collapse = "\\n")
      list(na = is.na(m), warning = w, msg = msg, swap = grepl("resmeanfd  <- mean(resfd)\\nresmeanvec <- eval.fd(fdatime, resmeanfd)", text, fixed = TRUE))
    }""")()
    assert bool(np.asarray(out["na"]).ravel()[0])
    assert str(np.asarray(out["warning"]).ravel()[0]) == "argument is not numeric or logical: returning NA"
    assert str(np.asarray(out["msg"]).ravel()[0]) == handwrit.R_ERROR
    assert bool(np.asarray(out["swap"]).ravel()[0])
    assert list(handwrit.R_REPLACE_PDA) == ["resmeanfd  <- mean(resfd)"]


@pytest.fixture(scope="module")
def r_handwrit_small() -> dict[str, Any]:
    """R's original demo run lighter, to its end (both coordinates): the first 5 scripts and 206 order-7
    B-splines for the smooth instead of 20 and 1406, every other line and setting the demo's (the swaps:
    ``handwrit.r_replace_small``). 30 s of R (measured wall; at the demo's size R's four pda.fd calls take
    42-60 s each, 96 % of it smoothing the residuals on 1406 B-splines at 7030 points: Rprof)."""
    from crosscheck.demos import handwrit, run_r_demo

    r, err = run_r_demo("handwrit", handwrit.R_RESULTS_XY, handwrit.r_replace_small())
    assert err == ""  # R ran the whole demo with the mean.fd swap
    return r


def _small_data() -> dict[str, Any]:
    from crosscheck.demos import handwrit

    return {"handwrit": handwrit.load_data()["handwrit"][:, : handwrit.SMALL_SCRIPTS]}


def _first_from_r(r: dict[str, Any]) -> dict[str, Any]:
    """The first part's objects as R computed them (the smooth handed over), and R's X and Y curves."""
    from crosscheck.demos import handwrit

    nb, n = handwrit.SMALL_NBASIS, handwrit.SMALL_SCRIPTS
    basis = rf.create_bspline_basis((0.0, 2300.0), nb, 7)
    first = {
        "fdafd": rf.fd(np.asarray(r["fdafd"]).reshape(nb, n, 2, order="F"), basis),
        "fdapar": rf.fdpar(basis, 5, 1e8),
        "cycle": np.arange(0, 2300 + 1, 119.0),
        "featureindex": np.array([3, 5, 7, 10, 13, 16, 19]) - 1,
        **{k: np.asarray(r[k]) for k in ("fdameanmat", "D1fdameanmat", "D2fdameanmat", "D3fdameanmat")},
    }
    return first | {"curves": tuple(rf.fd(np.asarray(r[k]).reshape(nb, n), basis) for k in ("fdafdX", "fdafdY"))}


# the compared quantities: the X section's (keys ending _X, and R's X names) and the Y section's
_PDA_KEYS = ("MSY_X", "RSQ_X", "bestwtlist_X", "aestwtlist_X", "resfd_X", "b2vecX", "umatx", "Dumatx", "D2umatx")
_PDA_KEYS += ("MSY", "RSQ", "bestwtlist", "aestwtlist", "resfd", "b2vecY", "umaty", "Dumaty", "D2umaty")


def _compare_pda(py: dict[str, Any], r: dict[str, Any], tol: float) -> None:
    for key in _PDA_KEYS:
        _close(py[key], r[key], tol)
    for name in ("X", "Y"):  # odesolv at the demo's EPS 1e-4: R's accepted steps, one by one
        t_r = np.asarray(r[f"t{name}"]).ravel()
        assert py[f"t{name}"].shape == t_r.shape and t_r.size > 3000
        _close(py[f"t{name}"], t_r, tol)
        _close(py[f"y{name}"], np.asarray(r[f"y{name}"]).reshape(py[f"y{name}"].shape, order="F"), tol)
    _close(py["xhat"][:, -1], r["xhat"], tol)  # R keeps the last script's lsfit
    _close(py["yhat"][:, -1], r["yhat"], tol)
    # the comparisons could fail: the 125-B-spline weights vary and fit better than constant ones
    assert 0.1 < float(np.asarray(r["RSQ"]).ravel()[0]) < 1 and 0.1 < float(np.asarray(r["RSQ_X"]).ravel()[0]) < 1
    assert np.ptp(py["b2vecY"]) > 0.1 * np.max(np.abs(py["b2vecY"]))


@pytest.mark.slow  # R's lighter demo 30 s (the fixture, shared), the port from R's curves 6 s (measured wall)
@live
def test_handwrit_demo_pda_part_on_r_curves(r_handwrit_small: dict[str, Any]) -> None:
    """Both coordinates' PDA, odesolv and lsfit from R's own smooths (5 scripts, 206 B-splines).

    Measured: weights 3.8e-12 (X) and 5.1e-13 (Y), forcing weights 1.4e-11 and 4.2e-12, residuals 3.1e-12
    and 3.9e-13, MSY and RSQ within 2.5e-14, odesolv's 3717 and 3936 steps' times 7.3e-12 and 2.0e-12,
    solutions 8.5e-11 (X) and 1.7e-11 (Y; rounding grows over the steps, hence 1e-9), umat and its
    derivatives up to 5.6e-11 (X) and 5.8e-12 (Y), the lsfit 3.5e-12 and 3.4e-11. Once at the demo's
    1406 B-splines with these 5 scripts (R's demo 6 min, not run for time), Y measured: weights 2.0e-11,
    forcing weights 9.4e-11, residuals 5.5e-10, MSY 4.3e-12, RSQ 1.7e-13, odesolv's 3864 steps 2.0e-11
    and solutions 2.5e-10, umat 1.2e-10, the lsfit 8.4e-11 (X: weights 9.1e-11, residuals 2.3e-9,
    solutions 1.6e-9). At the demo's size (20 scripts, 1406
    B-splines; R 4 min, not run for time) the X section measured: weights 3.3e-11, forcing weights
    1.8e-10, residuals 1.3e-9, odesolv's 3534 steps 1.5e-8 (D^3 x of 1406 order-7 B-splines is a
    cancelling sum: R's eval.fd and ours differ there by 4.0e-10).
    """
    from crosscheck.demos import handwrit

    r = r_handwrit_small
    first = _first_from_r(r)
    py = handwrit.run_pda(_small_data(), first, curves=first.pop("curves"))
    _compare_pda(py, r, 1e-9)
    assert len(py["figures"]) == 2 * (5 + handwrit.SMALL_SCRIPTS) + 1


@pytest.mark.slow  # shares R's run (r_handwrit_small); the port's whole run 9 s (measured wall)
@live
def test_handwrit_demo_pda_part_run_whole(r_handwrit_small: dict[str, Any]) -> None:
    """The port's whole demo (its own smooths) against R's, both lighter alike (5 scripts, 206 B-splines).

    Measured: the smooth 4.1e-12, and carried through the PDA's derivatives: weights 6.1e-10 (X) and
    2.2e-10 (Y), residuals 3.4e-10, MSY 2.1e-10, odesolv's steps 1.0e-10 and solutions 4.1e-10 (X) and
    9.4e-10 (Y), umat and its derivatives up to 4.9e-10, the lsfit 6.6e-11. At the demo's
    size (cond 2.5e12, the smooth 4.4e-4 off R's: tests/test_rfda_demos3.py) the X section measured MSY
    0.43 %, RSQ 0.26 %, the weights 0.41 % (R 4 min, not run for time).
    """
    from crosscheck.demos import handwrit

    r = r_handwrit_small
    py = handwrit.run(_small_data(), pda=True, nbasis=handwrit.SMALL_NBASIS)
    _close(py["fdafd"], r["fdafd"], 1e-10)
    _compare_pda(py, r, 1e-8)


@live
@pytest.mark.parametrize("coordinate", [1, 2])
def test_forcing_on_handwriting_matches_r(coordinate: int) -> None:
    # handwrit's first 5 scripts on 60 order-6 B-splines (seconds, as handwrit.pda.R), the handwrit.R
    # equation: third order, forced by a constant and by time, weights on 11 B-splines with lambda 1e-8
    from crosscheck.rbridge import get_session

    o = get_session().function("""function(k) {
      fdatime <- seq(0, 2.3, len = 1401); rg <- c(0, 2.3)
      X <- smooth.basis(fdatime, handwrit[, 1:5, k], create.bspline.basis(rg, 60, 6))$fd
      cb <- create.constant.basis(rg)
      u <- list(fd(matrix(1, 1, 5), cb), fd(rbind(rep(0, 5), rep(1, 5)), create.monomial.basis(rg, 2)))
      a <- list(fdPar(fd(1, cb)), fdPar(fd(1, cb)))
      p <- fdPar(fd(matrix(0, 11, 1), create.bspline.basis(rg, 11)), 1, 1e-8)
      r <- pda.fd(list(X), list(p, p, p), a, u)
      list(X = X$coefs, b = sapply(r$bwtlist, function(q) q$fd$coefs),
           a = sapply(r$awtlist, function(q) q$fd$coefs), res = r$resfdlist[[1]]$coefs)
    }""")(coordinate)
    rg = (0.0, 2.3)
    x = rf.fd(np.asarray(o["X"]), rf.create_bspline_basis(rg, 60, 6))
    cb = rf.create_constant_basis(rg)
    u = [rf.fd(np.ones((1, 5)), cb), rf.fd(np.vstack([np.zeros(5), np.ones(5)]), rf.create_monomial_basis(rg, 2))]
    p = rf.fdpar(rf.create_bspline_basis(rg, 11), 1, 1e-8)
    res = rf.pda_fd([x], [p, p, p], [rf.fdpar(cb), rf.fdpar(cb)], u, inprod="r")
    # measured: weights 2.1e-13, forcing weights 6.5e-13, residuals 4.3e-14
    _close(np.column_stack([_c(w) for w in res.bwtlist]), o["b"])
    _close(np.concatenate([_c(w) for w in res.awtlist]), o["a"])
    _close(rf.coefs_to_r(res.resfdlist[0]), o["res"])
