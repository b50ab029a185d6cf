"""``walkctl check-plugin`` (walkctl.experiment.check): every registered controller passes it, and it fails a
kernel that disagrees with its oracle, declares no layout, or documents other arguments than it takes."""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np
import pytest

import walkctl
from walkctl import registry
from walkctl.controllers.analytical import AnalyticalConfig, AnalyticalController
from walkctl.experiment import BuildCache
from walkctl.experiment.check import RELATIVE_TOLERANCE, SHIPPED_GAITS, check_plugin

from .conftest import run_cli

CACHE = BuildCache(max_entries=64)
CONTROLLERS = sorted(s.name for s in registry.list_plugins("controller") if s.entry_point and
                     str(s.entry_point).startswith("walkctl."))
ACROBOT = {"acrobot": ("pseudo_passive",)}


@pytest.mark.slow
@pytest.mark.parametrize("name", CONTROLLERS)
def test_every_built_in_controller_passes_on_every_shipped_gait(name):
    report = check_plugin(name, cache=CACHE)
    assert report.passed, report.summary()
    compared = [c for c in report.checks if c.name.endswith("kernel vs oracle")]
    assert compared, report.summary()  # every built-in controller has a kernel, compared on some gait
    for c in compared:
        assert c.detail.startswith("1000/1000 states"), c.detail


class _BrokenOracleConfig(AnalyticalConfig):
    kind: Literal["broken_oracle"] = "broken_oracle"


class _BrokenLayoutConfig(AnalyticalConfig):
    kind: Literal["broken_layout"] = "broken_layout"


def _register_broken(cls):
    """``cls`` registered as broken_oracle or broken_layout (distinct names: the BuildCache keys by section)."""
    spec = registry.spec("controller", "analytical")
    config = _BrokenOracleConfig if cls is _Perturbed else _BrokenLayoutConfig
    name = config.model_fields["kind"].default
    registry.register("controller", name, cls.from_config, config=config, singular_guard=True,
                      wrapper=spec.wrapper, requires=spec.requires)
    return name


class _Perturbed(AnalyticalController):
    """The analytical law with an oracle off by 1e-8 relative: the checker must see it."""

    def oracle_torque(self, t, q, qd):
        return super().oracle_torque(t, q, qd) * (1 + 1e-8)


class _Undeclared(AnalyticalController):
    def kernel(self):
        return dataclasses.replace(super().kernel(), layout=None)


@pytest.fixture
def scratch_registry(monkeypatch):
    monkeypatch.setattr(registry, "_specs", dict(registry._specs))


@pytest.mark.parametrize("cls,check,words", [
    (_Perturbed, "kernel vs oracle", "0/40 states within 1e-10"),
    (_Undeclared, "kernel data", "declares no layout"),
])
def test_the_checker_fails_what_breaks_a_contract(scratch_registry, cls, check, words):
    name = _register_broken(cls)
    report = check_plugin(name, states=40, gaits=ACROBOT, cache=CACHE)
    failed = [c for c in report.checks if not c.passed]
    assert [c.name for c in failed] == [f"acrobot/pseudo_passive {check}"], report.summary()
    assert words in failed[0].detail, failed[0].detail


def test_the_checker_compares_to_the_stated_tolerance():
    assert RELATIVE_TOLERANCE == 1e-10  # the 1e-10 relative; a plugin may declare its own, printed
    report = check_plugin("analytical", states=50, gaits=ACROBOT, cache=CACHE)
    line = next(c for c in report.checks if c.name.endswith("kernel vs oracle"))
    assert "50/50 states within 1e-10" in line.detail, line.detail


def test_the_command_prints_the_report_and_names_an_unknown_plugin():
    code, out = run_cli("check-plugin", "saturation/clip", "--states", "50")
    assert code == 0 and "saturation/clip: passes" in out, out
    code, out = run_cli("check-plugin", "analytcal")
    assert code == 2 and "Did you mean 'analytical'" in out, out


@pytest.mark.slow
def test_the_command_exits_9_when_a_check_fails(scratch_registry):
    name = _register_broken(_Perturbed)
    code, out = run_cli("check-plugin", name, "--states", "5")
    assert code == 9 and "FAIL acrobot/pseudo_passive kernel vs oracle" in out, out


def test_the_api_name_is_the_checker():
    assert walkctl.check_plugin is check_plugin
    assert np.isfinite(RELATIVE_TOLERANCE)


@pytest.mark.parametrize("name", sorted(s.name for s in registry.list_plugins("saturation")))
def test_every_saturation_runs_its_oracle_on_every_robot(name):
    report = check_plugin(f"saturation/{name}", states=300)
    assert report.passed, report.summary()
    assert sum(c.detail.startswith("300/300 requests") for c in report.checks) == len(SHIPPED_GAITS), report.summary()


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(s.name for s in registry.list_plugins("observer")))
def test_every_built_in_observer_passes_on_every_shipped_gait(name):
    report = check_plugin(f"observer/{name}", states=300, cache=CACHE)
    assert report.passed, report.summary()
    compared = [c for c in report.checks if " vs oracle" in c.name]
    assert compared and all(c.detail.startswith("300/300 states") for c in compared), report.summary()
