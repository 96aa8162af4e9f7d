// Latency of every dwell-time condition (dwell_time.hpp). A supervisor evaluates
// these online at each entry into and exit from the feedback region, so they
// must be cheap: the closed forms target < 100 ns, Theorem 4.1's root < 5 us.
//
// Inputs vary slightly from one iteration to the next (a 1024-step ripple of
// relative size ~1e-6) and pass through benchmark::DoNotOptimize, so neither
// the call nor its result can be hoisted or constant-folded.

#include <benchmark/benchmark.h>

#include <cstdint>

#include "dwell/theory/dwell_time.hpp"

namespace dwell::theory {
namespace {

/// 1 + (i mod 1024) * 1e-9: a factor in [1, 1 + 1.0e-6) that changes every iteration.
class Ripple {
 public:
  double Next() {
    i_ = (i_ + 1) & 1023u;
    // The integer, not the double, goes through DoNotOptimize: benchmark 1.7.1's
    // "+m,r" constraint can corrupt a double lvalue under GCC 12 (seen in
    // ch3_sim_plain_bench), and an opaque i_ hides the factor just as well.
    std::uint32_t i = i_;
    benchmark::DoNotOptimize(i);
    return 1.0 + static_cast<double>(i) * 1e-9;
  }

 private:
  std::uint32_t i_ = 0;
};

void BM_MinDwellExponentialDecay(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(MinDwellExponentialDecay(5.0, 1e-4, 0.2025 * r.Next()));
}
BENCHMARK(BM_MinDwellExponentialDecay);

void BM_MaxDwellAffineGrowth(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(MaxDwellAffineGrowth(2.0, 0.0018, 0.2025, 1e-4 * r.Next()));
}
BENCHMARK(BM_MaxDwellAffineGrowth);

void BM_AffineGrowthBound(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(AffineGrowthBound(2.0, 0.0018, 1e-4, 1.0 * r.Next()));
}
BENCHMARK(BM_AffineGrowthBound);

void BM_Thm21RatesFromGains(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm21RatesFromGains(1.0 * r.Next(), 2.0, 3.0, 0.5, 0.06));
}
BENCHMARK(BM_Thm21RatesFromGains);

void BM_Thm21MinVisibilityDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm21MinVisibilityDwell(2.0, 1e-4, 0.2025 * r.Next()));
}
BENCHMARK(BM_Thm21MinVisibilityDwell);

void BM_Thm21MaxLossOfVisibilityDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm21MaxLossOfVisibilityDwell(2.0, 0.0018, 0.2025, 1e-4 * r.Next()));
}
BENCHMARK(BM_Thm21MaxLossOfVisibilityDwell);

void BM_Thm31RatesFromGains(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm31RatesFromGains(3.0 * r.Next(), 3.0, 0.5, 0.06));
}
BENCHMARK(BM_Thm31RatesFromGains);

void BM_Thm31MinFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm31MinFeedbackDwell(5.0, 1e-4, 0.2025 * r.Next()));
}
BENCHMARK(BM_Thm31MinFeedbackDwell);

void BM_Thm31MaxLossOfFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm31MaxLossOfFeedbackDwell(2.0, 0.06, 0.2025, 1e-4 * r.Next()));
}
BENCHMARK(BM_Thm31MaxLossOfFeedbackDwell);

void BM_Rem31MaxLossOfFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Rem31MaxLossOfFeedbackDwell(0.035, 0.405, 0.0098 * r.Next(), 0.14));
}
BENCHMARK(BM_Rem31MaxLossOfFeedbackDwell);

void BM_Sec45RatesFromGains(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Sec45RatesFromGains(0.4 * r.Next(), 4.0, 0.0, 0.05));
}
BENCHMARK(BM_Sec45RatesFromGains);

void BM_Thm41MinFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm41MinFeedbackDwell(0.4, 4.0, 0.14, 0.9 * r.Next(), 0.9));
}
BENCHMARK(BM_Thm41MinFeedbackDwell);

constexpr Thm41Rates kRates{1.0, 2.0, 0.5, 0.02};

void BM_Thm41ErrorBound(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm41ErrorBound(kRates, {1.0, 0.3, 0.1}, 1.0 * r.Next()));
}
BENCHMARK(BM_Thm41ErrorBound);

/// Theorem 4.1's root, with ehat(t_u) below and above e_M/2 (the latter runs
/// the bracket-raising iteration before TOMS 748).
void BM_Thm41MaxLossOfFeedbackDwell(benchmark::State& state) {
  const double ehat = static_cast<double>(state.range(0)) / 100.0;
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm41MaxLossOfFeedbackDwell(kRates, {1.0, ehat * r.Next(), 0.1}));
}
BENCHMARK(BM_Thm41MaxLossOfFeedbackDwell)->Arg(30)->Arg(70)->ArgName("ehat_percent_of_e_M");

void BM_Rem41MaxLossOfFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Rem41MaxLossOfFeedbackDwell(0.5, 0.02, {1.0, 0.3 * r.Next(), 0.1}));
}
BENCHMARK(BM_Rem41MaxLossOfFeedbackDwell);

void BM_Rem42MaxLossOfFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Rem42MaxLossOfFeedbackDwell(0.05, {0.9, 0.14 * r.Next(), 0.07}));
}
BENCHMARK(BM_Rem42MaxLossOfFeedbackDwell);

void BM_Thm41ResetMapMaxLossOfFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm41ResetMapMaxLossOfFeedbackDwell(0.5, 0.02, 1.0, 0.1 * r.Next()));
}
BENCHMARK(BM_Thm41ResetMapMaxLossOfFeedbackDwell);

void BM_Thm51RelayMaxLossOfFeedbackDwell(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm51RelayMaxLossOfFeedbackDwell(0.5, 0.01, 0.02 * r.Next()));
}
BENCHMARK(BM_Thm51RelayMaxLossOfFeedbackDwell);

void BM_Thm52ExplorerMaxTimeBetweenUpdates(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm52ExplorerMaxTimeBetweenUpdates(0.1, 0.0067, 0.4, 0.2 * r.Next()));
}
BENCHMARK(BM_Thm52ExplorerMaxTimeBetweenUpdates);

void BM_Rem51ExplorerMaxTimeBetweenUpdates(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Rem51ExplorerMaxTimeBetweenUpdates(0.0067, 0.4, 0.2 * r.Next()));
}
BENCHMARK(BM_Rem51ExplorerMaxTimeBetweenUpdates);

void BM_Thm54MinExplorerGain(benchmark::State& state) {
  Ripple r;
  for (auto _ : state) benchmark::DoNotOptimize(Thm54MinExplorerGain(30.0, 0.5 * r.Next(), 0.2, 0.4));
}
BENCHMARK(BM_Thm54MinExplorerGain);

}  // namespace
}  // namespace dwell::theory
