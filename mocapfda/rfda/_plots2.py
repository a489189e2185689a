"""R fda's ``plot.fd``, ``plotscores``, ``plot.cca.fd`` and the demos' ``plotreg.fd`` on matplotlib.

Each draws on the ``Axes`` (or ``Figure``) passed in, or on a new ``Figure``
with the Agg canvas; none touches pyplot's global state or chooses a backend.
Each returns the Figure, whose lines carry the values drawn (tests read them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike
from skfda.misc.operators import LinearDifferentialOperator
from skfda.representation.basis import FDataBasis

from ._bases import domain_of
from ._cca import CcaFd
from ._fdops import eval_fd
from ._layout import split_basis
from ._pca import PcaFd
from ._registration import RegisterFd

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["plot_cca_fd", "plot_fd", "plotreg_fd", "plotscores"]


def _new_figure(rows: int = 1, cols: int = 1) -> tuple[Figure, list[Axes]]:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.5 * cols, 3.2 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, list(fig.subplots(rows, cols, squeeze=False).ravel())


def _axes(axes: Any, count: int, rows: int, cols: int) -> tuple[Figure, list[Axes]]:
    """``count`` Axes: the ones passed (an Axes, a list of them, or a Figure to fill), or a new Figure."""
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    if axes is None:
        return _new_figure(rows, cols)
    if isinstance(axes, Figure):
        if axes.axes:
            got = list(axes.axes)
        else:
            got = list(axes.subplots(rows, cols, squeeze=False).ravel())
        fig = axes
    else:
        got = [axes] if isinstance(axes, Axes) else list(axes)
        if not got or not all(isinstance(a, Axes) for a in got):
            raise TypeError("axes must be a matplotlib Axes, a list of Axes or a Figure")
        fig = got[0].get_figure(root=True)  # type: ignore[assignment]  # the Figure, not a SubFigure
    if len(got) < count:
        raise ValueError(f"this plot needs {count} Axes; {len(got)} were passed (pass a Figure or None)")
    return fig, got[:count]


def plot_fd(
    x: FDataBasis,
    lfd: int | LinearDifferentialOperator = 0,
    nx: int | None = None,
    xlab: str | None = None,
    ylab: str | None = None,
    axes: Axes | list[Axes] | Figure | None = None,
) -> Figure:
    """R's ``plot.fd``: every curve (or its derivative ``lfd``) at ``nx`` equally spaced points.

    ``nx`` defaults to R's ``max(501, 10 nbasis + 1)``; one panel per
    variable. Labels default to the fd's argument and coordinate names.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, fd
    >>> fig = plot_fd(fd(np.eye(3), create_fourier_basis((0, 1), 3)))
    >>> len(fig.axes[0].lines), len(fig.axes[0].lines[0].get_xdata())
    (3, 501)
    """
    if not isinstance(x, FDataBasis):
        raise TypeError(f"x must be an FDataBasis; got {type(x).__name__}")
    basis, nvar = split_basis(x)
    if nx is None:
        nx = max(501, 10 * basis.n_basis + 1)
    if isinstance(nx, bool) or not isinstance(nx, (int, np.integer)) or nx < 2:
        raise ValueError(f"nx must be an integer >= 2 (points per curve); got {nx!r}")
    lo, hi = domain_of(basis)
    t = np.linspace(lo, hi, int(nx))
    values = eval_fd(t, x, lfd)
    values = values if values.ndim == 3 else values[:, :, None]
    fig, panels = _axes(axes, nvar, nvar, 1)
    names = x.coordinate_names
    for j, ax in enumerate(panels):
        ax.plot(t, values[:, :, j])
        ax.set_xlabel(xlab if xlab is not None else (x.argument_names[0] or "time"))
        ax.set_ylabel(ylab if ylab is not None else str(names[j] if names and names[j] else "value"))
    return fig


def plotscores(
    pcafd: PcaFd,
    scores: ArrayLike = (1, 2),
    xlab: str | None = None,
    ylab: str | None = None,
    labels: ArrayLike | None = None,
    axes: Axes | None = None,
) -> Figure:
    """R's ``plotscores``: one principal-component score against another (1-based, as R).

    R's ``loc`` (clicking on the plot to label points) has no counterpart;
    ``labels`` writes one label beside each point instead.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, fd, pca_fd
    >>> rng = np.random.default_rng(0)
    >>> p = pca_fd(fd(rng.normal(size=(5, 20)), create_fourier_basis((0, 1), 5)), 3)
    >>> xy = plotscores(p, (1, 3)).axes[0].collections[0].get_offsets()
    >>> bool(np.allclose(xy, p.scores[:, [0, 2]]))
    True
    """
    if not isinstance(pcafd, PcaFd):
        raise TypeError(f"pcafd must be the result of pca_fd (a PcaFd); got {type(pcafd).__name__}")
    s = np.atleast_1d(np.asarray(scores))
    if not np.issubdtype(s.dtype, np.integer):
        raise TypeError(f"scores must be 1-based harmonic numbers (integers); got {scores!r}")
    if s.size == 1:
        s = np.array([1, int(s[0])])  # R: one number means (1, number)
    nharm = pcafd.scores.shape[1]
    if s.size != 2 or s.min() < 1 or s.max() > nharm:
        raise ValueError(f"scores must be two harmonic numbers in 1..{nharm} (the pca_fd has {nharm}); got {scores!r}")
    sc = pcafd.scores if pcafd.scores.ndim == 2 else pcafd.scores.sum(axis=2)
    x, y = sc[:, s[0] - 1], sc[:, s[1] - 1]
    fig, (ax,) = _axes(axes, 1, 1, 1)
    ax.scatter(x, y)
    ax.set_xlabel(xlab if xlab is not None else f"PCA score  {s[0]}")
    ax.set_ylabel(ylab if ylab is not None else f"PCA score  {s[1]}")
    if labels is not None:
        lab = [str(v) for v in np.asarray(labels).ravel()]
        if len(lab) != x.size:
            raise ValueError(f"labels has {len(lab)} entries for {x.size} curves; pass one per curve")
        for xi, yi, li in zip(x, y, lab, strict=True):
            ax.annotate(li, (xi, yi))
    return fig


def plot_cca_fd(x: CcaFd, axes: list[Axes] | Figure | None = None) -> Figure:
    """R's ``plot.cca.fd``: each pair of canonical weight functions at 201 points, one above the other.

    R draws one page per pair; here pair j is the column j of a 2 x ncan grid
    (first set on top). R reads the second set's coefficients from the
    first's (a slip in plot.cca.fd) but evaluates the right curves; this
    plots the right ones.

    Examples
    --------
    >>> from mocapfda.rfda import cca_fd, create_fourier_basis, fd
    >>> rng = np.random.default_rng(2)
    >>> b = create_fourier_basis((0, 1), 5)
    >>> fig = plot_cca_fd(cca_fd(fd(rng.normal(size=(5, 30)), b), fd(rng.normal(size=(5, 30)), b)))
    >>> len(fig.axes)
    4
    """
    if not isinstance(x, CcaFd):
        raise TypeError(f"x must be the result of cca_fd (a CcaFd); got {type(x).__name__}")
    basis, _ = split_basis(x.ccawtfd1)
    lo, hi = domain_of(basis)
    t = np.linspace(lo, hi, 201)
    m1, m2 = eval_fd(t, x.ccawtfd1), eval_fd(t, x.ccawtfd2)
    ncan = m1.shape[1]
    fig, panels = _axes(axes, 2 * ncan, 2, ncan)
    for j in range(ncan):
        top, bottom = panels[j], panels[ncan + j]
        top.plot(t, m1[:, j])
        top.set_title(f"Harmonic {j + 1}")
        top.set_ylabel("First  canonical weight")
        bottom.plot(t, m2[:, j])
        bottom.set_ylabel("Second canonical weight")
    return fig


def plotreg_fd(reg: RegisterFd, nx: int = 101, axes: list[Axes] | Figure | None = None) -> Figure:
    """The demos' ``plotreg.fd`` (removed from fda, still called by ``demo/gait.R``).

    Left: the target, the unregistered and the registered curves (of the
    first variable); right: the warping functions ``h(t)`` with the identity
    dashed.

    Examples
    --------
    >>> from mocapfda.rfda import create_fourier_basis, fd, register_fd
    >>> b = create_fourier_basis((0, 1), 3)
    >>> reg = register_fd(fd(np.array([0.0, 1, 0]), b), fd(np.array([[0.0, 0], [1, 0.9], [0.1, 0.2]]), b))
    >>> [len(ax.lines) for ax in plotreg_fd(reg).axes]
    [5, 3]
    """
    if not isinstance(reg, RegisterFd):
        raise TypeError(f"reg must be the result of register_fd (a RegisterFd); got {type(reg).__name__}")
    if isinstance(nx, bool) or not isinstance(nx, (int, np.integer)) or nx < 2:
        raise ValueError(f"nx must be an integer >= 2 (points per curve); got {nx!r}")
    basis, _ = split_basis(reg.regfd)
    lo, hi = domain_of(basis)
    t = np.linspace(lo, hi, int(nx))

    def first(values: Any) -> Any:
        arr = np.asarray(values)
        return arr[:, :, 0] if arr.ndim == 3 else arr

    target = first(eval_fd(t, reg.y0fd))
    fig, (left, right) = _axes(axes, 2, 1, 2)
    left.plot(t, target[:, 0], color="black", linewidth=2, label="target")
    left.plot(t, first(eval_fd(t, reg.yfd)), color="grey", linestyle=":")
    left.plot(t, first(eval_fd(t, reg.regfd)))
    left.set_title("unregistered (dotted), registered")
    wbasis, _ = split_basis(reg.warpfd)
    tw = np.linspace(*domain_of(wbasis), int(nx))
    right.plot(tw, tw, color="black", linestyle="--")
    right.plot(tw, first(eval_fd(tw, reg.warpfd)))
    right.set_title("warping functions h(t)")
    return fig
