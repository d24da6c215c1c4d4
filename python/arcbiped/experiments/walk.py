"""``arcbiped walk``: one walk, its joint plots, a 3-D stick-figure strip and the data.

Default: exact-model computed torque, no unmodeled term, starting on the reference at s = 0
(``walk_setup``), which shows that the plant and the gait walk.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from arcbiped._native import Biped
from arcbiped.config import (
    ControllerCase,
    InitialCondition,
    SimulationSetup,
    UncertaintySpec,
    paper_setup,
)
from arcbiped.experiments.common import metrics_markdown, metrics_record, write_json, write_text
from arcbiped.experiments.runner import run_one
from arcbiped.plotting import case_name, plot_joints, plot_stick_figure, save_figure
from arcbiped.simulation import SimulationResult

__all__ = ["run_walk", "walk_setup", "world_skeletons"]


def walk_setup(steps: int = 4, case: ControllerCase = "computed_torque") -> SimulationSetup:
    """The paper's robot and gait with ``case`` (paper gains), no unmodeled term, starting on
    the reference at s = 0, walking ``steps`` steps."""
    base = paper_setup(case)
    zeros = tuple(0.0 for _ in base.simulation.initial.position_error)
    on_reference = InitialCondition(start_phase=0.0, position_error=zeros, velocity_error=zeros)
    return base.replace(
        uncertainty=UncertaintySpec(baseline=False),
        simulation=dataclasses.replace(base.simulation, steps=steps, initial=on_reference),
    )


def world_skeletons(
    result: SimulationResult, every: float = 0.1
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[tuple[int, int]]]:
    """Poses every ``every`` seconds in world coordinates accumulated across steps.

    Each step's coordinates have the origin at its stance ankle and the world frame only
    translates at impacts (docs/conventions.md), so step k's offset is the sum of the
    previous steps' landing points (the swing foot at each pre-impact state).

    :returns: (times (P,), points (P, 8, 3) m, segments).
    """
    masses = result.setup.robot.masses
    bipeds = {side: Biped(masses, side) for side in ("left", "right")}
    offsets = {1: np.zeros(3)}
    for rec in result.steps:
        landing = bipeds[rec.side].skeleton(rec.q_minus)[-1]
        offsets[rec.index + 1] = offsets[rec.index] + landing
    times: list[float] = []
    poses: list[NDArray[np.float64]] = []
    next_t = float(result.t[0]) if len(result.t) else 0.0
    for i, t in enumerate(result.t):
        last = i == len(result.t) - 1
        if t + 1e-12 < next_t and not last:
            continue
        k = int(result.step[i])
        side = "left" if int(result.side[i]) == 0 else "right"
        poses.append(offsets.get(k, offsets[max(offsets)]) + bipeds[side].skeleton(result.q[i]))
        times.append(float(t))
        next_t = float(t) + every
    segments = bipeds["left"].skeleton_segments
    return np.array(times), np.array(poses).reshape(-1, 8, 3), segments


def run_walk(
    out: str | os.PathLike[str],
    setup: SimulationSetup | None = None,
    *,
    steps: int | None = None,
    quiet: bool = False,
) -> tuple[SimulationResult, list[Path]]:
    """Runs the walk and writes ``joints.{png,pdf}``, ``stick_figure.{png,pdf}``,
    ``metrics.json`` (``{"experiment": "walk", "cases": {case: record}}``, the record of
    :func:`~arcbiped.experiments.common.metrics_record`, docs/metrics.md), ``metrics.md``,
    ``config.toml`` (the setup) and ``result.npz`` (the trajectories) into ``out``, each
    atomically. The setup is checked before ``out`` is created.

    :returns: the result and the written paths.
    :raises InvalidParameterError: an invalid setup (the key named), before anything is written.
    """
    s = walk_setup() if setup is None else setup
    if steps is not None:
        s = s.with_steps(steps)
    s.normalized()
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    c = s.controller.case
    label = f"walk: {c}, {s.simulation.steps} steps, {s.simulation.integrator}"
    if not quiet:
        print(f"running {label}", flush=True)
    result = run_one(s, "simulating")
    paths: list[Path] = []
    config_path = out_dir / "config.toml"
    s.to_toml(config_path)
    paths.append(config_path)
    npz = out_dir / "result.npz"
    result.save_npz(npz)
    paths.append(npz)

    title = (
        f"Walk — {case_name(c)}: {result.outcome.kind.replace('_', ' ')}, "
        f"{len(result.steps)} of {s.simulation.steps} steps ({result.integrator})"
    )
    fig = plot_joints(result.t, result.q, result.q_des, result.impact_times, title=title)
    paths += save_figure(fig, out_dir / "joints")
    times, points, segments = world_skeletons(result)
    fig = plot_stick_figure(points, segments, times, title=title)
    paths += save_figure(fig, out_dir / "stick_figure")

    doc: dict[str, Any] = {"experiment": "walk", "cases": {c: metrics_record(result)}}
    write_json(out_dir / "metrics.json", doc)
    write_text(
        out_dir / "metrics.md", f"# Walk — {case_name(c)}\n\n" + metrics_markdown(doc["cases"])
    )
    paths += [out_dir / "metrics.json", out_dir / "metrics.md"]
    if not quiet:
        durations = ", ".join(f"{d:.4f}" for d in result.step_durations)
        print(
            f"outcome {result.outcome.kind} after {len(result.steps)} steps "
            f"(durations {durations} s; wall {result.wall_time:.2f} s)"
        )
        print(f"results in {out_dir}/: " + ", ".join(p.name for p in paths))
    return result, paths
