"""Record the scipy engine's 20-step walks of every experiment, the reference of ``tests/test_compiled.py``.

The scipy engine takes minutes for some of these walks (the 5-link, the 4-link high-gain observer), too
long for the test suite, so its results are recorded here and the compiled engine is compared with them
at every test run.  Each experiment is walked at its own tolerances and at rtol 1e-12, atol 1e-13.
Re-record after a change to the scipy engine (its own regression test against walkctl 0.1.0 guards it) or to
what the experiments build:

    python tests/data/record_scipy_engine.py [NAME ...]

How a record was made is in its ``about`` (the machine: CPU model, the BLAS kernels in use, the versions) and
per experiment in ``overrides``: a design whose result is not reproducible to rounding across machines is
recorded and replayed, so that the comparison is of the engines, not of the designs.  That is the LMI of
(5.14): it minimises the gain bound kappa, and the interior-point solver's answer on the optimal face
depends on the BLAS kernels (K differs by 1.9e-8 relative between numpy's SkylakeX and Haswell kernels on
chapter5_lmi_box, 1.4e-7 on acrobot_reduced_observer_thesis_gains, and the walks' impact times by up to
5.7e-8 s at rtol 1e-12); ``overrides`` holds its ``controller.gain``.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data" / "scipy_engine_20_steps.json"
STEPS = 20
TIGHT = {"rtol": 1e-12, "atol": 1e-13}


def machine() -> dict:
    """The steps and tolerances of the record, and the recording machine (:func:`walkctl.numerics.machine.machine`:
    the CPU, the BLAS kernels in use and the versions)."""
    from walkctl.numerics.machine import machine as machine_record

    return {"steps": STEPS, "tight": TIGHT, **machine_record()}


def replayed_design(built) -> list[str]:
    """Overrides that pin a design the solver does not reproduce to rounding: the LMI gain (module docstring)."""
    design = getattr(built.controller, "design", None)
    gain = getattr(design, "gain", None)
    return [f"controller.gain={json.dumps(np.asarray(gain, dtype=float).tolist())}"] if gain is not None else []


def walk(name: str, tight: bool, overrides: list[str]) -> dict:
    from walkctl.experiment import build
    from walkctl.experiment.run import initial_state, push_events, simulation_options, start_time
    from walkctl.io.experiment import load_experiment
    from walkctl.simulation import simulate_walk

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml", overrides)
    built = build(loaded)
    opts = dataclasses.replace(simulation_options(loaded, built, STEPS), engine="scipy",
                               **(TIGHT if tight else {}))
    q0, qd0 = initial_state(loaded, built)
    res = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                        t_start=start_time(loaded, built.reference), pushes=push_events(loaded, built.reference),
                        observer=built.observer)
    return {"status": res.status, "message": res.message, "steps_completed": res.steps_completed,
            "impact_t": res.impacts.t.tolist(), "t_end": float(res.t[-1]), "x_final": np.asarray(res.x_final).tolist(),
            "nfev": res.nfev, "rtol": opts.rtol, "atol": opts.atol}


def overrides_of(name: str) -> list[str]:
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return replayed_design(build(load_experiment(ROOT / "experiments" / f"{name}.yaml")))


def main() -> None:
    names = sys.argv[1:] or sorted(p.stem for p in (ROOT / "experiments").glob("*.yaml"))
    data = json.loads(OUT.read_text()) if OUT.exists() else {}
    data["about"] = {"steps": STEPS, "tight": TIGHT, "how": "tests/data/record_scipy_engine.py; each walk's about "
                     "names the machine, the BLAS kernels and the versions it was recorded with"}
    for name in names:
        overrides = overrides_of(name)
        data.setdefault("walks", {})[name] = {"overrides": overrides, "about": machine(),
                                              "default": walk(name, False, overrides),
                                              "tight": walk(name, True, overrides)}
        print(name, data["walks"][name]["default"]["status"], flush=True)
        OUT.write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main()
