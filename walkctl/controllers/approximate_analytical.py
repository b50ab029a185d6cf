"""Approximate analytical design, Theorem 5.5.1 (section 5.5), registered as ``approximate_analytical``.

With :math:`\\psi_{1,2,3}(q^r)` of (5.46) (so that mu_i = psi_i along the reference, up to the
factor xi2), the coordinates are

.. math::
    \\eta_5 = e_1 - \\psi_3\\,\\frac{(\\xi_2^r + e_2)^2 - (\\xi_2^r)^2}{2}\\quad (5.48),\\qquad
    \\eta_6 = \\psi_1(\\xi_2^r + e_2)e_1 + \\psi_2 e_2 - \\psi_3 e_2\\dot\\xi_2^r
              - \\dot\\psi_3\\,\\frac{(\\xi_2^r + e_2)^2 - (\\xi_2^r)^2}{2}\\quad (5.51),

and :math:`\\eta_7 = \\dot\\eta_6`, :math:`\\eta_8 = \\dot\\eta_7`, :math:`\\mu = \\dot\\eta_8`, the derivatives
taken along the full nonlinear error dynamics (5.3), in which
:math:`\\dot e_1 = \\xi_2/d_{11}(q_2) - \\xi_2^r/d_{11}(q_2^r)` exactly.  The thesis leaves eta7, eta8
and mu out "for shortness" (``docs/thesis-corrections.md``, (5.55)-(5.56)); here they are computed exactly, not
truncated, by Taylor-mode differentiation: eta6 is evaluated on the jets of the
plant and the reference at the current time, and its Taylor coefficients are eta7,
eta8/2 and mu/6.  mu is affine in the torque, :math:`\\mu = a + b\\tau`, so the law
(5.42) :math:`\\mu = k_1\\eta_5 + k_2\\eta_6 + k_3\\eta_7 + k_4\\eta_8` gives
:math:`\\tau = (k\\cdot\\eta - a)/b`.  The reference's psi_i and their derivatives are
tabulated on a grid (exact, through the reference model) and interpolated.
Then (5.41): :math:`\\dot\\eta_5 = \\eta_6 + o(e)`, :math:`\\dot\\eta_6 = \\eta_7`, :math:`\\dot\\eta_7 = \\eta_8`,
:math:`\\dot\\eta_8 = \\mu`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from ..exceptions import SingularityError
from ..fields import Strict
from ..linearization.acrobot_xi import AcrobotLinearization
from ..linearization.kernels import xi_alpha_beta
from ..numerics import Description
from ..numerics.interpolation import UniformCubic
from ..numerics.jets import Jet, cos, sin
from ..numerics.jit import compiled, entry_point
from ..numerics.kernel_data import Layout, Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from ..numerics.kernels import spline_data, spline_scalar
from ..robots.base import Array, GeneralizedAcrobot
from ..trajectories.derivatives import state_jets
from ..trajectories.kernels import AT as REF
from ..trajectories.kernels import reference_terms
from .error_dynamics import mu_summary
from .law import KernelTorque
from .tilde_analytical import chain_gains

if TYPE_CHECKING:
    from ..trajectories.reference_step import ReferenceStep

_FACT = [1.0, 1.0, 2.0, 6.0, 24.0]


class ApproximateAnalyticalConfig(Strict):
    """Theorem 5.5.1 (section 5.5): eta5..eta8 and mu, the chain (5.41) stabilized by (5.42)."""

    kind: Literal["approximate_analytical"] = "approximate_analytical"
    poles: tuple[float, float, float, float] = Field(
        (-8.0, -9.0, -10.0, -11.0), description="poles of the chain (5.43) [1/s]. Source: project choice, like "
        "extended_analytical", json_schema_extra={"units": "1/s", "source": "project choice"})
    samples: int = Field(201, ge=21, le=100001, description="grid points of the tabulated reference functions")


def reference_psi_table(reference: ReferenceStep, samples: int) -> tuple[Array, Array]:
    """Grid and columns psi1^(0..3), psi2^(0..3), psi3^(0..4) along the reference."""
    robot = reference.robot
    t = np.linspace(0.0, reference.t_max, samples)
    rows = []
    for ti in t:
        q1, q2, _, _ = state_jets(reference, float(ti), 4)
        p1, p2, p3 = robot.mu_factor_terms(q1, q2, sin, cos)
        rows.append(np.concatenate((p1.derivatives()[:4], p2.derivatives()[:4], p3.derivatives()[:5])))
    return t, np.array(rows)


#: K of :func:`approximate_analytical_kernel`
LAYOUT = controller_layout(
    Slot("k", 4, "1/s^4 .. 1/s", "the chain gains (k1..k4) of (5.42)"),
    Slot("psi", None, "-", "spline table of psi1^(0..3), psi2^(0..3), psi3^(0..4) along the reference "
                           "(reference_psi_table)"))
AT = LAYOUT.at
#: the kernel's scratch: the Taylor coefficients of each jet of :meth:`ApproximateAnalyticalController.coordinates`
WORK_LAYOUT = Layout("work", (
    Slot("p1", 4, "-", "psi1 jet"),
    Slot("p2", 4, "-", "psi2 jet"),
    Slot("p3", 4, "-", "psi3 jet"),
    Slot("p3d", 4, "-", "psi3 prime jet"),
    Slot("xi2r", 4, "-", "xi2r jet"),
    Slot("xi3r", 4, "-", "xi3r jet"),
    Slot("dj", 3, "-", "dj jet"),
    Slot("one3", 3, "-", "one3 jet"),
    Slot("psi2", 3, "-", "psi2 jet"),
    Slot("d11j", 3, "-", "d11j jet"),
    Slot("xi2j", 4, "-", "xi2j jet"),
    Slot("qa", 3, "-", "qa jet"),
    Slot("qb", 3, "-", "qb jet"),
    Slot("e1", 4, "-", "e1 jet"),
    Slot("e2", 4, "-", "e2 jet"),
    Slot("s", 4, "-", "s jet"),
    Slot("t1", 4, "-", "t1 jet"),
    Slot("t2", 4, "-", "t2 jet"),
    Slot("half", 4, "-", "half jet"),
    Slot("eta6", 4, "-", "eta6 jet"),
    Slot("a", 4, "-", "a jet"),
    Slot("c", 4, "-", "c jet"),
))
W = WORK_LAYOUT.at


@compiled
def _jmul(a, b, out):  # noqa: ANN001, ANN202 - numba types
    """Truncated product of two jets of the same length."""
    n = a.size
    for k in range(n):
        s = 0.0
        for j in range(k + 1):
            s += a[j] * b[k - j]
        out[k] = s


@compiled
def _jdiv(a, b, out):  # noqa: ANN001, ANN202 - numba types
    """Truncated quotient a / b (Jet.__truediv__)."""
    n = a.size
    for k in range(n):
        s = a[k]
        for j in range(k):
            s -= out[j] * b[k - j]
        out[k] = s / b[0]


@compiled
def _eta(t, x1, x2, x3, x4, alpha, beta, tau, d11, d12, h1, h2, det, dd11, ddd11, qd2, K, R,  # noqa: ANN001, ANN202
         work):  # noqa: ANN001
    """(eta5, eta6, eta7, eta8, mu) for the torque tau: ApproximateAnalyticalController.coordinates."""
    r1, xi2, xi3, xi4, w, _ = reference_terms(R, t)
    b = R[REF.w + 1]  # b of w_ref = a + b t
    off = AT.psi
    # reference jets of order 3: psi1, psi2, psi3, psi3' from the table rows (derivatives / k!)
    fact = (1.0, 1.0, 2.0, 6.0)
    p1 = work[W.p1:W.p1 + 4]
    p2 = work[W.p2:W.p2 + 4]
    p3 = work[W.p3:W.p3 + 4]
    p3d = work[W.p3d:W.p3d + 4]
    for k in range(4):
        inv = 1.0 / fact[k]
        p1[k] = spline_scalar(K, off, t, k) * inv
        p2[k] = spline_scalar(K, off, t, 4 + k) * inv
        p3[k] = spline_scalar(K, off, t, 8 + k) * inv
        p3d[k] = spline_scalar(K, off, t, 9 + k) * inv
    xi2r = work[W.xi2r:W.xi2r + 4]
    xi2r[0], xi2r[1], xi2r[2], xi2r[3] = xi2, xi3, xi4 / 2, w / 6
    xi3r = work[W.xi3r:W.xi3r + 4]
    xi3r[0], xi3r[1], xi3r[2], xi3r[3] = xi3, xi4, w / 2, b / 6
    # d11 along q2(t) = q2 + qd2 t + (qdd2/2) t^2, to order 2 (1/psi2 of the jets of the Python law)
    qdd2 = (d11 * (tau - h2) - d12 * (-h1)) / det
    dj = work[W.dj:W.dj + 3]
    dj[0] = d11
    dj[1] = dd11 * qd2
    dj[2] = dd11 * (qdd2 / 2) + 0.5 * ddd11 * qd2 * qd2
    one3 = work[W.one3:W.one3 + 3]
    one3[0], one3[1], one3[2] = 1.0, 0.0, 0.0
    psi2 = work[W.psi2:W.psi2 + 3]
    _jdiv(one3, dj, psi2)
    d11j = work[W.d11j:W.d11j + 3]
    _jdiv(one3, psi2, d11j)
    xi2j = work[W.xi2j:W.xi2j + 4]
    xi2j[0], xi2j[1], xi2j[2], xi2j[3] = x2, x3, x4 / 2, (alpha * tau + beta) / 6
    # e1' = xi2/d11 - xi2r psi2 (order 2), e1 its primitive with e1(t) = x1 - r1
    qa = work[W.qa:W.qa + 3]
    _jdiv(xi2j[:3], d11j, qa)
    qb = work[W.qb:W.qb + 3]
    _jmul(xi2r[:3], p2[:3], qb)
    e1 = work[W.e1:W.e1 + 4]
    e1[0] = x1 - r1
    for k in range(3):
        e1[k + 1] = (qa[k] - qb[k]) / (k + 1)
    e2 = work[W.e2:W.e2 + 4]
    s = work[W.s:W.s + 4]
    for k in range(4):
        e2[k] = xi2j[k] - xi2r[k]
        s[k] = xi2r[k] + e2[k]
    t1 = work[W.t1:W.t1 + 4]
    t2 = work[W.t2:W.t2 + 4]
    half = work[W.half:W.half + 4]
    _jmul(s, s, t1)
    _jmul(xi2r, xi2r, t2)
    for k in range(4):
        half[k] = (t1[k] - t2[k]) * 0.5
    eta6 = work[W.eta6:W.eta6 + 4]
    a = work[W.a:W.a + 4]
    c = work[W.c:W.c + 4]
    _jmul(p1, s, a)
    _jmul(a, e1, c)  # p1 s e1
    for k in range(4):
        eta6[k] = c[k]
    _jmul(p2, e2, a)
    for k in range(4):
        eta6[k] += a[k]
    _jmul(p3, e2, a)
    _jmul(a, xi3r, c)
    for k in range(4):
        eta6[k] -= c[k]
    _jmul(p3d, half, a)
    for k in range(4):
        eta6[k] -= a[k]
    eta5 = e1[0] - p3[0] * half[0]
    return eta5, eta6[0], eta6[1], 2 * eta6[2], 6 * eta6[3]


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def approximate_analytical_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types
    """Theorem 5.5.1: mu = k . eta with mu affine in tau; K = (k1..k4, the psi table)."""
    x1, x2, x3, x4, alpha, beta, d11 = xi_alpha_beta(g, C, q[0], q[1], qd[0], qd[1])
    d12, d22, h1, h2, dd11 = g[1], g[2], g[4], g[5], g[3]
    m = int(C[0])
    ddd11 = g[10 + 3 * m]
    det = d11 * d22 - d12 * d12
    e5, e6, e7, e8, mu0 = _eta(t, x1, x2, x3, x4, alpha, beta, 0.0, d11, d12, h1, h2, det, dd11, ddd11, qd[1], K, R,
                               work)
    _, _, _, _, mu1 = _eta(t, x1, x2, x3, x4, alpha, beta, 1.0, d11, d12, h1, h2, det, dd11, ddd11, qd[1], K, R, work)
    b = mu1 - mu0
    if b == 0.0 or not math.isfinite(b):
        out[0] = math.nan
        return
    k = AT.k
    out[0] = ((K[k] * e5 + K[k + 1] * e6 + K[k + 2] * e7 + K[k + 3] * e8) - mu0) / b


class ApproximateAnalyticalController(KernelTorque):
    """Theorem 5.5.1 tracking law (registered as ``approximate_analytical``).

    Its kernel and its Jet oracle agree to :attr:`oracle_tolerance`: the law divides by
    d mu/d tau = mu(tau = 1) - mu(tau = 0), two evaluations of mu that cancel at states far from the reference,
    amplifying the rounding of either by |mu|/|d mu/d tau| (measured over 1000 random states of
    ``walkctl check-plugin`` on each shipped gait: at most 1.2e-8 relative, on the 4-link at a state needing
    3.7e7 N m, where eps |mu|/|d mu/d tau| = 6.9e-9; 1e-10 is met by 99.6 % of the states).

    Parameters
    ----------
    poles : sequence of 4 floats
        Poles of the chain (5.43) [1/s]; k = (k1..k4) by ``control.acker``.
    samples : int
        Grid points of the tabulated reference functions.
    """

    #: the agreement of kernel and oracle that the cancellation above allows (``walkctl check-plugin``)
    oracle_tolerance = 1e-7

    @classmethod
    def from_config(cls, config: ApproximateAnalyticalConfig, *, robot: GeneralizedAcrobot, reference: ReferenceStep,
                    **_: object) -> "ApproximateAnalyticalController":
        """The registry's entry point: the design on the generalized Acrobot ``robot`` for ``reference``."""
        return cls(robot, reference, config.poles, config.samples)

    def __init__(self, robot: GeneralizedAcrobot, reference: ReferenceStep, poles: tuple[float, float, float, float],
                 samples: int):
        self.robot = robot
        self.reference = reference
        self.lin = AcrobotLinearization(robot)
        self.poles = np.asarray(poles, dtype=float)
        self.k = chain_gains(self.poles)
        t, table = reference_psi_table(reference, samples)
        self._psi = UniformCubic(t, table)
        self.mu = mu_summary(reference)

    # --------------------------------------------------------------- jets
    def _reference_jets(self, t: float) -> tuple[Jet, Jet, Jet, Jet, Jet, Jet, float]:
        """psi1, psi2, psi3 (order 3), psi3' (order 3), xi2r, xi3r (order 3) and xi1r at t."""
        row = self._psi(t)
        inv = 1.0 / np.array(_FACT)
        p1 = Jet(row[0:4] * inv[:4])
        p2 = Jet(row[4:8] * inv[:4])
        p3 = Jet(row[8:12] * inv[:4])
        p3d = Jet(row[9:13] * inv[:4])
        xi1, xi2, xi3, xi4, w, _ = self.reference.controller_terms(t)
        b = self.reference.w_coeffs[1]
        xi2r = Jet([xi2, xi3, xi4 / 2, w / 6])
        xi3r = Jet([xi3, xi4, w / 2, b / 6])
        return p1, p2, p3, p3d, xi2r, xi3r, xi1

    def coordinates(self, t: float, q: Array, qd: Array, tau: float,
                    reference_jets: tuple[Jet, Jet, Jet, Jet, Jet, Jet, float] | None = None) -> tuple[Array, float]:
        """(eta5, eta6, eta7, eta8) and mu at one instant, for a torque tau.

        ``reference_jets`` (from :meth:`_reference_jets`) saves their evaluation when the
        same instant is evaluated for several torques.
        """
        p1, p2, p3, p3d, xi2r, xi3r, r1 = reference_jets or self._reference_jets(t)
        x1, x2, x3, x4, alpha, beta, _ = self.lin._xi_alpha_beta(q[0], q[1], qd[0], qd[1])
        qdd1, qdd2 = self.robot.reduced_acceleration(q[0], q[1], qd[0], qd[1], tau)
        q2 = Jet([q[1], qd[1], qdd2 / 2])
        d11 = 1.0 / self.robot.mu_factor_terms(q[0], q2, sin, cos)[1]
        xi2 = Jet([x2, x3, x4 / 2, (alpha * tau + beta) / 6])
        # d11 of the reference along q2r(t): 1/d11 = psi2
        e1_dot = xi2.truncate(2) / d11 - xi2r.truncate(2) * p2.truncate(2)
        e1 = e1_dot.integral(x1 - r1)
        e2 = xi2 - xi2r
        s = xi2r + e2
        half = (s * s - xi2r * xi2r) * 0.5
        eta6 = p1 * s * e1 + p2 * e2 - p3 * e2 * xi3r - p3d * half
        eta5 = e1.c[0] - p3.c[0] * half.c[0]
        c = eta6.c
        return np.array([eta5, c[0], c[1], 2 * c[2]]), 6 * c[3]

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python, on :class:`~walkctl.numerics.jets.Jet` (the test oracle of
        :func:`approximate_analytical_kernel`; no engine calls it)."""
        ref = self._reference_jets(t)
        eta0, mu0 = self.coordinates(t, q, qd, 0.0, ref)
        _, mu1 = self.coordinates(t, q, qd, 1.0, ref)
        b = mu1 - mu0
        if b == 0.0 or not math.isfinite(b):
            raise SingularityError(f"Theorem 5.5.1: d mu/d tau = {b} at t = {t:.4g}; the law is undefined")
        return np.array([(float(self.k @ eta0) - mu0) / b])

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`approximate_analytical_kernel` with its gains and the psi table."""
        return ControllerKernel(approximate_analytical_kernel, LAYOUT.pack(k=self.k, psi=spline_data(self._psi)),
                                reference=self.reference, model=self.robot, layout=LAYOUT)

    def describe(self) -> Description:
        return {"kind": "approximate_analytical", "poles": self.poles.tolist(), "gains": self.k.tolist(),
                **self.mu.as_dict()}
