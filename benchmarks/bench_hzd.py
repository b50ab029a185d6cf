"""Hybrid zero dynamics against the thesis's method, side by side in one run (issue "Hybrid zero dynamics").

Prints a markdown report: the machine and its load, then

* ``walkctl optimize-gait`` for RABBIT (0.75 m/s), the 4-link (0.5 m/s) and the 3-link with a torso (0.5 m/s),
  each the whole command (process start to exit, ``--steps 0``: no confirming walk) with one BLAS/OpenMP thread,
  the robot's model in the cache and the NLP built from scratch, and the time of each part as it prints them;
* per robot, the thesis's method (its shipped experiment) and HZD (``experiments/<robot>_hzd.yaml``) on the
  same numbers: peak torque, the cost of transport (positive mechanical work per weight and distance), the
  spectral radius of the Poincaré map, the walk under +-20 % mass mismatch of every segment (``plant:``), and the
  largest push at the hip (horizontal impulse at mid-step of step 5) that still walks 30 steps, feasibly, and
  the largest initial velocity error of a grid up to which 30 steps walk feasibly (a cut of the basin);
* for each HZD gait, the full-order map's eigenvalue nearest delta^2 at epsilon = 0.1, 0.05 and 0.02 s, and the
  largest epsilon of a grid up to which every 100-step walk from a 5 % velocity error stays feasible;
* the 100-step walks of the HZD experiments on both engines: wall times and the largest difference of the
  impact times.

    python benchmarks/bench_hzd.py            # about 10 minutes on a quiet 2-core machine
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

from bench_engines import machine  # the machine and its load, as every benchmark prints them

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = (("five_link", "0.75", []), ("four_link", "0.5", []), ("three_link_torso", "0.5", ["--clearance", "-1"]))
#: the thesis's method on the same robot: its shipped experiment, and HZD's
PAIRS = (("five_link", "five_link_pseudo_passive", "five_link_hzd"),
         ("four_link", "four_link_pseudo_passive", "four_link_hzd"))
EPSILONS = (0.1, 0.05, 0.02)
EPSILON_GRID = (0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0)
PUSHES = (0.0, 2.0, 5.0, 10.0, 20.0, 40.0, 80.0)  # N s
ERRORS = (0.05, 0.1, 0.2, 0.3, 0.5)  # relative velocity errors of the initial state


def optimize(robot: str, speed: str, extra: list[str]) -> tuple[float, str]:
    """Wall time of the whole command and its "times:" line."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-m", "walkctl", "optimize-gait", robot, "-o", f"bench_{robot}",
                              "--speed", speed, "--steps", "0", *extra], cwd=tmp, env=env, capture_output=True,
                             text=True, check=True).stdout
        wall = time.perf_counter() - t0
    line = next((ln for ln in out.splitlines() if ln.startswith("times:")), "times: ?")
    return wall, line[len("times: "):]


def walk_numbers(name: str, *overrides: str, steps: int = 100) -> dict[str, object]:
    from walkctl.analysis import feasibility as feas
    from walkctl.analysis.metrics import walk_metrics
    from walkctl.analysis.tracking import swing_foot_clearance
    from walkctl.experiment import build
    from walkctl.experiment.run import walk
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml", list(overrides))
    built = build(loaded)
    res = walk(loaded, built, steps=steps, planned_steps=float(steps))
    verdict = feas.judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    metrics = walk_metrics(built, res, swing_foot_clearance(built.plant, res, built.reference.period), verdict)
    return {"status": res.status, "steps": res.steps_completed, "feasible": verdict.feasible,
            "peak": float(abs(res.tau).max()) if res.tau.size else 0.0, "cot": metrics.get("cost_of_transport"),
            "verdict": verdict.verdict()}


def engine_walk(name: str, engine: str) -> tuple[object, float]:
    """The experiment's 100-step walk on ``engine`` (after one warm-up walk) and its wall time."""
    from walkctl.experiment import build
    from walkctl.experiment.run import walk
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml", [f"simulation.engine={engine}"])
    built = build(loaded)
    walk(loaded, built, steps=2)
    t0 = time.perf_counter()
    res = walk(loaded, built, steps=100)
    return res, time.perf_counter() - t0


def spectral(name: str, *overrides: str) -> tuple[float, object]:
    from walkctl.experiment.run import run_poincare
    from walkctl.io.experiment import load_experiment

    with tempfile.TemporaryDirectory() as tmp:
        run = run_poincare(load_experiment(ROOT / "experiments" / f"{name}.yaml", list(overrides)), steps=2,
                           output=Path(tmp) / "p.h5", workers=1)
    return run.result.spectral_radius, run.restricted


def mass_overrides(robot: str, factor: float) -> list[str]:
    import yaml

    table = yaml.safe_load((ROOT / "configs" / "robots" / f"{robot}.yaml").read_text())
    out = []
    for seg in table["segments"]:
        if "mass" in seg:
            out.append(f"plant.segments.{seg['name']}.mass={seg['mass'] * factor}")
    return out


def largest_push(name: str) -> float:
    best = 0.0
    for p in PUSHES[1:]:
        r = walk_numbers(name, f"simulation.pushes=[{{step: 5, phase: 0.5, impulse: [{p}, 0.0]}}]", steps=30)
        if r["status"] != "completed" or not r["feasible"]:
            break
        best = p
    return best


def largest_error(name: str) -> float:
    """The largest initial velocity error of :data:`ERRORS` up to which every 30-step walk is feasible (a
    one-dimensional cut of the basin of attraction)."""
    best = 0.0
    for e in ERRORS:
        r = walk_numbers(name, f"simulation.initial_error.velocity={e}", steps=30)
        if r["status"] != "completed" or not r["feasible"]:
            break
        best = e
    return best


def main() -> None:
    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()
    warnings.simplefilter("ignore")
    print("\n".join(machine()))
    print("\n### walkctl optimize-gait, the whole command (one thread, model cached, NLP from scratch)\n")
    print("| robot | speed [m/s] | wall [s] | parts |\n| --- | --- | --- | --- |")
    for robot, speed, extra in DESIGNS:
        optimize(robot, speed, extra)  # the model into the cache
        wall, parts = optimize(robot, speed, extra)
        print(f"| {robot} | {speed} | {wall:.1f} | {parts} |")
    print("\n### The thesis's method against HZD on the same robot\n")
    print("| robot | method (experiment) | peak torque [N m] | cost of transport | spectral radius | -20 % mass | "
          "+20 % mass | largest push walked [N s] | largest velocity error walked |\n"
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for robot, thesis, hzd in PAIRS:
        for name in (thesis, hzd):
            base = walk_numbers(name, steps=20)
            rho, _ = spectral(name)
            light = walk_numbers(name, *mass_overrides(robot, 0.8), steps=30)
            heavy = walk_numbers(name, *mass_overrides(robot, 1.2), steps=30)
            fmt = lambda r: f"{r['status']}, {'feasible' if r['feasible'] else 'infeasible'}"  # noqa: E731
            print(f"| {robot} | {name} | {base['peak']:.4g} | {float(base['cot']):.3g} | {rho:.4g} | {fmt(light)} | "
                  f"{fmt(heavy)} | {largest_push(name):g} | {largest_error(name):g} |")
    print("\n### HZD: the full map's eigenvalue nearest delta^2, and the largest feasible epsilon\n")
    print("| experiment | delta^2 | eps = 0.1 | eps = 0.05 | eps = 0.02 | largest feasible epsilon [s] |\n"
          "| --- | --- | --- | --- | --- | --- |")
    for name in ("five_link_hzd", "four_link_hzd", "three_link_torso_hzd"):
        cells, d2 = [], float("nan")
        for eps in EPSILONS:
            _, check = spectral(name, f"controller.epsilon={eps}")
            if check is None:
                cells.append("no fixed point")
                continue
            d2 = check.delta2
            cells.append(f"{abs(check.nearest):.6g} ({check.eigenvalue_gap:.1e} off)")
        largest = 0.0
        for eps in EPSILON_GRID:  # the grid's values up to the first that fails are all feasible
            r = walk_numbers(name, f"controller.epsilon={eps}")
            if r["status"] != "completed" or not r["feasible"]:
                break
            largest = eps
        print(f"| {name} | {d2:.6g} | {' | '.join(cells)} | {largest:g} (grid {', '.join(map(str, EPSILON_GRID))}) |")
    print("\n### The two engines on the same 100-step walks (5 % velocity error)\n")
    print("| experiment | compiled [s] | scipy [s] | largest difference of the impact times [s] |\n"
          "| --- | --- | --- | --- |")
    for name in ("five_link_hzd", "four_link_hzd", "three_link_torso_hzd"):
        times, impacts = {}, {}
        for engine in ("compiled", "scipy"):
            res, wall = engine_walk(name, engine)
            times[engine], impacts[engine] = wall, res.impacts.t
        same = len(impacts["compiled"]) == len(impacts["scipy"])
        gap = float(abs(impacts["compiled"] - impacts["scipy"]).max()) if same else float("nan")
        print(f"| {name} | {times['compiled']:.2f} | {times['scipy']:.2f} | {gap:.2g} |")
    print(f"\n{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; " + re.sub(r"\s+", " ", machine()[1]))


if __name__ == "__main__":
    main()
