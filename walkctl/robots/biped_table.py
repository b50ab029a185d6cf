"""A planar biped as data: the segment table of ``robot: {kind: planar_biped}`` and its topology.

A biped is a tree of rigid segments rooted at the stance foot.  Each row of
the table names a segment, its parent segment (``null`` for the stance-side
segment standing on the ground) and the joint at its proximal end, with its
length, mass, centre of mass and inertia.  A segment's absolute angle is its
parent's plus its joint angle, measured as in (2.8): a segment at angle
``a`` points along ``(sin a, cos a)`` from its proximal joint, clockwise
positive, so an upright stance leg has angle 0 and a hanging swing leg pi.

Coordinates: ``q1`` is the stance-foot pivot (the root segment's absolute
angle), ``q2`` the ``hip`` joint, then the other joints in table order, which
for the 4-link gives the order of (2.26).  The stance leg is the path from the
root to the hip, the swing leg the path from the hip to the ``swing_foot``
segment; every other segment hangs off the hip (a torso).  The legs exchange
roles at every impact, so they must mirror each other: swing segment ``i``
(counted from the hip) equals stance segment ``k-1-i`` (counted from the foot)
with its centre of mass measured from the other end.  ``mirror: <segment>``
copies those values.

Everything the relabeling needs follows from the table (:class:`BipedTopology`):
with the absolute angles :math:`\\varphi = A q`, after the impact the old swing
leg is the new stance leg traversed the other way (angle + pi), the old stance
leg the new swing leg, and segments off the legs keep their angles, so

.. math:: \\tilde q = R q + c,\\qquad R = A^{-1} P A,

with P the permutation of the segments' roles and c fixed by the upright
posture, which the relabeling maps onto itself.  For the Acrobot this is the
corrected (2.37)-(2.38): :math:`\\tilde q = (q_1 + q_2 - \\pi, 2\\pi - q_2)`;
for the 4-link the corrected (2.41)-(2.42) (``docs/thesis-corrections.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from ..fields import ASSUMED, Strict, quantity
from ..numerics import Array

_NAME = r"^[A-Za-z_][A-Za-z0-9_]*$"
#: the lightest segment [kg] and the shortest [m] a table may have: a milligram, a micrometre. Below them a
#: segment is no longer a body of a walking robot, and the model's arithmetic stops being meaningful: the mass
#: matrix's determinant scales as m^2 l^4 and the embedding divides by it (1e-300 kg passed ``gt=0`` and
#: divided by zero in linearization/embedding.py). A point without mass is a point mass of 0, not a segment.
MIN_SEGMENT_MASS = 1e-6
MIN_SEGMENT_LENGTH = 1e-6
_Angle = Annotated[float, Field(ge=-10, le=10)]


class SegmentConfig(Strict):
    """One rigid segment: a row of the table."""

    name: str = Field(..., pattern=_NAME, description="segment name, e.g. stance_shank")
    parent: str | None = Field(..., description="the segment it is attached to at that segment's distal end; "
                                                "null for the stance-side segment on the ground")
    joint: str = Field(..., pattern=_NAME, description="name of the joint at the proximal end; its angle is "
                                                       "the segment's angle relative to the parent's (absolute for "
                                                       "the root)")
    mirror: str | None = Field(None, description="copy length, mass, inertia and the centre of mass (measured from "
                                                 "the other end) from this segment of the other leg")
    length: float | None = quantity(None, "m", ASSUMED, "segment length (a micrometre at least)",
                                    ge=MIN_SEGMENT_LENGTH, le=10)
    mass: float | None = quantity(None, "kg", ASSUMED, "segment mass (a milligram at least)", ge=MIN_SEGMENT_MASS,
                                  le=1e3)
    com: float | None = quantity(None, "m", ASSUMED, "distance from the proximal joint to the centre of mass, along "
                                 "the segment", ge=0, le=10)
    inertia: float | None = quantity(None, "kg m^2", ASSUMED + "; null means a uniform rod m l^2/12",
                                     "moment of inertia about the centre of mass", ge=0, le=1e3)
    actuated: bool | None = Field(None, description="whether a motor drives this joint; null: every joint but the "
                                                    "stance-foot pivot")
    range: tuple[_Angle, _Angle] | None = quantity(None, "rad", "project choice", "joint range [lower, upper] "
                                                   "(e.g. no knee hyperextension); null: unlimited")

    @model_validator(mode="after")
    def _values_or_mirror(self) -> "SegmentConfig":
        physical = {"length": self.length, "mass": self.mass, "com": self.com, "inertia": self.inertia}
        if self.mirror is not None:
            given = [k for k, v in physical.items() if v is not None]
            if given:
                raise ValueError(f"segment {self.name!r} mirrors {self.mirror!r}, so it must not set "
                                 f"{', '.join(given)}")
        else:
            missing = [k for k in ("length", "mass", "com") if physical[k] is None]
            if missing:
                raise ValueError(f"segment {self.name!r} needs {', '.join(missing)} (or mirror: <segment>)")
            if self.com is not None and self.length is not None and self.com > self.length:
                raise ValueError(f"segment {self.name!r}: com ({self.com}) must lie on the segment "
                                 f"(length {self.length})")
        if self.range is not None and not self.range[0] < self.range[1]:
            raise ValueError(f"segment {self.name!r}: range {list(self.range)} must be [lower, upper] with "
                             f"lower < upper")
        return self


class PointMassConfig(Strict):
    """A point mass at a joint (the compass gait's hip mass)."""

    at: str = Field(..., description="joint name, or 'swing_foot'")
    mass: float = quantity(..., "kg", ASSUMED, "point mass", ge=0, le=1e3)


_TorqueLimit = Annotated[float, Field(gt=0, le=1e5)]
_RateLimit = Annotated[float, Field(gt=0, le=1e4)]


class MotorConfig(Strict):
    """A motor between two segments: it turns ``between[1]`` relative to ``between[0]``."""

    name: str = Field(..., pattern=_NAME, description="motor name, e.g. stance_hip")
    between: tuple[str, str] = Field(..., description="the two segments it joins: (base, driven)")


class ActuatorsConfig(Strict):
    """The motors' limits: what a walk may ask of them (the feasibility verdict, :mod:`walkctl.analysis.feasibility`,
    and ``saturation: actuator``).  One value for every motor, or a mapping by motor name (motors left out are
    unlimited).

    The motors are the actuated joints unless ``motors`` names them: a robot whose coordinates are not its
    motors' angles (RABBIT's hip motors sit between the torso and each femur, while its coordinate q2 is the
    angle between the femurs) lists them, and its limits hold for the motors' torques and rates.
    """

    torque_limit: _TorqueLimit | dict[str, _TorqueLimit] | None = quantity(
        None, "N m", "the table's source", "peak torque of each actuator, +/-; null: unlimited")
    rate_limit: _RateLimit | dict[str, _RateLimit] | None = quantity(
        None, "rad/s", "the table's source", "largest joint rate of each actuated joint, +/-; null: unlimited")
    source: str = Field(ASSUMED, description="where the limits come from")
    motors: tuple[MotorConfig, ...] | None = Field(
        None, description="the motors, one per actuated joint, each between two segments; null: a motor at each "
                          "actuated joint")


class PlanarBipedConfig(Strict):
    """A planar biped described by a table of segments (robots as data).

    The stance foot is a pivot on the ground; the model is the swing-phase
    model (2.7) of the tree, its impact (2.30)-(2.36) and the relabeling, all
    derived from the table (:mod:`walkctl.robots.planar_biped`).
    """

    kind: Literal["planar_biped"] = "planar_biped"
    description: str = Field("", description="free text")
    source: str = Field(ASSUMED, description="where the numbers of the table come from")
    segments: tuple[SegmentConfig, ...] = Field(..., min_length=2, description="the segment table, parents first")
    point_masses: tuple[PointMassConfig, ...] = Field((), description="point masses at joints")
    hip: str = Field("hip", description="the joint between the legs; its angle is q2")
    swing_foot: str = Field(..., description="the segment whose distal end is the swing foot")
    gravity: float = quantity(9.81, "m/s^2", "standard gravity, rounded", "gravitational acceleration g",
                              gt=0, le=100)
    slope: float = quantity(0.0, "rad", ASSUMED, "ground slope, positive when the ground descends in the walking "
                            "direction", ge=-0.5, le=0.5)
    friction: float = quantity(1.0, "1", ASSUMED, "Coulomb friction coefficient at the stance foot, for the "
                               "friction-cone check of hypothesis H5 (section 2.2)", gt=0, le=10)
    actuators: ActuatorsConfig = Field(default_factory=ActuatorsConfig,
                                       description="the motors' torque and rate limits, with their source")

    @model_validator(mode="after")
    def _consistent(self) -> "PlanarBipedConfig":
        BipedTopology.from_config(self)  # raises ValueError naming the offending rows
        return self

    @property
    def leg_length(self) -> float:
        """Stance foot to hip with straight legs [m]."""
        return BipedTopology.from_config(self).leg_length


def _motors(motors: tuple[MotorConfig, ...] | None, segments: tuple["Segment", ...], names: list[str],
            A: Array) -> tuple[tuple[str, ...], Array]:
    """(motor names, motor map (m, n)): the motors' angles are ``motor_map @ q``.

    Without ``motors`` each actuated joint is a motor (rows of the identity). A motor between segments a and b
    turns b relative to a, so its row is ``A[b] - A[a]`` of the absolute angles ``phi = A q``. By virtual work
    the generalized torques are ``tau = M^T u`` for motor torques u; every motor row must vanish on the passive
    joints and the square block on the actuated ones must be invertible (so u follows from tau).
    """
    n = len(segments)
    by_coord = sorted(segments, key=lambda s: s.coordinate)
    actuated = [s.coordinate for s in by_coord if s.actuated]
    if motors is None:
        rows = np.zeros((len(actuated), n))
        for i, j in enumerate(actuated):
            rows[i, j] = 1.0
        return tuple(by_coord[j].joint for j in actuated), rows
    index = {nm: i for i, nm in enumerate(names)}
    rows = np.zeros((len(motors), n))
    for i, m in enumerate(motors):
        unknown = [s for s in m.between if s not in index]
        if unknown:
            raise ValueError(f"actuators.motors {m.name!r}: {', '.join(unknown)} is not a segment; segments: "
                             f"{', '.join(names)}")
        rows[i] = A[index[m.between[1]]] - A[index[m.between[0]]]
    if len({m.name for m in motors}) != len(motors):
        raise ValueError("actuators.motors: motor names must be unique")
    passive = [j for j in range(n) if j not in actuated]
    if len(motors) != len(actuated) or np.any(rows[:, passive] != 0):
        raise ValueError(f"actuators.motors: there must be one motor per actuated joint ({len(actuated)}), each "
                         f"turning actuated joints only (the stance-foot pivot is passive)")
    if abs(np.linalg.det(rows[:, actuated])) < 1e-9:
        raise ValueError("actuators.motors: the motors' angles must determine the actuated joints (their map is "
                         "singular)")
    return tuple(m.name for m in motors), rows


def _per_motor(limit: float | dict[str, float] | None, motors: tuple[str, ...], name: str) -> tuple[float, ...]:
    """``actuators.<name>`` per motor: the one value, or the mapping's (inf for a motor left out)."""
    if isinstance(limit, dict):
        unknown = sorted(set(limit) - set(motors))
        if unknown:
            raise ValueError(f"actuators.{name} names {', '.join(unknown)}, which is no motor; the motors are "
                             f"{', '.join(motors)}")
        return tuple(float(limit.get(m, math.inf)) for m in motors)
    value = math.inf if limit is None else float(limit)
    return tuple(value for _ in motors)


@dataclass(frozen=True)
class Segment:
    """A resolved row: physical values filled in (mirrors copied, rod inertias computed)."""

    name: str
    joint: str
    parent: int  # index into the table, -1 for the root
    coordinate: int  # index of its joint angle in q
    length: float
    mass: float
    com: float
    inertia: float
    actuated: bool
    range: tuple[float, float] | None


@dataclass(frozen=True)
class BipedTopology:
    """The structure of a biped table: coordinates, legs, points and the relabeling.

    Attributes
    ----------
    segments : tuple of Segment
        In table order (parents before children).
    joint_names : tuple of str
        The joint of each coordinate, ``q = (q1, ..., qn)``.
    angle_map : ndarray, shape (n, n)
        Absolute segment angles ``phi = angle_map @ q``, rows in table order.
    stance_path, swing_path, off_path : tuple of int
        Segment indices: foot to hip, hip to swing foot, the rest.
    points : tuple of (str, int, bool)
        Named points ``(name, segment, at_tip)``: each joint at its segment's
        proximal end, the swing foot and the tips of the other leaf segments.
    point_masses : tuple of (int, float)
        ``(point index, mass)``.
    relabel_matrix, relabel_offset : ndarray
        ``R`` (n, n) and ``c`` (n,) of the relabeling.
    upright : ndarray, shape (n,)
        Straight legs, stance leg vertical, torso upright.
    """

    segments: tuple[Segment, ...]
    joint_names: tuple[str, ...]
    angle_map: Array
    stance_path: tuple[int, ...]
    swing_path: tuple[int, ...]
    off_path: tuple[int, ...]
    points: tuple[tuple[str, int, bool], ...]
    point_masses: tuple[tuple[int, float], ...]
    relabel_matrix: Array
    relabel_offset: Array
    upright: Array
    gravity: float
    slope: float
    friction: float
    source: str = ""
    mirror_of: dict[int, int] = field(default_factory=dict)
    #: per motor: its peak torque [N m] and largest rate [rad/s] (inf: unlimited), its name, and the row of its
    #: angle in q: motor angles = ``motor_map @ q`` (:func:`_motors`)
    torque_limit: tuple[float, ...] = ()
    rate_limit: tuple[float, ...] = ()
    limits_source: str = ""
    motor_names: tuple[str, ...] = ()
    motor_map: Array = field(default_factory=lambda: np.zeros((0, 0)))

    # ------------------------------------------------------------ building
    @classmethod
    def from_config(cls, cfg: PlanarBipedConfig) -> "BipedTopology":
        """Resolve and check a table; ValueError names the row and the rule it breaks."""
        rows = list(cfg.segments)
        names = [r.name for r in rows]
        if len(set(names)) != len(names):
            raise ValueError(f"segment names must be unique, got {names}")
        joints = [r.joint for r in rows]
        if len(set(joints)) != len(joints):
            raise ValueError(f"joint names must be unique, got {joints}")
        if "swing_foot" in joints:
            raise ValueError("'swing_foot' names the swing foot's point; choose another joint name")
        index = {n: i for i, n in enumerate(names)}
        roots = [i for i, r in enumerate(rows) if r.parent is None]
        if len(roots) != 1 or roots[0] != 0:
            raise ValueError("exactly one segment, the first row, must have parent: null (the stance-side segment "
                             f"on the ground); rows with parent null: {[names[i] for i in roots]}")
        parents = [-1]
        for i, r in enumerate(rows[1:], start=1):
            if r.parent not in index or index[r.parent] >= i:
                raise ValueError(f"segment {r.name!r}: parent {r.parent!r} must be a segment listed above it "
                                 f"(segments: {', '.join(names[:i])})")
            parents.append(index[r.parent])
        if cfg.hip not in joints or joints.index(cfg.hip) == 0:
            raise ValueError(f"hip: {cfg.hip!r} must name a joint other than the stance-foot pivot; joints: "
                             f"{', '.join(joints[1:])}")
        if cfg.swing_foot not in index:
            raise ValueError(f"swing_foot: {cfg.swing_foot!r} is not a segment; segments: {', '.join(names)}")
        hip_seg = joints.index(cfg.hip)

        def path_up(i: int) -> list[int]:
            out = [i]
            while parents[out[-1]] != -1:
                out.append(parents[out[-1]])
            return out

        stance = list(reversed(path_up(parents[hip_seg])))  # root .. segment ending at the hip
        swing_up = path_up(index[cfg.swing_foot])
        if hip_seg not in swing_up:
            raise ValueError(f"swing_foot {cfg.swing_foot!r} must hang from the hip joint {cfg.hip!r}")
        swing = list(reversed(swing_up[: swing_up.index(hip_seg) + 1]))  # hip .. swing foot
        if len(stance) != len(swing):
            raise ValueError(f"the legs must mirror each other: the stance leg has {len(stance)} segments "
                             f"({', '.join(names[i] for i in stance)}), the swing leg {len(swing)} "
                             f"({', '.join(names[i] for i in swing)})")
        k = len(stance)
        mirror_of = {}
        for j in range(k):
            mirror_of[stance[j]] = swing[k - 1 - j]
            mirror_of[swing[k - 1 - j]] = stance[j]
        legs = set(stance) | set(swing)
        off = [i for i in range(len(rows)) if i not in legs]
        for i in off:
            p = parents[i]
            if p in legs and p != stance[-1]:
                raise ValueError(f"segment {names[i]!r} hangs from {names[p]!r}; segments off the legs must hang "
                                 f"from the hip (from {names[stance[-1]]!r}) or from each other")

        resolved = cls._resolve(rows, index, mirror_of, parents)
        cls._check_mirrored(resolved, mirror_of, stance, swing)

        # coordinates: pivot, hip, then table order
        order = [0, hip_seg] + [i for i in range(1, len(rows)) if i != hip_seg]
        coord = {seg: c for c, seg in enumerate(order)}
        n = len(rows)
        A = np.zeros((n, n))
        for i in range(n):
            if parents[i] >= 0:
                A[i] = A[parents[i]]
            A[i, coord[i]] += 1.0
        segments = tuple(Segment(name=s.name, joint=s.joint, parent=s.parent, coordinate=coord[i], length=s.length,
                                 mass=s.mass, com=s.com, inertia=s.inertia, actuated=s.actuated, range=s.range)
                         for i, s in enumerate(resolved))
        if segments[0].actuated:
            raise ValueError(f"segment {names[0]!r}: the stance-foot pivot {joints[0]!r} cannot be actuated "
                             f"(the foot is a passive pivot, section 2.2)")

        points = [(rows[i].joint, i, False) for i in range(n)]
        points.append(("swing_foot", index[cfg.swing_foot], True))
        children = {p for p in parents if p >= 0}
        points += [(f"{names[i]}_tip", i, True) for i in range(n) if i not in children and i != index[cfg.swing_foot]]
        point_index = {p[0]: j for j, p in enumerate(points)}
        masses = []
        for pm in cfg.point_masses:
            if pm.at not in point_index or pm.at.endswith("_tip"):
                raise ValueError(f"point mass at {pm.at!r}: accepted are the joints {', '.join(joints)} and "
                                 f"'swing_foot'")
            masses.append((point_index[pm.at], float(pm.mass)))
        cls._check_point_masses(masses, points, mirror_of, stance, swing, rows)

        R, c, up = cls._relabeling(A, stance, swing, off, coord, n)
        motor_names, motor_map = _motors(cfg.actuators.motors, segments, names, A)
        torque = _per_motor(cfg.actuators.torque_limit, motor_names, "torque_limit")
        rate = _per_motor(cfg.actuators.rate_limit, motor_names, "rate_limit")
        return cls(segments=segments, joint_names=tuple(rows[i].joint for i in order), angle_map=A,
                   stance_path=tuple(stance), swing_path=tuple(swing), off_path=tuple(off), points=tuple(points),
                   point_masses=tuple(masses), relabel_matrix=R, relabel_offset=c, upright=up,
                   gravity=float(cfg.gravity), slope=float(cfg.slope), friction=float(cfg.friction),
                   source=cfg.source, mirror_of=mirror_of, torque_limit=torque, rate_limit=rate,
                   limits_source=cfg.actuators.source, motor_names=motor_names, motor_map=motor_map)

    @staticmethod
    def _resolve(rows: list[SegmentConfig], index: dict[str, int], mirror_of: dict[int, int],
                 parents: list[int]) -> list[Segment]:
        out: list[Segment] = []
        values: dict[int, tuple[float, float, float, float]] = {}
        for i, r in enumerate(rows):
            if r.mirror is None:
                inertia = r.inertia if r.inertia is not None else r.mass * r.length ** 2 / 12.0  # type: ignore[operator]  # no mirror: set
                values[i] = (float(r.length), float(r.mass), float(r.com), float(inertia))  # type: ignore[arg-type]  # no mirror: set
        for i, r in enumerate(rows):
            if r.mirror is not None:
                j = index.get(r.mirror)
                if j is None or mirror_of.get(i) != j:
                    expected = rows[mirror_of[i]].name if i in mirror_of else None
                    raise ValueError(f"segment {r.name!r}: mirror {r.mirror!r} must be its counterpart on the other "
                                     f"leg ({expected!r})" if expected else
                                     f"segment {r.name!r} is not on a leg, so it cannot mirror another segment")
                if j not in values:
                    raise ValueError(f"segment {r.name!r} mirrors {r.mirror!r}, which mirrors it back; give one "
                                     f"of them its values")
                length, mass, com, inertia = values[j]
                values[i] = (length, mass, length - com, inertia)
        for i, r in enumerate(rows):
            length, mass, com, inertia = values[i]
            actuated = (i != 0) if r.actuated is None else bool(r.actuated)
            out.append(Segment(r.name, r.joint, parents[i], -1, length, mass, com, inertia, actuated, r.range))
        return out

    @staticmethod
    def _check_mirrored(segs: list[Segment], mirror_of: dict[int, int], stance: list[int], swing: list[int]) -> None:
        for s in stance:
            w = mirror_of[s]
            a, b = segs[s], segs[w]
            checks = [("length", a.length, b.length), ("mass", a.mass, b.mass), ("inertia", a.inertia, b.inertia),
                      ("com", a.length - a.com, b.com)]
            for name, x, y in checks:
                if not math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-12):
                    what = (f"com of {b.name!r} ({b.com}) must equal length - com of {a.name!r} ({x})"
                            if name == "com" else f"{name} of {b.name!r} ({y}) must equal that of {a.name!r} ({x})")
                    raise ValueError(f"the legs exchange roles at every impact, so they must mirror each other: "
                                     f"{what}; or write mirror: {a.name}")
            if a.actuated != b.actuated and s != stance[0]:
                raise ValueError(f"joints {a.joint!r} and {b.joint!r} mirror each other and must both be actuated "
                                 f"or both passive")

    @staticmethod
    def _check_point_masses(masses: list[tuple[int, float]], points: list[tuple[str, int, bool]],
                            mirror_of: dict[int, int], stance: list[int], swing: list[int],
                            rows: list[SegmentConfig]) -> None:
        # stance-leg points from the foot: proximal ends of stance[0..k-1]; swing-leg points from the foot:
        # the swing foot, then the proximal ends of swing[k-1..1]; the hip maps onto itself
        stance_pts = [next(j for j, p in enumerate(points) if p[1] == s and not p[2]) for s in stance]
        swing_pts = [next(j for j, p in enumerate(points) if p[0] == "swing_foot")] + [
            next(j for j, p in enumerate(points) if p[1] == w and not p[2]) for w in reversed(swing[1:])]
        pairs = dict(zip(stance_pts, swing_pts)) | dict(zip(swing_pts, stance_pts))
        total: dict[int, float] = {}
        for j, m in masses:
            total[j] = total.get(j, 0.0) + m
        for j, m in total.items():
            other = pairs.get(j)
            if other is not None and not math.isclose(total.get(other, 0.0), m, rel_tol=1e-12, abs_tol=1e-12):
                raise ValueError(f"point masses must mirror: {m} kg at {points[j][0]!r} but "
                                 f"{total.get(other, 0.0)} kg at {points[other][0]!r}")

    @staticmethod
    def _relabeling(A: Array, stance: list[int], swing: list[int], off: list[int], coord: dict[int, int],
                    n: int) -> tuple[Array, Array, Array]:
        k = len(stance)
        P = np.zeros((n, n))
        flip = np.zeros(n)
        for j in range(k):
            P[stance[j], swing[k - 1 - j]] = 1.0  # new stance segment j <- old swing segment, reversed
            P[swing[k - 1 - j], stance[j]] = 1.0
            flip[stance[j]] = flip[swing[k - 1 - j]] = math.pi
        for o in off:
            P[o, o] = 1.0
        A_inv = np.linalg.inv(A)
        R = np.rint(A_inv @ P @ A)
        phi_up = np.zeros(n)
        phi_up[swing] = math.pi
        up = A_inv @ phi_up
        c = up - R @ up
        # the offset differs from A^-1 (pi flip) only by whole turns per coordinate
        turns = (c - A_inv @ flip) / (2 * math.pi)
        if not np.allclose(turns, np.rint(turns), atol=1e-9):
            raise ValueError("internal: the relabeling offset is not a whole number of turns")  # pragma: no cover
        return R, c, up

    # -------------------------------------------------------------- queries
    @property
    def n(self) -> int:
        return len(self.segments)

    @property
    def leg_length(self) -> float:
        return float(sum(self.segments[i].length for i in self.stance_path))

    @property
    def actuated(self) -> tuple[int, ...]:
        """Coordinates driven by a motor, in coordinate order."""
        by_coord = sorted(self.segments, key=lambda s: s.coordinate)
        return tuple(s.coordinate for s in by_coord if s.actuated)

    @property
    def input_matrix(self) -> Array:
        """B of D qdd + C qd + G = B tau, shape (n, n_inputs)."""
        act = self.actuated
        B = np.zeros((self.n, len(act)))
        for col, j in enumerate(act):
            B[j, col] = 1.0
        return B

    @property
    def ranges(self) -> tuple[tuple[float, float] | None, ...]:
        """Joint ranges in coordinate order."""
        by_coord = sorted(self.segments, key=lambda s: s.coordinate)
        return tuple(s.range for s in by_coord)

    @property
    def total_mass(self) -> float:
        return float(sum(s.mass for s in self.segments) + sum(m for _, m in self.point_masses))

    @property
    def parameters(self) -> tuple[float, ...]:
        """The flat parameter tuple of the generated model: (m, l, c, I) per segment, point masses, g."""
        out: list[float] = []
        for s in self.segments:
            out += [s.mass, s.length, s.com, s.inertia]
        out += [m for _, m in self.point_masses]
        out.append(self.gravity)
        return tuple(float(v) for v in out)

    def structure(self) -> dict[str, object]:
        """What the generated code depends on (not the numbers): the key of the model cache."""
        return {"parents": [s.parent for s in self.segments], "coordinates": [s.coordinate for s in self.segments],
                "points": [[p[1], p[2]] for p in self.points], "point_masses": [j for j, _ in self.point_masses],
                "swing_foot": next(p[1] for p in self.points if p[0] == "swing_foot"),
                "hip": self.segments[self.stance_path[-1]].name}

    def relabel(self, q: Array, qd: Array) -> tuple[Array, Array]:
        """The corrected (2.37)-(2.38)/(2.41)-(2.42) for this table: ``(R q + c, R qd)``."""
        q = np.asarray(q, dtype=float)
        qd = np.asarray(qd, dtype=float)
        return self.relabel_matrix @ q + self.relabel_offset, self.relabel_matrix @ qd
