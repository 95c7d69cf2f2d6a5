"""Plotting (reads results only, never simulates). One module per topic."""

from __future__ import annotations

from .legibility import LEGIBLE_PX, min_font_pt, rendered_font_px
from .style import (
    CONTROLLER_COLORS,
    apply_style,
    controller_color,
    new_figure,
    save_figure,
)

__all__ = ["apply_style", "save_figure", "controller_color", "new_figure", "CONTROLLER_COLORS",
           "LEGIBLE_PX", "min_font_pt", "rendered_font_px",
           "plot_paths"]


def plot_paths(results, trial: int = 0, ax=None):
    """Paths of several controllers' results (mapping name → SimulationResult) and the
    reference; returns the axes."""
    import matplotlib.pyplot as plt

    apply_style()
    if ax is None:
        _, ax = plt.subplots()
    ref = None
    for name, res in results.items():
        ax.plot(res.x[:, trial], res.y[:, trial], color=controller_color(name), label=name)
        ref = res.reference
    if ref is not None:
        ax.plot(ref.x, ref.y, "k--", lw=1.0, label="reference")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    return ax
