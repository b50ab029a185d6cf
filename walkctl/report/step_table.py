"""A walk step by step: the per-step numbers behind the figures, for the run's page and the Python API.

:func:`step_columns` gives one value per step (the impact time, the step's duration, the tracking error, the peak
torque, the errors of xi at the impact, the swing-foot clearance and the hypotheses of section 2.2), each with a
description that ends in its units; ``walkctl.api.Walk.to_dataframe()`` and the HTML page
(:mod:`walkctl.report.run_page`) both show them.
"""

from __future__ import annotations

import numpy as np

from ..analysis.hypotheses import HYPOTHESIS_METRICS
from ..io.files.walk import WalkData


def pad(values: np.ndarray, n: int) -> np.ndarray:
    """``values`` (rows first) as float, cut or padded with NaN rows to ``n`` rows."""
    v = np.asarray(values, dtype=float)
    if len(v) >= n:
        return v[:n]
    out = np.full((n, *v.shape[1:]), np.nan)
    out[:len(v)] = v
    return out


def n_steps(data: WalkData) -> int:
    """Steps of the walk: those with samples, impacts or per-step analysis (the last one may be unfinished)."""
    n = int(data.step.max()) + 1 if data.step.size else 0
    return max([n, len(data.impacts["t"])] + [len(v) for v in data.analysis.values()])


def reference_at_samples(data: WalkData) -> tuple[np.ndarray, np.ndarray]:
    """The reference's q and qd at each sample's controller clock ``t_step`` (the end values held past T)."""
    ref = data.reference
    n = data.q.shape[1] if data.q.ndim == 2 else 0
    if not ref["t"].size or ref["q"].shape[-1] != n:
        return np.full(data.q.shape, np.nan), np.full(data.q.shape, np.nan)
    tq = data.t_step
    q = np.column_stack([np.interp(tq, ref["t"], ref["q"][:, j]) for j in range(n)]).reshape(-1, n)
    qd = np.column_stack([np.interp(tq, ref["t"], ref["qd"][:, j]) for j in range(n)]).reshape(-1, n)
    return q, qd


def step_columns(data: WalkData) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Per-step columns (each of length :func:`n_steps`) and their descriptions with units."""
    n = n_steps(data)
    steps = data.step.astype(int) if data.step.size else np.zeros(0, int)
    q_ref, _ = reference_at_samples(data)
    err = np.linalg.norm(data.q - q_ref, axis=1) if data.q.size else np.zeros(0)
    tau = np.abs(data.tau).reshape(len(data.t), -1) if data.tau.size else np.zeros((len(data.t), 0))
    req = np.abs(data.tau_requested).reshape(len(data.t), -1) if data.tau_requested.size else tau[:, :0]
    rms = np.full(n, np.nan)
    peak = np.full(n, np.nan)
    peak_req = np.full(n, np.nan)
    for k in range(n):
        mask = steps == k
        if mask.any():
            rms[k] = float(np.sqrt(np.mean(err[mask] ** 2)))
            if tau.shape[1]:
                peak[k] = float(tau[mask].max())
            if req.shape[1] and len(req) == len(mask):
                peak_req[k] = float(req[mask].max())
    a = data.analysis

    def norms(name: str) -> np.ndarray:
        v = np.asarray(a.get(name, np.zeros((0, 4))), dtype=float)
        return np.linalg.norm(v.reshape(len(v), -1), axis=1) if v.size else np.zeros(0)

    cols = {
        "impact_time": pad(data.impacts["t"], n),
        "duration": pad(a.get("step_durations", np.zeros(0)), n),
        "rms_tracking_error": rms,
        "peak_torque": peak,
        "peak_requested_torque": peak_req,
        "saturated_fraction": pad(a.get("saturated_fraction", np.zeros(0)), n),
        "xi_error_after_impact": pad(norms("xi_error_after_impact"), n),
        "xi_error_before_impact": pad(norms("xi_error_before_impact"), n),
        "swing_foot_clearance": pad(a.get("swing_foot_clearance", np.zeros(0)), n),
        **{k: pad(a.get(k, np.zeros(0)), n) for k in HYPOTHESIS_METRICS},
    }
    described = {
        "impact_time": "time of the step's impact [s]",
        "duration": "time from the previous impact (or the start) to the step's impact [s]",
        "rms_tracking_error": "RMS over the step of ||q - q_ref(t_step)|| [rad]",
        "peak_torque": "largest |applied torque| in the step [N m]",
        "peak_requested_torque": "largest |torque the controller asked for| in the step [N m]",
        "saturated_fraction": "share of the step's samples at which the saturation clipped a request [1]",
        "xi_error_after_impact": "||xi - xi_ref(0)|| right after the step's impact, xi of (3.29) in mixed units [1]",
        "xi_error_before_impact": "||xi - xi_ref(t)|| just before the step's impact, xi of (3.29) in mixed units "
                                  "[1]",
        "swing_foot_clearance": "lowest swing-foot height away from lift-off and touch-down [m]",
        **HYPOTHESIS_METRICS,
    }
    return cols, described
