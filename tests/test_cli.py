"""The command line is installed and its ``version`` subcommand works."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

import arcbiped
from arcbiped.cli import main


def test_version_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["version"]) == 0
    assert capsys.readouterr().out == f"arcbiped {arcbiped.__version__}\n"


def test_missing_subcommand_is_a_usage_error() -> None:
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2


def test_console_script_and_module_entry_points() -> None:
    script = shutil.which("arcbiped")
    assert script is not None, "the arcbiped console script is not on PATH"
    for cmd in ([script, "version"], [sys.executable, "-m", "arcbiped", "version"]):
        out = subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=60)
        assert out.stdout.strip() == f"arcbiped {arcbiped.__version__}"
