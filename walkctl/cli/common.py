"""What the command modules share with :mod:`.main`: the error handling of every command and the ``--set`` option.

Below :mod:`.main` and the ``commands_*`` modules it registers, which all import from here, so that none of
them imports :mod:`.main` back.
"""

from __future__ import annotations

import functools
from typing import Callable, NoReturn, ParamSpec, TypeVar

import typer

from ..exceptions import ConfigError, DesignError, ResultFileError, SingularityError, TuningError
from . import exit_codes

SetOption = typer.Option(None, "--set", help="Override a field: section.field=value (repeatable).")


P = ParamSpec("P")
R = TypeVar("R")


def fail(message: str, code: int) -> NoReturn:
    """Print ``message`` on stderr and exit with ``code`` (of :mod:`.exit_codes`)."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def handled(fn: Callable[P, R]) -> Callable[P, R]:
    """Map domain errors to exit codes with a one-paragraph message."""

    @functools.wraps(fn)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return fn(*args, **kwargs)
        except ConfigError as exc:
            fail(str(exc), exit_codes.CONFIG_ERROR)
        except TuningError as exc:
            fail(str(exc), exit_codes.TUNING_FAILED)
        except ResultFileError as exc:
            fail(str(exc), exit_codes.RESULT_FILE_ERROR)
        except SingularityError as exc:
            fail(str(exc), exit_codes.FELL)
        except DesignError as exc:
            fail(str(exc), exit_codes.DESIGN_FAILED)
        except KeyboardInterrupt:  # click would print "Aborted!" and exit 1
            # every file is written whole or not at all (numerics.atomic): what was listed as written is complete
            fail("interrupted (Ctrl-C); a file not listed above as written was not written or changed, and "
                  "those listed are complete.", exit_codes.INTERRUPTED)

    return wrapper
