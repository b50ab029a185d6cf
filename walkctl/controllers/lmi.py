"""LMI-based quadratic stabilization of the error dynamics (section 5.2), registered as ``lmi``.

mu(t) is treated as an unknown parameter inside a polytope that contains its
samples over the step.  With Q = S^{-1}, Y = K S^{-1} (5.13), the LMIs (5.14)

.. math::
    Q \\succeq I,\\qquad A(\\mu_i) Q + Q A(\\mu_i)^\\top + B Y + Y^\\top B^\\top + 2\\lambda Q
    \\preceq -\\epsilon I \\quad\\text{at every vertex } \\mu_i,

are solved with cvxpy; the strict inequalities of (5.11)-(5.12) become the
margin epsilon, lambda is an optional decay rate, and the gain is bounded by
:math:`\\|Y\\| \\le \\kappa` (so :math:`\\|K\\| \\le \\kappa`), with kappa minimised
when no bound is given.  Polytopes: ``box`` (8 vertices from the bounds of mu,
Fig. 5.1a) and ``prism`` (the convex hull of the samples, which contains every
sample and hugs the curve, in the spirit of Fig. 5.1b).  After the solve the
inequalities are re-checked at every vertex with numpy eigenvalues.
"""

from __future__ import annotations

import itertools
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np
from pydantic import Field

from ..exceptions import DesignError, SingularityError
from ..fields import Strict, quantity
from ..linearization.acrobot_xi import AcrobotLinearization
from ..numerics import Description
from ..numerics.jit import entry_point
from ..numerics.kernel_data import Slot, documented
from ..numerics.kernel_types import CTRL, CTRL_ARGUMENTS, ControllerKernel, controller_layout
from ..robots.base import Array, GeneralizedAcrobot
from .base import TimeScale
from .error_dynamics import B, controllability_measure, error_coordinates, error_matrix, mu_summary
from .law import KernelTorque, linearizing_input, tracking_errors

if TYPE_CHECKING:
    from ..trajectories.reference_step import ReferenceStep


class LMIConfig(Strict):
    """LMI design of section 5.2: quadratic stability over a polytope containing mu(t)."""

    kind: Literal["lmi"] = "lmi"
    #: ``walkctl tune-gains``: the guaranteed decay rate of the Lyapunov function
    time_scale: ClassVar[TimeScale] = TimeScale("decay_rate", "larger", (0.0, 0.5, 1.0, 2.0, 3.0, 5.0), "1/s")
    polytope: Literal["box", "prism6", "hull", "prism"] = Field(
        "prism", description="box: 8 vertices from the bounds of mu (Fig. 5.1a); prism6: the 6-vertex triangular "
                             "prism of Fig. 5.1b (the smallest with a right-angled triangle at a box corner in two "
                             "coordinates of mu, extruded along the third); hull: the convex hull of the samples "
                             "of mu (100-130 vertices); prism: hull (walkctl 0.1.0's name)")
    decay_rate: float = quantity(1.0, "1/s", "project choice (section 5.2 has none)",
                                 "guaranteed decay rate lambda of the Lyapunov function", ge=0, le=100)
    gain_bound: float | None = Field(None, gt=0, description="bound on ||K||; null minimises ||K||")
    margin: float = quantity(1e-3, "1", "project choice", "epsilon replacing the strict inequalities (5.11)-(5.12)",
                             gt=0, le=1)
    solver: Literal["CLARABEL", "SCS"] = Field("CLARABEL", description="cvxpy SDP solver (both install from pip)")
    gain: tuple[float, float, float, float] | None = Field(None, description="use this K instead of solving")


def polytope_vertices(reference: ReferenceStep, kind: str, samples: int = 201) -> Array:
    """Vertices (m, 3) of a polytope containing mu(t), t in [0, T]."""
    return polytope_from_samples(reference.mu(np.linspace(0.0, reference.period, samples)), kind)


def polytope_from_samples(mu: Array, kind: str) -> Array:
    """Vertices (m, 3) of the ``box``, ``prism6`` or ``hull`` (alias ``prism``) polytope containing the samples
    ``mu`` (N, 3)."""
    if kind == "box":
        lo, hi = mu.min(axis=0), mu.max(axis=0)
        return np.array(list(itertools.product(*zip(lo, hi))))
    if kind == "prism6":
        return triangular_prism(mu)
    if kind in ("hull", "prism"):
        from scipy.spatial import ConvexHull

        hull = ConvexHull(mu)
        return mu[hull.vertices]
    raise ValueError(f"unknown polytope {kind!r}; accepted: box, prism6, hull (prism)")


def triangular_prism(mu: Array, angles: int = 2001) -> Array:
    r"""The 6 vertices of the smallest triangular prism of a family that contains the samples ``mu`` (N, 3).

    For each extrusion axis j (the prism spans mu_j's range) and each corner c of the bounding box of the other
    two coordinates, the triangle has its right angle at c, its legs along the box's edges from c and its
    third side a supporting line of the samples with normal :math:`n = (\pm\cos\phi, \pm\sin\phi)` pointing
    away from c; its area is :math:`(h(\phi) - n\cdot c)^2 / (2 \cos\phi \sin\phi)`, h the support function,
    minimised over a grid of phi. The smallest prism over the 3 axes and 4 corners is returned: two of its
    vertices are box vertices (c at both ends), four lie on the box's edges or their extensions, as in
    Fig. 5.1b.
    """
    best: tuple[float, Array] | None = None
    phi = np.linspace(1e-3, np.pi / 2 - 1e-3, angles)
    for j in range(3):
        a, b = [i for i in range(3) if i != j]
        p = mu[:, [a, b]]
        lo, hi = p.min(axis=0), p.max(axis=0)
        length = float(mu[:, j].max() - mu[:, j].min())
        for sx in (1.0, -1.0):
            for sy in (1.0, -1.0):
                c = np.array([lo[0] if sx > 0 else hi[0], lo[1] if sy > 0 else hi[1]])
                n = np.stack((sx * np.cos(phi), sy * np.sin(phi)), axis=1)  # (angles, 2), away from c
                reach = (p @ n.T).max(axis=0) - n @ c  # h(phi) - n.c >= 0
                area = reach ** 2 / (2 * np.cos(phi) * np.sin(phi))
                k = int(np.argmin(area))
                volume = float(area[k]) * length
                if best is None or volume < best[0]:
                    tri = np.array([c, c + np.array([sx * reach[k] / np.cos(phi[k]), 0.0]),
                                    c + np.array([0.0, sy * reach[k] / np.sin(phi[k])])])
                    verts = np.empty((6, 3))
                    for e, val in enumerate((mu[:, j].min(), mu[:, j].max())):
                        verts[3 * e:3 * e + 3, a] = tri[:, 0]
                        verts[3 * e:3 * e + 3, b] = tri[:, 1]
                        verts[3 * e:3 * e + 3, j] = val
                    best = (volume, verts)
    assert best is not None
    return best[1]


def polytope_volume(vertices: Array) -> float:
    """Volume of the convex hull of ``vertices`` (m, 3)."""
    from scipy.spatial import ConvexHull

    return float(ConvexHull(vertices).volume)


@dataclass(frozen=True)
class LMIDesign:
    gain: Array
    Q: Array
    vertices: Array
    worst_margin: float
    solver: str
    status: str

    def as_dict(self) -> Description:
        return {"gain": self.gain.tolist(), "vertices": len(self.vertices), "worst_margin": self.worst_margin,
                "solver": self.solver, "status": self.status}


def lyapunov_margins(Q: Array, Y: Array, vertices: Array, decay: float) -> Array:
    """Largest eigenvalue of the LMI matrix of (5.14) at each vertex (should be <= -margin)."""
    out = []
    for mu in vertices:
        A = error_matrix(mu)
        M = A @ Q + Q @ A.T + B @ Y + Y.T @ B.T + 2 * decay * Q
        out.append(np.linalg.eigvalsh(0.5 * (M + M.T)).max())
    return np.array(out)


def solve_lmi(vertices: Array, *, decay: float = 0.0, margin: float = 1e-6, gain_bound: float | None = None,
              solver: str = "CLARABEL") -> LMIDesign:
    """Solve (5.14) at ``vertices``; raise :class:`DesignError` naming the failing condition."""
    import cvxpy as cp

    n = 4
    Q = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((1, n))
    kappa = cp.Variable(nonneg=True)
    cons = [Q >> np.eye(n)]
    for mu in vertices:
        A = error_matrix(mu)
        M = A @ Q + Q @ A.T + B @ Y + Y.T @ B.T + 2 * decay * Q
        # twice the margin for the solver, so that its tolerance cannot eat the margin re-checked below
        cons.append(0.5 * (M + M.T) << -2 * margin * np.eye(n))
    cons.append(cp.bmat([[kappa * np.eye(n), Y.T], [Y, kappa * np.eye(1)]]) >> 0)
    if gain_bound is not None:
        cons.append(kappa <= gain_bound)
    prob = cp.Problem(cp.Minimize(kappa), cons)
    try:
        opts = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10} if solver == "CLARABEL" else {}
        with warnings.catch_warnings():
            # "optimal_inaccurate" is judged by the numpy re-check below, not by the solver's warning
            warnings.simplefilter("ignore", UserWarning)
            prob.solve(solver=solver, **opts)
    except cp.error.SolverError as exc:
        raise DesignError(f"LMI (5.14): the solver {solver} failed: {exc}") from None
    if prob.status not in ("optimal", "optimal_inaccurate"):
        ctrl = controllability_measure(vertices)
        near = np.argmin(np.abs(ctrl))
        hint = (f" The polytope reaches the uncontrollable set (5.15): at the vertex mu = "
                f"{np.round(vertices[near], 5).tolist()} mu1 mu3 + mu2 = {ctrl[near]:.3g}."
                if np.any(ctrl <= 0) or np.min(np.abs(ctrl)) < 1e-3 else "")
        bound = f" with the gain bound ||K|| <= {gain_bound:g}" if gain_bound is not None else ""
        raise DesignError(f"LMI (5.14) is {prob.status} at the {len(vertices)} vertices{bound} and decay rate "
                          f"{decay:g}.{hint} Try the prism polytope, a smaller decay rate or a larger gain bound.")
    Qv, Yv = Q.value, Y.value
    assert Qv is not None and Yv is not None  # a solve that ended optimal(_inaccurate) sets the values
    K = Yv @ np.linalg.inv(Qv)
    worst = float(lyapunov_margins(Qv, Yv, vertices, decay).max())
    q_min = float(np.linalg.eigvalsh(Qv).min())
    if worst > -margin or q_min <= 0:
        raise DesignError(f"LMI (5.14): the solver reported {prob.status}, but the re-check with numpy finds the "
                          f"largest vertex eigenvalue {worst:.3g} (needs <= -{margin:g}) and min eig(Q) = {q_min:.3g} "
                          f"(needs > 0); the solution is not trustworthy. Try solver SCS or a larger margin.")
    return LMIDesign(K.ravel(), Qv, vertices, worst, solver, prob.status)


#: K of :func:`lmi_kernel`
LAYOUT = controller_layout(Slot("k", 4, "1/s^4, 1/s^3, 1/s^2, 1/s", "the LMI gain K = Y Q^-1 of section 5.2"))
AT = LAYOUT.at


@entry_point(CTRL)
@documented(CTRL_ARGUMENTS, K=LAYOUT)
def lmi_kernel(t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types (CTRL)
    """Section 5.2: w = w_ref + K e with the LMI gain, u = (w - beta)/alpha into out[0]."""
    e1, e2, e3, e4, w_ref, _, alpha, beta = tracking_errors(t, q, qd, g, C, R)
    k = AT.k
    w = w_ref + K[k] * e1 + K[k + 1] * e2 + K[k + 2] * e3 + K[k + 3] * e4
    out[0] = linearizing_input(w, alpha, beta)


class LMIController(KernelTorque):
    """w = w_ref + K e with K from the LMI design (registered as ``lmi``).

    Parameters
    ----------
    robot, reference :
    polytope : {"box", "prism"}
    decay_rate : float
        lambda [1/s] of the decay condition.
    gain_bound : float or None
        Bound on ||K||; None minimises it.
    margin : float
        epsilon replacing the strict inequality.
    gain : sequence of 4 floats, optional
        Skip the design and use this gain.
    """

    @classmethod
    def from_config(cls, config: LMIConfig, *, robot: GeneralizedAcrobot, reference: ReferenceStep,
                    **_: object) -> "LMIController":
        """The registry's entry point: the design on the generalized Acrobot ``robot`` for ``reference``."""
        return cls(robot, reference, config.polytope, config.decay_rate, config.gain_bound, config.margin,
                   config.solver, config.gain)

    def __init__(self, robot: GeneralizedAcrobot, reference: ReferenceStep, polytope: str, decay_rate: float,
                 gain_bound: float | None,
                 margin: float, solver: str, gain: tuple[float, float, float, float] | None):
        self.robot = robot
        self.reference = reference
        self.lin = AcrobotLinearization(robot)
        self.mu = mu_summary(reference)
        vertices = polytope_vertices(reference, polytope)
        if gain is None:
            self.design: LMIDesign | None = solve_lmi(vertices, decay=decay_rate, margin=margin,
                                                       gain_bound=gain_bound, solver=solver)
            self.gain = self.design.gain
        else:
            self.design = None
            self.gain = np.asarray(gain, dtype=float)
        self.polytope = polytope
        self.vertices = vertices
        self._k = tuple(float(k) for k in self.gain)

    def oracle_torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law in Python (the test oracle of :func:`lmi_kernel`; no engine calls it)."""
        e, w_ref, alpha, beta = error_coordinates(self.lin, self.reference, t, q, qd)
        k1, k2, k3, k4 = self._k
        w = w_ref + k1 * e[0] + k2 * e[1] + k3 * e[2] + k4 * e[3]
        if alpha == 0.0:
            raise SingularityError(f"alpha(q) = 0 at q = {list(q)}")
        return np.array([(w - beta) / alpha])

    def kernel(self) -> ControllerKernel:
        """The law both engines run: :func:`lmi_kernel` with the designed gain."""
        return ControllerKernel(lmi_kernel, LAYOUT.pack(k=self._k), reference=self.reference, model=self.robot,
                                layout=LAYOUT)

    def describe(self) -> Description:
        return {"kind": "lmi", "polytope": self.polytope, "gain": self.gain.tolist(),
                "polytope_vertices": len(self.vertices), "polytope_volume": polytope_volume(self.vertices),
                "design": self.design.as_dict() if self.design else "given", **self.mu.as_dict()}
