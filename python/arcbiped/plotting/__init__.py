"""Pure plotting functions: arrays in, a :class:`matplotlib.figure.Figure` out.

Figures are created without pyplot (no global state, no GUI backend; rendering uses Agg), so
they can be built in worker processes and tests. :func:`save_figure` writes PNG/PDF atomically.
"""

from arcbiped.plotting.joints import plot_joints
from arcbiped.plotting.paper_figures import (
    comparison_figure,
    estimates_figure,
    torques_figure,
    tracking_error_figure,
)
from arcbiped.plotting.save import save_figure
from arcbiped.plotting.stick import plot_stick_figure

__all__ = [
    "comparison_figure",
    "estimates_figure",
    "plot_joints",
    "plot_stick_figure",
    "save_figure",
    "torques_figure",
    "tracking_error_figure",
]
