"""Wall time of a full ``walkctl poincare`` (fixed point, two Jacobians, long walk).

Prints the time with 1 and with 2 worker processes for the Newton/Jacobian part, and the total.
Run: ``python benchmarks/bench_poincare.py [--steps 150]``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from walkctl.experiment import run_poincare
from walkctl.io.experiment import load_experiment

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--experiment", type=Path, default=ROOT / "experiments" / "acrobot_multi_step.yaml")
    parser.add_argument("--steps", type=int, default=150)
    parser.add_argument("--output", type=Path, default=Path("/tmp/walkctl_bench_poincare.h5"))
    args = parser.parse_args()
    loaded = load_experiment(args.experiment)
    for workers in (1, 2):
        t0 = time.perf_counter()
        run = run_poincare(loaded, workers=workers, steps=0, output=args.output)
        t_fp = time.perf_counter() - t0
        print(f"fixed point + Jacobians, {workers} worker(s): {t_fp:.2f} s "
              f"({run.result.evaluations} evaluations of P)")
    t0 = time.perf_counter()
    run = run_poincare(loaded, workers=2, steps=args.steps, output=args.output)
    total = time.perf_counter() - t0
    print(f"full walkctl poincare ({args.steps}-step walk, 2 workers): {total:.2f} s; "
          f"spectral radius {run.result.spectral_radius:.4f}, fitted rate {run.fitted_rate:.4f}")


if __name__ == "__main__":
    main()
