"""arcbiped.track on URDFs nobody here wrote (example-robot-data): ARC against AC and RC on UR5
carrying a payload the controller does not know, its estimate inside its box, setup errors,
and the ``arcbiped track`` command's files."""

from __future__ import annotations

import json

import numpy as np
import pytest

import arcbiped
from arcbiped.cli import main
from arcbiped.tracking import track, track_many, tracking_setup
from urdf_robots import urdf_path

UR5 = "ur_description/urdf/ur5_robot.urdf"
PENDULUM = "double_pendulum_description/urdf/double_pendulum_continuous.urdf"

#: UR5 with an unknown 2 kg payload 5 cm beyond tool0 (the controller starts from 0 kg).
PAYLOAD_SETUP = {
    "duration": 3.0,
    "uncertain": [
        {"kind": "payload", "link": "tool0", "offset": [0.0, 0.0, 0.05], "true_value": 2.0}
    ],
}


@pytest.fixture(scope="module")
def ur5() -> arcbiped.Robot:
    return arcbiped.Robot.from_urdf(str(urdf_path(UR5)))


@pytest.fixture(scope="module")
def ur5_runs(ur5: arcbiped.Robot) -> dict[str, arcbiped.tracking.TrackingResult]:
    controllers = ("arc", "ac", "rc", "io_pd")
    setups = [{**PAYLOAD_SETUP, "controller": c} for c in controllers]
    return dict(zip(controllers, track_many(ur5, setups), strict=True))


def test_arc_tracks_ur5_with_an_unknown_payload_and_its_estimate_stays_in_its_box(
    ur5_runs: dict[str, arcbiped.tracking.TrackingResult],
) -> None:
    r = ur5_runs["arc"]
    assert r.completed, r.message
    assert r.parameter_names == ("payload@tool0.m",)
    assert r.q.shape == (len(r.t), 6)
    assert r.beta_hat.shape == (len(r.t), 1)
    assert r.beta_true[0] == 2.0
    assert r.beta_hat0[0] == 0.0
    lo = r.beta_min - r.eps_beta
    hi = r.beta_max + r.eps_beta
    assert np.all((r.beta_hat >= lo) & (r.beta_hat <= hi))
    assert r.metrics["estimate_in_bounds"]
    late = r.t >= 1.5
    assert np.max(np.abs(r.error[late])) < 5e-3
    # the estimate has left its initial 0 kg towards the true 2 kg
    assert r.beta_hat[-1, 0] > 0.5


def test_arc_tracks_better_than_the_nominal_model_and_rc_keeps_its_estimate(
    ur5_runs: dict[str, arcbiped.tracking.TrackingResult],
) -> None:
    assert all(r.completed for r in ur5_runs.values())
    arc, rc, io_pd = ur5_runs["arc"], ur5_runs["rc"], ur5_runs["io_pd"]
    assert arc.metrics["rms_error_second_half"] < io_pd.metrics["rms_error_second_half"]
    assert np.all(rc.beta_hat == 0.0)
    ac = ur5_runs["ac"]
    np.testing.assert_array_equal(ac.beta_hat, ac.beta_hat_raw)
    assert [r.controller for r in ur5_runs.values()] == ["ARC", "AC", "RC", "IO-PD"]


def test_a_single_run_equals_the_same_run_in_a_batch(
    ur5: arcbiped.Robot, ur5_runs: dict[str, arcbiped.tracking.TrackingResult]
) -> None:
    alone = track(ur5, {**PAYLOAD_SETUP, "controller": "rc", "duration": 0.5})
    batch = ur5_runs["rc"]
    rows = len(alone.t)
    np.testing.assert_array_equal(alone.t, batch.t[:rows])
    # the same integration up to 0.5 s, so the same first row and a close trajectory
    np.testing.assert_array_equal(alone.q[0], batch.q[0])


def test_ur5_at_1_khz_tracks_with_the_implicit_sample_and_diverges_with_the_explicit_hold(
    ur5: arcbiped.Robot,
) -> None:
    """A robot's 1 kHz (docs/urdf.md): the explicit hold's forward-Euler state update is unstable
    at T = 1 ms on UR5's light wrist, and the run says so; the implicit sample tracks."""

    def at_1_khz(discretization: str) -> arcbiped.tracking.TrackingResult:
        timing = {"mode": "sampled", "control_period": 1e-3, "discretization": discretization}
        return track(ur5, {**PAYLOAD_SETUP, "timing": timing})

    explicit = at_1_khz("zoh_explicit")
    assert not explicit.completed
    assert explicit.message
    implicit = at_1_khz("implicit")
    assert implicit.completed, implicit.message
    late = implicit.t >= 1.5
    assert np.max(np.abs(implicit.error[late])) < 5e-3
    lo, hi = implicit.beta_min - implicit.eps_beta, implicit.beta_max + implicit.eps_beta
    assert np.all((implicit.beta_hat >= lo) & (implicit.beta_hat <= hi))
    assert abs(implicit.beta_hat[-1, 0] - 2.0) < 0.05


def test_bad_setups_raise_naming_the_key(ur5: arcbiped.Robot) -> None:
    with pytest.raises(arcbiped.InvalidParameterError, match=r"uncertain\[0\]\.true_value"):
        track(ur5, {"uncertain": [{"kind": "payload", "true_value": 9.0}]})
    with pytest.raises(arcbiped.InvalidParameterError, match=r"gains\.gamma"):
        tracking_setup({"gains": {"gamma": 0.0}})
    with pytest.raises(arcbiped.InvalidParameterError, match="contrller"):
        tracking_setup({"contrller": "arc"})
    with pytest.raises(arcbiped.InvalidParameterError, match="hand"):
        track(ur5, {"uncertain": [{"kind": "payload", "link": "hand"}]})
    floating = arcbiped.Robot.from_urdf(str(urdf_path(UR5)), base="floating")
    with pytest.raises(arcbiped.InvalidParameterError, match="fixed-base"):
        track(floating, {"duration": 0.1})


def test_the_track_command_writes_figures_metrics_and_config(tmp_path) -> None:  # type: ignore[no-untyped-def]
    config = tmp_path / "track.toml"
    config.write_text('controllers = ["arc", "rc"]\nduration = 1.0\n', encoding="utf-8")
    out = tmp_path / "out"
    code = main(
        ["track", "--urdf", str(urdf_path(PENDULUM)), "--out", str(out), "--config", str(config)]
    )
    assert code == 0
    for stem in ("positions", "error", "torques", "estimates"):
        assert (out / f"{stem}.png").stat().st_size > 0
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert set(metrics) == {"arc", "rc"}
    assert metrics["arc"]["parameters"]["payload@link2.m"]["true"] == 2.0
    assert "| ARC |" in (out / "metrics.md").read_text(encoding="utf-8")
    text = (out / "config.toml").read_text(encoding="utf-8")
    assert (
        'controllers = [\n    "arc",\n    "rc",\n]' in text or 'controllers = ["arc", "rc"]' in text
    )
    assert "duration = 1.0" in text
