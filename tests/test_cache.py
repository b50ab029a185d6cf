"""The cache layer (issue 25): keys that cover the generator's source, trust, damage, locks, the suite's own cache.

Most tests run on a fresh cache folder of their own (the ``fresh`` fixture) with a stand-in for sympy's
generator (``fake_generator``), which writes a module in milliseconds instead of seconds: what is tested is
what the cache does with the generator's output, not the output. The fault-injection test at the end kills
real cold precompiles.
"""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from walkctl.numerics import cache, jit_cache
from walkctl.robots import biped_codegen
from walkctl.robots.biped_table import BipedTopology, PlanarBipedConfig

from .conftest import ROOT, TEST_CACHE, robot_table

ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


def _topology() -> BipedTopology:
    return BipedTopology.from_config(PlanarBipedConfig(**{k: v for k, v in robot_table("acrobot").items()
                                                           if k != "kind"}))


@pytest.fixture
def fresh(tmp_path, monkeypatch):
    """A fresh cache folder (``tmp_path/cache``) for this test, and none of this process's memos of others."""
    root = tmp_path / "cache"
    monkeypatch.setenv(cache.CACHE_ENV, str(root))
    monkeypatch.delenv(cache.STRICT_ENV, raising=False)
    monkeypatch.setattr(cache, "_states", {})
    monkeypatch.setattr(cache, "_noted", set())
    monkeypatch.setattr(biped_codegen, "_loaded", {})
    monkeypatch.setattr(biped_codegen, "_entries", {})
    return root


@pytest.fixture
def fake_generator(monkeypatch):
    """sympy's generator replaced by one that returns a small module marked ``MARK``; returns its call list."""
    from walkctl.robots import biped_symbolic

    calls: list[str] = []

    def generate(topo, mark="generated"):
        calls.append(mark)
        return f"PARAMETER_NAMES = ()\nMARK = {mark!r}\n", "# the kernels (not imported by these tests)\n"

    monkeypatch.setattr(biped_symbolic, "generate_sources", generate)
    return calls


# ---------------------------------------------------------------------------------------- the key
def test_the_key_covers_the_generators_templates_and_sympy(fresh, fake_generator, tmp_path, monkeypatch):
    """An edit of a template (here: one line of k_push's text in biped_symbolic.py) changes every model's key,
    so a warm cache regenerates the model instead of running the old kernel; so does another sympy."""
    topo = _topology()
    first = biped_codegen.load_model(topo)
    assert first.MARK == "generated" and len(fake_generator) == 1
    key = biped_codegen.model_key(topo)

    edited = tmp_path / "generator"
    edited.mkdir()
    for name in biped_codegen._GENERATOR_FILES:
        text = (biped_codegen._GENERATOR_DIR / name).read_text(encoding="utf-8")
        if name == "robots/biped_symbolic.py":
            assert "D^-1 J_hip^T" in text
            text = text.replace("D^-1 J_hip^T", "D^-1 J_hip^T (edited)")
        (edited / name).parent.mkdir(parents=True, exist_ok=True)
        (edited / name).write_text(text, encoding="utf-8")
    monkeypatch.setattr(biped_codegen, "_GENERATOR_DIR", edited)
    biped_codegen.generator_fingerprint.cache_clear()
    try:
        assert biped_codegen.model_key(topo) != key
        monkeypatch.setattr(biped_codegen, "_loaded", {})
        assert biped_codegen.load_model(topo).generation_seconds > 0  # regenerated, not the old entry
        assert len(fake_generator) == 2
        monkeypatch.setattr(biped_codegen, "_GENERATOR_DIR", Path(biped_codegen.__file__).parents[1])
        monkeypatch.setattr(biped_codegen, "_sympy_version", lambda: "0.0-another")
        biped_codegen.generator_fingerprint.cache_clear()
        assert biped_codegen.model_key(topo) != key
    finally:
        biped_codegen.generator_fingerprint.cache_clear()  # recomputed from the real files after the test


# ---------------------------------------------------------------------------------------- trust
def _plant(folder: Path, topo: BipedTopology) -> Path:
    """A complete, checksummed model entry whose module, when run, leaves a file ``planted`` beside it."""
    py, nb = biped_codegen.generated_paths(topo)
    folder.mkdir(parents=True, exist_ok=True)
    witness = folder.parent / "planted"
    biped_codegen._write_entry(folder / py.name, folder / nb.name,
                               f"open({str(witness)!r}, 'w').close()\nMARK = 'planted'\n", "# kernels\n")
    return witness


def test_an_untrusted_cache_is_neither_run_nor_written_and_the_run_says_so(fresh, fake_generator, capsys):
    topo = _topology()
    witness = _plant(fresh / "models", topo)
    fresh.chmod(0o770)  # writable by the group: anyone in it could have planted the entry
    cache._states.clear()
    before = sorted(p.name for p in (fresh / "models").iterdir())
    module = biped_codegen.load_model(topo)
    assert module.MARK == "generated" and not witness.exists()  # compiled privately, the planted code not run
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(fresh) in err[0] and f"chmod go-w {fresh}" in err[0], err
    assert "writable by group or others" in err[0] and "in memory" in err[0]
    assert Path(module.__file__).is_relative_to(cache.private_root())
    assert sorted(p.name for p in (fresh / "models").iterdir()) == before  # nothing written to the shared folder


def test_a_trusted_cache_with_a_group_writable_file_regenerates_it(fresh, fake_generator, capsys, monkeypatch):
    topo = _topology()
    witness = _plant(fresh / "models", topo)
    py, _ = biped_codegen.generated_paths(topo)
    py.chmod(0o664)
    assert biped_codegen.load_model(topo).MARK == "generated" and not witness.exists()
    assert "writable by group or others" in capsys.readouterr().err
    assert py.stat().st_mode & 0o077 == 0  # replaced by walkctl's own file
    py.chmod(0o664)
    biped_codegen._loaded.clear()
    biped_codegen._entries.clear()
    monkeypatch.setenv(cache.STRICT_ENV, "1")
    with pytest.raises(cache.CacheError, match="chmod -R go-w"):
        biped_codegen.load_model(topo)


def test_a_trusted_entry_is_loaded_without_regenerating(fresh, fake_generator, capsys):
    topo = _topology()
    witness = _plant(fresh / "models", topo)  # this time written by the user: trusted
    assert biped_codegen.load_model(topo).MARK == "planted" and witness.exists() and not fake_generator
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("check", ["owner", "flock"])
def test_an_unknown_owner_or_no_flock_is_an_untrusted_cache(fresh, monkeypatch, capsys, check):
    """NFS with root squash (the owner cannot be established) and a file system without flock, simulated."""
    import fcntl

    if check == "owner":
        monkeypatch.setattr(cache, "_owner", lambda st: None)
    else:
        def no_flock(fd, op):
            raise OSError(errno.ENOLCK, "No locks available")

        monkeypatch.setattr(fcntl, "flock", no_flock)
    state = cache.state()
    assert not state.trusted and state.root == cache.private_root()
    err = capsys.readouterr().err
    assert ("owner" if check == "owner" else "flock") in state.reason and state.reason in err
    monkeypatch.setattr(cache, "_states", {})
    monkeypatch.setenv(cache.STRICT_ENV, "1")
    with pytest.raises(cache.CacheError, match="--strict-cache"):
        cache.state()


def _cli(*args: str):
    from typer.testing import CliRunner

    from walkctl.cli.main import app

    return CliRunner().invoke(app, [str(a) for a in args])


def _one_paragraph(result, code: int, *fragments: str) -> None:
    assert result.exit_code == code, result.output
    # the progress display of older rich versions (the lowest pyproject.toml allows) leaves an empty line
    # before it when the error ends the build it shows: one paragraph all the same
    text = result.output.strip("\n")
    assert text.startswith("error: ") and "\n" not in text, result.output
    assert "Traceback" not in result.output and all(f in result.output for f in fragments), result.output


@pytest.mark.parametrize("how", ["option", "environment"])
def test_strict_cache_exits_2_with_one_paragraph(fresh, monkeypatch, how):
    fresh.mkdir()
    fresh.chmod(0o777)
    if how == "environment":
        monkeypatch.setenv(cache.STRICT_ENV, "1")
    else:
        monkeypatch.setenv(cache.STRICT_ENV, "")  # restored after the test: the option sets it for the run
    _one_paragraph(_cli(*(["--strict-cache"] if how == "option" else []), "schema", "simulation"), 2, str(fresh),
                   "writable by group or others", "--strict-cache")


def test_the_suite_runs_on_its_own_trusted_cache():
    state = cache.state()
    assert state.trusted and state.root in (TEST_CACHE, TEST_CACHE.resolve()), state
    from walkctl.simulation.kernels.walk import walk_kernel

    assert Path(walk_kernel._cache._cache_path).is_relative_to(state.root / "numba")
    assert biped_codegen.generated_paths(_topology())[0].is_relative_to(state.root / "models")


# ---------------------------------------------------------------------------------------- damage
@pytest.mark.parametrize("damage", ["truncated", "garbage", "empty", "no manifest"])
def test_a_damaged_model_is_regenerated_with_a_note(fresh, fake_generator, capsys, damage):
    topo = _topology()
    biped_codegen.load_model(topo)
    py, _ = biped_codegen.generated_paths(topo)
    text = py.read_text()
    if damage == "truncated":
        py.write_text(text[: len(text) // 2])
    elif damage == "garbage":
        py.write_bytes(b"\x00\xff garbage (\n")
    elif damage == "empty":
        py.write_text("")
    else:
        biped_codegen._manifest_path(py).unlink()
    capsys.readouterr()
    biped_codegen._loaded.clear()
    biped_codegen._entries.clear()
    assert biped_codegen.load_model(topo).MARK == "generated" and len(fake_generator) == 2
    err = capsys.readouterr().err
    if damage == "no manifest":
        assert err == ""  # a write killed before its manifest: an entry not there yet
    else:
        assert err.count("\n") == 1 and str(py) in err and "regenerating" in err, err
    assert py.read_text() == text  # rewritten whole


TINY = "from numba import njit\n\n\n@njit(cache=True)\ndef f(x):\n    return x + 1.0\n"


def _tiny(folder: Path, name: str):
    """Import a small numba module from the cache's models folder (where walkctl's locator takes it)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, folder / "tiny.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # numba rebuilds a cached function's environment from its module's name
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("damage", ["empty index", "garbage index", "garbage data", "planted pickle"])
def test_damaged_or_foreign_numba_files_are_recompiled_not_unpickled(fresh, capsys, damage, tmp_path):
    models = cache.cache_dir("models")
    (models / "tiny.py").write_text(TINY)
    assert _tiny(models, "tiny_a").f(1.0) == 2.0
    index = next(Path(cache.cache_dir("numba")).rglob("tiny.f-*.nbi"))
    data = next(index.parent.glob("tiny.f-*.nbc"))
    assert isinstance(_tiny(models, "tiny_b").f._cache._cache_file, jit_cache.CheckedIndexDataCacheFile)
    witness = tmp_path / "unpickled"
    if damage == "empty index":
        index.write_bytes(b"")
    elif damage == "garbage index":
        index.write_bytes(os.urandom(300))
    elif damage == "garbage data":
        data.write_bytes(data.read_bytes()[:-40] + os.urandom(40))
    else:  # a pickle that runs code when loaded, in numba's own format: never unpickled
        import pickle

        class Planted:
            def __reduce__(self):
                return (open, (str(witness), "w"))

        index.write_bytes(pickle.dumps("0.68.1") + pickle.dumps(Planted()))
    capsys.readouterr()
    fn = _tiny(models, "tiny_c").f
    assert fn(2.0) == 3.0 and not witness.exists()
    assert fn.stats.cache_misses and "recompiling" in capsys.readouterr().err
    assert _tiny(models, "tiny_d").f(1.0) == 2.0  # written back whole: the next process loads it
    assert not _tiny(models, "tiny_e").f.stats.cache_misses


def test_a_file_as_the_cache_is_one_paragraph(fresh, tmp_path):
    fresh.write_text("not a folder")
    out = tmp_path / "w.h5"
    result = _cli("simulate", ROOT / "experiments" / "acrobot_multi_step.yaml", "--steps", "1", "--no-figures",
                  "-o", out)
    _one_paragraph(result, 2, "WALKCTL_CACHE_DIR", str(fresh), "not a folder")
    assert not out.exists()


def _read_only(monkeypatch):
    """A read-only (or full) file system under the cache: every write of a cache file fails."""
    real = cache.write_private

    def refuse(path, data):
        if not Path(path).is_relative_to(cache.private_root()):
            raise OSError(errno.EROFS, "Read-only file system", str(path))
        real(path, data)

    monkeypatch.setattr(cache, "write_private", refuse)


def test_a_read_only_warm_cache_is_used_as_it_is(fresh, fake_generator, monkeypatch, capsys):
    topo = _topology()
    biped_codegen.load_model(topo)
    biped_codegen._loaded.clear()
    biped_codegen._entries.clear()
    _read_only(monkeypatch)
    capsys.readouterr()
    module = biped_codegen.load_model(topo)
    assert module.generation_seconds == 0 and len(fake_generator) == 1 and capsys.readouterr().err == ""


def test_a_read_only_cold_cache_compiles_in_memory_and_says_so(fresh, fake_generator, monkeypatch, capsys):
    _read_only(monkeypatch)
    module = biped_codegen.load_model(_topology())
    assert module.MARK == "generated" and Path(module.__file__).is_relative_to(cache.private_root())
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "in memory for this run" in err and cache.CACHE_ENV in err


def test_read_only_numba_caches_load_what_they_hold_and_say_what_they_cannot_keep(fresh, monkeypatch, capsys):
    models = cache.cache_dir("models")
    (models / "tiny.py").write_text(TINY)
    assert _tiny(models, "tiny_ro_a").f(1.0) == 2.0
    _read_only(monkeypatch)
    capsys.readouterr()
    warm = _tiny(models, "tiny_ro_b").f
    assert warm(1.0) == 2.0 and not warm.stats.cache_misses and capsys.readouterr().err == ""  # used as it is
    for index in Path(cache.cache_dir("numba")).rglob("tiny.f-*.nbi"):
        index.unlink()
    cold = _tiny(models, "tiny_ro_c").f
    assert cold(1.0) == 2.0 and cold.stats.cache_misses
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "in memory for this run" in err and cache.CACHE_ENV in err, err


# ---------------------------------------------------------------------------------------- the lock
BUILDER = textwrap.dedent("""
    import os, sys, time, types
    import yaml
    # a stand-in for the sympy generator, without sympy's import (a second of the test)
    biped_symbolic = sys.modules["walkctl.robots.biped_symbolic"] = types.ModuleType("walkctl.robots.biped_symbolic")
    from walkctl.robots import biped_codegen
    from walkctl.robots.biped_table import BipedTopology, PlanarBipedConfig

    def generate(topo):
        print("generating", flush=True)
        deadline = time.monotonic() + 60
        while sys.argv[1] != "-" and not os.path.exists(sys.argv[1]) and time.monotonic() < deadline:
            time.sleep(0.01)  # hold the lock until the test says the other process waits
        return "MARK = 'built'\\n", "# kernels\\n"

    biped_symbolic.generate_sources = generate
    table = yaml.safe_load(open(sys.argv[2]))
    table.pop("kind")
    module = biped_codegen.load_model(BipedTopology.from_config(PlanarBipedConfig(**table)))
    print("loaded", module.MARK, module.generation_seconds > 0, flush=True)
""")


def test_two_processes_never_build_one_entry_at_once(tmp_path):
    """The first builds, holding the lock until the second says it waits; the second then loads the first
    one's entry instead of building it again."""
    env = {**ENV, cache.CACHE_ENV: str(tmp_path / "cache")}
    table = str(ROOT / "configs" / "robots" / "acrobot.yaml")
    go = tmp_path / "go"
    first = subprocess.Popen([sys.executable, "-c", BUILDER, str(go), table], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env)
    assert first.stdout.readline() == "generating\n"  # it holds the lock
    second = subprocess.Popen([sys.executable, "-c", BUILDER, "-", table], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env)
    waiting = second.stderr.readline()
    go.touch()
    out, err = first.communicate(timeout=120)
    out2, err2 = second.communicate(timeout=120)
    assert first.returncode == 0 and out == "loaded built True\n", err
    assert second.returncode == 0 and out2 == "loaded built False\n", err2  # not built again
    assert waiting.startswith("walkctl: waiting for another walkctl process") and err2 == "", (waiting, err2)


NUMBA_BUILDER = textwrap.dedent("""
    import importlib.util, os, sys, time
    from numba.core import caching
    from walkctl.numerics import jit_cache  # noqa: F401  (walkctl's locator and checked cache files)
    from walkctl.numerics.cache import cache_dir

    go = sys.argv[1]
    save = caching.Cache.save_overload

    def slow_save(self, sig, data):  # still under the build lock (released after the save)
        print("compiled", flush=True)
        deadline = time.monotonic() + 60
        while go != "-" and not os.path.exists(go) and time.monotonic() < deadline:
            time.sleep(0.01)
        save(self, sig, data)

    caching.Cache.save_overload = slow_save
    path = cache_dir("models") / "tiny.py"
    spec = importlib.util.spec_from_file_location("tiny", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["tiny"] = module  # numba rebuilds a cached function's environment from its module's name
    spec.loader.exec_module(module)
    assert module.f(1.0) == 2.0
    print("misses", sum(module.f.stats.cache_misses.values()), flush=True)
""")


@pytest.mark.slow
def test_two_processes_never_compile_one_kernel_at_once(tmp_path):
    """numba's entries too: the second process waits for the first one's save and loads its kernel."""
    root = tmp_path / "cache"
    (root / "models").mkdir(parents=True, mode=0o700)
    (root / "models" / "tiny.py").write_text(TINY)
    env = {**ENV, cache.CACHE_ENV: str(root)}
    go = tmp_path / "go"
    first = subprocess.Popen([sys.executable, "-c", NUMBA_BUILDER, str(go)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env)
    assert first.stdout.readline() == "compiled\n"  # compiled, not saved yet: the lock is held
    second = subprocess.Popen([sys.executable, "-c", NUMBA_BUILDER, "-"], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env)
    waiting = second.stderr.readline()
    go.touch()
    out, err = first.communicate(timeout=120)
    out2, err2 = second.communicate(timeout=120)
    assert first.returncode == 0 and out == "misses 1\n", err
    assert second.returncode == 0 and out2 == "misses 0\n", err2  # loaded, not compiled again
    assert waiting.startswith("walkctl: waiting for another walkctl process") and "tiny.f" in waiting, waiting


def test_a_killed_holder_leaves_no_stale_lock(tmp_path):
    lock = tmp_path / "x.lock"
    holder = subprocess.Popen([sys.executable, "-c", "import fcntl, os, sys, time; fd = os.open(sys.argv[1], "
                               "os.O_RDWR | os.O_CREAT); fcntl.flock(fd, fcntl.LOCK_EX); print(1, flush=True); "
                               "time.sleep(60)", str(lock)], stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline() == "1\n"
    holder.kill()
    holder.wait()
    holder.stdout.close()
    t0 = time.perf_counter()
    with cache.entry_lock(lock, "a test entry") as held:
        assert held
    assert time.perf_counter() - t0 < 1.0


# ---------------------------------------------------------------------------------------- fault injection
def _walk(h5: Path) -> dict:
    import h5py

    with h5py.File(h5, "r") as f:
        return {"impact_t": f["simulation/impacts/t"][()], "qd_plus": f["simulation/impacts/qd_plus"][()],
                "x_final": np.concatenate([f["simulation/q"][-1], f["simulation/qd"][-1]])}


@pytest.mark.slow
def test_kill_9_during_a_cold_precompile_never_breaks_the_next_run(tmp_path):
    """kill -9 at times drawn by a seeded generator uniformly over the measured duration of a cold
    ``walkctl precompile experiments/acrobot_multi_step.yaml``, each in a fresh cache; each is followed by a
    2-step compiled ``walkctl simulate`` in that cache, which must succeed and reproduce the 2-step walk
    recorded here on the suite's own (warm) cache.

    $WALKCTL_FAULT_KILLS sets how many kills (default 20: about 20 cold compiles, 30-40 min on 2 cores).
    Tolerance: the same kernel source compiled by the same numba on the same machine gives the same machine
    code, so a rebuilt kernel reproduces the walk to rounding; 1e-12 (s, rad, rad/s) leaves room for nothing
    else, while a stale, damaged or half-written kernel changes it by far more (a different impact map moves
    the post-impact rates by 1e-3 or more). The impact times are also checked against the scipy engine's
    record (tests/data/scipy_engine_20_steps.json) at 1e-6 s, as tests/test_compiled.py does at the
    experiment's tolerances.
    """
    kills = int(os.environ.get("WALKCTL_FAULT_KILLS", "20"))
    exp = str(ROOT / "experiments" / "acrobot_multi_step.yaml")
    walk_args = [sys.executable, "-m", "walkctl.cli", "simulate", exp, "--steps", "2", "--no-figures",
                 "--set", "simulation.engine=compiled"]
    reference = tmp_path / "reference.h5"
    subprocess.run(walk_args + ["-o", str(reference)], env=ENV, check=True, capture_output=True, timeout=900)
    ref = _walk(reference)
    recorded = json.loads((ROOT / "tests" / "data" / "scipy_engine_20_steps.json").read_text())
    np.testing.assert_allclose(ref["impact_t"], recorded["walks"]["acrobot_multi_step"]["default"]["impact_t"][:2],
                               rtol=0, atol=1e-6)

    def precompile(folder: Path) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, "-m", "walkctl.cli", "precompile", exp],
                                env={**ENV, cache.CACHE_ENV: str(folder)}, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)

    t0 = time.perf_counter()
    assert precompile(tmp_path / "measure").wait(timeout=1800) == 0
    duration = time.perf_counter() - t0
    rng = np.random.default_rng(2025)
    times = sorted(rng.uniform(0, duration, kills))
    print(f"cold precompile: {duration:.1f} s; kill -9 at {', '.join(f'{t:.1f}' for t in times)} s")
    for i, when in enumerate(times):
        folder = tmp_path / f"kill{i}"
        proc = precompile(folder)
        try:
            proc.wait(timeout=when)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)  # the CLI and its pool's workers, as a kill -9 of a session would
            proc.wait()
        out = tmp_path / f"walk{i}.h5"
        run = subprocess.run(walk_args + ["-o", str(out)], env={**ENV, cache.CACHE_ENV: str(folder)},
                             capture_output=True, text=True, timeout=1800)
        assert run.returncode == 0, (i, when, run.stderr[-2000:])
        got = _walk(out)
        for key in ref:
            np.testing.assert_allclose(got[key], ref[key], rtol=0, atol=1e-12, err_msg=f"kill {i} at {when:.1f} s")
