"""One self-contained HTML page per result file: ``<stem>.html`` beside the figures.

The page of a walk (``walkctl simulate``, ``walkctl poincare``) opens with the verdict (status, message, and the
experiment's ``expect:`` if it has one), then the summary as tables (:func:`walkctl.report.walk.summary_sections`),
the walk played in the page (a canvas drawn by a small inline script from the stored joint positions, with
play/pause, a frame slider and the speed: no GIF to render, a few hundred kB of numbers), every figure the report
drew (embedded PNGs), and the resolved configuration and provenance. References, sweeps and saturation studies
get the same page without the player. Nothing is fetched: the page opens offline, from a mail or an archive.

Figures are taken from the PNG files the report has just written; with ``--format pdf`` the page links the PDFs
instead (they sit beside it).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..io.files.schema import machine_of
from ..io.experiment import expect_not_judged
from ..io.files.walk import WalkData
from ..numerics.machine import machine_rows
from .animation import TRACE_STEPS, fall_note, fixed_view, follow_window, frame_plan, walk_scene
from ..simulation.result import count
from .page import Page
from .phase import Convergence
from .robot_sheet import add_robot_section, walk_robot_sheet
from .step_table import step_columns

#: size of the player's canvas [px] (16:9, as the GIF frames of walkctl animate)
CANVAS = (720, 405)
#: the player's frame rate [frames per second of walk time] and the most frames a page stores
PLAYER_FPS = 25.0
PLAYER_FRAMES = 1500
#: decimals of the stored positions [m]: 0.1 mm
DECIMALS = 4

#: what each figure shows, by its suffix (a figure not listed is captioned by its name)
CAPTIONS = {
    "positions_velocities": "Joint angles and rates of the walk against the reference (Figs. 4.7-4.8, 5.3b)",
    "torque": "Applied and requested torques (Figs. 4.7-4.8, 5.7)",
    "stick_figures": "Stick figures of chosen steps, with the reference's (Figs. 4.3, 5.8a)",
    "summary": "Per-step durations, errors after and before each impact, and peak torques",
    "phase_planes": "Phase planes of the walk and the fixed point of the Poincaré map (chapter 7)",
    "convergence": "Distance to the fixed point step by step, and the fitted rate (Figs. 7.1-7.5)",
    "phase": "Phase portrait of each joint over the walk, the post-impact states marked, and whether it converges",
    "zero_dynamics": "Zero-dynamics phase portrait of an HZD gait: the phase against its rate, the gait's periodic "
                     "orbit, the post-impact state of every step and the fixed point",
    "mu_polytopes": "The functions mu of the error dynamics and their polytope (Fig. 5.1)",
    "mu": "The functions mu along the reference (Figs. 5.6, 5.16-5.17)",
    "mu_derivatives": "Derivatives of mu used by the analytical designs (Fig. 5.9)",
    "estimates": "Observer estimates against the true state (chapter 6)",
    "estimation_errors": "Estimation errors of the observer (chapter 6)",
    "laser_triangulation": "q1 from the laser triangulation (Figs. 6.1-6.2)",
    "reference": "The reference step: joint angles and rates",
    "reference_torque": "The reference input u of the generalized Acrobot",
    "heatmaps": "Sweep outcome and metrics over the grid",
    "basin": "Basin of attraction",
    "monte_carlo": "Monte Carlo runs: mean and interval per step",
    "failures": "Failed runs and why",
    "plot": "Lowest torque limit of each design (saturation study)",
}


def player_data(data: WalkData) -> dict[str, Any]:
    """What the page's player draws: frames of the walk at :data:`PLAYER_FPS` (at most :data:`PLAYER_FRAMES`).

    Returns
    -------
    dict
        ``t`` (F,) frame times [s], ``step`` (F,), ``points`` (F * P * 2,) world positions [m] rounded to
        :data:`DECIMALS`, ``names`` (P,), ``segments`` (S, 2) point indices, ``swing`` (S,) flags,
        ``swing_foot`` and ``hip`` indices, ``slope`` [rad], ``leg`` [m], ``stance_feet`` (K, 2) [m],
        ``view`` (x0, x1, y0, y1) [m] or None (the view follows the hip), ``follow`` (width, height, below) [m]
        of the window that follows the hip (:func:`walkctl.report.animation.follow_window`: it holds the whole
        robot at every sample), ``steps``, ``fell`` (:func:`walkctl.report.animation.fall_note`: "" for a
        completed walk), ``trace_steps``.
    """
    scene = walk_scene(data)
    plan = frame_plan(scene.t, PLAYER_FPS, None, PLAYER_FRAMES)
    k = plan.indices
    world = np.round(scene.world[k], DECIMALS)
    view = fixed_view(scene, CANVAS[0] / CANVAS[1])
    finite = lambda a: np.where(np.isfinite(a), a, 0.0)  # noqa: E731  (JSON has no NaN)
    return {
        "t": np.round(scene.t[k], 6).tolist(), "step": scene.step[k].astype(int).tolist(),
        "points": finite(world).ravel().tolist(), "names": list(data.geometry.get("points") or []),
        "segments": scene.segments.astype(int).tolist(), "swing": scene.swing.astype(bool).tolist(),
        "swing_foot": int(scene.swing_foot), "hip": int(scene.hip), "slope": float(scene.slope),
        "leg": float(scene.leg), "stance_feet": np.round(finite(scene.origins), DECIMALS).tolist(),
        "view": None if view is None else [float(v) for v in view],
        "follow": [float(v) for v in follow_window(scene, CANVAS[0] / CANVAS[1])],
        "steps": int(scene.step.max()) + 1, "fell": fall_note(data),
        "trace_steps": TRACE_STEPS,
    }


def _script_json(value: object) -> str:
    """JSON safe inside a ``<script>`` element: ``<`` escaped so that no ``</script>`` can end it early."""
    return json.dumps(value, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")


def player_markup(data: WalkData) -> str:
    """The player: a canvas, its controls, the frames as JSON and the inline script (``player.js``)."""
    script = resources.files("walkctl.report").joinpath("player.js").read_text(encoding="utf-8")
    safe = script.replace("</", "<\\/")  # the script holds no "</", but a later edit must not end the element
    w, h = CANVAS
    speeds = "".join(f'<option value="{s:g}"{" selected" if s == 1 else ""}>{s:g}x</option>'
                     for s in (0.1, 0.25, 0.5, 1, 2, 4))
    return (f'<div class="player"><canvas id="walk-canvas" width="{w}" height="{h}"></canvas><br>'
            f'<button id="walk-play" type="button">pause</button> '
            f'<input id="walk-frame" type="range" min="0" max="0" value="0" aria-label="frame"> '
            f'<select id="walk-speed" aria-label="speed">{speeds}</select></div>'
            f'<script type="application/json" id="walk-data">{_script_json(player_data(data))}</script>'
            f"<script>{safe}</script>")


def _figures(page: Page, stem: str, written: Sequence[Path]) -> None:
    """Embed the written PNGs (in drawing order); link figures written only as PDF."""
    pngs = [p for p in written if p.suffix == ".png"]
    for p in pngs:
        suffix = p.stem[len(stem) + 1:] if p.stem.startswith(stem + "_") else p.stem
        page.figure(p.read_bytes(), CAPTIONS.get(suffix, suffix.replace("_", " ")))
    pdfs = [p for p in written if p.suffix == ".pdf" and p.with_suffix(".png") not in pngs]
    if pdfs:
        page.text("Figures written as PDF only (beside this page): "
                  + ", ".join(p.name for p in pdfs) + ".", "small")


def _provenance(page: Page, attrs: dict[str, Any]) -> None:
    """What made the file, and the machine it was made on (a file written before walkctl recorded the machine has
    no machine table)."""
    rows = [(k, str(attrs[k])) for k in ("walkctl_version", "git_revision", "created", "overrides", "package_versions")
            if k in attrs]
    page.heading("Provenance")
    page.table((), rows, cell_classes=("label", ""))
    machine = machine_rows(machine_of(attrs))
    if machine:
        page.table((), machine, cell_classes=("label", ""), caption="machine")
    if attrs.get("config"):
        page.preformatted(str(attrs["config"]), "The resolved configuration (YAML): run it again with "
                                                "walkctl simulate on a file holding this text")


def _overrides(attrs: dict[str, Any]) -> list[str]:
    """The ``--set`` overrides of a result file (the root attribute ``overrides``, JSON)."""
    raw = attrs.get("overrides", "[]")
    try:
        value = json.loads(raw) if isinstance(raw, str) else list(raw)
    except ValueError:
        return []
    return [str(v) for v in value] if isinstance(value, list) else []


def _verdict(data: WalkData) -> tuple[str, str]:
    """The page's first line and its class (walks / falls).

    A walk: its status and message, and the experiment's ``expect:`` judged against it. A Poincaré file: the
    map's verdict (the root ``status``), then its long walk's (``/simulation``), judged the same way.
    """
    from pydantic import ValidationError

    from ..analysis.feasibility import from_dict
    from ..io.schema import Expect

    walk_message = str(data.simulation_attrs.get("message", data.attrs.get("message", "")))
    p = data.poincare
    if p is None:
        line, good, section = f"{data.walk_status}: {walk_message}", data.walk_status == "completed", "simulation"
    else:
        line = (f"Poincaré map: {data.status} (spectral radius {p.spectral_radius:.4g}, {p.section_label}); "
                f"the long walk: {data.walk_status}: {walk_message}")
        good, section = p.converged and p.stable, "poincare"
    feasibility = from_dict(data.feasibility)
    if feasibility is not None:
        line += f". Feasibility: {feasibility.verdict()}"
        good = good and (feasibility.feasible or not feasibility.checked)
    expect = data.config.get("expect")
    changed = expect_not_judged(_overrides(data.attrs))
    if isinstance(expect, dict) and changed is not None:
        line += f". expect: not judged: --set changed {changed} (the expectation is for the file's experiment)"
    elif isinstance(expect, dict):
        steps = int(data.attrs.get("steps_completed", 0))
        ran = int((data.config.get(section) or {}).get("steps", steps))
        planned = int(data.attrs.get("expect_steps", ran)) if section == "simulation" else ran
        # a completed walk of fewer steps than planned was cut short by --steps: judge the steps it was asked for
        asked = steps if data.walk_status == "completed" and steps < planned else min(ran, planned)
        try:
            line += ". " + Expect.model_validate(expect).verdict(data.walk_status, steps, asked, planned,
                                                                  feasibility)[1]
        except ValidationError:  # an expect: of another walkctl version: no judgement rather than a wrong one
            pass
    return line, "walks" if good else "falls"


def walk_page(data: WalkData, sections: Sequence[tuple[str, Sequence[tuple[str, str]]]], written: Sequence[Path],
              path: Path, player: bool = True, convergence: Convergence | None = None) -> Page:
    """The page of a walk (see the module): ``sections`` are :func:`walkctl.report.walk.summary_sections`,
    ``written`` the files the report wrote for the result file ``path``; ``player``: the file stores the joint
    positions the player draws (:func:`walkctl.report.walk.has_positions`); ``convergence``: whether the walk
    converges (:func:`walkctl.report.phase.walk_convergence`), stated under the verdict."""
    page = Page(f"{data.name or path.stem}: {data.status}" + (f", the walk {data.walk_status}"
                                                              if data.walk_status != data.status else ""))
    line, css = _verdict(data)
    page.text(line, f"verdict {css}")
    if convergence is not None:
        page.text(f"Limit cycle: {convergence.text} (the phase portrait below).", "small")
    if player and data.t.size:
        page.heading("The walk")
        page.markup(player_markup(data))
        page.text(f"Played at the walk's own pace (choose the speed); {PLAYER_FPS:g} frames per second of walk "
                  f"time, at most {PLAYER_FRAMES}; blue: the stance side, red: the swing side.", "small")
    page.heading("Summary")
    page.markup('<div class="grid">')
    for title, rows in sections:
        if title != "provenance":
            page.table((), rows, cell_classes=("label", ""), caption=title or "the run")
    page.markup("</div>")
    _step_table(page, data)
    sheet = walk_robot_sheet(data)
    if sheet is not None:
        add_robot_section(page, sheet)
    page.heading("Figures")
    _figures(page, path.stem, written)
    _provenance(page, data.attrs)
    return page


#: the per-step columns of the page (of :func:`walkctl.report.step_table.step_columns`), with their headers
STEP_COLUMNS = {"impact_time": "impact at [s]", "duration": "duration [s]",
                "xi_error_after_impact": "||xi - xi_ref|| after impact", "rms_tracking_error": "RMS ||q - q_ref|| [rad]",
                "peak_torque": "peak |tau| [N m]", "swing_foot_clearance": "lowest swing foot [m]"}
#: at most this many rows of the per-step table (the first and the last steps of a longer walk)
STEP_ROWS = 200


def _step_table(page: Page, data: WalkData) -> None:
    """The numbers behind the per-step figures, one row per step (folded: a 150-step walk is a long table)."""
    cols, _ = step_columns(data)
    n = len(cols["impact_time"])
    if not n:
        return
    keep = list(range(n)) if n <= STEP_ROWS else [*range(STEP_ROWS // 2), *range(n - STEP_ROWS // 2, n)]
    fmt = lambda v: "-" if not np.isfinite(v) else f"{v:.4g}"  # noqa: E731
    rows = [[str(k + 1)] + [fmt(float(cols[c][k])) for c in STEP_COLUMNS] for k in keep]
    page.heading("Step by step")
    fell = fall_note(data)
    what = f"{count(n - 1, 'completed step')} and step {n}, in which the walk fell" if fell and n > len(
        data.impacts["t"]) else count(n)
    page.markup(f"<details><summary>{what}: impact time, duration, errors, peak torque, clearance"
                f"{' (the first and last ' + str(STEP_ROWS // 2) + ')' if n > STEP_ROWS else ''}</summary>")
    page.table(["step", *STEP_COLUMNS.values()], rows)
    page.markup("</details>")


def file_page(path: Path, title: str, attrs: dict[str, Any], lines: Sequence[str], written: Sequence[Path],
              tables: Sequence[tuple[str, Sequence[str], Sequence[Sequence[str]]]] = (),
              text_figures: Sequence[str] = ()) -> Page:
    """The page of a reference, sweep or saturation-study file: its summary text, ``tables`` (caption, headers,
    rows), figures and provenance; the figures named in ``text_figures`` (pages of text, whose content the
    summary and the tables give) are not embedded."""
    page = Page(title)
    if attrs.get("message") or attrs.get("status"):
        page.text(f"{attrs.get('status', '')}: {attrs.get('message', '')}", "verdict")
    if lines:
        page.heading("Summary")
        page.preformatted("\n".join(lines))
    for caption, headers, rows in tables:
        page.table(headers, rows, caption=caption)
    page.heading("Figures")
    skip = {f"{path.stem}_{name}" for name in text_figures}
    _figures(page, path.stem, [p for p in written if p.stem not in skip])
    _provenance(page, attrs)
    return page


def page_path(directory: Path, path: Path) -> Path:
    """The page of the result file ``path`` in the report's ``directory``: ``<directory>/<stem>.html``."""
    return directory / f"{path.stem}.html"

