"""Throughput of ``walkctl sweep``: local pool with 1 and 2 workers, and a 2-worker Dask LocalCluster.

Runs the Monte Carlo mass-mismatch study (``experiments/sweeps/mass_mismatch_analytical.yaml``),
by default all 200 runs, and prints runs per second, the speed-up and parallel efficiency from 1 to
2 local workers (target: > 1.7x), and the overhead per run of the Dask path against the local pool.
Run: ``python benchmarks/bench_sweep.py [--runs 200]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from walkctl.studies.sweep import load_sweep, run_sweep

ROOT = Path(__file__).resolve().parents[1]


def timed(sweep, out: Path, **kw) -> float:
    t0 = time.perf_counter()
    outcome = run_sweep(sweep, output=out, fresh=True, progress=False, **kw)
    wall = time.perf_counter() - t0
    assert outcome.complete, outcome
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sweep", type=Path, default=ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml")
    parser.add_argument("--runs", type=int, default=200)
    args = parser.parse_args()
    sweep = load_sweep(args.sweep)
    n = min(args.runs, len(sweep.runs()))
    with tempfile.TemporaryDirectory() as tmp:
        t1 = timed(sweep, Path(tmp) / "w1.h5", workers=1, limit=n)
        t2 = timed(sweep, Path(tmp) / "w2.h5", workers=2, limit=n)
        print(f"{n} runs of {sweep.spec.name}")
        print(f"local, 1 worker : {t1:7.2f} s  {n / t1:6.2f} runs/s")
        print(f"local, 2 workers: {t2:7.2f} s  {n / t2:6.2f} runs/s  speed-up {t1 / t2:.2f}x, "
              f"parallel efficiency {t1 / t2 / 2:.0%}")
        try:
            td = timed(sweep, Path(tmp) / "dask.h5", scheduler="local", workers=2, limit=n)
        except Exception as exc:  # noqa: BLE001 - dask is optional
            print(f"dask LocalCluster: not available ({exc})")
            return
        print(f"dask LocalCluster, 2 workers: {td:7.2f} s  {n / td:6.2f} runs/s; overhead per run against the "
              f"local pool {(td - t2) / n * 1e3:+.1f} ms (includes starting the cluster)")


if __name__ == "__main__":
    main()
