"""The command line through typer's CliRunner: exit codes, messages, files."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from walkctl.cli import exit_codes
from walkctl.cli.main import app

from .conftest import DEFAULT_EXPERIMENT, ROOT

runner = CliRunner()


@pytest.fixture(autouse=True)
def _config_path(monkeypatch):
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", str(ROOT / "configs"))


def _run(*args: str):
    return runner.invoke(app, [str(a) for a in args])


def _assert_clean_error(result, code: int, *fragments: str):
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output
    for frag in fragments:
        assert frag in result.output, result.output


def _write(tmp_path, text: str):
    path = tmp_path / "exp.yaml"
    path.write_text(text)
    return path


BASE = "robot: acrobot\ntrajectory: pseudo_passive\ncontroller: analytical\n"


def test_yaml_syntax_error(tmp_path):
    path = _write(tmp_path, BASE + "simulation: {steps: 3\n")
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, str(path), "YAML syntax error", "line")


def test_unknown_field(tmp_path):
    path = _write(tmp_path, BASE.replace("controller: analytical", "controller: {kind: analytical, thetaa: 3}"))
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, str(path), "controller.thetaa",
                        "did you mean 'theta'", "accepted fields")


def test_missing_section(tmp_path):
    path = _write(tmp_path, "robot: acrobot\ncontroller: analytical\n")
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, str(path), "'trajectory'", "required")


def test_value_out_of_bounds_from_override(tmp_path):
    path = _write(tmp_path, BASE)
    _assert_clean_error(_run("simulate", path, "--set", "controller.theta=-1"), exit_codes.CONFIG_ERROR,
                        "--set controller.theta=-1", "controller.theta", "> 0")


def test_unknown_plugin_gets_suggestion(tmp_path):
    path = _write(tmp_path, BASE.replace("controller: analytical", "controller: {kind: analitical}"))
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, "controller.kind",
                        "Did you mean 'analytical'")


def test_unknown_block(tmp_path):
    path = _write(tmp_path, BASE.replace("robot: acrobot", "robot: acrobott"))
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, "Did you mean 'acrobot'",
                        "compass_gait")


def test_bad_override_syntax(tmp_path):
    _assert_clean_error(_run("simulate", _write(tmp_path, BASE), "--set", "controller.theta"),
                        exit_codes.CONFIG_ERROR, "section.field=value")


def test_simulate_writes_result_file(tmp_path):
    out = tmp_path / "walk.h5"
    res = _run("simulate", DEFAULT_EXPERIMENT, "--steps", "2", "--no-figures", "-o", out)
    assert res.exit_code == 0, res.output
    assert "completed" in res.output and "Theorem 5.3.1" in res.output
    with h5py.File(out) as f:
        for key in ("walkctl_version", "config", "overrides", "git_revision", "created", "status", "message",
                    "package_versions", "specs"):
            assert key in f.attrs
        assert f.attrs["status"] == "completed"
        assert "kind: analytical" in f.attrs["config"]
        assert {s["id"] for s in json.loads(f.attrs["specs"])} >= {"robot/planar_biped", "controller/analytical"}
        for key in ("t", "q", "qd", "xi", "w"):
            assert key in f["reference"]
        for key in ("t", "q", "qd", "tau", "tau_requested", "step"):
            assert key in f["simulation"]
        assert f["simulation/impacts/q_plus"].shape == (2, 2)
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write leaves no temporary file


def test_fall_exits_3_and_keeps_results(tmp_path):
    out = tmp_path / "fall.h5"
    res = _run("simulate", DEFAULT_EXPERIMENT, "--set", "saturation.tau_max=0.5", "--no-figures", "-o", out)
    assert res.exit_code == exit_codes.FELL, res.output
    with h5py.File(out) as f:
        assert f.attrs["status"] in ("fell", "no_impact", "singular")
        assert len(f["simulation/t"]) > 10
        assert json.loads(f.attrs["overrides"]) == ["saturation.tau_max=0.5"]


def test_tune_then_reuse_reference(tmp_path):
    ref = tmp_path / "ref.h5"
    res = _run("tune-trajectory", DEFAULT_EXPERIMENT, "-o", ref)
    assert res.exit_code == 0, res.output
    assert "xi2_0" in res.output and "landing_error" in res.output
    with h5py.File(ref) as f:
        design = json.loads(f["reference"].attrs["design"])
    res = _run("simulate", DEFAULT_EXPERIMENT, "--reference", ref, "--steps", "1", "--no-figures",
               "-o", tmp_path / "w.h5")
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "w.h5") as f:
        assert json.loads(f["reference"].attrs["design"])["xi2_0"] == design["xi2_0"]
    mismatch = _run("simulate", DEFAULT_EXPERIMENT, "--reference", ref, "--set", "trajectory.step_time=0.8",
                    "--no-figures", "-o", tmp_path / "w2.h5")
    _assert_clean_error(mismatch, exit_codes.CONFIG_ERROR, "trajectory.step_time", "tune-trajectory")


def test_tuning_failure_exit_code(tmp_path):
    res = _run("tune-trajectory", DEFAULT_EXPERIMENT, "--set", "trajectory.xi2_bracket=[100, 200]",
               "-o", tmp_path / "r.h5")
    _assert_clean_error(res, exit_codes.TUNING_FAILED, "[100, 200]", "step_time")
    assert not (tmp_path / "r.h5").exists()


@pytest.mark.slow
def test_list_and_check_linearization():
    res = _run("list")
    assert res.exit_code == 0 and "analytical" in res.output and "pseudo_passive" in res.output
    res = _run("check-linearization", DEFAULT_EXPERIMENT, "--samples", "3")
    assert res.exit_code == 0, res.output
    assert "Delta_1 involutive" in res.output


def test_report_on_missing_file(tmp_path):
    _assert_clean_error(_run("report", tmp_path / "nope.h5"), exit_codes.RESULT_FILE_ERROR, "nope.h5")


def test_poincare_command_on_passive_compass_gait(tmp_path):
    out = tmp_path / "c.h5"
    res = _run("poincare", ROOT / "experiments" / "compass_gait_passive.yaml", "--steps", "10", "--no-figures",
               "-o", out)
    assert res.exit_code == 0, res.output
    assert "post_impact" in res.output and "STABLE" in res.output
    with h5py.File(out) as f:
        assert f["poincare/eigenvalues"].shape == (3,)


def test_poincare_without_fixed_point_exits_3_and_writes_partial_results(tmp_path):
    out = tmp_path / "p.h5"
    res = _run("poincare", DEFAULT_EXPERIMENT, "--set", "poincare.max_iterations=1", "--steps", "2",
               "--workers", "1", "--no-figures", "-o", out)
    _assert_clean_error(res, exit_codes.FELL, "no fixed point")
    with h5py.File(out) as f:
        assert f.attrs["status"] == "not_converged"
        assert np.all(np.isfinite(f["poincare/jacobian"][()]))  # the last Jacobian is kept


def test_poincare_rejects_unknown_section():
    res = _run("poincare", DEFAULT_EXPERIMENT, "--section", "sideways")
    _assert_clean_error(res, exit_codes.CONFIG_ERROR, "post_impact")


@pytest.mark.slow
def test_saturation_study_command(tmp_path):
    out = tmp_path / "study.h5"
    res = _run("saturation-study", ROOT / "experiments" / "acrobot_multi_step.yaml", "--controller", "analytical",
               "--reference-kind", "multi_step", "--steps", "3", "--tolerance", "4", "--upper", "40",
               "--workers", "1", "-o", out)
    assert res.exit_code == 0, res.output
    assert "ranking on multi_step" in res.output and "thesis" in res.output
    with h5py.File(out) as f:
        limit = f["saturation_study/lowest_limit"][0]
    assert 0.5 < limit <= 40
    assert out.with_suffix(".txt").exists() and (tmp_path / "study_plot.png").exists()
    # report takes the study file too: its figure again and its page with the table
    shown = _run("report", out, "--format", "png")
    assert shown.exit_code == 0, shown.output
    page = (tmp_path / "study.html").read_text()
    assert "saturation study" in page and "lowest limit" in page and "data:image/png;base64," in page


def test_saturation_study_rejects_unknown_design():
    res = _run("saturation-study", DEFAULT_EXPERIMENT, "--controller", "pid")
    _assert_clean_error(res, exit_codes.CONFIG_ERROR, "lmi_box")


def test_infeasible_design_has_its_own_exit_code(tmp_path):
    res = _run("simulate", DEFAULT_EXPERIMENT, "--set", "controller={kind: lmi, polytope: box, decay_rate: 50}",
               "--no-figures", "-o", tmp_path / "x.h5")
    _assert_clean_error(res, exit_codes.DESIGN_FAILED, "infeasible")


def test_trajectory_for_another_robot_is_a_config_error(tmp_path):
    path = _write(tmp_path, BASE.replace("trajectory: pseudo_passive", "trajectory: four_link_pseudo_passive"))
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, str(path), "trajectory.constraints",
                        "no joint stance_knee, swing_knee")


def test_check_linearization_refuses_the_four_link(tmp_path):
    path = _write(tmp_path, "robot: four_link\ntrajectory: four_link_pseudo_passive\ncontroller: analytical\n")
    _assert_clean_error(_run("check-linearization", path), exit_codes.CONFIG_ERROR, str(path), "two-joint biped")


def test_knee_offsets_on_the_acrobot_are_a_config_error(tmp_path):
    path = _write(tmp_path, BASE + "simulation: {steps: 1, initial_error: {dq3: 0.1}}\n")
    _assert_clean_error(_run("simulate", path), exit_codes.CONFIG_ERROR, str(path), "offsets.q3",
                        "accepted: q_pivot, q_hip")


def test_precompile_checks_the_files_first_then_compiles_the_engine(tmp_path):
    bad = _write(tmp_path, "robot: acrobt\n")
    _assert_clean_error(_run("precompile", bad), exit_codes.CONFIG_ERROR, str(bad), "acrobot")
    result = _run("precompile", DEFAULT_EXPERIMENT, "--jobs", "1")
    assert result.exit_code == 0, result.output
    assert "the engine (walk kernel)" in result.output and "the robot model of" in result.output
    from walkctl.experiment import build, walk
    from walkctl.io.experiment import load_experiment
    from walkctl.simulation.kernels.walk import walk_kernel

    loaded = load_experiment(DEFAULT_EXPERIMENT, ["simulation.engine=compiled"])
    assert walk(loaded, build(loaded), steps=1).status == "completed"
    assert len(walk_kernel.signatures) == 1  # a walk calls the kernel with the signature precompiled


def test_first_compiled_run_says_it_compiles(monkeypatch):
    import typer

    import walkctl.simulation.engines.compiled as compiled
    from walkctl.cli.main import _note_compilation
    from walkctl.io.experiment import load_experiment
    from walkctl.simulation.driver import COMPILE_SECONDS

    lines = []
    monkeypatch.setattr(typer, "echo", lambda msg, err=False: lines.append((msg, err)))
    monkeypatch.setattr(compiled, "engine_is_cached", lambda: False)
    _note_compilation(load_experiment(DEFAULT_EXPERIMENT, ["simulation.engine=scipy"]))
    assert not lines  # the scipy engine compiles nothing
    _note_compilation(load_experiment(DEFAULT_EXPERIMENT))
    assert len(lines) == 1 and lines[0][1] and "walkctl precompile" in lines[0][0]  # on stderr
    assert f"about {COMPILE_SECONDS:.0f} s" in lines[0][0]  # the measured time
    _note_compilation(load_experiment(DEFAULT_EXPERIMENT), compiles=False)  # a walk: engine auto weighs scipy
    assert len(lines) == 2 and "scipy engine" in lines[1][0] and "walkctl precompile" in lines[1][0]
    lines.pop()
    monkeypatch.setattr(compiled, "engine_is_cached", lambda: True)
    _note_compilation(load_experiment(DEFAULT_EXPERIMENT))
    assert len(lines) == 1


@pytest.mark.slow
def test_report_compares_several_walks_in_a_table(tmp_path):
    """Figs. 4.7-4.8: two walks reported together; the error after each impact printed as one table."""
    for name in ("chapter4_pseudo_passive", "chapter4_multi_step"):
        res = _run("simulate", ROOT / "experiments" / f"{name}.yaml", "--steps", "2", "--no-figures",
                   "-o", tmp_path / f"{name}.h5")
        # unsaturated as in the thesis: both walk their 2 steps, neither as a 39 N m hip motor could
        assert res.exit_code == exit_codes.INFEASIBLE, res.output
        assert "feasibility: infeasible: torque hip" in res.output
    res = _run("report", tmp_path / "chapter4_pseudo_passive.h5", tmp_path / "chapter4_multi_step.h5",
               "--format", "png", "--compare", tmp_path / "cmp")
    assert res.exit_code == 0, res.output
    assert "right after impact k" in res.output and "chapter4_multi_step (multi_step): completed, 2 steps" in res.output
    rows = [line for line in res.output.splitlines() if line.strip("│ ").startswith(("1 ", "2 "))]
    assert len(rows) == 2 and all(line.count("e-") + line.count("e+") == 2 for line in rows), res.output
    assert (tmp_path / "cmp.txt").is_file() and (tmp_path / "chapter4_multi_step.html").is_file()

