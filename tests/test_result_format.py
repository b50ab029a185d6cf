"""docs/result-format.md against real files: one of each kind, every dataset with units, every name documented."""

from __future__ import annotations

import re
import shutil

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from walkctl.cli.main import app
from walkctl.io import results
from walkctl.io.hdf5 import write_group

from .conftest import ROOT

#: cases of parametrized tests that take more than 2 s (measured; marked slow by tests/conftest.py, deselected by
#: the README's `python -m pytest`, run by `.ci/run`)
SLOW_CASES = frozenset({
    'test_every_dataset_has_units_and_a_row_of_the_page[walk]',
})


EXPERIMENTS = ROOT / "experiments"
DOC = (ROOT / "docs" / "result-format.md").read_text(encoding="utf-8")
#: the table rows of the page, split into their cells
ROWS = [[c.strip() for c in line.strip().strip("|").split("|")] for line in DOC.splitlines()
        if line.startswith("| `")]
SWEEP = """name: s
base: {base}
overrides: ['simulation.steps=2', 'saturation={{kind: clip, tau_max: 20.0}}']
keep_trajectories: true
axes:
  - {{path: saturation.tau_max, values: [15.0, 25.0]}}
  - {{path: simulation.engine, values: [auto]}}
metrics: [steps_walked, walked, peak_torque, min_clearance]
"""
#: file -> command line (``-o`` added): the smallest runs that write every group and dataset of the schema
RUNS = {
    "walk": ("simulate", EXPERIMENTS / "chapter5_analytical.yaml", "--steps", "2", "--no-figures"),  # /unsaturated
    "observer": ("simulate", EXPERIMENTS / "acrobot_reduced_observer.yaml", "--steps", "2", "--no-figures"),
    "poincare": ("poincare", EXPERIMENTS / "compass_gait_passive.yaml", "--steps", "2", "--no-figures"),
    # an HZD gait's walk and Poincare file: /reference/theta, /analysis/output_error_*, the restricted_map attribute
    "hzd_poincare": ("poincare", EXPERIMENTS / "four_link_hzd.yaml", "--steps", "2", "--no-figures"),
    "reference": ("tune-trajectory", EXPERIMENTS / "acrobot_pseudo_passive.yaml"),
    "sweep": ("sweep", "{sweep}", "--limit", "2", "--workers", "1", "--no-figures"),
    "study": ("saturation-study", EXPERIMENTS / "acrobot_multi_step.yaml", "--controller", "analytical",
              "--reference-kind", "multi_step", "--steps", "2", "--tolerance", "20", "--upper", "40",
              "--workers", "1"),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """One result file of every kind (about 15 s), shared by the tests of this module."""
    out = tmp_path_factory.mktemp("result_format")
    sweep = out / "s.yaml"
    sweep.write_text(SWEEP.format(base=EXPERIMENTS / "acrobot_multi_step.yaml"))
    runner = CliRunner()
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("WALKCTL_CONFIG_PATH", str(ROOT / "configs"))
        for name, args in RUNS.items():
            argv = [str(a).format(sweep=sweep) for a in args] + ["-o", str(out / f"{name}.h5")]
            res = runner.invoke(app, argv)
            assert res.exit_code == 0, f"{name}: {res.output}"
    return {name: out / f"{name}.h5" for name in RUNS}


def _generic(path: str) -> str:
    """The path as the page writes it: ``/runs/trajectories/<i>/t``, ``/axes/axis_<i>``."""
    return re.sub(r"axis_\d+$", "axis_<i>", re.sub(r"/\d+(?=/|$)", "/<i>", path))


def _objects(path) -> list[tuple[str, bool, dict]]:
    """(``/``-path, is a dataset, attributes) of the root, every group and every dataset of a file."""
    with h5py.File(path, "r") as f:
        found: list[tuple[str, h5py.HLObject]] = [("/", f)]
        f.visititems(lambda name, obj: found.append((f"/{name}", obj)))
        return [(p, isinstance(o, h5py.Dataset), {k: results._plain(v) for k, v in o.attrs.items()})
                for p, o in found]


def _rows_naming(*cells: str) -> list[list[str]]:
    return [row for row in ROWS if all(any(f"`{c}`" in cell for cell in row) for c in cells)]


def _dataset_row(path: str) -> list[str] | None:
    return next((row for row in ROWS if row[0] == f"`{path}`"), None)


def _table_units(path: str) -> str:
    """The entry of :data:`walkctl.io.results.UNITS` for a documented path ('' if none)."""
    group, _, name = path.strip("/").rpartition("/")
    return results.UNITS.get(group, {}).get(name, "")


@pytest.mark.parametrize("name", RUNS)
def test_every_dataset_has_units_and_a_row_of_the_page(files, name):
    datasets = [(p, attrs) for p, is_dataset, attrs in _objects(files[name]) if is_dataset]
    assert datasets
    for path, attrs in datasets:
        units = attrs.get("units")
        assert isinstance(units, str) and units.strip(), f"{name}: {path} has no units"
        doc_path = _generic(path)
        row = _dataset_row(doc_path)
        assert row is not None, f"{name}: {doc_path} is not in docs/result-format.md"
        # the page gives the file's units, or the table's general text for units that depend on the file
        general = _table_units(doc_path)
        assert row[2] == units or (general and row[2].startswith(general)), (doc_path, units, row[2])


@pytest.mark.parametrize("name", RUNS)
def test_every_attribute_is_documented_where_it_is_written(files, name):
    for path, is_dataset, attrs in _objects(files[name]):
        for attr in attrs:
            where = "every dataset" if attr == "units" and is_dataset else f"`{_generic(path)}`"
            rows = [row for row in _rows_naming(attr) if any(where in cell for cell in row)]
            assert rows, f"{name}: attribute {attr!r} of {path} is not in docs/result-format.md"


def test_every_documented_dataset_is_written(files):
    written = {_generic(p) for f in files.values() for p, is_dataset, _ in _objects(f) if is_dataset}
    documented = {row[0].strip("`") for row in ROWS if row[0].startswith("`/")}
    assert documented <= written, sorted(documented - written)


def test_files_without_units_read_as_before(files, tmp_path):
    """Files written before the units attributes (schema version 2 too) are read unchanged."""
    for name, read in (("walk", results.read_walk), ("sweep", results.read_sweep), ("study", results.read_study)):
        old = shutil.copy(files[name], tmp_path / f"{name}.h5")
        with h5py.File(old, "r+") as f:
            for ds in _all_datasets(f):
                del ds.attrs["units"]
        before, after = read(files[name]), read(old)
        if name == "walk":
            assert after.unsaturated is not None
            for group in ("reference", "simulation", "impacts", "analysis"):
                a, b = getattr(after, group), getattr(before, group)
                assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a), group
        elif name == "sweep":
            assert np.array_equal(after.metrics, before.metrics) and after.metric_names == before.metric_names
        else:
            assert after == before


def _all_datasets(f: h5py.File) -> list[h5py.Dataset]:
    found: list[h5py.Dataset] = []
    f.visititems(lambda _, o: found.append(o) if isinstance(o, h5py.Dataset) else None)
    return found


def test_a_dataset_without_units_is_not_written(tmp_path):
    with h5py.File(tmp_path / "x.h5", "w") as f:
        with pytest.raises(KeyError, match="/g/extra has no units"):
            write_group(f, "g", {"t": np.zeros(3), "extra": np.zeros(3)}, {"t": "s"})


@pytest.mark.parametrize("name", RUNS)
def test_every_kind_of_file_records_the_machine(files, name):
    """The root attribute ``machine``: CPU model, numpy/scipy/numba/llvmlite versions, numpy's and scipy's BLAS."""
    import llvmlite
    import numba
    import scipy

    from walkctl.numerics.machine import cpu_model

    with h5py.File(files[name], "r") as f:
        record = results.machine_of(f.attrs)
    assert (record["cpu_model"], record["cpu_model_source"]) == cpu_model()
    assert record["versions"] == {"numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__,
                                  "llvmlite": llvmlite.__version__}
    assert record["llvm_host_cpu"] and record["architecture"] and record["python"]
    used_by = {lib["used_by"] for lib in record["blas"]}
    assert record["blas"] and used_by <= {"numpy", "scipy", "scipy_openblas", "system"}
    for lib in record["blas"]:
        assert {"internal_api", "version", "num_threads", "library"} <= lib.keys(), lib
    assert isinstance(record["environment"], dict)


def test_a_file_written_before_the_machine_was_recorded_reads_as_before(files, tmp_path):
    for name, read in (("walk", results.read_walk), ("sweep", results.read_sweep), ("study", results.read_study)):
        old = shutil.copy(files[name], tmp_path / f"{name}.h5")
        with h5py.File(old, "r+") as f:
            del f.attrs["machine"]
            assert results.machine_of(f.attrs) == {}
        after = read(old)
        attrs = after["attrs"] if isinstance(after, dict) else after.attrs
        assert "machine" not in attrs and results.machine_of(attrs) == {}
        if name == "walk":
            assert after.machine == {} and read(files[name]).machine["cpu_model"]
