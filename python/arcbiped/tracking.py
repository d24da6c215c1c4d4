"""ARC and its baselines tracking a joint trajectory on any fixed-base robot loaded from a URDF.

:func:`track` runs one experiment (``biped_dyn::tracking`` in Rust, GIL released),
:func:`track_many` several in parallel; both return :class:`TrackingResult`. A setup is a dict
(or ``None`` for every default) read by Rust with key-path errors; :func:`tracking_setup`
returns it with every default filled in. Keys (docs/urdf.md): ``controller`` (``"arc"``,
``"ac"``, ``"rc"``, ``"io_pd"``), ``uncertain`` (list of ``{kind: "payload"|"mass", link,
offset, true_value, min, max, initial}``; default one payload at the last link, true 2 kg in
[0, 5] kg, estimate from 0), ``gains``, ``reference`` (``{kind: "sines", amplitude, period,
limit_fraction, center}`` or ``{kind: "samples", t, q, qd, qdd}``), ``duration``,
``record_period``, ``initial_error``, ``integrator``, ``timing``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from arcbiped import _native
from arcbiped._native import Robot

Array = NDArray[np.float64]

CONTROLLERS = ("arc", "ac", "rc", "io_pd")


@dataclass(frozen=True)
class TrackingResult:
    """A recorded tracking run. Joint arrays are (rows, n) in :attr:`joint_names` order,
    parameter arrays (rows, p) in :attr:`parameter_names` order; units rad (m), N·m (N), kg."""

    robot: str
    controller: str
    joint_names: tuple[str, ...]
    parameter_names: tuple[str, ...]
    t: Array
    """(rows,) times (s)."""
    q: Array
    qd: Array
    q_d: Array
    """(rows, n) desired positions."""
    qd_d: Array
    u: Array
    """(rows, n) joint torques."""
    beta_hat_raw: Array
    """(rows, p) raw estimate β̂ (β̂(0) for laws that do not adapt)."""
    beta_hat: Array
    """(rows, p) estimate the law uses: π(β̂) for ARC, β̂ for AC, β̂(0) for RC and IO-PD."""
    beta_true: Array
    """(p,) the plant's values."""
    beta_min: Array
    beta_max: Array
    eps_beta: Array
    beta_hat0: Array
    effort_limits: Array
    """(n,) URDF effort limits (inf where none)."""
    completed: bool
    message: str
    integrator: str
    timing: str
    stats: dict[str, int]
    metrics: dict[str, Any]

    @property
    def error(self) -> Array:
        """(rows, n) tracking error e = q − q_d."""
        return self.q - self.q_d


def _rows(values: list[float], width: int) -> Array:
    return np.asarray(values, dtype=np.float64).reshape(-1, width)


def _result(d: Mapping[str, Any]) -> TrackingResult:
    n = len(d["joint_names"])
    p = len(d["parameter_names"])
    joints = {k: _rows(d[k], n) for k in ("q", "qd", "q_d", "qd_d", "u")}
    params = {k: _rows(d[k], p) for k in ("beta_hat_raw", "beta_hat")}
    vectors = {
        k: np.asarray(d[k], dtype=np.float64)
        for k in ("beta_true", "beta_min", "beta_max", "eps_beta", "beta_hat0", "effort_limits")
    }
    return TrackingResult(
        robot=d["robot"],
        controller=d["controller"],
        joint_names=tuple(d["joint_names"]),
        parameter_names=tuple(d["parameter_names"]),
        t=np.asarray(d["t"], dtype=np.float64),
        completed=bool(d["completed"]),
        message=d["message"],
        integrator=d["integrator"],
        timing=d["timing"],
        stats=dict(d["stats"]),
        metrics=dict(d["metrics"]),
        **joints,
        **params,
        **vectors,
    )


def tracking_setup(setup: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """``setup`` with every default filled in (validated; raises on a bad key)."""
    full: dict[str, Any] = _native.tracking_setup(setup)
    return full


def track(robot: Robot, setup: Mapping[str, Any] | None = None) -> TrackingResult:
    """Runs one tracking experiment of ``robot`` (fixed base) with ``setup``.

    :raises InvalidParameterError: a bad key, a link the robot lacks, a true value or initial
        estimate outside its box, a floating base.
    """
    return _result(_native.track(robot, setup))


def track_many(robot: Robot, setups: Iterable[Mapping[str, Any]]) -> list[TrackingResult]:
    """Runs several setups of ``robot`` in parallel (GIL released), in order."""
    return [_result(d) for d in _native.track_batch(robot, list(setups))]
