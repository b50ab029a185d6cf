"""What the commands show while they work and when they are done: rich progress bars and tables.

Progress goes to standard error and disappears when the work is done (``transient``), so standard output keeps
only the results and stays the same in a pipe, a log or a test; without a terminal the bars draw nothing.
Tables go to standard output, as wide as the terminal (160 columns in a pipe, so that lines do not wrap).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    SpinnerColumn,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
)
from rich.table import Table

#: width of tables written to a pipe or a file [characters]
PIPE_WIDTH = 160


class Tracker:
    """What a progress bar is told: :meth:`advance` by some units, or :meth:`set` the count."""

    def __init__(self, bar: Progress, task: TaskID):
        self._bar, self._task = bar, task

    def advance(self, n: int = 1, description: str | None = None) -> None:
        self._bar.update(self._task, advance=n)
        if description is not None:
            self._bar.update(self._task, description=description)

    def set(self, completed: int, description: str | None = None) -> None:
        self._bar.update(self._task, completed=completed)
        if description is not None:
            self._bar.update(self._task, description=description)


def _stdout() -> Console:
    console = Console(highlight=False, soft_wrap=False)
    if not console.is_terminal:
        console = Console(highlight=False, soft_wrap=False, width=PIPE_WIDTH, no_color=True)
    return console


def print_table(headers: Sequence[str], rows: Sequence[Sequence[object]], *, title: str | None = None,
                numeric: Sequence[int] = ()) -> None:
    """A table on standard output; the columns ``numeric`` are right-aligned."""
    table = Table(title=title, title_justify="left", header_style="bold", show_lines=False)
    for j, head in enumerate(headers):
        table.add_column(head, justify="right" if j in numeric else "left", overflow="fold")
    for row in rows:
        table.add_row(*(str(cell) for cell in row))
    _stdout().print(table)


@contextmanager
def progress(label: str, total: int | None = None, unit: str = "") -> Iterator[Tracker]:
    """A progress bar on standard error (a spinner and a count when ``total`` is unknown); yields its
    :class:`Tracker`."""
    console = Console(stderr=True)
    columns = [SpinnerColumn(), TextColumn(label)]
    columns += [BarColumn(), MofNCompleteColumn()] if total is not None else [TextColumn("{task.completed}")]
    columns += [TextColumn(unit), TimeElapsedColumn(), TextColumn("{task.description}")]
    with Progress(*columns, console=console, transient=True, disable=not console.is_terminal) as bar:
        yield Tracker(bar, bar.add_task("", total=total))


@contextmanager
def status(text: str) -> Iterator[None]:
    """A spinner with ``text`` on standard error while the block runs (figures, tuning)."""
    console = Console(stderr=True)
    if not console.is_terminal:
        yield
        return
    with console.status(text):
        yield
