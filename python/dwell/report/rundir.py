"""Reading and validating a run directory written by `dwell run`.

A run directory holds (src/sim/run_output.cpp):

    summary.json     metadata of the scenario (what to draw) + "metrics" + "files"
    timeseries.csv   one row per recorded tick: t, x_*, x_hat_*, x_sigma_*, v_*,
                     mode, inside, phase, cycle, e, e_hat, e_tilde, z, V,
                     bounded, bound, budget_left
    cycles.csv       one row per feedback cycle (planned and actual dwell times)
    scenario.yaml    the scenario text that produced the run

summary.json is written last, so its absence means the run did not finish.
Everything here is numpy only (no matplotlib), so a run can be loaded and
checked without the plotting stack.
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional

import numpy as np

SUMMARY = "summary.json"
DEFAULT_FILES = {"timeseries": "timeseries.csv", "cycles": "cycles.csv", "scenario": "scenario.yaml"}
REQUIRED_SUMMARY_KEYS = ("scenario", "seed")
REQUIRED_SERIES_COLUMNS = ("t",)
REQUIRED_CYCLE_COLUMNS = (
    "cycle", "inside_start_s", "planned_min_dwell_s", "actual_inside_s", "planned_max_dwell_s",
    "exit_s", "entry_s", "actual_outside_s",
)


class RunDirectoryError(Exception):
    """A run directory that is missing a file or holds a malformed one.

    `path` is the file (or directory) at fault; the message names it.
    """

    def __init__(self, path: Path, message: str):
        super().__init__(f"{path}: {message}")
        self.path = Path(path)


class Table:
    """A numeric CSV table: named columns over a 2-D float array."""

    def __init__(self, columns: List[str], data: np.ndarray, path: Path):
        self.columns = list(columns)
        self.data = data
        self.path = path
        self._index = {name: i for i, name in enumerate(self.columns)}

    def __len__(self) -> int:
        return int(self.data.shape[0])

    def __contains__(self, name: str) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise RunDirectoryError(self.path, f"has no column '{name}'") from None

    def get(self, name: str) -> Optional[np.ndarray]:
        return self[name] if name in self else None

    def has_all(self, names: Iterable[str]) -> bool:
        return all(n in self._index for n in names)

    def block(self, prefix: str) -> Optional[np.ndarray]:
        """Columns prefix_0, prefix_1, ... as an (rows, k) array, or None if prefix_0 is absent."""
        names = []
        while f"{prefix}_{len(names)}" in self._index:
            names.append(f"{prefix}_{len(names)}")
        if not names:
            return None
        return self.data[:, [self._index[n] for n in names]]


@dataclass
class Agent:
    """One agent's columns in timeseries.csv.

    Today a run has one agent with unprefixed columns (x_*, x_hat_*, x_sigma_*,
    mode). A multi-agent run (chapter 5) can list its agents in summary.json as
    "agents": [{"name": "relay", "prefix": "relay."}, ...]; each then reads
    <prefix>x_*, <prefix>mode and so on.
    """

    name: str
    prefix: str = ""
    label: str = "agent"

    def column(self, name: str) -> str:
        return self.prefix + name


@dataclass
class Run:
    directory: Path
    summary: Dict[str, Any]
    series: Table
    cycles: Optional[Table]
    scenario_text: str
    files: Dict[str, str]
    notes: List[str] = field(default_factory=list)

    # --- metadata -----------------------------------------------------------
    @property
    def name(self) -> str:
        return str(self.summary["scenario"])

    @property
    def seed(self) -> Any:
        return self.summary["seed"]

    @property
    def title(self) -> str:
        """What every figure title starts with: the scenario and the seed."""
        return f"{self.name} (seed {self.seed})"

    @property
    def description(self) -> str:
        return str(self.summary.get("description", ""))

    @property
    def design(self) -> str:
        return str(self.summary.get("design", ""))

    @property
    def bounded_quantity(self) -> Optional[str]:
        q = self.summary.get("bounded_quantity")
        return None if q is None else str(q)

    @property
    def upper_bound(self) -> Optional[float]:
        return _number(self.summary.get("upper_bound"))

    @property
    def threshold(self) -> Optional[float]:
        """The threshold, or None when the design has none (a reset map: 0)."""
        value = _number(self.summary.get("threshold"))
        return value if value is not None and value > 0 else None

    @property
    def threshold_quantity(self) -> Optional[str]:
        """What the threshold applies to: V_σ in chapter 3, ‖ê‖ at exit in chapter 4.

        summary.json may say it ("threshold_quantity"); otherwise it follows
        from the bounded quantity.
        """
        q = self.summary.get("threshold_quantity")
        if q is not None:
            return str(q)
        return {"V": "V", "e": "e_hat"}.get(self.bounded_quantity or "")

    @property
    def region(self) -> Optional[Dict[str, Any]]:
        r = self.summary.get("region")
        return r if isinstance(r, dict) else None

    @property
    def path(self) -> Optional[Dict[str, Any]]:
        p = self.summary.get("path")
        return p if isinstance(p, dict) else None

    @property
    def planner(self) -> Dict[str, Any]:
        p = self.summary.get("planner")
        return p if isinstance(p, dict) else {}

    @property
    def metrics(self) -> Dict[str, Any]:
        m = self.summary.get("metrics")
        return m if isinstance(m, dict) else {}

    @property
    def agents(self) -> List[Agent]:
        listed = self.summary.get("agents")
        if isinstance(listed, list) and listed:
            out = []
            for i, a in enumerate(listed):
                if isinstance(a, dict):
                    name = str(a.get("name", f"agent{i}"))
                    out.append(Agent(name=name, prefix=str(a.get("prefix", "")), label=str(a.get("label", name))))
            if out:
                return out
        return [Agent(name="agent", prefix="", label="agent")]

    def plane(self) -> Optional[List[int]]:
        """The two state components of the top-down view (the path's, else the region's)."""
        for source in (self.path, self.region):
            geometry = (source or {}).get("geometry") or {}
            comps = geometry.get("components")
            if isinstance(comps, list) and len(comps) >= 2:
                return [int(comps[0]), int(comps[1])]
            for member in geometry.get("members") or []:
                comps = (member or {}).get("components")
                if isinstance(comps, list) and len(comps) >= 2:
                    return [int(comps[0]), int(comps[1])]
        block = self.series.block("x")
        if block is not None and block.shape[1] >= 2:
            return [0, 1]
        return None

    def file_path(self, role: str) -> Path:
        return self.directory / self.files[role]

    def crossings(self) -> Dict[str, np.ndarray]:
        """Times the supervisor lost feedback (exit, its t_u) and the true state re-entered F (entry), from cycles.csv."""
        exits, entries = [], []
        if self.cycles is not None and len(self.cycles):
            for name, out in (("exit_s", exits), ("entry_s", entries)):
                if name in self.cycles:
                    values = self.cycles[name]
                    out.extend(v for v in values if np.isfinite(v) and v >= 0)
        return {"exit": np.asarray(exits, dtype=float), "entry": np.asarray(entries, dtype=float)}


def _number(value: Any) -> Optional[float]:
    if isinstance(value, bool) or value is None:
        return None
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if math.isfinite(out) else None


def _read_text(path: Path) -> str:
    if not path.exists():
        raise RunDirectoryError(path, "missing")
    if not path.is_file():
        raise RunDirectoryError(path, "is not a file")
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise RunDirectoryError(path, f"cannot be read: {e}") from None


def read_csv(path: Path, required: Iterable[str] = (), allow_empty: bool = False) -> Table:
    """A numeric CSV with a header row. Errors name the file and the line."""
    text = _read_text(path)
    if not text.strip():
        raise RunDirectoryError(path, "is empty (the run was interrupted?)")
    header, _, body = text.partition("\n")
    columns = [c.strip() for c in header.strip().split(",")]
    if not columns or any(not c for c in columns):
        raise RunDirectoryError(path, f"line 1: malformed header '{header.strip()[:80]}'")
    missing = [c for c in required if c not in columns]
    if missing:
        raise RunDirectoryError(path, f"has no column{'s' if len(missing) > 1 else ''} {', '.join(missing)} "
                                      f"(header: {', '.join(columns[:12])}{', ...' if len(columns) > 12 else ''})")
    if text and not text.endswith("\n"):
        # dwell ends every row with a newline; a last row without one was cut off.
        last = body.rsplit("\n", 1)[-1]
        line = text.count("\n") + 1
        raise RunDirectoryError(path, f"line {line} is cut off ('{last[:40]}'): the file is truncated")
    if not body.strip():
        if allow_empty:
            return Table(columns, np.empty((0, len(columns))), path)
        raise RunDirectoryError(path, "has a header but no rows (the run was interrupted?)")
    rows = body.count("\n")
    try:
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, dtype=float)
    except ValueError as e:
        raise RunDirectoryError(path, f"malformed ({_row_problem(body, len(columns)) or e})") from None
    if data.shape[1] != len(columns):
        raise RunDirectoryError(path, f"rows have {data.shape[1]} values but the header names {len(columns)} columns")
    if data.shape[0] != rows:
        raise RunDirectoryError(path, f"malformed: {data.shape[0]} rows parsed of {rows}")
    return Table(columns, data, path)


def _row_problem(body: str, width: int) -> Optional[str]:
    for i, line in enumerate(body.split("\n")):
        if not line and i == body.count("\n"):
            break
        fields = line.split(",")
        if len(fields) != width:
            return f"line {i + 2} has {len(fields)} values, the header {width}: truncated or corrupt"
        for f in fields:
            try:
                float(f)
            except ValueError:
                return f"line {i + 2}: '{f[:20]}' is not a number"
    return None


def load_run(directory: "str | Path") -> Run:
    """Reads and validates a run directory; raises RunDirectoryError naming the file at fault."""
    directory = Path(directory)
    if not directory.exists():
        raise RunDirectoryError(directory, "no such run directory")
    if not directory.is_dir():
        raise RunDirectoryError(directory, "is not a directory")
    summary_path = directory / SUMMARY
    if not summary_path.exists():
        raise RunDirectoryError(summary_path, "missing: the run did not finish or this is not a run directory "
                                              "(dwell run writes summary.json last)")
    try:
        summary = json.loads(_read_text(summary_path))
    except json.JSONDecodeError as e:
        raise RunDirectoryError(summary_path, f"is not valid JSON (truncated?): line {e.lineno} column {e.colno}: {e.msg}") from None
    if not isinstance(summary, dict):
        raise RunDirectoryError(summary_path, "is not a JSON object")
    missing = [k for k in REQUIRED_SUMMARY_KEYS if k not in summary]
    if missing:
        raise RunDirectoryError(summary_path, f"has no key {', '.join(repr(k) for k in missing)}")

    files = dict(DEFAULT_FILES)
    listed = summary.get("files")
    if listed is not None:
        if not isinstance(listed, dict) or not all(isinstance(v, str) for v in listed.values()):
            raise RunDirectoryError(summary_path, "'files' must map roles to file names")
        files.update(listed)
    for role, name in files.items():
        if Path(name).is_absolute() or ".." in Path(name).parts:
            raise RunDirectoryError(summary_path, f"files.{role} = '{name}' must be a name inside the run directory")
        if not (directory / name).is_file():
            raise RunDirectoryError(directory / name, f"missing (summary.json lists it as files.{role})")

    series = read_csv(directory / files["timeseries"], REQUIRED_SERIES_COLUMNS)
    cycles = read_csv(directory / files["cycles"], REQUIRED_CYCLE_COLUMNS, allow_empty=True) if "cycles" in files else None
    scenario_text = _read_text(directory / files["scenario"]) if "scenario" in files else ""

    run = Run(directory=directory, summary=summary, series=series, cycles=cycles, scenario_text=scenario_text,
              files=files)
    state_dim = summary.get("state_dim")
    x = series.block("x")
    if isinstance(state_dim, int) and not isinstance(state_dim, bool) and run.agents[0].prefix == "":
        width = 0 if x is None else x.shape[1]
        if width != state_dim:
            raise RunDirectoryError(series.path, f"has {width} state columns x_*, summary.json says state_dim = {state_dim}")
    t = series["t"]
    if len(t) > 1 and np.any(np.diff(t) < 0):
        raise RunDirectoryError(series.path, "column t is not non-decreasing")
    # A file cut at a row boundary parses; the metadata says how far it must go.
    duration = _number(summary.get("duration_s"))
    period = _number(summary.get("control_period_s"))
    every = _number(summary.get("record_every")) or 1.0
    if duration is not None and period is not None and period > 0:
        last_expected = duration - every * period
        if t[-1] < last_expected - 0.5 * period:
            raise RunDirectoryError(series.path, f"ends at t = {t[-1]:g} s but the run lasted {duration:g} s "
                                                 "(summary.json duration_s): the file is truncated")
    completed = _number(run.metrics.get("cycles"))
    if cycles is not None and completed is not None and len(cycles) < completed:
        raise RunDirectoryError(cycles.path, f"has {len(cycles)} rows but summary.json counts {completed:g} "
                                             "completed cycles: the file is truncated")
    return run
