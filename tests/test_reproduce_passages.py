"""``walkctl reproduce``: every claim quotes its passage, project claims are extensions in a table of their own,
quotations are escaped, orderings tie within the bisection's step, and the progress is on standard error."""

from __future__ import annotations

import html
import math
import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from walkctl.cli.main import app
from walkctl.exceptions import ConfigError
from walkctl.report.reproduction import html_page, markdown, read_verdicts
from walkctl.studies.reproduce import NO_PASSAGE, ClaimResult, load_manifest
from walkctl.studies.reproduce_order import box_needs_most, ordering

from .conftest import ROOT

MANIFEST = ROOT / "experiments" / "thesis"


def _manifest(tmp_path: Path, **changes: object) -> Path:
    """A one-claim manifest: ch2_energy with ``changes``."""
    d = tmp_path / "thesis"
    d.mkdir()
    data = yaml.safe_load((MANIFEST / "ch2_energy.yaml").read_text())
    data["experiment"] = str(ROOT / "experiments" / "acrobot_multi_step.yaml")
    data.update(changes)
    data = {k: v for k, v in data.items() if v is not None}
    (d / "ch2_energy.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return d


def test_every_claim_quotes_a_passage_with_its_page_or_is_an_extension():
    m = load_manifest(MANIFEST)
    for i, c in m.claims.items():
        if c.verdict == "extension":
            assert c.passage == NO_PASSAGE, i
        else:
            assert c.passage != NO_PASSAGE and len(c.passage) > 40, i
            assert re.fullmatch(r"\d+(-\d+)?", c.page), (i, c.page)
    # section 7.2 analyses the multi-step reference only: its pseudo-passive spectra are walkctl's own
    assert all(c.verdict == "extension" for i, c in m.claims.items() if i.startswith("ch7_spectrum_pseudo_passive"))


@pytest.mark.parametrize("changes, field", [({"passage": NO_PASSAGE}, "passage"),
                                            ({"verdict": "extension"}, "passage"),
                                            ({"page": ""}, "page")])
def test_a_claim_without_its_passage_or_page_is_refused(tmp_path, changes, field):
    with pytest.raises(ConfigError, match=rf"ch2_energy\.yaml: field '{field}'"):
        load_manifest(_manifest(tmp_path, **changes))


def _result(claim_id: str, passage: str, verdict: str = "reproduced") -> ClaimResult:
    m = load_manifest(MANIFEST)
    claim = m.claims["ch2_energy"].model_copy(update={"passage": passage, "verdict": verdict,
                                                      "page": "" if verdict == "extension" else "11"})
    return ClaimResult(claim_id, claim, 1e-12, "relative_drift = 1e-12", True, verdict, "walkctl x", 0.1)


def test_a_quotation_with_markup_is_escaped_in_markdown_and_html():
    nasty = "a | b <script>alert(1)</script> `code` *x*"
    results = [_result("quoted", nasty), _result("own", NO_PASSAGE, "extension")]
    md = markdown(results, quick=True)
    row = next(line for line in md.splitlines() if line.startswith("| quoted |"))
    assert len(re.split(r"(?<!\\)\|", row)) == 8  # six cells: the quotation's | did not add a column
    assert "<script>" not in md and "\\<script\\>" in md and "\\`code\\`" in md
    page = html_page(results, quick=True, root=ROOT, seconds=0.0).render()
    assert "<script>" not in page and html.escape("<script>alert(1)</script>") in page
    assert html.escape("`code`") in page


def test_extensions_are_a_table_of_their_own_and_read_back():
    results = [_result("quoted", "The thesis says so, in these words."), _result("own", NO_PASSAGE, "extension")]
    md = markdown(results, quick=True)
    thesis, own = md.split("## Extensions")
    assert "| quoted |" in thesis and "| own |" not in thesis and "| own |" in own
    assert "p. 11: \u201cThe thesis says so, in these words.\u201d" in thesis
    assert "## Changes against" not in md
    md = markdown(results, quick=True, before={"quoted": "differs", "gone": "reproduced"}, against="old.md")
    changes = md.split("## Changes against old.md")[1]
    assert "Before (old.md): 2 claims: 1 differs, 1 reproduced." in changes
    assert "quoted: differs -> reproduced" in changes and "own: new claim -> extension" in changes
    assert "gone: reproduced -> no longer a claim" in changes
    md = markdown(results, quick=True, before={"quoted": "reproduced", "skipped": "differs"}, against="old.md",
                  manifest=["quoted", "own", "skipped"])
    assert "not run here (--quick or --only), so not compared: skipped" in md and "no longer a claim" not in md


def test_orderings_tie_within_the_bisection_step():
    ranked = [("prism6", 8.08), ("hull", 8.08), ("analytical", 10.22), ("box", 10.66), ("extended", 10.71),
              ("tilde", 38.0)]
    assert ordering(ranked) == "prism6 = hull < analytical < box = extended < tilde"
    assert box_needs_most({"lmi_box": 10.66, "extended_analytical": 10.71, "analytical": 10.22}) == \
        "tied with extended_analytical"
    assert box_needs_most({"lmi_box": 25.0, "analytical": 10.0, "tilde_analytical": 15.0}) == "yes"
    assert box_needs_most({"lmi_box": 10.66, "tilde_analytical": 38.0}) == "no: tilde_analytical need more"
    assert box_needs_most({"lmi_box": 10.0, "tilde_analytical": math.nan}).startswith("no: tilde")


@pytest.mark.slow
def test_reproduce_writes_progress_to_stderr_only(tmp_path):
    res = CliRunner().invoke(app, ["reproduce", "--manifest", str(_manifest(tmp_path)), "-o", str(tmp_path / "out"),
                                   "--workers", "1"])
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert lines and all(line.startswith("wrote ") or re.match(r"1 claims in \d+ s: 1 reproduced$", line)
                         for line in lines), lines
    assert "reproduce" in res.stderr and "ch2_energy: reproduced" in res.stderr
    assert read_verdicts(tmp_path / "out" / "reproduction.md") == {"ch2_energy": "reproduced"}


@pytest.mark.slow
def test_the_page_fits_1280_px_and_no_column_is_wider_than_30_percent(tmp_path):
    """Issue 27: every claim of the manifest, with long quotations, numbers and commands, laid out in Chromium."""
    from .test_run_page import _browser

    m = load_manifest(MANIFEST)
    long = "walks infeasibly (torque), 20 steps run, peak |tau| 1.42e+03 N m; " * 6 + "x" * 300  # one long word too
    results = [ClaimResult(i, c, 1.0, long, True, c.verdict, "walkctl simulate " + "a" * 200, 1.0)
               for i, c in m.claims.items()]
    path = html_page(results, quick=False, root=ROOT, seconds=1.0).write(tmp_path / "reproduction.html")
    driver = _browser()
    try:
        driver.set_window_size(1280, 1600)
        driver.get(path.as_uri())
        width = driver.execute_script("return window.innerWidth;")
        assert width <= 1280
        assert driver.execute_script("return document.documentElement.scrollWidth;") <= 1280
        shares = driver.execute_script(
            "return [...document.querySelectorAll('table')].flatMap(t => { const w = t.getBoundingClientRect().width;"
            " const r = t.rows[0]; return r ? [...r.cells].map(c => c.getBoundingClientRect().width / w) : []; });")
        claims = driver.execute_script("return document.querySelectorAll('table.fixed').length;")
        assert driver.execute_script("return document.querySelectorAll('table')[2].rows[0].cells.length;") == 4
    finally:
        driver.quit()
    assert claims == 3  # the thesis's claims, the extensions and the corrections
    # the two-column provenance tables aside (a label and its value), no column takes more than 30 %
    fixed = shares[:7 * 2 + 4]
    assert len(fixed) == 18 and max(fixed) <= 0.30, fixed


@pytest.mark.slow
def test_claims_of_one_measurement_measure_it_once(tmp_path, monkeypatch):
    from walkctl.studies import reproduce_checks
    from walkctl.studies.reproduce import run_manifest

    calls = []
    monkeypatch.setitem(reproduce_checks.CHECKS, "counted", lambda loaded: calls.append(1) or {"a": 1.0, "b": 2.0})
    d = _manifest(tmp_path, identity="counted", quantity="a", judge={"equals": 1.0})
    data = yaml.safe_load((d / "ch2_energy.yaml").read_text())
    data.update(quantity="b", judge={"equals": 2.0})
    (d / "second.yaml").write_text(yaml.safe_dump(data))
    results = run_manifest(load_manifest(d), tmp_path / "out", workers=1)
    assert [r.verdict for r in results] == ["reproduced", "reproduced"] and len(calls) == 1
    run_manifest(load_manifest(d), tmp_path / "out", workers=1, only=["second"])
    assert len(calls) == 2  # forgotten after its batch


def test_the_first_failure_is_the_earlier_of_the_violation_and_the_fall():
    from types import SimpleNamespace as NS

    import numpy as np

    from walkctl.studies.reproduce_walk import _first_failure

    v = NS(condition="torque", step=0, time=0.1, t_step=0.1)
    fell = NS(success=False, steps_completed=1, t=np.array([0.0, 1.2]), t_step=np.array([0.0, 0.5]), status="singular")
    walked = NS(success=True, steps_completed=5, t=np.array([0.0, 3.0]), t_step=np.array([0.0, 0.7]), status="completed")
    assert _first_failure(fell, NS(checked=True, first=v)) == ("torque in step 1 at 0.100 s into it", 1.0)
    late = NS(condition="friction", step=3, time=2.0, t_step=0.3)
    assert _first_failure(fell, NS(checked=True, first=late)) == ("fall (singular) in step 2 at 0.500 s into it", 2.0)
    assert _first_failure(walked, NS(checked=True, first=None)) == ("none", math.inf)
    assert _first_failure(walked, NS(checked=False, first=v)) == ("none", math.inf)


def test_the_long_walk_converges_from_the_step_it_stays_below_1_percent():
    from walkctl.studies.reproduce import long_walk_convergence

    c = long_walk_convergence([1.0, 0.5, 0.005, 0.02, 0.004, 0.001])
    assert c["steps_to_1_percent"] == 4 and c["long_walk_steps"] == 5 and c["distance_end"] == 0.001
    assert long_walk_convergence([1.0, 0.9, 0.8])["steps_to_1_percent"] == math.inf
    assert long_walk_convergence([math.nan, 0.1])["steps_to_1_percent"] == math.inf
