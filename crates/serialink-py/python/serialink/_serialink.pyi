"""Type stubs of the extension module (see the docstrings of the compiled module)."""

from os import PathLike
from typing import Dict, Iterator, Literal, Optional, Sequence, Tuple, TypedDict, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
Convention = Literal["standard", "modified"]

class ModelError(ValueError):
    """A robot file, URDF or built-in name that could not be read, parsed or validated."""

def builtin_names() -> list[str]:
    """The names Robot.load accepts without a file."""

def set_num_threads(n: Optional[int]) -> None:
    """Sets the number of threads batch calls run on: 1 <= n <= 4096, or None for one per core (or
    RAYON_NUM_THREADS). Calls already running finish on the threads they started with; a forked
    child starts a pool of the same size. TypeError for a bool or a non-integer."""

def num_threads() -> int:
    """The number of threads a batch call runs on now."""

def _pool_entries() -> int:
    """The number of calls handed to a thread pool in this process so far (tests)."""

class IkResult:
    """What Robot.ik returns; unpacks as (q, converged, error)."""

    @property
    def q(self) -> F64: ...
    @property
    def converged(self) -> Union[bool, npt.NDArray[np.bool_]]: ...
    @property
    def error(self) -> Union[float, F64]: ...
    @property
    def preset(self) -> str: ...
    @property
    def tolerance(self) -> Dict[str, float]:
        """{"error_norm": t} or {"position": m, "orientation": rad}: the rule converged reports."""
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> Union[F64, bool, float, npt.NDArray[np.bool_]]: ...
    def __iter__(self) -> Iterator[Union[F64, bool, float, npt.NDArray[np.bool_]]]: ...

def _time_batch_rnea(
    robot: Robot,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    rigid: bool = False,
    repeats: int = 5,
    fresh: bool = False,
) -> list[float]:
    """Seconds of each of `repeats` calls of the Rust batch kernel on (N, n) arrays (bench.py);
    `fresh`: a new output buffer per call, allocated and dropped inside the timing."""

class InverseDerivatives(TypedDict):
    tau: F64
    dtau_dq: F64
    dtau_dqd: F64
    coulomb_kink: npt.NDArray[np.bool_]

class ForwardDerivatives(TypedDict):
    qdd: F64
    dqdd_dq: F64
    dqdd_dqd: F64
    dqdd_dtau: F64
    coulomb_kink: npt.NDArray[np.bool_]

class Trajectory(TypedDict):
    t: F64
    q: F64
    qd: F64
    qdd: F64
    tau: F64
    kinetic: F64
    potential: F64
    dissipated: F64
    actuator_work: F64

class Robot:
    """A serial robot arm (DH table, inertias, drives, gravity, base, tool); immutable.

    Array methods take (n,) for one state or (N, n) for N states and return arrays of
    matching leading shape; SI units (m, rad, s, kg, N, N*m).
    """

    @staticmethod
    def load(
        robot: Union[str, PathLike[str]],
        *,
        tip: Optional[str] = None,
        root: Optional[str] = None,
        convention: Optional[Convention] = None,
    ) -> Robot:
        """A built-in name or a .toml/.json/.urdf robot file (tip/root/convention: URDF only)."""
    @staticmethod
    def from_toml(text: str) -> Robot:
        """A robot from TOML robot-file text."""
    @staticmethod
    def from_json(text: str) -> Robot:
        """A robot from JSON robot-file text."""
    @staticmethod
    def from_urdf_string(
        text: str,
        *,
        tip: Optional[str] = None,
        root: Optional[str] = None,
        convention: Optional[Convention] = None,
    ) -> Robot:
        """A robot from URDF text: the chain root -> tip as an exact DH table."""
    def to_toml(self) -> str:
        """The robot as TOML robot-file text."""
    def to_json(self) -> str:
        """The robot as JSON robot-file text."""
    def to_urdf(self) -> str:
        """The robot as URDF text."""
    def __reduce__(self) -> Tuple[object, Tuple[str]]: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @property
    def name(self) -> str:
        """The robot's name."""
    @property
    def dof(self) -> int:
        """The number of joints n."""
    @property
    def convention(self) -> Convention:
        """The DH convention."""
    @property
    def joint_names(self) -> list[str]:
        """The joint names, base to tip."""
    @property
    def gravity(self) -> F64:
        """Gravitational acceleration in the base frame, m/s^2, shape (3,)."""
    @property
    def qlim(self) -> F64:
        """Joint limits [min, max] per joint, shape (n, 2); -inf/inf where none."""
    # `out`: a float64 C-contiguous writeable array of the result's shape, sharing no memory
    # with an input, filled in place and returned; anything else raises ValueError.
    def fk(self, q: ArrayLike, *, out: Optional[F64] = None) -> F64:
        """End-effector pose (4, 4) or (N, 4, 4) in the base frame (into `out` if given)."""
    def jacobian(self, q: ArrayLike, *, out: Optional[F64] = None) -> F64:
        """Geometric Jacobian (6, n) or (N, 6, n), rows vx vy vz wx wy wz, base frame (into `out` if given)."""
    def rnea(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, rigid: bool = False, out: Optional[F64] = None
    ) -> F64:
        """Joint torques (n,) or (N, n) by recursive Newton-Euler (into `out` if given)."""
    def gravity_torques(self, q: ArrayLike, *, out: Optional[F64] = None) -> F64:
        """Gravity torques g(q), rotor masses included (into `out` if given)."""
    def bias(self, q: ArrayLike, qd: ArrayLike, *, rigid: bool = False, out: Optional[F64] = None) -> F64:
        """Bias torques tau(q, qd, 0) = C(q, qd) qd + g(q) (+ friction unless rigid) (into `out` if given)."""
    def mass_matrix(self, q: ArrayLike, *, rigid: bool = False, out: Optional[F64] = None) -> F64:
        """Joint-space inertia matrix (n, n) or (N, n, n) (into `out` if given)."""
    def forward_dynamics(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, rigid: bool = False, out: Optional[F64] = None
    ) -> F64:
        """Joint accelerations (n,) or (N, n) with rnea(q, qd, qdd) = tau (into `out` if given)."""
    def derivatives(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, rigid: bool = False) -> InverseDerivatives:
        """Analytic d tau/dq and d tau/dqd at (q, qd, qdd)."""
    def forward_dynamics_derivatives(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, rigid: bool = False
    ) -> ForwardDerivatives:
        """Analytic d qdd/dq, d qdd/dqd, d qdd/dtau at (q, qd, tau)."""
    def ik(
        self,
        targets: ArrayLike,
        q0: Optional[ArrayLike] = None,
        *,
        preset: Literal["precise", "fast", "seed"] = "precise",
    ) -> IkResult:
        """Inverse kinematics of poses (4, 4) or (N, 4, 4): an IkResult, (q, converged, error)."""
    def simulate(
        self,
        q0: ArrayLike,
        qd0: Optional[ArrayLike] = None,
        *,
        duration: float,
        dt: float = 1e-3,
        integrator: Literal["rk4", "dopri5", "semi_implicit_euler", "euler"] = "rk4",
        record_every: int = 1,
        tau: Optional[ArrayLike] = None,
        rigid: bool = False,
        stick_slip: bool = True,
    ) -> Trajectory:
        """Simulates from (q0, qd0) under a constant torque; a dict of recorded arrays."""
