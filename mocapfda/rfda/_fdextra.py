"""Small R fda functions: ``fd``, ``fd2list``, ``sd.fd``, ``smooth.fdPar``, ``lambda2df``, ``df2lambda``."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import Basis, FDataBasis, VectorValuedBasis

from .._validate import check_finite, real_array, real_number
from ._aliases import r_names
from ._bases import basis_matrix
from ._fdops import eval_penalty, std_fd
from ._fdops import inprod as inprod_fn
from ._fdpar import fdpar
from ._layout import coefs_to_r, fd_from_r, split_basis
from ._lfd import as_lfd

__all__ = ["df2lambda", "fd", "fd2list", "lambda2df", "sd_fd", "smooth_fdpar", "with_fdnames"]


def _names(value: Any, count: int, what: str) -> tuple[str, ...] | None:
    """One fdnames entry as ``count`` labels, or None when R's entry is a single title."""
    if value is None:
        return None
    if isinstance(value, str):
        return None if count != 1 else (value,)
    labels = tuple(str(v) for v in value)
    if len(labels) == count:
        return labels
    if len(labels) == 1:
        return None  # R allows one title for all curves / variables: nothing to label one by one
    raise ValueError(f"fdnames: the {what} entry has {len(labels)} names for {count} {what}; pass {count} names or one")


def with_fdnames(fdobj: FDataBasis, fdnames: Sequence[Any] | Mapping[str, Any] | None) -> FDataBasis:
    """``fdobj`` with R's ``fdnames`` as scikit-fda names.

    R's ``fdnames`` is a list of three: the argument's name, the curves'
    names (one per curve, or one title) and the variables' names (one per
    variable, or one title); a named R list (a ``dict`` here) is taken in its
    order. They become ``argument_names``, ``sample_names`` and
    ``coordinate_names``.

    Examples
    --------
    >>> from skfda.representation.basis import FourierBasis
    >>> f = with_fdnames(FDataBasis(FourierBasis((0, 1), 3), np.eye(3)[:2]), ["time", ["a", "b"], "angle"])
    >>> f.argument_names, f.sample_names, f.coordinate_names
    (('time',), ('a', 'b'), ('angle',))
    """
    if fdnames is None:
        return fdobj
    entries = list(fdnames.values()) if isinstance(fdnames, Mapping) else list(fdnames)
    if isinstance(fdnames, str) or len(entries) != 3:
        raise ValueError(
            "fdnames must hold three entries as in R: the argument's name, the curves' names and the "
            "variables' names (e.g. ['Age', names, 'Height'])"
        )
    _, nvar = split_basis(fdobj)
    arg = entries[0]
    arg_name = arg if isinstance(arg, str) else (None if arg is None else str(list(arg)[0]))
    kwargs: dict[str, Any] = {"argument_names": (arg_name,)}
    samples = _names(entries[1], fdobj.n_samples, "curves")
    if samples is not None:
        kwargs["sample_names"] = samples
    coords = _names(entries[2], nvar, "variables")
    if coords is not None:
        kwargs["coordinate_names"] = coords
    elif nvar == 1 and isinstance(entries[2], str):
        kwargs["coordinate_names"] = (entries[2],)
    return fdobj.copy(**kwargs)


@r_names(basisobj="basis")
def fd(
    coef: ArrayLike | None = None,
    basis: Basis | None = None,
    fdnames: Sequence[Any] | Mapping[str, Any] | None = None,
) -> FDataBasis:
    """R's ``fd(coef, basisobj, fdnames)``: curves from R's coefficient array, in R's argument order.

    Parameters
    ----------
    coef : array_like
        (nbasis,), (nbasis, ncurves) or (nbasis, ncurves, nvar), R's layout
        (:func:`fd_from_r` with the arguments the other way round).
    basis : skfda Basis
        The scalar basis (R's ``basisobj``, accepted by that name).
    fdnames : list of three, optional
        R's names: argument, curves, variables (see :func:`with_fdnames`).

    Returns
    -------
    FDataBasis

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis
    >>> f = fd(np.zeros((5, 2)), create_bspline_basis((0, 1), 5), ["t", ["a", "b"], "y"])
    >>> f.n_samples, f.sample_names
    (2, ('a', 'b'))
    """
    if basis is None:
        raise TypeError("fd needs basisobj (a scikit-fda Basis), e.g. fd(coef, create_bspline_basis((0, 1), 10))")
    if coef is None:  # R's default: one curve of zeros
        coef = np.zeros(basis.n_basis)
    arr = real_array(coef, "coef")
    check_finite(arr, "coef")
    return with_fdnames(fd_from_r(basis, arr), fdnames)


def fd2list(fdobj: FDataBasis) -> list[FDataBasis]:
    """R's ``fd2list``: one single-curve fd per curve.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis
    >>> [f.n_samples for f in fd2list(fd(np.eye(3), create_fourier_basis((0, 1), 3)))]
    [1, 1, 1]
    """
    _, nvar = split_basis(fdobj)
    if nvar != 1 or isinstance(fdobj.basis, VectorValuedBasis):
        raise ValueError("fd2list takes curves of one variable (R: 'FDOBJ is not univariate'); pick one coordinate")
    return [fdobj[i] for i in range(fdobj.n_samples)]


@r_names(x="fdobj")
def sd_fd(fdobj: FDataBasis) -> FDataBasis:
    """R's ``sd.fd`` (also ``stdev.fd``, ``stddev.fd``): the same function as :func:`std_fd`.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, eval_fd
    >>> f = fd(np.array([[1.0, 3.0], [0, 0], [0, 0]]), create_fourier_basis((0, 1), 3))
    >>> float(np.round(eval_fd([0.5], sd_fd(f))[0, 0] * np.sqrt(1.0), 6))
    1.414214
    """
    return std_fd(fdobj)


@r_names
def smooth_fdpar(
    fdobj: FDataBasis,
    lfd: int | LinearDifferentialOperator | None = None,
    lambda_: float = 1e-4,
    inprod: str = "exact",
) -> FDataBasis:
    """R's ``smooth.fdPar`` (with ``smooth.fd``): the curves re-smoothed in their own basis.

    The new coefficients solve ``(B + lambda R) c = <phi, x>`` with ``B``
    the Gram matrix and ``R`` the roughness penalty of ``fdpar(basis, lfd,
    lambda_)`` (its defaults). R's ``estimate`` and ``penmat`` arguments are
    not taken: ``estimate`` changes nothing in R's smoothing and ``penmat``
    belongs to ``fdpar``.

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis
    >>> f = fd(np.arange(6.0), create_bspline_basis((0, 1), 6))
    >>> bool(np.allclose(smooth_fdpar(f, 2, 0.0).coefficients, f.coefficients))
    True
    """
    basis, nvar = split_basis(fdobj)
    par = fdpar(basis, lfd, lambda_)
    mode = inprod
    bmat = inprod_fn(basis, basis, inprod=mode)
    cmat = bmat + par.lambda_ * eval_penalty(basis, par.lfd, inprod=mode)
    coef = coefs_to_r(fdobj)
    if coef.ndim == 2:
        out = np.linalg.solve(cmat, inprod_fn(basis, fdobj, inprod=mode))
    else:
        out = np.stack(
            [
                np.linalg.solve(cmat, inprod_fn(basis, fd_from_r(basis, coef[:, :, j]), inprod=mode))
                for j in range(nvar)
            ],
            axis=2,
        )
    return fd_from_r(basis, out)


def _check_df_inputs(
    argvals: ArrayLike, basis: Basis, wtvec: ArrayLike | None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if not isinstance(basis, Basis) or isinstance(basis, VectorValuedBasis):
        raise TypeError(f"basisobj must be a scalar scikit-fda Basis; got {type(basis).__name__}")
    t = real_array(argvals, "argvals").ravel()
    check_finite(t, "argvals")
    if t.size == 0:
        raise ValueError("argvals is empty; pass the observation points")
    if wtvec is None:
        return t, np.ones(t.size)
    w = real_array(wtvec, "wtvec").ravel()
    if w.size != t.size:
        raise ValueError(f"wtvec has {w.size} weights for {t.size} points (R: 'WTVEC of wrong length')")
    check_finite(w, "wtvec")
    if np.any(w <= 0):
        raise ValueError("all values of wtvec must be positive (R's rule)")
    return t, w


def _penalty_default(basis: Basis, lfd: int | LinearDifferentialOperator | None) -> LinearDifferentialOperator:
    """R's ``getbasispenalty`` default: D^2 (D^0 for a constant basis), not fdPar's default."""
    if lfd is not None:
        return as_lfd(lfd)
    return LinearDifferentialOperator(0 if basis.n_basis == 1 else 2)


def _df(
    t: NDArray[np.float64], basis: Basis, w: NDArray[np.float64], op: LinearDifferentialOperator, lam: float, mode: str
) -> tuple[float, float]:
    """(df, lambda used): R's lambda2df, with R's lambda cap against overflow."""
    if lam == 0:
        return float(basis.n_basis), lam
    phi = basis_matrix(basis, t)
    bmat = (phi * w[:, None]).T @ phi
    pen = eval_penalty(basis, op, inprod=mode)
    condno = np.sqrt(np.sum(pen**2)) / np.sqrt(np.sum(bmat**2))
    if lam * condno > 1e12:
        lam = 1e12 / condno
    cmat = bmat + lam * pen
    cmat = (cmat + cmat.T) / 2
    return float(np.trace(np.linalg.solve(cmat, bmat))), lam


@r_names(basisobj="basis")
def lambda2df(
    argvals: ArrayLike,
    basis: Basis,
    wtvec: ArrayLike | None = None,
    lfd: int | LinearDifferentialOperator | None = None,
    lambda_: float = 0.0,
    inprod: str = "exact",
) -> float:
    """R's ``lambda2df``: the degrees of freedom ``trace((B + lambda R)^-1 B)`` of a smooth.

    ``lfd=None`` is R's default here, ``D^2`` (R's ``getbasispenalty``). As R,
    ``lambda_ = 0`` gives nbasis, and a lambda whose penalty would swamp
    ``B`` by more than 1e12 is reduced (R warns; so does this function).

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis
    >>> b = create_bspline_basis((0, 1), 8)
    >>> t = np.linspace(0, 1, 50)
    >>> lambda2df(t, b), round(lambda2df(t, b, lambda_=1e6), 4)  # a straight line at large lambda
    (8.0, 2.0)
    """
    t, w = _check_df_inputs(argvals, basis, wtvec)
    lam = real_number(lambda_, "lambda_")
    if lam < 0:
        raise ValueError(f"lambda_ must be >= 0; got {lambda_!r}")
    df, used = _df(t, basis, w, _penalty_default(basis, lfd), lam, inprod)
    if used != lam:
        import warnings

        warnings.warn(f"lambda reduced to {used} to prevent overflow (R's rule)", RuntimeWarning, stacklevel=2)
    return df


@r_names(basisobj="basis")
def df2lambda(
    argvals: ArrayLike,
    basis: Basis,
    wtvec: ArrayLike | None = None,
    lfd: int | LinearDifferentialOperator = 0,
    df: float | None = None,
    inprod: str = "exact",
) -> float:
    """R's ``df2lambda``: the lambda whose smooth has ``df`` degrees of freedom.

    R's search, step for step: a bracket on log10(lambda) from -4 (golden
    expansion with parabolic steps), then Brent's minimisation of
    ``(lambda2df(lambda) - df)^2`` to R's tolerance 1e-3 in log10(lambda). So
    the result is R's lambda, not the exact root; ``df >= nbasis`` gives 0.
    Note R's default ``lfd`` here is 0 (unlike :func:`lambda2df`).

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis
    >>> b = create_bspline_basis((0, 1), 12)
    >>> t = np.linspace(0, 1, 60)
    >>> lam = df2lambda(t, b, lfd=2, df=6)
    >>> round(lambda2df(t, b, lfd=2, lambda_=lam), 2)
    6.0
    """
    t, w = _check_df_inputs(argvals, basis, wtvec)
    target = float(basis.n_basis) if df is None else real_number(df, "df")
    if target <= 0:
        raise ValueError(f"df must be > 0 (degrees of freedom of the smooth); got {df!r}")
    if target >= basis.n_basis:
        return 0.0
    op = as_lfd(lfd)
    last = [0.0]

    def crit(logl: float) -> float:
        last[0] = logl  # R returns the lambda of its last evaluation
        return (_df(t, basis, w, op, 10.0**logl, inprod)[0] - target) ** 2

    _r_brent(crit)
    return float(10.0 ** last[0])


def _r_brent(f: Any) -> float:
    """R's df2lambda search on log10(lambda): its bracketing, then its Brent loop (no library:
    scipy's brent brackets differently, and R's lambda is the point of the port)."""
    tol, gold, glimit, tiny = 1e-3, 1.0, 2.0, 1e-20
    eps = np.sqrt(2.0**-53)  # R halves eps until 1 + eps == 1: 2^-53, not numpy's 2^-52
    bx = -4.0
    fb = f(bx)
    cx, ax = 5.0, -8.0
    fc, fa = f(cx), f(ax)
    if fb >= fa or fb >= fc:
        ax = bx + 1
        fa = f(ax)
        if fb > fa:
            ax, bx, fa, fb = bx, ax, fb, fa
        cx = bx + gold * (bx - ax)
        fc = f(cx)
        while fb >= fc:
            r = (bx - ax) * (fb - fc)
            q = (bx - cx) * (fb - fa)
            u = bx - ((bx - cx) * q - (bx - ax) * r) / (2.0 * np.sign(max(abs(q - r), tiny)) * (q - r))
            ulim = bx + glimit * (cx - bx)
            if (bx - u) * (u - cx) > 0.0:
                fu = f(u)
                if fu < fc:
                    ax, bx, fa, fb = bx, u, fb, fu
                    break
                if fu > fb:
                    cx, fc = u, fu
                    break
                u = cx + gold * (cx - bx)
                fu = f(u)
            if (cx - u) * (u - ulim) > 0.0:
                fu = f(u)
                if fu < fc:
                    bx, cx = cx, u
                    u = cx + gold * (cx - bx)
                    fb, fc = fc, fu
                    fu = f(u)
            if (u - ulim) * (ulim - cx) >= 0.0:
                u = ulim
                fu = f(u)
            else:
                u = cx + gold * (cx - bx)
                fu = f(u)
            ax, bx, cx = bx, cx, u
            fa, fb, fc = fb, fc, fu
    a, b = min(ax, cx), max(ax, cx)
    v = w = x = bx
    e = d = 0.0
    fx = fv = fw = fb
    xm = 0.5 * (a + b)
    tol1 = eps * abs(x) + tol / 3
    tol2 = 2 * tol1
    u = x
    while abs(x - xm) - (tol2 - 0.5 * (b - a)) > 0:
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            s = e
            e = d
            if abs(p) < abs(0.5 * q * s) and q * (a - x) < p < q * (b - x):
                d = p / q
                u = x + d
                if (u - a) < tol2 or b - u < tol2:
                    d = tol1 if xm - x >= 0.0 else -tol1
            else:
                e = a - x if x >= xm else b - x
                d = 0.382 * e
        else:
            e = a - x if x >= xm else b - x
            d = 0.382 * e
        u = x + d if abs(d) >= tol1 else (x + tol1 if d >= 0.0 else x - tol1)
        fu = f(u)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, w, x = w, x, u
            fv, fw, fx = fw, fx, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, w = w, u
                fv, fw = fw, fu
            if fu <= fv or v == x or v == w:
                v, fv = u, fu
        xm = 0.5 * (a + b)
        tol1 = eps * abs(x) + tol / 3
        tol2 = 2 * tol1
    return x
