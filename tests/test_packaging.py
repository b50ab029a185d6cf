"""walkctl installed anywhere: the wheel carries configs/ and experiments/, a lone experiment finds the shipped
blocks, ``walkctl init`` copies the examples and never overwrites silently."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from walkctl.cli import exit_codes
from walkctl.cli.main import app
from walkctl.io.experiment import config_dirs, load_experiment, shipped_dir

from .conftest import ROOT

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
DATA = {"walkctl._data.configs": "configs", "walkctl._data.experiments": "experiments"}
runner = CliRunner()


def _yaml_files(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*.yaml")}


def test_the_package_list_covers_walkctl_and_maps_the_data_folders():
    """pyproject.toml lists the packages (setuptools cannot discover the mapped data folders): every package of
    walkctl/ must be listed, or the wheel would lack it."""
    setuptools = PYPROJECT["tool"]["setuptools"]
    found = {".".join(p.relative_to(ROOT).parts[:-1]) for p in (ROOT / "walkctl").rglob("__init__.py")}
    listed = set(setuptools["packages"])
    assert listed - set(DATA) == found, f"add to [tool.setuptools] packages: {sorted(found - listed)}; remove: " \
                                        f"{sorted(listed - set(DATA) - found)}"
    assert set(DATA) <= listed and setuptools["package-dir"] == DATA
    assert all(setuptools["package-data"][pkg] == ["**/*.yaml"] for pkg in DATA)
    assert PYPROJECT["project"]["license"] == "BSD-3-Clause" and (ROOT / "LICENSE").is_file()
    assert {"xarray>=2023.1", "pandas>=2.0"} <= set(PYPROJECT["project"]["optional-dependencies"]["api"])


def _sources(tmp_path: Path) -> Path:
    """The files a wheel is built from, copied (setuptools writes build/ and *.egg-info beside them)."""
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy2(ROOT / name, src / name)
    for name in ("walkctl", "configs", "experiments"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return src


@pytest.mark.slow
def test_the_wheel_carries_configs_and_experiments(tmp_path):
    src = _sources(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(tmp_path / "dist"),
                           str(src)], capture_output=True, text=True, timeout=600)
    if proc.returncode != 0 and ("No matching distribution" in proc.stderr or "Could not find a version" in proc.stderr):
        pytest.skip(f"no setuptools for the isolated build (no package index reachable): {proc.stderr[-300:]}")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (wheel,) = (tmp_path / "dist").glob("walkctl-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for folder in ("configs", "experiments"):
        shipped = {n.removeprefix(f"walkctl/_data/{folder}/") for n in names
                   if n.startswith(f"walkctl/_data/{folder}/")}
        assert shipped == _yaml_files(src / folder), folder
    assert "walkctl/_data/configs/robots/acrobot.yaml" in names
    assert "walkctl/cli/commands_users.py" in names and "walkctl/api/__init__.py" in names
    assert not any(n.startswith(("configs/", "experiments/", "tests/")) for n in names)  # nothing at the top level
    metadata = next(n for n in names if n.endswith(".dist-info/METADATA"))
    text = zipfile.ZipFile(wheel).read(metadata).decode()
    assert "License-Expression: BSD-3-Clause" in text
    assert any(n.endswith("licenses/LICENSE") for n in names)


def test_an_experiment_copied_alone_finds_the_shipped_blocks(tmp_path, monkeypatch):
    monkeypatch.delenv("WALKCTL_CONFIG_PATH", raising=False)
    monkeypatch.chdir(tmp_path)
    exp = tmp_path / "acrobot_multi_step.yaml"
    shutil.copy2(ROOT / "experiments" / "acrobot_multi_step.yaml", exp)
    shipped = shipped_dir("configs")
    assert shipped is not None and (shipped / "robots" / "acrobot.yaml").is_file()
    assert config_dirs(exp)[-1] == shipped  # the last fallback
    loaded = load_experiment(exp)
    assert loaded.blocks["robot"] == "acrobot" and loaded.config.robot.kind == "planar_biped"
    # a block of the user's own, in configs/ beside the experiment, comes first
    own = tmp_path / "configs" / "controllers"
    own.mkdir(parents=True)
    (own / "analytical.yaml").write_text("kind: analytical\ntheta: 3.5\n", encoding="utf-8")
    assert config_dirs(exp)[0] == tmp_path / "configs"
    assert load_experiment(exp).config.controller.theta == 3.5


def test_init_copies_the_examples_and_refuses_to_overwrite(tmp_path, monkeypatch):
    monkeypatch.delenv("WALKCTL_CONFIG_PATH", raising=False)
    demo = tmp_path / "demo"
    first = runner.invoke(app, ["init", str(demo)])
    assert first.exit_code == 0, first.output
    assert _yaml_files(demo / "experiments") == _yaml_files(shipped_dir("experiments"))
    assert _yaml_files(demo / "configs") == _yaml_files(shipped_dir("configs"))
    assert "walkctl simulate" in first.output
    edited = demo / "configs" / "controllers" / "analytical.yaml"
    edited.write_text("kind: analytical\ntheta: 4.0\n", encoding="utf-8")
    loaded = load_experiment(demo / "experiments" / "acrobot_multi_step.yaml")  # the copies' own configs
    assert loaded.config.controller.theta == 4.0
    again = runner.invoke(app, ["init", str(demo)])
    assert again.exit_code == exit_codes.CONFIG_ERROR and "Traceback" not in again.output
    assert "exist already" in again.output and "--force" in again.output and "nothing was copied" in again.output
    assert "theta: 4.0" in edited.read_text(encoding="utf-8")
    forced = runner.invoke(app, ["init", str(demo), "--force"])
    assert forced.exit_code == 0, forced.output
    assert edited.read_text(encoding="utf-8") == (shipped_dir("configs") / "controllers" / "analytical.yaml").read_text(
        encoding="utf-8")
    a_file = tmp_path / "file"
    a_file.write_text("x")
    assert runner.invoke(app, ["init", str(a_file)]).exit_code == exit_codes.CONFIG_ERROR



def _lower_bound(requirement: str) -> tuple[str, set[str], str]:
    """(name, extras, lowest version allowed) of a requirement with a ``>=`` bound or a ``==X.*`` pin."""
    from packaging.requirements import Requirement

    req = Requirement(requirement)
    bounds = [s.version.removesuffix(".*") for s in req.specifier if s.operator in (">=", "==")]
    assert len(bounds) == 1, f"{requirement}: no single lower bound for .ci/constraints-lowest.txt to pin"
    return req.name.lower(), set(req.extras), bounds[0]


def test_the_lowest_constraints_pin_every_dependency_at_its_lower_bound():
    """``.ci/constraints-lowest.txt`` (the suite's run at the lowest versions, ``.ci/run``) pins every dependency
    and every package of the test extra at the bound pyproject.toml gives, so that a raised bound is tested."""
    from packaging.version import Version

    lines = (ROOT / ".ci" / "constraints-lowest.txt").read_text(encoding="utf-8").splitlines()
    pins = dict(line.split("==") for line in (ln.split("#")[0].strip() for ln in lines) if line)
    wanted = {}
    for requirement in PYPROJECT["project"]["dependencies"] + PYPROJECT["project"]["optional-dependencies"]["test"]:
        name, extras, bound = _lower_bound(requirement)
        wanted[name] = bound
        wanted.update({extra: bound for extra in extras})  # dask[distributed]: distributed at dask's version
    assert set(pins) == set(wanted), f"pin {sorted(set(wanted) - set(pins))}; remove {sorted(set(pins) - set(wanted))}"
    assert {k: v for k, v in pins.items() if Version(v) != Version(wanted[k])} == {}, wanted
