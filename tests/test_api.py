"""The Python API (walkctl.api): typed results in memory, files only when asked, tables, figures, the front door."""

from __future__ import annotations

import builtins
import re
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

import walkctl
from walkctl.api import Poincare, Reference, Sweep, Walk
from walkctl.exceptions import ConfigError

from .conftest import ROOT

MULTI_STEP = ROOT / "experiments" / "acrobot_multi_step.yaml"
#: an experiment as a dict, with block names as in a YAML file
DICT_EXPERIMENT = {"name": "api_dict", "robot": "acrobot", "trajectory": {"use": "multi_step", "step_length": 0.25},
                   "controller": "analytical", "saturation": {"kind": "clip", "tau_max": 40.0},
                   "simulation": {"steps": 2}}


@pytest.fixture(scope="module")
def walk(tmp_path_factory) -> Walk:
    """A 2-step walk of a dict experiment, simulated with the working directory in an empty folder."""
    cwd = tmp_path_factory.mktemp("cwd")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(cwd)
        result = walkctl.simulate(walkctl.load_experiment(DICT_EXPERIMENT, ["controller.theta=12"]))
        assert list(cwd.iterdir()) == [], "output=None must write nothing"
    return result


def test_dict_experiment_walks_in_memory_with_a_compact_repr(walk):
    assert isinstance(walk, Walk) and walk.path is None
    assert walk.status == "completed" and walk.steps == 2 and walk.success
    assert walk.config["controller"]["theta"] == 12.0 and walk.loaded is not None and walk.result is not None
    # clipped at 40 N m, above the Acrobot's 39 N m motor, and the 5 % initial error needs more: infeasible
    assert re.fullmatch(r"<Walk api_dict: completed, infeasible \(torque\), 2 steps, \d+\.\d s, peak \|tau\| "
                        r"[\d.]+ N m>", repr(walk))
    assert walk.feasible is False and walk.feasibility is not None
    assert walk.feasibility.first is not None and walk.feasibility.first.value == pytest.approx(40.0)
    assert walk.peak_torque <= 40.0 + 1e-9  # the torque limit
    assert walk.q.shape == (len(walk.t), 2) and walk.joint_names == ["pivot", "hip"]


def test_to_xarray_has_named_dimensions_and_units(walk):
    ds = walk.to_xarray()
    assert {"time", "joint", "actuator", "step", "xi"} <= set(ds.sizes)
    assert ds.sizes["step"] == 2 and ds.sizes["joint"] == 2 and ds.sizes["actuator"] == 1
    assert ds["q"].dims == ("time", "joint") and ds["tau"].dims == ("time", "actuator")
    units = {name: ds[name].attrs["units"] for name in ("q", "qd", "tau", "duration", "impact_time", "q_minus")}
    assert units == {"q": "rad", "qd": "rad/s", "tau": "N m", "duration": "s", "impact_time": "s", "q_minus": "rad"}
    assert ds["time"].attrs["units"] == "s" and list(ds["joint"].values) == ["pivot", "hip"]
    np.testing.assert_array_equal(ds["q"].values, walk.q)
    assert ds.attrs["status"] == "completed" and ds.attrs["name"] == "api_dict"


def test_to_dataframe_per_step_and_per_sample(walk):
    steps = walk.to_dataframe()
    assert list(steps.index) == [0, 1] and steps.index.name == "step"
    assert {"duration", "rms_tracking_error", "peak_torque", "xi_error_after_impact", "swing_foot_clearance",
            "min_normal_force"} <= set(steps.columns)
    assert steps.attrs["units"]["duration"] == "s" and steps.attrs["units"]["peak_torque"] == "N m"
    np.testing.assert_allclose(steps["impact_time"], walk.data.impacts["t"])
    assert np.all(np.isfinite(steps["rms_tracking_error"])) and steps["peak_torque"].max() == walk.peak_torque
    samples = walk.to_dataframe("samples")
    assert len(samples) == len(walk.t) and {"q_pivot", "qd_hip", "tau_hip", "step"} <= set(samples.columns)


def test_a_fall_is_a_result_with_its_unfinished_step():
    w = walkctl.simulate(ROOT / "experiments" / "chapter5_tilde_analytical.yaml", unsaturated=False)
    assert w.status == "singular" and not w.success and w.steps == 1  # its expectation: falls after 1 step
    assert repr(w).startswith("<Walk chapter5_tilde_analytical: singular, 1 step, ")
    steps = w.to_dataframe()
    assert len(steps) == 2 and np.isnan(steps["impact_time"][1]) and np.isfinite(steps["rms_tracking_error"][1])
    assert w.to_xarray().sizes["step"] == 2


def test_save_and_load_round_trip(walk, tmp_path):
    path = walk.save(tmp_path / "walk.h5")
    back = walkctl.load(path)
    assert isinstance(back, Walk) and not isinstance(back, Poincare) and back.path == path
    assert repr(back) == repr(walk)
    np.testing.assert_array_equal(back.q, walk.q)
    assert back.to_dataframe().equals(walk.to_dataframe())
    with pytest.raises(ConfigError, match="overwrite"):
        walk.save(path)
    assert walk.save(path, overwrite=True) == path


@pytest.mark.slow
def test_figures_from_memory(walk, tmp_path):
    from matplotlib.figure import Figure

    assert {"positions_velocities", "torque", "stick_figures", "summary"} <= set(walk.figure_names)
    assert isinstance(walk.figure("torque"), Figure)
    with pytest.raises(ValueError, match="available"):
        walk.figure("no_such_figure")
    written = walk.save_figures(tmp_path, names=["summary"], formats=("png",))
    assert [p.name for p in written] == ["api_dict_summary.png"] and written[0].stat().st_size > 0


@pytest.mark.slow
def test_report_writes_the_figures_and_the_page(walk, tmp_path):
    with pytest.raises(ValueError, match="directory"):
        walk.report()
    written = walk.report(tmp_path / "rep", formats=("png",))
    assert written[-1] == tmp_path / "rep" / "api_dict.html" and (tmp_path / "rep" / "api_dict.h5").is_file()
    page = written[-1].read_text(encoding="utf-8")
    # every figure and the robot's (walkctl.report.robot_sheet)
    assert page.count("data:image/png;base64,") == len(written) and 'id="walk-canvas"' in page
    with pytest.raises(ConfigError, match="overwrite"):
        walk.report(tmp_path / "rep")


def test_output_writes_the_result_file_and_bad_steps_are_refused(tmp_path):
    out = tmp_path / "one.h5"
    w = walkctl.simulate(MULTI_STEP, steps=1, output=out)
    assert w.path == out and out.is_file() and walkctl.load(out).steps == 1
    with pytest.raises(ConfigError, match="bounds of simulation.steps"):
        walkctl.simulate(MULTI_STEP, steps=0)
    with pytest.raises(ConfigError, match="list of section.field=value"):
        walkctl.load_experiment(MULTI_STEP, "controller.theta=5")  # type: ignore[arg-type]


def test_overrides_on_a_loaded_experiment_add_to_its_own():
    loaded = walkctl.load_experiment(MULTI_STEP, ["controller.theta=7"])
    again = walkctl.load_experiment(loaded, ["simulation.steps=4"])
    assert again.config.controller.theta == 7.0 and again.config.simulation.steps == 4
    assert again.overrides == ("controller.theta=7", "simulation.steps=4")


def test_tune_gives_a_reference_that_simulate_reuses(tmp_path):
    ref = walkctl.tune(MULTI_STEP)
    assert isinstance(ref, Reference) and ref.step is not None and ref.path is None
    assert re.match(r"<Reference acrobot_multi_step: multi_step, step 0\.25 m in 0\.7 s, xi2\(0\) = ", repr(ref))
    assert ref.to_xarray()["q"].dims == ("time", "joint") and ref.to_dataframe().index.name == "time"
    assert walkctl.simulate(MULTI_STEP, steps=1, reference=ref).status == "completed"  # an in-memory reference
    back = walkctl.load(ref.save(tmp_path / "ref.h5"))
    assert isinstance(back, Reference) and back.xi2_0 == ref.xi2_0


def test_poincare_in_memory(tmp_path):
    p = walkctl.poincare(MULTI_STEP, steps=2)
    assert isinstance(p, Poincare) and p.converged and p.stable and p.path is None
    assert 0.2 < p.spectral_radius < 0.4
    assert repr(p).startswith("<Poincare acrobot_multi_step: stable, spectral radius 0.28")
    ds = p.to_xarray()
    assert ds.sizes["coordinate"] == 4 and ds["jacobian"].dims == ("coordinate", "coordinate_from")
    assert {"phase_planes", "convergence"} <= set(p.figure_names)
    back = walkctl.load(p.save(tmp_path / "p.h5"))
    assert isinstance(back, Poincare) and back.spectral_radius == p.spectral_radius


def test_sweep_of_an_experiment_and_of_a_sweep_file(tmp_path):
    s = walkctl.sweep(MULTI_STEP, {"controller.theta": [8, 12]}, overrides=["simulation.steps=1"], workers=1)
    assert isinstance(s, Sweep) and s.n_runs == 2 and s.counts == {"completed": 2} and s.path is None
    assert repr(s) == "<Sweep acrobot_multi_step_sweep: 2 runs (2 completed); axes controller.theta (2 values)>"
    df = s.to_dataframe()
    assert list(df["controller.theta"]) == [8.0, 12.0] and df.attrs["units"]["peak_torque"] == "N m"
    grid = s.to_xarray(grid=True)
    assert grid["peak_torque"].dims == ("controller.theta",) and grid["peak_torque"].attrs["units"] == "N m"
    assert "curves" in s.figure_names
    back = walkctl.load(s.save(tmp_path / "s.h5"))
    assert isinstance(back, Sweep) and back.to_dataframe().drop(columns="wall_time").equals(df.drop(columns="wall_time"))
    short = walkctl.sweep(ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml", limit=1, workers=1,
                          overrides=["simulation.steps=1"])
    assert short.n_runs == 1 and "1 of 200 runs" in repr(short)
    with pytest.raises(ValueError, match="grid=True"):
        short.to_xarray(grid=True)


def test_make_takes_gymnasium_style_ids():
    with pytest.warns(DeprecationWarning, match="robot/acrobot is deprecated"):
        robot = walkctl.make("robot/acrobot")
    assert robot.joint_names == ("pivot", "hip")
    assert walkctl.make("saturation/clip", tau_max=5.0).tau_max == 5.0


def test_star_import_exports_the_api_and_keeps_the_builtin_list():
    namespace: dict = {}
    exec("from walkctl import *", namespace)  # noqa: S102 - the point of the test
    assert "list" not in namespace and builtins.list is list
    assert {"simulate", "poincare", "tune", "sweep", "load", "load_experiment", "Walk"} <= set(namespace)
    assert namespace["simulate"] is walkctl.api.simulate and "simulate" in dir(walkctl)


def test_a_missing_optional_dependency_says_how_to_install_it(walk, monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)  # import xarray now raises ImportError
    with pytest.raises(ImportError, match=r"walkctl\[api\]"):
        walk.to_xarray()


def test_config_show_schema_and_version():
    from walkctl.cli.main import app

    runner = CliRunner()
    shown = runner.invoke(app, ["config", "show", str(MULTI_STEP), "--set", "controller.theta=13"])
    assert shown.exit_code == 0, shown.output
    import yaml

    resolved = yaml.safe_load(shown.output)
    assert resolved["controller"]["theta"] == 13.0 and resolved["robot"]["kind"] == "planar_biped"
    schema = runner.invoke(app, ["schema", "controller/analytical"])
    assert schema.exit_code == 0, schema.output
    assert "controller.theta: float" in schema.output and "units 1/s" in schema.output and "> 0" in schema.output
    assert "source:" in schema.output
    robot = runner.invoke(app, ["schema", "robot/planar_biped"])
    assert "robot.segments.<name>.mass" in robot.output and "units kg" in robot.output
    bad = runner.invoke(app, ["schema", "nonsense"])
    assert bad.exit_code == 2 and "Accepted" in bad.output
    version = runner.invoke(app, ["--version"])
    assert version.exit_code == 0 and version.output.strip() == f"walkctl {walkctl.__version__}"


@pytest.mark.slow
def test_the_quickstart_example_runs(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "quickstart_api.py"), str(tmp_path)],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "quickstart_torque.png").is_file() and (tmp_path / "quickstart_sweep.h5").is_file()
    assert "<Walk quickstart: completed, feasible, 3 steps" in proc.stdout  # clipped at the Acrobot's 39 N m
    assert sorted(p.name for p in tmp_path.iterdir()) == ["quickstart_sweep.h5", "quickstart_torque.png"]


def _same(a, b, where="data"):
    """``a`` and ``b`` hold the same values of the same types (arrays: values, shape and dtype)."""
    import dataclasses

    if dataclasses.is_dataclass(a):
        assert type(a) is type(b), where
        for f in dataclasses.fields(a):
            _same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape, where
        np.testing.assert_array_equal(a, b, err_msg=where)
    elif isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), (where, set(a) ^ set(b))
        for k in a:
            _same(a[k], b[k], f"{where}[{k!r}]")
    else:
        assert type(a) is type(b) and (a == b or (a != a and b != b)), (where, a, b)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["acrobot_reduced_observer", "chapter5_analytical"])
def test_a_walk_in_memory_is_its_file_as_read(name, tmp_path):
    """WalkData made from the walk (no HDF5 round trip) equals the written file read back, field by field; the
    bytes of an in-memory walk are made when saved and read back the same."""
    from walkctl.io.files.walk import read_walk

    experiment = ROOT / "experiments" / f"{name}.yaml"
    written = walkctl.simulate(experiment, steps=2, output=tmp_path / "w.h5")
    _same(written.data, read_walk(tmp_path / "w.h5"))
    memory = walkctl.simulate(experiment, steps=2)
    assert memory.path is None and memory.data.unsaturated is not None  # a torque limit: also walked without
    back = read_walk(memory.save(tmp_path / "m.h5"))
    _same(memory.data, back)
    from dataclasses import replace

    from walkctl.experiment import specs_used
    from walkctl.experiment.run import simulation_walks
    from walkctl.io.files.walk import WalkData

    result, free, analysis = simulation_walks(memory.loaded, memory.built, steps=2, unsaturated=True)
    direct = WalkData.from_result(memory.loaded, memory.built, result, analysis, specs_used(memory.loaded), free)
    _same(replace(direct, attrs={**direct.attrs, "created": memory.data.attrs["created"]}), memory.data)
    with pytest.raises(TypeError):
        memory.data.simulation["t"] = memory.data.t  # type: ignore[index]  # a read-only view of the fields
