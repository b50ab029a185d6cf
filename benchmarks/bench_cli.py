"""The command line from a user's seat, side by side in one run: the import floor, the warm whole command, the
cold first run part by part, and the analysis after the walk before and after its vectorization (issue 21).

Prints a markdown report: the machine and its load, then

* the import floor, ``python -c 'import numpy, numba'`` (the median of ``--repeat`` runs);
* the warm whole command, ``walkctl simulate experiments/acrobot_multi_step.yaml --steps 150 --no-figures``
  (process start to exit, the median of ``--repeat`` runs after ``walkctl precompile`` of the experiment and one
  run that loads the caches), and its target, 1.0 s plus the floor;
* the README's first command, ``walkctl simulate experiments/acrobot_multi_step.yaml`` with figures in the
  default format, in a fresh temporary ``$WALKCTL_CACHE_DIR`` (and no ``$NUMBA_CACHE_DIR``), with every module
  compiled to bytecode anew (``PYTHONPYCACHEPREFIX`` to an empty temporary directory: no ``.pyc`` of walkctl or
  of any installed package is used) and, as after ``pip install``, with only walkctl's own modules uncompiled
  (a copy of the package on ``PYTHONPATH``, ``PYTHONDONTWRITEBYTECODE``); against the target of 15 s;
* the same first run part by part (imports, model generation, the rest of the build, the walk, the analysis,
  the result file, the figures, the page), timed by a driver that calls what ``walkctl simulate`` calls;
* ``hypothesis_report`` on a 150-step compiled walk: the per-sample loop it replaced (kept here as the
  baseline) against the vectorized one, with their largest difference.

``--baseline DIR`` runs the three commands also on another source tree (e.g. ``git archive <commit> | tar -x
-C DIR``), in the same run, as the "before" column.

    python benchmarks/bench_cli.py                       # about 2 minutes on a quiet 2-core machine
    python benchmarks/bench_cli.py --baseline /tmp/before --repeat 5
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
from bench_engines import machine  # the machine and its load, as every benchmark prints them

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "experiments" / "acrobot_multi_step.yaml"
#: the targets of issue 21 [s]: the warm command within the floor plus this, the first run within the other
WARM_ALLOWANCE, FIRST_RUN_TARGET = 1.0, 15.0


def timed(argv: list[str], env: dict[str, str], cwd: Path) -> tuple[float, str]:
    """(wall seconds from process start to exit, stdout) of one process; an error for a failed one.

    ``cwd`` must not hold a ``walkctl/`` (``python -m`` and ``-c`` put it first on the path): a temporary
    directory, so that the tree on ``PYTHONPATH`` is the one that runs."""
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, env=env, cwd=cwd)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return wall, proc.stdout


def environment(source: Path, **extra: str) -> dict[str, str]:
    """The environment of a process that runs walkctl from ``source`` (a source tree with ``walkctl/``)."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "PYTHONPYCACHEPREFIX",
                                                            "PYTHONDONTWRITEBYTECODE")}
    env["PYTHONPATH"] = os.pathsep.join([str(source), *filter(None, [os.environ.get("PYTHONPATH")])])
    env.update(extra)
    return env


def median(fn: Callable[[], float], repeat: int) -> float:
    return statistics.median(fn() for _ in range(repeat))


def engine_of(stdout: str) -> str:
    line = next((ln for ln in stdout.splitlines() if ln.startswith("engine: ")), "")
    return line.removeprefix("engine: ").split(" ", 1)[0] or "(not printed)"


# ------------------------------------------------------------------------------------------------ sections
def floor(repeat: int) -> tuple[list[str], float]:
    env = environment(ROOT)
    t = median(lambda: timed([sys.executable, "-c", "import numpy, numba"], env, Path(tempfile.gettempdir()))[0],
               repeat)
    return [f"- import floor, `python -c 'import numpy, numba'`: {t:.2f} s (median of {repeat})"], t


def warm(trees: dict[str, Path], repeat: int, floor_s: float, tmp: Path) -> list[str]:
    rows = ["| `walkctl simulate experiments/acrobot_multi_step.yaml --steps 150 --no-figures`, warm | "
            + " | ".join(trees) + " |", "| --- |" + " --- |" * len(trees)]
    times, engines = [], []
    for label, source in trees.items():
        env = environment(source, WALKCTL_CACHE_DIR=str(tmp / f"warm-{label}"))
        argv = [sys.executable, "-m", "walkctl", "simulate", str(source / EXPERIMENT.relative_to(ROOT)), "--steps",
                "150", "--no-figures", "--overwrite", "-o", str(tmp / f"warm-{label}.h5")]
        # warm: the engine and the experiment's kernels compiled (as `walkctl precompile` leaves them), then
        # one run that loads every cache
        timed([sys.executable, "-m", "walkctl", "precompile", argv[4], "--jobs", "1"], env, tmp)
        timed(argv, env, tmp)
        times.append(median(lambda: timed(argv, env, tmp)[0], repeat))
        engines.append(engine_of(timed(argv, env, tmp)[1]))
    rows.append(f"| whole process, median of {repeat} | " + " | ".join(f"{t:.2f} s" for t in times) + " |")
    rows.append("| engine | " + " | ".join(engines) + " |")
    rows.append(f"| target: 1.0 s + the floor ({floor_s:.2f} s) | " + " | ".join(
        f"{floor_s + WARM_ALLOWANCE:.2f} s ({'met' if t <= floor_s + WARM_ALLOWANCE else 'missed'})"
        for t in times) + " |")
    return rows


def first_run(trees: dict[str, Path], tmp: Path) -> list[str]:
    """The README's first command in a fresh cache, bytecode compiled anew (all of it, or walkctl's only)."""
    rows = ["| `walkctl simulate experiments/acrobot_multi_step.yaml`, first run, cold cache | "
            + " | ".join(trees) + " |", "| --- |" + " --- |" * len(trees)]
    every, own, engines = [], [], []
    for label, source in trees.items():
        run = tmp / f"first-{label}"
        run.mkdir()
        argv = [sys.executable, "-m", "walkctl", "simulate", str(source / EXPERIMENT.relative_to(ROOT)), "-o",
                str(run / "a" / "walk.h5")]
        env = environment(source, WALKCTL_CACHE_DIR=str(run / "cache-a"), PYTHONPYCACHEPREFIX=str(run / "pyc"))
        t, out = timed(argv, env, run)
        every.append(t)
        engines.append(engine_of(out))
        copy = run / "src"  # walkctl's modules without bytecode, the installed packages' bytecode in use
        shutil.copytree(source / "walkctl", copy / "walkctl", ignore=shutil.ignore_patterns("__pycache__"))
        env = environment(copy, WALKCTL_CACHE_DIR=str(run / "cache-b"), PYTHONDONTWRITEBYTECODE="1")
        argv[-1] = str(run / "b" / "walk.h5")
        own.append(timed(argv, env, run)[0])
    rows.append("| no bytecode at all (`PYTHONPYCACHEPREFIX` empty) | " + " | ".join(f"{t:.1f} s" for t in every) + " |")
    rows.append("| no bytecode of walkctl (as after `pip install`) | " + " | ".join(f"{t:.1f} s" for t in own) + " |")
    rows.append("| engine | " + " | ".join(engines) + " |")
    rows.append("| target | " + " | ".join(f"{FIRST_RUN_TARGET:.0f} s ({'met' if t <= FIRST_RUN_TARGET else 'missed'})"
                                           for t in every) + " |")
    return rows


#: run in a fresh process: the parts of ``walkctl simulate`` (``cli.main.simulate``), each timed; prints JSON
_PARTS = r'''
import json, sys, time, warnings
from pathlib import Path
marks = {}
t = time.perf_counter()
def mark(name):
    global t
    now = time.perf_counter(); marks[name] = marks.get(name, 0.0) + now - t; t = now
import numpy, numba  # the floor, counted apart
mark("numpy and numba")
from walkctl.cli import main as cli
import walkctl.experiment.build
from walkctl.experiment import run as R
from walkctl.io import results
B = sys.modules["walkctl.experiment.build"]  # (walkctl.experiment.build is also the name of a function)
mark("walkctl's imports (CLI, experiment, io)")
from walkctl.io.experiment import load_experiment
with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    loaded = load_experiment(sys.argv[1])
mark("loading the experiment (the plugins' schemas)")
robot = B.build_robot(loaded)
mark("the robot's model (sympy generation when not cached)")
built = B.build(loaded)
mark("the rest of the build (reference tuning, controller)")
result = R.walk(loaded, built, planned_steps=loaded.config.simulation.steps)
mark("the walk (" + result.info.get("engine", "?") + ")")
analysis = R.analyse_walk(built, result)
mark("the analysis (tracking, hypotheses)")
path = Path(sys.argv[2])
results.write_walk_file(path, loaded, built, result, analysis, B.specs_used(loaded))
mark("the result file")
from walkctl.report import walk as W
mark("the report's imports (matplotlib)")
written = W.report_walk(path, page=False)
mark("the figures (" + ", ".join(sorted({p.suffix for p in written})) + ")")
data = W.read_walk(path)
W.walk_page(data, W.summary_sections(data), written, path, W.has_positions(data)).write(W.page_path(path.parent, path))
mark("the page")
print(json.dumps(marks))
'''


def parts(source: Path, tmp: Path) -> list[str]:
    """The first run's parts, cold cache and bytecode compiled anew."""
    run = tmp / "parts"
    run.mkdir()
    env = environment(source, WALKCTL_CACHE_DIR=str(run / "cache"), PYTHONPYCACHEPREFIX=str(run / "pyc"))
    t, out = timed([sys.executable, "-c", _PARTS, str(EXPERIMENT), str(run / "walk.h5")], env, run)
    marks: dict[str, float] = json.loads(out.strip().splitlines()[-1])
    rows = ["| first run, part by part (cold cache, no bytecode) | seconds |", "| --- | --- |"]
    rows += [f"| {name} | {sec:.2f} |" for name, sec in marks.items()]
    rows.append(f"| the process, start to exit | {t:.2f} |")
    return rows


def analysis(repeat: int) -> list[str]:
    import warnings

    sys.path.insert(0, str(ROOT))  # tests.oracles: the loop it replaced, the oracle of tests/test_analysis.py
    from tests.oracles import hypothesis_report_per_sample
    from walkctl.analysis.hypotheses import hypothesis_report
    from walkctl.experiment import build
    from walkctl.experiment.run import walk
    from walkctl.io.experiment import load_experiment

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        loaded = load_experiment(EXPERIMENT, ["simulation.engine=compiled"])
    built = build(loaded)
    result = walk(loaded, built, steps=150)
    robot = built.plant

    def seconds(fn: Callable[[], Any]) -> Callable[[], float]:
        def run() -> float:
            t0 = time.perf_counter()
            fn()
            return time.perf_counter() - t0
        return run

    before = median(seconds(lambda: hypothesis_report_per_sample(robot, result)), max(1, repeat // 2))
    after = median(seconds(lambda: hypothesis_report(robot, result)), repeat)
    a, b = hypothesis_report_per_sample(robot, result), hypothesis_report(robot, result)
    diff = max(float(np.nanmax(np.abs(a[k] - b[k]))) if np.isfinite(a[k]).any() else 0.0 for k in a)
    return ["| `hypothesis_report`, 150-step walk | per-sample loop (before) | vectorized (after) | speed-up |",
            "| --- | --- | --- | --- |",
            f"| {len(result.t):,} samples, {result.steps_completed} impacts | {before:.2f} s | {after * 1e3:.0f} ms "
            f"| {before / after:.0f}x |",
            f"- largest difference of any metric between the two: {diff:.1e} (tests/test_analysis.py allows 1e-7 N)"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5, help="runs of each warm measurement (the median)")
    parser.add_argument("--baseline", type=Path, help="another source tree (with walkctl/), measured as 'before'")
    args = parser.parse_args()
    trees = {"this tree": ROOT} if args.baseline is None else {"before": args.baseline.resolve(), "after": ROOT}
    print("\n".join(machine()), "\n")
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        rows, floor_s = floor(args.repeat)
        print("\n".join(rows), "\n", flush=True)
        for section in (lambda: warm(trees, args.repeat, floor_s, tmp), lambda: first_run(trees, tmp),
                        lambda: parts(ROOT, tmp), lambda: analysis(args.repeat)):
            print("\n".join(section()), "\n", flush=True)
    print(f"- load average at the end: {', '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
