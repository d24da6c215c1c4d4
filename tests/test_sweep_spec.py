"""Sweep spec parsing and validation, and the strict dotted-path helpers."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

import sweep_fakes
from arcbiped import InvalidParameterError
from arcbiped.sweep import build_plan, get_path, load_spec, parse_spec, set_path
from arcbiped.sweep.spec import tomllib  # the stdlib parser, or tomli on Python 3.10

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "examples" / "sweeps" / "tiny.toml"
PAPER = ROOT / "examples" / "sweeps" / "paper_robustness.toml"
PAPER_1K = ROOT / "examples" / "sweeps" / "paper_robustness_1k.toml"


def tiny() -> dict[str, Any]:
    return tomllib.loads(TINY.read_text())


def with_change(path: tuple[str, ...], value: Any) -> dict[str, Any]:
    data = tiny()
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


def test_example_specs_parse_and_count_runs() -> None:
    spec, _ = load_spec(PAPER)
    assert [c.case for c in spec.cases] == ["io_pd", "ac", "rc", "arc"]
    assert spec.cells_per_case == 2
    assert spec.total_runs == 4 * 2 * spec.samples
    small, _ = load_spec(TINY)
    assert small.total_runs == 12
    assert small.cases[1].label == "arc_limited"


def test_the_1k_spec_is_the_robustness_spec_with_125_samples() -> None:
    spec, _ = load_spec(PAPER_1K)
    assert spec.total_runs == 1000
    base, big = (tomllib.loads(p.read_text()) for p in (PAPER, PAPER_1K))
    for data in (base, big):
        del data["sweep"]["name"], data["sweep"]["samples"]
    assert big == base


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (with_change(("bogus",), 1), "spec: unknown key 'bogus'"),
        (with_change(("sweep", "sead"), 1), "[sweep]: unknown key 'sead'"),
        (with_change(("sample", "masses", "lo"), 1), "[sample.masses]: unknown key 'lo'"),
        (with_change(("sample", "wind"), {}), "[sample]: unknown key 'wind'"),
        (with_change(("grid", "controller.gains.k_xi"), []), "empty list of values"),
        (with_change(("sweep", "samples"), -3), "[sweep] samples: must be ≥ 1, got -3"),
        (with_change(("sweep", "samples"), 0), "[sweep] samples: must be ≥ 1"),
        (with_change(("sweep", "seed"), -1), "[sweep] seed: must be ≥ 0"),
        (with_change(("sweep", "samples"), 2.5), "[sweep] samples: expected an integer"),
        (with_change(("cases",), []), "cases: expected a non-empty list"),
        (with_change(("cases",), ["arc", "pid"]), "cases[1] case: expected one of"),
        (with_change(("cases",), ["arc", "arc"]), "duplicate label(s) arc"),
        (with_change(("sample", "square_wave", "period"), [0.5, 0.1]), "low 0.5 > high 0.1"),
        (with_change(("sample", "square_wave", "period"), 0.0), "period: must be > 0"),
        (with_change(("sample", "friction", "coulomb"), -1.0), "coulomb: must be ≥ 0"),
        (with_change(("sample", "masses"), {"low": [0, 1, 1], "high": [1, 1, 1]}), "> 0 kg"),
        (with_change(("grid", "robot.masses"), [[1, 1, 1]]), "'robot.masses' is sampled"),
        (with_change(("set", "noise"), None), "[set]: 'noise' is sampled"),
        (with_change(("grid", "simulation.steps"), [1]), "also swept in [grid]"),
        (with_change(("set", "a..b"), 1), "empty component"),
    ],
)
def test_invalid_specs_are_rejected(data: dict[str, Any], message: str) -> None:
    with pytest.raises(InvalidParameterError) as info:
        parse_spec(data)
    assert message in str(info.value)


def test_load_spec_names_the_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("cases = ['arc']\n[sweep]\nseed = 1\nsamples = -1\n")
    with pytest.raises(InvalidParameterError, match=r"bad\.toml.*samples: must be ≥ 1"):
        load_spec(bad)
    bad.write_text("[sweep\n")
    with pytest.raises(InvalidParameterError, match="not valid TOML"):
        load_spec(bad)
    with pytest.raises(InvalidParameterError, match="cannot read"):
        load_spec(tmp_path / "missing.toml")


@pytest.mark.parametrize(
    ("where", "path", "message"),
    [
        ("grid", "controller.gains.k_zi", "has no key 'k_zi'"),
        ("set", "simulation.stepz", "has no key 'stepz'"),
        ("case", "controller.torque_limt", "has no key 'torque_limt'"),
        ("set", "uncertainty.square_wave.0", "uncertainty.square_wave is null"),
        ("grid", "controller.gains", "names a table"),
    ],
)
def test_paths_that_do_not_exist_are_rejected(
    monkeypatch: pytest.MonkeyPatch, where: str, path: str, message: str
) -> None:
    sweep_fakes.install(monkeypatch)
    data = tiny()
    del data["sample"]["square_wave"]
    if where == "grid":
        data["grid"] = {path: [1.0, 2.0]}
    elif where == "set":
        data["set"] = {path: 1}
    else:
        data["cases"][1]["set"] = {path: 1.0}
    spec = parse_spec(data)
    with pytest.raises(InvalidParameterError) as info:
        build_plan(spec)
    assert message in str(info.value)
    assert repr(path) in str(info.value)


def test_mass_range_must_lie_in_the_controller_bounds(monkeypatch: pytest.MonkeyPatch) -> None:
    sweep_fakes.install(monkeypatch)
    data = with_change(("sample", "masses"), {"low": [0.3, 0.6, 3.6], "high": [0.5, 1.0, 20.0]})
    with pytest.raises(InvalidParameterError, match=r"mass 2 range \[3.6, 20.0\].*\[-1.2, 16.8\]"):
        build_plan(parse_spec(data))


def test_invalid_setup_is_reported_before_running(monkeypatch: pytest.MonkeyPatch) -> None:
    sweep_fakes.install(monkeypatch)
    data = with_change(("set", "simulation.initial.start_phase"), 0.1)
    data["set"]["robot.masses"] = [1.0, 1.0]
    del data["sample"]["masses"]
    with pytest.raises(InvalidParameterError, match=r"invalid setup.*masses: expected 3"):
        build_plan(parse_spec(data))


def test_dotted_paths_are_strict() -> None:
    tree: dict[str, Any] = {"a": {"b": [1, 2, 3], "c": None}, "d": 1}
    assert get_path(tree, "a.b.1") == 2
    set_path(tree, "a.b.2", 7)
    set_path(tree, "a.c", [1, 2])
    assert tree == {"a": {"b": [1, 2, 7], "c": [1, 2]}, "d": 1}
    before = copy.deepcopy(tree)
    for path, message in [
        ("a.x", "has no key 'x'"),
        ("a.b.3", "not an index"),
        ("d.e", "d is int"),
        ("", "non-empty"),
    ]:
        with pytest.raises(InvalidParameterError, match=message):
            set_path(tree, path, 0)
    assert tree == before


def test_hash_ignores_formatting_but_not_values() -> None:
    a = parse_spec(tiny())
    reordered = dict(reversed(list(tiny().items())))
    assert parse_spec(reordered).digest() == a.digest()
    assert parse_spec(with_change(("sweep", "seed"), 8)).digest() != a.digest()
    assert parse_spec(with_change(("sweep", "paired"), True)).digest() == a.digest()
