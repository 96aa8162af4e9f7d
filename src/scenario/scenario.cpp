#include "dwell/scenario/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "dwell/error.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/planning/polyline_path.hpp"
#include "dwell/regions/ball.hpp"
#include "dwell/regions/polygon.hpp"
#include "dwell/regions/union.hpp"
#include "dwell/scenario/yaml_reader.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/run_output.hpp"

namespace dwell::scenario {
namespace {

/// Runs `build`; a std::invalid_argument from a constructor becomes an error
/// at `key` of `reader` (file and line).
template <class F>
auto Within(YamlReader& reader, const std::string& key, F&& build) {
  try {
    return build();
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    if (what.find(reader.file() + ":") == 0) throw;
    reader.Fail(key, fmt::format("{}: {}", reader.Dotted(key), what));
  } catch (const std::invalid_argument& e) {
    reader.Fail(key, fmt::format("{}: {}", reader.Dotted(key), e.what()));
  }
}

std::vector<int> Components(YamlReader& r, const std::string& key, int dim, std::vector<int> fallback) {
  std::vector<double> raw = r.Numbers(key, -1, std::vector<double>(fallback.begin(), fallback.end()));
  std::vector<int> out;
  for (double c : raw) {
    if (c != std::floor(c) || c < 0 || c >= dim) {
      r.Fail(key, fmt::format("{} = {}; expected component indices in [0, {})", r.Dotted(key), c, dim));
    }
    out.push_back(static_cast<int>(c));
  }
  return out;
}

std::shared_ptr<const models::Drift> ReadDrift(YamlReader r, int n) {
  const std::string kind = r.Choice("drift", {"zero", "linear"});
  std::shared_ptr<const models::Drift> drift;
  if (kind == "zero") {
    drift = Within(r, "drift", [&] { return std::make_shared<const models::ZeroDrift>(n); });
  } else {
    const Mat A = r.Matrix("A", n);
    drift = Within(r, "A", [&] { return std::make_shared<const models::LinearDrift>(A); });
  }
  r.RejectUnknownKeys();
  return drift;
}

regions::ShapedRegionPtr ReadRegion(YamlReader r, int n, nlohmann::json& geometry) {
  const std::string type = r.Choice("type", {"disc", "polygon", "union"});
  regions::ShapedRegionPtr region;
  geometry = {{"type", type}};
  if (type == "disc") {
    const auto components = Components(r, "components", n, {0, 1});
    const Vec center = r.Vector("center", static_cast<int>(components.size()), Vec::Zero(static_cast<int>(components.size())));
    const double radius = r.Number("radius", std::nullopt, "> 0");
    region = Within(r, "type", [&] { return std::make_shared<const regions::BallRegion>(n, components, center, radius); });
    geometry["components"] = components;
    geometry["center"] = std::vector<double>(center.data(), center.data() + center.size());
    geometry["radius"] = radius;
  } else if (type == "polygon") {
    const auto components = Components(r, "components", n, {0, 1});
    if (components.size() != 2) r.Fail("components", "region.components: a polygon needs exactly 2 components");
    std::vector<Eigen::Vector2d> vertices;
    const auto points = r.Points2("vertices", 3);
    for (const auto& p : points) vertices.emplace_back(p[0], p[1]);
    geometry["components"] = components;
    geometry["vertices"] = points;
    region = Within(r, "vertices", [&] {
      return std::make_shared<const regions::PolygonRegion>(n, std::array<int, 2>{components[0], components[1]}, vertices);
    });
  } else {
    std::vector<regions::ShapedRegionPtr> members;
    geometry["members"] = nlohmann::json::array();
    for (YamlReader& member : r.Children("members")) {
      nlohmann::json member_geometry;
      members.push_back(ReadRegion(member, n, member_geometry));
      geometry["members"].push_back(member_geometry);
    }
    region = Within(r, "members", [&] { return std::make_shared<const regions::UnionRegion>(members); });
  }
  r.RejectUnknownKeys();
  return region;
}

planning::PlanarEmbedding ReadEmbedding(YamlReader& r, int n) {
  planning::PlanarEmbedding e;
  e.dim = n;
  const auto components = Components(r, "components", n, {0, 1});
  if (components.size() != 2) r.Fail("components", fmt::format("{}: a planar path needs exactly 2 components", r.Dotted("components")));
  e.x_component = components[0];
  e.y_component = components[1];
  e.heading_component = r.Integer("heading_component", -1);
  e.constant_values = r.Vector("constant", n, Vec::Zero(n));
  return e;
}

planning::PathPtr ReadPath(YamlReader r, int n, nlohmann::json& geometry) {
  const std::string type = r.Choice("type", {"circle", "polyline"});
  planning::PathPtr path;
  geometry = {{"type", type}};
  if (type == "circle") {
    planning::CirclePathOptions o;
    const Vec center = r.Vector("center", 2, Vec::Zero(2));
    o.center_x_m = center[0];
    o.center_y_m = center[1];
    o.radius_m = r.Number("radius", std::nullopt, "> 0");
    o.angular_rate_rad_s = r.Number("angular_rate");
    o.initial_phase_rad = r.Number("phase", 0.0);
    o.embedding = ReadEmbedding(r, n);
    path = Within(r, "type", [&] { return std::make_shared<const planning::CirclePath>(o); });
    geometry["center"] = {o.center_x_m, o.center_y_m};
    geometry["radius"] = o.radius_m;
    geometry["angular_rate"] = o.angular_rate_rad_s;
    geometry["components"] = {o.embedding.x_component, o.embedding.y_component};
  } else {
    planning::PolylinePathOptions o;
    o.waypoints = r.Points2("waypoints", 2);
    o.speed_mps = r.Number("speed", std::nullopt, "> 0");
    o.closed = r.Flag("closed", false);
    o.initial_arc_length_m = r.Number("initial_arc_length", 0.0);
    o.embedding = ReadEmbedding(r, n);
    path = Within(r, "type", [&] { return std::make_shared<const planning::PolylinePath>(o); });
    geometry["waypoints"] = o.waypoints;
    geometry["closed"] = o.closed;
    geometry["speed"] = o.speed_mps;
    geometry["components"] = {o.embedding.x_component, o.embedding.y_component};
  }
  r.RejectUnknownKeys();
  return path;
}

/// "auto" or a number.
std::optional<double> AutoOrNumber(YamlReader& r, const std::string& key, const std::string& rule) {
  if (r.Has(key)) {
    YamlReader probe = r;
    try {
      if (probe.String(key) == "auto") {
        r.String(key);
        return std::nullopt;
      }
    } catch (const InvalidParameter&) {
    }
    return r.Number(key, std::nullopt, rule);
  }
  r.String(key, "auto");
  return std::nullopt;
}

sim::DisturbanceConfig ReadDisturbance(YamlReader r, int n, double control_period_s) {
  sim::DisturbanceConfig d;
  d.kind = sim::ParseDisturbanceKind(
      r.Choice("kind", {"none", "uniform", "truncated_normal", "norm_bounded"}, std::string("none")));
  d.period_s = AutoOrNumber(r, "period_s", "> 0").value_or(control_period_s);
  d.scale = r.Number("scale", 1.0, ">= 0");
  switch (d.kind) {
    case sim::DisturbanceKind::kNone: break;
    case sim::DisturbanceKind::kUniform:
      d.low = r.Vector("low", n);
      d.high = r.Vector("high", n);
      break;
    case sim::DisturbanceKind::kTruncatedNormal:
      d.mean = r.Vector("mean", n, Vec::Zero(n));
      d.sigma = r.Number("sigma", std::nullopt, "> 0");
      d.bound = r.Number("bound", std::nullopt, "> 0");
      break;
    case sim::DisturbanceKind::kNormBounded: d.bound = r.Number("bound", std::nullopt, ">= 0"); break;
  }
  if (auto error = d.Validate(n); !error.empty()) r.Fail("kind", "disturbance." + error);
  r.RejectUnknownKeys();
  return d;
}

/// The designs the registry's online conditions belong to, in the registry's order.
std::vector<std::string> DesignNames() {
  std::vector<std::string> names;
  for (const theory::BudgetCondition* c : theory::OnlineConditions()) {
    const std::string design(c->online->design);
    if (std::find(names.begin(), names.end(), design) == names.end()) names.push_back(design);
  }
  return names;
}

nlohmann::json RegionJson(const regions::ShapedRegion& region, const nlohmann::json& geometry) {
  const regions::Ball ball = region.InscribedBall();
  return {{"description", region.Describe()},
          {"geometry", geometry},
          {"inscribed_center", std::vector<double>(ball.center.data(), ball.center.data() + ball.center.size())},
          {"inscribed_radius", ball.radius}};
}

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter("", fmt::format("{}:{}: not valid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw InvalidParameter("", fmt::format("{}: expected a mapping of sections (plant, region, ...)", source));
  for (const auto& assignment : overrides) ApplyOverride(root, assignment);

  Scenario s;
  s.source = source;
  s.yaml = YAML::Dump(root) + "\n";
  YamlReader r(root, source);
  s.name = r.String("name");
  s.description = r.String("description", "");
  const int n = s.dim = r.Integer("state_dim", std::nullopt, ">= 1");
  if (n > kMaxStateDim) r.Fail("state_dim", fmt::format("state_dim = {}; expected <= {}", n, kMaxStateDim));

  // Timing first: other sections default to the control period.
  YamlReader timing = r.Child("timing");
  s.simulation.control_period_s = timing.Number("control_period_s", std::nullopt, "> 0");
  s.simulation.plant.method = sim::ParsePlantMethod(timing.Choice("plant_integrator", {"dopri5", "rk4"}, "dopri5"));
  s.simulation.plant.substeps = timing.Integer("plant_substeps", 1, ">= 1");
  s.simulation.plant.relative = timing.Number("plant_rtol", 1e-8, "> 0");
  s.simulation.plant.absolute = timing.Number("plant_atol", 1e-10, "> 0");
  s.simulation.plant.samples_per_step = timing.Integer("crossing_samples", 8, ">= 1");
  timing.RejectUnknownKeys();
  s.simulation.duration_s = r.Number("duration_s", std::nullopt, "> 0");
  s.simulation.seed = r.Seed("seed", 1);
  const double T = s.simulation.control_period_s;

  s.plant = ReadDrift(r.Child("plant"), n);
  s.model = r.Has("model") ? ReadDrift(r.Child("model"), n) : s.plant;
  {
    YamlReader initial = r.Child("initial");
    s.x0 = initial.Vector("x", n);
    s.x_hat0 = initial.Vector("x_hat", n, s.x0);
    initial.RejectUnknownKeys();
  }
  nlohmann::json region_geometry, path_geometry;
  const regions::ShapedRegionPtr shaped_region = ReadRegion(r.Child("region"), n, region_geometry);  // the planner's view
  s.region = shaped_region;
  s.path = ReadPath(r.Child("path"), n, path_geometry);
  s.simulation.disturbance = ReadDisturbance(r.Child("disturbance", true), n, T);
  {
    YamlReader sensor = r.Child("sensor", true);
    s.simulation.sensor.period_s = AutoOrNumber(sensor, "period_s", "> 0").value_or(T);
    s.simulation.sensor.noise_std = sensor.Number("noise_std", 0.0, ">= 0");
    s.simulation.sensor.dropout_probability = sensor.Number("dropout_probability", 0.0, "in [0, 1)");
    sensor.RejectUnknownKeys();
    YamlReader odometry = r.Child("odometry", true);
    s.simulation.odometry.enabled = odometry.Flag("enabled", false);
    s.simulation.odometry.noise_std = odometry.Number("noise_std", 0.0, ">= 0");
    odometry.RejectUnknownKeys();
    YamlReader output = r.Child("output", true);
    s.simulation.record_every = output.Integer("record_every", 1, ">= 1");
    output.RejectUnknownKeys();
  }
  if (auto error = s.simulation.Validate(); !error.empty()) r.Fail("timing", error);

  // The disturbance the design assumes: the bounds of the unscaled distribution.
  sim::DisturbanceConfig assumed = s.simulation.disturbance;
  assumed.scale = 1.0;
  const sim::Disturbance nominal(assumed, n, 0);

  auto& sup = s.supervisor;
  sup.model = s.model;
  YamlReader dwell = r.Child("dwell");
  std::vector<std::string> online_conditions;  // the registry's (theory/budget.hpp)
  for (const theory::BudgetCondition* c : theory::OnlineConditions()) online_conditions.push_back(c->name);
  const std::string condition = dwell.Choice("condition", online_conditions);
  sup.dwell.condition = supervisor::ParseDwellCondition(condition);
  // design: one of the registry's designs; absent, the condition's (every file before the key loads unchanged).
  const std::string_view condition_design = theory::OnlineFormOf(sup.dwell.condition).design;
  const std::string design_name = r.Choice("design", DesignNames(), std::string(condition_design));
  if (design_name != condition_design) {
    r.Fail("design", fmt::format("design = {}; dwell.condition {} belongs to design {}", design_name, condition,
                                 condition_design));
  }
  const bool chapter3 = supervisor::BoundsLyapunovValue(sup.dwell.condition);
  const bool reset = supervisor::UsesResetMap(sup.dwell.condition);
  // (3-1): ‖d‖ <= d̄ (Euclidean) drives the growth of the estimation error (3-19), (4-9).
  sup.dwell.d_bar = AutoOrNumber(dwell, "d_bar", ">= 0").value_or(nominal.NormBound());
  sup.dwell.lipschitz = AutoOrNumber(dwell, "lipschitz", ">= 0").value_or(s.model->LipschitzConstant());
  double cushion_auto = 0.0;
  std::string mapping = "given";
  if (chapter3) {
    if (dwell.Has("V_M") || dwell.Has("V_T")) {
      sup.dwell.V_M = dwell.Number("V_M", std::nullopt, "> 0");
      sup.dwell.V_T = dwell.Number("V_T", std::nullopt, "> 0");
    } else {
      // Bounds b on an error norm: "e" reads V = (b/2)² from ‖e‖ <= 2√V (§3.5, gives §3.6's
      // V_M = 0.2025 for 0.9); "z" reads V = ½b² from V_σ = ½‖z‖² (3-13).
      mapping = dwell.Choice("bound_mapping", {"e", "z"}, std::string("e"));
      const double bM = dwell.Number("e_M", std::nullopt, "> 0");
      const double bT = dwell.Number("e_T", std::nullopt, "> 0");
      const auto to_V = [&](double b) { return mapping == "e" ? 0.25 * b * b : 0.5 * b * b; };
      sup.dwell.V_M = to_V(bM);
      sup.dwell.V_T = to_V(bT);
    }
    if (!(sup.dwell.V_T < sup.dwell.V_M)) dwell.Fail("V_T", fmt::format("dwell: V_T = {} must be < V_M = {}", sup.dwell.V_T, sup.dwell.V_M));
    cushion_auto = 2.0 * std::sqrt(sup.dwell.V_M);  // ‖e‖ <= 2√V_M (§3.5)
  } else {
    sup.dwell.e_M = dwell.Number("e_M", std::nullopt, "> 0");
    if (!reset) sup.dwell.ehat_T = dwell.Number("ehat_T", std::nullopt, "> 0");
    cushion_auto = sup.dwell.e_M;  // ‖Φ‖ >= e_M (4-16)
  }
  dwell.RejectUnknownKeys();

  YamlReader controller = r.Child("controller");
  sup.dwell.tracking_gain = controller.Number("gain", std::nullopt, "> 0");
  sup.controller_epsilon = controller.Number("epsilon", 0.02, "> 0");
  controller.RejectUnknownKeys();
  YamlReader estimator = r.Child("estimator", reset);
  if (!reset) {
    const std::string form = estimator.Choice("form", {"sliding_mode", "high_gain"}, std::string("sliding_mode"));
    sup.observer_form = form == "high_gain" ? estimation::RobustifyingForm::kHighGain : estimation::RobustifyingForm::kSlidingMode;
    sup.dwell.observer_gain = estimator.Number("gain", std::nullopt, "> 0");
    // The sgn term needs the per-component bound ‖d‖_∞ (FIDELITY.md).
    sup.observer_d_bar = AutoOrNumber(estimator, "d_bar", ">= 0").value_or(nominal.ComponentBound());
    sup.observer_epsilon = estimator.Number("epsilon", 0.1, "> 0");
  }
  sup.estimator_substeps = estimator.Integer("substeps", 1, ">= 1");
  estimator.RejectUnknownKeys();
  if (auto error = sup.dwell.Validate(); !error.empty()) {
    const std::string key = error.substr(0, error.find(' '));
    YamlReader& owner = key == "tracking_gain" ? controller : key == "observer_gain" ? estimator : dwell;
    owner.Fail(key == "tracking_gain" || key == "observer_gain" ? "gain" : key, error);
  }

  YamlReader planner = r.Child("planner", true);
  planning::SwitchingTrajectoryOptions o;
  const auto weights = planner.Numbers("weights", 4, std::vector<double>{0.0, 0.3, 0.4, 0.3});
  for (std::size_t i = 0; i < 4; ++i) o.partition_weights[i] = weights[i];
  const std::string blend = planner.Choice("blend", {"smootherstep", "linear"}, std::string("smootherstep"));
  o.blend = blend == "linear" ? planning::BlendKind::kLinear : planning::BlendKind::kSmootherStep;
  o.cushion_depth_m = AutoOrNumber(planner, "cushion_depth", "> 0").value_or(cushion_auto);
  o.intermediate_scale = planner.Number("intermediate_scale", 1.0, "in (0, 1]");
  o.intermediate_components = Components(planner, "intermediate_components", n, {0, 1});
  o.min_inside_duration_s = planner.Number("min_inside_s", 0.05, "> 0");
  const std::string clock = planner.Choice("min_dwell_clock", {"physical_entry", "end_of_return"}, std::string("physical_entry"));
  sup.min_dwell_clock = clock == "physical_entry" ? supervisor::MinDwellClock::kPhysicalEntry : supervisor::MinDwellClock::kEndOfReturn;
  sup.feedback_timeout_s = AutoOrNumber(planner, "feedback_timeout_s", "> 0").value_or(1.5 * s.simulation.sensor.period_s);
  if (o.cushion_depth_m > shaped_region->MaxCushionDepth()) {
    planner.Fail("cushion_depth", fmt::format("planner.cushion_depth = {} (auto: {} = {}) exceeds the region's largest cushion {}; "
                                              "set planner.cushion_depth <= {} (the bound then no longer guarantees re-entry)",
                                              o.cushion_depth_m, chapter3 ? "2 sqrt(V_M)" : "e_M", cushion_auto,
                                              shaped_region->MaxCushionDepth(), shaped_region->MaxCushionDepth()));
  }
  sup.trajectory = Within(planner, "weights", [&] {
    return std::make_shared<const planning::SwitchingTrajectory>(shaped_region, s.path, o);
  });
  planner.RejectUnknownKeys();
  if (auto error = sup.Validate(); !error.empty()) r.Fail("planner", "supervisor: " + error);
  r.RejectUnknownKeys();
  if (!s.region->Contains(s.x0)) {
    YamlReader initial = r.Child("initial");
    initial.Fail("x", "initial.x lies outside the feedback region (Assumption 3.2: the agent starts in F)");
  }

  const auto vec = [](const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  s.metadata = {
      {"scenario", s.name},
      {"description", s.description},
      {"source", s.source},
      {"seed", s.simulation.seed},
      {"state_dim", n},
      {"bound_mapping", mapping},
      {"d_bar", sup.dwell.d_bar},
      {"observer_d_bar", sup.observer_d_bar},
      {"lipschitz", sup.dwell.lipschitz},
      {"region", RegionJson(*shaped_region, region_geometry)},
      {"path", {{"description", s.path->Describe()}, {"geometry", path_geometry}}},
      {"planner", {{"weights", weights}, {"blend", blend}, {"cushion_depth", o.cushion_depth_m},
                   {"intermediate_scale", o.intermediate_scale}, {"min_dwell_clock", clock}}},
      {"x0", vec(s.x0)},
      {"x_hat0", vec(s.x_hat0)},
      {"control_period_s", T},
      {"duration_s", s.simulation.duration_s},
      {"record_every", s.simulation.record_every},
  };
  // The design's identity, its condition, bounds, phases and budget kinds, as the design states them.
  const nlohmann::json design = sim::DesignMetadata(supervisor::Supervisor(sup));
  for (const auto& [key, value] : design.items()) s.metadata[key] = value;
  return s;
}

Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  for (const auto& builtin : BuiltinScenarios()) {
    if (builtin.name == name_or_path) return ParseScenario(std::string(builtin.text), std::string(builtin.name) + ".yaml", overrides);
  }
  std::ifstream in(name_or_path);
  if (!in) {
    std::string names;
    for (const auto& b : BuiltinScenarios()) names += (names.empty() ? "" : ", ") + std::string(b.name);
    throw InvalidParameter("scenario", fmt::format("scenario '{}': no such built-in scenario or readable file (built-in: {})",
                                                   name_or_path, names));
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseScenario(text.str(), name_or_path, overrides);
}

sim::SimulationResult RunScenario(const Scenario& scenario) {
  supervisor::Supervisor supervisor(scenario.supervisor);
  return sim::Simulate(scenario.simulation, *scenario.plant, *scenario.region, supervisor, scenario.x0, scenario.x_hat0);
}

}  // namespace dwell::scenario
