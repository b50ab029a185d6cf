"""Nothing a sweep finished is lost: trajectories journaled per run, torn journals, resolved fingerprints, kills at
random points, outputs that would replace another result, and workers that die with their command."""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from walkctl.exceptions import ConfigError, ResultFileError
from walkctl.studies import sweep_store
from walkctl.studies.sweep import load_sweep, run_sweep
from walkctl.studies.sweep_store import Journal, journal_path, trajectory_dir

from .conftest import ROOT

BASE = ROOT / "experiments" / "acrobot_multi_step.yaml"
AXIS = "  - {path: plant.segments.stance_leg.mass, distribution: uniform, low: 4.5, high: 5.5, samples: 4}\n"


def _sweep_file(tmp_path: Path, axes: str = AXIS, keep: bool = True, name: str = "s", steps: int = 2) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nbase: {BASE}\noverrides: ['simulation.steps={steps}']\nseed: 3\n"
                    f"keep_trajectories: {str(keep).lower()}\naxes:\n{axes}"
                    f"metrics: [steps_walked, walked, peak_torque]\n")
    return path


def _contents(path: Path) -> dict[str, np.ndarray]:
    """Every dataset of a sweep result, trajectories included."""
    out: dict[str, np.ndarray] = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def _assert_same(a: Path, b: Path) -> None:
    ca, cb = _contents(a), _contents(b)
    assert sorted(ca) == sorted(cb)
    for key in ca:
        if key.endswith("wall_time"):
            continue
        np.testing.assert_array_equal(ca[key], cb[key], err_msg=key)


def test_a_finished_sweep_keeps_its_trajectories_and_leaves_no_journal(tmp_path):
    sweep = load_sweep(_sweep_file(tmp_path))
    out = run_sweep(sweep, output=tmp_path / "a.h5", workers=1, progress=False)
    assert out.complete and not journal_path(out.path).exists() and not trajectory_dir(out.path).exists()
    with h5py.File(out.path) as f:
        assert sorted(f["runs/trajectories"]) == ["0", "1", "2", "3"]
        assert json.loads(f.attrs["fingerprint"])["runs"] == 4
    again = run_sweep(sweep, output=tmp_path / "a.h5", workers=1, progress=False)  # the same sweep: replaced
    assert again.ran == 4
    _assert_same(out.path, again.path)


class _Killed(BaseException):
    """Stands for kill -9: nothing after it runs, no handler sees it."""


@pytest.mark.slow
def test_kills_at_random_points_then_resume_give_the_uninterrupted_result_bit_for_bit(tmp_path, monkeypatch):
    """20 trials (seeded): the sweep dies at a random run, half the time in the middle of writing its journal
    line (a torn tail) or between its trajectory and its line; the resumed result equals an uninterrupted run's,
    trajectories included."""
    sweep = load_sweep(_sweep_file(tmp_path))
    reference = run_sweep(sweep, output=tmp_path / "ref.h5", workers=1, progress=False).path
    real_append = Journal.append
    rng = random.Random(20261215)
    for trial in range(20):
        out = tmp_path / f"t{trial}.h5"
        kill_at, how = rng.randrange(4), rng.choice(["before", "torn", "after_trajectory"])
        calls = {"n": 0}

        def dying_append(self, rec, kill_at=kill_at, how=how, calls=calls):
            if calls["n"] == kill_at:
                if how == "torn":
                    self._file.write(json.dumps(rec.to_json())[:17])  # cut mid-record, no newline
                    self._file.flush()
                elif how == "after_trajectory":
                    real_append(self, rec)
                    self._file.close()
                    lines = self.path.read_bytes().splitlines(keepends=True)
                    self.path.write_bytes(b"".join(lines[:-1]))  # the trajectory is on disk, its line is not
                raise _Killed
            calls["n"] += 1
            real_append(self, rec)

        monkeypatch.setattr(Journal, "append", dying_append)
        with pytest.raises(_Killed):
            run_sweep(sweep, output=out, workers=1, progress=False)
        monkeypatch.setattr(Journal, "append", real_append)
        assert not out.exists()
        # a run that finished is on disk; with nothing finished the journal is removed as it would block a rerun
        assert journal_path(out).exists() == (kill_at > 0 or how == "after_trajectory")
        resumed = run_sweep(sweep, output=out, resume=True, workers=1, progress=False)
        assert resumed.complete and resumed.ran == 4 - kill_at, (trial, how, kill_at, resumed.ran)
        _assert_same(reference, out)
        assert not journal_path(out).exists()


def _journal_with(tmp_path: Path, lines: list[str], tail: str = "") -> tuple[Path, dict]:
    from walkctl.io.experiment import load_experiment

    sweep = load_sweep(_sweep_file(tmp_path, keep=False))
    fp = sweep_store.sweep_fingerprint(sweep, load_experiment(sweep.base_path, sweep.spec.overrides).resolved_yaml(), 4)
    path = tmp_path / "j.h5.journal.jsonl"
    path.write_text(json.dumps({"fingerprint": fp}) + "\n" + "".join(line + "\n" for line in lines) + tail)
    return path, fp


def _record(i: int) -> str:
    return json.dumps({"index": i, "status": "completed", "message": "m", "metrics": {"walked": 1.0},
                       "wall_time": 0.1})


def test_a_torn_tail_is_cut_off_and_the_next_record_starts_on_its_own_line(tmp_path):
    path, fp = _journal_with(tmp_path, [_record(0)], tail='{"index": 1, "sta')
    j = Journal(path, fp, resume=True, fresh=False)
    assert sorted(j.records) == [0] and j.torn == 1
    from walkctl.studies.sweep_runner import RunRecord

    j.append(RunRecord(2, "completed", "m", {"walked": 1.0}, 0.1))
    j.close()
    lines = path.read_text().splitlines()
    assert [json.loads(x)["index"] for x in lines[1:]] == [0, 2]
    again = Journal(path, fp, resume=True, fresh=False)
    assert sorted(again.records) == [0, 2]
    again.close()


@pytest.mark.parametrize("content", ["not json at all\n", '{"fingerprint": "an old string"}\n', ""])
def test_a_damaged_journal_header_is_a_result_file_error(tmp_path, content):
    path = tmp_path / "x.h5.journal.jsonl"
    path.write_text(content + _record(0) + "\n")
    with pytest.raises(ResultFileError, match="header"):
        Journal(path, {"runs": 4}, resume=True, fresh=False)


def test_a_damaged_line_before_the_last_is_a_result_file_error(tmp_path):
    path, fp = _journal_with(tmp_path, [_record(0), "garbage", _record(1)])
    with pytest.raises(ResultFileError, match="line 3"):
        Journal(path, fp, resume=True, fresh=False)


def test_resume_refuses_an_edited_config_block_named_by_an_axis(tmp_path, monkeypatch):
    """The fingerprint resolves every axis value: editing the controller block a run uses is noticed, and the
    message says what changed."""
    blocks = tmp_path / "blocks" / "controllers"
    blocks.mkdir(parents=True)
    (blocks / "mine.yaml").write_text("kind: analytical\ntheta: 5\n")
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", str(tmp_path / "blocks"))
    sweep_file = _sweep_file(tmp_path, "  - {path: controller, values: [mine, analytical]}\n", keep=False)
    out = tmp_path / "b.h5"
    real_append = Journal.append

    def die_after_first(self, rec):
        real_append(self, rec)
        raise _Killed

    monkeypatch.setattr(Journal, "append", die_after_first)
    with pytest.raises(_Killed):
        run_sweep(load_sweep(sweep_file), output=out, workers=1, progress=False)
    monkeypatch.setattr(Journal, "append", real_append)
    (blocks / "mine.yaml").write_text("kind: analytical\ntheta: 7\n")
    with pytest.raises(ConfigError, match="named by an axis changed"):
        run_sweep(load_sweep(sweep_file), output=out, resume=True, workers=1, progress=False)
    (blocks / "mine.yaml").write_text("kind: analytical\ntheta: 5\n")  # as it was, but found elsewhere:
    elsewhere = tmp_path / "elsewhere" / "controllers"
    elsewhere.mkdir(parents=True)
    (elsewhere / "mine.yaml").write_text("kind: analytical\ntheta: 5\n")
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", str(elsewhere.parent))
    with pytest.raises(ConfigError, match=r"^\S+: \$WALKCTL_CONFIG_PATH changed"):
        run_sweep(load_sweep(sweep_file), output=out, resume=True, workers=1, progress=False)
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", str(tmp_path / "blocks"))
    assert run_sweep(load_sweep(sweep_file), output=out, resume=True, workers=1, progress=False).ran == 1


def test_a_bad_axis_path_is_refused_before_any_run(tmp_path):
    sweep = load_sweep(_sweep_file(tmp_path, "  - {path: controler.theta, values: [5, 10]}\n", keep=False))
    out = tmp_path / "p.h5"
    with pytest.raises(ConfigError, match="controler"):
        run_sweep(sweep, output=out, workers=1, progress=False)
    assert not out.exists() and not journal_path(out).exists()


def test_outputs_that_would_destroy_an_input_or_another_result_are_refused(tmp_path):
    sweep_file = _sweep_file(tmp_path, keep=False)
    sweep = load_sweep(sweep_file)
    for target in (sweep_file, tmp_path):
        with pytest.raises(ConfigError, match="sweep file|directory"):
            run_sweep(sweep, output=target, workers=1, progress=False)
    assert sweep_file.read_text().startswith("name:")
    other = tmp_path / "other.h5"
    other.write_bytes(b"precious")
    with pytest.raises(ConfigError, match="--overwrite"):
        run_sweep(sweep, output=other, workers=1, progress=False)
    assert other.read_bytes() == b"precious"
    out = run_sweep(sweep, output=tmp_path / "mine.h5", workers=1, progress=False)
    changed = load_sweep(_sweep_file(tmp_path, AXIS.replace("samples: 4", "samples: 3"), keep=False, name="s"))
    with pytest.raises(ConfigError, match="another version of this sweep"):
        run_sweep(changed, output=out.path, workers=1, progress=False)
    assert run_sweep(changed, output=out.path, workers=1, progress=False, overwrite=True).complete


def test_an_output_placeholder_cannot_reach_attributes(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(f"name: s\nbase: {BASE}\noutput: 'r/{{name.__class__.__mro__}}.h5'\naxes:\n{AXIS}")
    with pytest.raises(ConfigError, match="placeholder"):
        run_sweep(load_sweep(path), workers=1, progress=False)


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    return [int(x) for x in out.stdout.split()]


def _alive(pids: list[int]) -> list[int]:
    alive = []
    for p in pids:
        try:
            with open(f"/proc/{p}/stat") as f:
                if f.read().split(")")[-1].split()[0] != "Z":
                    alive.append(p)
        except FileNotFoundError:
            pass
    return alive


def _wait_for_children(proc: subprocess.Popen, n: int, timeout: float = 120) -> list[int]:
    deadline = time.time() + timeout
    while time.time() < deadline and proc.poll() is None:
        kids = _children(proc.pid)
        if len(kids) >= n:
            return kids
        time.sleep(0.05)
    raise AssertionError(f"the command started no {n} worker processes ({proc.poll()})")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="parent-death signal: Linux")
@pytest.mark.parametrize("command", ["sweep", "poincare"])
def test_no_worker_outlives_a_killed_command(tmp_path, command):
    """kill -9 of the command alone (not its process group): its pool's workers exit within seconds."""
    if command == "sweep":
        axis = "  - {path: plant.segments.stance_leg.mass, distribution: uniform, low: 4.5, high: 5.5, samples: 40}\n"
        args = ["sweep", str(_sweep_file(tmp_path, axis, keep=False, steps=6)), "-o", str(tmp_path / "k.h5"),
                "--workers", "2", "--no-figures"]
    else:
        args = ["poincare", str(BASE), "--set", "simulation.engine=scipy", "--workers", "2", "--no-figures",
                "-o", str(tmp_path / "p.h5")]
    proc = subprocess.Popen([sys.executable, "-m", "walkctl.cli", *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        workers = _wait_for_children(proc, 2)
        time.sleep(0.3)  # the workers' initializers have run
        proc.kill()
        proc.wait(timeout=30)
        deadline = time.time() + 10
        while _alive(workers) and time.time() < deadline:
            time.sleep(0.1)
        assert not _alive(workers), f"workers {workers} outlived their command"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
