// Global operator new/delete replacements that keep a live-byte count and its
// peak. Sizes come from malloc_usable_size, so no header is added to blocks
// and the sized and unsized deletes agree; this works the same under ASan,
// which intercepts malloc_usable_size.
#include "tests/resources/allocation_meter.h"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

std::atomic<size_t> g_live{0};
std::atomic<size_t> g_peak{0};
std::atomic<size_t> g_count{0};
// Allocations left before the injected failure; negative: none injected.
std::atomic<long> g_countdown{-1};
std::atomic<bool> g_persistent{false};

// True when this allocation must fail.
bool Injected() {
  if (g_countdown.load(std::memory_order_relaxed) < 0) return false;
  const long left = g_countdown.fetch_sub(1, std::memory_order_relaxed);
  if (left == 0) {
    if (g_persistent.load()) g_countdown.store(0);  // and every later one
    return true;
  }
  if (left < 0) g_countdown.store(-1);  // raced past the end: stop
  return false;
}

void Count(void* p) {
  if (!p) return;
  const size_t now = g_live.fetch_add(malloc_usable_size(p), std::memory_order_relaxed) +
                     malloc_usable_size(p);
  size_t peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}

void* Allocate(size_t n, size_t align) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  if (Injected()) return nullptr;
  if (n == 0) n = 1;
  void* p = align <= alignof(std::max_align_t)
                ? std::malloc(n)
                : std::aligned_alloc(align, (n + align - 1) / align * align);
  Count(p);
  return p;
}

void Release(void* p) {
  if (!p) return;
  g_live.fetch_sub(malloc_usable_size(p), std::memory_order_relaxed);
  std::free(p);
}

void* AllocateOrThrow(size_t n, size_t align) {
  void* p = Allocate(n, align);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace csrbf::testing {

size_t LiveHeapBytes() { return g_live.load(); }

size_t ResetHeapPeak() {
  const size_t now = g_live.load();
  g_peak.store(now);
  return now;
}

size_t HeapPeak() { return g_peak.load(); }

size_t AllocationCount() { return g_count.load(); }

void FailAllocations(long n, bool persistent) {
  g_persistent.store(persistent);
  g_countdown.store(n);
}

}  // namespace csrbf::testing

void* operator new(size_t n) { return AllocateOrThrow(n, 0); }
void* operator new[](size_t n) { return AllocateOrThrow(n, 0); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return Allocate(n, 0); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return Allocate(n, 0); }
void* operator new(size_t n, std::align_val_t a) { return AllocateOrThrow(n, size_t(a)); }
void* operator new[](size_t n, std::align_val_t a) { return AllocateOrThrow(n, size_t(a)); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return Allocate(n, size_t(a));
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return Allocate(n, size_t(a));
}
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, size_t) noexcept { Release(p); }
void operator delete[](void* p, size_t) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { Release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { Release(p); }
