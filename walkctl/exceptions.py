"""Domain exceptions of walkctl.

Each subclasses the built-in exception a generic caller would expect, so that
``except ValueError`` still catches a bad configuration.  The CLI maps them to
distinct exit codes (see :mod:`walkctl.cli.exit_codes`).
"""

from __future__ import annotations


class WalkctlError(Exception):
    """Base class of every walkctl error."""


class ConfigError(WalkctlError, ValueError):
    """An experiment file, a config block or a ``--set`` override is invalid."""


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
