"""numba's cache of walkctl's kernels is invalidated by a change of any code a kernel is compiled from."""

from __future__ import annotations

from walkctl.numerics import jit_cache
from walkctl.numerics.cache import cache_dir


def test_the_sources_cover_what_the_walk_kernel_inlines_and_reads():
    names = {str(p.relative_to(jit_cache.PACKAGE)) for p in jit_cache.kernel_sources()}
    # loop.py is inlined into walk.py; guards.py's CONTACT_RESOLUTION and kernel_types' intrinsics are
    # compiled in; the plugins' kernels call numerics/kernels.py
    assert {"simulation/kernels/walk.py", "simulation/kernels/loop.py", "simulation/kernels/dop853.py",
            "simulation/guards.py", "numerics/kernel_types.py", "numerics/kernels.py", "controllers/analytical.py",
            "observers/kernels.py", "trajectories/kernels.py", "linearization/kernels.py"} <= names
    assert "io/schema.py" not in names and "report/walk.py" not in names  # editing these recompiles nothing


def test_walkctl_kernels_use_the_locator_and_its_stamp_covers_every_source(monkeypatch):
    from walkctl.controllers.analytical import analytical_kernel as analytical
    from walkctl.simulation.kernels.walk import walk_kernel

    for fn in (walk_kernel, analytical):
        locator = fn._cache._impl.locator
        assert isinstance(locator, jit_cache.KernelCacheLocator)
        path = locator.get_cache_path()
        assert path.startswith(str(cache_dir("numba"))), path
    locator = walk_kernel._cache._impl.locator
    before = locator.get_source_stamp()
    monkeypatch.setattr(jit_cache, "sources_fingerprint", lambda: "an edited loop.py")
    after = locator.get_source_stamp()
    assert before[0] == after[0] and before != after  # same walk.py, another dependency: another stamp


def test_functions_outside_walkctl_keep_numbas_own_locators(tmp_path):
    py = tmp_path / "user_module.py"
    py.write_text("def f():\n    return 1\n")
    namespace: dict = {}
    exec(compile(py.read_text(), str(py), "exec"), namespace)
    assert jit_cache.KernelCacheLocator.from_function(namespace["f"], str(py)) is None


def test_imports_for_annotations_only_are_not_imports(tmp_path, monkeypatch):
    """``if TYPE_CHECKING:`` imports never run: they stamp no kernel, cross no layer and close no circle."""
    package = tmp_path / "walkctl"
    (package / "sub").mkdir(parents=True)
    for name in ("a.py", "b.py", "c.py", "sub/__init__.py"):
        (package / name).write_text("")
    (package / "sub" / "m.py").write_text(
        "from typing import TYPE_CHECKING\n\nfrom .. import a\n\nif TYPE_CHECKING:\n    from .. import b\nelse:\n"
        "    from .. import c\n\n\ndef f():\n    from .. import b\n")
    monkeypatch.setattr(jit_cache, "PACKAGE", package)
    found = {p.name for p in jit_cache.walkctl_imports(package / "sub" / "m.py")}
    assert found == {"a.py", "c.py", "b.py"}  # b through the function's import, not the TYPE_CHECKING block
    (package / "sub" / "m.py").write_text("from typing import TYPE_CHECKING\n\nif TYPE_CHECKING:\n    from .. import b\n")
    assert jit_cache.walkctl_imports(package / "sub" / "m.py") == set()
