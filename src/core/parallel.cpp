#include "vantage/core/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

namespace vantage {

ThreadLimit::ThreadLimit(int threads) : impl_(nullptr) {
  if (threads > 0)
    impl_ = new tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
}

ThreadLimit::~ThreadLimit() { delete static_cast<tbb::global_control*>(impl_); }

void parallel_for(std::size_t n, std::size_t chunk, const std::function<void(std::size_t, std::size_t)>& body) {
  if (n == 0) return;
  if (chunk == 0) chunk = 1;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  // simple_partitioner with grain 1 over chunk indices: chunk boundaries never depend on threads.
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        // Embree's advice: flush denormals to zero on every thread that traces rays.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
          const std::size_t b = c * chunk;
          const std::size_t e = b + chunk < n ? b + chunk : n;
          body(b, e);
        }
      },
      tbb::simple_partitioner());
}

int max_threads() { return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)); }

}  // namespace vantage
