#include "report_command.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cli.hpp"

extern char** environ;

namespace dwell::cli {
namespace {

#ifndef DWELL_PYTHON_DIR
#define DWELL_PYTHON_DIR ""
#endif
#ifndef DWELL_INSTALLED_PYTHON_DIR
#define DWELL_INSTALLED_PYTHON_DIR ""
#endif

constexpr const char* kDefaultPython = "/usr/bin/python3";
// Exit codes of `python3 -m dwell.report` (python/dwell/report/__init__.py).
constexpr int kPyBadRun = 2;
constexpr int kPyUnavailable = 3;

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::string(value) : fallback;
}

struct ChildResult {
  int spawn_error = 0;  ///< errno of posix_spawn, 0 when the child ran
  int status = 0;       ///< waitpid status
  std::string out, err;
};

/// Runs argv with env, collecting stdout and stderr (both drained, so neither pipe can fill and block).
ChildResult RunChild(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  ChildResult result;
  std::array<int, 2> out_pipe{-1, -1}, err_pipe{-1, -1};
  if (::pipe(out_pipe.data()) != 0 || ::pipe(err_pipe.data()) != 0) {
    result.spawn_error = errno;
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) {
      if (fd >= 0) ::close(fd);
    }
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<char*> args, envp;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (spawned != 0) {
    result.spawn_error = spawned;
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    return result;
  }
  std::array<pollfd, 2> fds{pollfd{out_pipe[0], POLLIN, 0}, pollfd{err_pipe[0], POLLIN, 0}};
  std::array<std::string*, 2> sinks{&result.out, &result.err};
  int open_fds = 2;
  std::array<char, 4096> buffer{};
  while (open_fds > 0) {
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buffer.data(), buffer.size());
      if (n > 0) {
        sinks[i]->append(buffer.data(), static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (const auto& f : fds) {
    if (f.fd >= 0) ::close(f.fd);
  }
  while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  return result;
}

bool HoldsReportPackage(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_regular_file(dir / "dwell" / "report" / "__main__.py", ec);
}

/// Where the Python package dwell is: DWELL_PYTHONPATH; else, for an installed
/// dwell, <its bindir>/DWELL_INSTALLED_PYTHON_DIR (cmake --install puts it
/// there); else the source tree this binary was built from.
std::string PackageDir() {
  if (const char* set = std::getenv("DWELL_PYTHONPATH"); set != nullptr && *set != '\0') return set;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && *DWELL_INSTALLED_PYTHON_DIR != '\0') {
    const std::filesystem::path installed = (exe.parent_path() / DWELL_INSTALLED_PYTHON_DIR).lexically_normal();
    if (HoldsReportPackage(installed)) return installed.string();
  }
  return DWELL_PYTHON_DIR;
}

std::string FirstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

/// The environment of the child: ours, with the package on PYTHONPATH and the CLI's name for messages.
std::vector<std::string> ChildEnvironment(const std::string& package_dir) {
  std::vector<std::string> env;
  std::string pythonpath = package_dir;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    if (entry.rfind("PYTHONPATH=", 0) == 0) {
      const std::string existing = entry.substr(std::strlen("PYTHONPATH="));
      if (!existing.empty()) pythonpath += ":" + existing;
    } else if (entry.rfind("DWELL_REPORT_PROG=", 0) != 0 && entry.rfind("MPLBACKEND=", 0) != 0) {
      env.push_back(entry);
    }
  }
  env.push_back("PYTHONPATH=" + pythonpath);
  env.push_back("DWELL_REPORT_PROG=dwell");
  env.push_back("MPLBACKEND=Agg");
  return env;
}

}  // namespace

int MakeReport(const std::string& dir, std::ostream& out, std::ostream& err, bool quiet_if_unavailable) {
  const std::string python = EnvOr("DWELL_PYTHON", kDefaultPython);
  const std::string package_dir = PackageDir();
  const auto unavailable = [&](const std::string& why) {
    if (!quiet_if_unavailable) {
      err << "dwell: report skipped: " << why << "; the run's data files are written\n";
    }
    return kReportUnavailable;
  };
  if (::access(python.c_str(), X_OK) != 0) {
    return unavailable(fmt::format("{} not found (apt-get install python3 python3-numpy python3-matplotlib)", python));
  }
  if (!HoldsReportPackage(package_dir)) {
    return unavailable(fmt::format("the Python package dwell.report is not in '{}' (set DWELL_PYTHONPATH to the "
                                   "directory that holds dwell/)", package_dir));
  }
  const ChildResult child = RunChild({python, "-m", "dwell.report", "--", dir}, ChildEnvironment(package_dir));
  if (child.spawn_error != 0) {
    return unavailable(fmt::format("cannot run {}: {}", python, std::strerror(child.spawn_error)));
  }
  if (WIFSIGNALED(child.status)) {
    err << child.err;
    err << fmt::format("dwell: error: the report for {} was killed by signal {}\n", dir, WTERMSIG(child.status));
    return kFailure;
  }
  const int code = WIFEXITED(child.status) ? WEXITSTATUS(child.status) : 1;
  if (code == kPyUnavailable) {
    if (!quiet_if_unavailable) {
      std::string line = FirstLine(child.err);
      if (line.rfind("dwell: ", 0) == 0) line = line.substr(7);  // "dwell: report skipped: ..."
      err << "dwell: " << (line.empty() ? "report skipped: matplotlib is not available" : line) << '\n';
    }
    return kReportUnavailable;
  }
  out << child.out;
  err << child.err;  // the one-line error (kPyBadRun) or warnings / a traceback
  if (code == 0) return kOk;
  if (code == kPyBadRun) return kUsage;
  if (child.err.empty() || child.err.rfind("dwell: error:", 0) != 0) {
    err << fmt::format("dwell: error: making the report for {} failed ({} exited with {})\n", dir, python, code);
  }
  return kFailure;
}

std::function<int()> AddReportCommand(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto dir = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand(
      "report",
      "(Re)make the figures (figures/*.png, *.svg) and report.html of a run directory written by\n"
      "'dwell run', with Python 3 and matplotlib (python3 -m dwell.report DIR).");
  report->add_option("directory", *dir, "run directory (holds summary.json, timeseries.csv, cycles.csv, scenario.yaml)")
      ->required();
  return [dir, &out, &err]() -> int { return MakeReport(*dir, out, err, false); };
}

}  // namespace dwell::cli
