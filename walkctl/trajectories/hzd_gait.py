"""The ``hzd`` trajectory: a gait of impact-invariant virtual constraints, as a block ``configs/gaits/<name>.yaml``.

A gait block records the outputs :math:`H_0`, the phase row c, the Bézier coefficients alpha (all M + 1 of each
output), the phases :math:`\\theta^\\pm`, the fingerprint of the model robot it was designed on, and how it was
made (``design``: the optimizer's settings, or the construction).  Loading it on a robot
(:func:`tune`) checks, before anything else is computed:

* the fingerprint (a gait is refused for another robot; ``plant:`` mismatch leaves the model robot, so
  robustness sweeps stay valid);
* that alpha_0, alpha_1 are the impact-invariant ones of alpha_2..alpha_M on this robot and that the swing foot
  lands at :math:`\\theta^-` (:meth:`~.virtual_constraints.VirtualConstraints.impact_invariant`, to
  :data:`INVARIANCE_TOLERANCE`);
* that the zero dynamics have a fixed point with momentum over the whole step (:mod:`.zero_dynamics`).

The walk then starts on the periodic orbit (:mod:`.hzd_orbit`) just after an impact, or at ``start_phase`` of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Literal

import numpy as np
from pydantic import Field, model_validator
from scipy.optimize import brentq

from ..exceptions import ConfigError, TuningError
from ..fields import Strict
from ..linearization.phase import PhaseVariable, virtual_leg_phase
from ..numerics import Array, Description
from ..numerics.cache import fingerprint
from ..robots.base import Robot
from ..robots.postures import symmetric_posture
from .hzd_orbit import PeriodicOrbit, periodic_orbit
from .virtual_constraints import VirtualConstraints
from .zero_dynamics import RestrictedMap, ZeroDynamics, gauss_legendre

#: [rad] a stored alpha_0, alpha_1 must equal those impact invariance gives on the robot (measured: 1e-15 for a
#: gait written by walkctl; a file rounded to 12 digits stays within 1e-11)
INVARIANCE_TOLERANCE = 1e-9


class GaitBlock(Strict):
    """A gait of virtual constraints (``configs/gaits/<name>.yaml``)."""

    robot: str = Field(description="the robot block the gait was designed on (its name, for the reader)")
    fingerprint: str = Field(description="walkctl.trajectories.hzd_gait.robot_fingerprint of that robot: a gait is "
                                         "refused for another")
    phase: list[float] = Field(description="the phase row c: theta = c q [rad/rad], one per joint")
    phase_source: str = Field("given", description="how c was obtained (e.g. the virtual-leg angle linearized at "
                                                   "a posture)")
    outputs: list[list[float]] = Field(description="H0, one row per actuated joint: the controlled quantities H0 q")
    alpha: list[list[float]] = Field(description="Bézier coefficients, one row of M + 1 per output [rad]; alpha_0, "
                                                 "alpha_1 must be the impact-invariant ones")
    theta_plus: float = Field(description="the phase just after the impact [rad]")
    theta_minus: float = Field(description="the phase at the impact [rad]")
    description: str = ""
    design: dict[str, object] = Field(default_factory=dict, description="how the gait was made (the optimizer's "
                                      "settings and results, or the construction), recorded, not used")
    source: str = Field("", description="the file the block was read from (set by the experiment loader; empty for "
                                        "a gait given as a mapping), named by its errors")

    @model_validator(mode="after")
    def _rectangular(self) -> "GaitBlock":
        for name in ("outputs", "alpha"):
            rows = getattr(self, name)
            if not rows or any(len(r) != len(rows[0]) for r in rows):
                raise ValueError(f"{name} must be a non-empty table of rows of equal length; got rows of "
                                 f"{[len(r) for r in rows]} values")
        return self


class HZDGaitConfig(Strict):
    """A gait of impact-invariant virtual constraints (hybrid zero dynamics), tracked by the ``hzd`` controller."""

    kind: Literal["hzd"] = "hzd"
    gait: GaitBlock = Field(description="a gait block: the name of a file in gaits/ of a configs directory "
                                        "(without '.yaml'), or the mapping itself")


def robot_fingerprint(robot: Robot) -> str:
    """What identifies a model robot for a gait: its joints, parameter vector and slope."""
    params = getattr(robot, "p_array", None)
    data = {"joints": list(robot.joint_names),
            "parameters": [float(v) for v in np.asarray(params if params is not None else [], dtype=float)],
            "slope": float(getattr(robot, "slope", 0.0))}
    return fingerprint(data)


@dataclass(frozen=True)
class HZDGait:
    """A gait on its robot: constraints, zero dynamics, the restricted map's fixed point and the periodic orbit.

    ``period`` is the orbit's step time [s]; ``t_max`` equals it (the law is state-based: it never reads time).
    """

    robot: Robot
    constraints: VirtualConstraints
    rmap: RestrictedMap
    orbit: PeriodicOrbit
    name: str = ""
    design: Description | None = None

    @property
    def period(self) -> float:
        return self.orbit.period

    @property
    def t_max(self) -> float:
        return self.orbit.period

    @property
    def zero_dynamics(self) -> ZeroDynamics:
        return ZeroDynamics(self.robot, self.constraints)

    def phase_at(self, t: float) -> float:
        """The orbit's phase theta at time t since the impact (0 <= t <= period) [rad]."""
        o, zd = self.orbit, self.zero_dynamics
        if t <= 0.0:
            return float(o.theta[0])
        if t >= o.period:
            return float(o.theta[-1])
        i = int(np.searchsorted(o.t, t)) - 1
        sigma_plus = self._sigma_plus()

        def time(theta: float) -> float:
            return float(o.t[i]) + gauss_legendre(lambda th: zd.inertia(th) / zd.sigma(th, sigma_plus),
                                                  float(o.theta[i]), theta) - t

        return float(brentq(time, float(o.theta[i]), float(o.theta[i + 1]), xtol=1e-14, rtol=1e-14))

    def _sigma_plus(self) -> float:
        return self.zero_dynamics.fixed_point_sigma_plus(self.rmap)

    def full_state(self, t: float | Array) -> Array:
        """(q, qd) on the orbit at time t since the impact (clipped to [0, period]), shape ``t.shape + (2 n,)``.

        The phase at t inverts the orbit's t(theta), a cubic Hermite interpolant of its samples with the exact
        slope dt/dtheta = I/sigma (fourth order), by Newton's method; the state is then on the surface with the
        orbit's momentum sigma(theta) = sqrt(2 (delta^2 zeta* - V_zd(theta))), V_zd interpolated the same way
        (dV/dtheta = -I kappa).  A walk's every sample costs one evaluation of D, not a quadrature; the states are
        within 1e-9 of :meth:`phase_at`'s quadrature (measured 7.8e-10 rad/s on rabbit_075, tested), and exact
        at t = 0 (the walk's start).
        """
        theta_of_t, sigma_of_theta = self._interpolants()
        times = np.asarray(t, dtype=float)
        theta = theta_of_t(np.clip(times.ravel(), 0.0, self.period))
        q, dq, _ = self.constraints.surface_batch(theta)
        inertia = np.asarray(self.zero_dynamics.inertia_batch(theta), dtype=float)
        qd = dq * (sigma_of_theta(theta) / inertia)[:, None]
        return np.hstack((q, qd)).reshape(times.shape + (2 * self.robot.n_dof,))

    def _interpolants(self) -> tuple[Callable[[Array], Array], Callable[[Array], Array]]:
        cached = self.__dict__.get("_interp")
        if cached is not None:
            return cached
        from scipy.interpolate import CubicHermiteSpline

        o, zd = self.orbit, self.zero_dynamics
        inertia = zd.inertia_batch(o.theta)
        sigma = o.sigma
        t_of_theta = CubicHermiteSpline(o.theta, o.t, inertia / sigma) if o.theta[-1] > o.theta[0] else \
            CubicHermiteSpline(o.theta[::-1], o.t[::-1], (inertia / sigma)[::-1])
        v = np.asarray(zd.potential_batch(o.theta), dtype=float)
        dv = -np.asarray(zd.integrand(o.theta), dtype=float)
        v_of_theta = CubicHermiteSpline(*((o.theta, v, dv) if o.theta[-1] > o.theta[0] else
                                          (o.theta[::-1], v[::-1], dv[::-1])))
        top = 0.5 * sigma[0] * sigma[0]  # delta^2 zeta*: zeta just after the impact
        sign = math.copysign(1.0, float(sigma[0]))

        def theta_of_t(t: Array) -> Array:
            theta = np.interp(t, o.t, o.theta)
            for _ in range(4):  # Newton on t(theta) = t; the linear guess is within 1e-6 rad
                theta = theta - (t_of_theta(theta) - t) / t_of_theta(theta, 1)
            return np.asarray(theta, dtype=float)

        def sigma_of_theta(theta: Array) -> Array:
            return np.asarray(sign * np.sqrt(np.maximum(2.0 * (top - v_of_theta(theta)), 0.0)), dtype=float)

        self.__dict__["_interp"] = (theta_of_t, sigma_of_theta)
        return theta_of_t, sigma_of_theta

    def __getstate__(self) -> dict[str, object]:
        state = dict(self.__dict__)
        state.pop("_interp", None)  # closures: rebuilt on the first use after unpickling
        return state

    def landing_error(self) -> float:
        """The swing foot's height at theta- [m]."""
        return float(self.robot.swing_foot_height(self.constraints.surface(self.constraints.theta_minus)[0]))

    def describe(self) -> Description:
        o, r = self.orbit, self.rmap
        return {"kind": "hzd", "gait": self.name, "degree": self.constraints.degree,
                "theta_plus": self.constraints.theta_plus, "theta_minus": self.constraints.theta_minus,
                "delta2": r.delta2, "zeta_star": r.zeta_star, "v_minus": r.v_minus, "v_max": r.v_max,
                "step_time": o.period, "step_length": step_length(self.robot, self.constraints),
                "design": dict(self.design or {})}


def step_length(robot: Robot, vc: VirtualConstraints) -> float:
    """The distance between the feet at the impact [m]."""
    return float(robot.swing_foot_forward(vc.surface(vc.theta_minus)[0]))


def constraints_of(block: GaitBlock, robot: Robot, origin: str = "the gait") -> VirtualConstraints:
    """The block's virtual constraints on ``robot``, checked (module docstring).

    Raises
    ------
    ConfigError
        Another robot's gait, shapes that do not fit the robot, or coefficients that are not impact invariant,
        naming the block's file (``source``) and field.
    """
    n = robot.n_dof
    origin = block.source or origin
    here = robot_fingerprint(robot)
    if block.fingerprint != here:
        raise ConfigError(f"{origin}: field 'fingerprint': the gait was designed on another robot (fingerprint "
                          f"{block.fingerprint}, this robot's {here}; it names the robot block {block.robot!r}). A gait "
                          f"is valid only on the model robot it was designed on; design one for this robot "
                          f"(walkctl optimize-gait).")
    H0, alpha = np.asarray(block.outputs, dtype=float), np.asarray(block.alpha, dtype=float)
    for field_name, ok, want, got in (
            ("phase", len(block.phase) == n, f"{n} entries (one per joint)", f"{len(block.phase)}"),
            ("outputs", H0.shape == (n - 1, n), f"{n - 1} rows of {n}", f"{list(H0.shape)}"),
            ("alpha", alpha.shape[0] == n - 1 and alpha.shape[1] >= 4,
             f"{n - 1} rows of at least 4 coefficients (degree 3 or more)", f"{list(alpha.shape)}")):
        if not ok:
            raise ConfigError(f"{origin}: field '{field_name}' must have {want} on this robot; got {got}.")
    phase = PhaseVariable(tuple(block.phase), block.phase_source)
    try:
        vc = VirtualConstraints.impact_invariant(robot, H0, phase, alpha[:, 2:], block.theta_minus, search=0.05)
    except ValueError as exc:
        raise ConfigError(f"{origin}: fields 'phase', 'outputs', 'alpha': {exc}.") from None
    gap = max(float(np.max(np.abs(vc.alpha - alpha))), abs(vc.theta_minus - block.theta_minus),
              abs(vc.theta_plus - block.theta_plus))
    if gap > INVARIANCE_TOLERANCE:
        raise ConfigError(f"{origin}: fields 'alpha', 'theta_plus', 'theta_minus': alpha_0, alpha_1 and theta+- "
                          f"differ by {gap:.3g} from the impact-invariant ones of alpha_2..alpha_M on this robot "
                          f"(accepted: {INVARIANCE_TOLERANCE:g}); the file was changed, or written for another model.")
    return vc


def gait(robot: Robot, vc: VirtualConstraints, name: str = "", design: Description | None = None) -> HZDGait:
    """The gait of ``vc`` on ``robot`` with its fixed point and orbit; TuningError when it has none."""
    zd = ZeroDynamics(robot, vc)
    rmap = zd.restricted_map()
    if not rmap.exists:
        raise TuningError(f"the gait {name!r} has no periodic orbit on this robot: delta^2 = {rmap.delta2:.4g}, "
                          f"V_zd(theta-) = {rmap.v_minus:.4g} (kg m^2/s)^2, max V_zd = {rmap.v_max:.4g}; a fixed point "
                          f"needs delta^2 < 1 and delta^2 zeta* > max V_zd (docs/hzd.md)")
    return HZDGait(robot, vc, rmap, periodic_orbit(robot, vc, zero_dynamics=zd, restricted=rmap), name, design)


def tune(config: HZDGaitConfig, *, robot: Robot, **_: object) -> HZDGait:
    """A gait of impact-invariant virtual constraints (hybrid zero dynamics), checked on the model ``robot``.

    The registry's entry point; TuningError for another robot's gait, coefficients that are not impact invariant,
    or zero dynamics without a fixed point (module docstring).
    """
    block = config.gait
    vc = constraints_of(block, robot, "the gait (trajectory.gait)")
    return gait(robot, vc, Path(block.source).stem if block.source else block.description, block.design)


def gait_block(robot: Robot, robot_name: str, vc: VirtualConstraints, description: str = "",
               design: Description | None = None) -> GaitBlock:
    """The block that records ``vc`` on ``robot`` (the inverse of :func:`constraints_of`)."""
    return GaitBlock(robot=robot_name, fingerprint=robot_fingerprint(robot), phase=list(vc.phase.c),
                     phase_source=vc.phase.source, outputs=np.asarray(vc.H0, dtype=float).tolist(),
                     alpha=np.asarray(vc.alpha, dtype=float).tolist(), theta_plus=vc.theta_plus,
                     theta_minus=vc.theta_minus, description=description, design=dict(design or {}))


def blend_constraints(robot: Robot, step_length: float = 0.3, degree: int = 5, knee_bend: float = 0.5
                      ) -> VirtualConstraints:
    """A gait that is not designed: alpha_2..alpha_M on the straight line between the symmetric step's end postures,
    the swing knee (the 4th joint, where there is one) bent by ``knee_bend`` [rad] at mid-step, alpha_0 and
    alpha_1 by impact invariance; the outputs are the actuated joints, the phase the virtual-leg angle at
    mid-step.  The starting point of a design, and the gait of the identity checks."""
    q0, qT = symmetric_posture(robot, step_length)
    phase = virtual_leg_phase(robot, 0.5 * (q0 + qT))
    H0 = np.eye(robot.n_dof)[1:]
    ks = np.arange(2, degree + 1)
    free = np.array([H0 @ (q0 + k / degree * (qT - q0)) for k in ks]).T
    if robot.n_dof >= 4:
        free[2] += knee_bend * np.sin(np.pi * ks / degree)
    return VirtualConstraints.impact_invariant(robot, H0, phase, free, phase(qT))
