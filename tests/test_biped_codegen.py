"""The generated model: the generalized-Acrobot terms of section 3.2 for any number of constrained joints,
Taylor jets, and the constrained motion (3.41)-(3.48), on the 4-link and the 5-link."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.integrate import solve_ivp

from walkctl.numerics import jets
from walkctl.numerics.jets import Jet
from walkctl.robots.biped_codegen import generated_paths

from .conftest import ROOT, load_robot


def _polys(n):
    """Generic constraints phi_k(q2), k = 3..n: distinct polynomials in q2 - pi."""
    coeffs = ([-0.05, 0.12, 0.3, -0.4], [0.2, -0.35, 0.5, 0.7], [0.1, 0.25, -0.2, 0.15])
    return [Polynomial(coeffs[i % 3], domain=[math.pi - 1, math.pi + 1], window=[-1, 1]) for i in range(n - 2)]


@pytest.fixture(scope="module", params=["four_link", "five_link"])
def constrained(request):
    robot = load_robot(request.param)
    return robot, _polys(robot.n_dof)


def _phi(polys, q2):
    return tuple(float(v) for p in polys for v in (p(q2), p.deriv()(q2), p.deriv(2)(q2)))


def _psi(polys, q1, q2):
    n = len(polys) + 2
    J = np.zeros((n, 2))
    J[0, 0] = J[1, 1] = 1.0
    for k, p in enumerate(polys):
        J[2 + k, 1] = p.deriv()(q2)
    return np.array([q1, q2, *(p(q2) for p in polys)]), J


def _states(rng, n=8):
    for _ in range(n):
        yield rng.uniform(-0.4, 0.4), math.pi + rng.uniform(-0.6, 0.6), rng.uniform(-2, 2), rng.uniform(-2, 2)


def _coef(x, k):
    return x.c[k] if isinstance(x, Jet) else (x if k == 0 else 0.0)


def test_embedded_terms_against_the_full_model(constrained, rng):
    """Dbar = J^T D J (3.41), hbar = J^T (C qd + G + D (0, 0, phi'' qd2^2)) (corrected (3.42)-(3.43)),
    s = -G1 (docs/thesis-corrections.md item 3) and its total derivatives, by finite differences."""
    robot, polys = constrained
    s_of = lambda q1, q2: -robot.gravity_vector(_psi(polys, q1, q2)[0])[0]  # noqa: E731
    for q1, q2, qd1, qd2 in _states(rng):
        phi = _phi(polys, q2)
        d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess = robot.embedded_terms(q1, q2, qd1, qd2, *phi)
        q, J = _psi(polys, q1, q2)
        qd = J @ [qd1, qd2]
        D = robot.mass_matrix(q)
        np.testing.assert_allclose([[d11, d12], [d12, d22]], J.T @ D @ J, rtol=0, atol=1e-12)
        curvature = np.array([0.0, 0.0, *(phi[3 * k + 2] * qd2 ** 2 for k in range(len(polys)))])
        hbar = J.T @ (robot.bias(q, qd) + D @ curvature)
        np.testing.assert_allclose([h1, h2], hbar, rtol=0, atol=1e-10)
        assert s == pytest.approx(robot.gravity * robot.total_mass * robot.center_of_mass(q)[0], abs=1e-11)
        e = 1e-5
        assert ds1 == pytest.approx((s_of(q1 + e, q2) - s_of(q1 - e, q2)) / (2 * e), rel=1e-8, abs=1e-7)
        assert ds2 == pytest.approx((s_of(q1, q2 + e) - s_of(q1, q2 - e)) / (2 * e), rel=1e-8, abs=1e-7)
        d11_of = lambda x: robot.mass_matrix(_psi(polys, q1, x)[0])[0, 0]  # noqa: E731
        assert dd11 == pytest.approx((d11_of(q2 + e) - d11_of(q2 - e)) / (2 * e), rel=1e-8, abs=1e-7)
        e = 1e-3
        line = [s_of(q1 + k * e * qd1, q2 + k * e * qd2) for k in (-2, -1, 0, 1, 2)]
        fd_hess = (-line[0] + 16 * line[1] - 30 * line[2] + 16 * line[3] - line[4]) / (12 * e * e)
        assert hess == pytest.approx(fd_hess, rel=1e-6, abs=1e-5)


def test_generated_code_runs_on_jets(constrained, rng):
    """Only + - * / and the sin/cos passed in: jets give the values and the directional derivatives."""
    robot, polys = constrained
    for q1, q2, qd1, qd2 in _states(rng, 2):
        xs = (q1, q2, qd1, qd2, *_phi(polys, q2))
        dirs = [0.1 * (k + 1) for k in range(len(xs))]
        ref = robot.embedded_terms(*xs)
        out = robot.embedded_terms(*[Jet([v, d, 0.01]) for v, d in zip(xs, dirs)], sin=jets.sin, cos=jets.cos)
        np.testing.assert_allclose([_coef(o, 0) for o in out], ref, rtol=1e-13, atol=1e-11)
        e = 1e-6
        plus = robot.embedded_terms(*[x + e * d for x, d in zip(xs, dirs)])
        minus = robot.embedded_terms(*[x - e * d for x, d in zip(xs, dirs)])
        np.testing.assert_allclose([_coef(o, 1) for o in out], (np.array(plus) - minus) / (2 * e), rtol=1e-6,
                                   atol=1e-5)


def _constrained_torques(robot, polys, q, qd, tau2):
    """Torques that keep q_k = phi_k(q2) exactly, and the resulting qdd: D qdd + h = B tau, qdd_k = phi' qdd2 +
    phi'' qd2^2."""
    n = robot.n_dof
    m = n - 2
    phi = _phi(polys, q[1])
    B = robot.input_matrix()
    A = np.zeros((n + m, n + m))
    A[:n, :n] = robot.mass_matrix(q)
    A[:n, n:] = -B[:, 1:]
    rhs = list(B[:, 0] * tau2 - robot.bias(q, qd))
    for k in range(m):
        A[n + k, 1] = -phi[3 * k + 1]
        A[n + k, 2 + k] = 1.0
        rhs.append(phi[3 * k + 2] * qd[1] ** 2)
    sol = np.linalg.solve(A, np.array(rhs))
    return sol[:n], np.concatenate(([tau2], sol[n:]))


def test_constrained_motion_follows_the_generalized_acrobot(constrained):
    """The full biped under torques holding its constraints: (q1, q2) obey Dbar qbar'' + hbar = (0, u),
    u = tau2 + sum phi_k' tau_k (3.41)-(3.47)."""
    robot, polys = constrained
    n = robot.n_dof

    def hip_torque(t):
        return 3.0 * math.sin(4.0 * t) - 1.0

    def rhs(t, x):
        qdd, _ = _constrained_torques(robot, polys, x[:n], x[n:], hip_torque(t))
        return np.concatenate((x[n:], qdd))

    q0, J0 = _psi(polys, -0.15, math.pi + 0.3)
    x0 = np.concatenate((q0, J0 @ [1.0, -1.5]))
    T = 0.5
    sol = solve_ivp(rhs, (0, T), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success
    h = 1e-4

    def fd(f, t):
        return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)

    worst = 0.0
    for t in np.linspace(0.05, T - 0.05, 8):
        q, qd = sol.sol(t)[:n], sol.sol(t)[n:]
        phi = _phi(polys, q[1])
        for k in range(n - 2):
            assert abs(q[2 + k] - phi[3 * k]) < 1e-9  # on the constraint
        qbar_dd = fd(lambda tt: sol.sol(tt)[n:n + 2], t)
        _, tau = _constrained_torques(robot, polys, q, qd, hip_torque(t))
        u = tau[0] + sum(phi[3 * k + 1] * tau[1 + k] for k in range(n - 2))
        d11, d12, d22, _, h1, h2, *_ = robot.embedded_terms(q[0], q[1], qd[0], qd[1], *phi)
        residual = np.array([[d11, d12], [d12, d22]]) @ qbar_dd + [h1, h2] - [0.0, u]
        worst = max(worst, float(np.max(np.abs(residual))))
    assert worst < 1e-6


def test_knees_locked_straight_give_the_acrobot(robot, four_link, rng):
    """docs/thesis-corrections.md item 8: with q3 = q4 = 0 the (q1, q2) block is the Acrobot with the
    equivalent legs (thigh and shank rods of 2.5 kg, 0.5 m make the default 5 kg, 1 m leg)."""
    assert four_link.leg_length == robot.leg_length and four_link.total_mass == pytest.approx(robot.total_mass)
    for _ in range(10):
        q2 = np.array([rng.uniform(-0.4, 0.4), math.pi + rng.uniform(-0.6, 0.6)])
        qd2 = rng.uniform(-2, 2, 2)
        q, qd = np.concatenate((q2, [0.0, 0.0])), np.concatenate((qd2, [0.0, 0.0]))
        np.testing.assert_allclose(four_link.mass_matrix(q)[:2, :2], robot.mass_matrix(q2), atol=1e-12)
        np.testing.assert_allclose(four_link.bias(q, qd)[:2], robot.bias(q2, qd2), atol=1e-12)
        np.testing.assert_allclose(four_link.joint_positions(q)[[0, 2, 4]], robot.joint_positions(q2), atol=1e-14)


def test_printed_relabeling_241_breaks_the_geometry(four_link):
    """docs/thesis-corrections.md item 1: q1~ = pi - q1 - q2 - q3 - q4 of (2.41) does not put the new shank on
    the old one; the derived relabeling does."""
    q = np.array([0.25, math.pi - 0.5, -0.05, 0.1])
    joints = four_link.joint_positions(q)
    printed = np.array([math.pi - q.sum(), 2 * math.pi - q[1], -q[3], -q[2]])
    assert np.max(np.abs(four_link.joint_positions(printed) + joints[4] - joints[::-1])) > 0.1
    derived, _ = four_link.relabel(q, np.zeros(4))
    np.testing.assert_allclose(four_link.joint_positions(derived) + joints[4], joints[::-1], atol=1e-13)


@pytest.mark.parametrize("name", ["acrobot", "four_link", "five_link"])
def test_generated_modules_use_no_powers(name):
    robot = load_robot(name)
    py, nb = generated_paths(robot.topology)
    for path in (py, nb):
        assert "**" not in path.read_text()
    assert "math." not in py.read_text().replace("sin=math.sin", "").replace("cos=math.cos", "").replace(
        "import math", "")


def test_every_generated_entry_point_documents_its_arguments():
    """The generated cfuncs carry the Parameters block of their signature (walkctl.numerics.kernel_data), and it
    names exactly the cfunc's arguments, for every shipped robot table."""
    import inspect

    from walkctl.io.experiment import load_robot_section
    from walkctl.numerics.kernel_data import documented_arguments, kernel_doc
    from walkctl.robots.biped_codegen import load_model

    for table in sorted((ROOT / "configs" / "robots").glob("*.yaml")):
        robot = load_robot_section(table)
        module = load_model(robot.topology, kernels=True)
        for name in ("k_accel", "k_guard", "k_dyn", "k_impact", "k_push", "k_ga"):
            kernel = getattr(module, name)
            params = list(inspect.signature(kernel._pyfunc).parameters)
            assert documented_arguments(kernel_doc(kernel)) == params, (table.name, name, kernel_doc(kernel))
