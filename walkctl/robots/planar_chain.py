"""Kinematics and inertia of a planar open chain of rigid links.

The chain starts at the stance foot (the pivot, or the free base point ``z``
of the extended model of section 2.2) and ends at the swing foot.  Link ``k``
has the absolute angle ``phi_k = A[k] @ q`` measured from the vertical, with
the direction convention of (2.8): a link at angle ``phi`` points along
``(sin phi, cos phi)`` from its proximal joint.  The Acrobot is the chain with
``A = [[1, 0], [1, 1]]``; the 4-link, with the joint order of (2.26), has
``A = [[1,0,0,0], [1,0,1,0], [1,1,1,0], [1,1,1,1]]``.

These routines are general and numeric.  They build the extended inertia
matrix ``D_e`` and the swing-foot Jacobian ``E_2`` of (2.27)-(2.36) straight
from the kinetic energy, which is how `NOTES.md` item 2 asks for ``D_e`` to be
derived, and they give the models an independent check of their closed forms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PlanarChain:
    """A planar chain of ``n`` links with point masses at the joints.

    Attributes
    ----------
    angle_map : ndarray, shape (n, n)
        Row ``k`` maps the joint angles ``q`` to the absolute angle of link ``k``.
    lengths, com, masses, inertias : ndarray, shape (n,)
        Link length [m], distance from the proximal joint to the centre of mass
        [m], mass [kg] and moment of inertia about the centre of mass [kg m^2].
    joint_masses : ndarray, shape (n + 1,)
        Point masses [kg] at the joints, from the stance foot (index 0) to the
        swing foot (index n); the hip mass of the compass gait sits here.
    gravity : float
        Gravitational acceleration [m/s^2].
    """

    angle_map: Array
    lengths: Array
    com: Array
    masses: Array
    inertias: Array
    joint_masses: Array
    gravity: float

    @property
    def n(self) -> int:
        return len(self.lengths)

    @property
    def total_mass(self) -> float:
        return float(self.masses.sum() + self.joint_masses.sum())

    def absolute_angles(self, q: Array) -> Array:
        return self.angle_map @ np.asarray(q, dtype=float)

    def joint_positions(self, q: Array, base: Array | None = None) -> Array:
        """Positions of the n + 1 joints, shape (n + 1, 2), stance foot first."""
        phi = self.absolute_angles(q)
        steps = self.lengths[:, None] * np.column_stack((np.sin(phi), np.cos(phi)))
        pts = np.vstack((np.zeros(2), np.cumsum(steps, axis=0)))
        return pts if base is None else pts + np.asarray(base, dtype=float)

    def link_com_positions(self, q: Array) -> Array:
        """Centres of mass of the links, shape (n, 2)."""
        phi = self.absolute_angles(q)
        joints = self.joint_positions(q)
        return joints[:-1] + self.com[:, None] * np.column_stack((np.sin(phi), np.cos(phi)))

    def center_of_mass(self, q: Array) -> Array:
        """Centre of mass of the whole robot relative to the stance foot, shape (2,)."""
        weighted = self.masses @ self.link_com_positions(q) + self.joint_masses @ self.joint_positions(q)
        return weighted / self.total_mass

    def _point_jacobians(self, q: Array) -> tuple[Array, Array]:
        """Jacobians of link centres and of joints with respect to q.

        Returns ``(Jc, Jj)`` of shapes (n, 2, n) and (n + 1, 2, n).
        """
        phi = self.absolute_angles(q)
        # d/dq of l (sin phi, cos phi) = l (cos phi, -sin phi) A[k]
        dirs = np.column_stack((np.cos(phi), -np.sin(phi)))  # (n, 2)
        link_steps = (self.lengths[:, None] * dirs)[:, :, None] * self.angle_map[:, None, :]  # (n,2,n)
        Jj = np.concatenate((np.zeros((1, 2, self.n)), np.cumsum(link_steps, axis=0)), axis=0)
        Jc = Jj[:-1] + (self.com[:, None] * dirs)[:, :, None] * self.angle_map[:, None, :]
        return Jc, Jj

    def mass_matrix(self, q: Array) -> Array:
        """D(q) from the kinetic energy (2.4), shape (n, n)."""
        Jc, Jj = self._point_jacobians(q)
        D = np.einsum("k,kai,kaj->ij", self.masses, Jc, Jc)
        D += np.einsum("k,kai,kaj->ij", self.joint_masses, Jj, Jj)
        D += self.angle_map.T @ (self.inertias[:, None] * self.angle_map)
        return D

    def potential_energy(self, q: Array) -> float:
        return self.total_mass * self.gravity * float(self.center_of_mass(q)[1])

    def gravity_vector(self, q: Array) -> Array:
        """G(q) = dP/dq, shape (n,)."""
        Jc, Jj = self._point_jacobians(q)
        return self.gravity * (self.masses @ Jc[:, 1, :] + self.joint_masses @ Jj[:, 1, :])

    def extended_mass_matrix(self, q: Array) -> Array:
        """D_e of the free-base model with q_e = (q, z1, z2), shape (n + 2, n + 2).

        Derived from the kinetic energy with the base velocity ``z'`` added to
        every point; corrects the coupling signs of (2.27) (`NOTES.md` item 2).
        """
        Jc, Jj = self._point_jacobians(q)
        n = self.n
        De = np.zeros((n + 2, n + 2))
        De[:n, :n] = self.mass_matrix(q)
        coupling = np.einsum("k,kai->ia", self.masses, Jc) + np.einsum("k,kai->ia", self.joint_masses, Jj)
        De[:n, n:] = coupling
        De[n:, :n] = coupling.T
        De[n:, n:] = self.total_mass * np.eye(2)
        return De

    def swing_foot_jacobian(self, q: Array) -> Array:
        """E_2 = d(swing-foot position)/dq_e of (2.34), shape (2, n + 2)."""
        _, Jj = self._point_jacobians(q)
        return np.hstack((Jj[-1], np.eye(2)))

    def impact_velocities(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """Solve (2.36) for the post-impact velocities before relabeling.

        Returns
        -------
        qd_e_plus : ndarray, shape (n + 2,)
            Joint rates and base velocity just after the impact.
        impulse : ndarray, shape (2,)
            Impulse F_2 [N s] of the ground on the (old) swing foot.
        """
        n = self.n
        De = self.extended_mass_matrix(q)
        E2 = self.swing_foot_jacobian(q)
        lhs = np.zeros((n + 4, n + 4))
        lhs[: n + 2, : n + 2] = De
        lhs[: n + 2, n + 2 :] = -E2.T
        lhs[n + 2 :, : n + 2] = E2
        qde_minus = np.concatenate((np.asarray(qd, dtype=float), np.zeros(2)))
        rhs = np.concatenate((De @ qde_minus, np.zeros(2)))
        sol = np.linalg.solve(lhs, rhs)
        return sol[: n + 2], sol[n + 2 :]

    def angular_momentum(self, q: Array, qd: Array, about: Array, base_velocity: Array | None = None,
                         base: Array | None = None) -> float:
        """Angular momentum [kg m^2/s] of the whole robot about a fixed point.

        ``base`` and ``base_velocity`` are the position and velocity of the
        chain's first joint (zero for the swing phase).
        """
        q = np.asarray(q, dtype=float)
        qd = np.asarray(qd, dtype=float)
        b = np.zeros(2) if base is None else np.asarray(base, dtype=float)
        bv = np.zeros(2) if base_velocity is None else np.asarray(base_velocity, dtype=float)
        Jc, Jj = self._point_jacobians(q)
        rc = self.link_com_positions(q) + b - about
        rj = self.joint_positions(q) + b - about
        vc = Jc @ qd + bv
        vj = Jj @ qd + bv
        cross = lambda r, v: r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0]  # noqa: E731
        spin = self.inertias @ (self.angle_map @ qd)
        # z-component with x right, y up is r_x v_y - r_y v_x; angles grow clockwise
        # in this convention, so the spin enters with a minus sign.
        return float(self.masses @ cross(rc, vc) + self.joint_masses @ cross(rj, vj) - spin)
