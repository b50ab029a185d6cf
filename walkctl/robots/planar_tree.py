"""Numeric kinematics and inertia of a planar tree of rigid segments.

An independent, numeric implementation of what :mod:`.biped_codegen`
derives symbolically: positions and Jacobians of every segment's centre of
mass and of the named points, the mass matrix from the kinetic energy, the
gravity vector and the angular momentum.  The model uses it where speed does
not matter (centre of mass, momentum, energy) and the tests use it to check
the generated code.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..numerics import Array
from .biped_table import BipedTopology


@dataclass(frozen=True)
class PlanarTree:
    """The numeric tree of a :class:`~.biped_table.BipedTopology` (segments in table order)."""

    topology: BipedTopology

    @property
    def masses(self) -> Array:
        return np.array([s.mass for s in self.topology.segments])

    @property
    def inertias(self) -> Array:
        return np.array([s.inertia for s in self.topology.segments])

    @property
    def total_mass(self) -> float:
        return self.topology.total_mass

    def _frames(self, q: Array) -> tuple[Array, Array, Array, Array, Array, Array]:
        """Proximal, tip and centre-of-mass positions (n, 2) and their Jacobians (n, 2, n)."""
        topo = self.topology
        n = topo.n
        phi = topo.angle_map @ np.asarray(q, dtype=float)
        prox = np.zeros((n, 2))
        tip = np.zeros((n, 2))
        com = np.zeros((n, 2))
        Jp = np.zeros((n, 2, n))
        Jt = np.zeros((n, 2, n))
        Jc = np.zeros((n, 2, n))
        for k, s in enumerate(topo.segments):
            if s.parent >= 0:
                prox[k], Jp[k] = tip[s.parent], Jt[s.parent]
            e = np.array([np.sin(phi[k]), np.cos(phi[k])])
            de = np.array([np.cos(phi[k]), -np.sin(phi[k])])[:, None] * topo.angle_map[k][None, :]
            tip[k] = prox[k] + s.length * e
            com[k] = prox[k] + s.com * e
            Jt[k] = Jp[k] + s.length * de
            Jc[k] = Jp[k] + s.com * de
        return prox, tip, com, Jp, Jt, Jc

    def points(self, q: Array) -> Array:
        """The named points of the topology, shape (n_points, 2), stance foot at the origin."""
        prox, tip, *_ = self._frames(q)
        return np.array([tip[k] if at_tip else prox[k] for _, k, at_tip in self.topology.points])

    def point_jacobians(self, q: Array) -> Array:
        _, _, _, Jp, Jt, _ = self._frames(q)
        return np.array([Jt[k] if at_tip else Jp[k] for _, k, at_tip in self.topology.points])

    def _masses(self, q: Array) -> tuple[Array, Array, Array]:
        """Every mass with its position and Jacobian: the segments, then the point masses."""
        prox, tip, com, Jp, Jt, Jc = self._frames(q)
        pts = self.points(q)
        pj = self.point_jacobians(q)
        m = [self.masses] + [np.array([mass for _, mass in self.topology.point_masses])]
        r = [com] + [pts[[j for j, _ in self.topology.point_masses]].reshape(-1, 2)]
        J = [Jc] + [pj[[j for j, _ in self.topology.point_masses]].reshape(-1, 2, self.topology.n)]
        return np.concatenate(m), np.concatenate(r), np.concatenate(J)

    def center_of_mass(self, q: Array) -> Array:
        """Centre of mass of the whole robot relative to the stance foot, shape (2,)."""
        m, r, _ = self._masses(q)
        return (m @ r) / m.sum()

    def mass_matrix(self, q: Array) -> Array:
        """D(q) from the kinetic energy, shape (n, n)."""
        m, _, J = self._masses(q)
        A = self.topology.angle_map
        return np.einsum("k,kai,kaj->ij", m, J, J) + A.T @ (self.inertias[:, None] * A)

    def potential_energy(self, q: Array) -> float:
        m, r, _ = self._masses(q)
        return float(self.topology.gravity * (m @ r[:, 1]))

    def gravity_vector(self, q: Array) -> Array:
        m, _, J = self._masses(q)
        return self.topology.gravity * (m @ J[:, 1, :])

    def angular_momentum(self, q: Array, qd: Array, about: Array, base_velocity: Array | None = None,
                         base: Array | None = None) -> float:
        """Angular momentum [kg m^2/s] about a fixed point, for a base (stance foot) at ``base`` moving at
        ``base_velocity`` (zero in the swing phase).  Angles grow clockwise, so spin enters with a minus sign."""
        qd = np.asarray(qd, dtype=float)
        b = np.zeros(2) if base is None else np.asarray(base, dtype=float)
        bv = np.zeros(2) if base_velocity is None else np.asarray(base_velocity, dtype=float)
        m, r, J = self._masses(q)
        rr = r + b - np.asarray(about, dtype=float)
        v = J @ qd + bv
        spin = self.inertias @ (self.topology.angle_map @ qd)
        return float(m @ (rr[:, 0] * v[:, 1] - rr[:, 1] * v[:, 0]) - spin)
