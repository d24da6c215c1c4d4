"""The README's Python examples run and print what their comments say."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from urdf_robots import urdf_path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_blocks_run(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert len(blocks) == 3, "README has the usage, URDF and gains-and-masses examples"
    monkeypatch.chdir(tmp_path)  # the last example writes knee.png
    # the URDF example loads UR5 from the working directory (example-robot-data ships it)
    ur5 = urdf_path("ur_description/urdf/ur5_robot.urdf")
    (tmp_path / "ur5_robot.urdf").write_text(ur5.read_text(encoding="utf-8"), encoding="utf-8")
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
    out = capsys.readouterr().out
    assert "q: expected shape (9,), got (3, 3)" in out
    assert "(80.0, 0.0)" in out
    assert "completed 20 steps" in out
    assert " True\n" in out  # the UR5 payload estimate stayed in its bounds
    assert (tmp_path / "knee.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
