"""Any walkctl robot as MuJoCo MJCF (``walkctl export-model ROBOT --format mjcf``).

The robot stands on a free planar base at the stance foot (slides ``base_x``
and ``base_z``), so the file can be simulated in MuJoCo with ground contact;
the joints carry walkctl's names and angle conventions (hinges about +y,
which turn +z, up, towards +x, forward: the clockwise angles of (2.8)), each
segment along its body's +z.  MuJoCo orders the joints along the tree, so a
joint's index can differ from walkctl's coordinate order: match them by name.
With the base held fixed, the joint block of MuJoCo's mass matrix is walkctl's
D(q) (tested against MuJoCo in ``tests/test_mujoco.py``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast
from xml.sax.saxutils import quoteattr

if TYPE_CHECKING:
    from .base import Robot
    from .planar_biped import PlanarBiped


def to_mjcf(robot: Robot, radius: float = 0.02) -> str:
    """The MJCF text of ``robot`` (a :class:`~walkctl.robots.planar_biped.PlanarBiped`) on its sloped ground."""
    topo = cast("PlanarBiped", robot).topology  # a robot with a segment table
    children: dict[int, list[int]] = {}
    for k, s in enumerate(topo.segments):
        children.setdefault(s.parent, []).append(k)
    point_mass: dict[tuple[int, bool], float] = {}
    for j, m in topo.point_masses:
        _, seg, at_tip = topo.points[j]
        point_mass[(seg, at_tip)] = point_mass.get((seg, at_tip), 0.0) + m

    tree_order: list[int] = []  # walkctl coordinate of each MuJoCo joint, in MuJoCo's order

    def body(k: int, z: float, depth: int) -> list[str]:
        s = topo.segments[k]
        tree_order.append(s.coordinate)
        pad = "  " * depth
        inertia = max(s.inertia, 1e-9)
        lines = [f'{pad}<body name={quoteattr(s.name)} pos="0 0 {z!r}">',
                 f'{pad}  <joint name={quoteattr(s.joint)} type="hinge" axis="0 1 0"'
                 + (f' range="{s.range[0]!r} {s.range[1]!r}" limited="true"' if s.range else "") + "/>",
                 f'{pad}  <inertial pos="0 0 {s.com!r}" mass="{s.mass!r}" diaginertia="{inertia!r} {inertia!r} '
                 f'{inertia!r}"/>',
                 f'{pad}  <geom type="capsule" fromto="0 0 0 0 0 {s.length!r}" size="{radius!r}" mass="0"/>']
        for (seg, at_tip), m in point_mass.items():
            if seg == k and m > 0:
                lines.append(f'{pad}  <body pos="0 0 {s.length if at_tip else 0.0!r}"><inertial pos="0 0 0" '
                             f'mass="{m!r}" diaginertia="1e-9 1e-9 1e-9"/><geom type="sphere" size="{2 * radius!r}" '
                             f'mass="0"/></body>')
        for c in children.get(k, []):
            lines += body(c, s.length, depth + 1)
        lines.append(f"{pad}</body>")
        return lines

    slope = topo.slope
    ground = f'<geom name="ground" type="plane" size="20 2 0.1" euler="0 {math.degrees(slope)!r} 0"/>'
    root = body(0, 0.0, 3)
    q0 = topo.upright[tree_order]
    lines = ['<mujoco model="walkctl">', f"  <!-- {topo.source} -->", '  <compiler angle="radian"/>',
             f'  <option gravity="0 0 {-robot.gravity!r}" timestep="0.0005"/>', "  <worldbody>", f"    {ground}",
             '    <body name="base" pos="0 0 0">',
             '      <joint name="base_x" type="slide" axis="1 0 0"/>',
             '      <joint name="base_z" type="slide" axis="0 0 1"/>',
             '      <inertial pos="0 0 0" mass="1e-6" diaginertia="1e-9 1e-9 1e-9"/>',
             *root, "    </body>", "  </worldbody>",
             f'  <keyframe><key name="upright" qpos="0 0 {" ".join(repr(float(v)) for v in q0)}"/></keyframe>',
             "</mujoco>"]
    return "\n".join(lines) + "\n"
