#pragma once
// Heap-allocation counting for the "no allocation in the solver phases" tests. Include this header
// in exactly ONE translation unit of a test binary. Counting is on only while an AllocationCounter
// is alive and not stopped. Two ways of seeing every allocation, one per build:
//  - plain builds replace the global operator new family and interpose malloc, calloc and realloc
//    (Eigen allocates through std::malloc, not operator new), forwarding to glibc's own entry
//    points;
//  - under AddressSanitizer, which owns malloc and refuses a program that replaces it through
//    glibc's __libc_malloc, the counter is a malloc hook of the sanitizer's allocator
//    (__sanitizer_install_malloc_and_free_hooks): it runs for every allocation that allocator
//    makes, malloc, calloc, realloc and operator new alike, so the same allocations are counted.

#include <cstddef>
#include <cstdlib>
#include <new>

namespace ft::test::detail {
inline bool g_count_allocations = false;
inline long g_allocations = 0;
}  // namespace ft::test::detail

#if defined(__SANITIZE_ADDRESS__)
#define FT_TEST_COUNT_THROUGH_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FT_TEST_COUNT_THROUGH_SANITIZER 1
#endif
#endif

#ifdef FT_TEST_COUNT_THROUGH_SANITIZER

// The sanitizer runtime's interface (compiler-rt's sanitizer/allocator_interface.h, which GCC
// does not install; libasan exports the function all the same).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* ptr, std::size_t size),
    void (*free_hook)(const volatile void* ptr));

namespace ft::test::detail {
inline void countSanitizerAllocation(const volatile void*, std::size_t) {
  if (g_count_allocations) ++g_allocations;
}
inline void ignoreSanitizerFree(const volatile void*) {}
/// Installed before main(); nonzero when the sanitizer took the hooks.
inline const int g_sanitizer_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(countSanitizerAllocation, ignoreSanitizerFree);
}  // namespace ft::test::detail

#else

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) noexcept {
  if (ft::test::detail::g_count_allocations) ++ft::test::detail::g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  if (ft::test::detail::g_count_allocations) ++ft::test::detail::g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  if (ft::test::detail::g_count_allocations) ++ft::test::detail::g_allocations;
  return __libc_realloc(ptr, size);
}
}

namespace ft::test::detail {
inline void* countedNew(std::size_t size) {
  if (g_count_allocations) ++g_allocations;
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
inline void* countedAlignedNew(std::size_t size, std::align_val_t alignment) {
  if (g_count_allocations) ++g_allocations;
  void* p = __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace ft::test::detail

void* operator new(std::size_t size) { return ft::test::detail::countedNew(size); }
void* operator new[](std::size_t size) { return ft::test::detail::countedNew(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (ft::test::detail::g_count_allocations) ++ft::test::detail::g_allocations;
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  if (ft::test::detail::g_count_allocations) ++ft::test::detail::g_allocations;
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return ft::test::detail::countedAlignedNew(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return ft::test::detail::countedAlignedNew(size, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#endif  // FT_TEST_COUNT_THROUGH_SANITIZER

namespace ft::test {

/// Counts heap allocations (operator new and malloc) from construction until stop().
class AllocationCounter {
 public:
  AllocationCounter() {
#ifdef FT_TEST_COUNT_THROUGH_SANITIZER
    // A counter that counts nothing would pass every test: refuse to run without the hooks.
    if (detail::g_sanitizer_hooks_installed == 0) std::abort();
#endif
    detail::g_allocations = 0;
    detail::g_count_allocations = true;
  }
  ~AllocationCounter() { detail::g_count_allocations = false; }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long stop() {
    detail::g_count_allocations = false;
    return detail::g_allocations;
  }
};

}  // namespace ft::test
