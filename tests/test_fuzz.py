"""The bad-input catalogue (one row per class of the robustness issue) and a short bounded
fuzz run (``scripts/fuzz.py``; long runs: ``nice -n 19 python scripts/fuzz.py --executions
1000000``). Every row ends within seconds with a typed ``ArcError`` naming its key, or with a
structured outcome."""

from __future__ import annotations

import importlib.util
import math
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

import arcbiped
from arcbiped import ArcError, InvalidParameterError, _native

ROOT = Path(__file__).resolve().parent.parent
#: Each catalogue row must end within this time (the issue: "ends within seconds").
ROW_TIME_LIMIT_S = 10.0
#: Executions of the bounded fuzz run in the test suite.
SUITE_FUZZ_EXECUTIONS = 1500


def fuzz_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("arcbiped_fuzz", ROOT / "scripts" / "fuzz.py")
    assert spec is not None
    assert spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # its dataclasses resolve their annotations there
    spec.loader.exec_module(mod)
    return mod


def sim(**sections: Any) -> dict[str, Any]:
    return {"simulation": {"steps": 1, **sections}}


#: (class of the issue, input setup dict, the key path the error must name)
REFUSED: list[tuple[str, dict[str, Any], str]] = [
    ("allocation", {"gait": {"fit_samples": 10**9}}, "gait.fit_samples"),
    ("allocation", {"gait": {"fit_samples": 10**8}}, "gait.fit_samples"),
    ("allocation", {"gait": {"bezier_degree": 1000}}, "gait.bezier_degree"),
    ("allocation", {"gait": {"phase_range": [-1e300, 1e300]}}, "gait.phase_range"),
    ("allocation", sim(record_period=1e-9), "simulation.record_period"),
    ("no end", sim(integrator={"method": "rk4", "dt": 1e-18}), "simulation.integrator.dt"),
    (
        "no end",
        sim(timing={"mode": "sampled", "control_period": 1e-300}),
        "simulation.timing.control_period",
    ),
    ("no end", {"simulation": {"steps": 10**9}}, "simulation.steps"),
    ("no end", {"controller": {"gains": {"eps1": 1e-300}}}, "controller.gains.eps1"),
    ("no end", {"controller": {"gains": {"phi": 1e-300}}}, "controller.gains.phi"),
    ("no end", {"controller": {"gains": {"k_xi": 1e9}}}, "controller.gains.k_xi"),
    ("no end", {"uncertainty": {"friction": [1.0, 1e-300, 0.0]}}, "uncertainty.friction[1]"),
    ("silent lie", sim(record_period=1e-300), "simulation.record_period"),
    ("silent lie", {"controller": {"gains": {"beta_hat0": [2.7, 2.1, 100.0]}}}, "beta_hat0"),
    (
        "silent lie",
        sim(integrator={"method": "dopri5", "rtol": 1e-300, "atol": 1e-10}),
        "simulation.integrator.rtol",
    ),
    ("budget", sim(budget={"min_step": 0.0}), "simulation.budget.min_step"),
    ("budget", sim(budget={"rhs_evals_per_step": 0}), "simulation.budget.rhs_evals_per_step"),
]


def timed(run: Callable[[], Any]) -> Any:
    start = time.monotonic()
    out = run()
    assert time.monotonic() - start < ROW_TIME_LIMIT_S
    return out


@pytest.mark.parametrize(("kind", "setup", "key"), REFUSED, ids=[r[2] for r in REFUSED])
def test_the_catalogue_is_refused_before_any_work(
    kind: str, setup: dict[str, Any], key: str
) -> None:
    def run() -> None:
        with pytest.raises(ArcError, match=re.escape(key)) as info:
            _native.simulate(setup)
        print(f"{kind}: {info.value}")

    timed(run)
    with pytest.raises(InvalidParameterError):
        _native.normalize_setup(setup)


def test_a_fall_limit_above_the_starting_hip_is_refused() -> None:
    setup = sim(limits={"min_hip_height": 5.0})
    with pytest.raises(InvalidParameterError, match=r"simulation\.limits\.min_hip_height"):
        timed(lambda: _native.simulate(setup))
    with pytest.raises(InvalidParameterError, match="min_hip_height"):
        _native.run_summaries([sim(), setup])


@pytest.mark.parametrize("b_c", [0.5, 1.0, 25.0])
def test_hurwitz_compensator_gains_end(b_c: float) -> None:
    # these once hung inside the Schur decomposition of the Hurwitz check
    tree = timed(lambda: _native.normalize_setup({"controller": {"gains": {"b_c": b_c}}}))
    assert tree["controller"]["gains"]["b_c"][0][0] == b_c


def test_a_crawling_start_ends_as_a_structured_outcome() -> None:
    # 3 rad on every joint took 237 s and 26 M evaluations for one step (DOPRI5)
    setup = sim(
        integrator={"method": "dopri5", "rtol": 1e-8, "atol": 1e-10},
        initial={"position_error": 3.0},
        limits={"min_hip_height": -1.0},
        budget={"rhs_evals_per_step": 30_000},
    )
    r = timed(lambda: _native.simulate(setup))
    assert r["outcome"]["kind"] == "budget_exceeded"
    assert r["outcome"]["step"] == 1
    assert np.isfinite(r["outcome"]["t"])


def test_numpy_scalars_are_numbers_everywhere() -> None:
    setup = {
        "controller": {"gains": {"phi": np.float32(0.5), "k_xi": np.int64(40)}},
        "simulation": {"steps": np.int64(1)},
    }
    s = arcbiped.SimulationSetup.from_dict(setup)
    assert s.simulation.steps == 1
    assert type(s.controller.gains.phi) is float


def test_a_bounded_fuzz_run_finds_nothing() -> None:
    fuzz = fuzz_module()
    report = fuzz.run(
        SUITE_FUZZ_EXECUTIONS, seed=15, hang_s=ROW_TIME_LIMIT_S, weights=fuzz.DEFAULT_WEIGHTS
    )
    print(f"{report.executions} executions, {report.typed_errors} typed errors")
    assert report.findings == []
    assert report.executions == SUITE_FUZZ_EXECUTIONS
    assert report.typed_errors > 0  # the inputs are hostile: most are refused


def test_the_python_entry_points_take_a_setup_dict_and_refuse_other_types() -> None:
    one_step = {"simulation": {"steps": 1}}
    assert arcbiped.simulate(one_step).outcome.kind == "completed"
    assert arcbiped.Gait(one_step).step_index == 1
    with pytest.raises(arcbiped.TypeMismatchError, match="setup: expected a SimulationSetup"):
        arcbiped.simulate([1, 2])  # type: ignore[arg-type]
    with pytest.raises(arcbiped.InvalidParameterError, match=r"simulation\.steps"):
        arcbiped.run_summaries([{"simulation": {"steps": 0}}])


def test_a_non_finite_time_or_a_non_numeric_scan_axis_is_a_typed_error() -> None:
    gait = arcbiped.Gait()
    for t in (math.nan, math.inf):
        with pytest.raises(arcbiped.NonFiniteError, match="t: expected a finite time"):
            gait.phase(t)
        with pytest.raises(arcbiped.NonFiniteError):
            gait.sample(t)
    with pytest.raises(arcbiped.InvalidParameterError, match="omegas: expected a list of numbers"):
        arcbiped.scan_gains(omegas=["a"])  # type: ignore[list-item]
