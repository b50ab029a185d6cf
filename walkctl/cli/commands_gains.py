"""``walkctl tune-gains EXPERIMENT``: the gentlest time-scale gain with which the robot walks feasibly and converges.

A thin wrapper over :func:`walkctl.studies.gain_tuning.tune_gains`. Registered by
:func:`walkctl.cli.main._register_command_modules` through :func:`register`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer


def _values(text: Optional[str]) -> Optional[list[float]]:
    """``"5,10,20"`` -> [5.0, 10.0, 20.0]; a bad list is a ConfigError naming --values."""
    from ..exceptions import ConfigError

    if text is None:
        return None
    try:
        values = [float(v) for v in text.replace(" ", "").split(",") if v]
    except ValueError:
        values = []
    if not values or not all(math.isfinite(v) for v in values):
        raise ConfigError(f"--values {text!r}: give the gain's values as finite numbers separated by commas, e.g. "
                          f"--values 5,10,20.")
    return values


def register(app: typer.Typer) -> None:
    """Add ``walkctl tune-gains`` to ``app``."""
    from .common import SetOption, fail, handled

    @app.command("tune-gains")
    @handled
    def tune_gains(
        experiment: Path = typer.Argument(..., help="The experiment YAML file."),
        values: Optional[str] = typer.Option(None, "--values", help="The gain's values to try, comma-separated "
                                             "(default: the law's grid, e.g. Theta 2..50, epsilon 1.0..0.05 s)."),
        steps: int = typer.Option(30, min=2, max=1000, help="Steps of each walk."),
        poincare: bool = typer.Option(True, "--poincare/--no-poincare", help="Test convergence by the Poincaré "
                                      "map (default); without, the gentlest value that walks feasibly is chosen."),
        overrides: Optional[list[str]] = SetOption,
    ) -> None:
        """Choose the controller's time-scale gain (Theta, epsilon, the LMI decay rate): walk every value within
        the robot's limits, then take the gentlest that walks feasibly and whose Poincaré map is stable
        (docs/choosing-gains.md). Nothing is written; the choice is printed as a --set."""
        from ..io.experiment import load_experiment
        from ..studies.gain_tuning import GainTrial
        from ..studies.gain_tuning import tune_gains as tune
        from . import exit_codes
        from .display import print_table

        if not experiment.is_file():
            from ..exceptions import ConfigError

            raise ConfigError(f"{experiment}: no such experiment file.")
        loaded = load_experiment(experiment, overrides or [])
        given = _values(values)

        def progress(trial: GainTrial) -> None:
            radius = "" if math.isnan(trial.spectral_radius) else f", spectral radius {trial.spectral_radius:.4g}"
            typer.echo(f"{trial.value:g}: {trial.status}, {trial.verdict}{radius}", err=True)

        found = tune(loaded, values=given, steps=steps, poincare=poincare, on_trial=progress)
        def number(v: float, fmt: str = ".4g") -> str:
            return "-" if math.isnan(v) else format(v, fmt)

        rows = [[f"{t.value:g}", f"{t.status} ({t.steps_completed} steps)", "yes" if t.feasible else "no",
                 t.verdict, number(t.peak_requested), number(t.peak_torque) + (" (saturated)" if t.saturated else ""),
                 number(t.spectral_radius) + ("" if t.converged is not False else " (not converged)")]
                for t in found.trials]
        print_table([f"{found.gain} [{found.units}]", "walk", "feasible", "verdict", "peak |tau| asked [N m]",
                     "applied [N m]", "spectral radius"], rows, numeric=(0, 4, 5, 6),
                    title=f"{loaded.config.name}: {found.gain} from the gentlest ({found.faster} is faster), "
                          f"{steps} steps each")
        window = found.window
        if window is not None:
            typer.echo(f"walks feasibly for {found.gain} from {window[0]:g} to {window[1]:g} {found.units} of the "
                       f"values tried")
        if found.chosen is None:
            fail(f"{experiment}: no value of controller.{found.gain} tried walks {steps} steps feasibly"
                 + (" with a stable Poincaré map" if poincare and window is not None else "")
                 + "; the reference (or the robot's limits), not the gains, is what to change first "
                   "(docs/choosing-gains.md).", exit_codes.DESIGN_FAILED)
        c = found.chosen
        typer.echo(f"chosen: --set controller.{found.gain}={c.value:g} (the gentlest that walks {steps} steps "
                   f"feasibly" + (" within the saturation" if not c.saturated else ", riding the saturation: no "
                                  "value tried stays within it")
                   + (f", spectral radius {c.spectral_radius:.4g}" if poincare else "") + ")")
