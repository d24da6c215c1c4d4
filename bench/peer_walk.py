"""Performance peer: the 20-step exact-model computed-torque walk written as a Python user
would without arcbiped — Pinocchio for the dynamics (from arcbiped's URDF), SciPy's
``solve_ivp`` (RK45, rtol 1e-8, atol 1e-10, the same tolerance as arcbiped's default DOPRI5)
with a terminal touchdown event, the rigid plastic impact solved from its KKT system with the
floating-base (translation) model, and the leg relabeling of docs/conventions.md. The
reference is arcbiped's gait: the Bezier coefficients of every step come from the
``dump_gait`` example, which also runs arcbiped's walk and reports its wall time.

Both sides start on the reference at phase 0; the touchdown guard is armed 0.2·T_s after each
step start, as in arcbiped. The script checks that the peer's impact times agree with
arcbiped's to 1e-6 s (evidence that both simulate the same thing) and prints both wall times,
real-time factors and their ratio. Run from the repository root::

    python bench/peer_walk.py [--steps 20]

Results are printed, not stored.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import tempfile
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import pinocchio as pin  # type: ignore[import-untyped]
from scipy.integrate import solve_ivp  # type: ignore[import-untyped]

Array = npt.NDArray[np.float64]
NDOF = 9
STEP_TIME_TOL = 1e-6


def cargo_example(name: str, *args: str) -> str:
    """stdout of a release example of biped-dyn."""
    cmd = ["cargo", "run", "-q", "--release", "-p", "biped-dyn", "--example", name, "--", *args]
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


@dataclass
class Side:
    """Pinocchio models of one stance side: fixed base (9 DOF) and translating base (12)."""

    model: Any
    data: Any
    ext: Any
    ext_data: Any
    foot: int
    ext_foot: int
    ext_shank: int


def load_side(urdf: str) -> Side:
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(urdf)
        path = f.name
    try:
        model = pin.buildModelFromUrdf(path)
        ext = pin.buildModelFromUrdf(path, pin.JointModelTranslation())
    finally:
        os.unlink(path)
    assert model.nq == NDOF
    assert ext.nq == NDOF + 3
    return Side(
        model,
        model.createData(),
        ext,
        ext.createData(),
        model.getFrameId("swing_foot"),
        ext.getFrameId("swing_foot"),
        ext.getFrameId("swing_shank"),
    )


class Bezier:
    """b(s) = Σ α_i B_i^M(s) per joint, with derivatives in s."""

    def __init__(self, alpha: Array) -> None:
        self.alpha = alpha  # (M+1, 9)
        self.m = alpha.shape[0] - 1
        self.d1 = self.m * np.diff(alpha, axis=0)
        self.d2 = (self.m - 1) * np.diff(self.d1, axis=0)

    @staticmethod
    def _basis(n: int, s: float) -> Array:
        i = np.arange(n + 1)
        binom = np.array([math.comb(n, j) for j in range(n + 1)], dtype=np.float64)
        return np.asarray(binom * s**i * (1.0 - s) ** (n - i), dtype=np.float64)

    def eval(self, s: float) -> tuple[Array, Array, Array]:
        return (
            self._basis(self.m, s) @ self.alpha,
            self._basis(self.m - 1, s) @ self.d1,
            self._basis(self.m - 2, s) @ self.d2,
        )


def zxy_angles(r: Array) -> Array:
    """(a, b, c) with R = Rz(a) Rx(b) Ry(c)."""
    b = math.asin(max(-1.0, min(1.0, r[2, 1])))
    a = math.atan2(-r[0, 1], r[1, 1])
    c = math.atan2(-r[2, 0], r[2, 2])
    return np.array([a, b, c])


def zxy_rates(angles: Array, omega: Array) -> Array:
    a, b = angles[0], angles[1]
    rz = pin.utils.rotate("z", a)
    rx = pin.utils.rotate("x", b)
    e = np.column_stack([[0.0, 0.0, 1.0], rz @ [1.0, 0.0, 0.0], rz @ rx @ [0.0, 1.0, 0.0]])
    return np.asarray(np.linalg.solve(e, omega), dtype=np.float64)


PERM = [8, 7, 6, 5, 4, 3]  # new q4..q9 = old q9, q8, q7, q6, q5, q4 (0-based 3..8)


def impact(side: Side, q: Array, v: Array) -> tuple[Array, Array, Array]:
    """Rigid plastic impact at the swing foot and relabeling: (q+, v+, impulse)."""
    qe = np.concatenate([np.zeros(3), q])
    ve = np.concatenate([np.zeros(3), v])
    m = pin.crba(side.ext, side.ext_data, qe)
    m = np.triu(m) + np.triu(m, 1).T
    pin.computeJointJacobians(side.ext, side.ext_data, qe)
    pin.framesForwardKinematics(side.ext, side.ext_data, qe)
    jac = pin.getFrameJacobian(
        side.ext, side.ext_data, side.ext_foot, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )[:3]
    n = side.ext.nv
    kkt = np.block([[m, -jac.T], [jac, np.zeros((3, 3))]])
    sol = np.linalg.solve(kkt, np.concatenate([m @ ve, np.zeros(3)]))
    ve_plus, impulse = sol[:n], sol[n:]
    # relabel: new stance ankle angles from the old swing shank's world orientation
    pin.forwardKinematics(side.ext, side.ext_data, qe, ve_plus)
    pin.updateFramePlacements(side.ext, side.ext_data)
    rot = side.ext_data.oMf[side.ext_shank].rotation
    omega = pin.getFrameVelocity(
        side.ext, side.ext_data, side.ext_shank, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    ).angular
    angles = zxy_angles(rot)
    q_plus = np.concatenate([angles, q[PERM]])
    v_plus = np.concatenate([zxy_rates(angles, omega), ve_plus[3:][PERM]])
    return q_plus, v_plus, impulse


def peer_walk(gait: dict[str, Any], sides: dict[str, Side], steps: int) -> list[float]:
    """The walk; returns the impact times."""
    period = float(gait["period"])
    arm = float(gait["guard_arm_fraction"]) * period
    kp, kd = float(gait["kp"]), float(gait["kd"])
    t = 0.0
    x: Array | None = None
    ends: list[float] = []
    for k in range(1, steps + 1):
        step = gait["steps"][k - 1]
        side = sides[step["side"]]
        bez = Bezier(np.asarray(step["alpha"], dtype=np.float64))
        tau = (k - 1) * period

        def reference(tt: float, bez: Bezier = bez, tau: float = tau) -> tuple[Array, ...]:
            b, db, ddb = bez.eval((tt - tau) / period)
            return b, db / period, ddb / period**2

        if x is None:
            qd0, vd0, _ = reference(t)
            x = np.concatenate([qd0, vd0])

        def rhs(tt: float, y: Array, side: Side = side, reference: Any = reference) -> Array:
            q, v = y[:NDOF], y[NDOF:]
            q_d, v_d, a_d = reference(tt)
            a_cmd = a_d - kp * (q - q_d) - kd * (v - v_d)
            u = pin.rnea(side.model, side.data, q, v, a_cmd)
            a = pin.aba(side.model, side.data, q, v, u)
            return np.concatenate([v, a])

        def touchdown(_tt: float, y: Array, side: Side = side) -> float:
            pin.framesForwardKinematics(side.model, side.data, y[:NDOF])
            return float(side.data.oMf[side.foot].translation[2])

        touchdown.terminal = True  # type: ignore[attr-defined]
        touchdown.direction = -1.0  # type: ignore[attr-defined]
        opts: dict[str, Any] = {"method": "RK45", "rtol": 1e-8, "atol": 1e-10}
        # guard disarmed for the first 0.2·T_s (the swing foot starts on the ground)
        first = solve_ivp(rhs, (t, t + arm), x, **opts)
        second = solve_ivp(
            rhs,
            (t + arm, tau + float(gait["phase_max"]) * period),
            first.y[:, -1],
            events=touchdown,
            **opts,
        )
        if second.status != 1 or len(second.t_events[0]) == 0:
            raise RuntimeError(f"step {k}: no touchdown")
        t = float(second.t_events[0][0])
        y = second.y_events[0][0]
        q_plus, v_plus, impulse = impact(side, y[:NDOF], y[NDOF:])
        if impulse[2] <= 0.0:
            raise RuntimeError(f"step {k}: invalid impact {impulse}")
        x = np.concatenate([q_plus, v_plus])
        ends.append(t)
    return ends


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=20)
    args = parser.parse_args()
    gait = json.loads(cargo_example("dump_gait", str(args.steps)))
    sides = {s: load_side(cargo_example("biped_urdf", s)) for s in ("left", "right")}
    walk_out = cargo_example("walk_computed_torque", str(args.steps))
    match = re.search(r"wall ([0-9.]+) s", walk_out)
    walk_wall = float(match.group(1)) if match else float("nan")

    peer_walk(gait, sides, 1)  # warm-up (imports, first calls)
    start = time.perf_counter()
    ends = peer_walk(gait, sides, args.steps)
    peer_wall = time.perf_counter() - start

    ours = gait["arcbiped"]
    ours_ends = [float(v) for v in ours["step_ends"]]
    diff = max(abs(a - b) for a, b in zip(ends, ours_ends, strict=True))
    sim = ends[-1]
    arc_wall = float(ours["wall"])
    print(f"steps {args.steps}, simulated {sim:.3f} s")
    print(f"peer impact times: {[round(v, 9) for v in ends]}")
    print(f"max |T_peer - T_arcbiped| = {diff:.3e} s (tolerance {STEP_TIME_TOL:e})")
    print(
        f"arcbiped ({ours['integrator']}, {ours['rhs_evals']} rhs evals, 1 ms recording): "
        f"wall {arc_wall:.4f} s, RTF {sim / arc_wall:.1f}  "
        f"(walk_computed_torque example: wall {walk_wall:.4f} s)"
    )
    print(f"peer (Pinocchio + solve_ivp RK45): wall {peer_wall:.4f} s, RTF {sim / peer_wall:.2f}")
    print(f"ratio peer / arcbiped: {peer_wall / arc_wall:.1f}x")
    if diff > STEP_TIME_TOL:
        raise SystemExit(f"impact times differ by {diff:.3e} s > {STEP_TIME_TOL:e}")


if __name__ == "__main__":
    main()
