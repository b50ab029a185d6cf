"""``walkctl optimize-gait``: design an HZD gait for a robot, re-verify it with walkctl's own numerics, write its
block ``configs/gaits/<name>.yaml`` and walk it.

The optimizer (:mod:`walkctl.trajectories.gait_optimization`, CasADi and IPOPT) proposes the coefficients; its
numbers are never the verdict.  The gait is kept only when walkctl itself confirms it
(:func:`~walkctl.trajectories.gait_optimization.verify`: the zero dynamics' fixed point, the orbit's torques,
rates, friction ratio, clearance and speed by :mod:`walkctl.trajectories.hzd_orbit`), and it is then walked
``verify_steps`` steps by the ``hzd`` controller from a 5 % velocity error on both engines (the compiled one and
scipy's), each judged by the feasibility verdict (:mod:`walkctl.analysis.feasibility`) as ``walkctl simulate``
would; the two walks' impact times must agree to :data:`ENGINE_AGREEMENT`.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from .. import __version__
from ..exceptions import ConfigError, DesignError
from ..io.experiment import load_experiment, load_robot_section
from ..io.yaml_input import read_yaml
from ..numerics.atomic import write_text_atomic
from ..trajectories.hzd_gait import GaitBlock, gait_block

if TYPE_CHECKING:
    from ..analysis.feasibility import Feasibility
    from ..robots.planar_biped import PlanarBiped
    from ..simulation import WalkResult
    from ..trajectories.gait_optimization import GaitProblem, GaitSolution

#: [rad] / relative: walkctl's re-verification must confirm the optimizer's limits to this
VERIFY_SLACK = 1e-6
#: the engines of the confirming walk, in order
ENGINES = ("compiled", "scipy")
#: [s] the largest difference of the two engines' impact times over the confirming walk (measured on the shipped
#: gaits over 100 steps: 2.3e-13 s, docs/benchmarks.md; both integrate to rtol 1e-10 with event location, so a
#: disagreement above this is a defect of one engine, not rounding)
ENGINE_AGREEMENT = 1e-6


@dataclass(frozen=True)
class ConfirmingWalk:
    """A walk of the gait and its feasibility verdict on one engine."""

    engine: str
    result: WalkResult
    feasibility: Feasibility


@dataclass
class GaitDesign:
    """What ``walkctl optimize-gait`` found and checked.

    Attributes
    ----------
    solution : GaitSolution
        The optimizer's result.
    verification : dict
        walkctl's own numbers of the gait (:func:`~walkctl.trajectories.gait_optimization.verify`).
    violations : list of str
        Limits walkctl's numbers do not confirm (empty: confirmed).
    block : GaitBlock
        The gait block (written to ``path`` when confirmed).
    walks : tuple of ConfirmingWalk
        The ``verify_steps``-step walk on each engine of :data:`ENGINES` and its verdict (empty when not walked).
    engine_gap : float
        The largest difference of the engines' impact times [s] (:func:`engine_gap`: inf when the two walks end
        differently; nan when not walked).
    """

    robot_name: str
    solution: GaitSolution
    verification: dict[str, float]
    violations: list[str]
    block: GaitBlock
    path: Path | None
    walks: tuple[ConfirmingWalk, ...] = ()
    engine_gap: float = math.nan
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def confirmed(self) -> bool:
        return self.solution.success and not self.violations

    @property
    def walked(self) -> bool:
        """Every confirming walk completed, feasibly, and the engines agree."""
        return bool(self.walks) and all(w.result.status == "completed" and w.feasibility.feasible
                                        for w in self.walks) and self.engine_gap <= ENGINE_AGREEMENT


def robot_section(source: str) -> tuple[PlanarBiped, str, object]:
    """(robot, its name for the block, the experiment's robot section) of a block name, robot file or experiment."""
    from typing import cast

    from .. import registry
    from ..robots.planar_biped import PlanarBiped

    path = Path(source)
    data = read_yaml(path, "the robot or experiment file") if path.suffix in (".yaml", ".yml") and path.is_file() \
        else None
    if isinstance(data, dict) and "robot" in data:  # an experiment: its robot section, loaded once
        config = load_experiment(path).config.robot
        robot: object = registry.make_from_config("robot", config)
        name: str = data["robot"] if isinstance(data["robot"], str) else path.stem
        section: object = config.model_dump(mode="json")
    else:
        robot = load_robot_section(source)
        name, section = (path.stem, dict(cast("dict[str, object]", data))) if data is not None else (source, source)
    if not isinstance(robot, PlanarBiped):
        raise ConfigError(f"{source}: optimize-gait designs gaits for table robots (kind: planar_biped), not "
                          f"{type(robot).__name__}.")
    return robot, str(name), section


def _violations(problem: GaitProblem, robot: PlanarBiped, check: dict[str, float]) -> list[str]:
    """The limits of ``problem`` that walkctl's own numbers of the gait break."""
    torque = problem.torque_limit if problem.torque_limit is not None else float(max(robot.torque_limit))
    rate = problem.rate_limit if problem.rate_limit is not None else float(max(robot.rate_limit))
    mu = problem.friction if problem.friction is not None else robot.friction
    out = []
    if not check.get("exists") or not check.get("stable"):
        out.append(f"no stable fixed point of the zero dynamics (delta^2 = {check.get('delta2', float('nan')):.4g})")
    for key, limit, what in (("peak_torque", torque, "N m"), ("peak_rate", rate, "rad/s"),
                             ("friction_ratio", mu, "(friction ratio)")):
        if check[key] > limit * (1.0 + VERIFY_SLACK):
            out.append(f"{key} {check[key]:.6g} {what} above {limit:g}")
    if problem.clearance is not None and check["clearance"] < problem.clearance - VERIFY_SLACK:
        out.append(f"clearance {check['clearance']:.4g} m below {problem.clearance:g} m")
    if check["min_normal_force"] <= 0.0:
        out.append(f"normal force {check['min_normal_force']:.4g} N: the foot would be pulled down")
    return out


def design_gait(source: str, problem: GaitProblem, name: str, output: Path, *, verify_steps: int = 100,
                log: bool = False, friction_margin: float = 0.0) -> GaitDesign:
    """Optimize, re-verify, write and walk a gait (module docstring).

    Parameters
    ----------
    source : str
        A robot block name, a robot YAML file or an experiment file (its robot section).
    problem : GaitProblem
    name : str
        The gait's name: the block ``output`` is written as ``<name>.yaml`` into.
    output : Path
        The gait file to write (checked writable before any compute by the caller).
    verify_steps : int
        Steps of the confirming walk (0: none).
    log : bool
        IPOPT's iteration log on standard output.
    friction_margin : float
        When ``problem.friction`` is None, the gait may use the robot's friction coefficient times
        1 - friction_margin (the share of the cone kept for the walk's errors).

    Raises
    ------
    ImportError
        CasADi is missing (``pip install 'walkctl[opt]'``).
    DesignError
        IPOPT fails, or walkctl does not confirm the gait (nothing is written then).
    """
    from ..trajectories.gait_optimization import optimize_gait, verify

    t0 = time.perf_counter()
    robot, robot_name, section = robot_section(source)
    if problem.friction is None and friction_margin > 0.0:
        problem = dataclasses.replace(problem, friction=float(robot.friction) * (1.0 - friction_margin))
    solution = optimize_gait(robot, problem, log=log)
    if not solution.success:
        raise DesignError(f"{source}: IPOPT did not find a gait ({solution.status}, {solution.iterations} "
                          f"iterations, objective {solution.objective:.4g}); nothing was written. Relax the "
                          f"limits (speed, step time, clearance) or change the degree.")
    try:
        check = verify(robot, solution)
    except ValueError as exc:  # no periodic orbit by walkctl's own zero dynamics
        raise DesignError(f"{source}: IPOPT reports a gait, but walkctl's zero dynamics do not confirm it: "
                          f"{str(exc)[:300]}; nothing was written.") from None
    bad = _violations(problem, robot, check)
    design = {"walkctl": __version__, "objective": problem.objective, "settings": solution.settings,
              "ipopt": {"status": solution.status, "iterations": solution.iterations,
                        "objective": solution.objective},
              "optimizer": {k: float(v) for k, v in solution.values.items()},
              "verified": {k: float(v) for k, v in check.items()}}
    block = gait_block(robot, robot_name, solution.constraints,
                       f"{name}: {problem.objective} per distance at "
                       + (f"{problem.speed:g} m/s" if problem.speed is not None else f"L = {problem.step_length:g} m")
                       + f", designed by walkctl optimize-gait on {robot_name}", json.loads(json.dumps(design)))
    result = GaitDesign(robot_name, solution, check, bad, block, None,
                        timings=dict(solution.timings))
    if bad:
        raise DesignError(f"{source}: the optimizer's gait is not confirmed by walkctl's own zero dynamics: "
                          f"{'; '.join(bad)}; nothing was written.")
    text = (f"# {block.description}\n# Written by walkctl {__version__} (walkctl optimize-gait); every digit is "
            f"kept so that the impact-invariance check on loading holds.\n"
            + yaml.safe_dump(block.model_dump(mode="json", exclude={"source"}), sort_keys=False, width=110))
    output.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(output, text)
    result.path = output
    for engine in ENGINES if verify_steps > 0 else ():
        t1 = time.perf_counter()
        result.walks += (confirming_walk(section, block, name, verify_steps, engine),)
        result.timings[f"walk ({engine})"] = time.perf_counter() - t1
    if len(result.walks) == len(ENGINES):
        result.engine_gap = engine_gap(*(w.result for w in result.walks))
    result.timings["total"] = time.perf_counter() - t0
    return result


def engine_gap(a: WalkResult, b: WalkResult) -> float:
    """The largest difference of two walks' impact times [s]; inf when they end differently (another status or
    another number of impacts: one engine fell where the other did not)."""
    if a.status != b.status or len(a.impacts.t) != len(b.impacts.t):
        return math.inf
    return float(max((abs(x - y) for x, y in zip(a.impacts.t, b.impacts.t)), default=0.0))


def confirming_walk(robot: object, block: GaitBlock, name: str, steps: int, engine: str = "compiled"
                    ) -> ConfirmingWalk:
    """``steps`` steps of the gait under the ``hzd`` controller (epsilon 0.1) from a 5 % velocity error, within the
    robot's actuator limits, on ``engine``, and the feasibility verdict."""
    from ..analysis import feasibility as feas
    from ..experiment import build
    from ..experiment.run import walk

    loaded = load_experiment({
        "name": f"{name}_check", "description": f"the confirming walk of the gait {name}", "robot": robot,
        "trajectory": {"kind": "hzd", "gait": block.model_dump(mode="json")}, "controller": {"kind": "hzd"},
        "observer": "none", "saturation": "actuator",
        "simulation": {"steps": steps, "max_step_time": 1.5, "engine": engine,
                       "initial_error": {"velocity": 0.05, "position": 0.0}}})
    built = build(loaded)
    result = walk(loaded, built, planned_steps=float(steps))
    return ConfirmingWalk(engine, result, feas.judge(built.plant, result, built.reference.period,
                                                     loaded.config.feasibility))
