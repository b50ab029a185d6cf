"""``walkctl show-robot`` and :func:`walkctl.show_robot`: a table's geometry, masses, joints and limits before any
walk, checked against hand computations from the tables (not against walkctl's own model code)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import walkctl
from walkctl.exceptions import ConfigError
from walkctl.report.robot_sheet import NOT_STATED, leg_inertia_about_hip, robot_sheet, sheet_tables

from .conftest import run_cli

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = sorted(p.stem for p in (ROOT / "configs" / "robots").glob("*.yaml"))


def _table(name: str) -> dict:
    return yaml.safe_load((ROOT / "configs" / "robots" / f"{name}.yaml").read_text())


@pytest.mark.slow
def test_three_link_torso_by_hand() -> None:
    view = walkctl.show_robot("three_link_torso")
    s = view.sheet
    # Grizzle et al.'s numbers: legs 5 kg at r/2, hip 15 kg, torso 10 kg at L = 0.5 m
    assert s.total_mass == pytest.approx(5 + 5 + 15 + 10)
    assert s.leg_inertia == pytest.approx(5 * 0.5 ** 2)  # point masses: no inertia of their own
    assert [j["range"] for j in s.joints] == [None, None, [-1.5, 1.5]]
    assert [m["torque_limit"] for m in s.motors] == [137.0, 137.0]
    # the centre of mass by hand from the drawn points: each leg's mass at its middle, the torso's at L = 0.5 m
    # from the hip (its tip: the table's torso is 0.5 m long with com 0.5), the hip mass at the hip
    pts = dict(zip(view.robot.point_names, view.robot.joint_positions(view.q)))
    foot, hip, swing, tip = pts["pivot"], pts["hip"], pts["swing_foot"], pts["torso_tip"]
    com = (5 * (foot + hip) / 2 + 5 * (hip + swing) / 2 + 15 * hip + 10 * tip) / 35
    assert np.allclose(s.com, com, atol=1e-12)
    # the default posture starts a symmetric step of 0.4 m: both feet on the ground, 0.4 m apart
    assert swing[1] == pytest.approx(0.0, abs=1e-9) and foot[0] - swing[0] == pytest.approx(0.4)


@pytest.mark.parametrize("name", ROBOTS)
def test_every_shipped_table(name: str) -> None:
    table = _table(name)
    view = walkctl.show_robot(name)
    s = view.sheet
    masses = [seg.get("mass") for seg in table["segments"] if "mirror" not in seg]
    mirrored = [next(x for x in table["segments"] if x["name"] == seg["mirror"])["mass"]
                for seg in table["segments"] if "mirror" in seg]
    pm = sum(p["mass"] for p in table.get("point_masses", ()))
    assert s.total_mass == pytest.approx(sum(masses) + sum(mirrored) + pm)
    assert [seg["name"] for seg in s.segments] == [seg["name"] for seg in table["segments"]]
    # a uniform straight leg about its end: I_c + m d^2 summed; for a one-segment leg of a rod, m l^2 / 3
    if name in ("acrobot", "compass_gait"):
        assert s.leg_inertia == pytest.approx(5.0 / 3.0)
    tables = {caption: rows for caption, _, rows in sheet_tables(s)}
    assert len(tables["joints"]) == view.robot.n_dof
    assert tables["joints"][0][4] == NOT_STATED  # no table bounds the stance pivot
    assert all(row[2].endswith(" N m") for row in tables["actuators"])


def test_a_table_without_limits_says_not_stated() -> None:
    table = _table("acrobot")
    table.pop("actuators")
    sheet = walkctl.show_robot(table).sheet
    rows = {c: r for c, _, r in sheet_tables(sheet)}
    assert rows["actuators"] and all(r[2] == NOT_STATED and r[3] == NOT_STATED for r in rows["actuators"])


def test_leg_inertia_of_a_two_segment_leg() -> None:
    robot = walkctl.show_robot("four_link").robot
    # the swing leg from the hip: thigh 2.5 kg, 0.5 m (com 0.25 from the hip), then the shank (com 0.25 from the
    # knee, at 0.75 m from the hip), each a uniform rod (m l^2 / 12)
    rod = 2.5 * 0.5 ** 2 / 12
    assert leg_inertia_about_hip(robot) == pytest.approx(2 * rod + 2.5 * 0.25 ** 2 + 2.5 * 0.75 ** 2)


def test_given_posture_and_bad_ones() -> None:
    view = walkctl.show_robot("acrobot", q=[0.1, 3.0])
    assert view.q.tolist() == [0.1, 3.0] and view.sheet.joints[1]["angle"] == 3.0
    assert view.sheet.segments[1]["absolute"] == pytest.approx(3.1)
    with pytest.raises(ConfigError, match="q must be 2 finite joint angles"):
        walkctl.show_robot("acrobot", q=[0.1])
    with pytest.raises(ConfigError, match="show-robot writes"):
        walkctl.show_robot("acrobot", output="robot.txt")


@pytest.mark.slow
def test_show_robot_cli(tmp_path: Path) -> None:
    out = tmp_path / "robot.png"
    code, text = run_cli("show-robot", "three_link_torso", "-o", out)
    assert code == 0, text
    assert out.stat().st_size > 10_000 and "137 N m" in text and "35 kg" in text and "torso" in text
    assert "length [m]" in text  # the units' brackets are printed, not taken as markup
    page = tmp_path / "robot.html"
    code, text = run_cli("show-robot", "acrobot", "-o", page)
    assert code == 0 and "data:image/png;base64," in page.read_text()
    code, text = run_cli("show-robot", "acrobot", "--q", "0.1,x")
    assert code == 2 and "--q" in text and "Traceback" not in text
    code, text = run_cli("show-robot", "no_such_robot")
    assert code == 2 and "no_such_robot" in text and "three_link_torso" in text


@pytest.mark.slow
def test_an_experiment_at_its_initial_state() -> None:
    view = walkctl.show_robot(ROOT / "experiments" / "five_link_pseudo_passive.yaml")
    assert view.sheet.posture == "the experiment's initial state"
    # the five-link's gait holds the knees at -0.2 and 0.2 at the start (configs/trajectories/)
    assert view.q[2] == pytest.approx(-0.2) and view.q[3] == pytest.approx(0.2)
    html = view._repr_html_()
    assert "<table>" in html and "100 N m" in html and "data:image/png" in html


def test_robot_sheet_of_a_built_robot_matches_the_api() -> None:
    view = walkctl.show_robot("five_link")
    again = robot_sheet(view.robot, view.q)
    assert again.total_mass == view.sheet.total_mass and np.allclose(again.com, view.sheet.com)
