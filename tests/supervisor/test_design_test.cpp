// The proof that a design plugs in: a design written here, from existing parts
// (chapter 3's observer (3-5)-(3-6) and predictor (3-7) with chapter 4's
// controller (4-17), on the switching trajectory (3-24) with Theorem 3.1's
// budgets), runs through sim::Simulate, the recorder, the cycle analysis, the
// run directory and the Python report with no change to sim/, scenario/ or
// python/.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dwell/control/generalized_tracking.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/run_output.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/supervisor/designs/holonomic_design.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::supervisor {
namespace {

namespace fs = std::filesystem;

/// Chapter 3's estimation and cycle, chapter 4's controller (4-17) on x_p = y in F, x̂ outside.
class ObserverWithGeneralizedController final : public HolonomicDesign<ObserverWithGeneralizedController> {
 public:
  explicit ObserverWithGeneralizedController(const HolonomicDesignConfig& config)
      : HolonomicDesign(config, {"test-ch3-observer-ch4-controller",
                                 "observer (3-5)-(3-6), predictor (3-7), controller (4-17), trajectory (3-24)",
                                 {"observer_on"}}),
        controller_(config_.model, config_.controller.gain, config_.dwell.d_bar, config_.controller.epsilon) {}

  void Control(double t, const Vec* measurement, HolonomicState& s, Vec& command) const {
    const Vec& x_p = measurement != nullptr ? *measurement : s.estimate.x_hat;
    config_.model->Evaluate(x_p, t, s.drift);
    controller_.ComputeWithDrift(s.drift, x_p, s.x_sigma, s.x_sigma_dot, command);  // (4-17)
    s.have_drift = &x_p == &s.estimate.x_hat;
  }
  void FillValues(const HolonomicState& s, const ErrorNorms&, DesignReport& report) const {
    report.design_values[0] = s.estimate.mode == estimation::FeedbackMode::kAvailable ? 1.0 : 0.0;
  }

 private:
  control::GeneralizedTrackingController controller_;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TestDesign, GivenADesignWrittenInATest_ThenItRunsThroughSimulateTheRecorderTheCyclesAndTheReport) {
  // The hold point on the boundary (the text's): with ch3-sim's default inside hold point this test's
  // (4-17) controller completes 1 cycle in 12 s (the supervisor waits in F for the threshold (2-34));
  // the point of this test is that a design plugs in, not how long it holds.
  const scenario::Scenario s = scenario::LoadScenario("ch3-sim", {"duration_s=8", "planner.hold_point=boundary"});
  Supervisor supervisor(std::make_shared<const ObserverWithGeneralizedController>(s.supervisor),
                        s.supervisor.feedback_timeout_s);
  const sim::SimulationResult result =
      sim::Simulate(s.simulation, *s.plant, *s.region, supervisor, s.x0, s.x_hat0);

  // The loop ran the design: excursions were planned, left and completed.
  EXPECT_GE(result.metrics.cycles, 2);
  ASSERT_FALSE(result.cycles.empty());
  EXPECT_GT(result.cycles.front().planned_max_dwell_s, 0.0);
  EXPECT_GT(result.cycles.front().actual_outside_s, 0.0);
  EXPECT_EQ(result.metrics.ticks, 8001);

  // It is not the chapter 3 design under another name: the commands differ.
  Supervisor chapter3(s.supervisor);
  const sim::SimulationResult reference = sim::Simulate(s.simulation, *s.plant, *s.region, chapter3, s.x0, s.x_hat0);
  EXPECT_NE(result.series.values, reference.series.values);

  // The run metadata comes from the design itself.
  nlohmann::json metadata = s.metadata;
  const nlohmann::json design = sim::DesignMetadata(supervisor);
  for (const auto& [key, value] : design.items()) metadata[key] = value;
  EXPECT_EQ(metadata.at("design"), "test-ch3-observer-ch4-controller");
  EXPECT_EQ(metadata.at("design_values"), nlohmann::json::array({"observer_on"}));
  EXPECT_EQ(metadata.at("condition"), "thm3.1");

  const fs::path dir = fs::path(::testing::TempDir()) / "dwell-test-design-run";
  fs::remove_all(dir);
  sim::WriteRunDirectory(dir, result, metadata, s.yaml);
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_NE(ReadText(dir / "summary.json").find("test-ch3-observer-ch4-controller"), std::string::npos);

  // The report, when Debian's Python with matplotlib is there (it is in CI).
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib: the report part is not run here";
  }
  const std::string command = "PYTHONPATH='" DWELL_PYTHON_DIR "' /usr/bin/python3 -m dwell.report --formats png '" + dir.string() +
                              "' > '" + (dir / "report.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadText(dir / "report.log");
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "figures" / "budget.png"));
  EXPECT_NE(ReadText(dir / "report.html").find("test-ch3-observer-ch4-controller"), std::string::npos);
}

}  // namespace
}  // namespace dwell::supervisor
