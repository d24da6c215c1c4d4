"""Fuzzing the native entry points: random and mutated inputs must end quickly with a result
or an ``arcbiped.ArcError``, never a crash, a hang or another exception.

Each execution draws one target and one input from a seeded generator:

- ``setup``: a paper setup dict with 1–4 keys replaced by hostile values (NaN, ±inf, 1e±300,
  0, negatives, huge integers, numpy scalars, strings, lists, nested dicts, None) or unknown
  keys added, read by ``_native.normalize_setup`` (parsing, defaults, every range check);
- ``gait``: the same dicts planned by ``_native.Gait`` (planning and the start checks);
- ``biped``: ``Biped`` calls with hostile vectors and batches (wrong shapes, NaN, 1e300);
- ``run``: a valid 1-step setup with hostile initial errors and a small budget simulated by
  ``_native.simulate`` (outcome or error, never a hang).

An execution that raises anything but ``ArcError`` (or ``KeyboardInterrupt``), or takes more
than ``--hang`` seconds, is a finding: it is printed with its seed and input and counted.
Usage (long runs niced): ``nice -n 19 python scripts/fuzz.py --executions 1000000``; the
test suite runs a short bounded run (``tests/test_fuzz.py``).
"""

from __future__ import annotations

import argparse
import copy
import math
import random
import sys
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from arcbiped import ArcError, _native

HOSTILE_NUMBERS: tuple[Any, ...] = (
    math.nan,
    math.inf,
    -math.inf,
    1e300,
    -1e300,
    1e-300,
    -1e-300,
    0,
    0.0,
    -1,
    -1.0,
    1,
    2.5,
    10**9,
    10**12,
    2**63,
    -(2**63),
    10**30,
    np.int64(7),
    np.float32(0.5),
    np.float64(math.nan),
    np.int8(-3),
    np.bool_(True),
    True,
    False,
)
HOSTILE_OTHERS: tuple[Any, ...] = (
    None,
    "x",
    "",
    "arc",
    [],
    [1.0],
    [1.0] * 9,
    [[1.0] * 9] * 9,
    [[1.0] * 3] * 3,
    [math.nan] * 9,
    {},
    {"a": 1},
    (1, 2),
    b"bytes",
    object(),
)


def _paths(tree: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out: list[tuple[Any, ...]] = []
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.append((*prefix, k))
            out.extend(_paths(v, (*prefix, k)))
    elif isinstance(tree, list) and len(tree) <= 9:
        for i, v in enumerate(tree):
            out.append((*prefix, i))
            out.extend(_paths(v, (*prefix, i)))
    return out


def _with(tree: Any, path: tuple[Any, ...], value: Any) -> Any:
    """``tree`` with the entry at ``path`` replaced, copying only the containers on the path
    (the rest is shared with ``tree``, which is left untouched)."""
    if not path:
        return value
    node = dict(tree) if isinstance(tree, dict) else list(tree)
    node[path[0]] = _with(node[path[0]], path[1:], value)
    return node


def hostile_value(rng: random.Random) -> Any:
    if rng.random() < 0.7:
        return rng.choice(HOSTILE_NUMBERS)
    return copy.deepcopy(rng.choice(HOSTILE_OTHERS)) if rng.random() < 0.9 else object()


@dataclass
class Corpus:
    """The paper setups of every case and their key paths (computed once)."""

    setups: dict[str, dict[str, Any]] = field(default_factory=dict)
    paths: dict[str, list[tuple[Any, ...]]] = field(default_factory=dict)

    @classmethod
    def build(cls) -> Corpus:
        c = cls()
        for case in _native.controller_cases():
            tree = _native.normalize_setup({"controller": {"case": case}})
            c.setups[case] = tree
            c.paths[case] = _paths(tree)
        return c


def mutated_setup(rng: random.Random, corpus: Corpus) -> dict[str, Any]:
    case = rng.choice(sorted(corpus.setups))
    tree: Any = corpus.setups[case]
    for _ in range(rng.randint(1, 4)):
        roll = rng.random()
        path = rng.choice(corpus.paths[case])
        try:
            if roll < 0.8:
                tree = _with(tree, path, hostile_value(rng))
            elif roll < 0.9:
                tree = _with(tree, (*path[:-1], f"unknown_{rng.randint(0, 9)}"), 1.0)
            else:
                tree = _with(tree, path, {})
        except (KeyError, IndexError, TypeError):
            pass  # an earlier mutation replaced a parent: the tree is hostile already
    if rng.random() < 0.05:
        return rng.choice([{}, {"controller": None}, {"simulation": []}, {1: 2}])
    return tree


def hostile_array(rng: random.Random, rows: int | None) -> Any:
    shape: tuple[int, ...] = (9,) if rows is None else (rows, 9)
    roll = rng.random()
    if roll < 0.3:
        return np.array(rng.choice([(8,), (10,), (3, 3), (0,), (2, 8), (1, 1, 9)]), dtype=float)
    if roll < 0.4:
        return rng.choice(HOSTILE_OTHERS)
    a = np.random.default_rng(rng.randrange(2**32)).normal(size=shape)
    if roll < 0.8:
        a.flat[rng.randrange(a.size)] = rng.choice([math.nan, math.inf, 1e300, -1e300, 1e-300])
    return a


_BIPED_CALLS: tuple[tuple[str, int], ...] = (
    ("mass_matrix", 1),
    ("coriolis_matrix", 2),
    ("gravity", 1),
    ("inverse_dynamics", 3),
    ("forward_dynamics", 3),
    ("regressor", 4),
    ("kinetic_energy", 2),
    ("swing_foot_position", 1),
    ("impact_map", 2),
    ("mass_matrix_batch", 1),
    ("inverse_dynamics_batch", 3),
    ("forward_dynamics_batch", 3),
)


def fuzz_biped(rng: random.Random, biped: Any) -> None:
    name, n_args = rng.choice(_BIPED_CALLS)
    rows = rng.choice([1, 2, 5]) if name.endswith("_batch") else None
    args = [hostile_array(rng, rows) for _ in range(n_args)]
    getattr(biped, name)(*args)


def fuzz_run(rng: random.Random) -> None:
    case = rng.choice(["arc", "computed_torque", "rc"])
    err = [rng.choice([0.0, 0.2, -0.5, 1.0, 3.0, 3.2]) for _ in range(9)]
    _native.simulate(
        {
            "controller": {"case": case},
            "simulation": {
                "steps": 1,
                "record_period": 0.01,
                "initial": {"position_error": err, "velocity_error": rng.uniform(-5, 5)},
                "limits": {"min_hip_height": rng.choice([-1.0, 0.3])},
                "budget": {"rhs_evals_per_step": 3000},
            },
        }
    )


@dataclass
class Report:
    executions: int = 0
    typed_errors: int = 0
    findings: list[str] = field(default_factory=list)
    slowest: float = 0.0
    by_target: Counter[str] = field(default_factory=Counter)


def run(
    executions: int,
    seed: int,
    hang_s: float,
    weights: dict[str, float],
    progress_every: int = 0,
) -> Report:
    """``executions`` fuzz executions from ``seed`` (see the module doc); every
    ``progress_every`` executions (0: never) a progress line is printed."""
    corpus = Corpus.build()
    biped = _native.Biped()
    targets: dict[str, Callable[[random.Random], None]] = {
        "setup": lambda r: _native.normalize_setup(mutated_setup(r, corpus)),
        "gait": lambda r: _native.Gait(mutated_setup(r, corpus)),
        "biped": lambda r: fuzz_biped(r, biped),
        "run": fuzz_run,
    }
    names = list(weights)
    report = Report()
    for i in range(executions):
        rng = random.Random(f"{seed}:{i}")
        target = rng.choices(names, [weights[n] for n in names])[0]
        start = time.monotonic()
        try:
            targets[target](rng)
        except ArcError:
            report.typed_errors += 1
        except Exception as err:  # the finding: any other exception
            report.findings.append(f"execution {i} ({target}, seed {seed}): {err!r}")
        elapsed = time.monotonic() - start
        report.slowest = max(report.slowest, elapsed)
        if elapsed > hang_s:
            report.findings.append(f"execution {i} ({target}, seed {seed}): took {elapsed:.1f} s")
        report.executions += 1
        report.by_target[target] += 1
        if progress_every and report.executions % progress_every == 0:
            print(
                f"progress: {report.executions} executions, {len(report.findings)} findings, "
                f"slowest {report.slowest:.2f} s",
                flush=True,
            )
    return report


#: Setup parsing dominates (it is fast); planning, dynamics and short runs are mixed in.
DEFAULT_WEIGHTS = {"setup": 0.85, "gait": 0.02, "biped": 0.125, "run": 0.005}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--executions", type=int, default=100_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--hang", type=float, default=10.0, help="seconds that count as a hang")
    p.add_argument("--progress", type=int, default=10_000, help="executions per progress line")
    a = p.parse_args(argv)
    start = time.monotonic()
    report = run(a.executions, a.seed, a.hang, DEFAULT_WEIGHTS, a.progress)
    wall = time.monotonic() - start
    for f in report.findings:
        print(f, flush=True)
    print(
        f"{report.executions} executions in {wall:.0f} s ({dict(report.by_target)}), "
        f"{report.typed_errors} typed errors, {len(report.findings)} findings, "
        f"slowest {report.slowest:.2f} s"
    )
    return 1 if report.findings else 0


if __name__ == "__main__":
    sys.exit(main())
