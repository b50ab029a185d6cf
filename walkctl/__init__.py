"""walkctl: modelling and control of underactuated walking robots.

Implements M. Anderle, *Modelling and control of walking robots* (CTU Prague,
2015); equation numbers such as (3.24) refer to that thesis.

The Python API (:mod:`walkctl.api`, reference in ``docs/api.md``) runs experiments and returns typed
results; nothing is written unless asked::

    import walkctl
    walk = walkctl.simulate("experiments/acrobot_multi_step.yaml", steps=5)
    walk.to_dataframe()                        # one row per step
    walkctl.load("results/acrobot_multi_step.h5")

The plugin registry is the entry to every part::

    robot = walkctl.make("robot/planar_biped", **table)
"""

from .registry import list_plugins, make, register, spec

__version__ = "0.2.0.dev0"

#: the names of the Python API, defined in :mod:`walkctl.api` and imported on first use
_API = ("load_experiment", "simulate", "poincare", "tune", "sweep", "load", "show_robot", "show_gait", "Walk", "Poincare",
        "Reference", "Sweep", "SaturationStudy", "RobotView", "GaitView")
#: names defined elsewhere, imported on first use too: the plugin checker (``walkctl check-plugin``)
_LAZY = {"check_plugin": "walkctl.experiment.check", "PluginCheck": "walkctl.experiment.check"}
__all__ = ["__version__", "list_plugins", "make", "register", "spec", *_API, *_LAZY]


def __getattr__(name: str) -> object:
    if name == "list":  # the 0.1.0 name of list_plugins; not in __all__, so `import *` keeps the builtin
        from .registry import list_plugins as fn

        return fn
    if name in _API or name in _LAZY:
        # by name, not by an import statement: every compiled kernel's cache key covers the modules this file
        # imports (walkctl.numerics.jit_cache.kernel_sources), and the API imports nearly all of walkctl
        import importlib

        value = getattr(importlib.import_module(_LAZY.get(name, f"{__name__}.api")), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'walkctl' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_API})
