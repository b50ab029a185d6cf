"""An observer's compiled law, called from Python: what the scipy engine runs.

Each built-in observer writes its law once, as the cfuncs of :data:`walkctl.numerics.kernel_types.OBS_ESTIMATE`,
``OBS_DERIVATIVE``, ``OBS_IMPACT`` and ``OBS_LATCH`` in its own module (the sensors' in :mod:`.sensor_kernels`).
The compiled engine calls them by address; the scipy engine calls the same cfuncs through
:class:`KernelObserver`, which passes the data the engine's loop passes (the model's ga, impact and accel
addresses, its parameters ``P`` and constraints ``C``, the observer's data ``O`` and the sensors' state ``S``).
The Python laws that existed before are kept as the observer's ``oracle_estimate``, ``oracle_derivative``,
``oracle_impact`` and ``oracle_latch``: test oracles, which no engine calls.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..numerics.kernel_types import (
    ACCEL,
    GA,
    IMPACT,
    OBS_DERIVATIVE,
    OBS_ESTIMATE,
    OBS_IMPACT,
    OBS_LATCH,
    WORK,
    address,
    run_derivative,
    run_estimate,
    run_latch,
    run_obs_impact,
)
from ..robots.base import Array
from .kernels import AT, RT, SENSOR_ROW

if TYPE_CHECKING:
    from ..numerics.kernel_types import ObserverKernel

#: s of global time the sensors' noise tables cover at first (doubled whenever a latch goes past them)
NOISE_HORIZON = 8.0


class CompiledObserver:
    """An observer's kernels with the data the compiled engine passes them (everything but S).

    Parameters
    ----------
    observer : object
        An observer with ``kernel(horizon)`` (an :class:`~walkctl.numerics.kernel_types.ObserverKernel`) and,
        unless it has no state, ``model`` (its generalized Acrobot).
    horizon : float
        Global time [s] the noise tables cover.
    """

    def __init__(self, observer: KernelObserver, horizon: float):
        from ..linearization.kernels import constraint_data

        ok = observer.kernel(horizon)
        self.horizon = float(horizon)
        self.state = np.ascontiguousarray(ok.state, dtype=float)
        self.nz = int(ok.n_states)
        self.est = address(ok.estimate, OBS_ESTIMATE, "the observer's estimate")
        self.der = address(ok.derivative, OBS_DERIVATIVE, "the observer's derivative")
        self.imp = address(ok.impact, OBS_IMPACT, "the observer's impact")
        self.latch = address(ok.latch, OBS_LATCH, "the observer's latch")
        self.O = np.ascontiguousarray(ok.data, dtype=float)
        model = getattr(observer, "model", None)
        if model is not None:
            mk = model.robot.kernel()
            self.P = np.ascontiguousarray(mk.params, dtype=float)
            self.C = constraint_data(model)
            self.ga = address(mk.ga, GA, "the model's ga")
            self.robot_impact = address(mk.impact, IMPACT, "the model's impact")
            self.accel = address(ok.robot_accel or mk.accel, ACCEL, "the observer's robot accel")
        else:  # no state: the kernels read nothing
            self.P, self.C = np.zeros(1), np.zeros(16)
            self.ga = self.robot_impact = self.accel = 0
        #: (rate, table length) of every noisy sampled sensor
        self.tables: list[tuple[float, int]] = []
        if model is not None:
            for i in range(int(self.O[AT.n_sensors])):
                r = int(self.O[AT.sensors]) + SENSOR_ROW * i
                if self.O[r + RT.noise_std] != 0.0 and self.O[r + RT.rate] != 0.0:
                    self.tables.append((float(self.O[r + RT.rate]), int(self.O[r + RT.table_length])))
        self.sampled = model is not None and bool(getattr(observer, "sample_period", None))

    def covers(self, t_global: float) -> bool:
        """Whether every noise table holds the sample at ``t_global``."""
        return all(int(math.floor(t_global * rate + 1e-9)) < length for rate, length in self.tables)


class KernelObserver:
    """Mixin of an observer whose ``estimate``, ``derivative``, ``impact`` and ``latch`` are its kernels.

    The sensors' state S (``sensor_state``) is the observer's; the evaluator (:class:`CompiledObserver`) is
    built on the first call, rebuilt with longer noise tables when a latch goes past them, and left out of
    pickles (its addresses belong to one process).
    """

    n_states: int

    def kernel(self, horizon: float) -> ObserverKernel:  # pragma: no cover - every user defines it
        raise NotImplementedError

    def _compiled(self, t_global: float = 0.0) -> CompiledObserver:
        c: CompiledObserver | None = self.__dict__.get("_compiled_observer")
        if c is None or not c.covers(t_global):
            horizon = NOISE_HORIZON if c is None else c.horizon
            while horizon <= t_global:
                horizon *= 2.0
            c = self.__dict__["_compiled_observer"] = CompiledObserver(self, horizon)
            if self.__dict__.get("sensor_state") is None:
                self.__dict__["sensor_state"] = c.state.copy()
        return c

    def _ready(self) -> tuple[CompiledObserver, Array]:
        c = self._compiled()
        if c.sampled and not self.__dict__.get("_latched", False):
            raise RuntimeError(f"{type(self).__name__}: sensors read before their first sample")
        return c, self.__dict__["sensor_state"]

    @staticmethod
    def _state(q: Array, qd: Array, z: Array) -> Array:
        return np.ascontiguousarray(np.concatenate((q, qd, z)), dtype=float)

    def estimate(self, t: float, q: Array, qd: Array, z: Array) -> tuple[Array, Array]:
        """(q_hat, qd_hat): the compiled estimate, as the compiled engine runs it."""
        c, S = self._ready()
        n = len(q)
        out, work = np.zeros(2 * n), np.zeros(WORK)
        run_estimate(c.est, c.ga, float(t), self._state(q, qd, z), S, c.O, c.P, c.C, out, work)
        return out[:n], out[n:]

    def derivative(self, t: float, q: Array, qd: Array, z: Array, tau: Array) -> Array:
        """z': the compiled derivative under the applied torques ``tau``."""
        c, S = self._ready()
        out, work = np.zeros(c.nz), np.zeros(WORK)
        run_derivative(c.der, c.ga, c.accel, float(t), self._state(q, qd, z),
                       np.ascontiguousarray(tau, dtype=float), S, c.O, c.P, c.C, out, work)
        return out

    def impact(self, q: Array, qd: Array, z: Array) -> Array:
        """z+: the compiled impact map of the estimate."""
        c, S = self._ready()
        out, work = np.zeros(c.nz), np.zeros(WORK)
        run_obs_impact(c.imp, c.ga, c.robot_impact, self._state(q, qd, z), S, c.O, c.P, c.C, out, work)
        return out

    def latch(self, t_global: float, q: Array, qd: Array) -> None:
        """Sample the sensors at ``t_global`` into ``sensor_state`` (the compiled latch)."""
        c = self._compiled(float(t_global))
        run_latch(c.latch, float(t_global), self._state(q, qd, np.zeros(0)), self.__dict__["sensor_state"], c.O)
        self.__dict__["_latched"] = True

    def __getstate__(self) -> dict[str, object]:
        state = dict(self.__dict__)
        state.pop("_compiled_observer", None)
        return state
