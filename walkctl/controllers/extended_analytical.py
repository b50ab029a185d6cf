"""Extended analytical design, Theorem 5.4.1 (section 5.4), registered as ``extended_analytical``.

A time-varying change of coordinates :math:`\\bar e = X(t) e` and feedback
:math:`\\bar w = \\tilde K(t) e + L(t)(w - w_{ref})` (5.27) turn (5.8) into a chain of
four integrators (5.26).  The rows of X are built by the recursion

.. math::
    c_1 = (1, -\\mu_3, 0, 0),\\qquad c_{k+1} = \\dot c_k + c_k A(t)\\ (k = 1, 2, 3),\\qquad
    \\tilde K = \\dot c_4 + c_4 A(t),\\quad L = c_4 B = \\bar\\mu_2,

valid because :math:`c_k B = 0` for k <= 3.  It reproduces (5.21)-(5.23); the printed
(5.24), (5.29) and (5.30) contain misprints (e.g. :math:`\\ddot\\mu_2` for :math:`\\ddot\\mu_3`),
so they are not used.  The derivatives of mu come exactly from Taylor-mode
differentiation through the reference model (:mod:`walkctl.trajectories.derivatives`).
With :math:`\\bar w = K\\bar e`, K placing the chain's poles (``control.acker``), the
feedback is (5.35) :math:`w - w_{ref} = L^{-1}(K X - \\tilde K) e = \\hat K(t) e`, tabulated on a
grid and interpolated by cubic splines during the simulation, as in the thesis.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from ..exceptions import DesignError, SingularityError
from ..fields import Strict
from ..linearization.acrobot_xi import AcrobotLinearization
from ..numerics import Description
from ..numerics.interpolation import UniformCubic
from ..numerics.jets import Jet
from ..numerics.jit import entry_point
from ..numerics.kernel_data import Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from ..numerics.kernels import spline_data, spline_scalar
from ..robots.base import Array, GeneralizedAcrobot
from ..trajectories.derivatives import mu_bar2, mu_jets
from .error_dynamics import error_coordinates, mu_summary
from .law import KernelTorque, linearizing_input, tracking_errors
from .tilde_analytical import chain_gains, memo_mu_bar2_zero

if TYPE_CHECKING:
    from ..trajectories.reference_step import ReferenceStep


class ExtendedAnalyticalConfig(Strict):
    """Theorem 5.4.1 (section 5.4): time-varying transformation to a chain of integrators."""

    kind: Literal["extended_analytical"] = "extended_analytical"
    poles: tuple[float, float, float, float] = Field(
        (-8.0, -9.0, -10.0, -11.0), description="closed-loop poles of (5.34) [1/s]. Source: project choice, about "
        "the speed of the analytical design with Theta = 10", json_schema_extra={"units": "1/s", "source": "project choice"})
    samples: int = Field(201, ge=21, le=100001, description="grid points of the tabulated gain K^(t) (5.35)")


def transformation_at(reference: ReferenceStep, t: float) -> tuple[Array, Array, float, Array]:
    """X(t) (4, 4), K~(t) (4,), L(t) and dX/dt (4, 4) at one time."""
    mu1, mu2, mu3 = mu_jets(reference, t, 5)
    zero = Jet.constant(0.0, 5)
    one = Jet.constant(1.0, 5)

    def times_A(c: list[Jet]) -> list[Jet]:
        # row vector c times A(mu): A[0, :3] = mu, A[1, 2] = A[2, 3] = 1
        return [c[0] * mu1, c[0] * mu2, c[0] * mu3 + c[1], c[2]]

    rows = [[one, -mu3, zero, zero]]
    for _ in range(3):
        c = rows[-1]
        rows.append([ci.derivative() + ai for ci, ai in zip(c, times_A(c))])
    c4 = rows[-1]
    ktilde = [ci.derivative() + ai for ci, ai in zip(c4, times_A(c4))]
    X = np.array([[ci.c[0] for ci in row] for row in rows])
    Xdot = np.array([[ci.c[1] for ci in row] for row in rows])
    return X, np.array([k.c[0] for k in ktilde]), float(c4[3].c[0]), Xdot


@dataclass(frozen=True)
class Theorem541Bound:
    """min |L(t)| = min |mu_bar2| of Theorem 5.4.1 over a window: (5.27) needs it away from zero."""

    L_min: float

    @property
    def holds(self) -> bool:
        return self.L_min > 1e-6

    def summary(self) -> str:
        return f"Theorem 5.4.1: min |L| = min |mu_bar2| = {self.L_min:.4g} -> {'holds' if self.holds else 'FAILS'}"


#: K of :func:`extended_analytical_kernel`
LAYOUT = controller_layout(Slot("gain", None, "1/s^4 .. 1/s", "spline table of K^(t) (5.35), 4 columns "
                                "(walkctl.numerics.kernels.spline_data)"))
AT = LAYOUT.at


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def extended_analytical_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types (CTRL)
    """Theorem 5.4.1: w = w_ref + K^(t) e with the tabulated gain, u = (w - beta)/alpha into out[0]."""
    e1, e2, e3, e4, w_ref, _, alpha, beta = tracking_errors(t, q, qd, g, C, R)
    o = AT.gain
    w = (w_ref + spline_scalar(K, o, t, 0) * e1 + spline_scalar(K, o, t, 1) * e2 + spline_scalar(K, o, t, 2) * e3
         + spline_scalar(K, o, t, 3) * e4)
    out[0] = linearizing_input(w, alpha, beta)


class ExtendedAnalyticalController(KernelTorque):
    """Theorem 5.4.1 tracking law (registered as ``extended_analytical``).

    Parameters
    ----------
    poles : sequence of 4 floats
        Closed-loop poles of (5.34) [1/s].
    samples : int
        Grid points of the gain table on [0, t_max].
    """

    @classmethod
    def from_config(cls, config: ExtendedAnalyticalConfig, *, robot: GeneralizedAcrobot, reference: ReferenceStep,
                    **_: object) -> "ExtendedAnalyticalController":
        """The registry's entry point: the design on the generalized Acrobot ``robot`` for ``reference``."""
        return cls(robot, reference, config.poles, config.samples)

    def __init__(self, robot: GeneralizedAcrobot, reference: ReferenceStep, poles: tuple[float, float, float, float],
                 samples: int):
        self.robot = robot
        self.reference = reference
        self.lin = AcrobotLinearization(robot)
        self.poles = np.asarray(poles, dtype=float)
        self.K = chain_gains(self.poles)
        t = np.linspace(0.0, reference.t_max, samples)
        table = []
        L_min = np.inf
        for ti in t:
            X, Kt, L, _ = transformation_at(reference, float(ti))
            if ti <= reference.period:
                L_min = min(L_min, abs(L))
            table.append((self.K @ X - Kt) / L)
        if not L_min > 1e-6:
            raise DesignError(f"Theorem 5.4.1: L(t) = mu_bar2 = mu2 + mu1 mu3 - mu3' comes within {L_min:.2e} of zero "
                              f"on the step, so the transformation (5.27) is singular there.")
        self.L_min = float(L_min)
        self._gain = UniformCubic(t, np.array(table))
        self.mu = mu_summary(reference)

    def conditions_until(self, t_end: float) -> "Theorem541Bound":
        """min |L(t)| of Theorem 5.4.1 on [0, ``t_end``], every controller time a walk can use."""
        t = np.linspace(0.0, min(t_end, self.reference.t_max), 801)
        return Theorem541Bound(float(np.min(np.abs(mu_bar2(self.reference.mu_derivatives(t, 1))))))

    def undefined_after(self, t_end: float) -> float | None:
        """The first zero of L = mu_bar2 in (T, ``t_end``], from which (5.27) is singular."""
        return memo_mu_bar2_zero(self, t_end)

    def gain(self, t: float | Array) -> Array:
        """K^(t) of (5.35), shape t.shape + (4,)."""
        return self._gain(t)

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python (the test oracle of :func:`extended_analytical_kernel`; no engine calls it)."""
        e, w_ref, alpha, beta = error_coordinates(self.lin, self.reference, t, q, qd)
        g = self._gain
        w = w_ref + g.scalar(t, 0) * e[0] + g.scalar(t, 1) * e[1] + g.scalar(t, 2) * e[2] + g.scalar(t, 3) * e[3]
        if alpha == 0.0:
            raise SingularityError(f"alpha(q) = 0 at q = {list(q)}")
        return np.array([(w - beta) / alpha])

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`extended_analytical_kernel` with the gain table."""
        return ControllerKernel(extended_analytical_kernel, LAYOUT.pack(gain=spline_data(self._gain)),
                                reference=self.reference, model=self.robot, layout=LAYOUT)

    def describe(self) -> Description:
        return {"kind": "extended_analytical", "poles": self.poles.tolist(), "chain_gain": self.K.tolist(),
                "min_abs_L": self.L_min, **self.mu.as_dict()}
