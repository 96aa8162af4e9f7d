// Latency of one control tick, Supervisor::Step, for the designs of ch3-sim,
// ch4-observer, ch2-certified (the unicycle) and ch5-relay-learning (the
// learning relay), and the heap allocations made while stepping
// (the real-time contract of DESIGN.md: Step never allocates; target well
// under 1 us per tick).
//
// The inputs are a recorded closed loop, not made-up numbers: the true state
// x_k of every tick of one RunScenario() of the scenario (its time series).
// Three input streams over that recording:
//   measured    a measurement of x_k at every tick (feedback always available:
//               observer (3-5)-(3-6) / (4-18)-(4-19) correction, threshold check)
//   unmeasured  no measurement at any tick (predictor (3-7) / (4-18) p = u)
//   replay      a measurement iff x_k is in F, as the simulator's sensor does
//               it: the supervisor then reproduces the simulated run tick for
//               tick (entries, minimum and maximum dwell, excursions)
// At the end of the recording the supervisor is Reset() and the recording
// starts again (once per 12 001 or 30 001 ticks; included in the time).
//
// Allocations: counted with the tests' counter (tests/support/allocation_counter.hpp:
// operator new / delete and, on glibc, malloc / calloc / realloc / memalign, since
// Eigen's dynamic storage uses malloc). Counting is armed only inside the timed
// loop, and what the Reset() between two passes of the recording allocates (the
// relay builds a fresh learner state) is left out: the counter "allocs" is the
// total over all Step() calls and must be 0. Not
// available under AddressSanitizer (reported as -1).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "dwell/scenario/scenario.hpp"
#include "dwell/supervisor/supervisor.hpp"
#include "allocation_counter.hpp"  // tests/support, on this target's include path

namespace dwell::supervisor {
namespace {

/// One scenario's supervisor configuration and a recorded closed loop.
struct Recording {
  scenario::Scenario scenario;
  std::vector<Measurement> states;    ///< x_k of every tick, time-stamped t_k
  std::vector<unsigned char> inside;  ///< x_k ∈ F (what the simulator's sensor tests)
};

Recording Record(const std::string& name) {
  Recording r{scenario::LoadScenario(name), {}, {}};
  const sim::SimulationResult run = scenario::RunScenario(r.scenario);
  const sim::Table& table = run.series;
  const std::size_t columns = table.columns.size();
  std::size_t x0 = 0;
  while (x0 < columns && table.columns[x0] != "x_0") ++x0;
  const int n = r.scenario.dim;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const double* values = &table.values[row * columns];
    Measurement m;
    m.time_s = values[0];
    m.state.resize(n);
    for (int i = 0; i < n; ++i) m.state[i] = values[x0 + static_cast<std::size_t>(i)];
    r.inside.push_back(static_cast<unsigned char>(r.scenario.region->Contains(m.state)));
    r.states.push_back(m);
  }
  return r;
}

/// The recording of a built-in scenario, made once.
const Recording& Get(const std::string& name) {
  static std::map<std::string, Recording> recordings;
  auto it = recordings.find(name);
  if (it == recordings.end()) it = recordings.emplace(name, Record(name)).first;
  return it->second;
}

double PerIteration(const benchmark::State& state, double total) {
  return total / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
}

void Finish(benchmark::State& state, const std::string& name, long allocations) {
  state.counters["allocs"] = static_cast<double>(allocations);
  state.SetLabel(allocations > 0 ? name + " HEAP-ALLOCATES" : name);
}

/// One benchmark iteration = one Supervisor::Step on the next tick of the
/// recording. `measure_all`: a measurement at every tick (observer ticks
/// only); otherwise a measurement iff x_k ∈ F (the replay).
void BM_SupervisorStep(benchmark::State& state, const std::string& name, bool measure_all) {
  const Recording& rec = Get(name);
  Supervisor supervisor = scenario::MakeSupervisor(rec.scenario);  // the scenario's own design
  const std::size_t length = rec.states.size();
  Vec command = Vec::Zero(supervisor.input_dim());
  supervisor.Reset(0.0, rec.scenario.x_hat0);
  std::size_t k = 0;
  double measured = 0.0, excursions = 0.0;
  long allocations = -1;
  long in_resets = 0;  // Reset may allocate (a relay's fresh learner state); Step must not
  {
    dwell::testing::AllocationCounter counter;
    for (auto _ : state) {
      if (k == length) {
        k = 0;
        const long before = counter.count();
        supervisor.Reset(0.0, rec.scenario.x_hat0);
        in_resets += counter.count() - before;
      }
      const Measurement& x = rec.states[k];
      const bool measure = measure_all || rec.inside[k] != 0;
      const Status& s = supervisor.Step(x.time_s, measure ? &x : nullptr, nullptr, command);
      benchmark::DoNotOptimize(command.data());
      benchmark::DoNotOptimize(s.budget_left_s);
      measured += measure ? 1.0 : 0.0;
      excursions += s.excursion_began ? 1.0 : 0.0;
      ++k;
    }
    if (kAllocationCountingAvailable) allocations = counter.count() - in_resets;
  }
  state.counters["measured_share"] = PerIteration(state, measured);
  // Excursions begun per 1000 ticks: shows the planner went round its cycle.
  state.counters["excursions_per_1k"] = 1000.0 * PerIteration(state, excursions);
  Finish(state, name, allocations);
}

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), in s: unlike the
/// wall clock it does not count the time other processes held the core.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// One benchmark iteration = the whole recording replayed (a measurement iff
/// x_k ∈ F). Each run of consecutive measured (unmeasured) ticks is timed at
/// its ends (about 20 runs per recording, so the clocks' own cost is spread
/// over ~1000 ticks) and reported per tick, in s: "measured_tick" (mode a:
/// observer correction, threshold / minimum dwell) and "unmeasured_tick"
/// (mode u: predictor, worst-case bound, budget left), on the thread's CPU
/// clock; "*_wall" the same on steady_clock.
void BM_SupervisorStepByKind(benchmark::State& state, const std::string& name) {
  using Clock = std::chrono::steady_clock;
  const Recording& rec = Get(name);
  Supervisor supervisor = scenario::MakeSupervisor(rec.scenario);  // the scenario's own design
  const std::size_t length = rec.states.size();
  Vec command = Vec::Zero(supervisor.input_dim());
  std::chrono::duration<double> wall_measured{0.0}, wall_unmeasured{0.0};
  double cpu_measured = 0.0, cpu_unmeasured = 0.0;
  double measured_ticks = 0.0, unmeasured_ticks = 0.0;
  long allocations = -1;
  long in_resets = 0;  // Reset may allocate (a relay's fresh learner state); Step must not
  {
    dwell::testing::AllocationCounter counter;
    for (auto _ : state) {
      const long before = counter.count();
      supervisor.Reset(0.0, rec.scenario.x_hat0);
      in_resets += counter.count() - before;
      std::size_t k = 0;
      while (k < length) {
        const bool measure = rec.inside[k] != 0;
        std::size_t end = k;
        while (end < length && (rec.inside[end] != 0) == measure) ++end;
        const double ticks = static_cast<double>(end - k);
        const Clock::time_point begin = Clock::now();
        const double cpu_begin = ThreadCpuSeconds();
        for (; k < end; ++k) {
          const Measurement& x = rec.states[k];
          const Status& s = supervisor.Step(x.time_s, measure ? &x : nullptr, nullptr, command);
          benchmark::DoNotOptimize(command.data());
          benchmark::DoNotOptimize(s.budget_left_s);
        }
        (measure ? cpu_measured : cpu_unmeasured) += ThreadCpuSeconds() - cpu_begin;
        (measure ? wall_measured : wall_unmeasured) += Clock::now() - begin;
        (measure ? measured_ticks : unmeasured_ticks) += ticks;
      }
    }
    if (kAllocationCountingAvailable) allocations = counter.count() - in_resets;
  }
  const auto per = [](double total, double ticks) { return ticks > 0.0 ? total / ticks : 0.0; };
  state.counters["measured_tick"] = per(cpu_measured, measured_ticks);
  state.counters["unmeasured_tick"] = per(cpu_unmeasured, unmeasured_ticks);
  state.counters["measured_tick_wall"] = per(wall_measured.count(), measured_ticks);
  state.counters["unmeasured_tick_wall"] = per(wall_unmeasured.count(), unmeasured_ticks);
  state.counters["measured_share"] = measured_ticks / std::max(1.0, measured_ticks + unmeasured_ticks);
  Finish(state, name, allocations);
}

BENCHMARK_CAPTURE(BM_SupervisorStep, ch3_sim_replay, std::string("ch3-sim"), false);
BENCHMARK_CAPTURE(BM_SupervisorStep, ch3_sim_measured_every_tick, std::string("ch3-sim"), true);
BENCHMARK_CAPTURE(BM_SupervisorStepByKind, ch3_sim, std::string("ch3-sim"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SupervisorStep, ch4_observer_replay, std::string("ch4-observer"), false);
BENCHMARK_CAPTURE(BM_SupervisorStep, ch4_observer_measured_every_tick, std::string("ch4-observer"), true);
BENCHMARK_CAPTURE(BM_SupervisorStepByKind, ch4_observer, std::string("ch4-observer"))->Unit(benchmark::kMillisecond);
// Chapter 2's unicycle design (issue 12: step median <= 300 ns) and chapter 5's
// learning relay (issue 13: <= 3 us), each on its own scenario's recording.
BENCHMARK_CAPTURE(BM_SupervisorStep, ch2_certified_replay, std::string("ch2-certified"), false);
BENCHMARK_CAPTURE(BM_SupervisorStepByKind, ch2_certified, std::string("ch2-certified"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SupervisorStep, ch5_relay_learning_replay, std::string("ch5-relay-learning"), false);
BENCHMARK_CAPTURE(BM_SupervisorStepByKind, ch5_relay_learning, std::string("ch5-relay-learning"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dwell::supervisor
