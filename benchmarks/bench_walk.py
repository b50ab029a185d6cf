"""Speed of the walking skeleton (issue: walking skeleton).

Prints
* the cost of one closed-loop right-hand-side evaluation (plant + controller + saturation),
* the wall time of a trajectory tuning,
* the wall time of a 150-step Acrobot walk (target: under 20 s on 2 cores).

Run: ``python benchmarks/bench_walk.py [--steps 150]``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from walkctl.experiment import build, build_reference, build_robot, initial_state, simulation_options
from walkctl.io.experiment import load_experiment
from walkctl.linearization import AcrobotLinearization
from walkctl.simulation import ClosedLoop, simulate_walk

EXPERIMENT = Path(__file__).resolve().parents[1] / "experiments" / "acrobot_pseudo_passive.yaml"


def best_of(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=150)
    parser.add_argument("--experiment", type=Path, default=EXPERIMENT)
    args = parser.parse_args()
    loaded = load_experiment(args.experiment)

    robot = build_robot(loaded)
    t_tune = best_of(lambda: build_reference(loaded, robot))
    t_build = best_of(lambda: build(loaded))
    built = build(loaded)
    print(f"trajectory tuning (pseudo-passive, D = {loaded.config.trajectory.step_length} m, "
          f"T = {loaded.config.trajectory.step_time} s): {t_tune * 1e3:.1f} ms; whole experiment with the "
          f"controller's gain design: {t_build * 1e3:.1f} ms")

    loop = ClosedLoop(built.robot, built.controller, built.saturation)
    q0, qd0 = initial_state(loaded, built.reference)
    x = np.concatenate((q0, qd0))
    n = 20000
    t0 = time.perf_counter()
    for i in range(n):
        loop(0.3 + 1e-6 * i, x)
    rhs = (time.perf_counter() - t0) / n
    print(f"closed-loop RHS evaluation: {rhs * 1e6:.1f} us")

    options = simulation_options(loaded, built.reference.period, args.steps)
    t0 = time.perf_counter()
    res = simulate_walk(built.robot, built.controller, built.saturation, q0, qd0, options,
                        AcrobotLinearization(built.robot))
    wall = time.perf_counter() - t0
    print(f"{args.steps}-step walk: {wall:.2f} s wall, status {res.status}, {res.steps_completed} impacts, "
          f"{res.nfev} RHS evaluations ({res.nfev / max(res.steps_completed, 1):.0f} per step), "
          f"{len(res.t)} samples")


if __name__ == "__main__":
    main()
