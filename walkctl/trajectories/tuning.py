"""Tuning xi2(0) so that a reference step lands at exactly t = T (sections 4.1.1, 4.2.1).

A design maps a candidate xi2(0) to the step's initial velocities and its
``w_ref = a + b t``.  With xi3(T) matched by construction, the landing
residual ``xi1(T) - p(q(T))`` vanishes exactly when q(T) is the landing
posture; Brent's method finds its root in a bracket searched outward from an
estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np
from scipy.optimize import brentq

from ..exceptions import SingularityError, TuningError
from ..linearization.acrobot_xi import AcrobotLinearization
from ..numerics import Array
from .gait import StepDesignConfig, clearance, embed_step
from .reference_step import ReferenceStep, integrate_reference

if TYPE_CHECKING:
    from ..robots.base import GeneralizedAcrobot, Robot

#: a tuned step ending farther than this [rad] from the landing posture matched (xi1, xi3) on a wrong branch
WRONG_POSTURE = 1e-6

#: maps xi2(0) to (qd(0), (a, b))
Design = Callable[[float], tuple[Array, tuple[float, float]]]


@dataclass(frozen=True)
class StepGeometry:
    """Postures and linearized positions of a symmetric step of length D and time T on a generalized Acrobot."""

    robot: GeneralizedAcrobot
    step_length: float
    step_time: float

    @property
    def lin(self) -> AcrobotLinearization:
        return AcrobotLinearization(self.robot)

    @property
    def postures(self) -> tuple[Array, Array]:
        return self.robot.symmetric_posture(self.step_length)

    def xi3(self) -> tuple[float, float]:
        """xi3 at the start and at the end of the step (xi3 = g M x_c)."""
        q0, qT = self.postures
        z = np.zeros(2)
        return float(self.lin.xi(q0, z)[2]), float(self.lin.xi(qT, z)[2])

    def velocities(self, xi2_0: float, xi4_0: float) -> Array:
        """qd(0) = Phi_2(q(0))^{-1} (xi2(0), xi4(0)), (4.7)."""
        q0, _ = self.postures
        self.lin.check_regular(q0)
        return np.linalg.solve(self.lin.phi2(q0), np.array([xi2_0, xi4_0]))


def tune_gait(config: StepDesignConfig, robot: Robot, design: Callable[[StepGeometry], Design], *,
              cyclic: bool, xi2_0: float | None = None) -> ReferenceStep:
    """Embed the generalized Acrobot of ``robot`` for the configured step, tune xi2(0) for ``design``,
    and, with ``require_clearance``, reject a step whose swing foot scuffs."""
    kind = getattr(config, "kind", "gait")
    model = embed_step(robot, config.step_length, config.constraints, cyclic=cyclic,
                       constraint_poles=config.constraint_poles)
    geometry = StepGeometry(model, config.step_length, config.step_time)
    ref = tune_step(geometry, design(geometry), kind=kind, xi2_bracket=config.xi2_bracket,
                    root_tolerance=config.root_tolerance, rtol=config.rtol, atol=config.atol, horizon=config.horizon,
                    samples=config.samples, xi2_0=xi2_0)
    c = clearance(ref)
    if config.require_clearance and not c["interior_min_foot"] > 0:
        raise TuningError(
            f"{kind} (D = {config.step_length} m, T = {config.step_time} s): the swing foot scuffs, reaching "
            f"{c['interior_min_foot'] * 100:.3g} cm at t = {c['interior_min_foot_time']:.3g} s before touch-down. "
            f"Bend the swing leg more at mid-step (trajectory.constraints.<joint>.bend) or shorten the step.")
    ref.meta.update({"constraints": {k: v.model_dump() for k, v in config.constraints.items()},
                     "embedding": model.describe(), **c})
    return ref


def tune_step(geometry: StepGeometry, design: Design, *, kind: str, xi2_bracket: tuple[float, float] | None,
              root_tolerance: float, rtol: float, atol: float, horizon: float, samples: int,
              xi2_0: float | None = None) -> ReferenceStep:
    """Tune xi2(0) for ``design`` (unless given) and build the reference step.

    Raises
    ------
    TuningError
        If no sign change of the landing residual is bracketed.
    """
    robot, T = geometry.robot, geometry.step_time
    lin = geometry.lin
    q0, qT = geometry.postures
    p_target = lin.p(qT)

    def residual(x2: float) -> float:
        try:
            qd0, w = design(x2)
            sol = integrate_reference(lin, q0, qd0, w, T, rtol, atol)
        except (SingularityError, np.linalg.LinAlgError):
            return math.nan
        if sol.t[-1] < T:
            return math.nan  # met the singular set
        return lin.p(sol.y[:2, -1]) - p_target

    meta: dict = {"kind": kind, "step_length": geometry.step_length, "step_time": T}
    if xi2_0 is None:
        lo, hi, f_lo, f_hi, searched = _bracket(residual, _estimate(geometry, design), xi2_bracket)
        if lo is None:
            raise TuningError(
                f"{kind} tuning (D = {geometry.step_length} m, T = {T} s): no sign change of the landing residual "
                f"xi1(T) - p(q(T)) was bracketed for xi2(0) in [{searched[0]:.6g}, {searched[1]:.6g}] kg m^2/s "
                f"(residuals at the ends: {f_lo:.3g}, {f_hi:.3g}; NaN means the step met the singular set of the "
                f"linearization). Try a longer step_time or a shorter step_length, or give trajectory.xi2_bracket "
                f"explicitly.")
        xi2_0 = brentq(residual, lo, hi, xtol=root_tolerance, rtol=4 * np.finfo(float).eps, maxiter=200)
        meta["xi2_bracket"] = [lo, hi]
    qd0, w = design(xi2_0)
    meta["xi2_0"] = float(xi2_0)
    ref = ReferenceStep(robot, q0, qd0, T, w_coeffs=w, horizon=horizon, samples=samples, rtol=rtol, atol=atol,
                        meta=meta)
    end = ref.state(T)[:2]
    if np.max(np.abs(end - qT)) > WRONG_POSTURE:
        # (xi1, xi3) = (p, s)(q) is invertible only locally: the 4-link with folding knees can meet them elsewhere
        raise TuningError(
            f"{kind} tuning (D = {geometry.step_length} m, T = {T} s): xi2(0) = {xi2_0:.6g} matches xi1(T) and "
            f"xi3(T) at q(T) = ({end[0]:.4g}, {end[1]:.4g}) rad, not at the landing posture ({qT[0]:.4g}, "
            f"{qT[1]:.4g}) rad: a spurious root. Give trajectory.xi2_bracket around the intended step.")
    ref.meta["landing_residual_xi1"] = float(residual(xi2_0))
    return ref


def _estimate(geometry: StepGeometry, design: Design) -> float:
    """xi2(0) from mean(xi1') ~ mean(xi2)/mean(d11), with the polynomial xi2(t) of the pseudo-passive step."""
    q0, qT = geometry.postures
    T = geometry.step_time
    d11_mean = np.mean([geometry.robot.phi_terms(q0[0], x)[0] for x in np.linspace(q0[1], qT[1], 9)])
    x3_0, x3_T = geometry.xi3()
    x4 = (x3_T - x3_0) / T
    mean_xi2 = d11_mean * (geometry.lin.p(qT) - geometry.lin.p(q0)) / T
    return float(mean_xi2 - x3_0 * T / 2 - x4 * T**2 / 6)


def _bracket(f: Callable[[float], float], estimate: float, given: tuple[float, float] | None):
    """A sign-changing interval (lo, hi) of f: the given one, or searched outward from the estimate."""
    if given is not None:
        lo, hi = sorted(given)
        f_lo, f_hi = f(lo), f(hi)
        ok = np.isfinite(f_lo) and np.isfinite(f_hi) and f_lo * f_hi <= 0
        return (lo, hi, f_lo, f_hi, (lo, hi)) if ok else (None, None, f_lo, f_hi, (lo, hi))
    scale = max(abs(estimate), 1e-3)
    values: dict[float, float] = {}
    for k in (0.0, 0.1, -0.1, 0.25, -0.25, 0.5, -0.5, 1.0, -0.75, 2.0, -0.9, 4.0):
        x = estimate + scale * k
        values[x] = f(x)
        xs = sorted(values)
        for a, b in zip(xs, xs[1:]):
            fa, fb = values[a], values[b]
            if np.isfinite(fa) and np.isfinite(fb) and fa * fb <= 0:
                return a, b, fa, fb, (xs[0], xs[-1])
    xs = sorted(values)
    return None, None, values[xs[0]], values[xs[-1]], (xs[0], xs[-1])
