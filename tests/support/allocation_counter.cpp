// The malloc hook of allocation_counter.hpp: glibc lets an executable
// interpose malloc, calloc and realloc; each counts, then calls glibc's own
// (__libc_malloc and friends), so free and every other function stay glibc's.

#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define VDT_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VDT_COUNT_ALLOCATIONS 0
#endif
#endif
#if !defined(VDT_COUNT_ALLOCATIONS) && defined(__GLIBC__)
#define VDT_COUNT_ALLOCATIONS 1
#endif
#ifndef VDT_COUNT_ALLOCATIONS
#define VDT_COUNT_ALLOCATIONS 0
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if VDT_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);

void* malloc(size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}
#endif

namespace vdt::test {

bool counting_available() {
  return VDT_COUNT_ALLOCATIONS != 0;
}

long allocations_so_far() {
  return g_allocations.load(std::memory_order_relaxed);
}

}  // namespace vdt::test
