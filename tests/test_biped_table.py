"""Robots as data: the segment table, its checks, the derived relabeling and the generated model.

The table-built Acrobot equals the closed forms (2.19)-(2.22) of the thesis, and
the table-built 4-link equals walkctl 0.1.0's hand-written model (values
recorded in tests/data/four_link_0.1.0.json), both to 1e-12.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from pydantic import ValidationError

from walkctl.robots import acrobot as closed
from walkctl.robots.biped_codegen import generated_paths, load_model, model_key
from walkctl.robots.biped_table import BipedTopology, PlanarBipedConfig
from walkctl.robots.planar_biped import PlanarBiped

from .conftest import ROOT, load_robot, robot_table


def _table(**changes):
    data = robot_table("four_link")
    data.pop("kind")
    data.update(changes)
    return data


def test_acrobot_table_equals_the_closed_forms(robot, rng):
    p = closed.AcrobotParameters.from_robot(robot)
    theta, g = p.thetas, p.g
    for _ in range(20):
        q = np.array([rng.uniform(-0.6, 0.6), math.pi + rng.uniform(-1, 1)])
        qd = rng.uniform(-3, 3, 2)
        D, C, G = closed.closed_form_matrices(theta, g, q, qd)
        np.testing.assert_allclose(robot.mass_matrix(q), D, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(robot.coriolis_matrix(q, qd), C, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(robot.gravity_vector(q), G, rtol=1e-12, atol=1e-12)
        tau = rng.normal(size=1)
        np.testing.assert_allclose(robot.acceleration(q, qd, tau),
                                   closed.acrobot_acceleration(theta, g, *q, *qd, float(tau[0])), rtol=1e-12,
                                   atol=1e-12)


def test_acrobot_generalized_terms_equal_the_closed_forms(model, rng):
    theta, g = closed.AcrobotParameters.from_robot(model.robot).thetas, model.gravity
    for _ in range(20):
        q1, q2 = rng.uniform(-0.6, 0.6), math.pi + rng.uniform(-1, 1)
        qd1, qd2 = rng.uniform(-3, 3, 2)
        np.testing.assert_allclose(model.xi_alpha_beta_terms(q1, q2, qd1, qd2),
                                   closed.xi_alpha_beta_terms(theta, g, q1, q2, qd1, qd2), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(model.mu_factor_terms(q1, q2), closed.mu_factor_terms(theta, g, q1, q2),
                                   rtol=1e-12, atol=1e-12)
        # gamma by quadrature against the closed form (3.24) with the branch fixed, over several turns
        for q in (q2, q2 + 2 * math.pi, q2 - 4 * math.pi):
            assert model.gamma(q) == pytest.approx(closed.closed_form_gamma(theta, q), abs=1e-12)


def test_four_link_table_equals_the_model_of_walkctl_010():
    rec = json.loads((ROOT / "tests" / "data" / "four_link_0.1.0.json").read_text())
    for case in rec["cases"]:
        p = case["params"]
        robot = PlanarBiped(PlanarBipedConfig(**_table(
            segments=[
                {"name": "stance_shank", "parent": None, "joint": "pivot", "length": p.get("shank_length", 0.5),
                 "mass": p.get("shank_mass", 2.5), "com": p.get("shank_com", 0.25), "inertia": p.get("shank_inertia")},
                {"name": "stance_thigh", "parent": "stance_shank", "joint": "stance_knee",
                 "length": p.get("thigh_length", 0.5), "mass": p.get("thigh_mass", 2.5),
                 "com": p.get("thigh_com", 0.25), "inertia": p.get("thigh_inertia")},
                {"name": "swing_thigh", "parent": "stance_thigh", "joint": "hip", "mirror": "stance_thigh"},
                {"name": "swing_shank", "parent": "swing_thigh", "joint": "swing_knee", "mirror": "stance_shank"}],
            point_masses=[{"at": "hip", "mass": p.get("hip_mass", 0.0)}], slope=p.get("slope", 0.0))))
        q, qd = np.array(case["q"]), np.array(case["qd"])
        got = {"D": robot.mass_matrix(q), "C": robot.coriolis_matrix(q, qd), "G": robot.gravity_vector(q),
               "h": robot.bias(q, qd), "energy": robot.energy(q, qd), "joints": robot.joint_positions(q),
               "q_plus": robot.impact_map(q, qd)[0], "qd_plus": robot.impact_map(q, qd)[1],
               "relabel_q": robot.relabel(q, qd)[0], "relabel_qd": robot.relabel(q, qd)[1],
               "embedded_terms": robot.embedded_terms(q[0], q[1], qd[0], qd[1], *case["embedded_args"])}
        for key, value in got.items():
            ref = np.asarray(case[key])
            np.testing.assert_allclose(value, ref, rtol=1e-12, atol=1e-12 * max(1.0, float(np.max(np.abs(ref)))),
                                       err_msg=key)


def test_derived_relabeling_is_the_corrected_thesis_formula(robot, four_link):
    """docs/thesis-corrections.md items 1, 14: q1~ = q1 + q2 - pi (not pi - q1 - q2), and (2.41)-(2.42)."""
    np.testing.assert_array_equal(robot.topology.relabel_matrix, [[1, 1], [0, -1]])
    np.testing.assert_allclose(robot.topology.relabel_offset, [-math.pi, 2 * math.pi])
    np.testing.assert_array_equal(four_link.topology.relabel_matrix,
                                  [[1, 1, 1, 1], [0, -1, 0, 0], [0, 0, 0, -1], [0, 0, -1, 0]])
    np.testing.assert_allclose(four_link.topology.relabel_offset, [-math.pi, 2 * math.pi, 0, 0])


def test_five_link_torso_relabels_to_the_new_stance_femur(five_link):
    """With a torso the relabeling is a linear map on the relative angles: q5~ = q5 - q2 + pi."""
    R, c = five_link.topology.relabel_matrix, five_link.topology.relabel_offset
    np.testing.assert_array_equal(R[4], [0, -1, 0, 0, 1])
    assert c[4] == pytest.approx(math.pi)
    assert five_link.joint_names == ("pivot", "hip", "stance_knee", "swing_knee", "torso")
    assert five_link.total_mass == pytest.approx(12 + 2 * (6.8 + 3.2))


@pytest.mark.parametrize("change, words", [
    ({"segments": [{"name": "a", "parent": None, "joint": "pivot", "length": 1, "mass": 5, "com": 0.5},
                   {"name": "b", "parent": "a", "joint": "hip", "length": 1, "mass": 6, "com": 0.5}],
      "swing_foot": "b"}, "must mirror"),
    ({"segments": [{"name": "a", "parent": None, "joint": "pivot", "length": 1, "mass": 5, "com": 0.3},
                   {"name": "b", "parent": "a", "joint": "hip", "length": 1, "mass": 5, "com": 0.3}],
      "swing_foot": "b"}, "length - com"),
    ({"swing_foot": "nowhere"}, "is not a segment"),
    ({"hip": "pivot"}, "other than the stance-foot pivot"),
    ({"point_masses": [{"at": "stance_knee", "mass": 1.0}]}, "point masses must mirror"),
    ({"point_masses": [{"at": "elbow", "mass": 1.0}]}, "accepted are the joints"),
])
def test_bad_tables_are_refused_with_the_rule_they_break(change, words):
    with pytest.raises(ValidationError, match=words):
        PlanarBipedConfig(**_table(**change))


def test_a_pivot_cannot_be_actuated():
    segments = _table()["segments"]
    segments[0] = {**segments[0], "actuated": True}
    with pytest.raises(ValidationError, match="cannot be actuated"):
        PlanarBipedConfig(**_table(segments=segments))


def test_mirror_copies_the_values_with_the_centre_of_mass_from_the_other_end(four_link):
    thigh, swing = four_link.topology.segments[1], four_link.topology.segments[2]
    assert (swing.length, swing.mass, swing.inertia) == (thigh.length, thigh.mass, thigh.inertia)
    assert swing.com == pytest.approx(thigh.length - thigh.com)


def test_generated_model_is_cached_by_structure_not_numbers(tmp_path, monkeypatch):
    """Two tables that differ only in numbers share one generated module; a new structure gets its own."""
    heavy = load_robot("acrobot")
    light_cfg = robot_table("acrobot")
    light_cfg.pop("kind")
    light_cfg["segments"][0]["mass"] = 3.0
    light = PlanarBiped(PlanarBipedConfig(**light_cfg))
    assert model_key(heavy.topology) == model_key(light.topology)
    assert light._gen is heavy._gen
    assert model_key(heavy.topology) == model_key(load_robot("compass_gait").topology)  # a hip mass of 0 or 10
    assert model_key(heavy.topology) != model_key(load_robot("four_link").topology)
    py, nb = generated_paths(heavy.topology)
    assert py.is_file() and nb.is_file() and "GENERATED CODE" in py.read_text()


def test_generation_writes_to_the_cache_directory(tmp_path, monkeypatch):
    from walkctl.robots import biped_codegen

    monkeypatch.setenv("WALKCTL_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(biped_codegen, "_loaded", {})
    topo = BipedTopology.from_config(PlanarBipedConfig(**{k: v for k, v in robot_table("acrobot").items()
                                                           if k != "kind"}))
    module = load_model(topo)
    assert module.generation_seconds > 0
    assert (tmp_path / "models").is_dir() and any((tmp_path / "models").glob("biped_*.py"))
