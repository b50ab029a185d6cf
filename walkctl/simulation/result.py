"""Result object of a hybrid walk, in the style of scipy's ``OdeResult``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..numerics import Description
from ..robots.base import Array

#: statuses that end a walk early; every one keeps what was simulated
FALL_STATUSES = ("fell", "no_impact", "singular", "diverged", "integration_failed", "section_missed", "contact_lost",
                 "joint_limit", "impact_infeasible", "controller_singular", "infeasible")


def count(n: int, word: str = "step") -> str:
    """``"1 step"``, ``"3 steps"``, ``"0 steps"``."""
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def fall_phrase(completed: int) -> str:
    """How every walkctl text says where a walk fell: a step counts when its impact happens, so a fall after
    ``completed`` impacts is a fall in step ``completed + 1`` (steps are numbered from 1 in every text):
    ``"fell in step 3 after 2 completed steps"``."""
    return f"fell in step {completed + 1} after {count(completed, 'completed step')}"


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
    info: Description = field(default_factory=dict)
    #: with an observer: its state (N, n_z) and the estimates the controller saw (N, n)
    z: Array | None = None
    q_hat: Array | None = None
    qd_hat: Array | None = None

    def stopped_at(self, samples: int, impacts: int, status: str, message: str) -> "WalkResult":
        """This walk as if it had ended after its first ``samples`` samples and ``impacts`` impacts.

        A walk that breaks a condition of ``simulation.stop_on`` is the same walk up to there (the condition
        does not act on the dynamics), so stopping it afterwards gives what stopping it then would have.
        ``x_final`` is the state of the last sample kept.
        """
        keep = slice(0, samples)
        k = slice(0, impacts)
        last = samples - 1
        def cut(a: Array | None) -> Array | None:
            return None if a is None else a[keep]

        in_section = None if self.section_steps is None else self.section_steps < impacts
        return WalkResult(
            t=self.t[keep], q=self.q[keep], qd=self.qd[keep], tau=self.tau[keep],
            tau_requested=self.tau_requested[keep], step=self.step[keep], t_step=self.t_step[keep],
            impacts=Impacts(self.impacts.t[k], self.impacts.q_minus[k], self.impacts.qd_minus[k],
                            self.impacts.q_plus[k], self.impacts.qd_plus[k]),
            status=status, message=message, nfev=self.nfev,
            x_final=(np.concatenate((self.q[last], self.qd[last], *(() if self.z is None else (self.z[last],))))
                     if samples > 0 else self.x_final),
            section_states=None if self.section_states is None else self.section_states[in_section],
            section_steps=None if self.section_steps is None else self.section_steps[in_section],
            info=dict(self.info), z=cut(self.z), q_hat=cut(self.q_hat), qd_hat=cut(self.qd_hat))

    @property
    def success(self) -> bool:
        return self.status == "completed"

    @property
    def steps_completed(self) -> int:
        return len(self.impacts)


class EngineWalk(NamedTuple):
    """What an engine's ``walk`` (:mod:`.engines`) hands the driver (:mod:`.driver`), which writes the message
    from it and completes the result."""

    #: the walk, without its ``message``
    result: WalkResult
    #: the step in which the walk ended
    step: int
    #: the controller time [s] at which it ended
    t: float
    #: what the engine said about the end (a failed integration, a singular law), else empty
    detail: str
