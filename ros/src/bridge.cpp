#include "bridge.hpp"

#include <boost/random/normal_distribution.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dwell::ros_bridge {
namespace {

constexpr std::array<std::pair<PoseField, const char*>, 4> kPoseNames{{{PoseField::kPositionX, "position.x"},
                                                                      {PoseField::kPositionY, "position.y"},
                                                                      {PoseField::kPositionZ, "position.z"},
                                                                      {PoseField::kYaw, "yaw"}}};
constexpr std::array<std::pair<TwistField, const char*>, 6> kTwistNames{{{TwistField::kLinearX, "linear.x"},
                                                                        {TwistField::kLinearY, "linear.y"},
                                                                        {TwistField::kLinearZ, "linear.z"},
                                                                        {TwistField::kAngularX, "angular.x"},
                                                                        {TwistField::kAngularY, "angular.y"},
                                                                        {TwistField::kAngularZ, "angular.z"}}};

template <class Field, std::size_t N>
std::vector<Field> ParseFields(const std::vector<std::string>& names, int dim, const std::string& param,
                               const std::array<std::pair<Field, const char*>, N>& table) {
  std::string accepted;
  for (const auto& [field, name] : table) accepted += fmt::format("{}{}", accepted.empty() ? "" : ", ", name);
  const std::string given = fmt::format("[{}]", fmt::join(names, ", "));
  if (static_cast<int>(names.size()) != dim) {
    throw ParamError(fmt::format("{} = {}; expected {} names (the scenario's dimension), each one of {}", param, given,
                                 dim, accepted));
  }
  std::vector<Field> fields;
  for (const std::string& name : names) {
    const auto it = std::find_if(table.begin(), table.end(), [&](const auto& entry) { return name == entry.second; });
    if (it == table.end()) {
      throw ParamError(fmt::format("{} = {}; expected each name one of {}, got '{}'", param, given, accepted, name));
    }
    if (std::find(fields.begin(), fields.end(), it->first) != fields.end()) {
      throw ParamError(fmt::format("{} = {}; expected each name once, got '{}' twice", param, given, name));
    }
    fields.push_back(it->first);
  }
  return fields;
}

/// Capacity reserved for each status value: a vector of kMaxStateDim doubles
/// at 17 significant digits (24 characters each) with their separators.
constexpr std::size_t kValueCapacity = 25 * kMaxStateDim;
constexpr std::size_t kMessageCapacity = 256;

/// Formats into `out` through a stack buffer: no allocation when the text fits
/// out's capacity (reserved when the keys were built).
template <class... Args>
void Assign(std::string& out, fmt::format_string<Args...> format, Args&&... args) {
  std::array<char, kMessageCapacity> buffer;
  const auto r = fmt::format_to_n(buffer.data(), buffer.size(), format, std::forward<Args>(args)...);
  out.assign(buffer.data(), std::min(r.size, buffer.size()));
}

void AssignNumber(std::string& out, double value) { Assign(out, "{:.17g}", value); }

void AssignComponents(std::string& out, const Vec& v) {
  std::array<char, kValueCapacity> buffer;
  std::size_t used = 0;
  for (Eigen::Index i = 0; i < v.size() && used < buffer.size(); ++i) {
    const auto r = fmt::format_to_n(buffer.data() + used, buffer.size() - used, "{}{:.17g}", i == 0 ? "" : " ", v[i]);
    used += std::min(r.size, buffer.size() - used);
  }
  out.assign(buffer.data(), used);
}

/// The keys of a status, in order, with their values' capacity reserved.
KeyValues MakeKeys(std::initializer_list<const char*> keys) {
  KeyValues out;
  out.reserve(keys.size());
  for (const char* key : keys) {
    out.emplace_back(key, std::string());
    out.back().second.reserve(kValueCapacity);
  }
  return out;
}

constexpr std::size_t kPoseCountKeys = 7;

/// Writes the pose counts from index i on; returns the next index.
std::size_t SetPoseCounts(const PoseCounts& poses, KeyValues& out, std::size_t i) {
  for (std::int64_t n : {poses.accepted, poses.not_finite, poses.out_of_order, poses.stale, poses.outside_region,
                         poses.wrong_frame, poses.late}) {
    Assign(out[i++].second, "{}", n);
  }
  return i;
}

}  // namespace

std::string ToString(PoseField field) {
  for (const auto& [f, name] : kPoseNames) {
    if (f == field) return name;
  }
  return "?";
}

std::string ToString(TwistField field) {
  for (const auto& [f, name] : kTwistNames) {
    if (f == field) return name;
  }
  return "?";
}

std::vector<PoseField> DefaultStateFields(int dim) {
  if (dim < 1 || dim > 4) {
    throw ParamError(fmt::format("~state_fields = []; expected a list of {} pose fields: a state of dimension {} has "
                                 "no default (position.x, position.y, position.z, yaw cover 1 to 4)",
                                 dim, dim));
  }
  std::vector<PoseField> fields;
  for (int i = 0; i < dim; ++i) fields.push_back(kPoseNames[static_cast<std::size_t>(i)].first);
  return fields;
}

std::vector<TwistField> DefaultCommandFields(int dim) {
  if (dim < 1 || dim > 4) {
    throw ParamError(fmt::format("~command_fields = []; expected a list of {} twist fields: a command of dimension {} "
                                 "has no default (linear.x, linear.y, linear.z, angular.z cover 1 to 4)",
                                 dim, dim));
  }
  constexpr std::array<TwistField, 4> kDefault{TwistField::kLinearX, TwistField::kLinearY, TwistField::kLinearZ,
                                               TwistField::kAngularZ};
  return {kDefault.begin(), kDefault.begin() + dim};
}

std::vector<std::string> StateFieldsOr(const std::vector<std::string>& given, const std::string& design) {
  if (!given.empty() || design != "chapter2") return given;
  return {"position.x", "position.y", "yaw"};  // q = (x, y, θ) of (2-3)
}

std::vector<std::string> CommandFieldsOr(const std::vector<std::string>& given, const std::string& design) {
  if (!given.empty() || design != "chapter2") return given;
  return {"linear.x", "angular.z"};  // v = (v1, v2): speed and turn rate, (2-3)
}

std::vector<PoseField> ParseStateFields(const std::vector<std::string>& names, int dim, const std::string& param) {
  if (names.empty()) return DefaultStateFields(dim);
  return ParseFields(names, dim, param, kPoseNames);
}

std::vector<TwistField> ParseCommandFields(const std::vector<std::string>& names, int dim, const std::string& param) {
  if (names.empty()) return DefaultCommandFields(dim);
  return ParseFields(names, dim, param, kTwistNames);
}

double YawOf(const std::array<double, 4>& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

std::array<double, 4> QuaternionOfYaw(double yaw) { return {0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)}; }

Vec StateOf(const PoseSample& pose, const std::vector<PoseField>& fields, std::optional<double> previous_yaw) {
  Vec x(static_cast<Eigen::Index>(fields.size()));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    double value = 0.0;
    switch (fields[i]) {
      case PoseField::kPositionX: value = pose.position[0]; break;
      case PoseField::kPositionY: value = pose.position[1]; break;
      case PoseField::kPositionZ: value = pose.position[2]; break;
      case PoseField::kYaw:
        value = YawOf(pose.orientation);
        if (previous_yaw && std::isfinite(*previous_yaw) && std::isfinite(value)) {
          value += 2.0 * std::numbers::pi * std::round((*previous_yaw - value) / (2.0 * std::numbers::pi));
        }
        break;
    }
    x[static_cast<Eigen::Index>(i)] = value;
  }
  return x;
}

PoseSample PoseOf(const Vec& x, const std::vector<PoseField>& fields, std::int64_t stamp_ns, const std::string& frame_id) {
  PoseSample pose;
  pose.stamp_ns = stamp_ns;
  pose.frame_id = frame_id;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const double value = x[static_cast<Eigen::Index>(i)];
    switch (fields[i]) {
      case PoseField::kPositionX: pose.position[0] = value; break;
      case PoseField::kPositionY: pose.position[1] = value; break;
      case PoseField::kPositionZ: pose.position[2] = value; break;
      case PoseField::kYaw: pose.orientation = QuaternionOfYaw(value); break;
    }
  }
  return pose;
}

double SupervisorTime(std::int64_t delta_ns, double period_s) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));
  if (period_ns > 0 && delta_ns % period_ns == 0 && std::abs(static_cast<double>(period_ns) * 1e-9 - period_s) <= 1e-15) {
    return static_cast<double>(delta_ns / period_ns) * period_s;  // tick k at k T, as sim::Simulate
  }
  return static_cast<double>(delta_ns) * 1e-9;
}

std::array<double, 6> TwistOf(const Vec& v, const std::vector<TwistField>& fields) {
  std::array<double, 6> twist{};
  for (std::size_t j = 0; j < fields.size(); ++j) twist[static_cast<std::size_t>(fields[j])] = v[static_cast<Eigen::Index>(j)];
  return twist;
}

Vec CommandOf(const std::array<double, 6>& twist, const std::vector<TwistField>& fields) {
  Vec v(static_cast<Eigen::Index>(fields.size()));
  for (std::size_t j = 0; j < fields.size(); ++j) v[static_cast<Eigen::Index>(j)] = twist[static_cast<std::size_t>(fields[j])];
  return v;
}

Vec VelocityOf(const std::array<double, 6>& twist, const std::vector<PoseField>& fields) {
  Vec v(static_cast<Eigen::Index>(fields.size()));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    // position.x/y/z <- linear.x/y/z (indices 0..2), yaw <- angular.z (index 5)
    v[static_cast<Eigen::Index>(i)] = fields[i] == PoseField::kYaw ? twist[5] : twist[static_cast<std::size_t>(fields[i])];
  }
  return v;
}

std::array<double, 6> TwistOfVelocity(const Vec& velocity, const std::vector<PoseField>& fields) {
  std::array<double, 6> twist{};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    twist[fields[i] == PoseField::kYaw ? 5 : static_cast<std::size_t>(fields[i])] = velocity[static_cast<Eigen::Index>(i)];
  }
  return twist;
}

bool CommandMapping::Apply(const Vec& v, const std::vector<TwistField>& fields, std::array<double, 6>& twist) const {
  twist = {};
  bool clamped = false;
  for (std::size_t j = 0; j < fields.size(); ++j) {
    const double scaled = scale[j] * v[static_cast<Eigen::Index>(j)];
    const double out = std::clamp(scaled, -limit[j], limit[j]);
    clamped = clamped || out != scaled;
    twist[static_cast<std::size_t>(fields[j])] = out;
  }
  return clamped;
}

CommandMapping ParseCommandMapping(const std::vector<double>& scale, const std::vector<double>& limit, int dim) {
  const auto shown = [](const std::vector<double>& values) { return fmt::format("[{}]", fmt::join(values, ", ")); };
  CommandMapping m;
  m.scale.assign(static_cast<std::size_t>(dim), 1.0);
  m.limit.assign(static_cast<std::size_t>(dim), std::numeric_limits<double>::infinity());
  if (!scale.empty()) {
    const bool ok = static_cast<int>(scale.size()) == dim &&
                    std::all_of(scale.begin(), scale.end(), [](double s) { return std::isfinite(s) && s != 0.0; });
    if (!ok) {
      throw ParamError(fmt::format("~command_scale = {}; expected {} finite non-zero numbers (one per command "
                                   "component, in ~command_fields' order)",
                                   shown(scale), dim));
    }
    m.scale = scale;
  }
  if (!limit.empty()) {
    const bool ok = static_cast<int>(limit.size()) == dim &&
                    std::all_of(limit.begin(), limit.end(), [](double l) { return l > 0.0; });  // NaN fails
    if (!ok) {
      throw ParamError(fmt::format("~command_limit = {}; expected {} numbers > 0 (one per command component, in "
                                   "~command_fields' order)",
                                   shown(limit), dim));
    }
    m.limit = limit;
  }
  return m;
}

std::string ToString(PoseVerdict verdict) {
  switch (verdict) {
    case PoseVerdict::kAccepted: return "accepted";
    case PoseVerdict::kNotFinite: return "not_finite";
    case PoseVerdict::kOutOfOrder: return "out_of_order";
    case PoseVerdict::kStale: return "stale";
    case PoseVerdict::kOutsideRegion: return "outside_region";
    case PoseVerdict::kWrongFrame: return "wrong_frame";
  }
  return "?";
}

PoseVerdict PoseGate::Offer(const PoseSample& pose, std::int64_t now_ns) {
  if (!config_.frame_id.empty() && pose.frame_id != config_.frame_id) {
    ++counts_.wrong_frame;
    return PoseVerdict::kWrongFrame;
  }
  Vec x = StateOf(pose, config_.fields, last_yaw_);
  bool finite = true;
  for (Eigen::Index i = 0; i < x.size(); ++i) finite = finite && std::isfinite(x[i]);
  for (double q : pose.orientation) finite = finite && std::isfinite(q);
  if (!finite) {
    ++counts_.not_finite;
    return PoseVerdict::kNotFinite;
  }
  if (newest_stamp_ns_ && pose.stamp_ns <= *newest_stamp_ns_) {
    ++counts_.out_of_order;  // older than, or as old as, one already taken
    return PoseVerdict::kOutOfOrder;
  }
  if (static_cast<double>(now_ns - pose.stamp_ns) * 1e-9 > config_.stale_after_s) {
    ++counts_.stale;
    return PoseVerdict::kStale;
  }
  if (config_.deny_outside != nullptr && !config_.deny_outside->Contains(x)) {
    ++counts_.outside_region;
    return PoseVerdict::kOutsideRegion;
  }
  ++counts_.accepted;
  if (last_tick_ns_ && pose.stamp_ns <= *last_tick_ns_) ++counts_.late;  // its tick ran without it
  newest_stamp_ns_ = pose.stamp_ns;
  for (std::size_t i = 0; i < config_.fields.size(); ++i) {
    if (config_.fields[i] == PoseField::kYaw) last_yaw_ = x[static_cast<Eigen::Index>(i)];
  }
  pending_ = Pending{pose.stamp_ns, std::move(x)};
  return PoseVerdict::kAccepted;
}

std::optional<estimation::Measurement> PoseGate::Take(std::int64_t tick_ns, std::int64_t origin_ns, double period_s) {
  last_tick_ns_ = tick_ns;
  if (!pending_ || pending_->stamp_ns > tick_ns) return std::nullopt;
  estimation::Measurement m;
  m.time_s = SupervisorTime(pending_->stamp_ns - origin_ns, period_s);
  m.state = std::move(pending_->state);
  pending_.reset();
  return m;
}

bool ReturnNow(const supervisor::Status& status) {
  if (status.budget_kind != supervisor::BudgetKind::kMaxDwellLeft) return false;
  return status.late || status.phase == planning::SwitchingPhase::kU3 ||
         status.phase == planning::SwitchingPhase::kAtCushion;
}

void SetWaitingHeadline(const std::string& pose_topic, int& level, std::string& message) {
  level = 1;
  Assign(message, "no pose yet on {}: commanding zero", pose_topic);
}

void SetRunningHeadline(const supervisor::Status& status, int& level, std::string& message) {
  if (status.mode == supervisor::Mode::kDenied && status.worst_case_bound > status.upper_bound) {
    level = 2;
    Assign(message, "feedback denied: worst-case bound {:.4g} above {:.4g}", status.worst_case_bound, status.upper_bound);
  } else if (status.late) {
    level = 2;
    Assign(message, "late: {:.3f} s past the maximum dwell", -status.budget_left_s);
  } else if (status.mode == supervisor::Mode::kDenied) {
    level = 1;
    Assign(message, "feedback denied: predictor, {:.3f} s of {} ({})", status.budget_left_s,
           supervisor::ToString(status.budget_kind), planning::ToString(status.phase));
  } else {
    level = 0;
    Assign(message, "feedback: observer, {:.3f} s of {} ({})", status.budget_left_s,
           supervisor::ToString(status.budget_kind), planning::ToString(status.phase));
  }
}

StatusHeadline WaitingHeadline(const std::string& pose_topic) {
  StatusHeadline h;
  SetWaitingHeadline(pose_topic, h.level, h.message);
  return h;
}

StatusHeadline RunningHeadline(const supervisor::Status& status) {
  StatusHeadline h;
  SetRunningHeadline(status, h.level, h.message);
  return h;
}

void SetStatusValues(const supervisor::Status& status, double t_s, std::int64_t tick, const PoseCounts& poses,
                     std::int64_t commands_limited, KeyValues& out) {
  constexpr std::size_t kKeys = 19 + kPoseCountKeys + 4;
  if (out.size() != kKeys || out[2].first != "mode" || out[3].first != "phase") {  // built once
    out = MakeKeys({"t_s", "tick", "mode", "phase", "cycle", "budget_kind", "budget_left_s", "min_dwell_s",
                    "max_dwell_s", "excursion_began", "late", "return_now", "bounded_value", "worst_case_bound",
                    "upper_bound", "threshold", "x_hat", "x_sigma", "command", "poses_accepted", "poses_not_finite",
                    "poses_out_of_order", "poses_stale", "poses_outside_region", "poses_wrong_frame", "poses_late",
                    "rejected_measurements", "rejected_odometry", "invalid_ticks", "commands_limited"});
  }
  std::size_t i = 0;
  AssignNumber(out[i++].second, t_s);
  Assign(out[i++].second, "{}", tick);
  out[i++].second.assign(status.mode == supervisor::Mode::kDenied ? "u" : "a");  // supervisor::ToString(Mode)
  Assign(out[i++].second, "{}", planning::ToString(status.phase));
  Assign(out[i++].second, "{}", status.cycle);
  Assign(out[i++].second, "{}", supervisor::ToString(status.budget_kind));
  AssignNumber(out[i++].second, status.budget_left_s);
  AssignNumber(out[i++].second, status.min_dwell_s);
  AssignNumber(out[i++].second, status.max_dwell_s);
  out[i++].second.assign(status.excursion_began ? "1" : "0");
  out[i++].second.assign(status.late ? "1" : "0");
  out[i++].second.assign(ReturnNow(status) ? "1" : "0");
  AssignNumber(out[i++].second, status.bounded_value);
  AssignNumber(out[i++].second, status.worst_case_bound);
  AssignNumber(out[i++].second, status.upper_bound);
  AssignNumber(out[i++].second, status.threshold);
  AssignComponents(out[i++].second, status.x_hat);
  AssignComponents(out[i++].second, status.x_sigma);
  AssignComponents(out[i++].second, status.command);
  i = SetPoseCounts(poses, out, i);
  Assign(out[i++].second, "{}", status.rejected_measurements);
  Assign(out[i++].second, "{}", status.rejected_odometry);
  Assign(out[i++].second, "{}", status.invalid_ticks);
  Assign(out[i++].second, "{}", commands_limited);
}

void SetWaitingValues(double t_s, std::int64_t tick, const PoseCounts& poses, std::int64_t commands_limited,
                      KeyValues& out) {
  constexpr std::size_t kKeys = 3 + kPoseCountKeys + 1;
  if (out.size() != kKeys || out[2].first != "mode") {  // built once
    out = MakeKeys({"t_s", "tick", "mode", "poses_accepted", "poses_not_finite", "poses_out_of_order", "poses_stale",
                    "poses_outside_region", "poses_wrong_frame", "poses_late", "commands_limited"});
  }
  std::size_t i = 0;
  AssignNumber(out[i++].second, t_s);
  Assign(out[i++].second, "{}", tick);
  out[i++].second.assign("none");
  i = SetPoseCounts(poses, out, i);
  Assign(out[i++].second, "{}", commands_limited);
}

KeyValues StatusValues(const supervisor::Status& status, double t_s, std::int64_t tick, const PoseCounts& poses) {
  KeyValues out;
  SetStatusValues(status, t_s, tick, poses, 0, out);
  return out;
}

KeyValues WaitingValues(double t_s, std::int64_t tick, const PoseCounts& poses) {
  KeyValues out;
  SetWaitingValues(t_s, tick, poses, 0, out);
  return out;
}

namespace {
long WholeTicks(double period_s, double control_period_s) {  // as sim::Simulate (validated by the scenario)
  return static_cast<long>(std::round(period_s / control_period_s));
}
}  // namespace

SimWorld::SimWorld(const scenario::Scenario& scenario)
    : scenario_(scenario),
      disturbance_(scenario.simulation.disturbance, scenario.dim, scenario.simulation.seed),
      sensor_(scenario.simulation.sensor, *scenario.region, scenario.simulation.seed),
      sensor_every_(WholeTicks(scenario.simulation.sensor.period_s, scenario.simulation.control_period_s)),
      period_s_(scenario.simulation.control_period_s),
      ticks_(static_cast<std::int64_t>(std::llround(scenario.simulation.duration_s / period_s_))),
      x_(scenario.x0),
      odometry_rng_(sim::StreamSeed(scenario.simulation.seed, sim::Stream::kOdometryNoise)),
      velocity_(Vec::Zero(scenario.dim)),
      drift_(Vec::Zero(scenario.dim)) {
  if (auto error = scenario.simulation.Validate(); !error.empty()) throw std::invalid_argument("simulation: " + error);
  if (scenario.unicycle) {  // as scenario::RunScenario: the base draws its slip from the run's seed
    if (scenario.simulation.odometry.enabled) {
      throw std::invalid_argument("simulation: odometry.enabled = true; expected false for design chapter2 in the "
                                  "ROS world (its encoders' velocity is mapped by the supervisor's estimate)");
    }
    unicycle_ = sim::MakeUnicyclePlant(scenario.unicycle->base, scenario.region, scenario.simulation.plant,
                                       scenario.simulation.seed);
    state_ = unicycle_->InitialState(x_);
    input_dim_ = 2;
  } else if (scenario.plant) {
    plant_.emplace(*scenario.plant, *scenario.region, scenario.simulation.plant);
    input_dim_ = scenario.dim;
  } else {
    throw std::invalid_argument("simulation: scenario '" + scenario.name + "' has no plant the world can integrate");
  }
  if (!scenario.region->Contains(x_)) {
    throw std::invalid_argument("simulation: x0 lies outside the feedback region (Assumption 3.2: start in F)");
  }
}

std::optional<estimation::Measurement> SimWorld::Measure(std::int64_t k) {
  if (--sensor_countdown_ != 0) return std::nullopt;
  sensor_countdown_ = sensor_every_;
  return sensor_.Sample(static_cast<double>(k) * period_s_, x_);
}

const Vec* SimWorld::Odometry() {
  const sim::OdometryConfig& odometry = scenario_.simulation.odometry;
  if (!odometry.enabled || !have_velocity_) return nullptr;
  if (odometry.noise_std > 0.0) {  // as sim::Simulate: the draws of one tick, in component order
    boost::random::normal_distribution<double> normal(0.0, odometry.noise_std);
    for (Eigen::Index i = 0; i < velocity_.size(); ++i) velocity_[i] += normal(odometry_rng_);
  }
  return &velocity_;
}

void SimWorld::Advance(std::int64_t k, const Vec& v) {
  const double t = static_cast<double>(k) * period_s_;
  const Vec& d = disturbance_.At(t);
  crossings_.clear();
  if (unicycle_) {  // sim::Simulate's unicycle loop: the base's state, then the pose the sensor sees
    unicycle_->Advance(state_, t, t + period_s_, v, d, crossings_);
    sim::UnicyclePlant::Pose(state_, x_);
  } else {
    plant_->Advance(x_, t, t + period_s_, v, d, crossings_);
  }
  if (crossings_.size > 0) inside_ = crossings_.items[crossings_.size - 1].entering;
  if (scenario_.simulation.odometry.enabled) {  // the velocity of the period just ended, for the next tick's odometry
    scenario_.plant->Evaluate(x_, t + period_s_, drift_);
    velocity_ = drift_ + v + d;
    have_velocity_ = true;
  }
}

}  // namespace dwell::ros_bridge
