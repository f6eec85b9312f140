// nomo-bench-strategy: what the team's decisions cost. One SCRAM role assignment of 10 players to 10
// spots (times to reach as costs), with its p99; and one full decision of the player at the ball
// (situation, formation, the assignment, every candidate with its field2d rollout), with its p99, on
// states where the opponents are far enough from the ball for every kick to be a candidate (the
// most expensive case: a rollout per shot, pass and clearance).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "nomo/core/rng.h"
#include "nomo/field2d/world_state.h"
#include "nomo/strategy/path_planner.h"
#include "nomo/strategy/role_assignment.h"
#include "nomo/strategy/team_play.h"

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

void FullDecisionOfTheBallPlayer(benchmark::State& state) {
  using namespace nomo;
  const std::string dir = NOMO_CONFIG_DIR;
  const FieldGeometry field = *LoadFieldGeometry(dir + "/field.toml");
  const strategy::TeamConfig team = *strategy::LoadTeamConfig(dir + "/team.toml");
  const strategy::FormationSet formations = *strategy::LoadFormationSet(dir + "/formations", field);
  const strategy::SetPlays plays = *strategy::LoadSetPlays(dir + "/setplays.toml");
  const field2d::Field2dModel model = *field2d::LoadField2dModel(dir + "/field2d.toml");
  LocomotionLimits limits;
  limits.max_forward_m_s = 0.6;
  limits.max_turn_rad_s = 1.5;
  const strategy::DecisionContext d{field, team, limits, strategy::StrategyKind::kPlay};
  Rng rng(11);
  GameState game;
  game.play_mode = PlayMode::kPlayOn;
  std::vector<WorldState> worlds;
  while (worlds.size() < 256) {
    field2d::State2d s;
    s.ball.position_m = Eigen::Vector2d(rng.Uniform(-10.0, 10.0), rng.Uniform(-7.0, 7.0));
    // Number 9 at the ball, the other team-mates around it (several within a kick), the opponents
    // 8 m or more away.
    s.robots.push_back({Side::kLeft, 9, 0, Pose2(s.ball.position_m - Eigen::Vector2d(0.3, 0.0), 0.0)});
    for (int u = 1; u <= 11; ++u) {
      if (u == 9) continue;
      const double r = u <= 5 ? rng.Uniform(1.2, 3.5) : rng.Uniform(3.0, 9.0), a = rng.Uniform(-3.14, 3.14);
      s.robots.push_back({Side::kLeft, u, team.players[static_cast<std::size_t>(u)].robot_type,
                          Pose2(s.ball.position_m + r * Eigen::Vector2d(std::cos(a), std::sin(a)), 0.0)});
    }
    for (int u = 1; u <= 11; ++u) {
      const double r = rng.Uniform(8.0, 14.0), a = rng.Uniform(-3.14, 3.14);
      s.robots.push_back({Side::kRight, u, 0, Pose2(s.ball.position_m + r * Eigen::Vector2d(std::cos(a), std::sin(a)), 3.14)});
    }
    worlds.push_back(field2d::ToWorldState(s, 0, game));
  }
  const strategy::TeamContext c{d, formations, plays, model, 0};
  std::vector<double> us;
  std::size_t i = 0;
  for (auto _ : state) {
    strategy::TeamMemory memory;
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(strategy::TeamDecide(worlds[i++ % worlds.size()], c, memory));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
}
BENCHMARK(FullDecisionOfTheBallPlayer);

// Path planning with 11 opponents standing on the field, between random starts and goals that are free
// and joined by a free path, for each planner: the time of one plan (the straight-line check
// included), the share solved and the path's length over the straight line's.
std::vector<nomo::strategy::PlanRequest> PlanningSituations() {
  using namespace nomo::strategy;
  nomo::Rng rng(3);
  std::vector<PlanRequest> out;
  while (out.size() < 512) {
    PlanRequest r;
    r.start_m = Eigen::Vector2d(rng.Uniform(-14.0, 14.0), rng.Uniform(-9.5, 9.5));
    r.goal_m = Eigen::Vector2d(rng.Uniform(-14.0, 14.0), rng.Uniform(-9.5, 9.5));
    for (int k = 0; k < 11; ++k) {
      PathObstacle o;
      // Opponents between the two, where they are in the way.
      o.position_m = r.start_m + rng.Uniform(0.1, 0.9) * (r.goal_m - r.start_m) + Eigen::Vector2d(rng.Normal(0.0, 1.0), rng.Normal(0.0, 1.0));
      r.obstacles.push_back(o);
    }
    r.seed = out.size() + 1;
    if (PointIsFree(r, r.start_m) && PointIsFree(r, r.goal_m)) out.push_back(r);
  }
  return out;
}

void Plan(benchmark::State& state, nomo::strategy::PlannerKind kind, int iterations, int attempts) {
  using namespace nomo::strategy;
  const std::vector<PlanRequest> situations = PlanningSituations();
  PlannerCache cache;
  std::vector<double> us;
  std::size_t i = 0;
  int solved = 0, detours = 0;
  double ratio = 0.0;
  for (auto _ : state) {
    PlanRequest r = situations[i++ % situations.size()];
    r.planner = kind;
    r.max_iterations = iterations;
    r.attempts = attempts;
    const auto t0 = std::chrono::steady_clock::now();
    const PlannedPath p = PlanPath(r, &cache);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (p.status == PlanStatus::kPlanned) {
      ++detours;
      ratio += p.length_m / (r.goal_m - r.start_m).norm();
    }
    solved += p.status == PlanStatus::kPlanned || p.status == PlanStatus::kStraight;
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(us.size());
  state.counters["detour_length"] = detours > 0 ? ratio / detours : 0.0;
}
BENCHMARK_CAPTURE(Plan, rrt_connect_1, nomo::strategy::PlannerKind::kRRTConnect, 4000, 1);
BENCHMARK_CAPTURE(Plan, rrt_connect_best_of_2, nomo::strategy::PlannerKind::kRRTConnect, 4000, 2);
BENCHMARK_CAPTURE(Plan, rrt_connect_best_of_3, nomo::strategy::PlannerKind::kRRTConnect, 4000, 3);
BENCHMARK_CAPTURE(Plan, rrt_star_500, nomo::strategy::PlannerKind::kRRTStar, 500, 1);
BENCHMARK_CAPTURE(Plan, rrt_star_2000, nomo::strategy::PlannerKind::kRRTStar, 2000, 1);
BENCHMARK_CAPTURE(Plan, lazy_prm_star_kept, nomo::strategy::PlannerKind::kLazyPRMStar, 500, 1);

// The planner as the skills run it: a PathKeeper walked along its path at 0.5 m/s (1 cm a cycle) for
// 2 s in each situation, the skills' settings (best of three seeds, one a cycle; a review every 10
// cycles). The time of every cycle's update, the straight-line checks and reuses included, and the
// kept path's length after the walk over the straight line's from where it started.
void PlanAsPlayed(benchmark::State& state) {
  using namespace nomo::strategy;
  const std::vector<PlanRequest> situations = PlanningSituations();
  std::vector<double> us;
  std::size_t i = 0;
  int planner_runs = 0, cycles = 0, detours = 0;
  double ratio = 0.0;
  for (auto _ : state) {
    PlanRequest r = situations[i++ % situations.size()];
    r.max_iterations = 2000;
    r.max_time_s = 0.002;
    r.attempts = 3;
    PathKeeper keeper(0.3, 10);
    const Eigen::Vector2d start = r.start_m;
    PlanStatus status = PlanStatus::kStraight;
    for (int c = 0; c < 100; ++c) {
      const auto t0 = std::chrono::steady_clock::now();
      const PlannedPath& p = keeper.Update(r);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (c == 3) status = p.status;
      if (c == 3 && p.status == PlanStatus::kPlanned) {
        ++detours;
        ratio += p.length_m / (r.goal_m - start).norm();
      }
      if (p.waypoints.size() >= 2) r.start_m += 0.01 * (p.waypoints[1] - p.waypoints[0]).normalized();
    }
    benchmark::DoNotOptimize(status);
    planner_runs += keeper.plans();
    cycles += 100;
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
  state.counters["max_us"] = us.back();
  state.counters["runs_per_cycle"] = static_cast<double>(planner_runs) / cycles;
  state.counters["detour_length"] = detours > 0 ? ratio / detours : 0.0;
}
BENCHMARK(PlanAsPlayed)->Iterations(512);

}  // namespace

BENCHMARK_MAIN();
