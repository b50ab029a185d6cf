"""The numbers of walkctl 0.1.0 still come out: every experiment's walk, and the Poincaré fixed points.

``tests/data/regression_0.1.0.json`` was recorded with walkctl 0.1.0 (commit 7e25c64, the hand-written
Acrobot and 4-link models) before the robots became tables.  Tolerances, and why:

* walks that complete: final state (plant and observer) and impact times to 10x the experiment's rtol,
  relative to their size; the LMI designs reuse the gain recorded then, because a new solve differs by the
  interior-point solver's tolerance (about 4e-5 relative in K, which moves the walk far more than rtol);
* falls: the same status and number of steps, and the fall time to 1e-6 s (measured: 1.4e-7 s; the walk is
  diverging there, so the event time is far more sensitive than a completed step);
* Poincaré: the fixed point to 1e-8, and the eigenvalues to 2e-5 (measured: at most 5.3e-6, for the
  6-D section with the reduced observer): they come from central-difference Jacobians whose entries carry
  the integration noise rtol/h ~ 1e-7, amplified by the eigenvalues' conditioning.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from walkctl.experiment import build, poincare_analysis, walk
from walkctl.io.experiment import load_experiment

from .conftest import ROOT

RECORDED = json.loads((ROOT / "tests" / "data" / "regression_0.1.0.json").read_text())
#: Poincaré analyses run here (the 8-D ones of the high-gain observer and the 4-link take minutes on the scipy
#: engine; their fixed points and eigenvalues agreed to 1.6e-9 and 6e-5 when measured, see the closing note)
POINCARE = ("acrobot_multi_step", "acrobot_pseudo_passive", "compass_gait_passive", "acrobot_reduced_observer")


def _load(name: str, overrides: list[str]):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return load_experiment(ROOT / "experiments" / f"{name}.yaml", overrides)


@pytest.mark.parametrize("name", sorted(RECORDED["walks"]))
def test_walk_gives_the_numbers_of_walkctl_010(name):
    rec = RECORDED["walks"][name]
    overrides = [f"controller.gain={json.dumps(rec['lmi_gain'])}"] if "lmi_gain" in rec else []
    loaded = _load(name, overrides)
    built = build(loaded)
    res = walk(loaded, built, steps=rec["steps"])
    assert (res.status, res.steps_completed) == (rec["status"], rec["steps_completed"]), res.message
    tol = 10 * rec["rtol"]
    if res.status == "completed":
        x_old = np.array(rec["x_final"])
        np.testing.assert_allclose(res.x_final, x_old, rtol=tol, atol=tol * max(1.0, float(np.max(np.abs(x_old)))))
        np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=tol, atol=tol)
    else:
        assert float(res.t[-1]) == pytest.approx(rec["t_end"], abs=1e-6)
        np.testing.assert_allclose(res.impacts.t, rec["impact_t"], rtol=tol, atol=tol)


@pytest.mark.parametrize("name", POINCARE)
def test_poincare_fixed_point_and_eigenvalues_of_walkctl_010(name):
    rec = RECORDED["poincare"][name]
    loaded = _load(name, [])
    result = poincare_analysis(loaded, build(loaded), workers=1)[0]
    assert result.converged, result.message
    np.testing.assert_allclose(result.fixed_point, rec["fixed_point"], rtol=0, atol=1e-8)
    old = np.array(rec["eigenvalues_re"]) + 1j * np.array(rec["eigenvalues_im"])
    order = lambda e: np.array(sorted(e, key=lambda z: (-round(abs(z), 6), z.imag)))  # noqa: E731
    np.testing.assert_allclose(order(result.eigenvalues), order(old), rtol=0, atol=2e-5)
