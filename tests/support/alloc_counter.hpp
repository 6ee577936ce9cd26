#pragma once
// Counts heap allocations for the allocation tests: the global operator new and, through the
// linker's --wrap (CMakeLists.txt: the test program is linked with --wrap=malloc, calloc and
// realloc), every malloc, calloc and realloc of the code linked statically into the test
// program, the library's included (Eigen allocates its temporaries with std::malloc, which
// replacing operator new alone does not see). Include in exactly one translation unit of a test
// program linked that way. Counting is armed by an AllocationCounter's lifetime; constructed with
// kThisThread it counts only the constructing thread's allocations (a code path that hands work
// to a thread of its own, whose allocations are not on the path).

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <thread>

namespace mocca::test {
inline std::atomic<bool> gCountAllocations{false};
inline std::atomic<long> gAllocations{0};
inline std::atomic<bool> gThisThreadOnly{false};
inline std::atomic<std::thread::id> gCountingThread{};

enum CountScope { kAllThreads, kThisThread };

/// Counts the allocations made during its lifetime (count()).
struct AllocationCounter {
  explicit AllocationCounter(CountScope scope = kAllThreads) {
    gAllocations = 0;
    gCountingThread = std::this_thread::get_id();
    gThisThreadOnly = scope == kThisThread;
    gCountAllocations = true;
  }
  ~AllocationCounter() { gCountAllocations = false; }
  long count() const { return gAllocations.load(); }
};

inline void countAllocation() {
  if (!gCountAllocations.load(std::memory_order_relaxed)) return;
  if (gThisThreadOnly.load() && std::this_thread::get_id() != gCountingThread.load()) return;
  gAllocations.fetch_add(1);
}
}  // namespace mocca::test

// The replacements below are definitions in a header by design (one translation unit includes it)
// and carry the names the linker's --wrap and the C++ standard reserve for them.
// NOLINTBEGIN(bugprone-reserved-identifier, misc-definitions-in-headers)
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  mocca::test::countAllocation();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  mocca::test::countAllocation();
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  mocca::test::countAllocation();
  return __real_realloc(p, size);
}
}

void* operator new(std::size_t size) {
  mocca::test::countAllocation();
  if (void* p = __real_malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  mocca::test::countAllocation();
  return __real_malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
// The replacements pair malloc with free; GCC, seeing both inlined around a new-expression,
// would take free for a mismatched deallocation (-Wmismatched-new-delete): they stay calls.
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// NOLINTEND(bugprone-reserved-identifier, misc-definitions-in-headers)
