"""One parser: ``SimulationSetup.from_dict`` accepts exactly the dicts the native reader
(``_native.normalize_setup``) accepts, numpy scalars included, and fills the defaults the same
way (a property test on random partial dicts)."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from arcbiped import ArcError, InvalidParameterError, _native
from arcbiped.config import SimulationSetup

PAPER = _native.normalize_setup({})


def _leaf_paths(tree: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(tree, dict):
        return [p for k, v in tree.items() for p in _leaf_paths(v, (*prefix, k))]
    return [prefix]


LEAVES = _leaf_paths(PAPER)

values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.booleans(),
    st.none(),
    st.text(max_size=3),
    st.sampled_from([np.float32(0.25), np.int64(3), np.float64(2.0), np.int32(-1)]),
    st.lists(st.floats(-10, 10), max_size=10),
    st.sampled_from(["arc", "rc", "ac", "io_pd", "computed_torque", "dopri5", "rk4", "left"]),
)


@st.composite
def partial_setups(draw: st.DrawFn) -> dict[str, Any]:
    """A sparse setup dict: a few leaves of the paper tree, each the paper's value or a random
    one (possibly missing whole sections, as a user writes them)."""
    chosen = draw(st.lists(st.sampled_from(LEAVES), max_size=6, unique=True))
    out: dict[str, Any] = {}
    for path in chosen:
        paper = PAPER
        for part in path:
            paper = paper[part]
        value = copy.deepcopy(paper) if draw(st.booleans()) else draw(values)
        node = out
        for part in path[:-1]:
            node = node.setdefault(part, {})
        node[path[-1]] = value
    return out


def _native_view(d: dict[str, Any]) -> Any:
    try:
        return _native.normalize_setup(copy.deepcopy(d))
    except ArcError as err:
        return type(err)


def _python_view(d: dict[str, Any]) -> Any:
    try:
        return SimulationSetup.from_dict(copy.deepcopy(d)).to_dict()
    except ArcError as err:
        return type(err)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(partial_setups())
def test_python_and_native_readers_agree(d: dict[str, Any]) -> None:
    native, python = _native_view(d), _python_view(d)
    if isinstance(native, type) or isinstance(python, type):
        assert native == python, (d, native, python)
    else:
        assert _native.normalize_setup(python) == native


def test_an_integrator_section_without_tolerances_reads_the_same() -> None:
    # the paper's method: its tolerances are the defaults; another method has no default
    # tolerances to take, and both readers say so the same way
    same_method = {"simulation": {"integrator": {"method": "radau5"}}}
    assert SimulationSetup.from_dict(same_method).to_dict() == _native.normalize_setup(same_method)
    other = {"simulation": {"integrator": {"method": "dopri5"}}}
    assert _python_view(other) == _native_view(other) == InvalidParameterError
