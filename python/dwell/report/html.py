"""report.html: one self-contained page per run, readable offline.

No scripts, no fonts or styles from a CDN: inline CSS, and images and links
that point only at files in the run directory (relative paths).
"""

from __future__ import annotations

from html import escape
from typing import Iterable, List, Optional, Sequence

from .. import __version__
from .rundir import Run
from .tables import TableData

CSS = """
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; margin: 2em auto; max-width: 70em;
       padding: 0 1.5em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; margin-bottom: 0.1em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; margin-top: 2em; }
h3 { font-size: 1.05em; margin-bottom: 0.3em; }
p.subtitle { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 0.6em 0 0.4em; font-size: 0.9em; }
th, td { border: 1px solid #d8d8d8; padding: 0.25em 0.6em; vertical-align: top; }
th { background: #f3f3f3; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tfoot td { font-weight: bold; background: #fafafa; }
p.note, figcaption { color: #555; font-size: 0.88em; }
figure { margin: 1.2em 0 2em; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
pre { background: #f7f7f7; border: 1px solid #e3e3e3; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
.ok { color: #2ca02c; font-weight: bold; } .bad { color: #d62728; font-weight: bold; }
nav a { margin-right: 1em; }
.cols { display: flex; flex-wrap: wrap; gap: 2em; } .cols > div { flex: 1 1 28em; }
"""


def table_html(t: TableData, table_id: str = "") -> str:
    out = [f'<table{f" id={escape(table_id)!r}" if table_id else ""}>', "<thead><tr>"]
    out += [f"<th>{escape(h)}</th>" for h in t.header]
    out.append("</tr></thead><tbody>")
    numeric = list(t.numeric) + [False] * (len(t.header) - len(t.numeric))
    for row in t.rows:
        out.append("<tr>" + "".join(f'<td{" class=num" if numeric[i] else ""}>{escape(cell)}</td>' for i, cell in enumerate(row)) + "</tr>")
    out.append("</tbody>")
    if t.footer:
        out.append("<tfoot>")
        for row in t.footer:
            out.append("<tr>" + "".join(f'<td{" class=num" if numeric[i] else ""}>{escape(cell)}</td>' for i, cell in enumerate(row)) + "</tr>")
        out.append("</tfoot>")
    out.append("</table>")
    if t.note:
        out.append(f'<p class="note">{escape(t.note)}</p>')
    return "\n".join(out)


def render(run: Run, figures: Sequence[dict], tables: Iterable[Optional[TableData]], skipped: Sequence[tuple],
           data_files: Sequence[str]) -> str:
    """figures: [{"name", "title", "caption", "png", "svg", "dissertation"}] with paths relative to the run directory."""
    s = run.summary
    m = run.metrics
    violations = m.get("violations")
    verdict = ""
    if isinstance(violations, (int, float)):
        verdict = ('<span class="ok">no violations</span>' if violations == 0 else
                   f'<span class="bad">{int(violations)} violation{"s" if violations != 1 else ""}</span>')
    head = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{escape(run.title)} — dwell run report</title>",
        f"<style>{CSS}</style></head><body>",
        f"<h1>{escape(run.title)}</h1>",
        f'<p class="subtitle">{escape(run.description)}</p>',
        f"<p>Design <b>{escape(str(s.get('design', '?')))}</b>, condition <b>{escape(str(s.get('condition', '?')))}</b>"
        + (f", {escape(str(m.get('cycles')))} cycles" if "cycles" in m else "")
        + (f", {escape(str(m.get('simulated_s')))} s simulated" if "simulated_s" in m else "")
        + (f": {verdict}" if verdict else "") + ".</p>",
        '<nav><a href="#summary">summary</a><a href="#dwell">dwell times</a><a href="#figures">figures</a>'
        '<a href="#scenario">scenario</a><a href="#files">files</a></nav>',
    ]
    body: List[str] = []
    tables = [t for t in tables if t is not None]
    by_title = {t.title: t for t in tables}
    metrics = by_title.get("Summary metrics")
    params = by_title.get("Run parameters")
    body.append('<h2 id="summary">Summary</h2><div class="cols">')
    if metrics:
        body.append("<div><h3>Metrics</h3>" + table_html(metrics, "metrics") + "</div>")
    if params:
        body.append("<div><h3>Parameters</h3>" + table_html(params, "parameters") + "</div>")
    body.append("</div>")
    body.append('<h2 id="dwell">Dwell times</h2>')
    rest = [t for t in tables if t.title not in ("Summary metrics", "Run parameters")]
    if not rest:
        body.append("<p>No cycles were recorded.</p>")
    for t in rest:
        body.append(f"<h3>{escape(t.title)}</h3>" + table_html(t))
    body.append('<h2 id="figures">Figures</h2>')
    for f in figures:
        links = " ".join(f'<a href="{escape(f[k])}">{k.upper()}</a>' for k in ("png", "svg") if f.get(k))
        ref = f" ({escape(f['dissertation'])})" if f.get("dissertation") else ""
        body.append(f'<figure id="fig-{escape(f["name"])}"><h3>{escape(f["title"])}{ref}</h3>'
                    f'<a href="{escape(f.get("svg") or f["png"])}"><img src="{escape(f["png"])}" alt="{escape(f["title"])}"></a>'
                    f'<figcaption>{escape(f["caption"])} [{links}]</figcaption></figure>')
    if skipped:
        body.append("<p class=note>Not drawn for this run: " +
                    "; ".join(f"{escape(name)} ({escape(reason)})" for name, reason in skipped) + ".</p>")
    if run.notes:
        body.append("<h3>Notes</h3><ul>" + "".join(f"<li>{escape(n)}</li>" for n in run.notes) + "</ul>")
    scenario_file = run.files.get("scenario")
    body.append('<h2 id="scenario">Scenario</h2><p>The scenario file that produced this run'
                + (f' (<a href="{escape(scenario_file)}">{escape(scenario_file)}</a>)' if scenario_file else "")
                + f":</p><pre>{escape(run.scenario_text)}</pre>")
    body.append('<h2 id="files">Files</h2><ul>' +
                "".join(f'<li><a href="{escape(name)}">{escape(name)}</a></li>' for name in data_files) + "</ul>")
    body.append(f'<p class="note">Made by dwell.report {escape(__version__)} from the files of this directory. '
                "Figures are decimated for plotting (min/max per bucket); the data files are complete.</p>")
    return "\n".join(head + body + ["</body></html>", ""])
