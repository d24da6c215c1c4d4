"""The typed setup: dict and TOML round trips through the one native reader, strictness with
key-path errors, agreement with Rust's ``Setup::paper``, numpy values accepted."""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import arcbiped
from arcbiped import _native
from arcbiped.config import (
    CASES,
    OUTCOME_KINDS,
    ControllerSpec,
    GainsSpec,
    InitialCondition,
    NoiseSpec,
    Rk4,
    Sampled,
    SimulationSetup,
    SimulationSpec,
    UncertaintySpec,
    paper_setup,
)


def eye(s: float, n: int = 9) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(s if i == j else 0.0 for j in range(n)) for i in range(n))


def varied() -> SimulationSetup:
    """A setup touching every kind of field (matrices, optionals, unions)."""
    return SimulationSetup(
        controller=ControllerSpec(
            case="rc", gains=GainsSpec(k_xi=eye(50.0), gamma=10.0), torque_limit=80.0
        ),
        uncertainty=UncertaintySpec(square_wave=(2.0, 0.5), friction=(0.5, 0.1, 0.05)),
        noise=NoiseSpec(seed=7, period=2e-3, sigma_q=1e-4, sigma_qd=1e-3),
        simulation=SimulationSpec(
            steps=5,
            integrator=Rk4(dt=2e-4),
            timing=Sampled(control_period=1e-3),
            initial=InitialCondition(position_error=tuple(0.01 * i for i in range(9))),
        ),
    )


def test_cases_and_outcomes_come_from_rust() -> None:
    assert CASES == ("io_pd", "ac", "rc", "arc", "computed_torque")
    assert arcbiped.CASES == CASES
    assert OUTCOME_KINDS[0] == "completed"
    assert "model_failure" in OUTCOME_KINDS


@pytest.mark.parametrize("case", CASES)
def test_paper_setup_equals_rust(case: str) -> None:
    ours = paper_setup(case)  # type: ignore[arg-type]
    assert ours.to_dict() == _native.paper_setup(case)
    assert ours.normalized() == _native.paper_setup(case)
    assert SimulationSetup.from_dict(_native.paper_setup(case)) == ours


def test_defaults_are_the_paper_arc_setup() -> None:
    assert SimulationSetup() == paper_setup("arc")
    assert paper_setup("ac").controller.gains.k_xi == eye(60.0)
    assert _native.normalize_setup({}) == _native.paper_setup("arc")


def test_a_number_for_a_matrix_means_times_the_identity() -> None:
    s = SimulationSetup(controller=ControllerSpec(gains=GainsSpec(k_xi=50.0, gamma=10.0)))
    assert s.controller.gains.k_xi == eye(50.0)
    assert s.controller.gains.gamma == eye(10.0, 3)
    s = SimulationSetup(simulation=SimulationSpec(initial=InitialCondition(position_error=0.1)))
    assert s.simulation.initial.position_error == (0.1,) * 9


@pytest.mark.parametrize("setup", [paper_setup("arc"), paper_setup("io_pd"), varied()])
def test_dict_and_toml_round_trips(setup: SimulationSetup, tmp_path: Path) -> None:
    assert SimulationSetup.from_dict(setup.to_dict()) == setup
    path = tmp_path / "setup.toml"
    setup.to_toml(path)
    assert SimulationSetup.from_toml(path) == setup
    assert SimulationSetup.from_toml(path).normalized() == setup.normalized()


def random_tree(rng: random.Random) -> dict[str, Any]:
    """A random valid partial setup dict."""
    tree: dict[str, Any] = {"controller": {"case": rng.choice(CASES), "gains": {}}}
    gains = tree["controller"]["gains"]
    gains["phi"] = rng.uniform(1.0, 50.0)
    gains["k_xi"] = [[rng.uniform(10, 60) if i == j else 0.0 for j in range(9)] for i in range(9)]
    # inside the paper's box [β_min, β_max] (an estimate outside it is refused)
    gains["beta_hat0"] = [rng.uniform(0.3, 2.2) for _ in range(3)]
    if rng.random() < 0.5:
        tree["controller"]["torque_limit"] = rng.uniform(20.0, 90.0)
    tree["robot"] = {"masses": [rng.uniform(0.3, 0.5), rng.uniform(0.6, 1.0), rng.uniform(4, 6)]}
    tree["gait"] = {
        "first_side": rng.choice(["left", "right"]),
        "strict_checks": rng.random() < 0.5,
    }
    if rng.random() < 0.5:
        tree["uncertainty"] = {"square_wave": [rng.uniform(0, 3), rng.uniform(0.2, 1.0)]}
    if rng.random() < 0.5:
        tree["noise"] = {"seed": rng.randrange(1000), "sigma_q": rng.uniform(0, 1e-3)}
    sim: dict[str, Any] = {"steps": rng.randrange(1, 6)}
    if rng.random() < 0.5:
        sim["integrator"] = {"method": "rk4", "dt": rng.uniform(1e-5, 1e-3)}
    if rng.random() < 0.5:
        sim["timing"] = {"mode": "sampled", "control_period": rng.uniform(1e-4, 1e-2)}
    sim["initial"] = {"velocity_error": [rng.uniform(-0.3, 0.3) for _ in range(9)]}
    tree["simulation"] = sim
    return tree


def test_random_setups_round_trip_rust_toml_python_rust(tmp_path: Path) -> None:
    """Rust (normalized dict) → TOML → Python → Rust is the identity, for 60 random setups."""
    rng = random.Random(20261217)
    path = tmp_path / "s.toml"
    for _ in range(60):
        rust = _native.normalize_setup(random_tree(rng))
        SimulationSetup.from_dict(rust).to_toml(path)
        back = SimulationSetup.from_toml(path)
        assert _native.normalize_setup(back.to_dict()) == rust


def test_partial_dict_takes_the_paper_values_of_its_case() -> None:
    s = SimulationSetup.from_dict({"controller": {"case": "ac"}, "simulation": {"steps": 2}})
    assert s == paper_setup("ac").with_steps(2)
    s = SimulationSetup.from_dict({"simulation": {"integrator": {"method": "rk4", "dt": 1e-4}}})
    assert s.simulation.integrator == Rk4(dt=1e-4)


def test_numpy_values_are_accepted() -> None:
    s = SimulationSetup.from_dict(
        {
            "controller": {
                "gains": {
                    "phi": np.float64(12.0),
                    "eps1": np.float32(0.5),
                    "k_xi": np.int64(50),
                    "gamma": np.eye(3) * 10.0,
                    "beta_hat0": np.array([0.5, 0.9, 5.0]),
                }
            },
            "simulation": {"steps": np.int32(2), "initial": {"position_error": np.array(0.1)}},
        }
    )
    g = s.controller.gains
    assert (g.phi, g.eps1, g.k_xi, g.gamma) == (12.0, 0.5, eye(50.0), eye(10.0, 3))
    assert g.beta_hat0 == (0.5, 0.9, 5.0)
    assert s.simulation.steps == 2
    assert s.simulation.initial.position_error == (0.1,) * 9


@pytest.mark.parametrize(
    ("bad", "error", "words"),
    [
        ({"robto": {}}, arcbiped.InvalidParameterError, "robto: unknown key"),
        (
            {"controller": {"gains": {"phii": 1.0}}},
            arcbiped.InvalidParameterError,
            "controller.gains.phii: unknown key",
        ),
        (
            {"controller": {"gains": {"phi": -1}}},
            arcbiped.InvalidParameterError,
            "controller.gains.phi: must be finite and > 0, got -1",
        ),
        (
            {"controller": {"gains": {"k_xi": -1}}},
            arcbiped.InvalidParameterError,
            "controller.gains.k_xi: not positive definite",
        ),
        (
            {"controller": {"gains": {"phi": "x"}}},
            arcbiped.InvalidParameterError,
            "controller.gains.phi: expected a number, got 'x'",
        ),
        (
            {"controller": {"gains": {"beta_hat0": [1.0, 2.0]}}},
            arcbiped.ShapeError,
            "controller.gains.beta_hat0: expected 3 values, got 2",
        ),
        (
            {"controller": {"kd": 0}},
            arcbiped.InvalidParameterError,
            "controller.kd: expected a positive number, got 0",
        ),
        (
            {"simulation": {"integrator": {"rtol": -1e-8}}},
            arcbiped.InvalidParameterError,
            "simulation.integrator.rtol: expected a tolerance in [1e-14, 0.1], got -1e-8",
        ),
        (
            {"simulation": {"initial": {"position_error": [0.1, 0.2]}}},
            arcbiped.ShapeError,
            "simulation.initial.position_error: expected 9 values, got 2",
        ),
        (
            {"controller": {"case": "acr"}},
            arcbiped.InvalidParameterError,
            "controller.case: unknown controller case 'acr'",
        ),
        (
            {"controller": {"gains": {"k_s": [[1.0] * 9] * 8}}},
            arcbiped.ShapeError,
            "controller.gains.k_s",
        ),
        (
            {"simulation": {"integrator": {"method": "rk4"}}},
            arcbiped.InvalidParameterError,
            "simulation.integrator.dt: required",
        ),
        (
            {"simulation": {"integrator": {"dt": 1e-4}}},
            arcbiped.InvalidParameterError,
            "simulation.integrator.dt: unknown key",
        ),
        (
            {"simulation": {"steps": 2.5}},
            arcbiped.InvalidParameterError,
            "simulation.steps: expected a non-negative integer",
        ),
        (
            {"simulation": {"limits": {"scuff_depth": -1}}},
            arcbiped.InvalidParameterError,
            "simulation.limits.scuff_depth",
        ),
        (
            {"gait": {"strict_checks": 1}},
            arcbiped.InvalidParameterError,
            "gait.strict_checks: expected true or false",
        ),
        (
            {"gait": {"guard_arm_fraction": 1.5}},
            arcbiped.InvalidParameterError,
            "gait.guard_arm_fraction",
        ),
        (
            {"uncertainty": {"friction": [0.1, 0.0, 0.0]}},
            arcbiped.InvalidParameterError,
            "uncertainty.friction[1]",
        ),
        ({"noise": {"seed": -1}}, arcbiped.InvalidParameterError, "noise.seed"),
        ({"noise": {"period": 0}}, arcbiped.InvalidParameterError, "noise.period"),
        ({"robot": {"masses": "heavy"}}, arcbiped.InvalidParameterError, "robot.masses"),
        (
            {"controller": {"gains": {"phi": {1, 2}}}},
            arcbiped.TypeMismatchError,
            "controller.gains.phi: expected a number",
        ),
        (
            {"controller": {"gains": {"phi": float("nan")}}},
            arcbiped.NonFiniteError,
            "controller.gains.phi: expected a finite number",
        ),
    ],
)
def test_strict_errors_name_the_key(bad: dict, error: type[Exception], words: str) -> None:
    pattern = "^" + words.replace("[", r"\[").replace("(", r"\(")
    with pytest.raises(error, match=pattern) as info:
        SimulationSetup.from_dict(bad)
    assert isinstance(info.value, arcbiped.ArcError)
    with pytest.raises(error):
        _native.simulate(bad)


def test_a_wrong_python_type_is_an_arc_error_and_a_type_error() -> None:
    assert issubclass(arcbiped.TypeMismatchError, arcbiped.ArcError)
    assert issubclass(arcbiped.TypeMismatchError, TypeError)
    with pytest.raises(TypeError):
        _native.normalize_setup({"robot": {"gravity": object()}})


def test_a_wrong_length_estimate_is_an_error() -> None:
    with pytest.raises(arcbiped.ShapeError, match=r"^controller\.gains\.beta_hat0"):
        SimulationSetup(controller=ControllerSpec(gains=GainsSpec(beta_hat0=(1.0, 2.0))))


def test_unknown_key_in_toml(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[gait]\nstep_perod = 0.4\n")
    with pytest.raises(arcbiped.InvalidParameterError, match=r"gait\.step_perod: unknown key"):
        SimulationSetup.from_toml(path)


def test_replace_style_updates_stay_normalized() -> None:
    base = paper_setup("arc")
    gains = dataclasses.replace(base.controller.gains, k_s=30.0)
    s = base.replace(controller=dataclasses.replace(base.controller, gains=gains))
    assert s.controller.gains.k_s == eye(30.0)
    assert s.with_steps(7).simulation.steps == 7


def test_paper_setup_rejects_a_typo() -> None:
    with pytest.raises(arcbiped.InvalidParameterError, match="arcc"):
        paper_setup("arcc")  # type: ignore[arg-type]
    with pytest.raises(arcbiped.InvalidParameterError, match="arcc"):
        _native.paper_setup("arcc")
