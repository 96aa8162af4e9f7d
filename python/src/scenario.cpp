/// include/dwell/scenario/scenario.hpp: load (built-in name, YAML file or
/// text), override ("key=value" as `dwell run --set`), run, and write the run
/// directory. Validation errors are the CLI's one-line messages, raised as
/// _dwell.InvalidParameter (a ValueError). Runs release the GIL and stop on
/// Ctrl-C (KeyboardInterrupt) or a cancelled CancelToken (interrupt.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "common.hpp"
#include "interrupt.hpp"
#include "dwell/scenario/output_directory.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/run_output.hpp"

namespace dwell::python {

using namespace pybind11::literals;

namespace {

/// summary.json without its "files" entry: the run's metadata, status, provenance and "metrics".
py::object Summary(const scenario::Scenario& s, const sim::SimulationResult& r) {
  return JsonToPython(sim::RunSummary(r, s.metadata, s.yaml));
}

/// RunScenario on a copy of `s` whose simulation polls the cancel flag (interrupt.hpp).
sim::SimulationResult RunCancellable(const scenario::Scenario& s, CancelToken* cancel) {
  return RunInterruptibly(cancel, [&s](const std::atomic<bool>* flag) {
    scenario::Scenario polled = s;
    polled.simulation.cancel = flag;
    return scenario::RunScenario(polled);
  });
}

}  // namespace

void InitScenario(py::module_& m) {
  using scenario::Scenario;

  py::class_<Scenario>(m, "Scenario",
                       "A validated scenario: true plant and model, region, path, supervisor and simulation\n"
                       "configuration, initial state, metadata. Made by load_scenario / parse_scenario.")
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("source", &Scenario::source, "file path, or the built-in's name + '.yaml'")
      .def_readonly("yaml", &Scenario::yaml, "the scenario after overrides (saved as scenario.yaml)")
      .def_readonly("dim", &Scenario::dim)
      .def_readonly("design", &Scenario::design, "the design: chapter3, chapter4-observer, chapter4-reset or chapter2")
      .def_property_readonly("plant", [](const Scenario& s) { return std::const_pointer_cast<models::Drift>(s.plant); },
                             "the true plant")
      .def_property_readonly("model", [](const Scenario& s) { return std::const_pointer_cast<models::Drift>(s.model); },
                             "what the agent assumes")
      .def_property_readonly("region",
                             [](const Scenario& s) { return std::const_pointer_cast<regions::Region>(s.region); })
      .def_property_readonly("path", [](const Scenario& s) { return std::const_pointer_cast<planning::Path>(s.path); })
      .def_property_readonly("supervisor", [](const Scenario& s) { return s.supervisor; },
                             "SupervisorConfig (a copy) of a holonomic design (chapters 3, 4): build a Supervisor\n"
                             "from it to step by hand; make_supervisor() serves every design")
      .def_property_readonly("simulation", [](const Scenario& s) { return s.simulation; }, "SimulationConfig (a copy)")
      .def_readonly("x0", &Scenario::x0)
      .def_readonly("x_hat0", &Scenario::x_hat0)
      .def_property_readonly("metadata", [](const Scenario& s) { return JsonToPython(s.metadata); },
                             "geometry, bounds and design (summary.json without metrics)")
      .def(
          "make_supervisor", [](const Scenario& s) { return scenario::MakeSupervisor(s); },
          "A fresh Supervisor with this scenario's design (call reset(0, x_hat0) before stepping).")
      .def("run", &RunCancellable, "cancel"_a = py::none(),
           "Builds the supervisor and runs the simulation (RunScenario); the GIL is released. Ctrl-C raises\n"
           "KeyboardInterrupt, `cancel` (a sim.CancelToken) RuntimeError, at the next tick boundary polled.")
      .def("summary", &Summary, "result"_a, "summary.json's content (metadata and metrics) without 'files'.")
      .def(
          "write_run_directory",
          [](const Scenario& s, const std::string& directory, const sim::SimulationResult& r) {
            // As dwell run: staged beside the directory and swapped in whole, under its lock.
            scenario::StagedRunDirectory staged(std::filesystem::path(directory), "run directory");
            sim::WriteRunDirectory(staged.staging(), r, s.metadata, s.yaml);
            staged.Commit();
          },
          "directory"_a, "result"_a,
          "timeseries.csv, cycles.csv, scenario.yaml, summary.json, as `dwell run -o directory`: written beside\n"
          "it and swapped in whole (ValueError for a directory holding other files, RuntimeError while\n"
          "another run writes it).")
      .def("__repr__", [](const Scenario& s) { return "<Scenario " + s.name + " from " + s.source + ">"; })
      .def(py::pickle([](const Scenario& s) { return py::make_tuple(s.yaml, s.source); },
                      [](const py::tuple& t) {
                        return scenario::ParseScenario(t[0].cast<std::string>(), t[1].cast<std::string>());
                      }));

  m.def(
      "builtin_scenarios",
      [] {
        py::dict out;
        for (const auto& b : scenario::BuiltinScenarios()) out[py::str(std::string(b.name))] = std::string(b.text);
        return out;
      },
      "Built-in scenarios {name: YAML text}, sorted by name.");
  m.def("parse_scenario", &scenario::ParseScenario, "text"_a, "source"_a = "<string>",
        "overrides"_a = std::vector<std::string>{},
        "Parses and validates YAML `text` (named `source` in messages) after applying overrides\n"
        "('key=value' each, dotted keys, value parsed as YAML, as `dwell run --set`).");
  m.def("load_scenario", &scenario::LoadScenario, "name_or_path"_a, "overrides"_a = std::vector<std::string>{},
        "A built-in name or a path to a YAML file, with overrides as parse_scenario.");
  m.def("run_scenario", &RunCancellable, "scenario"_a, "cancel"_a = py::none(),
        "Builds the supervisor and runs the simulation; the GIL is released. Ctrl-C raises KeyboardInterrupt,\n"
        "`cancel` (a sim.CancelToken) RuntimeError, at the next tick boundary polled.");
}

}  // namespace dwell::python
