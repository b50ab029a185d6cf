"""Measure how far the compiled engine's 20-step walks move from the record when the CPU changes.

The tolerances of ``tests/test_compiled.py`` are derived from what this prints.  A machine cannot run
another CPU, but numpy's and scipy's OpenBLAS pick their kernels by ``OPENBLAS_CORETYPE`` and numba its
instruction set by ``NUMBA_CPU_NAME``, which is what changes between x86-64 CPUs (an AMD EPYC runs the
Haswell/Zen kernels).  For each setting it runs, in a fresh process, the build and the compiled walk of every
recorded experiment (``tests/data/scipy_engine_20_steps.json``, with its replayed ``overrides``) at the
record's rtol 1e-12 and prints the largest difference of the impact times and the end time from the
record, and of the final state relative to its size:

    python tests/data/measure_cpu_spread.py [--write] [--only NAME,...] [SETTING ...]   # e.g. OPENBLAS_CORETYPE=Haswell

``--write`` stores the largest difference per experiment in the record as ``cpu_spread``; with ``--only`` just
those experiments are walked and their entries replaced, the others kept.

Kernels a CPU cannot run (SkylakeX without AVX-512) fall back inside OpenBLAS; the settings that took are
printed from threadpoolctl.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RECORD = ROOT / "tests" / "data" / "scipy_engine_20_steps.json"
SETTINGS = ["", "OPENBLAS_CORETYPE=Prescott", "OPENBLAS_CORETYPE=Nehalem", "OPENBLAS_CORETYPE=Sandybridge",
            "OPENBLAS_CORETYPE=Haswell", "OPENBLAS_CORETYPE=Zen", "OPENBLAS_CORETYPE=SkylakeX",
            "NUMBA_CPU_NAME=generic"]


def walks() -> None:
    """In the child: every recorded experiment's tight compiled walk, as JSON on stdout."""
    import dataclasses
    import warnings

    import numpy as np
    from threadpoolctl import threadpool_info

    from walkctl.experiment import build
    from walkctl.experiment.run import initial_state, push_events, simulation_options, start_time
    from walkctl.io.experiment import load_experiment
    from walkctl.simulation import simulate_walk

    record = json.loads(RECORD.read_text())
    only = [n for n in os.environ.get("WALKCTL_SPREAD_ONLY", "").split(",") if n]
    out: dict = {"blas": sorted({str(i.get("architecture")) for i in threadpool_info() if i.get("user_api") == "blas"})}
    for name, rec in sorted(record["walks"].items()):
        if only and name not in only:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml", rec.get("overrides", []))
        built = build(loaded)
        tight = rec["tight"]
        opts = dataclasses.replace(simulation_options(loaded, built, record["about"]["steps"]), engine="compiled",
                                   rtol=tight["rtol"], atol=tight["atol"])
        q0, qd0 = initial_state(loaded, built)
        res = simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                            t_start=start_time(loaded, built.reference), pushes=push_events(loaded, built.reference),
                            observer=built.observer)
        same = (res.status, res.steps_completed) == (tight["status"], tight["steps_completed"])
        row = {"same_outcome": same, "status": res.status}
        if same and tight["status"] != "integration_failed":
            row["impact_t"] = float(np.max(np.abs(res.impacts.t - tight["impact_t"]), initial=0.0))
            row["t_end"] = abs(float(res.t[-1]) - tight["t_end"])
            if res.status == "completed":
                x = np.array(tight["x_final"])
                row["x_final"] = float(np.max(np.abs(res.x_final - x)) / max(1.0, float(np.abs(x).max())))
        out[name] = row
    print(json.dumps(out))


def main() -> None:
    """Print the differences per setting; with ``--write``, store the largest per experiment in the record
    (``cpu_spread``), which ``tests/test_compiled.py`` derives its tolerances from."""
    args = sys.argv[1:]
    write = "--write" in args
    only = ""
    if "--only" in args:
        i = args.index("--only")
        only = args[i + 1]
        del args[i:i + 2]
    settings = [a for a in args if a != "--write"] or SETTINGS
    worst: dict[str, float] = {}
    per_walk: dict[str, dict[str, float]] = {}
    for setting in settings:
        env = dict(os.environ, WALKCTL_SPREAD_ONLY=only)
        if setting:
            key, value = setting.split("=", 1)
            env[key] = value
        done = subprocess.run([sys.executable, __file__, "--child"], env=env, capture_output=True, text=True,
                              check=True)
        rows = json.loads(done.stdout.splitlines()[-1])
        blas = rows.pop("blas")
        print(f"== {setting or 'machine defaults'} (BLAS kernels {', '.join(blas)})")
        for name, row in rows.items():
            if not row["same_outcome"]:
                print(f"  {name}: OUTCOME DIFFERS ({row['status']})")
                continue
            parts = [f"{k} {row[k]:.2g}" for k in ("impact_t", "t_end", "x_final") if k in row]
            print(f"  {name}: {', '.join(parts) or row['status']}")
            for k in ("impact_t", "t_end", "x_final"):
                if k in row:
                    worst[k] = max(worst.get(k, 0.0), row[k])
                    per_walk.setdefault(name, {})[k] = max(per_walk.get(name, {}).get(k, 0.0), row[k])
    print("largest over every setting:", ", ".join(f"{k} {v:.2g}" for k, v in worst.items()))
    if write:
        record = json.loads(RECORD.read_text())
        kept = record.get("cpu_spread", {}).get("walks", {}) if only else {}
        record["cpu_spread"] = {"how": "tests/data/measure_cpu_spread.py --write: the largest difference from the "
                                       "record over the settings, at the record's rtol 1e-12",
                                "settings": [s or "machine defaults" for s in settings], "walks": {**kept, **per_walk}}
        RECORD.write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    walks() if sys.argv[1:] == ["--child"] else main()
