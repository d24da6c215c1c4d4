"""The command line's error contract (python/arcbiped/cli.py): every subcommand reports bad
input in one line naming the file, the key and what was expected, exits 2 and creates nothing;
a failure after the run started says which complete files it left; ``--version`` works."""

from __future__ import annotations

import argparse
import errno
import subprocess
import sys
from pathlib import Path

import pytest

import arcbiped
from arcbiped.cli import build_parser, main
from urdf_robots import urdf_path

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "examples" / "sweeps" / "tiny.toml"

#: Every subcommand that reads a setup through --config.
CONFIG_COMMANDS = ("fig3", "fig4", "compare", "walk", "certify", "rates")
#: (file content, what the one line must name besides the file).
BAD_FILES = {
    "malformed": ("[controller\ncase = 'arc'\n", ["not valid TOML", "line 1"]),
    "wrong type": (
        "[controller.gains]\nphi = 'x'\n",
        ["controller.gains.phi", "expected a number"],
    ),
    "bad value": ("[controller.gains]\nphi = -1.0\n", ["controller.gains.phi", "> 0", "-1"]),
    "zero steps": (
        "[simulation]\nsteps = 0\n",
        ["simulation.steps", "an integer in [1, 10000]", "0"],
    ),
    "unknown key": ("[controller.gains]\nphy = 1.0\n", ["phy"]),
    "experiment steps": ("[experiment]\nsteps = 0\n", ["experiment.steps", "≥ 1"]),
}


def _one_line(capsys: pytest.CaptureFixture[str], command: str) -> str:
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"arcbiped {command}: error: "), lines[0]
    assert "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("kind", list(BAD_FILES))
@pytest.mark.parametrize("command", CONFIG_COMMANDS)
def test_a_bad_config_file_is_one_line_exit_2_and_creates_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str, kind: str
) -> None:
    text, names = BAD_FILES[kind]
    cfg = tmp_path / "in.toml"
    cfg.write_text(text)
    out = tmp_path / "out"
    assert main([command, "--out", str(out), "--config", str(cfg)]) == 2
    line = _one_line(capsys, command)
    assert str(cfg) in line
    for name in names:
        assert name in line, line
    assert not out.exists()


@pytest.mark.parametrize("command", CONFIG_COMMANDS)
def test_a_missing_config_file_and_an_out_that_is_a_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    missing = tmp_path / "nope.toml"
    assert main([command, "--out", str(tmp_path / "o"), "--config", str(missing)]) == 2
    assert f"{missing}: no such file" in _one_line(capsys, command)
    assert main([command, "--out", str(tmp_path / "o"), "--config", str(tmp_path)]) == 2
    assert "is a directory" in _one_line(capsys, command)
    a_file = tmp_path / "file"
    a_file.write_text("")
    assert main([command, "--out", str(a_file)]) == 2
    assert f"--out {a_file}: exists and is not a directory" in _one_line(capsys, command)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["fig3", "--steps", "0"], "--steps"),
        (["fig4", "--steps", "-2"], "--steps"),
        (["compare", "--steps", "two"], "--steps"),
        (["walk", "--steps", "0"], "--steps"),
        (["certify", "--steps", "0"], "--steps"),
        (["rates", "--steps", "0"], "--steps"),
        (["fig3", "--rate", "-1"], "--rate"),
        (["fig3", "--rapier-dt", "0"], "--rapier-dt"),
        (["sweep", str(TINY), "--chunk-size", "0"], "--chunk-size"),
        (["results", "--long-steps", "0"], "--long-steps"),
    ],
)
def test_a_bad_option_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], option: str
) -> None:
    out = tmp_path / "o"
    work = ["--work", str(out)] if argv[0] == "results" else ["--out", str(out)]
    with pytest.raises(SystemExit) as info:
        main([*argv, *work])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert f"argument {option}" in err
    assert "expected" in err
    assert not out.exists()


def test_experiment_settings_are_checked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cases = {
        "fig3": ("[experiment]\nplant = 'mujoco'\n", "experiment.plant"),
        "compare": ("[experiment]\ncases = ['pd']\n", "experiment.cases"),
        "fig4": ("[experiment]\nvariants = [['a', -1.0, 0.2]]\n", "experiment.variants"),
    }
    for command, (text, key) in cases.items():
        cfg = tmp_path / f"{command}.toml"
        cfg.write_text(text)
        assert main([command, "--out", str(tmp_path / command), "--config", str(cfg)]) == 2
        assert key in _one_line(capsys, command)
        assert not (tmp_path / command).exists()


def test_sweep_spec_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[sweep\n")
    for spec, words in ((bad, "not valid TOML"), (tmp_path / "nope.toml", "cannot read")):
        assert main(["sweep", str(spec), "--out", str(tmp_path / "s"), "--no-progress"]) == 2
        line = _one_line(capsys, "sweep")
        assert spec.name in line, line
        assert words in line, line
    assert not (tmp_path / "s").exists()


def test_a_failure_after_the_run_started_names_the_complete_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from arcbiped.experiments import walk

    def full_disk(*_args: object, **_kwargs: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(walk, "world_skeletons", full_disk)  # after joints.png, before the rest
    out = tmp_path / "walk"
    assert main(["walk", "--steps", "1", "--out", str(out)]) == 1
    line = _one_line(capsys, "walk")
    assert "No space left on device" in line
    assert f"written to {out} are complete" in line
    for name in ("config.toml", "result.npz", "joints.png", "joints.pdf"):
        assert name in line
        assert (out / name).stat().st_size > 0
    assert not (out / "metrics.json").exists()
    assert not list(out.glob(".*"))  # no temporary left


def test_version_flag_and_subcommand() -> None:
    for argv in (["--version"], ["version"]):
        out = subprocess.run(
            [sys.executable, "-m", "arcbiped", *argv],
            check=True,
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert out.stdout.strip() == f"arcbiped {arcbiped.__version__}"


def test_results_help_shows_the_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["results", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for default in ("default: docs/results.md", "default: out/results", "default: 50"):
        assert default in text


def test_the_readme_lists_every_command() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name in sub.choices:
        if name != "version":
            assert f"\narcbiped {name} " in readme, name
    assert "arcbiped --version" in readme


def test_track_bad_input_is_one_line_exit_2_and_creates_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ur5 = str(urdf_path("ur_description/urdf/ur5_robot.urdf"))
    cfg = tmp_path / "c.toml"
    cfg.write_text("[gains]\nphi = -1\n")
    cases = [
        (["--urdf", str(tmp_path / "nope.urdf")], "nope.urdf"),
        (["--urdf", ur5, "--config", str(cfg)], f"{cfg}: gains.phi: expected a positive"),
        (["--urdf", ur5, "--config", str(TINY)], f"{TINY}: sweep: unknown field"),
        (["--urdf", ur5, "--controllers", "arc,pd"], "controllers: expected"),
    ]
    for argv, words in cases:
        out = tmp_path / "o"
        assert main(["track", *argv, "--out", str(out)]) == 2
        assert words in _one_line(capsys, "track")
        assert not out.exists()


def test_track_reads_the_config_it_wrote(tmp_path: Path) -> None:
    ur5 = str(urdf_path("ur_description/urdf/ur5_robot.urdf"))
    cfg = tmp_path / "c.toml"
    cfg.write_text('controllers = ["arc"]\nduration = 0.1\n')
    first, second = tmp_path / "a", tmp_path / "b"
    assert main(["track", "--urdf", ur5, "--out", str(first), "--config", str(cfg)]) == 0
    written = first / "config.toml"
    assert main(["track", "--urdf", ur5, "--out", str(second), "--config", str(written)]) == 0
    assert (second / "config.toml").read_text() == written.read_text()
    assert (second / "metrics.json").read_text() == (first / "metrics.json").read_text()
