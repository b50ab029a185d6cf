"""A notebook's view of the API's results (``_repr_html_``): the verdict, the key numbers and a small figure."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import pytest

import walkctl

ROOT = Path(__file__).resolve().parents[1]
MULTI = ROOT / "experiments" / "acrobot_multi_step.yaml"


def _image(html: str) -> bytes:
    m = re.search(r'src="data:image/png;base64,([^"]+)"', html)
    assert m, html[:300]
    return base64.b64decode(m.group(1))


@pytest.mark.slow
def test_walk_reference_and_sweep_in_a_notebook() -> None:
    walk = walkctl.simulate(MULTI, steps=2)
    html = walk._repr_html_()
    assert "<b>Walk acrobot_multi_step</b>: completed" in html and "too short to judge convergence (2 steps)" in html
    assert "feasib" in html and _image(html).startswith(b"\x89PNG")
    ref = walkctl.tune(MULTI)
    html = ref._repr_html_()
    assert "step length" in html and "0.25 m" in html and _image(html).startswith(b"\x89PNG")
    sweep = walkctl.sweep(MULTI, {"controller.theta": [8, 12]}, overrides=["simulation.steps=2"], workers=1)
    html = sweep._repr_html_()
    assert "<b>Sweep" in html and "runs" in html and "axis controller.theta" in html
