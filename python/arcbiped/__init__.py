"""arcbiped: adaptive robust control of a 9-DOF 3-D biped.

The dynamics, controllers and hybrid simulation run in Rust (``arcbiped._native``); this
package re-exports the typed public surface. Every error arcbiped raises derives from
:class:`ArcError`; the ones about an argument's value (shape, finiteness, parameter range,
positive definiteness) are also :class:`ValueError`; a value of the wrong Python type raises
:class:`TypeMismatchError`, also a :class:`TypeError`.
"""

from arcbiped._native import (
    ArcError,
    Biped,
    InvalidParameterError,
    NonFiniteError,
    NotPositiveDefiniteError,
    Robot,
    ShapeError,
    SimulationError,
    TypeMismatchError,
    UrdfError,
    __version__,
    mirror,
)
from arcbiped.certificate import Certificate, CertificateOptions, GainScan, certify, scan_gains
from arcbiped.config import CASES, OUTCOME_KINDS, SimulationSetup, paper_setup
from arcbiped.simulation import (
    Gait,
    Outcome,
    SimulationResult,
    StepRecord,
    run_summaries,
    simulate,
    simulate_many,
)
from arcbiped.tracking import TrackingResult, track, track_many

__all__ = [
    "CASES",
    "OUTCOME_KINDS",
    "ArcError",
    "Biped",
    "Certificate",
    "CertificateOptions",
    "GainScan",
    "Gait",
    "InvalidParameterError",
    "NonFiniteError",
    "NotPositiveDefiniteError",
    "Outcome",
    "Robot",
    "ShapeError",
    "SimulationError",
    "SimulationResult",
    "SimulationSetup",
    "StepRecord",
    "TrackingResult",
    "TypeMismatchError",
    "UrdfError",
    "__version__",
    "certify",
    "mirror",
    "paper_setup",
    "run_summaries",
    "scan_gains",
    "simulate",
    "simulate_many",
    "track",
    "track_many",
]
