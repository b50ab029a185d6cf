"""The contracts of a walking-robot model: :class:`Robot` and :class:`GeneralizedAcrobot`.

Every layer above sees a robot only through these protocols: the simulation,
observers, analysis and report a :class:`Robot` (the full biped), the
linearization, references and Chapter 5 controllers a
:class:`GeneralizedAcrobot` (the robot with its extra joints on their
constraints, section 3.2).  Shapes: ``q``, ``qd`` (n,), ``tau`` (n_inputs,).
Methods that take ``sin``/``cos`` run on floats and on Taylor jets
(:class:`~walkctl.numerics.jets.Jet`) alike.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

from ..numerics import Array, Description
from ..numerics.jets import Real, RealT, Trig

if TYPE_CHECKING:
    from ..numerics.kernel_types import RobotKernel

__all__ = ["Array", "Real", "RealT", "Trig", "Robot", "KernelRobot", "GeneralizedAcrobot", "capabilities", "over_samples"]


@runtime_checkable
class Robot(Protocol):
    """A planar biped: swing-phase model (2.7), impact map (2.30)-(2.36) with relabeling, kinematics.

    Attributes
    ----------
    n_dof, n_inputs : int
        Joints and actuators.
    joint_names : tuple of str
        Name of each coordinate (q1 the stance-foot pivot, q2 the hip).
    actuated : tuple of int
        The coordinate each actuator drives.
    point_names : tuple of str
        The points of :meth:`joint_positions`.
    segment_lines : tuple of (int, int)
        Each segment as (proximal, distal) indices into ``point_names``.
    gravity, slope, friction, total_mass, leg_length : float
        [m/s^2], [rad], [1], [kg], stance foot to hip with straight legs [m].
    """

    n_dof: int
    n_inputs: int
    joint_names: tuple[str, ...]
    actuated: tuple[int, ...]
    point_names: tuple[str, ...]
    gravity: float
    slope: float
    friction: float
    total_mass: float
    leg_length: float

    @property
    def segment_lines(self) -> tuple[tuple[int, int], ...]: ...
    @property
    def symmetric_legs(self) -> bool: ...
    def mass_matrix(self, q: Array) -> Array: ...
    def coriolis_matrix(self, q: Array, qd: Array) -> Array: ...
    def gravity_vector(self, q: Array) -> Array: ...
    def bias(self, q: Array, qd: Array) -> Array: ...
    def dynamics_terms(self, q: Array, qd: Array) -> tuple[float, ...]: ...
    def input_matrix(self) -> Array: ...
    def acceleration(self, q: Array, qd: Array, tau: Array) -> Array: ...
    def energy(self, q: Array, qd: Array) -> float: ...
    def joint_positions(self, q: Array) -> Array: ...
    def center_of_mass(self, q: Array) -> Array: ...
    def swing_foot_position(self, q: Array) -> Array: ...
    def swing_foot_height(self, q: Array) -> float: ...
    def swing_foot_forward(self, q: Array) -> float: ...
    def swing_foot_height_gradient(self, q: Array) -> Array: ...
    def hip_height(self, q: Array) -> float: ...
    def hip_jacobian(self, q: Array) -> Array: ...
    def relabel(self, q: Array, qd: Array) -> tuple[Array, Array]: ...
    def impact(self, q: Array, qd: Array) -> tuple[Array, Array]: ...
    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]: ...
    def impact_velocity_matrix(self, q: Array) -> Array: ...
    def stance_reaction(self, q: Array, qd: Array, qdd: Array) -> Array: ...
    def embedded_terms(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, *constraint_values: RealT,
                       sin: Trig = ..., cos: Trig = ...) -> tuple[RealT, ...]: ...
    def describe(self) -> Description: ...


class KernelRobot(Robot, Protocol):
    """A :class:`Robot` with the compiled engine's kernel (optional for a robot: without one a walk runs on the
    scipy engine)."""

    def kernel(self) -> RobotKernel: ...


@runtime_checkable
class GeneralizedAcrobot(Protocol):
    """A two-link underactuated model in qbar = (q1, q2) (section 3.2), the Acrobot of (3.29)-(3.35).

    ``robot`` is the full biped; ``constrained_joints`` name its joints that
    follow ``constraints`` (none for a two-joint biped).
    """

    n_dof: int
    n_inputs: int
    robot: Robot
    constrained_joints: tuple[str, ...]
    constraint_poles: tuple[float, float]
    singularity_scale: float
    step_length: float
    full_postures: tuple[Array, Array]

    @property
    def leg_length(self) -> float: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def gravity(self) -> float: ...
    @property
    def slope(self) -> float: ...
    @property
    def symmetric_legs(self) -> bool: ...
    def gamma(self, q2: float) -> float: ...
    def xi_alpha_beta_terms(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, sin: Trig = ...,
                            cos: Trig = ...) -> tuple[RealT, ...]: ...
    def reduced_acceleration(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, u: RealT, sin: Trig = ...,
                             cos: Trig = ...) -> tuple[RealT, RealT]: ...
    def mu_factor_terms(self, q1: RealT, q2: RealT, sin: Trig = ..., cos: Trig = ...) -> tuple[RealT, RealT, RealT]: ...
    def phi_terms(self, q1: float, q2: float) -> tuple[float, float, float, float]: ...
    def constraint_values(self, q2: RealT) -> tuple[RealT, ...]: ...
    def symmetric_posture(self, step_length: float) -> tuple[Array, Array]: ...
    def lift(self, q: Array) -> Array: ...
    def lift_state(self, x: Array) -> Array: ...
    def constraint_error(self, q: Array, qd: Array) -> Array: ...
    def joint_positions(self, q: Array) -> Array: ...
    def swing_foot_height(self, q: Array) -> float: ...
    def swing_foot_forward(self, q: Array) -> float: ...
    def hip_height(self, q: Array) -> float: ...
    def point_height(self, q: Array, name: str) -> float: ...
    def swing_foot_height_gradient(self, q: Array) -> Array: ...
    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]: ...
    def impact_velocity_matrix(self, q: Array) -> Array: ...
    def describe(self) -> Description: ...


def over_samples(robot: Robot | GeneralizedAcrobot, method: str, *samples: Array) -> Array:
    """``robot.<method>`` of every sample, stacked: shape (N, ...) for ``samples`` of shape (N, ...) each.

    A robot with ``<method>_batch`` (:class:`~walkctl.robots.planar_biped.PlanarBiped`: its generated model
    evaluated on arrays) does it in one call; any other robot is called sample by sample.
    """
    import numpy as np

    batch = getattr(robot, f"{method}_batch", None)
    if callable(batch):
        return np.asarray(batch(*samples))
    one = getattr(robot, method)
    rows = [np.asarray(one(*row), dtype=float) for row in zip(*samples)]
    return np.array(rows) if rows else np.zeros((0,))


def capabilities(robot: Robot) -> frozenset[str]:
    """The capabilities of ``robot`` that plugins may require (:data:`walkctl.registry.CAPABILITIES`)."""
    act = set(robot.actuated)
    caps = set()
    if 1 in act:
        caps.add("hip_actuated")
    if all(j in act for j in range(2, robot.n_dof)):
        caps.add("constraints_actuated")
    if robot.n_dof == 2:
        caps.add("two_joints")
    return frozenset(caps)
