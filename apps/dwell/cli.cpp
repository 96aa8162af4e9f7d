#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <ostream>
#include <stdexcept>

#include "budget_command.hpp"
#include "dwell/theory/budget.hpp"
#include "report_command.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"

namespace dwell::cli {

int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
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

  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes from the back
  try {
    app.parse(reversed);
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
  } catch (const std::invalid_argument& e) {
    err << "dwell: error: " << e.what() << '\n';
    return kUsage;
  } catch (const std::exception& e) {
    err << "dwell: error: " << e.what() << '\n';
    return kFailure;
  }
  return kUsage;
}

}  // namespace dwell::cli
