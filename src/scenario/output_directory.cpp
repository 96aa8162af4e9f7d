#include "dwell/scenario/output_directory.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "dwell/error.hpp"

namespace dwell::scenario {

namespace fs = std::filesystem;

void CheckOutputLocation(const fs::path& directory, const std::string& kind) {
  if (directory.empty()) throw InvalidParameter("-o", fmt::format("-o '': expected the path of a {}", kind));
  for (fs::path p = directory; !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (fs::is_directory(st)) return;
      if (p == directory) {
        throw InvalidParameter("-o", fmt::format("-o {}: is a file, not a directory; expected a {}", directory.string(), kind));
      }
      throw InvalidParameter("-o", fmt::format("-o {}: {} is a file, not a directory; expected a {}", directory.string(),
                                               p.string(), kind));
    }
    if (p == p.parent_path()) return;
  }
}

void PrepareOutputDirectory(const fs::path& directory, const std::string& kind) {
  CheckOutputLocation(directory, kind);
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) {
    throw InvalidParameter("-o", fmt::format("-o {}: cannot create the directory ({}); expected a writable {}",
                                             directory.string(), ec.message(), kind));
  }
  // Permissions alone do not say it (root, read-only mounts, ACLs): try.
  const fs::path probe = directory / fmt::format(".write-check-{}", ::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int error = errno;
    throw InvalidParameter("-o", fmt::format("-o {}: cannot write in the directory ({}); expected a writable {}",
                                             directory.string(), std::strerror(error), kind));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

namespace {

/// The entries a run and its report write in a run directory (sim/run_output.hpp,
/// python/dwell/report): an existing DIR holding only these is an earlier run.
constexpr std::array<std::string_view, 7> kRunEntries = {"summary.json", "timeseries.csv", "cycles.csv",
                                                         "scenario.yaml", "relay_excursions.csv", "report.html",
                                                         "figures"};

/// Of those, the files a sweep never writes: their presence marks a run's directory.
constexpr std::array<std::string_view, 4> kRunOnlyEntries = {"timeseries.csv", "cycles.csv", "scenario.yaml",
                                                             "relay_excursions.csv"};

bool IsRunEntry(const std::string& name) {
  if (name.find(".tmp-") != std::string::npos || name.starts_with(".write-check-")) return true;  // temporaries
  return std::find(kRunEntries.begin(), kRunEntries.end(), name) != kRunEntries.end();
}

/// True when `name` is PREFIX followed by a decimal process id (a sibling a killed run left).
bool IsPrefixAndPid(const std::string& name, const std::string& prefix) {
  if (!name.starts_with(prefix) || name.size() == prefix.size()) return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size()), name.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

void CheckNotARunDirectory(const fs::path& directory, const std::string& kind) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) return;
  for (const std::string_view name : kRunOnlyEntries) {
    if (!fs::exists(directory / name, ec)) continue;
    throw InvalidParameter("-o", fmt::format("-o {}: holds {}, an earlier run's; a {} there would mix its files with "
                                             "the run's: expected a new or empty directory or a sweep's (nothing was "
                                             "changed)",
                                             directory.string(), name, kind));
  }
}

namespace {

bool SyncDirectory(const fs::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  return synced;
}

/// True when `inner` is `outer` or lies inside it (both absolute, normalised).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

StagedRunDirectory::StagedRunDirectory(const fs::path& directory, const std::string& kind)
    : shown_(directory.string()) {
  CheckOutputLocation(directory, kind);
  const auto cannot_create = [&](const std::string& why) {
    return InvalidParameter("-o", fmt::format("-o {}: cannot create the directory ({}); expected a writable {}", shown_,
                                              why, kind));
  };
  std::error_code ec;
  target_ = fs::absolute(directory).lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();  // "runs/x/" is "runs/x"
  if (fs::is_symlink(fs::symlink_status(target_, ec))) {
    target_ = fs::canonical(target_, ec);  // replace what it points to, not the link
    if (ec) throw cannot_create(ec.message());
  }
  if (target_.filename().empty() || target_ == target_.root_path()) {
    throw InvalidParameter("-o", fmt::format("-o {}: expected a directory below another one (a run replaces its "
                                             "whole directory)", shown_));
  }
  const fs::path parent = target_.parent_path();
  const std::string name = target_.filename().string();
  std::error_code cwd_ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(cwd_ec), cwd_ec);
  if (!cwd_ec && IsWithin(cwd, fs::weakly_canonical(target_, cwd_ec))) {
    throw InvalidParameter("-o", fmt::format("-o {}: is or holds the current directory; a run replaces its whole "
                                             "directory: expected another -o", shown_));
  }
  ec.clear();
  fs::create_directories(parent, ec);
  if (ec) throw cannot_create(ec.message());

  // The lock: flock on PARENT/.NAME.lock. The holder removes the file before
  // it unlocks, so a lock taken on a file no longer at that path is retried.
  lock_path_ = parent / fmt::format(".{}.lock", name);
  for (;;) {
    lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (lock_fd_ < 0) {
      const int error = errno;
      throw cannot_create(fmt::format("cannot create {}: {}", lock_path_.string(), std::strerror(error)));
    }
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (error == EWOULDBLOCK) {
        throw std::runtime_error(fmt::format("-o {}: another dwell run is writing this directory (it holds {}); "
                                             "wait for it to end or choose another -o",
                                             shown_, lock_path_.string()));
      }
      throw cannot_create(fmt::format("cannot lock {}: {}", lock_path_.string(), std::strerror(error)));
    }
    struct stat held {}, named {};
    if (::fstat(lock_fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      break;
    }
    ::close(lock_fd_);  // the previous holder removed it meanwhile: lock the new one
    lock_fd_ = -1;
  }

  try {
    // What killed runs into DIR left beside it: their staging directories, and
    // an earlier run moved aside (the fallback swap), put back if DIR is missing.
    const std::string tmp_prefix = fmt::format(".{}.tmp-", name), old_prefix = fmt::format(".{}.old-", name);
    for (const fs::directory_entry& entry : fs::directory_iterator(parent, ec)) {
      const std::string entry_name = entry.path().filename().string();
      if (IsPrefixAndPid(entry_name, tmp_prefix)) {
        fs::remove_all(entry.path(), ec);
      } else if (IsPrefixAndPid(entry_name, old_prefix)) {
        if (!fs::exists(target_)) {
          fs::rename(entry.path(), target_, ec);
        } else {
          fs::remove_all(entry.path(), ec);
        }
      }
    }
    if (fs::is_directory(target_)) {
      for (const fs::directory_entry& entry : fs::directory_iterator(target_)) {
        const std::string entry_name = entry.path().filename().string();
        if (!IsRunEntry(entry_name)) {
          throw InvalidParameter(
              "-o", fmt::format("-o {}: holds {}, which a run does not write; a run replaces its whole directory: "
                                "expected a new or empty directory or an earlier run's (nothing was changed)",
                                shown_, entry_name));
        }
      }
    }
    staging_ = parent / fmt::format("{}{}", tmp_prefix, static_cast<long>(::getpid()));
    if (::mkdir(staging_.c_str(), 0777) != 0) {
      const int error = errno;
      throw cannot_create(fmt::format("cannot create {}: {}", staging_.string(), std::strerror(error)));
    }
  } catch (...) {
    Release();
    throw;
  }
}

void StagedRunDirectory::Commit() {
  const auto fail = [&](const std::string& what) {
    return std::runtime_error(fmt::format("cannot replace {} by the new run: {}; the directory is unchanged", shown_, what));
  };
  if (!SyncDirectory(staging_)) throw fail(fmt::format("fsync of {} failed ({})", staging_.string(), std::strerror(errno)));
  struct stat st {};
  if (::lstat(target_.c_str(), &st) != 0) {
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      throw fail(fmt::format("renaming {} failed ({})", staging_.string(), std::strerror(errno)));
    }
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) {
      throw fail(fmt::format("exchanging it with {} failed ({})", staging_.string(), std::strerror(errno)));
    }
    // No atomic exchange here: the earlier run aside first, then the new one in.
    const fs::path aside = target_.parent_path() / fmt::format(".{}.old-{}", target_.filename().string(),
                                                               static_cast<long>(::getpid()));
    if (::rename(target_.c_str(), aside.c_str()) != 0) {
      throw fail(fmt::format("moving it to {} failed ({})", aside.string(), std::strerror(errno)));
    }
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      const int error = errno;
      ::rename(aside.c_str(), target_.c_str());
      throw fail(fmt::format("renaming {} failed ({})", staging_.string(), std::strerror(error)));
    }
    ::rename(aside.c_str(), staging_.c_str());  // removed below, as after an exchange
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // the earlier run (a failure leaves it for the next run into DIR)
  if (!SyncDirectory(target_.parent_path())) {
    throw std::runtime_error(fmt::format("cannot write {}: fsync of {} failed ({})", shown_,
                                         target_.parent_path().string(), std::strerror(errno)));
  }
}

StagedRunDirectory::~StagedRunDirectory() { Release(); }

void StagedRunDirectory::Release() noexcept {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // while still holding it (see the constructor)
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

}  // namespace dwell::scenario
