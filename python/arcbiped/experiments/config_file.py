"""Reading the configuration files the commands write, with errors that name the file.

Two formats exist, and every command reads both:

- a plain setup (``SimulationSetup.to_toml``: ``[robot]``, ``[controller]``, …), written by
  ``walk`` and ``certify``;
- an experiment configuration (``ExperimentConfig.to_toml``: an ``[experiment]`` table and a
  ``[setup]`` table), written by ``fig3``, ``fig4`` and ``compare``.

The step count has one home, ``simulation.steps`` of the setup (an ``[experiment]`` ``steps``
key, written by earlier versions, takes precedence when present). Every failure is a
:class:`ConfigFileError` whose message starts with the file's path and then names the key and
what was expected (``out/fig3/config.toml: controller.gains.phi: expected …``).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from arcbiped._native import ArcError, InvalidParameterError
from arcbiped.config import SimulationSetup

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["ConfigFileError", "in_file", "is_experiment_config", "read_setup", "read_toml"]

#: The ``[experiment]`` keys a command that runs one setup (walk, certify) can honour: the
#: step count, and settings that do not change the run.
SINGLE_RUN_KEYS = frozenset({"steps", "convergence_check", "plant", "rapier_dt"})


class ConfigFileError(InvalidParameterError):
    """A configuration file that cannot be read: missing, not TOML, or an invalid value."""


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The TOML document at ``path``.

    :raises ConfigFileError: the file is missing or unreadable, or not valid TOML (with the
        line and column).
    """
    p = Path(path)
    try:
        with p.open("rb") as f:
            data: dict[str, Any] = tomllib.load(f)
            return data
    except FileNotFoundError:
        raise ConfigFileError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise ConfigFileError(f"{p}: is a directory, expected a TOML file") from None
    except OSError as err:
        raise ConfigFileError(f"{p}: cannot read ({err.strerror})") from None
    except tomllib.TOMLDecodeError as err:
        raise ConfigFileError(f"{p}: not valid TOML ({err})") from None


def is_experiment_config(data: Mapping[str, Any]) -> bool:
    """Whether ``data`` is an experiment configuration (not a plain setup)."""
    return "experiment" in data or "setup" in data


def in_file(path: str | os.PathLike[str], err: ArcError) -> ConfigFileError:
    """``err`` with the file's path in front (once)."""
    text = str(err)
    prefix = f"{Path(path)}: "
    return ConfigFileError(text if text.startswith(prefix) else prefix + text)


def read_setup(path: str | os.PathLike[str], command: str) -> SimulationSetup:
    """The setup of any configuration file, for a command that runs one setup (walk,
    certify): a plain setup as it is, an experiment configuration's ``[setup]`` with its
    step count.

    :raises ConfigFileError: as :func:`read_toml`; an invalid setup value (the key named);
        an ``[experiment]`` setting the command cannot honour (another command's settings,
        such as compare's ``cases``, or the rapier plant).
    """
    data = read_toml(path)
    try:
        if not is_experiment_config(data):
            return SimulationSetup.from_dict(data)  # checked, ranges included
        unknown = set(data) - {"experiment", "setup"}
        if unknown:
            raise InvalidParameterError(
                f"unknown tables {sorted(unknown)}; an experiment configuration has only "
                "[experiment] and [setup]"
            )
        experiment = data.get("experiment", {})
        if not isinstance(experiment, Mapping):
            raise InvalidParameterError("experiment: expected a table")
        foreign = sorted(set(experiment) - SINGLE_RUN_KEYS)
        if foreign:
            raise InvalidParameterError(
                f"[experiment] {', '.join(foreign)}: another command's settings, which do not "
                f"apply to {command} (it runs the [setup] with its steps); remove them or pass "
                "a plain setup file"
            )
        if experiment.get("plant", "biped-dyn") != "biped-dyn":
            raise InvalidParameterError(
                f"experiment.plant: {command} runs arcbiped's hybrid model only, "
                f"got {experiment['plant']!r}"
            )
        setup = SimulationSetup.from_dict(data.get("setup", {}))
        if "steps" in experiment:
            steps = experiment["steps"]
            if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
                raise InvalidParameterError(
                    f"experiment.steps: expected an integer ≥ 1, got {steps!r}"
                )
            setup = setup.with_steps(steps)
        setup.normalized()
        return setup
    except ArcError as err:
        raise in_file(path, err) from None
