#pragma once
/// Deterministic parallel loops over TBB. Work is cut into fixed chunks independent of the
/// thread count, so a body that writes only its own slots gives the same result on 1 or N threads.
#include <cstddef>
#include <functional>

namespace vantage {

/// Limits the threads used by parallel_for for the lifetime of the object (0 = all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  void* impl_;
};

/// Calls body(begin, end) for consecutive chunks of [0, n) of at most `chunk` items, in parallel.
/// The body is called once per chunk, so the std::function cost is per chunk, not per item.
void parallel_for(std::size_t n, std::size_t chunk, const std::function<void(std::size_t, std::size_t)>& body);

/// Number of threads parallel_for may use now.
int max_threads();

}  // namespace vantage
