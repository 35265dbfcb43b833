// Counting replacements of the global allocator, shared by the no-heap tests:
// malloc/calloc/realloc and every operator new bump g_allocs while
// g_counting is true (the default), then forward to glibc. A test proves "no
// heap" by comparing g_allocs before and after the code under test (or by
// zeroing it and arming g_counting around it).
//
// These are definitions of the global allocation functions: include this
// header in exactly ONE .cpp of a test binary.
#pragma once

#include <atomic>
#include <cstddef>
#include <new>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

inline std::atomic<long> g_allocs{0};
inline std::atomic<bool> g_counting{true};

namespace counting_allocator_detail {
inline void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace counting_allocator_detail

extern "C" void* malloc(std::size_t n) {
  counting_allocator_detail::note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  counting_allocator_detail::note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  counting_allocator_detail::note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }
void* operator new(std::size_t n) {
  counting_allocator_detail::note();
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
