// nomo-bench-field2d: what the 2D field costs. One 20 ms step of 22 robots and the ball, and a 2 s
// rollout of a pass (the ball's 100 steps among the 22).
#include <benchmark/benchmark.h>

#include "nomo/core/rng.h"
#include "nomo/field2d/rollout.h"
#include "nomo/field2d/world.h"

namespace {

nomo::field2d::State2d Match(nomo::Rng& rng) {
  nomo::field2d::State2d s;
  s.ball.position_m = Eigen::Vector2d(0.0, 0.0);
  s.ball.velocity_m_s = Eigen::Vector2d(4.0, 1.0);
  for (int k = 0; k < 22; ++k) {
    s.robots.push_back({k < 11 ? nomo::Side::kLeft : nomo::Side::kRight, k % 11 + 1, k % 5,
                        nomo::Pose2(rng.Uniform(-12, 12), rng.Uniform(-8, 8), rng.Uniform(-3, 3))});
  }
  return s;
}

struct Setup {
  nomo::FieldGeometry field = *nomo::LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
  nomo::field2d::Field2dModel model = *nomo::field2d::LoadField2dModel(std::string(NOMO_CONFIG_DIR) + "/field2d.toml");
};

void Step22(benchmark::State& state) {
  Setup setup;
  nomo::field2d::World2d world(setup.field, setup.model);
  nomo::Rng rng(1);
  world.Reset(Match(rng));
  std::vector<nomo::field2d::Command2d> commands(22);
  for (auto& c : commands) {
    c.forward_m_s = 0.4;
    c.turn_rad_s = 0.2;
  }
  int n = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.Step(0.02, commands));
    if (++n % 500 == 0) world.Reset(Match(rng));  // keep the robots on the field
  }
}
BENCHMARK(Step22);

void PassRollout2s(benchmark::State& state) {
  Setup setup;
  nomo::field2d::World2d world(setup.field, setup.model);
  nomo::Rng rng(2);
  const nomo::field2d::State2d start = Match(rng);
  const std::vector<nomo::field2d::Command2d> idle(22);
  for (auto _ : state) {
    world.Reset(start);
    for (int k = 0; k < 100; ++k) benchmark::DoNotOptimize(world.Step(0.02, idle));
  }
}
BENCHMARK(PassRollout2s);

// A pass candidate: the ball's 2 s from a kick, and who of the 22 reaches it first.
void PassCandidate2s(benchmark::State& state) {
  Setup setup;
  nomo::Rng rng(3);
  const nomo::field2d::State2d s = Match(rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(nomo::field2d::Rollout(setup.field, setup.model, s, Eigen::Vector2d(5.0, 1.0), 2.0));
  }
}
BENCHMARK(PassCandidate2s);

}  // namespace

BENCHMARK_MAIN();
