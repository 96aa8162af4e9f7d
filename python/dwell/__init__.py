"""dwell: agents that leave the region where they get state feedback.

Python side of the `dwell` project (Chen 2018, *A Switched Systems Framework
for Nonlinear Dynamic Systems with Intermittent State Feedback*). Pure Python
for now; compiled bindings come later.

Subpackages:
    dwell.report  read a run directory written by `dwell run` and write its
                  figures (PNG + SVG) and an offline report.html.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
