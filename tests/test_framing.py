"""The whole robot in every frame: the GIF's view and the page's player hold every segment of every shipped robot
(and of ``configs/robots/three_link_torso.yaml``, whose torso stands above the hip) at every instant, with a
scale bar; the player is checked in headless Chromium (the stick figure's bounding box, in canvas pixels, lies
inside the canvas at every frame). Screenshots of the players go to ``$WALKCTL_SCREENSHOTS`` when it is set.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text

from walkctl.experiment import run_simulation
from walkctl.io.experiment import load_experiment
from walkctl.io.results import read_walk
from walkctl.report import animation as A
from walkctl.report import report_any
from walkctl.report.run_page import CANVAS, player_data

from .test_run_page import _browser, _wait

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "experiments"

#: the 3-link with a torso on a pseudo-passive gait whose torso is held 0.1 rad forward of the vertical, with
#: the 5-link's analytical gains (its own designed gains fail (5.19)): it diverges in its first step, the torso
#: swinging far from upright, which is what the framing must hold
THREE_LINK = {
    "name": "three_link_torso_walk", "robot": "three_link_torso",
    "trajectory": {"kind": "pseudo_passive", "step_length": 0.5, "step_time": 0.7,
                   "constraints": {"torso": {"absolute": 0.1, "bend": 0.0}}, "constraint_poles": [-20.0, -20.0]},
    "controller": {"kind": "analytical", "theta": 20, "gains": [-305.2, -6.0, -11.0, -6.0]},
    "observer": "none", "saturation": "none",
    "simulation": {"steps": 3, "max_step_time": 1.5, "initial_error": {"velocity": 0.05, "position": 0.0}},
}

#: every shipped robot, by one experiment that walks it (two steps), and the 3-link of the README's example
WALKS = {
    "acrobot": EXPERIMENTS / "acrobot_multi_step.yaml",
    "compass_gait": EXPERIMENTS / "compass_gait_passive.yaml",
    "four_link": EXPERIMENTS / "four_link_pseudo_passive.yaml",
    "five_link": EXPERIMENTS / "five_link_pseudo_passive.yaml",
    "three_link_torso": THREE_LINK,
}


@pytest.fixture(scope="module")
def walks(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("framing")
    out = {}
    for robot, experiment in WALKS.items():
        loaded = load_experiment(experiment)
        out[robot] = run_simulation(loaded, output=d / f"{robot}.h5", steps=2).path
    return out


def test_every_robot_table_ships_a_walk() -> None:
    assert {p.stem for p in (ROOT / "configs" / "robots").glob("*.yaml")} == set(WALKS)


@pytest.mark.slow
@pytest.mark.parametrize("robot", list(WALKS))
def test_the_gif_view_holds_the_whole_robot_at_every_sample(walks: dict[str, Path], robot: str) -> None:
    data = read_walk(walks[robot])
    frames = A.WalkFrames(data)
    scene = frames.scene
    for k in range(0, scene.t.size, max(1, scene.t.size // 400)):
        x0, x1, y0, y1 = A._view(scene, k, frames.fixed, frames.aspect, frames.follow)
        p = scene.world[k][np.isfinite(scene.world[k]).all(axis=1)]
        assert (p[:, 0] > x0).all() and (p[:, 0] < x1).all() and (p[:, 1] > y0).all() and (p[:, 1] < y1).all(), \
            (robot, k, (x0, x1, y0, y1), p)
    # the follow window (a long walk's) holds it too, with the margin
    frames.fixed = None
    for k in range(0, scene.t.size, max(1, scene.t.size // 400)):
        x0, x1, y0, y1 = A._view(scene, k, None, frames.aspect, frames.follow)
        p = scene.world[k][np.isfinite(scene.world[k]).all(axis=1)]
        assert (p[:, 0] > x0).all() and (p[:, 0] < x1).all() and (p[:, 1] > y0).all() and (p[:, 1] < y1).all()
    frames.show(0)
    FigureCanvasAgg(frames.fig).draw()
    # a frame of at least 960 x 540 pixels, every text at least 14 px high
    w, h = frames.fig.get_size_inches() * frames.fig.dpi
    assert w >= 960 and h >= 540
    texts = [t for t in frames.fig.findobj(Text) if t.get_text()]
    texts += [t for t in frames.ax.get_xticklabels() + frames.ax.get_yticklabels() if t.get_text()]
    assert len(texts) > 10 and min(t.get_fontsize() * frames.fig.dpi / 72 for t in texts) >= 14
    assert frames.bar_label.get_text().endswith(" m")
    length = float(frames.bar_label.get_text().split()[0])
    (bx0, bx1), _ = frames.bar.get_data()
    assert bx1 - bx0 == pytest.approx(length)


def test_scale_bar_lengths_are_round() -> None:
    assert A.scale_bar_length(2.8) == 0.2
    assert A.scale_bar_length(6.0) == 1.0
    assert A.scale_bar_length(13.0) == 2.0
    assert A.scale_bar_length(0.31) == 0.05


@pytest.mark.slow
def test_the_three_link_torso_is_above_the_old_window(walks: dict[str, Path]) -> None:
    """The torso's top lies above the window walkctl used before (2.8 legs wide, ground 22 % up): the case the
    follow window fixes."""
    data = read_walk(walks["three_link_torso"])
    scene = A.walk_scene(data)
    aspect = CANVAS[0] / CANVAS[1]
    old_top = 2.8 * scene.leg / aspect * (1 - 0.22)
    assert np.nanmax(scene.world[..., 1]) > old_top
    width, height, below = player_data(data)["follow"]
    assert height - below > np.nanmax(scene.world[..., 1] + np.tan(scene.slope) * scene.world[..., 0])


@pytest.mark.slow
@pytest.mark.parametrize("robot", list(WALKS))
def test_the_player_draws_the_whole_robot_inside_its_canvas(walks: dict[str, Path], robot: str, browser) -> None:
    page = [p for p in report_any(walks[robot], formats=("png",)) if p.suffix == ".html"][0]
    browser.get(page.as_uri())
    canvas = _wait(lambda: browser.find_element("id", "walk-canvas"))
    if browser.find_element("id", "walk-play").text == "pause":
        browser.find_element("id", "walk-play").click()
    last = int(browser.find_element("id", "walk-frame").get_attribute("max"))
    boxes = browser.execute_script(
        "const s = document.getElementById('walk-frame'), c = document.getElementById('walk-canvas'), out = [];"
        "for (let k = 0; k <= Number(s.max); k++) { s.value = String(k); s.dispatchEvent(new Event('input'));"
        " out.push(c.dataset.bbox.split(',').map(Number)); } return out;")
    assert len(boxes) == last + 1
    w, h = int(canvas.get_attribute("width")), int(canvas.get_attribute("height"))
    for k, (x0, y0, x1, y1) in enumerate(boxes):
        assert 0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h, (robot, k, (x0, y0, x1, y1))
    shots = os.environ.get("WALKCTL_SCREENSHOTS")
    if shots:
        browser.execute_script("const s = document.getElementById('walk-frame'); s.value = String(Math.floor("
                               "Number(s.max) / 2)); s.dispatchEvent(new Event('input'));")
        Path(shots).mkdir(parents=True, exist_ok=True)
        canvas.screenshot(str(Path(shots) / f"player_{robot}.png"))
    errors = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert not errors, errors


@pytest.fixture(scope="module")
def browser():
    driver = _browser()
    yield driver
    driver.quit()
