"""``walkctl show-robot ROBOT|EXPERIMENT [-o robot.png|robot.html] [--q Q1,Q2,...]``: the robot before the walk.

A thin wrapper over :func:`walkctl.api.show_robot`. Registered by :func:`walkctl.cli.main._register_command_modules`
through :func:`register`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer


def _angles(text: Optional[str]) -> Optional[list[float]]:
    """``"0.1,3.2"`` -> [0.1, 3.2]; a bad list is a ConfigError naming --q."""
    from ..exceptions import ConfigError

    if text is None:
        return None
    try:
        return [float(v) for v in text.replace(" ", "").split(",") if v]
    except ValueError:
        raise ConfigError(f"--q {text!r}: give the joint angles [rad] as numbers separated by commas, in the "
                          f"robot's joint order (q1 first), e.g. --q -0.2,3.54.") from None


def register(app: typer.Typer) -> None:
    """Add ``walkctl show-robot`` to ``app``."""
    from .common import SetOption, handled

    @app.command("show-robot")
    @handled
    def show_robot(
        robot: str = typer.Argument(..., help="A robot block name (configs/robots/), a robot YAML file, or an "
                                              "experiment file (its robot, at the walk's initial state)."),
        output: Optional[Path] = typer.Option(None, "--output", "-o", help="robot.png, .pdf or .svg (the figure) or "
                                              "robot.html (the tables and the figure); default: <name>_robot.png."),
        q: Optional[str] = typer.Option(None, "--q", help="Draw at these joint angles [rad], comma-separated in "
                                        "the robot's joint order (default: an experiment's initial state, a "
                                        "table's start of a symmetric step of 0.4 leg lengths)."),
        overrides: Optional[list[str]] = SetOption,
    ) -> None:
        """Draw a robot at its initial posture and print its segments, joints (angles, sign conventions, ranges),
        actuator limits, total mass, centre of mass and the leg's inertia about the hip."""
        from ..api import show_robot as show
        from ..io.outputs import check_output
        from .display import print_table

        path = check_output(output or Path(f"{Path(robot).stem}_robot.png"), inputs=(robot,))
        view = show(robot, _angles(q), overrides=overrides or (), output=path)
        from rich.markup import escape

        for caption, headers, rows in view.tables():  # the units' brackets are not rich's markup
            print_table([escape(h) for h in headers or ("", "")], [[escape(c) for c in r] for r in rows],
                        title=caption)
        typer.echo(f"wrote {path}")
