"""python3 -m dwell.report RUN_DIR [...]: (re)make the figures and report.html of a run.

Exit codes: 0 done, 1 unexpected failure, 2 bad run directory (the message
names the file) or a bad --formats / --only (the message lists the valid
names), 3 numpy or matplotlib missing (one line on stderr; the run's data is
untouched).
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import List, Optional, Sequence

from . import EXIT_BAD_RUN, EXIT_BAD_OPTION, EXIT_FAILURE, EXIT_OK, EXIT_UNAVAILABLE

PLOTTING_MODULES = ("numpy", "matplotlib")


def _prog() -> str:
    # `dwell report` sets DWELL_REPORT_PROG=dwell so messages read like the rest of the CLI.
    return os.environ.get("DWELL_REPORT_PROG") or "dwell.report"


def _missing_module(error: ImportError) -> Optional[str]:
    name = (error.name or "").split(".")[0]
    return name if name in PLOTTING_MODULES else None


def _names(option: str, value: str, what: str, valid: Sequence[str]) -> List[str]:
    """An option's comma-separated names; ValueError (one line listing the valid names) for none or an unknown one."""
    names = [n.strip() for n in value.split(",") if n.strip()]
    unknown = [n for n in names if n not in valid]
    if unknown or not names:
        problem = f"unknown {what} {', '.join(unknown)}" if unknown else f"no {what} given"
        raise ValueError(f"{option} {value!r}: {problem}; expected a comma-separated list of: {', '.join(valid)}")
    return names


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python3 -m dwell.report",
        description="Make the figures (PNG, SVG) and report.html of a dwell run directory.")
    parser.add_argument("directory", help="run directory written by `dwell run`")
    parser.add_argument("--formats", default="png,svg", help="comma-separated figure formats (default png,svg)")
    parser.add_argument("--only", default=None, help="comma-separated figure names (default: every figure that applies)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    parser.add_argument("--list", action="store_true", help="list the figures that apply to the run and exit")
    args = parser.parse_args(argv)
    prog = _prog()
    try:
        from .rundir import RunDirectoryError, load_run
        from .build import SUPPORTED_FORMATS, make_report
        from .figures import FIGURES, figures_for
    except ImportError as e:
        missing = _missing_module(e)
        if missing is None:
            raise
        print(f"{prog}: report skipped: {missing} is not installed for {sys.executable} "
              f"(apt-get install python3-numpy python3-matplotlib); the run's data files are unaffected",
              file=sys.stderr)
        return EXIT_UNAVAILABLE
    try:
        formats = _names("--formats", args.formats, "figure format", SUPPORTED_FORMATS)
        only = _names("--only", args.only, "figure", [spec.name for spec in FIGURES]) if args.only is not None else None
    except ValueError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return EXIT_BAD_OPTION
    try:
        run = load_run(args.directory)
        if args.list:
            for spec, reason in figures_for(run):
                print(f"{spec.name:<12} {'applies' if reason is None else 'skipped: ' + reason}")
            return EXIT_OK
        result = make_report(args.directory, formats=formats, only=only, run=run)
    except RunDirectoryError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return EXIT_BAD_RUN
    except OSError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return EXIT_FAILURE
    if not args.quiet:
        print(f"report in {result.html} ({len(result.figures)} figure files, {result.seconds:.1f} s)")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
