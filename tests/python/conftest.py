"""Shared fixtures for the Python tests: the `dwell` binary and run directories made with it.

The binary comes from DWELL_BINARY (scripts/test.sh sets it to
build/release/apps/dwell/dwell); without it the newest build/*/apps/dwell/dwell
is used. Run directories are made once per session into a temporary
directory; tests that damage one work on a copy.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Callable, Dict, Iterator, List, Optional

import pytest

ROOT = Path(__file__).resolve().parents[2]
PYTHON_DIR = ROOT / "python"
if str(PYTHON_DIR) not in sys.path:
    sys.path.insert(0, str(PYTHON_DIR))


def find_binary() -> Optional[Path]:
    """The `dwell` binary of the build tree the importable `_dwell` comes from, else DWELL_BINARY, else the newest."""
    try:
        import _dwell
        same_build = Path(_dwell.__file__).resolve().parent.parent / "apps" / "dwell" / "dwell"
        if same_build.is_file() and os.access(same_build, os.X_OK):
            return same_build
    except ImportError:
        pass
    named = os.environ.get("DWELL_BINARY")
    if named:
        path = Path(named)
        if not path.is_absolute():
            path = ROOT / path
        return path if path.is_file() else None
    candidates = [p for p in (ROOT / "build").glob("*/apps/dwell/dwell") if p.is_file() and os.access(p, os.X_OK)]
    return max(candidates, key=lambda p: p.stat().st_mtime) if candidates else None


def builtin_scenarios(binary: Optional[Path]) -> List[str]:
    if binary is not None:
        listing = subprocess.run([str(binary), "list"], capture_output=True, text=True, check=False)
        names = [line.split()[0] for line in listing.stdout.splitlines() if line.strip()]
        if listing.returncode == 0 and names:
            return names
    return sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    # Tests taking `builtin_scenario` run once per built-in scenario of `dwell list`.
    if "builtin_scenario" in metafunc.fixturenames:
        # One xdist worker per scenario (--dist loadgroup, scripts/test.sh): the session-cached run and
        # report of a scenario are then made once, not once per worker.
        metafunc.parametrize("builtin_scenario", [pytest.param(name, marks=pytest.mark.xdist_group(name))
                                                  for name in builtin_scenarios(find_binary())])


@pytest.fixture(scope="session")
def dwell_binary() -> Path:
    binary = find_binary()
    if binary is None:
        pytest.fail("no dwell binary: build it (cmake --preset release && cmake --build --preset release) "
                    "or set DWELL_BINARY to its path" +
                    (f" (DWELL_BINARY={os.environ['DWELL_BINARY']} does not exist)" if os.environ.get("DWELL_BINARY") else ""),
                    pytrace=False)
    return binary


@pytest.fixture(scope="session")
def make_run(tmp_path_factory: pytest.TempPathFactory, dwell_binary: Path) -> Callable[..., Path]:
    """make_run(scenario, *extra_args) -> a run directory (data only), made once per session."""
    made: Dict[tuple, Path] = {}
    base = tmp_path_factory.mktemp("runs")

    def make(scenario: str, *extra: str) -> Path:
        key = (scenario, *extra)
        if key not in made:
            directory = base / f"{scenario}-{len(made)}"
            args = [str(dwell_binary), "run", scenario, "-o", str(directory), "-q", *extra, "--no-report"]
            done = subprocess.run(args, capture_output=True, text=True, check=False)
            assert done.returncode == 0, f"{' '.join(args)} failed ({done.returncode}): {done.stderr}"
            made[key] = directory
        return made[key]

    return make


@pytest.fixture
def copy_run(make_run: Callable[..., Path], tmp_path: Path) -> Callable[..., Path]:
    """copy_run(scenario) -> a private copy of the scenario's run directory, free to damage."""
    def copy(scenario: str, *extra: str) -> Path:
        target = tmp_path / f"{scenario}-copy"
        shutil.copytree(make_run(scenario, *extra), target)
        for generated in ("figures", "report.html"):
            path = target / generated
            if path.is_dir():
                shutil.rmtree(path)
            elif path.exists():
                path.unlink()
        return target
    return copy


def report_env(extra_path: Optional[str] = None) -> Dict[str, str]:
    """Environment for `python3 -m dwell.report`: the package on PYTHONPATH (after extra_path, if any)."""
    env = dict(os.environ)
    parts = [p for p in (extra_path, str(PYTHON_DIR), env.get("PYTHONPATH")) if p]
    env["PYTHONPATH"] = os.pathsep.join(parts)
    env.pop("DWELL_REPORT_PROG", None)
    return env


@contextlib.contextmanager
def sigint_after(delay_s: float) -> Iterator[Dict[str, float]]:
    """Sends SIGINT to this process (as Ctrl-C does) from a timer thread `delay_s` after entering; yields a dict
    whose "elapsed_s" is set on leaving to the seconds from entering. The timer is joined on leaving, so a signal
    never outlives the test that asked for it. Python's own SIGINT handler is in place meanwhile: a process
    started in the background by a non-interactive shell inherits SIGINT ignored, and Python then installs none."""
    timing: Dict[str, float] = {}
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(delay_s, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        yield timing
    finally:
        timing["elapsed_s"] = time.monotonic() - start
        timer.join()
        signal.signal(signal.SIGINT, previous)
