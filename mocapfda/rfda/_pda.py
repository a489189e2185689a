"""R fda 6.3.0's ``pda.fd``: principal differential analysis (weights of a linear ODE fitted to curves).

For one variable, the weights ``b_j(t)`` and ``a_k(t)`` of

    ``L x = D^m x + sum_j b_j D^j x - sum_k a_k u_k``

(``u_k`` the forcing functions, ``j = 0..m-1``) minimise
``integral mean_i (L x_i)^2 + sum lambda integral (L_w w)^2`` over the weights that are estimated; for
several variables the equation of variable ``ivar`` has weights ``b_(ivar, i2, j)`` on every variable's
derivatives and its own forcing functions. As R, the integrals are trapezoid sums on an equally spaced
grid of ``max(nfine, 5 nbasmax)`` points (R's ``trapzmat``), the unknowns are ordered forcing weights
first, then derivative weights (variable, then order), and the normal equations are solved by Cholesky
for one variable (R's ``symsolve``) and by LU for several (R's ``solve``).

Where this differs from R, R's own code does not compute what its documentation says (each measured
against R 4.2.2 / fda 6.3.0 in ``tests/test_rfda_pda_forcing.py``); here every case solves the
least-squares problem above, which is R's answer wherever R's code runs as documented:

* weights held fixed (R's ``fdPar(..., estimate=FALSE)``; here :func:`fixed_weight`): R moves a fixed
  derivative weight's term to the right-hand side only in the forcing weights' equations, not in the
  derivative weights' own, and in the one-variable case its loop over derivative weights writes a fixed
  weight's products into the rows of the previous estimated one (R then stops: "Argument not
  symmetric.", or "object 'bbasismatij1' not found" when the first weight is fixed); a fixed forcing
  weight stops R in ``trapzmat`` ("X and Y do not have same number of rows.": it is handed a basis
  object for a matrix);
* several variables with forcing functions and more than one curve: R stops ("non-conformable arrays",
  in its products of the curves and the forcing functions); with one curve R pairs each equation's
  derivative weights with the forcing functions of the *other* variable's equation, which is right only
  when every equation has the same forcing functions;
* equations of different orders (several variables): R indexes its products with the last variable's
  order, and either stops ("subscript out of bounds") or returns weights that do not minimise its
  criterion (measured: off by more than 10 % of their size, ``tests/test_rfda_pda_forcing.py``);
* order 0 with forcing functions (R's "pointwise linear model"): R stops ("invalid argument type");
* a forcing function with one curve for many curves is used for every curve (R recycles it in the fit and
  stops with "non-conformable arrays" in the residuals).

Measured against R where R runs as documented: 6.7e-14 on constructed curves, 6.5e-13 on handwrit's
scripts; on handwrit.R's own 1406-B-spline curves 3.3e-11 (weights) to 1.8e-10 (forcing weights),
the size of the difference between R's and this evaluation of their third derivative (4.0e-10).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from ._bases import basis_matrix, domain_of
from ._fdops import eval_fd, eval_penalty
from ._fdpar import FdPar, as_fdpar
from ._layout import fd_from_r, split_basis
from ._monsmooth import no_penmat
from ._smooth import smooth_basis

__all__ = ["FixedWeight", "PdaFd", "fixed_weight", "pda_fd"]


@dataclass(frozen=True)
class FixedWeight:
    """A weight function held at a given curve, not estimated: R's ``fdPar(fdobj, estimate=FALSE)``.

    Attributes
    ----------
    fd : FDataBasis
        The weight function (one curve, one variable).
    """

    fd: FDataBasis


def fixed_weight(fdobj: FDataBasis) -> FixedWeight:
    """R's ``fdPar(fdobj, estimate=FALSE)`` for :func:`pda_fd`: a weight held at ``fdobj``.

    Parameters
    ----------
    fdobj : FDataBasis
        One curve of one variable: the weight's values.

    Returns
    -------
    FixedWeight

    Examples
    --------
    >>> from mocapfda.rfda import create_constant_basis, fd
    >>> w = fixed_weight(fd([[2.0]], create_constant_basis((0, 1))))
    >>> float(w.fd.coefficients[0, 0])
    2.0
    >>> fixed_weight(fd([[1.0, 2.0]], create_constant_basis((0, 1))))
    Traceback (most recent call last):
    ...
    ValueError: a fixed weight is one curve; got 2 curves
    """
    if not isinstance(fdobj, FDataBasis):
        raise TypeError(f"fixed_weight takes an FDataBasis (the weight's values); got {type(fdobj).__name__}")
    if isinstance(fdobj.basis, VectorValuedBasis) or fdobj.dim_codomain != 1:
        raise ValueError("a fixed weight is one variable; pass one coordinate of the FDataBasis")
    if fdobj.n_samples != 1:
        raise ValueError(f"a fixed weight is one curve; got {fdobj.n_samples} curves")
    return FixedWeight(fdobj)


Weight = FdPar | FixedWeight | Basis | FDataBasis | None


@dataclass(frozen=True)
class PdaFd:
    """R's ``pda.fd`` list.

    Attributes
    ----------
    bwtlist : list
        The derivative weights in the structure passed in: for one variable ``bwtlist[j]`` (weight of
        ``D^j x``, 0-based), for several ``bwtlist[ivar][i2][j]``; each a one-curve FDataBasis (R
        returns fdPar objects holding them; a fixed weight comes back as its curve) or ``None`` where
        ``None`` was passed.
    resfdlist : list of FDataBasis
        Residual functions ``L x`` of each variable, smoothed in its basis.
    awtlist : list or None
        The forcing functions' weights, as ``bwtlist``: one variable ``awtlist[k]``, several
        ``awtlist[ivar][k]`` (``None`` for an equation without forcing); ``None`` without forcing
        functions.
    """

    bwtlist: list[object]
    resfdlist: list[FDataBasis]
    awtlist: list[object] | None = None


@dataclass(frozen=True)
class _Term:
    """One weight of an equation: forcing (``force`` >= 0) or derivative (``var``, ``order``)."""

    where: str
    weight: FdPar | FixedWeight
    force: int = -1
    var: int = -1
    order: int = -1

    @property
    def estimate(self) -> bool:
        return isinstance(self.weight, FdPar)

    @property
    def basis(self) -> Basis:
        w = self.weight
        return w.basis if isinstance(w, FdPar) else split_basis(w.fd)[0]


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


def _check_weight(w: object, where: str, xrange: tuple[float, float]) -> FdPar | FixedWeight | None:
    if w is None:
        return None
    if not isinstance(w, (FdPar, FixedWeight, Basis, FDataBasis)):
        raise TypeError(
            f"{where} must be an FdPar (or a Basis, a fixed_weight(fd), or None for no term); got {type(w).__name__}"
        )
    par: FdPar | FixedWeight
    if isinstance(w, FixedWeight):
        par, rng = w, domain_of(w.fd.basis)
    else:
        par = as_fdpar(w, where)
        no_penmat(par, "pda_fd")
        rng = domain_of(par.basis)
    if rng != xrange:
        raise ValueError(f"{where} has the range {rng}; the curves' range is {xrange} (R: 'Ranges are incompatible')")
    return par


def _as_list(value: object, where: str, what: str) -> list[object]:
    if not isinstance(value, (list, tuple)):
        raise TypeError(f"{where} must be a list of {what}; got {type(value).__name__}")
    return list(value)


def _check_u(u: object, where: str, xrange: tuple[float, float], ncurve: int) -> FDataBasis:
    if not isinstance(u, FDataBasis):
        raise TypeError(f"{where} is not a functional data object (an FDataBasis); got {type(u).__name__}")
    if isinstance(u.basis, VectorValuedBasis) or u.dim_codomain != 1:
        raise ValueError(f"{where} has several variables; pass one FDataBasis per forcing function")
    if domain_of(u.basis) != xrange:
        raise ValueError(
            f"{where} has the range {domain_of(u.basis)}; the curves' range is {xrange} "
            "(R: 'XRANGE and URANGE are not identical')"
        )
    if u.n_samples not in (1, ncurve):
        raise ValueError(
            f"{where} has {u.n_samples} curves for {ncurve} curves of x; give one forcing curve per curve, "
            "or one curve for all"
        )
    return u


def _forcing(
    ufd: object, awt: object, where: str, xrange: tuple[float, float], ncurve: int
) -> tuple[list[FDataBasis], list[FdPar | FixedWeight | None]]:
    """One equation's forcing functions and their weights, checked against each other."""
    us = _as_list(ufd, f"ufdlist{where}", "forcing functions (FDataBasis)")
    ws = _as_list(awt, f"awtlist{where}", "weights (FdPar or fixed_weight), one per forcing function")
    if len(ws) != len(us):
        raise ValueError(
            f"awtlist{where} has {len(ws)} weights for {len(us)} forcing functions in ufdlist{where} "
            "(R: 'The length of AWTLIST is incorrect.'); give one weight per forcing function"
        )
    return (
        [_check_u(u, f"ufdlist{where}[{k}]", xrange, ncurve) for k, u in enumerate(us)],
        [_check_weight(w, f"awtlist{where}[{k}]", xrange) for k, w in enumerate(ws)],
    )


def _parse(
    xs: list[FDataBasis], bwtlist: object, awtlist: object, ufdlist: object
) -> tuple[
    list[list[list[FdPar | FixedWeight | None]]],
    list[tuple[list[FDataBasis], list[FdPar | FixedWeight | None]] | None],
]:
    """R's list structures as ``bgrid[ivar][i2][j]`` and ``forcing[ivar] = (ufds, awts) or None``."""
    nvar, xrange, ncurve = len(xs), domain_of(xs[0].basis), xs[0].n_samples
    if (ufdlist is None) != (awtlist is None):
        # R drops the forcing functions silently when one of the two lists is NULL
        raise ValueError(
            "give both ufdlist (the forcing functions) and awtlist (their weights), or neither; "
            f"got {'awtlist' if ufdlist is None else 'ufdlist'} alone"
        )
    if nvar == 1:
        # R's univariate call takes flat lists; a list holding one list is accepted as R does
        flat = [] if bwtlist is None else _as_list(bwtlist, "bwtlist", "weights, one per derivative order 0..m-1")
        if flat and isinstance(flat[0], (list, tuple)):
            flat = _as_list(flat[0], "bwtlist[0]", "weights, one per derivative order")
            flat = [w[0] if isinstance(w, (list, tuple)) else w for w in flat]
        bgrid = [[[_check_weight(w, f"bwtlist[{j}]", xrange) for j, w in enumerate(flat)]]]
        forcing: list[tuple[list[FDataBasis], list[FdPar | FixedWeight | None]] | None] = [None]
        if ufdlist is not None:
            us = _as_list(ufdlist, "ufdlist", "forcing functions (FDataBasis)")
            ws = _as_list(awtlist, "awtlist", "weights (FdPar or fixed_weight)")
            us = _as_list(us[0], "ufdlist[0]", "forcing functions") if us and isinstance(us[0], (list, tuple)) else us
            ws = _as_list(ws[0], "awtlist[0]", "weights") if ws and isinstance(ws[0], (list, tuple)) else ws
            forcing = [_forcing(us, ws, "", xrange, ncurve)]
        return bgrid, forcing
    outer = _as_list(bwtlist, "bwtlist", "lists, one per variable's equation")
    if len(outer) != nvar:
        raise ValueError(f"bwtlist has {len(outer)} entries for {nvar} variables (R: 'Length of BWTLIST is incorrect')")
    bgrid = []
    for i1, row in enumerate(outer):
        row = _as_list(row, f"bwtlist[{i1}]", "lists of weights, one per variable")
        if len(row) != nvar:
            raise ValueError(f"bwtlist[{i1}] has {len(row)} entries for {nvar} variables; pass one per variable")
        bgrid.append(
            [
                [
                    _check_weight(w, f"bwtlist[{i1}][{i2}][{j}]", xrange)
                    for j, w in enumerate([] if cell is None else _as_list(cell, f"bwtlist[{i1}][{i2}]", "weights"))
                ]
                for i2, cell in enumerate(row)
            ]
        )
    forcing = [None] * nvar
    if ufdlist is not None:
        ul = _as_list(ufdlist, "ufdlist", "lists of forcing functions, one per variable (or None)")
        al = _as_list(awtlist, "awtlist", "lists of weights, one per variable (or None)")
        if len(ul) != nvar or len(al) != nvar:
            raise ValueError(
                f"ufdlist has {len(ul)} and awtlist {len(al)} entries for {nvar} variables "
                "(R: 'The length of UFDLIST does not match that of XFDLIST.'); give one per variable (None: no forcing)"
            )
        for ivar in range(nvar):
            if (ul[ivar] is None) != (al[ivar] is None):
                raise ValueError(f"ufdlist[{ivar}] and awtlist[{ivar}] must both be lists or both None")
            if ul[ivar] is not None:
                forcing[ivar] = _forcing(ul[ivar], al[ivar], f"[{ivar}]", xrange, ncurve)
    return bgrid, forcing


def pda_fd(
    xfdlist: FDataBasis | Sequence[FDataBasis],
    bwtlist: Sequence[object] | None = None,
    awtlist: Sequence[object] | None = None,
    ufdlist: Sequence[object] | None = None,
    nfine: int = 501,
    inprod: str = "exact",
) -> PdaFd:
    """R's ``pda.fd``: the weights of ``L x = D^m x + sum_j b_j D^j x - sum_k a_k u_k`` (module docstring).

    Parameters
    ----------
    xfdlist : FDataBasis or list of FDataBasis
        The curves, one FDataBasis per variable (R's ``xfdlist``).
    bwtlist : list
        One variable: ``[w_0, ..., w_(m-1)]``, the weight of ``D^j x`` as an FdPar (basis, roughness
        operator, lambda; estimated), a Basis (estimated, unpenalised), :func:`fixed_weight` (held, R's
        ``estimate=FALSE``) or ``None`` for no term. Several variables: ``bwtlist[ivar][i2]`` is such a
        list for variable ``i2`` in the equation of ``ivar``; the equation's order is the length of
        ``bwtlist[ivar][ivar]``.
    awtlist : list, optional
        The forcing functions' weights, as ``bwtlist``'s entries: one variable ``[a_1, ..., a_K]`` (or
        R's ``[[a_1, ..., a_K]]``), several ``awtlist[ivar]`` a list for each equation (``None``: none).
    ufdlist : list, optional
        The forcing functions ``u_k`` in the same structure, each an FDataBasis with one curve per curve
        of x, or one curve for all, on the curves' range.
    nfine : int
        Grid size (raised to 5 x the largest basis size, as R).
    inprod : {"exact", "r"}
        How the weights' penalty matrices (and the residuals' smooth) are integrated.

    Returns
    -------
    PdaFd

    Examples
    --------
    A harmonic oscillator about a level: ``x'' = -(2 pi)^2 (x - 3)``, so the weight of ``x`` is
    ``(2 pi)^2`` and the constant forcing function's is ``3 (2 pi)^2``.

    >>> from mocapfda.rfda import create_bspline_basis, create_constant_basis, fd, project_basis
    >>> t = np.linspace(0, 1, 201)
    >>> b = create_bspline_basis((0, 1), 40, 6)
    >>> x = fd(project_basis(3 + np.column_stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t)]), t, b), b)
    >>> const = create_constant_basis((0, 1))
    >>> res = pda_fd(x, [const, const], awtlist=[const], ufdlist=[fd([[1.0]], const)])
    >>> w2 = (2 * np.pi) ** 2
    >>> round(float(res.bwtlist[0].coefficients[0, 0]) / w2, 4), round(float(res.awtlist[0].coefficients[0, 0]) / w2, 4)
    (1.0, 3.0)
    """
    xs = _check_x(xfdlist)
    nvar = len(xs)
    xrange = domain_of(xs[0].basis)
    ncurve = xs[0].n_samples
    bgrid, forcing = _parse(xs, bwtlist, awtlist, ufdlist)
    orders = [len(bgrid[i][i]) for i in range(nvar)]
    for ivar in range(nvar):
        nforce = 0 if forcing[ivar] is None else len(forcing[ivar][0])  # type: ignore[index]
        if orders[ivar] == 0 and nforce == 0:
            where = "" if nvar == 1 else f" of variable {ivar}"
            raise ValueError(
                f"there are no coefficient functions to estimate{where}: bwtlist is empty and there are no "
                "forcing functions (R's message)"
            )
    if isinstance(nfine, bool) or not isinstance(nfine, (int, np.integer)) or nfine < 2:
        raise ValueError(f"nfine must be an integer >= 2 (grid points); got {nfine!r}")
    # R counts the first variable's basis (all of them for one variable: there is one) and every weight's
    sizes = [xs[0].basis.n_basis]
    for ivar in range(nvar):
        sizes += [_Term("", w).basis.n_basis for cell in bgrid[ivar] for w in cell if w is not None]
        if forcing[ivar] is not None:
            sizes += [_Term("", w).basis.n_basis for w in forcing[ivar][1] if w is not None]  # type: ignore[index]
    nfine = max(int(nfine), 5 * max(sizes))
    deltax = (xrange[1] - xrange[0]) / (nfine - 1)
    tx = xrange[0] + np.arange(nfine) * deltax  # R's seq(lo, hi, deltax)

    derivs: dict[tuple[int, int], NDArray[np.float64]] = {}

    def deriv(i: int, j: int) -> NDArray[np.float64]:
        """``D^j x_i`` on the grid, (nfine, ncurve), each evaluated once."""
        if (i, j) not in derivs:
            derivs[i, j] = np.asarray(eval_fd(tx, xs[i], j)).reshape(nfine, ncurve)
        return derivs[i, j]

    def values(w: FdPar | FixedWeight | FDataBasis) -> NDArray[np.float64]:
        fdw = w.fd if isinstance(w, FixedWeight) else w
        return np.asarray(eval_fd(tx, fdw)).reshape(nfine, 1)

    out_b: list[list[list[FDataBasis | None]]] = []
    out_a: list[list[FDataBasis | None] | None] = []
    resfds: list[FDataBasis] = []
    for ivar in range(nvar):
        # R's order of the unknowns: forcing weights, then derivative weights by variable and order
        terms: list[_Term] = []
        zs: list[NDArray[np.float64]] = []
        if forcing[ivar] is not None:
            ufds, awts = forcing[ivar]  # type: ignore[misc]
            for k, (u, w) in enumerate(zip(ufds, awts, strict=True)):
                if w is not None:
                    terms.append(_Term(f"awtlist[{k}]", w, force=k))
                    # L x subtracts a_k u_k: the regressor is -u_k (one curve broadcast over all)
                    zs.append(-np.broadcast_to(np.asarray(eval_fd(tx, u)).reshape(nfine, -1), (nfine, ncurve)))
        for i2, cell in enumerate(bgrid[ivar]):
            for j, w in enumerate(cell):
                if w is not None:
                    terms.append(_Term(f"bwtlist[{ivar}][{i2}][{j}]", w, var=i2, order=j))
                    zs.append(deriv(i2, j))
        top = deriv(ivar, orders[ivar])
        # a fixed weight's term is known: it joins D^m x on the right-hand side
        rhs = top.copy()
        for term, z in zip(terms, zs, strict=True):
            if not term.estimate:
                rhs = rhs + values(term.weight) * z
        est = [a for a, term in enumerate(terms) if term.estimate]
        if not est:
            raise ValueError(
                "Number of equations to solve is not positive (R's message): every weight is fixed; "
                "give at least one weight as an FdPar or Basis to estimate"
            )
        mats = [basis_matrix(terms[a].basis, tx) for a in est]
        starts = np.concatenate([[0], np.cumsum([m.shape[1] for m in mats])]).astype(int)
        cmat = np.zeros((starts[-1], starts[-1]))
        dmat = np.zeros(starts[-1])
        onesn = np.ones((nfine, 1))
        for r, a in enumerate(est):
            sa = slice(starts[r], starts[r + 1])
            dmat[sa] = _trapz(mats[r], onesn, deltax, np.mean(zs[a] * rhs, axis=1))[:, 0]
            for c, b in enumerate(est):
                cmat[sa, starts[c] : starts[c + 1]] = _trapz(mats[r], mats[c], deltax, np.mean(zs[a] * zs[b], axis=1))
            par = terms[a].weight
            assert isinstance(par, FdPar)
            if par.lambda_ > 0:
                cmat[sa, sa] += par.lambda_ * eval_penalty(par.basis, par.lfd, inprod=inprod)
        dvec = -_solve(cmat, dmat, symmetric=nvar == 1)
        fitted: list[FDataBasis] = []
        for a, term in enumerate(terms):
            if term.estimate:
                r = est.index(a)
                fitted.append(fd_from_r(term.basis, dvec[starts[r] : starts[r + 1]]))
            else:
                fixed = term.weight
                assert isinstance(fixed, FixedWeight)
                fitted.append(fixed.fd)
        cells: list[list[FDataBasis | None]] = [[None] * len(cell) for cell in bgrid[ivar]]
        forced: list[FDataBasis | None] | None = None
        if forcing[ivar] is not None:
            forced = [None] * len(forcing[ivar][1])  # type: ignore[index]
        # the residual in R's order: D^m x, minus the forcing terms, plus the derivative terms
        res = top.copy()
        for term, z, w in zip(terms, zs, fitted, strict=True):
            if term.force >= 0:
                assert forced is not None
                forced[term.force] = w
                res += values(w) * z
        for term, z, w in zip(terms, zs, fitted, strict=True):
            if term.force < 0:
                cells[term.var][term.order] = w
                res += values(w) * z
        out_b.append(cells)
        out_a.append(forced)
        xbasis, _ = split_basis(xs[ivar])
        resfds.append(smooth_basis(tx, res, xbasis, inprod=inprod).fd)
    if nvar == 1:
        return PdaFd(list(out_b[0][0]), resfds, None if out_a[0] is None else list(out_a[0]))
    return PdaFd(
        [[list(c) for c in row] for row in out_b],
        resfds,
        None if ufdlist is None else [None if a is None else list(a) for a in out_a],
    )


def _solve(cmat: NDArray[np.float64], dmat: NDArray[np.float64], symmetric: bool) -> NDArray[np.float64]:
    """R's ``symsolve`` (Cholesky of the symmetrised matrix) for one variable, ``solve`` (LU) for several."""
    singular = (
        "the normal equations of pda_fd are singular: use fewer basis functions for the weights, lambda > 0, "
        "or drop a forcing function that the others (or the curves' derivatives) already span"
    )
    if not np.all(np.isfinite(cmat)) or not np.all(np.isfinite(dmat)):
        raise ValueError("the normal equations of pda_fd have NaN or infinite values; check the curves and weights")
    try:
        if symmetric:
            return np.asarray(scipy.linalg.cho_solve(scipy.linalg.cho_factor((cmat + cmat.T) / 2), dmat))
        return np.asarray(np.linalg.solve(cmat, dmat))
    except (np.linalg.LinAlgError, scipy.linalg.LinAlgError):
        raise ValueError(singular) from None
