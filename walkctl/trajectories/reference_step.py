"""A reference step generated in the linearized coordinates (4.2) / (5.1).

The reference Acrobot obeys :math:`\\dot\\xi_4 = w_{ref}(t) = a + b t`, so
xi2, xi3 and xi4 are polynomials in t and only xi1 needs the model.  The
step is integrated in (q, qd) with the torque
:math:`\\tau_{ref} = (w_{ref} - \\beta)/\\alpha` (the thesis prints
``(beta - w)/alpha`` in section 4.1; the sign follows from (3.30)), at tight
tolerance, and tabulated on a uniform grid for cheap evaluation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import solve_ivp

from ..exceptions import SingularityError
from ..linearization.acrobot_xi import AcrobotLinearization, NearSingularEvent
from ..numerics import Array, Description
from ..numerics.interpolation import UniformCubic
from ..robots.base import GeneralizedAcrobot

if TYPE_CHECKING:
    from scipy.integrate._ivp.ivp import OdeResult

_COLUMNS = ("xi1", "mu1", "mu3", "q1", "q2", "qd1", "qd2", "tau", "mu2")


class ReferenceStep:
    """One reference step of period T, defined on ``[0, t_max]``.

    Parameters
    ----------
    robot : GeneralizedAcrobot
    q0, qd0 : ndarray, shape (2,)
        Initial state of the step.
    period : float
        Step time T [s].
    w_coeffs : (float, float)
        ``(a, b)`` of ``w_ref(t) = a + b t``; zero for the pseudo-passive step.
    horizon : float
        The step is tabulated up to ``horizon * T`` (earlier if it reaches the
        singular set), so that a late impact still has a reference.
    samples : int
        Grid points of the table.
    meta : dict
        Design parameters, stored in result files.
    """

    def __init__(self, robot: GeneralizedAcrobot, q0: Array, qd0: Array, period: float, *,
                 w_coeffs: tuple[float, float] = (0.0, 0.0),
                 horizon: float = 1.6, samples: int = 2001, rtol: float = 1e-12, atol: float = 1e-12,
                 meta: Description | None = None):
        self.robot = robot
        self.lin = AcrobotLinearization(robot)
        self.period = float(period)
        self.w_coeffs = (float(w_coeffs[0]), float(w_coeffs[1]))
        self.meta = dict(meta or {})
        self._q0 = np.array(q0, dtype=float)
        self._qd0 = np.array(qd0, dtype=float)
        self.xi0 = self.lin.xi(self._q0, self._qd0)
        sol = integrate_reference(self.lin, self._q0, self._qd0, self.w_coeffs, horizon * self.period, rtol, atol)
        self.t_max = float(sol.t[-1])
        if self.t_max < self.period:
            raise SingularityError(
                f"the reference reaches the singular set of the linearization at t = {self.t_max:.4g} s, "
                f"before the step time T = {self.period:.4g} s")
        t = np.linspace(0.0, self.t_max, samples)
        x = sol.sol(t).T
        table = np.empty((samples, len(_COLUMNS)))
        for i, (ti, xi) in enumerate(zip(t, x)):
            m1, m2, m3 = self.lin.mu_factors(xi[:2])
            xi_all = self.lin._xi_alpha_beta(*xi)
            table[i] = (xi_all[0], m1 * xi_all[1], m3 * xi_all[1], *xi, (self._w(ti) - xi_all[5]) / xi_all[4], m2)
        self._table = UniformCubic(t, table)
        self._dense = sol.sol

    # ----------------------------------------------------------- polynomials
    def _w(self, t: float) -> float:
        return self.w_coeffs[0] + self.w_coeffs[1] * t

    def _poly(self, t: Array) -> tuple[Array, Array, Array]:
        """xi2, xi3, xi4 at t (exact polynomials)."""
        _, x2, x3, x4 = self.xi0
        a, b = self.w_coeffs
        xi4 = x4 + a * t + b * t**2 / 2
        xi3 = x3 + x4 * t + a * t**2 / 2 + b * t**3 / 6
        xi2 = x2 + x3 * t + x4 * t**2 / 2 + a * t**3 / 6 + b * t**4 / 24
        return xi2, xi3, xi4

    # ------------------------------------------------------------ interface
    def initial_state(self) -> tuple[Array, Array]:
        return self._q0.copy(), self._qd0.copy()

    def q(self, t: float | Array) -> Array:
        return self._table(t)[..., 3:5]

    def qd(self, t: float | Array) -> Array:
        return self._table(t)[..., 5:7]

    def state(self, t: float | Array) -> Array:
        """(q1, q2, qd1, qd2) from the integrator's dense output, shape t.shape + (4,)."""
        return np.moveaxis(self._dense(np.clip(t, 0.0, self.t_max)), 0, -1)

    def full_state(self, t: float | Array) -> Array:
        """The state of the simulated robot, shape ``t.shape + (2 n,)``: for the 4-link the knees
        follow their constraints (:meth:`~walkctl.linearization.embedding.EmbeddedAcrobot.lift_state`)."""
        return self.robot.lift_state(self.state(t))

    def xi(self, t: float | Array) -> Array:
        t = np.asarray(t, dtype=float)
        xi2, xi3, xi4 = self._poly(t)
        return np.stack((self._table(t)[..., 0], xi2, xi3, xi4), axis=-1)

    def w(self, t: float | Array) -> Array:
        return self.w_coeffs[0] + self.w_coeffs[1] * np.asarray(t, dtype=float)

    def tau(self, t: float | Array) -> Array:
        """The reference input tau_ref = (w_ref - beta) / alpha at the hip [N m], shape t.shape + (1,)."""
        return self._table(t)[..., 7:8]

    def tau_ref(self, t: float | Array) -> Array:
        """Alias of :meth:`tau` (the name the thesis and walkctl's texts give the reference input)."""
        return self.tau(t)

    def mu(self, t: float | Array) -> Array:
        """(mu1, mu2, mu3) of (5.5)-(5.7), shape t.shape + (3,)."""
        t = np.asarray(t, dtype=float)
        tab = self._table(t)
        return np.stack((tab[..., 1], tab[..., 8], tab[..., 2]), axis=-1)

    def mu3_dot(self, t: float | Array) -> Array:
        """d mu3/dt, exact through the reference model (:mod:`.derivatives`)."""
        return self.mu_derivatives(t, 1)[..., 2, 1]

    def mu_derivatives(self, t: float | Array, order: int = 4) -> Array:
        """d^k mu_i/dt^k for k = 0..order, shape ``t.shape + (3, order + 1)``.

        Results are memoised per time grid: several designs ask for the same one.
        """
        from .derivatives import mu_derivatives

        key = (order, np.asarray(t, dtype=float).tobytes(), np.shape(t))
        cache = self.__dict__.setdefault("_mu_cache", {})
        if key not in cache:
            if len(cache) > 16:
                cache.clear()
            cache[key] = mu_derivatives(self, t, order)
        return cache[key].copy()

    def controller_terms(self, t: float) -> tuple[float, float, float, float, float, float]:
        """(xi1, xi2, xi3, xi4, w, mu3) at one time: what a tracking law needs per call."""
        _, x2, x3, x4 = self.xi0
        a, b = self.w_coeffs
        tt = t * t
        xi4 = x4 + a * t + b * tt / 2
        xi3 = x3 + x4 * t + a * tt / 2 + b * tt * t / 6
        xi2 = x2 + x3 * t + x4 * tt / 2 + a * tt * t / 6 + b * tt * tt / 24
        return self._table.scalar(t, 0), xi2, xi3, xi4, a + b * t, self._table.scalar(t, 2)

    def landing_error(self) -> float:
        """Swing-foot height at t = T [m]; zero for a tuned step."""
        return self.robot.swing_foot_height(self.state(self.period)[:2])

    def describe(self) -> Description:
        return {**self.meta, "period": self.period, "w_coeffs": list(self.w_coeffs),
                "q0": self._q0.tolist(), "qd0": self._qd0.tolist(), "xi0": self.xi0.tolist(),
                "t_max": self.t_max, "landing_error": self.landing_error()}


def integrate_reference(lin: AcrobotLinearization, q0: Array, qd0: Array, w_coeffs: tuple[float, float],
                        t_end: float, rtol: float, atol: float) -> OdeResult:
    """Integrate the reference model with tau_ref = (w_ref - beta)/alpha.

    Stops early, at the event, where the step meets the singular set.
    """
    robot = lin.robot
    a, b = w_coeffs

    def rhs(t: float, x: Array) -> list[float]:
        r = lin._xi_alpha_beta(x[0], x[1], x[2], x[3])
        tau = (a + b * t - r[5]) / r[4]
        qdd1, qdd2 = robot.reduced_acceleration(x[0], x[1], x[2], x[3], tau)
        return [x[2], x[3], qdd1, qdd2]

    x0 = np.concatenate((q0, qd0))
    sol = solve_ivp(rhs, (0.0, t_end), x0, method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                    events=NearSingularEvent(lin))
    if sol.status == -1 and (sol.sol is None or len(sol.t) < 2):
        raise SingularityError(f"reference integration failed: {sol.message}")
    # a failure past the step (the extrapolated knee constraints of the 4-link) only shortens the
    # table; ReferenceStep insists on reaching T
    return sol
