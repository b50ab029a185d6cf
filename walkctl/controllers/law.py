"""A controller's compiled law, called from Python: what the scipy engine runs, and the pieces the laws share.

Each built-in controller writes its law once, as a ``numba.cfunc`` of signature
:data:`walkctl.numerics.kernel_types.CTRL` in its own module, with the layout of its data declared
(:mod:`walkctl.numerics.kernel_data`).  The compiled engine calls the cfunc by address; the scipy engine calls
the same cfunc through :class:`CompiledLaw`, which gathers the data the engine would pass (the model's
generalized-Acrobot terms ``g`` at the state, its constraints ``C``, the reference table ``R``).  The Python
version of each law that existed before is kept as the plugin's ``oracle_torque``: only the checks
(:func:`walkctl.experiment.check_plugin`) call it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast

import numpy as np

from ..exceptions import SingularityError
from ..linearization.kernels import xi_alpha_beta
from ..numerics.jit import compiled
from ..numerics.kernel_types import CTRL, DYN, GA, GA_BASE, WORK, ControllerKernel, address, run_ctrl, run_dyn, run_ga
from ..trajectories.kernels import reference_terms

if TYPE_CHECKING:
    from ..robots.base import Array, GeneralizedAcrobot, KernelRobot


@compiled
def tracking_errors(t, q, qd, g, C, R):  # noqa: ANN001, ANN201 - numba types
    """(e1, e2, e3, e4, w_ref, mu3, alpha, beta): e = xi - xi_ref of (5.3) and the terms of xi4' = alpha tau +
    beta, from the model's ``g`` and the reference table ``R`` at t."""
    x1, x2, x3, x4, alpha, beta, _ = xi_alpha_beta(g, C, q[0], q[1], qd[0], qd[1])
    r1, r2, r3, r4, w_ref, mu3 = reference_terms(R, t)
    return x1 - r1, x2 - r2, x3 - r3, x4 - r4, w_ref, mu3, alpha, beta


@compiled
def linearizing_input(w, alpha, beta):  # noqa: ANN001, ANN201 - numba types
    """u = (w - beta)/alpha, the input that makes xi4' = w; NaN where alpha = 0 (the singular set)."""
    return (w - beta) / alpha if alpha != 0.0 else math.nan


class CompiledLaw:
    """A controller kernel evaluated from Python at one state, with the data the compiled engine passes it.

    Parameters
    ----------
    kernel : ControllerKernel
        The plugin's kernel (its cfunc, data ``K``, reference and model).
    n_inputs : int
        Entries of ``out`` returned: 1 for a law on a generalized Acrobot (its u), else every actuator.
    """

    def __init__(self, kernel: ControllerKernel, n_inputs: int = 1):
        from ..linearization.kernels import constraint_data
        from ..trajectories.kernels import reference_data

        self.kernel = kernel
        self.addr = address(kernel.function, CTRL, "the controller's kernel")
        self.K = np.ascontiguousarray(kernel.data, dtype=float)
        self.R = reference_data(kernel.reference) if kernel.reference is not None else np.zeros(16)
        model: GeneralizedAcrobot | None = kernel.model
        self.dyn = 0
        if kernel.dynamics is not None:  # a law of the whole robot: g is the robot's dyn output (D, then h)
            rk = kernel.dynamics.kernel()
            n = kernel.dynamics.n_dof
            self.C, self.P, self.ga = np.zeros(16), np.ascontiguousarray(rk.params, dtype=float), 0
            self.dyn = address(rk.dyn, DYN, "the robot's dyn")
            size = n * (n + 1) // 2 + n
        elif model is not None:
            mk = cast("KernelRobot", model.robot).kernel()
            self.C = constraint_data(model)
            self.P = np.ascontiguousarray(mk.params, dtype=float)
            self.ga = address(mk.ga, GA, "the model's ga")
            size = GA_BASE + 3 * len(model.constrained_joints) + 1
        else:
            self.C, self.P, self.ga, size = np.zeros(16), np.zeros(1), 0, GA_BASE + 1
        self.g_size = size
        self.m = n_inputs

    def __call__(self, t: float, q: Array, qd: Array) -> Array:
        """The law's output at (t, q, qd), shape (n_inputs,).

        Raises
        ------
        SingularityError
            Where the kernel returns NaN (alpha(q) = 0: the linearizing feedback is undefined there).
        """
        q = np.ascontiguousarray(q, dtype=float)
        qd = np.ascontiguousarray(qd, dtype=float)
        # buffers of this call: the law stays a pure function, safe in threads
        g, out, work = np.zeros(self.g_size), np.zeros(max(self.m, 1) + 8), np.zeros(WORK)
        if self.ga:
            run_ga(self.ga, self.P, self.C, q[0], q[1], qd[0], qd[1], g)
        elif self.dyn:
            run_dyn(self.dyn, self.P, q, qd, g)
        run_ctrl(self.addr, float(t), q, qd, g, self.C, self.R, self.K, out, work)
        u = out[:self.m]
        if not np.all(np.isfinite(u)):
            raise SingularityError(f"the control law is undefined at t = {t:.6g}, q = {q.tolist()} (alpha(q) = 0 "
                                   f"or a vanishing denominator of the law)")
        return u


class KernelTorque:
    """Mixin of a controller whose ``torque`` is its kernel (:meth:`kernel`), evaluated by :class:`CompiledLaw`.

    The evaluator is built on the first call and left out of pickles (its addresses belong to one process).
    """

    #: entries of the kernel's ``out`` that are the torque (1: the u of a generalized Acrobot)
    kernel_outputs = 1

    def kernel(self) -> ControllerKernel:  # pragma: no cover - every user defines it
        raise NotImplementedError

    def torque(self, t: float, q: Array, qd: Array) -> Array:
        """The law at one instant: the compiled kernel, as the compiled engine runs it."""
        law = self.__dict__.get("_compiled_law")
        if law is None:
            law = self.__dict__["_compiled_law"] = CompiledLaw(self.kernel(), self.kernel_outputs)
        return law(t, q, qd)

    def __getstate__(self) -> dict[str, object]:
        state = dict(self.__dict__)
        state.pop("_compiled_law", None)
        return state

