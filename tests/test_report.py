"""Figures of a walk: every PNG and PDF is written, also for partial walks.

Also the Poincaré figures (from a ``/poincare`` group) and the comparison of
several walks.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread

import walkctl.experiment
from walkctl.exceptions import ResultFileError
from walkctl.experiment import run_simulation
from walkctl.io.experiment import load_experiment
from walkctl.io.hdf5 import checked_dataset
from walkctl.report import figures as F
from walkctl.report import mu_figures as MF
from walkctl.report import poincare_figures as PF
from walkctl.report import read_walk, report_comparison, report_walk
from walkctl.report.walk import (
    STICK_MAX_STEPS,
    mu_figure,
    mu_polytopes_figure,
    positions_velocities_figure,
    stick_figures_figure,
    summary_sections,
    torque_figure,
)

EXPERIMENT = Path(__file__).parents[1] / "experiments" / "acrobot_pseudo_passive.yaml"
MULTI_STEP_EXPERIMENT = Path(__file__).parents[1] / "experiments" / "acrobot_multi_step.yaml"
BASE_FIGURES = ("positions_velocities", "torque", "stick_figures", "summary", "phase")
MU_FIGURES = ("mu_polytopes", "mu", "mu_derivatives")
#: the figures of a walk written by the current ``run_simulation`` (with /reference/mu and its polytopes)
FIGURES = BASE_FIGURES + MU_FIGURES
POINCARE_FIGURES = ("phase_planes", "convergence")
#: a Poincaré file draws its phase_planes, not the walk's phase portrait
WITH_POINCARE = tuple(f for f in BASE_FIGURES + MU_FIGURES if f != "phase") + POINCARE_FIGURES


def _walk(directory: Path, name: str, overrides: list[str], steps: int) -> Any:
    return run_simulation(load_experiment(EXPERIMENT, overrides), output=directory / f"{name}.h5", steps=steps)


@pytest.fixture(scope="module")
def walks(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Three short walks: completed (2 steps), fell (1 impact) and no impact at all."""
    d = tmp_path_factory.mktemp("walks")
    completed = _walk(d, "walk", [], steps=2)
    assert completed.result.status == "completed"
    fell = _walk(d, "fall", ["saturation.tau_max=0.5"], steps=2)
    assert fell.result.status != "completed"
    no_impact = _walk(d, "noimp", ["simulation.initial_error.velocity=-0.5"], steps=1)
    assert no_impact.result.status != "completed"
    assert no_impact.result.impacts.t.size == 0
    return {"completed": completed.path, "fell": fell.path, "no_impact": no_impact.path}


#: the tests draw PNG only (PDF takes as long again) but for one walk, which checks both formats
PNG = ("png",)


def _expected(path: Path, out_dir: Path | None = None, names: tuple[str, ...] = FIGURES,
              formats: tuple[str, ...] = PNG) -> set[Path]:
    out_dir = out_dir or path.parent  # the figures and the run's page (walkctl.report.run_page)
    return {out_dir / f"{path.stem}_{name}.{ext}" for name in names for ext in formats} | {out_dir / f"{path.stem}.html"}


def _check_png(path: Path) -> None:
    assert path.stat().st_size > 10_000, path
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200
    rgb = (img[..., :3] * 255).astype(np.uint32)
    colors = np.unique((rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2])
    assert colors.size > 10, f"{path} looks blank"


@pytest.mark.parametrize("kind", ["completed", "fell", "no_impact"])
@pytest.mark.slow
def test_report_writes_every_figure(walks: dict[str, Path], kind: str, tmp_path: Path) -> None:
    """Every figure, and no Poincaré figure without /poincare; beside the result file by default."""
    path = walks[kind]
    out_dir = None if kind == "completed" else tmp_path
    formats = ("png", "pdf") if kind == "completed" else PNG
    written = report_walk(str(path) if out_dir is None else path, out_dir=out_dir, formats=formats)
    assert set(written) == _expected(path, out_dir, formats=formats)
    assert len(written) == len(set(written)) == len(formats) * len(FIGURES) + 1  # the page last
    assert written[-1].suffix == ".html"
    for p in written[:-1]:
        assert p.is_file()
        if p.suffix == ".png":
            _check_png(p)
        else:
            assert p.read_bytes()[:5] == b"%PDF-"


def test_read_walk_partial_data(walks: dict[str, Path]) -> None:
    data = read_walk(walks["no_impact"])
    assert data.status == "no_impact"
    assert data.impacts["q_minus"].shape == (0, 2)
    assert data.joint_names == ["pivot", "hip"] and data.actuated_joints == ["hip"]
    assert data.step_time == pytest.approx(0.7)
    assert data.saturation == {"kind": "clip", "tau_max": 20.0}


def test_missing_or_wrong_file(tmp_path: Path) -> None:
    with pytest.raises(ResultFileError):
        report_walk(tmp_path / "missing.h5")
    with h5py.File(tmp_path / "tuned.h5", "w") as f:
        f.create_group("reference")
    with pytest.raises(ResultFileError):
        report_walk(tmp_path / "tuned.h5")


def test_reference_interpolation_holds_past_T() -> None:
    t_ref = np.linspace(0.0, 1.0, 11)
    y = np.column_stack((t_ref, 2 * t_ref))
    out = F.reference_at(t_ref, y, np.array([0.0, 0.55, 1.5]))
    np.testing.assert_allclose(out, [[0, 0], [0.55, 1.1], [1.0, 2.0]])
    np.testing.assert_array_equal(F.reference_defined(t_ref, np.array([0.5, 1.0, 1.2])), [True, True, False])


def test_step_origins_accumulate_swing_foot(robot) -> None:
    q_minus = np.array([[0.2, np.pi - 0.4], [0.1, np.pi - 0.2]])
    points = np.array([robot.joint_positions(q) for q in q_minus])
    origins = F.step_origins(points, swing_foot=robot.point_names.index("swing_foot"))
    # swing foot x = sin q1 + sin(q1 + q2) = 2 sin q1 for a symmetric posture
    np.testing.assert_allclose(origins[:, 0], [0.0, 2 * np.sin(0.2), 2 * np.sin(0.2) + 2 * np.sin(0.1)])
    np.testing.assert_allclose(origins[:, 1], 0.0, atol=1e-12)
    assert F.step_origins(np.zeros((0, 3, 2)), 2).shape == (1, 2)


def test_plot_helpers_accept_empty_impacts(robot) -> None:
    t = np.linspace(0, 1, 51)
    q = np.column_stack((0.1 * t, np.pi + 0.1 * t))
    points = np.array([robot.joint_positions(x) for x in q])
    fig = F.plot_stick_figures(t, points, np.zeros(t.size, dtype=int), robot.segment_lines, [False, True],
                               swing_foot=2, hip=1)
    assert isinstance(fig, Figure)
    fig = F.plot_summary(np.zeros(0), np.zeros((0, 4)), np.zeros((0, 4)), t, t, np.zeros(t.size, int))
    assert isinstance(fig, Figure)


def test_saturation_label() -> None:
    assert F.saturation_label({"kind": "clip", "tau_max": 20.0}) == "with saturation ±20 N m"
    assert F.saturation_label({"kind": "none"}) == "without saturation"
    assert (F.saturation_label({"kind": "clip", "tau_max": {"hip": 20.0, "stance_knee": 40.0}})
            == "with saturation ±20 N m hip, ±40 N m stance_knee")
    assert F.saturation_label(None) == "without saturation"
    assert F.saturation_limit({"kind": "none"}) is None


# --------------------------------------------------------------------------- Poincaré figures


def _spiral(n_steps: int = 6, per_step: int = 40) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A synthetic walk: each step an arc, contracting towards a limit cycle."""
    s = np.linspace(0.0, 1.0, per_step)
    q, qd, step = [], [], []
    for k in range(n_steps):
        a = 1.0 + 0.5 ** k
        q.append(np.column_stack((0.15 * a * np.cos(np.pi * s), np.pi + 0.3 * a * np.sin(np.pi * s))))
        qd.append(np.column_stack((a * np.sin(np.pi * s), -a * np.cos(np.pi * s))))
        step.append(np.full(per_step, k))
    return np.vstack(q), np.vstack(qd), np.concatenate(step)


def test_fixed_point_state_full_and_reduced() -> None:
    np.testing.assert_array_equal(PF.fixed_point_state(np.array([1.0, 2.0, 3.0, 4.0])), [1, 2, 3, 4])
    np.testing.assert_array_equal(PF.fixed_point_state(np.array([1.0, 3.0, 4.0])), [1, np.nan, 3, 4])
    assert np.isnan(PF.fixed_point_state(np.zeros(0))).all()


def _legend_texts(fig: Figure) -> list[str]:
    return [t.get_text() for legend in fig.legends for t in legend.get_texts()]


@pytest.mark.parametrize("d", [4, 3])
def test_plot_phase_planes_synthetic(d: int) -> None:
    q, qd, step = _spiral()
    first = np.flatnonzero(np.diff(step)) + 1
    states = np.column_stack((q[first], qd[first]))
    x_star = states[-1] if d == 4 else states[-1, [0, 2, 3]]
    fig = PF.plot_phase_planes(q, qd, states, x_star, step=step, section_label="post-impact states")
    ax1, ax2 = fig.axes[:2]
    labels = _legend_texts(fig)
    assert "initial state" in labels and "fixed point" in labels
    assert f"post-impact states ({len(states)})" in labels
    # initial state and (for d == 4) the fixed point are drawn as single markers
    for ax, j in ((ax1, 0), (ax2, 1)):
        markers = {line.get_marker(): line.get_xydata()[0] for line in ax.lines if len(line.get_xydata()) == 1}
        np.testing.assert_allclose(markers["o"], [q[0, j], qd[0, j]])
        if d == 4 or j == 0:
            np.testing.assert_allclose(markers["*"], [x_star[j], x_star[2 + j] if d == 4 else x_star[1 + j]])
    if d == 3:  # q2 of the fixed point is unknown: its qd2 is a horizontal line
        assert "*" not in {line.get_marker() for line in ax2.lines}
        assert any(np.allclose(line.get_ydata(), x_star[2]) for line in ax2.lines if line.get_linestyle() == "--")
    # one polyline per step, impact jumps separate
    assert len(ax1.collections[0].get_paths()) == step.max() + 1
    assert len(ax1.collections[1].get_paths()) == step.max()


def test_plot_phase_planes_without_step_or_fixed_point() -> None:
    q, qd, _ = _spiral(2)
    fig = PF.plot_phase_planes(q, qd, np.zeros((0, 4)), np.full(4, np.nan))
    assert "fixed point" not in _legend_texts(fig)
    fig = PF.plot_phase_planes(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 4)), np.zeros(0))
    assert isinstance(fig, Figure)


def test_plot_convergence_synthetic() -> None:
    k = np.arange(3, 13)
    distance = 0.1 * 0.5 ** (k - 3)
    distance[0] = np.nan      # k0 falls back to the first drawable step
    distance[5] = 0.0         # masked on the log axis
    fig = PF.plot_convergence(k, distance, spectral_radius=0.5, fitted_rate=0.49, stable=True)
    ax = fig.axes[0]
    assert ax.get_yscale() == "log"
    data, prediction = ax.lines[0], ax.lines[1]
    assert np.isnan(data.get_ydata()[[0, 5]]).all()
    np.testing.assert_allclose(prediction.get_xdata(), k[1:])
    np.testing.assert_allclose(prediction.get_ydata(), 0.05 * 0.5 ** (k[1:] - 4))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("0.5" in t and "spectral radius" in t for t in labels)
    assert "fitted rate 0.49" in labels
    assert "stable" in fig.get_suptitle() and "NOT" not in fig.get_suptitle()
    fig = PF.plot_convergence(k, distance, spectral_radius=1.3, fitted_rate=math.nan, stable=False)
    assert "NOT stable" in fig.get_suptitle()
    assert "fitted rate: n/a" in [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_plot_convergence_nothing_to_draw() -> None:
    fig = PF.plot_convergence(np.arange(3), np.array([0.0, np.nan, -1.0]), math.nan, converged=False)
    assert "no fixed point found" in fig.get_suptitle()
    assert not fig.axes[0].lines


@pytest.fixture(scope="module")
def short_walk(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real 3-step walk file."""
    d = tmp_path_factory.mktemp("short")
    run = run_simulation(load_experiment(EXPERIMENT), output=d / "short.h5", steps=3)
    assert run.result.status == "completed"
    return run.path


def _add_synthetic_poincare(src: Path, dst: Path, section: str) -> np.ndarray:
    """Copy a walk file and add a ``/poincare`` group built from its impacts; returns the fixed point."""
    shutil.copy(src, dst)
    with h5py.File(dst, "a") as f:
        imp = f["simulation/impacts"]
        states = np.column_stack((imp["q_plus"][()], imp["qd_plus"][()]))
        x_star = states[-1] if section == "time" else states[-1, [0, 2, 3]]
        coords = states if section == "time" else states[:, [0, 2, 3]]
        g = f.create_group("poincare")
        jac = np.diag(np.linspace(0.6, 0.1, x_star.size))
        # with checksums, as walkctl writes every numeric dataset (a file without them is refused as changed)
        for name, value in {"fixed_point": x_star, "jacobian": jac, "jacobian_small_step": jac,
                            "eigenvalues": np.linalg.eigvals(jac).astype(np.complex128),
                            "iterates": np.vstack((states[0, :x_star.size], x_star)),
                            "residuals": np.array([1e-3, 1e-11])}.items():
            checked_dataset(g, name, value, "1")
        c = g.create_group("convergence")
        checked_dataset(c, "k", np.arange(1, len(states) + 1), "1")
        checked_dataset(c, "distance", np.linalg.norm(coords - x_star, axis=1), "1")  # last one is 0: masked
        checked_dataset(c, "states", states, "1")
        g.attrs.update(section=section, spectral_radius=0.6, stable=True, converged=True, message="synthetic",
                       jacobian_agreement=2e-7, fitted_rate=math.nan)
        if section == "time":
            g.attrs["phase"] = 0.0
    return x_star


@pytest.mark.parametrize("section", ["post_impact", "time"])
@pytest.mark.slow
def test_report_poincare_synthetic(short_walk: Path, tmp_path: Path, section: str) -> None:
    path = tmp_path / f"poincare_{section}.h5"
    x_star = _add_synthetic_poincare(short_walk, path, section)
    data = read_walk(path)
    assert data.poincare is not None and data.poincare.section == section
    np.testing.assert_allclose(data.poincare.fixed_point, x_star)
    assert data.poincare.states.shape == (3, 4)
    rows = dict(row for _, section_rows in summary_sections(data) for row in section_rows)
    assert rows["spectral rad."].startswith("0.6") and "stable: yes" in rows["spectral rad."]
    moduli = ", ".join(f"{m:.4g}" for m in np.linspace(0.6, 0.1, x_star.size))
    assert rows["|eigenvalues|"] == moduli
    text = "\n".join(rows.values())
    assert "time section t = 0 s" in text if section == "time" else "post-impact section" in text
    written = report_walk(path, out_dir=tmp_path / "fig", formats=PNG)
    assert set(written) == _expected(path, tmp_path / "fig", WITH_POINCARE)
    for p in written:
        if p.suffix == ".png":
            _check_png(p)


def test_a_walk_without_poincare_reads_without_it(short_walk: Path) -> None:
    """(Its report has no Poincaré figures: test_report_writes_every_figure.)"""
    assert read_walk(short_walk).poincare is None


@pytest.mark.slow
def test_report_poincare_real(tmp_path: Path) -> None:
    run_poincare = getattr(walkctl.experiment, "run_poincare", None)
    if run_poincare is None:
        pytest.skip("walkctl.experiment.run_poincare does not exist yet")
    if not MULTI_STEP_EXPERIMENT.is_file():
        pytest.skip(f"{MULTI_STEP_EXPERIMENT.name} does not exist yet")
    path = tmp_path / "poincare.h5"
    run_poincare(load_experiment(MULTI_STEP_EXPERIMENT), output=path, steps=20)
    data = read_walk(path)
    assert data.poincare is not None
    assert data.poincare.states.shape[1] == 4
    assert data.poincare.fixed_point.size in (3, 4)
    title = stick_figures_figure(data).axes[0].get_title()
    assert f"{STICK_MAX_STEPS} of 20 steps: 1, " in title and ", 20\n" in title  # the first and the last step
    written = report_walk(path, out_dir=tmp_path / "fig", formats=PNG)
    assert set(written) == _expected(path, tmp_path / "fig", WITH_POINCARE)
    for p in written:
        if p.suffix == ".png":
            _check_png(p)


# --------------------------------------------------------------------------- comparison


@pytest.mark.slow
def test_report_comparison(walks: dict[str, Path], short_walk: Path, tmp_path: Path) -> None:
    paths = [short_walk, walks["fell"], walks["no_impact"]]
    out = tmp_path / "cmp" / "comparison"
    written = report_comparison(paths, out, formats="both")
    assert list(written) == [out.with_name(f"comparison{fig}.{ext}") for fig in ("", "_positions", "_torques")
                             for ext in ("png", "pdf")] + [out.with_name("comparison.txt"),
                                                           out.with_name("comparison.html")]
    for png, pdf in zip(written[0:6:2], written[1:6:2]):
        _check_png(png)
        assert pdf.read_bytes()[:5] == b"%PDF-"
    written = files = report_comparison(paths, out, formats=("png",))
    assert [p.suffix for p in files] == [".png"] * 3 + [".txt", ".html"]
    table = written.table
    assert written[-2].read_text().splitlines() == table
    # the page: the verdicts side by side, every figure embedded, the error table as HTML (no image of text)
    page = written[-1].read_text()
    assert page.count("data:image/png;base64,") == 3 and "<h2>The walks side by side</h2>" in page
    assert "fell in step" in page and "walked 3 steps" in page and "too short to judge convergence" in page
    cells = re.findall(r"<td>([^<]*)</td>", page)
    assert f"{np.linalg.norm(read_walk(short_walk).analysis['xi_error_after_impact'][0]):.4e}" in cells
    assert "[1] acrobot_pseudo_passive (pseudo_passive) [short]: completed, 3 steps" in table[2]
    assert ": fell, " in table[3] and ": no_impact, 0 steps" in table[4]
    rows = [line.split() for line in table[7:]]
    assert [r[0] for r in rows] == ["1", "2", "3"]
    norms = np.linalg.norm(read_walk(short_walk).analysis["xi_error_after_impact"], axis=1)
    np.testing.assert_allclose([float(r[1]) for r in rows], norms, rtol=1e-4)
    assert rows[1][2] == "-" and all(r[3] == "-" for r in rows)
    with pytest.raises(ValueError):
        report_comparison([], out)


# --------------------------------------------------------------------------- mu, polytopes, saturation overlay


#: datasets and groups that files written before the mu figures do not have
_NEW_DATASETS = ("reference/mu", "reference/mu_derivatives", "reference/mu_derivatives_t", "reference/polytope_box",
                 "reference/polytope_prism", "reference/polytope_prism_simplices", "unsaturated")


@pytest.fixture(scope="module")
def mu_walk(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real 2-step walk with the 20 N m clip, so the file has ``/unsaturated``."""
    d = tmp_path_factory.mktemp("mu")
    run = run_simulation(load_experiment(EXPERIMENT), output=d / "w.h5", steps=2)
    return run.path


def _strip(src: Path, dst: Path, names: tuple[str, ...] = _NEW_DATASETS) -> Path:
    """Copy a walk file without ``names`` (and without the ``mu_summary`` attribute)."""
    shutil.copy(src, dst)
    with h5py.File(dst, "a") as f:
        for name in names:
            if name in f:
                del f[name]
        f["reference"].attrs.pop("mu_summary", None)
    return dst


def test_read_walk_mu_and_unsaturated(mu_walk: Path) -> None:
    """The file stores mu; the report derives the polytopes and the exact derivatives (complete_mu)."""
    from walkctl.report.walk import complete_mu

    data = read_walk(mu_walk)
    assert data.mu is not None and data.unsaturated is not None
    assert data.mu.derivative_order == -1 and not data.mu.has_polytopes  # not computed by simulate
    complete_mu(data)
    assert data.mu.mu.shape == (len(data.reference["t"]), 3)
    assert data.mu.derivatives.shape == (len(data.mu.derivatives_t), 3, 5)
    assert data.mu.derivative_order == 4 and data.mu.has_polytopes
    assert data.mu.box.shape == (8, 3)
    assert data.mu.simplices.max() < len(data.mu.prism)
    assert set(data.mu.summary) >= {"mu_lower", "mu_upper", "min_controllability_515"}
    np.testing.assert_allclose(data.mu.derivatives[:, :, 0],
                               F.reference_at(data.mu.t, data.mu.mu, data.mu.derivatives_t), atol=1e-6)
    free = data.unsaturated.arrays
    assert free["q"].shape == (len(free["t"]), 2) and free["tau"].shape[0] == len(free["t"])
    # without the 20 N m limit the walk uses more torque than the saturated one applies
    assert np.abs(free["tau"]).max() > 20.0 >= np.abs(data.tau).max() - 1e-9
    assert any(label == "without sat." for _, rows in summary_sections(data) for label, _ in rows)


@pytest.mark.slow
def test_report_mu_figures(mu_walk: Path, tmp_path: Path) -> None:
    written = report_walk(mu_walk, out_dir=tmp_path, formats=PNG)
    assert set(written) == _expected(mu_walk, tmp_path)
    for name in MU_FIGURES:  # (their PDFs: test_report_writes_every_figure[completed])
        _check_png(tmp_path / f"{mu_walk.stem}_{name}.png")


def test_saturation_overlay(mu_walk: Path) -> None:
    data = read_walk(mu_walk)
    fig = positions_velocities_figure(data)
    for ax in fig.axes[:2]:  # the first joint's position and velocity panels carry the legends
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert sum("with saturation ±20 N m" in t for t in labels) == 1
        assert sum(t.endswith(", without saturation") for t in labels) == 1
    for ax in fig.axes:
        dashed = [line for line in ax.lines if line.get_linestyle() == "--"]
        assert len(dashed) == 1 and len(dashed[0].get_xdata()) == len(data.unsaturated.arrays["t"])
    labels = [t.get_text() for t in torque_figure(data).legends[0].get_texts()]  # one legend above the panels
    assert any(t.startswith("requested") for t in labels) and any(t.startswith("applied") for t in labels)
    assert "without saturation" in labels


def test_mu_figure_bounds(mu_walk: Path) -> None:
    data = read_walk(mu_walk)
    cond = data.controller["theorem_5_3_1"]
    ax_bar = mu_figure(data).axes[-1]
    labels = [t.get_text() for t in ax_bar.get_legend().get_texts()]
    assert f"$M_2$ = {cond['M2_lower']:.4g}" in labels and f"$M^2$ = {cond['M2_upper']:.4g}" in labels
    bar = next(line for line in ax_bar.lines if line.get_label().startswith(r"$\bar\mu_2"))
    # mu_bar2 from the stored mu and the interpolated exact mu3' agrees with the controller's check
    np.testing.assert_allclose([np.min(bar.get_ydata()), np.max(bar.get_ydata())],
                               [cond["M2_lower"], cond["M2_upper"]], rtol=1e-4)


def test_mu_polytopes_figure(mu_walk: Path) -> None:
    data = read_walk(mu_walk)
    fig = mu_polytopes_figure(data)
    fig.draw_without_rendering()  # projects the 3-D collections
    ax_box, ax_prism = fig.axes[:2]
    assert ax_box.name == ax_prism.name == "3d"
    assert len(ax_box.collections[0].get_segments()) == 12
    assert len(ax_prism.collections[0].get_paths()) == len(data.mu.simplices)


def test_old_file_without_mu_or_unsaturated(mu_walk: Path, tmp_path: Path) -> None:
    old = _strip(mu_walk, tmp_path / "old.h5")
    data = read_walk(old)
    assert data.mu is None and data.unsaturated is None
    written = report_walk(old, out_dir=tmp_path / "fig", formats=PNG)
    assert set(written) == _expected(old, tmp_path / "fig", BASE_FIGURES)
    for p in written:
        if p.suffix == ".png":
            _check_png(p)
    labels = [t.get_text() for t in positions_velocities_figure(data).axes[0].get_legend().get_texts()]
    assert not any("saturation" in t for t in labels)


@pytest.mark.slow
def test_file_whose_experiment_cannot_be_rebuilt_gets_only_the_mu_figure(mu_walk: Path, tmp_path: Path) -> None:
    """Without a readable experiment the report cannot derive mu's derivatives: the mu figure, without mu_bar2."""
    path = _strip(mu_walk, tmp_path / "mu_only.h5", tuple(n for n in _NEW_DATASETS if n != "reference/mu"))
    with h5py.File(path, "a") as f:
        f.attrs["config"] = "not: [valid"
    data = read_walk(path)
    assert data.mu is not None and data.mu.derivative_order == -1
    written = report_walk(path, out_dir=tmp_path, formats=PNG)
    assert set(written) == _expected(path, tmp_path, BASE_FIGURES + ("mu", "mu_polytopes"))
    assert not any("bar" in line.get_label() for line in mu_figure(data).axes[-1].lines)


def test_box_edges_unit_cube() -> None:
    corners = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 2.0) for z in (-1e-3, 1e-3)])
    edges = MF.box_edges(corners[::-1])
    assert edges.shape == (12, 2, 3)
    steps = np.abs(edges[:, 1] - edges[:, 0])
    assert ((steps > 0).sum(axis=1) == 1).all()
    np.testing.assert_array_equal(np.sort((steps > 0).argmax(axis=1)), np.repeat([0, 1, 2], 4))


def test_derivative_at_hermite_exact_for_cubics() -> None:
    t_d = np.linspace(0.0, 1.0, 6)
    d = np.zeros((6, 3, 5))
    d[:, 2, 0], d[:, 2, 1], d[:, 2, 2], d[:, 2, 3] = t_d**4, 4 * t_d**3, 12 * t_d**2, 24 * t_d
    t = np.linspace(0.0, 1.0, 37)
    np.testing.assert_allclose(MF.derivative_at(t_d, d, t, 2, 2), 12 * t**2, atol=1e-12)
    np.testing.assert_allclose(MF.derivative_at(t_d, d[:, :, :2], t, 2, 1), np.interp(t, t_d, 4 * t_d**3))
    assert np.isnan(MF.derivative_at(t_d, np.zeros((0, 3, 5)), t, 2, 1)).all()
    mu = np.column_stack((t, np.full_like(t, 0.3), 0.1 * t))
    np.testing.assert_allclose(MF.mu_bar2(mu, np.full_like(t, 0.1)), 0.3 + 0.1 * t**2 - 0.1)
    np.testing.assert_allclose(MF.controllability_measure(mu), 0.1 * t**2 + 0.3)


def test_plot_mu_derivatives_needs_fourth_order() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ValueError, match="order 4"):
        MF.plot_mu_derivatives(t, np.zeros((11, 3, 3)))
    assert len(MF.plot_mu_derivatives(t, np.ones((11, 3, 5))).axes) == 8  # 4 panels and their twins


def test_laser_triangulation_figure_geometry_is_the_sensors():
    """Figs. 6.1-6.2: the drawn beam from the sensor (at l along the stance leg) to its ground spot has the
    sensor's length l1 (LaserTriangulation.beam_length) and makes the angle alpha with the leg."""
    from walkctl.observers.sensors import LaserTriangulation
    from walkctl.report.observer_figures import laser_spot

    l, alpha = 0.8, np.pi / 3
    sensor = LaserTriangulation(l, alpha, bias=0.0, noise_std=0.0, sample_rate=None, seed=0)
    for q1 in (-0.3, -0.15, 0.0, 0.143, 0.3):
        qt = q1 + np.pi / 2
        x_spot, l1 = laser_spot(q1, l, alpha)
        s = l * np.array([np.cos(qt), np.sin(qt)])
        beam, leg = np.array([x_spot, 0.0]) - s, -s
        assert np.linalg.norm(beam) == pytest.approx(l1, rel=1e-12)
        assert l1 == pytest.approx(sensor.beam_length(q1), rel=1e-12)
        angle = np.arccos(beam @ leg / (np.linalg.norm(beam) * np.linalg.norm(leg)))
        assert angle == pytest.approx(alpha, abs=1e-12)
        assert sensor.to_state(l1) == pytest.approx(q1, abs=1e-12)


# --------------------------------------------------------------------------- issue: walkctl as its users expect it


def _panels(fig: Figure) -> list[Any]:
    return [ax for ax in fig.axes if ax.get_visible()]


def test_every_joint_angle_on_its_own_axes(mu_walk: Path) -> None:
    """Positions/velocities: one row per joint, q_j left and its rate right, each joint named once."""
    data = read_walk(mu_walk)
    fig = positions_velocities_figure(data)
    axes = _panels(fig)
    assert len(axes) == 2 * len(data.joint_names) == 4
    assert [ax.get_ylabel() for ax in axes] == ["pivot [rad]", "pivot [rad/s]", "hip [rad]", "hip [rad/s]"]
    for ax, j in zip(axes, (0, 0, 1, 1)):  # the plant line of each panel is its joint's column
        plant = next(line for line in ax.lines if line.get_label().startswith("$") and line.get_linestyle() == "-")
        column = (data.q if ax.get_ylabel().endswith("[rad]") else data.qd)[:, j]
        np.testing.assert_allclose(plant.get_ydata(), column)


def test_observer_estimates_one_axes_per_joint(mu_walk: Path) -> None:
    from walkctl.report.observer_figures import plot_estimates

    data = read_walk(mu_walk)
    data.q_hat, data.qd_hat = data.q + 0.01, data.qd - 0.02
    sim = data.simulation
    data.config["observer"] = {"kind": "reduced"}
    axes = _panels(plot_estimates(data))
    assert len(axes) == 4
    for ax, (key, j) in zip(axes, (("q", 0), ("qd", 0), ("q", 1), ("qd", 1))):
        solid, dashed = ax.lines[0], ax.lines[1]
        np.testing.assert_allclose(solid.get_ydata(), sim[key][:, j])
        np.testing.assert_allclose(dashed.get_ydata(), sim[f"{key}_hat"][:, j])


def _falling(data: Any) -> Any:
    """``data`` with the last samples of a fall diverging to -2.8e7 rad/s (and the torque with them)."""
    sim = data.simulation  # the arrays themselves, changed in place
    sim["qd"][-6:, 1] = -np.geomspace(10.0, 2.8e7, 6)
    sim["qd"][-6:, 0] = np.geomspace(10.0, 4e5, 6)
    sim["tau_requested"][-6:, 0] = sim["tau"][-6:, 0] = -np.geomspace(100.0, 3e6, 6)
    data.saturation = {"kind": "none"}
    data.unsaturated = None
    return data


def test_a_falling_walk_keeps_readable_y_limits(mu_walk: Path) -> None:
    data = _falling(read_walk(mu_walk))
    sim = data.simulation
    fig = positions_velocities_figure(data)
    bulk = np.abs(np.concatenate([sim["q"][:-6].ravel(), sim["qd"][:-6].ravel()])).max()
    for ax in _panels(fig):
        lo, hi = ax.get_ylim()
        assert -3 * bulk < lo < hi < 3 * bulk, (ax.get_ylabel(), lo, hi)
    assert F.CLIPPED_NOTE in fig.get_suptitle()
    hip_rate = _panels(fig)[3]
    marks = [line for line in hip_rate.lines if line.get_label().startswith("beyond the axis")]
    assert marks and "6 samples" in marks[0].get_label() and "2.8e+07 rad/s" in marks[0].get_label()
    assert marks[0].get_marker() == "v" and np.allclose(marks[0].get_ydata(), hip_rate.get_ylim()[0])
    assert "beyond the axis" in [t.get_text() for t in hip_rate.get_legend().get_texts()][0]
    # the stored data are unchanged by the figure
    assert sim["qd"][-1, 1] == pytest.approx(-2.8e7)

    fig = torque_figure(data)
    ax = _panels(fig)[0]
    lo, hi = ax.get_ylim()
    bulk = max(np.abs(sim["tau"][:-6]).max(), np.abs(sim["tau_requested"][:-6]).max())
    assert -3 * bulk < lo < hi < 3 * bulk
    labels = [t.get_text() for t in fig.legends[0].get_texts()]  # one legend above the panels
    assert any(t.startswith("beyond the axis") and "N m" in t for t in labels)
    assert F.CLIPPED_NOTE in ax.get_title()


def test_a_walk_that_does_not_diverge_keeps_its_limits(mu_walk: Path) -> None:
    data = read_walk(mu_walk)
    fig = positions_velocities_figure(data)
    assert F.CLIPPED_NOTE not in fig.get_suptitle()
    for ax in _panels(fig):
        assert not any(line.get_label().startswith("beyond the axis") for line in ax.lines)
    assert F.robust_limits([np.sin(np.linspace(0, 20, 500))]) is None
    spike = np.concatenate((np.sin(np.linspace(0, 20, 500)), [-2.8e7]))
    lo, hi = F.robust_limits([spike])
    assert -2 < lo < -1 and 1 <= hi < 1.2
    assert F.robust_limits([spike], extras=(-5.0, 5.0))[0] <= -5.0  # a limit line stays visible


def test_stick_figures_thin_out_long_walks(short_walk: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """At most STICK_MAX_STEPS steps' worth, evenly chosen with the first and the last, named in the title."""
    import walkctl.report.walk as W

    data = read_walk(short_walk)  # 3 impacts: 4 steps of samples
    n_steps = int(data.step.max()) + 1
    all_feet = stick_figures_figure(data).axes[0].lines[-1]
    assert len(all_feet.get_xdata()) == n_steps
    monkeypatch.setattr(W, "STICK_MAX_STEPS", 2)
    fig = stick_figures_figure(data)
    ax = fig.axes[0]
    assert f"2 of {n_steps} steps: 1, {n_steps}" in ax.get_title()  # steps shown from 1
    feet = next(line for line in ax.lines if line.get_label() == "stance foot at each step")
    assert len(feet.get_xdata()) == 2
    texts = [t.get_text() for t in ax.texts]
    assert f"{n_steps - 2}\nsteps" in texts and "step 1" in texts and f"step {n_steps}" in texts
    np.testing.assert_array_equal(F.chosen_steps(150, 8), [0, 21, 43, 64, 85, 106, 128, 149])
    np.testing.assert_array_equal(F.chosen_steps(5, 8), np.arange(5))


def _passive_copy(src: Path, dst: Path) -> Path:
    """A copy of a walk file whose controller is the passive one (no reference law)."""
    shutil.copy(src, dst)
    with h5py.File(dst, "a") as f:
        f["analysis"].attrs["controller"] = '{"kind": "passive"}'
    return dst


def test_passive_walker_has_no_reference_figures(mu_walk: Path, tmp_path: Path) -> None:
    from walkctl.report.walk import mu_figures

    path = _passive_copy(mu_walk, tmp_path / "passive.h5")
    data = read_walk(path)
    assert mu_figures(data) == {}
    written = report_walk(path, out_dir=tmp_path / "fig", formats=PNG)
    assert set(written) == _expected(path, tmp_path / "fig", BASE_FIGURES)
    fig = positions_velocities_figure(data)
    assert "reference" not in " ".join(t.get_text() for ax in fig.axes if ax.get_legend()
                                       for t in ax.get_legend().get_texts())
    assert not any(line.get_linestyle() == ":" for ax in fig.axes for line in ax.lines)
    assert "passive walker follows no reference" in fig.get_suptitle()
    assert not any(c.get_label() == "reference, first step" for c in stick_figures_figure(data).axes[0].collections)


def test_reference_only_figures_carry_no_saturation_subtitle(mu_walk: Path) -> None:
    data = read_walk(mu_walk)
    assert "saturation" in F.saturation_label(data.saturation)
    for fig in (mu_figure(data), mu_polytopes_figure(data)):
        assert "saturation" not in fig.get_suptitle() and "\n" not in fig.get_suptitle()
    assert "with saturation" in positions_velocities_figure(data).get_suptitle()  # the walk's figures keep it


@pytest.mark.parametrize("preset, width", [("journal-column", 3.5), ("journal-page", 7.0)])
@pytest.mark.slow
def test_style_presets_set_the_figure_width(walks: dict[str, Path], tmp_path: Path, preset: str,
                                            width: float) -> None:
    from walkctl.report import report_any

    written = report_any(walks["completed"], out_dir=tmp_path, formats=("png",), style=preset)
    assert {p.suffix for p in written} == {".png", ".html"}
    for p in written:
        if p.suffix == ".html":
            continue
        assert imread(p).shape[1] == round(width * 300), p.name  # the preset's width at its 300 dpi


def test_style_context_fonts_file_and_errors(walks: dict[str, Path], tmp_path: Path) -> None:
    from walkctl.exceptions import ConfigError
    from walkctl.report.style import PRESETS, fit_figure, style_context
    from walkctl.report.walk import save_figure

    data = read_walk(walks["completed"])
    with style_context("journal-column"):
        fig = torque_figure(data)
        assert fig.axes[0].yaxis.label.get_fontsize() == PRESETS["journal-column"]["axes.labelsize"]
        fit_figure(fig)
        assert fig.get_size_inches()[0] == pytest.approx(3.5)
        assert all(len(line) < 70 for line in fig.axes[0].get_title().splitlines())  # wrapped to the width
    style_file = tmp_path / "mine.mplstyle"
    style_file.write_text("figure.figsize: 5, 3\nsavefig.dpi: 100\nfont.size: 9\n")
    with style_context(style_file):
        out = save_figure(torque_figure(data), tmp_path / "styled", ("png",))
    assert imread(out[0]).shape[1] == 500
    with style_context("ggplot"):
        assert isinstance(torque_figure(data), Figure)
    with pytest.raises(ConfigError, match="journal-column, journal-page"):
        report_walk(walks["completed"], out_dir=tmp_path, formats=PNG, style="no-such-style")
    bad = tmp_path / "bad.mplstyle"
    bad.write_text("no.such.key: 1\n")
    with pytest.raises(ConfigError, match="style file"):
        report_walk(walks["completed"], out_dir=tmp_path, formats=PNG, style=bad)


@pytest.mark.slow
def test_formats_png_only_everywhere(walks: dict[str, Path], tmp_path: Path) -> None:
    from walkctl.exceptions import ConfigError
    from walkctl.report import report_any
    from walkctl.report.walk import normalize_formats

    assert normalize_formats("both") == ("png", "pdf") and normalize_formats(("PNG", ".png")) == ("png",)
    with pytest.raises(ConfigError):
        normalize_formats(("svg",))
    with pytest.raises(ConfigError):
        normalize_formats(())
    written = report_any(walks["fell"], out_dir=tmp_path, formats=("png",))
    assert written and {p.suffix for p in written} == {".png", ".html"}
    assert not list(tmp_path.glob("*.pdf"))
    written = report_any(walks["fell"], out_dir=tmp_path / "s", formats="png")  # a string is one format
    assert {p.suffix for p in written} == {".png", ".html"}


def test_the_command_line_checks_formats_without_matplotlib() -> None:
    """``--format`` is checked, and a run without figures made, without importing matplotlib (issue 21)."""
    import subprocess
    import sys

    code = ("import sys; from walkctl.cli.main import _formats; from walkctl.report import report_any; "
            "assert _formats(None) == ('png',) and _formats(['both']) == ('png', 'pdf'); "
            "assert 'matplotlib' not in sys.modules, 'matplotlib imported'")
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.slow
def test_reference_file_report_png_only(tmp_path: Path) -> None:
    from walkctl.experiment import tune_trajectory
    from walkctl.report import report_any

    run = tune_trajectory(load_experiment(EXPERIMENT), tmp_path / "ref.h5", False)
    written = report_any(run.path, out_dir=tmp_path / "fig", formats=("png",))
    assert {p.name for p in written} >= {"ref_reference.png", "ref_reference_torque.png", "ref_mu.png"}
    assert {p.suffix for p in written} == {".png", ".html"}


def test_comparison_overlays_q_and_tau(walks: dict[str, Path], short_walk: Path) -> None:
    from walkctl.report.comparison import plot_positions_overlay, plot_torques_overlay, summarize

    walks_ = summarize([short_walk, walks["fell"], walks["no_impact"]])
    fig = plot_positions_overlay(walks_)
    axes = _panels(fig)
    assert len(axes) == 2  # q1 and q2, each on its own axes
    assert axes[0].get_ylabel() == "q1 (pivot) [rad]" and axes[1].get_ylabel() == "q2 (hip) [rad]"
    for j, ax in enumerate(axes):
        curves = [line for line in ax.lines if line.get_linestyle() == "-"]
        assert len(curves) == 3
        for line, w in zip(curves, walks_):
            np.testing.assert_allclose(line.get_ydata(), w.data.q[:, j])
    labels = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
    assert len(labels) == 3 and "[fell]" in labels[1] and "[no_impact]" in labels[2]
    fig = plot_torques_overlay(walks_)
    ax = _panels(fig)[0]
    assert ax.get_ylabel() == "hip [N m]"
    curves = [line for line in ax.lines if line.get_linestyle() == "-"]
    for line, w in zip(curves, walks_):
        np.testing.assert_allclose(line.get_ydata(), w.data.tau[:, 0])
