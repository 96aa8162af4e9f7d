"""Making the report of one run directory: figures, then report.html."""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

# Figures are matplotlib.figure.Figure objects saved through their format's canvas
# (Agg for PNG): pyplot and the interactive backend are never touched.
from matplotlib import rc_context

from .._files import write_atomically
from . import html, style, tables
from .figures import FIGURES, figures_for
from .rundir import Run, load_run

FIGURE_DIR = "figures"
REPORT = "report.html"
FORMATS = ("png", "svg")             # the default
SUPPORTED_FORMATS = ("png", "svg", "pdf")


@dataclass
class ReportResult:
    directory: Path
    html: Path
    figures: List[Path] = field(default_factory=list)   # every file written, PNG and SVG
    skipped: List[Tuple[str, str]] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)
    seconds: float = 0.0


def _render(run: Run, spec, formats: Sequence[str]) -> Tuple[dict, List[Path], List[str]]:
    """Builds one figure and writes it in every format; returns its report entry, files and new notes."""
    figure_dir = run.directory / FIGURE_DIR
    notes_before = len(run.notes)
    with rc_context(style.RC):
        fig = spec.build(run)
        engine = fig.get_layout_engine()
        if engine is not None:  # lay out once, not once per format
            engine.execute(fig)
            fig.set_layout_engine("none")
        entry = {"name": spec.name, "title": spec.title, "caption": spec.caption(run), "dissertation": spec.dissertation}
        written: List[Path] = []
        for fmt in formats:
            target = figure_dir / f"{spec.name}.{fmt}"
            meta = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}.get(fmt)
            extra = {"pil_kwargs": {"compress_level": 4}} if fmt == "png" else {}
            write_atomically(target, lambda p, fmt=fmt, meta=meta, extra=extra: fig.savefig(p, format=fmt, metadata=meta, **extra))
            written.append(target)
            entry[fmt] = f"{FIGURE_DIR}/{target.name}"
    if "png" not in entry:  # the page shows PNGs; else whatever was made
        entry["png"] = entry[formats[0]]
    return entry, written, run.notes[notes_before:]


def _existing_entry(run: Run, spec) -> Optional[dict]:
    """The report entry of a figure from its files already in figures/ (None if there are none)."""
    files = {fmt: f"{FIGURE_DIR}/{spec.name}.{fmt}" for fmt in SUPPORTED_FORMATS
             if (run.directory / FIGURE_DIR / f"{spec.name}.{fmt}").is_file()}
    if not files:
        return None
    entry = {"name": spec.name, "title": spec.title, "caption": spec.caption(run), "dissertation": spec.dissertation,
             **files}
    entry.setdefault("png", next(iter(files.values())))
    return entry


_WORK: Optional[Tuple[Run, list, Sequence[str]]] = None  # what forked workers render (inherited, not pickled)


def _render_in_worker(i: int):
    assert _WORK is not None
    run, specs, formats = _WORK
    return _render(run, specs[i], formats)


def default_jobs(count: int) -> int:
    """DWELL_REPORT_JOBS, else 1: serial rendering takes a couple of seconds, and forking is
    only worth it on an idle machine with several cores."""
    value = os.environ.get("DWELL_REPORT_JOBS")
    if value:
        try:
            return max(1, min(int(value), count))
        except ValueError:
            pass
    return 1


def _render_all(run: Run, specs: list, formats: Sequence[str], jobs: int) -> List[Tuple[dict, List[Path], List[str]]]:
    global _WORK
    # Workers are forked, so they share the loaded run without copying it; forking is
    # only safe while this process has a single thread, so otherwise render serially.
    if jobs > 1 and len(specs) > 2 and threading.active_count() == 1 and "fork" in multiprocessing.get_all_start_methods():
        # The first figure is drawn here: it warms matplotlib's font and mathtext caches,
        # which the workers then inherit instead of each building their own.
        first = _render(run, specs[0], formats)
        _WORK = (run, specs, formats)
        try:
            with multiprocessing.get_context("fork").Pool(min(jobs, len(specs) - 1)) as pool:
                return [first] + pool.map(_render_in_worker, range(1, len(specs)))
        finally:
            _WORK = None
    return [_render(run, spec, formats) for spec in specs]


def make_report(directory: "str | Path", formats: Sequence[str] = FORMATS, only: Optional[Sequence[str]] = None,
                run: Optional[Run] = None, jobs: Optional[int] = None) -> ReportResult:
    """Reads the run directory and writes figures/<name>.{png,svg} and report.html into it.

    `only` restricts to some figure names (the page still shows the files
    already in figures/ of the others that apply); `jobs` is the number of processes
    rendering figures (default: DWELL_REPORT_JOBS, else 1). Raises
    RunDirectoryError for a missing or malformed run directory (before
    anything is written).
    """
    start = time.perf_counter()
    run = run if run is not None else load_run(directory)
    formats = list(formats) or list(FORMATS)
    unknown = [f for f in formats if f not in SUPPORTED_FORMATS]
    if unknown:
        raise ValueError(f"unknown figure format {', '.join(unknown)}; expected one of: {', '.join(SUPPORTED_FORMATS)}")
    unknown = [name for name in (only or ()) if name not in [spec.name for spec in FIGURES]]
    if unknown:
        raise ValueError(f"unknown figure {', '.join(unknown)}; expected one of: {', '.join(s.name for s in FIGURES)}")
    directory = run.directory
    (directory / FIGURE_DIR).mkdir(exist_ok=True)
    result = ReportResult(directory=directory, html=directory / REPORT)
    specs = []
    kept = {}  # figures left out by `only` but made before: the page still shows their files
    for spec, reason in figures_for(run):
        if only is not None and spec.name not in only:
            if reason is None:
                kept[spec.name] = _existing_entry(run, spec)
            continue
        if reason is not None:
            result.skipped.append((spec.name, reason))
        else:
            specs.append(spec)
    rendered = {}
    for entry, written, notes in _render_all(run, specs, formats, jobs if jobs is not None else default_jobs(len(specs))):
        rendered[entry["name"]] = entry
        result.figures.extend(written)
        run.notes.extend(n for n in notes if n not in run.notes)
    entries = [e for e in (rendered.get(spec.name) or kept.get(spec.name) for spec in FIGURES) if e is not None]
    data_files = [name for name in [run.files.get("timeseries"), run.files.get("cycles"), run.files.get("scenario"),
                                    "summary.json"] if name and (directory / name).is_file()]
    page = html.render(run, entries,
                       [tables.metrics_table(run), tables.parameters_table(run), tables.dwell_table(run),
                        tables.partition_table(run)],
                       result.skipped, data_files)
    write_atomically(result.html, lambda p: p.write_text(page, encoding="utf-8"))
    result.notes = list(run.notes)
    result.seconds = time.perf_counter() - start
    return result
