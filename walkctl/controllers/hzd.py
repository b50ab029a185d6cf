"""The ``hzd`` controller: input-output linearization of the virtual constraints of a hybrid-zero-dynamics gait.

For outputs :math:`y = H_0 q - h_d(s)`, :math:`s = (c\\,q - \\theta^+)/\\Delta\\theta`
(:class:`~walkctl.trajectories.virtual_constraints.VirtualConstraints`; Westervelt et al., *Feedback Control of
Dynamic Bipedal Robot Locomotion*, 2007, section 5.5 and chapter 6),

.. math::
    \\ddot y = A(q)\\,\\tau + b(q, \\dot q),\\quad A = L D^{-1} B,\\quad
    b = -L D^{-1} h - h_d''(s)\\,\\dot s^2,\\quad L = H_0 - \\frac{h_d'(s)\\,c}{\\Delta\\theta},

and :math:`\\tau = A^{-1}(v - b)` with the PD of time scale epsilon

.. math:: v = -\\frac{k_p}{\\epsilon^2}\\,y - \\frac{k_d}{\\epsilon}\\,\\dot y

gives :math:`\\ddot y = v`: every output decays with poles :math:`(-k_d \\pm \\sqrt{k_d^2 - 4k_p})/(2\\epsilon)`
(the book's :math:`\\epsilon`-scaled PD; :math:`k_p = 1, k_d = 2` a double pole at :math:`-1/\\epsilon`).  The law
is state-based: it reads the phase c q, not the time since the impact.  It is written once, as
:func:`hzd_kernel`; both engines call it, with the model robot's ``dyn`` output (D's upper triangle, then h) in
its ``g`` argument (:attr:`~walkctl.numerics.kernel_types.ControllerKernel.dynamics`).  The Python form
:func:`~walkctl.controllers.hzd_law.hzd_torque` is its test oracle only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal, cast

import numpy as np

from ..exceptions import ConfigError
from ..fields import Strict, quantity
from ..numerics import Array, Description
from ..numerics.jit import entry_point, inlined
from ..numerics.kernel_data import Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, WORK, ControllerKernel, controller_layout
from .base import TimeScale
from .hzd_law import hzd_torque
from .law import KernelTorque

if TYPE_CHECKING:
    from ..robots.base import KernelRobot, Robot
    from ..trajectories.hzd_gait import HZDGait
    from ..trajectories.virtual_constraints import VirtualConstraints

#: the largest robot the kernel's scratch holds (n^2 + n (n + 1) + ... floats of WORK)
MAX_JOINTS = 7


class HZDConfig(Strict):
    """Input-output linearization of an HZD gait's outputs with an epsilon-scaled PD (Westervelt et al. 2007)."""

    kind: Literal["hzd"] = "hzd"
    #: ``walkctl tune-gains``: the outputs' PD converges in about epsilon; a smaller one asks for more torque
    #: after each impact (docs/hzd.md, "The largest epsilon")
    time_scale: ClassVar[TimeScale] = TimeScale("epsilon", "smaller", (1.0, 0.7, 0.5, 0.4, 0.3, 0.2, 0.15, 0.1, 0.07,
                                                                       0.05), "s")
    epsilon: float = quantity(0.1, "s", "Westervelt et al. (2007), section 6.6: epsilon = 0.1 for RABBIT",
                              "time scale of the outputs' PD: d2y/dt2 = -kp y/eps^2 - kd dy/dt/eps", gt=0, le=10)
    kp: float = quantity(1.0, "1", "Westervelt et al. (2007): a double pole at -1/epsilon with kd = 2",
                         "the PD's normalized stiffness", gt=0, le=1e4)
    kd: float = quantity(2.0, "1", "Westervelt et al. (2007): a double pole at -1/epsilon with kp = 1",
                         "the PD's normalized damping", gt=0, le=1e4)


LAYOUT = controller_layout(
    Slot("n", 1, "-", "joints n of the robot (every joint but the pivot actuated: p = n - 1 outputs)"),
    Slot("degree", 1, "-", "the Bézier degree M"),
    Slot("epsilon", 1, "s", "the PD's time scale"),
    Slot("kp", 1, "1", "the PD's normalized stiffness"),
    Slot("kd", 1, "1", "the PD's normalized damping"),
    Slot("theta_plus", 1, "rad", "the phase at the step's start"),
    Slot("span", 1, "rad", "theta- - theta+"),
    Slot("table", None, "rad", "the phase row c (n), H0 row-major (p n), the Bézier coefficients alpha "
                               "row-major (p (M + 1))"),
)
AT = LAYOUT.at


@inlined
def _bezier3(K, base, M, s, i):  # noqa: ANN001, ANN202 - numba types
    """(h, h', h'') of output i at s: coefficients K[base + i (M + 1) + k], derivatives in s."""
    row = base + i * (M + 1)
    h, dh, ddh = 0.0, 0.0, 0.0
    r = 1.0 - s
    for k in range(M + 1):
        b = 1.0  # C(M, k)
        for j in range(k):
            b = b * (M - j) / (j + 1)
        h += K[row + k] * b * s ** k * r ** (M - k)
    for k in range(M):
        b = 1.0
        for j in range(k):
            b = b * (M - 1 - j) / (j + 1)
        dh += (K[row + k + 1] - K[row + k]) * b * s ** k * r ** (M - 1 - k)
    for k in range(M - 1):
        b = 1.0
        for j in range(k):
            b = b * (M - 2 - j) / (j + 1)
        ddh += (K[row + k + 2] - 2.0 * K[row + k + 1] + K[row + k]) * b * s ** k * r ** (M - 2 - k)
    return h, M * dh, M * (M - 1) * ddh


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def hzd_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types (CTRL)
    """tau = A^-1 (v - b) of the module docstring into out[:n - 1]; NaN where A is singular.

    ``g`` holds the model robot's dyn output at (q, qd): D's upper triangle row-major, then h.  D is factored by
    Cholesky (it is symmetric positive definite), A by Gaussian elimination with partial pivoting; ``work`` holds
    D's factor (n^2), Z = D^-1 [B, h] (n (n + 1)), L (p n), A | rhs (p (p + 1)) and h_d, h_d', h_d'' (3 p).
    """
    n = int(K[AT.n])
    p = n - 1
    M = int(K[AT.degree])
    eps, kp, kd = K[AT.epsilon], K[AT.kp], K[AT.kd]
    span = K[AT.span]
    c0 = AT.table
    h0 = c0 + n
    a0 = h0 + p * n
    oF = 0  # Cholesky factor, n x n
    oZ = n * n  # D^-1 [B, h]: n x (p + 1), column j < p is D^-1 e_{j + 1}, column p is D^-1 h
    oL = oZ + n * (p + 1)
    oA = oL + p * n  # A with the right-hand side as its last column: p x (p + 1)
    oH = oA + p * (p + 1)
    theta, rate = 0.0, 0.0
    for j in range(n):
        theta += K[c0 + j] * q[j]
        rate += K[c0 + j] * qd[j]
    s = (theta - K[AT.theta_plus]) / span
    s_dot = rate / span
    for i in range(p):
        hi, dhi, ddhi = _bezier3(K, a0, M, s, i)
        work[oH + i] = hi
        work[oH + p + i] = dhi
        work[oH + 2 * p + i] = ddhi
    # Cholesky of D from its upper triangle: D[i, j] (i <= j) at i n - i (i - 1)/2 + j - i
    for j in range(n):
        for i in range(j, n):
            acc = g[j * n - j * (j - 1) // 2 + i - j]
            for k in range(j):
                acc -= work[oF + i * n + k] * work[oF + j * n + k]
            if i == j:
                if acc <= 0.0:
                    for m in range(p):
                        out[m] = np.nan
                    return
                work[oF + j * n + j] = np.sqrt(acc)
            else:
                work[oF + i * n + j] = acc / work[oF + j * n + j]
    hoff = n * (n + 1) // 2
    for col in range(p + 1):
        for i in range(n):  # forward: F z = rhs
            acc = (1.0 if i == col + 1 else 0.0) if col < p else g[hoff + i]
            for k in range(i):
                acc -= work[oF + i * n + k] * work[oZ + k * (p + 1) + col]
            work[oZ + i * (p + 1) + col] = acc / work[oF + i * n + i]
        for i in range(n - 1, -1, -1):  # backward: F^T x = z
            acc = work[oZ + i * (p + 1) + col]
            for k in range(i + 1, n):
                acc -= work[oF + k * n + i] * work[oZ + k * (p + 1) + col]
            work[oZ + i * (p + 1) + col] = acc / work[oF + i * n + i]
    for i in range(p):
        dhi = work[oH + p + i]
        y, y_dot = -work[oH + i], -dhi * s_dot
        for j in range(n):
            work[oL + i * n + j] = K[h0 + i * n + j] - dhi * K[c0 + j] / span
            y += K[h0 + i * n + j] * q[j]
            y_dot += K[h0 + i * n + j] * qd[j]
        v = -kp * y / (eps * eps) - kd * y_dot / eps
        for col in range(p + 1):
            acc = 0.0
            for k in range(n):
                acc += work[oL + i * n + k] * work[oZ + k * (p + 1) + col]
            work[oA + i * (p + 1) + col] = acc
        # rhs v - b = v + L D^-1 h + h_d'' s_dot^2
        work[oA + i * (p + 1) + p] = v + work[oA + i * (p + 1) + p] + work[oH + 2 * p + i] * s_dot * s_dot
    for col in range(p):  # Gaussian elimination with partial pivoting on A | rhs
        piv, best = col, abs(work[oA + col * (p + 1) + col])
        for r in range(col + 1, p):
            if abs(work[oA + r * (p + 1) + col]) > best:
                piv, best = r, abs(work[oA + r * (p + 1) + col])
        if best == 0.0:
            for m in range(p):
                out[m] = np.nan
            return
        if piv != col:
            for k in range(p + 1):
                tmp = work[oA + col * (p + 1) + k]
                work[oA + col * (p + 1) + k] = work[oA + piv * (p + 1) + k]
                work[oA + piv * (p + 1) + k] = tmp
        for r in range(col + 1, p):
            f = work[oA + r * (p + 1) + col] / work[oA + col * (p + 1) + col]
            for k in range(col, p + 1):
                work[oA + r * (p + 1) + k] -= f * work[oA + col * (p + 1) + k]
    for i in range(p - 1, -1, -1):
        acc = work[oA + i * (p + 1) + p]
        for k in range(i + 1, p):
            acc -= work[oA + i * (p + 1) + k] * out[k]
        out[i] = acc / work[oA + i * (p + 1) + i]


def scratch_size(n: int) -> int:
    """Floats of ``work`` :func:`hzd_kernel` uses for n joints."""
    p = n - 1
    return n * n + n * (p + 1) + p * n + p * (p + 1) + 3 * p


class HZDController(KernelTorque):
    """Tracks the virtual constraints of an HZD gait on the whole robot (every joint but the pivot actuated).

    Parameters
    ----------
    robot : Robot
        The model robot (its dynamics; under ``plant:`` mismatch the law keeps the model's).
    constraints : VirtualConstraints
        The gait's outputs.
    epsilon, kp, kd : float
        The PD of the module docstring.
    """

    def __init__(self, robot: Robot, constraints: VirtualConstraints, epsilon: float = 0.1, kp: float = 1.0,
                 kd: float = 2.0):
        n = robot.n_dof
        if not callable(getattr(robot, "kernel", None)):
            raise ConfigError(f"the hzd controller runs its compiled law on both engines and needs a robot with the "
                              f"engine's kernels (a table robot, kind: planar_biped); {type(robot).__name__} has none")
        if tuple(robot.actuated) != tuple(range(1, n)):
            raise ConfigError(f"the hzd controller drives every joint but the pivot; the robot's actuated joints "
                              f"are {', '.join(robot.joint_names[j] for j in robot.actuated) or 'none'}")
        if n > MAX_JOINTS:
            raise ConfigError(f"the hzd controller's kernel holds robots of up to {MAX_JOINTS} joints; this one has "
                              f"{n}")
        assert scratch_size(n) <= WORK
        self.robot = robot
        self.constraints = constraints
        self.epsilon, self.kp, self.kd = float(epsilon), float(kp), float(kd)
        self.kernel_outputs = n - 1

    @classmethod
    def from_config(cls, config: HZDConfig, *, reference: HZDGait, biped: Robot, **_: object) -> "HZDController":
        """The registry's entry point: the gait's constraints on the model robot ``biped``."""
        return cls(biped, reference.constraints, config.epsilon, config.kp, config.kd)

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python (:func:`~walkctl.controllers.hzd_law.hzd_torque`), the test oracle of the kernel."""
        return hzd_torque(self.robot, self.constraints, q, qd, self.epsilon, self.kp, self.kd)

    def oracle_tolerance(self, t: float, q: Array, qd: Array) -> float:
        """How far the kernel and its oracle may differ at (q, qd), relative to the torque (``walkctl
        check-plugin``): both solve with D and then with A = L D^-1 B, each rounding its own way, so they differ by
        about eps cond(A) cond(D) (measured at most 1.34 times that over 1000 random states of the 4-link's gait,
        differences up to 2.4e-9 where A is nearly singular); 100 times it covers any CPU's rounding."""
        A, _, _ = self.constraints.decoupling(self.robot, q, qd)
        cond = float(np.linalg.cond(A) * np.linalg.cond(np.asarray(self.robot.mass_matrix(q), dtype=float)))
        # where A is singular the law is undefined: no tolerance then (both must say so, or it is a difference)
        return 100.0 * float(np.finfo(float).eps) * cond if np.isfinite(cond) else 0.0

    def data(self) -> Array:
        """K of :func:`hzd_kernel`."""
        vc = self.constraints
        table = np.concatenate((vc.phase.row, np.asarray(vc.H0, dtype=float).ravel(),
                                np.asarray(vc.alpha, dtype=float).ravel()))
        return LAYOUT.pack(n=float(self.robot.n_dof), degree=float(vc.degree), epsilon=self.epsilon, kp=self.kp,
                           kd=self.kd, theta_plus=vc.theta_plus, span=vc.span, table=table)

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`hzd_kernel`, reading the model robot's dynamics."""
        return ControllerKernel(hzd_kernel, self.data(), layout=LAYOUT,
                                dynamics=cast("KernelRobot", self.robot))

    def describe(self) -> Description:
        return {"kind": "hzd", "epsilon": self.epsilon, "kp": self.kp, "kd": self.kd}
