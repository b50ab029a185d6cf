"""The limit cycle on every walk's page (walkctl.report.phase): the fitted per-step rate, the Poincaré result of
the same configuration, and "too short" below 20 steps."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from walkctl.report.phase import MIN_STEPS, fitted_rate, walk_convergence


def _walk(states: np.ndarray) -> SimpleNamespace:
    n = states.shape[1] // 2
    return SimpleNamespace(impacts={"t": np.arange(len(states), dtype=float), "q_plus": states[:, :n],
                                    "qd_plus": states[:, n:]}, poincare=None)


def _geometric(rate: float, steps: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    fixed, direction = rng.normal(size=4), rng.normal(size=4)
    return fixed + np.outer(rate ** np.arange(steps), direction)


@pytest.mark.parametrize("rate", [0.3, 0.8, 1.05, 1.3])
def test_the_fitted_rate_is_the_sequences(rate: float) -> None:
    assert fitted_rate(_geometric(rate, 30)) == pytest.approx(rate, rel=1e-5)  # round-off near the noise floor


def test_a_diverging_walk_does_not_converge() -> None:
    # the distance to the last state shrinks for a diverging walk too (the last is the farthest); the
    # consecutive distances do not
    states = _geometric(1.147, 25)  # the three-link's spectral radius (issue 27)
    to_last = np.linalg.norm(states - states[-1], axis=1)
    assert to_last[0] > to_last[-2]
    verdict = walk_convergence(_walk(states))
    assert verdict.converges is False and verdict.rate == pytest.approx(1.147)
    assert verdict.text.startswith("does not converge: fitted per-step rate 1.147") and "not below 1" in verdict.text


def test_converging_and_too_short() -> None:
    verdict = walk_convergence(_walk(_geometric(0.5, MIN_STEPS)))
    assert verdict.converges is True and verdict.source == "fit" and "over 20 steps (below 1)" in verdict.text
    short = walk_convergence(_walk(_geometric(0.5, MIN_STEPS - 1)))
    assert short.converges is None and short.text == "too short to judge convergence (19 steps)"
    assert walk_convergence(_walk(_geometric(0.5, 1))).text == "too short to judge convergence (1 step)"
    exact = walk_convergence(_walk(np.tile(np.arange(4.0), (25, 1))))
    assert exact.converges is True and "numerical precision" in exact.text


def test_a_poincare_result_decides() -> None:
    p = SimpleNamespace(converged=True, stable=False, spectral_radius=1.147, message="", section="time")
    verdict = walk_convergence(_walk(_geometric(0.5, 30)), (p, "x_poincare.h5"))
    assert verdict.converges is False and verdict.source == "poincare" and "1.147 (x_poincare.h5)" in verdict.text


@pytest.mark.slow
def test_the_page_and_the_figure_of_a_short_walk(tmp_path: Path) -> None:
    import walkctl
    from walkctl.report import report_any

    walk = walkctl.simulate(Path(__file__).resolve().parents[1] / "experiments" / "acrobot_multi_step.yaml",
                            steps=3, output=tmp_path / "w.h5")
    fig = walk.figure("phase")
    assert "too short to judge convergence (3 steps)" in fig.get_suptitle()
    assert len(fig.axes[0].collections) >= 2  # the walk and its post-impact states
    page = [p for p in report_any(tmp_path / "w.h5", formats=("png",)) if p.suffix == ".html"][0].read_text()
    assert "Limit cycle: too short to judge convergence (3 steps)" in page and "w_phase.png" not in page
    assert (tmp_path / "w_phase.png").is_file()
