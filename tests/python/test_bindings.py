"""The compiled bindings (`_dwell`) and the `dwell` Python API over them.

Skipped when `_dwell` is not built / not importable. Run with
PYTHONPATH=python:<build>/python (the build's `python/` directory holds
`_dwell.*.so`). Comparisons with the command line use the `dwell` binary of
the same build tree (or DWELL_BINARY); they are skipped without one.
"""

from __future__ import annotations

import json
import math
import os
import pickle
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import find_binary, sigint_after

_dwell = pytest.importorskip("_dwell")
api = pytest.importorskip("dwell._api")

theory = _dwell.theory




def run_cli(*args: str) -> subprocess.CompletedProcess:
    binary = find_binary()
    if binary is None:
        pytest.skip("no dwell binary in this build tree (and DWELL_BINARY unset)")
    return subprocess.run([str(binary), *args], capture_output=True, text=True, check=False)


# ---------------------------------------------------------------------------
# Module layout, converters, enums
# ---------------------------------------------------------------------------


def test_module_mirrors_the_layers_and_submodules_import():
    import importlib

    for layer in ("theory", "models", "regions", "learning", "estimation", "control", "planning", "supervisor",
                  "sim", "scenario", "sweep"):
        assert importlib.import_module(f"_dwell.{layer}") is getattr(_dwell, layer)
        if layer != "sweep":  # dwell.sweep is the function (dwell._sweep), _dwell.sweep the bindings
            assert getattr(api, layer) is getattr(_dwell, layer)
    assert _dwell.MAX_STATE_DIM == 6
    assert issubclass(_dwell.InvalidParameter, ValueError)
    import dwell  # forwards exactly dwell._api.__all__

    assert all(getattr(dwell, name) is getattr(api, name) for name in api.__all__)
    assert not hasattr(dwell, "yaml_value") and not hasattr(dwell, "np") and not hasattr(dwell, "_dwell")


def test_vectors_and_matrices_round_trip_as_float64_arrays():
    drift = _dwell.models.LinearDrift([[0.5, 0.0], [0.0, 0.5]])
    assert isinstance(drift.A, np.ndarray) and drift.A.dtype == np.float64 and drift.A.shape == (2, 2)
    f = drift.evaluate([1, 2])  # list of ints accepted
    assert isinstance(f, np.ndarray) and f.shape == (2,)
    np.testing.assert_array_equal(f, [0.5, 1.0])
    np.testing.assert_array_equal(drift.evaluate(np.array([1.0, 2.0], dtype=np.float32)), [0.5, 1.0])
    with pytest.raises(ValueError, match="at most 6 entries"):
        _dwell.models.ZeroDrift(2).evaluate(np.zeros(7))
    with pytest.raises(ValueError, match="x has 3 entries; expected 2"):
        drift.evaluate([1.0, 2.0, 3.0])
    with pytest.raises(TypeError):
        drift.evaluate("not a vector")
    with pytest.raises(TypeError):
        drift.evaluate([[1.0, 2.0]])  # a matrix is not a vector


def test_enums_round_trip_to_their_yaml_text():
    est, plan, sup = _dwell.estimation, _dwell.planning, _dwell.supervisor
    assert est.CorrectionMode("reset") == est.CorrectionMode.reset
    assert str(est.RobustifyingForm.high_gain) == "high_gain"
    assert str(plan.SwitchingPhase.at_cushion) == "at_cushion" and plan.SwitchingPhase("u2").text == "u2"
    assert str(sup.Mode.denied) == "u" and sup.Mode("a") == sup.Mode.feedback
    assert sup.DwellCondition("rem4.2-reset") == sup.DwellCondition.rem42_reset
    assert sup.DwellCondition.thm31.bounds_lyapunov_value and sup.DwellCondition.thm41_reset.uses_reset_map
    # Every condition the parser knows has its Python name (chapter 5's relay and explorer included).
    for text in ("thm2.1", "thm3.1", "rem3.1", "thm4.1", "rem4.1", "rem4.2", "thm4.1-reset", "rem4.2-reset",
                 "thm5.1", "thm5.2", "rem5.1"):
        assert sup.DwellCondition(text).name == text.replace(".", "").replace("-", "_"), text
        assert sup.DwellCondition(text).text == text
    config = est.EstimatorConfig(correction="reset", substeps=2)  # str accepted where the enum is expected
    assert config.correction == est.CorrectionMode.reset and config.substeps == 2
    with pytest.raises(ValueError, match="dwell condition 'thm9.9' is unknown; expected one of: thm2.1, thm3.1"):
        sup.DwellCondition("thm9.9")
    with pytest.raises(ValueError, match="'sliding' is not one of: sliding_mode, high_gain"):
        est.RobustifyingForm("sliding")
    with pytest.raises(TypeError, match="unknown field 'radius'; fields: center_x_m"):
        plan.CirclePathOptions(radius=1.0)


# ---------------------------------------------------------------------------
# Scenarios: load, override, run, results
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ch3_result():
    return api.run("ch3-sim", {"dwell.V_T": 2e-4}, duration_s=5)


def test_builtin_scenarios_are_listed():
    names = api.builtin_scenarios()
    assert names == sorted(names) and {"ch3-sim", "ch4-reset"} <= set(names)
    texts = _dwell.scenario.builtin_scenarios()
    assert texts["ch3-sim"].lstrip().startswith("#") and "name: ch3-sim" in texts["ch3-sim"]


def test_run_builtin_with_overrides_gives_numpy_series(ch3_result):
    r = ch3_result
    n, N = 3, 5001  # duration 5 s at 1 ms, both ends
    assert r.scenario.simulation.duration_s == 5.0
    assert r.scenario.supervisor.dwell.V_T == pytest.approx(2e-4)
    assert r.t.shape == (N,) and r.time is r.t
    np.testing.assert_allclose(r.t[[0, 1, -1]], [0.0, 0.001, 5.0])
    for name in ("x", "x_hat", "x_sigma", "v"):
        assert getattr(r, name).shape == (n, N), name
        assert getattr(r, name).dtype == np.float64
    assert r.states is r.x and r.inputs is r.v
    for name in ("mode", "inside", "phase", "cycle", "e", "e_hat", "e_tilde", "z", "V", "bounded", "bound",
                 "budget_left"):
        assert r.signals[name].shape == (N,), name
        assert getattr(r, name) is r.signals[name]
    assert set(np.unique(r.mode)) == {0.0, 1.0}  # it leaves F (u) and comes back (a)
    # One row per signal: x[i] is column x_i of timeseries.csv.
    np.testing.assert_array_equal(r.x[1], r.values[r.columns.index("x_1")])
    assert r.values.shape == (len(r.columns), N)
    with pytest.raises(AttributeError, match="no attribute or signal 'nope'"):
        _ = r.nope
    with pytest.raises(ValueError):
        r.x[0, 0] = 1.0  # read-only views


def test_to_pandas_has_the_timeseries_columns(ch3_result):
    pd = pytest.importorskip("pandas")
    frame = ch3_result.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    header = ch3_result.timeseries_csv().split("\n", 1)[0].split(",")
    assert list(frame.columns) == header == ch3_result.columns
    assert header[:5] == ["t", "x_0", "x_1", "x_2", "x_hat_0"]
    assert header[-13:] == ["mode", "inside", "phase", "cycle", "e", "e_hat", "e_tilde", "z", "V", "bounded",
                            "bound", "budget_left", "budget_kind"]
    assert frame.shape == (5001, len(header))
    np.testing.assert_array_equal(frame["x_2"].to_numpy(), ch3_result.x[2])


def test_events_table_and_summary(ch3_result):
    events = ch3_result.events
    csv_header = ch3_result.cycles_csv().split("\n", 1)[0].split(",")
    assert list(events) == csv_header
    assert len(events["cycle"]) == len(ch3_result.cycles) >= 1
    assert events["late"].dtype == np.bool_ and events["cycle"].dtype == np.int64
    assert events["planned_max_dwell_s"][0] == ch3_result.cycles[0].planned_max_dwell_s > 0
    frame = ch3_result.events_to_pandas()
    assert list(frame.columns) == csv_header
    summary = ch3_result.summary
    assert summary["scenario"] == "ch3-sim" and summary["condition"] == "thm3.1"
    assert summary["duration_s"] == 5.0 and summary["threshold"] == pytest.approx(2e-4)
    metrics = summary["metrics"]
    assert metrics == ch3_result.metrics
    for key in ("cycles", "mean_max_dwell_s", "mean_min_dwell_s", "mean_min_dwell_after_entry_s", "time_outside_inside_ratio",
                "path_share_of_max_dwell", "peak_e", "rms_e", "peak_over_bound", "violations", "ticks"):
        assert key in metrics, key
    assert metrics["ticks"] == 5001
    assert metrics["cycles"] == ch3_result.cycles.__len__() - sum(1 for c in ch3_result.cycles if c.entry_s < 0)
    assert metrics["excursions"] == len(ch3_result.cycles)  # begun, the unfinished one included


def test_override_forms_are_equivalent():
    base = api.load("ch3-sim", ["dwell.V_T=2e-4", "disturbance.scale=2", "duration_s=5", "seed=3"])
    nested = api.load("ch3-sim", {"dwell": {"V_T": 2e-4}, "disturbance.scale": 2}, seed=3, duration_s=5)
    pairs = api.load("ch3-sim", [("dwell.V_T", 2e-4), ("disturbance", {"scale": 2.0})], seed=3, duration_s=5.0)
    for other in (nested, pairs):
        assert other.simulation.seed == base.simulation.seed == 3
        assert other.simulation.duration_s == base.simulation.duration_s == 5
        assert other.simulation.disturbance.scale == base.simulation.disturbance.scale == 2
        assert other.supervisor.dwell.V_T == base.supervisor.dwell.V_T
    assert api.yaml_value(5.0) == "5" and api.yaml_value(0.5) == "0.5" and api.yaml_value([0, 0.3]) == "[0, 0.3]"
    assert api.yaml_value(True) == "true" and api.yaml_value("sliding_mode") == "sliding_mode"
    again = base.with_overrides({"duration_s": 2})
    assert again.simulation.duration_s == 2 and again.simulation.seed == 3


def test_load_from_a_dict_and_from_yaml_text(tmp_path):
    spec = {
        "name": "tiny", "state_dim": 2, "duration_s": 2, "seed": 4,
        "timing": {"control_period_s": 0.01},
        "plant": {"drift": "zero"},
        "initial": {"x": [0.0, 0.0]},
        "region": {"type": "disc", "radius": 1.0},
        "path": {"type": "circle", "radius": 1.5, "angular_rate": 0.5},
        "controller": {"gain": 0.4},
        "dwell": {"condition": "rem4.2-reset", "e_M": 0.9},
        "disturbance": {"kind": "norm_bounded", "bound": 0.05},
    }
    from_dict = api.load(spec)
    assert from_dict.name == "tiny" and from_dict.dim == 2 and from_dict.source == "<dict>"
    result = from_dict.run()
    assert result.x.shape == (2, 201)
    # The same scenario as YAML text and as a file gives the same bytes.
    from_text = api.parse(from_dict.yaml, source="tiny.yaml")
    assert from_text.run().timeseries_csv() == result.timeseries_csv()
    path = tmp_path / "tiny.yaml"
    path.write_text(from_dict.yaml)
    assert api.run(path).timeseries_csv() == result.timeseries_csv()
    assert api.load(str(path)).source == str(path)
    # numpy values in a dict are fine.
    spec2 = dict(spec, initial={"x": np.array([0.1, 0.0])})
    np.testing.assert_array_equal(api.load(spec2).x0, [0.1, 0.0])


def test_builtin_reloaded_from_its_dict_runs_identically():
    yaml = pytest.importorskip("yaml")
    scenario_ = api.load("ch4-reset", duration_s=10)
    as_dict = yaml.safe_load(scenario_.yaml)
    assert scenario_.to_dict() == as_dict
    assert api.run(as_dict).timeseries_csv() == scenario_.run().timeseries_csv()


def test_scenario_objects_expose_the_building_blocks():
    s = api.load("ch3-sim")
    assert isinstance(s.region, _dwell.regions.BallRegion) and s.region.radius == 1.0
    assert isinstance(s.path, _dwell.planning.CirclePath) and s.path.options.radius_m == 2.0
    assert isinstance(s.plant, _dwell.models.LinearDrift) and s.plant.lipschitz_constant() == pytest.approx(0.5)
    cfg = s.supervisor
    assert isinstance(cfg, _dwell.supervisor.SupervisorConfig)
    assert cfg.dwell.condition == _dwell.supervisor.DwellCondition.thm31 and cfg.dwell.V_M == 0.2025
    assert isinstance(cfg.trajectory, _dwell.planning.SwitchingTrajectory)
    assert cfg.trajectory.options.partition_weights == [0.0, 0.3, 0.4, 0.3]
    np.testing.assert_array_equal(s.x0, [0.1, 0.2, 0.0])
    assert s.metadata["region"]["geometry"]["radius"] == 1.0
    clone = pickle.loads(pickle.dumps(s))
    assert clone.yaml == s.yaml and clone.name == s.name


def test_write_matches_dwell_run(tmp_path):
    result = api.run("ch4-reset", seed=7, duration_s=5)
    ours = Path(result.write(tmp_path / "py"))
    names = {"timeseries.csv", "cycles.csv", "summary.json", "scenario.yaml"}
    assert {p.name for p in ours.iterdir()} >= names
    assert (ours / "timeseries.csv").read_text() == result.timeseries_csv()
    summary = json.loads((ours / "summary.json").read_text())
    assert summary["metrics"]["ticks"] == result.metrics["ticks"]
    done = run_cli("run", "ch4-reset", "--seed", "7", "--duration", "5", "-o", str(tmp_path / "cli"), "-q")
    assert done.returncode == 0, done.stderr
    for name in sorted(names):
        assert (tmp_path / "cli" / name).read_bytes() == (ours / name).read_bytes(), name


def test_write_replaces_the_whole_directory_and_refuses_one_holding_other_files(tmp_path):
    first = api.run("ch4-reset", seed=1, duration_s=3)
    second = api.run("ch4-reset", seed=2, duration_s=3)
    target = tmp_path / "run"
    first.write(target)
    (target / "figures").mkdir()
    (target / "figures" / "errors.png").write_text("seed 1's figure")
    second.write(target)  # the earlier run's figures go with it
    assert sorted(p.name for p in target.iterdir()) == ["cycles.csv", "scenario.yaml", "summary.json", "timeseries.csv"]
    assert (target / "timeseries.csv").read_text() == second.timeseries_csv()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no staging directory, no lock left
    (target / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match=r"holds notes.txt, which a run does not write"):
        first.write(target)
    assert (target / "timeseries.csv").read_text() == second.timeseries_csv()


def test_a_diverged_run_raises_with_the_partial_result_or_returns_it_unchecked():
    # Before: a Result with all-NaN series, peak |e| 0 and violations 0, and nothing said.
    with pytest.raises(api.DivergedError, match=r"ch4-reset diverged at t = .* is not finite") as caught:
        api.run("ch4-reset", {"disturbance.bound": 1e300}, duration_s=30)
    assert isinstance(caught.value, RuntimeError)
    result = caught.value.result
    assert result.diverged and result.status == "diverged"
    assert result.summary["diverged_signal"] in ("x", "x_hat", "v")
    assert result.t[-1] == pytest.approx(result.summary["diverged_at_s"])
    assert result.t[-1] < 30
    assert "null" not in json.dumps(result.summary)
    assert None not in result.metrics.values()
    unchecked = api.run("ch4-reset", {"disturbance.bound": 1e300}, duration_s=30, check=False)
    assert unchecked.diverged and unchecked.divergence.tick == result.divergence.tick
    assert "diverged" in repr(unchecked)


def test_a_normal_run_says_ok_and_names_its_provenance():
    result = api.run("ch4-reset", duration_s=2)
    assert not result.diverged and result.status == "ok"
    assert result.summary["dwell_version"] == _dwell.__version__
    assert len(result.summary["scenario_sha256"]) == 64
    import hashlib

    assert result.summary["scenario_sha256"] == hashlib.sha256(result.scenario.yaml.encode()).hexdigest()


def test_a_run_too_large_for_memory_raises_invalid_parameter_before_it_starts():
    for duration in (1e308, 5e6):  # too many ticks; too much memory
        with pytest.raises(api.InvalidParameter, match="duration_s"):
            api.run("ch4-reset", duration_s=duration)


# 1e4 s of ch3-sim at 1 kHz: 1e7 ticks, many seconds of computing, far longer than the tests below wait.
LONG_OVERRIDES, LONG_DURATION_S = ["output.record_every=100000"], 1e4


def test_ctrl_c_during_a_run_raises_keyboard_interrupt_at_the_next_tick_polled():
    # Before: SIGINT waited for the whole C++ call, then raised.
    s = api.load("ch3-sim", LONG_OVERRIDES, duration_s=LONG_DURATION_S)
    sup = s.make_supervisor()
    cpp = s.cpp
    for run in (s.run, lambda: _dwell.sim.simulate(cpp.simulation, cpp.plant, cpp.region, sup, cpp.x0, cpp.x_hat0)):
        with pytest.raises(KeyboardInterrupt), sigint_after(0.5) as timing:
            run()
        assert 0.4 < timing["elapsed_s"] < 5.0
    # Afterwards the module runs as before, the same run giving the same bytes.
    short = api.load("ch3-sim", duration_s=2)
    assert short.run().timeseries_csv() == short.run().timeseries_csv()


def test_a_cancel_token_stops_every_run_it_is_given_with_runtime_error():
    token = _dwell.sim.CancelToken()
    assert not token.cancelled
    token.cancel()
    assert token.cancelled
    s = api.load("ch3-sim", duration_s=2).cpp
    with pytest.raises(RuntimeError, match=r"^simulation: cancelled at t = 0\.000000 s$"):  # tick 0 is polled
        _dwell.scenario.run_scenario(s, token)
    with pytest.raises(RuntimeError, match=r"^simulation: cancelled"):
        s.run(cancel=token)
    with pytest.raises(RuntimeError, match=r"^simulation: cancelled"):
        _dwell.sim.simulate(s.simulation, s.plant, s.region, s.make_supervisor(), s.x0, s.x_hat0, cancel=token)
    # Cancelled from another thread while it runs: it stops at a tick boundary after t = 0.
    long = api.load("ch3-sim", LONG_OVERRIDES, duration_s=LONG_DURATION_S).cpp
    token = _dwell.sim.CancelToken()
    timer = threading.Timer(0.3, token.cancel)
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(RuntimeError, match=r"^simulation: cancelled at t = [1-9]"):
            _dwell.scenario.run_scenario(long, token)
    finally:
        timer.join()
    assert time.monotonic() - start < 5.0
    assert _dwell.sim.CANCEL_POLL_TICKS == 1024


# ---------------------------------------------------------------------------
# Theory layer
# ---------------------------------------------------------------------------


def test_theory_functions_give_the_cli_numbers():
    # Remark 4.2, Section 4.6 reset map: (e_M - |e_hat| - |e_tilde|) / d_bar = 0.9 / 0.05.
    assert theory.rem42_max_loss_of_feedback_dwell(0.05, e_M=0.9) == pytest.approx(18.0, abs=1e-12)
    exit_state = theory.Thm41ExitState(e_M=0.9, ehat_norm_at_exit=0.1)
    assert theory.rem42_max_loss_of_feedback_dwell(d_bar=0.05, exit=exit_state) == pytest.approx(16.0)
    # Theorem 3.1 with the Section 3.6 gains (k1 = k2 = 3, c = 0.5).
    rates = theory.thm31_rates_from_gains(3.0, 3.0, 0.5, 0.06)
    assert (rates.lambda_s, rates.lambda_u, rates.drift) == pytest.approx((5.0, 2.0, 0.0018))
    max_out = theory.thm31_max_loss_of_feedback_dwell(2.0, 0.06, 0.2025, 1e-4)
    assert max_out == pytest.approx(0.5 * math.log((0.2025 + 0.0009) / (1e-4 + 0.0009)))
    min_in = theory.thm31_min_feedback_dwell(5.0, 1e-4, 0.2025)
    assert min_in == pytest.approx(-math.log(1e-4 / 0.2025) / 5.0)
    assert theory.max_dwell_affine_growth(0.0, 0.5, 2.0, 1.0) == pytest.approx(2.0)  # Remark 5.1 limit
    assert theory.max_dwell_affine_growth(1.0, 0.0, 2.0, 0.0) == theory.UNBOUNDED
    assert "(3-17)" in theory.thm31_max_loss_of_feedback_dwell.__doc__
    assert "Remark 4.2" in theory.rem42_max_loss_of_feedback_dwell.__doc__

    budget = theory.budget("rem4.2-reset", e_M=0.9, d_bar=0.05)
    assert budget.max_outside_s == pytest.approx(18.0) and budget.min_inside_s == 0.0
    b31 = theory.budget("thm3.1", k1=3, k2=3, c=0.5, d_bar=0.06, V_M=0.2025, V_T=1e-4)
    assert b31.max_outside_s == pytest.approx(theory.thm31_max_loss_of_feedback_dwell(2.0, 0.06, 0.2025, 1e-4))
    assert [c.name for c in theory.budget_conditions()][:2] == ["thm2.1", "thm3.1"]
    as_dict = b31.to_dict()
    assert as_dict["condition"] == "thm3.1" and any(v["name"] == "V_entry" and v["defaulted"] for v in as_dict["inputs"])


def test_budget_matches_dwell_budget_json():
    done = run_cli("budget", "thm3.1", "--k1", "3", "--k2", "3", "--c", "0.5", "--d_bar", "0.06", "--V_M", "0.2025",
                   "--V_T", "1e-4", "--json")
    assert done.returncode == 0, done.stderr
    cli = json.loads(done.stdout)
    ours = theory.budget("thm3.1", k1=3, k2=3, c=0.5, d_bar=0.06, V_M=0.2025, V_T=1e-4)
    assert cli["max_outside_s"] == pytest.approx(ours.max_outside_s, rel=1e-15)
    assert cli["min_inside_s"] == pytest.approx(ours.min_inside_s, rel=1e-15)
    done = run_cli("budget", "rem4.2", "--e_M", "0.9", "--d_bar", "0.05", "--lambda_s", "0.4", "--lambda_etilde", "1",
                   "--ehat_T", "0.1", "--json")
    assert done.returncode == 0, done.stderr
    ours = theory.budget("rem4.2", e_M=0.9, d_bar=0.05, lambda_s=0.4, lambda_etilde=1, ehat_T=0.1)
    assert json.loads(done.stdout)["max_outside_s"] == pytest.approx(ours.max_outside_s, rel=1e-15)


# ---------------------------------------------------------------------------
# Errors: the CLI's messages as ValueError / TypeError
# ---------------------------------------------------------------------------


def test_invalid_scenario_values_raise_invalid_parameter_with_the_cli_message():
    with pytest.raises(_dwell.InvalidParameter) as caught:
        api.load("ch3-sim", {"estimator.gain": -1})
    assert str(caught.value) == "ch3-sim.yaml:29: estimator.gain = -1; expected > 0"
    assert caught.value.parameter == "estimator.gain"
    assert isinstance(caught.value, ValueError)
    done = run_cli("run", "ch3-sim", "--set", "estimator.gain=-1", "-o", os.devnull)
    assert done.returncode == 2 and done.stderr.strip() == f"dwell: error: {caught.value}"


def test_a_duplicate_key_is_an_error_naming_both_lines(tmp_path):
    # Before: the scenario took the first value, to_dict() (a dump read back) the second.
    path = tmp_path / "dup.yaml"
    path.write_text(api.load("ch4-reset").yaml + "duration_s: 99\n")
    with pytest.raises(_dwell.InvalidParameter, match=r"dup\.yaml:\d+: duplicate key duration_s \(lines \d+ and \d+\)"):
        api.load(path)


def test_other_errors_are_value_and_type_errors():
    with pytest.raises(ValueError, match=r"scenario 'no-such': no such built-in scenario or readable file \(built-in: "):
        api.load("no-such")
    with pytest.raises(ValueError, match=r"^ch3-sim\.yaml: unknown key planner\.nope; expected one of: blend, "):
        api.load("ch3-sim", {"planner.nope": 1})
    with pytest.raises(ValueError, match=r"^<dict>:1: missing key state_dim \(a number >= 1\)$"):
        api.load({"name": "x"})
    with pytest.raises(ValueError, match=r"Theorem 3\.1 \(3-17\).*V_M"):
        theory.thm31_max_loss_of_feedback_dwell(2.0, 0.06, -1.0, 0.0)
    with pytest.raises(ValueError, match="rem4.2"):
        theory.budget("rem4.2", e_M=0.9)  # d_bar missing
    with pytest.raises(ValueError, match=r"^unknown condition 'no-such'; expected one of: thm2\.1, thm3\.1, "):
        theory.budget("no-such")
    with pytest.raises(TypeError):
        theory.rem42_max_loss_of_feedback_dwell("0.05", 0.9)
    with pytest.raises(TypeError):
        api.load(42)
    with pytest.raises(TypeError, match="seed must be an int"):
        api.load("ch3-sim", seed=1.5)
    with pytest.raises(ValueError, match="radius"):
        _dwell.regions.BallRegion(2, [0, 1], [0.0, 0.0], -1.0)
    with pytest.raises(ValueError, match="supervisor"):
        _dwell.supervisor.Supervisor(_dwell.supervisor.SupervisorConfig())


# ---------------------------------------------------------------------------
# Building blocks and a supervisor stepped by hand
# ---------------------------------------------------------------------------


def step_like_the_simulator(sup, result, region, ticks):
    """Drives `sup` with the measurements the simulator's sensor took (the recorded true state while it is
    in F; ch3-sim and ch4-reset have a noise-free sensor at the control rate) and returns the commands."""
    period = result.scenario.simulation.control_period_s
    commands, statuses = [], []
    for k in range(ticks):
        t = k * period  # the simulator's t = double(k) * T
        assert t == result.t[k]
        x = result.x[:, k]
        status = sup.step(t, measurement=x if region.contains(x) else None)
        commands.append(status.command)
        statuses.append(status)
    return np.array(commands).T, statuses


@pytest.mark.parametrize("name, overrides, seconds", [
    ("ch3-sim", [], 5.0),
    ("ch4-reset", [], 10.0),
    ("ch5-relay-learning", ["output.record_every=1"], 30.0),  # the learning relay (issue 13), every tick recorded
])
def test_hand_stepped_supervisor_reproduces_the_simulated_commands(name, overrides, seconds):
    result = api.run(name, overrides, duration_s=seconds)
    sup = result.scenario.make_supervisor()  # reset to (0, x_hat0)
    ticks = len(result)
    commands, statuses = step_like_the_simulator(sup, result, result.scenario.region, ticks)
    np.testing.assert_array_equal(commands, result.v)  # bit for bit: the same C++ Step
    np.testing.assert_array_equal(np.array([s.x_hat for s in statuses]).T, result.x_hat)
    np.testing.assert_array_equal([s.budget_left_s for s in statuses], result.budget_left)
    np.testing.assert_array_equal([float(s.mode == _dwell.supervisor.Mode.denied) for s in statuses], result.mode)
    assert any(s.exited for s in statuses) and any(s.excursion_began for s in statuses)
    assert statuses[-1].cycle == sup.status.cycle >= 1


def test_supervisor_from_building_blocks_equals_the_scenarios():
    """ch3-sim's supervisor assembled by hand from models, regions, planning and supervisor objects."""
    m, rg, pl, sv = _dwell.models, _dwell.regions, _dwell.planning, _dwell.supervisor
    s = api.load("ch3-sim", duration_s=4)
    model = m.LinearDrift(3, 0.5)
    region = rg.BallRegion(3, [0, 1], [0.0, 0.0], 1.0)
    path = pl.CirclePath(pl.CirclePathOptions(radius_m=2.0, angular_rate_rad_s=math.pi / 5,
                                              embedding=pl.PlanarEmbedding(dim=3, constant_values=[0, 0, 0])))
    given = s.supervisor
    trajectory = pl.SwitchingTrajectory(region, path, pl.SwitchingTrajectoryOptions(
        cushion_depth_m=2 * math.sqrt(0.2025), partition_weights=[0, 0.3, 0.4, 0.3], blend="smootherstep",
        intermediate_components=[0, 1], min_inside_duration_s=given.trajectory.options.min_inside_duration_s,
        # the hold point inside F by the margin derived from 2 sqrt(V_M), 2 sqrt(V_T) and the cushion
        hold_point="inside", hold_margin_m=pl.derive_hold_margin(0.9, 0.02, 0.9, pl.BlendKind.smootherstep)))
    assert trajectory.options.hold_margin_m == given.trajectory.options.hold_margin_m
    dwell_config = sv.DwellConditionConfig(condition="thm3.1", lipschitz=0.5, d_bar=given.dwell.d_bar,
                                           V_M=0.2025, V_T=1e-4)
    config = sv.SupervisorConfig(model=model, trajectory=trajectory, dwell=dwell_config,
                                 observer=sv.HolonomicObserverConfig(form="sliding_mode", gain=3,
                                                                     d_bar=0.06),
                                 controller=sv.HolonomicControllerConfig(gain=3),
                                 feedback_timeout_s=given.feedback_timeout_s)
    assert config.validate() == ""
    assert config.policy_config().tracking_gain == 3 and config.policy_config().observer_gain == 3
    assert config.policy_config().validate() == ""
    ours = sv.Supervisor(config)
    ours.reset(0.0, s.x_hat0)
    result = s.run()
    commands, _ = step_like_the_simulator(ours, result, region, len(result))
    np.testing.assert_array_equal(commands, result.v)


def test_dwell_policy_matches_the_theory_functions():
    sv = _dwell.supervisor
    policy = sv.DwellPolicy(sv.DwellPolicyConfig(condition="rem4.2-reset", tracking_gain=0.4, d_bar=0.05, e_M=0.9))
    assert policy.max_dwell(sv.ErrorNorms()) == pytest.approx(theory.rem42_max_loss_of_feedback_dwell(0.05, 0.9))
    assert policy.min_dwell(sv.ErrorNorms(e=0.5)) == 0.0
    assert policy.upper_bound() == 0.9
    p31 = sv.DwellPolicy(sv.DwellPolicyConfig(condition="thm3.1", tracking_gain=3, observer_gain=3, lipschitz=0.5,
                                              d_bar=0.06, V_M=0.2025, V_T=1e-4))
    exit_errors = sv.ErrorNorms(e_hat=0.01, e_tilde=0.0)
    assert p31.max_dwell(exit_errors) == pytest.approx(
        theory.thm31_max_loss_of_feedback_dwell(2.0, 0.06, 0.2025, exit_errors.lyapunov_value()))



def test_thm21_policy_reads_the_designs_v1():
    sv = _dwell.supervisor
    config = sv.DwellPolicyConfig(condition="thm2.1", tracking_gain=0.2, second_tracking_gain=0.8, observer_gain=1.2,
                                  lipschitz=0.7, d_bar=0.05, V_M=0.5, V_T=0.005)
    policy = sv.DwellPolicy(config)
    assert sv.DwellCondition("thm2.1") == sv.DwellCondition.thm21
    exit_errors = sv.ErrorNorms(e_hat=3.0, e_tilde=0.02, tracking_lyapunov=0.003)  # V_sigma = 0.003 + 0.0002 (2-32)
    assert exit_errors.design_lyapunov_value() == pytest.approx(0.0032)
    assert policy.bounded_value(exit_errors) == pytest.approx(0.0032)
    dt_u = policy.max_dwell(exit_errors)
    assert dt_u == pytest.approx(theory.thm21_max_loss_of_visibility_dwell(2.4, 0.00125, 0.5, 0.0032))
    assert policy.worst_case_bound(exit_errors, dt_u) == pytest.approx(0.5)
    assert theory.thm21_worst_case_bound(2.4, 0.00125, 0.0032, dt_u) == pytest.approx(0.5)
    config.V_T = 0.5
    assert config.validate() == "V_T = 0.5; expected < V_M = 0.5"


def test_regions_estimator_and_controllers_by_hand():
    rg, est, ctl, m = _dwell.regions, _dwell.estimation, _dwell.control, _dwell.models
    disc = rg.BallRegion(2, [0, 1], [0.0, 0.0], 1.0)
    assert disc.witness([2.0, 0.0]) == pytest.approx(1.0) and disc.contains([0.5, 0.5])
    x_b, x_b_dot = disc.project_to_boundary([2.0, 0.0], [0.0, 1.0])
    np.testing.assert_allclose(x_b, [1.0, 0.0])
    np.testing.assert_allclose(x_b_dot, [0.0, 0.5])
    x_eps, _ = disc.cushion(x_b, depth=0.3)
    np.testing.assert_allclose(x_eps, [0.7, 0.0])
    square = rg.PolygonRegion(2, [0, 1], [[0, 0], [2, 0], [2, 2], [0, 2]])
    assert square.inscribed_ball().radius == pytest.approx(1.0) and square.vertices.shape == (4, 2)
    both = rg.UnionRegion([disc, square])
    assert both.contains([1.9, 1.9]) and both.deepest_member([1.5, 1.5]) == 1
    assert isinstance(both.members[0], rg.BallRegion)
    assert both.witness_lipschitz() == 1.0

    # Membership and shape: every region has the witness, shaped ones add the planning geometry.
    assert all(isinstance(r, rg.ShapedRegion) and isinstance(r, rg.Region) for r in (disc, square, both))
    membership = rg.MembershipUnion([disc, square])
    assert isinstance(membership, rg.Region) and not isinstance(membership, rg.ShapedRegion)
    assert not hasattr(membership, "cushion")
    assert membership.contains([1.9, 1.9]) and membership.deepest_member([1.5, 1.5]) == 1
    assert membership.witness([3.0, 1.0]) == pytest.approx(both.witness([3.0, 1.0]))
    assert isinstance(membership.members[1], rg.PolygonRegion)
    with pytest.raises(_dwell.InvalidParameter, match=r"UnionRegion: members\[1\] = union of .*shaped region") as error:
        rg.UnionRegion([disc, membership])
    assert error.value.parameter == "members[1]"
    with pytest.raises(TypeError):  # a switching trajectory needs x_b and the cushion
        _dwell.planning.SwitchingTrajectory(membership, _dwell.planning.CirclePath(_dwell.planning.CirclePathOptions()))

    # Observer tick (3-5) with v_r = k2 e_tilde + d_bar sgn(e_tilde) (3-6), against the update law.
    model = m.ZeroDrift(2)
    term = est.RobustifyingTerm.sliding_mode(2, 3.0, 0.06)
    np.testing.assert_allclose(term.compute([0.1, -0.2]), [0.3 + 0.06, -0.6 - 0.06])
    estimator = est.Estimator(model, est.EstimatorConfig(substeps=1), term)
    state = estimator.make_state(0.0, [0.0, 0.0])
    status = estimator.correct(state, 0.0, [0.1, -0.2])
    assert status.ok() and state.mode == est.FeedbackMode.available and state.entered_feedback
    np.testing.assert_allclose(state.v_r, term.compute([0.1, -0.2]))
    # (3-10) cancels the observer's v_r: v = x_bar_d' - f(x_hat) - k1 e1 - v_r.
    controller = ctl.HolonomicTrackingController(model, 2.0)
    v = controller.compute(0.0, state.x_hat, [1.0, 0.0], [0.0, 0.5], v_r=state.v_r)
    np.testing.assert_allclose(v, [0.0, 0.5] - 2.0 * (state.x_hat - [1.0, 0.0]) - state.v_r)
    estimator.propagate(state, 0.01, v)
    x_hat, e_tilde, v_r = est.observer_update(model, term, 0.0, 0.01, [0.1, -0.2], v, 1, [0.0, 0.0])
    np.testing.assert_array_equal(state.x_hat, x_hat)
    # Reset-map design and the chapter-4 controller (4-17) with a Python drift.
    drift = m.FunctionDrift(2, lambda x, t: -0.5 * np.asarray(x), 0.5, "f = -x/2")
    np.testing.assert_allclose(drift.evaluate([1.0, 2.0]), [-0.5, -1.0])
    reset = est.Estimator(drift, est.EstimatorConfig(correction="reset"))
    st = reset.make_state(0.0, [0.0, 0.0])
    reset.step(st, 0.0, 0.1, [0.0, 0.0], measured_state=[0.3, 0.4])
    assert st.reset_applied
    g = ctl.GeneralizedTrackingController(drift, 0.4, 0.05, 0.02)
    v4 = g.compute(0.0, [0.3, 0.4], [0.0, 0.0], [0.0, 0.0])
    np.testing.assert_allclose(v4, -(0.4 + 0.05 ** 2 / 0.02) * np.array([0.3, 0.4]) + 0.5 * np.array([0.3, 0.4]))
    with pytest.raises(ValueError):
        est.Estimator(m.LinearDrift(2, 5.0), est.EstimatorConfig(), est.RobustifyingTerm.sliding_mode(2, 1.0, 0.0))


def test_switching_trajectory_by_hand():
    rg, pl = _dwell.regions, _dwell.planning
    circle = pl.CirclePath(pl.CirclePathOptions(radius_m=2.0))
    traj = pl.SwitchingTrajectory(rg.BallRegion(2, [0, 1], [0, 0], 1.0), circle,
                                  pl.SwitchingTrajectoryOptions(cushion_depth_m=0.5))
    schedule = traj.make_schedule()
    assert traj.begin_inside(0.0, 1.0, schedule) == pl.ScheduleStatus.ok
    assert traj.begin_excursion(1.0, 10.0, schedule) == pl.ScheduleStatus.ok
    assert schedule.partition_bounds_s == pytest.approx([1.0, 1.0, 4.0, 8.0, 11.0])
    sample, x_sigma, _ = traj.evaluate(5.0, schedule)
    assert sample.phase == pl.SwitchingPhase.u2
    g, _ = circle.evaluate(5.0)
    np.testing.assert_allclose(x_sigma, g)
    points = traj.evaluate_reference_points(5.0)
    assert np.linalg.norm(points.x_b) == pytest.approx(1.0) and np.linalg.norm(points.x_eps) == pytest.approx(0.5)
    assert traj.begin_excursion(2.0, -1.0, schedule) == pl.ScheduleStatus.invalid_duration
    polyline = pl.PolylinePath(pl.PolylinePathOptions(waypoints=[[0, 0], [1, 0]], speed_mps=0.5))
    assert polyline.length_m == 1.0
    np.testing.assert_allclose(polyline.evaluate(1.0)[0], [0.5, 0.0])


def test_plant_integrator_is_a_scenario_option_and_a_settings_field():
    s = api.load("ch3-sim", {"timing.plant_integrator": "rk4", "duration_s": 2})
    plant = s.simulation.plant
    assert plant.method == _dwell.sim.PlantMethod.runge_kutta4 and plant.substeps == 1
    assert api.load("ch3-sim").simulation.plant.method == _dwell.sim.PlantMethod.dormand_prince
    r_rk4 = api.run(s)
    r_dp5 = api.run("ch3-sim", {"duration_s": 2})
    # Same sampled-data loop, two integrators of a plant that is smooth within a tick.
    np.testing.assert_allclose(r_rk4.x, r_dp5.x, rtol=0, atol=1e-12)  # measured: 1.3e-14
    settings = _dwell.sim.PlantSettings(method=_dwell.sim.PlantMethod.runge_kutta4, substeps=4)
    assert settings.substeps == 4 and "runge_kutta4" in repr(settings)
    with pytest.raises(_dwell.InvalidParameter, match="timing.plant_integrator = euler; expected one of: dopri5, rk4"):
        api.load("ch3-sim", {"timing.plant_integrator": "euler"})


def test_config_attributes_are_the_described_fields():
    # SensorConfig, OdometryConfig, PlantSettings and SwitchingTrajectoryOptions
    # get their attributes from the structs' Serialize (docs/SCENARIOS.md lists the same fields).
    sim, planning = _dwell.sim, _dwell.planning
    sensor = sim.SensorConfig(noise_std=0.02)
    assert sensor.noise_std == 0.02 and sensor.dropout_probability == 0.0
    assert repr(sensor) == "SensorConfig(period_s=0.0, noise_std=0.02, dropout_probability=0.0)"
    assert "chance that a sample inside F is lost" in sim.SensorConfig.dropout_probability.__doc__
    assert "scenario key plant_integrator" in sim.PlantSettings.method.__doc__
    settings = sim.PlantSettings(method=sim.PlantMethod.runge_kutta4, samples_per_step=3)
    assert settings.samples_per_step == 3 and settings.method == sim.PlantMethod.runge_kutta4
    options = planning.SwitchingTrajectoryOptions(partition_weights=[0.1, 0.3, 0.3, 0.3])
    assert options.partition_weights == [0.1, 0.3, 0.3, 0.3]
    assert options.min_inside_duration_s == 0.01  # the library's default (a scenario starts from 0.05)
    with pytest.raises(TypeError, match="unknown field 'weights'; fields: partition_weights, blend"):
        planning.SwitchingTrajectoryOptions(weights=[0, 0.3, 0.4, 0.3])
    odometry = sim.OdometryConfig(enabled=True)
    odometry.noise_std = 0.5
    assert odometry.enabled and odometry.noise_std == 0.5


def test_a_relay_run_returns_its_learning_signals():
    """Issue 13: dwell.run of the relay returns ‖Ŵ‖_F, λ_min of the stack and the budgets per recorded tick,
    named as summary.json's design_values; a holonomic run has none of them."""
    result = api.run("ch5-relay-learning", duration_s=30)
    names = result.summary["design_values"]
    assert result.columns[-len(names):] == names
    w_hat, lam, excited = result.W_hat_norm, result.lambda_min, result.excited
    assert len(w_hat) == len(result.t)
    bound = result.summary["learning"]["weight_bound"]
    assert np.all(w_hat <= bound * (1 + 1e-9))  # the projection keeps ‖Ŵ‖_F <= W̄ (5-29)
    assert np.all(np.diff(lam) >= -1e-12)  # λ_min never decreases under replacement
    assert excited[0] == 0 and excited[-1] == 1  # T is reached within 30 s, and latched
    assert np.all(np.diff(excited) >= 0)
    assert result.budget_in_F_s[-1] > result.budget_in_F_s[0]  # the budgets grow as it learns
    other = api.run("ch4-reset", duration_s=2)
    assert not any(name in other.columns for name in names)
