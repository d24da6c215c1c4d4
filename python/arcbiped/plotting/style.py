"""What every figure shares: the joint and parameter names in words, the line styles that tell
reference from actual without colour, the impact marker and the single figure-level legend.

Joint order and names: docs/conventions.md ("The biped"), q = [q1 … q9]; the parameters
β = [m1, m2, mT] (kg) of docs/model.md §1.1, §1.4. Text uses matplotlib mathtext
(``$\\hat\\beta$``), never literal Unicode combining marks.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike, NDArray

#: q1 … q9 in words (docs/conventions.md; the engine's ``JOINT_NAMES`` with spaces).
JOINT_NAMES = (
    "stance ankle yaw",
    "stance ankle roll",
    "stance ankle pitch",
    "stance knee",
    "stance hip pitch",
    "stance hip roll",
    "swing hip roll",
    "swing hip pitch",
    "swing knee",
)

#: β1 … β3 as (symbol, words).
PARAMETER_NAMES = (
    (r"$m_1$", "lower-limb mass"),
    (r"$m_2$", "upper-limb mass"),
    (r"$m_T$", "trunk mass"),
)

#: Controller cases in words, for titles and legends.
CASE_NAMES = {
    "io_pd": "IO-PD",
    "ac": "AC",
    "rc": "RC",
    "arc": "ARC",
    "computed_torque": "computed torque",
}

TIME_LABEL = "time $t$ (s)"

#: Actual (measured) signals: solid; references and true values: dashed / dash-dot.
#: Keyword arguments of a line (``ax.plot(..., **style)``).
Style = dict[str, Any]

ACTUAL: Style = {"ls": "-", "lw": 1.2, "color": "C0"}
REFERENCE: Style = {"ls": "--", "lw": 1.1, "color": "k"}
#: The impact instants: thin grey dotted verticals.
IMPACT: Style = {"ls": ":", "lw": 0.8, "color": "0.45"}
IMPACT_LABEL = "impact $T_k$ (swing-foot touchdown)"
#: For panels of q or e: the angles jump at an impact because they change coordinates.
IMPACT_LABEL_JOINTS = (
    "impact $T_k$ (touchdown: q switches to the new stance leg's coordinates, so it jumps)"
)

#: Line styles for several runs in one panel (distinguishable in greyscale).
RUN_STYLES: tuple[str | tuple[int, tuple[int, ...]], ...] = (
    "-",
    "--",
    "-.",
    ":",
    (0, (5, 1, 1, 1, 1, 1)),
    (0, (8, 2)),
    (0, (1, 1)),
)

#: Markers for several runs' per-step values.
MARKERS = ("o", "s", "^", "D", "v", "P", "X")


def joint_title(i: int, names: Sequence[str] | None = None) -> str:
    """Panel title of joint i (0-based): "$q_3$: stance ankle pitch"."""
    words = (JOINT_NAMES if names is None else names)[i].replace("_", " ")
    return f"$q_{{{i + 1}}}$: {words}"


def case_name(case: str) -> str:
    """A controller case in words ("arc" → "ARC"; unknown names with spaces)."""
    return CASE_NAMES.get(case, case.replace("_", " "))


#: Above this many impacts in a panel their verticals are drawn fainter (50 full-strength
#: verticals over a 50-step run hide the curves).
MANY_IMPACTS = 12


def mark_impacts(ax: Axes, impacts: ArrayLike) -> None:
    """Dotted verticals at the impact instants (s); fainter above ``MANY_IMPACTS``."""
    times = np.asarray(impacts, dtype=np.float64).ravel()
    faint = {"alpha": 0.35, "lw": 0.5} if len(times) > MANY_IMPACTS else {}
    for t in times:
        ax.axvline(float(t), **{**IMPACT, **faint})


def impact_handle(label: str = IMPACT_LABEL) -> Line2D:
    """The legend entry of :func:`mark_impacts`."""
    return Line2D([], [], label=label, **IMPACT)


def figure_legend(fig: Figure, handles: Sequence[Artist], ncols: int | None = None) -> None:
    """The figure's one legend, below the panels (needs a constrained layout)."""
    fig.legend(
        handles=list(handles),
        loc="outside lower center",
        ncols=ncols if ncols is not None else min(len(handles), 3),
        fontsize=8,
        frameon=False,
    )


def positive(x: ArrayLike) -> NDArray[np.float64]:
    """Values for a log axis: non-positive and non-finite entries become NaN (not drawn)."""
    a = np.asarray(x, dtype=np.float64).ravel()
    return np.where(np.isfinite(a) & (a > 0.0), a, np.nan)
