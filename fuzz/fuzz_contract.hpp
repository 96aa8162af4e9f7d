#pragma once
/// What every fuzz target checks of the code it feeds: bad input is one line.
/// An input is either taken or refused with a std::invalid_argument whose
/// message is one non-empty line (what `dwell` prints after "dwell: error: ",
/// with exit code 2). Any other exception (a library's own, std::bad_alloc,
/// std::logic_error), a crash, a sanitizer report, a hang (-timeout) or
/// unbounded memory (-rss_limit_mb) is a finding: the input is saved as an
/// artifact and the run fails.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dwell::fuzz {

[[noreturn]] inline void Finding(std::string_view what, std::string_view message) {
  std::fprintf(stderr, "fuzz finding: %.*s: %.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(message.size()), message.data());
  std::abort();
}

/// Runs `read` on one input and holds its outcome to the contract above.
template <class Read>
void ExpectTakenOrOneLineRefusal(Read&& read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    const std::string_view message = e.what();
    if (message.empty()) Finding("refusal without a message", "");
    if (message.find('\n') != std::string_view::npos) Finding("refusal of more than one line", message);
  } catch (const std::exception& e) {
    Finding("not std::invalid_argument", e.what());
  } catch (...) {
    Finding("not a std::exception", "");
  }
}

}  // namespace dwell::fuzz
