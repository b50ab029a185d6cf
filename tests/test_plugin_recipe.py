"""The recipe of docs/plugins.md, as a user would follow it: its code blocks built into a package in a temporary
folder, installed, checked with ``walkctl check-plugin`` and walked two steps on both engines."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

import walkctl as api

from .conftest import ROOT

DOC = ROOT / "docs" / "plugins.md"
BLOCK = re.compile(r"<!-- file: (?P<path>[^ ]+) -->\n```[a-z]*\n(?P<code>.*?)```", re.S)


def recipe_files() -> dict[str, str]:
    """The files of the recipe: relative path -> text, from the page's tagged code blocks."""
    return {m["path"]: m["code"] for m in BLOCK.finditer(DOC.read_text(encoding="utf-8"))}


def test_the_recipe_is_the_example_package():
    files = recipe_files()
    assert set(files) == {"walkctl_hip_pd/__init__.py", "pyproject.toml"}
    for path, text in files.items():
        assert (ROOT / "examples" / "walkctl_hip_pd" / path).read_text(encoding="utf-8") == text, path


@pytest.mark.slow
def test_the_recipe_installs_passes_check_plugin_and_walks_on_both_engines(tmp_path):
    package = tmp_path / "package"
    for path, text in recipe_files().items():
        (package / path).parent.mkdir(parents=True, exist_ok=True)
        (package / path).write_text(text, encoding="utf-8")
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--target", str(site), str(package)], check=True, capture_output=True, timeout=300)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), *filter(None, [os.environ.get("PYTHONPATH")])])}

    def walkctl(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "walkctl", *args], cwd=ROOT, env=env, capture_output=True,
                              text=True, timeout=900)

    check = walkctl("check-plugin", "hip_pd", "--states", "200")
    assert check.returncode == 0, check.stdout + check.stderr
    assert "controller/hip_pd: passes" in check.stdout and "200/200 states within 1e-10" in check.stdout
    walks = {}
    for engine in ("scipy", "compiled"):
        out = tmp_path / f"{engine}.h5"
        run = walkctl("simulate", "experiments/acrobot_multi_step.yaml", "--steps", "2", "--no-figures",
                      "--set", "controller={kind: hip_pd, kp: 300, kd: 30}", "--set", f"simulation.engine={engine}",
                      "-o", str(out))
        assert run.returncode in (0, 3, 8), run.stdout + run.stderr  # walked, fell or infeasible: all results
        assert f"engine: {engine}" in run.stdout, run.stdout
        walks[engine] = api.load(out)
    a, b = walks["scipy"], walks["compiled"]
    assert (a.status, a.steps) == (b.status, b.steps)
    # the engines agree to the integration error at the experiment's rtol 1e-9 (docs/compiled-engine.md: impact
    # times within 2.4e-7 s); 1e-5 s leaves room for any CPU's rounding
    assert abs(a.duration - b.duration) < 1e-5, (a.duration, b.duration)
