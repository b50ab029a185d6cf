"""Record the scipy engine's 20-step walks of every experiment, the reference of ``tests/test_compiled.py``.

The scipy engine takes minutes for some of these walks (the 5-link, the 4-link high-gain observer), too
long for the test suite, so its results are recorded here and the compiled engine is compared with them
at every test run.  Each experiment is walked at its own tolerances and at rtol 1e-12, atol 1e-13.
Re-record after a change to the scipy engine (its own regression test against walkctl 0.1.0 guards it):

    python tests/data/record_scipy_engine.py
"""

from __future__ import annotations

import dataclasses
import json
import platform
import sys
import warnings
from pathlib import Path

import numpy as np
import scipy

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data" / "scipy_engine_20_steps.json"
STEPS = 20
TIGHT = {"rtol": 1e-12, "atol": 1e-13}


def walk(name: str, tight: bool) -> dict:
    from walkctl.experiment import build
    from walkctl.experiment.run import initial_state, push_events, simulation_options, start_time
    from walkctl.io.experiment import load_experiment
    from walkctl.simulation import simulate_walk

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml")
    built = build(loaded)
    opts = dataclasses.replace(simulation_options(loaded, built, STEPS), engine="scipy",
                               **(TIGHT if tight else {}))
    q0, qd0 = initial_state(loaded, built)
    res = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                        t_start=start_time(loaded, built.reference), pushes=push_events(loaded, built.reference),
                        observer=built.observer)
    return {"status": res.status, "message": res.message, "steps_completed": res.steps_completed, "impact_t": res.impacts.t.tolist(),
            "t_end": float(res.t[-1]), "x_final": np.asarray(res.x_final).tolist(), "nfev": res.nfev,
            "rtol": opts.rtol, "atol": opts.atol}


def main() -> None:
    names = sys.argv[1:] or sorted(p.stem for p in (ROOT / "experiments").glob("*.yaml"))
    data = json.loads(OUT.read_text()) if OUT.exists() else {}
    data["about"] = {"steps": STEPS, "tight": TIGHT, "python": platform.python_version(), "scipy": scipy.__version__,
                     "numpy": np.__version__, "machine": platform.machine()}
    for name in names:
        data.setdefault("walks", {})[name] = {"default": walk(name, False), "tight": walk(name, True)}
        print(name, data["walks"][name]["default"]["status"], flush=True)
        OUT.write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main()
