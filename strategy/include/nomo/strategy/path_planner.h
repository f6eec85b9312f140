#pragma once
// Paths around robots with OMPL. The walk turns on the spot and steps sideways, so any polyline is a
// path it can walk: the planning space is the field's plane (OMPL's RealVectorStateSpace(2) within the
// field and its border), and the follower turns the robot along the path. Robots are discs inflated by
// both radii and a margin; a moving one is checked where it will be when we get there (its tracked
// velocity times our walking time to that point, up to a horizon), so the plan's validity is a
// function of the point alone.
//
// One plan: a straight line when it is free (no planner run), else the chosen OMPL planner within an
// iteration and a time budget, then a deterministic shortcut of the result. Deterministic for a seed
// when the iteration budget ends it (RRT-Connect samples only through our seeded sampler). A start or a
// goal inside an obstacle, or no plan in the budget, is a status the caller handles, never an
// exception.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nomo::strategy {

struct PathObstacle {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_m_s = Eigen::Vector2d::Zero();
  double radius_m = 0.2;  // the robot's own (the planner adds ours and the margin)
  double margin_m = 0.1;  // how far to keep from it (less for a team-mate)
};

enum class PlannerKind : std::uint8_t {
  kRRTConnect,   // bidirectional RRT, then the shortcut: the default (docs/results/path_planning.md)
  kRRTStar,      // asymptotically optimal, runs its whole budget
  kLazyPRMStar,  // a roadmap of the field kept between plans, edges checked lazily
};
const char* PlannerName(PlannerKind k);

struct PlanRequest {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
  std::vector<PathObstacle> obstacles;
  double robot_radius_m = 0.2;
  double speed_m_s = 0.5;           // ours: when we reach a point, for the moving obstacles
  double horizon_s = 4.0;           // moving obstacles are extrapolated at most this far
  Eigen::AlignedBox2d bounds{Eigen::Vector2d(-15.5, -10.5), Eigen::Vector2d(15.5, 10.5)};
  double check_step_m = 0.05;       // segments are checked at this spacing
  int max_iterations = 4000;        // the planner's budget: iterations ...
  double max_time_s = 0.01;         // ... and time, whichever ends first
  std::uint64_t seed = 1;
  int attempts = 3;                 // RRT-Connect runs from this many seeds (seed, seed + 1, ...): the shortest is kept
  PlannerKind planner = PlannerKind::kRRTConnect;
};

enum class PlanStatus : std::uint8_t {
  kStraight,      // the straight line is free
  kPlanned,       // a planned path
  kStartBlocked,  // we stand in an obstacle's disc: the path leaves it by the shortest way first
  kGoalBlocked,   // the goal is inside one: the path ends at the nearest free point instead
  kNoPath,        // nothing within the budget: `waypoints` is the straight line
};
const char* PlanStatusName(PlanStatus s);

struct PlannedPath {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Eigen::Vector2d> waypoints;  // from the start to the (possibly moved) goal
  double length_m = 0.0;
  int iterations = 0;  // planner iterations used (0 for a straight line)
};

// Whether point `p` is clear of every obstacle (and inside the bounds) at the time we reach it.
bool PointIsFree(const PlanRequest& r, const Eigen::Vector2d& p);
// Whether the polyline is clear, checked every check_step_m.
bool PathIsFree(const PlanRequest& r, const std::vector<Eigen::Vector2d>& path);

// A roadmap planner keeps its graph between calls through this (kLazyPRMStar); others ignore it.
class PlannerCache {
 public:
  PlannerCache();
  ~PlannerCache();
  PlannerCache(const PlannerCache&) = delete;
  PlannerCache& operator=(const PlannerCache&) = delete;
  struct Impl;
  std::unique_ptr<Impl> impl;
};

PlannedPath PlanPath(const PlanRequest& request, PlannerCache* cache = nullptr);

// A path kept from cycle to cycle: reused while it stays free and leads to (near) the same goal, the
// waypoints already passed dropped; planned anew otherwise. A cycle runs at most one RRT-Connect tree
// (one seed): a new plan is one seed's, and the request's other `attempts - 1` seeds are tried in the
// cycles after it, the shortest path kept, so the best of `attempts` costs one seed's time per cycle.
// After that, every `review_every` updates one more seed is tried and its path taken if it is shorter
// than what is left of the kept one by more than `switch_margin` (so a long first detour does not stick,
// and two near-equal ways do not flicker).
class PathKeeper {
 public:
  // `goal_tolerance_m`: a goal moved less than this keeps the path (its last point moves with it).
  explicit PathKeeper(double goal_tolerance_m = 0.3, int review_every = 10, double switch_margin = 0.1)
      : goal_tolerance_m_(goal_tolerance_m), review_every_(review_every), switch_margin_(switch_margin) {}
  const PlannedPath& Update(const PlanRequest& request);
  int plans() const { return plans_; }  // planner runs (one seed each; straight lines included)
  int reuses() const { return reuses_; }
  const PlannedPath& path() const { return path_; }  // the last one Update returned

 private:
  PlannedPath PlanOneSeed(const PlanRequest& request);
  double goal_tolerance_m_;
  int review_every_;
  double switch_margin_;  // a fraction of the kept path's length
  int since_review_ = 0;
  int seeds_left_ = 0;             // of the request's attempts, not yet tried for this goal
  std::uint64_t next_seed_ = 0;    // the seed the next run uses
  PlannedPath path_;
  Eigen::Vector2d goal_m_ = Eigen::Vector2d::Zero();  // the goal the kept path was planned for
  bool valid_ = false;
  int plans_ = 0, reuses_ = 0;
};

}  // namespace nomo::strategy
