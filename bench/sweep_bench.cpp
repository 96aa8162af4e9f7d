// Sweep throughput (samples per second) on ch3-sim with 1 and 2 worker
// threads, and the 2-thread / 1-thread ratio measured in the same run.
//
//   BM_SweepThroughput/jobs:1, /jobs:2   items_per_second = samples/s
//   BM_SweepSpeedup                      each iteration runs the same sweep
//                                        with 1 and 2 threads back to back, in
//                                        alternating order (so both see the same
//                                        machine load);
//                                        counters samples_per_s_1,
//                                        samples_per_s_2 and speedup (target >= 1.8),
//                                        and cpu_ratio_2_over_1 (CPU time per sample,
//                                        2 jobs over 1: ~1 when workers share nothing)
//
// Each measured sweep is the real RunSweep: a fresh directory, the journal
// appended line by line, the final table and summary written. The samples are
// ch3-sim (the §3.6 simulation, 1 kHz control) shortened to 10 s each, 48 per
// sweep, so a 2-thread run splits into equal halves with no long tail.
// Run on an otherwise idle machine with at least 2 cores; other load on a
// shared machine lowers the ratio (compare `uptime` before and after).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "dwell/scenario/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using dwell::scenario::RunSweep;
using dwell::scenario::SweepOptions;
using dwell::scenario::SweepSpec;

constexpr std::size_t kSamples = 48;

SweepSpec Ch3Sim() {
  SweepSpec spec;
  spec.scenario = "ch3-sim";
  spec.overrides = {"duration_s=10"};
  spec.samples_per_point = kSamples;
  spec.master_seed = 1;
  return spec;
}

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dwell-sweep-bench-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

/// CPU seconds used by this process so far (all threads).
double ProcessCpuSeconds() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

struct Timing {
  double wall_s = 0.0;
  double cpu_s = 0.0;  ///< CPU time of all threads: equal for 1 and 2 jobs when nothing contends
};

/// Wall and CPU seconds of one whole sweep with `jobs` threads.
Timing TimeSweep(std::size_t jobs) {
  const fs::path dir = FreshDirectory("jobs" + std::to_string(jobs));
  SweepOptions options;
  options.jobs = jobs;
  const double cpu0 = ProcessCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = RunSweep(Ch3Sim(), dir, options);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = ProcessCpuSeconds() - cpu0;
  benchmark::DoNotOptimize(report.summary.data());
  fs::remove_all(dir.parent_path());
  return {wall_s, cpu_s};
}

void BM_SweepThroughput(benchmark::State& state) {
  const auto jobs = static_cast<std::size_t>(state.range(0));
  double total_s = 0.0, cpu_s = 0.0;
  for (auto _ : state) {
    const Timing t = TimeSweep(jobs);
    state.SetIterationTime(t.wall_s);
    total_s += t.wall_s;
    cpu_s += t.cpu_s;
  }
  const double n = static_cast<double>(state.iterations() * kSamples);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kSamples));
  state.counters["samples_per_s"] = n / total_s;
  state.counters["cpu_ms_per_sample"] = 1e3 * cpu_s / n;
}
BENCHMARK(BM_SweepThroughput)->ArgName("jobs")->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SweepSpeedup(benchmark::State& state) {
  double one_s = 0.0, two_s = 0.0, one_cpu_s = 0.0, two_cpu_s = 0.0;
  bool one_first = true;  // alternate the order, so a load that drifts during the run hits both alike
  for (auto _ : state) {
    Timing a, b;
    if (one_first) {
      a = TimeSweep(1);
      b = TimeSweep(2);
    } else {
      b = TimeSweep(2);
      a = TimeSweep(1);
    }
    one_first = !one_first;
    one_s += a.wall_s;
    two_s += b.wall_s;
    one_cpu_s += a.cpu_s;
    two_cpu_s += b.cpu_s;
    state.SetIterationTime(a.wall_s + b.wall_s);
  }
  const double n = static_cast<double>(state.iterations() * kSamples);
  state.counters["samples_per_s_1"] = n / one_s;
  state.counters["samples_per_s_2"] = n / two_s;
  state.counters["speedup"] = one_s / two_s;
  // CPU time per sample with 2 jobs over 1 job: 1 when the workers share
  // nothing; a speedup short of 2 with this near 1 means the cores were busy
  // with other processes, not that the workers contend.
  state.counters["cpu_ratio_2_over_1"] = two_cpu_s / one_cpu_s;
}
BENCHMARK(BM_SweepSpeedup)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(4);

}  // namespace
