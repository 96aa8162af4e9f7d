#pragma once
/// `dwell budget`: dwell-time budget for one condition of the theory layer,
/// from flags, a YAML file, or a built-in example; table or --json.

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>
#include <span>
#include <string>

#include "dwell/embedded_file.hpp"
#include "dwell/theory/budget.hpp"

namespace dwell::cli {

/// Built-in budget examples (examples/budget/*.yaml, compiled in).
std::span<const EmbeddedFile> BudgetExamples();

/// The budget a YAML text asks for, read as `dwell budget --config` reads a file
/// ('condition: NAME' and its parameters). Bad input throws std::invalid_argument:
/// one line naming `source`, the line and the key.
theory::Budget BudgetFromYaml(const std::string& text, const std::string& source);

/// Adds the `budget` subcommand to `app`. The returned action runs it after
/// parsing (when the subcommand was selected) and returns the exit code.
std::function<int()> AddBudgetCommand(CLI::App& app, std::ostream& out, std::ostream& err);

}  // namespace dwell::cli
