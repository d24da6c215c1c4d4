"""Pure plotting functions: arrays in, a :class:`matplotlib.figure.Figure` out.

Figures are created without pyplot (no global state, no GUI backend; rendering uses Agg), so
they can be built in worker processes and tests. :func:`save_figure` writes PNG/PDF atomically.
"""

from arcbiped.plotting.joints import plot_joints
from arcbiped.plotting.save import save_figure
from arcbiped.plotting.stick import plot_stick_figure

__all__ = ["plot_joints", "plot_stick_figure", "save_figure"]
