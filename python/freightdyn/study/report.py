"""The self-contained HTML report and the data files behind its figures.

``write_report(out, runs, ...)`` writes ``out/report.html`` (figures embedded as base64 PNG, no
external resource: it opens with no network) and ``out/data/<study>/<figure>.csv`` for each
figure, plus ``out/data/<study>/<table n>.csv`` for each table and ``out/config.toml`` (the inputs
used). Files are written through a temporary name and a rename, so an interrupted run leaves no
half file.
"""

from __future__ import annotations

import base64
import csv
import html
import io
import platform
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from freightdyn._io import atomic_write
from freightdyn.study.config import StudyConfig
from freightdyn.study.registry import Study, StudyResult

__all__ = ["StudyRun", "write_report"]


@dataclass
class StudyRun:
    """One study's outcome in the report.

    Attributes:
        study: the registry entry.
        result: what it produced (``None`` for a pending study or a failed one).
        seconds: its wall-clock time [s].
        error: the error message if it failed.
    """

    study: Study
    result: StudyResult | None
    seconds: float
    error: str = ""


_CSS = """
body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #aaa;padding-top:.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
td,th{border:1px solid #bbb;padding:.2em .5em;text-align:right}th{background:#eee}
td.t,th.t{text-align:left}figure{margin:1em 0}img.fig{max-width:100%;border:1px solid #ddd}
.pending{background:#fff4d6;border:1px solid #e0b84a;padding:.6em}
.error{background:#fde2e2;border:1px solid #d66;padding:.6em}
.agree{color:#176117}.disagree{color:#a11}.open{color:#555}
"""


def _e(text: object) -> str:
    return html.escape(str(text))


def _cell(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.4g}" if np.isfinite(v) else "—"
    return str(v)


def _csv_table(path: Path, columns: Sequence[str], rows: Sequence[Sequence[object]]) -> None:
    with atomic_write(path, newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        w.writerows(rows)


def _figure_csv(path: Path, data: dict[str, np.ndarray]) -> None:
    cols = list(data)
    n = max((len(v) for v in data.values()), default=0)
    rows = []
    for i in range(n):
        rows.append([(_num(data[c][i]) if i < len(data[c]) else "") for c in cols])
    _csv_table(path, cols, rows)


def _num(v: object) -> object:
    if isinstance(v, (np.floating, float)):
        return repr(float(v))
    if isinstance(v, np.integer):
        return int(v)
    return v


def write_report(
    out: Path,
    runs: Sequence[StudyRun],
    config: StudyConfig,
    *,
    quick: bool,
    seconds: float,
    versions: dict[str, str],
    command: str,
) -> Path:
    """Write ``out/report.html``, the data files and ``out/config.toml``; returns the report's path."""
    data_dir = out / "data"
    data_dir.mkdir(parents=True, exist_ok=True)
    with atomic_write(out / "config.toml") as fh:
        fh.write(config.to_toml())
    parts: list[str] = []
    toc: list[str] = []
    for run in runs:
        s = run.study
        toc.append(f'<li><a href="#{_e(s.name)}">{_e(s.title)}</a> ({_e(s.figure)})</li>')
        parts.append(f'<section id="{_e(s.name)}" class="study"><h2>{_e(s.title)}</h2>')
        parts.append(f"<p>Report: {_e(s.figure)}. Study name <code>{_e(s.name)}</code>.</p>")
        if s.run is None:
            parts.append(
                f'<div class="pending" data-pending="{s.issue}"><b>Not yet available (needs issue '
                f"{s.issue})</b>: this study needs {_e(s.needs)}, which is not in the package yet; it "
                "is filled in by registering a function under this name.</div></section>"
            )
            continue
        if run.result is None:
            parts.append(f'<div class="error"><b>Failed</b>: {_e(run.error)}</div></section>')
            continue
        res = run.result
        sdir = data_dir / s.name
        sdir.mkdir(exist_ok=True)
        if res.comparisons:
            parts.append(
                '<table class="comparisons"><tr><th class="t">figure</th><th class="t">the report</th>'
                '<th class="t">ours</th><th class="t">direction</th><th class="t">note</th></tr>'
            )
            for c in res.comparisons:
                word, cls = (
                    ("no comparable statement", "open")
                    if c.agrees is None
                    else (("agrees", "agree") if c.agrees else ("disagrees", "disagree"))
                )
                parts.append(
                    f'<tr><td class="t">{_e(c.figure)}</td><td class="t">{_e(c.report)}</td>'
                    f'<td class="t">{_e(c.ours)}</td><td class="t {cls}">{word}</td>'
                    f'<td class="t">{_e(c.note)}</td></tr>'
                )
            parts.append("</table>")
        for fig in res.figures:
            _figure_csv(sdir / f"{fig.name}.csv", fig.data)
            b64 = base64.b64encode(fig.png).decode("ascii")
            parts.append(
                f'<figure><img class="fig" data-figure="{_e(s.name)}/{_e(fig.name)}" alt="{_e(fig.title)}" '
                f'src="data:image/png;base64,{b64}"><figcaption>{_e(fig.title)} (data: '
                f"<code>data/{_e(s.name)}/{_e(fig.name)}.csv</code>)</figcaption></figure>"
            )
        for k, t in enumerate(res.tables, start=1):
            _csv_table(sdir / f"table{k}.csv", t.columns, t.rows)
            parts.append(f"<p><b>{_e(t.title)}</b> (<code>data/{_e(s.name)}/table{k}.csv</code>)</p><table>")
            parts.append("<tr>" + "".join(f"<th>{_e(c)}</th>" for c in t.columns) + "</tr>")
            for row in t.rows:
                parts.append("<tr>" + "".join(f"<td>{_e(_cell(v))}</td>" for v in row) + "</tr>")
            parts.append("</table>")
        for note in res.notes:
            parts.append(f"<p>{_e(note)}</p>")
        parts.append(f"<p><small>Run time {run.seconds:.1f} s.</small></p></section>")
    summary = []
    for run in runs:
        for c in run.result.comparisons if run.result is not None else []:
            word = "—" if c.agrees is None else ("agrees" if c.agrees else "disagrees")
            summary.append(
                f'<tr><td class="t"><a href="#{_e(run.study.name)}">{_e(run.study.name)}</a></td>'
                f'<td class="t">{_e(c.figure)}</td><td class="t">{_e(c.ours)}</td>'
                f'<td class="t">{word}</td></tr>'
            )
    summary_html = (
        '<h2>The report beside our numbers</h2><table class="summary"><tr><th class="t">study</th>'
        '<th class="t">figure</th><th class="t">ours</th><th class="t">direction</th></tr>'
        + "".join(summary)
        + "</table>"
        if summary
        else ""
    )
    versions_rows = "".join(
        f'<tr><td class="t">{_e(k)}</td><td class="t">{_e(v)}</td></tr>' for k, v in versions.items()
    )
    head = (
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
        f"<title>freightdyn study report</title><style>{_CSS}</style></head><body>"
        "<h1>freightdyn: the report's studies (FRA/ORD-81/47)</h1>"
        f"<p>Vehicle <b>{_e(config.vehicle)}</b>, configurations {_e(list(config.configurations))}, "
        f"models {_e(', '.join(config.models))}{' — reduced (--quick)' if quick else ''}. "
        f"Total run time {seconds:.1f} s on {_e(platform.node())} "
        f"({_e(platform.processor() or platform.machine())}). "
        f"Command: <code>{_e(command)}</code>.</p>"
        "<p>The vehicle parameters are the package's representative presets (no public table of the "
        "test car's parameters is known): compare directions of effect, not absolute speeds.</p>"
        f"<h2>Contents</h2><ul>{''.join(toc)}</ul>{summary_html}"
        f'<h2>Versions</h2><table>{versions_rows}<tr><td class="t">python</td>'
        f'<td class="t">{_e(sys.version.split()[0])}</td></tr></table>'
        f"<h2>Inputs used</h2><pre>{_e(config.to_toml())}</pre>"
    )
    path = out / "report.html"
    with atomic_write(path) as fh:
        fh.write(head + "\n".join(parts) + "</body></html>\n")
    return path


def png(fig: object) -> bytes:
    """A matplotlib figure as PNG bytes (and the figure closed)."""
    from freightdyn._plotting import pyplot

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)  # type: ignore[attr-defined]
    pyplot().close(fig)
    return buf.getvalue()
