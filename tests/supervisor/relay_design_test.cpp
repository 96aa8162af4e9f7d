// Chapter 5's relay design driven by hand through a Supervisor (no simulator; the §5.5 setup of
// tests/support/relay_setup.hpp): outside F with Ŵ frozen (t < T, case 2 of (5-29)) ê_r decays
// at k̄_r = k_r + (ε̄ + d̄_r)²/ϵ (5-31); the reset φ_r puts x̂_r on x_r at every measured tick in
// F; Step never allocates, in F (learning, stack events) and outside it; there is no threshold:
// ẽ_r,I is named apart (the policy, the status, the run metadata) and still bounds the budget to
// the target.
#include "dwell/supervisor/designs/relay_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../support/relay_setup.hpp"
#include "dwell/sim/run_output.hpp"
#include "dwell/supervisor/supervisor.hpp"
#include "dwell/theory/relay_budget.hpp"

// Allocation counting (tests/support: malloc & co. and operator new/delete)
#include "../support/allocation_counter.hpp"

namespace dwell::supervisor {
namespace {

constexpr double kDt = 1e-3;

/// A relay whose "plant" is ẋ = v (no drift, no disturbance: exact under the hold), measured
/// when the test says so.
struct Loop {
  explicit Loop(const RelayDesignConfig& c) : supervisor(MakeRelayDesign(c), testing::kRelayFeedbackTimeoutS) {
    supervisor.Reset(0.0, x);
  }
  const Status& Tick(bool measured) {
    const double t = static_cast<double>(k) * kDt;
    m.time_s = t;
    m.state = x;
    const Status& s = supervisor.Step(t, measured ? &m : nullptr, nullptr, v);
    for (int i = 0; i < 3; ++i) x[i] += v[i] * kDt;
    ++k;
    return s;
  }
  const RelayState& state() const { return static_cast<const RelayState&>(*supervisor.state().design); }
  Supervisor supervisor;
  Vec x = Vec::Zero(3), v = Vec::Zero(3);
  Measurement m;
  long k = 0;
};

RelayDesignConfig FrozenConfig() {
  RelayDesignConfig c = testing::RelayConfig(false);
  c.rates = RelayRatesMode::kPrinted;  // a smooth 17.56 s excursion
  c.stack.excitation_threshold = 15.0;  // T not reached here: (5-29) case 2 outside F
  c.initial_weights = testing::TrueWeights(c.basis.neurons + 1, 0.5);  // Ŵᵀσ matters in (5-27), (5-28)
  return c;
}

TEST(RelayDesign, EHatDecaysAtKBarOutsideFWithWHatFrozen) {
  const RelayDesignConfig c = FrozenConfig();
  const double k_bar = 0.8 + (c.eps_bar + c.d_bar_r) * (c.eps_bar + c.d_bar_r) / c.epsilon;  // (5-27)
  Loop loop(c);
  for (int i = 0; i < 1500; ++i) loop.Tick(true);  // the inside phase, measured
  loop.x[0] += 0.25;                               // the last measurement is off x_aux
  loop.Tick(true);
  // Feedback lost: the excursion begins at the last measurement (x_aux jumps to x_int), then (5-31).
  const Status* s = &loop.Tick(false);
  while (!s->excursion_under_way) s = &loop.Tick(false);
  ASSERT_EQ(s->mode, Mode::kDenied);
  s = &loop.Tick(false);
  const double start_s = static_cast<double>(loop.k - 1) * kDt;
  const double e0 = (s->x_hat - s->x_sigma).norm();
  ASSERT_GT(e0, 0.1);
  const auto W_frozen = loop.state().learner.network.W_hat;
  ASSERT_GT(W_frozen.norm(), 0.0);
  ASSERT_FALSE(loop.state().learner.stack.excited);
  for (int i = 1; i <= 3000; ++i) {
    s = &loop.Tick(false);
    ASSERT_EQ(loop.state().learner.network.W_hat, W_frozen) << "Ŵ changed outside F before T (5-29)";
    if (i % 500 == 0) {
      const double elapsed = static_cast<double>(loop.k - 1) * kDt - start_s;
      const double e = (s->x_hat - s->x_sigma).norm();
      EXPECT_NEAR(std::log(e / e0) / elapsed, -k_bar, 0.005 * k_bar) << "after " << elapsed << " s";  // (5-31)
    }
  }
}

TEST(RelayDesign, ResetPutsXHatOnTheMeasurementAtEveryMeasuredTick) {
  Loop loop(testing::RelayConfig(false));
  int measured = 0;
  for (int i = 0; i < 4000; ++i) {
    const bool seen = i % 400 < 300;
    if (seen) loop.x[1] += 1e-4 * std::sin(0.01 * i);  // the plant off the model: x̂⁻ != x
    const Vec before = loop.state().x_hat;
    const Status& s = loop.Tick(seen);
    if (seen) {
      ++measured;
      ASSERT_EQ(s.x_hat, loop.m.state) << "tick " << i;  // φ_r: x̂_r <- x_r (§5.3)
    } else {
      EXPECT_NE(s.x_hat, before);  // the predictor (5-28) between measurements
    }
  }
  EXPECT_GT(measured, 0);
}

TEST(RelayDesign, HasNoThresholdAndNamesTheTargetErrorBoundApart) {
  // GIVEN a relay whose ẽ_r,I (0.15) differs from every other bound (ẽ_r,M = 0.6, exit_threshold 0.1)
  RelayDesignConfig c = testing::RelayConfig(false);
  c.etilde_I = 0.15;
  const auto design = std::make_shared<const RelayDesign>(c);
  // THEN Theorem 5.1 has no threshold, and ẽ_r,I travels under its own name, read from etilde_I
  EXPECT_EQ(design->policy().Threshold(), 0.0);
  EXPECT_EQ(design->policy().config().ehat_T, 0.0);
  EXPECT_EQ(design->policy().form().threshold_name, "");
  EXPECT_EQ(design->policy().form().reset_bound_name, "etilde_r_I");
  EXPECT_EQ(design->TargetErrorBound(), 0.15);
  ASSERT_TRUE(design->info().reset_bound.has_value());
  EXPECT_EQ(*design->info().reset_bound, 0.15);
  for (RelayRatesMode mode : {RelayRatesMode::kOnline, RelayRatesMode::kPrinted}) {
    c.rates = mode;
    EXPECT_EQ(RelayDesign(c).policy().Threshold(), 0.0) << ToString(mode);
  }
  c.rates = RelayRatesMode::kOnline;
  // WHEN it runs in F, the status has no threshold either, and the budget to the target an exit now
  // would get is (5-15) to ẽ_r,I with the status's rates (5-46)
  Supervisor sup(design, testing::kRelayFeedbackTimeoutS);
  const Vec x = Vec::Zero(3);
  sup.Reset(0.0, x);
  Measurement m;
  Vec v = Vec::Zero(3);
  for (int k = 0; k < 200; ++k) {
    m.time_s = static_cast<double>(k) * kDt;
    m.state = x;
    sup.Step(m.time_s, &m, nullptr, v);
  }
  const Status& status = sup.status();
  EXPECT_EQ(status.threshold, 0.0);
  const theory::RelayRates rates{status.design_values[RelayDesign::kLambdaRU],
                                 status.design_values[RelayDesign::kDeltaRU]};
  ASSERT_GT(rates.delta_r_u, 0.0);
  const theory::RelayBudgets budgets = theory::RelayBudgetsAtExit(rates, 0.15, 0.6, 0.0);
  EXPECT_EQ(status.design_values[RelayDesign::kBudgetToTarget], budgets.to_target_s);
  EXPECT_EQ(status.design_values[RelayDesign::kBudgetInF], budgets.in_F_by_s);
  EXPECT_LT(budgets.to_target_s, budgets.in_F_by_s);
  // AND the run metadata names it apart from the (absent) threshold
  const nlohmann::json metadata = sim::DesignMetadata(sup);
  EXPECT_EQ(metadata.at("threshold"), 0.0);
  EXPECT_EQ(metadata.at("threshold_quantity"), "none");
  EXPECT_EQ(metadata.at("bound_names").at("threshold"), "");
  EXPECT_EQ(metadata.at("bound_names").at("reset"), "etilde_r_I");
  EXPECT_EQ(metadata.at("reset_bound"), 0.15);
  EXPECT_EQ(metadata.at("upper_bound"), 0.6);
}

TEST(RelayDesign, StepNeverAllocates) {
  if (!::kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting unavailable here";
  RelayDesignConfig c = testing::RelayConfig(false);
  c.stack.window_s = 0.05;  // stack events (windows closing, replacements once full) within the run
  c.stack.excitation_threshold = 1e-6;
  Loop loop(c);
  loop.Tick(true);
  Vec v(3);
  long allocations = 0;
  {
    dwell::testing::AllocationCounter counter;
    for (int i = 0; i < 6000; ++i) {
      const double t = static_cast<double>(loop.k) * kDt;
      loop.m.time_s = t;
      loop.m.state = loop.x;  // same size: no reallocation
      const bool seen = i % 2000 < 1500;
      loop.supervisor.Step(t, seen ? &loop.m : nullptr, nullptr, v);
      for (int j = 0; j < 3; ++j) loop.x[j] += v[j] * kDt;
      ++loop.k;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(loop.state().learner.stack.count, c.stack.capacity);  // full: replacements were tried
  EXPECT_TRUE(loop.state().learner.stack.excited);
}

}  // namespace
}  // namespace dwell::supervisor
