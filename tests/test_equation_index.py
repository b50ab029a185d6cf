"""docs/equations.md is generated from the code's citations, and every cited number is one of the thesis's."""

from __future__ import annotations

import runpy

from .conftest import ROOT

TOOL = runpy.run_path(str(ROOT / "tools" / "equation_index.py"))


def test_every_cited_equation_number_exists_in_the_thesis():
    known = set(TOOL["thesis_equations"]())
    assert len(known) == 216  # chapters 2-7: 42 + 48 + 32 + 58 + 26 + 10
    unknown = sorted(set(TOOL["citations"]()) - known)
    assert not unknown, f"cited but not equations of the thesis: {unknown}"


def test_ranges_are_expanded():
    import re

    m = re.search(TOOL["CITATION"], "see (4.27)-(4.28) and (5.55)-(5.57)")
    assert TOOL["_expand"](m) == ["4.27", "4.28"]
    assert TOOL["_expand"](re.search(TOOL["CITATION"], "(6.9-6.18)")) == [f"6.{i}" for i in range(9, 19)]


def test_the_committed_index_is_current():
    assert (ROOT / "docs" / "equations.md").read_text(encoding="utf-8") == TOOL["render"](), (
        "docs/equations.md is not current: run python tools/equation_index.py")
