#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

#if defined(__SANITIZE_ADDRESS__)
#define KFLOC_COUNT_MALLOC 0
// ASan intercepts malloc itself: count operator new only, and allocate through malloc.
namespace {
void* raw_malloc(std::size_t n) { return std::malloc(n); }
void raw_free(void* p) { std::free(p); }
}  // namespace
#else
#define KFLOC_COUNT_MALLOC 1
// glibc's own entry points, so that our malloc can count and forward.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void __libc_free(void*);

extern "C" void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  ++g_allocations;
  *out = __libc_memalign(alignment, n);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t n) {
  ++g_allocations;
  return __libc_memalign(alignment, n);
}
extern "C" void free(void* p) { __libc_free(p); }
namespace {
void* raw_malloc(std::size_t n) { return __libc_malloc(n); }
void raw_free(void* p) { __libc_free(p); }
}  // namespace
#endif

// GCC's -Wmismatched-new-delete flags the free inside our own operator delete once it is
// inlined next to a call of our operator new; the pair is malloc/free underneath.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = raw_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return raw_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return ::operator new(size, t);
}
void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }
#pragma GCC diagnostic pop

namespace kfloc::testing {
long allocations() { return g_allocations.load(); }
bool counts_malloc() { return KFLOC_COUNT_MALLOC != 0; }
}  // namespace kfloc::testing
