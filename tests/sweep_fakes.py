"""Stand-ins for the interfaces the sweep codes against, for the sweep tests.

- ``config_module`` / ``paper_setup``: the real ``arcbiped.config``, with ``paper_setup`` going
  through :func:`paper_dict` so a test can pretend the paper setup changed.
- ``fake_batch(dicts)`` / ``fake_run_summaries(setups)``: ``arcbiped.run_summaries`` as a fast
  deterministic function of each setup dict (SHA-256 of its canonical JSON plus a smooth
  "physics" score), so bit-for-bit, resume and backend tests compare meaningful numbers.

Module-level functions only: Dask pickles ``fake_batch`` by reference or by value.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
import types
from collections.abc import Mapping, Sequence
from typing import Any

import pytest

import arcbiped
from arcbiped import config as _config

CASES = _config.CASES


def paper_dict(case: str) -> dict[str, Any]:
    """The real paper setup's dict (a function, so a test can pretend it changed)."""
    return _config.paper_setup(case).to_dict()  # type: ignore[arg-type]


def paper_setup(case: str) -> Any:
    """``arcbiped.config.paper_setup`` through :func:`paper_dict`."""
    return _config.SimulationSetup.from_dict(paper_dict(case))


def _unit(digest: bytes, k: int) -> float:
    """The k-th of 8 uniform numbers in [0, 1) from a SHA-256 digest."""
    return int.from_bytes(digest[4 * k : 4 * k + 4], "little") / 2**32


def _nine(v: Any) -> list[float]:
    """A per-joint setting given as one number or 9 values."""
    return [float(v)] * 9 if isinstance(v, int | float) else [float(x) for x in v]


def _scalar_gain(v: Any) -> float:
    """A gain given as s (meaning s·I) or a matrix (its first diagonal entry)."""
    return float(v) if isinstance(v, int | float) else float(v[0][0])


def fake_summary(d: Mapping[str, Any]) -> dict[str, Any]:
    """Deterministic metrics of one setup dict (the same setup gives the same numbers, in
    whichever form its dict comes: partial, with a number for a matrix, or normalized)."""
    d = _config.SimulationSetup.from_dict(d, validate=False).to_dict()
    digest = hashlib.sha256(json.dumps(d, sort_keys=True).encode()).digest()
    u = [_unit(digest, k) for k in range(8)]
    masses = d["robot"]["masses"]
    pos = _nine(d["simulation"]["initial"]["position_error"])
    sw = d["uncertainty"]["square_wave"]
    amp = 0.0 if sw is None else abs(sw[0])
    gain = _scalar_gain(d["controller"]["gains"]["k_xi"])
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


def fake_run_summaries(setups: Sequence[Any]) -> list[dict[str, Any]]:
    """``arcbiped.run_summaries`` on fake setups."""
    return [fake_summary(s.to_dict()) for s in setups]


def config_module() -> types.ModuleType:
    """The real ``arcbiped.config`` with ``paper_setup`` going through :func:`paper_dict`."""
    mod = types.ModuleType("arcbiped.config")
    for name in dir(_config):
        if not name.startswith("__"):
            setattr(mod, name, getattr(_config, name))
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
