#pragma once
/// Scenarios: one YAML file describes a whole run (plant and model, feedback
/// region, path, estimator, controller, planner, dwell-time condition and
/// bounds, disturbance, sensor, timing, duration, seed, outputs). Loading
/// validates everything once: an unknown key, a missing key, a wrong type or
/// an out-of-range value is a one-line dwell::InvalidParameter
///   "ch3.yaml:14: estimator.gain = -1; expected > 0".
/// Built-in scenarios (scenarios/*.yaml, compiled in) reproduce the
/// dissertation's simulations and experiments; `docs/SCENARIOS.md` documents
/// every key.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/embedded_file.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/sim/unicycle_plant.hpp"
#include "dwell/supervisor/designs/relay_design.hpp"
#include "dwell/supervisor/designs/unicycle_design.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::scenario {

/// Chapter 2's parts (`design: chapter2`): the differential-drive base the
/// simulator integrates and the unicycle design the supervisor runs.
struct UnicycleParts {
  sim::UnicycleBaseConfig base;            ///< section `plant` (kind: unicycle)
  supervisor::UnicycleDesignConfig design; ///< path, controller, estimator, dwell
  double feedback_timeout_s = 0.0;         ///< the supervisor's (planner.feedback_timeout_s)
};

/// Chapter 5's relay (`design: chapter5-relay`, chapter5_scenario.cpp): the
/// design the supervisor runs and what only the simulator knows of the plant.
struct RelayParts {
  supervisor::RelayDesignConfig design;  ///< learning, controller, dwell, planner
  double feedback_timeout_s = 0.0;       ///< the supervisor's (planner.feedback_timeout_s)
  Eigen::MatrixXd true_weights;          ///< W of the true drift Wᵀσ(x) (+ a residual), (L+1)×n
  std::string variant;                   ///< plant.variant: "in_span" or "out_of_span"
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< file path, or "built-in NAME"
  std::string yaml;    ///< the scenario after --set overrides (saved as scenario.yaml)
  int dim = 0;
  /// The design's name in the condition registry: "chapter3", "chapter4-observer", "chapter4-reset", "chapter2"
  /// or "chapter5-relay".
  std::string design;
  /// The holonomic designs (chapters 3, 4, the chapter 5 relay): the drift of the true plant and the model's
  /// (null for the relay, whose model is its network Ŵᵀσ); both null for chapter 2.
  std::shared_ptr<const models::Drift> plant;  ///< the true plant
  std::shared_ptr<const models::Drift> model;  ///< what the agent assumes
  regions::RegionPtr region;  ///< feedback region (membership); the planner holds its shaped view (supervisor.trajectory)
  planning::PathPtr path;
  supervisor::SupervisorConfig supervisor;  ///< the holonomic designs' (unused for chapter 2 and the relay)
  std::optional<UnicycleParts> unicycle;    ///< chapter 2's, set exactly when design == "chapter2"
  std::optional<RelayParts> relay;          ///< chapter 5's, set exactly when design == "chapter5-relay"
  sim::SimulationConfig simulation;
  Vec x0, x_hat0;
  nlohmann::json metadata;  ///< geometry, bounds and design, for summary.json and the report
};

/// Built-in scenarios, sorted by name.
std::span<const EmbeddedFile> BuiltinScenarios();

/// Parses and validates `text` (from `source`, used in messages) after
/// applying `overrides` ("key=value" each, dotted keys).
Scenario ParseScenario(const std::string& text, const std::string& source,
                       const std::vector<std::string>& overrides = {});

/// A built-in name or a path to a YAML file.
Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& overrides = {});

/// The key tables of docs/SCENARIOS.md for the sections read from field
/// descriptions (config_field.hpp): {section, Markdown table} for timing,
/// sensor, odometry, output, planner, estimator and controller, then chapter 2's
/// ("chapter2 plant", "chapter2 region", "chapter2 controller", "chapter2 estimator",
/// "chapter2 planner"), then the chapter 5 relay's ("chapter5 plant", "chapter5 learning",
/// "chapter5 controller", "chapter5 dwell", "chapter5 planner"), in that order. Reading, the run
/// metadata and these tables come from the same descriptions.
std::vector<std::pair<std::string, std::string>> KeyTables();

/// The supervisor the scenario's agent runs (its design, freshly reset).
supervisor::Supervisor MakeSupervisor(const Scenario& scenario);

/// Builds the supervisor (and for chapter 2 the base, seeded) and runs the simulation; for the
/// chapter 5 relay the result carries its per-excursion report (sim::RelayObserver).
sim::SimulationResult RunScenario(const Scenario& scenario);

}  // namespace dwell::scenario
