"""walkctl: modelling and control of underactuated walking robots.

Implements M. Anderle, *Modelling and control of walking robots* (CTU Prague,
2015); equation numbers such as (3.24) refer to that thesis.

The plugin registry is the entry to everything::

    import walkctl
    robot = walkctl.make("robot/planar_biped", **table)
"""

from .registry import list_plugins, make, register, spec

__version__ = "0.2.0.dev0"
__all__ = ["__version__", "list_plugins", "make", "register", "spec"]


def __getattr__(name: str) -> object:
    if name == "list":  # the 0.1.0 name of list_plugins; not in __all__, so `import *` keeps the builtin
        from .registry import list_plugins as fn

        return fn
    raise AttributeError(f"module 'walkctl' has no attribute {name!r}")
