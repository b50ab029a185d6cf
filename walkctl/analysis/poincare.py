"""Poincaré return map, fixed point and Jacobian (sections 7.1-7.2).

Two sections are offered:

* :class:`TimeSection` -- the thesis's S = {t = phase within a step}, with the
  controllers indexed by the time since the last impact (they restart at every impact).
  The section state is the full (q, qd), dimension 2n.
* :class:`PostImpactSection` -- the state just after impact and relabeling,
  the usual choice for autonomous (passive) walkers.  The swing foot is then on
  the ground, one constraint on q, so the map is reduced by one dimension: the
  section coordinates are q without the hip angle q2, then qd, and q2 solves
  swing_foot_height(q) = 0.

The Jacobian follows (7.3)-(7.4): central differences over the section
coordinates, 2 d evaluations of P, computed in parallel: in threads on the
compiled engine (its walks release the GIL), in processes on the scipy one.
"""

from __future__ import annotations

import math
import multiprocessing
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Sequence, cast

import numpy as np

from ..exceptions import WalkctlError
from ..numerics.threads import single_threaded_blas
from ..robots.base import Array, Robot
from ..simulation import SimulationOptions, simulate_walk

if TYPE_CHECKING:
    from ..controllers.base import Controller, Saturation
    from ..linearization.acrobot_xi import AcrobotLinearization
    from ..observers.base import Observer
    from ..simulation.engines.compiled import CompiledSystem
    from ..simulation.result import WalkResult


class ReturnMapError(WalkctlError, RuntimeError):
    """The return map is undefined at a point: the walk fell or missed the section."""


@dataclass(frozen=True)
class TimeSection:
    """S = {controller time = phase} within each step [s]."""

    phase: float
    name: str = "time"


@dataclass(frozen=True)
class PostImpactSection:
    """S = {just after impact and relabeling}, reduced by the ground constraint."""

    name: str = "post_impact"


def section_coordinates(joints: Sequence[str], section: TimeSection | PostImpactSection, nz: int = 0) -> list[str]:
    """Names of the section's coordinates: ``q_<joint>``, ``qd_<joint>`` and the observer's ``z<i>`` on the time
    section; after the impact without the hip angle (the second joint), which the ground fixes."""
    if isinstance(section, TimeSection):
        return [f"q_{j}" for j in joints] + [f"qd_{j}" for j in joints] + [f"z{i + 1}" for i in range(nz)]
    return [f"q_{j}" for i, j in enumerate(joints) if i != 1] + [f"qd_{j}" for j in joints]


class ReturnMap:
    """P: section -> section of a closed-loop walker.

    Parameters
    ----------
    robot, controller, saturation :
        The closed loop.
    options : SimulationOptions
        Integrator settings; ``steps`` is ignored (P is one step).
    section : TimeSection or PostImpactSection
    linearization : optional
        Enables the near-singular guard.
    """

    def __init__(self, robot: Robot, controller: Controller, saturation: Saturation, options: SimulationOptions,
                 section: TimeSection | PostImpactSection, linearization: AcrobotLinearization | None = None,
                 observer: Observer | None = None):
        self.robot = robot
        self.controller = controller
        self.saturation = saturation
        self.options = SimulationOptions(**{**options.__dict__, "steps": 1})
        self.section = section
        self.linearization = linearization
        self.observer = observer
        self.n = robot.n_dof
        self.nz = 0 if observer is None else observer.n_states
        if self.nz and not isinstance(section, TimeSection):
            raise ValueError("with an observer in the loop use the time section: its state (the estimation error) "
                             "is part of the section state")
        self.system = self._compiled_system()

    def _compiled_system(self) -> CompiledSystem | None:
        """The closed loop for the compiled engine, built once for every evaluation of P (None: scipy)."""
        from ..exceptions import EngineError
        from ..simulation.engines.compiled import compiled_system

        if self.options.engine == "scipy":
            return None
        system = compiled_system(self.robot, self.controller, self.saturation, self.observer, self.linearization,
                                 self.options)
        if isinstance(system, str):
            if self.options.engine == "compiled":
                raise EngineError(f"simulation.engine is compiled, but {system}; use engine auto or scipy")
            return None
        return system

    @property
    def compiled(self) -> bool:
        return self.system is not None

    @property
    def dim(self) -> int:
        """2n (+ the observer's state) on the time section; 2n - 1 after the impact (q2 follows from the rest)."""
        return 2 * self.n + self.nz if isinstance(self.section, TimeSection) else 2 * self.n - 1

    def describe_coordinates(self) -> str:
        return ", ".join(section_coordinates(self.robot.joint_names, self.section, self.nz))

    # ------------------------------------------------------------ coordinates
    def to_state(self, z: Array) -> Array:
        """Section coordinates -> plant state (q, qd)."""
        z = np.asarray(z, dtype=float)
        if isinstance(self.section, TimeSection):
            return z.copy()
        n = self.n
        q = np.concatenate(([z[0], 0.0], z[1:n - 1]))
        q[1] = self.ground_q2(q)
        return np.concatenate((q, z[n - 1:]))

    def from_state(self, x: Array) -> Array:
        x = np.asarray(x, dtype=float)
        if isinstance(self.section, TimeSection):
            return x.copy()
        n = self.n
        return np.concatenate(([x[0]], x[2:n], x[n:2 * n]))

    def ground_q2(self, q: Array) -> float:
        """q2 with the swing foot on the ground behind the stance foot, the other joints as in ``q``.

        Of the roots of the swing foot's height in q2 within 1.5 rad of the straight-legged guess pi + 2 (slope - q1)
        (bracketed on a grid and solved by Brent's method), those with the foot behind the stance foot by at least
        the walk's ``min_step_forward`` (the distance an impact must have), the one farthest behind.  With bent
        knees the height has a second root near the guess where the feet meet, 1.4 mm behind (the post-impact
        state of the 4-link's HZD gait, knees bent 0.2 rad, is 0.19 rad from it): Newton's method from the guess
        found that one.
        """
        from scipy.optimize import brentq

        behind = max(float(self.options.min_step_forward), 1e-6)

        q = np.array(q, dtype=float)
        guess = math.pi + 2.0 * (self.robot.slope - q[0])

        def height(q2: float) -> float:
            q[1] = q2
            return float(self.robot.swing_foot_height(q))

        grid = np.linspace(guess - 1.5, guess + 1.5, 301)
        values = [height(float(v)) for v in grid]
        roots = []
        for a, b, ha, hb in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
            if ha == 0.0 or ha * hb < 0.0:
                r = float(a) if ha == 0.0 else float(brentq(height, float(a), float(b), xtol=1e-15, rtol=1e-15))
                q[1] = r
                if self.robot.swing_foot_forward(q) < -behind:
                    roots.append(r)
        if not roots:
            raise WalkctlError(f"no posture with the swing foot on the ground behind the stance foot for q = "
                               f"{np.round(q, 6).tolist()} (q2 within 1.5 rad of {guess:.4f})")
        # the foot farthest behind: the feet-together root of bent knees lies just behind the stance foot
        def behind_by(r: float) -> float:
            q[1] = r
            return -float(self.robot.swing_foot_forward(q))

        return max(roots, key=behind_by)

    # ----------------------------------------------------------------- map
    def walk(self, x: Array, steps: int) -> WalkResult:
        """Walk ``steps`` steps from a section state and stop on the section again."""
        n = self.n
        opts = SimulationOptions(**{**self.options.__dict__, "steps": steps})
        if self.system is not None:
            from ..simulation.driver import simulate_walk_compiled

            if isinstance(self.section, TimeSection):
                ph = self.section.phase
                z0 = x[2 * n:] if self.nz else np.zeros(0)
                return simulate_walk_compiled(self.system, self.robot, x[:n], x[n:2 * n], z0, opts, t_start=ph,
                                              end_at=ph, section_time=ph)
            return simulate_walk_compiled(self.system, self.robot, x[:n], x[n:], np.zeros(0), opts)
        if isinstance(self.section, TimeSection):
            ph = self.section.phase
            return simulate_walk(self.robot, self.controller, self.saturation, x[:n], x[n:2 * n], opts,
                                 self.linearization, t_start=ph, end_at=ph, section_time=ph, observer=self.observer,
                                 z0=x[2 * n:] if self.nz else None)
        return simulate_walk(self.robot, self.controller, self.saturation, x[:n], x[n:], opts, self.linearization)

    def __call__(self, z: Array) -> Array:
        res = self.walk(self.to_state(z), 1)
        if not res.success:
            raise ReturnMapError(res.message)
        if isinstance(self.section, TimeSection):
            return self.from_state(cast(Array, res.x_final))  # a walk that succeeded has its final state
        return self.from_state(np.concatenate((res.impacts.q_plus[-1], res.impacts.qd_plus[-1])))


# --------------------------------------------------------- parallel evaluation
_WORKER_MAP: ReturnMap | None = None


def _init_worker(rmap: ReturnMap) -> None:
    global _WORKER_MAP
    _WORKER_MAP = rmap
    single_threaded_blas()


def _evaluate(z: Array) -> tuple[Array | None, str]:
    assert _WORKER_MAP is not None
    try:
        return _WORKER_MAP(z), ""
    except ReturnMapError as exc:
        return None, str(exc)


def _evaluate_here(rmap: ReturnMap, z: Array) -> tuple[Array | None, str]:
    try:
        return rmap(z), ""
    except ReturnMapError as exc:
        return None, str(exc)


class Evaluator:
    """Evaluates P at many points, in ``workers`` threads (compiled engine) or processes (scipy engine); 1: in
    this thread."""

    def __init__(self, rmap: ReturnMap, workers: int = 2, on_evaluation: Callable[[int], None] | None = None):
        self.rmap = rmap
        self.workers = max(1, int(workers))
        self._pool: Executor | None = None
        self.evaluations = 0
        #: called with the running count after every evaluation of P (a progress display)
        self.on_evaluation = on_evaluation

    def __enter__(self) -> "Evaluator":
        if self.workers > 1 and getattr(self.rmap, "compiled", False):
            self._pool = ThreadPoolExecutor(self.workers)
        elif self.workers > 1:
            from ..numerics.processes import process_pool

            ctx = multiprocessing.get_context("fork")
            self._pool = process_pool(self.workers, mp_context=ctx, initializer=_init_worker, initargs=(self.rmap,))
        return self

    def __exit__(self, *exc: object) -> None:
        if isinstance(self._pool, ProcessPoolExecutor) and exc[0] is not None:
            from ..numerics.processes import stop_pool

            stop_pool(self._pool)  # interrupted or failed: the remaining evaluations are not wanted
        elif self._pool is not None:
            self._pool.shutdown()

    def map(self, points: Sequence[Array]) -> list[Array]:
        self.evaluations += len(points)
        if self._pool is None:
            results: Iterator[tuple[Array | None, str]] = (_evaluate_here(self.rmap, z) for z in points)
        elif isinstance(self._pool, ThreadPoolExecutor):
            results = self._pool.map(lambda z: _evaluate_here(self.rmap, z), points)
        else:
            results = self._pool.map(_evaluate, points)
        out = []
        for done, result in enumerate(results, self.evaluations - len(points) + 1):  # in order, as they finish
            out.append(result)
            if self.on_evaluation is not None:
                self.on_evaluation(done)
        for value, message in out:
            if value is None:
                raise ReturnMapError(message)
        return [value for value, _ in out]  # type: ignore[misc]  # None raised above


def central_jacobian(ev: Evaluator, z: Array, h: float) -> Array:
    """(7.3)-(7.4): J[:, i] = (P(z + h_i e_i) - P(z - h_i e_i)) / (2 h_i), h_i = h max(1, |z_i|)."""
    d = len(z)
    steps = h * np.maximum(1.0, np.abs(z))
    pts = [z + s * e for s, e in zip(steps, np.eye(d))] + [z - s * e for s, e in zip(steps, np.eye(d))]
    vals = ev.map(pts)
    return np.column_stack([(vals[i] - vals[d + i]) / (2 * steps[i]) for i in range(d)])


@dataclass
class PoincareResult:
    """Fixed point, Jacobian and stability verdict of a return map."""

    section: str
    fixed_point: Array
    residual: float
    jacobian: Array
    jacobian_small_step: Array
    jacobian_agreement: float
    eigenvalues: Array
    converged: bool
    message: str
    iterates: Array
    residuals: Array
    evaluations: int
    steps: tuple[float, float] = (1e-5, 1e-6)
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.eigenvalues))) if self.eigenvalues.size else math.nan

    @property
    def stable(self) -> bool:
        return bool(self.converged and self.spectral_radius < 1.0)


def find_fixed_point(ev: Evaluator, z0: Array, *, tol: float = 1e-10, max_iter: int = 12,
                     h: float = 1e-5, h_check: float = 1e-6) -> PoincareResult:
    """Newton's method on P(z) - z with central-difference Jacobians.

    The returned Jacobian is evaluated at the final point with step ``h`` and
    checked against one with ``h_check``.  A failure (the walk falls, no
    convergence) returns ``converged=False`` with the iterates so far.
    """
    z = np.asarray(z0, dtype=float)
    iterates, residuals = [z.copy()], []
    J = np.full((len(z), len(z)), np.nan)
    message = ""
    converged = False
    try:
        for it in range(max_iter):
            Pz = ev.map([z])[0]
            F = Pz - z
            residuals.append(float(np.max(np.abs(F))))
            if residuals[-1] < tol:
                converged = True
                message = f"fixed point found in {it} Newton iterations, residual {residuals[-1]:.2e}"
                break
            J = central_jacobian(ev, z, h)
            z = z - np.linalg.solve(J - np.eye(len(z)), F)
            iterates.append(z.copy())
        else:
            message = f"no fixed point within {max_iter} Newton iterations; last residual {residuals[-1]:.2e}"
        if converged:
            J = central_jacobian(ev, z, h)
            J2 = central_jacobian(ev, z, h_check)
        else:
            J2 = np.full_like(J, np.nan)
    except ReturnMapError as exc:
        message = f"the return map is undefined near z = {np.array2string(z, precision=6)}: {exc}"
        J2 = np.full_like(J, np.nan)
    agreement = float(np.linalg.norm(J - J2) / np.linalg.norm(J)) if converged else math.nan
    eig = np.linalg.eigvals(J) if np.all(np.isfinite(J)) else np.array([], dtype=complex)
    return PoincareResult(section=ev.rmap.section.name, fixed_point=z, residual=residuals[-1] if residuals else math.nan,
                          jacobian=J, jacobian_small_step=J2, jacobian_agreement=agreement, eigenvalues=eig,
                          converged=converged, message=message, iterates=np.array(iterates),
                          residuals=np.array(residuals), evaluations=ev.evaluations, steps=(h, h_check),
                          extra={"engine": "compiled" if getattr(ev.rmap, "compiled", False) else "scipy"})


def convergence_rate(distances: Array, floor: float = 1e-9, ceiling: float = 1e-2) -> float:
    """Geometric rate of ||x_k - x*|| fitted on log scale where it lies in (floor, ceiling)."""
    d = np.asarray(distances, dtype=float)
    k = np.arange(len(d))
    mask = (d > floor) & (d < ceiling)
    if mask.sum() < 3:
        return math.nan
    slope = np.polyfit(k[mask], np.log(d[mask]), 1)[0]
    return float(math.exp(slope))
