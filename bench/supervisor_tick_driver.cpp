// A tiny driver for bench/callgrind_tick.sh: steps a scenario's supervisor N
// times over a recorded closed loop, so that instructions per
// Supervisor::Step can be read off callgrind as a difference of two runs
// (everything before the loop is the same in both and cancels).
//
//   supervisor_tick_driver [N] [mode] [scenario] [key=value ...]
//     N         ticks to step (default 30001 = one ch3-sim recording)
//     mode      replay    a measurement iff x_k ∈ F, as the simulator's sensor (default)
//               measured  a measurement at every tick
//               unmeasured no measurement after the first spell of the recording
//               run       N whole RunScenario() calls instead (profile of the simulator)
//     scenario  built-in name (default ch3-sim)
//     key=value scenario overrides, as `dwell run --set` (e.g. timing.crossing_samples=1)
//
// The recording is the true state of every tick of one RunScenario() (made
// before the loop, in both runs). At its end the supervisor is Reset() and
// the recording starts again.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dwell/scenario/scenario.hpp"
#include "dwell/supervisor/supervisor.hpp"

int main(int argc, char** argv) {
  using namespace dwell;
  const long n_ticks = argc > 1 ? std::atol(argv[1]) : 30001;
  const std::string mode = argc > 2 ? argv[2] : "replay";
  const std::string name = argc > 3 ? argv[3] : "ch3-sim";
  if (n_ticks < 0 || (mode != "replay" && mode != "measured" && mode != "unmeasured" && mode != "run")) {
    std::fprintf(stderr,
                 "usage: supervisor_tick_driver [N >= 0] [replay|measured|unmeasured|run] [scenario] [key=value ...]\n");
    return 2;
  }
  std::vector<std::string> overrides;
  for (int i = 4; i < argc; ++i) overrides.emplace_back(argv[i]);
  const scenario::Scenario s = scenario::LoadScenario(name, overrides);
  if (mode == "run") {
    double checksum = 0.0;
    for (long i = 0; i < n_ticks; ++i) checksum += scenario::RunScenario(s).metrics.mean_max_dwell_s;
    std::printf("%s: %ld runs, checksum %.17g\n", name.c_str(), n_ticks, checksum);
    return 0;
  }

  // The recording.
  const sim::SimulationResult run = scenario::RunScenario(s);
  const sim::Table& table = run.series;
  const std::size_t columns = table.columns.size();
  std::size_t x0 = 0;
  while (x0 < columns && table.columns[x0] != "x_0") ++x0;
  std::vector<supervisor::Measurement> states;
  std::vector<bool> inside;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    supervisor::Measurement m;
    m.time_s = table.values[row * columns];
    m.state.resize(s.dim);
    for (int i = 0; i < s.dim; ++i) m.state[i] = table.values[row * columns + x0 + static_cast<std::size_t>(i)];
    inside.push_back(s.region->Contains(m.state));
    states.push_back(m);
  }
  // "unmeasured": measurements until the recording first leaves F, none after.
  std::size_t first_exit = 0;
  while (first_exit < inside.size() && inside[first_exit]) ++first_exit;

  supervisor::Supervisor sup = scenario::MakeSupervisor(s);  // the scenario's own design
  sup.Reset(0.0, s.x_hat0);
  Vec command = Vec::Zero(sup.input_dim());
  double checksum = 0.0;
  long measured = 0;
  std::size_t k = 0;
  for (long i = 0; i < n_ticks; ++i) {
    if (k == states.size()) {
      k = 0;
      sup.Reset(0.0, s.x_hat0);
    }
    const bool measure = mode == "measured" || (mode == "replay" && inside[k]) || (mode == "unmeasured" && k < first_exit);
    const supervisor::Status& status = sup.Step(states[k].time_s, measure ? &states[k] : nullptr, nullptr, command);
    checksum += command[0] + status.budget_left_s;
    measured += measure ? 1 : 0;
    ++k;
  }
  std::printf("%s %s: %ld ticks (%ld measured), checksum %.17g\n", name.c_str(), mode.c_str(), n_ticks, measured,
              checksum);
  return 0;
}
