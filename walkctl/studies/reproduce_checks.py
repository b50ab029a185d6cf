"""Identities the reproduction report measures on an experiment's robot and gait (``check: identity``).

Each check takes a loaded experiment and returns named numbers; the manifest
(``experiments/thesis/*.yaml``) says which number is judged and how. They are
the invariants the test suite asserts, measured and reported with their values:

* ``energy_zero_torque``: relative drift of the energy of the swing phase with
  zero torque over 0.8 s (DOP853, rtol 1e-12): the Euler-Lagrange model (2.7);
* ``impact_momentum``: relative change of the angular momentum about the
  landing foot through the impact (2.36), and after the relabeling (2.37)-(2.38);
* ``relabeling``: distance between the joints' positions before the relabeling
  and after it, mirrored onto the new stance foot [m];
* ``cyclic_reference``: |impact map of the reference state at T - its state at
  0| (the multi-step design (4.2.1) repeats through the impact) and the
  swing-foot height at T [m];
* ``involutivity``: (3.8): whether Delta_1 is involutive (1/0), the residual of
  its bracket, the error of the corrected coefficient of [g, [f, g]], and
  whether Delta_2 is (it is not: the relative degree is 3, not 4);
* ``theorem_531``: whether (5.19)-(5.20) hold for the experiment's controller
  (1/0), each of them and the Hurwitz condition too, with M_2 and the margin of (5.20);
* ``collocated``: Spong's collocated linearization (3.16)-(3.17) applied at random
  states near the walking posture with random v: the largest error of q2'' = v and
  of q1'' = J v + R, relative to |v| + |R| (``error`` the larger), from the model's accelerations;
* ``lmi_recheck``: the largest eigenvalue of the LMI's closed loop over the
  polytope's vertices (negative: the design holds);
* ``analytic_test``: the spectral radius of the analytic test (7.5)-(7.10) with
  the saltation term and without it (as printed), next to the numeric Poincaré
  map's.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable, cast

import numpy as np

if TYPE_CHECKING:
    from ..controllers.analytical import AnalyticalController
    from ..io.experiment import LoadedExperiment
    from ..robots.planar_biped import PlanarBiped

Check = Callable[[Any], dict[str, float]]


def _robot(loaded: LoadedExperiment) -> PlanarBiped:
    from ..experiment.build import build_robot

    return cast("PlanarBiped", build_robot(loaded))  # the identities read the table's topology


def energy_zero_torque(loaded: LoadedExperiment) -> dict[str, float]:
    from scipy.integrate import solve_ivp

    robot = _robot(loaded)
    n, zero = robot.n_dof, np.zeros(robot.n_inputs)
    x0 = np.concatenate((robot.topology.upright + 0.2, np.full(n, 0.6)))
    x0[1] -= 0.6
    sol = solve_ivp(lambda t, x: np.concatenate((x[n:], robot.acceleration(x[:n], x[n:], zero))), (0, 0.8), x0,
                    method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    energies = np.array([robot.energy(x[:n], x[n:]) for x in sol.sol(np.linspace(0, 0.8, 200)).T])
    return {"relative_drift": float(np.max(np.abs(energies - energies[0])) / np.max(np.abs(energies)))}


def _landing_state(loaded: LoadedExperiment) -> tuple[Any, np.ndarray, np.ndarray]:
    from ..experiment.build import build

    built = build(loaded)
    x = built.reference.full_state(built.reference.period)
    n = len(x) // 2
    return built.robot, x[:n], x[n:]


def impact_momentum(loaded: LoadedExperiment) -> dict[str, float]:
    robot, q, qd = _landing_state(loaded)
    foot = robot.swing_foot_position(q)
    before = robot.tree.angular_momentum(q, qd, about=foot)
    qde, _ = robot.impact(q, qd)
    n = robot.n_dof
    after = robot.tree.angular_momentum(q, qde[:n], about=foot, base_velocity=qde[n:])
    q_new, qd_new = robot.impact_map(q, qd)
    relabeled = robot.tree.angular_momentum(q_new, qd_new, about=np.zeros(2))
    scale = max(abs(before), 1e-12)
    return {"impact": abs(after - before) / scale, "relabeled": abs(relabeled - before) / scale}


def relabeling(loaded: LoadedExperiment) -> dict[str, float]:
    robot, q, qd = _landing_state(loaded)
    names = list(robot.point_names)
    old = robot.joint_positions(q)
    q_new, _ = robot.relabel(q, qd)
    new = robot.joint_positions(q_new) + old[names.index("swing_foot")]
    swap = max(float(np.abs(new[0] - old[names.index("swing_foot")]).max()),
               float(np.abs(new[names.index("swing_foot")] - old[0]).max()))
    return {"feet_swap_error": swap}


def cyclic_reference(loaded: LoadedExperiment) -> dict[str, float]:
    from ..experiment.build import build

    built = build(loaded)
    ref, robot = built.reference, built.robot
    xT = ref.full_state(ref.period)
    n = len(xT) // 2
    q_plus, qd_plus = robot.impact_map(xT[:n], xT[n:])
    x0 = ref.full_state(0.0)
    return {"impact_map_error": float(np.abs(np.concatenate((q_plus, qd_plus)) - x0).max()),
            "landing_height": abs(float(ref.landing_error()))}


def involutivity(loaded: LoadedExperiment) -> dict[str, float]:
    from ..linearization.involutivity import check_involutivity

    rep = check_involutivity(_robot(loaded), 20, 0)
    return {"delta1_involutive": float(rep.delta1_involutive), "bracket_residual": rep.bracket_residual_delta1,
            "coefficient_38_error": rep.coefficient_38_error, "delta2_involutive": float(rep.delta2_involutive),
            "alpha_error": rep.alpha_error}


def theorem_531(loaded: LoadedExperiment) -> dict[str, float]:
    from ..experiment.build import build

    c = cast("AnalyticalController", build(loaded).controller).conditions
    return {"holds": float(c.holds), "holds_519": float(c.holds_519), "holds_520": float(c.holds_520),
            "hurwitz": float(c.hurwitz), "M2_lower": c.M2_lower, "margin_520": c.margin_520}


def collocated(loaded: LoadedExperiment) -> dict[str, float]:
    from ..linearization.collocated import collocated_linearization

    robot = _robot(loaded)
    rng = np.random.default_rng(0)
    worst_q2 = worst_q1 = 0.0
    for _ in range(50):
        q = robot.topology.upright + np.array([rng.uniform(-0.4, 0.4), rng.uniform(-0.6, 0.6)])
        qd = rng.uniform(-2.0, 2.0, 2)
        v = float(rng.uniform(-20.0, 20.0))
        form = collocated_linearization(robot, q, qd)
        qdd = robot.acceleration(q, qd, np.array([form.torque(v)]))
        scale = abs(v) + abs(form.R)
        worst_q2 = max(worst_q2, abs(qdd[1] - v) / scale)
        worst_q1 = max(worst_q1, abs(qdd[0] - (form.J * v + form.R)) / scale)
    return {"error": max(worst_q1, worst_q2), "q2_error": worst_q2, "q1_error": worst_q1}


def lmi_recheck(loaded: LoadedExperiment) -> dict[str, float]:
    from ..experiment.build import build

    design = build(loaded).controller.describe()["design"]
    return {"worst_margin": float(design["worst_margin"]), "vertices": float(design["vertices"])}


def analytic_test(loaded: LoadedExperiment) -> dict[str, float]:
    from ..analysis.hybrid_stability import analytic_stability
    from ..experiment import poincare_analysis
    from ..experiment.build import build

    built = build(loaded)
    analytic = analytic_stability(built.controller)
    numeric = poincare_analysis(loaded, built, workers=1)[0]
    return {"with_saltation": float(np.max(np.abs(analytic.eigenvalues))),
            "as_printed_79": float(np.max(np.abs(analytic.eigenvalues_79))),
            "numeric": float(numeric.spectral_radius) if numeric.converged else float("nan")}


CHECKS: dict[str, Check] = {f.__name__: f for f in (energy_zero_torque, impact_momentum, relabeling,
                                                     cyclic_reference, involutivity, theorem_531, collocated,
                                                     lmi_recheck, analytic_test)}
