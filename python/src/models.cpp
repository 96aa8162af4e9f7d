/// include/dwell/models/drift.hpp: the drift f(x, t) of x' = f(x, t) + v + d (3-1).
/// ZeroDrift and LinearDrift as in C++; FunctionDrift takes a Python callable
/// f(x, t) -> array (called with the GIL held, so it is for scripts and hand-
/// stepped supervisors, not for the parallel sweep engine).

#include <string>

#include "common.hpp"
#include "dwell/models/drift.hpp"

namespace dwell::python {

using namespace pybind11::literals;

void InitModels(py::module_& m) {
  using namespace dwell::models;
  py::class_<Drift, std::shared_ptr<Drift>>(m, "Drift",
                                            "The drift f(x, t) of a holonomic agent x' = f(x, t) + v + d (3-1).\n"
                                            "Immutable; the agent's model and the true plant are both Drifts.")
      .def_property_readonly("dim", &Drift::dim, "state dimension n")
      .def(
          "evaluate",
          [](const Drift& d, const Vec& x, double t) {
            RequireDim("x", x, d.dim());
            Vec f(d.dim());
            d.Evaluate(x, t, f);
            return f;
          },
          "x"_a, "t"_a = 0.0, "f(x, t) (dim n).")
      .def("lipschitz_constant", &Drift::LipschitzConstant, "A Lipschitz constant c of f in x ((3-19), (4-9)).")
      .def("describe", &Drift::Describe)
      .def("__repr__", [](const Drift& d) { return "<Drift " + d.Describe() + ">"; });

  py::class_<ZeroDrift, Drift, std::shared_ptr<ZeroDrift>>(m, "ZeroDrift",
                                                           "f = 0: single integrator x' = v + d (Remarks 3.1, 4.2).")
      .def(py::init<int>(), "dim"_a);

  py::class_<LinearDrift, Drift, std::shared_ptr<LinearDrift>>(
      m, "LinearDrift", "f = A x (Section 3.6 uses A = 0.5 I3); Lipschitz constant |A|_2.")
      .def(py::init<Mat>(), "A"_a, "A: n x n array")
      .def(py::init([](int dim, double a) { return std::make_shared<LinearDrift>(Mat::Identity(dim, dim) * a); }),
           "dim"_a, "a"_a, "A = a I_dim.")
      .def_property_readonly("A", &LinearDrift::A);

  py::class_<FunctionDrift, Drift, std::shared_ptr<FunctionDrift>>(
      m, "FunctionDrift",
      "A drift given by a Python callable f(x, t) -> array of dim entries, with the Lipschitz constant its\n"
      "author vouches for.")
      .def(py::init([](int dim, py::function f, double lipschitz_constant, std::string description) {
             // The callable may be released from a thread without the GIL (the last owner of the
             // drift can be a C++ object): take the GIL to drop the reference.
             std::shared_ptr<py::function> held(new py::function(std::move(f)), [](py::function* p) {
               py::gil_scoped_acquire gil;
               delete p;
             });
             FunctionDrift::Function call = [held, dim](const Vec& x, double t, Vec& out) {
               py::gil_scoped_acquire gil;
               out = py::cast<Vec>((*held)(x, t));
               if (out.size() != dim) {
                 throw py::value_error("FunctionDrift: f(x, t) returned " + std::to_string(out.size()) +
                                       " entries; expected " + std::to_string(dim));
               }
             };
             return std::make_shared<FunctionDrift>(dim, std::move(call), lipschitz_constant, std::move(description));
           }),
           "dim"_a, "f"_a, "lipschitz_constant"_a, "description"_a = "python function");
}

}  // namespace dwell::python
