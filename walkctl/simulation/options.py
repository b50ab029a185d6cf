"""What a walk is asked to do, on either engine: :class:`SimulationOptions` and :class:`PushEvent`.

Below the driver (:mod:`.driver`) and both engines (:mod:`.engines`), which all read them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..robots.base import Array, Robot

#: the message of a step that exceeded ``SimulationOptions.max_evaluations``
TOO_STIFF = ("more than {limit:,} right-hand-side evaluations in this step: the closed loop has become too stiff to "
             "integrate (simulation.max_evaluations)")


@dataclass(frozen=True)
class SimulationOptions:
    """Integrator and fall-detection settings of :func:`.driver.simulate_walk`.

    ``max_step_duration`` [s] ends a step without impact as ``no_impact``;
    ``min_hip_height`` and ``min_step_forward`` are in metres; a joint rate
    reaching ``max_joint_rate`` [rad/s] ends the walk as ``diverged``.  ``engine``:
    ``compiled`` runs :mod:`.kernels` (an error if a plugin has no kernel),
    ``scipy`` runs solve_ivp, ``auto`` the compiled engine when it can and when it pays: while the engine is
    not compiled in this environment, a walk whose ``planned_steps`` would take less time on the scipy engine
    than compiling runs on the scipy engine (:func:`.driver.auto_engine`).
    A step that takes more than ``max_evaluations`` right-hand sides ends the
    walk as ``integration_failed`` (:data:`TOO_STIFF`).
    """

    steps: int
    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float = 1e-10
    max_step_duration: float = 2.0
    min_hip_height: float = 0.5
    min_step_forward: float = 0.02
    sample_time: float = 0.001
    #: a joint rate [rad/s] that no walk reaches: the closed loop diverges (:class:`~.guards.RateBound`)
    max_joint_rate: float = 1000.0
    engine: str = "auto"
    #: right-hand-side evaluations allowed in one step before the walk ends as too stiff
    max_evaluations: int = 1_000_000
    #: the controller's clock stops here [s] (``hold_after`` T with ``simulation.reference_end: hold``)
    controller_clock_end: float = math.inf
    #: controller time [s] from which the control law itself is undefined (a design dividing by the reference's
    #: mu_bar2 on a continuation where it vanishes): a step reaching it ends as ``controller_singular``
    controller_horizon: float = math.inf
    #: the steps the caller will walk with this closed loop in all, of which this walk is part (``engine: auto``
    #: compiles the engine when they would take longer on the scipy engine); 0: this walk's ``steps``;
    #: ``math.inf``: a study of many walks (a sweep, a bisection), which compiles whenever it can
    planned_steps: float = 0.0

    @property
    def step_limit(self) -> float:
        """The controller time [s] at which a step without impact ends."""
        return min(self.max_step_duration, self.controller_horizon)

    def limit_status(self) -> str:
        """The status of a step that reaches :attr:`step_limit`."""
        return "controller_singular" if self.controller_horizon < self.max_step_duration else "no_impact"


@dataclass(frozen=True)
class PushEvent:
    r"""An impulse ``impulse`` [N s] (horizontal, vertical) at the hip, ``time`` [s] into step ``step``.

    The joint rates jump by :math:`\Delta\dot q = D(q)^{-1} J_{hip}(q)^\top P`.
    """

    step: int
    time: float
    impulse: tuple[float, float]

    def apply(self, robot: Robot, x: Array) -> Array:
        n = robot.n_dof
        q = x[:n]
        dqd = np.linalg.solve(robot.mass_matrix(q), robot.hip_jacobian(q).T @ np.asarray(self.impulse, dtype=float))
        return np.concatenate((q, x[n:2 * n] + dqd, x[2 * n:]))  # an observer's state does not jump
