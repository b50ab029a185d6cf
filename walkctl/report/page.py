"""Self-contained HTML pages: text, tables and figures in one file that opens offline.

A :class:`Page` collects blocks and writes one HTML file with its style inline and every figure embedded as
a base64 PNG, so the page can be mailed, archived or opened from a result directory without a server. Text is
escaped; nothing from a result file is interpreted as markup. Used by ``walkctl reproduce`` and by the
page of every run that ``walkctl report`` draws (:mod:`walkctl.report.run_page`).
"""

from __future__ import annotations

import base64
import html
import io
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from matplotlib.figure import Figure

from ..numerics.atomic import write_text_atomic

STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; max-width: 72rem; margin: 2rem auto;
       padding: 0 1rem; color: #1d1d1f; line-height: 1.45; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.25rem; margin-top: 2rem; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; width: 100%; font-size: 0.88rem; margin: 0.6rem 0 1.2rem; }
th, td { border: 1px solid #d0d0d0; padding: 0.3rem 0.45rem; vertical-align: top; text-align: left; }
th { background: #f3f3f5; }
tr.reproduced td.verdict { background: #e3f5e1; }
tr.correction td.verdict { background: #e6effa; }
tr.differs td.verdict { background: #fff4d6; }
tr.notcomparable td.verdict { background: #eeeeee; }
tr.changed td.verdict { background: #fbd9d9; font-weight: 600; }
code { font-size: 0.85em; background: #f5f5f7; padding: 0 0.2em; word-break: break-all; }
figure { margin: 1rem 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85rem; color: #555; }
p.small { font-size: 0.85rem; color: #444; }
pre { font-size: 0.8rem; background: #f7f7f9; padding: 0.6rem; overflow-x: auto; }
p.verdict { font-size: 1.05rem; padding: 0.5rem 0.7rem; border-left: 4px solid #888; background: #f6f6f8; }
p.verdict.walks { border-color: #2e8b57; } p.verdict.falls { border-color: #c0392b; }
div.grid > table { align-self: start; }
canvas { border: 1px solid #ddd; max-width: 100%; } .player button, .player select { font-size: 0.9rem; }
.player input[type=range] { width: 60%; vertical-align: middle; }
td.label { white-space: nowrap; width: 12rem; color: #333; }
div.grid { display: grid; grid-template-columns: repeat(auto-fit, minmax(30rem, 1fr)); column-gap: 1.5rem; }
caption { text-align: left; font-weight: 600; padding: 0.2rem 0; }
table.fixed { table-layout: fixed; } table.fixed td, table.fixed th { overflow-wrap: anywhere; }
tr.extension td.verdict { background: #efe6fa; }
"""


def figure_png(fig: Figure, dpi: int = 100) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


@dataclass
class Page:
    """An HTML page built block by block (:meth:`heading`, :meth:`text`, :meth:`table`, :meth:`figure`)."""

    title: str
    blocks: list[str] = field(default_factory=list)

    def heading(self, text: str, level: int = 2, anchor: str | None = None) -> None:
        ident = f' id="{html.escape(anchor, quote=True)}"' if anchor else ""
        self.blocks.append(f"<h{level}{ident}>{html.escape(text)}</h{level}>")

    def text(self, text: str, css: str = "") -> None:
        cls = f' class="{css}"' if css else ""
        self.blocks.append(f"<p{cls}>{html.escape(text)}</p>")

    def table(self, headers: Sequence[str], rows: Sequence[Sequence[str]], row_classes: Sequence[str] = (),
              cell_classes: Sequence[str] = (), code_columns: Sequence[int] = (), caption: str | None = None,
              widths: Sequence[float] = ()) -> None:
        """A table; ``row_classes`` per row, ``cell_classes`` per column, ``code_columns`` shown as code; no header
        row if ``headers`` is empty; ``widths`` (percent per column) fixes the columns' widths, whatever the
        cells hold (long words and code wrap inside them)."""
        head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
        body = []
        for i, row in enumerate(rows):
            cls = f' class="{row_classes[i]}"' if i < len(row_classes) and row_classes[i] else ""
            cells = []
            for j, cell in enumerate(row):
                text = html.escape(str(cell))
                text = f"<code>{text}</code>" if j in code_columns else text
                ccls = f' class="{cell_classes[j]}"' if j < len(cell_classes) and cell_classes[j] else ""
                cells.append(f"<td{ccls}>{text}</td>")
            body.append(f"<tr{cls}>{''.join(cells)}</tr>")
        cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
        thead = f"<thead><tr>{head}</tr></thead>" if headers else ""
        cols = "".join(f'<col style="width: {w:g}%">' for w in widths)
        table = '<table class="fixed">' if widths else "<table>"
        colgroup = f"<colgroup>{cols}</colgroup>" if widths else ""
        self.blocks.append(f"{table}{cap}{colgroup}{thead}<tbody>{''.join(body)}</tbody></table>")

    def preformatted(self, text: str, summary: str | None = None) -> None:
        """Text kept as written (a configuration, a log), folded under ``summary`` if given."""
        pre = f"<pre>{html.escape(text)}</pre>"
        self.blocks.append(f"<details><summary>{html.escape(summary)}</summary>{pre}</details>" if summary else pre)

    def markup(self, fragment: str) -> None:
        """A block of markup built by walkctl itself (never text from a result file: that goes through
        :meth:`text`, :meth:`table` or :meth:`preformatted`, which escape it)."""
        self.blocks.append(fragment)

    def figure(self, png: bytes, caption: str) -> None:
        data = base64.b64encode(png).decode("ascii")
        self.blocks.append(f'<figure><img alt="{html.escape(caption, quote=True)}" src="data:image/png;base64,'
                           f'{data}"><figcaption>{html.escape(caption)}</figcaption></figure>')

    def render(self) -> str:
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                f"<title>{html.escape(self.title)}</title><style>{STYLE}</style></head><body>"
                f"<h1>{html.escape(self.title)}</h1>{''.join(self.blocks)}</body></html>\n")

    def write(self, path: str | Path) -> Path:
        """Write the page atomically; returns its path."""
        path = Path(path)
        write_text_atomic(path, self.render())
        return path
