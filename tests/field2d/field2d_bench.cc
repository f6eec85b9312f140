// nomo-bench-field2d: what the 2D field costs. One 20 ms step of 22 robots and the ball, and a 2 s
// rollout of a pass (the ball's 100 steps among the 22).
#include <benchmark/benchmark.h>

#include "nomo/core/rng.h"
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/field2d/match.h"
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

// A whole 600 s 11 v 11 2D game with a trivial policy: everyone walks at the ball and kicks it at the
// opponent goal.
nomo::field2d::Policy Chase(nomo::Side side) {
  return [side](const nomo::field2d::State2d& s, const nomo::GameState&, std::vector<nomo::field2d::Command2d>& out) {
    const Eigen::Vector2d goal(side == nomo::Side::kLeft ? 15.0 : -15.0, 0.0);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const auto& r = s.robots[i];
      if (r.side != side) continue;
      const Eigen::Vector2d d = s.ball.position_m - r.pose.translation();
      out[i].turn_rad_s = 3.0 * nomo::AngleDifference(std::atan2(d.y(), d.x()), r.pose.heading());
      out[i].forward_m_s = 1.0;
      if (d.norm() < 0.3) out[i].kick_velocity_m_s = (goal - s.ball.position_m).normalized() * 5.0;
    }
  };
}

void WholeMatch11v11(benchmark::State& state) {
  Setup setup;
  const nomo::Rules rules = *nomo::LoadRules(std::string(NOMO_CONFIG_DIR) + "/rules.toml");
  nomo::field2d::State2d kick_off;
  for (int k = 0; k < 11; ++k) {
    kick_off.robots.push_back({nomo::Side::kLeft, k + 1, k % 5, nomo::Pose2(-1.0 - 1.2 * k, -5.0 + k, 0.0)});
    kick_off.robots.push_back({nomo::Side::kRight, k + 1, k % 5, nomo::Pose2(1.0 + 1.2 * k, 5.0 - k, 3.141592653589793)});
  }
  int goals = 0;
  for (auto _ : state) {
    nomo::field2d::Match2d m(setup.field, setup.model, rules, kick_off);
    auto r = m.Play(Chase(nomo::Side::kLeft), Chase(nomo::Side::kRight));
    goals = r ? r->score_left + r->score_right : -1;
    benchmark::DoNotOptimize(goals);
  }
  state.counters["goals"] = goals;
}
BENCHMARK(WholeMatch11v11)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
