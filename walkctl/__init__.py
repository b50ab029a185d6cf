"""walkctl: modelling and control of underactuated walking robots.

Implements M. Anderle, *Modelling and control of walking robots* (CTU Prague,
2015); equation numbers such as (3.24) refer to that thesis.

The plugin registry is the entry to everything::

    import walkctl
    robot = walkctl.make("robot", "acrobot", leg_mass=5.0)
"""

from .registry import list, make, register  # noqa: A004 - the registry's public names

__version__ = "0.1.0"
__all__ = ["__version__", "list", "make", "register"]
