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
#include "field_archive.hpp"
#include "scenario_sections.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/relay_observer.hpp"
#include "dwell/sim/run_output.hpp"

namespace dwell::scenario {
namespace detail {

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

}  // namespace detail

namespace {

using detail::AutoOrNumber;
using detail::Components;
using detail::ReadDisturbance;
using detail::ReadSection;
using detail::SectionJson;
using detail::SerializeOdometry;
using detail::SerializeOutput;
using detail::SerializeSensor;
using detail::SerializeTiming;
using detail::Within;

constexpr std::array<std::pair<supervisor::MinDwellClock, std::string_view>, 2> kMinDwellClockNames{
    {{supervisor::MinDwellClock::kPhysicalEntry, "physical_entry"}, {supervisor::MinDwellClock::kEndOfReturn, "end_of_return"}}};

/// planner: the switching / auxiliary trajectory and the supervisor's clocks.
template <class Archive>
void SerializePlanner(Archive& a, planning::SwitchingTrajectoryOptions& o, supervisor::SupervisorConfig& sup) {
  o.Serialize(&a.In("SwitchingTrajectoryOptions"));
  a.In("HolonomicDesignConfig").Visit(MakeField("min_dwell_clock", &sup.min_dwell_clock).Names(kMinDwellClockNames).Meaning(
      "when Δt_a starts counting: the physical entry or `end_of_return`"));
  a.In("SupervisorConfig").Visit(MakeField("feedback_timeout_s", &sup.feedback_timeout_s).Rule("> 0").Auto(
      "1.5 sensor periods").Meaning("feedback counts as lost when the newest measurement is older"));
}

/// controller: the tracking controller's gain and ε.
template <class Archive>
void SerializeController(Archive& a, supervisor::SupervisorConfig& sup) {
  sup.controller.Serialize(&a.In("HolonomicControllerConfig"));
}

/// estimator: the observer's correction (not with reset maps: x̂ <- x needs
/// no gain) and the estimator's integration.
template <class Archive>
void SerializeEstimator(Archive& a, supervisor::SupervisorConfig& sup, bool reset_map) {
  if (!reset_map) sup.observer.SerializeCorrection(&a.In("HolonomicObserverConfig"));
  sup.observer.SerializeIntegration(&a.In("HolonomicObserverConfig"));
}

/// The planner options a scenario starts from (the library's defaults are for
/// direct use: min_inside_s 0.01 there, 0.05 here; components {0, 1} here).
planning::SwitchingTrajectoryOptions ScenarioPlannerDefaults() {
  planning::SwitchingTrajectoryOptions o;
  o.partition_weights = {0.0, 0.3, 0.4, 0.3};
  o.blend = planning::BlendKind::kSmootherStep;
  o.intermediate_scale = 1.0;
  o.intermediate_components = {0, 1};
  o.min_inside_duration_s = 0.05;
  o.hold_point = planning::HoldPoint::kInside;  // hold_margin: derived at load (ParseScenario)
  return o;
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

/// The designs the loader builds: the holonomic ones here (supervisor/designs/holonomic_design.hpp),
/// chapter 2's unicycle in chapter2_scenario.cpp (IsChapter2).
bool LoaderBuildsDesign(std::string_view design) {
  return design == "chapter3" || design == "chapter4-observer" || design == "chapter4-reset" || design == "chapter2" ||
         design == "chapter5-relay";
}

/// `design: chapter2`, or no design and `dwell.condition: thm2.1`: chapter 2's
/// sections (chapter2_scenario.cpp). Read from the nodes without consuming a
/// key, so that either reader names what is wrong.
bool IsChapter2(const YAML::Node& root) {
  const auto scalar_is = [](const YAML::Node& node, const char* value) {
    return node && node.IsScalar() && node.Scalar() == value;
  };
  if (root["design"]) return scalar_is(root["design"], "chapter2");
  const YAML::Node dwell = root["dwell"];
  return dwell && dwell.IsMap() && scalar_is(dwell["condition"], "thm2.1");
}

/// `design: chapter5-relay`, or no design and `dwell.condition: thm5.1`: the
/// chapter 5 relay's sections (chapter5_scenario.cpp), read as IsChapter2.
bool IsChapter5Relay(const YAML::Node& root) {
  const auto scalar_is = [](const YAML::Node& node, const char* value) {
    return node && node.IsScalar() && node.Scalar() == value;
  };
  if (root["design"]) return scalar_is(root["design"], "chapter5-relay");
  const YAML::Node dwell = root["dwell"];
  return dwell && dwell.IsMap() && scalar_is(dwell["condition"], "thm5.1");
}

/// The designs the registry's online conditions belong to, in the registry's order.
std::vector<std::string> DesignNames() {
  std::vector<std::string> names;
  for (const theory::BudgetCondition* c : theory::OnlineConditions()) {
    if (!LoaderBuildsDesign(c->online->design)) continue;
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

// The readers chapter5_scenario.cpp shares with the holonomic designs (scenario_sections.hpp).
namespace detail {
regions::ShapedRegionPtr ReadRegionSection(YamlReader r, int n, nlohmann::json& geometry) {
  return ReadRegion(std::move(r), n, geometry);
}
planning::PathPtr ReadPathSection(YamlReader r, int n, nlohmann::json& geometry) {
  return ReadPath(std::move(r), n, geometry);
}
nlohmann::json RegionMetadata(const regions::ShapedRegion& region, const nlohmann::json& geometry) {
  return RegionJson(region, geometry);
}
}  // namespace detail

Scenario ParseScenario(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  YAML::Node root = LoadYaml(text, source);  // rejects duplicate and non-scalar keys
  if (!root.IsMap()) throw InvalidParameter("", fmt::format("{}: expected a mapping of sections (plant, region, ...)", source));
  for (const auto& assignment : overrides) ApplyOverride(root, assignment);

  Scenario s;
  s.source = source;
  s.yaml = YAML::Dump(root) + "\n";
  YamlReader r(root, source);
  s.name = r.FileName("name");  // it names the run directory: no path separator, no ".."
  s.description = r.String("description", "");
  if (IsChapter2(root)) {
    detail::ParseChapter2(r, s);
    return s;
  }
  if (IsChapter5Relay(root)) {
    detail::ParseChapter5(r, s);
    return s;
  }
  const int n = s.dim = r.Integer("state_dim", std::nullopt, ">= 1");
  if (n > kMaxStateDim) r.Fail("state_dim", fmt::format("state_dim = {}; expected <= {}", n, kMaxStateDim));

  // Timing first: other sections default to the control period.
  ReadSection(r.Child("timing"), n, [&](auto& a) { SerializeTiming(a, s.simulation); });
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
  s.simulation.sensor.period_s = T;  // auto
  ReadSection(r.Child("sensor", true), n, [&](auto& a) { SerializeSensor(a, s.simulation.sensor); });
  ReadSection(r.Child("odometry", true), n, [&](auto& a) { SerializeOdometry(a, s.simulation.odometry); });
  ReadSection(r.Child("output", true), n, [&](auto& a) { SerializeOutput(a, s.simulation); });
  if (auto error = s.simulation.Validate(); !error.empty()) r.Fail("timing", error);

  // The disturbance the design assumes: the bounds of the unscaled distribution.
  sim::DisturbanceConfig assumed = s.simulation.disturbance;
  assumed.scale = 1.0;
  const sim::Disturbance nominal(assumed, n, 0);

  auto& sup = s.supervisor;
  sup.model = s.model;
  YamlReader dwell = r.Child("dwell");
  std::vector<std::string> online_conditions;  // the registry's (theory/budget.hpp)
  for (const theory::BudgetCondition* c : theory::OnlineConditions()) {
    if (LoaderBuildsDesign(c->online->design)) online_conditions.push_back(c->name);
  }
  const std::string condition = dwell.Choice("condition", online_conditions);
  sup.dwell.condition = supervisor::ParseDwellCondition(condition);
  // design: one of the registry's designs; absent, the condition's (every file before the key loads unchanged).
  const std::string_view condition_design = theory::OnlineFormOf(sup.dwell.condition).design;
  const std::string design_name = s.design = r.Choice("design", DesignNames(), std::string(condition_design));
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
    if (auto error = supervisor::CheckBoundRatio(sup.dwell.condition, sup.dwell.e_M, sup.dwell.ehat_T); !error.empty()) {
      dwell.Fail("e_M", error);
    }
    cushion_auto = sup.dwell.e_M;  // ‖Φ‖ >= e_M (4-16)
  }
  dwell.RejectUnknownKeys();

  ReadSection(r.Child("controller"), n, [&](auto& a) { SerializeController(a, sup); });
  YamlReader estimator = r.Child("estimator", reset);
  // The sgn term needs the per-component bound ‖d‖_∞ (FIDELITY.md): d_bar's auto.
  sup.observer.d_bar = nominal.ComponentBound();
  {
    detail::YamlArchive archive(estimator, n);
    SerializeEstimator(archive, sup, reset);
  }
  // k2 > c (Theorem 3.1) or k_ẽ > c (Section 4.5), with c = dwell.lipschitz read above.
  if (auto error = supervisor::CheckObserverGain(sup.dwell.condition, sup.observer.gain, sup.dwell.lipschitz, "estimator.gain");
      !reset && !error.empty()) {
    estimator.Fail("gain", error);
  }
  estimator.RejectUnknownKeys();
  // The decay rate the condition derives from the gains must be finite (k1 = k2 = 1e308 give
  // λ_s = 2 min(k1, k2 − c) = inf (3-20)): said here at the gain's line, not at the first entry into F.
  if (!reset && sup.PolicyConfig().Validate().empty()) {
    try {
      const supervisor::DwellPolicy rates_check(sup.PolicyConfig());
    } catch (const InvalidParameter& e) {
      const std::string gains = fmt::format("controller.gain = {}, estimator.gain = {}", sup.controller.gain, sup.observer.gain);
      if (e.parameter() == "k1") r.Child("controller").Fail("gain", fmt::format("{}: {}", gains, e.what()));
      if (e.parameter() == "k2") estimator.Fail("gain", fmt::format("{}: {}", gains, e.what()));
      throw;
    }
  }

  YamlReader planner = r.Child("planner", true);
  planning::SwitchingTrajectoryOptions o = ScenarioPlannerDefaults();
  o.cushion_depth_m = cushion_auto;                               // auto
  sup.feedback_timeout_s = 1.5 * s.simulation.sensor.period_s;    // auto
  const bool hold_margin_given = planner.Has("hold_margin");
  {
    detail::YamlArchive archive(planner, n);
    SerializePlanner(archive, o, sup);
  }
  // planner.hold_margin, auto: the least depth of the hold point that keeps the
  // agent in F while it approaches and holds there, from the bound at the
  // inside phase's start (2√V_M, e_M) and after Δt_a (2√V_T, ê_T) (planning::
  // DeriveHoldMargin, docs/FIDELITY.md). The reset design has no inside phase.
  if (!hold_margin_given) {
    o.hold_margin_m = reset ? 0.0
                            : planning::DeriveHoldMargin(chapter3 ? 2.0 * std::sqrt(sup.dwell.V_M) : sup.dwell.e_M,
                                                         chapter3 ? 2.0 * std::sqrt(sup.dwell.V_T) : sup.dwell.ehat_T,
                                                         o.cushion_depth_m, o.blend);
  }
  if (o.hold_point == planning::HoldPoint::kInside && o.hold_margin_m > shaped_region->MaxCushionDepth()) {
    planner.Fail("hold_margin", fmt::format("planner.hold_margin = {}{} exceeds the region's largest cushion {}; "
                                            "set planner.hold_margin <= {} or planner.hold_point: boundary",
                                            o.hold_margin_m, hold_margin_given ? "" : " (auto, from the bounds)",
                                            shaped_region->MaxCushionDepth(), shaped_region->MaxCushionDepth()));
  }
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
      {"observer_d_bar", sup.observer.d_bar},
      {"lipschitz", sup.dwell.lipschitz},
      {"region", RegionJson(*shaped_region, region_geometry)},
      {"path", {{"description", s.path->Describe()}, {"geometry", path_geometry}}},
      {"planner", SectionJson([&](auto& a) { SerializePlanner(a, o, sup); })},
      {"controller", SectionJson([&](auto& a) { SerializeController(a, sup); })},
      {"estimator", SectionJson([&](auto& a) { SerializeEstimator(a, sup, reset); })},
      {"timing", SectionJson([&](auto& a) { SerializeTiming(a, s.simulation); })},
      {"sensor", SectionJson([&](auto& a) { SerializeSensor(a, s.simulation.sensor); })},
      {"odometry", SectionJson([&](auto& a) { SerializeOdometry(a, s.simulation.odometry); })},
      {"output", SectionJson([&](auto& a) { SerializeOutput(a, s.simulation); })},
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

std::vector<std::pair<std::string, std::string>> KeyTables() {
  const auto table = [](auto&& describe) {
    detail::TableArchive archive;
    describe(archive);
    return archive.Table();
  };
  sim::SimulationConfig simulation;
  planning::SwitchingTrajectoryOptions planner = ScenarioPlannerDefaults();
  supervisor::SupervisorConfig supervisor;
  std::vector<std::pair<std::string, std::string>> tables{
      {"timing", table([&](auto& a) { SerializeTiming(a, simulation); })},
      {"sensor", table([&](auto& a) { SerializeSensor(a, simulation.sensor); })},
      {"odometry", table([&](auto& a) { SerializeOdometry(a, simulation.odometry); })},
      {"output", table([&](auto& a) { SerializeOutput(a, simulation); })},
      {"planner", table([&](auto& a) { SerializePlanner(a, planner, supervisor); })},
      {"estimator", table([&](auto& a) { SerializeEstimator(a, supervisor, false); })},
      {"controller", table([&](auto& a) { SerializeController(a, supervisor); })},
  };
  for (auto& entry : detail::Chapter2KeyTables()) tables.push_back(std::move(entry));
  for (auto& entry : detail::Chapter5KeyTables()) tables.push_back(std::move(entry));
  return tables;
}

Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  for (const auto& builtin : BuiltinScenarios()) {
    if (builtin.name == name_or_path) return ParseScenario(std::string(builtin.text), std::string(builtin.name) + ".yaml", overrides);
  }
  if (std::filesystem::is_directory(name_or_path)) {
    throw InvalidParameter("scenario", fmt::format("scenario '{}': is a directory; expected a built-in name or a YAML file",
                                                   name_or_path));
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

supervisor::Supervisor MakeSupervisor(const Scenario& scenario) {
  if (scenario.relay) {
    return supervisor::Supervisor(supervisor::MakeRelayDesign(scenario.relay->design), scenario.relay->feedback_timeout_s);
  }
  if (scenario.unicycle) {
    return supervisor::Supervisor(supervisor::MakeUnicycleDesign(scenario.unicycle->design),
                                  scenario.unicycle->feedback_timeout_s);
  }
  return supervisor::Supervisor(scenario.supervisor);
}

sim::SimulationResult RunScenario(const Scenario& scenario) {
  supervisor::Supervisor supervisor = MakeSupervisor(scenario);
  if (scenario.unicycle) {
    // The base draws its slip from the run's seed (Stream::kWheelSlip): built per run.
    const auto base = sim::MakeUnicyclePlant(scenario.unicycle->base, scenario.region, scenario.simulation.plant,
                                             scenario.simulation.seed);
    return sim::Simulate(scenario.simulation, *base, supervisor, scenario.x0, scenario.x_hat0);
  }
  if (scenario.relay) {
    // The relay's report needs W, the true drift's weights, which only the simulator knows.
    sim::RelayObserver observer(supervisor, scenario.relay->true_weights, *scenario.region);
    sim::SimulationResult result = sim::Simulate(scenario.simulation, *scenario.plant, *scenario.region, supervisor,
                                                 scenario.x0, scenario.x_hat0, &observer);
    result.relay = observer.report();
    return result;
  }
  return sim::Simulate(scenario.simulation, *scenario.plant, *scenario.region, supervisor, scenario.x0, scenario.x_hat0);
}

}  // namespace dwell::scenario
