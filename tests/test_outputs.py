"""No result is lost or silently replaced, and a damaged result is refused: output naming and checks,
atomic writes of results and figures, checksums, shapes, tampered references, bounds checked before compute."""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from walkctl.cli.main import app

from .conftest import ROOT

EXP = ROOT / "experiments" / "acrobot_multi_step.yaml"
runner = CliRunner()


def _run(*args: str) -> tuple[int, str]:
    res = runner.invoke(app, list(args))
    out = res.stdout + (res.stderr if res.stderr_bytes is not None else "")
    assert "Traceback" not in out, out
    return res.exit_code, out


def _simulate(tmp_path: Path, *extra: str, out: str = "a.h5") -> tuple[int, str]:
    return _run("simulate", str(EXP), "--steps", "1", "--no-figures", "-o", str(tmp_path / out), *extra)


@pytest.mark.parametrize("target", ["experiment", "directory", "empty", "unwritable"])
def test_outputs_that_cannot_or_must_not_be_written_are_refused_before_any_compute(tmp_path, target):
    if target == "experiment":
        exp = tmp_path / "e.yaml"
        exp.write_text(EXP.read_text().replace("name: acrobot_multi_step", "name: e"))
        before = exp.read_bytes()
        code, out = _run("simulate", str(exp), "--no-figures", "-o", str(exp))
        assert exp.read_bytes() == before and "experiment file itself" in out
    else:
        (tmp_path / "a_file").write_text("")  # a path below a file cannot be created, not even by root
        path = {"directory": str(tmp_path), "empty": "", "unwritable": str(tmp_path / "a_file" / "x.h5")}[target]
        start = time.perf_counter()
        code, out = _run("simulate", str(EXP), "--no-figures", "-o", path)
        assert time.perf_counter() - start < 5  # refused before tuning and simulating
        assert {"directory": "directory", "empty": "empty", "unwritable": "cannot be written"}[target] in out
    assert code == 2 and len(out) < 1500


def test_an_existing_file_is_replaced_only_by_the_same_configuration_or_with_overwrite(tmp_path):
    precious = tmp_path / "a.h5"
    precious.write_bytes(b"not a result")
    code, out = _simulate(tmp_path)
    assert code == 2 and "--overwrite" in out and precious.read_bytes() == b"not a result"
    assert _simulate(tmp_path, "--overwrite")[0] == 0
    assert _simulate(tmp_path)[0] == 0  # the same configuration again: replaced
    code, out = _simulate(tmp_path, "--set", "controller.theta=6")
    assert code == 2 and "another result" in out


def test_overrides_get_their_own_default_output_name(tmp_path, monkeypatch):
    from walkctl.experiment.run import overrides_tag

    monkeypatch.chdir(tmp_path)
    assert _run("simulate", str(EXP), "--steps", "1", "--no-figures")[0] == 0
    assert _run("simulate", str(EXP), "--steps", "1", "--no-figures", "--set", "controller.theta=6")[0] == 0
    tag = overrides_tag(["controller.theta=6"])
    assert sorted(p.name for p in (tmp_path / "results").glob("*.h5")) == [
        "acrobot_multi_step-" + tag + ".h5", "acrobot_multi_step.h5"]


def test_output_placeholders_other_than_name_are_refused(tmp_path):
    exp = tmp_path / "p.yaml"
    exp.write_text(EXP.read_text() + "\noutput: {path: 'r/{name.__class__.__mro__}.h5'}\n")
    code, out = _run("simulate", str(exp), "--no-figures")
    assert code == 2 and "placeholder" in out


@pytest.mark.parametrize("command,section", [("simulate", "simulation"), ("poincare", "poincare")])
def test_steps_obey_the_schema_bound(tmp_path, command, section):
    code, out = _run(command, str(EXP), "--steps", "1000000000", "--no-figures", "-o", str(tmp_path / "s.h5"))
    assert code == 2 and f"{section}.steps" in out and not (tmp_path / "s.h5").exists()


def test_a_walk_that_would_not_fit_in_memory_is_refused_with_what_it_needs(tmp_path):
    code, out = _run("simulate", str(EXP), "--steps", "100000", "--set", "simulation.sample_time=1.1e-5",
                     "--no-figures", "-o", str(tmp_path / "m.h5"))
    assert code == 2 and "GiB" in out and "sample_time" in out and not (tmp_path / "m.h5").exists()


def test_a_plant_field_the_robot_does_not_have_is_refused(tmp_path):
    code, out = _simulate(tmp_path, "--set", "plant.leg_mass=6")
    assert code == 2 and "plant.leg_mass" in out and "segments" in out


def test_results_are_checksummed_and_a_changed_byte_is_refused(tmp_path):
    assert _simulate(tmp_path)[0] == 0
    path = tmp_path / "a.h5"
    with h5py.File(path) as f:
        ds = f["simulation/q"]
        assert ds.fletcher32
        offset = ds.id.get_chunk_info(0).byte_offset
    data = bytearray(path.read_bytes())
    data[offset + 16:offset + 24] = b"\x7f" * 8
    path.write_bytes(bytes(data))
    code, out = _run("report", str(path))
    assert code == 5 and "/simulation/q" in out and "checksum" in out


def test_a_result_with_datasets_of_the_wrong_shape_is_refused(tmp_path):
    assert _simulate(tmp_path)[0] == 0
    path = tmp_path / "a.h5"
    with h5py.File(path, "r+") as f:
        del f["simulation/qd"]
        f["simulation/qd"] = np.zeros((3, 2))  # rows that do not match t
    code, out = _run("report", str(path))
    assert code == 5 and "qd" in out


def test_a_tampered_reference_is_a_result_file_error_not_a_tuning_failure(tmp_path):
    ref = tmp_path / "r.h5"
    assert _run("tune-trajectory", str(EXP), "-o", str(ref))[0] == 0
    with h5py.File(ref, "r+") as f:
        design = json.loads(f["reference"].attrs["design"])
        design["xi2_0"] *= 1.01
        f["reference"].attrs["design"] = json.dumps(design)
    code, out = _simulate(tmp_path, "--reference", str(ref))
    assert code == 5 and "stored xi2_0" in out


@pytest.mark.slow
def test_figures_are_written_atomically_and_never_through_a_planted_symlink(tmp_path):
    from walkctl.numerics.atomic import atomic_path
    from walkctl.report import report_any

    assert _simulate(tmp_path)[0] == 0
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    link = tmp_path / "a_positions_velocities.png"
    link.symlink_to(victim)
    stale = tmp_path / ".a.h5.999999.abc.tmp"  # left by a process that no longer runs
    stale.write_bytes(b"half")
    written = report_any(tmp_path / "a.h5", formats=("png",))
    assert link in written and not link.is_symlink() and link.read_bytes()[:4] == b"\x89PNG"
    assert victim.read_text() == "keep me"
    with atomic_path(tmp_path / "a.h5") as tmp:
        tmp.write_bytes(b"x")
    assert not stale.exists()
    assert not list(tmp_path.glob(".*.tmp"))


def test_results_get_the_users_umask(tmp_path):
    old = os.umask(0o022)
    try:
        assert _simulate(tmp_path)[0] == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.h5").stat().st_mode) == 0o644


def _default_ctrl_c() -> None:
    """In the child: Ctrl-C as in a terminal. A test run started in the background by a non-interactive shell
    inherits SIGINT ignored (POSIX), and Python then installs no KeyboardInterrupt handler."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.slow
def test_ctrl_c_of_simulate_says_so_and_writes_nothing(tmp_path):
    out = tmp_path / "c.h5"
    proc = subprocess.Popen([sys.executable, "-m", "walkctl.cli", "simulate", str(EXP), "--set",
                             "simulation.engine=scipy", "--steps", "2000", "--no-figures", "-o", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_default_ctrl_c)
    time.sleep(4)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr + stdout
    assert not out.exists() and not list(tmp_path.glob(".*.tmp"))


@pytest.mark.slow
def test_ctrl_c_of_poincare_stops_its_workers_without_a_traceback(tmp_path):
    """The workers leave Ctrl-C to the command (numerics.processes.die_with_parent), which stops the pool."""
    proc = subprocess.Popen([sys.executable, "-m", "walkctl.cli", "poincare", str(EXP), "--set",
                             "simulation.engine=scipy", "--workers", "2", "--no-figures", "-o",
                             str(tmp_path / "p.h5")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_default_ctrl_c)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        kids = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
        if len(kids) >= 2:
            break
        time.sleep(0.05)
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr + stdout and "interrupted" in stderr
    assert not subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()


def test_an_error_is_blamed_on_the_override_that_set_the_field(tmp_path):
    code, out = _simulate(tmp_path, "--set", "controller=lmi_box", "--set", "controller.theta=5")
    assert code == 2 and "(--set controller.theta=5)" in out


def test_the_unsaturated_companion_walk_is_said_and_optional(tmp_path):
    exp = ROOT / "experiments" / "acrobot_pseudo_passive.yaml"  # +-20 N m
    code, out = _run("simulate", str(exp), "--steps", "1", "--no-figures", "-o", str(tmp_path / "u.h5"))
    assert code == 0 and "/unsaturated" in out
    with h5py.File(tmp_path / "u.h5") as f:
        assert "unsaturated" in f
    code, out = _run("simulate", str(exp), "--steps", "1", "--no-figures", "-o", str(tmp_path / "n.h5"),
                     "--no-unsaturated")
    assert code == 0 and "/unsaturated" not in out
    with h5py.File(tmp_path / "n.h5") as f:
        assert "unsaturated" not in f


def test_short_help_and_completion_options_exist():
    code, out = _run("-h")
    assert code == 0 and "--install-completion" in out and "reproduce" in out
    code, out = _run("simulate", "-h")
    assert code == 0 and "--no-unsaturated" in out
