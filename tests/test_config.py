"""The typed setup: dict and TOML round trips, strictness, and agreement with Rust's
``Setup::paper`` through the native conversion."""

from __future__ import annotations

from pathlib import Path

import pytest

import arcbiped
from arcbiped import _native
from arcbiped.config import (
    CASES,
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


def varied() -> SimulationSetup:
    """A setup touching every kind of field (matrices, optionals, unions)."""
    k_xi = tuple(tuple(50.0 if i == j else 0.0 for j in range(9)) for i in range(9))
    return SimulationSetup(
        controller=ControllerSpec(
            case="rc", gains=GainsSpec(k_xi=k_xi, gamma=10.0), torque_limit=80.0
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


@pytest.mark.parametrize("case", CASES)
def test_paper_setup_equals_rust(case: str) -> None:
    ours = paper_setup(case)  # type: ignore[arg-type]
    assert ours.normalized() == _native.paper_setup(case)
    assert SimulationSetup.from_dict(_native.paper_setup(case)).normalized() == ours.normalized()


def test_defaults_are_the_paper_arc_setup() -> None:
    assert SimulationSetup() == paper_setup("arc")
    assert paper_setup("ac").controller.gains.k_xi == 60.0
    assert _native.normalize_setup({}) == _native.paper_setup("arc")


@pytest.mark.parametrize("setup", [paper_setup("arc"), paper_setup("io_pd"), varied()])
def test_dict_and_toml_round_trips(setup: SimulationSetup, tmp_path: Path) -> None:
    assert SimulationSetup.from_dict(setup.to_dict()) == setup
    path = tmp_path / "setup.toml"
    setup.to_toml(path)
    assert SimulationSetup.from_toml(path) == setup
    assert SimulationSetup.from_toml(path).normalized() == setup.normalized()


def test_partial_dict_takes_the_paper_values_of_its_case() -> None:
    s = SimulationSetup.from_dict({"controller": {"case": "ac"}, "simulation": {"steps": 2}})
    assert s == paper_setup("ac").with_steps(2)
    s = SimulationSetup.from_dict({"simulation": {"integrator": {"method": "rk4", "dt": 1e-4}}})
    assert s.simulation.integrator == Rk4(dt=1e-4)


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
            "controller.gains.phi: expected a positive number, got -1",
        ),
        (
            {"simulation": {"integrator": {"rtol": -1e-8}}},
            arcbiped.InvalidParameterError,
            "simulation.integrator.rtol: expected a positive number",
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
        ({"simulation": {"steps": 2.5}}, arcbiped.InvalidParameterError, "simulation.steps"),
        ({"gait": {"strict_checks": 1}}, arcbiped.InvalidParameterError, "gait.strict_checks"),
        ({"noise": {"seed": -1}}, arcbiped.InvalidParameterError, "noise.seed"),
    ],
)
def test_strict_errors_name_the_key(bad: dict, error: type[Exception], words: str) -> None:
    with pytest.raises(error, match=words.replace("[", r"\[").replace("(", r"\(")):
        SimulationSetup.from_dict(bad)
    with pytest.raises(error):
        _native.simulate(bad)


def test_unknown_key_in_toml(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[gait]\nstep_perod = 0.4\n")
    with pytest.raises(arcbiped.InvalidParameterError, match=r"gait\.step_perod: unknown key"):
        SimulationSetup.from_toml(path)


def test_paper_setup_rejects_a_typo() -> None:
    with pytest.raises(arcbiped.InvalidParameterError, match="arcc"):
        paper_setup("arcc")  # type: ignore[arg-type]
    with pytest.raises(arcbiped.InvalidParameterError, match="arcc"):
        _native.paper_setup("arcc")
