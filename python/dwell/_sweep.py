"""Monte-Carlo sweeps from Python: locally on threads, or on a Dask cluster
(``dwell.sweep``; this module is private so that the name ``dwell.sweep`` is
the function, never a submodule).

A sample is the pure C++ function ``run_sample(spec, index)`` (its seed is
``sample_seed(master_seed, index)``, never anything that depends on which
worker runs it) and ``format_row`` is the one place a row becomes text, so
the results table assembled here, sorted by index, is byte-identical to the
``results.csv`` that ``dwell sweep`` writes, for any ``--jobs``, any thread
pool and any Dask cluster::

    import dwell
    spec = {"scenario": "ch3-sim", "samples": 8, "duration_s": 5,
            "grid": {"disturbance.scale": ["1", "2"]}}
    local = dwell.sweep(spec)                       # threads on this machine
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=2) as cluster, Client(cluster) as client:
        remote = dwell.sweep(spec, client=client)   # the same sweep on Dask workers
    assert local.table == remote.table
    local.to_pandas()

Dask workers must be able to ``import dwell`` and ``_dwell`` (the same
build), and read the scenario when it is a YAML path rather than a built-in.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

import _dwell

from ._files import write_atomically
from ._overrides import override_strings, yaml_value

# dwell._api imports this module and re-exports sweep, SweepResult, SweepSpec
# and make_spec as dwell.<name>; this module imports only the lower
# dwell._overrides and dwell._files, never dwell._api.

_sw = _dwell.sweep
SweepSpec = _sw.SweepSpec
SampleRow = _sw.SampleRow

__all__ = ["SampleRow", "SweepResult", "SweepSpec", "make_spec", "sweep"]

_SPEC_KEYS = {"scenario", "overrides", "grid", "samples", "samples_per_point", "seed", "master_seed", "duration_s"}


def _invalid(parameter: str, message: str) -> Exception:
    error = _dwell.InvalidParameter(message)
    error.parameter = parameter
    return error


def _grid_axes(grid: Any) -> list:
    """Grid axes from {key: [values]}, ["key=v1,v2", ...] or GridAxis objects. Values that are not str
    are written as YAML (:func:`dwell._overrides.yaml_value`); a str is used verbatim, so it appears in the table
    exactly as given (as `dwell sweep --grid key=v1,v2` does)."""
    if grid is None:
        return []
    if isinstance(grid, (str, bytes)):  # iterating it would give one "axis" per character
        raise TypeError(f"sweep spec: grid = {grid!r}; expected {{key: [values]}} or a list of 'key=v1,v2,...' strings "
                        f"(wrap a single axis in a list: [{grid!r}])")
    axes = []
    if isinstance(grid, Mapping):
        for key, values in grid.items():
            if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
                raise TypeError(f"grid axis {key!r}: expected a list of values, got {values!r}")
            axes.append(_sw.GridAxis(str(key), [yaml_value(v) for v in values]))
        return axes
    for axis in grid:
        if isinstance(axis, str):
            axes.append(_sw.parse_grid_axis(axis))
        elif isinstance(axis, _sw.GridAxis):
            axes.append(axis)
        else:
            raise TypeError(f"grid axis {axis!r}: expected 'key=v1,v2,...' or a GridAxis")
    return axes


def make_spec(spec: Any) -> SweepSpec:
    """A :class:`SweepSpec` from a SweepSpec (returned as is) or a dict.

    Dict keys (the CLI's names, or the C++ field names): ``scenario`` (built-in
    name or YAML path), ``samples`` / ``samples_per_point`` (``-n``), ``grid``
    ({key: [values]} or ["key=v1,v2"]), ``overrides`` (as for
    :func:`dwell.load`, ``--set``), ``seed`` / ``master_seed`` (``--seed``),
    ``duration_s`` (``--duration``). Raises InvalidParameter (ValueError) for a
    malformed spec or a missing ``samples``, TypeError for an unknown key or a
    grid given as one string.
    """
    if isinstance(spec, SweepSpec):
        return spec
    if not isinstance(spec, Mapping):
        raise TypeError(f"sweep spec: expected a SweepSpec or a dict, got {type(spec).__name__}")
    unknown = sorted(set(spec) - _SPEC_KEYS)
    if unknown:
        raise TypeError(f"sweep spec: unknown key(s) {', '.join(map(repr, unknown))}; expected: "
                        + ", ".join(sorted(_SPEC_KEYS)))
    for a, b in (("samples", "samples_per_point"), ("seed", "master_seed")):
        if a in spec and b in spec:
            raise TypeError(f"sweep spec: give {a!r} or {b!r}, not both")
    if "scenario" not in spec:
        raise _invalid("scenario", "sweep: no scenario given (a built-in name or a YAML file)")
    scenario = spec["scenario"]
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)
    out = SweepSpec(scenario=scenario,
                    overrides=override_strings(spec.get("overrides"), duration_s=spec.get("duration_s")),
                    grid=_grid_axes(spec.get("grid")))
    if "samples" not in spec and "samples_per_point" not in spec:  # as `dwell sweep` requires --samples
        raise _invalid("samples", "sweep: samples is required (the samples per grid point, dwell sweep --samples N)")
    samples = spec.get("samples", spec.get("samples_per_point"))
    seed = spec.get("seed", spec.get("master_seed", 1))
    for name, value, low, high, expected in (("samples", samples, 1, None, "an integer >= 1"),
                                             ("seed", seed, 0, 2**64 - 1, "an integer in 0..2**64-1")):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) \
                or value < low or (high is not None and value > high):
            raise _invalid(name, f"sweep: {name} = {value!r}; expected {expected}")
    out.samples_per_point = int(samples)
    out.master_seed = int(seed)
    return out


def run_sample_line(index: int, spec: SweepSpec, cancel: Any = None) -> tuple[int, str]:
    """One sample's CSV line (the Dask task; also usable with any executor). A SweepSpec pickles
    itself (its C++ bindings), so a task carries the spec as it is. `cancel`, a ``_dwell.sim.CancelToken``
    (local threads only), stops the sample at its next tick boundary polled."""
    return index, _sw.format_row(_sw.run_sample(spec, index, cancel))


def _run_local(spec: SweepSpec, count: int, jobs: int) -> list[tuple[int, str]]:
    """The samples on `jobs` threads sharing one CancelToken: on Ctrl-C (KeyboardInterrupt in this thread,
    which Python delivers while it waits) or any error, the token stops the running samples at their next
    tick boundary polled, the queued ones never start, and the exception propagates once they have stopped."""
    cancel = _dwell.sim.CancelToken()
    if jobs == 1 or count <= 1:
        return [run_sample_line(i, spec, cancel) for i in range(count)]
    pool = ThreadPoolExecutor(max_workers=min(jobs, count))
    try:
        futures = [pool.submit(run_sample_line, i, spec, cancel) for i in range(count)]
        return [future.result() for future in futures]
    except BaseException:
        cancel.cancel()
        pool.shutdown(wait=True, cancel_futures=True)  # the running samples raise RuntimeError (cancelled)
        raise
    finally:
        pool.shutdown(wait=True)


class SweepResult:
    """The rows of a sweep, sorted by index, and the results table built from them.

    ``table`` is results.csv's text, byte for byte; ``rows`` the SampleRows;
    ``to_pandas()`` the table as a DataFrame; ``summary()`` the per grid point
    statistics (summary.csv's content) as dicts; ``diverged`` the indices of
    the samples whose run diverged (column ``diverged`` = 1; the statistics
    leave them out and count them in ``diverged_samples``); ``limited`` the
    indices of the samples whose base limited a command (column
    ``limited_ticks`` > 0, counted in ``limited_samples``): not clean even
    without violations, since c = v_max of (2-38) does not hold for them;
    ``no_excursion`` the indices of the samples that never began an excursion
    (column ``excursions`` = 0, counted in ``no_excursion_samples``): their 0
    violations test nothing, the supervisor never left F.
    """

    def __init__(self, spec: SweepSpec, lines: list[tuple[int, str]]):
        self.spec = spec
        lines = sorted(lines)
        expected = list(range(_sw.sample_count(spec)))
        if [i for i, _ in lines] != expected:
            raise RuntimeError("sweep: the executor did not return every sample exactly once")
        self.header: str = _sw.format_header(spec)
        self.lines: list[str] = [line for _, line in lines]
        self.table: str = self.header + "\n" + "".join(line + "\n" for line in self.lines)
        self._rows = None

    @property
    def rows(self) -> list:
        """The SampleRows (parsed back from their lines: parse_row is format_row's exact inverse)."""
        if self._rows is None:
            self._rows = [_sw.parse_row(line, len(self.spec.grid)) for line in self.lines]
        return self._rows

    @property
    def diverged(self) -> list[int]:
        """Indices of the samples whose run diverged (x, x_hat or v not finite)."""
        return [row.index for row in self.rows if row.diverged]

    @property
    def limited(self) -> list[int]:
        """Indices of the samples whose base limited at least one command (chapter 2's saturation)."""
        return [row.index for row in self.rows if row.limited_ticks > 0]

    @property
    def no_excursion(self) -> list[int]:
        """Indices of the samples that ran to the end without an excursion (never left F: nothing tested)."""
        return [row.index for row in self.rows if not row.diverged and row.excursions == 0]

    def summary(self) -> list[dict]:
        """Per grid point: samples, violations, worst and mean peak/bound, mean dwell times."""
        return [p.to_dict() for p in _sw.summarize(self.spec, self.rows)]

    def to_pandas(self):
        """results.csv as a pandas DataFrame."""
        import io

        import pandas as pd

        return pd.read_csv(io.StringIO(self.table))

    def write(self, path: str | os.PathLike) -> str:
        """Writes the table to `path` atomically (temporary file in the same directory, then rename)."""
        path = os.fspath(path)
        write_atomically(path, lambda p: p.write_text(self.table, encoding="utf-8", newline=""))
        return path

    def __len__(self) -> int:
        return len(self.lines)

    def __repr__(self) -> str:
        return f"<dwell.SweepResult {self.spec.scenario}: {len(self)} samples, {len(self.spec.grid)} grid axes>"


def sweep(spec: Any, client: Any = None, *, jobs: int | None = None) -> SweepResult:
    """Runs every sample of `spec` (a SweepSpec or a dict, see :func:`make_spec`).

    Without `client`: on `jobs` local threads (default: one per CPU; the C++
    samples release the GIL). With a ``distributed.Client``: one task per
    sample on the cluster's workers (``client.map``). Either way the rows are
    sorted by index and formatted by the C++ FormatRow, so ``result.table`` is
    byte-identical to the ``results.csv`` of ``dwell sweep`` with any ``--jobs``.
    The spec and every grid point's scenario are validated here first, so a bad
    key or value raises InvalidParameter (a ValueError) in the caller. Samples
    that diverge are rows with ``diverged`` = 1 (``result.diverged``), and a
    RuntimeWarning names how many, as ``dwell sweep`` exits with code 4.
    Samples whose base limited a command (``result.limited``) and samples
    that never left F (``result.no_excursion``) get a RuntimeWarning too, as
    ``dwell sweep`` prints a line for them. Ctrl-C on local threads raises
    KeyboardInterrupt once the running samples have stopped at their next
    tick boundary polled; the rest never start.
    """
    spec = make_spec(spec)
    _sw.check_spec(spec)
    count = _sw.sample_count(spec)
    if client is not None:
        if not (callable(getattr(client, "map", None)) and callable(getattr(client, "gather", None))):
            raise TypeError(f"sweep: client = {client!r}; expected a distributed.Client (an object with map and gather) "
                            "or None for local threads")
        if jobs is not None:
            raise TypeError("sweep: jobs applies to local runs; the Dask cluster decides its own parallelism")
        futures = client.map(run_sample_line, range(count), spec=spec, pure=True)
        lines = client.gather(futures)
    else:
        if jobs is None:
            jobs = os.cpu_count() or 1
        if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
            raise ValueError(f"sweep: jobs = {jobs!r}; expected an integer >= 1")
        lines = _run_local(spec, count, jobs)
    result = SweepResult(spec, list(lines))
    diverged = result.diverged
    if diverged:
        shown = ", ".join(map(str, diverged[:10])) + (", ..." if len(diverged) > 10 else "")
        warnings.warn(f"sweep: {len(diverged)} of {len(result)} samples diverged (x, x_hat or v not finite): "
                      f"sample(s) {shown}; their rows have diverged = 1 and the summary leaves them out",
                      RuntimeWarning, stacklevel=2)
    limited = result.limited
    if limited:
        shown = ", ".join(map(str, limited[:10])) + (", ..." if len(limited) > 10 else "")
        warnings.warn(f"sweep: {len(limited)} of {len(result)} samples had commands limited by the base: sample(s) "
                      f"{shown}; c = v_max of (2-38) does not hold for them (limited_ticks > 0), their budgets are "
                      "not certified", RuntimeWarning, stacklevel=2)
    none = result.no_excursion
    if none:
        shown = ", ".join(map(str, none[:10])) + (", ..." if len(none) > 10 else "")
        warnings.warn(f"sweep: {len(none)} of {len(result)} samples never left F (excursions = 0): sample(s) {shown}; "
                      "their 0 violations test nothing", RuntimeWarning, stacklevel=2)
    return result
