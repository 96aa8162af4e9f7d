#include "node_api.hpp"

#include <cmath>

#include "bridge.hpp"
#include "dwell/scenario/scenario.hpp"

namespace dwell::ros_bridge {

struct Controller::Impl {
  scenario::Scenario scenario;
  supervisor::Supervisor supervisor;
  std::vector<PoseField> state_fields;
  std::vector<TwistField> command_fields;
  PoseGate gate;
  ControllerConfig config;
  double period_s;
  std::optional<std::int64_t> origin_ns, last_tick_ns;
  std::int64_t ticks = 0;
  std::optional<Vec> odometry;
  std::int64_t odometry_stamp_ns = 0;
  Vec command;
  CommandMapping mapping;
  std::int64_t commands_limited = 0;
  TickOutput out;  ///< rewritten in place by every tick (no allocation once its keys are built)

  static PoseGateConfig Gate(const scenario::Scenario& s, const supervisor::Supervisor& sup,
                             const ControllerConfig& c) {
    PoseGateConfig g;
    g.fields = ParseStateFields(StateFieldsOr(c.state_fields, s.design), sup.dim(), "~state_fields");
    g.stale_after_s = sup.monitor().timeout_s();  // the design's (chapter 2: planner.feedback_timeout_s)
    g.deny_outside = c.deny_outside_region ? s.region.get() : nullptr;
    g.frame_id = c.pose_frame;
    return g;
  }

  explicit Impl(const ControllerConfig& c)
      : scenario(scenario::LoadScenario(c.scenario, c.overrides)),
        supervisor(scenario::MakeSupervisor(scenario)),  // the scenario's design, as `dwell run`
        state_fields(ParseStateFields(StateFieldsOr(c.state_fields, scenario.design), supervisor.dim(),
                                      "~state_fields")),
        command_fields(ParseCommandFields(CommandFieldsOr(c.command_fields, scenario.design),
                                          supervisor.input_dim(), "~command_fields")),
        gate(Gate(scenario, supervisor, c)),
        config(c),
        period_s(scenario.simulation.control_period_s),
        command(Vec::Zero(supervisor.input_dim())),
        mapping(ParseCommandMapping(c.command_scale, c.command_limit, supervisor.input_dim())) {
    out.message.reserve(256);
  }
};

Controller::Controller(const ControllerConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Controller::~Controller() = default;

std::string Controller::OfferPose(const PoseSample& pose, std::int64_t now_ns) {
  const PoseVerdict v = impl_->gate.Offer(pose, now_ns);
  return v == PoseVerdict::kAccepted ? std::string() : ToString(v);
}

void Controller::OfferOdometry(const TwistArray& twist, std::int64_t stamp_ns) {
  impl_->odometry = VelocityOf(twist, impl_->state_fields);
  impl_->odometry_stamp_ns = stamp_ns;
}

bool Controller::PoseDue(std::int64_t tick_ns) const {
  const Impl& m = *impl_;
  const auto& newest = m.gate.newest_stamp_ns();
  if (!newest) return false;
  const auto sensor_ns = static_cast<std::int64_t>(std::llround(m.scenario.simulation.sensor.period_s * 1e9));
  return *newest + sensor_ns == tick_ns;  // the newest is the last one: a newer one would be the newest
}

const TickOutput& Controller::Tick(std::int64_t tick_ns) {
  Impl& m = *impl_;
  TickOutput& out = m.out;
  out.stepped = false;
  if (m.last_tick_ns && tick_ns <= *m.last_tick_ns) return out;  // ROS time went back or repeated
  m.last_tick_ns = tick_ns;
  out.stepped = true;
  if (!m.origin_ns && m.gate.has_pending()) {
    // The first pose starts the supervisor at t = 0 (Assumption 3.2: it starts in F).
    m.origin_ns = tick_ns;
    m.supervisor.Reset(0.0, m.config.initial_estimate_from_scenario ? m.scenario.x_hat0 : *m.gate.pending_state());
  }
  if (!m.origin_ns) {
    m.gate.Take(tick_ns, tick_ns, m.period_s);  // nothing pending; remembers the tick (late poses)
    m.command.setZero();
    SetWaitingHeadline(m.config.pose_topic, out.level, out.message);
    SetWaitingValues(static_cast<double>(tick_ns) * 1e-9, m.ticks, m.gate.counts(), m.commands_limited, out.values);
  } else {
    const double t = SupervisorTime(tick_ns - *m.origin_ns, m.period_s);
    const std::optional<estimation::Measurement> meas = m.gate.Take(tick_ns, *m.origin_ns, m.period_s);
    const bool odometry_fresh = m.odometry && m.odometry_stamp_ns <= tick_ns &&
                                static_cast<double>(tick_ns - m.odometry_stamp_ns) * 1e-9 <=
                                    m.supervisor.monitor().timeout_s();
    const supervisor::Status& st =
        m.supervisor.Step(t, meas ? &*meas : nullptr, odometry_fresh ? &*m.odometry : nullptr, m.command);
    if (m.mapping.Apply(m.command, m.command_fields, out.twist)) ++m.commands_limited;
    SetRunningHeadline(st, out.level, out.message);
    SetStatusValues(st, t, m.ticks, m.gate.counts(), m.commands_limited, out.values);
    ++m.ticks;
    return out;
  }
  m.mapping.Apply(m.command, m.command_fields, out.twist);  // zero
  ++m.ticks;
  return out;
}

double Controller::period_s() const { return impl_->period_s; }
double Controller::feedback_timeout_s() const { return impl_->supervisor.monitor().timeout_s(); }
const std::string& Controller::scenario_name() const { return impl_->scenario.name; }
const std::string& Controller::scenario_source() const { return impl_->scenario.source; }

struct World::Impl {
  scenario::Scenario scenario;
  SimWorld world;
  std::vector<PoseField> state_fields;
  std::vector<TwistField> command_fields;
  Impl(const std::string& name, const std::vector<std::string>& overrides, const std::vector<std::string>& sf,
       const std::vector<std::string>& cf)
      : scenario(scenario::LoadScenario(name, overrides)),
        world(scenario),
        state_fields(ParseStateFields(StateFieldsOr(sf, scenario.design), scenario.dim, "~state_fields")),
        command_fields(ParseCommandFields(CommandFieldsOr(cf, scenario.design), world.input_dim(), "~command_fields")) {}
};

World::World(const std::string& scenario, const std::vector<std::string>& overrides,
             const std::vector<std::string>& state_fields, const std::vector<std::string>& command_fields)
    : impl_(std::make_unique<Impl>(scenario, overrides, state_fields, command_fields)) {}
World::~World() = default;

std::optional<PoseSample> World::Measure(std::int64_t k, std::int64_t stamp_ns, const std::string& frame_id) {
  const std::optional<estimation::Measurement> m = impl_->world.Measure(k);
  if (!m) return std::nullopt;
  return PoseOf(m->state, impl_->state_fields, stamp_ns, frame_id);
}

std::optional<TwistArray> World::Odometry() {
  const Vec* velocity = impl_->world.Odometry();
  if (velocity == nullptr) return std::nullopt;
  return TwistOfVelocity(*velocity, impl_->state_fields);
}

PoseSample World::Truth(std::int64_t stamp_ns, const std::string& frame_id) const {
  return PoseOf(impl_->world.x(), impl_->state_fields, stamp_ns, frame_id);
}

void World::Advance(std::int64_t k, const TwistArray& twist) {
  impl_->world.Advance(k, CommandOf(twist, impl_->command_fields));
}

double World::period_s() const { return impl_->world.period_s(); }
std::int64_t World::ticks() const { return impl_->world.ticks(); }
bool World::odometry_enabled() const { return impl_->scenario.simulation.odometry.enabled; }
const std::string& World::scenario_name() const { return impl_->scenario.name; }

}  // namespace dwell::ros_bridge
