"""The zero dynamics of an HZD gait: the batched evaluation against the scalar path it replaced, side by side.

For each shipped HZD gait (configs/gaits/), times in one run, after one warm-up of each:

* the scalar path: V_zd's 64-panel table, V_zd at the orbit's 201 phases and the orbit's time, each node one
  call of the model (``ZeroDynamics.inertia``, ``kappa``, ``sigma``) through the scalar ``gauss_legendre`` rule
  (what ``walkctl.trajectories.zero_dynamics`` and ``hzd_orbit`` did before they were batched);
* the batched path: the same through ``potential_batch`` and ``gauss_legendre_batch``, every node in one pass;

and prints their medians, the ratio and the largest difference (``tests/test_zero_dynamics.py`` tests the
agreement).

    python benchmarks/bench_zero_dynamics.py            # about a minute on a quiet 2-core machine
"""

from __future__ import annotations

import statistics
import time
import warnings
from pathlib import Path

import numpy as np
from bench_engines import machine  # the machine and its load, as every benchmark prints them

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ("five_link_hzd", "four_link_hzd", "three_link_torso_hzd")
SAMPLES = 201


def scalar_path(zd, thetas, sigma_plus):  # noqa: ANN001, ANN201 - a benchmark's baseline
    from walkctl.trajectories.zero_dynamics import PANELS, gauss_legendre

    vc = zd.constraints
    edges = np.linspace(vc.theta_plus, vc.theta_minus, PANELS + 1)
    table = np.concatenate(([0.0], np.cumsum([gauss_legendre(lambda t: zd.inertia(t) * zd.kappa(t), a, b)
                                              for a, b in zip(edges[:-1], edges[1:])])))

    def potential(theta: float) -> float:
        i = min(max(int((theta - vc.theta_plus) / (vc.theta_minus - vc.theta_plus) * PANELS), 0), PANELS - 1)
        return -(table[i] + gauss_legendre(lambda t: zd.inertia(t) * zd.kappa(t), edges[i], theta))

    def sigma(theta: float) -> float:
        return float(np.copysign(np.sqrt(max(sigma_plus ** 2 - 2.0 * potential(theta), 0.0)), sigma_plus))

    v = np.array([potential(float(t)) for t in thetas])
    steps = [gauss_legendre(lambda t: zd.inertia(t) / sigma(t), float(a), float(b))
             for a, b in zip(thetas[:-1], thetas[1:])]
    return v, np.concatenate(([0.0], np.cumsum(steps)))


def batch_path(zd, thetas, sigma_plus):  # noqa: ANN001, ANN201
    from walkctl.trajectories.zero_dynamics import ZeroDynamics, gauss_legendre_batch

    fresh = ZeroDynamics(zd.robot, zd.constraints)  # no table from an earlier call
    v = fresh.potential_batch(thetas)

    def rate(th: np.ndarray) -> np.ndarray:
        s = np.sign(sigma_plus) * np.sqrt(np.maximum(sigma_plus ** 2 - 2.0 * fresh.potential_batch(th), 0.0))
        return fresh.inertia_batch(th) / s

    return v, np.concatenate(([0.0], np.cumsum(gauss_legendre_batch(rate, thetas[:-1], thetas[1:]))))


def timed(fn, *args, repeat: int = 3):  # noqa: ANN001, ANN201
    fn(*args)
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn(*args)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment
    from walkctl.trajectories.zero_dynamics import ZeroDynamics

    warnings.simplefilter("ignore")
    print("\n".join(machine()))
    print("\n| gait | scalar path [s] | batched [s] | ratio | largest difference, V_zd / time (relative) |\n"
          "| --- | --- | --- | --- | --- |")
    for name in EXPERIMENTS:
        gait = build(load_experiment(ROOT / "experiments" / f"{name}.yaml")).reference
        zd = ZeroDynamics(gait.robot, gait.constraints)
        thetas = np.linspace(gait.constraints.theta_plus, gait.constraints.theta_minus, SAMPLES)
        sigma_plus = zd.fixed_point_sigma_plus(gait.rmap)
        t_s, (v_s, time_s) = timed(scalar_path, zd, thetas, sigma_plus)
        t_b, (v_b, time_b) = timed(batch_path, zd, thetas, sigma_plus)
        dv = float(np.abs(v_s - v_b).max() / np.abs(v_s).max())
        dt = float(np.abs(time_s - time_b).max() / time_s[-1])
        print(f"| {name} | {t_s:.3f} | {t_b:.4f} | {t_s / t_b:.0f} | {dv:.1e} / {dt:.1e} |")


if __name__ == "__main__":
    main()
