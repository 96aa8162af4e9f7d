#include "report_command.hpp"

#include <fmt/format.h>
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

#include "child_process.hpp"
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
