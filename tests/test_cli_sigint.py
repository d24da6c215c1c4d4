"""Ctrl-C on every long subcommand: SIGINT after the run started ends the process with exit
code 130 and one line on stderr, keeps the complete files and does not finish the run.

A native run stops at an interrupt only with the native core's interrupt polling (issue 15,
branch ``robust``: a native call made from the main thread polls the signal handlers and
cancels its runs; the CLI makes every native call there, experiments/runner.py). Before that
merge a run in flight ignores SIGINT until it ends, and the experiment tests below trip the
hang guard (their runs are hours long). The sweep test uses a fake batch (tests/sweep_fakes.py)
and passes either way; it also shows the resume line and the resume. The time from SIGINT to
exit is printed (``pytest -rP`` shows it; reported, not asserted).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from urdf_robots import urdf_path

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "examples" / "sweeps" / "tiny.toml"
#: Hang guard (s) for starting and for exiting; far above the expected ~1 s.
GUARD = 120.0
#: Steps of the interrupted runs: minutes of work, so a run that is not cancelled trips the
#: guard (a run in flight that ignored the interrupt would otherwise finish and exit).
LONG = "1000"


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "tests"), *sys.path])}


def _interrupt(
    argv: list[str], started: Callable[[str], bool], tmp_path: Path, script: str | None = None
) -> tuple[int, str, float]:
    """Runs the CLI, sends SIGINT once ``started(stdout so far)``, returns (rc, stderr,
    seconds from SIGINT to exit)."""
    stdout, stderr = tmp_path / "stdout", tmp_path / "stderr"
    cmd = [sys.executable, "-m", "arcbiped", *argv] if script is None else [
        sys.executable, "-c", script, *argv
    ]  # fmt: skip
    with stdout.open("w") as out, stderr.open("w") as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, env=_env())
        try:
            deadline = time.monotonic() + GUARD
            while not started(stdout.read_text()):
                assert proc.poll() is None, stderr.read_text()
                assert time.monotonic() < deadline, "the run did not start"
                time.sleep(0.05)
            time.sleep(1.0)  # native work in flight
            assert proc.poll() is None, "the run ended before the interrupt"
            sent = time.monotonic()
            proc.send_signal(signal.SIGINT)
            rc = proc.wait(timeout=GUARD)
            elapsed = time.monotonic() - sent
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    return rc, stderr.read_text(), elapsed


def _assert_one_interrupt_line(stderr: str, command: str) -> str:
    lines = [line for line in stderr.replace("\r", "\n").splitlines() if line.strip()]
    assert len(lines) == 1, stderr
    assert lines[0].startswith(f"arcbiped {command}: interrupted"), lines[0]
    return lines[0]


def _no_temporaries(folder: Path) -> None:
    assert not [p for p in folder.rglob(".*") if p.is_file()]


@pytest.mark.parametrize(
    ("command", "extra", "banner"),
    [
        ("fig3", ["--steps", LONG], f"arcbiped fig3: {LONG} steps"),
        ("fig4", ["--steps", LONG], f"arcbiped fig4: {LONG} steps"),
        ("compare", ["--steps", LONG], f"arcbiped compare: {LONG} steps"),
        ("walk", ["--steps", LONG], "running walk"),
        ("certify", ["--steps", LONG], "certifying"),
        ("rates", ["--steps", LONG], f"arcbiped rates: {LONG} steps"),
    ],
)
def test_ctrl_c_stops_an_experiment(
    tmp_path: Path,
    command: str,
    extra: list[str],
    banner: str,
) -> None:
    out = tmp_path / "out"
    argv = [command, "--out", str(out), *extra]
    rc, stderr, elapsed = _interrupt(argv, lambda text: banner in text, tmp_path)
    print(f"time from SIGINT to exit: {elapsed:.2f} s")
    assert rc == 130, stderr
    line = _assert_one_interrupt_line(stderr, command)
    assert "Traceback" not in stderr
    assert not (out / "metrics.json").exists(), "the run finished: nothing was interrupted"
    if out.exists():
        _no_temporaries(out)
        assert str(out) in line


def test_ctrl_c_stops_track(tmp_path: Path) -> None:
    cfg = tmp_path / "long.toml"
    cfg.write_text("duration = 100000.0\nrecord_period = 1.0\n")
    ur5 = str(urdf_path("ur_description/urdf/ur5_robot.urdf"))
    out = tmp_path / "out"
    argv = ["track", "--urdf", ur5, "--out", str(out), "--config", str(cfg)]
    rc, stderr, elapsed = _interrupt(argv, lambda text: "arcbiped track:" in text, tmp_path)
    print(f"time from SIGINT to exit: {elapsed:.2f} s")
    assert rc == 130, stderr
    _assert_one_interrupt_line(stderr, "track")
    assert "Traceback" not in stderr
    assert not out.exists()


def test_ctrl_c_stops_results(tmp_path: Path) -> None:
    work = tmp_path / "work"
    argv = ["results", "--out", str(tmp_path / "results.md"), "--work", str(work)]
    rc, stderr, elapsed = _interrupt(argv, lambda _: (work / "fig3").is_dir(), tmp_path)
    print(f"time from SIGINT to exit: {elapsed:.2f} s")
    assert rc == 130, stderr
    _assert_one_interrupt_line(stderr, "results")
    assert not (tmp_path / "results.md").exists()
    _no_temporaries(work)


SLOW_SWEEP = (
    "import sys, time, sweep_fakes, arcbiped\n"
    "sweep_fakes.install_globally()\n"
    "fast = arcbiped.run_summaries\n"
    "def slow(setups):\n"
    "    time.sleep(0.5)\n"
    "    return fast(setups)\n"
    "arcbiped.run_summaries = slow\n"
    "from arcbiped.cli import main\n"
    "sys.exit(main(sys.argv[1:]))\n"
)


def test_ctrl_c_on_a_sweep_counts_the_runs_on_disk_and_the_same_command_resumes(
    tmp_path: Path,
) -> None:
    out = tmp_path / "sweep"
    argv = ["sweep", str(TINY), "--out", str(out), "--chunk-size", "2", "--no-progress"]

    def started(_: str) -> bool:
        return bool(list((out / "chunks").glob("runs-*.parquet")))

    rc, stderr, elapsed = _interrupt(argv, started, tmp_path, script=SLOW_SWEEP)
    print(f"time from SIGINT to exit: {elapsed:.2f} s")
    assert rc == 130, stderr
    line = _assert_one_interrupt_line(stderr, "sweep")
    on_disk = 2 * len(list((out / "chunks").glob("runs-*.parquet")))
    assert 2 <= on_disk < 12
    assert f"{on_disk} of 12 runs are on disk in {out}; the same command resumes" in line
    _no_temporaries(out)
    again = subprocess.run(
        [sys.executable, "-c", SLOW_SWEEP, *argv],
        capture_output=True,
        text=True,
        env=_env(),
        timeout=GUARD,
        check=True,
    )
    assert f"12 runs ({on_disk} already on disk, {12 - on_disk} run now)" in again.stdout


#: fig3 whose figure step receives Ctrl-C inside a weak-reference callback (as when a figure is
#: being collected): Python's handler raises ``KeyboardInterrupt`` there, CPython ignores it
#: ("Exception ignored in ... KeyboardInterrupt"), and the step then works on for 60 s.
LOST_INTERRUPT = (
    "import signal, sys, time, weakref\n"
    "import arcbiped.experiments.fig3 as fig3\n"
    "write = fig3.write_run_figures\n"
    "class Collected: pass\n"
    "def callback(_):\n"
    "    signal.raise_signal(signal.SIGINT)  # the handler runs inside this callback\n"
    "def figures(*args, **kwargs):\n"
    "    ref = weakref.ref(Collected(), callback)  # the referent dies at once: callback runs\n"
    "    time.sleep(60)\n"
    "    return write(*args, **kwargs)\n"
    "fig3.write_run_figures = figures\n"
    "from arcbiped.cli import main\n"
    "sys.exit(main(sys.argv[1:]))\n"
)


def test_an_interrupt_lost_in_a_finalizer_still_stops_the_command(tmp_path: Path) -> None:
    out = tmp_path / "fig3"
    start = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-c", LOST_INTERRUPT, "fig3", "--out", str(out)],
        capture_output=True,
        text=True,
        env=_env(),
        timeout=GUARD,
        check=False,
    )
    elapsed = time.monotonic() - start
    print(f"fig3 with a lost interrupt exited after {elapsed:.2f} s")
    assert done.returncode == 130, done.stderr
    _assert_one_interrupt_line(done.stderr, "fig3")
    assert "Exception ignored" not in done.stderr
    assert elapsed < 60.0, "the interrupt was not delivered again: the figure step slept on"
    assert not (out / "metrics.json").exists()
