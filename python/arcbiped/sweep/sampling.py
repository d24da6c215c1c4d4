"""From a spec to runs: the cells (case × grid point), the per-run random draws, and the setup
dict of every run.

Seeding (``docs/sweeps.md``): the draws of run ``i`` come from
``SeedSequence([seed, key]).spawn(5)`` (one child stream per sampled quantity, in the order
masses, square_wave, initial, friction, noise), ``key = sample_index`` when the spec is
``paired`` (every cell sees the same uncertainties: common random numbers across cases and
gains) and ``key = run_index`` otherwise. A run's inputs therefore depend only on the spec and
its index, never on chunking, backend or execution order, and adding a ``[sample.*]`` table
does not change the draws of the others.
"""

from __future__ import annotations

import copy
import importlib
import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from arcbiped import ArcError, InvalidParameterError, _native
from arcbiped.sweep.spec import (
    CASES,
    Range,
    Sampling,
    SweepSpec,
    apply_settings,
    canonical_hash,
    get_path,
    set_path,
)

#: The order of the child streams of a run's SeedSequence (never reorder: it fixes the draws).
STREAMS = ("masses", "square_wave", "initial", "friction", "noise")

NDOF = 9
Setup = dict[str, Any]


def _config() -> Any:
    """``arcbiped.config``, imported when first needed (tests substitute a fake)."""
    return importlib.import_module("arcbiped.config")


def base_setup(case: str) -> Setup:
    """``paper_setup(case).to_dict()``: the nested dict a cell starts from."""
    if case not in CASES:
        raise InvalidParameterError(f"unknown controller case {case!r}")
    return dict(copy.deepcopy(_config().paper_setup(case).to_dict()))


def to_setup(setup: Mapping[str, Any]) -> Any:
    """The :class:`arcbiped.config.SimulationSetup` of a setup dict."""
    return _config().SimulationSetup.from_dict(copy.deepcopy(dict(setup)))


def run_generators(seed: int, key: int) -> dict[str, np.random.Generator]:
    """One independent generator per sampled quantity for the run with this key."""
    children = np.random.SeedSequence([seed, key]).spawn(len(STREAMS))
    return {
        name: np.random.Generator(np.random.PCG64(child))
        for name, child in zip(STREAMS, children, strict=True)
    }


def _draw(rng: np.random.Generator, r: Range, size: int | None = None) -> Any:
    """Uniform on [low, high]; always consumes the same number of values, even when fixed."""
    u = rng.random(size)
    if size is None:
        return float(r.low + (r.high - r.low) * float(u))
    return [float(r.low + (r.high - r.low) * x) for x in u]


def _vector9(value: Any, where: str) -> list[float]:
    if isinstance(value, int | float) and not isinstance(value, bool):
        return [float(value)] * NDOF
    if isinstance(value, list) and len(value) == NDOF:
        return [float(v) for v in value]
    raise InvalidParameterError(f"{where}: expected a number or {NDOF} numbers, got {value!r}")


def sample_settings(
    sampling: Sampling, seed: int, key: int, nominal_masses: Sequence[float]
) -> dict[str, Any]:
    """The setup values that one run samples, as ``dotted path → value``."""
    gens = run_generators(seed, key)
    out: dict[str, Any] = {}
    if (m := sampling.masses) is not None:
        u = gens["masses"].random(3)
        if m.relative is not None:
            out["robot.masses"] = [
                float(b * (1.0 - m.relative + 2.0 * m.relative * x))
                for b, x in zip(nominal_masses, u, strict=True)
            ]
        else:
            assert m.low is not None
            assert m.high is not None
            out["robot.masses"] = [
                float(lo + (hi - lo) * x) for lo, hi, x in zip(m.low, m.high, u, strict=True)
            ]
    if (sw := sampling.square_wave) is not None:
        g = gens["square_wave"]
        out["uncertainty.square_wave"] = [_draw(g, sw.amplitude), _draw(g, sw.period)]
    if (ini := sampling.initial) is not None:
        g = gens["initial"]
        if ini.per_joint:
            pos = _draw(g, ini.position_error, NDOF)
            vel = _draw(g, ini.velocity_error, NDOF)
        else:
            pos = [_draw(g, ini.position_error)] * NDOF
            vel = [_draw(g, ini.velocity_error)] * NDOF
        out["simulation.initial.position_error"] = pos
        out["simulation.initial.velocity_error"] = vel
    if (fr := sampling.friction) is not None:
        g = gens["friction"]
        out["uncertainty.friction"] = [
            _draw(g, fr.coulomb),
            _draw(g, fr.velocity_scale),
            _draw(g, fr.viscous),
        ]
    if (nz := sampling.noise) is not None:
        g = gens["noise"]
        noise_seed = int(g.integers(0, 2**62))
        out["noise"] = {
            "seed": noise_seed,
            "period": _draw(g, nz.period),
            "sigma_q": _draw(g, nz.sigma_q),
            "sigma_qd": _draw(g, nz.sigma_qd),
        }
    return out


@dataclass(frozen=True)
class Cell:
    """A controller case at one grid point: the setup every sample of the cell starts from."""

    index: int
    label: str
    case: str
    grid: tuple[tuple[str, Any], ...]
    setup: Setup


@dataclass(frozen=True)
class RunInput:
    """Everything about one run before simulating it."""

    run_index: int
    cell: Cell
    sample_index: int
    setup: Setup


@dataclass(frozen=True)
class Plan:
    """The resolved sweep: cells in order (case-major, then the grid in declaration order, the
    last axis fastest), ``spec.samples`` runs per cell, ``run_index = cell · samples + sample``."""

    spec: SweepSpec
    cells: tuple[Cell, ...]
    steps: int

    @property
    def total_runs(self) -> int:
        return len(self.cells) * self.spec.samples

    def setups_digest(self) -> str:
        """Hash of every cell's resolved base setup: a changed ``paper_setup`` is detected."""
        return canonical_hash([c.setup for c in self.cells])

    def run(self, run_index: int) -> RunInput:
        if not 0 <= run_index < self.total_runs:
            raise InvalidParameterError(
                f"run index {run_index} out of range 0..{self.total_runs - 1}"
            )
        cell = self.cells[run_index // self.spec.samples]
        sample = run_index % self.spec.samples
        key = sample if self.spec.paired else run_index
        masses = get_path(cell.setup, "robot.masses")
        drawn = sample_settings(self.spec.sampling, self.spec.seed, key, masses)
        return RunInput(run_index, cell, sample, apply_settings(cell.setup, drawn))


def _check_masses(spec: SweepSpec, cell: Cell) -> None:
    m = spec.sampling.masses
    if m is None:
        return
    gains = get_path(cell.setup, "controller.gains")
    lo_b = [float(x) for x in gains["beta_min"]]
    hi_b = [float(x) for x in gains["beta_max"]]
    if m.relative is not None:
        nominal = [float(x) for x in get_path(cell.setup, "robot.masses")]
        low = [b * (1.0 - m.relative) for b in nominal]
        high = [b * (1.0 + m.relative) for b in nominal]
    else:
        assert m.low is not None
        assert m.high is not None
        low, high = list(m.low), list(m.high)
    for i in range(3):
        if low[i] < lo_b[i] or high[i] > hi_b[i]:
            raise InvalidParameterError(
                f"[sample.masses]: mass {i} range [{low[i]}, {high[i]}] kg leaves the "
                f"controller bounds [{lo_b[i]}, {hi_b[i]}] of cell '{cell.label}'"
            )


def _validate(setup: Setup, where: str) -> None:
    """Checks a cell's setup as a run would, before the manifest is written: the native
    reading with ranges, then the gait planned (``_native.Gait``: planning and the checks
    against the start state), so no setting fails only once the sweep runs."""
    try:
        _native.Gait(to_setup(setup).to_dict())
    except ArcError as err:
        raise InvalidParameterError(f"{where}: invalid setup: {err}") from err
    except (KeyError, TypeError, ValueError) as err:
        raise InvalidParameterError(f"{where}: invalid setup: {err!r}") from err


def build_plan(spec: SweepSpec) -> Plan:
    """Resolves every dotted path against ``paper_setup(case).to_dict()`` and checks each cell
    (and its first sampled run) with ``SimulationSetup.from_dict``."""
    cells: list[Cell] = []
    points = list(itertools.product(*(axis.values for axis in spec.grid)))
    for case in spec.cases:
        try:
            base = apply_settings(base_setup(case.case), dict(spec.settings))
            base = apply_settings(base, dict(case.settings))
        except InvalidParameterError as err:
            raise InvalidParameterError(f"case '{case.label}': {err}") from err
        for point in points:
            grid = tuple((axis.path, value) for axis, value in zip(spec.grid, point, strict=True))
            setup = copy.deepcopy(base)
            for path, value in grid:
                try:
                    set_path(setup, path, value)
                except InvalidParameterError as err:
                    raise InvalidParameterError(f"[grid]: {err}") from err
            label = case.label + "".join(f" {p.rsplit('.', 1)[-1]}={v}" for p, v in grid)
            cells.append(Cell(len(cells), label, case.case, grid, setup))
    steps = 0
    for cell in cells:
        n = get_path(cell.setup, "simulation.steps")
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InvalidParameterError(f"cell '{cell.label}': simulation.steps must be ≥ 1")
        steps = max(steps, n)
        _check_masses(spec, cell)
        _vector9(get_path(cell.setup, "simulation.initial.position_error"), cell.label)
        _vector9(get_path(cell.setup, "simulation.initial.velocity_error"), cell.label)
    plan = Plan(spec, tuple(cells), steps)
    for cell in cells:
        _validate(cell.setup, f"cell '{cell.label}'")
        _validate(plan.run(cell.index * spec.samples).setup, f"cell '{cell.label}' sample 0")
    return plan


def input_columns(plan: Plan) -> list[tuple[str, str]]:
    """(name, kind) of the input columns; kind is 'int', 'float', 'bool' or 'str'."""
    cols: list[tuple[str, str]] = [
        ("run_index", "int"),
        ("cell_index", "int"),
        ("sample_index", "int"),
        ("case", "str"),
        ("label", "str"),
    ]
    for axis in plan.spec.grid:
        vals = axis.values
        if all(isinstance(v, bool) for v in vals):
            kind = "bool"
        elif all(isinstance(v, int | float) and not isinstance(v, bool) for v in vals):
            kind = "float"
        else:
            kind = "str"  # strings and lists (as JSON)
        cols.append((axis.path, kind))
    cols += [(f"mass_{i}", "float") for i in range(3)]
    cols += [("square_wave_amplitude", "float"), ("square_wave_period", "float")]
    cols += [(f"position_error_{j}", "float") for j in range(NDOF)]
    cols += [(f"velocity_error_{j}", "float") for j in range(NDOF)]
    cols += [(f"friction_{k}", "float") for k in ("coulomb", "velocity_scale", "viscous")]
    cols += [("noise_seed", "int")]
    cols += [(f"noise_{k}", "float") for k in ("period", "sigma_q", "sigma_qd")]
    return cols


def input_row(run: RunInput) -> dict[str, Any]:
    """The run's inputs as scalars, read back from its final setup dict (so a value that is not
    sampled shows the case's setting; an absent square wave / friction / noise is NaN, noise
    seed −1)."""
    import json

    s = run.setup
    nan = float("nan")
    row: dict[str, Any] = {
        "run_index": run.run_index,
        "cell_index": run.cell.index,
        "sample_index": run.sample_index,
        "case": run.cell.case,
        "label": run.cell.label,
    }
    for path, value in run.cell.grid:
        row[path] = json.dumps(value) if isinstance(value, list) else value
    masses = get_path(s, "robot.masses")
    row.update({f"mass_{i}": float(masses[i]) for i in range(3)})
    sw = get_path(s, "uncertainty.square_wave")
    row["square_wave_amplitude"] = nan if sw is None else float(sw[0])
    row["square_wave_period"] = nan if sw is None else float(sw[1])
    pos = _vector9(get_path(s, "simulation.initial.position_error"), "position_error")
    vel = _vector9(get_path(s, "simulation.initial.velocity_error"), "velocity_error")
    row.update({f"position_error_{j}": pos[j] for j in range(NDOF)})
    row.update({f"velocity_error_{j}": vel[j] for j in range(NDOF)})
    fr = get_path(s, "uncertainty.friction")
    for k, name in enumerate(("coulomb", "velocity_scale", "viscous")):
        row[f"friction_{name}"] = nan if fr is None else float(fr[k])
    nz = get_path(s, "noise")
    row["noise_seed"] = -1 if nz is None else int(nz["seed"])
    for name in ("period", "sigma_q", "sigma_qd"):
        row[f"noise_{name}"] = nan if nz is None else float(nz[name])
    return row
