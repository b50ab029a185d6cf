"""Print the gait table of ``docs/four-link.md``: what each shipped gait asks of its robot, on its orbit and in
its transient (``python tools/gait_table.py [EXPERIMENT ...]``).

Each experiment walks ``--steps`` steps (default 30) as shipped; the last 10 are its orbit
(:func:`walkctl.analysis.gait_metrics.orbit_metrics`), and ``walkctl poincare``'s analysis gives the spectral
radius of its return map (``--no-poincare`` skips it). A walk that ends early gets its status instead.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

EXPERIMENTS = ("acrobot_multi_step", "acrobot_pseudo_passive", "compass_gait_passive", "four_link_pseudo_passive",
               "four_link_multi_step", "five_link_pseudo_passive")


def row(name: str, steps: int, poincare: bool) -> list[str]:
    from walkctl.analysis.feasibility import judge
    from walkctl.analysis.gait_metrics import orbit_metrics
    from walkctl.experiment import build, poincare_analysis, walk
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment(ROOT / "experiments" / f"{name}.yaml")
    built = build(loaded)
    res = walk(loaded, built, steps=steps)
    verdict = judge(built.plant, res, built.reference.period, loaded.config.feasibility)
    m = orbit_metrics(built.plant, built.reference.robot, res)
    rho = math.nan
    if poincare and res.success:
        pr = poincare_analysis(loaded, built, workers=1)[0]
        rho = pr.spectral_radius if pr.converged else math.nan
    limit = max(float(v) for v in built.plant.torque_limit) if hasattr(built.plant, "torque_limit") else math.nan

    def f(v: float, fmt: str = ".3g") -> str:
        return "-" if not math.isfinite(v) else f"{v:{fmt}}"

    first = verdict.first
    judged = "feasible" if verdict.feasible else f"{first.condition} (step {first.step})" if first else "?"
    return [name, loaded.config.saturation.kind, f(limit), f(m["transient_peak_torque_0"]),
            f(m["transient_peak_torque"]), f(m["orbit_peak_torque_0"]), f(m["orbit_peak_torque"]),
            "N <= 0" if m["orbit_friction_ratio"] == math.inf else f(m["orbit_friction_ratio"]),
            f(m["orbit_constraint_error"]), f(m["speed"]), f(m["step_length"]),
            f(m["period"]), f(m["cost_of_transport"]), f(rho, ".4g"),
            judged if res.success else f"{res.status} after {res.steps_completed} steps"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiments", nargs="*", default=list(EXPERIMENTS))
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--no-poincare", action="store_true")
    args = ap.parse_args()
    head = ["experiment", "saturation", "limit [N m]", "transient peak at 0+ [N m]", "transient peak [N m]",
            "orbit peak at 0+ [N m]", "orbit peak [N m]", "orbit max \\|T\\|/N", "orbit \\|e_k\\| after impact "
            "[rad/s]", "speed [m/s]", "step [m]", "period [s]", "cost of transport", "spectral radius",
            "verdict (first violation)"]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for name in args.experiments:
        print("| " + " | ".join(row(name, args.steps, not args.no_poincare)) + " |", flush=True)


if __name__ == "__main__":
    main()
