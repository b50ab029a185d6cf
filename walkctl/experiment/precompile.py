"""Compile the compiled engine before it is needed (``walkctl precompile``).

The first compiled walk in a fresh environment compiles the engine (the walk kernel, about 20 s on the project's
machine) and every plugin kernel it meets (a robot table's generated model, about 10 s for the 4-link);
later processes load them from the disk caches (:mod:`walkctl.numerics.cache`, ``docs/compiled-engine.md``).
Processes that start together (the workers of a sweep, of a test run) would each compile the same code.
:func:`precompile` does it once, with the engine and the plugins' kernels compiled in parallel processes:
the walk kernel does not depend on the plugins, which it calls by address.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Sequence


def _engine() -> tuple[str, float]:
    from ..simulation.engines.compiled import compile_engine

    t0 = time.perf_counter()
    compile_engine()
    return "the engine (walk kernel)", time.perf_counter() - t0


def _modules() -> tuple[str, float]:
    """The built-in plugins' kernels: cfuncs, compiled when their modules are imported (a controller's in its
    own module, the others' in their packages' ``kernels``)."""
    import importlib

    from .. import registry

    t0 = time.perf_counter()
    for module in ("observers", "trajectories", "linearization", "numerics"):
        importlib.import_module(f"walkctl.{module}.kernels")
    for spec in registry.list_plugins():
        if isinstance(spec.entry_point, str) and spec.entry_point.startswith("walkctl."):
            importlib.import_module(spec.entry_point.partition(":")[0])
    importlib.import_module("walkctl.controllers.embedded")
    return "the built-in plugins' kernels", time.perf_counter() - t0


def _robots(paths: Sequence[str]) -> list[str]:
    """One experiment file per distinct robot model (robot and plant) of the experiments."""
    from ..io.experiment import load_experiment
    from ..numerics.cache import fingerprint

    seen: dict[str, str] = {}
    for path in paths:
        loaded = load_experiment(path)
        cfg = loaded.config
        for block in (cfg.robot.model_dump(mode="json"), {**cfg.robot.model_dump(mode="json"), **dict(cfg.plant)}):
            seen.setdefault(fingerprint(block), path)
    return list(dict.fromkeys(seen.values()))


def _robot_models(path: str) -> tuple[str, float]:
    """The generated model kernels of one experiment's robot and plant."""
    from ..io.experiment import load_experiment
    from .build import build_plant, build_robot

    t0 = time.perf_counter()
    loaded = load_experiment(path)
    robot = build_robot(loaded)
    for r in {id(r): r for r in (robot, build_plant(loaded, robot))}.values():
        kernel = getattr(r, "kernel", None)
        if callable(kernel):
            kernel()
    return f"the robot model of {Path(path).name}", time.perf_counter() - t0


def precompile(experiments: Sequence[str | Path] = (), jobs: int = 2) -> list[tuple[str, float]]:
    """Compile the engine, the built-in plugins' kernels and the experiments' robot models.

    Returns (what, seconds) per part.  The parts run in ``jobs`` processes, the engine's (the longest) first.
    Raises :class:`~walkctl.exceptions.ConfigError` for an experiment file that does not load, before
    compiling anything.
    """
    paths = _robots([str(p) for p in experiments])  # loads (checks) every file
    from ..numerics.cache import state

    state()  # the cache is checked (and a note printed) once, here, not in every worker
    if jobs <= 1:
        return [_engine(), _modules(), *(_robot_models(p) for p in paths)]
    from ..numerics.processes import running_pool

    # its workers die with the command, even under kill -9; Ctrl-C or a failed part stops the others
    with running_pool(jobs) as pool:
        parts = [pool.submit(_engine), *(pool.submit(_robot_models, p) for p in paths), pool.submit(_modules)]
        return [f.result() for f in parts]
