"""``arcbiped track``: ARC against its baselines tracking a joint trajectory on a URDF robot.

Loads the URDF (fixed base), runs the tracking setup (``arcbiped.tracking``; a TOML file with
the setup's keys and an optional ``controllers`` list, default ARC, AC and RC) once per
controller in parallel, and writes into the output directory: ``positions``, ``error``,
``torques`` and ``estimates`` figures (PNG and PDF), ``metrics.json`` and ``metrics.md`` (one
row per controller, with the final estimates, their true values and boxes) and
``config.toml`` (the URDF path, the controllers and the full setup with every default).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomli_w

from arcbiped import Robot
from arcbiped.config import write_atomic
from arcbiped.experiments.common import write_json, write_text
from arcbiped.experiments.config_file import in_file, read_toml
from arcbiped.tracking import CONTROLLERS, TrackingResult, track_many, tracking_setup

#: The controllers compared when neither the config nor the command line names any.
DEFAULT_CONTROLLERS = ("arc", "ac", "rc")


@dataclass(frozen=True)
class TrackReport:
    """What ``arcbiped track`` produced."""

    results: dict[str, TrackingResult]
    files: list[Path]

    @property
    def ok(self) -> bool:
        """Every run reached its duration."""
        return all(r.completed for r in self.results.values())


def check_controllers(controllers: Sequence[str]) -> None:
    """:raises InvalidParameterError: an empty list or an unknown controller."""
    from arcbiped import InvalidParameterError

    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown or not controllers:
        raise InvalidParameterError(
            f"controllers: expected a non-empty list from {list(CONTROLLERS)}, "
            f"got {list(controllers)}"
        )


def read_config(path: str | Path | None) -> tuple[dict[str, Any], tuple[str, ...]]:
    """The setup and the controllers of a config file (``None``: every default), checked
    before any work. The ``urdf`` key of the config.toml this command writes is left out (the
    command line names the robot).

    :raises ConfigFileError: the file is missing or not TOML, or a key is invalid (the file
        and the key named).
    """
    from arcbiped import ArcError

    if path is None:
        return {}, DEFAULT_CONTROLLERS
    data = read_toml(path)
    try:
        controllers = tuple(data.pop("controllers", DEFAULT_CONTROLLERS))
        data.pop("urdf", None)
        check_controllers(controllers)
        tracking_setup(data)
    except ArcError as err:
        raise in_file(path, err) from None
    return data, controllers


def _drop_none(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.3g}"
    if v is None:
        return "–"
    return str(v)


def metrics_record(r: TrackingResult) -> dict[str, Any]:
    """One controller's row: completion, integrator counters and the Rust metrics."""
    return {
        "controller": r.controller,
        "completed": r.completed,
        "message": r.message,
        "integrator": r.integrator,
        "timing": r.timing,
        "stats": r.stats,
        "parameters": {
            name: {
                "true": float(r.beta_true[c]),
                "min": float(r.beta_min[c]),
                "max": float(r.beta_max[c]),
                "initial": float(r.beta_hat0[c]),
                "final_estimate": float(r.beta_hat[-1, c]) if len(r.t) else None,
            }
            for c, name in enumerate(r.parameter_names)
        },
        **r.metrics,
    }


def metrics_markdown(robot: str, results: Mapping[str, TrackingResult]) -> str:
    """The metrics table and the estimates table as Markdown."""
    lines = [
        f"# Tracking on {robot}",
        "",
        "| controller | completed | RMS e (rad) | RMS e, 2nd half | max abs e | final abs e "
        "| RMS u (N·m) | peak u / effort limit | estimate in box |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results.values():
        m = r.metrics
        cells = [
            r.controller,
            r.completed,
            m["rms_error"],
            m["rms_error_second_half"],
            m["max_abs_error"],
            m["final_abs_error"],
            m["rms_torque"],
            m["peak_effort_ratio"],
            m["estimate_in_bounds"],
        ]
        lines.append("| " + " | ".join(_fmt(c) for c in cells) + " |")
    first = next(iter(results.values()))
    if first.parameter_names:
        lines += [
            "",
            "| parameter | true | box | initial | " + " | ".join(results) + " |",
            "|---|---|---|---|" + "---|" * len(results),
        ]
        for c, name in enumerate(first.parameter_names):
            finals = [_fmt(float(r.beta_hat[-1, c])) if len(r.t) else "–" for r in results.values()]
            box = f"[{_fmt(float(first.beta_min[c]))}, {_fmt(float(first.beta_max[c]))}]"
            lines.append(
                f"| {name} | {_fmt(float(first.beta_true[c]))} | {box} "
                f"| {_fmt(float(first.beta_hat0[c]))} | " + " | ".join(finals) + " |"
            )
    return "\n".join(lines) + "\n"


def run_track(
    urdf: str | Path,
    out: str | Path,
    setup: Mapping[str, Any] | None = None,
    controllers: Sequence[str] = DEFAULT_CONTROLLERS,
    formats: Sequence[str] = ("png", "pdf"),
) -> TrackReport:
    """Runs ``setup`` on the robot of ``urdf`` with each of ``controllers`` and writes the
    experiment's files into ``out``.

    :raises InvalidParameterError: an unknown controller or a bad setup key.
    :raises UrdfError: a URDF that cannot be loaded.
    """
    from arcbiped.plotting.save import save_figure
    from arcbiped.plotting.tracking import all_figures

    check_controllers(controllers)
    robot = Robot.from_urdf(str(urdf))
    base = tracking_setup(setup)
    setups = [{**base, "controller": c} for c in controllers]
    results = dict(zip(controllers, track_many(robot, setups), strict=True))
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    runs = list(results.values())
    for stem, fig in all_figures(runs).items():
        files += save_figure(fig, out_dir / stem, formats)
    write_json(out_dir / "metrics.json", {k: metrics_record(r) for k, r in results.items()})
    write_text(out_dir / "metrics.md", metrics_markdown(robot.name, results))
    config = {"urdf": str(urdf), "controllers": list(controllers), **_drop_none(base)}
    config.pop("controller", None)
    write_atomic(out_dir / "config.toml", tomli_w.dumps(config).encode())
    files += [out_dir / "metrics.json", out_dir / "metrics.md", out_dir / "config.toml"]
    return TrackReport(results=results, files=files)
