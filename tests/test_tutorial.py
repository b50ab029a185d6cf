"""``examples/tutorial.ipynb`` runs from top to bottom (nbclient, the test extra), so it cannot rot."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_the_tutorial_notebook_runs() -> None:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(ROOT / "examples" / "tutorial.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(ROOT / "examples")}}).execute()
    outputs = {i: c.get("outputs", []) for i, c in enumerate(nb.cells) if c.cell_type == "code"}
    assert all(o.get("output_type") != "error" for outs in outputs.values() for o in outs)
    html = [o["data"]["text/html"] for outs in outputs.values() for o in outs
            if o.get("output_type") == "execute_result" and "text/html" in o.get("data", {})]
    # the walk, the Poincaré result, the robot and the new robot's walk show themselves
    assert any("<b>Walk acrobot_multi_step</b>" in h for h in html)
    assert any("<b>Poincare compass_gait_passive</b>" in h for h in html)
    assert any("<caption>segments</caption>" in h and "25 kg" in h for h in html)  # 5 + 5 + 15 kg
    assert any("<b>Walk heavy_hip</b>: completed" in h for h in html)
