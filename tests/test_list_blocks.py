"""``walkctl list``: the config blocks an experiment names (shipped and the user's), with one-line descriptions,
then the plugin kinds, deprecated ones last; fast (no plugin is imported)."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from walkctl import registry
from walkctl.io.blocks import list_blocks

from .conftest import run_cli

ROOT = Path(__file__).resolve().parents[1]


def test_every_shipped_block_is_listed_with_a_description() -> None:
    blocks = list_blocks()
    shipped = {(b.section, b.name) for b in blocks if b.shipped}
    on_disk = {(section, p.stem) for section, folder in (("robot", "robots"), ("trajectory", "trajectories"),
                                                         ("controller", "controllers"), ("observer", "observers"),
                                                         ("saturation", "saturation"), ("trajectory.gait", "gaits"))
               for p in (ROOT / "configs" / folder).glob("*.yaml")}
    assert shipped == on_disk
    by = {(b.section, b.name): b for b in blocks}
    assert by[("robot", "three_link_torso")].description.startswith("three-link biped with a torso")
    assert by[("robot", "five_link")].description.startswith("RABBIT five-link biped with a torso (Westervelt et al")
    assert by[("trajectory.gait", "rabbit_075")].kind == "gait"  # an HZD gait, named by trajectory.gait
    # a block without words of its own gets its plugin's
    assert by[("controller", "passive")].description == "passive: Requests zero torque at every actuator"
    assert all(b.description and "\n" not in b.description for b in blocks)


def test_a_users_block_comes_first_and_a_deprecated_one_last(tmp_path: Path, monkeypatch) -> None:
    robots = tmp_path / "configs" / "robots"
    robots.mkdir(parents=True)
    (robots / "my_biped.yaml").write_text("# My biped, measured on the bench. More text.\nkind: planar_biped\n")
    (robots / "acrobot.yaml").write_text("kind: planar_biped\ndescription: my own acrobot\n")
    (robots / "aaa_old.yaml").write_text("# Deprecated: use my_biped.\nkind: planar_biped\n")
    (robots / "broken.yaml").write_text("kind: [\n")
    monkeypatch.chdir(tmp_path)
    robots_listed = [b for b in list_blocks(section="robot")]
    names = [b.name for b in robots_listed]
    assert names[-1] == "aaa_old" and robots_listed[-1].deprecated
    mine = {b.name: b for b in robots_listed}
    assert mine["my_biped"].description == "My biped, measured on the bench" and not mine["my_biped"].shipped
    assert mine["acrobot"].description == "my own acrobot" and not mine["acrobot"].shipped  # it shadows the shipped
    assert mine["broken"].description.startswith("unreadable")
    code, text = run_cli("list", "robot")
    assert code == 0 and "my_biped" in text and "aaa_old (deprecated)" in text and "Plugin kinds" in text
    assert text.index("Config blocks") < text.index("Plugin kinds")


def test_plugins_are_summarized_without_importing_them() -> None:
    specs = registry.list_plugins()
    summaries = {s.id: s.summary() for s in specs}
    assert summaries["controller/passive"] == "Requests zero torque at every actuator"
    assert summaries["robot/acrobot"].startswith("deprecated: use the table configs/robots/acrobot.yaml")
    code = ("import sys, walkctl.registry as r; [s.summary() for s in r.list_plugins()]; "
            "print('walkctl.controllers.lmi' in sys.modules, 'numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "False"]


def test_list_orders_deprecated_plugins_last_and_is_quick() -> None:
    start = time.perf_counter()
    code, text = run_cli("list")
    assert code == 0 and time.perf_counter() - start < 2.0
    plugins = text[text.index("Plugin kinds"):]
    assert plugins.index("planar_biped") < plugins.index("acrobot (deprecated)")
    assert plugins.index("pseudo_passive ") < plugins.index("four_link_pseudo_passive (deprecated)")
