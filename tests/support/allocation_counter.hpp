#pragma once
// Counts every heap allocation the process makes while a counter is armed
// (shared by every test that checks a real-time call never touches the heap).
// Include in exactly ONE translation unit of a test executable: it defines the
// replaceable global operator new/delete and, on glibc, interposes malloc,
// calloc, realloc and the aligned allocators too, because Eigen allocates
// dynamic storage with std::malloc, not operator new — counting operator new
// alone would miss exactly the allocations a fixed-capacity Vec must avoid.
//
// Under AddressSanitizer (which owns malloc), or off glibc (where malloc
// cannot be interposed this way), nothing is replaced and
// kAllocationCountingAvailable is false; the tests then skip.

#include <atomic>
#include <cstddef>
#include <new>

namespace dwell::testing {

inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

/// Counts allocations between construction and count().
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations.store(0);
    g_counting.store(true);
  }
  ~AllocationCounter() { g_counting.store(false); }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const { return g_allocations.load(); }
};

/// The same counter without a scope: StartCounting(), the calls, StopCounting().
inline void StartCounting() {
  g_allocations.store(0);
  g_counting.store(true);
}
inline long StopCounting() {
  g_counting.store(false);
  return g_allocations.load();
}

inline void NoteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace dwell::testing

#if defined(__SANITIZE_ADDRESS__) || !defined(__GLIBC__)
inline constexpr bool kAllocationCountingAvailable = false;
#else
inline constexpr bool kAllocationCountingAvailable = true;

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);

// glibc supports replacing malloc in the executable (glibc manual, "Replacing
// malloc"): malloc, free, calloc and realloc must all be replaced together.
void* malloc(std::size_t size) noexcept {
  dwell::testing::NoteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  dwell::testing::NoteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  dwell::testing::NoteAllocation();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) noexcept { __libc_free(pointer); }
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  dwell::testing::NoteAllocation();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  dwell::testing::NoteAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  dwell::testing::NoteAllocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"

// Global operator new/delete, counted and forwarded to the (uncounted) libc heap
// so an allocation is counted once whichever path it takes.
namespace dwell::testing::detail {
inline void* Allocate(std::size_t size) {
  NoteAllocation();
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
inline void* AllocateAligned(std::size_t size, std::align_val_t alignment) {
  NoteAllocation();
  void* p = __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
inline void Release(void* p) noexcept { __libc_free(p); }
}  // namespace dwell::testing::detail

void* operator new(std::size_t size) { return dwell::testing::detail::Allocate(size); }
void* operator new[](std::size_t size) { return dwell::testing::detail::Allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return dwell::testing::detail::Allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return dwell::testing::detail::Allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return dwell::testing::detail::AllocateAligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return dwell::testing::detail::AllocateAligned(size, alignment);
}
void operator delete(void* p) noexcept { dwell::testing::detail::Release(p); }
void operator delete[](void* p) noexcept { dwell::testing::detail::Release(p); }
void operator delete(void* p, std::size_t) noexcept { dwell::testing::detail::Release(p); }
void operator delete[](void* p, std::size_t) noexcept { dwell::testing::detail::Release(p); }
void operator delete(void* p, std::align_val_t) noexcept { dwell::testing::detail::Release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { dwell::testing::detail::Release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { dwell::testing::detail::Release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { dwell::testing::detail::Release(p); }
#endif  // glibc without AddressSanitizer
