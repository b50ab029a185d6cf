"""The gait NLP of :mod:`.gait_optimization` in CasADi: variables, constraints, cost and IPOPT.

See :mod:`.gait_optimization` for the equations (Westervelt et al. 2007, section 6.6).  This module builds them
on one SX graph of the decision vector and returns the solver with its bounds, and a report function that
evaluates the NLP's own quantities at a point.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

from ..linearization.phase import PhaseVariable
from ..numerics import Array
from ..robots.motors import actuator_limits
from ..robots.planar_biped import PlanarBiped
from .bezier import bezier
from .casadi_model import CasadiModel

if TYPE_CHECKING:
    from casadi import SX
    from casadi import Function as CasadiFunction

    from .gait_optimization import GaitProblem


@dataclass(frozen=True)
class GaitNLP:
    """An IPOPT solver of the gait NLP, its bounds, and ``report(x)`` -> the NLP's quantities at x."""

    solver: "CasadiFunction"
    lbg: Array
    ubg: Array
    lbx: Array
    ubx: Array
    report: Callable[[Array], dict[str, float]]
    names: tuple[str, ...]
    #: x -> (delta^2, V_zd at the nodes): to place the start's sigma- above the potential's hump
    potential: Callable[[Array], tuple[float, Array]]
    #: x -> (alpha (p, M + 1), theta+, theta-) as the NLP has them
    constraints: Callable[[Array], tuple[Array, float, float]]
    #: the number of gait variables [alpha_2..alpha_M, theta-, sigma-] at the start of x (then the slacks)
    n_core: int
    #: the full x from its gait variables
    start: Callable[[Array], Array]


def chebyshev_nodes(N: int) -> tuple[Array, Array]:
    """(s_k, Q): Chebyshev-Gauss-Lobatto points in [0, 1] and the matrix with int_0^{s_k} f ds = Q[k] @ f(s)
    for every polynomial f of degree < N (Q[-1] are the Clenshaw-Curtis weights)."""
    C = np.polynomial.chebyshev
    x = -np.cos(np.pi * np.arange(N) / (N - 1))
    V = C.chebvander(x, N - 1)
    Q = np.empty((N, N))
    for j in range(N):
        coef = np.linalg.solve(V, np.eye(N)[j])
        Q[:, j] = 0.5 * C.chebval(x, C.chebint(coef, lbnd=-1.0))
    return 0.5 * (x + 1.0), Q


#: IPOPT's print level of the iteration table without the per-iteration details
LOG_LEVEL = 5


def build_nlp(ca: ModuleType, model: CasadiModel, robot: PlanarBiped, problem: "GaitProblem",
              phase: PhaseVariable, H0: Array, log: bool = False) -> GaitNLP:
    """The NLP of :mod:`.gait_optimization` for ``robot`` (see there); ``log``: IPOPT's iteration table (iteration,
    objective, constraint and dual infeasibility) on standard output."""
    p, M, N = robot.n_inputs, problem.degree, problem.samples
    m, g = float(robot.total_mass), float(robot.gravity)
    torque_lim, rate_lim = actuator_limits(robot)
    if problem.torque_limit is not None:
        torque_lim = np.full(p, float(problem.torque_limit))
    if problem.rate_limit is not None:
        rate_lim = np.full(p, float(problem.rate_limit))
    mu = float(problem.friction if problem.friction is not None else robot.friction)
    Mmap = np.asarray(robot.motor_map, dtype=float)
    Ma_invT = np.linalg.inv(Mmap[:, list(robot.actuated)].T)
    c = ca.DM(phase.row).T
    H_inv = ca.DM(np.linalg.inv(np.vstack((H0, phase.row))))
    H0dm = ca.DM(H0)
    cot = problem.objective == "cost_of_transport"
    n_core = p * (M - 1) + 2
    X = ca.SX.sym("x", n_core + (2 * p * N if cot else 0))
    free = ca.reshape(X[:p * (M - 1)], p, M - 1)
    theta_m, sigma_m = X[n_core - 2], X[n_core - 1]
    # the cost of transport's |u_i w_i| as P+ + P- with u_i w_i = P+ - P-, P+, P- >= 0 (exact at the optimum)
    slack = ca.reshape(X[n_core:], p, 2 * N) if cot else None
    q_m = H_inv @ ca.vertcat(free[:, -1], theta_m)
    q_p = ca.DM(model.relabel_matrix) @ q_m + ca.DM(model.relabel_offset)
    theta_p = c @ q_p
    span = theta_m - theta_p
    omega = H_inv @ ca.vertcat(M * (free[:, -1] - free[:, -2]) / span, 1.0)
    qd_plus, impulse, lift = model.impact(q_m, omega)
    a0 = H0dm @ q_p
    a1 = a0 + span / M * (H0dm @ qd_plus) / (c @ qd_plus)
    alpha = ca.horzcat(a0, a1, free)
    s_nodes, Q = chebyshev_nodes(N)
    basis = [bezier(np.eye(M + 1), float(s), 2) for s in s_nodes]  # rows: each coefficient's weight
    qs: list[SX] = []
    dqs: list[SX] = []
    ddqs: list[SX] = []
    Is: list[SX] = []
    kappas: list[SX] = []
    Ds: list[SX] = []
    hCs: list[SX] = []
    Gs: list[SX] = []
    for k, s in enumerate(s_nodes):
        b0, b1, b2 = (ca.DM(v) for v in basis[k])
        q = H_inv @ ca.vertcat(alpha @ b0, theta_p + s * span)
        dq = H_inv @ ca.vertcat(alpha @ b1 / span, 1.0)
        ddq = H_inv @ ca.vertcat(alpha @ b2 / (span * span), 0.0)
        D, h, G = model.dynamics(q, dq)
        for store, v in zip((qs, dqs, ddqs, Ds, hCs, Gs), (q, dq, ddq, D, h - G, G)):
            store.append(v)
        Is.append(D[0, :] @ dq)
        kappas.append(-G[0])
    Icol = ca.vertcat(*Is)
    V = -span * (ca.DM(Q) @ (Icol * ca.vertcat(*kappas)))
    D_plus, _, _ = model.dynamics(q_p, qd_plus)
    delta = (D_plus[0, :] @ qd_plus) / Is[-1]
    d2 = delta * delta
    lifted = problem.fixed_point == "lifted"
    zeta_m = 0.5 * sigma_m * sigma_m if lifted else -V[-1] / (1.0 - d2)
    sigma2 = 2.0 * (d2 * zeta_m - V)
    thd = ca.sqrt(ca.fmax(sigma2, 1e-6 * ca.fabs(zeta_m) + 1e-12)) / Icol
    weights = ca.DM(Q[-1])
    names: list[str] = []
    g_list: list[SX] = []
    lb: list[float] = []
    ub: list[float] = []

    def add(name: str, expr: "SX", lo: float, hi: float) -> None:
        size = int(ca.SX(expr).numel())
        names.extend([name] * size)
        g_list.append(ca.vec(expr))
        lb.extend([lo] * size)
        ub.extend([hi] * size)

    u_sq: list[SX] = []
    power: list[SX] = []
    ratios: list[SX] = []
    W = m * g
    P_ref = W * np.sqrt(g * robot.leg_length)
    powers: list[SX] = []
    _, height_m, length, _ = model.kinematics(q_m)
    for k in range(N):
        th = thd[k]
        qd = dqs[k] * th
        thdd = -(th * th * (Ds[k][0, :] @ ddqs[k] + hCs[k][0]) + Gs[k][0]) / Is[k]
        qdd = ddqs[k] * th * th + dqs[k] * thdd
        tau = (Ds[k] @ qdd + th * th * hCs[k] + Gs[k])[list(robot.actuated)]
        u = ca.DM(Ma_invT) @ tau
        w = ca.DM(Mmap) @ qd
        F = model.reaction(qs[k], qd, qdd)
        ratios.append(ca.fabs(F[0]) / F[1])
        u_sq.append(ca.sumsqr(u) / th)
        powers.append(u * w)
        if slack is not None:
            add("power", (u * w - slack[:, k] + slack[:, N + k]) / P_ref, 0.0, 0.0)
            power.append(ca.sum1(slack[:, k] + slack[:, N + k]) / th)
        add("torque", u / ca.DM(np.where(np.isfinite(torque_lim), torque_lim, 1e30)), -1.0, 1.0)
        add("rate", w / ca.DM(np.where(np.isfinite(rate_lim), rate_lim, 1e30)), -1.0, 1.0)
        add("normal_force", F[1] / W, problem.normal_force_min, np.inf)
        add("friction", ca.vertcat(F[0] - mu * F[1], -F[0] - mu * F[1]) / W, -np.inf, 0.0)
        for j, r in enumerate(robot.topology.ranges):
            if r is not None:
                add("range", qs[k][j], r[0] + problem.range_margin, r[1] - problem.range_margin)
        if problem.clearance is not None and 0 < k < N - 1:
            add("foot_height", model.kinematics(qs[k])[1], 0.0, np.inf)
    step_time = span * ca.dot(weights, 1.0 / thd)
    if problem.objective == "torque_squared":
        J = span * ca.dot(weights, ca.vertcat(*u_sq)) / length
        J_ref = W * W * robot.leg_length ** 2 * np.sqrt(robot.leg_length / g) / robot.leg_length
    else:
        J = span * ca.dot(weights, ca.vertcat(*power)) / (W * length)
        J_ref = 1.0
    add("landing_height", height_m, 0.0, 0.0)
    add("step_length", length, 0.05 * robot.leg_length, 2.0 * robot.leg_length)
    add("span", span, 0.05, np.pi)
    if lifted:
        add("fixed_point", (zeta_m * (1.0 - d2) + V[-1]) / (W * robot.leg_length), 0.0, 0.0)
    add("delta", delta, 0.05, np.sqrt(problem.delta2_max))
    add("momentum", sigma2 / (2.0 * zeta_m), problem.momentum_margin, np.inf)
    add("inertia", Icol / (m * robot.leg_length ** 2), 1e-3, np.inf)
    add("impulse", ca.vertcat(impulse[1], impulse[0] - mu * impulse[1], -impulse[0] - mu * impulse[1]),
        -np.inf, np.inf)
    lb[-3:], ub[-3:] = [0.0, -np.inf, -np.inf], [np.inf, 0.0, 0.0]
    add("lift_off", lift[1], 0.0, np.inf)
    add("step_time", step_time, problem.step_time[0], problem.step_time[1])
    if problem.speed is not None:
        add("speed", length - problem.speed * step_time, 0.0, 0.0)
    else:
        add("speed", length - float(problem.step_length or 0.0), 0.0, 0.0)
    if problem.clearance is not None:
        add("clearance", model.kinematics(qs[(N - 1) // 2])[1], problem.clearance, np.inf)
    gvec = ca.vertcat(*g_list)
    opts = {"ipopt.print_level": LOG_LEVEL if log else 0, "print_time": False, "ipopt.tol": problem.tol,
            "ipopt.max_iter": problem.max_iter, "ipopt.sb": "yes"}
    solver = ca.nlpsol("gait", "ipopt", {"x": X, "f": J / J_ref, "g": gvec}, opts)
    peaks = ca.Function("report", [X], [J, step_time, length, d2, zeta_m, ca.mmin(sigma2),
                                        ca.mmax(ca.vertcat(*ratios)), gvec])
    lbx = np.full(X.numel(), -np.inf)
    ubx = np.full(X.numel(), np.inf)
    lbx[n_core - 1] = 1e-3
    lbx[n_core:] = 0.0
    if not lifted:
        lbx[n_core - 1] = ubx[n_core - 1] = 1.0  # unused
    lbg_arr, ubg_arr = np.array(lb), np.array(ub)
    name_arr = np.array(names)

    def report(x: Array) -> dict[str, float]:
        J_, T_, L_, d2_, z_, s2_, fr_, gv = (np.asarray(v, dtype=float).ravel() for v in peaks(x))
        out = {"objective": float(J_[0]), "step_time": float(T_[0]), "step_length": float(L_[0]),
               "delta2": float(d2_[0]), "zeta_star": float(z_[0]), "min_sigma2": float(s2_[0]),
               "friction_ratio": float(fr_[0])}
        for key in ("torque", "rate"):
            out[f"peak_{key}_fraction"] = float(np.max(np.abs(gv[name_arr == key])))
        out["min_normal_force_fraction"] = float(np.min(gv[name_arr == "normal_force"]))
        if "clearance" in names:
            out["clearance"] = float(gv[name_arr == "clearance"][0])
        viol = np.maximum(lbg_arr - gv, gv - ubg_arr)
        out["max_violation"] = float(np.max(viol))
        out["worst_constraint"] = float(np.argmax(viol))
        return out

    zd = ca.Function("zd", [X], [d2, V])
    surface = ca.Function("surface", [X], [alpha, theta_p, theta_m])
    power_fn = ca.Function("power", [X], [ca.vertcat(*powers)])

    def start(core: Array) -> Array:
        """The full decision vector from its first n_core entries: P+, P- from u w there."""
        x = np.concatenate((core, np.zeros(X.numel() - n_core)))
        if cot:
            uw = np.asarray(power_fn(x), dtype=float).reshape((N, p)).T
            x[n_core:] = np.concatenate((np.maximum(uw, 0.0), np.maximum(-uw, 0.0)), axis=1).ravel(order="F")
        return x

    def constraints(x: Array) -> tuple[Array, float, float]:
        a_, tp_, tm_ = surface(x)
        return np.asarray(a_, dtype=float), float(tp_), float(tm_)

    def potential(x: Array) -> tuple[float, Array]:
        d2_, V_ = zd(start(x[:n_core]))
        return float(d2_), np.asarray(V_, dtype=float).ravel()

    return GaitNLP(solver, lbg_arr, ubg_arr, lbx, ubx, report, tuple(names), potential, constraints, n_core, start)
