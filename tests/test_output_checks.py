"""The one output check of every command that writes (walkctl.io.outputs): never an input, a directory or a
special file (refused without being opened or replaced, even with --overwrite), writable before any compute,
exit 2 naming the path; and walkctl init all or nothing."""

from __future__ import annotations

import errno
import os
import stat
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from walkctl.cli.main import app
from walkctl.exceptions import ConfigError

from .conftest import ROOT

EXP = ROOT / "experiments" / "acrobot_multi_step.yaml"
SWEEP = ROOT / "experiments" / "sweeps" / "mass_mismatch_analytical.yaml"
runner = CliRunner()


def _run(*args: str) -> tuple[int, str]:
    res = runner.invoke(app, [str(a) for a in args])
    out = res.stdout + (res.stderr if res.stderr_bytes is not None else "")
    assert "Traceback" not in out and not isinstance(res.exception, (TypeError, AttributeError)), out
    return res.exit_code, out


@pytest.fixture
def fifo(tmp_path: Path) -> Path:
    path = tmp_path / "pipe.h5"
    os.mkfifo(path)
    return path


def _is_fifo(path: Path) -> bool:
    return stat.S_ISFIFO(os.lstat(path).st_mode)


@pytest.mark.parametrize("overwrite", [False, True])
def test_simulate_onto_a_fifo_is_refused_without_opening_it(fifo, overwrite):
    start = time.perf_counter()
    code, out = _run("simulate", EXP, "--steps", "1", "--no-figures", "-o", fifo, *(["--overwrite"] * overwrite))
    assert code == 2 and "FIFO" in out and str(fifo) in out and _is_fifo(fifo)
    assert time.perf_counter() - start < 10  # refused before the walk (and the check did not block on the pipe)


def test_a_link_to_a_fifo_is_refused_too(fifo):
    link = fifo.with_name("link.h5")
    link.symlink_to(fifo)
    code, out = _run("simulate", EXP, "--steps", "1", "--no-figures", "-o", link)  # opening it to compare hung
    assert code == 2 and "FIFO" in out and link.is_symlink() and _is_fifo(fifo)


@pytest.mark.parametrize("command", [("simulate", EXP, "--steps", "1", "--no-figures", "--overwrite"),
                                     ("tune-trajectory", EXP, "--overwrite"), ("export-model", "acrobot"),
                                     ("saturation-study", EXP, "--steps", "1"),
                                     ("sweep", SWEEP, "--limit", "1", "--overwrite", "--no-figures")])
def test_a_device_is_never_replaced_even_with_overwrite(command):
    before = os.stat("/dev/null")
    code, out = _run(*command, "-o", "/dev/null")
    after = os.lstat("/dev/null")
    assert code == 2 and "character device" in out and "/dev/null" in out
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino


def test_the_atomic_writer_never_renames_onto_a_special_file(fifo):
    from walkctl.numerics.atomic import atomic_path, write_text_atomic

    with pytest.raises(ConfigError, match="FIFO"):
        write_text_atomic(fifo, "x")
    with pytest.raises(ConfigError, match="FIFO"):  # made while the body ran: refused before the rename
        with atomic_path(fifo.with_name("late.h5")) as tmp:
            tmp.write_text("x")
            os.mkfifo(fifo.with_name("late.h5"))
    assert _is_fifo(fifo) and _is_fifo(fifo.with_name("late.h5")) and not list(fifo.parent.glob(".*.tmp"))
    (fifo.parent / "figure.png").mkdir()  # e.g. a figure's name taken by a folder
    with pytest.raises(ConfigError, match="directory"):
        write_text_atomic(fifo.parent / "figure.png", "x")


@pytest.mark.parametrize("command", [("simulate", EXP, "--no-figures"), ("tune-trajectory", EXP),
                                     ("poincare", EXP, "--no-figures"), ("saturation-study", EXP),
                                     ("sweep", SWEEP, "--no-figures"), ("export-model", "acrobot")])
def test_an_output_where_no_file_can_be_created_is_refused_before_any_compute(command):
    start = time.perf_counter()
    code, out = _run(*command, "-o", "/proc/walk.h5")  # os.access says yes to root here; a probe does not
    assert code == 2 and "/proc/walk.h5" in out and "cannot be written" in out and len(out) < 1500
    assert time.perf_counter() - start < 10


def test_export_model_never_writes_onto_its_input_or_a_directory(tmp_path):
    table = tmp_path / "robot.yaml"
    table.write_bytes((ROOT / "configs" / "robots" / "acrobot.yaml").read_bytes())
    before = table.read_bytes()
    code, out = _run("export-model", table, "-o", table)
    assert code == 2 and "input" in out and table.read_bytes() == before
    link = tmp_path / "alias.yaml"
    os.link(table, link)  # the same file by another name
    code, out = _run("export-model", table, "-o", link)
    assert code == 2 and table.read_bytes() == before
    code, out = _run("export-model", table, "-o", tmp_path)
    assert code == 2 and "directory" in out
    code, out = _run("export-model", table, "-o", tmp_path / "robot.xml")
    assert code == 0 and (tmp_path / "robot.xml").read_text().lstrip().startswith("<")


def _walk_file(tmp_path: Path) -> Path:
    path = tmp_path / "a.h5"
    code, out = _run("simulate", EXP, "--steps", "1", "--no-figures", "-o", path)
    assert code == 0, out
    return path


def _read_only(monkeypatch, folder: Path) -> None:
    """``folder`` as on a read-only mount (root writes through permissions, so they cannot stand for one)."""
    import walkctl.io.outputs as outputs

    real = outputs.tempfile.mkstemp

    def mkstemp(*args, **kwargs):
        if Path(kwargs.get("dir", "")).resolve() == folder.resolve():
            raise OSError(errno.EROFS, "Read-only file system")
        return real(*args, **kwargs)

    monkeypatch.setattr(outputs.tempfile, "mkstemp", mkstemp)


@pytest.mark.slow  # about 2 s at load 4: a walk, then report and animate
def test_report_and_animate_into_a_read_only_folder_are_one_paragraph(tmp_path, monkeypatch):
    walk = _walk_file(tmp_path)
    _read_only(monkeypatch, tmp_path)
    code, out = _run("report", walk)
    assert code == 2 and str(tmp_path) in out and "cannot be written" in out
    code, out = _run("animate", walk)
    assert code == 2 and "cannot be written" in out
    assert not list(tmp_path.glob("*.png")) and not list(tmp_path.glob("*.gif"))


def test_animate_never_writes_onto_the_result_it_reads(tmp_path):
    walk = _walk_file(tmp_path)
    before = walk.read_bytes()
    link = tmp_path / "same.gif"
    os.link(walk, link)
    code, out = _run("animate", walk, "-o", link)
    assert code == 2 and "input" in out and walk.read_bytes() == before


def test_reproduce_into_a_file_is_refused_before_any_claim(tmp_path):
    target = tmp_path / "report.md"
    target.write_text("mine")
    start = time.perf_counter()
    code, out = _run("reproduce", "--quick", "-o", target)
    assert code == 2 and str(target) in out and "folder" in out and target.read_text() == "mine"
    assert time.perf_counter() - start < 10


def test_walk_report_into_a_file_is_a_config_error(tmp_path):
    import walkctl

    walk = walkctl.load(_walk_file(tmp_path))
    page = tmp_path / "walk.html"
    page.write_text("mine")
    with pytest.raises(ConfigError, match="not a folder"):
        walk.report(page)
    with pytest.raises(ConfigError, match="not a folder"):
        walk.save_figures(page)
    with pytest.raises(ConfigError, match="FIFO"):
        os.mkfifo(tmp_path / "p.h5")
        walk.save(tmp_path / "p.h5", overwrite=True)


def test_init_refuses_a_special_file_in_the_way_before_copying_anything(tmp_path):
    from walkctl.cli.commands_users import init_files

    last = init_files()[-1][1]
    (tmp_path / last).parent.mkdir(parents=True)
    os.mkfifo(tmp_path / last)
    code, out = _run("init", tmp_path, "--force")
    assert code == 2 and "FIFO" in out and "nothing was copied" in out
    assert sorted(p for p in tmp_path.rglob("*") if p.is_file() or p.is_symlink()) == []


@pytest.mark.slow  # about 2 s at load 4: three copies of 84 files, each synced
def test_init_is_all_or_nothing_when_a_copy_fails(tmp_path, monkeypatch):
    import walkctl.numerics.atomic as atomic

    real, count = atomic.write_text_atomic, []

    def failing(path, text):
        count.append(path)
        if len(count) == 40:
            raise OSError(errno.ENOSPC, "No space left on device")
        real(path, text)

    monkeypatch.setattr(atomic, "write_text_atomic", failing)
    target = tmp_path / "mine"
    code, out = _run("init", target)
    assert code == 2 and "nothing was copied" in out and not target.exists()
    assert [p.name for p in tmp_path.iterdir()] == []  # no staging folder left behind
    (target / "experiments").mkdir(parents=True)
    (target / "notes.txt").write_text("keep")
    count.clear()
    code, out = _run("init", target)
    assert code == 2 and sorted(p.name for p in target.iterdir()) == ["experiments", "notes.txt"]
    assert not list((target / "experiments").iterdir())
    monkeypatch.setattr(atomic, "write_text_atomic", real)
    code, out = _run("init", target)
    assert code == 0 and (target / "notes.txt").read_text() == "keep"
    assert (target / "configs" / "robots" / "acrobot.yaml").is_file()
    assert not [p for p in target.iterdir() if p.name.startswith(".")]
