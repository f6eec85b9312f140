// nomo-bench-tactics: whole 2D games of the tactics lab, the real strategy deciding for all 22 players
// from their noisy views (one core).
#include <benchmark/benchmark.h>

#include "lab/game2d.h"
#include "lab/team_spec.h"

namespace {

using nomo::tactics::LabOptions;

void Game(benchmark::State& state, const char* left, const char* right, double decide_every_s) {
  auto world = nomo::tactics::LoadLabWorld(NOMO_CONFIG_DIR);
  auto l = nomo::tactics::LoadTeam(left, NOMO_CONFIG_DIR, world->field);
  auto r = nomo::tactics::LoadTeam(right, NOMO_CONFIG_DIR, world->field);
  LabOptions o;
  o.decide_every_s = decide_every_s;
  o.log_every_steps = 0;
  std::uint64_t seed = 1;
  int goals = 0;
  for (auto _ : state) {
    auto g = nomo::tactics::PlayGame(*world, *l, *r, seed++, o);
    goals += g ? g->match.score_left + g->match.score_right : 0;
  }
  state.counters["goals_per_game"] = benchmark::Counter(goals, benchmark::Counter::kAvgIterations);
  state.counters["x_real_time"] = benchmark::Counter(2.0 * world->rules.half_time_s * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}

// The full strategy on both sides at the lab's default decision rate (every player every 0.1 s).
void WholeGameFullStrategy(benchmark::State& state) { Game(state, "nomo", "nomo", 0.1); }
// Every player deciding every 20 ms step, as the agents do.
void WholeGameFullStrategyEveryStep(benchmark::State& state) { Game(state, "nomo", "nomo", 0.02); }
void WholeGameAgainstChase(benchmark::State& state) { Game(state, "nomo", "chase", 0.1); }
// Every player deciding every 0.2 s (nomo-tactics --decide-every 0.2).
void WholeGameFullStrategyEvery200ms(benchmark::State& state) { Game(state, "nomo", "nomo", 0.2); }

BENCHMARK(WholeGameFullStrategy)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(WholeGameFullStrategyEveryStep)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(WholeGameAgainstChase)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(WholeGameFullStrategyEvery200ms)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
