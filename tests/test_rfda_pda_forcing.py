"""``pda_fd`` with forcing functions and fixed weights, and ``odesolv``: live against R fda 6.3.0 and
against an independent least-squares solve.

The curves are constructed in R (levels, drifts and oscillations, no randomness) and their coefficients
handed to Python, so both sides fit the same curves. Where R's own code does not compute its documented
criterion (fixed weights, several variables with forcing and several curves, order 0), the test shows
R's error and checks ours against ``numpy.linalg.lstsq`` on the same trapezoid-weighted criterion,
written out here row by row (not through the normal equations ``pda_fd`` forms).
"""

from __future__ import annotations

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
  X2 <- smooth.basis(t, Y^2 / 4, xb)$fd
  cb <- create.constant.basis(rg); wb <- create.bspline.basis(rg, 5)
  u <- list(fd(matrix(1, 1, N), cb), fd(rbind(rep(0, N), rep(1, N)), create.monomial.basis(rg, 2)))
  a <- list(fdPar(fd(0, cb)), fdPar(fd(matrix(0, 5, 1), wb), 2, 1e-3))
  b <- list(fdPar(fd(matrix(0, 5, 1), wb), 2, 1e-4), fdPar(fd(matrix(0, 5, 1), wb)), fdPar(fd(0, cb)))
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
    # R's trapezoid normal equations and Cholesky solve: measured 2e-13 (weights), 1e-13 (residuals)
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
