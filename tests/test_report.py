"""Figures of a walk: every PNG and PDF is written, also for partial walks."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import h5py
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread

from walkctl.experiment import run_simulation
from walkctl.exceptions import ResultFileError
from walkctl.io.experiment import load_experiment
from walkctl.report import read_walk, report_walk
from walkctl.report import figures as F

EXPERIMENT = Path(__file__).parents[1] / "experiments" / "acrobot_pseudo_passive.yaml"
FIGURES = ("positions_velocities", "torque", "stick_figures", "summary")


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


def _expected(path: Path, out_dir: Path | None = None) -> set[Path]:
    out_dir = out_dir or path.parent
    return {out_dir / f"{path.stem}_{name}.{ext}" for name in FIGURES for ext in ("png", "pdf")}


def _check_png(path: Path) -> None:
    assert path.stat().st_size > 10_000, path
    img = imread(path)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 200
    rgb = (img[..., :3] * 255).astype(np.uint32)
    colors = np.unique((rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2])
    assert colors.size > 10, f"{path} looks blank"


@pytest.mark.parametrize("kind", ["completed", "fell", "no_impact"])
def test_report_writes_every_figure(walks: dict[str, Path], kind: str, tmp_path: Path) -> None:
    path = walks[kind]
    written = report_walk(path, out_dir=tmp_path)
    assert set(written) == _expected(path, tmp_path)
    assert len(written) == len(set(written)) == 2 * len(FIGURES)
    for p in written:
        assert p.is_file()
        if p.suffix == ".png":
            _check_png(p)
        else:
            assert p.read_bytes()[:5] == b"%PDF-"


def test_report_defaults_next_to_result_file(walks: dict[str, Path]) -> None:
    written = report_walk(str(walks["completed"]))
    assert set(written) == _expected(walks["completed"])


def test_read_walk_partial_data(walks: dict[str, Path]) -> None:
    data = read_walk(walks["no_impact"])
    assert data.status == "no_impact"
    assert data.impacts["q_minus"].shape == (0, 2)
    assert data.leg_length == pytest.approx(1.0)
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


def test_step_origins_accumulate_swing_foot() -> None:
    q_minus = np.array([[0.2, np.pi - 0.4], [0.1, np.pi - 0.2]])
    origins = F.step_origins(q_minus, leg_length=1.0)
    # swing foot x = sin q1 + sin(q1 + q2) = 2 sin q1 for a symmetric posture
    np.testing.assert_allclose(origins[:, 0], [0.0, 2 * np.sin(0.2), 2 * np.sin(0.2) + 2 * np.sin(0.1)])
    np.testing.assert_allclose(origins[:, 1], 0.0, atol=1e-12)
    assert F.step_origins(np.zeros((0, 2))).shape == (1, 2)


def test_plot_helpers_accept_empty_impacts() -> None:
    t = np.linspace(0, 1, 51)
    q = np.column_stack((0.1 * t, np.pi + 0.1 * t))
    fig = F.plot_stick_figures(t, q, np.zeros(t.size, dtype=int), np.zeros((0, 2)))
    assert isinstance(fig, Figure)
    fig = F.plot_summary(["x"], np.zeros(0), np.zeros((0, 4)), np.zeros((0, 4)), t, t, np.zeros(t.size, int))
    assert isinstance(fig, Figure)


def test_saturation_label() -> None:
    assert F.saturation_label({"kind": "clip", "tau_max": 20.0}) == "with saturation ±20 N m"
    assert F.saturation_label({"kind": "none"}) == "without saturation"
    assert F.saturation_label(None) == "without saturation"
    assert F.saturation_limit({"kind": "none"}) is None
