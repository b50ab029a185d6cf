"""``walkctl animate`` and :func:`walkctl.report.animation.animate_walk`: the walk as a GIF (or MP4).

The walks are short (2 steps of the Acrobot, about 1.4 s) and the frame rates low, so the module runs in
seconds; the frame count follows :func:`frame_plan`, and Pillow reads every GIF back.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from walkctl.cli import exit_codes
from walkctl.cli.main import app
from walkctl.exceptions import ConfigError, ResultFileError
from walkctl.experiment import run_simulation, tune_trajectory
from walkctl.io.experiment import load_experiment
from walkctl.io.results import read_walk
from walkctl.report import animation as A

ROOT = Path(__file__).resolve().parents[1]
MULTI_STEP = ROOT / "experiments" / "acrobot_multi_step.yaml"
PSEUDO_PASSIVE = ROOT / "experiments" / "acrobot_pseudo_passive.yaml"

runner = CliRunner()


@pytest.fixture(scope="module")
def walk_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 2-step walk of the Acrobot on the multi-step reference."""
    d = tmp_path_factory.mktemp("anim")
    run = run_simulation(load_experiment(MULTI_STEP), output=d / "walk.h5", steps=2)
    assert run.result.status == "completed"
    return run.path


@pytest.fixture(scope="module")
def fall_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A walk that falls in its second step (0.5 N m torque limit)."""
    d = tmp_path_factory.mktemp("anim_fall")
    run = run_simulation(load_experiment(PSEUDO_PASSIVE, ["saturation.tau_max=0.5"]), output=d / "fall.h5", steps=2)
    assert run.result.status != "completed"
    return run.path


def _expected_frames(t: np.ndarray, fps: float) -> int:
    """Frames every 1/fps s of the walk from its first sample, plus the last sample if it is not on that grid."""
    n = math.floor((t[-1] - t[0]) * fps + 1e-9) + 1
    on_grid = abs((t[-1] - t[0]) * fps - (n - 1)) < 1e-6
    return n + (0 if on_grid else 1)


@pytest.mark.slow
def test_gif_has_the_real_time_frames_and_reads_back(walk_file: Path, tmp_path: Path) -> None:
    data = read_walk(walk_file)
    t = data.t
    out = A.animate_walk(data, tmp_path / "walk.gif", fps=10)
    assert out == tmp_path / "walk.gif"
    n = _expected_frames(t, 10)
    assert A.frame_plan(t, 10).n_frames == n
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames == n
        assert im.size == (round(A.FRAME_SIZE[0] * A.FRAME_DPI), round(A.FRAME_SIZE[1] * A.FRAME_DPI))
        assert im.info["duration"] == 100  # ms per frame at 10 fps: real time
        im.seek(n - 1)
        rgb = np.asarray(im.convert("RGB")).reshape(-1, 3)
        assert len(np.unique(rgb, axis=0)) > 8  # drawn, not blank
    assert not list(tmp_path.glob(".*.tmp"))  # written through a temporary file, renamed


def test_frame_plan_real_time_bounded_and_every() -> None:
    t = np.arange(0.0, 1.4 + 1e-9, 0.002)
    plan = A.frame_plan(t, 25)
    assert plan.real_time and plan.speed == 1.0
    np.testing.assert_allclose(t[plan.indices[:-1]], np.arange(plan.n_frames - 1) / 25, atol=2e-3)
    assert plan.indices[-1] == t.size - 1
    # a 150-step walk (about 105 s): bounded to MAX_FRAMES, played faster than real time, the end included
    long = np.arange(0.0, 105.0, 0.002)
    plan = A.frame_plan(long, 25)
    assert plan.n_frames == A.MAX_FRAMES and plan.indices[-1] == long.size - 1
    assert plan.speed == pytest.approx(105.0 * 25 / (A.MAX_FRAMES - 1), rel=1e-3)
    assert "x real time" in plan.describe()
    assert A.frame_plan(long, 25, max_frames=5000).n_frames == 2626  # asked for more: real time again
    plan = A.frame_plan(t, 25, every=100)
    np.testing.assert_array_equal(plan.indices, list(range(0, 701, 100)))
    assert not plan.real_time and plan.every == 100 and "every 100 samples" in plan.describe()
    plan = A.frame_plan(long, 25, every=1)  # every sample of a long walk: still bounded
    assert plan.n_frames == A.MAX_FRAMES and plan.every > 1


def test_max_frames_bounds_the_gif(fall_file: Path, tmp_path: Path) -> None:
    data = read_walk(fall_file)
    out = A.animate_walk(data, tmp_path / "fall.gif", fps=25, max_frames=6)
    with Image.open(out) as im:
        assert im.n_frames == 6


def test_every_joint_is_drawn_and_the_fall_is_named(fall_file: Path) -> None:
    data = read_walk(fall_file)
    frames = A.WalkFrames(data, A.frame_plan(data.t, 25))
    geo = data.geometry
    last = len(data.t) - 1
    frames.show(last, last=True)
    drawn = list(frames.stance.get_segments()) + list(frames.swing.get_segments())
    assert len(drawn) == len(geo["segments"])
    world = frames.scene.world[last]
    for (a, b), seg in zip([s for s, sw in zip(geo["segments"], geo["swing_segments"]) if not sw]
                           + [s for s, sw in zip(geo["segments"], geo["swing_segments"]) if sw], drawn):
        np.testing.assert_allclose(seg, world[[a, b]])
    # one step count everywhere: the walk fell in its second step, after one impact
    assert "step 2; fell in step 2 after 1 completed step" in frames.clock.get_text() and "t =" in frames.clock.get_text()
    assert frames.ending.get_text().startswith(data.status)
    assert len(frames.feet.get_xdata()) == 2  # the stance feet of both steps
    trace = np.column_stack(frames.trace.get_data())
    assert np.isnan(trace[:, 0]).sum() == 1  # the traces of two swing feet, apart at the impact
    ground = frames.ax.lines[0]  # the ground line follows the slope
    np.testing.assert_allclose(ground.get_ydata(), -np.tan(geo.get("slope", 0.0)) * ground.get_xdata())


def test_bad_requests_are_config_errors(walk_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    data = read_walk(walk_file)
    with pytest.raises(ConfigError, match=r"\.gif .*\.mp4"):
        A.animate_walk(data, tmp_path / "walk.avi")
    monkeypatch.setattr(A, "mp4_available", lambda: False)
    with pytest.raises(ConfigError, match="install ffmpeg|Install ffmpeg") as err:
        A.animate_walk(data, tmp_path / "walk.mp4")
    assert "walk.gif" in str(err.value) and "\n" not in str(err.value)
    with pytest.raises(ConfigError, match="1 to 50"):
        A.animate_walk(data, tmp_path / "walk.gif", fps=0)
    with pytest.raises(ConfigError, match="every"):
        A.animate_walk(data, tmp_path / "walk.gif", every=0)
    (tmp_path / "dir.gif").mkdir()
    with pytest.raises(ConfigError, match="directory"):
        A.animate_walk(data, tmp_path / "dir.gif")
    assert not list(tmp_path.glob("walk.*"))


def test_walks_without_samples_or_points_are_result_file_errors(walk_file: Path) -> None:
    data = read_walk(walk_file)
    data.points = np.zeros((0, 0, 2))
    with pytest.raises(ResultFileError, match="joint positions"):
        A.animate_walk(data, Path("unused.gif"))
    data = read_walk(walk_file)
    for key in ("t", "q", "qd", "step", "points"):
        setattr(data, key, getattr(data, key)[:0])
    with pytest.raises(ResultFileError, match="no samples"):
        A.animate_walk(data, Path("unused.gif"))


@pytest.mark.skipif(not A.mp4_available(), reason="ffmpeg is not installed")
def test_mp4_with_ffmpeg(walk_file: Path, tmp_path: Path) -> None:
    out = A.animate_walk(read_walk(walk_file), tmp_path / "walk.mp4", fps=10)
    assert out.stat().st_size > 1000


# --------------------------------------------------------------------------- the command


def _run(*args: object):
    return runner.invoke(app, ["animate", *[str(a) for a in args]])


def test_cli_animate_writes_a_gif(walk_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "cli.gif"
    result = _run(walk_file, "-o", out, "--fps", 5)
    assert result.exit_code == 0, result.output
    n = _expected_frames(read_walk(walk_file).t, 5)
    assert f"wrote {out} ({n} frames at 5 fps, real time)" in result.output
    with Image.open(out) as im:
        assert im.n_frames == n
    result = _run(walk_file, "-o", tmp_path / "k.gif", "--every", 200, "--style", "journal-page")
    assert result.exit_code == 0, result.output
    assert "every 200 samples" in result.output


def test_cli_animate_default_output_beside_the_result(walk_file: Path, tmp_path: Path) -> None:
    copy = tmp_path / "mine.h5"
    shutil.copy(walk_file, copy)
    result = _run(copy, "--max-frames", 3)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "mine.gif").is_file()


def test_cli_animate_errors(walk_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(A, "mp4_available", lambda: False)
    result = _run(walk_file, "-o", tmp_path / "w.mp4")
    assert result.exit_code == exit_codes.CONFIG_ERROR, result.output
    assert "ffmpeg" in result.output and ".gif" in result.output and "Traceback" not in result.output
    assert _run(walk_file, "-o", tmp_path / "w.png").exit_code == exit_codes.CONFIG_ERROR
    assert _run(walk_file, "--fps", 500).exit_code == exit_codes.CONFIG_ERROR
    assert _run(walk_file, "--style", "no-such-style").exit_code == exit_codes.CONFIG_ERROR
    result = _run(tmp_path / "missing.h5")
    assert result.exit_code == exit_codes.RESULT_FILE_ERROR and "no such result file" in result.output
    ref = tune_trajectory(load_experiment(PSEUDO_PASSIVE), tmp_path / "ref.h5", False).path
    result = _run(ref, "-o", tmp_path / "ref.gif")
    assert result.exit_code == exit_codes.RESULT_FILE_ERROR, result.output
    assert "reference file" in result.output and "walkctl simulate" in result.output
    empty = tmp_path / "empty.h5"
    shutil.copy(walk_file, empty)
    with h5py.File(empty, "a") as f:
        for name in ("t", "q", "qd", "tau", "tau_requested", "step", "t_step", "points"):
            data = f[f"simulation/{name}"]
            shape = (0, *data.shape[1:])
            del f[f"simulation/{name}"]
            f.create_dataset(f"simulation/{name}", shape=shape, dtype=float)
    result = _run(empty, "-o", tmp_path / "empty.gif")
    assert result.exit_code == exit_codes.RESULT_FILE_ERROR, result.output
    assert "no samples" in result.output
