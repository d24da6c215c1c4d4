"""Bad input to ``Biped`` gives a clear arcbiped exception naming what was expected and what
came — never a crash: wrong lengths and shapes, NaN and infinities, non-positive masses, an
unknown stance side, batches with mismatched rows, a NaN deep inside a batch."""

from __future__ import annotations

import numpy as np
import pytest

import arcbiped


@pytest.fixture
def biped() -> arcbiped.Biped:
    return arcbiped.Biped()


def test_wrong_length_and_shape(biped: arcbiped.Biped) -> None:
    with pytest.raises(arcbiped.ShapeError, match=r"q: expected shape \(9,\), got \(8,\)"):
        biped.mass_matrix(np.zeros(8))
    with pytest.raises(arcbiped.ShapeError, match=r"qd: expected shape \(9,\), got \(3, 3\)"):
        biped.coriolis_matrix(np.zeros(9), np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"got \(10,\)"):
        biped.gravity([0.0] * 10)


def test_non_finite_values(biped: arcbiped.Biped) -> None:
    q = np.zeros(9)
    q[4] = np.nan
    with pytest.raises(arcbiped.NonFiniteError, match="q: entry 4 is not finite"):
        biped.gravity(q)
    qd = np.zeros(9)
    qd[0] = np.inf
    with pytest.raises(arcbiped.NonFiniteError, match="qd"):
        biped.regressor(np.zeros(9), qd, np.zeros(9), np.zeros(9))


def test_non_numeric_input_is_a_type_error(biped: arcbiped.Biped) -> None:
    with pytest.raises(TypeError):
        biped.gravity(["a"] * 9)


@pytest.mark.parametrize(
    ("masses", "pattern"),
    [
        ([0.4, -0.8, 4.8], "upper limb mass m2 must be positive"),
        ([0.0, 0.8, 4.8], "lower limb mass m1"),
        ([0.4, 0.8, np.nan], "masses: entry 2 is not finite"),
    ],
)
def test_bad_masses(masses: list[float], pattern: str) -> None:
    with pytest.raises(ValueError, match=pattern) as info:
        arcbiped.Biped(masses=masses)
    assert isinstance(info.value, arcbiped.ArcError)


def test_bad_stance() -> None:
    with pytest.raises(arcbiped.InvalidParameterError, match="stance: expected 'left' or 'right'"):
        arcbiped.Biped(stance="middle")


def test_batch_errors(biped: arcbiped.Biped) -> None:
    with pytest.raises(arcbiped.ShapeError, match=r"qs: expected shape \(N, 9\)"):
        biped.mass_matrix_batch(np.zeros(9))
    with pytest.raises(arcbiped.ShapeError, match="qds"):
        biped.coriolis_matrix_batch(np.zeros((4, 9)), np.zeros((5, 9)))
    qs = np.zeros((50, 9))
    qs[37, 2] = np.nan
    with pytest.raises(arcbiped.NonFiniteError, match=r"\(37, 2\)"):
        biped.gravity_batch(qs)


def test_singular_configuration_is_an_error_not_a_crash(biped: arcbiped.Biped) -> None:
    # forward dynamics at any finite state of this robot is defined (M is PD); a huge torque
    # still gives a finite answer rather than a panic
    qdd = biped.forward_dynamics(np.zeros(9), np.zeros(9), np.full(9, 1e6))
    assert np.all(np.isfinite(qdd))
