"""Native objects shared by threads: concurrent calls (single and batched, overlapping while
the batched ones release the GIL) give exactly the serial results."""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import arcbiped
from arcbiped import _native

THREADS = 4
CALLS_PER_THREAD = 40
# Seconds after which a deadlocked child process is killed (a hang guard, not a timing).
HANG_GUARD = 120

# A child process: each object's call converts an input whose ``__array__`` or ``__float__``
# (Python code, run while the object may hold its lock) starts another thread calling the same
# object and sleeps, releasing the GIL. Both calls must finish with the serial result: a lock
# held while waiting with the GIL deadlocks the child, an unguarded borrow raises "Already
# borrowed" in the other thread.
CONVERSION_SCRIPT = """
import threading
import time

import numpy as np

import arcbiped
from arcbiped import _native
from urdf_robots import urdf_path


def check(call, q):
    serial = call(q)
    results = []

    class CallsWhileConverted:
        def convert(self):
            self.other = threading.Thread(target=lambda: results.append(call(q)))
            self.other.start()
            time.sleep(0.05)
            return q

        def __array__(self, dtype=None, copy=None):
            return np.asarray(self.convert())

        def __float__(self):
            return float(self.convert())

    slow = CallsWhileConverted()
    results.append(call(slow))
    slow.other.join()
    assert len(results) == 2, results
    assert all(np.array_equal(r, serial) for r in results)


biped = arcbiped.Biped()
check(biped.mass_matrix, np.linspace(-0.5, 0.5, 9))
robot = arcbiped.Robot.from_urdf(str(urdf_path("ur_description/urdf/ur5_robot.urdf")))
check(robot.mass_matrix, np.linspace(-0.5, 0.5, robot.ndof))
gait = _native.Gait()
check(gait.swing_foot_reference, 0.3)
"""


def all_equal(arrays: tuple[np.ndarray, ...], serial: tuple[np.ndarray, ...]) -> bool:
    """Whether each array of a call's result tuple equals the serial call's, entry for entry."""
    return all(np.array_equal(a, b) for a, b in zip(arrays, serial, strict=True))


def test_one_biped_shared_by_threads_gives_the_serial_results() -> None:
    biped = arcbiped.Biped()
    rng = np.random.default_rng(7)
    qs = rng.normal(size=(64, 9))
    qds = rng.normal(size=(64, 9))
    serial_batch = biped.mass_matrix_batch(qs)
    serial = [biped.coriolis_matrix(q, qd) for q, qd in zip(qs, qds, strict=True)]

    def work(k: int) -> bool:
        ok = True
        for i in range(CALLS_PER_THREAD):
            j = (k * CALLS_PER_THREAD + i) % len(qs)
            if (k + i) % 2:
                ok &= bool(np.array_equal(biped.mass_matrix_batch(qs), serial_batch))
            else:
                ok &= bool(np.array_equal(biped.coriolis_matrix(qs[j], qds[j]), serial[j]))
        return ok

    with ThreadPoolExecutor(THREADS) as pool:
        assert all(pool.map(work, range(THREADS * 2)))


def test_simulations_from_threads_give_the_serial_results() -> None:
    setup = {"controller": {"case": "computed_torque"}, "simulation": {"steps": 1}}
    serial = _native.simulate(setup)["t"]
    with ThreadPoolExecutor(THREADS) as pool:
        results = list(pool.map(lambda _: _native.simulate(setup)["t"], range(THREADS)))
    assert all(np.array_equal(r, serial) for r in results)


def test_one_robot_shared_by_threads_gives_the_serial_results() -> None:
    from urdf_robots import urdf_path

    robot = arcbiped.Robot.from_urdf(str(urdf_path("ur_description/urdf/ur5_robot.urdf")))
    rng = np.random.default_rng(11)
    qs, qds, qdrs, qddrs = (rng.normal(size=(32, robot.ndof)) for _ in range(4))
    serial_mass = robot.mass_matrix_batch(qs)
    serial_pair = robot.regressor_batch(qs, qds, qdrs, qddrs)
    serial_jac = [robot.frame_jacobian(q, "tool0") for q in qs]
    states = list(zip(qs, qds, qdrs, qddrs, strict=True))
    serial_reg = [robot.regressor(*state) for state in states]

    def work(k: int) -> bool:
        ok = True
        for i in range(CALLS_PER_THREAD):
            j = (k * CALLS_PER_THREAD + i) % len(qs)
            match (k + i) % 4:
                case 0:
                    ok &= bool(np.array_equal(robot.mass_matrix_batch(qs), serial_mass))
                case 1:
                    ok &= all_equal(robot.regressor_batch(qs, qds, qdrs, qddrs), serial_pair)
                case 2:
                    ok &= bool(np.array_equal(robot.frame_jacobian(qs[j], "tool0"), serial_jac[j]))
                case _:
                    ok &= all_equal(robot.regressor(*states[j]), serial_reg[j])
        return ok

    with ThreadPoolExecutor(THREADS) as pool:
        assert all(pool.map(work, range(THREADS * 2)))


def test_one_gait_shared_by_threads_gives_the_serial_results() -> None:
    gait = _native.Gait()
    times = np.linspace(0.0, 0.9 * gait.period, 32)
    serial_samples = [gait.sample(t) for t in times]
    serial_feet = [gait.swing_foot_reference(s) for s in np.linspace(0.0, 1.0, 32)]
    serial_coefficients = gait.coefficients()
    phases = np.linspace(0.0, 1.0, 32)

    def work(k: int) -> bool:
        ok = True
        for i in range(CALLS_PER_THREAD):
            j = (k * CALLS_PER_THREAD + i) % len(times)
            match (k + i) % 3:
                case 0:
                    sample = gait.sample(times[j])
                    ok &= all_equal(sample, serial_samples[j])
                case 1:
                    foot = gait.swing_foot_reference(phases[j])
                    ok &= all_equal(foot, serial_feet[j])
                case _:
                    ok &= bool(np.array_equal(gait.coefficients(), serial_coefficients))
        return ok

    with ThreadPoolExecutor(THREADS) as pool:
        assert all(pool.map(work, range(THREADS * 2)))


def test_a_call_running_python_code_on_its_input_lets_other_threads_call_the_object() -> None:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.run(
        [sys.executable, "-c", CONVERSION_SCRIPT],
        env=env,
        capture_output=True,
        text=True,
        timeout=HANG_GUARD,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
