"""Any planar biped from its segment table (``robot: {kind: planar_biped}``).

The table (:class:`~.biped_table.PlanarBipedConfig`) fixes the structure;
:mod:`.biped_codegen` derives the swing-phase model (2.7), the extended model
of the impact (2.27)-(2.36) and the terms of the generalized Acrobot from it
and caches the generated code; :class:`~.biped_table.BipedTopology` derives
the relabeling.  The Acrobot, the compass gait and the 4-link of the thesis
are three such tables (``configs/robots/``), and so is RABBIT's 5-link with a
torso, which needs no code of its own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from ..numerics import Array, Description
from ..numerics.jets import RealT, Trig
from .biped_codegen import load_model
from .biped_table import BipedTopology, PlanarBipedConfig
from .planar_tree import PlanarTree

if TYPE_CHECKING:
    from ..numerics.kernel_types import RobotKernel


class PlanarBiped:
    """Swing-phase model, impact map and kinematics of one biped table.

    Coordinates: ``q1`` the stance-foot pivot, ``q2`` the hip, then the other
    joints in table order (:attr:`joint_names`).  ``tau`` holds one torque per
    actuated joint, in coordinate order (:attr:`actuated_joints`).
    """

    def __init__(self, config: PlanarBipedConfig):
        self.config = config
        self.topology = BipedTopology.from_config(config)
        topo = self.topology
        self.n_dof = topo.n
        self.joint_names = topo.joint_names
        self.actuated = topo.actuated
        self.n_inputs = len(self.actuated)
        self.p = topo.parameters
        self.p_array = np.array(self.p)
        self.tree = PlanarTree(topo)
        self.gravity = topo.gravity
        self.slope = topo.slope
        self.friction = topo.friction
        #: the motors (the table's ``actuators``): their names, their angles' rows in q, shape (n_inputs, n_dof),
        #: and each one's peak torque [N m] and largest rate [rad/s], shape (n_inputs,) (inf: unlimited)
        self.motor_names = topo.motor_names
        self.motor_map = np.array(topo.motor_map, dtype=float)
        self.torque_limit = np.array(topo.torque_limit, dtype=float)
        self.rate_limit = np.array(topo.rate_limit, dtype=float)
        self.total_mass = topo.total_mass
        self.leg_length = topo.leg_length
        self.point_names = tuple(p[0] for p in topo.points)
        self._B = topo.input_matrix
        self._sin_slope = math.sin(self.slope)
        self._cos_slope = math.cos(self.slope)
        self._gen = load_model(topo)

    @classmethod
    def from_config(cls, config: PlanarBipedConfig, **_: object) -> "PlanarBiped":
        """The registry's entry point."""
        return cls(config)

    def __getstate__(self) -> dict[str, object]:
        state = dict(self.__dict__)
        state.pop("_gen")  # a module: reloaded from the cache in the receiving process
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self._gen = load_model(self.topology)

    @property
    def actuated_joints(self) -> tuple[str, ...]:
        return tuple(self.joint_names[j] for j in self.actuated)

    @property
    def symmetric_legs(self) -> bool:
        """Always true: the table is checked to have mirrored legs."""
        return True

    @property
    def segment_lines(self) -> tuple[tuple[int, int], ...]:
        """(proximal point, distal point) of each segment, indices into :attr:`point_names`."""
        topo = self.topology
        prox = {k: j for j, (_, k, at_tip) in enumerate(topo.points) if not at_tip}
        tips = {k: j for j, (_, k, at_tip) in enumerate(topo.points) if at_tip}
        first_child: dict[int, int] = {}
        for k, s in enumerate(topo.segments):
            if s.parent >= 0:
                first_child.setdefault(s.parent, k)
        return tuple((prox[k], tips[k] if k in tips else prox[first_child[k]]) for k in range(topo.n))

    # ---------------------------------------------------------- swing phase (2.7)
    def dynamics_terms(self, q: Array, qd: Array) -> tuple[float, ...]:
        """Upper triangle of D (row-major), then h = C qd + G: one generated pass (floats)."""
        return self._gen.dynamics_terms(self.p, *_floats(q), *_floats(qd))

    def mass_matrix(self, q: Array) -> Array:
        """D(q), the Hessian of the kinetic energy in qd, shape (n, n)."""
        return _symmetric(self._gen.mass_matrix_terms(self.p, *_floats(q)), self.n_dof)

    def coriolis_matrix(self, q: Array, qd: Array) -> Array:
        """C(q, qd) from the Christoffel symbols of D (so Ddot - 2C is skew), shape (n, n)."""
        n = self.n_dof
        return np.array(self._gen.coriolis_terms(self.p, *_floats(q), *_floats(qd)), dtype=float).reshape(n, n)

    def gravity_vector(self, q: Array) -> Array:
        """G(q) = dV/dq, shape (n,)."""
        return np.array(self._gen.gravity_terms(self.p, *_floats(q)))

    def bias(self, q: Array, qd: Array) -> Array:
        """h(q, qd) = C(q, qd) qd + G(q), shape (n,)."""
        return np.array(self._gen.bias_terms(self.p, *_floats(q), *_floats(qd)))

    def input_matrix(self) -> Array:
        """B with D qdd + C qd + G = B tau, shape (n, n_inputs)."""
        return self._B.copy()

    def acceleration(self, q: Array, qd: Array, tau: Array) -> Array:
        """qdd from (2.7), shape (n,): an unrolled Cholesky solve in the generated code."""
        f = [0.0] * self.n_dof
        for col, j in enumerate(self.actuated):
            f[j] = float(tau[col])
        return np.array(self._gen.acceleration(self.p, *_floats(q), *_floats(qd), *f))

    def energy(self, q: Array, qd: Array) -> float:
        """Kinetic plus potential energy [J]."""
        qd = np.asarray(qd, dtype=float)
        return 0.5 * float(qd @ self.mass_matrix(q) @ qd) + self.tree.potential_energy(q)

    # ------------------------------------------------------------------ kinematics
    def joint_positions(self, q: Array) -> Array:
        """The named points (:attr:`point_names`), shape (n_points, 2), stance foot at the origin."""
        return np.array(self._gen.point_terms(self.p, *_floats(q))).reshape(-1, 2)

    def center_of_mass(self, q: Array) -> Array:
        """Centre of mass relative to the stance foot, shape (2,)."""
        return self.tree.center_of_mass(q)

    def swing_foot_position(self, q: Array) -> Array:
        """Swing foot relative to the stance foot, shape (2,)."""
        x, y, _, _ = self._gen.guard_terms(self.p, *_floats(q))
        return np.array([x, y])

    def swing_foot_height(self, q: Array) -> float:
        """Distance of the swing foot above the (sloped) ground [m]."""
        x, y, _, _ = self._gen.guard_terms(self.p, *_floats(q))
        return x * self._sin_slope + y * self._cos_slope

    def swing_foot_forward(self, q: Array) -> float:
        """Distance of the swing foot ahead of the stance foot along the ground [m]."""
        x, y, _, _ = self._gen.guard_terms(self.p, *_floats(q))
        return x * self._cos_slope - y * self._sin_slope

    def hip_height(self, q: Array) -> float:
        """Height of the hip above the (sloped) ground [m]."""
        _, _, x, y = self._gen.guard_terms(self.p, *_floats(q))
        return x * self._sin_slope + y * self._cos_slope

    def hip_jacobian(self, q: Array) -> Array:
        """d(hip position)/dq, shape (2, n)."""
        return np.array(self._gen.hip_jacobian_terms(self.p, *_floats(q))).reshape(2, self.n_dof)

    def swing_foot_jacobian(self, q: Array) -> Array:
        """d(swing-foot position)/dq, shape (2, n): the joint block of E2 (2.34)."""
        n = self.n_dof
        terms = self._gen.impact_terms(self.p, *_floats(q))
        return np.array(terms[-2 * n:]).reshape(2, n)

    def com_jacobian(self, q: Array) -> Array:
        """d(centre of mass)/dq, shape (2, n): the coupling block of D_e divided by the total mass."""
        n = self.n_dof
        terms = self._gen.impact_terms(self.p, *_floats(q))
        m = n * (n + 1) // 2
        return np.array(terms[m:m + 2 * n]).reshape(n, 2).T / self.total_mass

    def stance_reaction(self, q: Array, qd: Array, qdd: Array) -> Array:
        r"""Ground force on the stance foot [N], (tangential, normal) to the sloped ground, shape (2,).

        Newton for the whole robot: the ground force plus gravity moves the centre of
        mass, :math:`F = M(\ddot r_c + g\hat y)`, with :math:`\ddot r_c = J_c\ddot q + \dot J_c\dot q`
        (the last term by a central difference along qd).
        """
        q = np.asarray(q, dtype=float)
        qd = np.asarray(qd, dtype=float)
        h = 1e-6
        djqd = (self.com_jacobian(q + h * qd) - self.com_jacobian(q - h * qd)) @ qd / (2 * h)
        a = self.com_jacobian(q) @ np.asarray(qdd, dtype=float) + djqd
        F = self.total_mass * (a + np.array([0.0, self.gravity]))
        return np.array([F[0] * self._cos_slope - F[1] * self._sin_slope,
                         F[0] * self._sin_slope + F[1] * self._cos_slope])

    # ------------------------------------------------ over many samples at once
    # The generated functions take sin and cos as arguments and use only + - * /, so the same source runs on
    # arrays of samples with numpy's sin and cos: one pass of numpy per expression instead of one Python call
    # per sample (the analysis and the result file of a 150-step walk evaluate 53 000 samples).

    def _terms(self, fn: Callable[..., tuple[Any, ...]], *columns: Array) -> Array:
        """``fn`` of the generated model on arrays of samples: shape (N, number of terms).

        ``columns`` are the coordinates' arrays, each shape (N,); a term that the generated code
        reduced to a constant is broadcast to every sample.
        """
        size = len(columns[0]) if columns else 0
        terms = fn(self.p, *columns, sin=np.sin, cos=np.cos)
        return np.column_stack([np.broadcast_to(np.asarray(t, dtype=float), (size,)) for t in terms]
                               ).reshape(size, len(terms))

    def _upper_to_full(self, upper: Array) -> Array:
        """(N, n (n + 1) / 2) upper triangles, row-major, to (N, n, n) symmetric matrices."""
        n = self.n_dof
        i, j = np.triu_indices(n)
        D = np.empty((len(upper), n, n))
        D[:, i, j] = upper
        D[:, j, i] = upper
        return D

    def mass_matrix_batch(self, q: Array) -> Array:
        """:meth:`mass_matrix` of every sample, shape (N, n, n)."""
        q = _samples(q, self.n_dof)
        return self._upper_to_full(self._terms(self._gen.mass_matrix_terms, *q.T))

    def gravity_vector_batch(self, q: Array) -> Array:
        """:meth:`gravity_vector` of every sample, shape (N, n)."""
        q = _samples(q, self.n_dof)
        return self._terms(self._gen.gravity_terms, *q.T)

    def acceleration_batch(self, q: Array, qd: Array, tau: Array) -> Array:
        """qdd from (2.7) of every sample, shape (N, n), for ``q``, ``qd`` (N, n) and ``tau`` (N, n_inputs).

        D and h come from the generated ``dynamics_terms`` (the terms :meth:`acceleration`'s unrolled Cholesky
        solve uses) and D qdd = B tau - h is solved by LAPACK for all samples at once; the two agree to
        rounding (``tests/test_robots.py``).
        """
        q, qd = _samples(q, self.n_dof), _samples(qd, self.n_dof)
        n = self.n_dof
        terms = self._terms(self._gen.dynamics_terms, *q.T, *qd.T)
        up = n * (n + 1) // 2
        f = np.zeros((len(q), n))
        f[:, list(self.actuated)] = np.asarray(tau, dtype=float).reshape(len(q), self.n_inputs)
        rhs = f - terms[:, up:]
        return np.asarray(np.linalg.solve(self._upper_to_full(terms[:, :up]), rhs[..., None])[..., 0], dtype=float)

    def com_jacobian_batch(self, q: Array) -> Array:
        """:meth:`com_jacobian` of every sample, shape (N, 2, n)."""
        n = self.n_dof
        q = _samples(q, n)
        m = n * (n + 1) // 2
        terms = self._terms(self._gen.impact_terms, *q.T)
        return terms[:, m:m + 2 * n].reshape(len(q), n, 2).transpose(0, 2, 1) / self.total_mass

    def stance_reaction_batch(self, q: Array, qd: Array, qdd: Array) -> Array:
        """:meth:`stance_reaction` of every sample, shape (N, 2): the same formula on arrays."""
        n = self.n_dof
        q, qd, qdd = _samples(q, n), _samples(qd, n), _samples(qdd, n)
        h = 1e-6
        dJ = self.com_jacobian_batch(q + h * qd) - self.com_jacobian_batch(q - h * qd)
        djqd = np.einsum("kij,kj->ki", dJ, qd) / (2 * h)
        a = np.einsum("kij,kj->ki", self.com_jacobian_batch(q), qdd) + djqd
        F = self.total_mass * (a + np.array([0.0, self.gravity]))
        return np.column_stack((F[:, 0] * self._cos_slope - F[:, 1] * self._sin_slope,
                                F[:, 0] * self._sin_slope + F[:, 1] * self._cos_slope))

    def joint_positions_batch(self, q: Array) -> Array:
        """:meth:`joint_positions` of every sample, shape (N, n_points, 2)."""
        q = _samples(q, self.n_dof)
        return self._terms(self._gen.point_terms, *q.T).reshape(len(q), len(self.point_names), 2)

    def swing_foot_height_batch(self, q: Array) -> Array:
        """:meth:`swing_foot_height` of every sample, shape (N,)."""
        q = _samples(q, self.n_dof)
        g = self._terms(self._gen.guard_terms, *q.T)
        return g[:, 0] * self._sin_slope + g[:, 1] * self._cos_slope

    def swing_foot_height_gradient(self, q: Array) -> Array:
        """d(swing-foot height)/dq, shape (n,)."""
        J = self.swing_foot_jacobian(q)
        return self._sin_slope * J[0] + self._cos_slope * J[1]

    # ---------------------------------------------------------------------- impact
    def relabel(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Swap the legs: ``(R q + c, R qd)`` derived from the table (:mod:`.biped_table`)."""
        return self.topology.relabel(q, qd)

    def extended_mass_matrix(self, q: Array) -> Array:
        """D_e of the free-base model with q_e = (q, z1, z2), shape (n + 2, n + 2).

        Derived from the kinetic energy with the base velocity added to every
        point; this corrects the coupling signs of (2.27) (``docs/thesis-corrections.md``).
        """
        n = self.n_dof
        terms = self._gen.impact_terms(self.p, *_floats(q))
        m = n * (n + 1) // 2
        De = np.zeros((n + 2, n + 2))
        De[:n, :n] = _symmetric(terms[:m], n)
        coupling = np.array(terms[m:m + 2 * n]).reshape(n, 2)
        De[:n, n:] = coupling
        De[n:, :n] = coupling.T
        De[n:, n:] = self.total_mass * np.eye(2)
        return De

    def impact(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Solve (2.36) at the swing foot, before relabeling.

        Returns
        -------
        qd_e_plus : ndarray, shape (n + 2,)
            Joint rates and stance-foot (base) velocity just after the impact.
        impulse : ndarray, shape (2,)
            Impulse F_2 [N s] of the ground on the (old) swing foot.
        """
        n = self.n_dof
        De = self.extended_mass_matrix(q)
        E2 = np.hstack((self.swing_foot_jacobian(q), np.eye(2)))
        lhs = np.zeros((n + 4, n + 4))
        lhs[: n + 2, : n + 2] = De
        lhs[: n + 2, n + 2:] = -E2.T
        lhs[n + 2:, : n + 2] = E2
        qde_minus = np.concatenate((np.asarray(qd, dtype=float), np.zeros(2)))
        sol = np.linalg.solve(lhs, np.concatenate((De @ qde_minus, np.zeros(2))))
        return sol[: n + 2], sol[n + 2:]

    def impact_map(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Rigid impact (2.30)-(2.36) at the swing foot, then relabeling: ``(q_plus, qd_plus)``."""
        qde_plus, _ = self.impact(q, qd)
        return self.relabel(q, qde_plus[: self.n_dof])

    def impact_velocity_matrix(self, q: Array) -> Array:
        """Phi_Imp(q) of (2.40): qd_plus = Phi_Imp(q) qd_minus, shape (n, n)."""
        return np.column_stack([self.impact_map(q, e)[1] for e in np.eye(self.n_dof)])

    # --------------------------------------------------------- generalized Acrobot
    def embedded_terms(self, q1: RealT, q2: RealT, qd1: RealT, qd2: RealT, *constraint_values: RealT,
                       sin: Trig = math.sin, cos: Trig = math.cos) -> tuple[RealT, ...]:
        """(d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess) of the generalized Acrobot, floats or jets.

        ``constraint_values`` are ``(phi_k, phi_k', phi_k'')`` at q2 for every
        joint k >= 3 in coordinate order (none for a 2-joint biped); see
        :class:`~walkctl.linearization.embedding.EmbeddedAcrobot`.
        """
        return self._gen.embedded_terms(self.p, q1, q2, qd1, qd2, *constraint_values, sin=sin, cos=cos)

    def kernel(self) -> RobotKernel:
        """The compiled engine's view of the robot (:class:`walkctl.numerics.kernel_types.RobotKernel`)."""
        from ..numerics.kernel_types import RobotKernel

        km = load_model(self.topology, kernels=True)
        relabel = np.concatenate((self.topology.relabel_matrix.ravel(), self.topology.relabel_offset))
        return RobotKernel(km.k_accel, km.k_guard, km.k_impact, km.k_push, km.k_dyn, km.k_ga, self.p_array.copy(),
                           relabel)

    def describe(self) -> Description:
        return {"kind": "planar_biped", "joints": list(self.joint_names), "actuated": list(self.actuated_joints),
                "points": list(self.point_names), "total_mass": self.total_mass, "leg_length": self.leg_length,
                "relabel_matrix": self.topology.relabel_matrix.tolist(),
                "relabel_offset": self.topology.relabel_offset.tolist(), "source": self.topology.source,
                "friction": self.friction, "torque_limit": _finite(self.torque_limit),
                "rate_limit": _finite(self.rate_limit), "motors": list(self.motor_names),
                "motor_map": self.motor_map.tolist(), "limits_source": self.topology.limits_source}


def _finite(values: Array) -> list[float | None]:
    """A list for JSON: None where unlimited."""
    return [float(v) if math.isfinite(v) else None for v in values]


def _symmetric(upper: tuple[float, ...] | list[float], n: int) -> Array:
    D = np.empty((n, n))
    k = 0
    for i in range(n):
        for j in range(i, n):
            D[i, j] = D[j, i] = upper[k]
            k += 1
    return D


def _samples(v: object, n: int) -> Array:
    """Samples as a float array of shape (N, n)."""
    return np.asarray(v, dtype=float).reshape(-1, n)


def _floats(v: Array | Sequence[float]) -> list[float]:
    # plain floats: the generated scalar code is several times slower on numpy scalars
    return v.tolist() if isinstance(v, np.ndarray) else [float(x) for x in v]
