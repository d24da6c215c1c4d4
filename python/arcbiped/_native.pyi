"""Type stubs of the native core ``arcbiped._native`` (Rust, PyO3)."""

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "ArcError",
    "InvalidParameterError",
    "NonFiniteError",
    "NotPositiveDefiniteError",
    "ShapeError",
    "SimulationError",
    "__version__",
    "check_batch",
    "check_vector",
]

__version__: str

class ArcError(Exception):
    """Base class of every error raised by arcbiped."""

class ShapeError(ArcError, ValueError):
    """An array argument has the wrong length or shape."""

class NonFiniteError(ArcError, ValueError):
    """An input holds NaN or an infinite value."""

class InvalidParameterError(ArcError, ValueError):
    """A physical parameter or gain is out of its admissible range."""

class NotPositiveDefiniteError(ArcError, ValueError):
    """A matrix that must be symmetric positive definite is not."""

class SimulationError(ArcError):
    """A simulation failed (raised by single, non-batched runs)."""

def check_vector(name: str, array: ArrayLike, n: int) -> NDArray[np.float64]:
    """Validates a length-``n`` real vector and returns it as a float64 array."""

def check_batch(name: str, array: ArrayLike, n: int) -> NDArray[np.float64]:
    """Validates an ``(N, n)`` batch of real vectors and returns it as float64."""
