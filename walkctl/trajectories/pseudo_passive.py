"""Pseudo-passive reference step of section 4.1.1.

Design, with the symmetric posture of :func:`symmetric_posture`:

* xi1(0), xi3(0) from q(0) by (3.32); xi1(T), xi3(T) from q(T);
* w_ref = 0, so xi3 is linear in t and xi4 = (xi3(T) - xi3(0)) / T is constant:
  the centre of mass moves forward at constant speed, since xi3 = g M x_c
  (`NOTES.md` item 3);
* xi2(0) is tuned by a bracketing root finder (Brent) so that
  xi1(T) = p(q(T)); with xi3(T) matched too, q(T) is the landing posture and
  the swing foot touches the ground exactly at T.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import brentq

from ..exceptions import SingularityError, TuningError
from ..linearization.acrobot_xi import AcrobotLinearization
from ..robots.acrobot import Acrobot
from .reference_step import ReferenceStep, integrate_reference, symmetric_posture


class PseudoPassiveReference:
    """Namespace of the pseudo-passive design; :meth:`tune` returns a :class:`ReferenceStep`."""

    @staticmethod
    def initial_state(robot: Acrobot, step_length: float, step_time: float, xi2_0: float):
        """(q0, qd0) of the step with the given xi2(0)."""
        lin = AcrobotLinearization(robot)
        q0, qT = symmetric_posture(robot, step_length)
        xi3_0, xi3_T = lin.xi(q0, np.zeros(2))[2], lin.xi(qT, np.zeros(2))[2]
        xi4 = (xi3_T - xi3_0) / step_time
        lin.check_regular(q0)
        qd0 = np.linalg.solve(lin.phi2(q0), np.array([xi2_0, xi4]))
        return q0, qd0

    @classmethod
    def tune(cls, robot: Acrobot, step_length: float = 0.5, step_time: float = 0.7,
             xi2_bracket: tuple[float, float] | None = None, root_tolerance: float = 1e-13,
             rtol: float = 1e-12, atol: float = 1e-12, horizon: float = 1.6, samples: int = 2001,
             xi2_0: float | None = None) -> ReferenceStep:
        """Tune xi2(0) and build the reference step.

        Parameters
        ----------
        robot : Acrobot
        step_length, step_time : float
            D [m] and T [s].
        xi2_bracket : (float, float), optional
            Interval searched for xi2(0); by default one is found by expanding
            around the estimate from the mean of xi1' = xi2/d11 over the step.
        xi2_0 : float, optional
            Skip the tuning and use this value (a reference reloaded from a file).

        Raises
        ------
        TuningError
            If no sign change of the landing residual is bracketed.
        """
        lin = AcrobotLinearization(robot)
        q0, qT = symmetric_posture(robot, step_length)
        p_target = lin.p(qT)
        meta: dict[str, Any] = {"kind": "pseudo_passive", "step_length": step_length, "step_time": step_time}

        def residual(x2: float) -> float:
            qa, qda = cls.initial_state(robot, step_length, step_time, x2)
            try:
                sol = integrate_reference(lin, qa, qda, (0.0, 0.0), step_time, rtol, atol)
            except SingularityError:
                return math.nan
            if sol.t[-1] < step_time:
                return math.nan  # met the singular set
            return lin.p(sol.y[:2, -1]) - p_target

        if xi2_0 is None:
            lo, hi, f_lo, f_hi, searched = _bracket(residual, _estimate(lin, robot, q0, qT, step_time), xi2_bracket)
            if lo is None:
                raise TuningError(
                    f"pseudo-passive tuning (D = {step_length} m, T = {step_time} s): no sign change of the "
                    f"landing residual xi1(T) - p(q(T)) was bracketed for xi2(0) in [{searched[0]:.6g}, "
                    f"{searched[1]:.6g}] kg m^2/s (residuals at the ends: {f_lo:.3g}, {f_hi:.3g}; NaN means the "
                    f"step met the singular set of the linearization). Try a longer step_time or a shorter "
                    f"step_length, or give trajectory.xi2_bracket explicitly.")
            xi2_0 = brentq(residual, lo, hi, xtol=root_tolerance, rtol=4 * np.finfo(float).eps, maxiter=200)
            meta["xi2_bracket"] = [lo, hi]
        meta["xi2_0"] = float(xi2_0)
        qa, qda = cls.initial_state(robot, step_length, step_time, xi2_0)
        ref = ReferenceStep(robot, qa, qda, step_time, horizon=horizon, samples=samples, rtol=rtol, atol=atol,
                            meta=meta)
        ref.meta["landing_residual_xi1"] = float(residual(xi2_0))
        return ref


def _estimate(lin: AcrobotLinearization, robot: Acrobot, q0, qT, T: float) -> float:
    """xi2(0) from mean(xi1') = mean(xi2)/mean(d11) and the polynomial xi2(t)."""
    t1, t2, t3 = robot.theta[:3]
    d11_mean = np.mean([t1 + t2 + 2 * t3 * math.cos(x) for x in np.linspace(q0[1], qT[1], 9)])
    x3_0, x3_T = lin.xi(q0, np.zeros(2))[2], lin.xi(qT, np.zeros(2))[2]
    x4 = (x3_T - x3_0) / T
    mean_xi2 = d11_mean * (lin.p(qT) - lin.p(q0)) / T
    return float(mean_xi2 - x3_0 * T / 2 - x4 * T**2 / 6)


def _bracket(f, estimate: float, given: tuple[float, float] | None):
    """A sign-changing interval (lo, hi) of f, searched outward from the estimate."""
    if given is not None:
        lo, hi = sorted(given)
        f_lo, f_hi = f(lo), f(hi)
        ok = np.isfinite(f_lo) and np.isfinite(f_hi) and f_lo * f_hi <= 0
        return (lo, hi, f_lo, f_hi, (lo, hi)) if ok else (None, None, f_lo, f_hi, (lo, hi))
    scale = max(abs(estimate), 1e-3)
    grid = [estimate + scale * k for k in (0.0, 0.1, -0.1, 0.25, -0.25, 0.5, -0.5, 1.0, -0.75, 2.0, -0.9, 4.0)]
    values = {x: f(x) for x in grid}
    xs = sorted(values)
    for a, b in zip(xs, xs[1:]):
        fa, fb = values[a], values[b]
        if np.isfinite(fa) and np.isfinite(fb) and fa * fb <= 0:
            return a, b, fa, fb, (xs[0], xs[-1])
    return None, None, values[xs[0]], values[xs[-1]], (xs[0], xs[-1])
