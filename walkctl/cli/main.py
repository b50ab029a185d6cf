"""The ``walkctl`` command line: thin wrappers over :mod:`walkctl.experiment`.

Each command loads a config and calls one library function.  Errors in the
input print one paragraph to stderr and exit with a code of
:mod:`walkctl.cli.exit_codes`; no traceback is shown for them.
"""

from __future__ import annotations

import math
import shlex
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Sequence

import numpy as np
import typer

from ..exceptions import ConfigError, ResultFileError
from ..io import yaml_input
from ..numerics.atomic import write_text_atomic
from . import exit_codes
from .common import SetOption, fail, handled

if TYPE_CHECKING:
    from ..io.experiment import LoadedExperiment
    from ..robots.base import Robot
    from ..simulation.result import WalkResult

app = typer.Typer(add_completion=True, no_args_is_help=True, context_settings={"help_option_names": ["-h", "--help"]},
                  help="Model, tune and simulate underactuated walking robots (Anderle 2015).")

StyleOption = typer.Option(None, "--style", help="Figure style: journal-column (3.5 in wide), journal-page (7 in), "
                           "a matplotlib style name or a style file (.mplstyle).")
FormatOption = typer.Option(None, "--format", help="Figure format: png, pdf or both (repeatable; default png; "
                            "each format takes about as long to write).")


def _formats(values: Optional[list[str]]) -> tuple[str, ...]:
    """The figure formats of ``--format`` (png, pdf, both; default png); ConfigError for anything else."""
    from ..report.formats import DEFAULT_FORMATS, normalize_formats

    return tuple(normalize_formats(values or DEFAULT_FORMATS))


def _draw(path: Path, formats: Sequence[str] = ("png",), style: Optional[str] = None,
          poincare: Optional[Path] = None) -> None:
    """Write the report figures and the HTML page of a result file and list them."""
    from ..report import report_any
    from .display import status

    with status(f"drawing the figures and the page of {path.name}"):
        written = report_any(path, formats=formats, style=style, poincare=poincare)
    for p in written:
        typer.echo(f"wrote {p}")


def _note_compilation(loaded: LoadedExperiment, compiles: bool = True) -> None:
    """Tell the user why the first compiled run of an environment is slow (on stderr).

    ``compiles``: the command compiles whenever the engine is not cached (a Poincaré analysis); False for a walk
    on ``engine: auto``, which first weighs the scipy engine's time against compiling
    (:func:`walkctl.simulation.driver.auto_engine`).
    """
    engine = loaded.config.simulation.engine
    if engine == "scipy":
        return
    from ..simulation.driver import COMPILE_SECONDS
    from ..simulation.engines.compiled import engine_is_cached

    if engine_is_cached():
        return
    from ..numerics import cache

    about = (f"once, about {COMPILE_SECONDS:.0f} s of CPU, measured on a 2-core machine; `walkctl "
             f"precompile` does it ahead of time") if cache.persistent() else (
        f"for this run only, about {COMPILE_SECONDS:.0f} s of CPU: the cache is not kept, see above")
    if compiles or engine == "compiled":
        typer.echo(f"walkctl: compiling the simulation engine for this environment ({about})", err=True)
    else:
        typer.echo(f"walkctl: the simulation engine is not compiled in this environment yet: a walk that would "
                   f"take less time on the scipy engine runs there, a longer one compiles it first ({about})",
                   err=True)


def _load(experiment: Path, overrides: Optional[list[str]]):
    from ..io.experiment import load_experiment

    return load_experiment(experiment, overrides or [])


OverwriteOption = typer.Option(False, "--overwrite", help="Replace an existing output that holds another result.")


@app.command()
@handled
def simulate(
    experiment: Path = typer.Argument(..., help="Experiment YAML file."),
    overrides: Optional[list[str]] = SetOption,
    reference: Optional[Path] = typer.Option(None, "--reference", help="Reuse the tuned reference in this HDF5 file."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Result file (default: output.path)."),
    steps: Optional[int] = typer.Option(None, "--steps", min=1, help="Override simulation.steps."),
    figures: Optional[bool] = typer.Option(None, "--figures/--no-figures",
                                           help="Draw the report figures and the HTML page <name>.html."),
    overwrite: bool = OverwriteOption,
    animate: Optional[Path] = typer.Option(None, "--animate", help="Also write the walk as an animation: walk.gif "
                                           "(or walk.mp4 with ffmpeg on PATH)."),
    style: Optional[str] = StyleOption,
    formats: Optional[list[str]] = FormatOption,
    unsaturated: bool = typer.Option(True, "--unsaturated/--no-unsaturated", help="With a torque limit, also walk "
                                     "without it and store that walk as /unsaturated (the thesis's figures compare "
                                     "both; about doubles the run time)."),
) -> None:
    """Walk the robot for N steps and write the result to HDF5 (exit 3 if it falls)."""
    from ..experiment import run_simulation

    chosen = _formats(formats)  # every option is checked before any compute
    if style is not None:  # (matplotlib is imported only for figures)
        from ..report.style import check_style

        check_style(style)
    if animate is not None:
        from ..io.outputs import check_output
        from ..report.animation import animation_format

        animation_format(animate)
        check_output(animate, inputs=(experiment, reference), what="animation")
    loaded = _load(experiment, overrides)
    from ..experiment.run import FREE_WALK, check_steps, has_free_walk
    from .display import progress

    check_steps(loaded, steps, "simulation")
    _note_compilation(loaded, compiles=False)

    n = steps or loaded.config.simulation.steps
    walks = 2 if has_free_walk(loaded, unsaturated) else 1
    with progress("simulate", n * walks, "steps") as bar:
        bar.set(0, "building: the reference, the controller's design")

        def on_step(which: str, impacts: int) -> None:  # the free walk's steps count after the walk's
            bar.set(impacts + (n if which == FREE_WALK else 0), which)

        run = run_simulation(loaded, reference_file=reference, output=output, steps=steps, overwrite=overwrite,
                             unsaturated=unsaturated, on_step=on_step)
    res = run.result
    ctrl = run.built.controller
    for name in ("conditions", "bounds"):  # Theorem 5.3.1 constants, Theorem 5.6.1 bounds
        if hasattr(ctrl, name):
            typer.echo(getattr(ctrl, name).summary())
    if run.built.conditions_used is not None:
        span = run.built.window_end / run.built.reference.period
        typer.echo(f"  over every controller time the walk can use, [0, {span:.4g} T]"
                   f" (simulation.reference_end: {loaded.config.simulation.reference_end}): "
                   f"{run.built.conditions_used.summary()}")
    desc = ctrl.describe()
    if "min_controllability_515" in desc:
        typer.echo(f"(5.15) min |mu1 mu3 + mu2| over the reference: {desc['min_controllability_515']:.4g}")
    if isinstance(desc.get("design"), dict) and "worst_margin" in desc["design"]:
        typer.echo(f"LMI re-check: worst vertex eigenvalue {desc['design']['worst_margin']:.3g} "
                   f"({desc['design']['vertices']} vertices), K = {desc['gain']}")
    from ..simulation.result import count  # here, not at the top: `walkctl list` and `--help` need no numba

    typer.echo(f"{res.status}: {res.message} ({count(res.steps_completed, 'impact')}, {res.nfev} RHS evaluations)")
    typer.echo(f"engine: {res.info.get('engine', 'scipy')}"
               + (f" ({res.info['engine_choice']})" if res.info.get("engine_choice") else ""))
    verdict = run.analysis["feasibility"]
    typer.echo(f"feasibility: {verdict.verdict()}")
    typer.echo(_saturation_line(run.built.plant, res, run.analysis))
    from ..io.experiment import expectation_line

    said = expectation_line(loaded, res.status, res.steps_completed, steps or loaded.config.simulation.steps, verdict)
    if said is not None:
        typer.echo(said)
    clearance = run.analysis["swing_foot_clearance"]
    if np.isfinite(clearance).any():  # none: no sample away from lift-off and touch-down
        lowest = float(np.nanmin(clearance))
        through = " (negative: the swing foot passes through the ground)" if lowest < 0 else ""
        typer.echo(f"lowest swing-foot height away from lift-off and touch-down: {lowest:.4g} m{through}")
    if has_free_walk(loaded, unsaturated):
        typer.echo("also walked without the torque limit, stored as /unsaturated (--no-unsaturated skips it)")
    typer.echo(f"wrote {run.path}")
    if figures if figures is not None else loaded.config.output.figures:
        _draw(run.path, chosen, style)
    if animate is not None:
        from .commands_animate import animate_file

        movie, frames = animate_file(run.path, animate, style=style)
        typer.echo(f"wrote {movie} ({frames})")
    if res.info.get("compile_deferred"):
        # no compilation in the background: no process outlives its command
        typer.echo("walkctl: `walkctl precompile` compiles the engine once for this environment; long walks, "
                   "Poincaré analyses and sweeps then run 50-100x faster", err=True)
    if not res.success:
        raise typer.Exit(exit_codes.FELL)
    if verdict.checked and not verdict.feasible:
        raise typer.Exit(exit_codes.INFEASIBLE)


def _saturation_line(robot: Robot, result: WalkResult, analysis: dict[str, Any]) -> str:
    """The motors' torque the controller asked for against what they gave, in one line."""
    from ..analysis.feasibility import actuator_limits, motor_torques

    def peak(tau: np.ndarray) -> float:
        u = motor_torques(robot, np.asarray(tau, dtype=float))
        return float(np.max(np.abs(u))) if u.size else float("nan")

    lim = [float(v) for v in actuator_limits(robot)[0] if np.isfinite(v)]
    bound = f" (limit {min(lim):.4g} N m)" if lim and min(lim) == max(lim) else " (limits per motor)" if lim \
        else " (the robot states no torque limit)"
    share = analysis.get("saturated_fraction", np.zeros(0))
    clipped = f"; saturated in {np.count_nonzero(share > 0)} of {share.size} steps, at most " \
              f"{100 * float(np.max(share)):.3g} % of a step's samples" if share.size and np.any(share > 0) else ""
    return (f"torque: peak applied {peak(result.tau):.4g} N m, requested {peak(result.tau_requested):.4g} N m"
            f"{bound}{clipped}")


@app.command("tune-trajectory")
@handled
def tune_trajectory(
    experiment: Path = typer.Argument(..., help="Experiment YAML file."),
    overrides: Optional[list[str]] = SetOption,
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="HDF5 file for the tuned reference."),
    overwrite: bool = OverwriteOption,
) -> None:
    """Tune the reference trajectory, print its parameters and write it to HDF5."""
    from ..experiment import tune_trajectory as tune

    run = tune(_load(experiment, overrides), output, overwrite)
    d = run.reference.describe()
    a, b = d["w_coeffs"]
    d = {**d, "a": a, "b": b}
    for key in ("kind", "step_length", "step_time", "xi2_0", "xi2_bracket", "a", "b", "q0", "qd0", "xi0",
                "landing_error", "t_max"):
        if key in d:
            typer.echo(f"{key:>14}: {d[key]}")
    tau = run.reference.tau(np.linspace(0, run.reference.period, 401))
    typer.echo(f"{'tau_ref range':>14}: [{tau.min():.4g}, {tau.max():.4g}] N m")
    typer.echo(f"wrote {run.path}")


@app.command()
@handled
def poincare(
    experiment: Path = typer.Argument(..., help="Experiment YAML file."),
    overrides: Optional[list[str]] = SetOption,
    section: Optional[str] = typer.Option(None, "--section", help="'time' (t = phase*T, default) or 'post_impact'."),
    workers: Optional[int] = typer.Option(None, "--workers", min=1, help="Processes evaluating the return map."),
    steps: Optional[int] = typer.Option(None, "--steps", min=1, help="Steps of the long walk (poincare.steps)."),
    reference: Optional[Path] = typer.Option(None, "--reference", help="Reuse the tuned reference in this file."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Result file."),
    figures: Optional[bool] = typer.Option(None, "--figures/--no-figures",
                                           help="Draw the report figures and the HTML page."),
    analytic_test: Optional[bool] = typer.Option(None, "--analytic-test/--no-analytic-test",
                                                 help="Also the analytic test (7.5)-(7.10) (poincare.analytic_test)."),
    overwrite: bool = OverwriteOption,
) -> None:
    """Fixed point, Jacobian and eigenvalues of the Poincaré return map (exit 3 if no fixed point)."""
    from ..experiment import run_poincare

    if section is not None and section not in ("time", "post_impact"):
        raise ConfigError(f"--section {section!r}: accepted values are 'time' and 'post_impact'.")
    extra = [] if analytic_test is None else [f"poincare.analytic_test={str(analytic_test).lower()}"]
    loaded = _load(experiment, (overrides or []) + extra)
    from ..experiment.run import check_steps

    check_steps(loaded, steps, "poincare")
    _note_compilation(loaded)
    from .display import progress

    with progress("Poincaré map", unit="evaluations of P") as bar:
        run = run_poincare(loaded, section=section, workers=workers, steps=steps, reference_file=reference,
                           output=output, overwrite=overwrite, on_evaluation=bar.set)
    r = run.result
    typer.echo(f"section: {r.section}; {r.message}")
    if r.converged:
        typer.echo(f"fixed point: {r.fixed_point.tolist()}")
        typer.echo(f"residual max|P(x*) - x*| = {r.residual:.3e}")
        typer.echo("eigenvalues: " + ", ".join(f"{e:.6g} (|.| = {abs(e):.6g})" for e in r.eigenvalues))
        typer.echo(f"Jacobian steps {r.steps[0]:g} and {r.steps[1]:g} agree to {r.jacobian_agreement:.2e} (relative)")
        typer.echo(f"spectral radius {r.spectral_radius:.6g} -> {'STABLE' if r.stable else 'UNSTABLE'}")
        if run.analytic is not None:
            a = run.analytic
            fmt = lambda ev: ", ".join(f"{abs(e):.6g}" for e in sorted(ev, key=abs, reverse=True))  # noqa: E731
            typer.echo(f"analytic test (7.9), |eigenvalues|: {fmt(a.eigenvalues_79)}")
            typer.echo(f"analytic test with the moving impact time (saltation), |eigenvalues|: {fmt(a.eigenvalues)}")
            typer.echo(f"numeric Poincaré, |eigenvalues|: {fmt(r.eigenvalues)}")
        if run.restricted is not None:
            typer.echo(run.restricted.summary())
        from ..simulation.result import count

        typer.echo(f"long walk: {run.walk.status}, {count(run.walk.steps_completed)}; fitted rate of "
                   f"||x_k - x*|| = {run.fitted_rate:.6g}")
    if run.feasibility is not None:
        typer.echo(f"long walk's feasibility: {run.feasibility.verdict()}")
    typer.echo(f"wrote {run.path}")
    if figures if figures is not None else loaded.config.output.figures:
        _draw(run.path)
    if not r.converged:
        raise typer.Exit(exit_codes.FELL)


@app.command()
@handled
def sweep(
    sweep_file: Path = typer.Argument(..., help="Sweep YAML file (base experiment + axes)."),
    overrides: Optional[list[str]] = typer.Option(None, "--set", help="Override a field of the base experiment of "
                                                  "every run, e.g. --set simulation.steps=10 (repeatable; after "
                                                  "the sweep file's overrides, before its axes)."),
    resume: bool = typer.Option(False, "--resume", help="Continue an interrupted sweep: run only what is missing."),
    fresh: bool = typer.Option(False, "--fresh", help="Discard the runs of an interrupted sweep and start again."),
    dask: Optional[str] = typer.Option(None, "--dask", help="'local': run on a Dask LocalCluster."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Address of a Dask scheduler, tcp://HOST:PORT."),
    workers: Optional[int] = typer.Option(None, "--workers", min=1, help="Worker processes (default: all cores)."),
    limit: Optional[int] = typer.Option(None, "--limit", min=1, help="Only the first N runs (a shortened sweep)."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Result file (default: the sweep's output)."),
    figures: bool = typer.Option(True, "--figures/--no-figures",
                                 help="Draw the sweep's report figures and its HTML page."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing result of another sweep (or of "
                                   "another version of this one)."),
) -> None:
    """Run a grid or Monte Carlo study; exit 0 if every run walked, 3 if some fell or failed."""
    from ..studies.sweep import load_sweep, run_sweep

    if dask is not None and dask != "local":
        raise ConfigError(f"--dask {dask!r}: the accepted value is 'local'; use --scheduler tcp://HOST:PORT for a "
                          f"running cluster.")
    if resume and fresh:
        raise ConfigError("--resume and --fresh exclude each other.")
    target = scheduler or dask
    outcome = run_sweep(load_sweep(sweep_file, overrides or ()), output=output, resume=resume, fresh=fresh, scheduler=target,
                        workers=workers, limit=limit, overwrite=overwrite)
    typer.echo(f"{outcome.total} runs ({outcome.ran} run now): "
               + ", ".join(f"{v} {k}" for k, v in sorted(outcome.counts.items())))
    typer.echo(f"wrote {outcome.path}")
    if outcome.interrupted:
        again = "".join(f" --set {shlex.quote(o)}" for o in overrides or ())
        typer.echo(f"{outcome.interrupted}; continue with: walkctl sweep {sweep_file}{again} --resume", err=True)
        raise typer.Exit(exit_codes.INTERRUPTED)
    if figures:
        _draw(outcome.path)
    if not outcome.all_walked:
        raise typer.Exit(exit_codes.FELL)


@app.command("saturation-study")
@handled
def saturation_study_command(
    experiment: Path = typer.Argument(..., help="Base experiment (robot, gait, initial error)."),
    overrides: Optional[list[str]] = SetOption,
    controllers: Optional[list[str]] = typer.Option(None, "--controller", help="Only these designs (repeatable): "
                                                    "lmi_box, lmi_prism6, lmi_hull, analytical, "
                                                    "extended_analytical, approximate_analytical, tilde_analytical "
                                                    "(or any controller block or plugin)."),
    references: Optional[list[str]] = typer.Option(None, "--reference-kind", help="pseudo_passive and/or multi_step."),
    steps: int = typer.Option(20, "--steps", min=1, help="Steps that must be walked."),
    tolerance: float = typer.Option(0.25, "--tolerance", min=1e-3, help="Bisection tolerance on tau_max [N m]."),
    upper: float = typer.Option(100.0, "--upper", min=0.1, help="Largest tau_max searched [N m]."),
    workers: int = typer.Option(2, "--workers", min=1, help="Processes (one case each)."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Result file (.h5); the table and the plot "
                                          "are written beside it."),
) -> None:
    """Lowest torque limit with which each Chapter 5 design still walks, for each reference."""
    from .. import registry
    from ..io.experiment import load_experiment
    from ..studies.saturation import (
        DEFAULT_CONTROLLERS,
        DEFAULT_REFERENCES,
        plot_study,
        ranking,
        saturation_study,
        study_rows,
        study_table,
        write_study,
    )

    loaded = _load(experiment, overrides)
    known = dict(DEFAULT_CONTROLLERS)
    cases = []
    for c in controllers or list(known):  # a default design's label, a controller block, or a mapping
        if c not in known:
            load_experiment(loaded.config.model_dump(mode="json"), [f"controller={c}"], source=loaded.source)
        parsed = yaml_input.loads(c) if c not in known else None
        cases.append((c, known[c] if c in known else parsed if isinstance(parsed, dict) else {"use": c}))
    refs = references or list(DEFAULT_REFERENCES)
    trajectories = [s.name for s in registry.list_plugins("trajectory") if not s.deprecated]
    bad = [r for r in refs if r not in trajectories]
    if bad:
        raise ConfigError(f"--reference-kind {', '.join(bad)}: accepted are {', '.join(trajectories)}.")
    from ..io.outputs import check_output

    path = output or Path(f"results/{loaded.config.name}_saturation_study.h5")
    for target, role in ((path, "output"), (path.with_suffix(".txt"), "table"),
                         (path.with_name(path.stem + "_plot.png"), "plot")):  # every output, before the study
        check_output(target, inputs=(experiment,), source=experiment, what=role)
    from .display import print_table, progress

    with progress("saturation study", len(cases) * len(refs), "designs x references") as bar:
        rows = saturation_study(loaded, controllers=cases, references=refs, steps=steps, hi=upper, tol=tolerance,
                                workers=workers, progress=lambda r: bar.advance(
                                    1, f"{r.controller} on {r.reference}: {r.lowest_limit:.2f} N m"))
    lines = study_table(rows)
    print_table(*study_rows(rows), numeric=range(2, 8))
    notes = [f"ranking on {ref} (lowest limit first): " + ", ".join(f"{c} {v:.1f}" for c, v in ranking(rows, ref))
             for ref in refs]
    from ..analysis.feasibility import actuator_limits
    from ..experiment import build_robot

    robot = build_robot(loaded)
    own = [float(v) for v in actuator_limits(robot)[0]]
    notes.append("the robot's own actuators: " + (", ".join(f"{v:g}" for v in own) + " N m ("
                 + getattr(getattr(robot, "topology", None), "limits_source", "") + "); a lowest limit above "
                 "them is not a walk this robot could do" if all(math.isfinite(v) for v in own) else
                 "no torque limit stated in the robot table"))
    notes.append("thesis (section 5.2-5.6, its own robot and gains): LMI box ~25 N m; LMI prism (6 vertices), "
                 "analytical and approximate analytical ~10 N m; extended and tilde analytical ~15 N m; the convex "
                 "hull (lmi_hull) is not in the thesis")
    lines += notes
    for line in notes:
        typer.echo(line)
    write_study(path, rows, loaded)
    write_text_atomic(path.with_suffix(".txt"), "\n".join(lines) + "\n")
    typer.echo(f"wrote {path}")
    typer.echo(f"wrote {path.with_suffix('.txt')}")
    for p in plot_study(rows, path.with_name(path.stem + "_plot")):
        typer.echo(f"wrote {p}")


@app.command()
@handled
def report(
    results: list[Path] = typer.Argument(..., help="Result HDF5 files (walks, Poincaré results or sweeps)."),
    compare: Optional[Path] = typer.Option(None, "--compare", help="With several walks: path (no suffix) of the "
                                           "comparison figure and table; default: <first>_comparison."),
    formats: Optional[list[str]] = FormatOption,
    style: Optional[str] = StyleOption,
    poincare: Optional[Path] = typer.Option(None, "--poincare", help="A walkctl poincare result that judges the "
                                            "walks' convergence (default: <stem>_poincare.h5 beside a walk, if "
                                            "it is of the same configuration; else a fitted rate)."),
) -> None:
    """Draw the figures and the HTML page of result files (beside each file); several walks are also compared."""
    from ..report import report_comparison
    from ..report.style import check_style

    chosen = _formats(formats)
    check_style(style)
    from ..io.outputs import check_output

    for result in results:
        if not result.is_file():
            raise ResultFileError(f"{result}: no such result file. Run 'walkctl simulate' first.")
    for result in results:  # the page and the figures go beside each file: that folder must take them
        check_output(result.with_suffix(".html"), inputs=results, what="page")
    out = compare or results[0].with_name(results[0].stem + "_comparison")
    if len(results) > 1:
        check_output(out.with_name(out.name + ".txt"), inputs=results, what="comparison table")
    if poincare is not None and not poincare.is_file():
        raise ResultFileError(f"--poincare {poincare}: no such result file. Run 'walkctl poincare' first.")
    for result in results:
        _draw(result, chosen, style, poincare)
    if len(results) > 1:
        from .display import status

        with status(f"comparing {len(results)} walks"):
            files = report_comparison(results, out, chosen, style)
        from ..report.comparison import comparison_rows
        from ..simulation.result import count
        from .display import print_table

        for w in files.walks:
            typer.echo(f"{w.label}: {w.status}, {count(w.steps_completed)} ({w.path})")
        print_table(*comparison_rows(files.walks), title="tracking error ||xi - xi_ref|| right after impact k",
                    numeric=range(len(files.walks) + 1))
        for p in files:
            typer.echo(f"wrote {p}")


@app.command("export-model")
@handled
def export_model(
    robot: str = typer.Argument(..., help="A robot block name (configs/robots/), a robot YAML file, or an experiment "
                                          "file (its robot section)."),
    fmt: str = typer.Option("mjcf", "--format", help="Output format: mjcf (MuJoCo)."),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="File to write (default: <robot>.xml)."),
) -> None:
    """Write a robot as MuJoCo MJCF: a free planar base at the stance foot, walkctl's joint names and angles."""
    from ..io.experiment import load_robot_section
    from ..io.outputs import check_output
    from ..robots.mjcf import to_mjcf

    if fmt != "mjcf":
        raise ConfigError(f"--format {fmt!r}: the accepted format is mjcf.")
    # before the robot is built: never its own input (a robot table replaced by MJCF), a folder or a device
    path = check_output(output or Path(f"{Path(robot).stem}.xml"), inputs=(robot,))
    built = load_robot_section(robot)
    write_text_atomic(path, to_mjcf(built))
    typer.echo(f"wrote {path} ({built.n_dof} joints: {', '.join(built.joint_names)}; MuJoCo orders them along the "
               f"tree, match them by name)")


@app.command("list")
def list_plugins(kind: Optional[str] = typer.Argument(None, help="Only this kind (robot, trajectory, controller, "
                                                                  "observer, saturation, sensor).")) -> None:
    """Print the config blocks an experiment can name (robot: compass_gait), then the plugin kinds."""
    from .. import registry
    from ..io.blocks import list_blocks

    if kind is not None and kind not in registry.KINDS:
        fail(f"unknown plugin kind {kind!r}; accepted: {', '.join(registry.KINDS)}", exit_codes.CONFIG_ERROR)
    from rich.markup import escape

    from .display import print_table

    blocks = list_blocks(section=kind) if kind in (None, "robot", "trajectory", "controller", "observer",
                                                   "saturation") else []
    if blocks:
        print_table(("section", "block", "description", "where"),
                    [(b.section, b.name + (" (deprecated)" if b.deprecated else ""), escape(b.description),
                      "shipped" if b.shipped else escape(str(b.path))) for b in blocks],
                    title="Config blocks (robot: NAME, controller: NAME, ...), shipped and yours")
    specs = sorted(registry.list_plugins(kind), key=lambda s: (registry.KINDS.index(s.kind), bool(s.deprecated),
                                                                 s.name))
    print_table(("kind", "plugin", "description", "entry point"),
                [(s.kind, s.name + (" (deprecated)" if s.deprecated else ""), escape(s.summary()),
                  s.describe()["entry_point"]) for s in specs],
                title="Plugin kinds (kind: NAME in a section or a block)")


@app.command()
@handled
def precompile(
    experiments: Optional[list[Path]] = typer.Argument(
        None, help="Experiment files whose robot models are compiled too (default: only the engine and the "
                   "built-in plugins)."),
    jobs: int = typer.Option(2, min=1, help="Processes (the engine and the plugins compile in parallel)."),
) -> None:
    """Compile the compiled engine and the plugins' kernels into the disk caches now, once per environment
    (e.g. before a sweep, whose workers would otherwise each compile them)."""
    from ..experiment.precompile import precompile as run

    for what, seconds in run(experiments or (), jobs):
        typer.echo(f"{what}: {seconds:.1f} s")


@app.command("check-linearization")
@handled
def check_linearization(
    experiment: Path = typer.Argument(..., help="Experiment YAML file (its robot is checked)."),
    overrides: Optional[list[str]] = SetOption,
    samples: int = typer.Option(20, min=1, help="Number of sample states."),
    seed: int = typer.Option(0, help="Seed of the sample states."),
) -> None:
    """Check the involutivity argument (3.8) and the relative degree of sigma numerically."""
    from ..exceptions import ConfigError
    from ..experiment import build_robot
    from ..linearization.involutivity import check_involutivity
    from ..robots import capabilities

    loaded = _load(experiment, overrides)
    robot = build_robot(loaded)
    if "two_joints" not in capabilities(robot):
        raise ConfigError(f"{experiment}: field 'robot': check-linearization evaluates the Acrobot's brackets (3.8) "
                          f"symbolically, for a two-joint biped; this robot has the joints "
                          f"{', '.join(robot.joint_names)}. (The generalized Acrobot of a robot with constrained "
                          f"joints is checked along simulated motions by tests/test_embedding.py.)")
    rep = check_involutivity(robot, samples, seed)
    for line in rep.lines():
        typer.echo(line)
    if not rep.delta1_involutive:
        raise typer.Exit(exit_codes.FELL)


def _register_command_modules() -> None:
    """Commands kept in their own modules, ``walkctl/cli/commands_*.py``, each with ``register(app)``."""
    import importlib
    import pkgutil

    from . import __path__ as here

    for module in sorted(m.name for m in pkgutil.iter_modules(here) if m.name.startswith("commands_")):
        importlib.import_module(f"{__package__}.{module}").register(app)


_register_command_modules()


def main() -> None:
    """Console-script entry point."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
