// The ROS-free half of the ROS nodes (ros/src/bridge.hpp), without a master:
//  - field maps: defaults, parsing, one-line errors naming the parameter;
//  - pose <-> state and twist <-> command round trips (yaw unwrapped);
//  - PoseGate: NaN, out-of-order, stale, outside-F and wrong-frame poses are
//    counted and ignored; a pose is used once, at the first tick at or after
//    its stamp; a pose behind the last tick is counted late;
//  - the status key/values and headline (waiting for a pose, in F, denied, late);
//  - SimWorld, fed through the node's own conversions (pose message fields,
//    nanosecond stamps, twist fields), reproduces `dwell run` bit for bit on
//    ch4-reset: the closed loop over ROS differs from the simulator only by
//    message timing; on chapter 2's unicycle (ch2-sim, ch2-certified) with
//    its field maps only, within the yaw's quaternion round trip, its heading
//    unwrapped past ±π.

#include "bridge.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../../tests/support/allocation_counter.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/simulation.hpp"

namespace dwell::ros_bridge {
namespace {

std::string ValueOf(const std::vector<std::pair<std::string, std::string>>& values, const std::string& key) {
  for (const auto& [k, v] : values) {
    if (k == key) return v;
  }
  ADD_FAILURE() << "no key " << key;
  return {};
}

TEST(FieldMaps, DefaultsFollowTheDimension) {
  EXPECT_EQ(DefaultStateFields(3),
            (std::vector<PoseField>{PoseField::kPositionX, PoseField::kPositionY, PoseField::kPositionZ}));
  EXPECT_EQ(DefaultStateFields(4).back(), PoseField::kYaw);
  EXPECT_EQ(DefaultCommandFields(4).back(), TwistField::kAngularZ);
  EXPECT_THROW(DefaultStateFields(5), ParamError);
}

TEST(FieldMaps, TheUnicycleIsOnlyAMapping) {
  // Chapter 2: state (x, y, θ), command (v1, v2) = (linear.x, angular.z).
  const auto s = ParseStateFields({"position.x", "position.y", "yaw"}, 3, "~state_fields");
  const auto c = ParseCommandFields({"linear.x", "angular.z"}, 2, "~command_fields");
  Vec v(2);
  v << 0.3, -0.7;
  const auto twist = TwistOf(v, c);
  EXPECT_EQ(twist[0], 0.3);
  EXPECT_EQ(twist[5], -0.7);
  EXPECT_EQ(twist[1], 0.0);
  EXPECT_EQ(CommandOf(twist, c), v);
  Vec x(3);
  x << 1.0, 2.0, 0.5;
  const PoseSample pose = PoseOf(x, s, 7, "world");
  EXPECT_NEAR(StateOf(pose, s)[2], 0.5, 1e-15);
  EXPECT_EQ(StateOf(pose, s)[0], 1.0);
}

TEST(FieldMaps, BadListsAreOneLineNamingTheParameter) {
  try {
    ParseStateFields({"position.x", "pos.y"}, 2, "~state_fields");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()),
              "~state_fields = [position.x, pos.y]; expected each name one of position.x, position.y, position.z, "
              "yaw, got 'pos.y'");
  }
  EXPECT_THROW(ParseStateFields({"position.x"}, 2, "~state_fields"), ParamError);
  EXPECT_THROW(ParseCommandFields({"linear.x", "linear.x"}, 2, "~command_fields"), ParamError);
  try {
    ParseCommandFields({"linear.x"}, 3, "~command_fields");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("~command_fields = [linear.x]; expected 3 names"), std::string::npos);
  }
}

TEST(Pose, YawIsUnwrappedNearThePreviousOne) {
  const auto fields = DefaultStateFields(4);
  Vec x(4);
  x << 0.0, 0.0, 0.0, 3.1;
  const PoseSample a = PoseOf(x, fields, 0, "");
  x[3] = 3.2;  // past π: the quaternion's yaw is 3.2 − 2π
  const PoseSample b = PoseOf(x, fields, 0, "");
  EXPECT_NEAR(StateOf(b, fields)[3], 3.2 - 2.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(StateOf(b, fields, StateOf(a, fields)[3])[3], 3.2, 1e-12);
}

TEST(Pose, SupervisorTimeIsTheTickGrid) {
  EXPECT_EQ(SupervisorTime(0, 0.01), 0.0);
  EXPECT_EQ(SupervisorTime(12345 * 10'000'000LL, 0.01), 12345 * 0.01);  // k T, as sim::Simulate
  EXPECT_EQ(SupervisorTime(5'000'000, 0.01), 0.005);                    // off the grid: ns
}

PoseGateConfig GateConfig() {
  PoseGateConfig c;
  c.fields = DefaultStateFields(3);
  c.stale_after_s = 0.015;
  return c;
}

PoseSample PoseAt(std::int64_t stamp_ns, double x) {
  PoseSample p;
  p.stamp_ns = stamp_ns;
  p.position = {x, 0.0, 0.0};
  return p;
}

TEST(PoseGate, BadPosesAreCountedAndIgnored) {
  PoseGate gate(GateConfig());
  PoseSample nan = PoseAt(10, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(gate.Offer(nan, 10), PoseVerdict::kNotFinite);
  PoseSample bad_q = PoseAt(10, 0.0);
  bad_q.orientation[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gate.Offer(bad_q, 10), PoseVerdict::kNotFinite);
  EXPECT_FALSE(gate.seen_any());
  EXPECT_EQ(gate.Offer(PoseAt(20'000'000, 0.5), 20'000'000), PoseVerdict::kAccepted);
  EXPECT_EQ(gate.Offer(PoseAt(10'000'000, 0.4), 20'000'000), PoseVerdict::kOutOfOrder);
  EXPECT_EQ(gate.Offer(PoseAt(20'000'000, 0.4), 20'000'000), PoseVerdict::kOutOfOrder);  // same stamp again
  EXPECT_EQ(gate.Offer(PoseAt(30'000'000, 0.4), 50'000'000), PoseVerdict::kStale);       // 20 ms old > 15 ms
  EXPECT_EQ(gate.counts().not_finite, 2);
  EXPECT_EQ(gate.counts().out_of_order, 2);
  EXPECT_EQ(gate.counts().stale, 1);
  EXPECT_EQ(gate.counts().accepted, 1);
  EXPECT_EQ(gate.counts().refused(), 5);
  // The pending pose is still the accepted one.
  const auto m = gate.Take(20'000'000, 0, 0.01);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->state[0], 0.5);
  EXPECT_EQ(m->time_s, 0.02);
}

TEST(PoseGate, DeniedOutsideTheRegionAndInTheWrongFrame) {
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset");
  PoseGateConfig c = GateConfig();
  c.deny_outside = s.region.get();  // the unit disc
  c.frame_id = "world";
  PoseGate gate(c);
  PoseSample out = PoseAt(10, 1.2);
  out.frame_id = "world";
  EXPECT_EQ(gate.Offer(out, 10), PoseVerdict::kOutsideRegion);
  PoseSample in = PoseAt(20, 0.2);
  in.frame_id = "map";
  EXPECT_EQ(gate.Offer(in, 20), PoseVerdict::kWrongFrame);
  in.frame_id = "world";
  EXPECT_EQ(gate.Offer(in, 20), PoseVerdict::kAccepted);
  EXPECT_EQ(gate.counts().outside_region, 1);
  EXPECT_EQ(gate.counts().wrong_frame, 1);
}

TEST(PoseGate, APoseIsUsedOnceAtTheFirstTickAtOrAfterItsStamp) {
  PoseGate gate(GateConfig());
  EXPECT_EQ(gate.Offer(PoseAt(15'000'000, 0.1), 10'000'000), PoseVerdict::kAccepted);  // stamped ahead
  EXPECT_FALSE(gate.Take(10'000'000, 0, 0.01));
  const auto m = gate.Take(20'000'000, 0, 0.01);
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->time_s, 0.015);  // off the tick grid: 15e6 ns · 1e-9
  EXPECT_FALSE(gate.Take(30'000'000, 0, 0.01));  // used once
  // A pose stamped before the tick that already ran is late (used at the next tick).
  EXPECT_EQ(gate.Offer(PoseAt(25'000'000, 0.2), 30'000'000), PoseVerdict::kAccepted);
  EXPECT_EQ(gate.counts().late, 1);
  EXPECT_EQ(gate.Offer(PoseAt(30'000'000, 0.2), 30'000'000), PoseVerdict::kAccepted);  // its own tick ran already
  EXPECT_EQ(gate.counts().late, 2);
}

TEST(Status, ValuesAndHeadlines) {
  EXPECT_EQ(WaitingHeadline("/pose").message, "no pose yet on /pose: commanding zero");
  EXPECT_EQ(WaitingHeadline("/pose").level, 1);
  EXPECT_EQ(ValueOf(WaitingValues(1.5, 3, PoseCounts{}), "mode"), "none");

  const scenario::Scenario s = scenario::LoadScenario("ch4-reset");
  supervisor::Supervisor sup(s.supervisor);
  sup.Reset(0.0, s.x_hat0);
  Vec v = Vec::Zero(3);
  estimation::Measurement m;
  m.state = s.x0;
  const supervisor::Status& st = sup.Step(0.0, &m, nullptr, v);
  PoseCounts counts;
  counts.not_finite = 4;
  const auto values = StatusValues(st, 0.0, 0, counts);
  EXPECT_EQ(ValueOf(values, "mode"), "a");
  EXPECT_EQ(ValueOf(values, "poses_not_finite"), "4");
  EXPECT_EQ(ValueOf(values, "upper_bound"), "0.90000000000000002");  // e_M, 17 digits
  EXPECT_EQ(ValueOf(values, "return_now"), "0");
  EXPECT_EQ(ValueOf(values, "x_hat"), "0 0 0");
  EXPECT_EQ(RunningHeadline(st).level, 0);

  supervisor::Status late = st;
  late.mode = supervisor::Mode::kDenied;
  late.budget_kind = supervisor::BudgetKind::kMaxDwellLeft;
  late.budget_left_s = -0.5;
  late.late = true;
  late.worst_case_bound = 0.1;
  EXPECT_TRUE(ReturnNow(late));
  EXPECT_EQ(RunningHeadline(late).level, 2);
  late.late = false;
  late.budget_left_s = 3.0;
  late.phase = planning::SwitchingPhase::kU2;
  EXPECT_FALSE(ReturnNow(late));
  late.phase = planning::SwitchingPhase::kU3;
  EXPECT_TRUE(ReturnNow(late));
  EXPECT_EQ(RunningHeadline(late).level, 1);
}

// GIVEN ch4-reset's sensor (every 10 ms) WHEN a pose was taken one sensor
// period before a tick THEN that tick's pose is due until it comes; before
// the first pose, and a period later than one missed, nothing is due.
TEST(Controller, APoseIsDueOneSensorPeriodAfterTheLast) {
  ControllerConfig c;
  c.scenario = "ch4-reset";
  Controller ctl(c);
  const std::int64_t t0 = 1'000'000'000, T = 10'000'000;
  EXPECT_FALSE(ctl.PoseDue(t0));
  PoseSample pose;
  pose.stamp_ns = t0;
  ASSERT_EQ(ctl.OfferPose(pose, t0), "");
  ctl.Tick(t0);
  EXPECT_TRUE(ctl.PoseDue(t0 + T));
  pose.stamp_ns = t0 + T;
  ASSERT_EQ(ctl.OfferPose(pose, t0 + T), "");
  EXPECT_FALSE(ctl.PoseDue(t0 + T));  // it came
  ctl.Tick(t0 + T);
  EXPECT_TRUE(ctl.PoseDue(t0 + 2 * T));
  ctl.Tick(t0 + 2 * T);                     // it did not come (the agent left F)
  EXPECT_FALSE(ctl.PoseDue(t0 + 3 * T));  // not due again until one comes
}

// GIVEN bebop_autonomy's cmd_vel (normalised to [-1, 1]) WHEN the command is
// scaled and limited per component THEN the twist carries scale_j v_j clamped
// to ±limit_j in the mapped fields, a clamp is reported, and bad lists are one
// line naming the parameter.
TEST(CommandMapping, ScalesAndLimitsEachComponent) {
  const auto fields = DefaultCommandFields(4);
  const CommandMapping bebop = ParseCommandMapping({0.5, 0.5, 1.0, 1.0 / 1.745}, {1, 1, 1, 1}, 4);
  Vec v(4);
  v << 0.3, -0.4, 0.2, 0.5;
  std::array<double, 6> twist{};
  EXPECT_FALSE(bebop.Apply(v, fields, twist));
  EXPECT_EQ(twist[0], 0.5 * 0.3);
  EXPECT_EQ(twist[1], 0.5 * -0.4);
  EXPECT_EQ(twist[2], 0.2);
  EXPECT_EQ(twist[5], 0.5 / 1.745);
  EXPECT_EQ(twist[3], 0.0);
  v << 3.0, -2.5, 0.2, -4.0;
  EXPECT_TRUE(bebop.Apply(v, fields, twist));
  EXPECT_EQ(twist[0], 1.0);
  EXPECT_EQ(twist[1], -1.0);
  EXPECT_EQ(twist[5], -1.0);
  // The default is the identity: the supervisor's command as it is.
  const CommandMapping identity = ParseCommandMapping({}, {}, 4);
  EXPECT_FALSE(identity.Apply(v, fields, twist));
  EXPECT_EQ(twist, TwistOf(v, fields));
  try {
    ParseCommandMapping({1.0, 0.0}, {}, 2);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "~command_scale = [1, 0]; expected 2 finite non-zero numbers (one per command "
                                     "component, in ~command_fields' order)");
  }
  EXPECT_THROW(ParseCommandMapping({1.0}, {}, 2), ParamError);
  EXPECT_THROW(ParseCommandMapping({}, {1.0, -1.0}, 2), ParamError);
  EXPECT_THROW(ParseCommandMapping({}, {1.0, std::numeric_limits<double>::quiet_NaN()}, 2), ParamError);
  try {
    ParseCommandMapping({}, {1.0}, 3);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "~command_limit = [1]; expected 3 numbers > 0 (one per command component, in "
                                     "~command_fields' order)");
  }
}

// GIVEN dwell_node's controller with a limit WHEN its command exceeds it THEN
// the twist is clamped and the status counts the ticks (commands_limited).
TEST(Controller, ClampsItsCommandAndCountsIt) {
  ControllerConfig c;
  c.scenario = "ch4-reset";
  c.command_scale = {2.0, 2.0, 2.0};
  c.command_limit = {1e-6, 1e-6, 1e-6};
  Controller ctl(c);
  PoseSample pose;
  pose.stamp_ns = 1'000'000'000;
  pose.position = {0.5, 0.2, 0.0};
  ASSERT_EQ(ctl.OfferPose(pose, pose.stamp_ns), "");
  TickOutput out = ctl.Tick(1'000'000'000);
  for (int k = 1; k < 50; ++k) out = ctl.Tick(1'000'000'000 + k * 10'000'000LL);
  EXPECT_LE(std::abs(out.twist[0]), 1e-6);
  EXPECT_EQ(std::abs(out.twist[0]), 1e-6);  // (4-17) drives x toward the path: far above the limit
  EXPECT_GT(std::stoll(ValueOf(out.values, "commands_limited")), 0);
  // The status's command is the supervisor's, unscaled.
  EXPECT_GT(std::abs(std::stod(ValueOf(out.values, "command").substr(0, ValueOf(out.values, "command").find(' ')))), 1e-6);
}

// GIVEN dwell_node's controller closing ch4-reset's loop around World (poses
// in F, then an excursion outside, the return) WHEN its keys are built (the
// waiting ticks, then the first running tick) THEN no later tick allocates:
// judging a pose, the step, the headline and every status value rewritten in place.
TEST(Controller, ATickDoesNotAllocate) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  ControllerConfig c;
  c.scenario = "ch4-reset";
  Controller ctl(c);
  World world("ch4-reset", {"duration_s=60"}, {}, {});
  const std::int64_t origin_ns = 1'000'000'000, period_ns = 10'000'000;
  ctl.Tick(origin_ns - period_ns);  // waiting: builds the waiting keys
  long allocations = 0, ticks = 0;
  bool denied = false, returned = false;
  for (std::int64_t k = 0; k <= world.ticks(); ++k) {
    const std::int64_t t_ns = origin_ns + k * period_ns;
    std::optional<PoseSample> pose = world.Measure(k, t_ns, "world");
    const bool counted = k >= 1;  // tick 0 builds the running keys
    if (counted) dwell::testing::StartCounting();
    if (pose) ctl.OfferPose(*pose, t_ns);
    const TickOutput& out = ctl.Tick(t_ns);
    if (counted) {
      allocations += dwell::testing::StopCounting();
      ++ticks;
    }
    const std::string& mode = ValueOf(out.values, "mode");
    denied = denied || mode == "u";
    returned = returned || (denied && mode == "a");
    world.Advance(k, out.twist);
  }
  EXPECT_TRUE(denied && returned) << "the run should leave F and come back";
  EXPECT_EQ(allocations, 0) << "over " << ticks << " ticks";
}

// GIVEN ch4-reset and ch3-quadcopter for 40 s (two excursions or more), and
// chapter 2's unicycle (ch2-sim, 12 s at 10 kHz; ch2-certified, 40 s at 1 kHz,
// four losses of the landmark) with README's maps (state_fields [position.x,
// position.y, yaw], command_fields [linear.x, angular.z]) WHEN the node's logic
// (pose fields, ns stamps, PoseGate, SupervisorTime, twist fields) closes the
// loop around SimWorld THEN every tick's x, x̂, command and mode equal
// `dwell run`'s bits, or lie within a tolerance where a yaw travels as a
// quaternion (below), and each pose's yaw comes back to the sensor's
// continuous θ to a few ulp, also where it crosses ±π (ch2-sim turns to 3.9 rad).
// ch2-sim is compared up to 8.9 s only: near its goal (9.0-9.1 s) the printed
// loop (d_bar = 0, docs/FIDELITY.md) amplifies a perturbation by ~1e9 in 0.1 s,
// so the yaw's last bit decides the rest of the run; `dwell run ch2-sim` itself,
// with x̂(0)'s θ moved by 1e-15, departs from its own run there by 1e-9 at
// 8.96 s and by O(1) at 9.08 s. Past 8.9 s the loop is checked to stay finite
// and the round trip of every pose (the unwrap past π) to hold.
// With odometry (ch3-quadcopter, §3.7's velocity feed-forward, noisy) the
// odometry travels as the twist of nav_msgs/Odometry, with the same bits.
struct LoopCase {
  const char* scenario;
  std::vector<std::string> overrides;
  std::vector<std::string> state_fields = {}, command_fields = {};  // empty: the defaults
  double duration_s = 40.0;
  int min_cycles = 2;
  double yaw_tolerance = 1e-12;
  /// Agreement with `dwell run` is checked up to here (default: the whole run).
  double agree_until_s = 1e300;
};
class SimWorldLoop : public ::testing::TestWithParam<LoopCase> {};

TEST_P(SimWorldLoop, TheNodesLoopIsTheSimulatorsLoop) {
  const LoopCase& c = GetParam();
  std::vector<std::string> overrides = c.overrides;
  overrides.push_back(fmt::format("duration_s={}", c.duration_s));
  overrides.push_back("output.record_every=1");  // every tick in the reference
  const scenario::Scenario s = scenario::LoadScenario(c.scenario, overrides);
  const bool odometry = s.simulation.odometry.enabled;
  const int n = s.dim;
  const sim::SimulationResult reference = scenario::RunScenario(s);
  const auto& cols = reference.series.columns;
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };

  SimWorld world(s);
  supervisor::Supervisor sup = scenario::MakeSupervisor(s);  // as dwell_node: the scenario's design
  const int m_dim = sup.input_dim();
  ASSERT_EQ(world.input_dim(), m_dim);
  ASSERT_LT(col("v_" + std::to_string(m_dim - 1)), cols.size());
  const auto fields = ParseStateFields(c.state_fields, n, "~state_fields");
  const auto cfields = ParseCommandFields(c.command_fields, m_dim, "~command_fields");
  PoseGateConfig gc;
  gc.fields = fields;
  gc.stale_after_s = sup.monitor().timeout_s();
  PoseGate gate(gc);
  const std::int64_t origin_ns = 1'000'000'000;
  const auto period_ns = static_cast<std::int64_t>(std::llround(world.period_s() * 1e9));
  ASSERT_EQ(SupervisorTime(period_ns, world.period_s()), world.period_s()) << "the tick grid in ns";
  Vec v = Vec::Zero(m_dim);
  // Positions and commands travel as float64: the same bits. A yaw travels as
  // a quaternion (sin θ/2, cos θ/2) and comes back through atan2 (plus 2π k
  // when unwrapped): a few ulp of π, ~1e-15. The closed loop is stable, so
  // that perturbation stays of its order; 1e-12 leaves three decades for the
  // observer's and the controller's gains (seen: 3e-13 on ch2-certified's
  // command). ch2-sim, whose gains amplify it more before 8.9 s (1.4e-11
  // seen), takes 1e-9, the closed loop's tolerance over ROS (closed_loop_test.py).
  const bool has_yaw = std::find(fields.begin(), fields.end(), PoseField::kYaw) != fields.end();
  const double tolerance = has_yaw ? c.yaw_tolerance : 0.0;
  const std::size_t yaw = static_cast<std::size_t>(std::find(fields.begin(), fields.end(), PoseField::kYaw) - fields.begin());
  std::int64_t agreed_until = 0;
  double max_abs_yaw = 0.0, worst_round_trip = 0.0, worst_x = 0.0, worst_x_hat = 0.0, worst_v = 0.0;
  ASSERT_EQ(reference.series.rows(), static_cast<std::size_t>(world.ticks() + 1));
  for (std::int64_t k = 0; k <= world.ticks(); ++k) {
    const std::int64_t t_ns = origin_ns + k * period_ns;
    if (const auto m = world.Measure(k)) {
      ASSERT_EQ(gate.Offer(PoseOf(m->state, fields, t_ns, "world"), t_ns), PoseVerdict::kAccepted);
      // The pose message's round trip: positions exact; the yaw from its
      // quaternion, in (−π, π], unwrapped near the previous one back to the
      // sensor's continuous θ, to a few ulp (past ±π too: ch2-sim turns to 3.9 rad).
      for (int i = 0; i < n; ++i) worst_round_trip = std::max(worst_round_trip, std::abs((*gate.pending_state())[i] - m->state[i]));
      ASSERT_LE(worst_round_trip, has_yaw ? 1e-14 : 0.0) << "tick " << k;
    }
    const Vec* od = world.Odometry();
    ASSERT_EQ(od != nullptr, odometry && k > 0) << "tick " << k;
    std::optional<Vec> velocity;
    if (od != nullptr) velocity = VelocityOf(TwistOfVelocity(*od, fields), fields);  // as the message carries it
    if (k == 0) sup.Reset(0.0, s.x_hat0);
    const auto m = gate.Take(t_ns, origin_ns, world.period_s());
    Vec command(m_dim);
    const supervisor::Status& st = sup.Step(SupervisorTime(t_ns - origin_ns, world.period_s()), m ? &*m : nullptr,
                                            velocity ? &*velocity : nullptr, command);
    ASSERT_EQ(st.rejected_odometry, 0) << "tick " << k;
    ASSERT_EQ(st.rejected_measurements, 0) << "tick " << k;
    v = CommandOf(TwistOf(command, cfields), cfields);
    const double* row = &reference.series.values[static_cast<std::size_t>(k) * cols.size()];
    const bool compared = static_cast<double>(k) * world.period_s() <= c.agree_until_s;
    for (int i = 0; i < n && compared; ++i) {
      worst_x = std::max(worst_x, std::abs(world.x()[i] - row[col("x_" + std::to_string(i))]));
      worst_x_hat = std::max(worst_x_hat, std::abs(st.x_hat[i] - row[col("x_hat_" + std::to_string(i))]));
    }
    for (int j = 0; j < m_dim && compared; ++j) worst_v = std::max(worst_v, std::abs(v[j] - row[col("v_" + std::to_string(j))]));
    if (compared) {
      ASSERT_EQ(st.mode == supervisor::Mode::kDenied ? 1.0 : 0.0, row[col("mode")]) << "tick " << k;
      agreed_until = k;
    }
    ASSERT_TRUE(std::isfinite(v[0]) && std::isfinite(st.x_hat[0])) << "tick " << k;
    if (compared && std::max({worst_x, worst_x_hat, worst_v}) > tolerance) {
      FAIL() << "tick " << k << ": |x - x_run| " << worst_x << ", |x_hat - x_hat_run| " << worst_x_hat
             << ", |v - v_run| " << worst_v << " (tolerance " << tolerance << ")";
    }
    if (has_yaw) {
      max_abs_yaw = std::max(max_abs_yaw, std::abs(world.x()[static_cast<Eigen::Index>(yaw)]));
    }
    if (k == world.ticks()) break;
    world.Advance(k, v);
  }
  EXPECT_GE(sup.status().cycle, c.min_cycles);
  const std::size_t last_agreed = static_cast<std::size_t>(agreed_until) * cols.size();
  if (agreed_until == world.ticks()) {
    EXPECT_EQ(sup.status().cycle, reference.series.values[last_agreed + col("cycle")]);
  }
  EXPECT_EQ(gate.counts().refused(), 0);
  std::printf("%s: to t = %.4f s |x - x_run| <= %.3g, |x_hat - x_hat_run| <= %.3g, |v - v_run| <= %.3g; "
              "yaw round trip <= %.3g, max |yaw| %.3f\n",
              c.scenario, static_cast<double>(agreed_until) * world.period_s(), worst_x, worst_x_hat, worst_v,
              worst_round_trip, max_abs_yaw);
  if (std::string(c.scenario) == "ch2-sim") {
    // ch2-sim's goal heading is π: the base turns past it, so the quaternion's
    // yaw wraps to −π and back while the simulator's θ is continuous.
    EXPECT_GT(max_abs_yaw, std::numbers::pi) << "the run should cross ±π";
  }
}

const std::vector<std::string> kUnicycleState{"position.x", "position.y", "yaw"};
const std::vector<std::string> kUnicycleCommand{"linear.x", "angular.z"};

INSTANTIATE_TEST_SUITE_P(Builtin, SimWorldLoop,
                         ::testing::Values(LoopCase{"ch4-reset", {}}, LoopCase{"ch3-quadcopter", {}},
                                           LoopCase{"ch3-quadcopter", {"odometry.enabled=true", "odometry.noise_std=0.01"}},
                                           LoopCase{"ch4-reset", {"odometry.enabled=true", "odometry.noise_std=0.02"}},
                                           LoopCase{"ch2-sim", {}, kUnicycleState, kUnicycleCommand, 12.0, 150, 1e-9, 8.9},
                                           LoopCase{"ch2-certified", {}, kUnicycleState, kUnicycleCommand, 40.0, 4}));

// GIVEN dwell_node's controller WHEN ticks run before any pose THEN it
// commands zero and says why; the first pose starts the supervisor at t = 0;
// a tick not later than the last is not stepped; bad poses are named.
TEST(Controller, WaitsForTheFirstPoseThenSteps) {
  ControllerConfig c;
  c.scenario = "ch4-reset";
  c.pose_topic = "/mocap/pose";
  Controller ctl(c);
  EXPECT_EQ(ctl.period_s(), 0.01);
  TickOutput a = ctl.Tick(1'000'000'000);
  ASSERT_TRUE(a.stepped);
  EXPECT_EQ(a.message, "no pose yet on /mocap/pose: commanding zero");
  EXPECT_EQ(a.twist, TwistArray{});
  EXPECT_EQ(ValueOf(a.values, "mode"), "none");
  PoseSample nan;
  nan.stamp_ns = 1'005'000'000;
  nan.position[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ctl.OfferPose(nan, 1'005'000'000), "not_finite");
  PoseSample pose;
  pose.stamp_ns = 1'010'000'000;
  EXPECT_EQ(ctl.OfferPose(pose, 1'010'000'000), "");
  TickOutput b = ctl.Tick(1'010'000'000);
  EXPECT_EQ(ValueOf(b.values, "mode"), "a");
  EXPECT_EQ(ValueOf(b.values, "t_s"), "0");
  EXPECT_EQ(ValueOf(b.values, "poses_not_finite"), "1");
  EXPECT_FALSE(ctl.Tick(1'010'000'000).stepped);
  // No pose for longer than the feedback timeout: mode u, the predictor, the budget counting down.
  double budget = 0.0;
  for (int k = 2; k < 200; ++k) {
    TickOutput o = ctl.Tick(1'000'000'000 + k * 10'000'000LL);
    if (k > 3) {
      EXPECT_EQ(ValueOf(o.values, "mode"), "u") << k;
      EXPECT_EQ(ValueOf(o.values, "budget_kind"), "max_dwell_left") << k;
      const double left = std::stod(ValueOf(o.values, "budget_left_s"));
      if (k > 4) {
        EXPECT_NEAR(left, budget - 0.01, 1e-9) << k;
      }
      budget = left;
    }
  }
}

TEST(SimWorld, OdometryIsTheVelocityOfTheLastPeriod) {
  // Noise-free: at tick k >= 1 the odometry is f(x, t) + v + d of [t - T, t]; ch4-reset's plant has no drift.
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset", {"odometry.enabled=true", "disturbance.scale=0"});
  SimWorld world(s);
  world.Measure(0);
  EXPECT_EQ(world.Odometry(), nullptr);
  Vec v(3);
  v << 0.1, -0.2, 0.05;
  world.Advance(0, v);
  world.Measure(1);
  const Vec* od = world.Odometry();
  ASSERT_NE(od, nullptr);
  for (int i = 0; i < 3; ++i) EXPECT_EQ((*od)[i], v[i]) << i;
  const scenario::Scenario off = scenario::LoadScenario("ch4-reset", {});
  SimWorld without(off);
  without.Measure(0);
  without.Advance(0, v);
  without.Measure(1);
  EXPECT_EQ(without.Odometry(), nullptr);
}

// GIVEN dwell_node's Controller and dwell_sim_node's World (node_api.hpp, what
// the two nodes run) on ch2-certified, configured with the unicycle's maps
// only WHEN the world's poses go to the controller and its twist back to the
// world, tick by tick THEN the status's x̂ and command (17 digits: the bits)
// agree with `dwell run` within the yaw's tolerance above, the twist carries
// the command in linear.x and angular.z and nothing else, and the run loses
// the landmark four times, as `dwell run` does.
// GIVEN ch2-certified, with the unicycle's field maps given and not given (the
// design's, StateFieldsOr / CommandFieldsOr) THEN the node's loop is dwell run's.
class ControllerUnicycle : public ::testing::TestWithParam<bool> {};
INSTANTIATE_TEST_SUITE_P(FieldMaps, ControllerUnicycle, ::testing::Values(true, false),
                         [](const auto& p) { return p.param ? "Given" : "TheDesigns"; });

TEST(FieldMaps, ChapterTwosUnicycleIsAPlanarPoseByDefault) {
  EXPECT_EQ(StateFieldsOr({}, "chapter2"), (std::vector<std::string>{"position.x", "position.y", "yaw"}));
  EXPECT_EQ(CommandFieldsOr({}, "chapter2"), (std::vector<std::string>{"linear.x", "angular.z"}));
  EXPECT_TRUE(StateFieldsOr({}, "chapter4-reset").empty());  // by dimension
  EXPECT_EQ(StateFieldsOr({"yaw"}, "chapter2"), std::vector<std::string>{"yaw"});
}

TEST_P(ControllerUnicycle, ServesTheUnicycleWithItsFieldMapsOnly) {
  const std::vector<std::string> overrides{"output.record_every=1"};
  const scenario::Scenario s = scenario::LoadScenario("ch2-certified", overrides);
  const sim::SimulationResult reference = scenario::RunScenario(s);
  const auto& cols = reference.series.columns;
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  ControllerConfig c;
  c.scenario = "ch2-certified";
  c.overrides = overrides;
  if (GetParam()) {
    c.state_fields = {"position.x", "position.y", "yaw"};
    c.command_fields = {"linear.x", "angular.z"};
  }
  c.initial_estimate_from_scenario = true;  // x̂(0) as `dwell run`
  Controller ctl(c);
  World world("ch2-certified", overrides, c.state_fields, c.command_fields);
  ASSERT_EQ(world.ticks() + 1, static_cast<std::int64_t>(reference.series.rows()));
  const std::int64_t origin_ns = 1'000'000'000;
  const auto period_ns = static_cast<std::int64_t>(std::llround(world.period_s() * 1e9));
  double worst = 0.0;
  for (std::int64_t k = 0; k <= world.ticks(); ++k) {
    const std::int64_t t_ns = origin_ns + k * period_ns;
    if (auto pose = world.Measure(k, t_ns, "world")) {
      ASSERT_EQ(ctl.OfferPose(*pose, t_ns), "") << "tick " << k;
    }
    const TickOutput& out = ctl.Tick(t_ns);
    ASSERT_TRUE(out.stepped);
    const double* row = &reference.series.values[static_cast<std::size_t>(k) * cols.size()];
    std::istringstream x_hat(ValueOf(out.values, "x_hat")), command(ValueOf(out.values, "command"));
    for (int i = 0; i < 3; ++i) {
      double value = 0.0;
      x_hat >> value;
      worst = std::max(worst, std::abs(value - row[col("x_hat_" + std::to_string(i))]));
    }
    for (int j = 0; j < 2; ++j) {
      double value = 0.0;
      command >> value;
      worst = std::max(worst, std::abs(value - row[col("v_" + std::to_string(j))]));
      ASSERT_EQ(out.twist[j == 0 ? 0 : 5], value) << "tick " << k;  // identity mapping: the command's bits
    }
    ASSERT_EQ(out.twist[1], 0.0);
    ASSERT_EQ(out.twist[2], 0.0);
    ASSERT_EQ(out.twist[3], 0.0);
    ASSERT_EQ(out.twist[4], 0.0);
    ASSERT_EQ(ValueOf(out.values, "mode"), row[col("mode")] == 1.0 ? "u" : "a") << "tick " << k;
    ASSERT_LE(worst, 1e-12) << "tick " << k;
    if (k == world.ticks()) {
      EXPECT_EQ(ValueOf(out.values, "cycle"), "4");
      EXPECT_EQ(row[col("cycle")], 4.0);
      EXPECT_EQ(ValueOf(out.values, "late"), "0");
    }
    world.Advance(k, out.twist);
  }
}

// GIVEN poses whose heading turns through ±π several times, both ways WHEN
// they pass the PoseGate THEN the state's θ is continuous (the quaternion's
// yaw in (−π, π] unwrapped near the previous pose's) to a few ulp.
TEST(PoseGate, AHeadingTurningThroughPiStaysContinuous) {
  PoseGateConfig gc;
  gc.fields = ParseStateFields({"position.x", "position.y", "yaw"}, 3, "~state_fields");
  gc.stale_after_s = 1.0;
  PoseGate gate(gc);
  Vec x(3);
  x << 0.0, 0.0, 0.0;
  std::int64_t t_ns = 0;
  const auto feed = [&](double theta) {
    x[2] = theta;
    t_ns += 10'000'000;
    ASSERT_EQ(gate.Offer(PoseOf(x, gc.fields, t_ns, ""), t_ns), PoseVerdict::kAccepted);
    const auto m = gate.Take(t_ns, 0, 0.01);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->state[2], theta, 1e-14) << theta;
  };
  for (int i = 0; i <= 200; ++i) feed(0.1 * i);   // up to 20 rad: three turns through +π
  for (int i = 200; i >= -300; --i) feed(0.1 * i);  // back down to −30 rad
}

}  // namespace
}  // namespace dwell::ros_bridge
