"""The names of the compiled engine's old home, where benchmarks and other packages import them from.

The compiled engine is :mod:`.engines.compiled`; ``engine: auto`` and the walk of a built system are in
:mod:`.driver`.  A test that replaces one of these names (``monkeypatch``) replaces it in its home module.
"""

from .driver import COMPILE_SECONDS, auto_engine, simulate_walk_compiled
from .engines.compiled import COMPILED_METHODS, CompiledSystem, compile_engine, compiled_system, engine_is_cached

__all__ = ["COMPILED_METHODS", "COMPILE_SECONDS", "CompiledSystem", "auto_engine", "compile_engine",
           "compiled_system", "engine_is_cached", "simulate_walk_compiled"]
