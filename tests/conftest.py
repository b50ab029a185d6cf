from __future__ import annotations

import functools
import os
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the suite's own cache of generated models and compiled kernels, kept between runs and separate from the
#: user's $WALKCTL_CACHE_DIR (a test never runs a kernel the user's cache holds, and a run of the suite never
#: fills the user's cache); set before walkctl is imported, which reads it when it registers numba's cache
#: locator.  $WALKCTL_TEST_CACHE_DIR moves it.  Subprocesses of the tests (the CLI) inherit it.
TEST_CACHE = Path(os.environ.get("WALKCTL_TEST_CACHE_DIR") or ROOT / ".walkctl-test-cache")
# walkctl loads cached code only from a folder no one else can write (walkctl.numerics.cache): one made under a
# umask of 002 would make every run of the suite compile everything in memory, so the suite's own folder is
# made private to the user
TEST_CACHE.mkdir(parents=True, exist_ok=True, mode=0o700)
if TEST_CACHE.stat().st_uid == getattr(os, "geteuid", lambda: -1)():
    TEST_CACHE.chmod(TEST_CACHE.stat().st_mode & 0o755)
os.environ["WALKCTL_CACHE_DIR"] = str(TEST_CACHE)
os.environ.pop("WALKCTL_STRICT_CACHE", None)
os.environ.pop("NUMBA_CACHE_DIR", None)

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import yaml  # noqa: E402

import walkctl  # noqa: E402
from walkctl.robots.biped_table import PlanarBipedConfig  # noqa: E402
from walkctl.robots.planar_biped import PlanarBiped  # noqa: E402

DEFAULT_EXPERIMENT = ROOT / "experiments" / "acrobot_pseudo_passive.yaml"
ROBOT_BLOCKS = sorted(p.stem for p in (ROOT / "configs" / "robots").glob("*.yaml"))


def robot_table(name: str, **changes) -> dict:
    """The robot block ``configs/robots/<name>.yaml`` as a dict, with top-level fields changed."""
    data = yaml.safe_load((ROOT / "configs" / "robots" / f"{name}.yaml").read_text(encoding="utf-8"))
    data.update(changes)
    return data


def load_robot(name: str, **changes) -> PlanarBiped:
    data = robot_table(name, **changes)
    data.pop("kind")
    return PlanarBiped(PlanarBipedConfig(**data))


@pytest.fixture(scope="session")
def robot() -> PlanarBiped:
    """The default Acrobot table."""
    return load_robot("acrobot")


@pytest.fixture(scope="session")
def compass() -> PlanarBiped:
    return load_robot("compass_gait")


@pytest.fixture(scope="session")
def four_link() -> PlanarBiped:
    return load_robot("four_link")


@pytest.fixture(scope="session")
def five_link() -> PlanarBiped:
    return load_robot("five_link")


@pytest.fixture(scope="session")
def reference(robot):
    """The default pseudo-passive reference step of the Acrobot (D = 0.25 m, T = 0.7 s)."""
    return walkctl.make("trajectory", "pseudo_passive", robot=robot, step_length=0.25, step_time=0.7)


@pytest.fixture(scope="session")
def model(reference):
    """The generalized Acrobot of the default Acrobot (the robot itself, no constraints)."""
    return reference.robot


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture(autouse=True)
def _no_deprecation_noise():
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        yield


def make_controller(reference, kind: str = "analytical", **params):
    """A controller designed on the reference's generalized Acrobot, through the registry."""
    return walkctl.make("controller", kind, robot=reference.robot, reference=reference, biped=reference.robot.robot,
                        **params)


@functools.lru_cache(maxsize=None)
def built_experiment(name: str, *overrides: str):
    """(loaded, built) of ``experiments/<name>.yaml``, built once per test process (tuning and gain designs take
    0.3-1 s; several test files walk every experiment)."""
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml", list(overrides))
    return loaded, build(loaded)


def pytest_configure(config):
    """Before the xdist workers start: compile the engine and the experiments' kernels once, in parallel
    (:func:`walkctl.experiment.precompile.precompile`), instead of in every worker (about 25 s each when the
    caches are empty, 2 s when they are warm)."""
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return
    from walkctl.experiment.precompile import precompile

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        precompile(sorted((ROOT / "experiments").glob("*.yaml")), jobs=2)


def pytest_collection_modifyitems(config, items):
    """Mark slow the parametrized cases a test module lists in its ``SLOW_CASES`` (whole tests carry
    ``@pytest.mark.slow`` themselves)."""
    for item in items:
        if item.name in getattr(item.module, "SLOW_CASES", ()):
            item.add_marker(pytest.mark.slow)


def run_cli(*args: object) -> tuple[int, str]:
    """(exit code, standard output and error) of ``walkctl ARGS`` run in-process; never a traceback."""
    from typer.testing import CliRunner

    from walkctl.cli.main import app

    res = CliRunner().invoke(app, [str(a) for a in args])
    out = res.stdout + (res.stderr if res.stderr_bytes is not None else "")
    assert "Traceback" not in out, out
    return res.exit_code, out
