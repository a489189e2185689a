"""R fda 6.3.0's ``pda.fd``: principal differential analysis (weights of a linear ODE fitted to curves).

For one variable, the weights ``b_j(t)`` of ``L x = D^m x + sum_j b_j D^(j-1) x``
minimise ``integral mean_i (L x_i)^2 + sum_j lambda_j integral (L_j b_j)^2``;
for several variables each equation ``ivar`` has weights ``b_(ivar, i2, j)`` on
every variable's derivatives. As R, the integrals are trapezoid sums on an
equally spaced grid of ``max(nfine, 5 nbasmax)`` points (R's ``trapzmat``) and
the normal equations are solved directly.

Not ported: forcing functions (R's ``awtlist`` / ``ufdlist``) and weights held
fixed (``estimate = FALSE``); both are refused with a message.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from ._bases import basis_matrix, domain_of
from ._fdops import eval_fd, eval_penalty
from ._fdpar import FdPar, as_fdpar
from ._layout import fd_from_r, split_basis
from ._monsmooth import no_penmat
from ._smooth import smooth_basis

__all__ = ["PdaFd", "pda_fd"]

Weight = FdPar | Basis | FDataBasis | None


@dataclass(frozen=True)
class PdaFd:
    """R's ``pda.fd`` list.

    Attributes
    ----------
    bwtlist : list
        The estimated weight functions in the structure passed in: for one
        variable ``bwtlist[j]`` (weight of ``D^j x``, 0-based), for several
        ``bwtlist[ivar][i2][j]``; each a one-curve FDataBasis (R returns
        fdPar objects holding them) or ``None`` where ``None`` was passed.
    resfdlist : list of FDataBasis
        Residual functions ``L x`` of each variable, smoothed in its basis.
    """

    bwtlist: list[object]
    resfdlist: list[FDataBasis]


def _trapz(
    x: NDArray[np.float64], y: NDArray[np.float64], delta: float, wt: NDArray[np.float64]
) -> NDArray[np.float64]:
    """R's ``trapzmat(X, Y, delta, wt)``: X' diag(trapezoid weights * wt) Y."""
    w = wt.copy()
    w[[0, -1]] /= 2
    return np.asarray((x * (w * delta)[:, None]).T @ y)


def _check_x(xfdlist: object) -> list[FDataBasis]:
    items = [xfdlist] if isinstance(xfdlist, FDataBasis) else xfdlist
    if not isinstance(items, (list, tuple)) or not items:
        raise TypeError("xfdlist must be an FDataBasis or a list of them, one per variable (R's XFDLIST)")
    out: list[FDataBasis] = []
    for i, x in enumerate(items):
        if not isinstance(x, FDataBasis):
            raise TypeError(f"xfdlist[{i}] is not a functional data object (an FDataBasis); got {type(x).__name__}")
        _, nvar = split_basis(x)
        if nvar != 1 or isinstance(x.basis, VectorValuedBasis):
            raise ValueError(f"xfdlist[{i}] has several variables; pass one FDataBasis per variable")
        out.append(x)
    rng0, n0 = domain_of(out[0].basis), out[0].n_samples
    for i, x in enumerate(out[1:], start=1):
        if domain_of(x.basis) != rng0:
            raise ValueError(f"xfdlist[{i}] has the range {domain_of(x.basis)}, xfdlist[0] {rng0}; ranges must agree")
        if x.n_samples != n0:
            raise ValueError(
                f"xfdlist[{i}] has {x.n_samples} curves, xfdlist[0] {n0}; every variable needs the same curves"
            )
    return out


def _check_weight(w: object, where: str, xrange: tuple[float, float]) -> FdPar | None:
    if w is None:
        return None
    if not isinstance(w, (FdPar, Basis, FDataBasis)):
        raise TypeError(f"bwtlist{where} must be an FdPar (or a Basis, or None for no term); got {type(w).__name__}")
    par = as_fdpar(w, f"bwtlist{where}")
    no_penmat(par, "pda_fd")
    if domain_of(par.basis) != xrange:
        raise ValueError(f"bwtlist{where} has the range {domain_of(par.basis)}; the curves' range is {xrange}")
    return par


def _order_list(value: object, where: str) -> list[object]:
    if not isinstance(value, (list, tuple)):
        raise TypeError(f"bwtlist{where} must be a list of weights, one per derivative order 0..m-1")
    return list(value)


def pda_fd(
    xfdlist: FDataBasis | Sequence[FDataBasis],
    bwtlist: Sequence[object],
    awtlist: object = None,
    ufdlist: object = None,
    nfine: int = 501,
    inprod: str = "exact",
) -> PdaFd:
    """R's ``pda.fd`` without forcing functions: the weights of ``L x = D^m x + sum b_j D^(j-1) x``.

    Parameters
    ----------
    xfdlist : FDataBasis or list of FDataBasis
        The curves, one FDataBasis per variable (R's ``xfdlist``).
    bwtlist : list
        One variable: ``[w_0, ..., w_(m-1)]``, the weight of ``D^j x`` as an
        FdPar (basis, roughness operator, lambda), a Basis, or ``None`` for no
        term. Several variables: ``bwtlist[ivar][i2]`` is such a list for
        variable ``i2`` in the equation of ``ivar``, every list of the same
        length m.
    awtlist, ufdlist : None
        Forcing functions are not ported; anything but ``None`` is refused.
    nfine : int
        Grid size (raised to 5 x the largest basis size, as R).
    inprod : {"exact", "r"}
        How the weights' penalty matrices are integrated.

    Returns
    -------
    PdaFd

    Examples
    --------
    A harmonic oscillator ``x'' = -(2 pi)^2 x``: the weight of ``x`` is ``(2 pi)^2``.

    >>> from mocapfda.rfda import create_bspline_basis, create_constant_basis, fd, project_basis
    >>> t = np.linspace(0, 1, 201)
    >>> b = create_bspline_basis((0, 1), 40, 6)
    >>> x = fd(project_basis(np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)]), t, b), b)
    >>> const = create_constant_basis((0, 1))
    >>> res = pda_fd(x, [const, const])
    >>> np.round(res.bwtlist[0].coefficients[0, 0] / (2 * np.pi) ** 2, 4), np.round(res.bwtlist[1].coefficients[0, 0], 4)
    (np.float64(1.0), np.float64(-0.0))
    """
    if awtlist is not None or ufdlist is not None:
        raise ValueError(
            "forcing functions (awtlist, ufdlist) are not ported to pda_fd; see docs/porting.md. "
            "Fit the homogeneous equation (awtlist=None, ufdlist=None)"
        )
    xs = _check_x(xfdlist)
    nvar = len(xs)
    xrange = domain_of(xs[0].basis)
    ncurve = xs[0].n_samples
    if nvar == 1:
        # R's univariate call takes the flat list; a nested [[...]] for one variable is accepted as R does
        flat = _order_list(bwtlist, "")
        if flat and isinstance(flat[0], (list, tuple)):
            flat = _order_list(flat[0], "[0]")
            flat = [w[0] if isinstance(w, (list, tuple)) else w for w in flat]
        grid = [[[_check_weight(w, f"[{j}]", xrange) for j, w in enumerate(flat)]]]
    else:
        outer = _order_list(bwtlist, "")
        if len(outer) != nvar:
            raise ValueError(
                f"bwtlist has {len(outer)} entries for {nvar} variables (R: 'Length of BWTLIST is incorrect')"
            )
        grid = []
        for i1, row in enumerate(outer):
            row = _order_list(row, f"[{i1}]")
            if len(row) != nvar:
                raise ValueError(f"bwtlist[{i1}] has {len(row)} entries for {nvar} variables; pass one per variable")
            grid.append(
                [
                    [
                        _check_weight(w, f"[{i1}][{i2}][{j}]", xrange)
                        for j, w in enumerate(_order_list(cell, f"[{i1}][{i2}]"))
                    ]
                    for i2, cell in enumerate(row)
                ]
            )
    orders = {len(cell) for row in grid for cell in row}
    if len(orders) != 1:
        raise ValueError(
            f"the weight lists have lengths {sorted(orders)}; every variable's equation must have the same order m "
            "(R's pda.fd mixes the orders of different variables)"
        )
    m = orders.pop()
    if m == 0:
        raise ValueError("there are no coefficient functions to estimate (bwtlist is empty; R's message)")
    pars = [p for row in grid for cell in row for p in cell if p is not None]
    nbasmax = max([x.basis.n_basis for x in xs] + [p.basis.n_basis for p in pars])
    if isinstance(nfine, bool) or not isinstance(nfine, (int, np.integer)) or nfine < 2:
        raise ValueError(f"nfine must be an integer >= 2 (grid points); got {nfine!r}")
    nfine = max(int(nfine), 5 * nbasmax)
    deltax = (xrange[1] - xrange[0]) / (nfine - 1)
    tx = xrange[0] + np.arange(nfine) * deltax  # R's seq(lo, hi, deltax)
    # derivative values, (nvar, m + 1, nfine, ncurve)
    yarr = np.stack(
        [np.stack([np.asarray(eval_fd(tx, x, j)).reshape(nfine, ncurve) for j in range(m + 1)]) for x in xs]
    )

    def yprod(i1: int, j1: int, i2: int, j2: int) -> NDArray[np.float64]:
        return np.asarray(np.mean(yarr[i1, j1] * yarr[i2, j2], axis=1))

    onesn = np.ones(nfine)
    out_grid: list[list[list[FDataBasis | None]]] = []
    for ivar in range(nvar):
        row = grid[ivar]
        terms = [(i, j, p) for i, cell in enumerate(row) for j, p in enumerate(cell) if p is not None]
        if not terms:
            raise ValueError(f"the equation of variable {ivar} has no weights to estimate (every entry is None)")
        mats = [basis_matrix(p.basis, tx) for _, _, p in terms]
        sizes = [p.basis.n_basis for _, _, p in terms]
        starts = np.concatenate([[0], np.cumsum(sizes)])
        cmat = np.zeros((starts[-1], starts[-1]))
        dmat = np.zeros(starts[-1])
        for a, (i1, j1, p1) in enumerate(terms):
            sa = slice(starts[a], starts[a + 1])
            dmat[sa] = _trapz(mats[a], onesn[:, None], deltax, yprod(i1, j1, ivar, m))[:, 0]
            for c, (i2, j2, _) in enumerate(terms):
                cmat[sa, starts[c] : starts[c + 1]] = _trapz(mats[a], mats[c], deltax, yprod(i1, j1, i2, j2))
            if p1.lambda_ > 0:
                cmat[sa, sa] += p1.lambda_ * eval_penalty(p1.basis, p1.lfd, inprod=inprod)
        try:
            dvec = -np.linalg.solve(cmat, dmat)
        except np.linalg.LinAlgError:
            raise ValueError(
                "the normal equations of pda_fd are singular: use fewer basis functions for the weights or lambda > 0"
            ) from None
        cells: list[list[FDataBasis | None]] = [[None] * m for _ in range(nvar)]
        for a, (i1, j1, p1) in enumerate(terms):
            cells[i1][j1] = fd_from_r(p1.basis, dvec[starts[a] : starts[a + 1]])
        out_grid.append(cells)
    resfds = []
    for ivar in range(nvar):
        res = yarr[ivar, m].copy()
        for i1 in range(nvar):
            for j1 in range(m):
                w = out_grid[ivar][i1][j1]
                if w is not None:
                    res += np.asarray(eval_fd(tx, w)).reshape(nfine, 1) * yarr[i1, j1]
        xbasis, _ = split_basis(xs[ivar])
        resfds.append(smooth_basis(tx, res, xbasis, inprod=inprod).fd)
    bw: list[object] = list(out_grid[0][0]) if nvar == 1 else [[list(c) for c in row] for row in out_grid]
    return PdaFd(bw, resfds)
