#pragma once
// The tools' searches: f(i) for i in [0, n) on `workers` threads, results in order of i. Each call
// must be independent (every trial builds its own simulator world).

#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace nomo::tools {

template <typename T>
std::vector<T> ParallelMap(int n, int workers, const std::function<T(int)>& f) {
  std::vector<T> out(static_cast<std::size_t>(std::max(0, n)));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < std::max(1, workers); ++w) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) out[static_cast<std::size_t>(i)] = f(i);
    });
  }
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace nomo::tools
