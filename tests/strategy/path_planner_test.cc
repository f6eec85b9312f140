// The path planner: the straight line when it is free, a path round a wall of robots, the same path
// for the same seed, blocked starts and goals and an enclosed goal handled as statuses, a moving robot
// checked where it will be, 1000 random situations with a known free path all solved, and a kept path
// reused until something steps onto it.

#include "nomo/strategy/path_planner.h"

#include <deque>
#include <random>

#include <gtest/gtest.h>

namespace nomo::strategy {
namespace {

PlanRequest Request(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, std::vector<PathObstacle> obstacles = {}) {
  PlanRequest r;
  r.start_m = start;
  r.goal_m = goal;
  r.obstacles = std::move(obstacles);
  return r;
}

PathObstacle Robot(double x, double y) {
  PathObstacle o;
  o.position_m = Eigen::Vector2d(x, y);
  return o;
}

TEST(PathPlannerTest, AFreeStraightLineIsTakenWithoutPlanning) {
  const PlannedPath p = PlanPath(Request({-5, 0}, {5, 0}, {Robot(0, 3)}));
  EXPECT_EQ(p.status, PlanStatus::kStraight);
  ASSERT_EQ(p.waypoints.size(), 2u);
  EXPECT_NEAR(p.length_m, 10.0, 1e-9);
  EXPECT_EQ(p.iterations, 0);
}

TEST(PathPlannerTest, GoesRoundThreeRobotsInALineAndTheSameSeedGivesTheSamePath) {
  const PlanRequest r = Request({-3, 0}, {3, 0}, {Robot(0, -0.6), Robot(0, 0), Robot(0, 0.6)});
  const PlannedPath p = PlanPath(r);
  ASSERT_EQ(p.status, PlanStatus::kPlanned) << PlanStatusName(p.status);
  EXPECT_TRUE(PathIsFree(r, p.waypoints));
  EXPECT_LT((p.waypoints.back() - r.goal_m).norm(), 1e-6);
  // Round the end of the wall (its end is 0.6 + 0.5 from the line): not much longer than that detour.
  EXPECT_LT(p.length_m, 2.0 * std::hypot(3.0, 1.2) + 0.5);
  const PlannedPath again = PlanPath(r);
  ASSERT_EQ(again.waypoints.size(), p.waypoints.size());
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) EXPECT_EQ(again.waypoints[i], p.waypoints[i]);
}

TEST(PathPlannerTest, AStartInsideARobotLeavesItFirst) {
  const PlanRequest r = Request({0.2, 0}, {4, 0}, {Robot(0, 0)});
  const PlannedPath p = PlanPath(r);
  EXPECT_EQ(p.status, PlanStatus::kStartBlocked);
  ASSERT_GE(p.waypoints.size(), 2u);
  EXPECT_EQ(p.waypoints.front(), r.start_m);
  std::vector<Eigen::Vector2d> rest(p.waypoints.begin() + 1, p.waypoints.end());
  PlanRequest from = r;
  from.start_m = rest.front();
  EXPECT_TRUE(PathIsFree(from, rest));
}

TEST(PathPlannerTest, AGoalInsideARobotEndsAtTheNearestFreePoint) {
  const PlanRequest r = Request({-4, 0}, {2, 0}, {Robot(2.1, 0)});
  const PlannedPath p = PlanPath(r);
  EXPECT_EQ(p.status, PlanStatus::kGoalBlocked);
  EXPECT_TRUE(PointIsFree(r, p.waypoints.back()));
  EXPECT_LT((p.waypoints.back() - r.goal_m).norm(), 0.7);
}

TEST(PathPlannerTest, AnEnclosedGoalIsNoPathNotACrash) {
  std::vector<PathObstacle> ring;
  for (int k = 0; k < 24; ++k) ring.push_back(Robot(4 + 1.5 * std::cos(k * 0.2618), 1.5 * std::sin(k * 0.2618)));
  PlanRequest r = Request({-4, 0}, {4, 0}, ring);
  r.max_iterations = 500;
  const PlannedPath p = PlanPath(r);
  EXPECT_EQ(p.status, PlanStatus::kNoPath);
  EXPECT_EQ(p.waypoints.size(), 2u);
}

TEST(PathPlannerTest, AMovingRobotIsCheckedWhereItWillBe) {
  // It stands 2 m off the line now, and walks onto it by the time we pass.
  PathObstacle o = Robot(0, -2.0);
  o.velocity_m_s = Eigen::Vector2d(0.0, 0.5);
  PlanRequest r = Request({-4, 0}, {4, 0}, {o});
  r.speed_m_s = 1.0;  // we are at x = 0 after 4 s: it is at y = 0 then
  EXPECT_FALSE(PathIsFree(r, {r.start_m, r.goal_m}));
  const PlannedPath p = PlanPath(r);
  EXPECT_NE(p.status, PlanStatus::kStraight);
  EXPECT_TRUE(PathIsFree(r, p.waypoints));
  // Standing still it would not be in the way.
  r.obstacles[0].velocity_m_s.setZero();
  EXPECT_EQ(PlanPath(r).status, PlanStatus::kStraight);
}

// Whether a free path exists, by a breadth-first search on a 5 cm grid.
bool GridPathExists(const PlanRequest& r) {
  const double h = 0.05;
  const Eigen::Vector2d lo = r.bounds.min();
  const int nx = static_cast<int>((r.bounds.max().x() - lo.x()) / h), ny = static_cast<int>((r.bounds.max().y() - lo.y()) / h);
  const auto cell = [&](const Eigen::Vector2d& p) { return std::pair<int, int>{static_cast<int>((p.x() - lo.x()) / h), static_cast<int>((p.y() - lo.y()) / h)}; };
  const auto centre = [&](int i, int j) { return Eigen::Vector2d(lo.x() + (i + 0.5) * h, lo.y() + (j + 0.5) * h); };
  std::vector<char> seen(static_cast<std::size_t>(nx * ny), 0);
  const auto [si, sj] = cell(r.start_m);
  const auto [gi, gj] = cell(r.goal_m);
  std::deque<std::pair<int, int>> q{{si, sj}};
  seen[static_cast<std::size_t>(si * ny + sj)] = 1;
  while (!q.empty()) {
    const auto [i, j] = q.front();
    q.pop_front();
    if (std::abs(i - gi) <= 1 && std::abs(j - gj) <= 1) return true;
    for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= nx || b >= ny || seen[static_cast<std::size_t>(a * ny + b)]) continue;
      seen[static_cast<std::size_t>(a * ny + b)] = 1;
      if (PointIsFree(r, centre(a, b))) q.emplace_back(a, b);
    }
  }
  return false;
}

TEST(PathPlannerTest, EveryRandomSituationWithAFreePathIsSolved) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-14.0, 14.0), uy(-9.5, 9.5);
  int tried = 0, solved = 0, planned = 0;
  while (tried < 1000) {
    PlanRequest r = Request({ux(rng), uy(rng)}, {ux(rng), uy(rng)});
    for (int k = 0; k < 11; ++k) r.obstacles.push_back(Robot(ux(rng), uy(rng)));
    r.seed = static_cast<std::uint64_t>(tried + 1);
    r.max_time_s = 1.0;  // the iteration budget ends it: the same on any machine
    if (!PointIsFree(r, r.start_m) || !PointIsFree(r, r.goal_m) || !GridPathExists(r)) continue;
    ++tried;
    const PlannedPath p = PlanPath(r);
    planned += p.status == PlanStatus::kPlanned;
    if ((p.status == PlanStatus::kPlanned || p.status == PlanStatus::kStraight) && PathIsFree(r, p.waypoints) &&
        (p.waypoints.back() - r.goal_m).norm() < 1e-6) {
      ++solved;
    }
  }
  EXPECT_EQ(solved, tried);
  EXPECT_GT(planned, 100);  // enough of them needed a detour to mean something
}

TEST(PathPlannerTest, AKeptPathIsReusedUntilSomethingStepsOntoIt) {
  PathKeeper keeper;
  PlanRequest r = Request({-3, 0}, {3, 0}, {Robot(0, -0.6), Robot(0, 0), Robot(0, 0.6)});
  r.attempts = 1;  // no more seeds tried in the cycles after the plan
  const std::vector<Eigen::Vector2d> first = keeper.Update(r).waypoints;
  EXPECT_EQ(keeper.plans(), 1);
  // Walking along it a little: the same path, from where we are.
  r.start_m = first[0] + 0.3 * (first[1] - first[0]).normalized();
  const PlannedPath& kept = keeper.Update(r);
  EXPECT_EQ(keeper.plans(), 1);
  EXPECT_EQ(keeper.reuses(), 1);
  EXPECT_EQ(kept.waypoints.front(), r.start_m);
  EXPECT_EQ(kept.waypoints.back(), r.goal_m);
  // A robot steps onto its next waypoint: planned anew, and free.
  r.obstacles.push_back(Robot(kept.waypoints[1].x(), kept.waypoints[1].y()));
  const PlannedPath& fresh = keeper.Update(r);
  EXPECT_EQ(keeper.plans(), 2);
  EXPECT_TRUE(PathIsFree(r, fresh.waypoints) || fresh.status == PlanStatus::kStartBlocked);
}

// The best of three seeds, one seed a cycle: each update runs the planner at most once, and after
// three the kept path is as short as the best of the three planned at once.
TEST(PathPlannerTest, AKeeperTriesOneSeedACycleAndKeepsTheShortest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    PlanRequest r = Request({-5, jitter(rng)}, {5, jitter(rng)});
    for (int k = 0; k < 7; ++k) r.obstacles.push_back(Robot(-2.0 + 0.6 * k + jitter(rng), 2.0 * jitter(rng)));
    r.seed = static_cast<std::uint64_t>(trial + 1);
    r.max_time_s = 1.0;
    if (!PointIsFree(r, r.start_m) || !PointIsFree(r, r.goal_m)) continue;
    const PlannedPath at_once = PlanPath(r);
    if (at_once.status != PlanStatus::kPlanned) continue;
    PathKeeper keeper(0.3, 1000);
    for (int cycle = 1; cycle <= 3; ++cycle) {
      keeper.Update(r);
      EXPECT_EQ(keeper.plans(), cycle);
    }
    EXPECT_NEAR(keeper.Update(r).length_m, at_once.length_m, 1e-9) << "trial " << trial;
    EXPECT_EQ(keeper.plans(), 3);  // the seeds are used up; the review is 1000 cycles off
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

// A blocked start and then no plan in the budget: no path, not the blocked start's status with a
// straight line through the robots.
TEST(PathPlannerTest, NoPlanAfterABlockedStartIsNoPath) {
  std::vector<PathObstacle> ring;
  for (int k = 0; k < 24; ++k) ring.push_back(Robot(4 + 1.5 * std::cos(k * 0.2618), 1.5 * std::sin(k * 0.2618)));
  ring.push_back(Robot(-4.0, 0.0));
  PlanRequest r = Request({-4.1, 0}, {4, 0}, ring);  // we stand in a robot, the goal is walled in
  r.max_iterations = 300;
  const PlannedPath p = PlanPath(r);
  EXPECT_EQ(p.status, PlanStatus::kNoPath) << PlanStatusName(p.status);
}

}  // namespace
}  // namespace nomo::strategy
