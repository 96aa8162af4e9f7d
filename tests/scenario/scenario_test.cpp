// Scenario files: every built-in loads; every kind of bad input is one line
// naming the file, the line, the key, the value and the expectation.
#include "dwell/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "dwell/error.hpp"

namespace dwell::scenario {
namespace {

std::string Builtin(const std::string& name) {
  for (const auto& b : BuiltinScenarios()) {
    if (b.name == name) return std::string(b.text);
  }
  ADD_FAILURE() << "no built-in " << name;
  return {};
}

/// The error message of loading ch3-sim with `overrides`, or "(loaded)".
std::string ErrorWith(const std::vector<std::string>& overrides, const std::string& text = Builtin("ch3-sim")) {
  try {
    ParseScenario(text, "ch3.yaml", overrides);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(Scenario, EveryBuiltinLoadsWithItsDocumentedDesign) {
  ASSERT_EQ(BuiltinScenarios().size(), 8u);
  // Sorted by name, not by file path ("ch5-relay-learning" before "ch5-relay-learning-out-of-span").
  EXPECT_TRUE(std::is_sorted(BuiltinScenarios().begin(), BuiltinScenarios().end(),
                             [](const auto& a, const auto& b) { return a.name < b.name; }));
  for (const auto& b : BuiltinScenarios()) {
    SCOPED_TRACE(std::string(b.name));
    const Scenario s = ParseScenario(std::string(b.text), std::string(b.name) + ".yaml");
    EXPECT_EQ(s.name, b.name);
    EXPECT_FALSE(s.description.empty());
    EXPECT_TRUE(s.region->Contains(s.x0));
    EXPECT_EQ(s.metadata.at("design"), s.design);
    if (s.design == "chapter2") {  // tests/scenario/chapter2_scenario_test.cpp
      EXPECT_TRUE(s.unicycle.has_value());
      continue;
    }
    if (s.design == "chapter5-relay") {  // tests/scenario/chapter5_scenario_test.cpp
      ASSERT_TRUE(s.relay.has_value());
      EXPECT_EQ(s.relay->design.trajectory->dim(), s.dim);
      continue;
    }
    EXPECT_FALSE(s.unicycle.has_value());
    EXPECT_FALSE(s.relay.has_value());
    EXPECT_EQ(s.supervisor.trajectory->dim(), s.dim);
  }
}

TEST(Scenario, Ch3SimReadsTheSection36Values) {
  const Scenario s = LoadScenario("ch3-sim");
  EXPECT_EQ(s.dim, 3);
  EXPECT_EQ(s.supervisor.dwell.V_M, 0.2025);
  EXPECT_EQ(s.supervisor.dwell.V_T, 1e-4);
  EXPECT_EQ(s.supervisor.dwell.lipschitz, 0.5);  // ‖0.5 I‖₂
  // d uniform in [0, 0.06] per component: ‖d‖_∞ <= 0.06 for the sgn term, ‖d‖₂ <= 0.06 √3 for the growth.
  EXPECT_DOUBLE_EQ(s.supervisor.observer.d_bar, 0.06);
  EXPECT_DOUBLE_EQ(s.supervisor.dwell.d_bar, 0.06 * std::sqrt(3.0));
  // Cushion ‖Φ‖ = 2 √V_M = 0.9 (§3.5).
  EXPECT_DOUBLE_EQ(s.supervisor.trajectory->options().cushion_depth_m, 0.9);
}

TEST(Scenario, DesignIsInferredFromTheConditionWhenAbsent) {
  const std::map<std::string, std::string> expected = {{"ch3-quadcopter", "chapter3"},
                                                       {"ch3-sim", "chapter3"},
                                                       {"ch4-observer", "chapter4-observer"},
                                                       {"ch4-reset", "chapter4-reset"}};
  for (const auto& [name, design] : expected) {
    SCOPED_TRACE(name);
    const std::string text = Builtin(name);
    ASSERT_EQ(text.find("\ndesign:"), std::string::npos) << "the built-ins rely on the inference";
    const Scenario inferred = ParseScenario(text, name + ".yaml");
    EXPECT_EQ(inferred.metadata.at("design"), design);
    // Stating the same design changes nothing but the saved text.
    const Scenario stated = ParseScenario("design: " + design + "\n" + text, name + ".yaml");
    nlohmann::json a = inferred.metadata, b = stated.metadata;
    EXPECT_EQ(a, b);
    EXPECT_EQ(stated.supervisor.dwell.condition, inferred.supervisor.dwell.condition);
  }
}

TEST(Scenario, DesignInconsistentWithTheConditionIsOneLineAtTheDesignKey) {
  const std::string text = "# mine\n\ndesign: chapter3\n" + Builtin("ch4-reset");
  EXPECT_EQ(ErrorWith({}, text), "ch3.yaml:3: design = chapter3; dwell.condition rem4.2-reset belongs to design chapter4-reset");
  const std::string observer = ErrorWith({"design=chapter4-observer"});
  EXPECT_NE(observer.find("design = chapter4-observer; dwell.condition thm3.1 belongs to design chapter3"), std::string::npos)
      << observer;
  const std::string unknown = ErrorWith({"design=chapter9"});
  EXPECT_NE(unknown.find("design = chapter9; expected one of: chapter2, chapter3, chapter4-observer, chapter4-reset"),
            std::string::npos)
      << unknown;
  EXPECT_EQ(ErrorWith({"design=chapter3"}), "(loaded)");
}

TEST(Scenario, BoundMappingReadsNormBoundsIntoV) {
  const Scenario e = LoadScenario("ch3-quadcopter");  // bound_mapping: e, V = (b/2)²
  EXPECT_DOUBLE_EQ(e.supervisor.dwell.V_M, 0.2025);
  EXPECT_DOUBLE_EQ(e.supervisor.dwell.V_T, 0.0049);
  const Scenario z = LoadScenario("ch3-quadcopter", {"dwell.bound_mapping=z", "planner.cushion_depth=1.0"});
  EXPECT_DOUBLE_EQ(z.supervisor.dwell.V_M, 0.405);  // ½ 0.9²
  EXPECT_DOUBLE_EQ(z.supervisor.dwell.V_T, 0.0098);
}

TEST(Scenario, OverridesApplyAndAreSavedInTheScenarioText) {
  const Scenario s = LoadScenario("ch3-sim", {"dwell.V_T=2e-4", "seed=9"});
  EXPECT_EQ(s.supervisor.dwell.V_T, 2e-4);
  EXPECT_EQ(s.simulation.seed, 9u);
  EXPECT_NE(s.yaml.find("V_T: 2e-4"), std::string::npos) << s.yaml;
}

TEST(Scenario, UnknownKeysAreErrorsWithTheirLine) {
  const std::string text = Builtin("ch3-sim");
  EXPECT_EQ(ErrorWith({}, text + "colour: red\n"),
            "ch3.yaml:" + std::to_string(std::count(text.begin(), text.end(), '\n') + 1) +
                ": unknown key colour; expected one of: controller, description, design, disturbance, duration_s, dwell, "
                "estimator, initial, name, odometry, output, path, planner, plant, region, seed, sensor, state_dim, "
                "timing");
  const std::string nested = ErrorWith({"planner.wieghts=[0, 0.3, 0.4, 0.3]"});
  EXPECT_NE(nested.find("unknown key planner.wieghts"), std::string::npos) << nested;
}

TEST(Scenario, OutOfRangeWrongTypeAndMissingValuesAreOneLineErrors) {
  const std::string gain = ErrorWith({"estimator.gain=-1"});
  EXPECT_NE(gain.find("ch3.yaml:"), std::string::npos);
  EXPECT_NE(gain.find("estimator.gain = -1; expected > 0"), std::string::npos) << gain;
  const std::string type = ErrorWith({"region.radius=big"});
  EXPECT_NE(type.find("region.radius = big; expected a finite number"), std::string::npos) << type;
  const std::string choice = ErrorWith({"dwell.condition=thm9"});
  EXPECT_NE(choice.find("dwell.condition = thm9; expected one of: thm2.1, thm3.1, rem3.1"), std::string::npos) << choice;
  const std::string vt = ErrorWith({"dwell.V_T=0.3"});
  EXPECT_NE(vt.find("V_T = 0.3 must be < V_M = 0.2025"), std::string::npos) << vt;
  const std::string size = ErrorWith({"initial.x=[0, 0]"});
  EXPECT_NE(size.find("initial.x = [0, 0]; expected a list of 3 numbers"), std::string::npos) << size;
  for (const std::string& message : {gain, type, choice, vt, size}) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Scenario, PlantIntegratorIsAnOptionWithDormandPrinceByDefault) {
  const Scenario dopri = LoadScenario("ch3-sim");
  EXPECT_EQ(dopri.simulation.plant.method, sim::PlantMethod::kDormandPrince);
  const Scenario rk4 = LoadScenario("ch3-sim", {"timing.plant_integrator=rk4", "timing.plant_substeps=2"});
  EXPECT_EQ(rk4.simulation.plant.method, sim::PlantMethod::kRungeKutta4);
  EXPECT_EQ(rk4.simulation.plant.substeps, 2);
  const std::string method = ErrorWith({"timing.plant_integrator=euler"});
  EXPECT_NE(method.find("timing.plant_integrator = euler; expected one of: dopri5, rk4"), std::string::npos) << method;
  const std::string substeps = ErrorWith({"timing.plant_substeps=0"});
  EXPECT_NE(substeps.find("timing.plant_substeps = 0; expected >= 1"), std::string::npos) << substeps;
}

TEST(Scenario, BothPlantIntegratorsGiveTheSameCh3SimCycles) {
  // RK4 at 1 ms and adaptive Dormand-Prince agree to far below anything the
  // metrics resolve (the plant is ẋ = 0.5 x + v + d with v, d held per tick).
  const sim::SimulationResult dopri = RunScenario(LoadScenario("ch3-sim", {"duration_s=6"}));
  const sim::SimulationResult rk4 = RunScenario(LoadScenario("ch3-sim", {"duration_s=6", "timing.plant_integrator=rk4"}));
  ASSERT_EQ(dopri.cycles.size(), rk4.cycles.size());
  ASSERT_GE(dopri.cycles.size(), 2u);
  for (std::size_t i = 0; i < dopri.cycles.size(); ++i) {
    EXPECT_NEAR(dopri.cycles[i].exit_s, rk4.cycles[i].exit_s, 1e-6);
    EXPECT_NEAR(dopri.cycles[i].entry_s, rk4.cycles[i].entry_s, 1e-6);
    EXPECT_NEAR(dopri.cycles[i].planned_max_dwell_s, rk4.cycles[i].planned_max_dwell_s, 1e-6);
  }
  EXPECT_NEAR(dopri.metrics.peak_V, rk4.metrics.peak_V, 1e-6);
}

TEST(Scenario, GeometryThatBreaksTheDesignIsRejected) {
  const std::string outside = ErrorWith({"initial.x=[1.5, 0, 0]"});
  EXPECT_NE(outside.find("initial.x lies outside the feedback region"), std::string::npos) << outside;
  const std::string cushion = ErrorWith({"dwell.V_M=0.5"});  // 2 √0.5 = 1.41 > radius 1
  EXPECT_NE(cushion.find("planner.cushion_depth"), std::string::npos) << cushion;
  EXPECT_NE(cushion.find("exceeds the region's largest cushion 1"), std::string::npos) << cushion;
  const std::string weights = ErrorWith({"planner.weights=[0, 0.5, 0.5, 0.5]"});
  EXPECT_NE(weights.find("ch3.yaml:"), std::string::npos) << weights;
  EXPECT_NE(weights.find("weights"), std::string::npos) << weights;
}

// docs/SCENARIOS.md's key tables are generated from the field descriptions:
// between "<!-- keys: SECTION -->" and "<!-- end keys -->" the file holds
// exactly KeyTables()'s table. DWELL_UPDATE_DOCS=1 rewrites them instead.
TEST(Scenario, ScenariosDocTablesAreTheFieldDescriptions) {
  const std::string path = DWELL_SCENARIOS_DOC;
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string doc = buffer.str();
  const bool update = std::getenv("DWELL_UPDATE_DOCS") != nullptr;
  const std::string end_marker = "<!-- end keys -->";
  for (const auto& [section, table] : KeyTables()) {
    SCOPED_TRACE(section);
    const std::string begin_marker = "<!-- keys: " + section + " -->\n";
    const auto begin = doc.find(begin_marker);
    ASSERT_NE(begin, std::string::npos) << "no " << begin_marker << " in " << path;
    const auto start = begin + begin_marker.size();
    const auto end = doc.find(end_marker, start);
    ASSERT_NE(end, std::string::npos) << "no " << end_marker << " after " << begin_marker;
    if (update) {
      doc.replace(start, end - start, table);
    } else {
      EXPECT_EQ(doc.substr(start, end - start), table)
          << path << " differs from the field descriptions; regenerate with DWELL_UPDATE_DOCS=1 "
          << "build/release/tests/scenario/scenario_test --gtest_filter='*ScenariosDoc*'";
    }
  }
  if (update) std::ofstream(path) << doc;
}

TEST(Scenario, FieldDescriptionsRecordTheRunValuesInTheMetadata) {
  const Scenario s = LoadScenario("ch3-sim", {"sensor.noise_std=0.01", "timing.plant_integrator=rk4",
                                              "planner.min_inside_s=0.2", "odometry.enabled=true"});
  const nlohmann::json& m = s.metadata;
  EXPECT_EQ(m.at("timing").at("plant_integrator"), "rk4");
  EXPECT_EQ(m.at("timing").at("control_period_s"), s.simulation.control_period_s);
  EXPECT_EQ(m.at("sensor").at("noise_std"), 0.01);
  EXPECT_EQ(m.at("sensor").at("period_s"), s.simulation.control_period_s);  // auto
  EXPECT_EQ(m.at("odometry").at("enabled"), true);
  EXPECT_EQ(m.at("output").at("record_every"), s.simulation.record_every);
  EXPECT_EQ(m.at("planner").at("min_inside_s"), 0.2);
  EXPECT_EQ(s.supervisor.trajectory->options().min_inside_duration_s, 0.2);
  EXPECT_EQ(m.at("planner").at("cushion_depth"), 0.9);  // auto: 2 √V_M
  EXPECT_EQ(m.at("planner").at("blend"), "smootherstep");
  EXPECT_EQ(m.at("planner").at("min_dwell_clock"), "physical_entry");
  EXPECT_EQ(m.at("planner").at("feedback_timeout_s"), 1.5 * s.simulation.sensor.period_s);
  // A described key rejects a bad value with the reader's message, at its key.
  EXPECT_NE(ErrorWith({"sensor.dropout_probability=1"}).find("sensor.dropout_probability = 1; expected in [0, 1)"),
            std::string::npos);
  EXPECT_NE(ErrorWith({"planner.blend=cubic"}).find("planner.blend = cubic; expected one of: smootherstep, linear"),
            std::string::npos);
  EXPECT_NE(ErrorWith({"planner.intermediate_components=[0, 3]"})
                .find("planner.intermediate_components = 3; expected component indices in [0, 3)"),
            std::string::npos);
  EXPECT_NE(ErrorWith({"sensor.period_s=soon"}).find("sensor.period_s = soon; expected a finite number"),
            std::string::npos);
}

// GIVEN ch3-sim seed 1 WHEN run with the default hold point (inside F by
// the derived margin) THEN it never leaves F before its planned minimum
// dwell and meets the threshold at every exit, at §3.6's V_T and at
// V_T = 3e-8; WHEN run with planner.hold_point: boundary (x_b on ∂F, as
// (3-24) prints) THEN it reproduces the earlier runs: it leaves F early in
// every cycle (11 shortfalls), and at V_T = 3e-8 once above the threshold at
// the supervisor's t_u (twice when the exit was read at the longest spell's).
TEST(Scenario, TheHoldPointInsideFKeepsTheMinimumDwellAndTheThreshold) {
  struct Case {
    std::vector<std::string> overrides;
    int shortfalls, threshold_violations;
  };
  for (const Case& c : {Case{{}, 0, 0}, Case{{"dwell.V_T=3e-8"}, 0, 0}, Case{{"planner.hold_point=boundary"}, 11, 0},
                        Case{{"planner.hold_point=boundary", "dwell.V_T=3e-8"}, 7, 1}}) {
    const sim::SimulationResult r = RunScenario(LoadScenario("ch3-sim", c.overrides));
    const std::string what = c.overrides.empty() ? "defaults" : c.overrides.back();
    EXPECT_EQ(r.metrics.min_dwell_shortfalls, c.shortfalls) << what;
    EXPECT_EQ(r.metrics.threshold_violations, c.threshold_violations) << what;
    EXPECT_EQ(r.metrics.bound_violation_cycles, 0) << what;
  }
}

// GIVEN the built-ins WHEN loaded THEN planner.hold_margin (auto) is the one
// DeriveHoldMargin gives for the scenario's bounds (2√V_M, 2√V_T in ch. 3;
// e_M, ê_T in ch. 4; 0 for the reset design, which has no inside phase), it
// is in the run's metadata, and a given margin or hold point is kept.
TEST(Scenario, TheHoldMarginIsDerivedFromTheBounds) {
  const Scenario ch3 = LoadScenario("ch3-sim", {});
  const double ch3_margin = planning::DeriveHoldMargin(0.9, 0.02, 0.9, planning::BlendKind::kSmootherStep);
  EXPECT_NEAR(ch3_margin, 0.023436, 1e-6);
  EXPECT_EQ(ch3.supervisor.trajectory->options().hold_point, planning::HoldPoint::kInside);
  EXPECT_DOUBLE_EQ(ch3.supervisor.trajectory->options().hold_margin_m, ch3_margin);
  EXPECT_EQ(ch3.metadata.at("planner").at("hold_point"), "inside");
  EXPECT_DOUBLE_EQ(ch3.metadata.at("planner").at("hold_margin").get<double>(), ch3_margin);
  const Scenario tight = LoadScenario("ch3-sim", {"dwell.V_T=3e-8"});
  EXPECT_DOUBLE_EQ(tight.supervisor.trajectory->options().hold_margin_m,
                   planning::DeriveHoldMargin(0.9, 2.0 * std::sqrt(3e-8), 0.9, planning::BlendKind::kSmootherStep));
  const Scenario observer = LoadScenario("ch4-observer", {});
  EXPECT_DOUBLE_EQ(observer.supervisor.trajectory->options().hold_margin_m,
                   planning::DeriveHoldMargin(0.9, 0.14, 0.9, planning::BlendKind::kSmootherStep));
  EXPECT_EQ(LoadScenario("ch4-reset", {}).supervisor.trajectory->options().hold_margin_m, 0.0);
  const Scenario given = LoadScenario("ch3-sim", {"planner.hold_margin=0.05", "planner.hold_point=boundary"});
  EXPECT_EQ(given.supervisor.trajectory->options().hold_margin_m, 0.05);
  EXPECT_EQ(given.supervisor.trajectory->options().hold_point, planning::HoldPoint::kBoundary);
  // Bad values: one line at the key.
  const std::string point = ErrorWith({"planner.hold_point=centre"});
  EXPECT_NE(point.find("planner.hold_point = centre; expected one of: inside, boundary"), std::string::npos) << point;
  const std::string negative = ErrorWith({"planner.hold_margin=-0.1"});
  EXPECT_NE(negative.find("planner.hold_margin = -0.1; expected >= 0"), std::string::npos) << negative;
  const std::string deep = ErrorWith({"planner.hold_margin=1.5"});
  EXPECT_NE(deep.find("planner.hold_margin = 1.5 exceeds the region's largest cushion 1"), std::string::npos) << deep;
  for (const std::string& message : {point, negative, deep}) EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

/// The 1-based line of `key:` inside the top-level `section:` of `text`.
int LineIn(const std::string& text, const std::string& section, const std::string& key) {
  const auto at_section = text.find("\n" + section + ":\n");
  const auto at_key = text.find("\n  " + key + ":", at_section);
  if (at_section == std::string::npos || at_key == std::string::npos) return -1;
  return static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at_key) + 1, '\n')) + 1;
}

TEST(Scenario, EachGainIsRejectedAtItsOwnKey) {
  const std::string ch3 = Builtin("ch3-sim");
  // The observer gain must exceed the model's Lipschitz constant c = 0.5 (Theorem 3.1), at estimator.gain.
  EXPECT_EQ(ErrorWith({"estimator.gain=0.3"}, ch3),
            "ch3.yaml:" + std::to_string(LineIn(ch3, "estimator", "gain")) +
                ": estimator.gain = 0.3; expected > lipschitz constant c = 0.5 (Theorem 3.1)");
  EXPECT_EQ(ErrorWith({"controller.gain=0"}, ch3),
            "ch3.yaml:" + std::to_string(LineIn(ch3, "controller", "gain")) + ": controller.gain = 0; expected > 0");
  // Chapter 4 (Section 4.5): c from dwell.lipschitz; and e_M >= 2 ê_T (Section 4.3) at dwell.e_M.
  const std::string ch4 = Builtin("ch4-observer");
  EXPECT_EQ(ErrorWith({"dwell.lipschitz=5"}, ch4),
            "ch3.yaml:" + std::to_string(LineIn(ch4, "estimator", "gain")) +
                ": estimator.gain = 4; expected > lipschitz constant c = 5 (Section 4.5)");
  EXPECT_EQ(ErrorWith({"dwell.ehat_T=0.5"}, ch4),
            "ch3.yaml:" + std::to_string(LineIn(ch4, "dwell", "e_M")) +
                ": e_M = 0.9; expected >= 2 ehat_T = 1 (Section 4.3)");
  // Reset maps have no observer: no observer gain to check.
  EXPECT_EQ(ErrorWith({"dwell.lipschitz=5", "planner.cushion_depth=0.5"}, Builtin("ch4-reset")), "(loaded)");
}

TEST(Scenario, NotYamlAndNoSuchScenario) {
  EXPECT_NE(ErrorWith({}, "name: [unclosed\n").find("ch3.yaml:"), std::string::npos);
  try {
    LoadScenario("no-such-scenario");
    ADD_FAILURE() << "loaded";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("built-in: ch2-certified, ch2-sim, ch3-quadcopter, ch3-sim, ch4-observer, ch4-reset"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dwell::scenario
