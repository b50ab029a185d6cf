"""Every robot of configs/robots/ against MuJoCo: mass matrix and bias forces at random states, to 1e-9.

The MJCF chain is written here, independently of walkctl's exporter: a planar tree of bodies with hinge
joints about +y (rotation about +y turns +z, up, towards +x, forward: the clockwise angles of (2.8)),
each segment along its body's +z, the stance-foot pivot at the origin, gravity -9.81 along z.  MuJoCo's
``qfrc_bias`` is C(q, qd) qd + G(q).
"""

from __future__ import annotations

import numpy as np
import pytest

from .conftest import ROBOT_BLOCKS, load_robot

mujoco = pytest.importorskip("mujoco")


def _mjcf(robot) -> tuple[str, list[int]]:
    """The MJCF of ``robot`` and, for each MuJoCo dof, walkctl's coordinate index."""
    topo = robot.topology
    children: dict[int, list[int]] = {}
    for k, s in enumerate(topo.segments):
        children.setdefault(s.parent, []).append(k)
    masses_at: dict[tuple[int, bool], float] = {}
    for j, m in topo.point_masses:
        _, seg, at_tip = topo.points[j]
        masses_at[(seg, at_tip)] = masses_at.get((seg, at_tip), 0.0) + m
    order: list[int] = []

    def body(k: int, pos: float) -> str:
        s = topo.segments[k]
        order.append(s.coordinate)
        # MuJoCo refuses a body without rotational inertia (a point mass, as three_link_torso's): 1e-12 kg m^2
        # changes the mass matrix by 1e-12, under the comparison's 1e-9
        inertia = max(s.inertia, 1e-12)
        inner = [f'<joint name="j{k}" type="hinge" axis="0 1 0" pos="0 0 0"/>',
                 f'<inertial pos="0 0 {s.com!r}" mass="{s.mass!r}" diaginertia="{inertia!r} {inertia!r} '
                 f'{inertia!r}"/>']
        for (seg, at_tip), m in masses_at.items():
            if seg == k and m > 0:
                z = s.length if at_tip else 0.0
                inner.append(f'<body name="pm{k}{int(at_tip)}" pos="0 0 {z!r}"><inertial pos="0 0 0" mass="{m!r}" '
                             f'diaginertia="1e-12 1e-12 1e-12"/></body>')
        inner += [body(c, s.length) for c in children.get(k, [])]
        return f'<body name="b{k}" pos="0 0 {pos!r}">' + "".join(inner) + "</body>"

    tree = body(0, 0.0)
    xml = (f'<mujoco><option gravity="0 0 {-robot.gravity!r}" integrator="RK4"/>'
           f'<worldbody>{tree}</worldbody></mujoco>')
    return xml, order


@pytest.mark.parametrize("name", ROBOT_BLOCKS)
def test_mass_matrix_and_bias_equal_mujoco(name):
    robot = load_robot(name)
    xml, order = _mjcf(robot)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    assert model.nv == robot.n_dof
    rng = np.random.default_rng(7)
    for _ in range(25):
        q = robot.topology.upright + rng.uniform(-1.0, 1.0, robot.n_dof)
        qd = rng.uniform(-3.0, 3.0, robot.n_dof)
        data.qpos[:] = q[order]
        data.qvel[:] = qd[order]
        mujoco.mj_forward(model, data)
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M)
        ours = robot.mass_matrix(q)[np.ix_(order, order)]
        np.testing.assert_allclose(ours, M, rtol=0, atol=1e-9 * max(1.0, np.abs(M).max()))
        np.testing.assert_allclose(robot.bias(q, qd)[order], data.qfrc_bias, rtol=0,
                                   atol=1e-9 * max(1.0, np.abs(data.qfrc_bias).max()))


@pytest.mark.parametrize("name", ROBOT_BLOCKS)
def test_exported_mjcf_loads_in_mujoco_with_the_same_mass_matrix(name):
    """``walkctl export-model --format mjcf`` writes a free-base planar robot with ground contact; with the base
    fixed, its joint block is walkctl's D (joints named as walkctl's, in MuJoCo's tree order)."""
    from walkctl.robots.mjcf import to_mjcf

    robot = load_robot(name)
    model = mujoco.MjModel.from_xml_string(to_mjcf(robot))
    data = mujoco.MjData(model)
    names = [model.joint(i).name for i in range(model.njnt)]
    assert names[:2] == ["base_x", "base_z"] and sorted(names[2:]) == sorted(robot.joint_names)
    order = [robot.joint_names.index(n) for n in names[2:]]
    q = robot.topology.upright + 0.3
    data.qpos[2:] = q[order]
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    np.testing.assert_allclose(M[2:, 2:], robot.mass_matrix(q)[np.ix_(order, order)], rtol=0,
                               atol=1e-9 * np.abs(M).max())
    assert model.ngeom >= robot.n_dof + 1  # a capsule per segment and the ground
