"""Every figure the commands draw, rendered from synthetic arrays (and one 1-step run) and
checked through matplotlib's objects: axis labels with units, one legend per figure, line
styles that tell reference from actual without colour, log scales, titles in words, mathtext
instead of literal combining marks, failure markers, bounds only for the law that projects,
the clipped torque range, sweep ticks naming the swept values.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.text import Text

import sweep_fakes
from arcbiped import paper_setup, simulate
from arcbiped._native import Biped
from arcbiped.experiments.compare import comparison_run, gains_label
from arcbiped.experiments.fig3 import estimates_plot, run_title, write_run_figures
from arcbiped.plotting import (
    ComparisonRun,
    comparison_figure,
    estimates_figure,
    plot_joints,
    plot_stick_figure,
    torques_figure,
    tracking_error_figure,
    tracking_error_log_figure,
)
from arcbiped.plotting.lyapunov import LyapunovPanel, plot_lyapunov
from arcbiped.plotting.style import JOINT_NAMES, MANY_IMPACTS, mark_impacts

ROOT = Path(__file__).resolve().parent.parent
UNIT = re.compile(r"\((rad|s|N·m|kg|m|J|fraction[^)]*)\)")
SNAKE = re.compile(r"\w_\w")

N = 400
T = np.linspace(0.06, 1.26, N)
IMPACTS = [0.46, 0.86]


def _synthetic_q() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(3)
    q_des = 0.3 * np.sin(np.outer(T, np.arange(1, 10)))
    q = q_des + 0.2 * np.exp(-5 * (T - T[0]))[:, None] + 1e-3 * rng.standard_normal((N, 9))
    return q, q_des


def legend_count(fig: Figure) -> int:
    return len(fig.legends) + sum(ax.get_legend() is not None for ax in fig.axes)


def legend_texts(fig: Figure) -> list[str]:
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    return [t.get_text() for lg in legends for t in lg.get_texts()]


def all_texts(fig: Figure) -> list[str]:
    return [t.get_text() for t in fig.findobj(Text) if t.get_text()]


def without_math(text: str) -> str:
    return re.sub(r"\$[^$]*\$", "", text)


def check_common(fig: Figure, data_axes: list) -> None:
    """One legend; units on every y label and on x labels where drawn; words in titles; no
    literal combining circumflex; the figure renders (mathtext parses)."""
    assert legend_count(fig) == 1
    for ax in data_axes:
        assert UNIT.search(ax.get_ylabel()), f"y label without unit: {ax.get_ylabel()!r}"
        if ax.get_xlabel():
            assert UNIT.search(ax.get_xlabel()), f"x label without unit: {ax.get_xlabel()!r}"
        assert not SNAKE.search(without_math(ax.get_title())), ax.get_title()
    assert any(UNIT.search(ax.get_xlabel()) for ax in data_axes), "no x axis label"
    suptitle = fig.get_suptitle()
    assert not SNAKE.search(without_math(suptitle)), suptitle
    for text in all_texts(fig):
        assert "\u0302" not in text, f"literal combining circumflex in {text!r}"
    FigureCanvasAgg(fig).draw()  # raises on malformed mathtext


def test_joint_names_match_the_engine_and_conventions() -> None:
    assert [n.replace("_", " ") for n in Biped().joint_names] == list(JOINT_NAMES)
    conventions = (ROOT / "docs" / "conventions.md").read_text()
    for i, name in enumerate(JOINT_NAMES):
        assert f"| q{i + 1} | {name} |" in conventions


def test_joint_tracking_reference_dashed_actual_solid() -> None:
    q, q_des = _synthetic_q()
    fig = plot_joints(T, q, q_des, IMPACTS, title="Fig. 3 — ARC, 3 steps: joint angles")
    check_common(fig, fig.axes)
    for i, ax in enumerate(fig.axes):
        styles = {line.get_linestyle() for line in ax.get_lines()}
        assert {"-", "--", ":"} <= styles  # actual, reference, impacts
        assert JOINT_NAMES[i] in ax.get_title()
    texts = legend_texts(fig)
    assert any("actual" in t for t in texts)
    assert any("reference" in t for t in texts)
    assert any("impact" in t for t in texts)


def test_tracking_error_linear_and_log() -> None:
    q, q_des = _synthetic_q()
    lin = tracking_error_figure(T, q, q_des, IMPACTS, "Fig. 3 — ARC: tracking error")
    check_common(lin, lin.axes)
    assert any("q - q_d" in t for t in legend_texts(lin))  # the sign convention
    log = tracking_error_log_figure(T, q, q_des, IMPACTS, "Fig. 3 — ARC: |e|")
    check_common(log, log.axes)
    for i, ax in enumerate(log.axes):
        assert ax.get_yscale() == "log"
        data = ax.get_lines()[0].get_ydata()
        np.testing.assert_allclose(data, np.abs(q[:, i] - q_des[:, i]))
    assert any("0.01 rad" in t for t in legend_texts(log))


def test_torques_clip_the_initial_transient_and_say_so() -> None:
    u = 10 * np.sin(np.outer(T, np.ones(9)) * 20)
    u[0, 2] = -139.0
    fig = torques_figure(T, u, IMPACTS, "Fig. 3 — ARC: joint torques", zoom_after=0.1)
    check_common(fig, fig.axes)
    ax = fig.axes[2]
    lo, hi = ax.get_ylim()
    assert -139.0 < lo < -10.0
    assert hi < 12.0
    notes = [t.get_text() for t in ax.texts]
    assert any("-139" in n and "off scale" in n for n in notes)
    assert any("initial-reset transient" in t for t in legend_texts(fig))
    # a panel that stays in range is not clipped and carries no note
    assert not fig.axes[0].texts
    unclipped = torques_figure(T, np.clip(u, -10, 10), IMPACTS, "u", zoom_after=0.1)
    assert not any("transient" in t for t in legend_texts(unclipped))


def test_estimates_raw_projected_true_bounds() -> None:
    used = np.tile([2.7, 2.1, 10.8], (N, 1)) - np.linspace(0, 1, N)[:, None]
    raw = used - np.linspace(0, 3, N)[:, None]
    true, lo, hi = [0.4, 0.8, 4.8], [-1.1, -0.4, -1.2], [3.4, 2.3, 16.8]
    fig = estimates_figure(T, used, true, IMPACTS, "ARC estimates", beta_hat_raw=raw,
                           bounds=(lo, hi))  # fmt: skip
    check_common(fig, fig.axes)
    texts = legend_texts(fig)
    for word in ("projected", "raw", "true", "projection bounds", "impact"):
        assert any(word in t for t in texts), word
    assert any(r"\hat\beta_\pi" in t for t in texts)
    for j, ax in enumerate(fig.axes):
        ys = [tuple(np.atleast_1d(line.get_ydata())) for line in ax.get_lines()]
        assert (lo[j], lo[j]) in ys
        assert (hi[j], hi[j]) in ys
        assert (true[j], true[j]) in ys
        styles = [line.get_linestyle() for line in ax.get_lines()]
        assert {"-", "--", "-."} <= set(styles)
    ac = estimates_figure(T, used, true, IMPACTS, "AC estimates")
    check_common(ac, ac.axes)
    assert not any("bounds" in t or "raw" in t for t in legend_texts(ac))
    for j, ax in enumerate(ac.axes):
        ys = [tuple(np.atleast_1d(line.get_ydata())) for line in ax.get_lines()]
        assert (lo[j], lo[j]) not in ys
        assert (hi[j], hi[j]) not in ys


def test_comparison_marks_failures_and_names_gains() -> None:
    runs = []
    for k, label in enumerate(["Case 1 IO-PD ($K_p = 100\\,I$)", r"Case 2 AC ($K_\xi = 60\,I$)"]):
        n = 100 if k == 0 else N
        runs.append(
            ComparisonRun(label, T[:n], np.geomspace(0.2, 1e-3, n), np.linspace(139, 20, n),
                          outcome="step_too_long" if k == 0 else "completed",
                          failure_t=float(T[n - 1]) if k == 0 else None,
                          step_end_t=IMPACTS[:k + 1], step_end_e=[0.05, 0.01][:k + 1])
        )  # fmt: skip
    fig = comparison_figure(runs, "Cases 1–4 — 3 steps")
    check_common(fig, fig.axes)
    ax_e, ax_s, ax_u = fig.axes
    assert ax_e.get_yscale() == "log"
    assert ax_s.get_yscale() == "log"
    per_step = [line for line in ax_s.get_lines() if line.get_marker() not in ("None", "")]
    assert [list(line.get_xdata()) for line in per_step] == [IMPACTS[:1], IMPACTS]
    assert len({line.get_marker() for line in per_step}) == 2
    texts = legend_texts(fig)
    assert any("K_\\xi = 60" in t for t in texts)
    assert any("step too long at t = " in t for t in texts)
    assert any("×" in t for t in texts)
    for ax in (ax_e, ax_u):
        crosses = [line for line in ax.get_lines() if line.get_marker() == "x"]
        assert len(crosses) == 1
        assert crosses[0].get_xdata()[0] == pytest.approx(T[99])
        assert any(a.get_text() == "step too long" for a in ax.texts)
    run_styles = [line.get_linestyle() for line in ax_e.get_lines()[:2]]
    assert len(set(run_styles)) == 2


def test_lyapunov_log_one_legend_mathtext() -> None:
    v = np.geomspace(1.0, 1e-4, N)
    panel = LyapunovPanel(
        label="corrected composite bound — holds", t=T, v=v, v_z=0.6 * v, v_xi=0.4 * v,
        post_t=[T[0], *IMPACTS], post_v=[1.0, 1e-2, 1e-3], bound_t=IMPACTS,
        bound_v=[2e-2, 2e-3], pre_bound_v=[3e-2, 3e-3],
    )  # fmt: skip
    fig = plot_lyapunov([panel, panel], IMPACTS, "Theorem 1: $V_t$ along the run")
    check_common(fig, fig.axes)
    assert all(ax.get_yscale() == "log" for ax in fig.axes)
    assert any(r"V_\xi" in t for t in legend_texts(fig))


def test_stick_figure_axis_labels_clear_of_ticks() -> None:
    poses = np.zeros((5, 8, 3))
    poses[:, :, 0] = np.linspace(0, 1.2, 5)[:, None] + np.linspace(0, 0.2, 8)[None, :]
    poses[:, :, 1] = np.linspace(-0.1, 0.1, 8)[None, :]
    poses[:, :, 2] = np.linspace(0, 1.0, 8)[None, :]
    segments = [(i, i + 1) for i in range(7)]
    fig = plot_stick_figure(poses, segments, np.linspace(0, 2, 5), title="Walk — ARC")
    assert legend_count(fig) == 1
    ax = fig.axes[0]
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        assert UNIT.search(axis.label.get_text())
        label_box = axis.label.get_window_extent(renderer)
        assert fig.bbox.contains(label_box.x0, label_box.y0), axis.label.get_text()
        assert fig.bbox.contains(label_box.x1, label_box.y1), axis.label.get_text()
        for tick in axis.get_ticklabels():
            if tick.get_text():
                assert not label_box.overlaps(tick.get_window_extent(renderer)), (
                    f"{axis.label.get_text()} overprints tick {tick.get_text()}"
                )


def test_sweep_figures_label_cells_with_swept_values(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sweep_fakes.install(monkeypatch)
    from arcbiped.sweep import build_plan, load_spec, run_sweep
    from arcbiped.sweep.summary import distribution_figure, success_figure, summary_rows

    tiny = ROOT / "examples" / "sweeps" / "tiny.toml"
    spec, _ = load_spec(tiny)
    plan = build_plan(spec)
    result = run_sweep(tiny, tmp_path / "s", progress=False, figures=False)
    rows = summary_rows(result.results, plan)
    labels = [c.label for c in plan.cells]
    assert any("k_xi=40" in label for label in labels)
    for fig in (
        success_figure(rows, plan),
        distribution_figure(result.results, plan, "final_error_inf", "e (rad)", "final error"),
    ):
        assert legend_count(fig) == 1
        ax = fig.axes[0]
        FigureCanvasAgg(fig).draw()
        assert [t.get_text() for t in ax.get_xticklabels()] == labels
        assert "controller.gains.k_xi" in ax.get_xlabel()
        assert ax.get_ylabel()
    # each box says how many completed runs it summarises
    box = distribution_figure(result.results, plan, "final_error_inf", "e (rad)", "final error")
    counts = [t.get_text() for t in box.axes[0].texts if t.get_text().startswith("n = ")]
    completed = [r["success_rate"] * spec.samples for r in rows]
    assert counts == [f"n = {round(c)}/{spec.samples}" for c in completed]


def test_run_figures_of_a_one_step_run(tmp_path: Path) -> None:
    """The experiments' figures from a real 1-step ARC and AC run: titles, raw estimate,
    bounds only for ARC, gains in the comparison legend."""
    arc = simulate(paper_setup("arc"), steps=1)
    ac = simulate(paper_setup("ac"), steps=1)
    rc = simulate(paper_setup("rc"), steps=1)
    raw = arc.beta_hat_raw
    assert raw is not None
    assert raw.shape == (len(arc.t), 3)
    np.testing.assert_allclose(raw[0], arc.setup.controller.gains.beta_hat0)
    assert ac.beta_hat_raw is not None
    np.testing.assert_array_equal(ac.beta_hat_raw, ac.beta_hat)  # AC uses β̂ unprojected
    assert rc.beta_hat_raw is None
    assert run_title("Fig. 3", arc) == "Fig. 3 — ARC, 1 step"
    paths = write_run_figures(arc, tmp_path, run_title("Fig. 3", arc))
    names = {p.name for p in paths}
    for stem in ("tracking", "tracking_error", "tracking_error_log", "estimates", "torques"):
        assert f"{stem}.png" in names
    arc_est = estimates_plot(arc, "ARC")
    assert any("projection bounds" in t for t in legend_texts(arc_est))
    assert any("raw" in t for t in legend_texts(arc_est))
    ac_est = estimates_plot(ac, "AC")
    assert not any("bounds" in t or "raw" in t for t in legend_texts(ac_est))
    assert gains_label(ac.setup) == r"$K_\xi = 60\,I$, $\Gamma = 40\,I$"
    fig = comparison_figure(
        [comparison_run(r, gains_label(r.setup)) for r in (arc, ac, rc)], "Cases — 1 step"
    )
    check_common(fig, fig.axes)


def test_many_impacts_are_drawn_fainter() -> None:
    """Over a long run the impact verticals stay visible without hiding the curves."""
    for n, alpha in ((3, None), (MANY_IMPACTS + 1, 0.35)):
        ax = Figure().add_subplot()
        mark_impacts(ax, np.linspace(0.4, 20.0, n))
        assert len(ax.lines) == n
        assert {line.get_alpha() for line in ax.lines} == {alpha}
