"""Metrics of a sampled controller against its sample rate (``arcbiped rates``): one panel
per metric, one line per controller variant against the rate (log axis), and each case's
continuous-time value as a horizontal line."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from matplotlib.figure import Figure

__all__ = ["RateSeries", "rates_figure"]


@dataclass(frozen=True)
class RateSeries:
    """One controller variant: its metric values at each rate (None where the run failed or
    the metric is undefined) and the case whose continuous-time line it is compared with."""

    label: str
    case: str
    rates: Sequence[float]
    values: Mapping[str, Sequence[float | None]]


def rates_figure(
    series: Sequence[RateSeries],
    continuous: Mapping[str, Mapping[str, float | None]],
    metrics: Sequence[tuple[str, str]],
    title: str,
) -> Figure:
    """``metrics`` are (key, axis label) pairs; ``continuous[case][key]`` the continuous-time
    value of each case (dashed line). Positive values are drawn on log axes; failed runs
    (None) leave a gap, marked by an x on the bottom axis."""
    fig = Figure(figsize=(11.0, 3.0 * ((len(metrics) + 1) // 2)))
    axes = fig.subplots((len(metrics) + 1) // 2, 2, squeeze=False).ravel()
    markers = "osD^v<>ph*"
    lines = []
    for ax, (key, label) in zip(axes, metrics, strict=False):
        plotted = False
        for i, s in enumerate(series):
            drawn = [(r, v) for r, v in zip(s.rates, s.values[key], strict=True) if v and v > 0]
            xs, ys = [r for r, _ in drawn], [v for _, v in drawn]
            plotted = plotted or bool(drawn)
            (line,) = ax.plot(xs, ys, marker=markers[i % len(markers)], label=s.label)
            failed = [r for r, v in zip(s.rates, s.values[key], strict=True) if v is None]
            if failed:
                ax.plot(
                    failed,
                    [0.0] * len(failed),
                    "x",
                    color=line.get_color(),
                    transform=ax.get_xaxis_transform(),
                    clip_on=False,
                )
            if key == metrics[0][0]:
                lines.append(line)
        for case, values in continuous.items():
            v = values.get(key)
            if v is not None and v > 0:
                ax.axhline(v, linestyle="--", linewidth=1.0, color="0.4")
                ax.annotate(
                    f"{case} continuous",
                    (1.0, v),
                    xycoords=("axes fraction", "data"),
                    fontsize=6,
                    ha="right",
                    va="bottom",
                    color="0.3",
                )
        ax.set_xscale("log")
        if plotted:
            ax.set_yscale("log")
        else:
            ax.text(0.5, 0.5, "no completed run", transform=ax.transAxes, ha="center")
        ax.set_xlabel("sample rate (Hz)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", linewidth=0.3)
    for ax in axes[len(metrics) :]:
        ax.set_visible(False)
    fig.legend(
        handles=lines,
        loc="upper center",
        bbox_to_anchor=(0.5, 0.97),
        ncol=min(4, len(lines)),
        fontsize=7,
    )
    fig.suptitle(title, y=0.995, fontsize=9)
    fig.subplots_adjust(top=0.86, hspace=0.45, wspace=0.3)
    return fig
