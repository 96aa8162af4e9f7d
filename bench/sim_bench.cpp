// Throughput of the whole sampled-data closed loop (sim::Simulate through
// scenario::RunScenario) on every built-in scenario: simulated seconds per
// wall-clock second ("sim_s_per_s") and control ticks per wall-clock second.
//
// One iteration is one complete run, as `dwell run <name>` does it minus the
// run directory: supervisor construction, the per-tick loop (plant by
// Dormand-Prince 5(4) with dense output, or by RK4 at the control period in
// `ch3_sim_rk4` (the numpy baseline's integrator), crossing localisation, sensor,
// disturbance, Supervisor::Step, metrics, the recorded time series) and the
// cycle analysis at the end. The scenario is parsed once, outside the timed
// loop. Wall time (UseRealTime): on a shared machine the CPU column is the
// steadier of the two, and both are printed.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "dwell/scenario/scenario.hpp"

namespace dwell::scenario {
namespace {

void BM_RunScenario(benchmark::State& state, const std::string& name, const std::vector<std::string>& overrides) {
  const Scenario scenario = LoadScenario(name, overrides);
  double simulated_s = 0.0;
  double ticks = 0.0;
  int cycles = 0;
  for (auto _ : state) {
    sim::SimulationResult result = RunScenario(scenario);
    benchmark::DoNotOptimize(result.metrics.ticks);  // an integer: see theory_bench.cpp's Ripple
    simulated_s += result.metrics.simulated_s;
    ticks += static_cast<double>(result.metrics.ticks);
    cycles = result.metrics.cycles;
    benchmark::ClobberMemory();
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["ticks_per_s"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
  // Reciprocal of the tick rate: mean wall time per control tick, whole loop included.
  state.counters["s_per_tick"] =
      benchmark::Counter(ticks, static_cast<benchmark::Counter::Flags>(benchmark::Counter::kIsRate |
                                                                       benchmark::Counter::kInvert));
  state.counters["cycles"] = cycles;
  state.SetLabel(overrides.empty() ? name : name + " " + overrides.front());
}

using Overrides = std::vector<std::string>;
BENCHMARK_CAPTURE(BM_RunScenario, ch3_sim, std::string("ch3-sim"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunScenario, ch3_sim_rk4, std::string("ch3-sim"), Overrides{"timing.plant_integrator=rk4"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunScenario, ch3_quadcopter, std::string("ch3-quadcopter"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunScenario, ch4_observer, std::string("ch4-observer"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunScenario, ch4_reset, std::string("ch4-reset"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Chapter 2 at 1 kHz (issue 12: >= 1000 simulated s per s, read against ch3-sim of the same run)
// and at ch2-sim's 10 kHz; chapter 5's learning relay at 100 Hz (issue 13).
BENCHMARK_CAPTURE(BM_RunScenario, ch2_certified, std::string("ch2-certified"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunScenario, ch2_sim, std::string("ch2-sim"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RunScenario, ch5_relay_learning, std::string("ch5-relay-learning"), Overrides{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace dwell::scenario
