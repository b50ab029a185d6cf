"""Analytical exponential tracking of Theorem 5.3.1 (section 5.3).

With e = xi - xi_ref and the error dynamics (5.4), the feedback is

.. math::
    w = w_{ref} + \\Theta^3\\tilde K_1 e_1 + \\Theta^3[\\tilde K_2 - \\tilde K_1\\mu_3(t)]e_2
        + \\Theta^2\\tilde K_3 e_3 + \\Theta\\tilde K_4 e_4,
    \\qquad \\tau_2 = (w - \\beta)/\\alpha .

Conditions of the theorem, checked against the reference rather than assumed
(``docs/thesis-corrections.md``, Theorem 5.3.1):

* Hurwitz: the chain is e4' = K2 e2 + K3 e3 + K4 e4, so
  :math:`\\lambda^3 - \\tilde K_4\\lambda^2 - \\tilde K_3\\lambda - \\tilde K_2` must be Hurwitz
  (the printed :math:`\\lambda^3 + \\tilde K_4\\lambda^2 + \\dots` has the wrong signs);
* (5.19): :math:`|\\mu_1| \\le M^1` and :math:`0 < M_2 \\le \\bar\\mu_2 \\le M^2` with
  :math:`\\bar\\mu_2 = \\mu_2 + \\mu_1\\mu_3 - \\dot\\mu_3` (5.17);
* (5.20): :math:`M^1 - M_2\\tilde K_1/\\tilde K_2 < 0`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np
from pydantic import Field

from ..exceptions import SingularityError
from ..fields import Strict, quantity
from ..linearization.acrobot_xi import AcrobotLinearization
from ..numerics import Description
from ..numerics.jit import entry_point
from ..numerics.kernel_data import Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from ..robots.base import Array, GeneralizedAcrobot
from .base import TimeScale
from .law import KernelTorque, linearizing_input, tracking_errors

if TYPE_CHECKING:
    from ..trajectories.reference_step import ReferenceStep


class AnalyticalConfig(Strict):
    """Analytical design of Theorem 5.3.1 (section 5.3)."""

    kind: Literal["analytical"] = "analytical"
    #: ``walkctl tune-gains``: Theta scales the chain's poles (Theta^1..Theta^4 on K~), the peak torque after an
    #: impact grows about as Theta^3 (docs/choosing-gains.md)
    time_scale: ClassVar[TimeScale] = TimeScale("theta", "larger", (2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 25.0, 30.0,
                                                                   40.0, 50.0), "1/s")
    gains: tuple[float, float, float, float] | None = Field(
        None, description="normalized gains K~ = (K~1..K~4) of (5.18); null designs them from the reference: "
                          "K~2..K~4 from normalized_poles, K~1 so that (5.20) holds with k1_margin. "
                          "lambda^3 - K~4 lambda^2 - K~3 lambda - K~2 must be Hurwitz (docs/thesis-corrections.md)")
    theta: float = quantity(10.0, "1/s", "project choice for our robot (section 5.3 uses 20 for its own)",
                            "amplifying parameter Theta", gt=0, le=1e4)
    normalized_poles: tuple[float, float, float] = Field(
        (-1.0, -2.0, -3.0), description="roots of the normalized chain polynomial; Theta scales them [1]")
    k1_margin: float = quantity(1.5, "1", "project choice", "K~1/K~2 = k1_margin * M^1/M_2, so that (5.20) holds",
                                gt=1, le=100)


@dataclass(frozen=True)
class Theorem531Conditions:
    """The constants of (5.19)-(5.20) computed from a reference over [0, T]."""

    M1_upper: float
    M2_lower: float
    M2_upper: float
    hurwitz: bool
    holds_519: bool
    margin_520: float
    samples: int

    @property
    def holds_520(self) -> bool:
        return self.margin_520 < 0

    @property
    def holds(self) -> bool:
        return self.hurwitz and self.holds_519 and self.holds_520

    def as_dict(self) -> Description:
        return {**asdict(self), "holds_520": self.holds_520, "holds": self.holds}

    def summary(self) -> str:
        yn = lambda b: "holds" if b else "FAILS"  # noqa: E731
        return (f"Theorem 5.3.1: Hurwitz {yn(self.hurwitz)}; (5.19) M^1 = {self.M1_upper:.4g}, "
                f"M_2 = {self.M2_lower:.4g}, M^2 = {self.M2_upper:.4g} -> {yn(self.holds_519)}; "
                f"(5.20) M^1 - M_2 K1/K2 = {self.margin_520:.4g} -> {yn(self.holds_520)}")


def _complex(r: complex) -> str:
    return f"{r.real:.4g}" if abs(r.imag) <= 1e-12 * max(1.0, abs(r)) else f"{r.real:.4g}{r.imag:+.4g}i"


def hurwitz_chain(gains: tuple[float, float, float, float]) -> bool:
    """Whether lambda^3 - K4 lambda^2 - K3 lambda - K2 is Hurwitz."""
    roots = np.roots([1.0, -gains[3], -gains[2], -gains[1]])
    return bool(np.all(roots.real < 0))


def theorem_531_conditions(reference: ReferenceStep, gains: tuple[float, float, float, float], samples: int = 801,
                           t_end: float | None = None) -> Theorem531Conditions:
    """Evaluate (5.19)-(5.20) for ``reference`` on ``samples`` points of [0, T] (or [0, ``t_end``]: every
    controller time the walk can use, see ``simulation.reference_end``)."""
    t = np.linspace(0.0, reference.period if t_end is None else min(t_end, reference.t_max), samples)
    mu = reference.mu(t)
    mu_bar2 = mu[:, 1] + mu[:, 0] * mu[:, 2] - reference.mu3_dot(t)
    M1 = float(np.max(np.abs(mu[:, 0])))
    lo, hi = float(np.min(mu_bar2)), float(np.max(mu_bar2))
    return Theorem531Conditions(
        M1_upper=M1, M2_lower=lo, M2_upper=hi, hurwitz=hurwitz_chain(gains), holds_519=lo > 0,
        margin_520=M1 - lo * gains[0] / gains[1], samples=samples)


def design_gains(reference: ReferenceStep, normalized_poles: tuple[float, float, float], k1_margin: float
                 ) -> tuple[float, float, float, float]:
    """K~ from the reference: K~2..K~4 place the roots of lambda^3 - K4 lambda^2 - K3 lambda - K2 at
    ``normalized_poles`` (scaled by Theta in the loop), and K~1 = k1_margin * K~2 * M^1 / M_2, so that
    (5.20) holds with the margin: M^1 - M_2 K~1/K~2 = M^1 (1 - k1_margin) < 0.

    Raises
    ------
    DesignError
        If M_2 <= 0, i.e. (5.19) fails and no K~1 can satisfy (5.20).
    """
    from ..exceptions import DesignError

    c = np.real(np.poly(normalized_poles))  # lambda^3 + c1 lambda^2 + c2 lambda + c3
    k2, k3, k4 = -c[3], -c[2], -c[1]
    cond = theorem_531_conditions(reference, (-1.0, k2, k3, k4))
    if not cond.M2_lower > 0:
        raise DesignError(f"Theorem 5.3.1: M_2 = min(mu2 + mu1 mu3 - mu3') = {cond.M2_lower:.4g} <= 0 on this "
                          f"reference, so (5.19) fails and no K~1 satisfies (5.20); give controller.gains explicitly "
                          f"to run the law anyway.")
    k1 = k1_margin * k2 * cond.M1_upper / cond.M2_lower
    return float(k1), float(k2), float(k3), float(k4)


#: K of :func:`analytical_kernel`: the gains of (5.18) with Theta applied
LAYOUT = controller_layout(
    Slot("c1", 1, "1/s^3", "Theta^3 K~1"), Slot("c2", 1, "1/s^3", "Theta^3 K~2"),
    Slot("c3", 1, "1/s^2", "Theta^2 K~3"), Slot("c4", 1, "1/s", "Theta K~4"))
AT = LAYOUT.at


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def analytical_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types (CTRL)
    """Theorem 5.3.1: w = w_ref + c1 e1 + (c2 - c1 mu3) e2 + c3 e3 + c4 e4, u = (w - beta)/alpha into out[0]."""
    e1, e2, e3, e4, w_ref, mu3, alpha, beta = tracking_errors(t, q, qd, g, C, R)
    c1 = K[AT.c1]
    w = w_ref + c1 * e1 + (K[AT.c2] - c1 * mu3) * e2 + K[AT.c3] * e3 + K[AT.c4] * e4
    out[0] = linearizing_input(w, alpha, beta)


class AnalyticalController(KernelTorque):
    """Theorem 5.3.1 tracking law for the Acrobot (registered as ``analytical``).

    Parameters
    ----------
    robot : Acrobot
    reference : Trajectory
        Anything with ``controller_terms(t)`` and ``mu``/``mu3_dot``.
    gains : (float, float, float, float)
        K~1..K~4 of (5.18).
    theta : float
        Amplifying parameter Theta [1/s].
    """

    @classmethod
    def from_config(cls, config: AnalyticalConfig, *, robot: GeneralizedAcrobot, reference: ReferenceStep,
                    **_: object) -> "AnalyticalController":
        """The registry's entry point: the design on the generalized Acrobot ``robot`` for ``reference``."""
        return cls(robot, reference, config.gains, config.theta, config.normalized_poles, config.k1_margin)

    def __init__(self, robot: GeneralizedAcrobot, reference: ReferenceStep, gains: tuple[float, float, float,
                 float] | None, theta: float,
                 normalized_poles: tuple[float, float, float], k1_margin: float):
        self.robot = robot
        self.reference = reference
        self.gains: tuple[float, float, float, float] = (
            (float(gains[0]), float(gains[1]), float(gains[2]), float(gains[3])) if gains is not None
            else design_gains(reference, normalized_poles, k1_margin))
        self.designed = gains is None
        if not hurwitz_chain(self.gains):  # given gains: the design's first condition, checked before any walk
            from ..exceptions import DesignError

            roots = np.roots([1.0, -self.gains[3], -self.gains[2], -self.gains[1]])
            raise DesignError(
                f"field 'controller.gains' {list(self.gains)}: Theorem 5.3.1 fails, lambda^3 - K~4 lambda^2 - "
                f"K~3 lambda - K~2 is not Hurwitz (roots {', '.join(_complex(r) for r in roots)}), so the error "
                f"chain diverges. Accepted: gains whose roots all have negative real parts, e.g. "
                f"[-9, -6, -12, -8], or gains: null to design them (docs/thesis-corrections.md item 5).")
        self.theta = float(theta)
        self.lin = AcrobotLinearization(robot)
        k1, k2, k3, k4 = self.gains
        th = self.theta
        self._k = (th**3 * k1, th**3 * k2, th**2 * k3, th * k4)
        self.conditions = theorem_531_conditions(reference, (k1, k2, k3, k4))
        from .error_dynamics import mu_summary

        self.mu = mu_summary(reference)

    def conditions_until(self, t_end: float) -> Theorem531Conditions:
        """(5.19)-(5.20) with these gains on [0, ``t_end``], every controller time a walk can use."""
        k1, k2, k3, k4 = self.gains
        return theorem_531_conditions(self.reference, (k1, k2, k3, k4), t_end=t_end)

    def feedback(self, t: float, q: Array, qd: Array) -> tuple[float, float, float]:
        """(w, alpha, beta) at one instant, in Python: the oracle of :func:`analytical_kernel`."""
        x1, x2, x3, x4, alpha, beta, _ = self.lin._xi_alpha_beta(q[0], q[1], qd[0], qd[1])
        # not error_coordinates(): the law also needs mu3 from the same controller_terms() call (hot path)
        r1, r2, r3, r4, w_ref, mu3 = self.reference.controller_terms(t)
        c1, c2, c3, c4 = self._k
        e1, e2, e3, e4 = x1 - r1, x2 - r2, x3 - r3, x4 - r4
        w = w_ref + c1 * e1 + (c2 - c1 * mu3) * e2 + c3 * e3 + c4 * e4
        return w, alpha, beta

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python (the test oracle of the kernel; no engine calls it)."""
        w, alpha, beta = self.feedback(t, q, qd)
        if alpha == 0.0:
            raise SingularityError(f"alpha(q) = 0 at q = {list(q)}: the linearizing feedback is undefined")
        return np.array([(w - beta) / alpha])

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`analytical_kernel` with its gains."""
        c1, c2, c3, c4 = self._k
        return ControllerKernel(analytical_kernel, LAYOUT.pack(c1=c1, c2=c2, c3=c3, c4=c4), reference=self.reference,
                                model=self.robot, layout=LAYOUT)

    def describe(self) -> Description:
        return {"kind": "analytical", "gains": list(self.gains), "designed": self.designed, "theta": self.theta,
                "theorem_5_3_1": self.conditions.as_dict(), **self.mu.as_dict()}
