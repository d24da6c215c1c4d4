"""``arcbiped.simulate`` / ``simulate_many`` and the ``Gait`` binding."""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pytest

import arcbiped
from arcbiped.config import (
    ControllerSpec,
    GainsSpec,
    InitialCondition,
    SimulationSetup,
    UncertaintySpec,
)
from arcbiped.experiments.walk import walk_setup, world_skeletons

#: Computed torque on the exact model from the reference: the steps last T_s up to the
#: touchdown location tolerance; 1 % is the acceptance bound.
STEP_DURATION_RTOL = 0.01
#: Exact-model tracking from zero error: the error is integrator round-off (RADAU5 1e-8).
CT_TRACKING_TOL = 1e-6


@pytest.fixture(scope="module")
def ct_walk() -> arcbiped.SimulationResult:
    return arcbiped.simulate(walk_setup(steps=3))


def test_computed_torque_walks_three_steps(ct_walk: arcbiped.SimulationResult) -> None:
    r = ct_walk
    assert r.outcome.ok, r.outcome
    assert r.outcome.kind == "completed"
    assert r.outcome.step == 3
    assert len(r.steps) == 3
    np.testing.assert_allclose(r.step_durations, 0.4, rtol=STEP_DURATION_RTOL)
    err = float(np.abs(r.error).max())
    assert err < CT_TRACKING_TOL, err
    assert [s.side for s in r.steps] == ["left", "right", "left"]
    assert all(s.impulse[2] > 0 and s.old_foot_vertical_velocity >= 0 for s in r.steps)
    assert r.integrator.startswith("RADAU5")
    assert r.stats.accepted > 0
    print(f"CT durations {r.step_durations}, max |q - q_d| {err:.2e}, wall {r.wall_time:.3f} s")


def test_result_shapes(ct_walk: arcbiped.SimulationResult) -> None:
    r = ct_walk
    n = r.t.shape[0]
    assert n > 1000
    for name in ("q", "qd", "q_des", "qd_des", "u"):
        assert getattr(r, name).shape == (n, 9), name
    assert r.controller_state.shape == (n, 0)  # PD has no state
    assert r.beta_hat.shape == (n, 3)
    assert r.unmodeled_norm.shape == (n,)
    assert not r.unmodeled_norm.any()
    assert r.side.shape == (n,)
    assert r.side.dtype == np.int8
    # the post-impact row of the last impact belongs to the next step
    assert r.step.shape == (n,)
    assert set(np.unique(r.step)) == {1, 2, 3, 4}
    assert int(np.sum(r.step == 4)) == 1
    assert set(np.unique(r.side)) == {0, 1}
    assert np.all(np.diff(r.t) >= 0)
    s = r.steps[0]
    assert s.q_minus.shape == s.qd_plus.shape == (9,)
    assert s.impulse.shape == s.touchdown_velocity.shape == (3,)
    assert s.kinetic_energy.shape == (2,)
    assert s.kinetic_energy[1] <= s.kinetic_energy[0]
    assert r.outcome.q.shape == r.outcome.qd.shape == (9,)
    arrays = r.arrays()
    assert arrays["steps_q_minus"].shape == (3, 9)


def test_arc_paper_setup_and_wall_time() -> None:
    start = time.perf_counter()
    r = arcbiped.simulate()  # paper_setup("arc"), 3 steps
    wall = time.perf_counter() - start
    assert r.setup == arcbiped.paper_setup("arc")
    assert r.outcome.ok, r.outcome
    assert r.controller_state.shape[1] > 0
    assert np.isfinite(r.beta_hat).all()
    print(f"ARC 3 steps: wall {wall:.2f} s, durations {r.step_durations}")


def test_simulate_many_equals_sequential() -> None:
    base = walk_setup(steps=2)
    setups = [
        base,
        base.replace(uncertainty=UncertaintySpec()),
        arcbiped.paper_setup("io_pd").with_steps(2),
        base.replace(
            controller=ControllerSpec(case="io_pd", gains=GainsSpec(beta_hat0=(0.4, 0.8, 4.8)))
        ),
    ]
    many = arcbiped.simulate_many(setups)
    for s, r in zip(setups, many, strict=True):
        one = arcbiped.simulate(s)
        assert r.setup == s
        assert r.outcome.kind == one.outcome.kind
        for name, a in one.arrays().items():
            b = r.arrays()[name]
            nan = a.dtype.kind == "f"
            assert a.dtype == b.dtype, name
            assert np.array_equal(a, b, equal_nan=nan), name


def test_simulate_many_names_the_bad_index() -> None:
    good = walk_setup(steps=1)
    bad_gains = dataclasses.replace(good.controller.gains, k_xi=-1.0)
    bad = good.replace(controller=ControllerSpec(case="arc", gains=bad_gains))
    with pytest.raises(
        arcbiped.InvalidParameterError, match=r"setups\[1\]: controller\.gains\.k_xi"
    ) as info:
        arcbiped.simulate_many([good, bad])
    assert isinstance(info.value, arcbiped.ArcError)
    with pytest.raises(arcbiped.InvalidParameterError, match=r"setups\[0\]: foo"):
        arcbiped._native.simulate_batch([{"foo": 1}])


@pytest.mark.parametrize(
    ("change", "error"),
    [
        ({"simulation": {"integrator": {"rtol": -1.0}}}, arcbiped.InvalidParameterError),
        ({"simulation": {"initial": {"velocity_error": [0.0] * 8}}}, arcbiped.ShapeError),
        ({"controller": {"case": "computed_torgue"}}, arcbiped.InvalidParameterError),
        ({"controller": {"gains": {"k_xi": -1.0}}}, arcbiped.ArcError),
        ({"gait": {"pelvis_height": 2.0}}, arcbiped.InvalidParameterError),
    ],
)
def test_bad_inputs_raise_arc_errors(change: dict, error: type[Exception]) -> None:
    with pytest.raises(error):
        arcbiped.simulate(SimulationSetup.from_dict(change))


def test_a_fall_is_an_outcome() -> None:
    # weak PD from a 0.2 rad / 0.3 rad/s initial error: the robot does not walk
    base = walk_setup(steps=3)
    s = base.replace(
        controller=ControllerSpec(case="computed_torque", kp=1.0, kd=1.0),
        simulation=dataclasses.replace(base.simulation, initial=InitialCondition()),
    )
    r = arcbiped.simulate(s)
    assert not r.outcome.ok
    assert r.outcome.kind in ("fell", "scuffed", "step_too_long", "step_too_short", "diverged")
    assert r.outcome.message


def test_gait_binding() -> None:
    g = arcbiped.Gait(walk_setup())
    assert (g.step_index, g.stance, g.period) == (1, "left", 0.4)
    q, qd, qdd = g.sample(0.1)
    assert q.shape == qd.shape == qdd.shape == (9,)
    assert g.phase(0.1) == pytest.approx(0.25)
    p, v = g.swing_foot_reference(1.0)
    assert abs(p[2]) < 1e-6
    assert v[2] < 0
    report = g.on_impact(0.4, [0.4, 0.8, 4.8])
    assert (g.step_index, g.stance, report["step"]) == (2, "right", 2)
    # the replanned start is the impact map of the planned pre-impact state (true masses)
    q_end, qd_end, _ = arcbiped.Gait(walk_setup()).sample(0.4)
    q_plus, qd_plus, _ = arcbiped.Biped().impact_map(q_end, qd_end)
    q2, qd2, _ = g.sample(0.4)
    np.testing.assert_allclose(q2, q_plus, atol=1e-12)
    np.testing.assert_allclose(qd2, qd_plus, atol=1e-10)
    with pytest.raises(arcbiped.InvalidParameterError):
        g.sample(10.0)


def test_world_skeletons_accumulate_steps(ct_walk: arcbiped.SimulationResult) -> None:
    times, points, segments = world_skeletons(ct_walk, every=0.1)
    assert points.shape == (times.shape[0], 8, 3)
    assert len(segments) == 7
    assert np.all(np.diff(times) > 0)
    # the stance ankle of step k sits at (k - 1) L along x, on the ground
    for k in (1, 2, 3):
        i = int(np.argmax(ct_walk.step == k))
        t_k = ct_walk.t[i]
        j = int(np.argmin(np.abs(times - t_k - 0.05)))
        assert points[j, 0, 0] == pytest.approx(0.2 * (k - 1), abs=1e-6)
        assert points[j, 0, 2] == pytest.approx(0.0, abs=1e-8)  # touchdown location tol


def test_an_unplannable_gait_raises_the_same_in_both_batch_calls() -> None:
    """``simulate_batch`` and ``run_summaries`` share the Rust pre-check (``plan_all``): a gait
    that cannot be planned raises before anything runs, naming its index, in both."""
    good = walk_setup(steps=1).to_dict()
    bad = SimulationSetup.from_dict({"gait": {"pelvis_height": 0.52}}).to_dict()  # leg: 0.50 m
    for call in (arcbiped._native.simulate_batch, arcbiped._native.run_summaries):
        with pytest.raises(arcbiped.InvalidParameterError, match=r"^setups\[1\]: gait"):
            call([good, bad])
