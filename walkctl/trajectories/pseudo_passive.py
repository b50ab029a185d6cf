"""Pseudo-passive reference step of section 4.1.1, registered as ``pseudo_passive``.

Design, with the symmetric posture of :func:`~.reference_step.symmetric_posture`:

* xi1(0), xi3(0) from q(0) by (3.32); xi1(T), xi3(T) from q(T);
* w_ref = 0, so xi3 is linear in t and xi4 = (xi3(T) - xi3(0)) / T is constant:
  the centre of mass moves forward at constant speed, since xi3 = g M x_c
  (`NOTES.md` item 3);
* xi2(0) is tuned by Brent's method so that the swing foot lands at t = T
  (:func:`~.tuning.tune_step`).
"""

from __future__ import annotations

from ..robots.acrobot import Acrobot
from .reference_step import ReferenceStep
from .tuning import StepGeometry, tune_step


class PseudoPassiveReference:
    """Namespace of the pseudo-passive design; :meth:`tune` returns a :class:`ReferenceStep`."""

    @staticmethod
    def design(geometry: StepGeometry):
        x3_0, x3_T = geometry.xi3()
        xi4 = (x3_T - x3_0) / geometry.step_time
        return lambda xi2_0: (geometry.velocities(xi2_0, xi4), (0.0, 0.0))

    @classmethod
    def tune(cls, robot: Acrobot, step_length: float, step_time: float, *,
             xi2_bracket: tuple[float, float] | None = None, root_tolerance: float = 1e-13,
             rtol: float = 1e-12, atol: float = 1e-12, horizon: float = 1.6, samples: int = 2001,
             xi2_0: float | None = None) -> ReferenceStep:
        """Tune xi2(0) (unless ``xi2_0`` is given) and build the reference step.

        Parameters
        ----------
        robot : Acrobot
        step_length, step_time : float
            D [m] and T [s].
        xi2_bracket : (float, float), optional
            Interval searched for xi2(0) [kg m^2/s]; by default one is found around an estimate.
        xi2_0 : float, optional
            Skip the tuning (a reference reloaded from a result file).
        """
        geometry = StepGeometry(robot, step_length, step_time)
        return tune_step(geometry, cls.design(geometry), kind="pseudo_passive", xi2_bracket=xi2_bracket,
                         root_tolerance=root_tolerance, rtol=rtol, atol=atol, horizon=horizon, samples=samples,
                         xi2_0=xi2_0)
