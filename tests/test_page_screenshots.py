"""Every page kind at a 1280 px viewport in headless Chromium: a walk, a comparison, a Poincaré result, a sweep
and a robot (``walkctl show-robot``); none is wider than the viewport, every image loads, no script error. A
screenshot of each goes to ``$WALKCTL_SCREENSHOTS`` (default: a temporary folder). The reproduction page has its
own test (``tests/test_reproduce.py``)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

import walkctl
from walkctl.experiment import run_poincare
from walkctl.io.experiment import load_experiment
from walkctl.report import report_any, report_comparison

from .test_run_page import _browser, _wait

ROOT = Path(__file__).resolve().parents[1]
MULTI = ROOT / "experiments" / "acrobot_multi_step.yaml"
FALLS = ROOT / "experiments" / "chapter5_analytical.yaml"


@pytest.fixture(scope="module")
def pages(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("pages")
    walk = walkctl.simulate(MULTI, steps=3, output=d / "walk.h5")
    fall = walkctl.simulate(FALLS, output=d / "fall.h5")
    out = {"walk": report_any(walk.path, formats=("png",))[-1]}
    out["comparison"] = report_comparison([walk.path, fall.path], d / "comparison", ("png",))[-1]
    poincare = run_poincare(load_experiment(ROOT / "experiments" / "compass_gait_passive.yaml"), steps=5,
                            output=d / "poincare.h5")
    out["poincare"] = report_any(poincare.path, formats=("png",))[-1]
    sweep = walkctl.sweep(ROOT / "experiments" / "sweeps" / "torque_limit_vs_error.yaml", limit=2, workers=1,
                          output=d / "sweep.h5", fresh=True)
    out["sweep"] = report_any(sweep.path, formats=("png",))[-1]
    walkctl.show_robot("three_link_torso", output=d / "robot.html")
    out["show_robot"] = d / "robot.html"
    return out


@pytest.fixture(scope="module")
def browser():
    driver = _browser()
    driver.set_window_size(1280, 1600)
    yield driver
    driver.quit()


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["walk", "comparison", "poincare", "sweep", "show_robot"])
def test_every_page_kind_fits_1280_px(pages: dict[str, Path], kind: str, browser) -> None:
    browser.get(pages[kind].as_uri())
    images = _wait(lambda: browser.execute_script(
        "const i = [...document.images]; return i.every(x => x.complete) && i.map(x => x.naturalWidth);"))
    assert images and min(images) > 100, kind
    width = browser.execute_script("return [document.documentElement.scrollWidth, window.innerWidth];")
    assert width[0] <= width[1] <= 1280, (kind, width)
    assert not [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    folder = Path(os.environ.get("WALKCTL_SCREENSHOTS") or tempfile.mkdtemp(prefix="walkctl-pages-"))
    folder.mkdir(parents=True, exist_ok=True)
    browser.save_screenshot(str(folder / f"page_{kind}.png"))
