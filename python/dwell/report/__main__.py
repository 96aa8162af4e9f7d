"""python3 -m dwell.report RUN_DIR [...]: (re)make the figures and report.html of a run.

Exit codes: 0 done, 1 unexpected failure, 2 bad run directory (the message
names the file), 3 numpy or matplotlib missing (one line on stderr; the run's
data is untouched).
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import List, Optional

from . import EXIT_BAD_RUN, EXIT_FAILURE, EXIT_OK, EXIT_UNAVAILABLE

PLOTTING_MODULES = ("numpy", "matplotlib")


def _prog() -> str:
    # `dwell report` sets DWELL_REPORT_PROG=dwell so messages read like the rest of the CLI.
    return os.environ.get("DWELL_REPORT_PROG") or "dwell.report"


def _missing_module(error: ImportError) -> Optional[str]:
    name = (error.name or "").split(".")[0]
    return name if name in PLOTTING_MODULES else None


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
        from .build import make_report
        from .figures import figures_for
    except ImportError as e:
        missing = _missing_module(e)
        if missing is None:
            raise
        print(f"{prog}: report skipped: {missing} is not installed for {sys.executable} "
              f"(apt-get install python3-numpy python3-matplotlib); the run's data files are unaffected",
              file=sys.stderr)
        return EXIT_UNAVAILABLE
    try:
        run = load_run(args.directory)
        if args.list:
            for spec, reason in figures_for(run):
                print(f"{spec.name:<12} {'applies' if reason is None else 'skipped: ' + reason}")
            return EXIT_OK
        formats = [f.strip() for f in args.formats.split(",") if f.strip()]
        only = [f.strip() for f in args.only.split(",")] if args.only else None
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
