"""Notebook 06's top view shows what the limits cut (the uncut annulus, q1's limit rays), and the
DH explorer of notebook 02 keeps its labels apart in both conventions."""

import math

import numpy as np
import pytest

import dhlab


def test_the_uncut_annulus_is_the_planar_chains_reach():
    from dhlab.viz import uncut_annulus

    assert np.allclose(uncut_annulus(dhlab.load_robot("scara")), [0.325 - 0.275, 0.325 + 0.275])
    arm = dhlab.Robot.from_dh(a=[0.2, 0.9, 0.3], alpha=[0, 0, 0], d=[0, 0, 0], theta=[0, 0, 0])
    assert np.allclose(uncut_annulus(arm), [0.9 - 0.5, 1.4])  # the long link cannot be folded back past 0.4


def test_the_scaras_top_view_draws_the_uncut_annulus_and_q1s_limit_rays():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dhlab.viz import plot_workspace

    scara = dhlab.load_robot("scara")
    fig = plot_workspace(scara, samples=300)
    top = [a for a in fig.axes if a.name != "3d"][0]
    circles = [ln for ln in top.lines if ln.get_linestyle() == "--"]
    radii = sorted(float(np.hypot(*ln.get_xydata().T).max()) for ln in circles)
    assert np.allclose(radii, [0.05, 0.6])
    rays = [ln.get_xydata() for ln in top.lines if ln.get_linestyle() == ":"]
    angles = sorted(math.degrees(math.atan2(r[-1, 1] - r[0, 1], r[-1, 0] - r[0, 0])) for r in rays)
    assert np.allclose(angles, np.degrees(scara.limits[0] + scara.theta[0]))
    assert {t.get_text() for t in top.texts} >= {"q1 = -50°", "q1 = 50°"}
    plt.close(fig)


def test_a_robot_with_a_full_turn_first_joint_has_no_rays():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dhlab.viz import plot_workspace

    fig = plot_workspace(dhlab.load_robot("planar_2r"), samples=200)
    ax = fig.axes[0]
    assert [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    assert not [ln for ln in ax.lines if ln.get_linestyle() == ":"]  # its q1 turns a full turn: no limit rays
    plt.close(fig)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_the_dh_explorers_labels_do_not_overlap(convention):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dhlab import widgets

    ax = widgets.dh_explorer_figure(0.5, 90, 0.3, 30, convention)
    ax.figure.canvas.draw()
    renderer = ax.figure.canvas.get_renderer()
    texts = [t for t in ax.texts if t.get_text()]
    names = {t.get_text() for t in texts}
    assert {"$x_{i-1}$", "$x_{i}$", "$y_{i}$", "d", "a", "α", "θ"} <= names
    boxes = [t.get_window_extent(renderer) for t in texts]
    overlapping = [
        (texts[i].get_text(), texts[j].get_text())
        for i in range(len(boxes))
        for j in range(i)
        if boxes[i].overlaps(boxes[j])
    ]
    assert overlapping == []
    plt.close(ax.figure)


def test_the_explorers_matrix_is_named_a_i_in_latex_for_an_htmlmath_widget():
    from dhlab import widgets

    html = widgets.dh_row_text(0.5, 90, 0.3, 30)
    assert "$A_i$" in html and "A_{i+1}" not in html
    assert "$A_i = {}^{i-1}T_i$" in widgets.dh_row_text(0.5, 90, 0.3, 30, "modified")
    pytest.importorskip("ipywidgets")
    import contextlib
    import io

    with contextlib.redirect_stdout(io.StringIO()):
        panel = widgets.dh_explorer()
    assert type(panel.matrix).__name__ == "HTMLMath"
