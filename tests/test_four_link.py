"""Physics of the 4-link model (section 2.1.2), its impact (2.30)-(2.36) and relabeling
(2.41)-(2.42), the embedded Acrobot of section 3.2 and the generated code."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.integrate import solve_ivp

from walkctl.robots import _four_link_generated as gen
from walkctl.robots.acrobot import Acrobot
from walkctl.robots.four_link import ANGLE_MAP, FourLink, FourLinkParameters
from walkctl.robots.four_link_codegen import generate_source
from walkctl.robots.planar_chain import PlanarChain
from walkctl.trajectories import jets
from walkctl.trajectories.jets import Jet

UPRIGHT = np.array([0.0, math.pi, 0.0, 0.0])

# knee constraints for the embedded Acrobot: generic polynomials in q2 - pi
PHI3 = Polynomial([-0.05, 0.12, 0.3, -0.4], domain=[math.pi - 1, math.pi + 1], window=[-1, 1])
PHI4 = Polynomial([0.2, -0.35, 0.5, 0.7], domain=[math.pi - 1, math.pi + 1], window=[-1, 1])


@pytest.fixture(scope="module")
def four_link() -> FourLink:
    return FourLink.create()


def _states(rng, n=20):
    for _ in range(n):
        yield UPRIGHT + rng.uniform(-0.8, 0.8, size=4), rng.uniform(-3, 3, size=4)


def _random_chain(rng) -> tuple[tuple[float, ...], PlanarChain]:
    """All 18 parameters distinct, so that no swapped symbol can hide behind symmetric legs."""
    links = [(rng.uniform(1, 4), rng.uniform(0.3, 0.7), rng.uniform(0.05, 0.3), rng.uniform(0.01, 0.1))
             for _ in range(4)]
    m_hip, g = rng.uniform(1, 10), rng.uniform(5, 15)
    p = tuple(v for link in links for v in link) + (m_hip, g)
    arr = np.array(links)
    chain = PlanarChain(angle_map=ANGLE_MAP, lengths=arr[:, 1], com=arr[:, 2], masses=arr[:, 0],
                        inertias=arr[:, 3], joint_masses=np.array([0.0, 0.0, m_hip, 0.0, 0.0]), gravity=g)
    return p, chain


def _full(upper):
    d00, d01, d02, d03, d11, d12, d13, d22, d23, d33 = upper
    return np.array([[d00, d01, d02, d03], [d01, d11, d12, d13], [d02, d12, d22, d23], [d03, d13, d23, d33]])


def _coef(x, k):
    """Taylor coefficient k of a jet; outputs that do not depend on the inputs come back as floats."""
    return x.c[k] if isinstance(x, Jet) else (x if k == 0 else 0.0)


def _line_jets(q, v, order=2):
    """Jets of q + t v at t = 0."""
    return [Jet([qi, vi] + [0.0] * (order - 1)) for qi, vi in zip(q, v)]


# ------------------------------------------------------------------ D, C, G against the chain
def test_generated_terms_match_planar_chain_for_generic_parameters(rng):
    for _ in range(5):
        p, chain = _random_chain(rng)
        for q, qd in _states(rng, 5):
            D = _full(gen.mass_matrix_terms(p, *q))
            G = np.array(gen.gravity_terms(p, *q))
            np.testing.assert_allclose(D, chain.mass_matrix(q), rtol=0, atol=1e-12)
            np.testing.assert_allclose(G, chain.gravity_vector(q), rtol=0, atol=1e-12)
            C = np.array(gen.coriolis_terms(p, *q, *qd), dtype=float).reshape(4, 4)
            np.testing.assert_allclose(gen.bias_terms(p, *q, *qd), C @ qd + G, rtol=0, atol=1e-11)
            both = gen.dynamics_terms(p, *q, *qd)
            np.testing.assert_allclose(both[:10], gen.mass_matrix_terms(p, *q), rtol=0, atol=1e-13)
            np.testing.assert_allclose(both[10:], gen.bias_terms(p, *q, *qd), rtol=0, atol=1e-12)


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_model_matches_planar_chain(hip_mass, rng):
    robot = FourLink.create(hip_mass=hip_mass)
    for q, qd in _states(rng):
        np.testing.assert_allclose(robot.mass_matrix(q), robot.chain.mass_matrix(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.gravity_vector(q), robot.chain.gravity_vector(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.bias(q, qd), robot.coriolis_matrix(q, qd) @ qd + robot.gravity_vector(q),
                                   rtol=0, atol=1e-11)


def test_coriolis_makes_Ddot_minus_2C_skew(rng):
    p, _ = _random_chain(rng)
    for q, qd in _states(rng):
        # Ddot by the chain rule: D evaluated on the jets of q + t qd
        Ddot = _full([_coef(d, 1) for d in gen.mass_matrix_terms(p, *_line_jets(q, qd), sin=jets.sin, cos=jets.cos)])
        N = Ddot - 2 * np.array(gen.coriolis_terms(p, *q, *qd), dtype=float).reshape(4, 4)
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-12)
        assert np.max(np.abs(N)) > 1e-3  # the skew part itself is not trivially zero


def test_gravity_is_gradient_of_potential(four_link, rng):
    for q, _ in _states(rng, 5):
        grad = [(four_link.chain.potential_energy(q + 1e-6 * e) - four_link.chain.potential_energy(q - 1e-6 * e)) / 2e-6
                for e in np.eye(4)]
        np.testing.assert_allclose(four_link.gravity_vector(q), grad, rtol=1e-8, atol=1e-8)


def test_acceleration_solves_the_equations_of_motion(four_link, rng):
    B = four_link.input_matrix()
    assert B.shape == (4, 3)
    np.testing.assert_array_equal(B, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    for q, qd in _states(rng, 5):
        tau = rng.normal(size=3)
        qdd = four_link.acceleration(q, qd, tau)
        res = four_link.mass_matrix(q) @ qdd + four_link.bias(q, qd) - B @ tau
        np.testing.assert_allclose(res, 0.0, atol=1e-11)


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_energy_conserved_in_zero_torque_swing(hip_mass):
    robot = FourLink.create(hip_mass=hip_mass)
    zero = np.zeros(3)

    def rhs(t, x):
        return np.concatenate((x[4:], robot.acceleration(x[:4], x[4:], zero)))

    x0 = np.array([-0.2, math.pi + 0.4, -0.1, 0.3, 1.2, -0.5, 0.8, -1.1])
    sol = solve_ivp(rhs, (0, 1.0), x0, method="DOP853", rtol=1e-11, atol=1e-11, dense_output=True)
    energies = np.array([robot.energy(x[:4], x[4:]) for x in sol.sol(np.linspace(0, 1, 200)).T])
    drift = np.max(np.abs(energies - energies[0])) / abs(energies[0])
    assert drift < 1e-8
    # the knees really moved: this is not the Acrobot in disguise
    assert np.ptp(sol.y[2]) > 0.1 and np.ptp(sol.y[3]) > 0.1


# ------------------------------------------------------------------ knees locked = Acrobot
@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_knees_locked_straight_give_the_default_acrobot(hip_mass, rng):
    """NOTES item 8: with q3 = q4 = 0 the (q1, q2) block is the Acrobot with the equivalent legs."""
    acrobot = Acrobot.create(hip_mass=hip_mass)
    a = acrobot.params
    robot = FourLink.create(hip_mass=hip_mass)  # defaults: two uniform 2.5 kg, 0.5 m rods per leg
    assert (a.m1, a.l1, a.lc1, a.I1) == (5.0, 1.0, 0.5, pytest.approx(5.0 / 12.0))
    assert robot.leg_length == a.l1
    assert robot.total_mass == pytest.approx(a.total_mass)
    for q2, qd2 in _states(rng):
        q = np.array([q2[0], q2[1], 0.0, 0.0])
        qd = np.array([qd2[0], qd2[1], 0.0, 0.0])
        np.testing.assert_allclose(robot.mass_matrix(q)[:2, :2], acrobot.mass_matrix(q[:2]), rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.gravity_vector(q)[:2], acrobot.gravity_vector(q[:2]), rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.bias(q, qd)[:2],
                                   acrobot.coriolis_matrix(q[:2], qd[:2]) @ qd[:2] + acrobot.gravity_vector(q[:2]),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.joint_positions(q)[[0, 2, 4]], acrobot.joint_positions(q[:2]), atol=1e-14)
        np.testing.assert_allclose(robot.center_of_mass(q), acrobot.center_of_mass(q[:2]), atol=1e-14)


def test_parameters_describe_two_identical_legs():
    prm = FourLinkParameters(m_shank=3.0, m_thigh=4.0, l_shank=0.45, l_thigh=0.55, c_shank=0.2, c_thigh=0.3,
                             I_shank=0.05, I_thigh=0.08, m_hip=7.0, g=9.81, slope=0.0)
    assert prm.p == pytest.approx((3.0, 0.45, 0.2, 0.05, 4.0, 0.55, 0.3, 0.08, 4.0, 0.55, 0.25, 0.08,
                                   3.0, 0.45, 0.25, 0.05, 7.0, 9.81), abs=1e-15)
    assert len(prm.p) == len(gen.PARAMETER_NAMES)
    assert FourLink(prm).symmetric_legs
    assert prm.total_mass == pytest.approx(21.0)


def test_create_fields_and_defaults():
    robot = FourLink.create()
    prm = robot.params
    assert (prm.m_shank, prm.l_shank, prm.c_shank, prm.I_shank) == (2.5, 0.5, 0.25, pytest.approx(2.5 * 0.25 / 12))
    assert (prm.m_thigh, prm.l_thigh, prm.c_thigh, prm.I_thigh) == (2.5, 0.5, 0.25, pytest.approx(2.5 * 0.25 / 12))
    assert (prm.m_hip, prm.g, prm.slope) == (0.0, 9.81, 0.0)

    class Cfg:
        thigh_mass = 4.0
        hip_mass = 10.0

    built = FourLink.create(config=Cfg(), slope=0.02)
    assert (built.params.m_thigh, built.params.m_hip, built.params.slope) == (4.0, 10.0, 0.02)
    assert built.params.I_thigh == pytest.approx(4.0 * 0.25 / 12)
    with pytest.raises(TypeError):
        FourLink.create(leg_mass=5.0)
    with pytest.raises(ValueError):
        FourLink.create(shank_com=0.6)


# ----------------------------------------------------------------------- kinematics
def test_kinematics(four_link, rng):
    q = UPRIGHT.copy()
    np.testing.assert_allclose(four_link.joint_positions(q), [[0, 0], [0, 0.5], [0, 1], [0, 0.5], [0, 0]], atol=1e-15)
    for q, _ in _states(rng, 5):
        joints = four_link.joint_positions(q)
        assert joints.shape == (5, 2)
        np.testing.assert_allclose(four_link.swing_foot_position(q), joints[4], atol=1e-15)
        assert four_link.swing_foot_height(q) == pytest.approx(joints[4, 1], abs=1e-15)
        assert four_link.swing_foot_forward(q) == pytest.approx(joints[4, 0], abs=1e-15)
        assert four_link.swing_knee_height(q) == pytest.approx(joints[3, 1], abs=1e-15)
        assert four_link.hip_height(q) == pytest.approx(joints[2, 1], abs=1e-15)
        eps = 1e-6
        fd = np.column_stack([(four_link.joint_positions(q + eps * e)[2] - four_link.joint_positions(q - eps * e)[2])
                              / (2 * eps) for e in np.eye(4)])
        np.testing.assert_allclose(four_link.hip_jacobian(q), fd, atol=1e-9)
        fdh = [(four_link.swing_foot_height(q + eps * e) - four_link.swing_foot_height(q - eps * e)) / (2 * eps)
               for e in np.eye(4)]
        np.testing.assert_allclose(four_link.swing_foot_height_gradient(q), fdh, atol=1e-9)


def test_swing_foot_height_on_slope():
    slope = 0.05
    robot = FourLink.create(slope=slope)
    th = 0.2
    q = np.array([slope + th, math.pi - 2 * th, 0.0, 0.0])  # straight legs, symmetric about the ground normal
    assert robot.swing_foot_height(q) == pytest.approx(0.0, abs=1e-14)
    assert robot.swing_foot_forward(q) == pytest.approx(2 * robot.leg_length * math.sin(th))
    assert robot.hip_height(q) == pytest.approx(robot.leg_length * math.cos(th))
    assert robot.swing_knee_height(q) == pytest.approx(robot.params.l_thigh * math.cos(th))


# ---------------------------------------------------------------------------- impact
def _impact_posture(robot, q2=math.pi - 0.5, q3=-0.05, q4=0.1):
    """q1 such that the swing foot is on the (sloped) ground, in front of the stance foot."""
    b = np.array([0.0, q3, q3 + q2, q3 + q2 + q4])
    A, B = robot.chain.lengths @ np.cos(b), robot.chain.lengths @ np.sin(b)
    for phi in (math.atan2(A, B), math.atan2(A, B) + math.pi):
        q = np.array([math.remainder(robot.params.slope + phi, 2 * math.pi), q2, q3, q4])
        if robot.swing_foot_forward(q) > 0:
            assert robot.swing_foot_height(q) == pytest.approx(0.0, abs=1e-14)
            return q
    raise AssertionError("no posture with the swing foot in front")


def _pre_impact_velocities(robot, q, rng, n=10):
    """Forward-walking velocities with the swing foot descending (NOTES item 12)."""
    _, Jj = robot.chain._point_jacobians(q)
    out = []
    while len(out) < n:
        qd = np.array([rng.uniform(0.5, 2), rng.uniform(-2, 1), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)])
        if (Jj[-1] @ qd)[1] < 0:
            out.append(qd)
    return out


def test_relabeling_keeps_geometry(four_link, rng):
    for q, qd in _states(rng):
        joints = four_link.joint_positions(q)
        q_new, _ = four_link.relabel(q, qd)
        new = four_link.joint_positions(q_new) + joints[4]  # new stance foot = old swing foot
        np.testing.assert_allclose(new, joints[::-1], atol=1e-14)
        # the legs are identical, so the centre of mass stays too (swing-side COMs measured from the upper end)
        np.testing.assert_allclose(four_link.center_of_mass(q_new) + joints[4], four_link.center_of_mass(q),
                                   atol=1e-14)
        q_back, _ = four_link.relabel(q_new, qd)
        np.testing.assert_allclose(q_back, q, atol=1e-14)  # an involution


def test_printed_relabeling_241_breaks_the_geometry(four_link):
    """NOTES item 1: q1~ = pi - q1 - q2 - q3 - q4 of (2.41) does not put the new shank on the old one."""
    q = np.array([0.25, math.pi - 0.5, -0.05, 0.1])
    joints = four_link.joint_positions(q)
    printed = np.array([math.pi - q.sum(), 2 * math.pi - q[1], -q[3], -q[2]])
    new = four_link.joint_positions(printed) + joints[4]
    assert np.max(np.abs(new - joints[::-1])) > 0.1


def test_relabeling_of_velocities_is_the_derivative_of_positions(four_link, rng):
    for q, qd in _states(rng, 5):
        eps = 1e-7
        qp, _ = four_link.relabel(q + eps * qd, qd)
        qm, _ = four_link.relabel(q - eps * qd, qd)
        np.testing.assert_allclose((qp - qm) / (2 * eps), four_link.relabel(q, qd)[1], rtol=1e-7, atol=1e-8)


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_impact_conserves_angular_momentum_about_impact_point(hip_mass, rng):
    robot = FourLink.create(hip_mass=hip_mass)
    q = _impact_posture(robot)
    foot = robot.joint_positions(q)[4]
    for qd in _pre_impact_velocities(robot, q, rng):
        before = robot.chain.angular_momentum(q, qd, about=foot)
        qde, _ = robot.chain.impact_velocities(q, qd)
        # just after the impact the old stance foot (the base) moves with qde[4:]
        after = robot.chain.angular_momentum(q, qde[:4], about=foot, base_velocity=qde[4:])
        assert after == pytest.approx(before, rel=1e-12, abs=1e-12)
        # the same after relabeling: the new chain pivots about the old swing foot
        q_new, qd_new = robot.impact_map(q, qd)
        relabeled = robot.chain.angular_momentum(q_new, qd_new, about=np.zeros(2))
        assert relabeled == pytest.approx(before, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_impact_stops_the_old_swing_foot_and_lifts_the_new_one(hip_mass, rng):
    robot = FourLink.create(hip_mass=hip_mass)
    q = _impact_posture(robot)
    De = robot.chain.extended_mass_matrix(q)
    for qd in _pre_impact_velocities(robot, q, rng):
        qde, impulse = robot.chain.impact_velocities(q, qd)
        np.testing.assert_allclose(robot.chain.swing_foot_jacobian(q) @ qde, 0.0, atol=1e-12)  # (2.35)
        assert impulse[1] > 0  # the ground pushes up
        q_new, qd_new = robot.impact_map(q, qd)
        assert robot.swing_foot_height(q_new) == pytest.approx(0.0, abs=1e-14)
        _, Jj = robot.chain._point_jacobians(q_new)
        assert (Jj[-1] @ qd_new)[1] > 0  # the new swing foot leaves the ground
        # the relabeled model carries the post-impact energy of the extended model, which is lower
        kinetic_before = 0.5 * qd @ robot.mass_matrix(q) @ qd
        kinetic_after = 0.5 * qde @ De @ qde
        assert 0.5 * qd_new @ robot.mass_matrix(q_new) @ qd_new == pytest.approx(kinetic_after, rel=1e-12)
        assert kinetic_after < kinetic_before


def test_impact_velocity_matrix_is_linear_map(four_link, rng):
    q = _impact_posture(four_link)
    Phi = four_link.impact_velocity_matrix(q)
    assert Phi.shape == (4, 4)
    qd = rng.normal(size=4)
    np.testing.assert_allclose(Phi @ qd, four_link.impact_map(q, qd)[1], atol=1e-13)


# --------------------------------------------------------------- embedded Acrobot, 3.2
def _phi(q2):
    return tuple(float(f(q2)) for f in (PHI3, PHI3.deriv(), PHI3.deriv(2), PHI4, PHI4.deriv(), PHI4.deriv(2)))


def _psi(q1, q2):
    f3, df3, _, f4, df4, _ = _phi(q2)
    return np.array([q1, q2, f3, f4]), np.array([[1, 0], [0, 1], [0, df3], [0, df4]])


def _s(robot, q1, q2):
    return -robot.gravity_vector(_psi(q1, q2)[0])[0]


def _dbar11(robot, q1, q2):
    return robot.mass_matrix(_psi(q1, q2)[0])[0, 0]


def _embedded_states(rng, n=10):
    for _ in range(n):
        yield rng.uniform(-0.4, 0.4), math.pi + rng.uniform(-0.6, 0.6), rng.uniform(-2, 2), rng.uniform(-2, 2)


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_embedded_terms_against_full_model(hip_mass, rng):
    robot = FourLink.create(hip_mass=hip_mass)
    for q1, q2, qd1, qd2 in _embedded_states(rng):
        _, _, ddf3, _, _, ddf4 = phi = _phi(q2)
        d11, d12, d22, dd11, h1, h2, s, ds1, ds2, hess = robot.embedded_terms(q1, q2, qd1, qd2, *phi)
        q, J = _psi(q1, q2)
        qd = J @ [qd1, qd2]
        D = robot.mass_matrix(q)
        np.testing.assert_allclose([[d11, d12], [d12, d22]], J.T @ D @ J, rtol=0, atol=1e-12)
        curvature = np.array([0.0, 0.0, ddf3 * qd2**2, ddf4 * qd2**2])
        hbar = J.T @ (robot.coriolis_matrix(q, qd) @ qd + robot.gravity_vector(q) + D @ curvature)
        np.testing.assert_allclose([h1, h2], hbar, rtol=0, atol=1e-11)
        assert s == pytest.approx(-robot.gravity_vector(q)[0], abs=1e-12)
        assert s == pytest.approx(robot.params.g * robot.total_mass * robot.center_of_mass(q)[0], abs=1e-12)
        # finite differences of s(q1, q2) = -G1(Psi(q1, q2)) and of dbar11(q2)
        e = 1e-5
        assert ds1 == pytest.approx((_s(robot, q1 + e, q2) - _s(robot, q1 - e, q2)) / (2 * e), rel=1e-8, abs=1e-8)
        assert ds2 == pytest.approx((_s(robot, q1, q2 + e) - _s(robot, q1, q2 - e)) / (2 * e), rel=1e-8, abs=1e-8)
        fd_dd11 = (_dbar11(robot, q1, q2 + e) - _dbar11(robot, q1, q2 - e)) / (2 * e)
        assert dd11 == pytest.approx(fd_dd11, rel=1e-8, abs=1e-8)
        # second directional derivative, 5-point stencil (its rounding error grows like 1/e^2)
        e = 1e-3
        line = [_s(robot, q1 + k * e * qd1, q2 + k * e * qd2) for k in (-2, -1, 0, 1, 2)]
        fd_hess = (-line[0] + 16 * line[1] - 30 * line[2] + 16 * line[3] - line[4]) / (12 * e * e)
        assert hess == pytest.approx(fd_hess, rel=1e-7, abs=1e-6)


def test_embedded_terms_run_on_jets(four_link, rng):
    """The generated code uses only + - * / and the sin/cos it is given."""
    for q1, q2, qd1, qd2 in _embedded_states(rng, 3):
        phi = _phi(q2)
        ref = four_link.embedded_terms(q1, q2, qd1, qd2, *phi)
        args = [Jet([v, 0.1 * (k + 1), 0.01]) for k, v in enumerate((q1, q2, qd1, qd2, *phi))]
        out = four_link.embedded_terms(*args, sin=jets.sin, cos=jets.cos)
        np.testing.assert_allclose([_coef(o, 0) for o in out], ref, rtol=1e-13, atol=1e-12)
        # first-order coefficient = directional derivative
        e = 1e-6
        dirs = [0.1 * (k + 1) for k in range(10)]
        xs = (q1, q2, qd1, qd2, *phi)
        plus = four_link.embedded_terms(*[x + e * d for x, d in zip(xs, dirs)])
        minus = four_link.embedded_terms(*[x - e * d for x, d in zip(xs, dirs)])
        np.testing.assert_allclose([_coef(o, 1) for o in out], (np.array(plus) - minus) / (2 * e), rtol=1e-6, atol=1e-6)
    q, qd = UPRIGHT + 0.1, np.ones(4)
    for fn, args in ((gen.bias_terms, (*q, *qd)), (gen.gravity_terms, tuple(q)), (gen.coriolis_terms, (*q, *qd))):
        floats = fn(four_link.p, *args)
        jetted = fn(four_link.p, *[Jet([a, 1.0]) for a in args], sin=jets.sin, cos=jets.cos)
        np.testing.assert_allclose([_coef(j, 0) for j in jetted], floats, atol=1e-12)


def _constrained_torques(robot, q, qd, tau2):
    """Knee torques that keep q3 = phi3(q2), q4 = phi4(q2) exactly, and the resulting qdd.

    Unknowns (qdd, tau3, tau4): D qdd + h = B tau and qdd_k = phi_k' qdd2 + phi_k'' qd2^2.
    """
    _, df3, ddf3, _, df4, ddf4 = _phi(q[1])
    B = robot.input_matrix()
    A = np.zeros((6, 6))
    A[:4, :4] = robot.mass_matrix(q)
    A[:4, 4:] = -B[:, 1:]
    A[4, [1, 2]] = [-df3, 1.0]
    A[5, [1, 3]] = [-df4, 1.0]
    rhs = np.concatenate((B[:, 0] * tau2 - robot.bias(q, qd), [ddf3 * qd[1] ** 2, ddf4 * qd[1] ** 2]))
    sol = np.linalg.solve(A, rhs)
    return sol[:4], np.array([tau2, sol[4], sol[5]])


def _fd(f, t, h):
    """Fourth-order central difference of f at t."""
    return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)


def _xi4(robot, x):
    """xi4 = ds1 qd1 + ds2 qd2 of (3.40) at the full state x (on the constraint)."""
    terms = robot.embedded_terms(x[0], x[1], x[4], x[5], *_phi(x[1]))
    return terms[7] * x[4] + terms[8] * x[5]


@pytest.mark.parametrize("hip_mass", [0.0, 10.0])
def test_constrained_motion_follows_the_embedded_acrobot(hip_mass):
    """Integrate the full 4-link under computed knee torques; (q1, q2) obey Dbar qbar'' + hbar = (0, u)."""
    robot = FourLink.create(hip_mass=hip_mass)

    def hip_torque(t):
        return 3.0 * math.sin(4.0 * t) - 1.0

    def rhs(t, x):
        qdd, _ = _constrained_torques(robot, x[:4], x[4:], hip_torque(t))
        return np.concatenate((x[4:], qdd))

    q0, J0 = _psi(-0.15, math.pi + 0.3)
    x0 = np.concatenate((q0, J0 @ [1.0, -1.5]))
    T = 0.6
    sol = solve_ivp(rhs, (0, T), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success
    h = 1e-4
    worst = worst_xi = 0.0
    for t in np.linspace(0.05, T - 0.05, 12):
        q, qd = sol.sol(t)[:4], sol.sol(t)[4:]
        f3, df3, _, f4, df4, _ = phi = _phi(q[1])
        assert abs(q[2] - f3) < 1e-9 and abs(q[3] - f4) < 1e-9  # on the constraint
        # accelerations of (q1, q2) from the motion itself, not from the model
        qbar_dd = _fd(lambda tt: sol.sol(tt)[4:6], t, h)
        _, tau = _constrained_torques(robot, q, qd, hip_torque(t))
        u = tau[0] + df3 * tau[1] + df4 * tau[2]
        d11, d12, d22, _, h1, h2, _, ds1, ds2, hess = robot.embedded_terms(q[0], q[1], qd[0], qd[1], *phi)
        residual = np.array([[d11, d12], [d12, d22]]) @ qbar_dd + [h1, h2] - [0.0, u]
        worst = max(worst, float(np.max(np.abs(residual))))
        # xi3 = s and xi4 = ds1 qd1 + ds2 qd2, and xi4' = hess + ds . qbar''
        s_dot = _fd(lambda tt: _s(robot, *sol.sol(tt)[:2]), t, h)
        assert s_dot == pytest.approx(ds1 * qd[0] + ds2 * qd[1], rel=1e-8, abs=1e-8)
        xi4_dot = _fd(lambda tt: _xi4(robot, sol.sol(tt)), t, h)
        worst_xi = max(worst_xi, abs(xi4_dot - (hess + ds1 * qbar_dd[0] + ds2 * qbar_dd[1])))
    assert worst < 1e-7
    assert worst_xi < 1e-6


# ------------------------------------------------------------------------- codegen
def test_generated_module_is_up_to_date():
    checked_in = Path(gen.__file__).read_text()
    assert generate_source() == checked_in, "run: python -m walkctl.robots.four_link_codegen"


def test_generated_module_uses_no_powers():
    source = Path(gen.__file__).read_text()
    assert "**" not in source
    assert "math." not in source.replace("sin=math.sin", "").replace("cos=math.cos", "")
