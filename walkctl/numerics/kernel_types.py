"""Signatures of the kernels a plugin provides to the compiled engine.

A plugin that can run in compiled code has a method ``kernel()`` that returns
its ``numba.cfunc`` entry points (compiled with ``cache=True``) and its data as
float64 arrays.  The engine calls them by address (:func:`caller`), so a
kernel never sees another plugin's code, only its data, and the engine and
every kernel are compiled once and cached, whatever they are combined with.
(numba's first-class function values would do the same, but a function value
passed on into a cfunc costs about 70 ns per call; a raw address costs 5.)  The shapes: ``q``, ``qd`` (n,), ``tau`` (m,), the state
``x = (q, qd, z)`` (2n + nz,), scratch ``work`` (at least :data:`WORK` floats).

Robot (the generated module of a biped's structure, :mod:`walkctl.robots.biped_codegen`)
    ``accel(P, x, tau, qdd)``, ``guard(P, q, out4)`` (swing foot and hip
    positions), ``impact(P, q, qd, out)`` ((2.36): qd_e+ then the impulse),
    ``push(P, q, out)`` (D^-1 J_hip^T, n x 2), ``dyn(P, q, qd, out)`` (D's upper
    triangle, then h), ``ga(P, C, q1, q2, qd1, qd2, out)`` (the generalized
    Acrobot: the 10 embedded terms, then phi, phi', phi'' of every constrained
    joint, then d^2 d11 / dq2^2).
Controller
    ``ctrl(t, q, qd, g, C, R, K, out, work)``: the input ``u`` of the
    generalized Acrobot in ``out[0]`` (wrapped into the joint torques by the
    constrained-joint loop), or every joint torque for a controller that needs
    no linearization; ``g`` is the ``ga`` output of the model at (q, qd)
    (computed once by the engine), ``C`` the model's constraints, ``R`` the
    reference table, ``K`` the controller's data.
Observer
    ``estimate(ga, t, x, S, O, P, C, out, work)`` -> (q_hat, qd_hat);
    ``derivative(ga, t, x, tau, S, O, P, C, out, work)`` -> z';
    ``impact(ga, imp, x, S, O, P, C, out, work)`` -> z+;
    ``latch(t_global, x, S, O)``: sample the sensors into ``S``.  ``ga`` and
    ``imp`` are the addresses of the model's kernels, called with
    :data:`call_ga` and :data:`call_impact`.
Saturation
    data only: the limits per actuator (infinite for none).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from . import jit_cache  # noqa: F401  (numba's cache keyed by every kernel source: before any cache=True)
from .jit import compiled
from .kernel_data import Argument, Layout, Slot

if TYPE_CHECKING:
    from numba.core.ccallback import CFunc
    from numba.core.extending import _Intrinsic
    from numba.core.typing import Signature
    from numba.core.typing.context import BaseContext

    from ..robots.base import GeneralizedAcrobot, KernelRobot
    from ..trajectories.reference_step import ReferenceStep

A = types.float64[::1]
F8 = types.float64
I8 = types.int64

ACCEL = types.void(A, A, A, A)
GUARD = types.void(A, A, A)
IMPACT = types.void(A, A, A, A)
PUSH = types.void(A, A, A)
DYN = types.void(A, A, A, A)
GA = types.void(A, A, F8, F8, F8, F8, A)
CTRL = types.void(F8, A, A, A, A, A, A, A, A)
OBS_ESTIMATE = types.void(I8, F8, A, A, A, A, A, A, A)
OBS_DERIVATIVE = types.void(I8, I8, F8, A, A, A, A, A, A, A, A)
OBS_IMPACT = types.void(I8, I8, A, A, A, A, A, A, A)
OBS_LATCH = types.void(F8, A, A, A)


def caller(signature: Signature) -> _Intrinsic[Callable[..., object]]:
    """An intrinsic ``call(address, *args)`` that calls the cfunc at ``address`` with this signature.

    The address is an int64 (``cfunc.address``); the arguments are cast to the
    signature's types, so a call with the wrong number of arguments does not
    compile.  Calling an address of another signature is undefined: the engine
    checks every kernel's signature before it takes its address
    (:func:`address`).
    """

    @intrinsic
    def call(typingctx: BaseContext, addr: types.Type, *args: types.Type
             ) -> tuple[Signature, Callable[..., object]] | None:
        if len(args) != len(signature.args):
            return None
        star = types.StarArgTuple.from_types(args)

        def codegen(context, builder, sig, llargs):  # noqa: ANN001, ANN202 - numba lowering types
            fnty = ir.FunctionType(context.get_value_type(signature.return_type),
                                   [context.get_value_type(t) for t in signature.args])
            ptr = builder.inttoptr(llargs[0], fnty.as_pointer())
            values = [context.cast(builder, v, have, want)
                      for v, have, want in zip(cgutils.unpack_tuple(builder, llargs[1]), args, signature.args)]
            builder.call(ptr, values)
            return context.get_dummy_value()

        return types.void(addr, star), codegen

    return call


def address(function: CFunc, signature: Signature, what: str) -> int:
    """The address of the cfunc ``function``, after checking that it has ``signature``."""
    sig = getattr(function, "_sig", None)
    if sig != signature:
        raise TypeError(f"{what}: {function!r} is not a numba cfunc of signature {signature} (it has {sig})")
    return int(cast(int, function.address))  # None only for an uncompiled cfunc


call_accel = caller(ACCEL)
call_guard = caller(GUARD)
call_impact = caller(IMPACT)
call_push = caller(PUSH)
call_dyn = caller(DYN)
call_ga = caller(GA)
call_ctrl = caller(CTRL)
call_estimate = caller(OBS_ESTIMATE)
call_derivative = caller(OBS_DERIVATIVE)
call_obs_impact = caller(OBS_IMPACT)
call_latch = caller(OBS_LATCH)

# ------------------------------------------------------------------------------- calls from Python
# The scipy engine and the checks call a plugin's cfunc through these, so that both engines run the same
# compiled law (one njit dispatch, about 1 us, per call).
@compiled
def run_ctrl(addr, t, q, qd, g, C, R, K, out, work):  # noqa: ANN001, ANN201 - numba types
    """Call the controller kernel at ``addr`` (signature :data:`CTRL`)."""
    call_ctrl(addr, t, q, qd, g, C, R, K, out, work)


@compiled
def run_ga(addr, P, C, q1, q2, qd1, qd2, out):  # noqa: ANN001, ANN201 - numba types
    """Call the generalized-Acrobot kernel at ``addr`` (signature :data:`GA`)."""
    call_ga(addr, P, C, q1, q2, qd1, qd2, out)


@compiled
def run_dyn(addr, P, q, qd, out):  # noqa: ANN001, ANN201 - numba types
    """Call the dynamics kernel at ``addr`` (signature :data:`DYN`)."""
    call_dyn(addr, P, q, qd, out)


@compiled
def run_estimate(addr, ga, t, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """Call the observer's estimate at ``addr`` (signature :data:`OBS_ESTIMATE`), as the engine's loop does."""
    call_estimate(addr, ga, t, x, S, O, P, C, out, work)


@compiled
def run_derivative(addr, ga, accel, t, x, tau, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """Call the observer's derivative at ``addr`` (signature :data:`OBS_DERIVATIVE`)."""
    call_derivative(addr, ga, accel, t, x, tau, S, O, P, C, out, work)


@compiled
def run_obs_impact(addr, ga, imp, x, S, O, P, C, out, work):  # noqa: ANN001, ANN201 - numba types
    """Call the observer's impact map at ``addr`` (signature :data:`OBS_IMPACT`)."""
    call_obs_impact(addr, ga, imp, x, S, O, P, C, out, work)


@compiled
def run_latch(addr, t_global, x, S, O):  # noqa: ANN001, ANN201 - numba types
    """Call the observer's latch at ``addr`` (signature :data:`OBS_LATCH`)."""
    call_latch(addr, t_global, x, S, O)


#: floats of scratch every kernel may use
WORK = 256
#: entries of the ga output: 10 embedded terms, 3 per constrained joint, d11''
GA_BASE = 10


#: the arguments of a controller kernel (:data:`CTRL`), for :func:`walkctl.numerics.kernel_data.signature_block`
CTRL_ARGUMENTS = (
    Argument("t", "float", "s", "the controller's clock: time since the step's impact (held at its end under "
             "simulation.reference_end: hold)"),
    Argument("q", "(n,)", "rad", "joint angles, or their estimates under an observer"),
    Argument("qd", "(n,)", "rad/s", "joint rates, or their estimates"),
    Argument("g", f"({GA_BASE} + 3 m_c + 1,)", "SI", "the model's ga output at (q, qd): d11, d12, d22, dd11/dq2, "
             "h1, h2, s = xi3, ds/dq1, ds/dq2, the Hessian term, then phi, phi', phi'' of each of the m_c "
             "constrained joints, then d^2 d11/dq2^2 (computed once by the engine; unused without a model); for a "
             "kernel with ``dynamics`` (a law of the whole robot), that robot's dyn output at (q, qd) instead: D's "
             "upper triangle row-major, then h"),
    Argument("C", "(C,)", "-", "the model's constraints (walkctl.linearization.kernels.constraint_data)"),
    Argument("R", "(R,)", "-", "the reference table (walkctl.trajectories.kernels.reference_data: period, "
             "t_max, xi2..xi4 at 0, w_ref = a + b t, then the spline table of its columns)"),
    Argument("K", "(K,)", "-", "the controller's own data, in its declared layout"),
    Argument("out", "(m + 8,)", "N m", "the result: u of the generalized Acrobot in out[0] (NaN on its "
             "singular set), or every actuator's torque for a law without a model"),
    Argument("work", f"({WORK},)", "-", "scratch the kernel may use"),
)


_OBS = {a.name: a for a in (
    Argument("ga", "int64", "-", "address of the model's ga kernel (:data:`GA`), called at the estimate"),
    Argument("accel", "int64", "-", "address of the accel kernel (:data:`ACCEL`) of the robot whose dynamics "
             "the derivative evaluates (its parameters in O; unused unless the observer's layout names them)"),
    Argument("imp", "int64", "-", "address of the robot's impact kernel (:data:`IMPACT`), called with P at the "
             "estimated pre-impact state"),
    Argument("t", "float", "s", "time since the step's impact"),
    Argument("t_global", "float", "s", "time since the walk's start: the sensors' sample clock"),
    Argument("x", "(2n + nz,)", "SI", "the plant state (q, qd) then the observer's state z (the latch reads "
             "(q, qd) only)"),
    Argument("tau", "(m,)", "N m", "the applied (saturated) actuator torques"),
    Argument("S", "(n_sensors,)", "sensor units", "the sensors' held samples, written by the latch"),
    Argument("O", "(O,)", "-", "the observer's data, in its declared layout"),
    Argument("P", "(P,)", "SI", "the model robot's parameter vector"),
    Argument("C", "(C,)", "-", "the model's constraints (walkctl.linearization.kernels.constraint_data)"),
    Argument("out", "(2n,) or (nz,)", "SI", "the result: (q_hat, qd_hat) of the estimate, z' of the "
             "derivative, z+ of the impact"),
    Argument("work", f"({WORK},)", "-", "scratch the kernel may use, in the observer's declared layout"),
)}
#: the arguments of the observer kernels (:data:`OBS_ESTIMATE`, :data:`OBS_DERIVATIVE`, :data:`OBS_IMPACT`,
#: :data:`OBS_LATCH`), for :func:`walkctl.numerics.kernel_data.signature_block`
OBS_ESTIMATE_ARGUMENTS = tuple(_OBS[k] for k in ("ga", "t", "x", "S", "O", "P", "C", "out", "work"))
OBS_DERIVATIVE_ARGUMENTS = tuple(_OBS[k] for k in ("ga", "accel", "t", "x", "tau", "S", "O", "P", "C", "out", "work"))
OBS_IMPACT_ARGUMENTS = tuple(_OBS[k] for k in ("ga", "imp", "x", "S", "O", "P", "C", "out", "work"))
OBS_LATCH_ARGUMENTS = tuple(_OBS[k] for k in ("t_global", "x", "S", "O"))


def controller_layout(*slots: Slot) -> Layout:
    """The layout of a controller's ``K`` (:class:`~walkctl.numerics.kernel_data.Layout` of these slots)."""
    return Layout("K", slots)


#: the walk kernel as Python calls it (:func:`walkctl.simulation.kernels.walk.walk_kernel`: its 13 arrays and
#: scalars, documented there) -> (status code, last step, end time)
WalkCall = Callable[..., tuple[int, int, float]]


# ------------------------------------------------------------------------------- what plugins return
@dataclass(frozen=True)
class ControllerKernel:
    """A controller's kernel: its cfunc, its data K, and whether its output u goes through the constrained-joint
    loop of the robot (``wrap``); ``reference`` and ``model`` are what it was designed on (None for a law that
    needs neither)."""

    function: CFunc
    data: np.ndarray
    wrap: bool = False
    reference: ReferenceStep | None = None
    model: GeneralizedAcrobot | None = None
    #: the declared layout of ``data`` (:mod:`walkctl.numerics.kernel_data`), or None for an undeclared one
    layout: Layout | None = None
    #: the robot whose dynamics a law of the whole robot reads: its ``dyn`` output at (q, qd) (D's upper triangle,
    #: then h) arrives in the kernel's ``g``, with its parameters (an HZD law); None: ``g`` is the model's ``ga``
    dynamics: KernelRobot | None = None


@dataclass(frozen=True)
class ObserverKernel:
    """An observer's kernels and data; ``state`` is the initial content of its sensors' state S."""

    estimate: CFunc
    derivative: CFunc
    impact: CFunc
    latch: CFunc
    data: np.ndarray
    state: np.ndarray
    n_states: int
    #: the accel cfunc of the robot whose dynamics the derivative evaluates at the estimate (its parameters
    #: are in ``data``), or None: the derivative does not call it
    robot_accel: CFunc | None = None


@dataclass(frozen=True)
class RobotKernel:
    """A robot's kernels (its generated module's cfuncs) and parameter vector."""

    accel: CFunc
    guard: CFunc
    impact: CFunc
    push: CFunc
    dyn: CFunc
    ga: CFunc
    params: np.ndarray
    relabel: np.ndarray
