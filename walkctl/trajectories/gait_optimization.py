"""Optimal impact-invariant HZD gaits: the Bézier coefficients and the step that minimize effort per distance.

The formulation of Westervelt et al. (2007, chapter 6, section 6.6): since the gait is impact invariant
(:meth:`.VirtualConstraints.impact_invariant`), its periodic orbit follows in closed form from the coefficients,
so no ODE is transcribed.  Decision variables: the free coefficients :math:`\\alpha_2..\\alpha_M` (p x (M - 1)),
the end phase :math:`\\theta^-` and the fixed point's pre-impact momentum :math:`\\sigma^-` (a variable, with the
fixed-point equation as a constraint, instead of :math:`\\zeta^* = -V_{zd}(\\theta^-)/(1 - \\delta^2)`: the
closed form is singular where :math:`\\delta^2 \\to 1` and undefined at the infeasible default start, the lifted
one is smooth everywhere; measured in ``docs/gait-optimization.md``).  In CasADi (:mod:`.casadi_model`, exact derivatives):

- :math:`q^- = H^{-1}[\\alpha_M; \\theta^-]`, :math:`q^+ = R q^- + r`, :math:`\\theta^+ = c\\,q^+`,
  :math:`\\omega^- = H^{-1}[M(\\alpha_M - \\alpha_{M-1})/\\Delta\\theta; 1]`,
  :math:`\\dot q^+ = \\Delta_{imp}(q^-)\\omega^-` (a linear solve), :math:`\\alpha_0 = H_0 q^+`,
  :math:`\\alpha_1 = \\alpha_0 + \\frac{\\Delta\\theta}{M}H_0\\dot q^+/(c\\,\\dot q^+)`;
- at N Chebyshev-Gauss-Lobatto phases :math:`s_k = (1 - \\cos(\\pi k/(N - 1)))/2` (N odd, so s = 1/2 is one):
  q, q', q'' on the surface; :math:`I = D_{1\\cdot}q'`, :math:`\\kappa = -G_1`;
  :math:`V_{zd}(s_k) = -\\Delta\\theta\\sum_j Q_{kj}I_j\\kappa_j` with Q the spectral integration matrix
  (exact for polynomials of degree N - 1);
- :math:`\\delta = D_{1\\cdot}(q^+)\\dot q^+ / I(\\theta^-)`, the fixed point
  :math:`\\zeta^-(1 - \\delta^2) + V_{zd}(\\theta^-) = 0` with :math:`\\zeta^- = (\\sigma^-)^2/2`,
  :math:`\\sigma^2(\\theta) = 2(\\delta^2\\zeta^- - V_{zd}(\\theta))`, :math:`\\dot\\theta = \\sigma/I`,
  :math:`\\ddot\\theta = -(\\dot\\theta^2 (D_{1\\cdot}q'' + C_1(q, q')q') + G_1)/I` (the unactuated row of
  :math:`D\\ddot q + C\\dot q + G = B\\tau`), :math:`\\tau` its other rows, the motors' torques
  :math:`u = M_a^{-T}\\tau` and rates :math:`M\\dot q`, the ground force from Newton for the whole robot;
- step time :math:`T = \\Delta\\theta\\int_0^1 ds/\\dot\\theta`, step length L the landing foot's distance, and
  the cost :math:`J = \\frac{1}{L}\\int_0^T |u|^2 dt` (``torque_squared``) or the cost of transport
  :math:`\\frac{1}{m g L}\\int_0^T\\sum_i|u_i\\omega_i|\\,dt` (``cost_of_transport``; the
  power :math:`u_i\\omega_i = P^+ - P^-` with slack variables :math:`P^\\pm \\ge 0` at every node, the cost their sum,
  which is exact at the optimum; a smoothed |x| did not converge at small smoothing, measured).

Constraints: the landing foot's height 0 at :math:`q^-` and ahead; :math:`L/T` = speed (or L given); T in range;
:math:`|u|`, :math:`|M\\dot q|` within the table's limits, joint ranges, normal force above a margin and
:math:`|F_T| \\le \\mu F_N` at every node, the impact's impulse in the cone and the old stance foot lifting;
swing foot above the ground inside the step and ``clearance`` at s = 1/2 (both dropped with ``clearance=None``,
for a biped without knees, whose foot must pass the ground); :math:`\\delta^2 \\le` ``delta2_max``
(stability), :math:`\\sigma^2(\\theta) \\ge` ``momentum_margin`` :math:`\\cdot 2\\zeta^-` everywhere (the momentum
never vanishes: :math:`\\delta^2\\zeta^* > \\max V_{zd}`), I > 0 (the phase is monotone).

Nothing of the optimizer's numbers is trusted: :func:`verify` re-computes the solution's walk with walkctl's own
:class:`.ZeroDynamics` and :func:`.periodic_orbit`.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from ..linearization.phase import PhaseVariable, virtual_leg_phase
from ..numerics import Array
from ..robots.planar_biped import PlanarBiped
from ..robots.postures import symmetric_posture
from .casadi_model import CasadiModel, casadi_model, require_casadi
from .gait_nlp import GaitNLP, build_nlp
from .hzd_orbit import orbit_numbers
from .virtual_constraints import VirtualConstraints

OBJECTIVES = ("torque_squared", "cost_of_transport")


@dataclass(frozen=True)
class GaitProblem:
    """What the optimal gait must satisfy; limits left as None are the robot table's.

    Attributes
    ----------
    speed : float or None
        Average speed L/T [m/s] (None: ``step_length`` instead).
    step_length : float or None
        L [m], used when ``speed`` is None.
    step_time : (float, float)
        Range of the step's duration T [s].
    degree : int
        M, the Bézier degree (M - 1 free coefficients per output).
    torque_limit, rate_limit : float or None
        Every motor's peak torque [N m] and rate [rad/s]; None: the table's ``actuators``.
    friction : float or None
        mu for |F_T| <= mu F_N over the step and at the impact; None: the table's.
    clearance : float or None
        Least swing-foot height at mid-step (s = 1/2) [m]; None: no clearance constraint at all (a biped without
        knees cannot lift its foot past the stance leg).
    samples : int
        N, odd, Chebyshev-Gauss-Lobatto phases.
    objective : str
        ``torque_squared`` or ``cost_of_transport``.
    range_margin : float
        The joint ranges are narrowed by this much at the nodes [rad], so that they hold between them too.
    normal_force_min : float
        Least normal force, as a fraction of the weight m g [1].
    momentum_margin : float
        sigma^2(theta) >= this times sigma-^2 over the step [1].
    delta2_max : float
        Upper bound of delta^2 [1] (the fixed point's contraction per step).
    seed, perturbation : int or None, float
        A start perturbed by ``perturbation`` rad (normal, seeded) from the default initial guess.
    fixed_point : str
        ``lifted`` (sigma- a variable, the fixed-point equation a constraint) or ``closed_form``
        (zeta* = -V_zd(theta-)/(1 - delta^2), sigma- fixed); see the module docstring.
    tol, max_iter : float, int
        IPOPT's tolerance and iteration limit.
    """

    speed: float | None = 0.75
    step_length: float | None = None
    step_time: tuple[float, float] = (0.25, 0.75)
    degree: int = 5
    torque_limit: float | None = None
    rate_limit: float | None = None
    friction: float | None = None
    clearance: float | None = 0.10
    samples: int = 31
    objective: str = "torque_squared"
    range_margin: float = 0.002
    normal_force_min: float = 0.05
    momentum_margin: float = 0.05
    delta2_max: float = 0.99
    seed: int | None = None
    perturbation: float = 0.1
    fixed_point: str = "lifted"
    tol: float = 1e-8
    max_iter: int = 500

    def __post_init__(self) -> None:
        if (self.speed is None) == (self.step_length is None):
            raise ValueError("give exactly one of speed and step_length")
        for name in ("speed", "step_length", "torque_limit", "rate_limit", "friction"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be a positive number, got {value}")
        if self.clearance is not None and not math.isfinite(self.clearance):
            raise ValueError(f"clearance must be a number of metres or None, got {self.clearance}")
        if self.objective not in OBJECTIVES:
            raise ValueError(f"objective {self.objective!r}: one of {', '.join(OBJECTIVES)}")
        if self.fixed_point not in ("lifted", "closed_form"):
            raise ValueError(f"fixed_point {self.fixed_point!r}: lifted or closed_form")
        if self.samples < 5 or self.samples % 2 == 0:
            raise ValueError("samples must be odd and at least 5 (s = 1/2 is a node)")
        if self.degree < 3:
            raise ValueError("degree must be at least 3")
        if not 0.0 < self.step_time[0] < self.step_time[1]:
            raise ValueError("step_time must be (min, max) with 0 < min < max")


@dataclass(frozen=True)
class GaitSolution:
    """The optimal gait and what the optimizer says of it (see :func:`verify` for walkctl's own numbers).

    Attributes
    ----------
    constraints : VirtualConstraints
        The gait, built by walkctl's :meth:`.VirtualConstraints.impact_invariant` from the optimal free
        coefficients.
    objective : float
        J at the optimum (units of the problem's objective).
    step_time, step_length, speed : float
        T [s], L [m], L/T [m/s] (the NLP's).
    delta2, zeta_star : float
        The NLP's delta^2 and zeta* [(kg m^2/s)^2].
    success, status, iterations : bool, str, int
        IPOPT's verdict.
    timings : dict
        Seconds: ``model`` (sympy), ``conversion`` (to CasADi), ``nlp_build`` (graph and nlpsol), ``ipopt``.
    values : dict
        The NLP's peaks at its nodes: torque, rate, friction ratio, least normal force, clearance.
    settings : dict
        The problem, as a dict.
    x : ndarray
        The decision vector [alpha_2..alpha_M (column-major), theta-, sigma-] (then, for the cost of transport,
        the power slacks P+, P-).
    """

    constraints: VirtualConstraints
    objective: float
    step_time: float
    step_length: float
    speed: float
    delta2: float
    zeta_star: float
    success: bool
    status: str
    iterations: int
    timings: dict[str, float]
    values: dict[str, float]
    settings: dict[str, object]
    x: Array = field(repr=False)


def gait_outputs(robot: PlanarBiped) -> Array:
    """H0: every actuated joint's coordinate, shape (n - 1, n)."""
    return np.eye(robot.n_dof)[list(robot.actuated)]


def _swing_bend(robot: PlanarBiped) -> Array:
    """A unit bend of the swing leg's joints below the hip (the knee), toward their range's larger side."""
    topo = robot.topology
    names = list(robot.joint_names)
    foot = next(k for _, k, tip in topo.points if tip and _ == "swing_foot")
    bend = np.zeros(robot.n_dof)
    k = foot
    while topo.segments[k].joint != "hip" and topo.segments[k].parent >= 0:
        j = names.index(topo.segments[k].joint)
        lo, hi = topo.ranges[j] or (-1.0, 1.0)
        bend[j] = 1.0 if hi >= -lo else -1.0
        k = topo.segments[k].parent
    return bend


def initial_guess(robot: PlanarBiped, problem: GaitProblem) -> tuple[PhaseVariable, Array, float, float]:
    """(phase, free (p, M - 1), theta- guess, sigma- guess) from the table and the requested speed alone.

    The step time is the middle of the range, the step length speed x time (at most 0.8 leg lengths); the free
    coefficients lie on the straight line between the symmetric step's end postures, the swing knee bent by
    0.5 rad sin(pi s); sigma- = I(theta-) Delta theta / T.  Seeded perturbations add normal noise of
    ``perturbation`` rad to the coefficients and a relative one to sigma-.
    """
    T0 = 0.5 * (problem.step_time[0] + problem.step_time[1])
    L0 = float(problem.step_length or 0.0) if problem.speed is None else problem.speed * T0
    L0 = min(L0, 0.8 * robot.leg_length)
    q0, qT = symmetric_posture(robot, L0)
    phase = virtual_leg_phase(robot, 0.5 * (q0 + qT))
    H0 = gait_outputs(robot)
    M = problem.degree
    ks = np.arange(2, M + 1)
    bend = H0 @ _swing_bend(robot)
    free = np.array([H0 @ (q0 + k / M * (qT - q0)) + 0.5 * math.sin(math.pi * k / M) * bend for k in ks]).T
    span = phase(qT) - phase(q0)
    D = np.asarray(robot.mass_matrix(qT), dtype=float)
    H_inv = np.linalg.inv(np.vstack((H0, phase.row)))
    omega = H_inv @ np.append(M * (free[:, -1] - free[:, -2]) / span, 1.0)
    sigma = float(D[0] @ omega) * span / T0
    if problem.seed is not None:
        rng = np.random.default_rng(problem.seed)
        free = free + problem.perturbation * rng.standard_normal(free.shape)
        sigma *= 1.0 + problem.perturbation * float(rng.standard_normal())
    return phase, free, phase(qT), sigma


def optimize_gait(robot: PlanarBiped, problem: GaitProblem | None = None, initial: Array | None = None,
                  model: CasadiModel | None = None, log: bool = False) -> GaitSolution:
    """Solve the gait NLP of the module docstring with IPOPT.

    Parameters
    ----------
    robot : PlanarBiped
        A table robot whose every joint but the stance pivot is actuated.
    problem : GaitProblem, optional
    initial : ndarray, optional
        A decision vector to start from (e.g. a previous :attr:`GaitSolution.x`); default
        :func:`initial_guess`.
    model : CasadiModel, optional
        A converted model to reuse (its timings are then reported as 0).
    log : bool
        IPOPT's iteration table on standard output (iteration, objective, constraint violation).

    Raises
    ------
    ImportError
        CasADi is missing (``pip install 'walkctl[opt]'``).
    """
    ca = require_casadi()
    problem = problem or GaitProblem()
    timings: dict[str, float] = {}
    if model is None:
        model = casadi_model(robot)
        timings.update(model.timings)
    else:
        timings.update(model=0.0, conversion=0.0)
    phase, free0, theta0, sigma0 = initial_guess(robot, problem)
    t0 = time.perf_counter()
    nlp = build_nlp(ca, model, robot, problem, phase, gait_outputs(robot), log)
    timings["nlp_build"] = time.perf_counter() - t0
    if initial is None:
        x0 = np.concatenate((free0.ravel(order="F"), [theta0, sigma0]))
        # sigma- from the speed alone may not carry the momentum over the potential's hump: raise it until
        # delta^2 zeta- - max V_zd is the guessed zeta- again
        d2, V = nlp.potential(x0)
        zeta = 0.5 * sigma0 * sigma0
        lifted = math.sqrt(2.0 * max(zeta, (float(np.max(V)) + zeta) / max(d2, 0.05)))
        x0[-1] = lifted if problem.fixed_point == "lifted" else 1.0
        x0 = nlp.start(x0)
    else:
        x0 = np.asarray(initial, dtype=float)
        x0 = nlp.start(x0[:nlp.n_core]) if x0.size != len(nlp.lbx) else x0
    t0 = time.perf_counter()
    sol = nlp.solver(x0=x0, lbg=nlp.lbg, ubg=nlp.ubg, lbx=nlp.lbx, ubx=nlp.ubx)
    timings["ipopt"] = time.perf_counter() - t0
    stats = nlp.solver.stats()
    x = np.asarray(sol["x"], dtype=float).ravel()
    rep = nlp.report(x)
    p = robot.n_inputs
    free = x[:nlp.n_core - 2].reshape((p, problem.degree - 1), order="F")
    alpha, theta_p, theta_m = nlp.constraints(x)
    try:  # walkctl's own construction from the free coefficients: what every downstream use will rebuild
        vc = VirtualConstraints.impact_invariant(robot, gait_outputs(robot), phase, free, theta_m, search=0.05)
    except ValueError:  # a failed solve can end where the foot does not land: keep the NLP's coefficients
        vc = VirtualConstraints(gait_outputs(robot), phase, alpha, theta_p, theta_m)
    rep["alpha_difference"] = float(np.max(np.abs(vc.alpha - alpha)))
    settings = {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(problem).items()}
    return GaitSolution(vc, rep["objective"], rep["step_time"], rep["step_length"],
                        rep["step_length"] / rep["step_time"], rep["delta2"], rep["zeta_star"],
                        bool(stats["success"]), str(stats["return_status"]), int(stats["iter_count"]), timings,
                        {k: v for k, v in rep.items()}, settings, x)


def verify(robot: PlanarBiped, solution: GaitSolution, samples: int = 401) -> dict[str, float]:
    """The solution's walk by walkctl's own numerics (:func:`.orbit_numbers`: :class:`.ZeroDynamics` and
    :func:`.periodic_orbit`), never the optimizer's: delta^2, zeta*, the existence/stability flags (1/0), the
    period, step length and speed, the largest motor torque and rate, the friction ratio, the least normal force,
    the clearance at s = 1/2, the least swing-foot height inside the step, the least margin to a joint range, and
    both objectives."""
    return orbit_numbers(robot, solution.constraints, samples)


__all__ = ["GaitProblem", "GaitSolution", "GaitNLP", "CasadiModel", "casadi_model", "optimize_gait", "initial_guess",
           "verify", "gait_outputs"]
