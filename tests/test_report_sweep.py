"""Figures of sweeps: heat maps, basin, Monte Carlo curves, failures, summary; and ``report_any``.

The sweep files are made with the library on short walks (two steps, a
handful of runs), so the whole module runs in well under a minute.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from matplotlib.image import imread
from scipy.stats import t as student_t

from walkctl.exceptions import ConfigError, ResultFileError
from walkctl.experiment import run_simulation
from walkctl.io import units as U
from walkctl.io.experiment import load_experiment
from walkctl.report import read_sweep, report_any, report_sweep
from walkctl.report import sweep as S
from walkctl.studies.sweep import load_sweep, run_sweep
from walkctl.studies.sweep_runner import RunRecord
from walkctl.studies.sweep_store import write_sweep

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_report_writes_the_figures_that_apply[grid-figures0]',
})


ROOT = Path(__file__).resolve().parents[1]
MULTI_STEP = ROOT / "experiments" / "acrobot_multi_step.yaml"
GRID_FIGURES = ("heatmaps", "basin", "failures", "summary")
MC_FIGURES = ("monte_carlo", "failures", "summary")
CURVE_FIGURES = ("curves", "failures", "summary")
WALK_FIGURES = ("positions_velocities", "torque", "stick_figures", "summary", "phase", "mu_polytopes", "mu",
                "mu_derivatives")


def _sweep_file(directory: Path, name: str, body: dict) -> Path:
    path = directory / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"name": name, "base": str(MULTI_STEP), **body}, sort_keys=False))
    return path


def _run(sweep_path: Path, out: Path, limit: int | None = None) -> Path:
    outcome = run_sweep(load_sweep(sweep_path), output=out, limit=limit, fresh=True, progress=False, workers=1)
    return outcome.path


def _pending_copy(source: Path, sweep_path: Path, out: Path, keep: int) -> Path:
    """Rewrite a finished sweep with only its first ``keep`` records: the other runs are ``pending``."""
    data = read_sweep(source)
    records = {i: RunRecord(i, str(data.status[i]), data.message[i],
                            dict(zip(data.metric_names, map(float, data.metrics[i]))), float(data.wall_time[i]))
               for i in range(keep)}
    sweep = load_sweep(sweep_path)
    write_sweep(out, sweep, sweep.runs(), records, {}, str(data.attrs["base_config"]))
    return out


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Sweep files: full 3 x 2 grid, shortened 12 x 9 grid, grid with pending runs, Monte Carlo, all errors; a walk."""
    d = tmp_path_factory.mktemp("sweeps")
    grid_yaml = _sweep_file(d, "small_grid", {
        "description": "Torque limit against initial velocity error, 3 x 2 grid, 2 steps.",
        # judged but not stopped: the figures' subject is walked / fell / pending, not the friction cone (at
        # mu = 0.6 each of these 2-step walks slips at some sample)
        "overrides": ["simulation.steps=2", "saturation={kind: clip, tau_max: 20.0}", "simulation.stop_on=[]"],
        "axes": [{"path": "saturation.tau_max", "grid": {"start": 2.0, "stop": 24.0, "num": 3}},
                 {"path": "simulation.initial_error.velocity", "grid": {"start": -0.2, "stop": 0.2, "num": 2}}],
        "metrics": ["steps_walked", "walked", "peak_torque", "rms_tracking_error"]})
    mc = yaml.safe_load((ROOT / "experiments/sweeps/mass_mismatch_analytical.yaml").read_text(encoding="utf-8"))
    mc.update(base=str(MULTI_STEP), overrides=["simulation.steps=2"])
    mc_yaml = d / "mass_mismatch.yaml"
    mc_yaml.write_text(yaml.safe_dump(mc, sort_keys=False))
    error_yaml = _sweep_file(d, "all_error", {
        "overrides": ["simulation.steps=2"], "axes": [{"path": "trajectory.step_length", "values": [2.5, 3.0]}],
        "metrics": ["steps_walked", "walked", "peak_torque"]})
    grid = _run(grid_yaml, d / "grid.h5")
    walk = run_simulation(load_experiment(ROOT / "experiments/acrobot_pseudo_passive.yaml"), output=d / "walk.h5",
                          steps=1)
    return {
        "grid": grid,
        "limited": _run(ROOT / "experiments/sweeps/torque_limit_vs_error.yaml", d / "limited.h5", limit=6),
        "pending": _pending_copy(grid, grid_yaml, d / "pending.h5", keep=4),
        "mc": _run(mc_yaml, d / "mc.h5", limit=6),
        "error": _run(error_yaml, d / "error.h5"),
        "walk": walk.path,
    }


@pytest.fixture(scope="module")
def reports(files: dict[str, Path], tmp_path_factory: pytest.TempPathFactory) -> dict[str, list[Path]]:
    """``report_sweep`` of every sweep file, each into its own directory."""
    out = {}
    for name in ("grid", "limited", "pending", "mc", "error"):
        out[name] = report_sweep(files[name], out_dir=tmp_path_factory.mktemp(f"report_{name}"), formats=PNG)
    return out


#: PNG only but for one report (``test_report_any_dispatches``): PDF takes as long again
PNG = ("png",)


def _expected(path: Path, out_dir: Path, names: tuple[str, ...], formats: tuple[str, ...] = PNG) -> set[Path]:
    return ({out_dir / f"{path.stem}_{n}.{ext}" for n in names for ext in formats}
            | {out_dir / f"{path.stem}_failures.txt", out_dir / f"{path.stem}.html"})


def _check_png(path: Path) -> None:
    assert path.stat().st_size > 10_000, path
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200
    rgb = (img[..., :3] * 255).astype(np.uint32)
    colors = np.unique((rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2])
    assert colors.size > 10, f"{path} looks blank"


def _color_fraction(path: Path, color: tuple[int, int, int]) -> float:
    """Fraction of the pixels of a PNG that have exactly ``color``."""
    rgb = (imread(path)[..., :3] * 255).round().astype(int)
    return float(np.all(rgb == np.array(color), axis=-1).mean())


def _hex_rgb(color: str) -> tuple[int, int, int]:
    return tuple(int(color[i:i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]


@pytest.mark.parametrize("name, figures", [("grid", GRID_FIGURES), ("limited", GRID_FIGURES),
                                           ("pending", GRID_FIGURES), ("mc", MC_FIGURES),
                                           ("error", CURVE_FIGURES)])
def test_report_writes_the_figures_that_apply(files: dict[str, Path], reports: dict[str, list[Path]], name: str,
                                              figures: tuple[str, ...]) -> None:
    written = reports[name]
    out_dir = written[0].parent
    assert set(written) == _expected(files[name], out_dir, figures)
    assert len(written) == len(set(written))
    for p in written:
        assert p.is_file()
        if p.suffix == ".png":
            _check_png(p)
        elif p.suffix == ".pdf":
            assert p.read_bytes()[:5] == b"%PDF-"


def test_report_defaults_next_to_the_sweep_file(files: dict[str, Path]) -> None:
    written = report_sweep(str(files["error"]), formats=PNG)
    assert {p.parent for p in written} == {files["error"].parent}
    assert files["error"].parent / "error_curves.png" in written


def test_read_sweep(files: dict[str, Path]) -> None:
    grid = read_sweep(files["grid"])
    assert grid.name == "small_grid" and grid.is_2d_grid and not grid.random_axes
    assert grid.n_runs == grid.n_combinations == 6 and grid.complete
    assert [a.path for a in grid.axes] == ["saturation.tau_max", "simulation.initial_error.velocity"]
    assert grid.metrics.shape == (6, 4) and sum(grid.counts.values()) == 6
    np.testing.assert_array_equal(grid.walked, grid.metric("walked") == 1)

    pending = read_sweep(files["pending"])
    assert not pending.complete and pending.counts["pending"] == 2
    assert pending.ran.tolist() == [True] * 4 + [False] * 2

    limited = read_sweep(files["limited"])
    assert limited.n_runs == 6 and limited.n_combinations == 12 * 9

    mc = read_sweep(files["mc"])
    assert mc.random_axes == [0] and not mc.is_2d_grid and not mc.is_1d_grid
    with pytest.raises(ResultFileError):
        read_sweep(files["walk"])


def test_grid_cells_follow_product_order(files: dict[str, Path]) -> None:
    data = read_sweep(files["grid"])
    cells = S.grid_cells(data, np.arange(data.n_runs, dtype=float))
    assert cells.shape == (2, 3)  # (len(axis 1), len(axis 0))
    x, y = data.axes[0].values, data.axes[1].values
    for i, (p0, p1) in enumerate(data.params):
        assert cells[int(np.flatnonzero(y == p1)[0]), int(np.flatnonzero(x == p0)[0])] == i
    limited = read_sweep(files["limited"])
    filled = np.isfinite(S.grid_cells(limited, limited.metric("steps_walked")))
    assert filled.sum() == 6 and filled[:6, 0].all()  # the first six runs: tau_max = 2, first six velocities


def test_basin_shows_walked_fell_and_pending(files: dict[str, Path], reports: dict[str, list[Path]]) -> None:
    walked, fell = _hex_rgb(S.WALKED_COLOR), _hex_rgb(S.FELL_COLOR)
    pending = (round(255 * float(S.PENDING_COLOR)),) * 3
    grid = read_sweep(files["grid"])
    assert grid.walked.any() and not grid.walked.all()
    grid_png = next(p for p in reports["grid"] if p.name.endswith("_basin.png"))
    assert _color_fraction(grid_png, walked) > 0.02 and _color_fraction(grid_png, fell) > 0.02
    assert _color_fraction(grid_png, pending) < 0.001
    pending_png = next(p for p in reports["pending"] if p.name.endswith("_basin.png"))
    assert _color_fraction(pending_png, pending) > 0.05  # 2 of 6 cells


def test_failure_table_lists_every_status(files: dict[str, Path], reports: dict[str, list[Path]]) -> None:
    for name in ("grid", "pending", "mc", "error"):
        data = read_sweep(files[name])
        txt = next(p for p in reports[name] if p.suffix == ".txt").read_text()
        for status, count in data.counts.items():
            assert any(line.split() == [status, str(count), f"{100 * count / data.n_runs:.1f}", "%"]
                       for line in txt.splitlines()), (status, txt)
    error_txt = next(p for p in reports["error"] if p.suffix == ".txt").read_text()
    assert "error (2 runs)" in error_txt
    assert "      2  ConfigError: acrobot_multi_step.yaml: field 'trajectory.step_length': step length # m" in error_txt
    limited_txt = next(p for p in reports["limited"] if p.suffix == ".txt").read_text()
    assert "6 runs written of 108 combinations" in limited_txt


def test_summary_lines(files: dict[str, Path]) -> None:
    mc = "\n".join(S.summary_lines(read_sweep(files["mc"])))
    assert "sweep            mass_mismatch_analytical" in mc
    assert "10 % leg-mass mismatch" in mc
    assert "uniform in [4.5, 5.5], 200 samples" in mc
    assert "fraction walked" in mc and "seed             2026" in mc
    for name in ("rms_torque", "cost_of_transport"):
        assert any(line.split()[:2] == [name, "6"] for line in mc.splitlines() if line.strip())
    pending = "\n".join(S.summary_lines(read_sweep(files["pending"])))
    assert "complete         NO" in pending and "pending 2" in pending
    error = S.summary_lines(read_sweep(files["error"]))
    assert "  fraction walked  0 of 2 = 0.0 %" in error
    assert any(line.split() == ["peak_torque", "0", "-", "-", "-", "-"] for line in error)


def test_message_pattern_groups_numbers() -> None:
    a = S.message_pattern("step 3: hip below 0.5 m at t = 0.97 s after the last impact")
    b = S.message_pattern("step 4: hip below 0.5 m at t = 1.2e-3 s after the last impact")
    assert a == b == "step #: hip below # m at t = # s after the last impact"
    assert S.message_pattern("ValueError: q1 = -0.25\nTraceback (most recent call last)") == "ValueError: q1 = #"
    assert S.message_pattern("") == ""
    lines = S.failure_lines(["fell", "fell", "completed", "pending"],
                            ["step 3: hip below 0.5 m", "step 14: hip below 0.5 m", "walked 2 steps", ""])
    assert "      2  step #: hip below # m" in lines
    long = S.failure_lines(["error"], ["x" * 300])
    assert max(len(line) for line in long) < S.MESSAGE_WIDTH + 10


def test_binned_mean() -> None:
    x = np.arange(20, dtype=float)
    y = np.where(x < 10, 1.0, 3.0) + np.tile([0.1, -0.1], 10)
    b = S.binned_mean(x, y, n_bins=2)
    np.testing.assert_allclose(b.x, [4.5, 14.5])
    np.testing.assert_allclose(b.mean, [1.0, 3.0])
    # Student t with n - 1 = 9 degrees of freedom (2.262), not the normal 1.96
    np.testing.assert_allclose(b.half_width, student_t.ppf(0.975, 9) * np.std(y[:10], ddof=1) / np.sqrt(10))
    assert b.count.tolist() == [10, 10]
    # NaNs are dropped; with 3 finite values there is one bin of 3 (bins of < 2 are skipped)
    b = S.binned_mean(np.array([0.0, 1.0, 2.0, 3.0]), np.array([1.0, np.nan, 2.0, 3.0]))
    assert b.count.tolist() == [3]
    assert S.binned_mean(np.array([1.0]), np.array([1.0])).x.size == 0


@pytest.mark.slow
def test_report_any_dispatches(files: dict[str, Path], tmp_path: Path) -> None:
    sweep_out = report_any(files["grid"], out_dir=tmp_path / "sweep")  # the default format: PNG
    assert set(sweep_out) == _expected(files["grid"], tmp_path / "sweep", GRID_FIGURES, ("png",))
    walk_out = report_any(files["walk"], out_dir=tmp_path / "walk", formats=PNG)
    assert {p.name for p in walk_out} == {f"walk_{n}.png" for n in WALK_FIGURES} | {"walk.html"}
    with h5py.File(files["walk"], "r") as f:
        assert f.attrs.get("kind") != "sweep"
    with pytest.raises(ResultFileError):
        report_any(tmp_path / "missing.h5")
    with pytest.raises(ResultFileError):
        report_sweep(files["walk"])


def test_report_of_a_sweep_without_runs_or_metrics(tmp_path: Path) -> None:
    """A hand-made degenerate file (no metrics, one pending run) still gives the failures and the summary."""
    path = tmp_path / "empty.h5"
    with h5py.File(path, "w") as f:
        f.attrs.update({"kind": "sweep", "sweep": "name: empty\n", "combine": "zip", "seed": 0, "metrics": "[]",
                        "axes": json.dumps([{"path": "a.b", "values": ["x"]}, {"path": "c", "values": [1]}]),
                        "complete": False, "counts": '{"pending": 1}', "status": "incomplete", "message": ""})
        f.create_dataset("axes/axis_0", data=np.array(['"x"'], dtype=h5py.string_dtype())).attrs["path"] = "a.b"
        f.create_dataset("axes/axis_1", data=np.array([1.0])).attrs["path"] = "c"
        f.create_dataset("runs/params", data=np.array([[np.nan, 1.0]]))
        f.create_dataset("runs/params_json", data=np.array(['["x", 1]'], dtype=h5py.string_dtype()))
        f.create_dataset("runs/metrics", data=np.zeros((1, 0))).attrs["names"] = "[]"
        f.create_dataset("runs/status", data=np.array(["pending"], dtype=h5py.string_dtype()))
        f.create_dataset("runs/message", data=np.array([""], dtype=h5py.string_dtype()))
        f.create_dataset("runs/wall_time", data=np.array([np.nan]))
    written = report_any(path, formats="both")
    assert {p.name for p in written} == {"empty.html", "empty_failures.png", "empty_failures.pdf", "empty_failures.txt",
                                         "empty_summary.png", "empty_summary.pdf"}
    assert "pending" in (tmp_path / "empty_failures.txt").read_text()


# --------------------------------------------------------------------------- Student t, units, formats, style


def test_binned_mean_small_bins_use_the_t_quantile() -> None:
    """Two runs per bin: the 95 % band is t_{0.975, 1} = 12.71 standard errors wide, not 1.96."""
    x = np.arange(6, dtype=float)
    y = np.array([1.0, 2.0, 5.0, 5.5, 0.0, 4.0])
    b = S.binned_mean(x, y, n_bins=3)
    assert b.count.tolist() == [2, 2, 2]
    se = np.array([np.std(y[i:i + 2], ddof=1) / np.sqrt(2) for i in (0, 2, 4)])
    np.testing.assert_allclose(b.half_width, 12.7062047 * se, rtol=1e-6)
    assert S.t_quantile(2) == pytest.approx(12.7062047, rel=1e-6)
    assert S.t_quantile(10_000) == pytest.approx(1.96, abs=1e-3)  # the normal limit
    assert math.isnan(S.t_quantile(1))


def test_monte_carlo_legend_names_student_t(files: dict[str, Path]) -> None:
    fig = S.monte_carlo_figure(read_sweep(files["mc"]))
    labels = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
    assert any("Student t" in t and "t_{0.975" in t for t in labels), labels
    assert not any("1.96" in t for t in labels)


def test_path_units_from_the_schema() -> None:
    base = load_experiment(MULTI_STEP).config.model_dump(mode="json")
    expected = {"saturation.tau_max": "N m", "simulation.initial_error.velocity": "1",
                "simulation.initial_error.offsets.q_pivot": "rad", "simulation.initial_error.offsets.qd_pivot": "rad/s",
                "plant.segments.stance_leg.mass": "kg", "trajectory.step_length": "m", "controller.theta": "1/s",
                "observer.theta": "1/s", "observer.sensors.q_hip.noise_std": "rad", "robot.slope": "rad"}
    for path, unit in expected.items():
        assert U.path_unit(path, base) == unit, path
        assert U.path_unit(path) == unit, path  # without the base: any plugin that has the field
    for unknown in ("simulation.steps", "a.b", "c", "controller.gains", "nosuchsection.field"):
        assert U.path_unit(unknown, base) is None, unknown
    assert U.with_unit("x", None) == "x" and U.with_unit("x", "kg") == "x [kg]"
    assert U.description_unit("RMS applied torque over the walk [N m]") == "N m"
    assert U.description_unit("1 if every step was walked, else 0") is None


def test_sweep_axes_carry_units(files: dict[str, Path]) -> None:
    grid = read_sweep(files["grid"])
    for fig in (S.heatmaps_figure(grid), S.basin_figure(grid)):
        ax = fig.axes[0]
        assert ax.get_xlabel() == "saturation.tau_max [N m]"
        assert ax.get_ylabel() == "simulation.initial_error.velocity [1]"
    mc = read_sweep(files["mc"])
    fig = S.monte_carlo_figure(mc)
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.get_xlabel()]
    assert {ax.get_xlabel() for ax in panels} == {"plant.segments.stance_leg.mass [kg]"}
    ylabels = {ax.get_ylabel() for ax in panels}
    assert "rms_torque [N m]" in ylabels
    assert any(label.startswith("steps_walked") and "[" not in label for label in ylabels)  # no unit: none shown
    curves = S.curves_figure(read_sweep(files["error"]))
    assert curves.axes[0].get_xlabel() == "trajectory.step_length [m]"


@pytest.mark.slow
def test_report_any_png_only_writes_png_everywhere(files: dict[str, Path], tmp_path: Path) -> None:
    for name in ("mc", "walk"):
        written = report_any(files[name], out_dir=tmp_path / name, formats=("png",))
        assert written and {p.suffix for p in written} <= {".png", ".txt", ".html"}
        assert not list((tmp_path / name).glob("*.pdf"))
    assert {p.suffix for p in report_any(files["error"], out_dir=tmp_path / "s", formats="png")} == {".png", ".txt", ".html"}
    with pytest.raises(ConfigError, match="accepted are png, pdf"):
        report_any(files["grid"], out_dir=tmp_path / "bad", formats=("svg",))
    assert not (tmp_path / "bad").exists()


def test_sweep_report_in_a_journal_style(files: dict[str, Path], tmp_path: Path) -> None:
    written = report_sweep(files["error"], out_dir=tmp_path, formats=PNG, style="journal-page")
    curves = next(p for p in written if p.name.endswith("_curves.png"))
    assert imread(curves).shape[1] == 7 * 300  # 7 in at the preset's 300 dpi
    pages = [p for p in written if p.name.endswith(("_failures.png", "_summary.png"))]
    assert len(pages) == 2 and all(imread(p).shape[1] == 11 * 300 for p in pages)  # pages of text keep their size
