"""Yet another analytical design, Theorem 5.6.1 (section 5.6), registered as ``tilde_analytical``.

With :math:`\\bar\\mu_2 = \\mu_2 + \\mu_1\\mu_3 - \\dot\\mu_3` and
:math:`\\tilde e_1 = (e_1 - \\mu_3 e_2)/\\bar\\mu_2`, the error dynamics become (5.57)

.. math::
    \\dot{\\tilde e}_1 = \\tilde\\mu_1\\tilde e_1 + e_2,\\quad \\dot e_2 = e_3,\\quad \\dot e_3 = e_4,\\quad
    \\dot e_4 = w - w_{ref},\\qquad
    \\tilde\\mu_1 = \\mu_1 - \\frac{\\dot\\mu_1\\mu_3 + \\mu_1\\dot\\mu_3 - \\ddot\\mu_3 + \\dot\\mu_2}{\\bar\\mu_2}
    = \\mu_1 - \\dot{\\bar\\mu}_2/\\bar\\mu_2 \\quad (5.58),

checked here by differentiating :math:`\\tilde e_1` (the printed (5.57) writes w for w - w_ref).
The feedback :math:`w - w_{ref} = K_1\\tilde e_1 + K_2 e_2 + K_3 e_3 + K_4 e_4` places the poles of
the nominal chain (mu~1 = 0) with ``control.acker``; by default all four poles sit at
:math:`-p` with :math:`p = \\max(p_{min}, c\\,M_1)`, a rate that dominates the bounded
perturbation :math:`|\\tilde\\mu_1| \\le M_1`.  The theorem needs
:math:`0 < M_2 \\le \\bar\\mu_2 \\le M^2`; the design refuses a reference where that fails.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np
from pydantic import Field

from ..exceptions import DesignError, SingularityError
from ..fields import Strict, quantity
from ..linearization.acrobot_xi import AcrobotLinearization
from ..numerics import Description
from ..numerics.interpolation import UniformCubic
from ..numerics.jit import entry_point
from ..numerics.kernel_data import Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from ..numerics.kernels import spline_data, spline_scalar
from ..robots.base import Array, GeneralizedAcrobot
from .base import TimeScale
from .error_dynamics import error_coordinates, mu_summary
from .law import KernelTorque, linearizing_input, tracking_errors

if TYPE_CHECKING:
    from ..trajectories.reference_step import ReferenceStep
    from .extended_analytical import ExtendedAnalyticalController


class TildeAnalyticalConfig(Strict):
    """Theorem 5.6.1 (section 5.6): e~1 = (e1 - mu3 e2)/mu_bar2 and a pole-placed chain."""

    kind: Literal["tilde_analytical"] = "tilde_analytical"
    #: ``walkctl tune-gains``: Theta scales the gains as in the analytical design
    time_scale: ClassVar[TimeScale] = TimeScale("theta", "larger", (0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0),
                                                "1")
    rate_factor: float = quantity(3.0, "1", "project choice", "poles at -max(min_rate, rate_factor * M1), M1 the "
                                  "bound of |mu~1| (5.58) over the reference", gt=0, le=1000)
    min_rate: float = quantity(8.0, "1/s", "project choice", "slowest allowed closed-loop rate", gt=0, le=1e4)
    poles: tuple[float, float, float, float] | None = Field(None, description="explicit closed-loop poles [1/s]")
    gains: tuple[float, float, float, float] | None = Field(None, description="explicit K, overrides the poles")
    theta: float = quantity(1.0, "1", "section 5.6 (the thesis uses Theta = 10 with K = (-16, -32, -24, -8))",
                            "amplifying parameter: the law applies (Theta^4 K1, Theta^3 K2, Theta^2 K3, Theta K4), "
                            "which multiplies every pole of the chain (5.57) by Theta", gt=0, le=1000)


def chain_gains(poles: Array) -> Array:
    """K with eig([[0,1,0,0],[0,0,1,0],[0,0,0,1],K]) = poles, by ``control.acker``."""
    import control

    A = np.diag(np.ones(3), 1)
    Bc = np.array([[0.0], [0.0], [0.0], [1.0]])
    return -np.asarray(control.acker(A, Bc, poles), dtype=float).ravel()


@dataclass(frozen=True)
class Theorem561Bounds:
    M1: float
    M2_lower: float
    M2_upper: float

    @property
    def holds(self) -> bool:
        return self.M2_lower > 0

    def as_dict(self) -> Description:
        return {**asdict(self), "holds": self.holds}

    def summary(self) -> str:
        return (f"Theorem 5.6.1: |mu~1| <= M1 = {self.M1:.4g}; mu_bar2 in [{self.M2_lower:.4g}, {self.M2_upper:.4g}]"
                f" -> {'holds' if self.holds else 'FAILS (mu_bar2 must stay positive)'}")


def tilde_tables(reference: ReferenceStep, samples: int = 601, t_max: float | None = None) -> tuple[Array, Array]:
    """Grid t and columns (mu3, mu_bar2, mu~1) on [0, t_max] (default the reference's), exact through the
    reference model."""
    t = np.linspace(0.0, reference.t_max if t_max is None else t_max, samples)
    d = reference.mu_derivatives(t, 2)  # (N, 3, 3)
    mu1, mu2, mu3 = d[:, 0, 0], d[:, 1, 0], d[:, 2, 0]
    mu1d, mu2d, mu3d, mu3dd = d[:, 0, 1], d[:, 1, 1], d[:, 2, 1], d[:, 2, 2]
    mubar2 = mu2 + mu1 * mu3 - mu3d
    mubar2d = mu2d + mu1d * mu3 + mu1 * mu3d - mu3dd
    return t, np.column_stack((mu3, mubar2, mu1 - mubar2d / mubar2))


def memo_mu_bar2_zero(controller: TildeAnalyticalController | ExtendedAnalyticalController, t_end: float) -> float | None:
    """:func:`~walkctl.trajectories.derivatives.mu_bar2_zero` of the controller's reference, memoised on it
    (a sweep's builds share one controller)."""
    from ..trajectories.derivatives import mu_bar2_zero

    memo = controller.__dict__.setdefault("_zeros", {})
    if t_end not in memo:
        memo[t_end] = mu_bar2_zero(controller.reference, t_end)
    return memo[t_end]


#: K of :func:`tilde_analytical_kernel`
LAYOUT = controller_layout(
    Slot("k", 4, "1/s^4 .. 1/s", "the applied gains (Theta^4 K1, Theta^3 K2, Theta^2 K3, Theta K4) of (5.57)"),
    Slot("mu", None, "1, 1/s", "spline table of mu3(t) and mu_bar2(t) (walkctl.numerics.kernels.spline_data)"))
AT = LAYOUT.at


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def tilde_analytical_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types (CTRL)
    """Theorem 5.6.1: w = w_ref + k1 (e1 - mu3 e2)/mu_bar2 + k2 e2 + k3 e3 + k4 e4, u into out[0]."""
    e1, e2, e3, e4, w_ref, _, alpha, beta = tracking_errors(t, q, qd, g, C, R)
    mu3 = spline_scalar(K, AT.mu, t, 0)
    mubar2 = spline_scalar(K, AT.mu, t, 1)
    k = AT.k
    w = w_ref + K[k] * (e1 - mu3 * e2) / mubar2 + K[k + 1] * e2 + K[k + 2] * e3 + K[k + 3] * e4
    out[0] = linearizing_input(w, alpha, beta)


class TildeAnalyticalController(KernelTorque):
    r"""Theorem 5.6.1 tracking law (registered as ``tilde_analytical``).

    Parameters
    ----------
    poles : sequence of 4 floats, optional
        Closed-loop poles of the nominal chain [1/s]; default: 4 x (-p).
    rate_factor, min_rate : float
        p = max(min_rate, rate_factor * M1).
    gains : sequence of 4 floats, optional
        Use this K instead of placing poles.
    theta : float
        Amplifying parameter Theta (section 5.6): the law applies
        :math:`(\Theta^4 K_1, \Theta^3 K_2, \Theta^2 K_3, \Theta K_4)`.  The thesis names Theta without
        its formula; this one maps the characteristic polynomial of (5.57) with :math:`\tilde\mu_1 = 0`,
        :math:`s^4 - K_4 s^3 - K_3 s^2 - K_2 s - K_1`, to that of :math:`s/\Theta`, i.e. every pole times
        Theta (``docs/thesis-corrections.md``): the thesis's K = (-16, -32, -24, -8) is :math:`(s + 2)^4`,
        at Theta = 10 poles at -20.
    """

    @classmethod
    def from_config(cls, config: TildeAnalyticalConfig, *, robot: GeneralizedAcrobot, reference: ReferenceStep,
                    **_: object) -> "TildeAnalyticalController":
        """The registry's entry point: the design on the generalized Acrobot ``robot`` for ``reference``."""
        return cls(robot, reference, config.rate_factor, config.min_rate, config.poles, config.gains, config.theta)

    def __init__(self, robot: GeneralizedAcrobot, reference: ReferenceStep, rate_factor: float, min_rate: float,
                 poles: tuple[float, float, float, float] | None, gains: tuple[float, float, float, float] | None,
                 theta: float = 1.0):
        self.robot = robot
        self.reference = reference
        self.lin = AcrobotLinearization(robot)
        t, table = tilde_tables(reference)
        in_step = t <= reference.period
        self.bounds = Theorem561Bounds(float(np.abs(table[in_step, 2]).max()), float(table[in_step, 1].min()),
                                       float(table[in_step, 1].max()))
        if not self.bounds.holds:
            raise DesignError(f"{self.bounds.summary()}: the transformation e~1 = (e1 - mu3 e2)/mu_bar2 is singular "
                              f"on this reference. Use another controller or another gait.")
        rate = max(min_rate, rate_factor * self.bounds.M1)
        self.poles = np.asarray(poles if poles is not None else [-rate] * 4, dtype=float)
        self.gains = np.asarray(gains, dtype=float) if gains is not None else chain_gains(self.poles)
        self.theta = float(theta)
        self._table = UniformCubic(t, table[:, :2])
        # s = Theta sigma in s^4 - K4 s^3 - K3 s^2 - K2 s - K1: the chain's poles times Theta
        self._k = tuple(float(k) * self.theta ** (4 - i) for i, k in enumerate(self.gains))
        self.mu = mu_summary(reference)

    def conditions_until(self, t_end: float) -> Theorem561Bounds:
        """The bounds of Theorem 5.6.1 on [0, ``t_end``], every controller time a walk can use."""
        t, table = tilde_tables(self.reference, t_max=min(t_end, self.reference.t_max))
        return Theorem561Bounds(float(np.abs(table[:, 2]).max()), float(table[:, 1].min()), float(table[:, 1].max()))

    def undefined_after(self, t_end: float) -> float | None:
        """The first zero of the divisor mu_bar2 in (T, ``t_end``], from which the law (5.57) is undefined."""
        return memo_mu_bar2_zero(self, t_end)

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python (the test oracle of :func:`tilde_analytical_kernel`; no engine calls it)."""
        e, w_ref, alpha, beta = error_coordinates(self.lin, self.reference, t, q, qd)
        mu3 = self._table.scalar(t, 0)
        mubar2 = self._table.scalar(t, 1)
        k1, k2, k3, k4 = self._k
        w = w_ref + k1 * (e[0] - mu3 * e[1]) / mubar2 + k2 * e[1] + k3 * e[2] + k4 * e[3]
        if alpha == 0.0:
            raise SingularityError(f"alpha(q) = 0 at q = {list(q)}")
        return np.array([(w - beta) / alpha])

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`tilde_analytical_kernel` with its gains and the mu table."""
        return ControllerKernel(tilde_analytical_kernel, LAYOUT.pack(k=self._k, mu=spline_data(self._table)),
                                reference=self.reference, model=self.robot, layout=LAYOUT)

    def describe(self) -> Description:
        return {"kind": "tilde_analytical", "gains": self.gains.tolist(), "theta": self.theta,
                "applied_gains": list(self._k), "poles": self.poles.tolist(),
                "theorem_5_6_1": self.bounds.as_dict(), **self.mu.as_dict()}
