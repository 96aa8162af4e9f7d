#pragma once
/// Ctrl-C for the long C++ calls of the bindings (a simulation, a sweep
/// sample, a whole sweep). The call runs on its own std::thread, without the
/// GIL, while the calling thread waits for it in slices of kSignalPoll and,
/// between slices, takes the GIL and runs PyErr_CheckSignals. On a pending
/// signal (SIGINT: KeyboardInterrupt) it sets the cancel flag the C++ loop
/// polls (sim::SimulationConfig::cancel, every sim::kCancelPollTicks ticks),
/// waits for the call to stop at its next tick boundary, drops its result or
/// its sim::Cancelled, and raises the Python exception: nothing is returned
/// and nothing is written. Python runs signal handlers in the main thread
/// only, so elsewhere the flag is set by whoever holds the CancelToken
/// (dwell.sweep's local threads share one).
///
/// Not for short calls: each costs a thread start (tens of microseconds).

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <thread>
#include <type_traits>
#include <utility>

#include "common.hpp"

namespace dwell::python {

/// A cancel flag Python can hold and share between calls (`_dwell.sim.CancelToken`).
struct CancelToken {
  std::atomic<bool> flag{false};
};

/// How long the waiting thread lets the call run between two looks at Python's signals.
inline constexpr std::chrono::milliseconds kSignalPoll{50};

/// Runs `work(cancel)` (C++ only: it must not touch Python objects, though it
/// may take the GIL itself, as a progress callback does) on a std::thread and
/// returns its result, or raises what a signal handler raised after setting
/// `*cancel` and waiting for `work` to end. C++ exceptions of `work` propagate.
template <class Work>
auto RunInterruptibly(std::atomic<bool>* cancel, Work work) -> std::invoke_result_t<Work&, const std::atomic<bool>*> {
  using Result = std::invoke_result_t<Work&, const std::atomic<bool>*>;
  std::packaged_task<Result()> task([&work, cancel] { return work(cancel); });
  std::future<Result> done = task.get_future();
  std::thread runner(std::move(task));
  // Joined without the GIL: the call may take it (a progress callback).
  const auto join = [&runner] {
    py::gil_scoped_release release;
    runner.join();
  };
  for (;;) {
    bool ready = false;
    {
      py::gil_scoped_release release;
      ready = done.wait_for(kSignalPoll) == std::future_status::ready;
    }
    if (ready) break;
    if (PyErr_CheckSignals() != 0) {
      py::error_already_set raised;  // KeyboardInterrupt, or what a handler raised; fetched before waiting
      cancel->store(true);
      join();
      try {
        done.get();
      } catch (...) {  // sim::Cancelled (or it finished first): the signal's exception wins
      }
      throw raised;
    }
  }
  join();
  return done.get();
}

/// RunInterruptibly with `token`'s flag, or a flag of this call's own when `token` is null.
template <class Work>
auto RunInterruptibly(CancelToken* token, Work work) {
  std::atomic<bool> own{false};
  return RunInterruptibly(token != nullptr ? &token->flag : &own, std::move(work));
}

}  // namespace dwell::python
