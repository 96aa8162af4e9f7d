#include "sweep_command.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "dwell/error.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/scenario/sweep.hpp"

namespace dwell::cli {
namespace {

struct SweepOptionsCli {
  std::string scenario;
  std::string output;
  std::size_t samples = 0;
  std::vector<std::string> grid;
  std::vector<std::string> overrides;
  std::uint64_t seed = 1;
  std::optional<double> duration_s;
  std::size_t jobs = 0;  ///< 0: one per hardware thread
  std::string shard = "1/1";
  std::vector<std::string> merge;
  bool quiet = false;
};

std::string Clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{:02}:{:02}", s / 60, s % 60);
}

/// One line redrawn in place on a terminal: done/total, rate, ETA. Redraws at
/// most ten times a second (and always on the last sample).
class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& err) : err_(err), start_(std::chrono::steady_clock::now()) {}
  void Update(const scenario::SweepProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && p.done < p.total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t run = p.done - p.resumed;
    const double rate = elapsed > 0 && run > 0 ? static_cast<double>(run) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : -1.0;
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = p.total == 0 ? kWidth : kWidth * p.done / p.total;
    err_ << fmt::format("\r[{}{}] {}/{}  {:.1f} samples/s  ETA {}\x1b[K", std::string(filled, '#'),
                        std::string(kWidth - filled, '.'), p.done, p.total, rate, Clock(eta))
         << std::flush;
  }
  void Finish() {
    if (drawn_) err_ << '\n' << std::flush;
  }

 private:
  std::ostream& err_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

/// One line when the base limited some sample's commands: those samples are not
/// clean even without violations (the hypothesis c = v_max of (2-38) is broken).
void PrintLimitedSamples(std::ostream& out, const scenario::SweepReport& r) {
  std::size_t limited = 0, samples = 0;
  for (const auto& p : r.summary) {
    limited += p.limited_samples;
    samples += p.samples;
  }
  if (limited == 0) return;
  out << fmt::format("  {} of {} samples had commands limited by the base (limited_ticks > 0 in results.csv): "
                     "c = v_max of (2-38) does not hold for them, their budgets are not certified\n",
                     limited, samples);
}

/// One line when some sample never began an excursion: its 0 violations are no
/// success, the supervisor never left F (e.g. V_sigma never reached V_T).
void PrintNoExcursionSamples(std::ostream& out, const scenario::SweepReport& r) {
  std::size_t none = 0, samples = 0;
  for (const auto& p : r.summary) {
    none += p.no_excursion_samples;
    samples += p.samples;
  }
  if (none == 0) return;
  out << fmt::format("  {} of {} samples never left F (excursions = 0 in results.csv): their 0 violations test "
                     "nothing\n",
                     none, samples);
}

void PrintReport(std::ostream& out, const scenario::SweepSpec& spec, const scenario::SweepReport& r,
                 const std::string& shard, const std::string& dir) {
  const double rate = r.wall_s > 0 ? static_cast<double>(r.computed) / r.wall_s : 0.0;
  out << fmt::format("{}: {} samples (shard {}): {} run, {} resumed, {:.1f} s, {:.1f} samples/s\n", spec.scenario,
                     r.total, shard, r.computed, r.resumed, r.wall_s, rate);
  std::string keys;
  for (const auto& axis : spec.grid) keys += fmt::format("  {:>12}", axis.key);
  out << fmt::format("  {:>5}{}  {:>7}  {:>8}  {:>9}  {:>10}  {:>9}  {:>9}  {:>9}  {:>12}  {:>9}  {:>9}\n", "point",
                     keys, "samples", "diverged", "violating", "violations", "limited", "no exc.", "max peak/",
                     "conservatism", "mean max", "mean min");
  out << fmt::format("  {:>5}{}  {:>7}  {:>8}  {:>9}  {:>10}  {:>9}  {:>9}  {:>9}  {:>12}  {:>9}  {:>9}\n", "",
                     std::string(keys.size(), ' '), "", "", "samples", "", "samples", "samples", "bound",
                     "(mean peak/b)", "dwell s", "dwell s");
  for (const auto& p : r.summary) {
    std::string values;
    for (const auto& v : p.grid_values) values += fmt::format("  {:>12}", v);
    out << fmt::format("  {:>5}{}  {:>7}  {:>8}  {:>9}  {:>10}  {:>9}  {:>9}  {:>9.4f}  {:>12.4f}  {:>9.3f}  {:>9.3f}\n",
                       p.grid_point, values, p.samples, p.diverged_samples, p.samples_with_violations, p.violations,
                       p.limited_samples, p.no_excursion_samples, p.max_peak_over_bound, p.mean_peak_over_bound,
                       p.mean_max_dwell_s, p.mean_min_dwell_s);
  }
  PrintLimitedSamples(out, r);
  PrintNoExcursionSamples(out, r);
  out << fmt::format("results in {}\n", dir);
}

/// kOk, or kDiverged with one line on `err` when a sample of the sweep diverged
/// (its row says diverged = 1; the statistics leave it out).
int DivergedSamples(std::ostream& err, const scenario::SweepReport& r, const std::string& dir) {
  std::size_t diverged = 0, samples = 0;
  for (const auto& p : r.summary) {
    diverged += p.diverged_samples;
    samples += p.samples;
  }
  if (diverged == 0) return kOk;
  err << fmt::format("dwell: error: {} of {} samples diverged (x, x_hat or v not finite; diverged = 1 in {}/results.csv, "
                     "left out of the statistics)\n",
                     diverged, samples, dir);
  return kDiverged;
}

}  // namespace

std::function<int()> AddSweepCommand(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<SweepOptionsCli>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Monte-Carlo sweep: run a scenario for many seeds (and over a grid of scenario keys) on local\n"
      "threads. Sample i has seed SampleSeed(master seed, i) (an ordered hash of the pair), so the\n"
      "results are the same for any --jobs or --shard. Each finished sample is appended to\n"
      "DIR/results.partial.csv; running the same command again resumes. At the end DIR holds\n"
      "results.csv (sorted by index), timings.csv,\n"
      "summary.json and summary.csv (per grid point: samples, violations, samples whose base limited a\n"
      "command, peak/bound, dwell times).\n"
      "'dwell sweep --merge DIR1 DIR2 ... -o OUT' joins the finished shards of one sweep.");
  sweep->add_option("scenario", o->scenario, "built-in scenario name or path to a YAML file");
  CLI::Option* samples =
      sweep
          ->add_option("-n,--samples", o->samples,
                       fmt::format("samples (seeds) per grid point (at most {} samples in all)", scenario::kMaxSweepSamples))
          ->transform(DecimalInteger());
  sweep->add_option("--grid", o->grid, "grid axis key=v1,v2,... (repeatable; the grid is their product)")
      ->allow_extra_args(false);
  sweep->add_option("--set", o->overrides, "override a scenario key for every sample, e.g. --set duration_s=20 (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--seed", o->seed, "master seed (default 1)")->transform(DecimalInteger());
  sweep->add_option("--duration", o->duration_s, "simulated time per sample in seconds (overrides duration_s)");
  sweep->add_option("-j,--jobs", o->jobs, "worker threads (default: one per hardware thread)")
      ->transform(DecimalInteger());
  sweep->add_option("--shard", o->shard, "run only shard k of N: sample indices i with i % N == k-1 (default 1/1)");
  sweep->add_option("--merge", o->merge, "merge the finished shard directories given into -o")->expected(1, -1);
  sweep->add_option("-o,--output", o->output, "sweep directory (resumed when it holds the same sweep)")->required();
  sweep->add_flag("-q,--quiet", o->quiet, "no progress bar; print only the directory");
  return [o, samples, sweep, &out, &err]() -> int {
    if (!o->merge.empty()) {
      for (const char* flag : {"scenario", "--samples", "--grid", "--set", "--seed", "--duration", "--shard"}) {
        if (sweep->count(flag) > 0) {
          throw InvalidParameter("--merge", fmt::format("--merge takes only shard directories and -o (got {} too); "
                                                        "the sweep's description is read from each shard's sweep.json",
                                                        std::string(flag) == "scenario" ? "a scenario" : flag));
        }
      }
      std::vector<std::filesystem::path> dirs(o->merge.begin(), o->merge.end());
      const scenario::SweepReport report = scenario::MergeSweeps(dirs, o->output);
      if (o->quiet) {
        out << o->output << '\n';
      } else {
        out << fmt::format("merged {} shards: {} samples\n", dirs.size(), report.total);
        PrintLimitedSamples(out, report);
        out << fmt::format("results in {}\n", o->output);
      }
      return DivergedSamples(err, report, o->output);
    }
    if (o->scenario.empty()) throw InvalidParameter("scenario", "sweep: no scenario given (a built-in name or a YAML file)");
    if (samples->count() == 0) throw InvalidParameter("--samples", "sweep: --samples N is required");
    scenario::SweepSpec spec;
    spec.scenario = o->scenario;
    spec.overrides = o->overrides;
    if (o->duration_s) spec.overrides.push_back(fmt::format("duration_s={}", *o->duration_s));
    for (const auto& axis : o->grid) spec.grid.push_back(scenario::ParseGridAxis(axis));
    spec.samples_per_point = o->samples;
    spec.master_seed = o->seed;
    scenario::SweepOptions options;
    options.shard = scenario::ParseShard(o->shard);
    options.jobs = o->jobs != 0 ? o->jobs : std::max(1u, std::thread::hardware_concurrency());
    if (sweep->count("--jobs") > 0 && o->jobs == 0) throw InvalidParameter("--jobs", "--jobs = 0; expected >= 1");
    // The bar goes to the real stderr only, and only when it is a terminal.
    const bool bar = !o->quiet && err.rdbuf() == std::cerr.rdbuf() && ::isatty(STDERR_FILENO) == 1;
    std::shared_ptr<ProgressBar> progress;
    if (bar) {
      progress = std::make_shared<ProgressBar>(err);
      options.on_progress = [progress](const scenario::SweepProgress& p) { progress->Update(p); };
    }
    scenario::SweepReport report;
    {
      // Ctrl-C: no sample starts after it, the running ones stop at their next
      // poll, and the finished ones stay in the journal for the same call to resume.
      const InterruptScope interrupt;
      options.cancel = interrupt.flag();
      try {
        report = scenario::RunSweep(spec, o->output, options);
      } catch (const sim::Cancelled& e) {
        if (progress) progress->Finish();
        err << fmt::format("dwell: interrupted by {}: {}\n", interrupt.SignalName(), e.what());
        return interrupt.ExitCode();
      } catch (...) {
        if (progress) progress->Finish();
        throw;
      }
    }
    if (progress) progress->Finish();
    if (o->quiet) {
      out << o->output << '\n';
    } else {
      PrintReport(out, spec, report, options.shard.ToString(), o->output);
    }
    return DivergedSamples(err, report, o->output);
  };
}

}  // namespace dwell::cli
