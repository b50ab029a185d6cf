"""``walkctl optimize-gait ROBOT|EXPERIMENT -o NAME``: an HZD gait designed within the robot's limits.

A thin wrapper over :func:`walkctl.studies.gait_design.design_gait`. Registered by
:func:`walkctl.cli.main._register_command_modules` through :func:`register`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer


def gait_path(name: str, overwrite: bool) -> Path:
    """``configs/gaits/<name>.yaml`` under the working directory (or ``name`` itself when it ends in .yaml), checked
    before any compute."""
    from ..exceptions import ConfigError
    from ..io.experiment import BLOCK_NAME
    from ..io.outputs import check_output

    path = Path(name) if name.endswith((".yaml", ".yml")) else Path("configs") / "gaits" / f"{name}.yaml"
    named = not name.endswith((".yaml", ".yml"))  # a name, not a path: no folders in it
    if not BLOCK_NAME.fullmatch(path.stem) or (named and not BLOCK_NAME.fullmatch(name)):
        raise ConfigError(f"--output {name!r}: a gait's name is a block name (letters, digits, '_', '-' and '.', not "
                          f"starting with '.', at most 100 characters), e.g. rabbit_075.")
    if path.exists() and not overwrite:
        raise ConfigError(f"--output {name!r}: {path} exists; give another name or --overwrite.")
    return check_output(path, what="gait file")


def register(app: typer.Typer) -> None:
    """Add ``walkctl optimize-gait`` to ``app``."""
    from .common import fail, handled

    @app.command("optimize-gait")
    @handled
    def optimize_gait(
        robot: str = typer.Argument(..., help="A robot block name (configs/robots/), a robot YAML file, or an "
                                              "experiment file (its robot section)."),
        output: str = typer.Option(..., "--output", "-o", help="The gait's name: writes configs/gaits/<NAME>.yaml "
                                   "in the working directory (or a path ending in .yaml); an experiment uses it as "
                                   "trajectory: {kind: hzd, gait: NAME}."),
        speed: Optional[float] = typer.Option(0.75, help="Average speed step length / step time [m/s]."),
        step_length: Optional[float] = typer.Option(None, help="The step length [m] instead of a speed."),
        step_time: tuple[float, float] = typer.Option((0.25, 0.75), help="Range of the step time [s]."),
        clearance: Optional[float] = typer.Option(0.10, help="Least swing-foot height at mid-step [m]; a negative "
                                                  "value: no clearance constraint (a biped without knees)."),
        objective: str = typer.Option("torque_squared", help="torque_squared (the integral of |u|^2 per distance) "
                                      "or cost_of_transport."),
        degree: int = typer.Option(5, help="The Bézier degree M."),
        torque_limit: Optional[float] = typer.Option(None, help="Every motor's torque limit [N m] (default: the "
                                                     "robot table's)."),
        rate_limit: Optional[float] = typer.Option(None, help="Every motor's rate limit [rad/s] (default: the "
                                                   "table's)."),
        friction: Optional[float] = typer.Option(None, help="The friction ratio the gait may use (default: the "
                                                 "table's friction coefficient times 1 - friction_margin)."),
        friction_margin: float = typer.Option(0.1, min=0.0, max=0.9, help="The share of the friction cone the "
                                              "design keeps in reserve for the walk's errors (the optimum uses it "
                                              "to the last digit: a 5 % velocity error then slips)."),
        samples: int = typer.Option(31, help="Phases at which the limits are imposed (odd)."),
        steps: int = typer.Option(100, help="Steps of the confirming walk (hzd controller, 5 % velocity error, "
                                  "the robot's actuator limits); 0: none. The gait is written before it, once "
                                  "walkctl's zero dynamics confirm it: a walk that falls (exit 3) or is infeasible "
                                  "(exit 8) keeps the file."),
        overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing gait file."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="Without IPOPT's iteration table."),
    ) -> None:
        """Design an impact-invariant HZD gait (CasADi + IPOPT, the extra walkctl[opt]), re-verify it with walkctl's
        own zero dynamics, write it as a gait block, and walk it."""
        from ..exceptions import ConfigError
        from ..studies.gait_design import design_gait
        from . import exit_codes

        path = gait_path(output, overwrite)
        try:
            from ..trajectories.casadi_model import require_casadi
            from ..trajectories.gait_optimization import GaitProblem

            require_casadi()
        except ImportError as exc:
            fail(str(exc), exit_codes.CONFIG_ERROR)
        try:
            problem = GaitProblem(speed=None if step_length is not None else speed, step_length=step_length,
                                  step_time=step_time, degree=degree, torque_limit=torque_limit,
                                  rate_limit=rate_limit, friction=friction,
                                  clearance=None if clearance is not None and clearance < 0 else clearance,
                                  samples=samples, objective=objective)
        except ValueError as exc:
            raise ConfigError(f"optimize-gait: {exc}.") from None
        d = design_gait(robot, problem, path.stem, path, verify_steps=steps, log=not quiet,
                        friction_margin=friction_margin)
        s, v = d.solution, d.verification
        typer.echo(f"IPOPT: {s.status} after {s.iterations} iterations, objective {s.objective:.6g}")
        typer.echo("times: " + ", ".join(f"{k} {t:.2f} s" for k, t in d.timings.items()))
        typer.echo(f"walkctl's zero dynamics: delta^2 = {v['delta2']:.6g}, zeta* = {v['zeta_star']:.6g}, step "
                   f"{v['step_length']:.4g} m in {v['step_time']:.4g} s ({v['speed']:.4g} m/s); peak torque "
                   f"{v['peak_torque']:.4g} N m, peak rate {v['peak_rate']:.4g} rad/s, friction ratio "
                   f"{v['friction_ratio']:.4g}, least normal force {v['min_normal_force']:.4g} N, clearance "
                   f"{v['clearance']:.4g} m")
        typer.echo(f"wrote {path}")
        if d.walk is not None and d.feasibility is not None:
            typer.echo(f"confirming walk: {d.walk.status}, {d.walk.steps_completed} steps; feasibility: "
                       f"{d.feasibility.verdict()}")
            if d.walk.status != "completed":
                raise typer.Exit(exit_codes.FELL)
            if not d.feasibility.feasible:
                raise typer.Exit(exit_codes.INFEASIBLE)
