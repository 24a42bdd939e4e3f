#pragma once
// A deterministic parallel loop, private to the runtime (sampling and assessment use it).

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace spheremesh::detail {

// Runs body(i) for i in [0, n) on @p threads threads (0: the hardware count) in fixed
// contiguous chunks. Each index writes only its own output slot, so results do not depend on
// the thread count. Small loops (under 1024 items a thread) stay on the calling thread.
template <class Body>
void parallelFor(size_t n, unsigned threads, Body&& body) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const size_t workers = std::min<size_t>(threads, std::max<size_t>(1, n / 1024));
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  const size_t chunk = (n + workers - 1) / workers;
  for (size_t w = 1; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (size_t i = w * chunk, end = std::min(n, (w + 1) * chunk); i < end; ++i) body(i);
    });
  for (size_t i = 0, end = std::min(n, chunk); i < end; ++i) body(i);
  for (std::thread& t : pool) t.join();
}

}  // namespace spheremesh::detail
