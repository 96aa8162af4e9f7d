"""dwell: agents that leave the region where they get state feedback.

Python side of the `dwell` project (Chen 2018, *A Switched Systems Framework
for Nonlinear Dynamic Systems with Intermittent State Feedback*).

Subpackages:
    dwell.report  read a run directory written by `dwell run` and write its
                  figures (PNG + SVG) and an offline report.html (pure Python:
                  numpy + matplotlib, no compiled module needed).

The API over the compiled bindings (`dwell.run`, `dwell.load`, `dwell.theory`,
...) lives in dwell._api and is imported on first use, so `import dwell` and
dwell.report work where `_dwell` is not built.
"""

from typing import Any

__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    # Lazily forward the names of dwell._api.__all__ to the compiled API. Anything else,
    # including private and dunder probes (copy, pickle, inspect, the import system's own
    # lookups), is a plain miss, so hasattr() is False and `from dwell import report`
    # imports the subpackage.
    if name.startswith("_"):
        raise AttributeError(f"module 'dwell' has no attribute '{name}'")
    import importlib

    try:
        api = importlib.import_module("dwell._api")
    except ImportError as e:  # _dwell is not built (or not on PYTHONPATH)
        raise AttributeError(f"module 'dwell' has no attribute '{name}' "
                             f"(the compiled API is unavailable: {e})") from e
    if name not in api.__all__:
        raise AttributeError(f"module 'dwell' has no attribute '{name}'")
    return getattr(api, name)
