"""The record of the machine every result file carries (walkctl.numerics.machine)."""

from __future__ import annotations

import json
import platform
from pathlib import Path

import pytest

from walkctl.numerics import machine as m


def test_the_cpu_model_is_the_first_model_name_of_cpuinfo(tmp_path: Path) -> None:
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 7B13 64-Core Processor\n\n"
                    "processor\t: 1\nmodel name\t: another\n")
    assert m.cpu_model(info) == ("AMD EPYC 7B13 64-Core Processor", str(info))


@pytest.mark.parametrize("text", [None, "processor\t: 0\nFeatures\t: fp asimd\n", "model name\t:   \n"])
def test_without_a_model_name_the_cpu_model_is_platform_processor(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                                   text: str | None) -> None:
    """A missing file (macOS, Windows) or one naming no model (some ARM kernels): ``platform.processor()``, else
    ``unknown``."""
    info = tmp_path / "cpuinfo"
    if text is not None:
        info.write_text(text)
    monkeypatch.setattr(platform, "processor", lambda: "arm")
    assert m.cpu_model(info) == ("arm", "platform.processor()")
    monkeypatch.setattr(platform, "processor", lambda: "")
    assert m.cpu_model(info) == ("unknown", "unknown")


@pytest.mark.parametrize("path, owner", [
    ("/venv/lib/python3.11/site-packages/numpy.libs/libscipy_openblas64_-32a4b2a6.so", "numpy"),
    ("/venv/lib/python3.11/site-packages/scipy.libs/libopenblasp-r0-23e5df77.3.21.dev.so", "scipy"),
    ("/venv/lib/python3.11/site-packages/numpy/.libs/libopenblas.so", "numpy"),
    ("/venv/lib/python3.11/site-packages/scipy_openblas32/lib/libscipy_openblas.so", "scipy_openblas"),
    ("/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3", "system"),
])
def test_each_blas_is_attributed_to_the_package_that_ships_it(path: str, owner: str) -> None:
    assert m._owner(path) == owner


def test_the_record_names_the_packages_the_blas_and_the_cpu_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    import numba
    import numpy as np

    monkeypatch.setenv("OPENBLAS_CORETYPE", "Haswell")
    monkeypatch.delenv("NUMBA_CPU_NAME", raising=False)
    record = m.machine()
    json.dumps(record)  # stored as JSON
    assert record["versions"]["numpy"] == np.__version__ and record["versions"]["numba"] == numba.__version__
    assert set(record["versions"]) == set(m.NUMERICAL_PACKAGES)
    assert record["environment"] == {"OPENBLAS_CORETYPE": "Haswell"}
    assert any(lib["used_by"] == "numpy" for lib in record["blas"]), record["blas"]
    rows = dict(m.machine_rows(record))
    assert rows["CPU"] == f"{record['cpu_model']} (from {record['cpu_model_source']})"
    assert rows["OPENBLAS_CORETYPE"] == "Haswell" and rows["numpy"] == np.__version__
    line = m.machine_summary(record)
    assert line.startswith(record["cpu_model"]) and f"numpy {np.__version__}" in line and "BLAS of numpy" in line


def test_an_empty_record_has_no_rows() -> None:
    """A file written before walkctl recorded the machine."""
    assert m.machine_rows({}) == [] and m.machine_summary({}) == "unknown"


def test_blas_text_names_what_threadpoolctl_reports() -> None:
    lib = {"used_by": "numpy", "library": "libopenblas.so", "internal_api": "openblas", "version": "0.3.27",
           "architecture": "Zen", "threading_layer": "pthreads", "num_threads": 2}
    assert m.blas_text(lib) == "openblas 0.3.27, core Zen, pthreads, 2 threads (libopenblas.so)"
    assert m.blas_text({"internal_api": "mkl", "version": "2024.0", "num_threads": 1}) == "mkl 2024.0, 1 thread"
