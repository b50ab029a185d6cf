"""The compiled engine's speed, one checkout against another: interleaved runs, medians and spread.

Each run is a fresh process that times 150-step walks of three experiments on the compiled engine (the best of
``--repeat`` after a warm-up, caches warm).  ``--ab OTHER`` runs this script ``--runs`` times on this checkout
and on the checkout ``OTHER`` in turn (A B A B ..., each with its own cache folder, warmed first), and prints
the median and range of every figure and the median of the pairwise ratios, with the machine's CPU and load:

    python benchmarks/bench_engine_ab.py                      # one run, this checkout: JSON
    python benchmarks/bench_engine_ab.py --ab ../walkctl-old --runs 10
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NAMES = ("acrobot_multi_step", "four_link_pseudo_passive", "five_link_pseudo_passive")
#: RABBIT with a joint-wise clip at its motors' 100 N m: every checkout has a kernel for it (its motor-space
#: saturation, the default, has one only since issue 22)
OVERRIDES = {"five_link_pseudo_passive": ["saturation={kind: clip, tau_max: 100.0}"]}


def one_run(repeat: int, steps: int) -> dict[str, float]:
    """Seconds of a ``steps``-step compiled walk of each experiment, best of ``repeat``."""
    import dataclasses
    import warnings

    from walkctl.experiment import build, initial_state, simulation_options, start_time
    from walkctl.io.experiment import load_experiment
    from walkctl.simulation import simulate_walk

    out = {}
    for name in NAMES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml", OVERRIDES.get(name, []))
        built = build(loaded)
        opts = dataclasses.replace(simulation_options(loaded, built, steps), engine="compiled")
        q0, qd0 = initial_state(loaded, built)
        t0 = start_time(loaded, built.reference)

        walk = functools.partial(simulate_walk, built.plant, built.controller, built.saturation, q0, qd0, opts,
                                 built.linearization, t_start=t0, observer=built.observer)
        walk()  # warm-up: the kernels' cache load
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            walk()
            times.append(time.perf_counter() - start)
        out[name] = min(times)
    return out


def _cpu() -> str:
    return next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                 if line.startswith("model name")), "unknown CPU")


def ab(other: Path, runs: int, repeat: int, steps: int) -> None:
    caches = {"A": tempfile.mkdtemp(prefix="walkctl-ab-A-"), "B": tempfile.mkdtemp(prefix="walkctl-ab-B-")}
    roots = {"A": ROOT, "B": other.resolve()}

    def run(side: str) -> dict[str, float]:
        env = {**os.environ, "WALKCTL_CACHE_DIR": caches[side], "PYTHONPATH": str(roots[side])}
        code = (f"import json, runpy; m = runpy.run_path({str(Path(__file__).resolve())!r}); "
                f"m['ROOT'] = __import__('pathlib').Path({str(roots[side])!r}); "
                f"print(json.dumps(m['one_run']({repeat}, {steps})))")
        res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=roots[side],
                             check=True, timeout=3600)
        return json.loads(res.stdout.strip().splitlines()[-1])

    print(f"- machine: {os.cpu_count()} cores, {_cpu()}; load at the start {os.getloadavg()[0]:.2f}")
    for side in ("A", "B"):  # warm each cache: the compile is not what is measured
        run(side)
    results: dict[str, list[dict[str, float]]] = {"A": [], "B": []}
    for _ in range(runs):
        for side in ("A", "B"):
            results[side].append(run(side))
    print(f"- A = {roots['A']}, B = {roots['B']}; {runs} interleaved runs each, load at the end "
          f"{os.getloadavg()[0]:.2f}")
    print("| 150-step compiled walk | A median (range) | B median (range) | A/B median of pairs (range) |")
    print("| --- | --- | --- | --- |")
    for name in NAMES:
        a = [r[name] * 1e3 for r in results["A"]]
        b = [r[name] * 1e3 for r in results["B"]]
        ratio = [x / y for x, y in zip(a, b)]
        print(f"| {name} | {statistics.median(a):.1f} ms ({min(a):.1f}-{max(a):.1f}) | {statistics.median(b):.1f} ms "
              f"({min(b):.1f}-{max(b):.1f}) | {statistics.median(ratio):.3f} ({min(ratio):.3f}-{max(ratio):.3f}) |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ab", type=Path, help="another checkout of walkctl to compare with")
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--steps", type=int, default=150)
    args = parser.parse_args()
    if args.ab is None:
        print(json.dumps(one_run(args.repeat, args.steps)))
    else:
        ab(args.ab, args.runs, args.repeat, args.steps)


if __name__ == "__main__":
    main()
