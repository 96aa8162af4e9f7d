// Chapter 5's explorer design (supervisor/designs/explorer_design.hpp) driven
// through the Supervisor by hand, as a robot's loop would (no simulator):
//   * GIVEN a relay whose estimate is off by ẽ_r WHEN it sends its update
//     x̂_r,xy + (x_e − x_r)_xy THEN ẽ_e,xy = ẽ_r,xy exactly (Theorem 5.2's proof);
//   * the heading is taken from every measurement (Assumption 5.8) and the
//     predictor (5-49) matches an odeint integration of the unicycle;
//   * the deadline against a hand computation of Remark 5.1 from the relay's
//     bound at contact, from the worst case without a bound, with (5-18) at
//     λ_e^u > 0, and with `first_tick` resets; the bound (5-19) in the status;
//   * no threshold: ẽ_r,I is named apart (the policy, the status, the run metadata);
//   * the run counters: updates, and those that assumed the worst case ẽ_r,I;
//   * Theorem 5.4's gain rule at construction, one-line refusals of bad configs;
//   * Step allocates nothing over many ticks with contacts.

#include "dwell/supervisor/designs/explorer_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>
// odeint's Eigen adaptors (resizing of the stage vectors) need the odeint core declared first.
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "../../support/allocation_counter.hpp"
#include "../../support/test_helpers.hpp"
#include "dwell/math/odeint_algebra.hpp"
#include "dwell/sim/run_output.hpp"
#include "dwell/supervisor/supervisor.hpp"
#include "dwell/theory/dwell_time.hpp"

namespace dwell::supervisor {
namespace {

using dwell::testing::MakeVec;

constexpr double kDt = 0.01;  // 100 Hz

/// §5.5: the explorer's circle (radius 1.8 m, 0.3 rad/s), d̄_e = 0.0067, ẽ_e,M = 0.4, ẽ_r,I = 0.2.
ExplorerDesignConfig Section55() {
  planning::CirclePathOptions o;
  o.radius_m = 1.8;
  o.angular_rate_rad_s = 0.3;
  o.embedding.dim = 3;
  o.embedding.heading_component = 2;
  ExplorerDesignConfig c;
  c.path = std::make_shared<const planning::CirclePath>(o);
  return c;
}

Supervisor Make(const ExplorerDesignConfig& c) { return Supervisor(MakeExplorerDesign(c), 1.5 * kDt); }

const Vec kRelayTrue = MakeVec({0.5, 0.25, 0.0});
const Vec kRelayEstimate = MakeVec({0.625, 0.125, 0.0});  // ẽ_r,xy = (−0.125, 0.125): dyadic, exact

TEST(ExplorerDesign, ResetGivesTheExplorerTheRelaysErrorExactly) {
  Supervisor sup = Make(Section55());
  sup.Reset(0.0, MakeVec({1.8, 0.0, 1.5}));
  Vec command;
  estimation::Measurement heading = MakeExplorerHeadingMeasurement(0.0, 1.5);
  sup.Step(0.0, &heading, nullptr, command);
  // GIVEN the explorer truly at (1.0, 0.75) and the relay's estimate off by ẽ_r
  const Vec explorer = MakeVec({1.0, 0.75, 1.5});
  // WHEN the relay sends x̂_r,xy + (x_e − x_r)_xy
  const estimation::Measurement update =
      MakeExplorerUpdate(kDt, kRelayEstimate, explorer[0] - kRelayTrue[0], explorer[1] - kRelayTrue[1], 1.5);
  const Status& st = sup.Step(kDt, &update, nullptr, command);
  // THEN ẽ_e,xy = x_e − x̂_e = x_r − x̂_r = ẽ_r,xy, bit for bit, and the heading is the measured one
  EXPECT_EQ(explorer[0] - st.x_hat[0], kRelayTrue[0] - kRelayEstimate[0]);
  EXPECT_EQ(explorer[1] - st.x_hat[1], kRelayTrue[1] - kRelayEstimate[1]);
  EXPECT_EQ(st.x_hat[2], 1.5);
  EXPECT_EQ(st.phase, planning::SwitchingPhase::kInside);
  EXPECT_EQ(st.design_values[ExplorerDesign::kUpdates], 1.0);
  // Random positions: equal to rounding (the sums round differently, a few ulp of the coordinates).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 2; k < 200; ++k) {
    const Vec x_r = MakeVec({u(rng), u(rng), 0.0}), x_hat_r = MakeVec({x_r[0] + 0.1 * u(rng), x_r[1] + 0.1 * u(rng), 0.0});
    const Vec x_e = MakeVec({u(rng), u(rng), 0.3});
    const estimation::Measurement m = MakeExplorerUpdate(k * kDt, x_hat_r, x_e[0] - x_r[0], x_e[1] - x_r[1], 0.3);
    const Status& s = sup.Step(k * kDt, &m, nullptr, command);
    EXPECT_NEAR(x_e[0] - s.x_hat[0], x_r[0] - x_hat_r[0], 1e-14);
    EXPECT_NEAR(x_e[1] - s.x_hat[1], x_r[1] - x_hat_r[1], 1e-14);
  }
  EXPECT_EQ(sup.status().rejected_measurements, 0);
}

TEST(ExplorerDesign, PredictorIsTheUnicycleWithTheCommandHeldAndTheHeadingMeasured) {
  const auto design = MakeExplorerDesign(Section55());
  auto state = design->MakeState();
  const Vec q0 = MakeVec({1.8, 0.1, 1.2});
  design->Reset(0.0, q0, *state);
  DesignFaults faults;
  // One period of 0.5 s with v = (0.5, 0.4) held (no measurement): (5-49)'s exact solution.
  const Vec v = MakeVec({0.5, 0.4});
  design->Estimate(0.5, v, nullptr, nullptr, *state, faults);
  const auto& s = static_cast<const ExplorerState&>(*state);
  Vec q = q0;
  const auto unicycle = [&](const Vec& x, Vec& dxdt, double) {
    dxdt.resize(3);
    dxdt << v[0] * std::cos(x[2]), v[0] * std::sin(x[2]), v[1];
  };
  boost::numeric::odeint::runge_kutta4<Vec, double, Vec, double, math::VecLoopAlgebra> rk4;
  boost::numeric::odeint::integrate_n_steps(rk4, unicycle, q, 0.0, 0.5 / 1000, 1000);
  EXPECT_NEAR((s.x_hat - q).norm(), 0.0, 1e-12);
  // A straight command (v2 = 0) and the heading measurement replacing θ̂.
  const estimation::Measurement heading = MakeExplorerHeadingMeasurement(1.0, -0.25);
  design->Estimate(1.0, MakeVec({0.2, 0.0}), nullptr, &heading, *state, faults);
  EXPECT_NEAR(s.x_hat[0], q[0] + 0.1 * std::cos(q[2]), 1e-12);
  EXPECT_NEAR(s.x_hat[1], q[1] + 0.1 * std::sin(q[2]), 1e-12);
  EXPECT_EQ(s.x_hat[2], -0.25);  // Assumption 5.8
  EXPECT_FALSE(s.update_this_tick);
  EXPECT_EQ(faults.invalid_ticks, 0);
}

/// Steps `sup` at 100 Hz from tick k0 to k1 (exclusive): heading-only, or updates while `contact`.
void StepTicks(Supervisor& sup, int k0, int k1, bool contact, std::optional<double> relay_bound = std::nullopt) {
  Vec command;
  for (int k = k0; k < k1; ++k) {
    const double t = k * kDt;
    if (contact) {
      const estimation::Measurement m = MakeExplorerUpdate(t, kRelayEstimate, 0.5, 0.5, 0.0, relay_bound);
      sup.Step(t, &m, nullptr, command);
    } else {
      const estimation::Measurement m = MakeExplorerHeadingMeasurement(t, 0.0);
      sup.Step(t, &m, nullptr, command);
    }
  }
}

TEST(ExplorerDesign, DeadlineIsRemark51FromTheRelaysBoundAtTheLastUpdate) {
  // GIVEN a relay that reports ‖ẽ_r‖ <= 0.05 at contact
  Supervisor sup = Make(Section55());
  sup.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  // The start: ‖ẽ_e(0)‖ = 0 (Assumption 5.3): 0.4/0.0067 s from t0.
  StepTicks(sup, 0, 100, false);
  EXPECT_TRUE(sup.status().excursion_under_way);
  EXPECT_NEAR(sup.status().design_values[ExplorerDesign::kDeadline], 0.4 / 0.0067, 1e-12);
  EXPECT_NEAR(sup.status().budget_left_s, 0.4 / 0.0067 - 0.99, 1e-9);
  EXPECT_NEAR(sup.status().worst_case_bound, 0.0067 * 0.99, 1e-15);  // (5-19) from 0
  // WHEN a contact lasts from t = 1.00 to 1.49 s (every tick reset, the text)
  StepTicks(sup, 100, 150, true, 0.05);
  EXPECT_FALSE(sup.status().excursion_under_way);  // in range: the budget waits for the contact's end
  EXPECT_EQ(sup.status().design_values[ExplorerDesign::kUpdates], 50.0);
  EXPECT_EQ(sup.status().worst_case_bound, 0.05);
  const int cycles = sup.status().cycle;
  StepTicks(sup, 150, 300, false);
  // THEN the deadline is the last update + (ẽ_e,M − 0.05)/d̄_e = 1.49 + 52.2388 s, counted from then
  const Status& st = sup.status();
  const double deadline = 1.49 + (0.4 - 0.05) / 0.0067;
  EXPECT_NEAR(st.design_values[ExplorerDesign::kDeadline], deadline, 1e-12);
  EXPECT_NEAR(st.max_dwell_s, 52.238805970149251, 1e-12);
  EXPECT_NEAR(st.excursion_start_s, 1.49, 1e-15);
  EXPECT_EQ(st.cycle, cycles + 1);  // one excursion per contact
  EXPECT_NEAR(st.budget_left_s, deadline - 2.99, 1e-9);
  EXPECT_NEAR(st.design_values[ExplorerDesign::kEtildeBound], 0.05 + 0.0067 * 1.5, 1e-15);  // (5-19)
  EXPECT_NEAR(st.bounded_value, 0.05 + 0.0067 * 1.5, 1e-15);
  EXPECT_EQ(st.design_values[ExplorerDesign::kResetErrorBound], 0.05);
  const auto& state = static_cast<const ExplorerState&>(*sup.state().design);
  EXPECT_EQ(state.worst_case_updates, 0);
}

TEST(ExplorerDesign, WithoutAMessageTheWorstCaseGivesSection55sBudget) {
  Supervisor sup = Make(Section55());
  sup.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  StepTicks(sup, 0, 10, false);
  StepTicks(sup, 10, 12, true);
  StepTicks(sup, 12, 20, false);
  // ẽ_r,I = 0.2: (0.4 − 0.2)/0.0067 = 29.85 s (§5.5 prints 30.0 with d̄_e = 1/150).
  EXPECT_NEAR(sup.status().max_dwell_s, 29.850746268656716, 1e-12);
  EXPECT_NEAR(sup.status().design_values[ExplorerDesign::kDeadline], 0.11 + 29.850746268656716, 1e-12);
  EXPECT_EQ(static_cast<const ExplorerState&>(*sup.state().design).worst_case_updates, 2);
  EXPECT_EQ(sup.status().invalid_ticks, 0);
  // A bound that is no bound (NaN, negative) is not trusted either, and is counted.
  for (const double bad : {std::nan(""), -0.01}) {
    Supervisor refused = Make(Section55());
    refused.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
    StepTicks(refused, 0, 10, false);
    StepTicks(refused, 10, 11, true, bad);
    StepTicks(refused, 11, 12, false);
    EXPECT_NEAR(refused.status().max_dwell_s, 29.850746268656716, 1e-12) << bad;
    EXPECT_EQ(refused.status().invalid_ticks, 1) << bad;
  }
  // An update whose mask claims x, y but carries no finite position is refused and counted, not applied.
  Supervisor broken = Make(Section55());
  broken.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  StepTicks(broken, 0, 10, false);
  estimation::Measurement m = MakeExplorerUpdate(0.1, kRelayEstimate, 0.5, 0.5, 0.0, 0.05);
  m.state[1] = std::nan("");
  Vec command;
  broken.Step(0.1, &m, nullptr, command);
  EXPECT_EQ(broken.status().invalid_ticks, 1);
  EXPECT_EQ(broken.status().design_values[ExplorerDesign::kUpdates], 0.0);
}

TEST(ExplorerDesign, HasNoThresholdAndNamesTheWorstCaseResetErrorApart) {
  // GIVEN an explorer whose worst-case reset error ẽ_r,I (0.15) differs from every other bound
  ExplorerDesignConfig c = Section55();
  c.dwell.etilde_r_I = 0.15;
  const auto design = std::make_shared<const ExplorerDesign>(c);
  // THEN its condition has no threshold (Remark 5.1: the deadline comes from the reset error), and
  // ẽ_r,I travels under its own name, read from dwell.etilde_r_I
  EXPECT_EQ(design->policy().Threshold(), 0.0);
  EXPECT_EQ(design->policy().config().ehat_T, 0.0);
  EXPECT_EQ(design->policy().form().threshold_name, "");
  EXPECT_EQ(design->policy().form().reset_bound_name, "etilde_r_I");
  EXPECT_EQ(design->WorstCaseResetError(), 0.15);
  for (bool drift : {false, true}) {  // rem5.1 and thm5.2 alike
    c.dwell.lambda_e_u = drift ? 0.1 : 0.0;
    EXPECT_EQ(ExplorerDesign(c).policy().Threshold(), 0.0) << drift;
  }
  // WHEN it runs, the status has no threshold either, and an update without a bound assumes ẽ_r,I
  Supervisor sup(design, 1.5 * kDt);
  sup.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  StepTicks(sup, 0, 10, false);
  StepTicks(sup, 10, 11, true);
  StepTicks(sup, 11, 12, false);
  EXPECT_EQ(sup.status().threshold, 0.0);
  EXPECT_EQ(sup.status().design_values[ExplorerDesign::kResetErrorBound], 0.15);
  EXPECT_NEAR(sup.status().max_dwell_s, (0.4 - 0.15) / 0.0067, 1e-12);  // Remark 5.1
  // AND the run metadata names it apart from the (absent) threshold
  const nlohmann::json metadata = sim::DesignMetadata(sup);
  EXPECT_EQ(metadata.at("threshold"), 0.0);
  EXPECT_EQ(metadata.at("threshold_quantity"), "none");
  EXPECT_EQ(metadata.at("bound_names").at("threshold"), "");
  EXPECT_EQ(metadata.at("bound_names").at("reset"), "etilde_r_I");
  EXPECT_EQ(metadata.at("reset_bound"), 0.15);
  EXPECT_EQ(metadata.at("upper_bound"), 0.4);
}

TEST(ExplorerDesign, RunCountersCountUpdatesAndThoseThatAssumedTheWorstCase) {
  const auto design = MakeExplorerDesign(Section55());
  EXPECT_EQ(design->info().run_counters_name, "update_events");
  Supervisor sup(design, 1.5 * kDt);
  sup.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  const auto counters = [&] {
    const std::vector<RunCounter> all = design->RunCounters(*sup.state().design);
    EXPECT_EQ(all.size(), 2u);
    for (const RunCounter& c : all) {
      EXPECT_TRUE(c.integral) << c.name;
      EXPECT_EQ(c.unit, "") << c.name;
    }
    return all;
  };
  // GIVEN no contact yet: nothing counted
  StepTicks(sup, 0, 10, false);
  std::vector<RunCounter> c = counters();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "updates");
  EXPECT_EQ(c[1].name, "worst_case_updates");
  EXPECT_EQ(c[0].value, 0.0);
  EXPECT_EQ(c[1].value, 0.0);
  // WHEN 3 updates arrive without the relay's bound THEN 3 updates, all at the worst case ẽ_r,I
  StepTicks(sup, 10, 13, true);
  c = counters();
  EXPECT_EQ(c[0].value, 3.0);
  EXPECT_EQ(c[1].value, 3.0);
  // WHEN 4 more arrive with a bound THEN 7 updates, still 3 at the worst case
  StepTicks(sup, 13, 20, false);
  StepTicks(sup, 20, 24, true, 0.05);
  c = counters();
  EXPECT_EQ(c[0].value, 7.0);
  EXPECT_EQ(c[1].value, 3.0);
  EXPECT_EQ(c[0].value, sup.status().design_values[ExplorerDesign::kUpdates]);
  // AND a Reset clears them
  sup.Reset(1.0, MakeVec({1.8, 0.0, 0.0}));
  c = counters();
  EXPECT_EQ(c[0].value, 0.0);
  EXPECT_EQ(c[1].value, 0.0);
}

TEST(ExplorerDesign, MakeStateIsAResetAtZeroWithAZeroEstimate) {
  const auto design = MakeExplorerDesign(Section55());
  const std::unique_ptr<DesignState> made = design->MakeState();
  const auto& s = static_cast<const ExplorerState&>(*made);
  EXPECT_EQ(s.x_hat, Vec::Zero(3));
  EXPECT_EQ(s.time_s, 0.0);
  EXPECT_EQ(s.t0_s, 0.0);
  EXPECT_EQ(s.max_dwell_s, 0.4 / 0.0067);  // Remark 5.1 from initial_etilde = 0
  EXPECT_FALSE(s.acted);
}

TEST(ExplorerDesign, Theorem52WithADriftRateUses5_18) {
  ExplorerDesignConfig c = Section55();
  c.dwell.lambda_e_u = 0.1;
  Supervisor sup = Make(c);
  EXPECT_EQ(sup.design().policy().condition().name, "thm5.2");
  EXPECT_EQ(Make(Section55()).design().policy().condition().name, "rem5.1");
  sup.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  StepTicks(sup, 0, 10, true);
  StepTicks(sup, 10, 20, false);
  // (5-18): 10 ln((0.4 + 0.067)/(0.2 + 0.067)) = 5.5908 s from the last update at 0.09 s.
  EXPECT_NEAR(sup.status().max_dwell_s, theory::Thm52ExplorerMaxTimeBetweenUpdates(0.1, 0.0067, 0.4, 0.2), 1e-12);
  EXPECT_NEAR(sup.status().design_values[ExplorerDesign::kDeadline], 0.09 + 5.5908059926864778, 1e-12);
}

TEST(ExplorerDesign, FirstTickResetsOnceAContactAndStartsTheBudgetThere) {
  ExplorerDesignConfig c = Section55();
  c.reset = ExplorerResetPolicy::kFirstTick;
  Supervisor sup = Make(c);
  sup.Reset(0.0, MakeVec({1.8, 0.0, 0.0}));
  StepTicks(sup, 0, 10, false);
  StepTicks(sup, 10, 11, true);
  const Vec after_reset = sup.status().x_hat;
  EXPECT_TRUE(sup.status().excursion_under_way);  // the budget runs from the update itself
  EXPECT_NEAR(sup.status().excursion_start_s, 0.10, 1e-15);
  StepTicks(sup, 11, 30, true);  // still in range: no further reset, the predictor runs
  EXPECT_EQ(sup.status().design_values[ExplorerDesign::kUpdates], 1.0);
  EXPECT_NE(sup.status().x_hat[0], kRelayEstimate[0] + 0.5);
  EXPECT_NEAR(sup.status().design_values[ExplorerDesign::kDeadline], 0.10 + 29.850746268656716, 1e-12);
  StepTicks(sup, 30, 31, false);
  StepTicks(sup, 31, 32, true);  // a new contact: reset again
  EXPECT_EQ(sup.status().design_values[ExplorerDesign::kUpdates], 2.0);
  EXPECT_EQ(sup.status().x_hat[0], kRelayEstimate[0] + 0.5);
  EXPECT_NE(after_reset[0], 0.0);
}

TEST(ExplorerDesign, Theorem54GainRuleIsCheckedAtConstruction) {
  ExplorerDesignConfig c = Section55();
  EXPECT_NEAR(ExplorerDesign(c).ConvergenceRate(), 0.18, 1e-15);
  c.dwell.e_e_M = 0.61;  // >= 0.4 + 0.2/(1 − e^{−0.18 · 29.85}) = 0.6009
  EXPECT_NO_THROW(ExplorerDesign{c});
  c.dwell.e_e_M = 0.6005;
  try {
    ExplorerDesign design(c);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("supervisor: dwell.e_e_M = 0.6005; expected >= 0.6009", 0), 0u) << what;
    EXPECT_NE(what.find("Theorem 5.4, (5-22) at lambda_e^a = 0.18 1/s and Delta t_e^u = 29.85"), std::string::npos)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  c.dwell.e_e_M = 0.55;  // not even above 2 ẽ_e,M − ẽ_r,I = 0.6
  EXPECT_THROW(ExplorerDesign{c}, std::invalid_argument);
  c.dwell.e_e_M = 0.6005;
  c.controller.c2 = 0.5;  // λ_e^a = min(0.5, 0.25) = 0.25: e_e,M = 0.6005 now suffices
  EXPECT_NO_THROW(ExplorerDesign{c});
}

std::string Refusal(const ExplorerDesignConfig& c) {
  try {
    ExplorerDesign design(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ExplorerDesign, RefusesBadConfigsOnOneLine) {
  ExplorerDesignConfig c = Section55();
  c.path = nullptr;
  EXPECT_EQ(Refusal(c), "supervisor: path is missing");
  c = Section55();
  c.dwell.etilde_r_I = 0.4;
  EXPECT_EQ(Refusal(c), "supervisor: dwell.etilde_r_I = 0.4; expected < etilde_e_M = 0.4 (the reset error must leave "
                        "room, Theorem 5.2)");
  c = Section55();
  c.dwell.d_bar_e = -0.0067;
  EXPECT_EQ(Refusal(c), "supervisor: dwell.d_bar_e = -0.0067; expected >= 0");
  c = Section55();
  c.dwell.etilde_e_M = 0.0;
  EXPECT_EQ(Refusal(c), "supervisor: dwell.etilde_e_M = 0; expected > 0");
  c = Section55();
  c.controller.c1 = -1.0;
  EXPECT_EQ(Refusal(c), "supervisor: controller: explorer tracking controller (Panteley et al. 1998, on (5-48)): c1 = "
                        "-1 is invalid; expected > 0");
  planning::CirclePathOptions planar;
  planar.radius_m = 1.8;
  c = Section55();
  c.path = std::make_shared<const planning::CirclePath>(planar);
  EXPECT_EQ(Refusal(c), "supervisor: path: embedding dim 2, x 0, y 1, heading -1; expected the pose (x, y, theta): dim "
                        "3, x 0, y 1, heading 2 (5-48)");
}

TEST(ExplorerDesign, StepNeverAllocatesOverManyTicksWithContacts) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without AddressSanitizer";
  Supervisor sup = Make(Section55());
  sup.Reset(0.0, MakeVec({1.8, 0.0, 1.57}));
  const estimation::Measurement heading0 = MakeExplorerHeadingMeasurement(0.0, 1.57);
  Vec command = Vec::Zero(2);
  sup.Step(0.0, &heading0, nullptr, command);  // warm-up
  std::vector<estimation::Measurement> measurements;
  for (int k = 1; k <= 20000; ++k) {
    const double t = k * kDt;
    measurements.push_back(k % 2000 < 50 ? MakeExplorerUpdate(t, kRelayEstimate, 0.3, 0.2, 1.57 + 0.3 * t, 0.01 * (k % 7))
                                         : MakeExplorerHeadingMeasurement(t, 1.57 + 0.3 * t));
  }
  double sink = 0.0;
  dwell::testing::StartCounting();
  for (int k = 1; k <= 20000; ++k) {
    const Status& st = sup.Step(k * kDt, &measurements[k - 1], nullptr, command);
    sink += st.budget_left_s + command[0];
  }
  EXPECT_EQ(dwell::testing::StopCounting(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(sup.status().design_values[ExplorerDesign::kUpdates], 500.0);
  EXPECT_EQ(sup.status().invalid_ticks, 0);
}

}  // namespace
}  // namespace dwell::supervisor
