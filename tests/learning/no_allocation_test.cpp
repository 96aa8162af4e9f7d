// The learning layer's per-tick calls touch no heap: the basis, the estimate,
// the stack's Record (filling, replacing, rejecting, frozen, refused) with its
// Eigen eigen solves over fixed-capacity matrices, and the RK4 step of (5-29)
// in every case, at L = 32 (the largest basis). Counted with replaced global
// allocation functions (tests/support/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/allocation_counter.hpp"
#include "dwell/learning/learner.hpp"

namespace dwell::learning {
namespace {

using dwell::testing::AllocationCounter;
using ::kAllocationCountingAvailable;

class NoAllocation : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  }
};

TEST_F(NoAllocation, LearnerStepsInEveryCaseWithStackEvents) {
  const TanhBasis basis({.input_dim = 3, .neurons = kMaxNeurons, .seed = 2, .input_scale = 3.0, .bias_scale = 1.0});
  NetworkGains gains;
  gains.substeps = 2;
  const Learner learner(Network(basis, gains), {.capacity = 34, .window_s = 0.2, .excitation_threshold = 1e-9});
  LearnerState state = learner.MakeState();
  Vec x(3), e(3), v(3);
  bool replaced = false, rejected = false, frozen = false, concurrent = false, gradient = false;
  AllocationCounter counter;
  for (int k = 0; k < 4000; ++k) {
    const double t = 0.01 * k;
    x << 0.6 * std::sin(1.3 * t), 0.5 * std::cos(2.1 * t), 0.4 * std::sin(0.7 * t + 1.0);
    e << 0.1 * std::sin(t), 0.05, -0.02;
    v << std::cos(t), 0.0, 0.1;
    const bool in_F = k % 400 < 300;
    const LearningStatus st = learner.Step(state, t, 0.01, x, in_F, e, v);
    replaced = replaced || st.stack_event == StackEvent::kReplaced;
    rejected = rejected || st.stack_event == StackEvent::kRejected;
    frozen = frozen || st.stack_event == StackEvent::kFrozen;
    concurrent = concurrent || st.update_case == UpdateCase::kConcurrent;
    gradient = gradient || st.update_case == UpdateCase::kGradient;
  }
  Vec bad = x;
  bad[0] = std::nan("");
  (void)learner.Step(state, 40.0, 0.01, bad, true, e, v);  // refused
  Vec f;
  learner.network().Estimate(state.network, x, f);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(replaced);
  EXPECT_TRUE(rejected);
  EXPECT_TRUE(frozen);
  EXPECT_TRUE(gradient);
  EXPECT_TRUE(concurrent) << "lambda_min " << state.stack.lambda_min;
}

}  // namespace
}  // namespace dwell::learning
