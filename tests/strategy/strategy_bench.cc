// nomo-bench-strategy: what the team's decisions cost. One SCRAM role assignment of 10 players to 10
// spots (times to reach as costs), with its p99.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "nomo/core/rng.h"
#include "nomo/strategy/role_assignment.h"

namespace {

void AssignTenByTen(benchmark::State& state) {
  nomo::Rng rng(5);
  std::vector<Eigen::MatrixXd> costs;
  for (int k = 0; k < 256; ++k) {
    Eigen::MatrixXd c(10, 10);
    for (Eigen::Index i = 0; i < c.size(); ++i) c.data()[i] = rng.Uniform(0.0, 60.0);  // seconds to reach
    costs.push_back(c);
  }
  std::vector<double> us;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(nomo::strategy::AssignRoles(costs[i++ % costs.size()]));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
}
BENCHMARK(AssignTenByTen);

}  // namespace

BENCHMARK_MAIN();
