#include "alloc_counter.hpp"

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define HOPSLOPE_COUNT_ALLOCATIONS 0
#else
#define HOPSLOPE_COUNT_ALLOCATIONS 1
#endif

#if HOPSLOPE_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long long>& counter() {
  static std::atomic<long long> c{0};
  return c;
}
void count() { counter().fetch_add(1, std::memory_order_relaxed); }
}  // namespace

// Interpose glibc's allocator for this test executable (ELF symbol interposition).
extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  count();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count();
  *out = __libc_memalign(a, n);
  return *out == nullptr ? 12 : 0;
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace hopslope::testing {

long long allocation_count() {
#if HOPSLOPE_COUNT_ALLOCATIONS
  return counter().load(std::memory_order_relaxed);
#else
  return 0;
#endif
}

bool allocation_counting_enabled() { return HOPSLOPE_COUNT_ALLOCATIONS != 0; }

}  // namespace hopslope::testing
