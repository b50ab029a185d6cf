"""What the feasibility verdict costs a user: the same command with it and without it, side by side (issue 23).

Runs ``walkctl simulate experiments/acrobot_multi_step.yaml --steps 150 --no-figures`` (the walk, its analysis
and its result file, 1 ms samples) with the verdict (the default) and with ``--set feasibility.check=false``,
interleaved, after ``walkctl precompile`` of the experiment and one warm-up run of each; prints the machine and its load, the median and spread of each, and
their ratio against the issue's bound of 1.2. Also times ``judge`` alone on the walk of one run.

    python benchmarks/bench_feasibility.py               # about a minute on a quiet 2-core machine
    python benchmarks/bench_feasibility.py --repeat 9
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_engines import machine  # the machine and its load, as every benchmark prints them

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "experiments" / "acrobot_multi_step.yaml"
BOUND = 1.2


def run(extra: list[str], out: Path) -> float:
    argv = [sys.executable, "-m", "walkctl", "simulate", str(EXPERIMENT), "--steps", "150", "--no-figures",
            "--overwrite", "-o", str(out), *extra]
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, cwd=out.parent,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 8):
        raise RuntimeError(f"{' '.join(argv)} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return wall


def judge_alone() -> tuple[float, int]:
    """(seconds of one ``judge`` of the 150-step walk, its samples)."""
    sys.path.insert(0, str(ROOT))
    from walkctl.analysis.feasibility import judge
    from walkctl.experiment import build, walk
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment(EXPERIMENT)
    built = build(loaded)
    res = walk(loaded, built, steps=150)
    judge(built.plant, res, built.reference.period, loaded.config.feasibility)  # warm
    t0 = time.perf_counter()
    judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    return time.perf_counter() - t0, len(res.t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print("\n".join(machine()))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "walk.h5"
        on, off = [], []
        # the engine compiled once for the environment (as after `walkctl precompile`), then the caches warmed
        subprocess.run([sys.executable, "-m", "walkctl", "precompile", str(EXPERIMENT)], check=True,
                       capture_output=True, cwd=out.parent, env={**os.environ, "PYTHONPATH": str(ROOT)})
        run([], out), run(["--set", "feasibility.check=false"], out)
        for _ in range(args.repeat):
            on.append(run([], out))
            off.append(run(["--set", "feasibility.check=false"], out))
    seconds, samples = judge_alone()
    med_on, med_off = statistics.median(on), statistics.median(off)
    print("\n| `simulate --steps 150 --no-figures` | median [s] | min-max [s] |\n| --- | --- | --- |")
    print(f"| verdict off (`feasibility.check=false`) | {med_off:.3f} | {min(off):.3f}-{max(off):.3f} |")
    print(f"| verdict on (default) | {med_on:.3f} | {min(on):.3f}-{max(on):.3f} |")
    print(f"\nratio on/off: {med_on / med_off:.3f} (bound {BOUND}); `judge` alone: {1e3 * seconds:.1f} ms for "
          f"{samples:,} samples")


if __name__ == "__main__":
    main()
