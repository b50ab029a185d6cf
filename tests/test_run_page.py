"""The HTML page of every run (walkctl.report.run_page): self-contained, every figure embedded, the summary as
tables, the walk played in the page; and the same page opened in a real headless Chromium.

The browser tests need Debian's chromium and chromium-driver and selenium (the test extra); they are skipped
without them, except under ``WALKCTL_BROWSER_TESTS=1`` (set by ``.ci/run``, which installs the browser), where a
missing browser fails.
"""

from __future__ import annotations

import base64
import html
import json
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from walkctl.experiment import run_simulation
from walkctl.io.experiment import load_experiment
from walkctl.io.results import read_walk
from walkctl.report import report_any
from walkctl.report.animation import frame_plan
from walkctl.report.run_page import PLAYER_FPS, PLAYER_FRAMES, player_data

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "experiments" / "chapter5_analytical.yaml"  # saturated; falls in step 3 (singular)


@pytest.fixture(scope="module")
def falling_walk(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("page")
    run = run_simulation(load_experiment(EXPERIMENT), output=d / "fall.h5")
    assert run.result.status == "singular"
    return run.path


@pytest.fixture(scope="module")
def page(falling_walk: Path) -> tuple[Path, list[Path]]:
    written = report_any(falling_walk, formats=("png",))
    return written[-1], written


def _data_uris(text: str) -> list[bytes]:
    return [base64.b64decode(m) for m in re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', text)]


@pytest.mark.slow
def test_page_embeds_every_figure_and_fetches_nothing(page: tuple[Path, list[Path]]) -> None:
    path, written = page
    assert path.name == "fall.html" and path.is_file()
    text = path.read_text(encoding="utf-8")
    pngs = [p for p in written if p.suffix == ".png"]
    assert len(pngs) >= 7
    # the robot's figure (walkctl.report.robot_sheet, drawn for the page), then every figure, in drawing order,
    # byte for byte
    uris = _data_uris(text)
    assert uris[1:] == [p.read_bytes() for p in pngs] and uris[0].startswith(b"\x89PNG")
    assert "<h2>The robot</h2>" in text and "not stated" in text and "39 N m" in text
    # nothing outside the file: no http(s) or file URL, no src/href but data URIs and in-page anchors
    assert not re.search(r"(https?|file):", text.replace("data:image/png", ""))
    assert all(ref.startswith(("data:", "#")) for ref in re.findall(r'(?:src|href)="([^"]*)"', text))


def test_page_states_the_verdict_and_summary_as_tables(page: tuple[Path, list[Path]], falling_walk: Path) -> None:
    text = page[0].read_text(encoding="utf-8")
    data = read_walk(falling_walk)
    assert "<title>chapter5_analytical: singular</title>" in text
    assert html.escape(str(data.attrs["message"])) in text
    # one step count everywhere: the impacts are the completed steps, the fall is in the next one
    assert ("expected: falls in step 3 after 2 completed steps (singular); fell in step 3 after 2 completed steps "
            "(singular): as expected") in text
    assert str(data.attrs["message"]).startswith("fell in step 3 after 2 completed steps: ")
    cells = re.findall(r"<td[^>]*>(.*?)</td>", text)
    assert "steps completed" in cells
    assert cells[cells.index("steps completed") + 1] == "2 (fell in step 3 after 2 completed steps)"
    assert "(5.20) margin" in cells and "saturation" in cells
    assert "The resolved configuration" in text and html.escape("name: chapter5_analytical") in text
    # the step-by-step table: one row per step, the last one unfinished (the fall), durations as stored
    steps = re.search(r"<summary>(\d+) completed steps and step (\d+), in which the walk fell: impact time", text)
    assert steps and (int(steps.group(1)), int(steps.group(2))) == (2, 3)
    durations = data.analysis["step_durations"]
    for k, d in enumerate(durations):
        assert f"<tr><td>{k + 1}</td><td>{data.impacts['t'][k]:.4g}</td><td>{d:.4g}</td>" in text


def test_player_data_is_the_walk(falling_walk: Path, page: tuple[Path, list[Path]]) -> None:
    data = read_walk(falling_walk)
    d = player_data(data)
    n_points = len(d["names"])
    pts = np.array(d["points"]).reshape(len(d["t"]), n_points, 2)
    assert 1 < len(d["t"]) <= PLAYER_FRAMES and d["t"][-1] == pytest.approx(data.t[-1], abs=1e-6)
    assert np.all(np.diff(d["t"]) > 0) and d["steps"] == int(data.step.max()) + 1
    assert d["fell"] == "fell in step 3 after 2 completed steps"
    # world coordinates: each frame's stored points shifted by its step's stance-foot position
    feet = np.array(d["stance_feet"])
    k = frame_plan(data.t, PLAYER_FPS, None, PLAYER_FRAMES).indices
    step = data.step[k]
    np.testing.assert_allclose(pts, data.points[k] + feet[step][:, None, :], atol=1e-4)
    # the JSON in the page is the same and cannot end its script element early
    text = page[0].read_text(encoding="utf-8")
    raw = re.search(r'<script type="application/json" id="walk-data">(.*?)</script>', text, re.S)
    assert raw is not None and "</" not in raw.group(1)
    assert json.loads(raw.group(1))["t"] == d["t"]


@pytest.mark.slow
def test_every_result_kind_gets_a_page(tmp_path: Path, falling_walk: Path) -> None:
    from walkctl.experiment import tune_trajectory

    ref = tune_trajectory(load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml"), tmp_path / "ref.h5")
    written = report_any(ref.path, formats=("png",))
    text = written[-1].read_text(encoding="utf-8")
    assert written[-1] == tmp_path / "ref.html" and "tuned reference" in text
    assert len(_data_uris(text)) == sum(p.suffix == ".png" for p in written) > 0
    # PDF only: the page links the figures it could not embed
    pdf = report_any(falling_walk, out_dir=tmp_path / "pdf", formats=("pdf",))
    text = pdf[-1].read_text(encoding="utf-8")
    # only the robot's figure, drawn for the page itself, is embedded
    assert len(_data_uris(text)) == 1 and "Figures written as PDF only" in text and "fall_torque.pdf" in text


@pytest.mark.slow
def test_a_file_of_walkctl_010_gets_every_figure_but_the_stick_figures(tmp_path: Path, falling_walk: Path) -> None:
    """0.1.0 stored no joint positions, no geometry, no schema version, no machine: its report skips what needs
    them."""
    old = tmp_path / "old.h5"
    shutil.copy(falling_walk, old)
    with h5py.File(old, "a") as f:
        del f["simulation/points"], f["reference/points"]
        for key in ("robot", "schema_version", "kind", "machine"):
            f.attrs.pop(key, None)
    written = report_any(old, formats=("png",))
    assert {p.name for p in written} >= {"old_positions_velocities.png", "old_torque.png", "old.html"}
    assert not any("stick_figures" in p.name for p in written)
    text = written[-1].read_text(encoding="utf-8")
    assert 'id="walk-canvas"' not in text and "Step by step" in text
    assert "Provenance" in text and "<caption>machine</caption>" not in text


def _machine_table(text: str) -> dict[str, str]:
    """The rows of the page's "machine" table, label to value (unescaped)."""
    table = re.search(r"<table><caption>machine</caption>(.*?)</table>", text, re.S)
    assert table, "the page has no machine table"
    cells = [html.unescape(c) for c in re.findall(r"<td[^>]*>(.*?)</td>", table.group(1))]
    return dict(zip(cells[::2], cells[1::2]))


def test_the_page_shows_the_machine_the_file_was_written_on(page: tuple[Path, list[Path]], falling_walk: Path,
                                                             tmp_path: Path) -> None:
    """A walk's page and the page of the other kinds (:func:`walkctl.report.run_page.file_page`) show the CPU model,
    the numerical packages' versions and the BLAS of the file's root attribute ``machine``."""
    import numba

    from walkctl.io.results import machine_of
    from walkctl.numerics.machine import cpu_model
    from walkctl.report.run_page import file_page

    model, source = cpu_model()
    data = read_walk(falling_walk)
    assert data.machine == machine_of(data.attrs) and data.machine["cpu_model"] == model
    for text in (page[0].read_text(encoding="utf-8"),
                 file_page(falling_walk, "a sweep", data.attrs, [], []).write(tmp_path / "f.html").read_text()):
        rows = _machine_table(text)
        assert rows["CPU"] == f"{model} (from {source})"
        assert rows["numpy"] == np.__version__ and rows["numba"] == numba.__version__
        assert {"scipy", "llvmlite", "LLVM host CPU"} <= rows.keys()
        assert any(label.startswith("BLAS of ") for label in rows), rows


@pytest.mark.slow
def test_a_poincare_page_judges_the_map_and_its_long_walk(tmp_path: Path) -> None:
    """The root status of a Poincaré file is the map's verdict (stable); its long walk is judged by expect:."""
    from walkctl.experiment import run_poincare

    exp = ROOT / "experiments" / "compass_gait_passive.yaml"
    run = run_poincare(load_experiment(exp), steps=5, output=tmp_path / "p.h5")
    assert run.result.stable and run.walk.status == "completed"
    text = report_any(run.path, formats=("png",))[-1].read_text(encoding="utf-8")
    verdict = re.search(r'<p class="verdict (\w+)">(.*?)</p>', text)
    assert verdict and verdict.group(1) == "walks", text[:2000]
    assert verdict.group(2).startswith("Poincaré map: stable (spectral radius")
    assert "the long walk: completed: walked 5 steps" in verdict.group(2) and "NOT as expected" not in text
    assert "as expected" in verdict.group(2)


# --------------------------------------------------------------------------- a real browser

CHROMIUM, DRIVER = shutil.which("chromium") or "/usr/bin/chromium", shutil.which("chromedriver") or "/usr/bin/chromedriver"


def _browser():
    required = os.environ.get("WALKCTL_BROWSER_TESTS") == "1"
    missing = [p for p in (CHROMIUM, DRIVER) if not os.access(p, os.X_OK)]
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        missing.append("selenium")
    if missing:
        if required:
            pytest.fail(f"WALKCTL_BROWSER_TESTS=1 but missing: {', '.join(missing)}")
        pytest.skip(f"no headless browser: missing {', '.join(missing)}")
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    # as root in a container, without network: no sandbox, no background connections (they would be refused)
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-dev-shm-usage", f"--user-data-dir={tempfile.mkdtemp(prefix='walkctl-chromium-')}",
                "--window-size=1280,1600"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(DRIVER), options=opts)


@pytest.fixture(scope="module")
def browser():
    driver = _browser()
    yield driver
    driver.quit()


def _wait(predicate, timeout: float = 10.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    return predicate()


def test_page_in_headless_chromium(browser, page: tuple[Path, list[Path]]) -> None:
    path, written = page
    browser.get(path.as_uri())
    images = _wait(lambda: browser.execute_script(
        "const i = [...document.images]; return i.every(x => x.complete) && i.map(x => x.naturalWidth);"))
    # every figure, and the robot's (walkctl.report.robot_sheet)
    assert images and len(images) == sum(p.suffix == ".png" for p in written) + 1 and min(images) > 100
    # the player runs: the frame advances by itself, the canvas is drawn, pause stops it, the slider seeks.
    # The walk lasts 2.3 s: slowed to 0.1x (23 s), it is still playing when the checks below come, on a busy
    # machine too.
    browser.execute_script("const s = document.getElementById('walk-speed'); s.value = '0.1'; "
                           "s.dispatchEvent(new Event('change'));")
    canvas = browser.find_element("id", "walk-canvas")
    if browser.find_element("id", "walk-play").text == "play":  # it played to the end while the page loaded
        browser.find_element("id", "walk-play").click()  # play again, from the first frame
    first = int(canvas.get_attribute("data-frame"))
    assert _wait(lambda: int(canvas.get_attribute("data-frame")) > first)
    assert browser.find_element("id", "walk-play").text == "pause"  # playing, so the click below pauses
    inked = browser.execute_script(
        "const c = document.getElementById('walk-canvas'); const p = c.getContext('2d').getImageData(0, 0, "
        "c.width, c.height).data; let n = 0; for (let i = 3; i < p.length; i += 4) if (p[i] > 0) n++; return n;")
    assert inked > 500
    browser.find_element("id", "walk-play").click()
    paused = int(canvas.get_attribute("data-frame"))
    time.sleep(0.5)
    assert int(canvas.get_attribute("data-frame")) == paused
    browser.execute_script("const s = document.getElementById('walk-frame'); s.value = s.max; "
                           "s.dispatchEvent(new Event('input'));")
    assert int(canvas.get_attribute("data-frame")) == int(browser.find_element("id", "walk-frame").get_attribute("max"))
    errors = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    assert not errors, errors


def test_sweep_page_in_headless_chromium(browser, tmp_path: Path) -> None:
    from walkctl.studies.sweep import load_sweep, run_sweep

    out = run_sweep(load_sweep(ROOT / "experiments" / "sweeps" / "torque_limit_vs_error.yaml"),
                    output=tmp_path / "sw.h5", limit=2, workers=1, fresh=True)
    written = report_any(out.path, formats=("png",))
    browser.get(written[-1].as_uri())
    images = _wait(lambda: browser.execute_script(
        "const i = [...document.images]; return i.every(x => x.complete) && i.map(x => x.naturalWidth);"))
    # every figure but the pages of text (the summary and the failures: HTML tables on the page instead)
    pictures = [p for p in written if p.suffix == ".png" and not p.stem.endswith(("_summary", "_failures"))]
    assert images and len(images) == len(pictures)
    assert browser.execute_script("return [...document.querySelectorAll('caption')].map(c => c.textContent);")[:2] \
        == ["runs per status", "most frequent messages per status (numbers replaced by #)"]
    assert not [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
    with h5py.File(out.path) as f:
        assert f.attrs["kind"] == "sweep"
