"""``walkctl optimize-gait ROBOT|EXPERIMENT -o NAME``: an HZD gait designed within the robot's limits; ``walkctl
show-gait GAIT``: a gait's page before any walk.

Thin wrappers over :func:`walkctl.studies.gait_design.design_gait` and :func:`walkctl.api.show_gait`. Registered by
:func:`walkctl.cli.main._register_command_modules` through :func:`register`.
"""

from __future__ import annotations

import math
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
        range_margin: float = typer.Option(0.002, min=0.0, max=0.5, help="The joint ranges are narrowed by this "
                                           "much [rad] (at the nodes, so that they hold between them; a larger one "
                                           "keeps a margin for the walk's errors)."),
        samples: int = typer.Option(31, help="Phases at which the limits are imposed (odd)."),
        steps: int = typer.Option(100, help="Steps of the confirming walk (hzd controller, 5 % velocity error, "
                                  "the robot's actuator limits); 0: none. The gait is written before it, once "
                                  "walkctl's zero dynamics confirm it: a walk that falls (exit 3) or is infeasible "
                                  "(exit 8) keeps the file."),
        overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing gait file."),
        page: Optional[Path] = typer.Option(None, "--page", help="The gait's page (its numbers, joint curves, "
                                            "torques against limits, zero dynamics and the confirming walks); "
                                            "default: <NAME>_gait.html in the working directory."),
        no_page: bool = typer.Option(False, "--no-page", help="Write no page."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="Without IPOPT's iteration table."),
    ) -> None:
        """Design an impact-invariant HZD gait (CasADi + IPOPT, the extra walkctl[opt]), re-verify it with walkctl's
        own zero dynamics, write it as a gait block, and walk it."""
        from ..exceptions import ConfigError
        from ..io.outputs import check_output
        from ..studies.gait_design import ENGINE_AGREEMENT, design_gait
        from . import exit_codes

        path = gait_path(output, overwrite)
        page_path = None if no_page else check_output(page or Path(f"{path.stem}_gait.html"), what="page")
        if page_path is not None and page_path.suffix.lower() != ".html":
            raise ConfigError(f"--page {page_path}: the page is an .html file.")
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
                                  samples=samples, objective=objective, range_margin=range_margin)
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
        for w in d.walks:
            typer.echo(f"confirming walk ({w.engine} engine): {w.result.status}, {w.result.steps_completed} steps; "
                       f"feasibility: {w.feasibility.verdict()}")
        if len(d.walks) > 1 and math.isfinite(d.engine_gap):
            typer.echo(f"the engines' impact times agree within {d.engine_gap:.2g} s (accepted: "
                       f"{ENGINE_AGREEMENT:g} s)")
        if page_path is not None:
            from ..io.experiment import load_gait
            from ..report.gait_page import gait_page, gait_sheet

            gait_page(gait_sheet(load_gait(str(path), robot), d.walks)).write(page_path)
            typer.echo(f"wrote {page_path}")
        if d.walks and not d.engine_gap <= ENGINE_AGREEMENT:  # first: a disagreement is walkctl's, not the gait's
            how = ("they end differently: " + "; ".join(f"{w.engine} {w.result.status} after "
                                                       f"{w.result.steps_completed} steps" for w in d.walks)
                   if math.isinf(d.engine_gap) else f"impact times {d.engine_gap:.3g} s apart")
            fail(f"{path}: the two engines' walks of the gait differ: {how} (accepted: {ENGINE_AGREEMENT:g} s). "
                 f"This is a defect of walkctl, not of the gait; please report it with the gait file.",
                 exit_codes.INTERNAL_ERROR)
        if any(w.result.status != "completed" for w in d.walks):
            raise typer.Exit(exit_codes.FELL)
        if any(not w.feasibility.feasible for w in d.walks):
            raise typer.Exit(exit_codes.INFEASIBLE)

    @app.command("show-gait")
    @handled
    def show_gait(
        gait: str = typer.Argument(..., help="A gait block name (configs/gaits/), a gait file, or an experiment "
                                             "whose trajectory is an HZD gait."),
        output: Optional[Path] = typer.Option(None, "--output", "-o", help="gait.html (the page: numbers, design "
                                              "record, joint curves, torques against limits, zero dynamics, stick "
                                              "figures) or .png/.pdf/.svg (the torques-against-limits figure); "
                                              "default: <name>_gait.html."),
        robot: Optional[str] = typer.Option(None, "--robot", help="The model robot (block, robot file or experiment)"
                                            "; default: the experiment's, or the robot block the gait names."),
    ) -> None:
        """Show an HZD gait before any walk: its periodic orbit by walkctl's own zero dynamics, against the
        robot's limits."""
        from ..api import show_gait as show
        from ..api._gait import check_suffix
        from ..io.outputs import check_output
        from .display import print_table

        path = check_output(check_suffix(output or Path(f"{Path(gait).stem}_gait.html")), inputs=(gait,))
        view = show(gait, robot=robot, output=path)
        from rich.markup import escape

        print_table(["quantity", "the orbit", "limit"], [[escape(c) for c in r] for r in view.rows()],
                    title=f"{view.sheet.name} on {view.sheet.block.robot}, by walkctl's zero dynamics")
        typer.echo(f"wrote {path}")
