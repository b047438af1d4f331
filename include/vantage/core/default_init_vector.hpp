#pragma once
/// std::vector whose resize(n) and vector(n) leave new elements default-initialised (for
/// arithmetic types: not written at all), where std::vector value-initialises (zeroes) them.
/// For arrays a producer writes whole anyway: the kernel's per-sample results were filled with
/// their defaults and then written again, 16 bytes per sample of memory traffic for nothing
/// (issue 35). Elements given a value (assign(n, v), resize(n, v), push_back) are as usual.
#include <memory>
#include <utility>
#include <vector>

namespace vantage {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  using value_type = T;
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;  // default-initialisation: no zeroing
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using DefaultInitVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace vantage

namespace vantage {

/// A plain std::vector copy of `v`, for an interface that takes one.
template <class T, class A>
std::vector<T> plain_copy(const std::vector<T, A>& v) {
  return std::vector<T>(v.begin(), v.end());
}

}  // namespace vantage
