// nomo-bench-coach: one plan of the coach from eleven agents' beliefs (each seeing the ball and six
// opponents): the fusion, the team's picture and the ball player's best action.
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "nomo/bus/bus.h"
#include "nomo/coach/coach.h"
#include "nomo/core/rng.h"

namespace {

void CoachPlan(benchmark::State& state) {
  auto coach = std::move(nomo::coach::Coach::Create(NOMO_CONFIG_DIR, "NomoFC")).value();
  nomo::Rng rng(5);
  double t = 10.0;
  const auto send = [&] {
    for (int u = 1; u <= 11; ++u) {
      nomo::bus::AgentBelief b;
      b.mutable_header()->set_sim_time_s(t);
      b.set_team("NomoFC");
      b.set_unum(static_cast<std::uint32_t>(u));
      b.set_play_mode("PlayOn");
      b.set_side("left");
      b.set_localized(true);
      b.set_x_m(rng.Uniform(-14.0, 14.0));
      b.set_y_m(rng.Uniform(-9.0, 9.0));
      b.set_ball_known(true);
      b.mutable_ball_m()->set_x(3.0 + rng.Normal(0.0, 0.1));
      b.mutable_ball_m()->set_y(1.0 + rng.Normal(0.0, 0.1));
      for (double v : {0.02, 0.0, 0.0, 0.02}) b.add_ball_covariance(v);
      for (int k = 0; k < 6; ++k) {
        nomo::bus::SeenPlayer* p = b.add_players();
        p->set_unum(static_cast<std::uint32_t>(k * 2 + 1));
        p->mutable_position_m()->set_x(rng.Uniform(-10.0, 14.0));
        p->mutable_position_m()->set_y(rng.Uniform(-9.0, 9.0));
        p->set_age_s(0.2);
      }
      coach->OnBelief(b);
    }
  };
  std::vector<double> us;
  for (auto _ : state) {
    state.PauseTiming();
    t += 0.1;
    send();
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(coach->Plan(t));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
}
BENCHMARK(CoachPlan)->Iterations(2000);

}  // namespace

BENCHMARK_MAIN();
