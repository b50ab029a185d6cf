"""walkctl's Python API in one script: an experiment from a dict, a walk, a figure, a small sweep.

    python examples/quickstart_api.py [OUTPUT_DIR]

writes ``quickstart_torque.png`` and ``quickstart_sweep.h5`` into OUTPUT_DIR (default: a new temporary
directory, printed at the end); nothing else is written. It needs the API extra (``pip install "walkctl[api]"``)
for the tables. CI runs it (``.ci/run``), and so does ``tests/test_api.py``. The reference is ``docs/api.md``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import walkctl


def main(out_dir: Path) -> None:
    # 1. an experiment as a dict, with block names as in a YAML file (configs/robots/acrobot.yaml, ...)
    experiment = walkctl.load_experiment(
        {
            "name": "quickstart",
            "robot": "acrobot",
            "trajectory": {"use": "multi_step", "step_length": 0.25},  # a block with one field changed
            "controller": {"kind": "analytical", "theta": 10.0},
            "saturation": {"kind": "clip", "tau_max": 35.0},  # N m, within the Acrobot's 39 N m motor
            "simulation": {"steps": 3, "initial_error": {"velocity": 0.05}},
        },
        overrides=["controller.theta=12"],  # like --set on the command line
    )

    # 2. walk it: a Walk object, nothing written
    walk = walkctl.simulate(experiment)
    print(walk)
    steps = walk.to_dataframe()  # one row per step (pandas)
    print(steps[["duration", "rms_tracking_error", "peak_torque"]].round(4).to_string())
    ds = walk.to_xarray()  # named dimensions time, joint, actuator, step
    print(f"q: {dict(ds['q'].sizes)} [{ds['q'].attrs['units']}], tau [{ds['tau'].attrs['units']}]")

    # 3. one figure of the report, to a file
    for path in walk.save_figures(out_dir, names=["torque"], stem="quickstart"):
        print(f"wrote {path}")

    # 4. a small sweep over the controller's amplifying parameter: 3 runs of 2 steps, on 2 processes
    study = walkctl.sweep(experiment, {"controller.theta": [8.0, 12.0, 16.0]}, overrides=["simulation.steps=2"],
                          workers=2, output=out_dir / "quickstart_sweep.h5", overwrite=True)
    print(study)
    print(study.to_dataframe()[["controller.theta", "walked", "peak_torque", "rms_tracking_error"]].to_string())
    assert walkctl.load(out_dir / "quickstart_sweep.h5").n_runs == 3
    print(f"results in {out_dir}")


if __name__ == "__main__":  # the sweep's worker processes import this file
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="walkctl-quickstart-"))
    target.mkdir(parents=True, exist_ok=True)
    main(target)
