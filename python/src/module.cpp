/// The `_dwell` extension module: one submodule per layer of include/dwell/
/// (theory, models, regions, learning, estimation, control, planning, supervisor, sim,
/// scenario, sweep), each bound in the file of the same name. The Python
/// package `dwell` (python/dwell/) re-exports it with a friendlier surface.
///
/// Errors: dwell::InvalidParameter becomes `_dwell.InvalidParameter`, a
/// subclass of ValueError whose `parameter` attribute is the offending key;
/// any other std::invalid_argument becomes ValueError; both keep the C++
/// message exactly, so Python shows what the CLI prints after "dwell: error: ".
/// Wrong argument types are pybind11's TypeError.

#include <stdexcept>

#include "common.hpp"
#include "dwell/error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_dwell, m) {
  m.doc() =
      "Bindings of the dwell C++ library (Chen 2018, switched systems with intermittent state feedback).\n"
      "Use the `dwell` package for the Python-side API; this module mirrors the C++ layers one submodule each.";
  m.attr("__version__") = DWELL_VERSION;
  m.attr("MAX_STATE_DIM") = dwell::kMaxStateDim;

  // Leaked on purpose (a handle, not a py::object): the exception type must
  // outlive every translator call, including at interpreter shutdown.
  static py::handle invalid_parameter = [&] {
    py::object type = py::reinterpret_steal<py::object>(
        PyErr_NewExceptionWithDoc("_dwell.InvalidParameter",
                                  "A parameter value breaks a documented rule (dwell::InvalidParameter).\n"
                                  "`parameter` is the key (as in YAML and --set), str(e) the whole message.",
                                  PyExc_ValueError, nullptr));
    m.attr("InvalidParameter") = type;
    return type.release();
  }();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dwell::InvalidParameter& e) {
      py::object error = invalid_parameter(py::str(e.what()));
      error.attr("parameter") = py::str(e.parameter());
      PyErr_SetObject(invalid_parameter.ptr(), error.ptr());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  auto theory = m.def_submodule("theory", "Dwell-time conditions (include/dwell/theory/): one function per theorem.");
  auto models = m.def_submodule("models", "Drifts f(x, t) of x' = f(x, t) + v + d (3-1) (include/dwell/models/).");
  auto regions = m.def_submodule("regions", "Feedback regions F (include/dwell/regions/).");
  auto learning = m.def_submodule("learning", "The relay's network and integral concurrent learning (include/dwell/learning/).");
  auto estimation = m.def_submodule("estimation", "Observer, predictor and reset map (include/dwell/estimation/).");
  auto control = m.def_submodule("control", "Tracking controllers (3-10), (4-17) (include/dwell/control/).");
  auto planning = m.def_submodule("planning", "Paths and switching trajectories (include/dwell/planning/).");
  auto supervisor = m.def_submodule("supervisor", "Dwell policy and the per-tick Supervisor (include/dwell/supervisor/).");
  auto sim = m.def_submodule("sim", "Closed-loop simulation results and run output (include/dwell/sim/).");
  auto scenario = m.def_submodule("scenario", "YAML scenarios: load, override, run (include/dwell/scenario/).");
  auto sweep = m.def_submodule("sweep", "Monte-Carlo sweeps (include/dwell/scenario/sweep.hpp).");
  dwell::python::InitTheory(theory);
  dwell::python::InitModels(models);
  dwell::python::InitRegions(regions);
  dwell::python::InitLearning(learning);
  dwell::python::InitEstimation(estimation);
  dwell::python::InitControl(control);
  dwell::python::InitPlanning(planning);
  dwell::python::InitSupervisor(supervisor);
  dwell::python::InitSim(sim);
  dwell::python::InitScenario(scenario);
  dwell::python::InitSweep(sweep);

  // `import _dwell.sweep` and pickling of the submodules' types find them by
  // their dotted names (def_submodule does not register them).
  py::dict modules = py::module_::import("sys").attr("modules");
  for (const py::module_* sub : {&theory, &models, &regions, &learning, &estimation, &control, &planning,
                                 &supervisor, &sim, &scenario, &sweep}) {
    modules[sub->attr("__name__")] = *sub;  // "_dwell.theory", ...
  }
}
