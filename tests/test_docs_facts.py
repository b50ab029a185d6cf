"""What the docs say about the API is what the code has (issue 27): the reference's methods, the errors, the
capabilities ``requires=`` accepts, and the gains procedure's defaults."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from walkctl import exceptions, registry
from walkctl.controllers.analytical import AnalyticalConfig

ROOT = Path(__file__).resolve().parents[1]


def _text(*names: str) -> str:
    return "\n".join((ROOT / n).read_text(encoding="utf-8") for n in names)


def test_the_reference_methods_the_docs_name_exist(reference) -> None:
    docs = _text("README.md", "docs/api.md", "docs/plugins.md")
    for name in re.findall(r"`(q|qd|xi|w|tau|tau_ref|mu)`", docs):
        assert callable(getattr(reference, name)), name
    t = np.linspace(0.0, reference.period, 5)
    np.testing.assert_array_equal(reference.tau_ref(t), reference.tau(t))


def test_every_error_of_the_api_is_documented() -> None:
    api = _text("docs/api.md")
    for name in ("ConfigError", "TuningError", "DesignError", "ResultFileError", "EngineError"):
        assert hasattr(exceptions, name) and f"`{name}`" in api, name
    assert issubclass(exceptions.EngineError, exceptions.ConfigError)  # exit 2, as the docs say


def test_every_capability_is_documented() -> None:
    plugins = _text("docs/plugins.md")
    for name, meaning in registry.CAPABILITIES.items():
        assert f"| `{name}` |" in plugins and meaning in plugins, name


def test_the_gains_page_states_the_designs_defaults() -> None:
    page = _text("docs/choosing-gains.md")
    defaults = AnalyticalConfig()
    assert tuple(defaults.normalized_poles) == (-1.0, -2.0, -3.0) and "-1, -2,\n-3" in page
    assert f"(default {defaults.k1_margin:g}" in page
    assert "docs/choosing-gains.md" in _text("README.md")
