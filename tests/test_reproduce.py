"""``walkctl reproduce``: the manifest, judging, the report's two files, and the exit codes."""

from __future__ import annotations

import html
import re
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from walkctl.cli import exit_codes
from walkctl.cli.main import app
from walkctl.exceptions import ConfigError
from walkctl.report.reproduction import read_verdicts, write_reproduction
from walkctl.studies.reproduce import CHANGED, VERDICTS, load_manifest, run_manifest

from .conftest import ROOT

MANIFEST = ROOT / "experiments" / "thesis"
#: cheap claims of every kind but the saturation study
CHEAP = ["ch2_energy", "ch3_involutivity", "ch4_pseudo_passive_tuning", "ch5_tilde_analytical_saturated",
         "ch7_spectrum_multi_step_analytical"]


def test_the_manifest_covers_chapters_2_to_7_and_every_entry_is_valid():
    m = load_manifest(MANIFEST)
    assert {c.chapter for c in m.claims.values()} == {2, 3, 4, 5, 6, 7}
    assert all(c.verdict in VERDICTS for c in m.claims.values())
    assert all(c.why for c in m.claims.values() if c.verdict in ("differs", "not comparable"))
    corrections = (ROOT / "docs" / "thesis-corrections.md").read_text()
    for c in m.claims.values():  # every correction a claim needs is one of the document's
        if c.correction:
            assert c.correction.split(":")[0] in corrections, c.correction


def test_the_committed_report_has_a_verdict_for_every_claim():
    verdicts = read_verdicts(ROOT / "docs" / "reproduction.md")
    assert set(verdicts) == set(load_manifest(MANIFEST).claims)
    assert CHANGED not in verdicts.values()


@pytest.mark.slow
def test_claims_run_judge_and_write_a_table_and_a_self_contained_page(tmp_path):
    m = load_manifest(MANIFEST)
    results = run_manifest(m, tmp_path, quick=True, workers=1, only=CHEAP)
    assert [r.id for r in results] == sorted(CHEAP, key=list(m.claims).index)
    for r in results:
        assert r.verdict == m.claims[r.id].verdict, (r.id, r.text, r.error)
    md, page = write_reproduction(results, tmp_path, quick=True, root=ROOT, seconds=1.0)
    assert read_verdicts(md) == {r.id: r.verdict for r in results}
    text = page.read_text()
    assert "<table>" in text and "Provenance" in text and "Corrections to the thesis" in text
    assert not re.search(r"(src|href)=\"(https?:)?//", text)  # nothing loaded from elsewhere


def test_a_claim_whose_number_changed_is_reported_and_exits_with_its_own_code(tmp_path):
    manifest = tmp_path / "thesis"
    manifest.mkdir()
    text = (MANIFEST / "ch2_energy.yaml").read_text().replace("../", str(ROOT / "experiments") + "/")
    (manifest / "ch2_energy.yaml").write_text(text.replace("below: 1.0e-09", "below: 1.0e-20"))
    res = CliRunner().invoke(app, ["reproduce", "--manifest", str(manifest), "-o", str(tmp_path / "out"),
                                   "--workers", "1"])
    assert res.exit_code == exit_codes.REPRODUCTION_CHANGED != exit_codes.FELL, res.output
    assert read_verdicts(tmp_path / "out" / "reproduction.md") == {"ch2_energy": CHANGED}


def test_against_a_committed_table_a_different_verdict_exits_7(tmp_path):
    manifest = tmp_path / "thesis"
    manifest.mkdir()
    text = (MANIFEST / "ch2_energy.yaml").read_text().replace("../", str(ROOT / "experiments") + "/")
    (manifest / "ch2_energy.yaml").write_text(text)
    committed = tmp_path / "committed.md"
    committed.write_text("| id | a | b | c | d | verdict |\n| --- | --- | --- | --- | --- | --- |\n"
                         "| ch2_energy | x | y | z | w | differs: no |\n")
    res = CliRunner().invoke(app, ["reproduce", "--manifest", str(manifest), "-o", str(tmp_path / "out"),
                                   "--workers", "1", "--against", str(committed)])
    assert res.exit_code == exit_codes.REPRODUCTION_CHANGED, res.output


def test_a_bad_manifest_entry_names_the_file_and_field(tmp_path):
    manifest = tmp_path / "thesis"
    manifest.mkdir()
    shutil.copy(MANIFEST / "ch2_energy.yaml", manifest / "bad.yaml")
    (manifest / "bad.yaml").write_text((manifest / "bad.yaml").read_text().replace("check: identity",
                                                                                   "check: dance"))
    with pytest.raises(ConfigError, match=r"bad\.yaml: field 'check'"):
        load_manifest(manifest)
    assert not Path(tmp_path / "nothing").exists()


def test_the_report_names_the_machine_as_result_files_do():
    """The Markdown's machine line and the page's machine table: the facts of a result file's ``machine``."""
    from walkctl.numerics.machine import cpu_model
    from walkctl.report.reproduction import html_page, markdown

    model, source = cpu_model()
    md = markdown([], quick=True)
    assert re.search(rf"^Machine: {re.escape(model)} \(LLVM: .+\); numpy .+BLAS of ", md, re.M), md
    text = html_page([], quick=True, root=ROOT, seconds=0.0).render()
    assert "<caption>machine</caption>" in text and html.escape(f"{model} (from {source})") in text
