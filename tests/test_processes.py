"""No worker outlives its command: every process pool comes from walkctl.numerics.processes.process_pool, whose
workers die with their parent (Linux's PR_SET_PDEATHSIG; elsewhere they poll the parent's pid every second)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from .conftest import ROOT

EXP = ROOT / "experiments" / "acrobot_multi_step.yaml"
SWEEP = ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml"
#: how long the workers may outlive their killed command (the issue's bound on Linux)
GRACE = 10.0


def _descendants(pid: int) -> set[int]:
    out: set[int] = set()
    todo = [pid]
    while todo:
        kids = subprocess.run(["pgrep", "-P", str(todo.pop())], capture_output=True, text=True).stdout.split()
        for k in map(int, kids):
            if k not in out:
                out.add(k)
                todo.append(k)
    return out


def _running(pid: int) -> bool:
    """Alive and not a zombie (an orphan's zombie waits for a reaper that a container may not have)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


def _kill_and_watch(args: list[str], tmp_path: Path, workers: int = 2, timeout: float = 240) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if args[0] == "precompile":  # a cache of its own: the compilation is long enough to be killed in
        env["WALKCTL_CACHE_DIR"] = str(tmp_path / "cache")
    proc = subprocess.Popen([sys.executable, "-m", "walkctl.cli", *args], cwd=tmp_path, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    seen: set[int] = set()
    deadline = time.time() + timeout
    try:
        while time.time() < deadline and proc.poll() is None:
            seen |= _descendants(proc.pid)
            if len([p for p in seen if _running(p)]) >= workers:
                break
            time.sleep(0.1)
        assert proc.poll() is None, f"{args[0]} ended before its pool started: {proc.stderr.read()[-800:]!r}"
        time.sleep(1.0)  # the workers are at work, past their start
        seen |= _descendants(proc.pid)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        end = time.time() + GRACE
        while time.time() < end and any(_running(p) for p in seen):
            time.sleep(0.2)
        alive = [p for p in seen if _running(p)]
        assert not alive, f"{args[0]}: workers {alive} still run {GRACE:.0f} s after kill -9 of the command"
    finally:
        for p in _descendants(proc.pid) | seen:  # only the processes this test started
            try:
                os.kill(p, signal.SIGKILL)
            except OSError:
                pass
        if proc.poll() is None:
            proc.kill()
        proc.stderr.close()


COMMANDS = {
    "sweep": ["sweep", str(SWEEP), "--limit", "6", "--workers", "2", "--no-figures", "-o", "s.h5",
              "--set", "simulation.engine=scipy"],
    "poincare": ["poincare", str(EXP), "--set", "simulation.engine=scipy", "--workers", "2", "--no-figures",
                 "-o", "p.h5"],
    "precompile": ["precompile", "--jobs", "2"],
    "saturation-study": ["saturation-study", str(EXP), "--workers", "2", "--steps", "3", "-o", "sat.h5"],
    "reproduce": ["reproduce", "--quick", "--workers", "2", "-o", "r", "--manifest",
                  str(ROOT / "experiments" / "thesis")],
}


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="pgrep and /proc")
@pytest.mark.parametrize("command", list(COMMANDS))
def test_kill_9_of_a_command_leaves_no_worker(tmp_path, command):
    _kill_and_watch(COMMANDS[command], tmp_path)


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="fork")
def test_workers_without_the_parent_death_signal_poll_their_parent(tmp_path):
    script = tmp_path / "pool.py"
    script.write_text(textwrap.dedent("""
        import multiprocessing, os, sys, time
        import walkctl.numerics.processes as P

        P._parent_death_signal = lambda: False  # as off Linux: the workers find out by polling

        def pid(_):
            time.sleep(0.3)
            return os.getpid()

        pool = P.process_pool(2, mp_context=multiprocessing.get_context("fork"))
        print(" ".join(map(str, sorted(set(pool.map(pid, range(8)))))), flush=True)
        time.sleep(600)
    """))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)}, start_new_session=True)
    try:
        workers = [int(p) for p in proc.stdout.readline().split()]
        assert workers and all(_running(p) for p in workers)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
        end = time.time() + 3 * 1.0 + 2  # three polls and a margin
        while time.time() < end and any(_running(p) for p in workers):
            time.sleep(0.1)
        assert not [p for p in workers if _running(p)]
    finally:
        for p in _descendants(proc.pid):
            os.kill(p, signal.SIGKILL)
        proc.stdout.close()


def test_every_process_pool_comes_from_process_pool():
    """A pool made anywhere else would lack the parent-death setting (precompile's and saturation-study's did)."""
    package = ROOT / "walkctl"
    makers = [p.relative_to(package).as_posix() for p in package.rglob("*.py")
              if "ProcessPoolExecutor(" in p.read_text(encoding="utf-8")]
    assert makers == ["numerics/processes.py"]
