"""Result object of a hybrid walk, in the style of scipy's ``OdeResult``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..robots.base import Array

#: statuses that end a walk early; every one keeps what was simulated
FALL_STATUSES = ("fell", "no_impact", "singular", "diverged", "integration_failed", "section_missed", "contact_lost",
                 "joint_limit", "impact_infeasible", "controller_singular")


@dataclass
class Impacts:
    """Impact events, one row per impact."""

    t: Array
    q_minus: Array
    qd_minus: Array
    q_plus: Array
    qd_plus: Array

    @classmethod
    def empty(cls, n: int) -> "Impacts":
        z = np.zeros((0, n))
        return cls(np.zeros(0), z, z.copy(), z.copy(), z.copy())

    def __len__(self) -> int:
        return len(self.t)


@dataclass
class WalkResult:
    """Outcome of :func:`walkctl.simulation.simulate_walk`.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Global time of the samples [s].
    q, qd : ndarray, shape (N, n)
        Joint angles [rad] and rates [rad/s].
    tau, tau_requested : ndarray, shape (N, m)
        Applied and requested torques [N m].
    step : ndarray, shape (N,)
        Index of the step each sample belongs to (0-based).
    t_step : ndarray, shape (N,)
        Time since the last impact [s], the controller's clock.
    impacts : Impacts
        One row per impact.
    status : str
        ``completed`` or one of :data:`FALL_STATUSES`.
    message : str
        Human-readable reason.
    nfev : int
        Right-hand-side evaluations.
    """

    t: Array
    q: Array
    qd: Array
    tau: Array
    tau_requested: Array
    step: Array
    t_step: Array
    impacts: Impacts
    status: str
    message: str
    nfev: int = 0
    x_final: Array | None = None
    section_states: Array | None = None
    section_steps: Array | None = None
    info: dict[str, Any] = field(default_factory=dict)
    #: with an observer: its state (N, n_z) and the estimates the controller saw (N, n)
    z: Array | None = None
    q_hat: Array | None = None
    qd_hat: Array | None = None

    @property
    def success(self) -> bool:
        return self.status == "completed"

    @property
    def steps_completed(self) -> int:
        return len(self.impacts)
