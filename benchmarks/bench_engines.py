"""The compiled engine against the scipy engine, Drake and the 0.1.0 figures, side by side in one run.

Prints a markdown report (the figures of ``docs/benchmarks.md``): the machine and its load, the cost of
one right-hand side, the 150-step walks, the passive compass gait against Drake's ``CompassGait``, the
Poincaré analysis, a 41 x 41 basin of attraction end to end, ``walkctl simulate`` end to end, and the cold
and warm start of the JIT cache.  Every figure is the best of ``--repeat`` runs after one warm-up run,
except the scipy walks (one run: they take seconds to a minute).

    python benchmarks/bench_engines.py            # everything (about 5 minutes)
    python benchmarks/bench_engines.py --quick    # without the 4-link scipy walk and the basin

Drake comes from the ``bench`` extra (``pip install -e ".[bench]"``); without it that row is skipped.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any, Callable

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "experiments"
#: Drake's CompassGait defaults: point-mass legs of 5 kg at 0.5 m, 10 kg hip, 1 m legs, slope 0.0525 rad
DRAKE_COMPASS = ["robot.slope=0.0525",
                 "robot.segments=[{name: stance_leg, parent: null, joint: pivot, length: 1.0, mass: 5.0, com: 0.5, "
                 "inertia: 0.0}, {name: swing_leg, parent: stance_leg, joint: hip, mirror: stance_leg}]",
                 "poincare.guess=[-0.22, 1.1, -0.7]"]


def best(fn: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    fn()  # warm-up: JIT cache load, first-touch of the buffers
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def experiment(name: str, *overrides: str) -> tuple[Any, Any]:
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(EXPERIMENTS / f"{name}.yaml", list(overrides))
    return loaded, build(loaded)


def walker(loaded: Any, built: Any, steps: int, engine: str) -> Callable[[], Any]:
    from walkctl.experiment.run import initial_state, push_events, simulation_options, start_time
    from walkctl.simulation import simulate_walk

    opts = dataclasses.replace(simulation_options(loaded, built, steps), engine=engine)
    q0, qd0 = initial_state(loaded, built)
    t0, pushes = start_time(loaded, built.reference), push_events(loaded, built.reference)
    return lambda: simulate_walk(built.plant, built.controller, built.saturation, q0, qd0, opts, built.linearization,
                                 t_start=t0, pushes=pushes, observer=built.observer)


# ------------------------------------------------------------------------------------------------ sections
def machine() -> list[str]:
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    import numba
    import scipy

    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    return [f"- machine: {os.cpu_count()} cores, {cpu}; Python {platform.python_version()}, numpy {np.__version__}, "
            f"scipy {scipy.__version__}, numba {numba.__version__}",
            f"- load average (1, 5, 15 min) at the start: {load}"]


def rhs_costs(repeat: int) -> list[str]:
    from numba import njit

    from walkctl.simulation.compiled import compiled_system
    from walkctl.simulation.hybrid import ClosedLoop
    from walkctl.simulation.kernels import loop

    @njit(_nrt=False)
    def many(count: int, x: np.ndarray, fns: np.ndarray, dat: tuple, iv: np.ndarray) -> float:
        out = dat[loop.D_SOL]
        acc = 0.0
        for i in range(count):
            loop.rhs(0.2 + 1e-9 * i, x, out, fns, dat, iv)
            acc += out[0]
        return acc

    rows = ["| closed loop (default experiment) | scipy engine (Python) | compiled | ratio |", "| --- | --- | --- | --- |"]
    for name in ("acrobot_multi_step", "four_link_pseudo_passive", "five_link_pseudo_passive"):
        loaded, built = experiment(name)
        from walkctl.experiment.run import initial_state, simulation_options

        q0, qd0 = initial_state(loaded, built)
        x = np.concatenate((q0, qd0))
        cl = ClosedLoop(built.plant, built.controller, built.saturation)
        t = [0.2]

        def python_rhs() -> None:
            for _ in range(2000):
                t[0] += 1e-7  # as the integrator: a new time each call
                cl(t[0], x)

        py, _ = best(python_rhs, repeat)
        system = compiled_system(built.plant, built.controller, built.saturation, None, built.linearization,
                                 simulation_options(loaded, built, 1))
        dat = system.fresh_data()
        count = 200_000
        co, _ = best(lambda: many(count, x, system.fns, dat, system.iv), repeat)
        rows.append(f"| {name} | {py / 2000 * 1e6:.1f} us | {co / count * 1e9:.0f} ns | {py / 2000 / (co / count):.0f}x |")
    return rows


def walks(repeat: int, quick: bool) -> list[str]:
    rows = ["| 150-step walk | scipy engine | compiled engine | speed-up | evaluations per step |",
            "| --- | --- | --- | --- | --- |"]
    for name in ("acrobot_multi_step", "four_link_pseudo_passive"):
        loaded, built = experiment(name)
        compiled = walker(loaded, built, 150, "compiled")
        tc, res = best(compiled, repeat)
        if quick and name != "acrobot_multi_step":
            rows.append(f"| {name} | (--quick) | {tc:.3f} s | | {res.nfev / 150:.0f} |")
            continue
        t0 = time.perf_counter()
        ref = walker(loaded, built, 150, "scipy")()
        ts = time.perf_counter() - t0
        assert (ref.status, res.status) == ("completed", "completed"), (ref.message, res.message)
        rows.append(f"| {name} | {ts:.2f} s | {tc:.3f} s | {ts / tc:.0f}x | {res.nfev / 150:.0f} |")
    return rows


def drake_compass(steps: int) -> tuple[float, float]:
    """Wall time and period of Drake's CompassGait, runge_kutta5 at target accuracy 1e-10."""
    from pydrake.examples import CompassGait
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
    from pydrake.systems.framework import EventStatus

    plant = CompassGait()
    sim = Simulator(plant)
    ctx = sim.get_mutable_context()
    ResetIntegratorFromFlags(sim, "runge_kutta5", 0.01)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    ctx.SetAccuracy(1e-10)
    ctx.SetContinuousState([0.0, 0.0, 0.4, -2.0])  # the initial state of Drake's compass gait example
    impacts: list[float] = []
    toe = [ctx.get_discrete_state_vector()[0]]

    def monitor(c: Any) -> Any:
        x = c.get_discrete_state_vector()[0]
        if x != toe[0]:  # the stance toe moves at every impact
            impacts.append(c.get_time())
            toe[0] = x
        return EventStatus.Succeeded()

    sim.set_monitor(monitor)
    sim.Initialize()
    t0 = time.perf_counter()
    while len(impacts) < steps:
        sim.AdvanceTo(ctx.get_time() + 1.0)
    return time.perf_counter() - t0, float(impacts[-1] - impacts[-2])


def compass(repeat: int) -> list[str]:
    from walkctl.analysis.poincare import PostImpactSection, ReturnMap
    from walkctl.experiment import poincare_analysis
    from walkctl.experiment.run import simulation_options
    from walkctl.simulation import simulate_walk

    loaded, built = experiment("compass_gait_passive", *DRAKE_COMPASS)
    fixed = poincare_analysis(loaded, built, workers=1)[0]
    assert fixed.converged, fixed.message
    opts = dataclasses.replace(simulation_options(loaded, built, 150), engine="compiled")
    x = ReturnMap(built.plant, built.controller, built.saturation, opts, PostImpactSection()).to_state(fixed.fixed_point)
    n = built.plant.n_dof
    tc, res = best(lambda: simulate_walk(built.plant, built.controller, built.saturation, x[:n], x[n:], opts), repeat)
    period = float(np.diff(res.impacts.t)[-1])
    try:
        runs = [drake_compass(150) for _ in range(repeat + 1)][1:]  # the first: Drake's own warm-up
    except ImportError:
        return [f"- passive compass gait, 150 steps: walkctl {tc * 1e3:.1f} ms, period {period:.10f} s; Drake not "
                f"installed (pip install -e '.[bench]')"]
    td, drake_period = min(r[0] for r in runs), runs[0][1]
    return ["| passive compass gait (Drake's defaults), 150 steps | wall | period |", "| --- | --- | --- |",
            f"| Drake `CompassGait`, runge_kutta5, accuracy 1e-10 | {td * 1e3:.1f} ms | {drake_period:.10f} s |",
            f"| walkctl, compiled engine, rtol 1e-9, samples every 2 ms | {tc * 1e3:.1f} ms | {period:.10f} s |",
            f"| ratio, difference | {td / tc:.1f}x | {abs(period - drake_period):.1e} s |"]


def poincare(repeat: int) -> list[str]:
    from walkctl.experiment import poincare_analysis

    rows = []
    for engine in ("compiled", "scipy"):
        loaded, built = experiment("acrobot_multi_step", f"simulation.engine={engine}")
        for workers in (1, 2):
            if engine == "scipy" and workers == 2:
                continue
            t, out = best(lambda: poincare_analysis(loaded, built, workers=workers), 1 if engine == "scipy" else repeat)
            res = out[0]
            rows.append(f"- Poincaré analysis of acrobot_multi_step ({engine}, {workers} worker{'s' * (workers > 1)}): "
                        f"{t:.3f} s for {res.evaluations} evaluations of P (Newton + both Jacobians), spectral radius "
                        f"{res.spectral_radius:.6f}")
    return rows


def command(args: list[str], env: dict[str, str] | None = None) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "walkctl", *args], capture_output=True, text=True,
                          env={**os.environ, **(env or {})})
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 3):
        raise RuntimeError(f"walkctl {' '.join(args)} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return wall


def end_to_end(quick: bool) -> list[str]:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        sim = ["simulate", str(EXPERIMENTS / "acrobot_multi_step.yaml"), "--steps", "10", "--no-figures",
               "-o", str(out / "sim.h5")]
        command(sim)  # warm the caches
        rows.append(f"- `walkctl simulate experiments/acrobot_multi_step.yaml --steps 10 --no-figures`, warm cache: "
                    f"{min(command(sim) for _ in range(3)):.2f} s end to end")
        cold = {"NUMBA_CACHE_DIR": str(out / "numba"), "WALKCTL_CACHE_DIR": str(out / "walkctl")}
        t_cold = command(sim, cold)
        t_warm = command(sim, cold)
        rows.append(f"- the same command with empty caches (JIT compilation of the engine and the kernels, code "
                    f"generation of the model): {t_cold:.1f} s cold, {t_warm:.2f} s warm")
        if not quick:
            basin = ["sweep", str(EXPERIMENTS / "sweeps" / "basin_analytical.yaml"), "--workers", "2", "--no-figures",
                     "--fresh", "-o", str(out / "basin.h5")]
            rows.append(f"- 41 x 41 basin of attraction (`experiments/sweeps/basin_analytical.yaml`, 20 steps per run, "
                        f"2 workers): {command(basin):.1f} s end to end")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="skip the 4-link scipy walk and the basin")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print("\n".join(machine()), "\n")
    for section in (lambda: rhs_costs(args.repeat), lambda: walks(args.repeat, args.quick),
                    lambda: compass(args.repeat), lambda: poincare(args.repeat), lambda: end_to_end(args.quick)):
        print("\n".join(section()), "\n", flush=True)
    print(f"- load average at the end: {', '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
