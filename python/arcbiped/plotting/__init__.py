"""Pure plotting functions: arrays in, a :class:`matplotlib.figure.Figure` out.

Figures are created without pyplot (no global state, no GUI backend; rendering uses Agg), so
they can be built in worker processes and tests. Each has one figure-level legend, units on
every axis and line styles that do not rely on colour (``style``). :func:`save_figure` writes
PNG/PDF atomically.
"""

from arcbiped.plotting.comparison import ComparisonRun, comparison_figure
from arcbiped.plotting.joints import plot_joints
from arcbiped.plotting.paper_figures import (
    estimates_figure,
    torques_figure,
    tracking_error_figure,
    tracking_error_log_figure,
)
from arcbiped.plotting.save import save_figure
from arcbiped.plotting.stick import plot_stick_figure
from arcbiped.plotting.style import case_name

__all__ = [
    "ComparisonRun",
    "case_name",
    "comparison_figure",
    "estimates_figure",
    "plot_joints",
    "plot_stick_figure",
    "save_figure",
    "torques_figure",
    "tracking_error_figure",
    "tracking_error_log_figure",
]
