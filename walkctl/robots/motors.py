"""A robot's motors: their limits, the map from joint angles to motor angles, and the motors' torques.

A table robot may drive its joints through motors that are not its joints (``motors:`` of the table: each motor's
angle a row of ``M @ q``); a robot without that has one motor per actuated joint.
"""

from __future__ import annotations

import numpy as np

from .base import Robot


def actuator_limits(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """(peak torque per motor [N m], largest rate per motor [rad/s]), each of shape (m,); inf where the robot
    states none (a robot without ``torque_limit``/``rate_limit`` attributes is unlimited)."""
    m = robot.n_inputs
    torque = np.asarray(getattr(robot, "torque_limit", np.full(m, np.inf)), dtype=float)
    rate = np.asarray(getattr(robot, "rate_limit", np.full(m, np.inf)), dtype=float)
    return torque.reshape(m), rate.reshape(m)


def motor_map(robot: Robot) -> tuple[np.ndarray, tuple[str, ...]]:
    """(M, names): the motors' angles are ``M @ q``, shape (m, n); without a table's motors, one per actuated
    joint (rows of the identity) named after it."""
    names = tuple(getattr(robot, "joint_names", [f"q{j + 1}" for j in range(robot.n_dof)]))
    rows = getattr(robot, "motor_map", None)
    if rows is None:
        rows = np.zeros((robot.n_inputs, robot.n_dof))
        for i, j in enumerate(robot.actuated):
            rows[i, j] = 1.0
        return rows, tuple(names[j] for j in robot.actuated)
    return np.asarray(rows, dtype=float), tuple(robot.motor_names)  # type: ignore[attr-defined]  # a table's


def motor_torques(robot: Robot, tau: np.ndarray) -> np.ndarray:
    """The motors' torques u [N m] behind generalized torques ``tau`` of the actuated joints, shape (..., m).

    By virtual work :math:`\\tau = M_a^T u`, with :math:`M_a` the motor map's block on the actuated joints
    (:func:`motor_map`), so :math:`u = M_a^{-T} \\tau`; the identity for a robot whose motors are its joints.
    """
    rows, _ = motor_map(robot)
    block = rows[:, list(robot.actuated)]
    tau = np.asarray(tau, dtype=float)
    if np.array_equal(block, np.eye(len(block))):
        return tau
    return np.linalg.solve(block.T, tau.reshape(-1, len(block)).T).T.reshape(tau.shape)
