"""The native module loads, exposes its exception tree, and its numpy adapters accept what
they should (zero-copy for contiguous float64) and reject the rest with precise messages."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import arcbiped
from arcbiped import _native, setup_types

VALUE_ERRORS = [
    arcbiped.ShapeError,
    arcbiped.NonFiniteError,
    arcbiped.InvalidParameterError,
    arcbiped.NotPositiveDefiniteError,
]


def test_version_matches_package_metadata() -> None:
    from importlib.metadata import version

    assert arcbiped.__version__ == _native.__version__ == version("arcbiped")


@pytest.mark.parametrize("cls", VALUE_ERRORS)
def test_value_errors_are_arc_and_value_errors(cls: type[Exception]) -> None:
    assert issubclass(cls, arcbiped.ArcError)
    assert issubclass(cls, ValueError)
    assert cls.__module__ == "arcbiped"
    assert cls.__doc__


def test_simulation_error_is_not_a_value_error() -> None:
    assert issubclass(arcbiped.SimulationError, arcbiped.ArcError)
    assert not issubclass(arcbiped.SimulationError, ValueError)
    assert issubclass(arcbiped.ArcError, Exception)


@pytest.mark.parametrize("cls", [*VALUE_ERRORS, arcbiped.SimulationError, arcbiped.ArcError])
def test_exceptions_pickle(cls: type[Exception]) -> None:
    err = pickle.loads(pickle.dumps(cls("boom")))
    assert type(err) is cls
    assert str(err) == "boom"


#: Public names implemented in Python (the typed front end over the native calls), besides the
#: generated setup classes (``arcbiped.setup_types``).
PYTHON_NAMES = {
    "Certificate",
    "CertificateOptions",
    "GainScan",
    "Gait",
    "Outcome",
    "SimulationResult",
    "SimulationSetup",
    "StepRecord",
    "paper_setup",
    "certify",
    "run_summaries",
    "scan_gains",
    "simulate",
    "simulate_many",
    "TrackingResult",
    "track",
    "track_many",
}


#: Name lists read from the native enums.
NATIVE_LISTS = {"CASES": _native.controller_cases, "OUTCOME_KINDS": _native.outcome_kinds}


def test_public_names() -> None:
    for name in arcbiped.__all__:
        if name in NATIVE_LISTS:
            assert getattr(arcbiped, name) == tuple(NATIVE_LISTS[name]()), name
        elif name in PYTHON_NAMES or name in setup_types.__all__:
            assert getattr(arcbiped, name).__module__.startswith("arcbiped."), name
        else:
            assert getattr(arcbiped, name) is getattr(_native, name)


def test_contiguous_float64_is_returned_without_copy() -> None:
    q = np.linspace(0.0, 1.0, 9)
    assert _native.check_vector("q", q, 9) is q
    qs = np.zeros((4, 9))
    assert _native.check_batch("qs", qs, 9) is qs


def test_readonly_array_is_accepted() -> None:
    q = np.arange(9.0)
    q.flags.writeable = False
    assert _native.check_vector("q", q, 9) is q


@pytest.mark.parametrize(
    "value",
    [
        list(range(9)),
        tuple(float(i) for i in range(9)),
        np.arange(9, dtype=np.int32),
        np.arange(9, dtype=np.uint8),
        np.arange(9, dtype=np.float32),
        np.arange(9, dtype=">f8"),
        np.arange(18.0)[::2] / 2,
    ],
    ids=["list", "tuple", "int32", "uint8", "float32", "big-endian", "strided"],
)
def test_conversions_copy_to_float64(value: object) -> None:
    out = _native.check_vector("q", value, 9)
    assert out.dtype == np.float64
    assert out.flags.c_contiguous
    np.testing.assert_array_equal(out, np.arange(9.0))


@pytest.mark.parametrize(
    ("value", "got"),
    [(np.zeros((3, 3)), "(3, 3)"), (np.zeros(8), "(8,)"), ([1.0, 2.0], "(2,)"), (3.0, "()")],
)
def test_wrong_shape_message(value: object, got: str) -> None:
    with pytest.raises(arcbiped.ShapeError) as info:
        _native.check_vector("q", value, 9)
    assert str(info.value) == f"q: expected shape (9,), got {got}"


def test_ragged_sequence_is_a_shape_error() -> None:
    with pytest.raises(arcbiped.ShapeError, match="ragged"):
        _native.check_vector("q", [[1.0], [1.0, 2.0]], 2)


@pytest.mark.parametrize(
    "value",
    [["a"] * 9, np.zeros(9, dtype=complex), np.zeros(9, dtype=bool), [None] * 9, None],
    ids=["str", "complex", "bool", "object", "None"],
)
def test_non_numeric_is_a_type_error(value: object) -> None:
    with pytest.raises(TypeError, match=r"^q: expected a real numeric array"):
        _native.check_vector("q", value, 9)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_entry_is_named(bad: float) -> None:
    q = np.zeros(9)
    q[4] = bad
    with pytest.raises(arcbiped.NonFiniteError, match=r"^q: entry 4 is not finite"):
        _native.check_vector("q", q, 9)
    with pytest.raises(ValueError, match="not finite"):
        _native.check_vector("q", q.tolist(), 9)


def test_batch_shapes() -> None:
    assert _native.check_batch("qs", np.zeros((0, 9)), 9).shape == (0, 9)
    out = _native.check_batch("qs", [[1, 2], [3, 4], [5, 6]], 2)
    np.testing.assert_array_equal(out, np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]))
    fortran = np.asfortranarray(np.arange(18.0).reshape(2, 9))
    out = _native.check_batch("qs", fortran, 9)
    assert out.flags.c_contiguous
    np.testing.assert_array_equal(out, fortran)


@pytest.mark.parametrize(
    ("value", "got"),
    [(np.zeros(9), "(9,)"), (np.zeros((2, 8)), "(2, 8)"), (np.zeros((2, 9, 1)), "(2, 9, 1)")],
)
def test_batch_wrong_shape_message(value: np.ndarray, got: str) -> None:
    with pytest.raises(arcbiped.ShapeError) as info:
        _native.check_batch("qs", value, 9)
    assert str(info.value) == f"qs: expected shape (N, 9), got {got}"


def test_batch_non_finite_names_row_and_column() -> None:
    qs = np.zeros((5, 9))
    qs[3, 2] = np.inf
    with pytest.raises(arcbiped.NonFiniteError, match=r"^qs: entry \(3, 2\) is not finite \(inf\)"):
        _native.check_batch("qs", qs, 9)
