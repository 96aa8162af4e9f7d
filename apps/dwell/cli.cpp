#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "budget_command.hpp"
#include "dwell/scenario/yaml_reader.hpp"
#include "dwell/theory/budget.hpp"
#include "export_command.hpp"
#include "report_command.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"

namespace dwell::cli {

const CLI::Validator& DecimalInteger() {
  // A transform (it runs on the text before conversion): it drops leading
  // zeros so that CLI11 does not read "010" as octal.
  static const CLI::Validator validator(
      [](std::string& text) {
        if (!scenario::ParseDecimalUint64(text)) {
          return fmt::format("got '{}'; expected a decimal integer in 0..18446744073709551615", text);
        }
        text.erase(0, std::min(text.find_first_not_of('0'), text.size() - 1));
        return std::string();
      },
      "");
  return validator;
}

namespace {

// Written by the signal handler: a lock-free atomic and a sig_atomic_t are what it may touch.
std::atomic<bool> g_interrupted{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void OnInterrupt(int signal) {
  g_signal = signal;
  g_interrupted.store(true, std::memory_order_relaxed);
}

struct sigaction g_previous_int {}, g_previous_term {};

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // one-shot: the next signal takes the default action (stop at once)
  for (auto [signal, previous] : {std::pair{SIGINT, &g_previous_int}, std::pair{SIGTERM, &g_previous_term}}) {
    ::sigaction(signal, nullptr, previous);
    // A signal ignored when dwell started stays ignored (a shell's background job ignores SIGINT).
    if (previous->sa_handler != SIG_IGN) ::sigaction(signal, &action, nullptr);
  }
}

InterruptScope::~InterruptScope() {
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
}

const std::atomic<bool>* InterruptScope::flag() const { return &g_interrupted; }

int InterruptScope::ExitCode() const { return 128 + (g_signal != 0 ? static_cast<int>(g_signal) : SIGINT); }

std::string InterruptScope::SignalName() const { return g_signal == SIGTERM ? "SIGTERM" : "SIGINT"; }

namespace {

std::string Joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : " ") + item;
  return s;
}

int RunCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "dwell: control and simulation of agents that leave the region where they get state feedback.\n"
      "Implements Chen (2018), 'A Switched Systems Framework for Nonlinear Dynamic Systems with\n"
      "Intermittent State Feedback': dwell-time budgets (how long an agent must stay where it has\n"
      "feedback, how long it may stay without) and closed-loop simulations of the supervisor that\n"
      "plans excursions within them.",
      "dwell"};
  app.set_version_flag("--version", std::string("dwell ") + DWELL_VERSION);
  app.require_subcommand(1, 1);
  std::string conditions;
  for (const auto& c : theory::BudgetConditions()) conditions += (conditions.empty() ? "" : ", ") + c.name;
  app.footer("Budget conditions (dwell budget <condition> --help): " + conditions +
             "\nRun 'dwell <command> --help' for the options of a command.");
  const auto run_budget = AddBudgetCommand(app, out, err);
  const auto run_run = AddRunCommand(app, out, err);
  const auto run_list = AddListCommand(app, out);
  const auto run_report = AddReportCommand(app, out, err);
  const auto run_sweep = AddSweepCommand(app, out, err);
  const auto run_export = AddExportCommand(app, out, err);

  // A first word that is no option and no command is named as such (CLI11
  // says "A subcommand is required").
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  if (!args.empty() && !args.front().starts_with("-") &&
      std::find(names.begin(), names.end(), args.front()) == names.end()) {
    err << fmt::format("dwell: error: unknown command '{}'; expected one of: {} (see dwell --help)\n", args.front(),
                       fmt::join(names, ", "));
    return kUsage;
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ExtrasError&) {
    // CLI11 2.1 lists them back to front (it joins the reversed list); name them as given.
    const std::vector<std::string> extra = app.remaining(true);
    err << fmt::format("dwell: error: unexpected argument{} {} (see dwell --help)\n", extra.size() > 1 ? "s" : "",
                       Joined(extra));
    return kUsage;
  } catch (const CLI::CallForHelp&) {
    out << app.help();  // CLI11 shows the selected subcommand's help
    return kOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kOk;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << '\n';
    return kOk;
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    err << "dwell: error: " << message << " (see dwell --help)\n";
    return kUsage;
  }
  try {
    if (app.got_subcommand("budget")) return run_budget();
    if (app.got_subcommand("run")) return run_run();
    if (app.got_subcommand("list")) return run_list();
    if (app.got_subcommand("report")) return run_report();
    if (app.got_subcommand("sweep")) return run_sweep();
    if (app.got_subcommand("export")) return run_export();
  } catch (const std::invalid_argument& e) {
    err << "dwell: error: " << e.what() << '\n';
    return kUsage;
  } catch (const std::exception& e) {
    err << "dwell: error: " << e.what() << '\n';
    return kFailure;
  }
  return kUsage;
}

}  // namespace

int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const int code = RunCommand(args, out, err);
  errno = 0;
  out.flush();
  if (!out) {
    const int error = errno;
    err << "dwell: error: cannot write to standard output" << (error != 0 ? std::string(": ") + std::strerror(error) : "")
        << '\n';
    return code == kOk ? kFailure : code;
  }
  return code;
}

}  // namespace dwell::cli
