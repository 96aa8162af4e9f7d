// Chapter 2's scenarios (design: chapter2): the built-ins load with the values
// of §2.4 and §2.5; bad input is one line naming the file, the line, the key,
// the value and the rule; a run goes through the unicycle loop, seeded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/scenario/scenario.hpp"

namespace dwell::scenario {
namespace {

std::string Builtin(const std::string& name) {
  for (const auto& b : BuiltinScenarios()) {
    if (b.name == name) return std::string(b.text);
  }
  ADD_FAILURE() << "no built-in " << name;
  return {};
}

/// The one-line message of loading ch2-sim with `overrides`, or "(loaded)".
std::string ErrorWith(const std::vector<std::string>& overrides) {
  try {
    ParseScenario(Builtin("ch2-sim"), "ch2.yaml", overrides);
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  return "(loaded)";
}

TEST(Chapter2Scenario, Ch2SimReadsSection24) {
  const Scenario s = LoadScenario("ch2-sim");
  EXPECT_EQ(s.design, "chapter2");
  ASSERT_TRUE(s.unicycle.has_value());
  EXPECT_EQ(s.plant, nullptr);  // the base is built per run (its slip draw is seeded)
  EXPECT_EQ(s.dim, 3);
  const auto& d = s.unicycle->design;
  EXPECT_EQ(d.controller.k1, 10.0);
  EXPECT_EQ(d.controller.k2, 10.0);
  EXPECT_EQ(d.controller.alpha0, 2.0);
  EXPECT_EQ(d.controller.alpha1, 1.0);
  EXPECT_EQ(d.controller.epsilon1, 0.01);
  EXPECT_EQ(d.observer.k3, 20.0);
  EXPECT_EQ(d.dwell.condition, supervisor::DwellCondition::kThm21);
  // ε = ½d̄² (2-38) with the Euclidean bound of the truncated draw: 1.5 per component.
  EXPECT_DOUBLE_EQ(d.dwell.d_bar, 1.5 * std::sqrt(3.0));
  EXPECT_EQ(s.x_hat0[1], 0.3);
  EXPECT_TRUE(s.region->Contains(s.x0));
  EXPECT_EQ(s.metadata.at("design"), "chapter2");
  EXPECT_EQ(s.metadata.at("region").at("geometry").at("viewing_angle_rad"), std::numbers::pi / 3.0);
  EXPECT_EQ(MakeSupervisor(s).input_dim(), 2);
}

TEST(Chapter2Scenario, TheDesignFollowsTheConditionAndRefusesAMismatch) {
  // ch2-sim names design: chapter2, whose only condition is thm2.1.
  EXPECT_NE(ErrorWith({"dwell.condition=thm3.1"}).find("dwell.condition = thm3.1; expected one of: thm2.1"),
            std::string::npos)
      << ErrorWith({"dwell.condition=thm3.1"});
  // A holonomic design reads its own sections: the file is refused, in one line.
  EXPECT_NE(ErrorWith({"design=chapter3"}), "(loaded)");
}

TEST(Chapter2Scenario, BadInputIsOneLineNamingTheKeyTheValueAndTheRule) {
  struct Case {
    std::vector<std::string> overrides;
    std::vector<std::string> expected;  // substrings
  };
  const std::vector<Case> cases = {
      {{"region.viewing_angle_rad=7"}, {"ch2.yaml:", "region.viewing_angle_rad", "7"}},
      {{"region.viewing_angle_rad=0"}, {"region.viewing_angle_rad", "> 0"}},
      {{"region.landmark_x_m=0", "region.landmark_y_m=0", "region.min_range_m=0.5"},
       {"initial.x", "not in the camera's view"}},
      // A zero-length end tangent: P2 = P3, the heading at the goal is undefined.
      {{"path.segments=[{control_points: [[0, 0], [1.5, 0], [3, 1], [3, 1]], duration_s: 10}]"},
       {"path.segments", "segments[0]"}},
      {{"path.segments=[{control_points: [[0, 0], [1, 0], [3, 1]], duration_s: 10}]"}, {"control_points", "at least 4 points"}},
      {{"path.segments=[{control_points: [[0, 0], [1, 0], [2, 0], [3, 1], [4, 1]], duration_s: 10}]"},
       {"control_points", "5 points; expected 4"}},
      {{"controller.z_d0_mode=check"}, {"controller.z_d0", "0.01"}},
      {{"controller.k1=-1"}, {"controller.k1", "-1", "> 0"}},
      {{"plant.max_linear_mps=-1"}, {"plant.max_linear_mps", "-1"}},
      {{"plant.max_angular_radps=0x"}, {"plant.max_angular_radps"}},
      {{"dwell.lipschitz=auto"}, {"dwell.lipschitz = auto needs plant.max_linear_mps"}},
      {{"dwell.V_T=200"}, {"V_T = 200 must be < V_M = 100"}},
      {{"state_dim=4"}, {"state_dim = 4; expected 3"}},
      {{"odometry.enabled=true"}, {"odometry.enabled needs plant.encoder_odometry"}},
      {{"plant.kind=holonomic"}, {"plant.kind", "unicycle"}},
      {{"region.type=disc"}, {"region.type", "field_of_view"}},
      {{"region.radius=1"}, {"unknown key region.radius"}},
      {{"estimator.projection={components: [0, 1], lower: [1, 0], upper: [0, 1]}"}, {"estimator.projection"}},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorWith(c.overrides);
    SCOPED_TRACE(c.overrides.front());
    EXPECT_NE(message, "(loaded)");
    for (const std::string& part : c.expected) EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

TEST(Chapter2Scenario, ASpeedLimitIsCOfTheRateWhenAuto) {
  const Scenario s = ParseScenario(Builtin("ch2-sim"), "ch2.yaml", {"dwell.lipschitz=auto", "plant.max_linear_mps=0.7"});
  EXPECT_EQ(s.unicycle->design.dwell.lipschitz, 0.7);  // c = v_max bounds |v1| in (2-38)
  EXPECT_EQ(s.unicycle->base.max_linear_mps, 0.7);
}

TEST(Chapter2Scenario, ARunGoesThroughTheUnicycleLoopAndIsSeeded) {
  const std::vector<std::string> shorter = {"duration_s=1", "timing.control_period_s=2e-4", "output.record_every=50"};
  const Scenario s = ParseScenario(Builtin("ch2-sim"), "ch2.yaml", shorter);
  const sim::SimulationResult a = RunScenario(s), b = RunScenario(s);
  ASSERT_FALSE(a.divergence.diverged) << a.divergence.Message();
  EXPECT_EQ(a.metrics.ticks, 5001);
  EXPECT_EQ(a.metrics.upper_bound, 100.0);
  EXPECT_EQ(a.series.values, b.series.values);
  auto other_seed = shorter;
  other_seed.push_back("seed=7");
  EXPECT_NE(RunScenario(ParseScenario(Builtin("ch2-sim"), "ch2.yaml", other_seed)).series.values, a.series.values);
}

/// Theorem 2.1's invariants of one run: V_σ <= V_M while lost, V_σ(t_u) <= V_T
/// at every loss, every regain within Δt_u, and no command limited by the base.
struct Invariants {
  int cycles = 0;
  std::int64_t violations = 0, late = 0, saturated_ticks = 0;
  bool diverged = false;
};

Invariants RunCertified(std::uint64_t seed, std::vector<std::string> overrides = {}) {
  overrides.push_back("seed=" + std::to_string(seed));
  const sim::SimulationResult r = RunScenario(ParseScenario(Builtin("ch2-certified"), "ch2-certified.yaml", overrides));
  Invariants out;
  out.cycles = r.metrics.cycles;
  out.violations = r.metrics.violations();
  out.late = r.metrics.late_reentries;
  out.saturated_ticks = r.saturation ? r.saturation->ticks : -1;
  out.diverged = r.divergence.diverged;
  return out;
}

// GIVEN ch2-certified WHEN seeds 1..16 THEN Theorem 2.1 holds at every loss
// (docs/VALIDATION.md: the same over 1000 seeds with `dwell sweep`).
TEST(Chapter2Scenario, GivenCh2CertifiedThenTheorem21HoldsAtEveryLossOfTheLandmark) {
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    SCOPED_TRACE(seed);
    const Invariants r = RunCertified(seed);
    EXPECT_FALSE(r.diverged);
    EXPECT_EQ(r.cycles, 4);  // four swerves, four losses and regains
    EXPECT_EQ(r.violations, 0);
    EXPECT_EQ(r.saturated_ticks, 0);  // c = v_max of (2-38) is a bound on |v1| the base never enforces
  }
}

// The negative control: a narrower camera stretches each loss past Δt_u (2-36); lateness is counted.
TEST(Chapter2Scenario, GivenANarrowerCameraThenTheLossesOutlastTheBudgetAndAreCountedLate) {
  const Invariants r = RunCertified(1, {"region.viewing_angle_rad=0.9"});
  EXPECT_EQ(r.cycles, 4);
  EXPECT_EQ(r.late, 4);
  EXPECT_GE(r.violations, 4);
}

}  // namespace
}  // namespace dwell::scenario
