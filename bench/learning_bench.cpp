// Learning per tick (learning/learner.hpp): σ, the history stack's Record and
// the RK4 step of (5-29), at L = 16 neurons and a stack of N = 20 windows
// (full, so a closing window is tried against the N stored ones).
//  - BM_LearningTickNoStackEvent: a tick inside an open window (case 3);
//  - BM_LearningTickWithStackEvent: the tick that closes a window of 0.1 s (ten
//    ticks) against a full, excited stack of such windows, then steps (5-29);
//    the nine ticks between are not timed;
//  - BM_LearningTickWithStackEventDegenerate: every tick closes a window of one
//    tick against a stack of one-tick windows that never gets excited: every
//    candidate ties with λ_min = 0, so the Cholesky screen of the replacement
//    rule skips none and all N are eigen-solved (the worst case).
// Targets (issue 13): <= 2 us without a stack event, <= 50 us with one, 0 allocations.

#include <benchmark/benchmark.h>

#include <cmath>

#include "dwell/learning/learner.hpp"

namespace dwell::learning {
namespace {

constexpr double kTick = 0.01;

Learner MakeLearner(double window_s) {
  const TanhBasis basis({.input_dim = 3, .neurons = 16, .seed = 1, .input_scale = 3.0, .bias_scale = 1.0});
  return Learner(Network(basis, {}), {.capacity = 20, .window_s = window_s, .excitation_threshold = 1e-9});
}

void Sample(double t, Vec& x, Vec& e, Vec& v) {
  x << 0.6 * std::sin(1.3 * t), 0.5 * std::cos(2.1 * t), 0.4 * std::sin(0.7 * t + 1.0);
  e << 0.1 * std::sin(t), 0.05, -0.02;
  v << std::cos(t), 0.0, 0.1;
}

/// A learner whose stack is full and excited, stepped `warm_ticks` ticks in F.
LearnerState Warm(const Learner& learner, int warm_ticks, double& t) {
  LearnerState state = learner.MakeState();
  Vec x(3), e(3), v(3);
  for (int k = 0; k < warm_ticks; ++k, t += kTick) {
    Sample(t, x, e, v);
    learner.Step(state, t, kTick, x, true, e, v);
  }
  return state;
}

void BM_LearningTickNoStackEvent(benchmark::State& bench) {
  const Learner learner = MakeLearner(1e6);  // windows never close: no stack event
  double t = 0.0;
  LearnerState state = learner.MakeState();
  // Make the stack full and excited by hand: copy one from a learner with short windows.
  const Learner filler = MakeLearner(0.1);
  state.stack = Warm(filler, 600, t).stack;
  Vec x(3), e(3), v(3);
  for (auto _ : bench) {
    Sample(t, x, e, v);
    const LearningStatus st = learner.Step(state, t, kTick, x, true, e, v);
    benchmark::DoNotOptimize(st);
    t += kTick;
  }
  bench.counters["stack_count"] = state.stack.count;
  bench.counters["excited"] = state.stack.excited;
}
BENCHMARK(BM_LearningTickNoStackEvent);

void BM_LearningTickWithStackEvent(benchmark::State& bench) {
  const Learner learner = MakeLearner(0.1);
  double t = 0.0;
  LearnerState state = Warm(learner, 3000, t);
  Vec x(3), e(3), v(3);
  const long windows_before = state.stack.windows_closed;
  for (auto _ : bench) {
    bench.PauseTiming();
    const long closed = state.stack.windows_closed;
    while (true) {  // up to the tick before the next window closes
      LearnerState probe = state;
      Sample(t, x, e, v);
      learner.Step(probe, t, kTick, x, true, e, v);
      if (probe.stack.windows_closed != closed) break;
      state = probe;
      t += kTick;
    }
    bench.ResumeTiming();
    Sample(t, x, e, v);
    const LearningStatus st = learner.Step(state, t, kTick, x, true, e, v);
    benchmark::DoNotOptimize(st);
    t += kTick;
  }
  bench.counters["windows"] = static_cast<double>(state.stack.windows_closed - windows_before);
  bench.counters["replacements"] = static_cast<double>(state.stack.replacements);
  bench.counters["excited"] = state.stack.excited;
}
BENCHMARK(BM_LearningTickWithStackEvent);

void BM_LearningTickWithStackEventDegenerate(benchmark::State& bench) {
  const Learner learner = MakeLearner(kTick);  // a window closes at every tick
  double t = 0.0;
  LearnerState state = Warm(learner, 600, t);
  Vec x(3), e(3), v(3);
  for (auto _ : bench) {
    Sample(t, x, e, v);
    const LearningStatus st = learner.Step(state, t, kTick, x, true, e, v);
    benchmark::DoNotOptimize(st);
    t += kTick;
  }
  bench.counters["replacements"] = static_cast<double>(state.stack.replacements);
  bench.counters["stack_count"] = state.stack.count;
  bench.counters["excited"] = state.stack.excited;
}
BENCHMARK(BM_LearningTickWithStackEventDegenerate);

}  // namespace
}  // namespace dwell::learning
