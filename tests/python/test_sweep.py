"""dwell.sweep: the results table is byte-identical for local threads (any
count), a Dask LocalCluster with two workers, the C++ engine in-process
(RunSweep, --jobs 1 and 2) and the `dwell sweep` command line.

Skipped when `_dwell` is not built; the Dask tests are skipped without
Debian's python3-distributed, the CLI ones without a `dwell` binary in the
same build tree (or DWELL_BINARY).
"""

from __future__ import annotations

import os
import pickle
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
from conftest import find_binary, sigint_after

_dwell = pytest.importorskip("_dwell")
dsweep = pytest.importorskip("dwell._sweep")

SPEC = {
    "scenario": "ch3-sim",
    "samples": 3,
    "seed": 11,
    "duration_s": 4,
    "overrides": {"dwell.V_T": 2e-4},
    "grid": {"disturbance.scale": ["1", "2.5"]},
}
CLI_ARGS = ["ch3-sim", "-n", "3", "--seed", "11", "--duration", "4", "--set", "dwell.V_T=0.0002",
            "--grid", "disturbance.scale=1,2.5"]




@pytest.fixture(scope="module")
def local_table() -> str:
    result = dsweep.sweep(SPEC, jobs=1)
    assert len(result) == 6
    return result.table


def test_dwell_sweep_is_the_function():
    import dwell
    import dwell._api as api

    assert api.sweep is dsweep.sweep and api.SweepResult is dsweep.SweepResult
    assert callable(dwell.sweep) and dwell.sweep is dsweep.sweep  # the package forwards to dwell._api


def test_imports_go_one_way():
    import ast

    package = Path(dsweep.__file__).parent

    def imported(module: str) -> set[str]:
        tree = ast.parse((package / f"{module}.py").read_text())
        return {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.level == 1}

    assert "_api" not in imported("_sweep") and "_overrides" in imported("_sweep")
    assert imported("_overrides") == set()
    assert {"_sweep", "_overrides"} <= imported("_api")


def test_spec_from_a_dict_matches_the_cli_spec():
    spec = dsweep.make_spec(SPEC)
    assert spec.scenario == "ch3-sim" and spec.samples_per_point == 3 and spec.master_seed == 11
    assert spec.overrides == ["dwell.V_T=0.0002", "duration_s=4"]  # --set first, then --duration, as the CLI
    assert [(a.key, a.values) for a in spec.grid] == [("disturbance.scale", ["1", "2.5"])]
    assert _dwell.sweep.sample_count(spec) == 6 and _dwell.sweep.grid_point_of(spec, 4) == 1
    assert _dwell.sweep.sample_overrides(spec, 4)[-1] == f"seed={_dwell.sweep.sample_seed(11, 4)}"
    clone = pickle.loads(pickle.dumps(spec))
    assert (clone.scenario, clone.overrides, clone.samples_per_point) == (spec.scenario, spec.overrides, 3)
    same = dsweep.make_spec({"scenario": "ch3-sim", "samples_per_point": 3, "master_seed": 11,
                             "overrides": ["dwell.V_T=0.0002"], "duration_s": 4,
                             "grid": ["disturbance.scale=1,2.5"]})
    assert _dwell.sweep.format_header(same) == _dwell.sweep.format_header(spec)


def test_local_tables_are_identical_for_any_thread_count(local_table):
    assert dsweep.sweep(SPEC, jobs=2).table == local_table
    assert dsweep.sweep(SPEC, jobs=5).table == local_table
    lines = local_table.splitlines()
    assert lines[0].startswith("index,seed,grid_point,disturbance.scale,excursions,cycles,violations,")
    assert [line.split(",")[0] for line in lines[1:]] == [str(i) for i in range(6)]
    assert [line.split(",")[3] for line in lines[1:]] == ["1"] * 3 + ["2.5"] * 3


def test_local_table_equals_the_cpp_engine_with_one_and_two_jobs(local_table, tmp_path):
    spec = dsweep.make_spec(SPEC)
    for jobs in (1, 2):
        directory = tmp_path / f"jobs{jobs}"
        report = _dwell.sweep.run_sweep(spec, str(directory), jobs=jobs)
        assert report.total == 6 and report.computed == 6
        assert (directory / "results.csv").read_text() == local_table
    # SweepResult.summary() has summary.csv's columns, in order, and its values.
    header, *points = (directory / "summary.csv").read_text().splitlines()
    summary = dsweep.SweepResult(spec, list(enumerate(local_table.splitlines()[1:]))).summary()
    assert list(summary[0]) == ["grid_point", "grid_values"] + header.split(",")[2:]
    assert len(points) == len(summary) == 2
    for p, line in zip(summary, points):
        cells = line.split(",")
        assert cells[:2] == [str(p["grid_point"]), p["grid_values"][0]]
        assert cells[2:] == [format(v, ".12g") if isinstance(v, float) else str(v) for v in list(p.values())[2:]]


def test_local_table_equals_dwell_sweep_on_the_command_line(local_table, tmp_path):
    binary = find_binary()
    if binary is None:
        pytest.skip("no dwell binary in this build tree (and DWELL_BINARY unset)")
    for jobs in ("1", "2"):
        out = tmp_path / f"cli{jobs}"
        done = subprocess.run([str(binary), "sweep", *CLI_ARGS, "--jobs", jobs, "-o", str(out), "-q"],
                              capture_output=True, text=True, check=False)
        assert done.returncode == 0, done.stderr
        assert (out / "results.csv").read_bytes() == local_table.encode()


# Debian 12's distributed 2022.12 with its tornado 6.2 warns on every cluster start.
@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
@pytest.mark.parametrize("processes", [True, False], ids=["processes", "threads"])
def test_dask_local_cluster_with_two_workers_gives_the_same_table(local_table, processes):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=processes, dashboard_address=None,
                                  silence_logs=40) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        result = dsweep.sweep(SPEC, client=client)
        workers = client.run(lambda: __import__("_dwell").__file__)
        assert len(workers) == 2
    assert result.table == local_table


def test_result_table_tools(local_table, tmp_path):
    pd = pytest.importorskip("pandas")
    result = dsweep.sweep(SPEC, jobs=2)
    frame = result.to_pandas()
    assert isinstance(frame, pd.DataFrame) and len(frame) == 6
    assert list(frame.columns) == local_table.splitlines()[0].split(",")
    assert [r.index for r in result.rows] == list(range(6))
    assert [r.format() for r in result.rows] == local_table.splitlines()[1:]
    assert pickle.loads(pickle.dumps(result.rows[4])).format() == result.rows[4].format()
    summary = result.summary()
    assert [p["grid_values"] for p in summary] == [["1"], ["2.5"]] and all(p["samples"] == 3 for p in summary)
    path = result.write(tmp_path / "results.csv")
    assert Path(path).read_text() == local_table
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.csv"]  # no temporary left behind


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_table_gets_the_umask_mode_not_mkstemps(local_table, tmp_path, umask):
    result = dsweep.SweepResult(dsweep.make_spec(SPEC), list(enumerate(local_table.splitlines()[1:])))
    old = os.umask(umask)
    try:
        path = Path(result.write(tmp_path / "results.csv"))
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
    assert path.read_text() == local_table


def test_bad_specs_raise_in_the_caller():
    with pytest.raises(_dwell.InvalidParameter, match="estimator.gain = -1; expected > 0"):
        dsweep.sweep(dict(SPEC, overrides={"estimator.gain": -1}))
    with pytest.raises(ValueError, match="seed"):
        dsweep.sweep(dict(SPEC, overrides=["seed=3"]))
    with pytest.raises(ValueError, match="no such built-in scenario"):
        dsweep.sweep(dict(SPEC, scenario="no-such"))
    with pytest.raises(ValueError, match="disturbance.scale"):
        dsweep.sweep(dict(SPEC, grid={"disturbance.scale": ["-1"]}))
    with pytest.raises(TypeError, match="unknown key"):
        dsweep.make_spec(dict(SPEC, sample=3))
    with pytest.raises(_dwell.InvalidParameter, match=r"^sweep: samples = 0; expected an integer >= 1$"):
        dsweep.make_spec(dict(SPEC, samples=0))
    for seed in (-1, 2**64, np.int64(-3), 1.0, True):
        with pytest.raises(_dwell.InvalidParameter, match=r"^sweep: seed = .*; expected an integer in 0\.\.2\*\*64-1$"):
            dsweep.make_spec(dict(SPEC, seed=seed))
    spec = dsweep.make_spec(dict(SPEC, seed=np.uint64(2**64 - 1), samples=np.int32(2)))
    assert spec.master_seed == 2**64 - 1 and spec.samples_per_point == 2
    with pytest.raises(ValueError, match="jobs"):
        dsweep.sweep(SPEC, jobs=0)


def test_a_client_a_grid_string_and_a_missing_sample_count_are_refused():
    # Before: AttributeError ('str' object has no attribute 'map'), one axis per character, and 1 sample.
    with pytest.raises(TypeError, match=r"^sweep: client = 'x'; expected a distributed.Client"):
        dsweep.sweep(SPEC, client="x")
    with pytest.raises(TypeError, match=r"grid = 'disturbance.scale=1,2'; expected .*wrap a single axis in a list"):
        dsweep.make_spec(dict(SPEC, grid="disturbance.scale=1,2"))
    assert len(dsweep.make_spec(dict(SPEC, grid=["disturbance.scale=1,2"])).grid) == 1
    with pytest.raises(_dwell.InvalidParameter, match=r"^sweep: samples is required"):
        dsweep.make_spec({"scenario": "ch3-sim"})
    with pytest.raises(_dwell.InvalidParameter, match=r"^sweep: samples is required"):
        dsweep.sweep({"scenario": "ch4-reset", "duration_s": 1})
    with pytest.raises(IndexError):
        _dwell.sweep.run_sample(dsweep.make_spec(SPEC), 6)


def test_diverged_samples_are_rows_listed_warned_about_and_left_out_of_the_summary():
    spec = {"scenario": "ch4-reset", "samples": 2, "duration_s": 20, "grid": {"disturbance.bound": ["0.05", "1e300"]}}
    with pytest.warns(RuntimeWarning, match="2 of 4 samples diverged"):
        result = dsweep.sweep(spec, jobs=2)
    assert result.diverged == [2, 3]
    assert [row.diverged for row in result.rows] == [0, 0, 1, 1]
    summary = result.summary()
    assert [p["diverged_samples"] for p in summary] == [0, 2]
    assert result.table.splitlines()[0].endswith(",diverged")


def test_samples_whose_base_limited_the_commands_are_listed_warned_about_and_counted():
    spec = {"scenario": "ch2-certified", "samples": 2, "duration_s": 6,
            "grid": {"plant.max_linear_mps": ["0.5", "0.8"]}}
    with pytest.warns(RuntimeWarning, match="2 of 4 samples had commands limited by the base"):
        result = dsweep.sweep(spec, jobs=2)
    assert result.limited == [0, 1]
    assert all(row.limited_ticks > 0 for row in result.rows[:2])
    assert [row.limited_ticks for row in result.rows[2:]] == [0, 0]
    summary = result.summary()
    assert [p["limited_samples"] for p in summary] == [2, 0]
    assert [p["samples_with_violations"] for p in summary] == [0, 0]  # clean by violations alone
    assert "limited_ticks" in result.table.splitlines()[0].split(",")


def test_samples_that_never_left_F_are_listed_warned_about_and_counted():
    # ch3-sim's first minimum dwell (from t = 0) is 1.6 s: in 1 s no excursion begins, in 5 s one does.
    spec = {"scenario": "ch3-sim", "samples": 2, "grid": {"duration_s": ["1", "5"]}}
    with pytest.warns(RuntimeWarning, match="2 of 4 samples never left F"):
        result = dsweep.sweep(spec, jobs=2)
    assert result.no_excursion == [0, 1]
    assert [row.excursions for row in result.rows[:2]] == [0, 0]
    assert all(row.excursions >= 1 for row in result.rows[2:])
    summary = result.summary()
    assert [p["no_excursion_samples"] for p in summary] == [2, 0]
    assert [p["samples_with_violations"] for p in summary] == [0, 0]  # clean by violations alone
    assert result.table.splitlines()[0].split(",")[4] == "excursions"


def test_ctrl_c_during_a_local_sweep_stops_its_samples_and_raises_keyboard_interrupt():
    # Each sample is 1e4 s of ch3-sim (1e7 ticks, many seconds); before, Ctrl-C waited for every sample.
    spec = {"scenario": "ch3-sim", "samples": 6, "duration_s": 1e4}
    for jobs in (1, 2):
        threads = threading.active_count()
        with pytest.raises(KeyboardInterrupt), sigint_after(0.5) as timing:
            dsweep.sweep(spec, jobs=jobs)
        assert 0.4 < timing["elapsed_s"] < 5.0, jobs
        assert threading.active_count() == threads  # the pool's threads ended: no sample runs on


def test_ctrl_c_during_run_sweep_writes_no_results_and_keeps_the_journal(tmp_path):
    spec = dsweep.make_spec({"scenario": "ch3-sim", "samples": 4, "duration_s": 1e4})
    directory = tmp_path / "sweep"
    with pytest.raises(KeyboardInterrupt), sigint_after(0.5) as timing:
        _dwell.sweep.run_sweep(spec, str(directory), 2)
    assert timing["elapsed_s"] < 5.0
    assert not (directory / "results.csv").exists() and not (directory / "summary.json").exists()
    assert (directory / "results.partial.csv").read_text().splitlines() == [_dwell.sweep.format_header(spec)]


def test_a_cancelled_run_sweep_starts_no_further_sample_and_resumes_from_those_done(tmp_path):
    spec = dsweep.make_spec({"scenario": "ch3-sim", "samples": 12, "duration_s": 1})
    token = _dwell.sim.CancelToken()

    def cancel_after_three(progress):
        if progress.done >= 3:
            token.cancel()

    with pytest.raises(RuntimeError, match=r"^sweep: cancelled with 3 of 12 samples done"):
        _dwell.sweep.run_sweep(spec, str(tmp_path / "a"), 1, on_progress=cancel_after_three, cancel=token)
    assert not (tmp_path / "a" / "results.csv").exists()
    report = _dwell.sweep.run_sweep(spec, str(tmp_path / "a"), 1)
    assert (report.resumed, report.computed) == (3, 9)
    _dwell.sweep.run_sweep(spec, str(tmp_path / "b"), 2)
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()
    with pytest.raises(RuntimeError, match=r"^simulation: cancelled"):
        _dwell.sweep.run_sample(spec, 0, token)


def test_a_sweep_too_large_for_memory_raises_in_the_caller():
    with pytest.raises(_dwell.InvalidParameter, match="duration_s"):
        dsweep.sweep({"scenario": "ch4-reset", "samples": 1, "duration_s": 1e308})
