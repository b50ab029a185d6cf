"""The reproduction report of ``walkctl reproduce``: one Markdown table and one self-contained HTML page.

The table has a row per claim: thesis claim | equation/figure | our command | our number | verdict. The page
adds, per claim, the figure the manifest names (drawn from the claim's result file), then the corrections of
``docs/thesis-corrections.md`` with their tests, and the provenance (version, git revision, packages, and the
machine as every result file records it: CPU model, numerical packages, BLAS; the Markdown names it in one line).
The Markdown's verdict column is what ``--against`` compares a later run with (:func:`read_verdicts`).
"""

from __future__ import annotations

import datetime as _dt
import re
from pathlib import Path
from typing import Sequence

from ..io.hdf5 import git_revision, package_versions
from ..numerics.atomic import write_text_atomic
from ..numerics.machine import NUMERICAL_PACKAGES, machine, machine_rows, machine_summary
from ..studies.reproduce import CHANGED, ClaimResult
from .page import Page, figure_png

_ROW_CLASS = {"reproduced": "reproduced", "reproduced with a correction": "correction", "differs": "differs",
              "not comparable": "notcomparable", "extension": "extension", CHANGED: "changed"}
#: the verdicts as read back, longest first (a verdict cell starts with one of them)
_READ = ("reproduced with a correction", "reproduced", "differs", "not comparable", "extension", CHANGED)


#: what a table cell escapes: the manifest's text is data, never markup (no HTML, link, emphasis or code span of
#: its own, no extra column); CommonMark's backslash escapes keep it readable as it is
_MARKUP = re.compile(r"([\\`|<>\[\]*_&~!#])")


def _cell(text: str) -> str:
    """Text as one Markdown table cell: on one line, every markup character escaped."""
    return _MARKUP.sub(r"\\\1", " ".join(str(text).split()))


#: a backslash escape of :data:`_MARKUP`, undone when a table is read back
_MARKUP_ESCAPE = re.compile(r"\\([\\`|<>\[\]*_&~!#])")


def _code(text: str) -> str:
    """Text as a code span in a table cell: delimited by more backticks than it holds in a row (inside a code
    span a backslash is literal), with only the column separator escaped (GFM's tables need it there too)."""
    flat = " ".join(str(text).split()).replace("|", "\\|")
    ticks = "`" * (max((len(run) for run in re.findall(r"`+", flat)), default=0) + 1)
    pad = " " if flat.startswith("`") or flat.endswith("`") else ""
    return f"{ticks}{pad}{flat}{pad}{ticks}"


def _verdict_text(r: ClaimResult) -> str:
    if r.verdict == CHANGED:
        return f"{CHANGED} (expected: {r.claim.verdict})"
    why = f": {r.claim.why}" if r.claim.why and r.verdict in ("differs", "not comparable", "extension") else ""
    fix = f" ({r.claim.correction})" if r.claim.correction else ""
    return f"{r.verdict}{fix}{why}"


def passage(r: ClaimResult) -> str:
    """Where the claim is and what it quotes: 'Fig. 4.8, p. 45: "sentence"' (a project claim says so)."""
    c = r.claim
    if c.verdict == "extension" or not c.page:
        return f"{c.where}: {c.passage}"
    return f"{c.where}, p. {c.page}: \u201c{' '.join(c.passage.split())}\u201d"


def _is_extension(r: ClaimResult) -> bool:
    return r.claim.verdict == "extension"


def counts(results: Sequence[ClaimResult]) -> dict[str, int]:
    """{verdict: number of claims}, sorted by verdict."""
    out: dict[str, int] = {}
    for r in results:
        out[r.verdict] = out.get(r.verdict, 0) + 1
    return dict(sorted(out.items()))


def _md_table(results: Sequence[ClaimResult]) -> list[str]:
    lines = ["| id | thesis claim | thesis passage (where, page, sentence) | our command | our number | verdict |",
             "| --- | --- | --- | --- | --- | --- |"]
    for r in sorted(results, key=lambda r: (r.claim.chapter, r.id)):
        number = r.text if not r.error else f"error: {r.error}"
        lines.append(f"| {_cell(r.id)} | {_cell(r.claim.claim)} | {_cell(passage(r))} | {_code(r.command)} | "
                     f"{_cell(number)} | {_cell(_verdict_text(r))} |")
    return lines


def changes(results: Sequence[ClaimResult], before: dict[str, str], against: str,
            manifest: Sequence[str] | None = None) -> list[str]:
    """The counts per verdict in ``before`` (a committed table's) and in this run, and every claim whose verdict
    is not the one ``before`` gives it (new claims included), with this run's reason; a claim of ``before``
    that this run did not run is named as not run (still in ``manifest``, the manifest's ids) or as gone."""
    after = counts(results)
    was: dict[str, int] = {}
    for v in before.values():
        was[v] = was.get(v, 0) + 1
    lines = ["", f"## Changes against {against}", "",
             f"Before ({against}): {len(before)} claims: " + ", ".join(f"{n} {v}" for v, n in sorted(was.items()))
             + f". After (this run): {len(results)} claims: " + ", ".join(f"{n} {v}" for v, n in after.items())
             + ".", ""]
    moved = [r for r in sorted(results, key=lambda r: (r.claim.chapter, r.id)) if before.get(r.id) != r.verdict]
    for r in moved:
        lines.append(f"- {_cell(r.id)}: {_cell(before.get(r.id, 'new claim'))} -> {_cell(_verdict_text(r))}")
    ran = {r.id for r in results}
    kept = set(manifest) if manifest is not None else ran
    gone = sorted(set(before) - kept)
    lines += [f"- {_cell(i)}: {_cell(before[i])} -> no longer a claim of the manifest" for i in gone]
    skipped = sorted((set(before) & kept) - ran)
    if skipped:
        lines.append(f"- not run here (--quick or --only), so not compared: {_cell(', '.join(skipped))}")
    if not moved and not gone:
        lines.append("No verdict changed.")
    return lines


def markdown(results: Sequence[ClaimResult], quick: bool, before: dict[str, str] | None = None,
             against: str = "", manifest: Sequence[str] | None = None) -> str:
    """The claims as Markdown: the thesis's claims, then walkctl's own (``extension``), chapter by chapter; with
    ``before`` (a committed table's verdicts, :func:`read_verdicts`) the changes against it."""
    from .. import __version__

    thesis = [r for r in results if not _is_extension(r)]
    own = [r for r in results if _is_extension(r)]
    lines = ["# Reproduction of the thesis, claim by claim", "",
             f"Generated by `walkctl reproduce{' --quick' if quick else ''}` (walkctl {__version__}, "
             f"{_dt.date.today().isoformat()}). Verdicts: reproduced; reproduced with a correction (of "
             f"`docs/thesis-corrections.md`); differs, and why; not comparable (the thesis gives no robot "
             f"parameters, so an absolute number in N m, m or s is not comparable; only orderings, stability, "
             f"convergence and ratios are judged); extension (a claim of walkctl's own, with no thesis passage, "
             f"in a table of its own). Each row quotes the passage it tests; pages are those printed on the "
             f"thesis's pages (its contents' numbering). The commands run on the repository's experiments; "
             f"`--quick` runs shorter walks, each under its experiment's `simulation.reference_end` only; the "
             f"full run walks each under `hold` and `continue`.", "",
             f"Machine: {machine_summary(machine())}.", "", "## The thesis's claims", "", *_md_table(thesis)]
    if own:
        lines += ["", "## Extensions: claims of walkctl's own (no passage of the thesis)", "", *_md_table(own)]
    lines += ["", "Summary: " + ", ".join(f"{n} {v}" for v, n in counts(results).items()) + "."]
    if before is not None:
        lines += changes(results, before, against, manifest)
    return "\n".join(lines) + "\n"


def read_verdicts(path: str | Path) -> dict[str, str]:
    """{claim id: verdict} of a Markdown table written by :func:`markdown` (the verdict's first words)."""
    verdicts = {}
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        cells = [_MARKUP_ESCAPE.sub(r"\1", c.strip()) for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        if len(cells) == 6 and cells[0] not in ("id", "---"):
            verdict = cells[5]
            for v in _READ:
                if verdict.startswith(v):
                    verdicts[cells[0]] = v
                    break
    return verdicts


def _corrections(root: Path) -> list[list[str]]:
    """The rows of the corrections table of ``docs/thesis-corrections.md`` (where, printed, used, test)."""
    doc = root / "docs" / "thesis-corrections.md"
    if not doc.is_file():
        return []
    rows = []
    for line in doc.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        if len(cells) == 4 and cells[0] not in ("where", "---"):
            rows.append(cells)
    return rows


def _claim_figure(r: ClaimResult) -> bytes | None:
    if not (r.claim.figure and r.result_file and Path(r.result_file).is_file()):
        return None
    from .walk import FIGURES, POINCARE_FIGURES, mu_figures, read_walk

    data = read_walk(r.result_file)
    draw = {**FIGURES, **POINCARE_FIGURES, **mu_figures(data)}.get(r.claim.figure)
    if draw is None:
        return None
    fig = draw(data)
    png = figure_png(fig)
    fig.clear()
    return png


def html_page(results: Sequence[ClaimResult], quick: bool, root: Path, seconds: float) -> Page:
    """The page: the claims table, each claim's figure, the corrections and the provenance."""
    from .. import __version__

    page = Page("walkctl: reproduction of the thesis, claim by claim")
    page.text(f"{len(results)} claims{' (--quick: shorter walks, the claims marked quick)' if quick else ''}, "
              f"run in {seconds:.0f} s: " + ", ".join(f"{n} {v}" for v, n in counts(results).items()) + ".")
    ordered = sorted(results, key=lambda r: (r.claim.chapter, r.id))
    for title, shown in (("The thesis's claims", [r for r in ordered if not _is_extension(r)]),
                        ("Extensions: claims of walkctl's own (no passage of the thesis)",
                         [r for r in ordered if _is_extension(r)])):
        if not shown:
            continue
        page.heading(title)
        page.table(["id", "thesis claim", "thesis passage", "thesis's numbers", "our command", "our number",
                    "verdict"],
                   [[r.id, r.claim.claim, passage(r), r.claim.thesis, r.command,
                     r.text if not r.error else f"error: {r.error}", _verdict_text(r)] for r in shown],
                   row_classes=[_ROW_CLASS[r.verdict] for r in shown],
                   cell_classes=["", "", "", "", "", "", "verdict"], code_columns=(4,),
                   widths=(10, 12, 18, 12, 14, 20, 14))
    figures = [(r, _claim_figure(r)) for r in ordered]
    if any(png for _, png in figures):
        page.heading("Figures")
        for r, png in figures:
            if png:
                page.figure(png, f"{r.id} ({r.claim.where}): {r.text}")
    rows = _corrections(root)
    if rows:
        page.heading("Corrections to the thesis (docs/thesis-corrections.md), each with its test")
        page.table(["where", "printed", "used here", "test"], rows, widths=(16, 28, 28, 28))
    page.heading("Provenance")
    versions = package_versions()
    page.table(["", ""], [["walkctl", __version__], ["git revision", git_revision()],
                          ["created", _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")],
                          ["mode", "quick" if quick else "full"],
                          *[[k, v] for k, v in versions.items() if k != "walkctl" and k not in NUMERICAL_PACKAGES]])
    # the facts every result file records (its root attribute machine), of the process that wrote the report
    page.table((), machine_rows(machine()), cell_classes=("label", ""), caption="machine")
    return page


def write_reproduction(results: Sequence[ClaimResult], out_dir: str | Path, *, quick: bool, root: Path,
                       seconds: float, before: dict[str, str] | None = None, against: str = "",
                       manifest: Sequence[str] | None = None) -> list[Path]:
    """Write ``reproduction.md`` (with ``before``, a committed table's verdicts, the changes against
    ``against``) and ``reproduction.html`` into ``out_dir``."""
    out_dir = Path(out_dir)
    md = out_dir / "reproduction.md"
    write_text_atomic(md, markdown(results, quick, before, against, manifest))
    page = html_page(results, quick, root, seconds).write(out_dir / "reproduction.html")
    return [md, page]
