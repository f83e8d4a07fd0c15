// Counting allocator for the no-allocation tests (docs/performance.md): replaces the global
// operator new/delete and interposes malloc/calloc/realloc/aligned allocation (glibc __libc_* entry
// points, so MuJoCo's C allocations are seen too) with forwarders that count while a CountingScope
// lives.
//
// It defines the process's allocation functions: include it in exactly ONE .cc of a test binary.
#pragma once

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <vector>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void Count() {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? ENOMEM : 0;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t size) {
  Count();
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  Count();
  if (void* p = __libc_memalign(static_cast<std::size_t>(align), size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace safefall::testing {

// Counts every allocation made while it is alive (on any thread).
class CountingScope {
 public:
  CountingScope() {
    ::g_allocations = 0;
    ::g_counting = true;
  }
  ~CountingScope() { ::g_counting = false; }
  long Count() const { return ::g_allocations.load(); }
};

// The hooks' positive control: allocations counted for one `new` of a vector (object + buffer)
// and one malloc (called through a volatile pointer so that it cannot be elided). At least 3.
inline long CountProbeAllocations() {
  CountingScope scope;
  auto* v = new std::vector<int>(100);
  void* (*volatile alloc)(std::size_t) = &std::malloc;
  void* p = alloc(64);
  const long seen = scope.Count();
  std::free(p);
  delete v;
  return seen;
}

}  // namespace safefall::testing
