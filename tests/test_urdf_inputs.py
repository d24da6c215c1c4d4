"""The single-state calls of ``arcbiped.Robot`` read every input layout the same way.

A float64 vector of any strides is copied entry by entry into an inline buffer (a heap one past
32 coordinates), anything else is converted first (crates/arc-py/src/conv.rs). Each layout must
give exactly what the batched form gives for the same state (its rows are read by another path,
a borrowed (N, n) array), for a short chain, a long one and one past the inline buffer; outputs
are fresh arrays; bad shapes and non-finite entries are errors naming the argument.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

import arcbiped
from urdf_models import chain_urdf

SIZES = [3, 20, 40]

Layout = Callable[[np.ndarray], object]
LAYOUTS: dict[str, Layout] = {
    "contiguous": lambda x: np.ascontiguousarray(x),
    "strided view": lambda x: np.repeat(x, 2)[::2],
    "reversed view": lambda x: x[::-1].copy()[::-1],
    "list": lambda x: x.tolist(),
    "float32": lambda x: x.astype(np.float32),
    "misaligned": lambda x: misaligned(x),
}


def misaligned(x: np.ndarray) -> np.ndarray:
    """``x`` as a float64 view one byte off its alignment (converted, never read in place)."""
    out = np.frombuffer(
        b"\0" + np.ascontiguousarray(x, dtype=np.float64).tobytes(), np.float64, offset=1
    )
    out = out.reshape(x.shape)
    assert not out.flags.aligned
    return out


def states(n: int) -> tuple[np.ndarray, ...]:
    """q, q̇, q̇_r, q̈_r; exactly representable in float32, so every layout holds the same values."""
    rng = np.random.default_rng(n)
    return tuple(rng.uniform(-1.0, 1.0, n).astype(np.float32).astype(np.float64) for _ in range(4))


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("layout", list(LAYOUTS))
def test_every_layout_gives_the_batched_result(n: int, layout: str) -> None:
    robot = arcbiped.Robot.from_urdf(chain_urdf(n))
    q, qd, qdr, qddr = states(n)
    a, b, c, d = (LAYOUTS[layout](x) for x in (q, qd, qdr, qddr))
    rows = [x[None, :] for x in (q, qd, qdr, qddr)]
    np.testing.assert_array_equal(
        robot.inverse_dynamics(a, b, d), robot.inverse_dynamics_batch(rows[0], rows[1], rows[3])[0]
    )
    np.testing.assert_array_equal(
        robot.forward_dynamics(a, b, d), robot.forward_dynamics_batch(rows[0], rows[1], rows[3])[0]
    )
    np.testing.assert_array_equal(robot.gravity(a), robot.gravity_batch(rows[0])[0])
    np.testing.assert_array_equal(robot.mass_matrix(a), robot.mass_matrix_batch(rows[0])[0])
    y, f0 = robot.regressor(a, b, c, d)
    y_rows, f0_rows = robot.regressor_batch(*rows)
    assert y.shape == (n, robot.nparams)
    assert f0.shape == (n,)
    np.testing.assert_array_equal(y, y_rows[0])
    np.testing.assert_array_equal(f0, f0_rows[0])


def test_a_misaligned_batch_gives_the_aligned_result() -> None:
    robot = arcbiped.Robot.from_urdf(chain_urdf(3))
    rows = [np.stack([x, -x]) for x in states(3)]
    expected = robot.regressor_batch(*rows)
    got = robot.regressor_batch(*(misaligned(x) for x in rows))
    for e, g in zip(expected, got, strict=True):
        np.testing.assert_array_equal(g, e)


@pytest.mark.parametrize("n", SIZES)
def test_outputs_are_fresh_arrays_and_inputs_stay_untouched(n: int) -> None:
    robot = arcbiped.Robot.from_urdf(chain_urdf(n))
    q, qd, qdr, qddr = states(n)
    before = [x.copy() for x in (q, qd, qdr, qddr)]
    y1, f1 = robot.regressor(q, qd, qdr, qddr)
    tau1 = robot.inverse_dynamics(q, qd, qddr)
    for out in (y1, f1, tau1):
        assert out.dtype == np.float64
        assert out.flags.c_contiguous
        assert out.flags.writeable
        assert not any(np.shares_memory(out, x) for x in (q, qd, qdr, qddr))
    expected = (y1.copy(), f1.copy(), tau1.copy())
    y1[:] = np.nan
    f1[:] = np.nan
    tau1[:] = np.nan
    y2, f2 = robot.regressor(q, qd, qdr, qddr)
    np.testing.assert_array_equal(y2, expected[0])
    np.testing.assert_array_equal(f2, expected[1])
    np.testing.assert_array_equal(robot.inverse_dynamics(q, qd, qddr), expected[2])
    for x, b in zip((q, qd, qdr, qddr), before, strict=True):
        np.testing.assert_array_equal(x, b)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("position", range(4))
def test_a_bad_argument_is_named(n: int, position: int) -> None:
    robot = arcbiped.Robot.from_urdf(chain_urdf(n))
    args = list(states(n))
    name = ["q", "qd", "qdr", "qddr"][position]
    wrong = list(args)
    wrong[position] = np.zeros(n + 1)
    with pytest.raises(arcbiped.ShapeError, match=rf"^{name}: expected shape \({n},\), got"):
        robot.regressor(*wrong)
    wrong[position] = np.zeros((n, 1))
    with pytest.raises(arcbiped.ShapeError, match=rf"^{name}: expected shape \({n},\), got"):
        robot.regressor(*wrong)
    for k, bad in ((0, np.nan), (n - 1, np.inf)):
        wrong[position] = args[position].copy()
        wrong[position][k] = bad
        with pytest.raises(arcbiped.NonFiniteError, match=rf"^{name}: entry {k} is not finite"):
            robot.regressor(*wrong)
        strided = np.repeat(wrong[position], 2)[::2]
        with pytest.raises(arcbiped.NonFiniteError, match=rf"^{name}: entry {k} is not finite"):
            robot.regressor(*(strided if i == position else a for i, a in enumerate(args)))
    rnea_position = {0: 0, 1: 1, 3: 2}.get(position)
    if rnea_position is not None:
        rnea_args = [args[0], args[1], args[3]]
        rnea_args[rnea_position] = np.full(n, np.nan)
        rnea_name = ["q", "qd", "qdd"][rnea_position]
        with pytest.raises(arcbiped.NonFiniteError, match=rf"^{rnea_name}: entry 0"):
            robot.inverse_dynamics(*rnea_args)
