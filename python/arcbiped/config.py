"""Typed configuration of one walking experiment: the Python view of Rust's ``Setup``.

The classes (:class:`RobotSpec`, :class:`GaitSpec`, :class:`ControllerSpec`,
:class:`GainsSpec`, :class:`UncertaintySpec`, :class:`NoiseSpec`, :class:`SimulationSpec` with
:class:`Dopri5` / :class:`Radau5` / :class:`Rk4`, :class:`Continuous` / :class:`Sampled`,
:class:`FailureLimits`, :class:`InitialCondition`, :class:`RunBudget`) are generated from the
Rust setup types (``arcbiped/setup_types.py``, ``python -m arcbiped._codegen``): field names,
types, docs and the paper's defaults have one definition, in Rust. Reading, defaulting and
checking a setup is the native core's (``_native.normalize_setup``); this module only converts.

Dict / TOML schema: the section and key names are the fields of the classes (``[robot]``,
``[gait]``, ``[controller]``, ``[controller.gains]``, ``[uncertainty]``, ``[noise]``,
``[simulation]``, ``[simulation.integrator]`` tagged by ``method``, ``[simulation.timing]``
tagged by ``mode``, ``[simulation.limits]``, ``[simulation.initial]``). Every key is optional:
a missing key takes :func:`paper_setup`'s value for the dict's ``controller.case``; an unknown
key, a wrong type or shape and an out-of-range value raise an :class:`~arcbiped.ArcError`
naming the key path (``controller.gains.phi: …``). A number for a matrix gain means that
number times the identity; a number for a list means that number in every entry. The full
schema with units and docs: ``_native.setup_schema()``.

TOML has no null: optional values that are None are omitted (which means None, the paper's
value for every optional field). :meth:`SimulationSetup.to_toml` writes a matrix s·I as s and
a list of equal numbers as one number.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import tempfile
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import tomli_w

from arcbiped import _native
from arcbiped._native import InvalidParameterError
from arcbiped._tree import from_tree, to_tree
from arcbiped.setup_types import (
    Continuous,
    ControllerCase,
    ControllerSpec,
    Dopri5,
    FailureLimits,
    GainsSpec,
    GaitSpec,
    InitialCondition,
    Matrix,
    NoiseSpec,
    Radau5,
    Rk4,
    RobotSpec,
    RunBudget,
    Sampled,
    Setup,
    SimulationSpec,
    UncertaintySpec,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib  # the 3.10 backport (a dependency there)

__all__ = [
    "CASES",
    "OUTCOME_KINDS",
    "Continuous",
    "ControllerCase",
    "ControllerSpec",
    "Dopri5",
    "FailureLimits",
    "GainsSpec",
    "GaitSpec",
    "InitialCondition",
    "Matrix",
    "NoiseSpec",
    "Radau5",
    "Rk4",
    "RobotSpec",
    "RunBudget",
    "Sampled",
    "SimulationSetup",
    "SimulationSpec",
    "UncertaintySpec",
    "paper_setup",
]

#: The controller cases (Rust's ``ControllerCase``): Cases 1–4 of the paper and the
#: exact-model reference.
CASES: tuple[ControllerCase, ...] = cast(
    "tuple[ControllerCase, ...]", tuple(_native.controller_cases())
)
#: The outcome kinds of a run (Rust's ``FailureKind``, plus "completed").
OUTCOME_KINDS: tuple[str, ...] = tuple(_native.outcome_kinds())


def _compact(value: Any) -> Any:
    """The TOML form of a tree value: None dropped (TOML has no null; absent = None), s·I
    written as s, a list of equal numbers as that number (the reader expands both back)."""
    if isinstance(value, Mapping):
        return {k: _compact(v) for k, v in value.items() if v is not None}
    if isinstance(value, list) and value and all(isinstance(r, list) for r in value):
        n, s = len(value), value[0][0] if value[0] else None
        identity = all(
            len(r) == n and all(x == (s if i == j else 0.0) for j, x in enumerate(r))
            for i, r in enumerate(value)
        )
        return s if identity and isinstance(s, float) else value
    if isinstance(value, list) and len(value) > 1 and all(type(x) is float for x in value):
        return value[0] if all(x == value[0] for x in value) else value
    return value


@dataclass(frozen=True)
class SimulationSetup(Setup):
    """A whole experiment (Rust ``Setup``). The default is :func:`paper_setup` ``("arc")``.

    A setup always holds the full form: on construction the native core fills in and checks
    every key, type and shape (a number given for a matrix gain becomes the matrix); ranges
    are checked when it runs (or by :meth:`from_dict`).
    """

    def __post_init__(self) -> None:
        tree = _native.normalize_setup(to_tree(self), validate=False)
        self._assign(tree)

    def _assign(self, tree: Mapping[str, Any]) -> None:
        hints = typing.get_type_hints(Setup)
        for f in dataclasses.fields(Setup):
            object.__setattr__(self, f.name, from_tree(hints[f.name], tree[f.name]))

    def to_dict(self) -> dict[str, Any]:
        """The nested dict the native core reads, every key present (an optional part that is
        off is None, so the dict spells out the whole schema)."""
        return cast("dict[str, Any]", to_tree(self))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, validate: bool = True) -> SimulationSetup:
        """From a (possibly partial) setup dict: missing keys take :func:`paper_setup`'s
        values for ``controller.case``; everything is checked (ranges too unless
        ``validate=False``: those are then checked when the setup runs).

        :raises InvalidParameterError: unknown key, wrong type, value out of range (the key
            path is named, e.g. ``controller.gains.phi``).
        :raises ShapeError: a list or matrix of the wrong length.
        """
        if not isinstance(d, Mapping):
            raise InvalidParameterError(f"setup: expected a dict, got {type(d).__name__}")
        tree = _native.normalize_setup(dict(d), validate=validate)
        hints = typing.get_type_hints(Setup)
        return cls(
            **{f.name: from_tree(hints[f.name], tree[f.name]) for f in dataclasses.fields(Setup)}
        )

    def normalized(self) -> dict[str, Any]:
        """The full explicit dict, checked by the native core (ranges included)."""
        return _native.normalize_setup(self.to_dict())

    def to_toml(self, path: str | os.PathLike[str]) -> None:
        """Writes the setup as TOML, atomically (temporary file + rename)."""
        write_atomic(Path(path), tomli_w.dumps(_compact(self.to_dict())).encode())

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> SimulationSetup:
        """Reads a TOML setup (strict, as :meth:`from_dict`)."""
        with open(path, "rb") as f:
            return cls.from_dict(tomllib.load(f))

    def replace(self, **changes: Any) -> SimulationSetup:
        """A copy with some top-level sections replaced (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    def with_steps(self, steps: int) -> SimulationSetup:
        """A copy that walks ``steps`` steps."""
        return dataclasses.replace(
            self, simulation=dataclasses.replace(self.simulation, steps=steps)
        )


def paper_setup(case: ControllerCase = "arc") -> SimulationSetup:
    """The paper's Section V for ``case`` (Rust ``Setup::paper``): true masses [0.4, 0.8, 4.8]
    kg, the gains of the paper (K_ξ = 60 I for "ac"), the baseline f̃, no noise, 3 steps from
    0.2 rad / 0.3 rad/s initial errors at s0 = 0.15, RADAU5 rtol 1e-8 / atol 1e-10.

    :raises InvalidParameterError: for an unknown case.
    """
    return SimulationSetup.from_dict({"controller": {"case": case}})


def write_atomic(path: Path, data: bytes) -> None:
    """Writes ``data`` to ``path`` through a temporary file in the same folder + rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; use the usual file mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
