// Chapter 2's scenario sections (design: chapter2): a differential-drive base
// whose feedback is a landmark in its camera's field of view, tracking a Bézier
// path with Dixon's controller, budgets from Theorem 2.1. docs/SCENARIOS.md,
// "Chapter 2 scenarios", lists the keys; the readings behind the defaults are
// in docs/FIDELITY.md, chapter 2.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "dwell/planning/bezier_path.hpp"
#include "dwell/regions/field_of_view.hpp"
#include "dwell/scenario/visibility_check.hpp"
#include "dwell/sim/run_output.hpp"
#include "scenario_sections.hpp"

namespace dwell::scenario::detail {
namespace {

constexpr int kPoseDim = sim::UnicyclePlant::kPoseDim;  // q = (x, y, θ) (2-2)

constexpr std::array<std::pair<planning::DriveDirection, std::string_view>, 2> kDirectionNames{
    {{planning::DriveDirection::kForward, "forward"}, {planning::DriveDirection::kReverse, "reverse"}}};

/// A constructor or Validate() that refuses a section's values: the key it
/// names when the section has it, else `fallback`, with the file and line.
template <class F>
auto WithinSection(YamlReader& r, const std::string& fallback, F&& build) {
  try {
    return build();
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    if (what.find(r.file() + ":") == 0) throw;
    const std::string key = r.Has(e.parameter()) ? e.parameter() : fallback;
    r.Fail(key, fmt::format("{}: {}", r.Dotted(key), what));
  }
}

/// plant: kind unicycle and the base's fields (sim/unicycle_plant.hpp).
template <class Archive>
void SerializeBase(Archive& a, sim::UnicycleBaseConfig& base) {
  base.Serialize(&a.In("UnicycleBaseConfig"));
}

sim::UnicycleBaseConfig ReadBase(YamlReader r) {
  r.Choice("kind", {"unicycle"});
  sim::UnicycleBaseConfig base;
  YamlArchive archive(r, kPoseDim);
  SerializeBase(archive, base);
  WithinSection(r, "kind", [&] { base.Validate(); });
  r.RejectUnknownKeys();
  return base;
}

/// region: the camera's field of view of one landmark (regions/field_of_view.hpp).
template <class Archive>
void SerializeView(Archive& a, regions::FieldOfViewConfig& view) {
  view.Serialize(&a.In("FieldOfViewConfig"));
}

regions::RegionPtr ReadView(YamlReader r, regions::FieldOfViewConfig& view) {
  r.Choice("type", {"field_of_view"});
  YamlArchive archive(r, kPoseDim);
  SerializeView(archive, view);
  auto region = WithinSection(r, "type", [&] { return std::make_shared<const regions::FieldOfViewRegion>(view); });
  r.RejectUnknownKeys();
  return region;
}

/// path: cubic Bézier segments joined C¹ in time, the reference of (2-6).
std::shared_ptr<const planning::BezierPath> ReadBezier(YamlReader r, nlohmann::json& geometry) {
  r.Choice("type", {"bezier"});
  planning::BezierPathOptions o;
  geometry = {{"type", "bezier"}, {"segments", nlohmann::json::array()}};
  for (YamlReader& segment : r.Children("segments")) {
    planning::BezierSegment seg;
    const auto points = segment.Points2("control_points", 4);
    if (points.size() != 4) {
      segment.Fail("control_points", fmt::format("{}: {} points; expected 4 (a cubic: P0, P1, P2, P3)",
                                                 segment.Dotted("control_points"), points.size()));
    }
    for (std::size_t k = 0; k < 4; ++k) seg.control_points[k] = points[k];
    seg.duration_s = segment.Number("duration_s", std::nullopt, "> 0");
    segment.RejectUnknownKeys();
    o.segments.push_back(seg);
    geometry["segments"].push_back({{"control_points", points}, {"duration_s", seg.duration_s}});
  }
  o.start_time_s = r.Number("start_time_s", 0.0);
  o.initial_heading_near_rad = r.Number("initial_heading_near_rad", 0.0);
  {
    YamlArchive archive(r, kPoseDim);
    archive.Visit(MakeField("direction", &o.direction).Names(kDirectionNames));
  }
  geometry["direction"] = std::string(NameOf(EnumNames<planning::DriveDirection>(kDirectionNames), o.direction));
  auto path = WithinSection(r, "segments", [&] { return std::make_shared<const planning::BezierPath>(o); });
  r.RejectUnknownKeys();
  return path;
}

/// estimator: (2-28)'s k3 and d̄, the RK4 steps for q̂, and the proj of (2-8)
/// (absent: the identity).
std::optional<math::ComponentBox> ReadProjection(YamlReader& estimator, nlohmann::json& json) {
  if (!estimator.Has("projection")) {
    json = nullptr;
    return std::nullopt;
  }
  YamlReader p = estimator.Child("projection");
  const auto components = Components(p, "components", kPoseDim, {0, 1});
  const auto lower = p.Numbers("lower", static_cast<int>(components.size()));
  const auto upper = p.Numbers("upper", static_cast<int>(components.size()));
  const double margin = p.Number("margin", 1e-3, "> 0");
  p.RejectUnknownKeys();
  json = {{"components", components}, {"lower", lower}, {"upper", upper}, {"margin", margin}};
  return WithinSection(p, "components", [&] { return math::ComponentBox(components, lower, upper, margin); });
}

/// planner: the supervisor's feedback timeout and the design's online planner
/// (supervisor/designs/unicycle_design.hpp: hold before a predicted loss, what
/// to do when a loss's budget runs out; both off by default, the text).
template <class Archive>
void SerializeChapter2Planner(Archive& a, UnicycleParts& parts) {
  a.In("UnicycleParts").Visit(MakeField("feedback_timeout_s", &parts.feedback_timeout_s).Rule("> 0").Auto(
      "1.5 sensor periods").Meaning("feedback counts as lost when the newest measurement is older"));
  parts.design.planner.Serialize(&a.In("UnicyclePlannerConfig"));
}

/// The facts the online planner takes from the rest of the scenario: the
/// predicted losses of the nominal path (the visibility plan of the check at
/// load, visibility_check.hpp, over [0, duration_s]), the landmark and camera
/// axis of the region, the base's ω_max.
void FillPlannerFacts(const Scenario& s, const regions::FieldOfViewConfig& view, const sim::UnicycleBaseConfig& base,
                      supervisor::UnicyclePlannerConfig& planner) {
  planner.landmark_x_m = view.landmark_x_m;
  planner.landmark_y_m = view.landmark_y_m;
  planner.camera_offset_rad = view.camera_offset_rad;
  planner.max_angular_radps = base.max_angular_radps;
  planner.predicted_losses_s.clear();
  if (!planner.hold_before_loss) return;
  planning::VisibilityPlanOptions options;
  options.start_s = 0.0;
  options.end_s = s.simulation.duration_s;
  options.grid_step_s = kVisibilityGridStepS;
  const planning::VisibilityPlan plan =
      planning::PlanVisibility(*s.path, *s.region, std::numeric_limits<double>::infinity(), options);
  for (const planning::VisibilityInterval& i : plan.intervals) {
    if (!i.visible && !i.from_start) planner.predicted_losses_s.push_back(i.start_s);
  }
}

/// dwell: Theorem 2.1's constants. c of λ_u = 2c + 1 (2-38) bounds
/// ‖S(q)v − S(q̂)v‖ <= |v1| ‖e2‖, so `auto` is the base's speed limit v_max
/// (docs/FIDELITY.md); ε = ½d̄² (2-38) with the Euclidean bound of the
/// assumed disturbance.
void ReadChapter2Dwell(YamlReader dwell, const sim::UnicycleBaseConfig& base, const sim::Disturbance& nominal,
                       supervisor::DwellConditionConfig& c) {
  dwell.Choice("condition", {"thm2.1"}, std::string("thm2.1"));
  c.condition = supervisor::DwellCondition::kThm21;
  c.d_bar = AutoOrNumber(dwell, "d_bar", ">= 0").value_or(nominal.NormBound());
  if (const auto lipschitz = AutoOrNumber(dwell, "lipschitz", "> 0")) {
    c.lipschitz = *lipschitz;
  } else if (base.max_linear_mps > 0.0) {
    c.lipschitz = base.max_linear_mps;
  } else {
    dwell.Fail("lipschitz", "dwell.lipschitz = auto needs plant.max_linear_mps > 0 (c of (2-38) bounds |v1|); "
                            "set one of them");
  }
  c.V_M = dwell.Number("V_M", std::nullopt, "> 0");
  c.V_T = dwell.Number("V_T", std::nullopt, "> 0");
  if (!(c.V_T < c.V_M)) dwell.Fail("V_T", fmt::format("dwell: V_T = {} must be < V_M = {}", c.V_T, c.V_M));
  dwell.RejectUnknownKeys();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> Chapter2KeyTables() {
  const auto table = [](auto&& describe) {
    TableArchive archive;
    describe(archive);
    return archive.Table();
  };
  sim::UnicycleBaseConfig base;
  regions::FieldOfViewConfig view;
  UnicycleParts parts;
  return {
      {"chapter2 plant", table([&](auto& a) { SerializeBase(a, base); })},
      {"chapter2 region", table([&](auto& a) { SerializeView(a, view); })},
      {"chapter2 controller", table([&](auto& a) { parts.design.controller.Serialize(&a.In("UnicycleTrackingConfig")); })},
      {"chapter2 estimator", table([&](auto& a) { parts.design.observer.Serialize(&a.In("UnicycleObserverConfig")); })},
      {"chapter2 planner", table([&](auto& a) { SerializeChapter2Planner(a, parts); })},
  };
}

void ParseChapter2(YamlReader& r, Scenario& s) {
  r.Choice("design", {"chapter2"}, std::string("chapter2"));
  s.design = "chapter2";
  s.dim = r.Integer("state_dim", kPoseDim);
  if (s.dim != kPoseDim) {
    r.Fail("state_dim", fmt::format("state_dim = {}; expected 3 for design chapter2 (the pose (x, y, θ) of (2-2))", s.dim));
  }
  const int n = kPoseDim;

  ReadSection(r.Child("timing"), n, [&](auto& a) { SerializeTiming(a, s.simulation); });
  s.simulation.duration_s = r.Number("duration_s", std::nullopt, "> 0");
  s.simulation.seed = r.Seed("seed", 1);
  const double T = s.simulation.control_period_s;

  UnicycleParts parts;
  parts.base = ReadBase(r.Child("plant"));
  {
    YamlReader initial = r.Child("initial");
    s.x0 = initial.Vector("x", n);
    s.x_hat0 = initial.Vector("x_hat", n, s.x0);
    initial.RejectUnknownKeys();
  }
  regions::FieldOfViewConfig view;
  s.region = ReadView(r.Child("region"), view);
  nlohmann::json path_geometry;
  parts.design.path = ReadBezier(r.Child("path"), path_geometry);
  s.path = parts.design.path;
  s.simulation.disturbance = ReadDisturbance(r.Child("disturbance", true), n, T);
  s.simulation.sensor.period_s = T;  // auto
  ReadSection(r.Child("sensor", true), n, [&](auto& a) { SerializeSensor(a, s.simulation.sensor); });
  YamlReader odometry = r.Child("odometry", true);
  ReadSection(odometry, n, [&](auto& a) { SerializeOdometry(a, s.simulation.odometry); });
  ReadSection(r.Child("output", true), n, [&](auto& a) { SerializeOutput(a, s.simulation); });
  if (auto error = s.simulation.Validate(); !error.empty()) r.Fail("timing", error);
  // The base's encoders are the odometry (sim/simulation.hpp): no second noise on it.
  if (s.simulation.odometry.enabled && !parts.base.encoder_odometry) {
    odometry.Fail("enabled", "odometry.enabled needs plant.encoder_odometry: true (the wheel encoders are the odometry)");
  }
  if (s.simulation.odometry.noise_std != 0.0) {
    odometry.Fail("noise_std", fmt::format("odometry.noise_std = {}; expected 0 for design chapter2 (the encoders carry "
                                           "their noise: plant.encoder_noise_radps)", s.simulation.odometry.noise_std));
  }

  // The disturbance the design assumes: the bounds of the unscaled distribution.
  sim::DisturbanceConfig assumed = s.simulation.disturbance;
  assumed.scale = 1.0;
  const sim::Disturbance nominal(assumed, n, 0);

  auto& design = parts.design;
  ReadChapter2Dwell(r.Child("dwell"), parts.base, nominal, design.dwell);
  YamlReader controller = r.Child("controller");
  ReadSection(controller, n, [&](auto& a) { design.controller.Serialize(&a.In("UnicycleTrackingConfig")); });
  WithinSection(controller, "k1", [&] { design.controller.Validate(); });
  YamlReader estimator = r.Child("estimator");
  nlohmann::json projection_json;
  {
    YamlArchive archive(estimator, n);
    design.observer.Serialize(&archive.In("UnicycleObserverConfig"));
    design.predictor_projection = ReadProjection(estimator, projection_json);
  }
  estimator.RejectUnknownKeys();

  parts.feedback_timeout_s = 1.5 * s.simulation.sensor.period_s;  // auto
  ReadSection(r.Child("planner", true), n, [&](auto& a) { SerializeChapter2Planner(a, parts); });
  FillPlannerFacts(s, view, parts.base, design.planner);
  if (auto error = design.Validate(); !error.empty()) r.Fail("controller", "supervisor: " + error);
  r.RejectUnknownKeys();
  if (!s.region->Contains(s.x0)) {
    YamlReader initial = r.Child("initial");
    initial.Fail("x", "initial.x: the landmark is not in the camera's view at the start (the run starts with feedback)");
  }
  s.unicycle = parts;

  const auto vec = [](const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json region_geometry = SectionJson([&](auto& a) { SerializeView(a, view); });
  region_geometry["type"] = "field_of_view";
  s.metadata = {
      {"scenario", s.name},
      {"description", s.description},
      {"source", s.source},
      {"seed", s.simulation.seed},
      {"state_dim", n},
      {"d_bar", design.dwell.d_bar},
      {"observer_d_bar", design.observer.d_bar},
      {"lipschitz", design.dwell.lipschitz},
      {"plant", SectionJson([&](auto& a) { SerializeBase(a, parts.base); })},
      {"region", {{"description", s.region->Describe()}, {"geometry", region_geometry}}},
      {"path", {{"description", s.path->Describe()}, {"geometry", path_geometry}}},
      {"planner", SectionJson([&](auto& a) { SerializeChapter2Planner(a, parts); })},
      {"controller", SectionJson([&](auto& a) { design.controller.Serialize(&a.In("UnicycleTrackingConfig")); })},
      {"estimator", SectionJson([&](auto& a) { design.observer.Serialize(&a.In("UnicycleObserverConfig")); })},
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
  s.metadata["estimator"]["projection"] = projection_json;
  // The design's identity, its condition, bounds, phases and budget kinds, as the design states them.
  const nlohmann::json facts = sim::DesignMetadata(MakeSupervisor(s));
  for (const auto& [key, value] : facts.items()) s.metadata[key] = value;
  // The nominal q_d(t)'s visibility intervals against the worst-case (2-36) (visibility_check.hpp).
  s.metadata["visibility_plan"] = VisibilityCheckJson(*CheckVisibility(s));
}

}  // namespace dwell::scenario::detail
