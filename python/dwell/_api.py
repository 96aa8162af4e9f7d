"""Python surface of the compiled `_dwell` module.

Load a scenario (a built-in name, a YAML file, YAML text or a dict), override
any key, run it, and get a :class:`Result` whose time series are numpy arrays
in python-control's layout: one row per signal, one column per time point
(``result.x`` has shape ``(n, N)``, ``result.t`` shape ``(N,)``), with
``to_pandas()``, the events table (one row per excursion, as cycles.csv) and
the summary dict (summary.json's metadata and metrics)::

    import dwell
    result = dwell.run("ch3-sim", {"dwell.V_T": 2e-4}, duration_s=10)
    result.x.shape                 # (3, 10001)
    result.to_pandas()             # the columns of timeseries.csv
    result.summary["metrics"]["mean_max_dwell_s"]

The building blocks are the C++ layers, one submodule each (``dwell.theory``,
``dwell.models``, ``dwell.regions``, ``dwell.estimation``, ``dwell.control``,
``dwell.planning``, ``dwell.supervisor``, ``dwell.sim``); a supervisor can be
stepped by hand::

    scenario = dwell.load("ch4-reset")
    sup = scenario.make_supervisor()          # reset to (0, x_hat0)
    status = sup.step(0.0, measurement=scenario.x0)
    status.command, status.mode, status.budget_left_s

Errors are the CLI's one-line messages: :class:`InvalidParameter` (a
ValueError with a ``parameter`` attribute) for a bad scenario, key or value
(a run too large for memory included), ValueError for other invalid
arguments, TypeError for wrong argument types, and :class:`DivergedError` (a
RuntimeError holding the partial :class:`Result`) for a run whose state,
estimate or command stopped being finite (``run(..., check=False)`` returns
that Result instead; ``result.diverged`` says so).
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping
from typing import Any

import numpy as np

import _dwell

from ._overrides import override_strings, yaml_value  # noqa: F401  (yaml_value: dwell._api.yaml_value)
from ._sweep import SweepResult, SweepSpec, make_spec, sweep

theory = _dwell.theory
models = _dwell.models
regions = _dwell.regions
learning = _dwell.learning
estimation = _dwell.estimation
control = _dwell.control
planning = _dwell.planning
supervisor = _dwell.supervisor
sim = _dwell.sim
scenario = _dwell.scenario
InvalidParameter = _dwell.InvalidParameter

__all__ = [
    "DivergedError",
    "InvalidParameter",
    "Result",
    "Scenario",
    "SweepResult",
    "SweepSpec",
    "builtin_scenarios",
    "control",
    "estimation",
    "load",
    "learning",
    "make_spec",
    "models",
    "parse",
    "planning",
    "regions",
    "run",
    "scenario",
    "sim",
    "supervisor",
    "sweep",
    "theory",
]

class DivergedError(RuntimeError):
    """A run stopped because its true state, estimate or command was no longer finite.

    ``str(error)`` is the CLI's line (``ch4-reset diverged at t = ... s (tick ...): x is not finite``);
    ``error.result`` is the :class:`Result` up to that tick (``result.summary["status"] == "diverged"``).
    """

    def __init__(self, result: "Result"):
        super().__init__(f"{result.scenario.name} {result.divergence.message()}")
        self.result = result


def _json_default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"scenario dict: cannot write {type(value).__name__} {value!r}")


# ---------------------------------------------------------------------------
# Scenario
# ---------------------------------------------------------------------------


def builtin_scenarios() -> list[str]:
    """Names of the built-in scenarios (``dwell list``), sorted."""
    return list(_dwell.scenario.builtin_scenarios().keys())


class Scenario:
    """A validated scenario (wraps ``_dwell.scenario.Scenario``).

    Attributes mirror the C++ struct: ``name``, ``description``, ``source``,
    ``yaml`` (the text after overrides, saved as scenario.yaml), ``dim``,
    ``plant`` and ``model`` (Drift), ``region`` (Region), ``path`` (Path),
    ``supervisor`` (SupervisorConfig), ``simulation`` (SimulationConfig),
    ``x0``, ``x_hat0`` (numpy arrays) and ``metadata`` (dict).
    """

    def __init__(self, cpp: _dwell.scenario.Scenario):
        if not isinstance(cpp, _dwell.scenario.Scenario):
            raise TypeError("Scenario wraps a _dwell.scenario.Scenario; use dwell.load() or dwell.parse()")
        self._cpp = cpp

    # Read-only views of the C++ scenario.
    name = property(lambda self: self._cpp.name)
    description = property(lambda self: self._cpp.description)
    source = property(lambda self: self._cpp.source)
    yaml = property(lambda self: self._cpp.yaml)
    dim = property(lambda self: self._cpp.dim)
    plant = property(lambda self: self._cpp.plant)
    model = property(lambda self: self._cpp.model)
    region = property(lambda self: self._cpp.region)
    path = property(lambda self: self._cpp.path)
    supervisor = property(lambda self: self._cpp.supervisor)
    simulation = property(lambda self: self._cpp.simulation)
    x0 = property(lambda self: self._cpp.x0)
    x_hat0 = property(lambda self: self._cpp.x_hat0)
    metadata = property(lambda self: self._cpp.metadata)

    @property
    def cpp(self) -> _dwell.scenario.Scenario:
        """The wrapped ``_dwell.scenario.Scenario``."""
        return self._cpp

    def with_overrides(self, overrides: Any = None, *, seed: int | None = None,
                       duration_s: float | None = None) -> "Scenario":
        """A new scenario: this one's YAML with more overrides applied."""
        return Scenario(_dwell.scenario.parse_scenario(
            self._cpp.yaml, self._cpp.source, override_strings(overrides, seed=seed, duration_s=duration_s)))

    def to_dict(self) -> dict:
        """The scenario (after overrides) as a plain dict; ``dwell.load(d)`` reloads it. Needs PyYAML."""
        import yaml  # python3-yaml (a dependency of python3-distributed)

        return yaml.safe_load(self._cpp.yaml)

    def make_supervisor(self, reset: bool = True) -> _dwell.supervisor.Supervisor:
        """A fresh Supervisor with this scenario's configuration, reset to (t = 0, x_hat0) unless ``reset=False``.

        Step it with ``sup.step(t, measurement=y_or_None, odometry=None)``; the
        simulator measures ``x`` at every tick where the true state is in F.
        """
        sup = self._cpp.make_supervisor()
        if reset:
            sup.reset(0.0, self._cpp.x_hat0)
        return sup

    def run(self, *, check: bool = True) -> "Result":
        """Simulates the scenario (the C++ RunScenario, GIL released; Ctrl-C raises KeyboardInterrupt
        within 1024 ticks).

        A run that diverges (x, x_hat or v not finite) stops at that tick; it raises
        :class:`DivergedError` (holding the Result) unless ``check=False``, which returns it.
        """
        result = Result(self, self._cpp.run())
        if check and result.diverged:
            raise DivergedError(result)
        return result

    def __repr__(self) -> str:
        return f"<dwell.Scenario {self.name} from {self.source}>"

    def __reduce__(self):
        return (Scenario, (self._cpp,))


def load(source: Any, overrides: Any = None, *, seed: int | None = None, duration_s: float | None = None,
         name: str = "<dict>") -> Scenario:
    """Loads a scenario: a built-in name (``dwell.builtin_scenarios()``), a path to a YAML file
    (str or os.PathLike), or a dict with the keys of a scenario file (docs/SCENARIOS.md).

    ``overrides`` as :func:`override_strings` (``{"dwell.V_T": 2e-4}``,
    ``["disturbance.scale=3"]``); ``seed`` / ``duration_s`` as ``dwell run
    --seed / --duration``. ``name`` names a dict in error messages. Raises
    :class:`InvalidParameter` (a ValueError) with the CLI's message.
    """
    strings = override_strings(overrides, seed=seed, duration_s=duration_s)
    if isinstance(source, Mapping):
        text = json.dumps(source, indent=2, default=_json_default, allow_nan=False)  # JSON is YAML
        return Scenario(_dwell.scenario.parse_scenario(text, name, strings))
    if isinstance(source, os.PathLike):
        source = os.fspath(source)
    if not isinstance(source, str):
        raise TypeError(f"scenario source: expected a name, a path or a dict, got {type(source).__name__}")
    return Scenario(_dwell.scenario.load_scenario(source, strings))


def parse(text: str, overrides: Any = None, *, source: str = "<string>", seed: int | None = None,
          duration_s: float | None = None) -> Scenario:
    """Parses scenario YAML text (``source`` names it in error messages)."""
    if not isinstance(text, str):
        raise TypeError(f"scenario text: expected str, got {type(text).__name__}")
    return Scenario(_dwell.scenario.parse_scenario(
        text, source, override_strings(overrides, seed=seed, duration_s=duration_s)))


def run(source: Any, overrides: Any = None, *, seed: int | None = None, duration_s: float | None = None,
        check: bool = True) -> "Result":
    """``load(source, overrides, ...)`` then ``run()``; a Scenario is run as it is (with overrides applied).

    Raises :class:`DivergedError` for a run that diverged, unless ``check=False`` (see :meth:`Scenario.run`).
    """
    if isinstance(source, Scenario):
        scenario_ = source if (overrides is None and seed is None and duration_s is None) else \
            source.with_overrides(overrides, seed=seed, duration_s=duration_s)
    else:
        scenario_ = load(source, overrides, seed=seed, duration_s=duration_s)
    return scenario_.run(check=check)


# ---------------------------------------------------------------------------
# Result
# ---------------------------------------------------------------------------

_VECTOR_COLUMN = re.compile(r"^(?P<signal>.+)_(?P<index>\d+)$")

#: cycles.csv's columns, in order: (name, Cycle attribute, dtype).
EVENT_COLUMNS = (
    ("cycle", "index", np.int64),
    ("inside_start_s", "inside_start_s", np.float64),
    ("planned_min_dwell_s", "planned_min_dwell_s", np.float64),
    ("actual_inside_s", "actual_inside_s", np.float64),
    ("excursion_start_s", "excursion_start_s", np.float64),
    ("planned_max_dwell_s", "planned_max_dwell_s", np.float64),
    ("exit_s", "exit_s", np.float64),
    ("entry_s", "entry_s", np.float64),
    ("actual_outside_s", "actual_outside_s", np.float64),
    ("value_at_start", "value_at_start", np.float64),
    ("value_at_exit", "value_at_exit", np.float64),
    ("peak_outside", "peak_outside", np.float64),
    ("time_on_path_s", "time_on_path_s", np.float64),
    ("late", "late", np.bool_),
    ("threshold_violated", "threshold_violated", np.bool_),
    ("bound_violated", "bound_violated", np.bool_),
    ("min_dwell_shortfall", "min_dwell_shortfall", np.bool_),
)


class Result:
    """One run: time series as numpy arrays, the events table and the summary.

    Layout follows python-control's TimeResponseData: ``t`` (alias ``time``)
    has shape (N,); a vector signal has shape (n, N), one row per component
    (``x`` alias ``states``: the true state; ``x_hat``; ``x_sigma``; ``v``
    alias ``inputs``: the command); a scalar signal has shape (N,) (``mode``
    0 = a / 1 = u, ``inside``, ``phase``, ``cycle``, ``e``, ``e_hat``,
    ``e_tilde``, ``z``, ``V``, ``bounded``, ``bound``, ``budget_left``).
    Every signal is in ``signals`` by name; ``columns`` and ``values`` (shape
    (columns, N)) are timeseries.csv's table, one row per column.
    ``status`` is summary.json's ("ok" or "diverged"); ``diverged`` and
    ``divergence`` (tick, time_s, signal, message()) say where a diverged run stopped.
    """

    def __init__(self, scenario_: Scenario, cpp: _dwell.sim.SimulationResult):
        self.scenario = scenario_
        self._cpp = cpp
        series = cpp.series
        self.columns: list[str] = list(series.columns)
        table = series.values  # (N, columns), a copy
        self.values: np.ndarray = np.ascontiguousarray(table.T)  # (columns, N)
        self.values.setflags(write=False)
        self.signals: dict[str, np.ndarray] = {}
        groups: dict[str, list[tuple[int, int]]] = {}
        for column, name in enumerate(self.columns):
            match = _VECTOR_COLUMN.match(name)
            if match:
                groups.setdefault(match["signal"], []).append((int(match["index"]), column))
            else:
                self.signals[name] = self.values[column]
        for signal, members in groups.items():
            members.sort()
            if [i for i, _ in members] != list(range(len(members))):
                raise RuntimeError(f"time series: components of {signal} are not 0..n-1")
            self.signals[signal] = self.values[[c for _, c in members]]
            self.signals[signal].setflags(write=False)
        self.cycles = list(cpp.cycles)
        self.metrics: dict = cpp.metrics.to_dict()
        self.summary: dict = scenario_.cpp.summary(cpp)

    # python-control names and ours.
    t = property(lambda self: self.signals["t"])
    time = t
    x = property(lambda self: self.signals["x"])
    states = x
    x_hat = property(lambda self: self.signals["x_hat"])
    x_sigma = property(lambda self: self.signals["x_sigma"])
    divergence = property(lambda self: self._cpp.divergence)
    diverged = property(lambda self: bool(self._cpp.divergence.diverged))
    status = property(lambda self: self.summary["status"])
    v = property(lambda self: self.signals["v"])
    inputs = v

    def __getattr__(self, name: str) -> np.ndarray:
        signals = self.__dict__.get("signals")
        if signals is not None and name in signals:
            return signals[name]
        raise AttributeError(f"{type(self).__name__} has no attribute or signal {name!r}")

    @property
    def cpp(self) -> _dwell.sim.SimulationResult:
        """The wrapped ``_dwell.sim.SimulationResult``."""
        return self._cpp

    @property
    def events(self) -> dict[str, np.ndarray]:
        """The events table (cycles.csv): one entry per excursion, column name -> 1-D array."""
        return {name: np.array([getattr(c, attr) for c in self.cycles], dtype=dtype)
                for name, attr, dtype in EVENT_COLUMNS}

    def to_pandas(self):
        """The time series as a pandas DataFrame with timeseries.csv's columns (``t`` first)."""
        import pandas as pd

        return pd.DataFrame(self.values.T.copy(), columns=self.columns)

    def events_to_pandas(self):
        """The events table as a pandas DataFrame with cycles.csv's columns."""
        import pandas as pd

        return pd.DataFrame(self.events)

    def timeseries_csv(self) -> str:
        """timeseries.csv, byte for byte as ``dwell run`` writes it."""
        return self._cpp.timeseries_csv()

    def cycles_csv(self) -> str:
        """cycles.csv, byte for byte as ``dwell run`` writes it."""
        return self._cpp.cycles_csv()

    def write(self, directory: str | os.PathLike) -> str:
        """Writes the run directory (timeseries.csv, cycles.csv, scenario.yaml, summary.json) as ``dwell run -o``."""
        directory = os.fspath(directory)
        self.scenario.cpp.write_run_directory(directory, self._cpp)
        return directory

    def __len__(self) -> int:
        return self.values.shape[1]

    def __repr__(self) -> str:
        if self.diverged:
            return f"<dwell.Result {self.scenario.name}: {len(self)} samples, {self.divergence.message()}>"
        return (f"<dwell.Result {self.scenario.name}: {len(self)} samples, {self.metrics['cycles']} cycles, "
                f"{self.metrics['violations']} violations>")

