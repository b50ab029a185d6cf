"""Observers and sensors of Chapter 6."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

import walkctl
from walkctl.io.experiment import load_experiment
from walkctl.linearization.acrobot_xi import AcrobotLinearization
from walkctl.observers.sensors import LaserTriangulation

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_clipped_high_gain_estimates_make_a_large_theta_walk[80.0]',
})


@pytest.fixture(scope="module")
def acrobot(robot):
    return robot


def _observe_along_reference(observer, reference, t_end):
    """Integrate the observer alone along the reference step (a known trajectory with its own torque)."""
    def rhs(t, z):
        x = reference.state(t)
        return observer.derivative(t, x[:2], x[2:], z, reference.tau(t))

    x0 = reference.state(0.0)
    z0 = observer.initial_state(0.0, x0[:2], x0[2:])
    t = np.linspace(0.0, t_end, 201)
    sol = solve_ivp(rhs, (0.0, t_end), z0, method="DOP853", rtol=1e-11, atol=1e-11, t_eval=t)
    errors = np.array([observer.estimation_error(reference.state(ti)[:2], reference.state(ti)[2:], zi)
                       for ti, zi in zip(sol.t, sol.y.T)])
    return sol.t, errors


def _rate(t, e):
    return -np.polyfit(t, np.log(np.abs(e)), 1)[0]


def test_triangulation_is_continuous_at_the_switch_and_within_the_sensitivity_bound():
    s = LaserTriangulation.ideal(leg_length=1.0)
    l_switch = s.l / math.cos(s.alpha)
    assert s.ground_angle(l_switch * (1 + 1e-12)) == pytest.approx(math.pi / 2, abs=1e-5)
    assert s.ground_angle(l_switch * (1 - 1e-12)) == pytest.approx(math.pi / 2, abs=1e-5)
    for l1 in np.linspace(1.05, 6.0, 60):
        h = 1e-6
        numeric = (s.ground_angle(l1 + h) - s.ground_angle(l1 - h)) / (2 * h)
        assert numeric == pytest.approx(s.sensitivity(l1), rel=1e-5, abs=1e-8)  # (6.7)
        assert abs(s.sensitivity(l1)) <= 1 / (s.l * math.sin(s.alpha)) + 1e-12  # (6.8)
    for q1 in np.linspace(-0.4, 0.4, 9):
        assert s.to_state(s.beam_length(q1)) == pytest.approx(q1, abs=1e-12)


def test_reduced_observer_error_decays_at_k2_over_d11(acrobot, reference):
    obs = walkctl.make("observer", "reduced", robot=acrobot, model=reference.robot, k2=10.0, k4=10.0,
                       initial_error=0.5)
    t, e = _observe_along_reference(obs, reference, reference.period)
    lin = AcrobotLinearization(reference.robot)
    inv_d11 = np.array([lin.mu_factors(reference.state(ti)[:2])[1] for ti in t])
    designed = obs.k2 * np.mean(inv_d11)
    assert _rate(t, e[:, 0]) == pytest.approx(designed, rel=0.02)
    # (6.13) exactly: e2 = e2(0) exp(-k2 int 1/d11)
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (inv_d11[1:] + inv_d11[:-1]) * np.diff(t))))
    assert np.allclose(e[:, 0], e[0, 0] * np.exp(-obs.k2 * integral), rtol=1e-3, atol=1e-9)
    assert abs(e[-1, 1]) < 0.01 * abs(e[0, 1])  # e4 follows at about k4, driven by beta(qd_hat) - beta(qd)


@pytest.mark.slow
def test_high_gain_observer_error_decays_at_theta_times_the_placed_poles(acrobot, reference):
    """After the peaking, ||e|| decays at about Theta min|p~|; the nonlinear terms of (6.23) do not scale
    with Theta, so the agreement improves as Theta grows (measured: 0.69 of the design at Theta = 20,
    0.93 at Theta = 40)."""
    ratios = {}
    for theta in (20.0, 40.0):
        obs = walkctl.make("observer", "high_gain", robot=acrobot, model=reference.robot, reference=reference, theta=theta,
                           initial_error=0.2)
        assert np.allclose(np.sort(np.linalg.eigvals(obs.error_matrix).real), theta * np.sort(obs.normalized_poles))
        t, e = _observe_along_reference(obs, reference, 0.5)
        norm = np.linalg.norm(e, axis=1)
        late = t > 0.2
        ratios[theta] = _rate(t[late], norm[late]) / (theta * min(abs(p) for p in obs.normalized_poles))
        assert norm[-1] < 0.1 * norm[0]
    assert 0.5 < ratios[20.0] < 1.0
    assert abs(ratios[40.0] - 1.0) < 0.15 and abs(ratios[40.0] - 1.0) < abs(ratios[20.0] - 1.0)


def _experiment(tmp_path, observer: str, steps: int = 3, controller: str = "analytical",
                saturation: str = "none", trajectory: str = "pseudo_passive", robot: str = "acrobot"):
    path = tmp_path / "obs.yaml"
    path.write_text(f"""name: obs
robot: {robot}
trajectory: {trajectory}
controller: {controller}
observer: {observer}
saturation: {saturation}
simulation: {{steps: {steps}, initial_error: {{velocity: 0.05}}}}
output: {{path: "{tmp_path}/{{name}}.h5"}}
""")
    return load_experiment(path)


def _walk(loaded):
    from walkctl.experiment import build, walk

    built = build(loaded)
    return built, walk(loaded, built)


@pytest.mark.parametrize("observer", ["{kind: reduced, initial_error: 0.0}", "{kind: high_gain, initial_error: 0.0}"])
def test_exact_initial_estimate_reproduces_the_state_feedback_walk(tmp_path, observer):
    _, plain = _walk(_experiment(tmp_path, "none"))
    _, observed = _walk(_experiment(tmp_path, observer))
    assert observed.steps_completed == plain.steps_completed == 3
    assert np.max(np.abs(observed.impacts.qd_minus - plain.impacts.qd_minus)) < 1e-6
    assert np.max(np.abs(observed.qd_hat[-1] - observed.qd[-1])) < 1e-6


def test_estimation_error_through_an_impact_is_bounded_by_the_impact_jacobian(tmp_path, acrobot):
    """Reduced observer: q is measured, so e+ = J e- with J the (xi2, xi4) block of d xi+/d xi- at the impact."""
    built, res = _walk(_experiment(tmp_path, "{kind: reduced, k2: 30, k4: 30, initial_error: 0.05}", steps=2,
                                   saturation="{kind: clip, tau_max: 20}"))
    assert res.steps_completed >= 1
    lin, obs = AcrobotLinearization(built.model), built.observer
    i = int(np.flatnonzero(res.step == 0)[-1])
    q, qd, z = res.q[i], res.qd[i], res.z[i]
    e_minus = obs.estimation_error(q, qd, z)
    xi = lin.xi(q, qd)

    def post(x2, x4):
        qd_ = np.linalg.solve(lin.phi2(q), [x2, x4])
        qp, qdp = acrobot.impact_map(q, qd_)
        return lin.xi(qp, qdp)[[1, 3]]

    h = 1e-6
    J = np.column_stack([(post(xi[1] + h * d[0], xi[3] + h * d[1]) - post(xi[1] - h * d[0], xi[3] - h * d[1])) / (2 * h)
                         for d in np.eye(2)])
    qp, qdp = acrobot.impact_map(q, qd)
    e_plus = obs.impact(q, qd, z) + np.array([obs.k2 * lin.xi(qp, qdp)[0], obs.k4 * lin.xi(qp, qdp)[2]]) \
        - lin.xi(qp, qdp)[[1, 3]]
    assert np.linalg.norm(e_plus) <= np.linalg.norm(J, 2) * np.linalg.norm(e_minus) * (1 + 1e-3) + 1e-9
    assert np.allclose(e_plus, J @ e_minus, rtol=1e-3, atol=1e-6 * np.linalg.norm(e_minus))


def test_noise_seeds_make_runs_reproducible_bit_for_bit(tmp_path):
    noisy = ("{kind: reduced, initial_error: 0.1, sensors: {q_hip: {kind: encoder, noise_std: 0.001, sample_rate: 500, "
             "seed: SEED}}}")
    _, a = _walk(_experiment(tmp_path, noisy.replace("SEED", "7"), steps=1))
    _, b = _walk(_experiment(tmp_path, noisy.replace("SEED", "7"), steps=1))
    _, c = _walk(_experiment(tmp_path, noisy.replace("SEED", "8"), steps=1))
    assert np.array_equal(a.q, b.q) and np.array_equal(a.qd_hat, b.qd_hat) and np.array_equal(a.t, b.t)
    assert not np.array_equal(a.qd_hat[-1], c.qd_hat[-1])


@pytest.mark.slow
def test_four_link_high_gain_observer_estimates_q1(tmp_path):
    """Section 6.1.3 through the embedding: q1 is estimated, everything else is measured.  (With 20 % initial
    error the peaking of the estimate throws this 4-link gait off in its first step; 5 % is used here.)"""
    loaded = _experiment(tmp_path, "{kind: high_gain, theta: 20, initial_error: 0.05}", steps=1,
                         trajectory="four_link_pseudo_passive", robot="four_link")
    built, res = _walk(loaded)
    assert res.steps_completed == 1 and res.q_hat.shape[1] == 4
    err = np.abs(res.q_hat[:, 0] - res.q[:, 0])
    early, late = res.t_step < 0.1, res.t_step > 0.4
    assert err[early].max() > 1e-3 and err[late].max() < 0.05 * err[early].max()
    assert np.array_equal(res.q_hat[:, 1:], res.q[:, 1:])  # the actuated angles are measured


def test_noise_without_a_sample_rate_is_a_config_error_naming_the_field(tmp_path):
    from walkctl.exceptions import ConfigError

    with pytest.raises(ConfigError, match="sample_rate"):
        _experiment(tmp_path, "{kind: reduced, sensors: {q_hip: {kind: encoder, noise_std: 0.001}}}")


@pytest.mark.parametrize("mode,walks", [("hold", True), ("continue", False)])
def test_thesis_observer_gains_walk_when_the_controller_clock_holds_at_T(mode, walks):
    """docs/observers.md, "The controller past T": with k2 = k4 = 10 and 50 % initial estimate error the steps
    outlast T; on the reference's continuation mu_bar2 crosses zero at 1.13 T and the analytical law falls in
    its second step; with the clock held at T it walks 20 steps."""
    import warnings

    from walkctl.experiment import build, walk
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / "acrobot_reduced_observer_thesis_gains.yaml",
                                 ["controller={kind: analytical, theta: 10}", f"simulation.reference_end={mode}",
                                  "simulation.engine=compiled"])
    res = walk(loaded, build(loaded))
    assert (res.status == "completed") is walks, res.message
    if not walks:  # the unsaturated law runs away on its way to the singular set (issue 16: it ended there)
        assert res.steps_completed == 1 and res.status == "diverged", res.message


@pytest.mark.parametrize("engine", ["compiled", "scipy"])
@pytest.mark.slow
def test_a_design_dividing_by_mu_bar2_ends_at_its_own_singularity_on_the_continuation(engine):
    """Under reference_end: continue the extended law (5.24) divides by mu_bar2, which vanishes on the
    multi-step reference's continuation at 1.13 T: with the observer's slow steps the walk ends there, at the
    zero of mu_bar2 itself, as controller_singular (not as the linearization's singular set), in both engines."""
    import warnings

    from walkctl.experiment import build, walk
    from walkctl.io.experiment import load_experiment
    from walkctl.trajectories.derivatives import mu_bar2_zero

    from .conftest import ROOT

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / "acrobot_reduced_observer.yaml",
                                 ["controller=extended_analytical", "simulation.reference_end=continue",
                                  f"simulation.engine={engine}", "simulation.steps=2"])
    built = build(loaded)
    T = built.reference.period
    zero = mu_bar2_zero(built.reference, 2 * T)
    assert zero is not None and 1.1 * T < zero < 1.2 * T
    d = built.reference.mu_derivatives(np.array([zero]), 1)[0]
    assert abs(d[1, 0] + d[0, 0] * d[2, 0] - d[2, 1]) < 1e-9
    assert built.controller_horizon == zero and not built.conditions_used.holds
    res = walk(loaded, built)
    assert res.status == "controller_singular" and "mu_bar2" in res.message, res.message
    assert res.t_step[-1] == pytest.approx(zero, abs=1e-9)


def test_design_conditions_are_checked_over_the_held_window():
    """Under hold the Theorem 5.6.1 bounds are re-checked on [0, hold_after T]: mu_bar2 shrinks towards its
    zero past T, so M_2 there is below the [0, T] value, and still positive (the build refuses otherwise)."""
    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    built = build(load_experiment(ROOT / "experiments" / "chapter5_tilde_analytical.yaml"))
    T = built.reference.period
    assert built.window_end == pytest.approx(1.05 * T) and built.controller_horizon == np.inf
    inside, used = built.controller.bounds, built.conditions_used
    assert used.holds and 0 < used.M2_lower < inside.M2_lower and used.M1 >= inside.M1


def test_estimation_error_of_sampled_sensors_uses_each_samples_measurement(tmp_path):
    """The stored (e2, e4) of a reduced observer on 100 Hz sample-and-hold sensors equal
    xi(q_hat, qd_hat) - xi(q, qd) at every sample (the estimate's own measurement, not the sensors' last one)."""
    import warnings

    import h5py

    from walkctl.experiment import run_simulation
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    sensors = ("{q_pivot: {kind: laser_triangulation, sample_rate: 100, noise_std: 0.001, seed: 3}, "
               "q_hip: {kind: encoder, sample_rate: 100, noise_std: 0.001, seed: 4}}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / "acrobot_reduced_observer.yaml",
                                 [f"observer.sensors={sensors}", "simulation.steps=1"])
    run = run_simulation(loaded, output=tmp_path / "r.h5")
    res = run.result
    lin = AcrobotLinearization(run.built.model)
    with h5py.File(run.path) as f:
        stored = f["simulation/estimation_error"][()]
    expected = np.array([lin.xi(qh, qdh)[[1, 3]] - lin.xi(q, qd)[[1, 3]]
                         for q, qd, qh, qdh in zip(res.q, res.qd, res.q_hat, res.qd_hat)])
    np.testing.assert_allclose(stored, expected, rtol=1e-9, atol=1e-9)
    assert np.ptp(res.q_hat[:, 0] - res.q[:, 0]) > 1e-4  # the held measurement differs from the true q1


@pytest.mark.parametrize("theta", [40.0, 80.0])
def test_clipped_high_gain_estimates_make_a_large_theta_walk(theta):
    """Khalil's saturation of the estimates outside a compact set (``estimate_margin``): unclipped, the peaking
    estimate (|e| about 5e14 at Theta = 40) drives beta(eta_hat) off and the loop diverges in the first step;
    clipped, Theta = 20 to 320 all walk 20 steps (docs/observers.md), here 40 and 80."""
    import warnings

    from walkctl.experiment import build, walk

    from .conftest import ROOT

    out = {}
    for margin in ("null", "5"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            loaded = load_experiment(ROOT / "experiments" / "acrobot_high_gain_observer.yaml",
                                     [f"observer.theta={theta}", f"observer.estimate_margin={margin}",
                                      "simulation.engine=compiled"])
        out[margin] = walk(loaded, build(loaded)).status
    assert out == {"null": "integration_failed", "5": "completed"}


def _four_link_observer(*overrides):
    import warnings

    from walkctl.experiment import build
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(ROOT / "experiments" / "four_link_high_gain_observer.yaml", list(overrides))
    return loaded, build(loaded)


@pytest.mark.slow
def test_four_link_observer_term_off_the_constraints_is_the_robots_own_eta_dynamics():
    """delta = Phi_2 (qdd_robot - qdd_embedded) vanishes when the knees move on their constraints (knee torques
    that keep phi_k'' qd2^2 + phi_k' qdd2), and off them (knees bent 0.05 rad, rates 0.6 rad/s off: an impact's
    jump) chain + delta is exactly d/dt (xi2, xi4) along the 4-link, checked by central differences."""
    loaded, built = _four_link_observer()
    obs, model, robot = built.observer, built.model, built.robot
    x = built.reference.full_state(0.3 * built.reference.period)
    q, qd = x[:4].copy(), x[4:].copy()

    def u_of(tau):
        return tau[0] + sum(s * t for s, t in zip(model.constraint_values(q[1])[1::3], tau[1:]))

    # knee torques keeping the constraints at the acceleration level: qdd is affine in tau
    c = model.constraint_values(q[1])
    def knee_residual(tau):
        qdd = robot.acceleration(q, qd, tau)
        return np.array([qdd[2 + k] - c[3 * k + 2] * qd[1] ** 2 - c[3 * k + 1] * qdd[1] for k in range(2)])
    base = np.array([3.0, 0.0, 0.0])
    J = np.column_stack([knee_residual(base + e) - knee_residual(base) for e in np.eye(3)[1:]])
    tau = base.copy()
    tau[1:] = np.linalg.solve(J, -knee_residual(base))
    np.testing.assert_allclose(knee_residual(tau), 0.0, atol=1e-8)
    np.testing.assert_allclose(obs.off_constraint_terms(q, qd, tau, u_of(tau)), 0.0, atol=1e-7)
    q[2:] += (0.05, -0.03)
    qd[2:] += (0.6, 0.2)
    tau = np.array([3.0, -2.0, 1.5])
    qdd = robot.acceleration(q, qd, tau)
    h = 1e-6
    eta = lambda s: obs.exact_state(q + s * qd, qd + s * qdd)  # noqa: E731
    along = (eta(h) - eta(-h)) / (2 * h)
    _, _, x3, _, alpha, beta, _ = obs.lin._xi_alpha_beta(q[0], q[1], qd[0], qd[1])
    chain = np.array([x3, beta + alpha * u_of(tau)])
    delta = obs.off_constraint_terms(q, qd, tau, u_of(tau))
    assert np.abs(delta).max() > 1.0
    np.testing.assert_allclose(chain + delta, along[[1, 3]], rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("engine", ["compiled", "scipy"])
@pytest.mark.slow
def test_four_link_observer_converges_through_impacts_with_the_robots_dynamics(engine):
    """docs/observers.md: with dynamics: robot the q1 error falls from 0.047 rad in step 1 to below 1e-5 after
    two impacts; with the thesis's embedded model it grows after every impact and the walk fails in step 3."""
    from walkctl.experiment import walk

    loaded, built = _four_link_observer(f"simulation.engine={engine}", "simulation.steps=4")
    res = walk(loaded, built)
    assert res.status == "completed", res.message
    err = np.abs(res.q_hat[:, 0] - res.q[:, 0])
    assert err[res.step == 0].max() > 0.01 and err[res.step >= 2].max() < 1e-5
    loaded, built = _four_link_observer(f"simulation.engine={engine}", "simulation.steps=4",
                                        "observer.dynamics=embedded")
    res = walk(loaded, built)
    assert not res.success and res.steps_completed == 2, res.message
    err = np.abs(res.q_hat[:, 0] - res.q[:, 0])
    assert err[res.step == 1].max() > 0.05


# ------------------------------------------------------------------------------- kernels against their oracles
#: sampled, noisy, biased sensors on every measured signal, so that the latch and the held samples are compared too
_SAMPLED = {"reduced": "{q_pivot: {kind: laser_triangulation, sample_rate: 200, noise_std: 0.002, bias: 0.01, seed: 4}, "
                       "q_hip: {kind: encoder, sample_rate: 500, noise_std: 0.001, seed: 5}}",
            "high_gain": "{q_hip: {kind: encoder, sample_rate: 500, noise_std: 0.001, bias: -0.01, seed: 2}, "
                         "qd_pivot: {kind: gyroscope, sample_rate: 1000, noise_std: 0.01, seed: 3}}"}
_GAITS = (("acrobot", "pseudo_passive"), ("four_link", "four_link_pseudo_passive"))
_OBSERVER_CACHE: dict = {}


def _observer_block(name: str) -> dict:
    from .conftest import ROOT

    return yaml.safe_load((ROOT / "configs" / "observers" / f"{name}.yaml").read_text())


def _built_with_observer(robot: str, gait: str, observer: dict, fresh: bool = False):
    """The experiment of ``robot``, ``gait`` with the analytical controller and ``observer``; None where the
    observer refuses the robot (the reduced observer on the 4-link).  The parts are shared between calls (the
    observer too) unless ``fresh``."""
    from walkctl.exceptions import ConfigError
    from walkctl.experiment.build import BuildCache, build

    from .conftest import ROOT

    cache = BuildCache(max_entries=0) if fresh else _OBSERVER_CACHE.setdefault("cache", BuildCache())
    data = {"name": f"oracle-{robot}", "robot": robot, "trajectory": gait, "controller": {"kind": "analytical"},
            "observer": observer, "saturation": "none", "simulation": {"steps": 1}}
    try:
        return build(load_experiment(data, source=ROOT / "experiments" / "check.yaml"), cache=cache)
    except ConfigError as exc:
        assert "observer.kind" in str(exc)
        return None


def _observer_cases():
    for robot, gait in _GAITS:
        for name in ("none", "reduced", "high_gain"):
            yield pytest.param(robot, gait, name, False, id=f"{robot}-{name}")
            if name in _SAMPLED and not (robot == "four_link" and name == "reduced"):
                yield pytest.param(robot, gait, name, True, id=f"{robot}-{name}-sampled")


@pytest.mark.parametrize("robot_name, gait, name, sampled", list(_observer_cases()))
def test_observer_kernels_agree_with_their_oracles(robot_name, gait, name, sampled):
    """Each shipped observer block (configs/observers), ideal and on sampled, noisy sensors: the cfuncs the
    engines run (estimate, derivative, impact, latch) equal the Python laws kept as oracles at 300 random
    states, to 1e-10 relative (walkctl.experiment.check.check_observer_kernel)."""
    from walkctl.experiment.check import PluginCheck, check_observer_kernel

    block = _observer_block(name)
    if sampled:
        block["sensors"] = yaml.safe_load(_SAMPLED[name])
    built = _built_with_observer(robot_name, gait, block)
    if built is None:  # refused at build, naming the field: section 6.1.1 is for a two-joint biped
        assert (robot_name, name) == ("four_link", "reduced")
        return
    report = PluginCheck(f"observer/{name}")
    check_observer_kernel(built.observer, built, f"{robot_name}/{gait}", report, 300, 7)
    assert [c.name.split()[-3] for c in report.checks] == ["estimate", "derivative", "impact", "latch"]
    assert report.passed, report.summary()
    if sampled:  # the latch compared real samples: S holds them
        obs = built.observer
        held = [v for v, s in zip(obs.sensor_state, obs.kernel_sensors) if s.sample_rate]
        assert len(held) == 2 and all(v != 0.0 for v in held)


def test_a_perturbed_observer_oracle_is_detected():
    """An oracle off by 1e-8 relative in one entry of z' fails the derivative's check, and only it."""
    from walkctl.experiment.check import PluginCheck, check_observer_kernel

    built = _built_with_observer("acrobot", "pseudo_passive", _observer_block("reduced"))
    obs = built.observer
    exact = obs.oracle_derivative
    obs.oracle_derivative = lambda *a: exact(*a) * np.array([1.0, 1.0 + 1e-8])
    report = PluginCheck("observer/reduced")
    try:
        check_observer_kernel(obs, built, "acrobot", report, 20, 0)
    finally:
        del obs.oracle_derivative
    failed = [c.name for c in report.checks if not c.passed]
    assert failed == ["acrobot observer derivative vs oracle"], report.summary()


def test_an_observer_pickles_without_its_compiled_evaluator_and_keeps_its_samples():
    import pickle

    built = _built_with_observer("acrobot", "pseudo_passive", {**_observer_block("reduced"),
                                                               "sensors": yaml.safe_load(_SAMPLED["reduced"])})
    obs = built.observer
    x = built.reference.state(0.1)
    obs.latch(0.1, x[:2], x[2:])
    z = obs.exact_state(x[:2], x[2:])
    copy = pickle.loads(pickle.dumps(obs))
    assert "_compiled_observer" not in copy.__dict__
    np.testing.assert_array_equal(copy.sensor_state, obs.sensor_state)
    np.testing.assert_array_equal(copy.derivative(0.1, x[:2], x[2:], z, np.array([1.0])),
                                  obs.derivative(0.1, x[:2], x[2:], z, np.array([1.0])))


def test_sampled_sensors_read_before_their_first_sample_are_an_error():
    built = _built_with_observer("acrobot", "pseudo_passive", {**_observer_block("reduced"),
                                                               "sensors": yaml.safe_load(_SAMPLED["reduced"])},
                                 fresh=True)
    x = built.reference.state(0.1)
    with pytest.raises(RuntimeError, match="before their first sample"):
        built.observer.estimate(0.1, x[:2], x[2:], np.zeros(2))
