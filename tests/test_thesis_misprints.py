"""Misprints of the thesis found by the audit of chapters 2-4 and 7, each derived again here
(docs/thesis-corrections.md): the printed [f, g], the relabeling block of (2.39), (2.40), (7.7), and the block
inverse of (7.10)."""

from __future__ import annotations

import numpy as np
import sympy as sp

import walkctl


def _acrobot_fields():
    """f and g of (3.1), (3.5) for the Acrobot with symbolic theta1..theta5, x = (q1, qd1, q2, qd2)."""
    t1, t2, t3, t4, t5, g0 = sp.symbols("theta1:6 g", positive=True)
    x1, x2, x3, x4 = x = sp.symbols("x1:5")
    c = sp.cos(x3)
    D = sp.Matrix([[t1 + t2 + 2 * t3 * c, t2 + t3 * c], [t2 + t3 * c, t2]])
    C = sp.Matrix([[-t3 * sp.sin(x3) * x4, -t3 * sp.sin(x3) * (x2 + x4)], [t3 * sp.sin(x3) * x2, 0]])
    G = sp.Matrix([-t4 * g0 * sp.sin(x1) - t5 * g0 * sp.sin(x1 + x3), -t5 * g0 * sp.sin(x1 + x3)])
    acc = -D.inv() * (C * sp.Matrix([x2, x4]) + G)
    b = D.inv() * sp.Matrix([0, 1])
    return sp.Matrix([x2, acc[0], x4, acc[1]]), sp.Matrix([0, b[0], 0, b[1]]), sp.Matrix(x), (t1, t2, t3)


def test_the_fourth_component_of_f_g_is_identically_zero():
    """Section 3.1.1 prints [f, g]_4 = 2 theta3 sin x3 (theta2 + theta3 cos x3)(...)/(...)^2, nonzero; with the
    thesis's own definition [f, g] = (dg/dx) f - (df/dx) g it vanishes, and the other three components are the
    printed ones."""
    f, g, X, (t1, t2, t3) = _acrobot_fields()
    fg = g.jacobian(X) * f - f.jacobian(X) * g
    c, s = sp.cos(X[2]), sp.sin(X[2])
    den = t1 * t2 - t3**2 * c**2
    printed = [(t2 + t3 * c) / den, -t3 * s * (2 * X[1] + X[3]) / den, -(t1 + t2 + 2 * t3 * c) / den]
    for got, want in zip(fg[:3], printed):
        assert sp.simplify(got - want) == 0
    assert sp.simplify(fg[3]) == 0


def test_the_relabeling_block_of_the_impact_jacobian_is_1_1_0_minus_1():
    """(2.39), (2.40), (7.7) print d(q+)/d(q-) = [[-1, -1], [0, -1]]; the relabeling q1+ = q1 + q2 - pi,
    q2+ = 2 pi - q2 (the corrected (2.37)-(2.38)) has the Jacobian [[1, 1], [0, -1]], measured here on the
    impact map itself by central differences."""
    robot = walkctl.make("robot/acrobot")
    q, qd = np.array([0.15, 2.84]), np.array([-1.1, 0.7])
    h = 1e-6
    J = np.column_stack([(robot.impact_map(q + h * e, qd)[0] - robot.impact_map(q - h * e, qd)[0]) / (2 * h)
                         for e in np.eye(2)])
    np.testing.assert_allclose(J, [[1.0, 1.0], [0.0, -1.0]], atol=1e-8)


def test_the_block_inverse_of_7_10_has_its_factors_the_other_way_round():
    """(7.10) inverts [[Phi1, 0], [Phi3, Phi2]] as [[Phi1^-1, 0], [-Phi3 Phi1^-1 Phi2^-1, Phi2^-1]]; the inverse is
    [[Phi1^-1, 0], [-Phi2^-1 Phi3 Phi1^-1, Phi2^-1]] (the printed one is right only when the blocks commute)."""
    rng = np.random.default_rng(7)
    P1, P2, P3 = (rng.normal(size=(2, 2)) + 2 * np.eye(2) for _ in range(3))
    M = np.block([[P1, np.zeros((2, 2))], [P3, P2]])
    inv1, inv2 = np.linalg.inv(P1), np.linalg.inv(P2)
    right = np.block([[inv1, np.zeros((2, 2))], [-inv2 @ P3 @ inv1, inv2]])
    printed = np.block([[inv1, np.zeros((2, 2))], [-P3 @ inv1 @ inv2, inv2]])
    np.testing.assert_allclose(M @ right, np.eye(4), atol=1e-12)
    assert np.abs(M @ printed - np.eye(4)).max() > 0.1


def test_4_30_gives_the_cyclic_design_only_with_the_opposite_sign():
    """(4.30)-(4.32), the multi-step design in xi coordinates, on the Acrobot's multi-step reference (whose
    (a, b) are derived independently in walkctl/trajectories/multi_step.py and make the step cyclic through
    the impact, tests/test_trajectories.py): with Phi_Imp^xi the map from (xi2, xi4) after the impact back to
    before it, [a; b] = -(A - B)^-1 C, the opposite sign of the printed one; with the impact map itself neither
    sign gives the cyclic design."""
    import warnings

    from walkctl.experiment.build import build
    from walkctl.io.experiment import load_experiment

    from .conftest import ROOT

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        built = build(load_experiment(ROOT / "experiments" / "acrobot_multi_step.yaml"))
    ref, robot = built.reference, built.reference.robot
    lin = built.controller.lin
    T = ref.period
    xi0, xiT = ref.xi0, ref.xi(np.array([T]))[0]
    delta = xiT[2] - xi0[2]
    q0, qT = ref.state(np.array([0.0]))[0][:2], ref.state(np.array([T]))[0][:2]
    impact = lin.phi2(q0) @ robot.impact_velocity_matrix(qT) @ np.linalg.inv(lin.phi2(qT))  # T- -> 0+
    A = np.array([[-T**3 / 12, -T**4 / 24], [T / 2, T**2 / 3]])
    P = np.array([[0.0, 0.0], [-T / 2, -T**2 / 6]])
    ours = np.array(ref.w_coeffs)

    def printed(phi: np.ndarray) -> np.ndarray:
        C = np.array([xi0[1] + delta / T * T**2 / 2 + xi0[2] * T, delta / T]) - phi @ np.array([xi0[1], delta / T])
        return np.linalg.solve(A - phi @ P, C)

    back = np.linalg.inv(impact)
    np.testing.assert_allclose(-printed(back), ours, rtol=1e-9)
    assert np.abs(printed(back) - ours).max() > 1.0
    for sign in (1.0, -1.0):
        assert np.abs(sign * printed(impact) - ours).max() > 1.0
