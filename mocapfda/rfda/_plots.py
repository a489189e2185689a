"""R fda's diagnostic plots on matplotlib: ``plot.pca.fd`` and ``plotfit.fd``.

Both draw on a ``matplotlib.figure.Figure`` with the Agg canvas (no pyplot,
no global state, no GUI backend), one panel where R draws one page, and
return the figure so that it can be saved or inspected; matplotlib is imported
only when a plot is made.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from skfda.representation.basis import FDataBasis

from ._bases import domain_of
from ._fdops import eval_fd
from ._layout import split_basis
from ._pca import PcaFd

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["PlotfitFd", "plot_pca_fd", "plotfit_fd"]


def _figure(
    n_panels: int, n_cols: int | None = None, panel: tuple[float, float] = (4.5, 3.2)
) -> tuple[Figure, list[Any]]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    cols = n_cols or min(n_panels, 3)
    rows = math.ceil(n_panels / cols)
    fig = Figure(figsize=(panel[0] * cols, panel[1] * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[n_panels:]:
        ax.set_visible(False)
    return fig, list(axes[:n_panels])


def _harm_indices(harm: int | ArrayLike, nharm: int) -> list[int]:
    h = np.atleast_1d(np.asarray(harm))
    if not np.issubdtype(h.dtype, np.integer):
        raise TypeError(f"harm must be 0 (all) or harmonic numbers 1..{nharm}; got {harm!r}")
    if h.size and h[0] == 0:
        return list(range(nharm))
    if np.any(h < 1) or np.any(h > nharm):
        raise ValueError(f"harm must be 0 (all) or harmonic numbers 1..{nharm} (1-based, as R); got {h.tolist()}")
    return [int(v) - 1 for v in h]


def plot_pca_fd(
    x: PcaFd,
    nx: int | ArrayLike = 128,
    pointplot: bool = True,
    harm: int | ArrayLike = 0,
    expand: float = 0.0,
    cycle: bool = False,
) -> Figure:
    """R's ``plot.pca.fd``: the mean curve and the mean plus and minus a multiple of each harmonic.

    As R: the multiple is ``2 sqrt(eigenvalue)`` (two standard deviations of
    the scores) unless ``expand`` is given; the mean is a solid line, mean +
    multiple x harmonic drawn with ``'+'`` markers and mean - multiple x
    harmonic with ``'-'`` markers (matplotlib's ``"_"``), or dashed / dotted lines with
    ``pointplot=False``; the title gives the harmonic's percentage of
    variability rounded to one decimal. One panel per harmonic (per harmonic
    and variable for several variables; with ``cycle=True`` and two variables
    one panel per harmonic plotting variable 2 against variable 1).

    Parameters
    ----------
    x : PcaFd
        Result of :func:`pca_fd`.
    nx : int or array_like
        Number of equally spaced points, or the points themselves.
    pointplot : bool
        Markers (R's default) or lines.
    harm : int or sequence of int
        0 for every harmonic, otherwise 1-based harmonic numbers (as R).
    expand : float
        The multiple; 0 means R's ``2 sqrt(values[i])``.
    cycle : bool
        Cycle plot for two variables.

    Returns
    -------
    matplotlib.figure.Figure
        Panels in harmonic order; each panel's first line is the mean, then
        the ``+`` and ``-`` curves.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, pca_fd, smooth_basis
    >>> t = np.linspace(0, 1, 41)
    >>> rng = np.random.default_rng(0)
    >>> y = np.sin(2 * np.pi * t)[:, None] * rng.normal(1, 0.3, 12) + rng.normal(0, 0.2, 12)
    >>> pca = pca_fd(smooth_basis(t, y, create_fourier_basis((0, 1), 5)).fd, nharm=2)
    >>> fig = plot_pca_fd(pca)
    >>> [ax.get_title()[:14] for ax in fig.axes]
    ['PCA function 1', 'PCA function 2']
    """
    if not isinstance(x, PcaFd):
        raise TypeError(f"x must be a PcaFd (the result of pca_fd); got {type(x).__name__}")
    if not np.isfinite(expand) or expand < 0:
        raise ValueError(f"expand must be a number >= 0 (0: R's 2 sqrt(eigenvalue)); got {expand!r}")
    basis, nvar = split_basis(x.harmonics)
    lo, hi = domain_of(basis)
    if np.ndim(nx) == 0:
        if isinstance(nx, bool) or not isinstance(nx, (int, np.integer)) or nx < 2:
            raise ValueError(f"nx must be an integer >= 2 or a vector of points; got {nx!r}")
        xs = np.linspace(lo, hi, int(nx))
    else:
        xs = np.asarray(nx, dtype=float).ravel()
    fdmat = eval_fd(xs, x.harmonics)
    meanmat = eval_fd(xs, x.meanfd)
    if fdmat.ndim == 2:
        fdmat, meanmat = fdmat[:, :, None], meanmat[:, :, None]
    nharm = fdmat.shape[1]
    chosen = _harm_indices(harm, nharm)
    use_cycle = cycle and nvar == 2
    per_harm = 1 if (nvar == 1 or use_cycle) else nvar
    fig, axes = _figure(len(chosen) * per_harm, n_cols=per_harm if per_harm > 1 else None)
    plus = {"marker": "+", "linestyle": "None"} if pointplot else {"linestyle": "--"}
    minus = {"marker": "_", "linestyle": "None"} if pointplot else {"linestyle": ":"}
    for p, i in enumerate(chosen):
        fac = 2.0 * math.sqrt(float(x.values[i])) if expand == 0 else float(expand)
        pct = round(100.0 * float(x.varprop[i]), 1)
        title = f"PCA function {i + 1} (Percentage of variability {pct})"
        mean = meanmat[:, 0, :]
        up = mean + fac * fdmat[:, i, :]
        down = mean - fac * fdmat[:, i, :]
        if use_cycle:
            ax = axes[p]
            # R draws the mean itself with the plot type here (points when pointplot)
            ax.plot(
                mean[:, 0],
                mean[:, 1],
                color="k",
                **({"marker": "o", "linestyle": "None", "markersize": 2} if pointplot else {}),
            )
            ax.plot(up[:, 0], up[:, 1], color="k", **plus)
            ax.plot(down[:, 0], down[:, 1], color="k", **minus)
            ax.set_title(title, fontsize=9)
            continue
        for v in range(per_harm):
            ax = axes[p * per_harm + v]
            ax.plot(xs, mean[:, v], color="k")
            ax.plot(xs, up[:, v], color="k", **plus)
            ax.plot(xs, down[:, v], color="k", **minus)
            lo_y, hi_y = min(up[:, v].min(), down[:, v].min()), max(up[:, v].max(), down[:, v].max())
            if hi_y > lo_y:
                pad = 0.04 * (hi_y - lo_y)
                ax.set_ylim(lo_y - pad, hi_y + pad)
            ax.set_ylabel(f"Harmonic {i + 1}")
            ax.set_title(title if per_harm == 1 else f"variable {v + 1}: {title}", fontsize=9)
    return fig


@dataclass(frozen=True)
class PlotfitFd:
    """What :func:`plotfit_fd` drew and the residual summary R prints under each panel.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    residuals : ndarray
        ``y - fitted`` at ``argvals``, R's layout (points x curves [x variables]).
    mse : ndarray
        Mean squared residual per curve, (ncurves,) or (ncurves, nvars), in the
        original curve order.
    rms : ndarray
        ``sqrt(mse)``: R's "RMS residual" subtitle.
    """

    figure: Figure
    residuals: NDArray[np.float64]
    mse: NDArray[np.float64]
    rms: NDArray[np.float64]


def plotfit_fd(
    y: ArrayLike,
    argvals: ArrayLike,
    fdobj: FDataBasis,
    rng: ArrayLike | None = None,
    index: ArrayLike | None = None,
    nfine: int = 101,
    residual: bool = False,
    sortwrd: bool = False,
    titles: list[str] | None = None,
    ylim: tuple[float, float] | None = None,
) -> PlotfitFd:
    """R's ``plotfit.fd``: data points over the fitted curves, one panel per curve.

    As R: the points ``y[:, i]`` at ``argvals``, the fitted curve on
    ``nfine`` equally spaced points of ``rng``, and under each panel
    ``"RMS residual = r"`` with r the root mean squared residual rounded to
    ``|floor(log10(min MSE)) - 1|`` digits; ``residual=True`` draws the
    residuals as lines about a zero line instead; ``sortwrd=True`` orders
    the panels by increasing MSE; ``index`` (0-based here) picks curves.

    Parameters
    ----------
    y : array_like
        Data in R's layout: (n_points,), (n_points, n_curves) or (n_points, n_curves, n_vars).
    argvals : array_like, shape (n_points,)
    fdobj : FDataBasis
        The fitted curves (e.g. ``smooth_basis(...).fd``).
    rng : (float, float), optional
        Interval shown; default the basis interval.
    index : sequence of int, optional
        Curves to show (0-based), default all.
    nfine : int
        Points of the fitted curve.
    residual, sortwrd : bool
    titles : list of str, optional
        Panel titles (default "curve i", 1-based as R's case numbers).
    ylim : (float, float), optional

    Returns
    -------
    PlotfitFd
        ``figure``, ``residuals``, ``mse``, ``rms``.

    Examples
    --------
    >>> from mocapfda.rfda import create_bspline_basis, smooth_basis
    >>> t = np.linspace(0, 1, 21)
    >>> y = np.c_[np.sin(2 * np.pi * t), t ** 2] + 0.01 * np.random.default_rng(1).normal(size=(21, 2))
    >>> out = plotfit_fd(y, t, smooth_basis(t, y, create_bspline_basis((0, 1), 8)).fd)
    >>> out.mse.shape, len(out.figure.axes)
    ((2,), 2)
    """
    if not isinstance(fdobj, FDataBasis):
        raise TypeError(f"fdobj must be an FDataBasis; got {type(fdobj).__name__}")
    basis, nvar = split_basis(fdobj)
    t = np.asarray(argvals, dtype=float).ravel()
    yarr = np.asarray(y, dtype=float)
    if yarr.ndim == 1:
        yarr = yarr[:, None]
    y3 = yarr if yarr.ndim == 3 else yarr[:, :, None]
    if y3.ndim != 3 or y3.shape[0] != t.size:
        raise ValueError(
            f"y must be laid out points x curves [x variables] with {t.size} points (as R); got shape {yarr.shape}"
        )
    if y3.shape[1] != fdobj.n_samples or y3.shape[2] != nvar:
        raise ValueError(
            f"y has {y3.shape[1]} curves x {y3.shape[2]} variables but fdobj has {fdobj.n_samples} x {nvar}"
        )
    lo, hi = domain_of(basis) if rng is None else tuple(float(v) for v in np.asarray(rng, float).ravel())
    if not lo < hi:
        raise ValueError(f"rng must be two increasing numbers; got {rng!r}")
    if isinstance(nfine, bool) or not isinstance(nfine, (int, np.integer)) or nfine < 2:
        raise ValueError(f"nfine must be an integer >= 2; got {nfine!r}")
    yhat = eval_fd(t, fdobj)
    yhat3 = yhat if yhat.ndim == 3 else yhat[:, :, None]
    res = y3 - yhat3
    mse = np.mean(res**2, axis=0)  # (ncurves, nvar)
    xfine = np.linspace(lo, hi, int(nfine))
    yfine = eval_fd(xfine, fdobj)
    yfine3 = yfine if yfine.ndim == 3 else yfine[:, :, None]
    ncurve = y3.shape[1]
    order = np.argsort(mse.sum(axis=1), kind="stable") if (sortwrd and ncurve > 1) else np.arange(ncurve)
    if index is not None:
        idx = np.asarray(index, dtype=int).ravel()
        if np.any(idx < 0) or np.any(idx >= ncurve):
            raise ValueError(f"index must hold curve numbers 0..{ncurve - 1} (0-based); got {idx.tolist()}")
        order = order[idx]
    if titles is not None and len(titles) != ncurve:
        raise ValueError(f"titles must have one entry per curve ({ncurve}); got {len(titles)}")
    inside = (t >= lo) & (t <= hi)
    positive = mse[mse > 0]
    ndigit = abs(math.floor(math.log10(positive.min())) - 1) if positive.size else 6
    fig, axes = _figure(order.size * nvar, n_cols=nvar if nvar > 1 else None)
    if ylim is None:
        data = (
            res[inside][:, order]
            if residual
            else np.concatenate([y3[inside][:, order].ravel(), yfine3[:, order].ravel()])
        )
        ylim = (float(np.min(data)), float(np.max(data)))
    for p, i in enumerate(order):
        for v in range(nvar):
            ax = axes[p * nvar + v]
            if residual:
                ax.axhline(0.0, linestyle="-.", linewidth=2, color="0.5")
                ax.plot(t[inside], res[inside, i, v], color="k")
            else:
                ax.plot(t[inside], y3[inside, i, v], "o", color="k", markersize=3)
                ax.plot(xfine, yfine3[:, i, v], color="k")
            ax.set_xlim(lo, hi)
            if ylim[1] > ylim[0]:
                ax.set_ylim(*ylim)
            name = titles[i] if titles is not None else f"curve {i + 1}"
            ax.set_title(name if nvar == 1 else f"{name}, variable {v + 1}", fontsize=9)
            ax.set_xlabel(f"RMS residual = {round(float(np.sqrt(mse[i, v])), ndigit)}", fontsize=8)
    shape = mse[:, 0] if nvar == 1 and yarr.ndim < 3 else mse
    return PlotfitFd(
        figure=fig,
        residuals=res[:, :, 0] if yarr.ndim < 3 else res,
        mse=shape,
        rms=np.sqrt(shape),
    )
