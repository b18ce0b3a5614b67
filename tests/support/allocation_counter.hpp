#pragma once
// Counts heap allocations in the test binary that includes this header (exactly one file per
// binary may include it: it replaces the global operator new/delete).

// GCC 12 takes the replaced operator delete, inlined into std::allocator, for a free() of memory
// from a mismatched operator new; the pairs below do match.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <atomic>
#include <cstdlib>
#include <new>

namespace wbik_test {

inline std::atomic<long>& allocationCount() {
  static std::atomic<long> count{0};
  return count;
}

/// Allocations made while an instance lives.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount().load()) {}
  long count() const { return allocationCount().load() - start_; }

 private:
  long start_;
};

}  // namespace wbik_test

void* operator new(std::size_t size) {
  wbik_test::allocationCount().fetch_add(1);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t align) {
  wbik_test::allocationCount().fetch_add(1);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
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
