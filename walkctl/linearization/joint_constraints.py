"""Constraining functions phi_k(q2) of the joints beyond q1, q2 (sections 3.2, 4.1.2 and 4.2.2).

Every joint of a biped other than the pivot q1 and the hip q2 (the 4-link's
knees, the 5-link's knees and torso) follows a constraint ``q_k = phi_k(q2)``,
which turns the robot into a generalized Acrobot (section 3.2).  The thesis
writes them for the 4-link knees only.

The printed family (4.3),

.. math:: \\phi = 16 b\\,\\frac{(q_2-q_{2_0})^2(q_2-q_{2_T})^2}{(q_{2_T}-q_{2_0})^4} + q_{0},

has zero slope at both ends of the step, so it cannot give the end slopes
b3, b4, f3, f4 of (4.27)-(4.28) that the multi-step gait needs (``docs/thesis-corrections.md``,
(4.3)).  :class:`JointConstraint` is the quartic in the step fraction
:math:`s = (q_2 - q_{2_0})/(q_{2_T} - q_{2_0})` that matches the two end values, the two end
slopes and a mid-step bend:

.. math:: \\phi(s) = H(s) + 16 b\\, s^2 (1-s)^2,

with H the cubic Hermite interpolant of the end values and slopes.  The bump
vanishes with zero slope at both ends, so it leaves them alone and adds b at
mid-step; with zero slopes and equal end values this is exactly (4.3).
Every evaluation works on floats, numpy arrays and Taylor jets.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np

from ..numerics import Array, Description
from ..numerics.jets import RealT

#: the quartic holds on [-END_BAND, 1 + END_BAND] in s, continued beyond by its tangents there (phi and phi'
#: continuous).  A reference step starts at s = 0 and lands at s = 1 by construction; the shipped 4- and
#: 5-link steps overshoot to s = 1.016-1.071 and come back.  With the switch exactly at s = 1 the rounding of
#: q2(T) (s(T) - 1 = -4.8e-12 with numpy's SkylakeX BLAS kernels, +3.6e-12 with its Sandybridge ones, on the
#: 4-link) chose the branch at t = T, and with it the jet of phi'' there, mu3'(T), M_2 of (5.19) and the
#: designed K~1: -41.94 against -39.69 (docs/thesis-corrections.md, "Rounding at the step's ends").  With the
#: switch END_BAND past the ends, |s(T) - 1| <= 1.4e-11 on every kernel (measured on the 4-link pseudo-passive
#: and multi-step steps and the 5-link), 7000 times inside the band, and K~1 agrees to 1e-10 between kernels;
#: the tangent's slope moves by phi'' END_BAND, so over an overshoot of 0.07 phi moves by up to 7e-9 rad and
#: the tuned xi2(0) by 1.6e-10 (relative).
END_BAND = 1e-7


@dataclass(frozen=True)
class JointConstraint:
    """phi(q2) = sum_k c_k s^k, s = (q2 - q2_start)/(q2_end - q2_start).

    Attributes
    ----------
    q2_start, q2_end : float
        Hip angle at the start and at the end of the step [rad].
    coefficients : tuple of 5 floats
        c_0..c_4 of the quartic in s [rad].
    """

    q2_start: float
    q2_end: float
    coefficients: tuple[float, float, float, float, float]

    @classmethod
    def matching(cls, q2_start: float, q2_end: float, *, start_value: float, end_value: float,
                 start_slope: float = 0.0, end_slope: float = 0.0, bend: float = 0.0) -> "JointConstraint":
        """The quartic through the end values with the end slopes dphi/dq2 and the bend ``b`` [rad]."""
        span = q2_end - q2_start
        if span == 0.0:
            raise ValueError("a knee constraint needs q2_start != q2_end")
        m0, m1 = start_slope * span, end_slope * span  # slopes in s
        # ascending powers of s: Hermite basis h00, h10, h01, h11 and the bump 16 s^2 (1-s)^2
        h00 = np.array([1.0, 0.0, -3.0, 2.0, 0.0])
        h10 = np.array([0.0, 1.0, -2.0, 1.0, 0.0])
        h01 = np.array([0.0, 0.0, 3.0, -2.0, 0.0])
        h11 = np.array([0.0, 0.0, -1.0, 1.0, 0.0])
        bump = 16.0 * np.array([0.0, 0.0, 1.0, -2.0, 1.0])
        c = start_value * h00 + m0 * h10 + end_value * h01 + m1 * h11 + bend * bump
        return cls(float(q2_start), float(q2_end), tuple(float(x) for x in c))  # type: ignore[arg-type]  # 5 of them

    @classmethod
    def printed(cls, q2_start: float, q2_end: float, value: float, bend: float) -> "JointConstraint":
        """(4.3): equal end values ``value``, zero end slopes, bend ``b``."""
        return cls.matching(q2_start, q2_end, start_value=value, end_value=value, bend=bend)

    def evaluate(self, q2: RealT) -> tuple[RealT, RealT, RealT]:
        """(phi, dphi/dq2, d^2 phi/dq2^2) at q2 (float, array or jet).

        Outside the step (s < 0 or s > 1, beyond :data:`END_BAND`) phi continues as the
        tangent line of its end: a late or overshooting step keeps finite knee commands
        instead of following the quartic's s^4 growth.
        """
        inv = 1.0 / (self.q2_end - self.q2_start)
        s = (q2 - self.q2_start) * inv
        if isinstance(s, float) and -END_BAND <= s <= 1.0 + END_BAND:  # the hot path: a float inside the step
            return self._quartic(s, inv)
        s0 = cast("float | Array", s.c[0] if hasattr(s, "c") else s)  # a jet: its value (a float or array)
        if isinstance(s0, np.ndarray):
            from ..numerics.jets import select

            inside = self._quartic(s, inv)
            on_quartic = (s0 >= -END_BAND) & (s0 <= 1.0 + END_BAND)
            out = [select(on_quartic, a, b) for a, b in zip(inside, self._tangent(s, inv))]
            return out[0], out[1], out[2]
        if -END_BAND <= s0 <= 1.0 + END_BAND:
            return self._quartic(s, inv)
        return self._tangent(s, inv)

    def _quartic(self, s: RealT, inv: float) -> tuple[RealT, RealT, RealT]:
        c0, c1, c2, c3, c4 = self.coefficients
        value = (((c4 * s + c3) * s + c2) * s + c1) * s + c0
        slope = (((4.0 * c4 * s + 3.0 * c3) * s + 2.0 * c2) * s + c1) * inv
        curvature = ((12.0 * c4 * s + 6.0 * c3) * s + 2.0 * c2) * (inv * inv)
        return value, slope, curvature

    def _tangent(self, s: RealT, inv: float) -> tuple[RealT, RealT, RealT]:
        s0 = cast("float | Array", s.c[0] if hasattr(s, "c") else s)  # a jet: its value (a float or array)
        hi, lo = 1.0 + END_BAND, -END_BAND  # tangent where the quartic ends: phi and phi' continuous
        end: RealT | Array | float = (np.where(np.asarray(s0) > 1.0, hi, lo) if isinstance(s0, np.ndarray)
                                      else (hi if s0 > 1 else lo))
        v, d, _ = self._quartic(cast(RealT, end), inv)  # an array for a jet of many times: broadcast as s
        return v + d * (s - cast(RealT, end)) / inv, d + 0.0 * s, 0.0 * s

    def __call__(self, q2: RealT) -> RealT:
        return self.evaluate(q2)[0]

    def describe(self) -> Description:
        return {"q2_start": self.q2_start, "q2_end": self.q2_end, "coefficients": list(self.coefficients)}


#: the 0.1.0 name, kept for one release
KneeConstraint = JointConstraint
