"""``walkctl check-plugin``: a registered plugin against its contracts (:func:`walkctl.experiment.check.check_plugin`).

Registered by :func:`walkctl.cli.main._register_command_modules` through :func:`register`.
"""

from __future__ import annotations

import typer


def register(app: typer.Typer) -> None:
    from . import exit_codes
    from .common import handled

    @app.command("check-plugin")
    @handled
    def check_plugin(
        name: str = typer.Argument(..., help="A plugin id (controller/analytical, observer/reduced, ...) or the name "
                                             "of a controller."),
        states: int = typer.Option(1000, min=1, max=1_000_000,
                                   help="Random states at which a kernel is compared with its Python oracle, per "
                                        "robot and gait."),
        seed: int = typer.Option(0, min=0, help="Seed of those states."),
    ) -> None:
        """Check a plugin as the test suite does: its config round trip; on every shipped robot and gait it is
        compatible with, its protocol members; its kernel's data layout and docstring, and the kernel against
        its Python oracle at random states. Exits 0 when every check passes, 9 when one fails."""
        from ..experiment.check import check_plugin as run

        report = run(name, states=states, seed=seed)
        typer.echo(report.summary())
        if not report.passed:
            raise typer.Exit(exit_codes.CHECK_FAILED)
