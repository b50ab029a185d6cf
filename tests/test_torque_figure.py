"""The torque figure (Fig. 5.8a): its legend in one row above the panels (not a third of the width beside them),
the requested torque dashed and drawn over the applied one."""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

from walkctl.report.figures import plot_torque


def test_legend_above_and_requested_dashed_over_applied() -> None:
    t = np.linspace(0.0, 2.0, 400)
    requested = 30 * np.sin(3 * t)[:, None] * [1.0, 0.5]
    applied = np.clip(requested, -20, 20)
    fig = plot_torque(t, applied, requested, np.array([0.7, 1.4]), tau_max=20.0, title="walk",
                      t_free=t, tau_free=requested * 1.1, actuator_names=["hip", "knee"])
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(renderer)
    width, _ = canvas.get_width_height()
    top = max(ax.get_window_extent(renderer).y1 for ax in fig.axes)
    assert legend.y0 >= top - 1  # above every panel: no width taken from the plots
    for ax in fig.axes:
        assert ax.get_legend() is None
        assert ax.get_window_extent(renderer).width > 0.85 * width
    labels = [text.get_text() for text in fig.legends[0].get_texts()]
    assert labels[:2] == ["applied", "requested"] and "without saturation" in labels
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    assert lines["requested"].get_linestyle() == "--" and lines["applied"].get_linestyle() == "-"
    assert lines["requested"].get_zorder() > lines["applied"].get_zorder()
