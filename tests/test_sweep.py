"""``walkctl sweep``: expansion, determinism, Dask against the local pool, failures, kill and resume."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from walkctl.exceptions import ConfigError
from walkctl.studies.sweep import load_sweep, run_sweep
from walkctl.studies.sweep_store import journal_path

from .conftest import ROOT

BASE = ROOT / "experiments" / "acrobot_multi_step.yaml"


def _sweep_file(tmp_path, axes: str, steps: int = 2, name: str = "s", extra: str = "") -> object:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nbase: {BASE}\noverrides: ['simulation.steps={steps}']\nseed: 7\n{extra}"
                    f"axes:\n{axes}\nmetrics: [steps_walked, walked, peak_torque, rms_tracking_error]\n")
    return path


MC_AXIS = "  - {path: plant.segments.stance_leg.mass, distribution: uniform, low: 4.5, high: 5.5, samples: 4}\n"


def _results(path):
    with h5py.File(path) as f:
        return f["runs/metrics"][()], [s.decode() if isinstance(s, bytes) else s for s in f["runs/status"][()]]


def test_expansion_is_deterministic_and_combines(tmp_path):
    a = load_sweep(_sweep_file(tmp_path, MC_AXIS + "  - {path: controller.theta, values: [5, 10]}\n"))
    b = load_sweep(_sweep_file(tmp_path, MC_AXIS + "  - {path: controller.theta, values: [5, 10]}\n"))
    assert a.runs() == b.runs() and len(a.runs()) == 8
    masses = [r[0] for r in a.runs()]
    assert all(4.5 <= m <= 5.5 for m in masses)
    z = load_sweep(_sweep_file(tmp_path, MC_AXIS + "  - {path: controller.theta, grid: {start: 5, stop: 20, num: 4}}\n",
                               extra="combine: zip\n"))
    assert len(z.runs()) == 4
    with pytest.raises(ConfigError, match="equal length"):
        load_sweep(_sweep_file(tmp_path, MC_AXIS + "  - {path: controller.theta, values: [5, 10]}\n",
                               extra="combine: zip\n"))


def test_one_and_two_local_workers_give_identical_results(tmp_path):
    sweep = load_sweep(_sweep_file(tmp_path, MC_AXIS))
    one = run_sweep(sweep, output=tmp_path / "one.h5", workers=1, progress=False)
    two = run_sweep(sweep, output=tmp_path / "two.h5", workers=2, progress=False)
    m1, s1 = _results(one.path)
    m2, s2 = _results(two.path)
    assert s1 == s2
    np.testing.assert_array_equal(m1, m2)  # bit for bit, whatever the order of completion
    assert not journal_path(one.path).exists()  # a complete sweep leaves only its HDF5 file


@pytest.mark.slow
def test_dask_local_cluster_matches_local_pool(tmp_path):
    pytest.importorskip("dask.distributed")
    sweep = load_sweep(_sweep_file(tmp_path, MC_AXIS))
    local = run_sweep(sweep, output=tmp_path / "local.h5", workers=2, progress=False)
    cluster = run_sweep(sweep, output=tmp_path / "dask.h5", scheduler="local", workers=2, progress=False)
    ml, sl = _results(local.path)
    md, sd = _results(cluster.path)
    assert sl == sd
    np.testing.assert_array_equal(ml, md)


def test_failures_stay_per_run(tmp_path):
    """A value the schema accepts but the run cannot use (a step too long for the legs' reach) fails that run
    alone; a value the schema refuses is refused before any run."""
    sweep = load_sweep(_sweep_file(tmp_path, "  - {path: trajectory.step_length, values: [0.25, 1.9, 0.25]}\n"))
    out = run_sweep(sweep, output=tmp_path / "f.h5", workers=1, progress=False)
    metrics, status = _results(out.path)
    assert status == ["completed", "error", "completed"]
    assert np.isnan(metrics[1]).all() and np.isfinite(metrics[0]).all()
    assert not out.all_walked and out.complete
    bad = load_sweep(_sweep_file(tmp_path, "  - {path: controller.theta, values: [10, -1, 10]}\n", name="b"))
    with pytest.raises(ConfigError, match="controller.theta"):
        run_sweep(bad, output=tmp_path / "b.h5", workers=1, progress=False)
    assert not (tmp_path / "b.h5").exists()


def _journal_records(path) -> int:
    try:
        return max(0, len(path.read_text().splitlines()) - 1)
    except FileNotFoundError:
        return 0


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
@pytest.mark.slow
def test_killed_sweep_resumes_to_the_same_result(tmp_path, sig):
    axes = "  - {path: plant.segments.stance_leg.mass, distribution: uniform, low: 4.5, high: 5.5, samples: 10}\n"
    sweep_file = _sweep_file(tmp_path, axes, steps=4)
    out = tmp_path / "k.h5"
    journal = journal_path(out)
    cmd = [sys.executable, "-m", "walkctl.cli", "sweep", str(sweep_file), "-o", str(out), "--workers", "2",
           "--no-figures"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.time() + 120
    while _journal_records(journal) < 3 and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    if sig == signal.SIGKILL:
        os.killpg(proc.pid, sig)  # the whole process group: parent and workers die at once
    else:
        proc.send_signal(sig)
    proc.communicate(timeout=60)  # waits, and closes the pipes
    done_before = _journal_records(journal)
    assert 3 <= done_before < 10, "the sweep was not interrupted in the middle"
    if sig == signal.SIGTERM:
        assert proc.returncode == 130
        assert out.exists()  # partial results written on a graceful stop
    resumed = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    ran = re.search(r"10 runs \((\d+) run now\)", resumed.stdout)
    # only what is missing runs again (a torn last line of a killed sweep counts as missing)
    assert ran and 10 - done_before <= int(ran.group(1)) <= 10 - done_before + 1, resumed.stdout
    reference = run_sweep(load_sweep(sweep_file), output=tmp_path / "ref.h5", workers=1, progress=False)
    m_res, s_res = _results(out)
    m_ref, s_ref = _results(reference.path)
    assert s_res == s_ref
    np.testing.assert_array_equal(m_res, m_ref)


def test_resume_refuses_a_changed_sweep(tmp_path):
    sweep_file = _sweep_file(tmp_path, MC_AXIS)
    out = tmp_path / "c.h5"
    journal = journal_path(out)
    journal.write_text(json.dumps({"fingerprint": {"sweep": "something else"}}) + "\n")
    with pytest.raises(ConfigError, match="changed"):
        run_sweep(load_sweep(sweep_file), output=out, resume=True, progress=False)
    with pytest.raises(ConfigError, match="--resume"):
        run_sweep(load_sweep(sweep_file), output=out, progress=False)


def test_set_overrides_change_every_run_and_name_the_output(tmp_path):
    """``walkctl sweep --set``: applied to the base of every run after the file's overrides, stored, part of the
    fingerprint, and a default output of its own (``-<6 hex>``) beside the sweep as written."""
    from walkctl.studies.sweep_run import sweep_output

    sweep_file = _sweep_file(tmp_path, "  - {path: controller.theta, values: [5, 10]}\n", steps=2)
    plain = load_sweep(sweep_file)
    three = load_sweep(sweep_file, ["simulation.steps=3"])
    assert three.overrides_for((5,)) == ("simulation.steps=2", "simulation.steps=3", "controller.theta=5")
    assert sweep_output(plain, None).name == "s.h5"
    assert sweep_output(three, None).name.startswith("s-") and sweep_output(three, None) != sweep_output(plain, None)
    out = tmp_path / "three.h5"
    outcome = run_sweep(three, output=out, workers=1, progress=False)
    metrics, status = _results(outcome.path)
    with h5py.File(out) as f:
        names = json.loads(f["runs/metrics"].attrs["names"])
        assert "simulation.steps=3" in json.loads(f.attrs["overrides"])
    assert status == ["completed", "completed"] and list(metrics[:, names.index("steps_walked")]) == [3, 3]
    # the same output with other --set values is another version of the sweep
    with pytest.raises(ConfigError, match="another version"):
        run_sweep(plain, output=out, workers=1, progress=False)
    typo = load_sweep(sweep_file, ["simulation.stepz=3"])
    with pytest.raises(ConfigError, match="simulation.stepz"):  # before any run
        run_sweep(typo, output=tmp_path / "x.h5", progress=False)
    assert not (tmp_path / "x.h5").exists()
