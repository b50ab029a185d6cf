"""Right-hand-side cost of the 4-link against the Acrobot (issue 5, "Speed").

Prints, per evaluation: the open-loop model (qdd from D, C, G), the closed loop
of the default experiments (controller + saturation + model), and the parts
of the 4-link closed loop (generated embedded-Acrobot terms, the Chapter 5 law
on the embedded Acrobot, the knee feedback linearization).  The 4-link model
is sympy-generated with common subexpressions eliminated
(:mod:`walkctl.robots.four_link_codegen`).

    python benchmarks/bench_four_link.py
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Callable

import numpy as np

from walkctl.experiment import build, initial_state
from walkctl.io.experiment import load_experiment
from walkctl.simulation.hybrid import ClosedLoop

ROOT = Path(__file__).resolve().parents[1] / "experiments"


def per_call(fn: Callable[[], object], n: int = 20000) -> float:
    """Best of 3 mean times [us] of ``n`` calls."""
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def closed_loop(name: str) -> tuple[object, float, float]:
    loaded = load_experiment(ROOT / f"{name}.yaml")
    built = build(loaded)
    loop = ClosedLoop(built.plant, built.controller, built.saturation)
    q0, qd0 = initial_state(loaded, built.reference)
    x = np.concatenate((q0, qd0))
    t = [0.2]

    def call() -> None:
        t[0] += 1e-7  # defeat the memo of the embedded terms, as the integrator does
        loop(t[0], x)

    open_loop = per_call(lambda: built.plant.acceleration(q0, qd0, np.zeros(built.plant.n_inputs)))
    return built, open_loop, per_call(call)


def main() -> None:
    acro, acro_open, acro_closed = closed_loop("acrobot_pseudo_passive")
    four, four_open, four_closed = closed_loop("four_link_pseudo_passive")
    print(f"{'':34s}{'Acrobot':>10s}{'4-link':>10s}{'ratio':>8s}")
    print(f"{'model qdd (open loop) [us]':34s}{acro_open:10.1f}{four_open:10.1f}{four_open / acro_open:8.1f}")
    print(f"{'closed-loop RHS [us]':34s}{acro_closed:10.1f}{four_closed:10.1f}{four_closed / acro_closed:8.1f}")
    model, inner = four.controller.model, four.controller.inner
    x = four.reference.full_state(0.2)
    q, qd = x[:4], x[4:]
    s = [0.0]

    def terms() -> None:
        s[0] += 1e-9
        model.terms(q[0] + s[0], q[1], qd[0], qd[1])

    def law() -> None:
        s[0] += 1e-9
        inner.torque(0.2, np.array([q[0] + s[0], q[1]]), qd[:2])

    print("4-link closed loop, parts [us]:")
    print(f"  embedded-Acrobot terms (generated)  {per_call(terms):8.1f}")
    print(f"  Chapter 5 law on the embedded model {per_call(law):8.1f}")
    print(f"  mass matrix / bias (generated)      {per_call(lambda: four.plant.mass_matrix(q)):8.1f} / "
          f"{per_call(lambda: four.plant.bias(q, qd)):.1f}")


if __name__ == "__main__":
    main()
