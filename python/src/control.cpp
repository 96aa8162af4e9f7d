/// include/dwell/control/: chapter 3's tracking controller (3-10) on the
/// estimate and chapter 4's generalized controller (4-17) with switched input.

#include <string>

#include "common.hpp"
#include "dwell/control/generalized_tracking.hpp"
#include "dwell/control/holonomic_tracking.hpp"

namespace dwell::python {

using namespace pybind11::literals;

void InitControl(py::module_& m) {
  using namespace dwell::control;

  m.def(
      "estimate_tracking_error",
      [](const Vec& x_hat, const Vec& x_bar_d) {
        RequireDim("x_bar_d", x_bar_d, static_cast<int>(x_hat.size()));
        Vec e1(x_hat.size());
        EstimateTrackingError(x_hat, x_bar_d, e1);
        return e1;
      },
      "x_hat"_a, "x_bar_d"_a, "e1 = x_hat - x_bar_d, the estimate tracking error; (3-3).");
  m.def(
      "select_controller_input",
      [](const std::optional<Vec>& measured_state, const Vec& x_hat) {
        return Vec(SelectControllerInput(measured_state, x_hat));
      },
      "measured_state"_a, "x_hat"_a, "x_p of (4-17): the measurement when there is one (p = a), else x_hat (p = u).");

  py::class_<HolonomicTrackingController>(
      m, "HolonomicTrackingController",
      "Chapter 3 tracking controller (3-10) on the estimate:\n"
      "  v = d/dt x_bar_d - f(x_hat, t) - k1 e1 - v_r   (p = a)\n"
      "  v = d/dt x_bar_d - f(x_hat, t) - k1 e1         (p = u),  e1 = x_hat - x_bar_d (3-3);\n"
      "with the observer (3-5) / predictor (3-7) it gives e1' = -k1 e1 (3-11).")
      .def(py::init([](std::shared_ptr<models::Drift> model, const Mat& k1) {
             return HolonomicTrackingController(std::move(model), k1);
           }),
           "model"_a, "k1"_a, "k1: n x n symmetric positive definite")
      .def(py::init([](std::shared_ptr<models::Drift> model, double k1) {
             return HolonomicTrackingController(std::move(model), k1);
           }),
           "model"_a, "k1"_a, "k1 I_n, k1 > 0")
      .def(
          "compute",
          [](const HolonomicTrackingController& c, double t_s, const Vec& x_hat, const Vec& x_bar_d,
             const Vec& x_bar_d_dot, const std::optional<Vec>& v_r) {
            RequireDim("x_hat", x_hat, c.dim());
            RequireDim("x_bar_d", x_bar_d, c.dim());
            RequireDim("x_bar_d_dot", x_bar_d_dot, c.dim());
            if (v_r) RequireDim("v_r", *v_r, c.dim());
            Vec v(c.dim());
            c.Compute(t_s, x_hat, x_bar_d, x_bar_d_dot, v_r ? &*v_r : nullptr, v);
            return v;
          },
          "t_s"_a, "x_hat"_a, "x_bar_d"_a, "x_bar_d_dot"_a, "v_r"_a = py::none(),
          "v by (3-10). v_r: the observer's term this tick (EstimatorState.v_r) when p = a, None when p = u.")
      .def_property_readonly("dim", &HolonomicTrackingController::dim)
      .def_property_readonly("k1", &HolonomicTrackingController::k1)
      .def_property_readonly("k1_min_eigenvalue", &HolonomicTrackingController::k1_min_eigenvalue,
                             "the rate of (3-18)");

  py::class_<GeneralizedTrackingController>(
      m, "GeneralizedTrackingController",
      "Chapter 4 controller (4-17): v(x_p, t) = x_sigma' - (k + d_bar^2/epsilon I)(x_p - x_sigma) - f(x_p, t),\n"
      "x_p = x while measured (p = a), x_hat otherwise (p = u); |e| decays at lambda_s = k_min (4-7).")
      .def(py::init([](std::shared_ptr<models::Drift> model, const Mat& k, double d_bar, double epsilon) {
             return GeneralizedTrackingController(std::move(model), k, d_bar, epsilon);
           }),
           "model"_a, "k"_a, "d_bar"_a, "epsilon"_a)
      .def(py::init([](std::shared_ptr<models::Drift> model, double k, double d_bar, double epsilon) {
             return GeneralizedTrackingController(std::move(model), k, d_bar, epsilon);
           }),
           "model"_a, "k"_a, "d_bar"_a, "epsilon"_a)
      .def(
          "compute",
          [](const GeneralizedTrackingController& c, double t_s, const Vec& x_p, const Vec& x_sigma,
             const Vec& x_sigma_dot) {
            RequireDim("x_p", x_p, c.dim());
            RequireDim("x_sigma", x_sigma, c.dim());
            RequireDim("x_sigma_dot", x_sigma_dot, c.dim());
            Vec v(c.dim());
            c.Compute(t_s, x_p, x_sigma, x_sigma_dot, v);
            return v;
          },
          "t_s"_a, "x_p"_a, "x_sigma"_a, "x_sigma_dot"_a, "v(x_p, t_s) by (4-17).")
      .def_property_readonly("dim", &GeneralizedTrackingController::dim)
      .def_property_readonly("k", &GeneralizedTrackingController::k)
      .def_property_readonly("effective_gain", &GeneralizedTrackingController::effective_gain, "k + d_bar^2/epsilon I")
      .def_property_readonly("d_bar", &GeneralizedTrackingController::d_bar)
      .def_property_readonly("epsilon", &GeneralizedTrackingController::epsilon)
      .def_property_readonly("lambda_s", &GeneralizedTrackingController::lambda_s, "k_min (4-7)-(4-8)")
      .def("ultimate_bound", &GeneralizedTrackingController::ultimate_bound, "sqrt(epsilon / (4 lambda_s)) (4.5)");
}

}  // namespace dwell::python
