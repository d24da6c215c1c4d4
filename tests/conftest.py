"""Shared fixtures. Test-only helpers (``urdf_models``, ``pin_oracle``, ``mujoco_oracle``) sit
beside the tests and are imported by name (pytest puts this folder on ``sys.path``)."""

from __future__ import annotations

import numpy as np
import pytest

#: Cross-checks against Pinocchio / closed forms (docs/conventions.md, tolerance policy).
PIN_RTOL = 1e-10


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator, fresh for each test."""
    return np.random.default_rng(20240611)


def assert_close(
    actual: np.ndarray, expected: np.ndarray, what: str, rtol: float = PIN_RTOL
) -> None:
    """|actual − expected|_max ≤ rtol · max(1, |expected|_max), reporting the measured error."""
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape} vs {expected.shape}"
    err = float(np.max(np.abs(actual - expected), initial=0.0))
    scale = max(1.0, float(np.max(np.abs(expected), initial=0.0)))
    assert err <= rtol * scale, f"{what}: max error {err:.3e} > {rtol:.0e} x {scale:.3e}"
