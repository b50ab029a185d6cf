"""``walkctl reproduce``: run the thesis manifest and write its report (:mod:`walkctl.studies.reproduce`)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import typer

#: the manifest shipped with the repository
DEFAULT_MANIFEST = Path("experiments") / "thesis"


def register(app: typer.Typer) -> None:
    from . import exit_codes
    from .common import handled

    @app.command()
    @handled
    def reproduce(
        manifest: Path = typer.Option(DEFAULT_MANIFEST, "--manifest", help="Directory of claims (one YAML each)."),
        quick: bool = typer.Option(False, "--quick", help="Shorter walks; only the claims marked quick."),
        output: Path = typer.Option(Path("results") / "reproduction", "--output", "-o",
                                    help="Directory for reproduction.md, reproduction.html and the runs' files."),
        workers: int = typer.Option(2, "--workers", min=1, help="Claims run at once (processes)."),
        only: Optional[list[str]] = typer.Option(None, "--only", help="Only this claim (repeatable)."),
        against: Optional[Path] = typer.Option(None, "--against", help="A committed reproduction.md: exit 7 "
                                               "if a verdict of this run differs from it."),
    ) -> None:
        """Run every claim of the thesis manifest, judge it, and write a Markdown table and an HTML page
        (exit 7 if a verdict is not the manifest's, or not the --against file's)."""
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        from ..exceptions import ConfigError
        from ..io.outputs import check_output, check_output_folder
        from ..report.reproduction import read_verdicts, write_reproduction
        from ..studies.reproduce import CHANGED, load_manifest, run_manifest

        # -o names the folder of reproduction.md, reproduction.html and the runs' files, checked before any claim
        check_output_folder(output, what="output folder of reproduce", hint="-o takes a folder (default "
                            "results/reproduction), not a file.")
        for name in ("reproduction.md", "reproduction.html"):
            check_output(output / name, inputs=(against,), what="report")
        m = load_manifest(manifest)
        committed = None
        if against is not None:
            if not against.is_file():
                raise ConfigError(f"--against {against}: no such file (a reproduction.md written by walkctl "
                                  f"reproduce).")
            committed = read_verdicts(against)
        t0 = time.perf_counter()
        # the progress bar on standard error only: standard output carries the written files and the summary
        with Progress(TextColumn("reproduce"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                      TextColumn("{task.description}"), console=Console(stderr=True)) as bar:
            n = sum(1 for i, c in m.claims.items() if (not only or i in only) and (c.quick or not quick))
            task = bar.add_task("", total=n)
            results = run_manifest(m, output, quick=quick, workers=workers, only=only or (),
                                   progress=lambda r: bar.update(task, advance=1, description=f"{r.id}: {r.verdict}"))
        seconds = time.perf_counter() - t0
        for path in write_reproduction(results, output, quick=quick, root=manifest.resolve().parents[1],
                                       seconds=seconds, before=committed, against=str(against or ""),
                                       manifest=list(m.claims)):
            typer.echo(f"wrote {path}")
        counts: dict[str, int] = {}
        for r in results:
            counts[r.verdict] = counts.get(r.verdict, 0) + 1
        summary = ", ".join(f"{n} {verdict}" for verdict, n in sorted(counts.items()))
        typer.echo(f"{len(results)} claims in {seconds:.0f} s: {summary}")
        changed = [r for r in results if r.verdict == CHANGED]
        for r in changed:
            typer.echo(f"CHANGED {r.id} ({r.claim.where}): expected {r.claim.verdict}; got {r.text}", err=True)
        mismatched = []
        if committed is not None:
            mismatched = [r for r in results if r.id in committed and committed[r.id] != r.verdict]
            missing = sorted(set(r.id for r in results) - set(committed))
            for r in mismatched:
                typer.echo(f"{r.id}: {against} says {committed[r.id]!r}, this run {r.verdict!r}", err=True)
            for i in missing:
                typer.echo(f"{i}: not in {against}", err=True)
            mismatched += [r for r in results if r.id in missing]
        if changed or mismatched:
            raise typer.Exit(exit_codes.REPRODUCTION_CHANGED)
