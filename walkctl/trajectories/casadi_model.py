"""walkctl's symbolic biped model (:mod:`walkctl.robots.biped_symbolic`) as CasADi functions.

The gait optimizer (:mod:`.gait_optimization`) needs the swing-phase model, the impact and the ground force
as expressions that CasADi can differentiate exactly.  The sympy matrices of
:func:`walkctl.robots.biped_symbolic.derive` (D, h = C qd + G, G, the named points, the swing foot's Jacobian,
the coupling of the centre of mass) are printed to Python by :func:`sympy.lambdify` with ``sin`` and ``cos``
mapped to CasADi's, and called once on CasADi SX symbols with the table's numeric parameters, so every
expression becomes one SX graph with the numbers folded in.  On top of them, in CasADi too:

- the impact (2.30)-(2.36) at the swing foot: the linear system
  :math:`[D_e, -E_2^T; E_2, 0][\\dot q_e^+; F_2] = [D_e\\dot q_e^-; 0]` solved by ``casadi.solve``, then the
  table's affine relabeling :math:`\\dot q^+ = R\\,\\dot q_e^+`;
- the ground force on the stance foot from Newton for the whole robot,
  :math:`F = m(J_c\\ddot q + \\dot J_c\\dot q) + m g\\hat y`, with :math:`m J_c` the model's coupling
  (its transpose), and :math:`\\dot J_c\\dot q` differentiated exactly (walkctl's numeric
  :meth:`~walkctl.robots.planar_biped.PlanarBiped.stance_reaction` takes a central difference);
- the swing foot's height and forward distance on the sloped ground.

``tests/test_gait_optimization.py`` checks every one against walkctl's numeric model at random states.
"""

from __future__ import annotations

import importlib
import time
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np
import sympy as sp

from ..numerics import Array
from ..robots.biped_symbolic import derive
from ..robots.planar_biped import PlanarBiped

if TYPE_CHECKING:  # CasADi has no type information: its names are unchecked types
    from casadi import SX
    from casadi import Function as CasadiFunction

EXTRA_HINT = "pip install 'walkctl[opt]'"


def require_casadi() -> ModuleType:
    """The ``casadi`` module, or an ImportError naming the extra that installs it."""
    try:
        return importlib.import_module("casadi")
    except ImportError as exc:  # pragma: no cover - exercised with a monkeypatched import in the tests
        raise ImportError(f"the gait optimizer needs CasADi (with its bundled IPOPT): {EXTRA_HINT} "
                          f"(or pip install 'casadi>=3.7'; 3.6.0's wheel lacks the IPOPT plugin)") from exc


@dataclass(frozen=True)
class CasadiModel:
    """CasADi functions of one robot table (all SX, numeric parameters substituted).

    Attributes
    ----------
    n : int
        Number of coordinates.
    dynamics : casadi.Function
        (q, qd) -> (D (n, n), h (n,), G (n,)).
    kinematics : casadi.Function
        q -> (points (n_points, 2), swing foot height, swing foot forward distance, coupling m J_c^T (n, 2)).
    impact : casadi.Function
        (q, qd-) -> (qd+ (n,) relabeled, impulse F_2 on the landing foot (tangential, normal) [N s],
        the old stance foot's velocity after the impact (tangential, normal) [m/s]).
    reaction : casadi.Function
        (q, qd, qdd) -> ground force on the stance foot (tangential, normal) [N].
    timings : dict
        Seconds spent deriving the sympy model (``model``) and converting it (``conversion``).
    """

    n: int
    dynamics: "CasadiFunction"
    kinematics: "CasadiFunction"
    impact: "CasadiFunction"
    reaction: "CasadiFunction"
    relabel_matrix: Array
    relabel_offset: Array
    timings: dict[str, float]


def _to_sx(ca: ModuleType, exprs: list[sp.Expr], args: tuple[tuple[sp.Symbol, ...], ...],
           values: tuple[object, ...]) -> "SX":
    fn = sp.lambdify(args, exprs, modules=[{"sin": ca.sin, "cos": ca.cos}], cse=True)
    return ca.vertcat(*[ca.SX(v) if isinstance(v, (int, float)) else v for v in fn(*values)])


def casadi_model(robot: PlanarBiped) -> CasadiModel:
    """Derive ``robot``'s model with sympy and convert it to CasADi functions (see the module docstring)."""
    ca = require_casadi()
    t0 = time.perf_counter()
    sym = derive(robot.topology)
    t1 = time.perf_counter()
    n = robot.n_dof
    q = ca.SX.sym("q", n)
    qd = ca.SX.sym("qd", n)
    qdd = ca.SX.sym("qdd", n)
    qs = [q[i] for i in range(n)]
    qds = [qd[i] for i in range(n)]
    p = tuple(float(v) for v in robot.p)
    args = (sym.params, sym.q, sym.qd)
    vals = (p, qs, qds)
    D = ca.reshape(_to_sx(ca, [sym.D[i, j] for j in range(n) for i in range(n)], args, vals), n, n)
    h = _to_sx(ca, list(sym.h), args, vals)
    G = _to_sx(ca, list(sym.G), args, vals)
    pts = _to_sx(ca, [c for pt in sym.points for c in pt], args, vals)
    coupling = ca.reshape(_to_sx(ca, [sym.com_coupling[i, a] for a in range(2) for i in range(n)], args, vals), n, 2)
    J2 = ca.reshape(_to_sx(ca, [sym.swing_foot_jacobian[a, i] for i in range(n) for a in range(2)], args, vals), 2, n)
    t2 = time.perf_counter()
    points = ca.reshape(pts, 2, len(sym.points)).T
    foot = points[list(robot.point_names).index("swing_foot"), :].T
    ss, cs = np.sin(robot.slope), np.cos(robot.slope)
    height = foot[0] * ss + foot[1] * cs
    forward = foot[0] * cs - foot[1] * ss
    m = float(robot.total_mass)
    De = ca.vertcat(ca.horzcat(D, coupling), ca.horzcat(coupling.T, m * ca.SX.eye(2)))
    E2 = ca.horzcat(J2, ca.SX.eye(2))
    lhs = ca.vertcat(ca.horzcat(De, -E2.T), ca.horzcat(E2, ca.SX.zeros(2, 2)))
    sol = ca.solve(lhs, ca.vertcat(De @ ca.vertcat(qd, ca.SX.zeros(2)), ca.SX.zeros(2)))
    R = np.asarray(robot.topology.relabel_matrix, dtype=float)
    rot = ca.DM([[cs, -ss], [ss, cs]])
    qd_plus = ca.DM(R) @ sol[:n]
    force = coupling.T @ qdd + ca.jacobian(coupling.T @ qd, q) @ qd + ca.DM([0.0, m * robot.gravity])
    timings = {"model": t1 - t0, "conversion": t2 - t1}
    return CasadiModel(
        n=n,
        dynamics=ca.Function("dynamics", [q, qd], [D, h, G], ["q", "qd"], ["D", "h", "G"]),
        kinematics=ca.Function("kinematics", [q], [points, height, forward, coupling], ["q"],
                               ["points", "height", "forward", "coupling"]),
        impact=ca.Function("impact", [q, qd], [qd_plus, rot @ sol[n + 2:], rot @ sol[n:n + 2]], ["q", "qd"],
                           ["qd_plus", "impulse", "lift"]),
        reaction=ca.Function("reaction", [q, qd, qdd], [rot @ force], ["q", "qd", "qdd"], ["force"]),
        relabel_matrix=R, relabel_offset=np.asarray(robot.topology.relabel_offset, dtype=float), timings=timings)
