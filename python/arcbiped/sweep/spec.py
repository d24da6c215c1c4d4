"""The sweep specification: a TOML file parsed into a frozen, validated :class:`SweepSpec`.

A spec names controller cases, a grid of setting values (dotted paths into the nested dict
form of :class:`arcbiped.config.SimulationSetup`) and the uncertainties sampled per run.
The format is documented in ``docs/sweeps.md``. Every validation error is an
:class:`arcbiped.InvalidParameterError` whose message names the offending key.

Nothing here touches the native module or ``arcbiped.config``: the spec is checked
structurally; the dotted paths are resolved against the cases' setups in
:func:`arcbiped.sweep.sampling.build_plan`.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from arcbiped import InvalidParameterError, _native

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10: the same parser, as the tomli package
    import tomli as tomllib  # type: ignore[import-not-found, unused-ignore]

#: The version of the spec format (bumped on an incompatible change; part of the hash).
SPEC_FORMAT = 1

#: The controller cases of ``arcbiped.config.paper_setup`` (Rust's ``ControllerCase``).
CASES: tuple[str, ...] = tuple(_native.controller_cases())

#: Setup paths that the sampled uncertainties own (a grid or ``set`` entry may not touch them
#: when the matching ``[sample.*]`` table is present).
SAMPLED_TARGETS: Mapping[str, tuple[str, ...]] = {
    "masses": ("robot.masses",),
    "square_wave": ("uncertainty.square_wave",),
    "initial": ("simulation.initial.position_error", "simulation.initial.velocity_error"),
    "friction": ("uncertainty.friction",),
    "noise": ("noise",),
}

_TOP_KEYS = ("sweep", "set", "cases", "grid", "sample")
_SWEEP_KEYS = ("name", "description", "seed", "samples", "paired")
_CASE_KEYS = ("case", "label", "set")
_SAMPLE_KEYS: Mapping[str, tuple[str, ...]] = {
    "masses": ("low", "high", "relative"),
    "square_wave": ("amplitude", "period"),
    "initial": ("position_error", "velocity_error", "per_joint"),
    "friction": ("coulomb", "velocity_scale", "viscous"),
    "noise": ("period", "sigma_q", "sigma_qd"),
}


def _fail(message: str) -> InvalidParameterError:
    return InvalidParameterError(message)


# ---------------------------------------------------------------------------------------------
# dotted paths


def _split_path(path: str) -> list[str]:
    if not isinstance(path, str) or not path:
        raise _fail(f"setting path {path!r}: expected a non-empty dotted path such as 'a.b.c'")
    parts = path.split(".")
    if any(not p for p in parts):
        raise _fail(f"setting path {path!r}: empty component")
    return parts


def _step(node: Any, part: str, path: str, walked: str) -> Any:
    if isinstance(node, Mapping):
        if part not in node:
            known = ", ".join(sorted(str(k) for k in node)) or "none"
            raise _fail(
                f"setting path {path!r} does not exist: {walked or 'the setup'} has no key "
                f"{part!r} (keys: {known})"
            )
        return node[part]
    if isinstance(node, list):
        if not part.isdigit() or int(part) >= len(node):
            raise _fail(
                f"setting path {path!r} does not exist: {walked} is a list of {len(node)}, "
                f"{part!r} is not an index into it"
            )
        return node[int(part)]
    what = "null" if node is None else type(node).__name__
    raise _fail(f"setting path {path!r} does not exist: {walked} is {what}, not a table")


def get_path(tree: Mapping[str, Any], path: str) -> Any:
    """The value at a dotted path (``"controller.gains.k_xi"``, list items by index:
    ``"robot.masses.2"``); a missing component raises :class:`InvalidParameterError`."""
    node: Any = tree
    walked: list[str] = []
    for part in _split_path(path):
        node = _step(node, part, path, ".".join(walked))
        walked.append(part)
    return node


def set_path(tree: dict[str, Any], path: str, value: Any) -> None:
    """Sets the value at an existing dotted path, in place. Strict: every component must exist
    (a typo is an error, never a new key), and a table is only replaced by a table."""
    parts = _split_path(path)
    parent = get_path(tree, ".".join(parts[:-1])) if len(parts) > 1 else tree
    old = _step(parent, parts[-1], path, ".".join(parts[:-1]))
    if isinstance(old, Mapping) and not isinstance(value, Mapping):
        raise _fail(
            f"setting path {path!r} names a table ({', '.join(sorted(old))}); "
            f"set one of its keys instead of replacing it by {value!r}"
        )
    if isinstance(parent, list):
        parent[int(parts[-1])] = copy.deepcopy(value)
    else:
        parent[parts[-1]] = copy.deepcopy(value)


def apply_settings(tree: Mapping[str, Any], settings: Mapping[str, Any]) -> dict[str, Any]:
    """A deep copy of ``tree`` with every ``path → value`` of ``settings`` set."""
    out = copy.deepcopy(dict(tree))
    for path, value in settings.items():
        set_path(out, path, value)
    return out


# ---------------------------------------------------------------------------------------------
# the spec


@dataclass(frozen=True)
class Range:
    """A uniformly sampled scalar on [low, high] (``low == high``: a fixed value)."""

    low: float
    high: float

    def to_json(self) -> list[float]:
        return [self.low, self.high]


@dataclass(frozen=True)
class MassSampling:
    """True masses β: uniform per component in [low, high] (kg), or nominal·U(1−r, 1+r)."""

    low: tuple[float, float, float] | None
    high: tuple[float, float, float] | None
    relative: float | None


@dataclass(frozen=True)
class SquareWaveSampling:
    amplitude: Range
    period: Range


@dataclass(frozen=True)
class InitialSampling:
    position_error: Range
    velocity_error: Range
    per_joint: bool


@dataclass(frozen=True)
class FrictionSampling:
    coulomb: Range
    velocity_scale: Range
    viscous: Range


@dataclass(frozen=True)
class NoiseSampling:
    period: Range
    sigma_q: Range
    sigma_qd: Range


@dataclass(frozen=True)
class Sampling:
    """What is sampled per run; ``None``: keep the case's setup value."""

    masses: MassSampling | None = None
    square_wave: SquareWaveSampling | None = None
    initial: InitialSampling | None = None
    friction: FrictionSampling | None = None
    noise: NoiseSampling | None = None

    def present(self) -> tuple[str, ...]:
        return tuple(k for k in SAMPLED_TARGETS if getattr(self, k) is not None)


@dataclass(frozen=True)
class CaseSpec:
    """One controller case: ``paper_setup(case)`` with ``settings`` applied, shown as ``label``."""

    label: str
    case: str
    settings: tuple[tuple[str, Any], ...]


@dataclass(frozen=True)
class GridAxis:
    """One swept setting: a dotted path and its values (the grid is their product)."""

    path: str
    values: tuple[Any, ...]


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep specification (see ``docs/sweeps.md``)."""

    name: str
    description: str
    seed: int
    samples: int
    paired: bool
    settings: tuple[tuple[str, Any], ...]
    cases: tuple[CaseSpec, ...]
    grid: tuple[GridAxis, ...]
    sampling: Sampling

    @property
    def cells_per_case(self) -> int:
        return math.prod(len(a.values) for a in self.grid)

    @property
    def n_cells(self) -> int:
        return len(self.cases) * self.cells_per_case

    @property
    def total_runs(self) -> int:
        return self.n_cells * self.samples

    def to_dict(self) -> dict[str, Any]:
        """The normalized spec as plain JSON data (defaults filled in); its hash is
        :meth:`digest`."""
        sampling: dict[str, Any] = {}
        s = self.sampling
        if s.masses is not None:
            sampling["masses"] = {
                "low": None if s.masses.low is None else list(s.masses.low),
                "high": None if s.masses.high is None else list(s.masses.high),
                "relative": s.masses.relative,
            }
        for key in ("square_wave", "initial", "friction", "noise"):
            part = getattr(s, key)
            if part is not None:
                sampling[key] = {
                    f: (v.to_json() if isinstance(v, Range) else v)
                    for f, v in part.__dict__.items()
                }
        return {
            "format": SPEC_FORMAT,
            "sweep": {
                "name": self.name,
                "description": self.description,
                "seed": self.seed,
                "samples": self.samples,
                "paired": self.paired,
            },
            "set": dict(self.settings),
            "cases": [
                {"label": c.label, "case": c.case, "set": dict(c.settings)} for c in self.cases
            ],
            "grid": {a.path: list(a.values) for a in self.grid},
            "sample": sampling,
        }

    def digest(self) -> str:
        """SHA-256 of the canonical JSON of :meth:`to_dict` (key order and formatting of the
        TOML file do not matter; every value does)."""
        return canonical_hash(self.to_dict())


def canonical_json(data: Any) -> str:
    """Deterministic JSON (sorted keys, no whitespace, NaN refused)."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def canonical_hash(data: Any) -> str:
    return hashlib.sha256(canonical_json(data).encode()).hexdigest()


# ---------------------------------------------------------------------------------------------
# parsing


def _table(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _fail(f"{where}: expected a table, got {value!r}")
    return value


def _check_keys(table: Mapping[str, Any], allowed: Sequence[str], where: str) -> None:
    unknown = [k for k in table if k not in allowed]
    if unknown:
        raise _fail(
            f"{where}: unknown key{'s' if len(unknown) > 1 else ''} "
            f"{', '.join(repr(k) for k in unknown)} (allowed: {', '.join(allowed)})"
        )


def _int(value: Any, where: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise _fail(f"{where}: expected an integer, got {value!r}")
    if value < minimum:
        raise _fail(f"{where}: must be ≥ {minimum}, got {value}")
    return value


def _float(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(f"{where}: expected a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise _fail(f"{where}: must be finite, got {value!r}")
    return x


def _range(value: Any, where: str, minimum: float | None = None, positive: bool = False) -> Range:
    """A number (fixed) or ``[low, high]`` (uniform)."""
    if isinstance(value, list):
        if len(value) != 2:
            raise _fail(f"{where}: expected a number or [low, high], got {value!r}")
        low, high = _float(value[0], where), _float(value[1], where)
    else:
        low = high = _float(value, where)
    if low > high:
        raise _fail(f"{where}: low {low} > high {high}")
    if positive and low <= 0.0:
        raise _fail(f"{where}: must be > 0, got {low}")
    if minimum is not None and low < minimum:
        raise _fail(f"{where}: must be ≥ {minimum}, got {low}")
    return Range(low, high)


def _triple(value: Any, where: str) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise _fail(f"{where}: expected 3 masses [m1, m2, mT] (kg), got {value!r}")
    a, b, c = (_float(v, where) for v in value)
    return (a, b, c)


def _settings(value: Any, where: str) -> tuple[tuple[str, Any], ...]:
    table = _table(value, where)
    for path in table:
        _split_path(path)
    return tuple(table.items())


def _parse_sampling(value: Any) -> Sampling:
    table = _table(value, "[sample]")
    _check_keys(table, tuple(_SAMPLE_KEYS), "[sample]")
    parts: dict[str, Any] = {}
    for key, raw in table.items():
        where = f"[sample.{key}]"
        t = _table(raw, where)
        _check_keys(t, _SAMPLE_KEYS[key], where)
        missing = [
            k for k in _SAMPLE_KEYS[key] if k not in t and k not in ("per_joint", "relative")
        ]
        if key == "masses":
            if "relative" in t:
                if "low" in t or "high" in t:
                    raise _fail(f"{where}: give either 'relative' or 'low' and 'high', not both")
                r = _float(t["relative"], f"{where} relative")
                if not 0.0 <= r < 1.0:
                    raise _fail(f"{where} relative: must be in [0, 1), got {r}")
                parts[key] = MassSampling(None, None, r)
                continue
            if missing:
                raise _fail(f"{where}: missing {', '.join(missing)} (or give 'relative')")
            low, high = _triple(t["low"], f"{where} low"), _triple(t["high"], f"{where} high")
            for i, (lo, hi) in enumerate(zip(low, high, strict=True)):
                if lo <= 0.0:
                    raise _fail(f"{where} low[{i}]: a true mass must be > 0 kg, got {lo}")
                if lo > hi:
                    raise _fail(f"{where}: low[{i}] {lo} > high[{i}] {hi}")
            parts[key] = MassSampling(low, high, None)
            continue
        if missing:
            raise _fail(f"{where}: missing {', '.join(missing)}")
        if key == "square_wave":
            parts[key] = SquareWaveSampling(
                _range(t["amplitude"], f"{where} amplitude"),
                _range(t["period"], f"{where} period", positive=True),
            )
        elif key == "initial":
            per_joint = t.get("per_joint", True)
            if not isinstance(per_joint, bool):
                raise _fail(f"{where} per_joint: expected true or false, got {per_joint!r}")
            parts[key] = InitialSampling(
                _range(t["position_error"], f"{where} position_error"),
                _range(t["velocity_error"], f"{where} velocity_error"),
                per_joint,
            )
        elif key == "friction":
            parts[key] = FrictionSampling(
                _range(t["coulomb"], f"{where} coulomb", minimum=0.0),
                _range(t["velocity_scale"], f"{where} velocity_scale", positive=True),
                _range(t["viscous"], f"{where} viscous", minimum=0.0),
            )
        else:
            parts[key] = NoiseSampling(
                _range(t["period"], f"{where} period", positive=True),
                _range(t["sigma_q"], f"{where} sigma_q", minimum=0.0),
                _range(t["sigma_qd"], f"{where} sigma_qd", minimum=0.0),
            )
    return Sampling(**parts)


def _parse_cases(value: Any) -> tuple[CaseSpec, ...]:
    if not isinstance(value, list) or not value:
        raise _fail("cases: expected a non-empty list of case names or [[cases]] tables")
    out: list[CaseSpec] = []
    for i, raw in enumerate(value):
        where = f"cases[{i}]"
        t: Mapping[str, Any] = {"case": raw} if isinstance(raw, str) else _table(raw, where)
        _check_keys(t, _CASE_KEYS, where)
        case = t.get("case")
        if case not in CASES:
            raise _fail(f"{where} case: expected one of {', '.join(CASES)}, got {case!r}")
        label = t.get("label", case)
        if not isinstance(label, str) or not label:
            raise _fail(f"{where} label: expected a non-empty string, got {label!r}")
        out.append(CaseSpec(label, case, _settings(t.get("set", {}), f"{where} set")))
    labels = [c.label for c in out]
    dupes = sorted({x for x in labels if labels.count(x) > 1})
    if dupes:
        raise _fail(f"cases: duplicate label(s) {', '.join(dupes)}; give each case a 'label'")
    return tuple(out)


def _grid_value(value: Any, where: str) -> Any:
    if isinstance(value, bool | str):
        return value
    if isinstance(value, int | float):
        return _float(value, where) if isinstance(value, float) else value
    if isinstance(value, list) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value
    ):
        return [_float(v, where) if isinstance(v, float) else v for v in value]
    raise _fail(f"{where}: values must be numbers, booleans, strings or lists of numbers")


def _grid_kind(value: Any) -> str:
    """The type of a grid value as the results table stores it."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return f"a list of {len(value)} numbers"
    return "a number"


def _parse_grid(value: Any) -> tuple[GridAxis, ...]:
    table = _table(value, "[grid]")
    axes: list[GridAxis] = []
    for path, values in table.items():
        where = f"[grid] {path!r}"
        _split_path(path)
        if not isinstance(values, list):
            raise _fail(f"{where}: expected a list of values, got {values!r}")
        if not values:
            raise _fail(f"{where}: empty list of values (the grid would have no cell)")
        vals = tuple(_grid_value(v, where) for v in values)
        kinds = sorted({_grid_kind(v) for v in vals})
        if len(kinds) > 1:
            raise _fail(
                f"{where}: values of one setting must have one type (every run's row has the "
                f"same columns), got {' and '.join(kinds)}"
            )
        if len({canonical_json(v) for v in vals}) != len(vals):
            raise _fail(f"{where}: repeated values {list(vals)!r}")
        axes.append(GridAxis(path, vals))
    return tuple(axes)


def _overlaps(a: str, b: str) -> bool:
    return a == b or a.startswith(b + ".") or b.startswith(a + ".")


def parse_spec(data: Mapping[str, Any]) -> SweepSpec:
    """Validates a parsed TOML document (a mapping) into a :class:`SweepSpec`."""
    root = _table(data, "spec")
    _check_keys(root, _TOP_KEYS, "spec")
    sweep = _table(root.get("sweep", {}), "[sweep]")
    _check_keys(sweep, _SWEEP_KEYS, "[sweep]")
    if "seed" not in sweep or "samples" not in sweep:
        raise _fail("[sweep]: 'seed' and 'samples' are required")
    name = sweep.get("name", "sweep")
    description = sweep.get("description", "")
    if not isinstance(name, str) or not isinstance(description, str):
        raise _fail("[sweep]: 'name' and 'description' must be strings")
    paired = sweep.get("paired", True)
    if not isinstance(paired, bool):
        raise _fail(f"[sweep] paired: expected true or false, got {paired!r}")
    if "cases" not in root:
        raise _fail("spec: 'cases' is required")
    spec = SweepSpec(
        name=name,
        description=description,
        seed=_int(sweep["seed"], "[sweep] seed", 0),
        samples=_int(sweep["samples"], "[sweep] samples", 1),
        paired=paired,
        settings=_settings(root.get("set", {}), "[set]"),
        cases=_parse_cases(root["cases"]),
        grid=_parse_grid(root.get("grid", {})),
        sampling=_parse_sampling(root.get("sample", {})),
    )
    owned = [p for key in spec.sampling.present() for p in SAMPLED_TARGETS[key]]
    touched = [("[set]", p) for p, _ in spec.settings]
    touched += [(f"cases '{c.label}' set", p) for c in spec.cases for p, _ in c.settings]
    touched += [("[grid]", a.path) for a in spec.grid]
    for where, path in touched:
        for target in owned:
            if _overlaps(path, target):
                raise _fail(f"{where}: {path!r} is sampled by [sample] ({target}); remove one")
    for case in spec.cases:
        for path, _ in case.settings:
            for axis in spec.grid:
                if _overlaps(path, axis.path):
                    raise _fail(f"cases '{case.label}' set: {path!r} is also swept in [grid]")
    for path, _ in spec.settings:
        for axis in spec.grid:
            if _overlaps(path, axis.path):
                raise _fail(f"[set]: {path!r} is also swept in [grid]")
    return spec


def load_spec(path: str | Path) -> tuple[SweepSpec, str]:
    """Reads and validates a TOML spec file; returns the spec and the file's text."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as err:
        raise _fail(f"sweep spec {str(p)!r}: cannot read it ({err.strerror})") from err
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise _fail(f"sweep spec {str(p)!r}: not valid TOML ({err})") from err
    try:
        return parse_spec(data), text
    except InvalidParameterError as err:
        raise _fail(f"sweep spec {str(p)!r}: {err}") from err
