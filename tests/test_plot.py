"""The figures draw what the model computes."""

import numpy as np
import pytest

from tirefe import RingParameters

plt = pytest.importorskip("matplotlib.pyplot")
from tirefe import plot  # noqa: E402

RING = RingParameters(
    R=0.3, b=0.15, rho_h=20.0, D=26.7, K=3.3e7, k_w=6.7e6, k_v=2.7e6, N=6e4, M=5.0
)


def test_figure6_lines_carry_the_model_frequencies():
    fixed, movable = RING.spectrum(range(9)), RING.spectrum(range(9), wheel="movable")
    ax = plot.ring_frequencies(fixed, movable, paper=False, ymax=None)
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    n, f = fixed.branch_frequencies("radial")
    assert np.array_equal(lines["radial, fixed wheel"].get_ydata(), f)
    assert len(lines["radial, movable wheel"].get_xdata()) == len(n) + 2  # 3 radial at n = 1
    plt.close("all")


def test_mode_shape_drawing_moves_the_wheel():
    mode = next(
        m
        for m in RING.modes(1, wheel="movable")
        if m.orientation == "sin" and not m.rigid and m.branch == "radial"
    )
    ax = plot.ring_mode(mode, RING.R, scale=0.2)
    ring_line = ax.get_lines()[-1]
    x, y = ring_line.get_xdata(), ring_line.get_ydata()
    # Deformed ring: w = A sin(theta), v = -B cos(theta); at theta = 90 deg, r = R + s A.
    assert y[90] == pytest.approx(RING.R * (1 + 0.2 * mode.A), rel=1e-12)
    assert x[0] == pytest.approx(RING.R, rel=1e-12)  # w = 0 there, v moves it along y
    wheel = ax.patches[0].get_xy()
    assert wheel[:, 1].mean() == pytest.approx(0.2 * RING.R * mode.Y, abs=1e-3 * RING.R)
    plt.close("all")


def test_shell_plots_draw_the_modes(tmp_path):
    from tirefe.shell import Line, ShellModel, Wall

    wall = Wall.isotropic(E=2e11, nu=0.3, h=0.02, rho=7850.0)
    cyl = ShellModel(
        [Line((1.0, 0.0), (1.0, 2.0))],
        wall,
        elements=8,
        bcs={"start": "shear_diaphragm", "end": "shear_diaphragm"},
    )
    res = cyl.modes(n=range(0, 6), k=4)
    ax = plot.shell_frequencies(res)
    curve = next(ln for ln in ax.get_lines() if ln.get_label() == "mw = 1")
    rows = [res.row(n) for n in curve.get_xdata()]
    for row, f in zip(rows, curve.get_ydata()):
        assert f == min(
            res.frequencies_hz[row, j]
            for j in range(4)
            if res.mw[row, j] == 1 and res.dominant[row, j] == "w"
        )
    ax = plot.shell_mode(res, res.row(2), 0)
    deformed = ax.get_lines()[1]
    # Shear diaphragm: the ends do not move radially.
    assert deformed.get_xdata()[0] == pytest.approx(1.0, abs=1e-9)
    ax3 = plot.shell_mode_3d(res, res.row(3), 0)
    ax3.figure.savefig(tmp_path / "mode3d.png")
    assert (tmp_path / "mode3d.png").stat().st_size > 5000
    plt.close("all")
