"""Domain exceptions of walkctl.

Each subclasses the built-in exception a generic caller would expect, so that
``except ValueError`` still catches a bad configuration.  The CLI maps them to
distinct exit codes (see :mod:`walkctl.cli.exit_codes`).
"""

from __future__ import annotations


class WalkctlError(Exception):
    """Base class of every walkctl error."""


#: the longest message of a ConfigError: the CLI prints it as one paragraph, however large the input it quotes
MAX_MESSAGE = 1500


class ConfigError(WalkctlError, ValueError):
    """An experiment file, a config block or a ``--set`` override is invalid.

    The message is cut at :data:`MAX_MESSAGE` characters: the places that quote input cut what they quote,
    this is the last bound.
    """

    def __str__(self) -> str:
        text = super().__str__()
        if len(text) <= MAX_MESSAGE:
            return text
        note = f" ... (message cut at {MAX_MESSAGE} characters)"
        return text[:MAX_MESSAGE - len(note)] + note


class PluginNotFoundError(ConfigError, LookupError):
    """A plugin name is not registered for its kind."""


class SingularityError(WalkctlError, ArithmeticError):
    """The linearizing transformation is singular (alpha = 0, det Phi = 0) or
    its inverse (the Newton solve of (3.32)) did not converge."""


class TuningError(WalkctlError, RuntimeError):
    """A reference trajectory could not be tuned (no bracketed root, ...)."""


class ResultFileError(WalkctlError, OSError):
    """A result file is missing, unreadable or lacks the expected groups."""


class DesignError(WalkctlError, ValueError):
    """A controller design has no solution (an infeasible LMI, a violated theorem condition, ...)."""


class EngineError(ConfigError):
    """The compiled engine was asked for but cannot run this loop (a plugin without a kernel, another integrator)."""
