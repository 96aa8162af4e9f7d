#pragma once
/// `dwell sweep`: Monte-Carlo sweep of a scenario over seeds and an optional
/// grid of scenario keys on local threads, resumable, shardable; and
/// `dwell sweep --merge` of finished shards (dwell/scenario/sweep.hpp).

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

namespace dwell::cli {

/// Adds the `sweep` subcommand to `app`; the returned function runs it after
/// parsing. Bad --grid/--shard/--jobs values, an unknown scenario or a
/// directory holding another sweep throw std::invalid_argument (exit code 2).
std::function<int()> AddSweepCommand(CLI::App& app, std::ostream& out, std::ostream& err);

}  // namespace dwell::cli
