#pragma once
/// `dwell run` (simulate a scenario and write its run directory) and
/// `dwell list` (the built-in scenarios).

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

namespace dwell::cli {

std::function<int()> AddRunCommand(CLI::App& app, std::ostream& out, std::ostream& err);
std::function<int()> AddListCommand(CLI::App& app, std::ostream& out);

}  // namespace dwell::cli
