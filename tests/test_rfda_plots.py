"""plot_pca_fd and plotfit_fd: the data drawn (read back from the Axes), not pixels."""

from __future__ import annotations

import numpy as np
import pytest

from mocapfda.rfda import (
    create_bspline_basis,
    create_fourier_basis,
    eval_fd,
    pca_fd,
    plot_pca_fd,
    plotfit_fd,
    smooth_basis,
)

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def curves():
    rng = np.random.default_rng(4)
    t = np.linspace(0, 1, 41)
    y = (
        np.sin(2 * np.pi * t)[:, None] * rng.normal(1, 0.3, 15)
        + np.cos(4 * np.pi * t)[:, None] * rng.normal(0, 0.2, 15)
        + rng.normal(0, 0.05, (41, 15))
    )
    fit = smooth_basis(t, y, create_fourier_basis((0, 1), 7))
    return t, y, fit


def test_plot_pca_fd_draws_mean_plus_minus_two_sd_of_each_harmonic(curves) -> None:
    _, _, fit = curves
    pca = pca_fd(fit.fd, nharm=3)
    fig = plot_pca_fd(pca)
    assert len(fig.axes) == 3
    x = np.linspace(0, 1, 128)  # R's default nx
    mean = eval_fd(x, pca.meanfd)[:, 0]
    harm = eval_fd(x, pca.harmonics)
    for i, ax in enumerate(fig.axes):
        lines = ax.get_lines()
        assert [ln.get_marker() for ln in lines] == ["None", "+", "_"]
        fac = 2 * np.sqrt(pca.values[i])  # R's default multiple
        np.testing.assert_allclose(lines[0].get_xdata(), x)
        np.testing.assert_allclose(lines[0].get_ydata(), mean, atol=1e-12)
        np.testing.assert_allclose(lines[1].get_ydata(), mean + fac * harm[:, i], atol=1e-12)
        np.testing.assert_allclose(lines[2].get_ydata(), mean - fac * harm[:, i], atol=1e-12)
        pct = round(100 * pca.varprop[i], 1)
        assert ax.get_title() == f"PCA function {i + 1} (Percentage of variability {pct})"
        assert ax.get_ylabel() == f"Harmonic {i + 1}"


def test_plot_pca_fd_options(curves) -> None:
    _, _, fit = curves
    pca = pca_fd(fit.fd, nharm=3)
    pts = np.linspace(0.2, 0.8, 7)
    fig = plot_pca_fd(pca, nx=pts, pointplot=False, harm=[2], expand=0.5)
    (ax,) = fig.axes
    lines = ax.get_lines()
    assert [ln.get_linestyle() for ln in lines] == ["-", "--", ":"]
    mean = eval_fd(pts, pca.meanfd)[:, 0]
    np.testing.assert_allclose(lines[1].get_ydata(), mean + 0.5 * eval_fd(pts, pca.harmonics)[:, 1], atol=1e-12)
    assert ax.get_title().startswith("PCA function 2")
    with pytest.raises(ValueError, match="1-based"):
        plot_pca_fd(pca, harm=[4])
    with pytest.raises(ValueError, match="expand"):
        plot_pca_fd(pca, expand=-1)
    with pytest.raises(TypeError, match="PcaFd"):
        plot_pca_fd(fit.fd)


def test_plot_pca_fd_several_variables_and_cycle() -> None:
    rng = np.random.default_rng(2)
    t = np.linspace(0, 1, 31)
    amp = rng.normal(1, 0.3, 10)
    y = np.stack([np.sin(2 * np.pi * t)[:, None] * amp, np.cos(2 * np.pi * t)[:, None] * amp], axis=2)
    y += rng.normal(0, 0.05, y.shape)
    pca = pca_fd(smooth_basis(t, y, create_fourier_basis((0, 1), 5)).fd, nharm=2)
    fig = plot_pca_fd(pca)
    assert len(fig.axes) == 4  # harmonic x variable
    fig = plot_pca_fd(pca, cycle=True)
    assert len(fig.axes) == 2
    line = fig.axes[0].get_lines()[1]
    h = eval_fd(np.linspace(0, 1, 128), pca.harmonics)
    m = eval_fd(np.linspace(0, 1, 128), pca.meanfd)
    fac = 2 * np.sqrt(pca.values[0])
    np.testing.assert_allclose(line.get_xdata(), m[:, 0, 0] + fac * h[:, 0, 0], atol=1e-12)
    np.testing.assert_allclose(line.get_ydata(), m[:, 0, 1] + fac * h[:, 0, 1], atol=1e-12)


def test_plotfit_fd_draws_points_fitted_curves_and_rms(curves) -> None:
    t, y, fit = curves
    out = plotfit_fd(y, t, fit.fd)
    resid = y - eval_fd(t, fit.fd)
    np.testing.assert_allclose(out.residuals, resid, atol=1e-12)
    np.testing.assert_allclose(out.mse, (resid**2).mean(axis=0), rtol=1e-12)
    assert len(out.figure.axes) == y.shape[1]
    ndigit = abs(int(np.floor(np.log10(out.mse.min()))) - 1)
    xfine = np.linspace(0, 1, 101)
    for i, ax in enumerate(out.figure.axes):
        points, curve = ax.get_lines()
        np.testing.assert_allclose(points.get_ydata(), y[:, i])
        assert points.get_linestyle() == "None" and points.get_marker() == "o"
        np.testing.assert_allclose(curve.get_xdata(), xfine)
        np.testing.assert_allclose(curve.get_ydata(), eval_fd(xfine, fit.fd[i])[:, 0], atol=1e-12)
        assert ax.get_xlabel() == f"RMS residual = {round(float(np.sqrt(out.mse[i])), ndigit)}"


def test_plotfit_fd_residuals_sorting_and_index(curves) -> None:
    t, y, fit = curves
    out = plotfit_fd(y, t, fit.fd, residual=True, sortwrd=True, index=[0, 1, 2])
    order = np.argsort(out.mse)[:3]  # the three best-fitting curves, best first
    assert [ax.get_title() for ax in out.figure.axes] == [f"curve {i + 1}" for i in order]
    for ax, i in zip(out.figure.axes, order):
        line = ax.get_lines()[-1]
        np.testing.assert_allclose(line.get_ydata(), out.residuals[:, i])
    sub = plotfit_fd(y, t, fit.fd, rng=(0.25, 0.75), nfine=11)
    pts = sub.figure.axes[0].get_lines()[0]
    assert pts.get_xdata().min() >= 0.25 and pts.get_xdata().max() <= 0.75
    with pytest.raises(ValueError, match="points x curves"):
        plotfit_fd(y.T, t, fit.fd)
    with pytest.raises(ValueError, match="index"):
        plotfit_fd(y, t, fit.fd, index=[15])
    with pytest.raises(TypeError, match="FDataBasis"):
        plotfit_fd(y, t, y)


def test_plotfit_fd_several_variables() -> None:
    t = np.linspace(0, 1, 21)
    y = np.stack([np.outer(t, [1, 2]), np.outer(t**2, [1, 3])], axis=2) + 0.01
    fd = smooth_basis(t, y, create_bspline_basis((0, 1), 6)).fd
    out = plotfit_fd(y, t, fd)
    assert out.mse.shape == (2, 2) and len(out.figure.axes) == 4
    np.testing.assert_allclose(out.figure.axes[1].get_lines()[0].get_ydata(), y[:, 0, 1])
