#include "nomo/strategy/path_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

namespace nomo::strategy {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Space = ob::RealVectorStateSpace;

constexpr double kShortcutStepM = 0.25;  // the planner's path is pulled taut through points this far apart

// Uniform samples from our own seeded generator: OMPL's are seeded once per process.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::StateSampler(space), gen_(seed) {}
  void sampleUniform(ob::State* state) override {
    const ob::RealVectorBounds& b = space_->as<Space>()->getBounds();
    auto* v = state->as<Space::StateType>();
    for (std::size_t i = 0; i < 2; ++i) v->values[i] = std::uniform_real_distribution<double>(b.low[i], b.high[i])(gen_);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const ob::RealVectorBounds& b = space_->as<Space>()->getBounds();
    auto* v = state->as<Space::StateType>();
    const auto* n = near->as<Space::StateType>();
    for (std::size_t i = 0; i < 2; ++i) {
      v->values[i] = std::clamp(n->values[i] + std::uniform_real_distribution<double>(-distance, distance)(gen_), b.low[i], b.high[i]);
    }
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double sd) override {
    const ob::RealVectorBounds& b = space_->as<Space>()->getBounds();
    auto* v = state->as<Space::StateType>();
    const auto* m = mean->as<Space::StateType>();
    for (std::size_t i = 0; i < 2; ++i) v->values[i] = std::clamp(std::normal_distribution<double>(m->values[i], sd)(gen_), b.low[i], b.high[i]);
  }

 private:
  std::mt19937_64 gen_;
};

Eigen::Vector2d Point(const ob::State* s) {
  const auto* v = s->as<Space::StateType>();
  return {v->values[0], v->values[1]};
}

double Length(const std::vector<Eigen::Vector2d>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

bool SegmentIsFree(const PlanRequest& r, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double d = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(d / r.check_step_m)));
  for (int i = 0; i <= n; ++i) {
    if (!PointIsFree(r, a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

// The nearest free point to `p` on rings around it (8 directions a ring, 5 cm apart), or p itself.
Eigen::Vector2d NearestFree(const PlanRequest& r, const Eigen::Vector2d& p) {
  for (int ring = 1; ring <= 60; ++ring) {
    const double d = 0.05 * ring;
    for (int k = 0; k < 16; ++k) {
      const double a = k * (2.0 * 3.14159265358979323846 / 16.0);
      const Eigen::Vector2d q = p + d * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (PointIsFree(r, q)) return q;
    }
  }
  return p;
}

// The polyline with points at most `step` apart.
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& p, double step) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((p[i + 1] - p[i]).norm() / step)));
    for (int k = 0; k < n; ++k) out.push_back(p[i] + (p[i + 1] - p[i]) * (static_cast<double>(k) / n));
  }
  out.push_back(p.back());
  return out;
}

// Greedy shortcut on the densified path (string pulling): from each kept point, on to the farthest
// later point in plain sight.
std::vector<Eigen::Vector2d> Shortcut(const PlanRequest& r, const std::vector<Eigen::Vector2d>& path) {
  if (path.size() <= 2) return path;
  const std::vector<Eigen::Vector2d> p = Densify(path, kShortcutStepM);
  std::vector<Eigen::Vector2d> out = {p.front()};
  std::size_t i = 0;
  while (i + 1 < p.size()) {
    std::size_t j = p.size() - 1;
    while (j > i + 1 && !SegmentIsFree(r, p[i], p[j])) --j;
    out.push_back(p[j]);
    i = j;
  }
  return out;
}

}  // namespace

struct PlannerCache::Impl {
  ob::RealVectorBounds bounds{2};
  std::shared_ptr<Space> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<og::LazyPRMstar> roadmap;
  const PlanRequest* current = nullptr;
};

PlannerCache::PlannerCache() : impl(std::make_unique<Impl>()) {}
PlannerCache::~PlannerCache() = default;

const char* PlannerName(PlannerKind k) {
  switch (k) {
    case PlannerKind::kRRTConnect: return "RRTConnect";
    case PlannerKind::kRRTStar: return "RRTstar";
    case PlannerKind::kLazyPRMStar: return "LazyPRMstar";
  }
  return "?";
}

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kStraight: return "straight";
    case PlanStatus::kPlanned: return "planned";
    case PlanStatus::kStartBlocked: return "start blocked";
    case PlanStatus::kGoalBlocked: return "goal blocked";
    case PlanStatus::kNoPath: return "no path";
  }
  return "?";
}

bool PointIsFree(const PlanRequest& r, const Eigen::Vector2d& p) {
  if (!r.bounds.contains(p)) return false;
  const double t = std::min(r.horizon_s, (p - r.start_m).norm() / std::max(r.speed_m_s, 0.05));
  for (const PathObstacle& o : r.obstacles) {
    const double clear = o.radius_m + r.robot_radius_m + o.margin_m;
    if ((p - (o.position_m + o.velocity_m_s * t)).squaredNorm() < clear * clear) return false;
  }
  return true;
}

bool PathIsFree(const PlanRequest& r, const std::vector<Eigen::Vector2d>& path) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!SegmentIsFree(r, path[i - 1], path[i])) return false;
  }
  return !path.empty() && (path.size() > 1 || PointIsFree(r, path.front()));
}

namespace {
PlannedPath PlanOnce(const PlanRequest& request, PlannerCache* cache);
}  // namespace

PlannedPath PlanPath(const PlanRequest& request, PlannerCache* cache) {
  PlannedPath best = PlanOnce(request, cache);
  if (best.status == PlanStatus::kStraight || request.planner != PlannerKind::kRRTConnect) return best;
  int iterations = best.iterations;
  for (int a = 1; a < request.attempts; ++a) {
    PlanRequest r = request;
    r.seed = request.seed + static_cast<std::uint64_t>(a);
    PlannedPath p = PlanOnce(r, cache);
    iterations += p.iterations;
    const bool better = best.status == PlanStatus::kNoPath ? p.status != PlanStatus::kNoPath : p.status != PlanStatus::kNoPath && p.length_m < best.length_m;
    if (better) best = std::move(p);
  }
  best.iterations = iterations;
  return best;
}

namespace {

PlannedPath PlanOnce(const PlanRequest& request, PlannerCache* cache) {
  PlannedPath out;
  PlanRequest r = request;
  std::vector<Eigen::Vector2d> lead;  // out of an obstacle we stand in, first
  if (!PointIsFree(r, r.start_m)) {
    const Eigen::Vector2d free = NearestFree(r, r.start_m);
    lead = {r.start_m};
    out.status = PlanStatus::kStartBlocked;
    r.start_m = free;
  }
  if (!PointIsFree(r, r.goal_m)) {
    r.goal_m = NearestFree(r, r.goal_m);
    if (out.status != PlanStatus::kStartBlocked) out.status = PlanStatus::kGoalBlocked;
  }
  const auto finish = [&](std::vector<Eigen::Vector2d> path, PlanStatus fallback) {
    // No plan is no plan, whatever was blocked; else a blocked start or goal says so.
    if (fallback == PlanStatus::kNoPath || (out.status != PlanStatus::kStartBlocked && out.status != PlanStatus::kGoalBlocked)) out.status = fallback;
    lead.insert(lead.end(), path.begin(), path.end());
    out.waypoints = std::move(lead);
    out.length_m = Length(out.waypoints);
    return out;
  };
  if (SegmentIsFree(r, r.start_m, r.goal_m)) return finish({r.start_m, r.goal_m}, PlanStatus::kStraight);

  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::shared_ptr<Space> space;
  ob::SpaceInformationPtr si;
  ob::PlannerPtr planner;
  const auto make_space = [&](std::shared_ptr<Space>& sp, ob::SpaceInformationPtr& info, const PlanRequest* const* current) {
    sp = std::make_shared<Space>(2);
    ob::RealVectorBounds b(2);
    for (int i = 0; i < 2; ++i) {
      b.setLow(static_cast<unsigned>(i), r.bounds.min()[i]);
      b.setHigh(static_cast<unsigned>(i), r.bounds.max()[i]);
    }
    sp->setBounds(b);
    const std::uint64_t seed = r.seed;
    sp->setStateSamplerAllocator([seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
    info = std::make_shared<ob::SpaceInformation>(sp);
    info->setStateValidityChecker([current](const ob::State* s) { return PointIsFree(**current, Point(s)); });
    info->setStateValidityCheckingResolution(r.check_step_m / sp->getMaximumExtent());
    info->setup();
  };
  const PlanRequest* current = &r;
  if (r.planner == PlannerKind::kLazyPRMStar && cache) {
    PlannerCache::Impl& c = *cache->impl;
    c.current = &r;
    if (!c.roadmap) {
      make_space(c.space, c.si, &c.current);
      c.roadmap = std::make_shared<og::LazyPRMstar>(c.si);
    } else {
      c.roadmap->clearQuery();
      c.roadmap->clearValidity();
    }
    space = c.space;
    si = c.si;
    planner = c.roadmap;
  } else {
    make_space(space, si, &current);
    if (r.planner == PlannerKind::kRRTStar) {
      planner = std::make_shared<og::RRTstar>(si);
    } else if (r.planner == PlannerKind::kLazyPRMStar) {
      planner = std::make_shared<og::LazyPRMstar>(si);
    } else {
      planner = std::make_shared<og::RRTConnect>(si);
    }
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = r.start_m.x();
  start[1] = r.start_m.y();
  goal[0] = r.goal_m.x();
  goal[1] = r.goal_m.y();
  pdef->setStartAndGoalStates(start, goal, 1e-3);
  planner->setProblemDefinition(pdef);
  planner->setup();
  int iterations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerTerminationCondition ptc([&] {
    return ++iterations > r.max_iterations ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > r.max_time_s;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  out.iterations = std::min(iterations, r.max_iterations);
  if (cache && cache->impl->current == &r) cache->impl->current = nullptr;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return finish({r.start_m, r.goal_m}, PlanStatus::kNoPath);
  auto* geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Eigen::Vector2d> path;
  for (const ob::State* s : geometric->getStates()) path.push_back(Point(s));
  return finish(Shortcut(r, path), PlanStatus::kPlanned);
}

}  // namespace

PlannedPath PathKeeper::PlanOneSeed(const PlanRequest& request) {
  PlanRequest r = request;
  r.attempts = 1;
  r.seed = next_seed_++;
  ++plans_;
  return PlanPath(r);
}

const PlannedPath& PathKeeper::Update(const PlanRequest& request) {
  if (valid_ && path_.waypoints.size() >= 2 && (goal_m_ - request.goal_m).norm() < goal_tolerance_m_ && path_.status != PlanStatus::kNoPath) {
    // Drop the waypoints we have passed (the nearest segment's start), start from where we are.
    std::vector<Eigen::Vector2d> rest = path_.waypoints;
    std::size_t best = 0;
    double best_d = 1e18;
    for (std::size_t i = 0; i + 1 < rest.size(); ++i) {
      const Eigen::Vector2d a = rest[i], b = rest[i + 1];
      const double len2 = (b - a).squaredNorm();
      const double u = len2 > 1e-12 ? std::clamp((request.start_m - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      const double d = (request.start_m - (a + u * (b - a))).norm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    std::vector<Eigen::Vector2d> kept = {request.start_m};
    kept.insert(kept.end(), rest.begin() + static_cast<std::ptrdiff_t>(best) + 1, rest.end());
    // The end follows the goal, unless it was moved out of an obstacle (then it stays where it was put).
    if (path_.status != PlanStatus::kGoalBlocked) kept.back() = request.goal_m;
    if (PathIsFree(request, kept)) {
      double length = 0.0;
      for (std::size_t i = 1; i < kept.size(); ++i) length += (kept[i] - kept[i - 1]).norm();
      bool keep = true;
      // A straight path cannot get shorter: no more seeds for it.
      const bool straight = path_.status == PlanStatus::kStraight;
      if (!straight && seeds_left_ > 0) {
        // The goal's remaining seeds, one a cycle: any shorter path is taken.
        --seeds_left_;
        PlannedPath fresh = PlanOneSeed(request);
        if (fresh.status != PlanStatus::kNoPath && fresh.length_m < length) {
          path_ = std::move(fresh);
          keep = false;
        }
      } else if (!straight && ++since_review_ >= review_every_) {
        since_review_ = 0;
        PlannedPath fresh = PlanOneSeed(request);
        if (fresh.status != PlanStatus::kNoPath && fresh.length_m < length * (1.0 - switch_margin_)) {
          path_ = std::move(fresh);
          keep = false;
        }
      }
      if (keep) {
        path_.waypoints = std::move(kept);
        path_.length_m = length;
        ++reuses_;
      }
      return path_;
    }
  }
  since_review_ = 0;
  // The seeds go on from the last plan's (a goal with no path in one seed's budget gets another).
  if (!valid_) next_seed_ = request.seed;
  seeds_left_ = std::max(request.attempts, 1) - 1;
  path_ = PlanOneSeed(request);
  goal_m_ = request.goal_m;
  valid_ = true;
  return path_;
}

}  // namespace nomo::strategy
