/// include/dwell/supervisor/: the online dwell policy and the deployable
/// per-tick Supervisor. A Python loop drives it like a robot would:
///
///     sup = Supervisor(config); sup.reset(0.0, x_hat0)
///     for k in range(N):
///         status = sup.step(k * T, measurement=y_or_None)
///         apply(status.command)
///
/// step() returns a copy of the Status snapshot (so a list of them keeps
/// every tick), with the command in status.command.

#include <string>

#include "common.hpp"
#include "fields.hpp"
#include "dwell/supervisor/dwell_policy.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::python {

using namespace pybind11::literals;

constexpr const char* kSupervisorWhose = "supervisor's";

void InitSupervisor(py::module_& m) {
  using namespace dwell::supervisor;

  py::enum_<DwellCondition> condition(m, "DwellCondition",
                                      "The dwell-time condition a supervisor evaluates online.");
  condition.value("thm31", DwellCondition::kThm31)
      .value("rem31", DwellCondition::kRem31)
      .value("thm41", DwellCondition::kThm41)
      .value("rem41", DwellCondition::kRem41)
      .value("rem42", DwellCondition::kRem42)
      .value("thm41_reset", DwellCondition::kThm41Reset)
      .value("rem42_reset", DwellCondition::kRem42Reset)
      .value("thm21", DwellCondition::kThm21)
      .value("thm51", DwellCondition::kThm51)
      .value("thm52", DwellCondition::kThm52)
      .value("rem51", DwellCondition::kRem51)
      .def(py::init(&ParseDwellCondition), "text"_a, "From 'thm3.1', 'rem4.2-reset', ...; ValueError listing the names.")
      .def_property_readonly("text", [](DwellCondition c) { return ToString(c); })
      .def_property_readonly("uses_reset_map", &UsesResetMap, "chapter-4 reset-map conditions (no minimum dwell)")
      .def_property_readonly("bounds_lyapunov_value", &BoundsLyapunovValue, "chapter-3 conditions (bounds on V_sigma)");
  condition.attr("__str__") = py::cpp_function([](DwellCondition c) { return ToString(c); }, py::is_method(condition),
                                               py::name("__str__"));
  py::implicitly_convertible<py::str, DwellCondition>();
  m.def("parse_dwell_condition", &ParseDwellCondition, "name"_a);
  m.def("uses_reset_map", &UsesResetMap, "condition"_a);
  m.def("bounds_lyapunov_value", &BoundsLyapunovValue, "condition"_a);

  py::class_<ErrorNorms> norms(m, "ErrorNorms",
                               "|e| = |x - x_sigma| (4-1), |e_hat| = |x_hat - x_sigma| (3-3), |e_tilde| = |x - x_hat| (3-4).");
  norms.def_readwrite("e", &ErrorNorms::e)
      .def_readwrite("e_hat", &ErrorNorms::e_hat)
      .def_readwrite("e_tilde", &ErrorNorms::e_tilde)
      .def_readwrite("tracking_lyapunov", &ErrorNorms::tracking_lyapunov,
                     "the design's V1 when it is not |e_hat|^2/2: chapter 2's w^2/2 + |z_tilde|^2/2 (2-30)")
      .def("lyapunov_value", &ErrorNorms::LyapunovValue, "V_sigma = |e_hat|^2/2 + |e_tilde|^2/2 (3-13)-(3-15).")
      .def("design_lyapunov_value", &ErrorNorms::DesignLyapunovValue,
           "V_sigma = tracking_lyapunov + |e_tilde|^2/2 (2-32), chapter 2.");
  DefKeywordInit(norms, {"e", "e_hat", "e_tilde", "tracking_lyapunov"});
  DefFieldRepr(norms, {"e", "e_hat", "e_tilde", "tracking_lyapunov"});

  py::class_<DwellConditionConfig> condition_config(
      m, "DwellConditionConfig",
      "Condition, Lipschitz constant, d_bar and bounds (V_M, V_T for chapter 3; e_M, ehat_T for chapter 4):\n"
      "a design's dwell section; the gains are the controller's and the observer's.");
  condition_config.def_readwrite("condition", &DwellConditionConfig::condition)
      .def_readwrite("lipschitz", &DwellConditionConfig::lipschitz, "c (3-19), (4-9)")
      .def_readwrite("d_bar", &DwellConditionConfig::d_bar, "Euclidean bound on |d|")
      .def_readwrite("V_M", &DwellConditionConfig::V_M)
      .def_readwrite("V_T", &DwellConditionConfig::V_T)
      .def_readwrite("e_M", &DwellConditionConfig::e_M)
      .def_readwrite("ehat_T", &DwellConditionConfig::ehat_T);
  DefKeywordInit(condition_config, {"condition", "lipschitz", "d_bar", "V_M", "V_T", "e_M", "ehat_T"});
  DefFieldRepr(condition_config, {"condition", "lipschitz", "d_bar", "V_M", "V_T", "e_M", "ehat_T"});

  py::class_<DwellPolicyConfig, DwellConditionConfig> policy_config(
      m, "DwellPolicyConfig", "A DwellConditionConfig with the gains (minimum eigenvalues) the condition reads.");
  policy_config.def_readwrite("tracking_gain", &DwellPolicyConfig::tracking_gain, "k1 (3-10) or k (4-17)")
      .def_readwrite("observer_gain", &DwellPolicyConfig::observer_gain, "k2 (3-6) or k_etilde (4-19)")
      .def_readwrite("second_tracking_gain", &DwellPolicyConfig::second_tracking_gain, "k2 (2-20), thm2.1 only")
      .def("validate", &DwellPolicyConfig::Validate, "Empty when valid, else one line naming the field.");
  DefKeywordInit(policy_config, {"condition", "tracking_gain", "observer_gain", "lipschitz", "d_bar",
                                 "second_tracking_gain", "V_M", "V_T", "e_M", "ehat_T"});
  DefFieldRepr(policy_config, {"condition", "tracking_gain", "observer_gain", "lipschitz", "d_bar",
                               "second_tracking_gain", "V_M", "V_T", "e_M", "ehat_T"});

  py::class_<DwellPolicy>(m, "DwellPolicy", "The dwell-time condition evaluated online (immutable, never throws).")
      .def(py::init<const DwellPolicyConfig&>(), "config"_a)
      .def_property_readonly("config", &DwellPolicy::config)
      .def("min_dwell", &DwellPolicy::MinDwell, "at_entry"_a,
           "Minimum time in F from the errors at entry: (3-16) or (4-10); 0 with reset maps.")
      .def("max_dwell", &DwellPolicy::MaxDwell, "at_exit"_a,
           "Maximum time outside F from the errors at exit: (3-17), Remark 3.1, (4-11), Remark 4.1, Remark 4.2\n"
           "or the reset-map form; 0 when the exit state already violates its bound.")
      .def("worst_case_bound", &DwellPolicy::WorstCaseBound, "at_exit"_a, "elapsed_s"_a,
           "Worst-case V_sigma (ch. 3) or |e| (ch. 4) elapsed_s after the exit: (3-22), (4-14)-(4-15), ...")
      .def("bounded_value", &DwellPolicy::BoundedValue, "errors"_a, "V_sigma (ch. 3) or |e| (ch. 4) of these errors.")
      .def("upper_bound", &DwellPolicy::UpperBound, "V_M or e_M")
      .def("threshold", &DwellPolicy::Threshold, "V_T or ehat_T")
      .def_property_readonly("rates", &DwellPolicy::rates,
                             "lambda_s, lambda_u (and lambda_etilde, delta for ch. 4; ch. 3 stores d_bar^2/2 in delta)");

  py::enum_<Mode> mode(m, "Mode", "Feedback available (a) or denied (u).");
  mode.value("feedback", Mode::kFeedback).value("denied", Mode::kDenied);
  DefEnumText(mode, {{"a", Mode::kFeedback}, {"u", Mode::kDenied}});

  py::enum_<MinDwellClock> clock(m, "MinDwellClock", "When the minimum dwell's clock starts.");
  clock.value("physical_entry", MinDwellClock::kPhysicalEntry).value("end_of_return", MinDwellClock::kEndOfReturn);
  DefEnumText(clock, {{"physical_entry", MinDwellClock::kPhysicalEntry}, {"end_of_return", MinDwellClock::kEndOfReturn}});

  py::class_<Measurement> measurement_cls(m, "Measurement", "A measurement of the full state, time-stamped by the sensor.");
  measurement_cls.def(py::init([](double time_s, const Vec& state) { return Measurement{time_s, state}; }), "time_s"_a,
                  "state"_a)
      .def_readwrite("time_s", &Measurement::time_s)
      .def_readwrite("state", &Measurement::state);
  DefFieldRepr(measurement_cls, {"time_s", "state"});

  py::class_<HolonomicObserverConfig> observer_cls(m, "HolonomicObserverConfig",
                                                   "The observer (3-6)/(4-19) and the estimator's integration.");
  DefFields(observer_cls);
  py::class_<HolonomicControllerConfig> controller_cls(m, "HolonomicControllerConfig",
                                                       "The tracking controller (3-10)/(4-17).");
  DefFields(controller_cls);

  py::class_<SupervisorConfig> config_cls(m, "SupervisorConfig",
                                      "Everything a Supervisor needs: model, switching trajectory, dwell policy,\n"
                                      "observer and controller constants, feedback timeout. Scenario.supervisor\n"
                                      "gives a scenario's.");
  config_cls
      .def_property(
          "model", [](const SupervisorConfig& c) { return std::const_pointer_cast<models::Drift>(c.model); },
          [](SupervisorConfig& c, std::shared_ptr<models::Drift> d) { c.model = std::move(d); },
          "the agent's model f of (3-1)")
      .def_property(
          "trajectory",
          [](const SupervisorConfig& c) { return std::const_pointer_cast<planning::SwitchingTrajectory>(c.trajectory); },
          [](SupervisorConfig& c, std::shared_ptr<planning::SwitchingTrajectory> t) { c.trajectory = std::move(t); })
      .def_readwrite("dwell", &SupervisorConfig::dwell)
      .def_readwrite("observer", &SupervisorConfig::observer)
      .def_readwrite("controller", &SupervisorConfig::controller)
      .def("policy_config", &SupervisorConfig::PolicyConfig, "dwell with the controller's and the observer's gains")
      .def_readwrite("feedback_timeout_s", &SupervisorConfig::feedback_timeout_s)
      .def_readwrite("min_dwell_clock", &SupervisorConfig::min_dwell_clock)
      .def("validate", &SupervisorConfig::Validate, "Empty when valid, else one line naming the field.")
      .def("copy", [](const SupervisorConfig& c) { return c; });
  DefKeywordInit(config_cls, {"model", "trajectory", "dwell", "observer", "controller", "feedback_timeout_s",
                              "min_dwell_clock"});
  DefFieldRepr(config_cls, {"dwell", "observer", "controller", "feedback_timeout_s"});

  py::class_<Status> status(m, "Status", "Snapshot after a step(): mode, planner phase, budget, bounds, x_hat,\n"
                                         "x_sigma, x_sigma_dot and the command.");
  status.def_readonly("mode", &Status::mode)
      .def_readonly("phase", &Status::phase)
      .def_readonly("cycle", &Status::cycle, "number of excursions begun")
      .def_readonly("entered", &Status::entered, "feedback regained this tick (t_a)")
      .def_readonly("exited", &Status::exited, "feedback loss detected this tick")
      .def_readonly("excursion_began", &Status::excursion_began)
      .def_readonly("last_entry_s", &Status::last_entry_s)
      .def_readonly("last_exit_s", &Status::last_exit_s)
      .def_readonly("excursion_start_s", &Status::excursion_start_s)
      .def_readonly("min_dwell_s", &Status::min_dwell_s, "dt_a of the current cycle")
      .def_readonly("max_dwell_s", &Status::max_dwell_s, "dt_u of the current / last excursion")
      .def_readonly("budget_left_s", &Status::budget_left_s, "in F: min dwell left; outside: max dwell left")
      .def_readonly("bounded_value", &Status::bounded_value, "V_sigma or |e| as estimated")
      .def_readonly("worst_case_bound", &Status::worst_case_bound)
      .def_readonly("upper_bound", &Status::upper_bound, "V_M or e_M")
      .def_readonly("threshold", &Status::threshold, "V_T or ehat_T")
      .def_readonly("errors", &Status::errors)
      .def_readonly("x_hat", &Status::x_hat)
      .def_readonly("x_sigma", &Status::x_sigma)
      .def_readonly("x_sigma_dot", &Status::x_sigma_dot)
      .def_readonly("command", &Status::command)
      .def_readonly("budget_kind", &Status::budget_kind, "which budget budget_left_s is")
      .def_readonly("late", &Status::late, "the excursion under way has overrun its maximum dwell")
      .def_property_readonly(
          "design_values", [](const Status& s) { return std::vector<double>(s.design_values.begin(), s.design_values.end()); },
          "the design's monitor values, named by Supervisor.design_value_names")
      .def_readonly("rejected_measurements", &Status::rejected_measurements, "present but unusable, since reset")
      .def_readonly("rejected_odometry", &Status::rejected_odometry, "present but unusable, since reset")
      .def_readonly("invalid_ticks", &Status::invalid_ticks, "ticks whose inputs the estimator refused");
  DefFieldRepr(status, {"mode", "phase", "cycle", "budget_left_s", "command"});

  py::enum_<BudgetKind> budget_kind(m, "BudgetKind", "Which budget Status.budget_left_s is.");
  budget_kind.value("min_dwell_left", BudgetKind::kMinDwellLeft).value("max_dwell_left", BudgetKind::kMaxDwellLeft);
  DefEnumText(budget_kind, {{"min_dwell_left", BudgetKind::kMinDwellLeft}, {"max_dwell_left", BudgetKind::kMaxDwellLeft}});

  py::class_<SupervisorState>(m, "SupervisorState",
                              "The whole per-tick state of a Supervisor (a checkpoint): Supervisor.state, .restore().")
      .def("copy", [](const SupervisorState& s) { return SupervisorState(s); });

  py::class_<Supervisor>(m, "Supervisor",
                         "The per-tick chain: measurement? -> estimator -> dwell budget -> planner -> controller.\n"
                         "Same object the simulator and a robot drive. Construction validates (ValueError).")
      .def(py::init<SupervisorConfig>(), "config"_a)
      .def(
          "reset",
          [](Supervisor& s, double t0, const Vec& x_hat0) {
            RequireDim("x_hat0", x_hat0, s.dim(), kSupervisorWhose);
            s.Reset(t0, x_hat0);
          },
          "t0"_a, "x_hat0"_a, "Start at t0 with estimate x_hat0, inside F (Assumption 3.2).")
      .def(
          "step",
          [](Supervisor& s, double t, const py::object& measurement, const std::optional<Vec>& odometry) {
            std::optional<Measurement> y;
            if (!measurement.is_none()) {
              if (py::isinstance<Measurement>(measurement)) {
                y = measurement.cast<Measurement>();
              } else {
                y = Measurement{t, measurement.cast<Vec>()};
              }
              RequireDim("measurement", y->state, s.dim(), kSupervisorWhose);
            }
            if (odometry) RequireDim("odometry", *odometry, s.dim(), kSupervisorWhose);
            Vec command(s.dim());
            return Status(s.Step(t, y ? &*y : nullptr, odometry ? &*odometry : nullptr, command));
          },
          "t"_a, "measurement"_a = py::none(), "odometry"_a = py::none(),
          "One control tick at time t (non-decreasing). measurement: a Measurement, or the measured state\n"
          "(time-stamped t), or None; odometry: measured velocity or None. Returns a copy of the Status;\n"
          "the command v is status.command.")
      .def_property_readonly("status", [](const Supervisor& s) { return Status(s.status()); })
      .def_property_readonly("config", &Supervisor::config, "the SupervisorConfig it was made from")
      .def_property_readonly("design_name", [](const Supervisor& s) { return s.design().info().name; })
      .def_property_readonly("design_value_names", [](const Supervisor& s) { return s.design().info().value_names; },
                             "names of Status.design_values")
      .def_property_readonly("state", [](const Supervisor& s) { return SupervisorState(s.state()); },
                             "a copy of the whole per-tick state (a checkpoint)")
      .def("restore", &Supervisor::Restore, "state"_a, "Go back to a state taken with .state.")
      .def_property_readonly("policy", [](const Supervisor& s) { return DwellPolicy(s.policy()); })
      .def_property_readonly("dim", &Supervisor::dim);
}

}  // namespace dwell::python
