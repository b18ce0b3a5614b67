#pragma once
// Counts heap allocations in the test binary that includes this header (exactly one file per
// binary may include it). It replaces malloc and friends, so that both operator new and Eigen's
// own allocations (which call malloc directly) are seen. Under AddressSanitizer, which owns
// malloc, only operator new is counted.

#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <vector>

namespace wbik_test {

inline std::atomic<long> allocation_count{0};

inline std::atomic<long>& allocationCount() {
  return allocation_count;
}

/// True when every malloc is counted (false under AddressSanitizer).
constexpr bool countsMalloc() {
#if defined(__SANITIZE_ADDRESS__)
  return false;
#else
  return true;
#endif
}

/// Allocations made while an instance lives.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount().load()) {}
  long count() const { return allocationCount().load() - start_; }

 private:
  long start_;
};

inline std::vector<double>* volatile control_vector = nullptr;
inline double* volatile control_data = nullptr;

/// The positive control of a zero: allocations the counter must see in this binary, one through
/// operator new and (where malloc is counted) one of Eigen's own. Returns how many it missed, so
/// a test asserts `EXPECT_EQ(wbik_test::missedControlAllocations(), 0)` before any zero.
inline int missedControlAllocations() {
  int missed = 0;
  {
    AllocationScope scope;
    control_vector = new std::vector<double>(64, 1.0);
    delete control_vector;
    if (scope.count() < 1) ++missed;
  }
  if (countsMalloc()) {
    AllocationScope scope;
    Eigen::VectorXd v = Eigen::VectorXd::Ones(64);  // Eigen calls malloc itself
    control_data = v.data();
    if (scope.count() < 1) ++missed;
  }
  return missed;
}

}  // namespace wbik_test

#if defined(__SANITIZE_ADDRESS__)

// GCC 12 takes the replaced operator delete, inlined into std::allocator, for a free() of memory
// from a mismatched operator new; the pairs below do match.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  wbik_test::allocation_count.fetch_add(1);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
// Every form of new and delete is replaced, so that no pair mixes the sanitizer's allocator with
// malloc (std::stable_sort, used by the library's name suggestions, takes the nothrow form).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  wbik_test::allocation_count.fetch_add(1);
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  wbik_test::allocation_count.fetch_add(1);
  const std::size_t a = static_cast<std::size_t>(align);
  return std::aligned_alloc(a, (size + a - 1) / a * a);
}
void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = operator new(size, align, std::nothrow)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t& t) noexcept {
  return operator new(size, align, t);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

#else

// glibc's own entry points, which the replacements forward to.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) noexcept {
  wbik_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  wbik_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  wbik_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  wbik_test::allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  return memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  *out = memalign(alignment, size);
  return *out ? 0 : ENOMEM;
}
void free(void* p) noexcept {
  __libc_free(p);
}
}

#endif
