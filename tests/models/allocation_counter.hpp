#pragma once
// Counts heap allocations made by this thread between Start() and Stop(), so
// a test can check that a real-time call (Evaluate, ProjectToBoundary, ...)
// never touches the heap. glibc lets an executable interpose malloc; ours
// forwards to glibc's own and counts. Eigen and operator new both end in
// malloc. Disabled (Supported() == false) under AddressSanitizer, which owns
// malloc itself. Include in exactly one translation unit per test binary.

#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || !defined(__GLIBC__)
#define DWELL_TEST_COUNT_ALLOCATIONS 0
#else
#define DWELL_TEST_COUNT_ALLOCATIONS 1
#endif

namespace dwell::testing {
inline thread_local bool g_counting_allocations = false;
inline thread_local std::size_t g_allocations = 0;

struct AllocationCounter {
  static constexpr bool Supported() { return DWELL_TEST_COUNT_ALLOCATIONS == 1; }
  static void Start() {
    g_allocations = 0;
    g_counting_allocations = true;
  }
  static std::size_t Stop() {
    g_counting_allocations = false;
    return g_allocations;
  }
};
}  // namespace dwell::testing

#if DWELL_TEST_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* pointer, std::size_t size) noexcept;

void* malloc(std::size_t size) noexcept {
  if (dwell::testing::g_counting_allocations) ++dwell::testing::g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  if (dwell::testing::g_counting_allocations) ++dwell::testing::g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  if (dwell::testing::g_counting_allocations) ++dwell::testing::g_allocations;
  return __libc_realloc(pointer, size);
}
}
#endif
