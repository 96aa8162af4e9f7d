/// include/dwell/estimation/: the robustifying term v_r (3-6)/(4-19), the
/// update laws of one tick (3-5), (3-7), (4-18), the reset map (Section 4.3),
/// and the switched Estimator with its mutable EstimatorState (Drake's
/// description vs. context). The per-tick calls mutate the state object in
/// place and return an EstimatorStatus, exactly as in C++.

#include <string>

#include "common.hpp"
#include "dwell/estimation/estimator.hpp"
#include "dwell/estimation/robustifying_term.hpp"
#include "dwell/estimation/update_laws.hpp"

namespace dwell::python {

using namespace pybind11::literals;

void InitEstimation(py::module_& m) {
  using namespace dwell::estimation;

  py::enum_<FeedbackMode> feedback(m, "FeedbackMode", "Index p of the active subsystem: available (a) or denied (u).");
  feedback.value("available", FeedbackMode::kAvailable).value("denied", FeedbackMode::kDenied);
  DefEnumText(feedback, {{"a", FeedbackMode::kAvailable}, {"u", FeedbackMode::kDenied}});

  py::enum_<CorrectionMode> correction(m, "CorrectionMode", "Observer (3-5)/(4-18) or reset map x_hat <- x (4.3).");
  correction.value("observer", CorrectionMode::kObserver).value("reset", CorrectionMode::kResetMap);
  DefEnumText(correction, {{"observer", CorrectionMode::kObserver}, {"reset", CorrectionMode::kResetMap}});

  py::enum_<RobustifyingForm> form(m, "RobustifyingForm", "Sliding mode (3-6)/(4-19) or high gain (footnote 1, ch. 3).");
  form.value("sliding_mode", RobustifyingForm::kSlidingMode).value("high_gain", RobustifyingForm::kHighGain);
  DefEnumText(form, {{"sliding_mode", RobustifyingForm::kSlidingMode}, {"high_gain", RobustifyingForm::kHighGain}});

  m.def(
      "sgn",
      [](const Vec& x) {
        Vec out(x.size());
        Sgn(x, out);
        return out;
      },
      "x"_a, "Componentwise sign with sgn(0) = 0; used in (3-6), (4-19).");

  py::class_<RobustifyingTerm>(m, "RobustifyingTerm",
                               "Observer term v_r(e_tilde), e_tilde = x - x_hat (3-4)/(4-3). Immutable.")
      .def_static("sliding_mode", py::overload_cast<const Mat&, double>(&RobustifyingTerm::SlidingMode), "gain"_a,
                  "d_bar"_a, "v_r = K e_tilde + d_bar sgn(e_tilde); (3-6), (4-19). K symmetric positive definite.")
      .def_static("sliding_mode", py::overload_cast<int, double, double>(&RobustifyingTerm::SlidingMode), "dim"_a,
                  "gain"_a, "d_bar"_a, "As above with K = gain I_dim.")
      .def_static("high_gain", py::overload_cast<const Mat&, double, double>(&RobustifyingTerm::HighGain), "gain"_a,
                  "d_bar"_a, "epsilon"_a, "v_r = (K + d_bar^2/epsilon I) e_tilde; footnote 1 of chapter 3.")
      .def_static("high_gain", py::overload_cast<int, double, double, double>(&RobustifyingTerm::HighGain), "dim"_a,
                  "gain"_a, "d_bar"_a, "epsilon"_a, "As above with K = gain I_dim.")
      .def(
          "compute",
          [](const RobustifyingTerm& r, const Vec& e_tilde) {
            RequireDim("e_tilde", e_tilde, r.dim());
            Vec v_r(r.dim());
            r.Compute(e_tilde, v_r);
            return v_r;
          },
          "e_tilde"_a, "v_r(e_tilde) (dim n).")
      .def_property_readonly("form", &RobustifyingTerm::form)
      .def_property_readonly("dim", &RobustifyingTerm::dim)
      .def_property_readonly("gain", &RobustifyingTerm::gain, "K (k2 of (3-6), k_etilde of (4-19))")
      .def_property_readonly("effective_gain", &RobustifyingTerm::effective_gain,
                             "K for sliding mode, K + d_bar^2/epsilon I for high gain")
      .def_property_readonly("d_bar", &RobustifyingTerm::d_bar)
      .def_property_readonly("epsilon", &RobustifyingTerm::epsilon)
      .def_property_readonly("min_gain_eigenvalue", &RobustifyingTerm::min_gain_eigenvalue,
                             "k_min: the observer decays at lambda_etilde = k_min - c (3-19), (4-13)")
      .def_property_readonly("max_effective_gain_eigenvalue", &RobustifyingTerm::max_effective_gain_eigenvalue);

  // Update laws of one tick (zero-order hold, RK4 substeps).
  m.def(
      "propagate_through_model",
      [](const models::Drift& model, double t_s, double dt_s, const Vec& input, int substeps, Vec x_hat) {
        RequireDim("x_hat", x_hat, model.dim());
        RequireDim("input", input, model.dim());
        PropagateThroughModel(model, t_s, dt_s, input, substeps, x_hat);
        return x_hat;
      },
      "model"_a, "t_s"_a, "dt_s"_a, "input"_a, "substeps"_a, "x_hat"_a,
      "x_hat(t_s + dt_s) for x_hat' = f(x_hat, s) + input, input held; the core of (3-5), (3-7), (4-18).");
  m.def(
      "observer_update",
      [](const models::Drift& model, const RobustifyingTerm& term, double t_s, double dt_s, const Vec& measured_state,
         const Vec& command, int substeps, Vec x_hat) {
        RequireDim("x_hat", x_hat, model.dim());
        RequireDim("measured_state", measured_state, model.dim());
        RequireDim("command", command, model.dim());
        Vec e_tilde(model.dim()), v_r(model.dim());
        ObserverUpdate(model, term, t_s, dt_s, measured_state, command, substeps, x_hat, e_tilde, v_r);
        return py::make_tuple(x_hat, e_tilde, v_r);
      },
      "model"_a, "robustifying_term"_a, "t_s"_a, "dt_s"_a, "measured_state"_a, "command"_a, "substeps"_a, "x_hat"_a,
      "Observer tick (3-5)/(4-18), p = a: x_hat' = f(x_hat, t) + v + v_r(x - x_hat).\n"
      "Returns (x_hat(t_s + dt_s), e_tilde, v_r).");
  m.def(
      "predictor_update",
      [](const models::Drift& model, double t_s, double dt_s, const Vec& command, int substeps, Vec x_hat) {
        RequireDim("x_hat", x_hat, model.dim());
        RequireDim("command", command, model.dim());
        PredictorUpdate(model, t_s, dt_s, command, substeps, x_hat);
        return x_hat;
      },
      "model"_a, "t_s"_a, "dt_s"_a, "command"_a, "substeps"_a, "x_hat"_a,
      "Predictor tick (3-7)/(4-18), p = u: x_hat' = f(x_hat, t) + v.");
  m.def(
      "predictor_update_with_odometry",
      [](double dt_s, const Vec& measured_velocity, Vec x_hat) {
        RequireDim("measured_velocity", measured_velocity, static_cast<int>(x_hat.size()));
        PredictorUpdateWithOdometry(dt_s, measured_velocity, x_hat);
        return x_hat;
      },
      "dt_s"_a, "measured_velocity"_a, "x_hat"_a, "Predictor fed by odometry (Section 3.7): x_hat + dt v_measured.");
  m.def(
      "apply_reset_map",
      [](const Vec& measured_state) {
        Vec x_hat;
        ApplyResetMap(measured_state, x_hat);
        return x_hat;
      },
      "measured_state"_a, "Reset map x_hat <- x (Section 4.3, 'Utilizing Reset Maps').");

  py::class_<EstimatorConfig> config_cls(m, "EstimatorConfig", "Correction mode and RK4 substeps per tick.");
  config_cls.def_readwrite("correction", &EstimatorConfig::correction)
      .def_readwrite("substeps", &EstimatorConfig::substeps)
      .def(
          "validate",
          [](const EstimatorConfig& c) {
            std::string error;
            return c.IsValid(&error) ? std::string() : error;
          },
          "Empty when valid, else the one-line reason.");
  DefKeywordInit(config_cls, {"correction", "substeps"});
  DefFieldRepr(config_cls, {"correction", "substeps"});

  py::class_<EstimatorStatus>(m, "EstimatorStatus", "Flags of one per-tick call (several may be set).")
      .def(py::init<>())
      .def_readwrite("invalid_input", &EstimatorStatus::invalid_input)
      .def_readwrite("measurement_rejected", &EstimatorStatus::measurement_rejected)
      .def_readwrite("odometry_rejected", &EstimatorStatus::odometry_rejected)
      .def_readwrite("time_gap", &EstimatorStatus::time_gap)
      .def("ok", &EstimatorStatus::ok, "No input was refused.")
      .def("clean", &EstimatorStatus::clean, "No flag at all.")
      .def("__bool__", &EstimatorStatus::ok)
      .def("__repr__", [](const EstimatorStatus& s) {
        std::string flags;
        const auto add = [&](bool f, const char* n) {
          if (f) flags += (flags.empty() ? "" : ", ") + std::string(n);
        };
        add(s.invalid_input, "invalid_input");
        add(s.measurement_rejected, "measurement_rejected");
        add(s.odometry_rejected, "odometry_rejected");
        add(s.time_gap, "time_gap");
        return "EstimatorStatus(" + (flags.empty() ? std::string("clean") : flags) + ")";
      });

  py::class_<EstimatorState> state_cls(m, "EstimatorState",
                                   "The estimator's mutable values (made by Estimator.make_state). Vector fields\n"
                                   "read as copies: assign a whole array to change one.");
  state_cls.def_readwrite("time_s", &EstimatorState::time_s)
      .def_readwrite("x_hat", &EstimatorState::x_hat)
      .def_readwrite("mode", &EstimatorState::mode)
      .def_readwrite("v_r", &EstimatorState::v_r, "v_r applied over the current tick (3-6)/(4-19)")
      .def_readwrite("e_tilde", &EstimatorState::e_tilde, "x - x_hat at the last measured tick (before correction)")
      .def_readwrite("e_tilde_norm", &EstimatorState::e_tilde_norm)
      .def_readwrite("last_measurement_time_s", &EstimatorState::last_measurement_time_s)
      .def_readwrite("entered_feedback", &EstimatorState::entered_feedback)
      .def_readwrite("left_feedback", &EstimatorState::left_feedback)
      .def_readwrite("reset_applied", &EstimatorState::reset_applied)
      .def("copy", [](const EstimatorState& s) { return s; });
  DefFieldRepr(state_cls, {"time_s", "x_hat", "mode"});

  py::class_<Estimator>(m, "Estimator",
                        "Switched estimator: observer while measured (p = a), predictor otherwise (p = u), or the\n"
                        "reset map instead of the observer. Immutable; state lives in EstimatorState.")
      .def(py::init([](std::shared_ptr<models::Drift> model, EstimatorConfig config,
                       std::optional<RobustifyingTerm> term) { return Estimator(std::move(model), config, term); }),
           "model"_a, "config"_a = EstimatorConfig{}, "robustifying_term"_a = py::none(),
           "The observer needs a term whose gain's min eigenvalue exceeds the model's Lipschitz constant\n"
           "(lambda_etilde > 0, (3-19)/(4-9)); ValueError otherwise.")
      .def_property_readonly("dim", &Estimator::dim)
      .def_property_readonly("model_description", [](const Estimator& e) { return e.model().Describe(); })
      .def_property_readonly("config", &Estimator::config)
      .def_property_readonly("robustifying_term",
                             [](const Estimator& e) -> std::optional<RobustifyingTerm> {
                               if (const RobustifyingTerm* t = e.robustifying_term()) return *t;
                               return std::nullopt;
                             })
      .def("make_state", &Estimator::MakeState, "t0_s"_a, "x_hat0"_a, "A state at t0_s with x_hat(t0) = x_hat0.")
      .def("correct", &Estimator::Correct, "state"_a, "t_s"_a, "measured_state"_a = py::none(),
           "Start of a tick: with a measurement p = a, e_tilde = x - x_hat (3-4)/(4-3), v_r (3-6)/(4-19) or\n"
           "x_hat <- x (reset map); without, p = u and v_r = 0. Mutates `state`.")
      .def("propagate", &Estimator::Propagate, "state"_a, "dt_s"_a, "command"_a, "odometry_velocity"_a = py::none(),
           "Rest of the tick: observer (3-5)/(4-18) or predictor (3-7)/(4-18) with v held over dt_s\n"
           "(odometry replaces the model when p = u, Section 3.7). Mutates `state`.")
      .def(
          "step",
          [](const Estimator& e, EstimatorState& state, double t_s, double dt_s, const Vec& command,
             const std::optional<Vec>& measured_state, const std::optional<Vec>& odometry_velocity) {
            return e.Step(state, t_s, dt_s, measured_state, odometry_velocity, command);
          },
          "state"_a, "t_s"_a, "dt_s"_a, "command"_a, "measured_state"_a = py::none(),
          "odometry_velocity"_a = py::none(), "correct then propagate (when v does not depend on v_r).");
}

}  // namespace dwell::python
