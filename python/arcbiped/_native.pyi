"""Type stubs of the native core ``arcbiped._native`` (Rust, PyO3)."""

from collections.abc import Mapping, Sequence
from typing import Any, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "ArcError",
    "Biped",
    "Gait",
    "InvalidParameterError",
    "NonFiniteError",
    "NotPositiveDefiniteError",
    "Robot",
    "ShapeError",
    "SimulationError",
    "TypeMismatchError",
    "UrdfError",
    "__version__",
    "certificate_schema",
    "certify",
    "check_batch",
    "check_vector",
    "controller_cases",
    "mirror",
    "normalize_setup",
    "outcome_kinds",
    "paper_setup",
    "run_summaries",
    "scan_gains",
    "setup_schema",
    "simulate",
    "simulate_batch",
    "simulate_rapier",
    "track",
    "track_batch",
    "tracking_setup",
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

class UrdfError(ArcError, ValueError):
    """A URDF cannot be loaded: not XML, invalid, or using what arcbiped does not support."""

class TypeMismatchError(ArcError, TypeError):
    """A value has the wrong Python type (e.g. a string where an array or a number is expected)."""

class SimulationError(ArcError):
    """A simulation failed (raised by single, non-batched runs)."""

def check_vector(name: str, array: ArrayLike, n: int) -> NDArray[np.float64]:
    """Validates a length-``n`` real vector and returns it as a float64 array."""

def check_batch(name: str, array: ArrayLike, n: int) -> NDArray[np.float64]:
    """Validates an ``(N, n)`` batch of real vectors and returns it as float64."""

_Array = NDArray[np.float64]

@final
class Biped:
    """The paper's 9-DOF fully actuated 3-D biped (Design C), standing on one leg.

    Single-state methods take length-9 vectors; ``*_batch`` methods take (N, 9) arrays.
    """

    def __new__(cls, masses: ArrayLike | None = None, stance: str = "left") -> Biped: ...
    @property
    def ndof(self) -> int:
        """Number of joints (9)."""
    @property
    def beta(self) -> _Array:
        """The true masses β = [m1, m2, mT] (kg), shape (3,)."""
    @property
    def stance(self) -> str:
        """The stance leg, ``"left"`` or ``"right"``."""
    @property
    def joint_names(self) -> list[str]:
        """The joint names in q order."""
    def mass_matrix(self, q: ArrayLike) -> _Array:
        """M(q), shape (9, 9)."""
    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> _Array:
        """C(q, q̇), shape (9, 9), Ṁ − 2C skew-symmetric."""
    def gravity(self, q: ArrayLike) -> _Array:
        """G(q), shape (9,)."""
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> _Array:
        """τ = M q̈ + C q̇ + G, shape (9,)."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> _Array:
        """q̈ = M⁻¹(τ − C q̇ − G), shape (9,)."""
    def slotine_li(self, q: ArrayLike, qd: ArrayLike, qdr: ArrayLike, qddr: ArrayLike) -> _Array:
        """M q̈_r + C q̇_r + G with the true masses, shape (9,)."""
    def regressor(
        self, q: ArrayLike, qd: ArrayLike, qdr: ArrayLike, qddr: ArrayLike
    ) -> tuple[_Array, _Array]:
        """(Y (9, 3), f0 (9,)) with M q̈_r + C q̇_r + G = f0 + Y β."""
    def full_regressor(
        self, q: ArrayLike, qd: ArrayLike, qdr: ArrayLike, qddr: ArrayLike
    ) -> _Array:
        """The regressor in all 90 inertial parameters, shape (9, 90)."""
    def parameters(self) -> _Array:
        """The full parameter vector π, shape (90,)."""
    def kinetic_energy(self, q: ArrayLike, qd: ArrayLike) -> float:
        """½ q̇ᵀ M q̇ (J)."""
    def potential_energy(self, q: ArrayLike) -> float:
        """Potential energy relative to the ground (J)."""
    def swing_foot_position(self, q: ArrayLike) -> _Array:
        """Swing foot position, world frame (m), shape (3,)."""
    def swing_foot_velocity(self, q: ArrayLike, qd: ArrayLike) -> _Array:
        """Swing foot velocity, world frame (m/s), shape (3,)."""
    def to_urdf(self) -> str:
        """A URDF of this robot (joint order = q order)."""
    def mass_matrix_batch(self, qs: ArrayLike) -> _Array:
        """M for each row, shape (N, 9, 9)."""
    def coriolis_matrix_batch(self, qs: ArrayLike, qds: ArrayLike) -> _Array:
        """C for each row, shape (N, 9, 9)."""
    def gravity_batch(self, qs: ArrayLike) -> _Array:
        """G for each row, shape (N, 9)."""
    def inverse_dynamics_batch(self, qs: ArrayLike, qds: ArrayLike, qdds: ArrayLike) -> _Array:
        """τ for each row, shape (N, 9)."""
    def forward_dynamics_batch(self, qs: ArrayLike, qds: ArrayLike, taus: ArrayLike) -> _Array:
        """q̈ for each row, shape (N, 9)."""
    def regressor_batch(
        self, qs: ArrayLike, qds: ArrayLike, qdrs: ArrayLike, qddrs: ArrayLike
    ) -> tuple[_Array, _Array]:
        """(Y, f0) for each row, as ``regressor``: shapes (N, 9, 3) and (N, 9)."""
    def swing_foot_position_batch(self, qs: ArrayLike) -> _Array:
        """Swing foot position for each row, shape (N, 3)."""
    def impact_map(self, q: ArrayLike, qd: ArrayLike) -> tuple[_Array, _Array, _Array]:
        """(q⁺, q̇⁺, impulse): the touchdown impact and relabeling; the state is the other
        stance side's."""
    def impact_details(self, q: ArrayLike, qd: ArrayLike) -> dict[str, Any]:
        """Everything the impact map computes (post-impact state, impulse, extended q̇⁺ (12),
        landing point, kinetic energies, validity data)."""
    def skeleton(self, q: ArrayLike) -> _Array:
        """World positions of the joint points, shape (8, 3) (rows: ``skeleton_names``)."""
    @property
    def skeleton_names(self) -> list[str]:
        """Names of the ``skeleton`` rows."""
    @property
    def skeleton_segments(self) -> list[tuple[int, int]]:
        """Stick-figure segments as pairs of ``skeleton`` row indices."""

_UncertainChoice = (
    tuple[str, str] | tuple[str, str, tuple[float, float, float]] | tuple[str, str, ArrayLike]
)

@final
class Robot:
    """A robot loaded from a URDF: its rigid-body dynamics, frames and Slotine–Li regressor.

    q follows :attr:`joint_names`; a floating base puts [x, y, z, yaw, pitch, roll] first.
    Single-state methods take length-``ndof`` vectors; ``*_batch`` methods take (N, ndof).
    """

    @staticmethod
    def from_urdf(
        path_or_xml: str,
        base: str = "fixed",
        uncertain: Sequence[_UncertainChoice] | None = None,
    ) -> Robot: ...
    def with_uncertain(self, uncertain: Sequence[_UncertainChoice]) -> Robot: ...
    @property
    def name(self) -> str: ...
    @property
    def base(self) -> str: ...
    @property
    def ndof(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def joint_types(self) -> list[str]: ...
    @property
    def joint_limits(self) -> _Array:
        """Shape (n, 4): [lower, upper, effort, velocity] per joint."""
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def nparams(self) -> int: ...
    @property
    def parameter_names(self) -> list[str]: ...
    @property
    def parameters(self) -> _Array:
        """β of the loaded robot, shape (p,)."""
    def mass_matrix(self, q: ArrayLike) -> _Array: ...
    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> _Array: ...
    def gravity(self, q: ArrayLike) -> _Array: ...
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> _Array: ...
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> _Array: ...
    def frame_placement(self, q: ArrayLike, frame: str) -> tuple[_Array, _Array]:
        """(R (3, 3), p (3,)) of the frame in world coordinates."""
    def frame_position(self, q: ArrayLike, frame: str) -> _Array: ...
    def frame_jacobian(self, q: ArrayLike, frame: str) -> _Array:
        """Shape (6, n), rows (ω; ṗ) in world coordinates at the frame origin."""
    def regressor(
        self, q: ArrayLike, qd: ArrayLike, qdr: ArrayLike, qddr: ArrayLike
    ) -> tuple[_Array, _Array]:
        """(Y (n, p), f0 (n,)) with M q̈_r + C q̇_r + G = Y β + f0."""
    def mass_matrix_batch(self, qs: ArrayLike) -> _Array: ...
    def coriolis_matrix_batch(self, qs: ArrayLike, qds: ArrayLike) -> _Array: ...
    def gravity_batch(self, qs: ArrayLike) -> _Array: ...
    def inverse_dynamics_batch(self, qs: ArrayLike, qds: ArrayLike, qdds: ArrayLike) -> _Array: ...
    def forward_dynamics_batch(self, qs: ArrayLike, qds: ArrayLike, taus: ArrayLike) -> _Array: ...
    def regressor_batch(
        self, qs: ArrayLike, qds: ArrayLike, qdrs: ArrayLike, qddrs: ArrayLike
    ) -> tuple[_Array, _Array]:
        """(Y (N, n, p), f0 (N, n))."""

def mirror(q: ArrayLike) -> _Array:
    """D q with D = diag(−1, −1, 1, 1, 1, −1, −1, 1, 1): the left/right mirror map."""

@final
class Gait:
    """The planned reference gait of a setup dict (docs/model.md §3.2)."""

    def __new__(cls, setup: dict[str, Any] | None = None) -> Gait: ...
    def sample(self, t: float) -> tuple[_Array, _Array, _Array]:
        """(q_d, q̇_d, q̈_d) at global time ``t`` (s)."""
    def phase(self, t: float) -> float:
        """The phase s of the active step at time ``t``."""
    @property
    def step_index(self) -> int:
        """The active step index k (1-based)."""
    @property
    def stance(self) -> str:
        """The active step's stance leg."""
    @property
    def period(self) -> float:
        """The step period T_s (s)."""
    @property
    def planned_step_start(self) -> float:
        """τ_k (s)."""
    @property
    def actual_step_start(self) -> float:
        """T_k (s)."""
    @property
    def guard_arm_time(self) -> float:
        """When the touchdown guard arms (s)."""
    def coefficients(self) -> _Array:
        """The active step's Bezier coefficients, shape (M + 1, 9)."""
    def on_impact(self, t: float, beta_hat: ArrayLike) -> dict[str, Any]:
        """Replans at an impact at ``t`` with the estimate ``beta_hat``; advances the step."""
    def swing_foot_reference(self, s: float) -> tuple[_Array, _Array]:
        """Planned swing-foot position and velocity at phase ``s``."""

def paper_setup(case: str = "arc") -> dict[str, Any]:
    """Rust's ``Setup::paper(case)`` as the full explicit setup dict."""

def normalize_setup(setup: dict[str, Any], validate: bool = True) -> dict[str, Any]:
    """Reads a setup dict strictly and returns the full explicit dict."""

def setup_schema() -> dict[str, Any]:
    """The JSON schema of a setup dict, generated from the Rust types."""

def controller_cases() -> list[str]:
    """The controller case names, in the paper's order."""

def outcome_kinds() -> list[str]:
    """The outcome kinds of a run: ``"completed"`` and every failure kind."""

def run_summaries(setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Runs many simulations in parallel and returns one metrics dict per run."""

def simulate(setup: dict[str, Any]) -> dict[str, Any]:
    """Runs one hybrid walking simulation (GIL released); returns the result dict."""

def simulate_rapier(setup: dict[str, Any], dt: float = 1e-5) -> dict[str, Any]:
    """Runs the setup on the rapier plant (Tier B) and returns the ``simulate`` dict + ``plant``."""

def simulate_batch(setups: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Runs several simulations in parallel; returns the result dicts in order."""

def tracking_setup(setup: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """A tracking setup with every default filled in (validated)."""

def track(robot: Robot, setup: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Runs one tracking experiment of a fixed-base robot (GIL released); the result dict."""

def track_batch(robot: Robot, setups: list[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Runs several tracking setups of one robot in parallel; the result dicts in order."""

def certificate_schema() -> dict[str, Any]:
    """The definitions of the certificate's report types (JSON schema), by Rust type name."""

def certify(setup: dict[str, Any], options: dict[str, Any] | None = None) -> dict[str, Any]:
    """Simulates a setup (GIL released) and computes its Theorem 1 certificate (nested dict,
    as ``arcbiped.certificate.Certificate.to_dict``, with the Rust Markdown and JSON)."""

def scan_gains(
    setup: dict[str, Any],
    omegas: list[float],
    k_xis: list[float],
    options: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Simulates a setup and scans ω_c × k_ξ on its impacts: best (C6) margins per point."""
