"""Stand-ins for the interfaces the sweep codes against, for the sweep tests.

- ``FakeSimulationSetup`` / ``paper_setup``: ``arcbiped.config`` with the documented nested
  dict schema; ``from_dict`` is strict (same keys as the paper setup, 3 masses, 9 errors).
- ``fake_batch(dicts)`` / ``fake_run_summaries(setups)``: ``arcbiped.run_summaries`` as a fast
  deterministic function of each setup dict (SHA-256 of its canonical JSON plus a smooth
  "physics" score), so bit-for-bit, resume and backend tests compare meaningful numbers.

Module-level functions only: Dask pickles ``fake_batch`` by reference or by value.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import sys
import types
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import pytest

import arcbiped

CASES = ("io_pd", "ac", "rc", "arc", "computed_torque")


def paper_dict(case: str) -> dict[str, Any]:
    if case not in CASES:
        raise arcbiped.InvalidParameterError(f"unknown case {case!r}")
    return {
        "robot": {
            "masses": [0.4, 0.8, 4.8],
            "geometry": {"shank": 0.4, "thigh": 0.4, "hip_width": 0.15},
        },
        "gait": {"step_period": 0.5, "step_length": 0.2, "degree": 5},
        "controller": {
            "case": case,
            "gains": {
                "k_xi": 60.0 if case == "ac" else 40.0,
                "k_s": 20.0,
                "phi": 30.0,
                "eps1": 1.0,
                "eps2": 0.5,
                "gamma": 40.0,
                "beta_min": [-1.1, -0.4, -1.2],
                "beta_max": [3.4, 2.3, 16.8],
                "eps_beta": 0.01,
                "h_f": 30.0,
                "beta_hat0": [2.7, 2.1, 10.8],
                "compensator": {"b_c": 100.0, "d_c": 20.0},
            },
            "kp": 100.0,
            "kd": 20.0,
            "torque_limit": None,
        },
        "uncertainty": {"baseline": True, "square_wave": None, "friction": None},
        "noise": None,
        "simulation": {
            "steps": 3,
            "integrator": {"method": "dopri5", "rtol": 1e-8, "atol": 1e-10},
            "initial": {
                "start_phase": 0.15,
                "position_error": [0.2] * 9,
                "velocity_error": [0.3] * 9,
            },
        },
    }


def _same_keys(a: Any, b: Any, where: str) -> None:
    if isinstance(a, Mapping):
        if not isinstance(b, Mapping) or set(a) != set(b):
            raise arcbiped.InvalidParameterError(f"{where}: keys differ")
        for k in a:
            if a[k] is not None and b[k] is not None:
                _same_keys(a[k], b[k], f"{where}.{k}")


@dataclass(frozen=True)
class FakeSimulationSetup:
    data: Mapping[str, Any]

    def to_dict(self) -> dict[str, Any]:
        return copy.deepcopy(dict(self.data))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> FakeSimulationSetup:
        _same_keys(paper_dict(d["controller"]["case"]), d, "setup")
        if len(d["robot"]["masses"]) != 3 or min(d["robot"]["masses"]) <= 0:
            raise arcbiped.InvalidParameterError("robot.masses: 3 positive masses")
        for k in ("position_error", "velocity_error"):
            if len(d["simulation"]["initial"][k]) != 9:
                raise arcbiped.InvalidParameterError(f"simulation.initial.{k}: 9 values")
        if not isinstance(d["simulation"]["steps"], int) or d["simulation"]["steps"] < 1:
            raise arcbiped.InvalidParameterError("simulation.steps ≥ 1")
        return cls(copy.deepcopy(dict(d)))


def paper_setup(case: str) -> FakeSimulationSetup:
    return FakeSimulationSetup(paper_dict(case))


def _unit(digest: bytes, k: int) -> float:
    """The k-th of 8 uniform numbers in [0, 1) from a SHA-256 digest."""
    return int.from_bytes(digest[4 * k : 4 * k + 4], "little") / 2**32


def fake_summary(d: Mapping[str, Any]) -> dict[str, Any]:
    """Deterministic metrics of one setup dict (the same dict gives the same numbers)."""
    digest = hashlib.sha256(json.dumps(d, sort_keys=True).encode()).digest()
    u = [_unit(digest, k) for k in range(8)]
    masses = d["robot"]["masses"]
    pos = d["simulation"]["initial"]["position_error"]
    sw = d["uncertainty"]["square_wave"]
    amp = 0.0 if sw is None else abs(sw[0])
    gain = d["controller"]["gains"]["k_xi"]
    steps = d["simulation"]["steps"]
    case = d["controller"]["case"]
    # A smooth "difficulty": larger errors and disturbances, smaller gains fail more often.
    difficulty = sum(abs(p) for p in pos) / 3.0 + amp / 10.0 - gain / 100.0 + 0.3 * u[0]
    difficulty -= {"arc": 0.3, "rc": 0.2, "ac": 0.1}.get(case, 0.0)
    completed = difficulty < 0.45
    outcome = "completed" if completed else ("fell", "scuffed", "diverged")[int(3 * u[1])]
    done = steps if completed else min(steps - 1, int(u[2] * steps))
    err = math.exp(-gain / 40.0) * (0.01 + 0.1 * u[3])
    beta_hat = [m + (0.5 - u[4 + i]) * m for i, m in enumerate(masses)]
    beta_err = math.sqrt(sum((b - m) ** 2 for b, m in zip(beta_hat, masses, strict=True)))
    per_step = [
        {
            "index": k + 1,
            "rms_error": [err * (1 + 0.1 * j) / (k + 1) for j in range(9)],
            "final_error_inf": err / (k + 1),
            "duration": 0.5 + 0.01 * u[5],
            "planned_duration": 0.5,
        }
        for k in range(done)
    ]
    return {
        "outcome": outcome,
        "steps_completed": done,
        "failure_t": math.nan if completed else 0.5 * done + 0.3 * u[6],
        "time_to_threshold": 0.2 + u[6],
        "settling_time": 0.4 + u[7],
        "final_error_inf": err if completed else 1.0 + u[3],
        "beta_error_final": beta_err,
        "unmodeled_norm_max": 27.0 * u[2] + amp * 3.0,
        "duration": 0.5 * done,
        "rhs_evals": 1000 + int(1e5 * u[5]),
        "u_peak": [100.0 * u[j % 8] + j for j in range(9)],
        "u_rms": [10.0 * u[(j + 3) % 8] + j for j in range(9)],
        "chattering": [u[(j + 5) % 8] for j in range(9)],
        "beta_hat_final": beta_hat,
        "steps": per_step,
    }


def fake_batch(setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A batch function for ``run_sweep(batch=...)`` (picklable for Dask)."""
    return [fake_summary(s) for s in setups]


def fake_run_summaries(setups: Sequence[FakeSimulationSetup]) -> list[dict[str, Any]]:
    """``arcbiped.run_summaries`` on fake setups."""
    return [fake_summary(s.to_dict()) for s in setups]


def config_module() -> types.ModuleType:
    mod = types.ModuleType("arcbiped.config")
    mod.SimulationSetup = FakeSimulationSetup  # type: ignore[attr-defined]
    mod.paper_setup = paper_setup  # type: ignore[attr-defined]
    return mod


def install(monkeypatch: pytest.MonkeyPatch, run_summaries: bool = True) -> None:
    """Substitutes ``arcbiped.config`` (and ``arcbiped.run_summaries``) for one test."""
    mod = config_module()
    monkeypatch.setitem(sys.modules, "arcbiped.config", mod)
    monkeypatch.setattr(arcbiped, "config", mod, raising=False)
    if run_summaries:
        monkeypatch.setattr(arcbiped, "run_summaries", fake_run_summaries, raising=False)


def install_globally() -> None:
    """The same, for a subprocess (no monkeypatch there)."""
    mod = config_module()
    sys.modules["arcbiped.config"] = mod
    arcbiped.config = mod  # type: ignore[attr-defined]
    arcbiped.run_summaries = fake_run_summaries  # type: ignore[attr-defined]
