"""The low items of issue 25, each with its test: physical floors on segment masses and lengths, poincare's
steps, a failing Hurwitz condition exits 6, --set paths named, one error for one bad item, a complete sweep is
not "interrupted", manifest text escaped in reproduction.md."""

from __future__ import annotations

import re
import time

import pytest

import walkctl
from walkctl.cli import exit_codes
from walkctl.exceptions import ConfigError

from .conftest import ROOT, run_cli

EXP = ROOT / "experiments" / "acrobot_multi_step.yaml"


_run = run_cli


@pytest.mark.parametrize("field,value", [("mass", "1e-300"), ("mass", "0"), ("length", "1e-300"),
                                         ("mass", "9e-7")])
def test_a_segment_below_the_physical_floor_is_refused_in_one_paragraph(tmp_path, field, value):
    """1e-300 kg passed gt=0 and divided by zero in linearization/embedding.py; mass: 0 also gave a second,
    false error (the segments tuple 'too short' after pydantic dropped the failed item)."""
    code, out = _run("simulate", EXP, "--set", f"robot.segments.stance_leg.{field}={value}", "--steps", "1",
                     "--no-figures", "-o", tmp_path / "m.h5")
    assert code == 2 and f"field 'robot.segments.stance_leg.{field}'" in out and "1e-06" in out
    assert f"(--set robot.segments.stance_leg.{field}={value})" in out  # the index named as --set spells it
    assert out.count("field '") == 1 and "at least 2 items" not in out, out


def test_a_segment_at_the_floor_is_accepted(tmp_path):
    from walkctl.io.experiment import load_experiment

    loaded = load_experiment(EXP, ["robot.segments.stance_leg.mass=1e-6", "robot.segments.stance_leg.length=1e-6",
                                   "robot.segments.stance_leg.com=5e-7"])
    assert loaded.config.robot.segments[0].mass == loaded.config.robot.segments[0].length == 1e-6


def test_poincare_with_no_long_walk_is_refused_before_any_compute():
    """steps=0 was accepted and silently walked one step."""
    start = time.perf_counter()
    with pytest.raises(ConfigError, match="poincare.steps"):
        walkctl.poincare(EXP, steps=0)
    code, out = _run("poincare", EXP, "--steps", "0", "--no-figures")
    assert code == 2
    assert time.perf_counter() - start < 5


def test_gains_that_fail_the_hurwitz_condition_exit_6_before_the_walk(tmp_path):
    out_file = tmp_path / "h.h5"
    code, out = _run("simulate", ROOT / "experiments" / "chapter4_multi_step.yaml", "--set",
                     "controller.gains=[9, 6, 12, 8]", "--steps", "1", "--no-figures", "-o", out_file)
    assert code == exit_codes.DESIGN_FAILED == 6, out
    assert "Hurwitz" in out and "controller.gains" in out and not out_file.exists()


def test_an_override_of_an_unknown_section_is_named():
    code, out = _run("simulate", EXP, "--set", "foo.bar=1", "--no-figures")
    assert code == 2 and "--set foo.bar=1" in out and "'foo'" in out


def test_a_signal_after_the_last_run_is_in_does_not_make_the_sweep_interrupted(tmp_path, monkeypatch):
    """SIGTERM while the pool shuts down, after every run: 'interrupted, --resume' was printed (exit 130/143)."""
    import walkctl.studies.sweep_run as sweep_run
    from walkctl.studies.sweep import load_sweep
    from walkctl.studies.sweep_runner import RunRecord

    def records(cases, workers):
        for case in cases:
            yield RunRecord(case.index, "completed", "walked", {m: 1.0 for m in case.metrics}, 0.01)
        raise KeyboardInterrupt("signal 15")  # as the handler raises it in the pool's shutdown

    monkeypatch.setattr(sweep_run, "local_records", records)
    sweep = load_sweep(ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml")
    outcome = sweep_run.run_sweep(sweep, output=tmp_path / "s.h5", limit=3, progress=False)
    assert outcome.interrupted == "" and outcome.counts == {"completed": 3}
    assert not (tmp_path / "s.h5.journal.jsonl").exists()

    def cut(cases, workers):  # the same signal with a run still to do: interrupted, resumable
        first = next(iter(cases))
        yield RunRecord(first.index, "completed", "walked", {m: 1.0 for m in first.metrics}, 0.01)
        raise KeyboardInterrupt("signal 15")

    monkeypatch.setattr(sweep_run, "local_records", cut)
    outcome = sweep_run.run_sweep(sweep, output=tmp_path / "t.h5", limit=3, progress=False)
    assert outcome.interrupted.startswith("interrupted") and outcome.counts.get("pending") == 2


def test_manifest_text_is_data_in_reproduction_md():
    from walkctl.report.reproduction import markdown
    from walkctl.studies.reproduce import Claim, ClaimResult

    evil = "<script>alert(1)</script> | [click](javascript:alert(1)) *bold* `code` &amp; ~~x~~"
    claim = Claim(claim=evil, where="<img src=x onerror=alert(1)>", passage=evil, page="12", chapter=2,
                  experiment="x.yaml",
                  check="identity", identity="energy_zero_torque", quantity="q", judge={"below": 1.0},
                  thesis="t", verdict="differs", why=evil)
    result = ClaimResult(id="ch2_x", claim=claim, value=1.0, text=evil, passed=True, verdict="differs",
                         command="walkctl simulate `rm -rf /` | x", seconds=0.0)
    md = markdown([result], quick=True)
    row = next(line for line in md.splitlines() if line.startswith("| ch2"))
    cells = row.split("``")[0] + row.split("``")[2]  # outside the code span
    assert not re.search(r"(?<!\\)[<>\[\]*`&~]", cells), row  # no markup character left unescaped
    assert row.count(" | ") == 5 and "\\<script\\>" in row
    assert "``walkctl simulate `rm -rf /` \\| x``" in row  # one code span, whatever backticks it holds
    assert read_verdicts_of(md) == {"ch2_x": "differs"}


def read_verdicts_of(md: str) -> dict[str, str]:
    import tempfile
    from pathlib import Path

    from walkctl.report.reproduction import read_verdicts

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "r.md"
        path.write_text(md)
        return read_verdicts(path)


@pytest.mark.slow
def test_ctrl_c_of_a_dask_sweep_is_one_paragraph_without_worker_warnings(tmp_path):
    """Every worker logged "... ended with CancelledError" (and the nanny its kills) under the message."""
    import os
    import signal
    import subprocess
    import sys

    pytest.importorskip("dask.distributed")
    out = tmp_path / "d.h5"
    journal = tmp_path / "d.h5.journal.jsonl"
    proc = subprocess.Popen([sys.executable, "-m", "walkctl.cli", "sweep",
                             str(ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml"), "--dask", "local",
                             "--workers", "2", "--limit", "40", "--no-figures", "-o", str(out), "--set",
                             "simulation.engine=scipy"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 180
    while time.time() < deadline and proc.poll() is None:  # runs are in flight once the first is journaled
        if journal.exists() and len(journal.read_text().splitlines()) >= 2:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == exit_codes.INTERRUPTED, stderr
    assert "--resume" in stderr and "CancelledError" not in stderr and "WARNING" not in stderr, stderr


@pytest.mark.slow  # 2.5 s: a tuning and a rebuild
def test_a_stored_reference_with_an_absurd_xi2_is_one_paragraph_without_runtime_warnings(tmp_path):
    import json
    import warnings

    import h5py

    ref = tmp_path / "r.h5"
    assert _run("tune-trajectory", EXP, "-o", ref)[0] == 0
    with h5py.File(ref, "r+") as f:
        design = json.loads(f["reference"].attrs["design"])
        design["xi2_0"] = 1e308
        f["reference"].attrs["design"] = json.dumps(design)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, out = _run("simulate", EXP, "--reference", ref, "--steps", "1", "--no-figures", "-o", tmp_path / "w.h5")
    assert code == 5 and "xi2_0 = 1e+308" in out
    assert not [w for w in caught if issubclass(w.category, RuntimeWarning)], [str(w.message) for w in caught]
