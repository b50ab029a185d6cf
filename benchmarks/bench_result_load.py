"""Load time of the largest sweep result the benchmarks produce: ``bench_sweep.py``'s 200 runs of
``experiments/sweeps/mass_mismatch_analytical.yaml`` (20 steps each), without and with the trajectories kept.

One run is simulated for real (scipy engine, 20 steps); its record and trajectory stand for all 200 (the file's
size and layout are those of the real sweep; its numbers are not). ``read_sweep`` and
``read_sweep_trajectories`` are timed, best of ``--repeat``, each verifying what it reads
(:mod:`walkctl.io.results`). Run: ``python benchmarks/bench_result_load.py``.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

from walkctl.io.results import read_sweep, read_sweep_trajectories
from walkctl.studies.sweep import load_sweep
from walkctl.studies.sweep_runner import RunCase, run_case
from walkctl.studies.sweep_store import write_sweep

ROOT = Path(__file__).resolve().parents[1]


def best(fn, path: Path, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(path)
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sweep", type=Path, default=ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml")
    parser.add_argument("--runs", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    sweep = load_sweep(args.sweep, ("simulation.engine=scipy",))
    runs = sweep.runs()[: args.runs]
    metrics = tuple(sweep.spec.metrics)
    one = run_case(RunCase(0, str(sweep.base_path), sweep.overrides_for(runs[0]), metrics, True))
    records = {i: dataclasses.replace(one, index=i, trajectory=None) for i in range(len(runs))}
    with tempfile.TemporaryDirectory() as tmp:
        for keep in (False, True):
            path = Path(tmp) / f"sweep_{'kept' if keep else 'plain'}.h5"
            trajectories = {i: one.trajectory for i in range(len(runs))} if keep else {}
            write_sweep(path, sweep, runs, records, trajectories, "base: config", len(sweep.runs()))
            size = path.stat().st_size / 2**20
            t_sweep = best(read_sweep, path, args.repeat)
            line = f"{len(runs)} runs, trajectories {'kept' if keep else 'not kept'}, {size:.1f} MiB: " \
                   f"read_sweep {t_sweep * 1e3:.1f} ms"
            if keep:
                t_traj = best(read_sweep_trajectories, path, args.repeat)
                line += f", read_sweep_trajectories {t_traj * 1e3:.1f} ms"
            print(line)
    print(f"(one trajectory: {len(one.trajectory['t'])} samples; best of {args.repeat})")


if __name__ == "__main__":
    main()
