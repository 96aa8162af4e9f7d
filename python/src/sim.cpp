/// include/dwell/sim/: the closed-loop configuration, its results (time series
/// table, switching cycles, metrics) and the run-directory writers, as the
/// CLI's `dwell run` produces them. Simulations release the GIL and stop on
/// Ctrl-C (KeyboardInterrupt) or a cancelled CancelToken (interrupt.hpp).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "common.hpp"
#include "fields.hpp"
#include "interrupt.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/plant.hpp"
#include "dwell/sim/run_output.hpp"
#include "dwell/sim/sensor.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/sim/unicycle_plant.hpp"

namespace dwell::python {

using namespace pybind11::literals;

namespace {

/// Row-major values as a (rows, columns) float64 array (a copy).
py::array_t<double> TableArray(const sim::Table& t) {
  const auto rows = static_cast<py::ssize_t>(t.rows());
  const auto cols = static_cast<py::ssize_t>(t.columns.size());
  py::array_t<double> out({rows, cols});
  if (rows * cols > 0) std::copy(t.values.begin(), t.values.begin() + rows * cols, out.mutable_data());
  return out;
}

}  // namespace

void InitSim(py::module_& m) {
  using namespace dwell::sim;

  py::enum_<DisturbanceKind> kind(m, "DisturbanceKind", "Distribution of the bounded disturbance d(t) of (3-1).");
  kind.value("none", DisturbanceKind::kNone)
      .value("uniform", DisturbanceKind::kUniform)
      .value("truncated_normal", DisturbanceKind::kTruncatedNormal)
      .value("norm_bounded", DisturbanceKind::kNormBounded);
  DefEnumText(kind, {{"none", DisturbanceKind::kNone},
                     {"uniform", DisturbanceKind::kUniform},
                     {"truncated_normal", DisturbanceKind::kTruncatedNormal},
                     {"norm_bounded", DisturbanceKind::kNormBounded}});

  py::class_<DisturbanceConfig> disturbance(m, "DisturbanceConfig", "Piecewise-constant seeded disturbance.");
  disturbance.def_readwrite("kind", &DisturbanceConfig::kind)
      .def_readwrite("low", &DisturbanceConfig::low)
      .def_readwrite("high", &DisturbanceConfig::high)
      .def_readwrite("mean", &DisturbanceConfig::mean)
      .def_readwrite("sigma", &DisturbanceConfig::sigma)
      .def_readwrite("bound", &DisturbanceConfig::bound)
      .def_readwrite("period_s", &DisturbanceConfig::period_s)
      .def_readwrite("scale", &DisturbanceConfig::scale)
      .def("validate", &DisturbanceConfig::Validate, "dim"_a);
  DefKeywordInit(disturbance, {"kind", "low", "high", "mean", "sigma", "bound", "period_s", "scale"});
  DefFieldRepr(disturbance, {"kind", "low", "high", "mean", "sigma", "bound", "period_s", "scale"});

  py::class_<SensorConfig> sensor(m, "SensorConfig", "Measures the true state only inside F (Section 3.2).");
  DefFields(sensor);
  sensor.def("validate", &SensorConfig::Validate);

  py::class_<OdometryConfig> odometry(m, "OdometryConfig", "Measured velocity fed to the predictor (Sections 3.7, 4.6).");
  DefFields(odometry);

  py::enum_<PlantMethod> method(m, "PlantMethod", "Plant integrator: adaptive Dormand-Prince 5(4) or fixed-step RK4.");
  method.value("dormand_prince", PlantMethod::kDormandPrince).value("runge_kutta4", PlantMethod::kRungeKutta4);

  py::class_<PlantSettings> plant_settings(m, "PlantSettings",
                                           "Plant integrator, its tolerances or substeps, and crossing samples.");
  DefFields(plant_settings);

  py::enum_<SlipModel> slip_model(m, "SlipModel", "Wheel slip ratios: constant, or drawn once per run from U[0, given].");
  slip_model.value("constant", SlipModel::kConstant).value("uniform", SlipModel::kUniform);
  DefEnumText(slip_model, {{"constant", SlipModel::kConstant}, {"uniform", SlipModel::kUniform}});

  py::class_<UnicycleBaseConfig> base_config(
      m, "UnicycleBaseConfig", "A differential-drive base: geometry, wheel slip, velocity lag, limits, encoders.");
  DefFields(base_config);
  base_config.def("validate", &UnicycleBaseConfig::Validate, "Raises InvalidParameter naming the key, value and rule.")
      .def("kinematic", &UnicycleBaseConfig::Kinematic, "No slip, lag or limit: the plant is (2-1) exactly.")
      .def("lagged", &UnicycleBaseConfig::Lagged, "A time constant is set: the plant state has dim 5.");
  m.def("kobuki_base_config", &KobukiBaseConfig, "Kobuki geometry and speed limits (0.7 m/s, pi rad/s).");

  py::class_<SaturationCounts>(m, "SaturationCounts", "Ticks with a limit active: any, linear, angular, wheel.")
      .def_readonly("ticks", &SaturationCounts::ticks)
      .def_readonly("linear", &SaturationCounts::linear)
      .def_readonly("angular", &SaturationCounts::angular)
      .def_readonly("wheel", &SaturationCounts::wheel);

  py::class_<UnicyclePlant>(m, "UnicyclePlant",
                            "The true plant of a differential-drive base (2-1) with optional slip, lag, saturation "
                            "and encoder odometry (include/dwell/sim/unicycle_plant.hpp).")
      .def(py::init([](const UnicycleBaseConfig& config, std::shared_ptr<regions::Region> region,
                       const PlantSettings& settings, std::uint64_t seed, AgentIndex agent) {
             return MakeUnicyclePlant(config, std::move(region), settings, seed, agent);
           }),
           "config"_a, "region"_a, "settings"_a = PlantSettings{}, "seed"_a = 1, "agent"_a = 0,
           "`region` (dim 3) is over the pose (x, y, theta).")
      .def_property_readonly("state_dim", &UnicyclePlant::state_dim, "3, or 5 with a lag (pose, then v_w, w_w)")
      .def(
          "initial_state",
          [](const UnicyclePlant& p, const Vec& pose, std::optional<Vec> velocity) {
            return velocity ? p.InitialState(pose, *velocity) : p.InitialState(pose);
          },
          "pose"_a, "velocity"_a = py::none(), "The state in `pose`, at rest unless the wheels' velocity is given.")
      .def_static(
          "pose",
          [](const Vec& state) {
            Vec pose;
            UnicyclePlant::Pose(state, pose);
            return pose;
          },
          "state"_a, "The pose (first three components) of a state.")
      .def(
          "advance",
          [](UnicyclePlant& p, const Vec& state, double t0, double t1, const Vec& command, const Vec& d) {
            Vec x = state;
            CrossingList crossings;
            p.Advance(x, t0, t1, command, d, crossings);
            py::list found;
            for (std::size_t i = 0; i < crossings.size; ++i) {
              found.append(py::make_tuple(crossings.items[i].time_s, crossings.items[i].entering));
            }
            return py::make_tuple(x, found);
          },
          "state"_a, "t0"_a, "t1"_a, "command"_a, "d"_a,
          "(state at t1, [(time_s, entering), ...]) with the command (dim 2) and pose disturbance d (dim 3) held.")
      .def(
          "saturate",
          [](const UnicyclePlant& p, const Vec& command) {
            Vec limited;
            p.Saturate(command, limited);
            return limited;
          },
          "command"_a, "The command after the limits (not counted).")
      .def(
          "odometry",
          [](const UnicyclePlant& p) -> std::optional<Vec> {
            Vec velocity;
            if (!p.Odometry(velocity)) return std::nullopt;
            return velocity;
          },
          "The encoders' body velocity (v1, v2) over the last advance, or None.")
      .def(
          "ground_velocity",
          [](const UnicyclePlant& p, const Vec& wheel_velocity) {
            Vec ground;
            p.GroundVelocity(wheel_velocity, ground);
            return ground;
          },
          "wheel_velocity"_a, "M(s) times the body velocity the wheels turn at.")
      .def_property_readonly("slip_right", &UnicyclePlant::slip_right)
      .def_property_readonly("slip_left", &UnicyclePlant::slip_left)
      .def_property_readonly("saturation", &UnicyclePlant::saturation)
      .def_property_readonly("config", &UnicyclePlant::config);

  py::class_<SimulationConfig> config_cls(m, "SimulationConfig", "Duration, control period, disturbance, sensor, seed.");
  config_cls.def_readwrite("duration_s", &SimulationConfig::duration_s)
      .def_readwrite("control_period_s", &SimulationConfig::control_period_s)
      .def_readwrite("disturbance", &SimulationConfig::disturbance)
      .def_readwrite("sensor", &SimulationConfig::sensor)
      .def_readwrite("odometry", &SimulationConfig::odometry)
      .def_readwrite("plant", &SimulationConfig::plant)
      .def_readwrite("record_every", &SimulationConfig::record_every)
      .def_readwrite("seed", &SimulationConfig::seed)
      .def("validate", &SimulationConfig::Validate);
  DefKeywordInit(config_cls, {"duration_s", "control_period_s", "disturbance", "sensor", "odometry", "plant",
                          "record_every", "seed"});
  DefFieldRepr(config_cls, {"duration_s", "control_period_s", "record_every", "seed"});

  py::class_<Table>(m, "Table", "Named columns with row-major values (timeseries.csv).")
      .def_readonly("columns", &Table::columns)
      .def_property_readonly("values", &TableArray, "(rows, columns) float64 array (a copy)")
      .def_property_readonly("rows", &Table::rows)
      .def("to_csv", &TableToCsv, "CSV with 12 significant digits, as timeseries.csv.");

  py::class_<Cycle> cycle(m, "Cycle", "One excursion: planned and actual dwell times, value at exit, violations.");
  cycle.def_readonly("index", &Cycle::index)
      .def_readonly("inside_start_s", &Cycle::inside_start_s)
      .def_readonly("planned_min_dwell_s", &Cycle::planned_min_dwell_s)
      .def_readonly("excursion_start_s", &Cycle::excursion_start_s)
      .def_readonly("planned_max_dwell_s", &Cycle::planned_max_dwell_s)
      .def_readonly("exit_s", &Cycle::exit_s)
      .def_readonly("entry_s", &Cycle::entry_s)
      .def_readonly("actual_inside_s", &Cycle::actual_inside_s)
      .def_readonly("actual_outside_s", &Cycle::actual_outside_s)
      .def_readonly("value_at_start", &Cycle::value_at_start,
                    "the true bounded value where the budget starts, checked against the threshold")
      .def_readonly("value_at_exit", &Cycle::value_at_exit, "the true bounded value at t_u")
      .def_readonly("peak_outside", &Cycle::peak_outside)
      .def_readonly("time_on_path_s", &Cycle::time_on_path_s)
      .def_readonly("late", &Cycle::late)
      .def_readonly("threshold_violated", &Cycle::threshold_violated)
      .def_readonly("bound_violated", &Cycle::bound_violated)
      .def_readonly("min_dwell_shortfall", &Cycle::min_dwell_shortfall, "left F before the planned minimum dwell");
  DefFieldRepr(cycle, {"index", "excursion_start_s", "planned_max_dwell_s", "exit_s", "entry_s", "late"});

  py::class_<Metrics>(m, "Metrics", "The metrics the dissertation reports (summary.json's \"metrics\").")
      .def_readonly("cycles", &Metrics::cycles)
      .def_readonly("mean_max_dwell_s", &Metrics::mean_max_dwell_s)
      .def_readonly("excursions", &Metrics::excursions)
      .def_readonly("mean_min_dwell_s", &Metrics::mean_min_dwell_s)
      .def_readonly("mean_min_dwell_after_entry_s", &Metrics::mean_min_dwell_after_entry_s)
      .def_readonly("time_outside_inside_ratio", &Metrics::time_outside_inside_ratio)
      .def_readonly("path_share_of_max_dwell", &Metrics::path_share_of_max_dwell)
      .def_readonly("peak_e", &Metrics::peak_e)
      .def_readonly("rms_e", &Metrics::rms_e)
      .def_readonly("peak_bounded_value", &Metrics::peak_bounded_value)
      .def_readonly("upper_bound", &Metrics::upper_bound)
      .def_readonly("threshold", &Metrics::threshold)
      .def_readonly("ticks", &Metrics::ticks)
      .def_readonly("simulated_s", &Metrics::simulated_s)
      .def_readonly("rejected_measurements", &Metrics::rejected_measurements, "measurements the supervisor refused")
      .def_readonly("rejected_odometry", &Metrics::rejected_odometry, "odometry the supervisor refused")
      .def_readonly("invalid_ticks", &Metrics::invalid_ticks, "ticks whose inputs the estimator refused")
      .def("violations", &Metrics::violations)
      .def(
          "to_dict", [](const Metrics& metrics) { return JsonToPython(MetricsToJson(metrics)); },
          "Every metric, as summary.json's \"metrics\" object.");

  py::class_<Divergence>(m, "Divergence",
                         "Where a run stopped because x, x_hat or v was no longer finite (diverged False otherwise).")
      .def_readonly("diverged", &Divergence::diverged)
      .def_readonly("tick", &Divergence::tick, "the last tick of the run")
      .def_readonly("time_s", &Divergence::time_s, "t of that tick")
      .def_property_readonly("signal", [](const Divergence& d) { return std::string(d.signal); },
                             "'x', 'x_hat' or 'v'; '' if not diverged")
      .def("message", &Divergence::Message, "'diverged at t = ... s (tick ...): x_hat is not finite', or ''")
      .def("__bool__", [](const Divergence& d) { return d.diverged; });

  py::class_<SimulationResult>(m, "SimulationResult", "Time series, cycles and metrics of one run.")
      .def_readonly("series", &SimulationResult::series)
      .def_readonly("cycles", &SimulationResult::cycles)
      .def_readonly("metrics", &SimulationResult::metrics)
      .def_readonly("divergence", &SimulationResult::divergence)
      .def("timeseries_csv", [](const SimulationResult& r) { return TableToCsv(r.series); },
           "timeseries.csv, byte for byte")
      .def("cycles_csv", [](const SimulationResult& r) { return CyclesToCsv(r.cycles); }, "cycles.csv, byte for byte");

  m.def("table_to_csv", &TableToCsv, "table"_a);
  m.def("cycles_to_csv", &CyclesToCsv, "cycles"_a);
  m.def(
      "metrics_to_json", [](const Metrics& metrics) { return JsonToPython(MetricsToJson(metrics)); }, "metrics"_a);
  py::class_<CancelToken>(m, "CancelToken",
                          "A flag that stops the runs given it (simulate, run_scenario, run_sample, run_sweep) at\n"
                          "their next tick boundary polled; Ctrl-C in the calling thread sets it too. One token\n"
                          "shared by several runs (threads) cancels them all.")
      .def(py::init<>())
      .def("cancel", [](CancelToken& t) { t.flag.store(true); }, "Stops every run holding this token.")
      .def_property_readonly("cancelled", [](const CancelToken& t) { return t.flag.load(); });
  m.attr("CANCEL_POLL_TICKS") = kCancelPollTicks;

  m.def(
      "simulate",
      [](const SimulationConfig& config, const models::Drift& plant, const regions::Region& region,
         supervisor::Supervisor& sup, const Vec& x0, const Vec& x_hat0, CancelToken* cancel) {
        return RunInterruptibly(cancel, [&](const std::atomic<bool>* flag) {
          SimulationConfig polled = config;
          polled.cancel = flag;
          return Simulate(polled, plant, region, sup, x0, x_hat0);
        });
      },
      "config"_a, "plant"_a, "region"_a, "supervisor"_a, "x0"_a, "x_hat0"_a, "cancel"_a = py::none(),
      "Runs the sampled-data closed loop from x(0) = x0 with the supervisor reset to x_hat(0) = x_hat0.\n"
      "GIL released; Ctrl-C raises KeyboardInterrupt, `cancel` (a CancelToken) RuntimeError, within\n"
      "CANCEL_POLL_TICKS ticks.");
}

}  // namespace dwell::python
