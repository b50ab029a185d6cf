"""Result files are checked as they are read (walkctl.io.results.verify_file): every dataset's checksum, those no
command uses included; finite samples; a time that never runs backwards; joint names that match the samples; a
non-empty walk. Exit 5 (ResultFileError in the API) naming the file and what is wrong."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest

import walkctl
from walkctl.exceptions import ResultFileError
from walkctl.io import results

from .conftest import ROOT, run_cli

EXP = ROOT / "experiments" / "acrobot_multi_step.yaml"


_run = run_cli


@pytest.fixture(scope="module")
def walk_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("walk") / "w.h5"
    code, out = _run("simulate", EXP, "--steps", "1", "--no-figures", "-o", path)
    assert code == 0, out
    return path


@pytest.fixture
def copy(walk_file, tmp_path) -> Path:
    target = tmp_path / "w.h5"
    shutil.copy(walk_file, target)
    return target


def _rewrite(path: Path, name: str, value: np.ndarray, checksum: bool = True) -> None:
    """Replace a dataset as a tool would that knows the format: with a valid checksum of its own."""
    with h5py.File(path, "r+") as f:
        units = f[name].attrs.get("units", "1")
        del f[name]
        ds = f.create_dataset(name, data=value, fletcher32=checksum and value.size > 0)
        ds.attrs["units"] = units


def _refused(path: Path, *words: str) -> None:
    code, out = _run("report", path)
    assert code == 5 and str(path) in out and all(w in out for w in words), out
    code, out = _run("animate", path, "-o", path.with_suffix(".gif"))
    assert code == 5 and not path.with_suffix(".gif").exists(), out
    with pytest.raises(ResultFileError, match="|".join(words)):
        walkctl.load(path)


def test_the_untouched_file_reads(copy):
    data = results.read_walk(copy)
    assert data.simulation["t"].size > 0 and data.joint_names == ["pivot", "hip"]


@pytest.mark.parametrize("name,bad", [("simulation/q", np.nan), ("simulation/qd", np.inf), ("simulation/tau", -np.inf),
                                      ("simulation/t", np.nan)])
def test_samples_that_are_not_finite_are_refused_even_with_a_valid_checksum(copy, name, bad):
    with h5py.File(copy) as f:
        value = f[name][()].astype(float)
    value.flat[value.size // 2] = bad
    _rewrite(copy, name, value)
    _refused(copy, f"/{name}", "not finite")


def test_a_time_that_runs_backwards_is_refused(copy):
    with h5py.File(copy) as f:
        t = f["simulation/t"][()]
    t[10], t[11] = t[11], t[10]
    _rewrite(copy, "simulation/t", t)
    _refused(copy, "/simulation/t", "runs backwards")


@pytest.mark.parametrize("change", ["renamed", "missing_actuated", "count", "not_json"])
def test_joint_names_that_do_not_match_the_samples_are_refused(copy, change):
    with h5py.File(copy, "r+") as f:
        geo = json.loads(f.attrs["robot"])
        if change == "renamed":
            geo["joints"] = ["x", "y"]  # the actuated 'hip' is no longer a joint: a traceback before
        elif change == "missing_actuated":
            geo["actuated"] = ["knee"]
        elif change == "count":
            geo["joints"] = ["pivot", "hip", "knee"]
            geo["actuated"] = ["hip"]
        f.attrs["robot"] = "{not json" if change == "not_json" else json.dumps(geo)
    _refused(copy, "'robot'")


def test_a_changed_dataset_no_command_reads_is_refused(copy):
    """/reference/w is drawn by no figure: before, report and load accepted a file changed there."""
    with h5py.File(copy) as f:
        offset = f["reference/w"].id.get_chunk_info(0).byte_offset
    data = bytearray(copy.read_bytes())
    data[offset + 8:offset + 16] = b"\x7f" * 8
    copy.write_bytes(bytes(data))
    _refused(copy, "/reference/w", "checksum")


def test_a_dataset_rewritten_without_its_checksum_is_refused(copy):
    with h5py.File(copy) as f:
        w = f["reference/w"][()]
    _rewrite(copy, "reference/w", w + 1.0, checksum=False)
    _refused(copy, "/reference/w", "no checksum")


def test_an_empty_walk_is_refused(copy):
    with h5py.File(copy) as f:
        names = [k for k, v in f["simulation"].items() if isinstance(v, h5py.Dataset)]
        shapes = {k: f["simulation"][k].shape for k in names}
    for k in names:
        _rewrite(copy, f"simulation/{k}", np.zeros((0, *shapes[k][1:])))
    _refused(copy, "no samples")


def test_a_kind_that_is_an_array_is_a_result_file_error(copy):
    with h5py.File(copy, "r+") as f:
        f.attrs["kind"] = np.array([1, 2, 3])
    with pytest.raises(ResultFileError, match="'kind'"):
        walkctl.load(copy)
    code, out = _run("report", copy)
    assert code == 5 and "'kind'" in out


def _sweep_file(path: Path, trajectory: dict[str, np.ndarray]) -> Path:
    from walkctl.studies.sweep_runner import RunRecord

    records = {i: RunRecord(i, "completed", "walked", {"steps_walked": 2.0}, 0.1) for i in range(2)}
    results.write_sweep_file(path, {"metrics": json.dumps(["steps_walked"])}, "name: base\n", [],
                             [("controller.theta", [5.0, 10.0])], [(5.0,), (10.0,)], ["steps_walked"],
                             ["steps walked [1]"], records, {0: trajectory, 1: trajectory})
    return path


def test_a_sweep_is_verified_whole_its_kept_trajectories_included(tmp_path):
    t = np.linspace(0.0, 1.0, 50)
    good = {"t": t, "q": np.zeros((50, 2)), "qd": np.zeros((50, 2)), "tau": np.zeros((50, 1)),
            "step": np.zeros(50, dtype=int)}
    path = _sweep_file(tmp_path / "s.h5", good)
    assert results.read_sweep(path).n_runs == 2 and set(results.read_sweep_trajectories(path)) == {0, 1}
    q = good["q"].copy()
    q[7, 1] = np.nan
    nan = _sweep_file(tmp_path / "nan.h5", {**good, "q": q})
    for reader in (results.read_sweep, results.read_sweep_trajectories):  # the table's reader too
        with pytest.raises(ResultFileError, match="not finite"):
            reader(nan)
    back = _sweep_file(tmp_path / "back.h5", {**good, "t": t[::-1].copy()})
    with pytest.raises(ResultFileError, match="runs backwards"):
        results.read_sweep(back)
    code, out = _run("report", nan)
    assert code == 5 and "/runs/trajectories/" in out


def test_a_reference_that_is_a_fifo_is_refused_without_opening_it(tmp_path):
    import os

    fifo = tmp_path / "ref.h5"
    os.mkfifo(fifo)  # h5py would block in open() until a writer came
    code, out = _run("simulate", EXP, "--reference", fifo, "--steps", "1", "--no-figures", "-o", tmp_path / "w.h5")
    assert code == 5 and str(fifo) in out
