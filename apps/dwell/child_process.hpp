#pragma once
/// A child process whose standard output and error are collected (both pipes
/// drained, so neither can fill and block): how `dwell report` runs Python and
/// `dwell export --bag` runs dwell_bag_export.

#include <string>
#include <vector>

namespace dwell::cli {

struct ChildResult {
  int spawn_error = 0;  ///< errno of posix_spawn, 0 when the child ran
  int status = 0;       ///< waitpid status
  std::string out, err;
};

/// Runs argv (argv[0] a path, not searched on PATH) with environment `env`
/// ("NAME=value") and waits for it; EINTR is retried, so a signal that the
/// caller handles (InterruptScope) does not stop the wait.
ChildResult RunChild(const std::vector<std::string>& argv, const std::vector<std::string>& env);

}  // namespace dwell::cli
