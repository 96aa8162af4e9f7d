/// include/dwell/planning/: desired paths g(x_d, t) (circle, polyline, the Bézier
/// spline with its unicycle reference (2-6)) and the
/// switching / auxiliary trajectory x_sigma (3-24), (4-20), (4-21) with its
/// caller-owned SwitchingSchedule.

#include <string>
#include <tuple>

#include "common.hpp"
#include "fields.hpp"
#include "dwell/planning/bezier_path.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/planning/path.hpp"
#include "dwell/planning/polyline_path.hpp"
#include "dwell/planning/switching_trajectory.hpp"

namespace dwell::python {

using namespace pybind11::literals;

void InitPlanning(py::module_& m) {
  using namespace dwell::planning;

  py::class_<PlanarEmbedding> embedding(
      m, "PlanarEmbedding",
      "How a planar curve sits in an n-dimensional state: x/y components, optional heading component\n"
      "(unwrapped tangent heading), constant values for the other components.");
  embedding.def_readwrite("dim", &PlanarEmbedding::dim)
      .def_readwrite("x_component", &PlanarEmbedding::x_component)
      .def_readwrite("y_component", &PlanarEmbedding::y_component)
      .def_readwrite("heading_component", &PlanarEmbedding::heading_component)
      .def_readwrite("constant_values", &PlanarEmbedding::constant_values)
      .def("validate", &PlanarEmbedding::Validate, "ValueError naming the field and the rule.");
  DefKeywordInit(embedding, {"dim", "x_component", "y_component", "heading_component", "constant_values"});
  DefFieldRepr(embedding, {"dim", "x_component", "y_component", "heading_component", "constant_values"});

  py::class_<Path, std::shared_ptr<Path>>(m, "Path", "A desired path g(x_d, t) with its time derivative.")
      .def_property_readonly("dim", &Path::dim)
      .def(
          "evaluate",
          [](const Path& p, double t) {
            Vec g(p.dim()), g_dot(p.dim());
            p.Evaluate(t, g, g_dot);
            return std::make_tuple(g, g_dot);
          },
          "t"_a, "(g, g_dot) at time t (right derivative at polyline vertices).")
      .def("describe", &Path::Describe)
      .def("__repr__", [](const Path& p) { return "<Path " + p.Describe() + ">"; });

  py::class_<CirclePathOptions> circle_options(m, "CirclePathOptions",
                                               "g(t) = c + r [cos phi, sin phi], phi = phi0 + omega t.");
  circle_options.def_readwrite("center_x_m", &CirclePathOptions::center_x_m)
      .def_readwrite("center_y_m", &CirclePathOptions::center_y_m)
      .def_readwrite("radius_m", &CirclePathOptions::radius_m)
      .def_readwrite("angular_rate_rad_s", &CirclePathOptions::angular_rate_rad_s)
      .def_readwrite("initial_phase_rad", &CirclePathOptions::initial_phase_rad)
      .def_readwrite("embedding", &CirclePathOptions::embedding)
      .def("validate", &CirclePathOptions::Validate);
  DefKeywordInit(circle_options,
                 {"center_x_m", "center_y_m", "radius_m", "angular_rate_rad_s", "initial_phase_rad", "embedding"});
  DefFieldRepr(circle_options, {"center_x_m", "center_y_m", "radius_m", "angular_rate_rad_s", "initial_phase_rad"});

  py::class_<CirclePath, Path, std::shared_ptr<CirclePath>>(
      m, "CirclePath", "Circle at a constant angular rate (Sections 3.6, 3.7, 4.6).")
      .def(py::init<CirclePathOptions>(), "options"_a = CirclePathOptions{})
      .def_property_readonly("options", &CirclePath::options);

  py::class_<PolylinePathOptions> polyline_options(m, "PolylinePathOptions",
                                                   "Waypoints at constant speed, open or closed.");
  polyline_options.def_readwrite("waypoints", &PolylinePathOptions::waypoints)
      .def_readwrite("speed_mps", &PolylinePathOptions::speed_mps)
      .def_readwrite("closed", &PolylinePathOptions::closed)
      .def_readwrite("initial_arc_length_m", &PolylinePathOptions::initial_arc_length_m)
      .def_readwrite("embedding", &PolylinePathOptions::embedding)
      .def("validate", &PolylinePathOptions::Validate);
  DefKeywordInit(polyline_options, {"waypoints", "speed_mps", "closed", "initial_arc_length_m", "embedding"});
  DefFieldRepr(polyline_options, {"waypoints", "speed_mps", "closed", "initial_arc_length_m"});

  py::class_<PolylinePath, Path, std::shared_ptr<PolylinePath>>(m, "PolylinePath",
                                                                "Polyline through waypoints at constant speed.")
      .def(py::init<PolylinePathOptions>(), "options"_a)
      .def_property_readonly("options", &PolylinePath::options)
      .def_property_readonly("length_m", &PolylinePath::length_m);

  // ---- Bézier spline and the unicycle reference (2-6) ----
  const auto vec = [](const auto& v) {  // fixed-size Eigen vector -> a fresh numpy array (common.hpp's Vec caster)
    Vec out(static_cast<Eigen::Index>(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = v[i];
    return out;
  };

  py::class_<BezierSegment> bezier_segment(m, "BezierSegment",
                                           "One cubic Bezier segment: control_points P0..P3 ([[x, y] x 4], m) and\n"
                                           "duration_s T > 0.");
  bezier_segment.def_readwrite("control_points", &BezierSegment::control_points)
      .def_readwrite("duration_s", &BezierSegment::duration_s);
  DefKeywordInit(bezier_segment, {"control_points", "duration_s"});
  DefFieldRepr(bezier_segment, {"control_points", "duration_s"});

  py::enum_<DriveDirection> direction(m, "DriveDirection", "forward: v_d1 = |p'|; reverse: v_d1 = -|p'|, theta_d along -p'.");
  direction.value("forward", DriveDirection::kForward).value("reverse", DriveDirection::kReverse);
  DefEnumText(direction, {{"forward", DriveDirection::kForward}, {"reverse", DriveDirection::kReverse}});

  py::class_<BezierPathOptions> bezier_options(
      m, "BezierPathOptions",
      "Cubic segments joined C1 in time, start time, drive direction, the branch of theta_d(t0), the joint\n"
      "tolerance and the embedding (default: the pose (x, y, theta)).");
  bezier_options.def_readwrite("segments", &BezierPathOptions::segments)
      .def_readwrite("start_time_s", &BezierPathOptions::start_time_s)
      .def_readwrite("direction", &BezierPathOptions::direction)
      .def_readwrite("initial_heading_near_rad", &BezierPathOptions::initial_heading_near_rad)
      .def_readwrite("joint_tolerance", &BezierPathOptions::joint_tolerance)
      .def_readwrite("embedding", &BezierPathOptions::embedding)
      .def("validate", &BezierPathOptions::Validate, "InvalidParameter naming the segment, the value and the rule.");
  DefKeywordInit(bezier_options,
                 {"segments", "start_time_s", "direction", "initial_heading_near_rad", "joint_tolerance", "embedding"});
  DefFieldRepr(bezier_options, {"segments", "start_time_s", "direction", "initial_heading_near_rad", "joint_tolerance"});

  py::class_<PlanarSample>(m, "PlanarSample", "p and its first three time derivatives at one time.")
      .def_property_readonly("p", [vec](const PlanarSample& s) { return vec(s.p); })
      .def_property_readonly("p_dot", [vec](const PlanarSample& s) { return vec(s.p_dot); })
      .def_property_readonly("p_ddot", [vec](const PlanarSample& s) { return vec(s.p_ddot); })
      .def_property_readonly("p_dddot", [vec](const PlanarSample& s) { return vec(s.p_dddot); });

  py::class_<UnicycleReference>(m, "UnicycleReference",
                                "The reference of (2-6): q_d = (x_d, y_d, theta_d) (theta_d unwrapped), q_d_dot,\n"
                                "v_d = (v_d1, v_d2), v_d_dot.")
      .def_property_readonly("q_d", [vec](const UnicycleReference& r) { return vec(r.q_d); })
      .def_property_readonly("q_d_dot", [vec](const UnicycleReference& r) { return vec(r.q_d_dot); })
      .def_property_readonly("v_d", [vec](const UnicycleReference& r) { return vec(r.v_d); })
      .def_property_readonly("v_d_dot", [vec](const UnicycleReference& r) { return vec(r.v_d_dot); });

  py::class_<CurvatureJump> curvature_jump(m, "CurvatureJump", "Curvature on both sides of the joint after segment `joint`.");
  curvature_jump.def_readonly("joint", &CurvatureJump::joint)
      .def_readonly("time_s", &CurvatureJump::time_s)
      .def_readonly("curvature_before_1pm", &CurvatureJump::curvature_before_1pm)
      .def_readonly("curvature_after_1pm", &CurvatureJump::curvature_after_1pm)
      .def_readonly("jump_1pm", &CurvatureJump::jump_1pm)
      .def_readonly("yaw_rate_jump_rad_s", &CurvatureJump::yaw_rate_jump_rad_s);
  DefFieldRepr(curvature_jump, {"joint", "time_s", "curvature_before_1pm", "curvature_after_1pm", "jump_1pm",
                                "yaw_rate_jump_rad_s"});

  py::class_<BezierPath, Path, std::shared_ptr<BezierPath>>(
      m, "BezierPath",
      "Cubic Bezier spline in time (Sections 2.4, 2.5), a Path in its embedding, and the unicycle reference\n"
      "of (2-6): theta_d = atan2 of +-p' unwrapped, v_d1 = +-|p'|, v_d2 = theta_d'.")
      .def(py::init<BezierPathOptions>(), "options"_a)
      .def_property_readonly("options", &BezierPath::options)
      .def_property_readonly("segment_count", &BezierPath::segment_count)
      .def_property_readonly("start_time_s", &BezierPath::start_time_s)
      .def_property_readonly("end_time_s", &BezierPath::end_time_s)
      .def("segment_at", &BezierPath::SegmentAt, "t"_a, "The segment that evaluates t (the later one at a joint).")
      .def("evaluate_planar", &BezierPath::EvaluatePlanar, "t"_a, "p and its first three time derivatives at t (analytic).")
      .def(
          "evaluate_reference",
          [](const BezierPath& p, double t) {
            UnicycleReference r;
            p.EvaluateReference(t, r);
            return r;
          },
          "t"_a, "q_d, q_d_dot, v_d, v_d_dot of (2-6) at t.")
      .def("curvature_jumps", &BezierPath::CurvatureJumps, "One CurvatureJump per joint.");

  py::enum_<BlendKind> blend(m, "BlendKind", "S(rho) in H(S(rho), q, r) of (3-24).");
  blend.value("smootherstep", BlendKind::kSmootherStep).value("linear", BlendKind::kLinear);
  DefEnumText(blend, {{"smootherstep", BlendKind::kSmootherStep}, {"linear", BlendKind::kLinear}});

  py::enum_<HoldPoint> hold_point(m, "HoldPoint", "Where the inside partition of (3-24) ends: x_b + Phi inside F, or x_b.");
  hold_point.value("inside", HoldPoint::kInside).value("boundary", HoldPoint::kBoundary);
  DefEnumText(hold_point, {{"inside", HoldPoint::kInside}, {"boundary", HoldPoint::kBoundary}});
  m.def("derive_hold_margin", &DeriveHoldMargin, "entry_bound_m"_a, "exit_bound_m"_a, "cushion_depth_m"_a,
        "blend"_a = BlendKind::kSmootherStep,
        "Depth of the hold point inside F that keeps the agent in F while it approaches and holds there\n"
        "(max over rho of [E_M r^rho - D (1 - S(rho))] / S(rho), r = E_T / E_M; docs/FIDELITY.md).");

  py::enum_<SwitchingPhase> phase(m, "SwitchingPhase", "Where x_sigma is (see switching_trajectory.hpp).");
  phase.value("idle", SwitchingPhase::kIdle)
      .value("inside", SwitchingPhase::kInside)
      .value("awaiting_exit", SwitchingPhase::kAwaitingExit)
      .value("u0", SwitchingPhase::kU0)
      .value("u1", SwitchingPhase::kU1)
      .value("u2", SwitchingPhase::kU2)
      .value("u3", SwitchingPhase::kU3)
      .value("at_cushion", SwitchingPhase::kAtCushion);
  DefEnumText(phase, {{"idle", SwitchingPhase::kIdle},
                      {"inside", SwitchingPhase::kInside},
                      {"awaiting_exit", SwitchingPhase::kAwaitingExit},
                      {"u0", SwitchingPhase::kU0},
                      {"u1", SwitchingPhase::kU1},
                      {"u2", SwitchingPhase::kU2},
                      {"u3", SwitchingPhase::kU3},
                      {"at_cushion", SwitchingPhase::kAtCushion}});

  py::enum_<ScheduleMode> schedule_mode(m, "ScheduleMode", "What the caller last began.");
  schedule_mode.value("idle", ScheduleMode::kIdle)
      .value("inside", ScheduleMode::kInside)
      .value("excursion", ScheduleMode::kExcursion)
      .value("reset_excursion", ScheduleMode::kResetExcursion);

  py::enum_<ScheduleStatus> schedule_status(m, "ScheduleStatus", "Result of a begin_* call (schedule unchanged unless ok).");
  schedule_status.value("ok", ScheduleStatus::kOk)
      .value("invalid_time", ScheduleStatus::kInvalidTime)
      .value("invalid_duration", ScheduleStatus::kInvalidDuration)
      .value("invalid_anchor", ScheduleStatus::kInvalidAnchor);

  py::class_<SwitchingTrajectoryOptions> options(m, "SwitchingTrajectoryOptions",
                                                 "Cushion depth |Phi| (4-16), partition weights p0..p3 (3-24), blend,\n"
                                                 "intermediate point scale (Section 3.7), alpha of Remark 3.3.");
  DefFields(options);
  options.def("validate", &SwitchingTrajectoryOptions::Validate);
  DefFieldRepr(options, {"cushion_depth_m", "partition_weights", "blend", "intermediate_scale",
                         "intermediate_components", "min_inside_duration_s", "hold_point", "hold_margin_m"});

  py::class_<SwitchingSchedule> schedule_cls(m, "SwitchingSchedule",
                                         "The caller-owned schedule of one agent's trajectory (written by begin_*).");
  schedule_cls.def(py::init<>())
      .def_readwrite("mode", &SwitchingSchedule::mode)
      .def_readwrite("inside_start_s", &SwitchingSchedule::inside_start_s)
      .def_readwrite("inside_duration_s", &SwitchingSchedule::inside_duration_s)
      .def_readwrite("excursion_start_s", &SwitchingSchedule::excursion_start_s)
      .def_readwrite("excursion_budget_s", &SwitchingSchedule::excursion_budget_s)
      .def_readwrite("partition_bounds_s", &SwitchingSchedule::partition_bounds_s, "b0..b4 of (3-24)")
      .def_readwrite("reset_anchor", &SwitchingSchedule::reset_anchor)
      .def("copy", [](const SwitchingSchedule& s) { return s; });
  DefFieldRepr(schedule_cls, {"mode", "inside_start_s", "inside_duration_s", "excursion_start_s", "excursion_budget_s"});

  py::class_<SwitchingSample> sample_cls(m, "SwitchingSample", "The phase at an evaluated time and how far along it is.");
  sample_cls.def(py::init<>())
      .def_readonly("phase", &SwitchingSample::phase)
      .def_readonly("phase_time_left_s", &SwitchingSample::phase_time_left_s)
      .def_readonly("rho", &SwitchingSample::rho, "rho of (3-24); 1 in holds");
  DefFieldRepr(sample_cls, {"phase", "phase_time_left_s", "rho"});

  py::class_<ReferencePoints>(m, "ReferencePoints", "g, x_b, x_int, x_eps and their derivatives at one time.")
      .def(py::init<>())
      .def_readonly("g", &ReferencePoints::g)
      .def_readonly("g_dot", &ReferencePoints::g_dot)
      .def_readonly("x_b", &ReferencePoints::x_b)
      .def_readonly("x_b_dot", &ReferencePoints::x_b_dot)
      .def_readonly("x_int", &ReferencePoints::x_int)
      .def_readonly("x_int_dot", &ReferencePoints::x_int_dot)
      .def_readonly("x_eps", &ReferencePoints::x_eps)
      .def_readonly("x_eps_dot", &ReferencePoints::x_eps_dot);

  py::class_<SwitchingTrajectory, std::shared_ptr<SwitchingTrajectory>>(
      m, "SwitchingTrajectory",
      "Switching trajectory x_bar_d (3-24) / auxiliary trajectory x_sigma (4-20), (4-21): blends between the\n"
      "path g, the boundary point x_b (or x_int) and the cushion x_eps with H(S, q, r) = S q + (1 - S) r.\n"
      "Immutable; the schedule is a SwitchingSchedule the caller owns.")
      .def(py::init([](std::shared_ptr<regions::ShapedRegion> region, std::shared_ptr<Path> path,
                       SwitchingTrajectoryOptions o) {
             return std::make_shared<SwitchingTrajectory>(std::move(region), std::move(path), std::move(o));
           }),
           "region"_a, "path"_a, "options"_a = SwitchingTrajectoryOptions{})
      .def_property_readonly("dim", &SwitchingTrajectory::dim)
      .def_property_readonly("options", &SwitchingTrajectory::options)
      .def("describe", &SwitchingTrajectory::Describe)
      .def("__repr__", [](const SwitchingTrajectory& s) { return "<SwitchingTrajectory " + s.Describe() + ">"; })
      .def("make_schedule", &SwitchingTrajectory::MakeSchedule, "An idle schedule sized for this trajectory.")
      .def("begin_inside", &SwitchingTrajectory::BeginInside, "t_a"_a, "min_dwell_s"_a, "schedule"_a,
           "Observer design: inside phase x_eps -> x_int over max(dt_a, alpha) from t_a (Remark 3.3).")
      .def("begin_excursion", &SwitchingTrajectory::BeginExcursion, "t_u"_a, "max_dwell_s"_a, "schedule"_a,
           "Observer design: excursion x_int -> g -> x_eps over the maximum dwell dt_u from t_u (3-24)/(4-20).")
      .def(
          "begin_reset",
          [](const SwitchingTrajectory& s, double t_a, const Vec& x_at_reset, double max_dwell_s,
             SwitchingSchedule& schedule) { return s.BeginReset(t_a, x_at_reset, max_dwell_s, schedule); },
          "t_a"_a, "x_at_reset"_a, "max_dwell_s"_a, "schedule"_a,
          "Reset-map design (4-21): the excursion restarts from the measured x(t_a), ends at x_eps at t_a + dt_u.")
      .def(
          "evaluate",
          [](const SwitchingTrajectory& s, double t, const SwitchingSchedule& schedule) {
            Vec x_sigma(s.dim()), x_sigma_dot(s.dim());
            const SwitchingSample sample = s.Evaluate(t, schedule, x_sigma, x_sigma_dot);
            return std::make_tuple(sample, x_sigma, x_sigma_dot);
          },
          "t"_a, "schedule"_a, "(sample, x_sigma, x_sigma_dot) at t; x_sigma_dot analytic.")
      .def(
          "evaluate_reference_points",
          [](const SwitchingTrajectory& s, double t) {
            ReferencePoints p;
            s.EvaluateReferencePoints(t, p);
            return p;
          },
          "t"_a, "g, x_b, x_int, x_eps and their derivatives at t.");
}

}  // namespace dwell::python
