"""dwell.report: figures and an offline HTML report from a run directory.

    python3 -m dwell.report RUN_DIR          # or: dwell report RUN_DIR

reads RUN_DIR/summary.json, timeseries.csv, cycles.csv and scenario.yaml (as
written by `dwell run`) and writes RUN_DIR/figures/<name>.png and .svg and
RUN_DIR/report.html. What is drawn follows the run's metadata (regions, path,
bounded quantity, bounds, the columns present), not the scenario's name.

From Python:

    from dwell.report import make_report, load_run
    result = make_report("runs/ch3-sim-seed1")
    print(result.html, [p.name for p in result.figures])

Only `load_run` and `RunDirectoryError` work without matplotlib; the figure
builders import it when first used.
"""

from __future__ import annotations

from typing import Any

__all__ = ["make_report", "load_run", "RunDirectoryError", "figure_registry", "EXIT_OK", "EXIT_FAILURE",
           "EXIT_BAD_RUN", "EXIT_BAD_OPTION", "EXIT_UNAVAILABLE"]

# Exit codes of `python3 -m dwell.report` (apps/dwell/report_command.cpp relies on them).
EXIT_OK = 0
EXIT_FAILURE = 1       # anything unexpected
EXIT_BAD_RUN = 2       # the run directory is missing a file or holds a malformed one
EXIT_BAD_OPTION = 2    # a bad --formats / --only value (2, as argparse's own usage errors)
EXIT_UNAVAILABLE = 3   # numpy or matplotlib is not installed


def load_run(directory: Any):
    from .rundir import load_run as _load
    return _load(directory)


def make_report(directory: Any, **kwargs: Any):
    from .build import make_report as _make
    return _make(directory, **kwargs)


def figure_registry():
    """The registered figure builders (dwell.report.figures.FIGURES), for adding layers."""
    from .figures import FIGURES
    return FIGURES


def __getattr__(name: str):
    if name == "RunDirectoryError":
        from .rundir import RunDirectoryError
        return RunDirectoryError
    raise AttributeError(name)
